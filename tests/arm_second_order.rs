//! The two-link arm's energies to second order in the deflections (issue 12, errata §6),
//! checked against an independent model written from the kinematics with foreshortening
//! (tests/kinematics: positions of every material point to all orders, complex-step
//! velocities, Gauss-Legendre quadrature). Arms are built from scenario text, with joint
//! mass, motor inertia, a payload (mass, inertia, length) and gravity, links without a
//! cross-section (so no section rotary inertia on either side).
//!
//! - `potential = "consistent"`: the gravity potential of these kinematics is exactly
//!   quadratic in the modal coordinates along each link (−½∫₀ˢ u'²) and the payload's
//!   centre of mass enters through cos/sin of ψ + u2'(l2), so V_model − V_model(0) must equal
//!   V_quad − V_quad(0) to round-off for any deflection size.
//! - `potential = "thesis"` (eq. 2.14): the rigid double pendulum's gravity on θ1, ψ plus the
//!   elastic energy, exactly.
//! - `kinetic_energy = "full"` is the exact kinetic energy of the foreshortened kinematics
//!   (main 9e7a079; the issue asks for second order, T_model − T_quad = O(ε³) with q → εq,
//!   q̇ → εq̇ and joint rates O(1): exactness is stronger), so T_model = T_quad to round-off
//!   at any deflection size, and so are the velocity terms h of the equations of motion;
//!   `"no-foreshortening"` misses the −½ψ̇²∫μ s∫u'²-type terms and is off at O(ε²) (h: O(ε²)
//!   in the joint rows, O(ε) in the modal rows), asserted from the ratio of the errors at ε
//!   and ε/2 (4, and 2 for the modal rows of h).

mod kinematics;

use flexarm::model::arm::twolink::TwoLink;
use flexarm::scenario::Scenario;
use kinematics::{Arm, Lcg, list};
use std::f64::consts::PI;

// ---------------------------------------------------------------------------------------
// Arms
// ---------------------------------------------------------------------------------------

/// The physical numbers of one test arm (SI units in the file).
#[derive(Debug, Clone, Copy)]
struct Spec {
    name: &'static str,
    length: [f64; 2],
    ei: [f64; 2],
    mu: [f64; 2],
    modes: usize,
    joint_mass: f64,
    motor_inertia: f64,
    gravity: f64,
    payload: [f64; 3],
}

/// Three arms: Example 3's uniform links with lumped masses; an unequal pair at 4 modes;
/// a heavier SI arm at 8 modes per link (the most the model allows).
const ARMS: [Spec; 3] = [
    Spec {
        name: "uniform-2",
        length: [0.5, 0.5],
        ei: [1.0, 1.0],
        mu: [1.0, 1.0],
        modes: 2,
        joint_mass: 0.2,
        motor_inertia: 0.01,
        gravity: 9.81,
        payload: [0.3, 0.02, 0.12],
    },
    Spec {
        name: "unequal-4",
        length: [0.6, 0.35],
        ei: [2.0, 0.7],
        mu: [1.4, 0.8],
        modes: 4,
        joint_mass: 0.15,
        motor_inertia: 0.0,
        gravity: 3.0,
        payload: [0.5, 0.004, 0.2],
    },
    Spec {
        name: "si-8",
        length: [1.0, 0.8],
        ei: [250.0, 120.0],
        mu: [2.2, 1.5],
        modes: 8,
        joint_mass: 0.8,
        motor_inertia: 0.05,
        gravity: 9.81,
        payload: [1.2, 0.01, 0.1],
    },
];

/// The scenario text of an arm with the given `[arm.formulation]` lines (exact mode roots
/// always: the independent model uses the exact clamped-free modes, ∫φ² = l).
fn scenario_text(s: &Spec, formulation: &str) -> String {
    let link = |k: usize| {
        format!(
            "[[arm.links]]\nlength = {}\nei = {}\nmass_per_length = {}\n",
            s.length[k], s.ei[k], s.mu[k]
        )
    };
    format!(
        "name = \"{name}\"\nunits = \"si\"\n\n[arm]\nmodes_per_link = {n}\njoint_mass = {mj}\n\
         motor_inertia = {jm}\ngravity = {g}\ntheta1 = 0.0\ntheta2 = 0.0\n\n\
         [arm.formulation]\n{formulation}\nmode_roots = \"exact\"\n\n\
         [arm.payload]\nmass = {mp}\ninertia = {jp}\nlength = {lp}\n\n{l1}\n{l2}",
        name = s.name,
        n = s.modes,
        mj = s.joint_mass,
        jm = s.motor_inertia,
        g = s.gravity,
        mp = s.payload[0],
        jp = s.payload[1],
        lp = s.payload[2],
        l1 = link(0),
        l2 = link(1),
    )
}

