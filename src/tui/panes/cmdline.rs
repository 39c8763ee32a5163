//! The command bar with its cursor (or Ctrl-R's history search), the candidate list Tab
//! opens above it, and the value editor's cell: the line scrolled so the cursor is always
//! visible ([`LineEdit::visible`]).

use super::chrome::block;
use crate::tui::app::{App, Mode};
use crate::tui::command::complete::shown;
use crate::tui::line_edit::LineEdit;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph};

/// Rows of candidates shown at most (more are paged).
const MAX_ROWS: usize = 8;

/// `text` with the character at column `col` (a space past the end) drawn in `cursor`.
pub fn with_cursor(text: &str, col: usize, cursor: Style) -> Vec<Span<'static>> {
    let before: String = text.chars().take(col).collect();
    let at: String = text.chars().nth(col).map_or(" ".into(), String::from);
    let after: String = text.chars().skip(col + 1).collect();
    vec![
        Span::raw(before),
        Span::styled(at, cursor),
        Span::raw(after),
    ]
}

/// The value editor's cell `width` columns wide: the part of the line around the cursor,
/// the cursor underlined and bold (the row itself is drawn reversed).
pub fn edit_cell(line: &LineEdit, width: usize) -> Line<'static> {
    let (text, col) = line.visible(width);
    let cursor = Style::new().add_modifier(Modifier::UNDERLINED | Modifier::BOLD);
    Line::from(with_cursor(&text, col, cursor))
}

/// The command bar's line `width` columns wide (`:` and the text around the cursor, or the
/// history search), when the command bar is open.
pub fn command_line(app: &App, width: usize) -> Option<Line<'static>> {
    let Mode::Command { line, search, .. } = &app.mode else {
        return None;
    };
    let cursor = Style::new().add_modifier(Modifier::REVERSED);
    let spans = match search {
        Some(s) => {
            let found = s.found.and_then(|i| app.history.get(i));
            let prompt = match found {
                Some(_) => format!("(history search) '{}': ", s.query),
                None if s.query.is_empty() => "(history search) '': ".to_string(),
                None => format!("(failed history search) '{}': ", s.query),
            };
            let text = format!("{prompt}{}", found.map_or("", String::as_str));
            // The cursor sits after the query, as bash's does; the line is cut to fit.
            let col = prompt.chars().count().saturating_sub(3);
            let fitted: String = text.chars().take(width).collect();
            with_cursor(&fitted, col.min(width.saturating_sub(1)), cursor)
        }
        None => {
            let (text, col) = line.visible(width.saturating_sub(1));
            let mut v = vec![Span::raw(":")];
            v.extend(with_cursor(&text, col, cursor));
            v
        }
    };
    Some(Line::from(spans))
}

/// When Tab listed candidates, draw their list above the command bar (at the bottom of
/// `main`, in columns, the one in the line reversed).
pub fn render_candidates(app: &App, f: &mut Frame, main: Rect) {
    let Mode::Command {
        candidates: Some(c),
        ..
    } = &app.mode
    else {
        return;
    };
    let n = c.items.len();
    let inner_w = (main.width as usize).saturating_sub(2);
    let max_rows = MAX_ROWS.min((main.height as usize).saturating_sub(2));
    if n == 0 || inner_w == 0 || max_rows == 0 {
        return;
    }
    let longest = c
        .items
        .iter()
        .map(|i| shown(i).chars().count())
        .max()
        .unwrap_or(1);
    let cell_w = (longest + 2).min(inner_w);
    let cols = (inner_w / cell_w).max(1);
    let rows = n.div_ceil(cols).min(max_rows);
    let page = rows * cols;
    let sel = c.selected.unwrap_or(0);
    let first = (sel / page) * page;
    let pages = n.div_ceil(page);
    let mut lines: Vec<Line> = Vec::with_capacity(rows);
    for r in 0..rows {
        let mut spans = Vec::with_capacity(cols);
        for col in 0..cols {
            let k = first + col * rows + r;
            let Some(item) = c.items.get(k) else { break };
            let text: String = shown(item).chars().take(cell_w.saturating_sub(1)).collect();
            let cell = format!("{text:<w$}", w = cell_w);
            spans.push(if c.selected == Some(k) {
                Span::styled(cell, Style::new().add_modifier(Modifier::REVERSED))
            } else {
                Span::raw(cell)
            });
        }
        lines.push(Line::from(spans));
    }
    let height = (rows + 2) as u16;
    let area = Rect {
        x: main.x,
        y: main.bottom().saturating_sub(height),
        width: main.width,
        height,
    };
    let title = match c.selected {
        Some(i) => format!("{}/{n} candidates (Tab next, Shift-Tab previous)", i + 1),
        None => format!("{n} candidates (Tab cycles)"),
    };
    let mut b = block(app, title, true);
    if pages > 1 {
        b = b.title_bottom(Line::from(format!(" page {}/{pages} ", first / page + 1)));
    }
    f.render_widget(Clear, area);
    f.render_widget(Paragraph::new(lines).block(b), area);
}
