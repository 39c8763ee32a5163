//! A resolved beam chain (Girvin 1992) searched for its poles and zeros, and the tables that show them: roots with z/p1 and the interleaving
//! pattern, the element chain, mode shapes. Frequencies in rad/s (in the units of the file:
//! "consistent" reproduces the thesis's numbers, whose mass density is a weight density).

use crate::model::beam::chain::{BeamChain, SearchRange};
use crate::model::beam::tmm::{Beam, BeamError, ModeShape, RootKind, RootSet};
use crate::table::{Cell, JsonLayout, Table};
use crate::units::UnitSystem;
use std::sync::atomic::AtomicBool;

/// Everything the beam views show.
#[derive(Debug, Clone)]
pub struct BeamAnalysis {
    /// The chain with its point elements.
    pub beam: Beam,
    /// Poles ω (rad/s), rigid-body pole at 0 excluded.
    pub poles: RootSet,
    /// Non-collocated zeros s (real, rad/s) of tip displacement / base torque (pinned-free)
    /// or / base rotation (clamped-free); None for pinned-pinned and free-free.
    pub zeros: Option<RootSet>,
    /// Collocated zeros ω (rad/s), where defined.
    pub collocated: Option<RootSet>,
}

/// Search a resolved beam for its poles, zeros and collocated zeros (each in the chain's
/// search range, or the default range of about ten roots). Not cancellable: see
/// [`analyze_with_cancel`].
pub fn analyze(chain: &BeamChain) -> Result<BeamAnalysis, BeamError> {
    analyze_with_cancel(chain, &AtomicBool::new(false))
}

/// [`analyze`], stopping with [`BeamError::Cancelled`] soon after `cancel` is set (pass
/// `&crate::cli::INTERRUPTED` in the CLI, the job's flag in the workbench). The work is
/// bounded before it starts: `scenario::resolve` checks [`BeamChain::search_work`] of each
/// search against `limits.root_intervals`. Every number returned is finite (else
/// [`BeamError::NonFinite`]).
pub fn analyze_with_cancel(
    chain: &BeamChain,
    cancel: &AtomicBool,
) -> Result<BeamAnalysis, BeamError> {
    let beam = chain.beam.clone();
    let search = |kind, r: SearchRange| beam.roots_with_cancel(kind, r.from, r.to, cancel);
    let poles = search(RootKind::Poles, chain.pole_range())?;
    let (zeros, collocated) = if chain.has_zeros() {
        (
            Some(search(RootKind::Zeros, chain.zero_range())?),
            Some(search(RootKind::CollocatedZeros, chain.pole_range())?),
        )
    } else {
        (None, None)
    };
    for set in [Some(&poles), zeros.as_ref(), collocated.as_ref()]
        .into_iter()
        .flatten()
    {
        let what = match set.kind {
            RootKind::Poles => "pole",
            RootKind::Zeros => "zero",
            RootKind::CollocatedZeros => "collocated zero",
        };
        if let Some(&v) = [set.from, set.to]
            .iter()
            .chain(&set.roots)
            .find(|v| !v.is_finite())
        {
            return Err(BeamError::NonFinite { what, value: v });
        }
    }
    Ok(BeamAnalysis {
        beam,
        poles,
        zeros,
        collocated,
    })
}

/// The mode shapes at the poles of an analysis, `interior` points inside each element:
/// refused before any work when their points (one row each) exceed `limits.rows`; stops
/// with [`BeamError::Cancelled`] between shapes once `cancel` is set; every value finite.
pub fn mode_shapes(
    a: &BeamAnalysis,
    interior: usize,
    limits: &crate::limits::Limits,
    cancel: &AtomicBool,
) -> Result<Vec<ModeShape>, BeamError> {
    let per_shape = shape_points(&a.beam, interior);
    limits.allow(
        crate::limits::Limit::Rows,
        per_shape * a.poles.roots.len() as f64,
    )?;
    let mut out = Vec::new();
    for &w in &a.poles.roots {
        if cancel.load(std::sync::atomic::Ordering::Relaxed) {
            return Err(BeamError::Cancelled);
        }
        out.push(a.beam.mode_shape(w, interior)?);
    }
    check_shapes(&out)?;
    Ok(out)
}

/// Points of one mode shape: every element end and `interior` points inside each element.
pub fn shape_points(beam: &Beam, interior: usize) -> f64 {
    beam.elements().len() as f64 * (interior as f64 + 1.0) + 1.0
}

/// Every value of mode shapes finite, else [`BeamError::NonFinite`] (checked before the
/// shapes are shown or written).
pub fn check_shapes(shapes: &[ModeShape]) -> Result<(), BeamError> {
    for s in shapes {
        for p in &s.points {
            for v in [p.x, p.displacement, p.slope, p.moment, p.shear, s.omega] {
                if !v.is_finite() {
                    return Err(BeamError::NonFinite {
                        what: "mode shape",
                        value: v,
                    });
                }
            }
        }
    }
    Ok(())
}

/// The order of poles and zeros along the frequency axis, e.g. `z1 p1 z2 p2 p3 z3`
/// (zeros by their real value s, poles by ω), and the positions where two of a kind stand
/// together — where the usual alternation breaks ("swaps").
pub fn interleaving(poles: &[f64], zeros: &[f64]) -> (String, Vec<usize>) {
    let mut all: Vec<(f64, char, usize)> = poles
        .iter()
        .enumerate()
        .map(|(i, &p)| (p, 'p', i + 1))
        .collect();
    all.extend(zeros.iter().enumerate().map(|(i, &z)| (z, 'z', i + 1)));
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    let words: Vec<String> = all.iter().map(|(_, c, i)| format!("{c}{i}")).collect();
    let swaps = (1..all.len())
        .filter(|&i| all[i].1 == all[i - 1].1)
        .collect();
    (words.join(" "), swaps)
}

