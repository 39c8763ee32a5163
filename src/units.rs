//! Unit systems and the 1974 thesis's nondimensionalization (Tables 4.1/4.2).
//!
//! `english` scenarios (ft, slug, s, lbf; Young's modulus in lbf/ft², density in slug/ft³)
//! are converted to SI on load. `nondimensional` scenarios hold the Table 4.2 groups and
//! are used as they are, as a consistent unit set with EI1 = l = μ = 1 (not enforced).
//! The scales: l = l1 + l2, μ = (μ1 l1 + μ2 l2)/l, w_d = sqrt(EI1/(μ l⁴)) (errata: the
//! thesis's eq. 4.2.2 prints l³), T_d = 2π/w_d.

use crate::model::arm::{ArmParams, LinkParams};
use serde::{Deserialize, Serialize};

/// How the numbers of a scenario are to be read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum UnitSystem {
    /// m, kg, s, N.
    Si,
    /// ft, slug, s, lbf (the 1974 thesis's).
    English,
    /// The 1974 thesis's nondimensional groups.
    Nondimensional,
    /// Numbers used as given in any consistent set (the 1992 thesis's in/lb/s).
    Consistent,
}

impl UnitSystem {
    /// The name used in files and output titles.
    pub fn name(&self) -> &'static str {
        match self {
            UnitSystem::Si => "si",
            UnitSystem::English => "english",
            UnitSystem::Nondimensional => "nondimensional",
            UnitSystem::Consistent => "consistent",
        }
    }

    /// Factor from this system's unit of `dim` to the internal one (SI for English input,
    /// 1 otherwise: SI, nondimensional and consistent numbers are used as given).
    pub fn to_internal(&self, dim: Dim) -> f64 {
        if *self == UnitSystem::English {
            dim.english_to_si()
        } else {
            1.0
        }
    }
}

/// Metres per foot (exact).
pub const FT: f64 = 0.3048;
/// Kilograms per slug (1 lbf s²/ft).
pub const SLUG: f64 = 14.593_902_937_206_364;
/// Newtons per pound-force (exact).
pub const LBF: f64 = 4.448_221_615_260_5;

/// A physical dimension, to convert between English and SI.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dim {
    /// Dimensionless (ratios, angles in degrees, counts).
    None,
    /// Length.
    Length,
    /// Mass.
    Mass,
    /// Mass per length.
    MassPerLength,
    /// Mass per volume.
    Density,
    /// Bending stiffness E I (force × length²).
    Stiffness,
    /// Stress (Young's modulus).
    Stress,
    /// Mass moment of inertia.
    Inertia,
    /// Acceleration.
    Acceleration,
    /// Time.
    Time,
    /// Torque (force × length): joint torques, torque limits, impulse magnitudes per time.
    Torque,
    /// Energy (force × length): work, kinetic and potential energy.
    Energy,
    /// Angle, in degrees in files.
    Angle,
    /// Angular frequency (rad/s, or units of w_d for nondimensional scenarios).
    Frequency,
}

/// The dimension of every numeric scenario key, by its last name (indices dropped):
/// the one table from key to unit that the checks, the workbench and the docs use.
pub const KEY_DIMENSIONS: &[(&str, Dim)] = &[
    ("theta1", Dim::Angle),
    ("theta2", Dim::Angle),
    ("design_theta2", Dim::Angle),
    ("start", Dim::Angle),
    ("length", Dim::Length),
    ("outer_diameter", Dim::Length),
    ("inner_diameter", Dim::Length),
    ("base_width", Dim::Length),
    ("tip_width", Dim::Length),
    ("height", Dim::Length),
    ("ei", Dim::Stiffness),
    ("mass_per_length", Dim::MassPerLength),
    ("youngs_modulus", Dim::Stress),
    ("density", Dim::Density),
    ("joint_mass", Dim::Mass),
    ("mass", Dim::Mass),
    ("tip_mass", Dim::Mass),
    ("motor_inertia", Dim::Inertia),
    ("inertia", Dim::Inertia),
    ("hub_inertia", Dim::Inertia),
    ("tip_inertia", Dim::Inertia),
    ("gravity", Dim::Acceleration),
    ("omega", Dim::Frequency),
    ("t_end", Dim::Time),
    ("dt", Dim::Time),
    ("duration", Dim::Time),
    ("torque_limit", Dim::Torque),
];

/// The dimension of a scenario key such as `arm.links[1].ei` (Dim::None when unlisted).
/// `simulation.input.magnitude` depends on the input kind and is listed as None.
fn dimension_of(key: &str) -> Dim {
    let last = key.rsplit('.').next().unwrap_or(key);
    let last = last.split('[').next().unwrap_or(last);
    KEY_DIMENSIONS
        .iter()
        .find(|(k, _)| *k == last)
        .map(|(_, d)| *d)
        .unwrap_or(Dim::None)
}

/// The unit symbol of a scenario key in a unit system (empty when dimensionless).
pub fn unit_of(key: &str, units: UnitSystem) -> &'static str {
    dimension_of(key).symbol(units)
}

impl Dim {
    /// SI value of one English unit of this dimension.
    fn english_to_si(&self) -> f64 {
        match self {
            Dim::None | Dim::Time => 1.0,
            Dim::Length => FT,
            Dim::Mass => SLUG,
            Dim::MassPerLength => SLUG / FT,
            Dim::Density => SLUG / (FT * FT * FT),
            Dim::Stiffness => LBF * FT * FT,
            Dim::Stress => LBF / (FT * FT),
            Dim::Inertia => SLUG * FT * FT,
            Dim::Acceleration => FT,
            Dim::Torque | Dim::Energy => LBF * FT,
            Dim::Angle | Dim::Frequency => 1.0,
        }
    }

