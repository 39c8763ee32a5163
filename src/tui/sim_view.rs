//! The view of a finished simulation, shared by the Time-plots and Arm-view panes: the
//! time window (zoom, scroll), the time cursor (`[` `]` `{` `}`, and h/l in the Arm view),
//! the min/max pyramids of the selected signal (so a frame draws the envelope in
//! O(columns · log N)), the arm at the cursor with its deflection exaggerated, and the
//! export table (the full series, as `flexarm simulate --format csv` writes it).

use super::views::SimOutput;
use crate::plot_axes::MinMax;
use crate::table::{Cell, Table};

/// Fine cursor step, as a fraction of the shown window (about one braille dot column of a
/// 120-column plot); never less than one sample.
pub const FINE: f64 = 1.0 / 240.0;
/// Coarse cursor step, as a fraction of the shown window.
pub const COARSE: f64 = 1.0 / 20.0;

/// A finished simulation and the view settings of the Time-plots and Arm-view panes.
#[derive(Debug, Clone)]
pub struct SimView {
    /// The runs.
    pub out: SimOutput,
    /// Plottable column names (all but t).
    pub signals: Vec<String>,
    /// Shown time window as a fraction of the run (1 = all), zoomed with + and -.
    pub zoom: f64,
    /// Start of the shown window as a fraction of the run, scrolled with h and l.
    pub offset: f64,
    /// The time cursor: the sample shown in the Arm view and read out in Time plots.
    pub sample: usize,
    /// The deflected arm at `sample`, deflections times `exaggeration`: points along link
    /// 1 then link 2 (x, y) in the scenario's length unit.
    pub shape: Vec<(f64, f64)>,
    /// The rigid arm with the same angles: shoulder, elbow, tip.
    pub rigid: Vec<(f64, f64)>,
    /// Factor the drawn deflections are multiplied by (`+` / `-` double / halve it).
    pub exaggeration: f64,
    /// The automatic factor: the run's largest end-point deflection drawn at about 10 % of
    /// the reach (a 1-2-5 value, at least 1).
    pub auto_exaggeration: f64,
    /// The times of the main run (its `t` column).
    pub times: Vec<f64>,
    /// The times of the linear run.
    pub lin_times: Vec<f64>,
    /// The signal (index into `signals`) whose pyramids are built.
    pub signal: usize,
    /// The selected signal of the main run with its min/max pyramid.
    pub main_y: MinMax,
    /// The selected signal of the linear run, when there is one.
    pub lin_y: Option<MinMax>,
    /// The linear run's sample at the cursor time (the last one not after it).
    pub lin_sample: Option<usize>,
}

/// A 1-2-5 value not above `x` (1 for x ≤ 1 or not finite).
fn nice_floor(x: f64) -> f64 {
    if !(x.is_finite() && x > 1.0) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    let m = [5.0, 2.0, 1.0]
        .into_iter()
        .find(|m| m * p <= x)
        .unwrap_or(1.0);
    m * p
}

impl SimView {
    /// A view of a new simulation: the whole run shown, the cursor at t = 0, the first
    /// signal selected, the automatic exaggeration.
    pub fn new(out: SimOutput) -> SimView {
        let signals = out
            .main
            .header()
            .iter()
            .skip(1)
            .map(|s| s.to_string())
            .collect();
        let times = out.main.column("t").unwrap_or_default();
        let lin_times = out
            .linear
            .as_ref()
            .and_then(|r| r.column("t"))
            .unwrap_or_default();
        let reach: f64 = out.arm.params.links.iter().map(|l| l.length).sum();
        let peak = out
            .main
            .column("end_point_deflection")
            .unwrap_or_default()
            .iter()
            .fold(
                0.0f64,
                |m, d| if d.is_finite() { m.max(d.abs()) } else { m },
            );
        let auto = if peak > 0.0 {
            nice_floor(0.1 * reach / peak).min(1e9)
        } else {
            1.0
        };
        let mut v = SimView {
            out,
            signals,
            zoom: 1.0,
            offset: 0.0,
            sample: 0,
            shape: Vec::new(),
            rigid: Vec::new(),
            exaggeration: auto,
            auto_exaggeration: auto,
            times,
            lin_times,
            signal: usize::MAX,
            main_y: MinMax::default(),
            lin_y: None,
            lin_sample: None,
        };
        v.select_signal(0);
        v.set_sample(0);
        v
    }

