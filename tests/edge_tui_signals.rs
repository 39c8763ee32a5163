//! The workbench at the edges (issue 11, "No crash"): SIGTERM and SIGHUP restore the
//! terminal (main screen, cursor shown) and end the process with 128 + signal; Ctrl-C
//! cancels a running job and, with none, quits; a panic inside a job is caught, logged as
//! an error, prints nothing over the screen, and the app still takes keys and new jobs.
#![cfg(feature = "tui")]
// The jobs' results are the workbench's own `Result<JobOutput, TuiError>`.
#![allow(clippy::result_large_err)]

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use flexarm::tui::action::{Action, map_key};
use flexarm::tui::app::{App, Mode};
use flexarm::tui::error::TuiError;
use flexarm::tui::update::{Effect, update};
use flexarm::tui::worker::{self, Msg};
use portable_pty::{Child, CommandBuilder, MasterPty, PtySize, native_pty_system};
use std::io::{Read, Write};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

struct Pty {
    child: Box<dyn Child + Send + Sync>,
    parser: Arc<Mutex<vt100::Parser>>,
    raw: Arc<Mutex<Vec<u8>>>,
    writer: Box<dyn Write + Send>,
    _master: Box<dyn MasterPty + Send>,
}

fn start(args: &[&str]) -> Pty {
    let pair = native_pty_system()
        .openpty(PtySize {
            rows: 24,
            cols: 80,
            pixel_width: 0,
            pixel_height: 0,
        })
        .expect("openpty");
    let mut cmd = CommandBuilder::new(env!("CARGO_BIN_EXE_flexarm"));
    cmd.args(args);
    cmd.cwd(env!("CARGO_MANIFEST_DIR"));
    cmd.env("TERM", "xterm-256color");
    let child = pair.slave.spawn_command(cmd).expect("spawn");
    drop(pair.slave);
    let parser = Arc::new(Mutex::new(vt100::Parser::new(24, 80, 0)));
    let raw = Arc::new(Mutex::new(Vec::<u8>::new()));
    let mut reader = pair.master.try_clone_reader().expect("reader");
    let (p2, r2) = (parser.clone(), raw.clone());
    std::thread::spawn(move || {
        let mut buf = [0u8; 4096];
        while let Ok(n) = reader.read(&mut buf) {
            if n == 0 {
                break;
            }
            p2.lock().unwrap().process(&buf[..n]);
            r2.lock().unwrap().extend_from_slice(&buf[..n]);
        }
    });
    let writer = pair.master.take_writer().expect("writer");
    Pty {
        child,
        parser,
        raw,
        writer,
        _master: pair.master,
    }
}

