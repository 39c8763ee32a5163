//! Axes the plot panes share: tick labels and tick marks around a data area (from
//! [`crate::plot_axes::Ticks`]), and a [`Pen`] that draws lines, points and marks on a
//! ratatui Canvas in braille, or in ASCII characters with `--ascii` (never `•`).

use crate::plot_axes::Ticks;
use crate::tui::app::App;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::canvas::{Context, Line as CLine, Points};

/// Maximum number of ticks for an axis of `cells` characters, `per` characters per tick.
pub fn max_ticks(cells: u16, per: u16) -> usize {
    (cells / per.max(1)).max(2) as usize
}

/// The cell (0-based) of `v` on an axis `[lo, hi]` of `n` cells, as the Canvas places its
/// text: round((v − lo)/(hi − lo) · (n − 1)), clamped to the axis.
pub fn cell_of(v: f64, lo: f64, hi: f64, n: u16) -> u16 {
    if n == 0 || hi <= lo || hi.is_nan() || lo.is_nan() || !v.is_finite() {
        return 0;
    }
    let c = ((v - lo) / (hi - lo) * (n - 1) as f64).round();
    (c.max(0.0) as u16).min(n - 1)
}

/// The row (0 = top) of `v` on a vertical axis `[lo, hi]` of `n` rows.
pub fn row_of(v: f64, lo: f64, hi: f64, n: u16) -> u16 {
    cell_of(-v, -hi, -lo, n)
}

/// Width of the y labels' column for `y` (labels or the offset, and the axis line).
pub fn left_margin(y: &Ticks) -> u16 {
    y.label_width().max(y.offset_label().chars().count()) as u16 + 1
}

/// Draw the y ticks left of and the x ticks below a data area inside `area`, with the x
/// axis title (`"t [s]"`, and the x offset) at the right end of the label row and the y
/// offset (`+1e6`, when the labels are value − offset) at the top left; returns the data
/// area (the Canvas goes there). Nothing is drawn when the area is too small.
pub fn draw_axes(
    app: &App,
    f: &mut Frame,
    area: Rect,
    x: &Ticks,
    y: &Ticks,
    x_title: &str,
) -> Rect {
    let lm = left_margin(y);
    if area.width <= lm + 4 || area.height < 4 {
        return area;
    }
    let data = Rect {
        x: area.x + lm,
        y: area.y,
        width: area.width - lm,
        height: area.height - 2,
    };
    let buf = f.buffer_mut();
    let dim = if app.color {
        Style::new().fg(Color::DarkGray)
    } else {
        Style::new()
    };
    let (vbar, hbar, corner, ytick, xtick) = if app.ascii {
        ("|", "-", "+", "+", "+")
    } else {
        ("│", "─", "└", "┤", "┬")
    };
    let axis_x = area.x + lm - 1;
    let axis_y = data.y + data.height;
    for r in data.y..axis_y {
        buf.set_string(axis_x, r, vbar, dim);
    }
    for c in data.x..data.x + data.width {
        buf.set_string(c, axis_y, hbar, dim);
    }
    buf.set_string(axis_x, axis_y, corner, dim);
    // y: labels right-aligned at their rows (the Canvas's row of the value).
    // An offset ("+1e6": the labels are value − offset) takes the top row.
    let offset = y.offset_label();
    let mut last_row = None;
    if !offset.is_empty() {
        buf.set_string(area.x, data.y, &offset, Style::new());
        last_row = Some(data.y);
    }
    for (v, l) in y.values.iter().zip(&y.labels) {
        let row = data.y + row_of(*v, y.lo, y.hi, data.height);
        if last_row == Some(row) {
            continue;
        }
        last_row = Some(row);
        buf.set_string(axis_x, row, ytick, dim);
        let w = l.chars().count() as u16;
        buf.set_string(axis_x.saturating_sub(w), row, l, Style::new());
    }
    // x: labels centred under their columns, skipping any that would touch the previous
    // one or the axis title.
    let x_offset = x.offset_label();
    let x_title = if x_offset.is_empty() {
        x_title.to_string()
    } else {
        format!("{x_title} {x_offset}")
    };
    let x_title = x_title.as_str();
    let title_w = x_title.chars().count() as u16;
    let right = data.x + data.width;
    let title_at = right.saturating_sub(title_w);
    let label_row = axis_y + 1;
    let mut free_from = area.x;
    for (v, l) in x.values.iter().zip(&x.labels) {
        let c = data.x + cell_of(*v, x.lo, x.hi, data.width);
        buf.set_string(c, axis_y, xtick, dim);
        let w = l.chars().count() as u16;
        let start = c.saturating_sub(w / 2).max(area.x);
        let end = start + w;
        if start < free_from || end > right || (title_w > 0 && end + 1 > title_at) {
            continue;
        }
        buf.set_string(start, label_row, l, Style::new());
        free_from = end + 1;
    }
    if title_w > 0 && title_at >= free_from {
        buf.set_string(title_at, label_row, x_title, dim);
    }
    data
}

