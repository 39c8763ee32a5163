//! Certified root search in the total wave phase φ (see [`super::element`]).
//!
//! 1. Sample the real function on a grid in φ with spacing ≤ 0.5 (roots of the beam
//!    determinants are about π apart in φ for poles and √2·π for real-axis zeros).
//! 2. Count the roots of the analytic continuation inside the thin rectangle
//!    [a, b] × [−h, h] of the complex φ-plane by the argument principle. The function is
//!    real on the real axis, so the winding number is Δarg/π along the upper half
//!    (b → b + ih → a + ih → a), sampled adaptively so that no step turns the argument by
//!    more than π/4.
//! 3. Accept when the count equals the number of sign changes on the grid: then every
//!    sign-change cell holds exactly one simple root and no cell hides a pair. Otherwise
//!    split the range and halve the grid until the counts agree (or prove that the extra
//!    roots lie off the real axis, with a lower rectangle); give up with
//!    [`SearchFailure`] rather than return an unproved list.
//! 4. Refine each bracket with Brent's method ([`crate::model::beam::brent`], Brent 1973
//!    "zeroin") to full precision, 4ε relative.
//!
//! Nothing depends on a user-chosen subdivision count. The work is known before the search
//! starts ([`scan_intervals`]: the first grid has that many intervals; refinement only
//! revisits ranges whose counts disagree), and every evaluation polls a cancellation flag.

use crate::model::beam::brent::brent;
use nalgebra::Complex;
use std::sync::atomic::{AtomicBool, Ordering};

/// Grid spacing in phase units.
const GRID: f64 = 0.5;
/// Height of the counting rectangle in phase units.
const HEIGHT: f64 = 0.5;
/// Largest turn of the argument accepted between two contour samples.
const MAX_TURN: f64 = std::f64::consts::FRAC_PI_4;
/// Range splits tried before giving up.
const MAX_DEPTH: usize = 8;

/// The function searched: real on the real φ axis, analytic in φ.
pub(crate) trait PhaseFunction {
    /// Value at a real phase.
    fn real(&self, phi: f64) -> f64;
    /// Value at a complex phase (the analytic continuation).
    fn complex(&self, phi: Complex<f64>) -> Complex<f64>;
}

/// Roots found in [lo, hi] (phase units) and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Found {
    /// The roots, ascending.
    pub roots: Vec<f64>,
    /// Roots of the continuation proved to lie off the real axis (near it).
    pub off_axis: usize,
    /// Function evaluations (real and complex).
    pub evaluations: usize,
}

/// Intervals of the first scan grid (step [`GRID`]) on [lo, hi] (phase units): ⌈(hi − lo) / GRID⌉, at
/// least 1 (as f64: a huge range gives a huge count, never an overflow).
pub(crate) fn scan_intervals(lo: f64, hi: f64) -> f64 {
    ((hi - lo) / GRID).ceil().max(1.0)
}

/// Why a search ended without a result.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum SearchError {
    /// The counts could not be made to agree.
    Uncertified(SearchFailure),
    /// The cancellation flag was set.
    Cancelled,
}

/// Why a search could not prove its result.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SearchFailure {
    /// Phase interval where the counts disagree.
    pub lo: f64,
    /// Upper end of that interval.
    pub hi: f64,
    /// Roots counted by the argument principle.
    pub counted: i64,
    /// Sign changes seen on the finest grid.
    pub bracketed: usize,
}

struct Counter<'a, F: PhaseFunction> {
    f: &'a F,
    evals: usize,
    cancel: &'a AtomicBool,
    /// Set once the flag was seen: every later evaluation returns NaN at once, which ends
    /// whatever loop asked for it (contours give up on non-finite values, Brent stops).
    stopped: bool,
}

