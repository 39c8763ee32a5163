//! Pole placement against the 1974 thesis (Maizza-Neto, sec. 3.3, 4.9, Table 4.7), the
//! errata (notes/errata.md), Kautsky, Nichols & Van Dooren (1985) example 1 with scipy's
//! KNV0 result, and closed forms. Conventions: u = K x, closed loop A + B K (scipy's gain is
//! for A − B K). Tolerances are stated at each assertion with where they come from.

use flexarm::design::DesignError;
use flexarm::design::gain_name;
use flexarm::design::robust::{self, Robust, expand_targets, place};
use flexarm::design::simon_mitter::{self, Shift, Source, Target};
use flexarm::linalg::{self, C64};
use flexarm::scenario::{BaseKind as Base, Method, Scenario, ShiftSpec};
use nalgebra::DMatrix;

fn example3() -> Scenario {
    let path = format!("{}/scenarios/example3.toml", env!("CARGO_MANIFEST_DIR"));
    Scenario::load(std::path::Path::new(&path)).unwrap()
}

/// Example 3 with GRG ω = 4, ζ = 0.7 (Table 4.6): A, B, K.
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

/// Remove and return the value of `pool` nearest `z`.
fn take(pool: &mut Vec<C64>, z: C64) -> C64 {
    let i = (0..pool.len())
        .min_by(|&i, &j| (pool[i] - z).norm().total_cmp(&(pool[j] - z).norm()))
        .unwrap();
    pool.remove(i)
}

/// Eigenvalues of D⁻¹ M D, D the power-of-2 diagonal scaling that balances the row and
/// column norms (Parlett-Reinsch): exactly the spectrum of M (the scaling is exact in
/// floating point) with less round-off. Example 3's loops have ‖A + BK‖ ≈ 3e5 against ≈ 2e3
/// balanced; after the open-loop shifts below (κ ≈ 250) linalg::eigenvalues of the
/// unbalanced matrix puts −1.5 + 3.7j at −1.50000000055 + 3.69999999984j, and rescaling the
/// rate states by 4, 16, 64 gives errors 1.4e-10, 4e-11, 2.5e-11: the check's own noise.
fn balanced_eigenvalues(m: &DMatrix<f64>) -> Vec<C64> {
    linalg::eigenvalues(&linalg::scaled(m, &linalg::balance(m))).unwrap()
}

/// One shift: the targets to 1e-10 relative to max(|γ|, 1), every other pole unmoved to
/// 1e-9 relative, checked with `linalg::eigenvalues` of the balanced A + B K (above).
/// Achieved on Example 3 (GRG base and open loop): targets ≤ 7.5e-13, others ≤ 2.9e-12
/// (the errata's 1e-12 / 1e-11); checked unbalanced, the same shifts show up to 1.4e-10.
fn assert_shift(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k0: &DMatrix<f64>,
    shift: Shift,
) -> DMatrix<f64> {
    let before = balanced_eigenvalues(&(a + b * k0));
    let step = simon_mitter::shift_pair(a, b, k0, &shift).unwrap();
    let k = k0 + &step.delta;
    let mut after = balanced_eigenvalues(&(a + b * &k));
    let (mut worst_t, mut worst_o): (f64, f64) = (0.0, 0.0);
    for g in step.targets {
        let got = take(&mut after, g);
        let e = (got - g).norm() / g.norm().max(1.0);
        worst_t = worst_t.max(e);
        assert!(e <= 1e-10, "target {g}: got {got} ({e:.2e})");
    }
    // `moved` is reported as linalg::eigenvalues gives the (unbalanced) loop: bit-identical.
    let shown = linalg::eigenvalues(&(a + b * k0)).unwrap();
    let mut others = before.clone();
    for m in step.moved {
        assert!(shown.contains(&m), "moved pole {m} not in the spectrum");
        let z = take(&mut others, m);
        assert!((z - m).norm() <= 1e-9 * m.norm().max(1.0));
    }
    for z in others {
        let got = take(&mut after, z);
        let e = (got - z).norm() / z.norm().max(1.0);
        worst_o = worst_o.max(e);
        assert!(e <= 1e-9, "pole {z} moved to {got} ({e:.2e})");
    }
    assert!(step.target_error <= 1e-10, "{}", step.target_error);
    println!(
        "{:?} → {:?}: targets {worst_t:.1e}, others {worst_o:.1e}, g0 {:?}",
        shift.from, shift.to, step.g0
    );
    k
}

