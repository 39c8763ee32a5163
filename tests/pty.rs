//! The real binary in a pseudo-terminal: it draws, takes keys, quits, and leaves the
//! terminal as it found it (main screen, cursor visible). The screen is read through a
//! vt100 emulator.
#![cfg(feature = "tui")]

use portable_pty::{CommandBuilder, PtySize, native_pty_system};
use std::io::{Read, Write};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

fn wait_for(parser: &Screen, what: &str, timeout: Duration) -> bool {
    let start = Instant::now();
    while start.elapsed() < timeout {
        if parser.lock().unwrap().screen().contents().contains(what) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    false
}

type Screen = Arc<Mutex<vt100::Parser>>;

/// The binary with `args` in an 80x24 pseudo-terminal from the package root: the child,
/// its screen (a vt100 emulator fed by a reader thread), the raw bytes it wrote, the writer
/// to send keys, and the master end (kept alive while the test runs).
#[allow(clippy::type_complexity)]
fn spawn(
    args: &[&str],
) -> (
    Box<dyn portable_pty::Child + Send + Sync>,
    Screen,
    Arc<Mutex<Vec<u8>>>,
    Box<dyn Write + Send>,
    Box<dyn portable_pty::MasterPty + Send>,
) {
    let pair = native_pty_system()
        .openpty(PtySize {
            rows: 24,
            cols: 80,
            pixel_width: 0,
            pixel_height: 0,
        })
        .expect("openpty");
    let mut cmd = CommandBuilder::new(env!("CARGO_BIN_EXE_flexarm"));
    cmd.cwd(env!("CARGO_MANIFEST_DIR"));
    cmd.env("TERM", "xterm-256color");
    cmd.args(args);
    let child = pair.slave.spawn_command(cmd).expect("spawn");
    drop(pair.slave);
    let parser = Arc::new(Mutex::new(vt100::Parser::new(24, 80, 0)));
    let mut reader = pair.master.try_clone_reader().expect("reader");
    let p2 = parser.clone();
    let raw = Arc::new(Mutex::new(Vec::<u8>::new()));
    let raw2 = raw.clone();
    std::thread::spawn(move || {
        let mut buf = [0u8; 4096];
        while let Ok(n) = reader.read(&mut buf) {
            if n == 0 {
                break;
            }
            p2.lock().unwrap().process(&buf[..n]);
            raw2.lock().unwrap().extend_from_slice(&buf[..n]);
        }
    });
    let writer = pair.master.take_writer().expect("writer");
    (child, parser, raw, writer, pair.master)
}

/// Wait (at most 10 s) for the child to exit; its status.
fn wait_exit(child: &mut (dyn portable_pty::Child + Send + Sync)) -> portable_pty::ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return s;
        }
        assert!(start.elapsed() < Duration::from_secs(10), "did not quit");
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn workbench_in_a_pty_draws_takes_keys_and_restores_the_terminal() {
    let (mut child, parser, raw, mut writer, _master) = spawn(&[]);
    // Wait generously: the first start under a loaded CI machine can be slow.
    assert!(
        wait_for(&parser, "1 Parameters", Duration::from_secs(30)),
        "no first screen"
    );
    assert!(parser.lock().unwrap().screen().alternate_screen());
    writer.write_all(b"\t").unwrap();
    assert!(wait_for(
        &parser,
        "closed loop, maizza-neto-1974",
        Duration::from_secs(10)
    ));
    assert!(
        parser
            .lock()
            .unwrap()
            .screen()
            .contents()
            .contains("-1362.168")
    );
    writer.write_all(b"?").unwrap();
    assert!(wait_for(
        &parser,
        "Help (Esc closes)",
        Duration::from_secs(10)
    ));
    writer.write_all(b"?q").unwrap();
    let status = wait_exit(&mut *child);
    assert!(status.success());
    std::thread::sleep(Duration::from_millis(200));
    let screen = parser.lock().unwrap();
    assert!(
        !screen.screen().alternate_screen(),
        "left in the alternate screen"
    );
    assert!(!screen.screen().hide_cursor(), "cursor left hidden");
    // Raw mode off is not visible in the byte stream; leaving the alternate screen and
    // showing the cursor are, and come from ratatui::restore.
    let bytes = raw.lock().unwrap();
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.contains("\u{1b}[?1049l"));
}

/// At 80x24, as over SSH: the first screen shows the verdict (stable, with the dominant
/// poles), and an edit that destabilizes the loop shows UNSTABLE at once, without another
/// key. The scenario is collocated joint PD on Example 3's arm (passive: stable); setting
/// the shoulder's angle gain to +16 is positive position feedback (a real RHP pole).
#[test]
fn the_verdict_is_on_the_first_screen_and_follows_an_edit() {
    let (mut child, parser, _raw, mut writer, _master) =
        spawn(&["tests/fixtures/edge/workbench_joint_pd.toml"]);
    assert!(
        wait_for(&parser, "stable | closed loop", Duration::from_secs(30)),
        "no verdict on the first screen:\n{}",
        parser.lock().unwrap().screen().contents()
    );
    let first = parser.lock().unwrap().screen().contents();
    assert!(first.contains("dominant"), "{first}");
    assert!(first.contains("1 Parameters"), "{first}");
    writer.write_all(b":set control.gains[0][0] 16\r").unwrap();
    assert!(
        wait_for(&parser, "UNSTABLE", Duration::from_secs(10)),
        "{}",
        parser.lock().unwrap().screen().contents()
    );
    writer.write_all(b"q").unwrap();
    assert!(wait_for(
        &parser,
        "unsaved changes",
        Duration::from_secs(10)
    ));
    writer.write_all(b"d").unwrap();
    let status = wait_exit(&mut *child);
    assert!(status.success());
}
