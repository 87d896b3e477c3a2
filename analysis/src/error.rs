//! The one error type of the analysis crate: every bad input becomes one of these, never a
//! panic, and each message says what to change.

use pfc_models::ModelError;
use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum AnalysisError {
    #[error("the control gain K must be a finite number > 0 (in 1/s), got {0}")]
    Gain(f64),
    #[error("the decay rate beta must be a finite number >= 0 (in 1/s), got {0}")]
    DecayRate(f64),
    #[error("the delay interval delta = tau_hi - tau_lo must be a finite number >= 0 (in s), got {0}")]
    DelayInterval(f64),
    #[error("H = {h:e} m^2 exceeds sum_j sum_i |c_ji|^2 = {at_target:e} m^2, the value of Assumption 1's sum at the formation: the assumption cannot hold near the formation; use --h <= {at_target:e}")]
    HUnattainable { h: f64, at_target: f64 },
    #[error("the LMI is too large: {0}")]
    TooLarge(String),
    #[error("delay bounds: {0}")]
    DelayBounds(String),
    #[error("H of Assumption 1 must be a finite number > 0 (in m^2), got {0}")]
    AssumptionH(f64),
    #[error("the {formulation} formulation needs N >= {min} agents, got N = {n}; use the printed formulation")]
    TooFewAgentsFor { formulation: &'static str, min: usize, n: usize },
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error("certificate: {0}")]
    Certificate(String),
    #[error("search parameter {what}: {why}")]
    SearchParameter { what: &'static str, why: String },
    #[error("the SDP solver failed: {0}")]
    Solver(String),
}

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
            "the lower delay bound tau_lo must be a finite number >= 0 (in s), got {tau_lo}"
        )))
    }
}
