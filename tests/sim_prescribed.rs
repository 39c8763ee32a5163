//! Prescribed joint motion (`simulation.input.kind = "prescribed"`, src/sim/prescribed.rs)
//! against independent references: the closed-form profile against its own numerical
//! derivatives; the constraint torques of a stiff arm against the rigid double pendulum's
//! inverse dynamics written out by hand; Kane, Ryan & Banerjee's (1987) spin-up of a
//! cantilever (scenarios/kane_spinup.toml): bounded and settling with the foreshortening,
//! oscillating after the spin-up at the frequency of a Rayleigh-Ritz model of the steadily
//! rotating beam (written here, with the centrifugal tension) and of the model's
//! linearization about the steady rotation (`held_frequencies`), and diverging without the
//! foreshortening (spin softening without stiffening, the classic error).

use flexarm::model::arm::twolink::TwoLink;
use flexarm::scenario::Scenario;
use flexarm::sim::{self, DoubleParabola, Profile, SimError, SimResult};
use std::sync::atomic::AtomicBool;

fn load(name: &str, sets: &[String]) -> Scenario {
    let path = format!("{}/scenarios/{name}", env!("CARGO_MANIFEST_DIR"));
    Scenario::load(std::path::Path::new(&path))
        .unwrap()
        .with_sets(sets)
        .unwrap()
}

/// Simulate a scenario as `flexarm simulate` does; the arm's parameters too.
fn simulate(s: &Scenario) -> (Result<SimResult, SimError>, TwoLink) {
    let r = s.resolved().unwrap();
    let params = r.arm().unwrap().clone();
    let plan = r.simulation.as_ref().unwrap();
    let stop = AtomicBool::new(false);
    let out = sim::simulate_within(&params, &r.control, plan, &r.limits, &mut |_| {}, &stop);
    (out, TwoLink::new(params))
}

/// Tip deflection of link 1, u1E = Σ φ1i(l1) q1i, at every row [m].
fn tip1(r: &SimResult, arm: &TwoLink) -> Vec<f64> {
    let tips = &arm.links[0].tip;
    let cols: Vec<usize> = (1..=tips.len())
        .map(|i| r.index(&format!("q1{i}")).unwrap())
        .collect();
    r.rows
        .iter()
        .map(|row| cols.iter().zip(tips).map(|(c, t)| row[*c] * t).sum())
        .collect()
}

/// (1) The profiles: the closed-form rate and acceleration are the derivatives of the angle
/// and rate (central differences, step 1e-5: truncation ~1e-10, round-off ~1e-11 relative
/// to Ωs; tolerance 1e-7 Ωs), the rate is Kane's rate(t) = (Ωs/T)(t − (T/2π) sin(2πt/T)),
/// and angle, rate and acceleration are continuous at T (and at 0).
#[test]
fn profiles_are_consistent() {
    let (ws, tt, th0) = (4.0, 15.0, 0.3);
    let spin = Profile::SpinUp {
        start: th0,
        rate: ws,
        duration: tt,
    };
    let parabola = Profile::DoubleParabola(DoubleParabola {
        start: 0.1,
        end: 0.8,
        duration: 2.0,
    });
    let h = 1e-5;
    for (p, ts, scale) in [
        (
            spin,
            (1..300).map(|k| k as f64 * 0.1).collect::<Vec<_>>(),
            ws,
        ),
        (parabola, (1..40).map(|k| k as f64 * 0.0737).collect(), 1.4),
    ] {
        for &t in &ts {
            let (a, r, acc) = p.eval(t);
            let (ap, rp, _) = p.eval(t + h);
            let (am, rm, _) = p.eval(t - h);
            let tol = 1e-7 * scale;
            // The double parabola's acceleration jumps at T/2 and T: skip those points.
            if let Profile::DoubleParabola(d) = p
                && [0.5 * d.duration, d.duration]
                    .iter()
                    .any(|k| (t - k).abs() < 2.0 * h)
            {
                continue;
            }
            assert!(((ap - am) / (2.0 * h) - r).abs() < tol, "rate at t = {t}");
            assert!(((rp - rm) / (2.0 * h) - acc).abs() < tol, "acc at t = {t}");
            if let Profile::SpinUp { .. } = p {
                let kane = if t < tt {
                    ws / tt
                        * (t - tt / std::f64::consts::TAU * (std::f64::consts::TAU * t / tt).sin())
                } else {
                    ws
                };
                assert!((r - kane).abs() < 1e-12 * ws, "Kane's rate at t = {t}");
                assert!(a.is_finite());
            }
        }
    }
    // Continuity at T and at 0 of the spin-up: the values just before and after agree.
    for t0 in [tt, 0.0] {
        let (a0, r0, c0) = spin.eval(t0 - 1e-9);
        let (a1, r1, c1) = spin.eval(t0 + 1e-9);
        assert!((a0 - a1).abs() < 1e-7, "angle jumps at {t0}");
        assert!((r0 - r1).abs() < 1e-7, "rate jumps at {t0}");
        assert!((c0 - c1).abs() < 1e-7, "acceleration jumps at {t0}");
    }
    // θ(T) = θ0 + Ωs T/2, rate Ωs and no acceleration after T.
    let (a, r, c) = spin.eval(tt);
    assert!((a - (th0 + ws * tt / 2.0)).abs() < 1e-12 && (r - ws).abs() < 1e-12 && c == 0.0);
}