/// The crate's arm from the scenario text, and the independent model of the same numbers.
fn build(s: &Spec, formulation: &str) -> (TwoLink, Arm) {
    let text = scenario_text(s, formulation);
    let sc = Scenario::from_toml_str(&text, s.name).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let p = sc.arm_params().unwrap();
    assert_eq!(p.modes_per_link, s.modes);
    for l in &p.links {
        assert_eq!(l.section_radius2, 0.0, "no cross-section: no rotary term");
    }
    let link = |k: usize| kinematics::Link::new(s.length[k], s.ei[k], s.mu[k], s.modes);
    let arm = Arm {
        links: [link(0), link(1)],
        n: s.modes,
        joint_mass: s.joint_mass,
        motor_inertia: s.motor_inertia,
        gravity: s.gravity,
        payload_mass: s.payload[0],
        payload_inertia: s.payload[1],
        payload_length: s.payload[2],
        foreshortening: true,
    };
    (TwoLink::new(p), arm)
}

/// A random modal direction: q_ki = l_k r / i, r uniform in [-1, 1), scaled so that the
/// largest slope |u'| on either link is 1 (so that ε below is the size of the slopes, the
/// small parameter of the expansion, whatever the number of modes).
fn modal_direction(s: &Spec, arm: &Arm, rng: &mut Lcg) -> Vec<f64> {
    let mut q = Vec::with_capacity(2 * s.modes);
    for k in 0..2 {
        for i in 1..=s.modes {
            q.push(s.length[k] * rng.next() / i as f64);
        }
    }
    let n = s.modes;
    let slope = arm.links[0]
        .max_slope(&q[..n])
        .max(arm.links[1].max_slope(&q[n..]));
    q.iter().map(|v| v / slope).collect()
}

fn xi_of(theta: [f64; 2], q: &[f64], scale: f64) -> Vec<f64> {
    let mut xi = theta.to_vec();
    xi.extend(q.iter().map(|v| v * scale));
    xi
}

const CONSISTENT_V: &str = "preset = \"consistent\"\npotential = \"consistent\"";
const THESIS_V: &str = "preset = \"consistent\"\npotential = \"thesis\"";
const FULL_T: &str = "preset = \"consistent\"\nkinetic_energy = \"full\"";
const NO_FS_T: &str = "preset = \"consistent\"\nkinetic_energy = \"no-foreshortening\"";

// ---------------------------------------------------------------------------------------
// 0. The independent model itself
// ---------------------------------------------------------------------------------------

