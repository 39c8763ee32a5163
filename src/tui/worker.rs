//! Long work off the UI thread: a job runs on a worker thread, reports progress through a
//! channel, and stops when its cancel flag is set (Esc). The state's previous results stay
//! until the new ones arrive. Scripts run the same jobs synchronously ([`run_job`]), so
//! their snapshots are deterministic.

use super::error::TuiError;
use super::views::{BeamView, SimOutput};
use crate::scenario::Scenario;
use crate::study::sweep::{self, SweepPoint};
use std::cell::{Cell, RefCell};
use std::sync::atomic::AtomicBool;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Once};
use std::time::{Duration, Instant};

/// A unit of long work, with everything it needs (owned: it crosses threads).
#[derive(Debug, Clone, PartialEq)]
pub enum Job {
    /// Root locus of the dominant poles against a key.
    Sweep {
        /// The scenario at the start of the sweep.
        scenario: Scenario,
        /// Key path varied.
        key: String,
        /// Values.
        values: Vec<f64>,
    },
    /// Search a (big) beam and prepare its views.
    Beam {
        /// The beam scenario.
        scenario: Scenario,
    },
    /// The scenario's simulation, and the linear model's beside it when `overlay`.
    Simulate {
        /// The scenario to simulate.
        scenario: Scenario,
        /// Also run the linear model (exact matrix exponential) for comparison.
        overlay: bool,
    },
}

impl Job {
    /// A short label for the status line and the log.
    pub fn label(&self) -> String {
        match self {
            Job::Sweep { key, values, .. } => format!("sweep {key} ({} points)", values.len()),
            Job::Beam { .. } => "beam search".into(),
            Job::Simulate { overlay, .. } => {
                format!(
                    "simulate{}",
                    if *overlay {
                        " (with linear overlay)"
                    } else {
                        ""
                    }
                )
            }
        }
    }
}

/// The running job as the state sees it: what it is, how far it got, since when, and for
/// which loaded file (its result is dropped when another file was loaded meanwhile).
#[derive(Debug, Clone)]
pub struct Busy {
    /// [`Job::label`].
    pub label: String,
    /// Fraction done, 0..=1.
    pub fraction: f64,
    /// When it started (elapsed time and the estimate of the time left).
    pub started: Instant,
    /// The app's load counter when it started ([`crate::tui::app::App::loads`]).
    pub generation: u64,
}

impl Busy {
    /// A job labelled `label` starting now, at 0 %, on load `generation`.
    pub fn new(label: impl Into<String>, generation: u64) -> Busy {
        Busy {
            label: label.into(),
            fraction: 0.0,
            started: Instant::now(),
            generation,
        }
    }

    /// What the job is, as a noun for messages: `simulation`, `sweep`, `beam search`.
    pub fn noun(&self) -> &str {
        if self.label.starts_with("simulate") {
            "simulation"
        } else if self.label.starts_with("sweep") {
            "sweep"
        } else {
            &self.label
        }
    }

    /// The status line while it runs, `elapsed` after its start ([`progress_text`]).
    pub fn status(&self, elapsed: Duration) -> String {
        progress_text(&self.label, self.fraction, elapsed)
    }
}

/// The status line of a running job: label, percent done (rounded down: 100 % only at
/// the end), elapsed time and, once something is done, the estimate of the time left
/// (elapsed × (1 − f) / f): `simulate 43 % 3.5 s, ~4.6 s left (Esc cancels)`.
pub fn progress_text(label: &str, fraction: f64, elapsed: Duration) -> String {
    let f = if fraction.is_finite() {
        fraction.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let pct = if f >= 1.0 {
        100.0
    } else {
        (100.0 * f).floor().min(99.0)
    };
    let t = elapsed.as_secs_f64();
    let left = if f > 0.0 && f < 1.0 {
        format!(", ~{} left", duration_text(t * (1.0 - f) / f))
    } else {
        String::new()
    };
    format!(
        "{label} {pct:.0} % {}{left} (Esc cancels)",
        duration_text(t)
    )
}

/// A duration for the status line: `3.5 s` below a minute, `2 min 05 s`, `1 h 02 min`.
pub fn duration_text(seconds: f64) -> String {
    let s = if seconds.is_finite() {
        seconds.max(0.0)
    } else {
        0.0
    };
    if s < 59.95 {
        format!("{s:.1} s")
    } else if s < 3600.0 {
        let whole = s.round() as u64;
        format!("{} min {:02} s", whole / 60, whole % 60)
    } else {
        let min = (s / 60.0).round() as u64;
        format!("{} h {:02} min", min / 60, min % 60)
    }
}

/// The progress of a job made of stages run one after the other, each weighted by its
/// work (its step count): stage i at fraction f of its own work is
/// (w_0 + … + w_{i−1} + w_i f) / Σw of the job. The result never goes back (a value below
/// one reported before is raised to it) and is exactly 1 only when the last stage reports
/// its end; before that it stays below 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Stages {
    weights: Vec<f64>,
    last: f64,
}

