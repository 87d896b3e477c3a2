//! One simulated trial of the closed loop, built one way for every checker and the fuzzer: a
//! formation and gain ([`Case`]), a delay interval, a start, a seed and a delay schedule
//! ([`DelayKind`]). [`TrialSetup::system`] is the one place a trial's [`System`] is built.

use crate::evidence::adversary::GreedyAdversary;
use crate::paper;
use crate::verdict::{sig, Profile};
use pfc_analysis::limits::obstruction::rigid_root;
use pfc_models::controller::rot;
use pfc_models::initial::paper_random;
use pfc_models::scenario::{
    ControllerSpec, DelaySpec, FormationSpec, FramesSpec, HistoryKind, InitialSpec, ScenarioFile, SimulationSpec,
};
use pfc_models::{
    simulate, Controller, DelayBounds, DelayPattern, DelaySchedule, Formation, Frames, InitialHistory, PatternSchedule,
    PerpConvention, SimOptions, System, Trajectory, Vec2,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// One formation, gain and simulation step.
#[derive(Debug, Clone)]
pub struct Case {
    /// The case's name, as tables show it (e.g. "circle N=4, K=5.0e-3").
    pub name: String,
    /// The target formation.
    pub formation: Formation,
    /// The gain K of (6) (1/s).
    pub gain: f64,
    /// The simulation's time step (s).
    pub dt: f64,
}

/// Example 1's circles N = 4, 6, 8 (radius 6 m) and Example 2's 12-agent shape, each with its
/// `(gain, dt)`; the quick profile keeps the first.
pub fn example_cases(profile: Profile, gains_and_steps: [(f64, f64); 4]) -> Vec<Case> {
    let formations = [4, 6, 8]
        .map(|n| (format!("circle N={n}"), Formation::circle(n, paper::EXAMPLE1_RADIUS).expect("valid")))
        .into_iter()
        .chain([("twelve".to_string(), Formation::twelve())]);
    formations
        .zip(gains_and_steps)
        .map(|((shape, formation), (gain, dt))| Case {
            name: format!("{shape}, K={}", paper::printed(gain)),
            formation,
            gain,
            dt,
        })
        .take(profile.pick(1, 4))
        .collect()
}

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

impl DelayKind {
    /// The delay kind as tables and counterexamples name it, e.g. "square wave, half period 0.02 s".
    pub fn label(&self) -> String {
        match self {
            DelayKind::Pattern(p) => pattern_label(p),
            DelayKind::Adversary { every } => format!("greedy adversary, decides every {every} steps"),
        }
    }
}

/// A delay pattern as a reader names it, e.g. "random, dwell 5.000e0 s (seed 3)".
pub fn pattern_label(p: &DelayPattern) -> String {
    match p {
        DelayPattern::Constant { tau } => format!("constant τ = {} s", sig(*tau, 4)),
        DelayPattern::PerPair { taus } => format!("constant per pair ({} delays)", taus.len()),
        DelayPattern::Random { seed, dwell } => format!("random, dwell {} s (seed {seed})", sig(*dwell, 3)),
        DelayPattern::Square { half_period, seed } => format!(
            "square wave, half period {} s{}",
            sig(*half_period, 3),
            if seed.is_some() { ", random phases" } else { "" }
        ),
        DelayPattern::Sinusoid { period, .. } => format!("sinusoid, period {} s", sig(*period, 3)),
        DelayPattern::Replay(table) => format!("replayed table ({} samples)", table.times.len()),
    }
}

/// The delay kinds of a trial budget, cycling through constant delays at either bound, slow
/// and fast random switching, one-step and slow square waves, the adversary at two decision
/// rates, and one constant delay per pair at alternating ends of `pairs` pairs (which makes the
/// rigid rotation visible in J, run for its horizon: [`TrialSetup::for_kind`]).
pub fn trial_kinds(bounds: DelayBounds, dt: f64, pairs: usize, budget: usize, seed: u64) -> Vec<(DelayKind, u64)> {
    let delta = bounds.delta().max(dt);
    (0..budget)
        .map(|t| {
            let s = seed.wrapping_mul(1_000_003).wrapping_add(t as u64);
            let kind = match t % 9 {
                0 => DelayKind::Pattern(DelayPattern::Constant { tau: bounds.lo() }),
                1 => DelayKind::Pattern(DelayPattern::Random { seed: s, dwell: 0.1 * delta }),
                2 => DelayKind::Pattern(DelayPattern::Random { seed: s, dwell: dt }),
                3 => DelayKind::Pattern(DelayPattern::Square { half_period: dt, seed: Some(s) }),
                4 => DelayKind::Adversary { every: 1 },
                5 => DelayKind::Pattern(DelayPattern::Square { half_period: 0.5 * delta, seed: Some(s) }),
                6 => DelayKind::Pattern(DelayPattern::Constant { tau: bounds.hi() }),
                7 => DelayKind::Adversary { every: 100 },
                _ => DelayKind::Pattern(DelayPattern::PerPair {
                    taus: (0..pairs).map(|p| if p % 2 == 0 { bounds.lo() } else { bounds.hi() }).collect(),
                }),
            };
            (kind, s)
        })
        .collect()
}

/// How a trial starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Start {
    /// The paper's `q_i(0) = D_max(Θ − ½)`, D_max = 15 m.
    Paper,
    /// The target shape scaled by 1.2, turned by a random angle, each agent moved ≤ 0.3 m:
    /// close to the formation and larger, inside Theorem 2′'s default region of starts.
    NearFormation,
    /// The target shape shrunk to 0.7, turned by a random angle, each agent moved ≤ 0.3 m:
    /// smaller than the formation, inside Theorem 2′'s default region `J(0) < H₀/4`.
    Shrunken,
}

