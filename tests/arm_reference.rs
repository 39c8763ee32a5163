//! The two-link arm against the 1974 thesis's tables (Maizza-Neto, ch. IV) and against
//! analytic limits. Tolerances are stated at each assertion with where they come from.

use flexarm::model::arm::Formulation;
use flexarm::model::arm::rigid::RigidArm;
use flexarm::model::arm::twolink::TwoLink;
use flexarm::scenario::Scenario;
use flexarm::spectrum::dominant;
use flexarm::units;

fn load(name: &str) -> Scenario {
    let path = format!("{}/scenarios/{name}", env!("CARGO_MANIFEST_DIR"));
    Scenario::load(std::path::Path::new(&path)).unwrap()
}

fn flexible_frequencies(s: &Scenario) -> Vec<f64> {
    let p = s.arm_params().unwrap();
    let arm = TwoLink::new(p.clone());
    let w = arm.natural_frequencies(p.theta1, p.theta2).unwrap();
    w.into_iter().filter(|x| *x > 1e-6).collect()
}

/// Table 4.5: open-loop flexible frequencies of Example 3, 1974 formulation. The thesis
/// prints 44.3, 68.6, 151.0, 161.0. Our values are those of an independent re-derivation
/// (notes/errata.md: 44.355, 68.581, 150.804, 162.167) to 1e-5 relative. The 4th differs
/// from the thesis by 0.7 %: the mass matrix is badly conditioned (cond ≈ 2e4) and the
/// 4th frequency comes from the cancellation J0 − Σ nw²/m, so a 0.02 % change in one of
/// the thesis's single-precision modal integrals moves it that much.
#[test]
fn table_4_5_open_loop_example3() {
    let w = flexible_frequencies(&load("example3.toml"));
    let want = [44.355, 68.581, 150.804, 162.167];
    let thesis = [44.3, 68.6, 151.0, 161.0];
    assert_eq!(w.len(), 4);
    for i in 0..4 {
        assert!(
            (w[i] - want[i]).abs() < 1e-5 * want[i] + 6e-4,
            "{i}: {} vs {}",
            w[i],
            want[i]
        );
        // Within the thesis's printed digits for the first three, 0.8 % for the 4th.
        let tol = if i < 3 { 0.0015 } else { 0.008 };
        assert!((w[i] - thesis[i]).abs() < tol * thesis[i]);
    }
}

/// Table 4.6/4.8: GRG at ω = 4, ζ = 0.7 on Example 3; k17 = −1.873002 (text of sec. 4.4),
/// dominant poles −2.7925 ± 2.9569j and −1.5404 ± 3.7754j (Table 4.8 to 4 digits).
#[test]
fn table_4_8_grg_dominant_poles() {
    let s = load("example3.toml");
    let a = flexarm::study::analyse(&s).unwrap();
    let k = a.gains.as_ref().unwrap();
    assert!((k[(0, 6)] - (-1.873002)).abs() < 1e-6);
    let closed = a.closed.as_ref().unwrap();
    let dom = dominant(closed);
    let got: Vec<(f64, f64)> = dom.iter().map(|&i| (closed[i].re, closed[i].im)).collect();
    let want = [(-2.7925, 2.9569), (-1.5404, 3.7754)];
    assert_eq!(got.len(), 2, "{got:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g.0 - w.0).abs() < 1e-4 && (g.1 - w.1).abs() < 1e-4,
            "{g:?} vs {w:?}"
        );
    }
}

/// Errata item 2: with the elbow reaction the GRG dominant pole moves from −1.540 ± 3.775j
/// to −0.971 ± 3.484j (independent re-derivation, 3 decimals).
#[test]
fn elbow_reaction_moves_grg_pole() {
    let s = load("example3.toml")
        .with_sets(&["arm.formulation.elbow_reaction=true"])
        .unwrap();
    let a = flexarm::study::analyse(&s).unwrap();
    let closed = a.closed.unwrap();
    let hit = closed
        .iter()
        .any(|z| (z.re + 0.971).abs() < 1e-3 && (z.im - 3.484).abs() < 1e-3);
    assert!(hit, "{closed:?}");
}

