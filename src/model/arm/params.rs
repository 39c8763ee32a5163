//! The resolved physical description of a planar two-link flexible arm (Maizza-Neto 1974,
//! sec. 2.1 and Fig. 2.1): numbers only, in one consistent unit set (SI, or the thesis's
//! nondimensional groups), angles in radians. Built from a scenario by `scenario`, turned
//! into matrices by [`crate::model::arm::twolink`].

use serde::{Deserialize, Serialize};

/// Where the clamped-free mode roots λ_r l come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModeRoots {
    /// Roots of 1 + cos x cosh x = 0 to machine precision.
    Exact,
    /// The 1974 program's values: 1.875, 4.694, then the exact roots rounded to 4 decimals.
    Thesis,
}

impl ModeRoots {
    /// The scenario file's name of the variant.
    pub fn name(&self) -> &'static str {
        match self {
            ModeRoots::Exact => "exact",
            ModeRoots::Thesis => "thesis",
        }
    }
}

impl KineticEnergy {
    /// The scenario file's name of the variant.
    pub fn name(&self) -> &'static str {
        match self {
            KineticEnergy::Full => "full",
            KineticEnergy::Thesis => "thesis",
            KineticEnergy::NoForeshortening => "no-foreshortening",
        }
    }
}

impl Potential {
    /// The scenario file's name of the variant.
    pub fn name(&self) -> &'static str {
        match self {
            Potential::Thesis => "thesis",
            Potential::Consistent => "consistent",
        }
    }
}

/// Which kinetic energy the mass matrix is the Hessian of (notes/errata.md items 3 and 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KineticEnergy {
    /// The kinetic energy to second order in the deflections with the links' foreshortening
    /// (a point at arc length s lies s − ½∫₀ˢ u'² dσ along its link): the exact energy of the
    /// thesis's kinematics, payload as a rigid body, plus the foreshortening velocity terms
    /// (centrifugal stiffening, errata 6; [`crate::model::arm::foreshortening`]).
    Full,
    /// Eq. 2.23 as printed: second-order terms and the payload rotary cross term dropped.
    Thesis,
    /// The exact kinetic energy of the thesis's kinematics without foreshortening: spin
    /// softening ½ψ̇²∫μu² without the stiffening that balances it — the classic error of
    /// Kane, Ryan & Banerjee (1987), kept only as a documented variant for comparison.
    NoForeshortening,
}

/// Which gravity potential the model uses (errata 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Potential {
    /// Eq. 2.14: gravity on the rigid angles only, V_g = g[(m1/2 + mj + m2 + mp) l1 (1 − cos θ1)
    /// + (m2/2 + mp) l2 (1 − cos(θ1 + θ2))], the payload a point mass at the tip.
    Thesis,
    /// The exact gravity potential of the foreshortened kinematics, −g Σ∫X dm (X inertial,
    /// downward), with the payload's centre of mass: to second order in the deflections,
    /// ½ g cos ψ_k ∫ T_k(σ) u_k'(σ)² dσ per link — tension stiffens a hanging link.
    Consistent,
}

/// The four switches that select the 1974 model or the consistent one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Formulation {
    /// Source of the mode roots.
    pub mode_roots: ModeRoots,
    /// Whether the elbow motor's reaction torque acts on the tip of link 1 (Q_q1i = -τ2 φ'1i(l1)).
    pub elbow_reaction: bool,
    /// Kinetic-energy variant.
    pub kinetic_energy: KineticEnergy,
    /// Gravity potential variant.
    pub potential: Potential,
}

impl Formulation {
    /// The preset that reproduces the thesis's tables and its model with gravity: thesis
    /// roots, no elbow reaction, thesis kinetic energy, thesis potential.
    pub const MAIZZA_NETO_1974: Formulation = Formulation {
        mode_roots: ModeRoots::Thesis,
        elbow_reaction: false,
        kinetic_energy: KineticEnergy::Thesis,
        potential: Potential::Thesis,
    };
    /// The physically consistent model: exact roots, elbow reaction, full kinetic energy and
    /// consistent potential (both with foreshortening).
    pub const CONSISTENT: Formulation = Formulation {
        mode_roots: ModeRoots::Exact,
        elbow_reaction: true,
        kinetic_energy: KineticEnergy::Full,
        potential: Potential::Consistent,
    };

