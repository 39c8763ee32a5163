//! CLI commands over the design layer: `sensitivity`, `sweep`, `bandwidth`, `failures`,
//! `compare` (formulation comparison). Each returns its whole output as a String, except
//! `sweep`, which writes its points as it computes them.

use super::stream::{Output, with_output};
use super::{CliError, FlagProblem, Format, Input, render};
use crate::analysis::ArmAnalysis;
use crate::design::{self, bandwidth, failure, sensitivity};
use crate::limits::Limit;
use crate::report;
use crate::study::sweep;
use crate::table::{Cell, Table};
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

/// The values of `flexarm sweep`: `steps` values of `param` from `from` to `to` inclusive.
#[derive(Debug, Clone, Copy)]
pub struct SweepRange<'a> {
    /// Key path to vary, e.g. `control.omega`.
    pub param: &'a str,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (at least 1, at most `limits.sweep_points`).
    pub steps: usize,
}

/// Points of a text sweep whose rows set the column widths (the rows after them are
/// aligned to the same widths, so that any sweep streams; up to this many points the text
/// is exactly the table's).
pub const TEXT_BLOCK: usize = 4096;

/// Why a streamed sweep stopped early: a failure, or a reader that closed the pipe.
enum Stop {
    Failed(Box<CliError>),
    Closed,
}

impl From<crate::study::StudyError> for Stop {
    fn from(e: crate::study::StudyError) -> Stop {
        Stop::Failed(Box::new(e.into()))
    }
}

impl From<crate::io::WriteError> for Stop {
    fn from(e: crate::io::WriteError) -> Stop {
        Stop::Failed(Box::new(e.into()))
    }
}

/// `--steps` within 1..=`limits.sweep_points` (exit 2 otherwise, naming the limit).
fn check_steps(input: &Input, steps: usize) -> Result<(), CliError> {
    if steps < 1 {
        return Err(CliError::Flag {
            flag: "--steps",
            problem: FlagProblem::TooSmall { min: 1, got: steps },
        });
    }
    input
        .resolved
        .limits
        .allow(Limit::SweepPoints, steps as f64)
        .map_err(|e| CliError::Flag {
            flag: "--steps",
            problem: e.into(),
        })?;
    Ok(())
}

/// `flexarm sweep`: root locus of the dominant poles against a scenario key, in the table
/// of `report::locus_table`, computed point by point and written as it goes to stdout or
/// `--out` (constant memory: CSV and JSON exactly as the table renders them, text aligned
/// on the first [`TEXT_BLOCK`] points). Bounded by `limits.sweep_points`; polls the CLI's
/// interrupt flag at every point.
pub fn sweep_command(
    input: &Input,
    range: &SweepRange<'_>,
    format: Format,
    out: Option<&std::path::Path>,
) -> Result<(), CliError> {
    check_steps(input, range.steps)?;
    input.arm()?;
    with_output(out, |o| {
        sweep_to(input, range, format, o, &super::INTERRUPTED)
    })
}

/// `flexarm sweep` into a string (tests and in-process callers).
pub fn sweep(
    input: &Input,
    param: &str,
    from: f64,
    to: f64,
    steps: usize,
    format: Format,
) -> Result<String, CliError> {
    check_steps(input, steps)?;
    input.arm()?;
    let range = SweepRange {
        param,
        from,
        to,
        steps,
    };
    let mut buf = Vec::new();
    let never = AtomicBool::new(false);
    sweep_to(
        input,
        &range,
        format,
        &mut Output::new(&mut buf, "<memory>", false),
        &never,
    )?;
    Ok(String::from_utf8_lossy(&buf).into_owned())
}

/// Write a sweep to `out` point by point (see [`sweep_command`]).
pub fn sweep_to(
    input: &Input,
    range: &SweepRange<'_>,
    format: Format,
    out: &mut Output<'_>,
    cancel: &AtomicBool,
) -> Result<(), CliError> {
    check_steps(input, range.steps)?;
    let SweepRange {
        param,
        from,
        to,
        steps,
    } = *range;
    // The table of no point: title, header, meta fields, the JSON skeleton.
    let empty = report::locus_table(of(input), param, &[]);
    let mut writer = LocusWriter::new(&empty, format);
    let put = |out: &mut Output<'_>, text: &str| -> Result<(), Stop> {
        if out.put(text.as_bytes())? {
            Ok(())
        } else {
            Err(Stop::Closed)
        }
    };
    let mut each = |i: usize, p: sweep::SweepPoint| -> Result<(), Stop> {
        let mut t = report::locus_table(of(input), param, std::slice::from_ref(&p));
        for row in &mut t.rows {
            if let Some(c) = row.first_mut() {
                *c = Cell::Int(i as i64 + 1);
            }
        }
        super::finite_table(&t).map_err(|e| Stop::Failed(Box::new(e)))?;
        let text = writer.point(&t);
        put(out, &text)
    };
    let r = sweep::sweep_key_each(
        &input.scenario,
        param,
        steps,
        &|i| sweep::linspace_at(from, to, steps, i),
        &mut each,
        &mut |_, _| {},
        cancel,
    );
    let r = r.and_then(|()| {
        let text = writer.finish();
        put(out, &text)
    });
    match r {
        Ok(()) | Err(Stop::Closed) => Ok(()),
        Err(Stop::Failed(e)) => Err(*e),
    }
}

