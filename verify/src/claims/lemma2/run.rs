//! The delayed runs Lemma 2 is checked on: a scenario file first (so that every run is
//! replayable by `pfc simulate --scenario`), then the simulation with recorded delays
//! ([`crate::evidence::replay`]).

use pfc_models::scenario::{
    ControllerSpec, DelaySpec, FormationSpec, FramesSpec, HistoryKind, InitialSpec, ScenarioFile, SimulationSpec,
};
use pfc_models::{DelayPattern, PerpConvention};

/// The file name a replay scenario refers to.
pub const REPLAY_FILE: &str = "lemma2-adversary.csv";

/// Example 1 of the paper (circle, predictor on) with its delays as a seeded random pattern.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// The number of agents N on the circle.
    pub n: usize,
    /// The circle's radius (m).
    pub radius: f64,
    /// `K` of (6).
    pub gain: f64,
    /// The lower delay bound τ_lo (s).
    pub tau_lo: f64,
    /// The upper delay bound τ_hi (s).
    pub tau_hi: f64,
    /// Seeds the frames, the initial positions and the delay pattern.
    pub seed: u64,
    /// Dwell of the random delay pattern, s.
    pub dwell: f64,
    /// The simulated horizon (s).
    pub duration: f64,
    /// The time step (s).
    pub dt: f64,
}

impl RunSpec {
    /// The scenario file of this run (random delays).
    pub fn scenario(&self) -> ScenarioFile {
        ScenarioFile {
            name: Some(format!("lemma2-n{}-seed{}", self.n, self.seed)),
            description: Some("Lemma 2 check: Example 1 circle, predictor on, random delays".into()),
            formation: FormationSpec::Circle { n: self.n, radius: self.radius },
            frames: FramesSpec::Seeded { seed: self.seed },
            initial: InitialSpec::Paper { seed: self.seed, d_max: 15.0 },
            controller: ControllerSpec {
                gain: self.gain,
                gamma: 1.0,
                convention: PerpConvention::Corrected,
                tau_lo: None,
                tau_hi: None,
            },
            delay: DelaySpec {
                lo: self.tau_lo,
                hi: self.tau_hi,
                pattern: DelayPattern::Random { seed: self.seed + 100, dwell: self.dwell },
            },
            simulation: SimulationSpec {
                duration: self.duration,
                dt: self.dt,
                history: HistoryKind::Rest,
                velocities: None,
                output_every: 10,
            },
        }
    }
}
