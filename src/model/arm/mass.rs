//! The mass matrix of the two-link arm in basis form, M(ξ) = R C(z) Rᵀ + D (the velocity
//! forms themselves are listed in the module doc of [`crate::model::arm::twolink`]).
//!
//! Every velocity form of the kinetic energy combines, with coefficients that depend on the
//! configuration, eight constant rows over ξ, the *basis*: θ̇1, θ̇2, and the modal rows
//! ∫μ1xφ1, φ1(l1), ∫μ2xφ2, φ2(l2), φ2'(l2) and ∫μ2φ2 (each a contiguous block of ξ). So
//! M = R C Rᵀ + D with R the (2N+2) × 8 basis, D the constant modal-mass diagonal and C an
//! 8 × 8 matrix of seven configuration scalars z = (θ2, u1E, u2E, u2E', S2, |q1|², |q2|²)
//! ([`MassVars`]). The assembly is written once over any [`MassScalar`]: `f64` for M, and the
//! simulator's forward-mode duals over z for ∂C/∂z, whatever the number of modes. Rows carry
//! a bit mask of their structurally nonzero entries, so the work per term is that of a
//! handful of products. Units: those of the arm's parameters (SI or nondimensional).

use crate::model::arm::KineticEnergy;
use crate::model::arm::modal::TwoLink;
use std::ops::{Add, Mul, Neg, Sub};

/// Number of basis rows.
pub const BASIS: usize = 8;
/// Number of configuration scalars z that M depends on.
pub const NVARS: usize = 7;

/// Basis row indices (module doc).
pub const E1: usize = 0;
/// θ̇2.
pub const E2: usize = 1;
/// ∫μ1 x φ1i (the rotary coupling of link 1's modes).
pub const NW1: usize = 2;
/// φ1i(l1), the elbow deflection u1E.
pub const TIP1: usize = 3;
/// ∫μ2 x φ2i.
pub const NW2: usize = 4;
/// φ2i(l2), the tip deflection u2E.
pub const TIP2: usize = 5;
/// φ2i'(l2), the tip slope.
pub const SLOPE2: usize = 6;
/// ∫μ2 φ2i.
pub const NQ2: usize = 7;

/// The arithmetic the mass-matrix assembly needs: `f64`, and the forward-mode dual numbers
/// of the simulator (so that ∂M/∂ξ comes from the very code that builds M).
pub trait MassScalar:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// A constant (zero derivative part).
    fn cst(x: f64) -> Self;
    /// (sin x, cos x).
    fn sin_cos(self) -> (Self, Self);
    /// Exactly zero, derivative parts included (terms with a zero factor are skipped).
    fn is_zero(self) -> bool;
}

impl MassScalar for f64 {
    fn cst(x: f64) -> f64 {
        x
    }
    fn sin_cos(self) -> (f64, f64) {
        f64::sin_cos(self)
    }
    fn is_zero(self) -> bool {
        self == 0.0
    }
}

/// A coefficient row over the basis; bit k of `nz` set when entry k may be nonzero.
#[derive(Debug, Clone, Copy)]
pub struct Row<T> {
    /// Coefficients.
    pub c: [T; BASIS],
    /// Structural nonzeros.
    pub nz: u8,
}

impl<T: MassScalar> Row<T> {
    /// Basis row k.
    fn unit(k: usize) -> Row<T> {
        let mut c = [T::cst(0.0); BASIS];
        c[k] = T::cst(1.0);
        Row { c, nz: 1 << k }
    }

    /// Indices of the structural nonzeros, ascending.
    #[inline]
    pub fn indices(&self) -> Bits {
        Bits(self.nz)
    }
}

/// The set bits of a mask, lowest first.
#[derive(Debug, Clone, Copy)]
pub struct Bits(u8);

impl Iterator for Bits {
    type Item = usize;
    #[inline]
    fn next(&mut self) -> Option<usize> {
        if self.0 == 0 {
            return None;
        }
        let k = self.0.trailing_zeros() as usize;
        self.0 &= self.0 - 1;
        Some(k)
    }
}

