//! Poles pane: the open- or closed-loop pole table (index, Re, Im, |λ|, ζ), dominant
//! poles marked with *, the formulation in the title.

use super::chrome::{app_style, block, notice};
use crate::tui::app::App;
use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::widgets::{Cell, Row, Table, TableState};

/// Draw the pole table, or why there is none.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(t) = app.pole_table() else {
        let msg = app.results_error();
        notice(app, f, area, "2 Poles", focused, msg);
        return;
    };
    let widths = [
        Constraint::Length(5),
        Constraint::Length(12),
        Constraint::Length(12),
        Constraint::Length(12),
        Constraint::Length(9),
        Constraint::Length(3),
    ];
    let header = Row::new(vec!["#", "Re", "Im", "|lambda|", "zeta", "dom"])
        .style(Style::new().add_modifier(Modifier::BOLD));
    let rows: Vec<Row> = t
        .rows
        .iter()
        .map(|r| {
            let cells: Vec<Cell> = r
                .iter()
                .enumerate()
                .map(|(j, c)| {
                    let s = c.display();
                    let s = if j == 4 && s != "-" {
                        s.chars().take(8).collect()
                    } else {
                        s
                    };
                    Cell::from(format!(
                        "{s:>w$}",
                        w = if j == 0 {
                            4
                        } else if j == 5 {
                            2
                        } else {
                            11
                        }
                    ))
                })
                .collect();
            Row::new(cells)
        })
        .collect();
    let formulation = match &app.results {
        Ok(a) => crate::analysis::formulation_label(&a.params),
        Err(_) => String::new(),
    };
    let title = format!("2 Poles - {} loop, {formulation}", app.show_loop.name());
    let table = Table::new(rows, widths)
        .header(header)
        .block(block(app, title, focused))
        .row_highlight_style(app_style(
            app,
            Style::new().add_modifier(Modifier::REVERSED),
        ));
    let mut state = TableState::default();
    if focused {
        state.select(Some(app.selected(crate::tui::app::Pane::Poles)));
    }
    f.render_stateful_widget(table, area, &mut state);
}
