//! Simulation inputs (Maizza-Neto 1974, ch. V and EQSIM's switches): a torque impulse at a
//! joint (a jump in the rates at t = 0, Δξ̇ = M⁻¹ Q e_joint · magnitude), a step torque, an
//! initial state, prescribed joint motion ([`super::prescribed`]), and the double parabola
//! that moves θ2 from a start to a final angle in a
//! given time with constant +a then −a acceleration (the reference state x_ref carries the
//! angle and its rate).
//!
//! File units (`[simulation.input]`, spec/scenario.md): angles in degrees; `state` of an
//! `initial` input has 4N + 4 values in the thesis's order with angles in degrees, angular
//! rates in degrees per time unit, modal amplitudes in the file's length unit and modal
//! rates in length per time unit. Internally everything is radians and SI (or
//! nondimensional). The conversion from file units is done by `scenario::resolve`.

use serde::{Deserialize, Serialize};

/// What drives the arm (`simulation.input.kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InputKind {
    /// A torque impulse at a joint at t = 0.
    Impulse,
    /// A constant torque at a joint from t = 0.
    Step,
    /// θ2 tracks a double parabola.
    DoubleParabola,
    /// The arm starts from a given state.
    Initial,
    /// One joint follows a profile, the other is held ([`super::prescribed`]).
    Prescribed,
}

/// A joint of the arm (`simulation.input.joint`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Joint {
    /// θ1, torque τ1.
    Shoulder,
    /// θ2, torque τ2.
    Elbow,
}

impl Joint {
    /// Index of the joint (0 shoulder, 1 elbow).
    pub fn index(&self) -> usize {
        match self {
            Joint::Shoulder => 0,
            Joint::Elbow => 1,
        }
    }
}

/// The double parabola of θ2: from `start` to `end` [rad] in `duration`, beginning at t = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoubleParabola {
    /// Start angle [rad].
    pub start: f64,
    /// Final angle [rad].
    pub end: f64,
    /// Manoeuvre time (> 0) in the time unit.
    pub duration: f64,
}

impl DoubleParabola {
    /// Constant acceleration magnitude a = 4 (end − start)/T² (signed).
    pub fn acceleration(&self) -> f64 {
        4.0 * (self.end - self.start) / (self.duration * self.duration)
    }

    /// (θ, θ̇, θ̈) of the reference at time t: ½ a t² up to T/2, then end − ½ a (T − t)²,
    /// then end at rest.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let a = self.acceleration();
        let tt = self.duration;
        if t <= 0.0 {
            (self.start, 0.0, 0.0)
        } else if t < 0.5 * tt {
            (self.start + 0.5 * a * t * t, a * t, a)
        } else if t < tt {
            let r = tt - t;
            (self.end - 0.5 * a * r * r, a * r, -a)
        } else {
            (self.end, 0.0, 0.0)
        }
    }
}

/// A resolved input, internal units.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// No input: the arm starts at the operating point at rest.
    None,
    /// Angular impulse [N m s] at a joint at t = 0.
    Impulse {
        /// Where.
        joint: Joint,
        /// Angular momentum.
        magnitude: f64,
    },
    /// A constant torque [N m] at a joint from t = 0, added to the feedback.
    Step {
        /// Where.
        joint: Joint,
        /// Torque.
        torque: f64,
    },
    /// θ2 tracks a double parabola (the arm starts at rest at θ2 = start).
    DoubleParabola(DoubleParabola),
    /// An absolute initial state, 4N + 4 values [rad, m, rad/s, m/s].
    Initial(Vec<f64>),
    /// Prescribed joint motion: the torques are the constraints' multipliers.
    Prescribed(super::prescribed::Prescribed),
}
