//! The planar two-link flexible arm by assumed modes (Maizza-Neto 1974, ch. II, written for
//! N modes per link): mass matrix M(q), stiffness K, gravity potential and its derivatives,
//! the generalized-force (input) matrix, and the linearization x' = A x + B u.
//!
//! Coordinates ξ = [θ1, θ2, q11..q1N, q21..q2N]; θ2 is measured from the ROOT tangent of
//! link 1 (sec. 2.1), so the elbow's relative rotation is θ2 − u1E'.
//!
//! The kinetic energy is a sum of squares and products of velocity-linear forms r·ξ̇
//! (rows `r` depending on q); M(q) is assembled as Σ c r rᵀ + c (r sᵀ + s rᵀ), which is
//! exactly its Hessian with respect to ξ̇ (the assembly, in basis form, is [`crate::model::arm::mass`]). The forms, in the frame of link 1 (a, b) and of
//! link 2 (P, Q), are
//!   a = −u1E θ̇1,  b = l1 θ̇1 + u̇1E              (elbow velocity),
//!   P = a c2 + b s2 − u2E ψ̇,  Q = −a s2 + b c2 + u̇2E + l2 ψ̇   (tip of link 2), ψ = θ1 + θ2.
//! The `Thesis` kinetic energy drops ½θ̇1²∫μ1u1², ½mj u1E²θ̇1², ½ψ̇²(∫μ2u2² + mp u2E²) and the
//! payload's rotary cross term, and puts the payload's rigid inertia JPOM = mp(l2 + lp/2)² +
//! Jxxp in the θ block and JP = mp(lp/2)² + Jxxp in the modal block, as the FORTRAN does.
//! M12 is always the corrected one (errata item 1). Units: those of the parameters (SI or
//! nondimensional); angles in radians.

use crate::error::ModelError;
use nalgebra::{DMatrix, DVector};

pub use crate::model::arm::mass::{MassScalar, MassSink};
pub use crate::model::arm::modal::TwoLink;

/// A linear time-invariant model x' = A x + B u with its operating point.
#[derive(Debug, Clone)]
pub struct Linear {
    /// State matrix, (4N+4) square.
    pub a: DMatrix<f64>,
    /// Input matrix, (4N+4) × 2 (shoulder, elbow torque).
    pub b: DMatrix<f64>,
    /// Mass matrix at the operating point.
    pub mass: DMatrix<f64>,
    /// Total stiffness (elastic plus gravity Hessian) at the operating point.
    pub stiffness: DMatrix<f64>,
}

impl TwoLink {
    /// Mass matrix M(ξ), (2N+2) square, symmetric [kg m² … kg]; depends on θ2 and the modal
    /// coordinates only. `xi` has length 2N + 2.
    pub fn mass_matrix(&self, xi: &[f64]) -> DMatrix<f64> {
        let n = self.dof();
        let mut m = DMatrix::zeros(n, n);
        self.expand_mass(&self.mass_coefficients(xi), m.as_mut_slice());
        if let Some(f) = &self.foreshortening {
            f.add_mass(xi, m.as_mut_slice());
        }
        m
    }

    /// Kinetic energy ½ ξ̇ᵀ M(ξ) ξ̇ [J].
    pub fn kinetic_energy(&self, xi: &[f64], xi_dot: &[f64]) -> f64 {
        let m = self.mass_matrix(xi);
        let v = DVector::from_column_slice(xi_dot);
        0.5 * v.dot(&(&m * &v))
    }

    /// Elastic stiffness K = diag(0, 0, kw11.., kw21..) [N m/rad, N/m].
    pub fn stiffness(&self) -> DMatrix<f64> {
        let mut k = DVector::zeros(self.dof());
        for (link, lm) in self.links.iter().enumerate() {
            for (i, kw) in lm.kw.iter().enumerate() {
                k[2 + link * self.n() + i] = *kw;
            }
        }
        DMatrix::from_diagonal(&k)
    }

