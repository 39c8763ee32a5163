//! Sensitivity pane: ∂λ/∂k of the selected pole (h/l choose it) against every nonzero gain,
//! from left and right eigenvectors (thesis 3.26-3.30), with the central finite difference
//! beside each entry as an independent check.

use super::chrome::block;
use super::table_view::{View, render_table};
use crate::table::Table;
use crate::tui::app::{App, Pane};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::widgets::{Paragraph, Wrap};

/// The columns of the sensitivity table the pane has room for (the pole is in the title).
const COLUMNS: [&str; 5] = ["gain", "re", "im", "fd_re", "fd_im"];

/// Draw the sensitivity table of the selected pole.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    match &app.sens {
        Err(e) => f.render_widget(
            Paragraph::new(e.to_string())
                .wrap(Wrap { trim: true })
                .block(block(app, "4 Sensitivity".into(), focused)),
            area,
        ),
        Ok(d) => {
            let pole = app.selected(Pane::Sensitivity);
            let t = app
                .sens_view
                .as_ref()
                .filter(|v| v.pole == pole)
                .map(|v| v.table.project(&COLUMNS))
                .unwrap_or_else(|| Table::new("", &[]));
            let z = d.poles.get(pole).copied().unwrap_or_default();
            let title = format!(
                "4 Sensitivity - pole {}/{} = {} (h/l)",
                pole + 1,
                d.poles.len(),
                crate::linalg::fmt_c(z)
            );
            render_table(
                app,
                f,
                area,
                focused,
                &t,
                View {
                    title,
                    widths: &[6, 13, 13, 13, 13],
                    selected: None,
                },
            );
        }
    }
}
