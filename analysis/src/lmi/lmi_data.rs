//! The data of Theorem 2 and 2′ at one point (K, β, δ, H, τ_lo): the bottom of the analysis
//! modules, shared by the certificate, the LMI, its scaling and the decision.

use crate::error::{check_decay_rate, check_delay_interval, check_gain, check_h, check_tau_lo, AnalysisError, Result};
use crate::lmi::theorem::Theorem;
use pfc_models::Formation;

/// The data of Theorem 2 or 2′: formation, gain K (1/s), decay rate β (1/s), delay interval
/// δ = τ_hi − τ_lo (s), H of Assumption 1 (m²), the lower delay bound τ_lo (s) and the theorem.
#[derive(Debug, Clone, PartialEq)]
pub struct LmiData {
    /// The target formation.
    pub formation: Formation,
    /// The gain K (1/s).
    pub k: f64,
    /// The decay rate β (1/s).
    pub beta: f64,
    /// The delay-interval width δ = τ_hi − τ_lo (s).
    pub delta: f64,
    /// H of Assumption 1 (m²).
    pub h: f64,
    /// τ_lo: the paper's Ω depends on δ only, Ω′ on τ_lo and τ_hi = τ_lo + δ.
    pub tau_lo: f64,
    /// The theorem whose LMI the data are for.
    pub theorem: Theorem,
}

impl LmiData {
    /// Validated data of the paper's Theorem 2 on `[0, δ]`: K > 0, β ≥ 0, δ ≥ 0, H > 0, all
    /// finite. Use [`LmiData::with_theorem`] for Theorem 2′ or another interval.
    pub fn new(formation: Formation, k: f64, beta: f64, delta: f64, h: f64) -> Result<Self> {
        check_gain(k)?;
        check_decay_rate(beta)?;
        check_delay_interval(delta)?;
        check_h(h)?;
        Ok(Self { formation, k, beta, delta, h, tau_lo: 0.0, theorem: Theorem::Paper })
    }

    /// The same data for `theorem` on the interval `[τ_lo, τ_lo + δ]`: τ_lo ≥ 0 finite, and
    /// τ_hi > 0 for Theorem 2′ (whose lag channel needs a delay).
    pub fn with_theorem(self, theorem: Theorem, tau_lo: f64) -> Result<Self> {
        check_tau_lo(tau_lo)?;
        let data = Self { tau_lo, theorem, ..self };
        if theorem == Theorem::Corrected && !(data.tau_hi() > 0.0 && data.tau_hi().is_finite()) {
            return Err(AnalysisError::DelayBounds(format!(
                "Theorem 2' needs a finite tau_hi = tau_lo + delta > 0, got {}",
                data.tau_hi()
            )));
        }
        Ok(data)
    }

    /// τ_hi = τ_lo + δ.
    pub fn tau_hi(&self) -> f64 {
        self.tau_lo + self.delta
    }
}
