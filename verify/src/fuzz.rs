//! Property-based fuzzing of delay patterns: proptest strategies for delays,
//! formations, frames and initial conditions; properties tied to the paper's claims; a runner
//! with a seed and a budget whose failures shrink to minimal patterns and are written as
//! scenario files that `pfc simulate --scenario` replays bit for bit; and an adversarial
//! search to compare with random sampling at equal simulation budget.

use crate::decay::{measure, DecayTrial, DelayKind, TrialSetup};
use crate::verdict::{Counterexample, Tally, Verdict};
use pfc_models::error::num;
use pfc_models::{
    simulate, DelayBounds, DelayPattern, Formation, PatternSchedule, ReplayTable, SimOptions, Trajectory, Vec2,
};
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
#[derive(Debug, Clone, Serialize)]
pub struct Case {
    /// The delay pattern, as generated and shrunk.
    pub genome: DelayGenome,
    /// The seed of the frames and initial positions.
    pub seed: u64,
    /// `τ_lo` of the interval; δ is fixed by the certificate.
    pub tau_lo: f64,
}

/// A certified point `(K, β, δ)` for a formation (from Theorem 2's LMI), which the
/// `theorem2` property tests in simulation.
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
    /// `Some(τ_lo)`: the certificate is Theorem 2′'s, on `[τ_lo, τ_lo + δ]`. Every case then uses
    /// that interval, starts near the formation, and is judged by Theorem 2′'s conclusion
    /// `J(t) ≤ e^{−2βt}J(0)` where Assumption 1′ held along the run (runs where it failed can
    /// neither refute nor confirm, and are counted). `None`: the paper's Theorem 2 (δ only), with
    /// τ_lo drawn from [0, 200) s and the decay rate judged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tau_lo: Option<f64>,
}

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

/// The worst trial of a run, and the shrunk counterexample if a trial failed.
#[derive(Debug, Clone, Serialize)]
pub struct FuzzOutcome {
    /// The property tested.
    pub property: Property,
    /// The cases requested (the budget).
    pub trials: u32,
    /// The simulations made, shrinking included.
    pub simulations: u32,
    /// The smallest decay rate (theorem2) or the largest gap (invariance) met.
    pub worst_metric: f64,
    /// The case that gave [`FuzzOutcome::worst_metric`].
    pub worst_case: Case,
    /// Whether a case failed the property (an abort is not a failure: see [`FuzzOutcome::aborted`]).
    pub failed: bool,
    /// The minimal failing case after shrinking, with its metric.
    pub counterexample: Option<(Case, f64)>,
    /// The runner's outcome in words: cases passed, the failure, or why it aborted.
    pub message: String,
    /// Cases whose metric could not be measured (no finite decay rate, or a NaN gap): passed to
    /// the runner so that the search goes on, but counted here so that they cannot vanish.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub unmeasured: Vec<String>,
    /// Why the runner aborted before its budget, if it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aborted: Option<String>,
    /// Theorem 2′ cases where Assumption 1′ failed along the run (they neither refute nor confirm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub assumption_failed: Option<u32>,
}

fn seed_bytes(seed: u64) -> [u8; 32] {
    let mut b = [0u8; 32];
    for (k, chunk) in b.chunks_mut(8).enumerate() {
        chunk.copy_from_slice(&seed.wrapping_add(0x9E37_79B9_7F4A_7C15u64.wrapping_mul(k as u64 + 1)).to_le_bytes());
    }
    b
}

/// The largest lower delay bound a generated case draws (`τ_lo ∈ [0, 200)` s).
const TAU_LO_MAX: f64 = 200.0;
/// Runs longer than this many steps are refused rather than attempted.
const MAX_STEPS: f64 = 5e6;
/// A case's simulated time: the settings' duration, or three times its largest delay, rounded
/// up to a whole number of steps (so that its replay scenario passes the step-grid rule).
fn run_duration(s: &FuzzSettings, tau_hi: f64) -> f64 {
    pfc_models::sim::round_up_to_step_grid(s.duration.max(3.0 * tau_hi), s.dt)
}