    /// The unit symbol in a unit system.
    pub fn symbol(&self, units: UnitSystem) -> &'static str {
        use Dim::*;
        match units {
            UnitSystem::Si => match self {
                None => "",
                Length => "m",
                Mass => "kg",
                MassPerLength => "kg/m",
                Density => "kg/m^3",
                Stiffness => "N m^2",
                Stress => "Pa",
                Inertia => "kg m^2",
                Acceleration => "m/s^2",
                Time => "s",
                Torque => "N m",
                Energy => "J",
                Angle => "deg",
                Frequency => "rad/s",
            },
            UnitSystem::English => match self {
                None => "",
                Length => "ft",
                Mass => "slug",
                MassPerLength => "slug/ft",
                Density => "slug/ft^3",
                Stiffness => "lbf ft^2",
                Stress => "lbf/ft^2",
                Inertia => "slug ft^2",
                Acceleration => "ft/s^2",
                Time => "s",
                Torque => "lbf ft",
                Energy => "ft lbf",
                Angle => "deg",
                Frequency => "rad/s",
            },
            UnitSystem::Nondimensional => match self {
                Angle => "deg",
                Frequency => "w_d",
                Time => "1/w_d",
                _ => "",
            },
            UnitSystem::Consistent => match self {
                Angle => "deg",
                Frequency => "rad/s",
                _ => "",
            },
        }
    }
}

/// The Table 4.1 scales of an arm and the two derived quantities.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scales {
    /// EI1 [N m²].
    pub ei1: f64,
    /// Total length l = l1 + l2 [m].
    pub length: f64,
    /// Average mass per length μ [kg/m].
    pub mass_per_length: f64,
}

impl Scales {
    /// The scales of an arm.
    pub fn of(arm: &ArmParams) -> Scales {
        let [a, b] = arm.links;
        let length = a.length + b.length;
        let mu = (a.mass_per_length * a.length + b.mass_per_length * b.length) / length;
        Scales {
            ei1: a.ei,
            length,
            mass_per_length: mu,
        }
    }
    /// w_d = sqrt(EI1/(μ l⁴)) [rad/s].
    pub fn w_d(&self) -> f64 {
        (self.ei1 / (self.mass_per_length * self.length.powi(4))).sqrt()
    }
    /// T_d = 2π/w_d [s] (thesis Table 5.1).
    fn t_d(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.w_d()
    }
    /// Mass scale μ l [kg].
    pub fn mass(&self) -> f64 {
        self.mass_per_length * self.length
    }
    /// Inertia scale μ l³ [kg m²].
    pub fn inertia(&self) -> f64 {
        self.mass_per_length * self.length.powi(3)
    }
    /// Acceleration scale l w_d² [m/s²] (so that ḡ = g μ l³/EI1).
    pub fn acceleration(&self) -> f64 {
        self.length * self.w_d().powi(2)
    }
}

/// The nondimensional form of an arm (Table 4.2): every quantity divided by its scale.
pub fn nondimensionalize(arm: &ArmParams) -> (ArmParams, Scales) {
    let s = Scales::of(arm);
    (rescale(arm, &s, false), s)
}

/// The dimensional arm whose nondimensional form is `arm`, for the given scales.
pub fn dimensionalize(arm: &ArmParams, scales: &Scales) -> ArmParams {
    rescale(arm, scales, true)
}

fn rescale(arm: &ArmParams, s: &Scales, up: bool) -> ArmParams {
    let f = |x: f64, scale: f64| if up { x * scale } else { x / scale };
    let l2 = s.length * s.length;
    let link = |p: &LinkParams| LinkParams {
        length: f(p.length, s.length),
        ei: f(p.ei, s.ei1),
        mass_per_length: f(p.mass_per_length, s.mass_per_length),
        section_radius2: f(p.section_radius2, l2),
    };
    let mut out = arm.clone();
    out.links = [link(&arm.links[0]), link(&arm.links[1])];
    out.joint_mass = f(arm.joint_mass, s.mass());
    out.motor_inertia = f(arm.motor_inertia, s.inertia());
    out.gravity = f(arm.gravity, s.acceleration());
    out.payload.mass = f(arm.payload.mass, s.mass());
    out.payload.inertia = f(arm.payload.inertia, s.inertia());
    out.payload.length = f(arm.payload.length, s.length);
    out
}

/// The derived groups `check` prints, as (name, value) pairs in Table 4.2's order.
pub fn derived_groups(arm: &ArmParams) -> Vec<(&'static str, f64)> {
    let (nd, s) = nondimensionalize(arm);
    let [a, b] = nd.links;
    vec![
        ("EI2/EI1", b.ei),
        ("l1/l", a.length),
        ("l2/l", b.length),
        ("lp/l", nd.payload.length),
        ("mu1/mu", a.mass_per_length),
        ("mu2/mu", b.mass_per_length),
        ("mp/(mu l)", nd.payload.mass),
        ("mj/(mu l)", nd.joint_mass),
        ("Jp/(mu l^3)", nd.payload.inertia),
        ("Jm/(mu l^3)", nd.motor_inertia),
        ("g mu l^3/EI1", nd.gravity),
        ("EI1", s.ei1),
        ("l", s.length),
        ("mu", s.mass_per_length),
        ("w_d [rad/s]", s.w_d()),
        ("T_d = 2 pi/w_d [s]", s.t_d()),
    ]
}
