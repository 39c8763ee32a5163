//! Independent check of the transfer-matrix model on non-uniform chains with point
//! elements: a cubic-Hermite finite-element model of the same beam (each transfer-matrix
//! element cut into `SUB` finite elements), its natural frequencies from K v = ω² M v and
//! its tip-displacement / base-torque zeros from the second-order Rosenbrock pencil
//! [[K − ω²M, −b], [cᵀ, 0]] (zeros at ω² = −s² < 0). Both avoid QZ (faer 0.24.4's
//! `generalized_eigen` panics with an integer overflow in aggressive early deflation on
//! some pencils of order ~100 and more): poles by Cholesky M = LLᵀ and the symmetric
//! eigenvalues of L⁻¹KL⁻ᵀ; zeros by eliminating the constraint (c = e_tip drops the tip
//! displacement column, the free torque drops the base-rotation row) and the eigenvalues
//! 1/ω² of K'⁻¹M' (nalgebra Schur). Hermite elements converge as h⁴: with 40 per element the
//! 6th pole is good to ~1e-6 (6e-6 with 24), the zeros to ~1e-8: tolerance 2e-6.

use flexarm::model::beam::tmm::{Beam, Boundary, Element, RootKind};
use nalgebra::DMatrix;

const SUB: usize = 40;

struct Fem {
    k: DMatrix<f64>,
    m: DMatrix<f64>,
    /// Index of the base rotation and tip displacement DOFs.
    theta0: usize,
    w_tip: usize,
}

