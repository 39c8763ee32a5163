//! Prescribed joint motion (`simulation.input.kind = "prescribed"`): the driven joint
//! follows a profile in closed form, the other joint is held at its initial angle, the
//! flexible coordinates move freely, and the joint torques are what the constraints need.
//!
//! The torque τ_j does work on row Q[:, j] of [`Eom::input`] (for the elbow with the elbow
//! reaction that row is the encoder angle θ2 − Σ φ'1i(l1) q1i). "Prescribed" is the pair of
//! constraints Q[:, j]ᵀ ξ = p_j(t) (driven: the profile; held: its initial value), with τ
//! their Lagrange multipliers:
//!
//!   [[M, −Q], [Qᵀ, 0]] [ξ̈; τ] = [f; a(t)],   f = −h − K ξ − g − C ξ̇,
//!
//! a(t) the prescribed second derivatives. It is solved by the Schur complement on the
//! Cholesky factor of M (positive definite): Y = M⁻¹ [Q | f], S = Qᵀ M⁻¹ Q (2 × 2),
//! τ = S⁻¹ (a − Qᵀ M⁻¹ f), ξ̈ = M⁻¹ f + M⁻¹ Q τ. No allocation per evaluation (the buffers
//! are a [`ConstraintWork`] made once); a mass matrix that is not positive definite or a
//! singular S is a typed error ([`SimError::SingularMass`], [`SimError::SingularConstraint`]).
//!
//! Profiles ([`Profile`]): Kane, Ryan & Banerjee's (1987) spin-up, rate
//! θ̇(t) = (Ωs/T)(t − (T/2π) sin(2πt/T)) for t < T, then Ωs, so
//! θ(t) = θ0 + (Ωs/T)(t²/2 + (T/2π)²(cos(2πt/T) − 1)) and θ̈ = (Ωs/T)(1 − cos(2πt/T)) for
//! t < T, θ(t) = θ0 + Ωs (t − T/2) after; and the double parabola of [`DoubleParabola`].
//! Units: radians, radians per time unit, the arm's torque unit (internal).

use super::SimError;
use super::eom::{Eom, EomWork, cholesky_factor, cholesky_substitute};
use super::inputs::{DoubleParabola, Joint};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Which profile a prescribed joint follows (`simulation.input.profile`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProfileKind {
    /// Kane, Ryan & Banerjee's spin-up to a steady rate.
    SpinUp,
    /// The double parabola (constant +a then −a acceleration) between two angles.
    DoubleParabola,
}

/// A driven joint's angle as a function of time, in closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Profile {
    /// Kane's spin-up from `start` [rad] to the steady rate `rate` (Ωs, rad per time unit)
    /// over `duration` (T > 0, time unit).
    SpinUp {
        /// Initial angle θ0 [rad].
        start: f64,
        /// Steady rate Ωs [rad per time unit].
        rate: f64,
        /// Spin-up time T (> 0).
        duration: f64,
    },
    /// The double parabola from its start to its end angle.
    DoubleParabola(DoubleParabola),
}

impl Profile {
    /// (θ, θ̇, θ̈) at time t [rad, rad per time unit, rad per time unit²]; for t ≤ 0 the
    /// initial angle at rest.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match *self {
            Profile::SpinUp {
                start,
                rate,
                duration,
            } => {
                if t <= 0.0 {
                    (start, 0.0, 0.0)
                } else if t < duration {
                    let k = rate / duration;
                    let w = TAU / duration;
                    let (s, c) = (w * t).sin_cos();
                    let angle = start + k * (0.5 * t * t + (c - 1.0) / (w * w));
                    (angle, k * (t - s / w), k * (1.0 - c))
                } else {
                    (start + rate * (t - 0.5 * duration), rate, 0.0)
                }
            }
            Profile::DoubleParabola(p) => p.eval(t),
        }
    }
}

/// A resolved prescribed-motion input: which joint is driven, how, and the angle the other
/// joint is held at [rad] (its encoder angle with the elbow reaction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prescribed {
    /// The driven joint.
    pub joint: Joint,
    /// Its profile.
    pub profile: Profile,
    /// The held joint's angle [rad].
    pub held: f64,
}

impl Prescribed {
    /// (value, rate, second derivative) of both constraints at t, shoulder first.
    pub fn targets(&self, t: f64) -> [(f64, f64, f64); 2] {
        let driven = self.profile.eval(t);
        let held = (self.held, 0.0, 0.0);
        match self.joint {
            Joint::Shoulder => [driven, held],
            Joint::Elbow => [held, driven],
        }
    }
}

/// The constrained equations of motion of one run: the arm's [`Eom`] with a [`Prescribed`]
/// input.
#[derive(Debug, Clone)]
pub struct Constraint {
    /// The input.
    pub input: Prescribed,
}

