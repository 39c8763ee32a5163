//! Properties of the two-link arm's mass matrix and potential (Maizza-Neto 1974, ch. II),
//! checked against a second, independent computation written here: the kinetic energy of the
//! material points of the thesis's geometry, velocities by complex-step differentiation of the
//! positions (exact to round-off), integrated by Gauss-Legendre quadrature; the thesis's
//! linear mass matrix (eq. 2.40, typos read as in notes/errata.md) typed out; and finite
//! differences of the potential. Tolerances are stated at each assertion with their source.

use flexarm::model::arm::modes::{Mode, THESIS_ROOTS, exact_root, gauss_legendre};
use flexarm::model::arm::twolink::TwoLink;
use flexarm::model::arm::{
    ArmParams, Formulation, KineticEnergy, LinkParams, ModeRoots, PayloadParams, Potential,
};
use nalgebra::{Complex, DMatrix, DVector};
use std::f64::consts::PI;

type C = Complex<f64>;

// ---------------------------------------------------------------------------------------
// Parameters
// ---------------------------------------------------------------------------------------

/// Example 3's link (Table 4.3): l = 0.5, EI = μ = 1, outer/inner diameters 0.1/0.09, so
/// radii 0.05/0.045 and (ri² + re²)/4 as the rotary term.
fn example3_link() -> LinkParams {
    LinkParams {
        length: 0.5,
        ei: 1.0,
        mass_per_length: 1.0,
        section_radius2: (0.05f64.powi(2) + 0.045f64.powi(2)) / 4.0,
    }
}

/// A second, non-uniform-looking link so that the two links are not interchangeable.
fn other_link() -> LinkParams {
    LinkParams {
        length: 0.4,
        ei: 0.7,
        mass_per_length: 1.3,
        section_radius2: 1.1e-3,
    }
}

fn params(
    n: usize,
    formulation: Formulation,
    payload: PayloadParams,
    joint_mass: f64,
    motor_inertia: f64,
) -> ArmParams {
    ArmParams {
        links: [example3_link(), other_link()],
        modes_per_link: n,
        joint_mass,
        motor_inertia,
        gravity: 9.81,
        payload,
        theta1: 0.0,
        theta2: 0.0,
        rate: [0.0, 0.0],
        formulation,
        modal_damping: vec![],
    }
}

fn payload() -> PayloadParams {
    PayloadParams {
        mass: 0.3,
        inertia: 0.02,
        length: 0.12,
    }
}

/// Simple 64-bit LCG (Knuth's MMIX constants), fixed seed: uniform in [-1, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// ξ = [θ1, θ2, q1.., q2..] with modal coordinates of random sign and size up to `amp`.
fn xi_with(theta1: f64, theta2: f64, n: usize, amp: f64, rng: &mut Lcg) -> Vec<f64> {
    let mut xi = vec![theta1, theta2];
    xi.extend((0..2 * n).map(|_| amp * rng.next()));
    xi
}

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0, |a, b| a.max(b.abs()))
}

fn min_max_eig(m: &DMatrix<f64>) -> (f64, f64) {
    let e = m.clone().symmetric_eigen().eigenvalues;
    (e.min(), e.max())
}

// ---------------------------------------------------------------------------------------
// Independent kinematics and kinetic energy
// ---------------------------------------------------------------------------------------

/// Gauss-Legendre nodes and weights on [0, l]: `panels` panels of 24 points.
fn nodes(l: f64, panels: usize) -> Vec<(f64, f64)> {
    let (xs, ws) = gauss_legendre(24);
    let h = l / panels as f64;
    let mut out = Vec::new();
    for p in 0..panels {
        let mid = (p as f64 + 0.5) * h;
        for (x, w) in xs.iter().zip(&ws) {
            out.push((mid + 0.5 * h * x, 0.5 * h * w));
        }
    }
    out
}

/// The arm's material points as functions of ξ (thesis sec. 2.1, Fig. 2.1): link 1 point at
/// x is R(θ1)(x, u1(x)); the elbow E = R(θ1)(l1, u1(l1)); link 2 point E + R(ψ)(x, u2(x)),
/// ψ = θ1 + θ2 (θ2 from the root tangent of link 1); the payload's centre of mass
/// T + d (cos(ψ+β), sin(ψ+β)), T the tip of link 2, β = u2'(l2), d = lp/2.
struct Kinematics {
    p: ArmParams,
    /// Per link: (x, weight, φ_i(x)) at the quadrature nodes.
    quad: [Vec<(f64, f64, Vec<f64>)>; 2],
    /// Per link: φ_i(l), φ'_i(l).
    tip: [Vec<f64>; 2],
    slope: [Vec<f64>; 2],
    /// Per link: the slope Gram ∫₀ˣ φ_i'φ_j' dσ at each quadrature node, then at x = l, by
    /// its own Gauss rule on [0, x] (the foreshortening w(x) = ½ qᵀ H(x) q).
    shortening: [Vec<DMatrix<f64>>; 2],
}

