//! Spectra as results: the pole-table row ([`Pole`]), the dominant-pole rule, the largest
//! real part, and the pole table every face shows (spec/cli.md `poles`). Below `design`
//! and `analysis`, which both use it. Frequencies in rad/s (nondimensional: units of w_d).

use crate::linalg::C64;
use crate::table::{Cell, JsonLayout, Table};
use crate::units::UnitSystem;
use serde::Serialize;

/// Which loop a pole table shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Loop {
    /// A.
    Open,
    /// A + B K.
    Closed,
}

impl Loop {
    /// "open" / "closed".
    pub fn name(&self) -> &'static str {
        match self {
            Loop::Open => "open",
            Loop::Closed => "closed",
        }
    }
}

/// One row of a pole table (spec/cli.md JSON shape).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pole {
    /// 1-based position in the sorted table.
    pub index: usize,
    /// Real part [rad/s].
    pub re: f64,
    /// Imaginary part [rad/s].
    pub im: f64,
    /// |λ| [rad/s].
    pub magnitude: f64,
    /// ζ = −re/|λ|; None at the origin.
    pub damping: Option<f64>,
}

/// Rows for sorted eigenvalues.
pub fn pole_rows(values: &[C64]) -> Vec<Pole> {
    (0..values.len()).map(|i| pole_at(values, i)).collect()
}

/// Indices (0-based) of the dominant poles: the two lowest-magnitude poles with positive
/// imaginary part, and any real pole of smaller magnitude than the second of them.
pub fn dominant(values: &[C64]) -> Vec<usize> {
    dominant_indices(values).collect()
}

/// The indices of [`dominant`], ascending, without allocating.
fn dominant_indices(values: &[C64]) -> impl Iterator<Item = usize> + '_ {
    let mut complex = [usize::MAX; 2];
    let mut found = 0;
    for (i, z) in values.iter().enumerate() {
        if found < 2 && z.im > 0.0 {
            complex[found] = i;
            found += 1;
        }
    }
    let limit = if found > 0 {
        values[complex[found - 1]].norm()
    } else {
        f64::INFINITY
    };
    (0..values.len()).filter(move |&i| {
        complex[..found].contains(&i) || (values[i].im == 0.0 && values[i].norm() < limit)
    })
}

/// The pole-table row of eigenvalue `i` (0-based) of a sorted spectrum (index 1-based).
pub fn pole_at(values: &[C64], i: usize) -> Pole {
    let z = values[i];
    let mag = z.norm();
    Pole {
        index: i + 1,
        re: z.re + 0.0,
        im: z.im + 0.0,
        magnitude: mag,
        damping: if mag > 0.0 {
            Some(-z.re / mag + 0.0)
        } else {
            None
        },
    }
}

/// The dominant poles (analysis::dominant) of a sorted spectrum as table rows.
pub fn dominant_rows(values: &[C64]) -> Vec<Pole> {
    dominant_indices(values)
        .map(|i| pole_at(values, i))
        .collect()
}

/// Largest real part of a spectrum (−∞ when empty).
pub fn max_re(values: &[C64]) -> f64 {
    values
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The pole table: index, Re, Im, |λ|, ζ, and a mark on the dominant poles. JSON:
/// `{"scenario", "units", "loop", "formulation", "poles": [{index, re, im, magnitude,
/// damping, dominant}, …]}`.
pub fn pole_table(
    name: &str,
    units: UnitSystem,
    values: &[C64],
    which: Loop,
    formulation: &str,
) -> Table {
    let unit = if units == UnitSystem::Nondimensional {
        "w_d"
    } else {
        "rad/s"
    };
    let mut t = Table::new(
        format!(
            "{} poles: {} ({}, {})",
            which.name(),
            name,
            units.name(),
            formulation
        ),
        &[
            ("index", ""),
            ("re", unit),
            ("im", unit),
            ("magnitude", unit),
            ("damping", ""),
            ("dominant", ""),
        ],
    )
    .with_layout(JsonLayout::Records { key: "poles" });
    t.set_meta("scenario", name);
    t.set_meta("units", units.name());
    t.set_meta("loop", which.name());
    t.set_meta("formulation", formulation);
    let dom = dominant(values);
    for (i, p) in pole_rows(values).into_iter().enumerate() {
        t.rows.push(vec![
            Cell::Int(p.index as i64),
            Cell::Num(p.re),
            Cell::Num(p.im),
            Cell::Num(p.magnitude),
            p.damping.map(Cell::Num).unwrap_or(Cell::Empty),
            Cell::Flag(dom.contains(&i)),
        ]);
    }
    t
}

/// A spectrum's verdict: every pole strictly in the left half-plane, some on the imaginary
/// axis (to the tolerance of [`stability`]), or some in the right half-plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Stability {
    /// max Re < −tol: asymptotically stable.
    Stable,
    /// |max Re| ≤ tol: poles on the imaginary axis (rigid-body modes, undamped modes).
    Marginal,
    /// max Re > tol: at least one pole in the right half-plane.
    Unstable,
}

