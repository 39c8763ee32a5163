//! Modal analysis of a closed loop A + B K (Maizza-Neto 1974, sec. 3.2 and 3.6): the pole
//! table, the mode-controllability matrix Pᵀ = Wᴴ B (3.4.3, rows p_iᵀ = w_iᴴ B, the thesis's
//! v_iᵀ B), eigenvalue condition numbers, and the pole sensitivities to the gains
//!   ∂λ_α/∂k_kj = (w_αᴴ b_k) v_jα / (w_αᴴ v_α)        (3.26-3.30, errata's 3.28)
//! with v_α the right and w_α the left eigenvector. A first-order "what if" for a gain change
//! (4.25) stands beside the exact recomputation (Tables 4.10a/b). Units: poles in rad/s (w_d),
//! sensitivities in pole units per gain unit.

use super::{DesignError, gain_name};
use crate::linalg::{self, C64, EigenLR};
use nalgebra::DMatrix;
use serde::Serialize;

/// Modal data of a closed loop.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    /// Eigen-decomposition of A + B K (sorted, biorthonormal left vectors).
    pub eigen: EigenLR,
    /// Mode-controllability matrix Pᵀ = Wᴴ B: row i, column k = w_iᴴ b_k (n × r).
    pub controllability: DMatrix<C64>,
    /// Eigenvalue condition numbers κ_i = ‖w_i‖ ‖v_i‖ / |w_iᴴ v_i| (1 for a normal matrix).
    pub condition: Vec<f64>,
}

impl ClosedLoop {
    /// Decompose A + B K. Fails (Defective) on repeated eigenvalues without a full set of
    /// eigenvectors: sensitivities are not defined there.
    pub fn new(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        k: &DMatrix<f64>,
    ) -> Result<ClosedLoop, DesignError> {
        if k.nrows() != b.ncols() || k.ncols() != a.nrows() {
            return Err(DesignError::GainShape {
                what: "gains",
                expected: (b.ncols(), a.nrows()),
                got: k.shape(),
            });
        }
        let eigen = linalg::eigen_lr(&(a + b * k))?;
        let bc = b.map(|x| C64::new(x, 0.0));
        let controllability = eigen.left.adjoint() * &bc;
        let condition = condition_numbers(&eigen);
        Ok(ClosedLoop {
            eigen,
            controllability,
            condition,
        })
    }

    /// Sorted closed-loop eigenvalues.
    pub fn values(&self) -> &[C64] {
        &self.eigen.values
    }

    /// ∂λ_pole/∂k[input, state] (all indices 0-based).
    pub fn sensitivity(&self, pole: usize, input: usize, state: usize) -> C64 {
        let v = self.eigen.right.column(pole);
        let w = self.eigen.left.column(pole);
        let whv = w.dotc(&v);
        self.controllability[(pole, input)] * v[state] / whv
    }

    /// Sensitivity table rows for `poles` × `gains` (0-based indices).
    pub fn table(&self, poles: &[usize], gains: &[(usize, usize)]) -> Vec<SensitivityEntry> {
        let mut out = Vec::with_capacity(poles.len() * gains.len());
        for &p in poles {
            let z = self.eigen.values[p];
            for &(i, j) in gains {
                let s = self.sensitivity(p, i, j);
                out.push(SensitivityEntry {
                    pole: p + 1,
                    pole_re: z.re,
                    pole_im: z.im,
                    gain: gain_name(i, j),
                    re: s.re + 0.0,
                    im: s.im + 0.0,
                });
            }
        }
        out
    }
}

/// κ_i = ‖w_i‖ ‖v_i‖ / |w_iᴴ v_i| for every eigenvalue.
fn condition_numbers(e: &EigenLR) -> Vec<f64> {
    (0..e.values.len())
        .map(|i| {
            let v = e.right.column(i);
            let w = e.left.column(i);
            w.norm() * v.norm() / w.dotc(&v).norm()
        })
        .collect()
}

