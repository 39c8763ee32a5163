//! `[simulation]` resolved into a [`SimPlan`]: times and tolerances positive, the
//! integrator fit for the model, the input complete (joint, duration, a state of 4N + 4
//! values) and converted from file units: angles in degrees, torques and impulses in the
//! file's torque unit, an initial state's modal amplitudes in its length unit.
//! Defaults: model "nonlinear", integrator "rk4", t_end 10, dt 0.001, rtol 1e-8,
//! atol 1e-12, no input (the arm rests at the operating point).

use crate::error::Problem;
use crate::limits::{Limit, Limits};
use crate::model::arm::ArmParams;
use crate::scenario::rules::{
    Check, all_finite, conflict, fail, finite, length, missing, positive,
};
use crate::scenario::types::{InputSpec, SimulationSpec};
use crate::sim::{
    DoubleParabola, Grid, Input, InputKind, Joint, Model, Prescribed, Profile, ProfileKind, SimPlan,
};
use crate::units::{Dim, UnitSystem};

/// Check `[simulation]` against the arm and build the plan. The run's cost is known here:
/// its output intervals t_end/dt (RK4's and the exponential's steps, every integrator's
/// outputs) must be within `limits.steps`, else the plan is refused at the key that is
/// further from its default ([`SimPlan::cost_key`]).
pub fn resolve_sim(
    s: &SimulationSpec,
    arm: &ArmParams,
    units: UnitSystem,
    limits: &Limits,
) -> Check<SimPlan> {
    let t_end = positive("simulation.t_end", s.t_end)?;
    let dt = positive("simulation.dt", s.dt)?;
    if let Err(e) = limits.allow(Limit::Steps, Grid::intervals(t_end, dt)) {
        return fail(SimPlan::cost_key(t_end, dt), Problem::OverLimit(e));
    }
    let rtol = positive("simulation.rtol", s.rtol.unwrap_or(1e-8))?;
    let atol = positive("simulation.atol", s.atol.unwrap_or(1e-12))?;
    let model = s.model.unwrap_or_default();
    let integrator = s.integrator.unwrap_or_default();
    if !integrator.supports(model) {
        return conflict(
            "simulation.integrator",
            "integrator \"exact\" (matrix exponential) needs model = \"linear\"",
        );
    }
    let torque = units.to_internal(Dim::Torque);
    let torque_limit = match &s.torque_limit {
        Some(l) => {
            length("simulation.torque_limit", l, 2, "values (shoulder, elbow)")?;
            let a = positive("simulation.torque_limit[0]", l[0])?;
            let b = positive("simulation.torque_limit[1]", l[1])?;
            if integrator == crate::sim::Integrator::Exact {
                return conflict(
                    "simulation.torque_limit",
                    "the exact (matrix exponential) simulation cannot apply a torque limit; \
                     use integrator = \"rk4\" or \"dopri5\"",
                );
            }
            Some([a * torque, b * torque])
        }
        None => None,
    };
    let input = match &s.input {
        Some(i) => input(i, arm, units)?,
        None => Input::None,
    };
    if let Input::Prescribed(_) = input {
        if model == Model::Linear {
            return conflict(
                "simulation.model",
                "a prescribed input (simulation.input.kind = \"prescribed\") is simulated \
                 with the nonlinear model only: use model = \"nonlinear\"",
            );
        }
        if torque_limit.is_some() {
            return conflict(
                "simulation.torque_limit",
                "a prescribed motion takes whatever joint torques it needs; remove the \
                 torque limit (or use another input kind)",
            );
        }
    }
    Ok(SimPlan {
        model,
        integrator,
        t_end,
        dt,
        rtol,
        atol,
        input,
        torque_limit,
        gravity_feedforward: false,
        units,
    })
}

fn joint(s: &InputSpec, kind: &str) -> Check<Joint> {
    match s.joint {
        Some(j) => Ok(j),
        None => missing(
            "simulation.input.joint",
            format!("{kind} input needs joint = \"shoulder\" or \"elbow\""),
        ),
    }
}

