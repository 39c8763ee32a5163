//! Mode-controllability pane: |pᵢₖ| = |wᵢᴴ bₖ| for each pole and input (thesis 3.5: a small
//! entry means the input barely moves that mode) and the eigenvalue condition numbers;
//! right-half-plane poles red and marked `!`.

use super::chrome::notice;
use super::table_layout::{Col, Kind};
use super::table_view::{Spec, re_positive, render_spec};
use crate::table::Cell;
use crate::tui::app::{App, Pane};
use crate::units::UnitSystem;
use ratatui::Frame;
use ratatui::layout::Rect;

/// A controllability row whose pole (column 1, `re+imj`) has Re > 0.
pub fn unstable_mode(row: &[Cell]) -> bool {
    re_positive(row.get(1))
}

/// Draw the mode-controllability table.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(t) = &app.modal_table else {
        let msg = app
            .sens
            .as_ref()
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        notice(app, f, area, "5 Controllability", focused, msg);
        return;
    };
    let unit = if app.scenario.units == UnitSystem::Nondimensional {
        "w_d"
    } else {
        "rad/s"
    };
    let cols = vec![
        Col::new(0, "#", Kind::Number).fixed(),
        Col::new(1, format!("pole [{unit}]"), Kind::Complex).short("pole"),
        Col::new(2, "shoulder", Kind::Number),
        Col::new(3, "elbow", Kind::Number),
        Col::new(4, "condition", Kind::Number).short("cond"),
    ];
    let spec = Spec {
        selected: Some(app.selected(Pane::Controllability)),
        unstable: Some(&unstable_mode),
        ..Spec::new("5 Controllability - |W^H B|, condition", cols)
    };
    render_spec(app, f, area, focused, t, spec);
}
