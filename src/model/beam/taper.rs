//! Linearly tapered links for the transfer-matrix model (Girvin 1992, sections 4.3-4.4,
//! Appendix C), in any consistent units (the thesis: in, lb, s, with the weight density
//! 9.55e-2 lb/in³ used as a mass density, notes/errata.md).
//!
//! - Linear taper in the plane of bending: width w(x) = A + (B − A)x/L, height H constant,
//!   I = H w³/12, mass per length = density·w·H; discretized by Method 1 ([`Discretization::Equal`],
//!   Table 4.3: equal elements, end elements at the end widths, interior ones at their
//!   midpoint widths) or Method 2 ([`Discretization::HalfEnd`], Table 4.4: end elements of
//!   length L/(2(NE−1)) at the end widths, interior ones L/(NE−1) at midpoint widths).
//! - Mass moment of inertia about the base axis, eq. 4.3 / C.9 with the missing factor L:
//!   I_y = ρ H L/48 (A³ + A²B + AB² + B³ + 4AL² + 12BL²) = ∫ ρHw (x² + w²/12) dx.
//! - The constant-I_y family (given A, the cubic in B), the height for a wanted I_y, and
//!   the normalized-zero design of section 4.4.1: the taper ratio R = A/B whose first
//!   zero / first pole ratio is the wanted one, then the size that puts the first pole
//!   where asked, then H for the wanted I_y (Table 4.10).

use crate::model::beam::brent::brent;
use crate::model::beam::tmm::{Beam, BeamError, Boundary, Element, RootKind};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, Ordering};

/// How a linear taper is cut into uniform elements.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Discretization {
    /// Method 1: NE equal elements; end elements at widths A and B, others at midpoints.
    Equal,
    /// Method 2: half-length end elements at widths A and B, others at midpoints.
    HalfEnd,
}

/// A link whose width tapers linearly from `base_width` (A) to `tip_width` (B).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinearTaper {
    /// Length L.
    pub length: f64,
    /// Width at the base, A (in the plane of bending).
    pub base_width: f64,
    /// Width at the tip, B.
    pub tip_width: f64,
    /// Height H (out of the plane, constant).
    pub height: f64,
    /// Young's modulus E.
    pub youngs_modulus: f64,
    /// Mass per unit volume ρ.
    pub density: f64,
}

fn positive(field: &'static str, value: f64) -> Result<f64, BeamError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(BeamError::InvalidParameter {
            field,
            value,
            reason: "must be finite and > 0",
        })
    }
}

impl LinearTaper {
    /// Checks that every field is finite and positive.
    pub fn validate(&self) -> Result<(), BeamError> {
        positive("length", self.length)?;
        positive("base_width", self.base_width)?;
        positive("tip_width", self.tip_width)?;
        positive("height", self.height)?;
        positive("youngs_modulus", self.youngs_modulus)?;
        positive("density", self.density)?;
        Ok(())
    }

    /// Width at distance x from the base.
    pub fn width_at(&self, x: f64) -> f64 {
        self.base_width + (self.tip_width - self.base_width) * x / self.length
    }

    /// A uniform element of this section with width w and length l.
    fn element(&self, length: f64, w: f64) -> Element {
        Element {
            length,
            mass_per_length: self.density * w * self.height,
            ei: self.youngs_modulus * self.height * w.powi(3) / 12.0,
        }
    }

