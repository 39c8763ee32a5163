//! Eigenvalues only of real square matrices of any order, without heap allocation (the one
//! eigenvalue-only path of `linalg`): Parlett-Reinsch balancing, reduction to upper
//! Hessenberg form by Householder or stabilized elementary similarity transformations
//! (EISPACK `orthes`, `elmhes`), and the Francis double-shift QR iteration (EISPACK `hqr`)
//! with LAPACK `dlahqr`'s deflation test. Units: the matrix's (1/time for a state matrix).
//!
//! References: Wilkinson & Reinsch, Handbook for Automatic Computation II (1971), II/11
//! (`balance`), II/13 (`elmhes`), II/14 (`hqr`); EISPACK `rg` (the same chain); Ahues &
//! Kressner (2004) for the small-subdiagonal criterion of LAPACK 3.1+ `dlahqr`.
//!
//! Hessenberg reduction: Householder (`orthes`) up to order [`ORTHES_MAX`], stabilized
//! elimination (`elmhes`) above. `elmhes` costs (5/3) n³ flops against (10/3) n³, with
//! multipliers ≤ 1 by row pivoting (Martin & Wilkinson, II/13); at 36 states the
//! reduction is a large share and `elmhes` wins (Example 3's GRG loop: 88 against 120 µs).
//! At 12 states the QR iterations dominate, and at the GRG design point, whose rigid poles
//! are repeated (ω1 = ω2), the elimination form converged slowly: 57 iterations against
//! orthes' 24, 17.7 against 12.0 µs; over the 1000-point locus ω = 1..8 both need ~30
//! iterations and `elmhes` is 7 % faster (benches/model.rs, benches/locus.rs, measured
//! 2026-12-16). The tests compare both against faer's Householder-based solver on random and
//! structured matrices (hqr/tests.rs): relative error ≤ 3e-15 ‖A‖ up to order 160.
//!
//! Against faer 0.24's `evd_real` without eigenvectors (Householder Hessenberg, then its
//! small-matrix double-shift QR below order 75), given the same balanced matrix and a reused
//! `MemBuffer`, on Example 3's GRG loops (callgrind instructions per call, 2026-12-17):
//! 12x12 125k against 209k, 20x20 302k against 607k, 36x36 1.09M against 1.99M; random
//! 60x60 5.1M against 9.3M, 100x100 19.9M against 26.0M. The eigenvalues agree to 3e-13
//! relative, both at round-off backward error (σ_min(Â − λI) ≤ 6e-16 ‖Â‖_F). So this chain
//! serves every order, and faer only computes eigenvectors.
//!
//! All kernels work on a column-major n×n slice: `a[i + j n]` is A(i, j).

use nalgebra::DMatrix;

use super::{C64, Keyed, LinalgError, check_square, tidy};

/// Scratch for [`eigenvalues_in`]: a copy of the matrix and the balancing factors, sized
/// for matrices up to order `n` (it grows when given a larger matrix).
#[derive(Debug, Clone, Default)]
pub struct EigenWorkspace {
    /// Largest order the buffers hold without reallocating.
    n: usize,
    /// The matrix being reduced, column-major, n·n.
    a: Vec<f64>,
    /// Balancing factors diag(D), n.
    scale: Vec<f64>,
    /// Real and imaginary parts of the eigenvalues as the iteration finds them, n each.
    wr: Vec<f64>,
    wi: Vec<f64>,
    /// The eigenvalues with their magnitudes and indices, for sorting, n.
    keyed: Vec<Keyed>,
}

impl EigenWorkspace {
    /// A workspace for matrices of order up to `n` (allocates once, here).
    pub fn new(n: usize) -> EigenWorkspace {
        EigenWorkspace {
            n,
            a: vec![0.0; n * n],
            scale: vec![1.0; n],
            wr: vec![0.0; n],
            wi: vec![0.0; n],
            keyed: Vec::with_capacity(n),
        }
    }

    /// Largest order handled without reallocating.
    pub fn order(&self) -> usize {
        self.n
    }

    fn reserve(&mut self, n: usize) {
        if n > self.n {
            *self = EigenWorkspace::new(n);
        }
    }

