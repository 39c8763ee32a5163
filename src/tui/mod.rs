//! The interactive workbench (feature `tui`), in The Elm Architecture: [`app::App`] holds
//! the state, [`action`] maps keys to [`action::Action`]s, [`update::update`] is the only
//! mutator, [`view::render`] draws `&App` and computes nothing. The event loop blocks on
//! input (no busy loop: idle CPU ≈ 0) and redraws only after an event.

pub mod action;
pub mod app;
pub mod command;
pub mod panes;
pub mod script;
pub mod update;
pub mod view;
pub mod views;
pub mod worker;

use std::io::IsTerminal;
use std::path::Path;

/// Why the workbench could not run.
#[derive(Debug, thiserror::Error)]
pub enum TuiError {
    /// stdin or stdout is not a terminal.
    #[error(
        "no terminal: the workbench needs an interactive terminal (over SSH use `ssh -t`); \
         for scripts use a subcommand such as `flexarm poles FILE`"
    )]
    NoTerminal,
    /// The scenario could not be loaded.
    #[error("{0}")]
    Scenario(#[from] crate::error::ScenarioError),
    /// Terminal I/O failed.
    #[error("terminal: {0}")]
    Io(#[from] std::io::Error),
}

impl TuiError {
    /// Exit code: 2 for bad input or no terminal, 1 for I/O failures.
    pub fn exit_code(&self) -> i32 {
        match self {
            TuiError::NoTerminal | TuiError::Scenario(_) => 2,
            TuiError::Io(_) => 1,
        }
    }
}

/// Open the workbench on a scenario file (or the embedded default) and run until quit.
/// The terminal is restored on return, on error and on panic (ratatui's hook).
pub fn run(path: Option<&Path>, ascii: bool) -> Result<(), TuiError> {
    if !std::io::stdout().is_terminal() || !std::io::stdin().is_terminal() {
        return Err(TuiError::NoTerminal);
    }
    let mut app = match path {
        Some(p) => app::App::open(p)?,
        None => app::App::new(crate::scenario::Scenario::default_scenario(), None),
    };
    app.ascii = ascii;
    app.color = std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty());
    let mut terminal = ratatui::try_init()?;
    let result = event_loop(&mut terminal, &mut app);
    ratatui::restore();
    result
}

fn event_loop(terminal: &mut ratatui::DefaultTerminal, app: &mut app::App) -> Result<(), TuiError> {
    use crossterm::event::{self, Event, KeyEventKind};
    use std::time::Duration;
    let mut running: Option<worker::Running> = None;
    if let update::Effect::Start(job) = update::update(app, action::Action::JobProgress(0.0)) {
        running = Some(worker::spawn(*job));
    }
    terminal.draw(|f| view::render(app, f))?;
    while !app.quit {
        let mut effects = Vec::new();
        // Block on input when idle; poll while a job runs so its progress shows.
        let ready = match running {
            Some(_) => event::poll(Duration::from_millis(50))?,
            None => true,
        };
        if ready {
            match event::read()? {
                Event::Key(k) if k.kind != KeyEventKind::Release => {
                    if let Some(a) = action::map_key(app, k) {
                        effects.push(update::update(app, a));
                    }
                }
                Event::Resize(_, _) => {}
                _ => continue,
            }
        }
        if let Some(r) = &running {
            while let Ok(msg) = r.rx.try_recv() {
                let a = match msg {
                    worker::Msg::Progress(f) => action::Action::JobProgress(f),
                    worker::Msg::Done(res) => {
                        effects.push(update::update(app, action::Action::JobDone(res)));
                        running = None;
                        break;
                    }
                };
                effects.push(update::update(app, a));
            }
        }
        for e in effects {
            match e {
                update::Effect::None => {}
                update::Effect::Cancel => {
                    if let Some(r) = &running {
                        r.cancel.store(true, std::sync::atomic::Ordering::Relaxed);
                    }
                }
                update::Effect::Start(job) => running = Some(worker::spawn(*job)),
                update::Effect::Snapshot(name) => {
                    let size = terminal.size()?;
                    let text = script::screen_text(app, size.width, size.height);
                    let path = std::path::PathBuf::from(format!("{name}.txt"));
                    let r = crate::io::write_atomic(&path, &text)
                        .map(|()| format!("wrote {}", path.display()))
                        .map_err(|e| e.to_string());
                    app.record(format!("snapshot {name}"), r);
                }
            }
        }
        terminal.draw(|f| view::render(app, f))?;
    }
    if let Some(r) = running {
        r.cancel.store(true, std::sync::atomic::Ordering::Relaxed);
    }
    Ok(())
}
