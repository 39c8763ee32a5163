//! Girvin (1992) reference values: Tables 4.1-4.10, the TAPB3 sample run and Appendix D,
//! against the transfer-matrix model. Units are the thesis's "consistent" ones: in, s, and
//! the weight density 9.55e-2 lb/in³ used as a mass density (notes/errata.md).
//!
//! Tolerances: a printed value with d decimals is matched to half a unit of its last digit
//! (plus 1e-9 for binary rounding). Entries the thesis gets wrong are listed explicitly with
//! the value computed here; every one of them was checked independently (60-digit
//! evaluation of the thesis's own literal eq. 3.16 with mpmath, or the exact uniform-beam
//! solution), and the counts of misses are those the errata reports.

use flexarm::model::beam::taper::{
    DesignSpec, Discretization, LinearTaper, base_inertia, design_for_zero_ratio, first_zero_pole,
    height_for_inertia, tip_width_for_inertia,
};
use flexarm::model::beam::tmm::{Beam, BeamError, Boundary, Element, RootKind};

const E: f64 = 1.0e7;
const RHO: f64 = 9.55e-2;
const L: f64 = 40.0;

fn taper(a: f64, b: f64) -> LinearTaper {
    LinearTaper {
        length: L,
        base_width: a,
        tip_width: b,
        height: 1.0,
        youngs_modulus: E,
        density: RHO,
    }
}

fn uniform(w: f64, n: usize) -> Beam {
    Beam::uniform(L, RHO * w, E * w.powi(3) / 12.0, n, Boundary::PinnedFree).unwrap()
}

/// Zeros (1..=5) and poles (1..=5) of a pinned-free beam.
fn five(beam: &Beam) -> (Vec<f64>, Vec<f64>) {
    let z = beam.zeros(1.0, 800.0).unwrap().roots;
    let p = beam.poles(1.0, 500.0).unwrap().roots;
    assert!(z.len() >= 5 && p.len() >= 5, "{z:?} {p:?}");
    (z[..5].to_vec(), p[..5].to_vec())
}

/// Half a unit in the last of 4 significant digits (the thesis's table format).
fn half_ulp4(x: f64) -> f64 {
    0.5 * 10f64.powi(x.abs().log10().floor() as i32 - 3) + 1e-9
}

/// Compares a table given as [z1, p1, z2, p2, ...] with computed zeros and poles; `misses`
/// lists (index into the row, value computed here) for the entries the thesis misprints.
fn check_row(name: &str, row: &[f64; 10], z: &[f64], p: &[f64], misses: &[(usize, f64)]) {
    for (k, want) in row.iter().enumerate() {
        let got = if k % 2 == 0 { z[k / 2] } else { p[k / 2] };
        if let Some(&(_, fixed)) = misses.iter().find(|m| m.0 == k) {
            // A known miss: the table is off by more than its rounding, the value is ours.
            assert!(
                (got - want).abs() > half_ulp4(*want),
                "{name}[{k}] is not a miss: {got}"
            );
            assert!(
                (got - fixed).abs() < 1e-4 * fixed,
                "{name}[{k}]: {got} vs {fixed}"
            );
        } else {
            assert!(
                (got - want).abs() <= half_ulp4(*want),
                "{name}[{k}]: {got} vs table {want}"
            );
        }
    }
}

/// Table 4.3 (Method 1): NE, then [z1, p1, z2, p2, ..., z5, p5].
#[rustfmt::skip]
const T43: [(usize, [f64; 10]); 6] = [
    (3, [13.91, 13.64, 45.57, 38.08, 121.2, 88.16, 210.8, 137.5, 357.8, 219.5]),
    (5, [13.99, 15.95, 55.99, 43.24, 122.0, 85.31, 223.2, 147.5, 383.8, 234.7]),
    (10, [13.73, 16.05, 57.28, 46.19, 134.2, 92.52, 242.9, 154.9, 382.1, 233.3]),
    (20, [13.69, 15.96, 56.91, 46.21, 133.8, 93.20, 244.7, 157.0, 389.4, 237.7]),
    (40, [13.68, 15.92, 56.84, 46.14, 133.6, 93.13, 244.2, 157.0, 388.9, 237.9]),
    (80, [13.68, 15.91, 56.83, 46.11, 133.5, 93.09, 244.1, 157.0, 388.7, 237.8]),
];

