//! Keys and discovery: readline editing of the command bar and the value editor, modifiers
//! never ignored in normal mode, the scrollable and searchable help, Tab's candidate list,
//! the vim aliases, and the embedded examples opened by name from any directory.
#![cfg(feature = "tui")]

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use flexarm::scenario::Scenario;
use flexarm::scenario::examples::{self, EXAMPLES, Source};
use flexarm::tui::action::{Action, help_entries, map_key};
use flexarm::tui::app::{App, Mode, Pane};
use flexarm::tui::command::{ALIASES, COMMANDS};
use flexarm::tui::script::screen_text;
use flexarm::tui::update::update;
use std::path::{Path, PathBuf};

const CTRL: KeyModifiers = KeyModifiers::CONTROL;
const ALT: KeyModifiers = KeyModifiers::ALT;
const NONE: KeyModifiers = KeyModifiers::NONE;

fn snap(name: &str, text: &str) {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_prepend_module_to_snapshot(false);
    s.set_omit_expression(true);
    s.bind(|| insta::assert_snapshot!(name, text));
}

fn press(app: &mut App, code: KeyCode, m: KeyModifiers) {
    if let Some(a) = map_key(app, KeyEvent::new(code, m)) {
        let _ = update(app, a);
    }
}

fn ch(app: &mut App, c: char, m: KeyModifiers) {
    press(app, KeyCode::Char(c), m);
}

fn type_str(app: &mut App, s: &str) {
    for c in s.chars() {
        ch(app, c, NONE);
    }
}

/// The command bar's text and cursor.
fn bar(app: &App) -> (String, usize) {
    match &app.mode {
        Mode::Command { line, .. } | Mode::Editing { line } => (line.text(), line.cursor()),
        m => panic!("no line open: {m:?}"),
    }
}

