//! Controllers for the linearized arm, u = K x (thesis convention: closed loop A + B K,
//! gain k_kj = K[k-1, j-1]), and the studies built on them. Each method is a pure function
//! from the model to a 2 × n gain matrix in the model's internal units (SI or
//! nondimensional; poles in rad/s or units of w_d).
//!
//! - [`grg`]: general rigid gains (thesis 3.4) and the rigid-diagonal variant (3.5).
//! - [`simon_mitter`]: recursive two-pole shifting (3.3).
//! - [`robust`]: multi-input pole placement with well-conditioned eigenvectors (KNV).
//! - [`lqr`]: continuous-time linear-quadratic regulator.
//! - [`sensitivity`]: modal analysis of any closed loop (3.2, 3.6): mode controllability,
//!   eigenvalue condition numbers, ∂λ/∂k, first-order "what if".
//! - [`sweep`]: root loci against a scenario parameter; formulation comparison.
//! - [`bandwidth`]: arm bandwidth (4.3) against the clamped-free frequency.
//! - [`failure`]: cross-joint gains cut alone and together (4.11).

pub mod bandwidth;
mod checks;
pub mod defaults;
mod error;
pub mod failure;
pub mod grg;
pub mod lqr;
pub mod robust;
pub mod sensitivity;
pub mod simon_mitter;
pub mod spec;
pub mod verify;

pub use error::{DesignError, RiccatiFailure, Shape};
pub use spec::{AngleFeedback, BaseKind, ControllerSpec, Method, RigidDesign, ShiftBase};
pub use verify::{MovedPole, Verification, VerifyKind};

use crate::model::arm::twolink::TwoLink;
use crate::units::UnitSystem;
use nalgebra::DMatrix;

/// A designed controller: its gains and what the design verified it achieved.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// u = K x, 2 × n, internal units.
    pub gains: DMatrix<f64>,
    /// The check of the result ([`verify`]); `None` for explicit gains (nothing was asked).
    pub verification: Option<Verification>,
}

/// The gain matrix of a resolved controller in internal units (SI or nondimensional);
/// `None` for the open loop. See [`design`], which this is without the verification.
pub fn controller(
    spec: &ControllerSpec,
    arm: &TwoLink,
) -> Result<Option<DMatrix<f64>>, DesignError> {
    Ok(design(spec, arm)?.map(|d| d.gains))
}

