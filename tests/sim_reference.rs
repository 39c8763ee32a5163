//! The simulator (Maizza-Neto 1974, ch. V) against identities and the thesis's figures:
//! energy conservation of the undamped, unforced nonlinear arm; the quadratic scaling of
//! nonlinear minus linear responses; RK4's fourth order against the matrix exponential;
//! the RK4 stability refusal; settling and tracking of Example 2 (Figs. 5.1, 5.6).

use flexarm::analysis::ArmAnalysis;
use flexarm::scenario::Scenario;
use flexarm::sim::{
    self, Input, Integrator, Joint, Model, SimError, SimOptions, SimPlan, SimResult, settling_time,
};
use flexarm::units::Scales;
use std::sync::atomic::AtomicBool;

fn load(name: &str) -> Scenario {
    let path = format!("{}/scenarios/{name}", env!("CARGO_MANIFEST_DIR"));
    Scenario::load(std::path::Path::new(&path)).unwrap()
}

fn with(s: &Scenario, sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|x| x.to_string()).collect();
    s.with_sets(&sets).unwrap()
}

fn plan(model: Model, integrator: Integrator, t_end: f64, dt: f64, input: Input) -> SimPlan {
    SimPlan {
        model,
        integrator,
        t_end,
        dt,
        rtol: 1e-12,
        atol: 1e-14,
        input,
        torque_limit: None,
        gravity_feedforward: false,
        units: flexarm::units::UnitSystem::Nondimensional,
    }
}

fn run(a: &ArmAnalysis, p: &SimPlan) -> SimResult {
    let stop = AtomicBool::new(false);
    sim::run(a, p, &mut |_| {}, &stop).unwrap()
}

/// Unforced, undamped: T + V is constant. Example 3 with a payload (mass, inertia, length),
/// a joint mass and, in one case, gravity, for 1, 2 and 3 modes per link and both
/// formulations; the arm starts deflected and moving. Dop853 (ode_solvers, step points) and
/// Dopri5 (ours, dense output between steps) at rtol 1e-12 over 10 time units; the issue's
/// bound is a relative drift below 1e-9. The two integrators are independent codes of
/// different order: their states agree to 1e-7 deg up to t = 1 (measured 5e-10 deg at N = 2), after
/// which the motion's sensitivity to round-off (chaos) separates them.
#[test]
fn energy_is_conserved() {
    let base = load("example3.toml");
    for (n, preset, gravity) in [
        (1, "consistent", 0.0),
        (2, "consistent", 0.0),
        (3, "consistent", 0.0),
        (2, "maizza-neto-1974", 0.0),
        (2, "consistent", 2.0),
    ] {
        let s = with(
            &base,
            &[
                &format!("arm.modes_per_link={n}"),
                &format!("arm.formulation.preset=\"{preset}\""),
                &format!("arm.gravity={gravity:.1}"),
                "arm.joint_mass=0.2",
                "arm.payload.mass=0.3",
                "arm.payload.inertia=0.01",
                "arm.payload.length=0.1",
                "control.method=\"none\"",
            ],
        );
        let a = flexarm::study::analyse(&s).unwrap();
        let dof = 2 * n + 2;
        let mut x = vec![0.0; 2 * dof];
        x[0] = 0.3;
        x[1] = 1.2;
        for i in 0..2 * n {
            x[2 + i] = 0.01 / (i + 1) as f64;
        }
        x[dof] = 1.5;
        x[dof + 1] = -2.0;
        x[dof + 2] = 0.2;
        let runs = [Integrator::Dop853, Integrator::Dopri5].map(|integrator| {
            run(
                &a,
                &plan(
                    Model::Nonlinear,
                    integrator,
                    10.0,
                    0.01,
                    Input::Initial(x.clone()),
                ),
            )
        });
        for (r, name) in runs.iter().zip(["dop853", "dopri5"]) {
            let e = r.column("energy").unwrap();
            let drift = e.iter().map(|v| (v - e[0]).abs()).fold(0.0, f64::max) / e[0].abs();
            eprintln!(
                "energy {name} N={n} {preset} g={gravity}: E0 = {:.6}, drift = {drift:.2e}, {} \
                 evals",
                e[0], r.stats.rhs_evals
            );
            assert!(drift < 1e-9, "{name} N={n} {preset}: drift {drift:e}");
        }
        let (t8, t5) = (runs[0].column("t").unwrap(), runs[1].column("t").unwrap());
        assert_eq!(t8.len(), t5.len());
        for col in ["theta1", "theta2"] {
            let (a8, a5) = (runs[0].column(col).unwrap(), runs[1].column(col).unwrap());
            // Over t ≤ 1 only: with two or more modes this large motion is chaotic (the two
            // solutions separate by a factor of ~600 per 2 time units after t = 2, measured).
            let worst = a8
                .iter()
                .zip(&a5)
                .zip(&t8)
                .filter(|(_, t)| **t <= 1.0)
                .map(|((p, q), _)| (p - q).abs())
                .fold(0.0, f64::max);
            assert!(
                worst < 1e-7,
                "{col}: dop853 vs dopri5 differ by {worst:e} deg"
            );
        }
        let r = &runs[0];
        // The arm really moved (the test is not trivially satisfied).
        let th2 = r.column("theta2").unwrap();
        let span = th2.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v))
            - th2.iter().fold(f64::INFINITY, |m, v| m.min(*v));
        assert!(span > 10.0, "theta2 span {span} deg");
    }
}

