//! The command line (spec/cli.md): clap types and the commands that do not need a
//! terminal. Each command returns its whole output as a String, so `main` only writes it
//! (to stdout, or atomically to `--out`) and maps errors to exit codes: 1 when a
//! computation cannot be done, 2 for a bad command line or scenario.

use crate::analysis::{self, ArmAnalysis, Loop};
use crate::error::{ModelError, ScenarioError};
use crate::scenario::Scenario;
use crate::table::{Cell, Table};
use clap::{Args, Parser, Subcommand, ValueEnum};
use serde_json::json;
use std::path::{Path, PathBuf};

pub mod beam;
pub mod design;
pub mod sim;

/// flexarm: a terminal workbench for modelling and controlling flexible robot arms.
#[derive(Debug, Parser)]
#[command(
    name = "flexarm",
    version,
    about,
    args_conflicts_with_subcommands = true
)]
pub struct Cli {
    /// Scenario to open in the workbench (default: the embedded Example 3).
    pub scenario: Option<PathBuf>,
    /// Draw with ASCII only (no braille or box glyphs).
    #[arg(long, global = true)]
    pub ascii: bool,
    /// The subcommand; none opens the workbench.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Output format of table commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Aligned table with a title line.
    Text,
    /// Header row with units, then one row per line.
    Csv,
    /// The JSON shapes of spec/cli.md.
    Json,
}

/// Options shared by the analysis commands.
#[derive(Debug, Clone, Args)]
pub struct Common {
    /// The scenario file.
    pub scenario: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Write here instead of stdout (temporary file, then rename).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a scenario value: KEY=VALUE (repeatable), e.g. arm.links[1].ei=0.3.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The interactive workbench.
    Tui {
        /// Scenario to open (default: the embedded Example 3).
        scenario: Option<PathBuf>,
    },
    /// Validate a scenario; print it resolved, with the derived groups.
    Check(Common),
    /// Eigenvalues of the linearized model.
    Poles {
        #[command(flatten)]
        common: Common,
        /// Open or closed loop (default: closed when the scenario has a controller).
        #[arg(long = "loop", value_enum)]
        which: Option<LoopArg>,
    },
    /// The controller's 2 x n gain matrix.
    Gains(Common),
    /// Pole sensitivities d(lambda)/d(k) with a finite-difference check.
    Sensitivity {
        #[command(flatten)]
        common: Common,
        /// Closed-loop pole indices (1-based, as in `poles`), e.g. 1,3.
        #[arg(long)]
        poles: Option<String>,
        /// Gains by name, e.g. k11,k17 (default: every nonzero gain).
        #[arg(long)]
        gains: Option<String>,
    },
    /// Root locus of the dominant poles against a scenario key.
    Sweep {
        #[command(flatten)]
        common: Common,
        /// Key path to vary, e.g. control.omega or arm.links[1].ei.
        #[arg(long)]
        param: String,
        /// First value.
        #[arg(long)]
        from: f64,
        /// Last value.
        #[arg(long)]
        to: f64,
        /// Number of values, inclusive of both ends.
        #[arg(long, default_value_t = 11)]
        steps: usize,
    },
    /// Arm bandwidth (thesis 4.3) for the scenario's rigid design method.
    Bandwidth {
        #[command(flatten)]
        common: Common,
        /// Minimum damping of the dominant poles.
        #[arg(long, default_value_t = 0.5)]
        threshold: f64,
    },
    /// Each cross-joint gain cut alone and all together: stability and dominant poles.
    Failures(Common),
    /// The scenario's controller in the 1974 and the consistent formulation side by side.
    Compare(Common),
    /// Transfer-matrix poles and zeros of a beam scenario.
    Beam {
        #[command(flatten)]
        common: Common,
        /// Also print the mode shape at every pole.
        #[arg(long)]
        mode_shapes: bool,
    },
    /// Taper tools: the constant-I_y family and the normalized-zero design.
    Taper(beam::TaperArgs),
    /// Time response of the scenario's [simulation] (CSV by default).
    Simulate(sim::SimArgs),
    /// Run workbench commands headless (one per line), writing `snapshot NAME` screens.
    Script {
        /// The scenario to start from.
        scenario: PathBuf,
        /// The script file.
        file: PathBuf,
        /// Screen size for snapshots, WxH.
        #[arg(long, default_value = "80x24")]
        size: String,
        /// Directory for `snapshot NAME` files (NAME.txt).
        #[arg(long)]
        snapshots: Option<PathBuf>,
    },
    /// Shell completions.
    Completions {
        /// Shell.
        shell: clap_complete::Shell,
    },
}

/// `--loop` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LoopArg {
    /// A.
    Open,
    /// A + B K.
    Closed,
}

