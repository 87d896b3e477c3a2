//! Brackets: what Theorem 2′ certifies beside what the linearised loop proves unreachable
//! (docs/limits.md), for one gain in δ or in β, and over all gains in β. The two ends are
//! different kinds of proof (a checked LMI certificate; an enclosed root that Theorem U carries
//! to the nonlinear loop), and the gap between them measures the theorem.

use crate::design::{max_delay, max_rate, DelayFrame, DesignProblem, DesignReport, RateReport, SearchOptions};
use crate::error::Result;
use crate::limits::obstruction::{Obstruction, SearchBudget};
use crate::limits::upper::{
    best_rate_over_gains, cover_all_gains, delay_upper_end, rate_upper_end, DeltaSearch, DeltaUpper, GainCover,
};
use crate::lmi::theorem::Theorem;
use crate::search::Progress;
use pfc_models::{DelayBounds, Formation};
use serde::Serialize;

/// δ at one gain, rate and placement: Theorem 2′'s δ′_max and the proven-unreachable δ.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DelayBracket {
    /// Theorem 2′'s search (its certificate, if any, is the lower end).
    pub certified: DesignReport,
    /// The upper end: an obstruction at some δ, or none found.
    pub refuted: DeltaUpper,
}

impl DelayBracket {
    /// δ′_max with a certificate, or `None`.
    pub fn certified_delta(&self) -> Option<f64> {
        self.certified.certificate().map(|c| c.delta)
    }

    /// The δ of the obstruction, or `None`.
    pub fn refuted_delta(&self) -> Option<f64> {
        self.refuted.delta()
    }

    /// certified / refuted, when both exist (0 when nothing is certified).
    pub fn ratio(&self) -> Option<f64> {
        let up = self.refuted_delta()?;
        Some(self.certified_delta().unwrap_or(0.0) / up)
    }
}

/// β at one gain on one interval: Theorem 2′'s β′_max and the proven-unreachable β.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateBracket {
    /// Theorem 2′'s bisection (its certificate, if any, is the lower end).
    pub certified: RateReport,
    /// The best obstruction: every β above `refutes_above()` is unreachable. `None`: none found.
    pub refuted: Option<Obstruction>,
}

impl RateBracket {
    /// Every β above this is proven unreachable (1/s).
    pub fn refuted_beta(&self) -> Option<f64> {
        self.refuted.as_ref().map(Obstruction::refutes_above)
    }

    /// certified / refuted, when both exist (0 when nothing is certified).
    pub fn ratio(&self) -> Option<f64> {
        let up = self.refuted_beta()?;
        Some(self.certified.beta_max.unwrap_or(0.0) / up)
    }
}

/// β over all gains on one interval: the best Theorem 2′ certifies on a grid of gains, and the
/// rate no gain reaches (a cover of every a = NK > 0).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainsBracket {
    /// Theorem 2′'s β′_max at each gain of the grid.
    pub certified: Vec<RateReport>,
    /// The floating-point supremum over a log grid of gains of the best rate with equal delays
    /// (1/s): the estimate the cover proves from above.
    pub estimate: f64,
    /// The proof that no gain reaches `bound`, or `None` if no cover was completed.
    pub refuted: Option<GainCover>,
}

impl GainsBracket {
    /// The largest β′_max over the grid, with its gain.
    pub fn best_certified(&self) -> Option<(f64, f64)> {
        self.certified.iter().filter_map(|r| r.beta_max.map(|b| (r.k, b))).max_by(|x, y| x.1.total_cmp(&y.1))
    }

    /// No gain reaches any β at or above this (1/s).
    pub fn refuted_beta(&self) -> Option<f64> {
        self.refuted.as_ref().map(|c| c.bound)
    }
}

/// The δ bracket of `problem` (Theorem 2′, with its placement) at gain K. Errors: those of
/// [`max_delay`], and a problem that is not Theorem 2′'s or has no placement.
pub fn delay_bracket(
    problem: &DesignProblem,
    gain: f64,
    options: &SearchOptions,
    search: DeltaSearch,
    progress: &mut dyn FnMut(Progress),
) -> Result<DelayBracket> {
    let frame = placement(problem)?;
    let certified = max_delay(problem, gain, options, progress)?;
    let refuted = delay_upper_end(&problem.formation, gain, problem.beta, frame, search)?;
    Ok(DelayBracket { certified, refuted })
}

/// The β bracket at gain K on `bounds` (Theorem 2′ with H, or the default H).
pub fn rate_bracket(
    formation: &Formation,
    gain: f64,
    h: Option<f64>,
    bounds: DelayBounds,
    options: &SearchOptions,
    progress: &mut dyn FnMut(Progress),
) -> Result<RateBracket> {
    let certified =
        max_rate(formation, gain, h, Theorem::Corrected, bounds.lo(), bounds.hi(), options, 1e-3, progress)?;
    let refuted = rate_upper_end(formation, gain, bounds, SearchBudget::DEFAULT)?;
    Ok(RateBracket { certified, refuted })
}

/// The β bracket over all gains on `bounds`: Theorem 2′ on `gains` (1/s), and a cover of every
/// gain at the estimate raised by `margin` (relative, > 0), then by 2, 4, 8 times that if the
/// cover does not close.
pub fn gains_bracket(
    formation: &Formation,
    h: Option<f64>,
    bounds: DelayBounds,
    gains: &[f64],
    margin: f64,
    options: &SearchOptions,
    progress: &mut dyn FnMut(Progress),
) -> Result<GainsBracket> {
    let certified = gains
        .iter()
        .map(|&k| max_rate(formation, k, h, Theorem::Corrected, bounds.lo(), bounds.hi(), options, 1e-3, progress))
        .collect::<Result<Vec<_>>>()?;
    let estimate = best_rate_over_gains(bounds);
    let refuted = [1.0, 2.0, 4.0, 8.0].iter().find_map(|m| cover_all_gains(bounds, estimate * (1.0 + margin * m)));
    Ok(GainsBracket { certified, estimate, refuted })
}

/// The gains of `gains_bracket`'s certified side: `count` values of K = a/N with a log-spaced
/// over [1e-4, 1e-1] 1/s (for N agents).
pub fn gain_grid(n: usize, count: usize) -> Vec<f64> {
    (0..count).map(|j| 1e-4 * 1e3f64.powf(j as f64 / (count.max(2) - 1) as f64) / n as f64).collect()
}

fn placement(problem: &DesignProblem) -> Result<DelayFrame> {
    match problem.choice {
        crate::design::TheoremChoice::Corrected(frame) => Ok(frame),
        crate::design::TheoremChoice::Paper(_) => Err(crate::error::AnalysisError::DelayBounds(
            "a delay bracket needs Theorem 2' and where the delays lie (a mean delay or a lower bound)".into(),
        )),
    }
}
