//! The one error type of the models crate: every bad input becomes one of these, never a panic.

use thiserror::Error;

/// Why an input was refused. Each variant's message names the quantity and its value.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A formation with fewer than two agents (the number given).
    #[error("a formation needs at least 2 agents, got N = {0}")]
    TooFewAgents(usize),
    /// NaN or an infinity.
    #[error("{what} must be a finite number, got {value}")]
    NotFinite {
        /// The quantity, as the user named it.
        what: String,
        /// The value given.
        value: f64,
    },
    /// Zero or negative where a positive number is required.
    #[error("{what} must be positive, got {value}")]
    NotPositive {
        /// The quantity, as the user named it.
        what: String,
        /// The value given.
        value: f64,
    },
    /// Negative where a non-negative number is required.
    #[error("{what} must be non-negative, got {value}")]
    Negative {
        /// The quantity, as the user named it.
        what: String,
        /// The value given.
        value: f64,
    },
    /// Two target points at the same place (c_ij = 0 breaks (8)).
    #[error("formation points {i} and {j} coincide at ({x}, {y}); every agent needs its own target point")]
    CoincidentPoints {
        /// The first agent (0-based).
        i: usize,
        /// The second agent (0-based).
        j: usize,
        /// The shared point's x.
        x: f64,
        /// The shared point's y.
        y: f64,
    },
    /// Delay bounds with τ_lo < 0 or τ_lo > τ_hi.
    #[error("delay bounds must satisfy 0 <= tau_lo <= tau_hi, got tau_lo = {lo}, tau_hi = {hi}")]
    DelayBounds {
        /// τ_lo given.
        lo: f64,
        /// τ_hi given.
        hi: f64,
    },
    /// A delay value outside [τ_lo, τ_hi].
    #[error("delay {value} of pair {pair} lies outside the bounds [{lo}, {hi}]")]
    DelayOutOfBounds {
        /// The pair, in the order of (9).
        pair: usize,
        /// The delay given.
        value: f64,
        /// τ_lo.
        lo: f64,
        /// τ_hi.
        hi: f64,
    },
    /// A list of the wrong length (points, frames, delays per pair).
    #[error("expected {expected} {what}, got {got}")]
    WrongLength {
        /// What the list holds.
        what: String,
        /// The length required.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// γ of (6) outside [0, 1].
    #[error("gamma must lie in [0, 1] (the paper uses 0 and 1), got {0}")]
    Gamma(f64),
    /// A replay table that cannot be read or does not fit the scenario.
    #[error("replay table: {0}")]
    Replay(String),
    /// A scenario file that cannot be read or does not describe a run.
    #[error("scenario file: {0}")]
    Scenario(String),
    /// A run or an input file above a documented resource limit; the message names the limit
    /// and what raises it.
    #[error("too large: {0}")]
    Limit(String),
}

/// The models crate's result.
pub type Result<T> = std::result::Result<T, ModelError>;

/// Rejects NaN and infinities with a message naming the quantity.
pub fn finite(what: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::NotFinite { what: what.into(), value })
    }
}

/// A finite, strictly positive number.
pub fn positive(what: &str, value: f64) -> Result<f64> {
    finite(what, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::NotPositive { what: what.into(), value })
    }
}

/// A finite, non-negative number.
pub fn non_negative(what: &str, value: f64) -> Result<f64> {
    finite(what, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::Negative { what: what.into(), value })
    }
}
