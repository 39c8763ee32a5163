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
pub mod failure;
pub mod grg;
pub mod lqr;
pub mod robust;
pub mod sensitivity;
pub mod simon_mitter;
pub mod sweep;

use crate::analysis::Pole;
use crate::error::{ModelError, ScenarioError};
use crate::linalg::{C64, LinalgError};
use crate::model::twolink::TwoLink;
use crate::scenario::{AngleFeedback, Base, ControlSpec, Method, QWeight, Scenario};
use crate::units::UnitSystem;
use nalgebra::DMatrix;
use thiserror::Error;

/// Failures of a design method or study. Converts into [`ModelError`] (design-specific
/// variants become `ModelError::Unsupported` with the same message).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DesignError {
    /// The spectrum has repeated (or defective) eigenvalues: modal methods need distinct ones.
    #[error(
        "repeated or defective eigenvalues {poles}: the Simon-Mitter shift needs distinct poles; \
         start from a controller that separates them (base = \"grg\") or split them first with \
         a small rigid feedback (simon_mitter::split_repeated)"
    )]
    RepeatedPoles {
        /// The coinciding eigenvalues, formatted.
        poles: String,
    },
    /// No eigenvalue of the requested kind near the given value.
    #[error("no {kind} pole to shift near {near}")]
    NoSuchPole {
        /// "complex" or "real".
        kind: &'static str,
        /// The value asked for.
        near: String,
    },
    /// The pair cannot be moved along the chosen input direction.
    #[error("the pole pair {pair} is not controllable along g0 (|p·g0| = {value:.3e})")]
    Uncontrollable {
        /// The pair, formatted.
        pair: String,
        /// The smaller of |p1·g0|, |p2·g0|.
        value: f64,
    },
    /// Inputs of the wrong size or kind (message names the key and what is expected).
    #[error("{0}")]
    BadInput(String),
    /// The Riccati equation has no stabilizing solution.
    #[error("the Riccati equation has no stabilizing solution: {0}")]
    NoStabilizingSolution(String),
    /// A study was stopped through its cancellation flag.
    #[error("cancelled")]
    Cancelled,
    /// A model failure.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A bad override in a study.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A linear-algebra failure.
    #[error(transparent)]
    Linalg(#[from] LinalgError),
}

impl From<DesignError> for ModelError {
    fn from(e: DesignError) -> ModelError {
        match e {
            DesignError::Model(m) => m,
            DesignError::Linalg(l) => ModelError::Linalg(l),
            other => ModelError::Unsupported(other.to_string()),
        }
    }
}

/// The gain matrix of a scenario's controller in internal units (SI or nondimensional);
/// `None` for method "none" or no [control] section. Simon-Mitter from base "none" on an
/// arm whose open loop has repeated poles (the rigid-body poles at the origin) first adds
/// [`simon_mitter::split_repeated`] with [`simon_mitter::DEFAULT_SPLIT`], as the thesis did
/// for Table 4.5; the split gains stay part of the returned K.
pub fn controller(scenario: &Scenario, arm: &TwoLink) -> Result<Option<DMatrix<f64>>, ModelError> {
    let Some(c) = &scenario.control else {
        return Ok(None);
    };
    Ok(design(c, arm, scenario.units)?)
}

/// The scenario's controller gains written into `k` (2 × (4N+4)); false without a
/// controller (open loop). GRG and rigid-diagonal designs allocate nothing (the locus fast
/// path); the other methods design as [`controller`] does and copy the result.
pub fn controller_into(
    scenario: &Scenario,
    arm: &TwoLink,
    k: &mut DMatrix<f64>,
) -> Result<bool, ModelError> {
    let Some(c) = &scenario.control else {
        return Ok(false);
    };
    if matches!(c.method, Method::Grg | Method::RigidDiagonal) {
        let (omega, zeta, theta2, diagonal, feedback) = rigid_spec(c, arm)?;
        grg::rigid_gains_into(arm, omega, zeta, theta2, diagonal, feedback, k);
        return Ok(true);
    }
    match design(c, arm, scenario.units)? {
        Some(g) => {
            k.copy_from(&g);
            Ok(true)
        }
        None => Ok(false),
    }
}

