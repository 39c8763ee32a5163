//! `[arm]` resolved into [`ArmParams`]: ranges checked, English units converted to SI,
//! degrees to radians, material sections turned into EI and μ, the formulation preset
//! with its overrides applied.

use crate::error::Problem;
use crate::model::arm::{ArmParams, Formulation, LinkParams, PayloadParams};
use crate::scenario::rules::{Check, conflict, fail, finite, missing, non_negative, positive};
use crate::scenario::types::{ArmSpec, FormulationSpec, LinkSpec, Preset};
use crate::units::{Dim, UnitSystem};

/// Check `[arm]` and build its parameters.
pub fn resolve_arm(arm: &ArmSpec, units: UnitSystem) -> Check<ArmParams> {
    if !(1..=8).contains(&arm.modes_per_link) {
        return fail(
            "arm.modes_per_link",
            Problem::OutOfRange {
                value: arm.modes_per_link as i64,
                range: "1..=8",
            },
        );
    }
    let f = |dim: Dim| units.to_internal(dim);
    let joint_mass = non_negative("arm.joint_mass", arm.joint_mass)?;
    let motor_inertia = non_negative("arm.motor_inertia", arm.motor_inertia)?;
    let gravity = non_negative("arm.gravity", arm.gravity)?;
    let theta1 = finite("arm.theta1", arm.theta1)?;
    let theta2 = finite("arm.theta2", arm.theta2)?;
    let mut modal_damping = Vec::new();
    if let Some(d) = &arm.modal_damping {
        for (i, z) in d.iter().enumerate() {
            modal_damping.push(non_negative(&format!("arm.modal_damping[{i}]"), *z)?);
        }
    }
    let payload = match &arm.payload {
        Some(p) => PayloadParams {
            mass: non_negative("arm.payload.mass", p.mass)? * f(Dim::Mass),
            inertia: non_negative("arm.payload.inertia", p.inertia)? * f(Dim::Inertia),
            length: non_negative("arm.payload.length", p.length)? * f(Dim::Length),
        },
        None => PayloadParams::default(),
    };
    if arm.links.len() != 2 {
        return fail(
            "arm.links",
            Problem::Length {
                expected: 2,
                what: "[[arm.links]], shoulder first",
                got: arm.links.len(),
            },
        );
    }
    let links = [
        resolve_link("arm.links[0]", &arm.links[0], units)?,
        resolve_link("arm.links[1]", &arm.links[1], units)?,
    ];
    Ok(ArmParams {
        links,
        modes_per_link: arm.modes_per_link,
        joint_mass: joint_mass * f(Dim::Mass),
        motor_inertia: motor_inertia * f(Dim::Inertia),
        gravity: gravity * f(Dim::Acceleration),
        payload,
        theta1: theta1.to_radians(),
        theta2: theta2.to_radians(),
        formulation: formulation(&arm.formulation),
        modal_damping,
    })
}

/// The preset with the three switches applied over it.
pub fn formulation(spec: &FormulationSpec) -> Formulation {
    let mut f = match spec.preset {
        Preset::MaizzaNeto1974 => Formulation::MAIZZA_NETO_1974,
        Preset::Consistent => Formulation::CONSISTENT,
    };
    if let Some(r) = spec.mode_roots {
        f.mode_roots = r;
    }
    if let Some(e) = spec.elbow_reaction {
        f.elbow_reaction = e;
    }
    if let Some(k) = spec.kinetic_energy {
        f.kinetic_energy = k;
    }
    f
}

/// One link: direct EI and μ, or E, ρ and a hollow circular section.
fn resolve_link(key: &str, l: &LinkSpec, units: UnitSystem) -> Check<LinkParams> {
    let k = |f: &str| format!("{key}.{f}");
    let u = |d: Dim| units.to_internal(d);
    let length = positive(&k("length"), l.length)?;
    let direct = l.ei.is_some() || l.mass_per_length.is_some();
    let material = l.youngs_modulus.is_some() || l.density.is_some();
    if direct && material {
        let second = if l.youngs_modulus.is_some() {
            "youngs_modulus"
        } else {
            "density"
        };
        return conflict(
            &k(second),
            "give either ei + mass_per_length or youngs_modulus + density + diameters, not both",
        );
    }
    let outer = match l.outer_diameter {
        Some(o) => Some(positive(&k("outer_diameter"), o)?),
        None => None,
    };
    let inner = match l.inner_diameter {
        Some(i) => {
            let i = non_negative(&k("inner_diameter"), i)?;
            match outer {
                None => return missing(&k("outer_diameter"), "inner_diameter needs it"),
                Some(o) if i >= o => {
                    return fail(
                        k("inner_diameter"),
                        Problem::NotBelow {
                            value: i,
                            bound: "outer_diameter",
                            limit: o,
                        },
                    );
                }
                Some(_) => i,
            }
        }
        None => 0.0,
    };
    let (ei, mu) = if direct {
        match (l.ei, l.mass_per_length) {
            (Some(ei), Some(mu)) => (
                positive(&k("ei"), ei)? * u(Dim::Stiffness),
                positive(&k("mass_per_length"), mu)? * u(Dim::MassPerLength),
            ),
            (None, _) => return missing(&k("ei"), "needed with mass_per_length"),
            (_, None) => return missing(&k("mass_per_length"), "needed with ei"),
        }
    } else {
        let (e, rho, o) = match (l.youngs_modulus, l.density, outer) {
            (Some(e), Some(rho), Some(o)) => (
                positive(&k("youngs_modulus"), e)?,
                positive(&k("density"), rho)?,
                o,
            ),
            (None, _, _) => {
                return missing(
                    &k("youngs_modulus"),
                    "give ei + mass_per_length, or youngs_modulus + density + outer_diameter",
                );
            }
            (_, None, _) => return missing(&k("density"), "needed with youngs_modulus"),
            (_, _, None) => return missing(&k("outer_diameter"), "needed with youngs_modulus"),
        };
        let (o, i) = (o * u(Dim::Length), inner * u(Dim::Length));
        let (e, rho) = (e * u(Dim::Stress), rho * u(Dim::Density));
        let pi = std::f64::consts::PI;
        (
            e * pi * (o.powi(4) - i.powi(4)) / 64.0,
            rho * pi * (o * o - i * i) / 4.0,
        )
    };
    let section_radius2 = match outer {
        Some(o) => {
            let (re, ri) = (0.5 * o * u(Dim::Length), 0.5 * inner * u(Dim::Length));
            (re * re + ri * ri) / 4.0
        }
        None => 0.0,
    };
    Ok(LinkParams {
        length: length * u(Dim::Length),
        ei,
        mass_per_length: mu,
        section_radius2,
    })
}