impl Pty {
    fn wait_for(&self, what: &str, timeout: Duration) -> bool {
        let start = Instant::now();
        while start.elapsed() < timeout {
            if self
                .parser
                .lock()
                .unwrap()
                .screen()
                .contents()
                .contains(what)
            {
                return true;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        false
    }

    /// Wait (bounded) for the process to end; its exit code.
    fn exit_code(&mut self, timeout: Duration) -> u32 {
        let start = Instant::now();
        loop {
            if let Some(s) = self.child.try_wait().unwrap() {
                return s.exit_code();
            }
            assert!(start.elapsed() < timeout, "the workbench did not exit");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    fn kill(&self, sig: &str) {
        let pid = self.child.process_id().expect("pid");
        let ok = std::process::Command::new("kill")
            .args([&format!("-{sig}"), &pid.to_string()])
            .status()
            .unwrap();
        assert!(ok.success());
    }

    /// The terminal was given back: the leave-alternate-screen sequence was sent and the
    /// emulated screen is the main one with the cursor shown.
    fn assert_restored(&self) {
        // Let the reader thread take the last bytes.
        std::thread::sleep(Duration::from_millis(200));
        let text = String::from_utf8_lossy(&self.raw.lock().unwrap()).into_owned();
        assert!(text.contains("\u{1b}[?1049l"), "no leave-alternate-screen");
        let p = self.parser.lock().unwrap();
        assert!(
            !p.screen().alternate_screen(),
            "left in the alternate screen"
        );
        assert!(!p.screen().hide_cursor(), "cursor left hidden");
        assert!(!text.contains("panicked"), "a panic was printed");
    }
}

fn signal_restores_the_terminal(sig: &str, number: u32) {
    let mut t = start(&[]);
    assert!(
        t.wait_for("1 Parameters", Duration::from_secs(30)),
        "no first screen"
    );
    assert!(t.parser.lock().unwrap().screen().alternate_screen());
    t.kill(sig);
    assert_eq!(t.exit_code(Duration::from_secs(20)), 128 + number);
    t.assert_restored();
}

#[test]
fn sigterm_restores_the_terminal_and_exits() {
    signal_restores_the_terminal("TERM", 15);
}

#[test]
fn sighup_restores_the_terminal_and_exits() {
    signal_restores_the_terminal("HUP", 1);
}

#[test]
fn sigint_restores_the_terminal_and_exits() {
    signal_restores_the_terminal("INT", 2);
}

/// Ctrl-C with no job running quits (nothing unsaved), as `q` does.
#[test]
fn ctrl_c_without_a_job_quits() {
    let mut t = start(&[]);
    assert!(t.wait_for("1 Parameters", Duration::from_secs(30)));
    t.writer.write_all(b"\x03").unwrap();
    assert_eq!(t.exit_code(Duration::from_secs(20)), 0);
    t.assert_restored();
}

/// Ctrl-C during a long simulation cancels it (the log says so) and the app still
/// answers; Ctrl-C again quits.
#[test]
fn ctrl_c_cancels_a_running_simulation_then_quits() {
    let mut t = start(&["scenarios/fig5_1.toml"]);
    assert!(t.wait_for("1 Parameters", Duration::from_secs(30)));
    // A run of 10^6 RK4 steps: long enough to be running when Ctrl-C comes.
    t.writer
        .write_all(b":set limits.rows 100000000\r:set limits.steps 100000000\r")
        .unwrap();
    t.writer.write_all(b":set simulation.t_end 20.0\r").unwrap();
    assert!(
        t.wait_for("simulation.t_end = 20.0", Duration::from_secs(20)),
        "{}",
        t.parser.lock().unwrap().screen().contents()
    );
    t.writer.write_all(b":simulate\r").unwrap();
    assert!(t.wait_for("(Esc cancels)", Duration::from_secs(20)));
    t.writer.write_all(b"\x03").unwrap();
    assert!(
        t.wait_for("cancel", Duration::from_secs(60)),
        "{}",
        t.parser.lock().unwrap().screen().contents()
    );
    // The job ends (cancelled): the status notes it (not an error), keys work again.
    assert!(
        t.wait_for("cancelled after", Duration::from_secs(60)),
        "{}",
        t.parser.lock().unwrap().screen().contents()
    );
    t.writer.write_all(b"?").unwrap();
    assert!(t.wait_for("Help (Esc closes)", Duration::from_secs(10)));
    t.writer.write_all(b"\x1b").unwrap();
    // The scenario was edited: Ctrl-C asks as q does; Ctrl-C at the question cancels it
    // (the safe answer: nothing is lost), and `q`, `d` quits without saving.
    t.writer.write_all(b"\x03").unwrap();
    assert!(t.wait_for("unsaved", Duration::from_secs(10)));
    t.writer.write_all(b"\x03").unwrap();
    assert!(t.wait_for("the changes are kept", Duration::from_secs(10)));
    t.writer.write_all(b"qd").unwrap();
    assert_eq!(t.exit_code(Duration::from_secs(20)), 0);
    t.assert_restored();
}

fn key(code: KeyCode, mods: KeyModifiers) -> KeyEvent {
    KeyEvent::new(code, mods)
}

/// The Done message of a worker job that panics.
fn panicking_job() -> Result<flexarm::tui::worker::JobOutput, TuiError> {
    let r = worker::spawn_task(|_, _| panic!("boom: a job that panics"));
    let start = Instant::now();
    loop {
        match r.rx.recv_timeout(Duration::from_secs(30)) {
            Ok(Msg::Done(res)) => return res,
            Ok(Msg::Progress(_)) => {}
            Err(e) => panic!("no result from the worker: {e}"),
        }
        assert!(start.elapsed() < Duration::from_secs(60));
    }
}

/// A panic in a job becomes an error in the log; the app still handles q, Esc and a new
/// job.
#[test]
fn a_panicking_job_is_logged_and_the_app_stays_usable() {
    worker::install_panic_hook(|| {});
    let mut app = App::new(flexarm::scenario::Scenario::default_scenario(), None);
    // As the event loop does: a job is running...
    app.busy = Some(flexarm::tui::worker::Busy::new("sweep", app.loads));
    let res = panicking_job();
    let Err(TuiError::JobPanicked { message }) = &res else {
        panic!("expected JobPanicked, got {res:?}")
    };
    assert!(message.contains("boom: a job that panics"), "{message}");
    // The hook recorded where it happened.
    assert!(message.contains("edge_tui_signals.rs"), "{message}");
    // ...and it ends with the panic.
    update(&mut app, Action::JobDone(res.clone()));
    assert!(app.busy.is_none(), "the job is still marked running");
    let last = app.log.last().unwrap();
    assert_eq!(last.action, "sweep");
    assert!(matches!(last.result, Err(TuiError::JobPanicked { .. })));
    assert!(app.status.starts_with("error: "), "{}", app.status);
    // Esc and keys still work.
    let esc = map_key(&app, key(KeyCode::Esc, KeyModifiers::NONE)).unwrap();
    assert_eq!(update(&mut app, esc), Effect::None);
    let help = map_key(&app, key(KeyCode::Char('?'), KeyModifiers::NONE)).unwrap();
    update(&mut app, help);
    assert!(matches!(app.mode, Mode::Help { .. }));
    let close = map_key(&app, key(KeyCode::Esc, KeyModifiers::NONE)).unwrap();
    update(&mut app, close);
    assert_eq!(app.mode, Mode::Normal);
    // A new job can start.
    let e = update(
        &mut app,
        Action::Run("sweep control.omega 200 1200 3".into()),
    );
    assert!(matches!(e, Effect::Start(_)), "{e:?}");
    let Effect::Start(job) = e else { return };
    let r = worker::spawn(*job);
    let done = loop {
        match r.rx.recv_timeout(Duration::from_secs(120)).unwrap() {
            Msg::Done(d) => break d,
            Msg::Progress(_) => {}
        }
    };
    update(&mut app, Action::JobDone(done));
    assert!(
        app.log.last().unwrap().result.is_ok(),
        "{:?}",
        app.log.last()
    );
    // q quits (nothing unsaved).
    let q = map_key(&app, key(KeyCode::Char('q'), KeyModifiers::NONE)).unwrap();
    update(&mut app, q);
    assert!(app.quit);
}

/// Ctrl-C: with a job, cancel it; again (or with none), quit as q.
#[test]
fn ctrl_c_cancels_first_then_quits() {
    let ctrl_c = key(KeyCode::Char('c'), KeyModifiers::CONTROL);
    let mut app = App::new(flexarm::scenario::Scenario::default_scenario(), None);
    app.busy = Some(flexarm::tui::worker::Busy::new("simulate", app.loads));
    let a = map_key(&app, ctrl_c).unwrap();
    assert_eq!(update(&mut app, a), Effect::Cancel);
    assert!(!app.quit);
    let a = map_key(&app, ctrl_c).unwrap();
    update(&mut app, a);
    assert!(app.quit, "a second Ctrl-C quits");
    let mut app = App::new(flexarm::scenario::Scenario::default_scenario(), None);
    let a = map_key(&app, ctrl_c).unwrap();
    assert_eq!(update(&mut app, a), Effect::None);
    assert!(app.quit, "Ctrl-C with no job quits");
}

/// The panic hook prints nothing for a job's panic: run in a child process (this test
/// binary again, selecting the test below) and read its stderr.
#[test]
fn a_job_panic_prints_nothing() {
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "child_panics_in_a_job", "--nocapture"])
        .env("FLEXARM_EDGE_PANIC_CHILD", "1")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}{err}");
    assert!(
        stdout.contains("caught:"),
        "the child did not run: {stdout}"
    );
    assert!(!err.contains("panicked"), "printed: {err}");
    assert!(!stdout.contains("panicked"), "printed: {stdout}");
}

#[test]
fn child_panics_in_a_job() {
    if std::env::var_os("FLEXARM_EDGE_PANIC_CHILD").is_none() {
        return;
    }
    worker::install_panic_hook(|| {});
    let res = panicking_job();
    println!("caught: {res:?}");
    assert!(matches!(res, Err(TuiError::JobPanicked { .. })));
}

/// In the interactive workbench every beam search, even of a small beam, is a worker job
/// (a wide search range is long whatever the element count); a failed search is shown in
/// the Beam pane instead of "searching" for ever.
#[test]
fn the_interactive_workbench_searches_every_beam_on_the_worker() {
    let path = std::path::Path::new("scenarios/girvin_tapb3.toml");
    let mut app = App::interactive(Some(path)).unwrap();
    assert!(app.beam_pending, "the beam was searched on the UI thread");
    assert!(matches!(app.beam, Some(Err(TuiError::BeamSearching))));
    let e = update(&mut app, Action::JobProgress(0.0));
    let Effect::Start(job) = e else {
        panic!("no beam job: {e:?}")
    };
    assert!(matches!(*job, worker::Job::Beam { .. }));
    let lost = Err(TuiError::JobPanicked {
        message: "x".into(),
    });
    update(&mut app, Action::JobDone(lost));
    assert!(
        matches!(app.beam, Some(Err(TuiError::JobPanicked { .. }))),
        "{:?}",
        app.beam
    );
}
