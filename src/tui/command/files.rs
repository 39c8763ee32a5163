//! Commands that read or write files: `export`, `save` (`w`, `wq`, `x`), `load` (`e`, a
//! file or an embedded example by name), `examples`, `new`, `snapshot`. Writes are
//! atomic ([`crate::io::write_atomic`]); an export is the pane's table rendered as the CLI
//! renders it (`.json`: [`crate::table::Table::to_json_string`], `.txt`: the aligned text,
//! else CSV).

use super::{Outcome, transition};
use crate::scenario::examples::{self, EXAMPLES, Source};
use crate::scenario::{Document, Scenario};
use crate::tui::app::{App, LogEntry, Pane, Pending, default_document};
use crate::tui::error::TuiError;
use std::path::{Path, PathBuf};

/// `export TABLE PATH`.
pub fn export(app: &mut App, args: &[&str]) -> Result<Outcome, TuiError> {
    let [table, path] = args else {
        return Err(TuiError::Usage {
            command: "export",
            usage: "TABLE PATH",
        });
    };
    let pane = Pane::named(table).ok_or_else(|| TuiError::NoTable {
        name: table.to_string(),
    })?;
    // Jobs/defaults: a table of the other kind of scenario says so.
    match pane {
        Pane::Parameters | Pane::Log => {}
        Pane::Beam => super::jobs::needs_beam(app, format!("export {table}"))?,
        _ => super::jobs::needs_arm(app, format!("export {table}"))?,
    }
    let t = app.table(pane).ok_or_else(|| TuiError::EmptyTable {
        name: table.to_string(),
    })?;
    t.check_finite()?;
    let text = if path.ends_with(".json") {
        t.to_json_string()
    } else if path.ends_with(".txt") {
        t.to_text()
    } else {
        t.to_csv()
    };
    crate::io::write_atomic(Path::new(path), &text)?;
    Ok(Outcome::Done(format!(
        "exported {table} to {path} ({} rows)",
        t.rows.len()
    )))
}

/// `save [PATH]`: to PATH, or to the file the scenario came from. Only the values that
/// changed are rewritten (the file's comments, key order and number formatting stay); an
/// unchanged scenario is not written to its own file at all; a write is atomic.
pub fn save(app: &mut App, args: &[&str]) -> Result<Outcome, TuiError> {
    let path = match args.first() {
        Some(p) => PathBuf::from(p),
        None => app.path.clone().ok_or(TuiError::NoFile)?,
    };
    if !app.dirty() && app.path.as_ref() == Some(&path) {
        return Ok(Outcome::Done(format!(
            "{} is unchanged: nothing written",
            path.display()
        )));
    }
    let (doc, kept) = app.doc.updated(&app.saved, &app.scenario);
    crate::io::write_atomic(&path, &doc.to_text())?;
    app.doc = doc;
    app.saved = app.scenario.clone();
    app.path = Some(path.clone());
    Ok(Outcome::Done(if kept {
        format!("saved {}", path.display())
    } else {
        format!(
            "saved {} (written anew: its layout could not be followed)",
            path.display()
        )
    }))
}

/// `load PATH` (`e PATH`): another scenario, from a file or, when no such file exists, the
/// embedded example it names (`example3`, `fig5_1.toml`). It is read and checked first;
/// with unsaved changes the question (save, discard, cancel) is asked before anything
/// changes.
pub fn load(app: &mut App, args: &[&str]) -> Result<Outcome, TuiError> {
    let path = args.first().ok_or(TuiError::Usage {
        command: "load",
        usage: "PATH|EXAMPLE (:examples lists the examples)",
    })?;
    not_busy(app)?;
    if app.dirty() {
        read(path)?.0.load()?;
        return Ok(Outcome::Done(app.ask(Pending::Load(path.to_string()))));
    }
    Ok(Outcome::Done(open(app, path)?))
}

/// `wq [PATH]` (save, then quit) or `x` (`only_if_changed`: save only when there are
/// unsaved changes, then quit); a failed save does not quit.
pub fn save_and_quit(
    app: &mut App,
    args: &[&str],
    only_if_changed: bool,
) -> Result<Outcome, TuiError> {
    let msg = if only_if_changed && !app.dirty() {
        "no changes".to_string()
    } else {
        match save(app, args)? {
            Outcome::Done(m) => m,
            _ => String::new(),
        }
    };
    app.quit = true;
    Ok(Outcome::Done(format!("{msg}; quit")))
}

