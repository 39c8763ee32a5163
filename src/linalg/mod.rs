//! The one bridge to faer: eigen-decompositions of general real matrices (right and left
//! vectors) and generalized eigenvalues, returned as nalgebra types, sorted and normalized
//! so that every result is deterministic.
//!
//! Ordering (spec/cli.md): by magnitude ascending; within a conjugate pair the eigenvalue
//! with positive imaginary part first; ties broken by real part. Right eigenvectors have
//! unit 2-norm and their largest-magnitude component real and positive.
//!
//! Eigenvalues alone of matrices up to order 48 (the arm's 12..36 states) come from the
//! allocation-free balancing + Hessenberg + Francis QR chain behind [`eigenvalues_in`]
//! (module `hqr`), with faer behind that.

mod hqr;

use nalgebra::{Complex, DMatrix};
use std::cell::RefCell;
use thiserror::Error;

pub use hqr::{EigenWorkspace, eigenvalues_in};

/// Complex double, the same type nalgebra and faer use.
pub type C64 = Complex<f64>;

/// Failures of the dense eigen solvers.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LinalgError {
    /// The matrix has a NaN or infinite entry.
    #[error("matrix has a non-finite entry at ({row}, {col})")]
    NonFinite { row: usize, col: usize },
    /// The matrix is not square, or two matrices disagree in size.
    #[error("dimension mismatch: {0}")]
    Dimension(DimensionError),
    /// faer's QR iteration did not converge.
    #[error("eigenvalue iteration did not converge")]
    NoConvergence,
    /// Left eigenvectors need a full set of right eigenvectors.
    #[error(
        "the eigenvector matrix is singular (condition {condition:.3e}): repeated or defective \
         eigenvalues near {near}"
    )]
    Defective { condition: f64, near: String },
    /// A linear system had a singular matrix.
    #[error("singular matrix: {what}")]
    Singular {
        /// Which matrix, e.g. "eigenvector matrix".
        what: &'static str,
    },
}

/// How matrix sizes disagree.
#[derive(Debug, Error, Clone, Copy, PartialEq)]
pub enum DimensionError {
    /// A square matrix was needed.
    #[error("expected a square matrix, got {rows}x{cols}")]
    NotSquare {
        /// Rows given.
        rows: usize,
        /// Columns given.
        cols: usize,
    },
    /// A and B of a pencil differ in size.
    #[error("A is {}x{}, B is {}x{}", a.0, a.1, b.0, b.1)]
    PencilSizes {
        /// Shape of A.
        a: (usize, usize),
        /// Shape of B.
        b: (usize, usize),
    },
}

/// Eigenvalues and right eigenvectors of a real square matrix, sorted (see module doc).
#[derive(Debug, Clone)]
pub struct Eigen {
    /// Eigenvalues λ_j, sorted.
    pub values: Vec<C64>,
    /// Column j is the unit right eigenvector v_j: A v_j = λ_j v_j.
    pub right: DMatrix<C64>,
}

/// Eigen-decomposition with left eigenvectors w_j (columns), scaled so that w_jᴴ v_k = δ_jk
/// and w_jᴴ A = λ_j w_jᴴ.
#[derive(Debug, Clone)]
pub struct EigenLR {
    /// Eigenvalues λ_j, sorted.
    pub values: Vec<C64>,
    /// Unit right eigenvectors, one per column.
    pub right: DMatrix<C64>,
    /// Left eigenvectors, one per column, biorthonormal to `right`.
    pub left: DMatrix<C64>,
}

fn check_square(a: &DMatrix<f64>) -> Result<(), LinalgError> {
    if a.nrows() != a.ncols() {
        return Err(LinalgError::Dimension(DimensionError::NotSquare {
            rows: a.nrows(),
            cols: a.ncols(),
        }));
    }
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            if !a[(i, j)].is_finite() {
                return Err(LinalgError::NonFinite { row: i, col: j });
            }
        }
    }
    Ok(())
}