    /// Potential energy V(ξ) = −g G(ξ) + ½ Σ kw q² [J] (zero for the straight hanging arm
    /// up to the constant −g G(0)).
    pub fn potential_energy(&self, xi: &[f64]) -> f64 {
        let x = DVector::from_column_slice(xi);
        let elastic = 0.5 * x.dot(&(self.stiffness() * &x));
        let g = self.params.gravity;
        let height: f64 = self
            .gravity
            .iter()
            .map(|t| {
                let (s, c) = t.angle_row.dot(&x).sin_cos();
                let short = t.quad.as_ref().map_or(0.0, |q| q.eval(xi).0);
                (t.amplitude - short) * c - t.force_row.dot(&x) * s
            })
            .sum();
        elastic - g * height
    }

    /// Gradient of the gravity potential ∂(−g G)/∂ξ [N m, N].
    pub fn gravity_gradient(&self, xi: &[f64]) -> DVector<f64> {
        let mut out = DVector::zeros(self.dof());
        self.gravity_gradient_add(xi, 1.0, out.as_mut_slice());
        out
    }

    /// out += scale · ∂(−g G)/∂ξ, without allocating (`out` of length 2N + 2).
    pub fn gravity_gradient_add(&self, xi: &[f64], scale: f64, out: &mut [f64]) {
        let g = self.params.gravity;
        if g == 0.0 {
            return;
        }
        let dot = |r: &DVector<f64>| r.iter().zip(xi).map(|(a, b)| a * b).sum::<f64>();
        for t in &self.gravity {
            let (s, c) = dot(&t.angle_row).sin_cos();
            let f = dot(&t.force_row);
            let mut amplitude = t.amplitude;
            if let Some(q) = &t.quad {
                let (half, v) = q.eval(xi);
                amplitude -= half;
                let n = q.matrix.nrows();
                for (o, vi) in out[q.offset..q.offset + n].iter_mut().zip(&v) {
                    *o += -g * scale * (-c * vi);
                }
            }
            let (ka, kf) = (-amplitude * s - f * c, -s);
            for ((o, a), b) in out.iter_mut().zip(&t.angle_row).zip(&t.force_row) {
                *o += -g * scale * (a * ka + b * kf);
            }
        }
    }

    /// Hessian of the gravity potential ∂²(−g G)/∂ξ² (the gravity stiffness).
    pub fn gravity_hessian(&self, xi: &[f64]) -> DMatrix<f64> {
        let x = DVector::from_column_slice(xi);
        let g = self.params.gravity;
        let n = self.dof();
        let mut h = DMatrix::zeros(n, n);
        for t in &self.gravity {
            let (s, c) = t.angle_row.dot(&x).sin_cos();
            let f = t.force_row.dot(&x);
            let mut amplitude = t.amplitude;
            if let Some(q) = &t.quad {
                let (half, v) = q.eval(xi);
                amplitude -= half;
                let nb = q.matrix.nrows();
                let mut qv = DVector::zeros(n);
                qv.rows_mut(q.offset, nb).copy_from_slice(&v[..nb]);
                let mut block = h.view_mut((q.offset, q.offset), (nb, nb));
                block -= &q.matrix * c;
                h.ger(s, &t.angle_row, &qv, 1.0);
                h.ger(s, &qv, &t.angle_row, 1.0);
            }
            h.ger(-amplitude * c + f * s, &t.angle_row, &t.angle_row, 1.0);
            h.ger(-c, &t.angle_row, &t.force_row, 1.0);
            h.ger(-c, &t.force_row, &t.angle_row, 1.0);
        }
        h * (-g)
    }

    /// The θ-block of the gravity Hessian at (θ1, θ2) [rad] with q = 0 [N m/rad], without
    /// allocating: the force rows of the height terms are modal, so only A cos φ r rᵀ stays.
    pub fn gravity_hessian_joints(&self, theta1: f64, theta2: f64) -> nalgebra::Matrix2<f64> {
        let g = self.params.gravity;
        let mut h = nalgebra::Matrix2::zeros();
        if g == 0.0 {
            return h;
        }
        for t in &self.gravity {
            let (r0, r1) = (t.angle_row[0], t.angle_row[1]);
            let k = -t.amplitude * (r0 * theta1 + r1 * theta2).cos();
            h += nalgebra::Matrix2::new(r0 * r0, r0 * r1, r1 * r0, r1 * r1) * k;
        }
        h * (-g)
    }

