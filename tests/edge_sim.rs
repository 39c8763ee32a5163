//! Issue 11, bounded and streamed simulations and sweeps: every case of the issue with its
//! exact input (tests/fixtures/edge/sim_*.toml), run through the binary for exit codes and
//! messages and in-process (`flexarm::cli::sim`) for the rows. Expected values come from
//! the grid's arithmetic (t_end / dt, ⌈n / N⌉ + 1), the f64 format's round trip, the
//! conservation of energy of the undamped linear arm, and the limits' documented defaults.

mod common;
use common::flexarm;
use flexarm::cli::sim::{SimArgs, load, run_every, stream_csv};
use flexarm::cli::stream::Output;
use flexarm::cli::{CliError, Format};
use flexarm::sim::SimError;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

fn fixture(name: &str) -> String {
    format!("tests/fixtures/edge/{name}.toml")
}

fn args(path: &str, format: Format, every: u64, sets: &[&str]) -> SimArgs {
    SimArgs {
        scenario: PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(path),
        format,
        out: None,
        sets: sets.iter().map(|s| s.to_string()).collect(),
        plot: None,
        model: None,
        integrator: None,
        every,
    }
}

/// The CSV of a run, streamed in-process into memory.
#[allow(
    clippy::result_large_err,
    reason = "the CLI's own error type, matched by the tests"
)]
fn csv(a: &SimArgs) -> Result<String, CliError> {
    let input = load(a)?;
    let mut buf = Vec::new();
    let never = AtomicBool::new(false);
    stream_csv(
        &input,
        a.every,
        &mut Output::new(&mut buf, "<test>", false),
        &never,
    )?;
    Ok(String::from_utf8(buf).unwrap())
}

/// Refused at load, exit 2, located at `key` in the file, naming the limit and its flag.
fn assert_refused(file: &str, key: &str, count: &str) {
    let (code, out, err) = flexarm(&["simulate", &fixture(file)]);
    assert_eq!(code, 2, "{file}: {err}");
    assert!(out.is_empty(), "{file}: wrote {} bytes", out.len());
    let at = format!("flexarm: {}:", fixture(file));
    assert!(err.starts_with(&at), "{err}");
    for want in [
        &format!(": {key}: needs {count} integration steps"),
        "more than limits.steps = 100000000 allows",
        "--set limits.steps=N",
    ] {
        assert!(err.contains(want), "{file}: {err} lacks {want}");
    }
    // And `check` says the same (it runs the same resolve step).
    let (code, _, check) = flexarm(&["check", &fixture(file)]);
    assert_eq!((code, check), (2, err));
}

#[test]
fn t_end_1e9_is_refused_at_t_end() {
    assert_refused("sim_t_end_1e9", "simulation.t_end", "100000000000");
}

#[test]
fn dt_1e_9_is_refused_at_dt() {
    assert_refused("sim_dt_1e-9", "simulation.dt", "10000000000");
}

#[test]
fn t_end_1e308_is_refused_as_unbounded() {
    assert_refused(
        "sim_t_end_1e308",
        "simulation.t_end",
        "an unbounded number of",
    );
}

/// Raising the limit is what the message says: the same file with `--set limits.steps`
/// loads (it is not run: 1e11 steps).
#[test]
fn raising_limits_steps_admits_the_run() {
    let a = args(
        &fixture("sim_t_end_1e9"),
        Format::Csv,
        1,
        &["limits.steps=1e11"],
    );
    assert!(load(&a).is_ok());
}