/// The quadrature side against closed forms: the modes are orthonormal (∫φ_iφ_j = l δ_ij,
/// the normalization the model's modal mass m δ_ij assumes) to 1e-12; at q = 0 the kinetic
/// energy is the rigid double pendulum's (uniform rods, point masses, payload body) and the
/// gravity potential is −g[(m1/2 + mj + m2 + mp) l1 cos θ1 + (m2/2 + mp) l2 cos ψ +
/// mp (lp/2) cos ψ], both to 1e-12 relative (quadrature of polynomials: exact to round-off).
#[test]
fn independent_model_rigid_limit_and_modes() {
    let mut rng = Lcg(0x0e2e_4317);
    for s in &ARMS {
        let (_, arm) = build(s, "preset = \"consistent\"");
        for (k, link) in arm.links.iter().enumerate() {
            for i in 0..s.modes {
                for j in 0..s.modes {
                    let want = if i == j { s.length[k] } else { 0.0 };
                    let got = link.mode_overlap(i, j);
                    assert!(
                        (got - want).abs() < 1e-12 * s.length[k],
                        "{} link {k}: ∫φ{i}φ{j} = {got}",
                        s.name
                    );
                }
            }
        }
        let [l1, l2] = s.length;
        let (m1, m2) = (s.mu[0] * l1, s.mu[1] * l2);
        let (mj, [mp, jp, lp]) = (s.joint_mass, s.payload);
        let d = lp / 2.0;
        for _ in 0..5 {
            let th = [PI * rng.next(), PI * rng.next()];
            let w = [2.0 * rng.next(), 2.0 * rng.next()];
            let xi = xi_of(th, &vec![0.0; 2 * s.modes], 0.0);
            let mut rate = w.to_vec();
            rate.extend(vec![0.0; 2 * s.modes]);
            let (w1, wp) = (w[0], w[0] + w[1]);
            let c2 = th[1].cos();
            // Link 1 about the shoulder; the elbow moves at l1 w1; link 2's points at
            // E + ρ e(ψ): |v|² = l1²w1² + ρ²wp² + 2 l1 ρ w1 wp cos θ2.
            let mom = |a: f64, b: f64| (b.powi(2) - a.powi(2)) / 2.0; // ∫ρ from a to b
            let sq = |a: f64, b: f64| (b.powi(3) - a.powi(3)) / 3.0; // ∫ρ² from a to b
            let t_link2 = 0.5
                * s.mu[1]
                * (l1 * l1 * w1 * w1 * l2
                    + sq(0.0, l2) * wp * wp
                    + 2.0 * l1 * w1 * wp * c2 * mom(0.0, l2));
            let rp = l2 + d;
            let t_pay =
                0.5 * mp * (l1 * l1 * w1 * w1 + rp * rp * wp * wp + 2.0 * l1 * rp * w1 * wp * c2)
                    + 0.5 * jp * wp * wp;
            let t_want = 0.5 * (m1 * l1 * l1 / 3.0 + s.motor_inertia + mj * l1 * l1) * w1 * w1
                + t_link2
                + t_pay;
            let t_got = arm.kinetic(&xi, &rate);
            assert!(
                (t_got - t_want).abs() < 1e-12 * t_want,
                "{}: T {t_got} vs {t_want}",
                s.name
            );
            let psi = th[0] + th[1];
            let v_want = -s.gravity
                * ((m1 / 2.0 + mj + m2 + mp) * l1 * th[0].cos()
                    + (m2 / 2.0 + mp) * l2 * psi.cos()
                    + mp * d * psi.cos());
            let v_got = arm.potential(&xi);
            let scale = s.gravity * arm.total_mass() * (l1 + l2 + d);
            assert!(
                (v_got - v_want).abs() < 1e-12 * scale,
                "{}: V {v_got} vs {v_want}",
                s.name
            );
        }
    }
}

// ---------------------------------------------------------------------------------------
// 1. Potential energy
// ---------------------------------------------------------------------------------------

/// `potential = "consistent"`: V_model(ξ) − V_model(0) = V_quad(ξ) − V_quad(0) at random
/// angles (hanging, horizontal, upright and in between) and deflections whose largest slope
/// is 1e-3 to 1 rad (large: the identity is exact, not asymptotic). Tolerance 1e-11 of the scale
/// g M (l1 + l2) + ½∫EIu''²: both sides sum ~10³ terms of that size each in double
/// precision (~1e-14 of it), so the agreement is round-off; any missing second-order term
/// would show at ~amp² (1e-6 at the smallest amplitude).
#[test]
fn consistent_potential_is_exact_for_any_deflection() {
    let mut rng = Lcg(0x9e37_79b9);
    let mut worst: f64 = 0.0;
    for s in &ARMS {
        let (model, quad) = build(s, CONSISTENT_V);
        let zero = vec![0.0; model.dof()];
        let (vm0, vq0) = (model.potential_energy(&zero), quad.potential(&zero));
        let angles = [
            [0.0, 0.0],
            [PI / 2.0, 0.0],
            [PI, 0.0],
            [PI, PI],
            [PI * rng.next(), PI * rng.next()],
            [PI * rng.next(), PI * rng.next()],
        ];
        for th in angles {
            for amp in [1e-3, 1e-2, 0.1, 0.5, 1.0] {
                let q = modal_direction(s, &quad, &mut rng);
                let xi = xi_of(th, &q, amp);
                let dm = model.potential_energy(&xi) - vm0;
                let dq = quad.potential(&xi) - vq0;
                let scale =
                    s.gravity * quad.total_mass() * (s.length[0] + s.length[1]) + quad.elastic(&xi);
                let err = (dm - dq).abs() / scale;
                assert!(
                    err < 1e-11,
                    "{} θ = {th:?} amp {amp}: model {dm} vs quadrature {dq} (rel {err:.2e})",
                    s.name
                );
                worst = worst.max(err);
            }
        }
    }
    eprintln!("consistent potential: worst |ΔV_model − ΔV_quad| / scale = {worst:.2e}");
}

