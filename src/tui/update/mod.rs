//! The only place that changes the workbench state. It returns an [`Effect`] for what only
//! the caller can do (it owns the terminal and the worker thread). One file per group of
//! actions: `navigate` (panes, selections, scrolling), `input` (typing, Enter, Esc,
//! quit), `jobs` (progress and results of worker jobs).

mod input;
mod jobs;
mod log;
mod navigate;

use super::action::Action;
use super::app::{App, Mode, Pane};
use super::command::{self, Outcome};
use super::error::TuiError;
use super::worker::{Busy, Job};

/// What the caller must do after an update.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Nothing.
    None,
    /// Write a text snapshot of the screen under this name.
    Snapshot(String),
    /// Start a job on the worker.
    Start(Box<Job>),
    /// Cancel the running job.
    Cancel,
}

/// Apply an action.
pub fn update(app: &mut App, action: Action) -> Effect {
    let effect = apply(app, action);
    if effect == Effect::None && app.beam_pending && app.busy.is_none() {
        app.beam_pending = false;
        let job = Job::Beam {
            scenario: app.scenario.clone(),
        };
        app.busy = Some(Busy::new(job.label(), app.loads));
        return Effect::Start(Box::new(job));
    }
    effect
}

fn apply(app: &mut App, action: Action) -> Effect {
    match action {
        Action::ForceQuit => app.quit = true,
        Action::Quit => input::quit(app),
        Action::Interrupt => return input::interrupt(app),
        Action::Reply(r) => input::reply(app, r),
        Action::Help => input::help(app),
        // Jobs, log: Esc closes the open log entry first.
        Action::Cancel if app.log_open && app.focus == Pane::Log => log::close(app),
        Action::Cancel => return input::cancel(app),
        Action::NextPane | Action::PrevPane | Action::FocusPane(_) => navigate::pane(app, &action),
        Action::Up | Action::Down if matches!(app.mode, Mode::Command { .. }) => {
            navigate::browse_history(app, action == Action::Up);
        }
        Action::Up | Action::Down | Action::PageUp | Action::PageDown => {
            navigate::vertical(app, &action)
        }
        Action::Left | Action::Right => navigate::horizontal(app, action == Action::Left),
        Action::ToggleLoop => navigate::toggle_loop(app),
        // Jobs, log: Enter on a log line shows it whole.
        Action::Enter if app.mode == Mode::Normal && app.focus == Pane::Log => log::toggle(app),
        Action::Enter => return input::enter(app),
        Action::Char(c) => input::type_char(app, Some(c)),
        Action::Backspace => input::type_char(app, None),
        Action::Complete => input::complete(app),
        Action::CommandBar(text) => input::command_bar(app, text),
        Action::Run(line) => return run(app, &line),
        Action::Undo => return run(app, "undo"),
        Action::Redo => return run(app, "redo"),
        Action::Save => return run(app, "save"),
        Action::JobProgress(f) => jobs::progress(app, f),
        Action::JobDone(result) => jobs::done(app, result),
        Action::Zoom(factor) => navigate::zoom(app, factor),
    }
    Effect::None
}

/// Run a command line, record it in the history and the log.
fn run(app: &mut App, line: &str) -> Effect {
    let line = line.trim().to_string();
    if line.is_empty() {
        return Effect::None;
    }
    if app.history.last() != Some(&line) {
        app.history.push(line.clone());
    }
    match command::execute(app, &line) {
        Ok(Outcome::Done(msg)) => app.record(line, Ok(msg)),
        Ok(Outcome::Snapshot(name)) => {
            app.record(line, Ok(format!("snapshot {name}")));
            return Effect::Snapshot(name);
        }
        Ok(Outcome::Start(job)) => {
            if let Some(b) = &app.busy {
                let label = b.label.clone();
                app.record(line, Err(TuiError::Busy { label }));
                return Effect::None;
            }
            app.busy = Some(Busy::new(job.label(), app.loads));
            app.status = format!("{}: started (Esc cancels)", job.label());
            app.history_pos = None;
            return Effect::Start(job);
        }
        Err(e) => app.record(line, Err(e)),
    }
    Effect::None
}
