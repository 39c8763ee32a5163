//! Arm bandwidth (Maizza-Neto 1974, sec. 4.3: "the maximum undamped frequency for which the
//! two first dominant poles are as close as possible to 0.707 damping ratio"), made precise:
//! sweep the rigid design frequency ω (both ω equal, ζ as in the scenario), and at each ω take
//! the two dominant poles: the two lowest-magnitude poles with im ≥ 0 (a conjugate pair
//! counted once, a real pole as itself). A point is admissible when every pole is stable
//! and both dominant poles have damping ≥ `threshold` (default 0.5). The bandwidth is the
//! larger dominant |λ| over admissible points, the last admissible/first inadmissible
//! interval refined by bisection. (analysis::dominant is not used: it also lists real poles
//! below the second complex pole, and then its "second complex pole" can be a fast one.) It is compared with the clamped-free frequency of the
//! whole arm as one uniform beam, ω_c = 1.8751² sqrt(EI1/(μ l⁴)) = 3.516 sqrt(EI1/(μ l⁴)),
//! l = l1 + l2, μ = (m1 + m2)/l (eq. 4.15, errata: l⁴ not l³). Units: rad/s (w_d).

use super::{ControllerSpec, DesignError};
use crate::linalg::{C64, EigenWorkspace, eigenvalues_in};
use crate::model::arm::ArmParams;
use crate::model::arm::twolink::{Linear, TwoLink};
use crate::spectrum::{Pole, max_re, pole_at};
use nalgebra::DMatrix;
use serde::Serialize;
use std::sync::atomic::{AtomicBool, Ordering};

/// Sweep settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandwidthOptions {
    /// First design ω, as a multiple of ω_c.
    pub from: f64,
    /// Last design ω, as a multiple of ω_c.
    pub to: f64,
    /// Grid points.
    pub steps: usize,
    /// Minimum damping ratio of the dominant poles.
    pub threshold: f64,
    /// Bisection steps on the admissibility boundary.
    pub bisections: usize,
}

impl Default for BandwidthOptions {
    fn default() -> Self {
        BandwidthOptions {
            from: 0.1,
            to: 3.0,
            steps: 59,
            threshold: 0.5,
            bisections: 30,
        }
    }
}

/// The bandwidth result (spec/cli.md `bandwidth` JSON shape, plus the design ω).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bandwidth {
    /// The scenario's method.
    pub method: String,
    /// Largest admissible dominant |λ|.
    pub bandwidth: f64,
    /// Clamped-free equivalent frequency ω_c.
    pub omega_c: f64,
    /// bandwidth / ω_c.
    pub ratio: f64,
    /// The design ω at which it is reached.
    pub design_omega: f64,
    /// The damping threshold used.
    pub threshold: f64,
    /// The smaller dominant |λ| there (the slowest dominant mode).
    pub slowest: f64,
    /// The two dominant poles there.
    pub dominant: Vec<Pole>,
}

/// `steps` values from `from` to `to` inclusive (one value `from` when steps is 1).
pub fn linspace(from: f64, to: f64, steps: usize) -> Vec<f64> {
    match steps {
        0 => Vec::new(),
        1 => vec![from],
        _ => (0..steps)
            .map(|i| from + (to - from) * i as f64 / (steps - 1) as f64)
            .collect(),
    }
}

/// ω_c = 1.8751² sqrt(EI1/(μ l⁴)) of the arm (uniform-beam equivalent, link 1's EI).
fn clamped_free_frequency(p: &ArmParams) -> f64 {
    let [l1, l2] = p.links;
    let l = l1.length + l2.length;
    let mu = (l1.mass() + l2.mass()) / l;
    let x = crate::model::arm::modes::exact_root(1);
    x * x * (l1.ei / (mu * l.powi(4))).sqrt()
}

/// The two dominant poles of a sorted spectrum (0-based indices): the two lowest-magnitude
/// poles with im ≥ 0.
fn two_dominant(poles: &[C64]) -> Vec<usize> {
    (0..poles.len())
        .filter(|&i| poles[i].im >= 0.0)
        .take(2)
        .collect()
}