const H: f64 = 1e-30;

impl Kinematics {
    fn new(p: &ArmParams) -> Kinematics {
        let n = p.modes_per_link;
        let modes = |k: usize| -> Vec<Mode> {
            let l = p.links[k].length;
            (1..=n)
                .map(|r| {
                    let x = match p.formulation.mode_roots {
                        ModeRoots::Exact => exact_root(r),
                        ModeRoots::Thesis => THESIS_ROOTS[r - 1],
                    };
                    Mode::new(x, l)
                })
                .collect()
        };
        let ms = [modes(0), modes(1)];
        let quad = [0, 1].map(|k| {
            nodes(p.links[k].length, 16)
                .into_iter()
                .map(|(x, w)| (x, w, ms[k].iter().map(|m| m.eval(x)[0]).collect()))
                .collect()
        });
        let tip = [0, 1].map(|k| ms[k].iter().map(|m| m.eval(p.links[k].length)[0]).collect());
        let slope = [0, 1].map(|k| ms[k].iter().map(|m| m.eval(p.links[k].length)[1]).collect());
        let gram = |k: usize, x: f64| -> DMatrix<f64> {
            let mut h = DMatrix::zeros(n, n);
            for (s, w) in nodes(x, 8) {
                let d: Vec<f64> = ms[k].iter().map(|m| m.eval(s)[1]).collect();
                h += DMatrix::from_fn(n, n, |i, j| w * d[i] * d[j]);
            }
            h
        };
        let shortening = [0, 1].map(|k| {
            let mut v: Vec<DMatrix<f64>> = nodes(p.links[k].length, 16)
                .into_iter()
                .map(|(x, _)| gram(k, x))
                .collect();
            v.push(gram(k, p.links[k].length));
            v
        });
        Kinematics {
            p: p.clone(),
            quad,
            tip,
            slope,
            shortening,
        }
    }

    fn rot(a: C, x: C, y: C) -> [C; 2] {
        let (c, s) = (a.cos(), a.sin());
        [c * x - s * y, s * x + c * y]
    }

    fn comb(phi: &[f64], q: &[C]) -> C {
        phi.iter().zip(q).map(|(f, qi)| *qi * *f).sum()
    }

    /// Kinetic energy at ξ with rates ξ̇: every velocity is Im(r(ξ + i h ξ̇))/h, h = 1e-30
    /// (complex step: no subtraction, so exact to round-off).
    fn kinetic_energy(&self, xi: &[f64], xi_dot: &[f64]) -> f64 {
        let p = &self.p;
        let n = p.modes_per_link;
        let z: Vec<C> = xi
            .iter()
            .zip(xi_dot)
            .map(|(a, b)| C::new(*a, H * b))
            .collect();
        let (th1, psi) = (z[0], z[0] + z[1]);
        let (q1, q2) = (&z[2..2 + n], &z[2 + n..2 + 2 * n]);
        let vel = |r: [C; 2]| [r[0].im / H, r[1].im / H];
        let sq = |v: [f64; 2]| v[0] * v[0] + v[1] * v[1];
        let [lk1, lk2] = p.links;
        // The foreshortening w(x) = ½ qᵀ H(x) q (complex: it moves with the complex step),
        // only for the `full` kinetic energy.
        let fore = p.formulation.kinetic_energy == KineticEnergy::Full;
        let short = |k: usize, i: usize| -> C {
            if !fore {
                return C::new(0.0, 0.0);
            }
            let q = &z[2 + k * n..2 + (k + 1) * n];
            let h = &self.shortening[k][i];
            let mut w = C::new(0.0, 0.0);
            for a in 0..n {
                for b in 0..n {
                    w += q[a] * q[b] * h[(a, b)];
                }
            }
            w * 0.5
        };
        let last = |k: usize| self.shortening[k].len() - 1;
        let mut t = 0.0;
        // Link 1: ½∫μ1|v|² dx and the section's rotary term ½ m1 (ri²+re²)/4 θ̇1².
        for (i, (x, w, phi)) in self.quad[0].iter().enumerate() {
            let r = Self::rot(th1, C::new(*x, 0.0) - short(0, i), Self::comb(phi, q1));
            t += 0.5 * w * lk1.mass_per_length * sq(vel(r));
        }
        let rate = |a: C| a.im / H;
        t += 0.5 * lk1.mass() * lk1.section_radius2 * rate(th1).powi(2);
        // Shoulder motor rotor.
        t += 0.5 * p.motor_inertia * rate(th1).powi(2);
        // Elbow point mass.
        let e = Self::rot(
            th1,
            C::new(lk1.length, 0.0) - short(0, last(0)),
            Self::comb(&self.tip[0], q1),
        );
        t += 0.5 * p.joint_mass * sq(vel(e));
        // Link 2.
        for (i, (x, w, phi)) in self.quad[1].iter().enumerate() {
            let r = Self::rot(psi, C::new(*x, 0.0) - short(1, i), Self::comb(phi, q2));
            t += 0.5 * w * lk2.mass_per_length * sq(vel([e[0] + r[0], e[1] + r[1]]));
        }
        t += 0.5 * lk2.mass() * lk2.section_radius2 * rate(psi).powi(2);
        // Payload: rigid body, centre of mass d beyond the tip along the tip tangent.
        let r = Self::rot(
            psi,
            C::new(lk2.length, 0.0) - short(1, last(1)),
            Self::comb(&self.tip[1], q2),
        );
        let tip = [e[0] + r[0], e[1] + r[1]];
        let ang = psi + Self::comb(&self.slope[1], q2);
        let d = 0.5 * p.payload.length;
        let cm = [tip[0] + ang.cos() * d, tip[1] + ang.sin() * d];
        t += 0.5 * p.payload.mass * sq(vel(cm));
        t += 0.5 * p.payload.inertia * rate(ang).powi(2);
        t
    }

