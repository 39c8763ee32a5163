//! Script mode drives a whole session headless: edit, design, export, save, reload. The
//! reloaded scenario equals the saved one; the exported CSV matches the CLI's numbers.
#![cfg(feature = "tui")]

mod common;
use common::flexarm;

#[test]
fn a_full_session_round_trips_and_matches_the_cli() {
    let dir = std::env::temp_dir().join(format!("flexarm-script-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let saved = dir.join("saved.toml");
    let csv = dir.join("poles.csv");
    let script = dir.join("session.txt");
    let snaps = dir.join("snaps");
    // Example 3 gets a short simulation: an elbow impulse over 2 time units.
    let scenario = dir.join("start.toml");
    let base = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/example3.toml"),
    )
    .unwrap();
    std::fs::write(
        &scenario,
        format!(
            "{base}\n[simulation]\nt_end = 2.0\ndt = 0.0005\n\n[simulation.input]\n\
             kind = \"impulse\"\njoint = \"elbow\"\nmagnitude = 0.1\n"
        ),
    )
    .unwrap();
    std::fs::write(
        &script,
        format!(
            "# edit, design, sweep, simulate, export, save\n\
             set arm.links[1].ei 0.5\n\
             key 1 Down Down\n\
             design grg 5 0.7\n\
             formulation consistent\n\
             sweep control.omega 2 6 5\n\
             export locus {locus}\n\
             simulate\n\
             snapshot plots\n\
             pane poles\n\
             snapshot poles\n\
             export poles {csv}\n\
             save {saved}\n",
            locus = dir.join("locus.csv").display(),
            csv = csv.display(),
            saved = saved.display()
        ),
    )
    .unwrap();
    let (code, out, err) = flexarm(&[
        "script",
        scenario.to_str().unwrap(),
        script.to_str().unwrap(),
        "--size",
        "100x30",
        "--snapshots",
        snaps.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("12 commands run"), "{out}");
    // The root locus has the 5 sweep values (a row per dominant pole of each, numbered
    // by `point`); the simulation drew a chart.
    let locus = std::fs::read_to_string(dir.join("locus.csv")).unwrap();
    assert!(locus.starts_with("point,value,pole,index,re,im"), "{locus}");
    assert_eq!(locus.lines().last().unwrap().split(',').next(), Some("5"));
    let plots = std::fs::read_to_string(snaps.join("plots.txt")).unwrap();
    assert!(plots.contains("Time plots - theta1"), "{plots}");
    let screen = std::fs::read_to_string(snaps.join("poles.txt")).unwrap();
    assert_eq!(screen.lines().count(), 30);
    assert!(
        screen.contains("2 Poles - closed loop, consistent"),
        "{screen}"
    );
    // The reloaded scenario equals what was saved, and carries every edit.
    let s = flexarm::scenario::Scenario::load(&saved).unwrap();
    let text = std::fs::read_to_string(&saved).unwrap();
    assert_eq!(
        flexarm::scenario::Scenario::from_toml_str(&text, "x").unwrap(),
        s
    );
    let arm = s.arm.as_ref().unwrap();
    assert_eq!(arm.links[1].ei, Some(0.5));
    assert_eq!(s.control.as_ref().unwrap().omega, Some(vec![5.0, 5.0]));
    // The exported CSV equals the CLI's CSV on the saved scenario.
    let exported = std::fs::read_to_string(&csv).unwrap();
    let (code, cli_csv, _) = flexarm(&["poles", saved.to_str().unwrap(), "--format", "csv"]);
    assert_eq!(code, 0);
    assert_eq!(exported, cli_csv);
    let rows: Vec<&str> = exported.lines().collect();
    assert_eq!(rows.len(), 13);
    let re: f64 = rows[1].split(',').nth(1).unwrap().parse().unwrap();
    assert!(re < 0.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failing_command_stops_the_script_with_its_line() {
    let dir = std::env::temp_dir().join(format!("flexarm-script-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let script = dir.join("bad.txt");
    std::fs::write(
        &script,
        "set arm.gravity 1.0\n\n# comment\nset arm.links[0].length -1\nsave\n",
    )
    .unwrap();
    let (code, _, err) = flexarm(&[
        "script",
        "scenarios/example3.toml",
        script.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains("bad.txt:4: set arm.links[0].length -1: arm.links[0].length: must be > 0"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