fn to_faer(a: &DMatrix<f64>) -> faer::Mat<f64> {
    faer::Mat::<f64>::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

/// The deterministic order of eigenvalues: magnitude ascending (relative tie tolerance
/// 1e-9, far below any physical separation and far above round-off in conjugate pairs),
/// then imaginary part descending, then real part ascending.
pub fn eigen_order(a: &C64, b: &C64) -> std::cmp::Ordering {
    eigen_order_by(a, a.norm(), b, b.norm())
}

/// [`eigen_order`] with the magnitudes |a| = ma and |b| = mb given (computed once per value
/// by the caller: the same comparisons, without a `hypot` per comparison).
pub(crate) fn eigen_order_by(a: &C64, ma: f64, b: &C64, mb: f64) -> std::cmp::Ordering {
    let scale = ma.max(mb).max(1e-300);
    if (ma - mb).abs() > 1e-9 * scale {
        return ma.total_cmp(&mb);
    }
    if (a.im - b.im).abs() > 1e-9 * scale {
        return b.im.total_cmp(&a.im);
    }
    a.re.total_cmp(&b.re)
}

/// Diagonal scaling D (powers of 2, so D⁻¹ A D is exact in floating point) that balances
/// the off-diagonal row and column 1-norms of `a` (Parlett-Reinsch, LAPACK's gebal without
/// permutations). The arm's A + B K has ‖A‖ ≈ 4e5 for Example 3 (the stiffness of a badly
/// conditioned mass matrix in unbalanced state units) against ≈ 2e3 balanced.
pub fn balance(a: &DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut m = a.as_slice().to_vec();
    let mut d = vec![1.0f64; n];
    hqr::balance_in_place(n, &mut m, &mut d);
    d
}

/// D⁻¹ A D for the diagonal D of [`balance`].
pub fn scaled(a: &DMatrix<f64>, d: &[f64]) -> DMatrix<f64> {
    DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * d[j] / d[i])
}

/// Largest order for which eigenvalues go through module `hqr`; larger ones go to faer as
/// before (its blocked multishift QR is made for them). The arm has 4N + 4 ≤ 36 states at
/// N ≤ 8 modes per link.
const SMALL: usize = 48;

thread_local! {
    /// The workspace behind [`eigenvalues`], one per thread.
    static WORKSPACE: RefCell<EigenWorkspace> = RefCell::new(EigenWorkspace::new(0));
}

/// Sorted eigenvalues of a real square matrix.
///
/// Orders ≤ 48 (the arm's 12..36 states): balanced (exact in floating point: an SI arm's A
/// has entries from 1 to 1e10), then Hessenberg + Francis QR in a per-thread workspace, see
/// [`eigenvalues_in`] (benches/model.rs `closed_eigen*`, benches/locus.rs); faer takes
/// larger orders and any case where the QR iteration does not converge. Allocates only
/// the returned vector.
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<C64>, LinalgError> {
    let mut out = Vec::with_capacity(a.nrows());
    WORKSPACE.with(|ws| match ws.try_borrow_mut() {
        Ok(mut ws) => eigenvalues_in(&mut ws, a, &mut out),
        Err(_) => eigenvalues_in(&mut EigenWorkspace::new(a.nrows()), a, &mut out),
    })?;
    Ok(out)
}

/// Parts below 1e-12 of the spectral radius are round-off (the solvers' accuracy is
/// ε‖A‖ at best; a defective double eigenvalue at 0 splits by more): set them to 0, so an
/// undamped mode reads Re = 0 and the rigid-body poles sit exactly at the origin.
fn snap_to_spectrum(vals: &mut [C64]) {
    let radius = vals.iter().fold(0.0f64, |m, z| m.max(z.norm()));
    let tol = 1e-12 * radius;
    for z in vals.iter_mut() {
        let re = if z.re.abs() <= tol { 0.0 } else { z.re };
        let im = if z.im.abs() <= tol { 0.0 } else { z.im };
        *z = C64::new(re + 0.0, im + 0.0);
    }
}

