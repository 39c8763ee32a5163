//! The serde types of a scenario file; field names are the contract of spec/scenario.md.

pub use crate::design::{AngleFeedback, BaseKind, Method};
pub use crate::model::arm::{KineticEnergy, ModeRoots, Potential};
use crate::model::beam::taper::Discretization;
use crate::model::beam::tmm::Boundary;
pub use crate::sim::{InputKind, Integrator, Joint, Model, ProfileKind};
use crate::units::UnitSystem;
use serde::{Deserialize, Serialize};

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}
fn default_modes() -> usize {
    2
}
fn default_t_end() -> f64 {
    10.0
}
fn default_dt() -> f64 {
    0.001
}
fn default_discretization() -> Discretization {
    Discretization::HalfEnd
}

/// A whole scenario: a two-link arm or a beam, optionally a controller and a simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Required display name.
    pub name: String,
    /// Free text, e.g. the thesis table the numbers come from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// How to read the numbers.
    pub units: UnitSystem,
    /// The two-link arm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<ArmSpec>,
    /// The single transfer-matrix beam.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beam: Option<BeamSpec>,
    /// The controller.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<ControlSpec>,
    /// The time simulation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulation: Option<SimulationSpec>,
    /// Bounds on the work of one request (flexarm extension, see [`crate::limits`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<crate::limits::LimitsSpec>,
}

/// `[arm]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmSpec {
    /// Assumed clamped-free modes per link, 1..=8.
    #[serde(default = "default_modes")]
    pub modes_per_link: usize,
    /// Lumped elbow mass, >= 0.
    #[serde(default)]
    pub joint_mass: f64,
    /// Shoulder motor rotor inertia, >= 0.
    #[serde(default)]
    pub motor_inertia: f64,
    /// Gravity along inertial X, >= 0.
    #[serde(default)]
    pub gravity: f64,
    /// Operating point θ1 [deg].
    #[serde(default)]
    pub theta1: f64,
    /// Operating point θ2 [deg] from the root tangent of link 1.
    #[serde(default)]
    pub theta2: f64,
    /// Operating point joint rates [θ̇1, θ̇2] [deg per time unit] (flexarm extension): the
    /// steady rotation the linear model is taken about; default at rest.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<Vec<f64>>,
    /// Modal damping ratios (flexarm extension): link 1's modes then link 2's; missing
    /// entries are 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modal_damping: Option<Vec<f64>>,
    /// The model switches.
    #[serde(default)]
    pub formulation: FormulationSpec,
    /// Payload at the tip of link 2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub payload: Option<PayloadSpec>,
    /// Exactly two links, shoulder first.
    pub links: Vec<LinkSpec>,
}

/// `[arm.formulation]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FormulationSpec {
    /// Preset the switches below override.
    #[serde(default)]
    pub preset: Preset,
    /// Override: mode roots.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode_roots: Option<ModeRoots>,
    /// Override: elbow reaction on link 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elbow_reaction: Option<bool>,
    /// Override: kinetic energy variant.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kinetic_energy: Option<KineticEnergy>,
    /// Override: gravity potential variant.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub potential: Option<Potential>,
}

impl Default for FormulationSpec {
    fn default() -> Self {
        FormulationSpec {
            preset: Preset::Consistent,
            mode_roots: None,
            elbow_reaction: None,
            kinetic_energy: None,
            potential: None,
        }
    }
}

/// Formulation presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// Thesis roots, no elbow reaction, thesis kinetic energy, thesis potential.
    #[serde(rename = "maizza-neto-1974")]
    MaizzaNeto1974,
    /// Exact roots, elbow reaction, full kinetic energy, consistent potential.
    #[default]
    Consistent,
}

/// `[arm.payload]`, all >= 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct PayloadSpec {
    /// Mass.
    #[serde(default)]
    pub mass: f64,
    /// Rotary inertia about its centre of mass.
    #[serde(default)]
    pub inertia: f64,
    /// Length along link 2 (centre of mass at length/2 beyond the tip).
    #[serde(default)]
    pub length: f64,
}

/// `[[arm.links]]`: direct properties or material + hollow circular section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSpec {
    /// Length > 0.
    pub length: f64,
    /// Bending stiffness E I.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ei: Option<f64>,
    /// Mass per length.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_per_length: Option<f64>,
    /// Young's modulus (with density and diameters).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus: Option<f64>,
    /// Density, mass per volume.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// Outer diameter.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outer_diameter: Option<f64>,
    /// Inner diameter (0 for a solid section).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_diameter: Option<f64>,
}

