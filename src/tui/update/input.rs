//! Typing: the value editor and the command bar (readline's edits, Tab's candidate list,
//! Ctrl-R's history search), Enter (edit a value, apply it, run a command), Esc, help,
//! quitting, and the answer to the unsaved-changes question that quitting, `:load` and
//! `:new` ask first (s save, d discard, c / Esc cancel).

use super::Effect;
use crate::tui::app::{App, LogEntry, Mode, Pane, Pending, Reply};
use crate::tui::command::{self, complete as cands, files};
use crate::tui::line_edit::{Candidates, Edit, HistorySearch, LineEdit};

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
            let r = files::open(app, &path);
            app.record(format!("load {path}"), r);
        }
    }
}

/// `?`: open or close the help overlay.
pub fn help(app: &mut App) {
    app.mode = if matches!(app.mode, Mode::Help { .. }) {
        Mode::Normal
    } else {
        Mode::help(0)
    };
}

/// Esc: leave the mode (a history or help search first), or cancel the running job.
pub fn cancel(app: &mut App) -> Effect {
    match &mut app.mode {
        Mode::Command {
            search: search @ Some(_),
            ..
        } => {
            *search = None;
            app.status = "history search cancelled".into();
            return Effect::None;
        }
        Mode::Help {
            search: search @ Some(_),
            ..
        } => {
            *search = None;
            return Effect::None;
        }
        _ => {}
    }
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

/// Enter: apply the edit, run the command line (the line a history search found), find
/// the help search, or start editing the selected value.
pub fn enter(app: &mut App) -> Effect {
    accept_search(app);
    match app.mode.clone() {
        Mode::Editing { line } => apply_edit(app, &line.text()),
        Mode::Command { line, .. } => {
            app.mode = Mode::Normal;
            return super::run(app, &line.text());
        }
        Mode::Help {
            search: Some(typed),
            cursor,
            ..
        } => {
            let query = typed.text();
            let found = super::help::find(&query, cursor, true);
            app.mode = Mode::Help {
                cursor: found.unwrap_or(cursor),
                search: None,
                query: query.clone(),
            };
            if found.is_none() {
                app.status = format!("help: '{query}' not found");
            }
        }
        _ if app.focus == Pane::Parameters => {
            if let Some(f) = app.fields.get(app.selected(Pane::Parameters)) {
                app.mode = Mode::Editing {
                    line: LineEdit::new(&f.value),
                };
                app.status = format!("editing {}: Enter applies, Esc cancels", f.key);
            }
        }
        _ => {}
    }
    Effect::None
}

/// A typed character: into the value, the command line (closing the candidate list), the
/// history search (which looks again) or the help search.
pub fn type_char(app: &mut App, c: char) {
    match &mut app.mode {
        Mode::Command {
            search: Some(s), ..
        } => {
            s.query.push(c);
            // The line found so far stays when it still matches, as in bash.
            let from = s.found.map_or(app.history.len(), |f| f + 1);
            s.found = s.find(&app.history, from);
        }
        Mode::Command {
            line, candidates, ..
        } => {
            line.insert(c);
            *candidates = None;
        }
        Mode::Editing { line }
        | Mode::Help {
            search: Some(line), ..
        } => line.insert(c),
        _ => {}
    }
}

/// A cursor move or deletion in the line being typed. In a history search, Backspace
/// shortens the search; any other edit takes the line found and edits it.
pub fn edit(app: &mut App, e: Edit) {
    if let Mode::Command {
        search: Some(s), ..
    } = &mut app.mode
        && e == Edit::Backspace
    {
        s.query.pop();
        s.found = s.find(&app.history, app.history.len());
        return;
    }
    accept_search(app);
    match &mut app.mode {
        Mode::Command {
            line, candidates, ..
        } => {
            line.apply(e);
            *candidates = None;
        }
        Mode::Editing { line }
        | Mode::Help {
            search: Some(line), ..
        } => line.apply(e),
        _ => {}
    }
}

/// Ctrl-R in the command bar: start a reverse history search, or look for an older match.
pub fn history_search(app: &mut App) {
    let n = app.history.len();
    if let Mode::Command {
        search, candidates, ..
    } = &mut app.mode
    {
        *candidates = None;
        match search {
            None => *search = Some(HistorySearch::default()),
            Some(s) => {
                let before = s.found.unwrap_or(n);
                match s.find(&app.history, before) {
                    Some(f) => s.found = Some(f),
                    None => app.status = format!("no older command with '{}'", s.query),
                }
            }
        }
    }
}

/// End a history search, keeping the line it found (Enter, an edit, Up/Down, Tab).
pub fn accept_search(app: &mut App) {
    if let Mode::Command { line, search, .. } = &mut app.mode
        && let Some(s) = search.take()
        && let Some(found) = s.found.and_then(|i| app.history.get(i))
    {
        line.set(found);
    }
}

/// Up / Down in the command bar: older / newer history lines.
pub fn browse(app: &mut App, older: bool) {
    accept_search(app);
    super::navigate::browse_history(app, older);
}

/// Tab (`forward`) or Shift-Tab in the command bar. A first press completes the word before
/// the cursor as far as its candidates agree and, when there are several, lists them above
/// the bar; each further press puts the next (previous) candidate into the line.
pub fn complete(app: &mut App, forward: bool) {
    accept_search(app);
    let Mode::Command {
        line, candidates, ..
    } = &mut app.mode
    else {
        return;
    };
    if let Some(c) = candidates
        && !c.items.is_empty()
    {
        let n = c.items.len();
        let next = match (c.selected, forward) {
            (None, true) => 0,
            (None, false) => n.saturating_sub(1),
            (Some(i), true) => (i + 1) % n,
            (Some(i), false) => (i + n.saturating_sub(1)) % n,
        };
        c.selected = Some(next);
        line.replace_before_cursor(c.start, &c.items[next]);
        return;
    }
    let before = line.before_cursor();
    let found = cands::candidates(app, &before);
    let Mode::Command {
        line, candidates, ..
    } = &mut app.mode
    else {
        return;
    };
    match found.items.as_slice() {
        [] => {
            let word: String = before.chars().skip(found.start).collect();
            app.status = format!("nothing to complete for '{word}'");
        }
        [one] => line.replace_before_cursor(found.start, &cands::finished(one)),
        many => {
            line.replace_before_cursor(found.start, &cands::common_prefix(many));
            app.status = format!("{} candidates: Tab / Shift-Tab cycle", many.len());
            *candidates = Some(Candidates {
                start: found.start,
                items: found.items,
                selected: None,
            });
        }
    }
}

/// Open the command bar with `text`.
pub fn command_bar(app: &mut App, text: String) {
    app.history_pos = None;
    app.mode = Mode::command(&text);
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
