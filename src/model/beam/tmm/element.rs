//! The numerical building blocks of the transfer-matrix beam: Girvin (1992) eq. 3.4 in
//! nondimensional, overflow-free form; the two determinants the searches need are
//! evaluated from these in [`super::kernel`].
//!
//! State vector (thesis eq. 3.3) u = (z, ψ, M, V) with z = −w, ψ = dz/dx, M = EI dψ/dx,
//! V = dM/dx, dV/dx = μω²z. It is scaled by the whole beam's length L and a reference
//! stiffness EI_ref: (z/L, ψ, M·L/EI_ref, V·L²/EI_ref), which makes every matrix entry a
//! dimensionless function of ξ = l/L, e = EI/EI_ref and β⁴ = μω²l⁴/EI.
//!
//! Frequencies enter through the *phase* φ = R·√|ω| with R = Σ l_i (μ_i/EI_i)^¼, so that
//! element i has |β_i| = ρ_i |φ| with ρ_i = l_i (μ_i/EI_i)^¼ / R (Σ ρ_i = 1). Poles use
//! ω² = (φ/R)⁴, real-axis zeros use ω² = −s² = −(φ/R)⁴; complex φ is used only by the
//! argument-principle certificate of the root search.
//!
//! The errata's cure for the thesis's loss of accuracy is applied throughout:
//! - every element is split into pieces with |β| ≤ 1 (exact for a uniform element) and
//!   C0..C3 are summed from their power series in β⁴ (real for real ω², no cancellation);
//! - the 3×3 zero minor NUM is the (1,2) entry of the product in reversed order
//!   (det B = 1 and B⁻¹ = D B D, D = diag(1, −1, 1, −1)), computed as one vector product;
//! - 2×2 minors are propagated as 6-vectors through the second compound matrices
//!   (Cauchy-Binet), so no product of growing terms is ever subtracted;
//! - vectors are rescaled by exact powers of two, and the result is multiplied by the
//!   smooth factor e^(−γ(φ)) (γ = the total growth rate), so values stay O(1) and continuous.
//!
//! The physical [`Element`] and the kernel's per-element factors ([`Similarity`]) are
//! defined here too: `kernel` and `shapes` build on this module, which imports neither.

use nalgebra::Complex;
use serde::{Deserialize, Serialize};
use std::ops::{Add, Mul, Neg, Sub};

/// One uniform Euler-Bernoulli element: length, mass per length μ, bending stiffness EI
/// (any consistent units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Element {
    /// Length l.
    pub length: f64,
    /// Mass per unit length μ.
    pub mass_per_length: f64,
    /// Bending stiffness E·I.
    pub ei: f64,
}

/// A real or complex number as the kernel needs it.
pub(crate) trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
{
    /// The real number x.
    fn real(x: f64) -> Self;
    /// Real part.
    fn re(self) -> f64;
    /// Imaginary part (0 for reals).
    fn im(self) -> f64;
    /// A cheap norm, |re| + |im|.
    fn mag(self) -> f64 {
        self.re().abs() + self.im().abs()
    }
}

impl Scalar for f64 {
    fn real(x: f64) -> f64 {
        x
    }
    fn re(self) -> f64 {
        self
    }
    fn im(self) -> f64 {
        0.0
    }
}

impl Scalar for Complex<f64> {
    fn real(x: f64) -> Self {
        Complex::new(x, 0.0)
    }
    fn re(self) -> f64 {
        self.re
    }
    fn im(self) -> f64 {
        self.im
    }
}

/// One beam element in scaled form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Scaled {
    /// Phase fraction ρ = l (μ/EI)^¼ / R.
    pub rho: f64,
    /// Length fraction ξ = l / L.
    pub xi: f64,
    /// Stiffness ratio e = EI / EI_ref.
    pub e: f64,
}

/// The whole chain: hub rotary inertia, beam elements (base first), tip mass and inertia.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Chain {
    /// Beam elements, base first.
    pub elements: Vec<Scaled>,
    /// Their frequency-independent kernel factors, one per element (see [`Chain::new`]).
    pub similarity: Vec<Similarity>,
    /// Hub inertia J_h·L/(EI_ref R⁴): M jumps by −ω²J_h ψ across the hub.
    pub hub: f64,
    /// Tip mass m·L³/(EI_ref R⁴): V jumps by +ω²m z.
    pub tip_mass: f64,
    /// Tip rotary inertia J_t·L/(EI_ref R⁴).
    pub tip_inertia: f64,
}

impl Chain {
    /// A chain of scaled elements without point elements; precomputes each element's
    /// [`Similarity`] for the determinant kernel.
    pub(crate) fn new(elements: Vec<Scaled>) -> Chain {
        let similarity = elements.iter().map(Similarity::new).collect();
        Chain {
            elements,
            similarity,
            hub: 0.0,
            tip_mass: 0.0,
            tip_inertia: 0.0,
        }
    }
}

