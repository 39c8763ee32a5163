//! Allocation-free Dormand-Prince 5(4) integrator with Hairer's 4th-order dense output, for
//! x' = f(t, x) with output at every multiple of `dt_out`. Follows the DOPRI5 Fortran code
//! (Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., §II.4-II.6;
//! `dopri5.f`): FSAL tableau, error norm sqrt(mean((err_i / sk_i)²)) with
//! sk_i = atol + rtol·max(|y0_i|, |y1_i|), step-size control with a safety factor, bounds on the
//! step ratio and Lund (PI) stabilization, `hinit` for the first step and `contd5` for dense
//! output, and DOPRI5's stiffness detection (h·λ estimated from the last two stages every
//! [`Dopri5Options::stiffness_interval`] steps, HNW I §IV.2). The coefficients are those of
//! DOPRI5, as also listed in ode_solvers 0.6.2 (`src/butcher_tableau.rs`, Apache-2.0).
//! The step budget is guarded early: when the steps still needed at the current step size
//! exceed what is left of `max_steps` for [`Dopri5Options::budget_window`] accepted steps in
//! a row, the run stops at once (saying whether the problem looked stiff) instead of
//! spending the whole budget first. Forward in time only.
//!
//! All buffers live in a [`Dopri5Work`] allocated once; [`integrate`] does not allocate.
//! Time and state in the caller's units.

use thiserror::Error;

// Dormand-Prince 5(4) nodes and coefficients (HNW I, Table II.5.2; dopri5.f `CDOPRI`).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// Row 7 is the 5th-order solution b (FSAL): k7 = f(t + h, y1).
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients e = b - b̂ (5th minus 4th order).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (dopri5.f `D1..D7`, HNW I §II.6).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Settings of [`integrate`]: tolerances and step-size control (DOPRI5's names in brackets).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Options {
    /// Relative tolerance [RTOL].
    pub rtol: f64,
    /// Absolute tolerance [ATOL], in the state's units.
    pub atol: f64,
    /// Initial step; 0 = Hairer's `hinit` heuristic [H].
    pub h0: f64,
    /// Largest step; 0 = t_end − t0 [HMAX].
    pub h_max: f64,
    /// Largest number of attempted steps (accepted + rejected) [NMAX].
    pub max_steps: u64,
    /// Safety factor of the step-size prediction [SAFE], 0.9.
    pub safety: f64,
    /// Lund stabilization exponent [BETA], 0.04.
    pub beta: f64,
    /// Smallest ratio new step / old step [FAC1], 0.2.
    pub fac_min: f64,
    /// Largest ratio new step / old step [FAC2], 10.
    pub fac_max: f64,
    /// Test for stiffness every this many accepted steps (and at every step while the
    /// test fires) [NSTIFF], 1000; 0: never.
    pub stiffness_interval: u64,
    /// When the stiffness test fires and t_end is still more than this many steps away at
    /// the current step size, stop with [`Dopri5Failure::Stiff`] (a stiff problem that is
    /// nearly done is finished); 0: never stop for stiffness (it is only reported in
    /// [`Dopri5Stats::stiff_at`]).
    pub stiff_patience: u64,
    /// Stop with [`Dopri5Failure::OutOfBudget`] after this many accepted steps in a row
    /// whose step size would need more than the steps left of `max_steps` to reach t_end;
    /// 0: never (the run then goes on until `max_steps`).
    pub budget_window: u64,
}

impl Default for Dopri5Options {
    /// DOPRI5's defaults (safety 0.9, beta 0.04, 0.2 ≤ h_new/h ≤ 10), rtol = 1e-6, atol = 1e-9.
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            h0: 0.0,
            h_max: 0.0,
            max_steps: 1_000_000,
            safety: 0.9,
            beta: 0.04,
            fac_min: 0.2,
            fac_max: 10.0,
            stiffness_interval: 1000,
            stiff_patience: 0,
            budget_window: 0,
        }
    }
}

