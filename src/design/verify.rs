//! What a design achieved, checked after the fact (issue 11, "no silent wrong answer"):
//! the closed-loop poles of a placement (robust, Simon-Mitter) against the requested ones,
//! GRG's rigid targets on the rigid model it was designed on, and the Riccati residual of
//! an LQR. A [`Verification`] whose residual is above its tolerance makes the design fail
//! ([`DesignError::VerificationFailed`]), so no command shows such gains with exit 0.
//!
//! Pole matching is an optimal assignment: requested pole i goes to a distinct achieved
//! pole σ(i) so that the largest relative distance |λ_σ(i) − γ_i| / max(|γ_i|, 1) is as
//! small as possible (bottleneck assignment: bisection over the distances with Kuhn's
//! augmenting paths), and that largest distance is the residual. Distances are relative to
//! max(|γ|, 1) in the model's frequency unit (rad/s, or w_d when nondimensional), as the
//! Simon-Mitter step's own `target_error`. Units: poles in rad/s (w_d).

use super::DesignError;
use crate::linalg::{C64, fmt_c};

/// Tolerance of a pole verification: the largest relative distance of an achieved pole from
/// its requested one. Well-conditioned placements hit their targets far closer (measured
/// 2026-12-17: Example 3 Simon-Mitter 1.3e-13, robust with a pair given twice 1.5e-11);
/// in SI units the slow poles of a stiff loop are only as accurate as ε‖A + BK‖κ/|λ|
/// allows (Fig. 5.1, robust, −20 ± 20j beside 2.9e4 rad/s modes: 8.9e-9). 1e-6 keeps those
/// and refuses every miss that shows in the 7 significant digits printed (the issue's
/// repeated pair missed by 4.8e-5, poles at +4.18 for −3 ± 3j).
pub const POLE_TOL: f64 = 1e-6;

/// Tolerance of the LQR verification: the relative Riccati residual (see [`riccati`]).
/// Newton-refined solutions reach ~1e-15; 1e-10 refuses a P that is not a solution to
/// working accuracy.
pub const RICCATI_TOL: f64 = 1e-10;

/// Relative change given to every gain in the conditioning check ([`amplification`]).
pub const GAIN_PERTURBATION: f64 = 1e-9;

/// Largest allowed pole amplification of a placement (relative pole change over relative
/// gain change, [`amplification`]). Example 3's designs stay below ~1e2 (robust ~3, Simon-
/// Mitter from the split ~40); shifting a pair to 1e6 ± 1e6j (gains ~1e11) gives ~1e8: a
/// gain known to 9 digits then leaves the slow poles unknown past the 3rd. Above 1e6 the
/// designed poles depend on digits no implementation of the gains has.
pub const MAX_AMPLIFICATION: f64 = 1e6;

/// Which check a [`Verification`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VerifyKind {
    /// Closed-loop poles of A + B K on the flexible model against the requested ones.
    Poles,
    /// Closed-loop poles of the rigid model (the one a GRG / rigid-diagonal design is made
    /// on) against −ζω ± jω√(1−ζ²).
    RigidPoles,
    /// The relative residual of the algebraic Riccati equation (LQR).
    Riccati,
}

impl VerifyKind {
    /// The name used in JSON (`verification.kind`).
    pub fn name(&self) -> &'static str {
        match self {
            VerifyKind::Poles => "poles",
            VerifyKind::RigidPoles => "rigid-poles",
            VerifyKind::Riccati => "riccati",
        }
    }
}

/// A pole that a design moved although it was not asked to (Simon-Mitter's other poles).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovedPole {
    /// Where it was, in the loop the design started from (rad/s or w_d).
    pub before: C64,
    /// Where it is in the designed closed loop.
    pub after: C64,
    /// |after − before| / max(|before|, 1).
    pub distance: f64,
}