/// (2) A stiff arm (nondimensional, l = 0.5, μ = 1, EI = 400: first clamped-free frequency
/// 3.516·sqrt(400/0.0625) = 281 against a spin-up of T = 2, so elastic effects are of
/// order (2π/T / 281)² ≈ 1e-4) with the shoulder prescribed and the elbow held at 60°:
/// the torques are the rigid double pendulum's inverse dynamics of uniform rods,
/// τ1 = J11 θ̈1, τ2 = J21 θ̈1 + m2 l1 (l2/2) sin θ2 θ̇1², J11 = m1 l1²/3 + m2 (l1² + l2²/3 +
/// l1 l2 cos θ2), J21 = m2 (l2²/3 + l1 l2 cos θ2 / 2) (written here by hand, and checked
/// against src/model/arm/rigid.rs's J). Tolerance 1 % of the peak torque.
#[test]
fn stiff_arm_needs_the_rigid_torques() {
    let text = r#"
name = "stiff"
units = "nondimensional"
[arm]
modes_per_link = 2
theta2 = 60.0
[arm.formulation]
preset = "consistent"
[[arm.links]]
length = 0.5
ei = 400.0
mass_per_length = 1.0
[[arm.links]]
length = 0.5
ei = 400.0
mass_per_length = 1.0
[simulation]
integrator = "dopri5"
t_end = 3.0
dt = 0.01
rtol = 1e-9
[simulation.input]
kind = "prescribed"
joint = "shoulder"
profile = "spin-up"
rate = 57.29577951308232
duration = 2.0
"#;
    let s = Scenario::from_toml_str(text, "stiff").unwrap();
    let (r, arm) = simulate(&s);
    let r = r.unwrap();
    let (l, m) = (0.5, 0.5);
    let th2 = 60f64.to_radians();
    let j11 = m * l * l / 3.0 + m * (l * l + l * l / 3.0 + l * l * th2.cos());
    let j21 = m * (l * l / 3.0 + l * l * th2.cos() / 2.0);
    let rigid = flexarm::model::arm::rigid::RigidArm::of(&arm, 0.0, th2).inertia;
    assert!((rigid[(0, 0)] - j11).abs() < 1e-12 && (rigid[(1, 0)] - j21).abs() < 1e-12);
    let profile = Profile::SpinUp {
        start: 0.0,
        rate: 1.0,
        duration: 2.0,
    };
    let (t1, t2) = (r.column("tau1").unwrap(), r.column("tau2").unwrap());
    let peak = t1.iter().chain(&t2).fold(0.0f64, |a, v| a.max(v.abs()));
    let mut worst: f64 = 0.0;
    for (k, row) in r.rows.iter().enumerate() {
        let (_, rate, acc) = profile.eval(row[0]);
        let w1 = j11 * acc;
        let w2 = j21 * acc + m * l * (l / 2.0) * th2.sin() * rate * rate;
        worst = worst.max((t1[k] - w1).abs()).max((t2[k] - w2).abs());
    }
    eprintln!("stiff arm: largest torque error {worst:.3e} of peak {peak:.4}");
    assert!(peak > 0.1, "peak torque {peak}");
    assert!(
        worst < 0.01 * peak,
        "torques off the rigid ones by {worst} (peak {peak})"
    );
}