    /// The formulation's terms in words, one line per switch (for `check` and the
    /// Parameters pane).
    pub fn terms(&self) -> [(&'static str, &'static str); 4] {
        [
            (
                "mode_roots",
                match self.mode_roots {
                    ModeRoots::Exact => "exact roots of 1 + cos x cosh x = 0",
                    ModeRoots::Thesis => "the 1974 program's 1.875, 4.694, ...",
                },
            ),
            (
                "elbow_reaction",
                if self.elbow_reaction {
                    "elbow torque also acts on link 1's tip"
                } else {
                    "elbow torque on theta2 only (1974)"
                },
            ),
            (
                "kinetic_energy",
                match self.kinetic_energy {
                    KineticEnergy::Full => "exact, foreshortening (centrifugal stiffening)",
                    KineticEnergy::Thesis => "eq. 2.23 as printed",
                    KineticEnergy::NoForeshortening => "no foreshortening (spin softening only)",
                },
            ),
            (
                "potential",
                match self.potential {
                    Potential::Thesis => "eq. 2.14: gravity on theta1, theta2 only",
                    Potential::Consistent => "exact, foreshortening (tension stiffening)",
                },
            ),
        ]
    }

    /// The preset name this formulation equals, if any.
    pub fn preset_name(&self) -> Option<&'static str> {
        if *self == Self::MAIZZA_NETO_1974 {
            Some("maizza-neto-1974")
        } else if *self == Self::CONSISTENT {
            Some("consistent")
        } else {
            None
        }
    }
}

/// One uniform link.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinkParams {
    /// Length l_i [m].
    pub length: f64,
    /// Bending stiffness E I_i [N m²].
    pub ei: f64,
    /// Mass per unit length μ_i [kg/m].
    pub mass_per_length: f64,
    /// (r_i² + r_e²)/4 [m²] of the hollow section (radii), the thesis's rotary-inertia term;
    /// 0 when no section is given.
    pub section_radius2: f64,
}

impl LinkParams {
    /// Link mass m_i = μ_i l_i [kg].
    pub fn mass(&self) -> f64 {
        self.mass_per_length * self.length
    }
    /// Rigid rotary inertia about the root: m ((r_i² + r_e²)/4 + l²/3) [kg m²] (FORTRAN J0/J01).
    pub fn root_inertia(&self) -> f64 {
        self.mass() * (self.section_radius2 + self.length * self.length / 3.0)
    }
}

/// The payload at the tip of link 2: a rigid body whose centre of mass lies `length`/2
/// beyond the tip along the tip tangent (thesis l_p).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct PayloadParams {
    /// Mass m_p [kg].
    pub mass: f64,
    /// Rotary inertia about its own centre of mass J_xxp [kg m²].
    pub inertia: f64,
    /// Length l_p along link 2 [m].
    pub length: f64,
}

impl PayloadParams {
    /// Offset d = l_p/2 of the centre of mass beyond the tip [m].
    pub fn offset(&self) -> f64 {
        0.5 * self.length
    }
    /// Rotary inertia about the tip of link 2, JP = m_p d² + J_xxp [kg m²].
    pub fn tip_inertia(&self) -> f64 {
        self.mass * self.offset().powi(2) + self.inertia
    }
}

/// The whole arm: links, lumped masses, gravity, operating point, formulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArmParams {
    /// Shoulder link first.
    pub links: [LinkParams; 2],
    /// Assumed clamped-free modes per link, 1..=8.
    pub modes_per_link: usize,
    /// Lumped mass at the elbow m_j [kg].
    pub joint_mass: f64,
    /// Shoulder motor rotor inertia J_m [kg m²].
    pub motor_inertia: f64,
    /// Gravity acceleration along inertial X [m/s²].
    pub gravity: f64,
    /// Payload (zero mass and inertia when absent).
    pub payload: PayloadParams,
    /// Operating point θ1 [rad].
    pub theta1: f64,
    /// Operating point θ2 [rad], from the root tangent of link 1.
    pub theta2: f64,
    /// Operating point joint rates [θ̇1, θ̇2] [rad per time unit]: the steady rotation the
    /// linear model is taken about (zero: at rest).
    pub rate: [f64; 2],
    /// Model switches.
    pub formulation: Formulation,
    /// Modal damping ratios ζ per mode (link 1 modes first, then link 2); empty = undamped.
    pub modal_damping: Vec<f64>,
}

impl ArmParams {
    /// Number of generalized coordinates 2N + 2.
    pub fn dof(&self) -> usize {
        2 * self.modes_per_link + 2
    }
    /// Number of states 4N + 4.
    pub fn states(&self) -> usize {
        2 * self.dof()
    }
    /// State names in the thesis's order: θ1, θ2, q11..q1N, q21..q2N, then the rates.
    pub fn state_names(&self) -> Vec<String> {
        let n = self.modes_per_link;
        let mut pos = vec!["theta1".to_string(), "theta2".to_string()];
        for link in 1..=2 {
            for i in 1..=n {
                pos.push(format!("q{link}{i}"));
            }
        }
        let rates: Vec<String> = pos.iter().map(|s| format!("{s}_dot")).collect();
        pos.extend(rates);
        pos
    }
}
