//! `[beam]` resolved into a [`BeamChain`]: an explicit element chain or a generated linear
//! taper (Girvin 1992, Methods 1 and 2), point elements at hub and tip, search ranges with
//! 0 <= from < to. Numbers are used as given ("si" or "consistent" units).

use crate::error::Problem;
use crate::model::beam::chain::{BeamChain, SearchRange};
use crate::model::beam::taper::LinearTaper;
use crate::model::beam::tmm::{Beam, BeamError, Element};
use crate::scenario::rules::{Check, conflict, fail, missing, non_negative, positive};
use crate::scenario::types::{BeamSpec, RangeSpec};

/// Check `[beam]` and build the chain.
pub fn resolve_beam(b: &BeamSpec) -> Check<BeamChain> {
    let hub = non_negative("beam.hub_inertia", b.hub_inertia)?;
    let tip_mass = non_negative("beam.tip_mass", b.tip_mass)?;
    let tip_inertia = non_negative("beam.tip_inertia", b.tip_inertia)?;
    let elements: Vec<Element> = match (b.elements.is_empty(), &b.taper) {
        (true, None) => {
            return missing("beam.elements", "give [[beam.elements]] or [beam.taper]");
        }
        (false, Some(_)) => {
            return conflict(
                "beam.taper",
                "give [[beam.elements]] or [beam.taper], not both",
            );
        }
        (false, None) => {
            let mut out = Vec::with_capacity(b.elements.len());
            for (i, e) in b.elements.iter().enumerate() {
                let k = |f: &str| format!("beam.elements[{i}].{f}");
                let length = positive(&k("length"), e.length)?;
                let mass_per_length = positive(&k("mass_per_length"), e.mass_per_length)?;
                let ei = match (e.ei, e.area_moment, e.youngs_modulus) {
                    (Some(ei), None, None) => positive(&k("ei"), ei)?,
                    (None, Some(i), Some(y)) => {
                        positive(&k("area_moment"), i)? * positive(&k("youngs_modulus"), y)?
                    }
                    (Some(_), _, _) => {
                        return conflict(
                            &k("area_moment"),
                            "give ei, or area_moment + youngs_modulus, not both",
                        );
                    }
                    (None, None, _) => {
                        return missing(&k("ei"), "give ei, or area_moment + youngs_modulus");
                    }
                    (None, Some(_), None) => {
                        return missing(&k("youngs_modulus"), "needed with area_moment");
                    }
                };
                out.push(Element {
                    length,
                    mass_per_length,
                    ei,
                });
            }
            out
        }
        (true, Some(t)) => {
            let taper = LinearTaper {
                length: positive("beam.taper.length", t.length)?,
                base_width: positive("beam.taper.base_width", t.base_width)?,
                tip_width: positive("beam.taper.tip_width", t.tip_width)?,
                height: positive("beam.taper.height", t.height)?,
                youngs_modulus: positive("beam.taper.youngs_modulus", t.youngs_modulus)?,
                density: positive("beam.taper.density", t.density)?,
            };
            if t.elements < 2 {
                return fail(
                    "beam.taper.elements",
                    Problem::OutOfRange {
                        value: t.elements as i64,
                        range: ">= 2",
                    },
                );
            }
            taper
                .elements(t.elements, t.discretization)
                .map_err(|e| chain_error("beam.taper", e))?
        }
    };
    let beam = Beam::new(elements, b.boundary)
        .and_then(|beam| beam.with_point_elements(hub, tip_mass, tip_inertia))
        .map_err(|e| chain_error("beam", e))?;
    let (poles, zeros) = match &b.search {
        Some(s) => (range("poles", s.poles)?, range("zeros", s.zeros)?),
        None => (None, None),
    };
    Ok(BeamChain { beam, poles, zeros })
}

fn range(name: &str, r: Option<RangeSpec>) -> Check<Option<SearchRange>> {
    let Some(r) = r else { return Ok(None) };
    let from = non_negative(&format!("beam.search.{name}.from"), r.from)?;
    let to = positive(&format!("beam.search.{name}.to"), r.to)?;
    if to <= from {
        return fail(
            format!("beam.search.{name}.to"),
            Problem::NotAbove {
                value: to,
                bound: "from",
                limit: from,
            },
        );
    }
    Ok(Some(SearchRange { from, to }))
}

/// A chain the transfer-matrix code refuses (numbers that pass the range checks but give a
/// degenerate element, e.g. an EI that overflows).
fn chain_error(key: &str, e: BeamError) -> crate::scenario::rules::Invalid {
    crate::scenario::rules::Invalid {
        key: key.into(),
        problem: Problem::Beam(e),
    }
}
