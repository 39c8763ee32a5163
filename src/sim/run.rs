//! Running a simulation (Maizza-Neto 1974, ch. V): a resolved [`SimPlan`] (built from a
//! scenario's `[simulation]` by `scenario::resolve`, defined in [`super::plan`]), the model
//! (nonlinear equations of motion, or the linearization at the operating point) integrated
//! with RK4, Dopri5/Dop853 or (linear only) the matrix exponential, and the output columns
//! of [`super::outputs`].
//!
//! Every run is bounded before it starts ([`Prepared::new`]): its output intervals
//! t_end/dt against `limits.steps` (also the most steps an adaptive integrator may take),
//! and, for a result kept in memory, its rows against `limits.rows`. A run either streams
//! its rows to a sink as they are computed ([`Prepared::stream`], constant memory: one
//! state and one row at a time) or collects them ([`Prepared::collect`], [`run`]); both
//! keep every `every`-th output and the last. The cancel flag is polled at least every 1024
//! steps; progress is reported as a fraction in [0, 1] at least every 1 %.
//! Internal units (SI or nondimensional), time in the scenario's time unit.

use super::SimError;
use super::adaptive::{self, Tolerances};
use super::control::Control;
use super::eom::Eom;
use super::inputs::Input;
use super::linear;
use super::outputs::{self, Column, SimResult};
use super::plan::{Grid, Integrator, Model, SimPlan};
use super::prescribed::{Constraint, ConstraintWork};
use super::rk4::{self, Rk4Work};
use super::trajectory::{Emit, SimStats, report};
use crate::analysis::ArmAnalysis;
use crate::design::ControllerSpec;
use crate::limits::{Limit, Limits};
use crate::model::arm::ArmParams;
use std::sync::atomic::{AtomicBool, Ordering};

/// Receives each kept output row (the values of [`Prepared::columns`], in order); an
/// error stops the run and is returned by it ([`SimError::Closed`] for a reader that went
/// away).
pub type RowSink<'a> = dyn FnMut(&[f64]) -> Result<(), SimError> + 'a;

