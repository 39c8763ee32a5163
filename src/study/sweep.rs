//! Parameter studies of the closed loop (Maizza-Neto 1974, Figs. 4.3-4.14): root loci of the
//! dominant poles against a scenario key, and the same controller spec in the 1974 and the
//! consistent formulation side by side (errata: the elbow reaction moves GRG's dominant pole
//! at ω = 4 from −1.540 ± 3.775j to −0.971 ± 3.484j). A study edits the scenario document
//! and resolves it again at each point (the fast path edits the resolved controller with the
//! same rules). Poles in rad/s (units of w_d).

use super::StudyError;
use crate::analysis::ArmAnalysis;
use crate::design::{self, ControllerSpec};
use crate::linalg::{C64, EigenWorkspace, eigenvalues_in};
use crate::model::arm::{Formulation, Potential};
use crate::scenario::{Loaded, Override, Resolved, Scenario, rules};
use crate::spectrum::{Pole, dominant_rows, max_re};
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

pub use crate::design::bandwidth::linspace;

/// The loop's sorted poles of a resolved arm: closed with a controller, open without.
fn scenario_poles(r: &Resolved) -> Result<Vec<C64>, StudyError> {
    let a = analysis(r)?;
    Ok(a.closed.unwrap_or(a.open))
}

/// The model, linearization, controller and poles of a resolved arm scenario.
pub fn analysis(r: &Resolved) -> Result<ArmAnalysis, StudyError> {
    let arm = r.arm().ok_or(StudyError::NotAnArm)?;
    Ok(ArmAnalysis::new(arm, &r.control)?)
}

/// Root locus through any evaluation: `eval(value)` returns the sorted spectrum; point i
/// of `count` is at `value(i)` and is handed to `each` as soon as it is computed (nothing
/// is kept). Calls `progress(done, total)` after each point; stops with
/// [`StudyError::Cancelled`] when `cancel` is set.
fn sweep_with<E: From<StudyError>>(
    count: usize,
    value: &dyn Fn(usize) -> f64,
    eval: &mut dyn FnMut(f64) -> Result<Vec<C64>, StudyError>,
    each: &mut dyn FnMut(usize, SweepPoint) -> Result<(), E>,
    progress: &mut dyn FnMut(usize, usize),
    cancel: &AtomicBool,
) -> Result<(), E> {
    for i in 0..count {
        if cancel.load(Ordering::Relaxed) {
            return Err(StudyError::Cancelled.into());
        }
        let v = value(i);
        let poles = eval(v)?;
        each(
            i,
            SweepPoint {
                value: v,
                poles: dominant_rows(&poles),
                max_re: max_re(&poles),
            },
        )?;
        progress(i + 1, count);
    }
    Ok(())
}

/// The `i`-th of `count` values from `from` to `to` inclusive, as [`linspace`] gives them
/// (for sweeps that stream their points without holding the values).
pub fn linspace_at(from: f64, to: f64, count: usize, i: usize) -> f64 {
    if count <= 1 {
        from
    } else {
        from + (to - from) * i as f64 / (count - 1) as f64
    }
}

/// The scenario with `key` set to `value` (a scalar on a list key sets every element),
/// resolved; errors name `--set KEY=VALUE`.
pub fn with_value(s: &Scenario, key: &str, value: f64) -> Result<Loaded, StudyError> {
    let o = Override::new(key, format!("{value:?}"), format!("--set {key}={value:?}"));
    Ok(s.with_overrides(&[o])?)
}

/// A numeric setting of a rigid design that a sweep can change in place.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Knob {
    /// `control.omega` (None: both joints) or `control.omega[i]`.
    Omega(Option<usize>),
    /// `control.zeta`, `control.zeta[i]`.
    Zeta(Option<usize>),
    /// `control.design_theta2` [deg].
    DesignTheta2,
}

fn knob(key: &str) -> Option<Knob> {
    let rest = key.strip_prefix("control.")?;
    let (name, index) = match rest.split_once('[') {
        Some((n, i)) => {
            let i = i.strip_suffix(']')?.parse::<usize>().ok()?;
            if i > 1 {
                return None;
            }
            (n, Some(i))
        }
        None => (rest, None),
    };
    match (name, index) {
        ("omega", i) => Some(Knob::Omega(i)),
        ("zeta", i) => Some(Knob::Zeta(i)),
        ("design_theta2", None) => Some(Knob::DesignTheta2),
        _ => None,
    }
}

