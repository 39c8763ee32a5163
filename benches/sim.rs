//! Nonlinear simulation of Example 3 (scenarios/example3.toml, GRG ω = 4, ζ = 0.7, 2 modes per
//! link) for 10 time units from θ1 = θ2 = 10° at rest: RK4 at dt = 1e-4 and Dopri5 / Dop853 at
//! rtol 1e-10, and one right-hand-side evaluation (torque law + `Eom::accelerations`) with its
//! parts. Before the benchmarks, each simulation is run once and its right-hand-side
//! evaluations per second are printed to stderr. Issue 7 target: ≥ 2·10⁶ evaluations/s at
//! 2 modes; Python/numpy: Dop853 ~7 s for ~14k evaluations.
//! Run: `cargo bench --bench sim`.

use divan::{Bencher, black_box};
use flexarm::analysis::ArmAnalysis;
use flexarm::scenario::Scenario;
use flexarm::sim::control::Control;
use flexarm::sim::{Eom, SimOptions, simulate};
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

fn main() {
    if std::env::args().any(|a| a == "--bench") {
        report_rates();
    }
    divan::main()
}

/// Example 3 at `n` modes per link with a 10-unit unforced simulation from θ1 = θ2 = 10°.
fn scenario(n: usize, integrator: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/example3.toml");
    let s = Scenario::load(&path).expect("example3.toml loads");
    let mut state = vec![0.0; 4 * n + 4];
    state[0] = 10.0;
    state[1] = 10.0;
    let state: Vec<String> = state.iter().map(|v| format!("{v:?}")).collect();
    s.with_overrides(&[
        format!("arm.modes_per_link={n}"),
        "simulation.t_end=10.0".into(),
        "simulation.dt=1.0e-4".into(),
        format!("simulation.integrator=\"{integrator}\""),
        "simulation.rtol=1.0e-10".into(),
        "simulation.input.kind=\"initial\"".into(),
        format!("simulation.input.state=[{}]", state.join(", ")),
    ])
    .expect("simulation overrides are valid")
}

/// One simulation; returns its right-hand-side evaluation count.
fn run(s: &Scenario) -> u64 {
    let r = simulate(
        s,
        &SimOptions::default(),
        &mut |_| {},
        &AtomicBool::new(false),
    )
    .expect("simulation runs");
    r.stats.rhs_evals
}

/// Print right-hand-side evaluations per second of each integrator (one run each).
fn report_rates() {
    for integrator in ["rk4", "dopri5", "dop853"] {
        let s = scenario(2, integrator);
        let t0 = Instant::now();
        let evals = run(&s);
        let dt = t0.elapsed().as_secs_f64();
        eprintln!(
            "{integrator:>6}: {evals} RHS evaluations in {dt:.3} s = {:.3e} evaluations/s",
            evals as f64 / dt
        );
    }
}

/// RK4, dt = 1e-4, 10 time units (100,000 steps, 400,000 RHS evaluations), whole `simulate`.
#[divan::bench(sample_count = 5, sample_size = 1)]
fn rk4_dt_1e4(bencher: Bencher) {
    let s = scenario(2, "rk4");
    bencher.bench_local(|| run(black_box(&s)));
}

/// Dopri5 at rtol 1e-10 (atol 1e-12), output every 1e-4, 10 time units, whole `simulate`.
#[divan::bench(sample_count = 5, sample_size = 1)]
fn dopri5_rtol_1e10(bencher: Bencher) {
    let s = scenario(2, "dopri5");
    bencher.bench_local(|| run(black_box(&s)));
}

/// Dop853 at rtol 1e-10 (atol 1e-12), output every 1e-4, 10 time units, whole `simulate`.
#[divan::bench(sample_count = 5, sample_size = 1)]
fn dop853_rtol_1e10(bencher: Bencher) {
    let s = scenario(2, "dop853");
    bencher.bench_local(|| run(black_box(&s)));
}

/// A moving state of `n` modes per link: (ξ, ξ̇) with every entry nonzero.
fn state(n: usize) -> (Vec<f64>, Vec<f64>) {
    let dof = 2 * n + 2;
    let xi = (0..dof)
        .map(|i| if i < 2 { 0.1 } else { 1e-3 / i as f64 })
        .collect();
    let xi_dot = (0..dof)
        .map(|i| if i < 2 { -0.3 } else { 1e-2 / i as f64 })
        .collect();
    (xi, xi_dot)
}

/// The simulator's model and torque law for Example 3 at `n` modes.
fn model(n: usize) -> (Eom, Control) {
    let a = ArmAnalysis::new(&scenario(n, "rk4")).expect("analysis");
    let dof = a.arm.dof();
    let control = Control {
        gains: a.gains.clone(),
        op: vec![0.0; dof],
        parabola: None,
        step: [0.0; 2],
        limit: None,
        gravity_feedforward: false,
    };
    (Eom::new(a.arm), control)
}

/// One RHS evaluation as `sim::run` does it: torque law, `Eom::accelerations`, copy into dx.
#[divan::bench(args = [2, 8])]
fn rhs(bencher: Bencher, n: usize) {
    let (eom, control) = model(n);
    let (xi, xi_dot) = state(n);
    let x: Vec<f64> = xi.iter().chain(&xi_dot).copied().collect();
    let dof = xi.len();
    let mut dx = vec![0.0; x.len()];
    bencher.bench_local(|| {
        let x = black_box(&x);
        let tau = control.torque(&eom.arm, 0.0, x);
        let a = eom.accelerations(&x[..dof], &x[dof..], tau).expect("M > 0");
        dx[..dof].copy_from_slice(&x[dof..]);
        dx[dof..].copy_from_slice(a.acc.as_slice());
        black_box(&dx);
    });
}

/// RHS part: the velocity terms h(ξ, ξ̇) (2N + 2 dual-number mass-matrix assemblies).
#[divan::bench(args = [2, 8])]
fn velocity_terms(bencher: Bencher, n: usize) {
    let (eom, _) = model(n);
    let (xi, xi_dot) = state(n);
    bencher.bench_local(|| eom.velocity_terms(black_box(&xi), black_box(&xi_dot)));
}

/// RHS part: one f64 mass-matrix assembly M(ξ) (`TwoLink::mass_matrix`).
#[divan::bench(args = [2, 8])]
fn mass_matrix(bencher: Bencher, n: usize) {
    let (eom, _) = model(n);
    let (xi, _) = state(n);
    bencher.bench_local(|| eom.mass_matrix(black_box(&xi)));
}

/// RHS part: Cholesky factorization of M and one solve ((2N + 2) square, nalgebra).
#[divan::bench(args = [2, 8])]
fn cholesky_solve(bencher: Bencher, n: usize) {
    let (eom, _) = model(n);
    let (xi, xi_dot) = state(n);
    let m = eom.mass_matrix(&xi);
    let f = nalgebra::DVector::from_column_slice(&xi_dot);
    bencher.bench_local(|| {
        black_box(&m)
            .clone()
            .cholesky()
            .expect("M > 0")
            .solve(black_box(&f))
    });
}

/// RHS part: the torque law u = K (x − x_op) (`Control::torque`).
#[divan::bench(args = [2, 8])]
fn torque(bencher: Bencher, n: usize) {
    let (eom, control) = model(n);
    let (xi, xi_dot) = state(n);
    let x: Vec<f64> = xi.iter().chain(&xi_dot).copied().collect();
    bencher.bench_local(|| control.torque(&eom.arm, 0.0, black_box(&x)));
}
