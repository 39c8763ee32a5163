//! An independent model of the two-link flexible arm's energies, written from the kinematics
//! alone (no formula of the crate's mass matrix or gravity terms is used): the inertial
//! position of every material point to all orders in the deflection, foreshortening included,
//! velocities by complex-step differentiation of the positions, energies by Gauss-Legendre
//! quadrature over the links.
//!
//! Kinematics (Maizza-Neto 1974 sec. 2.1, notes/errata.md §6): gravity along inertial +X
//! (θ1 = 0 hangs down); link 1's frame is at θ1, link 2's at ψ = θ1 + θ2 (θ2 from the ROOT
//! tangent of link 1). A point at arc length s of link k sits at x = s − ½∫₀ˢ u_k'(σ)² dσ
//! along its frame and u_k(s) = Σ φ_ki(s) q_ki across it; the elbow E (end of link 1, with its
//! foreshortened x) is link 2's origin and carries the joint mass; the payload is a rigid body
//! whose centre of mass lies l_p/2 beyond the tip of link 2 along the tip tangent, rotated by
//! ψ + u2'(l2). The modes are the clamped-free beam modes, normalized ∫φ² = l, written here
//! from the textbook form φ = cosh λx − cos λx − σ (sinh λx − sin λx).
//!
//! Numerics: every integral (outer ∫ over a link, inner ∫₀ˢ u'² of the foreshortening, the
//! elastic ∫ EI u''²) is composite Gauss-Legendre with `PANELS` panels of `POINTS` points; the
//! inner integral at a node in panel p is the sum of the full panels before p plus a
//! `POINTS`-point rule on [panel start, s]. For up to 8 modes (λl ≤ 26.7, so u'² oscillates at
//! most 2λl/(2π) ≈ 8.5 times over the link and grows like e^(2λs) at most by a bounded factor
//! once σ's cancellation is removed) each panel spans ≤ 3.4 rad of phase, where a 24-point rule
//! is exact to round-off. Velocities: for an analytic position r(ξ), Im r(ξ + i h ξ̇)/h =
//! ṙ − h² r⃛/6 + …, with h = 1e-30 the remainder is ~1e-60 relative: exact to round-off (no
//! subtraction, unlike a finite difference).

#![allow(dead_code)]

use nalgebra::Complex;

/// Complex numbers for the complex step.
pub type C = Complex<f64>;

