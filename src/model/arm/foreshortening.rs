//! The foreshortening terms of the kinetic energy (notes/errata.md §6; Kane, Ryan & Banerjee
//! 1987), to second order in the deflections.
//!
//! A point at arc length s of link k lies x = s − w_k(s) along its link, w_k(s) = ½∫₀ˢ u_k'² dσ.
//! The shortening changes each velocity by δV = −ẇ_k e_x − ψ̇_k w_k e_y (in the link's frame)
//! plus, on link 2, the elbow's own shortening; to second order T gains only ∫ V₀₀·δV dm, V₀₀
//! the rigid-body velocity. With ω1 = θ̇1, ω2 = ψ̇ = θ̇1 + θ̇2, κ = ½ m2 l2 + mp (l2 + d), d the
//! payload's centre-of-mass offset, the sum over link 1, the elbow mass, link 2 and the
//! payload is
//!
//!   T_f = −ω1² S1 − ω1 ω2 cos θ2 S21 − ω2² S22 + ω2 sin θ2 κ ẇ1E − ω1 sin θ2 l1 D2,
//!
//! S1 = ∫μ1 s w1 + l1 (mj + m2 + mp) w1E = ½ q1ᵀ A1 q1, S21 = κ w1E + l1 (∫μ2 w2 + mp w2E),
//! S22 = ∫μ2 s w2 + mp (l2 + d) w2E = ½ q2ᵀ A22 q2, ẇ1E = q1ᵀ G1 q̇1, D2 = q2ᵀ H2 q̇2, with the
//! slope Gram matrices of [`crate::model::arm::modes::SlopeGrams`]: G1 = tip Gram of link 1,
//! A1 = spin1 + l1 (mj + m2 + mp) G1, H2 = weight2 + mp tip2, A22 = spin2 + mp (l2 + d) tip2.
//! The −ω² S terms are the centrifugal stiffening that balances the spin softening ½ψ̇²∫μu²
//! of the base kinetic energy; for a link spinning at Ω about a fixed hub −Ω²∫μ s w =
//! −½Ω²∫ T(σ) u'² dσ/Ω², T(σ) = Ω² μ (l² − σ²)/2 the centrifugal tension.
//!
//! T_f = ½ ξ̇ᵀ M_f(ξ) ξ̇ is added to the mass matrix ([`Foreshortening::add_mass`]) and its
//! velocity terms h_f = Ṁ_f ξ̇ − ∂T_f/∂ξ to the equations of motion
//! ([`Foreshortening::add_velocity_terms`]), in closed form. Units: those of the parameters.

use crate::model::arm::ArmParams;
use crate::model::arm::modes::LinkModes;

/// Largest number of modes per link (the scenario's bound).
const MAX_MODES: usize = 8;

/// The constant matrices of T_f for one arm (N × N, row-major, symmetric).
#[derive(Debug, Clone, PartialEq)]
pub struct Foreshortening {
    n: usize,
    l1: f64,
    kappa: f64,
    g1: Vec<f64>,
    a1: Vec<f64>,
    h2: Vec<f64>,
    a22: Vec<f64>,
}

