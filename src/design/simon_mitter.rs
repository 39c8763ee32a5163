//! Simon-Mitter pole shifting (Maizza-Neto 1974, sec. 3.3 and program POLE2): recursive
//! shifts of one pair of closed-loop poles at a time, every other pole left where it was.
//!
//! In modal coordinates z = Wᴴ x (rows of V⁻¹, the thesis's v_iᵀ), the feedback
//! u = g0 (n1 z1 + n2 z2) changes only columns 1 and 2 of the diagonal modal matrix, so the
//! spectrum becomes λ3..λn plus the eigenvalues of the 2 × 2 block (3.10). Matching
//! (s − γ1)(s − γ2) gives, with a_k = p_kᵀ g0 and p_kᵀ = w_kᴴ B (3.13, 3.14):
//!   a1 n1 + a2 n2 = ε1 = γ1 + γ2 − λ1 − λ2,   λ2 a1 n1 + λ1 a2 n2 = ε2 = γ1 γ2 − λ1 λ2.
//! Solved in complex arithmetic this covers real → real, complex → complex (n2 = n1*, the
//! thesis's 3.14.7/3.15 with the errata's correction) and real ↔ complex alike; the gain
//! increment ΔK = g0 (n1 w1ᴴ + n2 w2ᴴ) is real to round-off. g0 is the sign rule (3.12)
//! g0_i = sign(p_1i), read with the eigenvector's phase removed (see `sign_rule`).
//! Eigenvalues and eigenvectors come from `linalg`, which computes them on the balanced loop
//! D⁻¹(A + BK)D (D powers of 2). On Example 3 (tests/design_placement.rs: four shifts of
//! GRG's loop, two of the split open loop) the new loop's poles meet their targets to
//! 2.8e-13 relative to max(|γ|, 1) (`target_error`); an independent check finds the targets
//! to 4.8e-13 and the other poles unmoved to 8.4e-13 (measured 2026-12-17; 6e-10 when the
//! eigenvectors came from the unbalanced loop).
//! Units: poles in rad/s (or w_d), gains in the model's units.

use super::DesignError;
pub use super::spec::{Shift, Source, Target};
use crate::linalg::{self, C64, LinalgError};
use crate::model::arm::rigid::RigidArm;
use crate::model::arm::twolink::TwoLink;
use nalgebra::{DMatrix, Matrix2};

/// Eigenvalues closer than this fraction of the spectral radius count as repeated.
pub const REPEATED_TOL: f64 = 1e-6;

/// Default split of repeated rigid-body poles: rigid stiffness giving ±j 0.5 and ±j 1.0
/// (in the scenario's frequency unit), see [`split_repeated`]. Smaller splits work but the
/// shift's modal gains grow like 1/ε² and it loses accuracy: on Example 3, moving the split
/// pairs to −2.8 ± 2.9j and −1.5 ± 3.7j misses the targets by 8e-4 with ε = 0.01/0.02
/// (gains ~2e4), by 1e-7 with 0.1/0.2, by 3e-10 with 0.5/1.0 (gains of Table 4.7's size).
pub const DEFAULT_SPLIT: [f64; 2] = [0.5, 1.0];

/// What one shift did.
#[derive(Debug, Clone, PartialEq)]
pub struct ShiftStep {
    /// The two poles moved (before), as `linalg::eigenvalues` of A + B K gives them.
    pub moved: [C64; 2],
    /// Their targets.
    pub targets: [C64; 2],
    /// Input direction g0 (entries ±1).
    pub g0: Vec<f64>,
    /// Modal gains n1, n2 (3.13.1).
    pub modal_gains: [C64; 2],
    /// Gain increment ΔK (2 × n).
    pub delta: DMatrix<f64>,
    /// Largest distance of a target from the nearest eigenvalue of the new loop, relative
    /// to max(|γ|, 1): a check of the shift's numerical accuracy.
    pub target_error: f64,
}

