//! `[control]` resolved into a [`ControllerSpec`]: the method's required keys present,
//! every list of the arm's size (n = 4N + 4 states, 2 inputs), explicit gains converted from
//! the file's units (English: lbf ft per rad or per ft) to internal ones, ω and ζ positive,
//! targets and shifts complete. Defaults: `method = "none"`, `design_theta2` = arm.theta2,
//! `angle_feedback = "flexible"`, Simon-Mitter `base = "none"`, LQR `q = "identity"` and
//! `r = [1, 1]`. LQR weights apply to the internal (SI) state and inputs. Keys of other
//! methods are checked but not used (so the method can be changed in one step).

use crate::design::simon_mitter::{Shift, Source, Target};
use crate::design::{BaseKind, ControllerSpec, Method, RigidDesign, ShiftBase, gain_unit_factor};
use crate::error::Problem;
use crate::linalg::C64;
use crate::model::arm::ArmParams;
use crate::scenario::rules::{
    Check, all_finite, conflict, fail, finite, length, missing, positive_pair,
};
use crate::scenario::types::{ControlSpec, QWeight, ShiftSpec};
use crate::units::UnitSystem;
use nalgebra::{DMatrix, DVector};

/// Check `[control]` against the arm and build the controller spec.
pub fn resolve_control(
    c: &ControlSpec,
    arm: &ArmParams,
    units: UnitSystem,
) -> Check<ControllerSpec> {
    let n = 2 * arm.dof();
    // Keys that are checked whatever the method, so that a bad value never waits for a
    // method change to be reported.
    let omega = match &c.omega {
        Some(v) => Some(positive_pair("control.omega", v)?),
        None => None,
    };
    let zeta = match &c.zeta {
        Some(v) => Some(positive_pair("control.zeta", v)?),
        None => None,
    };
    let design_theta2 = match c.design_theta2 {
        Some(t) => finite("control.design_theta2", t)?.to_radians(),
        None => arm.theta2,
    };
    let gains = match &c.gains {
        Some(g) => Some(explicit_gains(g, arm, units)?),
        None => None,
    };
    let shifts = c
        .shift
        .iter()
        .enumerate()
        .map(|(i, s)| shift(s, i))
        .collect::<Check<Vec<_>>>()?;
    let targets = match &c.targets {
        Some(t) => Some(targets(t, n)?),
        None => None,
    };
    let q = match &c.q {
        None => None,
        Some(QWeight::Named(name)) if name == "identity" => Some(DMatrix::identity(n, n)),
        Some(QWeight::Named(name)) => {
            return fail(
                "control.q",
                Problem::Expected {
                    expected: format!("\"identity\" or a list of {n} diagonal entries"),
                    got: format!("\"{name}\""),
                },
            );
        }
        Some(QWeight::Diagonal(d)) => {
            length("control.q", d, n, "diagonal entries, one per state")?;
            for (i, x) in d.iter().enumerate() {
                crate::scenario::rules::non_negative(&format!("control.q[{i}]"), *x)?;
            }
            Some(DMatrix::from_diagonal(&DVector::from_column_slice(d)))
        }
    };
    let r = match &c.r {
        None => None,
        Some(r) => {
            let [r1, r2] = positive_pair("control.r", r)?;
            Some(DMatrix::from_diagonal(&DVector::from_column_slice(&[
                r1, r2,
            ])))
        }
    };
    let rigid = |method: Method| -> Check<RigidDesign> {
        let need = |key: &str, what: &str| -> Check<[f64; 2]> {
            missing(
                key,
                format!(
                    "method \"{}\" needs {what} = [shoulder, elbow]",
                    method.name()
                ),
            )
        };
        Ok(RigidDesign {
            omega: match omega {
                Some(w) => w,
                None => need("control.omega", "omega")?,
            },
            zeta: match zeta {
                Some(z) => z,
                None => need("control.zeta", "zeta")?,
            },
            design_theta2,
            feedback: c.angle_feedback.unwrap_or_default(),
        })
    };
    Ok(match c.method {
        Method::None => ControllerSpec::None,
        Method::Grg => ControllerSpec::Grg(rigid(Method::Grg)?),
        Method::RigidDiagonal => ControllerSpec::RigidDiagonal(rigid(Method::RigidDiagonal)?),
        Method::Gains => match gains {
            Some(k) => ControllerSpec::Gains(k),
            None => missing(
                "control.gains",
                format!("method \"gains\" needs a 2 x {n} gains matrix"),
            )?,
        },
        Method::SimonMitter => {
            let base = match c.base.unwrap_or_default() {
                BaseKind::None => ShiftBase::None,
                BaseKind::Grg => ShiftBase::Grg(rigid(Method::Grg)?),
                BaseKind::Gains => match gains {
                    Some(k) => ShiftBase::Gains(k),
                    None => missing(
                        "control.gains",
                        format!("base = \"gains\" needs a 2 x {n} gains matrix"),
                    )?,
                },
            };
            ControllerSpec::SimonMitter { base, shifts }
        }
        Method::Robust => match targets {
            Some(targets) => ControllerSpec::Robust { targets },
            None => missing(
                "control.targets",
                format!(
                    "method \"robust\" needs the {n} closed-loop poles, complex ones once as \
                     [re, im] with im > 0"
                ),
            )?,
        },
        Method::Lqr => ControllerSpec::Lqr {
            q: q.unwrap_or_else(|| DMatrix::identity(n, n)),
            r: r.unwrap_or_else(|| DMatrix::identity(2, 2)),
        },
    })
}