/// τ_lo of the random-vs-adversary comparison: `τ̄ − δ/2` at Example 1's τ̄ = 150 s, or 0 when δ/2 > 150 s.
fn comparison_tau_lo(delta: f64) -> f64 {
    (150.0 - 0.5 * delta).max(0.0)
}

/// The simulation methods below assume [`Certified::validate`] passed: their `expect`s state
/// what it guarantees.
impl Certified {
    /// Every number a fuzz run needs, checked before any simulation: the errors say what to fix.
    pub fn validate(&self, s: &FuzzSettings) -> Result<(), String> {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !(self.beta.is_finite() && self.beta >= 0.0) {
            return Err(format!("β must be a finite number ≥ 0, got {}", num(self.beta)));
        }
        if !positive(self.gain) {
            return Err(format!("the gain K must be a finite number > 0, got {}", num(self.gain)));
        }
        if !(self.delta.is_finite() && self.delta >= 0.0) {
            return Err(format!("δ must be a finite number ≥ 0, got {}", num(self.delta)));
        }
        if !(self.widen.is_finite() && self.widen >= 1.0) {
            return Err(format!("--widen must be a finite number ≥ 1, got {}", num(self.widen)));
        }
        if !(0.0..=1.0).contains(&self.gamma) {
            return Err(format!("γ must lie in [0, 1], got {}", num(self.gamma)));
        }
        if s.budget == 0 || !positive(s.dt) || !positive(s.duration) {
            return Err(format!(
                "need a budget ≥ 1 and dt, duration > 0, got {}, {}, {}",
                s.budget,
                num(s.dt),
                num(s.duration)
            ));
        }
        let longest = run_duration(s, TAU_LO_MAX + self.widen * self.delta);
        if longest / s.dt > MAX_STEPS {
            return Err(format!(
                "a run of {longest:.3e} s at dt = {} s takes more than {MAX_STEPS:.0} steps: raise dt or lower δ / --widen",
                num(s.dt)
            ));
        }
        if s.duration / s.dt < 8.0 {
            return Err(format!("dt = {} s leaves fewer than 8 steps in {} s: lower dt", num(s.dt), num(s.duration)));
        }
        Ok(())
    }

    /// The simulated interval of a case: `[τ_lo, τ_lo + widen·δ]`.
    pub fn bounds(&self, case: &Case) -> DelayBounds {
        DelayBounds::with_width(case.tau_lo, self.widen * self.delta).expect("generated bounds are valid")
    }

    /// The trial setup of `case`: the certified formation and gain, the case's interval
    /// ([`Certified::bounds`]), the settings' step and a horizon of at least 3 τ_hi.
    pub fn setup(&self, case: &Case, s: &FuzzSettings) -> TrialSetup {
        let bounds = self.bounds(case);
        TrialSetup {
            formation: self.formation.clone(),
            gain: self.gain,
            gamma: self.gamma,
            bounds,
            duration: run_duration(s, bounds.hi()),
            dt: s.dt,
        }
    }

    /// Simulates a case; returns its decay rate of ‖ē‖ (−∞ if it diverged, and also −∞ if no
    /// rate could be fitted: use [`Certified::trial`] to tell the two apart) and the run.
    pub fn rate(&self, case: &Case, s: &FuzzSettings, record: bool) -> (f64, Trajectory) {
        let (trial, tr) = self.trial(case, s, record);
        (trial.rate.unwrap_or(f64::NEG_INFINITY), tr)
    }

    /// Simulates a Theorem-2′ case (near-formation start, recorded delays): its envelope,
    /// Assumption 1′ and the run, as the Theorem 2′ checker measures them.
    pub fn corrected_trial(
        &self,
        case: &Case,
        s: &FuzzSettings,
    ) -> pfc_models::Result<(crate::theorem2_corrected::Trial, Trajectory, pfc_models::System)> {
        let bounds = self.bounds(case);
        let kind = DelayKind::Pattern(case.genome.pattern(bounds, s.dt));
        let t2c = crate::theorem2_corrected::Case {
            name: "fuzz",
            formation: self.formation.clone(),
            gain: self.gain,
            dt: s.dt,
        };
        let start = crate::theorem2_corrected::Start::NearFormation;
        crate::theorem2_corrected::run_trial_with_gamma(&t2c, bounds, &kind, start, case.seed, self.gamma)
    }

