//! The transfer-matrix beam against exact solutions, invariants and a second method.
//!
//! Uniform beam, c = sqrt(EI/(μL⁴)):
//! - pinned-free poles ω = x² c with tan x = tanh x (Rao, eq. 4.1 of Girvin 1992);
//! - clamped-free poles ω = x² c with 1 + cos x cosh x = 0;
//! - zeros of tip displacement / base torque s = 2k² c with tan k = −tanh k (errata),
//!   the same for tip displacement / base rotation (clamped-free: same 3×3 minor);
//! - collocated zeros of base angle / base torque = the clamped-free poles.
//!
//! The model is exact for a uniform beam however it is cut, so the first 20 roots must
//! match to 1e-10 relative (issue 3's test bound; we get ~1e-13) for 1, 7, 100 and 10,000
//! elements, and the search must find exactly 20 roots below the midpoint between the
//! 20th and the 21st.

use flexarm::model::beam::modes::{AssumedModes, zero_convergence};
use flexarm::model::beam::taper::{Discretization, LinearTaper};
use flexarm::model::beam::tmm::{Beam, BeamError, Boundary, Element, RootKind};
use std::f64::consts::PI;

const MU: f64 = 9.55e-2 * 0.5;
const EI: f64 = 1.0e7 * 0.125 / 12.0;
const L: f64 = 40.0;

/// Root of f in [a, b] by bisection to the last bit (f(a) f(b) < 0).
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m == a || m == b {
            break;
        }
        if (f(m) > 0.0) == (fa > 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// First `n` roots of f near guess(k) ± 0.5 (each isolated there for these equations).
fn roots(f: impl Fn(f64) -> f64 + Copy, guess: impl Fn(usize) -> f64, n: usize) -> Vec<f64> {
    (1..=n)
        .map(|k| bisect(f, guess(k) - 0.5, guess(k) + 0.5))
        .collect()
}

struct Exact {
    pinned_free: Vec<f64>,
    clamped_free: Vec<f64>,
    zeros: Vec<f64>,
}

fn exact(n: usize) -> Exact {
    let c = (EI / (MU * L.powi(4))).sqrt();
    // Each equation divided by cosh x, so that it stays O(1).
    let pf = roots(
        |x: f64| x.sin() - x.cos() * x.tanh(),
        |k| (k as f64 + 0.25) * PI,
        n,
    );
    let cf = roots(
        |x: f64| x.cos() + 1.0 / x.cosh(),
        |k| (k as f64 - 0.5) * PI,
        n,
    );
    let z = roots(
        |x: f64| x.sin() + x.cos() * x.tanh(),
        |k| (k as f64 - 0.25) * PI,
        n,
    );
    Exact {
        pinned_free: pf.iter().map(|x| x * x * c).collect(),
        clamped_free: cf.iter().map(|x| x * x * c).collect(),
        zeros: z.iter().map(|k| 2.0 * k * k * c).collect(),
    }
}

fn check(beam: &Beam, kind: RootKind, want: &[f64], next: f64, label: &str) {
    let to = 0.5 * (want[want.len() - 1] + next);
    let set = beam.roots(kind, 0.0, to).unwrap();
    assert_eq!(set.count, want.len(), "{label}: {:?}", set.roots);
    for (k, (g, w)) in set.roots.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() < 1e-10 * w,
            "{label} root {}: {g} vs {w}",
            k + 1
        );
    }
}

