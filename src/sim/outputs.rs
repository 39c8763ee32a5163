//! Simulation outputs (Maizza-Neto 1974, ch. V; columns of spec/cli.md `simulate`):
//! `t, theta1, theta2, q11.., theta1_dot.., tau1, tau2, tip_x, tip_y,
//! end_point_deflection, energy`, then the extra columns `h1, h2, nonlinear_share`.
//!
//! Definitions (kinematics of sec. 2.1: link 1's root tangent at angle θ1 from the inertial
//! X axis, link 2's root tangent at ψ = θ1 + θ2, deflections u normal to the root tangents):
//! - tip (X, Y) = R(θ1) (l1, u1E) + R(ψ) (l2, u2E), the end O_3 of link 2 (not the payload's
//!   centre of mass);
//! - end_point_deflection: the thesis's O_p O_3, the distance from the tip of the rigid arm
//!   with the same θ1, θ2, i.e. |R(θ1)(0, u1E) + R(ψ)(0, u2E)|, signed by its component
//!   along link 2's normal R(ψ)(0, 1);
//! - energy: kinetic + potential (elastic + gravity) of the model simulated (the nonlinear
//!   T + V, or the linear model's quadratic forms about the operating point);
//! - h1, h2: the velocity (Coriolis/centrifugal) generalized forces on θ1, θ2, the thesis's
//!   nonlinear components F of eq. 2.36 (Fig. 5.8d), evaluated along the trajectory;
//! - nonlinear_share = |h_θ| / (|h_θ| + |τ|) (Euclidean norms over the two joints);
//! - tau1, tau2: the torques applied, from the torque law, or with a prescribed input the
//!   torques the prescribed motion needs (the constraints' Lagrange multipliers,
//!   [`super::prescribed`]).
//!
//! Units: time in the scenario's time unit; angles in degrees and angular rates in degrees
//! per time unit; lengths, torques and energies in the scenario's units (SI for `si`,
//! ft / lbf ft / ft lbf for `english`, nondimensional as given).

use super::SimError;
use super::control::Control;
use super::eom::Eom;
use super::plan::{Integrator, Model, SimPlan};
use super::trajectory::SimStats;
use crate::analysis::ArmAnalysis;
use crate::model::arm::twolink::TwoLink;
use crate::units::UnitSystem;
use nalgebra::DVector;

/// One output column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Name, as in the CSV header.
    pub name: String,
    /// Unit symbol ("deg", "m", "N m", …; empty for nondimensional).
    pub unit: String,
}

/// The time response: named columns and one row per output time.
#[derive(Debug, Clone, PartialEq)]
pub struct SimResult {
    /// Columns, `t` first.
    pub columns: Vec<Column>,
    /// Rows of values in the columns' units.
    pub rows: Vec<Vec<f64>>,
    /// Work counts.
    pub stats: SimStats,
    /// Short description of model and integrator, for titles ("nonlinear, rk4 dt = …").
    pub label: String,
}

impl SimResult {
    /// Index of a column by name.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c.name == name)
    }

    /// A column's values by name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.index(name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }

    /// (t, value) pairs of a column, for plotting.
    pub fn series(&self, name: &str) -> Option<Vec<(f64, f64)>> {
        let i = self.index(name)?;
        Some(self.rows.iter().map(|r| (r[0], r[i])).collect())
    }

    /// The column names, for a CSV header.
    pub fn header(&self) -> Vec<&str> {
        self.columns.iter().map(|c| c.name.as_str()).collect()
    }

    /// Peak nonlinear share: max_t |h_θ| / max_t |τ| (the two curves of Figs. 5.8b/5.8d
    /// compared at their peaks); `None` when no torque acts.
    pub fn nonlinear_share_peak(&self) -> Option<f64> {
        let (h1, h2) = (self.column("h1")?, self.column("h2")?);
        let (t1, t2) = (self.column("tau1")?, self.column("tau2")?);
        let hmax = h1
            .iter()
            .zip(&h2)
            .map(|(a, b)| a.hypot(*b))
            .fold(0.0, f64::max);
        let tmax = t1
            .iter()
            .zip(&t2)
            .map(|(a, b)| a.hypot(*b))
            .fold(0.0, f64::max);
        (tmax > 0.0).then_some(hmax / tmax)
    }
}

