//! The foreshortening of the links in the kinetic energy (notes/errata.md §6; Kane, Ryan &
//! Banerjee 1987): the `full` kinetic energy is the exact kinetic energy of the kinematics in
//! which a point at arc length s of link k lies x = s − w_k(s) along its link and u_k(s)
//! across it, w_k(s) = ½∫₀ˢ u_k'² dσ = ½ qᵀ H_k(s) q, H_k(s) = ∫₀ˢ φ'φ'ᵀ dσ.
//!
//! To second order this adds to the thesis's kinematics the centrifugal stiffening that
//! balances the spin softening ½ψ̇²∫μu² (for a link spinning at Ω about a held hub,
//! −Ω²∫μ s w ds = −½∫ T(σ) u'² dσ with the tension T(σ) = Ω² μ (l² − σ²)/2) and the base-motion
//! terms of link 2; kept exact (all orders of w) its mass matrix is a Gram matrix of velocities,
//! positive definite for every deflection, which a truncation to second order is not (with two
//! modes it turns indefinite at tip deflections of 1.6 % of the link, measured).
//!
//! Written by Kane's method over material points: a point of mass m with velocity v = J(ξ) ξ̇
//! contributes m JᵀJ to M and m Jᵀ (J̇ ξ̇) to the velocity terms h. Each point's J and J̇ ξ̇
//! are computed in its link's frame twice, with and without the shortening, and the difference
//! is added to the thesis-kinematics M and h of [`crate::model::arm::mass`] (exact, closed
//! form), so that at q = 0 nothing changes. Points: the Gauss-Legendre nodes of each link
//! (⌈N/2⌉ panels of 24: the products of the shortening with the modes, ≤ 4N half-waves, to
//! ~1e-13), the elbow mass, and the payload's centre of mass l_p/2 beyond the tip along the
//! tip tangent. Rotations (payload, rotor, section) do not see the shortening. Units: those of
//! the parameters.

#![allow(
    clippy::needless_range_loop,
    reason = "index loops over modes mirror the sums Σ_j of the formulas, on fixed-size arrays"
)]

use crate::model::arm::ArmParams;
use crate::model::arm::modes::{LinkModes, gauss_legendre};

/// Material points of one link: mass weights, arc lengths, φ_i(s) and H(s) per point.
#[derive(Debug, Clone, PartialEq)]
struct LinkPoints {
    /// Arc length s [m].
    s: Vec<f64>,
    /// μ × quadrature weight [kg].
    mass: Vec<f64>,
    /// φ_i(s), P × N row-major.
    phi: Vec<f64>,
    /// H(s) = ∫₀ˢ φ'φ'ᵀ, P × N × N [1/m].
    gram: Vec<f64>,
}

impl LinkPoints {
    fn new(lm: &LinkModes, length: f64, mu: f64) -> LinkPoints {
        let n = lm.modes.len();
        let panels = n.div_ceil(2).max(1);
        let (xs, ws) = gauss_legendre(24);
        let (sub_x, sub_w) = gauss_legendre(8);
        let hp = length / panels as f64;
        let mut nodes: Vec<(f64, f64)> = Vec::with_capacity(24 * panels);
        for p in 0..panels {
            let mid = (p as f64 + 0.5) * hp;
            for (x, w) in xs.iter().zip(&ws) {
                nodes.push((mid + 0.5 * hp * x, 0.5 * hp * w));
            }
        }
        let mut pts = LinkPoints {
            s: Vec::with_capacity(nodes.len()),
            mass: Vec::with_capacity(nodes.len()),
            phi: Vec::with_capacity(nodes.len() * n),
            gram: Vec::with_capacity(nodes.len() * n * n),
        };
        // H at successive nodes: integrate φ'φ'ᵀ from the previous node (8-point Gauss on
        // intervals of at most 1/12 of a panel: degree 15, far below round-off).
        let mut h = vec![0.0; n * n];
        let mut prev = 0.0;
        let mut d = vec![0.0; n];
        for (s, w) in nodes {
            let half = 0.5 * (s - prev);
            for (x, wx) in sub_x.iter().zip(&sub_w) {
                let t = prev + half * (1.0 + x);
                for (di, m) in d.iter_mut().zip(&lm.modes) {
                    *di = m.eval(t)[1];
                }
                for i in 0..n {
                    for j in 0..n {
                        h[i * n + j] += half * wx * d[i] * d[j];
                    }
                }
            }
            prev = s;
            pts.s.push(s);
            pts.mass.push(mu * w);
            pts.phi.extend(lm.modes.iter().map(|m| m.eval(s)[0]));
            pts.gram.extend_from_slice(&h);
        }
        pts
    }
}