fn default_app() -> App {
    App::new(Scenario::default_scenario(), None)
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexarm-ui-keys-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A copy of example3.toml in a scratch directory, opened.
fn app_on_copy(name: &str) -> (App, PathBuf, String) {
    let dir = scratch(name);
    let path = dir.join("work.toml");
    let text = std::fs::read_to_string("scenarios/example3.toml").unwrap();
    std::fs::write(&path, &text).unwrap();
    (App::open(&path).unwrap(), path, text)
}

fn run(app: &mut App, line: &str) {
    let _ = update(app, Action::Run(line.into()));
}

/// Ctrl-W, Ctrl-U, Ctrl-K, Home/End, Ctrl-A/E, Alt-b/f and insertion in the middle, in the
/// command bar, each against the line it must leave.
#[test]
fn the_command_bar_edits_as_readline() {
    let mut app = default_app();
    ch(&mut app, ':', NONE);
    type_str(&mut app, "set arm.links[0].ei 2");
    ch(&mut app, 'w', CTRL);
    assert_eq!(bar(&app), ("set arm.links[0].ei ".into(), 20));
    ch(&mut app, 'w', CTRL);
    assert_eq!(bar(&app), ("set ".into(), 4));
    // Home, then insert in front; End, then append.
    press(&mut app, KeyCode::Home, NONE);
    type_str(&mut app, "x");
    assert_eq!(bar(&app), ("xset ".into(), 1));
    ch(&mut app, 'e', CTRL);
    type_str(&mut app, "y");
    assert_eq!(bar(&app), ("xset y".into(), 6));
    ch(&mut app, 'a', CTRL);
    press(&mut app, KeyCode::Delete, NONE);
    assert_eq!(bar(&app), ("set y".into(), 0));
    // Ctrl-U kills to the start only.
    ch(&mut app, 'e', CTRL);
    press(&mut app, KeyCode::Left, NONE);
    ch(&mut app, 'u', CTRL);
    assert_eq!(bar(&app), ("y".into(), 0));
    // Ctrl-K kills to the end.
    ch(&mut app, 'e', CTRL);
    press(&mut app, KeyCode::Backspace, NONE);
    type_str(&mut app, "sweep control.omega 1 2 3");
    for _ in 0..3 {
        press(&mut app, KeyCode::Left, NONE);
    }
    ch(&mut app, 'k', CTRL);
    assert_eq!(bar(&app), ("sweep control.omega 1 ".into(), 22));
    // Word moves: Alt-b twice lands on "control", Ctrl-Right after it, insert there.
    ch(&mut app, 'b', ALT);
    ch(&mut app, 'b', ALT);
    assert_eq!(bar(&app).1, 6);
    press(&mut app, KeyCode::Right, CTRL);
    type_str(&mut app, "X");
    assert_eq!(bar(&app), ("sweep control.omegaX 1 ".into(), 20));
    ch(&mut app, 'f', ALT);
    assert_eq!(bar(&app).1, 22);
    // An unmapped combination types nothing.
    ch(&mut app, 'z', CTRL);
    ch(&mut app, 'q', ALT);
    assert_eq!(bar(&app).0, "sweep control.omegaX 1 ");
}

/// The value editor edits the same way; a long value scrolls so the cursor (at the end)
/// stays visible at 80x24, and Enter applies the text with the edit made in the middle.
#[test]
fn the_value_editor_edits_in_the_middle_and_scrolls_to_the_cursor() {
    let mut app = default_app();
    let idx = app
        .fields
        .iter()
        .position(|f| f.key == "arm.links[1].ei")
        .unwrap();
    for _ in 0..idx {
        ch(&mut app, 'j', NONE);
    }
    press(&mut app, KeyCode::Enter, NONE);
    // Replace the value by 0.25 typed as "0.5", cursor moved to insert "2" after "0.".
    ch(&mut app, 'u', CTRL);
    type_str(&mut app, "0.5");
    press(&mut app, KeyCode::Left, NONE);
    type_str(&mut app, "2");
    assert_eq!(bar(&app), ("0.25".into(), 3));
    // A long value: its end, where the cursor is, is on the screen.
    ch(&mut app, 'e', CTRL);
    type_str(&mut app, &"0".repeat(90));
    type_str(&mut app, "123456789");
    let s = screen_text(&app, 80, 24);
    assert!(s.contains("000123456789"), "{s}");
    // Ctrl-W deletes it all; the value applied is the one typed.
    ch(&mut app, 'w', CTRL);
    type_str(&mut app, "0.25");
    press(&mut app, KeyCode::Enter, NONE);
    assert_eq!(app.mode, Mode::Normal);
    assert_eq!(app.fields[idx].value, "0.25");
}

/// In normal mode Ctrl-W does not save, Ctrl-U does not undo, Alt-x does not export and
/// Ctrl-q does not quit: the file keeps its bytes and the edit stays.
#[test]
fn modifiers_are_not_ignored_in_normal_mode() {
    let (mut app, path, text) = app_on_copy("mods");
    run(&mut app, "set arm.links[1].ei 0.5");
    assert!(app.dirty());
    let edited = app.scenario.clone();
    ch(&mut app, 'w', CTRL);
    ch(&mut app, 'u', CTRL);
    ch(&mut app, 'q', CTRL);
    ch(&mut app, 'x', ALT);
    ch(&mut app, 'j', ALT);
    assert_eq!(app.mode, Mode::Normal);
    assert!(!app.quit);
    assert_eq!(app.scenario, edited, "Ctrl-U undid the edit");
    assert_eq!(app.selected(Pane::Parameters), 0, "Alt-j moved");
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        text,
        "Ctrl-W saved"
    );
    // The plain keys still do their work.
    ch(&mut app, 'u', NONE);
    assert_ne!(app.scenario, edited);
    ch(&mut app, 'r', CTRL);
    assert_eq!(app.scenario, edited);
}

/// The help at 80x24 opened with `?` and taken to its end (G) shows the last command and
/// its position; g goes back to the first key; every key and command is reachable.
#[test]
fn help_scrolls_to_its_end_at_80x24() {
    let mut app = default_app();
    ch(&mut app, '?', NONE);
    let n = help_entries().len();
    let first = screen_text(&app, 80, 24);
    assert!(first.contains(&format!("1/{n}")), "{first}");
    ch(&mut app, 'G', KeyModifiers::SHIFT);
    let s = screen_text(&app, 80, 24);
    snap("help_end_80x24", &s);
    let last = ALIASES.last().unwrap().0;
    assert!(s.contains(&format!(":{last} ")), "{s}");
    assert!(s.contains(&format!("{n}/{n}")), "{s}");
    // Every line appears on some screen while scrolling down with j.
    ch(&mut app, 'g', NONE);
    let mut seen = String::new();
    for _ in 0..n {
        seen.push_str(&screen_text(&app, 80, 24));
        ch(&mut app, 'j', NONE);
    }
    for (c, _) in COMMANDS.iter().chain(ALIASES) {
        assert!(seen.contains(&format!(":{c} ")), ":{c} never shown");
    }
    for e in help_entries().iter().filter(|e| !e.key.is_empty()) {
        assert!(seen.contains(e.key.as_str()), "{} never shown", e.key);
    }
    // Esc closes.
    press(&mut app, KeyCode::Esc, NONE);
    assert_eq!(app.mode, Mode::Normal);
}