    /// Select signal `i` (clamped) and build its pyramids (O(N)).
    pub fn select_signal(&mut self, i: usize) {
        let i = i.min(self.signals.len().saturating_sub(1));
        if i == self.signal {
            return;
        }
        self.signal = i;
        let name = self.signals.get(i).cloned().unwrap_or_default();
        self.main_y = MinMax::new(self.out.main.column(&name).unwrap_or_default());
        self.lin_y = self
            .out
            .linear
            .as_ref()
            .and_then(|r| r.column(&name))
            .map(MinMax::new);
    }

    /// First and last time of the run (0, 1 when it is empty).
    pub fn span(&self) -> (f64, f64) {
        match (self.times.first(), self.times.last()) {
            (Some(a), Some(b)) if b > a => (*a, *b),
            (Some(a), _) => (*a, *a + 1.0),
            _ => (0.0, 1.0),
        }
    }

    /// The shown time window [a, b] in the scenario's time unit.
    pub fn window(&self) -> (f64, f64) {
        let (t0, t1) = self.span();
        let d = t1 - t0;
        (t0 + self.offset * d, t0 + (self.offset + self.zoom) * d)
    }

    /// The samples in the window: index range lo..hi.
    pub fn window_samples(&self) -> (usize, usize) {
        let (a, b) = self.window();
        let lo = self.times.partition_point(|t| *t < a);
        let hi = self.times.partition_point(|t| *t <= b);
        (lo, hi.max(lo))
    }

    /// Move the cursor by `dir` steps of `frac` of the window (at least one sample per
    /// step), the window following the cursor.
    pub fn step_cursor(&mut self, dir: i64, frac: f64) {
        let (lo, hi) = self.window_samples();
        let step = ((hi.saturating_sub(lo)) as f64 * frac).round().max(1.0) as i64;
        let n = self.times.len() as i64;
        let i = (self.sample as i64 + dir * step).clamp(0, (n - 1).max(0));
        self.set_sample(i as usize);
        self.follow_cursor();
    }

    /// Scroll the window by `frac` of its width; the cursor stays inside it.
    pub fn scroll(&mut self, frac: f64) {
        self.offset = (self.offset + frac * self.zoom).clamp(0.0, (1.0 - self.zoom).max(0.0));
        let (lo, hi) = self.window_samples();
        if hi > lo && (self.sample < lo || self.sample >= hi) {
            let i = if self.sample < lo { lo } else { hi - 1 };
            self.set_sample(i);
        }
    }

    /// Zoom the window by `factor` (< 1 zooms in) about the cursor.
    pub fn zoom_by(&mut self, factor: f64) {
        let (t0, t1) = self.span();
        let at = (self.time() - t0) / (t1 - t0);
        let rel = if self.zoom > 0.0 {
            ((at - self.offset) / self.zoom).clamp(0.0, 1.0)
        } else {
            0.5
        };
        self.zoom = (self.zoom * factor).clamp(1e-6, 1.0);
        self.offset = (at - rel * self.zoom).clamp(0.0, (1.0 - self.zoom).max(0.0));
    }

    /// Shift the window so that the cursor is inside it.
    fn follow_cursor(&mut self) {
        let (t0, t1) = self.span();
        let at = (self.time() - t0) / (t1 - t0);
        if at < self.offset {
            self.offset = at.max(0.0);
        } else if at > self.offset + self.zoom {
            self.offset = (at - self.zoom).clamp(0.0, (1.0 - self.zoom).max(0.0));
        }
    }

    /// Multiply the exaggeration by `factor` (kept in [1e-3, 1e12]) and redraw the arm.
    pub fn exaggerate(&mut self, factor: f64) {
        self.exaggeration = (self.exaggeration * factor).clamp(1e-3, 1e12);
        self.set_sample(self.sample);
    }

