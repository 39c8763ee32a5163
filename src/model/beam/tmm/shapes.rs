//! Mode shapes of the transfer-matrix beam at a natural frequency (Girvin 1992 Appendix D,
//! after Majette 1985), by orthonormalized marching (Godunov/Conte): the 2-dimensional set
//! of base states allowed by the base boundary condition is carried along the beam as an
//! orthonormal 4×2 basis Q_k with B_k Q_(k−1) = Q_k R_k; the tip condition picks the
//! combination c_N, and c_(k−1) = R_k⁻¹ c_k recovers every station without the e^(βL)
//! growth that ruins a plain forward product beyond the first few modes.
//!
//! Reported convention: displacement w, slope dw/dx, moment EI·d²w/dx², shear d(moment)/dx,
//! i.e. the negated thesis state −(−w, ψ, M, V) (eq. D.1: ψ = −dw/dx, M = −EI w'',
//! V = −(EI w'')'). Ratios between entries are those of Appendix D's state matrices.
//! Normalization: max |displacement| = 1; sign such that the tip displacement is positive,
//! or, when the tip does not move (|w(L)| < 1e-6, e.g. pinned tip), such that the largest
//! displacement (the first, base side, among equals) is positive.

use super::element::{self, Chain, Element};
use serde::Serialize;

/// The state at one station of a mode shape.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShapePoint {
    /// Distance from the base.
    pub x: f64,
    /// Index (0-based) of the element the point lies in (its end, for element ends).
    pub element: usize,
    /// Whether the point is an element end (or the base).
    pub node: bool,
    /// Displacement w, normalized.
    pub displacement: f64,
    /// Slope dw/dx.
    pub slope: f64,
    /// Bending moment EI·d²w/dx².
    pub moment: f64,
    /// Shear force d(moment)/dx.
    pub shear: f64,
}

/// A mode shape: the frequency and the states along the beam, base first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeShape {
    /// Natural frequency ω (rad/s).
    pub omega: f64,
    /// Stations: element ends and interior points, base to tip.
    pub points: Vec<ShapePoint>,
}

/// What the marching needs besides the chain.
pub(crate) struct Setup {
    pub omega: f64,
    /// Phase R√ω.
    pub phi: f64,
    /// Base free components.
    pub cols: (usize, usize),
    /// Tip zero components.
    pub rows: (usize, usize),
    /// Scaled-to-physical factors of (z, ψ, M, V).
    pub scale: [f64; 4],
}

type Basis = [[f64; 2]; 4];

fn mul(b: &[[f64; 4]; 4], q: &Basis) -> Basis {
    let mut y = [[0.0; 2]; 4];
    for (yi, bi) in y.iter_mut().zip(b) {
        for (j, yij) in yi.iter_mut().enumerate() {
            *yij = bi.iter().zip(q).map(|(bik, qk)| bik * qk[j]).sum();
        }
    }
    y
}

/// Gram-Schmidt with one reorthogonalization: y = Q·[[r11, r12], [0, r22]].
fn qr(mut y: Basis) -> (Basis, [f64; 3]) {
    let n0 = (0..4).map(|i| y[i][0] * y[i][0]).sum::<f64>().sqrt();
    for row in y.iter_mut() {
        row[0] /= n0;
    }
    let mut r12 = 0.0;
    for _ in 0..2 {
        let d: f64 = (0..4).map(|i| y[i][0] * y[i][1]).sum();
        for row in y.iter_mut() {
            row[1] -= d * row[0];
        }
        r12 += d;
    }
    let n1 = (0..4).map(|i| y[i][1] * y[i][1]).sum::<f64>().sqrt();
    for row in y.iter_mut() {
        row[1] /= n1;
    }
    (y, [n0, r12, n1])
}

struct Station {
    step: usize,
    q: Basis,
    x: f64,
    element: usize,
    node: bool,
}

/// Mode shape at `setup.omega`: see the module doc.
pub(crate) fn mode_shape(
    chain: &Chain,
    elements: &[Element],
    setup: Setup,
    interior: usize,
) -> ModeShape {
    let w4 = setup.phi.powi(4);
    let mut q: Basis = [[0.0; 2]; 4];
    q[setup.cols.0][0] = 1.0;
    q[setup.cols.1][1] = 1.0;
    let (q0, r0) = qr(mul(&element::point_matrix(w4, 0.0, chain.hub), &q));
    q = q0;
    let mut rs = vec![r0];
    let mut stations = vec![Station {
        step: 0,
        q,
        x: 0.0,
        element: 0,
        node: true,
    }];
    let segments = interior + 1;
    let mut x0 = 0.0;
    for (i, (el, phys)) in chain.elements.iter().zip(elements).enumerate() {
        let k = element::pieces(el, setup.phi / segments as f64).max(1);
        let b = element::element_matrix(w4, el, segments * k);
        for s in 0..segments {
            for _ in 0..k {
                let (qn, r) = qr(mul(&b, &q));
                q = qn;
                rs.push(r);
            }
            let last = s + 1 == segments;
            let x = if last {
                x0 + phys.length
            } else {
                x0 + phys.length * (s + 1) as f64 / segments as f64
            };
            stations.push(Station {
                step: rs.len() - 1,
                q,
                x,
                element: i,
                node: last,
            });
        }
        x0 += phys.length;
    }
    // Tip condition: rows `rows` of P_tip·Q·c vanish.
    let y = mul(
        &element::point_matrix(w4, chain.tip_mass, chain.tip_inertia),
        &q,
    );
    let (a, b) = (y[setup.rows.0], y[setup.rows.1]);
    let row = if a[0].hypot(a[1]) >= b[0].hypot(b[1]) {
        a
    } else {
        b
    };
    let n = row[0].hypot(row[1]);
    let mut c = if n > 0.0 {
        [-row[1] / n, row[0] / n]
    } else {
        [1.0, 0.0]
    };
    // Back substitution, c_(k−1) = R_k⁻¹ c_k.
    let mut states = vec![[0.0; 4]; stations.len()];
    let mut next = stations.len();
    for step in (0..rs.len()).rev() {
        while next > 0 && stations[next - 1].step == step {
            next -= 1;
            let qs = &stations[next].q;
            for (i, s) in states[next].iter_mut().enumerate() {
                *s = -(qs[i][0] * c[0] + qs[i][1] * c[1]) * setup.scale[i];
            }
        }
        let [r11, r12, r22] = rs[step];
        let c1 = c[1] / r22;
        c = [(c[0] - r12 * c1) / r11, c1];
    }
    let wmax = states.iter().fold(0.0f64, |m, s| m.max(s[0].abs()));
    let tip = states.last().map_or(0.0, |s| s[0]);
    let mut norm = if wmax > 0.0 { 1.0 / wmax } else { 1.0 };
    let signed = if (tip * norm).abs() >= 1e-6 {
        tip
    } else {
        states
            .iter()
            .map(|s| s[0])
            .find(|w| (w.abs() * norm - 1.0).abs() < 1e-12)
            .unwrap_or(1.0)
    };
    if signed < 0.0 {
        norm = -norm;
    }
    let points = stations
        .iter()
        .zip(&states)
        .map(|(st, s)| ShapePoint {
            x: st.x,
            element: st.element,
            node: st.node,
            displacement: s[0] * norm,
            slope: s[1] * norm,
            moment: s[2] * norm,
            shear: s[3] * norm,
        })
        .collect();
    ModeShape {
        omega: setup.omega,
        points,
    }
}