/// The interleaving over the range both searches covered (so a root beyond the other
/// search's range does not look out of order).
pub fn pattern(a: &BeamAnalysis) -> (String, Vec<usize>) {
    let Some(z) = &a.zeros else {
        return (String::new(), Vec::new());
    };
    let top = a.poles.to.min(z.to);
    let p: Vec<f64> = a
        .poles
        .roots
        .iter()
        .copied()
        .filter(|x| *x <= top)
        .collect();
    let zz: Vec<f64> = z.roots.iter().copied().filter(|x| *x <= top).collect();
    interleaving(&p, &zz)
}

/// Poles, zeros (with z/p1) and collocated zeros side by side, n-th of each per row. JSON:
/// `{"scenario", "units", "boundary", "elements", "poles": […], "zeros": […],
/// "collocated_zeros": […], "pole_range": [from, to], "zero_range": [from, to] | null,
/// "interleaving", "swaps": […]}` (rad/s).
pub fn roots_table(name: &str, units: UnitSystem, a: &BeamAnalysis) -> Table {
    let mut t = Table::new(
        format!(
            "beam poles and zeros: {} ({}, {}, {} elements, poles {} found in [{}, {}] rad/s)",
            name,
            units.name(),
            a.beam.boundary().name(),
            a.beam.elements().len(),
            a.poles.count,
            crate::table::fmt_num(a.poles.from),
            crate::table::fmt_num(a.poles.to),
        ),
        &[
            ("n", ""),
            ("pole", "rad/s"),
            ("zero", "rad/s"),
            ("z/p1", ""),
            ("collocated", "rad/s"),
        ],
    )
    .with_layout(JsonLayout::Lists(&[
        ("poles", "pole"),
        ("zeros", "zero"),
        ("collocated_zeros", "collocated"),
    ]));
    let (pattern, swaps) = pattern(a);
    t.set_meta("scenario", name);
    t.set_meta("units", units.name());
    t.set_meta("boundary", a.beam.boundary().name());
    t.set_meta("elements", a.beam.elements().len());
    t.set_meta("pole_range", vec![a.poles.from, a.poles.to]);
    t.set_meta(
        "zero_range",
        a.zeros
            .as_ref()
            .map(|z| serde_json::Value::from(vec![z.from, z.to]))
            .unwrap_or(serde_json::Value::Null),
    );
    t.set_meta("interleaving", pattern);
    t.set_meta("swaps", swaps);
    let zeros = a
        .zeros
        .as_ref()
        .map(|z| z.roots.clone())
        .unwrap_or_default();
    let col = a
        .collocated
        .as_ref()
        .map(|z| z.roots.clone())
        .unwrap_or_default();
    let p1 = a.poles.roots.first().copied();
    let n = a.poles.roots.len().max(zeros.len()).max(col.len());
    let num = |v: Option<&f64>| v.map(|x| Cell::Num(*x)).unwrap_or(Cell::Empty);
    for i in 0..n {
        t.rows.push(vec![
            Cell::Int(i as i64 + 1),
            num(a.poles.roots.get(i)),
            num(zeros.get(i)),
            match (zeros.get(i), p1) {
                (Some(z), Some(p)) => Cell::Num(z / p),
                _ => Cell::Empty,
            },
            num(col.get(i)),
        ]);
    }
    t
}

/// Add the mode shapes to a roots table's JSON (`"mode_shapes": [{omega, points}, …]`).
pub fn add_mode_shapes(t: &mut Table, shapes: &[crate::model::beam::tmm::ModeShape]) {
    t.set_meta(
        "mode_shapes",
        serde_json::to_value(shapes).unwrap_or_default(),
    );
}

/// The element chain: index, length, μ, EI, and the station x0 of its base end.
pub fn elements_table(a: &BeamAnalysis) -> Table {
    let mut t = Table::new(
        format!("elements ({})", a.beam.elements().len()),
        &[
            ("element", ""),
            ("length", ""),
            ("mass_per_length", ""),
            ("ei", ""),
            ("x0", ""),
        ],
    );
    let mut x = 0.0;
    for (i, e) in a.beam.elements().iter().enumerate() {
        t.rows.push(vec![
            Cell::Int(i as i64 + 1),
            Cell::Num(e.length),
            Cell::Num(e.mass_per_length),
            Cell::Num(e.ei),
            Cell::Num(x),
        ]);
        x += e.length;
    }
    t
}

/// One mode shape: x, displacement, slope, moment, shear at every station.
pub fn shape_table(shape: &crate::model::beam::tmm::ModeShape, index: usize) -> Table {
    let mut t = Table::new(
        format!(
            "mode shape {} at {} rad/s",
            index + 1,
            crate::table::fmt_num(shape.omega)
        ),
        &[
            ("x", ""),
            ("displacement", ""),
            ("slope", ""),
            ("moment", ""),
            ("shear", ""),
            ("node", ""),
        ],
    );
    for p in &shape.points {
        t.rows.push(vec![
            Cell::Num(p.x),
            Cell::Num(p.displacement),
            Cell::Num(p.slope),
            Cell::Num(p.moment),
            Cell::Num(p.shear),
            Cell::Text(if p.node {
                format!("end {}", p.element + 1)
            } else {
                String::new()
            }),
        ]);
    }
    t
}
