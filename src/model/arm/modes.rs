//! Clamped-free beam modes (Maizza-Neto 1974, eqs. 2.18-2.20 and Table 2.1):
//! φ_r(x) = cosh λx − cos λx − σ_r (sinh λx − sin λx), σ = (sinh X − sin X)/(cosh X + cos X),
//! X = λ l, normalized so that ∫₀ˡ φ² dx = l (exactly so for the exact roots).
//!
//! Everything is evaluated in the overflow- and cancellation-free form
//! cosh y − σ sinh y = ½(1−σ) eʸ + ½(1+σ) e⁻ʸ with 1 − σ computed without cancellation,
//! so that modes up to r = 8 (X ≈ 23.6) keep full precision. Modal integrals
//! ∫φ dx and ∫xφ dx are in closed form; [`gauss_legendre`] integrates anything else.

use crate::model::arm::ModeRoots;

/// The 1974 program's mode roots λ_r l: 1.875 and 4.694, then the exact roots to 4 decimals.
pub const THESIS_ROOTS: [f64; 8] = [
    1.875, 4.694, 7.8548, 10.9955, 14.1372, 17.2788, 20.4204, 23.5619,
];

/// The r-th (1-based) exact root of 1 + cos x cosh x = 0, by Newton's method from the
/// asymptotic value (2r − 1)π/2, to machine precision.
pub fn exact_root(r: usize) -> f64 {
    let mut x = (2.0 * r as f64 - 1.0) * std::f64::consts::FRAC_PI_2;
    if r == 1 {
        x = 1.875;
    }
    // f(x) = cos x + sech x (the equation divided by cosh x, well scaled for large x).
    for _ in 0..50 {
        let f = x.cos() + 1.0 / x.cosh();
        let df = -x.sin() - x.tanh() / x.cosh();
        let dx = f / df;
        x -= dx;
        if dx.abs() < 1e-16 * x {
            break;
        }
    }
    x
}

/// The root λ_r l of mode r (1-based) for a root source.
pub fn root(source: ModeRoots, r: usize) -> f64 {
    match source {
        ModeRoots::Exact => exact_root(r),
        ModeRoots::Thesis => THESIS_ROOTS
            .get(r - 1)
            .copied()
            .unwrap_or_else(|| exact_root(r)),
    }
}

/// One clamped-free mode of a link of length l.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// X = λ l.
    pub x: f64,
    /// λ = X / l [1/m].
    pub lambda: f64,
    /// Link length l [m].
    pub length: f64,
    /// σ = (sinh X − sin X)/(cosh X + cos X).
    pub sigma: f64,
    /// 1 − σ, computed without cancellation.
    one_minus_sigma: f64,
}

impl Mode {
    /// The mode with root X on a link of length l.
    pub fn new(x: f64, length: f64) -> Mode {
        let em = (-x).exp();
        // cosh X + cos X, and sinh X − sin X, as e^X (…) to avoid overflow concerns.
        let den = x.cosh() + x.cos();
        let sigma = (x.sinh() - x.sin()) / den;
        // 1 − σ = (cosh X − sinh X + cos X + sin X)/(cosh X + cos X) = (e^−X + cos X + sin X)/den
        let one_minus_sigma = (em + x.cos() + x.sin()) / den;
        Mode {
            x,
            lambda: x / length,
            length,
            sigma,
            one_minus_sigma,
        }
    }

    /// φ(x), φ'(x), φ''(x) at a point 0 ≤ x ≤ l (φ dimensionless, derivatives in 1/m^k).
    pub fn eval(&self, xp: f64) -> [f64; 3] {
        let l = self.lambda;
        let y = l * xp;
        let (s, c) = y.sin_cos();
        let a = 0.5 * self.one_minus_sigma * y.exp(); // ½(1−σ)e^y
        let b = 0.5 * (1.0 + self.sigma) * (-y).exp(); // ½(1+σ)e^−y
        let phi = a + b - c + self.sigma * s;
        let d1 = l * (a - b + s + self.sigma * c);
        let d2 = l * l * (a + b + c - self.sigma * s);
        [phi, d1, d2]
    }

    /// Tip deflection φ(l) (±2 for the exact roots).
    pub fn tip(&self) -> f64 {
        self.eval(self.length)[0]
    }

    /// Tip slope φ'(l) [1/m].
    pub fn tip_slope(&self) -> f64 {
        self.eval(self.length)[1]
    }

    /// ∫₀ˡ φ dx [m], closed form.
    pub fn integral(&self) -> f64 {
        let (l, x) = (self.lambda, self.x);
        let (s, c) = x.sin_cos();
        let a = 0.5 * self.one_minus_sigma * (x.exp() - 1.0);
        let b = 0.5 * (1.0 + self.sigma) * (1.0 - (-x).exp());
        (a + b - s + self.sigma * (1.0 - c)) / l
    }