/// Work space of [`integrate`] for a state of n components: stages, trial states, dense
/// output coefficients. Allocated once by [`Dopri5Work::new`], reused by every call.
#[derive(Debug, Clone)]
pub struct Dopri5Work {
    y: Vec<f64>,
    y1: Vec<f64>,
    ysti: Vec<f64>,
    yout: Vec<f64>,
    k: [Vec<f64>; 7],
    rcont: [Vec<f64>; 5],
}

impl Dopri5Work {
    /// Work space for a state of `n` components.
    pub fn new(n: usize) -> Self {
        let v = || vec![0.0; n];
        Self {
            y: v(),
            y1: v(),
            ysti: v(),
            yout: v(),
            k: std::array::from_fn(|_| v()),
            rcont: std::array::from_fn(|_| v()),
        }
    }

    /// Number of state components the work space is sized for.
    pub fn len(&self) -> usize {
        self.y.len()
    }

    /// Whether the work space is for an empty state.
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }

    /// State at the last accepted step of the last [`integrate`] call (x(t_end) on success).
    pub fn state(&self) -> &[f64] {
        &self.y
    }
}

/// Counters of an [`integrate`] call.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Dopri5Stats {
    /// Evaluations of f (including the one of `hinit`).
    pub rhs_evals: u64,
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps, all of them (DOPRI5's NREJCT skips those before the first accepted one).
    pub rejected: u64,
    /// Step proposed after the last accepted step (to continue a run with `h0`).
    pub h_next: f64,
    /// Time at which the stiffness test last fired 15 times in a row (DOPRI5's "the
    /// problem seems to become stiff"), if it did.
    pub stiff_at: Option<f64>,
}

/// Why [`integrate`] did not reach t_end.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Dopri5Error<E> {
    /// The right-hand side returned an error; integration stopped there.
    #[error("{0}")]
    Rhs(E),
    /// The step callback returned false after the accepted step ending at t.
    #[error("dopri5: stopped by the step callback at t = {t}")]
    Stopped {
        /// Time of the last accepted step.
        t: f64,
    },
    /// The integrator itself gave up or refused its arguments.
    #[error(transparent)]
    Failed(#[from] Dopri5Failure),
}

/// The integrator's own failures (neither the right-hand side's nor the callback's).
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum Dopri5Failure {
    /// The step became smaller than the time's rounding (0.1·|h| ≤ ε·|t|) at t.
    #[error("dopri5: step size too small at t = {t}")]
    StepTooSmall {
        /// Time reached.
        t: f64,
    },
    /// More than `max_steps` steps were attempted; t is the time reached.
    #[error("dopri5: more than the allowed number of steps at t = {t}")]
    MaxSteps {
        /// Time reached.
        t: f64,
    },
    /// The stiffness test fired (h·λ at the stability bound for 15 tests in a row) with
    /// more than `stiff_patience` steps still to go at the step size h.
    #[error(
        "dopri5: the problem seems to become stiff at t = {t} (step {h:e}, about {needed:e} \
         steps still to go)"
    )]
    Stiff {
        /// Time reached.
        t: f64,
        /// The step size.
        h: f64,
        /// (t_end − t) / h.
        needed: f64,
    },
    /// For `budget_window` accepted steps in a row the step size h would have needed more
    /// steps to reach t_end than are left of `max_steps`.
    #[error(
        "dopri5: at t = {t} the step size is {h:e}; reaching t_end needs about {needed:e} \
         more steps than the {left} left of the allowed number{}",
        if *stiff { " (the problem seems to be stiff)" } else { "" }
    )]
    OutOfBudget {
        /// Time reached.
        t: f64,
        /// The current step size.
        h: f64,
        /// (t_end − t) / h.
        needed: f64,
        /// Steps left of `max_steps`.
        left: u64,
        /// Whether the stiffness test had fired (h·λ at the stability bound).
        stiff: bool,
    },
    /// The arguments cannot be used (dimension mismatch, t_end < t0, dt_out ≤ 0, tolerances).
    #[error("dopri5: {reason}")]
    BadInput {
        /// Which rule the arguments break.
        reason: &'static str,
    },
}

/// Right-hand side f(t, x, dx/dt): writes x' into the third argument.
pub type Rhs<'a, E> = dyn FnMut(f64, &[f64], &mut [f64]) -> Result<(), E> + 'a;

