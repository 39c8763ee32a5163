//! Issue 11, the beam side: bounded work, cancellation, no crash, nothing non-finite.
//!
//! - Each input of tests/fixtures/edge/beam_*.toml is refused by `check` and by `beam`
//!   with exit 2 and the same located message (file:line:col: key: reason); nothing is
//!   printed on stdout (so no non-finite number either).
//! - The root search and the taper design stop with `BeamError::Cancelled` when their flag
//!   is set, before the call or from another thread while a search far too long to finish
//!   runs (the assertion is on the result, never on the time).
//! - The Girvin (1992) TAPB3 reference values still come out through the cancellable
//!   scenario path (thesis sec. 3.3.3; zeros 3 and 4 as corrected in notes/errata.md).

mod common;
use common::flexarm;

use flexarm::model::beam::taper::{DesignSpec, Discretization, design_for_zero_ratio_with_cancel};
use flexarm::model::beam::tmm::{BeamError, RootKind};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// (fixture, key, line, column, words the reason must contain).
const REFUSED: &[(&str, &str, usize, usize, &str)] = &[
    (
        "beam_taper_elements_i64_max.toml",
        "beam.taper.elements",
        16,
        12,
        "limits.elements",
    ),
    (
        "beam_taper_elements_2pow32.toml",
        "beam.taper.elements",
        16,
        12,
        "needs 4294967297 beam elements",
    ),
    (
        "beam_elements_over_limit.toml",
        "beam.elements",
        12,
        1,
        "needs 3 beam elements, more than limits.elements = 2",
    ),
    (
        "beam_search_poles_1e9.toml",
        "beam.search.poles.to",
        20,
        28,
        "limits.root_intervals",
    ),
    (
        "beam_taper_length_tiny.toml",
        "beam.taper",
        9,
        1,
        "out of floating-point range",
    ),
    (
        "beam_taper_ei_overflow.toml",
        "beam.taper",
        9,
        1,
        "ei must be finite and > 0 (got inf)",
    ),
    (
        "beam_element_ei_overflow.toml",
        "beam.elements[0].youngs_modulus",
        13,
        18,
        "ei = area_moment * youngs_modulus = inf",
    ),
    (
        "beam_element_phase_overflow.toml",
        "beam.elements[0]",
        9,
        1,
        "wave-phase coefficient",
    ),
    (
        "beam_tip_mass_huge.toml",
        "beam.tip_mass",
        8,
        12,
        "out of floating-point range",
    ),
];

/// Every beam_*.toml of tests/fixtures/edge is listed above (so none is left unchecked).
#[test]
fn every_beam_fixture_is_listed() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/edge");
    let mut found: Vec<String> = std::fs::read_dir(&dir)
        .expect("tests/fixtures/edge exists")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("beam_") && n.ends_with(".toml"))
        .collect();
    found.sort();
    let mut listed: Vec<String> = REFUSED.iter().map(|r| r.0.to_string()).collect();
    listed.sort();
    assert_eq!(found, listed);
}

/// `check` and `beam` refuse each fixture at load: exit 2, located, nothing on stdout.
#[test]
fn edge_inputs_are_refused_at_load_located() {
    for &(name, key, line, col, reason) in REFUSED {
        let path = format!("tests/fixtures/edge/{name}");
        let prefix = format!("flexarm: {path}:{line}:{col}: {key}: ");
        let mut messages = Vec::new();
        for command in ["check", "beam"] {
            let (code, out, err) = flexarm(&[command, &path]);
            let first = err.lines().next().unwrap_or("").to_string();
            assert_eq!(code, 2, "{command} {name}: exit {code}, stderr {first:?}");
            assert!(
                first.starts_with(&prefix),
                "{command} {name}: {first:?} does not start {prefix:?}"
            );
            assert!(first.contains(reason), "{command} {name}: {first:?}");
            assert!(out.is_empty(), "{command} {name} printed {out:?}");
            messages.push(first);
        }
        assert_eq!(messages[0], messages[1], "{name}: check and beam differ");
    }
}