impl Stages {
    /// Stages of these weights (steps); a weight that is not a positive finite number
    /// counts as 1.
    pub fn new(weights: &[f64]) -> Stages {
        let weights = weights
            .iter()
            .map(|&w| if w.is_finite() && w > 0.0 { w } else { 1.0 })
            .collect();
        Stages { weights, last: 0.0 }
    }

    /// The job's fraction done when stage `stage` (0-based) is at `f` of its own work.
    pub fn fraction(&mut self, stage: usize, f: f64) -> f64 {
        let n = self.weights.len();
        let stage = stage.min(n.saturating_sub(1));
        let f = if f.is_finite() {
            f.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let total: f64 = self.weights.iter().sum();
        if total <= 0.0 || !total.is_finite() {
            return self.last;
        }
        let before: f64 = self.weights[..stage].iter().sum();
        let own = self.weights.get(stage).copied().unwrap_or(0.0);
        let at_end = stage + 1 >= n && f >= 1.0;
        let x = if at_end {
            1.0
        } else {
            ((before + own * f) / total).min(1.0 - f64::EPSILON)
        };
        self.last = self.last.max(x);
        self.last
    }
}

/// What a job produced.
#[derive(Debug, Clone, PartialEq)]
pub enum JobOutput {
    /// A root locus.
    Sweep {
        /// Key path varied.
        key: String,
        /// The points.
        points: Vec<SweepPoint>,
    },
    /// A simulation (boxed: it is large).
    Simulate(Box<SimOutput>),
    /// Beam views, for the scenario they were computed from.
    Beam(Box<(Scenario, BeamView)>),
}

/// A message from the worker.
#[derive(Debug, Clone, PartialEq)]
pub enum Msg {
    /// Fraction done, 0..=1.
    Progress(f64),
    /// Finished (or failed, or cancelled).
    Done(Result<JobOutput, TuiError>),
}

/// Run a job to the end on this thread.
pub fn run_job(
    job: &Job,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<JobOutput, TuiError> {
    match job {
        Job::Sweep {
            scenario,
            key,
            values,
        } => {
            let mut p = |done: usize, total: usize| progress(done as f64 / total.max(1) as f64);
            let points = sweep::sweep_key(scenario, key, values, &mut p, cancel)?;
            Ok(JobOutput::Sweep {
                key: key.clone(),
                points,
            })
        }
        Job::Beam { scenario } => {
            progress(0.0);
            let v = BeamView::of_with_cancel(scenario, cancel)?;
            progress(1.0);
            Ok(JobOutput::Beam(Box::new((scenario.clone(), v))))
        }
        Job::Simulate { scenario, overlay } => {
            let r = scenario.resolved()?;
            let (Some(params), Some(plan)) = (r.arm(), r.simulation.as_ref()) else {
                return Err(TuiError::NothingToSimulate);
            };
            // A prescribed motion has no linear counterpart (the linear model refuses it).
            let prescribed = matches!(plan.input, crate::sim::Input::Prescribed(_));
            let with_linear = *overlay && !prescribed;
            // Progress counts both runs, weighted by their steps (the same output grid):
            // 100 % only at the end of the last one.
            let steps = crate::sim::plan::Grid::intervals(plan.t_end, plan.dt);
            let weights = if with_linear {
                vec![steps, steps]
            } else {
                vec![steps]
            };
            let mut stages = Stages::new(&weights);
            // Every row is kept for the plot: the scenario's limits.rows bounds them.
            let main = crate::sim::simulate_within(
                params,
                &r.control,
                plan,
                &r.limits,
                &mut |f| progress(stages.fraction(0, f)),
                cancel,
            )?;
            let linear = if with_linear {
                let lin = crate::sim::SimOptions {
                    model: Some(crate::sim::Model::Linear),
                    integrator: Some(crate::sim::Integrator::Exact),
                    ..Default::default()
                };
                let plan = plan.with_options(&lin)?;
                Some(crate::sim::simulate_within(
                    params,
                    &r.control,
                    &plan,
                    &r.limits,
                    &mut |f| progress(stages.fraction(1, f)),
                    cancel,
                )?)
            } else {
                None
            };
            let params = params.clone();
            let arm = crate::model::arm::twolink::TwoLink::new(params);
            Ok(JobOutput::Simulate(Box::new(SimOutput {
                main,
                linear,
                arm,
            })))
        }
    }
}

/// A running job: its messages and its cancel flag.
#[derive(Debug)]
pub struct Running {
    /// Messages from the worker thread.
    pub rx: Receiver<Msg>,
    /// Set to stop the job.
    pub cancel: Arc<AtomicBool>,
}

/// Start a job on a new thread. A panic inside it ends the job with
/// [`TuiError::JobPanicked`] (see [`run_caught`]); the app stays usable.
pub fn spawn(job: Job) -> Running {
    spawn_task(move |progress, cancel| run_job(&job, progress, cancel))
}

/// Start any job body on a new worker thread: it gets a progress callback (fraction done)
/// and the cancel flag; its result (or its caught panic) arrives as [`Msg::Done`]. If the
/// thread cannot be started the channel closes without a `Done`, which the event loop
/// reports as [`TuiError::WorkerLost`].
pub fn spawn_task<F>(task: F) -> Running
where
    F: FnOnce(&mut dyn FnMut(f64), &AtomicBool) -> Result<JobOutput, TuiError> + Send + 'static,
{
    let (tx, rx): (Sender<Msg>, Receiver<Msg>) = channel();
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    let started = std::thread::Builder::new()
        .name("flexarm-worker".into())
        .spawn(move || {
            let ptx = tx.clone();
            let mut last = -1.0;
            let mut progress = |f: f64| {
                // Throttle: one message per percent.
                if f - last >= 0.01 || f >= 1.0 {
                    last = f;
                    let _ = ptx.send(Msg::Progress(f));
                }
            };
            let result = run_caught(|| task(&mut progress, &flag));
            let _ = tx.send(Msg::Done(result));
        });
    // A thread that could not start dropped its sender: the caller sees a closed channel.
    drop(started);
    Running { rx, cancel }
}

thread_local! {
    /// Set while this thread runs a job inside [`run_caught`].
    static IN_JOB: Cell<bool> = const { Cell::new(false) };
    /// The last panic of a job on this thread, as the hook described it.
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

static HOOK: Once = Once::new();

/// Install (once per process) a panic hook for the workbench: a panic inside a job
/// ([`run_caught`]) is recorded with its location and not printed (it would draw over the
/// screen); any other panic calls `restore` (give the terminal back) and then the hook
/// that was there before (which prints it).
pub fn install_panic_hook(restore: fn()) {
    HOOK.call_once(|| {
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if IN_JOB.try_with(Cell::get).unwrap_or(false) {
                let payload = info.payload();
                let what = payload
                    .downcast_ref::<&str>()
                    .copied()
                    .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
                    .unwrap_or("a panic");
                let text = match info.location() {
                    Some(l) => format!("{what} (at {}:{})", l.file(), l.line()),
                    None => what.to_string(),
                };
                let _ = LAST_PANIC.try_with(|p| *p.borrow_mut() = Some(text));
            } else {
                restore();
                prev(info);
            }
        }));
    });
}

/// Run a job body, turning a panic into [`TuiError::JobPanicked`] with its message (and
/// its location, when [`install_panic_hook`] is installed).
pub fn run_caught(
    body: impl FnOnce() -> Result<JobOutput, TuiError>,
) -> Result<JobOutput, TuiError> {
    IN_JOB.with(|c| c.set(true));
    let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(body));
    IN_JOB.with(|c| c.set(false));
    caught.unwrap_or_else(|payload| {
        let recorded = LAST_PANIC.with(|p| p.borrow_mut().take());
        let message = recorded.unwrap_or_else(|| {
            payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic".into())
        });
        Err(TuiError::JobPanicked { message })
    })
}
