//! Typed errors of the library. Every message says what is wrong and, where it can, what
//! to change. Scenario errors carry the file, line and column, and the key path.

use thiserror::Error;

/// A problem in a scenario file or in a `--set KEY=VALUE` override.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{}", self.render())]
pub struct ScenarioError {
    /// The file path, or `--set` for a command-line override, or `<edit>` in the workbench.
    pub origin: String,
    /// 1-based line of the offending key or value (0 when it has no place in a file).
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// Key path such as `arm.links[1].ei`; `(file)` for a syntax error before any key.
    pub key: String,
    /// What is wrong, with the value given and what was expected.
    pub message: String,
}

impl ScenarioError {
    /// `FILE:LINE:COLUMN: KEY: message` (without line and column when it has none).
    pub fn render(&self) -> String {
        if self.line == 0 {
            format!("{}: {}: {}", self.origin, self.key, self.message)
        } else {
            format!(
                "{}:{}:{}: {}: {}",
                self.origin, self.line, self.column, self.key, self.message
            )
        }
    }
}

/// A computation that cannot be done with the given numbers.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// The mass matrix is not positive definite (so not invertible).
    #[error("the mass matrix is singular or not positive definite ({0}); check masses and lengths")]
    SingularMass(String),
    /// A scenario lacks the section a command needs.
    #[error("{0}")]
    Missing(String),
    /// A requested feature that the scenario's settings do not allow.
    #[error("{0}")]
    Unsupported(String),
    /// A linear-algebra failure.
    #[error(transparent)]
    Linalg(#[from] crate::linalg::LinalgError),
    /// A transfer-matrix beam failure.
    #[error(transparent)]
    Beam(#[from] crate::model::tmm::BeamError),
}
