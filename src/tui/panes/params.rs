//! Parameters pane: every scenario value with its key path and unit; Enter edits in place.
//! The key column is as wide as the longest key that fits (longer keys shortened from the
//! left, so `…[0].mass_per_length` keeps its end), values are not cut when they fit (long
//! numbers take an exponent rather than lose digits), units in their own column.

use super::table_layout::{Col, Kind};
use super::table_view::{Spec, render_spec};
use crate::tui::app::{App, Mode, Pane};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::Line;

/// The in-place editor's cell, `width` columns wide: the part of the line around its
/// cursor (drawn in the value column of the edited row).
pub fn edit_cell(mode: &Mode, width: usize) -> Option<Line<'static>> {
    match mode {
        Mode::Editing { line } => Some(super::cmdline::edit_cell(line, width)),
        _ => None,
    }
}

/// Draw the parameter list.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(t) = app.table(Pane::Parameters) else {
        return;
    };
    let title = match (&app.path, &app.example) {
        (Some(p), _) => format!("1 Parameters - {}", p.display()),
        (None, Some(name)) => format!("1 Parameters - example {name} (no file: :w PATH)"),
        (None, None) => "1 Parameters - embedded default".into(),
    };
    // Values give up width first (down to 10 characters or a 4-digit number), then keys
    // (down to 12), units last.
    let cols = vec![
        Col::new(0, "key", Kind::Key).shrink(1).fixed(),
        Col::new(1, "value", Kind::Value).shrink(2),
        Col::new(2, "unit", Kind::Text).shrink(0).fixed(),
    ];
    let sel = app.selected(Pane::Parameters);
    // The editor's width: what the key (at most 30) and unit columns leave of the pane.
    let key_w = app
        .fields
        .iter()
        .map(|x| x.key.chars().count())
        .max()
        .unwrap_or(0);
    let unit_w = app
        .fields
        .iter()
        .map(|x| x.unit.chars().count())
        .max()
        .unwrap_or(0);
    let value_w = (area.width as usize)
        .saturating_sub(2 + key_w.min(30) + unit_w + 2)
        .max(8);
    let spec = Spec {
        selected: Some(sel),
        edit: edit_cell(&app.mode, value_w).map(|line| (sel, 1, line)),
        ..Spec::new(title, cols)
    };
    render_spec(app, f, area, focused, &t, spec);
}
