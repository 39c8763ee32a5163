//! A shared way to draw a [`crate::table::Table`] in a pane: columns sized to their content
//! and the pane ([`super::table_layout`]), headers with units, numbers right-aligned and
//! never cut, the selected row highlighted, right-half-plane rows red and marked `!`, a row
//! counter (`12/40`) in the bottom border. Only the visible rows are built each frame.

use super::chrome::{app_style, block};
use super::table_layout::{Col, Widths, cell_text, default_cols, layout, parse_complex, sample};
use crate::table::{Cell, Table};
use crate::tui::app::App;
use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Row, TableState, Wrap};

/// Characters between columns.
const SPACING: usize = 1;

/// A test on a table row's cells (e.g. whether its pole is unstable).
pub type RowTest = dyn Fn(&[Cell]) -> bool;

/// How to show a table with its own columns ([`default_cols`]): title and selected row.
/// Columns are sized to their content and the pane; `widths` is kept for callers that
/// still pass one and is not used. Pole columns (`re`, `max_re`) mark unstable rows.
pub struct View<'a> {
    /// Pane title.
    pub title: String,
    /// Not used (columns size to their content).
    pub widths: &'a [u16],
    /// Highlighted row.
    pub selected: Option<usize>,
}

/// Draw `t` with its own columns as `view` says ([`render_spec`] with [`default_cols`]).
pub fn render_table(app: &App, f: &mut Frame, area: Rect, focused: bool, t: &Table, view: View) {
    let pole = t.column("max_re").or_else(|| t.column("re"));
    let unstable = move |r: &[Cell]| pole.is_some_and(|j| re_positive(r.get(j)));
    let spec = Spec {
        selected: view.selected,
        unstable: pole.map(|_| &unstable as &RowTest),
        ..Spec::new(view.title, default_cols(t))
    };
    render_spec(app, f, area, focused, t, spec);
}

/// How to show a table: title, columns, selected row, which rows are unstable.
pub struct Spec<'a> {
    /// Pane title.
    pub title: String,
    /// The columns shown, in order ([`default_cols`] for all).
    pub cols: Vec<Col>,
    /// Selected row (highlighted when the pane is focused; the rows scroll to it).
    pub selected: Option<usize>,
    /// Whether a row is unstable (a pole with Re > 0): drawn red and marked `!`.
    pub unstable: Option<&'a RowTest>,
    /// A cell drawn instead of the table's: (row, shown column, what to draw), e.g. the
    /// in-place editor of the Parameters pane.
    pub edit: Option<(usize, usize, Line<'static>)>,
    /// The title red (when colour is allowed): it names an unstable pole.
    pub alarm: bool,
}

impl<'a> Spec<'a> {
    /// A view of the columns `cols` under `title`, nothing selected or marked.
    pub fn new(title: impl Into<String>, cols: Vec<Col>) -> Spec<'a> {
        Spec {
            title: title.into(),
            cols,
            selected: None,
            unstable: None,
            edit: None,
            alarm: false,
        }
    }
}

/// A cell holding a number or a complex number with a positive real part.
pub fn re_positive(cell: Option<&Cell>) -> bool {
    match cell {
        Some(Cell::Num(x)) => *x > 0.0,
        Some(Cell::Text(s)) => parse_complex(s).is_some_and(|(re, _)| re > 0.0),
        _ => false,
    }
}

/// The first visible row of a window of `height` rows that shows row `sel` (the rows
/// scroll only when the selection would leave the window at the bottom).
pub fn first_visible(sel: usize, height: usize) -> usize {
    if height == 0 {
        sel
    } else {
        (sel + 1).saturating_sub(height)
    }
}

/// Draw `t` as `spec` says.
pub fn render_spec(app: &App, f: &mut Frame, area: Rect, focused: bool, t: &Table, spec: Spec) {
    let Spec {
        title,
        cols,
        selected,
        unstable,
        edit,
        alarm,
    } = spec;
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
    let n = t.rows.len();
    let height = usize::from(area.height).saturating_sub(3);
    let sel = selected.unwrap_or(0).min(n.saturating_sub(1));
    let first = first_visible(sel, height);
    let visible = first..(first + height).min(n);
    let is_unstable = |r: &[Cell]| unstable.is_some_and(|u| u(r));
    let gutter = unstable.is_some() && t.rows.iter().any(|r| is_unstable(r));
    let inner = usize::from(area.width).saturating_sub(2);
    let avail = inner.saturating_sub(if gutter { 1 + SPACING } else { 0 });
    let Widths {
        widths,
        decimals,
        dropped,
    } = layout(t, &cols, &sample(n, visible.clone()), avail, SPACING);
    let pad = |s: String, w: usize, right: bool| {
        if right {
            format!("{s:>w$}")
        } else {
            format!("{s:<w$}")
        }
    };
    let mut header: Vec<ratatui::widgets::Cell> = Vec::new();
    if gutter {
        header.push(" ".into());
    }
    for (c, &w) in cols.iter().zip(&widths) {
        let label = if c.label.chars().count() <= w {
            c.label.clone()
        } else {
            c.short.chars().take(w).collect()
        };
        header.push(pad(label, w, c.kind.right()).into());
    }
    let red = app_style(app, Style::new().fg(Color::Red));
    let rows: Vec<Row> = visible
        .clone()
        .map(|i| {
            let r = &t.rows[i];
            let bad = is_unstable(r);
            let mut cells: Vec<ratatui::widgets::Cell> = Vec::with_capacity(widths.len() + 1);
            if gutter {
                cells.push(if bad { "!" } else { " " }.into());
            }
            for (k, ((c, &w), d)) in cols.iter().zip(&widths).zip(&decimals).enumerate() {
                match &edit {
                    Some((er, ec, line)) if *er == i && *ec == k => {
                        cells.push(line.clone().into());
                    }
                    _ => {
                        let text = r
                            .get(c.src)
                            .map(|cell| cell_text(cell, c.kind, *d, w, app.ascii))
                            .unwrap_or_default();
                        cells.push(pad(text, w, c.kind.right()).into());
                    }
                }
            }
            let row = Row::new(cells);
            if bad { row.style(red) } else { row }
        })
        .collect();
    let mut cons: Vec<Constraint> = Vec::with_capacity(widths.len() + 1);
    if gutter {
        cons.push(Constraint::Length(1));
    }
    cons.extend(widths.iter().map(|&w| Constraint::Length(w as u16)));
    let mut counter = match selected {
        Some(_) if n > 0 => format!(" {}/{n} ", sel + 1),
        _ => format!(" {n} row{} ", if n == 1 { "" } else { "s" }),
    };
    if dropped > 0 {
        counter = format!(
            " +{dropped} col{} |{counter}",
            if dropped == 1 { "" } else { "s" }
        );
    }
    let mut frame = block(app, title, focused).title_bottom(Line::from(counter).right_aligned());
    if alarm {
        frame = frame.title_style(red);
    }
    let table = ratatui::widgets::Table::new(rows, cons)
        .header(Row::new(header).style(Style::new().add_modifier(Modifier::BOLD)))
        .column_spacing(SPACING as u16)
        .block(frame)
        .row_highlight_style(app_style(
            app,
            Style::new().add_modifier(Modifier::REVERSED),
        ));
    let mut state = TableState::default();
    if focused && selected.is_some() && n > 0 {
        state.select(Some(sel.saturating_sub(first)));
    }
    f.render_stateful_widget(table, area, &mut state);
}