/// Σ_k ρ_k c_k over rows.
fn comb<T: MassScalar>(terms: &[(&Row<T>, T)]) -> Row<T> {
    let mut out = Row {
        c: [T::cst(0.0); BASIS],
        nz: 0,
    };
    for (r, c) in terms {
        for i in r.indices() {
            out.c[i] = out.c[i] + r.c[i] * *c;
        }
        out.nz |= r.nz;
    }
    out
}

/// A consumer of the terms of C(z).
pub trait MassSink<T> {
    /// C += c r sᵀ.
    fn outer(&mut self, c: T, r: &Row<T>, s: &Row<T>);
}

/// The configuration scalars z of C(z): θ2 [rad], u1E = Σφ1i(l1)q1i, u2E = Σφ2i(l2)q2i
/// [m], β = u2E' [rad], S2 = Σ∫μ2φ2i q2i [kg m], |q1|², |q2|² [m²].
#[derive(Debug, Clone, Copy)]
pub struct MassVars<T>(pub [T; NVARS]);

/// The f64 sink: accumulates C.
#[derive(Debug, Clone)]
pub struct CoeffSink(pub [[f64; BASIS]; BASIS]);

impl MassSink<f64> for CoeffSink {
    fn outer(&mut self, c: f64, r: &Row<f64>, s: &Row<f64>) {
        for i in r.indices() {
            let ci = c * r.c[i];
            for j in s.indices() {
                self.0[i][j] += ci * s.c[j];
            }
        }
    }
}

const ONE: [f64; 1] = [1.0];

impl TwoLink {
    /// Basis row k as (offset into ξ, values): a contiguous block.
    fn basis_row(&self, k: usize) -> (usize, &[f64]) {
        let n = self.params.modes_per_link;
        let [k1, k2] = &self.links;
        match k {
            E1 => (0, &ONE),
            E2 => (1, &ONE),
            NW1 => (2, &k1.nw),
            TIP1 => (2, &k1.tip),
            NW2 => (2 + n, &k2.nw),
            TIP2 => (2 + n, &k2.tip),
            SLOPE2 => (2 + n, &k2.slope),
            _ => (2 + n, &k2.nq),
        }
    }

    /// Rᵀ x: the basis rows dotted with a ξ-space vector (length 2N + 2).
    pub fn basis_dot(&self, x: &[f64]) -> [f64; BASIS] {
        std::array::from_fn(|k| {
            let (off, vals) = self.basis_row(k);
            vals.iter().zip(&x[off..]).map(|(a, b)| a * b).sum()
        })
    }

    /// out += R y (y over the basis, out over ξ).
    pub fn basis_add(&self, y: &[f64; BASIS], out: &mut [f64]) {
        for (k, yk) in y.iter().enumerate() {
            let (off, vals) = self.basis_row(k);
            for (o, a) in out[off..].iter_mut().zip(vals) {
                *o += a * yk;
            }
        }
    }

    /// The configuration scalars z at ξ (length 2N + 2).
    pub fn mass_vars(&self, xi: &[f64]) -> MassVars<f64> {
        let r = self.basis_dot(xi);
        let n = self.params.modes_per_link;
        let sq = |q: &[f64]| q.iter().map(|x| x * x).sum::<f64>();
        MassVars([
            xi[1],
            r[TIP1],
            r[TIP2],
            r[SLOPE2],
            r[NQ2],
            sq(&xi[2..2 + n]),
            sq(&xi[2 + n..2 + 2 * n]),
        ])
    }

    /// ż = (∂z/∂ξ) ξ̇ at (ξ, ξ̇), given v = Rᵀ ξ̇ ([`TwoLink::basis_dot`] of ξ̇).
    pub fn mass_vars_rate(&self, xi: &[f64], xi_dot: &[f64], v: &[f64; BASIS]) -> [f64; NVARS] {
        let n = self.params.modes_per_link;
        let dsq = |a: usize| -> f64 { 2.0 * (a..a + n).map(|i| xi[i] * xi_dot[i]).sum::<f64>() };
        [
            v[E2],
            v[TIP1],
            v[TIP2],
            v[SLOPE2],
            v[NQ2],
            dsq(2),
            dsq(2 + n),
        ]
    }

