//! The only place that changes the workbench state. It returns an [`Effect`] for what only
//! the caller can do (it owns the terminal and the worker thread).

use super::action::Action;
use super::app::{App, Mode, Pane};
use super::command::{self, Outcome};
use super::worker::{Job, JobOutput};
use crate::spectrum::Loop;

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
        app.busy = Some((job.label(), 0.0));
        return Effect::Start(Box::new(job));
    }
    effect
}

fn apply(app: &mut App, action: Action) -> Effect {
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
            let was = std::mem::replace(&mut app.mode, Mode::Normal);
            match was {
                Mode::Editing { .. } => app.status = "edit cancelled".into(),
                Mode::Command { .. } => app.status = "command cancelled".into(),
                Mode::ConfirmQuit => app.status = "quit cancelled".into(),
                Mode::Normal if app.busy.is_some() => {
                    app.status = "cancelling...".into();
                    return Effect::Cancel;
                }
                _ => {}
            }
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
                return Effect::None;
            }
            let step: isize = match action {
                Action::Up => -1,
                Action::Down => 1,
                Action::PageUp => -10,
                _ => 10,
            };
            // In Sensitivity, up/down scroll the gains; the pole moves with h/l.
            let pane = app.focus;
            if pane == Pane::Sensitivity {
                return Effect::None;
            }
            move_selection(app, pane, step);
        }
        Action::Left | Action::Right => {
            let dir = if action == Action::Left { -1.0 } else { 1.0 };
            if app.mode != Mode::Normal {
                return Effect::None;
            }
            match (app.focus, &mut app.sim) {
                (Pane::Sensitivity, _) => {
                    move_selection(app, Pane::Sensitivity, dir as isize);
                    refresh_fd(app);
                }
                (Pane::TimePlots, Some(v)) => {
                    v.offset = (v.offset + dir * 0.1 * v.zoom).clamp(0.0, 1.0 - v.zoom);
                }
                (Pane::ArmView, Some(v)) => {
                    let n = v.out.main.rows.len().max(1);
                    let step = (n / 100).max(1) as f64;
                    let i = (v.sample as f64 + dir * step).clamp(0.0, (n - 1) as f64) as usize;
                    v.set_sample(i);
                }
                _ => {}
            }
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
        Action::JobProgress(f) => {
            if let Some((label, _)) = &app.busy {
                let label = label.clone();
                app.status = format!("{label}: {:.0} % (Esc cancels)", 100.0 * f);
                app.busy = Some((label, f));
            }
        }
        Action::JobDone(result) => {
            let label = app
                .busy
                .take()
                .map(|(l, _)| l)
                .unwrap_or_else(|| "job".into());
            match result {
                Ok(JobOutput::Sweep { key, points }) => {
                    let n = points.len();
                    let sel = Pane::RootLocus.index();
                    app.selection[sel] = app.selection[sel].min(n.saturating_sub(1));
                    app.locus = Some((key, points));
                    app.record(label, Ok(format!("root locus: {n} points")));
                }
                Ok(JobOutput::Beam(b)) => {
                    let (scenario, view) = *b;
                    if scenario == app.scenario {
                        let n = view.poles.len();
                        app.beam = Some(Ok(view));
                        app.record(label, Ok(format!("beam: {n} poles")));
                    } else {
                        // The scenario changed meanwhile: search again.
                        app.beam_pending = true;
                    }
                }
                Ok(JobOutput::Simulate(out)) => {
                    let n = out.main.rows.len();
                    let msg = format!(
                        "{}: {n} samples, {} rhs evaluations",
                        out.main.label, out.main.stats.rhs_evals
                    );
                    app.sim = Some(super::app::SimView::new(*out));
                    app.record(label, Ok(msg));
                }
                Err(e) => app.record(label, Err(e)),
            }
        }
        Action::Zoom(factor) => {
            if let Some(v) = &mut app.sim {
                v.zoom = (v.zoom * factor).clamp(1e-3, 1.0);
                v.offset = v.offset.clamp(0.0, 1.0 - v.zoom);
            }
        }
    }
    Effect::None
}

fn move_selection(app: &mut App, pane: Pane, step: isize) {
    let len = app.rows(pane);
    let sel = &mut app.selection[pane.index()];
    *sel = (*sel as isize + step).clamp(0, len.saturating_sub(1) as isize) as usize;
}

/// Compute the finite-difference check for the selected pole of the Sensitivity pane.
fn refresh_fd(app: &mut App) {
    let pole = app.selected(Pane::Sensitivity);
    if app.sens_fd.as_ref().is_some_and(|(p, _)| *p == pole) {
        return;
    }
    if let Ok(d) = &app.sens {
        app.sens_fd = Some((pole, d.finite_differences(pole)));
    }
}

fn focus(app: &mut App, p: Pane) {
    if app.focus != Pane::Parameters && app.focus != p {
        app.secondary = app.focus;
    }
    app.focus = p;
    if p == Pane::Sensitivity {
        refresh_fd(app);
    }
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
            if let Some((label, _)) = &app.busy {
                app.record(line, Err(format!("busy with {label}: wait or press Esc")));
                return Effect::None;
            }
            app.busy = Some((job.label(), 0.0));
            app.status = format!("{}: started (Esc cancels)", job.label());
            app.history_pos = None;
            return Effect::Start(job);
        }
        Err(e) => app.record(line, Err(e)),
    }
    Effect::None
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
