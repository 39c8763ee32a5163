//! Adaptive integration, output every `dt`: Dormand-Prince 5(4) by [`super::dopri5`] (our
//! allocation-free code, one run with Hairer's dense output at the output times), and
//! 8(5,3) `Dop853` by ode_solvers 0.6 (each output interval integrated to its end: its dense
//! output is not used; that crate allocates per step). The cancel flag and the progress
//! callback are served at every accepted step; a failure of the right-hand side (a mass
//! matrix that is no longer positive definite) stops the integration and is returned as
//! the error. Time in the scenario's time unit.

use super::SimError;
use super::dopri5::{self, Dopri5Error, Dopri5Failure, Dopri5Options, Dopri5Work};
use super::plan::Grid;
use super::trajectory::{Emit, SimStats};
use ode_solvers::dop_shared::IntegrationError;
use ode_solvers::{DVector, Dop853, OutputType, System};
use std::cell::{Cell, RefCell};
use std::sync::atomic::{AtomicBool, Ordering};
use thiserror::Error;

/// Why ode_solvers' Dop853 gave up: its `IntegrationError` with the same fields and words
/// (x is the time), and an output interval without an accepted step.
#[derive(Debug, Error, Clone, Copy, PartialEq)]
pub enum Dop853Failure {
    /// More than the allowed number of steps.
    #[error("Stopped at x = {t}. Need more than {steps} steps.")]
    MaxSteps {
        /// Time reached.
        t: f64,
        /// The step limit.
        steps: u32,
    },
    /// The step size underflowed.
    #[error("Stopped at x = {t}. Step size underflow.")]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
    },
    /// The stiffness test fired.
    #[error("The problem seems to become stiff at x = {t}.")]
    Stiff {
        /// Time reached.
        t: f64,
    },
    /// An output interval ended without an accepted step.
    #[error("no step taken at t = {t}")]
    NoStep {
        /// Start of the interval.
        t: f64,
    },
}

impl From<IntegrationError> for Dop853Failure {
    fn from(e: IntegrationError) -> Dop853Failure {
        match e {
            IntegrationError::MaxNumStepReached { x, n_step } => Dop853Failure::MaxSteps {
                t: x,
                steps: n_step,
            },
            IntegrationError::StepSizeUnderflow { x } => Dop853Failure::StepSizeUnderflow { t: x },
            IntegrationError::StiffnessDetected { x } => Dop853Failure::Stiff { t: x },
        }
    }
}

/// The right-hand side x' = f(t, x) of a simulation.
pub type Rhs<'a> = dyn Fn(f64, &[f64], &mut [f64]) -> Result<(), SimError> + 'a;

struct Sys<'a, 'b> {
    f: &'a Rhs<'a>,
    error: RefCell<Option<SimError>>,
    evals: Cell<u64>,
    cancel: &'a AtomicBool,
    progress: &'b mut dyn FnMut(f64),
    t_end: f64,
    last_reported: f64,
    stopped_at: Option<f64>,
}

impl System<f64, DVector<f64>> for Sys<'_, '_> {
    fn system(&self, t: f64, y: &DVector<f64>, dy: &mut DVector<f64>) {
        self.evals.set(self.evals.get() + 1);
        if self.error.borrow().is_some() {
            dy.fill(0.0);
            return;
        }
        if let Err(e) = (self.f)(t, y.as_slice(), dy.as_mut_slice()) {
            dy.fill(0.0);
            *self.error.borrow_mut() = Some(e);
        }
    }

    fn solout(&mut self, t: f64, y: &DVector<f64>, _dy: &DVector<f64>) -> bool {
        let frac = (t / self.t_end).clamp(0.0, 1.0);
        if frac - self.last_reported >= 0.01 {
            (self.progress)(frac);
            self.last_reported = frac;
        }
        let stop = self.cancel.load(Ordering::Relaxed)
            || self.error.borrow().is_some()
            || y.iter().any(|v| !v.is_finite());
        if stop {
            self.stopped_at = Some(t);
        }
        stop
    }
}

/// ode_solvers takes its system by value: lend it through a reference.
struct SysRef<'r, 'a, 'b>(&'r mut Sys<'a, 'b>);

impl System<f64, DVector<f64>> for SysRef<'_, '_, '_> {
    fn system(&self, t: f64, y: &DVector<f64>, dy: &mut DVector<f64>) {
        self.0.system(t, y, dy)
    }
    fn solout(&mut self, t: f64, y: &DVector<f64>, dy: &DVector<f64>) -> bool {
        self.0.solout(t, y, dy)
    }
}