/// Integrates x' = f(t, x) from (t0, x0) to t_end. Calls `out(t, x)` at t0, at every
/// t0 + k·dt_out inside (t0, t_end) (by dense output; a point within 1e-9·dt_out of t_end is
/// merged into it) and at exactly t_end (the last step point). After each accepted step, and
/// before that step's outputs, calls `step(t, x)`; false stops with [`Dopri5Error::Stopped`].
/// `work` must have `x0.len()` components; on return it holds the last accepted state.
#[allow(
    clippy::too_many_arguments,
    reason = "the integrator's problem, settings and callbacks"
)]
pub fn integrate<E>(
    f: &mut Rhs<'_, E>,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    dt_out: f64,
    opts: &Dopri5Options,
    work: &mut Dopri5Work,
    out: &mut dyn FnMut(f64, &[f64]),
    step: &mut dyn FnMut(f64, &[f64]) -> bool,
) -> Result<Dopri5Stats, Dopri5Error<E>> {
    check_input(t0, x0, t_end, dt_out, opts, work)?;
    let mut stats = Dopri5Stats::default();
    work.y.copy_from_slice(x0);
    out(t0, &work.y);
    if t_end == t0 {
        return Ok(stats);
    }
    let span = t_end - t0;
    let h_max = if opts.h_max > 0.0 {
        opts.h_max.min(span)
    } else {
        span
    };
    f(t0, &work.y, &mut work.k[0]).map_err(Dopri5Error::Rhs)?;
    stats.rhs_evals += 1;
    let mut h = if opts.h0 > 0.0 {
        opts.h0.min(h_max)
    } else {
        stats.rhs_evals += 1;
        hinit(f, t0, opts, h_max, work).map_err(Dopri5Error::Rhs)?
    };
    let expo1 = 0.2 - opts.beta * 0.75;
    let (facc1, facc2) = (1.0 / opts.fac_min, 1.0 / opts.fac_max);
    let out_eps = 1e-9 * dt_out;
    let mut facold: f64 = 1e-4;
    let mut reject = false;
    let mut n_step: u64 = 0;
    let mut k_out: u64 = 1;
    let mut t = t0;
    let mut stiff = Stiffness::default();
    let mut over_budget: u64 = 0;
    loop {
        if n_step >= opts.max_steps {
            return Err(Dopri5Failure::MaxSteps { t }.into());
        }
        if 0.1 * h.abs() <= t.abs() * f64::EPSILON {
            return Err(Dopri5Failure::StepTooSmall { t }.into());
        }
        let mut t_new = t + h;
        let last = t + 1.01 * h - t_end > 0.0;
        if last {
            h = t_end - t;
            t_new = t_end;
        }
        n_step += 1;
        let err = stages(f, t, h, t_new, opts, work).map_err(Dopri5Error::Rhs)?;
        stats.rhs_evals += 6;
        // New step from the error (dopri5.f, "computation of hnew"), Lund-stabilized.
        let fac11 = err.powf(expo1);
        let fac = (fac11 / facold.powf(opts.beta) / opts.safety)
            .min(facc1)
            .max(facc2);
        let mut h_new = h / fac;
        if err > 1.0 {
            h_new = h / facc1.min(fac11 / opts.safety);
            reject = true;
            stats.rejected += 1;
            h = h_new;
            continue;
        }
        facold = err.max(1e-4);
        stats.accepted += 1;
        if opts.stiffness_interval > 0
            && (stats.accepted % opts.stiffness_interval == 0 || stiff.flagged > 0)
            && stiff.test(h, work)
        {
            stats.stiff_at = Some(t_new);
            let needed = (t_end - t_new) / h;
            if opts.stiff_patience > 0 && needed > opts.stiff_patience as f64 {
                return Err(Dopri5Failure::Stiff {
                    t: t_new,
                    h,
                    needed,
                }
                .into());
            }
        }
        let t_next_out = t0 + k_out as f64 * dt_out;
        let needs_dense = t_next_out < t_end - out_eps && t_next_out <= t_new;
        if needs_dense {
            prepare_dense(h, work);
        }
        std::mem::swap(&mut work.y, &mut work.y1);
        work.k.swap(0, 6);
        let t_old = t;
        t = t_new;
        if !step(t, &work.y) {
            return Err(Dopri5Error::Stopped { t });
        }
        if needs_dense {
            loop {
                let tk = t0 + k_out as f64 * dt_out;
                if tk >= t_end - out_eps || tk > t {
                    break;
                }
                contd5((tk - t_old) / h, &work.rcont, &mut work.yout);
                out(tk, &work.yout);
                k_out += 1;
            }
        }
        if last {
            out(t_end, &work.y);
            stats.h_next = h_new;
            return Ok(stats);
        }
        if h_new.abs() > h_max {
            h_new = h_max;
        }
        if reject {
            h_new = h_new.min(h);
        }
        reject = false;
        stats.h_next = h_new;
        h = h_new;
        if opts.budget_window > 0 {
            let needed = (t_end - t) / h;
            let left = opts.max_steps.saturating_sub(n_step);
            if needed > left as f64 {
                over_budget += 1;
                if over_budget >= opts.budget_window {
                    return Err(Dopri5Failure::OutOfBudget {
                        t,
                        h,
                        needed,
                        left,
                        stiff: stats.stiff_at.is_some(),
                    }
                    .into());
                }
            } else {
                over_budget = 0;
            }
        }
    }
}