impl Stability {
    /// "stable", "marginal", "UNSTABLE" (capitals: the word a user must not miss).
    pub fn word(&self) -> &'static str {
        match self {
            Stability::Stable => "stable",
            Stability::Marginal => "marginal",
            Stability::Unstable => "UNSTABLE",
        }
    }
}

/// The tolerance on real parts [same unit as the poles] below which a pole counts as on the
/// imaginary axis: 1e-7 of the largest |λ| (at least 1e-7 · 1). Eigenvalues of a backward
/// stable solver carry an error ε‖A‖ ≈ 1e-16 ‖A‖ for simple poles, but the double pole of a
/// rigid-body mode (a 2x2 Jordan block) splits by √(ε‖A‖) ≈ 1e-8 ‖A‖: 1e-7 covers both with a
/// margin of 10 and is far below any damping a design asks for.
pub fn axis_tolerance(values: &[C64]) -> f64 {
    1e-7 * values.iter().map(|z| z.norm()).fold(1.0, f64::max)
}

/// The verdict on a spectrum ([`Stability`]) with [`axis_tolerance`]; an empty spectrum is
/// stable, a non-finite pole unstable.
pub fn stability(values: &[C64]) -> Stability {
    if values
        .iter()
        .any(|z| !z.re.is_finite() || !z.im.is_finite())
    {
        return Stability::Unstable;
    }
    let tol = axis_tolerance(values);
    let m = max_re(values);
    if m > tol {
        Stability::Unstable
    } else if m >= -tol {
        Stability::Marginal
    } else {
        Stability::Stable
    }
}

/// True when pole `z` of a spectrum with tolerance `tol` ([`axis_tolerance`]) is in the
/// right half-plane (the poles tables and plots mark it).
pub fn is_rhp(z: C64, tol: f64) -> bool {
    z.re > tol || !z.re.is_finite()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> C64 {
        C64::new(re, im)
    }

    /// A rigid-body mode is a 2x2 Jordan block at 0; an eigen solver returns it split by
    /// about √(ε‖A‖): still marginal, not unstable. A damped pair is stable, a pole at +1e-3
    /// of a spectrum of size 100 is unstable (1e-5 of the scale, above the 1e-7 tolerance).
    #[test]
    fn the_verdict_tolerates_the_split_of_a_jordan_block_only() {
        let split = (f64::EPSILON * 100.0).sqrt();
        let rigid = [
            c(split, 0.0),
            c(-split, 0.0),
            c(-1.0, 100.0),
            c(-1.0, -100.0),
        ];
        assert_eq!(stability(&rigid), Stability::Marginal);
        let damped = [c(-0.5, 2.0), c(-0.5, -2.0), c(-3.0, 0.0)];
        assert_eq!(stability(&damped), Stability::Stable);
        let slow = [c(1e-3, 0.0), c(-1.0, 100.0), c(-1.0, -100.0)];
        assert_eq!(stability(&slow), Stability::Unstable);
        assert!(is_rhp(c(1e-3, 0.0), axis_tolerance(&slow)));
        assert!(!is_rhp(c(split, 0.0), axis_tolerance(&rigid)));
        assert_eq!(stability(&[c(f64::NAN, 0.0)]), Stability::Unstable);
        assert_eq!(stability(&[]), Stability::Stable);
    }
}
