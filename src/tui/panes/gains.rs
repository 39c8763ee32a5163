//! Gains pane: the controller's gain matrix, one row per state (k1j shoulder, k2j elbow),
//! in the scenario's units; zero rows are the unused feedbacks. It draws the gains table
//! ([`crate::report::gains_table`], inputs as rows) transposed: states down the screen.

use super::chrome::{app_style, block};
use crate::tui::app::{App, Pane};
use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::widgets::{Cell, Paragraph, Row, Table, TableState};

/// Draw the gain matrix.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(t) = &app.gains_table else {
        let msg = app.results_error();
        f.render_widget(
            Paragraph::new(msg).block(block(app, "3 Gains".into(), focused)),
            area,
        );
        return;
    };
    let method = t
        .meta
        .get("method")
        .and_then(|m| m.as_str())
        .unwrap_or("none");
    // What the design verified it achieved (report::verification_line), in the title.
    let verified = match &app.results {
        Ok(a) => a
            .verification
            .as_ref()
            .map(|v| format!(" - {}", crate::report::verification_line(v)))
            .unwrap_or_default(),
        Err(_) => String::new(),
    };
    // Column j + 1 of the table is state j; row 0 the shoulder's gains, row 1 the elbow's.
    let gain = |i: usize, j: usize| {
        t.rows
            .get(i)
            .and_then(|r| r.get(j + 1))
            .map(|c| c.display())
            .unwrap_or_default()
    };
    let rows: Vec<Row> = t
        .columns
        .iter()
        .skip(1)
        .enumerate()
        .map(|(j, state)| {
            let k = format!("k1{0} / k2{0}", j + 1);
            Row::new(vec![
                Cell::from(state.name.clone()),
                Cell::from(format!("{k:<13}")),
                Cell::from(format!("{:>13}", gain(0, j))),
                Cell::from(format!("{:>13}", gain(1, j))),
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
    .block(block(
        app,
        format!("3 Gains - {method}, u = K x{verified}"),
        focused,
    ))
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