/// `potential = "thesis"` (eq. 2.14): V_model(ξ) − V_model(0) = g[(m1/2 + mj + m2 + mp) l1
/// (1 − cos θ1) + (m2/2 + mp) l2 (1 − cos ψ)] + ½Σ∫EI u''² exactly (no deflection
/// dependence in the gravity part; the payload at l2 as eq. 2.14 has it, whatever l_p), the
/// elastic energy by quadrature here. Same deflections, tolerance and argument as above.
#[test]
fn thesis_potential_is_rigid_pendulum_plus_elastic() {
    let mut rng = Lcg(0x51ed_2701);
    let mut worst: f64 = 0.0;
    for s in &ARMS {
        let (model, quad) = build(s, THESIS_V);
        let zero = vec![0.0; model.dof()];
        let vm0 = model.potential_energy(&zero);
        let [l1, l2] = s.length;
        let (m1, m2) = (s.mu[0] * l1, s.mu[1] * l2);
        let (mj, mp) = (s.joint_mass, s.payload[0]);
        for _ in 0..6 {
            let th = [PI * rng.next(), PI * rng.next()];
            for amp in [0.0, 1e-3, 1e-2, 0.1, 0.5, 1.0] {
                let q = modal_direction(s, &quad, &mut rng);
                let xi = xi_of(th, &q, amp);
                let psi = th[0] + th[1];
                let want = s.gravity
                    * ((m1 / 2.0 + mj + m2 + mp) * l1 * (1.0 - th[0].cos())
                        + (m2 / 2.0 + mp) * l2 * (1.0 - psi.cos()))
                    + quad.elastic(&xi);
                let got = model.potential_energy(&xi) - vm0;
                let scale = s.gravity * quad.total_mass() * (l1 + l2) + quad.elastic(&xi);
                let err = (got - want).abs() / scale;
                assert!(
                    err < 1e-11,
                    "{} θ = {th:?} amp {amp}: model {got} vs eq. 2.14 {want} (rel {err:.2e})",
                    s.name
                );
                worst = worst.max(err);
            }
        }
    }
    eprintln!("thesis potential: worst relative difference {worst:.2e}");
}

// ---------------------------------------------------------------------------------------
// 2. Kinetic energy
// ---------------------------------------------------------------------------------------

/// The kinetic-energy error T_model − T_quad at deflection scale ε for one operating point.
struct Point {
    theta: [f64; 2],
    rate: [f64; 2],
    q: Vec<f64>,
    q_dot: Vec<f64>,
}

impl Point {
    fn random(s: &Spec, arm: &Arm, rng: &mut Lcg) -> Point {
        Point {
            theta: [PI * rng.next(), PI * rng.next()],
            rate: [2.0 * rng.next(), 2.0 * rng.next()],
            q: modal_direction(s, arm, rng),
            q_dot: modal_direction(s, arm, rng),
        }
    }

    /// (T_model − T_quad, T_quad) at ε.
    fn error(&self, model: &TwoLink, quad: &Arm, eps: f64) -> (f64, f64) {
        let xi = xi_of(self.theta, &self.q, eps);
        let mut rate = self.rate.to_vec();
        rate.extend(self.q_dot.iter().map(|v| v * eps));
        let tq = quad.kinetic(&xi, &rate);
        (model.kinetic_energy(&xi, &rate) - tq, tq)
    }
}

