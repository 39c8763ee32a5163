//! The closed-loop torque law of the simulations (Maizza-Neto 1974, EQSIM):
//! τ = sat(K (x − x_ref(t)) + τ_step + τ_g), with K the scenario's controller (u = K x,
//! thesis convention), x_ref the operating point or the double-parabola reference (θ2 and
//! θ̇2 entries), τ_step a step input, τ_g an optional gravity feed-forward (the static joint
//! torques of gravity at the reference configuration, which the linear model takes as held
//! by the motors) and sat a per-joint torque limit (thesis suggestion 6). Internal units.

use super::inputs::DoubleParabola;
use super::scratch::Scratch;
use crate::model::arm::twolink::TwoLink;
use nalgebra::DMatrix;

/// The torque law of one run.
#[derive(Debug, Clone)]
pub struct Control {
    /// Gains (2 × 4N+4), none for open loop.
    pub gains: Option<DMatrix<f64>>,
    /// Operating point (absolute positions, 2N + 2 values; rates zero).
    pub op: Vec<f64>,
    /// θ2 reference, if tracking.
    pub parabola: Option<DoubleParabola>,
    /// Constant torques added to the feedback [N m].
    pub step: [f64; 2],
    /// Symmetric torque limits per joint [N m], if any.
    pub limit: Option<[f64; 2]>,
    /// Add the gravity feed-forward (only matters when gravity ≠ 0).
    pub gravity_feedforward: bool,
}

impl Control {
    /// (θ2_ref − θ̄2, θ̇2_ref) at time t.
    pub fn reference_offset(&self, t: f64) -> (f64, f64) {
        match &self.parabola {
            Some(p) => {
                let (th, rate, _) = p.eval(t);
                (th - self.op[1], rate)
            }
            None => (0.0, 0.0),
        }
    }

    /// Joint torques for the state deviation `dx` = x − x_op (4N + 4 values) at time t.
    pub fn torque_dev(&self, arm: &TwoLink, t: f64, dx: &[f64]) -> [f64; 2] {
        let dof = self.op.len();
        let mut tau = self.step;
        if let Some(k) = &self.gains {
            let (r, rdot) = self.reference_offset(t);
            for (i, ti) in tau.iter_mut().enumerate() {
                let mut u = 0.0;
                for (j, x) in dx.iter().enumerate() {
                    u += k[(i, j)] * x;
                }
                *ti += u - k[(i, 1)] * r - k[(i, dof + 1)] * rdot;
            }
        }
        if self.gravity_feedforward && arm.params.gravity != 0.0 {
            let mut xi = Scratch::<36>::new(dof);
            let mut g = Scratch::<36>::new(dof);
            let xi = xi.get();
            xi.copy_from_slice(&self.op);
            xi[1] += self.reference_offset(t).0;
            let g = g.get();
            arm.gravity_gradient_add(xi, 1.0, g);
            tau[0] += g[0];
            tau[1] += g[1];
        }
        if let Some(lim) = self.limit {
            for (ti, l) in tau.iter_mut().zip(lim) {
                *ti = ti.clamp(-l, l);
            }
        }
        tau
    }

    /// Joint torques for the absolute state x (4N + 4 values) at time t.
    pub fn torque(&self, arm: &TwoLink, t: f64, x: &[f64]) -> [f64; 2] {
        let dof = self.op.len();
        let mut buf = Scratch::<36>::new(x.len());
        let dx = buf.get();
        for (i, (d, xi)) in dx.iter_mut().zip(x).enumerate() {
            *d = if i < dof { xi - self.op[i] } else { *xi };
        }
        self.torque_dev(arm, t, dx)
    }
}