#[test]
fn uniform_beam_first_20_roots_any_element_count() {
    let ex = exact(21);
    for n in [1usize, 7, 100, 10_000] {
        let pf = Beam::uniform(L, MU, EI, n, Boundary::PinnedFree).unwrap();
        let cf = Beam::uniform(L, MU, EI, n, Boundary::ClampedFree).unwrap();
        let label = |s: &str| format!("{s}, {n} elements");
        check(
            &pf,
            RootKind::Poles,
            &ex.pinned_free[..20],
            ex.pinned_free[20],
            &label("pf poles"),
        );
        check(
            &pf,
            RootKind::Zeros,
            &ex.zeros[..20],
            ex.zeros[20],
            &label("pf zeros"),
        );
        check(
            &cf,
            RootKind::Poles,
            &ex.clamped_free[..20],
            ex.clamped_free[20],
            &label("cf poles"),
        );
        if n <= 100 {
            check(
                &cf,
                RootKind::Zeros,
                &ex.zeros[..20],
                ex.zeros[20],
                &label("cf zeros"),
            );
            let cz = &ex.clamped_free;
            check(
                &pf,
                RootKind::CollocatedZeros,
                &cz[..20],
                cz[20],
                &label("pf collocated"),
            );
        }
    }
}

/// NE = 1 and NE = 20: the same uniform beam cut differently gives the same roots, to
/// round-off (1e-12 relative: both are exact, only the arithmetic differs).
#[test]
fn one_and_twenty_elements_identical() {
    let a = Beam::uniform(L, MU, EI, 1, Boundary::PinnedFree).unwrap();
    let b = Beam::uniform(L, MU, EI, 20, Boundary::PinnedFree).unwrap();
    for kind in [RootKind::Poles, RootKind::Zeros] {
        let (ra, rb) = (
            a.roots(kind, 1.0, 2000.0).unwrap(),
            b.roots(kind, 1.0, 2000.0).unwrap(),
        );
        assert_eq!(ra.count, rb.count);
        assert!(ra.count >= 5);
        for (x, y) in ra.roots.iter().zip(&rb.roots) {
            assert!((x - y).abs() < 1e-12 * x, "{kind}: {x} vs {y}");
        }
    }
}

/// Free-free poles: 1 − cos x cosh x = 0 (x ≈ (k + ½)π), two rigid modes at 0 excluded;
/// pinned-pinned: ω = (kπ)² c exactly.
#[test]
fn free_free_and_pinned_pinned_uniform() {
    let c = (EI / (MU * L.powi(4))).sqrt();
    let ff = roots(
        |x: f64| x.cos() - 1.0 / x.cosh(),
        |k| (k as f64 + 0.5) * PI,
        11,
    );
    let ff: Vec<f64> = ff.iter().map(|x| x * x * c).collect();
    let pp: Vec<f64> = (1..=11).map(|k| (k as f64 * PI).powi(2) * c).collect();
    for n in [1usize, 13] {
        let b = Beam::uniform(L, MU, EI, n, Boundary::FreeFree).unwrap();
        check(&b, RootKind::Poles, &ff[..10], ff[10], "free-free");
        let b = Beam::uniform(L, MU, EI, n, Boundary::PinnedPinned).unwrap();
        check(&b, RootKind::Poles, &pp[..10], pp[10], "pinned-pinned");
        assert!(b.zeros(1.0, 1e4).unwrap().roots.is_empty());
    }
}

/// Tip-position zeros of a pinned-free beam do not move with hub inertia or a tip mass
/// (w(L) = 0 kills the tip mass's inertial force; the hub only changes the torque needed),
/// while the poles do; a tip rotary inertia moves the zeros. Exact invariance: 1e-12.
#[test]
fn zeros_ignore_hub_and_tip_mass() {
    let t = LinearTaper {
        length: L,
        base_width: 0.75,
        tip_width: 0.25,
        height: 1.0,
        youngs_modulus: 1e7,
        density: 9.55e-2,
    };
    let bare = t
        .beam(10, Discretization::HalfEnd, Boundary::PinnedFree)
        .unwrap();
    let z0 = bare.zeros(1.0, 2000.0).unwrap().roots;
    let p0 = bare.poles(1.0, 2000.0).unwrap().roots;
    let loaded = bare.clone().with_point_elements(50.0, 0.7, 0.0).unwrap();
    let z1 = loaded.zeros(1.0, 2000.0).unwrap().roots;
    let p1 = loaded.poles(1.0, 2000.0).unwrap().roots;
    assert_eq!(z0.len(), z1.len());
    for (a, b) in z0.iter().zip(&z1) {
        assert!((a - b).abs() < 1e-12 * a, "{a} vs {b}");
    }
    assert!(
        (p0[0] - p1[0]).abs() > 1e-2 * p0[0],
        "poles should move: {p0:?} {p1:?}"
    );
    let spun = bare.with_point_elements(0.0, 0.0, 5.0).unwrap();
    let z2 = spun.zeros(1.0, 2000.0).unwrap().roots;
    assert!(
        (z2[0] - z0[0]).abs() > 1e-3 * z0[0],
        "tip inertia should move zeros"
    );
}

