//! An independent finite-element reference for the planar small transverse vibration of a
//! straight chain of uniform Euler-Bernoulli links under gravity (written for issue 12; it
//! shares no code with flexarm's assumed-modes model).
//!
//! The chain lies along one line: hanging (the links point down, θ1 = 0) or upright
//! (θ1 = 180°), elbow straight. Each link is cut into equal Hermite cubic elements with a
//! transverse displacement w and a slope w' per node. Per element:
//! - consistent mass ∫ μ NᵀN dx,
//! - bending stiffness ∫ EI N''ᵀN'' dx,
//! - geometric stiffness ∫ T(x) N'ᵀN' dx, T(x) = ±g × (μ (l − x) + everything outboard of the
//!   link), the exact axial tension of the weight hanging below x (+ hanging, − upright:
//!   compression). It is the Hessian of the gravity potential of the foreshortening
//!   x = s − ½∫₀ˢ w'² dσ: V = ½ ∫ T w'² dx. T is linear inside an element, so the 4-point
//!   Gauss rule used for every integral is exact (the integrands are polynomials of degree ≤ 6).
//!
//! Joints: the shoulder pins w = 0 with the slope free (the rigid rotation θ1 of link 1) and
//! carries the motor inertia J_m on that slope; the elbow is a pin (shared w, one slope per
//! link) with the joint's point mass m_j on w. The tip carries the payload: point mass m_p
//! whose centre of mass lies at w + d w' (offset d along the tip tangent), rotary inertia J
//! about that centre; its weight adds ±½ m_p g d w'² to the potential (the centre of mass
//! sits d cos w' beyond the tip). Options clamp the shoulder (slope 0) or lock the elbow
//! (the two slopes are one DOF).
//!
//! Eigenproblem K v = ω² M v solved densely: M = L Lᵀ (Cholesky), then the symmetric
//! eigenvalues of L⁻¹ K L⁻ᵀ.

#![allow(dead_code)]

use nalgebra::{Cholesky, DMatrix, SymmetricEigen};

/// One uniform link: length [m], bending stiffness EI [N m²], mass per length μ [kg/m].
#[derive(Debug, Clone, Copy)]
pub struct Link {
    pub length: f64,
    pub ei: f64,
    pub mu: f64,
}

/// The chain: links from the shoulder outward, lumped masses, gravity and options.
#[derive(Debug, Clone)]
pub struct Chain {
    /// Links, shoulder first (one or more).
    pub links: Vec<Link>,
    /// Point mass at each inner joint (end of every link but the last) [kg].
    pub joint_mass: f64,
    /// Rotary inertia on the shoulder's slope DOF [kg m²].
    pub motor_inertia: f64,
    /// Payload mass m_p at the tip [kg].
    pub payload_mass: f64,
    /// Payload rotary inertia about its own centre of mass [kg m²].
    pub payload_inertia: f64,
    /// Offset d of the payload's centre of mass beyond the tip along the tangent [m].
    pub payload_offset: f64,
    /// Gravitational acceleration [m/s²].
    pub gravity: f64,
    /// Upright (links above the shoulder, compression) instead of hanging (tension).
    pub upright: bool,
    /// Shoulder clamped (slope 0) instead of pinned.
    pub shoulder_locked: bool,
    /// Inner joints locked (slopes equal) instead of pinned.
    pub elbow_locked: bool,
    /// Hermite elements per link.
    pub elements: usize,
}

/// 4-point Gauss-Legendre on [0, 1]: nodes and weights (exact to degree 7).
fn gauss4() -> [(f64, f64); 4] {
    let a = (3.0 / 7.0 - 2.0 / 7.0 * (6.0f64 / 5.0).sqrt()).sqrt();
    let b = (3.0 / 7.0 + 2.0 / 7.0 * (6.0f64 / 5.0).sqrt()).sqrt();
    let wa = (18.0 + 30.0f64.sqrt()) / 36.0;
    let wb = (18.0 - 30.0f64.sqrt()) / 36.0;
    [
        (0.5 * (1.0 - b), 0.5 * wb),
        (0.5 * (1.0 - a), 0.5 * wa),
        (0.5 * (1.0 + a), 0.5 * wa),
        (0.5 * (1.0 + b), 0.5 * wb),
    ]
}

/// Hermite shape functions of an element of length h at ξ ∈ [0, 1], on the DOFs
/// (w0, w0', w1, w1'): values, first and second derivatives with respect to x.
fn hermite(xi: f64, h: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let n = [
        1.0 - 3.0 * x2 + 2.0 * x3,
        h * (xi - 2.0 * x2 + x3),
        3.0 * x2 - 2.0 * x3,
        h * (-x2 + x3),
    ];
    let d = [
        (-6.0 * xi + 6.0 * x2) / h,
        1.0 - 4.0 * xi + 3.0 * x2,
        (6.0 * xi - 6.0 * x2) / h,
        -2.0 * xi + 3.0 * x2,
    ];
    let dd = [
        (-6.0 + 12.0 * xi) / (h * h),
        (-4.0 + 6.0 * xi) / h,
        (6.0 - 12.0 * xi) / (h * h),
        (-2.0 + 6.0 * xi) / h,
    ];
    (n, d, dd)
}