impl Start {
    /// The start as tables print it.
    pub fn label(self) -> &'static str {
        match self {
            Start::NearFormation => "near formation",
            Start::Shrunken => "shrunken shape",
            Start::Paper => "paper's random start",
        }
    }

    /// The initial positions of trial `seed`.
    pub fn positions(self, f: &Formation, seed: u64) -> Vec<Vec2> {
        match self {
            Start::Paper => paper_random(f.n(), PAPER_D_MAX, seed).expect("D_max = 15 is valid"),
            Start::NearFormation => turned_and_moved(f, 1.2, seed),
            Start::Shrunken => turned_and_moved(f, 0.7, seed),
        }
    }
}

/// The target scaled by `scale`, turned by a random angle, each agent moved ≤ 0.3 m.
fn turned_and_moved(f: &Formation, scale: f64, seed: u64) -> Vec<Vec2> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let r = rot(rng.gen_range(0.0..std::f64::consts::TAU));
    f.points().iter().map(|c| r * c * scale + Vec2::new(rng.gen_range(-0.3..0.3), rng.gen_range(-0.3..0.3))).collect()
}

/// The paper's random start `D_max` (m).
const PAPER_D_MAX: f64 = 15.0;

/// A trial's horizon: at least `at_least` and three times the longest delay, rounded up to a
/// whole number of steps (so that its replay scenario passes the step-grid rule).
pub fn horizon(at_least: f64, tau_hi: f64, dt: f64) -> f64 {
    pfc_models::sim::round_up_to_step_grid(at_least.max(3.0 * tau_hi), dt)
}

/// The shortest horizon of the checkers' trials (s).
pub const MIN_HORIZON: f64 = 300.0;

/// The longest horizon of a trial that looks for the rigid mode (s).
pub const SLOW_HORIZON_CAP: f64 = 3000.0;

/// Long enough to see the rigid rotation leak into J (docs/limits.md §2) at rate β: three
/// e-foldings of `e^{−2(ρ−β)t}` when the rigid mode decays at ρ > β (300 s at least), and
/// [`SLOW_HORIZON_CAP`] when it decays slower than β (then J e^{2βt} grows from the leak).
pub fn slow_mode_horizon(formation: &Formation, gain: f64, bounds: DelayBounds, beta: f64) -> f64 {
    let a = formation.n() as f64 * gain;
    match rigid_root(a, bounds.lo(), bounds.hi(), 3.0 * beta.max(1e-6)).map(|s| -s.re) {
        Some(rho) if rho > beta => (3.0 / (rho - beta)).clamp(MIN_HORIZON, SLOW_HORIZON_CAP),
        Some(_) => SLOW_HORIZON_CAP,
        None => MIN_HORIZON,
    }
}

/// The fixed part of every trial: formation, gain, γ, interval, horizon, step and start.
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
    /// How each trial starts.
    pub start: Start,
}

