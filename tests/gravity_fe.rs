//! Gravity to second order (issue 12) against an independent finite-element chain
//! (tests/fe_chain: Hermite beam elements, consistent mass, geometric stiffness from the exact
//! tension of the hanging weight, pinned joints). First the FE model's own checks — mesh
//! convergence, the hanging string (EI → 0, Bessel J0), Greenhill's column and the g = 0
//! clamped-free / pinned-free beams — then flexarm's hanging arms against it, and the 1974
//! preset against the rigid double pendulum's gravity stiffness placed on θ1, θ2.
//! `cargo test --test gravity_fe -- --nocapture` prints the tables quoted here.

mod fe_chain;

use fe_chain::{Chain, Link};
use flexarm::model::arm::twolink::TwoLink;
use flexarm::scenario::Scenario;
use nalgebra::{Cholesky, SymmetricEigen};

/// Example 3's link (Maizza-Neto 1974, Table 4.3) made thin: l = 0.5, EI = μ = 1.
const EX3: Link = Link {
    length: 0.5,
    ei: 1.0,
    mu: 1.0,
};

/// Zeros of Bessel J0 (Abramowitz & Stegun, Table 9.5).
const J0_ZEROS: [f64; 3] = [2.404825557695773, 5.520078110286311, 8.653727912911013];

/// One hanging two-link arm: links, gravity, joint mass m_j, motor inertia J_m, payload mass
/// m_p, its inertia J about its centre of mass and its length l_p (centre of mass l_p/2 beyond
/// the tip).
#[derive(Debug, Clone, Copy)]
struct Arm {
    name: &'static str,
    links: [Link; 2],
    gravity: f64,
    joint_mass: f64,
    motor_inertia: f64,
    payload_mass: f64,
    payload_inertia: f64,
    payload_length: f64,
    /// How many of the lowest frequencies are compared with flexarm.
    compare: usize,
}

impl Arm {
    /// The arm of Example 3 with thin links, nothing at the joints or the tip.
    fn example3(gravity: f64) -> Arm {
        Arm {
            name: "example3 thin",
            links: [EX3, EX3],
            gravity,
            joint_mass: 0.0,
            motor_inertia: 0.0,
            payload_mass: 0.0,
            payload_inertia: 0.0,
            payload_length: 0.0,
            compare: 6,
        }
    }

    /// γ = μ g l³ / EI of each link.
    fn gamma(&self) -> [f64; 2] {
        self.links
            .map(|l| l.mu * self.gravity * l.length.powi(3) / l.ei)
    }

    /// The FE chain of this arm with `elements` per link.
    fn chain(&self, elements: usize) -> Chain {
        let mut c = Chain::new(self.links.to_vec(), elements);
        c.gravity = self.gravity;
        c.joint_mass = self.joint_mass;
        c.motor_inertia = self.motor_inertia;
        c.payload_mass = self.payload_mass;
        c.payload_inertia = self.payload_inertia;
        c.payload_offset = 0.5 * self.payload_length;
        c
    }

    /// The scenario text of this arm (thin links: no diameters), hanging, θ1 = θ2 = 0.
    fn scenario(&self, preset: &str, modes: usize) -> Scenario {
        let link = |l: &Link| {
            format!(
                "[[arm.links]]\nlength = {:?}\nei = {:?}\nmass_per_length = {:?}\n",
                l.length, l.ei, l.mu
            )
        };
        let text = format!(
            "name = \"{}\"\nunits = \"nondimensional\"\n\n[arm]\nmodes_per_link = {modes}\n\
             joint_mass = {:?}\nmotor_inertia = {:?}\ngravity = {:?}\ntheta1 = 0.0\n\
             theta2 = 0.0\n\n[arm.formulation]\npreset = \"{preset}\"\n\n[arm.payload]\n\
             mass = {:?}\ninertia = {:?}\nlength = {:?}\n\n{}\n{}",
            self.name,
            self.joint_mass,
            self.motor_inertia,
            self.gravity,
            self.payload_mass,
            self.payload_inertia,
            self.payload_length,
            link(&self.links[0]),
            link(&self.links[1]),
        );
        Scenario::from_toml_str(&text, self.name).unwrap()
    }

