//! Simulated decay under many delay patterns inside one interval: the evidence behind
//! Theorem 2's check and of the fuzzing.

use crate::adversary::GreedyAdversary;
use pfc_models::initial::paper_random;
use pfc_models::metrics::{error_decay_rate, error_samples, fit_start};
use pfc_models::scenario::{
    ControllerSpec, DelaySpec, FormationSpec, FramesSpec, HistoryKind, InitialSpec, ScenarioFile, SimulationSpec,
};
use pfc_models::{
    simulate, Controller, DelayBounds, DelayPattern, DelaySchedule, Formation, Frames, InitialHistory, PatternSchedule,
    PerpConvention, SimOptions, System, Trajectory,
};
use serde::Serialize;

/// How the delays of one trial are chosen.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum DelayKind {
    /// A fixed delay pattern (constant, random switching or square wave) inside the interval.
    Pattern(DelayPattern),
    /// [`GreedyAdversary`] deciding every `every` steps.
    Adversary {
        /// Steps between the adversary's decisions (1 = every step).
        every: usize,
    },
}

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
pub fn classify(results: Vec<(DelayKind, u64, Result<DecayTrial, String>)>) -> (Vec<DecayTrial>, Vec<FailedRun>) {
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

/// The fixed part of every trial: formation, gain, interval, horizon.
#[derive(Debug, Clone)]
pub struct TrialSetup {
    /// The target formation (points c_i).
    pub formation: Formation,
    /// The gain K of (6) (1/s).
    pub gain: f64,
    /// The prediction weight γ of (6) (0: no prediction, as in \[9\]).
    pub gamma: f64,
    /// The delay interval [τ_lo, τ_hi] (s).
    pub bounds: DelayBounds,
    /// The simulated horizon T (s).
    pub duration: f64,
    /// The integration step (s).
    pub dt: f64,
}

impl TrialSetup {
    /// The system of trial `seed`: seeded frames and the paper's random initial positions.
    pub fn system(&self, seed: u64) -> System {
        let n = self.formation.n();
        System {
            formation: self.formation.clone(),
            frames: Frames::seeded(n, seed),
            initial: paper_random(n, 15.0, seed).expect("D_max = 15 is valid"),
            controller: Controller::new(self.gain, self.gamma, PerpConvention::Corrected, self.bounds)
                .expect("checked gains"),
            history: InitialHistory::AtRest,
            duration: self.duration,
            dt: self.dt,
        }
    }

    /// Runs one trial; `record` keeps the delays (for replay files).
    pub fn run(&self, kind: &DelayKind, seed: u64, record: bool) -> pfc_models::Result<(DecayTrial, Trajectory)> {
        let sys = self.system(seed);
        let pairs = self.formation.n() * (self.formation.n() - 1);
        let mut schedule: Box<dyn DelaySchedule> = match kind {
            DelayKind::Pattern(p) => Box::new(PatternSchedule::new(p.clone(), self.bounds, pairs)?),
            DelayKind::Adversary { every } => {
                Box::new(GreedyAdversary::new(self.formation.clone(), self.bounds, *every))
            }
        };
        let tr = simulate(&sys, schedule.as_mut(), SimOptions { record_delays: record })?;
        let trial = measure(&tr, &self.formation, kind.clone(), seed, self.bounds.hi());
        Ok((trial, tr))
    }

    /// A scenario file that replays a trial bit for bit (`replay_file` names the delay CSV
    /// written beside it).
    pub fn scenario(&self, name: &str, seed: u64, tr: &Trajectory, replay_file: &str) -> (ScenarioFile, String) {
        let table = tr.replay_table().expect("the trial recorded its delays");
        let points: Vec<[f64; 2]> = self.formation.points().iter().map(|p| [p.x, p.y]).collect();
        let file = ScenarioFile {
            name: Some(name.into()),
            description: Some(format!("replay of a decay trial (seed {seed})")),
            formation: FormationSpec::Points { points },
            frames: FramesSpec::Seeded { seed },
            initial: InitialSpec::Paper { seed, d_max: 15.0 },
            controller: ControllerSpec {
                gain: self.gain,
                gamma: self.gamma,
                convention: PerpConvention::Corrected,
                tau_lo: None,
                tau_hi: None,
            },
            delay: DelaySpec::replay(self.bounds, replay_file),
            simulation: SimulationSpec {
                duration: self.duration,
                dt: self.dt,
                history: HistoryKind::Rest,
                velocities: None,
                output_every: (tr.steps() / 1000).max(1),
            },
        };
        (file, table.to_csv(&self.formation.pairs().delay_labels()))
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

/// The delay kinds of a trial budget, cycling through constant delays at either bound, slow
/// and fast random switching, one-step and slow square waves, and the adversary at two
/// decision rates.
pub fn trial_kinds(bounds: DelayBounds, dt: f64, budget: usize, seed: u64) -> Vec<(DelayKind, u64)> {
    let delta = bounds.delta().max(dt);
    (0..budget)
        .map(|t| {
            let s = seed.wrapping_mul(1_000_003).wrapping_add(t as u64);
            let kind = match t % 8 {
                0 => DelayKind::Pattern(DelayPattern::Constant { tau: bounds.lo() }),
                1 => DelayKind::Pattern(DelayPattern::Random { seed: s, dwell: 0.1 * delta }),
                2 => DelayKind::Pattern(DelayPattern::Random { seed: s, dwell: dt }),
                3 => DelayKind::Pattern(DelayPattern::Square { half_period: dt, seed: Some(s) }),
                4 => DelayKind::Adversary { every: 1 },
                5 => DelayKind::Pattern(DelayPattern::Square { half_period: 0.5 * delta, seed: Some(s) }),
                6 => DelayKind::Pattern(DelayPattern::Constant { tau: bounds.hi() }),
                _ => DelayKind::Adversary { every: 100 },
            };
            (kind, s)
        })
        .collect()
}