/// Frequency-independent factors of one element for the determinant kernel (for one piece;
/// n pieces scale by n^i): B = Λ B̂ Λ⁻¹ and C(B) = G Ĉ G⁻¹ (see [`super::kernel`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Similarity {
    /// ρ⁴ of the whole element: the piece has x = ω²R⁴ ρ⁴ / n⁴.
    rho4: f64,
    /// Λ = diag(1, 1/ξ, e/ξ², e/ξ³) of the whole element.
    d: [f64; 4],
    /// Λ⁻¹ (G = diag(Λ_i Λ_j) and G⁻¹ are formed from these when needed: 9 numbers per
    /// element keep long chains cache-friendly).
    d_inv: [f64; 4],
}

impl Similarity {
    /// The factors of one scaled element.
    pub(crate) fn new(el: &Scaled) -> Similarity {
        let (xi, e) = (el.xi, el.e);
        Similarity {
            rho4: el.rho.powi(4),
            d: [1.0, 1.0 / xi, e / (xi * xi), e / (xi * xi * xi)],
            d_inv: [1.0, xi, xi * xi / e, xi * xi * xi / e],
        }
    }

    /// Λ and Λ⁻¹ of one of `n` equal pieces: Λ_i(n) = Λ_i · n^i.
    pub(crate) fn d_pieces(&self, n: usize) -> ([f64; 4], [f64; 4]) {
        if n == 1 {
            return (self.d, self.d_inv);
        }
        let p = powers(n);
        (
            std::array::from_fn(|i| self.d[i] * p[i]),
            std::array::from_fn(|i| self.d_inv[i] / p[i]),
        )
    }

    /// G = diag(Λ_i Λ_j) over [`PAIRS`] and G⁻¹ of one of `n` equal pieces:
    /// G_(i,j)(n) = G_(i,j) · n^(i+j).
    pub(crate) fn g_pieces(&self, n: usize) -> ([f64; 6], [f64; 6]) {
        let (d, d_inv) = (&self.d, &self.d_inv);
        let g = PAIRS.map(|(i, j)| d[i] * d[j]);
        let g_inv = PAIRS.map(|(i, j)| d_inv[i] * d_inv[j]);
        if n == 1 {
            return (g, g_inv);
        }
        let p = powers(n);
        (
            std::array::from_fn(|k| g[k] * p[PAIRS[k].0 + PAIRS[k].1]),
            std::array::from_fn(|k| g_inv[k] / p[PAIRS[k].0 + PAIRS[k].1]),
        )
    }

    /// x = β⁴ of one of `n` pieces at w4 = ω²R⁴.
    pub(crate) fn x<T: Scalar>(&self, w4: T, n: usize) -> T {
        if n == 1 {
            w4 * self.rho4
        } else {
            let nf = n as f64;
            w4 * (self.rho4 / (nf * nf * nf * nf))
        }
    }
}

/// 1, n, …, n⁵.
fn powers(n: usize) -> [f64; 6] {
    let nf = n as f64;
    let mut p = [1.0; 6];
    for k in 1..6 {
        p[k] = p[k - 1] * nf;
    }
    p
}

/// Inverse factorials 1/n!, n = 0..=27.
const INV_FACT: [f64; 28] = {
    let mut t = [1.0; 28];
    let mut n = 1;
    while n < 28 {
        t[n] = t[n - 1] / n as f64;
        n += 1;
    }
    t
};

/// C0..C3 of eq. 3.5-3.8 from C_j = Σ_k x^k/(4k+j)!, x = β⁴, for |x| ≤ 1.
pub(crate) fn series<T: Scalar>(x: T) -> [T; 4] {
    let m = x.mag();
    // Highest power needed so that the first omitted term is below 1e-18 of the first.
    let kmax = if m < 1e-17 {
        0
    } else if m < 1e-7 {
        1
    } else if m < 5e-4 {
        2
    } else if m < 1e-2 {
        3
    } else {
        5
    };
    let mut c = [T::real(0.0); 4];
    for (j, cj) in c.iter_mut().enumerate() {
        let mut acc = T::real(INV_FACT[4 * kmax + j]);
        for k in (0..kmax).rev() {
            acc = acc * x + T::real(INV_FACT[4 * k + j]);
        }
        *cj = acc;
    }
    c
}

/// Number of pieces that element `el` is split into at phase magnitude |φ| (|β| ≤ 1).
pub(crate) fn pieces(el: &Scaled, phi_mag: f64) -> usize {
    let b = el.rho * phi_mag;
    if b <= 1.0 {
        1
    } else {
        b.ceil().min(1e9) as usize
    }
}

/// Scaled transfer matrix (eq. 3.4) of one of `n` equal pieces of `el`, w4 = ω²R⁴ (= ±φ⁴).
pub(crate) fn element_matrix<T: Scalar>(w4: T, el: &Scaled, n: usize) -> [[T; 4]; 4] {
    let nf = n as f64;
    let (rho, xi, e) = (el.rho / nf, el.xi / nf, el.e);
    let r4 = rho * rho * rho * rho;
    let [c0, c1, c2, c3] = series(w4 * r4);
    let x1 = w4 * (r4 / xi);
    let x2 = w4 * (r4 / (xi * xi));
    let x3 = w4 * (r4 / (xi * xi * xi));
    [
        [c0, c1 * xi, c2 * (xi * xi / e), c3 * (xi * xi * xi / e)],
        [x1 * c3, c0, c1 * (xi / e), c2 * (xi * xi / e)],
        [x2 * c2 * e, x1 * c3 * e, c0, c1 * xi],
        [x3 * c1 * e, x2 * c2 * e, x1 * c3, c0],
    ]
}

