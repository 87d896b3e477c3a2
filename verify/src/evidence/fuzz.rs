//! The fuzz engine: proptest strategies for delays, formations, frames and initial conditions;
//! properties tied to the paper's claims; a runner with a seed and a budget whose failures
//! shrink to minimal patterns and are written as scenario files that `pfc simulate --scenario`
//! replays bit for bit; and an adversarial search to compare with random sampling at equal
//! simulation budget. The fuzzing claim of the report (`claims::fuzz`) and the `fuzz` command
//! use it.

use crate::evidence::decay::DecayTrial;
use crate::evidence::envelope::{leaves_linearised_bound, EnvelopeTrial, LINEARISED_SLACK};
use crate::evidence::trials::{horizon, slow_mode_horizon, DelayKind, Start, TrialSetup, SLOW_HORIZON_CAP};
use pfc_models::error::num;
use pfc_models::{DelayBounds, DelayPattern, Formation, ReplayTable, Trajectory, Vec2};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestError, TestRng, TestRunner};
use serde::Serialize;
use std::cell::RefCell;

/// A delay pattern as proptest generates and shrinks it: for each ordered pair, segments of
/// `(length in steps, level)`, the level `l ∈ 0..=LEVELS` mapping to `τ_lo + (l/LEVELS)·δ`;
/// after its last segment a pair keeps its last level. Shrinking shortens the lists and lowers
/// the levels (integers, so that shrinking a level costs a few trials, not fifty).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum DelayGenome {
    /// For each ordered pair, its segments `(length in steps, level)`.
    Piecewise(Vec<Vec<(u32, u8)>>),
    /// Square wave between the bounds with a half period of `half_steps` steps, pair phases seeded.
    Square {
        /// The half period, in steps.
        half_steps: u32,
        /// The seed of the pairs' phases.
        seed: u64,
    },
    /// One constant level per pair.
    Constant(Vec<u8>),
}

/// Number of delay levels above `τ_lo`: `τ = τ_lo + (l / LEVELS) δ`.
pub const LEVELS: u8 = 32;

impl DelayGenome {
    /// The concrete pattern for `bounds`, at step `dt`, over `steps` steps.
    pub fn pattern(&self, bounds: DelayBounds, dt: f64) -> DelayPattern {
        let level = |l: u8| {
            (bounds.lo() + (l.min(LEVELS) as f64 / LEVELS as f64) * bounds.delta()).clamp(bounds.lo(), bounds.hi())
        };
        match self {
            Self::Square { half_steps, seed } => {
                DelayPattern::Square { half_period: *half_steps as f64 * dt, seed: Some(*seed) }
            }
            Self::Constant(levels) => DelayPattern::PerPair { taus: levels.iter().map(|x| level(*x)).collect() },
            Self::Piecewise(pairs) => {
                let mut switch_steps: Vec<u64> = vec![0];
                for segments in pairs {
                    let mut at = 0u64;
                    for (len, _) in segments {
                        at += *len as u64;
                        switch_steps.push(at);
                    }
                }
                switch_steps.sort_unstable();
                switch_steps.dedup();
                let value_at = |segments: &[(u32, u8)], step: u64| {
                    let mut end = 0u64;
                    for (len, x) in segments {
                        end += *len as u64;
                        if step < end {
                            return level(*x);
                        }
                    }
                    segments.last().map_or(bounds.lo(), |s| level(s.1))
                };
                DelayPattern::Replay(ReplayTable {
                    times: switch_steps.iter().map(|s| *s as f64 * dt).collect(),
                    taus: switch_steps.iter().map(|s| pairs.iter().map(|seg| value_at(seg, *s)).collect()).collect(),
                })
            }
        }
    }

    /// The genome as a reader names it, e.g. "piecewise constant per pair: 3 segments on 2 of 12 pairs".
    pub fn label(&self) -> String {
        match self {
            Self::Piecewise(pairs) => format!(
                "piecewise constant per pair: {} segments on {} of {} pairs",
                self.size(),
                pairs.iter().filter(|p| !p.is_empty()).count(),
                pairs.len()
            ),
            Self::Square { half_steps, seed } => {
                format!("square wave between the bounds, half period {half_steps} steps (phases seed {seed})")
            }
            Self::Constant(levels) => format!("constant per pair ({} pairs)", levels.len()),
        }
    }

    /// Number of switching segments, a measure of how small a shrunk counterexample is.
    pub fn size(&self) -> usize {
        match self {
            Self::Piecewise(p) => p.iter().map(Vec::len).sum(),
            Self::Square { .. } => 1,
            Self::Constant(_) => 0,
        }
    }
}

/// Delay genomes for `pairs` ordered pairs over about `steps` steps: piecewise constant with
/// switching down to one step, one-step to long square waves, and constants, mixed.
pub fn delay_genome(pairs: usize, steps: u32) -> impl Strategy<Value = DelayGenome> {
    let segment = (1..=steps.max(2) / 4, 0..=LEVELS);
    let fast = (1..=20u32, 0..=LEVELS);
    prop_oneof![
        3 => proptest::collection::vec(proptest::collection::vec(segment, 0..8), pairs).prop_map(DelayGenome::Piecewise),
        2 => proptest::collection::vec(proptest::collection::vec(fast, 0..40), pairs).prop_map(DelayGenome::Piecewise),
        2 => (1..=steps.max(2) / 2, any::<u64>()).prop_map(|(half_steps, seed)| DelayGenome::Square { half_steps, seed }),
        1 => proptest::collection::vec(0..=LEVELS, pairs).prop_map(DelayGenome::Constant),
    ]
}

