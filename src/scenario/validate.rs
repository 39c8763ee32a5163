//! Semantic validation of a parsed scenario: ranges, finiteness, consistency. Each failure
//! is (key path, message naming the value and what was expected); key paths use 0-based
//! indices (`arm.links[1].ei` is the elbow link).

use super::types::*;
use crate::units::UnitSystem;

type Check = Result<(), (String, String)>;

fn err(key: impl Into<String>, msg: impl Into<String>) -> Check {
    Err((key.into(), msg.into()))
}

fn finite(key: &str, v: f64) -> Check {
    if v.is_finite() {
        Ok(())
    } else {
        err(key, format!("must be a finite number (got {v})"))
    }
}

fn positive(key: &str, v: f64) -> Check {
    finite(key, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        err(key, format!("must be > 0 (got {v})"))
    }
}

fn non_negative(key: &str, v: f64) -> Check {
    finite(key, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        err(key, format!("must be >= 0 (got {v})"))
    }
}

fn all_finite(key: &str, v: &[f64]) -> Check {
    for (i, x) in v.iter().enumerate() {
        finite(&format!("{key}[{i}]"), *x)?;
    }
    Ok(())
}

impl Scenario {
    /// Check every rule of spec/scenario.md that serde does not.
    pub(super) fn validate(&self) -> Check {
        if self.name.trim().is_empty() {
            return err("name", "must not be empty");
        }
        match (&self.arm, &self.beam) {
            (Some(_), Some(_)) => {
                return err("beam", "a scenario holds an [arm] or a [beam], not both");
            }
            (None, None) => {
                return err(
                    "arm",
                    "missing: a scenario needs an [arm] or a [beam] section",
                );
            }
            _ => {}
        }
        if let Some(arm) = &self.arm {
            if self.units == UnitSystem::Consistent {
                return err(
                    "units",
                    "an arm takes \"si\", \"english\" or \"nondimensional\" (got \"consistent\")",
                );
            }
            validate_arm(arm)?;
        }
        if let Some(beam) = &self.beam {
            if !matches!(self.units, UnitSystem::Si | UnitSystem::Consistent) {
                return err(
                    "units",
                    format!(
                        "a beam takes \"si\" or \"consistent\" (got \"{}\")",
                        self.units.name()
                    ),
                );
            }
            validate_beam(beam)?;
        }
        if let Some(c) = &self.control {
            let states = self.arm.as_ref().map(|a| 4 * a.modes_per_link + 4);
            validate_control(c, states)?;
        }
        if let Some(s) = &self.simulation {
            positive("simulation.t_end", s.t_end)?;
            positive("simulation.dt", s.dt)?;
            if let Some(r) = s.rtol {
                positive("simulation.rtol", r)?;
            }
            if let Some(a) = s.atol {
                positive("simulation.atol", a)?;
            }
            if let Some(l) = &s.torque_limit {
                if l.len() != 2 {
                    return err(
                        "simulation.torque_limit",
                        format!("needs 2 values (got {})", l.len()),
                    );
                }
                for (i, x) in l.iter().enumerate() {
                    positive(&format!("simulation.torque_limit[{i}]"), *x)?;
                }
            }
            if let Some(i) = &s.input {
                finite("simulation.input.magnitude", i.magnitude)?;
                if let Some(st) = &i.state {
                    all_finite("simulation.input.state", st)?;
                }
            }
        }
        Ok(())
    }
}

fn validate_arm(arm: &ArmSpec) -> Check {
    if !(1..=8).contains(&arm.modes_per_link) {
        return err(
            "arm.modes_per_link",
            format!("must be 1..=8 (got {})", arm.modes_per_link),
        );
    }
    non_negative("arm.joint_mass", arm.joint_mass)?;
    non_negative("arm.motor_inertia", arm.motor_inertia)?;
    non_negative("arm.gravity", arm.gravity)?;
    finite("arm.theta1", arm.theta1)?;
    finite("arm.theta2", arm.theta2)?;
    if let Some(d) = &arm.modal_damping {
        for (i, z) in d.iter().enumerate() {
            non_negative(&format!("arm.modal_damping[{i}]"), *z)?;
        }
    }
    if let Some(p) = &arm.payload {
        non_negative("arm.payload.mass", p.mass)?;
        non_negative("arm.payload.inertia", p.inertia)?;
        non_negative("arm.payload.length", p.length)?;
    }
    if arm.links.len() != 2 {
        return err(
            "arm.links",
            format!(
                "exactly two [[arm.links]] are needed, shoulder first (got {})",
                arm.links.len()
            ),
        );
    }
    for (i, l) in arm.links.iter().enumerate() {
        validate_link(&format!("arm.links[{i}]"), l)?;
    }
    Ok(())
}

