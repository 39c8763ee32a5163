//! A resolved beam chain (Girvin 1992) searched for its poles and zeros, and the tables that show them: roots with z/p1 and the interleaving
//! pattern, the element chain, mode shapes. Frequencies in rad/s (in the units of the file:
//! "consistent" reproduces the thesis's numbers, whose mass density is a weight density).

use crate::model::beam::chain::{BeamChain, SearchRange};
use crate::model::beam::tmm::{Beam, BeamError, Boundary, RootKind, RootSet};
use crate::table::{Cell, JsonLayout, Table};
use crate::units::UnitSystem;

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

/// The default search range: from 0 to the frequency where the total wave phase R√ω
/// reaches 10.5π, i.e. about the first ten poles and zeros.
fn default_range(beam: &Beam) -> (f64, f64) {
    let r = beam.phase_coefficient();
    (0.0, (10.5 * std::f64::consts::PI / r).powi(2))
}

/// Search a resolved beam for its poles, zeros and collocated zeros (each in the chain's
/// search range, or the default range of about ten roots).
pub fn analyze(chain: &BeamChain) -> Result<BeamAnalysis, BeamError> {
    let beam = chain.beam.clone();
    let (lo, hi) = default_range(&beam);
    let range = |r: Option<SearchRange>| r.map(|r| (r.from, r.to)).unwrap_or((lo, hi));
    let (pf, pt) = range(chain.poles);
    let (zf, zt) = range(chain.zeros);
    let poles = beam.roots(RootKind::Poles, pf, pt)?;
    let has_zeros = matches!(
        beam.boundary(),
        Boundary::PinnedFree | Boundary::ClampedFree
    );
    let zeros = if has_zeros {
        Some(beam.roots(RootKind::Zeros, zf, zt)?)
    } else {
        None
    };
    let collocated = if has_zeros {
        Some(beam.roots(RootKind::CollocatedZeros, pf, pt)?)
    } else {
        None
    };
    Ok(BeamAnalysis {
        beam,
        poles,
        zeros,
        collocated,
    })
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