/// Point elements against exact frequency equations: a clamped-free uniform beam with a
/// tip mass m has 1 + cos x cosh x + (m/μL) x (cos x sinh x − sin x cosh x) = 0; with a hub
/// inertia J, the pinned-free beam's collocated zeros (clamped-free frequencies) stay put.
/// A tip mass 10⁶ times the beam's puts the first root at βL ≈ 0.059 (ω ≈ 0.0032 rad/s):
/// still found when searching from 0.
#[test]
fn tip_mass_frequency_equation() {
    let c = (EI / (MU * L.powi(4))).sqrt();
    for r in [0.8, 1e6] {
        // r = tip mass / beam mass; equation divided by cosh x.
        let f = |x: f64| (x.cos() + 1.0 / x.cosh()) + r * x * (x.cos() * x.tanh() - x.sin());
        // Roots are isolated in ((k − 1)π, (k − ½)π) for k >= 2 and below 1.875 for k = 1.
        let mut want = vec![bisect(f, 1e-3, 1.875)];
        want.extend((2..=8).map(|k| bisect(f, (k as f64 - 1.0) * PI, (k as f64 - 0.5) * PI)));
        let want: Vec<f64> = want.iter().map(|x| x * x * c).collect();
        let b = Beam::uniform(L, MU, EI, 3, Boundary::ClampedFree)
            .unwrap()
            .with_point_elements(10.0, r * MU * L, 0.0)
            .unwrap();
        check(
            &b,
            RootKind::Poles,
            &want[..7],
            want[7],
            "clamped-free + tip mass",
        );
        let pf = Beam::uniform(L, MU, EI, 3, Boundary::PinnedFree)
            .unwrap()
            .with_point_elements(10.0, r * MU * L, 0.0)
            .unwrap();
        check(
            &pf,
            RootKind::CollocatedZeros,
            &want[..7],
            want[7],
            "collocated + hub",
        );
    }
}

/// Method 2 converges as NE⁻² toward the continuous taper: the observed order from
/// NE = 40, 80, 160 (log2 of successive difference ratios) is 2 ± 0.15 for p1..p3, z1..z3.
#[test]
fn method_2_converges_as_ne_minus_2() {
    let t = LinearTaper {
        length: L,
        base_width: 0.75,
        tip_width: 0.25,
        height: 1.0,
        youngs_modulus: 1e7,
        density: 9.55e-2,
    };
    let run = |ne| {
        let b = t
            .beam(ne, Discretization::HalfEnd, Boundary::PinnedFree)
            .unwrap();
        let mut v = b.poles(1.0, 100.0).unwrap().roots[..3].to_vec();
        v.extend_from_slice(&b.zeros(1.0, 140.0).unwrap().roots[..3]);
        v
    };
    let (a, b, c) = (run(40), run(80), run(160));
    for k in 0..6 {
        let order = ((b[k] - a[k]) / (c[k] - b[k])).abs().log2();
        assert!((order - 2.0).abs() < 0.15, "root {k}: order {order}");
    }
}