/// Renders a locus table point by point, as [`crate::table::Table`] renders it whole.
struct LocusWriter {
    format: Format,
    started: bool,
    /// Text: the first rows, held until their widths are known.
    block: Option<Table>,
    widths: Vec<usize>,
    /// JSON: the text before and after the list of points.
    json: (String, String),
    points: usize,
}

impl LocusWriter {
    fn new(empty: &Table, format: Format) -> LocusWriter {
        let json = match format {
            Format::Json => {
                let text = empty.to_json_string();
                let marker = "\n  \"points\": []";
                match text.find(marker) {
                    Some(at) => (
                        text[..at + marker.len() - 2].to_string(),
                        text[at + marker.len()..].to_string(),
                    ),
                    None => (text, String::new()),
                }
            }
            _ => (String::new(), String::new()),
        };
        LocusWriter {
            format,
            started: false,
            block: Some(empty.clone()),
            widths: Vec::new(),
            json,
            points: 0,
        }
    }

    /// The text of one point's table (its rows numbered already).
    fn point(&mut self, t: &Table) -> String {
        let mut out = String::new();
        match self.format {
            Format::Csv => {
                let csv = t.to_csv();
                if self.started {
                    // Without the header line.
                    out.push_str(csv.split_once('\n').map_or("", |(_, rows)| rows));
                } else {
                    out.push_str(&csv);
                }
            }
            Format::Json => {
                if let Some(groups) = t.to_json().get("points").and_then(|g| g.as_array()) {
                    for g in groups {
                        out.push_str(if self.points == 0 {
                            "[\n    "
                        } else {
                            ",\n    "
                        });
                        let text = serde_json::to_string_pretty(g).unwrap_or_default();
                        out.push_str(&text.replace('\n', "\n    "));
                        self.points += 1;
                    }
                }
                if !self.started {
                    out.insert_str(0, &self.json.0);
                }
            }
            Format::Text => match &mut self.block {
                Some(b) => {
                    b.rows.extend(t.rows.iter().cloned());
                    self.points += 1;
                    if self.points >= TEXT_BLOCK {
                        out = self.flush_block();
                    }
                }
                None => out = self.aligned(&t.rows),
            },
        }
        self.started = true;
        out
    }

    /// Text of the held block, fixing the column widths for the rows after it.
    fn flush_block(&mut self) -> String {
        let Some(b) = self.block.take() else {
            return String::new();
        };
        self.widths = (0..b.columns.len()).map(|j| b.header(j).len()).collect();
        for r in &b.rows {
            for (j, c) in r.iter().enumerate() {
                if let Some(w) = self.widths.get_mut(j) {
                    *w = (*w).max(c.display().chars().count());
                }
            }
        }
        b.to_text()
    }

    /// Rows after the block, aligned to its widths (numbers right, text left).
    fn aligned(&self, rows: &[Vec<Cell>]) -> String {
        let mut out = String::new();
        for r in rows {
            let line: Vec<String> = r
                .iter()
                .enumerate()
                .map(|(j, c)| {
                    let w = self.widths.get(j).copied().unwrap_or(0);
                    match c {
                        Cell::Text(_) | Cell::Flag(_) => format!("{:<w$}", c.display()),
                        _ => format!("{:>w$}", c.display()),
                    }
                })
                .collect();
            out.push_str(line.join("  ").trim_end());
            out.push('\n');
        }
        out
    }

    /// What follows the last point.
    fn finish(&mut self) -> String {
        match self.format {
            Format::Csv if !self.started => {
                // No point at all: the header alone, as the empty table renders.
                self.block.as_ref().map(Table::to_csv).unwrap_or_default()
            }
            Format::Csv => String::new(),
            Format::Json => {
                let mut out = if self.started {
                    String::new()
                } else {
                    self.json.0.clone()
                };
                out.push_str(if self.points == 0 { "[]" } else { "\n  ]" });
                out.push_str(&self.json.1);
                out
            }
            Format::Text => self.flush_block(),
        }
    }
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
