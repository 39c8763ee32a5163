//! Physical models, one group per system:
//!
//! - [`arm`]: the two-link flexible arm of Maizza-Neto (1974): parameters, assumed modes,
//!   mass matrix, linearization, rigid pendulum.
//! - [`beam`]: the single transfer-matrix beam of Girvin (1992): chain, root search, tapers,
//!   its state-space model, the resolved beam.

pub mod arm;
pub mod beam;
