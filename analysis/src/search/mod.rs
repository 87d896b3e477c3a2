//! Algorithms 1 and 2 of Section 5, exactly as printed, and a faster search that reaches the
//! same answer with far fewer LMI solves. Both run on a feasibility oracle `(K, δ) ↦ Decision`
//! (one LMI solve per call), so they are testable without a solver.
//!
//! Clarabel has no warm start: every solve starts from scratch. The fast search saves solves
//! instead: it brackets δ_max and then interpolates the solver's margin t*(δ), which crosses
//! zero at δ_max; it warm-starts each bracket from the previous gain's δ_max; and it maximises
//! δ_max(K) by Brent's method on K.

mod fast;
mod printed;

pub use fast::{algorithm2_fast, max_delay_fast, DelayGuess, FastParameters, MarginModel};
pub use printed::{algorithm1_printed, algorithm2_printed, PrintedParameters};

use crate::error::{AnalysisError, Result};
use crate::lmi::certificate::Certificate;
use crate::lmi::decision::{Decision, UpperEnd};
use serde::{Deserialize, Serialize};

/// One report per LMI solve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Progress {
    /// The solves so far, this one included.
    pub solves: usize,
    /// The gain K (1/s) of this solve.
    pub k: f64,
    /// The δ (s) of this solve (β (1/s) in `max_rate`).
    pub delta: f64,
    /// Proven feasible (a rigorously checked certificate).
    pub feasible: bool,
}

/// The printed algorithms or the fast search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Algorithms 1–2 as printed in Section 5.
    Printed,
    /// The fast search (bracket and margin interpolation; Brent's method on K).
    #[default]
    Fast,
}

impl std::str::FromStr for Algorithm {
    type Err = AnalysisError;

    /// `printed` or `fast`.
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "printed" => Ok(Algorithm::Printed),
            "fast" => Ok(Algorithm::Fast),
            _ => Err(AnalysisError::SearchParameter {
                what: "algorithm",
                why: format!("unknown algorithm \"{s}\"; use printed or fast"),
            }),
        }
    }
}

/// Why a search stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stop {
    /// The algorithm's own stopping rule.
    Converged,
    /// The iteration limit p_max.
    IterationLimit,
    /// Algorithm 1's start δ* (or the fast search's floor) was not proven feasible
    /// (Corollary 1 needs K > β/N): δ_max = 0. The bracket's upper end says whether that
    /// start was proven infeasible.
    StartNotProven,
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Stop::Converged => "converged",
            Stop::IterationLimit => "iteration limit reached",
            Stop::StartNotProven => "the start was not proven feasible",
        })
    }
}

/// The feasibility oracle: one LMI solve at (K, δ).
pub type Oracle<'a> = dyn FnMut(f64, f64) -> Result<Decision> + 'a;

/// Counts solves and reports progress.
pub struct Session<'a, 'b> {
    oracle: &'a mut Oracle<'b>,
    progress: &'a mut dyn FnMut(Progress),
    /// The solves made so far.
    pub solves: usize,
}

impl<'a, 'b> Session<'a, 'b> {
    /// A session with no solves yet; `progress` is called after every solve.
    pub fn new(oracle: &'a mut Oracle<'b>, progress: &'a mut dyn FnMut(Progress)) -> Self {
        Self { oracle, progress, solves: 0 }
    }

    fn decide(&mut self, k: f64, delta: f64) -> Result<Decision> {
        let d = (self.oracle)(k, delta)?;
        self.solves += 1;
        (self.progress)(Progress { solves: self.solves, k, delta, feasible: d.is_proven_feasible() });
        Ok(d)
    }
}

/// The largest δ proven feasible for one K, and what is known just above it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DelaySearch {
    /// The gain K (1/s).
    pub k: f64,
    /// The certified δ_max (0 if none was proven feasible).
    pub delta_max: f64,
    /// The smallest δ tried above it that was not proven feasible, if any, with the evidence
    /// there (proven infeasible with the dual bound's radius R, or not proven, with why): the
    /// bracket `[delta_max, upper_end.delta)`.
    pub upper_end: Option<UpperEnd>,
    /// The solver-margin interpolation of the crossing (fast search only).
    pub delta_estimate: Option<f64>,
    /// The solver margin near the crossing, from the probes (fast search only).
    pub margin_model: Option<MarginModel>,
    /// The certificate at `delta_max`, if one was proven.
    pub certificate: Option<Certificate>,
    /// The LMI solves of this search.
    pub solves: usize,
    /// Iterations of the search loop (Algorithm 1's p; the solves for the fast search).
    pub iterations: usize,
    /// Why the search stopped.
    pub stop: Stop,
}

/// The gain that maximises δ_max, with the evaluated curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainSearch {
    /// The best gain K (1/s).
    pub k: f64,
    /// The δ search at that gain.
    pub delta: DelaySearch,
    /// Every (K, δ_max) evaluated, in order.
    pub curve: Vec<(f64, f64)>,
    /// The LMI solves of the whole search.
    pub solves: usize,
    /// Iterations of the K loop.
    pub iterations: usize,
    /// Why the K search stopped.
    pub stop: Stop,
}

/// The search at a gain with nothing certified (no solve: K ≤ 0).
fn zero_delay(k: f64) -> DelaySearch {
    DelaySearch {
        k,
        delta_max: 0.0,
        upper_end: None,
        delta_estimate: None,
        margin_model: None,
        certificate: None,
        solves: 0,
        iterations: 0,
        stop: Stop::StartNotProven,
    }
}

#[cfg(test)]
mod tests;
