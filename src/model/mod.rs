//! Physical models: the two-link flexible arm of Maizza-Neto (1974) and the single
//! transfer-matrix beam of Girvin (1992).
//!
//! - [`modes`]: clamped-free beam modes, their roots and modal integrals.
//! - [`arm`]: the resolved physical parameters of a two-link arm (SI or any consistent units).
//! - [`twolink`]: mass matrix M(q), stiffness, gravity, input matrix, linearization.
//! - [`mass`]: the mass matrix's assembly in basis form M = R C(z) Rᵀ + D.
//! - [`rigid`]: the rigid double pendulum used by the rigid-gain designs.
//! - [`tmm`], [`taper`], [`beam_modes`]: single flexible link by transfer matrices.

pub mod arm;
pub mod beam_modes;
pub(crate) mod brent;
pub mod mass;
pub mod modes;
pub mod rigid;
pub mod taper;
pub mod tmm;
pub mod twolink;
