//! Parameter studies of the closed loop (Maizza-Neto 1974, Figs. 4.3-4.14): root loci of the
//! dominant poles against a scenario parameter, and the same controller spec in the 1974 and
//! the consistent formulation side by side (errata: the elbow reaction moves GRG's dominant
//! pole at ω = 4 from −1.540 ± 3.775j to −0.971 ± 3.484j). Poles in rad/s (units of w_d).

use super::{DesignError, dominant_rows, max_re};
use crate::analysis::{ArmAnalysis, Pole};
use crate::linalg::C64;
use crate::scenario::Scenario;
use nalgebra::DMatrix;
use serde::Serialize;
use std::sync::atomic::{AtomicBool, Ordering};

/// One point of a root locus (spec/cli.md `sweep` JSON shape).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    /// The parameter value.
    pub value: f64,
    /// The dominant poles (analysis::dominant).
    pub poles: Vec<Pole>,
    /// Largest real part over all poles.
    pub max_re: f64,
}

/// `steps` values from `from` to `to` inclusive (one value `from` when steps is 1).
pub fn linspace(from: f64, to: f64, steps: usize) -> Vec<f64> {
    match steps {
        0 => Vec::new(),
        1 => vec![from],
        _ => (0..steps)
            .map(|i| from + (to - from) * i as f64 / (steps - 1) as f64)
            .collect(),
    }
}

/// The loop's sorted poles for a scenario: closed with a controller, open without.
pub fn scenario_poles(s: &Scenario) -> Result<Vec<C64>, DesignError> {
    let a = ArmAnalysis::new(s)?;
    Ok(a.closed.unwrap_or(a.open))
}

/// Root locus through any evaluation: `eval(value)` returns the sorted spectrum. Calls
/// `progress(done, total)` after each point; stops with [`DesignError::Cancelled`] when
/// `cancel` is set.
pub fn sweep_with(
    values: &[f64],
    eval: &mut dyn FnMut(f64) -> Result<Vec<C64>, DesignError>,
    progress: &mut dyn FnMut(usize, usize),
    cancel: &AtomicBool,
) -> Result<Vec<SweepPoint>, DesignError> {
    let mut out = Vec::with_capacity(values.len());
    for (i, &v) in values.iter().enumerate() {
        if cancel.load(Ordering::Relaxed) {
            return Err(DesignError::Cancelled);
        }
        let poles = eval(v)?;
        out.push(SweepPoint {
            value: v,
            poles: dominant_rows(&poles),
            max_re: max_re(&poles),
        });
        progress(i + 1, values.len());
    }
    Ok(out)
}

/// The scenario with `key` set to `value` (a scalar on a list key sets every element).
pub fn with_value(s: &Scenario, key: &str, value: f64) -> Result<Scenario, DesignError> {
    Ok(s.with_overrides(&[format!("{key}={value:?}")])?)
}

/// Root locus of the scenario's loop against the key path `key` (e.g. `control.omega`,
/// `arm.links[1].ei`), applied through `Scenario::with_overrides`.
pub fn sweep_key(
    s: &Scenario,
    key: &str,
    values: &[f64],
    progress: &mut dyn FnMut(usize, usize),
    cancel: &AtomicBool,
) -> Result<Vec<SweepPoint>, DesignError> {
    let mut eval = |v: f64| scenario_poles(&with_value(s, key, v)?);
    sweep_with(values, &mut eval, progress, cancel)
}

/// The scenario's loop in one formulation.
#[derive(Debug, Clone)]
pub struct FormulationResult {
    /// "maizza-neto-1974" or "consistent".
    pub formulation: &'static str,
    /// Gains designed in this formulation (None without a controller).
    pub gains: Option<DMatrix<f64>>,
    /// All poles, sorted.
    pub poles: Vec<C64>,
    /// The dominant poles.
    pub dominant: Vec<Pole>,
    /// Largest real part.
    pub max_re: f64,
}

/// The scenario under a formulation preset, with the three switches set explicitly so that
/// no per-key override in the file survives.
pub fn in_formulation(s: &Scenario, consistent: bool) -> Result<Scenario, DesignError> {
    let sets: Vec<String> = if consistent {
        [
            "preset=consistent",
            "mode_roots=exact",
            "elbow_reaction=true",
            "kinetic_energy=full",
        ]
    } else {
        [
            "preset=maizza-neto-1974",
            "mode_roots=thesis",
            "elbow_reaction=false",
            "kinetic_energy=thesis",
        ]
    }
    .iter()
    .map(|kv| format!("arm.formulation.{kv}"))
    .collect();
    Ok(s.with_overrides(&sets)?)
}

/// The same controller spec designed and evaluated in the 1974 and in the consistent
/// formulation: `[1974, consistent]`.
pub fn compare_formulations(s: &Scenario) -> Result<[FormulationResult; 2], DesignError> {
    let one = |consistent: bool| -> Result<FormulationResult, DesignError> {
        let a = ArmAnalysis::new(&in_formulation(s, consistent)?)?;
        let poles = a.closed.clone().unwrap_or_else(|| a.open.clone());
        Ok(FormulationResult {
            formulation: if consistent {
                "consistent"
            } else {
                "maizza-neto-1974"
            },
            gains: a.gains,
            dominant: dominant_rows(&poles),
            max_re: max_re(&poles),
            poles,
        })
    };
    Ok([one(false)?, one(true)?])
}
