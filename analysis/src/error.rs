//! The one error type of the analysis crate: every bad input becomes one of these, never a
//! panic, and each message says what to change.

use pfc_models::error::num;
use pfc_models::ModelError;
use thiserror::Error;

/// Every error of the analysis crate; the message names the input and what to change.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AnalysisError {
    /// A control gain K (1/s) that is not finite and > 0.
    #[error("the control gain K must be a finite number > 0 (in 1/s), got {}", num(*.0))]
    Gain(f64),
    /// A decay rate β (1/s) that is not finite and ≥ 0.
    #[error("the decay rate beta must be a finite number >= 0 (in 1/s), got {}", num(*.0))]
    DecayRate(f64),
    /// A delay-interval width δ = τ_hi − τ_lo (s) that is not finite and ≥ 0.
    #[error("the delay interval delta = tau_hi - tau_lo must be a finite number >= 0 (in s), got {}", num(*.0))]
    DelayInterval(f64),
    /// An H larger than Assumption 1's sum at the formation, which then cannot hold near it
    /// ([`check_h_attainable`]).
    #[error("H = {} m^2 exceeds sum_j sum_i |c_ji|^2 = {} m^2, the value of Assumption 1's sum at the formation: the assumption cannot hold near the formation, so a certificate would be vacuous; use H <= {} m^2", num(*.h), num(*.at_target), num(*.at_target))]
    HUnattainable {
        /// The H given (m²).
        h: f64,
        /// `Σ_j Σ_i ‖c_ji‖²` at the formation (m²), the largest attainable H.
        at_target: f64,
    },
    /// An LMI that cannot be formed in floating point: the message names its dimensionless
    /// numbers and the inputs they come from.
    #[error("{0}")]
    OutOfRange(String),
    /// Bad delay bounds: τ_lo, τ_hi, or a delay frame (τ̄ or τ_lo) that is missing or invalid.
    #[error("delay bounds: {0}")]
    DelayBounds(String),
    /// An H of Assumption 1 (m²) that is not finite and > 0.
    #[error("H of Assumption 1 must be a finite number > 0 (in m^2), got {}", num(*.0))]
    AssumptionH(f64),
    /// A decomposed formulation with too few agents: for the paper's theorem every formulation but
    /// [`crate::Formulation::Full`] needs N ≥ 3 (at N = 2 the split would lose feasibility), so
    /// the message points to the full one.
    #[error("the {formulation} formulation needs N >= {min} agents, got N = {n}; use the full formulation")]
    TooFewAgentsFor {
        /// The formulation's name.
        formulation: &'static str,
        /// The smallest N it supports.
        min: usize,
        /// The N given.
        n: usize,
    },
    /// An error of the formation model (e.g. fewer than two agents, coincident points).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A malformed certificate, or one that does not match its theorem.
    #[error("certificate: {0}")]
    Certificate(String),
    /// A search parameter, or a name of a theorem, formulation or algorithm, out of range.
    #[error("search parameter {what}: {why}")]
    SearchParameter {
        /// The parameter's name.
        what: &'static str,
        /// What is wrong with the value given.
        why: String,
    },
    /// An error of the linearised loop ([`crate::linear`]).
    #[error(transparent)]
    Linear(#[from] crate::linear::LinearError),
    /// The SDP solver returned no usable result ([`crate::sdp::SdpOutcome::Failed`]).
    #[error("the SDP solver failed: {0}")]
    Solver(String),
}

/// The result type of the analysis crate.
pub type Result<T> = std::result::Result<T, AnalysisError>;

/// K > 0, finite.
pub fn check_gain(k: f64) -> Result<f64> {
    if k.is_finite() && k > 0.0 {
        Ok(k)
    } else {
        Err(AnalysisError::Gain(k))
    }
}

/// β ≥ 0, finite.
pub fn check_decay_rate(beta: f64) -> Result<f64> {
    if beta.is_finite() && beta >= 0.0 {
        Ok(beta)
    } else {
        Err(AnalysisError::DecayRate(beta))
    }
}

/// δ ≥ 0, finite.
pub fn check_delay_interval(delta: f64) -> Result<f64> {
    if delta.is_finite() && delta >= 0.0 {
        Ok(delta)
    } else {
        Err(AnalysisError::DelayInterval(delta))
    }
}

/// H > 0, finite.
pub fn check_h(h: f64) -> Result<f64> {
    if h.is_finite() && h > 0.0 {
        Ok(h)
    } else {
        Err(AnalysisError::AssumptionH(h))
    }
}

/// `H ≤ Σ_j Σ_i ‖c_ji‖²`: at the formation the sums of Assumptions 1 and 1′ equal that value,
/// so a larger H cannot hold near it (and would certify through an impossible assumption).
pub fn check_h_attainable(formation: &pfc_models::Formation, h: f64) -> Result<f64> {
    let at_target = formation.assumption1_sum_at_target();
    if h <= at_target * (1.0 + 1e-12) {
        Ok(h)
    } else {
        Err(AnalysisError::HUnattainable { h, at_target })
    }
}

/// `0 ≤ τ_lo`, finite; with δ ≥ 0 the interval is `[τ_lo, τ_lo + δ]`.
pub fn check_tau_lo(tau_lo: f64) -> Result<f64> {
    if tau_lo.is_finite() && tau_lo >= 0.0 {
        Ok(tau_lo)
    } else {
        Err(AnalysisError::DelayBounds(format!(
            "the lower delay bound τ_lo must be a finite number ≥ 0 (in s), got {}",
            num(tau_lo)
        )))
    }
}