/// Set a knob of the rigid design in `spec` to `v`, with the rules `resolve` applies
/// (ω, ζ > 0 and finite; the angle finite, degrees to radians).
fn set_knob(spec: &mut ControllerSpec, key: &str, k: Knob, v: f64) -> Result<(), StudyError> {
    let label = || format!("--set {key}={v:?}");
    let located = |e: rules::Invalid| crate::error::ScenarioError {
        origin: label(),
        line: 0,
        column: 0,
        key: e.key,
        problem: e.problem,
    };
    let Some(r) = spec.rigid_mut() else {
        return Err(StudyError::NoRigidDesign);
    };
    // The rule is checked on the value first, so that a valid point builds no key text
    // (a locus point allocates only its result row).
    let pair = |list: &mut [f64; 2], name: &str, i: Option<usize>| -> Result<(), StudyError> {
        for (j, slot) in list.iter_mut().enumerate() {
            if i.is_none_or(|i| i == j) {
                *slot = if v.is_finite() && v > 0.0 {
                    v
                } else {
                    rules::positive(&format!("control.{name}[{j}]"), v).map_err(located)?
                };
            }
        }
        Ok(())
    };
    match k {
        Knob::Omega(i) => pair(&mut r.omega, "omega", i)?,
        Knob::Zeta(i) => pair(&mut r.zeta, "zeta", i)?,
        Knob::DesignTheta2 => {
            r.design_theta2 = rules::finite("control.design_theta2", v)
                .map_err(located)?
                .to_radians();
        }
    }
    Ok(())
}

/// Root locus of the scenario's loop against the key path `key` (e.g. `control.omega`,
/// `arm.links[1].ei`). The numeric settings of a GRG or rigid-diagonal design take the fast
/// path [`sweep_control`]; any other key edits the document and resolves it again at each
/// point, with the whole analysis. Both give the same numbers, bit for bit.
pub fn sweep_key(
    s: &Scenario,
    key: &str,
    values: &[f64],
    progress: &mut dyn FnMut(usize, usize),
    cancel: &AtomicBool,
) -> Result<Vec<SweepPoint>, StudyError> {
    collect(values, |value, each| {
        sweep_key_each(s, key, values.len(), value, each, progress, cancel)
    })
}

/// [`sweep_key`] point by point: point i of `count` is at `value(i)` and is handed to
/// `each` as soon as it is computed, so a sweep of any length runs in constant memory
/// (the caller bounds `count` by `limits.sweep_points`).
pub fn sweep_key_each<E: From<StudyError>>(
    s: &Scenario,
    key: &str,
    count: usize,
    value: &dyn Fn(usize) -> f64,
    each: &mut dyn FnMut(usize, SweepPoint) -> Result<(), E>,
    progress: &mut dyn FnMut(usize, usize),
    cancel: &AtomicBool,
) -> Result<(), E> {
    let resolved = s.resolved().map_err(StudyError::from)?;
    if knob(key).is_some() && resolved.control.rigid().is_some() {
        return sweep_control_each(&resolved, key, count, value, each, progress, cancel);
    }
    let mut eval = |v: f64| scenario_poles(&with_value(s, key, v)?.resolved);
    sweep_with(count, value, &mut eval, each, progress, cancel)
}

/// Root locus against a numeric setting of a GRG or rigid-diagonal design: the model, its
/// linearization and the open loop are built once; each point sets the value in place,
/// designs the gains and finds the closed-loop eigenvalues with reused buffers (K, A + B K
/// and the eigenvalue work space): a point allocates only its result row. Fails with the
/// key's rule when a value is out of range (e.g. ω ≤ 0).
pub fn sweep_control(
    r: &Resolved,
    key: &str,
    values: &[f64],
    progress: &mut dyn FnMut(usize, usize),
    cancel: &AtomicBool,
) -> Result<Vec<SweepPoint>, StudyError> {
    collect(values, |value, each| {
        sweep_control_each(r, key, values.len(), value, each, progress, cancel)
    })
}

/// The points of a point-by-point sweep over `values`, collected in order.
fn collect(
    values: &[f64],
    run: impl FnOnce(
        &dyn Fn(usize) -> f64,
        &mut dyn FnMut(usize, SweepPoint) -> Result<(), StudyError>,
    ) -> Result<(), StudyError>,
) -> Result<Vec<SweepPoint>, StudyError> {
    let mut out = Vec::with_capacity(values.len());
    run(&|i| values[i], &mut |_, p| {
        out.push(p);
        Ok(())
    })?;
    Ok(out)
}