/// Kane's beam (scenarios/kane_spinup.toml) spun up to Ωs [rad/s] with T = 15 s, to 30 s.
fn kane(rate: f64, kinetic: &str, t_end: f64) -> (Result<SimResult, SimError>, TwoLink) {
    let sets = vec![
        format!("simulation.input.rate={}", rate.to_degrees()),
        format!("arm.formulation.kinetic_energy=\"{kinetic}\""),
        format!("simulation.t_end={t_end}"),
    ];
    simulate(&load("kane_spinup.toml", &sets))
}

/// The first in-plane bending frequency [rad/s] of a uniform cantilever (L, EI, μ) clamped
/// to a hub turning steadily at Ω, in the rotating frame, by Rayleigh-Ritz on the first
/// `n` clamped-free modes: ω² = eig(K + Ω² (S − M), M), K = ∫EI φ''φ'', M = ∫μ φφ, S =
/// ∫ T φ'φ' with the centrifugal tension T(x) = μ Ω² (L² − x²)/2 per Ω² (Simpson, 4000
/// panels; the modes by their closed form with the roots of 1 + cos β cosh β = 0).
fn rotating_beam_frequency(l: f64, ei: f64, mu: f64, omega: f64, n: usize) -> f64 {
    let roots = [
        1.875_104_068_711_961,
        4.694_091_132_974_175,
        7.854_757_438_237_613,
    ];
    let shape = |b: f64, x: f64| -> [f64; 3] {
        let s = (b.sinh() - b.sin()) / (b.cosh() + b.cos());
        let k = b / l;
        let z = k * x;
        [
            z.cosh() - z.cos() - s * (z.sinh() - z.sin()),
            k * (z.sinh() + z.sin() - s * (z.cosh() - z.cos())),
            k * k * (z.cosh() + z.cos() - s * (z.sinh() + z.sin())),
        ]
    };
    let panels = 4000;
    let h = l / panels as f64;
    let (mut km, mut mm, mut sm) = (
        nalgebra::DMatrix::<f64>::zeros(n, n),
        nalgebra::DMatrix::<f64>::zeros(n, n),
        nalgebra::DMatrix::<f64>::zeros(n, n),
    );
    for p in 0..=panels {
        let x = p as f64 * h;
        let w = h / 3.0
            * if p == 0 || p == panels {
                1.0
            } else if p % 2 == 1 {
                4.0
            } else {
                2.0
            };
        let f: Vec<[f64; 3]> = roots[..n].iter().map(|b| shape(*b, x)).collect();
        for i in 0..n {
            for j in 0..n {
                km[(i, j)] += w * ei * f[i][2] * f[j][2];
                mm[(i, j)] += w * mu * f[i][0] * f[j][0];
                sm[(i, j)] += w * mu * 0.5 * (l * l - x * x) * f[i][1] * f[j][1];
            }
        }
    }
    let k = km + (sm - &mm) * (omega * omega);
    // M^(-1/2) K M^(-1/2) by Cholesky: L⁻¹ K L⁻ᵀ.
    let c = mm.cholesky().unwrap();
    let li = c.l().try_inverse().unwrap();
    let a = &li * k * li.transpose();
    let ev = a.symmetric_eigen().eigenvalues;
    ev.iter().copied().fold(f64::INFINITY, f64::min).sqrt()
}

