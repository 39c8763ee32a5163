//! Transfer-matrix model of one flexible link (Girvin 1992, chapter 3 and appendices A-B):
//! a chain of uniform Euler-Bernoulli elements (eq. 3.4), a hub rotary inertia at the base,
//! a tip mass and a tip rotary inertia, and one of four boundary conditions.
//!
//! Computed, in the beam's own consistent units (frequencies in rad/s):
//! - poles: natural frequencies ω > 0 (the rigid-body poles at 0 excluded), eq. 3.20-3.21
//!   generalized to all four boundary conditions;
//! - zeros: the non-collocated zeros of tip displacement / base torque (pinned-free, eq.
//!   3.16 NUM) or tip displacement / prescribed base rotation (clamped-free; the same NUM),
//!   as the positive real s of each ±s pair;
//! - collocated zeros: of base angle / base torque (pinned-free: the clamped-free natural
//!   frequencies) or base torque / base rotation (clamped-free: the pinned-free natural
//!   frequencies with the hub), on the imaginary axis, rad/s;
//! - mode shapes at the poles (displacement, slope, moment, shear).
//!
//! Point elements: across a point mass m the shear jumps by ω²m z, across a rotary
//! inertia J the moment jumps by −ω²J ψ (z = −w, ψ = dz/dx; from the variational
//! boundary terms), so the hub is the base torque's point of application: M(0⁺) = τ − ω²J_h ψ.
//!
//! The thesis's NUM/DEN formulas lose accuracy from the 5th zero (notes/errata.md); the
//! building blocks (`element`), the allocation-free determinant kernel (`kernel`) and the
//! certified search (`search`) avoid that. Mode shapes (`shapes`) use orthonormalized
//! marching, stable at any frequency.

mod element;
mod kernel;
mod search;
mod shapes;

pub use element::Element;
pub use shapes::{ModeShape, ShapePoint};

use element::{Chain, Scaled};
use kernel::Det;
use nalgebra::Complex;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Errors of the beam models (transfer matrices, tapers, assumed modes).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum BeamError {
    /// A beam needs at least one element.
    #[error("the beam has no elements; give at least one element or a taper")]
    NoElements,
    /// An element property is not finite and positive.
    #[error("element {index}: {field} must be finite and > 0 (got {value})")]
    InvalidElement {
        /// Element index, 0-based from the base.
        index: usize,
        /// The property's name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A hub or tip property is not finite and non-negative.
    #[error("{field} must be finite and >= 0 (got {value})")]
    InvalidPointElement {
        /// The property's name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A search range is not 0 <= from < to, finite.
    #[error("search range must satisfy 0 <= from < to, both finite (got from = {from}, to = {to})")]
    InvalidRange {
        /// Lower end given (rad/s).
        from: f64,
        /// Upper end given (rad/s).
        to: f64,
    },
    /// The root search could not prove that it bracketed every root.
    #[error(
        "could not certify the {kind} between {from:.6} and {to:.6} rad/s: the argument \
         principle counts {counted} roots but {bracketed} sign changes were found (a double \
         or near-double root?); try a slightly different range"
    )]
    Uncertified {
        /// What was searched for.
        kind: RootKind,
        /// Lower end of the interval where the counts disagree (rad/s).
        from: f64,
        /// Its upper end (rad/s).
        to: f64,
        /// Roots counted by the argument principle (−1 if the count failed).
        counted: i64,
        /// Sign changes found on the finest grid.
        bracketed: usize,
    },
    /// A taper or design parameter is out of its domain.
    #[error("{field}: {reason} (got {value})")]
    InvalidParameter {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The domain it violates.
        reason: &'static str,
    },
    /// No taper ratio in the allowed range gives the wanted first-zero/first-pole ratio.
    #[error(
        "zero/pole ratio {target} is out of reach: taper ratios R = A/B from {r_min} to {r_max} \
         give {min:.6} to {max:.6}"
    )]
    RatioOutOfReach {
        /// The wanted first-zero/first-pole ratio.
        target: f64,
        /// Smallest ratio the allowed taper ratios give.
        min: f64,
        /// Largest ratio they give.
        max: f64,
        /// Smallest taper ratio allowed.
        r_min: f64,
        /// Largest taper ratio allowed.
        r_max: f64,
    },
    /// A beam has no first pole or zero below the largest phase searched.
    #[error("no {kind} below phase {phase} (frequency {frequency} rad/s)")]
    NoFirstRoot {
        /// Poles or zeros.
        kind: RootKind,
        /// The largest total wave phase R√ω searched.
        phase: f64,
        /// The frequency at that phase [rad/s].
        frequency: f64,
    },
    /// The taper-ratio search of the normalized-zero design did not converge.
    #[error("taper ratio search did not converge (last R = {last})")]
    RatioSearchFailed {
        /// The last ratio A/B tried.
        last: f64,
    },
    /// The beam's assumed-modes mass matrix is not positive definite.
    #[error("the assumed-modes mass matrix is not positive definite")]
    ModalMassNotPositive,
    /// The assumed-modes model needs a uniform link.
    #[error(
        "the assumed-modes model needs a uniform link (element {index} differs from element 0)"
    )]
    NotUniform {
        /// The first element that differs, 0-based.
        index: usize,
    },
    /// A linear-algebra failure.
    #[error(transparent)]
    Linalg(#[from] crate::linalg::LinalgError),
}