/// Why a command failed, with its exit code.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Exit code 2.
    #[error("{0}")]
    Scenario(#[from] ScenarioError),
    /// Exit code 1.
    #[error("{0}")]
    Model(#[from] ModelError),
    /// Exit code 1: output could not be written.
    #[error("{0}")]
    Io(String),
}

impl CliError {
    /// The process exit code.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Scenario(_) => 2,
            CliError::Model(_) | CliError::Io(_) => 1,
        }
    }
}

/// Load a scenario and apply the `--set` overrides.
pub fn load(path: &Path, sets: &[String]) -> Result<Scenario, ScenarioError> {
    Scenario::load(path)?.with_overrides(sets)
}

/// Write `text` to `path` atomically: a temporary file beside it, then rename.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), CliError> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            CliError::Io(format!("cannot write {}: {e}", path.display()))
        })
}

/// Run a non-interactive command; returns (output text, --out path).
pub fn execute(cmd: &Command) -> Result<(String, Option<PathBuf>), CliError> {
    match cmd {
        Command::Check(c) => Ok((
            check(&load(&c.scenario, &c.sets)?, c.format)?,
            c.out.clone(),
        )),
        Command::Poles { common: c, which } => {
            let s = load(&c.scenario, &c.sets)?;
            let which = which.map(|w| {
                if w == LoopArg::Open {
                    Loop::Open
                } else {
                    Loop::Closed
                }
            });
            Ok((poles(&s, which, c.format)?, c.out.clone()))
        }
        Command::Gains(c) => Ok((
            gains(&load(&c.scenario, &c.sets)?, c.format)?,
            c.out.clone(),
        )),
        Command::Sensitivity {
            common: c,
            poles,
            gains,
        } => {
            let s = load(&c.scenario, &c.sets)?;
            Ok((
                design::sensitivity(&s, poles, gains, c.format)?,
                c.out.clone(),
            ))
        }
        Command::Sweep {
            common: c,
            param,
            from,
            to,
            steps,
        } => {
            let s = load(&c.scenario, &c.sets)?;
            Ok((
                design::sweep(&s, param, *from, *to, *steps, c.format)?,
                c.out.clone(),
            ))
        }
        Command::Bandwidth {
            common: c,
            threshold,
        } => {
            let s = load(&c.scenario, &c.sets)?;
            Ok((design::bandwidth(&s, *threshold, c.format)?, c.out.clone()))
        }
        Command::Failures(c) => Ok((
            design::failures(&load(&c.scenario, &c.sets)?, c.format)?,
            c.out.clone(),
        )),
        Command::Compare(c) => Ok((
            design::compare(&load(&c.scenario, &c.sets)?, c.format)?,
            c.out.clone(),
        )),
        Command::Beam {
            common: c,
            mode_shapes,
        } => {
            let s = load(&c.scenario, &c.sets)?;
            Ok((
                beam::beam_command(&s, *mode_shapes, c.format)?,
                c.out.clone(),
            ))
        }
        Command::Taper(a) => Ok((beam::taper_command(a)?, None)),
        Command::Simulate(a) => Ok((sim::simulate_command(a)?, a.out.clone())),
        Command::Completions { shell } => {
            use clap::CommandFactory;
            let mut buf = Vec::new();
            clap_complete::generate(*shell, &mut Cli::command(), "flexarm", &mut buf);
            Ok((String::from_utf8_lossy(&buf).into_owned(), None))
        }
        Command::Tui { .. } | Command::Script { .. } => {
            Err(CliError::Io("the workbench is started by main".into()))
        }
    }
}

pub(crate) fn render(t: &Table, format: Format, json: serde_json::Value) -> String {
    match format {
        Format::Text => t.to_text(),
        Format::Csv => t.to_csv(),
        Format::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&json).unwrap_or_default()
        ),
    }
}

/// `flexarm poles`.
pub fn poles(s: &Scenario, which: Option<Loop>, format: Format) -> Result<String, CliError> {
    let a = ArmAnalysis::new(s)?;
    let which = which.unwrap_or(if a.closed.is_some() {
        Loop::Closed
    } else {
        Loop::Open
    });
    let values = a.poles(which)?;
    let t = analysis::pole_table(s, values, which, &analysis::formulation_label(&a.params));
    let json = json!({
        "scenario": s.name,
        "units": s.units.name(),
        "loop": which.name(),
        "formulation": analysis::formulation_label(&a.params),
        "poles": analysis::pole_rows(values),
    });
    Ok(render(&t, format, json))
}

