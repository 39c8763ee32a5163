//! `flexarm simulate`: the scenario's `[simulation]` run to its end; CSV (the columns of
//! spec/cli.md), JSON, or a text summary with an optional ASCII chart (`--plot SIGNAL`).
//!
//! The CSV is streamed: each kept row is written as it is computed (numbers shortest
//! round-trip, with exponents: [`crate::table::fmt_exact`]), in constant memory, so its
//! only bound is `limits.steps`; `--every N` keeps every N-th row and the last. JSON and
//! text keep their rows in memory and are bounded by `limits.rows` as well, refused at
//! load (exit 2) at `simulation.t_end` or `simulation.dt`.

use super::stream::{Output, with_output};
use super::{CliError, FlagProblem, Format, Input};
use crate::error::Problem;
use crate::limits::Limit;
use crate::scenario::{Document, Override};
use crate::sim::{self, Integrator, Model, Prepared, SimError, SimPlan, SimResult, SimStats};
use clap::{Args, ValueEnum};
use serde_json::json;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

/// Options of `flexarm simulate`.
#[derive(Debug, Clone, Args)]
pub struct SimArgs {
    /// The scenario file (with a [simulation] section).
    pub scenario: PathBuf,
    /// Output format (default csv: one row per output time).
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,
    /// Write here instead of stdout (temporary file, then rename).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a scenario value: KEY=VALUE (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Draw this column against time as an ASCII chart (text format), e.g. theta2.
    #[arg(long)]
    pub plot: Option<String>,
    /// Override the model.
    #[arg(long, value_enum)]
    pub model: Option<Model>,
    /// Override the integrator.
    #[arg(long, value_enum)]
    pub integrator: Option<Integrator>,
    /// Keep every N-th output row (from t = 0) and the last one.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub every: u64,
}

/// The `--model` and `--integrator` flags as overrides of `[simulation]`, so that they are
/// checked with the scenario's other rules (`exact` with `nonlinear` is refused at load).
pub fn flag_overrides(model: Option<Model>, integrator: Option<Integrator>) -> Vec<Override> {
    let mut out = Vec::new();
    if let Some(m) = model {
        let name = m
            .to_possible_value()
            .map(|v| v.get_name().to_string())
            .unwrap_or_default();
        out.push(Override::new(
            "simulation.model",
            format!("\"{name}\""),
            format!("--model {name}"),
        ));
    }
    if let Some(i) = integrator {
        out.push(Override::new(
            "simulation.integrator",
            format!("\"{}\"", i.name()),
            format!("--integrator {}", i.name()),
        ));
    }
    out
}

/// The scenario's plan: exit 2 without a `[simulation]` section.
fn plan(input: &Input) -> Result<&SimPlan, CliError> {
    input
        .resolved
        .simulation
        .as_ref()
        .ok_or_else(|| CliError::NoSection {
            origin: input.origin.clone(),
            section: "simulation",
            why: "simulate runs the scenario's [simulation] section (see scenarios/fig5_1.toml)",
        })
}

/// Run a scenario's simulation into memory within its limits (every output kept): exit 2
/// without a `[simulation]` section or on a beam.
pub fn run(input: &Input) -> Result<SimResult, CliError> {
    run_every(input, 1, &super::INTERRUPTED)
}

/// Run a scenario's simulation into memory, keeping every `every`-th row and the last.
pub fn run_every(input: &Input, every: u64, cancel: &AtomicBool) -> Result<SimResult, CliError> {
    let plan = plan(input)?;
    let a = input.arm()?;
    let limits = &input.resolved.limits;
    Ok(sim::run_within(
        &a,
        plan,
        limits,
        every,
        &mut |_| {},
        cancel,
    )?)
}

/// `--every`: at least 1.
fn every_flag(every: u64) -> Result<u64, CliError> {
    if every == 0 {
        return Err(CliError::Flag {
            flag: "--every",
            problem: FlagProblem::TooSmall { min: 1, got: 0 },
        });
    }
    Ok(every)
}

/// Load the scenario of `simulate` with its flags; for a result kept in memory (JSON,
/// text) its kept rows are checked against `limits.rows` here, so that a run too long for
/// memory is refused at load (exit 2) at `simulation.t_end` or `simulation.dt`.
pub fn load(a: &SimArgs) -> Result<Input, CliError> {
    let every = every_flag(a.every)?;
    let mut sets = super::overrides(&a.sets)?;
    sets.extend(flag_overrides(a.model, a.integrator));
    let mut doc = Document::open(&a.scenario)?;
    doc.apply(&sets)?;
    let l = doc.load()?;
    if a.format != Format::Csv
        && let Some(p) = &l.resolved.simulation
        && let Err(e) = l.resolved.limits.allow(Limit::Rows, p.kept_rows(every))
    {
        let key = SimPlan::cost_key(p.t_end, p.dt);
        return Err(doc.place(key.to_string(), Problem::OverLimit(e)).into());
    }
    Ok(Input {
        origin: a.scenario.display().to_string(),
        scenario: l.scenario,
        resolved: l.resolved,
    })
}

