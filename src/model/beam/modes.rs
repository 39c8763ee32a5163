//! Single-link assumed-modes model, the second way to the zeros of Girvin (1992): hub
//! rotation θ plus N clamped-free modes of a uniform link (Maizza-Neto 1974 eq. 2.18, see
//! [`crate::model::arm::modes`]), with the transfer-matrix model's hub inertia, tip mass and
//! tip rotary inertia; input the hub torque τ, output the tip displacement
//! y = Lθ + Σ φ_i(L) q_i. Any consistent units; frequencies in rad/s.
//!
//! Kinetic energy ½J_h θ̇² + ½∫μ(xθ̇ + Σφ_i q̇_i)² dx + ½m_t ẏ(L)² + ½J_t(θ̇ + Σφ_i'(L) q̇_i)²,
//! strain energy ½Σ EI∫φ_i''² q_i². The modes are clamped at the hub (φ_i'(0) = 0), so τ
//! does work on θ alone. State x = (q, q̇), q = (θ, q_1..q_N):
//! A = [[0, I], [−M⁻¹K, 0]], B = [0; M⁻¹e_θ], C = [c_y, 0], D = 0.
//! Transmission zeros are the finite generalized eigenvalues of the Rosenbrock pencil
//! [[A, B], [C, D]] − s [[I, 0], [0, 0]]; they converge to the transfer-matrix zeros as N
//! grows ([`zero_convergence`]).

use crate::linalg::generalized_eigenvalues;
use crate::model::arm::ModeRoots;
use crate::model::arm::modes::LinkModes;
use crate::model::beam::tmm::{Beam, BeamError, Boundary};
use nalgebra::{Complex, DMatrix};
use serde::Serialize;

/// A uniform flexible link on a hub, described by N assumed clamped-free modes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AssumedModes {
    /// Link length L.
    pub length: f64,
    /// Mass per unit length μ.
    pub mass_per_length: f64,
    /// Bending stiffness EI.
    pub ei: f64,
    /// Hub rotary inertia J_h (>= 0).
    pub hub_inertia: f64,
    /// Tip point mass m_t (>= 0).
    pub tip_mass: f64,
    /// Tip rotary inertia J_t (>= 0).
    pub tip_inertia: f64,
    /// Number of flexible modes N (>= 1).
    pub modes: usize,
}

/// The second-order model M q̈ + K q = e_θ τ, y = c_y·q of `AssumedModes::matrices`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalMatrices {
    /// Mass matrix M, (N+1)×(N+1), coordinates (θ, q_1..q_N).
    pub mass: DMatrix<f64>,
    /// Stiffness matrix K = diag(0, EI∫φ_i''²).
    pub stiffness: DMatrix<f64>,
    /// Output row c_y: tip displacement y = c_y·q = Lθ + Σ φ_i(L) q_i.
    pub output: Vec<f64>,
}

/// A single-input single-output state-space model ẋ = Ax + Bu, y = Cx + Du.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State matrix (n×n).
    pub a: DMatrix<f64>,
    /// Input matrix (n×1).
    pub b: DMatrix<f64>,
    /// Output matrix (1×n).
    pub c: DMatrix<f64>,
    /// Feedthrough (1×1).
    pub d: DMatrix<f64>,
}

impl AssumedModes {
    /// The model of a uniform beam (all elements equal) with its point elements and N modes.
    pub fn from_beam(beam: &Beam, modes: usize) -> Result<AssumedModes, BeamError> {
        let els = beam.elements();
        let first = els.first().ok_or(BeamError::NoElements)?;
        for (index, e) in els.iter().enumerate() {
            let same = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
            if !same(e.mass_per_length, first.mass_per_length) || !same(e.ei, first.ei) {
                return Err(BeamError::NotUniform { index });
            }
        }
        let (hub_inertia, tip_mass, tip_inertia) = beam.point_elements();
        let m = AssumedModes {
            length: beam.length(),
            mass_per_length: first.mass_per_length,
            ei: first.ei,
            hub_inertia,
            tip_mass,
            tip_inertia,
            modes,
        };
        m.validate()?;
        Ok(m)
    }

