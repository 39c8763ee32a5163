//! View models the panes draw, computed when the scenario or a job's result changes
//! (never in render): sensitivities with their finite-difference check, the
//! mode-controllability and root-locus tables, the beam views, the simulation view, the
//! flattened parameter list. The
//! lowest module of the workbench: it imports only the library and [`super::error`].

use super::error::TuiError;
use crate::design::sensitivity::ClosedLoop;
use crate::linalg::C64;
use crate::report;
use crate::scenario::Scenario;
use crate::study::sweep::SweepPoint;
use crate::table::{Cell, Table};
use crate::units::UnitSystem;
use nalgebra::DMatrix;

/// The closed loop of the Sensitivity pane: its poles, its nonzero gains, the decomposition
/// and the matrices, from which [`report::sensitivity_table`] makes the table of a pole.
#[derive(Debug, Clone)]
pub struct SensData {
    /// Sorted eigenvalues.
    pub poles: Vec<C64>,
    /// Nonzero gains (input, state), 0-based.
    pub gains: Vec<(usize, usize)>,
    /// The decomposed loop.
    pub closed: ClosedLoop,
    /// The loop matrices: A, B, K.
    pub abk: (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>),
    /// Scenario name and unit system, for the table's title and JSON.
    pub of: (String, UnitSystem),
}

impl SensData {
    /// From a decomposed loop, its matrices and the scenario it is of.
    pub fn of(
        cl: &ClosedLoop,
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        k: &DMatrix<f64>,
        of: report::Of,
    ) -> SensData {
        SensData {
            poles: cl.values().to_vec(),
            gains: crate::design::sensitivity::nonzero_gains(k),
            closed: cl.clone(),
            abk: (a.clone(), b.clone(), k.clone()),
            of: (of.name.to_string(), of.units),
        }
    }

    /// The sensitivity table of one pole (0-based) against every nonzero gain, with the
    /// finite-difference check when `check` (the same table as `flexarm sensitivity
    /// --poles N`).
    pub fn table(&self, pole: usize, check: bool) -> Result<Table, crate::design::DesignError> {
        let (a, b, k) = &self.abk;
        let l = report::Loop {
            closed: &self.closed,
            a,
            b,
            k,
        };
        let of = report::Of {
            name: &self.of.0,
            units: self.of.1,
        };
        let poles: Vec<usize> = (pole < self.poles.len())
            .then_some(pole)
            .into_iter()
            .collect();
        report::sensitivity_table(of, &l, &poles, &self.gains, check)
    }
}