/// Snap round-off imaginary parts of real eigenvalues to zero and turn -0.0 into 0.0.
fn clean(z: C64) -> C64 {
    let im = if z.im.abs() <= 1e-13 * z.norm().max(1e-300) {
        0.0
    } else {
        z.im
    };
    C64::new(z.re + 0.0, im + 0.0)
}

/// Normalize a vector to unit 2-norm with its largest component real and positive.
fn normalize(v: &mut [C64]) {
    let norm = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    if norm == 0.0 {
        return;
    }
    let mut big = C64::new(0.0, 0.0);
    for z in v.iter() {
        if z.norm() > big.norm() * (1.0 + 1e-9) {
            big = *z;
        }
    }
    let phase = if big.norm() > 0.0 {
        big.conj() / big.norm()
    } else {
        C64::new(1.0, 0.0)
    };
    for z in v.iter_mut() {
        *z = *z * phase / norm;
    }
}

/// Sorted eigenvalues and unit right eigenvectors of a real square matrix (balanced, then
/// faer `eigen`).
pub fn eigen(a: &DMatrix<f64>) -> Result<Eigen, LinalgError> {
    check_square(a)?;
    let n = a.nrows();
    if n == 0 {
        return Ok(Eigen {
            values: Vec::new(),
            right: DMatrix::zeros(0, 0),
        });
    }
    // Balanced first, as in `eigenvalues` (D⁻¹ A D is exact): an SI arm's A + B K spans ten
    // decades, and faer's unbalanced solve of Fig. 5.1's loop put its slowest pole 1e-6
    // (relative) off the balanced one. Eigenvectors of A are D times those of D⁻¹ A D.
    let d = balance(a);
    let fa = to_faer(&scaled(a, &d));
    let evd = fa.eigen().map_err(|_| LinalgError::NoConvergence)?;
    let s = evd.S();
    let u = evd.U();
    let mut order: Vec<usize> = (0..n).collect();
    let vals: Vec<C64> = (0..n).map(|j| clean(s[j])).collect();
    order.sort_by(|&i, &j| eigen_order(&vals[i], &vals[j]));
    let mut right = DMatrix::<C64>::zeros(n, n);
    let mut values = Vec::with_capacity(n);
    for (k, &j) in order.iter().enumerate() {
        values.push(vals[j]);
        let mut col: Vec<C64> = (0..n).map(|i| u[(i, j)] * d[i]).collect();
        normalize(&mut col);
        for i in 0..n {
            right[(i, k)] = col[i];
        }
    }
    Ok(Eigen { values, right })
}

/// Eigen-decomposition with left eigenvectors, computed as the rows of V⁻¹ (so that
/// WᴴV = I exactly to round-off). Fails with [`LinalgError::Defective`] when V is singular
/// to working precision (repeated eigenvalues without a full set of eigenvectors).
pub fn eigen_lr(a: &DMatrix<f64>) -> Result<EigenLR, LinalgError> {
    let Eigen { values, right } = eigen(a)?;
    let n = values.len();
    let svd = right.clone().svd(false, false);
    let smax = svd.singular_values.max();
    let smin = svd.singular_values.min();
    let condition = if smin > 0.0 {
        smax / smin
    } else {
        f64::INFINITY
    };
    if condition.is_nan() || condition >= 1e12 {
        // Name the closest pair of eigenvalues: that is where the defect sits.
        let mut best = (f64::INFINITY, 0usize, 0usize);
        for i in 0..n {
            for j in i + 1..n {
                let d = (values[i] - values[j]).norm();
                if d < best.0 {
                    best = (d, i, j);
                }
            }
        }
        let near = if n > 1 {
            format!("{} and {}", fmt_c(values[best.1]), fmt_c(values[best.2]))
        } else {
            "-".to_string()
        };
        return Err(LinalgError::Defective { condition, near });
    }
    let inv = right.clone().try_inverse().ok_or(LinalgError::Singular {
        what: "eigenvector matrix",
    })?;
    let left = inv.adjoint();
    Ok(EigenLR {
        values,
        right,
        left,
    })
}

