//! Geometric stiffening (issue 12, notes/errata.md §6): gravity and rotation to second order
//! in the deflections, each checked against a reference outside the model — Greenhill's
//! buckling load, Southwell's rotating-beam law (with the Rayleigh quotient computed here),
//! the rigid double pendulum's gravity stiffness of eq. 2.14, and the conservation of energy.

use flexarm::model::arm::modes::{LinkModes, integrate};
use flexarm::model::arm::twolink::TwoLink;
use flexarm::model::arm::{ArmParams, ModeRoots};
use flexarm::scenario::Scenario;
use std::f64::consts::PI;

/// A single uniform link (l = 1, EI = 1, μ = 1, so μ g l³/EI = g) with a negligible link 2
/// (m2 = 1e-6 of m1, its first clamped-free frequency ≈ 1000, far above link 1's), no joint
/// mass, no payload: with both joints held it is a cantilever at the shoulder.
fn single_link(modes: usize, kinetic_energy: &str, gravity: f64) -> ArmParams {
    let text = format!(
        r#"
name = "single link"
units = "nondimensional"
[arm]
modes_per_link = {modes}
gravity = {gravity}
[arm.formulation]
preset = "consistent"
kinetic_energy = "{kinetic_energy}"
[[arm.links]]
length = 1.0
ei = 1.0
mass_per_length = 1.0
[[arm.links]]
length = 0.01
ei = 8e-8
mass_per_length = 1e-4
"#
    );
    Scenario::from_toml_str(&text, "<single link>")
        .and_then(|s| s.arm_params())
        .expect("valid scenario")
}

/// Lowest signed ω² of the cantilever (shoulder and elbow held) at θ1 [rad], at rest.
fn lowest_squared(p: &ArmParams, theta1: f64) -> f64 {
    TwoLink::new(p.clone())
        .held_squared_frequencies([theta1, 0.0], [true, true])
        .expect("eigenvalues")[0]
}