/// Table 4.4 (Method 2), same layout.
#[rustfmt::skip]
const T44: [(usize, [f64; 10]); 6] = [
    (3, [13.09, 15.57, 53.77, 38.66, 120.4, 85.88, 233.6, 154.4, 360.6, 220.3]),
    (5, [13.49, 15.82, 56.12, 45.82, 135.1, 93.17, 234.7, 148.3, 384.6, 231.1]),
    (10, [13.64, 15.89, 56.62, 46.03, 133.0, 92.90, 243.4, 156.6, 388.2, 237.4]),
    (20, [13.67, 15.90, 56.78, 46.09, 133.4, 93.03, 243.9, 156.9, 388.3, 237.7]),
    (40, [13.68, 15.91, 56.82, 46.10, 133.5, 93.06, 244.1, 156.9, 388.6, 237.7]),
    (80, [13.68, 15.91, 56.83, 46.10, 133.5, 93.06, 244.1, 156.9, 388.6, 237.8]),
];

/// Table 4.5 (I_y = 764.05): A, B as printed, then [z1, p1, ..., z5, p5].
#[rustfmt::skip]
const T45: [(f64, f64, [f64; 10]); 8] = [
    (0.375, 0.375, [7.745, 10.68, 41.85, 34.59, 103.4, 72.18, 192.2, 123.4, 308.4, 188.3]),
    (0.4, 0.367, [8.153, 11.04, 43.15, 35.48, 105.9, 73.88, 196.6, 126.2, 315.3, 192.6]),
    (0.5, 0.333, [9.762, 12.46, 47.38, 38.80, 115.0, 80.17, 212.7, 136.5, 340.5, 208.0]),
    (0.6, 0.3, [11.34, 13.84, 51.37, 41.87, 123.1, 85.75, 226.6, 145.5, 362.0, 221.2]),
    (0.7, 0.267, [12.90, 15.21, 55.05, 44.73, 130.2, 90.75, 238.6, 153.4, 380.3, 232.6]),
    (0.8, 0.233, [14.44, 16.60, 58.45, 47.41, 136.4, 95.19, 248.7, 160.1, 395.5, 242.3]),
    (0.9, 0.2, [15.98, 18.03, 61.60, 49.94, 141.7, 99.14, 257.1, 165.9, 407.8, 250.3]),
    (1.0, 0.167, [17.50, 19.52, 64.51, 52.36, 146.2, 102.6, 263.6, 170.6, 416.9, 256.5]),
];

/// Table 4.7 (I_y = 1528.1), same layout.
#[rustfmt::skip]
const T47: [(f64, f64, [f64; 10]); 6] = [
    (0.75, 0.75, [15.49, 21.35, 83.71, 69.16, 206.7, 144.4, 384.4, 246.8, 616.7, 376.7]),
    (0.8, 0.733, [16.31, 22.08, 86.03, 70.95, 211.7, 147.7, 393.2, 252.5, 630.6, 385.1]),
    (0.9, 0.7, [17.92, 23.51, 90.50, 74.35, 221.2, 154.2, 409.9, 263.1, 656.8, 401.1]),
    (1.0, 0.667, [19.52, 24.92, 94.76, 77.60, 230.1, 160.3, 425.4, 273.1, 681.0, 415.9]),
    (1.1, 0.633, [21.11, 26.30, 98.83, 80.73, 238.4, 166.1, 439.9, 282.4, 703.3, 429.6]),
    (1.2, 0.6, [22.68, 27.68, 102.7, 83.74, 246.2, 171.5, 453.2, 291.0, 724.0, 442.4]),
];

