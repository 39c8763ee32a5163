//! The resolved simulation: which model, which integrator, the times, tolerances, input
//! and limits ([`SimPlan`], built and checked by `scenario::resolve`), and the caller's
//! options over it. Internal units (SI or nondimensional), time in the scenario's time unit.

use super::SimError;
use super::inputs::Input;
use crate::units::UnitSystem;
use serde::{Deserialize, Serialize};

/// Which model is simulated (`simulation.model`, `--model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    /// The full nonlinear equations of motion ([`super::Eom`]).
    #[default]
    Nonlinear,
    /// x' = A x + B u about the operating point.
    Linear,
}

/// Which integrator (`simulation.integrator`, `--integrator`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// Fixed-step classic RK4 with step dt (the thesis's).
    #[default]
    Rk4,
    /// Adaptive Dormand-Prince 5(4), output every dt.
    Dopri5,
    /// Adaptive Dormand-Prince 8(5,3), output every dt.
    Dop853,
    /// The matrix exponential (linear model only).
    Exact,
}

impl Integrator {
    /// The name used in files: "rk4", "dopri5", "dop853", "exact".
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::Rk4 => "rk4",
            Integrator::Dopri5 => "dopri5",
            Integrator::Dop853 => "dop853",
            Integrator::Exact => "exact",
        }
    }

    /// Whether it can integrate `model` (the matrix exponential needs the linear model).
    pub fn supports(&self, model: Model) -> bool {
        !(*self == Integrator::Exact && model == Model::Nonlinear)
    }
}

/// Caller's options over a resolved plan (workbench settings, the linear overlay).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SimOptions {
    /// Override the plan's model.
    pub model: Option<Model>,
    /// Override the plan's integrator.
    pub integrator: Option<Integrator>,
    /// Add the static gravity torques at the reference configuration to the feedback.
    pub gravity_feedforward: bool,
}

/// A fully resolved simulation, internal units (built by `scenario::resolve`, which checks
/// every rule: t_end, dt, tolerances and limits positive and finite, the integrator fit for
/// the model, the input complete and of the arm's size).
#[derive(Debug, Clone, PartialEq)]
pub struct SimPlan {
    /// Model.
    pub model: Model,
    /// Integrator.
    pub integrator: Integrator,
    /// End time (> 0).
    pub t_end: f64,
    /// RK4 step and output interval (> 0).
    pub dt: f64,
    /// Adaptive relative tolerance.
    pub rtol: f64,
    /// Adaptive absolute tolerance.
    pub atol: f64,
    /// The input.
    pub input: Input,
    /// Torque limits per joint [N m].
    pub torque_limit: Option<[f64; 2]>,
    /// Gravity feed-forward on.
    pub gravity_feedforward: bool,
    /// Unit system of the outputs.
    pub units: UnitSystem,
}

impl SimPlan {
    /// The plan with the caller's options applied; the matrix exponential is refused for
    /// the nonlinear model.
    pub fn with_options(&self, options: &SimOptions) -> Result<SimPlan, SimError> {
        let mut p = self.clone();
        if let Some(m) = options.model {
            p.model = m;
        }
        if let Some(i) = options.integrator {
            p.integrator = i;
        }
        p.gravity_feedforward |= options.gravity_feedforward;
        if !p.integrator.supports(p.model) {
            return Err(SimError::ExactNeedsLinear);
        }
        Ok(p)
    }
}
