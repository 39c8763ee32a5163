//! Arm-view pane: the deflected arm of the last simulation at the time cursor (h/l or
//! `[` `]` fine steps, `{` `}` coarse), its deflections multiplied by the exaggeration
//! factor shown in the title (automatic, `+` / `-` double / halve it), the rigid arm of
//! the same joint angles dotted, axes with ticks in the length unit, and the readout of
//! θ1, θ2, the tip position and the tip deflection (true size) at the cursor.

use super::axes::{Pen, draw_axes, left_margin, marker, max_ticks, short};
use super::chrome::{block, notice};
use crate::plot_axes::nice_ticks;
use crate::tui::app::App;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::widgets::Paragraph;
use ratatui::widgets::canvas::Canvas;

/// Draw the arm at the cursor.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(v) = &app.sim else {
        let msg = "no simulation yet: :simulate (e.g. :load fig5_1, then :simulate), then h/l or [ ] step through time here";
        notice(app, f, area, "8 Arm view", focused, msg);
        return;
    };
    let tu = v.time_unit();
    let title = format!(
        "8 Arm view - t = {} {tu}, deflection x {} (+/-)",
        short(v.time()),
        factor(v.exaggeration),
    );
    let b = block(app, title, focused);
    let inner = b.inner(area);
    f.render_widget(b, area);
    if inner.width < 12 || inner.height < 6 {
        return;
    }
    let lu = v.unit("tip_x");
    let get = |n: &str| v.value(n).map(short).unwrap_or_default();
    let (t1, t2) = if app.ascii {
        ("th1", "th2")
    } else {
        ("θ1", "θ2")
    };
    let mut readout = format!(
        "{t1} {} deg  {t2} {} deg  tip ({}, {}) {lu}  deflection {} {lu}",
        get("theta1"),
        get("theta2"),
        get("tip_x"),
        get("tip_y"),
        get("end_point_deflection"),
    );
    let counter = format!("  sample {}/{}", v.sample + 1, v.out.main.rows.len());
    if readout.chars().count() + counter.chars().count() <= inner.width as usize {
        readout.push_str(&counter);
    }
    // The readout takes two lines when it does not fit in one (and the pane is tall).
    let lines = if readout.chars().count() > inner.width as usize && inner.height >= 10 {
        2
    } else {
        1
    };
    let plot = Rect {
        height: inner.height - lines,
        ..inner
    };
    let line = Rect {
        y: inner.y + inner.height - lines,
        height: lines,
        ..inner
    };
    f.render_widget(
        Paragraph::new(readout).wrap(ratatui::widgets::Wrap { trim: true }),
        line,
    );
    // Equal scales on both axes: a cell is about twice as tall as wide.
    let reach = v.out.arm.params.links.iter().map(|l| l.length).sum::<f64>() * 1.1;
    let reach = if reach.is_finite() && reach > 0.0 {
        reach
    } else {
        1.0
    };
    let rows = plot.height.saturating_sub(2).max(1);
    let yt0 = nice_ticks(-reach, reach, max_ticks(rows, 3));
    let cols = plot.width.saturating_sub(left_margin(&yt0)).max(1);
    let aspect = cols as f64 / (2.0 * rows as f64);
    let (xh, yh) = if aspect >= 1.0 {
        (reach * aspect, reach)
    } else {
        (reach, reach / aspect)
    };
    let yt = nice_ticks(-yh, yh, max_ticks(rows, 3));
    let xt = nice_ticks(-xh, xh, max_ticks(cols, 9));
    let x_title = if lu.is_empty() {
        "x".to_string()
    } else {
        format!("x [{lu}]")
    };
    let data = draw_axes(app, f, plot, &xt, &yt, &x_title);
    if data.width < 2 || data.height < 2 {
        return;
    }
    let (xb, yb) = ([xt.lo, xt.hi], [yt.lo, yt.hi]);
    let pen = Pen::new(app, data, xb, yb);
    // The rigid arm as dots along its two links.
    let dots: Vec<(f64, f64)> = v
        .rigid
        .windows(2)
        .flat_map(|w| {
            (0..=24).map(move |k| {
                let f = k as f64 / 24.0;
                (
                    w[0].0 + f * (w[1].0 - w[0].0),
                    w[0].1 + f * (w[1].1 - w[0].1),
                )
            })
        })
        .collect();
    let canvas = Canvas::default()
        .marker(marker(app))
        .x_bounds(xb)
        .y_bounds(yb)
        .paint(|ctx| {
            // A short cross at the shoulder (an axis line would hide the arm at rest).
            let tick = 0.05 * reach;
            pen.line(ctx, (-tick, 0.0), (0.0, 0.0), Color::DarkGray, "-");
            pen.line(ctx, (0.0, -tick), (0.0, tick), Color::DarkGray, "|");
            ctx.layer();
            pen.points(ctx, &dots, Color::Yellow, ".");
            for w in v.shape.windows(2) {
                pen.line(ctx, w[0], w[1], Color::Cyan, "*");
            }
            ctx.layer();
            for p in v.rigid.iter().take(2) {
                pen.mark(ctx, *p, Color::White, "o");
            }
            if let Some(tip) = v.shape.last() {
                pen.mark(ctx, *tip, Color::Red, "x");
            }
        });
    f.render_widget(canvas, data);
}

/// The exaggeration factor as the title shows it: a whole number from 1 on (`250`).
fn factor(k: f64) -> String {
    if (1.0..1e7).contains(&k) {
        format!("{k:.0}")
    } else {
        short(k)
    }
}