    /// The element chain, base first (Method 2 needs n >= 2; n = 1 of Method 1 is one
    /// element at the mean width). A count too large to allocate is an error, not an abort
    /// (callers bound it first: `limits.elements`).
    pub fn elements(&self, n: usize, method: Discretization) -> Result<Vec<Element>, BeamError> {
        self.validate()?;
        let l = self.length;
        if n == 0 || (method == Discretization::HalfEnd && n == 1) {
            return Err(BeamError::InvalidParameter {
                field: "elements",
                value: n as f64,
                reason: "need at least 1 element (2 for half-end)",
            });
        }
        let mut out = Vec::new();
        out.try_reserve_exact(n)
            .map_err(|_| BeamError::InvalidParameter {
                field: "elements",
                value: n as f64,
                reason: "too many elements to hold in memory",
            })?;
        match (method, n) {
            (Discretization::Equal, 1) => out.push(self.element(l, self.width_at(0.5 * l))),
            (Discretization::Equal, n) => {
                let h = l / n as f64;
                out.extend((0..n).map(|k| {
                    let w = match k {
                        0 => self.base_width,
                        k if k == n - 1 => self.tip_width,
                        k => self.width_at((k as f64 + 0.5) * h),
                    };
                    self.element(h, w)
                }));
            }
            (Discretization::HalfEnd, n) => {
                let h = l / (n - 1) as f64;
                out.extend((0..n).map(|k| match k {
                    0 => self.element(0.5 * h, self.base_width),
                    k if k == n - 1 => self.element(0.5 * h, self.tip_width),
                    k => self.element(h, self.width_at(k as f64 * h)),
                }));
            }
        }
        Ok(out)
    }

    /// The discretized beam with the given boundary conditions.
    pub fn beam(
        &self,
        n: usize,
        method: Discretization,
        boundary: Boundary,
    ) -> Result<Beam, BeamError> {
        Beam::new(self.elements(n, method)?, boundary)
    }

    /// Mass moment of inertia about the base axis (corrected eq. 4.3 / C.9).
    pub fn base_inertia(&self) -> f64 {
        base_inertia(
            self.length,
            self.base_width,
            self.tip_width,
            self.height,
            self.density,
        )
    }
}

/// I_y = ρ H L/48 (A³ + A²B + AB² + B³ + 4AL² + 12BL²): a linear taper's mass moment of
/// inertia about the base axis, in mass·length².
pub fn base_inertia(
    length: f64,
    base_width: f64,
    tip_width: f64,
    height: f64,
    density: f64,
) -> f64 {
    let (a, b, l) = (base_width, tip_width, length);
    density * height * l / 48.0
        * (a.powi(3) + a * a * b + a * b * b + b.powi(3) + 4.0 * a * l * l + 12.0 * b * l * l)
}

/// The tip width B that gives base inertia `iy` with base width A (Table 4.5): the real root
/// of B³ + A B² + (A² + 12L²) B + A³ + 4AL² − 48 I_y/(ρHL) = 0, which is increasing in B.
/// Error if even B → 0 gives more than `iy`.
pub fn tip_width_for_inertia(
    iy: f64,
    length: f64,
    base_width: f64,
    height: f64,
    density: f64,
) -> Result<f64, BeamError> {
    for (f, v) in [
        ("iy", iy),
        ("length", length),
        ("base_width", base_width),
        ("height", height),
    ] {
        positive(f, v)?;
    }
    positive("density", density)?;
    let (a, l) = (base_width, length);
    let c0 = a.powi(3) + 4.0 * a * l * l - 48.0 * iy / (density * height * l);
    if c0 >= 0.0 {
        return Err(BeamError::InvalidParameter {
            field: "iy",
            value: iy,
            reason: "too small for this base width: it needs a tip width <= 0",
        });
    }
    let p = |b: f64| ((b + a) * b + a * a + 12.0 * l * l) * b + c0;
    // p(0) < 0 and p is increasing: bracket by doubling, then Newton safeguarded by bisection.
    let (mut lo, mut hi) = (0.0, a.max(1e-300));
    while p(hi) < 0.0 {
        lo = hi;
        hi *= 2.0;
    }
    let mut b = 0.5 * (lo + hi);
    for _ in 0..200 {
        let v = p(b);
        if v == 0.0 {
            break;
        }
        if v < 0.0 {
            lo = b;
        } else {
            hi = b;
        }
        if hi - lo <= 4.0 * f64::EPSILON * hi {
            break;
        }
        let nb = b - v / (3.0 * b * b + 2.0 * a * b + a * a + 12.0 * l * l);
        b = if nb > lo && nb < hi {
            nb
        } else {
            0.5 * (lo + hi)
        };
    }
    finite("tip width", b)
}

