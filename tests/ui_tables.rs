//! The workbench's tables on screen: numbers read back from the screen agree with the
//! tables' values to the precision shown (and keep their exponent), long keys keep their
//! right end, g/G/Home/End reach the first and last rows, ζ has fixed decimals, unstable
//! poles are marked `!` without colour and red with it, and the sensitivity export is the
//! CLI's table with its finite-difference check filled.
#![cfg(feature = "tui")]

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use flexarm::table::{Cell, Table};
use flexarm::tui::action::{Action, map_key};
use flexarm::tui::app::{App, Pane};
use flexarm::tui::update::update;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::style::Color;
use std::path::Path;

fn buffer(w: u16, h: u16, draw: impl FnOnce(&mut ratatui::Frame)) -> Buffer {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(draw).unwrap();
    t.backend().buffer().clone()
}

fn lines(buf: &Buffer) -> Vec<String> {
    buf.content()
        .chunks(buf.area.width as usize)
        .map(|row| row.iter().map(|c| c.symbol()).collect::<String>())
        .collect()
}

fn screen(app: &App, w: u16, h: u16) -> Vec<String> {
    lines(&buffer(w, h, |f| flexarm::tui::view::render(app, f)))
}

fn key(app: &mut App, code: KeyCode) {
    if let Some(a) = map_key(app, KeyEvent::new(code, KeyModifiers::NONE)) {
        let _ = update(app, a);
    }
}

fn open(path: &str, script: &str) -> App {
    let mut app = App::open(Path::new(path)).unwrap();
    flexarm::tui::script::run_script(&mut app, script, "t", (80, 24), None).unwrap();
    app
}

fn focus(app: &mut App, pane: Pane) {
    let _ = update(app, Action::FocusPane(pane.index()));
}

/// The cells of a screen line between the first two borders, split at blanks.
fn tokens(line: &str) -> Vec<String> {
    let inner = line.split(['│', '|']).nth(1).unwrap_or("");
    inner.split_whitespace().map(str::to_string).collect()
}

/// Whether a table line is marked unstable (`!` in the gutter), and its other cells.
fn split_mark(line: &str) -> (bool, Vec<String>) {
    let mut t = tokens(line);
    let marked = t.first().is_some_and(|w| w == "!");
    if marked {
        t.remove(0);
    }
    (marked, t)
}

/// The screen line of table row `i` (1-based index in the first column) in the first pane.
fn row_line(s: &[String], i: usize) -> Option<&String> {
    s.iter()
        .find(|l| split_mark(l).1.first() == Some(&i.to_string()))
}

/// Half a unit in the last digit a number's text shows (`8.1308e10`: 5e5, `2912.467`:
/// 5e-4, `112561`: 0.5).
fn half_ulp(text: &str) -> f64 {
    let (mantissa, exp) = match text.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().unwrap()),
        None => (text, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    0.5 * 10f64.powi(exp - decimals)
}

/// `text`, read back, is `x` to the precision it shows.
fn agrees(text: &str, x: f64) -> bool {
    let Ok(p) = text.parse::<f64>() else {
        return false;
    };
    (p - x).abs() <= half_ulp(text) * (1.0 + 1e-9) + 1e-300
}

fn num(c: &Cell) -> f64 {
    match c {
        Cell::Num(x) => *x,
        Cell::Int(i) => *i as f64,
        other => panic!("not a number: {other:?}"),
    }
}

/// Fig. 5.1 with a 1e20 Pa shoulder link: mode-controllability entries of order 1e10.
/// At 80x24 (one pane) and at 100x30 (beside the Parameters, narrower) every number on
/// screen reads back as the table's value to the digits shown, and every entry of 1e7 or
/// more keeps its exponent.
#[test]
fn controllability_numbers_read_back_with_their_exponent() {
    let mut app = open(
        "scenarios/fig5_1.toml",
        "set arm.links[0].youngs_modulus 7e20\n",
    );
    focus(&mut app, Pane::Controllability);
    let t = app.modal_table.clone().unwrap();
    let big = t.rows.iter().map(|r| num(&r[4])).fold(0.0, f64::max);
    assert!(
        big > 1e10,
        "condition numbers of order 1e10 expected, got {big}"
    );
    for (w, h) in [(80, 24), (100, 30)] {
        let s = screen(&app, w, h);
        let text = s.join("\n");
        for (i, r) in t.rows.iter().enumerate() {
            let line = row_line(&s, i + 1).unwrap_or_else(|| panic!("row {}:\n{text}", i + 1));
            assert!(!line.contains(".."), "a cut number at {w}x{h}:\n{text}");
            let tk = tokens(line);
            let shown = &tk[tk.len() - 3..];
            for (cell, tok) in r[2..5].iter().zip(shown) {
                let x = num(cell);
                assert!(agrees(tok, x), "{tok} is not {x} at {w}x{h}");
                if x.abs() >= 1e7 {
                    assert!(tok.contains('e'), "{tok} lost the exponent of {x}");
                }
            }
        }
    }
}

