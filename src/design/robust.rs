//! Robust multi-input pole placement (Kautsky, Nichols & Van Dooren 1985, method 0): place
//! every closed-loop pole of x' = A x + B u, u = K x, choosing the eigenvectors to make the
//! eigenvector matrix X as well conditioned as the input freedom allows (each eigenvalue's
//! condition number ≤ κ2(X); method 0 increases |det X| of the column-normalized X).
//!
//! With B = U0 Z (U0 orthonormal, Z square) and U1 the orthogonal complement of range B, the
//! eigenvector for λ_j must lie in S_j = null(U1ᵀ (A − λ_j I)) (dimension m). Method 0 sweeps
//! the columns: x_j := the projection onto S_j of the direction orthogonal to all other
//! columns. Complex targets come in conjugate pairs; the partner column is kept as the
//! conjugate (x_j*), so X Λ X⁻¹ and K = Z⁻¹ U0ᵀ (X Λ X⁻¹ − A) are real. Each sweep then
//! does Tits and Yang's exact two-column updates: every pair of real targets, and every
//! conjugate pair (x, x̄) as one unit; method 0 alone converges slowly for real targets
//! (~600 sweeps on KNV example 1) and does not reach a maximum for complex ones.
//! Refused before any sweep: a target asked for more than rank B times, and an open-loop
//! mode that no feedback moves unless it is a target (`design::verify` then checks what the
//! gains achieved).
//! Units: poles in rad/s (w_d), gains in the model's units.

use super::DesignError;
use crate::linalg::C64;
use nalgebra::DMatrix;

/// Default number of method-0 sweeps over all columns.
pub const DEFAULT_SWEEPS: usize = 60;

/// A robust placement.
#[derive(Debug, Clone)]
pub struct Robust {
    /// K (m × n).
    pub gains: DMatrix<f64>,
    /// The requested poles, conjugates included, in the order given.
    pub requested: Vec<C64>,
    /// The achieved poles (eigenvalues of A + B K), each matched to the requested one.
    pub achieved: Vec<C64>,
    /// Eigenvalue condition numbers κ_j of the achieved poles, in the same order.
    pub condition: Vec<f64>,
    /// |det X| of the column-normalized eigenvector matrix (1: orthogonal, 0: singular).
    pub det_x: f64,
    /// |det X| of the starting eigenvectors (projections of fixed pseudo-random vectors).
    pub det_x_start: f64,
    /// Sweeps done.
    pub sweeps: usize,
}

/// Expand targets given as [re, im] (im > 0: the conjugate pair; im = 0: one real pole)
/// into the full list.
pub fn expand_targets(t: &[Vec<f64>]) -> Result<Vec<C64>, DesignError> {
    let mut out = Vec::new();
    for (i, v) in t.iter().enumerate() {
        match v.as_slice() {
            [re, im] if re.is_finite() && im.is_finite() => {
                if *im == 0.0 {
                    out.push(C64::new(*re, 0.0));
                } else {
                    out.push(C64::new(*re, im.abs()));
                    out.push(C64::new(*re, -im.abs()));
                }
            }
            _ => {
                return Err(DesignError::BadTarget {
                    index: i,
                    got: v.clone(),
                });
            }
        }
    }
    Ok(out)
}

/// Orthonormal basis of the full space from an SVD of `m` padded to n × n: columns sorted by
/// descending singular value (the first rank(m) span range m).
fn full_left_basis(m: &DMatrix<C64>) -> Option<(DMatrix<C64>, Vec<f64>)> {
    let n = m.nrows();
    let mut padded = DMatrix::<C64>::zeros(n, n);
    let c = m.ncols().min(n);
    padded.view_mut((0, 0), (n, c)).copy_from(&m.columns(0, c));
    let svd = padded.svd(true, false);
    let u = svd.u?;
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&i, &j| svd.singular_values[j].total_cmp(&svd.singular_values[i]));
    let basis = DMatrix::from_fn(n, n, |r, k| u[(r, idx[k])]);
    let sv = idx.iter().map(|&i| svd.singular_values[i]).collect();
    Some((basis, sv))
}