/// Stream the CSV of a loaded scenario's simulation to `out`: the header, then every
/// `every`-th row and the last, each written as it is computed (constant memory). A reader
/// that closes the pipe ends the run quietly; a write failure stops it with the OS's
/// message. Returns the run's work counts.
pub fn stream_csv(
    input: &Input,
    every: u64,
    out: &mut Output<'_>,
    cancel: &AtomicBool,
) -> Result<SimStats, CliError> {
    let every = every_flag(every)?;
    let plan = plan(input)?;
    let a = input.arm()?;
    let run = Prepared::new(&a, plan, &input.resolved.limits)?;
    let header: Vec<&str> = run.columns().iter().map(|c| c.name.as_str()).collect();
    let mut line = header.join(",");
    line.push('\n');
    if !out.put(line.as_bytes())? {
        return Ok(SimStats::default());
    }
    let mut sink = |row: &[f64]| -> Result<(), SimError> {
        line.clear();
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            line.push_str(&crate::table::fmt_exact(*v));
        }
        line.push('\n');
        match out.put(line.as_bytes()) {
            Ok(true) => Ok(()),
            Ok(false) => Err(SimError::Closed {
                t: row.first().copied().unwrap_or(0.0),
            }),
            Err(e) => Err(SimError::Write(e)),
        }
    };
    match run.stream(every, &mut sink, &mut |_| {}, cancel) {
        Ok(stats) => Ok(stats),
        Err(SimError::Closed { .. }) => Ok(SimStats::default()),
        Err(e) => Err(e.into()),
    }
}

/// `flexarm simulate` as the binary runs it: the CSV streamed to stdout or `--out`
/// (returns empty text: nothing is left to write), JSON and text returned whole.
pub fn execute(a: &SimArgs) -> Result<(String, Option<PathBuf>), CliError> {
    if a.format != Format::Csv {
        return Ok((simulate_command(a)?, a.out.clone()));
    }
    let input = load(a)?;
    // Checked before any output is opened, so a refused run leaves no file behind.
    let arm = input.arm()?;
    Prepared::new(&arm, plan(&input)?, &input.resolved.limits)?;
    with_output(a.out.as_deref(), |o| {
        stream_csv(&input, a.every, o, &super::INTERRUPTED).map(|_| ())
    })?;
    Ok((String::new(), None))
}

/// A few lines that summarize a run: settling of θ2 (2 % band of its travel), energy
/// change, the nonlinear share, integrator statistics.
pub fn summary(name: &str, r: &SimResult) -> Vec<(String, String)> {
    let mut out = vec![
        ("scenario".into(), name.to_string()),
        ("run".into(), r.label.clone()),
        ("samples".into(), r.rows.len().to_string()),
        ("rhs evaluations".into(), r.stats.rhs_evals.to_string()),
    ];
    if let (Some(t), Some(y)) = (r.column("t"), r.column("theta2")) {
        let (y0, y1) = (y[0], *y.last().unwrap_or(&y[0]));
        let peak = y.iter().fold(0.0f64, |m, v| m.max((v - y1).abs()));
        let band = 0.02
            * if (y1 - y0).abs() > 1e-12 {
                (y1 - y0).abs()
            } else {
                peak
            };
        if let Some(ts) = sim::settling_time(&t, &y, y1, band) {
            out.push(("theta2 2 % settling time".into(), crate::table::fmt_num(ts)));
        }
        out.push(("theta2 final [deg]".into(), crate::table::fmt_num(y1)));
    }
    if let Some(e) = r.column("energy")
        && let (Some(a), Some(b)) = (e.first(), e.last())
    {
        out.push((
            "energy start / end".into(),
            format!(
                "{} / {}",
                crate::table::fmt_num(*a),
                crate::table::fmt_num(*b)
            ),
        ));
    }
    if let Some(share) = r.nonlinear_share_peak() {
        out.push((
            "nonlinear share (peak |h| / peak |tau|)".into(),
            crate::table::fmt_num(share),
        ));
    }
    out
}

/// `flexarm simulate` with its whole output as text (the CSV too, held in memory: the
/// binary streams it instead, see [`execute`]).
pub fn simulate_command(a: &SimArgs) -> Result<String, CliError> {
    let input = load(a)?;
    let name = &input.resolved.name;
    if a.format == Format::Csv {
        let mut buf = Vec::new();
        stream_csv(
            &input,
            a.every,
            &mut Output::new(&mut buf, "<memory>", false),
            &super::INTERRUPTED,
        )?;
        return Ok(String::from_utf8_lossy(&buf).into_owned());
    }
    let r = run_every(&input, a.every, &super::INTERRUPTED)?;
    if let Some(sig) = &a.plot
        && r.column(sig).is_none()
    {
        return Err(CliError::Flag {
            flag: "--plot",
            problem: super::FlagProblem::Unreadable {
                word: sig.clone(),
                expected: "a column of the simulation (see the CSV header)",
            },
        });
    }
    match a.format {
        Format::Csv => Ok(String::new()),
        Format::Json => {
            let sum: serde_json::Map<String, serde_json::Value> = summary(name, &r)
                .into_iter()
                .map(|(k, v)| (k, json!(v)))
                .collect();
            let v = json!({"columns": r.header(), "units": r.columns.iter().map(|c| c.unit.clone()).collect::<Vec<_>>(), "rows": r.rows, "summary": sum});
            Ok(format!(
                "{}\n",
                serde_json::to_string(&v).unwrap_or_default()
            ))
        }
        Format::Text => {
            let mut out = String::new();
            for (k, v) in summary(name, &r) {
                out.push_str(&format!("{k:<40} {v}\n"));
            }
            if let Some(sig) = &a.plot
                && let Some(series) = r.series(sig)
            {
                let unit = r
                    .columns
                    .iter()
                    .find(|c| &c.name == sig)
                    .map(|c| c.unit.clone())
                    .unwrap_or_default();
                let t_end = series.last().map(|p| p.0).unwrap_or(0.0);
                out.push_str(&format!(
                    "\n{sig} [{unit}] against t from 0 to {}\n",
                    crate::table::fmt_num(t_end)
                ));
                out.push_str(&crate::plot::line_chart(&series, 100, 24));
                out.push('\n');
            }
            Ok(out)
        }
    }
}