impl<F: PhaseFunction> Counter<'_, F> {
    /// True when the search must stop (polled before every evaluation).
    fn stop(&mut self) -> bool {
        if !self.stopped && self.cancel.load(Ordering::Relaxed) {
            self.stopped = true;
        }
        self.stopped
    }
    fn re(&mut self, x: f64) -> f64 {
        if self.stop() {
            return f64::NAN;
        }
        self.evals += 1;
        self.f.real(x)
    }
    fn cx(&mut self, z: Complex<f64>) -> Complex<f64> {
        if self.stop() {
            return Complex::new(f64::NAN, f64::NAN);
        }
        self.evals += 1;
        self.f.complex(z)
    }

    /// Δarg of f along the straight segment z0 → z1, adaptively.
    fn turn(
        &mut self,
        z0: Complex<f64>,
        f0: Complex<f64>,
        z1: Complex<f64>,
        f1: Complex<f64>,
        depth: usize,
    ) -> Option<f64> {
        let d = (f1 / f0).arg();
        let ratio = f1.norm() / f0.norm();
        let smooth = d.abs() <= MAX_TURN && (0.25..=4.0).contains(&ratio);
        if smooth || (depth >= 14 && d.abs() < 0.5 * std::f64::consts::PI) {
            return d.is_finite().then_some(d);
        }
        if depth >= 14 || !d.is_finite() {
            return None;
        }
        let zm = 0.5 * (z0 + z1);
        let fm = self.cx(zm);
        if fm.norm() == 0.0 || !fm.norm().is_finite() {
            return None;
        }
        Some(self.turn(z0, f0, zm, fm, depth + 1)? + self.turn(zm, fm, z1, f1, depth + 1)?)
    }

    /// Number of roots in the rectangle [a, b] × [−h, h]; `fa`, `fb` are the real values.
    fn count(&mut self, a: f64, b: f64, fa: f64, fb: f64, h: f64) -> Option<i64> {
        let mut path = vec![Complex::new(b, 0.0)];
        let nv = 2usize;
        for k in 1..=nv {
            path.push(Complex::new(b, h * k as f64 / nv as f64));
        }
        let nt = (((b - a) / GRID).ceil() as usize).max(1);
        for k in 1..=nt {
            path.push(Complex::new(b - (b - a) * k as f64 / nt as f64, h));
        }
        for k in 1..=nv {
            path.push(Complex::new(a, h * (1.0 - k as f64 / nv as f64)));
        }
        let last = path.len() - 1;
        let mut total = 0.0;
        let mut z0 = path[0];
        let mut f0 = Complex::new(fb, 0.0);
        for (i, &z1) in path.iter().enumerate().skip(1) {
            let f1 = if i == last {
                Complex::new(fa, 0.0)
            } else {
                self.cx(z1)
            };
            if f1.norm() == 0.0 || !f1.norm().is_finite() {
                return None;
            }
            total += self.turn(z0, f0, z1, f1, 0)?;
            z0 = z1;
            f0 = f1;
        }
        let w = total / std::f64::consts::PI;
        ((w - w.round()).abs() < 0.05).then_some(w.round() as i64)
    }
}

/// Grid on [a, b] with spacing ≤ `step`, end values given.
fn grid<F: PhaseFunction>(
    c: &mut Counter<'_, F>,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    step: f64,
) -> (Vec<f64>, Vec<f64>) {
    let n = (((b - a) / step).ceil() as usize).max(1);
    let xs: Vec<f64> = (0..=n).map(|k| a + (b - a) * k as f64 / n as f64).collect();
    let fs: Vec<f64> = xs
        .iter()
        .enumerate()
        .map(|(k, &x)| {
            if k == 0 {
                fa
            } else if k == n {
                fb
            } else {
                c.re(x)
            }
        })
        .collect();
    (xs, fs)
}

/// Sign-change brackets of a sampled function (an exact zero makes a zero-width bracket).
fn brackets(xs: &[f64], fs: &[f64]) -> Vec<(f64, f64, f64, f64)> {
    let mut out = Vec::new();
    let last = xs.len() - 1;
    for (k, (x, f)) in xs.windows(2).zip(fs.windows(2)).enumerate() {
        let (f0, f1) = (f[0], f[1]);
        if f1 == 0.0 && k + 1 < last {
            out.push((x[1], x[1], 0.0, 0.0));
        } else if f0 != 0.0 && f1 != 0.0 && (f0 < 0.0) != (f1 < 0.0) {
            out.push((x[0], x[1], f0, f1));
        }
    }
    out
}

/// Moves an endpoint whose value is negligible a little outward (`outward` = ±1), so that
/// the counting contour does not pass through a root. Returns (x, f(x)).
fn clear_endpoint<F: PhaseFunction>(c: &mut Counter<'_, F>, x: f64, outward: f64) -> (f64, f64) {
    let mut x = x;
    let mut fx = c.re(x);
    let scale = fx.abs().max(c.re(x - outward * 0.25 * GRID).abs());
    for _ in 0..6 {
        if fx.abs() > 1e-6 * scale {
            break;
        }
        x = if outward > 0.0 {
            x + 0.077
        } else {
            (x - 0.077).max(0.5 * x)
        };
        fx = c.re(x);
    }
    (x, fx)
}