/// The constant data of the shortening correction for one arm.
#[derive(Debug, Clone, PartialEq)]
pub struct Foreshortening {
    n: usize,
    l1: f64,
    l2: f64,
    joint_mass: f64,
    payload_mass: f64,
    offset: f64,
    links: [LinkPoints; 2],
    tip: [Vec<f64>; 2],
    tip_gram: [Vec<f64>; 2],
    slope2: Vec<f64>,
}

/// The velocity data of one point in its link's frame: velocity Jacobian columns
/// for the link's rotation (J p) and its modes, and the velocity part of the acceleration.
struct Point {
    rot: [f64; 2],
    modes: [[f64; 2]; 8],
    acc: [f64; 2],
}

fn dot2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// The data of one point of a link at arc length s (φ, H given), its own modal coordinates
/// q, rates v, the link's angular rate w; `tangent` = (d, φ'(l)) for the payload's centre of
/// mass beyond the tip along the tip tangent. Without shortening H and w are taken as 0.
#[allow(clippy::too_many_arguments, reason = "one point's kinematic inputs")]
fn point(
    s: f64,
    phi: &[f64],
    gram: &[f64],
    q: &[f64],
    v: &[f64],
    w: f64,
    shorten: bool,
    tangent: Option<(f64, &[f64])>,
) -> Point {
    let n = phi.len();
    let mut hq = [0.0; 8];
    let mut hv = [0.0; 8];
    if shorten {
        for i in 0..n {
            let row = &gram[i * n..(i + 1) * n];
            hq[i] = row.iter().zip(q).map(|(a, b)| a * b).sum();
            hv[i] = row.iter().zip(v).map(|(a, b)| a * b).sum();
        }
    }
    let short: f64 = 0.5 * hq.iter().zip(q).map(|(a, b)| a * b).sum::<f64>();
    let short_rate: f64 = hq.iter().zip(v).map(|(a, b)| a * b).sum();
    let short_acc: f64 = hv.iter().zip(v).map(|(a, b)| a * b).sum();
    let u: f64 = phi.iter().zip(q).map(|(a, b)| a * b).sum();
    let ud: f64 = phi.iter().zip(v).map(|(a, b)| a * b).sum();
    let mut p = [s - short, u];
    let mut pd = [-short_rate, ud];
    let mut pdd = [-short_acc, 0.0];
    let mut modes = [[0.0; 2]; 8];
    for j in 0..n {
        modes[j] = [-hq[j], phi[j]];
    }
    if let Some((d, slope)) = tangent {
        let beta: f64 = slope.iter().zip(q).map(|(a, b)| a * b).sum();
        let beta_d: f64 = slope.iter().zip(v).map(|(a, b)| a * b).sum();
        let (sb, cb) = beta.sin_cos();
        p[0] += d * cb;
        p[1] += d * sb;
        pd[0] -= d * beta_d * sb;
        pd[1] += d * beta_d * cb;
        pdd[0] -= d * beta_d * beta_d * cb;
        pdd[1] -= d * beta_d * beta_d * sb;
        for j in 0..n {
            modes[j][0] -= d * slope[j] * sb;
            modes[j][1] += d * slope[j] * cb;
        }
    }
    // a = p̈ + 2 w J ṗ − w² p, J(x, y) = (−y, x).
    let acc = [
        pdd[0] - 2.0 * w * pd[1] - w * w * p[0],
        pdd[1] + 2.0 * w * pd[0] - w * w * p[1],
    ];
    Point {
        rot: [-p[1], p[0]],
        modes,
        acc,
    }
}

impl Foreshortening {
    /// The points and constants of an arm's shortening correction.
    pub fn new(p: &ArmParams, links: &[LinkModes; 2]) -> Foreshortening {
        let [l1p, l2p] = p.links;
        let flat = |m: &nalgebra::DMatrix<f64>| -> Vec<f64> {
            let n = m.nrows();
            (0..n * n).map(|k| m[(k / n, k % n)]).collect()
        };
        Foreshortening {
            n: p.modes_per_link,
            l1: l1p.length,
            l2: l2p.length,
            joint_mass: p.joint_mass,
            payload_mass: p.payload.mass,
            offset: p.payload.offset(),
            links: [
                LinkPoints::new(&links[0], l1p.length, l1p.mass_per_length),
                LinkPoints::new(&links[1], l2p.length, l2p.mass_per_length),
            ],
            tip: [links[0].tip.clone(), links[1].tip.clone()],
            tip_gram: [
                flat(&links[0].slope_grams().tip),
                flat(&links[1].slope_grams().tip),
            ],
            slope2: links[1].slope.clone(),
        }
    }

