//! The design methods and studies against the 1974 thesis (Maizza-Neto, ch. III-IV), the
//! errata's re-derivation (notes/errata.md), analytic solutions and identities: GRG (Tables
//! 4.6-4.8, 4.10b), sensitivities, LQR, bandwidth, formulations, failure analysis, sweeps.
//! Pole placement (Simon-Mitter, robust) is in design_placement.rs. Tolerances are stated
//! at each assertion with where they come from.

use flexarm::design::bandwidth::BandwidthOptions;
use flexarm::design::failure::cross_gains;
use flexarm::design::failure::failure_analysis;
use flexarm::design::lqr::lqr;
use flexarm::design::sensitivity::{ClosedLoop, default_poles, nonzero_gains, what_if};
use flexarm::design::{DesignError, gain_name, parse_gain_name};
use flexarm::linalg::{self, C64};
use flexarm::scenario::{Method, Scenario};
use flexarm::spectrum::dominant;
use flexarm::study::bandwidth;
use flexarm::study::sweep::{compare_formulations, linspace, sweep_key};
use nalgebra::DMatrix;
use std::sync::atomic::AtomicBool;

fn example3() -> Scenario {
    let path = format!("{}/scenarios/example3.toml", env!("CARGO_MANIFEST_DIR"));
    Scenario::load(std::path::Path::new(&path)).unwrap()
}

/// Example 3 with GRG ω = 4, ζ = 0.7 (Table 4.6/4.8): A, B, K.
fn grg_loop() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let a = flexarm::study::analyse(&example3()).unwrap();
    (
        a.linear.a.clone(),
        a.linear.b.clone(),
        a.gains.clone().unwrap(),
    )
}

fn close(z: C64, re: f64, im: f64, tol: f64) -> bool {
    (z.re - re).abs() <= tol && (z.im - im).abs() <= tol
}

/// Table 4.6 (GRG ω = 4, ζ = 0.7, Example 3, 1974 formulation), all 12 closed-loop poles in
/// the sorted order. The table prints one decimal and mixes rounding and truncation
/// (−2.7925 → −2.8 but 2.9569 → 2.9, 3.7754 → 3.7, 53.951 → 53.9), so the first ten poles
/// are matched to one unit of the last printed digit (< 0.1; ours: at most 0.0754). The two
/// highest modes differ by 0.1-0.24 % (errata): −45.006 ± 129.125j vs −44.9 ± 129.0j
/// (0.236 %, 0.097 %), −1362.168 vs −1361.5 (0.049 %): within 0.3 % per component.
/// Table 4.8's 3-decimal dominant poles and damping ratios to one unit of the last digit
/// (1e-3: the same truncation, −2.79254 → −2.792), magnitudes to 2e-3 (below). k17 = −1.873002 (errata:
/// exactly the text's −1.873; 1e-6), and Table 4.7's rigid column (one decimal: < 0.1;
/// modal columns exactly zero).
#[test]
fn table_4_6_and_4_8_grg_closed_loop() {
    let (a, b, k) = grg_loop();
    let poles = linalg::eigenvalues(&(&a + &b * &k)).unwrap();
    let table_4_6 = [
        (-2.8, 2.9),
        (-2.8, -2.9),
        (-1.5, 3.7),
        (-1.5, -3.7),
        (-6.1, 0.0),
        (-8.4, 53.9),
        (-8.4, -53.9),
        (-16.4, 103.8),
        (-16.4, -103.8),
        (-44.9, 129.0),
        (-44.9, -129.0),
        (-1361.5, 0.0),
    ];
    assert_eq!(poles.len(), 12);
    for (i, (z, &(re, im))) in poles.iter().zip(&table_4_6).enumerate() {
        println!(
            "pole {:>2}: {:+.4} {:+.4}j   Table 4.6: {re} {im}",
            i + 1,
            z.re,
            z.im
        );
        if i < 9 {
            assert!(close(*z, re, im, 0.1), "pole {}: {z} vs {re} {im}", i + 1);
        } else {
            assert!((z.re - re).abs() <= 3e-3 * re.abs(), "pole {}: {z}", i + 1);
            assert!(
                (z.im - im).abs() <= 3e-3 * im.abs().max(1.0),
                "pole {}: {z}",
                i + 1
            );
        }
        if im == 0.0 {
            assert_eq!(z.im, 0.0, "pole {} must be real", i + 1);
        }
    }
    // Table 4.8: real, imaginary, magnitude, damping.
    let table_4_8 = [(-2.792, 2.957, 4.066, 0.686), (-1.540, 3.775, 4.077, 0.377)];
    for (z, (re, im, mag, zeta)) in [poles[0], poles[2]].iter().zip(table_4_8) {
        println!(
            "Table 4.8: {z:.5} |λ| {:.5} ζ {:.5}",
            z.norm(),
            -z.re / z.norm()
        );
        assert!(close(*z, re, im, 1e-3), "{z}");
        // |λ|: the thesis's 4.066 is |−2.792 + 2.957j| = 4.0668 of its truncated parts,
        // 1.15e-3 below ours (4.06715): 2e-3.
        assert!((z.norm() - mag).abs() < 2e-3, "{}", z.norm());
        assert!((-z.re / z.norm() - zeta).abs() < 1e-3);
    }
    assert!((k[(0, 6)] + 1.873002).abs() < 1e-6, "k17 = {}", k[(0, 6)]);
    // Table 4.7, rigid method: k11 k12 k17 k18 / k21 k22 k27 k28.
    let rigid = [
        ((0, 0), -5.3),
        ((0, 1), -1.6),
        ((0, 6), -1.8),
        ((0, 7), -0.6),
        ((1, 0), -1.6),
        ((1, 1), -0.7),
        ((1, 6), -0.6),
        ((1, 7), -0.2),
    ];
    for ((i, j), t) in rigid {
        assert!(
            (k[(i, j)] - t).abs() < 0.1,
            "{}: {}",
            gain_name(i, j),
            k[(i, j)]
        );
    }
    for i in 0..2 {
        for j in [2, 3, 4, 5, 8, 9, 10, 11] {
            assert_eq!(k[(i, j)], 0.0, "{}", gain_name(i, j));
        }
    }
}

