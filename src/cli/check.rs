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
            Cell::Text(format!("{:?}", f.mode_roots).to_lowercase()),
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
            Cell::Text(format!("{:?}", f.kinetic_energy).to_lowercase()),
            "",
        );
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
    t.layout = JsonLayout::Value(json);
    Ok(render(&t, format))
}
