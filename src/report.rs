//! Results as tables: one function per result, each returning the one [`Table`] that the
//! workbench pane, its export, the CLI text, CSV and JSON all render (architecture rule 5).
//! The pole table is [`crate::spectrum::pole_table`] and the beam's roots table
//! [`crate::beam::roots_table`]; the others are here, above `design`, `analysis` and
//! `study`. Columns, names and units are listed in the README ("Tables"). Poles in rad/s
//! (nondimensional: units of w_d); gains in the scenario's units.

use crate::analysis::ArmAnalysis;
use crate::design::bandwidth::Bandwidth;
use crate::design::failure::FailureCase;
use crate::design::sensitivity::ClosedLoop;
use crate::design::{self, DesignError, Method, Verification};
use crate::linalg::{self, C64};
use crate::study::sweep::{FormulationResult, SweepPoint};
use crate::table::{Cell, JsonLayout, Table};
use crate::units::UnitSystem;
use nalgebra::DMatrix;
use serde_json::{Value, json};

/// The two inputs, in the order of the gain matrix's rows.
pub const INPUTS: [&str; 2] = ["shoulder", "elbow"];

/// The scenario a table is of: its name and unit system (title line and JSON fields).
#[derive(Debug, Clone, Copy)]
pub struct Of<'a> {
    /// Scenario name.
    pub name: &'a str,
    /// Unit system.
    pub units: UnitSystem,
}

impl Of<'_> {
    fn title(&self, what: &str) -> String {
        format!("{what}: {} ({})", self.name, self.units.name())
    }
    fn meta(&self, t: &mut Table) {
        t.set_meta("scenario", self.name);
        t.set_meta("units", self.units.name());
    }
}

/// The controller's 2 × n gain matrix, inputs as rows (shoulder, elbow), one column per
/// state, in the scenario's units; zeros without a controller. JSON:
/// `{"method", "states": […], "inputs": […], "gains": [[…], […]]}`.
pub fn gains_table(of: Of, method: Method, a: &ArmAnalysis) -> Table {
    let names = a.params.state_names();
    let dof = a.params.dof();
    let k = a
        .gains
        .clone()
        .unwrap_or_else(|| DMatrix::zeros(2, names.len()));
    let mut cols: Vec<(&str, &str)> = vec![("input", "")];
    cols.extend(names.iter().map(|n| (n.as_str(), "")));
    let mut t = Table::new(of.title(&format!("gains ({})", method.name())), &cols).with_layout(
        JsonLayout::Matrix {
            rows: "inputs",
            columns: "states",
            values: "gains",
        },
    );
    of.meta(&mut t);
    t.set_meta("method", method.name());
    if let Some(v) = &a.verification {
        attach_verification(&mut t, v);
    }
    for (i, input) in INPUTS.iter().enumerate() {
        let mut cells = vec![Cell::Text(input.to_string())];
        cells.extend(
            (0..names.len())
                .map(|j| Cell::Num(k[(i, j)] / design::gain_unit_factor(of.units, dof, j))),
        );
        t.rows.push(cells);
    }
    t
}

/// A closed loop and its matrices, for sensitivity tables.
#[derive(Debug, Clone)]
pub struct Loop<'a> {
    /// The decomposed loop A + B K.
    pub closed: &'a ClosedLoop,
    /// A.
    pub a: &'a DMatrix<f64>,
    /// B.
    pub b: &'a DMatrix<f64>,
    /// K (internal units).
    pub k: &'a DMatrix<f64>,
}

