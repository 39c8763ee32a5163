//! Corpus fuzz (issue 11): every shipped scenario, mutated, run in-process through the same
//! `cli::execute` the binary calls — `check`, and `poles`, `gains`, `simulate` (arms) or
//! `beam` (beams) — with small `[limits]` so that every case is cheap. Invariants: no panic
//! and no hang (each case runs on its own thread with a watchdog); every error is a typed
//! `CliError` with exit code 1 or 2 and a non-empty message; every number printed on
//! success is finite (no `NaN`, `inf` token in text or CSV, no `null` number in JSON).
//!
//! Mutations (deterministic, seeded): a numeric leaf (`arm.links[1].ei`,
//! `control.omega[0]`, …) set through `--set` to an extreme (0, −1, 1e-300, 5e-324, 1e300,
//! 1.8e308, nan, inf, −inf, 2^63−1, 2^32+1, ×1e6, ×1e-6, a sign flip); a list shortened or
//! lengthened; and text mutations of the file (a line deleted or duplicated, the file cut
//! short, a byte replaced). The number of cases is fixed, so the work is bounded.

use clap::Parser;
use flexarm::cli::{self, Cli};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

/// Small limits so each mutant is cheap: 2·10⁴ integration steps, 10⁴ rows, 200 sweep
/// points, 400 beam elements, 2·10⁴ root-search intervals.
const LIMITS: [&str; 5] = [
    "limits.steps=20000",
    "limits.rows=10000",
    "limits.sweep_points=200",
    "limits.elements=400",
    "limits.root_intervals=20000",
];

/// Mutants per scenario and kind (numeric — one in four with a second value changed —,
/// list, text).
const NUMERIC_PER_FILE: usize = 128;
const LIST_PER_FILE: usize = 8;
const TEXT_PER_FILE: usize = 16;

/// A case that takes longer than this has hung (the slowest legitimate case, a 2·10⁴-step
/// nonlinear RK4 run at opt-level 1, takes well under a second).
const WATCHDOG: Duration = Duration::from_secs(60);

/// xorshift64*: a small deterministic generator (no dependency on the test's run order).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// A leaf of the document: its key path and value.
enum Leaf {
    Num(String, f64),
    Int(String, i64),
    List(String, usize),
}

fn leaves(prefix: &str, v: &toml::Value, out: &mut Vec<Leaf>) {
    match v {
        toml::Value::Float(x) => out.push(Leaf::Num(prefix.to_string(), *x)),
        toml::Value::Integer(i) => out.push(Leaf::Int(prefix.to_string(), *i)),
        toml::Value::Table(t) => {
            for (k, v) in t {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(&p, v, out);
            }
        }
        toml::Value::Array(a) => {
            if a.iter().all(|x| x.is_float() || x.is_integer()) {
                out.push(Leaf::List(prefix.to_string(), a.len()));
            }
            for (i, x) in a.iter().enumerate() {
                leaves(&format!("{prefix}[{i}]"), x, out);
            }
        }
        _ => {}
    }
}

const EXTREMES: [&str; 12] = [
    "0.0",
    "-1.0",
    "1e-300",
    "5e-324",
    "1e300",
    "1.8e308",
    "nan",
    "inf",
    "-inf",
    "1e9",
    "9223372036854775807",
    "4294967297",
];

fn numeric_mutant(rng: &mut Rng, leaf: &Leaf) -> Option<String> {
    match leaf {
        Leaf::Num(k, x) => {
            let v = match rng.below(4) {
                0 => format!("{:e}", x * 1e6),
                1 => format!("{:e}", x * 1e-6),
                2 => format!("{:e}", -x),
                _ => EXTREMES[rng.below(EXTREMES.len())].to_string(),
            };
            Some(format!("{k}={v}"))
        }
        Leaf::Int(k, i) => {
            let v = match rng.below(3) {
                0 => format!("{}", i.saturating_mul(1000)),
                1 => ["0", "-1", "9223372036854775807", "4294967297", "100000"][rng.below(5)]
                    .to_string(),
                _ => EXTREMES[rng.below(EXTREMES.len())].to_string(),
            };
            Some(format!("{k}={v}"))
        }
        Leaf::List(..) => None,
    }
}

fn list_mutant(rng: &mut Rng, leaf: &Leaf) -> Option<String> {
    let Leaf::List(k, n) = leaf else { return None };
    let len = match rng.below(3) {
        0 => 0,
        1 => n.saturating_sub(1),
        _ => n + 1,
    };
    let items: Vec<String> = (0..len).map(|i| format!("{}.5", i + 1)).collect();
    Some(format!("{k}=[{}]", items.join(", ")))
}

