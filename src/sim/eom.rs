//! The nonlinear equations of motion of the two-link arm (Maizza-Neto 1974, sec. 2.4-2.5,
//! derived here from the Lagrangian for N modes per link):
//!
//!   M(ξ) ξ̈ + h(ξ, ξ̇) + K ξ + g(ξ) + C ξ̇ = Q τ,
//!
//! ξ = [θ1, θ2, q11..q1N, q21..q2N] [rad, m]; M = R C(z) Rᵀ + D from
//! [`TwoLink::assemble_mass`] (model::arm::mass); the velocity terms h = Ṁ ξ̇ − ½ ∂(ξ̇ᵀ M ξ̇)/∂ξ
//! (Christoffel symbols of the kinetic energy) computed exactly by one pass of forward-mode
//! duals over the seven configuration scalars z through the same assembly code: with
//! y = C v, v = Rᵀ ξ̇, Ṁ ξ̇ = R Σ_j (∂y/∂z_j) ż_j and ∂(ξ̇ᵀMξ̇)/∂z_j = v·∂y/∂z_j, so the
//! work does not grow with the number of modes beyond the products with R; g = ∂V_g/∂ξ from
//! [`TwoLink::gravity_gradient`]; K = [`TwoLink::stiffness`]; C = [`TwoLink::damping`]
//! (modal damping ratios, zero by default); Q = [`TwoLink::input_matrix`]. This holds for
//! every formulation switch, since each switch only changes M's terms or Q.
//! [`Eom::accelerations_into`] allocates nothing: its buffers are an [`EomWork`] made once.
//! Units: those of the arm's parameters (SI, or nondimensional).

use crate::model::arm::KineticEnergy;
use crate::model::arm::mass::{BASIS, MassScalar, MassSink, MassVars, Row};
use crate::model::arm::twolink::TwoLink;
use crate::sim::dual::DualV;
use nalgebra::{DMatrix, DVector};

/// Accumulates y = C v (duals over the active configuration scalars) and C's values,
/// v = Rᵀ ξ̇ fixed.
struct RhsSink<const K: usize> {
    v: [f64; BASIS],
    y: [DualV<K>; BASIS],
    c: [[f64; BASIS]; BASIS],
}

impl<const K: usize> MassSink<DualV<K>> for RhsSink<K> {
    #[inline]
    fn outer(&mut self, c: DualV<K>, r: &Row<DualV<K>>, s: &Row<DualV<K>>) {
        let mut sv = DualV::<K>::cst(0.0);
        for j in s.indices() {
            sv = sv + s.c[j].scale(self.v[j]);
        }
        let k = c * sv;
        for i in r.indices() {
            self.y[i] = self.y[i] + k * r.c[i];
            let ci = c.v * r.c[i].v;
            for j in s.indices() {
                self.c[i][j] += ci * s.c[j].v;
            }
        }
    }
}

/// Cholesky factor in place (column-major n × n, lower triangle overwritten by L, M = L
/// Lᵀ); false when M is not positive definite (a pivot ≤ 0 or not finite). Allocates nothing.
pub(crate) fn cholesky_factor(m: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let mut d = m[j * n + j];
        for k in 0..j {
            d -= m[k * n + j] * m[k * n + j];
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        m[j * n + j] = d;
        for i in j + 1..n {
            let mut s = m[j * n + i];
            for k in 0..j {
                s -= m[k * n + i] * m[k * n + j];
            }
            m[j * n + i] = s / d;
        }
    }
    true
}

/// Solve L Lᵀ x = b in place with the factor of [`cholesky_factor`]: L y = b, then Lᵀ x = y.
pub(crate) fn cholesky_substitute(m: &[f64], n: usize, b: &mut [f64]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= m[k * n + i] * b[k];
        }
        b[i] = s / m[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= m[i * n + k] * b[k];
        }
        b[i] = s / m[i * n + i];
    }
}

/// Solve M x = b in place for symmetric positive definite M (its lower triangle overwritten by
/// the Cholesky factor); false when M is not positive definite.
fn cholesky_solve(m: &mut [f64], n: usize, b: &mut [f64]) -> bool {
    if !cholesky_factor(m, n) {
        return false;
    }
    cholesky_substitute(m, n, b);
    true
}