/// Design the controller of `spec` for `arm` and verify it ([`verify`]): a design whose
/// verification fails is an error ([`DesignError::VerificationFailed`]), so its gains are
/// never returned. `None` for the open loop. Simon-Mitter from base "none" on an arm whose
/// open loop has repeated poles (the rigid-body poles at the origin) first adds
/// [`simon_mitter::split_repeated`] with [`simon_mitter::DEFAULT_SPLIT`], as the thesis did
/// for Table 4.5; the split gains stay part of the returned K, and the verification lists
/// every pole that moved although no shift asked for it (`moved`) and says so (`note`).
pub fn design(spec: &ControllerSpec, arm: &TwoLink) -> Result<Option<Design>, DesignError> {
    let n = 2 * arm.dof();
    let done = |gains: DMatrix<f64>, v: Verification| {
        Ok(Some(Design {
            gains,
            verification: Some(v),
        }))
    };
    match spec {
        ControllerSpec::None => Ok(None),
        ControllerSpec::Gains(k) => Ok(Some(Design {
            gains: k.clone(),
            verification: None,
        })),
        ControllerSpec::Grg(r) | ControllerSpec::RigidDiagonal(r) => {
            let diagonal = matches!(spec, ControllerSpec::RigidDiagonal(_));
            let k = rigid_gains(arm, r, diagonal);
            let v = checks::rigid(arm, r, diagonal, &k)?.require(spec.method())?;
            done(k, v)
        }
        ControllerSpec::SimonMitter { base, shifts } => {
            let lin = arm.linearize_at_operating_point()?;
            let user_base = match base {
                ShiftBase::None => DMatrix::zeros(2, n),
                ShiftBase::Grg(r) => rigid_gains(arm, r, false),
                ShiftBase::Gains(k) => k.clone(),
            };
            let k0 = match base {
                ShiftBase::None => simon_mitter::split_if_repeated(
                    arm,
                    &lin.a,
                    &lin.b,
                    user_base.clone(),
                    simon_mitter::DEFAULT_SPLIT,
                )?,
                _ => user_base.clone(),
            };
            let split = k0 != user_base;
            let sm = simon_mitter::simon_mitter(&lin.a, &lin.b, &k0, shifts)?;
            let mut v = checks::simon_mitter(&lin, &user_base, &sm, split)?;
            let closed = crate::linalg::eigenvalues(&(&lin.a + &lin.b * &sm.gains))?;
            let amp = verify::amplification(&lin.a, &lin.b, &sm.gains, &closed)?;
            v.amplification = Some(amp);
            let v = v.require(Method::SimonMitter)?;
            verify::require_meaningful(Method::SimonMitter, amp, &sm.gains)?;
            done(sm.gains, v)
        }
        ControllerSpec::Robust { targets } => {
            checks::upper_half(targets)?;
            let lin = arm.linearize_at_operating_point()?;
            let r = robust::place(&lin.a, &lin.b, targets, robust::DEFAULT_SWEEPS)?;
            let closed = crate::linalg::eigenvalues(&(&lin.a + &lin.b * &r.gains))?;
            let mut v = Verification::poles(
                VerifyKind::Poles,
                "closed-loop poles of A + B K (flexible model) against control.targets".into(),
                targets,
                &closed,
            );
            let amp = verify::amplification(&lin.a, &lin.b, &r.gains, &closed)?;
            v.amplification = Some(amp);
            let v = v.require(Method::Robust)?;
            verify::require_meaningful(Method::Robust, amp, &r.gains)?;
            done(r.gains, v)
        }
        ControllerSpec::Lqr { q, r } => {
            let lin = arm.linearize_at_operating_point()?;
            let l = lqr::lqr(&lin.a, &lin.b, q, r)?;
            let v = Verification::riccati(
                "Riccati residual |A'P + PA - P B R^-1 B' P + Q|_F over |Q|_F + 2|A'P|_F + \
                 |P B R^-1 B' P|_F (flexible model)"
                    .into(),
                l.residual,
            )
            .require(Method::Lqr)?;
            done(l.gains, v)
        }
    }
}

/// The controller's gains written into `k` (2 × (4N+4)); false for the open loop. GRG and
/// rigid-diagonal designs allocate nothing (the locus fast path); the other methods design
/// as [`controller`] does and copy the result.
pub fn controller_into(
    spec: &ControllerSpec,
    arm: &TwoLink,
    k: &mut DMatrix<f64>,
) -> Result<bool, DesignError> {
    if let Some((r, diagonal)) = spec.rigid() {
        grg::rigid_gains_into(
            arm,
            r.omega,
            r.zeta,
            r.design_theta2,
            diagonal,
            r.feedback,
            k,
        );
        return Ok(true);
    }
    match controller(spec, arm)? {
        Some(g) => {
            k.copy_from(&g);
            Ok(true)
        }
        None => Ok(false),
    }
}

fn rigid_gains(arm: &TwoLink, r: &RigidDesign, diagonal: bool) -> DMatrix<f64> {
    grg::rigid_gains(arm, r.omega, r.zeta, r.design_theta2, diagonal, r.feedback)
}

/// Unit factor of gain column j (internal per source unit): angle columns carry torque per
/// radian, modal columns torque per length; rate columns the same per second.
pub fn gain_unit_factor(units: UnitSystem, dof: usize, j: usize) -> f64 {
    use crate::units::Dim;
    let torque = units.to_internal(Dim::Torque);
    if j % dof < 2 {
        torque
    } else {
        torque / units.to_internal(Dim::Length)
    }
}

/// The thesis's gain name `k{input}{state}`, 1-based (`k17`, `k110`).
pub fn gain_name(input: usize, state: usize) -> String {
    format!("k{}{}", input + 1, state + 1)
}

/// Parse a gain name `k{input}{state}` (input one digit, 1 or 2) into 0-based indices.
pub fn parse_gain_name(name: &str) -> Option<(usize, usize)> {
    let rest = name.strip_prefix('k')?;
    let (i, j) = rest.split_at_checked(1)?;
    let (i, j): (usize, usize) = (i.parse().ok()?, j.parse().ok()?);
    if i == 0 || j == 0 {
        None
    } else {
        Some((i - 1, j - 1))
    }
}