/// Simulate an arm: build its model and controller, run the plan (default limits).
pub fn simulate(
    params: &ArmParams,
    control: &ControllerSpec,
    plan: &SimPlan,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<SimResult, SimError> {
    simulate_within(params, control, plan, &Limits::default(), progress, cancel)
}

/// [`simulate`] within the scenario's limits (`Resolved.limits`).
pub fn simulate_within(
    params: &ArmParams,
    control: &ControllerSpec,
    plan: &SimPlan,
    limits: &Limits,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<SimResult, SimError> {
    let analysis = ArmAnalysis::new(params, control)?;
    run_within(&analysis, plan, limits, 1, progress, cancel)
}

/// Run a resolved plan on an analysed arm (model, linearization, gains), every output kept
/// in memory, within the default limits.
pub fn run(
    analysis: &ArmAnalysis,
    plan: &SimPlan,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<SimResult, SimError> {
    run_within(analysis, plan, &Limits::default(), 1, progress, cancel)
}

/// Run a resolved plan into memory within `limits`, keeping every `every`-th output row
/// and the last (refused before anything is allocated when they are more than
/// `limits.rows`).
pub fn run_within(
    analysis: &ArmAnalysis,
    plan: &SimPlan,
    limits: &Limits,
    every: u64,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<SimResult, SimError> {
    Prepared::new(analysis, plan, limits)?.collect(every, limits, progress, cancel)
}

/// A run checked and set up, not yet started: the model, the torque law, the initial
/// state, the output grid and columns.
pub struct Prepared<'a> {
    analysis: &'a ArmAnalysis,
    plan: SimPlan,
    grid: Grid,
    max_steps: u64,
    eom: Eom,
    control: Control,
    /// The constraints of a prescribed input (nonlinear model only).
    constraint: Option<Constraint>,
    start: Vec<f64>,
    columns: Vec<Column>,
}

impl<'a> Prepared<'a> {
    /// Check the plan against the arm and `limits` (output intervals against
    /// `limits.steps`, RK4's step against the closed-loop poles, the initial state's size)
    /// and set the run up.
    pub fn new(
        analysis: &'a ArmAnalysis,
        plan: &SimPlan,
        limits: &Limits,
    ) -> Result<Prepared<'a>, SimError> {
        if !plan.integrator.supports(plan.model) {
            return Err(SimError::ExactNeedsLinear);
        }
        let prescribed = match &plan.input {
            Input::Prescribed(_) if plan.model == Model::Linear => {
                return Err(SimError::PrescribedNeedsNonlinear);
            }
            Input::Prescribed(p) => Some(Constraint::new(*p)),
            _ => None,
        };
        let grid = plan.grid(limits)?;
        let eom = Eom::new(analysis.arm.clone());
        let dof = eom.dof();
        let mut op = vec![0.0; dof];
        op[0] = analysis.params.theta1;
        op[1] = analysis.params.theta2;
        let mut control = Control {
            gains: analysis.gains.clone(),
            op: op.clone(),
            parabola: None,
            step: [0.0; 2],
            limit: plan.torque_limit,
            gravity_feedforward: plan.gravity_feedforward,
        };
        // Absolute initial state.
        let mut x0: Vec<f64> = op
            .iter()
            .copied()
            .chain(std::iter::repeat_n(0.0, dof))
            .collect();
        match &plan.input {
            Input::None => {}
            Input::Impulse { joint, magnitude } => {
                let m = match plan.model {
                    Model::Nonlinear => eom.mass_matrix(&x0[..dof]),
                    Model::Linear => analysis.linear.mass.clone(),
                };
                let mut tau = [0.0; 2];
                tau[joint.index()] = *magnitude;
                let dv = m
                    .cholesky()
                    .ok_or(SimError::SingularMass { t: 0.0 })?
                    .solve(&eom.generalized_forces(tau));
                for i in 0..dof {
                    x0[dof + i] += dv[i];
                }
            }
            Input::Step { joint, torque } => control.step[joint.index()] = *torque,
            Input::DoubleParabola(p) => {
                control.parabola = Some(*p);
                x0[1] = p.start;
            }
            Input::Initial(x) => {
                if x.len() != 2 * dof {
                    return Err(SimError::StateSize {
                        expected: 2 * dof,
                        got: x.len(),
                    });
                }
                x0.clone_from(x);
            }
            Input::Prescribed(p) => x0 = Constraint::new(*p).initial_state(&eom),
        }
        if plan.integrator == Integrator::Rk4 {
            // A prescribed run has no feedback: the open-loop (free-joint) poles bound its
            // fastest modes.
            let poles = match (&prescribed, analysis.closed.as_deref()) {
                (None, Some(closed)) => closed,
                _ => &analysis.open,
            };
            rk4::check_stability(plan.dt, poles)?;
        }
        // Nonlinear on absolute states, linear on deviations.
        let start: Vec<f64> = match plan.model {
            Model::Nonlinear => x0,
            Model::Linear => x0
                .iter()
                .enumerate()
                .map(|(i, v)| if i < dof { v - op[i] } else { *v })
                .collect(),
        };
        let columns = outputs::columns(analysis, plan, dof);
        Ok(Prepared {
            analysis,
            plan: plan.clone(),
            grid,
            max_steps: limits.get(Limit::Steps),
            eom,
            control,
            constraint: prescribed,
            start,
            columns,
        })
    }

    /// The output columns (`t` first), as in the CSV header.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// The output grid (n intervals of dt up to t_end).
    pub fn grid(&self) -> Grid {
        self.grid
    }

    /// Short description of model and integrator ("nonlinear, rk4 dt = …").
    pub fn label(&self) -> String {
        outputs::label(&self.plan)
    }

    /// Run, handing every `every`-th output row (from t = 0) and the last to `sink` as it
    /// is computed; nothing is kept, so memory does not grow with the run's length. Rows
    /// not kept are not computed (only the state is integrated).
    pub fn stream(
        &self,
        every: u64,
        sink: &mut RowSink<'_>,
        progress: &mut dyn FnMut(f64),
        cancel: &AtomicBool,
    ) -> Result<SimStats, SimError> {
        let mut keep = Decimate {
            prepared: self,
            every: every.max(1),
            countdown: 1,
            k: 0,
            pending: None,
            held: vec![0.0; self.start.len()],
            x: Vec::with_capacity(self.start.len()),
            row: Vec::with_capacity(self.columns.len()),
            cwork: self.constraint.as_ref().map(|c| c.work(&self.eom)),
            sink,
        };
        let stats = self.integrate(&mut |t, s| keep.offer(t, s), progress, cancel)?;
        keep.finish()?;
        Ok(stats)
    }

    /// Run into memory, keeping every `every`-th output row and the last; refused before
    /// the run when they are more than `limits.rows`.
    pub fn collect(
        &self,
        every: u64,
        limits: &Limits,
        progress: &mut dyn FnMut(f64),
        cancel: &AtomicBool,
    ) -> Result<SimResult, SimError> {
        let kept = limits.allow(Limit::Rows, self.plan.kept_rows(every))?;
        let mut rows: Vec<Vec<f64>> =
            Vec::with_capacity(usize::try_from(kept).unwrap_or(0).min(1 << 16));
        let stats = self.stream(
            every,
            &mut |r| {
                rows.push(r.to_vec());
                Ok(())
            },
            progress,
            cancel,
        )?;
        Ok(SimResult {
            columns: self.columns.clone(),
            rows,
            stats,
            label: self.label(),
        })
    }

    /// Integrate from the initial state, every output state to `emit`.
    fn integrate(
        &self,
        emit: &mut Emit<'_>,
        progress: &mut dyn FnMut(f64),
        cancel: &AtomicBool,
    ) -> Result<SimStats, SimError> {
        let eom = &self.eom;
        let arm = &eom.arm;
        let dof = eom.dof();
        let control = &self.control;
        let lin = &self.analysis.linear;
        let ns = 2 * dof;
        let plan = &self.plan;
        let work = std::cell::RefCell::new(eom.work());
        let cwork = std::cell::RefCell::new(self.constraint.as_ref().map(|c| c.work(eom)));
        let rhs_nl = |t: f64, x: &[f64], dx: &mut [f64]| -> Result<(), SimError> {
            if let (Some(c), Some(w)) = (&self.constraint, cwork.borrow_mut().as_mut()) {
                let (pos, vel) = x.split_at(dof);
                let (dpos, dvel) = dx.split_at_mut(dof);
                dpos.copy_from_slice(vel);
                return c.accelerations_into(eom, w, t, pos, vel, dvel).map(|_| ());
            }
            let tau = control.torque(arm, t, x);
            let (pos, vel) = x.split_at(dof);
            let (dpos, dvel) = dx.split_at_mut(dof);
            dpos.copy_from_slice(vel);
            if eom.accelerations_into(&mut work.borrow_mut(), pos, vel, tau, dvel) {
                Ok(())
            } else {
                Err(SimError::SingularMass { t })
            }
        };
        let rhs_lin = |t: f64, x: &[f64], dx: &mut [f64]| -> Result<(), SimError> {
            let tau = control.torque_dev(arm, t, x);
            for (i, d) in dx.iter_mut().enumerate().take(ns) {
                let mut v = lin.b[(i, 0)] * tau[0] + lin.b[(i, 1)] * tau[1];
                for (j, xj) in x.iter().enumerate() {
                    v += lin.a[(i, j)] * xj;
                }
                *d = v;
            }
            Ok(())
        };
        let rhs: &adaptive::Rhs = match plan.model {
            Model::Nonlinear => &rhs_nl,
            Model::Linear => &rhs_lin,
        };
        let tol = Tolerances {
            rtol: plan.rtol,
            atol: plan.atol,
            max_steps: self.max_steps,
        };
        let x0 = &self.start;
        match plan.integrator {
            Integrator::Rk4 => fixed_rk4(rhs, x0, &self.grid, emit, progress, cancel),
            Integrator::Dopri5 => adaptive::integrate_dopri5(
                rhs, x0, plan.t_end, plan.dt, tol, emit, progress, cancel,
            ),
            Integrator::Dop853 => {
                adaptive::integrate_dop853(rhs, x0, &self.grid, tol, emit, progress, cancel)
            }
            Integrator::Exact => {
                linear::simulate_exact(lin, control, x0, &self.grid, emit, progress, cancel)
            }
        }
    }
}

/// Keeps every `every`-th output (from the first) and the last: near the end of the grid
/// (fewer than `every` outputs to go) each state not kept is held (one copy) until the
/// next one, so the last output is kept whichever it is.
struct Decimate<'p, 's, 'r, 'a> {
    prepared: &'p Prepared<'a>,
    every: u64,
    countdown: u64,
    /// Index of the next output.
    k: u64,
    pending: Option<f64>,
    held: Vec<f64>,
    x: Vec<f64>,
    row: Vec<f64>,
    /// The constrained solve's buffers of a prescribed run (its torques are the row's).
    cwork: Option<ConstraintWork>,
    sink: &'s mut RowSink<'r>,
}

impl Decimate<'_, '_, '_, '_> {
    fn offer(&mut self, t: f64, s: &[f64]) -> Result<(), SimError> {
        let k = self.k;
        self.k = k.saturating_add(1);
        self.countdown -= 1;
        if self.countdown == 0 {
            self.countdown = self.every;
            self.pending = None;
            self.emit(t, s)
        } else {
            if k.saturating_add(self.every) > self.prepared.grid.n {
                self.held.copy_from_slice(s);
                self.pending = Some(t);
            }
            Ok(())
        }
    }

    fn emit(&mut self, t: f64, s: &[f64]) -> Result<(), SimError> {
        let p = self.prepared;
        let tau = match (&p.constraint, self.cwork.as_mut()) {
            (Some(c), Some(w)) => Some(c.torques(&p.eom, w, t, s)?),
            _ => None,
        };
        outputs::row_into(
            &p.eom,
            p.analysis,
            &p.plan,
            &p.control,
            tau,
            &p.columns,
            t,
            s,
            &mut self.x,
            &mut self.row,
        )?;
        (self.sink)(&self.row)
    }

    fn finish(&mut self) -> Result<(), SimError> {
        if let Some(t) = self.pending.take() {
            let held = std::mem::take(&mut self.held);
            let r = self.emit(t, &held);
            self.held = held;
            r?;
        }
        Ok(())
    }
}

/// The RK4 loop: one step per output interval (the last one shorter when t_end is not a
/// whole multiple of dt).
fn fixed_rk4(
    f: &adaptive::Rhs,
    x0: &[f64],
    grid: &Grid,
    emit: &mut Emit<'_>,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<SimStats, SimError> {
    let n = grid.n;
    let mut work = Rk4Work::new(x0.len());
    let mut x = x0.to_vec();
    emit(0.0, &x)?;
    let mut last = 0.0;
    let mut g = |t: f64, x: &[f64], dx: &mut [f64]| f(t, x, dx);
    let poll = grid.poll_interval();
    let mut next_poll = 0;
    for k in 0..n {
        let t = grid.time(k);
        if k >= next_poll {
            next_poll = k.saturating_add(poll);
            if cancel.load(Ordering::Relaxed) {
                return Err(SimError::Cancelled { t });
            }
            report(progress, &mut last, k as f64 / n as f64);
        }
        rk4::rk4_step(&mut g, t, grid.step(k), &mut x, &mut work)?;
        let t1 = grid.time(k + 1);
        if x.iter().any(|v| !v.is_finite()) {
            return Err(SimError::Diverged { t: t1 });
        }
        emit(t1, &x)?;
    }
    report(progress, &mut last, 1.0);
    Ok(SimStats {
        rhs_evals: n.saturating_mul(4),
        steps: n,
        rejected: 0,
    })
}