/// What a design achieved against what it was asked.
#[derive(Debug, Clone, PartialEq)]
pub struct Verification {
    /// Which check.
    pub kind: VerifyKind,
    /// On which model and by which measure, in words (shown in text output and JSON).
    pub model: String,
    /// Requested poles (empty for LQR), conjugates included.
    pub requested: Vec<C64>,
    /// The achieved pole matched to each requested one (same order).
    pub achieved: Vec<C64>,
    /// Largest relative pole distance, or the relative Riccati residual.
    pub residual: f64,
    /// The tolerance the residual is held to.
    pub tolerance: f64,
    /// residual <= tolerance (and finite).
    pub ok: bool,
    /// Poles not asked for that moved by more than the tolerance (Simon-Mitter), with the
    /// loop they are compared with named in `note`.
    pub moved: Vec<MovedPole>,
    /// Anything the design added or assumed that the user did not ask for, in words.
    pub note: Option<String>,
    /// Placements: the largest relative pole change per relative gain change
    /// ([`amplification`]), held to [`MAX_AMPLIFICATION`].
    pub amplification: Option<f64>,
}

impl Verification {
    /// A pole check: requested against the spectrum `closed`, matched optimally.
    pub fn poles(kind: VerifyKind, model: String, requested: &[C64], closed: &[C64]) -> Self {
        let (assign, residual) = match_poles(requested, closed);
        let achieved = assign.iter().map(|&k| closed[k]).collect();
        Verification {
            kind,
            model,
            requested: requested.to_vec(),
            achieved,
            residual,
            tolerance: POLE_TOL,
            ok: residual.is_finite() && residual <= POLE_TOL,
            moved: Vec::new(),
            note: None,
            amplification: None,
        }
    }

    /// A Riccati check of relative residual `residual`.
    pub fn riccati(model: String, residual: f64) -> Self {
        Verification {
            kind: VerifyKind::Riccati,
            model,
            requested: Vec::new(),
            achieved: Vec::new(),
            residual,
            tolerance: RICCATI_TOL,
            ok: residual.is_finite() && residual <= RICCATI_TOL,
            moved: Vec::new(),
            note: None,
            amplification: None,
        }
    }

    /// The requested / achieved pair with the largest relative distance, formatted as
    /// " (requested …, achieved …)"; empty without requested poles.
    pub fn worst(&self) -> String {
        let worst = (0..self.requested.len().min(self.achieved.len())).max_by(|&i, &j| {
            rel(self.requested[i], self.achieved[i])
                .total_cmp(&rel(self.requested[j], self.achieved[j]))
        });
        match worst {
            Some(i) => format!(
                " (requested {}, achieved {})",
                fmt_c(self.requested[i]),
                fmt_c(self.achieved[i])
            ),
            None => String::new(),
        }
    }

    /// Ok(self) when the check passed, else the design error that refuses the gains.
    pub fn require(self, method: super::Method) -> Result<Verification, DesignError> {
        if self.ok {
            return Ok(self);
        }
        Err(DesignError::VerificationFailed {
            method,
            kind: self.kind.name(),
            residual: self.residual,
            tolerance: self.tolerance,
            worst: self.worst(),
        })
    }
}

/// Relative distance of `achieved` from `requested`: |a − r| / max(|r|, 1).
pub fn rel(requested: C64, achieved: C64) -> f64 {
    (achieved - requested).norm() / requested.norm().max(1.0)
}

/// Optimal assignment of each requested pole to a distinct pole of `pool`
/// (requested.len() <= pool.len()): the indices into `pool`, in the order of `requested`,
/// and the largest relative distance ([`rel`]). The assignment makes that largest distance
/// as small as any assignment can (bottleneck), and among those the sum of the distances
/// (Hungarian method on the edges the bottleneck allows), so the other pairs are sensible
/// too. With more requested than available poles the result is empty and the distance
/// infinite.
pub fn match_poles(requested: &[C64], pool: &[C64]) -> (Vec<usize>, f64) {
    let (n, p) = (requested.len(), pool.len());
    if n == 0 {
        return (Vec::new(), 0.0);
    }
    if n > p {
        return (Vec::new(), f64::INFINITY);
    }
    let cost: Vec<Vec<f64>> = requested
        .iter()
        .map(|&r| pool.iter().map(|&a| rel(r, a)).collect())
        .collect();
    let mut levels: Vec<f64> = cost.iter().flatten().copied().collect();
    levels.sort_by(f64::total_cmp);
    levels.dedup();
    // The smallest level at which every requested pole can be matched (the largest level
    // always works: every edge is allowed).
    let (mut lo, mut hi) = (0, levels.len() - 1);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if matching(&cost, levels[mid], p) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    let level = levels[lo];
    let total: f64 = levels.iter().filter(|c| c.is_finite()).sum();
    let forbidden = 1e3 * (total + 1.0);
    let allowed: Vec<Vec<f64>> = cost
        .iter()
        .map(|r| {
            r.iter()
                .map(|&c| if c <= level { c } else { forbidden })
                .collect()
        })
        .collect();
    let assign = hungarian(&allowed);
    let worst = assign
        .iter()
        .enumerate()
        .map(|(i, &k)| cost[i][k])
        .fold(0.0, f64::max);
    (assign, worst)
}

