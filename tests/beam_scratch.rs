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
    rows.iter().map(|&(l, m, i)| Element { length: l, mass_per_length: m, ei: i * 1e7 }).collect()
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