    /// Unsorted eigenvalues of the column-major n×n `a` into `out` (cleared first); false
    /// when the QR iteration runs out of its 30 n iterations or produces a non-finite value.
    fn solve(&mut self, n: usize, a: &[f64], out: &mut Vec<C64>) -> bool {
        self.reserve(n);
        let h = &mut self.a[..n * n];
        h.copy_from_slice(&a[..n * n]);
        balance_in_place(n, h, &mut self.scale);
        if n <= ORTHES_MAX {
            orthes(n, h, &mut self.wr, &mut self.wi);
        } else {
            elmhes(n, h);
        }
        if hqr(n, h, &mut self.wr, &mut self.wi).is_err() {
            return false;
        }
        out.clear();
        for (&re, &im) in self.wr[..n].iter().zip(&self.wi[..n]) {
            if !re.is_finite() || !im.is_finite() {
                return false;
            }
            out.push(C64::new(re, im));
        }
        true
    }
}

/// Sorted eigenvalues of the real square matrix `a` (its units) into `out`, exactly as
/// [`super::eigenvalues`] returns them (the same solver, clean-up and order), with all
/// scratch in `ws`: balancing, Hessenberg reduction, Francis QR, then the module's one
/// clean-up rule. Makes no heap allocation once `ws` has order ≥ n and `out` capacity ≥ n.
/// [`LinalgError::NoConvergence`] when the QR iteration needs more than 30 n steps.
pub fn eigenvalues_in(
    ws: &mut EigenWorkspace,
    a: &DMatrix<f64>,
    out: &mut Vec<C64>,
) -> Result<(), LinalgError> {
    check_square(a)?;
    let n = a.nrows();
    out.clear();
    if n == 0 {
        return Ok(());
    }
    if !ws.solve(n, a.as_slice(), out) {
        out.clear();
        return Err(LinalgError::NoConvergence);
    }
    tidy(out, &mut ws.keyed);
    Ok(())
}

/// Parlett-Reinsch balancing in place (powers of 2, no permutations): a ← D⁻¹ A D and
/// d ← diag(D), the algorithm of [`super::balance`] (whose result it reproduces bit for bit).
pub(super) fn balance_in_place(n: usize, a: &mut [f64], d: &mut [f64]) {
    let a = &mut a[..n * n];
    let d = &mut d[..n];
    d.fill(1.0);
    for _ in 0..100 {
        let mut converged = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0f64, 0.0f64);
            for k in 0..n {
                if k != i {
                    c += a[k + i * n].abs();
                    r += a[i + k * n].abs();
                }
            }
            if c == 0.0 || r == 0.0 || !c.is_finite() || !r.is_finite() {
                continue;
            }
            let (mut cc, mut rr, mut f) = (c, r, 1.0);
            while cc < rr / 2.0 && f < 1e150 {
                cc *= 2.0;
                rr /= 2.0;
                f *= 2.0;
            }
            while cc >= rr * 2.0 && f > 1e-150 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if cc + rr < 0.95 * (c + r) {
                converged = false;
                d[i] *= f;
                for k in 0..n {
                    if k != i {
                        a[k + i * n] *= f;
                        a[i + k * n] /= f;
                    }
                }
            }
        }
        if converged {
            break;
        }
    }
}

/// Largest order reduced by Householder similarities (module doc).
pub(super) const ORTHES_MAX: usize = 16;

