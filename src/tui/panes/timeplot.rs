//! Time-plots pane: the selected signal (j/k) of the last simulation against time, zoomed
//! (+/-) and scrolled (h/l), with nice ticks on both axes (the signal's unit in the title,
//! the time unit on the time axis), a zero line, the linear model dashed, and the time
//! cursor (`[` `]` fine, `{` `}` coarse) with the value of every signal at it. The curves
//! are drawn from the min/max envelope per pixel column ([`crate::plot_axes::envelope`]
//! over the view's pyramids): a frame costs O(columns · log N) for any number of samples.

use super::axes::{Pen, draw_axes, left_margin, marker, max_ticks, short};
use super::chrome::{block, notice};
use crate::plot_axes::{Span, envelope, nice_ticks};
use crate::tui::app::{App, SimView};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::widgets::Paragraph;
use ratatui::widgets::canvas::{Canvas, Context};

/// Width of the list of every signal's value at the cursor, shown right of the plot when
/// the pane is at least [`LIST_FROM`] wide.
const LIST_W: u16 = 30;
/// Inner width from which the signal list is shown.
const LIST_FROM: u16 = 96;

/// Draw the pane.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(v) = &app.sim else {
        let msg = "no simulation yet: :simulate runs the scenario's [simulation] (e.g. :load fig5_1, then :simulate)";
        notice(app, f, area, "7 Time plots", focused, msg);
        return;
    };
    let name = v.signals.get(v.signal).cloned().unwrap_or_default();
    let unit = v.unit(&name);
    let title = format!(
        "7 Time plots - {name}{} ({}/{}, j/k)",
        if unit.is_empty() {
            String::new()
        } else {
            format!(" [{unit}]")
        },
        v.signal + 1,
        v.signals.len()
    );
    let b = block(app, title, focused);
    let inner = b.inner(area);
    f.render_widget(b, area);
    if inner.width < 12 || inner.height < 5 {
        return;
    }
    // Below the plot: the legend with the cursor's readout, then (room permitting) every
    // signal's value at the cursor; right of it on a wide pane, the list of them.
    let list = inner.width >= LIST_FROM;
    let plot_w = if list {
        inner.width - LIST_W
    } else {
        inner.width
    };
    let extra = if list {
        0
    } else {
        (inner.height.saturating_sub(14) / 2).min(3)
    };
    let legend_h = 1 + extra;
    let plot = Rect {
        height: inner.height - legend_h,
        width: plot_w,
        ..inner
    };
    let legend = Rect {
        y: plot.y + plot.height,
        height: legend_h,
        width: plot_w,
        ..inner
    };
    draw_plot(app, f, plot, v);
    let lines = legend_lines(app, v, &name, legend.width, extra);
    f.render_widget(Paragraph::new(lines.join("\n")), legend);
    if list {
        let at = Rect {
            x: inner.x + plot_w,
            width: LIST_W,
            ..inner
        };
        f.render_widget(Paragraph::new(signal_list(v, at.height)), at);
    }
}

/// The legend (line styles and the selected signal's values at the cursor), then `extra`
/// lines of the other signals' values.
fn legend_lines(app: &App, v: &SimView, name: &str, width: u16, extra: u16) -> Vec<String> {
    let (solid, dashed) = if app.ascii {
        ("**", "+ +")
    } else {
        ("──", "- -")
    };
    let tu = v.time_unit();
    let mut head = format!(
        "t={} {tu} {solid} nonlinear {}",
        short(v.time()),
        v.value(name).map(short).unwrap_or_default()
    );
    if v.out.linear.is_some() {
        head.push_str(&format!(
            "  {dashed} linear {}",
            v.linear_value(name).map(short).unwrap_or_default()
        ));
    }
    head.push_str("  [ ] { } cursor");
    let mut out = vec![head];
    let mut line = String::new();
    for s in &v.signals {
        if s == name {
            continue;
        }
        if out.len() > extra as usize {
            break;
        }
        let item = format!("{s}={}", v.value(s).map(short).unwrap_or_default());
        if line.chars().count() + item.chars().count() + 2 > width as usize && !line.is_empty() {
            out.push(std::mem::take(&mut line));
            if out.len() > extra as usize {
                break;
            }
        }
        if !line.is_empty() {
            line.push_str("  ");
        }
        line.push_str(&item);
    }
    if !line.is_empty() && out.len() <= extra as usize {
        out.push(line);
    }
    out
}