    /// Hessian of T in the rates by polarization, M_ij = T(e_i+e_j) − T(e_i) − T(e_j)
    /// (exact for a quadratic form).
    fn mass_matrix(&self, xi: &[f64]) -> DMatrix<f64> {
        let n = xi.len();
        let unit = |i: usize| {
            let mut v = vec![0.0; n];
            v[i] = 1.0;
            v
        };
        let ti: Vec<f64> = (0..n).map(|i| self.kinetic_energy(xi, &unit(i))).collect();
        DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                2.0 * ti[i]
            } else {
                let mut v = unit(i);
                v[j] = 1.0;
                self.kinetic_energy(xi, &v) - ti[i] - ti[j]
            }
        })
    }

    /// Gravity potential −g ∫ X dm (gravity along inertial +X) by quadrature.
    /// −g ∫ X dm of the foreshortened kinematics (a point at arc length x lies x − w(x)
    /// along its link, errata 6) for the consistent potential; the rigid double pendulum's
    /// eq. 2.14, payload at the tip, for the thesis's.
    fn gravity_potential(&self, xi: &[f64]) -> f64 {
        let p = &self.p;
        let n = p.modes_per_link;
        let [lk1, lk2] = p.links;
        if p.formulation.potential == Potential::Thesis {
            let (m1, m2, mp) = (lk1.mass(), lk2.mass(), p.payload.mass);
            let a1 = (0.5 * m1 + p.joint_mass + m2 + mp) * lk1.length;
            let a2 = (0.5 * m2 + mp) * lk2.length;
            return -p.gravity * (a1 * xi[0].cos() + a2 * (xi[0] + xi[1]).cos());
        }
        let z: Vec<C> = xi.iter().map(|a| C::new(*a, 0.0)).collect();
        let (th1, psi) = (z[0], z[0] + z[1]);
        let (q1, q2) = (&z[2..2 + n], &z[2 + n..2 + 2 * n]);
        let short = |k: usize, i: usize| -> C {
            let q = DVector::from_column_slice(&xi[2 + k * n..2 + (k + 1) * n]);
            C::new(0.5 * q.dot(&(&self.shortening[k][i] * &q)), 0.0)
        };
        let tip_short = |k: usize| short(k, self.shortening[k].len() - 1);
        let mut gx = 0.0;
        for (i, (x, w, phi)) in self.quad[0].iter().enumerate() {
            gx += w
                * lk1.mass_per_length
                * Self::rot(th1, C::new(*x, 0.0) - short(0, i), Self::comb(phi, q1))[0].re;
        }
        let e = Self::rot(
            th1,
            C::new(lk1.length, 0.0) - tip_short(0),
            Self::comb(&self.tip[0], q1),
        );
        gx += p.joint_mass * e[0].re;
        for (i, (x, w, phi)) in self.quad[1].iter().enumerate() {
            let r = Self::rot(psi, C::new(*x, 0.0) - short(1, i), Self::comb(phi, q2));
            gx += w * lk2.mass_per_length * (e[0] + r[0]).re;
        }
        let r = Self::rot(
            psi,
            C::new(lk2.length, 0.0) - tip_short(1),
            Self::comb(&self.tip[1], q2),
        );
        let ang = psi + Self::comb(&self.slope[1], q2);
        gx += p.payload.mass * (e[0] + r[0] + ang.cos() * (0.5 * p.payload.length)).re;
        -p.gravity * gx
    }
}

// ---------------------------------------------------------------------------------------
// 1. Symmetric positive definite
// ---------------------------------------------------------------------------------------

