//! Mode-controllability pane: |pᵢₖ| = |wᵢᴴ bₖ| for each pole and input (thesis 3.5: a small
//! entry means the input barely moves that mode) and the eigenvalue condition numbers.

use super::chrome::notice;
use super::table_view::{View, render_table};
use crate::tui::app::{App, Pane};
use ratatui::Frame;
use ratatui::layout::Rect;

/// Draw the mode-controllability table.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    match &app.modal_table {
        None => {
            let msg = app
                .sens
                .as_ref()
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default();
            notice(app, f, area, "5 Controllability", focused, msg);
        }
        Some(t) => render_table(
            app,
            f,
            area,
            focused,
            t,
            View {
                title: "5 Controllability - |W^H B|, condition".into(),
                widths: &[5, 22, 10, 10, 10],
                selected: Some(app.selected(Pane::Controllability)),
            },
        ),
    }
}
