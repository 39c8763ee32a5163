//! Arm-view pane: the deflected arm of the last simulation at the chosen time (h/l scrub)
//! on a Canvas, with the rigid arm of the same joint angles dotted beside it. Deflections
//! are drawn to scale (a flexible arm's are small: read the tip deflection in Time plots).

use super::chrome::{block, notice};
use crate::tui::app::App;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::widgets::canvas::{Canvas, Line as CLine, Points};

/// Draw the arm at the selected sample.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(v) = &app.sim else {
        let msg = "no simulation yet: :simulate, then h/l scrub through time here";
        notice(app, f, area, "8 Arm view", focused, msg);
        return;
    };
    let reach = v.out.arm.params.links.iter().map(|l| l.length).sum::<f64>() * 1.1;
    let color = |c: Color| if app.color { c } else { Color::Reset };
    let marker = if app.ascii {
        Marker::Dot
    } else {
        Marker::Braille
    };
    let title = format!(
        "8 Arm view - t = {} ({}/{}, h/l)",
        crate::table::fmt_num(v.time()),
        v.sample + 1,
        v.out.main.rows.len()
    );
    let canvas = Canvas::default()
        .block(block(app, title, focused))
        .marker(marker)
        .x_bounds([-reach, reach])
        .y_bounds([-reach, reach])
        .paint(|ctx| {
            // Short axis ticks at the shoulder, so the arm is not hidden under an axis line.
            let tick = 0.05 * reach;
            ctx.draw(&CLine {
                x1: -tick,
                y1: 0.0,
                x2: 0.0,
                y2: 0.0,
                color: color(Color::DarkGray),
            });
            ctx.draw(&CLine {
                x1: 0.0,
                y1: -tick,
                x2: 0.0,
                y2: tick,
                color: color(Color::DarkGray),
            });
            ctx.draw(&Points {
                coords: &v.rigid,
                color: color(Color::Yellow),
            });
            for w in v.shape.windows(2) {
                ctx.draw(&CLine {
                    x1: w[0].0,
                    y1: w[0].1,
                    x2: w[1].0,
                    y2: w[1].1,
                    color: color(Color::Cyan),
                });
            }
        });
    f.render_widget(canvas, area);
}
