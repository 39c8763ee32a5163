//! `flexarm simulate`: the scenario's `[simulation]` run to its end; CSV (the columns of
//! spec/cli.md), JSON, or a text summary with an optional ASCII chart (`--plot SIGNAL`).

use super::{CliError, Format};
use crate::error::ModelError;
use crate::scenario::Scenario;
use crate::sim::{self, Integrator, Model, SimOptions, SimResult};
use clap::Args;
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
    /// Override the model: nonlinear | linear.
    #[arg(long)]
    pub model: Option<String>,
    /// Override the integrator: rk4 | dopri5 | dop853 | exact.
    #[arg(long)]
    pub integrator: Option<String>,
}

fn sim_error(e: sim::SimError) -> CliError {
    match e {
        sim::SimError::BadSetting { key, message } => {
            CliError::Scenario(crate::error::ScenarioError {
                origin: "simulation".into(),
                line: 0,
                column: 0,
                key: format!("simulation.{key}"),
                message,
            })
        }
        other => CliError::Model(ModelError::Unsupported(other.to_string())),
    }
}

/// Resolve the CLI overrides into simulator options.
pub fn options(model: Option<&str>, integrator: Option<&str>) -> Result<SimOptions, CliError> {
    let bad = |k: &str, v: &str| {
        CliError::Scenario(crate::error::ScenarioError {
            origin: "command line".into(),
            line: 0,
            column: 0,
            key: k.into(),
            message: format!("unknown value '{v}'"),
        })
    };
    let model = match model {
        None => None,
        Some("nonlinear") => Some(Model::Nonlinear),
        Some("linear") => Some(Model::Linear),
        Some(o) => return Err(bad("--model", o)),
    };
    let integrator = match integrator {
        None => None,
        Some("rk4") => Some(Integrator::Rk4),
        Some("dopri5") => Some(Integrator::Dopri5),
        Some("dop853") => Some(Integrator::Dop853),
        Some("exact") => Some(Integrator::Exact),
        Some(o) => return Err(bad("--integrator", o)),
    };
    Ok(SimOptions {
        model,
        integrator,
        ..Default::default()
    })
}

/// Run a scenario's simulation.
pub fn run(s: &Scenario, opts: &SimOptions) -> Result<SimResult, CliError> {
    let cancel = AtomicBool::new(false);
    sim::simulate(s, opts, &mut |_| {}, &cancel).map_err(sim_error)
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
pub fn summary(s: &Scenario, r: &SimResult) -> Vec<(String, String)> {
    let mut out = vec![
        ("scenario".into(), s.name.clone()),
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
    let s = super::load(&a.scenario, &a.sets)?;
    let opts = options(a.model.as_deref(), a.integrator.as_deref())?;
    let r = run(&s, &opts)?;
    if let Some(sig) = &a.plot
        && r.column(sig).is_none()
    {
        return Err(CliError::Model(ModelError::Missing(format!(
            "--plot: no column '{sig}'; columns: {}",
            r.header().join(", ")
        ))));
    }
    match a.format {
        Format::Csv => Ok(csv(&r)),
        Format::Json => {
            let sum: serde_json::Map<String, serde_json::Value> = summary(&s, &r)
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
            for (k, v) in summary(&s, &r) {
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
