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
mod error;
mod kernel;
mod search;
mod shapes;

pub use element::Element;
pub use error::BeamError;
pub use shapes::{ModeShape, ShapePoint};

use element::{Chain, Scaled};
use kernel::Det;
use nalgebra::Complex;
use serde::{Deserialize, Serialize};
use std::sync::atomic::AtomicBool;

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

/// Highest phase whose frequency (φ/R)² a beam must represent in f64 to be accepted: 512,
/// past the default search (10.5π) and any first-root search of the taper design (256).
const PHI_CHECKED: f64 = 512.0;

/// Largest magnitude (and inverse of the smallest) a scaled kernel factor may have, so
/// that products of two of them, times the piece counts' powers (n⁵ ≤ 1e45) and a
/// propagated vector (kept within 2^±100), stay inside f64 range.
const KERNEL_RANGE: f64 = 1e100;

/// A flag that is never set, for the searches that cannot be cancelled.
static NEVER: AtomicBool = AtomicBool::new(false);

/// `Ok(value)` when finite, > 0 and, if `bounded`, within [1/KERNEL_RANGE, KERNEL_RANGE].
fn representable(what: impl Fn() -> String, value: f64, bounded: bool) -> Result<f64, BeamError> {
    let ok = value.is_finite()
        && value > 0.0
        && value >= f64::MIN_POSITIVE
        && (!bounded || (1.0 / KERNEL_RANGE..=KERNEL_RANGE).contains(&value));
    if ok {
        Ok(value)
    } else {
        Err(BeamError::OutOfRange {
            what: what(),
            value,
        })
    }
}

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
        let length = representable(
            || "the beam's length".into(),
            elements.iter().map(|e| e.length).sum(),
            false,
        )?;
        let ei_ref = elements.iter().fold(0.0f64, |m, e| m.max(e.ei));
        let mut r = Vec::new();
        r.try_reserve_exact(elements.len())
            .map_err(|_| BeamError::InvalidParameter {
                field: "elements",
                value: elements.len() as f64,
                reason: "too many elements to hold in memory",
            })?;
        for (i, e) in elements.iter().enumerate() {
            let ri = e.length * (e.mass_per_length / e.ei).powf(0.25);
            r.push(representable(
                || format!("element {i}: its wave-phase coefficient l (mu/EI)^(1/4)"),
                ri,
                false,
            )?);
        }
        let phase_coefficient = representable(
            || "the wave-phase coefficient R = sum of l (mu/EI)^(1/4)".into(),
            r.iter().sum(),
            false,
        )?;
        // Frequencies are (φ/R)² and ω² enters as (φ/R)⁴·R⁴: every one of the searched
        // phases must map to a normal, finite frequency, and R⁴ must be representable.
        representable(
            || "R^4 (R = the wave-phase coefficient)".into(),
            phase_coefficient.powi(4),
            false,
        )?;
        for phi in [PHI_MIN, PHI_CHECKED] {
            representable(
                || format!("the frequency (phi/R)^2 at phase {phi:e}"),
                (phi / phase_coefficient).powi(2),
                false,
            )?;
        }
        let scaled: Vec<Scaled> = elements
            .iter()
            .zip(&r)
            .map(|(e, ri)| Scaled {
                rho: ri / phase_coefficient,
                xi: e.length / length,
                e: e.ei / ei_ref,
            })
            .collect();
        for (i, el) in scaled.iter().enumerate() {
            // The kernel's similarity factors are e/ξ³ … ξ³/e (element::Similarity).
            for (what, v) in [
                ("length fraction l/L", el.xi),
                ("stiffness ratio EI/EI_max", el.e),
                ("factor EI/(EI_max (l/L)^3)", el.e / el.xi.powi(3)),
            ] {
                representable(|| format!("element {i}: its {what}"), v, true)?;
            }
        }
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
        let (r4, length, ei_ref) = (self.phase_coefficient.powi(4), self.length, self.ei_ref);
        let scaled = |field: &'static str, value: f64, length_power: i32| {
            let v = value * (length.powi(length_power) / ei_ref) / r4;
            if v.is_finite() && v <= KERNEL_RANGE {
                Ok(v)
            } else {
                Err(BeamError::OutOfRange {
                    what: format!("{field} scaled by L^{length_power}/(EI R^4)"),
                    value: v,
                })
            }
        };
        self.chain.hub = scaled("hub_inertia", hub_inertia, 1)?;
        self.chain.tip_mass = scaled("tip_mass", tip_mass, 3)?;
        self.chain.tip_inertia = scaled("tip_inertia", tip_inertia, 1)?;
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

    /// The phase interval [lo, hi] a search of `kind` over [from, to] (rad/s) scans, or None
    /// when it scans nothing (a kind the boundary conditions do not define, or a range
    /// below the smallest phase searched). `from`, `to` as checked by [`Beam::roots`].
    fn phases(&self, kind: RootKind, from: f64, to: f64) -> Option<(Det, bool, f64, f64)> {
        let (det, zeros_axis) = self.det_for(kind)?;
        let hi = self.phase_coefficient * to.sqrt();
        let lo = self.lowest_phase(kind, from);
        (hi > lo).then_some((det, zeros_axis, lo, hi))
    }

    /// The phase a search of `kind` from `from` (rad/s) starts at: R√from, raised to the
    /// smallest phase searched (module constants).
    fn lowest_phase(&self, kind: RootKind, from: f64) -> f64 {
        let rigid = self.det_for(kind).is_some_and(|(d, _)| {
            d == Boundary::PinnedFree.pole_det() || d == Boundary::FreeFree.pole_det()
        });
        (self.phase_coefficient * from.sqrt()).max(if rigid { PHI_MIN_RIGID } else { PHI_MIN })
    }

    /// The work of [`Beam::roots`] over [from, to] (rad/s), in root-search intervals (the
    /// unit of `limits.root_intervals`): the intervals of the search's scan grid (0.5 rad
    /// of wave phase each, about six per root), each counted once for every element piece
    /// the determinant is marched through there (every element, cut into pieces of at most
    /// 1 rad of phase: NE + φ pieces at most at phase φ). Known before the search starts;
    /// the search's cost is proportional to it. 0 when nothing is scanned; inf or NaN for a
    /// range that is not 0 <= from < to, finite.
    pub fn search_work(&self, kind: RootKind, from: f64, to: f64) -> f64 {
        if !(from.is_finite() && to.is_finite() && from >= 0.0 && from < to) {
            return f64::INFINITY;
        }
        match self.phases(kind, from, to) {
            None => 0.0,
            Some((_, _, lo, hi)) => {
                (search::scan_intervals(lo, hi) + 1.0)
                    * (self.elements.len() as f64 + 0.5 * (lo + hi))
            }
        }
    }

    /// Every root of one kind in [from, to] (rad/s), certified complete (module doc of
    /// `search`). Zeros of either kind are not defined here for a pinned-pinned or free-free
    /// beam: empty set. Not cancellable: see [`Beam::roots_with_cancel`].
    pub fn roots(&self, kind: RootKind, from: f64, to: f64) -> Result<RootSet, BeamError> {
        self.roots_with_cancel(kind, from, to, &NEVER)
    }

    /// [`Beam::roots`], stopping with [`BeamError::Cancelled`] soon after `cancel` is set
    /// (polled before every evaluation of the determinant). A range whose
    /// [`Beam::search_work`] exceeds 2^53 intervals is refused before any work.
    pub fn roots_with_cancel(
        &self,
        kind: RootKind,
        from: f64,
        to: f64,
        cancel: &AtomicBool,
    ) -> Result<RootSet, BeamError> {
        if !(from.is_finite() && to.is_finite() && from >= 0.0 && from < to) {
            return Err(BeamError::InvalidRange { from, to });
        }
        let work = self.search_work(kind, from, to);
        if work.is_nan() || work > crate::limits::MAX_LIMIT as f64 {
            return Err(BeamError::TooMuchWork {
                kind,
                from,
                to,
                work,
            });
        }
        let r = self.phase_coefficient;
        let eff_from = (self.lowest_phase(kind, from) / r).powi(2).max(from);
        let Some((det, zeros_axis, lo, hi)) = self.phases(kind, from, to) else {
            // Nothing scanned: the range lies below the smallest phase searched (reported
            // as the empty range [to, to]) or the kind is not defined here.
            return Ok(RootSet {
                kind,
                roots: Vec::new(),
                from: eff_from.min(to),
                to,
                count: 0,
                off_axis: 0,
                evaluations: 0,
            });
        };
        let f = Searched {
            chain: &self.chain,
            det,
            zeros_axis,
        };
        let found = search::find(&f, lo, hi, cancel).map_err(|e| match e {
            search::SearchError::Cancelled => BeamError::Cancelled,
            search::SearchError::Uncertified(e) => BeamError::Uncertified {
                kind,
                from: (e.lo / r).powi(2),
                to: (e.hi / r).powi(2),
                counted: e.counted,
                bracketed: e.bracketed,
            },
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
