//! Sensitivity pane: ∂λ/∂k of the selected pole (h/l choose it) against every nonzero gain,
//! from left and right eigenvectors (thesis 3.26-3.30), with the central finite difference
//! beside each entry as an independent check (`ok`: it agrees). A right-half-plane pole is
//! marked `!` in the title (red when colour is allowed).

use super::chrome::block;
use super::table_layout::{Col, Kind};
use super::table_view::{Spec, render_spec};
use crate::table::Table;
use crate::tui::app::{App, Pane};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::widgets::{Paragraph, Wrap};

/// The columns of the sensitivity table the pane shows (the pole is in the title), with
/// their headers; the rightmost are left out first when the pane is narrow.
const COLUMNS: [(&str, &str); 6] = [
    ("gain", "gain"),
    ("re", "Re dλ/dk"),
    ("im", "Im dλ/dk"),
    ("fd_re", "Re fd"),
    ("fd_im", "Im fd"),
    ("fd_ok", "ok"),
];

/// The pane's title: the selected pole (1-based of `count`) and its value, `!` when its
/// real part is positive.
pub fn title(pole: usize, count: usize, z: crate::linalg::C64) -> String {
    let mark = if z.re > 0.0 { " ! unstable" } else { "" };
    format!(
        "4 Sensitivity - pole {}/{count} = {}{mark} (h/l)",
        pole + 1,
        crate::linalg::fmt_c(z)
    )
}

/// Draw the sensitivity table of the selected pole.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let d = match &app.sens {
        Err(e) => {
            f.render_widget(
                Paragraph::new(e.to_string())
                    .wrap(Wrap { trim: true })
                    .block(block(app, "4 Sensitivity".into(), focused)),
                area,
            );
            return;
        }
        Ok(d) => d,
    };
    let pole = app.selected(Pane::Sensitivity);
    let names: Vec<&str> = COLUMNS.iter().map(|(n, _)| *n).collect();
    let t = app
        .sens_view
        .as_ref()
        .filter(|v| v.pole == pole)
        .map(|v| v.table.project(&names))
        .unwrap_or_else(|| Table::new("", &[]));
    let cols: Vec<Col> = COLUMNS
        .iter()
        .filter_map(|(name, label)| {
            let j = t.column(name)?;
            let label = if app.ascii {
                label.replace('λ', "lambda")
            } else {
                label.to_string()
            };
            let kind = if *name == "gain" || *name == "fd_ok" {
                Kind::Text
            } else {
                Kind::Number
            };
            let c = Col::new(j, label, kind).short(*name);
            Some(if kind == Kind::Text { c.fixed() } else { c })
        })
        .collect();
    let z = d.poles.get(pole).copied().unwrap_or_default();
    let spec = Spec {
        alarm: z.re > 0.0,
        ..Spec::new(title(pole, d.poles.len(), z), cols)
    };
    render_spec(app, f, area, focused, &t, spec);
}
