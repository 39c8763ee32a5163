//! Drawing: takes `&App`, computes nothing, lays out the panes for the terminal size.
//! Below 60x16 it says "terminal too small" instead of drawing garbage.

use super::action::{KEYS, hints};
use super::app::{App, Mode, Pane};
use super::panes;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::border;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};

/// Minimum usable size.
pub const MIN_SIZE: (u16, u16) = (60, 16);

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

/// Draw the whole screen.
pub fn render(app: &App, f: &mut Frame) {
    let area = f.area();
    if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
        let msg = format!(
            "terminal too small ({}x{}): flexarm needs at least {}x{}",
            area.width, area.height, MIN_SIZE.0, MIN_SIZE.1
        );
        f.render_widget(Paragraph::new(msg).wrap(Wrap { trim: true }), area);
        return;
    }
    let [title, main, status, keys] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(0),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(area);
    render_title(app, f, title);
    if area.width >= 110 && area.height >= 30 {
        // Parameters and two result panes at once.
        let [left, right] =
            Layout::horizontal([Constraint::Percentage(45), Constraint::Percentage(55)])
                .areas(main);
        panes::render(
            Pane::Parameters,
            app,
            f,
            left,
            app.focus == Pane::Parameters,
        );
        let (top_pane, bottom_pane) = match app.focus {
            Pane::Parameters => (Pane::Poles, app.secondary),
            p => (
                p,
                if app.secondary == p {
                    Pane::Poles
                } else {
                    app.secondary
                },
            ),
        };
        let bottom_pane = if bottom_pane == top_pane || bottom_pane == Pane::Parameters {
            if top_pane == Pane::Poles {
                Pane::Gains
            } else {
                Pane::Poles
            }
        } else {
            bottom_pane
        };
        let [top, bottom] =
            Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(right);
        panes::render(top_pane, app, f, top, app.focus == top_pane);
        panes::render(bottom_pane, app, f, bottom, false);
    } else if area.width >= 110 {
        let [left, right] =
            Layout::horizontal([Constraint::Percentage(50), Constraint::Percentage(50)])
                .areas(main);
        panes::render(
            Pane::Parameters,
            app,
            f,
            left,
            app.focus == Pane::Parameters,
        );
        let p = if app.focus == Pane::Parameters {
            Pane::Poles
        } else {
            app.focus
        };
        panes::render(p, app, f, right, app.focus == p);
    } else {
        panes::render(app.focus, app, f, main, true);
    }
    let (line, style) = match &app.mode {
        Mode::Command { buffer } => (format!(":{buffer}_"), Style::new()),
        _ if app.status.starts_with("refused") || app.status.starts_with("error") => (
            app.status.clone(),
            app_style(app, Style::new().fg(Color::Red)),
        ),
        _ => (app.status.clone(), Style::new()),
    };
    f.render_widget(
        Paragraph::new(Span::styled(fit(&line, area.width as usize), style)),
        status,
    );
    f.render_widget(
        Paragraph::new(fit(&hints(app), area.width as usize))
            .style(app_style(app, Style::new().fg(Color::DarkGray))),
        keys,
    );
    if app.mode == Mode::Help {
        render_help(app, f, main);
    }
}

fn render_title(app: &App, f: &mut Frame, area: Rect) {
    let s = &app.scenario;
    let formulation = match &app.results {
        Ok(a) => crate::analysis::formulation_label(&a.params),
        Err(_) => String::new(),
    };
    // Wide screens name every pane; narrow ones number them and name only the focused one.
    let wide = area.width >= 150;
    let tabs: String = Pane::ALL
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let n = (i + 1) % 10;
            if *p == app.focus {
                format!("[{n} {}]", p.title())
            } else if wide {
                format!(" {n} {} ", p.title())
            } else {
                format!(" {n}")
            }
        })
        .collect();
    let dirty = if app.dirty() { " *modified" } else { "" };
    let left = format!("flexarm {tabs}");
    let kind = if formulation.is_empty() {
        String::new()
    } else {
        format!(", {formulation}")
    };
    let right = format!("{}{kind}{dirty} | {}", s.units.name(), s.name);
    let room = (area.width as usize).saturating_sub(left.chars().count() + 3);
    let text = format!("{left} | {}", fit(&right, room));
    f.render_widget(
        Paragraph::new(text).style(app_style(app, Style::new().add_modifier(Modifier::BOLD))),
        area,
    );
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

fn render_help(app: &App, f: &mut Frame, area: Rect) {
    let w = area.width.min(84);
    let h = area
        .height
        .min((KEYS.len() + super::command::COMMANDS.len()) as u16 + 5);
    let r = Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    };
    let text_w = (w as usize).saturating_sub(20);
    let bold = Style::new().add_modifier(Modifier::BOLD);
    let mut lines: Vec<Line> = KEYS
        .iter()
        .map(|(k, d)| {
            Line::from(vec![
                Span::styled(format!("{k:<17} "), bold),
                Span::raw(fit(d, text_w)),
            ])
        })
        .collect();
    lines.push(Line::from(""));
    lines.push(Line::from(Span::styled(
        "commands after : (Tab completes)",
        bold,
    )));
    for (c, d) in super::command::COMMANDS {
        lines.push(Line::from(vec![
            Span::styled(format!(":{c:<16} "), bold),
            Span::raw(fit(d, text_w)),
        ]));
    }
    f.render_widget(Clear, r);
    f.render_widget(
        Paragraph::new(lines).block(block(app, "Help (Esc closes)".into(), true)),
        r,
    );
}
