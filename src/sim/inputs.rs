//! Simulation inputs (Maizza-Neto 1974, ch. V and EQSIM's switches): a torque impulse at a
//! joint (a jump in the rates at t = 0, Δξ̇ = M⁻¹ Q e_joint · magnitude), a step torque, an
//! initial state, and the double parabola that moves θ2 from a start to a final angle in a
//! given time with constant +a then −a acceleration (the reference state x_ref carries the
//! angle and its rate).
//!
//! File units (`[simulation.input]`, spec/scenario.md): angles in degrees; `state` of an
//! `initial` input has 4N + 4 values in the thesis's order with angles in degrees, angular
//! rates in degrees per time unit, modal amplitudes in the file's length unit and modal
//! rates in length per time unit. Internally everything is radians and SI (or
//! nondimensional).

use super::SimError;
use crate::scenario::{InputSpec, to_internal};
use crate::units::{Dim, UnitSystem};

/// A joint of the arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
}

fn bad(key: &str, message: String) -> SimError {
    SimError::BadSetting {
        key: key.to_string(),
        message,
    }
}

fn joint(spec: &InputSpec) -> Result<Joint, SimError> {
    match spec.joint.as_deref() {
        Some("shoulder") => Ok(Joint::Shoulder),
        Some("elbow") => Ok(Joint::Elbow),
        Some(other) => Err(bad(
            "input.joint",
            format!("expected \"shoulder\" or \"elbow\" (got \"{other}\")"),
        )),
        None => Err(bad(
            "input.joint",
            "missing: say \"shoulder\" or \"elbow\"".into(),
        )),
    }
}

/// Resolve `[simulation.input]` into internal units; `dof` = 2N + 2.
pub fn resolve(spec: Option<&InputSpec>, units: UnitSystem, dof: usize) -> Result<Input, SimError> {
    let Some(s) = spec else {
        return Ok(Input::None);
    };
    let torque = to_internal(units, Dim::Stiffness) / to_internal(units, Dim::Length);
    match s.kind.as_str() {
        "impulse" => Ok(Input::Impulse {
            joint: joint(s)?,
            magnitude: s.magnitude * torque,
        }),
        "step" => Ok(Input::Step {
            joint: joint(s)?,
            torque: s.magnitude * torque,
        }),
        "double-parabola" => {
            let duration = s.duration.ok_or_else(|| {
                bad(
                    "input.duration",
                    "the double parabola needs a duration".into(),
                )
            })?;
            if duration.is_nan() || duration <= 0.0 {
                return Err(bad(
                    "input.duration",
                    format!("must be > 0 (got {duration})"),
                ));
            }
            if let Some(j) = &s.joint
                && j != "elbow"
            {
                return Err(bad(
                    "input.joint",
                    format!("the double parabola drives the elbow (got \"{j}\")"),
                ));
            }
            Ok(Input::DoubleParabola(DoubleParabola {
                start: s.start.unwrap_or(0.0).to_radians(),
                end: s.magnitude.to_radians(),
                duration,
            }))
        }
        "initial" => {
            let st = s
                .state
                .as_ref()
                .ok_or_else(|| bad("input.state", "an initial input needs state = [...]".into()))?;
            if st.len() != 2 * dof {
                return Err(bad(
                    "input.state",
                    format!("needs {} values (4N + 4), got {}", 2 * dof, st.len()),
                ));
            }
            let len = to_internal(units, Dim::Length);
            let x = st
                .iter()
                .enumerate()
                .map(|(i, v)| if i % dof < 2 { v.to_radians() } else { v * len })
                .collect();
            Ok(Input::Initial(x))
        }
        other => Err(bad(
            "input.kind",
            format!(
                "expected \"impulse\", \"step\", \"double-parabola\" or \"initial\" (got \"{other}\")"
            ),
        )),
    }
}