fn text_mutant(rng: &mut Rng, text: &str) -> Vec<u8> {
    let lines: Vec<&str> = text.lines().collect();
    let mut bytes = text.as_bytes().to_vec();
    match rng.below(4) {
        0 => {
            let i = rng.below(lines.len());
            let kept: Vec<&str> = lines
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .map(|(_, l)| *l)
                .collect();
            return kept.join("\n").into_bytes();
        }
        1 => {
            let i = rng.below(lines.len());
            let mut v: Vec<&str> = lines.clone();
            v.insert(i, lines[i]);
            return v.join("\n").into_bytes();
        }
        2 => bytes.truncate(rng.below(bytes.len())),
        _ => {
            let i = rng.below(bytes.len());
            bytes[i] = [b'"', b'[', b'=', 0xff, b'9', b'\n', b'-'][rng.below(7)];
        }
    }
    bytes
}

/// A finite-number check of printed output: no NaN or infinity token.
fn non_finite_token(out: &str) -> Option<String> {
    out.split(|c: char| !(c.is_ascii_alphanumeric() || c == '-' || c == '+'))
        .find(|t| {
            let t = t.trim_start_matches(['-', '+']);
            t.eq_ignore_ascii_case("nan") || t.eq_ignore_ascii_case("inf")
        })
        .map(str::to_string)
}

/// Keys whose JSON value may be null by design: optional text, the optional
/// amplification of a design's verification (absent for methods that do not measure it)
/// and a beam's `zero_range` when it has no zeros (pinned-pinned, Appendix D). Any other
/// null is a number that was not finite (`Cell::json` writes NaN as null).
const NULLABLE: [&str; 3] = ["note", "amplification", "zero_range"];

/// The first null in a JSON output at a key not in [`NULLABLE`], or "not JSON".
fn json_null(out: &str) -> Option<String> {
    fn walk(path: &str, v: &serde_json::Value) -> Option<String> {
        match v {
            serde_json::Value::Null => Some(path.to_string()),
            serde_json::Value::Object(m) => m
                .iter()
                .filter(|(k, x)| !(x.is_null() && NULLABLE.contains(&k.as_str())))
                .find_map(|(k, x)| walk(&format!("{path}.{k}"), x)),
            serde_json::Value::Array(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, x)| walk(&format!("{path}[{i}]"), x)),
            _ => None,
        }
    }
    match serde_json::from_str::<serde_json::Value>(out) {
        Ok(v) => walk("", &v),
        Err(e) => Some(format!("not JSON: {e}")),
    }
}

/// One command line: what happened.
enum Outcome {
    Ok,
    Refused(i32),
    Bad(String),
}

fn run_case(args: Vec<String>, json: bool, out: Option<PathBuf>) -> Outcome {
    let (tx, rx) = mpsc::channel();
    let a2 = args.clone();
    let h = std::thread::spawn(move || {
        let cli = match Cli::try_parse_from(&a2) {
            Ok(c) => c,
            Err(e) => {
                let _ = tx.send(Outcome::Bad(format!("flag parse: {e}")));
                return;
            }
        };
        let Some(cmd) = &cli.command else {
            let _ = tx.send(Outcome::Bad("no command".into()));
            return;
        };
        if let Some(p) = &out {
            let _ = std::fs::remove_file(p);
        }
        let o = match cli::execute(cmd) {
            Ok((text, _)) => {
                // Streamed commands (simulate's CSV) write their `--out` file themselves.
                let text = match (&out, text.is_empty()) {
                    (Some(p), true) => std::fs::read_to_string(p).unwrap_or_default(),
                    _ => text,
                };
                if let Some(t) = non_finite_token(&text) {
                    Outcome::Bad(format!("printed `{t}` with exit 0"))
                } else if let Some(at) = json.then(|| json_null(&text)).flatten() {
                    Outcome::Bad(format!("JSON null at {at} with exit 0"))
                } else {
                    Outcome::Ok
                }
            }
            Err(e) => {
                let code = e.exit_code();
                let msg = e.to_string();
                if !(code == 1 || code == 2) || msg.trim().is_empty() {
                    Outcome::Bad(format!("exit {code}, message {msg:?}"))
                } else if let Some(t) = non_finite_token(&msg).filter(|_| code == 1) {
                    // A located input error may quote the bad value (`got inf`); a
                    // computation error must not be a NaN in disguise.
                    Outcome::Bad(format!("computation error quoting `{t}`: {msg}"))
                } else {
                    Outcome::Refused(code)
                }
            }
        };
        let _ = tx.send(o);
    });
    match rx.recv_timeout(WATCHDOG) {
        Ok(o) => {
            let _ = h.join();
            o
        }
        Err(mpsc::RecvTimeoutError::Timeout) => Outcome::Bad(format!("hung > {WATCHDOG:?}")),
        Err(mpsc::RecvTimeoutError::Disconnected) => {
            let why = match h.join() {
                Err(p) => p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default(),
                Ok(()) => String::new(),
            };
            Outcome::Bad(format!("panicked: {why}"))
        }
    }
}

