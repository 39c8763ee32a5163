//! Where a result came from: the scenario state (and file) a worker job ran on, so a result
//! pane can say it is stale once the scenario changes or another file is loaded. Computed
//! in `update` after every action ([`stale_note`]), drawn by `view` on the pane's border.

use super::views::fields;
use crate::scenario::Scenario;

/// The scenario state a result was computed from.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    /// The scenario as it was when the job started.
    pub scenario: Scenario,
    /// Its file's name (`fig5_1.toml`; `untitled` without one).
    pub file: String,
}

/// Why a result from `from` no longer describes `current` (of file `file`), or `None` when
/// it still does: another file, or the keys whose values changed since (the first two,
/// and how many more).
pub fn stale_note(from: &Provenance, current: &Scenario, file: &str) -> Option<String> {
    if from.file != file {
        return Some(format!("stale: from {}", from.file));
    }
    if &from.scenario == current {
        return None;
    }
    let old = fields(&from.scenario);
    let new = fields(current);
    let mut changed: Vec<&str> = new
        .iter()
        .filter(|f| !old.iter().any(|o| o.key == f.key && o.value == f.value))
        .map(|f| f.key.as_str())
        .collect();
    // Keys that went away (a section removed) count as changes too.
    for o in &old {
        if !new.iter().any(|f| f.key == o.key) {
            changed.push(o.key.as_str());
        }
    }
    Some(match changed.len() {
        0 => "stale: the scenario changed since".to_string(),
        1 => format!("stale: {} changed since", changed[0]),
        2 => format!("stale: {}, {} changed since", changed[0], changed[1]),
        n => format!(
            "stale: {}, {} and {} more changed since",
            changed[0],
            changed[1],
            n - 2
        ),
    })
}