/// One sensitivity (spec/cli.md `sensitivity` JSON shape).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensitivityEntry {
    /// 1-based index in the closed-loop pole table.
    pub pole: usize,
    /// The pole's real part.
    pub pole_re: f64,
    /// The pole's imaginary part.
    pub pole_im: f64,
    /// Gain name, `k17`.
    pub gain: String,
    /// Re ∂λ/∂k.
    pub re: f64,
    /// Im ∂λ/∂k.
    pub im: f64,
}

/// The default poles of a sensitivity table: the two lowest-magnitude poles with positive
/// imaginary part (0-based indices into the sorted spectrum).
pub fn default_poles(values: &[C64]) -> Vec<usize> {
    (0..values.len())
        .filter(|&i| values[i].im > 0.0)
        .take(2)
        .collect()
}

/// Every (input, state) with a nonzero gain.
pub fn nonzero_gains(k: &DMatrix<f64>) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for i in 0..k.nrows() {
        for j in 0..k.ncols() {
            if k[(i, j)] != 0.0 {
                out.push((i, j));
            }
        }
    }
    out
}

/// One pole under a gain change: first-order prediction and exact recomputation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WhatIf {
    /// 1-based index of the pole before the change.
    pub pole: usize,
    /// The pole before.
    pub before_re: f64,
    /// Imaginary part before.
    pub before_im: f64,
    /// λ + Σ ∂λ/∂k Δk, real part (Table 4.10a).
    pub predicted_re: f64,
    /// Imaginary part of the prediction.
    pub predicted_im: f64,
    /// The eigenvalue of the changed loop nearest the prediction (Table 4.10b).
    pub exact_re: f64,
    /// Its imaginary part.
    pub exact_im: f64,
}

/// "What if" the gains `changes` = [(input, state, new value)] (0-based) are set: for each
/// pole in `poles` (0-based), the first-order prediction and the recomputed eigenvalue.
pub fn what_if(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
    changes: &[(usize, usize, f64)],
    poles: &[usize],
) -> Result<Vec<WhatIf>, DesignError> {
    let cl = ClosedLoop::new(a, b, k)?;
    let mut k2 = k.clone();
    for &(i, j, v) in changes {
        if i >= k.nrows() || j >= k.ncols() {
            return Err(DesignError::NoSuchGain { input: i, state: j });
        }
        k2[(i, j)] = v;
    }
    let exact = linalg::eigenvalues(&(a + b * &k2))?;
    let mut out = Vec::with_capacity(poles.len());
    for &p in poles {
        if p >= cl.values().len() {
            return Err(DesignError::NoSuchPoleIndex { index: p });
        }
        let z = cl.values()[p];
        let mut pred = z;
        for &(i, j, v) in changes {
            pred += cl.sensitivity(p, i, j) * (v - k[(i, j)]);
        }
        let near = exact
            .iter()
            .copied()
            .min_by(|x, y| (x - pred).norm().total_cmp(&(y - pred).norm()))
            .unwrap_or(pred);
        out.push(WhatIf {
            pole: p + 1,
            before_re: z.re,
            before_im: z.im,
            predicted_re: pred.re,
            predicted_im: pred.im,
            exact_re: near.re,
            exact_im: near.im,
        });
    }
    Ok(out)
}

/// The relative accuracy an entry's finite difference must reach for the entry to count as
/// well conditioned (its estimated error ≤ this × |value|).
pub const FD_TRUST: f64 = 1e-7;

/// The separation a pole needs for its entries to count as well conditioned: its eigenvalue
/// round-off ε‖A+BK‖κ_p at most this × the distance to the nearest other pole.
pub const FD_SEPARATION: f64 = 1e-8;

/// The agreement asked of a well-conditioned entry: |fd − analytic| ≤ this × |analytic|.
pub const FD_AGREE: f64 = 1e-6;

