//! Time-plots pane: the selected signal (j/k) of the last simulation against time on a
//! ratatui Chart sized to the pane, the linear model overlaid, zoomed (+/-) and scrolled
//! (h/l) in time. The data are sliced to the window here; nothing else is computed.

use super::chrome::{block, notice};
use crate::tui::app::{App, Pane};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::widgets::{Axis, Chart, Dataset, GraphType};

/// Draw the chart.
pub fn render(app: &App, f: &mut Frame, area: Rect, focused: bool) {
    let Some(v) = &app.sim else {
        let msg = "no simulation yet: :simulate runs the scenario's [simulation] (e.g. :load scenarios/fig5_1.toml)";
        notice(app, f, area, "7 Time plots", focused, msg);
        return;
    };
    let sel = app
        .selected(Pane::TimePlots)
        .min(v.signals.len().saturating_sub(1));
    let name = v.signals.get(sel).cloned().unwrap_or_default();
    let window = |r: &crate::sim::SimResult| -> Vec<(f64, f64)> {
        let s = r.series(&name).unwrap_or_default();
        let t_end = s.last().map(|p| p.0).unwrap_or(1.0);
        let (a, b) = (v.offset * t_end, (v.offset + v.zoom) * t_end);
        s.into_iter().filter(|p| p.0 >= a && p.0 <= b).collect()
    };
    let main = window(&v.out.main);
    let linear = v.out.linear.as_ref().map(window).unwrap_or_default();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in main.iter().chain(&linear) {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(*y);
        y1 = y1.max(*y);
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, -1.0, 1.0);
    }
    if y1 - y0 < 1e-12 {
        y0 -= 1.0;
        y1 += 1.0;
    }
    let marker = if app.ascii {
        Marker::Dot
    } else {
        Marker::Braille
    };
    let c = |col: Color| {
        if app.color {
            Style::new().fg(col)
        } else {
            Style::new()
        }
    };
    let mut sets = vec![
        Dataset::default()
            .name("nonlinear")
            .marker(marker)
            .graph_type(GraphType::Line)
            .style(c(Color::Cyan))
            .data(&main),
    ];
    if !linear.is_empty() {
        sets.push(
            Dataset::default()
                .name("linear")
                .marker(marker)
                .graph_type(GraphType::Line)
                .style(c(Color::Yellow))
                .data(&linear),
        );
    }
    let unit = v
        .out
        .main
        .columns
        .iter()
        .find(|col| col.name == name)
        .map(|col| col.unit.clone())
        .unwrap_or_default();
    let fmt = crate::table::fmt_num;
    let chart = Chart::new(sets)
        .block(block(
            app,
            format!(
                "7 Time plots - {name} [{unit}] ({}/{}, j/k)",
                sel + 1,
                v.signals.len()
            ),
            focused,
        ))
        .x_axis(
            Axis::default()
                .title("t")
                .bounds([x0, x1])
                .labels([fmt(x0), fmt(x1)]),
        )
        .y_axis(Axis::default().bounds([y0, y1]).labels([fmt(y0), fmt(y1)]));
    f.render_widget(chart, area);
}