/// [`sweep_control`] point by point (see [`sweep_key_each`]).
fn sweep_control_each<E: From<StudyError>>(
    r: &Resolved,
    key: &str,
    count: usize,
    value: &dyn Fn(usize) -> f64,
    each: &mut dyn FnMut(usize, SweepPoint) -> Result<(), E>,
    progress: &mut dyn FnMut(usize, usize),
    cancel: &AtomicBool,
) -> Result<(), E> {
    let k_knob = knob(key).ok_or(StudyError::NoRigidDesign)?;
    let base = analysis(r)?;
    let lin = &base.linear;
    let n = lin.a.nrows();
    let mut spec = r.control.clone();
    let mut ws = EigenWorkspace::new(n);
    let mut bk = DMatrix::zeros(n, n);
    let mut k = DMatrix::zeros(2, n);
    let mut closed = lin.a.clone();
    let mut poles = Vec::with_capacity(n);
    for i in 0..count {
        if cancel.load(Ordering::Relaxed) {
            return Err(StudyError::Cancelled.into());
        }
        let v = value(i);
        set_knob(&mut spec, key, k_knob, v)?;
        let designed =
            design::controller_into(&spec, &base.arm, &mut k).map_err(StudyError::from)?;
        let spectrum: &[C64] = if designed {
            // A + (B K), in the order `&a + &b * k` of the general path.
            lin.b.mul_to(&k, &mut bk);
            closed.zip_zip_apply(&lin.a, &bk, |c, a, p| *c = a + p);
            eigenvalues_in(&mut ws, &closed, &mut poles).map_err(StudyError::from)?;
            &poles
        } else {
            &base.open
        };
        each(
            i,
            SweepPoint {
                value: v,
                poles: dominant_rows(spectrum),
                max_re: max_re(spectrum),
            },
        )?;
        progress(i + 1, count);
    }
    Ok(())
}

/// The scenario's loop in one formulation.
#[derive(Debug, Clone)]
pub struct FormulationResult {
    /// "maizza-neto-1974", "consistent" or "consistent, thesis potential".
    pub formulation: &'static str,
    /// Its gravity potential ("thesis" or "consistent").
    pub potential: &'static str,
    /// Its kinetic energy ("thesis" or "full").
    pub kinetic_energy: &'static str,
    /// Gains designed in this formulation (None without a controller).
    pub gains: Option<DMatrix<f64>>,
    /// All poles, sorted.
    pub poles: Vec<C64>,
    /// The dominant poles.
    pub dominant: Vec<Pole>,
    /// Largest real part.
    pub max_re: f64,
}

/// The scenario under a formulation, with the four switches set explicitly so that no
/// per-key override in the file survives.
fn in_formulation(s: &Scenario, f: Formulation) -> Result<Loaded, StudyError> {
    let sets: Vec<Override> = [
        ("preset", "consistent".to_string()),
        ("mode_roots", f.mode_roots.name().to_string()),
        ("elbow_reaction", f.elbow_reaction.to_string()),
        ("kinetic_energy", f.kinetic_energy.name().to_string()),
        ("potential", f.potential.name().to_string()),
    ]
    .iter()
    .map(|(k, v)| {
        let key = format!("arm.formulation.{k}");
        Override::new(&key, v, format!("--set {key}={v}"))
    })
    .collect();
    Ok(s.with_overrides(&sets)?)
}

/// The formulations `compare` sets side by side: the 1974 model, the consistent one, and the
/// consistent one with the thesis's gravity potential (eq. 2.14) — the potential as a column
/// of its own, so that with gravity its effect is seen apart from the kinetic energy's.
pub const COMPARED: [(&str, Formulation); 3] = [
    ("maizza-neto-1974", Formulation::MAIZZA_NETO_1974),
    ("consistent", Formulation::CONSISTENT),
    (
        "consistent, thesis potential",
        Formulation {
            potential: Potential::Thesis,
            ..Formulation::CONSISTENT
        },
    ),
];

/// The same controller spec designed and evaluated in each formulation of [`COMPARED`]:
/// `[1974, consistent, consistent with the thesis potential]`.
pub fn compare_formulations(s: &Scenario) -> Result<[FormulationResult; 3], StudyError> {
    let one = |(label, f): (&'static str, Formulation)| -> Result<FormulationResult, StudyError> {
        let a = analysis(&in_formulation(s, f)?.resolved)?;
        let poles = a.closed.clone().unwrap_or_else(|| a.open.clone());
        Ok(FormulationResult {
            formulation: label,
            potential: f.potential.name(),
            kinetic_energy: f.kinetic_energy.name(),
            gains: a.gains,
            dominant: dominant_rows(&poles),
            max_re: max_re(&poles),
            poles,
        })
    };
    Ok([one(COMPARED[0])?, one(COMPARED[1])?, one(COMPARED[2])?])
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
            let r = s.resolved().unwrap();
            let fast = sweep_control(&r, key, &values, &mut |_, _| {}, &never).unwrap();
            let mut eval = |v: f64| scenario_poles(&with_value(&s, key, v)?.resolved);
            let mut slow = Vec::new();
            sweep_with(
                values.len(),
                &|i| values[i],
                &mut eval,
                &mut |_, p| {
                    slow.push(p);
                    Ok::<(), StudyError>(())
                },
                &mut |_, _| {},
                &never,
            )
            .unwrap();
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
        let Err(StudyError::Scenario(e)) = r else {
            panic!("expected a scenario error, got {r:?}");
        };
        assert_eq!(e.key, "control.omega[0]");
        assert_eq!(
            e.problem,
            crate::error::Problem::NotPositive { value: -1.0 }
        );
    }
}
