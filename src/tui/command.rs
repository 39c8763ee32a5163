//! The `:` command bar and the script runner's language: one command per line, mirroring
//! the CLI. Commands change the state only through [`transition`], which validates the new
//! scenario, recomputes, keeps undo history, and leaves everything as it was on error.

use super::app::{App, Pane};
use crate::scenario::{BaseKind, FormulationSpec, Method, Override, Preset, Scenario};
use crate::spectrum::Loop;
use std::path::PathBuf;

/// Command names with their argument synopsis, for help and completion.
pub const COMMANDS: &[(&str, &str)] = &[
    (
        "set",
        "KEY VALUE: change a scenario value (as --set KEY=VALUE)",
    ),
    (
        "design",
        "METHOD [W Z]: none, grg W Z, rigid-diagonal W Z, lqr, robust, simon-mitter",
    ),
    (
        "shift",
        "RE IM RE2 IM2: Simon-Mitter, move the pair near RE+IMj to RE2+IM2j",
    ),
    ("formulation", "PRESET: maizza-neto-1974 or consistent"),
    (
        "sweep",
        "KEY A B N: root locus against KEY from A to B (N values)",
    ),
    (
        "simulate",
        "[nonlinear]: run [simulation], the linear model overlaid",
    ),
    ("loop", "open|closed: which poles the Poles pane shows"),
    ("pane", "NAME: focus a pane"),
    ("export", "TABLE PATH: a pane's table to .csv or .json"),
    ("save", "[PATH]: save the scenario (atomic)"),
    ("load", "PATH: open another scenario"),
    ("undo", "undo the last change"),
    ("redo", "redo"),
    (
        "snapshot",
        "NAME: write the screen as text (scripts: into --snapshots)",
    ),
    ("quit", "quit without asking"),
];

/// What a command asks of its caller beyond the state change.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Done; show the message.
    Done(String),
    /// Write a text snapshot of the screen under this name.
    Snapshot(String),
    /// Start a long job on the worker.
    Start(Box<super::worker::Job>),
}

/// Replace the scenario by `f(scenario)` if it validates and the model can be computed;
/// on any error the previous scenario and results stay.
pub fn transition(
    app: &mut App,
    f: impl FnOnce(&Scenario) -> Result<Scenario, String>,
) -> Result<(), String> {
    let new = f(&app.scenario)?;
    // Resolve it: a command can never make a scenario that breaks a rule.
    new.resolved().map_err(|e| e.to_string())?;
    if new == app.scenario {
        return Ok(());
    }
    let old = std::mem::replace(&mut app.scenario, new);
    match app.recompute() {
        Ok(()) => {
            app.undo.push(old);
            app.redo.clear();
            Ok(())
        }
        Err(e) => {
            app.scenario = old;
            let _ = app.recompute();
            Err(e)
        }
    }
}

