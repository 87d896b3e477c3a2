//! Theorem 2's data and the feasibility decision at one point (K, δ): scale, solve, map the
//! multipliers back to SI, check them rigorously against the printed Ω of (27).

use crate::error::{check_decay_rate, check_delay_interval, check_gain, check_h, Result};
use pfc_models::Formation;

/// The data of Theorem 2: formation, gain K (1/s), decay rate β (1/s), delay interval
/// δ = τ_hi − τ_lo (s), and H of Assumption 1 (m²).
#[derive(Debug, Clone, PartialEq)]
pub struct LmiData {
    pub formation: Formation,
    pub k: f64,
    pub beta: f64,
    pub delta: f64,
    pub h: f64,
}

impl LmiData {
    /// Validated data: K > 0, β ≥ 0, δ ≥ 0, H > 0, all finite.
    pub fn new(formation: Formation, k: f64, beta: f64, delta: f64, h: f64) -> Result<Self> {
        check_gain(k)?;
        check_decay_rate(beta)?;
        check_delay_interval(delta)?;
        check_h(h)?;
        Ok(Self { formation, k, beta, delta, h })
    }
}
