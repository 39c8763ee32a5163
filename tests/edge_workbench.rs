//! No lost work in the workbench, and safe input files (issue 11).
//!
//! - `:load`, `:new` and quit with unsaved changes ask (s save, d discard, c / Esc cancel);
//!   cancel keeps the edit, discard loads without the old values, save writes them first;
//!   a load resets the undo history (undo never brings the other file's values back).
//! - `w` rewrites only the changed values: every other byte of the file (comments, key
//!   order, `7.0e10`, `0.080`) is kept; an unchanged scenario is not written at all.
//! - Input files: devices, FIFOs, directories and files over 16 MiB are refused before
//!   they are read (exit 2, a typed `Problem`); invalid UTF-8 is located by line:column.
//!
//! The expected bytes are the fixture's own bytes (tests/fixtures/edge/work_*.toml): a save
//! must change nothing but the edited value's text.
#![cfg(feature = "tui")]

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use flexarm::error::Problem;
use flexarm::scenario::{Document, Override, read_text};
use flexarm::tui::action::{Action, map_key};
use flexarm::tui::app::{App, Mode, Pending};
use flexarm::tui::update::update;
use std::path::{Path, PathBuf};

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/edge");

/// A fresh temporary directory for one test.
fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexarm_edge_work_{}_{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Copies of the two workbench fixtures in a temporary directory: (commented, other).
fn copies(name: &str) -> (PathBuf, PathBuf) {
    let d = temp_dir(name);
    let a = d.join("work_commented.toml");
    let b = d.join("work_other.toml");
    std::fs::copy(Path::new(FIXTURES).join("work_commented.toml"), &a).unwrap();
    std::fs::copy(Path::new(FIXTURES).join("work_other.toml"), &b).unwrap();
    (a, b)
}

fn original() -> String {
    std::fs::read_to_string(Path::new(FIXTURES).join("work_commented.toml")).unwrap()
}

fn key(app: &mut App, code: KeyCode, mods: KeyModifiers) {
    if let Some(a) = map_key(app, KeyEvent::new(code, mods)) {
        let _ = update(app, a);
    }
}

fn press(app: &mut App, c: char) {
    key(app, KeyCode::Char(c), KeyModifiers::NONE);
}

fn run(app: &mut App, line: &str) {
    let _ = update(app, Action::Run(line.to_string()));
}

/// `text` is `orig` with exactly the lines `changed` (1-based) replaced as given.
fn assert_only_lines_changed(orig: &str, text: &str, changed: &[(usize, &str)]) {
    let a: Vec<&str> = orig.split_inclusive('\n').collect();
    let b: Vec<&str> = text.split_inclusive('\n').collect();
    assert_eq!(a.len(), b.len(), "line count changed:\n{text}");
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        match changed.iter().find(|(n, _)| *n == i + 1) {
            Some((_, want)) => assert_eq!(y.trim_end_matches('\n'), *want, "line {}", i + 1),
            None => assert_eq!(x, y, "line {} changed", i + 1),
        }
    }
}

/// 1-based line number of the first line of `text` starting with `prefix` after line `after`.
fn line_of(text: &str, prefix: &str, after: usize) -> usize {
    text.lines()
        .enumerate()
        .skip(after)
        .find(|(_, l)| l.starts_with(prefix))
        .map(|(i, _)| i + 1)
        .unwrap()
}

#[test]
fn load_with_unsaved_changes_asks_and_cancel_keeps_the_edit() {
    let (a, b) = copies("cancel");
    let mut app = App::open(&a).unwrap();
    run(&mut app, "set arm.gravity 9.81");
    assert!(app.dirty());
    let edited = app.scenario.clone();
    run(&mut app, &format!("load {}", b.display()));
    assert_eq!(
        app.mode,
        Mode::Confirm {
            then: Pending::Load(b.display().to_string())
        }
    );
    assert!(
        app.status
            .contains("unsaved changes to work_commented.toml"),
        "{}",
        app.status
    );
    // A second q or any other key does not answer the question.
    press(&mut app, 'q');
    press(&mut app, 'y');
    assert!(matches!(app.mode, Mode::Confirm { .. }));
    press(&mut app, 'c');
    assert_eq!(app.mode, Mode::Normal);
    assert_eq!(app.scenario, edited);
    assert_eq!(app.path.as_deref(), Some(a.as_path()));
    assert!(app.dirty());
    // Esc cancels as well.
    run(&mut app, &format!("load {}", b.display()));
    key(&mut app, KeyCode::Esc, KeyModifiers::NONE);
    assert_eq!(app.scenario, edited);
    // Nothing was written.
    assert_eq!(std::fs::read_to_string(&a).unwrap(), original());
}

