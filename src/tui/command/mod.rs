//! The `:` command bar and the script runner's language: one command per line, mirroring
//! the CLI. Commands change the state only through [`transition`], which validates the new
//! scenario, recomputes, keeps undo history, and leaves everything as it was on error.
//! One file per group: [`edit`] (set, design, shift, formulation), [`jobs`] (sweep,
//! simulate), [`files`] (export, save, load, snapshot), [`view`] (loop, pane, undo, redo,
//! quit).

pub mod complete;
pub mod edit;
pub mod files;
pub mod jobs;
pub mod view;

use super::app::App;
use super::error::TuiError;
use crate::scenario::{Override, Scenario};

/// Command names with their argument synopsis, for help and completion.
pub const COMMANDS: &[(&str, &str)] = &[
    (
        "set",
        "KEY VALUE: change a scenario value (as --set KEY=VALUE)",
    ),
    (
        "design",
        "METHOD [W Z]: none, grg W Z, rigid-diagonal W Z, lqr, robust, simon-mitter",
    ),
    (
        "shift",
        "RE IM RE2 IM2: Simon-Mitter, move the pair near RE+IMj to RE2+IM2j",
    ),
    ("formulation", "PRESET: maizza-neto-1974 or consistent"),
    (
        "sweep",
        "KEY A B N: root locus against KEY from A to B (N values)",
    ),
    (
        "simulate",
        "[nonlinear]: run [simulation], the linear model overlaid",
    ),
    ("loop", "open|closed: which poles the Poles pane shows"),
    ("pane", "NAME: focus a pane"),
    (
        "export",
        "TABLE PATH: a pane's table to .csv, .json or .txt",
    ),
    (
        "save",
        "[PATH]: save (only changed values rewritten; atomic)",
    ),
    (
        "load",
        "PATH|EXAMPLE: open a scenario file or an embedded example (asks if unsaved)",
    ),
    (
        "examples",
        "list the embedded example scenarios (:load NAME opens one)",
    ),
    (
        "new",
        "start over on the default scenario (asks if unsaved)",
    ),
    ("undo", "undo the last change"),
    ("redo", "redo"),
    (
        "snapshot",
        "NAME: write the screen as text (scripts: into --snapshots)",
    ),
    ("help", "[COMMAND]: this help (at the command)"),
    ("quit", "quit (asks if unsaved; quit! does not ask)"),
];

/// Vim's names for the file and quit commands, with what they do.
pub const ALIASES: &[(&str, &str)] = &[
    ("q", "quit (asks if unsaved); :q! quits without asking"),
    ("w", "[PATH]: save (as :save)"),
    ("wq", "[PATH]: save, then quit"),
    ("x", "save if changed, then quit"),
    ("e", "PATH|EXAMPLE: open a scenario (as :load)"),
];

/// What a command asks of its caller beyond the state change.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Done; show the message.
    Done(String),
    /// Write a text snapshot of the screen under this name.
    Snapshot(String),
    /// Start a long job on the worker.
    Start(Box<crate::tui::worker::Job>),
}

/// Replace the scenario by `f(scenario)` if it validates and the model can be computed;
/// on any error the previous scenario and results stay.
pub fn transition(
    app: &mut App,
    f: impl FnOnce(&Scenario) -> Result<Scenario, TuiError>,
) -> Result<(), TuiError> {
    let new = f(&app.scenario)?;
    // Resolve it: a command can never make a scenario that breaks a rule.
    new.resolved()?;
    if new == app.scenario {
        return Ok(());
    }
    let old = std::mem::replace(&mut app.scenario, new);
    match app.recompute() {
        Ok(()) => {
            app.undo.push(old);
            app.redo.clear();
            Ok(())
        }
        Err(e) => {
            app.scenario = old;
            let _ = app.recompute();
            Err(e)
        }
    }
}

/// Apply `KEY=VALUE` overrides as one transition.
pub fn apply_sets(app: &mut App, sets: &[String]) -> Result<(), TuiError> {
    let overrides = sets
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<Vec<_>, _>>()?;
    transition(app, |s| {
        s.with_overrides(&overrides)
            .map(|l| l.scenario)
            .map_err(TuiError::Edit)
    })
}

/// A number argument named `what` (`W`, `A`; empty when unnamed).
pub(crate) fn number(what: &'static str, word: &str) -> Result<f64, TuiError> {
    word.parse().map_err(|_| TuiError::NotANumber {
        what,
        word: word.to_string(),
    })
}

/// Run one command line against the app.
pub fn execute(app: &mut App, line: &str) -> Result<Outcome, TuiError> {
    let line = line.trim();
    let (cmd, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
    let rest = rest.trim();
    let args: Vec<&str> = rest.split_whitespace().collect();
    match cmd {
        "" => Ok(Outcome::Done(String::new())),
        "set" => edit::set(app, rest),
        "design" => edit::design(app, &args),
        "formulation" => edit::formulation(app, &args),
        "shift" => edit::shift(app, &args),
        "sweep" => jobs::sweep(app, &args),
        "simulate" => jobs::simulate(app, &args),
        "loop" => view::show_loop(app, &args),
        "pane" => view::pane(app, &args),
        "export" => files::export(app, &args),
        "save" | "w" => files::save(app, &args),
        "wq" | "x" => files::save_and_quit(app, &args, cmd == "x"),
        "load" | "e" => files::load(app, &args),
        "examples" => Ok(Outcome::Done(files::list_examples(app))),
        "new" => files::new(app),
        "undo" => view::undo_redo(app, true),
        "redo" => view::undo_redo(app, false),
        "snapshot" => files::snapshot(&args),
        "quit" | "q" => view::quit(app, false),
        "quit!" | "q!" => view::quit(app, true),
        "help" => view::help(app, &args),
        other => Err(TuiError::UnknownCommand {
            word: other.to_string(),
        }),
    }
}

/// Complete the word before the cursor of a command line (see [`complete::candidates`]):
/// the line with the word completed as far as every candidate agrees.
pub fn complete(app: &App, line: &str) -> String {
    let c = complete::candidates(app, line);
    let head: String = line.chars().take(c.start).collect();
    match c.items.as_slice() {
        [] => line.to_string(),
        [one] => format!("{head}{}", complete::finished(one)),
        many => format!("{head}{}", complete::common_prefix(many)),
    }
}
