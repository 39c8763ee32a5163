//! The per-method checks behind [`super::design`]: the rigid model's poles of a GRG or
//! rigid-diagonal design, the targets and the unasked-for moves of a Simon-Mitter design,
//! and the upper-half-plane rule of robust targets. Units: poles in rad/s (w_d).

use super::simon_mitter::SimonMitter;
use super::verify::{self, POLE_TOL, Verification, VerifyKind};
use super::{DesignError, RigidDesign};
use crate::linalg::{self, C64};
use crate::model::arm::rigid::RigidArm;
use crate::model::arm::twolink::{Linear, TwoLink};
use nalgebra::{DMatrix, Matrix2};

/// Tolerance of the rigid-model check. GRG's formula is exact, so its poles are what the
/// rigid closed loop's eigenvalues give to round-off, except for a critically damped
/// request (ζ = 1), a defective double pole that round-off splits by √ε ≈ 1.5e-8: 1e-6 keeps
/// that case and still refuses any gains that do not give the requested ω, ζ.
pub const RIGID_TOL: f64 = 1e-6;

/// The requested poles of a rigid design: s² + 2ζω s + ω² = 0 for each joint.
pub fn rigid_targets(r: &RigidDesign) -> Vec<C64> {
    let mut out = Vec::with_capacity(4);
    for i in 0..2 {
        let (w, z) = (r.omega[i], r.zeta[i]);
        if z < 1.0 {
            let im = w * (1.0 - z * z).sqrt();
            out.push(C64::new(-z * w, im));
            out.push(C64::new(-z * w, -im));
        } else {
            let d = w * (z * z - 1.0).sqrt();
            out.push(C64::new(-z * w + d, 0.0));
            out.push(C64::new(-z * w - d, 0.0));
        }
    }
    out
}

/// GRG / rigid-diagonal: the poles of the rigid model the design is made on (J, K_g at
/// θ2 = design_theta2; their diagonals for rigid-diagonal) closed by the gains' θ and
/// θ-rate columns, J θ̈ + K_g θ = K_θ θ + K_θ' θ', against −ζω ± jω√(1−ζ²).
pub fn rigid(
    arm: &TwoLink,
    r: &RigidDesign,
    diagonal: bool,
    k: &DMatrix<f64>,
) -> Result<Verification, DesignError> {
    let rigid = RigidArm::of(arm, arm.params.theta1, r.design_theta2);
    let (mut j, mut kg) = (rigid.inertia, rigid.gravity_stiffness);
    if diagonal {
        j = Matrix2::new(j[(0, 0)], 0.0, 0.0, j[(1, 1)]);
        kg = Matrix2::new(kg[(0, 0)], 0.0, 0.0, kg[(1, 1)]);
    }
    let jinv = j.try_inverse().ok_or(DesignError::Singular {
        what: "the rigid inertia J",
    })?;
    let dof = arm.dof();
    let kt = Matrix2::new(k[(0, 0)], k[(0, 1)], k[(1, 0)], k[(1, 1)]);
    let ktd = Matrix2::new(k[(0, dof)], k[(0, dof + 1)], k[(1, dof)], k[(1, dof + 1)]);
    let m = jinv * (kt - kg);
    let d = jinv * ktd;
    let mut a = DMatrix::zeros(4, 4);
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    for r in 0..2 {
        for c in 0..2 {
            a[(2 + r, c)] = m[(r, c)];
            a[(2 + r, 2 + c)] = d[(r, c)];
        }
    }
    let closed = linalg::eigenvalues(&a)?;
    let model = format!(
        "closed-loop poles of the rigid model{} at theta2 = {} deg (control.design_theta2), \
         the model the design is made on, against -zeta*omega +- j*omega*sqrt(1-zeta^2); \
         the flexible model's poles are not targets",
        if diagonal {
            " with J and K_g cut to their diagonals"
        } else {
            ""
        },
        crate::table::fmt_num(r.design_theta2.to_degrees())
    );
    let mut v = Verification::poles(VerifyKind::RigidPoles, model, &rigid_targets(r), &closed);
    v.tolerance = RIGID_TOL;
    v.ok = v.residual.is_finite() && v.residual <= RIGID_TOL;
    Ok(v)
}

/// Simon-Mitter: every shift's targets that no later shift moves again, against the final
/// closed loop; and the poles no shift asked to move, against the loop of the user's base
/// (the open loop for base "none").
pub fn simon_mitter(
    lin: &Linear,
    user_base: &DMatrix<f64>,
    sm: &SimonMitter,
    split: bool,
) -> Result<Verification, DesignError> {
    let mut requested: Vec<C64> = Vec::new();
    for step in &sm.steps {
        for moved in step.moved {
            let (hit, d) = verify::match_poles(&[moved], &requested);
            if d <= 1e-6
                && let Some(&i) = hit.first()
            {
                requested.remove(i);
            }
        }
        requested.extend(step.targets);
    }
    let closed = linalg::eigenvalues(&(&lin.a + &lin.b * &sm.gains))?;
    let before = linalg::eigenvalues(&(&lin.a + &lin.b * user_base))?;
    let mut v = Verification::poles(
        VerifyKind::Poles,
        "closed-loop poles of A + B K (flexible model) against every shift target".into(),
        &requested,
        &closed,
    );
    v.moved = verify::moved_poles(&before, &closed, &requested, POLE_TOL);
    let [w1, w2] = super::simon_mitter::DEFAULT_SPLIT;
    v.note = Some(if split {
        format!(
            "base \"none\": the open loop's repeated rigid-body poles were split first by a \
             rigid stiffness feedback K_T = -J diag({w1}^2, {w2}^2) on theta1, theta2 (part of \
             K); 'moved' compares the poles no shift targets with the open loop"
        )
    } else {
        "'moved' compares the poles no shift targets with the base loop".into()
    });
    Ok(v)
}

/// Robust targets as resolved keep the file's order, each complex target followed by its
/// conjugate: a complex target given with im < 0 is refused (exit 1) with its key.
pub fn upper_half(targets: &[C64]) -> Result<(), DesignError> {
    let (mut i, mut index) = (0, 0);
    while i < targets.len() {
        let t = targets[i];
        if t.im < 0.0 {
            return Err(DesignError::TargetBelowAxis {
                key: format!("control.targets[{index}]"),
                re: t.re,
                im: t.im,
            });
        }
        i += if t.im == 0.0 { 1 } else { 2 };
        index += 1;
    }
    Ok(())
}