fn validate_link(key: &str, l: &LinkSpec) -> Check {
    let k = |f: &str| format!("{key}.{f}");
    positive(&k("length"), l.length)?;
    let direct = l.ei.is_some() || l.mass_per_length.is_some();
    let material = l.youngs_modulus.is_some() || l.density.is_some();
    if direct && material {
        return err(
            k(if l.youngs_modulus.is_some() {
                "youngs_modulus"
            } else {
                "density"
            }),
            "give either ei + mass_per_length or youngs_modulus + density + diameters, not both",
        );
    }
    if let Some(o) = l.outer_diameter {
        positive(&k("outer_diameter"), o)?;
    }
    if let Some(i) = l.inner_diameter {
        non_negative(&k("inner_diameter"), i)?;
        match l.outer_diameter {
            None => return err(k("inner_diameter"), "needs outer_diameter too"),
            Some(o) if i >= o => {
                return err(
                    k("inner_diameter"),
                    format!("must be smaller than outer_diameter = {o} (got {i})"),
                );
            }
            _ => {}
        }
    }
    if material || !direct {
        match (l.youngs_modulus, l.density, l.outer_diameter) {
            (Some(e), Some(rho), Some(_)) => {
                positive(&k("youngs_modulus"), e)?;
                positive(&k("density"), rho)?;
            }
            (None, _, _) => {
                return err(
                    k("youngs_modulus"),
                    "missing: give ei + mass_per_length, or youngs_modulus + density + outer_diameter",
                );
            }
            (_, None, _) => return err(k("density"), "missing: needed with youngs_modulus"),
            (_, _, None) => return err(k("outer_diameter"), "missing: needed with youngs_modulus"),
        }
    } else {
        match (l.ei, l.mass_per_length) {
            (Some(ei), Some(mu)) => {
                positive(&k("ei"), ei)?;
                positive(&k("mass_per_length"), mu)?;
            }
            (None, _) => return err(k("ei"), "missing: needed with mass_per_length"),
            (_, None) => return err(k("mass_per_length"), "missing: needed with ei"),
        }
    }
    Ok(())
}

fn validate_beam(b: &BeamSpec) -> Check {
    const BOUNDARIES: [&str; 4] = ["pinned-free", "clamped-free", "pinned-pinned", "free-free"];
    if !BOUNDARIES.contains(&b.boundary.as_str()) {
        return err(
            "beam.boundary",
            format!(
                "expected one of {} (got \"{}\")",
                BOUNDARIES.join(", "),
                b.boundary
            ),
        );
    }
    non_negative("beam.hub_inertia", b.hub_inertia)?;
    non_negative("beam.tip_mass", b.tip_mass)?;
    non_negative("beam.tip_inertia", b.tip_inertia)?;
    match (b.elements.is_empty(), &b.taper) {
        (true, None) => {
            return err(
                "beam.elements",
                "missing: give [[beam.elements]] or [beam.taper]",
            );
        }
        (false, Some(_)) => {
            return err(
                "beam.taper",
                "give [[beam.elements]] or [beam.taper], not both",
            );
        }
        _ => {}
    }
    for (i, e) in b.elements.iter().enumerate() {
        let k = |f: &str| format!("beam.elements[{i}].{f}");
        positive(&k("length"), e.length)?;
        positive(&k("mass_per_length"), e.mass_per_length)?;
        match (e.ei, e.area_moment, e.youngs_modulus) {
            (Some(ei), None, None) => positive(&k("ei"), ei)?,
            (None, Some(i), Some(y)) => {
                positive(&k("area_moment"), i)?;
                positive(&k("youngs_modulus"), y)?;
            }
            _ => return err(k("ei"), "give ei, or area_moment + youngs_modulus"),
        }
    }
    if let Some(t) = &b.taper {
        positive("beam.taper.length", t.length)?;
        positive("beam.taper.base_width", t.base_width)?;
        positive("beam.taper.tip_width", t.tip_width)?;
        positive("beam.taper.height", t.height)?;
        positive("beam.taper.youngs_modulus", t.youngs_modulus)?;
        positive("beam.taper.density", t.density)?;
        if t.elements < 2 {
            return err(
                "beam.taper.elements",
                format!("must be >= 2 (got {})", t.elements),
            );
        }
        if t.discretization != "half-end" && t.discretization != "equal" {
            return err(
                "beam.taper.discretization",
                format!(
                    "expected \"half-end\" or \"equal\" (got \"{}\")",
                    t.discretization
                ),
            );
        }
    }
    if let Some(s) = &b.search {
        for (name, r) in [("poles", s.poles), ("zeros", s.zeros)] {
            if let Some(r) = r {
                non_negative(&format!("beam.search.{name}.from"), r.from)?;
                positive(&format!("beam.search.{name}.to"), r.to)?;
                if r.to <= r.from {
                    return err(
                        format!("beam.search.{name}.to"),
                        format!("must be greater than from = {} (got {})", r.from, r.to),
                    );
                }
            }
        }
    }
    Ok(())
}