#[test]
fn load_then_discard_resets_undo_and_never_writes_the_old_values_over_the_new_file() {
    let (a, b) = copies("discard");
    let b_text = std::fs::read_to_string(&b).unwrap();
    let mut app = App::open(&a).unwrap();
    run(&mut app, "set arm.gravity 9.81");
    run(&mut app, &format!("load {}", b.display()));
    press(&mut app, 'd');
    assert_eq!(app.scenario.name, "work other");
    assert_eq!(app.path.as_deref(), Some(b.as_path()));
    assert!(!app.dirty());
    assert!(app.undo.is_empty() && app.redo.is_empty());
    // Undo has nothing to bring back; `w` of the unchanged file writes nothing.
    press(&mut app, 'u');
    assert_eq!(app.scenario.name, "work other");
    press(&mut app, 'w');
    assert_eq!(std::fs::read_to_string(&b).unwrap(), b_text);
    // The discarded edit never reached the first file.
    assert_eq!(std::fs::read_to_string(&a).unwrap(), original());
}

#[test]
fn load_then_save_writes_the_edit_first_and_only_the_edit() {
    let (a, b) = copies("save");
    let orig = original();
    let mut app = App::open(&a).unwrap();
    run(&mut app, "set arm.gravity 9.81");
    run(&mut app, &format!("load {}", b.display()));
    press(&mut app, 's');
    assert_eq!(app.scenario.name, "work other");
    assert!(app.undo.is_empty());
    let saved = std::fs::read_to_string(&a).unwrap();
    let n = line_of(&orig, "gravity", 0);
    assert_only_lines_changed(
        &orig,
        &saved,
        &[(n, "gravity = 9.81          # horizontal plane")],
    );
}

#[test]
fn quit_and_ctrl_c_ask_and_a_second_q_does_not_discard() {
    let (a, _) = copies("quit");
    let mut app = App::open(&a).unwrap();
    run(&mut app, "set arm.gravity 9.81");
    press(&mut app, 'q');
    assert_eq!(
        app.mode,
        Mode::Confirm {
            then: Pending::Quit
        }
    );
    press(&mut app, 'q');
    assert!(!app.quit, "q q must not discard");
    press(&mut app, 'c');
    assert!(!app.quit && app.dirty());
    // Ctrl-C asks too, and Ctrl-C in the question cancels.
    key(&mut app, KeyCode::Char('c'), KeyModifiers::CONTROL);
    assert_eq!(
        app.mode,
        Mode::Confirm {
            then: Pending::Quit
        }
    );
    key(&mut app, KeyCode::Char('c'), KeyModifiers::CONTROL);
    assert_eq!(app.mode, Mode::Normal);
    assert!(!app.quit);
    // :quit asks; s saves and quits.
    run(&mut app, "quit");
    assert_eq!(
        app.mode,
        Mode::Confirm {
            then: Pending::Quit
        }
    );
    press(&mut app, 's');
    assert!(app.quit);
    assert!(
        std::fs::read_to_string(&a)
            .unwrap()
            .contains("gravity = 9.81")
    );
}

#[test]
fn discard_quits_without_writing_and_quit_bang_does_not_ask() {
    let (a, _) = copies("quitd");
    let mut app = App::open(&a).unwrap();
    run(&mut app, "set arm.gravity 9.81");
    press(&mut app, 'q');
    press(&mut app, 'd');
    assert!(app.quit);
    assert_eq!(std::fs::read_to_string(&a).unwrap(), original());
    let mut app = App::open(&a).unwrap();
    run(&mut app, "set arm.gravity 9.81");
    run(&mut app, "quit!");
    assert!(app.quit);
    assert_eq!(std::fs::read_to_string(&a).unwrap(), original());
}