/// The same search with the limit raised past its count is accepted by `check` (the count
/// is what is refused, not the range), and `--set` lowers the limit for a normal search.
#[test]
fn the_root_search_limit_is_a_scenario_value() {
    let (code, _, err) = flexarm(&[
        "check",
        "tests/fixtures/edge/beam_search_poles_1e9.toml",
        "--set",
        "limits.root_intervals=2e9",
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = flexarm(&[
        "beam",
        "scenarios/girvin_tapb3.toml",
        "--set",
        "limits.root_intervals=10",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("limits.root_intervals = 10"), "{err}");
}

/// `taper` refuses a count of elements beyond the default limit before allocating
/// (exit 2), and a taper length of 1e-300 is an error, never a non-finite number.
#[test]
fn taper_command_bounds_and_finite() {
    let base = [
        "taper",
        "--youngs-modulus",
        "1e7",
        "--density",
        "9.55e-2",
        "--iy",
        "2.0",
        "--base-width",
        "0.75",
    ];
    let mut args = base.to_vec();
    args.extend(["--length", "40", "--elements", "4294967297"]);
    let (code, out, err) = flexarm(&args);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--elements"), "{err}");
    assert!(out.is_empty());
    let mut args = base.to_vec();
    args.extend(["--length", "1e-300"]);
    let (code, out, err) = flexarm(&args);
    assert_ne!(code, 0, "{out}");
    assert!(!err.is_empty());
    for bad in ["inf", "NaN"] {
        assert!(!out.contains(bad), "{out}");
    }
}

fn tapb3() -> flexarm::scenario::Resolved {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/girvin_tapb3.toml");
    flexarm::scenario::load(&path, &[])
        .expect("TAPB3 loads")
        .resolved
}

/// A flag set before the call: the search returns Cancelled at once.
#[test]
fn a_search_cancelled_before_it_starts() {
    let r = tapb3();
    let chain = r.beam().expect("a beam");
    let set = AtomicBool::new(true);
    let got = chain
        .beam
        .roots_with_cancel(RootKind::Poles, 1.0, 300.0, &set);
    assert_eq!(got, Err(BeamError::Cancelled));
    let got = flexarm::beam::analyze_with_cancel(chain, &set).map(|_| ());
    assert_eq!(got.err(), Some(BeamError::Cancelled));
}

/// A search far too long to finish (TAPB3's poles to 1e9 rad/s, over 10^9 intervals of
/// work) is stopped from another thread: the result is Cancelled.
#[test]
fn a_running_search_is_cancelled_from_another_thread() {
    let r = tapb3();
    let beam = r.beam().expect("a beam").beam.clone();
    assert!(beam.search_work(RootKind::Poles, 1.0, 1e9) > 1e9);
    let flag = Arc::new(AtomicBool::new(false));
    let f = flag.clone();
    let worker = std::thread::spawn(move || beam.roots_with_cancel(RootKind::Poles, 1.0, 1e9, &f));
    std::thread::sleep(std::time::Duration::from_millis(200));
    flag.store(true, Ordering::Relaxed);
    let got = worker.join().expect("the search thread does not panic");
    assert_eq!(got, Err(BeamError::Cancelled));
}

/// The normalized-zero design (Girvin 4.4.1) polls the flag too.
#[test]
fn the_taper_design_is_cancelled() {
    let spec = DesignSpec {
        zero_pole_ratio: 0.9,
        first_pole: 15.0,
        base_inertia: 2.0,
        length: 40.0,
        youngs_modulus: 1e7,
        density: 9.55e-2,
        elements: 20,
        discretization: Discretization::HalfEnd,
        r_min: 1.0,
        r_max: 10.0,
    };
    let got = design_for_zero_ratio_with_cancel(&spec, &AtomicBool::new(true));
    assert_eq!(got, Err(BeamError::Cancelled));
}

/// The workbench's beam job stops with the job's flag (Esc) as a typed error.
#[cfg(feature = "tui")]
#[test]
fn the_workbench_beam_job_is_cancelled() {
    use flexarm::tui::error::TuiError;
    use flexarm::tui::worker::{Job, run_job};
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/girvin_tapb3.toml");
    let scenario = flexarm::scenario::load(&path, &[]).expect("loads").scenario;
    let job = Job::Beam { scenario };
    let got = run_job(&job, &mut |_| {}, &AtomicBool::new(true));
    assert!(
        matches!(got, Err(TuiError::Beam(BeamError::Cancelled))),
        "{got:?}"
    );
}

/// Girvin 1992 sec. 3.3.3 (TAPB3): poles and zeros through the cancellable scenario path,
/// to half a unit of the last printed digit; zeros 3 and 4 are the corrected 133.0155 and
/// 243.3522 of notes/errata.md (the thesis's own minor loses digits there).
#[test]
fn tapb3_reference_values_hold() {
    let r = tapb3();
    let a = flexarm::beam::analyze_with_cancel(r.beam().expect("a beam"), &AtomicBool::new(false))
        .expect("searches");
    let poles = [15.89005, 46.03420, 92.90369, 156.6368, 237.3849];
    let zeros = [13.64394, 56.61593, 133.0155, 243.3522, 388.1950];
    let half = |x: f64| 0.5 * 10f64.powi(x.log10().floor() as i32 - 6) + 1e-9;
    for (k, want) in poles.iter().enumerate() {
        let got = a.poles.roots[k];
        assert!(
            (got - want).abs() <= half(*want),
            "pole {k}: {got} vs {want}"
        );
    }
    let z = &a.zeros.as_ref().expect("pinned-free has zeros").roots;
    for (k, want) in zeros.iter().enumerate() {
        let got = z[k];
        assert!(
            (got - want).abs() <= half(*want),
            "zero {k}: {got} vs {want}"
        );
    }
}
