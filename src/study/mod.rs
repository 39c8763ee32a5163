//! Studies that edit a scenario and resolve it again: root loci against any key and the
//! two formulations side by side. They sit above `scenario`, `design` and `analysis`
//! (spec/architecture.md: model, design and sim never see a scenario).
//!
//! - [`sweep`]: root loci of the dominant poles; formulation comparison.

pub mod sweep;

use crate::design::DesignError;
use crate::error::ScenarioError;
use thiserror::Error;

/// Why a study could not be done.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StudyError {
    /// A value the study set breaks a scenario rule.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A design or model failure at some point.
    #[error(transparent)]
    Design(#[from] DesignError),
    /// The scenario describes a beam; the study needs an arm.
    #[error("this study needs an [arm] scenario (the scenario describes a beam)")]
    NotAnArm,
    /// The in-place path was asked of a controller without a rigid design.
    #[error("the controller has no rigid design (method grg or rigid-diagonal) to change")]
    NoRigidDesign,
    /// A simulation was asked of a scenario without `[simulation]`.
    #[error("the scenario has no [simulation] section (see scenarios/fig5_1.toml)")]
    NoSimulation,
    /// A simulation failed.
    #[error(transparent)]
    Sim(#[from] crate::sim::SimError),
    /// Stopped through the cancellation flag.
    #[error("cancelled")]
    Cancelled,
}

impl From<crate::linalg::LinalgError> for StudyError {
    fn from(e: crate::linalg::LinalgError) -> StudyError {
        StudyError::Design(e.into())
    }
}

use crate::analysis::ArmAnalysis;
use crate::design::bandwidth::{Bandwidth, BandwidthOptions};
use crate::scenario::Scenario;
use crate::sim::{SimOptions, SimResult};
use std::sync::atomic::AtomicBool;

/// The model, linearization, controller and poles of an arm scenario (resolved first).
pub fn analyse(s: &Scenario) -> Result<ArmAnalysis, StudyError> {
    sweep::analysis(&s.resolved()?)
}

/// Simulate an arm scenario's `[simulation]` with the caller's options.
pub fn simulate(
    s: &Scenario,
    options: &SimOptions,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<SimResult, StudyError> {
    let r = s.resolved()?;
    let plan = r.simulation.as_ref().ok_or(StudyError::NoSimulation)?;
    let plan = plan.with_options(options)?;
    let a = sweep::analysis(&r)?;
    Ok(crate::sim::run(&a, &plan, progress, cancel)?)
}

/// The arm bandwidth (thesis 4.3) of a GRG or rigid-diagonal arm scenario.
pub fn bandwidth(
    s: &Scenario,
    opts: BandwidthOptions,
    progress: &mut dyn FnMut(usize, usize),
    cancel: &AtomicBool,
) -> Result<Bandwidth, StudyError> {
    let r = s.resolved()?;
    let a = sweep::analysis(&r)?;
    Ok(crate::design::bandwidth::bandwidth(
        &a.arm, &a.linear, &r.control, opts, progress, cancel,
    )?)
}