/// The equations of motion of one arm, with K, C and Q precomputed.
#[derive(Debug, Clone)]
pub struct Eom {
    /// The arm model.
    pub arm: TwoLink,
    /// Diagonal of the elastic stiffness K [N m/rad, N/m].
    stiffness: Vec<f64>,
    /// Diagonal of the modal damping C [N m s/rad, N s/m].
    damping: Vec<f64>,
    /// Q, (2N+2) × 2.
    input: DMatrix<f64>,
}

/// Buffers of one right-hand-side evaluation: h and the mass matrix (column-major).
#[derive(Debug, Clone)]
pub struct EomWork {
    /// The velocity terms h(ξ, ξ̇) of the last evaluation [N m, N].
    pub h: Vec<f64>,
    m: Vec<f64>,
}

impl EomWork {
    /// The mass matrix of the last [`Eom::mass_and_forces_into`] (column-major, (2N+2)²).
    pub fn mass(&self) -> &[f64] {
        &self.m
    }

    /// The mass matrix buffer, writable (a constrained solve factors it in place).
    pub(crate) fn mass_mut(&mut self) -> &mut [f64] {
        &mut self.m
    }
}

/// Accelerations and the velocity terms at one state.
#[derive(Debug, Clone)]
pub struct Accel {
    /// ξ̈ [rad/s², m/s²].
    pub acc: DVector<f64>,
    /// h(ξ, ξ̇) [N m, N].
    pub h: DVector<f64>,
}

impl Eom {
    /// Precompute the constant matrices of an arm.
    pub fn new(arm: TwoLink) -> Eom {
        Eom {
            stiffness: arm.stiffness().diagonal().as_slice().to_vec(),
            damping: arm.damping().diagonal().as_slice().to_vec(),
            input: arm.input_matrix(),
            arm,
        }
    }

    /// Number of generalized coordinates 2N + 2.
    pub fn dof(&self) -> usize {
        self.arm.dof()
    }

    /// Generalized forces Q τ of the joint torques τ = [shoulder, elbow] [N m].
    pub fn generalized_forces(&self, tau: [f64; 2]) -> DVector<f64> {
        self.input.column(0) * tau[0] + self.input.column(1) * tau[1]
    }

    /// The velocity terms h(ξ, ξ̇) written into `h` (length 2N + 2), and the coefficient
    /// matrix C(z) of M at ξ returned: one dual pass (module doc) over the configuration
    /// scalars the formulation's M depends on (all seven with the full kinetic energy; θ2,
    /// u1E, u2E and S2 with the thesis's).
    pub fn velocity_terms_into(
        &self,
        xi: &[f64],
        xi_dot: &[f64],
        h: &mut [f64],
    ) -> [[f64; BASIS]; BASIS] {
        let c = self.basis_velocity_terms_into(xi, xi_dot, h);
        if let Some(f) = &self.arm.foreshortening {
            f.add_velocity_terms(xi, xi_dot, h);
        }
        c
    }

    /// [`Eom::velocity_terms_into`] without the foreshortening's part (the basis form only).
    fn basis_velocity_terms_into(
        &self,
        xi: &[f64],
        xi_dot: &[f64],
        h: &mut [f64],
    ) -> [[f64; BASIS]; BASIS] {
        match self.arm.params.formulation.kinetic_energy {
            KineticEnergy::Full | KineticEnergy::NoForeshortening => {
                self.velocity_terms_lanes(&[0, 1, 2, 3, 4, 5, 6], xi, xi_dot, h)
            }
            KineticEnergy::Thesis => self.velocity_terms_lanes(&[0, 1, 2, 4], xi, xi_dot, h),
        }
    }

    /// [`Eom::velocity_terms_into`] with dual lane p carrying configuration scalar vars[p];
    /// the others are held constant (M must not depend on them).
    fn velocity_terms_lanes<const K: usize>(
        &self,
        vars: &[usize; K],
        xi: &[f64],
        xi_dot: &[f64],
        h: &mut [f64],
    ) -> [[f64; BASIS]; BASIS] {
        let arm = &self.arm;
        h.fill(0.0);
        let z = arm.mass_vars(xi);
        let mut sink = RhsSink::<K> {
            v: arm.basis_dot(xi_dot),
            y: [DualV::cst(0.0); BASIS],
            c: [[0.0; BASIS]; BASIS],
        };
        let mut seeded = MassVars(z.0.map(DualV::<K>::cst));
        for (p, &j) in vars.iter().enumerate() {
            seeded.0[j] = DualV::var(z.0[j], p);
        }
        arm.assemble_mass(&seeded, &mut sink);
        let zdot = arm.mass_vars_rate(xi, xi_dot, &sink.v);
        // Ṁ ξ̇ = R Σ_j (∂y/∂z_j) ż_j.
        let ydot: [f64; BASIS] =
            std::array::from_fn(|i| (0..K).map(|p| sink.y[i].d[p] * zdot[vars[p]]).sum());
        arm.basis_add(&ydot, h);
        // − ½ ∂(ξ̇ᵀ M ξ̇)/∂ξ = − ½ Σ_j (v · ∂y/∂z_j) ∇z_j.
        for (p, &j) in vars.iter().enumerate() {
            let g: f64 = (0..BASIS).map(|i| sink.v[i] * sink.y[i].d[p]).sum();
            if g != 0.0 {
                arm.mass_var_gradient_add(j, -0.5 * g, xi, h);
            }
        }
        sink.c
    }

