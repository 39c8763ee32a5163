//! Typing: the edit and command buffers, Enter (edit a value, apply it, run a command),
//! Esc, help, quitting, and the answer to the unsaved-changes question that quitting,
//! `:load` and `:new` ask first (s save, d discard, c / Esc cancel).

use super::Effect;
use crate::tui::app::{App, LogEntry, Mode, Pane, Pending, Reply};
use crate::tui::command::{self, files};

/// `q` / Ctrl-C: quit, or ask first when the scenario has unsaved changes.
pub fn quit(app: &mut App) {
    if app.dirty() {
        app.ask(Pending::Quit);
    } else {
        app.quit = true;
    }
}

/// Ctrl-C: stop the running job; when none runs, or it was already asked to stop, quit
/// as `q` does (which asks first when there are unsaved changes).
pub fn interrupt(app: &mut App) -> Effect {
    if app.busy.is_some() && !app.cancel_requested {
        app.cancel_requested = true;
        app.status = "cancelling... (Ctrl-C again quits)".into();
        return Effect::Cancel;
    }
    quit(app);
    Effect::None
}

/// The answer to the unsaved-changes question: save (then go on unless the save failed),
/// discard (go on), or cancel (nothing changes).
pub fn reply(app: &mut App, r: Reply) {
    let Mode::Confirm { then } = std::mem::replace(&mut app.mode, Mode::Normal) else {
        return;
    };
    let what = then.describe();
    match r {
        Reply::Cancel => {
            app.status = format!("{what} cancelled: the changes are kept");
            return;
        }
        Reply::Save => match files::save(app, &[]) {
            Ok(command::Outcome::Done(msg)) => app.record("save", Ok(msg)),
            Ok(_) => {}
            Err(e) => {
                app.record("save", Err(e));
                let s = app.status.clone();
                app.status = format!("{s}; {what} cancelled, the changes are kept");
                return;
            }
        },
        Reply::Discard => {}
    }
    match then {
        Pending::Quit => app.quit = true,
        Pending::New => {
            let r = files::start_new(app).map(|_| "new scenario (untitled)".to_string());
            app.record("new", r);
        }
        Pending::Load(path) => {
            let r = files::open(app, &path).map(|()| format!("loaded {path}"));
            app.record(format!("load {path}"), r);
        }
    }
}

/// `?`: open or close the help overlay.
pub fn help(app: &mut App) {
    app.mode = if app.mode == Mode::Help {
        Mode::Normal
    } else {
        Mode::Help
    };
}

/// Esc: leave the mode, or cancel the running job.
pub fn cancel(app: &mut App) -> Effect {
    let was = std::mem::replace(&mut app.mode, Mode::Normal);
    match was {
        Mode::Editing { .. } => app.status = "edit cancelled".into(),
        Mode::Command { .. } => app.status = "command cancelled".into(),
        Mode::Confirm { then } => {
            app.status = format!("{} cancelled: the changes are kept", then.describe())
        }
        Mode::Normal if app.busy.is_some() => {
            app.cancel_requested = true;
            app.status = "cancelling...".into();
            return Effect::Cancel;
        }
        _ => {}
    }
    Effect::None
}

/// Enter: apply the edit, run the command line, or start editing the selected value.
pub fn enter(app: &mut App) -> Effect {
    match app.mode.clone() {
        Mode::Editing { buffer } => apply_edit(app, &buffer),
        Mode::Command { buffer } => {
            app.mode = Mode::Normal;
            return super::run(app, &buffer);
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
    }
    Effect::None
}

/// A typed character (`None`: Backspace) in the edit or command buffer.
pub fn type_char(app: &mut App, c: Option<char>) {
    if let Mode::Editing { buffer } | Mode::Command { buffer } = &mut app.mode {
        match c {
            Some(c) => buffer.push(c),
            None => {
                buffer.pop();
            }
        }
    }
}

/// Tab in the command bar: complete the last word.
pub fn complete(app: &mut App) {
    if let Mode::Command { buffer } = &app.mode {
        let done = command::complete(app, buffer);
        app.mode = Mode::Command { buffer: done };
    }
}

/// Open the command bar with `text`.
pub fn command_bar(app: &mut App, text: String) {
    app.history_pos = None;
    app.mode = Mode::Command { buffer: text };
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
            app.status = format!("refused: {e}");
            app.log.push(LogEntry {
                action,
                result: Err(e),
            });
        }
    }
}