impl TrialSetup {
    /// The checkers' setup for `case` on `bounds`: γ = 1, the horizon [`horizon`]`(300 s, τ_hi)`.
    pub fn for_case(case: &Case, bounds: DelayBounds, start: Start) -> Self {
        Self {
            formation: case.formation.clone(),
            gain: case.gain,
            gamma: 1.0,
            bounds,
            duration: horizon(MIN_HORIZON, bounds.hi(), case.dt),
            dt: case.dt,
            start,
        }
    }

    /// The system of trial `seed`: seeded frames, the start's positions, the corrected c⊥ and
    /// the initial history at rest. Fails only for a gain or γ the controller refuses.
    pub fn system(&self, seed: u64) -> pfc_models::Result<System> {
        let n = self.formation.n();
        Ok(System {
            formation: self.formation.clone(),
            frames: Frames::seeded(n, seed),
            initial: self.start.positions(&self.formation, seed),
            controller: Controller::new(self.gain, self.gamma, PerpConvention::Corrected, self.bounds)?,
            history: InitialHistory::AtRest,
            duration: self.duration,
            dt: self.dt,
        })
    }

    /// The delay schedule of a kind.
    fn schedule(&self, kind: &DelayKind) -> pfc_models::Result<Box<dyn DelaySchedule>> {
        let pairs = self.formation.pairs().len();
        Ok(match kind {
            DelayKind::Pattern(p) => Box::new(PatternSchedule::new(p.clone(), self.bounds, pairs)?),
            DelayKind::Adversary { every } => {
                Box::new(GreedyAdversary::new(self.formation.clone(), self.bounds, *every))
            }
        })
    }

    /// This setup for `kind`: one constant delay per pair (the pattern that makes the rigid
    /// rotation visible) runs for [`slow_mode_horizon`] at β = 0.01 if that is longer.
    pub fn for_kind(&self, kind: &DelayKind) -> Self {
        match kind {
            DelayKind::Pattern(DelayPattern::PerPair { .. }) => {
                let slow = slow_mode_horizon(&self.formation, self.gain, self.bounds, paper::EXAMPLE1_BETA);
                Self { duration: self.duration.max(horizon(slow, self.bounds.hi(), self.dt)), ..self.clone() }
            }
            _ => self.clone(),
        }
    }

    /// Runs trial `seed` under `kind` (for its horizon, [`TrialSetup::for_kind`]); `record`
    /// keeps the delays (for replay files).
    pub fn run(&self, kind: &DelayKind, seed: u64, record: bool) -> pfc_models::Result<(Trajectory, System)> {
        let setup = self.for_kind(kind);
        let system = setup.system(seed)?;
        let tr = simulate(&system, setup.schedule(kind)?.as_mut(), SimOptions { record_delays: record })?;
        Ok((tr, system))
    }

    /// A scenario file that replays a trial bit for bit (`replay_file` names the delay CSV
    /// written beside it), with that CSV; `system` is the trial's.
    pub fn scenario(
        &self,
        name: &str,
        seed: u64,
        tr: &Trajectory,
        system: &System,
        replay_file: &str,
    ) -> (ScenarioFile, String) {
        let table = tr.replay_table().expect("the trial recorded its delays");
        let points: Vec<[f64; 2]> = self.formation.points().iter().map(|p| [p.x, p.y]).collect();
        let initial = match self.start {
            Start::Paper => InitialSpec::Paper { seed, d_max: PAPER_D_MAX },
            Start::NearFormation | Start::Shrunken => {
                InitialSpec::Points { points: system.initial.iter().map(|p| [p.x, p.y]).collect() }
            }
        };
        let file = ScenarioFile {
            name: Some(name.into()),
            description: Some(format!("replay of a decay trial (seed {seed})")),
            formation: FormationSpec::Points { points },
            frames: FramesSpec::Seeded { seed },
            initial,
            controller: ControllerSpec {
                gain: self.gain,
                gamma: self.gamma,
                convention: PerpConvention::Corrected,
                tau_lo: None,
                tau_hi: None,
            },
            delay: DelaySpec::replay(self.bounds, replay_file),
            simulation: SimulationSpec {
                duration: system.duration,
                dt: self.dt,
                history: HistoryKind::Rest,
                velocities: None,
                output_every: (tr.steps() / 1000).max(1),
            },
        };
        (file, table.to_csv(&self.formation.pairs().delay_labels()))
    }
}
