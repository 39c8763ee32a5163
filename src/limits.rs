//! Bounds on the work one request may do, known before it starts (issue 11, "Every request
//! is bounded"). Each count a request would need — integration steps and kept rows of a
//! simulation, points of a sweep, elements of a tapered beam, bracketing intervals of a root
//! search — is compared with its limit before any allocation or loop; what exceeds a limit
//! is refused with the count, the limit and how to raise it.
//!
//! The limits are the scenario's optional `[limits]` table (keys `steps`, `rows`,
//! `sweep_points`, `elements`, `root_intervals`), so they are raised like any other value:
//! `--set limits.steps=1e9` on the command line, `:set limits.steps 1e9` in the workbench.
//! Input files are bounded separately by [`MAX_INPUT_BYTES`].

use serde::{Deserialize, Serialize};
use std::fmt;

/// Largest scenario or script file read, in bytes (16 MiB).
pub const MAX_INPUT_BYTES: u64 = 16 * 1024 * 1024;

/// The largest value a limit may be raised to (2^53: counts stay exact in f64 and in JSON).
pub const MAX_LIMIT: u64 = 1 << 53;

/// One bounded count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// Integration steps of one simulation (fixed-step: t_end / dt; adaptive: the most
    /// accepted plus rejected steps before it gives up).
    Steps,
    /// Output rows one result keeps in memory (a simulation's rows for the workbench, JSON
    /// and text; streamed CSV keeps none).
    Rows,
    /// Points of one sweep or root locus.
    SweepPoints,
    /// Elements of one beam chain, after tapering.
    Elements,
    /// Work of one beam root search: the intervals its scan grid has (0.5 rad of wave
    /// phase each), each counted once per element piece the determinant is marched through
    /// there (`Beam::search_work`), so that the count is proportional to the search's cost.
    RootIntervals,
}

impl Limit {
    /// Every limit, in the order of the `[limits]` table.
    pub const ALL: [Limit; 5] = [
        Limit::Steps,
        Limit::Rows,
        Limit::SweepPoints,
        Limit::Elements,
        Limit::RootIntervals,
    ];

    /// The key inside `[limits]`.
    pub fn name(self) -> &'static str {
        match self {
            Limit::Steps => "steps",
            Limit::Rows => "rows",
            Limit::SweepPoints => "sweep_points",
            Limit::Elements => "elements",
            Limit::RootIntervals => "root_intervals",
        }
    }

    /// What is counted, plural ("integration steps").
    pub fn counts(self) -> &'static str {
        match self {
            Limit::Steps => "integration steps",
            Limit::Rows => "output rows kept in memory",
            Limit::SweepPoints => "sweep points",
            Limit::Elements => "beam elements",
            Limit::RootIntervals => "root-search intervals",
        }
    }

    /// The default: each is sized to finish in minutes and stay within a few hundred MB.
    pub fn default_value(self) -> u64 {
        match self {
            // RK4 on the 12-state nonlinear arm: ~1 µs per step in release, so ~2 minutes.
            Limit::Steps => 100_000_000,
            // 1e6 rows of ~20 columns of f64: 160 MB.
            Limit::Rows => 1_000_000,
            Limit::SweepPoints => 1_000_000,
            // A chain of 1e5 elements: one determinant ~0.1 s, a root search ~minutes.
            Limit::Elements => 100_000,
            // ~0.7 µs per interval (opt-level 1): ~1 minute per search. TAPB3's poles to
            // 1e9 rad/s would need 1.1e9 (~15 minutes); its default search needs ~2e3.
            Limit::RootIntervals => 100_000_000,
        }
    }
}

/// The limits in force for one scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Most integration steps of one simulation.
    pub steps: u64,
    /// Most output rows kept in memory.
    pub rows: u64,
    /// Most points of one sweep.
    pub sweep_points: u64,
    /// Most elements of one beam chain.
    pub elements: u64,
    /// Most intervals of one root search.
    pub root_intervals: u64,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            steps: Limit::Steps.default_value(),
            rows: Limit::Rows.default_value(),
            sweep_points: Limit::SweepPoints.default_value(),
            elements: Limit::Elements.default_value(),
            root_intervals: Limit::RootIntervals.default_value(),
        }
    }
}