/// `examples`: every embedded example as a Log line (`example NAME`: its description;
/// the Log is focused), and the summary for the status line.
pub fn list_examples(app: &mut App) -> String {
    for (name, text) in EXAMPLES {
        app.log.push(LogEntry {
            action: format!("example {name}"),
            result: Ok(examples::description(text, 200)),
        });
    }
    app.focus = Pane::Log;
    let names: Vec<&str> = EXAMPLES.iter().map(|(n, _)| *n).collect();
    format!(
        "{} embedded examples (the Log has their descriptions; :load NAME opens one): {}",
        EXAMPLES.len(),
        names.join(" ")
    )
}

/// The document `arg` names (a file, or an embedded example when no such file exists),
/// the file it is saved to (none for an example) and the example's name.
fn read(arg: &str) -> Result<(Document, Option<PathBuf>, Option<&'static str>), TuiError> {
    Ok(match examples::resolve(Path::new(arg)) {
        Source::File(p) => (Document::read(p)?, Some(p.to_path_buf()), None),
        Source::Example(name, text) => (
            Document::parse(text, &format!("<embedded {name}.toml>"))?,
            None,
            Some(name),
        ),
    })
}

/// `new`: start over on the embedded default scenario, without a file (asks first when
/// there are unsaved changes).
pub fn new(app: &mut App) -> Result<Outcome, TuiError> {
    not_busy(app)?;
    if app.dirty() {
        return Ok(Outcome::Done(app.ask(Pending::New)));
    }
    start_new(app)?;
    Ok(Outcome::Done(
        "new scenario (untitled): :save PATH names it".into(),
    ))
}

/// Replace the scenario by the file at `path` (or the embedded example it names) without
/// asking: its document, a fresh undo history, no results of the old scenario. Nothing
/// changes on error. The message says what was loaded.
pub fn open(app: &mut App, path: &str) -> Result<String, TuiError> {
    let (doc, file, example) = read(path)?;
    let loaded = doc.load()?;
    replace(app, loaded.scenario, doc, file)?;
    app.example = example.map(str::to_string);
    Ok(match example {
        Some(name) => format!("loaded the embedded example {name} (no file: :w PATH saves it)"),
        None => format!("loaded {path}"),
    })
}

/// Replace the scenario by the embedded default without asking (no file).
pub fn start_new(app: &mut App) -> Result<(), TuiError> {
    let s = Scenario::default_scenario();
    let doc = default_document().unwrap_or_else(|| Document::of(&s));
    replace(app, s, doc, None)?;
    app.example = None;
    Ok(())
}

/// A running job's results belong to the scenario it was started on: no other scenario
/// replaces it meanwhile (Esc cancels the job).
fn not_busy(app: &App) -> Result<(), TuiError> {
    match &app.busy {
        Some(b) => Err(TuiError::Busy {
            label: b.label.clone(),
        }),
        None => Ok(()),
    }
}

fn replace(
    app: &mut App,
    s: Scenario,
    doc: Document,
    path: Option<PathBuf>,
) -> Result<(), TuiError> {
    not_busy(app)?;
    transition(app, |_| Ok(s.clone()))?;
    app.doc = doc;
    app.saved = app.scenario.clone();
    app.path = path;
    // Undo must not bring the other file's values back under this file's name.
    app.undo.clear();
    app.redo.clear();
    // Jobs: a late result of the old scenario is dropped (update/jobs.rs).
    app.loads += 1;
    app.sim = None;
    app.locus = None;
    Ok(())
}

/// `snapshot NAME`: the caller writes the screen as NAME.txt.
pub fn snapshot(args: &[&str]) -> Result<Outcome, TuiError> {
    let name = args.first().ok_or(TuiError::Usage {
        command: "snapshot",
        usage: "NAME",
    })?;
    if name.contains('/') || name.contains("..") {
        return Err(TuiError::SnapshotName);
    }
    Ok(Outcome::Snapshot(name.to_string()))
}