/// An impulse of 1e300: exit 1 at t = 0 naming the overflowing column; the CSV holds the
/// header only, and no format prints a NaN or an infinity.
#[test]
fn impulse_1e300_stops_with_a_typed_error() {
    for format in ["csv", "json", "text"] {
        let (code, out, err) = flexarm(&[
            "simulate",
            &fixture("sim_impulse_1e300"),
            "--format",
            format,
        ]);
        assert_eq!(code, 1, "{format}: {err}");
        assert!(
            err.contains("is not finite at t = 0") && err.contains("simulation.input"),
            "{err}"
        );
        let lower = out.to_lowercase();
        assert!(!lower.contains("nan") && !lower.contains("inf"), "{out}");
        assert!(out.lines().count() <= 1, "{format}: {out}");
    }
    let r = csv(&args(&fixture("sim_impulse_1e300"), Format::Csv, 1, &[]));
    assert!(matches!(
        r,
        Err(CliError::Sim(SimError::NotFinite { t, .. })) if t == 0.0
    ));
}

/// Dopri5 on a stiff run stops within a few thousand steps (not after the budget) with the
/// stiffness message and the alternatives; its time reached is early in the 100 s run.
#[test]
fn dopri5_on_a_stiff_run_fails_fast() {
    let r = csv(&args(&fixture("sim_dopri5_stiff"), Format::Csv, 1, &[]));
    let Err(CliError::Sim(e @ SimError::Stiff { t, needed, .. })) = r else {
        panic!("expected a stiffness stop, got {r:?}");
    };
    assert!(t < 1.0 && needed > 1e6, "{e}");
    let msg = e.to_string();
    for want in ["stiff", "integrator = \"rk4\"", "integrator = \"exact\""] {
        assert!(msg.contains(want), "{msg}");
    }
    let (code, _, err) = flexarm(&["simulate", &fixture("sim_dopri5_stiff")]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("seems to become stiff"), "{err}");
}

/// Rows kept in memory (JSON, text) are bounded by limits.rows at load, located at the key
/// that makes the run long; `--every 2` halves them within the limit; CSV streams and is
/// bounded by limits.steps only.
#[test]
fn rows_kept_in_memory_are_bounded() {
    let file = fixture("sim_rows_json");
    for format in [Format::Json, Format::Text] {
        let e = load(&args(&file, format, 1, &[])).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        let CliError::Scenario(s) = &e else {
            panic!("{e}")
        };
        assert_eq!(s.key, "simulation.dt");
        assert!(s.line > 0, "{e}");
        let msg = e.to_string();
        assert!(
            msg.contains("needs 1500001 output rows kept in memory")
                && msg.contains("--set limits.rows=N"),
            "{msg}"
        );
        // ⌈1.5e6 / 2⌉ + 1 = 750001 rows.
        assert!(load(&args(&file, format, 2, &[])).is_ok());
    }
    assert!(load(&args(&file, Format::Csv, 1, &[])).is_ok());
    let (code, _, err) = flexarm(&["simulate", &file, "--format", "json"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(": simulation.dt: needs 1500001 output rows"),
        "{err}"
    );
}

/// 1e8 steps is exactly the default limit: one more step must be asked for.
#[test]
fn limits_steps_default_is_exactly_1e8_steps() {
    let file = fixture("sim_stream_1e8");
    assert!(load(&args(&file, Format::Csv, 10_000, &[])).is_ok());
    let over = args(&file, Format::Csv, 10_000, &["simulation.t_end=1000000.01"]);
    let e = load(&over).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(
        e.to_string()
            .contains("needs 100000001 integration steps, more than limits.steps = 100000000"),
        "{e}"
    );
    let raised = args(
        &file,
        Format::Csv,
        10_000,
        &["simulation.t_end=1000000.01", "limits.steps=100000001"],
    );
    assert!(load(&raised).is_ok());
}

/// Fig. 5.1 as CSV: fields of at most 24 characters (17 significant digits, sign, point,
/// exponent; they were 5,273 characters without exponents), every one reading back to the
/// f64 of the same run kept in memory, bit for bit; the header is the documented column
/// set.
#[test]
fn csv_fields_are_short_and_round_trip() {
    let file = "scenarios/fig5_1.toml";
    let text = csv(&args(file, Format::Csv, 1, &[])).unwrap();
    let input = load(&args(file, Format::Json, 1, &[])).unwrap();
    let never = AtomicBool::new(false);
    let r = run_every(&input, 1, &never).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert_eq!(
        header,
        "t,theta1,theta2,q11,q12,q21,q22,theta1_dot,theta2_dot,q11_dot,q12_dot,q21_dot,\
         q22_dot,tau1,tau2,tip_x,tip_y,end_point_deflection,energy,h1,h2,nonlinear_share"
    );
    let mut n = 0;
    for (line, row) in lines.zip(&r.rows) {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), row.len());
        for (f, v) in fields.iter().zip(row) {
            assert!(f.len() <= 24, "{f}");
            let back: f64 = f.parse().unwrap();
            assert_eq!(back.to_bits(), (v + 0.0).to_bits(), "{f} vs {v:e}");
        }
        n += 1;
    }
    assert_eq!(n, r.rows.len());
    // t_end / dt = 0.0439407 / 2e-5 = 2197.035: 2198 intervals, the last shorter.
    assert_eq!(n, 2199);
    assert_eq!(r.rows[n - 1][0], 0.0439407);
    // Tiny and huge values are written with exponents.
    let tiny = csv(&args(
        &fixture("sim_stream_1e8"),
        Format::Csv,
        1,
        &["simulation.t_end=0.05", "simulation.input.magnitude=1e-300"],
    ))
    .unwrap();
    assert!(tiny.contains("e-30"), "{tiny}");
    assert!(tiny.lines().all(|l| l.split(',').all(|f| f.len() <= 24)));
}