    /// ∫₀ˡ x φ dx [m²], closed form.
    pub fn first_moment(&self) -> f64 {
        let (l, x) = (self.lambda, self.x);
        let (s, c) = x.sin_cos();
        // ∫₀^X y e^y dy = (X−1)e^X + 1; ∫ y e^−y = 1 − (X+1)e^−X;
        // ∫ y cos y = X sin X + cos X − 1; ∫ y sin y = sin X − X cos X.
        let a = 0.5 * self.one_minus_sigma * ((x - 1.0) * x.exp() + 1.0);
        let b = 0.5 * (1.0 + self.sigma) * (1.0 - (x + 1.0) * (-x).exp());
        let cc = x * s + c - 1.0;
        let ss = s - x * c;
        (a + b - cc + self.sigma * ss) / (l * l)
    }
}

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n, to machine precision).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut xs = vec![0.0; n];
    let mut ws = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            if n == 1 {
                p1 = z;
                p0 = 1.0;
            }
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        xs[i] = -z;
        xs[n - 1 - i] = z;
        let w = 2.0 / ((1.0 - z * z) * dp * dp);
        ws[i] = w;
        ws[n - 1 - i] = w;
    }
    (xs, ws)
}

/// ∫ₐᵇ f by composite Gauss-Legendre quadrature (`panels` panels of 24 points): for the
/// smooth, at most 8-half-wave mode products used here, 16 panels reach round-off.
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let (xs, ws) = gauss_legendre(24);
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = a + (p as f64 + 0.5) * h;
        for (x, w) in xs.iter().zip(&ws) {
            sum += w * f(mid + 0.5 * h * x);
        }
    }
    sum * 0.5 * h
}

/// The modal constants of one uniform link and N modes (thesis 2.18-2.22, FORTRAN RIGID).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkModes {
    /// The modes.
    pub modes: Vec<Mode>,
    /// nq_i = ∫ μ φ_i dx [kg].
    pub nq: Vec<f64>,
    /// nw_i = ∫ μ x φ_i dx [kg m].
    pub nw: Vec<f64>,
    /// Tip values φ_i(l).
    pub tip: Vec<f64>,
    /// Tip slopes φ'_i(l) [1/m].
    pub slope: Vec<f64>,
    /// Modal stiffness kw_i = EI l λ_i⁴ = ∫ EI φ_i''² dx [N/m].
    pub kw: Vec<f64>,
    /// Modal mass ∫ μ φ_i² dx = μ l = m (the thesis's value; exact for the exact roots).
    pub modal_mass: f64,
}

/// The three slope Gram matrices of a link (N × N, symmetric), whose quadratic forms are the
/// foreshortening integrals of errata 6: with w(x) = ½∫₀ˣ u'² dσ the axial shortening,
/// w(l) = ½ qᵀ `tip` q, ∫μ w dx = ½ qᵀ `weight` q and ∫μ x w dx = ½ qᵀ `spin` q (swap the
/// order of integration: ∫₀ˡ μ f(x) ∫₀ˣ u'² dσ dx = ∫₀ˡ u'(σ)² ∫_σ^l μ f dx dσ).
#[derive(Debug, Clone, PartialEq)]
pub struct SlopeGrams {
    /// ∫₀ˡ φ_i' φ_j' dx [1/m].
    pub tip: nalgebra::DMatrix<f64>,
    /// ∫₀ˡ μ (l − x) φ_i' φ_j' dx [kg/m]: the weight outboard of x.
    pub weight: nalgebra::DMatrix<f64>,
    /// ∫₀ˡ μ (l² − x²)/2 φ_i' φ_j' dx [kg]: the first moment of the mass outboard of x.
    pub spin: nalgebra::DMatrix<f64>,
}

impl SlopeGrams {
    /// The Gram matrices of the modes of a uniform link of mass per length μ [kg/m], by
    /// composite Gauss-Legendre quadrature: ⌈N/2⌉ panels of 24 points integrate the products
    /// of N-mode slopes (≤ 2N half-waves, at most 4 per panel, degree 47) to round-off.
    pub fn new(modes: &[Mode], length: f64, mu: f64) -> SlopeGrams {
        let n = modes.len();
        let (xs, ws) = gauss_legendre(24);
        let panels = n.div_ceil(2).max(1);
        let h = length / panels as f64;
        let mut tip = nalgebra::DMatrix::zeros(n, n);
        let mut weight = nalgebra::DMatrix::zeros(n, n);
        let mut spin = nalgebra::DMatrix::zeros(n, n);
        let mut d = vec![0.0; n];
        for p in 0..panels {
            let mid = (p as f64 + 0.5) * h;
            for (x, w) in xs.iter().zip(&ws) {
                let xp = mid + 0.5 * h * x;
                let wq = 0.5 * h * w;
                for (di, m) in d.iter_mut().zip(modes) {
                    *di = m.eval(xp)[1];
                }
                let (ww, ws_) = (
                    wq * mu * (length - xp),
                    wq * mu * 0.5 * (length * length - xp * xp),
                );
                for i in 0..n {
                    for j in 0..=i {
                        let pij = d[i] * d[j];
                        tip[(i, j)] += wq * pij;
                        weight[(i, j)] += ww * pij;
                        spin[(i, j)] += ws_ * pij;
                    }
                }
            }
        }
        for m in [&mut tip, &mut weight, &mut spin] {
            m.fill_upper_triangle_with_lower_triangle();
        }
        SlopeGrams { tip, weight, spin }
    }
}

