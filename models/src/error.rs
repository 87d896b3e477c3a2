//! The one error type of the models crate: every bad input becomes one of these, never a panic.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    #[error("a formation needs at least 2 agents, got N = {0}")]
    TooFewAgents(usize),
    #[error("{what} must be a finite number, got {value}")]
    NotFinite { what: String, value: f64 },
    #[error("{what} must be positive, got {value}")]
    NotPositive { what: String, value: f64 },
    #[error("{what} must be non-negative, got {value}")]
    Negative { what: String, value: f64 },
    #[error("formation points {i} and {j} coincide at ({x}, {y}); every agent needs its own target point")]
    CoincidentPoints { i: usize, j: usize, x: f64, y: f64 },
    #[error("delay bounds must satisfy 0 <= tau_lo <= tau_hi, got tau_lo = {lo}, tau_hi = {hi}")]
    DelayBounds { lo: f64, hi: f64 },
    #[error("delay {value} of pair {pair} lies outside the bounds [{lo}, {hi}]")]
    DelayOutOfBounds { pair: usize, value: f64, lo: f64, hi: f64 },
    #[error("expected {expected} {what}, got {got}")]
    WrongLength { what: String, expected: usize, got: usize },
    #[error("gamma must lie in [0, 1] (the paper uses 0 and 1), got {0}")]
    Gamma(f64),
    #[error("replay table: {0}")]
    Replay(String),
    #[error("scenario file: {0}")]
    Scenario(String),
    /// A run or an input file above a documented resource limit; the message names the limit
    /// and what raises it.
    #[error("too large: {0}")]
    Limit(String),
}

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