/// The result of a sequence of shifts.
#[derive(Debug, Clone, PartialEq)]
pub struct SimonMitter {
    /// Accumulated gains: base plus every ΔK.
    pub gains: DMatrix<f64>,
    /// One entry per shift, in order.
    pub steps: Vec<ShiftStep>,
}

/// Whether a spectrum has repeated (or defective) eigenvalues, as [`split_if_repeated`]
/// tests them before splitting.
pub fn has_repeated(values: &[C64]) -> bool {
    !repeated_poles(values).is_empty()
}

/// Index pairs (i < j) of eigenvalues closer than [`REPEATED_TOL`] × spectral radius.
fn repeated_poles(values: &[C64]) -> Vec<(usize, usize)> {
    let radius = values.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let tol = REPEATED_TOL * radius.max(1e-300);
    let mut out = Vec::new();
    for i in 0..values.len() {
        for j in i + 1..values.len() {
            if (values[i] - values[j]).norm() <= tol {
                out.push((i, j));
            }
        }
    }
    out
}

fn repeated_error(values: &[C64], pairs: &[(usize, usize)]) -> DesignError {
    let list: Vec<String> = pairs
        .iter()
        .map(|&(i, j)| {
            format!(
                "{} ≈ {}",
                linalg::fmt_c(values[i]),
                linalg::fmt_c(values[j])
            )
        })
        .collect();
    DesignError::RepeatedPoles {
        poles: list.join(", "),
    }
}

/// The rigid feedback that splits the rigid-body poles of an arm: K_T = −J diag(ω²) on the
/// θ1, θ2 columns (J the rigid inertia at the operating point), no rate feedback. On the
/// rigid model it puts the four origin poles at ±jω1, ±jω2; on the flexible model nearly so.
/// With the [`DEFAULT_SPLIT`] the position gains are 1/64 and 1/16 of GRG's at ω = 4.
pub fn split_repeated(arm: &TwoLink, omega: [f64; 2]) -> DMatrix<f64> {
    let j = RigidArm::of(arm, arm.params.theta1, arm.params.theta2).inertia;
    let kt = -(j * Matrix2::new(omega[0] * omega[0], 0.0, 0.0, omega[1] * omega[1]));
    let mut k = DMatrix::zeros(2, 2 * arm.dof());
    for r in 0..2 {
        for c in 0..2 {
            k[(r, c)] = kt[(r, c)];
        }
    }
    k
}

/// `k0` plus [`split_repeated`] when A + B k0 has repeated or defective eigenvalues;
/// `k0` unchanged otherwise.
pub fn split_if_repeated(
    arm: &TwoLink,
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k0: DMatrix<f64>,
    omega: [f64; 2],
) -> Result<DMatrix<f64>, DesignError> {
    let values = linalg::eigenvalues(&(a + b * &k0))?;
    if repeated_poles(&values).is_empty() {
        Ok(k0)
    } else {
        Ok(k0 + split_repeated(arm, omega))
    }
}

fn nearest(values: &[C64], z: C64, keep: impl Fn(usize) -> bool) -> Option<usize> {
    (0..values.len())
        .filter(|&i| keep(i))
        .min_by(|&i, &j| (values[i] - z).norm().total_cmp(&(values[j] - z).norm()))
}

/// Select the pair a shift moves: indices into the sorted spectrum.
fn select(values: &[C64], from: Source) -> Result<(usize, usize), DesignError> {
    match from {
        Source::Complex(z) => {
            let i = nearest(values, z, |i| values[i].im > 0.0).ok_or_else(|| {
                DesignError::NoSuchPole {
                    kind: "complex",
                    near: linalg::fmt_c(z),
                }
            })?;
            let j = nearest(values, values[i].conj(), |j| values[j].im < 0.0).ok_or_else(|| {
                DesignError::NoSuchPole {
                    kind: "complex",
                    near: linalg::fmt_c(z),
                }
            })?;
            Ok((i, j))
        }
        Source::Real([r1, r2]) => {
            let none = || DesignError::NoSuchPole {
                kind: "real",
                near: format!("{r1} and {r2}"),
            };
            let i = nearest(values, C64::new(r1, 0.0), |i| values[i].im == 0.0).ok_or_else(none)?;
            let j = nearest(values, C64::new(r2, 0.0), |j| j != i && values[j].im == 0.0)
                .ok_or_else(none)?;
            Ok((i, j))
        }
    }
}