/// Reduce `a` to upper Hessenberg form by Householder similarities (EISPACK `orthes`);
/// entries below the subdiagonal are set to 0. `ort` and `f` are scratch of length n.
fn orthes(n: usize, a: &mut [f64], ort: &mut [f64], f: &mut [f64]) {
    let a = &mut a[..n * n];
    for m in 1..n.saturating_sub(1) {
        let scale: f64 = (m..n).map(|i| a[i + (m - 1) * n].abs()).sum();
        if scale == 0.0 {
            continue;
        }
        let mut h = 0.0;
        for i in (m..n).rev() {
            ort[i] = a[i + (m - 1) * n] / scale;
            h += ort[i] * ort[i];
        }
        let g = if ort[m] > 0.0 { -h.sqrt() } else { h.sqrt() };
        h -= ort[m] * g;
        ort[m] -= g;
        // (I − u uᵀ/h) A on columns m.. (column m−1 becomes (scale g, 0, …)).
        for c in a[m * n..].chunks_exact_mut(n) {
            let dot: f64 = c[m..].iter().zip(&ort[m..n]).map(|(x, u)| x * u).sum();
            let k = dot / h;
            for (x, u) in c[m..].iter_mut().zip(&ort[m..n]) {
                *x -= k * u;
            }
        }
        // A (I − u uᵀ/h) on all rows: f = A u / h, then A −= f uᵀ.
        let f = &mut f[..n];
        f.fill(0.0);
        for (c, u) in a[m * n..].chunks_exact(n).zip(&ort[m..n]) {
            for (fi, x) in f.iter_mut().zip(c) {
                *fi += x * u;
            }
        }
        for (c, u) in a[m * n..].chunks_exact_mut(n).zip(&ort[m..n]) {
            for (x, fi) in c.iter_mut().zip(f.iter()) {
                *x -= fi / h * u;
            }
        }
        a[m + (m - 1) * n] = scale * g;
        for i in m + 1..n {
            a[i + (m - 1) * n] = 0.0;
        }
    }
}

/// Reduce `a` to upper Hessenberg form by a similarity L⁻¹ P A P L with row pivoting
/// (EISPACK `elmhes`); entries below the subdiagonal are set to 0.
fn elmhes(n: usize, a: &mut [f64]) {
    let a = &mut a[..n * n];
    for m in 1..n.saturating_sub(1) {
        // Pivot: the largest |A(j, m-1)|, j ≥ m.
        let mut x = 0.0f64;
        let mut piv = m;
        for j in m..n {
            let v = a[j + (m - 1) * n];
            if v.abs() > x.abs() {
                x = v;
                piv = j;
            }
        }
        if piv != m {
            for j in m - 1..n {
                a.swap(piv + j * n, m + j * n);
            }
            let (lo, hi) = a.split_at_mut(piv * n);
            lo[m * n..(m + 1) * n].swap_with_slice(&mut hi[..n]);
        }
        if x == 0.0 {
            continue;
        }
        // Multipliers y_i = A(i, m-1) / x, i > m, held in column m-1 until applied.
        let (left, right) = a.split_at_mut(m * n);
        let y = &mut left[(m - 1) * n + m + 1..];
        for v in y.iter_mut() {
            *v /= x;
        }
        // L⁻¹ from the left: row_i -= y_i row_m on columns m.. (column by column).
        for c in right.chunks_exact_mut(n) {
            let amj = c[m];
            for (ci, yi) in c[m + 1..].iter_mut().zip(y.iter()) {
                *ci -= yi * amj;
            }
        }
        // L from the right: col_m += Σ y_i col_i.
        let (cm, rest) = right.split_at_mut(n);
        for (ci, &yi) in rest.chunks_exact(n).zip(y.iter()) {
            if yi != 0.0 {
                for (a, b) in cm.iter_mut().zip(ci) {
                    *a += yi * b;
                }
            }
        }
        y.fill(0.0);
    }
}

