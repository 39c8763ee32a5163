//! View models the panes draw, computed when the scenario or a job's result changes
//! (never in render): sensitivities with their finite-difference check, the
//! mode-controllability and root-locus tables, the beam views, the simulation view.

use crate::design::sensitivity::ClosedLoop;
use crate::linalg::C64;
use crate::scenario::Scenario;
use crate::study::sweep::SweepPoint;
use crate::table::{Cell, Table};

/// Analytic pole sensitivities of one loop: every pole against every nonzero gain.
#[derive(Debug, Clone, PartialEq)]
pub struct SensData {
    /// Sorted eigenvalues.
    pub poles: Vec<C64>,
    /// Nonzero gains (input, state), 0-based.
    pub gains: Vec<(usize, usize)>,
    /// ∂λ/∂k, `values[pole][gain]`.
    pub values: Vec<Vec<C64>>,
    /// The loop matrices, for the finite-difference check: A, B, K.
    pub abk: (
        nalgebra::DMatrix<f64>,
        nalgebra::DMatrix<f64>,
        nalgebra::DMatrix<f64>,
    ),
}

impl SensData {
    /// From a decomposed loop and its gains.
    pub fn of(
        cl: &ClosedLoop,
        a: &nalgebra::DMatrix<f64>,
        b: &nalgebra::DMatrix<f64>,
        k: &nalgebra::DMatrix<f64>,
    ) -> SensData {
        let gains = crate::design::sensitivity::nonzero_gains(k);
        let poles = cl.values().to_vec();
        let values = (0..poles.len())
            .map(|p| {
                gains
                    .iter()
                    .map(|&(i, j)| cl.sensitivity(p, i, j))
                    .collect()
            })
            .collect();
        SensData {
            poles,
            gains,
            values,
            abk: (a.clone(), b.clone(), k.clone()),
        }
    }

    /// Central finite differences of one pole against every gain (the independent check).
    pub fn finite_differences(&self, pole: usize) -> Vec<C64> {
        let (a, b, k) = &self.abk;
        let Some(z) = self.poles.get(pole) else {
            return Vec::new();
        };
        self.gains
            .iter()
            .enumerate()
            .map(|(g, &(i, j))| {
                let s = self
                    .values
                    .get(pole)
                    .and_then(|r| r.get(g))
                    .copied()
                    .unwrap_or_default();
                crate::analysis::finite_difference(a, b, k, *z, i, j, s)
                    .unwrap_or(C64::new(f64::NAN, f64::NAN))
            })
            .collect()
    }

    /// The table for one pole: gain, analytic ∂λ/∂k, and the finite difference when known.
    pub fn table(&self, s: &Scenario, pole: usize, fd: Option<&(usize, Vec<C64>)>) -> Table {
        let z = self.poles.get(pole).copied().unwrap_or_default();
        let mut t = Table::new(
            format!(
                "d(lambda)/dk for pole {} = {}: {}",
                pole + 1,
                crate::linalg::fmt_c(z),
                s.name
            ),
            &[
                ("gain", ""),
                ("re", ""),
                ("im", ""),
                ("fd_re", ""),
                ("fd_im", ""),
            ],
        );
        let fd = fd.filter(|(p, _)| *p == pole).map(|(_, v)| v);
        for (g, &(i, j)) in self.gains.iter().enumerate() {
            let v = self
                .values
                .get(pole)
                .and_then(|r| r.get(g))
                .copied()
                .unwrap_or_default();
            let (fr, fi) = match fd.and_then(|f| f.get(g)) {
                Some(c) => (Cell::Num(c.re), Cell::Num(c.im)),
                None => (Cell::Empty, Cell::Empty),
            };
            t.rows.push(vec![
                Cell::Text(crate::design::gain_name(i, j)),
                Cell::Num(v.re),
                Cell::Num(v.im),
                fr,
                fi,
            ]);
        }
        t
    }
}