/// Boundary conditions at base and tip (thesis Figure 3.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Boundary {
    /// Base pinned (w = 0, M = torque), tip free: the thesis's choice.
    PinnedFree,
    /// Base clamped (w = 0, slope prescribed), tip free.
    ClampedFree,
    /// Both ends pinned (Appendix D).
    PinnedPinned,
    /// Both ends free.
    FreeFree,
}

impl Boundary {
    /// The scenario name: "pinned-free", "clamped-free", "pinned-pinned", "free-free".
    pub fn name(self) -> &'static str {
        match self {
            Boundary::PinnedFree => "pinned-free",
            Boundary::ClampedFree => "clamped-free",
            Boundary::PinnedPinned => "pinned-pinned",
            Boundary::FreeFree => "free-free",
        }
    }

    /// Base free state components and tip zero components (0 = z, 1 = ψ, 2 = M, 3 = V).
    fn pole_sets(self) -> ((usize, usize), (usize, usize)) {
        match self {
            Boundary::PinnedFree => ((1, 3), (2, 3)),
            Boundary::ClampedFree => ((2, 3), (2, 3)),
            Boundary::PinnedPinned => ((1, 3), (0, 2)),
            Boundary::FreeFree => ((0, 1), (2, 3)),
        }
    }

    /// The frequency determinant det T[tip zeros, base free] (eq. 3.21 generalized).
    fn pole_det(self) -> Det {
        let (cols, rows) = self.pole_sets();
        Det::Minor2 { cols, rows }
    }
}

/// What a root search looks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RootKind {
    /// Natural frequencies ω (rad/s), poles at ±iω.
    Poles,
    /// Non-collocated zeros: real s > 0 (rad/s), zeros at ±s.
    Zeros,
    /// Collocated zeros ω (rad/s) on the imaginary axis.
    CollocatedZeros,
}

impl std::fmt::Display for RootKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            RootKind::Poles => "poles",
            RootKind::Zeros => "zeros",
            RootKind::CollocatedZeros => "collocated zeros",
        })
    }
}

/// The roots found in a range, with the proof's bookkeeping.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RootSet {
    /// What was searched for.
    pub kind: RootKind,
    /// Roots in rad/s, ascending (ω for poles and collocated zeros, s for zeros).
    pub roots: Vec<f64>,
    /// Lower end actually searched (rad/s): the requested one, or, when 0 was asked, the
    /// smallest frequency the search resolves (phase 0.05 where the determinant has a
    /// rigid-body root at 0, which this excludes; phase 0.001 otherwise).
    pub from: f64,
    /// Upper end searched (rad/s).
    pub to: f64,
    /// Number of roots found (= roots.len()), proved complete by the argument principle.
    pub count: usize,
    /// Roots of the determinant's continuation proved to lie near, but off, the searched
    /// axis, each counted once (a conjugate pair, e.g. zeros at s = ±iω, counts 2); they are
    /// not in `roots`.
    pub off_axis: usize,
    /// Function evaluations used.
    pub evaluations: usize,
}