/// Simon-Mitter on GRG's loop (Table 4.6): complex → complex, real → real (−6.14 and the
/// −1361.5 pole, a 44-unit gain change), real → complex and complex → real, accumulated.
/// Before the shift was computed on the balanced loop the real → real step missed −10 by
/// 6e-10 (6e-11 relative) and moved −3 ± 3j by 2.6e-10: the left eigenvectors of the
/// unbalanced loop carry errors ~ε‖A‖/|λ| ≈ 3e-11 for the slow modes.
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
/// giving ±0.5j, ±1.0j) the two pairs go to Table 4.6's dominant poles as in sec. 4.9
/// (targets to 1e-10 relative, the flexible poles unmoved to 1e-9 relative, as above).
///
/// Table 4.7's modal-control column: its magnitudes depend on the thesis's unpublished
/// perturbation of the double poles at the origin (errata: "signs and magnitudes close, not
/// equal"); ours come from the split above. Signs: 23 of 24 gains have Table 4.7's sign;
/// the exception, k212 = +0.003 (thesis −0.5), is ~0 in ours (|k212| < 0.01 asserted).
/// Magnitudes: the 12 angle and modal position gains within a factor 1.35 of Table 4.7's
/// (ratios 0.78-1.27), the 12 rate gains 0.16-0.40 of its (printed, not asserted).
/// g0 by (3.12) is [−1, 1] for the first shift, [1, 1] for the second (asserted: it is
/// deterministic now that the sign rule no longer reads round-off, see simon_mitter.rs).
#[test]
fn simon_mitter_from_open_loop() {
    let s = example3();
    let a = flexarm::study::analyse(&s).unwrap();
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
    // The flexible model's split poles: 0.49798j and 1.00107j (rigid model: 0.5j, 1.0j).
    assert!(
        close(split[0], 0.0, 0.5, 5e-3) && close(split[2], 0.0, 1.0, 5e-3),
        "{split:?}"
    );
    let k1 = assert_shift(am, bm, &k0, shift);
    let second = Shift {
        from: Source::Complex(C64::new(0.0, 1.0)),
        to: Target::Complex(C64::new(-1.5, 3.7)),
    };
    let k2 = assert_shift(am, bm, &k1, second);
    let r = simon_mitter::simon_mitter(am, bm, &k0, &[shift, second]).unwrap();
    assert!((&r.gains - &k2).norm() <= 1e-12 * k2.norm());
    assert_eq!(r.steps[0].g0, [-1.0, 1.0]);
    assert_eq!(r.steps[1].g0, [1.0, 1.0]);
    println!("SMA gains row 1: {:.3}", r.gains.row(0));
    println!("SMA gains row 2: {:.3}", r.gains.row(1));
    let table_4_7 = [
        [
            -3.9, -1.2, -10.4, 8.2, -3.5, -1.6, -1.4, -0.4, -3.7, 2.9, -1.3, -0.6,
        ],
        [
            -4.2, -1.5, -10.6, 9.4, -4.8, -1.3, -1.5, -0.5, -3.7, 3.4, -1.7, -0.5,
        ],
    ];
    for (i, row) in table_4_7.iter().enumerate() {
        for (j, &t) in row.iter().enumerate() {
            let g = r.gains[(i, j)];
            let name = gain_name(i, j);
            println!("{name}: {g:.3} / Table 4.7 {t} = {:.2}", g / t);
            if name == "k212" {
                assert!(g.abs() < 0.01, "k212 = {g}");
                continue;
            }
            assert!(g * t > 0.0, "{name}: {g:.3} vs Table 4.7 {t}");
            if j < 6 {
                assert!(g / t > 1.0 / 1.35 && g / t < 1.35, "{name}: {g:.3} vs {t}");
            }
        }
    }
}

/// The scenario wiring: method "simon-mitter" with base "grg" and one shift (1e-9: the
/// shift's accuracy above; the other dominant pole to the errata's 4 digits).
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
    let a = flexarm::study::analyse(&s).unwrap();
    let closed = a.closed.unwrap();
    assert!(closed.iter().any(|z| close(*z, -3.0, 3.0, 1e-9)));
    assert!(closed.iter().any(|z| close(*z, -1.5404, 3.7754, 1e-4)));
}