/// A finite-difference check of one sensitivity ∂λ_p/∂k[input, state] (pole units per gain
/// unit), computed from eigenvalues alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FdCheck {
    /// The extrapolated central difference (real for a pole that is real and stays real).
    pub value: C64,
    /// Its estimated error relative to max(|value|, |analytic|), capped at 1 (no digits):
    /// the Richardson tableau's change at the kept entry (which grows with round-off once
    /// the step is too small, where the tableau stops).
    pub error: f64,
    /// |value − analytic| / max(|analytic|, |value|) (0 when both are 0; at most 2).
    pub rel_diff: f64,
    /// The first (largest) gain step, in gain units.
    pub step: f64,
    /// Well conditioned: the pole is separated (round-off ε‖A+BK‖κ_p ≤ [`FD_SEPARATION`] ×
    /// its gap, balanced matrix and vectors) and `error` ≤ [`FD_TRUST`], so the check can
    /// verify the analytic value to [`FD_AGREE`].
    pub conditioned: bool,
}

impl FdCheck {
    /// Well conditioned and agreeing with the analytic value to [`FD_AGREE`].
    pub fn ok(&self) -> bool {
        self.conditioned && self.rel_diff <= FD_AGREE
    }
}

/// The closed-loop eigenvalue of a perturbed loop that continues `lambda`: the nearest one
/// (among the real ones when `real`), with the distance from it to the nearest other
/// eigenvalue. None when a real pole has no real continuation (it turned complex).
fn track(vals: &[C64], lambda: C64, real: bool) -> Option<(C64, f64)> {
    let (idx, mu) = vals
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, z)| !real || z.im == 0.0)
        .min_by(|(_, x), (_, y)| (x - lambda).norm().total_cmp(&(y - lambda).norm()))?;
    let other = vals
        .iter()
        .enumerate()
        .filter(|&(i, _)| i != idx)
        .map(|(_, z)| (z - mu).norm())
        .fold(f64::INFINITY, f64::min);
    Some((mu, other))
}