/// (3) Kane's spin-up with the foreshortening (`consistent`, kinetic energy "full"), to
/// Ωs = 4 and 10 rad/s: the tip deflection stays a fraction of a metre (below 1.5 m, the
/// quasi-static cantilever under the peak angular acceleration 2Ωs/T, 11 μ α L⁵/(120 EI),
/// being 0.42 m and 1.05 m before stiffening) and, after T, oscillates about the steady
/// rotating shape (the straight beam: the centrifugal load is axial) with an amplitude
/// below 5 % of the peak and a mean below 20 % of that amplitude. At Ωs = 10 the
/// oscillation's frequency (from the zero crossings of u1E over 18-30 s, ~11 periods) agrees
/// with the Rayleigh-Ritz rotating beam on the same three modes, and with the model's
/// steady-rotation linearization `TwoLink::held_frequencies` (both joints held), to 1 %
/// (the measurement's
/// own error, sampling at dt = 0.05 with linear interpolation of the crossings and a little
/// second-mode content, is ~1e-3; link 2 adds 1e-4 of link 1's mass).
#[test]
fn kane_spin_up_is_bounded_and_stiffened() {
    let (l, tt) = (10.0, 15.0);
    for ws in [4.0, 10.0] {
        let (r, arm) = kane(ws, "full", 30.0);
        let r = r.unwrap();
        let u = tip1(&r, &arm);
        let t = r.column("t").unwrap();
        let peak = u.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let after: Vec<(f64, f64)> = t
            .iter()
            .zip(&u)
            .filter(|(t, _)| **t > tt + 3.0)
            .map(|(t, u)| (*t, *u))
            .collect();
        let amp = after.iter().fold(0.0f64, |a, (_, v)| a.max(v.abs()));
        let mean = after.iter().map(|(_, v)| v).sum::<f64>() / after.len() as f64;
        eprintln!(
            "Ωs = {ws}: peak |u1E| = {peak:.4} m, after T amplitude {amp:.3e} m, mean {mean:.2e}"
        );
        assert!(peak < 0.15 * l && peak > 0.05, "Ωs = {ws}: peak {peak}");
        assert!(
            amp < 0.05 * peak,
            "Ωs = {ws}: amplitude after T {amp} (peak {peak})"
        );
        assert!(
            mean.abs() < 0.2 * amp,
            "Ωs = {ws}: mean {mean} (amplitude {amp})"
        );
        if ws == 10.0 {
            let crossings: Vec<f64> = after
                .windows(2)
                .filter(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
                .map(|w| w[0].0 - w[0].1 * (w[1].0 - w[0].0) / (w[1].1 - w[0].1))
                .collect();
            assert!(crossings.len() > 5, "{} crossings", crossings.len());
            let periods = (crossings.len() - 1) as f64;
            let measured =
                std::f64::consts::TAU * periods / (crossings[crossings.len() - 1] - crossings[0]);
            let ritz = rotating_beam_frequency(l, 1.4e4, 1.2, ws, 3);
            let still = rotating_beam_frequency(l, 1.4e4, 1.2, 0.0, 3);
            eprintln!(
                "Ωs = 10: post-spin-up frequency {measured:.5} rad/s, rotating Ritz {ritz:.5}, \
                 at rest {still:.5}"
            );
            assert!(
                (measured - ritz).abs() < 0.01 * ritz,
                "{measured} vs {ritz}"
            );
            // The model's own steady-rotation linearization with both joints held.
            let held = arm
                .held_frequencies([0.0, 0.0], [ws, 0.0], [true, true])
                .unwrap()[0];
            eprintln!("Ωs = 10: held_frequencies first entry {held:.5}");
            assert!(
                (measured - held).abs() < 0.01 * held,
                "{measured} vs {held}"
            );
            // Stiffened: well above the non-rotating 3.80 rad/s.
            assert!(measured > 1.4 * still);
        }
    }
}

/// (3b) Without the foreshortening (kinetic energy "no-foreshortening": ½θ̇²∫μu² kept, the
/// centrifugal stiffening lost), K − Ω²M turns negative once Ω exceeds the first
/// clamped-free frequency (3.80 rad/s): at Ωs = 10 the deflection grows past the link
/// length (or the run stops with a typed error on a non-finite or singular state).
#[test]
fn kane_spin_up_without_foreshortening_diverges() {
    let (r, arm) = kane(10.0, "no-foreshortening", 20.0);
    match r {
        Ok(r) => {
            let peak = tip1(&r, &arm).iter().fold(0.0f64, |a, v| a.max(v.abs()));
            eprintln!("no-foreshortening, Ωs = 10: peak |u1E| = {peak:.3e} m");
            assert!(peak > 10.0, "peak {peak}");
        }
        Err(e) => assert!(
            matches!(
                e,
                SimError::Diverged { .. }
                    | SimError::NotFinite { .. }
                    | SimError::SingularMass { .. }
                    | SimError::SingularConstraint { .. }
            ),
            "{e}"
        ),
    }
}

/// The linear model cannot take a prescribed input: refused at load, located.
#[test]
fn linear_model_is_refused() {
    let s = load("kane_spinup.toml", &[]);
    let sets = vec!["simulation.model=\"linear\"".to_string()];
    let err = s.with_sets(&sets).and_then(|s| s.resolved().map(|_| ()));
    let e = err.unwrap_err().to_string();
    assert!(
        e.contains("simulation.model") && e.contains("nonlinear"),
        "{e}"
    );
}