    /// Checks the fields (positive link data, non-negative point elements, N >= 1).
    pub fn validate(&self) -> Result<(), BeamError> {
        let beam = Beam::uniform(
            self.length,
            self.mass_per_length,
            self.ei,
            1,
            Boundary::PinnedFree,
        )?;
        beam.with_point_elements(self.hub_inertia, self.tip_mass, self.tip_inertia)?;
        if self.modes == 0 {
            return Err(BeamError::InvalidParameter {
                field: "modes",
                value: 0.0,
                reason: "the assumed-modes model needs at least one mode",
            });
        }
        Ok(())
    }

    /// The transfer-matrix beam with the same data (one element, pinned-free).
    pub fn beam(&self) -> Result<Beam, BeamError> {
        Beam::uniform(
            self.length,
            self.mass_per_length,
            self.ei,
            1,
            Boundary::PinnedFree,
        )?
        .with_point_elements(self.hub_inertia, self.tip_mass, self.tip_inertia)
    }

    /// Mass matrix M, stiffness matrix K ((N+1)×(N+1), coordinates (θ, q_1..q_N)) and the
    /// output row c_y (tip displacement).
    fn matrices(&self) -> Result<ModalMatrices, BeamError> {
        self.validate()?;
        let n = self.modes;
        let (l, mu) = (self.length, self.mass_per_length);
        let lm = LinkModes::new(l, self.ei, mu, n, ModeRoots::Exact);
        let (jt, mt) = (self.tip_inertia, self.tip_mass);
        let mut m = DMatrix::zeros(n + 1, n + 1);
        let mut k = DMatrix::zeros(n + 1, n + 1);
        m[(0, 0)] = self.hub_inertia + mu * l.powi(3) / 3.0 + mt * l * l + jt;
        for i in 0..n {
            let c = lm.nw[i] + mt * l * lm.tip[i] + jt * lm.slope[i];
            m[(0, i + 1)] = c;
            m[(i + 1, 0)] = c;
            for j in 0..n {
                let diag = if i == j { lm.modal_mass } else { 0.0 };
                m[(i + 1, j + 1)] =
                    diag + mt * lm.tip[i] * lm.tip[j] + jt * lm.slope[i] * lm.slope[j];
            }
            k[(i + 1, i + 1)] = lm.kw[i];
        }
        let mut output = vec![l];
        output.extend(&lm.tip);
        Ok(ModalMatrices {
            mass: m,
            stiffness: k,
            output,
        })
    }

    /// The state-space model (2N+2 states; input hub torque, output tip displacement).
    fn state_space(&self) -> Result<StateSpace, BeamError> {
        let ModalMatrices {
            mass: m,
            stiffness: k,
            output: cy,
        } = self.matrices()?;
        let n = m.nrows();
        let chol = m
            .clone()
            .cholesky()
            .ok_or(BeamError::ModalMassNotPositive)?;
        let mk = chol.solve(&k);
        let mut e0 = DMatrix::zeros(n, 1);
        e0[(0, 0)] = 1.0;
        let mb = chol.solve(&e0);
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        let mut b = DMatrix::zeros(2 * n, 1);
        let mut c = DMatrix::zeros(1, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            b[(n + i, 0)] = mb[(i, 0)];
            c[(0, i)] = cy[i];
            for j in 0..n {
                a[(n + i, j)] = -mk[(i, j)];
            }
        }
        Ok(StateSpace {
            a,
            b,
            c,
            d: DMatrix::zeros(1, 1),
        })
    }