/// The height H that gives base inertia `iy` (I_y is proportional to H).
pub fn height_for_inertia(
    iy: f64,
    length: f64,
    base_width: f64,
    tip_width: f64,
    density: f64,
) -> Result<f64, BeamError> {
    positive("iy", iy)?;
    let per_height = base_inertia(length, base_width, tip_width, 1.0, density);
    positive("base inertia per unit height", per_height)?;
    positive("height", iy / per_height)
}

/// First root of a kind (rad/s), searching outward from the rigid-body range (phases 8,
/// 16, … 256: every link's first pole and zero lies far below; the last search is ~0.1 %
/// of the default `limits.root_intervals`).
pub fn first_root(beam: &Beam, kind: RootKind) -> Result<f64, BeamError> {
    first_root_with_cancel(beam, kind, &AtomicBool::new(false))
}

/// [`first_root`], stopping with [`BeamError::Cancelled`] soon after `cancel` is set.
pub fn first_root_with_cancel(
    beam: &Beam,
    kind: RootKind,
    cancel: &AtomicBool,
) -> Result<f64, BeamError> {
    let r = beam.phase_coefficient();
    let mut phi = 8.0;
    for _ in 0..6 {
        let set = beam.roots_with_cancel(kind, 0.0, (phi / r).powi(2), cancel)?;
        if let Some(&x) = set.roots.first() {
            return Ok(x);
        }
        phi *= 2.0;
    }
    Err(BeamError::NoFirstRoot {
        kind,
        phase: phi,
        frequency: (phi / r).powi(2),
    })
}

/// First zero and first pole (rad/s) of a pinned-free taper, and their ratio z1/p1.
pub fn first_zero_pole(
    taper: &LinearTaper,
    n: usize,
    method: Discretization,
) -> Result<(f64, f64, f64), BeamError> {
    first_zero_pole_with_cancel(taper, n, method, &AtomicBool::new(false))
}

/// [`first_zero_pole`], stopping with [`BeamError::Cancelled`] soon after `cancel` is set;
/// every value finite (else [`BeamError::NonFinite`]).
pub fn first_zero_pole_with_cancel(
    taper: &LinearTaper,
    n: usize,
    method: Discretization,
    cancel: &AtomicBool,
) -> Result<(f64, f64, f64), BeamError> {
    let beam = taper.beam(n, method, Boundary::PinnedFree)?;
    let z1 = first_root_with_cancel(&beam, RootKind::Zeros, cancel)?;
    let p1 = first_root_with_cancel(&beam, RootKind::Poles, cancel)?;
    let q = z1 / p1;
    finite("z1/p1", q)?;
    Ok((z1, p1, q))
}

/// `Ok(v)` when finite, else [`BeamError::NonFinite`].
fn finite(what: &'static str, value: f64) -> Result<f64, BeamError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(BeamError::NonFinite { what, value })
    }
}

/// What the normalized-zero design (section 4.4.1) must achieve, and with what.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DesignSpec {
    /// Wanted first zero / first pole ratio (Table 4.6's "normalized zero").
    pub zero_pole_ratio: f64,
    /// Wanted first pole p1 (rad/s).
    pub first_pole: f64,
    /// Wanted base inertia I_y.
    pub base_inertia: f64,
    /// Link length L.
    pub length: f64,
    /// Young's modulus E.
    pub youngs_modulus: f64,
    /// Mass per unit volume ρ.
    pub density: f64,
    /// Elements of the model (Tables 4.5-4.10: 20).
    pub elements: usize,
    /// Discretization (Tables 4.5-4.10: half-end).
    pub discretization: Discretization,
    /// Smallest taper ratio allowed (the thesis: 1, a link no wider at the tip).
    pub r_min: f64,
    /// Largest taper ratio allowed.
    pub r_max: f64,
}

/// A link designed by [`design_for_zero_ratio`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TaperDesign {
    /// The link.
    pub taper: LinearTaper,
    /// Taper ratio R = A/B.
    pub ratio: f64,
    /// Its first pole (rad/s).
    pub first_pole: f64,
    /// Its first zero (rad/s).
    pub first_zero: f64,
    /// Its base inertia I_y.
    pub base_inertia: f64,
    /// A > H: wider at the base than tall, so the thesis's assumption of a link stiff out
    /// of the plane no longer holds.
    pub width_exceeds_height: bool,
}

