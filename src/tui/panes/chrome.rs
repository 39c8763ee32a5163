//! The frame every pane shares: bordered blocks in the app's glyph set, the "nothing to
//! show" notice, NO_COLOR styles, text fitted to a width. Below the panes and the view
//! (which both use it), so drawing has no import circle.

use crate::tui::app::App;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::border;
use ratatui::text::Line;
use ratatui::widgets::{Block, Paragraph, Wrap};

/// ASCII border glyphs for `--ascii`.
pub const ASCII_BORDER: border::Set = border::Set {
    top_left: "+",
    top_right: "+",
    bottom_left: "+",
    bottom_right: "+",
    vertical_left: "|",
    vertical_right: "|",
    horizontal_top: "-",
    horizontal_bottom: "-",
};

/// A bordered block in the app's glyph set, highlighted when focused.
pub fn block<'a>(app: &App, title: String, focused: bool) -> Block<'a> {
    let mut b = Block::bordered().title(Line::from(format!(" {title} ")));
    if app.ascii {
        b = b.border_set(ASCII_BORDER);
    }
    if focused {
        b = b.border_style(app_style(
            app,
            Style::new().fg(Color::Cyan).add_modifier(Modifier::BOLD),
        ));
    }
    b
}

/// A pane that has nothing to show yet: its title and a wrapped message saying why or what
/// to do.
pub fn notice(
    app: &App,
    f: &mut Frame,
    area: Rect,
    title: &str,
    focused: bool,
    msg: impl Into<String>,
) {
    let p = Paragraph::new(msg.into()).wrap(Wrap { trim: true });
    f.render_widget(p.block(block(app, title.to_string(), focused)), area);
}

/// The style, or plain text when NO_COLOR is set (bold and reverse stay).
pub fn app_style(app: &App, s: Style) -> Style {
    if app.color {
        s
    } else {
        Style::new().add_modifier(s.add_modifier)
    }
}

/// Shorten text to `width` characters at a word boundary, marking the cut with "..".
pub fn fit(text: &str, width: usize) -> String {
    if text.chars().count() <= width {
        return text.to_string();
    }
    if width < 3 {
        return String::new();
    }
    let mut out = String::new();
    for word in text.split(' ') {
        let extra = if out.is_empty() { 0 } else { 1 };
        if out.chars().count() + extra + word.chars().count() + 2 > width {
            break;
        }
        if extra == 1 {
            out.push(' ');
        }
        out.push_str(word);
    }
    if out.is_empty() {
        out = text.chars().take(width - 2).collect();
    }
    out.push_str("..");
    out
}

/// `text` in lines of at most `width` characters, broken at spaces where it can be
/// (a word longer than the width is cut into pieces; a newline starts a new line); never
/// empty. The one word wrap of the workbench: status area, help, Log.
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(1);
    let mut lines = Vec::new();
    for para in text.split('\n') {
        let mut line = String::new();
        let mut len = 0;
        for word in para.split(' ') {
            let mut word: Vec<char> = word.chars().collect();
            // Pieces of a word that does not fit on a line of its own.
            while word.len() > width {
                if len > 0 {
                    lines.push(std::mem::take(&mut line));
                    len = 0;
                }
                let rest = word.split_off(width);
                lines.push(word.into_iter().collect());
                word = rest;
            }
            let wl = word.len();
            if len > 0 && len + 1 + wl > width {
                lines.push(std::mem::take(&mut line));
                len = 0;
            }
            if len > 0 {
                line.push(' ');
                len += 1;
            }
            line.extend(word);
            len += wl;
        }
        lines.push(line);
    }
    lines
}
