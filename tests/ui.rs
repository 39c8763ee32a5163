//! Workbench screens as plain-text snapshots (snapshots/), and editing through key events.
#![cfg(feature = "tui")]

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use flexarm::scenario::Scenario;
use flexarm::tui::action::map_key;
use flexarm::tui::app::App;
use flexarm::tui::update::update;
use flexarm::tui::view::render;
use ratatui::Terminal;
use ratatui::backend::TestBackend;

fn screen(app: &App, w: u16, h: u16) -> String {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| render(app, f)).unwrap();
    let buf = t.backend().buffer();
    buf.content()
        .chunks(buf.area.width as usize)
        .map(|row| {
            row.iter()
                .map(|c| c.symbol())
                .collect::<String>()
                .trim_end()
                .to_string()
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn snap(name: &str, text: &str) {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_prepend_module_to_snapshot(false);
    s.set_omit_expression(true);
    s.bind(|| insta::assert_snapshot!(name, text));
}

fn key(app: &mut App, code: KeyCode) {
    if let Some(a) = map_key(app, KeyEvent::new(code, KeyModifiers::NONE)) {
        let _ = update(app, a);
    }
}

fn type_str(app: &mut App, s: &str) {
    for c in s.chars() {
        key(app, KeyCode::Char(c));
    }
}

fn default_app() -> App {
    App::new(Scenario::default_scenario(), None)
}

/// Every pane at 80x24 and 120x40. The arm panes come from Fig. 5.1's scenario (Example
/// 2, GRG) after a sweep and a simulation; the Beam pane from TAPB3.
#[test]
fn snapshots_of_every_pane_at_80x24_and_120x40() {
    use flexarm::tui::app::Pane;
    let arm = "scenarios/fig5_1.toml";
    let beam = "scenarios/girvin_tapb3.toml";
    // Relative paths (cargo runs tests in the package root): the Parameters title shows
    // the path as given, and a snapshot must not depend on where the clone lives.
    let mut app = App::open(std::path::Path::new(arm)).unwrap();
    let script = "sweep control.omega 200 1200 12\nsimulate\n";
    flexarm::tui::script::run_script(&mut app, script, "ui", (80, 24), None).unwrap();
    let mut beam_app = App::open(std::path::Path::new(beam)).unwrap();
    for pane in Pane::ALL {
        let a = if pane == Pane::Beam {
            &mut beam_app
        } else {
            &mut app
        };
        let _ = update(a, flexarm::tui::action::Action::FocusPane(pane.index()));
        let name = pane.table_name();
        snap(&format!("pane_{name}_80x24"), &screen(a, 80, 24));
        snap(&format!("pane_{name}_120x40"), &screen(a, 120, 40));
    }
    app.focus = Pane::Poles;
    key(&mut app, KeyCode::Char('?'));
    snap("help_80x24", &screen(&app, 80, 24));
    snap("help_120x40", &screen(&app, 120, 40));
}

#[test]
fn small_terminals_say_so_and_resizes_do_not_panic() {
    let app = default_app();
    let s = screen(&app, 59, 16);
    assert!(s.contains("terminal too small"), "{s}");
    for (w, h) in [
        (20, 5),
        (1, 1),
        (60, 16),
        (200, 60),
        (61, 17),
        (109, 30),
        (110, 30),
    ] {
        let _ = screen(&app, w, h);
    }
}

/// Edit arm.links[1].ei through key events: the closed-loop poles change; an invalid
/// value is refused with the reason and the old value and poles kept.
#[test]
fn editing_a_parameter_recomputes_the_poles() {
    let mut app = default_app();
    let before = app.closed_table.clone().unwrap();
    let idx = app
        .fields
        .iter()
        .position(|f| f.key == "arm.links[1].ei")
        .unwrap();
    for _ in 0..idx {
        key(&mut app, KeyCode::Char('j'));
    }
    assert_eq!(
        app.fields[app.selected(flexarm::tui::app::Pane::Parameters)].key,
        "arm.links[1].ei"
    );
    // Invalid: negative stiffness.
    key(&mut app, KeyCode::Enter);
    for _ in 0..5 {
        key(&mut app, KeyCode::Backspace);
    }
    type_str(&mut app, "-2");
    key(&mut app, KeyCode::Enter);
    assert!(
        app.status.contains("refused") && app.status.contains("must be > 0"),
        "{}",
        app.status
    );
    assert_eq!(app.closed_table.as_ref().unwrap(), &before);
    key(&mut app, KeyCode::Esc);
    assert_eq!(app.fields[idx].value, "1.0");
    // Valid: EI2 = 0.5 lowers the flexible poles.
    key(&mut app, KeyCode::Enter);
    for _ in 0..5 {
        key(&mut app, KeyCode::Backspace);
    }
    type_str(&mut app, "0.5");
    key(&mut app, KeyCode::Enter);
    assert_eq!(app.fields[idx].value, "0.5");
    let after = app.closed_table.clone().unwrap();
    assert_ne!(after, before);
    // The fastest oscillatory (flexible) pole: lower with a softer second link.
    let num = |c: &flexarm::table::Cell| match c {
        flexarm::table::Cell::Num(x) => *x,
        _ => f64::NAN,
    };
    let mag = |t: &flexarm::table::Table| {
        t.rows
            .iter()
            .filter(|r| num(&r[2]) > 0.0)
            .map(|r| num(&r[3]))
            .fold(0.0, f64::max)
    };
    assert!(mag(&after) < mag(&before));
    assert!(app.dirty());
    // Undo restores the original poles exactly; q then asks before quitting.
    key(&mut app, KeyCode::Char('u'));
    assert_eq!(app.closed_table.as_ref().unwrap(), &before);
    if let Some(a) = map_key(
        &app,
        KeyEvent::new(KeyCode::Char('r'), KeyModifiers::CONTROL),
    ) {
        let _ = update(&mut app, a);
    }
    assert_ne!(app.closed_table.as_ref().unwrap(), &before);
    key(&mut app, KeyCode::Char('q'));
    assert!(!app.quit);
    key(&mut app, KeyCode::Char('d'));
    assert!(app.quit);
}

const JOINT_PD: &str = "tests/fixtures/edge/workbench_joint_pd.toml";

/// The verdict strip at 80x24: collocated joint PD on Example 3's arm is stable (a passive
/// loop), and flipping the shoulder's angle gain (positive position feedback) puts a real
/// pole in the right half-plane: UNSTABLE, marked `!` without colour, on the Parameters
/// pane (no key pressed to look at the poles). The dominant poles shown agree with the
/// library's pole table to the strip's 4 significant digits.
#[test]
fn verdict_strip_says_stable_and_unstable_at_80x24() {
    let mut app = App::open(std::path::Path::new(JOINT_PD)).unwrap();
    app.color = false;
    let s = screen(&app, 80, 24);
    snap("verdict_stable_80x24", &s);
    let strip: Vec<&str> = s.lines().rev().skip(2).take(2).collect();
    assert!(strip[1].starts_with("stable | closed loop (gains)"), "{s}");
    assert!(!s.contains("UNSTABLE"));
    flexarm::tui::command::execute(&mut app, "set control.gains[0][0] 16").unwrap();
    let s = screen(&app, 80, 24);
    snap("verdict_unstable_80x24", &s);
    assert!(s.contains("! UNSTABLE (1 RHP)"), "{s}");
    // The right-half-plane pole, from the library's closed-loop table, in the strip.
    let t = app.closed_table.as_ref().unwrap();
    let re = t
        .rows
        .iter()
        .filter_map(|r| match r[1] {
            flexarm::table::Cell::Num(x) => Some(x),
            _ => None,
        })
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(re > 0.0);
    assert!(
        s.contains(&format!("!{}", flexarm::tui::verdict::short(re))),
        "{s}"
    );
    assert!(s.contains(&format!("max Re {}", flexarm::tui::verdict::short(re))));
}

/// A root locus made before an edit says it is stale, naming the key that changed; undoing
/// the edit makes it current again (the scenario equals the one it came from), which its
/// border says too.
#[test]
fn a_result_from_an_earlier_state_is_marked_stale() {
    use flexarm::tui::app::Pane;
    let mut app = default_app();
    let script = "sweep control.omega 2 6 5\npane locus\nset arm.theta2 10\n";
    flexarm::tui::script::run_script(&mut app, script, "ui", (80, 24), None).unwrap();
    assert_eq!(app.focus, Pane::RootLocus);
    let s = screen(&app, 80, 24);
    snap("stale_locus_80x24", &s);
    assert!(s.contains("stale: arm.theta2 changed since"), "{s}");
    key(&mut app, KeyCode::Char('u'));
    let s = screen(&app, 80, 24);
    assert!(!s.contains("stale:"), "{s}");
    assert!(s.contains("of untitled, current"), "{s}");
}

/// `--ascii`: every pane, the help and the verdict strip are pure ASCII at 80x24 and 120x40.
#[test]
fn ascii_screens_are_pure_ascii() {
    use flexarm::tui::app::Pane;
    let mut app = App::open(std::path::Path::new("scenarios/fig5_1.toml")).unwrap();
    let script = "sweep control.omega 200 1200 6\nsimulate\n";
    flexarm::tui::script::run_script(&mut app, script, "ui", (80, 24), None).unwrap();
    let mut beam = App::open(std::path::Path::new("scenarios/girvin_tapb3.toml")).unwrap();
    for a in [&mut app, &mut beam] {
        a.ascii = true;
        for pane in Pane::ALL {
            let _ = update(a, flexarm::tui::action::Action::FocusPane(pane.index()));
            for (w, h) in [(80, 24), (120, 40)] {
                let s = screen(a, w, h);
                let bad: Vec<char> = s.chars().filter(|c| !c.is_ascii()).collect();
                assert!(bad.is_empty(), "{pane:?} {w}x{h}: {bad:?}\n{s}");
            }
        }
        key(a, KeyCode::Char('?'));
        assert!(screen(a, 80, 24).is_ascii());
    }
}
