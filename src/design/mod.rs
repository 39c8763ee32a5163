//! Controllers for the linearized arm, u = K x (thesis convention: closed loop A + B K,
//! gain k_kj = K[k-1, j-1]). Each method is a pure function from the model to a 2 × n gain
//! matrix in the model's internal units.
//!
//! - [`grg`]: general rigid gains (thesis 3.4) and the rigid-diagonal variant (3.5).

pub mod grg;

use crate::error::ModelError;
use crate::model::twolink::TwoLink;
use crate::scenario::{AngleFeedback, ControlSpec, Method, Scenario};
use crate::units::UnitSystem;
use nalgebra::DMatrix;

/// The gain matrix of a scenario's controller in internal units (SI or nondimensional);
/// `None` for method "none" or no [control] section.
pub fn controller(scenario: &Scenario, arm: &TwoLink) -> Result<Option<DMatrix<f64>>, ModelError> {
    let Some(c) = &scenario.control else {
        return Ok(None);
    };
    match c.method {
        Method::None => Ok(None),
        Method::Gains => Ok(Some(explicit_gains(c, arm, scenario.units)?)),
        Method::Grg | Method::RigidDiagonal => {
            let omega = pair(&c.omega, "control.omega")?;
            let zeta = pair(&c.zeta, "control.zeta")?;
            let theta2 = c
                .design_theta2
                .map(f64::to_radians)
                .unwrap_or(arm.params.theta2);
            let diagonal = c.method == Method::RigidDiagonal;
            let feedback = c.angle_feedback.unwrap_or(AngleFeedback::Flexible);
            Ok(Some(grg::rigid_gains(
                arm, omega, zeta, theta2, diagonal, feedback,
            )))
        }
        other => Err(ModelError::Unsupported(format!(
            "control method \"{}\" is not available in this version; use \"none\", \"gains\", \
             \"grg\" or \"rigid-diagonal\"",
            other.name()
        ))),
    }
}

fn pair(v: &Option<Vec<f64>>, key: &str) -> Result<[f64; 2], ModelError> {
    match v.as_deref() {
        Some([a, b]) => Ok([*a, *b]),
        _ => Err(ModelError::Missing(format!("{key} needs two values"))),
    }
}

/// Unit factor of gain column j (internal per source unit): angle columns carry torque per
/// radian, modal columns torque per length; rate columns the same per second.
pub fn gain_unit_factor(units: UnitSystem, dof: usize, j: usize) -> f64 {
    if units != UnitSystem::English {
        return 1.0;
    }
    let pos = j % dof;
    let torque = crate::units::LBF * crate::units::FT;
    if pos < 2 {
        torque
    } else {
        torque / crate::units::FT
    }
}

fn explicit_gains(
    c: &ControlSpec,
    arm: &TwoLink,
    units: UnitSystem,
) -> Result<DMatrix<f64>, ModelError> {
    let n = 2 * arm.dof();
    let rows = c
        .gains
        .as_ref()
        .ok_or_else(|| ModelError::Missing("control.gains".into()))?;
    if rows.len() != 2 || rows.iter().any(|r| r.len() != n) {
        return Err(ModelError::Missing(format!(
            "control.gains must be 2 x {n}"
        )));
    }
    Ok(DMatrix::from_fn(2, n, |i, j| {
        rows[i][j] * gain_unit_factor(units, arm.dof(), j)
    }))
}
