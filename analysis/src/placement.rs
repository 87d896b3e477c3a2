//! Where a delay interval of width δ sits (the design commands' `--tau-mean` / `--tau-lo`):
//! Theorem 2′, Theorem L and the limits of the linearised loop all depend on both bounds.

use serde::Serialize;

/// Where a delay interval of width δ sits: Theorem 2′ depends on both bounds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DelayFrame {
    /// Centred on the mean delay τ̄: `τ_lo = τ̄ − δ/2`, so δ ≤ 2τ̄.
    TauMean(f64),
    /// A fixed lower bound: `τ_lo` given, `τ_hi = τ_lo + δ`.
    TauLo(f64),
}

impl DelayFrame {
    /// τ_lo for width δ, or `None` when δ does not fit (δ > 2τ̄).
    pub fn tau_lo(self, delta: f64) -> Option<f64> {
        match self {
            DelayFrame::TauMean(mean) => Some(mean - delta / 2.0).filter(|&lo| lo >= 0.0),
            DelayFrame::TauLo(lo) => Some(lo),
        }
    }
}
