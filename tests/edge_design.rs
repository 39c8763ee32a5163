//! Issue 11, designs: every design verifies what it achieved and refuses what cannot be
//! met (exit 1 with why and what would work). Inputs are the fixtures
//! tests/fixtures/edge/design_*.toml (each says in its header what it checks); values are
//! checked against analytic ones (ζ, ω poles; a 2-state placement), independent
//! recomputations (closed-loop eigenvalues, the Riccati residual from P) or brute force.

mod common;
use common::flexarm;

use flexarm::analysis::ArmAnalysis;
use flexarm::design::{self, ControllerSpec, DesignError, lqr, robust, verify};
use flexarm::linalg::{self, C64};
use nalgebra::DMatrix;
use serde_json::Value;
use std::path::Path;

fn fixture(name: &str) -> String {
    format!("tests/fixtures/edge/{name}")
}

/// Load a fixture through the library (scenario rules included).
fn load(name: &str) -> flexarm::scenario::Loaded {
    let p = format!("{}/{}", env!("CARGO_MANIFEST_DIR"), fixture(name));
    flexarm::scenario::load(Path::new(&p), &[]).unwrap()
}

/// Relative distance |a − r| / max(|r|, 1), written out here (not the library's).
fn rel(r: C64, a: C64) -> f64 {
    (a - r).norm() / r.norm().max(1.0)
}

/// The smallest largest-distance assignment by trying every permutation (n ≤ 8).
fn brute_bottleneck(req: &[C64], pool: &[C64]) -> f64 {
    fn go(i: usize, req: &[C64], pool: &[C64], used: &mut Vec<bool>, worst: f64, best: &mut f64) {
        if worst >= *best {
            return;
        }
        if i == req.len() {
            *best = worst;
            return;
        }
        for k in 0..pool.len() {
            if !used[k] {
                used[k] = true;
                go(
                    i + 1,
                    req,
                    pool,
                    used,
                    worst.max(rel(req[i], pool[k])),
                    best,
                );
                used[k] = false;
            }
        }
    }
    let mut best = f64::INFINITY;
    go(0, req, pool, &mut vec![false; pool.len()], 0.0, &mut best);
    best
}

fn poles_of(v: &Value) -> Vec<C64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| C64::new(p["re"].as_f64().unwrap(), p["im"].as_f64().unwrap()))
        .collect()
}

/// Each refusal with its exact input: exit 1 and a message saying why and what would work.
#[test]
fn impossible_designs_are_refused_with_exit_1() {
    let cases: [(&str, &str, &[&str]); 8] = [
        (
            "design_robust_near_triple.toml",
            "poles",
            &[
                "does not achieve what was asked: poles residual",
                "> tolerance 1e-6",
                "requested -3.000010",
            ],
        ),
        (
            "design_robust_triple_pair.toml",
            "poles",
            &[
                "-3.000000+3.000000j is asked for 3 times",
                "at most 2 times",
                "move the copies apart",
            ],
        ),
        (
            "design_robust_triple_real.toml",
            "poles",
            &["-3.000000 is asked for 3 times", "at most 2 times"],
        ),
        (
            "design_robust_below_axis.toml",
            "poles",
            &["control.targets[0] = [-3, -3] has im < 0", "write [-3, 3]"],
        ),
        (
            "design_sm_below_axis.toml",
            "gains",
            &[
                "control.shift[0].to = [-2.8, -2.9] has im < 0",
                "write [-2.8, 2.9]",
            ],
        ),
        (
            "design_sm_onto_pole.toml",
            "poles",
            &[
                "onto the pole -1.540379+3.775425j that the loop already has",
                "choose a target",
            ],
        ),
        (
            "design_sm_real_double.toml",
            "poles",
            &["-3.000000 is asked for 2 times", "at most 1 times"],
        ),
        (
            "design_sm_huge.toml",
            "gains",
            &[
                "too ill-conditioned to mean anything",
                "MAX_AMPLIFICATION",
                "targets nearer",
            ],
        ),
    ];
    for (file, cmd, expect) in cases {
        let path = fixture(file);
        let (code, out, err) = flexarm(&[cmd, &path]);
        assert_eq!(code, 1, "{file}: exit {code}, stdout {out}, stderr {err}");
        assert!(out.is_empty(), "{file}: printed {out}");
        for e in expect {
            assert!(err.contains(e), "{file}: {e:?} not in {err}");
        }
        // The same refusal in-process, typed.
        let l = load(file);
        let arm = flexarm::model::arm::twolink::TwoLink::new(l.resolved.arm().unwrap().clone());
        let e = design::design(&l.resolved.control, &arm).unwrap_err();
        assert!(
            matches!(
                e,
                DesignError::RepeatedTarget { .. }
                    | DesignError::TargetBelowAxis { .. }
                    | DesignError::TargetOnExistingPole { .. }
                    | DesignError::IllConditioned { .. }
                    | DesignError::VerificationFailed { .. }
            ),
            "{file}: {e:?}"
        );
    }
}