    /// The velocity terms h(ξ, ξ̇) = Ṁ ξ̇ − ½ ∂(ξ̇ᵀ M ξ̇)/∂ξ (Coriolis and centrifugal forces),
    /// exact (dual numbers, no finite differences).
    pub fn velocity_terms(&self, xi: &[f64], xi_dot: &[f64]) -> DVector<f64> {
        let mut h = DVector::zeros(xi.len());
        self.velocity_terms_into(xi, xi_dot, h.as_mut_slice());
        h
    }

    /// A work space for [`Eom::accelerations_into`].
    pub fn work(&self) -> EomWork {
        let n = self.dof();
        EomWork {
            h: vec![0.0; n],
            m: vec![0.0; n * n],
        }
    }

    /// The two sides of the equations of motion at (ξ, ξ̇) without the joint torques: M(ξ)
    /// into `work.m` (column-major (2N+2)², read it with [`EomWork::mass`]) and the forces
    /// f = −h − K ξ − g − C ξ̇ into `f` (length 2N + 2) [N m, N], h left in `work.h`; then
    /// M ξ̈ = f + Q τ. Allocates nothing.
    pub fn mass_and_forces_into(
        &self,
        work: &mut EomWork,
        xi: &[f64],
        xi_dot: &[f64],
        f: &mut [f64],
    ) {
        let n = xi.len();
        let EomWork { h, m } = work;
        let c = self.basis_velocity_terms_into(xi, xi_dot, h);
        self.arm.expand_mass(&c, m);
        if let Some(fs) = &self.arm.foreshortening {
            fs.add_mass_and_velocity_terms(xi, xi_dot, m, h);
        }
        for i in 0..n {
            f[i] = -h[i] - self.stiffness[i] * xi[i] - self.damping[i] * xi_dot[i];
        }
        self.arm.gravity_gradient_add(xi, -1.0, f);
    }

    /// The generalized-force matrix Q, (2N+2) × 2: column j is joint torque j's work row.
    pub fn input(&self) -> &DMatrix<f64> {
        &self.input
    }

    /// ξ̈ from M ξ̈ = Q τ − h − K ξ − g − C ξ̇ written into `acc` (length 2N + 2), h left in
    /// `work.h`; false when M is not positive definite. Allocates nothing.
    pub fn accelerations_into(
        &self,
        work: &mut EomWork,
        xi: &[f64],
        xi_dot: &[f64],
        tau: [f64; 2],
        acc: &mut [f64],
    ) -> bool {
        let n = xi.len();
        self.mass_and_forces_into(work, xi, xi_dot, acc);
        let q = self.input.as_slice();
        for i in 0..n {
            acc[i] += q[i] * tau[0] + q[n + i] * tau[1];
        }
        cholesky_solve(&mut work.m, n, acc)
    }

    /// ξ̈ from M ξ̈ = Q τ − h − K ξ − g − C ξ̇; `None` when M is not positive definite.
    pub fn accelerations(&self, xi: &[f64], xi_dot: &[f64], tau: [f64; 2]) -> Option<Accel> {
        let mut work = self.work();
        let mut acc = DVector::zeros(xi.len());
        self.accelerations_into(&mut work, xi, xi_dot, tau, acc.as_mut_slice())
            .then(|| Accel {
                acc,
                h: DVector::from_vec(work.h),
            })
    }

    /// Total energy T + V [J]: kinetic ½ ξ̇ᵀ M ξ̇, elastic ½ ξᵀ K ξ and gravity.
    pub fn energy(&self, xi: &[f64], xi_dot: &[f64]) -> f64 {
        self.arm.kinetic_energy(xi, xi_dot) + self.arm.potential_energy(xi)
    }

