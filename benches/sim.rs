//! Nonlinear simulation of Example 3 (scenarios/example3.toml, GRG ω = 4, ζ = 0.7, 2 modes per
//! link) for 10 time units from θ1 = θ2 = 10° at rest: RK4 at dt = 1e-4 and Dopri5 / Dop853
//! at rtol 1e-10 (output every 1e-4 and every 1e-2), and one right-hand-side evaluation
//! (torque law + `Eom::accelerations`) with its parts. Before the benchmarks, each simulation
//! is run once and its right-hand-side evaluations per second are printed to stderr, with the
//! heap allocations of one evaluation (a counting global allocator: one relaxed atomic add per
//! allocation). Issue 7 target: ≥ 2·10⁶ evaluations/s at 2 modes; Python/numpy: Dop853 ~7 s
//! for ~14k evaluations.
//! Run: `cargo bench --bench sim`.

use divan::{Bencher, black_box};
use flexarm::scenario::Scenario;
use flexarm::sim::control::Control;
use flexarm::sim::{Eom, SimOptions};
use flexarm::study::simulate;
use std::alloc::{GlobalAlloc, Layout, System};
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

fn main() {
    if std::env::args().any(|a| a == "--bench") {
        report_rates();
    }
    divan::main()
}

/// Example 3 at `n` modes per link with a 10-unit unforced simulation from θ1 = θ2 = 10°,
/// RK4 step or adaptive output interval `dt` (a `[simulation]` table appended to the file).
fn scenario(n: usize, integrator: &str, dt: f64) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/example3.toml");
    let text = std::fs::read_to_string(&path).expect("example3.toml reads");
    // The mode count is set in the text: the initial state's length depends on it, and
    // the scenario is checked as a whole when it is read.
    let text = text.replacen("modes_per_link = 2", &format!("modes_per_link = {n}"), 1);
    let mut state = vec!["0.0"; 4 * n + 4];
    state[0] = "10.0";
    state[1] = "10.0";
    let text = format!(
        "{text}\n[simulation]\nt_end = 10.0\ndt = {dt:?}\nintegrator = \"{integrator}\"\n\
         rtol = 1.0e-10\n\n[simulation.input]\nkind = \"initial\"\nstate = [{}]\n",
        state.join(", ")
    );
    Scenario::from_toml_str(&text, "example3 + [simulation]").expect("scenario parses")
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

/// Print right-hand-side evaluations per second of each integrator (one run each), and the
/// heap allocations of one right-hand-side evaluation.
fn report_rates() {
    for (integrator, dt) in [
        ("rk4", 1e-4),
        ("dopri5", 1e-4),
        ("dop853", 1e-4),
        ("dopri5", 1e-2),
        ("dop853", 1e-2),
    ] {
        let s = scenario(2, integrator, dt);
        let t0 = Instant::now();
        let evals = run(&s);
        let secs = t0.elapsed().as_secs_f64();
        eprintln!(
            "{integrator:>6} dt {dt:.0e}: {evals:>8} RHS evaluations in {secs:.3} s = \
             {:.3e} evaluations/s",
            evals as f64 / secs
        );
    }
    for n in [2, 8] {
        let (eom, control) = model(n);
        let (xi, xi_dot) = state(n);
        let x: Vec<f64> = xi.iter().chain(&xi_dot).copied().collect();
        let mut acc = vec![0.0; xi.len()];
        let mut work = eom.work();
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        let tau = control.torque(&eom.arm, 0.0, &x);
        black_box(eom.accelerations_into(&mut work, &xi, &xi_dot, tau, &mut acc));
        let rhs = ALLOCATIONS.load(Ordering::Relaxed) - before;
        eprintln!("N = {n}: {rhs} heap allocations per RHS evaluation");
    }
}

/// Heap allocations so far (counted by [`Counting`]).
static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

/// The system allocator, counting allocations (one relaxed atomic add each).
struct Counting;

// SAFETY: forwards every call unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// RK4, dt = 1e-4, 10 time units (100,000 steps, 400,000 RHS evaluations), whole `simulate`.
#[divan::bench(sample_count = 5, sample_size = 1)]
fn rk4_dt_1e4(bencher: Bencher) {
    let s = scenario(2, "rk4", 1e-4);
    bencher.bench_local(|| run(black_box(&s)));
}