/// `--every N` keeps rows 0, N, 2N, … and the last: ⌈2198 / 100⌉ + 1 = 23 rows of Fig. 5.1,
/// at multiples of 100 dt and at t_end.
#[test]
fn every_keeps_every_nth_row_and_the_last() {
    let text = csv(&args("scenarios/fig5_1.toml", Format::Csv, 100, &[])).unwrap();
    let t: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(t.len(), 23);
    for (i, ti) in t.iter().take(22).enumerate() {
        assert_eq!(*ti, (100 * i) as f64 * 2e-5);
    }
    assert_eq!(t[22], 0.0439407);
    // A multiple: every 1099 of 2198 intervals keeps 0, 1099, 2198, with nothing added.
    let text = csv(&args("scenarios/fig5_1.toml", Format::Csv, 1099, &[])).unwrap();
    assert_eq!(text.lines().count(), 1 + 3);
    let (code, _, err) = flexarm(&["simulate", "scenarios/fig5_1.toml", "--every", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--every"), "{err}");
}

/// The undamped open-loop linear arm of the 1e8 fixture keeps its energy (the exact
/// exponential is a symplectic map of a conservative system up to round-off) over 1e5
/// steps of a streamed, decimated run.
#[test]
fn streamed_exact_run_conserves_energy() {
    let text = csv(&args(
        &fixture("sim_stream_1e8"),
        Format::Csv,
        1000,
        &["simulation.t_end=1000"],
    ))
    .unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let j = header.iter().position(|h| *h == "energy").unwrap();
    let e: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(j).unwrap().parse().unwrap())
        .collect();
    assert_eq!(e.len(), 101);
    let e0 = e[0];
    assert!(e0 > 0.0);
    for v in &e {
        assert!(((v - e0) / e0).abs() < 1e-9, "{v} vs {e0}");
    }
}

/// A full disk (`> /dev/full`) is exit 1 with the OS's message; a closed pipe (`| head`)
/// is exit 0.
#[test]
fn write_errors_fail_and_closed_pipes_do_not() {
    use std::io::Read;
    use std::process::{Command, Stdio};
    let bin = env!("CARGO_BIN_EXE_flexarm");
    let dir = env!("CARGO_MANIFEST_DIR");
    if let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let out = Command::new(bin)
            .args(["simulate", "scenarios/fig5_1.toml"])
            .current_dir(dir)
            .stdout(full)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.contains("No space left on device"), "{err}");
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = Command::new(bin)
            .args([
                "sweep",
                "scenarios/example3.toml",
                "--param",
                "control.omega",
                "--from",
                "2",
                "--to",
                "6",
                "--steps",
                "5",
                "--format",
                "csv",
            ])
            .current_dir(dir)
            .stdout(full)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.contains("No space left on device"), "{err}");
    }
    // 3 s of Fig. 5.1 is 150,001 rows (55 MB); the reader stops after the first line.
    let mut child = Command::new(bin)
        .args([
            "simulate",
            "scenarios/fig5_1.toml",
            "--set",
            "simulation.t_end=3",
        ])
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdout = child.stdout.take().unwrap();
    let mut first = [0u8; 64];
    stdout.read_exact(&mut first).unwrap();
    drop(stdout);
    let status = child.wait().unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert_eq!(status.code(), Some(0), "{err}");
    assert!(first.starts_with(b"t,theta1,"));
}

