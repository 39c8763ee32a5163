//! Tab in the command bar: the candidates for the word before the cursor. Command names;
//! scenario keys for `set` and `sweep` (and the key's value after it); tables for
//! `export`, panes, presets, methods, loops; command names for `help`; file paths for
//! `load`, `e`, `save`, `w`, `wq` and `export` (relative to the current directory,
//! directories ending in `/`, `.toml` files first), and the embedded examples' names for
//! `load` and `e`.

use super::{ALIASES, COMMANDS};
use crate::scenario::examples::EXAMPLES;
use crate::tui::app::{App, Pane};
use std::path::Path;

/// At most this many directory entries are read for a path completion (a huge directory
/// must not stall a key press).
const MAX_ENTRIES: usize = 5000;

/// The candidates for one word of a command line.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Completion {
    /// Where the word starts, in characters from the start of the line.
    pub start: usize,
    /// The words that can replace it, in the order shown.
    pub items: Vec<String>,
}

/// The candidates for the last word of `line` (the text before the cursor).
pub fn candidates(app: &App, line: &str) -> Completion {
    let (head, word) = match line.rfind(' ') {
        Some(i) => (&line[..i], &line[i + 1..]),
        None => ("", line),
    };
    let start = line.chars().count().saturating_sub(word.chars().count());
    let prior: Vec<&str> = head.split_whitespace().collect();
    let all: Vec<String> = match prior.as_slice() {
        [] => COMMANDS.iter().map(|(c, _)| c.to_string()).collect(),
        [cmd, rest @ ..] => arguments(app, cmd, rest, word),
    };
    let items = all.into_iter().filter(|c| c.starts_with(word)).collect();
    Completion { start, items }
}

/// The candidates for argument `done.len() + 1` of `cmd` (`word` is what is typed of it:
/// file paths are listed in the directory it names).
fn arguments(app: &App, cmd: &str, done: &[&str], word: &str) -> Vec<String> {
    let words = |list: &[&str]| list.iter().map(|m| m.to_string()).collect();
    match (cmd, done) {
        ("set" | "sweep", []) => app.fields.iter().map(|f| f.key.clone()).collect(),
        ("set", [key]) => app
            .fields
            .iter()
            .filter(|f| f.key == *key)
            .map(|f| f.value.clone())
            .collect(),
        ("export", []) | ("pane", []) => Pane::ALL
            .iter()
            .map(|p| p.table_name().to_string())
            .collect(),
        ("export", [_]) | ("save" | "w" | "wq", []) => paths(word, false),
        ("load" | "e", []) => {
            let mut v = paths(word, true);
            if !word.contains('/') {
                // After the .toml files of the directory, before its subdirectories.
                let at = v.iter().take_while(|p| p.ends_with(".toml")).count();
                let names = EXAMPLES.iter().map(|(n, _)| n.to_string());
                v.splice(at..at, names);
            }
            v
        }
        ("formulation", []) => words(&["maizza-neto-1974", "consistent"]),
        ("design", []) => words(&[
            "none",
            "grg",
            "rigid-diagonal",
            "lqr",
            "robust",
            "simon-mitter",
            "gains",
        ]),
        ("loop", []) => words(&["open", "closed"]),
        ("simulate", []) => words(&["nonlinear"]),
        ("help", []) => COMMANDS
            .iter()
            .chain(ALIASES)
            .map(|(c, _)| c.to_string())
            .collect(),
        _ => Vec::new(),
    }
}

/// The entries of the directory `word` names (its part up to the last `/`; the current
/// directory without one) whose names start as its last part does, as words to put in
/// place of `word`: directories end with `/`; hidden entries only when asked for with a
/// leading `.`; `.toml` files first when `toml_first`, then directories, then the rest,
/// each in name order.
pub fn paths(word: &str, toml_first: bool) -> Vec<String> {
    let (dir, stem) = match word.rfind('/') {
        Some(i) => (&word[..=i], &word[i + 1..]),
        None => ("", word),
    };
    let read = if dir.is_empty() {
        std::fs::read_dir(".")
    } else {
        std::fs::read_dir(Path::new(dir))
    };
    let Ok(entries) = read else {
        return Vec::new();
    };
    let mut found: Vec<(u8, String)> = entries
        .take(MAX_ENTRIES)
        .filter_map(Result::ok)
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            if !name.starts_with(stem) || (name.starts_with('.') && !stem.starts_with('.')) {
                return None;
            }
            // A link to a directory is followed, as a shell does.
            let is_dir = std::fs::metadata(e.path()).is_ok_and(|m| m.is_dir());
            let rank = match (is_dir, toml_first && name.ends_with(".toml")) {
                (true, _) => 1,
                (false, true) => 0,
                (false, false) => 2,
            };
            let slash = if is_dir { "/" } else { "" };
            Some((rank, format!("{dir}{name}{slash}")))
        })
        .collect();
    found.sort();
    found.into_iter().map(|(_, p)| p).collect()
}

/// The longest start every candidate shares (whole characters).
pub fn common_prefix(items: &[String]) -> String {
    let Some(first) = items.first() else {
        return String::new();
    };
    let mut n = first.chars().count();
    for it in &items[1..] {
        n = n.min(
            first
                .chars()
                .zip(it.chars())
                .take_while(|(a, b)| a == b)
                .count(),
        );
    }
    first.chars().take(n).collect()
}

/// A single candidate as put into the line: a directory stays open for the next Tab,
/// anything else is followed by a space.
pub fn finished(item: &str) -> String {
    if item.ends_with('/') {
        item.to_string()
    } else {
        format!("{item} ")
    }
}

/// How the candidate list shows a candidate: a path by its last part (`fig5_1.toml`,
/// `scenarios/`), anything else whole.
pub fn shown(item: &str) -> &str {
    let trimmed = item.strip_suffix('/').unwrap_or(item);
    match trimmed.rfind('/') {
        Some(i) => &item[i + 1..],
        None => item,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn common_prefix_and_shown_forms() {
        let v = vec!["simulate".to_string(), "set".into(), "shift".into()];
        assert_eq!(common_prefix(&v), "s");
        assert_eq!(common_prefix(&v[1..2]), "set");
        assert_eq!(common_prefix(&[]), "");
        assert_eq!(shown("scenarios/fig5_1.toml"), "fig5_1.toml");
        assert_eq!(shown("a/scenarios/"), "scenarios/");
        assert_eq!(shown("set"), "set");
        assert_eq!(finished("scenarios/"), "scenarios/");
        assert_eq!(finished("set"), "set ");
    }

    #[test]
    fn paths_list_the_directory_toml_first_and_dirs_with_a_slash() {
        // Unit tests run in the package root.
        let v = paths("scenarios/fig5_", true);
        assert!(v.iter().all(|p| p.starts_with("scenarios/fig5_")), "{v:?}");
        assert!(v.contains(&"scenarios/fig5_1.toml".to_string()), "{v:?}");
        let v = paths("", true);
        let first_dir = v.iter().position(|p| p.ends_with('/'));
        let last_toml = v.iter().rposition(|p| p.ends_with(".toml"));
        assert!(v.contains(&"scenarios/".to_string()), "{v:?}");
        assert!(last_toml < first_dir, "{v:?}");
    }
}
