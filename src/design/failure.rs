//! Failure analysis of cross-joint feedback (Maizza-Neto 1974, end of sec. 4.11: "the
//! examples of rigid gains are stable even when the cross joint feedback gains are set to
//! zero individually or together"): each cross-joint gain k12 = K[0,1], k21 = K[1,0] and the
//! cross rate gains K[0, dof+1] (k18 with 2 modes per link), K[1, dof] (k27) is cut alone,
//! then all together, and the closed loop is recomputed. Poles in rad/s (units of w_d).

use super::{DesignError, gain_name};
use crate::linalg;
use crate::spectrum::{Pole, dominant_rows, max_re};
use nalgebra::DMatrix;
use serde::Serialize;

/// One failure case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailureCase {
    /// "none" (nominal), a gain name, or "all cross".
    pub cut: String,
    /// Names of the gains set to zero.
    pub gains: Vec<String>,
    /// All poles in the open left half-plane.
    pub stable: bool,
    /// Largest real part.
    pub max_re: f64,
    /// The dominant poles.
    pub dominant: Vec<Pole>,
}

/// The cross-joint gains (input, state), 0-based: k12, k21, and the cross rate gains.
pub fn cross_gains(dof: usize) -> [(usize, usize); 4] {
    [(0, 1), (1, 0), (0, dof + 1), (1, dof)]
}

/// The nominal loop, each cross gain cut alone, and all cut together (6 rows).
pub fn failure_analysis(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> Result<Vec<FailureCase>, DesignError> {
    let n = a.nrows();
    if !n.is_multiple_of(2) || k.nrows() < 2 || k.ncols() != n || b.ncols() != k.nrows() {
        return Err(DesignError::NotTwoInput {
            a: a.shape(),
            k: k.shape(),
        });
    }
    let cross = cross_gains(n / 2);
    let mut cases: Vec<(String, Vec<(usize, usize)>)> = vec![("none".into(), vec![])];
    for &(i, j) in &cross {
        cases.push((gain_name(i, j), vec![(i, j)]));
    }
    cases.push(("all cross".into(), cross.to_vec()));
    let mut out = Vec::with_capacity(cases.len());
    for (cut, list) in cases {
        let mut kc = k.clone();
        for &(i, j) in &list {
            kc[(i, j)] = 0.0;
        }
        let poles = linalg::eigenvalues(&(a + b * &kc))?;
        let mr = max_re(&poles);
        out.push(FailureCase {
            cut,
            gains: list.iter().map(|&(i, j)| gain_name(i, j)).collect(),
            stable: mr < 0.0,
            max_re: mr,
            dominant: dominant_rows(&poles),
        });
    }
    Ok(out)
}