/// Table 4.10b: k17 from −1.873002 to −1.9, recomputed: −2.94863 ± 2.84025j and
/// −1.57129 ± 3.80602j (errata; the thesis prints −2.948 + 2.840j, −1.571 + 3.806j).
/// Tolerance 5e-6: the errata's printed digits. The first-order prediction (Table 4.10a) is
/// shown beside it: the thesis's −2.942 + 2.733j came from its wrong Table 4.9; ours must be
/// within the second-order error of a 1.44 % gain change (3e-2 here).
#[test]
fn table_4_10b_recomputation_and_prediction() {
    let (a, b, k) = grg_loop();
    assert!((k[(0, 6)] + 1.873002).abs() < 1e-6);
    let cl = ClosedLoop::new(&a, &b, &k).unwrap();
    let poles = default_poles(cl.values());
    let rows = what_if(&a, &b, &k, &[(0, 6, -1.9)], &poles).unwrap();
    for r in &rows {
        println!(
            "pole {}: {:.5}{:+.5}j → predicted {:.5}{:+.5}j, exact {:.5}{:+.5}j",
            r.pole,
            r.before_re,
            r.before_im,
            r.predicted_re,
            r.predicted_im,
            r.exact_re,
            r.exact_im
        );
    }
    let want = [(-2.94863, 2.84025), (-1.57129, 3.80602)];
    // The thesis's printed digits (−2.948 + 2.840j, −1.571 + 3.806j): one unit, 1e-3.
    let printed = [(-2.948, 2.840), (-1.571, 3.806)];
    for (r, w) in rows.iter().zip(printed) {
        assert!((r.exact_re - w.0).abs() < 1e-3 && (r.exact_im - w.1).abs() < 1e-3);
    }
    for (r, w) in rows.iter().zip(want) {
        assert!(
            (r.exact_re - w.0).abs() < 5e-6 && (r.exact_im - w.1).abs() < 5e-6,
            "{r:?}"
        );
        assert!(
            (r.predicted_re - r.exact_re).abs() < 3e-2
                && (r.predicted_im - r.exact_im).abs() < 3e-2
        );
    }
}

/// D⁻¹ M D with D the power-of-2 diagonal that balances row and column norms
/// (Parlett-Reinsch): exactly the same spectrum (the scaling is exact in floating point),
/// computed with less round-off. Example 3's GRG loop: ‖A + BK‖ ≈ 3e5, balanced ≈ 2e3.
fn balanced(m: &DMatrix<f64>) -> DMatrix<f64> {
    linalg::scaled(m, &linalg::balance(m))
}