/// Pinned-free FE model: DOFs (w_i, θ_i) per node with w_0 removed; hub inertia on θ_0,
/// tip mass on w_N, tip rotary inertia on θ_N.
fn fem(els: &[Element], hub: f64, tip_mass: f64, tip_inertia: f64) -> Fem {
    let nodes = els.len() * SUB + 1;
    let n = 2 * nodes;
    let mut k = DMatrix::zeros(n, n);
    let mut m = DMatrix::zeros(n, n);
    let mut e = 0;
    for el in els {
        let h = el.length / SUB as f64;
        let (a, c) = (el.ei / h.powi(3), el.mass_per_length * h / 420.0);
        #[rustfmt::skip]
        let ke = [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
        ];
        #[rustfmt::skip]
        let me = [
            [156.0, 22.0 * h, 54.0, -13.0 * h],
            [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
            [54.0, 13.0 * h, 156.0, -22.0 * h],
            [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
        ];
        for _ in 0..SUB {
            for i in 0..4 {
                for j in 0..4 {
                    k[(2 * e + i, 2 * e + j)] += a * ke[i][j];
                    m[(2 * e + i, 2 * e + j)] += c * me[i][j];
                }
            }
            e += 1;
        }
    }
    m[(1, 1)] += hub;
    m[(n - 2, n - 2)] += tip_mass;
    m[(n - 1, n - 1)] += tip_inertia;
    // Remove w_0 (pinned base).
    let k = k.remove_row(0).remove_column(0);
    let m = m.remove_row(0).remove_column(0);
    Fem {
        k,
        m,
        theta0: 0,
        w_tip: n - 3,
    }
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

/// Natural frequencies ω > 0 of the FE model (the rigid pole at 0 dropped).
fn fem_poles(f: &Fem) -> Vec<f64> {
    let chol = f.m.clone().cholesky().unwrap();
    let l_inv = chol.l().try_inverse().unwrap();
    let a = &l_inv * &f.k * l_inv.transpose();
    let a = 0.5 * (&a + a.transpose());
    let vals: Vec<f64> = a.symmetric_eigenvalues().iter().copied().collect();
    let top = vals.iter().fold(0.0f64, |m, l| m.max(l.abs()));
    sorted(
        vals.into_iter()
            .filter(|l| *l > 1e-12 * top)
            .map(f64::sqrt)
            .collect(),
    )
}

/// Real zeros s > 0 of tip displacement / base torque of the FE model.
fn fem_zeros(f: &Fem) -> Vec<f64> {
    let k = f.k.clone().remove_row(f.theta0).remove_column(f.w_tip);
    let m = f.m.clone().remove_row(f.theta0).remove_column(f.w_tip);
    // Eigenvalues μ = 1/ω² of K'⁻¹M': the low zeros are the large μ, computed to full
    // relative accuracy (K' is invertible: the rigid mode moves the tip).
    let a = k.lu().solve(&m).unwrap();
    let vals = a.complex_eigenvalues();
    let top = vals.iter().fold(0.0f64, |t, l| t.max(l.norm()));
    sorted(
        vals.iter()
            .filter(|l| l.re < 0.0 && l.im.abs() <= 1e-8 * l.norm() && l.norm() > 1e-9 * top)
            .map(|l| (-1.0 / l.re).sqrt())
            .collect(),
    )
}

fn compare(label: &str, tmm: &[f64], fem: &[f64], count: usize) {
    assert!(
        tmm.len() >= count && fem.len() >= count,
        "{label}: {tmm:?} / {fem:?}"
    );
    for k in 0..count {
        let rel = (tmm[k] - fem[k]).abs() / tmm[k];
        assert!(
            rel < 2e-6,
            "{label} root {}: tmm {} fem {} ({rel:.1e})",
            k + 1,
            tmm[k],
            fem[k]
        );
    }
}

/// A stepped and tapered chain with strong contrasts (EI over 3 decades, μ over 1.5),
/// hub inertia, tip mass and tip rotary inertia: the first 6 poles and the first 5 zeros.
/// The transfer-matrix search must also find exactly as many roots as the FE model below
/// a frequency between the FE's 6th and 7th root.
#[test]
fn stepped_chain_with_point_elements_matches_fem() {
    let els = vec![
        Element {
            length: 0.3,
            mass_per_length: 3.0,
            ei: 40.0,
        },
        Element {
            length: 0.5,
            mass_per_length: 1.0,
            ei: 2.0,
        },
        Element {
            length: 0.2,
            mass_per_length: 0.4,
            ei: 0.5,
        },
        Element {
            length: 0.4,
            mass_per_length: 0.1,
            ei: 0.04,
        },
    ];
    for (hub, tip_mass, tip_inertia) in [(0.0, 0.0, 0.0), (0.2, 0.05, 0.0), (0.05, 0.02, 2e-3)] {
        let f = fem(&els, hub, tip_mass, tip_inertia);
        let (fp, fz) = (fem_poles(&f), fem_zeros(&f));
        let beam = Beam::new(els.clone(), Boundary::PinnedFree)
            .unwrap()
            .with_point_elements(hub, tip_mass, tip_inertia)
            .unwrap();
        let label = format!("J_h {hub}, m_t {tip_mass}, J_t {tip_inertia}");
        let to_p = 0.5 * (fp[5] + fp[6]);
        let to_z = 0.5 * (fz[4] + fz[5]);
        let p = beam.roots(RootKind::Poles, 0.0, to_p).unwrap();
        let z = beam.roots(RootKind::Zeros, 0.0, to_z).unwrap();
        assert_eq!(
            (p.count, z.count),
            (6, 5),
            "{label}: {:?} {:?}",
            p.roots,
            z.roots
        );
        compare(&format!("{label} poles"), &p.roots, &fp, 6);
        compare(&format!("{label} zeros"), &z.roots, &fz, 5);
    }
}

/// A huge tip rotary inertia (10³ times the link's base inertia) creates a pair of zeros
/// off the real s axis near the origin (here on the imaginary axis). The certified search must not report them as real
/// zeros: it returns the real ones (matching the FE model's) and counts the pair as
/// `off_axis`; the FE pencil shows the same pair as eigenvalues ω² that are not negative
/// real, of small magnitude.
#[test]
fn off_axis_zero_pair_is_recognised() {
    let (mu, ei, l) = (0.04775, 1.0e7 * 0.125 / 12.0, 40.0);
    let els = vec![
        Element {
            length: l / 5.0,
            mass_per_length: mu,
            ei
        };
        5
    ];
    let jt = 1e3 * mu * l.powi(3) / 3.0;
    let f = fem(&els, 0.0, 0.0, jt);
    let fz = fem_zeros(&f);
    let k = f.k.clone().remove_row(f.theta0).remove_column(f.w_tip);
    let m = f.m.clone().remove_row(f.theta0).remove_column(f.w_tip);
    let vals = k.lu().solve(&m).unwrap().complex_eigenvalues();
    let top = vals.iter().fold(0.0f64, |t, l| t.max(l.norm()));
    let off: Vec<_> = vals
        .iter()
        .filter(|l| l.norm() > 1e-9 * top && !(l.re < 0.0 && l.im.abs() <= 1e-8 * l.norm()))
        .filter(|l| 1.0 / l.norm() < 100.0f64.powi(2))
        .collect();
    let beam = Beam::new(els, Boundary::PinnedFree)
        .unwrap()
        .with_point_elements(0.0, 0.0, jt);
    let z = beam.unwrap().zeros(0.0, 100.0).unwrap();
    // One FE eigenvalue ω² > 0 (a zero pair s = ±iω, ω ≈ 0.07 rad/s) = two roots s.
    assert_eq!(
        (z.count, z.off_axis, off.len()),
        (2, 2, 1),
        "{:?} {off:?}",
        z.roots
    );
    assert!(off[0].re > 0.0 && off[0].im == 0.0);
    compare("huge tip inertia zeros", &z.roots, &fz, 2);
}
