//! The binary on fixture files: exit codes, messages, formats, atomic --out, --set.

mod common;
use common::flexarm;

/// Each bad fixture: exit 2 and one plain line `FILE:LINE:COL: KEY: reason`.
#[test]
fn bad_scenarios_exit_2_with_line_and_key() {
    let cases = [
        ("unknown_key.toml", ":5:1: arm.mods: unknown field `mods`"),
        (
            "wrong_type.toml",
            ":8:6: arm.links[0].ei: invalid type: string \"stiff\"",
        ),
        (
            "negative_length.toml",
            ":11:10: arm.links[1].length: must be > 0 (got -0.5)",
        ),
        (
            "inner_ge_outer.toml",
            ":15:18: arm.links[1].inner_diameter: must be smaller",
        ),
        (
            "nan_value.toml",
            ":6:11: arm.gravity: must be a finite number (got NaN)",
        ),
        ("not_toml.toml", ":3:5: (file): unclosed table"),
    ];
    for (file, want) in cases {
        let path = format!("tests/fixtures/bad/{file}");
        let (code, out, err) = flexarm(&["check", &path]);
        assert_eq!(code, 2, "{file}: {err}");
        assert!(out.is_empty());
        assert!(err.contains(&format!("{path}{want}")), "{file}: {err}");
        assert_eq!(
            err.trim().lines().count(),
            1,
            "{file}: one line, no backtrace: {err}"
        );
    }
}

#[test]
fn missing_file_and_bad_set_exit_2() {
    let (code, _, err) = flexarm(&["poles", "no/such/file.toml"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read"));
    let (code, _, err) = flexarm(&[
        "poles",
        "scenarios/example3.toml",
        "--set",
        "arm.links[1].ei=-3",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("arm.links[1].ei: must be > 0 (got -3)"),
        "{err}"
    );
}

/// The default closed loop of Example 3 is Table 4.6's; `--set` changes it; JSON and CSV
/// carry the same numbers as the text.
#[test]
fn poles_formats_and_overrides() {
    let (code, out, _) = flexarm(&["poles", "scenarios/example3.toml", "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["loop"], "closed");
    assert_eq!(v["units"], "nondimensional");
    let poles = v["poles"].as_array().unwrap();
    assert_eq!(poles.len(), 12);
    // Table 4.6's fastest real pole, −1362 (errata: the rest of Table 4.6 to 3 digits).
    let last = &poles[11];
    assert!((last["re"].as_f64().unwrap() + 1362.17).abs() < 0.01);
    assert_eq!(poles[0]["index"], 1);
    assert!(poles[0]["im"].as_f64().unwrap() > 0.0);
    let (_, csv, _) = flexarm(&["poles", "scenarios/example3.toml", "--format", "csv"]);
    let first = csv.lines().nth(1).unwrap();
    let re: f64 = first.split(',').nth(1).unwrap().parse().unwrap();
    assert!((re - poles[0]["re"].as_f64().unwrap()).abs() < 1e-12);
    // Open loop: four poles at the origin (two rigid modes, no gravity), damping null.
    let (_, out, _) = flexarm(&[
        "poles",
        "scenarios/example3.toml",
        "--loop",
        "open",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["poles"][0]["damping"].is_null());
    // Stiffer second link: the fastest flexible pole rises.
    let (_, out, _) = flexarm(&[
        "poles",
        "scenarios/example3.toml",
        "--loop",
        "open",
        "--format",
        "json",
        "--set",
        "arm.links[1].ei=2.0",
    ]);
    let v2: serde_json::Value = serde_json::from_str(&out).unwrap();
    let top = |v: &serde_json::Value| v["poles"][11]["magnitude"].as_f64().unwrap();
    assert!(top(&v2) > top(&v) * 1.05);
}

#[test]
fn out_is_written_atomically_and_unwritable_path_fails_cleanly() {
    let dir = std::env::temp_dir().join(format!("flexarm-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("poles.csv");
    let (code, out, _) = flexarm(&[
        "poles",
        "scenarios/example3.toml",
        "--format",
        "csv",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    assert!(out.is_empty());
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("index,re [w_d],im [w_d]"));
    // No temporary file is left beside it.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    let (code, _, err) = flexarm(&[
        "poles",
        "scenarios/example3.toml",
        "--out",
        "/nonexistent/dir/x.txt",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("cannot write"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn gains_and_check() {
    let (code, out, _) = flexarm(&["gains", "scenarios/example3.toml", "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["method"], "grg");
    assert_eq!(v["states"][6], "theta1_dot");
    // k17 = −1.873002 (thesis sec. 4.4).
    assert!((v["gains"][0][6].as_f64().unwrap() + 1.873002).abs() < 1e-6);
    let (code, out, _) = flexarm(&["check", "scenarios/example2.toml"]);
    assert_eq!(code, 0);
    assert!(out.contains("w_d [rad/s]"));
    // A beam-free arm without controller: closed loop is a computation error (exit 1).
    let (code, _, err) = flexarm(&["poles", "scenarios/example2.toml", "--loop", "closed"]);
    assert_eq!(code, 1);
    assert!(err.contains("no controller"));
}

#[test]
fn workbench_without_terminal_says_so_and_exits_2() {
    let (code, _, err) = flexarm(&[]);
    assert_eq!(code, 2);
    assert!(err.contains("no terminal"));
}

#[test]
fn verify_cli_definition() {
    use clap::CommandFactory;
    flexarm::cli::Cli::command().debug_assert();
}

/// The shipped scenarios are embedded: `flexarm poles example3` works from any directory
/// (here an empty temporary one) and gives Table 4.5's open-loop frequencies (44.3, 68.6,
/// 151.0 w_d in the thesis); a file of that name in the directory would win.
#[test]
fn cli_commands_take_an_embedded_example_by_name_anywhere() {
    let dir = std::env::temp_dir().join(format!("flexarm-cli-example-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flexarm"))
        .args(["poles", "example3", "--loop", "open", "--format", "json"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut w: Vec<f64> = v["poles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["im"].as_f64().unwrap())
        .filter(|im| *im > 1.0)
        .collect();
    w.sort_by(f64::total_cmp);
    for (got, thesis) in w.iter().zip([44.3, 68.6, 151.0]) {
        assert!((got - thesis).abs() / thesis < 2e-3, "{got} vs {thesis}");
    }
    // A missing name that is no example stays a missing file (exit 2, the OS reason).
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flexarm"))
        .args(["poles", "no_such_example"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("No such file"));
    let _ = std::fs::remove_dir_all(&dir);
}
