//! The two-link arm as the model layers share it: its parameters, each link's modal
//! constants (clamped-free assumed modes, [`crate::model::arm::modes`]) and the gravity height
//! function's terms, computed once. The physics built on it — the mass matrix in
//! [`crate::model::arm::mass`], stiffness, gravity and linearization in
//! [`crate::model::arm::twolink`] — sits above this module. Units: those of the parameters.

use crate::model::arm::foreshortening::Foreshortening;
use crate::model::arm::modes::LinkModes;
use crate::model::arm::{ArmParams, KineticEnergy, Potential};
use nalgebra::{DMatrix, DVector};

/// A two-link arm with its modal constants precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoLink {
    /// The physical parameters.
    pub params: ArmParams,
    /// Modal constants of link 1 and link 2.
    pub links: [LinkModes; 2],
    /// The gravity height function's terms, precomputed (no allocation per evaluation).
    pub(super) gravity: Vec<CosTerm>,
    /// The kinetic energy's foreshortening terms (the `full` kinetic energy only).
    pub foreshortening: Option<Foreshortening>,
}

/// One term (A − ½ q_bᵀ Q q_b) cos φ − F sin φ of the gravity height function, φ = rφ·ξ,
/// F = r_F·ξ, q_b the modal block of one link (the foreshortening of that link and of what it
/// carries, [`Quad`]).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct CosTerm {
    pub(super) amplitude: f64,
    pub(super) angle_row: DVector<f64>,
    pub(super) force_row: DVector<f64>,
    pub(super) quad: Option<Quad>,
}

/// A quadratic form ½ q_bᵀ Q q_b on the block of ξ starting at `offset`.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Quad {
    pub(super) offset: usize,
    pub(super) matrix: DMatrix<f64>,
}

impl Quad {
    /// (½ q_bᵀ Q q_b, Q q_b) at ξ; Q q_b on the stack (at most 8 modes).
    pub(super) fn eval(&self, xi: &[f64]) -> (f64, [f64; 8]) {
        let n = self.matrix.nrows();
        let q = &xi[self.offset..self.offset + n];
        let mut v = [0.0; 8];
        for (i, vi) in v.iter_mut().enumerate().take(n) {
            *vi = (0..n).map(|j| self.matrix[(i, j)] * q[j]).sum();
        }
        let half: f64 = 0.5 * q.iter().zip(&v).map(|(a, b)| a * b).sum::<f64>();
        (half, v)
    }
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
        let foreshortening = (params.formulation.kinetic_energy == KineticEnergy::Full)
            .then(|| Foreshortening::new(&params, &links));
        let mut arm = TwoLink {
            params,
            links,
            gravity: Vec::new(),
            foreshortening,
        };
        arm.gravity = arm.gravity_terms();
        arm
    }

    /// Number of generalized coordinates 2N + 2.
    pub fn dof(&self) -> usize {
        self.params.dof()
    }

    pub(super) fn n(&self) -> usize {
        self.params.modes_per_link
    }

    /// A row vector with `values` placed on the modal coordinates of `link` (0 or 1).
    pub(super) fn modal_row(&self, link: usize, values: &[f64]) -> DVector<f64> {
        let mut r = DVector::zeros(self.dof());
        let off = 2 + link * self.n();
        for (i, v) in values.iter().enumerate() {
            r[off + i] = *v;
        }
        r
    }

    pub(super) fn unit(&self, i: usize) -> DVector<f64> {
        let mut r = DVector::zeros(self.dof());
        r[i] = 1.0;
        r
    }

    /// The height function G(ξ) = Σ m X as a sum of [`CosTerm`]s, so that the gravity
    /// potential is −g G (gravity along inertial +X; θ = 0 hangs down). Thesis potential
    /// (eq. 2.14): the rigid links with the payload at the tip, A1 cos θ1 + A2 cos ψ. Consistent:
    /// the exact height of the foreshortened kinematics — link 1 with what it carries at the
    /// elbow, (A1 − ∫μ1 w1 − m_e w1E) cos θ1 − (∫μ1 u1 + m_e u1E) sin θ1, m_e = mj + m2 + mp;
    /// link 2 with the payload's mass at its tip, (A2 − ∫μ2 w2 − mp w2E) cos ψ − (∫μ2 u2 +
    /// mp u2E) sin ψ; the payload's centre-of-mass offset, mp d cos(ψ + u2E').
    fn gravity_terms(&self) -> Vec<CosTerm> {
        let p = &self.params;
        let [k1, k2] = &self.links;
        let [l1p, l2p] = p.links;
        let (l1, l2) = (l1p.length, l2p.length);
        let mp = p.payload.mass;
        let m_elbow = p.joint_mass + l2p.mass() + mp;
        let e1 = self.unit(0);
        let psi = &e1 + self.unit(1);
        let (a1, a2) = (
            0.5 * l1p.mass() * l1 + m_elbow * l1,
            0.5 * l2p.mass() * l2 + mp * l2,
        );
        if p.formulation.potential == Potential::Thesis {
            let zero = DVector::zeros(self.dof());
            return vec![
                CosTerm {
                    amplitude: a1,
                    angle_row: e1,
                    force_row: zero.clone(),
                    quad: None,
                },
                CosTerm {
                    amplitude: a2,
                    angle_row: psi,
                    force_row: zero,
                    quad: None,
                },
            ];
        }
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
        let n = self.n();
        // The shortening's quadratic forms (only needed, and only computed, with gravity).
        let (g1, g2) = if p.gravity != 0.0 {
            (Some(k1.slope_grams()), Some(k2.slope_grams()))
        } else {
            (None, None)
        };
        let mut terms = vec![
            CosTerm {
                amplitude: a1,
                angle_row: e1,
                force_row: self.modal_row(0, &f1),
                quad: g1.map(|g| Quad {
                    offset: 2,
                    matrix: &g.weight + &g.tip * m_elbow,
                }),
            },
            CosTerm {
                amplitude: a2,
                angle_row: psi.clone(),
                force_row: self.modal_row(1, &f2),
                quad: g2.map(|g| Quad {
                    offset: 2 + n,
                    matrix: &g.weight + &g.tip * mp,
                }),
            },
        ];
        let d = p.payload.offset();
        if mp * d != 0.0 {
            terms.push(CosTerm {
                amplitude: mp * d,
                angle_row: psi + self.modal_row(1, &k2.slope),
                force_row: DVector::zeros(self.dof()),
                quad: None,
            });
        }
        terms
    }
}
