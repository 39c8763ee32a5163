//! Long work on the worker thread: progress arrives, Esc (the cancel flag) stops a
//! simulation that would run for many seconds, and the previous results stay.
#![cfg(feature = "tui")]

use flexarm::scenario::Scenario;
use flexarm::tui::action::Action;
use flexarm::tui::app::App;
use flexarm::tui::update::{Effect, update};
use flexarm::tui::worker::{self, Msg};
use std::time::{Duration, Instant};

#[test]
fn a_long_simulation_is_cancelled_from_the_workbench() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/fig5_1.toml");
    // 2000x longer than Fig. 5.1: minutes of RK4 at dt = 2e-5 s.
    let s = Scenario::load(std::path::Path::new(path))
        .unwrap()
        .with_overrides(&["simulation.t_end=100.0".into()])
        .unwrap();
    let mut app = App::new(s, None);
    let before = app.closed_table.clone();
    let Effect::Start(job) = update(&mut app, Action::Run("simulate nonlinear".into())) else {
        panic!("no job started: {}", app.status);
    };
    assert!(app.busy.is_some());
    let running = worker::spawn(*job);
    // Wait for the first progress report, then press Esc.
    let start = Instant::now();
    let mut progressed = false;
    while start.elapsed() < Duration::from_secs(60) && !progressed {
        if let Ok(Msg::Progress(f)) = running.rx.recv_timeout(Duration::from_millis(100)) {
            progressed = f > 0.0;
            let _ = update(&mut app, Action::JobProgress(f));
        }
    }
    assert!(progressed, "no progress reported");
    assert!(app.status.contains('%'), "{}", app.status);
    assert_eq!(update(&mut app, Action::Cancel), Effect::Cancel);
    running
        .cancel
        .store(true, std::sync::atomic::Ordering::Relaxed);
    let stop = Instant::now();
    let done = loop {
        match running.rx.recv_timeout(Duration::from_secs(10)) {
            Ok(Msg::Done(r)) => break r,
            Ok(Msg::Progress(_)) => continue,
            Err(e) => panic!("no answer after cancel: {e}"),
        }
    };
    assert!(
        stop.elapsed() < Duration::from_secs(5),
        "cancel took {:?}",
        stop.elapsed()
    );
    assert!(
        done.as_ref().is_err_and(|e| e.contains("cancel")),
        "{done:?}"
    );
    let _ = update(&mut app, Action::JobDone(done));
    assert!(app.busy.is_none());
    assert!(app.sim.is_none());
    assert_eq!(app.closed_table, before);
    assert!(app.log.last().unwrap().result.is_err());
}
