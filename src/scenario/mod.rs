//! Scenario files (spec/scenario.md): serde types for `scenarios/*.toml`, loading with
//! errors that name file, line, column and key path, `--set` overrides applied together,
//! the one [`resolve`] step that checks every rule and returns typed values, and saving in
//! the same format (a load-save round trip keeps every value).
//!
//! Angles in files are degrees; the resolved values are radians and SI (or the
//! nondimensional groups as given). English inputs are converted to SI by `resolve`.

mod document;
pub mod examples;
mod locate;
mod overrides;
mod resolve;
pub mod rules;
mod types;

pub use document::{Document, read_text};
pub use overrides::{Override, apply_override};
pub use resolve::{Resolved, System, formulation, resolve};
pub use types::*;

use crate::error::{Problem, ScenarioError};
use rules::Invalid;

/// The default scenario the workbench opens on: the 1974 thesis's Example 3 with general
/// rigid gains ω = 4, ζ = 0.7 (spec/cli.md).
pub const DEFAULT_SCENARIO: &str = include_str!("../../scenarios/example3.toml");

/// A scenario read and resolved: the document (for saving and editing) and its typed,
/// validated values (for computing).
#[derive(Debug, Clone, PartialEq)]
pub struct Loaded {
    /// The document's values.
    pub scenario: Scenario,
    /// Everything resolved.
    pub resolved: Resolved,
}

/// Read a scenario file (or the embedded example a missing path names:
/// [`Document::open`]), apply the overrides, resolve.
pub fn load(path: &std::path::Path, sets: &[Override]) -> Result<Loaded, ScenarioError> {
    let mut doc = Document::open(path)?;
    doc.apply(sets)?;
    doc.load()
}

impl Scenario {
    /// Parse and validate scenario text; `origin` names the file in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        Ok(Document::parse(text, origin)?.load()?.scenario)
    }

    /// Read, parse and validate a scenario file.
    pub fn load(path: &std::path::Path) -> Result<Scenario, ScenarioError> {
        Ok(load(path, &[])?.scenario)
    }

    /// The embedded default scenario.
    pub fn default_scenario() -> Scenario {
        // ok: the embedded file is tested to parse (tests::default_parses_and_round_trips).
        Scenario::from_toml_str(DEFAULT_SCENARIO, "<embedded example3.toml>")
            .expect("embedded default scenario is valid")
    }

    /// The scenario as TOML text, in the format it was read from.
    pub fn to_toml_string(&self) -> String {
        // ok: every field is a TOML-representable value (finite f64s, strings, arrays).
        toml::to_string(self).expect("scenario serializes")
    }

    /// The scenario as a TOML document (origin `<edit>`, no text to locate errors in).
    pub fn document(&self) -> Document {
        Document::of(self)
    }

    /// Resolve this scenario (every rule checked; errors unlocated, origin `<edit>`).
    pub fn resolved(&self) -> Result<Resolved, ScenarioError> {
        resolve(self).map_err(|Invalid { key, problem }| ScenarioError {
            origin: "<edit>".into(),
            line: 0,
            column: 0,
            key,
            problem,
        })
    }

    /// The scenario with `--set`-style `KEY=VALUE` strings applied together and checked
    /// (scripts and tests; [`Scenario::with_overrides`] takes parsed overrides).
    pub fn with_sets<S: AsRef<str>>(&self, sets: &[S]) -> Result<Scenario, ScenarioError> {
        let overrides = sets
            .iter()
            .map(|s| {
                Override::parse(s.as_ref()).map_err(|e| ScenarioError {
                    origin: format!("--set {}", s.as_ref()),
                    line: 0,
                    column: 0,
                    key: "(set)".into(),
                    problem: Problem::Override(e),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(self.with_overrides(&overrides)?.scenario)
    }

    /// The resolved arm parameters (SI or nondimensional, radians); an error for a beam.
    pub fn arm_params(&self) -> Result<crate::model::arm::ArmParams, ScenarioError> {
        let r = self.resolved()?;
        match r.system {
            System::Arm(p) => Ok(p),
            System::Beam(_) => Err(ScenarioError {
                origin: "<edit>".into(),
                line: 0,
                column: 0,
                key: "arm".into(),
                problem: Problem::Missing {
                    needed_by: "the scenario describes a beam, not an arm".into(),
                },
            }),
        }
    }

    /// The scenario with `KEY=VALUE` overrides applied together, then resolved once.
    pub fn with_overrides(&self, sets: &[Override]) -> Result<Loaded, ScenarioError> {
        let mut doc = self.document();
        doc.apply(sets)?;
        doc.load()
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

/// Turn a toml/serde error into a located scenario error (`text` empty: unlocated).
fn toml_error(
    text: &str,
    origin: &str,
    path: &str,
    message: String,
    span: Option<std::ops::Range<usize>>,
) -> ScenarioError {
    let mut key = path.to_string();
    let message = message.trim().replace('\n', " ");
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
    let (line, column) = match (span, text.is_empty()) {
        (_, true) => (0, 0),
        (Some(span), false) => locate::line_col(text, span.start),
        (None, false) => locate::locate(text, &key),
    };
    if key.is_empty() {
        key = "(file)".into();
    }
    ScenarioError {
        origin: origin.to_string(),
        line,
        column,
        key,
        problem: Problem::Format { message },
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