/// Settling time: the earliest sample time after which |y − target| ≤ band for every later
/// sample; `None` if the last sample is outside the band (not settled in the record).
pub fn settling_time(t: &[f64], y: &[f64], target: f64, band: f64) -> Option<f64> {
    let last_out = y.iter().rposition(|v| (v - target).abs() > band);
    match last_out {
        None => t.first().copied(),
        Some(i) if i + 1 < t.len() => Some(t[i + 1]),
        Some(_) => None,
    }
}

/// Overshoot as a fraction of the travel |target − start|: the largest excursion of y beyond
/// the target in the direction of motion (0 when y never passes the target).
pub fn overshoot(y: &[f64], start: f64, target: f64) -> f64 {
    let travel = target - start;
    if travel == 0.0 {
        return 0.0;
    }
    let s = travel.signum();
    let beyond = y.iter().map(|v| s * (v - target)).fold(0.0, f64::max);
    beyond / travel.abs()
}

/// Tip position (X, Y) and the signed end-point deflection, internal units.
pub fn tip(arm: &TwoLink, xi: &[f64]) -> (f64, f64, f64) {
    let n = arm.params.modes_per_link;
    let [k1, k2] = &arm.links;
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let u1 = dot(&k1.tip, &xi[2..2 + n]);
    let u2 = dot(&k2.tip, &xi[2 + n..2 + 2 * n]);
    let (l1, l2) = (arm.params.links[0].length, arm.params.links[1].length);
    let (s1, c1) = xi[0].sin_cos();
    let (sp, cp) = (xi[0] + xi[1]).sin_cos();
    let rot = |s: f64, c: f64, x: f64, y: f64| (c * x - s * y, s * x + c * y);
    let (ex, ey) = rot(s1, c1, l1, u1);
    let (tx, ty) = rot(sp, cp, l2, u2);
    let (dx1, dy1) = rot(s1, c1, 0.0, u1);
    let (dx2, dy2) = rot(sp, cp, 0.0, u2);
    let (dx, dy) = (dx1 + dx2, dy1 + dy2);
    let normal = -sp * dx + cp * dy;
    let d = dx.hypot(dy);
    (ex + tx, ey + ty, if normal < 0.0 { -d } else { d })
}