/// Pole sensitivities ∂λ/∂k for `poles` (0-based) × `gains` ((input, state), 0-based): the
/// pole, the gain name, the analytic value, and (with `check`) the finite-difference check
/// beside it (empty without): `fd_re`, `fd_im` (Richardson-extrapolated central differences
/// with a step chosen per entry, [`ClosedLoop::finite_difference`]), `fd_err` (the check's
/// own estimated relative error), `fd_rel_err` (|fd − analytic| / max(|analytic|, |fd|)) and
/// `fd_ok` (well conditioned, `fd_err` ≤ 1e-7, and agreeing to 1e-6). JSON: `{"entries":
/// [{pole, pole_re, pole_im, gain, re, im, fd_re, fd_im, fd_err, fd_rel_err, fd_ok}, …]}`.
pub fn sensitivity_table(
    of: Of,
    l: &Loop,
    poles: &[usize],
    gains: &[(usize, usize)],
    check: bool,
) -> Result<Table, DesignError> {
    let mut t = Table::new(
        of.title("pole sensitivities d(lambda)/dk"),
        &[
            ("pole", ""),
            ("pole_re", ""),
            ("pole_im", ""),
            ("gain", ""),
            ("re", ""),
            ("im", ""),
            ("fd_re", ""),
            ("fd_im", ""),
            ("fd_err", ""),
            ("fd_rel_err", ""),
            ("fd_ok", ""),
        ],
    )
    .with_layout(JsonLayout::Records { key: "entries" });
    of.meta(&mut t);
    for &p in poles {
        for e in l.closed.table(&[p], gains) {
            let (i, j) = design::parse_gain_name(&e.gain).unwrap_or((0, 0));
            let fd = if check {
                let c = l.closed.finite_difference(l.a, l.b, l.k, p, i, j)?;
                [
                    Cell::Num(c.value.re),
                    Cell::Num(c.value.im),
                    Cell::Num(c.error),
                    Cell::Num(c.rel_diff),
                    Cell::Flag(c.ok()),
                ]
            } else {
                [
                    Cell::Empty,
                    Cell::Empty,
                    Cell::Empty,
                    Cell::Empty,
                    Cell::Empty,
                ]
            };
            let mut row = vec![
                Cell::Int(e.pole as i64),
                Cell::Num(e.pole_re),
                Cell::Num(e.pole_im),
                Cell::Text(e.gain),
                Cell::Num(e.re),
                Cell::Num(e.im),
            ];
            row.extend(fd);
            t.rows.push(row);
        }
    }
    Ok(t)
}

/// A root locus: one row per dominant pole per point (`point` numbers the values from 1,
/// `pole` the dominant poles of a point, `index` is the pole's place in the sorted
/// spectrum), with the point's largest real part. JSON: `{"param", "points": [{"point",
/// "value", "max_re", "poles": [{pole, index, re, im, magnitude, damping}, …]}, …]}`.
pub fn locus_table(of: Of, param: &str, points: &[SweepPoint]) -> Table {
    let mut t = Table::new(
        of.title(&format!("root locus against {param}")),
        &[
            ("point", ""),
            ("value", ""),
            ("pole", ""),
            ("index", ""),
            ("re", ""),
            ("im", ""),
            ("magnitude", ""),
            ("damping", ""),
            ("max_re", ""),
        ],
    )
    .with_layout(JsonLayout::Grouped {
        key: "points",
        by: "point",
        fields: &["point", "value", "max_re"],
        nested: "poles",
    });
    of.meta(&mut t);
    t.set_meta("param", param);
    for (n, p) in points.iter().enumerate() {
        for (i, pole) in p.poles.iter().enumerate() {
            t.rows.push(vec![
                Cell::Int(n as i64 + 1),
                Cell::Num(p.value),
                Cell::Int(i as i64 + 1),
                Cell::Int(pole.index as i64),
                Cell::Num(pole.re),
                Cell::Num(pole.im),
                Cell::Num(pole.magnitude),
                pole.damping.map(Cell::Num).unwrap_or(Cell::Empty),
                Cell::Num(p.max_re),
            ]);
        }
    }
    t
}

