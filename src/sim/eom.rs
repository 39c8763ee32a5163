//! The nonlinear equations of motion of the two-link arm (Maizza-Neto 1974, sec. 2.4-2.5,
//! derived here from the Lagrangian for N modes per link):
//!
//!   M(ξ) ξ̈ + h(ξ, ξ̇) + K ξ + g(ξ) + C ξ̇ = Q τ,
//!
//! ξ = [θ1, θ2, q11..q1N, q21..q2N] [rad, m]; M from [`TwoLink::assemble_mass`]; the
//! velocity terms h = Ṁ ξ̇ − ½ ∂(ξ̇ᵀ M ξ̇)/∂ξ (Christoffel symbols of the kinetic energy)
//! computed exactly with forward-mode dual numbers fed through the same assembly code
//! (one pass along ξ̇ for Ṁ ξ̇, one pass per coordinate for the gradient); g = ∂V_g/∂ξ from
//! [`TwoLink::gravity_gradient`]; K = [`TwoLink::stiffness`]; C = [`TwoLink::damping`]
//! (modal damping ratios, zero by default); Q = [`TwoLink::input_matrix`]. This holds for
//! every formulation switch, since each switch only changes M's terms or Q.
//! Units: those of the arm's parameters (SI, or nondimensional).

use crate::model::twolink::{MassScalar, MassSink, TwoLink};
use nalgebra::{DMatrix, DVector};
use std::ops::{Add, Mul, Neg, Sub};

/// A forward-mode dual number v + d ε (ε² = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual {
    /// Value.
    pub v: f64,
    /// Derivative part.
    pub d: f64,
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}
impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}
impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
        }
    }
}
impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual {
            v: -self.v,
            d: -self.d,
        }
    }
}
impl MassScalar for Dual {
    fn cst(x: f64) -> Dual {
        Dual { v: x, d: 0.0 }
    }
    fn sin_cos(self) -> (Dual, Dual) {
        let (s, c) = self.v.sin_cos();
        (
            Dual {
                v: s,
                d: c * self.d,
            },
            Dual {
                v: c,
                d: -s * self.d,
            },
        )
    }
    fn is_zero(self) -> bool {
        self.v == 0.0 && self.d == 0.0
    }
}

fn dot_v(r: &[Dual], v: &[f64]) -> Dual {
    r.iter().zip(v).fold(Dual::cst(0.0), |acc, (ri, vi)| Dual {
        v: acc.v + ri.v * vi,
        d: acc.d + ri.d * vi,
    })
}

/// Accumulates y = M v for a fixed vector v.
struct MatVecSink<'a> {
    v: &'a [f64],
    y: Vec<Dual>,
}

impl MassSink<Dual> for MatVecSink<'_> {
    fn outer(&mut self, c: Dual, r: &[Dual], s: &[Dual]) {
        let k = c * dot_v(s, self.v);
        for (yi, ri) in self.y.iter_mut().zip(r) {
            *yi = *yi + k * *ri;
        }
    }
    fn diag(&mut self, i: usize, val: Dual) {
        self.y[i] = self.y[i] + val * Dual::cst(self.v[i]);
    }
}

/// Accumulates the scalar vᵀ M v for a fixed vector v.
struct QuadSink<'a> {
    v: &'a [f64],
    acc: Dual,
}

impl MassSink<Dual> for QuadSink<'_> {
    fn outer(&mut self, c: Dual, r: &[Dual], s: &[Dual]) {
        self.acc = self.acc + c * dot_v(r, self.v) * dot_v(s, self.v);
    }
    fn diag(&mut self, i: usize, val: Dual) {
        self.acc = self.acc + val * Dual::cst(self.v[i] * self.v[i]);
    }
}

/// The equations of motion of one arm, with K, C and Q precomputed.
#[derive(Debug, Clone)]
pub struct Eom {
    /// The arm model.
    pub arm: TwoLink,
    stiffness: DMatrix<f64>,
    damping: DMatrix<f64>,
    input: DMatrix<f64>,
}

