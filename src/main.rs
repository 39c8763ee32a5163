//! The `flexarm` binary: parse the command line, dispatch, print errors as plain lines and
//! exit with 0 (success), 1 (a computation could not be done) or 2 (bad input).

use clap::Parser;
use flexarm::cli::{self, Cli, Command};

fn main() {
    let cli = Cli::parse();
    std::process::exit(run(cli));
}

fn run(cli: Cli) -> i32 {
    let scenario = match &cli.command {
        None => Some(cli.scenario.clone()),
        Some(Command::Tui { scenario }) => Some(scenario.clone()),
        Some(_) => None,
    };
    if let Some(path) = scenario {
        return workbench(path, cli.ascii);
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
    let (text, out) = match cli::execute(cmd) {
        Ok(r) => r,
        Err(e) => return report(&e.to_string(), e.exit_code()),
    };
    let written = match out {
        Some(path) => flexarm::io::write_atomic(&path, &text),
        None => flexarm::io::write_stdout(&text),
    };
    match written {
        Ok(()) => 0,
        Err(e) => report(&e.to_string(), 1),
    }
}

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
    let text = match std::fs::read_to_string(file) {
        Ok(t) => t,
        Err(e) => return report(&format!("{}: cannot read: {e}", file.display()), 2),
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
