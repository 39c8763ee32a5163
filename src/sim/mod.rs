//! Time simulation of the controlled two-link flexible arm (Maizza-Neto 1974, ch. V and the
//! EQSIM program of Appendix A), with the equations of motion derived from the Lagrangian
//! for N modes per link rather than the thesis's hand-expanded F1..F6 (errata M12).
//!
//! - [`eom`]: M(q) q̈ + h(q, q̇) + K q + g(q) + C q̇ = Q τ, h from forward-mode derivatives
//!   of the mass matrix (Christoffel symbols), energy T + V.
//! - [`dual`]: forward-mode dual numbers with several derivative parts (fixed size).
//! - [`rk4`]: the thesis's fixed-step classic Runge-Kutta, and its stability check against
//!   the closed-loop poles.
//! - [`adaptive`]: Dopri5 (ours, dense output) / Dop853 (ode_solvers) with output every dt.
//! - [`dopri5`]: our allocation-free Dormand-Prince 5(4) with Hairer's dense output.
//! - [`linear`]: the linear model x' = A x + B u stepped exactly by the matrix exponential.
//! - [`inputs`]: impulses, step torques, initial states, the double parabola.
//! - [`outputs`]: the output columns (tip position, end-point deflection, energy, the
//!   nonlinear share of the joint forces), settling time and overshoot.
//! - [`prescribed`]: prescribed joint motion (a profile on one joint, the other held),
//!   the joint torques as Lagrange multipliers of the constraints.
//! - [`plan`]: the resolved [`SimPlan`] (model, integrator, times, input) and options.
//! - [`trajectory`]: how the integrators hand over states (one at a time), work counts.
//! - [`run`](mod@run): [`simulate`] a scenario (or a [`SimPlan`]) with progress and
//!   cancellation, into memory (bounded by `limits.rows`) or streamed row by row to a
//!   sink in constant memory ([`Prepared::stream`]), keeping every N-th output.
//!
//! Dependencies go one way: trajectory and plan at the bottom; rk4, adaptive, linear and
//! outputs above them; run on top.
//!
//! Units: internal (SI, or the nondimensional groups); time in the scenario's time unit
//! (seconds, or 1/w_d for nondimensional scenarios). Output angles are in degrees.

pub mod adaptive;
pub mod control;
pub mod dopri5;
pub mod dual;
pub mod eom;
pub mod inputs;
pub mod linear;
pub mod outputs;
pub mod plan;
pub mod prescribed;
pub mod rk4;
pub mod run;
mod scratch;
pub mod trajectory;

pub use eom::Eom;
pub use inputs::{DoubleParabola, Input, InputKind, Joint};
pub use outputs::{Column, SimResult, overshoot, settling_time};
pub use plan::{Grid, Integrator, Model, SimOptions, SimPlan};
pub use prescribed::{Prescribed, Profile, ProfileKind};
pub use run::{Prepared, RowSink, run, run_within, simulate, simulate_within};
pub use trajectory::SimStats;

use crate::error::ModelError;
use thiserror::Error;

