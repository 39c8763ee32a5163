//! `flexarm check`: the scenario resolved, with its derived quantities (formulation
//! switches, link masses and inertias, the Table 4.2 groups, the mode roots and slopes).
//! JSON: `{"scenario", "units", "valid", "internal_units", "params", "derived"}`.

use super::{CliError, Format, Input, render};
use crate::analysis;
use crate::table::{Cell, JsonLayout, Table};

/// `flexarm check`: the resolved scenario and its derived quantities.
pub fn check(input: &Input, format: Format) -> Result<String, CliError> {
    let s = &input.resolved;
    let mut t = Table::new(
        format!("check: {} ({}) - valid", s.name, s.units.name()),
        &[("quantity", ""), ("value", ""), ("unit", "")],
    );
    let mut json = serde_json::json!({"scenario": s.name, "units": s.units.name(), "valid": true});
    if let Some(p) = s.arm() {
        let p = p.clone();
        let internal = if s.units == crate::units::UnitSystem::English {
            "si"
        } else {
            s.units.name()
        };
        let f = p.formulation;
        let row = |t: &mut Table, q: &str, v: Cell, u: &str| {
            t.rows
                .push(vec![Cell::Text(q.into()), v, Cell::Text(u.into())])
        };
        row(
            &mut t,
            "formulation",
            Cell::Text(analysis::formulation_label(&p)),
            "",
        );
        row(
            &mut t,
            "mode_roots",
            Cell::Text(f.mode_roots.name().into()),
            "",
        );
        row(
            &mut t,
            "elbow_reaction",
            Cell::Text(f.elbow_reaction.to_string()),
            "",
        );
        row(
            &mut t,
            "kinetic_energy",
            Cell::Text(f.kinetic_energy.name().into()),
            "",
        );
        row(
            &mut t,
            "potential",
            Cell::Text(f.potential.name().into()),
            "",
        );
        for (j, joint) in ["shoulder", "elbow"].iter().enumerate() {
            row(
                &mut t,
                &format!("rate {joint}"),
                Cell::Num(p.rate[j].to_degrees()),
                "deg/t",
            );
        }
        for (key, what) in f.terms() {
            t.notes.push(format!("{key}: {what}"));
        }
        row(
            &mut t,
            "modes_per_link",
            Cell::Int(p.modes_per_link as i64),
            "",
        );
        let u = |si: &'static str| if internal == "si" { si } else { "" };
        for (i, l) in p.links.iter().enumerate() {
            row(
                &mut t,
                &format!("link {} length", i + 1),
                Cell::Num(l.length),
                u("m"),
            );
            row(
                &mut t,
                &format!("link {} EI", i + 1),
                Cell::Num(l.ei),
                u("N m^2"),
            );
            row(
                &mut t,
                &format!("link {} mass/length", i + 1),
                Cell::Num(l.mass_per_length),
                u("kg/m"),
            );
            row(
                &mut t,
                &format!("link {} mass", i + 1),
                Cell::Num(l.mass()),
                u("kg"),
            );
            row(
                &mut t,
                &format!("link {} root inertia", i + 1),
                Cell::Num(l.root_inertia()),
                u("kg m^2"),
            );
        }
        let groups = crate::units::derived_groups(&p);
        for (name, v) in &groups {
            row(&mut t, name, Cell::Num(*v), "");
        }
        let arm = crate::model::arm::twolink::TwoLink::new(p.clone());
        for (li, lm) in arm.links.iter().enumerate() {
            for (i, m) in lm.modes.iter().enumerate() {
                row(
                    &mut t,
                    &format!("link {} mode {} lambda*l", li + 1, i + 1),
                    Cell::Num(m.x),
                    "",
                );
                row(
                    &mut t,
                    &format!("link {} mode {} sigma", li + 1, i + 1),
                    Cell::Num(m.sigma),
                    "",
                );
                row(
                    &mut t,
                    &format!("link {} mode {} tip slope", li + 1, i + 1),
                    Cell::Num(lm.slope[i]),
                    u("1/m"),
                );
            }
        }
        json["internal_units"] = serde_json::json!(internal);
        json["params"] = serde_json::to_value(&p).unwrap_or_default();
        json["derived"] = serde_json::Value::Object(
            groups
                .iter()
                .map(|(k, v)| (k.to_string(), serde_json::json!(v)))
                .collect(),
        );
    }
    let row = |t: &mut Table, q: &str, v: Cell| {
        t.rows
            .push(vec![Cell::Text(q.into()), v, Cell::Text(String::new())])
    };
    if let Some(b) = s.beam() {
        let beam = &b.beam;
        row(
            &mut t,
            "boundary",
            Cell::Text(beam.boundary().name().into()),
        );
        row(&mut t, "elements", Cell::Int(beam.elements().len() as i64));
        row(&mut t, "length", Cell::Num(beam.length()));
        let (hub, tip_mass, tip_inertia) = beam.point_elements();
        row(&mut t, "hub_inertia", Cell::Num(hub));
        row(&mut t, "tip_mass", Cell::Num(tip_mass));
        row(&mut t, "tip_inertia", Cell::Num(tip_inertia));
        for (name, r) in [("poles", b.poles), ("zeros", b.zeros)] {
            let text = r.map_or("default (about ten roots)".to_string(), |r| {
                format!(
                    "[{}, {}] rad/s",
                    crate::table::fmt_num(r.from),
                    crate::table::fmt_num(r.to)
                )
            });
            row(&mut t, &format!("search {name}"), Cell::Text(text));
        }
        json["elements"] = serde_json::json!(beam.elements().len());
        json["boundary"] = serde_json::json!(beam.boundary().name());
    }
    if s.arm().is_some() {
        row(
            &mut t,
            "control method",
            Cell::Text(s.control.method().name().into()),
        );
        json["control"] = serde_json::json!({"method": s.control.method().name()});
    }
    if let Some(plan) = &s.simulation {
        row(
            &mut t,
            "simulation",
            Cell::Text(
                format!(
                    "{:?} model, {}, t_end = {}, dt = {}, input {}",
                    plan.model,
                    plan.integrator.name(),
                    crate::table::fmt_num(plan.t_end),
                    crate::table::fmt_num(plan.dt),
                    input_name(&plan.input)
                )
                .to_lowercase(),
            ),
        );
        json["simulation"] = serde_json::json!({
            "model": format!("{:?}", plan.model).to_lowercase(),
            "integrator": plan.integrator.name(),
            "t_end": plan.t_end,
            "dt": plan.dt,
            "input": input_name(&plan.input),
        });
    }
    t.layout = JsonLayout::Value(json);
    render(&t, format)
}

/// The kind of a resolved input, as named in files ("none" without one).
fn input_name(i: &crate::sim::Input) -> &'static str {
    use crate::sim::Input;
    match i {
        Input::None => "none",
        Input::Impulse { .. } => "impulse",
        Input::Step { .. } => "step",
        Input::DoubleParabola(_) => "double-parabola",
        Input::Initial(_) => "initial",
        Input::Prescribed(_) => "prescribed",
    }
}
