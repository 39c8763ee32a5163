//! Commands about what is shown and the history: `loop`, `pane`, `undo`, `redo`, `quit`,
//! `help`.

use super::Outcome;
use crate::spectrum::Loop;
use crate::tui::app::{App, Mode, Pane, Pending};
use crate::tui::error::TuiError;

/// The pane names `pane` and `export` take, as in [`Pane::table_name`].
pub const PANE_NAMES: &str =
    "params|poles|gains|sensitivity|controllability|locus|plots|arm|beam|log";

/// `loop open|closed`.
pub fn show_loop(app: &mut App, args: &[&str]) -> Result<Outcome, TuiError> {
    super::jobs::needs_arm(app, "loop")?;
    app.show_loop = match args {
        ["open"] => Loop::Open,
        ["closed"] if app.closed_table.is_some() => Loop::Closed,
        ["closed"] => return Err(TuiError::OpenLoopOnly),
        _ => {
            return Err(TuiError::Usage {
                command: "loop",
                usage: "open|closed",
            });
        }
    };
    app.focus = Pane::Poles;
    Ok(Outcome::Done(format!(
        "showing {} loop",
        app.show_loop.name()
    )))
}

/// `pane NAME`.
pub fn pane(app: &mut App, args: &[&str]) -> Result<Outcome, TuiError> {
    let p = args
        .first()
        .and_then(|n| Pane::named(n))
        .ok_or(TuiError::Usage {
            command: "pane",
            usage: PANE_NAMES,
        })?;
    app.focus = p;
    Ok(Outcome::Done(format!("pane {}", p.title())))
}

/// `undo` (`undo = true`) or `redo`.
pub fn undo_redo(app: &mut App, undo: bool) -> Result<Outcome, TuiError> {
    let action = if undo { "undo" } else { "redo" };
    let from = if undo { &mut app.undo } else { &mut app.redo };
    let prev = from.pop().ok_or(TuiError::NothingTo { action })?;
    let cur = std::mem::replace(&mut app.scenario, prev);
    if undo {
        app.redo.push(cur);
    } else {
        app.undo.push(cur);
    }
    let _ = app.recompute();
    Ok(Outcome::Done(format!("{action} done")))
}

/// `quit` (asks first when there are unsaved changes) or `quit!` (`force`: does not).
pub fn quit(app: &mut App, force: bool) -> Result<Outcome, TuiError> {
    if force || !app.dirty() {
        app.quit = true;
        return Ok(Outcome::Done("quit".into()));
    }
    Ok(Outcome::Done(app.ask(Pending::Quit)))
}

/// `help [COMMAND]`: open the help overlay (at the command's line when one is named).
pub fn help(app: &mut App, args: &[&str]) -> Result<Outcome, TuiError> {
    let line = match args.first() {
        None => 0,
        Some(c) => {
            crate::tui::action::help_line_of(c.trim_start_matches(':')).ok_or_else(|| {
                TuiError::UnknownCommand {
                    word: c.to_string(),
                }
            })?
        }
    };
    app.mode = Mode::help(line);
    Ok(Outcome::Done(
        "help: j/k scroll, / search, Esc closes".into(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pane_names_are_the_table_names() {
        let names: Vec<&str> = Pane::ALL.iter().map(|p| p.table_name()).collect();
        assert_eq!(PANE_NAMES, names.join("|"));
    }
}
