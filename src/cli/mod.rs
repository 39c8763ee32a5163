//! The command line (spec/cli.md): clap types and the commands that do not need a
//! terminal. Each command returns its whole output as a String, so `main` only writes it
//! (to stdout, or atomically to `--out`) and maps errors to exit codes: 1 when a
//! computation cannot be done, 2 for a bad command line or scenario.

use crate::analysis::{self, ArmAnalysis};
use crate::error::{ModelError, ScenarioError};
use crate::report;
use crate::scenario::{Override, Resolved, Scenario};
use crate::spectrum::{self, Loop};
use crate::table::Table;
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::{Path, PathBuf};

/// Set when the process is asked to stop (SIGINT, SIGTERM, SIGHUP; the binary installs the
/// handlers). Every long CLI computation polls it as its cancellation flag, so an interrupted
/// command stops promptly and an `--out` file being written is left as it was.
pub static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

pub mod beam;
pub mod check;
pub mod design;
pub mod sim;
pub mod stream;

/// flexarm: a terminal workbench for modelling and controlling flexible robot arms.
#[derive(Debug, Parser)]
#[command(
    name = "flexarm",
    version,
    about,
    args_conflicts_with_subcommands = true
)]
pub struct Cli {
    /// Scenario to open in the workbench: a file, or a shipped example by name when no such
    /// file exists (`example3`, `fig5_1.toml`; default: the embedded Example 3).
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
        /// Scenario to open: a file or a shipped example's name (default: Example 3).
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

/// What is wrong with a command-line flag.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlagProblem {
    /// NaN or infinite.
    #[error("must be a finite number (got {value})")]
    NotFinite {
        /// The value given.
        value: f64,
    },
    /// A count below its minimum.
    #[error("must be at least {min} (got {got})")]
    TooSmall {
        /// The smallest allowed.
        min: usize,
        /// Given.
        got: usize,
    },
    /// A count above its maximum.
    #[error("must be at most {max} (got {got})")]
    TooLarge {
        /// The largest allowed.
        max: usize,
        /// Given.
        got: usize,
    },
    /// A word of a list that cannot be read.
    #[error("cannot read '{word}': expected {expected}")]
    Unreadable {
        /// The word.
        word: String,
        /// What was expected.
        expected: &'static str,
    },
    /// An index past the end of a table.
    #[error("{what} {index} does not exist (the table has {len})")]
    NoSuchRow {
        /// "pole" or "gain".
        what: &'static str,
        /// The 1-based index given.
        index: usize,
        /// Rows available.
        len: usize,
    },
    /// Flags that do not go together.
    #[error("{advice}")]
    Combination {
        /// What to give.
        advice: &'static str,
    },
    /// A bad `--set` argument.
    #[error(transparent)]
    Override(#[from] crate::error::OverrideError),
    /// A count over one of the scenario's `[limits]`.
    #[error(transparent)]
    OverLimit(#[from] crate::limits::OverLimit),
}

/// Why a command failed; [`CliError::exit_code`] says 2 (the input is wrong) or 1 (the
/// computation could not be done), by type.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The scenario breaks a rule (exit 2).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A command of one system run on the other (exit 2).
    #[error("{origin}: this command needs {needs} scenario, and the file describes {has}")]
    WrongSystem {
        /// The scenario file.
        origin: String,
        /// "an [arm]" or "a [beam]".
        needs: &'static str,
        /// "an arm" or "a beam".
        has: &'static str,
    },
    /// The scenario lacks the section the command needs (exit 2).
    #[error("{origin}: {section}: missing: {why}")]
    NoSection {
        /// The scenario file.
        origin: String,
        /// The section, e.g. `simulation`.
        section: &'static str,
        /// What the command needs it for.
        why: &'static str,
    },
    /// A bad command-line flag (exit 2).
    #[error("{flag}: {problem}")]
    Flag {
        /// The flag, e.g. `--steps`.
        flag: &'static str,
        /// What is wrong.
        problem: FlagProblem,
    },
    /// The model cannot be built (exit 1).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A design or design study failed (exit 1).
    #[error(transparent)]
    Design(#[from] crate::design::DesignError),
    /// A simulation failed (exit 1).
    #[error(transparent)]
    Sim(#[from] crate::sim::SimError),
    /// A beam search failed (exit 1).
    #[error(transparent)]
    Beam(#[from] crate::model::beam::tmm::BeamError),
    /// A study failed at some point (exit 1; a rule broken by a study value is exit 2).
    #[error(transparent)]
    Study(crate::study::StudyError),
    /// A computed table holds NaN or an infinite number (exit 1): nothing is printed.
    #[error(transparent)]
    NonFinite(#[from] crate::table::NonFinite),
    /// Output could not be written (exit 1).
    #[error(transparent)]
    Write(#[from] crate::io::WriteError),
}

impl From<crate::study::StudyError> for CliError {
    fn from(e: crate::study::StudyError) -> CliError {
        match e {
            crate::study::StudyError::Scenario(s) => CliError::Scenario(s),
            other => CliError::Study(other),
        }
    }
}

impl CliError {
    /// The process exit code: 2 for wrong input, 1 for a computation that failed.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Scenario(_)
            | CliError::WrongSystem { .. }
            | CliError::NoSection { .. }
            | CliError::Flag { .. } => 2,
            CliError::Model(_)
            | CliError::Design(_)
            | CliError::Sim(_)
            | CliError::Beam(_)
            | CliError::Study(_)
            | CliError::NonFinite(_)
            | CliError::Write(_) => 1,
        }
    }
}

/// A scenario as a command uses it: where it came from, the document, the resolved values.
#[derive(Debug, Clone)]
pub struct Input {
    /// The file as given on the command line.
    pub origin: String,
    /// The document's values (after the overrides).
    pub scenario: Scenario,
    /// Everything resolved.
    pub resolved: Resolved,
}

impl Input {
    /// The analysed arm (model, linearization, controller, poles); exit 2 on a beam file.
    pub fn arm(&self) -> Result<ArmAnalysis, CliError> {
        let p = self.resolved.arm().ok_or_else(|| CliError::WrongSystem {
            origin: self.origin.clone(),
            needs: "an [arm]",
            has: "a beam",
        })?;
        Ok(ArmAnalysis::new(p, &self.resolved.control)?)
    }

    /// The beam chain; exit 2 on an arm file.
    pub fn beam(&self) -> Result<&crate::model::beam::chain::BeamChain, CliError> {
        self.resolved.beam().ok_or_else(|| CliError::WrongSystem {
            origin: self.origin.clone(),
            needs: "a [beam]",
            has: "an arm",
        })
    }
}

/// Parse `--set KEY=VALUE` arguments.
pub fn overrides(sets: &[String]) -> Result<Vec<Override>, CliError> {
    sets.iter()
        .map(|s| {
            Override::parse(s).map_err(|e| CliError::Flag {
                flag: "--set",
                problem: e.into(),
            })
        })
        .collect()
}

/// Load a scenario, apply every override together, resolve.
pub fn load(path: &Path, sets: &[Override]) -> Result<Input, CliError> {
    let l = crate::scenario::load(path, sets)?;
    Ok(Input {
        origin: path.display().to_string(),
        scenario: l.scenario,
        resolved: l.resolved,
    })
}

fn load_common(c: &Common) -> Result<Input, CliError> {
    load(&c.scenario, &overrides(&c.sets)?)
}

/// A finite number given for `flag`.
pub fn finite_flag(flag: &'static str, value: f64) -> Result<f64, CliError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CliError::Flag {
            flag,
            problem: FlagProblem::NotFinite { value },
        })
    }
}

/// Run a non-interactive command; returns (output text, --out path). Commands that stream
/// (`simulate` as CSV, `sweep`) write their output themselves as they compute it and
/// return empty text without a path.
pub fn execute(cmd: &Command) -> Result<(String, Option<PathBuf>), CliError> {
    let out = |c: &Common| c.out.clone();
    match cmd {
        Command::Check(c) => Ok((check::check(&load_common(c)?, c.format)?, out(c))),
        Command::Poles { common: c, which } => {
            let which = which.map(|w| match w {
                LoopArg::Open => Loop::Open,
                LoopArg::Closed => Loop::Closed,
            });
            Ok((poles(&load_common(c)?, which, c.format)?, out(c)))
        }
        Command::Gains(c) => Ok((gains(&load_common(c)?, c.format)?, out(c))),
        Command::Sensitivity {
            common: c,
            poles,
            gains,
        } => Ok((
            design::sensitivity(&load_common(c)?, poles, gains, c.format)?,
            out(c),
        )),
        Command::Sweep {
            common: c,
            param,
            from,
            to,
            steps,
        } => {
            let from = finite_flag("--from", *from)?;
            let to = finite_flag("--to", *to)?;
            let input = load_common(c)?;
            let range = design::SweepRange {
                param,
                from,
                to,
                steps: *steps,
            };
            // Streamed like simulate's CSV.
            design::sweep_command(&input, &range, c.format, c.out.as_deref())?;
            Ok((String::new(), None))
        }
        Command::Bandwidth {
            common: c,
            threshold,
        } => {
            let threshold = finite_flag("--threshold", *threshold)?;
            Ok((
                design::bandwidth(&load_common(c)?, threshold, c.format)?,
                out(c),
            ))
        }
        Command::Failures(c) => Ok((design::failures(&load_common(c)?, c.format)?, out(c))),
        Command::Compare(c) => Ok((design::compare(&load_common(c)?, c.format)?, out(c))),
        Command::Beam {
            common: c,
            mode_shapes,
        } => Ok((
            beam::beam_command(&load_common(c)?, *mode_shapes, c.format)?,
            out(c),
        )),
        Command::Taper(a) => Ok((beam::taper_command(a)?, None)),
        // Streamed: written while computed (to stdout or --out), nothing left to return.
        Command::Simulate(a) => sim::execute(a),
        Command::Completions { shell } => {
            use clap::CommandFactory;
            let mut buf = Vec::new();
            clap_complete::generate(*shell, &mut Cli::command(), "flexarm", &mut buf);
            Ok((String::from_utf8_lossy(&buf).into_owned(), None))
        }
        Command::Tui { .. } | Command::Script { .. } => Ok((String::new(), None)),
    }
}

/// A table in the chosen format (the same renderings the workbench exports).
/// Fails with [`CliError::NonFinite`] (the output guard) when a number cell is not finite.
pub fn render(t: &Table, format: Format) -> Result<String, CliError> {
    finite_table(t)?;
    Ok(match format {
        Format::Text => t.to_text(),
        Format::Csv => t.to_csv(),
        Format::Json => t.to_json_string(),
    })
}

/// The output guard: every number cell of `t` finite, else [`CliError::NonFinite`] naming
/// the table, column and row.
pub fn finite_table(t: &Table) -> Result<(), CliError> {
    Ok(t.check_finite()?)
}

/// `flexarm poles`.
pub fn poles(input: &Input, which: Option<Loop>, format: Format) -> Result<String, CliError> {
    let s = &input.resolved;
    let a = input.arm()?;
    let which = which.unwrap_or(if a.closed.is_some() {
        Loop::Closed
    } else {
        Loop::Open
    });
    let values = a.poles(which)?;
    let mut t = spectrum::pole_table(
        &s.name,
        s.units,
        values,
        which,
        &analysis::formulation_label(&a.params),
    );
    // The closed loop carries what the design verified (JSON field, text lines after).
    if let Some(v) = a.verification.as_ref().filter(|_| which == Loop::Closed) {
        report::attach_verification(&mut t, v);
    }
    render(&t, format)
}

/// `flexarm gains`: the 2 × n matrix in the scenario's units.
pub fn gains(input: &Input, format: Format) -> Result<String, CliError> {
    let s = &input.resolved;
    let a = input.arm()?;
    let of = report::Of {
        name: &s.name,
        units: s.units,
    };
    render(&report::gains_table(of, s.control.method(), &a), format)
}