    /// out += c ∂z_j/∂ξ (the gradient of configuration scalar j at ξ).
    pub fn mass_var_gradient_add(&self, j: usize, c: f64, xi: &[f64], out: &mut [f64]) {
        let n = self.params.modes_per_link;
        match j {
            0..=4 => {
                let (off, vals) = self.basis_row([E2, TIP1, TIP2, SLOPE2, NQ2][j]);
                for (o, a) in out[off..].iter_mut().zip(vals) {
                    *o += c * a;
                }
            }
            _ => {
                let a = if j == 5 { 2 } else { 2 + n };
                for i in a..a + n {
                    out[i] += 2.0 * c * xi[i];
                }
            }
        }
    }

    /// The constant modal-mass diagonal D [kg]: entry i of ξ (0 for the joint angles).
    fn modal_mass_diag(&self, i: usize) -> f64 {
        let n = self.params.modes_per_link;
        if i < 2 {
            0.0
        } else if i < 2 + n {
            self.links[0].modal_mass
        } else {
            self.links[1].modal_mass
        }
    }

    /// Row i of R: its nonzero entries sit on consecutive basis indices from the first
    /// returned; (first, values, count). θ1 → E1; θ2 → E2; a mode of link 1 → NW1, TIP1; a
    /// mode of link 2 → NW2, TIP2, SLOPE2, NQ2.
    #[inline]
    fn basis_support(&self, i: usize) -> (usize, [f64; 4], usize) {
        let n = self.params.modes_per_link;
        let [k1, k2] = &self.links;
        match i {
            0 => (E1, [1.0, 0.0, 0.0, 0.0], 1),
            1 => (E2, [1.0, 0.0, 0.0, 0.0], 1),
            _ if i < 2 + n => (NW1, [k1.nw[i - 2], k1.tip[i - 2], 0.0, 0.0], 2),
            _ => {
                let j = i - 2 - n;
                (NW2, [k2.nw[j], k2.tip[j], k2.slope[j], k2.nq[j]], 4)
            }
        }
    }

    /// M = R C Rᵀ + D written into `m` (column-major, (2N+2)², overwritten) from a symmetric
    /// C: M_ij = r_iᵀ C r_j over the few nonzeros of the rows r_i of R.
    pub fn expand_mass(&self, c: &[[f64; BASIS]; BASIS], m: &mut [f64]) {
        let n = self.dof();
        for j in 0..n {
            let (bj, vj, cj) = self.basis_support(j);
            let w: [f64; BASIS] =
                std::array::from_fn(|k| (0..cj).map(|t| c[k][bj + t] * vj[t]).sum());
            for i in j..n {
                let (bi, vi, ci) = self.basis_support(i);
                let s: f64 = (0..ci).map(|t| vi[t] * w[bi + t]).sum();
                m[j * n + i] = s;
                m[i * n + j] = s;
            }
            m[j * n + j] += self.modal_mass_diag(j);
        }
    }