/// Point mass (coefficient `m` = scaled mass) or rotary inertia (`j`) at one station.
pub(crate) fn point_matrix<T: Scalar>(w4: T, m: f64, j: f64) -> [[T; 4]; 4] {
    let (o, z) = (T::real(1.0), T::real(0.0));
    let mut p = [[z; 4]; 4];
    for (i, row) in p.iter_mut().enumerate() {
        row[i] = o;
    }
    p[3][0] = w4 * m;
    p[2][1] = -(w4 * j);
    p
}

/// Index pairs of the second compound, in lexicographic order.
pub(crate) const PAIRS: [(usize, usize); 6] = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];

/// Position of the pair (i, j), i < j, in [`PAIRS`].
pub(crate) fn pair_index(i: usize, j: usize) -> usize {
    PAIRS
        .iter()
        .position(|&p| p == (i.min(j), i.max(j)))
        .unwrap_or(0)
}

/// Second compound matrix: all 2×2 minors of `b` (the kernel's reference in tests).
#[cfg(test)]
pub(crate) fn compound<T: Scalar>(b: &[[T; 4]; 4]) -> [[T; 6]; 6] {
    let mut c = [[T::real(0.0); 6]; 6];
    for (p, &(i, j)) in PAIRS.iter().enumerate() {
        for (q, &(k, l)) in PAIRS.iter().enumerate() {
            c[p][q] = b[i][k] * b[j][l] - b[i][l] * b[j][k];
        }
    }
    c
}

pub(crate) fn apply<T: Scalar, const N: usize>(m: &[[T; N]; N], v: &[T; N]) -> [T; N] {
    let mut out = [T::real(0.0); N];
    for (o, row) in out.iter_mut().zip(m) {
        let mut acc = T::real(0.0);
        for (a, b) in row.iter().zip(v) {
            acc = acc + *a * *b;
        }
        *o = acc;
    }
    out
}

/// Keeps `v` within 2^±100 by exact power-of-two scaling; `exp2` accumulates the exponent.
pub(crate) fn renormalize<T: Scalar, const N: usize>(v: &mut [T; N], exp2: &mut i64) {
    const BIG: f64 = 1.267_650_600_228_229_4e30; // 2^100
    loop {
        let m = v.iter().fold(0.0f64, |a, x| a.max(x.mag()));
        if !m.is_finite() || m == 0.0 {
            return;
        }
        let (f, d) = if m > BIG {
            (1.0 / BIG, 100)
        } else if m < 1.0 / BIG {
            (BIG, -100)
        } else {
            return;
        };
        for x in v.iter_mut() {
            *x = *x * f;
        }
        *exp2 += d;
    }
}

/// Multiplies two 4×4 matrices (a·b).
pub(crate) fn matmul4(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut c = [[0.0; 4]; 4];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, cij) in row.iter_mut().enumerate() {
            *cij = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The series agree with the closed forms (eq. 3.5-3.8) where those are accurate.
    #[test]
    fn series_match_closed_forms() {
        for &b in &[0.3f64, 0.7, 1.0] {
            let c = series(b.powi(4));
            let want = [
                0.5 * (b.cosh() + b.cos()),
                0.5 * (b.sinh() + b.sin()) / b,
                0.5 * (b.cosh() - b.cos()) / (b * b),
                0.5 * (b.sinh() - b.sin()) / (b * b * b),
            ];
            for (g, w) in c.iter().zip(want) {
                // Closed forms lose ~ε/β⁴ to cancellation in C2, C3: 1e-12 covers β = 0.3.
                assert!((g - w).abs() < 1e-12 * w.abs(), "{g} vs {w}");
            }
        }
    }

    /// det B = 1 and B⁻¹ = D B D for an element at real and negative ω².
    #[test]
    fn element_inverse_identity() {
        let el = Scaled {
            rho: 0.7,
            xi: 0.4,
            e: 0.3,
        };
        for &w4 in &[1.7f64, -1.7] {
            let b = element_matrix(w4, &el, 1);
            let mut dbd = b;
            for (i, row) in dbd.iter_mut().enumerate() {
                for (j, x) in row.iter_mut().enumerate() {
                    let s = if (i + j) % 2 == 0 { 1.0 } else { -1.0 };
                    *x *= s;
                }
            }
            let p = matmul4(&b, &dbd);
            for (i, row) in p.iter().enumerate() {
                for (j, x) in row.iter().enumerate() {
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((x - want).abs() < 1e-14, "({i},{j}) = {x}");
                }
            }
        }
    }
}
