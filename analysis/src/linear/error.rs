//! What the linearised-loop module refuses, typed.

use pfc_models::ModelError;
use thiserror::Error;

/// Every error of [`crate::linear`]; the message names the input and what is wrong with it.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LinearError {
    /// Fewer than two agents.
    #[error("a formation needs at least 2 agents, got N = {0}")]
    TooFewAgents(usize),
    /// A delay pattern with another number of pairs than N(N − 1).
    #[error("a delay pattern needs one delay per ordered pair, {expected} of them, got {got}")]
    PatternLength {
        /// N(N − 1).
        expected: usize,
        /// The number given.
        got: usize,
    },
    /// A delay that is not finite or is negative.
    #[error("the delay of pair {} must be a finite number >= 0 (in s), got {tau}", pair + 1)]
    Delay {
        /// The pair (0-based, order of (9)).
        pair: usize,
        /// The value given.
        tau: f64,
    },
    /// A delay outside the predictor's bounds: such a pattern is not admissible.
    #[error("the delay {tau} s of pair {} lies outside the bounds [{lo}, {hi}] s", pair + 1)]
    OutsideBounds {
        /// The pair (0-based, order of (9)).
        pair: usize,
        /// The delay given.
        tau: f64,
        /// τ_lo.
        lo: f64,
        /// τ_hi.
        hi: f64,
    },
    /// A gain that is not finite and positive.
    #[error("the control gain K must be a finite number > 0 (in 1/s), got {0}")]
    Gain(f64),
    /// A decay rate that is not finite and non-negative.
    #[error("the decay rate beta must be a finite number >= 0 (in 1/s), got {0}")]
    DecayRate(f64),
    /// A search range or budget that makes no sense.
    #[error("{what}: {why}")]
    Parameter {
        /// The parameter.
        what: &'static str,
        /// What is wrong with it.
        why: String,
    },
    /// An error of the formation or delay model.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// The result type of [`crate::linear`].
pub type Result<T> = std::result::Result<T, LinearError>;