/// M(ξ) is symmetric and positive definite on a grid θ2 ∈ {0, 30°, 90°, 150°, 180°} with
/// modal coordinates of random sign up to 0.05 l (0.025, tip deflection up to 0.1 l per
/// mode), the 1974 formulation and the consistent one without foreshortening, 1-3 modes per
/// link, payload and joint mass; and with the foreshortening (`full`), whose M is the Gram
/// matrix of the foreshortened velocities, positive definite for any deflection (a second-order
/// truncation of it was indefinite at 0.004 with two modes, measured). Symmetry is exact
/// by construction (Σ c r rᵀ), asserted to 1e-15 relative; λmin > 1e-9 λmax is well above
/// the round-off floor of the eigen-solver (~1e-16 λmax) and far below the observed ratios.
#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let mut rng = Lcg(0x5eed_1974);
    let mut worst = f64::INFINITY;
    let no_fore = Formulation {
        kinetic_energy: KineticEnergy::NoForeshortening,
        ..Formulation::CONSISTENT
    };
    for formulation in [
        Formulation::MAIZZA_NETO_1974,
        no_fore,
        Formulation::CONSISTENT,
    ] {
        let amps = [0.0, 0.01, 0.025];
        for n in 1..=3 {
            let arm = TwoLink::new(params(n, formulation, payload(), 0.15, 0.01));
            for deg in [0.0, 30.0, 90.0, 150.0, 180.0f64] {
                for amp in amps {
                    for _ in 0..4 {
                        let xi = xi_with(0.7, deg.to_radians(), n, amp, &mut rng);
                        let m = arm.mass_matrix(&xi);
                        let asym = max_abs(&(&m - m.transpose()));
                        assert!(asym <= 1e-15 * max_abs(&m), "asymmetry {asym}");
                        let (lo, hi) = min_max_eig(&m);
                        assert!(
                            lo > 1e-9 * hi,
                            "{formulation:?} n={n} {deg}° {xi:?}: {lo} / {hi}"
                        );
                        worst = worst.min(lo / hi);
                    }
                }
            }
        }
    }
    eprintln!("smallest λmin/λmax over the grid: {worst:.3e}");
}

// ---------------------------------------------------------------------------------------
// 2. M is the Hessian of the full kinetic energy
// ---------------------------------------------------------------------------------------

/// `TwoLink::mass_matrix` with the kinetic energy of the thesis's kinematics, without
/// foreshortening (`no-foreshortening`) and with it (`full`: a point at arc length x lies
/// x − ½∫₀ˣu'² along its link), exact roots (so ∫μφrφs = m δrs holds), equals the rate
/// Hessian of the kinetic energy of the material points computed here independently (the
/// shortening by its own nested quadrature). Tolerance 1e-10 of the largest entry: the quadrature
/// (16 × 24-point Gauss on products of at most 3-half-wave modes) is exact to ~1e-15, the
/// complex-step velocities to round-off, and the polarization subtracts numbers of the size
/// of the largest entry, so the agreement is expected at ~1e-14; 1e-10 leaves margin.
/// θ1 is varied too: M must not depend on it.
#[test]
fn mass_matrix_is_hessian_of_full_kinetic_energy() {
    let mut rng = Lcg(42);
    let mut worst: f64 = 0.0;
    let no_fore = Formulation {
        kinetic_energy: KineticEnergy::NoForeshortening,
        ..Formulation::CONSISTENT
    };
    for (n, formulation) in (1..=3).flat_map(|n| [(n, no_fore), (n, Formulation::CONSISTENT)]) {
        let p = params(n, formulation, payload(), 0.15, 0.01);
        let arm = TwoLink::new(p.clone());
        let kin = Kinematics::new(&p);
        for (th1, th2) in [(0.0, 0.0), (0.4, 0.3), (-1.1, 1.2), (2.0, 2.5), (0.3, PI)] {
            for amp in [0.0, 0.02] {
                let xi = xi_with(th1, th2, n, amp, &mut rng);
                let want = kin.mass_matrix(&xi);
                let got = arm.mass_matrix(&xi);
                let err = max_abs(&(&got - &want)) / max_abs(&want);
                assert!(err < 1e-10, "n={n} ξ={xi:?}: rel {err:.3e}\n{got}\n{want}");
                worst = worst.max(err);
                // The kinetic-energy method agrees with ½ ξ̇ᵀ M ξ̇ of our own T.
                let rates: Vec<f64> = (0..xi.len()).map(|_| rng.next()).collect();
                let t_own = kin.kinetic_energy(&xi, &rates);
                let t_arm = arm.kinetic_energy(&xi, &rates);
                assert!(
                    (t_own - t_arm).abs() < 1e-10 * t_own.abs(),
                    "{t_own} vs {t_arm}"
                );
            }
        }
    }
    eprintln!("full KE Hessian: worst relative difference {worst:.3e}");
}

// ---------------------------------------------------------------------------------------
// 3. The thesis's linear mass matrix, eq. 2.40
// ---------------------------------------------------------------------------------------

/// ∫₀ˡ f by 16 × 24-point Gauss-Legendre.
fn quad(f: impl Fn(f64) -> f64, l: f64) -> f64 {
    nodes(l, 16).iter().map(|(x, w)| w * f(*x)).sum()
}

