//! Issue 11, "Memory: a simulation of 10⁸ samples with `--every 10⁴` streams in under
//! 50 MB peak", measured, not timed: a global allocator counts the bytes live at once
//! (its own binary, so that no other test's allocations mix in; the two tests here take
//! turns). The run is the cheapest model (the linear arm stepped by its matrix exponential,
//! one mode per link) of tests/fixtures/edge/sim_stream_1e8.toml, streamed through
//! `flexarm::cli::sim::stream_csv` into a writer that only counts; kept in memory its
//! states alone would be 1e8 × 8 × 8 B = 6.4 GB. A sweep streams the same way.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// `System`, counting the bytes live and their peak.
struct Peak;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(bytes: usize) {
    let now = LIVE.fetch_add(bytes, Ordering::Relaxed) + bytes;
    PEAK.fetch_max(now, Ordering::Relaxed);
}

// SAFETY: every call is forwarded unchanged to `System`; counting touches no memory of
// the allocation.
unsafe impl GlobalAlloc for Peak {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        grew(layout.size());
        // SAFETY: the caller's contract for `alloc` is passed on to `System`.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        grew(layout.size());
        // SAFETY: as for `alloc`.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        grew(new_size);
        // SAFETY: `ptr` and `layout` come from this allocator, that is from `System`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        // SAFETY: `ptr` and `layout` come from this allocator, that is from `System`.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Peak = Peak;

/// The tests of this binary take turns, so that each peak is its own.
static TURN: Mutex<()> = Mutex::new(());

/// The most bytes live at once during `f`, above those live before it.
fn peak_of<T>(f: impl FnOnce() -> T) -> (usize, T) {
    let before = LIVE.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    let v = f();
    (PEAK.load(Ordering::Relaxed) - before, v)
}

/// Counts lines and bytes, keeps nothing (the last line is kept to check it).
#[derive(Default)]
struct Counter {
    bytes: u64,
    lines: u64,
    last: Vec<u8>,
    at_line_start: bool,
}

impl std::io::Write for Counter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        for &b in buf {
            if self.at_line_start {
                self.last.clear();
                self.at_line_start = false;
            }
            if b == b'\n' {
                self.lines += 1;
                self.at_line_start = true;
            } else if self.last.len() < 4096 {
                self.last.push(b);
            }
        }
        self.bytes += buf.len() as u64;
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

const MB: usize = 1 << 20;

/// VmHWM of this process (its peak resident memory), where /proc tells it.
fn vm_hwm_kb() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

#[test]
fn a_1e8_sample_simulation_streams_in_under_50_mb() {
    use flexarm::cli::sim::{SimArgs, load, stream_csv};
    use flexarm::cli::stream::Output;
    let _turn = TURN.lock().unwrap_or_else(|e| e.into_inner());
    let a = SimArgs {
        scenario: concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/fixtures/edge/sim_stream_1e8.toml"
        )
        .into(),
        format: flexarm::cli::Format::Csv,
        out: None,
        sets: Vec::new(),
        plot: None,
        model: None,
        integrator: None,
        every: 10_000,
    };
    let never = AtomicBool::new(false);
    let mut sink = Counter {
        at_line_start: true,
        ..Counter::default()
    };
    let (peak, stats) = peak_of(|| {
        let input = load(&a).unwrap();
        stream_csv(
            &input,
            a.every,
            &mut Output::new(&mut sink, "<counter>", false),
            &never,
        )
        .unwrap()
    });
    // 1e8 steps of dt = 0.01 to t_end = 1e6: 1e8 + 1 samples, of which 0, 1e4, …, 1e8.
    assert_eq!(stats.steps, 100_000_000);
    assert_eq!(sink.lines, 1 + 10_001);
    let last = String::from_utf8(sink.last.clone()).unwrap();
    let t: f64 = last.split(',').next().unwrap().parse().unwrap();
    assert!((t - 1e6).abs() <= 1e-9 * 1e6, "{last}");
    eprintln!(
        "1e8 samples, every 1e4: {} rows, {} bytes written, peak heap {} KB, VmHWM {:?} KB",
        sink.lines,
        sink.bytes,
        peak / 1024,
        vm_hwm_kb()
    );
    assert!(peak < 50 * MB, "peak heap {peak} bytes");
    if let Some(kb) = vm_hwm_kb() {
        assert!(kb < 50 * 1024, "VmHWM {kb} kB");
    }
}

/// A sweep streams too: 20,000 points of a GRG locus written point by point hold no more
/// than the rows of one point (their CSV alone is ~5 MB; kept as a table, tens of MB).
#[test]
fn a_sweep_streams_its_points() {
    use flexarm::cli::Format;
    use flexarm::cli::design::{SweepRange, sweep_to};
    use flexarm::cli::stream::Output;
    let _turn = TURN.lock().unwrap_or_else(|e| e.into_inner());
    let path = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/example3.toml"
    ));
    let input = flexarm::cli::load(path, &[]).unwrap();
    let range = SweepRange {
        param: "control.omega",
        from: 1.0,
        to: 8.0,
        steps: 20_000,
    };
    let never = AtomicBool::new(false);
    for format in [Format::Csv, Format::Json] {
        let mut sink = Counter {
            at_line_start: true,
            ..Counter::default()
        };
        let (peak, ()) = peak_of(|| {
            sweep_to(
                &input,
                &range,
                format,
                &mut Output::new(&mut sink, "<counter>", false),
                &never,
            )
            .unwrap()
        });
        eprintln!(
            "sweep of 20000 points ({format:?}): {} bytes, peak heap {} KB",
            sink.bytes,
            peak / 1024
        );
        assert!(sink.bytes > 4_000_000, "{} bytes", sink.bytes);
        assert!(
            peak < MB,
            "peak heap {peak} bytes for {} bytes written",
            sink.bytes
        );
    }
}
