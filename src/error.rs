//! Typed errors of the library. Every message says what is wrong and, where it can, what
//! to change. Scenario errors carry the file, line and column, the key path and a typed
//! [`Problem`]; computation errors are the enums of each layer (`ModelError` here,
//! `design::DesignError`, `sim::SimError`, `model::beam::tmm::BeamError`, `linalg::LinalgError`).

use std::sync::Arc;
use thiserror::Error;

/// A problem in a scenario file or in a `--set KEY=VALUE` override, with its place.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{}", self.render())]
pub struct ScenarioError {
    /// The file path, `--set KEY=VALUE` for a command-line override, or `<edit>` in the
    /// workbench.
    pub origin: String,
    /// 1-based line of the offending key or value (0 when it has no place in a file).
    pub line: usize,
    /// 1-based column (characters).
    pub column: usize,
    /// Key path such as `arm.links[1].ei`; `(file)` for a syntax error before any key.
    pub key: String,
    /// What is wrong, with the value given and what was expected.
    pub problem: Problem,
}

impl ScenarioError {
    /// `FILE:LINE:COLUMN: KEY: problem` (without line and column when it has none).
    pub fn render(&self) -> String {
        if self.line == 0 {
            format!("{}: {}: {}", self.origin, self.key, self.problem)
        } else {
            format!(
                "{}:{}:{}: {}: {}",
                self.origin, self.line, self.column, self.key, self.problem
            )
        }
    }
}

/// What is wrong with one scenario value (the key and place are in [`ScenarioError`]).
#[derive(Debug, Error, Clone)]
pub enum Problem {
    /// The file could not be read.
    #[error("cannot read: {0}")]
    Unreadable(#[source] Arc<std::io::Error>),
    /// The path names a directory, a device, a FIFO or a socket, not a regular file.
    #[error("not a regular file ({kind}): give a scenario or script file")]
    NotAFile {
        /// What it is, e.g. "a character device".
        kind: &'static str,
    },
    /// The file is larger than an input file may be.
    #[error("the file is larger than {limit} bytes, the most an input file may have")]
    TooLarge {
        /// The limit in bytes ([`crate::limits::MAX_INPUT_BYTES`]).
        limit: u64,
    },
    /// The file is not UTF-8 text.
    #[error("not UTF-8 text (invalid byte 0x{byte:02x})")]
    NotUtf8 {
        /// The first invalid byte.
        byte: u8,
    },
    /// TOML syntax, an unknown key, a wrong type or an unknown choice, as the TOML reader
    /// words it.
    #[error("{message}")]
    Format {
        /// The reader's message (one line).
        message: String,
    },
    /// NaN or infinite.
    #[error("must be a finite number (got {value})")]
    NotFinite {
        /// The value given.
        value: f64,
    },
    /// Zero or negative where a positive number is needed.
    #[error("must be > 0 (got {value})")]
    NotPositive {
        /// The value given.
        value: f64,
    },
    /// Negative where zero or more is needed.
    #[error("must be >= 0 (got {value})")]
    Negative {
        /// The value given.
        value: f64,
    },
    /// A quantity derived from the given values is not a usable number: it overflows to
    /// ±inf, is NaN, or underflows to 0 where it must be positive.
    #[error("{what} = {value}: {why}")]
    Derived {
        /// The quantity and how it is computed, e.g. `EI = E·π(D⁴−d⁴)/64`.
        what: String,
        /// The value it came out as.
        value: f64,
        /// "too large (overflows)", "too small (underflows to 0)" or "not a number".
        why: &'static str,
    },
    /// A whole number outside its range.
    #[error("must be {range} (got {value})")]
    OutOfRange {
        /// The value given.
        value: i64,
        /// The allowed range, e.g. `1..=8`.
        range: &'static str,
    },
    /// A number not above another one.
    #[error("must be greater than {bound} = {limit} (got {value})")]
    NotAbove {
        /// The value given.
        value: f64,
        /// The key it is compared with.
        bound: &'static str,
        /// That key's value.
        limit: f64,
    },
    /// A number not below another one.
    #[error("must be smaller than {bound} = {limit} (got {value})")]
    NotBelow {
        /// The value given.
        value: f64,
        /// The key it is compared with.
        bound: &'static str,
        /// That key's value.
        limit: f64,
    },
    /// A list of the wrong length.
    #[error("needs {expected} {what} (got {got})")]
    Length {
        /// How many are needed.
        expected: usize,
        /// What the entries are, e.g. "values (shoulder, elbow)".
        what: &'static str,
        /// How many were given.
        got: usize,
    },
    /// A required value is absent.
    #[error("missing: {needed_by}")]
    Missing {
        /// Who needs it and what to give.
        needed_by: String,
    },
    /// Two settings that exclude each other.
    #[error("{advice}")]
    Conflict {
        /// What to give instead.
        advice: String,
    },
    /// A value outside the choices this context allows.
    #[error("expected {expected} (got {got})")]
    Expected {
        /// The choices.
        expected: String,
        /// The value given.
        got: String,
    },
    /// An empty text.
    #[error("must not be empty")]
    Empty,
    /// A beam chain the transfer-matrix code refuses (e.g. an EI that overflows).
    #[error(transparent)]
    Beam(#[from] crate::model::beam::tmm::BeamError),
    /// A request that needs more work than a `[limits]` bound allows.
    #[error(transparent)]
    OverLimit(#[from] crate::limits::OverLimit),
    /// A `--set` or workbench edit that cannot be applied to the document.
    #[error("{0}")]
    Override(#[from] OverrideError),
}

impl PartialEq for Problem {
    /// Equal when of the same kind with the same message (io errors compare by kind).
    fn eq(&self, other: &Problem) -> bool {
        match (self, other) {
            (Problem::Unreadable(a), Problem::Unreadable(b)) => a.kind() == b.kind(),
            _ => {
                std::mem::discriminant(self) == std::mem::discriminant(other)
                    && self.to_string() == other.to_string()
            }
        }
    }
}

/// Why a `KEY=VALUE` override cannot be applied.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum OverrideError {
    /// No `=` in the argument.
    #[error("'{0}' is not KEY=VALUE")]
    NotKeyValue(String),
    /// The key path cannot be read.
    #[error("bad key path: {0}")]
    BadPath(String),
    /// A path step into a value that is not a table.
    #[error("'{step}' is inside a value that is not a table")]
    NotATable {
        /// The step.
        step: String,
    },
    /// An index on a value that is not a list.
    #[error("index [{index}] on a value that is not a list")]
    NotAList {
        /// The index.
        index: usize,
    },
    /// An index past the end of a list.
    #[error("index [{index}] out of range (the list has {len})")]
    IndexOutOfRange {
        /// The index.
        index: usize,
        /// The list's length.
        len: usize,
    },
}

/// A computation that cannot be done with the given numbers.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// The mass matrix is not positive definite (so not invertible).
    #[error(
        "the {size}x{size} mass matrix is singular or not positive definite at theta2 = \
         {theta2:.4} rad; check masses and lengths"
    )]
    SingularMass {
        /// Its order (2N + 2).
        size: usize,
        /// The elbow angle of the linearization [rad].
        theta2: f64,
    },
    /// A closed-loop pole table was asked of a scenario without a controller.
    #[error("the scenario has no controller: use --loop open or add a [control] section")]
    NoController,
    /// A linear-algebra failure.
    #[error(transparent)]
    Linalg(#[from] crate::linalg::LinalgError),
    /// A transfer-matrix beam failure.
    #[error(transparent)]
    Beam(#[from] crate::model::beam::tmm::BeamError),
}