/// Every signal at the cursor, one per line (as many as fit): name, value, unit.
fn signal_list(v: &SimView, rows: u16) -> String {
    let mut out = vec![format!(" at t = {} {}", short(v.time()), v.time_unit())];
    for (i, s) in v.signals.iter().enumerate() {
        if out.len() >= rows as usize {
            break;
        }
        let mark = if i == v.signal { '>' } else { ' ' };
        out.push(format!(
            "{mark}{s:<12} {:>10} {}",
            v.value(s).map(short).unwrap_or_default(),
            v.unit(s)
        ));
    }
    out.join("\n")
}

/// The axes and the curves.
fn draw_plot(app: &App, f: &mut Frame, area: Rect, v: &SimView) {
    let (a, b) = v.window();
    let (lo, hi) = v.window_samples();
    let lin_lo = v.lin_times.partition_point(|t| *t < a);
    let lin_hi = v.lin_times.partition_point(|t| *t <= b);
    let mut range = v.main_y.range(lo, hi);
    if let Some(l) = v.lin_y.as_ref().and_then(|m| m.range(lin_lo, lin_hi)) {
        range = Some(range.map_or(l, |r| (r.0.min(l.0), r.1.max(l.1))));
    }
    let (y0, y1) = range.unwrap_or((-1.0, 1.0));
    let pad = 0.05 * (y1 - y0);
    let rows = area.height.saturating_sub(2);
    let yt = nice_ticks(y0 - pad, y1 + pad, max_ticks(rows, 3));
    let cols = area.width.saturating_sub(left_margin(&yt));
    let xt = nice_ticks(a, b, max_ticks(cols, 10));
    let tu = v.time_unit();
    let x_title = if tu.is_empty() {
        "t".to_string()
    } else {
        format!("t [{tu}]")
    };
    let data = draw_axes(app, f, area, &xt, &yt, &x_title);
    if data.width < 2 || data.height < 2 {
        return;
    }
    let (xb, yb) = ([xt.lo, xt.hi], [yt.lo, yt.hi]);
    let pen = Pen::new(app, data, xb, yb);
    let n = pen.columns();
    let main = envelope(&v.times, &v.main_y, xb[0], xb[1], n);
    let lin = v
        .lin_y
        .as_ref()
        .map(|m| envelope(&v.lin_times, m, xb[0], xb[1], n));
    let cursor = v.time();
    let canvas = Canvas::default()
        .marker(marker(app))
        .x_bounds(xb)
        .y_bounds(yb)
        .paint(move |ctx| {
            if yb[0] < 0.0 && yb[1] > 0.0 {
                pen.line(ctx, (xb[0], 0.0), (xb[1], 0.0), Color::DarkGray, "-");
            }
            ctx.layer();
            if let Some(l) = &lin {
                curve(ctx, &pen, l, xb, true, Color::Yellow, "+");
            }
            curve(ctx, &pen, &main, xb, false, Color::Cyan, "*");
            ctx.layer();
            if cursor >= xb[0] && cursor <= xb[1] {
                pen.line(ctx, (cursor, yb[0]), (cursor, yb[1]), Color::Red, ":");
            }
        });
    f.render_widget(canvas, data);
}

/// One envelope: per column a vertical stroke from min to max, joined to the previous
/// column's last sample; `dashed` draws every other cell's worth of columns only.
fn curve(
    ctx: &mut Context,
    pen: &Pen,
    env: &[Option<Span>],
    xb: [f64; 2],
    dashed: bool,
    color: Color,
    ch: &'static str,
) {
    let n = env.len().max(1);
    let w = (xb[1] - xb[0]) / n as f64;
    let per_cell = if pen.ascii { 1 } else { 2 };
    let mut prev: Option<(f64, f64)> = None;
    for (c, s) in env.iter().enumerate() {
        let Some(s) = s else { continue };
        let x = xb[0] + (c as f64 + 0.5) * w;
        let on = !dashed || (c / per_cell) % 2 == 0;
        if on {
            if let Some(p) = prev {
                pen.line(ctx, p, (x, s.first), color, ch);
            }
            pen.line(ctx, (x, s.min), (x, s.max), color, ch);
        }
        prev = Some((x, s.last));
    }
}
