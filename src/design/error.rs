//! The errors of the design methods and studies: one variant per failure, with the numbers
//! that show what is wrong; every message says what to change where it can.

use super::spec::Method;
use crate::error::ModelError;
use crate::linalg::{C64, LinalgError, fmt_c};
use thiserror::Error;

/// A matrix shape (rows, columns).
pub type Shape = (usize, usize);

/// Failures of a design method or study.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DesignError {
    /// The spectrum has repeated (or defective) eigenvalues: modal methods need distinct ones.
    #[error(
        "repeated or defective eigenvalues {poles}: the Simon-Mitter shift needs distinct poles; \
         start from a controller that separates them (base = \"grg\") or split them first with \
         a small rigid feedback (simon_mitter::split_repeated)"
    )]
    RepeatedPoles {
        /// The coinciding eigenvalues, formatted.
        poles: String,
    },
    /// No eigenvalue of the requested kind near the given value.
    #[error("no {kind} pole to shift near {near}")]
    NoSuchPole {
        /// "complex" or "real".
        kind: &'static str,
        /// The value asked for.
        near: String,
    },
    /// The pair cannot be moved along the chosen input direction.
    #[error("the pole pair {pair} is not controllable along g0 (|p·g0| = {value:.3e})")]
    Uncontrollable {
        /// The pair, formatted.
        pair: String,
        /// The smaller of |p1·g0|, |p2·g0|.
        value: f64,
    },
    /// A gain matrix of the wrong shape for the model.
    #[error(
        "{what} are {}x{}, the model needs {}x{}",
        got.0,
        got.1,
        expected.0,
        expected.1
    )]
    GainShape {
        /// Which gains: "gains", "base gains".
        what: &'static str,
        /// Inputs × states of the model.
        expected: Shape,
        /// The gains' shape.
        got: Shape,
    },
    /// Pole placement on matrices that do not form x' = A x + B u with 1..=n inputs.
    #[error("pole placement sizes: A {a:?}, B {b:?}")]
    PlacementShape {
        /// Shape of A.
        a: Shape,
        /// Shape of B.
        b: Shape,
    },
    /// LQR on matrices of inconsistent sizes.
    #[error("LQR sizes: A {a:?}, B {b:?}, Q {q:?}, R {r:?}; need A n×n, B n×m, Q n×n, R m×m")]
    LqrShape {
        /// Shape of A.
        a: Shape,
        /// Shape of B.
        b: Shape,
        /// Shape of Q.
        q: Shape,
        /// Shape of R.
        r: Shape,
    },
    /// The failure analysis needs a 2-input second-order model and gains to match.
    #[error("failure analysis needs a 2-input second-order model; got A {a:?}, K {k:?}")]
    NotTwoInput {
        /// Shape of A.
        a: Shape,
        /// Shape of K.
        k: Shape,
    },
    /// A weight that must be symmetric is not.
    #[error("{what} must be symmetric")]
    NotSymmetric {
        /// Which matrix, e.g. "LQR weight Q".
        what: &'static str,
    },
    /// A weight that must be positive definite is not.
    #[error("{what} must be positive definite")]
    NotPositiveDefinite {
        /// Which matrix, e.g. "LQR weight R".
        what: &'static str,
    },
    /// A robust target that is not a pair of finite numbers.
    #[error("control.targets[{index}] must be [re, im] (finite numbers), got {got:?}")]
    BadTarget {
        /// 0-based index in `control.targets`.
        index: usize,
        /// The values given.
        got: Vec<f64>,
    },
    /// As many target poles as the model has states are needed.
    #[error(
        "control.targets gives {given} poles (conjugates counted); the model has {states} states"
    )]
    TargetCount {
        /// Poles given, conjugates counted.
        given: usize,
        /// States of the model.
        states: usize,
    },
    /// A complex target without its conjugate in the list.
    #[error("target {} has no conjugate", fmt_c(*target))]
    NoConjugate {
        /// The target.
        target: C64,
    },
    /// nalgebra's SVD returned no singular vectors.
    #[error("SVD of {what} failed")]
    SvdFailed {
        /// The matrix, e.g. "B".
        what: &'static str,
    },
    /// The input matrix B has dependent columns (an input does nothing new).
    #[error("B does not have full column rank")]
    RankDeficientInput,
    /// The targets cannot be assigned with the available inputs.
    #[error("{reason}: targets not assignable")]
    Unassignable {
        /// Why, e.g. "the eigenvector matrix is singular".
        reason: &'static str,
    },
    /// A matrix that must be invertible is singular.
    #[error("{what} is singular")]
    Singular {
        /// Which matrix, e.g. "B's range basis".
        what: &'static str,
    },
    /// A Simon-Mitter shift whose gain increment is complex.
    #[error(
        "the shift of {} and {} gives complex gains (|Im| = {imag:.3e}): shift a conjugate pair \
         or two real poles together",
        fmt_c(poles[0]),
        fmt_c(poles[1])
    )]
    ComplexGains {
        /// The two poles moved.
        poles: [C64; 2],
        /// Largest |Im| of the increment.
        imag: f64,
    },
    /// A gain index outside K.
    #[error("gain {} does not exist", super::gain_name(*input, *state))]
    NoSuchGain {
        /// 0-based input.
        input: usize,
        /// 0-based state.
        state: usize,
    },
    /// A pole index outside the spectrum.
    #[error("pole {} does not exist", index + 1)]
    NoSuchPoleIndex {
        /// 0-based index into the sorted spectrum.
        index: usize,
    },
    /// The bandwidth sweep needs a rigid design (its frequency is what is swept).
    #[error(
        "bandwidth sweeps the rigid design frequency control.omega: it needs method \"grg\" or \
         \"rigid-diagonal\", not \"{}\"",
        method.name()
    )]
    NotRigidDesign {
        /// The scenario's method.
        method: Method,
    },
    /// A sweep range that is empty or not positive.
    #[error(
        "bandwidth sweep needs 0 < from < to and steps >= 2 (got from = {from}, to = {to}, \
         steps = {steps})"
    )]
    BadRange {
        /// First ω (multiple of ω_c).
        from: f64,
        /// Last ω (multiple of ω_c).
        to: f64,
        /// Grid points.
        steps: usize,
    },
    /// No point of the bandwidth sweep is admissible.
    #[error(
        "no design frequency in [{from:.3}, {to:.3}] gives dominant poles with damping >= \
         {threshold}"
    )]
    NoAdmissibleFrequency {
        /// First design ω [rad/s or w_d].
        from: f64,
        /// Last design ω.
        to: f64,
        /// The damping threshold.
        threshold: f64,
    },
    /// The Riccati equation has no stabilizing solution.
    #[error("the Riccati equation has no stabilizing solution: {reason}")]
    NoStabilizingSolution {
        /// What went wrong.
        reason: RiccatiFailure,
    },
    /// A target pole asked for more often than the inputs allow: each copy of a pole needs
    /// its own eigenvector, and with m inputs only m independent ones exist for one value.
    #[error(
        "{} is asked for {count} times, but {inputs} independent input direction(s) can place \
         one pole value at most {inputs} times ({why}): repeat it at most {inputs} times or \
         move the copies apart (e.g. re - 0.1, re - 0.2)",
        fmt_c(*target)
    )]
    RepeatedTarget {
        /// The repeated target.
        target: C64,
        /// How often it is asked for (a conjugate pair counts once).
        count: usize,
        /// The rank of B (robust) or 1 (one Simon-Mitter shift, along one direction g0).
        inputs: usize,
        /// Why that rank, in words.
        why: &'static str,
    },
    /// A complex target given with a negative imaginary part: targets are upper-half-plane
    /// representatives of conjugate pairs.
    #[error(
        "{key} = [{re}, {im}] has im < 0: a complex target [re, im] stands for the pair \
         re ± im j and is given with im > 0; write [{re}, {}]",
        -im
    )]
    TargetBelowAxis {
        /// The scenario key, e.g. `control.targets[2]`.
        key: String,
        /// Real part given.
        re: f64,
        /// Imaginary part given (< 0).
        im: f64,
    },
    /// A Simon-Mitter target on a pole the loop already has and keeps.
    #[error(
        "the shift would put {} onto the pole {} that the loop already has and keeps: a \
         double pole made along one input direction is defective (a Jordan block, moved by \
         every round-off to its square root); choose a target away from it, or shift that \
         pole too",
        fmt_c(*target),
        fmt_c(*pole)
    )]
    TargetOnExistingPole {
        /// The target.
        target: C64,
        /// The pole it meets.
        pole: C64,
    },
    /// A mode no feedback can move (Popov-Belevitch-Hautus: it stays an eigenvalue of
    /// A + B K for every K).
    #[error(
        "the open-loop mode {} is uncontrollable: it stays where it is (to {measure:.1e}, \
         relative) under any feedback, so no gains move it; include it among the targets, \
         or use a method that leaves it (lqr, when it is stable)",
        fmt_c(*pole)
    )]
    UncontrollableMode {
        /// The mode's eigenvalue.
        pole: C64,
        /// Its largest relative distance from the poles of two loops closed by test gains.
        measure: f64,
    },
    /// The designed loop does not achieve what was asked (see `design::verify`).
    #[error(
        "the {} design does not achieve what was asked: {kind} residual {residual:.3e} > \
         tolerance {tolerance:.0e}{worst}; the gains are refused. Ask for targets nearer the \
         open-loop poles (smaller gains) and farther from each other",
        method.name()
    )]
    VerificationFailed {
        /// The design method.
        method: Method,
        /// "poles", "rigid-poles" or "riccati".
        kind: &'static str,
        /// The residual found.
        residual: f64,
        /// The tolerance.
        tolerance: f64,
        /// " (requested …, achieved …)", the worst pair (empty for LQR).
        worst: String,
    },
    /// The designed loop's poles hang on more digits of the gains than can be meant (huge
    /// gains, or nearly dependent eigenvectors).
    #[error(
        "the {} design is too ill-conditioned to mean anything: a relative change of \
         {perturbation:.0e} in every gain moves the poles {amplification:.3e} times as much \
         (relative), more than the {limit:.0e} allowed (design::verify::MAX_AMPLIFICATION; \
         max |K| = {gain:.3e}); ask for targets nearer the open-loop poles and farther from \
         each other",
        method.name()
    )]
    IllConditioned {
        /// The design method.
        method: Method,
        /// Largest |K| entry (internal units).
        gain: f64,
        /// The relative gain change tried.
        perturbation: f64,
        /// Largest relative pole change over the relative gain change.
        amplification: f64,
        /// The largest amplification allowed.
        limit: f64,
    },
    /// A study was stopped through its cancellation flag.
    #[error("cancelled")]
    Cancelled,
    /// A model failure.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A linear-algebra failure.
    #[error(transparent)]
    Linalg(#[from] LinalgError),
}

/// Why the LQR's Riccati equation has no stabilizing solution.
#[derive(Debug, Error, Clone, Copy, PartialEq)]
pub enum RiccatiFailure {
    /// The Hamiltonian's spectrum does not split into n stable and n unstable eigenvalues.
    #[error(
        "the Hamiltonian has {stable} stable eigenvalues of {total} and {on_axis} on the \
         imaginary axis: (A, B) must be stabilizable and (Q, A) detectable"
    )]
    NoSplit {
        /// Eigenvalues with negative real part.
        stable: usize,
        /// 2n.
        total: usize,
        /// Eigenvalues on the imaginary axis (to round-off).
        on_axis: usize,
    },
    /// X1 of the stable subspace [X1; X2] is singular.
    #[error("the stable subspace is not a graph (X1 singular)")]
    NotAGraph,
    /// The gains from the solution do not stabilize the loop.
    #[error("the computed gains leave a closed-loop pole at re = {max_re:.3e}")]
    Unstable {
        /// Largest real part of the closed loop.
        max_re: f64,
    },
}

impl From<RiccatiFailure> for DesignError {
    fn from(reason: RiccatiFailure) -> DesignError {
        DesignError::NoStabilizingSolution { reason }
    }
}
