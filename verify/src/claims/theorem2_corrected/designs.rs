//! The corrected designs: the gain maximising δ′_max at β = 0.01, centred on Example 1's
//! τ̄ = 150 s (`synthesize --theorem corrected --tau-mean 150`) and from τ_lo = 0
//! (`--tau-lo 0`).

use super::cases::cases;
use super::BETA;
use crate::error::Result;
use crate::paper;
use crate::verdict::Profile;
use pfc_analysis::{lmi_settings, synthesize, DelayFrame, DesignProblem, SearchOptions};
use pfc_models::Formation;

/// One corrected design (`synthesize --theorem corrected --tau-mean 150`): `(K′, δ′_max)`,
/// `Ok(None)` when no gain is certified.
#[derive(Debug, Clone)]
pub struct CorrectedDesign {
    /// The number of agents.
    pub n: usize,
    /// The decay rate β (1/s).
    pub beta: f64,
    /// Where the interval sits: `Some(τ̄)` centred, `None` from τ_lo = 0.
    pub tau_mean: Option<f64>,
    /// `Ok(Some((K′ [1/s], δ′_max [s])))`, `Ok(None)` when no gain is certified, or the synthesis's error.
    pub design: Result<Option<(f64, f64)>>,
}

/// The corrected designs at β = 0.01, centred on τ̄ = 150 s and from τ_lo = 0.
pub fn corrected_designs(profile: Profile) -> Vec<CorrectedDesign> {
    let mut out = Vec::new();
    let formations: Vec<Formation> = cases(profile).into_iter().map(|c| c.formation).collect();
    for tau_mean in [Some(paper::EXAMPLE1_MEAN_DELAY), None] {
        let frame = tau_mean.map_or(DelayFrame::TauLo(0.0), DelayFrame::TauMean);
        for f in &formations {
            let design = DesignProblem::corrected(f.clone(), BETA, None, frame)
                .and_then(|p| {
                    synthesize(&p, &SearchOptions { settings: lmi_settings(), ..SearchOptions::default() }, &mut |_| {})
                })
                .map(|r| r.k.zip(r.delta_max()))
                .map_err(Into::into);
            out.push(CorrectedDesign { n: f.n(), beta: BETA, tau_mean, design });
        }
    }
    out
}
