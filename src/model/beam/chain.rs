//! A resolved single-link beam (Girvin 1992): the transfer-matrix chain with its point
//! elements, and the frequency ranges to search. Built from a scenario's `[beam]` by
//! `scenario::resolve`; searched by `crate::beam::analyze`. Frequencies in rad/s.

use super::tmm::Beam;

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
