//! A job's progress and its end: the new results replace the old ones only when the job
//! succeeded, for the scenario file still loaded (a result of a job started before another
//! `:load` or `:new` is dropped with a note) and, for a beam, only when the scenario is
//! still the one searched. A cancel is a note, not an error: the previous results stay.

use super::super::app::{App, LocusView, Pane, SimView};
use crate::report;
use crate::tui::error::TuiError;
use crate::tui::worker::{Busy, JobOutput};

/// The label of the beam-search job ([`crate::tui::worker::Job::label`]).
const BEAM_LABEL: &str = "beam search";

/// A progress report (or, with the same fraction, a tick of the event loop): the status
/// line shows label, percent, elapsed time and the estimate of the time left. The
/// fraction never goes back.
pub fn progress(app: &mut App, f: f64) {
    if let Some(b) = &mut app.busy {
        if f.is_finite() {
            b.fraction = b.fraction.max(f.clamp(0.0, 1.0));
        }
        app.status = b.status(b.started.elapsed());
    }
}

/// The job ended: keep its result, note a cancel, or log why it failed.
pub fn done(app: &mut App, result: Result<JobOutput, TuiError>) {
    app.cancel_requested = false;
    let busy = app.busy.take();
    let label = busy
        .as_ref()
        .map(|b| b.label.clone())
        .unwrap_or_else(|| "job".into());
    // A result for a scenario file that is no longer loaded must not replace the new one's.
    if let Some(b) = &busy
        && b.generation != app.loads
    {
        let what = match &result {
            Ok(_) => "result",
            Err(e) if e.is_cancel() => "cancel",
            Err(_) => "failure",
        };
        app.record(
            label,
            Ok(format!(
                "{} {what} dropped: it was for a scenario no longer loaded",
                b.noun()
            )),
        );
        return;
    }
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
            if e.is_cancel() {
                let note = cancel_note(app, busy.as_ref(), &label);
                app.record(label, Ok(note));
            } else {
                app.record(label, Err(e))
            }
        }
    }
}

/// `simulation cancelled after 43 % (previous results kept)`.
pub fn cancel_note(app: &App, busy: Option<&Busy>, label: &str) -> String {
    let (noun, pct) = match busy {
        Some(b) => (b.noun().to_string(), (100.0 * b.fraction).floor().min(99.0)),
        None => (label.to_string(), 0.0),
    };
    let kept = if label.starts_with("simulate") {
        app.sim.is_some()
    } else if label.starts_with("sweep") {
        app.locus.is_some()
    } else {
        matches!(app.beam, Some(Ok(_)))
    };
    format!(
        "{noun} cancelled after {pct:.0} % ({})",
        if kept {
            "previous results kept"
        } else {
            "no earlier results"
        }
    )
}
