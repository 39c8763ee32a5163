//! General rigid gains (Maizza-Neto 1974, sec. 3.4) and rigid gains without cross-joint
//! feedback (sec. 3.5). The rigid double pendulum J(θ2) θ̈ + K_g θ = τ is given the closed-loop
//! poles of two decoupled oscillators ω_i, ζ_i: K_T = K_g − J diag(ω²), K_TD = −J diag(2ζω)
//! (without gravity, K_g = 0: the thesis's KT(1) = −W1²·J). The gains go into the θ and θ-rate
//! columns of the flexible model's 2 × (4N+4) matrix. With `AngleFeedback::Rigid` the fed-back
//! elbow angle is the encoder's θr = θ2 − u1E' (eq. 4.26-4.29), which puts −k·φ'1i(l1) on the
//! link-1 modal columns. `diagonal` keeps only J's diagonal and K_g's diagonal (no cross-joint
//! feedback).

use super::AngleFeedback;
use crate::model::arm::rigid::RigidArm;
use crate::model::arm::twolink::TwoLink;
use nalgebra::{DMatrix, Matrix2};

/// The 2 × (4N+4) gain matrix of the rigid design at elbow angle `theta2` [rad];
/// ω in rad/s (or 1/T of the scenario's time unit), ζ dimensionless.
pub fn rigid_gains(
    arm: &TwoLink,
    omega: [f64; 2],
    zeta: [f64; 2],
    theta2: f64,
    diagonal: bool,
    feedback: AngleFeedback,
) -> DMatrix<f64> {
    let mut k = DMatrix::zeros(2, 2 * arm.dof());
    rigid_gains_into(arm, omega, zeta, theta2, diagonal, feedback, &mut k);
    k
}

/// [`rigid_gains`] written into `k` (2 × (4N+4), overwritten), without allocating.
pub fn rigid_gains_into(
    arm: &TwoLink,
    omega: [f64; 2],
    zeta: [f64; 2],
    theta2: f64,
    diagonal: bool,
    feedback: AngleFeedback,
    k: &mut DMatrix<f64>,
) {
    let rigid = RigidArm::of(arm, arm.params.theta1, theta2);
    let (mut j, mut kg) = (rigid.inertia, rigid.gravity_stiffness);
    if diagonal {
        j = Matrix2::new(j[(0, 0)], 0.0, 0.0, j[(1, 1)]);
        kg = Matrix2::new(kg[(0, 0)], 0.0, 0.0, kg[(1, 1)]);
    }
    let w2 = Matrix2::new(omega[0] * omega[0], 0.0, 0.0, omega[1] * omega[1]);
    let dz = Matrix2::new(2.0 * zeta[0] * omega[0], 0.0, 0.0, 2.0 * zeta[1] * omega[1]);
    let kt = kg - j * w2;
    let ktd = -(j * dz);
    let dof = arm.dof();
    k.fill(0.0);
    // Row over ξ of the fed-back elbow angle: θ2, or θr = θ2 − Σ φ'1i(l1) q1i.
    let elbow = |c: usize| -> f64 {
        match feedback {
            AngleFeedback::Flexible => {
                if c == 1 {
                    1.0
                } else {
                    0.0
                }
            }
            AngleFeedback::Rigid => arm.encoder_weight(c),
        }
    };
    for i in 0..2 {
        k[(i, 0)] += kt[(i, 0)];
        k[(i, dof)] += ktd[(i, 0)];
        for c in 0..dof {
            let e = elbow(c);
            k[(i, c)] += kt[(i, 1)] * e;
            k[(i, dof + c)] += ktd[(i, 1)] * e;
        }
    }
}
