//! The only place that changes the workbench state. It returns an [`Effect`] for what only
//! the caller can do (it owns the terminal and the worker thread). One file per group of
//! actions: `navigate` (panes, selections, scrolling), `input` (typing, Enter, Esc,
//! quit), `jobs` (progress and results of worker jobs).

mod help;
mod input;
mod jobs;
mod log;
mod navigate;

use super::action::Action;
use super::app::{App, Mode, Pane};
use super::command::{self, Outcome};
use super::error::TuiError;
use super::line_edit::Edit;
use super::worker::{Busy, Job, JobOutput};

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
    let effect = if effect == Effect::None && app.beam_pending && app.busy.is_none() {
        app.beam_pending = false;
        let job = Job::Beam {
            scenario: app.scenario.clone(),
        };
        app.busy = Some(Busy::new(job.label(), app.loads));
        Effect::Start(Box::new(job))
    } else {
        effect
    };
    if let Effect::Start(_) = &effect {
        app.running_from = Some(app.provenance());
    }
    if app.scenario.arm.is_none() {
        app.verdict = match &app.beam {
            Some(Ok(b)) => Some(super::verdict::Verdict::of_beam(&b.poles, &b.zeros)),
            _ => None,
        };
    }
    app.refresh_stale();
    effect
}

/// The panes a finished job's output fills, and the state it was computed from.
fn stamp(app: &mut App, output: &JobOutput) {
    let from = app.running_from.take().unwrap_or_else(|| app.provenance());
    let panes: &[Pane] = match output {
        JobOutput::Sweep { .. } => &[Pane::RootLocus],
        JobOutput::Simulate(_) => &[Pane::TimePlots, Pane::ArmView],
        JobOutput::Beam(_) => &[Pane::Beam],
    };
    for p in panes {
        app.made_from[p.index()] = Some(from.clone());
    }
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
            input::browse(app, action == Action::Up);
        }
        Action::Up | Action::Down | Action::PageUp | Action::PageDown => {
            navigate::vertical(app, &action)
        }
        Action::Left | Action::Right => navigate::horizontal(app, action == Action::Left),
        Action::ToggleLoop => navigate::toggle_loop(app),
        // Jobs, log: Enter on a log line shows it whole.
        Action::Enter if app.mode == Mode::Normal && app.focus == Pane::Log => log::toggle(app),
        Action::Enter => return input::enter(app),
        Action::Char(c) => input::type_char(app, c),
        Action::Backspace => input::edit(app, Edit::Backspace),
        Action::Complete => input::complete(app, true),
        Action::CommandBar(text) => input::command_bar(app, text),
        Action::Run(line) => return run(app, &line),
        Action::Undo => return run(app, "undo"),
        Action::Redo => return run(app, "redo"),
        Action::Save => return run(app, "save"),
        Action::JobProgress(f) => jobs::progress(app, f),
        Action::JobDone(result) => {
            if let Ok(output) = &result {
                stamp(app, output);
            } else {
                app.running_from = None;
            }
            jobs::done(app, result)
        }
        Action::Zoom(factor) => navigate::zoom(app, factor),
        // Tables: g/G/Home/End.
        Action::First | Action::Last => navigate::jump(app, action == Action::Last),
        // Keys and discovery (issue 13).
        Action::Edit(e) => input::edit(app, e),
        Action::HistorySearch => input::history_search(app),
        Action::CompletePrev => input::complete(app, false),
        Action::HelpNav(n) => help::nav(app, n),
        // Plots.
        Action::Cursor { forward, coarse } => navigate::cursor(app, forward, coarse),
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
