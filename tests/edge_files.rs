//! Files at the edges (issue 11, "Files"): `--out` writes the file a symbolic link names
//! and keeps the link; refuses directories, devices and FIFOs (exit 2, nothing touched);
//! an operating-system failure exits 1 with the OS's own message; a stop signal during a
//! command leaves the old `--out` file as it was and no temporary file behind (exit
//! 128 + signal). Expected contents come from the same command written to stdout (an
//! independent path through the binary), never from a stored copy of the output.

mod common;
use common::flexarm;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn tmp(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("flexarm-edge-files-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The names in a directory, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

const SCENARIO: &str = "scenarios/example3.toml";

/// `poles` to stdout: what every `--out` below must contain.
fn poles_stdout() -> String {
    let (code, out, err) = flexarm(&["poles", SCENARIO]);
    assert_eq!(code, 0, "{err}");
    out
}

#[cfg(unix)]
#[test]
fn out_through_a_symlink_writes_its_target_and_keeps_the_link() {
    let dir = tmp("symlink");
    let real = dir.join("real.txt");
    std::fs::write(&real, "old\n").unwrap();
    // A relative link, and a link to that link.
    std::os::unix::fs::symlink("real.txt", dir.join("link.txt")).unwrap();
    std::os::unix::fs::symlink("link.txt", dir.join("link2.txt")).unwrap();
    let out = dir.join("link2.txt");
    let (code, _, err) = flexarm(&["poles", SCENARIO, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for l in ["link.txt", "link2.txt"] {
        let m = std::fs::symlink_metadata(dir.join(l)).unwrap();
        assert!(m.file_type().is_symlink(), "{l} was replaced by a file");
    }
    assert_eq!(std::fs::read_to_string(&real).unwrap(), poles_stdout());
    assert_eq!(listing(&dir), ["link.txt", "link2.txt", "real.txt"]);
}

#[cfg(unix)]
#[test]
fn a_dangling_symlink_gets_its_target_created() {
    let dir = tmp("dangling");
    std::os::unix::fs::symlink("new.txt", dir.join("link.txt")).unwrap();
    let out = dir.join("link.txt");
    let (code, _, err) = flexarm(&["poles", SCENARIO, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        std::fs::symlink_metadata(&out)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("new.txt")).unwrap(),
        poles_stdout()
    );
}

#[cfg(unix)]
#[test]
fn a_symlink_cycle_is_refused() {
    let dir = tmp("cycle");
    std::os::unix::fs::symlink("b", dir.join("a")).unwrap();
    std::os::unix::fs::symlink("a", dir.join("b")).unwrap();
    let out = dir.join("a");
    let (code, _, err) = flexarm(&["poles", SCENARIO, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("symbolic links"), "{err}");
    assert_eq!(listing(&dir), ["a", "b"]);
}

#[test]
fn a_regular_file_is_replaced_atomically_and_keeps_its_mode() {
    let dir = tmp("regular");
    let f = dir.join("poles.txt");
    std::fs::write(&f, "old\n").unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&f, std::fs::Permissions::from_mode(0o600)).unwrap();
    }
    let (code, _, err) = flexarm(&["poles", SCENARIO, "--out", f.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(std::fs::read_to_string(&f).unwrap(), poles_stdout());
    assert_eq!(listing(&dir), ["poles.txt"], "a temporary file was left");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&f).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o600);
    }
}

#[test]
fn a_directory_is_refused_with_exit_2() {
    let dir = tmp("directory");
    let (code, out, err) = flexarm(&["poles", SCENARIO, "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("is a directory"), "{err}");
    assert!(dir.is_dir());
    assert!(listing(&dir).is_empty(), "{:?}", listing(&dir));
}

#[cfg(unix)]
#[test]
fn a_device_is_refused_and_left_a_device() {
    use std::os::unix::fs::FileTypeExt;
    let (code, out, err) = flexarm(&["poles", SCENARIO, "--out", "/dev/null"]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("/dev/null") && err.contains("character device"),
        "{err}"
    );
    let ft = std::fs::symlink_metadata("/dev/null").unwrap().file_type();
    assert!(ft.is_char_device(), "/dev/null is no longer a device");
    // The refusal comes before any work (here a 100 s simulation that is never run).
    let (code, _, err) = flexarm(&[
        "simulate",
        "scenarios/fig5_1.toml",
        "--set",
        "simulation.t_end=100.0",
        "--out",
        "/dev/null",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("character device"), "{err}");
}

#[cfg(unix)]
#[test]
fn a_fifo_is_refused() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tmp("fifo");
    let fifo = dir.join("pipe");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !matches!(made, Ok(s) if s.success()) {
        eprintln!("no mkfifo here: skipped");
        return;
    }
    let (code, out, err) = flexarm(&["poles", SCENARIO, "--out", fifo.to_str().unwrap()]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("FIFO"), "{err}");
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert_eq!(listing(&dir), ["pipe"]);
}

/// `--out` where the OS refuses: exit 1 and the OS's message (std's rendering of errno).
#[test]
fn an_unwritable_place_exits_1_with_the_os_message() {
    let dir = tmp("unwritable");
    let missing = dir.join("no-such-dir").join("poles.txt");
    let (code, _, err) = flexarm(&["poles", SCENARIO, "--out", missing.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("No such file or directory"), "{err}");
    // A parent that is a regular file.
    let file = dir.join("plain");
    std::fs::write(&file, "x").unwrap();
    let under = file.join("poles.txt");
    let (code, _, err) = flexarm(&["poles", SCENARIO, "--out", under.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("Not a directory"), "{err}");
    assert_eq!(listing(&dir), ["plain"]);
}

/// A read-only directory: exit 1, "Permission denied", the old file intact. Skipped when
/// the tests run with the privilege to write there anyway (root).
#[cfg(unix)]
#[test]
fn a_read_only_directory_exits_1_and_keeps_the_old_file() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tmp("readonly");
    let f = dir.join("poles.txt");
    std::fs::write(&f, "old\n").unwrap();
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o555)).unwrap();
    let privileged = std::fs::write(dir.join("probe"), "x").is_ok();
    if !privileged {
        let (code, _, err) = flexarm(&["poles", SCENARIO, "--out", f.to_str().unwrap()]);
        assert_eq!(code, 1, "{err}");
        assert!(err.contains("Permission denied"), "{err}");
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "old\n");
    } else {
        eprintln!("running with write privilege everywhere: read-only check skipped");
    }
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o755)).unwrap();
}

