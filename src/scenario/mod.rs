//! Scenario files (spec/scenario.md): serde types for `scenarios/*.toml`, loading with
//! errors that name file, line, column and key path, validation of ranges, `--set`
//! overrides, and saving in the same format (a load-save round trip keeps every value).
//!
//! Angles in files are degrees; [`Scenario::arm_params`] returns radians and SI (or the
//! nondimensional groups as given). English inputs are converted to SI there.

mod locate;
mod overrides;
mod types;
mod validate;

pub use overrides::{apply_set, parse_set};
pub use types::*;

use crate::error::ScenarioError;
use crate::model::arm::{ArmParams, Formulation, LinkParams, PayloadParams};
use crate::units::{Dim, UnitSystem};

/// The default scenario the workbench opens on: the 1974 thesis's Example 3 with general
/// rigid gains ω = 4, ζ = 0.7 (spec/cli.md).
pub const DEFAULT_SCENARIO: &str = include_str!("../../scenarios/example3.toml");

impl Scenario {
    /// Parse and validate scenario text; `origin` names the file in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let de = toml::Deserializer::parse(text).map_err(|e| toml_error(text, origin, "", e))?;
        let scenario: Scenario = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = path_string(e.path());
            toml_error(text, origin, &path, e.into_inner())
        })?;
        scenario.validate().map_err(|(key, message)| {
            let (line, column) = locate::locate(text, &key);
            ScenarioError {
                origin: origin.to_string(),
                line,
                column,
                key,
                message,
            }
        })?;
        Ok(scenario)
    }

    /// Read, parse and validate a scenario file.
    pub fn load(path: &std::path::Path) -> Result<Scenario, ScenarioError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
            origin: origin.clone(),
            line: 0,
            column: 0,
            key: "(file)".into(),
            message: format!("cannot read: {e}"),
        })?;
        Scenario::from_toml_str(&text, &origin)
    }

    /// The embedded default scenario.
    pub fn default_scenario() -> Scenario {
        // ok: the embedded file is tested to parse (tests::default_parses).
        Scenario::from_toml_str(DEFAULT_SCENARIO, "<embedded example3.toml>")
            .expect("embedded default scenario is valid")
    }

    /// The scenario as TOML text, in the format it was read from.
    pub fn to_toml_string(&self) -> String {
        // ok: every field is a TOML-representable value (finite f64s, strings, arrays).
        toml::to_string(self).expect("scenario serializes")
    }

    /// The scenario with `KEY=VALUE` overrides applied (each re-validated).
    pub fn with_overrides(&self, sets: &[String]) -> Result<Scenario, ScenarioError> {
        let mut s = self.clone();
        for set in sets {
            s = overrides::apply_set_str(&s, set)?;
        }
        Ok(s)
    }

    /// Set a numeric controller setting (`control.omega`, `control.zeta`, either with `[i]`,
    /// or `control.design_theta2`) in place and validated, with no TOML round trip: the fast
    /// path of sweeps over the controller. Ok(false) when `key` is not one of these (use
    /// [`Scenario::with_overrides`]); unchanged on error.
    pub fn set_control_number(&mut self, key: &str, value: f64) -> Result<bool, ScenarioError> {
        overrides::set_control_number(self, key, value)
    }

    /// Resolved arm parameters in SI (or as given for nondimensional), angles in radians.
    pub fn arm_params(&self) -> Result<ArmParams, crate::error::ModelError> {
        let arm = self.arm.as_ref().ok_or_else(|| {
            crate::error::ModelError::Missing(format!(
                "scenario '{}' has no [arm] section (it describes a beam?)",
                self.name
            ))
        })?;
        Ok(resolve_arm(arm, self.units))
    }
}

/// Conversion factor to the internal unit set for a dimension.
pub fn to_internal(units: UnitSystem, dim: Dim) -> f64 {
    if units == UnitSystem::English {
        dim.english_to_si()
    } else {
        1.0
    }
}

