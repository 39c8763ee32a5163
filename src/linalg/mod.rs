//! The one bridge to faer: eigen-decompositions of general real matrices (right and left
//! vectors) and generalized eigenvalues, returned as nalgebra types, sorted and normalized
//! so that every result is deterministic.
//!
//! Ordering (spec/cli.md): by magnitude ascending; within a conjugate pair the eigenvalue
//! with positive imaginary part first; ties broken by real part. Right eigenvectors have
//! unit 2-norm and their largest-magnitude component real and positive.
//!
//! Eigenvalues alone, of any order, come from the allocation-free balancing + Hessenberg +
//! Francis QR chain behind [`eigenvalues_in`] (module `hqr`): on the arm's closed loops it
//! takes about half the instructions of faer's `evd_real` with a reused work buffer, at
//! the same accuracy (module `hqr`'s doc has the figures). Eigenvectors (right, left) and
//! the generalized problem come from faer, on the balanced matrix too. Every path ends in
//! one clean-up rule (`tidy`): round-off parts snapped to 0, then the order above.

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
    NonFinite {
        /// Row index, 0-based.
        row: usize,
        /// Column index, 0-based.
        col: usize,
    },
    /// The matrix is not square, or two matrices disagree in size.
    #[error("dimension mismatch: {0}")]
    Dimension(DimensionError),
    /// The QR iteration (module `hqr` for eigenvalues, faer's for eigenvectors and QZ) did
    /// not converge.
    #[error("eigenvalue iteration did not converge")]
    NoConvergence,
    /// Left eigenvectors need a full set of right eigenvectors.
    #[error(
        "the eigenvector matrix is singular (condition {condition:.3e}): repeated or defective \
         eigenvalues near {near}"
    )]
    Defective {
        /// 2-norm condition number of the unit eigenvector matrix (of the balanced matrix).
        condition: f64,
        /// The closest pair of eigenvalues, formatted.
        near: String,
    },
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

