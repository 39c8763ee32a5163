//! A resolved single-link beam (Girvin 1992): the transfer-matrix chain with its point
//! elements, and the frequency ranges to search. Built from a scenario's `[beam]` by
//! `scenario::resolve` (which checks every search's work against `limits.root_intervals`);
//! searched by `crate::beam::analyze`. Frequencies in rad/s.

use super::tmm::{Beam, Boundary, RootKind};

/// A search range [rad/s]: poles by ω, zeros by s on the real axis; 0 <= from < to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchRange {
    /// Lower end.
    pub from: f64,
    /// Upper end.
    pub to: f64,
}

/// The beam and where to look for its roots (None: the default range of about ten roots).
#[derive(Debug, Clone, PartialEq)]
pub struct BeamChain {
    /// Elements, boundary and point elements.
    pub beam: Beam,
    /// Where the poles are searched.
    pub poles: Option<SearchRange>,
    /// Where the zeros are searched.
    pub zeros: Option<SearchRange>,
}

/// The default search range [rad/s]: from 0 to the frequency where the total wave phase
/// R√ω reaches 10.5π, i.e. about the first ten poles and zeros.
pub fn default_range(beam: &Beam) -> SearchRange {
    let r = beam.phase_coefficient();
    SearchRange {
        from: 0.0,
        to: (10.5 * std::f64::consts::PI / r).powi(2),
    }
}

impl BeamChain {
    /// The range the poles (and the collocated zeros) are searched in [rad/s].
    pub fn pole_range(&self) -> SearchRange {
        self.poles.unwrap_or_else(|| default_range(&self.beam))
    }

    /// The range the non-collocated zeros are searched in [rad/s].
    pub fn zero_range(&self) -> SearchRange {
        self.zeros.unwrap_or_else(|| default_range(&self.beam))
    }

    /// True when the boundary conditions define zeros (pinned-free, clamped-free).
    pub fn has_zeros(&self) -> bool {
        matches!(
            self.beam.boundary(),
            Boundary::PinnedFree | Boundary::ClampedFree
        )
    }

    /// The searches `crate::beam::analyze` runs: (kind, range), poles first.
    pub fn searches(&self) -> Vec<(RootKind, SearchRange)> {
        let mut v = vec![(RootKind::Poles, self.pole_range())];
        if self.has_zeros() {
            v.push((RootKind::Zeros, self.zero_range()));
            v.push((RootKind::CollocatedZeros, self.pole_range()));
        }
        v
    }

    /// The work of all of [`BeamChain::searches`], in root-search intervals
    /// ([`Beam::search_work`]).
    pub fn search_work(&self) -> f64 {
        self.searches()
            .iter()
            .map(|(k, r)| self.beam.search_work(*k, r.from, r.to))
            .sum()
    }
}
