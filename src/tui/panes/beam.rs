//! Beam pane: the pole and zero table (z/p1, the interleaving pattern with its breaks), a
//! pole-zero map on a Canvas (poles ×-marked on the imaginary axis, non-minimum-phase zeros
//! on the real axis at ±s), the mode shape of the selected pole (j/k), and the elements.

use super::chrome::{block, notice};
use super::table_view::{View, render_table};
use crate::tui::app::{App, Pane};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::widgets::canvas::{Canvas, Line as CLine, Points};

/// Draw the beam views.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let b = match &app.beam {
        Some(Ok(b)) => b,
        Some(Err(e)) => {
            notice(app, f, area, "9 Beam", focused, e.to_string());
            return;
        }
        None => {
            let msg = "this scenario is an arm: load a beam scenario (e.g. :load scenarios/girvin_tapb3.toml)";
            notice(app, f, area, "9 Beam", focused, msg);
            return;
        }
    };
    let [top, bottom] =
        Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(area);
    let [tl, tr] =
        Layout::horizontal([Constraint::Percentage(60), Constraint::Percentage(40)]).areas(top);
    let [bl, br] =
        Layout::horizontal([Constraint::Percentage(60), Constraint::Percentage(40)]).areas(bottom);
    let sel = app
        .selected(Pane::Beam)
        .min(b.shapes.len().saturating_sub(1));
    let swaps = if b.pattern.1.is_empty() {
        String::new()
    } else {
        " (breaks marked)".into()
    };
    let words: Vec<String> = b
        .pattern
        .0
        .split(' ')
        .enumerate()
        .map(|(i, w)| {
            if b.pattern.1.contains(&i) {
                format!("!{w}")
            } else {
                w.to_string()
            }
        })
        .collect();
    render_table(
        app,
        f,
        tl,
        focused,
        &b.roots,
        View {
            title: format!("9 Beam - {}{swaps}", words.join(" ")),
            widths: &[3, 8, 8, 7, 8],
            selected: Some(sel),
        },
    );
    let marker = if app.ascii {
        Marker::Dot
    } else {
        Marker::Braille
    };
    let color = |c: Color| if app.color { c } else { Color::Reset };
    // Pole-zero map, upper half plane: poles at (0, ω), zeros at (±s, 0).
    let top_w = b
        .poles
        .iter()
        .chain(&b.zeros)
        .fold(1.0f64, |m, x| m.max(*x))
        * 1.05;
    let poles: Vec<(f64, f64)> = b.poles.iter().map(|w| (0.0, *w)).collect();
    let zeros: Vec<(f64, f64)> = b
        .zeros
        .iter()
        .flat_map(|s| [(*s, 0.0), (-*s, 0.0)])
        .collect();
    let selected: Vec<(f64, f64)> = b
        .poles
        .get(sel)
        .map(|w| vec![(0.0, *w)])
        .unwrap_or_default();
    let map = Canvas::default()
        .block(block(app, "pole-zero map (x poles, o zeros)".into(), false))
        .marker(marker)
        .x_bounds([-top_w, top_w])
        .y_bounds([-0.05 * top_w, top_w])
        .paint(|ctx| {
            ctx.draw(&CLine {
                x1: -top_w,
                y1: 0.0,
                x2: top_w,
                y2: 0.0,
                color: color(Color::DarkGray),
            });
            ctx.draw(&CLine {
                x1: 0.0,
                y1: 0.0,
                x2: 0.0,
                y2: top_w,
                color: color(Color::DarkGray),
            });
            ctx.layer();
            for (x, y) in &poles {
                ctx.print(*x, *y, "x");
            }
            for (x, y) in &zeros {
                ctx.print(*x, *y, "o");
            }
            ctx.draw(&Points {
                coords: &selected,
                color: color(Color::Red),
            });
        });
    f.render_widget(map, tr);
    // Mode shape of the selected pole.
    if let Some((omega, pts)) = b.shapes.get(sel) {
        let ymax = pts.iter().fold(1e-12f64, |m, (_, y)| m.max(y.abs())) * 1.1;
        let shape = Canvas::default()
            .block(block(
                app,
                format!(
                    "mode {} at {} rad/s (j/k)",
                    sel + 1,
                    crate::table::fmt_num(*omega)
                ),
                false,
            ))
            .marker(marker)
            .x_bounds([0.0, b.length])
            .y_bounds([-ymax, ymax])
            .paint(|ctx| {
                ctx.draw(&CLine {
                    x1: 0.0,
                    y1: 0.0,
                    x2: b.length,
                    y2: 0.0,
                    color: color(Color::DarkGray),
                });
                for w in pts.windows(2) {
                    ctx.draw(&CLine {
                        x1: w[0].0,
                        y1: w[0].1,
                        x2: w[1].0,
                        y2: w[1].1,
                        color: color(Color::Cyan),
                    });
                }
            });
        f.render_widget(shape, bl);
    }
    render_table(
        app,
        f,
        br,
        false,
        &b.elements,
        View {
            title: format!("{} elements", b.elements.rows.len()),
            widths: &[3, 6, 6, 7],
            selected: None,
        },
    );
}