    /// m += M_f(ξ) (column-major, (2N+2)², `xi` of length 2N + 2): the shortening's part of
    /// the mass matrix.
    pub fn add_mass(&self, xi: &[f64], m: &mut [f64]) {
        let zero = [0.0; 18];
        let zero = &zero[..xi.len().min(18)];
        self.sums(xi, zero, true, 1.0, m, None);
        self.sums(xi, zero, false, -1.0, m, None);
    }

    /// h += h_f(ξ, ξ̇): the shortening's part of the velocity terms [N m, N].
    pub fn add_velocity_terms(&self, xi: &[f64], xi_dot: &[f64], h: &mut [f64]) {
        self.sums(xi, xi_dot, true, 1.0, &mut [], Some(&mut *h));
        self.sums(xi, xi_dot, false, -1.0, &mut [], Some(h));
    }

    /// Both at once (one pass over the points): m += M_f(ξ), h += h_f(ξ, ξ̇).
    pub fn add_mass_and_velocity_terms(
        &self,
        xi: &[f64],
        xi_dot: &[f64],
        m: &mut [f64],
        h: &mut [f64],
    ) {
        self.sums(xi, xi_dot, true, 1.0, m, Some(&mut *h));
        self.sums(xi, xi_dot, false, -1.0, m, Some(h));
    }