/// The errors at ε0, ε0/2, ε0/4, ε0/8 and their successive ratios.
fn error_ratios(model: &TwoLink, quad: &Arm, p: &Point, eps0: f64) -> (Vec<f64>, Vec<f64>) {
    let errs: Vec<f64> = (0..4)
        .map(|j| p.error(model, quad, eps0 / f64::powi(2.0, j)).0)
        .collect();
    let ratios = errs.windows(2).map(|w| w[0] / w[1]).collect();
    (errs, ratios)
}

/// `kinetic_energy = "full"` is the kinetic energy of the foreshortened kinematics, exactly:
/// T_model = T_quad to 1e-11 of T (sums of ~10³ terms of size ≤ T: round-off is ~1e-15) at
/// six random points per arm (joint rates up to 2 per time unit) and deflections whose
/// largest slope ε (and slope rate per time unit) is 1e-3 to 1 rad. This is stronger than
/// the second-order accuracy the issue asks for (an O(ε³) error would show as 1e-9 T at
/// ε = 1e-3 and as O(T) at ε = 1).
/// `"no-foreshortening"` at the same points is second order: at ε = 2e-3, 1e-3, 5e-4, 2.5e-4
/// the error ratio between ε and ε/2 lies in [3.5, 4.6] (4 (1 + O(ε))), and at ε = 1e-3 its
/// error is above 1e-9 of T, 100 times the tolerance of the full one, so the test tells the
/// two apart.
#[test]
fn full_kinetic_energy_is_exact_no_foreshortening_second_order() {
    let mut rng = Lcg(0x7a5e_0003);
    let mut worst: f64 = 0.0;
    for s in &ARMS {
        let (full, quad) = build(s, FULL_T);
        let (nofs, _) = build(s, NO_FS_T);
        for k in 0..6 {
            let p = Point::random(s, &quad, &mut rng);
            for eps in [1e-3, 1e-2, 0.1, 0.5, 1.0] {
                let (e, t) = p.error(&full, &quad, eps);
                assert!(
                    (e / t).abs() < 1e-11,
                    "{} point {k} ε = {eps}: full T off by {e:.3e} of T = {t}",
                    s.name
                );
                worst = worst.max((e / t).abs());
            }
            let (en, rn) = error_ratios(&nofs, &quad, &p, 2e-3);
            let (n3, t3) = p.error(&nofs, &quad, 1e-3);
            eprintln!(
                "{} point {k}: no-foreshortening errors {} ratios {}; at ε = 1e-3: {:.2e} of \
                 T = {t3:.3e}",
                s.name,
                list(&en, true),
                list(&rn, false),
                n3 / t3,
            );
            for r in &rn {
                assert!(
                    (3.5..=4.6).contains(r),
                    "{} point {k}: no-foreshortening T error ratios {rn:?} (errors {en:?})",
                    s.name
                );
            }
            assert!(
                (n3 / t3).abs() > 1e-9,
                "{} point {k}: no-foreshortening error at ε = 1e-3 only {n3:.3e}",
                s.name
            );
        }
    }
    eprintln!("full kinetic energy vs foreshortened kinematics: worst relative {worst:.2e}");
}

/// `kinetic_energy = "no-foreshortening"` is the exact kinetic energy of the kinematics
/// without foreshortening (x = s): against the quadrature of those kinematics it agrees to
/// round-off (1e-11 of T: sums of ~10³ terms of size ≤ T) at every deflection size (largest
/// slope 1e-3 to 1 rad), so its O(ε²) error above is the foreshortening and nothing else.
#[test]
fn no_foreshortening_is_exact_for_unshortened_kinematics() {
    let mut rng = Lcg(0x0f5e_7777);
    let mut worst: f64 = 0.0;
    for s in &ARMS {
        let (nofs, mut quad) = build(s, NO_FS_T);
        quad.foreshortening = false;
        for _ in 0..3 {
            let p = Point::random(s, &quad, &mut rng);
            for amp in [1e-3, 1e-2, 0.1, 0.5, 1.0] {
                let (err, t) = p.error(&nofs, &quad, amp);
                assert!(
                    (err / t).abs() < 1e-11,
                    "{} amp {amp}: error {err:.3e} of T = {t}",
                    s.name
                );
                worst = worst.max((err / t).abs());
            }
        }
    }
    eprintln!("no-foreshortening vs unshortened kinematics: worst relative {worst:.2e}");
}