/// `/` TEXT Enter finds the line, n the next one, N the previous; `:help COMMAND` opens at
/// the command.
#[test]
fn help_is_searchable_and_opens_at_a_command() {
    let entries = help_entries();
    let at = |app: &App| match &app.mode {
        Mode::Help { cursor, .. } => *cursor,
        m => panic!("help closed: {m:?}"),
    };
    let mut app = default_app();
    ch(&mut app, '?', NONE);
    ch(&mut app, '/', NONE);
    type_str(&mut app, "export");
    press(&mut app, KeyCode::Enter, NONE);
    let hits: Vec<usize> = entries
        .iter()
        .enumerate()
        .filter(|(_, e)| e.key.contains("export") || e.text.contains("export"))
        .map(|(i, _)| i)
        .collect();
    assert!(hits.len() >= 2, "{hits:?}");
    assert_eq!(at(&app), hits[0]);
    ch(&mut app, 'n', NONE);
    assert_eq!(at(&app), hits[1]);
    ch(&mut app, 'N', KeyModifiers::SHIFT);
    assert_eq!(at(&app), hits[0]);
    // The search typed is on the screen while it is typed.
    ch(&mut app, '/', NONE);
    type_str(&mut app, "simul");
    assert!(screen_text(&app, 80, 24).contains("/simul"));
    press(&mut app, KeyCode::Esc, NONE);
    assert!(matches!(app.mode, Mode::Help { search: None, .. }));

    let mut app = default_app();
    run(&mut app, "help sweep");
    let sweep = entries.iter().position(|e| e.key == ":sweep").unwrap();
    assert_eq!(at(&app), sweep);
    assert!(screen_text(&app, 80, 24).contains(":sweep"));
    let mut app = default_app();
    run(&mut app, "help nosuch");
    assert_eq!(app.mode, Mode::Normal);
    assert!(app.status.contains("Tab lists them"), "{}", app.status);
}

/// `:set arm.l` Tab completes the common prefix and lists the candidates above the bar;
/// Tab again puts the first into the line, Shift-Tab goes back round to the last.
#[test]
fn tab_lists_candidates_and_cycles() {
    let mut app = default_app();
    let keys: Vec<String> = app
        .fields
        .iter()
        .map(|f| f.key.clone())
        .filter(|k| k.starts_with("arm.l"))
        .collect();
    assert!(keys.len() > 2);
    ch(&mut app, ':', NONE);
    type_str(&mut app, "set arm.l");
    press(&mut app, KeyCode::Tab, NONE);
    assert_eq!(bar(&app).0, "set arm.links[");
    let s = screen_text(&app, 80, 24);
    snap("candidates_80x24", &s);
    assert!(s.contains(&format!("{} candidates", keys.len())), "{s}");
    assert!(s.contains(&keys[0]), "{s}");
    press(&mut app, KeyCode::Tab, NONE);
    assert_eq!(bar(&app).0, format!("set {}", keys[0]));
    press(&mut app, KeyCode::Tab, NONE);
    assert_eq!(bar(&app).0, format!("set {}", keys[1]));
    press(&mut app, KeyCode::BackTab, KeyModifiers::SHIFT);
    press(&mut app, KeyCode::BackTab, KeyModifiers::SHIFT);
    assert_eq!(bar(&app).0, format!("set {}", keys.last().unwrap()));
    // Typing closes the list; a unique candidate completes with a space.
    type_str(&mut app, " ");
    assert!(matches!(
        app.mode,
        Mode::Command {
            candidates: None,
            ..
        }
    ));
    ch(&mut app, 'u', CTRL);
    type_str(&mut app, "sim");
    press(&mut app, KeyCode::Tab, NONE);
    assert_eq!(bar(&app).0, "simulate ");
    // `:` Tab lists every command (what the unknown-command error promises).
    ch(&mut app, 'u', CTRL);
    press(&mut app, KeyCode::Tab, NONE);
    let Mode::Command {
        candidates: Some(c),
        ..
    } = &app.mode
    else {
        panic!("no list")
    };
    assert_eq!(c.items.len(), COMMANDS.len());
}

