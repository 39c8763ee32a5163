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
    /// the nonlinear model, and the linear model for a prescribed input.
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
        if p.model == Model::Linear && matches!(p.input, Input::Prescribed(_)) {
            return Err(SimError::PrescribedNeedsNonlinear);
        }
        Ok(p)
    }
}

/// The output times of a run: `n` intervals of `dt` from 0, outputs at k·dt (k = 0..n) and
/// the last at exactly `t_end` when t_end is not a whole multiple of dt (the last interval
/// is then shorter). A ratio t_end/dt within rounding of a whole number counts as that
/// number, so `t_end = 3, dt = 0.001` is 3000 intervals, not 3001. Time in the scenario's
/// time unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Number of output intervals (RK4 and exact steps; outputs are n + 1 with t = 0).
    pub n: u64,
    /// Output interval.
    pub dt: f64,
    /// End time.
    pub t_end: f64,
    /// Whether t_end is n·dt up to rounding (then the last output is at n·dt).
    whole: bool,
}

impl Grid {
    /// How many output intervals t_end/dt needs, as a real number to compare with
    /// `limits.steps` before anything is allocated: the whole number nearest the ratio when
    /// it is within rounding of it, else the ratio rounded up; at least 1; infinite when the
    /// ratio overflows (t_end = 1e308, dt = 1e-9).
    pub fn intervals(t_end: f64, dt: f64) -> f64 {
        let r = t_end / dt;
        if !r.is_finite() {
            return f64::INFINITY;
        }
        let n = r.round();
        if n >= 1.0 && (r - n).abs() <= 64.0 * f64::EPSILON * n {
            n
        } else {
            r.ceil().max(1.0)
        }
    }

    /// The grid of `n` intervals (as allowed by [`crate::limits::Limits::allow`] on
    /// [`Grid::intervals`]).
    pub fn new(t_end: f64, dt: f64, n: u64) -> Grid {
        let n = n.max(1);
        let whole = ((n as f64) * dt - t_end).abs() <= 64.0 * f64::EPSILON * t_end.abs().max(dt);
        Grid {
            n,
            dt,
            t_end,
            whole,
        }
    }

    /// Output time k (0 ≤ k ≤ n): k·dt, and t_end for k = n when t_end is not a whole
    /// multiple of dt.
    pub fn time(&self, k: u64) -> f64 {
        if k >= self.n && !self.whole {
            self.t_end
        } else {
            k as f64 * self.dt
        }
    }

    /// How often (in steps) a fixed-step loop polls the cancel flag and reports progress:
    /// every 1 % of the run, at least every 1024 steps.
    pub fn poll_interval(&self) -> u64 {
        (self.n / 100).clamp(1, 1024)
    }

    /// Length of interval k (from output k to k + 1): dt, or the shorter last interval.
    pub fn step(&self, k: u64) -> f64 {
        if k + 1 >= self.n && !self.whole {
            self.t_end - k as f64 * self.dt
        } else {
            self.dt
        }
    }
}

impl SimPlan {
    /// The output grid, its interval count checked against `limits.steps` (the fixed-step
    /// integrators take that many steps; every integrator writes that many outputs).
    pub fn grid(&self, limits: &crate::limits::Limits) -> Result<Grid, crate::limits::OverLimit> {
        let n = limits.allow(
            crate::limits::Limit::Steps,
            Grid::intervals(self.t_end, self.dt),
        )?;
        Ok(Grid::new(self.t_end, self.dt, n))
    }

    /// The scenario key a run that costs too much is refused at: `simulation.t_end` when
    /// t_end is further above its default (10) than dt is below its default (0.001), in
    /// ratio, else `simulation.dt` (so `t_end = 1e9` is refused at t_end, `dt = 1e-9` at dt).
    pub fn cost_key(t_end: f64, dt: f64) -> &'static str {
        if t_end / 10.0 >= 0.001 / dt {
            "simulation.t_end"
        } else {
            "simulation.dt"
        }
    }

    /// Output rows a run keeps when every `every`-th output is kept, plus the last:
    /// ⌈n / every⌉ + 1 of the n + 1 outputs, as a real number (for `limits.rows`).
    pub fn kept_rows(&self, every: u64) -> f64 {
        (Grid::intervals(self.t_end, self.dt) / every.max(1) as f64).ceil() + 1.0
    }
}