    /// The coefficient matrix C(z) of M = R C Rᵀ + D, fed term by term to a [`MassSink`]:
    /// with `f64`, C itself; with dual numbers over z, its derivatives. Every term is c r sᵀ.
    pub fn assemble_mass<T: MassScalar, S: MassSink<T>>(&self, z: &MassVars<T>, sink: &mut S) {
        let p = &self.params;
        let [l1p, l2p] = p.links;
        let (l1, l2) = (l1p.length, l2p.length);
        let (m1, m2, mj, mp) = (l1p.mass(), l2p.mass(), p.joint_mass, p.payload.mass);
        let full = p.formulation.kinetic_energy != KineticEnergy::Thesis;
        let c = T::cst;
        let [theta2, w, u2e, beta, s2int, q1sq, q2sq] = z.0;
        let (s2, c2) = theta2.sin_cos();

        let e1 = Row::<T>::unit(E1);
        let psi = comb(&[(&e1, c(1.0)), (&Row::unit(E2), c(1.0))]);
        let a = comb(&[(&e1, -w)]);
        let b = comb(&[(&e1, c(l1)), (&Row::unit(TIP1), c(1.0))]);
        let nw1 = Row::unit(NW1);
        let nw2 = Row::unit(NW2);
        let u2dot = Row::unit(TIP2);
        let betar = Row::unit(SLOPE2);
        let s2dot = Row::unit(NQ2);

        let add = |m: &mut S, c: T, r: &Row<T>| {
            if !c.is_zero() {
                m.outer(c, r, r);
            }
        };
        let sym = |m: &mut S, c: T, r: &Row<T>, s: &Row<T>| {
            if !c.is_zero() {
                m.outer(c, r, s);
                m.outer(c, s, r);
            }
        };
        let zero = c(0.0);

        // Link 1 and the shoulder motor rotor.
        let i1 = c(l1p.root_inertia() + p.motor_inertia) + if full { c(m1) * q1sq } else { zero };
        add(sink, i1, &e1);
        sym(sink, c(1.0), &e1, &nw1);
        // Elbow lumped mass.
        add(sink, c(mj), &b);
        if full {
            add(sink, c(mj), &a);
        }
        // Link 2.
        add(sink, c(m2), &a);
        add(sink, c(m2), &b);
        add(
            sink,
            c(l2p.root_inertia()) + if full { c(m2) * q2sq } else { zero },
            &psi,
        );
        sym(sink, c(1.0), &psi, &nw2);
        let ca = comb(&[(&a, c2), (&b, s2)]);
        let cb = comb(&[(&a, -s2), (&b, c2)]);
        sym(sink, -s2int, &ca, &psi);
        sym(
            sink,
            c(1.0),
            &cb,
            &comb(&[(&s2dot, c(1.0)), (&psi, c(0.5 * m2 * l2))]),
        );
        // Payload: translation of the tip of link 2 ...
        let pr = comb(&[(&ca, c(1.0)), (&psi, -u2e)]);
        let qr = comb(&[(&cb, c(1.0)), (&u2dot, c(1.0)), (&psi, c(l2))]);
        add(sink, c(mp), &pr);
        add(sink, c(mp), &qr);
        // ... and its rotation and centre-of-mass offset.
        let pay = p.payload;
        let d = pay.offset();
        if full {
            let phip = comb(&[(&psi, c(1.0)), (&betar, c(1.0))]);
            let (sb, cbeta) = beta.sin_cos();
            let e = comb(&[(&pr, -sb), (&qr, cbeta)]);
            sym(sink, c(mp * d), &phip, &e);
            add(sink, c(pay.inertia + mp * d * d), &phip);
        } else {
            add(sink, c(-mp) * u2e * u2e, &psi);
            add(sink, c(mp * (2.0 * l2 * d + d * d) + pay.inertia), &psi);
            add(sink, c(pay.tip_inertia()), &betar);
        }
    }

    /// The rigid-body inertia J(θ2) [kg m²]: the θ-block of M at q = 0, where the basis rows
    /// of θ1 and θ2 are unit rows and D is zero, so J = C's E1/E2 block (no allocation).
    pub fn joint_inertia(&self, theta2: f64) -> nalgebra::Matrix2<f64> {
        let mut sink = CoeffSink([[0.0; BASIS]; BASIS]);
        self.assemble_mass(&MassVars([theta2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]), &mut sink);
        let c = sink.0;
        nalgebra::Matrix2::new(c[E1][E1], c[E1][E2], c[E2][E1], c[E2][E2])
    }

    /// The coefficient matrix C(z) at ξ.
    pub fn mass_coefficients(&self, xi: &[f64]) -> [[f64; BASIS]; BASIS] {
        let mut sink = CoeffSink([[0.0; BASIS]; BASIS]);
        self.assemble_mass(&self.mass_vars(xi), &mut sink);
        sink.0
    }
}