/// Eq. 2.40 (with the typos of notes/errata.md read through: M14 uses φ12E, M15/M16's second
/// term is mp2i l1 cos θ2, M55 has JP φ'21E²) for N modes, the modal constants computed here
/// from the thesis roots by quadrature.
fn thesis_linear_mass(p: &ArmParams, theta2: f64) -> DMatrix<f64> {
    let n = p.modes_per_link;
    let [lk1, lk2] = p.links;
    let (l1, l2) = (lk1.length, lk2.length);
    let (m1, m2) = (lk1.mass(), lk2.mass());
    let (mp, mj, lp, jxxp) = (
        p.payload.mass,
        p.joint_mass,
        p.payload.length,
        p.payload.inertia,
    );
    let c2 = theta2.cos();
    let mode = |k: usize, r: usize| Mode::new(THESIS_ROOTS[r], p.links[k].length);
    let nw = |k: usize, r: usize| {
        let m = mode(k, r);
        p.links[k].mass_per_length * quad(|x| x * m.eval(x)[0], p.links[k].length)
    };
    let nq = |k: usize, r: usize| {
        let m = mode(k, r);
        p.links[k].mass_per_length * quad(|x| m.eval(x)[0], p.links[k].length)
    };
    let phi_e = |k: usize, r: usize| mode(k, r).eval(p.links[k].length)[0];
    let dphi_e = |k: usize, r: usize| mode(k, r).eval(p.links[k].length)[1];

    let j0 = m1 * ((lk1.section_radius2) + l1 * l1 / 3.0) + p.motor_inertia;
    let j01 = m2 * (lk2.section_radius2 + l2 * l2 / 3.0);
    let jpom = mp * (l2 + lp / 2.0).powi(2) + jxxp;
    let jp = mp * (lp / 2.0).powi(2) + jxxp;
    let mp2 = |i: usize| mp * phi_e(1, i) + nq(1, i);

    let dof = 2 * n + 2;
    let mut m = DMatrix::zeros(dof, dof);
    m[(0, 0)] =
        j0 + mj * l1 * l1 + (m2 + mp) * l1 * l1 + j01 + jpom + (m2 + 2.0 * mp) * l1 * l2 * c2;
    m[(0, 1)] = j01 + jpom + (m2 + 2.0 * mp) * l1 * l2 / 2.0 * c2;
    m[(1, 1)] = j01 + jpom;
    for i in 0..n {
        let (a, b) = (2 + i, 2 + n + i);
        m[(0, a)] = nw(0, i)
            + mj * l1 * phi_e(0, i)
            + (m2 + mp) * l1 * phi_e(0, i)
            + (m2 + 2.0 * mp) * phi_e(0, i) * (l2 / 2.0) * c2;
        m[(0, b)] = nw(1, i) + mp * l2 * phi_e(1, i) + mp2(i) * l1 * c2;
        m[(1, a)] = phi_e(0, i) * (m2 + 2.0 * mp) * (l2 / 2.0) * c2;
        m[(1, b)] = nw(1, i) + mp * l2 * phi_e(1, i);
        for j in 0..n {
            let delta = if i == j { 1.0 } else { 0.0 };
            m[(a, 2 + j)] = m1 * delta + (m2 + mj + mp) * phi_e(0, i) * phi_e(0, j);
            m[(a, 2 + n + j)] = phi_e(0, i) * mp2(j) * c2;
            m[(b, 2 + n + j)] =
                m2 * delta + mp * phi_e(1, i) * phi_e(1, j) + jp * dphi_e(1, i) * dphi_e(1, j);
        }
    }
    // Symmetric completion.
    for i in 0..dof {
        for j in 0..i {
            m[(i, j)] = m[(j, i)];
        }
    }
    m
}

/// Eq. 2.40 at q = 0, 2 modes per link, payload and joint mass, five θ2: 1e-12 of the largest
/// entry (the modal integrals by quadrature here vs closed form in the crate agree to
/// ~1e-15; the rest is the same arithmetic in a different order).
#[test]
fn thesis_linear_mass_matrix_eq_2_40() {
    let p = params(2, Formulation::MAIZZA_NETO_1974, payload(), 0.15, 0.01);
    let arm = TwoLink::new(p.clone());
    let mut worst: f64 = 0.0;
    for deg in [0.0, 30.0, 90.0, 150.0, 180.0f64] {
        let th2 = deg.to_radians();
        let xi = [0.3, th2, 0.0, 0.0, 0.0, 0.0];
        let got = arm.mass_matrix(&xi);
        let want = thesis_linear_mass(&p, th2);
        let err = max_abs(&(&got - &want)) / max_abs(&want);
        assert!(err < 1e-12, "{deg}°: rel {err:.3e}\n{got}\n{want}");
        worst = worst.max(err);
    }
    eprintln!("eq. 2.40: worst relative difference {worst:.3e}");
}

