//! Results shared by the CLI and the workbench: a scenario resolved into its model, its
//! linearization, its controller and the open- and closed-loop poles, and the tables that
//! show them. Frequencies are in rad/s (nondimensional scenarios: units of w_d).

use crate::design;
use crate::error::ModelError;
use crate::linalg::{self, C64};
use crate::model::arm::ArmParams;
use crate::model::twolink::{Linear, TwoLink};
use crate::scenario::Scenario;
use crate::table::{Cell, Table};
use nalgebra::DMatrix;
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
    (0..values.len())
        .map(|i| crate::design::pole_at(values, i))
        .collect()
}

/// Indices (0-based) of the dominant poles: the two lowest-magnitude poles with positive
/// imaginary part, and any real pole of smaller magnitude than the second of them.
pub fn dominant(values: &[C64]) -> Vec<usize> {
    dominant_indices(values).collect()
}

/// The indices of [`dominant`], ascending, without allocating.
pub fn dominant_indices(values: &[C64]) -> impl Iterator<Item = usize> + '_ {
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

/// A scenario resolved into everything the pole views need.
#[derive(Debug, Clone)]
pub struct ArmAnalysis {
    /// Resolved parameters.
    pub params: ArmParams,
    /// The model.
    pub arm: TwoLink,
    /// Linearization at the operating point.
    pub linear: Linear,
    /// Controller gains (internal units), if any.
    pub gains: Option<DMatrix<f64>>,
    /// Sorted open-loop eigenvalues.
    pub open: Vec<C64>,
    /// Sorted closed-loop eigenvalues, with a controller.
    pub closed: Option<Vec<C64>>,
}

impl ArmAnalysis {
    /// Build the model, linearize, design and compute the poles.
    pub fn new(scenario: &Scenario) -> Result<ArmAnalysis, ModelError> {
        let params = scenario.arm_params()?;
        let arm = TwoLink::new(params.clone());
        let linear = arm.linearize_at_operating_point()?;
        let gains = design::controller(scenario, &arm)?;
        let open = linalg::eigenvalues(&linear.a)?;
        let closed = match &gains {
            Some(k) => Some(linalg::eigenvalues(&(&linear.a + &linear.b * k))?),
            None => None,
        };
        Ok(ArmAnalysis {
            params,
            arm,
            linear,
            gains,
            open,
            closed,
        })
    }

    /// The poles of a loop; closed falls back to an error without a controller.
    pub fn poles(&self, which: Loop) -> Result<&[C64], ModelError> {
        match which {
            Loop::Open => Ok(&self.open),
            Loop::Closed => self.closed.as_deref().ok_or_else(|| {
                ModelError::Missing(
                    "the scenario has no controller: use --loop open or add a [control] section"
                        .into(),
                )
            }),
        }
    }
}

/// The pole table: index, Re, Im, |λ|, ζ, and a mark on the dominant poles.
pub fn pole_table(scenario: &Scenario, values: &[C64], which: Loop, formulation: &str) -> Table {
    let unit = if scenario.units == crate::units::UnitSystem::Nondimensional {
        "w_d"
    } else {
        "rad/s"
    };
    let mut t = Table::new(
        format!(
            "{} poles: {} ({}, {})",
            which.name(),
            scenario.name,
            scenario.units.name(),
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
    );
    let dom = dominant(values);
    for (i, p) in pole_rows(values).into_iter().enumerate() {
        t.rows.push(vec![
            Cell::Int(p.index as i64),
            Cell::Num(p.re),
            Cell::Num(p.im),
            Cell::Num(p.magnitude),
            p.damping.map(Cell::Num).unwrap_or(Cell::Empty),
            Cell::Text(if dom.contains(&i) {
                "*".into()
            } else {
                String::new()
            }),
        ]);
    }
    t
}

/// A short name of the formulation for titles: the preset or "custom".
pub fn formulation_label(params: &ArmParams) -> String {
    params
        .formulation
        .preset_name()
        .unwrap_or("custom formulation")
        .to_string()
}

/// Central finite difference of the eigenvalue of A + B K nearest `lambda` with respect to
/// K[input, state]: the independent check shown beside each analytic sensitivity `s`. The
/// step moves the pole by about 1e-3·|λ| (h = 1e-3·|λ|/|s|, at least 1e-9·max(1, |k|)):
/// eigenvalues carry round-off of order ε‖A‖κ, which in SI units (‖A‖ ~ ω_max²) swamps a
/// step of 1e-6·|k|; with this step the check is good to ~1e-3 relative in any units.
pub fn finite_difference(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
    lambda: C64,
    input: usize,
    state: usize,
    analytic: C64,
) -> Result<C64, ModelError> {
    let floor = 1e-9 * k[(input, state)].abs().max(1.0);
    let h = if analytic.norm() > 0.0 {
        (1e-3 * lambda.norm().max(1e-12) / analytic.norm()).max(floor)
    } else {
        1e-6 * k[(input, state)].abs().max(1.0)
    };
    let near = |delta: f64| -> Result<C64, ModelError> {
        let mut kk = k.clone();
        kk[(input, state)] += delta;
        let vals = linalg::eigenvalues(&(a + b * &kk))?;
        Ok(vals
            .into_iter()
            .min_by(|x, y| (x - lambda).norm().total_cmp(&(y - lambda).norm()))
            .unwrap_or(lambda))
    };
    Ok((near(h)? - near(-h)?) / (2.0 * h))
}
