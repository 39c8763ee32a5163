//! A 10⁵-point GRG sweep of Example 3 (scenarios/example3.toml, ω in [1, 8], ζ = 0.7; per ω:
//! `rigid_gains` and the 12x12 closed-loop eigenvalues, largest real part kept) on one core
//! and on all cores with rayon `par_chunks` (each chunk with its own model clone).
//! Issue 7 target: speed-up ≥ 1.8x on 2 cores (ratio of the two medians).
//! Run: `cargo bench --bench parallel`.

use divan::Bencher;
use flexarm::design::grg::rigid_gains;
use flexarm::linalg::eigenvalues;
use flexarm::model::arm::twolink::{Linear, TwoLink};
use flexarm::scenario::{AngleFeedback, Scenario};
use flexarm::study::sweep::linspace;
use rayon::prelude::*;
use std::path::Path;
use std::time::Instant;

fn main() {
    if std::env::args().any(|a| a == "--bench") {
        report_utilization();
    }
    divan::main()
}

/// This process's user + system CPU time [s] (Linux /proc/self/stat, 100 ticks per second).
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the parenthesized command name: state is field 3, utime 14, stime 15.
    let rest = stat.rsplit_once(')').map(|(_, r)| r).unwrap_or("");
    let f: Vec<f64> = rest
        .split_whitespace()
        .map(|x| x.parse().unwrap_or(0.0))
        .collect();
    f.get(11)
        .zip(f.get(12))
        .map(|(u, s)| (u + s) / 100.0)
        .unwrap_or(f64::NAN)
}

/// One run of each mode: wall time, CPU time and their ratio (cores actually obtained), and
/// the load average (other processes competing for the cores).
fn report_utilization() {
    let (arm, lin, omegas) = setup();
    let mut out = vec![0.0; POINTS];
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    eprintln!(
        "rayon threads: {}; load average: {}",
        rayon::current_num_threads(),
        load.trim()
    );
    for (name, parallel) in [("one_core", false), ("all_cores", true)] {
        let (c0, t0) = (cpu_seconds(), Instant::now());
        if parallel {
            par_sweep(&arm, &lin, &omegas, &mut out);
        } else {
            sweep(&arm, &lin, &omegas, &mut out);
        }
        let (wall, cpu) = (t0.elapsed().as_secs_f64(), cpu_seconds() - c0);
        eprintln!(
            "{name:>9}: wall {wall:.3} s, CPU {cpu:.2} s, CPU/wall {:.2}",
            cpu / wall
        );
    }
}

const POINTS: usize = 100_000;
const CHUNK: usize = 1000;

fn setup() -> (TwoLink, Linear, Vec<f64>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/example3.toml");
    let s = Scenario::load(&path).expect("example3.toml loads");
    let arm = TwoLink::new(s.arm_params().expect("params"));
    let lin = arm.linearize(0.0, 0.0).expect("linearize");
    (arm, lin, linspace(1.0, 8.0, POINTS))
}

/// Largest closed-loop real part at each ω of `omegas`, written to `out`.
fn sweep(arm: &TwoLink, lin: &Linear, omegas: &[f64], out: &mut [f64]) {
    for (w, o) in omegas.iter().zip(out) {
        let k = rigid_gains(
            arm,
            [*w, *w],
            [0.7, 0.7],
            0.0,
            false,
            AngleFeedback::Flexible,
        );
        let poles = eigenvalues(&(&lin.a + &lin.b * k)).expect("eigen");
        *o = poles.iter().fold(f64::NEG_INFINITY, |m, p| m.max(p.re));
    }
}

/// The sweep over rayon `par_chunks` of `CHUNK` ω, a model clone per chunk.
fn par_sweep(arm: &TwoLink, lin: &Linear, omegas: &[f64], out: &mut [f64]) {
    out.par_chunks_mut(CHUNK)
        .zip(omegas.par_chunks(CHUNK))
        .for_each(|(o, w)| {
            let (arm, lin) = (arm.clone(), lin.clone());
            sweep(&arm, &lin, w, o);
        });
}

/// One core: the 10⁵-point direct GRG sweep in a plain loop.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn one_core(bencher: Bencher) {
    let (arm, lin, omegas) = setup();
    let mut out = vec![0.0; POINTS];
    bencher.bench_local(|| sweep(&arm, &lin, &omegas, &mut out));
}

/// All cores: the same sweep with rayon `par_chunks` of 1000 ω, a model clone per chunk.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn all_cores(bencher: Bencher) {
    let (arm, lin, omegas) = setup();
    let mut out = vec![0.0; POINTS];
    bencher.bench_local(|| par_sweep(&arm, &lin, &omegas, &mut out));
}
