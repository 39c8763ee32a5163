//! Drawing: takes `&App`, computes nothing, lays out the panes for the terminal size.
//! Below 60x16 it says "terminal too small" instead of drawing garbage.

use super::action::hints;
use super::app::{App, Mode, Pane};
use super::panes;
pub use super::panes::chrome::{ASCII_BORDER, app_style, block, fit, notice};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

/// Minimum usable size.
pub const MIN_SIZE: (u16, u16) = (60, 16);

/// Draw the whole screen: the top bar, the panes, the verdict strip, the status area (an
/// error wraps onto up to three lines) and the key hints; with `--ascii`, a last pass
/// leaves only ASCII on the screen.
pub fn render(app: &App, f: &mut Frame) {
    draw(app, f);
    if app.ascii {
        super::ascii::to_ascii(f.buffer_mut());
    }
}

fn draw(app: &App, f: &mut Frame) {
    let area = f.area();
    if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
        let msg = format!(
            "terminal too small ({}x{}): flexarm needs at least {}x{}",
            area.width, area.height, MIN_SIZE.0, MIN_SIZE.1
        );
        f.render_widget(Paragraph::new(msg).wrap(Wrap { trim: true }), area);
        return;
    }
    let width = area.width as usize;
    let verdict = verdict_lines(app, width);
    let status_text = status_lines(app, width);
    let [title, main, strip, status, keys] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(0),
        Constraint::Length(verdict.len() as u16),
        Constraint::Length(status_text.len() as u16),
        Constraint::Length(1),
    ])
    .areas(area);
    render_title(app, f, title);
    if area.width >= 100 && area.height >= 30 {
        // Parameters and two result panes at once.
        let [left, right] =
            Layout::horizontal([Constraint::Percentage(45), Constraint::Percentage(55)])
                .areas(main);
        pane(app, f, Pane::Parameters, left);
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
        pane(app, f, top_pane, top);
        pane(app, f, bottom_pane, bottom);
    } else if area.width >= 100 {
        let [left, right] =
            Layout::horizontal([Constraint::Percentage(50), Constraint::Percentage(50)])
                .areas(main);
        pane(app, f, Pane::Parameters, left);
        let p = if app.focus == Pane::Parameters {
            Pane::Poles
        } else {
            app.focus
        };
        pane(app, f, p, right);
    } else {
        pane(app, f, app.focus, main);
    }
    f.render_widget(Paragraph::new(verdict), strip);
    f.render_widget(Paragraph::new(status_text), status);
    f.render_widget(
        Paragraph::new(fit(&hints(app), area.width as usize))
            .style(app_style(app, Style::new().fg(Color::DarkGray))),
        keys,
    );
    panes::cmdline::render_candidates(app, f, main);
    panes::help::render(app, f, main);
}

/// Draw a pane, and over its top border the note that its result is stale.
fn pane(app: &App, f: &mut Frame, p: Pane, area: Rect) {
    panes::render(p, app, f, area, app.focus == p);
    let Some(note) = &app.stale[p.index()] else {
        // A job's result of the current state says so on its bottom border (left).
        if let Some(from) = &app.made_from[p.index()]
            && area.height >= 2
            && area.width >= 24
        {
            let text = format!(
                " of {}, current ",
                fit(&from.file, (area.width as usize) / 3)
            );
            let r = Rect {
                x: area.x + 1,
                y: area.y + area.height - 1,
                width: (text.chars().count() as u16).min(area.width.saturating_sub(2)),
                height: 1,
            };
            let style = app_style(app, Style::new().fg(Color::DarkGray));
            f.render_widget(Paragraph::new(Span::styled(text, style)), r);
        }
        return;
    };
    let room = (area.width as usize).saturating_sub(6);
    let text = format!(" {} ", fit(note, room.saturating_sub(2)));
    let w = text.chars().count() as u16;
    if room < 8 || area.height == 0 {
        return;
    }
    let r = Rect {
        x: area.x + area.width.saturating_sub(w + 2),
        y: area.y,
        width: w,
        height: 1,
    };
    let style = app_style(
        app,
        Style::new().fg(Color::Yellow).add_modifier(Modifier::BOLD),
    );
    f.render_widget(Paragraph::new(Span::styled(text, style)), r);
}