/// On a beam scenario, at every width where the Parameters pane is too narrow for a key,
/// the key is shown with its right end intact, the cut marked at the left (`…`, or `..`
/// with --ascii); and some width does cut one.
#[test]
fn long_keys_keep_their_right_end() {
    let mut app = App::open(Path::new("scenarios/girvin_tapb3.toml")).unwrap();
    let mut cut = 0;
    for ascii in [false, true] {
        app.ascii = ascii;
        let mark = if ascii { ".." } else { "…" };
        for w in 30..=60 {
            let s = lines(&buffer(w, 40, |f| {
                flexarm::tui::panes::params::render(&app, f, f.area(), true)
            }));
            // The rows follow the header line (`key value unit`).
            let header = s
                .iter()
                .position(|l| tokens(l).first().map(String::as_str) == Some("key"))
                .unwrap_or_else(|| panic!("{}", s.join("\n")));
            for (i, f) in app.fields.iter().enumerate().take(30) {
                let tok = tokens(&s[header + 1 + i])
                    .first()
                    .cloned()
                    .unwrap_or_default();
                if tok == f.key {
                    continue;
                }
                let tail = tok.strip_prefix(mark).unwrap_or_else(|| {
                    panic!("{} shown as {tok} at width {w}", f.key);
                });
                assert!(
                    f.key.ends_with(tail) && tail.len() >= 10,
                    "{} as {tok}",
                    f.key
                );
                cut += 1;
            }
        }
    }
    assert!(cut > 0, "no width was narrow enough to shorten a key");
}

/// g / G / Home / End select the first and last rows; the row counter and the last row
/// are on screen (the table scrolled to it).
#[test]
fn g_and_shift_g_jump_to_the_first_and_last_row() {
    let mut app = open("scenarios/fig5_1.toml", "");
    let n = app.fields.len();
    key(&mut app, KeyCode::Char('G'));
    assert_eq!(app.selected(Pane::Parameters), n - 1);
    let text = screen(&app, 80, 24).join("\n");
    assert!(text.contains(&format!("{n}/{n}")), "{text}");
    assert!(text.contains(&app.fields[n - 1].key), "{text}");
    key(&mut app, KeyCode::Char('g'));
    assert_eq!(app.selected(Pane::Parameters), 0);
    assert!(screen(&app, 80, 24).join("\n").contains(&format!("1/{n}")));
    focus(&mut app, Pane::Poles);
    let poles = app.pole_table().unwrap().rows.len();
    key(&mut app, KeyCode::End);
    assert_eq!(app.selected(Pane::Poles), poles - 1);
    assert!(
        screen(&app, 80, 24)
            .join("\n")
            .contains(&format!("{poles}/{poles}"))
    );
    key(&mut app, KeyCode::Home);
    assert_eq!(app.selected(Pane::Poles), 0);
}

/// The Poles pane: ζ with exactly 3 decimals (the table's damping rounded), ω with one
/// count of decimals for the column, Re and Im reading back to the digits shown, units in
/// the headers.
#[test]
fn poles_show_fixed_decimal_damping_and_units() {
    for (file, unit) in [
        ("scenarios/fig5_1.toml", "rad/s"),
        ("scenarios/example3.toml", "w_d"),
    ] {
        let mut app = open(file, "");
        focus(&mut app, Pane::Poles);
        let t = app.pole_table().unwrap().clone();
        let s = screen(&app, 80, 24);
        let text = s.join("\n");
        assert!(text.contains(&format!("Re [{unit}]")), "{text}");
        let mut omega_decimals = Vec::new();
        for (i, r) in t.rows.iter().enumerate() {
            let tk = tokens(row_line(&s, i + 1).unwrap());
            let (re, im, omega, zeta) = (&tk[1], &tk[2], &tk[3], &tk[4]);
            assert!(agrees(re, num(&r[1])) && agrees(im, num(&r[2])), "{tk:?}");
            assert!(agrees(omega, num(&r[3])), "{tk:?}");
            omega_decimals.push(omega.split_once('.').map_or(0, |(_, d)| d.len()));
            let d = num(&r[4]);
            assert_eq!(
                zeta.split_once('.').map(|(_, d)| d.len()),
                Some(3),
                "{zeta}"
            );
            assert_eq!(zeta, &format!("{:.3}", d + 0.0), "{tk:?}");
        }
        assert!(
            omega_decimals.windows(2).all(|w| w[0] == w[1]),
            "{omega_decimals:?}"
        );
    }
}

