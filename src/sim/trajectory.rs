//! How the integrators hand over their states, their work counts, and the
//! progress-reporting rule they share. The lowest layer of `sim`: the integrators
//! ([`super::rk4`], [`super::adaptive`], [`super::linear`]) call an [`Emit`] at every output
//! time, in order, with no buffering (so a run of any length holds one state at a time);
//! [`super::run`](mod@super::run) turns the states it keeps into output rows. Time in the
//! scenario's time unit.

use super::SimError;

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

/// Receives the state x at output time t (absolute, or deviations for the linear model),
/// in time order; an error stops the integration and is returned by it.
pub type Emit<'a> = dyn FnMut(f64, &[f64]) -> Result<(), SimError> + 'a;

/// Report progress when it advanced by at least 1 % (and at the end).
pub(crate) fn report(progress: &mut dyn FnMut(f64), last: &mut f64, frac: f64) {
    if frac - *last >= 0.01 || (frac >= 1.0 && *last < 1.0) {
        progress(frac);
        *last = frac;
    }
}
