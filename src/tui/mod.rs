//! The interactive workbench (feature `tui`), in The Elm Architecture: [`app::App`] holds
//! the state, [`action`] maps keys to [`action::Action`]s, [`update::update`] is the only
//! mutator, [`view::render`] draws `&App` and computes nothing. The event loop blocks on
//! input (no busy loop: idle CPU ≈ 0) and redraws only after an event.
//!
//! Dependencies go one way: [`error`] ← [`views`] (view models, the simulation output) ←
//! [`worker`] (jobs) and [`app`] (state) ← [`action`] ← [`command`] ← [`update`] ←
//! [`script`], [`view`] and [`panes`] (drawing `&App`).

pub mod action;
pub mod app;
pub mod command;
pub mod error;
pub mod panes;
pub mod script;
pub mod update;
pub mod view;
pub mod views;
pub mod worker;

pub use error::TuiError;
use std::io::IsTerminal;
use std::path::Path;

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
                        .map_err(TuiError::from);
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