#[test]
fn save_failure_in_the_question_keeps_the_changes_and_does_not_quit() {
    // The embedded default has no file: s cannot save, so nothing is lost and the app stays.
    let mut app = App::new(flexarm::scenario::Scenario::default_scenario(), None);
    run(&mut app, "set arm.gravity 1.0");
    press(&mut app, 'q');
    press(&mut app, 's');
    assert!(!app.quit);
    assert!(app.dirty());
    assert!(app.status.contains("cancelled"), "{}", app.status);
}

#[test]
fn new_asks_and_starts_untitled_with_a_fresh_history() {
    let (a, _) = copies("new");
    let mut app = App::open(&a).unwrap();
    run(&mut app, "set arm.gravity 9.81");
    run(&mut app, "new");
    assert_eq!(app.mode, Mode::Confirm { then: Pending::New });
    press(&mut app, 'c');
    assert_eq!(app.scenario.name, "work commented");
    run(&mut app, "new");
    press(&mut app, 'd');
    assert_eq!(
        app.scenario,
        flexarm::scenario::Scenario::default_scenario()
    );
    assert_eq!(app.path, None);
    assert!(app.undo.is_empty() && !app.dirty());
    assert_eq!(std::fs::read_to_string(&a).unwrap(), original());
}

#[test]
fn load_resets_undo_history_even_without_unsaved_changes() {
    let (a, b) = copies("undo");
    let mut app = App::open(&a).unwrap();
    run(&mut app, "set arm.gravity 9.81");
    press(&mut app, 'w');
    assert!(!app.undo.is_empty());
    run(&mut app, &format!("load {}", b.display()));
    assert_eq!(app.mode, Mode::Normal);
    assert_eq!(app.scenario.name, "work other");
    assert!(app.undo.is_empty());
    press(&mut app, 'u');
    assert_eq!(app.scenario.name, "work other");
    assert!(!app.dirty());
}

#[test]
fn unchanged_save_does_not_touch_the_file() {
    use std::os::unix::fs::MetadataExt;
    let (a, _) = copies("unchanged");
    // An old mtime: any write would move it to now.
    let old = std::time::SystemTime::UNIX_EPOCH + std::time::Duration::from_secs(1_000_000_000);
    std::fs::File::options()
        .write(true)
        .open(&a)
        .unwrap()
        .set_modified(old)
        .unwrap();
    let before = std::fs::metadata(&a).unwrap();
    let mut app = App::open(&a).unwrap();
    press(&mut app, 'w');
    // An edit undone is no change either.
    run(&mut app, "set arm.gravity 9.81");
    press(&mut app, 'u');
    assert!(!app.dirty());
    press(&mut app, 'w');
    run(&mut app, "save");
    let after = std::fs::metadata(&a).unwrap();
    assert_eq!(after.ino(), before.ino(), "the file was replaced");
    assert_eq!(after.modified().unwrap(), old, "the file was written");
    assert_eq!(std::fs::read_to_string(&a).unwrap(), original());
}

#[test]
fn save_keeps_comments_order_and_number_text_of_everything_else() {
    let (a, _) = copies("keep");
    let orig = original();
    let mut app = App::open(&a).unwrap();
    // A value in the second [[arm.links]] (written in another key order), one in a list,
    // and the first link's modulus in exponent form.
    run(&mut app, "set arm.links[1].density 2750");
    run(&mut app, "set control.zeta [0.70, 0.8]");
    run(&mut app, "set arm.links[0].youngs_modulus 7.5e10");
    press(&mut app, 'w');
    let saved = std::fs::read_to_string(&a).unwrap();
    let second = line_of(&orig, "[[arm.links]]          # elbow", 0);
    let density = line_of(&orig, "density", second);
    let zeta = line_of(&orig, "zeta", 0);
    let modulus = line_of(&orig, "youngs_modulus", 0);
    assert_only_lines_changed(
        &orig,
        &saved,
        &[
            (density, "density = 2750.0"),
            (zeta, "zeta = [0.70, 0.8]"),
            (modulus, "youngs_modulus = 7.5e10   # aluminium, Pa"),
        ],
    );
    // The other link's modulus keeps its text, and the file reads back as the scenario.
    assert!(saved.contains("youngs_modulus = 7.0e10\n"));
    let back = flexarm::scenario::Scenario::load(&a).unwrap();
    assert_eq!(back, app.scenario);
}