/// Accelerations and the velocity terms at one state.
#[derive(Debug, Clone)]
pub struct Accel {
    /// ξ̈ [rad/s², m/s²].
    pub acc: DVector<f64>,
    /// h(ξ, ξ̇) [N m, N].
    pub h: DVector<f64>,
}

impl Eom {
    /// Precompute the constant matrices of an arm.
    pub fn new(arm: TwoLink) -> Eom {
        Eom {
            stiffness: arm.stiffness(),
            damping: arm.damping(),
            input: arm.input_matrix(),
            arm,
        }
    }

    /// Number of generalized coordinates 2N + 2.
    pub fn dof(&self) -> usize {
        self.arm.dof()
    }

    /// Generalized forces Q τ of the joint torques τ = [shoulder, elbow] [N m].
    pub fn generalized_forces(&self, tau: [f64; 2]) -> DVector<f64> {
        self.input.column(0) * tau[0] + self.input.column(1) * tau[1]
    }

    /// The velocity terms h(ξ, ξ̇) = Ṁ ξ̇ − ½ ∂(ξ̇ᵀ M ξ̇)/∂ξ (Coriolis and centrifugal forces),
    /// exact (dual numbers, no finite differences).
    pub fn velocity_terms(&self, xi: &[f64], xi_dot: &[f64]) -> DVector<f64> {
        let n = xi.len();
        let mut h = DVector::zeros(n);
        if xi_dot.iter().all(|v| *v == 0.0) {
            return h;
        }
        let seed: Vec<Dual> = xi
            .iter()
            .zip(xi_dot)
            .map(|(x, d)| Dual { v: *x, d: *d })
            .collect();
        let mut mv = MatVecSink {
            v: xi_dot,
            y: vec![Dual::cst(0.0); n],
        };
        self.arm.assemble_mass(&seed, &mut mv);
        for (hk, yk) in h.iter_mut().zip(&mv.y) {
            *hk = yk.d;
        }
        let mut seed: Vec<Dual> = xi.iter().map(|x| Dual::cst(*x)).collect();
        // k = 0 (θ1) is skipped: M does not depend on θ1 (rotation of the whole arm).
        for k in 1..n {
            seed[k].d = 1.0;
            let mut q = QuadSink {
                v: xi_dot,
                acc: Dual::cst(0.0),
            };
            self.arm.assemble_mass(&seed, &mut q);
            h[k] -= 0.5 * q.acc.d;
            seed[k].d = 0.0;
        }
        h
    }

    /// ξ̈ from M ξ̈ = Q τ − h − K ξ − g − C ξ̇; `None` when M is not positive definite.
    pub fn accelerations(&self, xi: &[f64], xi_dot: &[f64], tau: [f64; 2]) -> Option<Accel> {
        let m = self.arm.mass_matrix(xi);
        let chol = m.cholesky()?;
        let x = DVector::from_column_slice(xi);
        let v = DVector::from_column_slice(xi_dot);
        let h = self.velocity_terms(xi, xi_dot);
        let mut f = self.generalized_forces(tau) - &h - &self.stiffness * &x - &self.damping * &v;
        if self.arm.params.gravity != 0.0 {
            f -= self.arm.gravity_gradient(xi);
        }
        let acc = chol.solve(&f);
        Some(Accel { acc, h })
    }

    /// Total energy T + V [J]: kinetic ½ ξ̇ᵀ M ξ̇, elastic ½ ξᵀ K ξ and gravity.
    pub fn energy(&self, xi: &[f64], xi_dot: &[f64]) -> f64 {
        self.arm.kinetic_energy(xi, xi_dot) + self.arm.potential_energy(xi)
    }

    /// The mass matrix at ξ.
    pub fn mass_matrix(&self, xi: &[f64]) -> DMatrix<f64> {
        self.arm.mass_matrix(xi)
    }
}
