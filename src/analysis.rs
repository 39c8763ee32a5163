//! Results shared by the CLI and the workbench: a scenario resolved into its model, its
//! linearization, its controller and the open- and closed-loop poles, and the tables that
//! show them. Frequencies are in rad/s (nondimensional scenarios: units of w_d).

use crate::design::{self, ControllerSpec, DesignError};
use crate::error::ModelError;
use crate::linalg::{self, C64};
use crate::model::arm::ArmParams;
use crate::model::arm::twolink::{Linear, TwoLink};
use nalgebra::DMatrix;

use crate::spectrum::Loop;

/// A scenario resolved into everything the pole views need.
#[derive(Debug, Clone)]
pub struct ArmAnalysis {
    /// Resolved parameters.
    pub params: ArmParams,
    /// The model.
    pub arm: TwoLink,
    /// Linearization at the operating point.
    pub linear: Linear,
    /// Controller gains (internal units), if any.
    pub gains: Option<DMatrix<f64>>,
    /// What the design verified it achieved (`design::verify`), for designed controllers.
    pub verification: Option<design::Verification>,
    /// Sorted open-loop eigenvalues.
    pub open: Vec<C64>,
    /// Sorted closed-loop eigenvalues, with a controller.
    pub closed: Option<Vec<C64>>,
}

impl ArmAnalysis {
    /// Build the model, linearize, design the controller and compute the poles.
    pub fn new(params: &ArmParams, control: &ControllerSpec) -> Result<ArmAnalysis, DesignError> {
        let params = params.clone();
        let arm = TwoLink::new(params.clone());
        let linear = arm.linearize_at_operating_point()?;
        let designed = design::design(control, &arm)?;
        let gains = designed.as_ref().map(|d| d.gains.clone());
        let verification = designed.and_then(|d| d.verification);
        let open = linalg::eigenvalues(&linear.a)?;
        let closed = match &gains {
            Some(k) => Some(linalg::eigenvalues(&(&linear.a + &linear.b * k))?),
            None => None,
        };
        Ok(ArmAnalysis {
            params,
            arm,
            linear,
            gains,
            verification,
            open,
            closed,
        })
    }

    /// The poles of a loop; closed falls back to an error without a controller.
    pub fn poles(&self, which: Loop) -> Result<&[C64], ModelError> {
        match which {
            Loop::Open => Ok(&self.open),
            Loop::Closed => self.closed.as_deref().ok_or(ModelError::NoController),
        }
    }
}

/// A short name of the formulation for titles: the preset or "custom".
pub fn formulation_label(params: &ArmParams) -> String {
    params
        .formulation
        .preset_name()
        .unwrap_or("custom formulation")
        .to_string()
}
