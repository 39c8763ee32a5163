//! The `flexarm` binary: parse the command line, dispatch, print errors as plain lines and
//! exit with 0 (success), 1 (a computation could not be done or output could not be
//! written), 2 (bad input, including an `--out` path that is no regular file) or 128 + the
//! signal's number when SIGINT, SIGTERM or SIGHUP stopped it (130, 143, 129).
//!
//! Signals: the first SIGINT/SIGTERM/SIGHUP sets [`cli::INTERRUPTED`], which long
//! computations poll; the command then stops without writing (an `--out` file keeps its old
//! contents, the temporary file is removed) and the workbench restores the terminal and
//! quits. A second signal ends the process at once (after restoring the terminal).

use clap::Parser;
use flexarm::cli::{self, Cli, Command};
use std::path::Path;
use std::sync::atomic::{AtomicI32, Ordering};

/// The first stop signal received (0: none).
static SIGNAL: AtomicI32 = AtomicI32::new(0);

fn main() {
    let cli = Cli::parse();
    if let Err(e) = watch_signals() {
        eprintln!("flexarm: cannot install signal handlers: {e}");
    }
    std::process::exit(run(cli));
}

/// A thread that turns SIGINT, SIGTERM and SIGHUP into [`cli::INTERRUPTED`]; a second
/// signal restores the terminal (when the workbench runs) and ends the process as the
/// signal's default action would.
fn watch_signals() -> std::io::Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    std::thread::Builder::new()
        .name("flexarm-signals".into())
        .spawn(move || {
            for sig in signals.forever() {
                let _ = SIGNAL.compare_exchange(0, sig, Ordering::SeqCst, Ordering::SeqCst);
                if cli::INTERRUPTED.swap(true, Ordering::SeqCst) {
                    restore_terminal();
                    let _ = signal_hook::low_level::emulate_default_handler(sig);
                    signal_hook::low_level::exit(128 + sig);
                }
            }
        })?;
    Ok(())
}

/// When a stop signal arrived: its message on stderr (`what` says what was not done) and
/// the exit code 128 + signal.
fn interrupted(what: &str) -> Option<i32> {
    if !cli::INTERRUPTED.load(Ordering::SeqCst) {
        return None;
    }
    let sig = SIGNAL.load(Ordering::SeqCst);
    let name = match sig {
        signal_hook::consts::SIGINT => "SIGINT",
        signal_hook::consts::SIGTERM => "SIGTERM",
        signal_hook::consts::SIGHUP => "SIGHUP",
        _ => "a signal",
    };
    Some(report(
        &format!("interrupted by {name}; {what}"),
        128 + if sig > 0 {
            sig
        } else {
            signal_hook::consts::SIGINT
        },
    ))
}

/// The `--out` path of a command, if it has one.
fn out_path(cmd: &Command) -> Option<&Path> {
    let c = match cmd {
        Command::Check(c) | Command::Gains(c) | Command::Failures(c) | Command::Compare(c) => c,
        Command::Poles { common, .. }
        | Command::Sensitivity { common, .. }
        | Command::Sweep { common, .. }
        | Command::Bandwidth { common, .. }
        | Command::Beam { common, .. } => common,
        Command::Simulate(a) => return a.out.as_deref(),
        _ => return None,
    };
    c.out.as_deref()
}

/// An error writing output: exit 2 when the path can never be written (a directory, a
/// device, a FIFO), 1 when the operating system refused (permissions, a full disk).
fn write_failed(e: &flexarm::io::WriteError) -> i32 {
    let code = if e.refusal().is_some() { 2 } else { 1 };
    report(&e.to_string(), code)
}

fn run(cli: Cli) -> i32 {
    let scenario = match &cli.command {
        None => Some(cli.scenario.clone()),
        Some(Command::Tui { scenario }) => Some(scenario.clone()),
        Some(_) => None,
    };
    if let Some(path) = scenario {
        let code = workbench(path, cli.ascii);
        return interrupted("the workbench closed without saving").unwrap_or(code);
    }
    let Some(cmd) = &cli.command else { return 2 };
    if let Command::Script {
        scenario,
        file,
        size,
        snapshots,
    } = cmd
    {
        return script(scenario, file, size, snapshots.as_deref());
    }
    // Refuse an unwritable --out before the work, not after it.
    if let Some(path) = out_path(cmd)
        && let Err(e) = flexarm::io::check_writable(path)
    {
        return write_failed(&e);
    }
    let result = cli::execute(cmd);
    if let Some(code) = interrupted("nothing written") {
        return code;
    }
    let (text, out) = match result {
        Ok(r) => r,
        Err(e) => return report(&e.to_string(), e.exit_code()),
    };
    let written = match out {
        Some(path) => flexarm::io::write_atomic(&path, &text),
        None => flexarm::io::write_stdout(&text),
    };
    match written {
        Ok(()) => 0,
        Err(e) => write_failed(&e),
    }
}

#[cfg(feature = "tui")]
fn restore_terminal() {
    flexarm::tui::restore_if_active();
}

#[cfg(not(feature = "tui"))]
fn restore_terminal() {}

fn report(msg: &str, code: i32) -> i32 {
    eprintln!("flexarm: {msg}");
    code
}

#[cfg(feature = "tui")]
fn workbench(path: Option<std::path::PathBuf>, ascii: bool) -> i32 {
    match flexarm::tui::run(path.as_deref(), ascii) {
        Ok(()) => 0,
        Err(e) => report(&format!("{e:#}"), e.exit_code()),
    }
}

#[cfg(feature = "tui")]
fn script(
    scenario: &std::path::Path,
    file: &std::path::Path,
    size: &str,
    snapshots: Option<&std::path::Path>,
) -> i32 {
    use flexarm::tui::{app::App, script};
    let size = match script::parse_size(size) {
        Ok(s) => s,
        Err(e) => return report(&format!("--size: {e}"), 2),
    };
    let mut app = match App::open(scenario) {
        Ok(a) => a,
        Err(e) => return report(&e.to_string(), 2),
    };
    // The same bounded read as a scenario: a regular file of at most 16 MiB, UTF-8.
    let text = match flexarm::scenario::read_text(file) {
        Ok(t) => t,
        Err(e) => return report(&e.to_string(), 2),
    };
    match script::run_script(
        &mut app,
        &text,
        &file.display().to_string(),
        size,
        snapshots,
    ) {
        Ok(n) => {
            println!("{n} commands run");
            0
        }
        Err(e) => report(&e.to_string(), 1),
    }
}

#[cfg(not(feature = "tui"))]
fn script(
    _scenario: &std::path::Path,
    _file: &std::path::Path,
    _size: &str,
    _snapshots: Option<&std::path::Path>,
) -> i32 {
    report("this build has no workbench (feature \"tui\" is off)", 2)
}

#[cfg(not(feature = "tui"))]
fn workbench(_path: Option<std::path::PathBuf>, _ascii: bool) -> i32 {
    report(
        "this build has no workbench (feature \"tui\" is off); use a subcommand",
        2,
    )
}
