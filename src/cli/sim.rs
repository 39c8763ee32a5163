//! `flexarm simulate`: the scenario's `[simulation]` run to its end; CSV (the columns of
//! spec/cli.md), JSON, or a text summary with an optional ASCII chart (`--plot SIGNAL`).

use super::{CliError, Format, Input};
use crate::scenario::Override;
use crate::sim::{self, Integrator, Model, SimResult};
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

/// Run a scenario's simulation: exit 2 without a `[simulation]` section or on a beam.
pub fn run(input: &Input) -> Result<SimResult, CliError> {
    let plan = input
        .resolved
        .simulation
        .as_ref()
        .ok_or_else(|| CliError::NoSection {
            origin: input.origin.clone(),
            section: "simulation",
            why: "simulate runs the scenario's [simulation] section (see scenarios/fig5_1.toml)",
        })?;
    let a = input.arm()?;
    let cancel = AtomicBool::new(false);
    Ok(sim::run(&a, plan, &mut |_| {}, &cancel)?)
}

fn csv(r: &SimResult) -> String {
    let mut out = r.header().join(",");
    out.push('\n');
    for row in &r.rows {
        let cells: Vec<String> = row.iter().map(|x| format!("{}", x + 0.0)).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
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

/// `flexarm simulate`.
pub fn simulate_command(a: &SimArgs) -> Result<String, CliError> {
    let mut sets = super::overrides(&a.sets)?;
    sets.extend(flag_overrides(a.model, a.integrator));
    let input = super::load(&a.scenario, &sets)?;
    let name = &input.resolved.name;
    let r = run(&input)?;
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
        Format::Csv => Ok(csv(&r)),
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
