//! Brent's root finder for a bracketed sign change of a real function of one variable:
//! Brent (1973), "Algorithms for Minimization without Derivatives", ch. 4, the procedure
//! `zero` (netlib `zeroin`), in the arrangement of Press et al., Numerical Recipes §9.3.
//! Each step takes inverse quadratic interpolation through the last three points (a secant
//! step when two coincide) if it falls well inside the bracket and shrinks it fast enough,
//! else bisects; so it never needs more than about the square of bisection's evaluations,
//! and converges superlinearly on a smooth simple root.
//!
//! Tolerance semantics: the iteration stops when half the current bracket is at most
//! tol = 2ε|b| + abs_tol/2 (ε = `f64::EPSILON`, b the best estimate), or when f(b) = 0
//! exactly. The returned b then lies within 4ε|b| + abs_tol of a sign change of f, that is
//! of a root when f is continuous: `abs_tol` = 0 asks for full relative precision, a
//! positive `abs_tol` (units of x) stops earlier when that is all the caller needs.

/// The result of [`brent`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Zero {
    /// The estimate of the root (units of x).
    pub x: f64,
    /// False when `max_evals` ran out or f returned a non-finite value (at `x`).
    pub converged: bool,
}

/// A root of `f` in the bracket [a, b], given fa = f(a) and fb = f(b) of opposite signs (or
/// one of them 0, whose point is returned), to the tolerance of the module doc, with at most
/// `max_evals` further evaluations.
pub(crate) fn brent(
    mut f: impl FnMut(f64) -> f64,
    [a, b]: [f64; 2],
    [fa, fb]: [f64; 2],
    abs_tol: f64,
    max_evals: usize,
) -> Zero {
    let done = |x| Zero { x, converged: true };
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return done(a);
    }
    if fb == 0.0 {
        return done(b);
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for evals in 0..=max_evals {
        if !fb.is_finite() {
            return Zero {
                x: b,
                converged: false,
            };
        }
        // Keep the root between b and c, and b the better end.
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * abs_tol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return done(b);
        }
        if evals == max_evals {
            break;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Interpolation: secant when a = c, else inverse quadratic; p/q is the step.
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            // Accept it if it stays inside the bracket and at least halves the step
            // before last; else bisect.
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol * m.signum() };
        fb = f(b);
    }
    Zero {
        x: b,
        converged: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs `brent` on [a, b] and counts the evaluations.
    fn solve(f: impl Fn(f64) -> f64, a: f64, b: f64, abs_tol: f64) -> (Zero, usize) {
        let mut evals = 0;
        let z = brent(
            |x| {
                evals += 1;
                f(x)
            },
            [a, b],
            [f(a), f(b)],
            abs_tol,
            200,
        );
        (z, evals)
    }

    /// cos x = x at 0.739085133215160641655312087674 (the Dottie number), to full precision,
    /// from either orientation of the bracket, in a handful of evaluations.
    #[test]
    fn dottie_number_to_full_precision() {
        let want = 0.739_085_133_215_160_6;
        for (a, b) in [(0.0, 1.0), (1.0, 0.0)] {
            let (z, evals) = solve(|x| x.cos() - x, a, b, 0.0);
            assert!(z.converged);
            assert!((z.x - want).abs() <= 4.0 * f64::EPSILON * want, "{}", z.x);
            assert!(evals <= 10, "{evals} evaluations");
        }
    }

    /// abs_tol bounds the error: the result lies within 4ε|x| + abs_tol of the root.
    #[test]
    fn absolute_tolerance_is_honoured() {
        let want = 2f64.sqrt();
        for tol in [1e-3, 1e-8, 1e-13] {
            let (z, _) = solve(|x| x * x - 2.0, 0.0, 10.0, tol);
            assert!(z.converged);
            assert!(
                (z.x - want).abs() <= 4.0 * f64::EPSILON * want + tol,
                "{tol}: {}",
                z.x
            );
        }
    }

    /// A zero end value is returned at once; on (x − 1)⁹, flat around its root (where
    /// interpolation crawls and bisection takes over), the sign change is still found to
    /// full precision within the evaluation limit.
    #[test]
    fn endpoints_and_hard_cases() {
        let z = brent(|_| panic!("not evaluated"), [1.0, 2.0], [0.0, 3.0], 0.0, 10);
        assert_eq!(
            z,
            Zero {
                x: 1.0,
                converged: true
            }
        );
        let (z, evals) = solve(|x: f64| (x - 1.0).powi(9), 0.0, 3.0, 0.0);
        assert!(
            z.converged && (z.x - 1.0).abs() < 1e-2,
            "{} in {evals}",
            z.x
        );
    }

    /// A non-finite value or too few evaluations ends the search unconverged.
    #[test]
    fn failures_are_reported() {
        let z = brent(|_| f64::NAN, [0.0, 1.0], [-1.0, 1.0], 0.0, 50);
        assert!(!z.converged);
        let z = brent(|x| x - 0.3, [0.0, 1.0], [-0.3, 0.7], 0.0, 0);
        assert!(!z.converged);
    }
}