/// The sign rule (3.12) g0_i = sign(p_1i), with the phase of the eigenvector removed:
/// g0_i = sign Re(p_1i p̄_1k), k the largest |p_1k| (so g0_k = +1). For a real pair this is
/// POLE2's sign(p_1i) up to a common sign, which cancels in ΔK (n ∝ 1/(pᵀ g0)). For a
/// complex pair POLE2 takes sign(Re p_1i), or sign(Im p_1i) when the pair is on the
/// imaginary axis; both depend on the phase its eigenvector routine happened to give, and
/// the "on the axis" test is decided by round-off (Example 3's split poles have
/// Re λ = 1e-12 unbalanced, −1e-15 balanced, and their Re p_1i are round-off, 1e-10 of
/// |p_1i|), which flipped g0 and the whole design. With p_1 rotated so that its largest
/// component is real, both of POLE2's branches become this rule whenever the components
/// are (nearly) in phase or in anti-phase, as they are for the arm's modes.
fn sign_rule(p1: &[C64]) -> Vec<f64> {
    if p1.len() == 1 {
        return vec![1.0];
    }
    let k = (0..p1.len())
        .max_by(|&i, &j| p1[i].norm().total_cmp(&p1[j].norm()))
        .unwrap_or(0);
    p1.iter()
        .map(|z| {
            if (z * p1[k].conj()).re >= 0.0 {
                1.0
            } else {
                -1.0
            }
        })
        .collect()
}