/// Non-degenerate formations of `n` agents: a circle, or random points at least 1 m apart.
pub fn formation(n: usize) -> impl Strategy<Value = Formation> {
    let circle = (2.0..10.0f64).prop_map(move |r| Formation::circle(n, r).expect("n ≥ 2, r > 0"));
    let points = proptest::collection::vec((-10.0..10.0f64, -10.0..10.0f64), n)
        .prop_filter("points at least 1 m apart", |p| {
            p.iter().enumerate().all(|(i, a)| p[..i].iter().all(|b| (a.0 - b.0).hypot(a.1 - b.1) >= 1.0))
        })
        .prop_map(|p| Formation::from_points(p.into_iter().map(|(x, y)| Vec2::new(x, y)).collect()).expect("distinct"));
    prop_oneof![circle, points]
}

/// One generated trial: delays, seeds of frames and initial positions, and the mean delay.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Case {
    /// The delay pattern, as generated and shrunk.
    pub genome: DelayGenome,
    /// The seed of the frames and initial positions.
    pub seed: u64,
    /// `τ_lo` of the interval; δ is fixed by the certificate.
    pub tau_lo: f64,
}

/// What the `theorem2` property judges, and on which interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Judged {
    /// The paper's Theorem 2 (δ only): τ_lo drawn from [0, 200) s, the paper's random start, the
    /// decay rate of ‖ē‖ judged against β.
    Paper,
    /// Theorem 2′ on `[τ_lo, τ_lo + δ]`: every case uses that interval, starts near the formation,
    /// and is judged by Theorem 2′'s conclusion `J(t) ≤ e^{−2βt}J(0)` where Assumption 1′ held
    /// along the run (runs where it failed can neither refute nor confirm, and are counted).
    Corrected {
        /// The lower delay bound (s).
        tau_lo: f64,
    },
    /// Theorem L (linearised) on `[τ_lo, τ_lo + δ]`: every case uses that interval, starts near
    /// the formation, runs for the slow rigid mode's horizon ([`slow_mode_horizon`]) and fails when
    /// `max_t J(t)e^{2βt}/J(0)` leaves `constant·(1 + LINEARISED_SLACK)` (constant = c²) or the run diverges
    /// ([`leaves_linearised_bound`]; Assumption 1′ plays no role, every run counts). The greedy
    /// adversary's runs on the same interval are part of the property ([`linearised_adversary`]).
    Linearised {
        /// The lower delay bound (s).
        tau_lo: f64,
        /// The bound c² on `J(t)e^{2βt}/J(0)` of the checked certificate (TL8; c bounds ‖Px‖,
        /// [`pfc_analysis::linear::theorem_l::LinearisedCheck::j_constant`]).
        constant: f64,
    },
}

impl Judged {
    /// The fixed lower delay bound of Theorem 2′ or Theorem L, `None` for the paper's theorem.
    pub fn tau_lo(&self) -> Option<f64> {
        match *self {
            Judged::Paper => None,
            Judged::Corrected { tau_lo } | Judged::Linearised { tau_lo, .. } => Some(tau_lo),
        }
    }

    /// The theorem as the command line names it: `paper`, `corrected` or `linearised`.
    pub fn name(&self) -> &'static str {
        match self {
            Judged::Paper => "paper",
            Judged::Corrected { .. } => "corrected",
            Judged::Linearised { .. } => "linearised",
        }
    }
}

/// As fields of [`Certified`]'s JSON: nothing for the paper's theorem, `tau_lo` for Theorem 2′,
/// `theorem`, `tau_lo` and `constant` for Theorem L.
impl Serialize for Judged {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(None)?;
        match *self {
            Judged::Paper => {}
            Judged::Corrected { tau_lo } => map.serialize_entry("tau_lo", &tau_lo)?,
            Judged::Linearised { tau_lo, constant } => {
                map.serialize_entry("theorem", self.name())?;
                map.serialize_entry("tau_lo", &tau_lo)?;
                map.serialize_entry("constant", &constant)?;
            }
        }
        map.end()
    }
}

/// A certified point `(K, β, δ)` for a formation (from Theorem 2's or 2′'s LMI, or Theorem L's
/// frequency test), which the `theorem2` property tests in simulation.
#[derive(Debug, Clone, Serialize)]
pub struct Certified {
    /// The formation the certificate is for.
    #[serde(skip)]
    pub formation: Formation,
    /// The certified gain K (1/s).
    pub gain: f64,
    /// The certified decay rate β (1/s).
    pub beta: f64,
    /// The certified interval width δ (s).
    pub delta: f64,
    /// γ of the simulated controller: 1 as the theorem assumes; 0 plants a bug.
    pub gamma: f64,
    /// Delays are drawn from an interval this many times wider than δ (1 = as certified).
    pub widen: f64,
    /// What is judged: the paper's Theorem 2, Theorem 2′ or Theorem L, with their intervals.
    #[serde(flatten)]
    pub judged: Judged,
}