/// Table 4.1: uniform W = 0.5 in against Rao's pinned-free β_n l = 3.926602, 7.068583,
/// 10.210176 (eq. 4.1); the model is exact for a uniform beam, so 1e-6 relative is the
/// precision of the printed β_n l.
#[test]
fn table_4_1_uniform_poles() {
    let beam = uniform(0.5, 1);
    let p = beam.poles(1.0, 100.0).unwrap();
    assert_eq!(p.count, 3);
    let c = (E * 0.5f64.powi(3) / 12.0 / (RHO * 0.5 * L.powi(4))).sqrt();
    for ((got, bl), table) in p
        .roots
        .iter()
        .zip([3.926602, 7.068583, 10.210176])
        .zip([14.23, 46.12, 96.23])
    {
        let exact = bl * bl * c;
        assert!((got - exact).abs() < 1e-6 * exact, "{got} vs {exact}");
        assert!((got - table).abs() <= 0.005 + 1e-9, "{got} vs {table}");
    }
    // Errata: pole 1 = 14.2328 rad/s with weight density used as mass density.
    assert!((p.roots[0] - 14.2328).abs() < 5e-5);
}

/// Table 4.2: the same uniform beam as 1 and as 20 elements gives identical roots (to
/// round-off: 1e-11), and both match the table's printed digits.
#[test]
fn table_4_2_discretization_of_uniform_beam() {
    let row = [
        10.33, 14.23, 55.80, 46.12, 137.8, 96.23, 256.2, 164.6, 411.1, 251.1,
    ];
    let (z1, p1) = five(&uniform(0.5, 1));
    let (z20, p20) = five(&uniform(0.5, 20));
    check_row("4.2 NE=1", &row, &z1, &p1, &[]);
    check_row("4.2 NE=20", &row, &z20, &p20, &[]);
    for (a, b) in z1.iter().chain(&p1).zip(z20.iter().chain(&p20)) {
        assert!((a - b).abs() < 1e-11 * a, "{a} vs {b}");
    }
}

/// The TAPB3 input file of the sample run (section 3.3.3), as printed.
fn tapb3() -> Beam {
    let rows = [
        (2.222222, 0.0716250, 0.0351563),
        (4.444444, 0.0663194, 0.0279082),
        (4.444444, 0.0610139, 0.0217318),
        (4.444444, 0.0557083, 0.0165413),
        (4.444444, 0.0504028, 0.0122510),
        (4.444444, 0.0450972, 0.00877522),
        (4.444444, 0.0397917, 0.00602816),
        (4.444444, 0.0344861, 0.00392411),
        (4.444444, 0.0291806, 0.00237733),
        (2.222222, 0.0238750, 0.00130208),
    ];
    let els = rows
        .iter()
        .map(|&(l, m, i)| Element {
            length: l,
            mass_per_length: m,
            ei: i * E,
        })
        .collect();
    Beam::new(els, Boundary::PinnedFree).unwrap()
}

/// TAPB3 sample run: every zero in [1, 400] and pole in [1, 300], no more, no fewer.
/// References: the thesis's 3-decimal output, and a 60-digit mpmath evaluation of the
/// thesis's literal NUM (eq. 3.16) and DEN on the same input file, matched to 1e-10
/// relative (our own accuracy is ~1e-13; 1e-10 leaves margin for the reference's Newton).
/// Zeros 3 and 4 are printed 133.016 and 243.353 but are 133.01547 and 243.35220: the
/// FORTRAN's literal 3×3 minor loses digits there (errata, "The numerical trap"). The
/// errata's "zero 5 = 388.1957" is not confirmed: 60 digits give 388.194987, which the
/// thesis's own output (388.195) also rounds to.
#[test]
fn tapb3_sample_run() {
    let beam = tapb3();
    let z = beam.zeros(1.0, 400.0).unwrap();
    let p = beam.poles(1.0, 300.0).unwrap();
    assert_eq!((z.count, p.count), (5, 5));
    let z_ref = [
        13.6439443503,
        56.6159303015,
        133.015466832,
        243.352204044,
        388.194987496,
    ];
    let p_thesis = [15.890, 46.034, 92.904, 156.637, 237.385];
    let z_thesis = [13.644, 56.616, 133.016, 243.353, 388.195];
    for (k, (got, want)) in z.roots.iter().zip(z_ref).enumerate() {
        assert!(
            (got - want).abs() < 1e-10 * want,
            "zero {k}: {got} vs {want}"
        );
        let printed = z_thesis[k];
        if k == 2 || k == 3 {
            assert!((got - printed).abs() > 0.0005 && (got - printed).abs() < 0.001);
        } else {
            assert!(
                (got - printed).abs() <= 0.0005 + 1e-9,
                "zero {k}: {got} vs {printed}"
            );
        }
    }
    let p_ref = [
        15.8900460929,
        46.0341963765,
        92.9036937564,
        156.636799128,
        237.384860664,
    ];
    for (k, (got, want)) in p.roots.iter().zip(p_ref).enumerate() {
        assert!(
            (got - want).abs() < 1e-10 * want,
            "pole {k}: {got} vs {want}"
        );
        assert!(
            (got - p_thesis[k]).abs() <= 0.0005 + 1e-9,
            "pole {k}: {got}"
        );
    }
}

