//! The report's design cases and where their delay intervals sit: Example 1's circles and
//! Example 2's shape at their designed gains, each from τ_lo = 0 and centred on 75, 150 and
//! 300 s. One list for every checker that brackets δ (Theorem 2′, Theorem L, the limits).

use crate::evidence::trials::{example_cases, Case};
use crate::paper;
use crate::verdict::Profile;
use pfc_analysis::DelayFrame;

/// Where the interval sits: from τ_lo = 0 (τ̄ = δ/2), or centred on a mean delay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Placement {
    /// The interval `[0, δ]`: τ_lo = 0, τ̄ = δ/2.
    FromZero,
    /// The interval `[τ̄ − δ/2, τ̄ + δ/2]` centred on the given mean delay τ̄ (s).
    Mean(f64),
}

impl Placement {
    /// The placement as the design commands take it.
    pub fn frame(self) -> DelayFrame {
        match self {
            Placement::FromZero => DelayFrame::TauLo(0.0),
            Placement::Mean(t) => DelayFrame::TauMean(t),
        }
    }

    /// The interval of width δ.
    pub fn bounds(self, delta: f64) -> Option<(f64, f64)> {
        self.frame().tau_lo(delta).map(|lo| (lo, lo + delta))
    }

    /// τ̄ as the findings record it (`None`: from τ_lo = 0, where τ̄ = δ/2 moves with δ).
    pub fn tau_mean(self) -> Option<f64> {
        match self {
            Placement::FromZero => None,
            Placement::Mean(t) => Some(t),
        }
    }

    /// The placement as tables print it.
    pub fn label(self) -> String {
        match self {
            Placement::FromZero => "τ̄ = δ/2 (τ_lo = 0)".into(),
            Placement::Mean(t) => format!("τ̄ = {t} s"),
        }
    }

    /// The largest δ the placement admits.
    pub fn cap(self) -> f64 {
        match self {
            Placement::FromZero => f64::INFINITY,
            Placement::Mean(t) => 2.0 * t,
        }
    }
}

/// The cases of the check: Example 1's circles (N = 8 at K = 2.5e-3) and Example 2's shape; the
/// quick profile keeps the first.
pub fn cases(profile: Profile) -> Vec<Case> {
    let [n4, n6, _] = paper::EXAMPLE1.map(|c| c.designed_gain);
    example_cases(profile, [(n4, 0.02), (n6, 0.02), (2.5e-3, 0.05), (paper::EXAMPLE2[0].designed_gain, 0.05)])
}

/// The placements checked: from zero and τ̄ = 150 s; the full profile adds τ̄ = 75 s and 300 s.
pub fn placements(profile: Profile) -> Vec<Placement> {
    profile.pick(
        vec![Placement::FromZero, Placement::Mean(paper::EXAMPLE1_MEAN_DELAY)],
        vec![
            Placement::FromZero,
            Placement::Mean(0.5 * paper::EXAMPLE1_MEAN_DELAY),
            Placement::Mean(paper::EXAMPLE1_MEAN_DELAY),
            Placement::Mean(2.0 * paper::EXAMPLE1_MEAN_DELAY),
        ],
    )
}