impl ClosedLoop {
    /// Distance from pole `p` (0-based) to the nearest other closed-loop pole (∞ alone).
    pub fn gap(&self, p: usize) -> f64 {
        let z = self.eigen.values[p];
        self.eigen
            .values
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != p)
            .map(|(_, w)| (w - z).norm())
            .fold(f64::INFINITY, f64::min)
    }

    /// Finite-difference check of ∂λ_pole/∂k[input, state] (0-based) from the eigenvalues of
    /// A + B (K ± h e_input e_stateᵀ) alone (`a`, `b`, `k` the matrices this loop was built
    /// from). The step is chosen per entry: at most half the gain (absolute floor 1e-3 of the
    /// largest gain, or 1 without gains) and at most 1/8 of the gain change at which pole p
    /// would meet another pole q moving at its own first-order rate,
    /// |λ_p − λ_q| / |∂λ_p/∂k − ∂λ_q/∂k|, so the Taylor series of λ_p(k) converges fast over
    /// the step; then shrunk (÷4) until the perturbed pole — tracked to the nearest perturbed
    /// eigenvalue, a real pole among the real ones — moves by at most 1/8 of its gap and stays
    /// at least half the gap from every other eigenvalue. Central differences at h, h/2, …,
    /// h/512 are Richardson-extrapolated (Ridders' tableau, error ∝ h², h⁴, …); the entry with
    /// the smallest tableau change is kept.
    pub fn finite_difference(
        &self,
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        k: &DMatrix<f64>,
        pole: usize,
        input: usize,
        state: usize,
    ) -> Result<FdCheck, DesignError> {
        let n = self.eigen.values.len();
        if pole >= n {
            return Err(DesignError::NoSuchPoleIndex { index: pole });
        }
        if input >= k.nrows() || state >= k.ncols() {
            return Err(DesignError::NoSuchGain { input, state });
        }
        let lambda = self.eigen.values[pole];
        let real = lambda.im == 0.0;
        let analytic = self.sensitivity(pole, input, state);
        let gap = self.gap(pole);
        let radius = self
            .eigen
            .values
            .iter()
            .fold(0.0f64, |m, z| m.max(z.norm()));
        let gap = if gap.is_finite() {
            gap
        } else {
            radius.max(1.0)
        };
        // Gain change at which pole p would meet pole q, both moving at first-order rates.
        let mut h_meet = f64::INFINITY;
        for q in (0..n).filter(|&q| q != pole) {
            let ds = (analytic - self.sensitivity(q, input, state)).norm();
            if ds > 0.0 {
                h_meet = h_meet.min((self.eigen.values[q] - lambda).norm() / ds);
            }
        }
        let kmax = k.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let floor = if kmax > 0.0 { 1e-3 * kmax } else { 1.0 };
        let mut h = (0.5 * k[(input, state)].abs().max(floor)).min(h_meet / 8.0);
        if !(h > 0.0 && h.is_finite()) {
            // Two coinciding poles (h_meet = 0): no step resolves them; the entry will not
            // count as well conditioned (its gap is 0), the step only has to be usable.
            h = floor;
        }
        let a_cl = a + b * k;
        let near = |delta: f64| -> Result<Option<(C64, f64)>, DesignError> {
            let mut m = a_cl.clone();
            for r in 0..m.nrows() {
                m[(r, state)] += b[(r, input)] * delta;
            }
            Ok(track(&linalg::eigenvalues(&m)?, lambda, real))
        };
        // Shrink until the pole's shift is well inside its gap and tracking is unambiguous.
        let mut accepted = false;
        for _ in 0..60 {
            let ok = |t: Option<(C64, f64)>| {
                t.is_some_and(|(mu, other)| (mu - lambda).norm() <= gap / 8.0 && other >= gap / 2.0)
            };
            if ok(near(h)?) && ok(near(-h)?) {
                accepted = true;
                break;
            }
            h /= 4.0;
        }
        // Ridders: central differences at h / 2^i, extrapolated in h².
        const LEVELS: usize = 10;
        let mut tab = [[C64::new(0.0, 0.0); LEVELS]; LEVELS];
        let mut best = C64::new(0.0, 0.0);
        let mut best_err = f64::INFINITY;
        let mut hi = h;
        for i in 0..LEVELS {
            let (Some((p, _)), Some((m, _))) = (near(hi)?, near(-hi)?) else {
                break;
            };
            tab[i][0] = (p - m) / (2.0 * hi);
            if i == 0 {
                best = tab[0][0];
            }
            let mut f = 1.0;
            for j in 1..=i {
                f *= 4.0;
                tab[i][j] = (tab[i][j - 1] * f - tab[i - 1][j - 1]) / (f - 1.0);
                let e = (tab[i][j] - tab[i][j - 1])
                    .norm()
                    .max((tab[i][j] - tab[i - 1][j - 1]).norm());
                if e <= best_err {
                    best_err = e;
                    best = tab[i][j];
                }
            }
            if i > 0 && (tab[i][i] - tab[i - 1][i - 1]).norm() >= 2.0 * best_err {
                break;
            }
            hi /= 2.0;
        }
        if real {
            best.im = 0.0;
        }
        // Round-off of the eigenvalue: ε ‖D⁻¹(A+BK)D‖ κ_p of the balanced matrix the
        // eigenvalues are computed from (κ_p with the balanced vectors D w, D⁻¹ v).
        let d = linalg::balance(&a_cl);
        let norm = linalg::scaled(&a_cl, &d).norm();
        let (v, w) = (self.eigen.right.column(pole), self.eigen.left.column(pole));
        let vb: f64 = v.iter().zip(&d).map(|(x, s)| (x / *s).norm_sqr()).sum();
        let wb: f64 = w.iter().zip(&d).map(|(x, s)| (x * *s).norm_sqr()).sum();
        let roundoff = f64::EPSILON * norm * (vb * wb).sqrt() / w.dotc(&v).norm();
        let separated = roundoff <= FD_SEPARATION * gap;
        let denom = analytic.norm().max(best.norm());
        let error = if accepted && denom > 0.0 {
            (best_err / denom).min(1.0)
        } else {
            1.0
        };
        // NaN (an infinite tableau change) reads as "no digits".
        let error = if error.is_nan() { 1.0 } else { error };
        let rel_diff = if denom > 0.0 {
            (best - analytic).norm() / denom
        } else {
            0.0
        };
        Ok(FdCheck {
            value: best + C64::new(0.0, 0.0),
            error,
            rel_diff,
            step: h,
            conditioned: separated && error <= FD_TRUST,
        })
    }
}
