//! Linearization of the two-link arm about a steady motion: the joints at (θ1, θ2) turning at
//! rates (θ̇1, θ̇2), the links straight (q = 0, q̇ = 0), and — for held (prescribed) joints —
//! the reduced model in which those joints' work coordinates follow their motion exactly.
//!
//! About (ξ0, ξ̇0) the equations M ξ̈ + h(ξ, ξ̇) + K ξ + g(ξ) + C ξ̇ = Q τ give, for a
//! perturbation δξ,
//!
//!   M δξ̈ + (C + ∂h/∂ξ̇) δξ̇ + (K + ∂g/∂ξ + ∂h/∂ξ) δξ = Q δτ,
//!
//! M and the gravity Hessian ∂g/∂ξ at ξ0. h is quadratic in ξ̇, so ∂h/∂ξ̇ (the gyroscopic
//! and Coriolis matrix) is a central difference of h in ξ̇ that is exact up to round-off;
//! ∂h/∂ξ (the centrifugal stiffness: spin softening, and with the `full` kinetic energy the
//! foreshortening's stiffening) is a central difference in ξ with one Richardson step,
//! truncation O(δ⁴) with δ = 1e-3 (relative), below 1e-10 relative for these polynomial and
//! trigonometric terms. As at rest (the thesis's convention), the static load of the operating
//! point — gravity across a link, or the centripetal load on link 2 when θ2 ≠ 0 — is taken as
//! held; at zero rate this is [`TwoLink::linearize`] exactly.
//!
//! A held joint j is the linear constraint Q[:, j]ᵀ ξ = its prescribed motion (its torque is
//! the Lagrange multiplier): θ1 for the shoulder; for the elbow θ2, or with the elbow reaction
//! the encoder angle θ2 − Σ φ'1i(l1) q1i. The held coordinate is eliminated, ξ = N η, and the
//! reduced model is Nᵀ M N η̈ + Nᵀ G N η̇ + Nᵀ K N η = 0. Units: those of the parameters;
//! angles in radians, rates in radians per time unit.

use crate::error::ModelError;
use crate::model::arm::twolink::{Linear, TwoLink};
use crate::sim::eom::Eom;
use nalgebra::{DMatrix, DVector};

/// The second-order model about a steady motion: M δξ̈ + G δξ̇ + K δξ = B δτ.
#[derive(Debug, Clone)]
pub struct SecondOrder {
    /// Mass matrix M.
    pub mass: DMatrix<f64>,
    /// Damping and gyroscopic matrix G = C + ∂h/∂ξ̇.
    pub gyroscopic: DMatrix<f64>,
    /// Stiffness K = elastic + gravity Hessian + ∂h/∂ξ.
    pub stiffness: DMatrix<f64>,
    /// Generalized forces per unit torque (the free joints' columns of Q).
    pub input: DMatrix<f64>,
    /// The coordinates of ξ kept (all, or all but the held joints).
    pub coordinates: Vec<usize>,
}

impl SecondOrder {
    /// x' = A x + B u with x = [coordinates, their rates]; an error when M is not positive
    /// definite.
    pub fn state_space(&self, theta2: f64) -> Result<Linear, ModelError> {
        let n = self.mass.nrows();
        let chol = self
            .mass
            .clone()
            .cholesky()
            .ok_or(ModelError::SingularMass { size: n, theta2 })?;
        let mk = chol.solve(&self.stiffness);
        let mg = chol.solve(&self.gyroscopic);
        let mb = chol.solve(&self.input);
        let m_in = self.input.ncols();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        let mut b = DMatrix::zeros(2 * n, m_in);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -mk[(i, j)];
                a[(n + i, n + j)] = -mg[(i, j)];
            }
            for j in 0..m_in {
                b[(n + i, j)] = mb[(i, j)];
            }
        }
        Ok(Linear {
            a,
            b,
            mass: self.mass.clone(),
            stiffness: self.stiffness.clone(),
        })
    }
}

impl TwoLink {
    /// The second-order model about the steady motion (θ, rate) with q = 0, all joints free
    /// (module doc) [rad, rad per time unit].
    pub fn second_order(&self, theta: [f64; 2], rate: [f64; 2]) -> SecondOrder {
        let n = self.dof();
        let mut xi = vec![0.0; n];
        xi[..2].copy_from_slice(&theta);
        let mut xi_dot = vec![0.0; n];
        xi_dot[..2].copy_from_slice(&rate);
        let mass = self.mass_matrix(&xi);
        let mut stiffness = self.stiffness() + self.gravity_hessian(&xi);
        let mut gyroscopic = self.damping();
        if rate != [0.0, 0.0] {
            let eom = Eom::new(self.clone());
            let h = |x: &[f64], v: &[f64]| eom.velocity_terms(x, v);
            // ∂h/∂ξ̇: exact central difference of a quadratic (any step; 1 keeps round-off low).
            for j in 0..n {
                let (mut p, mut m) = (xi_dot.clone(), xi_dot.clone());
                p[j] += 1.0;
                m[j] -= 1.0;
                let col = (h(&xi, &p) - h(&xi, &m)) * 0.5;
                let mut target = gyroscopic.column_mut(j);
                target += &col;
            }
            // ∂h/∂ξ: h does not depend on θ1; Richardson on the others.
            let lengths = [self.params.links[0].length, self.params.links[1].length];
            let nm = self.n();
            for j in 1..n {
                let scale = if j == 1 { 1.0 } else { lengths[(j - 2) / nm] };
                let d = |step: f64| -> DVector<f64> {
                    let (mut p, mut m) = (xi.clone(), xi.clone());
                    p[j] += step;
                    m[j] -= step;
                    (h(&p, &xi_dot) - h(&m, &xi_dot)) / (2.0 * step)
                };
                let delta = 1e-3 * scale;
                let col = (d(0.5 * delta) * 4.0 - d(delta)) / 3.0;
                let mut target = stiffness.column_mut(j);
                target += &col;
            }
        }
        SecondOrder {
            mass,
            gyroscopic,
            stiffness,
            input: self.input_matrix(),
            coordinates: (0..n).collect(),
        }
    }