/// Errata item 3: at q = 0 and lp = 0 the full kinetic energy adds to eq. 2.40 only the
/// payload's rotary cross term Jp φ'2i(l2) in M15, M16, M25, M26 (Jp = Jxxp when lp = 0).
/// Same mode roots (the thesis's) in both, so only the kinetic-energy switch differs.
/// Tolerance 1e-12 of the largest entry, as above; the cross term itself (~0.1) is checked
/// to 1e-12 absolute.
#[test]
fn full_minus_thesis_is_payload_rotary_cross_term() {
    let pay = PayloadParams {
        mass: 0.3,
        inertia: 0.02,
        length: 0.0,
    };
    let thesis = params(2, Formulation::MAIZZA_NETO_1974, pay, 0.15, 0.01);
    let mut full = thesis.clone();
    full.formulation = Formulation {
        kinetic_energy: KineticEnergy::Full,
        ..thesis.formulation
    };
    let (at, af) = (TwoLink::new(thesis.clone()), TwoLink::new(full));
    for deg in [0.0, 30.0, 90.0, 150.0, 180.0f64] {
        let xi = [-0.2, deg.to_radians(), 0.0, 0.0, 0.0, 0.0];
        let (mt, mf) = (at.mass_matrix(&xi), af.mass_matrix(&xi));
        // The thesis variant is eq. 2.40 ...
        let want = thesis_linear_mass(&thesis, xi[1]);
        assert!(max_abs(&(&mt - &want)) < 1e-12 * max_abs(&want));
        // ... and the full one adds Jp φ'2i(l2) at (θ1|θ2, q2i) and nothing else.
        let mut expect = want.clone();
        for i in 0..2 {
            let dphi = Mode::new(THESIS_ROOTS[i], thesis.links[1].length).tip_slope();
            for r in 0..2 {
                expect[(r, 4 + i)] += pay.inertia * dphi;
                expect[(4 + i, r)] += pay.inertia * dphi;
            }
        }
        let err = max_abs(&(&mf - &expect)) / max_abs(&expect);
        assert!(err < 1e-12, "{deg}°: rel {err:.3e}\n{}", &mf - &want);
    }
}

// ---------------------------------------------------------------------------------------
// 4. Errata item 1: the printed M12 term makes M indefinite
// ---------------------------------------------------------------------------------------

/// Example 3 (no payload, no joint mass) with the 1974 formulation, 2 modes.
fn example3(formulation: Formulation) -> TwoLink {
    let mut p = params(2, formulation, PayloadParams::default(), 0.0, 0.0);
    p.links = [example3_link(), example3_link()];
    p.gravity = 0.0;
    TwoLink::new(p)
}

/// M with the thesis's printed M12: (m2 + 2mp) u1E sin θ2 in place of the corrected
/// (m2 + 2mp)(l2/2) u1E sin θ2.
fn printed_m12_mass(arm: &TwoLink, xi: &[f64]) -> DMatrix<f64> {
    let p = &arm.params;
    let (m2, mp, l2) = (p.links[1].mass(), p.payload.mass, p.links[1].length);
    let n = p.modes_per_link;
    let u1e: f64 = arm.links[0]
        .tip
        .iter()
        .zip(&xi[2..2 + n])
        .map(|(a, b)| a * b)
        .sum();
    let mut m = arm.mass_matrix(xi);
    let delta = (m2 + 2.0 * mp) * u1e * xi[1].sin() * (1.0 - l2 / 2.0);
    m[(0, 1)] += delta;
    m[(1, 0)] += delta;
    m
}

/// Bisection for the smallest q11 > 0 (sign `s`) at which `f(q11)` has a non-positive
/// eigenvalue, on [0, hi]; assumes λmin decreases through zero once.
fn threshold(f: impl Fn(f64) -> DMatrix<f64>, s: f64, hi: f64) -> f64 {
    let lmin = |q: f64| min_max_eig(&f(s * q)).0;
    let (mut a, mut b) = (0.0, hi);
    assert!(lmin(a) > 0.0 && lmin(b) < 0.0);
    for _ in 0..60 {
        let c = 0.5 * (a + b);
        if lmin(c) > 0.0 { a = c } else { b = c }
    }
    0.5 * (a + b)
}

