//! The errors of the beam models: what the transfer-matrix chain, its root search, the
//! tapers and the assumed-modes model refuse, and why.

use super::RootKind;
use thiserror::Error;

/// Errors of the beam models (transfer matrices, tapers, assumed modes).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum BeamError {
    /// A beam needs at least one element.
    #[error("the beam has no elements; give at least one element or a taper")]
    NoElements,
    /// An element property is not finite and positive.
    #[error("element {index}: {field} must be finite and > 0 (got {value})")]
    InvalidElement {
        /// Element index, 0-based from the base.
        index: usize,
        /// The property's name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A hub or tip property is not finite and non-negative.
    #[error("{field} must be finite and >= 0 (got {value})")]
    InvalidPointElement {
        /// The property's name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A search range is not 0 <= from < to, finite.
    #[error("search range must satisfy 0 <= from < to, both finite (got from = {from}, to = {to})")]
    InvalidRange {
        /// Lower end given (rad/s).
        from: f64,
        /// Upper end given (rad/s).
        to: f64,
    },
    /// The root search could not prove that it bracketed every root.
    #[error(
        "could not certify the {kind} between {from:.6} and {to:.6} rad/s: the argument \
         principle counts {counted} roots but {bracketed} sign changes were found (a double \
         or near-double root?); try a slightly different range"
    )]
    Uncertified {
        /// What was searched for.
        kind: RootKind,
        /// Lower end of the interval where the counts disagree (rad/s).
        from: f64,
        /// Its upper end (rad/s).
        to: f64,
        /// Roots counted by the argument principle (−1 if the count failed).
        counted: i64,
        /// Sign changes found on the finest grid.
        bracketed: usize,
    },
    /// A taper or design parameter is out of its domain.
    #[error("{field}: {reason} (got {value})")]
    InvalidParameter {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The domain it violates.
        reason: &'static str,
    },
    /// No taper ratio in the allowed range gives the wanted first-zero/first-pole ratio.
    #[error(
        "zero/pole ratio {target} is out of reach: taper ratios R = A/B from {r_min} to {r_max} \
         give {min:.6} to {max:.6}"
    )]
    RatioOutOfReach {
        /// The wanted first-zero/first-pole ratio.
        target: f64,
        /// Smallest ratio the allowed taper ratios give.
        min: f64,
        /// Largest ratio they give.
        max: f64,
        /// Smallest taper ratio allowed.
        r_min: f64,
        /// Largest taper ratio allowed.
        r_max: f64,
    },
    /// A beam has no first pole or zero below the largest phase searched.
    #[error("no {kind} below phase {phase} (frequency {frequency} rad/s)")]
    NoFirstRoot {
        /// Poles or zeros.
        kind: RootKind,
        /// The largest total wave phase R√ω searched.
        phase: f64,
        /// The frequency at that phase [rad/s].
        frequency: f64,
    },
    /// The taper-ratio search of the normalized-zero design did not converge.
    #[error("taper ratio search did not converge (last R = {last})")]
    RatioSearchFailed {
        /// The last ratio A/B tried.
        last: f64,
    },
    /// The beam's assumed-modes mass matrix is not positive definite.
    #[error("the assumed-modes mass matrix is not positive definite")]
    ModalMassNotPositive,
    /// The assumed-modes model needs a uniform link.
    #[error(
        "the assumed-modes model needs a uniform link (element {index} differs from element 0)"
    )]
    NotUniform {
        /// The first element that differs, 0-based.
        index: usize,
    },
    /// A linear-algebra failure.
    #[error(transparent)]
    Linalg(#[from] crate::linalg::LinalgError),
    /// A value derived from the inputs (an element's EI or μ, the wave-phase coefficient,
    /// the frequency scale, a scaled point element) overflows or underflows f64: the numbers
    /// are too large or too small to compute with.
    #[error(
        "{what} = {} is out of floating-point range; the beam's numbers are too large \
         or too small to compute with (rescale the units or give values nearer 1)",
        crate::table::fmt_exact(*value)
    )]
    OutOfRange {
        /// What was derived, e.g. "element 3: ei" or "the frequency of phase 1e-3".
        what: String,
        /// Its value (inf, 0, NaN, or finite but beyond what the kernel can scale).
        value: f64,
    },
    /// A computed root, range end or mode-shape value is not finite (the search refuses to
    /// report it).
    #[error("the {what} came out non-finite ({value}); the beam's numbers are too extreme")]
    NonFinite {
        /// What came out non-finite, e.g. "pole range".
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A search whose work (`Beam::search_work`) is beyond any limit (2^53 intervals).
    #[error(
        "the {kind} search from {from:e} to {to:e} rad/s would need {work:e} root-search \
         intervals, more than can ever be done; narrow the range"
    )]
    TooMuchWork {
        /// What was searched for.
        kind: RootKind,
        /// Lower end asked (rad/s).
        from: f64,
        /// Upper end asked (rad/s).
        to: f64,
        /// Its work in root-search intervals.
        work: f64,
    },
    /// A request beyond a `[limits]` bound (e.g. more mode-shape points than
    /// `limits.rows`).
    #[error(transparent)]
    OverLimit(#[from] crate::limits::OverLimit),
    /// The search or design was cancelled (Esc in the workbench, Ctrl-C in the CLI).
    #[error("the beam computation was cancelled")]
    Cancelled,
}
