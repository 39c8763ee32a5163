//! Every file in tests/fixtures/bad/ breaks exactly one scenario rule. `check` and the
//! command that would use the file both exit 2 with the same located message
//! `flexarm: FILE:LINE:COL: KEY.PATH: reason` (issue 10: `check` catches everything that
//! any command would reject).
//!
//! Each fixture says what it expects in three comment lines:
//!
//! ```text
//! # rule: <one line: what is wrong>
//! # expect: <KEY.PATH> at <LINE>:<COL>
//! # command: <subcommand that would use it>
//! ```
//!
//! New fixtures start with them; the six older ones (also used by tests/cli.rs, which checks
//! their line numbers) carry them as their last lines so that their content keeps its place.
//! Lines and columns are 1-based and count every line of the file, comments included.

mod common;
use common::flexarm;

use std::collections::BTreeMap;
use std::path::Path;

/// What a fixture's comment lines promise.
struct Expect {
    rule: String,
    key: String,
    line: usize,
    column: usize,
    command: String,
}

/// The value of the one `# NAME: value` comment line of `text`.
fn field(text: &str, name: &str) -> Result<String, String> {
    let prefix = format!("# {name}:");
    let found: Vec<&str> = text
        .lines()
        .filter_map(|l| l.strip_prefix(prefix.as_str()))
        .map(str::trim)
        .collect();
    match found.as_slice() {
        [v] if !v.is_empty() => Ok(v.to_string()),
        [_] => Err(format!("`{prefix}` is empty")),
        [] => Err(format!("no `{prefix}` line")),
        _ => Err(format!("{} `{prefix}` lines", found.len())),
    }
}

/// Read the header; the file is read as bytes since one fixture is not UTF-8.
fn header(path: &Path) -> Result<Expect, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read: {e}"))?;
    let text = String::from_utf8_lossy(&bytes);
    let rule = field(&text, "rule")?;
    let command = field(&text, "command")?;
    let expect = field(&text, "expect")?;
    let bad = || format!("`# expect: {expect}` is not `KEY.PATH at LINE:COL`");
    let (key, at) = expect.rsplit_once(" at ").ok_or_else(bad)?;
    let (line, column) = at.split_once(':').ok_or_else(bad)?;
    let line = line.trim().parse().map_err(|_| bad())?;
    let column = column.trim().parse().map_err(|_| bad())?;
    if key.trim().is_empty() || line == 0 || column == 0 {
        return Err(bad());
    }
    Ok(Expect {
        rule,
        key: key.trim().to_string(),
        line,
        column,
        command,
    })
}

/// Run `flexarm ARGS PATH`; None when it behaved, else what it did instead.
fn run(args: &[&str], prefix: &str) -> (Option<String>, String) {
    let (code, _, err) = flexarm(args);
    let first = err.lines().next().unwrap_or("");
    let reason = first.strip_prefix(prefix).map(str::trim);
    let problem = if code != 2 {
        Some(format!("exit {code}, stderr: {first:?}"))
    } else if reason.is_none() {
        Some(format!("exit 2 but stderr starts {first:?}"))
    } else if reason == Some("") {
        Some(format!("exit 2, located, but no reason: {first:?}"))
    } else {
        None
    };
    (problem, err)
}

#[test]
fn every_bad_fixture_fails_check_and_its_command_with_the_same_located_error() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("tests/fixtures/bad");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("tests/fixtures/bad exists")
        .map(|e| {
            e.expect("directory entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();

    let mut failures: Vec<String> = Vec::new();
    let mut rules: BTreeMap<String, String> = BTreeMap::new();
    for name in &names {
        let rel = format!("tests/fixtures/bad/{name}");
        let expect = match header(&dir.join(name)) {
            Ok(e) => e,
            Err(e) => {
                failures.push(format!("{name}: bad header: {e}"));
                continue;
            }
        };
        if let Some(other) = rules.insert(expect.rule.clone(), name.clone()) {
            failures.push(format!("{name}: same `# rule: {}` as {other}", expect.rule));
        }
        let prefix = format!(
            "flexarm: {rel}:{}:{}: {}: ",
            expect.line, expect.column, expect.key
        );
        let (check_problem, check_err) = run(&["check", &rel], &prefix);
        let (cmd_problem, cmd_err) = run(&[expect.command.as_str(), rel.as_str()], &prefix);
        let mut said = Vec::new();
        if let Some(p) = check_problem {
            said.push(format!("check: {p}"));
        }
        if let Some(p) = cmd_problem {
            said.push(format!("{}: {p}", expect.command));
        }
        if check_err != cmd_err {
            said.push(format!(
                "stderr differs: check {:?}, {} {:?}",
                check_err.trim(),
                expect.command,
                cmd_err.trim()
            ));
        }
        if !said.is_empty() {
            failures.push(format!(
                "{name} ({}; want `{prefix}...`):\n    {}",
                expect.rule,
                said.join("\n    ")
            ));
        }
    }
    if names.len() < 40 {
        failures.push(format!(
            "only {} fixtures in tests/fixtures/bad (at least 40)",
            names.len()
        ));
    }
    assert!(
        failures.is_empty(),
        "{} of {} bad fixtures fail:\n{}",
        failures.len(),
        names.len(),
        failures.join("\n")
    );
}
