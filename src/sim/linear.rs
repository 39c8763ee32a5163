//! The linear model x' = A x + B u (Maizza-Neto 1974, eq. 2.38-2.40) stepped exactly by the
//! matrix exponential: the closed loop with u = K (x − x_ref) + τ_step is augmented with
//! the reference generator [ρ, ρ̇, α] (ρ = θ2_ref − θ̄2, ρ̇' = α, α piecewise constant: the
//! double parabola) and the constant step torques, so that z(t + h) = exp(F h) z(t) holds
//! exactly between the parabola's switching times (steps are split there). x is the
//! deviation from the operating point; time in the scenario's time unit.

use super::SimError;
use super::control::Control;
use super::trajectory::{Trajectory, report};
use crate::model::arm::twolink::Linear;
use nalgebra::{DMatrix, DVector};
use std::sync::atomic::{AtomicBool, Ordering};

/// The augmented matrix F of the closed loop with its reference generator, size 4N + 9.
fn augmented(lin: &Linear, control: &Control) -> DMatrix<f64> {
    let ns = lin.a.nrows();
    let dof = ns / 2;
    let mut f = DMatrix::zeros(ns + 5, ns + 5);
    f.view_mut((0, 0), (ns, ns)).copy_from(&lin.a);
    if let Some(k) = &control.gains {
        let bk = &lin.b * k;
        let mut blk = f.view_mut((0, 0), (ns, ns));
        blk += &bk;
        for i in 0..ns {
            f[(i, ns)] = -bk[(i, 1)];
            f[(i, ns + 1)] = -bk[(i, dof + 1)];
        }
    }
    f[(ns, ns + 1)] = 1.0;
    f[(ns + 1, ns + 2)] = 1.0;
    for i in 0..ns {
        f[(i, ns + 3)] = lin.b[(i, 0)];
        f[(i, ns + 4)] = lin.b[(i, 1)];
    }
    f
}

/// Simulate the linear closed loop exactly from the deviation `x0`, output every `dt` up to
/// `t_end`; returns (times, deviation states, stats).
pub fn simulate_exact(
    lin: &Linear,
    control: &Control,
    x0: &[f64],
    t_end: f64,
    dt: f64,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<Trajectory, SimError> {
    if control.limit.is_some() {
        return Err(SimError::ExactWithTorqueLimit);
    }
    let ns = lin.a.nrows();
    let f = augmented(lin, control);
    let phi = (&f * dt).exp();
    let mut z = DVector::zeros(ns + 5);
    z.rows_mut(0, ns).copy_from_slice(x0);
    let (r0, _) = control.reference_offset(0.0);
    z[ns] = r0;
    let mut breaks: Vec<f64> = Vec::new();
    if let Some(p) = &control.parabola {
        z[ns + 2] = p.acceleration();
        breaks = vec![0.5 * p.duration, p.duration];
    }
    z[ns + 3] = control.step[0];
    z[ns + 4] = control.step[1];
    let steps = (t_end / dt).round().max(1.0) as usize;
    let mut traj = Trajectory::with_capacity(ns, steps + 1);
    traj.push(0.0, x0);
    let mut z_next = z.clone();
    let mut last = 0.0;
    for k in 0..steps {
        let t0 = k as f64 * dt;
        let t1 = (k + 1) as f64 * dt;
        if cancel.load(Ordering::Relaxed) {
            return Err(SimError::Cancelled { t: t0 });
        }
        let inside: Vec<f64> = breaks
            .iter()
            .copied()
            .filter(|b| *b > t0 && *b <= t1)
            .collect();
        if inside.is_empty() {
            phi.mul_to(&z, &mut z_next);
            std::mem::swap(&mut z, &mut z_next);
        } else {
            let mut t = t0;
            for b in inside {
                z = (&f * (b - t)).exp() * &z;
                t = b;
                switch(&mut z, ns, control, b);
            }
            if t1 > t {
                z = (&f * (t1 - t)).exp() * &z;
            }
        }
        if z.iter().any(|v| !v.is_finite()) {
            return Err(SimError::Diverged { t: t1 });
        }
        traj.push(t1, &z.as_slice()[..ns]);
        report(progress, &mut last, (k + 1) as f64 / steps as f64);
    }
    Ok(traj)
}

/// Apply the parabola's switch at time b: α → −α at T/2, rest at the final angle at T.
fn switch(z: &mut DVector<f64>, ns: usize, control: &Control, b: f64) {
    if let Some(p) = &control.parabola {
        if b < p.duration {
            z[ns + 2] = -p.acceleration();
        } else {
            z[ns] = p.end - control.op[1];
            z[ns + 1] = 0.0;
            z[ns + 2] = 0.0;
        }
    }
}