#[test]
fn cli_overrides_work_on_the_same_document_and_keep_its_text() {
    let orig = original();
    let mut doc = Document::read(&Path::new(FIXTURES).join("work_commented.toml")).unwrap();
    doc.apply(&[Override::parse("arm.gravity=9.81").unwrap()])
        .unwrap();
    let n = line_of(&orig, "gravity", 0);
    assert_only_lines_changed(
        &orig,
        &doc.to_text(),
        &[(n, "gravity = 9.81          # horizontal plane")],
    );
    // A scalar on a list fills it, keeping the list's spacing.
    doc.apply(&[Override::parse("control.omega=5").unwrap()])
        .unwrap();
    assert!(doc.to_text().contains("omega = [ 5, 5 ]    # rad/s\n"));
    let l = doc.load().unwrap();
    assert_eq!(l.scenario.arm.unwrap().gravity, 9.81);
}

// ---------------------------------------------------------------------------------------
// Input files
// ---------------------------------------------------------------------------------------

fn problem(path: &Path) -> Problem {
    read_text(path).unwrap_err().problem
}

#[test]
fn devices_directories_and_fifos_are_refused_before_reading() {
    assert!(matches!(
        problem(Path::new("/dev/zero")),
        Problem::NotAFile {
            kind: "a character device"
        }
    ));
    let d = temp_dir("special");
    assert!(matches!(
        problem(&d),
        Problem::NotAFile {
            kind: "a directory"
        }
    ));
    let fifo = d.join("fifo.toml");
    let ok = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success();
    assert!(ok, "mkfifo");
    // Opening a FIFO for reading blocks until a writer comes: it must not be opened.
    assert!(matches!(problem(&fifo), Problem::NotAFile { kind } if kind.contains("FIFO")));
}

#[test]
fn a_file_over_16_mib_is_refused() {
    let d = temp_dir("large");
    let big = d.join("big.toml");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(17 * 1024 * 1024).unwrap();
    let e = read_text(&big).unwrap_err();
    assert!(
        matches!(e.problem, Problem::TooLarge { limit } if limit == flexarm::limits::MAX_INPUT_BYTES)
    );
    assert!(e.to_string().contains("16777216 bytes"), "{e}");
    // Exactly at the limit is read (and then is not TOML: a different error).
    f.set_len(flexarm::limits::MAX_INPUT_BYTES).unwrap();
    let text = read_text(&big).unwrap();
    assert_eq!(text.len() as u64, flexarm::limits::MAX_INPUT_BYTES);
}

#[test]
fn invalid_utf8_is_located_by_line_and_column() {
    let path = Path::new(FIXTURES).join("work_not_utf8.toml");
    let e = read_text(&path).unwrap_err();
    assert_eq!((e.line, e.column), (5, 9));
    assert!(matches!(e.problem, Problem::NotUtf8 { byte: 0xff }));
    assert!(e.to_string().contains("work_not_utf8.toml:5:9:"), "{e}");
}

/// `flexarm check` on each refused input: exit 2 and a message naming the file and why.
#[test]
fn check_refuses_special_and_large_files_with_exit_2() {
    let d = temp_dir("cli");
    let big = d.join("big.toml");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(17 * 1024 * 1024)
        .unwrap();
    let utf8 = Path::new(FIXTURES).join("work_not_utf8.toml");
    let cases: [(&Path, &str); 4] = [
        (
            Path::new("/dev/zero"),
            "not a regular file (a character device)",
        ),
        (&d, "not a regular file (a directory)"),
        (&big, "larger than 16777216 bytes"),
        (&utf8, ":5:9: (file): not UTF-8 text (invalid byte 0xff)"),
    ];
    for (path, want) in cases {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_flexarm"))
            .arg("check")
            .arg(path)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {err}", path.display());
        assert!(err.contains(want), "{}: {err}", path.display());
        assert!(err.contains(&path.display().to_string()), "{err}");
    }
}

