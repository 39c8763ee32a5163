//! The shipped scenarios (every `scenarios/*.toml`), embedded in the binary so they can be
//! opened by name from any directory: `flexarm example3`, `:load fig5_1`, `:e fig5_1.toml`.
//! A file that exists wins over a name ([`resolve`]).

use std::path::Path;

/// (name, file text) of every shipped scenario, in name order (the file is
/// `scenarios/NAME.toml`; a test checks this table against the directory).
pub const EXAMPLES: &[(&str, &str)] = &[
    (
        "aluminium_link_si",
        include_str!("../../scenarios/aluminium_link_si.toml"),
    ),
    ("example1", include_str!("../../scenarios/example1.toml")),
    ("example2", include_str!("../../scenarios/example2.toml")),
    ("example3", include_str!("../../scenarios/example3.toml")),
    ("fig5_1", include_str!("../../scenarios/fig5_1.toml")),
    ("fig5_4a", include_str!("../../scenarios/fig5_4a.toml")),
    ("fig5_5", include_str!("../../scenarios/fig5_5.toml")),
    ("fig5_6", include_str!("../../scenarios/fig5_6.toml")),
    ("fig5_7", include_str!("../../scenarios/fig5_7.toml")),
    ("fig5_9", include_str!("../../scenarios/fig5_9.toml")),
    (
        "girvin_appendix_d",
        include_str!("../../scenarios/girvin_appendix_d.toml"),
    ),
    (
        "girvin_r3_equal",
        include_str!("../../scenarios/girvin_r3_equal.toml"),
    ),
    (
        "girvin_r3_half_end",
        include_str!("../../scenarios/girvin_r3_half_end.toml"),
    ),
    (
        "girvin_table4_5_a06",
        include_str!("../../scenarios/girvin_table4_5_a06.toml"),
    ),
    (
        "girvin_tapb3",
        include_str!("../../scenarios/girvin_tapb3.toml"),
    ),
    (
        "girvin_uniform_w05",
        include_str!("../../scenarios/girvin_uniform_w05.toml"),
    ),
    (
        "kane_spinup",
        include_str!("../../scenarios/kane_spinup.toml"),
    ),
];

/// Where a scenario argument points: a file, or an embedded example.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source<'a> {
    /// A path on disk (it may not exist: reading it then says so).
    File(&'a Path),
    /// An embedded example: its name and text.
    Example(&'static str, &'static str),
}

/// The embedded example named `name` (`fig5_1`, `fig5_1.toml`), with its text.
pub fn find(name: &str) -> Option<(&'static str, &'static str)> {
    let stem = name.strip_suffix(".toml").unwrap_or(name);
    EXAMPLES.iter().copied().find(|(n, _)| *n == stem)
}

/// What `arg` opens: the file when it exists; else the embedded example it names, as a
/// bare name (`example3`, `fig5_1.toml`) or a path into a `scenarios` directory
/// (`scenarios/fig5_1.toml`, so the shipped hints work outside the repository); else the
/// file (whose read error says it is missing).
pub fn resolve(arg: &Path) -> Source<'_> {
    if arg.exists() {
        return Source::File(arg);
    }
    let parent_ok = match arg.parent() {
        None => true,
        Some(p) => p.as_os_str().is_empty() || p.file_name().is_some_and(|n| n == "scenarios"),
    };
    let named = arg
        .file_name()
        .and_then(|n| n.to_str())
        .filter(|_| parent_ok)
        .and_then(find);
    match named {
        Some((name, text)) => Source::Example(name, text),
        None => Source::File(arg),
    }
}

/// The `description` of a scenario's text (its first line when long: `max` characters
/// at most, cut at a word with `..`); empty when it has none.
pub fn description(text: &str, max: usize) -> String {
    let d = toml::from_str::<toml::Table>(text)
        .ok()
        .and_then(|t| {
            t.get("description")
                .and_then(|d| d.as_str())
                .map(str::to_string)
        })
        .unwrap_or_default();
    let d = d.split_whitespace().collect::<Vec<_>>().join(" ");
    if d.chars().count() <= max {
        return d;
    }
    let mut out = String::new();
    for w in d.split(' ') {
        if out.chars().count() + w.chars().count() + 3 > max {
            break;
        }
        if !out.is_empty() {
            out.push(' ');
        }
        out.push_str(w);
    }
    out.push_str("..");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_resolve_and_files_win() {
        assert_eq!(find("fig5_1.toml").map(|e| e.0), Some("fig5_1"));
        assert_eq!(find("nope"), None);
        let p = Path::new("scenarios/nonexistent-dir/fig5_1.toml");
        assert_eq!(resolve(p), Source::File(p));
        let p = Path::new("/no/such/scenarios/example3.toml");
        assert!(matches!(resolve(p), Source::Example("example3", _)));
        // This file exists (cargo runs unit tests in the package root).
        let p = Path::new("Cargo.toml");
        assert_eq!(resolve(p), Source::File(p));
    }

    #[test]
    fn descriptions_are_cut_at_a_word() {
        let t = "description = \"one two three four\"\n";
        assert_eq!(description(t, 80), "one two three four");
        assert_eq!(description(t, 12), "one two..");
        assert_eq!(description("x = 1", 10), "");
    }
}