/// One run of the greedy adversary under `fuzz --theorem linearised`, judged by Theorem L's rule.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AdversaryRun {
    /// Steps between the adversary's decisions.
    pub every: usize,
    /// The seed of the run's frames and start.
    pub seed: u64,
    /// `max_t J(t)e^{2βt}/J(0)` (∞ if the run diverged, NaN if it could not be simulated).
    pub envelope: f64,
    /// Whether the run left `c²·e^{−2βt}J(0)` ([`leaves_linearised_bound`]).
    pub leaves: bool,
    /// Why the run could not be simulated, if it could not (not a pass: counted as unmeasured).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// The decision periods (steps) of the greedy adversary's runs under `fuzz --theorem linearised`.
pub const ADVERSARY_PERIODS: [usize; 4] = [1, 10, 100, 1000];

/// What the fuzzer tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Property {
    /// Theorem 2: the simulated decay rate of ‖ē‖ is at least the certified β.
    Theorem2,
    /// Local frames do not change global trajectories.
    FrameInvariance,
}

impl Property {
    /// The property named `name` (one of [`Property::NAMES`]), `None` if there is none.
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "theorem2" => Some(Self::Theorem2),
            "frame-invariance" => Some(Self::FrameInvariance),
            _ => None,
        }
    }

    /// The properties' names as the command line spells them.
    pub const NAMES: [&'static str; 2] = ["theorem2", "frame-invariance"];
}

/// Settings of one fuzzing run.
#[derive(Debug, Clone)]
pub struct FuzzSettings {
    /// The number of generated cases to test.
    pub budget: u32,
    /// The seed of the proptest runner (fixed, so runs reproduce).
    pub seed: u64,
    /// The simulated horizon (s) (lengthened to at least 3 τ_hi).
    pub duration: f64,
    /// The time step (s).
    pub dt: f64,
    /// Slack under β before a trial counts as a failure (fit noise, O(dt) discretisation).
    pub rate_tolerance: f64,
}

/// How a fuzzing run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum FuzzResult {
    /// Every case of the budget held the property (or could not be measured: see
    /// [`FuzzOutcome::unmeasured`]).
    Passed,
    /// A case failed the property, shrunk to a minimal failing case.
    Failed {
        /// The minimal failing case.
        case: Case,
        /// Its metric (as [`FuzzOutcome::worst_metric`]).
        metric: f64,
        /// The runner's reason.
        why: String,
    },
    /// The runner stopped before its budget (too many rejected cases): nothing is verified.
    Aborted {
        /// The runner's reason.
        why: String,
    },
}

/// The worst trial of a run, and how the run ended.
#[derive(Debug, Clone)]
pub struct FuzzOutcome {
    /// The property tested.
    pub property: Property,
    /// The cases requested (the budget).
    pub trials: u32,
    /// The simulations made, shrinking included.
    pub simulations: u32,
    /// The smallest decay rate (theorem2), the largest envelope (Theorem 2′) or the largest
    /// gap (invariance) met.
    pub worst_metric: f64,
    /// The case that gave [`FuzzOutcome::worst_metric`].
    pub worst_case: Case,
    /// Passed, failed with the shrunk case, or aborted.
    pub result: FuzzResult,
    /// Cases whose metric could not be measured (no finite decay rate, or a NaN gap): passed to
    /// the runner so that the search goes on, but counted here so that they cannot vanish.
    pub unmeasured: Vec<String>,
    /// Theorem 2′ cases where Assumption 1′ failed along the run (they neither refute nor confirm).
    pub assumption_failed: Option<u32>,
    /// Theorem L: the greedy adversary's runs on the certified interval, part of the property
    /// (empty for the other theorems and properties).
    pub adversary: Vec<AdversaryRun>,
}

impl FuzzOutcome {
    /// Whether a case, or a run of the greedy adversary, failed the property (an abort is not a
    /// failure).
    pub fn failed(&self) -> bool {
        matches!(self.result, FuzzResult::Failed { .. }) || self.adversary_counterexample().is_some()
    }

    /// The adversary run that left Theorem L's bound furthest, if one did.
    pub fn adversary_counterexample(&self) -> Option<&AdversaryRun> {
        self.adversary.iter().filter(|r| r.leaves).max_by(|a, b| a.envelope.total_cmp(&b.envelope))
    }

    /// The shrunk failing case and its metric, if a case failed.
    pub fn counterexample(&self) -> Option<(&Case, f64)> {
        match &self.result {
            FuzzResult::Failed { case, metric, .. } => Some((case, *metric)),
            _ => None,
        }
    }

    /// Why the runner aborted, if it did.
    pub fn aborted(&self) -> Option<&str> {
        match &self.result {
            FuzzResult::Aborted { why } => Some(why),
            _ => None,
        }
    }