/// The Canvas marker: braille, or (with `--ascii`) cells printed as characters.
pub fn marker(app: &App) -> Marker {
    if app.ascii {
        Marker::Dot
    } else {
        Marker::Braille
    }
}

/// Draws on a Canvas of `w` × `h` cells with bounds `xb` × `yb`: braille lines and points,
/// or with `ascii` the same shapes as characters (one per cell).
#[derive(Debug, Clone, Copy)]
pub struct Pen {
    /// Draw characters instead of braille.
    pub ascii: bool,
    /// Colours allowed.
    pub color: bool,
    /// x bounds of the Canvas.
    pub xb: [f64; 2],
    /// y bounds of the Canvas.
    pub yb: [f64; 2],
    /// Width in cells.
    pub w: u16,
    /// Height in cells.
    pub h: u16,
}

impl Pen {
    /// A pen for the app's glyph set and colours on a data area.
    pub fn new(app: &App, area: Rect, xb: [f64; 2], yb: [f64; 2]) -> Pen {
        Pen {
            ascii: app.ascii,
            color: app.color,
            xb,
            yb,
            w: area.width,
            h: area.height,
        }
    }

    /// The colour, or the terminal's default when colours are off.
    pub fn c(&self, c: Color) -> Color {
        if self.color { c } else { Color::Reset }
    }

    /// Horizontal resolution of the drawing (dots per row of the whole area).
    pub fn columns(&self) -> usize {
        self.w as usize * if self.ascii { 1 } else { 2 }
    }

    fn cell_size(&self) -> (f64, f64) {
        (
            (self.xb[1] - self.xb[0]) / self.w.max(1) as f64,
            (self.yb[1] - self.yb[0]) / self.h.max(1) as f64,
        )
    }

    /// A point the Canvas prints in the cell [`cell_of`] / [`row_of`] give for `p` (its
    /// text mapping is floor(frac · (n − 1))).
    fn snap(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let [x0, x1] = self.xb;
        let [y0, y1] = self.yb;
        let c = cell_of(x, x0, x1, self.w) as f64;
        let r = row_of(y, y0, y1, self.h) as f64;
        let sx = if self.w > 1 {
            (x0 + (c + 0.25) * (x1 - x0) / (self.w - 1) as f64).min(x1)
        } else {
            x0
        };
        let sy = if self.h > 1 {
            (y1 - (r + 0.25) * (y1 - y0) / (self.h - 1) as f64).max(y0)
        } else {
            y1
        };
        (sx, sy)
    }

    fn inside(&self, (x, y): (f64, f64)) -> bool {
        x >= self.xb[0] && x <= self.xb[1] && y >= self.yb[0] && y <= self.yb[1]
    }

    /// A line from `a` to `b`; `ch` is the ASCII character.
    pub fn line(
        &self,
        ctx: &mut Context,
        a: (f64, f64),
        b: (f64, f64),
        color: Color,
        ch: &'static str,
    ) {
        if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
            return;
        }
        if !self.ascii {
            ctx.draw(&CLine {
                x1: a.0,
                y1: a.1,
                x2: b.0,
                y2: b.1,
                color: self.c(color),
            });
            return;
        }
        let (cw, chh) = self.cell_size();
        let n = ((b.0 - a.0).abs() / cw.max(1e-300))
            .max((b.1 - a.1).abs() / chh.max(1e-300))
            .ceil()
            .clamp(0.0, 2000.0) as usize;
        for i in 0..=n {
            let f = if n == 0 { 0.0 } else { i as f64 / n as f64 };
            self.mark(
                ctx,
                (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)),
                color,
                ch,
            );
        }
    }

    /// Points (braille dots, or `ch` with `--ascii`).
    pub fn points(&self, ctx: &mut Context, pts: &[(f64, f64)], color: Color, ch: &'static str) {
        if self.ascii {
            for p in pts {
                self.mark(ctx, *p, color, ch);
            }
        } else {
            ctx.draw(&Points {
                coords: pts,
                color: self.c(color),
            });
        }
    }

    /// A character at a point (text on top of the drawing), whatever the glyph set.
    pub fn mark(&self, ctx: &mut Context, p: (f64, f64), color: Color, ch: &str) {
        if !self.inside(p) {
            return;
        }
        let (x, y) = self.snap(p);
        ctx.print(
            x,
            y,
            Span::styled(ch.to_string(), Style::new().fg(self.c(color))),
        );
    }
}

/// A number in 4 significant digits for readouts (`0.05906`, `-1.244`, `8.131e10`).
pub fn short(x: f64) -> String {
    if !x.is_finite() {
        return crate::table::fmt_num(x);
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{x:.3e}");
    }
    let d = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    format!("{x:.d$}")
}