    /// Simulates a case; returns its measured trial (`rate` is `None` when none could be fitted) and the run.
    pub fn trial(&self, case: &Case, s: &FuzzSettings, record: bool) -> (DecayTrial, Trajectory) {
        let setup = self.setup(case, s);
        let pattern = case.genome.pattern(setup.bounds, s.dt);
        let pairs = setup.formation.n() * (setup.formation.n() - 1);
        let mut schedule = PatternSchedule::new(pattern.clone(), setup.bounds, pairs).expect("genomes stay in bounds");
        let tr = simulate(&setup.system(case.seed), &mut schedule, SimOptions { record_delays: record })
            .expect("valid system");
        let trial = measure(&tr, &setup.formation, DelayKind::Pattern(pattern), case.seed, setup.bounds.hi());
        (trial, tr)
    }
}

/// Runs a property for `budget` generated cases; `progress` is called after every simulation.
pub fn run(property: Property, cert: &Certified, s: &FuzzSettings, progress: &mut dyn FnMut(u32)) -> FuzzOutcome {
    let n = cert.formation.n();
    let pairs = n * (n - 1);
    let steps = (s.duration / s.dt) as u32;
    let fixed = cert.tau_lo;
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
        match property {
            Property::Theorem2 if cert.tau_lo.is_some() => match cert.corrected_trial(case, s) {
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
            Property::Theorem2 => {
                let (trial, _) = cert.trial(case, s, false);
                let rate = if trial.diverged { f64::NEG_INFINITY } else { trial.rate.unwrap_or(f64::NAN) };
                (rate, rate >= cert.beta - s.rate_tolerance, !rate.is_nan())
            }
            Property::FrameInvariance => {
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
            Err(TestCaseError::fail(format!("metric {m}")))
        }
    });
    let (simulations, worst) = state.into_inner();
    let (worst_metric, worst_case) = worst.expect("at least one case ran");
    let (failed, counterexample, message, aborted) = match result {
        Ok(()) => (false, None, format!("{} cases passed", s.budget), None),
        Err(TestError::Fail(why, case)) => {
            let m = metric(&case).0;
            (true, Some((case, m)), format!("failed: {why}"), None)
        }
        Err(TestError::Abort(why)) => (false, None, format!("aborted: {why}"), Some(why.to_string())),
    };
    let corrected = property == Property::Theorem2 && cert.tau_lo.is_some();
    let sign = if property == Property::FrameInvariance || corrected { -1.0 } else { 1.0 };
    FuzzOutcome {
        property,
        trials: s.budget,
        simulations,
        worst_metric: sign * worst_metric,
        worst_case,
        failed,
        counterexample: counterexample.map(|(c, m)| (c, sign * m)),
        message,
        unmeasured: unmeasured.into_inner(),
        aborted,
        assumption_failed: corrected.then(|| assumption_failed.into_inner()),
    }
}