    /// flexarm's open-loop natural frequencies of this arm at θ1 = θ2 = 0.
    fn flexarm(&self, preset: &str, modes: usize) -> Vec<f64> {
        let p = self.scenario(preset, modes).arm_params().unwrap();
        TwoLink::new(p).natural_frequencies(0.0, 0.0).unwrap()
    }
}

/// The hanging arms compared with flexarm: γ up to 5, joint mass, motor inertia, payloads
/// with and without an offset, equal and unequal links. The payloads carry no rotary inertia
/// of their own and a small offset: flexarm's clamped-free modes all have w'' = 0 at the tip,
/// so a tip rotary inertia (J, or m_p d²) is resolved slowly by them (see
/// `tip_rotary_inertia_converges_from_above`); with the offset, four frequencies are compared.
fn arms() -> Vec<Arm> {
    vec![
        // The case.
        Arm::example3(10.0),
        Arm {
            name: "example3 thin, g = 40, joint mass, motor, point payload",
            joint_mass: 0.3,
            motor_inertia: 0.05,
            payload_mass: 0.2,
            ..Arm::example3(40.0)
        },
        Arm {
            name: "unequal links, joint mass, offset payload",
            links: [
                Link {
                    length: 0.6,
                    ei: 2.0,
                    mu: 1.5,
                },
                Link {
                    length: 0.4,
                    ei: 0.5,
                    mu: 0.8,
                },
            ],
            gravity: 25.0,
            joint_mass: 0.2,
            motor_inertia: 0.0,
            payload_mass: 0.3,
            payload_inertia: 0.0,
            payload_length: 0.06,
            compare: 4,
        },
        Arm {
            name: "example3 thin, g = 20, heavy joint, offset payload",
            joint_mass: 0.5,
            motor_inertia: 0.01,
            payload_mass: 0.5,
            payload_length: 0.06,
            compare: 4,
            ..Arm::example3(20.0)
        },
    ]
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

// ---------------------------------------------------------------------------------------
// The FE model's own checks
// ---------------------------------------------------------------------------------------

/// Mesh convergence, Example 3 thin with joint mass, motor inertia and a point payload,
/// hanging at g = 40 (γ = 5). Lowest six frequencies per element count (per link):
///
/// | elements | ω1      | ω2       | ω3       | ω4       | ω5       | ω6        |
/// |---------:|---------|----------|----------|----------|----------|-----------|
/// |        2 | 7.09347 | 12.52414 | 20.27401 | 59.83912 | 86.21345 | 198.61825 |
/// |        4 | 7.09243 | 12.49861 | 20.23573 | 59.68499 | 85.60192 | 180.77902 |
/// |        8 | 7.09235 | 12.49641 | 20.23251 | 59.67230 | 85.55775 | 180.19584 |
/// |       16 | 7.09234 | 12.49626 | 20.23229 | 59.67145 | 85.55483 | 180.15558 |
/// |       32 | 7.09234 | 12.49625 | 20.23228 | 59.67140 | 85.55464 | 180.15301 |
///
/// The Hermite spaces of 2, 4, 8, ... elements are nested and every integral is exact, so the
/// frequencies are Rayleigh-Ritz upper bounds that decrease monotonically (to round-off,
/// ~1e-9 relative here: the pencil's condition grows as ne⁴), and the eigenvalue error of a
/// cubic C¹ element on a fourth-order problem is O(h⁴): the successive differences shrink by
/// 2⁴ = 16 per halving once in the asymptotic range.
#[test]
fn fe_converges_monotonically_as_h4() {
    let arm = arms()[1];
    let counts = [2usize, 4, 8, 16, 32];
    let table: Vec<Vec<f64>> = counts
        .iter()
        .map(|&ne| arm.chain(ne).frequencies()[..6].to_vec())
        .collect();
    for (ne, row) in counts.iter().zip(&table) {
        println!("ne = {ne:3}: {}", fmt(row));
    }
    for (r, pair) in table.windows(2).enumerate() {
        for (i, (new, old)) in pair[1].iter().zip(&pair[0]).enumerate() {
            assert!(
                *new <= old * (1.0 + 1e-9),
                "mode {i}: ne {} gives {new} > {old}",
                counts[r + 1]
            );
        }
    }
    // Richardson: the ratio of the 8→16 and 16→32 differences is 16 (O(h⁴)) within 15 %, for
    // the bending modes (the pendulum modes have converged to round-off by 16 elements).
    let (t8, t16, t32) = (&table[2], &table[3], &table[4]);
    for (i, ((a, b), c)) in t8.iter().zip(t16).zip(t32).enumerate().skip(2) {
        let (d1, d2) = (a - b, b - c);
        let ratio = d1 / d2;
        assert!((13.5..18.5).contains(&ratio), "mode {i}: ratio {ratio}");
        // The Richardson-extrapolated value moves the 32-element one by < 1e-6 relative.
        let extrapolated = c - d2 / 15.0;
        assert!(rel(*c, extrapolated) < 1e-6);
    }
}

fn fmt(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:10.5}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The hanging string: a single link pinned at the top, no tip mass, EI → 0. The string's
/// equation ((T w')' = μ ẅ, T = μ g (L − x)) has w = J0(2ω sqrt((L − x)/g)), and w = 0 at the
/// top gives ω_n = (j0,n / 2) sqrt(g/L). EI > 0 stiffens it: measured, the relative change of
/// ω_n is about c_n ε with ε = EI/(μ g L³), c ≈ 0.88, 80, 7.5e3 (nearly linear in ε from
/// 1e-9 to 1e-5, like the first-order perturbation EI∫w''²/(2ω²∫μw²) of a string mode, which
/// is smooth up to the free end: J0 is a power series in (L − x)). At ε = 1e-8 the bending correction is below 1e-5 for the three modes, and with
/// EI = 0 the 40-element mesh itself is within 1e-8: so 2e-5 is asked, and the quoted
/// 1.2024, 2.7600, 4.3269 to their last digit.
#[test]
fn fe_hanging_string_limit() {
    let (l, mu, g) = (2.0, 0.7, 9.81);
    let string = |ei: f64| {
        let mut c = Chain::new(vec![Link { length: l, ei, mu }], 40);
        c.gravity = g;
        c.frequencies()
    };
    let scale = (g / l).sqrt();
    let eps = 1e-8;
    let w = string(eps * mu * g * l.powi(3));
    let w0 = string(0.0);
    let quoted = [1.2024, 2.7600, 4.3269];
    for n in 0..3 {
        let exact = J0_ZEROS[n] / 2.0 * scale;
        println!(
            "n = {}: FE {:.7} (EI = 0: {:.9}), (j0,n/2) sqrt(g/L) = {:.7}",
            n + 1,
            w[n] / scale,
            w0[n] / scale,
            exact / scale
        );
        assert!(rel(w0[n], exact) < 1e-8, "EI = 0, n = {n}");
        assert!(rel(w[n], exact) < 2e-5, "n = {n}: {} vs {exact}", w[n]);
        assert!(w[n] >= w0[n], "bending stiffens the string");
        assert!((w[n] / scale - quoted[n]).abs() <= 5e-5);
    }
    // The bending correction is about first order in EI: ten times the EI moves the
    // frequencies 9.4-9.9 times as far (slightly sublinear: the bending boundary layer at the
    // pinned top, of width ~ sqrt(ε) L, is not a regular perturbation).
    let w10 = string(10.0 * eps * mu * g * l.powi(3));
    for n in 0..3 {
        let ratio = (w10[n] - w0[n]) / (w[n] - w0[n]);
        assert!((8.5..10.5).contains(&ratio), "n = {n}: ratio {ratio}");
    }
}

/// Greenhill (1881): an upright column clamped at the foot buckles under its own weight at
/// γ = μ g l³/EI = 7.8373 (γ = (3/2 · j_{−1/3,1})², j_{−1/3,1} = 1.86635 the first zero of
/// J_{−1/3}). The lowest ω² of the FE column crosses zero there: bisection on γ to 1e-10,
/// compared to 1e-4 relative; ω² is positive 1 % below and negative 1 % above.
#[test]
fn fe_greenhill_column() {
    let lowest = |gamma: f64| {
        let mut c = Chain::new(
            vec![Link {
                length: 1.0,
                ei: 1.0,
                mu: 1.0,
            }],
            32,
        );
        c.upright = true;
        c.shoulder_locked = true;
        c.gravity = gamma;
        c.squared_frequencies()[0]
    };
    let (mut lo, mut hi) = (5.0, 10.0);
    assert!(lowest(lo) > 0.0 && lowest(hi) < 0.0);
    while hi - lo > 1e-10 {
        let mid = 0.5 * (lo + hi);
        if lowest(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let gamma_c = 0.5 * (lo + hi);
    println!("Greenhill: FE gamma_c = {gamma_c:.7}");
    assert!(rel(gamma_c, 7.8373) < 1e-4, "{gamma_c}");
    assert!(lowest(0.99 * 7.8373) > 0.0);
    assert!(lowest(1.01 * 7.8373) < 0.0);
}

/// g = 0: a clamped-free and a pinned-free uniform beam against the roots of
/// 1 + cos x cosh x = 0 and tan x = tanh x (ω = x² sqrt(EI/(μ L⁴))), 64 elements: the O(h⁴)
/// error is 2e-8..6e-7 for these modes (measured at 16, 32, 64: it falls 16-fold), 1e-6 asked.
#[test]
fn fe_zero_gravity_beams() {
    let clamped = [
        1.8751040687119611,
        4.694091132974175,
        7.854757438237613,
        10.995540734875467,
    ];
    let pinned = [3.9266023120479, 7.0685827500527, 10.210176122813];
    let link = Link {
        length: 1.3,
        ei: 2.0,
        mu: 0.6,
    };
    let scale = (link.ei / (link.mu * link.length.powi(4))).sqrt();
    let mut c = Chain::new(vec![link], 64);
    c.shoulder_locked = true;
    let w = c.frequencies();
    for (i, x) in clamped.iter().enumerate() {
        assert!(rel(w[i], x * x * scale) < 1e-6, "clamped {i}: {}", w[i]);
    }
    c.shoulder_locked = false;
    let w2 = c.squared_frequencies();
    // The rigid rotation: ω² = 0 to round-off, which is relative to the largest eigenvalue.
    assert!(w2[0].abs() < 1e-11 * w2[w2.len() - 1], "the rigid rotation");
    let w = c.frequencies();
    for (i, x) in pinned.iter().enumerate() {
        assert!(
            rel(w[i + 1], x * x * scale) < 1e-6,
            "pinned {i}: {}",
            w[i + 1]
        );
    }
}

/// The FE's tip masses at g = 0: a cantilever with a tip point mass M and rotary inertia J
/// against the roots of its frequency equation. With w = A(cosh βx − cos βx) + B(sinh βx −
/// sin βx) (clamped root), the tip conditions EI w''(l) = J ω² w'(l) and EI w'''(l) =
/// −M ω² w(l) (the boundary terms of the weak form ∫EI w''v'' = ω²(∫μ w v + M w v|l +
/// J w'v'|l)), with ω² = β⁴ EI/μ, x = βl, α = M/(μl), η = J/(μl³), give the 2 x 2
/// determinant below. Roots by a scan in x and bisection to 1e-13; FE with 64 elements, 1e-6.
#[test]
fn fe_cantilever_tip_mass_and_inertia() {
    let link = Link {
        length: 0.8,
        ei: 1.5,
        mu: 0.9,
    };
    let (m_tip, j_tip) = (0.3, 0.02);
    let alpha = m_tip / (link.mu * link.length);
    let eta = j_tip / (link.mu * link.length.powi(3));
    let det = |x: f64| {
        let (ch, co, sh, si) = (x.cosh(), x.cos(), x.sinh(), x.sin());
        let a1 = (ch + co) - eta * x.powi(3) * (sh + si);
        let b1 = (sh + si) - eta * x.powi(3) * (ch - co);
        let a2 = (sh - si) + alpha * x * (ch - co);
        let b2 = (ch + co) + alpha * x * (sh - si);
        (a1 * b2 - b1 * a2) * (-2.0 * x).exp()
    };
    let mut roots = Vec::new();
    let step = 1e-3;
    let mut x = step;
    while roots.len() < 4 {
        if det(x) * det(x + step) < 0.0 {
            let (mut lo, mut hi) = (x, x + step);
            while hi - lo > 1e-13 {
                let mid = 0.5 * (lo + hi);
                if det(lo) * det(mid) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        x += step;
    }
    let scale = (link.ei / (link.mu * link.length.powi(4))).sqrt();
    let mut c = Chain::new(vec![link], 64);
    c.shoulder_locked = true;
    c.payload_mass = m_tip;
    c.payload_inertia = j_tip;
    let w = c.frequencies();
    for (i, x) in roots.iter().enumerate() {
        let exact = x * x * scale;
        println!(
            "tip mass and inertia, mode {}: FE {:.8}, frequency equation {exact:.8}",
            i + 1,
            w[i]
        );
        assert!(rel(w[i], exact) < 1e-6, "mode {i}: {} vs {exact}", w[i]);
    }
}

/// The FE's joint mass, motor inertia, payload offset and the offset's gravity term: with
/// stiff links (EI = 1e4) the hanging arm's two lowest frequencies are the rigid double
/// pendulum's — body 1 link 1 with the joint mass (and the motor), body 2 link 2 with the
/// payload as a rigid body at l2 + d. In absolute angles, at the straight hanging pose,
/// J = [[Jm + m1 l1²/3 + (mj + m2 + mp) l1², l1 S2], [l1 S2, m2 l2²/3 + mp (l2 + d)² + Jp]],
/// S2 = m2 l2/2 + mp (l2 + d), K = g diag(m1 l1/2 + (mj + m2 + mp) l1, S2). The elastic
/// correction is ~ ω_pendulum²/ω_bending² ≈ 1e-5 here; 1e-4 asked.
#[test]
fn fe_stiff_arm_is_the_rigid_double_pendulum() {
    let (l1, l2) = (0.6, 0.4);
    let stiff = |l: f64, mu: f64| Link {
        length: l,
        ei: 1e4,
        mu,
    };
    let (mu1, mu2) = (1.5, 0.8);
    let (mj, jm, mp, jp, d, g) = (0.2, 0.05, 0.3, 0.004, 0.1, 9.81);
    let mut c = Chain::new(vec![stiff(l1, mu1), stiff(l2, mu2)], 4);
    c.gravity = g;
    c.joint_mass = mj;
    c.motor_inertia = jm;
    c.payload_mass = mp;
    c.payload_inertia = jp;
    c.payload_offset = d;
    let w = c.frequencies();
    let (m1, m2) = (mu1 * l1, mu2 * l2);
    let s2 = m2 * l2 / 2.0 + mp * (l2 + d);
    let j11 = jm + m1 * l1 * l1 / 3.0 + (mj + m2 + mp) * l1 * l1;
    let j12 = l1 * s2;
    let j22 = m2 * l2 * l2 / 3.0 + mp * (l2 + d).powi(2) + jp;
    let k11 = g * (m1 * l1 / 2.0 + (mj + m2 + mp) * l1);
    let k22 = g * s2;
    let a = j11 * j22 - j12 * j12;
    let b = -(k11 * j22 + k22 * j11);
    let disc = (b * b - 4.0 * a * k11 * k22).sqrt();
    let rigid = [
        ((-b - disc) / (2.0 * a)).sqrt(),
        ((-b + disc) / (2.0 * a)).sqrt(),
    ];
    for i in 0..2 {
        println!(
            "rigid double pendulum {}: FE {:.7}, closed form {:.7}",
            i + 1,
            w[i],
            rigid[i]
        );
        assert!(rel(w[i], rigid[i]) < 1e-4, "{i}: {} vs {}", w[i], rigid[i]);
    }
}

/// The FE's locked elbow: two equal links with the elbow locked (one slope DOF) and no joint
/// mass are one link of twice the length, meshed the same way — hanging under gravity, the
/// tension of the lower link carried through. Identical pencils up to round-off: 1e-9.
#[test]
fn fe_locked_elbow_is_one_link() {
    let half = Link {
        length: 0.5,
        ei: 1.2,
        mu: 0.7,
    };
    let mut two = Chain::new(vec![half, half], 16);
    two.elbow_locked = true;
    two.gravity = 9.81;
    two.payload_mass = 0.1;
    let mut one = Chain::new(
        vec![Link {
            length: 1.0,
            ..half
        }],
        32,
    );
    one.gravity = 9.81;
    one.payload_mass = 0.1;
    let (a, b) = (two.frequencies(), one.frequencies());
    assert_eq!(a.len(), b.len());
    for i in 0..6 {
        assert!(rel(a[i], b[i]) < 1e-9, "{i}: {} vs {}", a[i], b[i]);
    }
}

// ---------------------------------------------------------------------------------------
// flexarm against the FE
// ---------------------------------------------------------------------------------------

/// flexarm's `consistent` hanging arms (8 modes per link, thin links) against the FE chain
/// (32 elements per link, converged to ~1e-7 by the test above): the lowest six frequencies —
/// two pendulum, four bending — within 0.5 % (the tolerance; Rayleigh-Ritz with 8
/// clamped-free modes per link is much closer than that).
#[test]
fn hanging_arms_match_the_fe_chain() {
    for arm in arms() {
        let fe = arm.chain(32).frequencies();
        let fx = arm.flexarm("consistent", 8);
        let g = arm.gamma();
        println!("{} (gamma = {:.3}, {:.3})", arm.name, g[0], g[1]);
        println!("  FE      {}", fmt(&fe[..6]));
        println!("  flexarm {}", fmt(&fx[..6]));
        assert!(g[0] <= 5.0 + 1e-12 && g[1] <= 5.0 + 1e-12);
        for i in 0..arm.compare {
            assert!(
                rel(fx[i], fe[i]) < 5e-3,
                "{}: mode {i}: flexarm {} vs FE {}",
                arm.name,
                fx[i],
                fe[i]
            );
        }
    }
}

/// The numbers for Example 3 with thin links at g = 10: the FE's first bending
/// frequency is 49.62 (46.06 at g = 0: tension raises it) and the first pendulum one 3.82.
/// (The issue also quotes 10.14 for the second pendulum frequency — that is flexarm's value
/// before the fix; the FE chain, converged, gives 10.18, below the rigid double pendulum's
/// 10.26 as flexibility must.) At g = 0, flexarm and the FE agree to 2e-4 on the first two
/// bending frequencies and 1e-3 on the next two (flexarm's 8-mode Rayleigh-Ritz excess,
/// measured 1.3e-4 on the first and 4.7e-4 on the third; an upper bound: flexarm ≥ the
/// converged FE).
#[test]
fn example3_thin_hanging_numbers() {
    let fe = Arm::example3(10.0).chain(32).frequencies();
    assert!((fe[0] - 3.82).abs() <= 0.005, "{}", fe[0]);
    assert!((fe[2] - 49.62).abs() <= 0.005, "{}", fe[2]);
    // Rigid double pendulum of two uniform rods (m = 0.5, l = 0.5, g = 10): J = m l² [[4/3,
    // 1/2], [1/2, 1/3]], K = g l [[3m/2, 0], [0, m/2]] in absolute angles; det(K − ω² J) = 0.
    let (m, l, g): (f64, f64, f64) = (0.5, 0.5, 10.0);
    let (j11, j12, j22) = (m * l * l * 4.0 / 3.0, m * l * l / 2.0, m * l * l / 3.0);
    let (k11, k22) = (g * l * 1.5 * m, g * l * 0.5 * m);
    let a = j11 * j22 - j12 * j12;
    let b = -(k11 * j22 + k22 * j11);
    let c = k11 * k22;
    let disc = (b * b - 4.0 * a * c).sqrt();
    let rigid = [
        ((-b - disc) / (2.0 * a)).sqrt(),
        ((-b + disc) / (2.0 * a)).sqrt(),
    ];
    assert!(fe[0] < rigid[0] && fe[1] < rigid[1]);
    assert!(rel(fe[1], rigid[1]) < 0.01);
    let fe0 = Arm::example3(0.0).chain(32).frequencies();
    let fx0 = Arm::example3(0.0).flexarm("consistent", 8);
    assert!((fe0[2] - 46.06).abs() <= 0.005);
    for i in 2..6 {
        let tol = if i < 4 { 2e-4 } else { 1e-3 };
        assert!(
            rel(fx0[i], fe0[i]) < tol,
            "g = 0 mode {i}: {} vs {}",
            fx0[i],
            fe0[i]
        );
        assert!(fx0[i] >= fe0[i] * (1.0 - 1e-6));
    }
}

/// `maizza-neto-1974` with gravity is eq. 2.14: the rigid double pendulum's gravity stiffness
/// on θ1, θ2 alone. Built independently here: flexarm's g = 0 mass and elastic stiffness
/// (which reproduce Table 4.5) plus the Hessian at θ = 0 of V_g = g[(m1/2 + mj + m2 + mp) l1
/// (1 − cos θ1) + (m2/2 + mp) l2 (1 − cos(θ1 + θ2))], eigenvalues by Cholesky and a symmetric
/// eigensolver. Hanging Example 3 (as shipped: 2 modes, with its sections) at g = 10 gives
/// the 3.22, 8.96, 49.4, 73.95 (to their rounding), and flexarm's preset equals the
/// construction to 1e-9.
#[test]
fn thesis_preset_gravity_is_the_rigid_pendulum_on_the_angles() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/example3.toml");
    let s = Scenario::load(std::path::Path::new(path)).unwrap();
    let g = 10.0;
    let p0 = s.arm_params().unwrap();
    assert_eq!(p0.gravity, 0.0);
    let lin = TwoLink::new(p0.clone()).linearize(0.0, 0.0).unwrap();
    let (m1, m2) = (p0.links[0].mass(), p0.links[1].mass());
    let a = (m1 / 2.0 + p0.joint_mass + m2 + p0.payload.mass) * p0.links[0].length;
    let b = (m2 / 2.0 + p0.payload.mass) * p0.links[1].length;
    let mut k = lin.stiffness.clone();
    k[(0, 0)] += g * (a + b);
    k[(0, 1)] += g * b;
    k[(1, 0)] += g * b;
    k[(1, 1)] += g * b;
    let l = Cholesky::new(lin.mass.clone()).unwrap().l();
    let x = l.solve_lower_triangular(&k).unwrap();
    let sym = l.solve_lower_triangular(&x.transpose()).unwrap();
    let mut want: Vec<f64> = SymmetricEigen::new((&sym + sym.transpose()) * 0.5)
        .eigenvalues
        .iter()
        .map(|v| v.sqrt())
        .collect();
    want.sort_by(f64::total_cmp);
    let quoted = [(3.22, 0.005), (8.96, 0.005), (49.4, 0.05), (73.95, 0.005)];
    for (i, (q, half)) in quoted.iter().enumerate() {
        assert!((want[i] - q).abs() <= *half, "{i}: {} vs {q}", want[i]);
    }
    let p = s
        .with_sets(&[format!("arm.gravity={g:?}")])
        .unwrap()
        .arm_params()
        .unwrap();
    let got = TwoLink::new(p).natural_frequencies(0.0, 0.0).unwrap();
    println!("1974 preset, hanging Example 3, g = 10:");
    println!("  eq. 2.14 built here {}", fmt(&want[..4]));
    println!("  flexarm             {}", fmt(&got[..4]));
    for i in 0..want.len() {
        assert!(
            rel(got[i], want[i]) < 1e-9,
            "{i}: {} vs {}",
            got[i],
            want[i]
        );
    }
}

/// A tip rotary inertia (payload J = 0.002 about its centre, or an offset mass m_p d²) on
/// Example 3 thin, g = 0 and g = 40: flexarm's clamped-free modes all have zero tip curvature,
/// so they carry the tip moment J ω² w'(l) only in the limit. flexarm and the FE are both
/// Rayleigh-Ritz approximations of the same Rayleigh quotient, so by min-max flexarm's
/// frequencies lie above the converged FE's and fall toward them as modes are added (nested
/// bases 2 ⊂ 4 ⊂ 6 ⊂ 8). Measured at 8 modes (g = 40, J = 0.002): 46.24 vs 45.07 (2.6 %) on
/// the first bending frequency, 128.1 vs 121.1 on the third: slow, but from above.
#[test]
fn tip_rotary_inertia_converges_from_above() {
    for g in [0.0, 40.0] {
        let with_j = Arm {
            payload_inertia: 0.002,
            ..Arm::example3(g)
        };
        let offset = Arm {
            payload_mass: 0.2,
            payload_length: 0.2,
            ..Arm::example3(g)
        };
        for arm in [with_j, offset] {
            let fe = arm.chain(32).frequencies();
            println!(
                "g = {g}, J = {}, m_p = {}, l_p = {}",
                arm.payload_inertia, arm.payload_mass, arm.payload_length
            );
            println!("  FE         {}", fmt(&fe[..6]));
            let mut prev: Option<Vec<f64>> = None;
            for n in [2, 4, 6, 8] {
                let fx = arm.flexarm("consistent", n);
                println!("  flexarm {n}  {}", fmt(&fx[..6]));
                // The rigid modes at g = 0 are 0 in both.
                for i in 0..6 {
                    if fe[i] < 1e-2 {
                        continue;
                    }
                    assert!(fx[i] >= fe[i] * (1.0 - 1e-6), "n = {n} mode {i}");
                    if let Some(p) = &prev {
                        assert!(fx[i] <= p[i] * (1.0 + 1e-9), "n = {n} mode {i}");
                    }
                }
                prev = Some(fx);
            }
        }
    }
}