/// The case: 1e6 ± 1e6j gives gains ~1e10 and more (the refusal names them).
#[test]
fn huge_gains_are_named() {
    let (_, _, err) = flexarm(&["gains", &fixture("design_sm_huge.toml")]);
    let k: f64 = err
        .split("max |K| = ")
        .nth(1)
        .and_then(|s| s.split(')').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!(k > 1e10, "{err}");
}

/// A pair given twice (multiplicity 2 = rank B) is hit to 1e-10, checked on the closed-loop
/// eigenvalues computed here from A + B K, matched to the targets by brute force; the text
/// and JSON outputs carry the residual.
#[test]
fn repeated_pair_is_hit_and_the_residual_is_printed() {
    let file = "design_robust_repeated_pair.toml";
    let l = load(file);
    let a = ArmAnalysis::new(l.resolved.arm().unwrap(), &l.resolved.control).unwrap();
    let k = a.gains.clone().unwrap();
    let closed = linalg::eigenvalues(&(&a.linear.a + &a.linear.b * &k)).unwrap();
    let ControllerSpec::Robust { targets } = &l.resolved.control else {
        panic!("robust fixture");
    };
    // The six slow targets (−3 ± 3j twice, −5 ± 4j) against the closed loop's six slow
    // poles by brute force (the other poles are beyond |λ| = 68).
    let slow: Vec<C64> = targets
        .iter()
        .copied()
        .filter(|t| t.norm() < 10.0)
        .collect();
    let pool: Vec<C64> = closed.iter().copied().filter(|z| z.norm() < 10.0).collect();
    assert_eq!(slow.len(), 6);
    let worst_slow = brute_bottleneck(&slow, &pool);
    assert!(worst_slow < 1e-10, "repeated pair missed by {worst_slow:e}");
    let v = a.verification.clone().unwrap();
    assert!(v.ok && v.residual < 1e-10, "{v:?}");
    assert!(v.residual >= worst_slow * (1.0 - 1e-9));

    let (code, text, _) = flexarm(&["gains", &fixture(file)]);
    assert_eq!(code, 0);
    assert!(text.contains("verification (poles)"), "{text}");
    let line = text
        .lines()
        .find(|l| l.trim().starts_with("residual"))
        .unwrap();
    let printed: f64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert!(printed < 1e-10 && line.ends_with("ok"), "{line}");
    // The text lists each requested pole beside the achieved one.
    assert_eq!(text.matches("-3.000000+3.000000j").count(), 4, "{text}");

    let (code, json, _) = flexarm(&["poles", &fixture(file), "--format", "json"]);
    assert_eq!(code, 0);
    let j: Value = serde_json::from_str(&json).unwrap();
    let ver = &j["verification"];
    assert_eq!(ver["kind"], "poles");
    assert_eq!(ver["ok"], true);
    assert!(ver["residual"].as_f64().unwrap() < 1e-10);
    assert_eq!(ver["tolerance"].as_f64().unwrap(), verify::POLE_TOL);
    let req = poles_of(&ver["requested"]);
    let ach = poles_of(&ver["achieved"]);
    assert_eq!(req.len(), 12);
    for (r, a) in req.iter().zip(&ach) {
        assert!(rel(*r, *a) < 1e-10, "{r} -> {a}");
    }
    // The achieved poles are the JSON's own closed-loop pole list.
    let listed: Vec<C64> = j["poles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| C64::new(p["re"].as_f64().unwrap(), p["im"].as_f64().unwrap()))
        .collect();
    for z in &ach {
        assert!(listed.iter().any(|p| (p - z).norm() <= 1e-9 * z.norm()));
    }
}

/// Example 3's GRG (ω = 4, ζ = 0.7, thesis Table 4.6) is verified on the rigid model it is
/// designed on: −ζω ± jω√(1−ζ²) = −2.8 ± 2.856571j, both joints; the flexible loop keeps
/// the thesis's closed-loop values.
#[test]
fn grg_is_verified_on_the_rigid_model() {
    let (code, json, _) = flexarm(&["poles", "scenarios/example3.toml", "--format", "json"]);
    assert_eq!(code, 0);
    let j: Value = serde_json::from_str(&json).unwrap();
    let ver = &j["verification"];
    assert_eq!(ver["kind"], "rigid-poles");
    assert!(ver["model"].as_str().unwrap().contains("rigid model"));
    assert!(ver["residual"].as_f64().unwrap() < 1e-12, "{ver}");
    let (w, z) = (4.0f64, 0.7f64);
    let want = C64::new(-z * w, w * (1.0 - z * z).sqrt());
    for r in poles_of(&ver["requested"]) {
        assert!(
            (r - want).norm() < 1e-12 || (r - want.conj()).norm() < 1e-12,
            "{r}"
        );
    }
    let first = &j["poles"][0];
    assert!((first["re"].as_f64().unwrap() + 2.792536).abs() < 1e-6);
    assert!((first["im"].as_f64().unwrap() - 2.956934).abs() < 1e-6);
}

/// Simon-Mitter from base "none": the split is reported, and the poles no shift targets
/// are listed with where they were in the open loop (from `poles --loop open`) and where
/// they are in the closed loop (from `poles`), distance = |after − before| / max(|before|, 1).
#[test]
fn simon_mitter_reports_the_poles_it_moved() {
    let file = fixture("design_sm_split.toml");
    let run = |args: &[&str]| -> Value {
        let (code, out, err) = flexarm(args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let closed = run(&["poles", &file, "--format", "json"]);
    let open = run(&["poles", &file, "--format", "json", "--loop", "open"]);
    assert!(open.get("verification").is_none());
    let list = |v: &Value| -> Vec<C64> {
        v["poles"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| C64::new(p["re"].as_f64().unwrap(), p["im"].as_f64().unwrap()))
            .collect()
    };
    let (open_p, closed_p) = (list(&open), list(&closed));
    let ver = &closed["verification"];
    assert_eq!(ver["ok"], true);
    assert!(ver["residual"].as_f64().unwrap() < 1e-10);
    assert!(ver["note"].as_str().unwrap().contains("split first"));
    let moved = ver["moved"].as_array().unwrap();
    // Two shifts place 4 of 12 poles; the 8 flexible poles all moved (the split's doing).
    assert_eq!(moved.len(), 8, "{ver}");
    for m in moved {
        let b = C64::new(
            m["before"]["re"].as_f64().unwrap(),
            m["before"]["im"].as_f64().unwrap(),
        );
        let a = C64::new(
            m["after"]["re"].as_f64().unwrap(),
            m["after"]["im"].as_f64().unwrap(),
        );
        assert!(
            open_p
                .iter()
                .any(|p| (p - b).norm() < 1e-9 * b.norm().max(1.0))
        );
        assert!(
            closed_p
                .iter()
                .any(|p| (p - a).norm() < 1e-9 * a.norm().max(1.0))
        );
        let d = m["distance"].as_f64().unwrap();
        assert!((d - rel(b, a)).abs() <= 1e-12 * d.max(1e-300));
        assert!(d > verify::POLE_TOL);
    }
    // The numbers: the first flexible mode 44.355 -> 44.337.
    assert!(moved.iter().any(|m| {
        (m["before"]["im"].as_f64().unwrap() - 44.355).abs() < 1e-3
            && (m["after"]["im"].as_f64().unwrap() - 44.337).abs() < 1e-3
    }));
    let (_, text, _) = flexarm(&["gains", &file]);
    assert!(
        text.contains("8 pole(s) moved that no shift asked to move"),
        "{text}"
    );
    assert!(text.contains("note: base \"none\""), "{text}");
}

/// LQR on Example 3: the Riccati residual is recomputed here from P (with a plain inverse
/// of R, relative to ‖Q‖) and K = −R⁻¹BᵀP is the gain printed.
#[test]
fn lqr_riccati_residual_is_small() {
    let file = "design_lqr.toml";
    let l = load(file);
    let ControllerSpec::Lqr { q, r } = &l.resolved.control else {
        panic!("lqr fixture");
    };
    let a = ArmAnalysis::new(l.resolved.arm().unwrap(), &l.resolved.control).unwrap();
    let (am, bm) = (&a.linear.a, &a.linear.b);
    let sol = lqr::lqr(am, bm, q, r).unwrap();
    let p = &sol.riccati;
    let rinv = r.clone().try_inverse().unwrap();
    let res = am.transpose() * p + p * am - p * bm * &rinv * bm.transpose() * p + q;
    let rel_q = res.norm() / q.norm();
    assert!(rel_q < 1e-9, "Riccati residual / |Q| = {rel_q:e}");
    let k: DMatrix<f64> = -(&rinv * bm.transpose() * p);
    assert!((&k - a.gains.as_ref().unwrap()).norm() <= 1e-10 * k.norm());
    let v = a.verification.unwrap();
    assert_eq!(v.kind, verify::VerifyKind::Riccati);
    assert!(v.ok && v.residual < 1e-10);

    let (code, json, _) = flexarm(&["gains", &fixture(file), "--format", "json"]);
    assert_eq!(code, 0);
    let j: Value = serde_json::from_str(&json).unwrap();
    assert_eq!(j["verification"]["kind"], "riccati");
    assert!(j["verification"]["residual"].as_f64().unwrap() < 1e-10);
    let (_, text, _) = flexarm(&["gains", &fixture(file)]);
    assert!(text.contains("verification (riccati)"), "{text}");
}

/// Independent cross-check: the double integrator x1' = x2, x2' = u with u = k1 x1 + k2 x2
/// has characteristic polynomial s² − k2 s − k1, so poles p, p̄ need k1 = −|p|², k2 = 2 Re p.
#[test]
fn robust_matches_the_analytic_two_state_placement() {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let p = C64::new(-1.0, 2.0);
    let r = robust::place(&a, &b, &[p, p.conj()], robust::DEFAULT_SWEEPS).unwrap();
    assert!((r.gains[(0, 0)] + 5.0).abs() < 1e-12, "{}", r.gains);
    assert!((r.gains[(0, 1)] + 2.0).abs() < 1e-12, "{}", r.gains);
    // Real targets −1, −4: s² + 5 s + 4, k1 = −4, k2 = −5.
    let r = robust::place(&a, &b, &[C64::new(-1.0, 0.0), C64::new(-4.0, 0.0)], 60).unwrap();
    assert!((r.gains[(0, 0)] + 4.0).abs() < 1e-12 && (r.gains[(0, 1)] + 5.0).abs() < 1e-12);
    // One input cannot place a pole twice.
    let e = robust::place(&a, &b, &[C64::new(-2.0, 0.0); 2], 60).unwrap_err();
    assert!(
        matches!(
            e,
            DesignError::RepeatedTarget {
                count: 2,
                inputs: 1,
                ..
            }
        ),
        "{e:?}"
    );
}

/// An uncontrollable mode (−3 here: no input reaches the third state) is refused unless it
/// is itself a target.
#[test]
fn uncontrollable_mode_is_refused() {
    let a = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-1.0, -2.0, -3.0]));
    let b = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    let t = |v: [f64; 3]| v.map(|x| C64::new(x, 0.0));
    let e = robust::place(&a, &b, &t([-4.0, -5.0, -6.0]), 60).unwrap_err();
    match e {
        DesignError::UncontrollableMode { pole, .. } => assert!((pole + 3.0).norm() < 1e-12),
        other => panic!("{other:?}"),
    }
    assert!(e_message_says_what_works(&robust::place(
        &a,
        &b,
        &t([-4.0, -5.0, -6.0]),
        60
    )));
    let ok = robust::place(&a, &b, &t([-4.0, -5.0, -3.0]), 60).unwrap();
    let closed = linalg::eigenvalues(&(&a + &b * &ok.gains)).unwrap();
    assert!(brute_bottleneck(&t([-4.0, -5.0, -3.0]), &closed) < 1e-12);
}

fn e_message_says_what_works(r: &Result<robust::Robust, DesignError>) -> bool {
    match r {
        Err(e) => e.to_string().contains("include it among the targets"),
        Ok(_) => false,
    }
}

/// The library's assignment (bottleneck, then least sum) against brute force, on
/// deterministic pseudo-random sets where greedy matching goes wrong.
#[test]
fn pole_matching_is_optimal() {
    let mut s = 12345u64;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64) / ((1u64 << 53) as f64) * 4.0 - 2.0
    };
    for _ in 0..200 {
        let n = 5;
        let req: Vec<C64> = (0..n).map(|_| C64::new(next(), next())).collect();
        let pool: Vec<C64> = (0..n + 1).map(|_| C64::new(next(), next())).collect();
        let (assign, worst) = verify::match_poles(&req, &pool);
        let mut seen = assign.clone();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), n);
        let check = assign
            .iter()
            .enumerate()
            .map(|(i, &k)| rel(req[i], pool[k]))
            .fold(0.0, f64::max);
        assert_eq!(check, worst);
        let best = brute_bottleneck(&req, &pool);
        assert!(
            (worst - best).abs() <= 1e-15 * best.max(1.0),
            "{worst} vs {best}"
        );
    }
}