/// ∂λ/∂k against finite differences on every nonzero GRG gain for the two dominant poles,
/// to 1e-6 relative to |s|. A plain central difference D(h) = (λ(k+h) − λ(k−h))/2h cannot
/// reach it: its truncation error (λ''' h²/6) is 4e-5 relative at h = 1.5e-4 (k28, pole 2),
/// and below h ≈ 1e-5 the eigenvalue round-off ε_λ/h takes over. Richardson extrapolation
/// R = (4 D(h/2) − D(h))/3 cancels the h² term, leaving O(h⁴): with h = 3e-4 (h/2 = 1.5e-4)
/// the truncation is ~1e-8 (8.3e-7 at h = 1e-3, scaling as h⁴). The eigenvalues are those
/// of the balanced loop (the same spectrum): unbalanced, their round-off (~3e-11 on the
/// dominant poles) alone gives 6.8e-7 at this h, too close to 1e-6. Worst mismatch
/// observed: 5.6e-8. Tolerance 1e-6 |s|.
#[test]
fn sensitivities_match_central_differences() {
    let (a, b, k) = grg_loop();
    let cl = ClosedLoop::new(&a, &b, &k).unwrap();
    let poles = default_poles(cl.values());
    let gains = nonzero_gains(&k);
    assert_eq!(gains.len(), 8, "GRG has 8 angular gains");
    let h = 3e-4;
    let mut worst: f64 = 0.0;
    for &p in &poles {
        let lam = cl.values()[p];
        for &(i, j) in &gains {
            let eval = |d: f64| {
                let mut kk = k.clone();
                kk[(i, j)] += d;
                let v = linalg::eigenvalues(&balanced(&(&a + &b * &kk))).unwrap();
                v.into_iter()
                    .min_by(|x, y| (x - lam).norm().total_cmp(&(y - lam).norm()))
                    .unwrap()
            };
            let central = |h: f64| (eval(h) - eval(-h)) / (2.0 * h);
            let fd = (central(h / 2.0) * 4.0 - central(h)) / 3.0;
            let s = cl.sensitivity(p, i, j);
            let err = (fd - s).norm();
            worst = worst.max(err / s.norm());
            assert!(
                err <= 1e-6 * s.norm(),
                "{} pole {p}: {s} vs fd {fd} ({:.2e})",
                gain_name(i, j),
                err / s.norm()
            );
        }
    }
    println!("worst relative FD mismatch {worst:.2e}");
}

/// The identities the errata state for correct sensitivities of this loop: s(k12) = s(k21)
/// (symmetric stiffness and damping of GRG with ω1 = ω2, ζ1 = ζ2, collocated inputs) and
/// s(rate gain) = λ·s(angle gain) (the rate part of v is λ times the position part), to
/// 1e-8 relative (they hold to ~5e-10: eigenvector round-off with cond M ≈ 2e4). Table 4.9's
/// k11 row, the one row the errata call right: pole 1 −0.12378 − 1.6737j (ours −0.12298 −
/// 1.67254j), pole 2 −0.39584 − 0.17299j (ours −0.39603 − 0.17376j): agreement to 1.5e-3
/// absolute, not to the printed digits. The other rows of Table 4.9 are not asserted (wrong,
/// errata): its k12 and k21 rows differ, ours are equal.
#[test]
fn sensitivity_identities_and_table_4_9_k11_row() {
    let (a, b, k) = grg_loop();
    let cl = ClosedLoop::new(&a, &b, &k).unwrap();
    let dof = a.nrows() / 2;
    for &p in &default_poles(cl.values()) {
        let lam = cl.values()[p];
        let s = |i: usize, j: usize| cl.sensitivity(p, i, j);
        let scale = s(0, 0).norm() + s(1, 1).norm();
        assert!(
            (s(0, 1) - s(1, 0)).norm() < 1e-8 * scale,
            "k12 {} vs k21 {}",
            s(0, 1),
            s(1, 0)
        );
        for i in 0..2 {
            for j in 0..2 {
                let d = s(i, dof + j) - lam * s(i, j);
                assert!(
                    d.norm() < 1e-8 * scale * lam.norm(),
                    "{}",
                    gain_name(i, dof + j)
                );
            }
        }
    }
    let t = cl.table(&default_poles(cl.values()), &[(0, 0)]);
    println!("k11 row: {t:?}");
    assert!((t[0].re - (-0.12378)).abs() < 1.5e-3 && (t[0].im - (-1.6737)).abs() < 1.5e-3);
    assert!((t[1].re - (-0.39584)).abs() < 1.5e-3 && (t[1].im - (-0.17299)).abs() < 1.5e-3);
    // Condition numbers are ≥ 1, and Pᵀ = Wᴴ B.
    assert!(cl.condition.iter().all(|&c| c >= 1.0 - 1e-12));
    let bc = b.map(|x| C64::new(x, 0.0));
    assert!((cl.eigen.left.adjoint() * bc - &cl.controllability).norm() < 1e-14);
}