impl Limits {
    /// The value of one limit.
    pub fn get(&self, which: Limit) -> u64 {
        match which {
            Limit::Steps => self.steps,
            Limit::Rows => self.rows,
            Limit::SweepPoints => self.sweep_points,
            Limit::Elements => self.elements,
            Limit::RootIntervals => self.root_intervals,
        }
    }

    /// A mutable reference to one limit.
    pub fn get_mut(&mut self, which: Limit) -> &mut u64 {
        match which {
            Limit::Steps => &mut self.steps,
            Limit::Rows => &mut self.rows,
            Limit::SweepPoints => &mut self.sweep_points,
            Limit::Elements => &mut self.elements,
            Limit::RootIntervals => &mut self.root_intervals,
        }
    }

    /// `Ok(count)` when `count` (a real number, possibly huge, infinite or NaN from a
    /// division such as t_end / dt) is within the limit, as an integer; the refusal
    /// otherwise. NaN counts are refused (they come from inputs that are not numbers).
    pub fn allow(&self, which: Limit, count: f64) -> Result<u64, OverLimit> {
        let limit = self.get(which);
        if count.is_finite() && count >= 0.0 && count <= limit as f64 {
            Ok(count.ceil() as u64)
        } else {
            Err(OverLimit {
                limit: which,
                count,
                allowed: limit,
            })
        }
    }
}

/// A request that needs more than a limit allows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OverLimit {
    /// Which limit.
    pub limit: Limit,
    /// The count the request would need (may be inf or NaN for overflowing inputs).
    pub count: f64,
    /// The limit in force.
    pub allowed: u64,
}

impl fmt::Display for OverLimit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let count = if self.count.is_finite() {
            crate::table::fmt_exact(self.count.ceil())
        } else {
            "an unbounded number of".to_string()
        };
        write!(
            f,
            "needs {count} {}, more than limits.{} = {} allows; raise it with \
             --set limits.{}=N (or `[limits] {} = N` in the file), or ask for less work",
            self.limit.counts(),
            self.limit.name(),
            self.allowed,
            self.limit.name(),
            self.limit.name(),
        )
    }
}

impl std::error::Error for OverLimit {}

/// `[limits]` as written in a scenario: each key optional, a positive whole number (floats
/// such as `1e9` are accepted so that `--set limits.steps=1e9` works).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSpec {
    /// Most integration steps of one simulation (default 1e8).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<f64>,
    /// Most output rows kept in memory (default 1e6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rows: Option<f64>,
    /// Most points of one sweep (default 1e6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep_points: Option<f64>,
    /// Most elements of one beam chain (default 1e5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elements: Option<f64>,
    /// Most work of one root search, in intervals (default 1e8).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub root_intervals: Option<f64>,
}

impl LimitsSpec {
    /// The value written for one limit, if any.
    pub fn get(&self, which: Limit) -> Option<f64> {
        match which {
            Limit::Steps => self.steps,
            Limit::Rows => self.rows,
            Limit::SweepPoints => self.sweep_points,
            Limit::Elements => self.elements,
            Limit::RootIntervals => self.root_intervals,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn allow_counts_within_and_refuses_beyond() {
        let l = Limits::default();
        assert_eq!(l.allow(Limit::Steps, 1e8), Ok(100_000_000));
        assert_eq!(l.allow(Limit::Steps, 9.5), Ok(10));
        let e = l.allow(Limit::Steps, 1e11).unwrap_err();
        assert_eq!(e.allowed, 100_000_000);
        let msg = e.to_string();
        assert!(msg.contains("100000000000 integration steps"), "{msg}");
        assert!(msg.contains("--set limits.steps=N"), "{msg}");
        assert!(l.allow(Limit::Rows, f64::INFINITY).is_err());
        assert!(l.allow(Limit::Rows, f64::NAN).is_err());
        assert!(l.allow(Limit::Rows, -1.0).is_err());
    }
}
