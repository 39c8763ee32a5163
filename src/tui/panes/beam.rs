//! Beam pane: the pole and zero table (z/p1, the interleaving pattern with its breaks), a
//! pole-zero map on a Canvas with ticks in rad/s (poles ×-marked on the imaginary axis,
//! non-minimum-phase zeros on the real axis at ±s), the mode
//! shape of the selected pole (j/k), and the elements.

use super::axes::{Pen, draw_axes, left_margin, max_ticks};
use super::chrome::{block, notice};
use super::table_view::{View, render_table};
use crate::plot_axes::nice_ticks;
use crate::tui::app::{App, Pane};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Color;
use ratatui::widgets::canvas::Canvas;

/// Draw the beam views.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let b = match &app.beam {
        Some(Ok(b)) => b,
        Some(Err(e)) => {
            notice(app, f, area, "9 Beam", focused, e.to_string());
            return;
        }
        None => {
            let msg = "this scenario is an arm: load a beam scenario (e.g. :load girvin_tapb3)";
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
    let marker = super::axes::marker(app);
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
    let unit = crate::units::Dim::Frequency.symbol(app.scenario.units);
    let map_block = block(
        app,
        format!("pole-zero map [{unit}] (x poles, o zeros)"),
        false,
    );
    let map_area = map_block.inner(tr);
    f.render_widget(map_block, tr);
    if map_area.width >= 12 && map_area.height >= 5 {
        let rows = map_area.height.saturating_sub(2);
        let yt = nice_ticks(-0.05 * top_w, top_w, max_ticks(rows, 3));
        let cols = map_area.width.saturating_sub(left_margin(&yt));
        let xt = nice_ticks(-top_w, top_w, max_ticks(cols, 8));
        let data = draw_axes(app, f, map_area, &xt, &yt, "Re");
        let (xb, yb) = ([xt.lo, xt.hi], [yt.lo, yt.hi]);
        let pen = Pen::new(app, data, xb, yb);
        let map = Canvas::default()
            .marker(marker)
            .x_bounds(xb)
            .y_bounds(yb)
            .paint(|ctx| {
                pen.line(ctx, (xb[0], 0.0), (xb[1], 0.0), Color::DarkGray, "-");
                pen.line(ctx, (0.0, 0.0), (0.0, yb[1]), Color::DarkGray, "|");
                ctx.layer();
                for p in &poles {
                    pen.mark(ctx, *p, Color::Reset, "x");
                }
                for p in &zeros {
                    pen.mark(ctx, *p, Color::Reset, "o");
                }
                for p in &selected {
                    pen.mark(ctx, *p, Color::Red, "X");
                }
            });
        if data.width >= 2 && data.height >= 2 {
            f.render_widget(map, data);
        }
    }
    // Mode shape of the selected pole.
    if let Some((omega, pts)) = b.shapes.get(sel) {
        let ymax = pts.iter().fold(1e-12f64, |m, (_, y)| m.max(y.abs())) * 1.1;
        let shape_block = block(
            app,
            format!(
                "mode {} at {} rad/s (j/k)",
                sel + 1,
                crate::table::fmt_num(*omega)
            ),
            false,
        );
        let (xb, yb) = ([0.0, b.length], [-ymax, ymax]);
        let pen = Pen::new(app, shape_block.inner(bl), xb, yb);
        let shape = Canvas::default()
            .block(shape_block)
            .marker(marker)
            .x_bounds(xb)
            .y_bounds(yb)
            .paint(|ctx| {
                pen.line(ctx, (0.0, 0.0), (b.length, 0.0), Color::DarkGray, "-");
                for w in pts.windows(2) {
                    pen.line(ctx, w[0], w[1], Color::Cyan, "*");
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
