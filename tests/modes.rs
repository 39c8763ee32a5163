//! Clamped-free modes: closed-form modal integrals against high-order quadrature, and the
//! orthogonality relations the model relies on (thesis eq. 2.18, errata's corrected form:
//! ∫φrφs dx = l δrs, ∫φr''φs'' dx = λr⁴ l δrs), for all 8 modes.

use flexarm::model::arm::ModeRoots;
use flexarm::model::arm::modes::{LinkModes, Mode, exact_root, integrate, root};

/// Quadrature: 64 panels × 24 Gauss points, far past convergence for ≤ 8 half-waves, so the
/// comparison is limited by round-off (~1e-15); 1e-12 relative is asked.
fn quad(f: impl Fn(f64) -> f64, l: f64) -> f64 {
    integrate(f, 0.0, l, 64)
}

#[test]
fn closed_form_integrals_match_quadrature_for_both_root_sets() {
    for roots in [ModeRoots::Exact, ModeRoots::Thesis] {
        for r in 1..=8 {
            let l = 0.7;
            let m = Mode::new(root(roots, r), l);
            let q0 = quad(|x| m.eval(x)[0], l);
            let q1 = quad(|x| x * m.eval(x)[0], l);
            assert!(
                (m.integral() - q0).abs() < 1e-12 * q0.abs().max(l),
                "{roots:?} r={r}"
            );
            assert!(
                (m.first_moment() - q1).abs() < 1e-12 * q1.abs().max(l * l),
                "{roots:?} r={r}"
            );
        }
    }
}

#[test]
fn exact_modes_are_orthonormal_and_stiffness_is_lambda4() {
    let l = 1.3;
    let modes: Vec<Mode> = (1..=8).map(|r| Mode::new(exact_root(r), l)).collect();
    for (i, a) in modes.iter().enumerate() {
        // Clamped root, free tip: φ(0) = φ'(0) = 0, φ''(l) = 0 (moment-free), |φ(l)| = 2.
        let [p0, d0, _] = a.eval(0.0);
        assert!(p0.abs() < 1e-12 && d0.abs() < 1e-12 * a.lambda);
        assert!(a.eval(l)[2].abs() < 1e-9 * a.lambda * a.lambda);
        assert!((a.tip().abs() - 2.0).abs() < 1e-12);
        for (j, b) in modes.iter().enumerate() {
            let mass = quad(|x| a.eval(x)[0] * b.eval(x)[0], l);
            let stiff = quad(|x| a.eval(x)[2] * b.eval(x)[2], l);
            let (want_m, want_k) = if i == j {
                (l, a.lambda.powi(4) * l)
            } else {
                (0.0, 0.0)
            };
            assert!((mass - want_m).abs() < 1e-12 * l, "m[{i}][{j}] = {mass}");
            let scale = a.lambda.powi(2) * b.lambda.powi(2) * l;
            assert!(
                (stiff - want_k).abs() < 1e-12 * scale,
                "k[{i}][{j}] = {stiff}"
            );
        }
    }
    // The modal constants the model uses: kw = EI l λ⁴ and modal mass μ l, and
    // Σ over all modes of nq²/m → ∫μ dx (Parseval for the constant 1), slowly: the terms
    // are (2σ_r/X_r)² ≈ 16/((2r−1)²π²) for large r, so the tail after 8 modes is about
    // (16/π²)/(4·8) ≈ 0.051 of the mass; check 8 modes capture 1 − 0.051 ± 0.01.
    let lm = LinkModes::new(l, 2.5, 0.8, 8, ModeRoots::Exact);
    let captured: f64 = lm.nq.iter().map(|n| n * n / lm.modal_mass).sum::<f64>() / (0.8 * l);
    assert!((captured - (1.0 - 0.051)).abs() < 0.01, "{captured}");
    assert!((lm.kw[0] - 2.5 * l * (exact_root(1) / l).powi(4)).abs() < 1e-12 * lm.kw[0]);
}

/// Table 2.1: σ1 = 0.7340, σ2 = 1.0184 for the thesis roots (4 decimals as printed, the
/// second truncated rather than rounded: 1.01847).
#[test]
fn table_2_1_sigma() {
    let s1 = Mode::new(1.875, 1.0).sigma;
    let s2 = Mode::new(4.694, 1.0).sigma;
    assert!((s1 - 0.7340).abs() < 5e-5, "{s1}");
    assert!((s2 - 1.0184).abs() < 1e-4, "{s2}");
}

/// Every shipped scenario loads, and a save/load round trip keeps every value.
#[test]
fn shipped_scenarios_round_trip() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let s = flexarm::scenario::Scenario::load(&path).unwrap();
            let back =
                flexarm::scenario::Scenario::from_toml_str(&s.to_toml_string(), "saved").unwrap();
            assert_eq!(s, back, "{}", path.display());
            n += 1;
        }
    }
    assert!(n >= 3);
}