/// Why a simulation could not be run or did not finish.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    /// The matrix exponential was asked for the nonlinear model.
    #[error("integrator \"exact\" (matrix exponential) needs model = \"linear\"")]
    ExactNeedsLinear,
    /// The matrix exponential was asked with a torque limit (a nonlinearity).
    #[error(
        "the exact (matrix exponential) linear simulation cannot apply a torque limit; use \
         integrator = \"rk4\" or \"dopri5\""
    )]
    ExactWithTorqueLimit,
    /// An initial state of the wrong size for the arm.
    #[error("the initial state needs {expected} values (4N + 4), got {got}")]
    StateSize {
        /// 4N + 4.
        expected: usize,
        /// Given.
        got: usize,
    },
    /// The RK4 step would be unstable for a closed-loop pole (|R(h λ)| > 1).
    #[error(
        "RK4 step dt = {dt:e} is unstable for the pole {pole_re:.6} {pole_im:+.6}j \
         (h|λ| = {h_lambda:.3}; RK4 needs h|λ| below about 2.8 on the imaginary axis and 2.785 \
         on the real axis): use dt <= {dt_max:.4e} or integrator = \"dopri5\""
    )]
    UnstableStep {
        /// The requested step.
        dt: f64,
        /// Real part of the offending pole.
        pole_re: f64,
        /// Imaginary part of the offending pole.
        pole_im: f64,
        /// dt · |λ|.
        h_lambda: f64,
        /// The largest stable step for all poles (slightly below the limit).
        dt_max: f64,
    },
    /// The mass matrix is not positive definite at some state.
    #[error("the mass matrix is not positive definite at t = {t} (deflections too large?)")]
    SingularMass {
        /// Time of the failure.
        t: f64,
    },
    /// The constraints of a prescribed motion cannot be solved: Qᵀ M⁻¹ Q is singular.
    #[error(
        "the prescribed motion's constraint system is singular at t = {t} (Q' M^-1 Q has no \
         inverse)"
    )]
    SingularConstraint {
        /// Time of the failure.
        t: f64,
    },
    /// A prescribed motion was asked of the linear model.
    #[error(
        "a prescribed input (simulation.input.kind = \"prescribed\") needs model = \
         \"nonlinear\""
    )]
    PrescribedNeedsNonlinear,
    /// The state became non-finite.
    #[error(
        "the state diverged (non-finite values) at t = {t}: reduce dt or use dopri5, or check \
         that the input (simulation.input) is of a size the arm can take"
    )]
    Diverged {
        /// Time of the failure.
        t: f64,
    },
    /// An output value (energy, a torque, a tip coordinate, ...) is not finite although the
    /// state is: it overflows f64.
    #[error(
        "the output {column} is not finite at t = {t}: the state is too large for its value \
         to be represented (is simulation.input, e.g. its magnitude, far beyond what the arm \
         can take?)"
    )]
    NotFinite {
        /// The column's name.
        column: String,
        /// The output time.
        t: f64,
    },
    /// An adaptive integrator used up `limits.steps` before t_end.
    #[error(
        "{integrator} took more than limits.steps = {allowed} steps and stopped at t = {t}; \
         raise it with --set limits.steps=N, loosen simulation.rtol, or use integrator = \
         \"rk4\" (its steps are known before it starts)"
    )]
    TooManySteps {
        /// "dopri5" or "dop853".
        integrator: &'static str,
        /// Time reached.
        t: f64,
        /// The limit.
        allowed: u64,
    },
    /// An adaptive integrator's step size stayed so small that t_end would need more steps
    /// than `limits.steps` leaves (found within a few thousand steps).
    #[error(
        "{integrator} at t = {t}: the step size has stayed at about {h:e}, so reaching t_end \
         needs about {needed:.3e} more steps than limits.steps = {allowed} allows{}; use \
         integrator = \"rk4\" with a stable dt (its cost is known before it starts), \
         model = \"linear\" with integrator = \"exact\", fewer modes, or a larger \
         --set limits.steps=N",
        if *stiff { " (the problem is stiff: the step is held by stability, not accuracy)" } else { "" }
    )]
    OutOfBudget {
        /// "dopri5" or "dop853".
        integrator: &'static str,
        /// Time reached.
        t: f64,
        /// The step size.
        h: f64,
        /// Steps still needed at that step size.
        needed: f64,
        /// The limit.
        allowed: u64,
        /// Whether the stiffness test had fired.
        stiff: bool,
    },
    /// An adaptive integrator's stiffness test fired with much of the run still to go.
    #[error(
        "{integrator}: the problem seems to become stiff at t = {t}: the step ({h:.3e}) is \
         held by stability, not accuracy, and about {needed:.3e} more steps would be needed; \
         use integrator = \"rk4\" with a stable dt (its cost is known before it starts), \
         model = \"linear\" with integrator = \"exact\", or fewer modes"
    )]
    Stiff {
        /// "dopri5" or "dop853".
        integrator: &'static str,
        /// Time reached.
        t: f64,
        /// The step size then.
        h: f64,
        /// Steps still needed at that size, (t_end − t) / h.
        needed: f64,
    },
    /// A count of the run is over its limit (`limits.rows` for results kept in memory).
    #[error(transparent)]
    OverLimit(#[from] crate::limits::OverLimit),
    /// Writing the rows failed (a full disk, a closed device).
    #[error(transparent)]
    Write(#[from] crate::io::WriteError),
    /// The reader of the rows went away (a closed pipe): the run stops, nothing is wrong.
    #[error("the output was closed at t = {t}")]
    Closed {
        /// Time of the last row offered.
        t: f64,
    },
    /// Our Dormand-Prince 5(4) gave up (step too small, too many steps, bad arguments).
    #[error("the adaptive integrator stopped: {0}")]
    Dopri5(#[from] dopri5::Dopri5Failure),
    /// ode_solvers' Dop853 gave up.
    #[error("the adaptive integrator stopped: {0}")]
    Dop853(#[from] adaptive::Dop853Failure),
    /// The run was cancelled through the cancel flag.
    #[error("simulation cancelled at t = {t}")]
    Cancelled {
        /// Time reached.
        t: f64,
    },
    /// Building the model failed.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Designing the controller failed.
    #[error(transparent)]
    Design(#[from] crate::design::DesignError),
}