/// Table 4.3 (Method 1) and Table 4.4 (Method 2), A = 0.75, B = 0.25 (R = 3), NE = 3..80.
/// Misses (58/60 and 57/60, as the errata reports) are one unit in the last printed digit.
#[test]
fn tables_4_3_and_4_4_r3_taper() {
    let t = taper(0.75, 0.25);
    for (ne, row) in &T43 {
        let misses: &[(usize, f64)] = match ne {
            3 => &[(7, 137.4499)],
            10 => &[(5, 92.5254)],
            _ => &[],
        };
        let (z, p) = five(
            &t.beam(*ne, Discretization::Equal, Boundary::PinnedFree)
                .unwrap(),
        );
        check_row(&format!("4.3 NE={ne}"), row, &z, &p, misses);
    }
    for (ne, row) in &T44 {
        let misses: &[(usize, f64)] = match ne {
            5 => &[(5, 93.1648)],
            40 => &[(1, 15.9050)],
            80 => &[(8, 388.6506)],
            _ => &[],
        };
        let (z, p) = five(
            &t.beam(*ne, Discretization::HalfEnd, Boundary::PinnedFree)
                .unwrap(),
        );
        check_row(&format!("4.4 NE={ne}"), row, &z, &p, misses);
    }
}

/// Tables 4.5 and 4.7: constant-I_y families (B from the cubic), Method 2, NE = 20.
/// Misses 6/80 and 4/60 as in the errata: the typos 10.68 (uniform W = 0.375 gives
/// 14.2328·0.75 = 10.6746), 43.15 (43.01; Table 4.8's R = 1.09 column agrees with 43.01:
/// 3.896·11.04) and 144.4; 69.16 (69.18 for B = 0.74998 from the rounded I_y); the others
/// one unit in the last digit.
#[test]
fn tables_4_5_and_4_7_constant_inertia() {
    let m45 = |a: f64| -> &'static [(usize, f64)] {
        match (a * 1000.0).round() as i64 {
            375 => &[(1, 10.6749)],
            400 => &[(2, 43.0148), (3, 35.4747)],
            700 => &[(5, 90.7439)],
            800 => &[(8, 395.5588)],
            1000 => &[(2, 64.5047)],
            _ => &[],
        }
    };
    let m47 = |a: f64| -> &'static [(usize, f64)] {
        match (a * 1000.0).round() as i64 {
            750 => &[(3, 69.1843), (5, 144.3475)],
            900 => &[(2, 90.4945)],
            1000 => &[(2, 94.7549)],
            _ => &[],
        }
    };
    for (iy, table, misses) in [
        (
            764.05,
            &T45[..],
            &m45 as &dyn Fn(f64) -> &'static [(usize, f64)],
        ),
        (1528.1, &T47[..], &m47),
    ] {
        for (a, b_printed, row) in table {
            let b = tip_width_for_inertia(iy, L, *a, 1.0, RHO).unwrap();
            // The table prints B to 3 decimals.
            assert!((b - b_printed).abs() < 5e-4 + 1e-9, "A = {a}: B = {b}");
            let beam = taper(*a, b).beam(20, Discretization::HalfEnd, Boundary::PinnedFree);
            let (z, p) = five(&beam.unwrap());
            check_row(&format!("I_y {iy} A={a}"), row, &z, &p, misses(*a));
        }
    }
}