fn complexify(m: &DMatrix<f64>) -> DMatrix<C64> {
    m.map(|x| C64::new(x, 0.0))
}

/// Deterministic pseudo-random start vector.
fn start_vector(n: usize, seed: usize) -> nalgebra::DVector<C64> {
    let mut s = (seed as u64)
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    nalgebra::DVector::from_fn(n, |_, _| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        C64::new(((s >> 11) as f64) / ((1u64 << 53) as f64) - 0.5, 0.0)
    })
}

/// Place the poles `targets` (conjugate pairs complete; see [`expand_targets`]) by KNV
/// method 0 with at most `sweeps` sweeps.
pub fn place(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    targets: &[C64],
    sweeps: usize,
) -> Result<Robust, DesignError> {
    let (n, m) = (a.nrows(), b.ncols());
    if !a.is_square() || b.nrows() != n || m == 0 || m > n {
        return Err(DesignError::PlacementShape {
            a: a.shape(),
            b: b.shape(),
        });
    }
    if targets.len() != n {
        return Err(DesignError::TargetCount {
            given: targets.len(),
            states: n,
        });
    }
    // Pair each complex target with its conjugate.
    let mut partner: Vec<Option<usize>> = vec![None; n];
    for i in 0..n {
        if targets[i].im == 0.0 || partner[i].is_some() {
            continue;
        }
        let j = (0..n)
            .find(|&j| {
                j != i
                    && partner[j].is_none()
                    && (targets[j] - targets[i].conj()).norm() <= 1e-12 * targets[i].norm()
            })
            .ok_or(DesignError::NoConjugate { target: targets[i] })?;
        partner[i] = Some(j);
        partner[j] = Some(i);
    }
    let (ub, sb) = full_left_basis(&complexify(b)).ok_or(DesignError::SvdFailed { what: "B" })?;
    if sb[m - 1] <= 1e-12 * sb[0] {
        return Err(DesignError::RankDeficientInput);
    }
    refuse_repeated(targets, m)?;
    refuse_uncontrollable(a, b, targets)?;
    let u0 = ub.columns(0, m).map(|z| z.re);
    let u1 = ub.columns(m, n - m).map(|z| z.re);
    let z = u0.transpose() * b;
    // Admissible subspaces S_j (n × m, orthonormal).
    let mut spaces: Vec<DMatrix<C64>> = Vec::with_capacity(n);
    for (j, &lam) in targets.iter().enumerate() {
        if let Some(p) = partner[j]
            && p < j
        {
            let s = spaces[p].map(|z| z.conj());
            spaces.push(s);
            continue;
        }
        let shifted = complexify(a) - DMatrix::<C64>::identity(n, n) * lam;
        let mj = complexify(&u1).transpose() * shifted; // (n−m) × n
        let (basis, _) = full_left_basis(&mj.adjoint()).ok_or(DesignError::SvdFailed {
            what: "U1ᵀ(A − λI) (the admissible subspace)",
        })?;
        let mut s = basis.columns(n - m, m).into_owned();
        if lam.im == 0.0 {
            // A real basis of the (real) null space: real parts, re-orthonormalized.
            let re = s.map(|z| z.re);
            let im = s.map(|z| z.im);
            let both = DMatrix::from_fn(
                n,
                2 * m,
                |r, c| if c < m { re[(r, c)] } else { im[(r, c - m)] },
            );
            let (bb, _) = full_left_basis(&complexify(&both)).ok_or(DesignError::SvdFailed {
                what: "a real admissible subspace",
            })?;
            s = bb.columns(0, m).map(|z| C64::new(z.re, 0.0));
        }
        spaces.push(s);
    }
    // Start: projections of fixed pseudo-random vectors.
    let mut x = DMatrix::<C64>::zeros(n, n);
    for j in 0..n {
        if let Some(p) = partner[j]
            && p < j
        {
            let c = x.column(p).map(|z| z.conj());
            x.set_column(j, &c);
            continue;
        }
        let s = &spaces[j];
        let mut v = s * (s.adjoint() * start_vector(n, j + 1));
        if lam_is_complex(targets[j]) {
            v += s * (s.adjoint() * start_vector(n, 1000 + j)) * C64::new(0.0, 1.0);
        }
        let nv = v.norm();
        x.set_column(j, &(v.unscale(nv.max(1e-300))));
    }
    let det_x_start = x.determinant().norm();
    let mut det_prev = det_x_start;
    let mut done = 0;
    for sweep in 0..sweeps {
        done = sweep + 1;
        for j in 0..n {
            if let Some(p) = partner[j]
                && p < j
            {
                continue;
            }
            let others = DMatrix::from_fn(n, n - 1, |r, c| x[(r, if c < j { c } else { c + 1 })]);
            let Some((basis, _)) = full_left_basis(&others) else {
                continue;
            };
            let y = basis.column(n - 1).into_owned();
            let s = &spaces[j];
            let mut v = s * (s.adjoint() * &y);
            if targets[j].im == 0.0 {
                let re = v.map(|z| C64::new(z.re, 0.0));
                let im = v.map(|z| C64::new(z.im, 0.0));
                v = if re.norm() >= im.norm() { re } else { im };
            }
            let nv = v.norm();
            if nv <= 1e-12 {
                continue;
            }
            let v = v.unscale(nv);
            x.set_column(j, &v);
            if let Some(p) = partner[j] {
                x.set_column(p, &v.map(|z| z.conj()));
            }
        }
        pair_sweep(&mut x, &spaces, targets, &partner);
        let det = x.determinant().norm();
        if (det - det_prev).abs() <= 1e-10 * det.max(1e-300) {
            break;
        }
        det_prev = det;
    }
    let det_x = x.determinant().norm();
    let xinv = x.clone().try_inverse().ok_or(DesignError::Unassignable {
        reason: "the eigenvector matrix is singular",
    })?;
    let lam = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(targets));
    let target_a = (&x * lam * xinv).map(|z| z.re);
    let zinv = z.try_inverse().ok_or(DesignError::Singular {
        what: "B's range basis",
    })?;
    let gains = zinv * u0.transpose() * (target_a - a);
    let cl = super::sensitivity::ClosedLoop::new(a, b, &gains)?;
    // Each target's achieved pole by optimal assignment (super::verify::match_poles).
    let (assign, _) = super::verify::match_poles(targets, cl.values());
    let achieved = assign.iter().map(|&k| cl.values()[k]).collect();
    let condition = assign.iter().map(|&k| cl.condition[k]).collect();
    Ok(Robust {
        gains,
        requested: targets.to_vec(),
        achieved,
        condition,
        det_x,
        det_x_start,
        sweeps: done,
    })
}