    /// The run's outcome in words: the cases passed, the failure, or why it aborted (and, for
    /// Theorem L, the adversary's runs).
    pub fn message(&self) -> String {
        let cases = match &self.result {
            FuzzResult::Passed => format!("{} cases passed", self.trials),
            FuzzResult::Failed { why, .. } => format!("failed: {why}"),
            FuzzResult::Aborted { why } => format!("aborted: {why}"),
        };
        if self.adversary.is_empty() {
            return cases;
        }
        let adversary = match self.adversary_counterexample() {
            Some(r) => format!(
                "the greedy adversary deciding every {} steps (seed {}) left c²·e^(−2βt)J(0): max J e^(2βt)/J(0) = {:.4e}",
                r.every,
                r.seed,
                r.envelope
            ),
            None => {
                let unmeasured = self.adversary.iter().filter(|r| r.error.is_some()).count();
                format!(
                    "{} of {} greedy adversary runs inside c²·e^(−2βt)J(0){}",
                    self.adversary.len() - unmeasured,
                    self.adversary.len(),
                    if unmeasured > 0 { format!(", {unmeasured} not simulated") } else { String::new() }
                )
            }
        };
        format!("{cases}; {adversary}")
    }
}

/// The JSON of `fuzz --json`: the outcome's fields, with `failed`, `counterexample`, `message`
/// and `aborted` derived from [`FuzzOutcome::result`].
impl Serialize for FuzzOutcome {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(None)?;
        map.serialize_entry("property", &self.property)?;
        map.serialize_entry("trials", &self.trials)?;
        map.serialize_entry("simulations", &self.simulations)?;
        map.serialize_entry("worst_metric", &self.worst_metric)?;
        map.serialize_entry("worst_case", &self.worst_case)?;
        map.serialize_entry("failed", &self.failed())?;
        map.serialize_entry("counterexample", &self.counterexample())?;
        map.serialize_entry("message", &self.message())?;
        if !self.unmeasured.is_empty() {
            map.serialize_entry("unmeasured", &self.unmeasured)?;
        }
        if let Some(why) = self.aborted() {
            map.serialize_entry("aborted", why)?;
        }
        if let Some(n) = self.assumption_failed {
            map.serialize_entry("assumption_failed", &n)?;
        }
        if !self.adversary.is_empty() {
            map.serialize_entry("adversary", &self.adversary)?;
            map.serialize_entry("adversary_counterexample", &self.adversary_counterexample())?;
        }
        map.end()
    }
}

fn seed_bytes(seed: u64) -> [u8; 32] {
    let mut b = [0u8; 32];
    for (k, chunk) in b.chunks_mut(8).enumerate() {
        chunk.copy_from_slice(&seed.wrapping_add(0x9E37_79B9_7F4A_7C15u64.wrapping_mul(k as u64 + 1)).to_le_bytes());
    }
    b
}

/// Why a fuzz run was refused before any simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FuzzSetupError {
    /// A number outside its range.
    #[error("{what} must be {must}, got {}", num(*.value))]
    OutOfRange {
        /// The number's name.
        what: &'static str,
        /// The value given.
        value: f64,
        /// The range it must lie in, in words.
        must: &'static str,
    },
    /// A budget of zero cases.
    #[error("the budget must be at least one case")]
    NoBudget,
    /// The longest case would take more than [`MAX_STEPS`] steps.
    #[error("a run of {} s at dt = {} s takes more than {MAX_STEPS:.0} steps: raise dt, or lower δ or its widening", num(*.longest), num(*.dt))]
    TooManySteps {
        /// The longest case's horizon (s).
        longest: f64,
        /// The time step (s).
        dt: f64,
    },
    /// Fewer than eight steps in the horizon.
    #[error("dt = {} s leaves fewer than 8 steps in {} s: lower dt", num(*.dt), num(*.duration))]
    TooFewSteps {
        /// The time step (s).
        dt: f64,
        /// The horizon (s).
        duration: f64,
    },
}

/// The largest lower delay bound a generated case draws (`τ_lo ∈ [0, 200)` s).
pub const TAU_LO_MAX: f64 = 200.0;
/// Runs longer than this many steps are refused rather than attempted.
pub const MAX_STEPS: f64 = 5e6;
/// A case's simulated time: the settings' duration, or three times its largest delay, rounded
/// up to a whole number of steps (so that its replay scenario passes the step-grid rule).
pub fn run_duration(s: &FuzzSettings, tau_hi: f64) -> f64 {
    horizon(s.duration, tau_hi, s.dt)
}

/// τ_lo of the random-vs-adversary comparison: `τ̄ − δ/2` at Example 1's τ̄ = 150 s, or 0 when δ/2 > 150 s.
pub fn comparison_tau_lo(delta: f64) -> f64 {
    (150.0 - 0.5 * delta).max(0.0)
}