/// ‖AᵀP + PA − PBR⁻¹BᵀP + Q‖_F / (‖Q‖_F + 2‖AᵀP‖_F + ‖PBR⁻¹BᵀP‖_F), computed here.
fn are_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> f64 {
    let g = b * r.clone().try_inverse().unwrap() * b.transpose();
    let atp = a.transpose() * p;
    let pgp = p * g * p;
    (&atp + atp.transpose() - &pgp + q).norm() / (q.norm() + 2.0 * atp.norm() + pgp.norm())
}

/// LQR on the double integrator x1' = x2, x2' = u: with Q = diag(1, 0), R = 1 the ARE gives
/// P = [[√2, 1], [1, √2]] and K = −[1, √2], closed loop s² + √2 s + 1 (poles
/// (−1 ± j)/√2); with Q = I, P = [[√3, 1], [1, √3]] and K = −[1, √3]. 1e-10: round-off of
/// a 2 × 2 Hamiltonian eigenproblem plus Newton refinement (achieved ~1e-15). ARE residual
/// recomputed here ≤ 1e-9 relative (achieved ~1e-16).
#[test]
fn lqr_double_integrator_analytic() {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let r = DMatrix::from_element(1, 1, 1.0);
    let q = DMatrix::from_diagonal(&nalgebra::dvector![1.0, 0.0]);
    let l = lqr(&a, &b, &q, &r).unwrap();
    let s2 = 2f64.sqrt();
    assert!(
        (l.gains[(0, 0)] + 1.0).abs() < 1e-10 && (l.gains[(0, 1)] + s2).abs() < 1e-10,
        "{}",
        l.gains
    );
    let p_exact = DMatrix::from_row_slice(2, 2, &[s2, 1.0, 1.0, s2]);
    assert!((&l.riccati - p_exact).norm() < 1e-10, "{}", l.riccati);
    assert!(are_residual(&a, &b, &q, &r, &l.riccati) <= 1e-9);
    let cl = linalg::eigenvalues(&(&a + &b * &l.gains)).unwrap();
    assert!(close(cl[0], -s2 / 2.0, s2 / 2.0, 1e-10), "{cl:?}");
    assert!(cl.iter().all(|z| z.re < 0.0));
    let q = DMatrix::identity(2, 2);
    let l = lqr(&a, &b, &q, &r).unwrap();
    assert!(
        (l.gains[(0, 0)] + 1.0).abs() < 1e-10 && (l.gains[(0, 1)] + 3f64.sqrt()).abs() < 1e-10,
        "{}",
        l.gains
    );
    assert!(
        (l.riccati[(0, 0)] - 3f64.sqrt()).abs() < 1e-10 && (l.riccati[(0, 1)] - 1.0).abs() < 1e-10
    );
    assert!(l.residual < 1e-14);
    assert!(are_residual(&a, &b, &q, &r, &l.riccati) <= 1e-9);
}

/// LQR on Example 3 (Q = I, R = I) through the scenario: relative ARE residual < 1e-10 as
/// reported and ≤ 1e-9 recomputed here, P symmetric, every closed-loop pole in the open left
/// half-plane (reported and recomputed).
#[test]
fn lqr_on_example3() {
    let (a, b, _) = grg_loop();
    let n = a.nrows();
    let l = lqr(&a, &b, &DMatrix::identity(n, n), &DMatrix::identity(2, 2)).unwrap();
    println!(
        "LQR residual {:.2e} after {} Newton steps; dominant {:?}",
        l.residual,
        l.newton_steps,
        &l.closed[..4]
    );
    assert!(l.residual < 1e-10);
    let q = DMatrix::identity(n, n);
    let own = are_residual(&a, &b, &q, &DMatrix::identity(2, 2), &l.riccati);
    println!("ARE residual recomputed: {own:.2e}");
    assert!(own <= 1e-9);
    assert!((&l.riccati - l.riccati.transpose()).norm() <= 1e-12 * l.riccati.norm());
    assert!(l.closed.iter().all(|z| z.re < 0.0));
    let cl = linalg::eigenvalues(&(&a + &b * &l.gains)).unwrap();
    assert!(cl.iter().all(|z| z.re < 0.0));
    let mut s = example3();
    s.control.as_mut().unwrap().method = Method::Lqr;
    let an = flexarm::study::analyse(&s).unwrap();
    assert!((an.gains.unwrap() - &l.gains).norm() < 1e-9 * l.gains.norm());
}