/// Two targets closer than this (relative to max(|t|, 1)) are the same pole.
const SAME_TARGET: f64 = 1e-9;

/// Refuse a target asked for more than `m` (= rank B) times: its copies need independent
/// eigenvectors in its m-dimensional admissible space S_j, and there are only m (three
/// copies of −3 ± 3j on Example 3 gave poles at +4.18 and +13.73 with no error).
fn refuse_repeated(targets: &[C64], m: usize) -> Result<(), DesignError> {
    for (i, &t) in targets.iter().enumerate() {
        let count = targets
            .iter()
            .filter(|&&u| (u - t).norm() <= SAME_TARGET * t.norm().max(1.0))
            .count();
        let first = targets[..i]
            .iter()
            .all(|&u| (u - t).norm() > SAME_TARGET * t.norm().max(1.0));
        if count > m && first {
            return Err(DesignError::RepeatedTarget {
                target: t,
                count,
                inputs: m,
                why: "B has rank m, so each value's eigenvectors lie in an m-dimensional space",
            });
        }
    }
    Ok(())
}

/// An open-loop pole still present, to this relative distance, in both loops closed by
/// [`refuse_uncontrollable`]'s test gains is uncontrollable.
const UNCONTROLLABLE: f64 = 1e-9;

/// Refuse an open-loop mode that no feedback moves, unless it is itself a target. The test
/// is the definition (Popov-Belevitch-Hautus: a mode is uncontrollable exactly when it is an
/// eigenvalue of A + B K for every K): two fixed pseudo-random gains scaled so that
/// ‖B K‖ = ‖A‖ move every controllable pole far (on any scale: the SI arm's origin modes
/// and its 3e4 rad/s ones alike, where a singular-value test against ‖A‖ cannot tell the
/// rigid-body modes from uncontrollable ones), and an eigenvalue of A found in both loops
/// is refused. The measure reported is its largest relative distance in the two loops.
fn refuse_uncontrollable(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    targets: &[C64],
) -> Result<(), DesignError> {
    let (n, m) = (a.nrows(), b.ncols());
    let open = crate::linalg::eigenvalues(a)?;
    let mut loops = Vec::with_capacity(2);
    for seed in [7usize, 11] {
        let v = start_vector(m * n, seed);
        let r = DMatrix::from_fn(m, n, |i, j| v[i * n + j].re);
        let scale = a.norm().max(1e-300) / (b * &r).norm().max(1e-300);
        loops.push(crate::linalg::eigenvalues(&(a + b * r * scale))?);
    }
    let dist = |lam: C64, vals: &[C64]| {
        vals.iter()
            .map(|&z| super::verify::rel(lam, z))
            .fold(f64::INFINITY, f64::min)
    };
    for &lam in &open {
        if targets.iter().any(|&t| super::verify::rel(t, lam) <= 1e-8) {
            continue;
        }
        let measure = loops.iter().map(|l| dist(lam, l)).fold(0.0, f64::max);
        if measure <= UNCONTROLLABLE {
            return Err(DesignError::UncontrollableMode { pole: lam, measure });
        }
    }
    Ok(())
}