/// y = A x for an n × n row-major A, on the stack.
fn mat_vec(a: &[f64], x: &[f64], n: usize) -> [f64; MAX_MODES] {
    let mut y = [0.0; MAX_MODES];
    for (i, yi) in y.iter_mut().enumerate().take(n) {
        *yi = a[i * n..(i + 1) * n]
            .iter()
            .zip(x)
            .map(|(p, q)| p * q)
            .sum();
    }
    y
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The configuration-dependent quantities of T_f at (θ2, q1, q2) and the rates.
struct State {
    s2: f64,
    c2: f64,
    g: [f64; MAX_MODES],
    a: [f64; MAX_MODES],
    h: [f64; MAX_MODES],
    b: [f64; MAX_MODES],
    s21: f64,
}

impl Foreshortening {
    /// The matrices of an arm's T_f from its parameters and modal constants.
    pub fn new(p: &ArmParams, links: &[LinkModes; 2]) -> Foreshortening {
        let n = p.modes_per_link;
        let [l1p, l2p] = p.links;
        let (l1, l2) = (l1p.length, l2p.length);
        let (m2, mj, mp, d) = (l2p.mass(), p.joint_mass, p.payload.mass, p.payload.offset());
        let kappa = 0.5 * m2 * l2 + mp * (l2 + d);
        let flat = |f: &dyn Fn(usize, usize) -> f64| -> Vec<f64> {
            (0..n * n).map(|k| f(k / n, k % n)).collect()
        };
        let [s1, s2] = [&links[0].slopes, &links[1].slopes];
        Foreshortening {
            n,
            l1,
            kappa,
            g1: flat(&|i, j| s1.tip[(i, j)]),
            a1: flat(&|i, j| s1.spin[(i, j)] + l1 * (mj + m2 + mp) * s1.tip[(i, j)]),
            h2: flat(&|i, j| s2.weight[(i, j)] + mp * s2.tip[(i, j)]),
            a22: flat(&|i, j| s2.spin[(i, j)] + mp * (l2 + d) * s2.tip[(i, j)]),
        }
    }

    fn state(&self, xi: &[f64]) -> State {
        let n = self.n;
        let (q1, q2) = (&xi[2..2 + n], &xi[2 + n..2 + 2 * n]);
        let (s2, c2) = xi[1].sin_cos();
        let g = mat_vec(&self.g1, q1, n);
        let h = mat_vec(&self.h2, q2, n);
        let s21 = 0.5 * self.kappa * dot(q1, &g) + 0.5 * self.l1 * dot(q2, &h);
        State {
            s2,
            c2,
            g,
            a: mat_vec(&self.a1, q1, n),
            h,
            b: mat_vec(&self.a22, q2, n),
            s21,
        }
    }

    /// m += M_f(ξ) (column-major, (2N+2)², `xi` of length 2N + 2).
    pub fn add_mass(&self, xi: &[f64], m: &mut [f64]) {
        let n = self.n;
        let dof = 2 + 2 * n;
        let st = self.state(xi);
        let (q1, q2) = (&xi[2..2 + n], &xi[2 + n..2 + 2 * n]);
        let s1 = 0.5 * dot(q1, &st.a);
        let s22 = 0.5 * dot(q2, &st.b);
        // Joint block: W over (ω1, ω2), mapped by ω = P θ̇, P = [[1, 0], [1, 1]].
        let (w11, w12, w22) = (-2.0 * s1, -st.c2 * st.s21, -2.0 * s22);
        m[0] += w11 + 2.0 * w12 + w22;
        m[dof] += w12 + w22;
        m[1] += w12 + w22;
        m[dof + 1] += w22;
        for i in 0..n {
            let c1 = st.s2 * self.kappa * st.g[i];
            let c2 = -st.s2 * self.l1 * st.h[i];
            let (r1, r2) = (2 + i, 2 + n + i);
            // θ1 row/column: ω1 and ω2 terms; θ2: the ω2 term only.
            m[r1] += c1;
            m[r1 * dof] += c1;
            m[dof + r1] += c1;
            m[r1 * dof + 1] += c1;
            m[r2] += c2;
            m[r2 * dof] += c2;
        }
    }

    /// h += h_f(ξ, ξ̇) = Ṁ_f ξ̇ − ∂T_f/∂ξ (both of length 2N + 2) [N m, N].
    pub fn add_velocity_terms(&self, xi: &[f64], xi_dot: &[f64], out: &mut [f64]) {
        let n = self.n;
        let (k, l1) = (self.kappa, self.l1);
        let st = self.state(xi);
        let (v1, v2) = (&xi_dot[2..2 + n], &xi_dot[2 + n..2 + 2 * n]);
        let (w1, w2) = (xi_dot[0], xi_dot[0] + xi_dot[1]);
        let th2d = xi_dot[1];
        let gd = mat_vec(&self.g1, v1, n);
        let hd = mat_vec(&self.h2, v2, n);
        let (s2d, c2d) = (st.c2 * th2d, -st.s2 * th2d);
        let wdot = dot(v1, &st.g);
        let d2 = dot(v2, &st.h);
        let s1_dot = dot(v1, &st.a);
        let s21_dot = k * dot(v1, &st.g) + l1 * dot(v2, &st.h);
        let s22_dot = dot(v2, &st.b);
        let wddot = dot(v1, &gd);
        let d2_dot = dot(v2, &hd);
        let cs21_dot = c2d * st.s21 + st.c2 * s21_dot;
        let p1 = -2.0 * w1 * s1_dot - w2 * cs21_dot - l1 * (s2d * d2 + st.s2 * d2_dot);
        let p2 = -w1 * cs21_dot - 2.0 * w2 * s22_dot + k * (s2d * wdot + st.s2 * wddot);
        let dt_dth2 = w1 * w2 * st.s2 * st.s21 + w2 * st.c2 * k * wdot - w1 * st.c2 * l1 * d2;
        out[0] += p1 + p2;
        out[1] += p2 - dt_dth2;
        for i in 0..n {
            // ṗ_q1 − ∂T_f/∂q1 (the ω2 s2 κ G1 q̇1 parts cancel).
            out[2 + i] +=
                w2 * k * s2d * st.g[i] + w1 * w1 * st.a[i] + w1 * w2 * st.c2 * k * st.g[i];
            // ṗ_q2 − ∂T_f/∂q2 (the ω1 s2 l1 H2 q̇2 parts cancel).
            out[2 + n + i] +=
                -w1 * l1 * s2d * st.h[i] + w1 * w2 * st.c2 * l1 * st.h[i] + w2 * w2 * st.b[i];
        }
    }
}