/// Example 3 with positive position feedback (u = +5 θ): unstable. With NO_COLOR the
/// rows of poles with Re > 0 are marked `!` (and only they) in the Poles and
/// Controllability panes, the Sensitivity title of an unstable pole says so, and the
/// root-locus rows with max Re > 0 are marked; with colour those rows are red.
#[test]
fn unstable_poles_are_marked_without_colour_and_red_with_it() {
    let zeros = |n: usize| vec!["0.0"; n].join(", ");
    let script = format!(
        "set control.gains [[5.0, {}], [0.0, 5.0, {}]]\nset control.method \"gains\"\n",
        zeros(11),
        zeros(10)
    );
    let mut app = open("scenarios/example3.toml", &script);
    app.color = false;
    let t = app.pole_table().unwrap().clone();
    let unstable: Vec<bool> = t.rows.iter().map(|r| num(&r[1]) > 0.0).collect();
    assert!(unstable.iter().any(|u| *u), "the design must be unstable");
    for pane in [Pane::Poles, Pane::Controllability] {
        focus(&mut app, pane);
        let s = screen(&app, 80, 24);
        for (i, u) in unstable.iter().enumerate() {
            let line = row_line(&s, i + 1).unwrap();
            assert_eq!(split_mark(line).0, *u, "{pane:?} row {}: {line}", i + 1);
        }
    }
    // Colour: the unstable rows' cells are red, the others not.
    app.color = true;
    focus(&mut app, Pane::Poles);
    let buf = buffer(80, 24, |f| flexarm::tui::view::render(&app, f));
    let s = lines(&buf);
    for (i, u) in unstable.iter().enumerate() {
        let y = s
            .iter()
            .position(|l| Some(l) == row_line(&s, i + 1))
            .unwrap();
        let red = (1..79).any(|x| buf[(x as u16, y as u16)].fg == Color::Red);
        assert_eq!(red, *u, "row {}", i + 1);
    }
    app.color = false;
    // The Sensitivity pane's title marks an unstable pole with `!`, and only those.
    focus(&mut app, Pane::Sensitivity);
    let poles = app.sens.as_ref().unwrap().poles.clone();
    let mut seen = 0;
    for _ in 0..poles.len() {
        let bad = poles[app.selected(Pane::Sensitivity)].re > 0.0;
        let top = screen(&app, 80, 24)[1].clone();
        assert_eq!(top.contains('!') && top.contains("unstable"), bad, "{top}");
        seen += usize::from(bad);
        key(&mut app, KeyCode::Char('l'));
    }
    assert!(seen > 0);
    // A root locus over the unstable design: every point has max Re > 0 and is marked.
    flexarm::tui::script::run_script(
        &mut app,
        "sweep arm.links[1].ei 0.5 2 4\n",
        "t",
        (80, 24),
        None,
    )
    .unwrap();
    focus(&mut app, Pane::RootLocus);
    let marked = screen(&app, 80, 40)
        .iter()
        .filter(|l| split_mark(l).0)
        .count();
    assert_eq!(marked, 4);
}

fn csv_rows(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(str::to_string).collect())
        .collect();
    (header, rows)
}

