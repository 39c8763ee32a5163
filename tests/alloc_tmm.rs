//! Issue 7: one evaluation of the transfer-matrix search function (`Beam::characteristic`,
//! the unit of work of every root search) does not touch the heap. A counting global
//! allocator wraps `std::alloc::System` and counts per thread, so other tests running in
//! parallel do not interfere.

use flexarm::model::taper::{Discretization, LinearTaper};
use flexarm::model::tmm::{Beam, Boundary, RootKind};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn bump() {
    // `try_with`: the slot may already be gone while a thread shuts down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is forwarded unchanged to `System`; the counter is a const-initialized
// thread-local Cell, which itself never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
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

/// Heap allocations (alloc, alloc_zeroed, realloc) made by `f` on this thread.
fn allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = ALLOCATIONS.with(Cell::get);
    let r = f();
    (ALLOCATIONS.with(Cell::get) - before, r)
}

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

/// The counter sees allocations (the test above is not vacuous).
#[test]
fn counter_counts() {
    let (count, v) = allocations(|| vec![1.0f64; 16]);
    assert!(count >= 1, "{count}");
    drop(v);
}
