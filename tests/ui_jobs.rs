//! Jobs, design defaults, the Log pane and commands that do not apply (issue 13): progress
//! counts all the work, a cancel is a note, `:design` says which defaults it used and
//! warns about the loop it left, beam scenarios refuse arm commands by name, the Log shows
//! an entry whole, a late result of another scenario is dropped.
#![cfg(feature = "tui")]

use flexarm::scenario::Scenario;
use flexarm::tui::action::Action;
use flexarm::tui::app::{App, Pane};
use flexarm::tui::script::screen_text;
use flexarm::tui::update::{Effect, update};
use flexarm::tui::worker::{self, Busy, Stages, duration_text, progress_text};
use std::sync::atomic::AtomicBool;
use std::time::Duration;

fn path(name: &str) -> String {
    format!("{}/scenarios/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn open(name: &str) -> App {
    App::open(std::path::Path::new(&path(name))).expect("the scenario loads")
}

/// Run a command line; a job it starts runs here to the end (with the cancel flag as
/// given), as scripts do.
fn run(app: &mut App, line: &str, cancel: bool) {
    if let Effect::Start(job) = update(app, Action::Run(line.into())) {
        let flag = AtomicBool::new(cancel);
        let r = worker::run_job(&job, &mut |_| {}, &flag);
        let _ = update(app, Action::JobDone(r));
    }
}

/// Two stages weighted 3000 : 1000 (their step counts): the job's fraction is monotone,
/// 0.75 exactly when the first ends, below 1 until the last step of the second, then 1.
#[test]
fn progress_of_two_stages_is_monotone_and_ends_at_one_only_at_the_end() {
    let mut s = Stages::new(&[3000.0, 1000.0]);
    let mut seq = Vec::new();
    for k in 0..=3000 {
        seq.push(s.fraction(0, k as f64 / 3000.0));
    }
    // The first stage's end, reported twice, is still 3/4.
    seq.push(s.fraction(0, 1.0));
    assert_eq!(*seq.last().unwrap(), 0.75);
    for k in 0..=1000 {
        seq.push(s.fraction(1, k as f64 / 1000.0));
    }
    assert!(seq.windows(2).all(|w| w[0] <= w[1]), "not monotone");
    assert_eq!(*seq.last().unwrap(), 1.0);
    let ones = seq.iter().filter(|&&f| f >= 1.0).count();
    assert_eq!(ones, 1, "1.0 before the last step");
    // A report that goes back (or is NaN) does not lower the fraction.
    assert_eq!(s.fraction(0, 0.1), 1.0);
    let mut t = Stages::new(&[1.0, 1.0]);
    assert_eq!(t.fraction(1, 0.5), 0.75);
    assert_eq!(t.fraction(0, f64::NAN), 0.75);
}

/// The real simulation job with the linear overlay (Fig. 5.1): its progress is monotone,
/// reaches 1 only with its last report, and the overlay's half of the work is counted
/// (reports past one half come after the main run ended at 0.5).
#[test]
fn the_simulation_job_counts_the_linear_overlay() {
    let s = Scenario::load(std::path::Path::new(&path("fig5_1.toml"))).unwrap();
    let job = worker::Job::Simulate {
        scenario: s,
        overlay: true,
    };
    let mut seen = Vec::new();
    let r = worker::run_job(&job, &mut |f| seen.push(f), &AtomicBool::new(false));
    let out = match r {
        Ok(worker::JobOutput::Simulate(o)) => o,
        other => panic!("{other:?}"),
    };
    assert!(out.linear.is_some());
    assert!(seen.windows(2).all(|w| w[0] <= w[1]), "not monotone");
    assert_eq!(seen.last(), Some(&1.0));
    assert_eq!(seen.iter().filter(|&&f| f >= 1.0).count(), 1);
    // Both runs have the same steps: the main run ends at exactly one half.
    assert!(seen.contains(&0.5), "{seen:?}");
    let after = seen.iter().filter(|&&f| f > 0.5 && f < 1.0).count();
    assert!(after >= 10, "the overlay reported {after} times");
}

#[test]
fn the_status_of_a_running_job_reads_label_percent_elapsed_and_estimate() {
    let d = Duration::from_secs_f64(3.5);
    // 3.5 s × 0.57 / 0.43 = 4.64 s left.
    assert_eq!(
        progress_text("simulate", 0.43, d),
        "simulate 43 % 3.5 s, ~4.6 s left (Esc cancels)"
    );
    // Rounded down: 100 % only at the end.
    assert!(progress_text("sweep", 0.9999, d).starts_with("sweep 99 % 3.5 s, ~0.0 s left"));
    assert_eq!(
        progress_text("sweep", 1.0, d),
        "sweep 100 % 3.5 s (Esc cancels)"
    );
    // Nothing done yet: no estimate.
    assert_eq!(
        progress_text("beam search", 0.0, Duration::from_millis(200)),
        "beam search 0 % 0.2 s (Esc cancels)"
    );
    assert_eq!(duration_text(125.0), "2 min 05 s");
    assert_eq!(duration_text(3725.0), "1 h 02 min");
    assert_eq!(duration_text(f64::NAN), "0.0 s");
    assert_eq!(
        Busy::new("simulate (with linear overlay)", 0).noun(),
        "simulation"
    );
}

/// A simulation cancelled at 43 % (the cancel flag set) is a note in the status and the
/// log; the previous run stays.
#[test]
fn a_cancel_is_a_note_and_the_previous_results_stay() {
    let mut app = open("fig5_1.toml");
    run(&mut app, "simulate", false);
    let before = app.sim.as_ref().map(|v| v.out.main.rows.len());
    assert!(before.is_some(), "{}", app.status);
    let Effect::Start(job) = update(&mut app, Action::Run("simulate".into())) else {
        panic!("{}", app.status)
    };
    let _ = update(&mut app, Action::JobProgress(0.43));
    assert!(
        app.status
            .starts_with("simulate (with linear overlay) 43 % ")
    );
    let r = worker::run_job(&job, &mut |_| {}, &AtomicBool::new(true));
    assert!(r.as_ref().is_err_and(|e| e.is_cancel()), "{r:?}");
    let _ = update(&mut app, Action::JobDone(r));
    assert_eq!(
        app.status,
        "simulation cancelled after 43 % (previous results kept)"
    );
    assert!(!app.status.contains("error"));
    let last = app.log.last().unwrap();
    assert_eq!(last.result.as_deref().ok(), Some(app.status.as_str()));
    assert_eq!(app.sim.as_ref().map(|v| v.out.main.rows.len()), before);
    assert!(app.busy.is_none());
}

/// `:design lqr` on Fig. 5.1 says it used Q = I and R = I and warns that the dominant
/// pole is slow: the pole named is the slowest dominant row of the closed-loop pole table
/// (computed here from the scenario with method = "lqr"), and it is below a tenth of the
/// open-loop table's first flexible |λ| (the fifth smallest: four rigid-body poles).
#[test]
fn design_lqr_reports_its_default_weights_and_the_slow_dominant_pole() {
    let mut app = open("fig5_1.toml");
    run(&mut app, "design lqr", false);
    let s = &app.status;
    assert!(
        s.starts_with(
            "designed lqr with default Q = I (12 x 12), R = I (2 x 2) (set control.q / \
             control.r to choose)"
        ),
        "{s}"
    );
    // The independent tables.
    let sc = Scenario::load(std::path::Path::new(&path("fig5_1.toml")))
        .unwrap()
        .with_sets(&["control.method=\"lqr\""])
        .unwrap();
    let r = sc.resolved().unwrap();
    let a = flexarm::analysis::ArmAnalysis::new(r.arm().unwrap(), &r.control).unwrap();
    let closed = flexarm::spectrum::pole_rows(a.closed.as_deref().unwrap());
    let dominant = flexarm::spectrum::dominant_rows(a.closed.as_deref().unwrap());
    let slow = dominant
        .iter()
        .min_by(|x, y| x.magnitude.total_cmp(&y.magnitude))
        .unwrap();
    assert_eq!(slow.index, 1);
    assert!((slow.re + 1.000253).abs() < 1e-6, "{slow:?}");
    let mut open_mags: Vec<f64> = flexarm::spectrum::pole_rows(&a.open)
        .iter()
        .map(|p| p.magnitude)
        .collect();
    open_mags.sort_by(f64::total_cmp);
    let first_flexible = open_mags[4];
    assert!(slow.magnitude < 0.1 * first_flexible);
    assert!(
        s.contains(&format!(
            "warning: the dominant pole {:.4} (|lambda| {:.4} rad/s) is slower than a tenth \
             of the open-loop first flexible frequency {:.4} rad/s",
            slow.re, slow.magnitude, first_flexible
        )),
        "{s}"
    );
    // Every closed-loop pole with ζ < 0.01 (im >= 0) is named as undamped.
    let undamped: Vec<_> = closed
        .iter()
        .filter(|p| p.im >= 0.0 && p.damping.unwrap_or(0.0) < 0.01)
        .collect();
    assert!(
        s.contains(&format!("{} pole(s) left undamped", undamped.len())),
        "{s}"
    );
    for p in undamped {
        assert!(s.contains(&format!("{:.4}+-{:.4}j", p.re, p.im)), "{s}");
    }
    // The status is a note (not red), and the log keeps it whole.
    assert!(!s.starts_with("error"));
    assert_eq!(
        app.log.last().unwrap().result.as_deref().ok(),
        Some(s.as_str())
    );
}

/// `:design simon-mitter` on Fig. 5.1: base none, no shifts, the split of the rigid-body
/// poles to +-0.5j and +-1j, and the undamped poles it leaves.
#[test]
fn design_simon_mitter_says_which_shifts_it_used() {
    let mut app = open("fig5_1.toml");
    run(&mut app, "design simon-mitter", false);
    let s = &app.status;
    assert!(
        s.starts_with("designed simon-mitter with default base = none, no shifts"),
        "{s}"
    );
    assert!(s.contains("split to +-0.5j, +-1j rad/s"), "{s}");
    assert!(s.contains("6 pole(s) left undamped"), "{s}");
    assert!(s.contains("0.0000+-0.5000j (zeta 0.0000)"), "{s}");
    assert!(!s.contains("-0.0000"), "{s}");
    assert!(s.is_ascii(), "{s}");
    assert!(!s.contains("-0.000000"), "{s}");
}

/// Arm commands on a beam scenario say they need an arm, by name.
#[test]
fn arm_commands_on_a_beam_say_they_need_an_arm() {
    let mut app = open("girvin_tapb3.toml");
    for (line, command) in [
        ("sweep control.omega 1 8 5", "sweep"),
        ("simulate", "simulate"),
        ("design lqr", "design"),
        ("design grg 4 0.7", "design"),
        ("shift -1 1 -2 2", "shift"),
        ("formulation consistent", "formulation"),
        ("loop closed", "loop"),
        ("export gains /nonexistent/g.csv", "export gains"),
        ("export plots /nonexistent/p.csv", "export plots"),
        ("set arm.gravity 9.8", "set arm.gravity"),
    ] {
        let before = app.scenario.clone();
        let e = update(&mut app, Action::Run(line.into()));
        assert_eq!(e, Effect::None, "{line}");
        assert!(
            app.status.starts_with(&format!(
                "error: {command} needs an arm scenario (this is a beam"
            )),
            "{line}: {}",
            app.status
        );
        assert_eq!(app.scenario, before);
    }
}

/// And a beam command on an arm scenario says it needs a beam.
#[test]
fn beam_commands_on_an_arm_say_they_need_a_beam() {
    let mut app = open("fig5_1.toml");
    for (line, command) in [
        ("export beam /nonexistent/b.csv", "export beam"),
        (
            "set beam.elements[0].length 2",
            "set beam.elements[0].length",
        ),
    ] {
        let _ = update(&mut app, Action::Run(line.into()));
        assert!(
            app.status.starts_with(&format!(
                "error: {command} needs a beam scenario (this is an arm"
            )),
            "{line}: {}",
            app.status
        );
    }
}

/// A long error opens whole in the Log: Enter on its line shows every word of it (at
/// 80x24, where the status line cuts it), Esc closes; the title counts the rows.
#[test]
fn enter_on_a_log_line_shows_a_long_error_whole() {
    let mut app = App::new(Scenario::default_scenario(), None);
    let long = format!("sweep arm.links[1].youngs_modulus 1 2 {}", "9".repeat(60));
    let _ = update(&mut app, Action::Run(long.clone()));
    let Err(e) = &app.log.last().unwrap().result else {
        panic!("no error: {}", app.status)
    };
    let message = format!("error: {e}");
    assert!(message.len() > 70, "{message}");
    let _ = update(&mut app, Action::FocusPane(Pane::Log.index()));
    let rows = app.log.len();
    let closed = screen_text(&app, 80, 24);
    assert!(closed.contains(&format!("0 Log {rows}/{rows}")), "{closed}");
    let _ = update(&mut app, Action::Enter);
    assert!(app.log_open);
    let shown = screen_text(&app, 80, 24);
    // The popup's text without the frame, the line breaks and the spaces.
    let flat: String = shown
        .lines()
        .map(|l| l.trim_matches(|c: char| c == '│' || c == '|' || c == ' '))
        .collect::<Vec<_>>()
        .concat()
        .split_whitespace()
        .collect();
    let want: String = message.split_whitespace().collect();
    assert!(flat.contains(&want), "{shown}");
    let action: String = long.split_whitespace().collect();
    assert!(flat.contains(&action), "{shown}");
    let _ = update(&mut app, Action::Cancel);
    assert!(!app.log_open);
    assert!(!screen_text(&app, 80, 24).contains("(Esc closes)"));
}

/// Log rows wrap: nothing of a long entry is cut in the list either.
#[test]
fn log_rows_wrap_at_spaces_and_keep_every_character() {
    use flexarm::tui::panes::log::wrap;
    let text = "sweep needs an arm scenario (this is a beam: averyveryverylongword)";
    let lines = wrap(text, 12);
    assert!(lines.iter().all(|l| l.chars().count() <= 12), "{lines:?}");
    let joined: String = lines.concat().split_whitespace().collect();
    assert_eq!(joined, text.split_whitespace().collect::<String>());
    assert_eq!(wrap("", 5), vec![String::new()]);
    assert_eq!(wrap("ab cd", 0), vec!["a", "b", "c", "d"]);
}

/// A job's result for a scenario that is no longer loaded is dropped with a note: the new
/// scenario's views stay.
#[test]
fn a_late_result_of_the_previous_scenario_is_dropped() {
    let mut app = open("fig5_1.toml");
    let Effect::Start(job) = update(&mut app, Action::Run("simulate".into())) else {
        panic!("{}", app.status)
    };
    let r = worker::run_job(&job, &mut |_| {}, &AtomicBool::new(false));
    assert!(r.is_ok());
    // Another file is loaded while the job runs (as if the job had not held `:load` off).
    let running = app.busy.take();
    let _ = update(
        &mut app,
        Action::Run(format!("load {}", path("example3.toml"))),
    );
    assert!(app.status.starts_with("loaded"), "{}", app.status);
    app.busy = running;
    let _ = update(&mut app, Action::JobDone(r));
    assert!(
        app.sim.is_none(),
        "the old run arrived into the new scenario"
    );
    assert_eq!(
        app.status,
        "simulation result dropped: it was for a scenario no longer loaded"
    );
    assert!(app.busy.is_none());
}