/// First the sign convention: the u1E sin θ2 part of M12 from our own kinematics (the full
/// kinetic energy, payload with lp = 0 so that the offset term vanishes) is
/// +(m2 + 2mp)(l2/2) u1E sin θ2 and so is twolink's. M12 is affine in q11 at q2 = 0, so the
/// difference quotient is exact; 1e-10 relative (as in test 2).
/// Then, at θ2 = 90° on Example 3, the printed M12 makes M indefinite for q11 of order 5e-4
/// (errata item 1) while the corrected M stays positive definite up to q11 = ±1e-2.
#[test]
fn printed_m12_makes_mass_matrix_indefinite() {
    // Sign convention.
    let pay = PayloadParams {
        mass: 0.3,
        inertia: 0.02,
        length: 0.0,
    };
    let mut p = params(2, Formulation::CONSISTENT, pay, 0.15, 0.01);
    p.links = [example3_link(), example3_link()];
    let (kin, arm) = (Kinematics::new(&p), TwoLink::new(p.clone()));
    let (m2, mp, l2) = (p.links[1].mass(), pay.mass, p.links[1].length);
    let eps = 1e-3;
    let x0 = [0.1, PI / 2.0, 0.0, 0.0, 0.0, 0.0];
    let x1 = [0.1, PI / 2.0, eps, 0.0, 0.0, 0.0];
    let expect = (m2 + 2.0 * mp) * (l2 / 2.0) * arm.links[0].tip[0] * eps;
    let own = kin.mass_matrix(&x1)[(0, 1)] - kin.mass_matrix(&x0)[(0, 1)];
    let theirs = arm.mass_matrix(&x1)[(0, 1)] - arm.mass_matrix(&x0)[(0, 1)];
    assert!(
        (own - expect).abs() < 1e-10 * expect.abs(),
        "{own} vs {expect}"
    );
    assert!(
        (theirs - expect).abs() < 1e-10 * expect.abs(),
        "{theirs} vs {expect}"
    );

    for formulation in [Formulation::MAIZZA_NETO_1974, Formulation::CONSISTENT] {
        let arm = example3(formulation);
        let xi = |q11: f64| [0.0, PI / 2.0, q11, 0.0, 0.0, 0.0];
        // Corrected: positive definite on a fine grid of q11 ∈ [-1e-2, 1e-2].
        let mut lo_corr = f64::INFINITY;
        for k in -100..=100 {
            let (lo, hi) = min_max_eig(&arm.mass_matrix(&xi(1e-4 * k as f64)));
            assert!(
                lo > 1e-6 * hi,
                "{formulation:?} corrected q11 = {}: {lo}",
                1e-4 * k as f64
            );
            lo_corr = lo_corr.min(lo);
        }
        // Printed: indefinite by q11 = ±1e-2, and the threshold is of order 5e-4.
        let plus = threshold(|q| printed_m12_mass(&arm, &xi(q)), 1.0, 1e-2);
        let minus = threshold(|q| printed_m12_mass(&arm, &xi(q)), -1.0, 1e-2);
        let (lo_p, _) = min_max_eig(&printed_m12_mass(&arm, &xi(1e-2)));
        eprintln!(
            "{formulation:?}: corrected λmin ≥ {lo_corr:.4e}; printed M12 indefinite for \
             q11 > {plus:.4e} and q11 < -{minus:.4e}; λmin(printed, q11 = 1e-2) = {lo_p:.4e}"
        );
        // A single crossing: on a 2e-5 grid to 1e-2, λmin > 0 exactly below the threshold.
        for (s, t) in [(1.0, plus), (-1.0, minus)] {
            for k in 1..=500 {
                let q = 2e-5 * k as f64;
                if (q - t).abs() > 1e-9 {
                    let lo = min_max_eig(&printed_m12_mass(&arm, &xi(s * q))).0;
                    assert_eq!(lo > 0.0, q < t, "q11 = {}: λmin = {lo}", s * q);
                }
            }
        }
        // Of order 5e-4 (errata item 1) for q11 > 0: about 4.3e-4 here (φ11E ≈ +2, so the
        // printed excess raises M12 = J01 + …, already close to sqrt(M11 M22)); for q11 < 0
        // the excess lowers M12 and M survives about 5.6x more (≈ 2.4e-3).
        assert!(plus > 3e-4 && plus < 6e-4, "threshold {plus}");
        assert!(minus > 1e-3 && minus < 5e-3, "threshold {minus}");
    }
}

// ---------------------------------------------------------------------------------------
// 5. Potential energy: gradient, Hessian, and an independent potential
// ---------------------------------------------------------------------------------------