/// |det X| of the unit-normalized eigenvectors of `m` (computed here, not by robust.rs).
fn det_x(m: &DMatrix<f64>) -> f64 {
    linalg::eigen(m).unwrap().right.determinant().norm()
}

/// Orthonormal basis (n × m) of S(λ) = {x : (A − λI) x ∈ range B}, from the SVD of
/// (I − B B⁺)(A − λI): its m smallest right singular vectors.
fn admissible(a: &DMatrix<f64>, b: &DMatrix<f64>, lam: C64) -> DMatrix<C64> {
    let n = a.nrows();
    let m = b.ncols();
    let btb = (b.transpose() * b).try_inverse().unwrap();
    let perp = DMatrix::<f64>::identity(n, n) - b * btb * b.transpose();
    let shifted = a.map(|x| C64::new(x, 0.0)) - DMatrix::<C64>::identity(n, n) * lam;
    let svd = (perp.map(|x| C64::new(x, 0.0)) * shifted).svd(false, true);
    let v = svd.v_t.unwrap().adjoint();
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]));
    DMatrix::from_fn(n, m, |r, c| v[(r, idx[c])])
}

/// First-order optimality of |det X|: moving any eigenvector x_j a step t = 1e-4 along any
/// direction of its admissible space (x_j and i·x_j directions for complex λ, the conjugate
/// column following) does not increase |det X| by more than 1e-9 relative (a first-order
/// ascent direction would gain ~t·|grad| ≫ 1e-9; second order costs ~t² = 1e-8).
fn assert_locally_optimal(a: &DMatrix<f64>, b: &DMatrix<f64>, k: &DMatrix<f64>) {
    let e = linalg::eigen(&(a + b * k)).unwrap();
    let x0 = e.right.clone();
    let d0 = x0.determinant().norm();
    let n = a.nrows();
    let mut worst: f64 = 0.0;
    for j in 0..n {
        let lam = e.values[j];
        if lam.im < 0.0 {
            continue; // moved with its conjugate
        }
        let partner = (0..n).find(|&p| p != j && (e.values[p] - lam.conj()).norm() < 1e-9);
        let s = admissible(a, b, lam);
        let mut dirs = vec![C64::new(1.0, 0.0)];
        if lam.im != 0.0 {
            dirs.push(C64::new(0.0, 1.0));
        }
        for c in 0..s.ncols() {
            for &ph in &dirs {
                for t in [1e-4, -1e-4] {
                    let mut x = x0.clone();
                    let v = x0.column(j) + s.column(c) * ph * C64::new(t, 0.0);
                    let v = v.unscale(v.norm());
                    x.set_column(j, &v);
                    if let Some(p) = partner {
                        x.set_column(p, &v.map(|z| z.conj()));
                    }
                    let gain = x.determinant().norm() / d0 - 1.0;
                    worst = worst.max(gain);
                }
            }
        }
    }
    println!("largest relative |det X| gain under perturbation: {worst:.2e}");
    assert!(worst <= 1e-9, "{worst:.3e}");
}

fn knv_example1() -> (DMatrix<f64>, DMatrix<f64>) {
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            1.380, -0.2077, 6.715, -5.676, -0.5814, -4.290, 0.0, 0.6750, 1.067, 4.273, -6.654,
            5.893, 0.0480, 4.273, 1.343, -2.104,
        ],
    );
    let b = DMatrix::from_row_slice(4, 2, &[0.0, 5.679, 1.136, 1.136, 0.0, 0.0, -3.146, 0.0]);
    (a, b)
}

fn assert_placed(r: &Robust, a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) {
    let mut got = linalg::eigenvalues(&(a + b * &r.gains)).unwrap();
    for want in &r.requested {
        let z = take(&mut got, *want);
        assert!((z - want).norm() <= tol * want.norm(), "{want} vs {z}");
    }
    // robust.rs's own |det X| and κ agree with the independent recomputation.
    assert!((r.det_x - det_x(&(a + b * &r.gains))).abs() <= 1e-9);
    assert!(r.det_x >= r.det_x_start && r.det_x <= 1.0 + 1e-12);
    assert!(r.condition.iter().all(|&c| c >= 1.0 - 1e-12));
}