/// The arm bandwidth (thesis 4.3) as quantity / value rows. JSON: the whole result,
/// `{"method", "bandwidth", "omega_c", "ratio", "design_omega", "threshold", "slowest",
/// "dominant": [{…}, {…}]}`.
pub fn bandwidth_table(of: Of, b: &Bandwidth) -> Table {
    let mut t = Table::new(
        of.title(&format!("arm bandwidth (damping >= {})", b.threshold)),
        &[("quantity", ""), ("value", "")],
    )
    .with_layout(JsonLayout::Value(
        serde_json::to_value(b).unwrap_or_default(),
    ));
    for (q, v) in [
        ("bandwidth", b.bandwidth),
        ("omega_c", b.omega_c),
        ("ratio", b.ratio),
        ("design omega", b.design_omega),
    ] {
        t.rows.push(vec![Cell::Text(q.into()), Cell::Num(v)]);
    }
    for (i, p) in b.dominant.iter().enumerate() {
        t.rows.push(vec![
            Cell::Text(format!("dominant {} re", i + 1)),
            Cell::Num(p.re),
        ]);
        t.rows.push(vec![
            Cell::Text(format!("dominant {} im", i + 1)),
            Cell::Num(p.im),
        ]);
        t.rows.push(vec![
            Cell::Text(format!("dominant {} damping", i + 1)),
            p.damping.map(Cell::Num).unwrap_or(Cell::Empty),
        ]);
    }
    t
}

/// Cross-joint gain failures (thesis 6.6): each cut, stable or not, the largest real part
/// and the two dominant poles. JSON: the cases, `[{"cut", "gains", "stable", "max_re",
/// "dominant": […]}, …]`.
pub fn failures_table(of: Of, cases: &[FailureCase]) -> Table {
    let mut t = Table::new(
        of.title("cross-joint gain failures"),
        &[
            ("cut", ""),
            ("stable", ""),
            ("max_re", ""),
            ("dominant 1", ""),
            ("dominant 2", ""),
        ],
    )
    .with_layout(JsonLayout::Value(
        serde_json::to_value(cases).unwrap_or_default(),
    ));
    let fmt = |p: Option<&crate::spectrum::Pole>| {
        p.map(|p| Cell::Text(linalg::fmt_c(C64::new(p.re, p.im))))
            .unwrap_or(Cell::Empty)
    };
    for c in cases {
        t.rows.push(vec![
            Cell::Text(c.cut.clone()),
            Cell::Text(if c.stable { "yes".into() } else { "NO".into() }),
            Cell::Num(c.max_re),
            fmt(c.dominant.first()),
            fmt(c.dominant.get(1)),
        ]);
    }
    t
}

/// The same controller in the 1974 formulation, the consistent one, and the consistent one
/// with the thesis's potential: every pole side by side. JSON: `{"formulations":
/// [{"formulation", "kinetic_energy", "potential", "dominant", "max_re", "poles"}, …]}`.
pub fn compare_table(of: Of, results: &[FormulationResult; 3]) -> Table {
    let rows = |r: &FormulationResult| -> Value {
        json!({"formulation": r.formulation, "kinetic_energy": r.kinetic_energy,
               "potential": r.potential, "dominant": r.dominant, "max_re": r.max_re,
               "poles": crate::spectrum::pole_rows(&r.poles)})
    };
    let mut heads: Vec<(&str, &str)> = vec![("pole", "")];
    heads.extend(results.iter().map(|r| (r.formulation, "")));
    let mut t = Table::new(of.title("formulations compared"), &heads).with_layout(
        JsonLayout::Value(json!({"formulations": results.iter().map(rows).collect::<Vec<_>>()})),
    );
    let n = results.iter().map(|r| r.poles.len()).max().unwrap_or(0);
    for i in 0..n {
        let mut row = vec![Cell::Int(i as i64 + 1)];
        row.extend(results.iter().map(|r| {
            r.poles
                .get(i)
                .map(|z| Cell::Text(linalg::fmt_c(*z)))
                .unwrap_or(Cell::Empty)
        }));
        t.rows.push(row);
    }
    for r in results {
        t.notes.push(format!(
            "{}: kinetic energy {}, potential {}",
            r.formulation, r.kinetic_energy, r.potential
        ));
    }
    t
}

