//! The two-link flexible arm (Maizza-Neto 1974): its resolved parameters, the clamped-free
//! assumed modes, the modal constants, the mass matrix in basis form, the equations'
//! linearization and the rigid double pendulum of the rigid-gain designs.
//!
//! - [`params`]: the resolved physical parameters (SI or any consistent units), re-exported
//!   here ([`ArmParams`], [`LinkParams`], [`Formulation`], …).
//! - [`modes`]: clamped-free beam modes, their roots and modal integrals.
//! - [`modal`]: the [`twolink::TwoLink`] value: parameters, modal constants, gravity terms.
//! - [`foreshortening`]: the kinetic energy's foreshortening terms (centrifugal stiffening).
//! - [`mass`]: the mass matrix's assembly in basis form M = R C(z) Rᵀ + D.
//! - [`twolink`]: mass matrix M(q), stiffness, gravity, input matrix, linearization.
//! - [`rotating`]: linearization about a steady rotation, and with joints held (prescribed).
//! - [`rigid`]: the rigid double pendulum used by the rigid-gain designs.

pub mod foreshortening;
pub mod mass;
pub mod modal;
pub mod modes;
pub mod params;
pub mod rigid;
pub mod rotating;
pub mod twolink;

pub use params::*;