    /// All finite transmission zeros of tip displacement / hub torque (Rosenbrock pencil).
    fn transmission_zeros(&self) -> Result<Vec<Complex<f64>>, BeamError> {
        let ss = self.state_space()?;
        let n = ss.a.nrows();
        let mut p = DMatrix::zeros(n + 1, n + 1);
        let mut e = DMatrix::zeros(n + 1, n + 1);
        p.view_mut((0, 0), (n, n)).copy_from(&ss.a);
        p.view_mut((0, n), (n, 1)).copy_from(&ss.b);
        p.view_mut((n, 0), (1, n)).copy_from(&ss.c);
        p[(n, n)] = ss.d[(0, 0)];
        for i in 0..n {
            e[(i, i)] = 1.0;
        }
        Ok(generalized_eigenvalues(&p, &e)?)
    }

    /// The right-half-plane real zeros s > 0 (rad/s), ascending: the transmission zeros
    /// with |Im s| <= 1e-6 |s| and Re s > 0.
    fn real_zeros(&self) -> Result<Vec<f64>, BeamError> {
        let mut z: Vec<f64> = self
            .transmission_zeros()?
            .into_iter()
            .filter(|z| z.re > 0.0 && z.im.abs() <= 1e-6 * z.norm())
            .map(|z| z.re)
            .collect();
        z.sort_by(f64::total_cmp);
        Ok(z)
    }

    /// Natural frequencies ω > 0 (rad/s) of K v = ω² M v, ascending (rigid mode dropped).
    pub fn natural_frequencies(&self) -> Result<Vec<f64>, BeamError> {
        let ModalMatrices {
            mass: m,
            stiffness: k,
            ..
        } = self.matrices()?;
        let vals = generalized_eigenvalues(&k, &m)?;
        let top = vals.iter().fold(0.0f64, |a, l| a.max(l.norm()));
        let mut w: Vec<f64> = vals
            .into_iter()
            .filter(|l| l.re > 1e-10 * top && l.im.abs() <= 1e-9 * l.norm())
            .map(|l| l.re.sqrt())
            .collect();
        w.sort_by(f64::total_cmp);
        Ok(w)
    }
}

/// One row of [`zero_convergence`]: the first zeros of an N-mode model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConvergenceRow {
    /// Number of assumed modes N.
    pub modes: usize,
    /// Its first real zeros s (rad/s), at most as many as the reference.
    pub zeros: Vec<f64>,
    /// |z_N − z_TMM| / z_TMM for each of them.
    pub relative_errors: Vec<f64>,
}

/// Assumed-modes zeros against the transfer-matrix zeros, N = 1..=max_modes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ZeroConvergence {
    /// The first `count` transfer-matrix zeros (rad/s).
    pub reference: Vec<f64>,
    /// One row per N.
    pub rows: Vec<ConvergenceRow>,
}

/// The convergence table of the first `count` zeros as N goes from 1 to `max_modes`.
pub fn zero_convergence(
    model: &AssumedModes,
    max_modes: usize,
    count: usize,
) -> Result<ZeroConvergence, BeamError> {
    let beam = model.beam()?;
    // Zero k of a uniform link lies near phase √2·π(k − ¼); search a little past count.
    let phi = std::f64::consts::SQRT_2 * std::f64::consts::PI * (count as f64 + 1.0);
    let to = (phi / beam.phase_coefficient()).powi(2);
    let mut reference = beam.zeros(0.0, to)?.roots;
    reference.truncate(count);
    let mut rows = Vec::new();
    for n in 1..=max_modes {
        let zeros: Vec<f64> = AssumedModes { modes: n, ..*model }
            .real_zeros()?
            .into_iter()
            .take(reference.len())
            .collect();
        let relative_errors = zeros
            .iter()
            .zip(&reference)
            .map(|(z, r)| (z - r).abs() / r)
            .collect();
        rows.push(ConvergenceRow {
            modes: n,
            zeros,
            relative_errors,
        });
    }
    Ok(ZeroConvergence { reference, rows })
}