/// Real orthonormal basis (n × 2) of the orthogonal complement of the span of `others`
/// (n × (n−2), closed under conjugation: real columns and conjugate pairs), or None when
/// the columns are not independent.
fn real_complement(others: &DMatrix<C64>) -> Option<DMatrix<f64>> {
    let n = others.nrows();
    let p = others.ncols();
    if p == 0 {
        return Some(DMatrix::identity(n, 2));
    }
    // [Re, Im] spans the same real subspace; zero padding makes U square (n × n).
    let mut both = DMatrix::<f64>::zeros(n, 2 * p + n);
    for r in 0..n {
        for c in 0..p {
            both[(r, c)] = others[(r, c)].re;
            both[(r, p + c)] = others[(r, c)].im;
        }
    }
    let svd = both.svd(true, false);
    let u = svd.u?;
    let mut idx: Vec<usize> = (0..svd.singular_values.len()).collect();
    idx.sort_by(|&i, &j| svd.singular_values[j].total_cmp(&svd.singular_values[i]));
    let sv = &svd.singular_values;
    if idx.len() < n || sv[idx[n - 3]] <= 1e-12 * sv[idx[0]] {
        return None;
    }
    Some(DMatrix::from_fn(n, 2, |r, c| u[(r, idx[n - 2 + c])]))
}

/// The rank-2 update of Tits and Yang (1996) for every pair of real targets: with the other
/// n − 2 columns fixed, |det X| ∝ |det(Qᵀ[x_i x_j])| (Q: a real orthonormal basis of their
/// complement); over x_i = S_i a, x_j = S_j b (a, b real unit) this is aᵀ (M_iᵀ J M_j) b with
/// M = Qᵀ S, J = [[0, 1], [−1, 0]], maximized exactly by the leading singular pair. It never
/// decreases |det X| and converges far faster than the one-column updates alone (KNV
/// example 1: method 0 needs ~600 sweeps to reach |det X| = 0.66014).
fn pair_sweep(
    x: &mut DMatrix<C64>,
    spaces: &[DMatrix<C64>],
    targets: &[C64],
    partner: &[Option<usize>],
) {
    let n = x.nrows();
    let real: Vec<usize> = (0..n).filter(|&j| targets[j].im == 0.0).collect();
    let jm = nalgebra::Matrix2::new(0.0, 1.0, -1.0, 0.0);
    for (ii, &i) in real.iter().enumerate() {
        for &j in &real[ii + 1..] {
            let keep: Vec<usize> = (0..n).filter(|&c| c != i && c != j).collect();
            let others = DMatrix::from_fn(n, n - 2, |r, c| x[(r, keep[c])]);
            let Some(q) = real_complement(&others) else {
                continue;
            };
            let si = spaces[i].map(|z| z.re);
            let sj = spaces[j].map(|z| z.re);
            let mi = q.transpose() * &si; // 2 × m
            let mj = q.transpose() * &sj;
            let jd = DMatrix::from_fn(2, 2, |r, c| jm[(r, c)]);
            let g = mi.transpose() * jd * mj; // m × m
            let svd = g.svd(true, true);
            let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
                continue;
            };
            let k = svd.singular_values.imax();
            if svd.singular_values[k] <= 0.0 {
                continue;
            }
            let xi = &si * u.column(k);
            let xj = &sj * vt.row(k).transpose();
            x.set_column(i, &xi.map(|v| C64::new(v, 0.0)));
            x.set_column(j, &xj.map(|v| C64::new(v, 0.0)));
        }
    }
    complex_pair_sweep(x, spaces, targets, partner);
}