    /// The linearization about the steady motion (θ, rate), all joints free (module doc);
    /// [`TwoLink::linearize`] at zero rate.
    pub fn linearize_moving(&self, theta: [f64; 2], rate: [f64; 2]) -> Result<Linear, ModelError> {
        if rate == [0.0, 0.0] {
            return self.linearize(theta[0], theta[1]);
        }
        self.second_order(theta, rate).state_space(theta[1])
    }

    /// The reduced second-order model with the joints `held` ([shoulder, elbow]) following
    /// their steady motion: held coordinates eliminated (module doc), inputs the free joints'.
    pub fn held_second_order(
        &self,
        theta: [f64; 2],
        rate: [f64; 2],
        held: [bool; 2],
    ) -> SecondOrder {
        let full = self.second_order(theta, rate);
        let n = self.dof();
        let q = self.input_matrix();
        // N: columns e_k − r_k e_j for each kept k (r = Q[:, j], r_j = 1), j the held ones.
        let kept: Vec<usize> = (0..n).filter(|&k| !(k < 2 && held[k])).collect();
        let mut basis = DMatrix::zeros(n, kept.len());
        for (c, &k) in kept.iter().enumerate() {
            basis[(k, c)] = 1.0;
            for j in (0..2).filter(|&j| held[j]) {
                basis[(j, c)] -= q[(k, j)];
            }
        }
        let project = |m: &DMatrix<f64>| basis.transpose() * m * &basis;
        let free: Vec<usize> = (0..2).filter(|&j| !held[j]).collect();
        let input = basis.transpose() * q.select_columns(free.iter());
        SecondOrder {
            mass: project(&full.mass),
            gyroscopic: project(&full.gyroscopic),
            stiffness: project(&full.stiffness),
            input,
            coordinates: kept,
        }
    }

    /// Natural frequencies [rad per time unit], ascending, of the model with the joints
    /// `held` about the steady motion (θ, rate): |Im λ| of its eigenvalues with Im λ ≥ 0, the
    /// rigid and diverging ones (Im λ = 0) as 0.
    pub fn held_frequencies(
        &self,
        theta: [f64; 2],
        rate: [f64; 2],
        held: [bool; 2],
    ) -> Result<Vec<f64>, ModelError> {
        let lin = self
            .held_second_order(theta, rate, held)
            .state_space(theta[1])?;
        let vals = crate::linalg::eigenvalues(&lin.a)?;
        let mut w: Vec<f64> = vals.iter().filter(|v| v.im >= 0.0).map(|v| v.im).collect();
        w.sort_by(f64::total_cmp);
        Ok(w)
    }

    /// Signed squared natural frequencies ω² [rad² per time unit²], ascending, of the model
    /// with the joints `held` at θ at rest: the eigenvalues of L⁻¹ K L⁻ᵀ (M = L Lᵀ, both
    /// symmetric), not rounded to zero, so that a sign change (buckling) is seen however
    /// small; absolute accuracy ~1e-16 of the largest.
    pub fn held_squared_frequencies(
        &self,
        theta: [f64; 2],
        held: [bool; 2],
    ) -> Result<Vec<f64>, ModelError> {
        let s = self.held_second_order(theta, [0.0, 0.0], held);
        let n = s.mass.nrows();
        let chol = s.mass.clone().cholesky().ok_or(ModelError::SingularMass {
            size: n,
            theta2: theta[1],
        })?;
        let l = chol.l();
        let x = l
            .solve_lower_triangular(&s.stiffness)
            .ok_or(ModelError::SingularMass {
                size: n,
                theta2: theta[1],
            })?;
        let c = l
            .solve_lower_triangular(&x.transpose())
            .ok_or(ModelError::SingularMass {
                size: n,
                theta2: theta[1],
            })?;
        let c = (&c + c.transpose()) * 0.5;
        let mut w: Vec<f64> = c.symmetric_eigenvalues().iter().copied().collect();
        w.sort_by(f64::total_cmp);
        Ok(w)
    }
}
