//! Parameters pane: every scenario value with its key path and unit; Enter edits in place.

use super::chrome::{app_style, block};
use crate::tui::app::{App, Mode};
use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::widgets::{Cell, Row, Table, TableState};

/// Draw the parameter list.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let key_w = app
        .fields
        .iter()
        .map(|x| x.key.len())
        .max()
        .unwrap_or(10)
        .min(30) as u16;
    let unit_w = 7u16;
    let value_w = (area.width as usize).saturating_sub(key_w as usize + unit_w as usize + 4);
    let rows: Vec<Row> = app
        .fields
        .iter()
        .enumerate()
        .map(|(i, fld)| {
            let value = match (
                &app.mode,
                i == app.selected(crate::tui::app::Pane::Parameters),
            ) {
                (Mode::Editing { line }, true) => super::cmdline::edit_cell(line, value_w),
                _ => super::chrome::fit(&fld.value, value_w).into(),
            };
            Row::new(vec![
                Cell::from(fld.key.clone()),
                Cell::from(value),
                Cell::from(fld.unit.clone()),
            ])
        })
        .collect();
    let title = match &app.path {
        Some(p) => format!("1 Parameters - {}", p.display()),
        None => "1 Parameters - embedded default".into(),
    };
    let table = Table::new(
        rows,
        [
            Constraint::Length(key_w),
            Constraint::Min(8),
            Constraint::Length(unit_w),
        ],
    )
    .header(Row::new(vec!["key", "value", "unit"]).style(Style::new().add_modifier(Modifier::BOLD)))
    .block(block(app, title, focused))
    .row_highlight_style(app_style(
        app,
        Style::new().add_modifier(Modifier::REVERSED),
    ));
    let mut state = TableState::default();
    if focused {
        state.select(Some(app.selected(crate::tui::app::Pane::Parameters)));
    }
    f.render_stateful_widget(table, area, &mut state);
}
