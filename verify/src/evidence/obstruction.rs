//! Obstructions of the linearised loop (docs/limits.md) checked by the nonlinear simulator: an
//! obstruction's replay — its delay pattern from the start at rest that excites its root — is
//! run by the delayed closed loop, and the time at which J leaves the envelope e^{−2βt}J(0) is
//! compared with the linear prediction. The proof is the enclosed root; this is the
//! independent route.

use crate::error::VerifyError;
use crate::verdict::Counterexample;
use pfc_analysis::limits::obstruction::{
    equal_delay_obstruction, leak_obstruction, Obstruction, ObstructionPattern, RootProof, SearchBudget,
};
use pfc_analysis::limits::replay::{refuting_run, RefutingRun};
use pfc_models::metrics::error_norm_sq;
use pfc_models::scenario::DelaySpec;
use pfc_models::{simulate_pattern, DelayBounds, DelayPattern, Formation, SimOptions};
use std::collections::BTreeMap;
use std::path::Path;

/// The start's offset from the formation (m) in every replay.
pub const START_SIZE_M: f64 = 0.3;

/// The longest replay run (s).
pub const MAX_REPLAY_S: f64 = 20_000.0;

/// What the simulator shows for one obstruction's replay.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayCheck {
    /// The linear prediction of when J leaves the envelope (s).
    pub predicted: f64,
    /// When J first left it, `J(t) e^{2βt} > 1.01 J(0)` (s), if within the run.
    pub seen: Option<f64>,
    /// The run's length (s).
    pub duration: f64,
    /// The scenario and delay CSV that `pfc simulate` replays.
    pub run: RefutingRun,
}

impl ReplayCheck {
    /// Whether the run left the envelope.
    pub fn left_envelope(&self) -> bool {
        self.seen.is_some()
    }
}

/// Simulates the replay of `obstruction` for rate β (file names from `name`).
pub fn replay_check(
    formation: &Formation,
    obstruction: &Obstruction,
    beta: f64,
    name: &str,
) -> Result<ReplayCheck, VerifyError> {
    let run = refuting_run(formation, obstruction, beta, name, START_SIZE_M, MAX_REPLAY_S)?;
    let mut file = run.scenario.clone();
    // the same delays in memory: one constant delay per pair
    file.delay = DelaySpec {
        lo: file.delay.lo,
        hi: file.delay.hi,
        pattern: DelayPattern::PerPair { taus: obstruction.pattern.taus(formation.n()) },
    };
    let scenario = file.build(Path::new("."))?;
    let tr = simulate_pattern(&scenario.system, &scenario.pattern, scenario.bounds, SimOptions::default())?;
    let j0 = error_norm_sq(&tr.positions(0), formation);
    let stride = (tr.steps() / 4000).max(1);
    let seen = (0..=tr.steps())
        .step_by(stride)
        .find(|&k| error_norm_sq(&tr.positions(k), formation) * (2.0 * beta * tr.time(k)).exp() > 1.01 * j0)
        .map(|k| tr.time(k));
    Ok(ReplayCheck { predicted: run.start.violation_time, seen, duration: file.simulation.duration, run })
}

/// The obstruction as a counterexample: what it is, its parameters, and its replay files.
pub fn counterexample(obstruction: &Obstruction, replay: &ReplayCheck, what: &str) -> Counterexample {
    let root = obstruction.root();
    let mut parameters = BTreeMap::new();
    parameters.insert("gain K (1/s)".into(), format!("{:e}", obstruction.gain));
    parameters.insert("delay bounds (s)".into(), format!("[{}, {}]", obstruction.tau_lo, obstruction.tau_hi));
    parameters.insert("delays".into(), pattern_text(&obstruction.pattern));
    parameters.insert(
        "root (1/s)".into(),
        format!("{:.6e} ± {:.6e}i, disc radius {:.1e}", root.re, root.im.abs(), root.radius),
    );
    parameters.insert("proof".into(), proof_text(&obstruction.proof));
    parameters.insert(
        "replay".into(),
        match replay.seen {
            Some(t) => format!(
                "J e^(2βt)/J(0) first exceeds 1.01 at t = {t:.0} s (the excited mode alone would cross at {:.0} s)",
                replay.predicted
            ),
            None => format!(
                "J stays inside e^(−2βt)J(0) for the {:.0} s run (predicted {:.0} s)",
                replay.duration, replay.predicted
            ),
        },
    );
    Counterexample {
        description: what.into(),
        parameters,
        scenario: Some(replay.run.scenario.to_toml()),
        replay: Some((replay.run.replay_file.clone(), replay.run.replay_csv.clone())),
    }
}

/// The pattern in words.
pub fn pattern_text(p: &ObstructionPattern) -> String {
    match p {
        ObstructionPattern::Equal { tau } => format!("every pair at τ = {tau:.4} s"),
        ObstructionPattern::PerPair { taus } => {
            let lo = taus.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = taus.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            format!("one constant delay per pair, {lo:.4}–{hi:.4} s")
        }
    }
}

/// The proof in words.
pub fn proof_text(p: &RootProof) -> String {
    match p {
        RootProof::Shape { .. } => "shape root of (L1), enclosed; seen and excited for every shape start (Proposition S)".into(),
        RootProof::Leak(l) => format!(
            "simple root of Δ̂ (L7) by Krawczyk (contraction {:.2e}), shape minor ≥ {:.2e}, excitation ≥ {:.2e} (Proposition L)",
            l.contraction, l.shape_minor, l.excitation
        ),
    }
}

/// An obstruction that refutes β on `bounds` at gain K (equal constant delays on a grid, then
/// the rigid leak of per-pair delays), if one is proven: a certificate for that interval would
/// contradict it.
pub fn obstruction_within(formation: &Formation, gain: f64, bounds: DelayBounds, beta: f64) -> Option<Obstruction> {
    equal_delay_obstruction(formation, gain, bounds, beta, SearchBudget::DEFAULT)
        .filter(|o| o.refutes(beta))
        .or_else(|| leak_obstruction(formation, gain, bounds, beta).filter(|o| o.refutes(beta)))
}