/// DOPRI5's stiffness test state: counts of consecutive firing and quiet tests.
#[derive(Debug, Default)]
struct Stiffness {
    flagged: u32,
    quiet: u32,
}

impl Stiffness {
    /// One test after an accepted step of size h (before y/y1 and k1/k7 are swapped):
    /// h·λ ≈ h·‖k7 − k6‖ / ‖y1 − ysti‖ above 3.25 fires; 15 firings in a row say stiff
    /// (returned true), 6 quiet tests in a row reset the count (dopri5.f, "stiffness
    /// detection").
    fn test(&mut self, h: f64, w: &Dopri5Work) -> bool {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..w.y.len() {
            num += (w.k[6][i] - w.k[5][i]).powi(2);
            den += (w.y1[i] - w.ysti[i]).powi(2);
        }
        let hlamb = if den > 0.0 {
            h * (num / den).sqrt()
        } else {
            0.0
        };
        if hlamb > 3.25 {
            self.quiet = 0;
            self.flagged += 1;
            if self.flagged >= 15 {
                self.flagged = 0;
                return true;
            }
        } else {
            self.quiet += 1;
            if self.quiet >= 6 {
                self.flagged = 0;
            }
        }
        false
    }
}

fn check_input<E>(
    t0: f64,
    x0: &[f64],
    t_end: f64,
    dt_out: f64,
    opts: &Dopri5Options,
    work: &Dopri5Work,
) -> Result<(), Dopri5Error<E>> {
    let bad = |reason| Err(Dopri5Failure::BadInput { reason }.into());
    if x0.len() != work.len() {
        return bad("the work space has another number of components than x0");
    }
    if !(t0.is_finite() && t_end.is_finite()) || t_end < t0 {
        return bad("t0 and t_end must be finite with t_end >= t0");
    }
    if !(dt_out > 0.0 && dt_out.is_finite()) {
        return bad("dt_out must be positive and finite");
    }
    if !(opts.rtol >= 0.0 && opts.atol >= 0.0 && opts.rtol + opts.atol > 0.0) {
        return bad("rtol and atol must be >= 0, not both 0");
    }
    if !(opts.safety > 0.0 && opts.safety < 1.0 && opts.fac_min > 0.0 && opts.fac_max > 1.0) {
        return bad("need 0 < safety < 1, fac_min > 0 and fac_max > 1");
    }
    Ok(())
}

