//! The linear model x' = A x + B u (Maizza-Neto 1974, eq. 2.38-2.40) stepped exactly by the
//! matrix exponential: the closed loop with u = K (x − x_ref) + τ_step is augmented with
//! the reference generator [ρ, ρ̇, α] (ρ = θ2_ref − θ̄2, ρ̇' = α, α piecewise constant: the
//! double parabola) and the constant step torques, so that z(t + h) = exp(F h) z(t) holds
//! exactly between the parabola's switching times (steps are split there). x is the
//! deviation from the operating point; time in the scenario's time unit.

use super::SimError;
use super::control::Control;
use super::plan::Grid;
use super::trajectory::{Emit, SimStats, report};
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

/// Simulate the linear closed loop exactly from the deviation `x0`, output at the grid's
/// times (every dt, the last at t_end), each deviation state handed to `emit` as it is
/// computed (nothing is kept). A step is one product with exp(F dt) (of the rows of x only
/// while the reference generator is at rest); steps that contain a switching time of the
/// parabola, and a shorter last step, are split and use their own exponentials. The cancel
/// flag is polled every [`Grid::poll_interval`] steps.
pub fn simulate_exact(
    lin: &Linear,
    control: &Control,
    x0: &[f64],
    grid: &Grid,
    emit: &mut Emit<'_>,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<SimStats, SimError> {
    if control.limit.is_some() {
        return Err(SimError::ExactWithTorqueLimit);
    }
    let ns = lin.a.nrows();
    let m = ns + 5;
    let f = augmented(lin, control);
    let phi = (&f * grid.dt).exp();
    // exp(F dt) row by row, for the hand-written product of the hot loop.
    let phi_rows: Vec<f64> = (0..m)
        .flat_map(|i| (0..m).map(move |j| (i, j)))
        .map(|(i, j)| phi[(i, j)])
        .collect();
    let mut z = DVector::zeros(m);
    z.rows_mut(0, ns).copy_from_slice(x0);
    let (r0, _) = control.reference_offset(0.0);
    z[ns] = r0;
    let mut breaks: [Option<f64>; 2] = [None, None];
    let mut rest_from = 0.0;
    if let Some(p) = &control.parabola {
        z[ns + 2] = p.acceleration();
        breaks = [Some(0.5 * p.duration), Some(p.duration)];
        rest_from = p.duration;
    }
    z[ns + 3] = control.step[0];
    z[ns + 4] = control.step[1];
    emit(0.0, x0)?;
    let mut zs: Vec<f64> = z.as_slice().to_vec();
    let mut next = zs.clone();
    let mut last = 0.0;
    let n = grid.n;
    let poll = grid.poll_interval();
    let mut next_poll = 0;
    for k in 0..n {
        let t0 = grid.time(k);
        let t1 = grid.time(k + 1);
        if k >= next_poll {
            next_poll = k.saturating_add(poll);
            if cancel.load(Ordering::Relaxed) {
                return Err(SimError::Cancelled { t: t0 });
            }
            report(progress, &mut last, k as f64 / n as f64);
        }
        let inside = breaks.iter().flatten().any(|b| *b > t0 && *b <= t1);
        if inside || grid.step(k) != grid.dt {
            let mut zv = DVector::from_column_slice(&zs);
            let mut t = t0;
            for b in breaks.iter().flatten().copied() {
                if b > t0 && b <= t1 {
                    zv = (&f * (b - t)).exp() * &zv;
                    t = b;
                    switch(&mut zv, ns, control, b);
                }
            }
            if t1 > t {
                zv = (&f * (t1 - t)).exp() * &zv;
            }
            zs.copy_from_slice(zv.as_slice());
        } else {
            // The reference generator rests (no parabola, or after it): its rows are the
            // identity, so only the rows of x are multiplied.
            let rows = if t0 >= rest_from { ns } else { m };
            for (i, out) in next.iter_mut().enumerate().take(rows) {
                let row = &phi_rows[i * m..(i + 1) * m];
                let mut acc = 0.0;
                for (a, b) in row.iter().zip(zs.iter()) {
                    acc += a * b;
                }
                *out = acc;
            }
            next[rows..].copy_from_slice(&zs[rows..]);
            std::mem::swap(&mut zs, &mut next);
        }
        let x = &zs[..ns];
        if x.iter().any(|v| !v.is_finite()) {
            return Err(SimError::Diverged { t: t1 });
        }
        emit(t1, x)?;
    }
    report(progress, &mut last, 1.0);
    Ok(SimStats {
        rhs_evals: 0,
        steps: n,
        rejected: 0,
    })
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
