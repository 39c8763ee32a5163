//! The design methods and studies against the 1974 thesis (Maizza-Neto, ch. III-IV), the
//! errata's re-derivation (notes/errata.md), analytic solutions and identities. Tolerances
//! are stated at each assertion with where they come from.

use flexarm::analysis::{ArmAnalysis, dominant};
use flexarm::design::bandwidth::{BandwidthOptions, bandwidth};
use flexarm::design::failure::failure_analysis;
use flexarm::design::lqr::lqr;
use flexarm::design::robust::{expand_targets, place};
use flexarm::design::sensitivity::{ClosedLoop, default_poles, nonzero_gains, what_if};
use flexarm::design::simon_mitter::{self, Shift, Source, Target};
use flexarm::design::sweep::{compare_formulations, linspace, sweep_key};
use flexarm::design::{DesignError, gain_name, parse_gain_name};
use flexarm::linalg::{self, C64};
use flexarm::scenario::{Base, Method, Scenario, ShiftSpec};
use nalgebra::DMatrix;
use std::sync::atomic::AtomicBool;

fn example3() -> Scenario {
    let path = format!("{}/scenarios/example3.toml", env!("CARGO_MANIFEST_DIR"));
    Scenario::load(std::path::Path::new(&path)).unwrap()
}

/// Example 3 with GRG ω = 4, ζ = 0.7 (Table 4.6/4.8): A, B, K.
fn grg_loop() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let a = ArmAnalysis::new(&example3()).unwrap();
    (
        a.linear.a.clone(),
        a.linear.b.clone(),
        a.gains.clone().unwrap(),
    )
}