/// Dopri5 at rtol 1e-10 (atol 1e-12), output interval `dt` (each interval restarts the
/// integrator), 10 time units, whole `simulate`.
#[divan::bench(args = [1e-4, 1e-2], sample_count = 3, sample_size = 1)]
fn dopri5_rtol_1e10(bencher: Bencher, dt: f64) {
    let s = scenario(2, "dopri5", dt);
    bencher.bench_local(|| run(black_box(&s)));
}

/// Dop853 at rtol 1e-10 (atol 1e-12), output interval `dt` (each interval restarts the
/// integrator), 10 time units, whole `simulate`.
#[divan::bench(args = [1e-4, 1e-2], sample_count = 3, sample_size = 1)]
fn dop853_rtol_1e10(bencher: Bencher, dt: f64) {
    let s = scenario(2, "dop853", dt);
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
    let a = flexarm::study::analyse(&scenario(n, "rk4", 1e-4)).expect("analysis");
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

/// One RHS evaluation as `sim::run` does it: torque law, `Eom::accelerations_into`, into dx.
#[divan::bench(args = [2, 8])]
fn rhs(bencher: Bencher, n: usize) {
    let (eom, control) = model(n);
    let (xi, xi_dot) = state(n);
    let x: Vec<f64> = xi.iter().chain(&xi_dot).copied().collect();
    let dof = xi.len();
    let mut dx = vec![0.0; x.len()];
    let mut work = eom.work();
    bencher.bench_local(|| {
        let x = black_box(&x);
        let tau = control.torque(&eom.arm, 0.0, x);
        let (dpos, dvel) = dx.split_at_mut(dof);
        dpos.copy_from_slice(&x[dof..]);
        assert!(eom.accelerations_into(&mut work, &x[..dof], &x[dof..], tau, dvel));
        black_box(&dx);
    });
}

/// RHS part: the velocity terms h(ξ, ξ̇) and C(z) (one dual pass over z, `velocity_terms_into`).
#[divan::bench(args = [2, 8])]
fn velocity_terms(bencher: Bencher, n: usize) {
    let (eom, _) = model(n);
    let (xi, xi_dot) = state(n);
    let mut h = vec![0.0; xi.len()];
    bencher.bench_local(|| eom.velocity_terms_into(black_box(&xi), black_box(&xi_dot), &mut h));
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

/// Example 3 under the consistent preset with the kinetic energy `ke` at `n` modes, unforced.
fn consistent_eom(n: usize, ke: &str) -> Eom {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/example3.toml");
    let s = Scenario::load(&path)
        .and_then(|s| {
            s.with_sets(&[
                format!("arm.modes_per_link={n}"),
                "arm.formulation.preset=consistent".into(),
                format!("arm.formulation.kinetic_energy={ke}"),
            ])
        })
        .expect("scenario");
    Eom::new(flexarm::model::arm::twolink::TwoLink::new(
        s.arm_params().expect("arm"),
    ))
}

/// One unforced RHS evaluation (`Eom::accelerations_into`) with the exact foreshortened
/// kinetic energy (`full`, Kane's method over the links' Gauss points on top of the basis form).
#[divan::bench(args = [2, 8])]
fn rhs_full(bencher: Bencher, n: usize) {
    let eom = consistent_eom(n, "full");
    let (xi, xi_dot) = state(n);
    let mut acc = vec![0.0; xi.len()];
    let mut work = eom.work();
    bencher.bench_local(|| {
        assert!(eom.accelerations_into(&mut work, black_box(&xi), &xi_dot, [0.0; 2], &mut acc));
    });
}

/// The same without the foreshortening (`no-foreshortening`: the basis form alone).
#[divan::bench(args = [2, 8])]
fn rhs_no_foreshortening(bencher: Bencher, n: usize) {
    let eom = consistent_eom(n, "no-foreshortening");
    let (xi, xi_dot) = state(n);
    let mut acc = vec![0.0; xi.len()];
    let mut work = eom.work();
    bencher.bench_local(|| {
        assert!(eom.accelerations_into(&mut work, black_box(&xi), &xi_dot, [0.0; 2], &mut acc));
    });
}