/// Normalized-zero design (section 4.4.1): the taper ratio R in [r_min, r_max] whose
/// z1/p1 is `spec.zero_pole_ratio` (z1/p1 depends on R only), the widths (A, B) = (R·B, B)
/// that put p1 at `spec.first_pole` (frequencies scale with the widths), and the height
/// that gives `spec.base_inertia` (H moves neither poles nor zeros, Table 4.10).
pub fn design_for_zero_ratio(spec: &DesignSpec) -> Result<TaperDesign, BeamError> {
    design_for_zero_ratio_with_cancel(spec, &AtomicBool::new(false))
}

/// [`design_for_zero_ratio`], stopping with [`BeamError::Cancelled`] soon after `cancel` is
/// set (polled by every root search and between the ratio iterations); every number of
/// the design finite (else [`BeamError::NonFinite`]).
pub fn design_for_zero_ratio_with_cancel(
    spec: &DesignSpec,
    cancel: &AtomicBool,
) -> Result<TaperDesign, BeamError> {
    positive("zero_pole_ratio", spec.zero_pole_ratio)?;
    positive("first_pole", spec.first_pole)?;
    positive("r_min", spec.r_min)?;
    if !(spec.r_max.is_finite() && spec.r_max > spec.r_min) {
        return Err(BeamError::InvalidParameter {
            field: "r_max",
            value: spec.r_max,
            reason: "must be finite and > r_min",
        });
    }
    let shape = |r: f64| LinearTaper {
        length: spec.length,
        base_width: r,
        tip_width: 1.0,
        height: 1.0,
        youngs_modulus: spec.youngs_modulus,
        density: spec.density,
    };
    let ratio_at = |r: f64| {
        if cancel.load(Ordering::Relaxed) {
            return Err(BeamError::Cancelled);
        }
        first_zero_pole_with_cancel(&shape(r), spec.elements, spec.discretization, cancel)
    };
    let (f_lo, f_hi) = (ratio_at(spec.r_min)?.2, ratio_at(spec.r_max)?.2);
    let target = spec.zero_pole_ratio;
    let (min, max) = (f_lo.min(f_hi), f_lo.max(f_hi));
    if !(min..=max).contains(&target) {
        return Err(BeamError::RatioOutOfReach {
            target,
            min,
            max,
            r_min: spec.r_min,
            r_max: spec.r_max,
        });
    }
    // z1/p1 − target has a sign change on [r_min, r_max] (checked above, end values
    // reused); found to 1e-13 in R (abs_tol), by Brent's method.
    let mut failure = None;
    let g = |r: f64| match ratio_at(r) {
        Ok((_, _, q)) => q - target,
        Err(e) => {
            failure = Some(e);
            f64::NAN
        }
    };
    let found = brent(
        g,
        [spec.r_min, spec.r_max],
        [f_lo - target, f_hi - target],
        1e-13,
        200,
    );
    if let Some(e) = failure {
        return Err(e);
    }
    if !found.converged {
        return Err(BeamError::RatioSearchFailed { last: found.x });
    }
    let r = found.x;
    let (_, p_ref, _) = ratio_at(r)?;
    let b = spec.first_pole / p_ref;
    let mut taper = shape(r);
    taper.base_width = r * b;
    taper.tip_width = b;
    taper.height = height_for_inertia(spec.base_inertia, spec.length, r * b, b, spec.density)?;
    let (z1, p1, _) =
        first_zero_pole_with_cancel(&taper, spec.elements, spec.discretization, cancel)?;
    for (what, v) in [
        ("base width", taper.base_width),
        ("tip width", taper.tip_width),
        ("height", taper.height),
        ("base inertia", taper.base_inertia()),
    ] {
        finite(what, v)?;
    }
    Ok(TaperDesign {
        ratio: r,
        first_pole: p1,
        first_zero: z1,
        base_inertia: taper.base_inertia(),
        width_exceeds_height: taper.base_width > taper.height,
        taper,
    })
}
