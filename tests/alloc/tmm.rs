//! Issue 7: one evaluation of the transfer-matrix search function (`Beam::characteristic`,
//! the unit of work of every root search) does not touch the heap. A counting global
//! allocator wraps `std::alloc::System` and counts per thread, so other tests running in
//! parallel do not interfere.

use super::allocations;
use flexarm::model::beam::taper::{Discretization, LinearTaper};
use flexarm::model::beam::tmm::{Beam, Boundary, RootKind};

/// Girvin's Method-2 taper (benches/beam.rs) at `ne` elements.
fn taper(ne: usize, boundary: Boundary) -> Beam {
    LinearTaper {
        length: 40.0,
        base_width: 0.75,
        tip_width: 0.25,
        height: 1.0,
        youngs_modulus: 1e7,
        density: 9.55e-2,
    }
    .beam(ne, Discretization::HalfEnd, boundary)
    .expect("valid taper")
}

/// Zero allocations per evaluation after a warm-up call, for every root kind, tapered and
/// uniform chains, with point elements, at frequencies with one and with many pieces per
/// element (rad/s).
#[test]
fn characteristic_does_not_allocate() {
    let beams = [
        taper(10, Boundary::PinnedFree),
        taper(80, Boundary::PinnedFree),
        taper(80, Boundary::ClampedFree),
        Beam::uniform(2.0, 1.5, 3.0, 50, Boundary::PinnedFree)
            .and_then(|b| b.with_point_elements(0.3, 0.2, 0.01))
            .expect("valid beam"),
    ];
    let kinds = [RootKind::Poles, RootKind::Zeros, RootKind::CollocatedZeros];
    for beam in &beams {
        for kind in kinds {
            for value in [0.5, 100.0, 5e3, 1e6] {
                let warm = beam.characteristic(kind, value);
                let (count, again) = allocations(|| beam.characteristic(kind, value));
                assert_eq!(
                    count,
                    0,
                    "{kind} at {value} rad/s, {} elements",
                    beam.elements().len()
                );
                assert_eq!(warm.to_bits(), again.to_bits());
            }
        }
    }
}