/// A very slender link (L/w = 1500) still finds the right count: frequencies of a linear
/// taper scale exactly with its widths (μ ∝ w, EI ∝ w³), so the slender link's roots are
/// those of a stout one times the width ratio, to round-off (1e-11), and as many.
#[test]
fn very_slender_link() {
    let stout = LinearTaper {
        length: L,
        base_width: 0.75,
        tip_width: 0.25,
        height: 1.0,
        youngs_modulus: 1e7,
        density: 9.55e-2,
    };
    let k = (L / 1500.0) / 0.75;
    let slender = LinearTaper {
        base_width: 0.75 * k,
        tip_width: 0.25 * k,
        ..stout
    };
    for kind in [RootKind::Poles, RootKind::Zeros] {
        let bs = stout
            .beam(200, Discretization::HalfEnd, Boundary::PinnedFree)
            .unwrap();
        let bl = slender
            .beam(200, Discretization::HalfEnd, Boundary::PinnedFree)
            .unwrap();
        let a = bs.roots(kind, 1.0, 20_000.0).unwrap();
        let b = bl.roots(kind, k, 20_000.0 * k).unwrap();
        assert!(a.count >= 20, "{kind}: only {}", a.count);
        assert_eq!(a.count, b.count, "{kind}");
        for (x, y) in a.roots.iter().zip(&b.roots) {
            assert!((x * k - y).abs() < 1e-11 * y, "{kind}: {x} vs {y}");
        }
    }
}

/// Mode 20 of a uniform pinned-free beam against w ∝ sin βx + (sin βL/sinh βL) sinh βx
/// and its derivatives (moment EI w'', shear (EI w'')'), at element ends and 9 interior
/// points per element, normalized max |w| = 1 with w(L) > 0: 1e-8 of each field's maximum
/// (the marching is stable; the frequency itself is good to ~1e-13).
#[test]
fn mode_shape_of_the_20th_pole() {
    let b = Beam::uniform(L, MU, EI, 4, Boundary::PinnedFree).unwrap();
    let p = b.poles(1.0, 1e5).unwrap();
    assert!(p.count >= 20);
    let omega = p.roots[19];
    let beta = (omega * omega * MU / EI).powf(0.25);
    let shape = b.mode_shape(omega, 9).unwrap();
    assert_eq!(shape.points.len(), 1 + 4 * 10);
    // r = sin βL / sinh βL; sinh βx · r evaluated as sin βL · e^{β(x−L)}(1−e^{−2βx})/(1−e^{−2βL}).
    let bl = beta * L;
    let hyper = |x: f64, even: bool| {
        let e = (beta * (x - L)).exp();
        let (p, m) = ((-2.0 * beta * x).exp(), (-2.0 * bl).exp());
        let s = if even {
            (1.0 + p) / (1.0 - m)
        } else {
            (1.0 - p) / (1.0 - m)
        };
        bl.sin() * e * s
    };
    let exact = |x: f64| {
        let (s, c) = (beta * x).sin_cos();
        [
            s + hyper(x, false),
            beta * (c + hyper(x, true)),
            EI * beta * beta * (-s + hyper(x, false)),
            EI * beta.powi(3) * (-c + hyper(x, true)),
        ]
    };
    let ex: Vec<[f64; 4]> = shape.points.iter().map(|q| exact(q.x)).collect();
    let wmax = ex.iter().fold(0.0f64, |m, e| m.max(e[0].abs()));
    let sign = if ex[ex.len() - 1][0] > 0.0 { 1.0 } else { -1.0 };
    for field in 0..4 {
        let fmax = ex.iter().fold(0.0f64, |m, e| m.max(e[field].abs())) / wmax;
        for (q, e) in shape.points.iter().zip(&ex) {
            let got = [q.displacement, q.slope, q.moment, q.shear][field];
            let want = sign * e[field] / wmax;
            assert!(
                (got - want).abs() < 1e-8 * fmax,
                "field {field} x = {}: {got} vs {want}",
                q.x
            );
        }
    }
    let tip = shape.points[shape.points.len() - 1];
    assert!(tip.displacement > 0.0 && tip.moment.abs() < 1e-8 * EI * beta * beta);
}

