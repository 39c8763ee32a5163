//! `[beam]` resolved into a [`BeamChain`]: an explicit element chain or a generated linear
//! taper (Girvin 1992, Methods 1 and 2), point elements at hub and tip, search ranges with
//! 0 <= from < to. Numbers are used as given ("si" or "consistent" units).
//!
//! Bounded before any work (issue 11): the element count against `limits.elements` before
//! anything is allocated, every search's work ([`Beam::search_work`]) against
//! `limits.root_intervals`; derived values that overflow or underflow (an element's EI, the
//! wave-phase coefficient, the frequency scale) are refused here, located.

use crate::error::Problem;
use crate::limits::{Limit, Limits};
use crate::model::beam::chain::{BeamChain, SearchRange};
use crate::model::beam::taper::LinearTaper;
use crate::model::beam::tmm::{Beam, BeamError, Element, RootKind};
use crate::scenario::rules::{Check, conflict, fail, missing, non_negative, positive};
use crate::scenario::types::{BeamSpec, RangeSpec};

/// Check `[beam]` against its rules and the `limits`, and build the chain.
pub fn resolve_beam(b: &BeamSpec, limits: &Limits) -> Check<BeamChain> {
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
            over_limit(
                "beam.elements",
                limits.allow(Limit::Elements, b.elements.len() as f64),
            )?;
            let mut out = Vec::with_capacity(b.elements.len());
            for (i, e) in b.elements.iter().enumerate() {
                let k = |f: &str| format!("beam.elements[{i}].{f}");
                let length = positive(&k("length"), e.length)?;
                let mass_per_length = positive(&k("mass_per_length"), e.mass_per_length)?;
                let ei = match (e.ei, e.area_moment, e.youngs_modulus) {
                    (Some(ei), None, None) => positive(&k("ei"), ei)?,
                    (None, Some(am), Some(y)) => {
                        let ei =
                            positive(&k("area_moment"), am)? * positive(&k("youngs_modulus"), y)?;
                        if !(ei.is_finite() && ei >= f64::MIN_POSITIVE) {
                            return Err(chain_error(
                                &k("youngs_modulus"),
                                BeamError::OutOfRange {
                                    what: format!("element {i}: ei = area_moment * youngs_modulus"),
                                    value: ei,
                                },
                            ));
                        }
                        ei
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
                        value: i64::try_from(t.elements).unwrap_or(i64::MAX),
                        range: ">= 2",
                    },
                );
            }
            // Counted before the chain is allocated (a huge count would abort).
            over_limit(
                "beam.taper.elements",
                limits.allow(Limit::Elements, t.elements as f64),
            )?;
            taper
                .elements(t.elements, t.discretization)
                .map_err(|e| chain_error("beam.taper", e))?
        }
    };
    // Where a derived value of the chain that overflows is reported: the taper's numbers,
    // the element's own keys, or the beam.
    let chain_key = |e: &BeamError| match (e, &b.taper) {
        (_, Some(_)) => "beam.taper".to_string(),
        (BeamError::InvalidElement { index, field, .. }, None) => {
            format!("beam.elements[{index}].{field}")
        }
        (BeamError::OutOfRange { what, .. }, None) if what.starts_with("element ") => what
            .split(':')
            .next()
            .and_then(|w| w.trim_start_matches("element ").parse::<usize>().ok())
            .map(|i| format!("beam.elements[{i}]"))
            .unwrap_or_else(|| "beam.elements".into()),
        _ => "beam.elements".to_string(),
    };
    let beam = Beam::new(elements, b.boundary).map_err(|e| chain_error(&chain_key(&e), e))?;
    let beam = beam
        .with_point_elements(hub, tip_mass, tip_inertia)
        .map_err(|e| {
            let key = match &e {
                BeamError::OutOfRange { what, .. } => {
                    format!("beam.{}", what.split(' ').next().unwrap_or("hub_inertia"))
                }
                _ => "beam".into(),
            };
            chain_error(&key, e)
        })?;
    let (poles, zeros) = match &b.search {
        Some(s) => (range("poles", s.poles)?, range("zeros", s.zeros)?),
        None => (None, None),
    };
    let chain = BeamChain { beam, poles, zeros };
    // Every search's work, known now, against limits.root_intervals (located at the range
    // that sets it; without one, at the section that would hold it).
    for (kind, r) in chain.searches() {
        let name = if kind == RootKind::Zeros {
            "zeros"
        } else {
            "poles"
        };
        over_limit(
            &format!("beam.search.{name}.to"),
            limits.allow(
                Limit::RootIntervals,
                chain.beam.search_work(kind, r.from, r.to),
            ),
        )?;
    }
    Ok(chain)
}

/// A count refused by a limit, located at `key`.
fn over_limit(key: &str, r: Result<u64, crate::limits::OverLimit>) -> Check<u64> {
    r.map_err(|e| crate::scenario::rules::Invalid {
        key: key.into(),
        problem: Problem::OverLimit(e),
    })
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