/// (admissible, largest dominant |λ|) of a sorted spectrum.
fn judge(poles: &[C64], threshold: f64) -> (bool, f64) {
    let dom = two_dominant(poles);
    let ok = max_re(poles) < 0.0
        && !dom.is_empty()
        && dom.iter().all(|&i| {
            let m = poles[i].norm();
            m > 0.0 && -poles[i].re / m >= threshold
        });
    (ok, dom.iter().map(|&i| poles[i].norm()).fold(0.0, f64::max))
}

/// Arm bandwidth of a GRG or rigid-diagonal design on the linearized arm `lin` of `arm`:
/// the design ω is swept (both joints equal, ζ and the design angle as in `spec`).
/// `progress(done, total)` counts grid points and bisection steps; `cancel` stops with
/// [`DesignError::Cancelled`].
pub fn bandwidth(
    arm: &TwoLink,
    lin: &Linear,
    spec: &ControllerSpec,
    opts: BandwidthOptions,
    progress: &mut dyn FnMut(usize, usize),
    cancel: &AtomicBool,
) -> Result<Bandwidth, DesignError> {
    let method = spec.method();
    let mut spec = spec.clone();
    if spec.rigid_mut().is_none() {
        return Err(DesignError::NotRigidDesign { method });
    }
    if !(opts.from > 0.0 && opts.to > opts.from && opts.steps >= 2) {
        return Err(DesignError::BadRange {
            from: opts.from,
            to: opts.to,
            steps: opts.steps,
        });
    }
    let omega_c = clamped_free_frequency(&arm.params);
    let total = opts.steps + opts.bisections;
    let mut done = 0;
    let n = lin.a.nrows();
    let mut ws = EigenWorkspace::new(n);
    let mut k = DMatrix::zeros(2, n);
    let mut bk = DMatrix::zeros(n, n);
    let mut closed = lin.a.clone();
    let mut eval = |w: f64| -> Result<(bool, f64, Vec<C64>), DesignError> {
        if cancel.load(Ordering::Relaxed) {
            return Err(DesignError::Cancelled);
        }
        if let Some(r) = spec.rigid_mut() {
            r.omega = [w, w];
        }
        super::controller_into(&spec, arm, &mut k)?;
        // A + (B K), as the analysis of a scenario with this ω forms it.
        lin.b.mul_to(&k, &mut bk);
        closed.zip_zip_apply(&lin.a, &bk, |c, a, p| *c = a + p);
        let mut poles = Vec::with_capacity(n);
        eigenvalues_in(&mut ws, &closed, &mut poles)?;
        let (ok, mag) = judge(&poles, opts.threshold);
        done += 1;
        progress(done, total);
        Ok((ok, mag, poles))
    };
    let grid = linspace(opts.from * omega_c, opts.to * omega_c, opts.steps);
    let mut best: Option<(f64, f64, Vec<C64>)> = None;
    let mut boundary: Option<(f64, f64)> = None;
    let mut prev_ok: Option<f64> = None;
    for &w in &grid {
        let (ok, mag, poles) = eval(w)?;
        if ok {
            if best.as_ref().is_none_or(|b| mag > b.1) {
                best = Some((w, mag, poles));
                boundary = None;
            }
            prev_ok = Some(w);
        } else if let Some(lo) = prev_ok.take()
            && best.as_ref().is_some_and(|b| b.0 == lo)
        {
            boundary = Some((lo, w));
        }
    }
    if let Some((mut lo, mut hi)) = boundary {
        for _ in 0..opts.bisections {
            let mid = 0.5 * (lo + hi);
            let (ok, mag, poles) = eval(mid)?;
            if ok {
                lo = mid;
                if best.as_ref().is_none_or(|b| mag > b.1) {
                    best = Some((mid, mag, poles));
                }
            } else {
                hi = mid;
            }
        }
    }
    let (w, mag, poles) = best.ok_or(DesignError::NoAdmissibleFrequency {
        from: opts.from * omega_c,
        to: opts.to * omega_c,
        threshold: opts.threshold,
    })?;
    Ok(Bandwidth {
        method: method.name().to_string(),
        bandwidth: mag,
        omega_c,
        ratio: mag / omega_c,
        design_omega: w,
        threshold: opts.threshold,
        slowest: two_dominant(&poles)
            .iter()
            .map(|&i| poles[i].norm())
            .fold(f64::INFINITY, f64::min),
        dominant: two_dominant(&poles)
            .into_iter()
            .map(|i| pole_at(&poles, i))
            .collect(),
    })
}
