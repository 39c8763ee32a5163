//! A job's progress and its end: the new results replace the old ones only when the job
//! succeeded (and, for a beam, only when the scenario is still the one searched).

use super::super::app::{App, LocusView, Pane, SimView};
use crate::report;
use crate::tui::error::TuiError;
use crate::tui::worker::JobOutput;

/// The label of the beam-search job ([`crate::tui::worker::Job::label`]).
const BEAM_LABEL: &str = "beam search";

/// A progress report: the status line shows the percentage.
pub fn progress(app: &mut App, f: f64) {
    if let Some((label, _)) = &app.busy {
        let label = label.clone();
        app.status = format!("{label}: {:.0} % (Esc cancels)", 100.0 * f);
        app.busy = Some((label, f));
    }
}

/// The job ended: keep its result, or log why it failed.
pub fn done(app: &mut App, result: Result<JobOutput, TuiError>) {
    app.cancel_requested = false;
    let label = app
        .busy
        .take()
        .map(|(l, _)| l)
        .unwrap_or_else(|| "job".into());
    match result {
        Ok(JobOutput::Sweep { key, points }) => {
            let n = points.len();
            let sel = Pane::RootLocus.index();
            app.selection[sel] = app.selection[sel].min(n.saturating_sub(1));
            let of = report::Of {
                name: &app.scenario.name,
                units: app.scenario.units,
            };
            app.locus = Some(LocusView::new(of, key, points));
            app.record(label, Ok(format!("root locus: {n} points")));
        }
        Ok(JobOutput::Beam(b)) => {
            let (scenario, view) = *b;
            if scenario == app.scenario {
                let n = view.poles.len();
                app.beam = Some(Ok(view));
                app.record(label, Ok(format!("beam: {n} poles")));
            } else {
                // The scenario changed meanwhile: search again.
                app.beam_pending = true;
            }
        }
        Ok(JobOutput::Simulate(out)) => {
            let n = out.main.rows.len();
            let msg = format!(
                "{}: {n} samples, {} rhs evaluations",
                out.main.label, out.main.stats.rhs_evals
            );
            let mut v = SimView::new(*out);
            v.select_signal(app.selected(crate::tui::app::Pane::TimePlots));
            app.sim = Some(v);
            app.record(label, Ok(msg));
        }
        Err(e) => {
            // A failed (or cancelled, or panicked) beam search: the Beam pane says why
            // instead of "searching" for ever.
            let searching = matches!(app.beam, Some(Err(TuiError::BeamSearching)));
            if searching && label == BEAM_LABEL {
                app.beam = Some(Err(e.clone()));
            }
            app.record(label, Err(e))
        }
    }
}
