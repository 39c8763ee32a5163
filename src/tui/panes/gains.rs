//! Gains pane: the controller's gain matrix, one row per state (k1j shoulder, k2j elbow),
//! in the scenario's units; zero rows are the unused feedbacks.

use crate::tui::app::{App, Pane};
use crate::tui::view::{app_style, block};
use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::widgets::{Cell, Paragraph, Row, Table, TableState};

/// Draw the gain matrix.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(t) = &app.gains_table else {
        let msg = app.results.as_ref().err().cloned().unwrap_or_default();
        f.render_widget(
            Paragraph::new(msg).block(block(app, "3 Gains".into(), focused)),
            area,
        );
        return;
    };
    let method = app
        .scenario
        .control
        .as_ref()
        .map(|c| c.method.name())
        .unwrap_or("none");
    let rows: Vec<Row> = t
        .rows
        .iter()
        .map(|r| {
            let k = format!("k1{0} / k2{0}", r[1].display());
            Row::new(vec![
                Cell::from(r[0].display()),
                Cell::from(format!("{k:<13}")),
                Cell::from(format!("{:>13}", r[2].display())),
                Cell::from(format!("{:>13}", r[3].display())),
            ])
        })
        .collect();
    let table = Table::new(
        rows,
        [
            Constraint::Length(12),
            Constraint::Length(13),
            Constraint::Length(13),
            Constraint::Length(13),
        ],
    )
    .header(
        Row::new(vec!["state", "gains", "    shoulder", "       elbow"])
            .style(Style::new().add_modifier(Modifier::BOLD)),
    )
    .block(block(app, format!("3 Gains - {method}, u = K x"), focused))
    .row_highlight_style(app_style(
        app,
        Style::new().add_modifier(Modifier::REVERSED),
    ));
    let mut state = TableState::default();
    if focused {
        state.select(Some(app.selected(Pane::Gains)));
    }
    f.render_stateful_widget(table, area, &mut state);
}