/// The verdict strip: one line when everything fits, else two (summary, dominant poles);
/// the stability word coloured (green, yellow, red) and UNSTABLE marked `!` without colour.
fn verdict_lines(app: &App, width: usize) -> Vec<Line<'static>> {
    use crate::spectrum::Stability;
    let Some(v) = &app.verdict else {
        let why = app.results_error();
        let text = if why.is_empty() {
            "no verdict yet".to_string()
        } else {
            format!("no verdict: {why}")
        };
        return vec![Line::from(fit(&text, width))];
    };
    let (summary, poles) = v.phrases();
    let (color, bold) = match v.stability() {
        Stability::Stable => (Color::Green, false),
        Stability::Marginal => (Color::Yellow, false),
        Stability::Unstable => (Color::Red, true),
    };
    let mut head = Style::new().fg(color);
    if bold {
        head = head.add_modifier(Modifier::BOLD | Modifier::REVERSED);
    }
    let head = app_style(app, head);
    let sep = " | ";
    let first = summary.first().cloned().unwrap_or_default();
    let rest: Vec<&String> = summary.iter().skip(1).collect();
    let one: String = rest
        .iter()
        .map(|s| format!("{sep}{s}"))
        .chain((!poles.is_empty()).then(|| format!("{sep}dominant {}", poles.join("  "))))
        .collect();
    if first.chars().count() + one.chars().count() <= width {
        return vec![Line::from(vec![Span::styled(first, head), Span::raw(one)])];
    }
    // Two lines: the summary phrases that fit, then the poles that fit.
    let mut line1 = String::new();
    let room = width.saturating_sub(first.chars().count());
    for s in rest {
        let piece = format!("{sep}{s}");
        if line1.chars().count() + piece.chars().count() > room {
            break;
        }
        line1.push_str(&piece);
    }
    let mut line2 = String::from("dominant");
    for p in &poles {
        if line2.chars().count() + 2 + p.chars().count() > width {
            break;
        }
        line2.push_str("  ");
        line2.push_str(p);
    }
    let mut out = vec![Line::from(vec![
        Span::styled(fit(&first, width), head),
        Span::raw(line1),
    ])];
    if !poles.is_empty() {
        out.push(Line::from(line2));
    }
    out
}

/// The status area: the command bar, the question, or the last message; a long message
/// wraps onto up to three lines, and one longer still ends by pointing at the Log.
fn status_lines(app: &App, width: usize) -> Vec<Line<'static>> {
    if let Some(bar) = panes::cmdline::command_line(app, width) {
        // The command bar is one line (its text scrolls to the cursor, it does not wrap).
        return vec![bar];
    }
    let (line, style) = match &app.mode {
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
    let mut lines = wrap(&line, width);
    if lines.len() > 3 {
        lines.truncate(3);
        let tail = " (whole in the Log: 0)";
        let keep = width.saturating_sub(tail.chars().count());
        let last = fit(&lines[2], keep);
        lines[2] = format!("{last}{tail}");
    }
    lines
        .into_iter()
        .map(|l| Line::from(Span::styled(l, style)))
        .collect()
}

pub use super::panes::chrome::wrap;

fn render_title(app: &App, f: &mut Frame, area: Rect) {
    let s = &app.scenario;
    let formulation = match &app.results {
        Ok(a) => crate::analysis::formulation_label(&a.params),
        Err(_) => String::new(),
    };
    let width = area.width as usize;
    // Wide screens name every pane; narrow ones number them and name only the focused one.
    let wide = width >= 150;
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
    let left = format!("flexarm {tabs}{dirty}");
    // What is cut first: the scenario name (down to 12 characters), then the formulation,
    // then the unit system; the tabs and *modified always stay.
    let units = s.units.name();
    let mut pieces = vec![units.to_string()];
    if !formulation.is_empty() {
        pieces.push(formulation);
    }
    let used = left.chars().count();
    let text = loop {
        let info = pieces.join(", ");
        let fixed = used + 3 + info.chars().count() + 3;
        if fixed + s.name.chars().count().min(12) <= width || pieces.len() <= 1 {
            let room = width.saturating_sub(fixed);
            let name = fit(&s.name, room);
            break if name.is_empty() {
                fit(&format!("{left} | {info}"), width.max(used))
            } else {
                format!("{left} | {info} | {name}")
            };
        }
        pieces.pop();
    };
    f.render_widget(
        Paragraph::new(text).style(app_style(app, Style::new().add_modifier(Modifier::BOLD))),
        area,
    );
}

#[cfg(test)]
mod tests {
    use super::wrap;

    /// Wrapping keeps every word (joined back it is the text), no line is wider than the
    /// width, and a word longer than a line is split, not lost.
    #[test]
    fn wrap_keeps_every_word_within_the_width() {
        let text = "error: arm.links[1].youngs_modulus: give either ei + mass_per_length or \
                    youngs_modulus + density + diameters, not both";
        for w in [1, 7, 20, 33, 80, 200] {
            let lines = wrap(text, w);
            assert!(
                lines.iter().all(|l| l.chars().count() <= w),
                "{w}: {lines:?}"
            );
            let joined: String = lines.concat().split_whitespace().collect();
            let want: String = text.split_whitespace().collect();
            assert_eq!(joined, want, "{w}");
        }
        assert_eq!(wrap("", 10), vec![String::new()]);
    }
}
