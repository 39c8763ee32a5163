//! GRG root locus of Example 3 (scenarios/example3.toml) over 1000 ω values in [1, 8], ζ = 0.7:
//! the library's `sweep_key` (for a controller key: model once, then the key set in place,
//! GRG gains and closed-loop eigenvalues per point, with the dominant-pole rows) against a
//! direct loop (the same work without the scenario), the two halves of the direct loop on
//! their own, and the general path (an arm key: scenario rebuilt and re-analysed per point).
//! Issue 7 target: ≤ 10 ms on one core; Python/numpy: 200-270 ms.
//! Run: `cargo bench --bench locus`.

use divan::{Bencher, black_box};
use flexarm::design::grg::rigid_gains;
use flexarm::linalg::eigenvalues;
use flexarm::model::arm::twolink::TwoLink;
use flexarm::scenario::{AngleFeedback, Scenario};
use flexarm::study::sweep::{linspace, sweep_key};
use std::path::Path;
use std::sync::atomic::AtomicBool;

fn main() {
    divan::main()
}

const POINTS: usize = 1000;

fn example3() -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/example3.toml");
    Scenario::load(&path).expect("example3.toml loads")
}

/// Library sweep: `sweep_key(control.omega)` over 1000 ω (the controller fast path).
#[divan::bench(sample_count = 20)]
fn sweep_key_1000(bencher: Bencher) {
    let s = example3();
    let omegas = linspace(1.0, 8.0, POINTS);
    let cancel = AtomicBool::new(false);
    bencher.bench_local(|| {
        sweep_key(&s, "control.omega", &omegas, &mut |_, _| {}, &cancel).expect("sweep")
    });
}

/// Direct loop: TwoLink and linearization once, then `rigid_gains` + eigenvalues(A + BK) per ω.
#[divan::bench(sample_count = 50)]
fn direct_1000(bencher: Bencher) {
    let arm = TwoLink::new(example3().arm_params().expect("params"));
    let lin = arm.linearize(0.0, 0.0).expect("linearize");
    let omegas = linspace(1.0, 8.0, POINTS);
    bencher.bench_local(|| {
        let mut worst = f64::NEG_INFINITY;
        for &w in &omegas {
            let k = rigid_gains(
                &arm,
                [w, w],
                [0.7, 0.7],
                0.0,
                false,
                AngleFeedback::Flexible,
            );
            let poles = eigenvalues(&(&lin.a + &lin.b * k)).expect("eigen");
            worst = worst.max(poles.iter().fold(f64::NEG_INFINITY, |m, p| m.max(p.re)));
        }
        worst
    });
}

/// Direct loop's first half: `rigid_gains` only, 1000 ω.
#[divan::bench(sample_count = 50)]
fn gains_only_1000(bencher: Bencher) {
    let arm = TwoLink::new(example3().arm_params().expect("params"));
    let omegas = linspace(1.0, 8.0, POINTS);
    bencher.bench_local(|| {
        for &w in &omegas {
            black_box(rigid_gains(
                &arm,
                [w, w],
                [0.7, 0.7],
                0.0,
                false,
                AngleFeedback::Flexible,
            ));
        }
    });
}

/// Direct loop's second half: A + BK and its 12x12 eigenvalues only (gains precomputed), 1000 ω.
#[divan::bench(sample_count = 50)]
fn eigen_only_1000(bencher: Bencher) {
    let arm = TwoLink::new(example3().arm_params().expect("params"));
    let lin = arm.linearize(0.0, 0.0).expect("linearize");
    let gains: Vec<_> = linspace(1.0, 8.0, POINTS)
        .into_iter()
        .map(|w| {
            rigid_gains(
                &arm,
                [w, w],
                [0.7, 0.7],
                0.0,
                false,
                AngleFeedback::Flexible,
            )
        })
        .collect();
    bencher.bench_local(|| {
        for k in &gains {
            black_box(eigenvalues(&(&lin.a + &lin.b * k)).expect("eigen"));
        }
    });
}

/// One point of the library path: `Scenario::with_overrides` of `control.omega` (parse + validate).
#[divan::bench]
fn override_one(bencher: Bencher) {
    let s = example3();
    let set = ["control.omega=4.5".to_string()];
    bencher.bench_local(|| black_box(&s).with_sets(&set).expect("override"));
}

/// General path: `sweep_key(arm.links[1].ei)` over 100 values (TOML override, validation
/// and a full `ArmAnalysis` per point), per 100 points.
#[divan::bench(sample_count = 20)]
fn sweep_key_arm_100(bencher: Bencher) {
    let s = example3();
    let values = linspace(0.5, 2.0, 100);
    let cancel = AtomicBool::new(false);
    bencher.bench_local(|| {
        sweep_key(&s, "arm.links[1].ei", &values, &mut |_, _| {}, &cancel).expect("sweep")
    });
}
