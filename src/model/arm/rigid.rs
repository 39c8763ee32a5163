//! The rigid double pendulum equivalent to a two-link arm (Maizza-Neto 1974, sec. 3.4 and
//! the RIGID program): inertia J(θ2) and gravity stiffness, both the θ-block of the
//! flexible model at q = 0, so the rigid and flexible models share one mass distribution.

use crate::model::arm::twolink::TwoLink;
use nalgebra::Matrix2;

/// The rigid model at an operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidArm {
    /// Inertia matrix J(θ2) [kg m²].
    pub inertia: Matrix2<f64>,
    /// Gravity stiffness ∂²V/∂θ² [N m/rad].
    pub gravity_stiffness: Matrix2<f64>,
}

impl RigidArm {
    /// The rigid double pendulum of `arm` at (θ1, θ2) [rad] (no allocation).
    pub fn of(arm: &TwoLink, theta1: f64, theta2: f64) -> RigidArm {
        RigidArm {
            inertia: arm.joint_inertia(theta2),
            gravity_stiffness: arm.gravity_hessian_joints(theta1, theta2),
        }
    }

    /// The two pendulum frequencies sqrt(eig(Kg, J)) [rad/s], ascending (0 without gravity).
    pub fn frequencies(&self) -> [f64; 2] {
        // det(Kg − λ J) = 0: a λ² + b λ + c = 0 with a = det J.
        let (j, k) = (self.inertia, self.gravity_stiffness);
        let a = j.determinant();
        let b = -(k[(0, 0)] * j[(1, 1)] + k[(1, 1)] * j[(0, 0)]
            - k[(0, 1)] * j[(1, 0)]
            - k[(1, 0)] * j[(0, 1)]);
        let c = k.determinant();
        let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
        // Stable quadratic roots.
        let q = -0.5 * (b + b.signum() * disc);
        let (mut r1, mut r2) = if q != 0.0 { (q / a, c / q) } else { (0.0, 0.0) };
        if r1 > r2 {
            std::mem::swap(&mut r1, &mut r2);
        }
        [r1.max(0.0).sqrt(), r2.max(0.0).sqrt()]
    }
}