/// Buffers of one constrained solve (made once per run by [`Constraint::work`]).
#[derive(Debug, Clone)]
pub struct ConstraintWork {
    eom: EomWork,
    /// M⁻¹ [Q | f], column-major n × 3.
    y: Vec<f64>,
    acc: Vec<f64>,
}

impl Constraint {
    /// The constraint of a prescribed input.
    pub fn new(input: Prescribed) -> Constraint {
        Constraint { input }
    }

    /// Work space for an arm of `eom`'s size.
    pub fn work(&self, eom: &Eom) -> ConstraintWork {
        let n = eom.dof();
        ConstraintWork {
            eom: eom.work(),
            y: vec![0.0; 3 * n],
            acc: vec![0.0; n],
        }
    }

    /// The initial state (4N + 4 values, absolute): the joint angles and rates of the
    /// constraints at t = 0, the flexible coordinates at rest and undeflected (so the
    /// encoder angle is θ2 itself).
    pub fn initial_state(&self, eom: &Eom) -> Vec<f64> {
        let n = eom.dof();
        let mut x = vec![0.0; 2 * n];
        for (j, (v, r, _)) in self.input.targets(0.0).into_iter().enumerate() {
            x[j] = v;
            x[n + j] = r;
        }
        x
    }

    /// ξ̈ written into `acc` (length 2N + 2) and the joint torques τ returned [N m], at
    /// (ξ, ξ̇) and time t. Allocates nothing.
    pub fn accelerations_into(
        &self,
        eom: &Eom,
        work: &mut ConstraintWork,
        t: f64,
        xi: &[f64],
        xi_dot: &[f64],
        acc: &mut [f64],
    ) -> Result<[f64; 2], SimError> {
        let n = xi.len();
        let ConstraintWork { eom: ew, y, .. } = work;
        eom.mass_and_forces_into(ew, xi, xi_dot, acc);
        let q = eom.input().as_slice();
        y[..2 * n].copy_from_slice(&q[..2 * n]);
        y[2 * n..].copy_from_slice(acc);
        let m = ew.mass_mut();
        if !cholesky_factor(m, n) {
            return Err(SimError::SingularMass { t });
        }
        for col in y.chunks_exact_mut(n) {
            cholesky_substitute(m, n, col);
        }
        let (yq, yf) = y.split_at(2 * n);
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let (q0, q1) = q[..2 * n].split_at(n);
        let (y0, y1) = yq.split_at(n);
        let s = [[dot(q0, y0), dot(q0, y1)], [dot(q1, y0), dot(q1, y1)]];
        let targets = self.input.targets(t);
        let r = [targets[0].2 - dot(q0, yf), targets[1].2 - dot(q1, yf)];
        let det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
        let scale = (s[0][0] * s[1][1]).abs().max((s[0][1] * s[1][0]).abs());
        if !(det.is_finite() && det.abs() > 1e-13 * scale && scale > 0.0) {
            return Err(SimError::SingularConstraint { t });
        }
        let tau = [
            (s[1][1] * r[0] - s[0][1] * r[1]) / det,
            (s[0][0] * r[1] - s[1][0] * r[0]) / det,
        ];
        for i in 0..n {
            acc[i] = yf[i] + y0[i] * tau[0] + y1[i] * tau[1];
        }
        if tau.iter().chain(acc.iter()).any(|v| !v.is_finite()) {
            return Err(SimError::Diverged { t });
        }
        Ok(tau)
    }

    /// The joint torques [N m] the constraints need at the state x (4N + 4 values) and
    /// time t (the accelerations are computed and dropped).
    pub fn torques(
        &self,
        eom: &Eom,
        work: &mut ConstraintWork,
        t: f64,
        x: &[f64],
    ) -> Result<[f64; 2], SimError> {
        let n = eom.dof();
        let mut acc = std::mem::take(&mut work.acc);
        let r = self.accelerations_into(eom, work, t, &x[..n], &x[n..], &mut acc);
        work.acc = acc;
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The factor and solve against a hand-solved 2 × 2 system.
    #[test]
    fn cholesky_solves_a_small_system() {
        // M = [[4, 2], [2, 3]], b = [2, 1]: x = [0.5, 0].
        let mut m = vec![4.0, 2.0, 2.0, 3.0];
        assert!(cholesky_factor(&mut m, 2));
        let mut b = vec![2.0, 1.0];
        cholesky_substitute(&m, 2, &mut b);
        assert!((b[0] - 0.5).abs() < 1e-15 && b[1].abs() < 1e-15, "{b:?}");
        let mut bad = vec![1.0, 2.0, 2.0, 1.0];
        assert!(!cholesky_factor(&mut bad, 2));
    }
}