/// Mode controllability |pᵢₖ| = |wᵢᴴ bₖ| (thesis 3.5) and condition numbers, per pole.
pub fn modal_table(s: &Scenario, cl: &ClosedLoop) -> Table {
    let mut t = Table::new(
        format!(
            "mode controllability |W^H B|: {} ({})",
            s.name,
            s.units.name()
        ),
        &[
            ("index", ""),
            ("pole", ""),
            ("shoulder", ""),
            ("elbow", ""),
            ("condition", ""),
        ],
    );
    for (i, z) in cl.values().iter().enumerate() {
        t.rows.push(vec![
            Cell::Int(i as i64 + 1),
            Cell::Text(compact(*z)),
            Cell::Num(cl.controllability[(i, 0)].norm()),
            Cell::Num(cl.controllability[(i, 1)].norm()),
            Cell::Num(cl.condition[i]),
        ]);
    }
    t
}

/// A root locus as a table: one row per value, the two dominant poles and max Re.
pub fn locus_table(key: &str, points: &[SweepPoint]) -> Table {
    let mut t = Table::new(
        format!("root locus against {key}"),
        &[
            ("value", ""),
            ("pole1_re", ""),
            ("pole1_im", ""),
            ("pole2_re", ""),
            ("pole2_im", ""),
            ("max_re", ""),
        ],
    );
    for p in points {
        let c = |i: usize, im: bool| {
            p.poles
                .get(i)
                .map(|q| Cell::Num(if im { q.im } else { q.re }))
                .unwrap_or(Cell::Empty)
        };
        t.rows.push(vec![
            Cell::Num(p.value),
            c(0, false),
            c(0, true),
            c(1, false),
            c(1, true),
            Cell::Num(p.max_re),
        ]);
    }
    t
}

/// Everything the Beam pane shows, computed when the scenario changes.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamView {
    /// Poles, zeros, z/p1, collocated zeros.
    pub roots: Table,
    /// The element chain.
    pub elements: Table,
    /// Order of poles and zeros, e.g. "z1 p1 p2 z2", and where it breaks.
    pub pattern: (String, Vec<usize>),
    /// Poles ω and zeros s (rad/s) for the pole-zero map.
    pub poles: Vec<f64>,
    /// Non-collocated zeros s (real axis).
    pub zeros: Vec<f64>,
    /// Mode shape at each pole: (x, displacement) points.
    pub shapes: Vec<(f64, Vec<(f64, f64)>)>,
    /// Beam length.
    pub length: f64,
}

impl BeamView {
    /// Search the beam of a scenario and prepare its views.
    pub fn of(s: &Scenario) -> Result<BeamView, String> {
        let r = s.resolved().map_err(|e| e.to_string())?;
        let chain = r
            .beam()
            .ok_or_else(|| "this scenario describes no beam".to_string())?;
        let a = crate::beam::analyze(chain).map_err(|e| e.to_string())?;
        let shapes = a
            .beam
            .mode_shapes(&a.poles, 4)
            .map_err(|e| e.to_string())?
            .into_iter()
            .map(|m| {
                (
                    m.omega,
                    m.points.iter().map(|p| (p.x, p.displacement)).collect(),
                )
            })
            .collect();
        Ok(BeamView {
            roots: crate::beam::roots_table(&s.name, s.units, &a),
            elements: crate::beam::elements_table(&a),
            pattern: crate::beam::pattern(&a),
            poles: a.poles.roots.clone(),
            zeros: a
                .zeros
                .as_ref()
                .map(|z| z.roots.clone())
                .unwrap_or_default(),
            shapes,
            length: a.beam.length(),
        })
    }
}

/// A finished simulation and the view settings of the Time-plots and Arm-view panes.
#[derive(Debug, Clone)]
pub struct SimView {
    /// The runs.
    pub out: crate::tui::worker::SimOutput,
    /// Plottable column names (all but t).
    pub signals: Vec<String>,
    /// Shown time window as a fraction of the run (1 = all), zoomed with + and -.
    pub zoom: f64,
    /// Start of the shown window as a fraction of the run, scrolled with h and l.
    pub offset: f64,
    /// Sample shown in the Arm view (h/l scrub).
    pub sample: usize,
    /// The deflected arm at `sample`: points along link 1 then link 2 (x, y).
    pub shape: Vec<(f64, f64)>,
    /// The rigid arm with the same angles: shoulder, elbow, tip.
    pub rigid: Vec<(f64, f64)>,
}