/// Apply `KEY=VALUE` overrides as one transition.
pub fn apply_sets(app: &mut App, sets: &[String]) -> Result<(), String> {
    let overrides = sets
        .iter()
        .map(|s| Override::parse(s).map_err(|e| e.to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    transition(app, |s| {
        s.with_overrides(&overrides)
            .map(|l| l.scenario)
            .map_err(|e| format!("{}: {}", e.key, e.problem))
    })
}

/// Run one command line against the app.
pub fn execute(app: &mut App, line: &str) -> Result<Outcome, String> {
    let line = line.trim();
    let (cmd, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
    let rest = rest.trim();
    let args: Vec<&str> = rest.split_whitespace().collect();
    let done = |m: String| Ok(Outcome::Done(m));
    match cmd {
        "" => done(String::new()),
        "set" => {
            let (key, value) = rest
                .split_once(char::is_whitespace)
                .or_else(|| rest.split_once('='))
                .ok_or("usage: set KEY VALUE")?;
            let set = format!("{}={}", key.trim(), value.trim());
            apply_sets(app, std::slice::from_ref(&set))?;
            done(format!("{} = {}", key.trim(), value.trim()))
        }
        "design" => {
            let usage = "usage: design none | grg W Z | rigid-diagonal W Z | lqr | robust | \
                         simon-mitter | gains (parameters by set control.KEY VALUE)";
            let method = *args.first().ok_or(usage)?;
            let mut sets = vec![format!("control.method=\"{method}\"")];
            match (method, args.as_slice()) {
                ("grg" | "rigid-diagonal", [_, w, z]) => {
                    let w: f64 = w
                        .parse()
                        .map_err(|_| format!("W = '{w}' is not a number"))?;
                    let z: f64 = z
                        .parse()
                        .map_err(|_| format!("Z = '{z}' is not a number"))?;
                    sets.push(format!("control.omega=[{w}, {w}]"));
                    sets.push(format!("control.zeta=[{z}, {z}]"));
                }
                ("grg" | "rigid-diagonal", [_]) => {}
                ("grg" | "rigid-diagonal", _) => return Err(format!("usage: design {method} W Z")),
                ("lqr", [_]) => {
                    let c = app.scenario.control.as_ref();
                    if c.is_none_or(|c| c.r.is_none()) {
                        sets.push("control.r=[1.0, 1.0]".into());
                    }
                    if c.is_none_or(|c| c.q.is_none()) {
                        sets.push("control.q=\"identity\"".into());
                    }
                }
                ("none" | "robust" | "simon-mitter" | "gains", [_]) => {}
                _ => return Err(usage.into()),
            }
            apply_sets(app, &sets)?;
            app.focus = Pane::Poles;
            done(format!("designed {}", args.join(" ")))
        }
        "formulation" => {
            let preset = match args.as_slice() {
                ["maizza-neto-1974"] => Preset::MaizzaNeto1974,
                ["consistent"] => Preset::Consistent,
                _ => return Err("usage: formulation maizza-neto-1974 | consistent".into()),
            };
            transition(app, |s| {
                let mut s = s.clone();
                let arm = s.arm.as_mut().ok_or("this scenario has no arm")?;
                arm.formulation = FormulationSpec {
                    preset,
                    ..FormulationSpec::default()
                };
                Ok(s)
            })?;
            done(format!("formulation {}", args[0]))
        }
        "shift" => {
            let nums: Vec<f64> = args
                .iter()
                .map(|a| {
                    a.parse::<f64>()
                        .map_err(|_| format!("'{a}' is not a number"))
                })
                .collect::<Result<_, _>>()?;
            let [fr, fi, tr, ti] = nums.as_slice() else {
                return Err("usage: shift RE IM RE2 IM2 (a complex pair; IM > 0)".into());
            };
            let (fr, fi, tr, ti) = (*fr, fi.abs(), *tr, ti.abs());
            transition(app, |s| {
                let mut s = s.clone();
                let c = s.control.get_or_insert_with(Default::default);
                if c.method != Method::SimonMitter {
                    c.base = Some(match c.method {
                        Method::Grg => BaseKind::Grg,
                        Method::Gains => BaseKind::Gains,
                        Method::None => BaseKind::None,
                        other => {
                            return Err(format!(
                                "shifts start from none, grg or gains, not {}",
                                other.name()
                            ));
                        }
                    });
                    c.method = Method::SimonMitter;
                }
                c.shift.push(crate::scenario::ShiftSpec {
                    from: Some(vec![fr, fi]),
                    to: Some(vec![tr, ti]),
                    from_real: None,
                    to_real: None,
                });
                Ok(s)
            })?;
            app.focus = Pane::Poles;
            done(format!("shifted {fr}+{fi}j to {tr}+{ti}j"))
        }
        "sweep" => {
            let [key, a, b, n] = args.as_slice() else {
                return Err("usage: sweep KEY A B N".into());
            };
            let a: f64 = a
                .parse()
                .map_err(|_| format!("A = '{a}' is not a number"))?;
            let b: f64 = b
                .parse()
                .map_err(|_| format!("B = '{b}' is not a number"))?;
            let n: usize = n
                .parse()
                .map_err(|_| format!("N = '{n}' is not a whole number"))?;
            if !(1..=100_000).contains(&n) {
                return Err("N must be 1..=100000".into());
            }
            // Check the key once before starting: a bad key fails here, not in the worker.
            crate::study::sweep::with_value(&app.scenario, key, a).map_err(|e| e.to_string())?;
            app.focus = Pane::RootLocus;
            Ok(Outcome::Start(Box::new(super::worker::Job::Sweep {
                scenario: app.scenario.clone(),
                key: key.to_string(),
                values: crate::study::sweep::linspace(a, b, n),
            })))
        }
        "simulate" => {
            if app.scenario.simulation.is_none() {
                return Err(
                    "the scenario has no [simulation] section (see scenarios/fig5_1.toml)".into(),
                );
            }
            let overlay = args.first() != Some(&"nonlinear");
            app.focus = Pane::TimePlots;
            Ok(Outcome::Start(Box::new(super::worker::Job::Simulate {
                scenario: app.scenario.clone(),
                overlay,
            })))
        }
        "loop" => {
            app.show_loop = match args.as_slice() {
                ["open"] => Loop::Open,
                ["closed"] if app.closed_table.is_some() => Loop::Closed,
                ["closed"] => return Err("no controller: only the open loop exists".into()),
                _ => return Err("usage: loop open|closed".into()),
            };
            app.focus = Pane::Poles;
            done(format!("showing {} loop", app.show_loop.name()))
        }
        "pane" => {
            let p = args.first().and_then(|n| Pane::named(n)).ok_or_else(|| {
                let names: Vec<&str> = Pane::ALL.iter().map(|p| p.table_name()).collect();
                format!("usage: pane {}", names.join("|"))
            })?;
            app.focus = p;
            done(format!("pane {}", p.title()))
        }
        "export" => {
            let [table, path] = args.as_slice() else {
                return Err("usage: export TABLE PATH".into());
            };
            let pane = Pane::named(table).ok_or_else(|| format!("no table '{table}'"))?;
            let t = app
                .table(pane)
                .ok_or_else(|| format!("the {table} table is empty"))?;
            let text = if path.ends_with(".json") {
                format!(
                    "{}\n",
                    serde_json::to_string_pretty(&t.to_json_rows()).unwrap_or_default()
                )
            } else {
                t.to_csv()
            };
            crate::io::write_atomic(std::path::Path::new(path), &text)
                .map_err(|e| e.to_string())?;
            done(format!(
                "exported {table} to {path} ({} rows)",
                t.rows.len()
            ))
        }
        "save" => {
            let path = match args.first() {
                Some(p) => PathBuf::from(p),
                None => app
                    .path
                    .clone()
                    .ok_or("the embedded default has no file: save PATH")?,
            };
            crate::io::write_atomic(&path, &app.scenario.to_toml_string())
                .map_err(|e| e.to_string())?;
            app.saved = app.scenario.clone();
            app.path = Some(path.clone());
            done(format!("saved {}", path.display()))
        }
        "load" => {
            let path = args.first().ok_or("usage: load PATH")?;
            let s = Scenario::load(std::path::Path::new(path)).map_err(|e| e.to_string())?;
            transition(app, |_| Ok(s.clone()))?;
            app.saved = app.scenario.clone();
            app.path = Some(PathBuf::from(path));
            done(format!("loaded {path}"))
        }
        "undo" | "redo" => {
            let undo = cmd == "undo";
            let from = if undo { &mut app.undo } else { &mut app.redo };
            let prev = from.pop().ok_or_else(|| format!("nothing to {cmd}"))?;
            let cur = std::mem::replace(&mut app.scenario, prev);
            if undo {
                app.redo.push(cur);
            } else {
                app.undo.push(cur);
            }
            let _ = app.recompute();
            done(format!("{cmd} done"))
        }
        "snapshot" => {
            let name = args.first().ok_or("usage: snapshot NAME")?;
            if name.contains('/') || name.contains("..") {
                return Err("a snapshot name is a plain file name".into());
            }
            Ok(Outcome::Snapshot(name.to_string()))
        }
        "quit" => {
            app.quit = true;
            done("quit".into())
        }
        other => Err(format!("unknown command '{other}' (: then Tab lists them)")),
    }
}

/// Complete the last word of a command line: command names, then scenario keys for `set`,
/// tables for `export`, panes, presets and methods.
pub fn complete(app: &App, line: &str) -> String {
    let words: Vec<&str> = line.split(' ').collect();
    let last = words.last().copied().unwrap_or("");
    let candidates: Vec<String> = if words.len() <= 1 {
        COMMANDS.iter().map(|(c, _)| c.to_string()).collect()
    } else if words.len() == 2 {
        match words[0] {
            "set" => app.fields.iter().map(|f| f.key.clone()).collect(),
            "export" | "pane" => Pane::ALL
                .iter()
                .map(|p| p.table_name().to_string())
                .collect(),
            "sweep" => app.fields.iter().map(|f| f.key.clone()).collect(),
            "formulation" => vec!["maizza-neto-1974".into(), "consistent".into()],
            "design" => [
                "none",
                "grg",
                "rigid-diagonal",
                "lqr",
                "robust",
                "simon-mitter",
                "gains",
            ]
            .iter()
            .map(|m| m.to_string())
            .collect(),
            "loop" => vec!["open".into(), "closed".into()],
            _ => Vec::new(),
        }
    } else {
        Vec::new()
    };
    let matches: Vec<&String> = candidates.iter().filter(|c| c.starts_with(last)).collect();
    let Some(first) = matches.first() else {
        return line.to_string();
    };
    let mut prefix: String = first.to_string();
    for m in &matches[1..] {
        while !m.starts_with(&prefix) {
            prefix.pop();
        }
    }
    let head = &line[..line.len() - last.len()];
    if matches.len() == 1 {
        format!("{head}{prefix} ")
    } else {
        format!("{head}{prefix}")
    }
}
