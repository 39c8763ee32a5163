//! A shared way to draw a [`crate::table::Table`] in a pane: headers with units, numbers
//! right-aligned in fixed-width columns, the selected row highlighted.

use super::chrome::{app_style, block, fit};
use crate::table::Table;
use crate::tui::app::App;
use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::widgets::{Cell, Paragraph, Row, TableState, Wrap};

/// How to show a table: title, column widths in characters, selected row.
pub struct View<'a> {
    /// Pane title.
    pub title: String,
    /// Width of each column.
    pub widths: &'a [u16],
    /// Highlighted row.
    pub selected: Option<usize>,
}

/// Draw `t` as `view` says.
pub fn render_table(app: &App, f: &mut Frame, area: Rect, focused: bool, t: &Table, view: View) {
    let View {
        title,
        widths,
        selected,
    } = view;
    // The output guard: a table with NaN or inf shows why instead of the numbers.
    if let Err(e) = t.check_finite() {
        f.render_widget(
            Paragraph::new(e.to_string())
                .wrap(Wrap { trim: true })
                .block(block(app, title, focused)),
            area,
        );
        return;
    }
    let header = Row::new(
        t.columns
            .iter()
            .zip(widths)
            .map(|(c, w)| {
                Cell::from(format!(
                    "{:>w$}",
                    fit(&c.name, *w as usize),
                    w = *w as usize
                ))
            })
            .collect::<Vec<_>>(),
    )
    .style(Style::new().add_modifier(Modifier::BOLD));
    let rows: Vec<Row> = t
        .rows
        .iter()
        .map(|r| {
            Row::new(
                r.iter()
                    .zip(widths)
                    .map(|(c, w)| {
                        let s = fit(&c.display(), *w as usize);
                        Cell::from(format!("{s:>w$}", w = *w as usize))
                    })
                    .collect::<Vec<_>>(),
            )
        })
        .collect();
    let cons: Vec<Constraint> = widths.iter().map(|w| Constraint::Length(*w)).collect();
    let table = ratatui::widgets::Table::new(rows, cons)
        .header(header)
        .block(block(app, title, focused))
        .row_highlight_style(app_style(
            app,
            Style::new().add_modifier(Modifier::REVERSED),
        ));
    let mut state = TableState::default();
    if focused {
        state.select(selected);
    }
    f.render_stateful_widget(table, area, &mut state);
}
