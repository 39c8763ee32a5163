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