/// :load and :e complete file paths (directories with `/`, .toml first) and the embedded
/// examples' names.
#[test]
fn load_completes_paths_and_example_names() {
    let app = default_app();
    let c = flexarm::tui::command::complete::candidates(&app, "load scen");
    assert_eq!(c.items, vec!["scenarios/".to_string()]);
    assert_eq!(c.start, 5);
    let c = flexarm::tui::command::complete::candidates(&app, "e scenarios/fig5_");
    let mut want: Vec<String> = std::fs::read_dir("scenarios")
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.starts_with("fig5_"))
        .map(|n| format!("scenarios/{n}"))
        .collect();
    want.sort();
    assert_eq!(c.items, want);
    let c = flexarm::tui::command::complete::candidates(&app, "load girvin_r");
    assert_eq!(c.items, vec!["girvin_r3_equal", "girvin_r3_half_end"]);
}

/// The embedded table lists exactly the files of scenarios/, each parses, and each has a
/// description.
#[test]
fn every_shipped_scenario_is_embedded_and_parses() {
    let mut files: Vec<String> = std::fs::read_dir("scenarios")
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|n| n.strip_suffix(".toml").map(str::to_string))
        .collect();
    files.sort();
    let names: Vec<String> = EXAMPLES.iter().map(|(n, _)| n.to_string()).collect();
    assert_eq!(names, files);
    for (name, text) in EXAMPLES {
        let on_disk = std::fs::read_to_string(format!("scenarios/{name}.toml")).unwrap();
        assert_eq!(*text, on_disk, "{name} differs from its file");
        Scenario::from_toml_str(text, name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!examples::description(text, 80).is_empty(), "{name}");
    }
}

/// `:load example3` where no such file exists opens the embedded example, without a path
/// (so `:w` says how to name one and `:w PATH` writes it); `:examples` lists them all.
#[test]
fn examples_load_by_name_and_save_only_to_a_path() {
    let mut app = default_app();
    run(&mut app, "load fig5_1");
    let fig = Scenario::from_toml_str(examples::find("fig5_1").unwrap().1, "fig").unwrap();
    assert_eq!(app.scenario, fig, "{}", app.status);
    assert_eq!(app.path, None);
    assert_eq!(app.example.as_deref(), Some("fig5_1"));
    run(&mut app, "set arm.gravity 9.81");
    run(&mut app, "w");
    assert!(app.status.contains(":w PATH"), "{}", app.status);
    let dir = scratch("examples");
    let out = dir.join("mine.toml");
    run(&mut app, &format!("w {}", out.display()));
    assert!(!app.dirty(), "{}", app.status);
    let back = Scenario::load(&out).unwrap();
    assert_eq!(back, app.scenario);
    // The name resolution: a missing path names the example; a file that exists wins.
    assert!(matches!(
        examples::resolve(Path::new("example3")),
        Source::Example("example3", _)
    ));
    assert!(matches!(
        examples::resolve(Path::new("scenarios/example3.toml")),
        Source::File(_)
    ));
    // :e of an example, then :examples.
    run(&mut app, "e example1.toml");
    assert_eq!(app.example.as_deref(), Some("example1"), "{}", app.status);
    run(&mut app, "examples");
    assert_eq!(app.focus, Pane::Log);
    for (name, _) in EXAMPLES {
        assert!(
            app.log
                .iter()
                .any(|e| e.action == format!("example {name}")),
            "{name} not listed"
        );
    }
}

/// `:w` writes the file, `:q` with unsaved changes asks, `:q!` quits, `:wq` saves and quits.
#[test]
fn vim_aliases_write_and_quit() {
    let (mut app, path, text) = app_on_copy("vim");
    run(&mut app, "q");
    assert!(app.quit, "a clean :q quits");
    let (mut app, _, _) = app_on_copy("vim2");
    run(&mut app, "set arm.links[1].ei 0.5");
    run(&mut app, "q");
    assert!(!app.quit);
    assert!(matches!(app.mode, Mode::Confirm { .. }));
    press(&mut app, KeyCode::Esc, NONE);
    run(&mut app, "q!");
    assert!(app.quit);
    let (mut app, path2, _) = app_on_copy("vim3");
    run(&mut app, "set arm.links[1].ei 0.5");
    run(&mut app, "w");
    assert!(!app.dirty(), "{}", app.status);
    let saved = std::fs::read_to_string(&path2).unwrap();
    assert_ne!(saved, text);
    assert_eq!(Scenario::load(&path2).unwrap(), app.scenario);
    run(&mut app, "set arm.links[1].ei 0.75");
    run(&mut app, "wq");
    assert!(app.quit);
    assert_eq!(Scenario::load(&path2).unwrap(), app.scenario);
    // The first copy was never written.
    assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
}

