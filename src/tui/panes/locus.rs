//! Root-locus pane: the dominant poles of the last `:sweep` on a Canvas (Re horizontal,
//! Im vertical; the selected value's poles drawn bold), and the table below it.

use super::chrome::{block, notice};
use super::table_view::{View, render_table};
use crate::tui::app::{App, Pane};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::widgets::canvas::{Canvas, Line as CLine, Points};

/// Draw the locus plot and table.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(locus) = &app.locus else {
        let msg = "no root locus yet: run e.g. :sweep control.omega 1 8 50 (any scenario key)";
        notice(app, f, area, "6 Root locus", focused, msg);
        return;
    };
    let (key, points) = (&locus.key, &locus.points);
    let [plot, table] =
        Layout::vertical([Constraint::Percentage(55), Constraint::Percentage(45)]).areas(area);
    let sel = app
        .selected(Pane::RootLocus)
        .min(points.len().saturating_sub(1));
    let series: Vec<Vec<(f64, f64)>> = (0..2)
        .map(|i| {
            points
                .iter()
                .filter_map(|p| p.poles.get(i).map(|q| (q.re, q.im)))
                .collect()
        })
        .collect();
    let all = series.iter().flatten();
    let (mut x0, mut x1, mut y1) = (0.0f64, 0.0f64, 0.0f64);
    for (x, y) in all {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y1 = y1.max(*y);
    }
    let pad = 0.05 * (x1 - x0).max(y1).max(1e-9);
    let (xb, yb) = ([x0 - pad, x1 + pad], [0.0 - pad, y1 + pad]);
    let marker = if app.ascii {
        Marker::Dot
    } else {
        Marker::Braille
    };
    let selected: Vec<(f64, f64)> = points[sel].poles.iter().map(|q| (q.re, q.im)).collect();
    let colors = [Color::Cyan, Color::Yellow];
    let color = app.color;
    let canvas = Canvas::default()
        .block(block(
            app,
            format!(
                "6 Root locus - {key} = {} (Re across, Im up)",
                crate::table::fmt_num(points[sel].value)
            ),
            focused,
        ))
        .marker(marker)
        .x_bounds(xb)
        .y_bounds(yb)
        .paint(move |ctx| {
            // The imaginary axis, where it is in view.
            if xb[0] <= 0.0 && xb[1] >= 0.0 {
                ctx.draw(&CLine {
                    x1: 0.0,
                    y1: yb[0],
                    x2: 0.0,
                    y2: yb[1],
                    color: Color::DarkGray,
                });
            }
            for (i, s) in series.iter().enumerate() {
                let c = if color { colors[i] } else { Color::Reset };
                ctx.draw(&Points {
                    coords: s,
                    color: c,
                });
            }
            ctx.layer();
            ctx.draw(&Points {
                coords: &selected,
                color: if color { Color::Red } else { Color::Reset },
            });
        });
    f.render_widget(canvas, plot);
    render_table(
        app,
        f,
        table,
        focused,
        &locus.by_value,
        View {
            title: format!("{} points", points.len()),
            widths: &[8, 10, 10, 10, 10, 10],
            selected: Some(sel),
        },
    );
}
