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
    // 430x longer than Fig. 5.1: many seconds of RK4 at dt = 2e-5 s (950,001 rows, within
    // the default limits.rows = 1e6 of a result kept in memory).
    let s = Scenario::load(std::path::Path::new(path))
        .unwrap()
        .with_sets(&["simulation.t_end=19.0"])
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
        done.as_ref()
            .is_err_and(|e| e.to_string().contains("cancel")),
        "{done:?}"
    );
    let _ = update(&mut app, Action::JobDone(done));
    assert!(app.busy.is_none());
    assert!(app.sim.is_none());
    assert_eq!(app.closed_table, before);
    // A cancel is a note, not an error.
    let last = app.log.last().unwrap();
    assert!(
        last.result
            .as_ref()
            .is_ok_and(|m| m.contains("simulation cancelled after")),
        "{last:?}"
    );
    assert!(!app.status.contains("error"), "{}", app.status);
}

/// A beam of thousands of elements is searched on the worker; the old views stay meanwhile
/// and the new ones replace them when the job ends.
#[test]
fn a_big_beam_is_searched_on_the_worker() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/girvin_r3_half_end.toml"
    );
    let mut app = App::open(std::path::Path::new(path)).unwrap();
    let before = app.beam.clone();
    let Some(Ok(old)) = before.clone() else {
        panic!("no beam views at load")
    };
    let effect = update(&mut app, Action::Run("set beam.taper.elements 2000".into()));
    let Effect::Start(job) = effect else {
        panic!("expected a beam job, got {effect:?}")
    };
    assert_eq!(app.beam, before, "old views stay while the worker searches");
    let running = worker::spawn(*job);
    let done = loop {
        match running.rx.recv_timeout(Duration::from_secs(120)) {
            Ok(Msg::Done(r)) => break r,
            Ok(Msg::Progress(_)) => continue,
            Err(e) => panic!("beam job did not finish: {e}"),
        }
    };
    let _ = update(&mut app, Action::JobDone(done));
    let Some(Ok(v)) = &app.beam else {
        panic!("no beam views")
    };
    assert_eq!(v.elements.rows.len(), 2000);
    // Method 2 converges as NE^-2 (tests/beam_analytic.rs): p1 of 20 and of 2000 elements
    // differ by less than 0.1 %, and the count of poles in the same range is the same.
    assert!((v.poles[0] - old.poles[0]).abs() < 1e-3 * old.poles[0]);
    assert_eq!(v.poles.len(), old.poles.len());
}