fn resolve_arm(arm: &ArmSpec, units: UnitSystem) -> ArmParams {
    let f = |dim: Dim| to_internal(units, dim);
    let link = |l: &LinkSpec| {
        let (ei, mu) = l.ei_and_mass(units);
        let r2 = match (l.outer_diameter, l.inner_diameter) {
            (Some(o), i) => {
                let (re, ri) = (
                    0.5 * o * f(Dim::Length),
                    0.5 * i.unwrap_or(0.0) * f(Dim::Length),
                );
                (re * re + ri * ri) / 4.0
            }
            _ => 0.0,
        };
        LinkParams {
            length: l.length * f(Dim::Length),
            ei,
            mass_per_length: mu,
            section_radius2: r2,
        }
    };
    let payload = arm
        .payload
        .as_ref()
        .map(|p| PayloadParams {
            mass: p.mass * f(Dim::Mass),
            inertia: p.inertia * f(Dim::Inertia),
            length: p.length * f(Dim::Length),
        })
        .unwrap_or_default();
    ArmParams {
        links: [link(&arm.links[0]), link(&arm.links[1])],
        modes_per_link: arm.modes_per_link,
        joint_mass: arm.joint_mass * f(Dim::Mass),
        motor_inertia: arm.motor_inertia * f(Dim::Inertia),
        gravity: arm.gravity * f(Dim::Acceleration),
        payload,
        theta1: arm.theta1.to_radians(),
        theta2: arm.theta2.to_radians(),
        formulation: arm.formulation.resolve(),
        modal_damping: arm.modal_damping.clone().unwrap_or_default(),
    }
}

impl FormulationSpec {
    /// The preset with the three switches applied over it.
    pub fn resolve(&self) -> Formulation {
        let mut f = match self.preset {
            Preset::MaizzaNeto1974 => Formulation::MAIZZA_NETO_1974,
            Preset::Consistent => Formulation::CONSISTENT,
        };
        if let Some(r) = self.mode_roots {
            f.mode_roots = r.into();
        }
        if let Some(e) = self.elbow_reaction {
            f.elbow_reaction = e;
        }
        if let Some(k) = self.kinetic_energy {
            f.kinetic_energy = k.into();
        }
        f
    }
}

fn path_string(path: &serde_path_to_error::Path) -> String {
    let mut s = String::new();
    for seg in path.iter() {
        match seg {
            serde_path_to_error::Segment::Seq { index } => s.push_str(&format!("[{index}]")),
            serde_path_to_error::Segment::Map { key } => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(key);
            }
            serde_path_to_error::Segment::Enum { variant } => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(variant);
            }
            serde_path_to_error::Segment::Unknown => s.push_str(".?"),
        }
    }
    s
}

/// Turn a toml/serde error into a located scenario error.
fn toml_error(text: &str, origin: &str, path: &str, e: toml::de::Error) -> ScenarioError {
    let (line, column) = match e.span() {
        Some(span) => locate::line_col(text, span.start),
        None => locate::locate(text, path),
    };
    let mut key = path.to_string();
    let message = e.message().trim().replace('\n', " ");
    // An unknown key is reported at the parent: add the key itself to the path.
    if let Some(rest) = message.strip_prefix("unknown field `")
        && let Some(name) = rest.split('`').next()
        && !(key == name || key.ends_with(&format!(".{name}")))
    {
        key = if key.is_empty() {
            name.to_string()
        } else {
            format!("{key}.{name}")
        };
    }
    if key.is_empty() {
        key = "(file)".into();
    }
    ScenarioError {
        origin: origin.to_string(),
        line,
        column,
        key,
        message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_parses_and_round_trips() {
        let s = Scenario::default_scenario();
        let text = s.to_toml_string();
        let back = Scenario::from_toml_str(&text, "<saved>").unwrap();
        assert_eq!(s, back);
    }
}
