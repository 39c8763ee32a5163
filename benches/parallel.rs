//! A 10⁵-point GRG sweep of Example 3 (scenarios/example3.toml, ω in [1, 8], ζ = 0.7; per ω:
//! `rigid_gains` and the 12x12 closed-loop eigenvalues, largest real part kept) on one core
//! and on all cores with rayon `par_chunks` (each chunk with its own model clone).
//! Issue 7 target: speed-up ≥ 1.8x on 2 cores (ratio of the two medians).
//! Run: `cargo bench --bench parallel`.

use divan::Bencher;
use flexarm::design::grg::rigid_gains;
use flexarm::design::sweep::linspace;
use flexarm::linalg::eigenvalues;
use flexarm::model::twolink::{Linear, TwoLink};
use flexarm::scenario::{AngleFeedback, Scenario};
use rayon::prelude::*;
use std::path::Path;

fn main() {
    divan::main()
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
    eprintln!("rayon threads: {}", rayon::current_num_threads());
    bencher.bench_local(|| {
        out.par_chunks_mut(CHUNK)
            .zip(omegas.par_chunks(CHUNK))
            .for_each(|(o, w)| {
                let (arm, lin) = (arm.clone(), lin.clone());
                sweep(&arm, &lin, w, o);
            });
    });
}
