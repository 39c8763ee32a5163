//! The determinants the root searches need, evaluated without heap allocation (fixed-size
//! arrays only) and with the per-element work cut to what the structure requires.
//!
//! Every scaled piece matrix of [`super::element`] is a diagonal similarity of one matrix
//! that depends on the frequency alone: B = Λ B̂ Λ⁻¹ with Λ = diag(1, 1/ξ, e/ξ², e/ξ³) (ξ, e
//! of the piece) and B̂ = C0 I + C1 A + C2 A² + C3 A³, A the shift with A⁴ = x = β⁴ (eq. 3.4).
//! The second compound is then C(B) = G Ĉ G⁻¹ with G = C(Λ) = diag(Λ_i Λ_j) and Ĉ = C(B̂),
//! whose 36 entries are ± 1, x or x² times only 8 distinct 2×2 minors of B̂. The propagated
//! vector is carried in the element's own coordinates (G⁻¹ w, resp. Λ⁻¹ v) while inside an
//! element, so the similarity costs 2·6 real scalings per element instead of a 6×6 product.
//! Λ and G are frequency-independent and precomputed per element ([`Similarity`]); runs of
//! equal elements with equal piece counts share one Ĉ (uniform beams: one per evaluation).
//! Values agree with the plain products of [`super::element`] to round-off.

use super::element::{
    Chain, Scalar, Scaled, Similarity, apply, pair_index, pieces, renormalize, series,
};

/// B̂ (module doc) at x = β⁴.
pub(crate) fn hat_matrix<T: Scalar>(x: T) -> [[T; 4]; 4] {
    let [c0, c1, c2, c3] = series(x);
    let (xc1, xc2, xc3) = (x * c1, x * c2, x * c3);
    [
        [c0, c1, c2, c3],
        [xc3, c0, c1, c2],
        [xc2, xc3, c0, c1],
        [xc1, xc2, xc3, c0],
    ]
}

/// Ĉ = C(B̂) at x = β⁴, from its 8 distinct minors (checked against [`super::element::compound`]).
pub(crate) fn hat_compound<T: Scalar>(x: T) -> [[T; 6]; 6] {
    let [c0, c1, c2, c3] = series(x);
    let (xc2, xc3) = (x * c2, x * c3);
    let (c00, c11) = (c0 * c0, c1 * c1);
    let m1 = c00 - c1 * xc3;
    let m2 = c0 * c1 - c2 * xc3;
    let m3 = c0 * c2 - c3 * xc3;
    let m4 = c11 - c0 * c2;
    let m5 = c1 * c2 - c0 * c3;
    let m6 = c2 * c2 - c1 * c3;
    let m7 = c00 - c2 * xc2;
    let m8 = c11 - c3 * xc3;
    let (n2, n3, n4, n5) = (-(x * m2), -(x * m3), -(x * m4), -(x * m5));
    let (xm6, n8) = (x * m6, -(x * m8));
    let n6 = -xm6;
    [
        [m1, m2, m3, m4, m5, m6],
        [n5, m7, m2, m2, m8, m5],
        [n4, n5, m1, n6, m2, m3],
        [n3, n5, n6, m1, m2, m4],
        [n2, n8, n5, n5, m7, m2],
        [x * xm6, n2, n4, n3, n5, m1],
    ]
}

/// u ← diag(s) u.
fn scale<T: Scalar, const N: usize>(u: &mut [T; N], s: &[f64; N]) {
    for (x, f) in u.iter_mut().zip(s) {
        *x = *x * *f;
    }
}

/// u ← P u for the point matrix of [`super::element::point_matrix`]: V += w4·m·z,
/// M −= w4·j·ψ.
fn point_apply<T: Scalar>(w4: T, m: f64, j: f64, u: &mut [T; 4]) {
    let (a, b) = (w4 * m, -(w4 * j));
    u[3] = u[3] + a * u[0];
    u[2] = u[2] + b * u[1];
}