/// Finds every root of `f` in [lo, hi] (phase units, 0 < lo < hi), with a proof of count;
/// stops with [`SearchError::Cancelled`] soon after `cancel` is set (it is polled before
/// every evaluation).
pub(crate) fn find<F: PhaseFunction>(
    f: &F,
    lo: f64,
    hi: f64,
    cancel: &AtomicBool,
) -> Result<Found, SearchError> {
    let mut c = Counter {
        f,
        evals: 0,
        cancel,
        stopped: false,
    };
    let (a, fa) = clear_endpoint(&mut c, lo, -1.0);
    let (b, fb) = clear_endpoint(&mut c, hi, 1.0);
    let mut stack = vec![(a, b, fa, fb, GRID, 0usize)];
    let mut accepted = Vec::new();
    let mut off_axis = 0usize;
    while let Some((a, b, fa, fb, step, depth)) = stack.pop() {
        if c.stop() {
            return Err(SearchError::Cancelled);
        }
        let (xs, fs) = grid(&mut c, a, b, fa, fb, step);
        let br = brackets(&xs, &fs);
        let counted = c.count(a, b, fa, fb, HEIGHT);
        if c.stop() {
            return Err(SearchError::Cancelled);
        }
        if counted == Some(br.len() as i64) {
            accepted.extend(br);
            continue;
        }
        if depth >= MAX_DEPTH || xs.len() < 3 {
            // Last resort: a lower rectangle separates roots off the real axis.
            let low = c.count(a, b, fa, fb, HEIGHT / 64.0);
            if let (Some(hc), Some(lc)) = (counted, low)
                && lc == br.len() as i64
                && hc > lc
                && (hc - lc) % 2 == 0
            {
                off_axis += (hc - lc) as usize;
                accepted.extend(br);
                continue;
            }
            return Err(SearchError::Uncertified(SearchFailure {
                lo: a,
                hi: b,
                counted: counted.unwrap_or(-1),
                bracketed: br.len(),
            }));
        }
        // Split at the interior grid point nearest the middle whose value is not negligible.
        let scale = fs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mid = 0.5 * (a + b);
        let k = (1..xs.len() - 1)
            .filter(|&k| fs[k].abs() > 1e-6 * scale)
            .min_by(|&i, &j| (xs[i] - mid).abs().total_cmp(&(xs[j] - mid).abs()));
        match k {
            Some(k) => {
                stack.push((xs[k], b, fs[k], fb, step * 0.5, depth + 1));
                stack.push((a, xs[k], fa, fs[k], step * 0.5, depth + 1));
            }
            None => stack.push((a, b, fa, fb, step * 0.5, depth + 1)),
        }
    }
    let mut roots: Vec<f64> = accepted
        .into_iter()
        .map(|(x0, x1, f0, f1)| {
            if x0 == x1 {
                x0
            } else {
                // Full relative precision (the floor only matters at 0, never searched).
                brent(|x| c.re(x), [x0, x1], [f0, f1], f64::MIN_POSITIVE, 200).x
            }
        })
        .filter(|&x| x >= lo && x <= hi)
        .collect();
    if c.stop() {
        return Err(SearchError::Cancelled);
    }
    roots.sort_by(f64::total_cmp);
    roots.dedup();
    Ok(Found {
        roots,
        off_axis,
        evaluations: c.evals,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Cos;
    impl PhaseFunction for Cos {
        fn real(&self, x: f64) -> f64 {
            x.cos() * (-x.abs()).exp().max(1e-300) * 1e3
        }
        fn complex(&self, z: Complex<f64>) -> Complex<f64> {
            // e^{-z} is analytic and positive on the real axis (for z > 0).
            z.cos() * (-z).exp() * 1e3
        }
    }

    /// cos φ has roots (k + ½)π: the search finds exactly those in range.
    #[test]
    fn finds_cosine_roots() {
        let r = find(&Cos, 1.0, 20.0, &AtomicBool::new(false)).unwrap();
        let want: Vec<f64> = (0..6)
            .map(|k| (k as f64 + 0.5) * std::f64::consts::PI)
            .collect();
        assert_eq!(r.roots.len(), want.len());
        for (g, w) in r.roots.iter().zip(&want) {
            assert!((g - w).abs() < 1e-14 * w, "{g} vs {w}");
        }
    }

    struct Pair;
    impl PhaseFunction for Pair {
        fn real(&self, x: f64) -> f64 {
            (x - 3.0) * (x - 3.01) * (x - 7.0)
        }
        fn complex(&self, z: Complex<f64>) -> Complex<f64> {
            (z - 3.0) * (z - 3.01) * (z - 7.0)
        }
    }

    /// Two roots 0.01 apart share a grid cell: the count exposes them and the grid refines.
    #[test]
    fn close_pair_is_resolved() {
        let r = find(&Pair, 1.0, 10.0, &AtomicBool::new(false)).unwrap();
        assert_eq!(r.roots.len(), 3, "{:?}", r.roots);
        assert!((r.roots[0] - 3.0).abs() < 1e-14 && (r.roots[1] - 3.01).abs() < 1e-14);
    }

    /// A flag set before the call stops the search before its first evaluation.
    #[test]
    fn a_set_flag_cancels() {
        let r = find(&Cos, 1.0, 20.0, &AtomicBool::new(true));
        assert_eq!(r, Err(SearchError::Cancelled));
    }
}