/// Integrate x' = f(t, x) from 0 to `t_end` with Dop853, output at the grid's times, each
/// state handed to `emit` as it is reached; at most `max_steps` accepted plus rejected
/// steps in all (`limits.steps`).
///
/// (Dopri5 is one run of [`super::dopri5`] with dense output: [`integrate_dopri5`].)
/// Dop853 (ode_solvers) is run
/// output interval by output interval (sparse output, the step size carried over), so every
/// output is a true step point: an earlier session measured its dense output ~3e-7 off
/// whatever the tolerance (the energy of a conservative arm drifted by 3e-7 at dense points,
/// 1e-13 at step points); that was not re-checked for Dop853 since. Each interval may use
/// what is left of the budget; ode_solvers' own stiffness test (every 1000 steps) and a
/// step size that would need more steps to t_end than are left over 1000 accepted steps
/// stop the run early.
#[allow(
    clippy::too_many_arguments,
    reason = "the integrator's inputs are independent numbers; a struct would only rename them"
)]
pub fn integrate_dop853(
    f: &Rhs<'_>,
    x0: &[f64],
    grid: &Grid,
    tol: Tolerances,
    emit: &mut Emit<'_>,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<SimStats, SimError> {
    let t_end = grid.t_end;
    let mut sys = Sys {
        f,
        error: RefCell::new(None),
        evals: Cell::new(0),
        cancel,
        progress,
        t_end,
        last_reported: 0.0,
        stopped_at: None,
    };
    emit(0.0, x0)?;
    let mut y = DVector::from_column_slice(x0);
    let mut h = 0.0;
    let mut stats = SimStats::default();
    let mut over_budget: u64 = 0;
    for k in 0..grid.n {
        let (t0, t1) = (grid.time(k), grid.time(k + 1).min(t_end.max(grid.dt)));
        let span = t1 - t0;
        let used = stats.steps.saturating_add(stats.rejected);
        let left = tol.max_steps.saturating_sub(used);
        if left == 0 {
            return Err(SimError::TooManySteps {
                integrator: "dop853",
                t: t0,
                allowed: tol.max_steps,
            });
        }
        let nmax = u32::try_from(left).unwrap_or(u32::MAX);
        let (result, x_out, y_out) = {
            let mut s = Dop853::from_param(
                SysRef(&mut sys),
                t0,
                t1,
                span,
                y.clone(),
                tol.rtol,
                tol.atol,
                0.9,
                0.0,
                0.333,
                6.0,
                span,
                h,
                nmax,
                1000,
                OutputType::Sparse,
            );
            let r = s.integrate();
            (r, s.x_out().clone(), s.y_out().clone())
        };
        if let Some(e) = sys.error.borrow_mut().take() {
            return Err(e);
        }
        if let Some(t) = sys.stopped_at {
            if cancel.load(Ordering::Relaxed) {
                return Err(SimError::Cancelled { t });
            }
            return Err(SimError::Diverged { t });
        }
        let st = match result {
            Ok(st) => st,
            Err(IntegrationError::MaxNumStepReached { x, .. }) => {
                return Err(SimError::TooManySteps {
                    integrator: "dop853",
                    t: x,
                    allowed: tol.max_steps,
                });
            }
            Err(IntegrationError::StiffnessDetected { x }) => {
                let h = if h > 0.0 { h } else { span };
                return Err(SimError::Stiff {
                    integrator: "dop853",
                    t: x,
                    h,
                    needed: (t_end - x) / h,
                });
            }
            Err(e) => return Err(Dop853Failure::from(e).into()),
        };
        stats.steps += st.accepted_steps as u64;
        stats.rejected += st.rejected_steps as u64;
        let n = x_out.len();
        let Some(last) = y_out.last() else {
            return Err(Dop853Failure::NoStep { t: t0 }.into());
        };
        y = last.clone();
        if n >= 2 {
            h = x_out[n - 1] - x_out[n - 2];
        }
        emit(t1, y.as_slice())?;
        if cancel.load(Ordering::Relaxed) {
            return Err(SimError::Cancelled { t: t1 });
        }
        // The budget, checked at interval ends: steps still needed at the current step size
        // against what is left.
        let left = tol
            .max_steps
            .saturating_sub(stats.steps.saturating_add(stats.rejected));
        let needed = if h > 0.0 { (t_end - t1) / h } else { 0.0 };
        if needed > left as f64 {
            over_budget = over_budget.saturating_add(st.accepted_steps as u64);
            if over_budget >= 1000 {
                return Err(SimError::OutOfBudget {
                    integrator: "dop853",
                    t: t1,
                    h,
                    needed,
                    allowed: tol.max_steps,
                    stiff: false,
                });
            }
        } else {
            over_budget = 0;
        }
    }
    (sys.progress)(1.0);
    stats.rhs_evals = sys.evals.get();
    Ok(stats)
}

/// Dopri5 stops at a positive stiffness test when t_end is more than this many steps away
/// (a stiff run that is nearly done is finished): 1e5 steps of the 12-state arm take
/// seconds, what lies beyond is what made stiff runs take minutes before failing.
pub const STIFF_PATIENCE: u64 = 1_000_000;

/// Tolerances and step budget of an adaptive run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (state units).
    pub atol: f64,
    /// Most accepted plus rejected steps (`limits.steps`).
    pub max_steps: u64,
}