/// Units: Example 2 in SI and in its nondimensional form give the same frequencies × w_d
/// (to 1e-10 relative: the same arithmetic up to scaling).
#[test]
fn example2_si_equals_nondimensional_times_wd() {
    let s = load("example2.toml");
    let p = s.arm_params().unwrap();
    let (nd, scales) = units::nondimensionalize(&p);
    let w_si = TwoLink::new(p.clone())
        .natural_frequencies(0.0, 0.0)
        .unwrap();
    let w_nd = TwoLink::new(nd.clone())
        .natural_frequencies(0.0, 0.0)
        .unwrap();
    for (a, b) in w_si.iter().zip(&w_nd) {
        assert!(
            (a - b * scales.w_d()).abs() <= 1e-9 * a.max(1e-9),
            "{a} vs {}",
            b * scales.w_d()
        );
    }
    // Table C.2's groups: mu1/mu = 1.448, mu2/mu = 0.551 (3 digits as printed), EI2/EI1 =
    // 0.153 from the dimensions (errata: the table's 0.166 is inconsistent).
    assert!((nd.links[0].mass_per_length - 1.448).abs() < 1.5e-3);
    assert!((nd.links[1].mass_per_length - 0.551).abs() < 1.5e-3);
    assert!((nd.links[1].ei - 0.153).abs() < 1e-3);
    let back = units::dimensionalize(&nd, &scales);
    assert!((back.links[1].ei - p.links[1].ei).abs() < 1e-9 * p.links[1].ei);
}

/// Stiff-link limit with gravity: with EI → large, the hanging arm's two lowest frequencies
/// equal the rigid double pendulum's (from J and the gravity stiffness). The residual
/// coupling through the modes scales as ω_pendulum²/ω_flex², ~1e-10 at EI = 1e8; 1e-6 asked.
#[test]
fn stiff_links_hang_like_a_double_pendulum() {
    for f in [Formulation::MAIZZA_NETO_1974, Formulation::CONSISTENT] {
        let s = load("example3.toml");
        let mut p = s.arm_params().unwrap();
        p.gravity = 9.81;
        p.joint_mass = 0.3;
        p.formulation = f;
        for l in p.links.iter_mut() {
            l.ei = 1e8;
        }
        let arm = TwoLink::new(p.clone());
        let w = arm.natural_frequencies(0.0, 0.0).unwrap();
        let rigid = RigidArm::of(&arm, 0.0, 0.0).frequencies();
        for i in 0..2 {
            assert!(
                (w[i] - rigid[i]).abs() < 1e-6 * rigid[i],
                "{f:?} {i}: {} vs {}",
                w[i],
                rigid[i]
            );
        }
        // And the rigid pendulum itself against the closed form for uniform rods (no mass at
        // the elbow would be the classic case; with mj the 2x2 is still exact): check
        // det(Kg − ω² J) = 0.
        let r = RigidArm::of(&arm, 0.0, 0.0);
        for wi in rigid {
            let m = r.gravity_stiffness - r.inertia * (wi * wi);
            assert!(m.determinant().abs() < 1e-9 * r.gravity_stiffness.norm().powi(2));
        }
    }
}

/// Rayleigh-Ritz: the flexible frequencies decrease monotonically as modes per link go
/// 1 → 8 and converge (consistent formulation, exact roots: nested admissible spaces).
#[test]
fn rayleigh_ritz_monotone_convergence() {
    let s = load("example3.toml")
        .with_sets(&["arm.formulation.preset=\"consistent\""])
        .unwrap();
    let mut prev: Option<Vec<f64>> = None;
    let mut diffs = Vec::new();
    for n in 1..=8 {
        let mut p = s.arm_params().unwrap();
        p.modes_per_link = n;
        let w: Vec<f64> = TwoLink::new(p.clone())
            .natural_frequencies(0.0, 0.0)
            .unwrap()
            .into_iter()
            .filter(|x| *x > 1e-6)
            .collect();
        if let Some(pw) = &prev {
            // The first two flexible frequencies exist for every n >= 1.
            for i in 0..2 {
                assert!(
                    w[i] <= pw[i] * (1.0 + 1e-12),
                    "n={n} i={i}: {} > {}",
                    w[i],
                    pw[i]
                );
            }
            diffs.push(pw[0] - w[0]);
        }
        prev = Some(w);
    }
    // Convergence: the change from 7 to 8 modes is below 1e-3 relative and far smaller
    // than the change from 1 to 2.
    let last = prev.unwrap()[0];
    assert!(diffs[diffs.len() - 1] < 1e-3 * last);
    assert!(diffs[diffs.len() - 1] < 1e-2 * diffs[0]);
}