    /// Generalized forces per unit joint torque, (2N+2) × 2: the shoulder torque acts on θ1;
    /// the elbow torque on θ2 and, with the elbow reaction, −φ'1i(l1) on q1i.
    pub fn input_matrix(&self) -> DMatrix<f64> {
        let mut b = DMatrix::zeros(self.dof(), 2);
        b[(0, 0)] = 1.0;
        b[(1, 1)] = 1.0;
        if self.params.formulation.elbow_reaction {
            for (i, s) in self.links[0].slope.iter().enumerate() {
                b[(2 + i, 1)] = -s;
            }
        }
        b
    }

    /// Modal damping matrix C = diag(0, 0, 2 ζ_i sqrt(kw_i m_i)) (zero when undamped).
    pub fn damping(&self) -> DMatrix<f64> {
        let mut c = DVector::zeros(self.dof());
        let n = self.n();
        for (link, lm) in self.links.iter().enumerate() {
            for i in 0..n {
                let zeta = self
                    .params
                    .modal_damping
                    .get(link * n + i)
                    .copied()
                    .unwrap_or(0.0);
                c[2 + link * n + i] = 2.0 * zeta * (lm.kw[i] * lm.modal_mass).sqrt();
            }
        }
        DMatrix::from_diagonal(&c)
    }

    /// Linearization about (θ1, θ2) [rad] with q = 0 and zero rates: A = [[0, I], [−M⁻¹K,
    /// −M⁻¹C]], B = [[0], [M⁻¹ B_q]], K = elastic + gravity Hessian (eq. 2.38-2.40). The
    /// static gravity load is taken as held by the motors, as in the thesis.
    pub fn linearize(&self, theta1: f64, theta2: f64) -> Result<Linear, ModelError> {
        // At rest the second-order model is M, elastic + gravity Hessian, the modal damping
        // and Q: one assembly of A and B for both (crate::model::arm::rotating).
        self.second_order([theta1, theta2], [0.0, 0.0])
            .state_space(theta2)
    }

    /// Linearization at the scenario's operating point: (θ1, θ2) at rest, or about the steady
    /// rotation `arm.rate` ([`crate::model::arm::rotating`]).
    pub fn linearize_at_operating_point(&self) -> Result<Linear, ModelError> {
        let p = &self.params;
        self.linearize_moving([p.theta1, p.theta2], p.rate)
    }

    /// Undamped natural frequencies sqrt(eig(K, M)) at (θ1, θ2) [rad/s], ascending; rigid
    /// modes (no stiffness) give 0.
    pub fn natural_frequencies(&self, theta1: f64, theta2: f64) -> Result<Vec<f64>, ModelError> {
        let lin = self.linearize(theta1, theta2)?;
        // QZ keeps the rigid-body eigenvalues exactly 0 and resolves spectra spread over
        // many decades (stiff links); the arm's pencils are at most 18 x 18.
        let vals = crate::linalg::generalized_eigenvalues(&lin.stiffness, &lin.mass)?;
        let mut w: Vec<f64> = vals.iter().map(|v| v.re.max(0.0).sqrt()).collect();
        w.sort_by(f64::total_cmp);
        Ok(w)
    }

    /// Entry c of the encoder angle θr = θ2 − u1E' as a row over ξ (thesis eq. 4.26-4.29):
    /// 1 on θ2, −φ'1i(l1) on q1i, else 0.
    pub fn encoder_weight(&self, c: usize) -> f64 {
        let n = self.n();
        match c {
            1 => 1.0,
            c if (2..2 + n).contains(&c) => -self.links[0].slope[c - 2],
            _ => 0.0,
        }
    }
}