/// Smallest phase searched (|β| summed over the beam) when the determinant has a
/// rigid-body root at 0 (pinned-free and free-free poles): 0.05, where that root's φ⁴ or
/// φ⁸ is still far above round-off; 1e-3 otherwise (a root there would need a tip mass
/// ~10¹² times the beam's).
const PHI_MIN_RIGID: f64 = 0.05;
const PHI_MIN: f64 = 1e-3;

/// A single flexible link as a transfer-matrix chain, validated and ready to search.
#[derive(Debug, Clone, PartialEq)]
pub struct Beam {
    elements: Vec<Element>,
    boundary: Boundary,
    hub_inertia: f64,
    tip_mass: f64,
    tip_inertia: f64,
    /// Σ l_i (μ_i/EI_i)^¼: phase φ = R √ω.
    phase_coefficient: f64,
    length: f64,
    ei_ref: f64,
    chain: Chain,
}

fn check_point(field: &'static str, value: f64) -> Result<f64, BeamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(BeamError::InvalidPointElement { field, value })
    }
}

impl Beam {
    /// A beam from its elements (base first) and boundary conditions, no point elements.
    pub fn new(elements: Vec<Element>, boundary: Boundary) -> Result<Beam, BeamError> {
        if elements.is_empty() {
            return Err(BeamError::NoElements);
        }
        for (index, el) in elements.iter().enumerate() {
            for (field, value) in [
                ("length", el.length),
                ("mass_per_length", el.mass_per_length),
                ("ei", el.ei),
            ] {
                if !(value.is_finite() && value > 0.0) {
                    return Err(BeamError::InvalidElement {
                        index,
                        field,
                        value,
                    });
                }
            }
        }
        let length: f64 = elements.iter().map(|e| e.length).sum();
        let ei_ref = elements.iter().fold(0.0f64, |m, e| m.max(e.ei));
        let r: Vec<f64> = elements
            .iter()
            .map(|e| e.length * (e.mass_per_length / e.ei).powf(0.25))
            .collect();
        let phase_coefficient: f64 = r.iter().sum();
        let scaled = elements
            .iter()
            .zip(&r)
            .map(|(e, ri)| Scaled {
                rho: ri / phase_coefficient,
                xi: e.length / length,
                e: e.ei / ei_ref,
            })
            .collect();
        let chain = Chain::new(scaled);
        Ok(Beam {
            elements,
            boundary,
            hub_inertia: 0.0,
            tip_mass: 0.0,
            tip_inertia: 0.0,
            phase_coefficient,
            length,
            ei_ref,
            chain,
        })
    }

    /// A uniform beam (length, μ, EI) split into `n` equal elements.
    pub fn uniform(
        length: f64,
        mass_per_length: f64,
        ei: f64,
        n: usize,
        boundary: Boundary,
    ) -> Result<Beam, BeamError> {
        let el = Element {
            length: length / n as f64,
            mass_per_length,
            ei,
        };
        Beam::new(vec![el; n], boundary)
    }

    /// The same beam with a hub rotary inertia, a tip mass and a tip rotary inertia (>= 0).
    pub fn with_point_elements(
        mut self,
        hub_inertia: f64,
        tip_mass: f64,
        tip_inertia: f64,
    ) -> Result<Beam, BeamError> {
        self.hub_inertia = check_point("hub_inertia", hub_inertia)?;
        self.tip_mass = check_point("tip_mass", tip_mass)?;
        self.tip_inertia = check_point("tip_inertia", tip_inertia)?;
        let r4 = self.phase_coefficient.powi(4);
        self.chain.hub = hub_inertia * self.length / (self.ei_ref * r4);
        self.chain.tip_mass = tip_mass * self.length.powi(3) / (self.ei_ref * r4);
        self.chain.tip_inertia = tip_inertia * self.length / (self.ei_ref * r4);
        Ok(self)
    }

