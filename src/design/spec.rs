//! The resolved controller: what `[control]` of a scenario says, checked and in internal
//! units (SI or nondimensional; angles in radians; gains per internal unit). Built by
//! `scenario::resolve`, consumed by [`super::design`]; nothing here is a string choice, and
//! a value of these types is valid by construction (sizes match the arm it was resolved for).

use crate::linalg::C64;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Control design methods, as named in files (`control.method`) and on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Open loop.
    #[default]
    None,
    /// General rigid gains with cross-joint feedback (thesis 3.4).
    Grg,
    /// Independent joint PD on the diagonal of J (thesis 3.5).
    RigidDiagonal,
    /// Simon-Mitter pole shifting (thesis 3.3).
    SimonMitter,
    /// Robust multi-input pole placement.
    Robust,
    /// Linear-quadratic regulator.
    Lqr,
    /// An explicit gain matrix.
    Gains,
}

impl Method {
    /// Every method, in the order of the docs.
    pub const ALL: [Method; 7] = [
        Method::None,
        Method::Grg,
        Method::RigidDiagonal,
        Method::SimonMitter,
        Method::Robust,
        Method::Lqr,
        Method::Gains,
    ];

    /// The name used in files.
    pub fn name(&self) -> &'static str {
        match self {
            Method::None => "none",
            Method::Grg => "grg",
            Method::RigidDiagonal => "rigid-diagonal",
            Method::SimonMitter => "simon-mitter",
            Method::Robust => "robust",
            Method::Lqr => "lqr",
            Method::Gains => "gains",
        }
    }

    /// The method of this name.
    pub fn named(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// The elbow angle a rigid design feeds back.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AngleFeedback {
    /// θ2 as defined in the model.
    #[default]
    Flexible,
    /// The encoder angle θr = θ2 − u1E'.
    Rigid,
}

/// The controller a Simon-Mitter design starts from, as named in files (`control.base`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum BaseKind {
    /// The open loop.
    #[default]
    None,
    /// General rigid gains (omega, zeta of `[control]`).
    Grg,
    /// The explicit `gains`.
    Gains,
}

/// A rigid-model design (GRG or rigid-diagonal): ω_i [rad/s or w_d], ζ_i, the elbow angle of
/// the rigid model [rad], and the angle fed back. ω and ζ are positive and finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidDesign {
    /// Desired rigid-model frequencies ω1, ω2.
    pub omega: [f64; 2],
    /// Desired damping ratios ζ1, ζ2.
    pub zeta: [f64; 2],
    /// Elbow angle of the rigid design model [rad].
    pub design_theta2: f64,
    /// Which elbow angle is fed back.
    pub feedback: AngleFeedback,
}

/// The resolved base of a Simon-Mitter design.
#[derive(Debug, Clone, PartialEq)]
pub enum ShiftBase {
    /// Open loop (repeated open-loop poles are split first, see `simon_mitter`).
    None,
    /// General rigid gains.
    Grg(RigidDesign),
    /// Explicit gains, 2 × n, internal units.
    Gains(DMatrix<f64>),
}

/// The resolved controller of a scenario.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum ControllerSpec {
    /// No controller: the open loop.
    #[default]
    None,
    /// Explicit gains u = K x, 2 × n, internal units.
    Gains(DMatrix<f64>),
    /// General rigid gains (thesis 3.4).
    Grg(RigidDesign),
    /// Rigid gains on the diagonal of J only (thesis 3.5).
    RigidDiagonal(RigidDesign),
    /// Simon-Mitter shifts from a base controller (thesis 3.3).
    SimonMitter {
        /// Where the shifts start.
        base: ShiftBase,
        /// The two-pole shifts, in order.
        shifts: Vec<Shift>,
    },
    /// Robust placement of all n closed-loop poles (conjugate pairs complete).
    Robust {
        /// The n target poles [rad/s or w_d].
        targets: Vec<C64>,
    },
    /// Linear-quadratic regulator with weights on the internal-unit state and inputs.
    Lqr {
        /// State weight Q, n × n, symmetric positive semidefinite (diagonal from files).
        q: DMatrix<f64>,
        /// Input weight R, 2 × 2, symmetric positive definite (diagonal from files).
        r: DMatrix<f64>,
    },
}

impl ControllerSpec {
    /// The method this spec was resolved from.
    pub fn method(&self) -> Method {
        match self {
            ControllerSpec::None => Method::None,
            ControllerSpec::Gains(_) => Method::Gains,
            ControllerSpec::Grg(_) => Method::Grg,
            ControllerSpec::RigidDiagonal(_) => Method::RigidDiagonal,
            ControllerSpec::SimonMitter { .. } => Method::SimonMitter,
            ControllerSpec::Robust { .. } => Method::Robust,
            ControllerSpec::Lqr { .. } => Method::Lqr,
        }
    }

    /// The rigid design of a GRG or rigid-diagonal spec (with whether it is diagonal).
    pub fn rigid(&self) -> Option<(&RigidDesign, bool)> {
        match self {
            ControllerSpec::Grg(r) => Some((r, false)),
            ControllerSpec::RigidDiagonal(r) => Some((r, true)),
            _ => None,
        }
    }

    /// The rigid design of a GRG or rigid-diagonal spec, to change in place (sweeps).
    pub fn rigid_mut(&mut self) -> Option<&mut RigidDesign> {
        match self {
            ControllerSpec::Grg(r) | ControllerSpec::RigidDiagonal(r) => Some(r),
            _ => None,
        }
    }
}

/// Which poles a shift moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Source {
    /// The pole with positive imaginary part nearest this value, and its conjugate.
    Complex(C64),
    /// The real pole nearest the first value and the (other) real pole nearest the second.
    Real([f64; 2]),
}

/// Where a shift sends them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// This value (im > 0) and its conjugate.
    Complex(C64),
    /// Two real values.
    Real([f64; 2]),
}

/// One two-pole shift.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shift {
    /// Poles moved.
    pub from: Source,
    /// Their new places.
    pub to: Target,
}
