//! Why a workbench command, job or the workbench itself failed: one enum with fields. The
//! status line shows `error: {message}`, the log keeps the value; the state stays as it
//! was. Library errors are wrapped, never turned into strings.

use crate::design::DesignError;
use crate::error::{OverrideError, ScenarioError};
use crate::io::WriteError;
use crate::model::beam::tmm::BeamError;
use crate::sim::SimError;
use crate::study::StudyError;
use std::sync::Arc;
use thiserror::Error;

/// A failure in the workbench.
#[derive(Debug, Error, Clone)]
pub enum TuiError {
    /// stdin or stdout is not a terminal.
    #[error(
        "no terminal: the workbench needs an interactive terminal (over SSH use `ssh -t`); \
         for scripts use a subcommand such as `flexarm poles FILE`"
    )]
    NoTerminal,
    /// Terminal I/O failed.
    #[error("terminal: {0}")]
    Terminal(Arc<std::io::Error>),
    /// A scenario (file, loaded or edited) breaks a rule.
    #[error("{0}")]
    Scenario(#[from] ScenarioError),
    /// An edit or `set KEY VALUE` breaks a rule (shown as `KEY: problem`).
    #[error("{}: {}", .0.key, .0.problem)]
    Edit(ScenarioError),
    /// A `KEY=VALUE` that cannot be read.
    #[error(transparent)]
    Override(#[from] OverrideError),
    /// A study (sweep, analysis) failed.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// A design failed.
    #[error(transparent)]
    Design(#[from] DesignError),
    /// A simulation failed.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A beam search failed.
    #[error(transparent)]
    Beam(#[from] BeamError),
    /// A file could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// A table to export holds NaN or an infinite number.
    #[error(transparent)]
    NonFinite(#[from] crate::table::NonFinite),
    /// A command with the wrong arguments.
    #[error("usage: {command} {usage}")]
    Usage {
        /// The command, e.g. `sweep`.
        command: &'static str,
        /// Its arguments, e.g. `KEY A B N`.
        usage: &'static str,
    },
    /// An argument that should be a number.
    #[error("{}'{word}' is not a number", named(what))]
    NotANumber {
        /// The argument's name (`W`, `A`; empty when unnamed).
        what: &'static str,
        /// The word given.
        word: String,
    },
    /// An argument that should be a whole number.
    #[error("{}'{word}' is not a whole number", named(what))]
    NotAWholeNumber {
        /// The argument's name.
        what: &'static str,
        /// The word given.
        word: String,
    },
    /// A count outside its range.
    #[error("{what} must be {range}")]
    OutOfRange {
        /// The argument's name.
        what: &'static str,
        /// The allowed range.
        range: &'static str,
    },
    /// A request beyond one of the scenario's `[limits]` (e.g. `:sweep` points).
    #[error("{what}: {source}")]
    OverLimit {
        /// The argument that sets the size.
        what: &'static str,
        /// The limit and how to raise it.
        source: crate::limits::OverLimit,
    },
    /// Undo or redo with an empty history.
    #[error("nothing to {action}")]
    NothingTo {
        /// `undo` or `redo`.
        action: &'static str,
    },
    /// A word that is no command.
    #[error("unknown command '{word}' (: then Tab lists them)")]
    UnknownCommand {
        /// The word.
        word: String,
    },
    /// A command for an arm on a scenario without one.
    #[error("this scenario has no arm")]
    NoArm,
    /// A beam scenario: the arm panes have nothing to show.
    #[error("this scenario describes a beam: see the Beam pane (9)")]
    BeamScenario,
    /// The beam views asked of a scenario without `[beam]`.
    #[error("this scenario describes no beam")]
    NoBeam,
    /// A big beam is being searched on the worker.
    #[error("searching the beam on the worker...")]
    BeamSearching,
    /// `simulate` without `[simulation]`.
    #[error(
        "the scenario has no [simulation] section (:load fig5_1 has one; :examples lists the shipped scenarios)"
    )]
    NoSimulation,
    /// A simulation job on a scenario without an arm and a simulation.
    #[error("the scenario has no [arm] with a [simulation] section")]
    NothingToSimulate,
    /// The closed loop asked of a scenario without a controller.
    #[error("no controller: only the open loop exists")]
    OpenLoopOnly,
    /// The loop cannot be decomposed for sensitivities.
    #[error("{which}: no sensitivities or mode controllability here ({source})")]
    NoSensitivities {
        /// `closed loop` or `open loop`.
        which: &'static str,
        /// Why.
        source: DesignError,
    },
    /// A Simon-Mitter shift from a method it cannot start from.
    #[error("shifts start from none, grg or gains, not {method}")]
    ShiftBase {
        /// The scenario's method.
        method: &'static str,
    },
    /// `export` of a table that does not exist.
    #[error("no table '{name}'")]
    NoTable {
        /// The name given.
        name: String,
    },
    /// `export` of a table with nothing in it.
    #[error("the {name} table is empty")]
    EmptyTable {
        /// The table's name.
        name: String,
    },
    /// `save` of a scenario without a file (the embedded default, an example opened by
    /// name, `:new`) and without a path.
    #[error("this scenario has no file yet: :w PATH (or :save PATH) writes it")]
    NoFile,
    /// A snapshot name with a directory in it.
    #[error("a snapshot name is a plain file name")]
    SnapshotName,
    /// A job asked for while another runs.
    #[error("busy with {label}: wait or press Esc")]
    Busy {
        /// The running job.
        label: String,
    },
    /// A screen size that is not `WxH`.
    #[error("size '{text}' is not WxH")]
    NotASize {
        /// The text given.
        text: String,
    },
    /// A screen width or height that is not a number.
    #[error("{what} '{word}' is not a number")]
    NotADimension {
        /// `width` or `height`.
        what: &'static str,
        /// The word given.
        word: String,
    },
    /// A zero screen size.
    #[error("size must be at least 1x1")]
    ZeroSize,
    /// A job panicked on the worker (a bug): caught, logged, the app goes on.
    #[error("the job stopped on an internal error (please report it): {message}")]
    JobPanicked {
        /// The panic's message and location.
        message: String,
    },
    /// The worker thread ended (or could not start) without sending a result.
    #[error("the worker thread ended without a result")]
    WorkerLost,
    /// The placeholder before the first computation.
    #[error("not computed yet")]
    NotComputed,
    /// A command for an arm (sweep, simulate, design, shift, formulation) on a beam
    /// scenario.
    #[error(
        "{command} needs an arm scenario (this is a beam: its poles and zeros are in the \
         Beam pane (9); :load an arm scenario such as example3)"
    )]
    NeedsArm {
        /// The command (`sweep`, `export gains`, `set arm.gravity`).
        command: String,
    },
    /// A command for a beam (`export beam`, `set beam.*`) on an arm scenario.
    #[error(
        "{command} needs a beam scenario (this is an arm: :load a beam scenario such as \
         girvin_tapb3)"
    )]
    NeedsBeam {
        /// The command.
        command: String,
    },
}