/// Table 4.6 / 4.9: the first normalized zero z1/p1 (0.7252 at R = 1.00, 0.726 for every
/// uniform width) — the table's own values come from rounded z1 and p1, hence 2e-4.
#[test]
fn normalized_zero_tables_4_6_and_4_9() {
    for w in [0.25, 0.5, 0.75] {
        let (z, p) = five(&uniform(w, 1));
        assert!(
            (z[0] / p[0] - 0.726).abs() < 5e-4,
            "W = {w}: {}",
            z[0] / p[0]
        );
    }
    let (z, p) = five(&uniform(0.25, 1));
    check_row(
        "4.9 W=0.25",
        &[
            5.163, 7.116, 27.90, 23.06, 68.90, 48.12, 128.1, 82.28, 205.6, 125.6,
        ],
        &z,
        &p,
        &[],
    );
    for (r_cols, want) in [
        ((0.6, 764.05), 0.8194),
        ((0.9, 764.05), 0.8863),
        ((1.0, 764.05), 0.8965),
    ] {
        let (a, iy) = r_cols;
        let b = tip_width_for_inertia(iy, L, a, 1.0, RHO).unwrap();
        let (_, _, q) = first_zero_pole(&taper(a, b), 20, Discretization::HalfEnd).unwrap();
        assert!((q - want).abs() < 2e-4, "A = {a}: {q} vs {want}");
    }
}

/// Table 4.10: H = 1, 1.5, 2 with the A = 0.6 design: I_y = 764.05, 1146.1, 1528.1, and
/// poles and zeros that do not move with H (μ and EI are both proportional to H: 1e-12).
/// Then the normalized-zero design (section 4.4.1) run backwards recovers the design.
#[test]
fn table_4_10_variable_height() {
    let b = tip_width_for_inertia(764.05, L, 0.6, 1.0, RHO).unwrap();
    let row = [
        11.34, 13.84, 51.37, 41.87, 123.1, 85.75, 226.6, 145.5, 362.0, 221.2,
    ];
    let mut first = None;
    for (h, iy) in [(1.0, 764.05), (1.5, 1146.1), (2.0, 1528.1)] {
        let t = LinearTaper {
            height: h,
            ..taper(0.6, b)
        };
        assert!(
            (t.base_inertia() - iy).abs() <= 0.05 + 1e-9,
            "H = {h}: {}",
            t.base_inertia()
        );
        let (z, p) = five(
            &t.beam(20, Discretization::HalfEnd, Boundary::PinnedFree)
                .unwrap(),
        );
        check_row(&format!("4.10 H={h}"), &row, &z, &p, &[]);
        let (z0, p0) = first.get_or_insert_with(|| (z.clone(), p.clone())).clone();
        for (x, y) in z.iter().chain(&p).zip(z0.iter().chain(&p0)) {
            assert!((x - y).abs() < 1e-12 * y);
        }
    }
    // Design: ratio z1/p1, p1 and I_y of the H = 1.5 row; it must give back A, B and H.
    let (z1, p1, q) = first_zero_pole(&taper(0.6, b), 20, Discretization::HalfEnd).unwrap();
    let spec = DesignSpec {
        zero_pole_ratio: q,
        first_pole: p1,
        base_inertia: 1.5 * base_inertia(L, 0.6, b, 1.0, RHO),
        length: L,
        youngs_modulus: E,
        density: RHO,
        elements: 20,
        discretization: Discretization::HalfEnd,
        r_min: 1.0,
        r_max: 6.0,
    };
    let d = design_for_zero_ratio(&spec).unwrap();
    // The ratio is found to 1e-13 but z1/p1 is flat in R (dq/dR ≈ 0.07), so R to ~1e-10.
    assert!((d.ratio - 0.6 / b).abs() < 1e-8, "R = {}", d.ratio);
    assert!((d.taper.base_width - 0.6).abs() < 1e-8 && (d.taper.tip_width - b).abs() < 1e-8);
    assert!(
        (d.taper.height - 1.5).abs() < 1e-8,
        "H = {}",
        d.taper.height
    );
    assert!((d.first_pole - p1).abs() < 1e-9 * p1 && (d.first_zero - z1).abs() < 1e-8 * z1);
    assert!(!d.width_exceeds_height);
    // Out of reach: the uniform beam's 0.7252 is the smallest ratio for R >= 1.
    match design_for_zero_ratio(&DesignSpec {
        zero_pole_ratio: 0.70,
        ..spec
    }) {
        Err(BeamError::RatioOutOfReach { min, max, .. }) => {
            assert!(
                (min - 0.7255).abs() < 1e-3 && (max - 0.8964).abs() < 1e-3,
                "{min} {max}"
            );
        }
        other => panic!("expected RatioOutOfReach, got {other:?}"),
    }
    let h = height_for_inertia(1528.1, L, 0.6, b, RHO).unwrap();
    assert!((h - 2.0).abs() < 1e-4);
}

