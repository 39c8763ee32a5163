//! `sim::dopri5::integrate` makes no heap allocation once its work space exists (issue 7):
//! a counting global allocator around `std::alloc::System`, counting on this test's thread
//! only, sees zero allocations while a 12-state linear system is integrated over 1000 output
//! intervals.

use super::allocations;
use flexarm::sim::dopri5::{Dopri5Options, Dopri5Work, integrate};
use std::convert::Infallible;

const N: usize = 12;

#[test]
fn integrate_does_not_allocate() {
    // x' = A x: six damped oscillators with frequencies 1..6, coupled in a chain.
    let mut a = [[0.0; N]; N];
    for m in 0..N / 2 {
        let (p, v) = (2 * m, 2 * m + 1);
        let w = (m + 1) as f64;
        a[p][v] = 1.0;
        a[v][p] = -w * w;
        a[v][v] = -0.05 * w;
        if p + 2 < N {
            a[v][p + 2] = 0.1;
        }
    }
    let mut f = |_t: f64, x: &[f64], dx: &mut [f64]| -> Result<(), Infallible> {
        for (row, d) in a.iter().zip(dx.iter_mut()) {
            *d = row.iter().zip(x).map(|(r, x)| r * x).sum();
        }
        Ok(())
    };
    let x0: Vec<f64> = (0..N).map(|i| 1.0 / (i + 1) as f64).collect();
    let opts = Dopri5Options {
        rtol: 1e-9,
        atol: 1e-12,
        ..Dopri5Options::default()
    };
    let mut work = Dopri5Work::new(N);
    let (mut outputs, mut steps, mut checksum) = (0_u64, 0_u64, 0.0);

    let (allocations, result) = allocations(|| {
        integrate(
            &mut f,
            0.0,
            &x0,
            20.0,
            0.02,
            &opts,
            &mut work,
            &mut |_t, x| {
                outputs += 1;
                checksum += x[0];
            },
            &mut |_t, x| {
                steps += 1;
                x.iter().all(|v| v.is_finite())
            },
        )
    });

    let stats = result.unwrap();
    assert_eq!(outputs, 1001, "t0, 999 interior points, t_end");
    assert_eq!(steps, stats.accepted);
    assert!(stats.accepted > 100, "{stats:?}");
    assert!(checksum.is_finite());
    assert_eq!(allocations, 0, "allocations during integrate ({stats:?})");
}