impl Chain {
    /// A hanging chain of `links`, pinned joints, no lumped masses, g = 0.
    pub fn new(links: Vec<Link>, elements: usize) -> Chain {
        Chain {
            links,
            joint_mass: 0.0,
            motor_inertia: 0.0,
            payload_mass: 0.0,
            payload_inertia: 0.0,
            payload_offset: 0.0,
            gravity: 0.0,
            upright: false,
            shoulder_locked: false,
            elbow_locked: false,
            elements,
        }
    }

    /// Global DOF index of (w, w') of every node of every link; None where constrained.
    fn dofs(&self) -> (Vec<Vec<[Option<usize>; 2]>>, usize) {
        let mut next = 0usize;
        let mut take = || {
            next += 1;
            Some(next - 1)
        };
        let mut all: Vec<Vec<[Option<usize>; 2]>> = Vec::new();
        for _ in 0..self.links.len() {
            let mut nodes = Vec::with_capacity(self.elements + 1);
            let root = match all.last() {
                None => {
                    let s = if self.shoulder_locked { None } else { take() };
                    [None, s]
                }
                Some(prev) => {
                    let end: [Option<usize>; 2] = prev[prev.len() - 1];
                    let s = if self.elbow_locked { end[1] } else { take() };
                    [end[0], s]
                }
            };
            nodes.push(root);
            for _ in 0..self.elements {
                let w = take();
                let s = take();
                nodes.push([w, s]);
            }
            all.push(nodes);
        }
        (all, next)
    }

    /// +1 hanging (tension), −1 upright (compression).
    fn sign(&self) -> f64 {
        if self.upright { -1.0 } else { 1.0 }
    }

    /// Mass outboard of link k's tip: later links, inner-joint masses beyond it, payload [kg].
    fn outboard(&self, k: usize) -> f64 {
        let later: f64 = self.links[k + 1..].iter().map(|l| l.mu * l.length).sum();
        let joints = (self.links.len() - 1 - k) as f64 * self.joint_mass;
        later + joints + self.payload_mass
    }

    /// Stiffness (bending + geometric) and mass matrices on the free DOFs.
    pub fn matrices(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let (map, n) = self.dofs();
        let mut k_mat = DMatrix::<f64>::zeros(n, n);
        let mut m_mat = DMatrix::<f64>::zeros(n, n);
        let g = self.gravity * self.sign();
        let gauss = gauss4();
        for (k, link) in self.links.iter().enumerate() {
            let h = link.length / self.elements as f64;
            let out = self.outboard(k);
            for e in 0..self.elements {
                let loc = [
                    map[k][e][0],
                    map[k][e][1],
                    map[k][e + 1][0],
                    map[k][e + 1][1],
                ];
                let mut ke = [[0.0; 4]; 4];
                let mut me = [[0.0; 4]; 4];
                for &(xi, wq) in &gauss {
                    let (nv, d, dd) = hermite(xi, h);
                    let x = (e as f64 + xi) * h;
                    let tension = g * (link.mu * (link.length - x) + out);
                    let dx = wq * h;
                    for a in 0..4 {
                        for b in 0..4 {
                            me[a][b] += link.mu * nv[a] * nv[b] * dx;
                            ke[a][b] += (link.ei * dd[a] * dd[b] + tension * d[a] * d[b]) * dx;
                        }
                    }
                }
                for a in 0..4 {
                    let Some(ia) = loc[a] else { continue };
                    for b in 0..4 {
                        let Some(ib) = loc[b] else { continue };
                        k_mat[(ia, ib)] += ke[a][b];
                        m_mat[(ia, ib)] += me[a][b];
                    }
                }
            }
        }
        // Motor inertia on the shoulder slope.
        if let Some(s) = map[0][0][1] {
            m_mat[(s, s)] += self.motor_inertia;
        }
        // Joint masses on the inner joints' w.
        for nodes in &map[..map.len() - 1] {
            if let Some(w) = nodes[self.elements][0] {
                m_mat[(w, w)] += self.joint_mass;
            }
        }
        // Payload at the tip: centre of mass at w + d w', rotary inertia J about it.
        let tip = map[map.len() - 1][self.elements];
        let (mp, d) = (self.payload_mass, self.payload_offset);
        let (Some(w), Some(s)) = (tip[0], tip[1]) else {
            unreachable!("the tip is never constrained")
        };
        m_mat[(w, w)] += mp;
        m_mat[(w, s)] += mp * d;
        m_mat[(s, w)] += mp * d;
        m_mat[(s, s)] += mp * d * d + self.payload_inertia;
        k_mat[(s, s)] += g * mp * d;
        (k_mat, m_mat)
    }

    /// Signed squared natural frequencies ω² [rad²/s²], ascending (negative: unstable).
    pub fn squared_frequencies(&self) -> Vec<f64> {
        let (k, m) = self.matrices();
        let chol = Cholesky::new(m).expect("the consistent mass matrix is positive definite");
        let l = chol.l();
        let x = l.solve_lower_triangular(&k).expect("L is regular");
        let a = l
            .solve_lower_triangular(&x.transpose())
            .expect("L is regular");
        let a = (&a + a.transpose()) * 0.5;
        let mut v: Vec<f64> = SymmetricEigen::new(a).eigenvalues.iter().copied().collect();
        v.sort_by(f64::total_cmp);
        v
    }

    /// Natural frequencies ω [rad/s], ascending; negative ω² give 0.
    pub fn frequencies(&self) -> Vec<f64> {
        self.squared_frequencies()
            .into_iter()
            .map(|w2| w2.max(0.0).sqrt())
            .collect()
    }
}
