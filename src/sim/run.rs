//! Running a simulation (Maizza-Neto 1974, ch. V): a resolved [`SimPlan`] (built from a
//! scenario's `[simulation]` by `scenario::resolve`, defined in [`super::plan`]), the model (nonlinear equations of motion, or the linearization at
//! the operating point) integrated with RK4, Dopri5/Dop853 or (linear only) the matrix
//! exponential, and the output columns of [`super::outputs`]. The cancel flag is polled at
//! every step; progress is reported as a fraction in [0, 1] at least every 1 %.
//! Internal units (SI or nondimensional), time in the scenario's time unit.

use super::SimError;
use super::adaptive;
use super::control::Control;
use super::eom::Eom;
use super::inputs::Input;
use super::linear;
use super::outputs::{self, SimResult};
use super::plan::{Integrator, Model, SimPlan};
use super::rk4::{self, Rk4Work};
use super::trajectory::{SimStats, Trajectory, report};
use crate::analysis::ArmAnalysis;
use crate::design::ControllerSpec;
use crate::model::arm::ArmParams;
use std::sync::atomic::{AtomicBool, Ordering};

/// Simulate an arm: build its model and controller, run the plan.
pub fn simulate(
    params: &ArmParams,
    control: &ControllerSpec,
    plan: &SimPlan,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<SimResult, SimError> {
    let analysis = ArmAnalysis::new(params, control)?;
    run(&analysis, plan, progress, cancel)
}

/// Run a resolved plan on an analysed arm (model, linearization, gains).
pub fn run(
    analysis: &ArmAnalysis,
    plan: &SimPlan,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<SimResult, SimError> {
    if !plan.integrator.supports(plan.model) {
        return Err(SimError::ExactNeedsLinear);
    }
    let eom = Eom::new(analysis.arm.clone());
    let arm = &eom.arm;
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
    }
    if plan.integrator == Integrator::Rk4 {
        let poles = analysis.closed.as_deref().unwrap_or(&analysis.open);
        rk4::check_stability(plan.dt, poles)?;
    }
    let lin = &analysis.linear;
    let ns = 2 * dof;
    // Right-hand sides: nonlinear on absolute states, linear on deviations.
    let work = std::cell::RefCell::new(eom.work());
    let rhs_nl = |t: f64, x: &[f64], dx: &mut [f64]| -> Result<(), SimError> {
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
    let start: Vec<f64> = match plan.model {
        Model::Nonlinear => x0.clone(),
        Model::Linear => x0
            .iter()
            .enumerate()
            .map(|(i, v)| if i < dof { v - op[i] } else { *v })
            .collect(),
    };
    let traj = match plan.integrator {
        Integrator::Rk4 => fixed_rk4(rhs, &start, plan.t_end, plan.dt, progress, cancel)?,
        Integrator::Dopri5 => adaptive::integrate_dopri5(
            rhs, &start, plan.t_end, plan.dt, plan.rtol, plan.atol, progress, cancel,
        )?,
        Integrator::Dop853 => adaptive::integrate_dop853(
            rhs, &start, plan.t_end, plan.dt, plan.rtol, plan.atol, progress, cancel,
        )?,
        Integrator::Exact => {
            linear::simulate_exact(lin, &control, &start, plan.t_end, plan.dt, progress, cancel)?
        }
    };
    let mut result = outputs::table(&eom, analysis, plan, &control, &traj);
    result.stats = traj.stats;
    Ok(result)
}

/// The RK4 loop: output at every step.
fn fixed_rk4(
    f: &adaptive::Rhs,
    x0: &[f64],
    t_end: f64,
    dt: f64,
    progress: &mut dyn FnMut(f64),
    cancel: &AtomicBool,
) -> Result<Trajectory, SimError> {
    let steps = (t_end / dt).round().max(1.0) as usize;
    let mut work = Rk4Work::new(x0.len());
    let mut x = x0.to_vec();
    let mut traj = Trajectory::with_capacity(x0.len(), steps + 1);
    traj.push(0.0, &x);
    let mut last = 0.0;
    let mut g = |t: f64, x: &[f64], dx: &mut [f64]| f(t, x, dx);
    for k in 0..steps {
        let t = k as f64 * dt;
        if cancel.load(Ordering::Relaxed) {
            return Err(SimError::Cancelled { t });
        }
        rk4::rk4_step(&mut g, t, dt, &mut x, &mut work)?;
        if x.iter().any(|v| !v.is_finite()) {
            return Err(SimError::Diverged { t: t + dt });
        }
        traj.push((k + 1) as f64 * dt, &x);
        report(progress, &mut last, (k + 1) as f64 / steps as f64);
    }
    traj.stats = SimStats {
        rhs_evals: 4 * steps as u64,
        steps: steps as u64,
        rejected: 0,
    };
    Ok(traj)
}