// ---------------------------------------------------------------------------------------
// 3. The linearization's stiffness
// ---------------------------------------------------------------------------------------

/// The stiffness of every linearization, K = elastic + gravity Hessian (what `linearize`
/// uses), against the Hessian of the independent potential (complex-step gradient, 4th-order
/// central difference of it with steps that turn every angle by ≤ 1e-3 rad: ~1e-13 of the
/// largest entry), at q = 0 (hanging, horizontal,
/// upright, random) and at deflected states (slopes 0.1 rad, where the Hessian depends on q):
/// - `potential = "consistent"`: equal to 1e-10 of the largest entry (the potential is exact,
///   so its Hessian is, at any state);
/// - `potential = "thesis"`: the rigid double pendulum's gravity stiffness g[[a c1 + b cψ,
///   b cψ], [b cψ, b cψ]] (a = (m1/2 + mj + m2 + mp) l1, b = (m2/2 + mp) l2) on θ1, θ2, zero
///   between the angles and the modes, and EI ∫φ_i''φ_j'' (quadrature here) in the modal
///   block, to 1e-10 of the largest entry (eq. 2.14 written out, not differentiated).
#[test]
fn linearization_stiffness_is_hessian_of_potential() {
    let mut rng = Lcg(0x4e55_1a11);
    let (mut worst_c, mut worst_t): (f64, f64) = (0.0, 0.0);
    let max_abs = |m: &nalgebra::DMatrix<f64>| m.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for s in &ARMS {
        let (consistent, quad) = build(s, CONSISTENT_V);
        let (thesis, _) = build(s, THESIS_V);
        let n = s.modes;
        let [l1, l2] = s.length;
        let (m1, m2) = (s.mu[0] * l1, s.mu[1] * l2);
        let a = (m1 / 2.0 + s.joint_mass + m2 + s.payload[0]) * l1;
        let b = (m2 / 2.0 + s.payload[0]) * l2;
        let angles = [
            [0.0, 0.0],
            [PI / 2.0, 0.0],
            [PI, 0.0],
            [PI * rng.next(), PI * rng.next()],
        ];
        for th in angles {
            for amp in [0.0, 0.1] {
                let q = modal_direction(s, &quad, &mut rng);
                let xi = xi_of(th, &q, amp);
                let want = quad.potential_hessian(&xi);
                let got = consistent.stiffness() + consistent.gravity_hessian(&xi);
                let err = max_abs(&(&got - &want)) / max_abs(&want);
                assert!(
                    err < 1e-10,
                    "{} θ = {th:?} amp {amp}: consistent K off by {err:.2e}\n{got}\n{want}",
                    s.name
                );
                worst_c = worst_c.max(err);
                // Thesis: eq. 2.14's Hessian, typed out.
                let (c1, cp) = (th[0].cos(), (th[0] + th[1]).cos());
                let mut k = nalgebra::DMatrix::zeros(2 * n + 2, 2 * n + 2);
                k[(0, 0)] = s.gravity * (a * c1 + b * cp);
                for (i, j) in [(0, 1), (1, 0), (1, 1)] {
                    k[(i, j)] = s.gravity * b * cp;
                }
                for link in 0..2 {
                    for i in 0..n {
                        for j in 0..n {
                            k[(2 + link * n + i, 2 + link * n + j)] =
                                quad.links[link].elastic_matrix(i, j);
                        }
                    }
                }
                let got = thesis.stiffness() + thesis.gravity_hessian(&xi);
                let err = max_abs(&(&got - &k)) / max_abs(&k);
                assert!(
                    err < 1e-10,
                    "{} θ = {th:?} amp {amp}: thesis K off by {err:.2e}\n{got}\n{k}",
                    s.name
                );
                worst_t = worst_t.max(err);
            }
        }
    }
    eprintln!(
        "linearization stiffness: consistent vs Hessian of V_quad {worst_c:.2e}, thesis vs \
         eq. 2.14 {worst_t:.2e}"
    );
}

// ---------------------------------------------------------------------------------------
// 4. The velocity terms of the equations of motion
// ---------------------------------------------------------------------------------------