/// Format a complex number as `re ± im j` with 6 significant digits.
pub fn fmt_c(z: C64) -> String {
    if z.im == 0.0 {
        format!("{:.6}", z.re)
    } else if z.im > 0.0 {
        format!("{:.6}+{:.6}j", z.re, z.im)
    } else {
        format!("{:.6}-{:.6}j", z.re, -z.im)
    }
}

/// Finite generalized eigenvalues λ of A x = λ B x (QZ through faer), sorted; eigenvalues
/// with |β| ≤ 1e-13·|α| (infinite) are dropped.
pub fn generalized_eigenvalues(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
) -> Result<Vec<C64>, LinalgError> {
    check_square(a)?;
    check_square(b)?;
    if a.nrows() != b.nrows() {
        return Err(LinalgError::Dimension(DimensionError::PencilSizes {
            a: a.shape(),
            b: b.shape(),
        }));
    }
    let n = a.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    let (fa, fb) = (to_faer(a), to_faer(b));
    let g = fa
        .generalized_eigen(&fb)
        .map_err(|_| LinalgError::NoConvergence)?;
    let (sa, sb) = (g.S_a(), g.S_b());
    let mut vals = Vec::with_capacity(n);
    for j in 0..n {
        let (alpha, beta): (C64, C64) = (sa[j], sb[j]);
        if beta.norm() > 1e-13 * alpha.norm() && beta.norm() > 0.0 {
            vals.push(clean(alpha / beta));
        }
    }
    vals.sort_by(eigen_order);
    Ok(vals)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two coupled damped oscillators (notes/crates.md 2.3): λ = -0.05 ± 1.731329j,
    /// -0.05 ± 0.998749j; the characteristic polynomial gives them analytically:
    /// λ² + 0.1λ + (2 ∓ 1) = 0.
    #[test]
    fn coupled_oscillators_left_and_right() {
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                0., 0., 1., 0., 0., 0., 0., 1., -2., 1., -0.1, 0., 1., -2., 0., -0.1,
            ],
        );
        let e = eigen_lr(&a).unwrap();
        let w1 = (1.0f64 - 0.0025).sqrt();
        let w3 = (3.0f64 - 0.0025).sqrt();
        let want = [
            C64::new(-0.05, w1),
            C64::new(-0.05, -w1),
            C64::new(-0.05, w3),
            C64::new(-0.05, -w3),
        ];
        for (g, w) in e.values.iter().zip(want) {
            assert!((g - w).norm() < 1e-12, "{g} vs {w}");
        }
        let ac = a.map(|x| C64::new(x, 0.0));
        for j in 0..4 {
            let v = e.right.column(j);
            let w = e.left.column(j);
            let lam = e.values[j];
            assert!((&ac * v - v * lam).norm() < 1e-12);
            assert!((w.adjoint() * &ac - w.adjoint() * lam).norm() < 1e-12);
            assert!((v.norm() - 1.0).abs() < 1e-14);
        }
        let wv = e.left.adjoint() * &e.right;
        assert!((wv - DMatrix::<C64>::identity(4, 4)).norm() < 1e-12);
    }

    /// K x = λ M x with K = [[2,-1],[-1,2]], M = diag(1,2): roots of 2λ² - 6λ + 3 = 0.
    #[test]
    fn generalized_matches_quadratic() {
        let k = DMatrix::from_row_slice(2, 2, &[2., -1., -1., 2.]);
        let m = DMatrix::from_row_slice(2, 2, &[1., 0., 0., 2.]);
        let v = generalized_eigenvalues(&k, &m).unwrap();
        let r = 3.0f64.sqrt();
        assert!((v[0].re - (3.0 - r) / 2.0).abs() < 1e-13);
        assert!((v[1].re - (3.0 + r) / 2.0).abs() < 1e-13);
    }

    /// A Jordan block has no left eigenvectors: the error names the repeated eigenvalue.
    #[test]
    fn defective_is_reported() {
        let a = DMatrix::from_row_slice(2, 2, &[0., 1., 0., 0.]);
        match eigen_lr(&a) {
            Err(LinalgError::Defective { .. }) => {}
            other => panic!("expected Defective, got {other:?}"),
        }
    }
}