/// Assumed modes (hub + N clamped-free modes, Rosenbrock pencil) against the transfer
/// matrix: the first zero's error falls monotonically with N and is below 1e-5 at N = 8;
/// the second is below 2e-3 at N = 10. The N = 8 model's poles bound the exact ones from
/// above (Rayleigh-Ritz); its first pole is within 1e-6 (bare link) or 2e-4 (hub and tip
/// mass, which the clamped-free modes do not fit as well).
#[test]
fn assumed_modes_zeros_converge() {
    for (hub, tip, tol) in [(0.0, 0.0, 1e-6), (5.0, 0.5, 2e-4)] {
        let model = AssumedModes {
            length: L,
            mass_per_length: MU,
            ei: EI,
            hub_inertia: hub,
            tip_mass: tip,
            tip_inertia: 0.0,
            modes: 1,
        };
        let table = zero_convergence(&model, 10, 3).unwrap();
        assert_eq!(table.reference.len(), 3);
        let e1: Vec<f64> = table.rows.iter().map(|r| r.relative_errors[0]).collect();
        assert!(e1.windows(2).all(|w| w[1] < w[0]), "{e1:?}");
        assert!(e1[7] < 1e-5, "{e1:?}");
        assert!(table.rows[9].relative_errors[1] < 2e-3);
        let m8 = AssumedModes { modes: 8, ..model };
        let am = m8.natural_frequencies().unwrap();
        let tmm = m8.beam().unwrap().poles(1.0, 300.0).unwrap().roots;
        for (a, t) in am.iter().zip(&tmm) {
            assert!(*a >= t * (1.0 - 1e-12), "{a} < {t}");
        }
        assert!(
            (am[0] - tmm[0]).abs() < tol * tmm[0],
            "{} vs {}",
            am[0],
            tmm[0]
        );
    }
    let stepped = Beam::new(
        vec![
            Element {
                length: 1.0,
                mass_per_length: 1.0,
                ei: 1.0,
            },
            Element {
                length: 1.0,
                mass_per_length: 2.0,
                ei: 1.0,
            },
        ],
        Boundary::PinnedFree,
    )
    .unwrap();
    assert_eq!(
        AssumedModes::from_beam(&stepped, 4),
        Err(BeamError::NotUniform { index: 1 })
    );
}

/// Bad input is a typed error, not a panic.
#[test]
fn typed_errors() {
    let bad = Element {
        length: 1.0,
        mass_per_length: -1.0,
        ei: 1.0,
    };
    assert!(matches!(
        Beam::new(vec![bad], Boundary::PinnedFree),
        Err(BeamError::InvalidElement {
            index: 0,
            field: "mass_per_length",
            ..
        })
    ));
    assert_eq!(
        Beam::new(vec![], Boundary::FreeFree),
        Err(BeamError::NoElements)
    );
    let b = Beam::uniform(L, MU, EI, 2, Boundary::PinnedFree).unwrap();
    assert!(matches!(
        b.poles(5.0, 1.0),
        Err(BeamError::InvalidRange { .. })
    ));
    assert!(matches!(
        b.zeros(f64::NAN, 1.0),
        Err(BeamError::InvalidRange { .. })
    ));
    assert!(matches!(
        b.clone().with_point_elements(-1.0, 0.0, 0.0),
        Err(BeamError::InvalidPointElement {
            field: "hub_inertia",
            ..
        })
    ));
    assert!(b.mode_shape(-3.0, 0).is_err());
}

