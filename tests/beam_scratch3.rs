use flexarm::model::taper::*;
use flexarm::model::tmm::*;
#[test]
fn appd() {
    let t = LinearTaper {
        length: 40.0,
        base_width: 0.6,
        tip_width: 0.3,
        height: 1.0,
        youngs_modulus: 1e7,
        density: 9.55e-2,
    };
    let b = t
        .beam(20, Discretization::HalfEnd, Boundary::PinnedPinned)
        .unwrap();
    let p = b.poles(1.0, 100.0).unwrap();
    for &w in &p.roots[..2] {
        let m = b.mode_shape(w, 0).unwrap();
        let v0 = m.points[0].shear;
        for (i, q) in m.points.iter().enumerate() {
            if i < 3 || i > 18 {
                println!(
                    "w={w:.5} node {i} x={:.3}: {:.7e} {:.7e} {:.7e} {:.7e}",
                    q.x,
                    q.displacement / v0,
                    q.slope / v0,
                    q.moment / v0,
                    q.shear / v0
                );
            }
        }
    }
}
