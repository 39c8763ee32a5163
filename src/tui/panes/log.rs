//! Log pane: every action with its result or error, newest last. Long entries wrap (the
//! row grows, nothing is cut); the title counts the rows; Enter shows the selected entry
//! whole over the pane (Esc closes). Errors are red, notes (a cancel, a dropped result)
//! yellow; without colour errors keep their `error:` prefix.

use super::chrome::{app_style, block};
use crate::tui::app::{App, LogEntry, Pane};
use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::Text;
use ratatui::widgets::{Cell, Clear, Paragraph, Row, Table, TableState, Wrap};

/// Draw the log (and, when open, its selected entry whole).
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let n = app.log.len();
    let sel = app.selected(Pane::Log).min(n.saturating_sub(1));
    let title = if n == 0 {
        "0 Log".to_string()
    } else {
        format!("0 Log {}/{n}", sel + 1)
    };
    if focused
        && app.log_open
        && let Some(e) = app.log.get(sel)
    {
        open_entry(app, f, area, e, &format!("{title} (Esc closes)"));
        return;
    }
    let inner_w = area.width.saturating_sub(2) as usize;
    let action_w = (inner_w / 2).saturating_sub(6).max(1);
    let result_w = inner_w.saturating_sub(action_w + 4 + 2).max(1);
    // A row never grows past the pane (Enter shows the rest).
    let max_h = area.height.saturating_sub(3).max(1) as usize;
    let rows: Vec<Row> = app
        .log
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let (text, style) = result_text(app, e);
            let action = wrap(&e.action, action_w);
            let result = wrap(&text, result_w);
            let h = action.len().max(result.len()).clamp(1, max_h);
            Row::new(vec![
                Cell::from(format!("{:>3}", i + 1)),
                Cell::from(Text::from(action.join("\n"))),
                Cell::from(Text::from(result.join("\n"))).style(style),
            ])
            .height(h as u16)
        })
        .collect();
    let table = Table::new(
        rows,
        [
            Constraint::Length(4),
            Constraint::Length(action_w as u16),
            Constraint::Min(1),
        ],
    )
    .header(
        Row::new(vec!["  #", "action", "result"]).style(Style::new().add_modifier(Modifier::BOLD)),
    )
    .block(block(app, title, focused))
    .row_highlight_style(app_style(
        app,
        Style::new().add_modifier(Modifier::REVERSED),
    ));
    let mut state = TableState::default();
    state.select(Some(sel));
    f.render_stateful_widget(table, area, &mut state);
}

/// An entry's result as shown, with its style: errors `error: ...` in red, notes (a
/// cancelled job, a dropped result) in yellow.
fn result_text(app: &App, e: &LogEntry) -> (String, Style) {
    match &e.result {
        Ok(m) if is_note(m) => (m.clone(), app_style(app, Style::new().fg(Color::Yellow))),
        Ok(m) => (m.clone(), Style::new()),
        Err(m) => (
            format!("error: {m}"),
            app_style(app, Style::new().fg(Color::Red)),
        ),
    }
}

/// A note rather than a result: a cancelled job, a dropped result, a design warning.
fn is_note(m: &str) -> bool {
    m.contains(" cancelled after ") || m.contains(" dropped: ") || m.contains("; warning: ")
}

/// The selected entry whole, wrapped over the pane.
fn open_entry(app: &App, f: &mut Frame, area: Rect, e: &LogEntry, title: &str) {
    let (text, style) = result_text(app, e);
    let mut t = Text::from(format!("action: {}", e.action));
    t.push_line("");
    t.push_line(ratatui::text::Line::styled(text, style));
    f.render_widget(Clear, area);
    f.render_widget(
        Paragraph::new(t)
            .wrap(Wrap { trim: false })
            .block(block(app, title.to_string(), true)),
        area,
    );
}

pub use super::chrome::wrap;