/// `[control]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ControlSpec {
    /// The design method (default "none").
    #[serde(default)]
    pub method: Method,
    /// grg / rigid-diagonal: rigid-model frequencies ω1, ω2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega: Option<Vec<f64>>,
    /// grg / rigid-diagonal: damping ratios ζ1, ζ2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zeta: Option<Vec<f64>>,
    /// Elbow angle [deg] of the rigid design model; default arm.theta2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_theta2: Option<f64>,
    /// Which elbow angle is fed back.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_feedback: Option<AngleFeedback>,
    /// method "gains": explicit 2 × n matrix, u = K x.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gains: Option<Vec<Vec<f64>>>,
    /// simon-mitter: the controller the shifts start from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<BaseKind>,
    /// simon-mitter: the pole shifts, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shift: Vec<ShiftSpec>,
    /// robust: closed-loop poles, complex ones once as [re, im] with im > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub targets: Option<Vec<Vec<f64>>>,
    /// lqr: state weight, "identity" or the diagonal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<QWeight>,
    /// lqr: input weight diagonal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r: Option<Vec<f64>>,
}

/// One Simon-Mitter shift: a complex pair (from/to) or a real pair (from_real/to_real).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShiftSpec {
    /// [re, im] of the complex pole to move.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<Vec<f64>>,
    /// [re, im] target.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<Vec<f64>>,
    /// The two real poles to move.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_real: Option<Vec<f64>>,
    /// The two real targets.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to_real: Option<Vec<f64>>,
}

/// LQR state weight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum QWeight {
    /// "identity".
    Named(String),
    /// Diagonal entries.
    Diagonal(Vec<f64>),
}

/// `[simulation]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// The model simulated (default nonlinear).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<Model>,
    /// End time in the scenario's time unit (default 10).
    #[serde(default = "default_t_end")]
    pub t_end: f64,
    /// The integrator (default rk4).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integrator: Option<Integrator>,
    /// RK4 step, or output interval (default 0.001).
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// dopri5 relative tolerance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
    /// dopri5 absolute tolerance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub atol: Option<f64>,
    /// Symmetric torque limit per joint [shoulder, elbow] (flexarm extension), in the
    /// scenario's torque unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_limit: Option<Vec<f64>>,
    /// The input.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub input: Option<InputSpec>,
}

/// `[simulation.input]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputSpec {
    /// What drives the arm.
    pub kind: InputKind,
    /// Which joint (impulse, step, the driven joint of a prescribed input; the double
    /// parabola drives the elbow).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint: Option<Joint>,
    /// Prescribed input: the driven joint's profile.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<ProfileKind>,
    /// Prescribed spin-up: the steady rate Ωs [deg per time unit].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
    /// Impulse angular momentum, step torque, or final angle [deg].
    #[serde(default, skip_serializing_if = "is_zero")]
    pub magnitude: f64,
    /// Double parabola: manoeuvre time; prescribed spin-up: the spin-up time T.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Double parabola: start angle [deg].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<f64>,
    /// Initial state (n values).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub state: Option<Vec<f64>>,
}

/// `[beam]`: a single link as a chain of uniform elements.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamSpec {
    /// Boundary conditions at base and tip.
    pub boundary: Boundary,
    /// Rotary inertia at the base, >= 0.
    #[serde(default)]
    pub hub_inertia: f64,
    /// Tip point mass, >= 0.
    #[serde(default)]
    pub tip_mass: f64,
    /// Tip rotary inertia, >= 0.
    #[serde(default)]
    pub tip_inertia: f64,
    /// Explicit element chain, base first.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub elements: Vec<ElementSpec>,
    /// Generated linear taper.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub taper: Option<TaperSpec>,
    /// Search ranges.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search: Option<SearchSpec>,
}

/// `[[beam.elements]]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementSpec {
    /// Element length > 0.
    pub length: f64,
    /// Mass per length > 0.
    pub mass_per_length: f64,
    /// Bending stiffness (or area_moment + youngs_modulus).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ei: Option<f64>,
    /// Second moment of area.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area_moment: Option<f64>,
    /// Young's modulus.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus: Option<f64>,
}

/// `[beam.taper]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaperSpec {
    /// Total length.
    pub length: f64,
    /// Width at the base (in the plane of bending).
    pub base_width: f64,
    /// Width at the tip.
    pub tip_width: f64,
    /// Height, constant.
    pub height: f64,
    /// Young's modulus.
    pub youngs_modulus: f64,
    /// Mass per unit volume.
    pub density: f64,
    /// Number of elements.
    pub elements: usize,
    /// "half-end" (Method 2, the default) or "equal" (Method 1).
    #[serde(default = "default_discretization")]
    pub discretization: Discretization,
}

/// `[beam.search]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchSpec {
    /// Pole range [rad/s].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poles: Option<RangeSpec>,
    /// Zero range (s on the real axis).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zeros: Option<RangeSpec>,
}

/// `{ from = .., to = .. }`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeSpec {
    /// Lower bound.
    pub from: f64,
    /// Upper bound.
    pub to: f64,
}
