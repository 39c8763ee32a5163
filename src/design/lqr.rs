//! Continuous-time linear-quadratic regulator: minimize ∫ (xᵀQx + uᵀRu) dt for
//! x' = A x + B u. The stabilizing solution P of the algebraic Riccati equation
//!   AᵀP + PA − P B R⁻¹ Bᵀ P + Q = 0
//! comes from the stable invariant subspace of the Hamiltonian [[A, −BR⁻¹Bᵀ], [−Q, −Aᵀ]]
//! (its eigenvectors from linalg::eigen: P = X2 X1⁻¹), refined by Newton-Kleinman steps
//! (Lyapunov equations solved through their Kronecker form, for n ≤ 40). Sign convention of
//! the thesis: u = K x, so K = −R⁻¹BᵀP. Units: those of the model; Q and R as given.

use super::{DesignError, RiccatiFailure};
use crate::linalg::{self, C64};
use nalgebra::DMatrix;

/// Largest state dimension for which Newton-Kleinman refinement is done (n² unknowns).
const NEWTON_MAX_N: usize = 40;

/// An LQR design.
#[derive(Debug, Clone)]
pub struct Lqr {
    /// K = −R⁻¹BᵀP (r × n).
    pub gains: DMatrix<f64>,
    /// The stabilizing Riccati solution P (symmetric, n × n).
    pub riccati: DMatrix<f64>,
    /// ‖AᵀP + PA − PBR⁻¹BᵀP + Q‖_F / (‖Q‖_F + 2‖AᵀP‖_F + ‖PBR⁻¹BᵀP‖_F)
    /// ([`super::verify::riccati`]).
    pub residual: f64,
    /// Sorted closed-loop eigenvalues of A + B K.
    pub closed: Vec<C64>,
    /// Newton-Kleinman steps taken after the Hamiltonian solution.
    pub newton_steps: usize,
}

fn check(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<(), DesignError> {
    let (n, m) = (a.nrows(), b.ncols());
    let ok = a.is_square() && b.nrows() == n && q.shape() == (n, n) && r.shape() == (m, m);
    if !ok {
        return Err(DesignError::LqrShape {
            a: a.shape(),
            b: b.shape(),
            q: q.shape(),
            r: r.shape(),
        });
    }
    if (q - q.transpose()).norm() > 1e-12 * q.norm().max(1.0) {
        return Err(DesignError::NotSymmetric {
            what: "LQR weight Q",
        });
    }
    if (r - r.transpose()).norm() > 1e-12 * r.norm() {
        return Err(DesignError::NotSymmetric {
            what: "LQR weight R",
        });
    }
    Ok(())
}

/// Solve Acᵀ X + X Ac = −C (C symmetric) through the Kronecker form.
fn lyapunov(ac: &DMatrix<f64>, c: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = ac.nrows();
    let act = ac.transpose();
    let eye = DMatrix::<f64>::identity(n, n);
    // vec(Acᵀ X) = (I ⊗ Acᵀ) vec X;  vec(X Ac) = (Acᵀ ⊗ I) vec X (column-major vec).
    let big = eye.kronecker(&act) + act.kronecker(&eye);
    let rhs = nalgebra::DVector::from_iterator(n * n, c.iter().map(|x| -x));
    let x = big.lu().solve(&rhs)?;
    let x = DMatrix::from_column_slice(n, n, x.as_slice());
    Some((&x + x.transpose()) * 0.5)
}

/// LQR gains for u = K x. Fails when R is not positive definite or the Hamiltonian has
/// eigenvalues on the imaginary axis (not stabilizable / not detectable).
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<Lqr, DesignError> {
    check(a, b, q, r)?;
    let n = a.nrows();
    let rchol = r
        .clone()
        .cholesky()
        .ok_or(DesignError::NotPositiveDefinite {
            what: "LQR weight R",
        })?;
    let rinv_bt = rchol.solve(&b.transpose());
    let g = b * &rinv_bt;
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-&g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let e = linalg::eigen(&h)?;
    let radius = e
        .values
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max)
        .max(1e-300);
    let stable: Vec<usize> = (0..2 * n).filter(|&i| e.values[i].re < 0.0).collect();
    let on_axis = e
        .values
        .iter()
        .filter(|z| z.re.abs() <= 1e-10 * radius)
        .count();
    if stable.len() != n || on_axis > 0 {
        return Err(RiccatiFailure::NoSplit {
            stable: stable.len(),
            total: 2 * n,
            on_axis,
        }
        .into());
    }
    let x1 = DMatrix::from_fn(n, n, |i, j| e.right[(i, stable[j])]);
    let x2 = DMatrix::from_fn(n, n, |i, j| e.right[(n + i, stable[j])]);
    // P X1 = X2  ⇔  X1ᵀ Pᵀ = X2ᵀ.
    let pt = x1
        .transpose()
        .lu()
        .solve(&x2.transpose())
        .ok_or(RiccatiFailure::NotAGraph)?;
    let pc = pt.transpose();
    let p0 = pc.map(|z| z.re);
    let mut p = (&p0 + p0.transpose()) * 0.5;
    let mut rel = super::verify::riccati(a, &g, q, &p);
    let mut newton_steps = 0;
    if n <= NEWTON_MAX_N {
        for _ in 0..4 {
            if rel < 1e-14 {
                break;
            }
            let ac = a - &g * &p;
            let c = q + &p * &g * &p;
            let Some(next) = lyapunov(&ac, &c) else { break };
            let next_rel = super::verify::riccati(a, &g, q, &next);
            if next_rel.is_nan() || next_rel >= rel {
                break;
            }
            p = next;
            rel = next_rel;
            newton_steps += 1;
        }
    }
    let gains = -(&rinv_bt * &p);
    let closed = linalg::eigenvalues(&(a + b * &gains))?;
    if closed.iter().any(|z| z.re >= 0.0) {
        return Err(RiccatiFailure::Unstable {
            max_re: crate::spectrum::max_re(&closed),
        }
        .into());
    }
    Ok(Lqr {
        gains,
        riccati: p,
        residual: rel,
        closed,
        newton_steps,
    })
}