/// Dormand-Prince 5(4) from 0 to `t_end`, one run, states interpolated at every multiple of
/// `dt` (and at `t_end`) by the 4th-order dense output and handed to `emit` as they are
/// reached; step control as Hairer's DOPRI5 (safety 0.9, PI β = 0.04, step ratio in
/// [0.2, 10]); at most `max_steps` steps (`limits.steps`), an early stop when the step
/// size would need more than the steps left for 1000 accepted steps in a row, and one when
/// DOPRI5's stiffness test fires with more than [`STIFF_PATIENCE`] steps to go (both within
/// a few thousand steps, not after the whole budget). Allocates nothing per step.
#[allow(
    clippy::too_many_arguments,
    reason = "the integrator's inputs are independent numbers; a struct would only rename them"
)]
pub fn integrate_dopri5(
    f: &Rhs<'_>,
    x0: &[f64],
    t_end: f64,
    dt: f64,
    tol: Tolerances,
    emit: &mut Emit<'_>,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<SimStats, SimError> {
    let mut work = Dopri5Work::new(x0.len());
    let opts = Dopri5Options {
        rtol: tol.rtol,
        atol: tol.atol,
        max_steps: tol.max_steps,
        stiff_patience: STIFF_PATIENCE,
        budget_window: 1000,
        ..Dopri5Options::default()
    };
    let mut rhs = |t: f64, x: &[f64], dx: &mut [f64]| f(t, x, dx);
    let mut last_reported = 0.0;
    let mut diverged = false;
    let emitted: RefCell<Option<SimError>> = RefCell::new(None);
    let result = dopri5::integrate(
        &mut rhs,
        0.0,
        x0,
        t_end,
        dt,
        &opts,
        &mut work,
        &mut |t, x| {
            let mut e = emitted.borrow_mut();
            if e.is_none()
                && let Err(err) = emit(t, x)
            {
                *e = Some(err);
            }
        },
        &mut |t, x| {
            let frac = (t / t_end).clamp(0.0, 1.0);
            if frac - last_reported >= 0.01 {
                progress(frac);
                last_reported = frac;
            }
            diverged = x.iter().any(|v| !v.is_finite());
            !diverged && !cancel.load(Ordering::Relaxed) && emitted.borrow().is_none()
        },
    );
    if let Some(e) = emitted.into_inner() {
        return Err(e);
    }
    match result {
        Ok(st) => {
            progress(1.0);
            Ok(SimStats {
                rhs_evals: st.rhs_evals,
                steps: st.accepted,
                rejected: st.rejected,
            })
        }
        Err(Dopri5Error::Rhs(e)) => Err(e),
        Err(Dopri5Error::Stopped { t }) if diverged => Err(SimError::Diverged { t }),
        Err(Dopri5Error::Stopped { t }) => Err(SimError::Cancelled { t }),
        Err(Dopri5Error::Failed(Dopri5Failure::MaxSteps { t })) => Err(SimError::TooManySteps {
            integrator: "dopri5",
            t,
            allowed: tol.max_steps,
        }),
        Err(Dopri5Error::Failed(Dopri5Failure::Stiff { t, h, needed })) => Err(SimError::Stiff {
            integrator: "dopri5",
            t,
            h,
            needed,
        }),
        Err(Dopri5Error::Failed(Dopri5Failure::OutOfBudget {
            t,
            h,
            needed,
            stiff,
            ..
        })) => Err(SimError::OutOfBudget {
            integrator: "dopri5",
            t,
            h,
            needed,
            allowed: tol.max_steps,
            stiff,
        }),
        Err(Dopri5Error::Failed(e)) => Err(e.into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The integrators' own failures arrive typed, with the words they had as strings.
    #[test]
    fn integrator_failures_are_typed() {
        let f = |_: f64, x: &[f64], dx: &mut [f64]| -> Result<(), SimError> {
            dx[0] = -x[0];
            Ok(())
        };
        let never = AtomicBool::new(false);
        let tol = Tolerances {
            rtol: 0.0,
            atol: 0.0,
            max_steps: 1000,
        };
        let e = integrate_dopri5(
            &f,
            &[1.0],
            1.0,
            0.1,
            tol,
            &mut |_, _| Ok(()),
            &mut |_| {},
            &never,
        )
        .unwrap_err();
        assert_eq!(
            e,
            SimError::Dopri5(Dopri5Failure::BadInput {
                reason: "rtol and atol must be >= 0, not both 0"
            })
        );
        assert_eq!(
            e.to_string(),
            "the adaptive integrator stopped: dopri5: rtol and atol must be >= 0, not both 0"
        );
        let stiff = Dop853Failure::from(IntegrationError::StiffnessDetected { x: 1.5 });
        assert_eq!(stiff, Dop853Failure::Stiff { t: 1.5 });
        assert_eq!(
            SimError::from(stiff).to_string(),
            "the adaptive integrator stopped: The problem seems to become stiff at x = 1.5."
        );
        let many = IntegrationError::MaxNumStepReached { x: 2.0, n_step: 7 };
        assert_eq!(
            Dop853Failure::from(many),
            Dop853Failure::MaxSteps { t: 2.0, steps: 7 }
        );
    }
}
