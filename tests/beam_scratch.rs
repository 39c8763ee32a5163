use flexarm::model::taper::*;
use flexarm::model::tmm::*;
use std::time::Instant;
fn tapb3() -> Beam {
    let rows = [
        (2.222222, 0.0716250, 0.0351563),
        (4.444444, 0.0663194, 0.0279082),
        (4.444444, 0.0610139, 0.0217318),
        (4.444444, 0.0557083, 0.0165413),
        (4.444444, 0.0504028, 0.0122510),
        (4.444444, 0.0450972, 0.00877522),
        (4.444444, 0.0397917, 0.00602816),
        (4.444444, 0.0344861, 0.00392411),
        (4.444444, 0.0291806, 0.00237733),
        (2.222222, 0.0238750, 0.00130208),
    ];
    Beam::new(
        rows.iter()
            .map(|&(l, m, i)| Element {
                length: l,
                mass_per_length: m,
                ei: i * 1e7,
            })
            .collect(),
        Boundary::PinnedFree,
    )
    .unwrap()
}
fn time<T>(label: &str, reps: usize, f: impl Fn() -> T) {
    let t = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(f());
    }
    println!(
        "{label}: {:.3} ms",
        t.elapsed().as_secs_f64() * 1e3 / reps as f64
    );
}
#[test]
fn timing() {
    let b = tapb3();
    time("TAPB3 zeros [1,400] + poles [1,300]", 50, || {
        (b.zeros(1.0, 400.0).unwrap(), b.poles(1.0, 300.0).unwrap())
    });
    time("TAPB3 20 zeros + 20 poles", 20, || {
        (b.zeros(1.0, 6700.0).unwrap(), b.poles(1.0, 3650.0).unwrap())
    });
    let t = LinearTaper {
        length: 40.0,
        base_width: 0.75,
        tip_width: 0.25,
        height: 1.0,
        youngs_modulus: 1e7,
        density: 9.55e-2,
    };
    let b80 = t
        .beam(80, Discretization::HalfEnd, Boundary::PinnedFree)
        .unwrap();
    time("80-el taper 5 zeros + 5 poles", 20, || {
        (
            b80.zeros(1.0, 420.0).unwrap(),
            b80.poles(1.0, 300.0).unwrap(),
        )
    });
    time("80-el taper 20 zeros + 20 poles", 10, || {
        (
            b80.zeros(1.0, 7000.0).unwrap(),
            b80.poles(1.0, 3700.0).unwrap(),
        )
    });
    let mu = 9.55e-2 * 0.5;
    let ei = 1e7 * 0.125 / 12.0;
    let u = Beam::uniform(40.0, mu, ei, 10_000, Boundary::PinnedFree).unwrap();
    let p = u.poles(1.0, 1.0e4).unwrap();
    let z = u.zeros(1.0, 1.5e4).unwrap();
    println!(
        "10k: {} poles {} zeros, evals {} {}",
        p.count, z.count, p.evaluations, z.evaluations
    );
    time("10k uniform 20+ poles [1,1e4]", 3, || {
        u.poles(1.0, 1.0e4).unwrap()
    });
    time("10k uniform 20+ zeros [1,1.5e4]", 3, || {
        u.zeros(1.0, 1.5e4).unwrap()
    });
    let tt = t
        .beam(10_000, Discretization::HalfEnd, Boundary::PinnedFree)
        .unwrap();
    time("10k taper 20 poles", 3, || tt.poles(1.0, 3700.0).unwrap());
    time("10k taper 20 zeros", 3, || tt.zeros(1.0, 7000.0).unwrap());
    let pr = b80.poles(1.0, 300.0).unwrap();
    time("80-el mode shapes x5 (9 interior)", 20, || {
        b80.mode_shapes(&pr, 9).unwrap()
    });
}