/// Kautsky, Nichols & Van Dooren (1985) example 1: poles −0.2, −0.5, −5.0566, −8.6659 placed
/// to 1e-8 relative (achieved: 1e-15; round-off of a 4 × 4 with ‖A‖ ≈ 15). |det X| no worse
/// than scipy's place_poles(method="KNV0") result, whose gain (A − BK convention, printed to
/// 8 digits) gives |det X| = 0.655819 here; ours 0.660140 (method 0 plus the Tits-Yang
/// pair update for real poles, 7 sweeps; method 0 alone had 0.654536 after the default 60
/// sweeps and needed ~600 to reach 0.66014). Tolerance (1 − 1e-6): scipy's 8 printed digits
/// move its |det X| by < 1e-7. Ours is a local maximum of |det X| (first-order check).
#[test]
fn robust_knv_example_1() {
    let (a, b) = knv_example1();
    let k_scipy = DMatrix::from_row_slice(
        2,
        4,
        &[
            0.20071427,
            -0.96665799,
            0.24066128,
            -0.10279785,
            0.50587268,
            0.57779091,
            0.51795763,
            -0.41991442,
        ],
    );
    let det_scipy = det_x(&(&a - &b * &k_scipy));
    let targets: Vec<C64> = [-0.2, -0.5, -5.0566, -8.6659]
        .iter()
        .map(|&x| C64::new(x, 0.0))
        .collect();
    let r = place(&a, &b, &targets, robust::DEFAULT_SWEEPS).unwrap();
    println!(
        "KNV example 1: |det X| ours {:.6} (start {:.6}, {} sweeps), scipy KNV0 {det_scipy:.6}\nK = {:.8}",
        r.det_x, r.det_x_start, r.sweeps, r.gains
    );
    assert!((det_scipy - 0.655819).abs() < 1e-6, "{det_scipy}");
    assert_placed(&r, &a, &b, 1e-8);
    assert!(
        r.det_x >= det_scipy * (1.0 - 1e-6),
        "{} < {det_scipy}",
        r.det_x
    );
    assert_locally_optimal(&a, &b, &r.gains);
}

/// Complex targets on the same plant: −1 ± 2j, −5, −8 placed to 1e-8 relative, |det X| ≥
/// the start and ≤ 1, and a local maximum of |det X| (first-order check above). Ours:
/// |det X| = 0.7516, κ = 1.19, 1.19, 1.02, 1.31. Before the exact conjugate-pair update
/// (robust.rs) method 0 stopped at 0.326 (κ ≈ 2), where a 1e-4 step still gained 1.4e-4.
#[test]
fn robust_complex_targets() {
    let (a, b) = knv_example1();
    let targets = expand_targets(&[vec![-1.0, 2.0], vec![-5.0, 0.0], vec![-8.0, 0.0]]).unwrap();
    assert_eq!(targets.len(), 4);
    let r = place(&a, &b, &targets, robust::DEFAULT_SWEEPS).unwrap();
    println!(
        "complex: |det X| {:.6} (start {:.6}), κ {:.3?}",
        r.det_x, r.det_x_start, r.condition
    );
    assert_placed(&r, &a, &b, 1e-8);
    assert!(r.det_x > 0.75, "{}", r.det_x);
    assert_locally_optimal(&a, &b, &r.gains);
    // Conjugate poles have equal condition numbers (1e-9: round-off of X⁻¹).
    assert!((r.condition[0] - r.condition[1]).abs() <= 1e-9 * r.condition[0]);
}

/// Single input: the placement is unique. A = [[0, 1], [100, 0]], B = [0, 1]ᵀ, poles
/// −20 ± 10j: s² + 40 s + 500 = s² − k2 s − (100 + k1) gives K = [−600, −40] (u = Kx;
/// [600, 40] in the A − BK convention). 1e-9 relative: round-off of a 2 × 2.
#[test]
fn robust_single_input_closed_form() {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 100.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let targets = expand_targets(&[vec![-20.0, 10.0]]).unwrap();
    let r = place(&a, &b, &targets, robust::DEFAULT_SWEEPS).unwrap();
    assert!(
        (r.gains[(0, 0)] + 600.0).abs() <= 600.0 * 1e-9 && (r.gains[(0, 1)] + 40.0).abs() <= 40e-9,
        "{}",
        r.gains
    );
    assert_placed(&r, &a, &b, 1e-9);
}

