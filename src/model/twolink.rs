//! The planar two-link flexible arm by assumed modes (Maizza-Neto 1974, ch. II, written for
//! N modes per link): mass matrix M(q), stiffness K, gravity potential and its derivatives,
//! the generalized-force (input) matrix, and the linearization x' = A x + B u.
//!
//! Coordinates ξ = [θ1, θ2, q11..q1N, q21..q2N]; θ2 is measured from the ROOT tangent of
//! link 1 (sec. 2.1), so the elbow's relative rotation is θ2 − u1E'.
//!
//! The kinetic energy is a sum of squares and products of velocity-linear forms r·ξ̇
//! (rows `r` depending on q); M(q) is assembled as Σ c r rᵀ + c (r sᵀ + s rᵀ), which is
//! exactly its Hessian with respect to ξ̇. The forms, in the frame of link 1 (a, b) and of
//! link 2 (P, Q), are
//!   a = −u1E θ̇1,  b = l1 θ̇1 + u̇1E              (elbow velocity),
//!   P = a c2 + b s2 − u2E ψ̇,  Q = −a s2 + b c2 + u̇2E + l2 ψ̇   (tip of link 2), ψ = θ1 + θ2.
//! The `Thesis` kinetic energy drops ½θ̇1²∫μ1u1², ½mj u1E²θ̇1², ½ψ̇²(∫μ2u2² + mp u2E²) and the
//! payload's rotary cross term, and puts the payload's rigid inertia JPOM = mp(l2 + lp/2)² +
//! Jxxp in the θ block and JP = mp(lp/2)² + Jxxp in the modal block, as the FORTRAN does.
//! M12 is always the corrected one (errata item 1). Units: those of the parameters (SI or
//! nondimensional); angles in radians.

use crate::error::ModelError;
use crate::model::arm::{ArmParams, KineticEnergy};
use crate::model::modes::LinkModes;
use nalgebra::{DMatrix, DVector};
use std::ops::{Add, Mul, Neg, Sub};

/// The arithmetic the mass-matrix assembly needs: `f64`, and the forward-mode dual numbers
/// of the simulator (so that ∂M/∂ξ comes from the very code that builds M).
pub trait MassScalar:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// A constant (zero derivative part).
    fn cst(x: f64) -> Self;
    /// (sin x, cos x).
    fn sin_cos(self) -> (Self, Self);
    /// Exactly zero, derivative parts included (terms with a zero factor are skipped).
    fn is_zero(self) -> bool;
}

impl MassScalar for f64 {
    fn cst(x: f64) -> f64 {
        x
    }
    fn sin_cos(self) -> (f64, f64) {
        f64::sin_cos(self)
    }
    fn is_zero(self) -> bool {
        self == 0.0
    }
}

/// A consumer of the mass-matrix terms of [`TwoLink::assemble_mass`].
pub trait MassSink<T> {
    /// M += c r sᵀ (r, s of length 2N + 2).
    fn outer(&mut self, c: T, r: &[T], s: &[T]);
    /// M_ii += v.
    fn diag(&mut self, i: usize, v: T);
}

/// The sink that accumulates M itself.
struct MatrixSink(DMatrix<f64>);

impl MassSink<f64> for MatrixSink {
    fn outer(&mut self, c: f64, r: &[f64], s: &[f64]) {
        // Same operation order as nalgebra's `ger`: m_ij += (c s_j) r_i.
        for (j, sj) in s.iter().enumerate() {
            let v = c * sj;
            if v != 0.0 {
                for (i, ri) in r.iter().enumerate() {
                    self.0[(i, j)] += v * ri;
                }
            }
        }
    }
    fn diag(&mut self, i: usize, v: f64) {
        self.0[(i, i)] += v;
    }
}

/// Σ_k c_k · ρ_k over rows, elementwise.
fn comb<T: MassScalar>(terms: &[(&Vec<T>, T)]) -> Vec<T> {
    let n = terms.first().map(|t| t.0.len()).unwrap_or(0);
    (0..n)
        .map(|i| {
            let mut acc = terms[0].0[i] * terms[0].1;
            for (r, c) in &terms[1..] {
                acc = acc + r[i] * *c;
            }
            acc
        })
        .collect()
}