/// `potential_energy` − ½ ξᵀKξ equals −g ∫ X dm computed here from the foreshortened
/// material points (consistent potential; quadrature, 1e-12 of the potential's scale m g l),
/// or eq. 2.14 exactly (thesis potential), and the elastic part ½ Σ kw q² equals
/// ½ ∫ EI u''² by quadrature for the exact roots (1e-10 relative: the quadrature of an
/// 8-half-wave-squared integrand is exact to ~1e-13). `gravity_gradient` equals a central
/// difference of the gravity potential with step h = 1e-5: truncation ~h² |V'''|/6 ≈ 1e-10
/// and round-off ~ε|V|/h ≈ 1e-11 relative, asserted to 1e-7 of the gradient's largest
/// entry; `gravity_hessian` equals a central difference of `gravity_gradient`, same step and
/// tolerance.
#[test]
fn potential_gradient_and_hessian() {
    let mut rng = Lcg(7);
    for formulation in [Formulation::MAIZZA_NETO_1974, Formulation::CONSISTENT] {
        for n in 1..=3 {
            let p = params(n, formulation, payload(), 0.15, 0.01);
            let arm = TwoLink::new(p.clone());
            let kin = Kinematics::new(&p);
            let kmat = arm.stiffness();
            // m g l: total mass × g × reach, the size of the gravity potential.
            let mass = p.links[0].mass() + p.links[1].mass() + p.joint_mass + p.payload.mass;
            let scale = p.gravity * mass * (p.links[0].length + p.links[1].length);
            let vg = |xi: &[f64]| {
                let x = DVector::from_column_slice(xi);
                arm.potential_energy(xi) - 0.5 * x.dot(&(&kmat * &x))
            };
            for (th1, th2) in [(0.0, 0.0), (0.5, 0.3), (-1.3, 1.9), (2.9, -2.2)] {
                let xi = xi_with(th1, th2, n, 0.02, &mut rng);
                let dof = xi.len();
                // Independent gravity potential.
                let own = kin.gravity_potential(&xi);
                assert!(
                    (vg(&xi) - own).abs() < 1e-12 * scale,
                    "{} vs {own}",
                    vg(&xi)
                );
                // Independent elastic energy (exact roots: orthogonal φ'').
                if formulation.mode_roots == ModeRoots::Exact {
                    let x = DVector::from_column_slice(&xi);
                    let el = 0.5 * x.dot(&(&kmat * &x));
                    let mut own_el = 0.0;
                    for k in 0..2 {
                        let lk = p.links[k];
                        let q = &xi[2 + k * n..2 + (k + 1) * n];
                        let ms: Vec<Mode> = (1..=n)
                            .map(|r| Mode::new(exact_root(r), lk.length))
                            .collect();
                        let curv = |x: f64| -> f64 {
                            ms.iter().zip(q).map(|(m, qi)| m.eval(x)[2] * qi).sum()
                        };
                        own_el += 0.5 * lk.ei * quad(|x| curv(x).powi(2), lk.length);
                    }
                    assert!((el - own_el).abs() < 1e-10 * own_el, "{el} vs {own_el}");
                }
                // Gradient by central differences.
                let h = 1e-5;
                let grad = arm.gravity_gradient(&xi);
                let hess = arm.gravity_hessian(&xi);
                let gscale = grad.amax().max(1e-3 * scale);
                let hscale = hess.amax();
                for i in 0..dof {
                    let (mut xp, mut xm) = (xi.clone(), xi.clone());
                    xp[i] += h;
                    xm[i] -= h;
                    let fd = (vg(&xp) - vg(&xm)) / (2.0 * h);
                    assert!(
                        (fd - grad[i]).abs() < 1e-7 * gscale,
                        "∂V/∂ξ{i}: {fd} vs {}",
                        grad[i]
                    );
                    let col = (arm.gravity_gradient(&xp) - arm.gravity_gradient(&xm)) / (2.0 * h);
                    for j in 0..dof {
                        assert!(
                            (col[j] - hess[(j, i)]).abs() < 1e-7 * hscale,
                            "∂²V/∂ξ{j}∂ξ{i}: {} vs {}",
                            col[j],
                            hess[(j, i)]
                        );
                    }
                }
                let asym = max_abs(&(&hess - hess.transpose()));
                assert!(asym <= 1e-14 * hscale);
            }
        }
    }
}

/// The eigenvector path (`linalg::eigen`, used by sensitivities and controllability) and
/// the eigenvalue path (`linalg::eigenvalues`) agree on the SI closed loop of Fig. 5.1,
/// whose A + B K spans ten decades: both balance first, so the poles agree to 1e-10
/// relative (unbalanced, the slowest pole was 1e-6 off), and each right eigenvector
/// satisfies ‖A v − λ v‖ ≤ 1e-9 ‖A‖ (balanced backward error ~1e-15, times the scaling).
#[test]
fn eigenvectors_of_an_si_loop_match_its_eigenvalues() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/fig5_1.toml");
    let s = flexarm::scenario::Scenario::load(std::path::Path::new(path)).unwrap();
    let a = flexarm::study::analyse(&s).unwrap();
    let acl = &a.linear.a + &a.linear.b * a.gains.as_ref().unwrap();
    let vals = flexarm::linalg::eigenvalues(&acl).unwrap();
    let eig = flexarm::linalg::eigen(&acl).unwrap();
    let norm = acl.norm();
    let ac = acl.map(|x| Complex::new(x, 0.0));
    for (j, (p, q)) in vals.iter().zip(&eig.values).enumerate() {
        assert!((p - q).norm() <= 1e-10 * p.norm(), "pole {j}: {p} vs {q}");
        let v = eig.right.column(j);
        let r = (&ac * v - v * *q).norm();
        assert!(
            r <= 1e-9 * norm,
            "pole {j}: residual {r:e} (‖A‖ = {norm:e})"
        );
    }
}
