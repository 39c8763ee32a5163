//! Moving around: panes, selections, the Sensitivity pole (with its finite-difference
//! check), scrolling and zooming the time plots, scrubbing the arm view, the open/closed
//! toggle.

use crate::spectrum::Loop;
use crate::tui::action::Action;
use crate::tui::app::{App, Mode, Pane, SensView};

/// Tab / Shift-Tab / a number key.
pub fn pane(app: &mut App, action: &Action) {
    let n = Pane::ALL.len();
    let i = app.focus.index();
    let p = match action {
        Action::NextPane => Pane::ALL[(i + 1) % n],
        Action::PrevPane => Pane::ALL[(i + n - 1) % n],
        Action::FocusPane(j) => match Pane::ALL.get(*j) {
            Some(p) => *p,
            None => return,
        },
        _ => return,
    };
    focus(app, p);
}

/// Up, Down, PageUp, PageDown outside the command bar.
pub fn vertical(app: &mut App, action: &Action) {
    if matches!(app.mode, Mode::Editing { .. }) {
        return;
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
        return;
    }
    move_selection(app, pane, step);
}

/// g / G / Home / End: the first or last row of the focused pane (the Sensitivity pane's
/// first or last pole, with its finite-difference check).
pub fn jump(app: &mut App, last: bool) {
    if app.mode != Mode::Normal {
        return;
    }
    let pane = app.focus;
    let target = if last {
        app.rows(pane).saturating_sub(1)
    } else {
        0
    };
    app.selection[pane.index()] = target;
    if pane == Pane::Sensitivity {
        refresh_fd(app);
    }
}

/// Left / Right: the Sensitivity pole, the time-plot window, the arm-view sample.
pub fn horizontal(app: &mut App, left: bool) {
    let dir = if left { -1.0 } else { 1.0 };
    if app.mode != Mode::Normal {
        return;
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

/// `o`: open / closed loop in the Poles pane.
pub fn toggle_loop(app: &mut App) {
    app.show_loop = match app.show_loop {
        Loop::Open if app.closed_table.is_some() => Loop::Closed,
        Loop::Open => {
            app.status = "no controller: only the open loop exists".into();
            Loop::Open
        }
        Loop::Closed => Loop::Open,
    };
}

/// `+` / `-` on the time plots.
pub fn zoom(app: &mut App, factor: f64) {
    if let Some(v) = &mut app.sim {
        v.zoom = (v.zoom * factor).clamp(1e-3, 1.0);
        v.offset = v.offset.clamp(0.0, 1.0 - v.zoom);
    }
}

fn move_selection(app: &mut App, pane: Pane, step: isize) {
    let len = app.rows(pane);
    let sel = &mut app.selection[pane.index()];
    *sel = (*sel as isize + step).clamp(0, len.saturating_sub(1) as isize) as usize;
}

/// The sensitivity table of the selected pole of the Sensitivity pane, with its
/// finite-difference check.
fn refresh_fd(app: &mut App) {
    let pole = app.selected(Pane::Sensitivity);
    if app
        .sens_view
        .as_ref()
        .is_some_and(|v| v.pole == pole && v.checked)
    {
        return;
    }
    if let Ok(d) = &app.sens {
        // A check that cannot be computed leaves its cells empty.
        let table = d.table(pole, true).or_else(|_| d.table(pole, false));
        app.sens_view = table.ok().map(|table| SensView {
            pole,
            checked: true,
            table,
        });
    }
}

/// Focus a pane; the one left becomes the secondary pane.
pub fn focus(app: &mut App, p: Pane) {
    if app.focus != Pane::Parameters && app.focus != p {
        app.secondary = app.focus;
    }
    app.focus = p;
    if p == Pane::Sensitivity {
        refresh_fd(app);
    }
}

/// Up / Down in the command bar: older / newer history lines.
pub fn browse_history(app: &mut App, older: bool) {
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