/// Greenhill (1881): an upright column clamped at its foot buckles under its own weight at
/// μ g l³/EI = 7.8373 (the first zero of J₋₁/₃(2/3 · sqrt(γ))·…; Timoshenko & Gere §2.10:
/// 7.837). The consistent potential gives ω² > 0 just below and ω² < 0 just above, and the
/// critical γ found by bisection on the sign of ω² agrees to 0.1 % with 8 modes (the
/// assumed-modes Rayleigh-Ritz bound converges from above). The 1974 potential, gravity on the
/// rigid angles only, gives the held column no gravity stiffness at all.
#[test]
fn greenhill_upright_column_buckles_at_7_8373() {
    let up = PI;
    let below = lowest_squared(&single_link(8, "full", 7.8373 * 0.99), up);
    let above = lowest_squared(&single_link(8, "full", 7.8373 * 1.01), up);
    assert!(
        below > 0.0 && above < 0.0,
        "ω² {below} below, {above} above"
    );
    let (mut lo, mut hi) = (7.0, 9.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if lowest_squared(&single_link(8, "full", mid), up) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let gamma = 0.5 * (lo + hi);
    eprintln!("Greenhill: critical γ = {gamma:.5} (8 modes) vs 7.8373");
    assert!((gamma / 7.8373 - 1.0).abs() < 1e-3, "γc = {gamma}");
    assert!(
        gamma >= 7.8373 * (1.0 - 1e-5),
        "Rayleigh-Ritz is an upper bound: {gamma}"
    );
    // Hanging, the same weight stiffens: ω² above the g = 0 value 1.8751⁴ = 12.362.
    let hanging = lowest_squared(&single_link(8, "full", 7.8373), 0.0);
    assert!(hanging > 12.362 * 1.5, "hanging ω² = {hanging}");
    // The thesis's potential: no gravity on the held column.
    let mut thesis = single_link(8, "full", 7.8373);
    thesis.formulation.potential = flexarm::model::arm::Potential::Thesis;
    let w2 = lowest_squared(&thesis, up);
    assert!(
        (w2 / 12.3624 - 1.0).abs() < 1e-4,
        "thesis potential: ω² = {w2}"
    );
}

/// Southwell: a cantilever spinning at Ω about its held root has its first in-plane
/// frequency at ω² = ω0² + (α − 1) Ω². With one clamped-free mode α is the Rayleigh quotient
/// ∫ (l² − x²)/2 φ'² dx / ∫ φ² dx, computed here by quadrature (1.1933 — Southwell's
/// coefficient as the Rayleigh estimate of the literature), and the model's α = 1 + (ω² −
/// ω0²)/Ω² matches it to 1e-4 at Ω = 1, 2, 4 (link 2, 1e-6 of the mass at the tip, moves it
/// by less); converged (8 modes) α is a little lower (1.17..1.1933).
/// Without foreshortening ω² = ω0² − Ω² instead (to 1e-6), so the spinning link diverges
/// once Ω > ω0: an eigenvalue with Re > 0 at Ω = 1.01 ω0, none with the full kinetic energy.
#[test]
fn southwell_rotating_cantilever_stiffens() {
    let lm = LinkModes::new(1.0, 1.0, 1.0, 1, ModeRoots::Exact);
    let m = lm.modes[0];
    let num = integrate(|x| 0.5 * (1.0 - x * x) * m.eval(x)[1].powi(2), 0.0, 1.0, 32);
    let den = integrate(|x| m.eval(x)[0].powi(2), 0.0, 1.0, 32);
    let alpha_rayleigh = num / den;
    eprintln!("Rayleigh α = {alpha_rayleigh:.5}");
    assert!(
        (alpha_rayleigh - 1.1933).abs() < 1e-4,
        "α = {alpha_rayleigh}"
    );
    let w0 = 1.875_104_068_711_961f64.powi(2);
    let first = |p: &ArmParams, omega: f64| -> f64 {
        TwoLink::new(p.clone())
            .held_frequencies([0.0, 0.0], [omega, 0.0], [true, true])
            .expect("eigenvalues")[0]
    };
    let one = single_link(1, "full", 0.0);
    let w0_1 = first(&one, 0.0);
    assert!(
        (w0_1 / w0 - 1.0).abs() < 1e-5,
        "ω0 = {w0_1}: link 2 is 1e-6 of the mass"
    );
    for omega in [1.0, 2.0, 4.0] {
        let w = first(&one, omega);
        let alpha = 1.0 + (w * w - w0_1 * w0_1) / (omega * omega);
        assert!(
            (alpha / alpha_rayleigh - 1.0).abs() < 1e-4,
            "Ω = {omega}: α = {alpha}"
        );
    }
    // Converged: α from the 8-mode model at a small rate.
    let eight = single_link(8, "full", 0.0);
    let omega = 0.5;
    let w = first(&eight, omega);
    let w0_8 = first(&eight, 0.0);
    let alpha8 = 1.0 + (w * w - w0_8 * w0_8) / (omega * omega);
    eprintln!("converged α (8 modes, Ω = 0.5) = {alpha8:.5}");
    assert!(alpha8 > 1.17 && alpha8 < alpha_rayleigh, "α8 = {alpha8}");
    // Spin softening alone.
    let soft = single_link(1, "no-foreshortening", 0.0);
    for omega in [1.0, 2.0] {
        let w = first(&soft, omega);
        let want = w0_1 * w0_1 - omega * omega;
        assert!(
            (w * w / want - 1.0).abs() < 1e-6,
            "no-foreshortening Ω = {omega}: {}",
            w * w
        );
    }
    let max_re = |p: &ArmParams, omega: f64| -> f64 {
        let lin = TwoLink::new(p.clone())
            .held_second_order([0.0, 0.0], [omega, 0.0], [true, true])
            .state_space(0.0)
            .expect("state space");
        flexarm::linalg::eigenvalues(&lin.a)
            .expect("eigenvalues")
            .iter()
            .map(|v| v.re)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let fast = 1.01 * w0;
    assert!(max_re(&single_link(4, "no-foreshortening", 0.0), fast) > 0.1);
    assert!(max_re(&single_link(4, "full", 0.0), fast) < 1e-6);
}

/// Under the 1974 preset the gravity stiffness is eq. 2.14's: the rigid double pendulum's
/// g [[A1 cos θ1 + A2 cos ψ, A2 cos ψ], [A2 cos ψ, A2 cos ψ]] on θ1, θ2 and nothing on the
/// modes, A1 = (m1/2 + mj + m2 + mp) l1, A2 = (m2/2 + mp) l2 (the matrix itself, 1e-12).
#[test]
fn thesis_potential_is_the_rigid_double_pendulum() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/example3.toml");
    let s = Scenario::load(std::path::Path::new(path))
        .and_then(|s| {
            s.with_sets(&[
                "arm.gravity=10",
                "arm.joint_mass=0.2",
                "arm.payload.mass=0.3",
                "arm.payload.length=0.1",
            ])
        })
        .expect("scenario");
    let p = s.arm_params().expect("arm");
    let arm = TwoLink::new(p.clone());
    let (m1, m2, mp) = (p.links[0].mass(), p.links[1].mass(), p.payload.mass);
    let a1 = (0.5 * m1 + p.joint_mass + m2 + mp) * p.links[0].length;
    let a2 = (0.5 * m2 + mp) * p.links[1].length;
    for (t1, t2) in [(0.0, 0.0), (0.4, -0.9), (PI, 0.0), (2.0, 1.0)] {
        let mut xi = vec![0.0; arm.dof()];
        xi[0] = t1;
        xi[1] = t2;
        xi[2] = 0.01;
        xi[4] = -0.02;
        let h = arm.gravity_hessian(&xi);
        let (c1, cp) = (f64::cos(t1), f64::cos(t1 + t2));
        let g = p.gravity;
        let want = [
            [g * (a1 * c1 + a2 * cp), g * a2 * cp],
            [g * a2 * cp, g * a2 * cp],
        ];
        for i in 0..arm.dof() {
            for j in 0..arm.dof() {
                let w = if i < 2 && j < 2 { want[i][j] } else { 0.0 };
                assert!(
                    (h[(i, j)] - w).abs() < 1e-12 * g * a1,
                    "({i},{j}) {} vs {w}",
                    h[(i, j)]
                );
            }
        }
    }
}

/// Unforced, with gravity (hanging arm released from 20°/−30° with deflections and rates),
/// the nonlinear model conserves T + V to 1e-9 of |T + V| over 10 time units under both
/// presets (dopri5 at rtol 1e-11: its local errors sum to ~1e-10). The energy is the
/// simulator's own `energy` column: ½ ξ̇ᵀ M ξ̇ + the potential of the formulation.
#[test]
fn energy_is_conserved_with_gravity() {
    let exe = env!("CARGO_BIN_EXE_flexarm");
    let dir = std::env::temp_dir().join(format!("flexarm-energy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("energy.toml");
    std::fs::write(
        &file,
        r#"name = "energy check"
units = "nondimensional"
[arm]
modes_per_link = 1
gravity = 10.0
joint_mass = 0.1
[arm.payload]
mass = 0.2
inertia = 0.01
length = 0.1
[[arm.links]]
length = 0.5
ei = 1.0
mass_per_length = 1.0
[[arm.links]]
length = 0.5
ei = 1.0
mass_per_length = 1.0
[simulation]
model = "nonlinear"
integrator = "dopri5"
rtol = 1e-11
atol = 1e-14
t_end = 10.0
dt = 0.5
[simulation.input]
kind = "initial"
state = [20.0, -30.0, 0.01, 0.005, 50.0, 20.0, 0.1, -0.05]
"#,
    )
    .expect("write");
    for preset in ["consistent", "maizza-neto-1974"] {
        let out = std::process::Command::new(exe)
            .args([
                "simulate",
                file.to_str().unwrap_or_default(),
                "--format",
                "csv",
            ])
            .args(["--set", &format!("arm.formulation.preset={preset}")])
            .output()
            .expect("run flexarm");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8_lossy(&out.stdout);
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
        let col = header
            .iter()
            .position(|h| *h == "energy")
            .expect("energy column");
        let e: Vec<f64> = lines
            .map(|l| {
                l.split(',')
                    .nth(col)
                    .and_then(|x| x.parse().ok())
                    .expect("number")
            })
            .collect();
        let drift = e.iter().map(|x| (x - e[0]).abs()).fold(0.0, f64::max) / e[0].abs();
        eprintln!(
            "{preset}: energy drift {drift:.2e} over {} samples",
            e.len()
        );
        assert!(e.len() == 21 && drift < 1e-9, "{preset}: drift {drift:e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