/// `sim::eom::Eom::velocity_terms` (h = Ṁξ̇ − ∂T/∂ξ) against Lagrange's equations applied
/// to the quadrature's T (finite differences of the independent kinetic energy, accurate to
/// ~1e-12 of T per unit rate, [`kinematics::Arm::velocity_terms`]), three random points per
/// arm. `full`: T is exact, so h must be too: max |h_model − h_quad| < 1e-9 (T + max|h_quad|)
/// at largest slopes ε = 1e-3 to 0.5 rad. `no-foreshortening`: its T error E = O(ε²) makes
/// h_model − h_quad = d/dt ∂E/∂ξ̇ − ∂E/∂ξ O(ε²) in the joint rows and O(ε) in the modal rows;
/// at ε = 1.6e-2 .. 2e-3 (larger than for T so that the differences' round-off stays far
/// below the errors) the error ratios between ε and ε/2 must lie in [3.5, 4.6] (joint rows)
/// and [1.7, 2.3] (modal rows).
#[test]
fn velocity_terms_follow_from_the_kinetic_energy() {
    use flexarm::sim::eom::Eom;
    let mut rng = Lcg(0x5e1f_0c17);
    let mut worst: f64 = 0.0;
    for s in &ARMS {
        let (full, quad) = build(s, FULL_T);
        let (nofs, _) = build(s, NO_FS_T);
        let (full, nofs) = (Eom::new(full), Eom::new(nofs));
        for k in 0..3 {
            let p = Point::random(s, &quad, &mut rng);
            let state = |eps: f64| {
                let xi = xi_of(p.theta, &p.q, eps);
                let mut rate = p.rate.to_vec();
                rate.extend(p.q_dot.iter().map(|v| v * eps));
                (xi, rate)
            };
            // [joint-row, modal-row] max error of h against the quadrature's.
            let rows = |h: &[f64], want: &[f64]| {
                let d: Vec<f64> = h.iter().zip(want).map(|(a, b)| (a - b).abs()).collect();
                [
                    d[..2].iter().fold(0.0f64, |a, b| a.max(*b)),
                    d[2..].iter().fold(0.0f64, |a, b| a.max(*b)),
                ]
            };
            for eps in [1e-3, 1e-2, 0.1, 0.5] {
                let (xi, rate) = state(eps);
                let want = quad.velocity_terms(&xi, &rate);
                let got = full.velocity_terms(&xi, &rate);
                let scale =
                    quad.kinetic(&xi, &rate) + want.iter().fold(0.0f64, |a, b| a.max(b.abs()));
                let [ej, em] = rows(got.as_slice(), &want);
                let err = ej.max(em) / scale;
                assert!(
                    err < 1e-9,
                    "{} point {k} ε = {eps}: full h off by {err:.3e}\n{got}\n{want:?}",
                    s.name
                );
                worst = worst.max(err);
            }
            let errs: Vec<[f64; 2]> = (0..4)
                .map(|j| {
                    let (xi, rate) = state(1.6e-2 / f64::powi(2.0, j));
                    let want = quad.velocity_terms(&xi, &rate);
                    rows(nofs.velocity_terms(&xi, &rate).as_slice(), &want)
                })
                .collect();
            let ratio =
                |c: usize| -> Vec<f64> { errs.windows(2).map(|w| w[0][c] / w[1][c]).collect() };
            let (nj, nm) = (ratio(0), ratio(1));
            eprintln!(
                "{} point {k}: no-foreshortening h error ratios joint {} modal {}; at ε = \
                 2e-3: {:.2e} / {:.2e} (joint / modal rows)",
                s.name,
                list(&nj, false),
                list(&nm, false),
                errs[3][0],
                errs[3][1],
            );
            let check = |r: &[f64], lo: f64, hi: f64, what: &str| {
                for x in r {
                    assert!(
                        (lo..=hi).contains(x),
                        "{} point {k}: {what} ratios {r:?}\n{errs:?}",
                        s.name
                    );
                }
            };
            check(&nj, 3.5, 4.6, "no-foreshortening joint-row");
            check(&nm, 1.7, 2.3, "no-foreshortening modal-row");
        }
    }
    eprintln!("full h vs Lagrange on the foreshortened kinematics: worst relative {worst:.2e}");
}