fn pole_json(z: C64) -> Value {
    json!({"re": z.re + 0.0, "im": z.im + 0.0})
}

/// A design's verification as JSON (README "Control design"): `{"kind", "model",
/// "requested": [{re, im}, …], "achieved": [{re, im}, …], "residual", "tolerance", "ok",
/// "moved": [{"before": {re, im}, "after": {re, im}, "distance"}, …], "note",
/// "amplification"}`; poles in
/// rad/s (w_d), residual and distances relative.
pub fn verification_json(v: &Verification) -> Value {
    json!({
        "kind": v.kind.name(),
        "model": v.model,
        "requested": v.requested.iter().map(|&z| pole_json(z)).collect::<Vec<_>>(),
        "achieved": v.achieved.iter().map(|&z| pole_json(z)).collect::<Vec<_>>(),
        "residual": v.residual,
        "tolerance": v.tolerance,
        "ok": v.ok,
        "moved": v.moved.iter().map(|m| json!({
            "before": pole_json(m.before),
            "after": pole_json(m.after),
            "distance": m.distance,
        })).collect::<Vec<_>>(),
        "note": v.note,
        "amplification": v.amplification,
    })
}

/// Put a design's verification on a table (the gains table, the closed-loop pole table):
/// the JSON field `verification` and the text lines after the rows, so the CLI and the
/// workbench's export show the same.
pub fn attach_verification(t: &mut Table, v: &Verification) {
    t.set_meta("verification", verification_json(v));
    t.notes = verification_text(v).lines().map(str::to_string).collect();
}

/// A design's verification as text lines, printed after the gains and closed-loop pole
/// tables: the check, residual against tolerance, each requested pole with the achieved
/// one and their relative distance, the poles that moved unasked, and the note.
pub fn verification_text(v: &Verification) -> String {
    let mut out = format!(
        "verification ({}): {}\n  residual {:.3e} {} tolerance {:.0e}: {}\n",
        v.kind.name(),
        v.model,
        v.residual,
        if v.ok { "<=" } else { ">" },
        v.tolerance,
        if v.ok { "ok" } else { "FAILED" }
    );
    if !v.requested.is_empty() {
        out.push_str(&format!(
            "  {:<26}  {:<26}  distance\n",
            "requested", "achieved"
        ));
        for (r, a) in v.requested.iter().zip(&v.achieved) {
            out.push_str(&format!(
                "  {:<26}  {:<26}  {:.3e}\n",
                linalg::fmt_c(*r),
                linalg::fmt_c(*a),
                design::verify::rel(*r, *a)
            ));
        }
    }
    if !v.moved.is_empty() {
        out.push_str(&format!(
            "  {} pole(s) moved that no shift asked to move:\n  {:<26}  {:<26}  distance\n",
            v.moved.len(),
            "before",
            "after"
        ));
        for m in &v.moved {
            out.push_str(&format!(
                "  {:<26}  {:<26}  {:.3e}\n",
                linalg::fmt_c(m.before),
                linalg::fmt_c(m.after),
                m.distance
            ));
        }
    }
    if let Some(amp) = v.amplification {
        out.push_str(&format!(
            "  amplification {amp:.3e} <= {:.0e} (relative pole change per relative gain change)\n",
            design::verify::MAX_AMPLIFICATION
        ));
    }
    if let Some(n) = &v.note {
        out.push_str(&format!("  note: {n}\n"));
    }
    out
}

/// One line for the workbench's Gains pane title: `poles residual 1e-13 ok, 8 moved`
/// (the check, its residual, ok or FAILED against its tolerance, unasked moves).
pub fn verification_line(v: &Verification) -> String {
    let mut s = format!(
        "{} residual {:.0e} {}",
        v.kind.name(),
        v.residual,
        if v.ok { "ok" } else { "FAILED" }
    );
    if !v.moved.is_empty() {
        s.push_str(&format!(", {} moved", v.moved.len()));
    }
    s
}
