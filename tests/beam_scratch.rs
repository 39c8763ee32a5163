use flexarm::model::tmm::*;

fn tapb3() -> Vec<Element> {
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
    rows.iter()
        .map(|&(l, m, i)| Element {
            length: l,
            mass_per_length: m,
            ei: i * 1e7,
        })
        .collect()
}

#[test]
fn scratch() {
    let mu = 9.55e-2 * 0.5;
    let ei = 1e7 * 0.5f64.powi(3) / 12.0;
    for n in [1usize, 20] {
        let b = Beam::uniform(40.0, mu, ei, n, Boundary::PinnedFree).unwrap();
        let p = b.poles(1.0, 300.0).unwrap();
        let z = b.zeros(1.0, 450.0).unwrap();
        println!("uniform n={n} poles {:?} evals {}", p.roots, p.evaluations);
        println!("uniform n={n} zeros {:?} evals {}", z.roots, z.evaluations);
    }
    let b = Beam::new(tapb3(), Boundary::PinnedFree).unwrap();
    let p = b.poles(1.0, 300.0).unwrap();
    let z = b.zeros(1.0, 400.0).unwrap();
    println!("tapb3 poles {:?}", p.roots);
    println!("tapb3 zeros {:?}", z.roots);
    let c = b.collocated_zeros(1.0, 300.0).unwrap();
    println!("tapb3 colloc {:?}", c.roots);
}

use flexarm::model::taper::*;
#[test]
fn scratch2() {
    let t = LinearTaper {
        length: 40.0,
        base_width: 0.75,
        tip_width: 0.25,
        height: 1.0,
        youngs_modulus: 1e7,
        density: 9.55e-2,
    };
    let b = t
        .beam(10, Discretization::HalfEnd, Boundary::PinnedFree)
        .unwrap();
    println!("exact tapb3 poles {:?}", b.poles(1.0, 300.0).unwrap().roots);
    println!("exact tapb3 zeros {:?}", b.zeros(1.0, 400.0).unwrap().roots);
    println!("iy {}", t.base_inertia());
    let bw = tip_width_for_inertia(764.05, 40.0, 0.6, 1.0, 9.55e-2).unwrap();
    println!("B for A=.6: {bw}");
    for bb in [0.3, bw] {
        let t = LinearTaper {
            base_width: 0.6,
            tip_width: bb,
            ..t
        };
        let b = t
            .beam(20, Discretization::HalfEnd, Boundary::PinnedPinned)
            .unwrap();
        println!("pp B={bb} {:?}", b.poles(1.0, 100.0).unwrap().roots);
        let b = t
            .beam(20, Discretization::HalfEnd, Boundary::PinnedFree)
            .unwrap();
        println!(
            "pf B={bb} {:?} {:?}",
            b.poles(1.0, 300.0).unwrap().roots,
            b.zeros(1.0, 400.0).unwrap().roots
        );
    }
    for (m, name) in [
        (Discretization::Equal, "M1"),
        (Discretization::HalfEnd, "M2"),
    ] {
        for ne in [3usize, 5, 10, 20, 40, 80] {
            let b = t.beam(ne, m, Boundary::PinnedFree).unwrap();
            let p: Vec<String> = b
                .poles(1.0, 300.0)
                .unwrap()
                .roots
                .iter()
                .map(|x| format!("{x:.4}"))
                .collect();
            let z: Vec<String> = b
                .zeros(1.0, 420.0)
                .unwrap()
                .roots
                .iter()
                .map(|x| format!("{x:.4}"))
                .collect();
            println!("{name} NE={ne} z {z:?} p {p:?}");
        }
    }
}

use flexarm::model::beam_modes::*;
#[test]
fn scratch3() {
    let mu = 9.55e-2 * 0.5;
    let ei = 1e7 * 0.5f64.powi(3) / 12.0;
    for (jh, mt) in [(0.0, 0.0), (5.0, 0.5)] {
        let m = AssumedModes {
            length: 40.0,
            mass_per_length: mu,
            ei,
            hub_inertia: jh,
            tip_mass: mt,
            tip_inertia: 0.0,
            modes: 1,
        };
        let c = zero_convergence(&m, 10, 5).unwrap();
        println!("ref {:?}", c.reference);
        for r in &c.rows {
            println!(
                "N={} {:?}",
                r.modes,
                r.relative_errors
                    .iter()
                    .map(|e| format!("{e:.2e}"))
                    .collect::<Vec<_>>()
            );
        }
        let m8 = AssumedModes { modes: 8, ..m };
        println!("am poles {:?}", m8.natural_frequencies().unwrap());
        let b = m.beam().unwrap();
        println!("tmm poles {:?}", b.poles(1.0, 300.0).unwrap().roots);
    }
}