/// stdout on a full device: exit 1 and "No space left on device".
#[cfg(target_os = "linux")]
#[test]
fn stdout_on_a_full_disk_exits_1() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_flexarm"))
        .args(["poles", SCENARIO])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(full)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("No space left on device"), "{err}");
}

/// The library's writer follows the same rules: a link's target written, a refusal typed.
#[cfg(unix)]
#[test]
fn the_io_functions_apply_the_rules() {
    use flexarm::io::{AtomicWriter, Refusal, write_atomic};
    use std::io::Write;
    let dir = tmp("lib");
    let real = dir.join("real");
    std::fs::write(&real, "old").unwrap();
    std::os::unix::fs::symlink(&real, dir.join("link")).unwrap();
    write_atomic(&dir.join("link"), "new").unwrap();
    assert_eq!(std::fs::read_to_string(&real).unwrap(), "new");
    assert!(
        std::fs::symlink_metadata(dir.join("link"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
    // A streamed writer dropped without commit: the old contents stay, no temp file.
    let mut w = AtomicWriter::create(&dir.join("link")).unwrap();
    assert_eq!(w.target(), real.as_path());
    w.write_all(b"half").unwrap();
    drop(w);
    assert_eq!(std::fs::read_to_string(&real).unwrap(), "new");
    assert_eq!(listing(&dir), ["link", "real"]);
    let e = write_atomic(&dir, "x").unwrap_err();
    assert_eq!(e.refusal(), Some(Refusal::Directory));
    let e = write_atomic(Path::new("/dev/null"), "x").unwrap_err();
    assert_eq!(e.refusal(), Some(Refusal::CharDevice));
    let e = write_atomic(&dir.join("none").join("x"), "x").unwrap_err();
    assert_eq!(e.refusal(), None);
    assert_eq!(e.source.kind(), std::io::ErrorKind::NotFound);
}

/// The workbench's `save` and `export` go through the same functions: through a link
/// the target is written; a directory is refused and the script fails.
#[cfg(all(unix, feature = "tui"))]
#[test]
fn workbench_save_and_export_follow_links_and_refuse_directories() {
    let dir = tmp("workbench");
    std::fs::write(dir.join("real.csv"), "old\n").unwrap();
    std::os::unix::fs::symlink("real.csv", dir.join("poles.csv")).unwrap();
    let script = dir.join("s.txt");
    std::fs::write(
        &script,
        format!("export poles {}\n", dir.join("poles.csv").display()),
    )
    .unwrap();
    let (code, out, err) = flexarm(&["script", SCENARIO, script.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        std::fs::symlink_metadata(dir.join("poles.csv"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let (_, csv, _) = flexarm(&["poles", SCENARIO, "--format", "csv"]);
    assert_eq!(std::fs::read_to_string(dir.join("real.csv")).unwrap(), csv);
    std::fs::write(&script, format!("save {}\n", dir.display())).unwrap();
    let (code, _, err) = flexarm(&["script", SCENARIO, script.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("is a directory"), "{err}");
}

/// Whether process `pid` has a handler installed for signal `sig` (Linux: SigCgt).
#[cfg(target_os = "linux")]
fn catches(pid: u32, sig: u32) -> bool {
    let Ok(status) = std::fs::read_to_string(format!("/proc/{pid}/status")) else {
        return false;
    };
    status
        .lines()
        .find_map(|l| l.strip_prefix("SigCgt:"))
        .and_then(|h| u64::from_str_radix(h.trim(), 16).ok())
        .is_some_and(|mask| mask & (1 << (sig - 1)) != 0)
}

/// SIGTERM to `simulate --out F` while it runs: F keeps its old contents, no temporary
/// file is left, the exit code is 128 + 15 with a message. The signal is sent once the
/// process has its handler (read from /proc, not guessed from time) and, if it starts
/// writing, as soon as its temporary file appears.
#[cfg(target_os = "linux")]
#[test]
fn sigterm_during_simulate_keeps_the_old_out_file() {
    let dir = tmp("sigterm");
    let f = dir.join("run.csv");
    std::fs::write(&f, "old contents\n").unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_flexarm"))
        .args([
            "simulate",
            "scenarios/fig5_1.toml",
            "--set",
            "simulation.t_end=10.0",
            "--set",
            "limits.steps=100000000",
            "--set",
            "limits.rows=100000000",
            "--out",
            f.to_str().unwrap(),
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id();
    let mut ready = false;
    for _ in 0..2000 {
        if catches(pid, 15) {
            ready = true;
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert!(ready, "the process never installed its SIGTERM handler");
    // Give it a chance to open its temporary file (a streamed CSV does at once).
    for _ in 0..100 {
        if listing(&dir).len() > 1 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let killed = Command::new("kill")
        .args(["-TERM", &pid.to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(128 + 15), "{err}");
    assert!(err.contains("interrupted by SIGTERM"), "{err}");
    assert_eq!(std::fs::read_to_string(&f).unwrap(), "old contents\n");
    assert_eq!(listing(&dir), ["run.csv"], "a temporary file was left");
}