/// Initial step (dopri5.f `HINIT`, order 5): h such that h⁵·max(‖f0‖, ‖f'‖) = 0.01, from an
/// explicit Euler step of size 0.01·‖y0‖/‖f0‖. Needs k[0] = f(t0, y0); uses y1 and k[1].
fn hinit<E>(
    f: &mut Rhs<'_, E>,
    t0: f64,
    opts: &Dopri5Options,
    h_max: f64,
    w: &mut Dopri5Work,
) -> Result<f64, E> {
    let (y, f0) = (&w.y, &w.k[0]);
    let sk = |yi: f64| opts.atol + opts.rtol * yi.abs();
    let (mut dnf, mut dny) = (0.0, 0.0);
    for (&yi, &fi) in y.iter().zip(f0) {
        dnf += (fi / sk(yi)).powi(2);
        dny += (yi / sk(yi)).powi(2);
    }
    let h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    let h = h.min(h_max);
    for ((y1, &yi), &fi) in w.y1.iter_mut().zip(y).zip(f0) {
        *y1 = yi + h * fi;
    }
    let [k1, k2, ..] = &mut w.k;
    f(t0 + h, &w.y1, k2)?;
    let mut der2 = 0.0;
    for ((&yi, &f0i), &f1i) in w.y.iter().zip(k1.iter()).zip(k2.iter()) {
        der2 += ((f1i - f0i) / sk(yi)).powi(2);
    }
    let der12 = (der2.sqrt() / h).abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(0.2)
    };
    Ok((100.0 * h).min(h1).min(h_max))
}

/// The six new stages of one step of size h from (t, y) with k[0] = f(t, y): y1 = the 5th-order
/// solution at t_new (= t + h), k[6] = f(t_new, y1); returns the scaled error norm.
#[allow(
    clippy::needless_range_loop,
    reason = "one index over many parallel stage vectors"
)]
fn stages<E>(
    f: &mut Rhs<'_, E>,
    t: f64,
    h: f64,
    t_new: f64,
    opts: &Dopri5Options,
    w: &mut Dopri5Work,
) -> Result<f64, E> {
    let n = w.y.len();
    let (y, y1, ysti) = (&w.y, &mut w.y1, &mut w.ysti);
    let [k1, k2, k3, k4, k5, k6, k7] = &mut w.k;
    for i in 0..n {
        y1[i] = y[i] + h * A21 * k1[i];
    }
    f(t + C2 * h, y1, k2)?;
    for i in 0..n {
        y1[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
    }
    f(t + C3 * h, y1, k3)?;
    for i in 0..n {
        y1[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
    }
    f(t + C4 * h, y1, k4)?;
    for i in 0..n {
        y1[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
    }
    f(t + C5 * h, y1, k5)?;
    for i in 0..n {
        ysti[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
    }
    f(t_new, ysti, k6)?;
    for i in 0..n {
        y1[i] = y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
    }
    f(t_new, y1, k7)?;
    let mut err = 0.0;
    for i in 0..n {
        let e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        let sk = opts.atol + opts.rtol * y[i].abs().max(y1[i].abs());
        err += (e / sk).powi(2);
    }
    Ok((err / n.max(1) as f64).sqrt())
}

/// Dense output coefficients of the accepted step (dopri5.f, `CONT`), before y/y1 and k1/k7
/// are swapped: y is the state at the step's start, y1 at its end.
#[allow(
    clippy::needless_range_loop,
    reason = "one index over many parallel stage vectors"
)]
fn prepare_dense(h: f64, w: &mut Dopri5Work) {
    let [k1, _, k3, k4, k5, k6, k7] = &w.k;
    let [r0, r1, r2, r3, r4] = &mut w.rcont;
    for i in 0..w.y.len() {
        let ydiff = w.y1[i] - w.y[i];
        let bspl = h * k1[i] - ydiff;
        r0[i] = w.y[i];
        r1[i] = ydiff;
        r2[i] = bspl;
        r3[i] = -h * k7[i] + ydiff - bspl;
        r4[i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
    }
}

/// Hairer's `CONTD5`: the state at t_old + θ·h of the last accepted step, into `yout`.
fn contd5(theta: f64, rcont: &[Vec<f64>; 5], yout: &mut [f64]) {
    let theta1 = 1.0 - theta;
    let [r0, r1, r2, r3, r4] = rcont;
    for (i, yo) in yout.iter_mut().enumerate() {
        *yo = r0[i] + theta * (r1[i] + theta1 * (r2[i] + theta * (r3[i] + theta1 * r4[i])));
    }
}

#[cfg(test)]
mod tests;
