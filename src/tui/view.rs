//! Drawing: takes `&App`, computes nothing, lays out the panes for the terminal size.
//! Below 60x16 it says "terminal too small" instead of drawing garbage.

use super::action::hints;
use super::app::{App, Mode, Pane};
use super::panes;
pub use super::panes::chrome::{ASCII_BORDER, app_style, block, fit, notice};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::Span;
use ratatui::widgets::{Paragraph, Wrap};

/// Minimum usable size.
pub const MIN_SIZE: (u16, u16) = (60, 16);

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
        // The command bar draws itself, with its cursor ([`panes::cmdline::render`]).
        Mode::Command { .. } => (String::new(), Style::new()),
        // The unsaved-changes question stands out until it is answered.
        Mode::Confirm { .. } => (
            app.status.clone(),
            app_style(
                app,
                Style::new().fg(Color::Yellow).add_modifier(Modifier::BOLD),
            ),
        ),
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
    panes::cmdline::render(app, f, status, main);
    panes::help::render(app, f, main);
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