/// One shift on the closed loop A + B K: returns the gain increment (K itself unchanged).
/// The eigenvectors come from [`linalg::eigen_lr`], which works on the balanced loop.
pub fn shift_pair(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
    shift: &Shift,
) -> Result<ShiftStep, DesignError> {
    let acl = a + b * k;
    let values = linalg::eigenvalues(&acl)?;
    let rep = repeated_poles(&values);
    if !rep.is_empty() {
        return Err(repeated_error(&values, &rep));
    }
    let e = linalg::eigen_lr(&acl).map_err(|err| match err {
        LinalgError::Defective { near, .. } => DesignError::RepeatedPoles { poles: near },
        other => DesignError::Linalg(other),
    })?;
    let (i1, i2) = select(&e.values, shift.from)?;
    let (l1, l2) = (e.values[i1], e.values[i2]);
    let (g1, g2) = match shift.to {
        Target::Complex(z) => (z, z.conj()),
        Target::Real([r1, r2]) => (C64::new(r1, 0.0), C64::new(r2, 0.0)),
    };
    // A double pole made along one direction g0 is defective: refuse it, whether the two
    // targets coincide or a target meets a pole the loop keeps.
    let radius = e.values.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let tol = REPEATED_TOL * radius.max(g1.norm()).max(1e-300);
    if (g1 - g2).norm() <= tol {
        return Err(DesignError::RepeatedTarget {
            target: g1,
            count: 2,
            inputs: 1,
            why: "a shift moves its two poles along one input direction g0",
        });
    }
    for (k, &z) in e.values.iter().enumerate() {
        if k == i1 || k == i2 {
            continue;
        }
        for g in [g1, g2] {
            if (g - z).norm() <= tol {
                return Err(DesignError::TargetOnExistingPole { target: g, pole: z });
            }
        }
    }
    let r = b.ncols();
    let bc = b.map(|x| C64::new(x, 0.0));
    let pt = e.left.adjoint() * &bc; // mode controllability Pᵀ = Wᴴ B (3.4.3)
    let p1: Vec<C64> = (0..r).map(|c| pt[(i1, c)]).collect();
    let p2: Vec<C64> = (0..r).map(|c| pt[(i2, c)]).collect();
    // Sign rule (3.12), read independently of the eigenvector's arbitrary phase.
    let g0 = sign_rule(&p1);
    let dot = |p: &[C64]| -> C64 { p.iter().zip(&g0).map(|(z, g)| z * *g).sum() };
    let norm = |p: &[C64]| p.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    let (a1, a2) = (dot(&p1), dot(&p2));
    let scale = norm(&p1).max(norm(&p2)).max(1e-300);
    let amin = a1.norm().min(a2.norm());
    if amin <= 1e-12 * scale || amin == 0.0 {
        return Err(DesignError::Uncontrollable {
            pair: format!("{}, {}", linalg::fmt_c(l1), linalg::fmt_c(l2)),
            value: amin,
        });
    }
    let eps1 = g1 + g2 - l1 - l2;
    let eps2 = g1 * g2 - l1 * l2;
    let x1 = (eps2 - l1 * eps1) / (l2 - l1);
    let x2 = eps1 - x1;
    let (n1, n2) = (x1 / a1, x2 / a2);
    let w1h = e.left.column(i1).adjoint();
    let w2h = e.left.column(i2).adjoint();
    let row = w1h * n1 + w2h * n2;
    let n = a.nrows();
    let mut delta = DMatrix::zeros(r, n);
    let mut imag: f64 = 0.0;
    let mut real: f64 = 0.0;
    for c in 0..r {
        for j in 0..n {
            let v = row[j] * g0[c];
            delta[(c, j)] = v.re;
            imag = imag.max(v.im.abs());
            real = real.max(v.re.abs());
        }
    }
    if imag > 1e-6 * real.max(1e-300) {
        return Err(DesignError::ComplexGains {
            poles: [l1, l2],
            imag,
        });
    }
    let after = linalg::eigenvalues(&(acl + b * &delta))?;
    let target_error = [g1, g2]
        .iter()
        .map(|g| {
            after
                .iter()
                .map(|z| (z - g).norm())
                .fold(f64::INFINITY, f64::min)
                / g.norm().max(1.0)
        })
        .fold(0.0, f64::max);
    // Report the moved poles as `linalg::eigenvalues` gives them (the pole table shown).
    let m1 = nearest(&values, l1, |_| true).unwrap_or(0);
    let m2 = nearest(&values, l2, |j| j != m1).unwrap_or(0);
    Ok(ShiftStep {
        moved: [values[m1], values[m2]],
        targets: [g1, g2],
        g0,
        modal_gains: [n1, n2],
        delta,
        target_error,
    })
}

/// Apply `shifts` in order starting from the base gains `k0`; each step's ΔK is added to the
/// accumulated gains (POLE2's GSTO). Fails on repeated poles at any step.
pub fn simon_mitter(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k0: &DMatrix<f64>,
    shifts: &[Shift],
) -> Result<SimonMitter, DesignError> {
    if k0.nrows() != b.ncols() || k0.ncols() != a.nrows() {
        return Err(DesignError::GainShape {
            what: "base gains",
            expected: (b.ncols(), a.nrows()),
            got: k0.shape(),
        });
    }
    let mut k = k0.clone();
    let mut steps = Vec::with_capacity(shifts.len());
    for (i, s) in shifts.iter().enumerate() {
        if let Target::Complex(z) = s.to
            && z.im < 0.0
        {
            return Err(DesignError::TargetBelowAxis {
                key: format!("control.shift[{i}].to"),
                re: z.re,
                im: z.im,
            });
        }
        let step = shift_pair(a, b, &k, s)?;
        k += &step.delta;
        steps.push(step);
    }
    Ok(SimonMitter { gains: k, steps })
}