/// Largest global position gap between the run in seeded local frames and in one shared frame.
fn frame_gap(cert: &Certified, case: &Case, s: &FuzzSettings) -> f64 {
    let setup = cert.setup(case, s);
    let pattern = case.genome.pattern(setup.bounds, s.dt);
    let pairs = setup.formation.n() * (setup.formation.n() - 1);
    let mut sys = setup.system(case.seed);
    let run = |sys: &pfc_models::System| {
        let mut schedule = PatternSchedule::new(pattern.clone(), setup.bounds, pairs).expect("in bounds");
        simulate(sys, &mut schedule, SimOptions::default()).expect("valid system")
    };
    let turned = run(&sys);
    sys.frames = pfc_models::Frames::identity(setup.formation.n());
    let shared = run(&sys);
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

/// Files that replay a case: a scenario TOML and its delay CSV (named `<name>.delays.csv`).
pub fn replay_files(cert: &Certified, case: &Case, s: &FuzzSettings, name: &str) -> Vec<(String, String)> {
    let setup = cert.setup(case, s);
    let csv_name = format!("{name}.delays.csv");
    if cert.tau_lo.is_some() {
        // Theorem 2′ cases start near the formation: the scenario carries the start points.
        if let Ok((_, tr, system)) = cert.corrected_trial(case, s) {
            let (mut file, csv) = setup.scenario(name, case.seed, &tr, &csv_name);
            file.initial = pfc_models::scenario::InitialSpec::Points {
                points: system.initial.iter().map(|p| [p.x, p.y]).collect(),
            };
            return vec![(format!("{name}.toml"), file.to_toml()), (csv_name, csv)];
        }
    }
    let (_, tr) = cert.rate(case, s, true);
    let (file, csv) = setup.scenario(name, case.seed, &tr, &csv_name);
    vec![(format!("{name}.toml"), file.to_toml()), (csv_name, csv)]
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
    let mut out = SearchOutcome { worst_rate: f64::INFINITY, worst: None, runs: 0, failed: Vec::new() };
    let periods = [1usize, 10, 100, 1000];
    while used < s.budget {
        let every = periods[used as usize % periods.len()];
        let case = Case {
            genome: DelayGenome::Constant(vec![]),
            seed: s.seed.wrapping_add(used as u64),
            tau_lo: comparison_tau_lo(cert.delta),
        };
        let setup = cert.setup(&case, s);
        let kind = DelayKind::Adversary { every };
        let rate = match setup.run(&kind, case.seed, false) {
            Ok((trial, _)) if trial.diverged => Ok(f64::NEG_INFINITY),
            Ok((trial, _)) => trial.rate.filter(|r| r.is_finite()).ok_or("no finite decay rate".to_string()),
            Err(e) => Err(format!("simulation error: {e}")),
        };
        match rate {
            Ok(rate) if rate < out.worst_rate || out.worst.is_none() => {
                out.worst_rate = rate;
                out.worst = Some((kind, case.seed));
            }
            Ok(_) => {}
            Err(why) => out.failed.push(format!("adversary every {every} steps, seed {}: {why}", case.seed)),
        }
        used += 1;
        out.runs = used;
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
    let mut out = SearchOutcome { worst_rate: f64::INFINITY, worst: None, runs: 0, failed: Vec::new() };
    for k in 0..s.budget {
        let genome = strategy.new_tree(&mut runner).expect("strategy has no filters").current();
        let case = Case { genome, seed: s.seed.wrapping_add(k as u64), tau_lo: comparison_tau_lo(cert.delta) };
        let (trial, _) = cert.trial(&case, s, false);
        let rate = if trial.diverged { Some(f64::NEG_INFINITY) } else { trial.rate.filter(|r| r.is_finite()) };
        match rate {
            Some(rate) if rate < out.worst_rate || out.worst.is_none() => {
                out.worst_rate = rate;
                out.worst = Some(case);
            }
            Some(_) => {}
            None => out.failed.push(format!("random case {k}, seed {}: no finite decay rate", case.seed)),
        }
        out.runs = k + 1;
        progress(k + 1);
    }
    out
}

/// Everything the fuzzing verdict rests on.
#[derive(Debug, Clone, Default)]
pub struct FuzzEvidence {
    /// Whether the planted bug (γ = 0) failed the property, as it must if the checker works.
    pub planted_caught: bool,
    /// Why frame invariance did not hold, if it did not (its gap, or that it could not be measured).
    pub invariance_broken: Option<String>,
    /// Counterexamples below β, in order of preference: the shrunk random one, the worst random
    /// case at τ̄ = 150 s, the adversary's worst run.
    pub counterexamples: Vec<Counterexample>,
    /// Simulations that gave no usable metric, and searches that aborted, described.
    pub failed: Vec<String>,
    /// Simulations made by the searches behind the verdict.
    pub runs: u32,
}

/// The section's line on failed runs, `None` when every simulation gave a rate.
pub fn failed_runs_note(e: &FuzzEvidence) -> Option<String> {
    crate::decay::failed_runs_note(&e.failed, e.runs as usize, "")
}

/// The verdict, decided once ([`Tally`]): a replayable counterexample refutes whatever else
/// happened; a checker that misses the planted bug, a simulator that is not frame-invariant, a
/// counterexample that does not replay, a failed run or an empty search leave the claim
/// inconclusive; verified only when all evidence is complete.
pub fn verdict_from(e: &FuzzEvidence) -> Verdict {
    let mut t = Tally::new();
    match e.counterexamples.iter().find(|c| !c.description.is_empty() && c.scenario.is_some()) {
        Some(cx) => t.refute(cx.clone()),
        None => {
            if let Some(cx) = e.counterexamples.first() {
                t.doubt(format!("a case decays slower than β but cannot be replayed: {}", cx.description));
            }
        }
    }
    t.doubt_if(!e.planted_caught, || {
        "the planted bug (γ = 0) was NOT caught: the property checker is broken, so its passes prove nothing".into()
    });
    if let Some(why) = &e.invariance_broken {
        t.doubt(format!("frame invariance failed ({why}): the simulated decay rates are not trustworthy evidence"));
    }
    t.doubt_if(!e.failed.is_empty(), || {
        format!("failed runs: {} of {} ({})", e.failed.len(), e.runs, e.failed.join("; "))
    });
    t.doubt_if(e.runs == 0, || "no simulation ran".into());
    t.decide()
}

/// `", k runs unmeasured"` (and the abort) for a table cell, or nothing when every run was measured.
fn unmeasured_suffix(o: &FuzzOutcome) -> String {
    let mut out = String::new();
    if !o.unmeasured.is_empty() {
        out += &format!(" ({} of {} runs unmeasured)", o.unmeasured.len(), o.simulations);
    }
    if let Some(why) = &o.aborted {
        out += &format!(" (aborted: {why})");
    }
    out
}

/// A counterexample from a generated case, with the files that replay it.
fn case_counterexample(cert: &Certified, case: &Case, s: &FuzzSettings, description: String) -> Counterexample {
    let files = replay_files(cert, case, s, "fuzz");
    Counterexample {
        description,
        parameters: [("genome".to_string(), format!("{:?}", case.genome)), ("seed".to_string(), case.seed.to_string())]
            .into_iter()
            .collect(),
        scenario: files.iter().find(|f| f.0.ends_with(".toml")).map(|f| f.1.clone()),
        replay: files.into_iter().find(|f| f.0.ends_with(".csv")),
    }
}

/// A counterexample from the adversary's worst run, with the files that replay it (none if the
/// replay run fails: the error is kept as a parameter).
fn adversary_counterexample(
    cert: &Certified,
    s: &FuzzSettings,
    kind: &DelayKind,
    seed: u64,
    rate: f64,
) -> Counterexample {
    let name = "fuzz-adversary";
    let case = Case { genome: DelayGenome::Constant(vec![]), seed, tau_lo: comparison_tau_lo(cert.delta) };
    let setup = cert.setup(&case, s);
    let mut parameters: std::collections::BTreeMap<String, String> =
        [("adversary".to_string(), format!("{kind:?}")), ("seed".to_string(), seed.to_string())].into_iter().collect();
    let replay = match setup.run(kind, seed, true) {
        Ok((_, tr)) => Some(setup.scenario(name, seed, &tr, &format!("{name}.delays.csv"))),
        Err(e) => {
            parameters.insert("replay error".into(), e.to_string());
            None
        }
    };
    Counterexample {
        description: format!(
            "greedy adversary ({kind:?}, seed {seed}), τ_lo = {} s, interval width δ = {} s: decay rate {} 1/s < β",
            crate::verdict::sig(case.tau_lo, 4),
            crate::verdict::sig(cert.delta, 4),
            crate::verdict::sig(rate, 4)
        ),
        parameters,
        scenario: replay.as_ref().map(|(file, _)| file.to_toml()),
        replay: replay.map(|(_, csv)| (format!("{name}.delays.csv"), csv)),
    }
}

/// Every search of the fuzzing section, at one certified interval.
struct FuzzRun {
    cert: Certified,
    settings: FuzzSettings,
    /// The proptest runner with shrinking, τ_lo ∈ [0, 200) s.
    random: FuzzOutcome,
    /// Random cases at τ̄ = 150 s.
    fixed: SearchOutcome<Case>,
    /// The greedy adversary at τ̄ = 150 s, at the same budget.
    adversary: SearchOutcome<(DelayKind, u64)>,
    /// Frame invariance.
    invariance: FuzzOutcome,
    /// The planted bug (γ = 0), which the property must catch.
    planted: FuzzOutcome,
}

impl FuzzRun {
    /// Runs every search at the certified δ of N = 4, K = 5e-3, β = 0.01.
    fn new(cert: Certified, profile: crate::Profile) -> Self {
        let settings = FuzzSettings {
            budget: profile.pick(24, 300),
            seed: 1,
            duration: 300.0,
            dt: 0.02,
            rate_tolerance: 0.02 * cert.beta,
        };
        let random = run(Property::Theorem2, &cert, &settings, &mut |_| {});
        let fixed = random_search(&cert, &settings, &mut |_| {});
        let adversary = adversarial_search(&cert, &settings, &mut |_| {});
        let invariance_settings = FuzzSettings { budget: profile.pick(8, 60), ..settings.clone() };
        let invariance = run(Property::FrameInvariance, &cert, &invariance_settings, &mut |_| {});
        let planted_cert = Certified { gamma: 0.0, ..cert.clone() };
        let planted_settings = FuzzSettings { budget: profile.pick(16, 64), ..settings.clone() };
        let planted = run(Property::Theorem2, &planted_cert, &planted_settings, &mut |_| {});
        FuzzRun { cert, settings, random, fixed, adversary, invariance, planted }
    }

    /// Whether a decay rate is below β by more than the property's 2 % tolerance.
    fn below_beta(&self, rate: f64) -> bool {
        rate < self.cert.beta * 0.98
    }

    /// The adversary's worst schedule (a placeholder when it ran nothing).
    fn adversary_worst(&self) -> (DelayKind, u64) {
        self.adversary.worst.clone().unwrap_or((DelayKind::Adversary { every: 1 }, 0))
    }

    /// The table of the three searches for Theorem 2's property.
    fn search_table(&self) -> crate::verdict::Table {
        use crate::verdict::sig;
        let (beta, budget) = (self.cert.beta, self.settings.budget);
        let (adv_kind, adv_seed) = self.adversary_worst();
        let below = |rate: f64| self.below_beta(rate).to_string();
        crate::verdict::Table {
            caption: format!(
                "N = 4 circle, K = {}, β = {beta}, certified δ = {} s; budget {budget} cases per method (the first row \
                 stops at its first failure, then shrinks)",
                self.cert.gain,
                sig(self.cert.delta, 4)
            ),
            header: vec![
                "search".into(),
                "interval".into(),
                "simulations".into(),
                "worst decay rate of ‖ē‖ [1/s]".into(),
                "cases below β".into(),
            ],
            rows: vec![
                vec![
                    "proptest random + shrinking".into(),
                    "τ_lo ∈ [0, 200) s, width δ".into(),
                    self.random.simulations.to_string(),
                    sig(self.random.worst_metric, 4),
                    format!("{}{}", if self.random.failed { "yes" } else { "none" }, unmeasured_suffix(&self.random)),
                ],
                vec![
                    "proptest random".into(),
                    "τ̄ = 150 s".into(),
                    budget.to_string(),
                    sig(self.fixed.worst_rate, 4),
                    below(self.fixed.worst_rate),
                ],
                vec![
                    format!("greedy adversary ({adv_kind:?}, seed {adv_seed})"),
                    "τ̄ = 150 s".into(),
                    budget.to_string(),
                    sig(self.adversary.worst_rate, 4),
                    below(self.adversary.worst_rate),
                ],
            ],
        }
    }

    /// The table of frame invariance and the planted bug.
    fn properties_table(&self) -> crate::verdict::Table {
        use crate::verdict::sig;
        let (invariance, planted) = (&self.invariance, &self.planted);
        crate::verdict::Table {
            caption: "Other properties and the planted bug".into(),
            header: vec!["property".into(), "simulations".into(), "outcome".into()],
            rows: vec![
                vec![
                    "frame invariance (global trajectories unchanged by local frames)".into(),
                    invariance.simulations.to_string(),
                    format!(
                        "{} (largest relative gap {}){}",
                        if invariance.failed { "FAILED" } else { "holds" },
                        sig(invariance.worst_metric, 2),
                        unmeasured_suffix(invariance)
                    ),
                ],
                vec![
                    "planted bug: γ forced to 0, Theorem 2 property".into(),
                    planted.simulations.to_string(),
                    match &planted.counterexample {
                        Some((case, m)) => {
                            format!("caught; shrunk to {} switching segments, rate {}", case.genome.size(), sig(*m, 3))
                        }
                        None => "NOT caught".into(),
                    } + &unmeasured_suffix(planted),
                ],
            ],
        }
    }

    /// Why frame invariance is not established, if it is not: its gap, or that runs went
    /// unmeasured.
    fn invariance_broken(&self) -> Option<String> {
        let inv = &self.invariance;
        if inv.failed {
            Some(format!("largest relative gap {}", crate::verdict::sig(inv.worst_metric, 2)))
        } else if !inv.unmeasured.is_empty() || inv.aborted.is_some() {
            Some(format!(
                "{} of {} runs unmeasured{}",
                inv.unmeasured.len(),
                inv.simulations,
                inv.aborted.as_ref().map_or(String::new(), |a| format!(", aborted: {a}"))
            ))
        } else {
            None
        }
    }

    /// Everything the verdict rests on. Counterexamples are built (one replay simulation
    /// each) only until one is found: the shrunk random case, the worst random case at
    /// τ̄ = 150 s, the adversary's worst run.
    fn evidence(&self) -> FuzzEvidence {
        use crate::verdict::sig;
        let delta = self.cert.delta;
        let (random, fixed, adversary) = (&self.random, &self.fixed, &self.adversary);
        let mut evidence = FuzzEvidence {
            planted_caught: self.planted.counterexample.is_some(),
            invariance_broken: self.invariance_broken(),
            counterexamples: Vec::new(),
            failed: [&random.unmeasured, &fixed.failed, &adversary.failed].into_iter().flatten().cloned().collect(),
            runs: random.simulations + fixed.runs + adversary.runs,
        };
        if let Some(why) = &random.aborted {
            evidence.failed.push(format!("the random search aborted: {why}"));
        }
        if let Some((case, m)) = &random.counterexample {
            let description = format!(
                "shrunk to {} switching segments (τ_lo = {} s, interval width δ = {} s): decay rate {} 1/s < β",
                case.genome.size(),
                sig(case.tau_lo, 4),
                sig(delta, 4),
                sig(*m, 4)
            );
            evidence.counterexamples.push(case_counterexample(&self.cert, case, &self.settings, description));
        }
        if let (true, Some(case)) =
            (evidence.counterexamples.is_empty() && self.below_beta(fixed.worst_rate), &fixed.worst)
        {
            let description = format!(
                "worst random case at τ̄ = 150 s (τ_lo = {} s, interval width δ = {} s, seed {}): decay rate {} 1/s < β",
                sig(case.tau_lo, 4),
                sig(delta, 4),
                case.seed,
                sig(fixed.worst_rate, 4)
            );
            evidence.counterexamples.push(case_counterexample(&self.cert, case, &self.settings, description));
        }
        if let (true, Some((kind, seed))) =
            (evidence.counterexamples.is_empty() && self.below_beta(adversary.worst_rate), &adversary.worst)
        {
            evidence.counterexamples.push(adversary_counterexample(
                &self.cert,
                &self.settings,
                kind,
                *seed,
                adversary.worst_rate,
            ));
        }
        evidence
    }

    /// The worst rate of the two random searches.
    fn random_worst(&self) -> f64 {
        self.random.worst_metric.min(self.fixed.worst_rate)
    }
}

/// The certified δ of the fuzzed case (N = 4, K = 5e-3, β = 0.01), or why there is none.
fn fuzzed_interval() -> Result<Certified, String> {
    let formation = Formation::circle(4, 6.0).expect("valid");
    let (beta, gain) = (0.01, 5e-3);
    let problem = pfc_analysis::DesignProblem::paper(formation.clone(), beta, None).expect("valid");
    let options = pfc_analysis::SearchOptions { settings: pfc_analysis::lmi_settings(), ..Default::default() };
    match pfc_analysis::max_delay(&problem, gain, &options, &mut |_| {}) {
        Ok(d) if d.delta_max > 0.0 => {
            Ok(Certified { formation, gain, beta, delta: d.delta_max, gamma: 1.0, widen: 1.0, tau_lo: None })
        }
        other => Err(format!("no certified δ to fuzz: {:?}", other.map(|d| d.stop))),
    }
}

/// The report's fuzzing section: Theorem 2's property over generated patterns (random with
/// shrinking, and the adversary at the same budget), frame invariance, and a planted bug that
/// the property must catch.
pub fn check(profile: crate::Profile) -> crate::ClaimReport {
    use crate::verdict::{sig, ClaimReport};
    let mut r = ClaimReport::new(
        "fuzz",
        "Fuzzing: Theorem 2 over generated delay patterns",
        "Theorem 2 promises decay at rate β for every delay pattern in the certified interval, however fast it switches.",
    );
    let cert = match fuzzed_interval() {
        Ok(cert) => cert,
        Err(why) => {
            r.verdict = Verdict::Inconclusive { why };
            r.key_number = "no certified δ".into();
            return r;
        }
    };
    let (beta, delta) = (cert.beta, cert.delta);
    let fuzz = FuzzRun::new(cert, profile);
    r.tables.push(fuzz.search_table());
    r.tables.push(fuzz.properties_table());
    r.numbers.insert("certified delta [s]".into(), delta);
    r.numbers.insert("random worst rate [1/s]".into(), fuzz.random_worst());
    r.numbers.insert("adversarial worst rate [1/s]".into(), fuzz.adversary.worst_rate);
    r.numbers.insert("simulations of the random search incl. shrinking".into(), fuzz.random.simulations as f64);
    let evidence = fuzz.evidence();
    r.notes.extend(failed_runs_note(&evidence));
    r.verdict = verdict_from(&evidence);
    r.key_number = format!(
        "worst rate {} (random) vs {} (adversarial) at equal budget; β = {beta}",
        sig(fuzz.random_worst(), 3),
        sig(fuzz.adversary.worst_rate, 3)
    );
    r.method = "proptest strategies over per-pair piecewise-constant delays (switching down to one step), square waves \
                and constants, seeded frames and initial positions; failures shrink to the smallest pattern that still \
                fails. The adversary is the greedy bang-bang schedule (for each pair, the bound τ_lo or τ_hi that makes \
                V = ‖ē‖² grow fastest), with decisions every 1, 10, 100 and 1000 steps in turn. Counterexamples are written as \
                scenario + delay CSV, replayed bit for bit by `simulate`; the fuzz runs keep no proptest regression \
                file (a run is a function of its seed), and the Theorem 2 counterexample is committed under \
                tests/regressions/ and re-run by `cargo test`."
        .into();
    r.commands.push("cargo run --release -- fuzz --property theorem2 --budget 300 --seed 1 --compare".into());
    r
}