fn close(z: C64, re: f64, im: f64, tol: f64) -> bool {
    (z.re - re).abs() <= tol && (z.im - im).abs() <= tol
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

/// ∂λ/∂k against central differences (λ(k + h) − λ(k − h)) / 2h with h = 3e-5 on every
/// nonzero GRG gain for the two dominant poles. |s| reaches 78 (k28), so the truncation
/// error ~|s|³h²/6 dominates above h ≈ 1e-5 (1.8e-5 relative at h = 1e-4) and round-off
/// (‖A‖ = 4e5) below it (3.8e-5 at h = 1e-6); at h = 3e-5 the worst mismatch is 2.2e-6
/// relative. Tolerance 1e-5 |s| + 1e-9.
#[test]
fn sensitivities_match_central_differences() {
    let (a, b, k) = grg_loop();
    let cl = ClosedLoop::new(&a, &b, &k).unwrap();
    let poles = default_poles(cl.values());
    let gains = nonzero_gains(&k);
    assert_eq!(gains.len(), 8, "GRG has 8 angular gains");
    let h = 3e-5;
    let mut worst: f64 = 0.0;
    for &p in &poles {
        let lam = cl.values()[p];
        for &(i, j) in &gains {
            let eval = |d: f64| {
                let mut kk = k.clone();
                kk[(i, j)] += d;
                let v = linalg::eigenvalues(&(&a + &b * &kk)).unwrap();
                v.into_iter()
                    .min_by(|x, y| (x - lam).norm().total_cmp(&(y - lam).norm()))
                    .unwrap()
            };
            let fd = (eval(h) - eval(-h)) / (2.0 * h);
            let s = cl.sensitivity(p, i, j);
            let err = (fd - s).norm();
            worst = worst.max(err / s.norm());
            assert!(
                err <= 1e-5 * s.norm() + 1e-9,
                "{} pole {p}: {s} vs fd {fd}",
                gain_name(i, j)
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

fn assert_shift(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k0: &DMatrix<f64>,
    shift: Shift,
) -> DMatrix<f64> {
    let before = linalg::eigenvalues(&(a + b * k0)).unwrap();
    let step = simon_mitter::shift_pair(a, b, k0, &shift).unwrap();
    let k = k0 + &step.delta;
    let after = linalg::eigenvalues(&(a + b * &k)).unwrap();
    let mut unmatched = after.clone();
    let mut take = |z: C64| {
        let i = (0..unmatched.len())
            .min_by(|&i, &j| {
                (unmatched[i] - z)
                    .norm()
                    .total_cmp(&(unmatched[j] - z).norm())
            })
            .unwrap();
        unmatched.remove(i)
    };
    for g in step.targets {
        let got = take(g);
        assert!(
            (got - g).norm() <= 1e-9 * g.norm().max(1.0),
            "target {g}: got {got}"
        );
    }
    for z in before
        .iter()
        .filter(|z| !step.moved.iter().any(|m| (*m - **z).norm() == 0.0))
    {
        let got = take(*z);
        assert!(
            (got - z).norm() <= 1e-8 * z.norm().max(1.0),
            "pole {z} moved to {got}"
        );
    }
    k
}

/// Simon-Mitter on GRG's loop (Table 4.6): complex → complex, real → real, real → complex
/// and complex → real. Each shift puts its pair on target to 1e-9 relative and leaves every
/// other pole where it was to 1e-8 relative (errata: 1e-12 / 1e-11 achievable).
#[test]
fn simon_mitter_shifts_are_exact() {
    let (a, b, k0) = grg_loop();
    let k1 = assert_shift(
        &a,
        &b,
        &k0,
        Shift {
            from: Source::Complex(C64::new(-2.79, 2.96)),
            to: Target::Complex(C64::new(-3.0, 3.0)),
        },
    );
    let k2 = assert_shift(
        &a,
        &b,
        &k1,
        Shift {
            from: Source::Real([-6.14, -1361.5]),
            to: Target::Real([-10.0, -1000.0]),
        },
    );
    let k3 = assert_shift(
        &a,
        &b,
        &k2,
        Shift {
            from: Source::Real([-10.0, -1000.0]),
            to: Target::Complex(C64::new(-20.0, 15.0)),
        },
    );
    let _k4 = assert_shift(
        &a,
        &b,
        &k3,
        Shift {
            from: Source::Complex(C64::new(-20.0, 15.0)),
            to: Target::Real([-12.0, -900.0]),
        },
    );
}

/// The open loop of Example 3 has four poles at the origin (two Jordan blocks): the shift
/// refuses with a typed error naming them; after the documented split (rigid stiffness
/// giving ±0.5j, ±1.0j) the two pairs go to Table 4.6's dominant poles as in sec. 4.9, to
/// 1e-8, the flexible poles staying where they were (1e-8 relative). Table 4.7's modal
/// gains depend on the thesis's unpublished perturbation (errata: "signs and magnitudes
/// close, not equal"): our 12 angle and modal position gains have Table 4.7's signs and lie
/// within a factor 1.35 of its values (the rate gains are 0.2-0.5 of its, not asserted).
#[test]
fn simon_mitter_from_open_loop() {
    let s = example3();
    let a = ArmAnalysis::new(&s).unwrap();
    let (am, bm) = (&a.linear.a, &a.linear.b);
    let zero = DMatrix::zeros(2, am.nrows());
    let shift = Shift {
        from: Source::Complex(C64::new(0.0, 0.5)),
        to: Target::Complex(C64::new(-2.8, 2.9)),
    };
    match simon_mitter::shift_pair(am, bm, &zero, &shift) {
        Err(DesignError::RepeatedPoles { poles }) => assert!(poles.contains("0.000000"), "{poles}"),
        other => panic!("expected RepeatedPoles, got {other:?}"),
    }
    let k0 =
        simon_mitter::split_if_repeated(&a.arm, am, bm, zero, simon_mitter::DEFAULT_SPLIT).unwrap();
    let split = linalg::eigenvalues(&(am + bm * &k0)).unwrap();
    println!("split poles: {:?}", &split[..4]);
    // The flexible model's split poles: 0.49798j and 1.00107j (rigid model: 0.5j, 1.0j).
    assert!(
        close(split[0], 0.0, 0.5, 5e-3) && close(split[2], 0.0, 1.0, 5e-3),
        "{split:?}"
    );
    let shifts = [
        Shift {
            from: Source::Complex(C64::new(0.0, 0.5)),
            to: Target::Complex(C64::new(-2.8, 2.9)),
        },
        Shift {
            from: Source::Complex(C64::new(0.0, 1.0)),
            to: Target::Complex(C64::new(-1.5, 3.7)),
        },
    ];
    let r = simon_mitter::simon_mitter(am, bm, &k0, &shifts).unwrap();
    let closed = linalg::eigenvalues(&(am + bm * &r.gains)).unwrap();
    assert!(
        closed.iter().any(|z| close(*z, -2.8, 2.9, 1e-8)),
        "{closed:?}"
    );
    assert!(
        closed.iter().any(|z| close(*z, -1.5, 3.7, 1e-8)),
        "{closed:?}"
    );
    assert!(r.steps.iter().all(|st| st.target_error < 1e-9));
    // The flexible poles stay where the split left them (≈ Table 4.5's).
    for (z, w) in closed[4..].iter().zip(&split[4..]) {
        assert!((z - w).norm() < 1e-8 * w.norm(), "{z} vs {w}");
    }
    println!("SMA gains row 1: {:.3}", r.gains.row(0));
    println!("SMA gains row 2: {:.3}", r.gains.row(1));
    let table_4_7 = [
        [-3.9, -1.2, -10.4, 8.2, -3.5, -1.6],
        [-4.2, -1.5, -10.6, 9.4, -4.8, -1.3],
    ];
    for (i, row) in table_4_7.iter().enumerate() {
        for (j, &t) in row.iter().enumerate() {
            let g = r.gains[(i, j)];
            let q = g / t;
            assert!(
                q > 1.0 / 1.35 && q < 1.35,
                "{}: {g:.3} vs Table 4.7 {t}",
                gain_name(i, j)
            );
        }
    }
}

/// The scenario wiring: method "simon-mitter" with base "grg" and one shift.
#[test]
fn simon_mitter_through_scenario() {
    let mut s = example3();
    let c = s.control.as_mut().unwrap();
    c.method = Method::SimonMitter;
    c.base = Some(Base::Grg);
    c.shift = vec![ShiftSpec {
        from: Some(vec![-2.79, 2.96]),
        to: Some(vec![-3.0, 3.0]),
        from_real: None,
        to_real: None,
    }];
    let a = ArmAnalysis::new(&s).unwrap();
    let closed = a.closed.unwrap();
    assert!(closed.iter().any(|z| close(*z, -3.0, 3.0, 1e-9)));
    assert!(closed.iter().any(|z| close(*z, -1.5404, 3.7754, 1e-4)));
}

/// LQR on the double integrator x1' = x2, x2' = u: with Q = diag(1, 0), R = 1 the ARE gives
/// P = [[√2, 1], [1, √2]] and K = −[1, √2]; with Q = I, P = [[√3, 1], [1, √3]] and
/// K = −[1, √3] (the brief's "−[1, √2] for Q = I" holds for Q = diag(1, 0) only). 1e-10.
#[test]
fn lqr_double_integrator_analytic() {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let r = DMatrix::from_element(1, 1, 1.0);
    let l = lqr(
        &a,
        &b,
        &DMatrix::from_diagonal(&nalgebra::dvector![1.0, 0.0]),
        &r,
    )
    .unwrap();
    assert!(
        (l.gains[(0, 0)] + 1.0).abs() < 1e-10 && (l.gains[(0, 1)] + 2f64.sqrt()).abs() < 1e-10,
        "{}",
        l.gains
    );
    let l = lqr(&a, &b, &DMatrix::identity(2, 2), &r).unwrap();
    assert!(
        (l.gains[(0, 0)] + 1.0).abs() < 1e-10 && (l.gains[(0, 1)] + 3f64.sqrt()).abs() < 1e-10,
        "{}",
        l.gains
    );
    assert!(
        (l.riccati[(0, 0)] - 3f64.sqrt()).abs() < 1e-10 && (l.riccati[(0, 1)] - 1.0).abs() < 1e-10
    );
    assert!(l.residual < 1e-14);
}

/// LQR on Example 3 (Q = I, R = I) through the scenario: relative ARE residual < 1e-10 and
/// every closed-loop pole in the open left half-plane.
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
    assert!(l.closed.iter().all(|z| z.re < 0.0));
    let mut s = example3();
    s.control.as_mut().unwrap().method = Method::Lqr;
    let an = ArmAnalysis::new(&s).unwrap();
    assert!((an.gains.unwrap() - &l.gains).norm() < 1e-9 * l.gains.norm());
}

/// Robust placement on Example 3 (12 poles: Table 4.6's with −3 ± 3j, −1.5 ± 3.7j, −6.0
/// dominant): every target achieved to 1e-6 relative; conditioning reported.
#[test]
fn robust_placement_achieves_targets() {
    let (a, b, _) = grg_loop();
    let t: Vec<Vec<f64>> = [
        [-3.0, 3.0],
        [-1.5, 3.7],
        [-6.0, 0.0],
        [-8.4, 53.9],
        [-16.4, 103.8],
        [-44.9, 129.0],
        [-1361.5, 0.0],
    ]
    .iter()
    .map(|p| p.to_vec())
    .collect();
    let targets = expand_targets(&t).unwrap();
    let r = place(&a, &b, &targets, 60).unwrap();
    for (want, got) in r.requested.iter().zip(&r.achieved) {
        assert!((want - got).norm() <= 1e-6 * want.norm(), "{want} vs {got}");
    }
    println!(
        "robust: |det X| = {:.3e} (start {:.3e}), sweeps {}, κ = {:.3?}",
        r.det_x, r.det_x_start, r.sweeps, r.condition
    );
    assert!(r.det_x > 0.0 && r.det_x <= 1.0 + 1e-12);
    // Method 0 does not decrease |det X| (KNV 1985, sec. 5).
    assert!(r.det_x >= r.det_x_start);
    assert!(r.condition.iter().all(|&c| c >= 1.0 - 1e-9));
    // Through the scenario.
    let mut s = example3();
    let c = s.control.as_mut().unwrap();
    c.method = Method::Robust;
    c.targets = Some(t);
    let closed = ArmAnalysis::new(&s).unwrap().closed.unwrap();
    assert!(closed.iter().any(|z| close(*z, -1.5, 3.7, 1e-6)));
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
        Err(DesignError::BadInput(_))
    ));
}

/// The formulation comparison (errata item 2): GRG ω = 4 dominant pole −1.5404 ± 3.7754j in
/// the 1974 formulation, −0.971 ± 3.484j with the elbow reaction (consistent preset, which
/// also uses the exact mode roots; no payload, so the kinetic-energy switch does not act).
/// Ours: −0.97099 ± 3.48390j; the other dominant pole −2.79497 ± 2.93278j (1974: −2.7925 ±
/// 2.9569j). Tolerance 1e-4 / 5e-4: the digits given.
#[test]
fn formulation_comparison() {
    let [old, new] = compare_formulations(&example3()).unwrap();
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
    assert_eq!(r, Err(DesignError::Cancelled));
    assert_eq!(parse_gain_name("k110"), Some((0, 9)));
    assert_eq!(gain_name(1, 6), "k27");
    let _ = dominant(&[]);
}
