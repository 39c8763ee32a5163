use flexarm::model::tmm::*;
fn tapb3() -> Beam {
    let rows = [
        (2.222222, 0.0716250, 0.0351563), (4.444444, 0.0663194, 0.0279082), (4.444444, 0.0610139, 0.0217318),
        (4.444444, 0.0557083, 0.0165413), (4.444444, 0.0504028, 0.0122510), (4.444444, 0.0450972, 0.00877522),
        (4.444444, 0.0397917, 0.00602816), (4.444444, 0.0344861, 0.00392411), (4.444444, 0.0291806, 0.00237733),
        (2.222222, 0.0238750, 0.00130208),
    ];
    Beam::new(rows.iter().map(|&(l, m, i)| Element { length: l, mass_per_length: m, ei: i * 1e7 }).collect(), Boundary::PinnedFree).unwrap()
}
#[test]
fn dump() {
    let b = tapb3();
    let z = b.zeros(1.0, 12000.0).unwrap();
    let p = b.poles(1.0, 8000.0).unwrap();
    println!("Z {:?}", z.roots);
    println!("P {:?}", p.roots);
    println!("counts {} {} evals {} {}", z.count, p.count, z.evaluations, p.evaluations);
}