/// TAPB3 (the thesis's sample-run input) to the 20th zero and pole, against a 160-digit
/// mpmath evaluation of the thesis's own literal NUM and DEN (eq. 3.16, 3.21) on the same
/// input: that reference needs no care with cancellation, so it is an independent check of
/// the stabilized kernel. 1e-12 relative (we agree to 6e-16). The same 160-digit NUM has
/// exactly 20 sign changes on a 4000-point grid over [1, 6700]: no root is missed or added.
#[test]
fn tapb3_to_the_20th_root_against_high_precision() {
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
    let els = rows.iter().map(|&(l, m, i)| Element {
        length: l,
        mass_per_length: m,
        ei: i * 1e7,
    });
    let beam = Beam::new(els.collect(), Boundary::PinnedFree).unwrap();
    let zeros = [
        13.6439443503057,
        56.6159303015355,
        133.015466831864,
        243.352204044145,
        388.194987495712,
        569.073774402042,
        788.910302182469,
        1027.50195050807,
        1261.0291667153,
        1640.35533560375,
        1972.16936687299,
        2329.90872212107,
        2735.43625497783,
        3178.90927646861,
        3674.69243026414,
        4242.62886772194,
        4793.41687056293,
        5316.53062218433,
        6014.08249319398,
        6635.18794763853,
    ];
    let poles = [
        15.8900460928974,
        46.0341963765112,
        92.9036937564085,
        156.636799128104,
        237.384860663766,
        335.676462250459,
        452.411673319187,
        579.983187177076,
        722.154103238903,
        888.749577947453,
        1074.56667763837,
        1272.3412826311,
        1485.8824215453,
        1716.87042492178,
        1970.75931025296,
        2249.50968829104,
        2523.68545757,
        2828.57754647319,
        3143.18592130957,
        3493.31361438449,
    ];
    let z = beam.zeros(1.0, 6700.0).unwrap();
    let p = beam.poles(1.0, 3650.0).unwrap();
    assert_eq!((z.count, p.count), (20, 20));
    for (got, want) in z.roots.iter().zip(zeros).chain(p.roots.iter().zip(poles)) {
        assert!((got - want).abs() < 1e-12 * want, "{got} vs {want}");
    }
}

/// The plain overall transfer matrix (thesis eq. 3.15) has det T = 1, and the thesis's own
/// literal NUM (eq. 3.16) and frequency determinant (eq. 3.21) built from it change sign at
/// our first zero and first pole (the literal formulas are still accurate this low).
#[test]
fn literal_thesis_formulas_bracket_our_first_roots() {
    let beam = Beam::uniform(L, MU, EI, 3, Boundary::PinnedFree)
        .unwrap()
        .with_point_elements(2.0, 0.0, 0.0)
        .unwrap();
    let z1 = beam.zeros(1.0, 30.0).unwrap().roots[0];
    let p1 = beam.poles(1.0, 30.0).unwrap().roots[0];
    let num = |s: f64| {
        let t = beam.transfer_matrix(-s * s);
        let b = |i: usize, j: usize| t[i - 1][j - 1];
        b(1, 2) * b(4, 4) * b(3, 3) - b(1, 2) * b(3, 4) * b(4, 3) + b(1, 3) * b(3, 4) * b(4, 2)
            - b(1, 3) * b(4, 4) * b(3, 2)
            + b(1, 4) * b(4, 3) * b(3, 2)
            - b(1, 4) * b(3, 3) * b(4, 2)
    };
    let den = |w: f64| {
        let t = beam.transfer_matrix(w * w);
        t[2][1] * t[3][3] - t[2][3] * t[3][1]
    };
    assert!(num(z1 * (1.0 - 1e-6)) * num(z1 * (1.0 + 1e-6)) < 0.0);
    assert!(den(p1 * (1.0 - 1e-6)) * den(p1 * (1.0 + 1e-6)) < 0.0);
    let t = beam.transfer_matrix(400.0);
    let m = nalgebra::Matrix4::from_fn(|i, j| t[i][j]);
    assert!(
        (m.determinant() - 1.0).abs() < 1e-6,
        "det = {}",
        m.determinant()
    );
}