/// Eigenvalues of the upper Hessenberg `h` (destroyed) into `wr` + i `wi` by the Francis
/// double-shift QR iteration (EISPACK `hqr`, exceptional shifts at iterations 10 and 20 of
/// an eigenvalue); `Err(en)` when 30 n iterations in all do not suffice, en being the index
/// of the eigenvalue not found. Complex pairs come out exactly conjugate.
fn hqr(n: usize, h: &mut [f64], wr: &mut [f64], wi: &mut [f64]) -> Result<(), usize> {
    let h = &mut h[..n * n];
    let (wr, wi) = (&mut wr[..n], &mut wi[..n]);
    let ix = |i: usize, j: usize| i + j * n;
    let mut t = 0.0; // accumulated exceptional shifts
    let mut itn = 30 * n;
    let mut hi = n; // rows and columns ≥ hi hold found eigenvalues
    while hi > 0 {
        let en = hi - 1;
        let mut its = 0;
        loop {
            let l = small_subdiagonal(n, h, en);
            if l > 0 {
                h[ix(l, l - 1)] = 0.0;
            }
            let mut x = h[ix(en, en)];
            if l == en {
                // One root found.
                wr[en] = x + t;
                wi[en] = 0.0;
                hi = en;
                break;
            }
            let na = en - 1;
            let mut y = h[ix(na, na)];
            let mut w = h[ix(en, na)] * h[ix(na, en)];
            if l == na {
                // Two roots found: the eigenvalues of the trailing 2×2 block.
                let p = (y - x) / 2.0;
                let q = p * p + w;
                let zz = q.abs().sqrt();
                let x = x + t;
                if q >= 0.0 {
                    let zz = p + if p >= 0.0 { zz } else { -zz };
                    wr[na] = x + zz;
                    wr[en] = if zz != 0.0 { x - w / zz } else { x + zz };
                    wi[na] = 0.0;
                    wi[en] = 0.0;
                } else {
                    wr[na] = x + p;
                    wr[en] = x + p;
                    wi[na] = zz;
                    wi[en] = -zz;
                }
                hi = na;
                break;
            }
            if itn == 0 {
                return Err(en);
            }
            if its == 10 || its == 20 {
                // Exceptional shift (EISPACK's constants 0.75 and -0.4375).
                t += x;
                for i in 0..=en {
                    h[ix(i, i)] -= x;
                }
                let s = h[ix(en, na)].abs() + h[ix(na, en - 2)].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            itn -= 1;
            double_shift_step(n, h, l, en, [x, y, w]);
        }
    }
    Ok(())
}

/// Index l ≤ en of the active block: the largest l ≥ 1 whose subdiagonal H(l, l-1) is
/// negligible, else 0. Test of LAPACK `dlahqr` (Ahues & Kressner 2004): |H(l, l-1)| below
/// ulp × (|H(l-1, l-1)| + |H(l, l)|), and the product of the off-diagonals small against
/// that of the diagonal differences.
fn small_subdiagonal(n: usize, h: &[f64], en: usize) -> usize {
    let ix = |i: usize, j: usize| i + j * n;
    // dlahqr's constants: unit roundoff, and the size below which a subdiagonal is 0.
    let ulp = f64::EPSILON;
    let smlnum = f64::MIN_POSITIVE * (n as f64 / ulp);
    let mut l = en;
    while l > 0 {
        let sub = h[ix(l, l - 1)].abs();
        if sub <= smlnum {
            break;
        }
        let (hll, hmm) = (h[ix(l, l)], h[ix(l - 1, l - 1)]);
        let mut tst = hmm.abs() + hll.abs();
        if tst == 0.0 {
            if l >= 2 {
                tst += h[ix(l - 1, l - 2)].abs();
            }
            if l + 1 < n {
                tst += h[ix(l + 1, l)].abs();
            }
        }
        if sub <= ulp * tst {
            let up = h[ix(l - 1, l)].abs();
            let (ab, ba) = (sub.max(up), sub.min(up));
            let dd = (hmm - hll).abs();
            let (aa, bb) = (hll.abs().max(dd), hll.abs().min(dd));
            let s = aa + ab;
            if ba * (ab / s) <= smlnum.max(ulp * (bb * (aa / s))) {
                break;
            }
        }
        l -= 1;
    }
    l
}

/// Range of p² + q² + r² in which the unscaled sum is accurate: squares below
/// MIN_POSITIVE (lost to underflow) are then under ε of the sum, and none overflows.
const SQUARES_LO: f64 = f64::MIN_POSITIVE / f64::EPSILON;
const SQUARES_HI: f64 = f64::MAX * f64::EPSILON;

/// One Francis double-shift QR sweep on the active block l..=en of `h`, with the shifts
/// given by x = H(en, en), y = H(en-1, en-1), w = H(en, en-1) H(en-1, en) (or exceptional
/// values): EISPACK `hqr` from "look for two consecutive small sub-diagonal elements".
fn double_shift_step(n: usize, h: &mut [f64], l: usize, en: usize, [x, y, w]: [f64; 3]) {
    let ix = |i: usize, j: usize| i + j * n;
    let na = en - 1;
    // Start the bulge at the largest m ≥ l where two consecutive subdiagonals are small.
    let mut m = en - 2;
    let (mut p, mut q, mut r);
    loop {
        let zz = h[ix(m, m)];
        let r0 = x - zz;
        let s0 = y - zz;
        p = (r0 * s0 - w) / h[ix(m + 1, m)] + h[ix(m, m + 1)];
        q = h[ix(m + 1, m + 1)] - zz - r0 - s0;
        r = h[ix(m + 2, m + 1)];
        let s = p.abs() + q.abs() + r.abs();
        p /= s;
        q /= s;
        r /= s;
        if m == l {
            break;
        }
        let tst1 = p.abs() * (h[ix(m - 1, m - 1)].abs() + zz.abs() + h[ix(m + 1, m + 1)].abs());
        let tst2 = tst1 + h[ix(m, m - 1)].abs() * (q.abs() + r.abs());
        if tst2 == tst1 {
            break;
        }
        m -= 1;
    }
    for i in m + 2..=en {
        h[ix(i, i - 2)] = 0.0;
        if i != m + 2 {
            h[ix(i, i - 3)] = 0.0;
        }
    }
    // Chase the bulge: Householder reflectors of order 3 (order 2 at the last step) applied
    // to rows k.. k+2 on columns k..=en and to columns k..k+2 on rows l..=min(en, k+3).
    for k in m..=na {
        let notlas = k != na;
        let mut scale = 1.0;
        if k != m {
            p = h[ix(k, k - 1)];
            q = h[ix(k + 1, k - 1)];
            r = if notlas { h[ix(k + 2, k - 1)] } else { 0.0 };
        }
        // EISPACK scales (p, q, r) by |p| + |q| + |r| before squaring; that division sits
        // on the serial chain of the bulge chase, so it is done only when p² + q² + r²
        // would leave the range where it is accurate (then also for 0 and NaN).
        let mut norm2 = p * p + q * q + r * r;
        if !(SQUARES_LO..=SQUARES_HI).contains(&norm2) {
            scale = p.abs() + q.abs() + r.abs();
            if scale == 0.0 {
                continue;
            }
            p /= scale;
            q /= scale;
            r /= scale;
            norm2 = p * p + q * q + r * r;
        }
        let norm = norm2.sqrt();
        let s = if p >= 0.0 { norm } else { -norm };
        if k != m {
            h[ix(k, k - 1)] = -s * scale;
        } else if l != m {
            h[ix(k, k - 1)] = -h[ix(k, k - 1)];
        }
        p += s;
        let (vx, vy, vz) = (p / s, q / s, r / s);
        q /= p;
        r /= p;
        let imax = en.min(k + 3);
        if notlas {
            for c in h[k * n..(en + 1) * n].chunks_exact_mut(n) {
                let c = &mut c[k..k + 3];
                let pp = c[0] + q * c[1] + r * c[2];
                c[0] -= pp * vx;
                c[1] -= pp * vy;
                c[2] -= pp * vz;
            }
            let (c0, rest) = h[k * n..(k + 3) * n].split_at_mut(n);
            let (c1, c2) = rest.split_at_mut(n);
            for ((a0, a1), a2) in c0[l..=imax]
                .iter_mut()
                .zip(&mut c1[l..=imax])
                .zip(&mut c2[l..=imax])
            {
                let pp = vx * *a0 + vy * *a1 + vz * *a2;
                *a0 -= pp;
                *a1 -= pp * q;
                *a2 -= pp * r;
            }
        } else {
            for c in h[k * n..(en + 1) * n].chunks_exact_mut(n) {
                let c = &mut c[k..k + 2];
                let pp = c[0] + q * c[1];
                c[0] -= pp * vx;
                c[1] -= pp * vy;
            }
            let (c0, c1) = h[k * n..(k + 2) * n].split_at_mut(n);
            for (a0, a1) in c0[l..=imax].iter_mut().zip(&mut c1[l..=imax]) {
                let pp = vx * *a0 + vy * *a1;
                *a0 -= pp;
                *a1 -= pp * q;
            }
        }
    }
}

#[cfg(test)]
mod tests;
