//! CLI commands over the design layer: `sensitivity`, `sweep`, `bandwidth`, `failures`,
//! `compare` (formulation comparison). Each returns its whole output as a String.

use super::{CliError, FlagProblem, Format, Input, render};
use crate::analysis::ArmAnalysis;
use crate::design::{self, bandwidth, failure, sensitivity};
use crate::report;
use crate::study::sweep;
use nalgebra::DMatrix;
use std::sync::atomic::AtomicBool;

/// The scenario a command's table is of.
fn of(input: &Input) -> report::Of<'_> {
    report::Of {
        name: &input.resolved.name,
        units: input.resolved.units,
    }
}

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
    let l = report::Loop {
        closed: &cl,
        a: &a.linear.a,
        b: &a.linear.b,
        k: &k,
    };
    let t = report::sensitivity_table(of(input), &l, &poles, &gains, true)?;
    render(&t, format)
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
    let values = sweep::linspace(from, to, steps);
    let cancel = AtomicBool::new(false);
    let points = sweep::sweep_key(&input.scenario, param, &values, &mut |_, _| {}, &cancel)?;
    render(&report::locus_table(of(input), param, &points), format)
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
    render(&report::bandwidth_table(of(input), &b), format)
}

/// `flexarm failures`: each cross-joint gain cut alone and all together (thesis 6.6).
pub fn failures(input: &Input, format: Format) -> Result<String, CliError> {
    let a = input.arm()?;
    let k = controller_gains(input, &a)?;
    let cases = failure::failure_analysis(&a.linear.a, &a.linear.b, &k)?;
    render(&report::failures_table(of(input), &cases), format)
}

/// `flexarm compare`: the same controller in the 1974 and the consistent formulation.
pub fn compare(input: &Input, format: Format) -> Result<String, CliError> {
    input.arm()?;
    let results = sweep::compare_formulations(&input.scenario)?;
    render(&report::compare_table(of(input), &results), format)
}