/// Panels of the composite rule per link.
pub const PANELS: usize = 16;
/// Gauss points per panel.
pub const POINTS: usize = 24;
/// The complex step.
const H: f64 = 1e-30;

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on the three-term recurrence).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut xs = vec![0.0; n];
    let mut ws = vec![0.0; n];
    for i in 0..n {
        // Tricomi's initial guess for the i-th largest root.
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            // P_n(z) = p1, P_{n-1}(z) = p0.
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        xs[i] = z;
        ws[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (xs, ws)
}

/// The r-th (1-based) root of 1 + cos x cosh x = 0 (clamped-free), by bisection on
/// cos x + 1/cosh x in [(r − 1)π + π/2 − 1, (r − 1)π + π/2 + 1] ∩ (1, ∞): 200 halvings.
pub fn clamped_free_root(r: usize) -> f64 {
    let f = |x: f64| x.cos() + 1.0 / x.cosh();
    let centre = (r as f64 - 0.5) * std::f64::consts::PI;
    let (mut a, mut b) = ((centre - 1.0).max(1.0), centre + 1.0);
    assert!(f(a) * f(b) < 0.0, "root {r} not bracketed");
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if f(a) * f(m) <= 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    0.5 * (a + b)
}

/// A clamped-free mode φ(x) = cosh λx − cos λx − σ (sinh λx − sin λx), σ = (sinh X − sin X) /
/// (cosh X + cos X), X = λl. Evaluated as ½(1−σ)e^(λx) + ½(1+σ)e^(−λx) − cos λx + σ sin λx
/// with 1 − σ = (e^(−X) + cos X + sin X)/(cosh X + cos X), free of cancellation.
#[derive(Debug, Clone, Copy)]
pub struct Shape {
    lambda: f64,
    sigma: f64,
    one_minus_sigma: f64,
}

impl Shape {
    /// Mode with root X = λl on a link of length l.
    pub fn new(root: f64, length: f64) -> Shape {
        let den = root.cosh() + root.cos();
        Shape {
            lambda: root / length,
            sigma: (root.sinh() - root.sin()) / den,
            one_minus_sigma: ((-root).exp() + root.cos() + root.sin()) / den,
        }
    }

    /// [φ, φ', φ''] at x.
    pub fn eval(&self, x: f64) -> [f64; 3] {
        let y = self.lambda * x;
        let (s, c) = y.sin_cos();
        let a = 0.5 * self.one_minus_sigma * y.exp();
        let b = 0.5 * (1.0 + self.sigma) * (-y).exp();
        let l = self.lambda;
        [
            a + b - c + self.sigma * s,
            l * (a - b + s + self.sigma * c),
            l * l * (a + b + c - self.sigma * s),
        ]
    }
}

/// One quadrature node of a link with the mode values there.
#[derive(Debug, Clone)]
struct Node {
    s: f64,
    w: f64,
    phi: Vec<f64>,
    dphi: Vec<f64>,
    ddphi: Vec<f64>,
    /// Panel index of the node.
    panel: usize,
    /// Inner rule on [panel start, s]: weights and φ'_i at its nodes.
    inner: Vec<(f64, Vec<f64>)>,
}

/// One uniform link: length, EI, μ and its quadrature.
#[derive(Debug, Clone)]
pub struct Link {
    /// Length l [m].
    pub length: f64,
    /// Bending stiffness EI [N m²].
    pub ei: f64,
    /// Mass per length μ [kg/m].
    pub mu: f64,
    nodes: Vec<Node>,
    /// φ_i(l), φ_i'(l).
    tip: Vec<f64>,
    tip_slope: Vec<f64>,
}

fn dot(phi: &[f64], q: &[C]) -> C {
    phi.iter().zip(q).map(|(f, qi)| *qi * *f).sum()
}

impl Link {
    /// A link with `n` clamped-free modes (exact roots).
    pub fn new(length: f64, ei: f64, mu: f64, n: usize) -> Link {
        let shapes: Vec<Shape> = (1..=n)
            .map(|r| Shape::new(clamped_free_root(r), length))
            .collect();
        let (gx, gw) = gauss_legendre(POINTS);
        let h = length / PANELS as f64;
        let at = |x: f64, k: usize| shapes.iter().map(|m| m.eval(x)[k]).collect::<Vec<f64>>();
        let mut nodes = Vec::new();
        for p in 0..PANELS {
            let a = p as f64 * h;
            for (x, w) in gx.iter().zip(&gw) {
                let s = a + 0.5 * h * (1.0 + x);
                let inner = gx
                    .iter()
                    .zip(&gw)
                    .map(|(y, v)| {
                        let sig = a + 0.5 * (s - a) * (1.0 + y);
                        (0.5 * (s - a) * v, at(sig, 1))
                    })
                    .collect();
                nodes.push(Node {
                    s,
                    w: 0.5 * h * w,
                    phi: at(s, 0),
                    dphi: at(s, 1),
                    ddphi: at(s, 2),
                    panel: p,
                    inner,
                });
            }
        }
        Link {
            length,
            ei,
            mu,
            tip: at(length, 0),
            tip_slope: at(length, 1),
            nodes,
        }
    }

    /// ∫₀ˡ φ_i φ_j dx by the link's quadrature (l δ_ij for the normalized modes).
    pub fn mode_overlap(&self, i: usize, j: usize) -> f64 {
        self.nodes.iter().map(|n| n.w * n.phi[i] * n.phi[j]).sum()
    }

    /// The link's points in its own frame, foreshortened: (weight, x(s), u(s)) at every node,
    /// and the end point (x(l), u(l)).
    fn shape(&self, q: &[C], foreshortening: bool) -> (Vec<(f64, C, C)>, [C; 2]) {
        let zero = C::new(0.0, 0.0);
        if !foreshortening {
            let pts = self
                .nodes
                .iter()
                .map(|n| (n.w, C::new(n.s, 0.0), dot(&n.phi, q)))
                .collect();
            return (pts, [C::new(self.length, 0.0), dot(&self.tip, q)]);
        }
        // ∫ over each full panel of u'².
        let mut panel_sum = vec![zero; PANELS];
        for n in &self.nodes {
            let du = dot(&n.dphi, q);
            panel_sum[n.panel] += du * du * n.w;
        }
        let mut before = vec![zero; PANELS + 1];
        for p in 0..PANELS {
            before[p + 1] = before[p] + panel_sum[p];
        }
        let pts = self
            .nodes
            .iter()
            .map(|n| {
                let partial: C = n
                    .inner
                    .iter()
                    .map(|(w, dphi)| {
                        let du = dot(dphi, q);
                        du * du * *w
                    })
                    .sum();
                let shortening = (before[n.panel] + partial) * 0.5;
                (n.w, C::new(n.s, 0.0) - shortening, dot(&n.phi, q))
            })
            .collect();
        let end = [
            C::new(self.length, 0.0) - before[PANELS] * 0.5,
            dot(&self.tip, q),
        ];
        (pts, end)
    }

    /// Elastic energy ½ ∫ EI u''² dx [J].
    pub fn elastic(&self, q: &[f64]) -> f64 {
        self.nodes
            .iter()
            .map(|n| {
                let d2: f64 = n.ddphi.iter().zip(q).map(|(a, b)| a * b).sum();
                0.5 * self.ei * n.w * d2 * d2
            })
            .sum()
    }

    /// Elastic energy ½ ∫ EI u''² dx at complex modal coordinates [J].
    pub fn elastic_c(&self, q: &[C]) -> C {
        self.nodes
            .iter()
            .map(|n| {
                let d2 = dot(&n.ddphi, q);
                d2 * d2 * (0.5 * self.ei * n.w)
            })
            .sum()
    }

    /// EI ∫ φ_i'' φ_j'' dx, the elastic stiffness matrix [N/m].
    pub fn elastic_matrix(&self, i: usize, j: usize) -> f64 {
        self.nodes
            .iter()
            .map(|n| self.ei * n.w * n.ddphi[i] * n.ddphi[j])
            .sum()
    }

    /// ∫₀ˡ u'² dx, the total foreshortening ×2 [m].
    pub fn stretch(&self, q: &[f64]) -> f64 {
        self.nodes
            .iter()
            .map(|n| {
                let d1: f64 = n.dphi.iter().zip(q).map(|(a, b)| a * b).sum();
                n.w * d1 * d1
            })
            .sum()
    }

    /// max |u'| over the quadrature nodes and the tip [rad].
    pub fn max_slope(&self, q: &[f64]) -> f64 {
        let at = |d: &[f64]| d.iter().zip(q).map(|(a, b)| a * b).sum::<f64>().abs();
        self.nodes
            .iter()
            .map(|n| at(&n.dphi))
            .fold(at(&self.tip_slope), f64::max)
    }

    /// Mass μ l [kg].
    pub fn mass(&self) -> f64 {
        self.mu * self.length
    }
}

/// The whole arm.
#[derive(Debug, Clone)]
pub struct Arm {
    /// Shoulder link, elbow link.
    pub links: [Link; 2],
    /// Modes per link.
    pub n: usize,
    /// Elbow point mass m_j [kg].
    pub joint_mass: f64,
    /// Shoulder motor rotor J_m [kg m²].
    pub motor_inertia: f64,
    /// Gravity g [m/s²] along +X.
    pub gravity: f64,
    /// Payload mass m_p [kg].
    pub payload_mass: f64,
    /// Payload inertia about its centre of mass J_p [kg m²].
    pub payload_inertia: f64,
    /// Payload length l_p [m] (centre of mass at l_p/2 beyond the tip).
    pub payload_length: f64,
    /// Whether points are foreshortened (x = s − ½∫₀ˢu'²) or not (x = s, the thesis's
    /// kinematics), for the variant check.
    pub foreshortening: bool,
}

fn rot(a: C, x: C, y: C) -> [C; 2] {
    let (c, s) = (a.cos(), a.sin());
    [c * x - s * y, s * x + c * y]
}

fn add(a: [C; 2], b: [C; 2]) -> [C; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

/// The configuration's material: point masses (mass, position) and rotating bodies
/// (inertia, angle).
struct Material {
    points: Vec<(f64, [C; 2])>,
    bodies: Vec<(f64, C)>,
}

impl Arm {
    /// Every mass of the arm at the (complex) configuration z = [θ1, θ2, q1.., q2..].
    fn material(&self, z: &[C]) -> Material {
        let n = self.n;
        let (th1, psi) = (z[0], z[0] + z[1]);
        let (q1, q2) = (&z[2..2 + n], &z[2 + n..2 + 2 * n]);
        let [l1, l2] = &self.links;
        let mut points = Vec::with_capacity(2 * PANELS * POINTS + 2);
        let (pts1, end1) = l1.shape(q1, self.foreshortening);
        for (w, x, u) in pts1 {
            points.push((l1.mu * w, rot(th1, x, u)));
        }
        let elbow = rot(th1, end1[0], end1[1]);
        points.push((self.joint_mass, elbow));
        let (pts2, end2) = l2.shape(q2, self.foreshortening);
        for (w, x, u) in pts2 {
            points.push((l2.mu * w, add(elbow, rot(psi, x, u))));
        }
        let tip = add(elbow, rot(psi, end2[0], end2[1]));
        let ang = psi + dot(&l2.tip_slope, q2);
        let d = 0.5 * self.payload_length;
        points.push((self.payload_mass, add(tip, [ang.cos() * d, ang.sin() * d])));
        Material {
            points,
            bodies: vec![(self.motor_inertia, th1), (self.payload_inertia, ang)],
        }
    }

    /// Kinetic energy at ξ with rates ξ̇ [J]: ½∫μ|v|² + ½ m_j|v_E|² + ½ m_p|v_P|² +
    /// ½ J_p (ψ̇ + u̇2'(l2))² + ½ J_m θ̇1².
    pub fn kinetic(&self, xi: &[f64], xi_dot: &[f64]) -> f64 {
        let z: Vec<C> = xi
            .iter()
            .zip(xi_dot)
            .map(|(a, b)| C::new(*a, H * b))
            .collect();
        let m = self.material(&z);
        let pts: f64 = m
            .points
            .iter()
            .map(|(mass, r)| {
                let (vx, vy) = (r[0].im / H, r[1].im / H);
                0.5 * mass * (vx * vx + vy * vy)
            })
            .sum();
        let rot: f64 = m
            .bodies
            .iter()
            .map(|(j, a)| 0.5 * j * (a.im / H).powi(2))
            .sum();
        pts + rot
    }

    /// Gravity potential −g ∫ X dm (X inertial, +X downward) [J].
    pub fn gravity_potential(&self, xi: &[f64]) -> f64 {
        let z: Vec<C> = xi.iter().map(|a| C::new(*a, 0.0)).collect();
        let m = self.material(&z);
        -self.gravity * m.points.iter().map(|(mass, r)| mass * r[0].re).sum::<f64>()
    }

    /// Total potential at a complex configuration (for complex-step derivatives): gravity
    /// −g ∫ X dm plus ½ Σ_k ∫ EI_k u_k''² [J].
    pub fn potential_c(&self, z: &[C]) -> C {
        let m = self.material(z);
        let gravity: C = m.points.iter().map(|(mass, r)| r[0] * *mass).sum();
        let n = self.n;
        let elastic: C = [(0, &z[2..2 + n]), (1, &z[2 + n..2 + 2 * n])]
            .iter()
            .map(|(k, q)| self.links[*k].elastic_c(q))
            .sum();
        elastic - gravity * self.gravity
    }

    /// Elastic energy ½ Σ_k ∫ EI_k u_k''² [J].
    pub fn elastic(&self, xi: &[f64]) -> f64 {
        let n = self.n;
        self.links[0].elastic(&xi[2..2 + n]) + self.links[1].elastic(&xi[2 + n..2 + 2 * n])
    }

    /// Total potential: gravity plus elastic [J].
    pub fn potential(&self, xi: &[f64]) -> f64 {
        self.gravity_potential(xi) + self.elastic(xi)
    }

    /// Finite-difference steps per coordinate that turn every angle of the configuration by
    /// at most 1e-3 rad: 1e-3 for θ, 1e-3 / max(1, max|φ_j'|) for q_j.
    fn steps(&self) -> Vec<f64> {
        let m = self.n;
        (0..2 + 2 * m)
            .map(|j| {
                if j < 2 {
                    return 1e-3;
                }
                let (k, i) = ((j - 2) / m, (j - 2) % m);
                let link = &self.links[k];
                let slope = link
                    .nodes
                    .iter()
                    .map(|nd| nd.dphi[i].abs())
                    .fold(link.tip_slope[i].abs(), f64::max);
                1e-3 / slope.max(1.0)
            })
            .collect()
    }

    /// The velocity terms h = d/dt(∂T/∂ξ̇) − ∂T/∂ξ at ξ̈ = 0 (Lagrange's equations without the
    /// M ξ̈ part) from the quadrature's T: ∂T/∂ξ̇_i = [T(ξ̇ + e_i) − T(ξ̇ − e_i)]/2 (exact, T is
    /// quadratic in the rates); its rate of change along ξ + t ξ̇ and ∂T/∂ξ_i by 4th-order
    /// central differences with steps that move every angle by ≤ 1e-3 rad ([`Arm::steps`]):
    /// truncation ~1e-13, round-off ~1e-13 of T per unit rate.
    pub fn velocity_terms(&self, xi: &[f64], xi_dot: &[f64]) -> Vec<f64> {
        let n = xi.len();
        let steps = self.steps();
        let d4 = |f: &dyn Fn(f64) -> f64, d: f64| {
            (-f(2.0 * d) + 8.0 * f(d) - 8.0 * f(-d) + f(-2.0 * d)) / (12.0 * d)
        };
        let momentum = |x: &[f64], i: usize| {
            let mut up = xi_dot.to_vec();
            let mut dn = xi_dot.to_vec();
            up[i] += 1.0;
            dn[i] -= 1.0;
            0.5 * (self.kinetic(x, &up) - self.kinetic(x, &dn))
        };
        // Time step: no coordinate moves by more than its step.
        let tau = steps
            .iter()
            .zip(xi_dot)
            .map(|(s, v)| {
                if *v == 0.0 {
                    f64::INFINITY
                } else {
                    s / v.abs()
                }
            })
            .fold(f64::INFINITY, f64::min);
        (0..n)
            .map(|i| {
                let along = |t: f64| {
                    let x: Vec<f64> = xi.iter().zip(xi_dot).map(|(a, v)| a + t * v).collect();
                    momentum(&x, i)
                };
                let pdot = if tau.is_finite() {
                    d4(&along, tau)
                } else {
                    0.0
                };
                let shift = |t: f64| {
                    let mut x = xi.to_vec();
                    x[i] += t;
                    self.kinetic(&x, xi_dot)
                };
                pdot - d4(&shift, steps[i])
            })
            .collect()
    }

    /// Hessian of the total potential at ξ: Im V(ξ + i h e_i + δ e_j)/h is ∂V/∂ξ_i exactly
    /// (complex step); its derivative along e_j by the 4th-order central difference with a
    /// step δ_j that turns every angle of the configuration by at most 1e-3 rad: 1e-3 for θ,
    /// 1e-3 / max(|φ_j'|) for q_j (so the payload's cos(ψ + u2'(l2)) and the slopes move by
    /// 1e-3): truncation δ⁴ V⁽⁵⁾/30 ~ 1e-13 of the entries, round-off ~1e-16/1e-3 of the
    /// gradient.
    pub fn potential_hessian(&self, xi: &[f64]) -> nalgebra::DMatrix<f64> {
        let n = xi.len();
        let steps = self.steps();
        let grad_i = |i: usize, j: usize, t: f64| {
            let z: Vec<C> = (0..n)
                .map(|k| {
                    let re = xi[k] + if k == j { t } else { 0.0 };
                    C::new(re, if k == i { H } else { 0.0 })
                })
                .collect();
            self.potential_c(&z).im / H
        };
        let mut h = nalgebra::DMatrix::zeros(n, n);
        for i in 0..n {
            for (j, &delta) in steps.iter().enumerate() {
                h[(i, j)] = (-grad_i(i, j, 2.0 * delta) + 8.0 * grad_i(i, j, delta)
                    - 8.0 * grad_i(i, j, -delta)
                    + grad_i(i, j, -2.0 * delta))
                    / (12.0 * delta);
            }
        }
        h
    }

    /// Total mass [kg].
    pub fn total_mass(&self) -> f64 {
        self.links[0].mass() + self.links[1].mass() + self.joint_mass + self.payload_mass
    }
}

/// Simple 64-bit LCG (Knuth's MMIX constants), fixed seed: uniform in [-1, 1).
pub struct Lcg(pub u64);

impl Lcg {
    /// The next number, uniform in [-1, 1).
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// Numbers for the log: `[a, b, ..]` in exponent or fixed format.
pub fn list(v: &[f64], exp: bool) -> String {
    let items: Vec<String> = v
        .iter()
        .map(|x| {
            if exp {
                format!("{x:.3e}")
            } else {
                format!("{x:.3}")
            }
        })
        .collect();
    format!("[{}]", items.join(", "))
}
