//! Poles pane: the open- or closed-loop pole table (index, Re, Im, ω = |λ|, ζ), dominant
//! poles marked with *, right-half-plane poles red and marked `!`, the formulation in the
//! title, units in the headers (rad/s, or w_d in nondimensional scenarios).

use super::chrome::notice;
use super::table_layout::{Col, Kind};
use super::table_view::{Spec, re_positive, render_spec};
use crate::table::{Cell, Table};
use crate::tui::app::{App, Pane};
use ratatui::Frame;
use ratatui::layout::Rect;

/// The pane's columns of a pole table ([`crate::spectrum::pole_table`]): units from the
/// table, ζ with 3 decimals, ω with one count of decimals per column.
pub fn pole_cols(t: &Table, ascii: bool) -> Vec<Col> {
    let unit = t.columns.get(1).map(|c| c.unit.as_str()).unwrap_or("");
    let with = |name: &str| {
        if unit.is_empty() {
            name.to_string()
        } else {
            format!("{name} [{unit}]")
        }
    };
    let (omega, zeta) = if ascii {
        ("omega", "zeta")
    } else {
        ("ω", "ζ")
    };
    vec![
        Col::new(0, "#", Kind::Number).fixed(),
        Col::new(1, with("Re"), Kind::Number).short("Re"),
        Col::new(2, with("Im"), Kind::Number).short("Im"),
        Col::new(3, with(omega), Kind::Aligned).short(omega),
        Col::new(4, zeta, Kind::Decimals(3)),
        Col::new(5, "dom", Kind::Text).fixed().shrink(0),
    ]
}

/// A pole-table row with Re > 0.
pub fn unstable_pole(row: &[Cell]) -> bool {
    re_positive(row.get(1))
}

/// Draw the pole table, or why there is none.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(t) = app.pole_table() else {
        let msg = app.results_error();
        notice(app, f, area, "2 Poles", focused, msg);
        return;
    };
    let formulation = match &app.results {
        Ok(a) => crate::analysis::formulation_label(&a.params),
        Err(_) => String::new(),
    };
    let title = format!("2 Poles - {} loop, {formulation}", app.show_loop.name());
    let spec = Spec {
        selected: Some(app.selected(Pane::Poles)),
        unstable: Some(&unstable_pole),
        ..Spec::new(title, pole_cols(t, app.ascii))
    };
    render_spec(app, f, area, focused, t, spec);
}
