use flexarm::model::tmm::*;
#[test]
fn probe() {
    let mu = 9.55e-2 * 0.5;
    let ei = 1e7 * 0.125 / 12.0;
    let iy = mu * 40f64.powi(3) / 3.0;
    let b = Beam::uniform(40.0, mu, ei, 5, Boundary::PinnedFree)
        .unwrap()
        .with_point_elements(0.0, 0.0, 1e6 * iy)
        .unwrap();
    let edges = [0.0, 3000.0];
    for w in edges.chunks(2) {
        let z = b.zeros(w[0], w[1]).unwrap();
        println!(
            "[{}, {}] from {:.4}: {} zeros off {}",
            w[0], w[1], z.from, z.count, z.off_axis
        );
    }
    for s in [0.003, 0.01, 0.03, 0.1, 0.3, 1.0] {
        println!("f({s}) = {:e}", b.characteristic(RootKind::Zeros, s));
    }
}