/// Unit symbols and output factors (internal → output) of the scenario's unit system.
struct OutUnits {
    time: &'static str,
    length: (&'static str, f64),
    torque: (&'static str, f64),
    energy: (&'static str, f64),
}

fn out_units(units: UnitSystem) -> OutUnits {
    use crate::units::Dim;
    let of = |d: Dim| (d.symbol(units), 1.0 / units.to_internal(d));
    OutUnits {
        time: Dim::Time.symbol(units),
        length: of(Dim::Length),
        torque: of(Dim::Torque),
        energy: of(Dim::Energy),
    }
}

/// The output columns of a run (`t`, the states, then the derived columns).
pub(crate) fn columns(analysis: &ArmAnalysis, plan: &SimPlan, dof: usize) -> Vec<Column> {
    let names = analysis.params.state_names();
    let u = out_units(plan.units);
    let rate = |s: &str| {
        if u.time == "s" {
            format!("{s}/s")
        } else {
            format!("{s} w_d")
        }
    };
    let mut columns = vec![Column {
        name: "t".into(),
        unit: u.time.into(),
    }];
    for (i, nm) in names.iter().enumerate() {
        let base = if i % dof < 2 { "deg" } else { u.length.0 };
        let unit = if i < dof {
            base.to_string()
        } else {
            rate(base)
        };
        columns.push(Column {
            name: nm.clone(),
            unit,
        });
    }
    for (nm, unit) in [
        ("tau1", u.torque.0),
        ("tau2", u.torque.0),
        ("tip_x", u.length.0),
        ("tip_y", u.length.0),
        ("end_point_deflection", u.length.0),
        ("energy", u.energy.0),
        ("h1", u.torque.0),
        ("h2", u.torque.0),
        ("nonlinear_share", ""),
    ] {
        columns.push(Column {
            name: nm.into(),
            unit: unit.into(),
        });
    }
    columns
}

/// The run's short description ("nonlinear, rk4 dt = …").
pub(crate) fn label(plan: &SimPlan) -> String {
    let label = match plan.integrator {
        Integrator::Rk4 => format!("rk4 dt = {}", plan.dt),
        Integrator::Exact => format!("exact, output every {}", plan.dt),
        i => format!("{} rtol = {:e}", i.name(), plan.rtol),
    };
    format!(
        "{}, {}",
        if plan.model == Model::Nonlinear {
            "nonlinear"
        } else {
            "linear"
        },
        label
    )
}

/// One output row from the integrated state `s` (absolute, or deviations for the linear
/// model) at time t, into `row` (cleared first), with the joint torques `tau` when given
/// (a prescribed run's constraint torques), else those of the torque law; a value that is not finite is an error
/// naming its column, so no run ever reports NaN or inf.
#[allow(
    clippy::too_many_arguments,
    reason = "the row's inputs: model, plan, torque law, names, the state and the buffers"
)]
pub(crate) fn row_into(
    eom: &Eom,
    analysis: &ArmAnalysis,
    plan: &SimPlan,
    control: &Control,
    tau: Option<[f64; 2]>,
    columns: &[Column],
    t: f64,
    s: &[f64],
    x: &mut Vec<f64>,
    row: &mut Vec<f64>,
) -> Result<(), SimError> {
    let dof = eom.dof();
    let u = out_units(plan.units);
    let lin = &analysis.linear;
    x.clear();
    match plan.model {
        Model::Nonlinear => x.extend_from_slice(s),
        Model::Linear => x.extend(
            s.iter()
                .enumerate()
                .map(|(i, v)| if i < dof { v + control.op[i] } else { *v }),
        ),
    }
    let tau = tau.unwrap_or_else(|| control.torque(&eom.arm, t, x));
    let (xi, v) = x.split_at(dof);
    let energy = match plan.model {
        Model::Nonlinear => eom.energy(xi, v),
        Model::Linear => {
            let d = DVector::from_column_slice(&s[..dof]);
            let w = DVector::from_column_slice(&s[dof..]);
            0.5 * w.dot(&(&lin.mass * &w)) + 0.5 * d.dot(&(&lin.stiffness * &d))
        }
    };
    let h = eom.velocity_terms(xi, v);
    let (tx, ty, dev) = tip(&eom.arm, xi);
    row.clear();
    row.push(t);
    for (i, val) in x.iter().enumerate() {
        row.push(if i % dof < 2 {
            val.to_degrees()
        } else {
            val * u.length.1
        });
    }
    let hn = h[0].hypot(h[1]);
    let tn = tau[0].hypot(tau[1]);
    let share = if hn + tn > 0.0 { hn / (hn + tn) } else { 0.0 };
    row.extend([
        tau[0] * u.torque.1,
        tau[1] * u.torque.1,
        tx * u.length.1,
        ty * u.length.1,
        dev * u.length.1,
        energy * u.energy.1,
        h[0] * u.torque.1,
        h[1] * u.torque.1,
        share,
    ]);
    if let Some(j) = row.iter().position(|v| !v.is_finite()) {
        return Err(SimError::NotFinite {
            column: columns.get(j).map(|c| c.name.clone()).unwrap_or_default(),
            t,
        });
    }
    Ok(())
}
