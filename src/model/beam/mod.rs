//! The single flexible link of Girvin (1992) as a chain of Euler-Bernoulli transfer
//! matrices: the chain and its root search, tapered links, the beam's own assumed-modes
//! state-space model, and a resolved beam with its search ranges.
//!
//! - [`tmm`]: elements, boundary conditions, the determinant kernel, certified root search,
//!   mode shapes.
//! - [`taper`]: linear tapers cut into elements (Methods 1 and 2), constant-I_y designs.
//! - [`modes`]: hub + N-mode state-space model from the transfer-matrix mode shapes.
//! - `brent`: Brent's 1973 zeroin, the one root finder of the search and the taper design.
//! - [`chain`]: a resolved beam ([`chain::BeamChain`]) with its search ranges.

pub(crate) mod brent;
pub mod chain;
pub mod modes;
pub mod taper;
pub mod tmm;
