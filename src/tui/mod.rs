//! The interactive workbench (feature `tui`), in The Elm Architecture: [`app::App`] holds
//! the state, [`action`] maps keys to [`action::Action`]s, [`update::update`] is the only
//! mutator, [`view::render`] draws `&App` and computes nothing. The event loop waits on
//! input (idle, it wakes five times a second only to look for a stop signal: CPU ≈ 0) and
//! redraws only after an event. Long work (sweeps, simulations, every beam search) runs on
//! the [`worker`] thread, so Esc and Ctrl-C always answer.
//!
//! Dependencies go one way: [`error`] ← [`views`] (view models, the simulation output) ←
//! [`worker`] (jobs) and [`app`] (state) ← [`action`] ← [`command`] ← [`update`] ←
//! [`script`], [`view`] and [`panes`] (drawing `&App`).

pub mod action;
pub mod app;
pub mod ascii;
pub mod command;
pub mod error;
pub mod line_edit;
pub mod pane;
pub mod panes;
pub mod provenance;
pub mod script;
pub mod sim_view;
pub mod update;
pub mod verdict;
pub mod view;
pub mod views;
pub mod worker;

pub use error::TuiError;
use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set while the workbench owns the terminal (raw mode, alternate screen).
static ACTIVE: AtomicBool = AtomicBool::new(false);

/// How often the idle event loop wakes to look for a stop signal, in milliseconds (no work
/// is done on such a wake: idle CPU stays ≈ 0).
const SIGNAL_POLL_MS: u64 = 200;

/// Give the terminal back: raw mode off, main screen, cursor shown. Safe to call twice.
pub fn restore_terminal() {
    use crossterm::{cursor, execute, terminal};
    let _ = terminal::disable_raw_mode();
    let _ = execute!(
        std::io::stdout(),
        terminal::LeaveAlternateScreen,
        cursor::Show
    );
}

/// [`restore_terminal`] if the workbench is running (for a signal handler or a panic hook).
pub fn restore_if_active() {
    if ACTIVE.swap(false, Ordering::SeqCst) {
        restore_terminal();
    }
}

/// Open the workbench on a scenario file (or the embedded default) and run until quit or
/// until a stop signal sets [`crate::cli::INTERRUPTED`] (SIGINT, SIGTERM, SIGHUP; the
/// binary installs the handlers). The terminal is restored on return, on error and on a
/// panic of the UI thread; a panic of a job is caught on the worker and logged
/// ([`worker::install_panic_hook`]), and nothing is printed over the screen.
pub fn run(path: Option<&Path>, ascii: bool) -> Result<(), TuiError> {
    if !std::io::stdout().is_terminal() || !std::io::stdin().is_terminal() {
        return Err(TuiError::NoTerminal);
    }
    // Every beam search goes to the worker: the UI thread never waits for one.
    let mut app = app::App::interactive(path)?;
    app.ascii = ascii;
    app.color = std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty());
    let mut terminal = ratatui::try_init()?;
    ACTIVE.store(true, Ordering::SeqCst);
    // Wraps ratatui's hook: a UI-thread panic restores the terminal, then prints.
    worker::install_panic_hook(restore_if_active);
    let result = event_loop(&mut terminal, &mut app);
    restore_if_active();
    drop(terminal);
    result
}

fn stop_requested() -> bool {
    crate::cli::INTERRUPTED.load(Ordering::SeqCst)
}

fn event_loop(terminal: &mut ratatui::DefaultTerminal, app: &mut app::App) -> Result<(), TuiError> {
    use crossterm::event::{self, Event, KeyEventKind};
    use std::sync::mpsc::TryRecvError;
    use std::time::Duration;
    let mut running: Option<worker::Running> = None;
    if let update::Effect::Start(job) = update::update(app, action::Action::JobProgress(0.0)) {
        running = Some(worker::spawn(*job));
    }
    terminal.draw(|f| view::render(app, f))?;
    while !app.quit && !stop_requested() {
        let mut effects = Vec::new();
        // Wait for input; wake every 50 ms while a job runs so its progress shows, and
        // now and then when idle to notice a stop signal.
        let wait = match running {
            Some(_) => Duration::from_millis(50),
            None => Duration::from_millis(SIGNAL_POLL_MS),
        };
        if event::poll(wait)? {
            match event::read()? {
                Event::Key(k) if k.kind != KeyEventKind::Release => {
                    if let Some(a) = action::map_key(app, k) {
                        effects.push(update::update(app, a));
                    }
                }
                Event::Resize(_, _) => {}
                _ => continue,
            }
        } else if running.is_none() {
            continue;
        }
        if let Some(r) = &running {
            loop {
                match r.rx.try_recv() {
                    Ok(worker::Msg::Progress(f)) => {
                        effects.push(update::update(app, action::Action::JobProgress(f)));
                    }
                    Ok(worker::Msg::Done(res)) => {
                        effects.push(update::update(app, action::Action::JobDone(res)));
                        running = None;
                        break;
                    }
                    Err(TryRecvError::Empty) => break,
                    // The thread ended without a result (it cannot, as jobs are caught,
                    // but a dead worker must not leave the app busy for ever).
                    Err(TryRecvError::Disconnected) => {
                        let lost = Err(TuiError::WorkerLost);
                        effects.push(update::update(app, action::Action::JobDone(lost)));
                        running = None;
                        break;
                    }
                }
            }
        }
        // Jobs: the elapsed time and the estimate move on between progress reports.
        if running.is_some()
            && let Some(f) = app.busy.as_ref().map(|b| b.fraction)
        {
            effects.push(update::update(app, action::Action::JobProgress(f)));
        }
        for e in effects {
            match e {
                update::Effect::None => {}
                update::Effect::Cancel => {
                    if let Some(r) = &running {
                        r.cancel.store(true, Ordering::Relaxed);
                    }
                }
                update::Effect::Start(job) => running = Some(worker::spawn(*job)),
                update::Effect::Snapshot(name) => {
                    let size = terminal.size()?;
                    let text = script::screen_text(app, size.width, size.height);
                    let path = std::path::PathBuf::from(format!("{name}.txt"));
                    let r = crate::io::write_atomic(&path, &text)
                        .map(|()| format!("wrote {}", path.display()))
                        .map_err(TuiError::from);
                    app.record(format!("snapshot {name}"), r);
                }
            }
        }
        terminal.draw(|f| view::render(app, f))?;
    }
    if let Some(r) = running {
        r.cancel.store(true, Ordering::Relaxed);
    }
    Ok(())
}