/// Robust placement on Example 3 (12 poles: Table 4.6's with −3 ± 3j, −1.5 ± 3.7j, −6.0
/// dominant): every target achieved to 1e-6 relative (‖A‖ = 4e5 and κ up to ~1e3 limit the
/// check); conditioning reported; the scenario path gives the same loop.
#[test]
fn robust_placement_example3() {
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
    let r = place(&a, &b, &targets, robust::DEFAULT_SWEEPS).unwrap();
    for (want, got) in r.requested.iter().zip(&r.achieved) {
        assert!((want - got).norm() <= 1e-6 * want.norm(), "{want} vs {got}");
    }
    println!(
        "robust: |det X| = {:.3e} (start {:.3e}), sweeps {}, κ = {:.3?}",
        r.det_x, r.det_x_start, r.sweeps, r.condition
    );
    assert!(r.det_x > 0.0 && r.det_x <= 1.0 + 1e-12);
    assert!(r.det_x >= r.det_x_start);
    assert!(r.condition.iter().all(|&c| c >= 1.0 - 1e-9));
    let mut s = example3();
    let c = s.control.as_mut().unwrap();
    c.method = Method::Robust;
    c.targets = Some(t);
    let closed = flexarm::study::analyse(&s).unwrap().closed.unwrap();
    assert!(closed.iter().any(|z| close(*z, -1.5, 3.7, 1e-6)));
}

/// Wrong inputs give the typed error that names them (sizes, symmetry, definiteness,
/// targets, indices), each with the numbers of the mistake.
#[test]
fn typed_input_errors() {
    use flexarm::design::{lqr::lqr, sensitivity::what_if};
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 100.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let eye = DMatrix::<f64>::identity(2, 2);
    let r = DMatrix::from_element(1, 1, 1.0);
    assert_eq!(
        expand_targets(&[vec![-1.0]]).unwrap_err(),
        DesignError::BadTarget {
            index: 0,
            got: vec![-1.0]
        }
    );
    let one = expand_targets(&[vec![-20.0, 0.0]]).unwrap();
    assert_eq!(
        place(&a, &b, &one, 1).unwrap_err(),
        DesignError::TargetCount {
            given: 1,
            states: 2
        }
    );
    let lonely = [C64::new(-1.0, 2.0), C64::new(-3.0, 0.0)];
    assert_eq!(
        place(&a, &b, &lonely, 1).unwrap_err(),
        DesignError::NoConjugate { target: lonely[0] }
    );
    assert_eq!(
        place(&a, &b.transpose(), &one, 1).unwrap_err(),
        DesignError::PlacementShape {
            a: (2, 2),
            b: (1, 2)
        }
    );
    assert_eq!(
        lqr(&a, &b, &eye, &eye).unwrap_err(),
        DesignError::LqrShape {
            a: (2, 2),
            b: (2, 1),
            q: (2, 2),
            r: (2, 2)
        }
    );
    let skew = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 1.0]);
    assert_eq!(
        lqr(&a, &b, &skew, &r).unwrap_err(),
        DesignError::NotSymmetric {
            what: "LQR weight Q"
        }
    );
    assert_eq!(
        lqr(&a, &b, &eye, &(-&r)).unwrap_err(),
        DesignError::NotPositiveDefinite {
            what: "LQR weight R"
        }
    );
    let k = DMatrix::from_row_slice(1, 2, &[-300.0, -30.0]);
    assert_eq!(
        what_if(&a, &b, &k, &[(0, 5, 1.0)], &[0]).unwrap_err(),
        DesignError::NoSuchGain { input: 0, state: 5 }
    );
    let e = what_if(&a, &b, &k, &[], &[7]).unwrap_err();
    assert_eq!(e, DesignError::NoSuchPoleIndex { index: 7 });
    assert_eq!(e.to_string(), "pole 8 does not exist");
    assert_eq!(
        what_if(&a, &b, &k.transpose(), &[], &[0]).unwrap_err(),
        DesignError::GainShape {
            what: "gains",
            expected: (1, 2),
            got: (2, 1)
        }
    );
}
