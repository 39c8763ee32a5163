//! `[arm]` resolved into [`ArmParams`]: ranges checked, English units converted to SI,
//! degrees to radians, material sections turned into EI and μ, the formulation preset
//! with its overrides applied.

use crate::error::Problem;
use crate::model::arm::modes::LinkModes;
use crate::model::arm::{ArmParams, Formulation, LinkParams, PayloadParams};
use crate::scenario::rules::{
    Check, conflict, derived, fail, finite, missing, non_negative, positive,
};
use crate::scenario::types::{ArmSpec, FormulationSpec, LinkSpec, Preset};
use crate::units::derived_groups;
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
    let rate = match &arm.rate {
        None => [0.0, 0.0],
        Some(r) if r.len() == 2 => [
            finite("arm.rate[0]", r[0])?.to_radians(),
            finite("arm.rate[1]", r[1])?.to_radians(),
        ],
        Some(r) => {
            return fail(
                "arm.rate",
                Problem::Length {
                    expected: 2,
                    what: "[shoulder, elbow] rates in degrees per time unit",
                    got: r.len(),
                },
            );
        }
    };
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
    let params = ArmParams {
        links,
        modes_per_link: arm.modes_per_link,
        joint_mass: joint_mass * f(Dim::Mass),
        motor_inertia: motor_inertia * f(Dim::Inertia),
        gravity: gravity * f(Dim::Acceleration),
        payload,
        theta1: theta1.to_radians(),
        theta2: theta2.to_radians(),
        rate,
        formulation: formulation(&arm.formulation),
        modal_damping,
    };
    check_derived(&params)?;
    Ok(params)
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
    if let Some(p) = spec.potential {
        f.potential = p;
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
    let length = derived(
        &k("length"),
        "the length in internal units",
        length * u(Dim::Length),
        true,
    )?;
    let (ei, mu) = if direct {
        match (l.ei, l.mass_per_length) {
            (Some(ei), Some(mu)) => (
                derived(
                    &k("ei"),
                    "EI in internal units",
                    positive(&k("ei"), ei)? * u(Dim::Stiffness),
                    true,
                )?,
                derived(
                    &k("mass_per_length"),
                    "mass_per_length in internal units",
                    positive(&k("mass_per_length"), mu)? * u(Dim::MassPerLength),
                    true,
                )?,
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
        // The section's key: the outer diameter, or the inner one when the difference of
        // powers cancels to 0 because the two are too close.
        let (q4, q2) = (o.powi(4) - i.powi(4), o * o - i * i);
        let sect = |q: f64| {
            if q == 0.0 && i > 0.0 && o.is_finite() && o > 0.0 {
                k("inner_diameter")
            } else {
                k("outer_diameter")
            }
        };
        let ei_key = if q4.is_finite() && q4 > 0.0 {
            k("youngs_modulus")
        } else {
            sect(q4)
        };
        let mu_key = if q2.is_finite() && q2 > 0.0 {
            k("density")
        } else {
            sect(q2)
        };
        (
            derived(&ei_key, "EI = E·π(D⁴−d⁴)/64", e * pi * q4 / 64.0, true)?,
            derived(&mu_key, "μ = ρ·π(D²−d²)/4", rho * pi * q2 / 4.0, true)?,
        )
    };
    let section_radius2 = match outer {
        Some(o) => {
            let (re, ri) = (0.5 * o * u(Dim::Length), 0.5 * inner * u(Dim::Length));
            derived(
                &k("outer_diameter"),
                "the section term (r_e² + r_i²)/4",
                (re * re + ri * ri) / 4.0,
                false,
            )?
        }
        None => 0.0,
    };
    let link = LinkParams {
        length,
        ei,
        mass_per_length: mu,
        section_radius2,
    };
    derived(&k("length"), "the link mass m = μ·l", link.mass(), true)?;
    derived(
        &k("length"),
        "the root inertia m((r_e² + r_i²)/4 + l²/3)",
        link.root_inertia(),
        true,
    )?;
    Ok(link)
}

/// Every derived quantity of a resolved arm the model uses is a finite number (and > 0
/// where it must be): per link the assumed modes' λ_r = X_r/l, tip values and slopes, ∫φ
/// and ∫xφ, modal stiffnesses EI l λ⁴; the payload's tip inertia; the nondimensional groups
/// of Table 4.2 and the scales (EI1, l, μ, w_d). Located at the key that makes each one.
fn check_derived(p: &ArmParams) -> Check {
    for (li, l) in p.links.iter().enumerate() {
        let key = format!("arm.links[{li}].length");
        let m = LinkModes::new(
            l.length,
            l.ei,
            l.mass_per_length,
            p.modes_per_link,
            p.formulation.mode_roots,
        );
        for (r, mode) in m.modes.iter().enumerate() {
            let n = r + 1;
            derived(&key, &format!("mode {n}'s λ = X/l"), mode.lambda, true)?;
            derived(&key, &format!("mode {n}'s tip value φ(l)"), m.tip[r], false)?;
            derived(
                &key,
                &format!("mode {n}'s tip slope φ'(l)"),
                m.slope[r],
                false,
            )?;
            derived(&key, &format!("mode {n}'s μ∫φ dx"), m.nq[r], false)?;
            derived(&key, &format!("mode {n}'s μ∫xφ dx"), m.nw[r], false)?;
            let kw_key = format!("arm.links[{li}].ei");
            derived(
                &kw_key,
                &format!("mode {n}'s modal stiffness EI·l·λ⁴"),
                m.kw[r],
                true,
            )?;
        }
    }
    derived(
        "arm.payload",
        "the payload's tip inertia m_p(l_p/2)² + J",
        p.payload.tip_inertia(),
        false,
    )?;
    for (name, v) in derived_groups(p) {
        let positive = matches!(
            name,
            "EI1" | "l" | "mu" | "w_d [rad/s]" | "T_d = 2 pi/w_d [s]"
        );
        let key = group_key(name);
        derived(key, &format!("the derived group {name}"), v, positive)?;
    }
    Ok(())
}

/// The key a Table 4.2 group is made from (the section for the shared scales).
fn group_key(name: &str) -> &'static str {
    match name {
        "EI2/EI1" => "arm.links[1]",
        "l1/l" | "mu1/mu" => "arm.links[0]",
        "l2/l" | "mu2/mu" => "arm.links[1]",
        "lp/l" => "arm.payload.length",
        "mp/(mu l)" => "arm.payload.mass",
        "mj/(mu l)" => "arm.joint_mass",
        "Jp/(mu l^3)" => "arm.payload.inertia",
        "Jm/(mu l^3)" => "arm.motor_inertia",
        "g mu l^3/EI1" => "arm.gravity",
        _ => "arm.links",
    }
}
