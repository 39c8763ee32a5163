//! The seam between a scenario document and the physics (spec/architecture.md, "Resolved
//! specs"): [`resolve`] checks every rule of spec/scenario.md once — ranges, lengths,
//! cross-key consistency, method-specific required keys — and returns typed values in
//! internal units (SI, or the nondimensional groups as given; angles in radians): the arm's
//! [`ArmParams`] or the beam's [`BeamChain`], the [`ControllerSpec`] and the [`SimPlan`].
//! After this nothing is a string choice and nothing is checked again; `check` runs it, so
//! it catches everything any command would reject.

mod arm;
pub use arm::formulation;
mod beam;
mod control;
mod sim;

use super::rules::{Check, conflict, fail};
use super::types::Scenario;
use crate::design::ControllerSpec;
use crate::error::Problem;
use crate::limits::{Limit, Limits, LimitsSpec, MAX_LIMIT};
use crate::model::arm::ArmParams;
use crate::model::beam::chain::BeamChain;
use crate::sim::SimPlan;
use crate::units::UnitSystem;

pub(super) use arm::resolve_arm;

/// What a scenario describes.
#[derive(Debug, Clone, PartialEq)]
pub enum System {
    /// A two-link arm (Maizza-Neto 1974).
    Arm(ArmParams),
    /// A single transfer-matrix beam (Girvin 1992).
    Beam(BeamChain),
}

/// A scenario resolved and validated: everything the model, design and simulation layers
/// take, and nothing they would have to check again.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    /// Display name.
    pub name: String,
    /// The unit system of the file (outputs are shown in it).
    pub units: UnitSystem,
    /// The arm or the beam.
    pub system: System,
    /// The controller (`ControllerSpec::None` without `[control]`).
    pub control: ControllerSpec,
    /// The simulation, when the scenario has `[simulation]`.
    pub simulation: Option<SimPlan>,
    /// Bounds on the work of one request (`[limits]`, defaults otherwise).
    pub limits: Limits,
}

impl Resolved {
    /// The arm's parameters, for an arm scenario.
    pub fn arm(&self) -> Option<&ArmParams> {
        match &self.system {
            System::Arm(a) => Some(a),
            System::Beam(_) => None,
        }
    }

    /// The beam, for a beam scenario.
    pub fn beam(&self) -> Option<&BeamChain> {
        match &self.system {
            System::Beam(b) => Some(b),
            System::Arm(_) => None,
        }
    }

    /// "arm" or "beam".
    pub fn kind(&self) -> &'static str {
        match self.system {
            System::Arm(_) => "arm",
            System::Beam(_) => "beam",
        }
    }
}

/// Check every rule and build the typed values; the first broken rule is returned.
pub fn resolve(s: &Scenario) -> Check<Resolved> {
    if s.name.trim().is_empty() {
        return fail("name", Problem::Empty);
    }
    let limits = resolve_limits(s.limits.as_ref())?;
    let system = match (&s.arm, &s.beam) {
        (Some(_), Some(_)) => {
            return conflict("beam", "a scenario holds an [arm] or a [beam], not both");
        }
        (None, None) => {
            return super::rules::missing("arm", "a scenario needs an [arm] or a [beam] section");
        }
        (Some(arm), None) => {
            if !matches!(
                s.units,
                UnitSystem::Si | UnitSystem::English | UnitSystem::Nondimensional
            ) {
                return fail(
                    "units",
                    Problem::Expected {
                        expected: "\"si\", \"english\" or \"nondimensional\" for an arm".into(),
                        got: format!("\"{}\"", s.units.name()),
                    },
                );
            }
            System::Arm(resolve_arm(arm, s.units)?)
        }
        (None, Some(beam)) => {
            if !matches!(s.units, UnitSystem::Si | UnitSystem::Consistent) {
                return fail(
                    "units",
                    Problem::Expected {
                        expected: "\"si\" or \"consistent\" for a beam".into(),
                        got: format!("\"{}\"", s.units.name()),
                    },
                );
            }
            System::Beam(beam::resolve_beam(beam, &limits)?)
        }
    };
    let control = match (&s.control, &system) {
        (None, _) => ControllerSpec::None,
        (Some(_), System::Beam(_)) => {
            return conflict(
                "control",
                "a [control] section needs an [arm]: a beam scenario has no controller",
            );
        }
        (Some(c), System::Arm(p)) => control::resolve_control(c, p, s.units)?,
    };
    let simulation = match (&s.simulation, &system) {
        (None, _) => None,
        (Some(_), System::Beam(_)) => {
            return conflict(
                "simulation",
                "a [simulation] section needs an [arm]: beams are not simulated",
            );
        }
        (Some(sim), System::Arm(p)) => Some(sim::resolve_sim(sim, p, s.units, &limits)?),
    };
    Ok(Resolved {
        name: s.name.clone(),
        units: s.units,
        system,
        control,
        simulation,
        limits,
    })
}

/// `[limits]`: each given value a whole number in 1..=2^53 (a float such as 1e9 is taken
/// if it is whole); the others at their defaults.
fn resolve_limits(spec: Option<&LimitsSpec>) -> Check<Limits> {
    let mut limits = Limits::default();
    let Some(spec) = spec else {
        return Ok(limits);
    };
    for which in Limit::ALL {
        let Some(v) = spec.get(which) else { continue };
        let key = format!("limits.{}", which.name());
        super::rules::positive(&key, v)?;
        if v.fract() != 0.0 || v > MAX_LIMIT as f64 {
            return fail(
                key,
                Problem::Expected {
                    expected: format!("a whole number from 1 to {MAX_LIMIT}"),
                    got: crate::table::fmt_exact(v),
                },
            );
        }
        *limits.get_mut(which) = v as u64;
    }
    Ok(limits)
}