/// Whether every row can be matched to a distinct column using only costs <= `level`
/// (Kuhn's augmenting paths).
fn matching(cost: &[Vec<f64>], level: f64, cols: usize) -> bool {
    let mut owner: Vec<Option<usize>> = vec![None; cols];
    (0..cost.len()).all(|row| {
        let mut seen = vec![false; cols];
        augment(row, cost, level, &mut owner, &mut seen)
    })
}

fn augment(
    row: usize,
    cost: &[Vec<f64>],
    level: f64,
    owner: &mut [Option<usize>],
    seen: &mut [bool],
) -> bool {
    for c in 0..owner.len() {
        if cost[row][c] > level || seen[c] {
            continue;
        }
        seen[c] = true;
        let free = match owner[c] {
            None => true,
            Some(r) => augment(r, cost, level, owner, seen),
        };
        if free {
            owner[c] = Some(row);
            return true;
        }
    }
    false
}

/// Minimum-sum assignment of n rows to distinct columns of an n × m cost matrix (n <= m,
/// finite costs): the Hungarian method with potentials, O(n² m). Column of each row.
fn hungarian(cost: &[Vec<f64>]) -> Vec<usize> {
    let n = cost.len();
    let m = cost.first().map_or(0, Vec::len);
    // 1-based rows and columns; way[j] is the column before j on the augmenting path.
    let (mut u, mut v) = (vec![0.0; n + 1], vec![0.0; m + 1]);
    let (mut p, mut way) = (vec![0usize; m + 1], vec![0usize; m + 1]);
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        let mut minv = vec![f64::INFINITY; m + 1];
        let mut used = vec![false; m + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = f64::INFINITY;
            let mut j1 = 0;
            for j in 1..=m {
                if used[j] {
                    continue;
                }
                let cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
                if cur < minv[j] {
                    minv[j] = cur;
                    way[j] = j0;
                }
                if minv[j] < delta {
                    delta = minv[j];
                    j1 = j;
                }
            }
            if j1 == 0 {
                break; // no column left: cannot happen for n <= m
            }
            for j in 0..=m {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut out = vec![0; n];
    for j in 1..=m {
        if p[j] > 0 {
            out[p[j] - 1] = j - 1;
        }
    }
    out
}

/// The poles of `after` not matched to `targets` compared with the loop `before` they came
/// from: each is matched optimally to a pole of `before` (those shifted away are left out),
/// and the ones that moved by more than `tol` (relative) are returned.
pub fn moved_poles(before: &[C64], after: &[C64], targets: &[C64], tol: f64) -> Vec<MovedPole> {
    let (hit, _) = match_poles(targets, after);
    let rest: Vec<C64> = (0..after.len())
        .filter(|k| !hit.contains(k))
        .map(|k| after[k])
        .collect();
    let (from, _) = match_poles(&rest, before);
    rest.iter()
        .zip(&from)
        .map(|(&a, &b)| MovedPole {
            before: before[b],
            after: a,
            distance: rel(before[b], a),
        })
        .filter(|m| m.distance > tol)
        .collect()
}

/// How much the poles of A + B K move, relative to max(|λ|, 1), per relative change of the
/// gains: every nonzero k_ij is scaled by 1 ± [`GAIN_PERTURBATION`] (two fixed sign
/// patterns) and the largest matched pole change is divided by the perturbation.
pub fn amplification(
    a: &nalgebra::DMatrix<f64>,
    b: &nalgebra::DMatrix<f64>,
    k: &nalgebra::DMatrix<f64>,
    closed: &[C64],
) -> Result<f64, crate::linalg::LinalgError> {
    let mut amp: f64 = 0.0;
    for pattern in 0..2u64 {
        let mut s = 0x9E37_79B9_7F4A_7C15u64.wrapping_add(pattern);
        let kp = k.map(|x| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let sign = if (s >> 33) & 1 == 0 { 1.0 } else { -1.0 };
            x * (1.0 + sign * GAIN_PERTURBATION)
        });
        let vals = crate::linalg::eigenvalues(&(a + b * kp))?;
        let (_, d) = match_poles(closed, &vals);
        amp = amp.max(d / GAIN_PERTURBATION);
    }
    Ok(amp)
}

/// Ok when a placement's amplification `amp` ([`amplification`]) is at most
/// [`MAX_AMPLIFICATION`]; the gains `k` are named in the error.
pub fn require_meaningful(
    method: super::Method,
    amp: f64,
    k: &nalgebra::DMatrix<f64>,
) -> Result<(), DesignError> {
    if amp.is_finite() && amp <= MAX_AMPLIFICATION {
        return Ok(());
    }
    Err(DesignError::IllConditioned {
        method,
        gain: k.amax(),
        perturbation: GAIN_PERTURBATION,
        amplification: amp,
        limit: MAX_AMPLIFICATION,
    })
}

/// Relative residual of the Riccati equation AᵀP + PA − PGP + Q = 0 (G = B R⁻¹ Bᵀ):
/// ‖res‖_F / (‖Q‖_F + 2‖AᵀP‖_F + ‖PGP‖_F), the residual over the size of its terms (so
/// it is 1e-16 for a solution exact to round-off, whatever Q's scale).
pub fn riccati(
    a: &nalgebra::DMatrix<f64>,
    g: &nalgebra::DMatrix<f64>,
    q: &nalgebra::DMatrix<f64>,
    p: &nalgebra::DMatrix<f64>,
) -> f64 {
    let atp = a.transpose() * p;
    let pgp = p * g * p;
    let res = &atp + atp.transpose() - &pgp + q;
    let scale = q.norm() + 2.0 * atp.norm() + pgp.norm();
    res.norm() / scale.max(1e-300)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bottleneck_beats_greedy() {
        // Greedy nearest-first gives 1.1 the pole 1.05 and leaves 3.0 for 1.0 (distance 2.0);
        // the optimal assignment gives 1.0 the pole 1.05 and 1.1 the pole 3.0 (1.9 / 1.1).
        let req = [C64::new(1.1, 0.0), C64::new(1.0, 0.0)];
        let pool = [C64::new(1.05, 0.0), C64::new(3.0, 0.0)];
        let (a, r) = match_poles(&req, &pool);
        assert_eq!(a, vec![1, 0]);
        assert!((r - 1.9 / 1.1).abs() < 1e-12);
        let (a, r) = match_poles(&req[..1], &pool);
        assert_eq!(a, vec![0]);
        assert!((r - 0.05 / 1.1).abs() < 1e-12);
    }

    #[test]
    fn moved_poles_leave_out_the_targets() {
        let before = [
            C64::new(-1.0, 0.0),
            C64::new(-2.0, 0.0),
            C64::new(-3.0, 0.0),
        ];
        let after = [
            C64::new(-5.0, 0.0),
            C64::new(-2.0, 0.0),
            C64::new(-3.3, 0.0),
        ];
        let m = moved_poles(&before, &after, &[C64::new(-5.0, 0.0)], 1e-8);
        assert_eq!(m.len(), 1);
        assert_eq!(m[0].before, C64::new(-3.0, 0.0));
        assert!((m[0].distance - 0.1).abs() < 1e-12);
    }
}