/// The Sensitivity pane's table: the selected pole's, checked or not yet.
#[derive(Debug, Clone, PartialEq)]
pub struct SensView {
    /// The pole (0-based).
    pub pole: usize,
    /// Whether the finite differences are in it.
    pub checked: bool,
    /// The table.
    pub table: Table,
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

/// The last root locus: its points (for the plot), its table (export, CLI), and the table
/// by value the pane shows (the two dominant poles and max Re per row).
#[derive(Debug, Clone, PartialEq)]
pub struct LocusView {
    /// Key path varied.
    pub key: String,
    /// The points.
    pub points: Vec<SweepPoint>,
    /// [`report::locus_table`]: one row per dominant pole per point.
    pub table: Table,
    /// The same rows by value: value, pole1_re, pole1_im, pole2_re, pole2_im, max_re.
    pub by_value: Table,
}

impl LocusView {
    /// The views of a finished sweep.
    pub fn new(of: report::Of, key: String, points: Vec<SweepPoint>) -> LocusView {
        let table = report::locus_table(of, &key, &points);
        // Units of the pane's columns (tables area): the key's and the poles'.
        let pole_unit = if of.units == UnitSystem::Nondimensional {
            "w_d"
        } else {
            "rad/s"
        };
        let by_value = by_value(&table, crate::units::unit_of(&key, of.units), pole_unit);
        LocusView {
            key,
            points,
            table,
            by_value,
        }
    }
}

/// A locus table with one row per point: the first two dominant poles side by side, in
/// the units given (the varied key's, the poles').
pub fn by_value(t: &Table, value_unit: &str, pole_unit: &str) -> Table {
    let mut w = Table::new(
        t.title.clone(),
        &[
            ("value", value_unit),
            ("pole1_re", pole_unit),
            ("pole1_im", pole_unit),
            ("pole2_re", pole_unit),
            ("pole2_im", pole_unit),
            ("max_re", pole_unit),
        ],
    );
    let col = |n: &str| t.column(n).unwrap_or(0);
    let (point, value, pole, re, im, max_re) = (
        col("point"),
        col("value"),
        col("pole"),
        col("re"),
        col("im"),
        col("max_re"),
    );
    let mut start = 0;
    while start < t.rows.len() {
        let id = &t.rows[start][point];
        let end = (start..t.rows.len())
            .find(|&r| &t.rows[r][point] != id)
            .unwrap_or(t.rows.len());
        let group = &t.rows[start..end];
        let nth = |n: i64, j: usize| {
            group
                .iter()
                .find(|r| r[pole] == Cell::Int(n))
                .map(|r| r[j].clone())
                .unwrap_or(Cell::Empty)
        };
        w.rows.push(vec![
            group[0][value].clone(),
            nth(1, re),
            nth(1, im),
            nth(2, re),
            nth(2, im),
            group[0][max_re].clone(),
        ]);
        start = end;
    }
    w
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
    pub fn of(s: &Scenario) -> Result<BeamView, TuiError> {
        BeamView::of_with_cancel(s, &std::sync::atomic::AtomicBool::new(false))
    }

    /// [`BeamView::of`], stopping with `BeamError::Cancelled` soon after `cancel` is set
    /// (the worker job's flag: Esc). Mode shapes are drawn for as many poles as
    /// `limits.rows` points allow.
    pub fn of_with_cancel(
        s: &Scenario,
        cancel: &std::sync::atomic::AtomicBool,
    ) -> Result<BeamView, TuiError> {
        let r = s.resolved()?;
        let chain = r.beam().ok_or(TuiError::NoBeam)?;
        let mut a = crate::beam::analyze_with_cancel(chain, cancel)?;
        let per_shape = crate::beam::shape_points(&a.beam, 4);
        let fit = (r.limits.rows as f64 / per_shape).floor() as usize;
        let all = std::mem::take(&mut a.poles.roots);
        a.poles.roots = all.iter().copied().take(fit).collect();
        let shapes = crate::beam::mode_shapes(&a, 4, &r.limits, cancel);
        a.poles.roots = all;
        let shapes = shapes?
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

/// A finished simulation and its optional linear counterpart.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOutput {
    /// The scenario's run.
    pub main: crate::sim::SimResult,
    /// The linear model's run (exact integration), for the overlay.
    pub linear: Option<crate::sim::SimResult>,
    /// The arm model, to draw the deflected shape.
    pub arm: crate::model::arm::twolink::TwoLink,
}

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
    /// Sample shown in the Arm view (h/l scrub).
    pub sample: usize,
    /// The deflected arm at `sample`: points along link 1 then link 2 (x, y).
    pub shape: Vec<(f64, f64)>,
    /// The rigid arm with the same angles: shoulder, elbow, tip.
    pub rigid: Vec<(f64, f64)>,
}

impl SimView {
    /// A view of a new simulation.
    pub fn new(out: SimOutput) -> SimView {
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

/// Searches of more work than this (root-search intervals, `BeamChain::search_work`; about
/// 0.05 s) run on the worker thread, whatever the element count.
pub const BIG_SEARCH: f64 = 1e5;

/// True when the beam of `s` must be searched on the worker: many elements, or a search
/// of much work (a wide range), or a scenario that does not resolve (its error is shown at
/// once either way).
pub fn beam_on_worker(s: &Scenario) -> bool {
    let Some(b) = &s.beam else { return false };
    if beam_elements(b) > BIG_BEAM {
        return true;
    }
    match s.resolved() {
        Ok(r) => r.beam().is_some_and(|c| c.search_work() > BIG_SEARCH),
        Err(_) => false,
    }
}

/// Number of elements a `[beam]` section makes.
pub fn beam_elements(b: &crate::scenario::BeamSpec) -> usize {
    b.taper
        .as_ref()
        .map(|t| t.elements)
        .unwrap_or(b.elements.len())
}

/// One editable scenario value.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// Key path, as for `--set`.
    pub key: String,
    /// Value as TOML text.
    pub value: String,
    /// Unit shown beside it.
    pub unit: String,
}

/// The unit of a scenario key in a unit system (the table in [`crate::units`]).
pub fn unit_of(key: &str, units: UnitSystem) -> String {
    crate::units::unit_of(key, units).to_string()
}

/// Flatten a scenario into its leaf values: top-level values first, then the sections.
pub fn fields(s: &Scenario) -> Vec<Field> {
    let mut out = Vec::new();
    let Ok(tree) = toml::from_str::<toml::Value>(&s.to_toml_string()) else {
        return out;
    };
    walk(&tree, "", s.units, &mut out);
    // The formulation switches the file leaves to its preset, shown with their effective
    // value (unit column "preset"): which terms are on is always visible, and editable.
    if let Some(arm) = &s.arm {
        let f = crate::scenario::formulation(&arm.formulation);
        let effective = [
            ("mode_roots", format!("\"{}\"", f.mode_roots.name())),
            ("elbow_reaction", f.elbow_reaction.to_string()),
            ("kinetic_energy", format!("\"{}\"", f.kinetic_energy.name())),
            ("potential", format!("\"{}\"", f.potential.name())),
        ];
        out.sort_by_key(|f| f.key.contains('.'));
        let mut at = out
            .iter()
            .rposition(|x| x.key.starts_with("arm.formulation."))
            .map_or(out.len(), |i| i + 1);
        for (k, value) in effective {
            let key = format!("arm.formulation.{k}");
            if !out.iter().any(|x| x.key == key) {
                let field = Field {
                    key,
                    value,
                    unit: "preset".into(),
                };
                out.insert(at, field);
                at += 1;
            }
        }
        return out;
    }
    out.sort_by_key(|f| f.key.contains('.'));
    out
}

fn walk(v: &toml::Value, key: &str, units: UnitSystem, out: &mut Vec<Field>) {
    match v {
        toml::Value::Table(t) => {
            for (k, child) in t {
                let path = if key.is_empty() {
                    k.clone()
                } else {
                    format!("{key}.{k}")
                };
                walk(child, &path, units, out);
            }
        }
        toml::Value::Array(a) if a.iter().all(|x| x.is_table()) && !a.is_empty() => {
            for (i, child) in a.iter().enumerate() {
                walk(child, &format!("{key}[{i}]"), units, out);
            }
        }
        leaf => {
            let value = match leaf {
                toml::Value::String(s) => format!("\"{}\"", s.replace('\n', " ")),
                other => other.to_string(),
            };
            out.push(Field {
                key: key.to_string(),
                value,
                unit: unit_of(key, units),
            });
        }
    }
}