fn fit_slope(xs: &[f64], ys: &[f64]) -> f64 {
    let lx: Vec<f64> = xs.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = ys.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

/// Nonlinear minus linear response ∝ amplitude². The operating point is θ2 = 60°: at
/// θ2 = 0 the arm is symmetric under reflection, the equations are odd and the leading
/// difference is cubic. Example 3, GRG designed at 60°, elbow impulses 1e-3, 2e-3, 4e-3.
#[test]
fn nonlinearity_is_quadratic_in_amplitude() {
    let s = with(
        &load("example3.toml"),
        &[
            "arm.theta2=60.0",
            "control.design_theta2=60.0",
            "arm.formulation.preset=\"consistent\"",
        ],
    );
    let a = flexarm::study::analyse(&s).unwrap();
    let amps = [1e-3, 2e-3, 4e-3];
    let mut diffs = Vec::new();
    for m in amps {
        let input = Input::Impulse {
            joint: Joint::Elbow,
            magnitude: m,
        };
        let nl = run(
            &a,
            &plan(
                Model::Nonlinear,
                Integrator::Dop853,
                3.0,
                0.01,
                input.clone(),
            ),
        );
        let li = run(
            &a,
            &plan(Model::Linear, Integrator::Exact, 3.0, 0.01, input),
        );
        let (y1, y2) = (nl.column("theta2").unwrap(), li.column("theta2").unwrap());
        let d = y1
            .iter()
            .zip(&y2)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        let peak = y2.iter().map(|v| (v - 60.0).abs()).fold(0.0, f64::max);
        eprintln!("impulse {m:e}: peak {peak:.4} deg, |nl - lin| max {d:.3e} deg");
        diffs.push(d);
    }
    let slope = fit_slope(&amps, &diffs);
    eprintln!("log-log slope {slope:.4}");
    assert!((slope - 2.0).abs() < 0.1, "slope {slope}");
}

/// RK4 on the linear model against the matrix exponential: the error at t = 1 falls as dt⁴.
/// Example 3, GRG (ω = 4, ζ = 0.7), elbow impulse 0.01; dt = 1e-3 … 1.25e-4 (the −1362
/// pole needs dt < 2.0e-3).
#[test]
fn rk4_is_fourth_order_against_the_exponential() {
    let a = flexarm::study::analyse(&load("example3.toml")).unwrap();
    let input = Input::Impulse {
        joint: Joint::Elbow,
        magnitude: 0.01,
    };
    let exact = run(
        &a,
        &plan(Model::Linear, Integrator::Exact, 1.0, 1e-3, input.clone()),
    );
    let last = |r: &SimResult| r.rows.last().unwrap()[1..1 + 12].to_vec();
    let xe = last(&exact);
    let dts = [1e-3, 5e-4, 2.5e-4, 1.25e-4];
    let errs: Vec<f64> = dts
        .iter()
        .map(|dt| {
            let r = run(
                &a,
                &plan(Model::Linear, Integrator::Rk4, 1.0, *dt, input.clone()),
            );
            assert!((r.rows.last().unwrap()[0] - 1.0).abs() < 1e-12);
            let x = last(&r);
            let e = x
                .iter()
                .zip(&xe)
                .map(|(p, q)| (p - q).powi(2))
                .sum::<f64>()
                .sqrt();
            eprintln!("dt {dt:e}: error {e:.3e}");
            e
        })
        .collect();
    let order = fit_slope(&dts, &errs);
    eprintln!("RK4 order {order:.4}");
    assert!((order - 4.0).abs() < 0.3, "order {order}");
}

/// The RK4 step is refused, with the pole named, when it is unstable for the fastest
/// closed-loop pole (Table 4.6's −1362 of Example 3 at dt = 0.01: h|λ| = 13.6), and the
/// largest stable step it proposes is indeed stable (h|λ| just below 2.785).
#[test]
fn rk4_refuses_an_unstable_step() {
    let a = flexarm::study::analyse(&load("example3.toml")).unwrap();
    let stop = AtomicBool::new(false);
    let p = plan(Model::Nonlinear, Integrator::Rk4, 1.0, 0.01, Input::None);
    match sim::run(&a, &p, &mut |_| {}, &stop) {
        Err(SimError::UnstableStep {
            pole_re,
            pole_im,
            h_lambda,
            dt_max,
            ..
        }) => {
            assert!(
                (pole_re + 1362.2).abs() < 2.0 && pole_im == 0.0,
                "{pole_re} {pole_im}"
            );
            assert!((h_lambda - 13.62).abs() < 0.05);
            assert!(
                dt_max * 1362.2 < 2.786 && dt_max * 1362.2 > 2.77,
                "{dt_max}"
            );
            let ok = plan(Model::Nonlinear, Integrator::Rk4, 0.05, dt_max, Input::None);
            assert!(sim::run(&a, &ok, &mut |_| {}, &stop).is_ok());
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
}

fn w_d(s: &Scenario) -> f64 {
    Scales::of(&s.arm_params().unwrap()).w_d()
}

/// Fig. 5.1 (Example 2, GRG at 0.6 w_c, elbow impulse): θ2 settles into a 2 % band (of its
/// peak excursion) between 2.5 and 4.5 time units 1/w_d; the thesis reads T̄s ≈ 3.5.
#[test]
fn fig5_1_settling_time() {
    let s = load("fig5_1.toml");
    let stop = AtomicBool::new(false);
    let mut last = 0.0;
    let r = flexarm::study::simulate(&s, &SimOptions::default(), &mut |f| last = f, &stop).unwrap();
    assert_eq!(last, 1.0);
    let t: Vec<f64> = r.column("t").unwrap().iter().map(|v| v * w_d(&s)).collect();
    let th2 = r.column("theta2").unwrap();
    let peak = th2.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let ts = settling_time(&t, &th2, 0.0, 0.02 * peak).unwrap();
    let share = r.nonlinear_share_peak().unwrap();
    eprintln!(
        "Fig 5.1: peak theta2 {peak:.3} deg, settling {ts:.3}/w_d (thesis 3.5), nonlinear share {:.2} %",
        100.0 * share
    );
    assert!(peak > 1.0 && peak < 20.0, "peak {peak}");
    assert!((2.5..=4.5).contains(&ts), "settling {ts}");
}

/// Fig. 5.6: the double parabola −15° → +15° in T = 3.5/w_d reaches the final angle within
/// 1 % of the travel by the end of the record (T + 8/w_d).
#[test]
fn fig5_6_double_parabola_reaches_final_angle() {
    let s = load("fig5_6.toml");
    let stop = AtomicBool::new(false);
    let r = flexarm::study::simulate(&s, &SimOptions::default(), &mut |_| {}, &stop).unwrap();
    let th2 = r.column("theta2").unwrap();
    let t = r.column("t").unwrap();
    let end = *th2.last().unwrap();
    let wd = w_d(&s);
    let at_t = |x: f64| th2[t.iter().position(|v| *v * wd >= x).unwrap()];
    let share = r.nonlinear_share_peak().unwrap();
    eprintln!(
        "Fig 5.6: theta2 at T {:.3}, at T + 3.5/w_d {:.3}, at the end {end:.4} deg; \
         overshoot {:.2} %; nonlinear share {:.2} % (thesis ~10 %)",
        at_t(3.5),
        at_t(7.0),
        100.0 * sim::overshoot(&th2, -15.0, 15.0),
        100.0 * share
    );
    assert!((end - 15.0).abs() < 0.01 * 30.0, "end {end}");
    assert!((th2[0] + 15.0).abs() < 1e-9);
}

/// A set cancel flag stops the run at once with `Cancelled`.
#[test]
fn cancel_flag_stops_the_run() {
    let s = load("fig5_1.toml");
    let stop = AtomicBool::new(true);
    let r = flexarm::study::simulate(&s, &SimOptions::default(), &mut |_| {}, &stop);
    assert!(
        matches!(
            r,
            Err(flexarm::study::StudyError::Sim(SimError::Cancelled { .. }))
        ),
        "{r:?}"
    );
}

/// Every shipped Chapter V scenario runs with its own settings, the arm comes back to rest
/// near the operating point (impulses) or the final angle (parabolas), and the torques stay
/// finite. Fig. 5.4a's shoulder settling time sets the duration of a Fig. 5.8 run (GRG at
/// 0.9 w_c, double parabola), whose nonlinear share is compared with the thesis's ~10 %.
#[test]
fn shipped_chapter5_scenarios_run() {
    let stop = AtomicBool::new(false);
    let mut ts_54a = 0.0;
    for (file, signal, target) in [
        ("fig5_4a.toml", "theta1", 0.0),
        ("fig5_5.toml", "theta2", 15.0),
        ("fig5_7.toml", "theta2", 15.0),
        ("fig5_9.toml", "theta2", 0.0),
    ] {
        let s = load(file);
        let r = flexarm::study::simulate(&s, &SimOptions::default(), &mut |_| {}, &stop).unwrap();
        let y = r.column(signal).unwrap();
        let t: Vec<f64> = r.column("t").unwrap().iter().map(|v| v * w_d(&s)).collect();
        let peak = y.iter().map(|v| (v - target).abs()).fold(0.0, f64::max);
        let band = if target == 0.0 {
            0.02 * peak
        } else {
            0.02 * 30.0
        };
        let ts = settling_time(&t, &y, target, band);
        eprintln!(
            "{file}: {signal} peak deviation {peak:.3} deg, 2 % settling {ts:?}/w_d, \
             nonlinear share {:.2} %, {} steps",
            100.0 * r.nonlinear_share_peak().unwrap_or(0.0),
            r.stats.steps
        );
        assert!(ts.is_some(), "{file} did not settle");
        if file == "fig5_4a.toml" {
            ts_54a = ts.unwrap_or(0.0);
        }
    }
    // Fig. 5.8: GRG at 0.9 w_c tracking the parabola in the settling time of Fig. 5.4a.
    let s = load("fig5_6.toml");
    let wd = w_d(&s);
    let om = 0.9 * 3.516 * wd;
    let s = with(
        &s,
        &[
            &format!("control.omega=[{om}, {om}]"),
            &format!("simulation.input.duration={}", ts_54a / wd),
            "simulation.dt=1.0e-5",
        ],
    );
    let r = flexarm::study::simulate(&s, &SimOptions::default(), &mut |_| {}, &stop).unwrap();
    let share = r.nonlinear_share_peak().unwrap();
    eprintln!(
        "Fig 5.8 (T = {ts_54a:.3}/w_d): nonlinear share {:.2} % (thesis ~10 %)",
        100.0 * share
    );
    assert!(share > 0.005 && share < 0.3, "share {share}");
}

/// Not a timed assertion: prints right-hand-side evaluations per second of the nonlinear
/// model (Example 2, 2 modes per link, Fig. 5.1's RK4 run) for the report.
#[test]
fn rhs_throughput_report() {
    let s = load("fig5_1.toml");
    let stop = AtomicBool::new(false);
    let t0 = std::time::Instant::now();
    let r = flexarm::study::simulate(&s, &SimOptions::default(), &mut |_| {}, &stop).unwrap();
    let secs = t0.elapsed().as_secs_f64();
    eprintln!(
        "{} RHS evaluations in {secs:.3} s (outputs included): {:.0} per second",
        r.stats.rhs_evals,
        r.stats.rhs_evals as f64 / secs
    );
    assert_eq!(r.stats.rhs_evals, 4 * r.stats.steps);
}
