//! The only place that changes the workbench state.

use super::action::Action;
use super::app::{App, Mode, Pane};
use super::command::{self, Outcome};
use crate::analysis::Loop;

/// Apply an action. Returns a snapshot name when a command asked for one (the caller,
/// which owns the terminal size, writes it).
pub fn update(app: &mut App, action: Action) -> Option<String> {
    match action {
        Action::ForceQuit => app.quit = true,
        Action::Quit => {
            if app.dirty() {
                app.mode = Mode::ConfirmQuit;
                app.status =
                    "unsaved changes: y or q quits without saving, any other key stays".into();
            } else {
                app.quit = true;
            }
        }
        Action::Help => {
            app.mode = if app.mode == Mode::Help {
                Mode::Normal
            } else {
                Mode::Help
            };
        }
        Action::Cancel => {
            match app.mode {
                Mode::Editing { .. } => app.status = "edit cancelled".into(),
                Mode::Command { .. } => app.status = "command cancelled".into(),
                Mode::ConfirmQuit => app.status = "quit cancelled".into(),
                _ => {}
            }
            app.mode = Mode::Normal;
        }
        Action::NextPane | Action::PrevPane => {
            let n = Pane::ALL.len();
            let i = app.focus.index();
            let j = if action == Action::NextPane {
                (i + 1) % n
            } else {
                (i + n - 1) % n
            };
            focus(app, Pane::ALL[j]);
        }
        Action::FocusPane(i) => {
            if let Some(p) = Pane::ALL.get(i) {
                focus(app, *p);
            }
        }
        Action::Up | Action::Down if matches!(app.mode, Mode::Command { .. }) => {
            browse_history(app, action == Action::Up);
        }
        Action::Up | Action::Down | Action::PageUp | Action::PageDown => {
            if matches!(app.mode, Mode::Editing { .. }) {
                return None;
            }
            let step: isize = match action {
                Action::Up => -1,
                Action::Down => 1,
                Action::PageUp => -10,
                _ => 10,
            };
            let len = app.rows(app.focus);
            let sel = &mut app.selection[app.focus.index()];
            *sel = (*sel as isize + step).clamp(0, len.saturating_sub(1) as isize) as usize;
        }
        Action::ToggleLoop => {
            app.show_loop = match app.show_loop {
                Loop::Open if app.closed_table.is_some() => Loop::Closed,
                Loop::Open => {
                    app.status = "no controller: only the open loop exists".into();
                    Loop::Open
                }
                Loop::Closed => Loop::Open,
            };
        }
        Action::Enter => match app.mode.clone() {
            Mode::Editing { buffer } => apply_edit(app, &buffer),
            Mode::Command { buffer } => {
                app.mode = Mode::Normal;
                return run(app, &buffer);
            }
            _ if app.focus == Pane::Parameters => {
                if let Some(f) = app.fields.get(app.selected(Pane::Parameters)) {
                    app.mode = Mode::Editing {
                        buffer: f.value.clone(),
                    };
                    app.status = format!("editing {}: Enter applies, Esc cancels", f.key);
                }
            }
            _ => {}
        },
        Action::Char(c) => match &mut app.mode {
            Mode::Editing { buffer } | Mode::Command { buffer } => buffer.push(c),
            _ => {}
        },
        Action::Backspace => match &mut app.mode {
            Mode::Editing { buffer } | Mode::Command { buffer } => {
                buffer.pop();
            }
            _ => {}
        },
        Action::Complete => {
            if let Mode::Command { buffer } = &app.mode {
                let done = command::complete(app, buffer);
                app.mode = Mode::Command { buffer: done };
            }
        }
        Action::CommandBar(text) => {
            app.history_pos = None;
            app.mode = Mode::Command { buffer: text };
        }
        Action::Run(line) => return run(app, &line),
        Action::Undo => return run(app, "undo"),
        Action::Redo => return run(app, "redo"),
        Action::Save => return run(app, "save"),
    }
    None
}

fn focus(app: &mut App, p: Pane) {
    if app.focus != Pane::Parameters && app.focus != p {
        app.secondary = app.focus;
    }
    app.focus = p;
}

/// Run a command line, record it in the history and the log.
fn run(app: &mut App, line: &str) -> Option<String> {
    let line = line.trim().to_string();
    if line.is_empty() {
        return None;
    }
    if app.history.last() != Some(&line) {
        app.history.push(line.clone());
    }
    match command::execute(app, &line) {
        Ok(Outcome::Done(msg)) => app.record(line, Ok(msg)),
        Ok(Outcome::Snapshot(name)) => {
            app.record(line, Ok(format!("snapshot {name}")));
            return Some(name);
        }
        Err(e) => app.record(line, Err(e)),
    }
    None
}

fn browse_history(app: &mut App, older: bool) {
    if app.history.is_empty() {
        return;
    }
    let n = app.history.len();
    let pos = match (app.history_pos, older) {
        (None, true) => n - 1,
        (None, false) => return,
        (Some(p), true) => p.saturating_sub(1),
        (Some(p), false) if p + 1 < n => p + 1,
        (Some(_), false) => {
            app.history_pos = None;
            app.mode = Mode::Command {
                buffer: String::new(),
            };
            return;
        }
    };
    app.history_pos = Some(pos);
    app.mode = Mode::Command {
        buffer: app.history[pos].clone(),
    };
}

/// Apply `KEY=buffer` to the selected field; an invalid value is refused with the reason
/// and the old value (and results) kept, and the edit stays open to be fixed.
fn apply_edit(app: &mut App, buffer: &str) {
    let Some(field) = app.fields.get(app.selected(Pane::Parameters)).cloned() else {
        return;
    };
    let set = format!("{}={}", field.key, buffer.trim());
    let action = format!("set {} {}", field.key, buffer.trim());
    match command::apply_sets(app, std::slice::from_ref(&set)) {
        Ok(()) => {
            app.mode = Mode::Normal;
            app.record(action, Ok(format!("{} = {}", field.key, buffer.trim())));
        }
        Err(e) => {
            app.log.push(super::app::LogEntry {
                action,
                result: Err(e.clone()),
            });
            app.status = format!("refused: {e}");
        }
    }
}
