//! Log pane: every action with its result or error, newest last.

use super::chrome::{app_style, block, fit};
use crate::tui::app::{App, Pane};
use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::widgets::{Cell, Row, Table, TableState};

/// Draw the log.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let action_w = (area.width as usize / 2).saturating_sub(6);
    let result_w = (area.width as usize).saturating_sub(action_w + 10);
    let rows: Vec<Row> = app
        .log
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let (text, style) = match &e.result {
                Ok(m) => (m.clone(), Style::new()),
                Err(m) => (
                    format!("error: {m}"),
                    app_style(app, Style::new().fg(Color::Red)),
                ),
            };
            Row::new(vec![
                Cell::from(format!("{:>3}", i + 1)),
                Cell::from(fit(&e.action, action_w)),
                Cell::from(fit(&text, result_w)).style(style),
            ])
        })
        .collect();
    let table = Table::new(
        rows,
        [
            Constraint::Length(4),
            Constraint::Length(action_w as u16),
            Constraint::Min(10),
        ],
    )
    .header(
        Row::new(vec!["  #", "action", "result"]).style(Style::new().add_modifier(Modifier::BOLD)),
    )
    .block(block(app, "0 Log".into(), focused))
    .row_highlight_style(app_style(
        app,
        Style::new().add_modifier(Modifier::REVERSED),
    ));
    let mut state = TableState::default();
    state.select(Some(app.selected(Pane::Log)));
    f.render_stateful_widget(table, area, &mut state);
}