/// The simulation methods below assume [`Certified::validate`] passed: their `expect`s state
/// what it guarantees.
impl Certified {
    /// Every number a fuzz run needs, checked before any simulation: the errors say what to fix.
    pub fn validate(&self, s: &FuzzSettings) -> Result<(), FuzzSetupError> {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let non_negative = |x: f64| x.is_finite() && x >= 0.0;
        let checks = [
            ("the decay rate β (1/s)", self.beta, non_negative(self.beta), "a finite number ≥ 0"),
            ("the gain K (1/s)", self.gain, positive(self.gain), "a finite number > 0"),
            ("the interval width δ (s)", self.delta, non_negative(self.delta), "a finite number ≥ 0"),
            (
                "the widening factor of δ",
                self.widen,
                self.widen.is_finite() && self.widen >= 1.0,
                "a finite number ≥ 1",
            ),
            ("γ", self.gamma, (0.0..=1.0).contains(&self.gamma), "in [0, 1]"),
            ("the time step dt (s)", s.dt, positive(s.dt), "a finite number > 0"),
            ("the horizon (s)", s.duration, positive(s.duration), "a finite number > 0"),
        ];
        if let Some((what, value, _, must)) = checks.into_iter().find(|c| !c.2) {
            return Err(FuzzSetupError::OutOfRange { what, value, must });
        }
        let judged = match self.judged {
            Judged::Paper => None,
            Judged::Corrected { tau_lo } => Some((tau_lo, 1.0)),
            Judged::Linearised { tau_lo, constant } => Some((tau_lo, constant)),
        };
        if let Some((tau_lo, constant)) = judged {
            if !non_negative(tau_lo) {
                return Err(FuzzSetupError::OutOfRange {
                    what: "the lower delay bound τ_lo (s)",
                    value: tau_lo,
                    must: "a finite number ≥ 0",
                });
            }
            if !positive(constant) {
                return Err(FuzzSetupError::OutOfRange {
                    what: "Theorem L's bound c² on J(t)e^(2βt)/J(0)",
                    value: constant,
                    must: "a finite number > 0",
                });
            }
        }
        if s.budget == 0 {
            return Err(FuzzSetupError::NoBudget);
        }
        let longest = run_duration(s, self.longest_tau_lo() + self.widen * self.delta).max(SLOW_HORIZON_CAP);
        if longest / s.dt > MAX_STEPS {
            return Err(FuzzSetupError::TooManySteps { longest, dt: s.dt });
        }
        if s.duration / s.dt < 8.0 {
            return Err(FuzzSetupError::TooFewSteps { dt: s.dt, duration: s.duration });
        }
        Ok(())
    }

    /// The largest lower delay bound a case uses: [`TAU_LO_MAX`], or the fixed τ_lo if larger.
    pub fn longest_tau_lo(&self) -> f64 {
        self.judged.tau_lo().map_or(TAU_LO_MAX, |lo| lo.max(TAU_LO_MAX))
    }

    /// The simulated interval of a case: `[τ_lo, τ_lo + widen·δ]`.
    pub fn bounds(&self, case: &Case) -> DelayBounds {
        DelayBounds::with_width(case.tau_lo, self.widen * self.delta).expect("generated bounds are valid")
    }

    /// The trial setup of `case`: the certified formation and gain, the case's interval
    /// ([`Certified::bounds`]), the settings' step, a horizon of at least 3 τ_hi (for Theorem L,
    /// at least the slow rigid mode's [`slow_mode_horizon`] on that interval at β, as the report's
    /// Theorem L trials), and the start: near the formation for Theorem 2′ and Theorem L, the
    /// paper's random start otherwise.
    pub fn setup(&self, case: &Case, s: &FuzzSettings) -> TrialSetup {
        let bounds = self.bounds(case);
        let duration = match self.judged {
            Judged::Linearised { .. } => horizon(
                s.duration.max(slow_mode_horizon(&self.formation, self.gain, bounds, self.beta)),
                bounds.hi(),
                s.dt,
            ),
            _ => run_duration(s, bounds.hi()),
        };
        TrialSetup {
            formation: self.formation.clone(),
            gain: self.gain,
            gamma: self.gamma,
            bounds,
            duration,
            dt: s.dt,
            start: if self.judged.tau_lo().is_some() { Start::NearFormation } else { Start::Paper },
        }
    }

    /// The delays of a case, as a trial kind.
    fn kind(&self, case: &Case, s: &FuzzSettings) -> DelayKind {
        DelayKind::Pattern(case.genome.pattern(self.bounds(case), s.dt))
    }

    /// Simulates a Theorem-2′ case (near-formation start, recorded delays): its envelope at the
    /// certified β, Assumption 1′ and the run, as the Theorem 2′ checker measures them.
    pub fn corrected_trial(
        &self,
        case: &Case,
        s: &FuzzSettings,
    ) -> pfc_models::Result<(EnvelopeTrial, Trajectory, pfc_models::System)> {
        self.setup(case, s).envelope_trial(&self.kind(case, s), case.seed, self.beta)
    }

    /// Simulates a Theorem L case (near-formation start, the slow mode's horizon): its
    /// `max_t J(t)e^{2βt}/J(0)` at the certified β (∞ if it diverged), and the run.
    pub fn linearised_trial(
        &self,
        case: &Case,
        s: &FuzzSettings,
    ) -> pfc_models::Result<(f64, Trajectory, pfc_models::System)> {
        self.setup(case, s).linearised_trial(&self.kind(case, s), case.seed, self.beta, false)
    }

    /// τ_lo of the random-vs-adversary comparison: Theorem L's own interval, else
    /// [`comparison_tau_lo`] (τ̄ = 150 s).
    pub fn comparison_tau_lo(&self) -> f64 {
        match self.judged {
            Judged::Linearised { tau_lo, .. } => tau_lo,
            _ => comparison_tau_lo(self.delta),
        }
    }