/// Σ a_i x_i with constant a.
fn dot_t<T: MassScalar>(a: &[f64], x: &[T]) -> T {
    a.iter()
        .zip(x)
        .fold(T::cst(0.0), |acc, (ai, xi)| acc + T::cst(*ai) * *xi)
}

/// A two-link arm with its modal constants precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoLink {
    /// The physical parameters.
    pub params: ArmParams,
    /// Modal constants of link 1 and link 2.
    pub links: [LinkModes; 2],
}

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

/// One term A cos φ − F sin φ of the gravity height function, φ = rφ·ξ, F = r_F·ξ.
struct CosTerm {
    amplitude: f64,
    angle_row: DVector<f64>,
    force_row: DVector<f64>,
}

impl TwoLink {
    /// Precompute the modal constants of both links.
    pub fn new(params: ArmParams) -> TwoLink {
        let n = params.modes_per_link;
        let roots = params.formulation.mode_roots;
        let mk = |i: usize| {
            let l = &params.links[i];
            LinkModes::new(l.length, l.ei, l.mass_per_length, n, roots)
        };
        let links = [mk(0), mk(1)];
        TwoLink { params, links }
    }

    /// Number of generalized coordinates 2N + 2.
    pub fn dof(&self) -> usize {
        self.params.dof()
    }

    fn n(&self) -> usize {
        self.params.modes_per_link
    }

    /// A row vector with `values` placed on the modal coordinates of `link` (0 or 1).
    fn modal_row(&self, link: usize, values: &[f64]) -> DVector<f64> {
        let mut r = DVector::zeros(self.dof());
        let off = 2 + link * self.n();
        for (i, v) in values.iter().enumerate() {
            r[off + i] = *v;
        }
        r
    }

    fn unit(&self, i: usize) -> DVector<f64> {
        let mut r = DVector::zeros(self.dof());
        r[i] = 1.0;
        r
    }