    /// The mass matrix at ξ.
    pub fn mass_matrix(&self, xi: &[f64]) -> DMatrix<f64> {
        self.arm.mass_matrix(xi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    fn eom(n: usize, consistent: bool) -> Eom {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/example3.toml");
        let mut sets = vec![format!("arm.modes_per_link={n}")];
        if consistent {
            sets.push("arm.formulation.preset=consistent".into());
            sets.push("arm.formulation.kinetic_energy=full".into());
            sets.push("arm.formulation.elbow_reaction=true".into());
            sets.push("arm.formulation.mode_roots=exact".into());
        }
        let s = Scenario::load(std::path::Path::new(path))
            .unwrap()
            .with_sets(&sets)
            .unwrap();
        Eom::new(TwoLink::new(s.arm_params().unwrap()))
    }

    /// A moving, deflected state with every entry nonzero.
    fn state(dof: usize) -> (Vec<f64>, Vec<f64>) {
        let xi = (0..dof)
            .map(|i| {
                if i < 2 {
                    0.4 + 0.3 * i as f64
                } else {
                    0.02 / i as f64
                }
            })
            .collect();
        let v = (0..dof)
            .map(|i| {
                if i < 2 {
                    0.7 - 1.1 * i as f64
                } else {
                    0.05 * (i as f64 - 3.5)
                }
            })
            .collect();
        (xi, v)
    }

    /// h_i = Σ_jk (∂M_ij/∂ξ_k − ½ ∂M_jk/∂ξ_i) ξ̇_j ξ̇_k with ∂M by central differences of
    /// `mass_matrix` (an independent route: no duals). Step 1e-5 on entries of size 1e-2..1:
    /// truncation ~1e-10 relative, round-off ~1e-11; tolerance 1e-7 of ‖h‖.
    #[test]
    fn velocity_terms_match_finite_differences_of_m() {
        for (n, consistent) in [(1, false), (2, false), (2, true), (4, true)] {
            let e = eom(n, consistent);
            let dof = e.dof();
            let (xi, v) = state(dof);
            let step = 1e-5;
            let dm: Vec<DMatrix<f64>> = (0..dof)
                .map(|k| {
                    let (mut p, mut m) = (xi.clone(), xi.clone());
                    p[k] += step;
                    m[k] -= step;
                    (e.mass_matrix(&p) - e.mass_matrix(&m)) / (2.0 * step)
                })
                .collect();
            let mut want = vec![0.0; dof];
            for (i, w) in want.iter_mut().enumerate() {
                for j in 0..dof {
                    for k in 0..dof {
                        *w += (dm[k][(i, j)] - 0.5 * dm[i][(j, k)]) * v[j] * v[k];
                    }
                }
            }
            let got = e.velocity_terms(&xi, &v);
            let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(scale > 1e-3, "test state too slow: {scale}");
            for i in 0..dof {
                assert!(
                    (got[i] - want[i]).abs() < 1e-7 * scale,
                    "N = {n}, consistent = {consistent}, h[{i}] = {} vs {}",
                    got[i],
                    want[i]
                );
            }
        }
    }

    /// The in-place Cholesky solve against nalgebra's on the arm's own mass matrix: the same
    /// factorization, so agreement to 1e-12 relative (M's condition number is ~1e3).
    #[test]
    fn accelerations_match_a_dense_solve() {
        for n in [1, 2, 8] {
            let e = eom(n, true);
            let dof = e.dof();
            let (xi, v) = state(dof);
            let tau = [0.3, -0.2];
            let a = e.accelerations(&xi, &v, tau).expect("M > 0");
            let m = e.mass_matrix(&xi);
            let f = e.generalized_forces(tau)
                - &a.h
                - e.arm.stiffness() * DVector::from_column_slice(&xi)
                - e.arm.damping() * DVector::from_column_slice(&v)
                - e.arm.gravity_gradient(&xi);
            let want = m.cholesky().expect("M > 0").solve(&f);
            let err = (&a.acc - &want).norm() / want.norm();
            assert!(err < 1e-12, "N = {n}: relative error {err:e}");
        }
    }

    /// A mass matrix that is not positive definite is reported, not solved.
    #[test]
    fn indefinite_mass_is_refused() {
        let mut m = vec![1.0, 2.0, 2.0, 1.0];
        let mut b = vec![1.0, 1.0];
        assert!(!cholesky_solve(&mut m, 2, &mut b));
    }
}
