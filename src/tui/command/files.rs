//! Commands that read or write files: `export`, `save`, `load`, `snapshot`. Writes are
//! atomic ([`crate::io::write_atomic`]); an export is the pane's table rendered as the CLI
//! renders it (`.json`: [`crate::table::Table::to_json_string`], `.txt`: the aligned text,
//! else CSV).

use super::{Outcome, transition};
use crate::scenario::Scenario;
use crate::tui::app::{App, Pane};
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

/// `save [PATH]`: to PATH, or to the file the scenario came from.
pub fn save(app: &mut App, args: &[&str]) -> Result<Outcome, TuiError> {
    let path = match args.first() {
        Some(p) => PathBuf::from(p),
        None => app.path.clone().ok_or(TuiError::NoFile)?,
    };
    crate::io::write_atomic(&path, &app.scenario.to_toml_string())?;
    app.saved = app.scenario.clone();
    app.path = Some(path.clone());
    Ok(Outcome::Done(format!("saved {}", path.display())))
}

/// `load PATH`: another scenario, as one undoable transition.
pub fn load(app: &mut App, args: &[&str]) -> Result<Outcome, TuiError> {
    let path = args.first().ok_or(TuiError::Usage {
        command: "load",
        usage: "PATH",
    })?;
    let s = Scenario::load(Path::new(path))?;
    transition(app, |_| Ok(s.clone()))?;
    app.saved = app.scenario.clone();
    app.path = Some(PathBuf::from(path));
    Ok(Outcome::Done(format!("loaded {path}")))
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
