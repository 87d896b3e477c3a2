//! The decay of a simulated trial: the least-squares rate of ‖ē‖ and the constant-free
//! envelope rate, the evidence behind Theorem 2's check and the fuzzer's `theorem2` property.
//! A run that gives no usable rate is kept, with why ([`FailedRun`]).

use crate::evidence::trials::{DelayKind, TrialSetup};
use pfc_models::metrics::{error_decay_rate, error_samples, fit_start};
use pfc_models::{Formation, Trajectory};
use serde::Serialize;

/// One closed-loop run and its decay.
#[derive(Debug, Clone, Serialize)]
pub struct DecayTrial {
    /// How the trial's delays were chosen.
    pub kind: DelayKind,
    /// The seed of the trial's frames, initial positions and random delays.
    pub seed: u64,
    /// Least-squares rate of ‖ē‖ over t ≥ τ_hi (or over the run when τ_hi ≥ half of it).
    pub rate: Option<f64>,
    /// `min_{t ≥ T/4} −ln(‖ē(t)‖/‖ē(0)‖)/t`: the rate a constant-free bound ‖ē(t)‖ ≤ ‖ē(0)‖e^{−βt} needs.
    pub envelope_rate: f64,
    /// Whether the simulator stopped the run as diverged.
    pub diverged: bool,
}

/// A run that gave no usable decay rate, and why: the simulator returned an error, the run
/// diverged, or no finite rate could be fitted.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailedRun {
    /// How the run's delays were chosen.
    pub kind: DelayKind,
    /// The seed of the run.
    pub seed: u64,
    /// Why the run gave no usable rate: the simulator's error, "diverged", or the unusable fit.
    pub why: String,
}

/// Sorts the results of a batch of runs into usable trials and failed runs; no run vanishes.
pub fn classify<E: std::fmt::Display>(
    results: Vec<(DelayKind, u64, Result<DecayTrial, E>)>,
) -> (Vec<DecayTrial>, Vec<FailedRun>) {
    let mut ok = Vec::new();
    let mut failed = Vec::new();
    for (kind, seed, result) in results {
        let why = match result {
            Err(e) => format!("simulation error: {e}"),
            Ok(t) if t.diverged => "diverged".to_string(),
            Ok(t) => match t.rate {
                Some(r) if r.is_finite() => {
                    ok.push(t);
                    continue;
                }
                Some(r) => format!("fitted rate is {r}"),
                None => "no decay rate could be fitted".to_string(),
            },
        };
        failed.push(FailedRun { kind, seed, why });
    }
    (ok, failed)
}

/// A section's line on failed runs: `"Failed runs: k of n simulations{context} gave no usable
/// decay rate: …."`, `None` when there were none.
pub fn failed_runs_note(failed: &[String], runs: usize, context: &str) -> Option<String> {
    (!failed.is_empty()).then(|| {
        format!(
            "Failed runs: {} of {runs} simulations{context} gave no usable decay rate: {}.",
            failed.len(),
            failed.join("; ")
        )
    })
}

impl TrialSetup {
    /// Runs trial `seed` under `kind` and fits its decay; `record` keeps the delays.
    pub fn decay_trial(
        &self,
        kind: &DelayKind,
        seed: u64,
        record: bool,
    ) -> pfc_models::Result<(DecayTrial, Trajectory)> {
        let (tr, _) = self.run(kind, seed, record)?;
        Ok((measure(&tr, &self.formation, kind.clone(), seed, self.bounds.hi()), tr))
    }
}

/// The decay rates of a finished run.
pub fn measure(tr: &Trajectory, f: &Formation, kind: DelayKind, seed: u64, tau_hi: f64) -> DecayTrial {
    let samples = error_samples(tr, f);
    let e0 = samples[0].1;
    let end = tr.time(tr.steps());
    let t_start = fit_start(tau_hi, end);
    let envelope_rate = samples
        .iter()
        .filter(|(t, _)| *t >= 0.25 * end && *t > 0.0)
        .map(|(t, e)| -(e / e0).ln() / t)
        .fold(f64::INFINITY, f64::min);
    DecayTrial {
        kind,
        seed,
        rate: if tr.diverged() { Some(f64::NEG_INFINITY) } else { error_decay_rate(&samples, t_start) },
        envelope_rate: if tr.diverged() { f64::NEG_INFINITY } else { envelope_rate },
        diverged: tr.diverged(),
    }
}