fn named(what: &str) -> String {
    if what.is_empty() {
        String::new()
    } else {
        format!("{what} = ")
    }
}

impl PartialEq for TuiError {
    /// Equal when of the same kind with the same message (terminal errors by kind).
    fn eq(&self, other: &TuiError) -> bool {
        match (self, other) {
            (TuiError::Terminal(a), TuiError::Terminal(b)) => a.kind() == b.kind(),
            _ => {
                std::mem::discriminant(self) == std::mem::discriminant(other)
                    && self.to_string() == other.to_string()
            }
        }
    }
}

impl From<std::io::Error> for TuiError {
    fn from(e: std::io::Error) -> TuiError {
        TuiError::Terminal(Arc::new(e))
    }
}

impl TuiError {
    /// Whether this is a job stopped by its cancel flag (Esc, Ctrl-C): a note, not a
    /// failure.
    pub fn is_cancel(&self) -> bool {
        use crate::study::StudyError;
        matches!(
            self,
            TuiError::Sim(SimError::Cancelled { .. })
                | TuiError::Study(StudyError::Cancelled)
                | TuiError::Study(StudyError::Sim(SimError::Cancelled { .. }))
                | TuiError::Study(StudyError::Design(DesignError::Cancelled))
                | TuiError::Design(DesignError::Cancelled)
                | TuiError::Beam(BeamError::Cancelled)
        )
    }

    /// Exit code of the workbench: 2 for bad input or no terminal, 1 for failures.
    pub fn exit_code(&self) -> i32 {
        match self {
            TuiError::NoTerminal
            | TuiError::Scenario(_)
            | TuiError::Edit(_)
            | TuiError::Override(_)
            | TuiError::Usage { .. }
            | TuiError::NotANumber { .. }
            | TuiError::NotAWholeNumber { .. }
            | TuiError::OutOfRange { .. }
            | TuiError::OverLimit { .. }
            | TuiError::UnknownCommand { .. }
            | TuiError::NotASize { .. }
            | TuiError::NotADimension { .. }
            | TuiError::ZeroSize => 2,
            _ => 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_read_as_before() {
        let e = TuiError::NotANumber {
            what: "W",
            word: "x".into(),
        };
        assert_eq!(e.to_string(), "W = 'x' is not a number");
        let e = TuiError::NotANumber {
            what: "",
            word: "x".into(),
        };
        assert_eq!(e.to_string(), "'x' is not a number");
        let e = TuiError::Usage {
            command: "sweep",
            usage: "KEY A B N",
        };
        assert_eq!(e.to_string(), "usage: sweep KEY A B N");
    }
}
