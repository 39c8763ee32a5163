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

/// The in-place editor's cell: what is drawn in the value column of the edited row.
pub fn edit_cell(mode: &Mode) -> Option<Line<'static>> {
    match mode {
        Mode::Editing { buffer } => Some(Line::from(format!("{buffer}_"))),
        _ => None,
    }
}

/// Draw the parameter list.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(t) = app.table(Pane::Parameters) else {
        return;
    };
    let title = match &app.path {
        Some(p) => format!("1 Parameters - {}", p.display()),
        None => "1 Parameters - embedded default".into(),
    };
    // Values give up width first (down to 10 characters or a 4-digit number), then keys
    // (down to 12), units last.
    let cols = vec![
        Col::new(0, "key", Kind::Key).shrink(1).fixed(),
        Col::new(1, "value", Kind::Value).shrink(2),
        Col::new(2, "unit", Kind::Text).shrink(0).fixed(),
    ];
    let sel = app.selected(Pane::Parameters);
    let spec = Spec {
        selected: Some(sel),
        edit: edit_cell(&app.mode).map(|line| (sel, 1, line)),
        ..Spec::new(title, cols)
    };
    render_spec(app, f, area, focused, &t, spec);
}