    /// sign × (Σ m JᵀJ into `m` when it is not empty, Σ m Jᵀ J̇ξ̇ into `h` when given) over
    /// every point, with or without the shortening.
    fn sums(
        &self,
        xi: &[f64],
        xi_dot: &[f64],
        shorten: bool,
        sign: f64,
        m: &mut [f64],
        mut h: Option<&mut [f64]>,
    ) {
        let n = self.n;
        let dof = 2 + 2 * n;
        let want_m = !m.is_empty();
        let add = |m: &mut [f64], i: usize, j: usize, v: f64| {
            m[j * dof + i] += sign * v;
            if i != j {
                m[i * dof + j] += sign * v;
            }
        };
        let (q1, q2) = (&xi[2..2 + n], &xi[2 + n..2 + 2 * n]);
        let (v1, v2) = (&xi_dot[2..2 + n], &xi_dot[2 + n..2 + 2 * n]);
        let (w1, w2) = (xi_dot[0], xi_dot[0] + xi_dot[1]);
        // Link 1's points, then the elbow mass (frame 1; columns θ1 and q1).
        let l1pts = &self.links[0];
        let link1 = |pt: &Point, mass: f64, m: &mut [f64], h: &mut Option<&mut [f64]>| {
            if want_m {
                add(m, 0, 0, mass * dot2(pt.rot, pt.rot));
                for j in 0..n {
                    add(m, 0, 2 + j, mass * dot2(pt.rot, pt.modes[j]));
                    for i in 0..=j {
                        add(m, 2 + i, 2 + j, mass * dot2(pt.modes[i], pt.modes[j]));
                    }
                }
            }
            if let Some(h) = h {
                h[0] += sign * mass * dot2(pt.rot, pt.acc);
                for j in 0..n {
                    h[2 + j] += sign * mass * dot2(pt.modes[j], pt.acc);
                }
            }
        };
        for k in 0..l1pts.s.len() {
            let pt = point(
                l1pts.s[k],
                &l1pts.phi[k * n..(k + 1) * n],
                &l1pts.gram[k * n * n..(k + 1) * n * n],
                q1,
                v1,
                w1,
                shorten,
                None,
            );
            link1(&pt, l1pts.mass[k], m, &mut h);
        }
        let elbow = point(
            self.l1,
            &self.tip[0],
            &self.tip_gram[0],
            q1,
            v1,
            w1,
            shorten,
            None,
        );
        if self.joint_mass != 0.0 {
            link1(&elbow, self.joint_mass, m, &mut h);
        }
        // Link 2 and the payload (frame 2): J = A + B_k, a = α + b_k, A and α the elbow's
        // Jacobian (columns θ1, q1) and acceleration rotated into frame 2 — common to all.
        let (s2, c2) = xi[1].sin_cos();
        let rot = |v: [f64; 2]| [c2 * v[0] + s2 * v[1], -s2 * v[0] + c2 * v[1]];
        let a_th = rot(elbow.rot);
        let mut a_q = [[0.0; 2]; 8];
        for j in 0..n {
            a_q[j] = rot(elbow.modes[j]);
        }
        let alpha = rot(elbow.acc);
        let mut s0 = 0.0;
        let mut sg = [0.0; 2];
        let mut sq = [[0.0; 2]; 8];
        let mut gg = 0.0;
        let mut gq = [0.0; 8];
        let mut qq = [[0.0; 8]; 8];
        let mut sb = [0.0; 2];
        let mut gb = 0.0;
        let mut qb = [0.0; 8];
        let mut gather = |pt: &Point, mass: f64| {
            s0 += mass;
            for c in 0..2 {
                sg[c] += mass * pt.rot[c];
                sb[c] += mass * pt.acc[c];
            }
            gg += mass * dot2(pt.rot, pt.rot);
            gb += mass * dot2(pt.rot, pt.acc);
            for j in 0..n {
                for c in 0..2 {
                    sq[j][c] += mass * pt.modes[j][c];
                }
                gq[j] += mass * dot2(pt.rot, pt.modes[j]);
                qb[j] += mass * dot2(pt.modes[j], pt.acc);
                for i in 0..=j {
                    qq[i][j] += mass * dot2(pt.modes[i], pt.modes[j]);
                }
            }
        };
        let l2pts = &self.links[1];
        for k in 0..l2pts.s.len() {
            let pt = point(
                l2pts.s[k],
                &l2pts.phi[k * n..(k + 1) * n],
                &l2pts.gram[k * n * n..(k + 1) * n * n],
                q2,
                v2,
                w2,
                shorten,
                None,
            );
            gather(&pt, l2pts.mass[k]);
        }
        if self.payload_mass != 0.0 {
            let pt = point(
                self.l2,
                &self.tip[1],
                &self.tip_gram[1],
                q2,
                v2,
                w2,
                shorten,
                Some((self.offset, &self.slope2)),
            );
            gather(&pt, self.payload_mass);
        }
        // Columns: A on θ1 (a_th) and q1 (a_q); B on θ1 and θ2 (the link's rotation, sums
        // sg/gg/gq) and q2 (sq/qq).
        if want_m {
            // S0 AᵀA.
            add(m, 0, 0, s0 * dot2(a_th, a_th));
            for j in 0..n {
                add(m, 0, 2 + j, s0 * dot2(a_th, a_q[j]));
                for i in 0..=j {
                    add(m, 2 + i, 2 + j, s0 * dot2(a_q[i], a_q[j]));
                }
            }
            // Aᵀ S_B + S_Bᵀ A: A columns (θ1, q1) against B columns (θ1, θ2, q2).
            let a_cols = std::iter::once((0, a_th)).chain((0..n).map(|j| (2 + j, a_q[j])));
            for (ia, av) in a_cols {
                for ib in [0, 1] {
                    let v = dot2(av, sg);
                    if ia == ib {
                        add(m, ia, ib, 2.0 * v);
                    } else {
                        add(m, ia, ib, v);
                    }
                }
                for j in 0..n {
                    add(m, ia, 2 + n + j, dot2(av, sq[j]));
                }
            }
            // S_BB.
            add(m, 0, 0, gg);
            add(m, 0, 1, gg);
            add(m, 1, 1, gg);
            for j in 0..n {
                add(m, 0, 2 + n + j, gq[j]);
                add(m, 1, 2 + n + j, gq[j]);
                for i in 0..=j {
                    add(m, 2 + n + i, 2 + n + j, qq[i][j]);
                }
            }
        }
        if let Some(h) = h {
            let f = [s0 * alpha[0] + sb[0], s0 * alpha[1] + sb[1]];
            h[0] += sign * dot2(a_th, f);
            for j in 0..n {
                h[2 + j] += sign * dot2(a_q[j], f);
            }
            let psi = dot2(sg, alpha) + gb;
            h[0] += sign * psi;
            h[1] += sign * psi;
            for j in 0..n {
                h[2 + n + j] += sign * (dot2(sq[j], alpha) + qb[j]);
            }
        }
    }
}
