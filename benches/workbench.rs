//! One workbench edit → recompute → render, headless at 120x40, on the embedded default
//! scenario (Example 3): `:set arm.links[1].ei 0.9` then `screen_text`, and the two halves on
//! their own. Issue 7 target: ≤ 5 ms for the whole.
//!
//! Plots (issue 13, target ≤ 5 ms per frame at 120x40): the Time plots with a run of 10⁶
//! samples (and its linear overlay), a cursor step on it, and the Root locus after a
//! 10⁵-point sweep. The run and the sweep are synthetic (a real 10⁶-sample simulation
//! takes minutes): a `SimResult` of damped sines in the simulation's column names, and
//! sweep points moving across the imaginary axis; the drawing does not depend on where
//! the numbers came from.
//! Run: `cargo bench --bench workbench`.

use divan::{Bencher, black_box};
use flexarm::scenario::Scenario;
use flexarm::tui::app::App;
use flexarm::tui::command::execute;
use flexarm::tui::script::screen_text;

fn main() {
    divan::main()
}

const EDIT: &str = "set arm.links[1].ei 0.9";

fn app() -> App {
    App::new(Scenario::default_scenario(), None)
}

/// Edit + recompute + render: `execute(set arm.links[1].ei 0.9)` then `screen_text(120, 40)`.
#[divan::bench]
fn edit_recompute_render(bencher: Bencher) {
    bencher.with_inputs(app).bench_local_refs(|app| {
        execute(app, EDIT).expect("set");
        screen_text(app, 120, 40)
    });
}

/// Edit + recompute only: `execute(set arm.links[1].ei 0.9)` (override, analysis, tables).
#[divan::bench]
fn edit_recompute(bencher: Bencher) {
    bencher
        .with_inputs(app)
        .bench_local_refs(|app| execute(app, EDIT).expect("set"));
}

/// Render only: `screen_text(120, 40)` of an up-to-date app (should do no computation).
#[divan::bench]
fn render(bencher: Bencher) {
    let mut app = app();
    execute(&mut app, EDIT).expect("set");
    bencher.bench_local(|| screen_text(black_box(&app), 120, 40));
}

/// `App::recompute` alone on the edited scenario (every derived view).
#[divan::bench]
fn recompute(bencher: Bencher) {
    let mut a = app();
    execute(&mut a, EDIT).expect("set");
    bencher
        .with_inputs(|| a.clone())
        .bench_local_refs(|app| app.recompute().expect("recompute"));
}

/// A synthetic run of `n` samples (t, theta1, theta2, tip, deflection columns).
fn synthetic_run(n: usize, phase: f64) -> flexarm::sim::SimResult {
    use flexarm::sim::Column;
    let names = [
        ("t", "s"),
        ("theta1", "deg"),
        ("theta2", "deg"),
        ("tip_x", "m"),
        ("tip_y", "m"),
        ("end_point_deflection", "m"),
    ];
    let columns = names
        .iter()
        .map(|(n, u)| Column {
            name: n.to_string(),
            unit: u.to_string(),
        })
        .collect();
    let rows = (0..n)
        .map(|i| {
            let t = i as f64 * 1e-5;
            let d = (-t).exp();
            vec![
                t,
                30.0 * d * (40.0 * t + phase).sin(),
                10.0 * d * (300.0 * t).cos(),
                0.9 * (t).cos(),
                0.9 * (t).sin(),
                1e-3 * d * (3000.0 * t).sin(),
            ]
        })
        .collect();
    flexarm::sim::SimResult {
        columns,
        rows,
        stats: Default::default(),
        label: "synthetic".into(),
    }
}

/// The default scenario's workbench with a synthetic 10⁶-sample run, focused on Time plots.
fn app_with_run() -> App {
    use flexarm::tui::app::{Pane, SimOutput, SimView};
    let mut a = app();
    let arm = a.results.as_ref().expect("analysis").params.clone();
    let out = SimOutput {
        main: synthetic_run(1_000_000, 0.0),
        linear: Some(synthetic_run(1_000_000, 0.1)),
        arm: flexarm::model::arm::twolink::TwoLink::new(arm),
    };
    a.sim = Some(SimView::new(out));
    a.focus = Pane::TimePlots;
    a
}

/// Time plots redraw at 120x40 with 10⁶ samples and the linear overlay (envelope from the
/// pyramids: O(columns · log N) per frame).
#[divan::bench]
fn time_plots_render_1e6(bencher: Bencher) {
    let app = app_with_run();
    bencher.bench_local(|| screen_text(black_box(&app), 120, 40));
}

/// One `]` (cursor step, the arm redrawn) and the redraw, 10⁶ samples.
#[divan::bench]
fn time_plots_cursor_step_1e6(bencher: Bencher) {
    let mut app = app_with_run();
    bencher.bench_local(|| {
        let _ = flexarm::tui::update::update(
            &mut app,
            flexarm::tui::action::Action::Cursor {
                forward: true,
                coarse: false,
            },
        );
        screen_text(&app, 120, 40)
    });
}

/// Root locus redraw at 120x40 after a synthetic 10⁵-point sweep (per-cell deduplicated
/// points, the table window only).
#[divan::bench]
fn locus_render_1e5(bencher: Bencher) {
    use flexarm::spectrum::Pole;
    use flexarm::study::sweep::SweepPoint;
    use flexarm::tui::app::{LocusView, Pane};
    let n = 100_000;
    let points: Vec<SweepPoint> = (0..n)
        .map(|i| {
            let s = i as f64 / n as f64;
            let pole = |k: usize, re: f64, im: f64| Pole {
                index: k,
                re,
                im,
                magnitude: re.hypot(im),
                damping: Some(-re / re.hypot(im)),
            };
            let (re, im) = (-500.0 + 520.0 * s, 100.0 + 900.0 * s * s);
            SweepPoint {
                value: 200.0 + 1000.0 * s,
                poles: vec![pole(1, re, im), pole(2, 1.5 * re - 50.0, 0.5 * im)],
                max_re: re,
            }
        })
        .collect();
    let mut a = app();
    let of = flexarm::report::Of {
        name: "synthetic",
        units: a.scenario.units,
    };
    a.locus = Some(LocusView::new(of, "control.omega".into(), points));
    a.focus = Pane::RootLocus;
    a.selection[Pane::RootLocus.index()] = n / 2;
    bencher.bench_local(|| screen_text(black_box(&a), 120, 40));
}
