//! The help overlay: every key and every command ([`help_entries`]), descriptions wrapped
//! to the width, the highlighted line kept in view, its position and the search being
//! typed on the bottom border.

use super::chrome::block;
use crate::tui::action::{HelpEntry, help_entries};
use crate::tui::app::{App, Mode};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph};

/// Width of the key column.
const KEY_W: usize = 18;

pub use super::chrome::wrap;

/// The rows of one entry at `text_w` columns for its description.
fn entry_rows(e: &HelpEntry, text_w: usize, bold: Style) -> Vec<Line<'static>> {
    if e.key.is_empty() {
        return vec![Line::from(Span::styled(e.text.clone(), bold))];
    }
    wrap(&e.text, text_w)
        .into_iter()
        .enumerate()
        .map(|(i, t)| {
            let k = if i == 0 { e.key.as_str() } else { "" };
            let key: String = k.chars().take(KEY_W).collect();
            Line::from(vec![
                Span::styled(format!("{key:<w$} ", w = KEY_W), bold),
                Span::raw(t),
            ])
        })
        .collect()
}

/// Draw the help overlay over `area` when it is open.
pub fn render(app: &App, f: &mut Frame, area: Rect) {
    let Mode::Help { cursor, search, .. } = &app.mode else {
        return;
    };
    let entries = help_entries();
    let n = entries.len();
    let cursor = (*cursor).min(n.saturating_sub(1));
    let w = area.width.min(84);
    let text_w = (w as usize).saturating_sub(KEY_W + 3);
    let bold = Style::new().add_modifier(Modifier::BOLD);
    let mut rows: Vec<Line> = Vec::new();
    let mut cursor_row = 0;
    let mut cursor_rows = 0;
    for (i, e) in entries.iter().enumerate() {
        let mut r = entry_rows(e, text_w, bold);
        if i == cursor {
            cursor_row = rows.len();
            cursor_rows = r.len();
            for l in &mut r {
                *l = l
                    .clone()
                    .style(Style::new().add_modifier(Modifier::REVERSED));
            }
        }
        rows.extend(r);
    }
    let h = area.height.min(rows.len() as u16 + 2);
    let shown = (h as usize).saturating_sub(2);
    // The highlighted entry in the middle of the window, the window inside the text.
    let top = (cursor_row + cursor_rows / 2)
        .saturating_sub(shown / 2)
        .min(rows.len().saturating_sub(shown));
    let lines: Vec<Line> = rows.into_iter().skip(top).take(shown).collect();
    let r = Rect {
        x: area.x + (area.width.saturating_sub(w)) / 2,
        y: area.y + (area.height.saturating_sub(h)) / 2,
        width: w,
        height: h,
    };
    let position = format!(" {}/{n} ", cursor + 1);
    let bottom = match search {
        Some(s) => {
            let (text, col) = s.visible((w as usize).saturating_sub(position.len() + 6));
            let mut v = vec![Span::raw(" /")];
            v.extend(super::cmdline::with_cursor(
                &text,
                col,
                Style::new().add_modifier(Modifier::REVERSED),
            ));
            v.push(Span::raw(" "));
            Line::from(v)
        }
        None => Line::from(" j/k g/G scroll  / search  n/N next/prev "),
    };
    let b = block(app, "Help (Esc closes)".into(), true)
        .title_bottom(bottom)
        .title_bottom(Line::from(position).right_aligned());
    f.render_widget(Clear, r);
    f.render_widget(Paragraph::new(lines).block(b), r);
}