fn commands(is_beam: bool, has_sim: bool) -> Vec<(&'static str, Vec<&'static str>)> {
    let mut v = vec![("check", vec![])];
    if is_beam {
        v.push(("beam", vec![]));
        v.push(("beam", vec!["--format", "json"]));
    } else {
        v.push(("poles", vec![]));
        v.push(("gains", vec!["--format", "json"]));
        if has_sim {
            v.push(("simulate", vec!["--format", "csv", "--every", "50"]));
        }
    }
    v
}

fn args_for(cmd: &str, extra: &[&str], path: &Path, sets: &[String]) -> Vec<String> {
    let mut a = vec!["flexarm".to_string(), cmd.to_string()];
    a.push(path.display().to_string());
    a.extend(extra.iter().map(|s| s.to_string()));
    for s in LIMITS
        .iter()
        .map(|s| s.to_string())
        .chain(sets.iter().cloned())
    {
        a.push("--set".into());
        a.push(s);
    }
    a
}

#[test]
fn mutated_corpus_never_panics_hangs_or_prints_non_finite() {
    // Panics are caught and reported by the watchdog; keep their messages off the output.
    std::panic::set_hook(Box::new(|_| {}));
    let dir = tempdir();
    let mut files: Vec<PathBuf> = std::fs::read_dir("scenarios")
        .expect("scenarios/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 10, "the shipped corpus");
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut runs, mut refused, mut bad) = (0usize, [0usize; 3], Vec::new());
    for file in &files {
        let text = std::fs::read_to_string(file).expect("shipped scenario");
        let doc: toml::Value = toml::from_str(&text).expect("shipped scenario parses");
        let is_beam = doc.get("beam").is_some();
        let has_sim = doc.get("simulation").is_some();
        let mut all = Vec::new();
        leaves("", &doc, &mut all);
        let nums: Vec<&Leaf> = all
            .iter()
            .filter(|l| matches!(l, Leaf::Num(..) | Leaf::Int(..)))
            .collect();
        let lists: Vec<&Leaf> = all.iter().filter(|l| matches!(l, Leaf::List(..))).collect();
        let mut cases: Vec<(PathBuf, Vec<String>)> = Vec::new();
        for _ in 0..NUMERIC_PER_FILE {
            let leaf = nums[rng.below(nums.len())];
            if let Some(m) = numeric_mutant(&mut rng, leaf) {
                let mut sets = vec![m];
                // One mutant in four changes a second value too.
                if rng.below(4) == 0 {
                    let leaf = nums[rng.below(nums.len())];
                    sets.extend(numeric_mutant(&mut rng, leaf));
                }
                cases.push((file.clone(), sets));
            }
        }
        for _ in 0..LIST_PER_FILE.min(lists.len() * 2) {
            let leaf = lists[rng.below(lists.len())];
            if let Some(m) = list_mutant(&mut rng, leaf) {
                cases.push((file.clone(), vec![m]));
            }
        }
        for t in 0..TEXT_PER_FILE {
            let name = file.file_stem().map(|s| s.to_string_lossy().to_string());
            let p = dir.join(format!("{}_{t}.toml", name.unwrap_or_default()));
            std::fs::write(&p, text_mutant(&mut rng, &text)).expect("temp file");
            cases.push((p, vec![]));
        }
        for (path, sets) in &cases {
            for (cmd, extra) in commands(is_beam, has_sim) {
                // Simulations are the costly runs: one mutant in two simulates.
                if cmd == "simulate" && rng.below(2) != 0 {
                    continue;
                }
                let mut args = args_for(cmd, &extra, path, sets);
                let out = (cmd == "simulate").then(|| dir.join("simulate-out.csv"));
                if let Some(p) = &out {
                    args.push("--out".into());
                    args.push(p.display().to_string());
                }
                runs += 1;
                match run_case(args.clone(), extra.contains(&"json"), out) {
                    Outcome::Ok => refused[0] += 1,
                    Outcome::Refused(c) => refused[c as usize] += 1,
                    Outcome::Bad(why) => bad.push(format!("{}: {why}", args[1..].join(" "))),
                }
            }
        }
    }
    println!(
        "{runs} runs of {} scenarios: {} ok, {} computation errors (exit 1), {} input errors (exit 2)",
        files.len(),
        refused[0],
        refused[1],
        refused[2]
    );
    let _ = std::panic::take_hook();
    assert!(
        bad.is_empty(),
        "{} of {runs} runs broke an invariant:\n{}",
        bad.len(),
        bad.join("\n")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn tempdir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexarm-corpus-fuzz-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&d);
    d
}
