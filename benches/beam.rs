//! Transfer-matrix pole and zero searches of one pinned-free link: Girvin's TAPB3 (10-element
//! Method-2 taper, scenarios/girvin_tapb3.toml), the same taper at 80 and 10,000 elements, and
//! a scaling series NE = 10, 100, 1000, 10000 (poles in [1, 300] rad/s and zeros in [1, 400]:
//! 5 of each). Issue 7 targets: TAPB3 ≤ 0.5 ms, NE = 80 ≤ 1 ms, cost linear in NE, no heap
//! allocation per determinant evaluation;
//! Python/numpy: 170 ms for 5 poles + 5 zeros at NE = 80.
//! Run: `cargo bench --bench beam`.

use divan::{Bencher, black_box};
use flexarm::model::beam::taper::{Discretization, LinearTaper};
use flexarm::model::beam::tmm::{Beam, Boundary, RootKind};
use flexarm::scenario::Scenario;
use std::path::Path;

fn main() {
    if std::env::args().any(|a| a == "--bench") {
        for ne in [10, 80, 100, 1000, 10000] {
            let beam = taper(ne);
            let p = beam.poles(1.0, 300.0).expect("poles");
            let z = beam.zeros(1.0, 400.0).expect("zeros");
            eprintln!(
                "NE = {ne:>5}: {} + {} determinant evaluations for 5 poles + 5 zeros",
                p.evaluations, z.evaluations
            );
        }
    }
    divan::main()
}

/// Girvin's taper: L = 40 in, A = 0.75 in, B = 0.25 in, H = 1 in, E = 1e7 psi.
const TAPER: LinearTaper = LinearTaper {
    length: 40.0,
    base_width: 0.75,
    tip_width: 0.25,
    height: 1.0,
    youngs_modulus: 1e7,
    density: 9.55e-2,
};

fn tapb3() -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/girvin_tapb3.toml");
    Scenario::load(&path).expect("girvin_tapb3.toml loads")
}

/// The Method-2 taper at `ne` elements, pinned-free.
fn taper(ne: usize) -> Beam {
    TAPER
        .beam(ne, Discretization::HalfEnd, Boundary::PinnedFree)
        .expect("valid taper")
}

/// 5 poles in [1, 300] and 5 zeros in [1, 400]; returns the sum of the roots.
fn poles_zeros(beam: &Beam) -> f64 {
    let p = beam.poles(1.0, 300.0).expect("poles");
    let z = beam.zeros(1.0, 400.0).expect("zeros");
    debug_assert_eq!((p.count, z.count), (5, 5));
    p.roots.iter().chain(&z.roots).sum()
}

/// Check once, outside the timing, that a beam has 5 poles and 5 zeros in the ranges.
fn checked(beam: Beam) -> Beam {
    let p = beam.poles(1.0, 300.0).expect("poles");
    let z = beam.zeros(1.0, 400.0).expect("zeros");
    assert_eq!(
        (p.count, z.count),
        (5, 5),
        "poles {:?} zeros {:?}",
        p.roots,
        z.roots
    );
    beam
}

/// TAPB3 through the scenario path: resolve (build the chain), then `beam::analyze` (poles,
/// zeros and collocated zeros).
#[divan::bench]
fn tapb3_analyze(bencher: Bencher) {
    let s = tapb3();
    bencher.bench_local(|| {
        let r = black_box(&s).resolved().expect("resolves");
        flexarm::beam::analyze(r.beam().expect("beam")).expect("analyze")
    });
}

/// TAPB3: 5 poles in [1, 300] + 5 zeros in [1, 400] on the prebuilt 10-element beam.
#[divan::bench]
fn tapb3_poles_zeros(bencher: Bencher) {
    let s = tapb3();
    let r = s.resolved().expect("resolves");
    let beam = checked(r.beam().expect("beam").beam.clone());
    bencher.bench_local(|| poles_zeros(black_box(&beam)));
}

/// 80-element Method-2 taper: 5 poles + 5 zeros (the numpy comparison case).
#[divan::bench]
fn taper80_poles_zeros(bencher: Bencher) {
    let beam = checked(taper(80));
    bencher.bench_local(|| poles_zeros(black_box(&beam)));
}

/// 10,000-element Method-2 taper: 5 poles + 5 zeros.
#[divan::bench(sample_count = 20)]
fn taper10000_poles_zeros(bencher: Bencher) {
    let beam = checked(taper(10_000));
    bencher.bench_local(|| poles_zeros(black_box(&beam)));
}

/// Scaling in NE: 5 poles + 5 zeros of the NE-element taper (time / NE should be flat).
#[divan::bench(args = [10, 100, 1000, 10000], sample_count = 20)]
fn scaling(bencher: Bencher, ne: usize) {
    let beam = checked(taper(ne));
    bencher.bench_local(|| poles_zeros(black_box(&beam)));
}

/// One evaluation of the searched pole determinant at ω = 100 rad/s (the search's unit of
/// work; allocation-free, tests/alloc_tmm.rs).
#[divan::bench(args = [10, 100, 1000, 10000])]
fn characteristic(bencher: Bencher, ne: usize) {
    let beam = taper(ne);
    bencher.bench_local(|| black_box(&beam).characteristic(RootKind::Poles, black_box(100.0)));
}
