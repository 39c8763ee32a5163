//! ASCII time plots through textplots, returned as a String (textplots' `display()` prints,
//! which the workbench must never do). Sizes are clamped so that tiny areas never panic.

use textplots::{Chart, LabelBuilder, LabelFormat, Plot, Shape};

/// A line chart of `points` (x, y) in a text area of `cols` × `rows` characters.
pub fn line_chart(points: &[(f64, f64)], cols: u16, rows: u16) -> String {
    if points.is_empty() {
        return String::from("(no data)");
    }
    let w = (2 * (cols.saturating_sub(8)) as u32).max(32);
    let h = (4 * (rows.saturating_sub(2)) as u32).max(3);
    let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for (x, _) in points {
        xmin = xmin.min(*x);
        xmax = xmax.max(*x);
    }
    if xmax.is_nan() || xmax <= xmin {
        xmax = xmin + 1.0;
    }
    let pts: Vec<(f32, f32)> = points.iter().map(|(x, y)| (*x as f32, *y as f32)).collect();
    let shape = Shape::Lines(&pts);
    let mut chart = Chart::new(w, h, xmin as f32, xmax as f32);
    let labelled = chart.x_label_format(LabelFormat::Custom(Box::new(|x| {
        crate::table::fmt_num(x as f64)
    })));
    let c = labelled.lineplot(&shape);
    c.axis();
    c.figures();
    c.to_string()
}
