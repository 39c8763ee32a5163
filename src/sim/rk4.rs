//! The classic fixed-step fourth-order Runge-Kutta method (the thesis's DYSYS integration,
//! Appendix A), allocation-free given its work space, and its linear stability check:
//! a step h is stable for a pole λ when |R(hλ)| ≤ 1 (or ≤ |e^{hλ}| for Re λ > 0), R(z) = 1 + z + z²/2 + z³/6 + z⁴/24
//! (about h|λ| < 2.83 on the imaginary axis, 2.785 on the negative real axis).
//! Time in the scenario's time unit; poles in rad per time unit.

use super::SimError;
use crate::linalg::C64;

/// Work space of one RK4 integration of a system with `n` states.
#[derive(Debug, Clone)]
pub struct Rk4Work {
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
}

impl Rk4Work {
    /// Buffers for `n` states.
    pub fn new(n: usize) -> Rk4Work {
        Rk4Work {
            k: std::array::from_fn(|_| vec![0.0; n]),
            tmp: vec![0.0; n],
        }
    }
}

/// A right-hand side f(t, x, dx) that writes dx = x'.
pub type StepFn<'a, E> = dyn FnMut(f64, &[f64], &mut [f64]) -> Result<(), E> + 'a;

/// One RK4 step of x' = f(t, x) from t to t + h, in place. `f(t, x, dx)` writes dx.
pub fn rk4_step<E>(
    f: &mut StepFn<'_, E>,
    t: f64,
    h: f64,
    x: &mut [f64],
    w: &mut Rk4Work,
) -> Result<(), E> {
    let [k1, k2, k3, k4] = &mut w.k;
    let tmp = &mut w.tmp;
    f(t, x, k1)?;
    for i in 0..x.len() {
        tmp[i] = x[i] + 0.5 * h * k1[i];
    }
    f(t + 0.5 * h, tmp, k2)?;
    for i in 0..x.len() {
        tmp[i] = x[i] + 0.5 * h * k2[i];
    }
    f(t + 0.5 * h, tmp, k3)?;
    for i in 0..x.len() {
        tmp[i] = x[i] + h * k3[i];
    }
    f(t + h, tmp, k4)?;
    for i in 0..x.len() {
        x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
    Ok(())
}

/// |R(z)| of classic RK4, R(z) = 1 + z + z²/2 + z³/6 + z⁴/24.
fn amplification(z: C64) -> f64 {
    let one = C64::new(1.0, 0.0);
    let r = one + z * (one + z * (one / 2.0 + z * (one / 6.0 + z / 24.0)));
    r.norm()
}

/// Whether step h is stable for pole λ: |R(hλ)| ≤ max(1, |e^{hλ}|) up to 1e-12, so that an
/// unstable physical pole is not mistaken for a numerical instability.
fn stable(h: f64, lambda: C64) -> bool {
    amplification(lambda * h) <= (h * lambda.re).exp().max(1.0) + 1e-12
}

/// Refuse an RK4 step that is unstable for one of the poles (the closed-loop eigenvalues of
/// the linearization), naming the pole and the largest stable step.
pub fn check_stability(dt: f64, poles: &[C64]) -> Result<(), SimError> {
    let bad = poles
        .iter()
        .filter(|p| !stable(dt, **p))
        .max_by(|a, b| a.norm().total_cmp(&b.norm()));
    let Some(p) = bad else {
        return Ok(());
    };
    // Largest step stable for every pole: bisection below each pole's bound.
    let mut dt_max = dt;
    for q in poles {
        if q.norm() == 0.0 || stable(dt_max, *q) {
            continue;
        }
        let (mut lo, mut hi) = (0.0, dt_max);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if stable(mid, *q) { lo = mid } else { hi = mid }
        }
        dt_max = lo;
    }
    Err(SimError::UnstableStep {
        dt,
        pole_re: p.re,
        pole_im: p.im,
        h_lambda: dt * p.norm(),
        dt_max: 0.999 * dt_max,
    })
}