fn design(
    c: &ControlSpec,
    arm: &TwoLink,
    units: UnitSystem,
) -> Result<Option<DMatrix<f64>>, DesignError> {
    let n = 2 * arm.dof();
    match c.method {
        Method::None => Ok(None),
        Method::Gains => Ok(Some(explicit_gains(c, arm, units)?)),
        Method::Grg | Method::RigidDiagonal => Ok(Some(rigid_from_spec(c, arm)?)),
        Method::SimonMitter => {
            let base = c.base.unwrap_or(Base::None);
            let k0 = match base {
                Base::None => DMatrix::zeros(2, n),
                Base::Grg => {
                    let mut spec = c.clone();
                    spec.method = Method::Grg;
                    rigid_from_spec(&spec, arm)?
                }
                Base::Gains => explicit_gains(c, arm, units)?,
            };
            let lin = arm.linearize_at_operating_point()?;
            let shifts = c
                .shift
                .iter()
                .enumerate()
                .map(|(i, s)| simon_mitter::Shift::from_spec(s, i))
                .collect::<Result<Vec<_>, _>>()?;
            let k0 = if base == Base::None {
                simon_mitter::split_if_repeated(
                    arm,
                    &lin.a,
                    &lin.b,
                    k0,
                    simon_mitter::DEFAULT_SPLIT,
                )?
            } else {
                k0
            };
            Ok(Some(
                simon_mitter::simon_mitter(&lin.a, &lin.b, &k0, &shifts)?.gains,
            ))
        }
        Method::Robust => {
            let lin = arm.linearize_at_operating_point()?;
            let t = c.targets.as_ref().ok_or_else(|| {
                DesignError::BadInput("control.targets is required for method \"robust\"".into())
            })?;
            let targets = robust::expand_targets(t)?;
            Ok(Some(
                robust::place(&lin.a, &lin.b, &targets, robust::DEFAULT_SWEEPS)?.gains,
            ))
        }
        Method::Lqr => {
            let lin = arm.linearize_at_operating_point()?;
            let q = match &c.q {
                None => DMatrix::identity(n, n),
                Some(QWeight::Named(s)) if s == "identity" => DMatrix::identity(n, n),
                Some(QWeight::Named(s)) => {
                    return Err(DesignError::BadInput(format!(
                        "control.q: \"{s}\" is not known; use \"identity\" or a list of {n} diagonal entries"
                    )));
                }
                Some(QWeight::Diagonal(d)) if d.len() == n => {
                    DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(d))
                }
                Some(QWeight::Diagonal(d)) => {
                    return Err(DesignError::BadInput(format!(
                        "control.q has {} entries; the model has {n} states",
                        d.len()
                    )));
                }
            };
            let r = match c.r.as_deref() {
                None => DMatrix::identity(2, 2),
                Some(&[r1, r2]) => {
                    DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&[r1, r2]))
                }
                Some(other) => {
                    return Err(DesignError::BadInput(format!(
                        "control.r needs two values (shoulder, elbow), got {}",
                        other.len()
                    )));
                }
            };
            Ok(Some(lqr::lqr(&lin.a, &lin.b, &q, &r)?.gains))
        }
    }
}

/// The rigid design's inputs: ω, ζ, design elbow angle [rad], diagonal-only, fed-back angle.
type RigidSpec = ([f64; 2], [f64; 2], f64, bool, AngleFeedback);

fn rigid_spec(c: &ControlSpec, arm: &TwoLink) -> Result<RigidSpec, DesignError> {
    let omega = pair(&c.omega, "control.omega")?;
    let zeta = pair(&c.zeta, "control.zeta")?;
    let theta2 = c
        .design_theta2
        .map(f64::to_radians)
        .unwrap_or(arm.params.theta2);
    let diagonal = c.method == Method::RigidDiagonal;
    let feedback = c.angle_feedback.unwrap_or(AngleFeedback::Flexible);
    Ok((omega, zeta, theta2, diagonal, feedback))
}

fn rigid_from_spec(c: &ControlSpec, arm: &TwoLink) -> Result<DMatrix<f64>, DesignError> {
    let (omega, zeta, theta2, diagonal, feedback) = rigid_spec(c, arm)?;
    Ok(grg::rigid_gains(
        arm, omega, zeta, theta2, diagonal, feedback,
    ))
}

fn pair(v: &Option<Vec<f64>>, key: &str) -> Result<[f64; 2], DesignError> {
    match v.as_deref() {
        Some([a, b]) => Ok([*a, *b]),
        _ => Err(DesignError::Model(ModelError::Missing(format!(
            "{key} needs two values"
        )))),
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
) -> Result<DMatrix<f64>, DesignError> {
    let n = 2 * arm.dof();
    let rows = c
        .gains
        .as_ref()
        .ok_or_else(|| DesignError::Model(ModelError::Missing("control.gains".into())))?;
    if rows.len() != 2 || rows.iter().any(|r| r.len() != n) {
        return Err(DesignError::Model(ModelError::Missing(format!(
            "control.gains must be 2 x {n}"
        ))));
    }
    Ok(DMatrix::from_fn(2, n, |i, j| {
        rows[i][j] * gain_unit_factor(units, arm.dof(), j)
    }))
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
    crate::analysis::dominant_indices(values)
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