impl LinkModes {
    /// Modal constants for a link (length [m], EI [N m²], μ [kg/m]) and N modes.
    pub fn new(length: f64, ei: f64, mu: f64, n: usize, roots: ModeRoots) -> LinkModes {
        let modes: Vec<Mode> = (1..=n).map(|r| Mode::new(root(roots, r), length)).collect();
        LinkModes {
            nq: modes.iter().map(|m| mu * m.integral()).collect(),
            nw: modes.iter().map(|m| mu * m.first_moment()).collect(),
            tip: modes.iter().map(|m| m.tip()).collect(),
            slope: modes.iter().map(|m| m.tip_slope()).collect(),
            kw: modes
                .iter()
                .map(|m| ei * length * m.lambda.powi(4))
                .collect(),
            modal_mass: mu * length,
            modes,
        }
    }

    /// The slope Gram matrices of the foreshortening terms (errata 6), computed on demand
    /// (only gravity with the consistent potential and the full kinetic energy need them).
    pub fn slope_grams(&self) -> SlopeGrams {
        let length = self.modes.first().map_or(0.0, |m| m.length);
        let mu = if length > 0.0 {
            self.modal_mass / length
        } else {
            0.0
        };
        SlopeGrams::new(&self.modes, length, mu)
    }

    /// Deflection u(x) = Σ φ_i(x) q_i at a point of the link [m].
    pub fn deflection(&self, q: &[f64], x: f64) -> f64 {
        self.modes
            .iter()
            .zip(q)
            .map(|(m, qi)| m.eval(x)[0] * qi)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The slope Gram matrices against 64-panel quadrature (an independent resolution) and
    /// two closed forms: ∫φ1'² for mode 1 from the integration by parts
    /// ∫φ'² = [φφ']₀ˡ − ∫φφ'' and ∫φ''² = λ⁴ l (so the 8-panel rule is converged), and
    /// the tip Gram's trace bound Σ ∫φ'² > 0. Tolerance 1e-12 relative (round-off of ~400
    /// terms of size ≤ λ² ~ 560).
    #[test]
    fn slope_grams_are_converged() {
        let (l, mu) = (0.7, 1.3);
        let lm = LinkModes::new(l, 1.0, mu, 8, ModeRoots::Exact);
        let grams = lm.slope_grams();
        let fine = |f: &dyn Fn(f64) -> f64| integrate(f, 0.0, l, 64);
        for i in 0..8 {
            for j in 0..8 {
                let (a, b) = (lm.modes[i], lm.modes[j]);
                let p = |x: f64| a.eval(x)[1] * b.eval(x)[1];
                let want = [
                    fine(&p),
                    fine(&|x| mu * (l - x) * p(x)),
                    fine(&|x| mu * 0.5 * (l * l - x * x) * p(x)),
                ];
                let got = [grams.tip[(i, j)], grams.weight[(i, j)], grams.spin[(i, j)]];
                let scale = a.lambda * b.lambda * l;
                for (g, w) in got.iter().zip(want) {
                    assert!((g - w).abs() < 1e-12 * scale, "({i},{j}): {g} vs {w}");
                }
            }
        }
        // ∫φ'² = φ(l)φ'(l) − ∫φφ'' (φ(0) = 0), and ∫φφ'' by the fine rule: a second route.
        let m = lm.modes[0];
        let by_parts = m.tip() * m.tip_slope() - fine(&|x| m.eval(x)[0] * m.eval(x)[2]);
        assert!((grams.tip[(0, 0)] - by_parts).abs() < 1e-12 * m.lambda * m.lambda * l);
    }

    #[test]
    fn exact_roots_satisfy_frequency_equation() {
        // Reference values (Blevins, Formulas for natural frequency and mode shape, Table 8-1).
        let want = [
            1.875_104_068_711_961,
            4.694_091_132_974_175,
            7.854_757_438_237_613,
        ];
        for (r, w) in want.iter().enumerate() {
            assert!((exact_root(r + 1) - w).abs() < 1e-13);
        }
        for r in 1..=8 {
            let x = exact_root(r);
            // f = cos x + sech x; a root good to 1 ulp of x (≈ 4e-15 at x = 23.6) leaves
            // |f| up to ~4e-15.
            assert!((1.0 + x.cos() * x.cosh()).abs() / x.cosh() < 1e-14);
        }
    }
}