    /// Move the cursor to sample `i` (clamped) and recompute the drawn arm.
    pub fn set_sample(&mut self, i: usize) {
        let rows = &self.out.main.rows;
        if rows.is_empty() {
            return;
        }
        self.sample = i.min(rows.len() - 1);
        let t = self.time();
        self.lin_sample = (!self.lin_times.is_empty()).then(|| {
            self.lin_times
                .partition_point(|s| *s <= t)
                .saturating_sub(1)
        });
        let r = &self.out.main;
        let get = |name: &str| r.index(name).map(|j| rows[self.sample][j]).unwrap_or(0.0);
        let arm = &self.out.arm;
        let n = arm.params.modes_per_link;
        let q =
            |link: usize| -> Vec<f64> { (1..=n).map(|m| get(&format!("q{link}{m}"))).collect() };
        let (q1, q2) = (q(1), q(2));
        let (t1, t2) = (get("theta1").to_radians(), get("theta2").to_radians());
        let psi = t1 + t2;
        let k = self.exaggeration;
        let rot = |a: f64, x: f64, y: f64| (x * a.cos() - y * a.sin(), x * a.sin() + y * a.cos());
        let [l1, l2] = [arm.params.links[0].length, arm.params.links[1].length];
        let mut shape = Vec::new();
        for j in 0..=40 {
            let x = l1 * j as f64 / 40.0;
            shape.push(rot(t1, x, k * arm.links[0].deflection(&q1, x)));
        }
        let e = *shape.last().unwrap_or(&(0.0, 0.0));
        for j in 0..=40 {
            let x = l2 * j as f64 / 40.0;
            let (dx, dy) = rot(psi, x, k * arm.links[1].deflection(&q2, x));
            shape.push((e.0 + dx, e.1 + dy));
        }
        let re = rot(t1, l1, 0.0);
        let rt = rot(psi, l2, 0.0);
        self.rigid = vec![(0.0, 0.0), re, (re.0 + rt.0, re.1 + rt.1)];
        self.shape = shape;
    }

    /// Time of the cursor.
    pub fn time(&self) -> f64 {
        self.times.get(self.sample).copied().unwrap_or(0.0)
    }

    /// The unit of the time axis (`s`, or `1/w_d` for nondimensional scenarios).
    pub fn time_unit(&self) -> &str {
        self.out
            .main
            .columns
            .first()
            .map(|c| c.unit.as_str())
            .unwrap_or("")
    }

    /// The unit of column `name`.
    pub fn unit(&self, name: &str) -> &str {
        self.out
            .main
            .columns
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.unit.as_str())
            .unwrap_or("")
    }

    /// The main run's value of column `name` at the cursor.
    pub fn value(&self, name: &str) -> Option<f64> {
        let j = self.out.main.index(name)?;
        self.out.main.rows.get(self.sample)?.get(j).copied()
    }

    /// The linear run's value of column `name` at the cursor time.
    pub fn linear_value(&self, name: &str) -> Option<f64> {
        let r = self.out.linear.as_ref()?;
        let j = r.index(name)?;
        r.rows.get(self.lin_sample?)?.get(j).copied()
    }

    /// The export table: every column of the run, row for row as `flexarm simulate
    /// --format csv` writes it (the same header, the same exact numbers), then the linear
    /// overlay's columns as `NAME_linear` (its row at the same time; empty where it has
    /// none). The units are in the JSON's `units` field (the CSV header has none, as the
    /// CLI's).
    pub fn table(&self) -> Table {
        let main = &self.out.main;
        let mut names: Vec<(String, String)> = main
            .columns
            .iter()
            .map(|c| (c.name.clone(), c.unit.clone()))
            .collect();
        let lin = self.out.linear.as_ref();
        if let Some(l) = lin {
            names.extend(
                l.columns
                    .iter()
                    .skip(1)
                    .map(|c| (format!("{}_linear", c.name), c.unit.clone())),
            );
        }
        let cols: Vec<(&str, &str)> = names.iter().map(|(n, _)| (n.as_str(), "")).collect();
        let mut t = Table::new(format!("simulation: {}", main.label), &cols);
        let units: Vec<serde_json::Value> = names
            .iter()
            .map(|(_, u)| serde_json::Value::String(u.clone()))
            .collect();
        t.meta
            .insert("units".into(), serde_json::Value::Array(units));
        let width = names.len();
        for (i, row) in main.rows.iter().enumerate() {
            let mut cells: Vec<Cell> = row.iter().map(|v| Cell::Num(*v)).collect();
            if let Some(l) = lin {
                let at = self.times.get(i).copied();
                match l.rows.get(i) {
                    Some(lr) if lr.first().copied() == at => {
                        cells.extend(lr.iter().skip(1).map(|v| Cell::Num(*v)))
                    }
                    _ => {}
                }
            }
            cells.resize(width, Cell::Empty);
            t.rows.push(cells);
        }
        t
    }
}
