//! Parameter studies of the closed loop (Maizza-Neto 1974, Figs. 4.3-4.14): root loci of the
//! dominant poles against a scenario parameter, and the same controller spec in the 1974 and
//! the consistent formulation side by side (errata: the elbow reaction moves GRG's dominant
//! pole at ω = 4 from −1.540 ± 3.775j to −0.971 ± 3.484j). Poles in rad/s (units of w_d).

use super::{DesignError, dominant_rows, max_re};
use crate::analysis::{ArmAnalysis, Pole};
use crate::design;
use crate::linalg::{C64, EigenWorkspace, eigenvalues_in};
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
/// `arm.links[1].ei`). Numeric controller keys ([`Scenario::set_control_number`]) take the
/// fast path [`sweep_control`]; any other key rebuilds the scenario through
/// `Scenario::with_overrides` and the whole analysis at each point. Both give the same
/// numbers, bit for bit.
pub fn sweep_key(
    s: &Scenario,
    key: &str,
    values: &[f64],
    progress: &mut dyn FnMut(usize, usize),
    cancel: &AtomicBool,
) -> Result<Vec<SweepPoint>, DesignError> {
    if let Some(&v) = values.first()
        && s.clone().set_control_number(key, v)?
    {
        return sweep_control(s, key, values, progress, cancel);
    }
    let mut eval = |v: f64| scenario_poles(&with_value(s, key, v)?);
    sweep_with(values, &mut eval, progress, cancel)
}

/// Root locus against a numeric controller key: the model, its linearization and the open
/// loop are built once; each point sets the key in place, designs the gains and finds the
/// closed-loop eigenvalues with reused buffers (K, A + B K and the eigenvalue work space):
/// for GRG and rigid-diagonal designs a point allocates only its result row.
/// Fails with the key's message when a value is out of range (e.g. ω ≤ 0).
pub fn sweep_control(
    s: &Scenario,
    key: &str,
    values: &[f64],
    progress: &mut dyn FnMut(usize, usize),
    cancel: &AtomicBool,
) -> Result<Vec<SweepPoint>, DesignError> {
    let base = ArmAnalysis::new(s)?;
    let lin = &base.linear;
    let n = lin.a.nrows();
    let mut current = s.clone();
    let mut ws = EigenWorkspace::new(n);
    let mut bk = DMatrix::zeros(n, n);
    let mut k = DMatrix::zeros(2, n);
    let mut closed = lin.a.clone();
    let mut poles = Vec::with_capacity(n);
    let mut out = Vec::with_capacity(values.len());
    for (i, &v) in values.iter().enumerate() {
        if cancel.load(Ordering::Relaxed) {
            return Err(DesignError::Cancelled);
        }
        current.set_control_number(key, v)?;
        let spectrum: &[C64] = if design::controller_into(&current, &base.arm, &mut k)? {
            // A + (B K), in the order `&a + &b * k` of the general path.
            lin.b.mul_to(&k, &mut bk);
            closed.zip_zip_apply(&lin.a, &bk, |c, a, p| *c = a + p);
            eigenvalues_in(&mut ws, &closed, &mut poles)?;
            &poles
        } else {
            &base.open
        };
        out.push(SweepPoint {
            value: v,
            poles: dominant_rows(spectrum),
            max_re: max_re(spectrum),
        });
        progress(i + 1, values.len());
    }
    Ok(out)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn example3() -> Scenario {
        Scenario::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenarios/example3.toml"
        )))
        .unwrap()
    }

    /// The fast path gives exactly the numbers of a full rebuild at every point (the same
    /// functions on the same inputs), for a list key, an indexed key and the design angle.
    #[test]
    fn fast_path_equals_full_rebuild() {
        let s = example3();
        let never = AtomicBool::new(false);
        for (key, values) in [
            ("control.omega", linspace(1.0, 8.0, 7)),
            ("control.zeta[1]", linspace(0.3, 0.9, 4)),
            ("control.design_theta2", linspace(0.0, 90.0, 3)),
        ] {
            let fast = sweep_control(&s, key, &values, &mut |_, _| {}, &never).unwrap();
            let mut eval = |v: f64| scenario_poles(&with_value(&s, key, v)?);
            let slow = sweep_with(&values, &mut eval, &mut |_, _| {}, &never).unwrap();
            assert_eq!(fast, slow, "{key}");
        }
    }

    /// A value out of range stops the sweep with the key's message.
    #[test]
    fn out_of_range_value_names_the_key() {
        let never = AtomicBool::new(false);
        let r = sweep_key(
            &example3(),
            "control.omega",
            &[2.0, -1.0],
            &mut |_, _| {},
            &never,
        );
        let Err(DesignError::Scenario(e)) = r else {
            panic!("expected a scenario error, got {r:?}");
        };
        assert_eq!(e.key, "control.omega");
        assert!(e.message.contains("positive"), "{}", e.message);
    }
}
