//! The integrated states of a run before the output columns are formed, its work counts,
//! and the progress-reporting rule shared by the integrators. The lowest layer of `sim`:
//! the integrators ([`super::rk4`], [`super::adaptive`], [`super::linear`]) fill a
//! [`Trajectory`], [`super::outputs`] reads it. Time in the scenario's time unit.

/// Work counts of a run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SimStats {
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive only).
    pub rejected: u64,
}

/// Integrated states at the output times, before the output columns are formed: one flat
/// buffer, reserved once, so that recording a step does not allocate.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// Output times.
    pub times: Vec<f64>,
    /// States at those times, `width` values each (absolute, or deviations for the linear
    /// model).
    pub states: Vec<f64>,
    /// Number of states.
    pub width: usize,
    /// Work counts.
    pub stats: SimStats,
}

impl Trajectory {
    /// An empty trajectory of `width` states with room for `points` outputs.
    pub fn with_capacity(width: usize, points: usize) -> Trajectory {
        Trajectory {
            times: Vec::with_capacity(points),
            states: Vec::with_capacity(points * width),
            width,
            stats: SimStats::default(),
        }
    }

    /// Record the state x at time t.
    pub fn push(&mut self, t: f64, x: &[f64]) {
        self.times.push(t);
        self.states.extend_from_slice(x);
    }

    /// The states, one slice per output time.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.states.chunks_exact(self.width.max(1))
    }

    /// The last recorded state.
    pub fn last(&self) -> Option<&[f64]> {
        self.rows().last()
    }
}

/// Report progress when it advanced by at least 1 % (and at the end).
pub(crate) fn report(progress: &mut dyn FnMut(f64), last: &mut f64, frac: f64) {
    if frac - *last >= 0.01 || (frac >= 1.0 && *last < 1.0) {
        progress(frac);
        *last = frac;
    }
}