/// An explicit 2 × n gain matrix in internal units.
fn explicit_gains(rows: &[Vec<f64>], arm: &ArmParams, units: UnitSystem) -> Check<DMatrix<f64>> {
    let n = 2 * arm.dof();
    length(
        "control.gains",
        rows,
        2,
        "rows, one per input (shoulder, elbow)",
    )?;
    for (i, row) in rows.iter().enumerate() {
        let key = format!("control.gains[{i}]");
        length(&key, row, n, "entries, one per state")?;
        all_finite(&key, row)?;
    }
    Ok(DMatrix::from_fn(2, n, |i, j| {
        rows[i][j] * gain_unit_factor(units, arm.dof(), j)
    }))
}

/// Robust targets: [re, im] each, im > 0 standing for a conjugate pair, n poles in all.
fn targets(t: &[Vec<f64>], n: usize) -> Check<Vec<C64>> {
    let mut out = Vec::with_capacity(n);
    for (i, v) in t.iter().enumerate() {
        let key = format!("control.targets[{i}]");
        length(&key, v, 2, "numbers [re, im]")?;
        all_finite(&key, v)?;
        // The sign is kept: design refuses im < 0 (exit 1, design::checks::upper_half).
        let (re, im) = (v[0], v[1]);
        out.push(C64::new(re, im));
        if im != 0.0 {
            out.push(C64::new(re, -im));
        }
    }
    if out.len() != n {
        return fail(
            "control.targets",
            Problem::Length {
                expected: n,
                what: "closed-loop poles (a complex [re, im] counts as two)",
                got: out.len(),
            },
        );
    }
    Ok(out)
}

/// One `[[control.shift]]`: a complex pair (from/to) or a real pair (from_real/to_real).
fn shift(s: &ShiftSpec, i: usize) -> Check<Shift> {
    let key = format!("control.shift[{i}]");
    let two = |v: &Vec<f64>, name: &str| -> Check<[f64; 2]> {
        let k = format!("{key}.{name}");
        length(&k, v, 2, "numbers")?;
        all_finite(&k, v)?;
        Ok([v[0], v[1]])
    };
    let from = match (&s.from, &s.from_real) {
        (Some(f), None) => {
            let [re, im] = two(f, "from")?;
            Source::Complex(C64::new(re, im.abs()))
        }
        (None, Some(f)) => Source::Real(two(f, "from_real")?),
        (Some(_), Some(_)) => {
            return conflict(
                &format!("{key}.from_real"),
                "give exactly one of from (a complex pair) and from_real (two real poles)",
            );
        }
        (None, None) => {
            return missing(&key, "give from = [re, im] or from_real = [a, b]");
        }
    };
    let to = match (&s.to, &s.to_real) {
        (Some(t), None) => {
            let [re, im] = two(t, "to")?;
            if im == 0.0 {
                return fail(
                    format!("{key}.to"),
                    Problem::Expected {
                        expected: "a complex target with im > 0 (use to_real for real poles)"
                            .into(),
                        got: format!("[{re}, {im}]"),
                    },
                );
            }
            // The sign is kept: simon_mitter refuses im < 0 (exit 1).
            Target::Complex(C64::new(re, im))
        }
        (None, Some(t)) => Target::Real(two(t, "to_real")?),
        (Some(_), Some(_)) => {
            return conflict(
                &format!("{key}.to_real"),
                "give exactly one of to (a complex pair) and to_real (two real poles)",
            );
        }
        (None, None) => return missing(&key, "give to = [re, im] or to_real = [a, b]"),
    };
    Ok(Shift { from, to })
}