/// Appendix D: pinned-pinned, A = 0.6, B = 0.3, Method 2, NE = 20: ω1 = 7.88606 and
/// ω2 = 32.0601 (printed digits). The printed state matrix is mode 2 (errata: printed
/// twice); it was computed at the rounded ω = 32.06 imposing only w(L) = 0 (its tip moment
/// is 0.237, not 0), so its base-side states agree with ours to ~1e-4 (moment, shear) and
/// ~1e-3 (displacement, slope) only, while our tip moment and displacement vanish.
#[test]
fn appendix_d_pinned_pinned() {
    let beam = taper(0.6, 0.3)
        .beam(20, Discretization::HalfEnd, Boundary::PinnedPinned)
        .unwrap();
    let p = beam.poles(1.0, 50.0).unwrap();
    assert_eq!(p.count, 2);
    assert!((p.roots[0] - 7.88606).abs() <= 5e-6 && (p.roots[1] - 32.0601).abs() <= 5e-5);
    assert!(beam.zeros(1.0, 50.0).unwrap().roots.is_empty());
    let shape = beam.mode_shape(p.roots[1], 0).unwrap();
    assert_eq!(shape.points.len(), 21);
    let v0 = shape.points[0].shear;
    // Thesis columns 1-3 as (−w, ψ, M, V); ours are −(−w, ψ, M, V) up to scale, so the
    // ratios to the base shear are the same.
    let printed: [[f64; 4]; 3] = [
        [0.0, -3.7090242e-04, 0.0, 1.0],
        [-3.8934437e-04, -3.6783076e-04, 1.0483872e+00, 9.8791457e-01],
        [-1.1406488e-03, -3.4168377e-04, 3.0463353e+00, 8.9500392e-01],
    ];
    for (pt, want) in shape.points.iter().zip(&printed) {
        let got = [pt.displacement, pt.slope, pt.moment, pt.shear].map(|x| x / v0);
        for k in 0..4 {
            let tol = if k < 2 {
                1e-3 * want[1].abs().max(want[0].abs())
            } else {
                1e-4 * want[k].abs().max(1.0)
            };
            assert!(
                (got[k] - want[k]).abs() <= tol,
                "x = {}: {got:?} vs {want:?}",
                pt.x
            );
        }
    }
    let tip = shape.points[20];
    let mmax = shape
        .points
        .iter()
        .fold(0.0f64, |m, q| m.max(q.moment.abs()));
    assert!(tip.displacement.abs() < 1e-9 && tip.moment.abs() < 1e-9 * mmax);
    assert_eq!(
        beam.roots(RootKind::CollocatedZeros, 1.0, 50.0)
            .unwrap()
            .count,
        0
    );
}