/// w ← C(P) w for the same point matrix: P e0 = e0 + a e3, P e1 = e1 + b e2.
fn point_apply2<T: Scalar>(w4: T, m: f64, j: f64, w: &mut [T; 6]) {
    let (a, b) = (w4 * m, -(w4 * j));
    let [w01, w02, _, _, w13, w23] = *w;
    w[1] = w02 + b * w01;
    w[4] = w13 - a * w01;
    w[5] = w23 - (a * b) * w01 - a * w02 + b * w13;
}

/// Which determinant of the overall transfer matrix T is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Det {
    /// det T[rows, cols] (2×2): the base state has free components `cols`, the tip must
    /// have zero components `rows`.
    Minor2 {
        cols: (usize, usize),
        rows: (usize, usize),
    },
    /// The 3×3 minor T[{z, M, V}, {ψ, M, V}] (thesis eq. 3.16 NUM).
    ZeroNum,
}

/// Pieces between two power-of-two rescalings of the propagated vector. For |β| ≤ 1 the rows
/// of Ĉ (and B̂) sum to less than 6.2 in |re| + |im|, so a piece grows the vector by less than
/// 2^3.2 and 4 pieces leave it far inside f64 range (it starts below 2^100); the rescaling is
/// exact, so the propagated values do not depend on this choice.
const RENORMALIZE_EVERY: usize = 4;

/// A run of equal pieces: its element and piece count, the scaling back to the chain's
/// coordinates, and the piece matrix in the element's own coordinates.
struct Run<'a, T, const N: usize> {
    el: &'a Scaled,
    n: usize,
    back: [f64; N],
    matrix: [[T; N]; N],
}

/// Carries `u` through `elements` in the given order. `piece(sim, n)` gives, for one of `n`
/// pieces, (scaling back, scaling into the element's coordinates, piece matrix there).
fn propagate<'a, T: Scalar, const N: usize>(
    u: &mut [T; N],
    exp2: &mut i64,
    phi_mag: f64,
    elements: impl Iterator<Item = (&'a Scaled, &'a Similarity)>,
    piece: impl Fn(&Similarity, usize) -> ([f64; N], [f64; N], [[T; N]; N]),
) {
    let mut run: Option<Run<'a, T, N>> = None;
    let mut since = 0;
    for (el, sim) in elements {
        let n = pieces(el, phi_mag);
        if !matches!(&run, Some(r) if r.el == el && r.n == n) {
            if let Some(r) = &run {
                scale(u, &r.back);
            }
            let (back, into, matrix) = piece(sim, n);
            scale(u, &into);
            run = Some(Run {
                el,
                n,
                back,
                matrix,
            });
        }
        if let Some(r) = &run {
            for _ in 0..n {
                *u = apply(&r.matrix, u);
                since += 1;
                if since == RENORMALIZE_EVERY {
                    renormalize(u, exp2);
                    since = 0;
                }
            }
        }
    }
    if let Some(r) = &run {
        scale(u, &r.back);
    }
    renormalize(u, exp2);
}

/// The chain's determinant at w4 = ω²R⁴ as (mantissa, base-2 exponent), unscaled by γ.
/// `phi_mag` = |w4|^¼ fixes the piece count.
pub(crate) fn determinant<T: Scalar>(chain: &Chain, det: Det, w4: T, phi_mag: f64) -> (T, i64) {
    let mut exp2 = 0i64;
    let elements = chain.elements.iter().zip(&chain.similarity);
    match det {
        Det::ZeroNum => {
            // NUM = e1ᵀ P_hub B_1 ⋯ B_n P_tip e2: apply from the tip backwards.
            let mut v = [T::real(0.0); 4];
            v[1] = T::real(1.0);
            point_apply(w4, chain.tip_mass, chain.tip_inertia, &mut v);
            propagate(&mut v, &mut exp2, phi_mag, elements.rev(), |sim, n| {
                let (d, d_inv) = sim.d_pieces(n);
                (d, d_inv, hat_matrix(sim.x(w4, n)))
            });
            point_apply(w4, 0.0, chain.hub, &mut v);
            (v[0], exp2)
        }
        Det::Minor2 { cols, rows } => {
            let mut w = [T::real(0.0); 6];
            // e_a ∧ e_b with a < b has coordinate +1 at (a, b).
            let sign = if cols.0 < cols.1 { 1.0 } else { -1.0 };
            w[pair_index(cols.0, cols.1)] = T::real(sign);
            point_apply2(w4, 0.0, chain.hub, &mut w);
            propagate(&mut w, &mut exp2, phi_mag, elements, |sim, n| {
                let (g, g_inv) = sim.g_pieces(n);
                (g, g_inv, hat_compound(sim.x(w4, n)))
            });
            point_apply2(w4, chain.tip_mass, chain.tip_inertia, &mut w);
            let s = if rows.0 < rows.1 { 1.0 } else { -1.0 };
            (w[pair_index(rows.0, rows.1)] * s, exp2)
        }
    }
}