    /// Modal coordinates of link 1 and link 2 within ξ.
    fn split<'a, T>(&self, xi: &'a [T]) -> (&'a [T], &'a [T]) {
        let n = self.n();
        (&xi[2..2 + n], &xi[2 + n..2 + 2 * n])
    }

    /// Mass matrix M(ξ), (2N+2) square, symmetric [kg m² … kg]; depends on θ2 and the modal
    /// coordinates only. `xi` has length 2N + 2.
    pub fn mass_matrix(&self, xi: &[f64]) -> DMatrix<f64> {
        let n = self.dof();
        let mut sink = MatrixSink(DMatrix::zeros(n, n));
        self.assemble_mass(xi, &mut sink);
        sink.0
    }

    /// The mass-matrix assembly over any [`MassScalar`], fed term by term to a [`MassSink`]:
    /// the same code gives M (f64), and with forward-mode dual numbers ∂M/∂ξ, Ṁ ξ̇ or
    /// ∂(ξ̇ᵀMξ̇)/∂ξ exactly (the simulator's Christoffel terms). Every term is
    /// `c r sᵀ` (rows r, s over ξ) or a diagonal entry.
    pub fn assemble_mass<T: MassScalar, S: MassSink<T>>(&self, xi: &[T], sink: &mut S) {
        let p = &self.params;
        let [k1, k2] = &self.links;
        let [l1p, l2p] = p.links;
        let (l1, l2) = (l1p.length, l2p.length);
        let (m1, m2, mj, mp) = (l1p.mass(), l2p.mass(), p.joint_mass, p.payload.mass);
        let full = p.formulation.kinetic_energy == KineticEnergy::Full;
        let c = T::cst;
        let (s2, c2) = xi[1].sin_cos();
        let (q1, q2) = self.split(xi);
        let w = dot_t(&k1.tip, q1);
        let u2e = dot_t(&k2.tip, q2);
        let beta = dot_t(&k2.slope, q2);
        let s2int = dot_t(&k2.nq, q2);

        let e1 = self.unit_t::<T>(0);
        let psi = comb(&[(&e1, c(1.0)), (&self.unit_t(1), c(1.0))]);
        let a = comb(&[(&e1, -w)]);
        let b = comb(&[(&e1, c(l1)), (&self.modal_row_t(0, &k1.tip), c(1.0))]);
        let nw1 = self.modal_row_t::<T>(0, &k1.nw);
        let nw2 = self.modal_row_t::<T>(1, &k2.nw);
        let u2dot = self.modal_row_t::<T>(1, &k2.tip);
        let betar = self.modal_row_t::<T>(1, &k2.slope);
        let s2dot = self.modal_row_t::<T>(1, &k2.nq);

        let add = |m: &mut S, c: T, r: &[T]| {
            if !c.is_zero() {
                m.outer(c, r, r);
            }
        };
        let sym = |m: &mut S, c: T, r: &[T], s: &[T]| {
            if !c.is_zero() {
                m.outer(c, r, s);
                m.outer(c, s, r);
            }
        };
        let sq = |q: &[T]| q.iter().fold(c(0.0), |acc, x| acc + *x * *x);
        let (q1sq, q2sq) = (sq(q1), sq(q2));
        let zero = c(0.0);

        // Link 1 and the shoulder motor rotor.
        let i1 = c(l1p.root_inertia() + p.motor_inertia) + if full { c(m1) * q1sq } else { zero };
        add(sink, i1, &e1);
        sym(sink, c(1.0), &e1, &nw1);
        for i in 0..self.n() {
            sink.diag(2 + i, c(k1.modal_mass));
            sink.diag(2 + self.n() + i, c(k2.modal_mass));
        }
        // Elbow lumped mass.
        add(sink, c(mj), &b);
        if full {
            add(sink, c(mj), &a);
        }
        // Link 2.
        add(sink, c(m2), &a);
        add(sink, c(m2), &b);
        add(
            sink,
            c(l2p.root_inertia()) + if full { c(m2) * q2sq } else { zero },
            &psi,
        );
        sym(sink, c(1.0), &psi, &nw2);
        let ca = comb(&[(&a, c2), (&b, s2)]);
        let cb = comb(&[(&a, -s2), (&b, c2)]);
        sym(sink, -s2int, &ca, &psi);
        sym(
            sink,
            c(1.0),
            &cb,
            &comb(&[(&s2dot, c(1.0)), (&psi, c(0.5 * m2 * l2))]),
        );
        // Payload: translation of the tip of link 2 ...
        let pr = comb(&[(&ca, c(1.0)), (&psi, -u2e)]);
        let qr = comb(&[(&cb, c(1.0)), (&u2dot, c(1.0)), (&psi, c(l2))]);
        add(sink, c(mp), &pr);
        add(sink, c(mp), &qr);
        // ... and its rotation and centre-of-mass offset.
        let pay = p.payload;
        let d = pay.offset();
        if full {
            let phip = comb(&[(&psi, c(1.0)), (&betar, c(1.0))]);
            let (sb, cbeta) = beta.sin_cos();
            let e = comb(&[(&pr, -sb), (&qr, cbeta)]);
            sym(sink, c(mp * d), &phip, &e);
            add(sink, c(pay.inertia + mp * d * d), &phip);
        } else {
            add(sink, c(-mp) * u2e * u2e, &psi);
            add(sink, c(mp * (2.0 * l2 * d + d * d) + pay.inertia), &psi);
            add(sink, c(pay.tip_inertia()), &betar);
        }
    }

    fn unit_t<T: MassScalar>(&self, i: usize) -> Vec<T> {
        let mut r = vec![T::cst(0.0); self.dof()];
        r[i] = T::cst(1.0);
        r
    }

    fn modal_row_t<T: MassScalar>(&self, link: usize, values: &[f64]) -> Vec<T> {
        let mut r = vec![T::cst(0.0); self.dof()];
        let off = 2 + link * self.n();
        for (i, v) in values.iter().enumerate() {
            r[off + i] = T::cst(*v);
        }
        r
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

    /// The height function G(ξ) = Σ m X as a sum of `A cos φ − F sin φ` terms, so that the
    /// gravity potential is −g G (gravity along inertial +X; θ = 0 hangs down).
    fn gravity_terms(&self) -> Vec<CosTerm> {
        let p = &self.params;
        let [k1, k2] = &self.links;
        let [l1p, l2p] = p.links;
        let (l1, l2) = (l1p.length, l2p.length);
        let mp = p.payload.mass;
        let m_elbow = p.joint_mass + l2p.mass() + mp;
        let e1 = self.unit(0);
        let psi = &e1 + self.unit(1);
        let f1: Vec<f64> = k1
            .nq
            .iter()
            .zip(&k1.tip)
            .map(|(nq, t)| nq + m_elbow * t)
            .collect();
        let f2: Vec<f64> = k2
            .nq
            .iter()
            .zip(&k2.tip)
            .map(|(nq, t)| nq + mp * t)
            .collect();
        let mut terms = vec![
            CosTerm {
                amplitude: 0.5 * l1p.mass() * l1 + m_elbow * l1,
                angle_row: e1,
                force_row: self.modal_row(0, &f1),
            },
            CosTerm {
                amplitude: 0.5 * l2p.mass() * l2 + mp * l2,
                angle_row: psi.clone(),
                force_row: self.modal_row(1, &f2),
            },
        ];
        let d = p.payload.offset();
        if mp * d != 0.0 {
            terms.push(CosTerm {
                amplitude: mp * d,
                angle_row: psi + self.modal_row(1, &k2.slope),
                force_row: DVector::zeros(self.dof()),
            });
        }
        terms
    }

    /// Potential energy V(ξ) = −g G(ξ) + ½ Σ kw q² [J] (zero for the straight hanging arm
    /// up to the constant −g G(0)).
    pub fn potential_energy(&self, xi: &[f64]) -> f64 {
        let x = DVector::from_column_slice(xi);
        let elastic = 0.5 * x.dot(&(self.stiffness() * &x));
        let g = self.params.gravity;
        let height: f64 = self
            .gravity_terms()
            .iter()
            .map(|t| {
                let (s, c) = t.angle_row.dot(&x).sin_cos();
                t.amplitude * c - t.force_row.dot(&x) * s
            })
            .sum();
        elastic - g * height
    }

    /// Gradient of the gravity potential ∂(−g G)/∂ξ [N m, N].
    pub fn gravity_gradient(&self, xi: &[f64]) -> DVector<f64> {
        let x = DVector::from_column_slice(xi);
        let g = self.params.gravity;
        let mut out = DVector::zeros(self.dof());
        for t in self.gravity_terms() {
            let (s, c) = t.angle_row.dot(&x).sin_cos();
            let f = t.force_row.dot(&x);
            out += &t.angle_row * (-t.amplitude * s - f * c) + &t.force_row * (-s);
        }
        out * (-g)
    }

    /// Hessian of the gravity potential ∂²(−g G)/∂ξ² (the gravity stiffness).
    pub fn gravity_hessian(&self, xi: &[f64]) -> DMatrix<f64> {
        let x = DVector::from_column_slice(xi);
        let g = self.params.gravity;
        let n = self.dof();
        let mut h = DMatrix::zeros(n, n);
        for t in self.gravity_terms() {
            let (s, c) = t.angle_row.dot(&x).sin_cos();
            let f = t.force_row.dot(&x);
            h.ger(-t.amplitude * c + f * s, &t.angle_row, &t.angle_row, 1.0);
            h.ger(-c, &t.angle_row, &t.force_row, 1.0);
            h.ger(-c, &t.force_row, &t.angle_row, 1.0);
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
        let n = self.dof();
        let mut xi = vec![0.0; n];
        xi[0] = theta1;
        xi[1] = theta2;
        let mass = self.mass_matrix(&xi);
        let stiffness = self.stiffness() + self.gravity_hessian(&xi);
        let chol = mass.clone().cholesky().ok_or_else(|| {
            ModelError::SingularMass(format!("{n}x{n} at theta2 = {:.4} rad", theta2))
        })?;
        let mk = chol.solve(&stiffness);
        let mc = chol.solve(&self.damping());
        let mb = chol.solve(&self.input_matrix());
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        let mut b = DMatrix::zeros(2 * n, 2);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -mk[(i, j)];
                a[(n + i, n + j)] = -mc[(i, j)];
            }
            b[(n + i, 0)] = mb[(i, 0)];
            b[(n + i, 1)] = mb[(i, 1)];
        }
        Ok(Linear {
            a,
            b,
            mass,
            stiffness,
        })
    }

    /// Linearization at the scenario's operating point.
    pub fn linearize_at_operating_point(&self) -> Result<Linear, ModelError> {
        self.linearize(self.params.theta1, self.params.theta2)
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

    /// The encoder angle θr = θ2 − u1E' as a row over ξ (thesis eq. 4.26-4.29).
    pub fn encoder_row(&self) -> DVector<f64> {
        self.unit(1) - self.modal_row(0, &self.links[0].slope)
    }
}
