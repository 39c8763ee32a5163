//! Commands that start long work on the worker: `sweep` and `simulate`. Their arguments
//! are checked here, before anything starts.

use super::{Outcome, number};
use crate::tui::app::{App, Pane};
use crate::tui::error::TuiError;
use crate::tui::worker::Job;

/// `sweep KEY A B N`: a root locus of N values from A to B.
pub fn sweep(app: &mut App, args: &[&str]) -> Result<Outcome, TuiError> {
    let [key, a, b, n] = args else {
        return Err(TuiError::Usage {
            command: "sweep",
            usage: "KEY A B N",
        });
    };
    needs_arm(app, "sweep")?;
    let a = number("A", a)?;
    let b = number("B", b)?;
    let n: usize = n.parse().map_err(|_| TuiError::NotAWholeNumber {
        what: "N",
        word: n.to_string(),
    })?;
    if n < 1 {
        return Err(TuiError::OutOfRange {
            what: "N",
            range: "at least 1",
        });
    }
    // Each point is one eigen-decomposition: N is bounded by the scenario's
    // limits.sweep_points (raise it with `:set limits.sweep_points N`).
    let limits = app.scenario.resolved()?.limits;
    limits
        .allow(crate::limits::Limit::SweepPoints, n as f64)
        .map_err(|source| TuiError::OverLimit { what: "N", source })?;
    // Check the key once before starting: a bad key fails here, not in the worker.
    crate::study::sweep::with_value(&app.scenario, key, a)?;
    app.focus = Pane::RootLocus;
    Ok(Outcome::Start(Box::new(Job::Sweep {
        scenario: app.scenario.clone(),
        key: key.to_string(),
        values: crate::study::sweep::linspace(a, b, n),
    })))
}

/// `simulate [nonlinear]`: the scenario's `[simulation]`, the linear model overlaid unless
/// `nonlinear`.
pub fn simulate(app: &mut App, args: &[&str]) -> Result<Outcome, TuiError> {
    needs_arm(app, "simulate")?;
    if app.scenario.simulation.is_none() {
        return Err(TuiError::NoSimulation);
    }
    let overlay = args.first() != Some(&"nonlinear");
    app.focus = Pane::TimePlots;
    Ok(Outcome::Start(Box::new(Job::Simulate {
        scenario: app.scenario.clone(),
        overlay,
    })))
}

/// A command that works on the arm: refused with its name on a beam scenario (instead of
/// the error a key of `[arm]` or `[control]` would give deep inside).
pub fn needs_arm(app: &App, command: impl Into<String>) -> Result<(), TuiError> {
    if app.scenario.arm.is_none() && app.scenario.beam.is_some() {
        return Err(TuiError::NeedsArm {
            command: command.into(),
        });
    }
    Ok(())
}

/// A command that works on the beam: refused with its name on an arm scenario.
pub fn needs_beam(app: &App, command: impl Into<String>) -> Result<(), TuiError> {
    if app.scenario.beam.is_none() && app.scenario.arm.is_some() {
        return Err(TuiError::NeedsBeam {
            command: command.into(),
        });
    }
    Ok(())
}
