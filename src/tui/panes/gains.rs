//! Gains pane: the controller's gain matrix, one row per state (k1j shoulder, k2j elbow),
//! in the scenario's units; zero rows are the unused feedbacks. It draws the gains table
//! ([`crate::report::gains_table`], inputs as rows) transposed: states down the screen.

use super::chrome::notice;
use super::table_layout::{Col, Kind};
use super::table_view::{Spec, render_spec};
use crate::table::{Cell, Table};
use crate::tui::app::{App, Pane};
use ratatui::Frame;
use ratatui::layout::Rect;

/// The gains table with states as rows: state, gain names, shoulder and elbow gains.
pub fn transposed(t: &Table) -> Table {
    let mut out = Table::new(
        t.title.clone(),
        &[
            ("state", ""),
            ("gains", ""),
            ("shoulder", ""),
            ("elbow", ""),
        ],
    );
    let gain = |i: usize, j: usize| {
        t.rows
            .get(i)
            .and_then(|r| r.get(j + 1))
            .cloned()
            .unwrap_or(Cell::Empty)
    };
    for (j, state) in t.columns.iter().skip(1).enumerate() {
        out.rows.push(vec![
            Cell::Text(state.name.clone()),
            Cell::Text(format!("k1{0} / k2{0}", j + 1)),
            gain(0, j),
            gain(1, j),
        ]);
    }
    out
}

/// Draw the gain matrix.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(t) = &app.gains_table else {
        let msg = app.results_error();
        notice(app, f, area, "3 Gains", focused, msg);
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
    let cols = vec![
        Col::new(0, "state", Kind::Text).fixed(),
        Col::new(1, "gains", Kind::Text).fixed().shrink(2),
        Col::new(2, "shoulder", Kind::Number),
        Col::new(3, "elbow", Kind::Number),
    ];
    let spec = Spec {
        selected: Some(app.selected(Pane::Gains)),
        ..Spec::new(format!("3 Gains - {method}, u = K x{verified}"), cols)
    };
    render_spec(app, f, area, focused, &transposed(t), spec);
}
