//! One workbench edit → recompute → render, headless at 120x40, on the embedded default
//! scenario (Example 3): `:set arm.links[1].ei 0.9` then `screen_text`, and the two halves on
//! their own. Issue 7 target: ≤ 5 ms for the whole.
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
