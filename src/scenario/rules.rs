//! The value rules of spec/scenario.md, written once: each check returns the key path and
//! the typed [`Problem`]; `resolve` and the sweeps' in-place edits use the same functions,
//! so a rule cannot differ between a file, a `--set` and a sweep. Key paths use 0-based
//! indices (`arm.links[1].ei` is the elbow link).

use crate::error::Problem;

/// A rule broken at a key path; located in the text by the loader.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    /// Key path, e.g. `control.omega[1]`.
    pub key: String,
    /// What is wrong.
    pub problem: Problem,
}

/// The result of one check.
pub type Check<T = ()> = Result<T, Invalid>;

/// `Err(Invalid { key, problem })`.
pub fn fail<T>(key: impl Into<String>, problem: Problem) -> Check<T> {
    Err(Invalid {
        key: key.into(),
        problem,
    })
}

/// The value, if finite.
pub fn finite(key: &str, v: f64) -> Check<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        fail(key, Problem::NotFinite { value: v })
    }
}

/// The value, if finite and > 0.
pub fn positive(key: &str, v: f64) -> Check<f64> {
    finite(key, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        fail(key, Problem::NotPositive { value: v })
    }
}

/// The value, if finite and >= 0.
pub fn non_negative(key: &str, v: f64) -> Check<f64> {
    finite(key, v)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        fail(key, Problem::Negative { value: v })
    }
}

/// Every element finite.
pub fn all_finite(key: &str, v: &[f64]) -> Check {
    for (i, x) in v.iter().enumerate() {
        finite(&format!("{key}[{i}]"), *x)?;
    }
    Ok(())
}

/// Exactly `expected` entries.
pub fn length<T>(key: &str, v: &[T], expected: usize, what: &'static str) -> Check {
    if v.len() == expected {
        Ok(())
    } else {
        fail(
            key,
            Problem::Length {
                expected,
                what,
                got: v.len(),
            },
        )
    }
}

/// Two positive values (ω or ζ of a rigid design, per joint).
pub fn positive_pair(key: &str, v: &[f64]) -> Check<[f64; 2]> {
    length(key, v, 2, "values (shoulder, elbow)")?;
    Ok([
        positive(&format!("{key}[0]"), v[0])?,
        positive(&format!("{key}[1]"), v[1])?,
    ])
}

/// A missing key: `needed_by` says who needs it and what to give.
pub fn missing<T>(key: &str, needed_by: impl Into<String>) -> Check<T> {
    fail(
        key,
        Problem::Missing {
            needed_by: needed_by.into(),
        },
    )
}

/// Two settings that exclude each other.
pub fn conflict<T>(key: &str, advice: impl Into<String>) -> Check<T> {
    fail(
        key,
        Problem::Conflict {
            advice: advice.into(),
        },
    )
}

/// A quantity derived at `key` from the given values: finite, and > 0 when `positive`;
/// otherwise the [`Problem::Derived`] naming `what` (the quantity and its formula).
pub fn derived(key: &str, what: &str, v: f64, positive: bool) -> Check<f64> {
    let why = if v.is_nan() {
        "not a number: the inputs are too extreme to compute it"
    } else if v.is_infinite() {
        "too large: it overflows a 64-bit float; use smaller values or other units"
    } else if positive && v <= 0.0 {
        "too small: it underflows to 0 in a 64-bit float; use larger values or other units"
    } else {
        return Ok(v);
    };
    fail(
        key,
        Problem::Derived {
            what: what.to_string(),
            value: v,
            why,
        },
    )
}
