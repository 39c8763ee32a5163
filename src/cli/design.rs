//! CLI commands over the design layer: `sensitivity`, `sweep`, `bandwidth`, `failures`,
//! `compare` (formulation comparison). Each returns its whole output as a String.

use super::{CliError, FlagProblem, Format, Input, render};
use crate::analysis::ArmAnalysis;
use crate::design::{self, bandwidth, failure, sensitivity};
use crate::linalg::C64;
use crate::study::sweep;
use crate::table::{Cell, Table};
use nalgebra::DMatrix;
use serde_json::json;
use std::sync::atomic::AtomicBool;

fn parse_list<T>(
    s: &Option<String>,
    f: impl Fn(&str) -> Option<T>,
    flag: &'static str,
    expected: &'static str,
) -> Result<Option<Vec<T>>, CliError> {
    let Some(s) = s else { return Ok(None) };
    s.split(',')
        .map(|w| {
            f(w.trim()).ok_or_else(|| CliError::Flag {
                flag,
                problem: FlagProblem::Unreadable {
                    word: w.trim().to_string(),
                    expected,
                },
            })
        })
        .collect::<Result<Vec<T>, CliError>>()
        .map(Some)
}

/// The controller's gains, or exit 2: the command needs a `[control]` section.
fn controller_gains(input: &Input, a: &ArmAnalysis) -> Result<DMatrix<f64>, CliError> {
    a.gains.clone().ok_or_else(|| CliError::NoSection {
        origin: input.origin.clone(),
        section: "control",
        why: "this command studies the closed loop: give a [control] section (or --set \
              control.method=...)",
    })
}

/// `flexarm sensitivity`: ∂λ/∂k for chosen closed-loop poles (1-based) and gains (k17…).
pub fn sensitivity(
    input: &Input,
    poles: &Option<String>,
    gains: &Option<String>,
    format: Format,
) -> Result<String, CliError> {
    let s = &input.resolved;
    let a = input.arm()?;
    let k = controller_gains(input, &a)?;
    let cl = sensitivity::ClosedLoop::new(&a.linear.a, &a.linear.b, &k)?;
    let n = cl.values().len();
    let poles = match parse_list(
        poles,
        |w| w.parse::<usize>().ok(),
        "--poles",
        "a 1-based pole index",
    )? {
        Some(p) => {
            for &i in &p {
                if i < 1 || i > n {
                    return Err(CliError::Flag {
                        flag: "--poles",
                        problem: FlagProblem::NoSuchRow {
                            what: "pole",
                            index: i,
                            len: n,
                        },
                    });
                }
            }
            p.into_iter().map(|i| i - 1).collect()
        }
        None => sensitivity::default_poles(cl.values()),
    };
    let gains = match parse_list(
        gains,
        design::parse_gain_name,
        "--gains",
        "a gain name k{input}{state}, e.g. k17",
    )? {
        Some(g) => g,
        None => sensitivity::nonzero_gains(&k),
    };
    for &(i, j) in &gains {
        if i >= k.nrows() || j >= k.ncols() {
            return Err(CliError::Flag {
                flag: "--gains",
                problem: FlagProblem::NoSuchRow {
                    what: "gain state",
                    index: j + 1,
                    len: k.ncols(),
                },
            });
        }
    }
    let entries = cl.table(&poles, &gains);
    let mut t = Table::new(
        format!(
            "pole sensitivities d(lambda)/dk: {} ({})",
            s.name,
            s.units.name()
        ),
        &[
            ("pole", ""),
            ("pole_re", ""),
            ("pole_im", ""),
            ("gain", ""),
            ("re", ""),
            ("im", ""),
            ("fd_re", ""),
            ("fd_im", ""),
        ],
    );
    for e in &entries {
        let (i, j) = design::parse_gain_name(&e.gain).unwrap_or((0, 0));
        let fd = crate::analysis::finite_difference(
            &a.linear.a,
            &a.linear.b,
            &k,
            C64::new(e.pole_re, e.pole_im),
            i,
            j,
            C64::new(e.re, e.im),
        )?;
        t.rows.push(vec![
            Cell::Int(e.pole as i64),
            Cell::Num(e.pole_re),
            Cell::Num(e.pole_im),
            Cell::Text(e.gain.clone()),
            Cell::Num(e.re),
            Cell::Num(e.im),
            Cell::Num(fd.re),
            Cell::Num(fd.im),
        ]);
    }
    Ok(render(&t, format, json!({ "entries": entries })))
}

/// The most points a sweep computes (each one eigen-decomposition; 10⁶ take ~20 s).
pub const MAX_SWEEP_STEPS: usize = 1_000_000;