    /// The elements, base first.
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }

    /// The boundary conditions.
    pub fn boundary(&self) -> Boundary {
        self.boundary
    }

    /// Hub rotary inertia, tip mass, tip rotary inertia.
    pub fn point_elements(&self) -> (f64, f64, f64) {
        (self.hub_inertia, self.tip_mass, self.tip_inertia)
    }

    /// Total length.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// R = Σ l_i (μ_i/EI_i)^¼ [s^½]: the total wave phase at ω (or s) is R·√ω.
    pub fn phase_coefficient(&self) -> f64 {
        self.phase_coefficient
    }

    fn det_for(&self, kind: RootKind) -> Option<(Det, bool)> {
        match (kind, self.boundary) {
            (RootKind::Poles, b) => Some((b.pole_det(), false)),
            (RootKind::Zeros, Boundary::PinnedFree | Boundary::ClampedFree) => {
                Some((Det::ZeroNum, true))
            }
            (RootKind::CollocatedZeros, Boundary::PinnedFree) => {
                Some((Boundary::ClampedFree.pole_det(), false))
            }
            (RootKind::CollocatedZeros, Boundary::ClampedFree) => {
                Some((Boundary::PinnedFree.pole_det(), false))
            }
            _ => None,
        }
    }

    /// The scaled characteristic function of a search at a frequency (rad/s): the pole
    /// determinant, NUM of eq. 3.16 at ω = −i·value, or the collocated-zero determinant,
    /// times a positive factor e^(−γ) that keeps it O(1). Its roots are the roots of the
    /// search; 0.0 for a kind the boundary conditions do not define.
    pub fn characteristic(&self, kind: RootKind, value: f64) -> f64 {
        match self.det_for(kind) {
            Some((det, zeros_axis)) => {
                let phi = self.phase_coefficient * value.abs().sqrt();
                kernel::scaled(&self.chain, det, zeros_axis, phi)
            }
            None => 0.0,
        }
    }

    /// Every root of one kind in [from, to] (rad/s), certified complete (module doc of
    /// `search`). Zeros of either kind are not defined here for a pinned-pinned or free-free
    /// beam: empty set.
    pub fn roots(&self, kind: RootKind, from: f64, to: f64) -> Result<RootSet, BeamError> {
        if !(from.is_finite() && to.is_finite() && from >= 0.0 && from < to) {
            return Err(BeamError::InvalidRange { from, to });
        }
        let r = self.phase_coefficient;
        let rigid = self.det_for(kind).is_some_and(|(d, _)| {
            d == Boundary::PinnedFree.pole_det() || d == Boundary::FreeFree.pole_det()
        });
        let lo = (r * from.sqrt()).max(if rigid { PHI_MIN_RIGID } else { PHI_MIN });
        let hi = r * to.sqrt();
        let eff_from = (lo / r).powi(2).max(from);
        let empty = |evaluations| RootSet {
            kind,
            roots: Vec::new(),
            from: eff_from,
            to,
            count: 0,
            off_axis: 0,
            evaluations,
        };
        let Some((det, zeros_axis)) = self.det_for(kind) else {
            return Ok(empty(0));
        };
        if hi <= lo {
            return Ok(empty(0));
        }
        let f = Searched {
            chain: &self.chain,
            det,
            zeros_axis,
        };
        let found = search::find(&f, lo, hi).map_err(|e| BeamError::Uncertified {
            kind,
            from: (e.lo / r).powi(2),
            to: (e.hi / r).powi(2),
            counted: e.counted,
            bracketed: e.bracketed,
        })?;
        let roots: Vec<f64> = found.roots.iter().map(|p| (p / r).powi(2)).collect();
        Ok(RootSet {
            kind,
            count: roots.len(),
            roots,
            from: eff_from,
            to,
            off_axis: found.off_axis,
            evaluations: found.evaluations,
        })
    }

    /// Natural frequencies ω (rad/s) in [from, to], rigid-body poles excluded.
    pub fn poles(&self, from: f64, to: f64) -> Result<RootSet, BeamError> {
        self.roots(RootKind::Poles, from, to)
    }

    /// Non-collocated zeros s (rad/s, each a ±s pair) in [from, to].
    pub fn zeros(&self, from: f64, to: f64) -> Result<RootSet, BeamError> {
        self.roots(RootKind::Zeros, from, to)
    }

    /// The overall transfer matrix (physical units, state (−w, ψ, M, V), eq. 3.15) at a real
    /// ω² (negative for real s: ω² = −s²), hub and tip point elements included. A plain
    /// product, as the thesis's BUILD computes it: for tests and small frequencies only.
    pub fn transfer_matrix(&self, omega_sq: f64) -> [[f64; 4]; 4] {
        let r4 = self.phase_coefficient.powi(4);
        let w4 = omega_sq * r4;
        let phi_mag = w4.abs().powf(0.25);
        let (l, e) = (self.length, self.ei_ref);
        // Physical = S⁻¹ · scaled · S with S = diag(1/L, 1, L/EI, L²/EI).
        let s = [1.0 / l, 1.0, l / e, l * l / e];
        let unscale = |m: [[f64; 4]; 4]| {
            let mut p = m;
            for (i, row) in p.iter_mut().enumerate() {
                for (j, x) in row.iter_mut().enumerate() {
                    *x *= s[j] / s[i];
                }
            }
            p
        };
        let c = &self.chain;
        let mut t = unscale(element::point_matrix(w4, 0.0, c.hub));
        for el in &c.elements {
            let n = element::pieces(el, phi_mag);
            let b = unscale(element::element_matrix(w4, el, n));
            for _ in 0..n {
                t = element::matmul4(&b, &t);
            }
        }
        element::matmul4(
            &unscale(element::point_matrix(w4, c.tip_mass, c.tip_inertia)),
            &t,
        )
    }

    /// The mode shape at a natural frequency ω (rad/s): states at every element end and at
    /// `interior` equally spaced points inside each element (see [`ModeShape`]).
    pub fn mode_shape(&self, omega: f64, interior: usize) -> Result<ModeShape, BeamError> {
        if !(omega.is_finite() && omega > 0.0) {
            return Err(BeamError::InvalidParameter {
                field: "omega",
                value: omega,
                reason: "a natural frequency must be finite and > 0",
            });
        }
        let (cols, rows) = self.boundary.pole_sets();
        let phi = self.phase_coefficient * omega.sqrt();
        let scale = [
            self.length,
            1.0,
            self.ei_ref / self.length,
            self.ei_ref / self.length.powi(2),
        ];
        Ok(shapes::mode_shape(
            &self.chain,
            &self.elements,
            shapes::Setup {
                omega,
                phi,
                cols,
                rows,
                scale,
            },
            interior,
        ))
    }

    /// Mode shapes at each root of a pole set.
    pub fn mode_shapes(
        &self,
        poles: &RootSet,
        interior: usize,
    ) -> Result<Vec<ModeShape>, BeamError> {
        poles
            .roots
            .iter()
            .map(|&w| self.mode_shape(w, interior))
            .collect()
    }
}

struct Searched<'a> {
    chain: &'a Chain,
    det: Det,
    zeros_axis: bool,
}

impl search::PhaseFunction for Searched<'_> {
    fn real(&self, phi: f64) -> f64 {
        kernel::scaled(self.chain, self.det, self.zeros_axis, phi)
    }
    fn complex(&self, phi: Complex<f64>) -> Complex<f64> {
        kernel::scaled(self.chain, self.det, self.zeros_axis, phi)
    }
}