/// `flexarm gains`: the 2 × n matrix in the scenario's units.
pub fn gains(s: &Scenario, format: Format) -> Result<String, CliError> {
    let a = ArmAnalysis::new(s)?;
    let names = a.params.state_names();
    let dof = a.params.dof();
    let k = a
        .gains
        .clone()
        .unwrap_or_else(|| nalgebra::DMatrix::zeros(2, names.len()));
    let method = s
        .control
        .as_ref()
        .map(|c| c.method.name())
        .unwrap_or("none");
    let mut cols: Vec<(&str, &str)> = vec![("input", "")];
    cols.extend(names.iter().map(|n| (n.as_str(), "")));
    let mut t = Table::new(
        format!("gains ({method}): {} ({})", s.name, s.units.name()),
        &cols,
    );
    let mut rows = Vec::new();
    for (i, input) in ["shoulder", "elbow"].iter().enumerate() {
        let row: Vec<f64> = (0..names.len())
            .map(|j| k[(i, j)] / crate::design::gain_unit_factor(s.units, dof, j))
            .collect();
        let mut cells = vec![Cell::Text(input.to_string())];
        cells.extend(row.iter().map(|x| Cell::Num(*x)));
        t.rows.push(cells);
        rows.push(row);
    }
    let json =
        json!({"method": method, "states": names, "inputs": ["shoulder", "elbow"], "gains": rows});
    Ok(render(&t, format, json))
}

/// `flexarm check`: the resolved scenario and its derived quantities.
pub fn check(s: &Scenario, format: Format) -> Result<String, CliError> {
    let mut t = Table::new(
        format!("check: {} ({}) - valid", s.name, s.units.name()),
        &[("quantity", ""), ("value", ""), ("unit", "")],
    );
    let mut json = json!({"scenario": s.name, "units": s.units.name(), "valid": true});
    if s.arm.is_some() {
        let p = s.arm_params()?;
        let internal = if s.units == crate::units::UnitSystem::English {
            "si"
        } else {
            s.units.name()
        };
        let f = p.formulation;
        let row = |t: &mut Table, q: &str, v: Cell, u: &str| {
            t.rows
                .push(vec![Cell::Text(q.into()), v, Cell::Text(u.into())])
        };
        row(
            &mut t,
            "formulation",
            Cell::Text(analysis::formulation_label(&p)),
            "",
        );
        row(
            &mut t,
            "mode_roots",
            Cell::Text(format!("{:?}", f.mode_roots).to_lowercase()),
            "",
        );
        row(
            &mut t,
            "elbow_reaction",
            Cell::Text(f.elbow_reaction.to_string()),
            "",
        );
        row(
            &mut t,
            "kinetic_energy",
            Cell::Text(format!("{:?}", f.kinetic_energy).to_lowercase()),
            "",
        );
        row(
            &mut t,
            "modes_per_link",
            Cell::Int(p.modes_per_link as i64),
            "",
        );
        let u = |si: &'static str| if internal == "si" { si } else { "" };
        for (i, l) in p.links.iter().enumerate() {
            row(
                &mut t,
                &format!("link {} length", i + 1),
                Cell::Num(l.length),
                u("m"),
            );
            row(
                &mut t,
                &format!("link {} EI", i + 1),
                Cell::Num(l.ei),
                u("N m^2"),
            );
            row(
                &mut t,
                &format!("link {} mass/length", i + 1),
                Cell::Num(l.mass_per_length),
                u("kg/m"),
            );
            row(
                &mut t,
                &format!("link {} mass", i + 1),
                Cell::Num(l.mass()),
                u("kg"),
            );
            row(
                &mut t,
                &format!("link {} root inertia", i + 1),
                Cell::Num(l.root_inertia()),
                u("kg m^2"),
            );
        }
        let groups = crate::units::derived_groups(&p);
        for (name, v) in &groups {
            row(&mut t, name, Cell::Num(*v), "");
        }
        let arm = crate::model::twolink::TwoLink::new(p.clone());
        for (li, lm) in arm.links.iter().enumerate() {
            for (i, m) in lm.modes.iter().enumerate() {
                row(
                    &mut t,
                    &format!("link {} mode {} lambda*l", li + 1, i + 1),
                    Cell::Num(m.x),
                    "",
                );
                row(
                    &mut t,
                    &format!("link {} mode {} sigma", li + 1, i + 1),
                    Cell::Num(m.sigma),
                    "",
                );
                row(
                    &mut t,
                    &format!("link {} mode {} tip slope", li + 1, i + 1),
                    Cell::Num(lm.slope[i]),
                    u("1/m"),
                );
            }
        }
        json["internal_units"] = json!(internal);
        json["params"] = serde_json::to_value(&p).unwrap_or_default();
        json["derived"] = serde_json::Value::Object(
            groups
                .iter()
                .map(|(k, v)| (k.to_string(), json!(v)))
                .collect(),
        );
    }
    Ok(render(&t, format, json))
}