// ---------------------------------------------------------------------------------------
// The real binary in a pseudo-terminal
// ---------------------------------------------------------------------------------------

mod pty {
    use portable_pty::{CommandBuilder, PtySize, native_pty_system};
    use std::io::{Read, Write};
    use std::sync::{Arc, Mutex};
    use std::time::{Duration, Instant};

    fn wait_for(parser: &Arc<Mutex<vt100::Parser>>, what: &str) -> bool {
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(30) {
            if parser.lock().unwrap().screen().contents().contains(what) {
                return true;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        false
    }

    #[test]
    fn edit_load_cancel_keeps_the_edit_and_save_keeps_the_comments() {
        let (a, b) = super::copies("pty");
        let orig = super::original();
        let pair = native_pty_system()
            .openpty(PtySize {
                rows: 30,
                cols: 120,
                pixel_width: 0,
                pixel_height: 0,
            })
            .expect("openpty");
        let mut cmd = CommandBuilder::new(env!("CARGO_BIN_EXE_flexarm"));
        cmd.arg(&a);
        cmd.cwd(a.parent().unwrap());
        cmd.env("TERM", "xterm-256color");
        let mut child = pair.slave.spawn_command(cmd).expect("spawn");
        drop(pair.slave);
        let parser = Arc::new(Mutex::new(vt100::Parser::new(30, 120, 0)));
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
        let mut w = pair.master.take_writer().expect("writer");
        let screen = |p: &Arc<Mutex<vt100::Parser>>| p.lock().unwrap().screen().contents();
        assert!(wait_for(&parser, "work commented"), "no first screen");
        // Edit a value through the command bar.
        w.write_all(b":set arm.gravity 9.81\r").unwrap();
        assert!(wait_for(&parser, "*modified"), "{}", screen(&parser));
        assert!(wait_for(&parser, "9.81"), "{}", screen(&parser));
        // :load the other file: asked; cancel keeps the edit.
        w.write_all(format!(":load {}\r", b.display()).as_bytes())
            .unwrap();
        assert!(
            wait_for(&parser, "unsaved changes to work_commented.toml"),
            "{}",
            screen(&parser)
        );
        w.write_all(b"c").unwrap();
        assert!(
            wait_for(&parser, "cancelled: the changes are kept"),
            "{}",
            screen(&parser)
        );
        let s = screen(&parser);
        assert!(
            s.contains("*modified") && s.contains("work commented") && s.contains("9.81"),
            "{s}"
        );
        // Ctrl-C asks too; Esc cancels.
        w.write_all(b"\x03").unwrap();
        assert!(wait_for(&parser, "s save and quit"), "{}", screen(&parser));
        w.write_all(b"\x1b").unwrap();
        std::thread::sleep(Duration::from_millis(300));
        // Save, then quit without a question.
        w.write_all(b"w").unwrap();
        assert!(wait_for(&parser, "saved"), "{}", screen(&parser));
        w.write_all(b"q").unwrap();
        let start = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            assert!(start.elapsed() < Duration::from_secs(20), "did not quit");
            std::thread::sleep(Duration::from_millis(20));
        };
        assert!(status.success());
        let saved = std::fs::read_to_string(&a).unwrap();
        let n = super::line_of(&orig, "gravity", 0);
        super::assert_only_lines_changed(
            &orig,
            &saved,
            &[(n, "gravity = 9.81          # horizontal plane")],
        );
    }
}

#[test]
fn no_load_while_a_job_of_the_old_scenario_runs() {
    // Its results would arrive under the other file's name: Esc cancels the job first.
    let (a, b) = copies("busy");
    let mut app = App::open(&a).unwrap();
    app.busy = Some(flexarm::tui::worker::Busy::new("simulate", app.loads));
    run(&mut app, &format!("load {}", b.display()));
    assert_eq!(app.scenario.name, "work commented");
    assert!(app.status.contains("busy with simulate"), "{}", app.status);
    run(&mut app, "new");
    assert_eq!(app.scenario.name, "work commented");
}
