//! Issue 11: no command prints a non-finite number with exit 0. Arm inputs whose derived
//! quantities overflow or underflow a 64-bit float are input errors at load (exit 2, located
//! at the key, naming the quantity); and the global output guard refuses any table with a
//! NaN or infinite number cell (exit 1, naming table, column and row).
//!
//! The fixtures in tests/fixtures/edge/finite_*.toml carry the `# expect: KEY at LINE:COL`
//! header of tests/fixtures/bad/.

mod common;
use common::flexarm;

use flexarm::cli::{CliError, Format, render};
use flexarm::table::{Cell, Table};

/// `(key, line)` of a fixture's `# expect: KEY at LINE:COL` line.
fn expect(path: &str) -> (String, usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let e = text
        .lines()
        .find_map(|l| l.strip_prefix("# expect:"))
        .unwrap()
        .trim();
    let (key, at) = e.rsplit_once(" at ").unwrap();
    let line = at.split(':').next().unwrap().parse().unwrap();
    (key.to_string(), line)
}

/// Every command that loads the arm refuses the file with exit 2 and the located message.
fn refused(path: &str, says: &[&str]) {
    let (key, line) = expect(path);
    // The fixture's line really holds the key's last segment.
    let text = std::fs::read_to_string(path).unwrap();
    let last = key.rsplit('.').next().unwrap();
    let at = text.lines().nth(line - 1).unwrap();
    assert!(at.trim_start().starts_with(last), "{path}:{line}: {at}");
    for cmd in ["check", "poles", "gains", "simulate"] {
        let (code, out, err) = flexarm(&[cmd, path]);
        assert_eq!(code, 2, "{cmd} {path}: {out}{err}");
        assert!(out.is_empty(), "{cmd}: printed {out}");
        let located = format!("{path}:{line}:");
        assert!(err.contains(&located), "{cmd}: {err} (want {located})");
        assert!(
            err.contains(&format!("{key}:")),
            "{cmd}: {err} (want {key})"
        );
        for s in says {
            assert!(err.contains(s), "{cmd}: {err} (want {s:?})");
        }
    }
}

/// outer_diameter = 6e98: D⁴ = 1.3e395 overflows, so EI = E·π(D⁴−d⁴)/64 = inf.
#[test]
fn outer_diameter_6e98_is_an_input_error() {
    refused(
        "tests/fixtures/edge/finite_outer_diameter_6e98.toml",
        &["EI = E·π(D⁴−d⁴)/64 = inf", "too large"],
    );
}

/// A link length of 5e-324: λ = X/l overflows and φ'(l) is NaN; the first derived value
/// that fails (the root inertia, m l²/3 underflowing) is named.
#[test]
fn link_length_5e_324_is_an_input_error() {
    refused(
        "tests/fixtures/edge/finite_link_length_5e-324.toml",
        &["= 0: too small"],
    );
}

/// The same overflow given by `--set` on a valid file is located at the key too.
#[test]
fn overflow_by_set_is_an_input_error() {
    let (code, _, err) = flexarm(&[
        "poles",
        "scenarios/example3.toml",
        "--set",
        "arm.links[1].ei=1e300",
        "--set",
        "arm.links[0].ei=1e-300",
    ]);
    // EI2/EI1 = 1e600 overflows: a derived group, refused at load.
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("EI2/EI1 = inf"), "{err}");
}

fn table_with(value: f64) -> Table {
    let mut t = Table::new("energy test", &[("t", "s"), ("energy", "J")]);
    t.rows.push(vec![Cell::Num(0.0), Cell::Num(1.0)]);
    t.rows.push(vec![Cell::Num(0.5), Cell::Num(value)]);
    t.rows.push(vec![
        Cell::Num(1.0),
        Cell::Text("NaN is fine as text".into()),
    ]);
    t
}

/// The output guard: a table with NaN, inf or −inf in a number cell fails in every format
/// with the typed error naming table, column and row (1-based), exit 1.
#[test]
fn guard_refuses_non_finite_cells() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let t = table_with(bad);
        for format in [Format::Text, Format::Csv, Format::Json] {
            let e = render(&t, format).unwrap_err();
            assert_eq!(e.exit_code(), 1);
            let CliError::NonFinite(n) = &e else {
                panic!("{e:?}")
            };
            assert_eq!(n.table, "energy test");
            assert_eq!(n.column, "energy");
            assert_eq!(n.row, 2);
            assert!(n.value.is_nan() == bad.is_nan());
            let m = e.to_string();
            assert!(
                m.contains("energy test") && m.contains("column energy, row 2"),
                "{m}"
            );
        }
    }
    // Finite numbers (the largest and the smallest subnormal) pass.
    for good in [f64::MAX, -f64::MAX, 5e-324, 0.0] {
        assert!(render(&table_with(good), Format::Json).is_ok());
    }
}
