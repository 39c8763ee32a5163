//! Commands that change the scenario: `set`, `design`, `formulation`, `shift`. Each is one
//! [`transition`]: validated, recomputed, undoable, and nothing changes on error.

use super::jobs::{needs_arm, needs_beam};
use super::{Outcome, apply_sets, number, transition};
use crate::scenario::{BaseKind, FormulationSpec, Method, Preset};
use crate::tui::app::{App, Pane};
use crate::tui::error::TuiError;

const DESIGN_USAGE: &str = "none | grg W Z | rigid-diagonal W Z | lqr | robust | simon-mitter | \
                            gains (parameters by set control.KEY VALUE)";

/// `set KEY VALUE` (or `set KEY=VALUE`).
pub fn set(app: &mut App, rest: &str) -> Result<Outcome, TuiError> {
    let (key, value) = rest
        .split_once(char::is_whitespace)
        .or_else(|| rest.split_once('='))
        .ok_or(TuiError::Usage {
            command: "set",
            usage: "KEY VALUE",
        })?;
    // An [arm] key on a beam (or a [beam] key on an arm) says so, by its key.
    let section = key.trim().split(['.', '[']).next().unwrap_or("");
    match section {
        "arm" => needs_arm(app, format!("set {}", key.trim()))?,
        "beam" => needs_beam(app, format!("set {}", key.trim()))?,
        _ => {}
    }
    let set = format!("{}={}", key.trim(), value.trim());
    apply_sets(app, std::slice::from_ref(&set))?;
    Ok(Outcome::Done(format!("{} = {}", key.trim(), value.trim())))
}

/// `design METHOD [W Z]`: the method, with ω and ζ for a rigid design, and LQR's default
/// weights when the scenario has none.
pub fn design(app: &mut App, args: &[&str]) -> Result<Outcome, TuiError> {
    let usage = TuiError::Usage {
        command: "design",
        usage: DESIGN_USAGE,
    };
    let method = *args.first().ok_or(usage.clone())?;
    needs_arm(app, "design")?;
    let given = app.scenario.control.clone();
    let mut sets = vec![format!("control.method=\"{method}\"")];
    match (method, args) {
        ("grg" | "rigid-diagonal", [_, w, z]) => {
            let w = number("W", w)?;
            let z = number("Z", z)?;
            sets.push(format!("control.omega=[{w}, {w}]"));
            sets.push(format!("control.zeta=[{z}, {z}]"));
        }
        ("grg" | "rigid-diagonal", [_]) => {}
        ("grg", _) => {
            return Err(TuiError::Usage {
                command: "design",
                usage: "grg W Z",
            });
        }
        ("rigid-diagonal", _) => {
            return Err(TuiError::Usage {
                command: "design",
                usage: "rigid-diagonal W Z",
            });
        }
        ("lqr", [_]) => {
            let c = app.scenario.control.as_ref();
            if c.is_none_or(|c| c.r.is_none()) {
                sets.push("control.r=[1.0, 1.0]".into());
            }
            if c.is_none_or(|c| c.q.is_none()) {
                sets.push("control.q=\"identity\"".into());
            }
        }
        ("none" | "robust" | "simon-mitter" | "gains", [_]) => {}
        _ => return Err(usage),
    }
    apply_sets(app, &sets)?;
    app.focus = Pane::Poles;
    Ok(Outcome::Done(
        design_note(app, given.as_ref()).unwrap_or_else(|| format!("designed {}", args.join(" "))),
    ))
}

/// `formulation PRESET`.
pub fn formulation(app: &mut App, args: &[&str]) -> Result<Outcome, TuiError> {
    needs_arm(app, "formulation")?;
    let preset = match args {
        ["maizza-neto-1974"] => Preset::MaizzaNeto1974,
        ["consistent"] => Preset::Consistent,
        _ => {
            return Err(TuiError::Usage {
                command: "formulation",
                usage: "maizza-neto-1974 | consistent",
            });
        }
    };
    transition(app, |s| {
        let mut s = s.clone();
        let arm = s.arm.as_mut().ok_or(TuiError::NoArm)?;
        arm.formulation = FormulationSpec {
            preset,
            ..FormulationSpec::default()
        };
        Ok(s)
    })?;
    Ok(Outcome::Done(format!("formulation {}", args[0])))
}

/// `shift RE IM RE2 IM2`: a Simon-Mitter shift of the pair near RE+IMj to RE2+IM2j, from
/// the scenario's design as the base.
pub fn shift(app: &mut App, args: &[&str]) -> Result<Outcome, TuiError> {
    needs_arm(app, "shift")?;
    let nums: Vec<f64> = args
        .iter()
        .map(|a| number("", a))
        .collect::<Result<_, _>>()?;
    let [fr, fi, tr, ti] = nums.as_slice() else {
        return Err(TuiError::Usage {
            command: "shift",
            usage: "RE IM RE2 IM2 (a complex pair; IM > 0)",
        });
    };
    let (fr, fi, tr, ti) = (*fr, fi.abs(), *tr, ti.abs());
    transition(app, |s| {
        let mut s = s.clone();
        let c = s.control.get_or_insert_with(Default::default);
        if c.method != Method::SimonMitter {
            c.base = Some(match c.method {
                Method::Grg => BaseKind::Grg,
                Method::Gains => BaseKind::Gains,
                Method::None => BaseKind::None,
                other => {
                    return Err(TuiError::ShiftBase {
                        method: other.name(),
                    });
                }
            });
            c.method = Method::SimonMitter;
        }
        c.shift.push(crate::scenario::ShiftSpec {
            from: Some(vec![fr, fi]),
            to: Some(vec![tr, ti]),
            from_real: None,
            to_real: None,
        });
        Ok(s)
    })?;
    app.focus = Pane::Poles;
    let warned = design_note(app, None)
        .map(|n| {
            n.split_once("; warning")
                .map(|(_, w)| format!("; warning{w}"))
        })
        .unwrap_or_default()
        .unwrap_or_default();
    Ok(Outcome::Done(format!(
        "shifted {fr}+{fi}j to {tr}+{ti}j{warned}"
    )))
}

/// What the design now applied used by default and left in the loop
/// ([`crate::design::defaults::DesignNote`]), from the resolved scenario and its poles;
/// `given` is the `[control]` table before the command filled anything in. `None` when
/// the design could not be resolved (the command's own message stands).
fn design_note(app: &App, given: Option<&crate::scenario::ControlSpec>) -> Option<String> {
    let r = app.scenario.resolved().ok()?;
    let a = app.results.as_ref().ok()?;
    let unit = if app.scenario.units == crate::units::UnitSystem::Nondimensional {
        "w_d"
    } else {
        "rad/s"
    };
    let note = crate::design::defaults::DesignNote::of(
        &r.control,
        given,
        &a.open,
        a.closed.as_deref(),
        unit,
    );
    Some(format!("designed {}", note.message()))
}