/// `:export sensitivity F.csv` on the second pole: the file is the CLI's `flexarm
/// sensitivity --poles 2 --format csv` byte for byte, its fd columns are filled and agree
/// with the analytic columns to the CLI's tolerance (FD_AGREE, relative), and the numbers
/// the pane shows read back as the file's.
#[test]
fn sensitivity_export_is_the_cli_table_with_its_check() {
    let mut app = open("scenarios/fig5_1.toml", "");
    focus(&mut app, Pane::Sensitivity);
    key(&mut app, KeyCode::Char('l'));
    let dir = std::env::temp_dir().join(format!("flexarm-ui-tables-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("s.csv");
    let line = format!("export sensitivity {}\n", path.display());
    flexarm::tui::script::run_script(&mut app, &line, "t", (80, 24), None).unwrap();
    let file = std::fs::read_to_string(&path).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flexarm"))
        .args([
            "sensitivity",
            "scenarios/fig5_1.toml",
            "--poles",
            "2",
            "--format",
            "csv",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(file, String::from_utf8(out.stdout).unwrap());
    let (header, rows) = csv_rows(&file);
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    let f = |r: &[String], n: &str| r[col(n)].parse::<f64>().unwrap();
    assert!(!rows.is_empty());
    let s = screen(&app, 80, 24);
    for r in &rows {
        for c in ["fd_re", "fd_im", "fd_err", "fd_rel_err"] {
            assert!(!r[col(c)].is_empty(), "{c} empty in {r:?}");
        }
        let (re, im, fre, fim) = (f(r, "re"), f(r, "im"), f(r, "fd_re"), f(r, "fd_im"));
        let diff = (fre - re).hypot(fim - im) / re.hypot(im).max(fre.hypot(fim));
        assert!(
            diff <= flexarm::design::sensitivity::FD_AGREE,
            "{r:?}: relative difference {diff}"
        );
        assert_eq!(r[col("fd_ok")], "*");
        // The pane's row of this gain: Re, Im, Re fd, Im fd as in the file.
        let gain = &r[col("gain")];
        let line = s.iter().find(|l| tokens(l).first() == Some(gain)).unwrap();
        let tk = tokens(line);
        for (tok, x) in tk[1..5].iter().zip([re, im, fre, fim]) {
            assert!(agrees(tok, x), "{gain}: {tok} is not {x}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A 50,000-row table scrolled to row 25,001 and to the last row: those rows are on
/// screen with the counter, the first row is not (only the visible window is drawn).
#[test]
fn long_tables_scroll_to_the_selection() {
    use flexarm::tui::panes::table_view::{View, render_table};
    let app = open("scenarios/fig5_1.toml", "");
    let mut t = Table::new("long", &[("value", ""), ("max_re", "")]);
    for i in 0..50_000 {
        t.rows
            .push(vec![Cell::Int(i + 1), Cell::Num(i as f64 * 1e-3 - 1.0)]);
    }
    for (sel, want) in [(25_000usize, "25001"), (49_999, "50000")] {
        let buf = buffer(80, 24, |f| {
            let view = View {
                title: "long".into(),
                widths: &[],
                selected: Some(sel),
            };
            render_table(&app, f, f.area(), true, &t, view);
        });
        let s = lines(&buf);
        let text = s.join("\n");
        assert!(text.contains(&format!("{}/50000", sel + 1)), "{text}");
        let row = s
            .iter()
            .find(|l| split_mark(l).1.first().map(String::as_str) == Some(want));
        let row = row.unwrap_or_else(|| panic!("row {want}:\n{text}"));
        // max_re > 0 from row 1002 on: marked unstable.
        assert!(split_mark(row).0, "{row}");
        assert!(row_line(&s, 1).is_none(), "{text}");
    }
}

/// With --ascii the table panes draw only ASCII (ζ as `zeta`, ω as `omega`, λ as
/// `lambda`, a shortened key marked `..`): every line of the pane, borders included.
#[test]
fn ascii_tables_are_ascii() {
    let mut app = open("scenarios/fig5_1.toml", "");
    app.ascii = true;
    for pane in [
        Pane::Parameters,
        Pane::Poles,
        Pane::Gains,
        Pane::Sensitivity,
        Pane::Controllability,
    ] {
        focus(&mut app, pane);
        let s = screen(&app, 80, 24);
        // The pane: from its top border to its bottom border (the bars are not tables).
        let top = s.iter().position(|l| l.starts_with('+')).unwrap();
        let bottom = s.iter().rposition(|l| l.starts_with('+')).unwrap();
        for l in &s[top..=bottom] {
            assert!(l.is_ascii(), "{pane:?}: {l}");
        }
        let text = s.join("\n");
        if pane == Pane::Poles {
            assert!(text.contains("zeta") && text.contains("omega"), "{text}");
        }
    }
}