/// `[simulation.input]` in internal units; `arm.dof()` = 2N + 2.
fn input(s: &InputSpec, arm: &ArmParams, units: UnitSystem) -> Check<Input> {
    let torque = units.to_internal(Dim::Torque);
    let magnitude = finite("simulation.input.magnitude", s.magnitude)?;
    if s.kind != InputKind::Prescribed {
        if s.profile.is_some() {
            return conflict(
                "simulation.input.profile",
                "a profile is only for kind = \"prescribed\"",
            );
        }
        if s.rate.is_some() {
            return conflict(
                "simulation.input.rate",
                "a rate is only for kind = \"prescribed\" with profile = \"spin-up\"",
            );
        }
    }
    Ok(match s.kind {
        InputKind::Impulse => Input::Impulse {
            joint: joint(s, "an impulse")?,
            magnitude: magnitude * torque,
        },
        InputKind::Step => Input::Step {
            joint: joint(s, "a step")?,
            torque: magnitude * torque,
        },
        InputKind::DoubleParabola => {
            if s.joint == Some(Joint::Shoulder) {
                return fail(
                    "simulation.input.joint",
                    Problem::Expected {
                        expected: "\"elbow\" (the double parabola drives the elbow)".into(),
                        got: "\"shoulder\"".into(),
                    },
                );
            }
            Input::DoubleParabola(parabola(s, magnitude)?)
        }
        InputKind::Prescribed => Input::Prescribed(prescribed(s, arm, magnitude)?),
        InputKind::Initial => {
            let dof = arm.dof();
            let Some(st) = &s.state else {
                return missing(
                    "simulation.input.state",
                    format!("an initial input needs state = [...] ({} values)", 2 * dof),
                );
            };
            length(
                "simulation.input.state",
                st,
                2 * dof,
                "values (4N + 4: angles, modal amplitudes, then their rates)",
            )?;
            all_finite("simulation.input.state", st)?;
            let len = units.to_internal(Dim::Length);
            Input::Initial(
                st.iter()
                    .enumerate()
                    .map(|(i, v)| if i % dof < 2 { v.to_radians() } else { v * len })
                    .collect(),
            )
        }
    })
}

/// The double parabola of `[simulation.input]` (elbow input or prescribed profile): start
/// (default 0) and final angle `magnitude` [deg] → rad, duration > 0 required.
fn parabola(s: &InputSpec, magnitude: f64) -> Check<DoubleParabola> {
    let duration = match s.duration {
        Some(d) => positive("simulation.input.duration", d)?,
        None => missing(
            "simulation.input.duration",
            "the double parabola needs the time of the manoeuvre",
        )?,
    };
    let start = match s.start {
        Some(a) => finite("simulation.input.start", a)?,
        None => 0.0,
    };
    Ok(DoubleParabola {
        start: start.to_radians(),
        end: magnitude.to_radians(),
        duration,
    })
}

/// A prescribed input: the driven joint (required), its profile (required: spin-up with
/// rate [deg per time unit] and duration > 0, starting from the joint's `arm.theta`; or the
/// double parabola), the other joint held at its `arm.theta`.
fn prescribed(s: &InputSpec, arm: &ArmParams, magnitude: f64) -> Check<Prescribed> {
    let joint = joint(s, "a prescribed")?;
    let Some(kind) = s.profile else {
        return missing(
            "simulation.input.profile",
            "a prescribed input needs profile = \"spin-up\" or \"double-parabola\"",
        );
    };
    let theta = [arm.theta1, arm.theta2];
    let profile = match kind {
        ProfileKind::SpinUp => {
            let rate = match s.rate {
                Some(r) => finite("simulation.input.rate", r)?,
                None => missing(
                    "simulation.input.rate",
                    "the spin-up needs its steady rate (degrees per time unit)",
                )?,
            };
            let duration = match s.duration {
                Some(d) => positive("simulation.input.duration", d)?,
                None => missing(
                    "simulation.input.duration",
                    "the spin-up needs its duration T",
                )?,
            };
            if s.start.is_some() {
                return conflict(
                    "simulation.input.start",
                    "the spin-up starts from the joint's arm.theta1 / arm.theta2; set that",
                );
            }
            Profile::SpinUp {
                start: theta[joint.index()],
                rate: rate.to_radians(),
                duration,
            }
        }
        ProfileKind::DoubleParabola => {
            if s.rate.is_some() {
                return conflict(
                    "simulation.input.rate",
                    "the double parabola takes start, magnitude and duration, not a rate",
                );
            }
            Profile::DoubleParabola(parabola(s, magnitude)?)
        }
    };
    Ok(Prescribed {
        joint,
        profile,
        held: theta[1 - joint.index()],
    })
}