/// The search function at phase φ: det · e^(−γ(φ)), continuous and O(1).
/// `zeros_axis` selects ω² = −(φ/R)⁴ (real-s zeros) instead of ω² = (φ/R)⁴.
pub(crate) fn scaled<T: Scalar>(chain: &Chain, det: Det, zeros_axis: bool, phi: T) -> T {
    let p2 = phi * phi;
    let p4 = p2 * p2;
    let w4 = if zeros_axis { -p4 } else { p4 };
    let (a, b) = (phi.re().abs(), phi.im().abs());
    let phi_mag = a.hypot(b);
    // Largest growth rate of the propagated object per unit phase (module doc).
    let gamma = match det {
        Det::ZeroNum => (a + b) * std::f64::consts::FRAC_1_SQRT_2,
        Det::Minor2 { .. } => {
            if zeros_axis {
                (a + b) * std::f64::consts::SQRT_2
            } else {
                a + b
            }
        }
    };
    let (v, exp2) = determinant(chain, det, w4, phi_mag);
    v * (exp2 as f64 * std::f64::consts::LN_2 - gamma).exp()
}

#[cfg(test)]
mod tests {
    use super::super::element::{compound, element_matrix, point_matrix};
    use super::*;
    use nalgebra::Complex;

    fn close<T: Scalar>(a: T, b: T, scale: f64, tol: f64) -> bool {
        (a - b).mag() <= tol * scale
    }

    /// The previous kernel: plain 4×4 piece matrices and their full compounds.
    fn reference<T: Scalar>(chain: &Chain, det: Det, w4: T, phi_mag: f64) -> (T, i64) {
        let mut exp2 = 0i64;
        let hub = point_matrix(w4, 0.0, chain.hub);
        let tip = point_matrix(w4, chain.tip_mass, chain.tip_inertia);
        match det {
            Det::ZeroNum => {
                let mut v = [T::real(0.0); 4];
                v[1] = T::real(1.0);
                v = apply(&tip, &v);
                for el in chain.elements.iter().rev() {
                    let n = pieces(el, phi_mag);
                    for _ in 0..n {
                        v = apply(&element_matrix(w4, el, n), &v);
                        renormalize(&mut v, &mut exp2);
                    }
                }
                (apply(&hub, &v)[0], exp2)
            }
            Det::Minor2 { cols, rows } => {
                let mut w = [T::real(0.0); 6];
                let sign = if cols.0 < cols.1 { 1.0 } else { -1.0 };
                w[pair_index(cols.0, cols.1)] = T::real(sign);
                w = apply(&compound(&hub), &w);
                for el in &chain.elements {
                    let n = pieces(el, phi_mag);
                    for _ in 0..n {
                        w = apply(&compound(&element_matrix(w4, el, n)), &w);
                        renormalize(&mut w, &mut exp2);
                    }
                }
                w = apply(&compound(&tip), &w);
                let s = if rows.0 < rows.1 { 1.0 } else { -1.0 };
                (w[pair_index(rows.0, rows.1)] * s, exp2)
            }
        }
    }

