//! flexarm: modelling and control of flexible robot arms, after Maizza-Neto (MIT 1974) and
//! Girvin (Georgia Tech 1992). The library knows nothing of terminals; the `flexarm` binary's
//! CLI and workbench (feature `tui`) are thin layers over it.
//!
//! - [`error`]: typed errors (scenario errors carry file, line, column and key path).
//! - [`units`]: unit systems and the 1974 nondimensionalization (Tables 4.1/4.2).
//! - [`scenario`]: the TOML scenario format: load, override, resolve (every rule checked
//!   once, typed values out), save.
//! - [`linalg`]: the one bridge to faer: sorted, normalized eigen-decompositions.
//! - [`model`]: clamped-free modes, the two-link arm, the rigid pendulum, beams.
//! - [`design`]: controllers (u = K x) and studies: general rigid gains, Simon-Mitter,
//!   robust placement, LQR, sensitivities, root loci, bandwidth, failure analysis.
//! - [`spectrum`]: pole rows, the dominant-pole rule, pole tables.
//! - [`analysis`]: an arm's model, linearization, controller and poles in one value.
//! - [`study`]: root loci against any scenario key, formulation comparison.
//! - [`io`]: atomic file writes.
//! - [`limits`]: bounds on the work of one request (`[limits]`), checked before it starts.
//! - [`beam`]: a scenario's `[beam]` as a transfer-matrix chain; root and shape tables.
//! - [`sim`]: nonlinear and linear time simulation (RK4, Dopri5/Dop853, exact), inputs,
//!   outputs (tip, deflection, energy, nonlinear share).
//! - [`table`]: one table type rendered as aligned text, CSV and JSON.
//! - [`report`]: each result as its one table (gains, sensitivities, root loci, …).
//! - [`plot`]: textplots charts as strings.
//! - [`plot_axes`]: nice axis ticks, min/max envelopes, point deduplication (no terminal).
#![forbid(unsafe_code)]

pub mod analysis;
pub mod beam;
pub mod cli;
pub mod design;
pub mod error;
pub mod io;
pub mod limits;
pub mod linalg;
pub mod model;
pub mod plot;
pub mod plot_axes;
pub mod report;
pub mod scenario;
pub mod sim;
pub mod spectrum;
pub mod study;
pub mod table;
#[cfg(feature = "tui")]
pub mod tui;
pub mod units;
