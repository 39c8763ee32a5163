//! The `:` command bar and the script runner's language: one command per line, mirroring
//! the CLI. Commands change the state only through [`transition`], which validates the new
//! scenario, recomputes, keeps undo history, and leaves everything as it was on error.
//! One file per group: [`edit`] (set, design, shift, formulation), [`jobs`] (sweep,
//! simulate), [`files`] (export, save, load, snapshot), [`view`] (loop, pane, undo, redo,
//! quit).

pub mod edit;
pub mod files;
pub mod jobs;
pub mod view;

use super::app::{App, Pane};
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
    ("load", "PATH: open another scenario (asks if unsaved)"),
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
    ("quit", "quit (asks if unsaved; quit! does not ask)"),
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
        "save" => files::save(app, &args),
        "load" => files::load(app, &args),
        "new" => files::new(app),
        "undo" => view::undo_redo(app, true),
        "redo" => view::undo_redo(app, false),
        "snapshot" => files::snapshot(&args),
        "quit" => view::quit(app, false),
        "quit!" => view::quit(app, true),
        other => Err(TuiError::UnknownCommand {
            word: other.to_string(),
        }),
    }
}

/// Complete the last word of a command line: command names, then scenario keys for `set`,
/// tables for `export`, panes, presets and methods.
pub fn complete(app: &App, line: &str) -> String {
    let words: Vec<&str> = line.split(' ').collect();
    let last = words.last().copied().unwrap_or("");
    let candidates: Vec<String> = if words.len() <= 1 {
        COMMANDS.iter().map(|(c, _)| c.to_string()).collect()
    } else if words.len() == 2 {
        match words[0] {
            "set" => app.fields.iter().map(|f| f.key.clone()).collect(),
            "export" | "pane" => Pane::ALL
                .iter()
                .map(|p| p.table_name().to_string())
                .collect(),
            "sweep" => app.fields.iter().map(|f| f.key.clone()).collect(),
            "formulation" => vec!["maizza-neto-1974".into(), "consistent".into()],
            "design" => [
                "none",
                "grg",
                "rigid-diagonal",
                "lqr",
                "robust",
                "simon-mitter",
                "gains",
            ]
            .iter()
            .map(|m| m.to_string())
            .collect(),
            "loop" => vec!["open".into(), "closed".into()],
            _ => Vec::new(),
        }
    } else {
        Vec::new()
    };
    let matches: Vec<&String> = candidates.iter().filter(|c| c.starts_with(last)).collect();
    let Some(first) = matches.first() else {
        return line.to_string();
    };
    let mut prefix: String = first.to_string();
    for m in &matches[1..] {
        while !m.starts_with(&prefix) {
            prefix.pop();
        }
    }
    let head = &line[..line.len() - last.len()];
    if matches.len() == 1 {
        format!("{head}{prefix} ")
    } else {
        format!("{head}{prefix}")
    }
}