impl SimView {
    /// A view of a new simulation.
    pub fn new(out: crate::tui::worker::SimOutput) -> SimView {
        let signals = out
            .main
            .header()
            .iter()
            .skip(1)
            .map(|s| s.to_string())
            .collect();
        let mut v = SimView {
            out,
            signals,
            zoom: 1.0,
            offset: 0.0,
            sample: 0,
            shape: Vec::new(),
            rigid: Vec::new(),
        };
        v.set_sample(0);
        v
    }

    /// Move the Arm view to sample `i` and recompute the drawn shape.
    pub fn set_sample(&mut self, i: usize) {
        let rows = &self.out.main.rows;
        if rows.is_empty() {
            return;
        }
        self.sample = i.min(rows.len() - 1);
        let r = &self.out.main;
        let get = |name: &str| r.index(name).map(|j| rows[self.sample][j]).unwrap_or(0.0);
        let arm = &self.out.arm;
        let n = arm.params.modes_per_link;
        let q =
            |link: usize| -> Vec<f64> { (1..=n).map(|m| get(&format!("q{link}{m}"))).collect() };
        let (q1, q2) = (q(1), q(2));
        let (t1, t2) = (get("theta1").to_radians(), get("theta2").to_radians());
        let psi = t1 + t2;
        let rot = |a: f64, x: f64, y: f64| (x * a.cos() - y * a.sin(), x * a.sin() + y * a.cos());
        let [l1, l2] = [arm.params.links[0].length, arm.params.links[1].length];
        let mut shape = Vec::new();
        for k in 0..=40 {
            let x = l1 * k as f64 / 40.0;
            shape.push(rot(t1, x, arm.links[0].deflection(&q1, x)));
        }
        let e = *shape.last().unwrap_or(&(0.0, 0.0));
        for k in 0..=40 {
            let x = l2 * k as f64 / 40.0;
            let (dx, dy) = rot(psi, x, arm.links[1].deflection(&q2, x));
            shape.push((e.0 + dx, e.1 + dy));
        }
        let re = rot(t1, l1, 0.0);
        let rt = rot(psi, l2, 0.0);
        self.rigid = vec![(0.0, 0.0), re, (re.0 + rt.0, re.1 + rt.1)];
        self.shape = shape;
    }

    /// Time of the Arm view's sample.
    pub fn time(&self) -> f64 {
        self.out
            .main
            .rows
            .get(self.sample)
            .map(|r| r[0])
            .unwrap_or(0.0)
    }

    /// A summary table (for export): the settling figures of the run.
    pub fn table(&self) -> Table {
        let mut t = Table::new(
            format!("simulation: {}", self.out.main.label),
            &[("quantity", ""), ("value", "")],
        );
        t.rows.push(vec![
            Cell::Text("samples".into()),
            Cell::Int(self.out.main.rows.len() as i64),
        ]);
        t.rows.push(vec![
            Cell::Text("rhs evaluations".into()),
            Cell::Int(self.out.main.stats.rhs_evals as i64),
        ]);
        if let Some(s) = self.out.main.nonlinear_share_peak() {
            t.rows
                .push(vec![Cell::Text("nonlinear share".into()), Cell::Num(s)]);
        }
        t
    }
}

/// A complex number in the table number format: `re+imj`.
pub fn compact(z: C64) -> String {
    use crate::table::fmt_num;
    if z.im == 0.0 {
        fmt_num(z.re)
    } else if z.im > 0.0 {
        format!("{}+{}j", fmt_num(z.re), fmt_num(z.im))
    } else {
        format!("{}-{}j", fmt_num(z.re), fmt_num(-z.im))
    }
}

/// Beams with more elements than this are searched on the worker thread.
pub const BIG_BEAM: usize = 500;

/// Number of elements a `[beam]` section makes.
pub fn beam_elements(b: &crate::scenario::BeamSpec) -> usize {
    b.taper
        .as_ref()
        .map(|t| t.elements)
        .unwrap_or(b.elements.len())
}