    /// Steps of the horizon that generated delay genomes span: the settings' duration, or for
    /// Theorem L the horizon of its cases.
    fn genome_steps(&self, s: &FuzzSettings) -> u32 {
        let duration = match self.judged {
            Judged::Linearised { tau_lo, .. } => {
                self.setup(&Case { genome: DelayGenome::Constant(vec![]), seed: 0, tau_lo }, s).duration
            }
            _ => s.duration,
        };
        (duration / s.dt) as u32
    }

    /// Simulates a case; returns its measured decay (`rate` is `None` when none could be
    /// fitted) and the run.
    pub fn trial(&self, case: &Case, s: &FuzzSettings, record: bool) -> pfc_models::Result<(DecayTrial, Trajectory)> {
        self.setup(case, s).decay_trial(&self.kind(case, s), case.seed, record)
    }
}

/// Runs a property for `budget` generated cases (for Theorem L, then the greedy adversary's
/// runs, [`linearised_adversary`]); `progress` is called after every simulation.
pub fn run(property: Property, cert: &Certified, s: &FuzzSettings, progress: &mut dyn FnMut(u32)) -> FuzzOutcome {
    let n = cert.formation.n();
    let pairs = n * (n - 1);
    let steps = cert.genome_steps(s);
    let fixed = cert.judged.tau_lo();
    let strategy =
        (delay_genome(pairs, steps), any::<u64>(), 0.0..TAU_LO_MAX).prop_map(move |(genome, seed, tau_lo)| Case {
            genome,
            seed: seed % 1_000_000,
            tau_lo: fixed.unwrap_or(tau_lo),
        });
    let assumption_failed = RefCell::new(0u32);
    let config = Config {
        cases: s.budget,
        failure_persistence: None,
        max_shrink_iters: 4096,
        max_global_rejects: 100_000,
        ..Config::default()
    };
    let mut runner = TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes(s.seed)));
    let state = RefCell::new((0u32, None::<(f64, Case)>));
    let unmeasured = RefCell::new(Vec::new());
    let progress = RefCell::new(progress);
    // The metric, whether the property holds, and whether it could be measured at all.
    let metric = |case: &Case| -> (f64, bool, bool) {
        match (property, cert.judged) {
            (Property::Theorem2, Judged::Linearised { constant, .. }) => match cert.linearised_trial(case, s) {
                // a diverged run has envelope ∞ and fails
                Ok((envelope, _, _)) => (-envelope, !leaves_linearised_bound(envelope, constant), !envelope.is_nan()),
                Err(_) => (f64::NAN, true, false),
            },
            (Property::Theorem2, Judged::Corrected { .. }) => match cert.corrected_trial(case, s) {
                Ok((t, _, _)) => {
                    if !t.assumption_holds() {
                        // neither refutes nor confirms: the neutral envelope 1 (its value at t = 0)
                        *assumption_failed.borrow_mut() += 1;
                        return (-1.0, true, true);
                    }
                    (-t.envelope, !t.refutes(), !t.diverged)
                }
                Err(_) => (f64::NAN, true, false),
            },
            (Property::Theorem2, Judged::Paper) => match cert.trial(case, s, false) {
                Ok((trial, _)) => {
                    let rate = if trial.diverged { f64::NEG_INFINITY } else { trial.rate.unwrap_or(f64::NAN) };
                    (rate, rate >= cert.beta - s.rate_tolerance, !rate.is_nan())
                }
                Err(_) => (f64::NAN, true, false),
            },
            (Property::FrameInvariance, _) => {
                let gap = frame_gap(cert, case, s);
                (-gap, gap < 1e-8, !gap.is_nan())
            }
        }
    };
    let result = runner.run(&strategy, |case| {
        let (m, holds, measured) = metric(&case);
        let ok = holds || !measured;
        if !measured {
            unmeasured.borrow_mut().push(format!("τ_lo = {} s, seed {}: no finite metric", case.tau_lo, case.seed));
        }
        let mut st = state.borrow_mut();
        st.0 += 1;
        if st.1.as_ref().is_none_or(|(w, _)| m < *w) {
            st.1 = Some((m, case.clone()));
        }
        (progress.borrow_mut())(st.0);
        if ok {
            Ok(())
        } else {
            Err(TestCaseError::fail(match (property, cert.judged) {
                (Property::Theorem2, Judged::Linearised { constant, .. }) if m == f64::NEG_INFINITY => {
                    format!("the run diverged (Theorem L's bound is c² = {constant:.4e})")
                }
                (Property::Theorem2, Judged::Linearised { constant, .. }) => format!(
                    "max J e^(2βt)/J(0) = {:.4e} above c²·(1 + {LINEARISED_SLACK}) = {:.4e}",
                    -m,
                    constant * (1.0 + LINEARISED_SLACK)
                ),
                _ => format!("metric {m}"),
            }))
        }
    });
    let (simulations, worst) = state.into_inner();
    let (worst_metric, worst_case) = worst.expect("at least one case ran");
    let corrected = property == Property::Theorem2 && matches!(cert.judged, Judged::Corrected { .. });
    let linearised = property == Property::Theorem2 && matches!(cert.judged, Judged::Linearised { .. });
    let sign = if property == Property::FrameInvariance || corrected || linearised { -1.0 } else { 1.0 };
    let result = match result {
        Ok(()) => FuzzResult::Passed,
        Err(TestError::Fail(why, case)) => {
            let metric = sign * metric(&case).0;
            FuzzResult::Failed { case, metric, why: why.to_string() }
        }
        Err(TestError::Abort(why)) => FuzzResult::Aborted { why: why.to_string() },
    };
    let mut unmeasured = unmeasured.into_inner();
    let adversary = if linearised {
        let progress = progress.into_inner();
        let runs = linearised_adversary(cert, s, &mut |k| progress(simulations + k));
        unmeasured.extend(runs.iter().filter_map(|r| {
            r.error.as_ref().map(|e| format!("greedy adversary every {} steps, seed {}: {e}", r.every, r.seed))
        }));
        runs
    } else {
        Vec::new()
    };
    FuzzOutcome {
        property,
        trials: s.budget,
        simulations,
        worst_metric: sign * worst_metric,
        worst_case,
        result,
        unmeasured,
        assumption_failed: corrected.then(|| assumption_failed.into_inner()),
        adversary,
    }
}