    fn chain() -> Chain {
        let els = [
            (0.2, 0.1, 1.0),
            (0.3, 0.25, 0.7),
            (0.3, 0.25, 0.7),
            (0.2, 0.4, 0.2),
        ]
        .map(|(rho, xi, e)| Scaled { rho, xi, e });
        let mut c = Chain::new(els.to_vec());
        c.hub = 0.3;
        c.tip_mass = 0.05;
        c.tip_inertia = 0.02;
        c
    }

    /// Λ Ĉ Λ⁻¹ (as G Ĉ G⁻¹) is the compound of the scaled piece matrix, for 1 and 3 pieces.
    #[test]
    fn hat_compound_is_the_compound() {
        let el = Scaled {
            rho: 0.7,
            xi: 0.4,
            e: 0.3,
        };
        let sim = Similarity::new(&el);
        for n in [1, 3] {
            for w4 in [Complex::new(1.7, 0.0), Complex::new(-1.2, 0.9)] {
                let want = compound(&element_matrix(w4, &el, n));
                let (g, g_inv) = sim.g_pieces(n);
                let c = hat_compound(sim.x(w4, n));
                for p in 0..6 {
                    for q in 0..6 {
                        let got = c[p][q] * (g[p] * g_inv[q]);
                        let s = want[p][q].mag().max(1e-300);
                        assert!(
                            close(got, want[p][q], s, 1e-14),
                            "({p},{q}) {got} vs {}",
                            want[p][q]
                        );
                    }
                }
                let (d, d_inv) = sim.d_pieces(n);
                let want = element_matrix(w4, &el, n);
                let b = hat_matrix(sim.x(w4, n));
                for i in 0..4 {
                    for j in 0..4 {
                        let got = b[i][j] * (d[i] * d_inv[j]);
                        assert!(close(got, want[i][j], want[i][j].mag(), 1e-14));
                    }
                }
            }
        }
    }

    /// The sparse point updates equal the point matrix and its compound.
    #[test]
    fn point_updates() {
        let w4 = Complex::new(0.8, -0.3);
        let p = point_matrix(w4, 0.7, 0.4);
        let u: [Complex<f64>; 4] = std::array::from_fn(|i| Complex::new(i as f64 + 0.5, 1.0));
        let w: [Complex<f64>; 6] = std::array::from_fn(|i| Complex::new(1.0, i as f64 - 2.5));
        let (mut u1, mut w1) = (u, w);
        point_apply(w4, 0.7, 0.4, &mut u1);
        point_apply2(w4, 0.7, 0.4, &mut w1);
        for (g, want) in u1.iter().zip(apply(&p, &u)) {
            assert!(close(*g, want, 1.0, 1e-15));
        }
        for (g, want) in w1.iter().zip(apply(&compound(&p), &w)) {
            assert!(close(*g, want, 1.0, 1e-15));
        }
    }

    /// Both determinants agree with the plain products to round-off, real and complex,
    /// with single and multiple pieces.
    #[test]
    fn determinants_match_plain_products() {
        let c = chain();
        let dets = [
            Det::ZeroNum,
            Det::Minor2 {
                cols: (1, 3),
                rows: (2, 3),
            },
            Det::Minor2 {
                cols: (3, 2),
                rows: (0, 2),
            },
        ];
        for det in dets {
            for phi in [0.3, 2.0, 9.0, 40.0] {
                for w4 in [Complex::new(phi, 0.0), Complex::new(phi, 0.4 * phi)]
                    .map(|z: Complex<f64>| z.powi(4))
                {
                    let (a, ea) = determinant(&c, det, w4, phi);
                    let (b, eb) = reference(&c, det, w4, phi);
                    let b = b * 2f64.powi((eb - ea) as i32);
                    assert!(close(a, b, b.mag(), 1e-12), "{det:?} φ = {phi}: {a} vs {b}");
                    let (r, er) = determinant(&c, det, w4.re, phi);
                    let (s, es) = reference(&c, det, w4.re, phi);
                    let s = s * 2f64.powi((es - er) as i32);
                    assert!(close(r, s, s.abs(), 1e-12), "{det:?} φ = {phi}: {r} vs {s}");
                }
            }
        }
    }
}