fn validate_control(c: &ControlSpec, states: Option<usize>) -> Check {
    for (name, v) in [("omega", &c.omega), ("zeta", &c.zeta)] {
        if let Some(v) = v {
            if v.len() != 2 {
                return err(
                    format!("control.{name}"),
                    format!("needs 2 values (got {})", v.len()),
                );
            }
            for (i, x) in v.iter().enumerate() {
                positive(&format!("control.{name}[{i}]"), *x)?;
            }
        }
    }
    if let Some(t) = c.design_theta2 {
        finite("control.design_theta2", t)?;
    }
    if matches!(c.method, Method::Grg | Method::RigidDiagonal) && c.omega.is_none() {
        return err(
            "control.omega",
            format!(
                "missing: method \"{}\" needs omega = [w1, w2]",
                c.method.name()
            ),
        );
    }
    if matches!(c.method, Method::Grg | Method::RigidDiagonal) && c.zeta.is_none() {
        return err(
            "control.zeta",
            format!(
                "missing: method \"{}\" needs zeta = [z1, z2]",
                c.method.name()
            ),
        );
    }
    if let Some(g) = &c.gains {
        if g.len() != 2 {
            return err(
                "control.gains",
                format!("needs 2 rows, one per input (got {})", g.len()),
            );
        }
        for (i, row) in g.iter().enumerate() {
            if let Some(n) = states
                && row.len() != n
            {
                return err(
                    format!("control.gains[{i}]"),
                    format!("needs {n} entries, one per state (got {})", row.len()),
                );
            }
            all_finite(&format!("control.gains[{i}]"), row)?;
        }
    } else if c.method == Method::Gains {
        return err(
            "control.gains",
            "missing: method \"gains\" needs a 2 x n gains matrix",
        );
    }
    for (i, s) in c.shift.iter().enumerate() {
        for (name, v) in [
            ("from", &s.from),
            ("to", &s.to),
            ("from_real", &s.from_real),
            ("to_real", &s.to_real),
        ] {
            if let Some(v) = v {
                if v.len() != 2 {
                    return err(
                        format!("control.shift[{i}].{name}"),
                        format!("needs 2 values (got {})", v.len()),
                    );
                }
                all_finite(&format!("control.shift[{i}].{name}"), v)?;
            }
        }
        if s.from.is_none() == s.from_real.is_none() {
            return err(
                format!("control.shift[{i}]"),
                "give exactly one of from or from_real",
            );
        }
        if s.to.is_none() == s.to_real.is_none() {
            return err(
                format!("control.shift[{i}]"),
                "give exactly one of to or to_real",
            );
        }
    }
    if let Some(t) = &c.targets {
        for (i, p) in t.iter().enumerate() {
            if p.len() != 2 {
                return err(format!("control.targets[{i}]"), "each target is [re, im]");
            }
            all_finite(&format!("control.targets[{i}]"), p)?;
        }
    }
    if let Some(QWeight::Named(n)) = &c.q
        && n != "identity"
    {
        return err(
            "control.q",
            format!("expected \"identity\" or a list (got \"{n}\")"),
        );
    }
    if let Some(r) = &c.r {
        for (i, x) in r.iter().enumerate() {
            positive(&format!("control.r[{i}]"), *x)?;
        }
    }
    Ok(())
}