/// The case of the greedy adversary's run `seed` on the certificate's interval (its genome unused).
fn adversary_case(cert: &Certified, seed: u64) -> Case {
    Case { genome: DelayGenome::Constant(vec![]), seed, tau_lo: cert.judged.tau_lo().unwrap_or(0.0) }
}

/// Theorem L's adversary: the greedy bang-bang schedule deciding every 1, 10, 100 and 1000 steps
/// ([`ADVERSARY_PERIODS`], seeds `seed`, `seed + 1`, …), on the certified interval (widened as the
/// fuzz cases), from near the formation, for the slow mode's horizon, each run judged by
/// [`leaves_linearised_bound`]. Empty unless `cert` is Theorem L's.
pub fn linearised_adversary(cert: &Certified, s: &FuzzSettings, progress: &mut dyn FnMut(u32)) -> Vec<AdversaryRun> {
    let Judged::Linearised { constant, .. } = cert.judged else { return Vec::new() };
    let mut out = Vec::new();
    for (k, every) in ADVERSARY_PERIODS.into_iter().enumerate() {
        let seed = s.seed.wrapping_add(k as u64);
        let case = adversary_case(cert, seed);
        let run = cert.setup(&case, s).linearised_trial(&DelayKind::Adversary { every }, seed, cert.beta, false);
        out.push(match run {
            Ok((envelope, _, _)) => {
                AdversaryRun { every, seed, envelope, leaves: leaves_linearised_bound(envelope, constant), error: None }
            }
            Err(e) => AdversaryRun { every, seed, envelope: f64::NAN, leaves: false, error: Some(e.to_string()) },
        });
        progress(k as u32 + 1);
    }
    out
}

/// Files that replay a run of Theorem L's adversary: a scenario TOML and its delay CSV (named
/// `<name>.delays.csv`); none when the replay run fails.
pub fn adversary_replay_files(
    cert: &Certified,
    r: &AdversaryRun,
    s: &FuzzSettings,
    name: &str,
) -> Vec<(String, String)> {
    let case = adversary_case(cert, r.seed);
    let setup = cert.setup(&case, s);
    let csv_name = format!("{name}.delays.csv");
    match setup.run(&DelayKind::Adversary { every: r.every }, r.seed, true) {
        Ok((tr, system)) => {
            let (file, csv) = setup.scenario(name, r.seed, &tr, &system, &csv_name);
            vec![(format!("{name}.toml"), file.to_toml()), (csv_name, csv)]
        }
        Err(_) => Vec::new(),
    }
}

/// Largest global position gap between the run in seeded local frames and in one shared
/// frame; NaN when a run fails.
fn frame_gap(cert: &Certified, case: &Case, s: &FuzzSettings) -> f64 {
    let setup = cert.setup(case, s);
    let kind = cert.kind(case, s);
    let Ok((turned, mut system)) = setup.run(&kind, case.seed, false) else { return f64::NAN };
    system.frames = pfc_models::Frames::identity(setup.formation.n());
    let Ok(shared) = pfc_models::simulate_pattern(&system, &pattern_of(&kind), setup.bounds, Default::default()) else {
        return f64::NAN;
    };
    if turned.steps() != shared.steps() {
        // One run stopped early (diverged) and the other did not: the frames changed the run.
        return f64::INFINITY;
    }
    let scale = 1.0 + (0..setup.formation.n()).map(|i| shared.q(0, i).norm()).fold(0.0, f64::max);
    // A NaN gap propagates (f64::max would drop it and report a clean run).
    (0..=turned.steps())
        .step_by(7)
        .flat_map(|k| (0..setup.formation.n()).map(move |i| (k, i)))
        .map(|(k, i)| (turned.q(k, i) - shared.q(k, i)).norm() / scale)
        .fold(0.0, |m: f64, g: f64| if m.is_nan() || g.is_nan() { f64::NAN } else { m.max(g) })
}

fn pattern_of(kind: &DelayKind) -> DelayPattern {
    match kind {
        DelayKind::Pattern(p) => p.clone(),
        DelayKind::Adversary { .. } => unreachable!("generated cases are patterns"),
    }
}

