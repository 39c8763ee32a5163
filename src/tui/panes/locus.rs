//! Root-locus pane: the dominant poles of the last `:sweep` (Re across, Im up, ticks with
//! the frequency unit), a damping / frequency grid (ζ rays at 0.1 0.2 0.5 0.7, ω arcs at
//! the Im axis's tick radii), the selected value's poles `x` and the scenario's current
//! design `o` when its value is inside the sweep; right-half-plane poles red and `!`. The
//! plot draws the view's per-cell deduplicated points, and the table below shows only the
//! rows in view: a 10⁵-point sweep redraws as fast as a small one.

use super::axes::{Pen, draw_axes, left_margin, marker, max_ticks, short};
use super::chrome::{block, notice};
use super::table_view::{View, render_table};
use crate::plot_axes::nice_ticks;
use crate::table::Table;
use crate::tui::app::{App, Pane};
use crate::units::Dim;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Color;
use ratatui::widgets::canvas::Canvas;

/// Damping ratios of the grid's rays.
const ZETAS: [f64; 4] = [0.1, 0.2, 0.5, 0.7];

/// Draw the locus plot and table.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(locus) = &app.locus else {
        let msg = "no root locus yet: run e.g. :sweep control.omega 1 8 50 (any scenario key; try :load fig5_1 first)";
        notice(app, f, area, "6 Root locus", focused, msg);
        return;
    };
    let (key, points) = (&locus.key, &locus.points);
    let [plot, table] =
        Layout::vertical([Constraint::Percentage(55), Constraint::Percentage(45)]).areas(area);
    let sel = app
        .selected(Pane::RootLocus)
        .min(points.len().saturating_sub(1));
    let Some(point) = points.get(sel) else {
        notice(
            app,
            f,
            area,
            "6 Root locus",
            focused,
            "the sweep has no points",
        );
        return;
    };
    let selected: Vec<(f64, f64)> = point.poles.iter().map(|q| (q.re, q.im)).collect();
    // The scenario's current design, when the swept key's value is inside the sweep.
    let (vmin, vmax) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |m, p| {
            (m.0.min(p.value), m.1.max(p.value))
        });
    let current = app
        .fields
        .iter()
        .find(|fl| &fl.key == key)
        .and_then(|fl| scalar(&fl.value))
        .filter(|x| *x >= vmin && *x <= vmax);
    let design: Vec<(f64, f64)> = match (&app.results, current) {
        (Ok(a), Some(_)) => a
            .closed
            .as_ref()
            .unwrap_or(&a.open)
            .iter()
            .map(|z| (z.re, z.im))
            .collect(),
        _ => Vec::new(),
    };
    let unit = Dim::Frequency.symbol(app.scenario.units);
    let rhp = if locus.rhp.is_empty() { "" } else { ", ! RHP" };
    let title = format!(
        "6 Root locus - {key} = {} (x selected{}{rhp})",
        short(point.value),
        if design.is_empty() { "" } else { ", o design" }
    );
    let b = block(app, title, focused);
    let inner = b.inner(plot);
    f.render_widget(b, plot);
    draw_locus(app, f, inner, locus, &selected, &design, unit);
    let (rows, at) = window(
        &locus.by_value,
        sel,
        table.height.saturating_sub(3) as usize,
    );
    render_table(
        app,
        f,
        table,
        focused,
        &rows,
        View {
            title: format!("{}/{} points", sel + 1, points.len()),
            widths: &[8, 10, 10, 10, 10, 10],
            selected: Some(at),
        },
    );
}

/// The rows of `t` that fit in `rows` lines around `sel`, and the selected row's index
/// among them (the table widget then formats only what is shown).
fn window(t: &Table, sel: usize, rows: usize) -> (Table, usize) {
    let rows = rows.max(1);
    let start = sel
        .saturating_sub(rows / 2)
        .min(t.rows.len().saturating_sub(rows));
    let mut w = Table::new(t.title.clone(), &[]);
    w.columns = t.columns.clone();
    w.rows = t.rows.iter().skip(start).take(rows).cloned().collect();
    (w, sel.saturating_sub(start))
}