/// `--out` is replaced only by a complete run: a run that fails after its header leaves the
/// old file as it was and no temporary file; a complete one replaces it.
#[test]
fn out_file_stays_intact_on_failure() {
    let dir = std::env::temp_dir().join(format!("flexarm-edge-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let target = dir.join("run.csv");
    std::fs::write(&target, "old contents\n").unwrap();
    let t = target.to_str().unwrap();
    let (code, out, err) = flexarm(&["simulate", &fixture("sim_impulse_1e300"), "--out", t]);
    assert_eq!(code, 1, "{err}");
    assert!(out.is_empty());
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "old contents\n");
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(left.len(), 1, "{left:?}");
    let (code, _, err) = flexarm(&[
        "simulate",
        "scenarios/fig5_1.toml",
        "--every",
        "1000",
        "--out",
        t,
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&target).unwrap();
    assert_eq!(text.lines().count(), 1 + 4, "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The cancel flag stops a streamed run promptly with a typed error.
#[test]
fn cancel_flag_stops_a_streamed_run() {
    let input = load(&args(&fixture("sim_stream_1e8"), Format::Csv, 1, &[])).unwrap();
    let mut buf = Vec::new();
    let stop = AtomicBool::new(true);
    let r = stream_csv(
        &input,
        1,
        &mut Output::new(&mut buf, "<test>", false),
        &stop,
    );
    assert!(
        matches!(r, Err(CliError::Sim(SimError::Cancelled { t })) if t == 0.0),
        "{r:?}"
    );
    assert!(buf.len() < 10_000, "{} bytes before stopping", buf.len());
}

/// `sweep --steps 10000000` is refused (exit 2) naming limits.sweep_points and how to raise
/// it; the replaced constant is gone, the limit moves with `--set`.
#[test]
fn sweep_points_are_bounded_by_the_limit() {
    let base = [
        "sweep",
        "scenarios/example3.toml",
        "--param",
        "control.omega",
        "--from",
        "2",
        "--to",
        "6",
    ];
    let mut a = base.to_vec();
    a.extend(["--steps", "10000000"]);
    let (code, out, err) = flexarm(&a);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty());
    assert!(
        err.contains(
            "--steps: needs 10000000 sweep points, more than limits.sweep_points = 1000000"
        ) && err.contains("--set limits.sweep_points=N"),
        "{err}"
    );
    let mut a = base.to_vec();
    a.extend(["--steps", "3", "--set", "limits.sweep_points=2"]);
    let (code, _, err) = flexarm(&a);
    assert_eq!(code, 2, "{err}");
    let mut a = base.to_vec();
    a.extend([
        "--steps",
        "2",
        "--set",
        "limits.sweep_points=2",
        "--format",
        "csv",
    ]);
    let (code, out, err) = flexarm(&a);
    assert_eq!(code, 0, "{err}");
    // Two points of two dominant poles each, under one header.
    assert_eq!(out.lines().count(), 1 + 4, "{out}");
}
