//! `linalg::eigenvalues_in` makes no heap allocation once its workspace is sized.

use super::allocations;
use flexarm::design::grg::rigid_gains;
use flexarm::linalg::{self, EigenWorkspace, eigenvalues_in};
use flexarm::model::arm::twolink::TwoLink;
use flexarm::scenario::{AngleFeedback, Scenario};
use nalgebra::DMatrix;
use std::path::Path;

/// Example 3's closed loop A + B K (GRG at ω = 4, ζ = 0.7) with `n` modes per link.
fn closed_loop(n: usize) -> DMatrix<f64> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/example3.toml");
    let s = Scenario::load(&path).expect("example3.toml loads");
    let s = s
        .with_sets(&[format!("arm.modes_per_link={n}")])
        .expect("modes override is valid");
    let arm = TwoLink::new(s.arm_params().expect("valid arm"));
    let lin = arm.linearize(0.0, 0.0).expect("linearize");
    let k = rigid_gains(
        &arm,
        [4.0, 4.0],
        [0.7, 0.7],
        0.0,
        false,
        AngleFeedback::Flexible,
    );
    &lin.a + &lin.b * &k
}

#[test]
fn workspace_entry_point_does_not_allocate() {
    let mut seed = 1u64;
    let random = DMatrix::from_fn(20, 20, |_, _| {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    });
    // Open loop too: its double eigenvalue at 0 takes other paths through the iteration.
    let open = {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/example3.toml");
        let arm = TwoLink::new(Scenario::load(&path).unwrap().arm_params().unwrap());
        arm.linearize(0.0, 0.0).unwrap().a
    };
    for a in [closed_loop(2), closed_loop(8), open, random] {
        let n = a.nrows();
        let mut ws = EigenWorkspace::new(n);
        let mut out = Vec::with_capacity(n);
        eigenvalues_in(&mut ws, &a, &mut out).expect("warm-up");
        let (count, result) = allocations(|| eigenvalues_in(&mut ws, &a, &mut out));
        result.expect("eigenvalues");
        assert_eq!(count, 0, "{n}x{n}: {count} allocations");
        assert_eq!(out, linalg::eigenvalues(&a).unwrap(), "{n}x{n}");
        // The convenience function allocates its result only.
        let (count, _) = allocations(|| linalg::eigenvalues(&a));
        assert_eq!(
            count, 1,
            "{n}x{n}: linalg::eigenvalues made {count} allocations"
        );
    }
}
