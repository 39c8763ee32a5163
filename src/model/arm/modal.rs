//! The two-link arm as the model layers share it: its parameters, each link's modal
//! constants (clamped-free assumed modes, [`crate::model::arm::modes`]) and the gravity height
//! function's terms, computed once. The physics built on it — the mass matrix in
//! [`crate::model::arm::mass`], stiffness, gravity and linearization in
//! [`crate::model::arm::twolink`] — sits above this module. Units: those of the parameters.

use crate::model::arm::ArmParams;
use crate::model::arm::modes::LinkModes;
use nalgebra::DVector;

/// A two-link arm with its modal constants precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoLink {
    /// The physical parameters.
    pub params: ArmParams,
    /// Modal constants of link 1 and link 2.
    pub links: [LinkModes; 2],
    /// The gravity height function's terms, precomputed (no allocation per evaluation).
    pub(super) gravity: Vec<CosTerm>,
}

/// One term A cos φ − F sin φ of the gravity height function, φ = rφ·ξ, F = r_F·ξ.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct CosTerm {
    pub(super) amplitude: f64,
    pub(super) angle_row: DVector<f64>,
    pub(super) force_row: DVector<f64>,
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
        let mut arm = TwoLink {
            params,
            links,
            gravity: Vec::new(),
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
}