/// Arm bandwidth (sec. 4.3; dominant damping ≥ 0.5) on Example 3, ω_c = 1.8751² = 3.5160
/// (uniform arm: EI1 = μ = l = 1). GRG: 3.4818 at design ω = 3.2058 (dominant poles
/// −2.2409 ± 2.3401j, −1.7409 ± 3.0153j), ratio 0.990: the thesis's "GRG yields very
/// reasonable results up to the natural frequency of the clamped-free equivalent system"
/// holds. Rigid-diagonal (our 3.5 design, diag J): 0.9427 at ω = 1.2347, ratio 0.268: the
/// thesis's "about 50 % of ω_c" (Fig. 4.10) used W. J. Book's hand-tuned independent-joint
/// gains [B2], which are not published in the thesis; with diag-J gains the ratio is lower.
/// Tolerances 1e-4 (the bisection resolves ω to 1e-9; the grid point is what may move).
#[test]
fn bandwidth_grg_example3() {
    let s = example3();
    let never = AtomicBool::new(false);
    let mut calls = 0;
    let bw = bandwidth(
        &s,
        BandwidthOptions::default(),
        &mut |_, _| calls += 1,
        &never,
    )
    .unwrap();
    println!("GRG: {bw:?}");
    assert!((bw.omega_c - 3.5160).abs() < 1e-4);
    assert!(
        (bw.bandwidth - 3.4818).abs() < 1e-4 && (bw.ratio - 0.9903).abs() < 1e-4,
        "{bw:?}"
    );
    assert!((bw.dominant[1].damping.unwrap() - 0.5).abs() < 1e-6);
    assert!(bw.ratio > 0.95 && bw.ratio < 1.05);
    assert_eq!(calls, 59 + 30);
    let mut d = example3();
    d.control.as_mut().unwrap().method = Method::RigidDiagonal;
    let bd = bandwidth(&d, BandwidthOptions::default(), &mut |_, _| {}, &never).unwrap();
    println!("rigid-diagonal: {bd:?}");
    assert!(
        (bd.bandwidth - 0.9427).abs() < 1e-4 && (bd.ratio - 0.2681).abs() < 1e-4,
        "{bd:?}"
    );
    assert!(bd.ratio < 0.5 * bw.ratio);
    let mut l = example3();
    l.control.as_mut().unwrap().method = Method::Lqr;
    assert!(matches!(
        bandwidth(&l, BandwidthOptions::default(), &mut |_, _| {}, &never),
        Err(flexarm::study::StudyError::Design(
            DesignError::NotRigidDesign {
                method: Method::Lqr
            }
        ))
    ));
}

/// The formulation comparison (errata item 2): GRG ω = 4 dominant pole −1.5404 ± 3.7754j in
/// the 1974 formulation, −0.971 ± 3.484j with the elbow reaction (consistent preset, which
/// also uses the exact mode roots; no payload, so the kinetic-energy switch does not act).
/// Ours: −0.97099 ± 3.48390j; the other dominant pole −2.79497 ± 2.93278j (1974: −2.7925 ±
/// 2.9569j). Tolerance 1e-4 / 5e-4: the digits given.
#[test]
fn formulation_comparison() {
    let [old, new, thesis_potential] = compare_formulations(&example3()).unwrap();
    println!("1974: {:?}\nconsistent: {:?}", old.dominant, new.dominant);
    assert!(
        old.dominant
            .iter()
            .any(|p| (p.re + 1.5404).abs() < 1e-4 && (p.im - 3.7754).abs() < 1e-4)
    );
    assert!(
        new.dominant
            .iter()
            .any(|p| (p.re + 0.971).abs() < 5e-4 && (p.im - 3.484).abs() < 5e-4)
    );
    // Example 3 has no gravity: the potential column equals the consistent one.
    assert_eq!(thesis_potential.poles, new.poles);
    assert_eq!(thesis_potential.potential, "thesis");
}