/// The same exact two-column update for a conjugate pair (x, x̄) (Tits and Yang 1996):
/// |det[X_o, x, x̄]| = 2 |det[X_o, u, v]| with x = u + i v = S c, c = a + i b. With Q a real
/// orthonormal basis of the complement of X_o, |det X| ∝ |(Qᵀu)ᵀ J (Qᵀv)| = |zᵀ G z|,
/// z = (a, b) real with ‖z‖ = ‖x‖ = 1, u = [S_r, −S_i] z, v = [S_i, S_r] z: maximized by
/// the eigenvector of (G + Gᵀ)/2 of largest |eigenvalue|. Method 0's one-column step for a
/// complex column (kept, x̄ following) does not maximize over the pair; without this update
/// KNV example 1 with −1 ± 2j, −5, −8 stops at |det X| 0.326 where a 1e-4 step of x still
/// gains 1.4e-4.
///
/// The partner of each column is the one [`place`] paired it with: with a pair repeated,
/// "the first conjugate in the list" would pair both copies with the same column, break
/// X's conjugate structure and leave X Λ X⁻¹ complex (its dropped imaginary part missed a
/// repeated Example 3 pair by 1e-3).
fn complex_pair_sweep(
    x: &mut DMatrix<C64>,
    spaces: &[DMatrix<C64>],
    targets: &[C64],
    partner: &[Option<usize>],
) {
    let n = x.nrows();
    let jm = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
    for j in 0..n {
        if targets[j].im <= 0.0 {
            continue;
        }
        let Some(p) = partner[j] else {
            continue;
        };
        let keep: Vec<usize> = (0..n).filter(|&c| c != j && c != p).collect();
        let others = DMatrix::from_fn(n, n - 2, |r, c| x[(r, keep[c])]);
        let Some(q) = real_complement(&others) else {
            continue;
        };
        let s = &spaces[j];
        let m = s.ncols();
        let (sr, si) = (s.map(|z| z.re), s.map(|z| z.im));
        let lu = DMatrix::from_fn(
            n,
            2 * m,
            |r, c| if c < m { sr[(r, c)] } else { -si[(r, c - m)] },
        );
        let lv = DMatrix::from_fn(
            n,
            2 * m,
            |r, c| if c < m { si[(r, c)] } else { sr[(r, c - m)] },
        );
        let g = (q.transpose() * lu).transpose() * &jm * (q.transpose() * lv);
        let gs = (&g + g.transpose()) * 0.5;
        let eig = gs.symmetric_eigen();
        let k = eig.eigenvalues.iamax();
        if eig.eigenvalues[k] == 0.0 {
            continue;
        }
        let z = eig.eigenvectors.column(k);
        let c = nalgebra::DVector::from_fn(m, |r, _| C64::new(z[r], z[m + r]));
        let v = s * c;
        let nv = v.norm();
        if nv <= 1e-12 {
            continue;
        }
        let v = v.unscale(nv);
        x.set_column(j, &v);
        x.set_column(p, &v.map(|z| z.conj()));
    }
}

fn lam_is_complex(z: C64) -> bool {
    z.im != 0.0
}