/// Files that replay a case: a scenario TOML and its delay CSV (named `<name>.delays.csv`);
/// none when the replay run fails.
pub fn replay_files(cert: &Certified, case: &Case, s: &FuzzSettings, name: &str) -> Vec<(String, String)> {
    let setup = cert.setup(case, s);
    let csv_name = format!("{name}.delays.csv");
    match setup.run(&cert.kind(case, s), case.seed, true) {
        Ok((tr, system)) => {
            let (file, csv) = setup.scenario(name, case.seed, &tr, &system, &csv_name);
            vec![(format!("{name}.toml"), file.to_toml()), (csv_name, csv)]
        }
        Err(_) => Vec::new(),
    }
}

/// What a search at a fixed budget found: the worst decay rate, the run that gave it, and every
/// run that gave no rate.
#[derive(Debug, Clone)]
pub struct SearchOutcome<W> {
    /// The smallest decay rate of ‖ē‖ met (1/s) (∞ if no run gave a rate).
    pub worst_rate: f64,
    /// What reproduces the worst run (`None` if no run gave a rate).
    pub worst: Option<W>,
    /// The simulations made.
    pub runs: u32,
    /// Runs with no usable rate (simulation error, or no finite fitted rate), described.
    pub failed: Vec<String>,
}

impl<W> SearchOutcome<W> {
    fn new() -> Self {
        Self { worst_rate: f64::INFINITY, worst: None, runs: 0, failed: Vec::new() }
    }

    /// Counts one run: its rate (−∞ if it diverged) becomes the worst if it is; a run with no
    /// finite rate, or that failed, is kept under `label`.
    fn record(&mut self, run: pfc_models::Result<(DecayTrial, Trajectory)>, what: W, label: String) {
        self.runs += 1;
        let rate = match run {
            Ok((trial, _)) if trial.diverged => Ok(f64::NEG_INFINITY),
            Ok((trial, _)) => trial.rate.filter(|r| r.is_finite()).ok_or("no finite decay rate".to_string()),
            Err(e) => Err(format!("simulation error: {e}")),
        };
        match rate {
            Ok(rate) if rate < self.worst_rate || self.worst.is_none() => {
                self.worst_rate = rate;
                self.worst = Some(what);
            }
            Ok(_) => {}
            Err(why) => self.failed.push(format!("{label}: {why}")),
        }
    }
}

/// Adversarial search at a budget of simulations: the greedy bang-bang adversary of
/// [`crate::adversary`] at several decision periods and initial conditions.
pub fn adversarial(cert: &Certified, s: &FuzzSettings, progress: &mut dyn FnMut(u32)) -> (f64, DelayKind, u64) {
    let o = adversarial_search(cert, s, progress);
    let (kind, seed) = o.worst.unwrap_or((DelayKind::Adversary { every: 1 }, 0));
    (o.worst_rate, kind, seed)
}

/// [`adversarial`], with the runs that failed (a diverged run counts, with rate −∞).
pub fn adversarial_search(
    cert: &Certified,
    s: &FuzzSettings,
    progress: &mut dyn FnMut(u32),
) -> SearchOutcome<(DelayKind, u64)> {
    let mut used = 0u32;
    let mut out = SearchOutcome::new();
    let periods = [1usize, 10, 100, 1000];
    while used < s.budget {
        let every = periods[used as usize % periods.len()];
        let case = Case {
            genome: DelayGenome::Constant(vec![]),
            seed: s.seed.wrapping_add(used as u64),
            tau_lo: cert.comparison_tau_lo(),
        };
        let setup = cert.setup(&case, s);
        let kind = DelayKind::Adversary { every };
        let label = format!("adversary every {every} steps, seed {}", case.seed);
        out.record(setup.decay_trial(&kind, case.seed, false), (kind, case.seed), label);
        used += 1;
        progress(used);
    }
    out
}

/// Random sampling at the same budget and on the same interval as [`adversarial`]: the
/// generated genomes, with `τ_lo` fixed so that the comparison is like for like.
pub fn random_worst(cert: &Certified, s: &FuzzSettings, progress: &mut dyn FnMut(u32)) -> f64 {
    random_search(cert, s, progress).worst_rate
}

/// [`random_worst`], with the worst case and the runs that failed (a diverged run counts, with rate −∞).
pub fn random_search(cert: &Certified, s: &FuzzSettings, progress: &mut dyn FnMut(u32)) -> SearchOutcome<Case> {
    let n = cert.formation.n();
    let mut runner =
        TestRunner::new_with_rng(Config::default(), TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes(s.seed)));
    let strategy = delay_genome(n * (n - 1), (s.duration / s.dt) as u32);
    let mut out = SearchOutcome::new();
    for k in 0..s.budget {
        let genome = strategy.new_tree(&mut runner).expect("strategy has no filters").current();
        let case = Case { genome, seed: s.seed.wrapping_add(k as u64), tau_lo: cert.comparison_tau_lo() };
        let label = format!("random case {k}, seed {}", case.seed);
        out.record(cert.trial(&case, s, false), case, label);
        progress(k + 1);
    }
    out
}