/// The deterministic order of eigenvalues a, b with magnitudes |a| = ma, |b| = mb (given,
/// so that each is computed once): magnitude ascending (relative tie tolerance 1e-9, far
/// below any physical separation and far above round-off in conjugate pairs), then
/// imaginary part descending, then real part ascending.
fn eigen_order_by(a: &C64, ma: f64, b: &C64, mb: f64) -> std::cmp::Ordering {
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

thread_local! {
    /// The workspace behind [`eigenvalues`], one per thread.
    static WORKSPACE: RefCell<EigenWorkspace> = RefCell::new(EigenWorkspace::new(0));
}

/// Sorted eigenvalues of a real square matrix (in the matrix's units, 1/time for a state
/// matrix).
///
/// Balanced (exact in floating point: an SI arm's A has entries from 1 to 1e10), then
/// Hessenberg + Francis QR in a per-thread workspace, see [`eigenvalues_in`]
/// (benches/model.rs `closed_eigen*`, benches/locus.rs). Allocates only the returned vector.
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<C64>, LinalgError> {
    let mut out = Vec::with_capacity(a.nrows());
    WORKSPACE.with(|ws| match ws.try_borrow_mut() {
        Ok(mut ws) => eigenvalues_in(&mut ws, a, &mut out),
        Err(_) => eigenvalues_in(&mut EigenWorkspace::new(a.nrows()), a, &mut out),
    })?;
    Ok(out)
}

/// An eigenvalue with its magnitude and its index before sorting (scratch of [`tidy`]).
pub(crate) type Keyed = (C64, f64, usize);

/// The one clean-up rule of every eigenvalue this module returns. Real and imaginary parts
/// at most 1e-12 of the spectral radius are round-off (the solvers' accuracy is ε‖A‖ at
/// best; a defective double eigenvalue at 0 splits by more) and are set to 0, so an
/// undamped mode reads Re = 0, a real pole Im = 0 and the rigid-body poles sit exactly at
/// the origin; −0.0 becomes 0.0. Then `vals` is sorted by [`eigen_order_by`] (stable; each
/// magnitude computed once). `keyed` is scratch: on return `keyed[k].2` is the index,
/// before sorting, of `vals[k]` (to carry eigenvectors along).
pub(crate) fn tidy(vals: &mut [C64], keyed: &mut Vec<Keyed>) {
    let radius = vals.iter().fold(0.0f64, |m, z| m.max(z.norm()));
    let tol = 1e-12 * radius;
    let snap = |x: f64| if x.abs() <= tol { 0.0 } else { x + 0.0 };
    keyed.clear();
    keyed.extend(vals.iter().enumerate().map(|(k, z)| {
        let z = C64::new(snap(z.re), snap(z.im));
        (z, z.norm(), k)
    }));
    keyed.sort_by(|(a, ma, _), (b, mb, _)| eigen_order_by(a, *ma, b, *mb));
    for (v, (z, _, _)) in vals.iter_mut().zip(keyed.iter()) {
        *v = *z;
    }
}

/// Normalize a vector to unit 2-norm with its largest component real and positive; returns
/// the factor c of v ← c v (1 for a zero vector).
fn normalize(v: &mut [C64]) -> C64 {
    let norm = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    if norm == 0.0 {
        return C64::new(1.0, 0.0);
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
    phase / norm
}

/// The decomposition behind [`eigen`] and [`eigen_lr`], of the balanced D⁻¹ A D.
struct Balanced {
    /// Eigenvalues, tidied and sorted.
    values: Vec<C64>,
    /// Unit eigenvectors V_b of D⁻¹ A D, one column per eigenvalue, in that order.
    vectors: DMatrix<C64>,
    /// diag(D).
    scale: Vec<f64>,
}

/// [`Balanced`] through faer. Balancing first is exact and matters: an SI arm's A + B K
/// spans ten decades, and faer's unbalanced solve of Fig. 5.1's loop put its slowest pole
/// 1e-6 (relative) off the balanced one.
fn balanced_eigen(a: &DMatrix<f64>) -> Result<Balanced, LinalgError> {
    check_square(a)?;
    let n = a.nrows();
    if n == 0 {
        return Ok(Balanced {
            values: Vec::new(),
            vectors: DMatrix::zeros(0, 0),
            scale: Vec::new(),
        });
    }
    let d = balance(a);
    let evd = to_faer(&scaled(a, &d))
        .eigen()
        .map_err(|_| LinalgError::NoConvergence)?;
    let (s, u) = (evd.S(), evd.U());
    let mut values: Vec<C64> = (0..n).map(|j| s[j]).collect();
    let mut keyed = Vec::with_capacity(n);
    tidy(&mut values, &mut keyed);
    let mut vb = DMatrix::<C64>::zeros(n, n);
    for (col, &(_, _, j)) in vb.as_mut_slice().chunks_exact_mut(n).zip(&keyed) {
        for (i, z) in col.iter_mut().enumerate() {
            *z = u[(i, j)];
        }
        normalize(col);
    }
    Ok(Balanced {
        values,
        vectors: vb,
        scale: d,
    })
}

/// Right eigenvectors of A from those of D⁻¹ A D: v_j = c_j D v_bj, normalized as the module
/// doc says; returns them and the factors c_j.
fn unbalanced_right(vb: &DMatrix<C64>, d: &[f64]) -> (DMatrix<C64>, Vec<C64>) {
    let n = vb.nrows();
    let mut right = vb.clone();
    let factors = right
        .as_mut_slice()
        .chunks_exact_mut(n.max(1))
        .map(|col| {
            for (z, di) in col.iter_mut().zip(d) {
                *z *= *di;
            }
            normalize(col)
        })
        .collect();
    (right, factors)
}

/// Sorted eigenvalues (the matrix's units) and unit right eigenvectors of a real square
/// matrix, computed by faer on the balanced matrix and scaled back.
pub fn eigen(a: &DMatrix<f64>) -> Result<Eigen, LinalgError> {
    let Balanced {
        values,
        vectors,
        scale,
    } = balanced_eigen(a)?;
    let (right, _) = unbalanced_right(&vectors, &scale);
    Ok(Eigen { values, right })
}

/// Eigen-decomposition with left eigenvectors: the rows of V_b⁻¹ for the unit eigenvectors
/// V_b of the balanced D⁻¹ A D, mapped back (w_j = D⁻¹ w_bj / c̄_j for v_j = c_j D v_bj), so
/// that WᴴV = I to round-off without inverting the badly scaled V. The right vectors and
/// values are [`eigen`]'s. Fails with [`LinalgError::Defective`] when V_b is singular to
/// working precision (condition ≥ 1e12: repeated eigenvalues without a full set of
/// eigenvectors). Simon-Mitter's shifts, built on these vectors, keep Example 3's other
/// poles in place to 8e-13 relative (to 2.2e-12 with W = V⁻ᴴ of the unbalanced V).
pub fn eigen_lr(a: &DMatrix<f64>) -> Result<EigenLR, LinalgError> {
    let Balanced {
        values,
        vectors: vb,
        scale: d,
    } = balanced_eigen(a)?;
    let n = values.len();
    let svd = vb.clone().svd(false, false);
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
    let mut left = vb
        .clone()
        .try_inverse()
        .ok_or(LinalgError::Singular {
            what: "eigenvector matrix",
        })?
        .adjoint();
    let (right, factors) = unbalanced_right(&vb, &d);
    for (col, c) in left.as_mut_slice().chunks_exact_mut(n.max(1)).zip(&factors) {
        let cw = c.conj().inv();
        for (z, di) in col.iter_mut().zip(&d) {
            *z *= cw / *di;
        }
    }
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

/// Finite generalized eigenvalues λ of A x = λ B x (QZ through faer; units of A over those
/// of B), tidied and sorted as the module doc says; eigenvalues with |β| ≤ 1e-13·|α|
/// (infinite) are dropped.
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
    if n == 1 {
        // faer 0.24's QZ panics on a 1 x 1 pencil (its work buffer is sized for n ≥ 2).
        let (x, y) = (a[(0, 0)], b[(0, 0)]);
        if !(x.is_finite() && y.is_finite()) {
            return Err(LinalgError::NoConvergence);
        }
        return Ok(if y.abs() <= 1e-13 * x.abs() || y == 0.0 {
            Vec::new()
        } else {
            vec![C64::new(x / y, 0.0)]
        });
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
            vals.push(alpha / beta);
        }
    }
    tidy(&mut vals, &mut Vec::with_capacity(n));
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
