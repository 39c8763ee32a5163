//! The only place that changes the workbench state.

use super::action::Action;
use super::app::{App, Mode, Pane};
use crate::analysis::Loop;

/// Apply an action.
pub fn update(app: &mut App, action: Action) {
    match action {
        Action::ForceQuit => app.quit = true,
        Action::Quit => {
            if app.dirty() {
                app.mode = Mode::ConfirmQuit;
                app.status =
                    "unsaved changes: press y or q to quit without saving, any other key to stay"
                        .into();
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
            if matches!(app.mode, Mode::Editing { .. }) {
                app.status = "edit cancelled".into();
            } else if app.mode == Mode::ConfirmQuit {
                app.status = "quit cancelled".into();
            }
            app.mode = Mode::Normal;
        }
        Action::NextPane | Action::PrevPane => {
            let n = Pane::ALL.len();
            let i = Pane::ALL.iter().position(|p| *p == app.focus).unwrap_or(0);
            let j = if action == Action::NextPane {
                (i + 1) % n
            } else {
                (i + n - 1) % n
            };
            app.focus = Pane::ALL[j];
        }
        Action::FocusPane(i) => {
            if let Some(p) = Pane::ALL.get(i) {
                app.focus = *p;
            }
        }
        Action::Up | Action::Down | Action::PageUp | Action::PageDown => {
            let step: isize = match action {
                Action::Up => -1,
                Action::Down => 1,
                Action::PageUp => -10,
                _ => 10,
            };
            let (sel, len) = match app.focus {
                Pane::Parameters => (&mut app.param_sel, app.fields.len()),
                Pane::Poles => {
                    let len = app.pole_table().map(|t| t.rows.len()).unwrap_or(0);
                    (&mut app.pole_sel, len)
                }
            };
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
        Action::Enter => match &app.mode {
            Mode::Editing { buffer } => {
                let buffer = buffer.clone();
                apply_edit(app, &buffer);
            }
            _ if app.focus == Pane::Parameters => {
                if let Some(f) = app.fields.get(app.param_sel) {
                    app.mode = Mode::Editing {
                        buffer: f.value.clone(),
                    };
                    app.status = format!("editing {}: Enter applies, Esc cancels", f.key);
                }
            }
            _ => {}
        },
        Action::Char(c) => {
            if let Mode::Editing { buffer } = &mut app.mode {
                buffer.push(c);
            }
        }
        Action::Backspace => {
            if let Mode::Editing { buffer } = &mut app.mode {
                buffer.pop();
            }
        }
        Action::Undo => swap_history(app, true),
        Action::Redo => swap_history(app, false),
        Action::Save => save(app),
    }
}

/// Apply `KEY=buffer` to the selected field; an invalid value is refused with the reason
/// and the old value (and results) kept.
fn apply_edit(app: &mut App, buffer: &str) {
    let Some(field) = app.fields.get(app.param_sel).cloned() else {
        return;
    };
    let set = format!("{}={}", field.key, buffer.trim());
    match app.scenario.with_overrides(std::slice::from_ref(&set)) {
        Err(e) => {
            app.status = format!("refused: {}: {}", e.key, e.message);
            // Stay in edit mode so the user can fix the text.
        }
        Ok(new) => {
            let old = std::mem::replace(&mut app.scenario, new);
            match app.recompute() {
                Ok(()) => {
                    app.undo.push(old);
                    app.redo.clear();
                    app.mode = Mode::Normal;
                    app.status = format!("{} = {}", field.key, buffer.trim());
                }
                Err(e) => {
                    app.scenario = old;
                    let _ = app.recompute();
                    app.status = format!("refused: {}: {e}", field.key);
                }
            }
        }
    }
}

fn swap_history(app: &mut App, undo: bool) {
    let (from, name) = if undo {
        (&mut app.undo, "undo")
    } else {
        (&mut app.redo, "redo")
    };
    let Some(prev) = from.pop() else {
        app.status = format!("nothing to {name}");
        return;
    };
    let cur = std::mem::replace(&mut app.scenario, prev);
    if undo {
        app.redo.push(cur)
    } else {
        app.undo.push(cur)
    }
    let _ = app.recompute();
    app.status = format!("{name} done");
}

fn save(app: &mut App) {
    let Some(path) = app.path.clone() else {
        app.status = "no file to save to (the embedded default): use flexarm tui FILE".into();
        return;
    };
    match crate::cli::write_atomic(&path, &app.scenario.to_toml_string()) {
        Ok(()) => {
            app.saved = app.scenario.clone();
            app.status = format!("saved {}", path.display());
        }
        Err(e) => app.status = format!("not saved: {e}"),
    }
}