/// Failure analysis of GRG at ω = 4 (end of sec. 4.11: "stable even when the cross joint
/// feedback gains are set to zero individually or together"): holds. Largest real parts:
/// nominal −1.5404, k12 or k21 cut −1.5877, k18 or k27 cut −0.6556 (a slow real pole),
/// all four cut −1.1252 (to 1e-4). Cutting k12 and cutting k21 give the same spectrum (the
/// loop's symmetry), and so do k18 and k27 (1e-9).
#[test]
fn failure_analysis_grg() {
    let (a, b, k) = grg_loop();
    let rows = failure_analysis(&a, &b, &k).unwrap();
    for r in &rows {
        println!(
            "{:>9}: stable {} max_re {:.4} dominant {:?}",
            r.cut,
            r.stable,
            r.max_re,
            r.dominant.iter().map(|p| (p.re, p.im)).collect::<Vec<_>>()
        );
    }
    let cuts: Vec<&str> = rows.iter().map(|r| r.cut.as_str()).collect();
    assert_eq!(cuts, ["none", "k12", "k21", "k18", "k27", "all cross"]);
    assert!(rows.iter().all(|r| r.stable));
    for (r, want) in rows
        .iter()
        .zip([-1.5404, -1.5877, -1.5877, -0.6556, -0.6556, -1.1252])
    {
        assert!((r.max_re - want).abs() < 1e-4, "{}: {}", r.cut, r.max_re);
    }
    assert!(
        (rows[1].max_re - rows[2].max_re).abs() < 1e-9
            && (rows[3].max_re - rows[4].max_re).abs() < 1e-9
    );
}

/// Thesis 6.6 / end of 4.11 over the design range: GRG on Example 3 stays stable with each
/// cross-joint gain (k12, k21, k18, k27) cut alone and all four cut together, for every
/// design ω = ω_c·i/20, i = 1..20 (ζ = 0.7), ω_c = 1.8751² = 3.516 w_d (w_d = 1: EI = μ =
/// l = 1). Stable: every pole with Re < 0 (the largest real part over all 120 loops is
/// printed).
#[test]
fn failure_analysis_stable_up_to_omega_c() {
    let omega_c = 1.875_104_068_711_961_f64.powi(2);
    let mut slowest = f64::NEG_INFINITY;
    for i in 1..=20 {
        let w = omega_c * i as f64 / 20.0;
        let mut s = example3();
        s.control.as_mut().unwrap().omega = Some(vec![w, w]);
        let an = flexarm::study::analyse(&s).unwrap();
        let k = an.gains.clone().unwrap();
        let rows = failure_analysis(&an.linear.a, &an.linear.b, &k).unwrap();
        assert_eq!(rows.len(), 6);
        assert_eq!(rows[5].gains.len(), cross_gains(6).len());
        for r in &rows {
            assert!(
                r.stable && r.max_re < 0.0,
                "ω = {w:.4}, cut {}: max Re {}",
                r.cut,
                r.max_re
            );
            slowest = slowest.max(r.max_re);
        }
        let line: Vec<String> = rows
            .iter()
            .map(|r| format!("{} {:.4}", r.cut, r.max_re))
            .collect();
        println!("ω = {w:.4}: max Re {}", line.join(", "));
    }
    println!("largest real part over all cases: {slowest:.3e}");
}

/// Root locus against control.omega: 4 points 1..4; the last is Table 4.8; progress counts;
/// a set cancellation flag stops it.
#[test]
fn sweep_omega_and_cancel() {
    let s = example3();
    let never = AtomicBool::new(false);
    let mut seen = Vec::new();
    let pts = sweep_key(
        &s,
        "control.omega",
        &linspace(1.0, 4.0, 4),
        &mut |d, t| seen.push((d, t)),
        &never,
    )
    .unwrap();
    assert_eq!(seen, vec![(1, 4), (2, 4), (3, 4), (4, 4)]);
    let last = &pts[3];
    assert!((last.poles[0].re + 2.7925).abs() < 1e-4 && (last.poles[1].im - 3.7754).abs() < 1e-4);
    assert!(last.max_re < 0.0);
    let stop = AtomicBool::new(true);
    let r = sweep_key(&s, "control.omega", &[1.0], &mut |_, _| {}, &stop);
    assert_eq!(r, Err(flexarm::study::StudyError::Cancelled));
    assert_eq!(parse_gain_name("k110"), Some((0, 9)));
    assert_eq!(gain_name(1, 6), "k27");
    let _ = dominant(&[]);
}
