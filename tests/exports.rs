//! One Table per result (architecture rule 5): the workbench's export of the poles, gains,
//! sensitivity, root-locus and beam tables, run headless through `flexarm script`, equals
//! the CLI's output on the same scenario, as CSV and as JSON, cell for cell.
#![cfg(feature = "tui")]

mod common;
use common::flexarm;
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("flexarm-exports-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Run `script` on `scenario` headless; every `{dir}` in it is the temporary directory.
fn run_script(scenario: &str, dir: &Path, script: &str) {
    let file = dir.join("script.txt");
    std::fs::write(&file, script.replace("{dir}", dir.to_str().unwrap())).unwrap();
    let (code, out, err) = flexarm(&["script", scenario, file.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
}

/// The CLI's output of `args` followed by `--format FORMAT`.
fn cli(args: &[&str], format: &str) -> String {
    let mut a = args.to_vec();
    a.extend(["--format", format]);
    let (code, out, err) = flexarm(&a);
    assert_eq!(code, 0, "{args:?}: {err}");
    out
}

/// The exported `name.csv` and `name.json` (and `name.txt` when there is one) equal the
/// CLI's CSV, JSON (and text) output.
fn assert_same(dir: &Path, name: &str, args: &[&str]) {
    if let Ok(text) = std::fs::read_to_string(dir.join(format!("{name}.txt"))) {
        assert_eq!(text, cli(args, "text"), "{name}.txt");
    }
    let csv = std::fs::read_to_string(dir.join(format!("{name}.csv"))).unwrap();
    assert_eq!(csv, cli(args, "csv"), "{name}.csv");
    let json = std::fs::read_to_string(dir.join(format!("{name}.json"))).unwrap();
    let cli_json = cli(args, "json");
    assert_eq!(json, cli_json, "{name}.json");
    // And the JSON is the documented object, not a bare array.
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(v.is_object(), "{name}: {v}");
}

#[test]
fn arm_tables_export_as_the_cli_prints_them() {
    let dir = tmp("arm");
    let s = "scenarios/example3.toml";
    run_script(
        s,
        &dir,
        "export poles {dir}/poles.csv\n\
         export poles {dir}/poles.json\n\
         export poles {dir}/poles.txt\n\
         export gains {dir}/gains.csv\n\
         export gains {dir}/gains.json\n\
         export gains {dir}/gains.txt\n\
         pane sensitivity\n\
         key l l\n\
         export sensitivity {dir}/sensitivity.csv\n\
         export sensitivity {dir}/sensitivity.json\n\
         export sensitivity {dir}/sensitivity.txt\n\
         sweep control.omega 2 6 5\n\
         export locus {dir}/locus.csv\n\
         export locus {dir}/locus.json\n\
         export locus {dir}/locus.txt\n\
         loop open\n\
         export poles {dir}/open.csv\n\
         export poles {dir}/open.json\n",
    );
    assert_same(&dir, "poles", &["poles", s]);
    assert_same(&dir, "open", &["poles", s, "--loop", "open"]);
    assert_same(&dir, "gains", &["gains", s]);
    assert_same(&dir, "sensitivity", &["sensitivity", s, "--poles", "3"]);
    let sweep = [
        "sweep",
        s,
        "--param",
        "control.omega",
        "--from",
        "2",
        "--to",
        "6",
        "--steps",
        "5",
    ];
    assert_same(&dir, "locus", &sweep);
    // The documented shapes (spec/cli.md).
    let read = |n: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join(n)).unwrap()).unwrap()
    };
    let g = read("gains.json");
    assert_eq!(g["inputs"], serde_json::json!(["shoulder", "elbow"]));
    assert_eq!(g["states"].as_array().unwrap().len(), 12);
    assert_eq!(g["gains"].as_array().unwrap().len(), 2);
    assert_eq!(g["gains"][0].as_array().unwrap().len(), 12);
    assert_eq!(g["method"], "grg");
    let p = read("poles.json");
    assert_eq!(p["loop"], "closed");
    assert_eq!(p["poles"].as_array().unwrap().len(), 12);
    let e = read("sensitivity.json");
    assert!(
        e["entries"]
            .as_array()
            .unwrap()
            .iter()
            .all(|e| e["pole"] == 3)
    );
    let l = read("locus.json");
    assert_eq!(l["param"], "control.omega");
    assert_eq!(l["points"].as_array().unwrap().len(), 5);
    assert!(l["points"][0]["poles"][0]["magnitude"].is_number());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_beam_roots_table_exports_as_the_cli_prints_it() {
    let dir = tmp("beam");
    let s = "scenarios/girvin_tapb3.toml";
    run_script(
        s,
        &dir,
        "export beam {dir}/beam.csv\nexport beam {dir}/beam.json\n",
    );
    assert_same(&dir, "beam", &["beam", s]);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("beam.json")).unwrap()).unwrap();
    assert_eq!(v["boundary"], "pinned-free");
    assert!(v["poles"].as_array().unwrap().len() >= 5);
    assert!(v["zeros"].is_array());
    std::fs::remove_dir_all(&dir).unwrap();
}
