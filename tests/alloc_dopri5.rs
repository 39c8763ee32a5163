//! `sim::dopri5::integrate` makes no heap allocation once its work space exists (issue 7):
//! a counting global allocator around `std::alloc::System`, counting on this test's thread
//! only, sees zero allocations while a 12-state linear system is integrated over 1000 output
//! intervals.

use flexarm::sim::dopri5::{Dopri5Options, Dopri5Work, integrate};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::convert::Infallible;
use std::sync::atomic::{AtomicU64, Ordering};

/// `System`, counting allocations and reallocations made while `COUNTING` is set.
struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTING.with(Cell::get) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: every call is forwarded unchanged to `System`; the counter only reads a
// const-initialized thread-local `Cell<bool>` (no allocation, no destructor).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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

    COUNTING.with(|c| c.set(true));
    let result = integrate(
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
    );
    COUNTING.with(|c| c.set(false));
    let allocations = ALLOCATIONS.load(Ordering::Relaxed);

    let stats = result.unwrap();
    assert_eq!(outputs, 1001, "t0, 999 interior points, t_end");
    assert_eq!(steps, stats.accepted);
    assert!(stats.accepted > 100, "{stats:?}");
    assert!(checksum.is_finite());
    assert_eq!(allocations, 0, "allocations during integrate ({stats:?})");
}