/// Ctrl-R searches the history backwards as bash does: typing narrows, Ctrl-R again finds
/// an older match, Enter runs the line found; Esc leaves the line as it was.
#[test]
fn ctrl_r_searches_the_history() {
    let mut app = default_app();
    for l in [
        "set arm.gravity 1",
        "pane poles",
        "set arm.gravity 2",
        "pane gains",
    ] {
        run(&mut app, l);
    }
    ch(&mut app, ':', NONE);
    ch(&mut app, 'r', CTRL);
    type_str(&mut app, "grav");
    assert!(screen_text(&app, 80, 24).contains("set arm.gravity 2"));
    ch(&mut app, 'r', CTRL);
    let Mode::Command {
        search: Some(s), ..
    } = &app.mode
    else {
        panic!("no search")
    };
    assert_eq!(s.found, Some(0));
    // Esc ends the search, the bar stays open with what it held.
    press(&mut app, KeyCode::Esc, NONE);
    assert_eq!(bar(&app).0, "");
    ch(&mut app, 'r', CTRL);
    type_str(&mut app, "pane p");
    press(&mut app, KeyCode::Enter, NONE);
    assert_eq!(app.mode, Mode::Normal);
    assert_eq!(app.log.last().unwrap().action, "pane poles");
    assert_eq!(app.focus, Pane::Poles);
}

/// `flexarm script` run from a directory without the scenarios: `load example3` opens the
/// embedded one (the binary, with a temporary directory as its working directory).
#[test]
fn load_by_name_works_from_any_directory() {
    let dir = scratch("cwd");
    let script = dir.join("s.txt");
    std::fs::write(&script, "load fig5_1\nsnapshot loaded\n").unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/example3.toml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flexarm"))
        .current_dir(&dir)
        .arg("script")
        .arg(&scenario)
        .arg("s.txt")
        .args(["--size", "80x24", "--snapshots", "shots"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let shot = std::fs::read_to_string(dir.join("shots/loaded.txt")).unwrap();
    assert!(shot.contains("Fig. 5.1"), "{shot}");
}

/// `flexarm fig5_1` in a real terminal, from a directory without such a file, opens the
/// embedded example; `:q` quits it cleanly.
#[test]
fn flexarm_name_opens_the_embedded_example_in_a_pty() {
    use portable_pty::{CommandBuilder, PtySize, native_pty_system};
    use std::io::{Read, Write};
    use std::sync::{Arc, Mutex};
    use std::time::{Duration, Instant};
    let dir = scratch("pty");
    let pair = native_pty_system()
        .openpty(PtySize {
            rows: 24,
            cols: 80,
            pixel_width: 0,
            pixel_height: 0,
        })
        .expect("openpty");
    let mut cmd = CommandBuilder::new(env!("CARGO_BIN_EXE_flexarm"));
    cmd.arg("fig5_1");
    cmd.cwd(&dir);
    cmd.env("TERM", "xterm-256color");
    let mut child = pair.slave.spawn_command(cmd).expect("spawn");
    drop(pair.slave);
    let parser = Arc::new(Mutex::new(vt100::Parser::new(24, 80, 0)));
    let mut reader = pair.master.try_clone_reader().expect("reader");
    let p2 = parser.clone();
    std::thread::spawn(move || {
        let mut buf = [0u8; 4096];
        while let Ok(n) = reader.read(&mut buf) {
            if n == 0 {
                break;
            }
            p2.lock().unwrap().process(&buf[..n]);
        }
    });
    let wait_for = |what: &str| {
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(30) {
            if parser.lock().unwrap().screen().contents().contains(what) {
                return true;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        false
    };
    assert!(
        wait_for("embedded example fig5_1"),
        "{}",
        parser.lock().unwrap().screen().contents()
    );
    assert!(wait_for("Fig. 5.1"));
    let mut writer = pair.master.take_writer().expect("writer");
    writer.write_all(b":q\r").unwrap();
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(start.elapsed() < Duration::from_secs(20), "did not quit");
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(status.success());
}