/// `flexarm sweep`: root locus of the dominant poles against a scenario key.
pub fn sweep(
    input: &Input,
    param: &str,
    from: f64,
    to: f64,
    steps: usize,
    format: Format,
) -> Result<String, CliError> {
    if steps < 1 {
        return Err(CliError::Flag {
            flag: "--steps",
            problem: FlagProblem::TooSmall { min: 1, got: steps },
        });
    }
    if steps > MAX_SWEEP_STEPS {
        return Err(CliError::Flag {
            flag: "--steps",
            problem: FlagProblem::TooLarge {
                max: MAX_SWEEP_STEPS,
                got: steps,
            },
        });
    }
    input.arm()?;
    let s = &input.resolved;
    let values = sweep::linspace(from, to, steps);
    let cancel = AtomicBool::new(false);
    let points = sweep::sweep_key(&input.scenario, param, &values, &mut |_, _| {}, &cancel)?;
    let mut t = Table::new(
        format!(
            "root locus against {param}: {} ({})",
            s.name,
            s.units.name()
        ),
        &[
            ("value", ""),
            ("pole", ""),
            ("re", ""),
            ("im", ""),
            ("magnitude", ""),
            ("damping", ""),
            ("max_re", ""),
        ],
    );
    for p in &points {
        for (i, pole) in p.poles.iter().enumerate() {
            t.rows.push(vec![
                Cell::Num(p.value),
                Cell::Int(i as i64 + 1),
                Cell::Num(pole.re),
                Cell::Num(pole.im),
                Cell::Num(pole.magnitude),
                pole.damping.map(Cell::Num).unwrap_or(Cell::Empty),
                Cell::Num(p.max_re),
            ]);
        }
    }
    Ok(render(
        &t,
        format,
        json!({ "param": param, "points": points }),
    ))
}

/// `flexarm bandwidth`: the thesis's arm bandwidth (sec. 4.3) for grg / rigid-diagonal.
pub fn bandwidth(input: &Input, threshold: f64, format: Format) -> Result<String, CliError> {
    let s = &input.resolved;
    let a = input.arm()?;
    let opts = bandwidth::BandwidthOptions {
        threshold,
        ..Default::default()
    };
    let cancel = AtomicBool::new(false);
    let b = bandwidth::bandwidth(&a.arm, &a.linear, &s.control, opts, &mut |_, _| {}, &cancel)?;
    let mut t = Table::new(
        format!(
            "arm bandwidth (damping >= {threshold}): {} ({})",
            s.name,
            s.units.name()
        ),
        &[("quantity", ""), ("value", "")],
    );
    for (q, v) in [
        ("bandwidth", b.bandwidth),
        ("omega_c", b.omega_c),
        ("ratio", b.ratio),
        ("design omega", b.design_omega),
    ] {
        t.rows.push(vec![Cell::Text(q.into()), Cell::Num(v)]);
    }
    for (i, p) in b.dominant.iter().enumerate() {
        t.rows.push(vec![
            Cell::Text(format!("dominant {} re", i + 1)),
            Cell::Num(p.re),
        ]);
        t.rows.push(vec![
            Cell::Text(format!("dominant {} im", i + 1)),
            Cell::Num(p.im),
        ]);
        t.rows.push(vec![
            Cell::Text(format!("dominant {} damping", i + 1)),
            p.damping.map(Cell::Num).unwrap_or(Cell::Empty),
        ]);
    }
    Ok(render(
        &t,
        format,
        serde_json::to_value(&b).unwrap_or_default(),
    ))
}

/// `flexarm failures`: each cross-joint gain cut alone and all together (thesis 6.6).
pub fn failures(input: &Input, format: Format) -> Result<String, CliError> {
    let s = &input.resolved;
    let a = input.arm()?;
    let k = controller_gains(input, &a)?;
    let cases = failure::failure_analysis(&a.linear.a, &a.linear.b, &k)?;
    let mut t = Table::new(
        format!("cross-joint gain failures: {} ({})", s.name, s.units.name()),
        &[
            ("cut", ""),
            ("stable", ""),
            ("max_re", ""),
            ("dominant 1", ""),
            ("dominant 2", ""),
        ],
    );
    let fmt = |p: Option<&crate::spectrum::Pole>| {
        p.map(|p| Cell::Text(crate::linalg::fmt_c(C64::new(p.re, p.im))))
            .unwrap_or(Cell::Empty)
    };
    for c in &cases {
        t.rows.push(vec![
            Cell::Text(c.cut.clone()),
            Cell::Text(if c.stable { "yes".into() } else { "NO".into() }),
            Cell::Num(c.max_re),
            fmt(c.dominant.first()),
            fmt(c.dominant.get(1)),
        ]);
    }
    Ok(render(
        &t,
        format,
        serde_json::to_value(&cases).unwrap_or_default(),
    ))
}

/// `flexarm compare`: the same controller in the 1974 and the consistent formulation.
pub fn compare(input: &Input, format: Format) -> Result<String, CliError> {
    input.arm()?;
    let s = &input.resolved;
    let [old, new] = sweep::compare_formulations(&input.scenario)?;
    let mut t = Table::new(
        format!("formulations compared: {} ({})", s.name, s.units.name()),
        &[("pole", ""), ("maizza-neto-1974", ""), ("consistent", "")],
    );
    let n = old.poles.len().max(new.poles.len());
    for i in 0..n {
        let c = |v: &Vec<C64>| {
            v.get(i)
                .map(|z| Cell::Text(crate::linalg::fmt_c(*z)))
                .unwrap_or(Cell::Empty)
        };
        t.rows
            .push(vec![Cell::Int(i as i64 + 1), c(&old.poles), c(&new.poles)]);
    }
    let rows = |r: &sweep::FormulationResult| {
        json!({"formulation": r.formulation, "dominant": r.dominant, "max_re": r.max_re,
               "poles": crate::spectrum::pole_rows(&r.poles)})
    };
    Ok(render(
        &t,
        format,
        json!({"formulations": [rows(&old), rows(&new)]}),
    ))
}
