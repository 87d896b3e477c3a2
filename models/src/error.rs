//! The one error type of the models crate: every bad input becomes one of these, never a panic.

use thiserror::Error;

/// Why an input was refused. Each variant's message names the quantity and its value.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A formation with fewer than two agents (the number given).
    #[error("a formation needs at least 2 agents, got N = {0}")]
    TooFewAgents(usize),
    /// NaN or an infinity.
    #[error("{what} must be a finite number, got {}", num(*.value))]
    NotFinite {
        /// The quantity, as the user named it.
        what: String,
        /// The value given.
        value: f64,
    },
    /// Zero or negative where a positive number is required.
    #[error("{what} must be positive, got {}", num(*.value))]
    NotPositive {
        /// The quantity, as the user named it.
        what: String,
        /// The value given.
        value: f64,
    },
    /// Negative where a non-negative number is required.
    #[error("{what} must be non-negative, got {}", num(*.value))]
    Negative {
        /// The quantity, as the user named it.
        what: String,
        /// The value given.
        value: f64,
    },
    /// Two target points at the same place (c_ij = 0 breaks (8)).
    #[error("formation points {i} and {j} coincide at ({}, {}); every agent needs its own target point", num(*.x), num(*.y))]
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
    #[error("delay bounds must satisfy 0 <= tau_lo <= tau_hi, got tau_lo = {}, tau_hi = {}", num(*.lo), num(*.hi))]
    DelayBounds {
        /// τ_lo given.
        lo: f64,
        /// τ_hi given.
        hi: f64,
    },
    /// A delay value outside [τ_lo, τ_hi].
    #[error("delay {} of pair {pair} lies outside the bounds [{}, {}]", num(*.value), num(*.lo), num(*.hi))]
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
    #[error("gamma must lie in [0, 1] (the paper uses 0 and 1), got {}", num(*.0))]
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
    /// Coordinates so large that the cost J of N agents would overflow
    /// ([`crate::formation::max_coordinate`]).
    #[error("{what} = {} m exceeds {} m, the largest coordinate for which the cost J of N = {n} agents (a sum of N^3 squared distances) stays finite with a factor 1e6 to spare, so J would overflow (which is not divergence); express the positions in a larger unit (km instead of m) or make them smaller", num(*.value), crate::error::approx(*.limit))]
    OutOfScale {
        /// What reaches that far (e.g. "the initial positions").
        what: String,
        /// The largest |coordinate| given (m).
        value: f64,
        /// The largest allowed (m).
        limit: f64,
        /// N.
        n: usize,
    },
    /// A delay schedule that returned a delay that is not a finite number ≥ 0.
    #[error("the delay schedule gave tau = {} for pair {pair} at t = {} s; every delay must be a finite number >= 0", num(*.value), num(*.t))]
    InvalidDelay {
        /// The pair, in the order of (9) (0-based).
        pair: usize,
        /// The time (s).
        t: f64,
        /// The delay returned.
        value: f64,
    },
    /// An input that cannot be used as given: an unreadable file, a bad setting (the message
    /// says which and what to do).
    #[error("{0}")]
    Input(String),
}

/// A number in a message, never hundreds of digits: the shortest decimal that reads back to
/// the same float, plain for 10⁻³ ≤ |x| < 10⁷ (`30.01`, `0.05`) and in scientific notation
/// otherwise (`1e300`, `2.5e-7`, `1e-320`); `NaN`, `inf` and `0` as such.
pub fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-3..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// An estimate in a message (memory, sizes): three significant digits, through [`num`].
pub fn approx(x: f64) -> String {
    let rounded: f64 = format!("{x:.2e}").parse().unwrap_or(x);
    num(rounded)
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