/// The plot: axes, grid, points, marks.
fn draw_locus(
    app: &App,
    f: &mut Frame,
    area: Rect,
    locus: &crate::tui::app::LocusView,
    selected: &[(f64, f64)],
    design: &[(f64, f64)],
    unit: &str,
) {
    if area.width < 12 || area.height < 5 {
        return;
    }
    let (bx, by) = locus.bounds;
    let rows = area.height.saturating_sub(2);
    let yt = nice_ticks(by[0], by[1], max_ticks(rows, 3));
    let cols = area.width.saturating_sub(left_margin(&yt));
    let xt = nice_ticks(bx[0], bx[1], max_ticks(cols, 10));
    let x_title = format!("Re [{unit}], Im up");
    let data = draw_axes(app, f, area, &xt, &yt, &x_title);
    if data.width < 2 || data.height < 2 {
        return;
    }
    let (xb, yb) = ([xt.lo, xt.hi], [yt.lo, yt.hi]);
    let pen = Pen::new(app, data, xb, yb);
    let radii: Vec<f64> = yt.values.iter().copied().filter(|r| *r > 0.0).collect();
    let canvas = Canvas::default()
        .marker(marker(app))
        .x_bounds(xb)
        .y_bounds(yb)
        .paint(|ctx| {
            // Grid: ζ rays from the origin into the left half plane, ω arcs.
            let grid = Color::DarkGray;
            let far = xb[0].abs().hypot(yb[1]);
            for z in ZETAS {
                let end = (-z * far, far * (1.0 - z * z).sqrt());
                pen.line(ctx, (0.0, 0.0), clip(end, xb, yb), grid, ".");
            }
            for r in &radii {
                let mut prev: Option<(f64, f64)> = None;
                for k in 0..=32 {
                    let a = std::f64::consts::FRAC_PI_2 * (1.0 + k as f64 / 32.0);
                    let p = (r * a.cos(), r * a.sin());
                    if let Some(q) = prev
                        && inside(p, xb, yb)
                        && inside(q, xb, yb)
                    {
                        pen.line(ctx, q, p, grid, ".");
                    }
                    prev = Some(p);
                }
            }
            if xb[0] <= 0.0 && xb[1] >= 0.0 {
                pen.line(ctx, (0.0, yb[0]), (0.0, yb[1]), grid, "|");
            }
            if yb[0] <= 0.0 && yb[1] >= 0.0 {
                pen.line(ctx, (xb[0], 0.0), (xb[1], 0.0), grid, "-");
            }
            ctx.layer();
            pen.points(ctx, &locus.dots[1], Color::Yellow, "+");
            pen.points(ctx, &locus.dots[0], Color::Cyan, "*");
            pen.points(ctx, &locus.rhp, Color::Red, "!");
            ctx.layer();
            for z in ZETAS {
                let p = clip((-z * far, far * (1.0 - z * z).sqrt()), xb, yb);
                let p = (0.92 * p.0, 0.92 * p.1);
                pen.mark(ctx, p, grid, &format!("{z}"));
            }
            for p in design.iter().filter(|p| p.1 >= 0.0) {
                let rhp = p.0 > 0.0;
                pen.mark(
                    ctx,
                    *p,
                    if rhp { Color::Red } else { Color::Green },
                    if rhp { "!" } else { "o" },
                );
            }
            for p in selected.iter().filter(|p| p.1 >= 0.0) {
                let rhp = p.0 > 0.0;
                pen.mark(
                    ctx,
                    *p,
                    if rhp { Color::Red } else { Color::White },
                    if rhp { "!" } else { "x" },
                );
            }
        });
    f.render_widget(canvas, data);
}

fn inside(p: (f64, f64), xb: [f64; 2], yb: [f64; 2]) -> bool {
    p.0 >= xb[0] && p.0 <= xb[1] && p.1 >= yb[0] && p.1 <= yb[1]
}

/// The point where the ray from the origin to `p` leaves the box (or `p` inside it).
fn clip(p: (f64, f64), xb: [f64; 2], yb: [f64; 2]) -> (f64, f64) {
    let mut s: f64 = 1.0;
    if p.0 < xb[0] && p.0 < 0.0 {
        s = s.min(xb[0] / p.0);
    }
    if p.1 > yb[1] && p.1 > 0.0 {
        s = s.min(yb[1] / p.1);
    }
    (p.0 * s.max(0.0), p.1 * s.max(0.0))
}

/// A key's value as one number: a number, or an array of equal numbers (`[480.1, 480.1]`,
/// which a sweep of the key sets as a whole).
fn scalar(text: &str) -> Option<f64> {
    let inner = text.trim().trim_start_matches('[').trim_end_matches(']');
    let mut vals = inner.split(',').map(|w| w.trim().parse::<f64>());
    let first = vals.next()?.ok()?;
    vals.all(|v| v.ok() == Some(first)).then_some(first)
}
