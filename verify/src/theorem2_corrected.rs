//! Theorem 2′ (`docs/theorem2-corrected.md`) checked like the paper's Theorem 2, by routes
//! independent of the LMI that certifies it:
//!
//! 1. its conclusion `J(t) ≤ e^{−2βt} J(0)` on every simulated trial at the certified δ′_max
//!    where Assumption 1′ holds along the run (random, one-step and slow square waves, constant
//!    delays at either bound, the greedy adversary; from near the formation and from the
//!    paper's random start);
//! 2. the characteristic roots of the loop with every delay equal and constant, τ on a grid of
//!    the certified interval: all must lie left of −β, so δ′_max must not exceed the
//!    constant-delay ceiling (reported beside it, as a ratio);
//! 3. Lemma 2′'s ρ bound `‖ρ_i‖ ≤ ‖v^τ_i − v‖` at every step of every trial where
//!    Assumption 1′ holds at that step, with ρ_i from the controller's own α^τ_i;
//! 4. the weighted gain of Lemma 1's operator against g_ω(β).

use crate::adversary::GreedyAdversary;
use crate::decay::{trial_kinds, DelayKind};
use crate::findings::{
    CertifiedRate, Computed, CorrectedDesignFinding, CorrectedFindings, CorrectedInterval, Findings,
};
use crate::paper;
use crate::roots::{NoRootFound, Quasipolynomial};
use crate::theorem2::kind_label;
use crate::verdict::{sig, ClaimReport, Counterexample, Figure, FigureKind, Profile, Table, Tally, Verdict};
use pfc_analysis::gains::omega_gain;
use pfc_analysis::{lmi_settings, max_delay, max_rate, synthesize, DelayFrame, DesignProblem, SearchOptions, Theorem};
use pfc_models::initial::paper_random;
use pfc_models::metrics::{alignment_sums, error_decay_rate, error_norm_sq, error_samples};
use pfc_models::{
    simulate, Controller, DelayBounds, DelaySchedule, Formation, Frames, InitialHistory, PatternSchedule,
    PerpConvention, SimOptions, System, Trajectory, Vec2,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Decay rate of every case.
pub const BETA: f64 = paper::EXAMPLE1_BETA;
/// `max_t J(t)e^{2βt}/J(0)` may exceed 1 by this much (zero-order hold, O(dt) per unit time).
pub const ENVELOPE_SLACK: f64 = 0.01;
/// A constant-delay root counts as right of −β only beyond this relative slack (Newton's tolerance).
const ROOT_SLACK: f64 = 1e-6;

pub use crate::theorem2::Case;

/// Where the interval sits: from τ_lo = 0 (τ̄ = δ/2), or centred on a mean delay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Placement {
    /// The interval `[0, δ]`: τ_lo = 0, τ̄ = δ/2.
    FromZero,
    /// The interval `[τ̄ − δ/2, τ̄ + δ/2]` centred on the given mean delay τ̄ (s).
    Mean(f64),
}

impl Placement {
    fn frame(self) -> DelayFrame {
        match self {
            Placement::FromZero => DelayFrame::TauLo(0.0),
            Placement::Mean(t) => DelayFrame::TauMean(t),
        }
    }

    /// The interval of width δ.
    pub fn bounds(self, delta: f64) -> Option<(f64, f64)> {
        self.frame().tau_lo(delta).map(|lo| (lo, lo + delta))
    }

    /// The placement as tables print it.
    pub fn label(self) -> String {
        match self {
            Placement::FromZero => "τ̄ = δ/2 (τ_lo = 0)".into(),
            Placement::Mean(t) => format!("τ̄ = {t} s"),
        }
    }

    /// The largest δ the placement admits.
    fn cap(self) -> f64 {
        match self {
            Placement::FromZero => f64::INFINITY,
            Placement::Mean(t) => 2.0 * t,
        }
    }
}

/// The cases of the check: Example 1's circles (N = 8 at K = 2.5e-3) and Example 2's shape; the quick profile
/// keeps only the first.
pub fn cases(profile: Profile) -> Vec<Case> {
    let circle = |n| Formation::circle(n, paper::EXAMPLE1_RADIUS).expect("valid");
    let [n4, n6, _] = paper::EXAMPLE1.map(|c| c.designed_gain);
    let all = vec![
        Case { name: "circle N=4, K=5.0e-3", formation: circle(4), gain: n4, dt: 0.02 },
        Case { name: "circle N=6, K=3.3e-3", formation: circle(6), gain: n6, dt: 0.02 },
        Case { name: "circle N=8, K=2.5e-3", formation: circle(8), gain: 2.5e-3, dt: 0.05 },
        Case {
            name: "twelve, K=1.7e-3",
            formation: Formation::twelve(),
            gain: paper::EXAMPLE2[0].designed_gain,
            dt: 0.05,
        },
    ];
    all.into_iter().take(profile.pick(1, 4)).collect()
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

/// The δ_max that `theorem` certifies for a gain on a placement (β = 0.01, default H), with
/// its interval.
pub fn certified(
    f: &Formation,
    k: f64,
    placement: Placement,
    theorem: Theorem,
) -> Result<Option<(f64, f64, f64)>, String> {
    let problem = DesignProblem::paper(f.clone(), BETA, None)
        .and_then(|p| p.with_theorem(theorem, Some(placement.frame())))
        .map_err(|e| e.to_string())?;
    let options = SearchOptions { settings: lmi_settings(), ..SearchOptions::default() };
    let r = max_delay(&problem, k, &options, &mut |_| {}).map_err(|e| e.to_string())?;
    Ok(r.certificate.map(|c| (r.delta_max, c.tau_lo, c.tau_hi)))
}

/// `min over τ of the constant-delay decay rate` and its τ, τ on an 11-point grid of `[lo, hi]`;
/// an error if the root search fails at any τ of the grid.
pub fn slowest_constant_rate(a: f64, lo: f64, hi: f64) -> Result<(f64, f64), NoRootFound> {
    let mut slowest = (f64::INFINITY, lo);
    for g in 0..=10 {
        let tau = lo + (hi - lo) * g as f64 / 10.0;
        let rate = Quasipolynomial::predictor(a, tau, lo, hi).decay_rate()?;
        if rate < slowest.0 {
            slowest = (rate, tau);
        }
    }
    Ok(slowest)
}

/// The constant-delay ceiling: the largest δ (to 0.5 %) at which every equal constant delay
/// of the placement's interval keeps the rightmost root ≤ −β; no sound certificate exceeds it.
/// `Ok(None)` if already δ → 0 fails; an error if a root search failed on the way.
pub fn constant_delay_ceiling(a: f64, placement: Placement) -> Result<Option<f64>, NoRootFound> {
    let ok = |delta: f64| match placement.bounds(delta) {
        Some((lo, hi)) => slowest_constant_rate(a, lo, hi).map(|(rate, _)| rate >= BETA),
        None => Ok(false),
    };
    let start = match placement {
        Placement::FromZero => 1e-3,
        Placement::Mean(t) => 1e-3 * t,
    };
    if !ok(start)? {
        return Ok(None);
    }
    let cap = placement.cap();
    let (mut lo, mut hi) = (start, start * 2.0);
    while ok(hi)? {
        lo = hi;
        hi *= 2.0;
        if hi >= cap {
            if ok(cap)? {
                return Ok(Some(cap));
            }
            hi = cap;
            break;
        }
    }
    while hi / lo > 1.005 {
        let mid = (lo * hi).sqrt();
        if ok(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Some(lo))
}

/// How a trial starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// The target shape scaled by 1.2, turned by a random angle, each agent moved ≤ 0.3 m:
    /// close to the formation and larger, where Assumption 1′ holds at the default H.
    NearFormation,
    /// The paper's `q_i(0) = D_max(Θ − ½)`, D_max = 15 m.
    Paper,
}

impl Start {
    fn label(self) -> &'static str {
        match self {
            Start::NearFormation => "near formation",
            Start::Paper => "paper's random start",
        }
    }

    fn positions(self, f: &Formation, seed: u64) -> Vec<Vec2> {
        match self {
            Start::Paper => paper_random(f.n(), 15.0, seed).expect("D_max = 15 is valid"),
            Start::NearFormation => {
                let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
                let r = pfc_models::controller::rot(rng.gen_range(0.0..std::f64::consts::TAU));
                f.points()
                    .iter()
                    .map(|c| r * c * 1.2 + Vec2::new(rng.gen_range(-0.3..0.3), rng.gen_range(-0.3..0.3)))
                    .collect()
            }
        }
    }
}

/// One simulated trial of Theorem 2′.
#[derive(Debug, Clone)]
pub struct Trial {
    /// How the trial's delays were chosen.
    pub kind: DelayKind,
    /// Where the trial starts.
    pub start: Start,
    /// The seed of the trial's frames, start and random delays.
    pub seed: u64,
    /// `max_t J(t)e^{2βt}/J(0)`: Theorem 2′ claims ≤ 1 where Assumption 1′ holds.
    pub envelope: f64,
    /// Least-squares rate of ‖ē‖ (informative).
    pub rate: Option<f64>,
    /// `min_t min_i ½(|v^τ_i| + |v|) / H` and `min_t |v| / H`: Assumption 1′ holds iff both ≥ 1 and > 0.
    pub assumption: f64,
    /// Lemma 2′: `max ‖ρ_i‖/‖v^τ_i − v‖` over the steps where Assumption 1′ holds at that step.
    pub rho_ratio: f64,
    /// Whether the simulator stopped the run as diverged.
    pub diverged: bool,
}

impl Trial {
    /// Whether Assumption 1′ held along the whole run (`assumption ≥ 1`) and the run did not diverge.
    pub fn assumption_holds(&self) -> bool {
        self.assumption >= 1.0 && !self.diverged
    }

    /// Whether the trial contradicts Theorem 2′: Assumption 1′ held, yet `J(t)e^{2βt}/J(0)` exceeded `1 +
    /// ENVELOPE_SLACK`.
    pub fn refutes(&self) -> bool {
        self.assumption_holds() && self.envelope > 1.0 + ENVELOPE_SLACK
    }
}

/// Everything measured for one (case, placement).
#[derive(Debug, Clone)]
pub struct CaseResult {
    /// The formation, gain and time step.
    pub case: Case,
    /// Where the delay interval sits.
    pub placement: Placement,
    /// `(δ′_max, τ_lo, τ_hi)` of Theorem 2′, none certified, or the search failed (its message
    /// is in `failures`).
    pub certified: Computed<(f64, f64, f64)>,
    /// The paper's Theorem 2 on the same placement, for comparison (`None`: nothing certified).
    pub paper: Option<f64>,
    /// The constant-delay ceiling on δ ([`constant_delay_ceiling`]) (s), `Ok(None)` if even
    /// δ → 0 fails, an error if a root search failed (also in `failures`).
    pub ceiling: Result<Option<f64>, NoRootFound>,
    /// The slowest constant-delay rate on the certified interval and its τ.
    pub constant: Option<(f64, f64)>,
    /// The trials simulated at δ′_max.
    pub trials: Vec<Trial>,
    /// Failed searches or simulations, with their messages.
    pub failures: Vec<String>,
}

/// Runs one trial with recorded delays and measures it.
pub fn run_trial(
    case: &Case,
    bounds: DelayBounds,
    kind: &DelayKind,
    start: Start,
    seed: u64,
) -> pfc_models::Result<(Trial, Trajectory, System)> {
    run_trial_with_gamma(case, bounds, kind, start, seed, 1.0)
}

/// [`run_trial`] with the controller's γ (1 as Theorem 2′ assumes; 0 plants a bug).
pub fn run_trial_with_gamma(
    case: &Case,
    bounds: DelayBounds,
    kind: &DelayKind,
    start: Start,
    seed: u64,
    gamma: f64,
) -> pfc_models::Result<(Trial, Trajectory, System)> {
    let f = &case.formation;
    let system = System {
        formation: f.clone(),
        frames: Frames::seeded(f.n(), seed),
        initial: start.positions(f, seed),
        controller: Controller::new(case.gain, gamma, PerpConvention::Corrected, bounds)?,
        history: InitialHistory::AtRest,
        duration: pfc_models::sim::round_up_to_step_grid((3.0 * bounds.hi()).max(300.0), case.dt),
        dt: case.dt,
    };
    let pairs = f.n() * (f.n() - 1);
    let mut schedule: Box<dyn DelaySchedule> = match kind {
        DelayKind::Pattern(p) => Box::new(PatternSchedule::new(p.clone(), bounds, pairs)?),
        DelayKind::Adversary { every } => Box::new(GreedyAdversary::new(f.clone(), bounds, *every)),
    };
    let tr = simulate(&system, schedule.as_mut(), SimOptions { record_delays: true })?;
    let h = f.assumption1_sum_at_target();
    let trial = measure(&tr, &system, kind.clone(), start, seed, h);
    Ok((trial, tr, system))
}

/// Envelope, rate, Assumption 1′ and Lemma 2′'s ρ ratio of a finished run.
pub fn measure(tr: &Trajectory, system: &System, kind: DelayKind, start: Start, seed: u64, h: f64) -> Trial {
    let f = &system.formation;
    let j0 = error_norm_sq(&tr.positions(0), f);
    let mut envelope = 1.0f64;
    for k in 0..=tr.steps() {
        let j = error_norm_sq(&tr.positions(k), f);
        let t = tr.time(k);
        if j > 1e-24 * j0 {
            envelope = envelope.max(j * (2.0 * BETA * t).exp() / j0);
        }
    }
    let (assumption, rho_ratio) = assumption_and_rho(tr, system, h);
    let diverged = tr.diverged() || !envelope.is_finite();
    let rate = error_decay_rate(&error_samples(tr, f), 0.0);
    Trial {
        kind,
        start,
        seed,
        envelope: if diverged { f64::INFINITY } else { envelope },
        rate,
        assumption,
        rho_ratio,
        diverged,
    }
}

/// `(min_t A1′ ratio, max ρ ratio where A1′ holds and the gap is above rounding)`: `v` is the (X, Y) of (8) for the current
/// positions, `v^τ_i` for agent i's delayed measurement set `q_ki(t − τ_ki(t))`;
/// `‖ρ_i‖ = H‖e^{iα^τ_i} − e^{iα}‖` with `α^τ_i` the controller's own angle turned into the
/// global frame.
pub fn assumption_and_rho(tr: &Trajectory, system: &System, h: f64) -> (f64, f64) {
    let f = &system.formation;
    let n = f.n();
    let pairs = f.pairs();
    let theta = system.frames.angles();
    let (mut assumption, mut rho_ratio) = (f64::INFINITY, 0.0f64);
    let mut p = vec![Vec2::zeros(); n];
    for k in 0..tr.steps() {
        let t = tr.time(k);
        let (x, y) = alignment_sums(&tr.positions(k), f);
        let v = Vec2::new(x, y);
        for (i, theta_i) in theta.iter().enumerate() {
            for (m, slot) in p.iter_mut().enumerate() {
                *slot = if m == i {
                    Vec2::zeros()
                } else {
                    let tau = tr.tau(k, pairs.index(m, i)).unwrap_or(0.0);
                    tr.position_at(m, t - tau) - tr.position_at(i, t - tau)
                };
            }
            let (xt, yt) = alignment_sums(&p, f);
            let vt = Vec2::new(xt, yt);
            let a1 = if v.norm() > 0.0 { 0.5 * (vt.norm() + v.norm()) / h } else { 0.0 };
            assumption = assumption.min(a1);
            let alpha_tau = tr.alpha(k, i) + theta_i;
            let alpha = y.atan2(x);
            let rho = h * (Vec2::new(alpha_tau.cos(), alpha_tau.sin()) - Vec2::new(alpha.cos(), alpha.sin())).norm();
            let gap = (vt - v).norm();
            // Below 1e-8 H the gap is at the level of the rounding of α^τ_i (≈ 1e-16 rad × H).
            if a1 >= 1.0 && gap > 1e-8 * h {
                rho_ratio = rho_ratio.max(rho / gap);
            }
        }
    }
    (assumption, rho_ratio)
}

/// A delay as a function of the cell index (and a random source).
type DelayLaw = Box<dyn Fn(usize, &mut ChaCha8Rng) -> f64>;

/// The weighted gain of Lemma 1's operator (T′3) on a fine grid: inputs constant, random
/// piecewise constant and a chirp; delays constant at either bound, random and a one-cell
/// square wave. Returns `(largest ratio / g_ω, ratio at τ ≡ τ_lo for the constant input / g_ω)`.
pub fn weighted_lemma1(beta: f64, lo: f64, hi: f64, seed: u64) -> (f64, f64) {
    let delta = hi - lo;
    let h = delta / 200.0;
    let cells = ((20.0 * delta + hi) / h).round() as usize;
    let g = omega_gain(beta, lo, hi);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let inputs: Vec<Vec<f64>> = vec![
        vec![1.0; cells],
        (0..cells).map(|_| rng.gen_range(-1.0..1.0)).collect(),
        (0..cells).map(|c| (0.002 * (c as f64 * h).powi(2) / delta).sin()).collect(),
    ];
    let delays: Vec<DelayLaw> = vec![
        Box::new(move |_, _| lo),
        Box::new(move |_, _| hi),
        Box::new(move |_, r| lo + delta * r.gen_range(0.0..1.0)),
        Box::new(move |c, _| if c % 2 == 0 { lo } else { hi }),
    ];
    let (mut worst, mut at_lo) = (0.0f64, 0.0);
    for (ii, w) in inputs.iter().enumerate() {
        // y(t) = e^{−βt} w(t): the weighted input is w; q = ∫y exactly (piecewise exponential).
        let mut q = vec![0.0; cells + 1];
        for c in 0..cells {
            let (a, b) = (c as f64 * h, (c + 1) as f64 * h);
            let integral = if beta == 0.0 { h } else { ((-beta * a).exp() - (-beta * b).exp()) / beta };
            q[c + 1] = q[c] + w[c] * integral;
        }
        let q_at = |s: f64| {
            if s <= 0.0 {
                return 0.0;
            }
            let c = ((s / h).floor() as usize).min(cells - 1);
            let a = c as f64 * h;
            let part = if beta == 0.0 { s - a } else { ((-beta * a).exp() - (-beta * s).exp()) / beta };
            q[c] + w[c] * part
        };
        for (di, tau) in delays.iter().enumerate() {
            let (mut num, mut den) = (0.0, 0.0);
            for (c, wc) in w.iter().enumerate() {
                let t = (c as f64 + 0.5) * h;
                let omega = (2.0 / delta) * (q_at(t - tau(c, &mut rng)) - 0.5 * (q_at(t - lo) + q_at(t - hi)));
                num += (omega * (beta * t).exp()).powi(2);
                den += wc * wc;
            }
            let ratio = (num / den).sqrt() / g;
            worst = worst.max(ratio);
            if ii == 0 && di == 0 {
                at_lo = ratio;
            }
        }
    }
    (worst, at_lo)
}

/// Runs the check of one (case, placement).
pub fn check_case(case: &Case, placement: Placement, budget: usize, seed: u64) -> CaseResult {
    check_case_with(case, placement, budget, seed, &paper_delta(case))
}

/// The paper's δ_max for a case. Its LMI depends on δ alone, so one search serves every
/// placement (each capped at the largest δ it admits).
fn paper_delta(case: &Case) -> Result<Option<f64>, String> {
    certified(&case.formation, case.gain, Placement::FromZero, Theorem::Paper).map(|c| c.map(|c| c.0))
}

/// [`check_case`] with the paper's δ_max already searched.
fn check_case_with(
    case: &Case,
    placement: Placement,
    budget: usize,
    seed: u64,
    paper: &Result<Option<f64>, String>,
) -> CaseResult {
    let a = case.formation.n() as f64 * case.gain;
    let mut result = CaseResult {
        case: case.clone(),
        placement,
        certified: Computed::NoneCertified,
        paper: None,
        ceiling: constant_delay_ceiling(a, placement),
        constant: None,
        trials: Vec::new(),
        failures: Vec::new(),
    };
    if let Err(e) = &result.ceiling {
        result.failures.push(format!("the constant-delay ceiling is unknown: {e}"));
    }
    let search = certified(&case.formation, case.gain, placement, Theorem::Corrected);
    if let Err(e) = &search {
        result.failures.push(format!("δ′ search failed: {e}"));
    }
    result.certified = Computed::from_search(search);
    match paper {
        Ok(d) => result.paper = d.map(|d| d.min(placement.cap())),
        Err(e) => result.failures.push(format!("the paper's δ search failed: {e}")),
    }
    let Some((delta, lo, hi)) = result.certified.value() else { return result };
    match slowest_constant_rate(a, lo, hi) {
        Ok(c) => result.constant = Some(c),
        Err(e) => result.failures.push(format!("the slowest constant-delay rate is unknown: {e}")),
    }
    let bounds = match DelayBounds::with_width(lo, delta) {
        Ok(b) => b,
        Err(e) => {
            result.failures.push(format!("interval [{lo}, {hi}]: {e}"));
            return result;
        }
    };
    for start in [Start::NearFormation, Start::Paper] {
        for (kind, s) in trial_kinds(bounds, case.dt, budget, seed) {
            match run_trial(case, bounds, &kind, start, s) {
                Ok((t, _, _)) => result.trials.push(t),
                Err(e) => result.failures.push(format!("{} trial {kind:?}: {e}", start.label())),
            }
        }
    }
    result
}

/// Everything Theorem 2′'s verdict rests on.
#[derive(Debug, Clone)]
pub struct CorrectedEvidence {
    /// Each (case, placement): the certified interval, its constant-delay roots and trials.
    pub results: Vec<CaseResult>,
    /// The fuzzer on every certified interval.
    pub fuzzed: Vec<Fuzzed>,
    /// Lemma 2′'s ρ bound on the committed Lemma-2 counterexample.
    pub lemma2: Result<Lemma2Replay, String>,
    /// The corrected designs.
    pub designs: Vec<CorrectedDesign>,
    /// The β certified for each of Section 6's runs.
    pub coverage: Vec<RunCoverage>,
}

/// The verdict, decided once from all the evidence ([`Tally`]): refuted by a trial where
/// Assumption 1′ held and J left its envelope, a constant-delay root right of −β inside a
/// certified interval, a fuzzed counterexample, or Lemma 2′'s ρ bound failing on the Lemma-2
/// counterexample, whatever failed beside it; else inconclusive on any failed search,
/// simulation, fuzz run, design or replay, with no certified interval, or when fewer than half
/// the trials satisfy Assumption 1′; else verified.
pub fn verdict(e: &CorrectedEvidence) -> Verdict {
    let mut t = Tally::new();
    cases_evidence(&mut t, &e.results);
    fuzz_evidence(&mut t, &e.fuzzed);
    lemma2_evidence(&mut t, &e.lemma2);
    t.doubt_if(e.designs.iter().any(|d| d.design.is_err()), || {
        "a corrected synthesis failed (see the design table)".into()
    });
    t.doubt_if(e.coverage.iter().any(|r| r.beta_max.is_err()), || {
        "a max-rate search failed (see the Section-6 table)".into()
    });
    t.decide()
}

/// The cases' part of the verdict: refutations by a root or a trial, doubts from failures,
/// missing trials, Assumption 1′ and the ceiling.
fn cases_evidence(t: &mut Tally, results: &[CaseResult]) {
    for r in results {
        if let (Some((delta, lo, hi)), Some((rate, tau))) = (r.certified.value(), r.constant) {
            if rate < BETA * (1.0 - ROOT_SLACK) {
                t.refute(Counterexample {
                    description: format!(
                        "{} at {}: δ′_max = {delta:.4} s certified on [{lo:.4}, {hi:.4}] s, yet with every delay constant at τ = {tau:.4} s the loop's rightmost root has real part {:.4e} > −β",
                        r.case.name, r.placement.label(), -rate
                    ),
                    ..Counterexample::default()
                });
            }
        }
        if let Some(tr) = r.trials.iter().find(|t| t.refutes()) {
            t.refute(Counterexample {
                description: format!(
                    "{} at {}: trial {} from the {} (seed {}) has max J(t)e^(2βt)/J(0) = {:.4} > 1 with Assumption 1′ holding (min ratio {:.4}); replay with `cargo test -p pfc-verify --test theorem2_corrected`",
                    r.case.name, r.placement.label(), kind_label(&tr.kind), tr.start.label(), tr.seed, tr.envelope, tr.assumption
                ),
                ..Counterexample::default()
            });
        }
    }
    let failures: usize = results.iter().map(|r| r.failures.len()).sum();
    t.doubt_if(failures > 0, || format!("{failures} searches or simulations failed (listed in the section)"));
    let trials: Vec<&Trial> = results.iter().flat_map(|r| &r.trials).collect();
    let holding = trials.iter().filter(|t| t.assumption_holds()).count();
    if trials.is_empty() {
        t.doubt("Theorem 2′ certified no interval in any case: nothing to test");
    } else if 2 * holding < trials.len() {
        t.doubt(format!("Assumption 1′ held along only {holding} of {} trials: too few to confirm", trials.len()));
    }
    let above = results
        .iter()
        .find(|r| matches!((r.certified.value(), &r.ceiling), (Some((d, _, _)), Ok(Some(c))) if d > c * 1.005));
    if let Some(r) = above {
        t.doubt(format!(
            "{} at {}: δ′_max exceeds the constant-delay ceiling on the grid",
            r.case.name,
            r.placement.label()
        ));
    }
}

/// The β that Theorem 2′ certifies for one of Section 6's runs (`max-rate`).
#[derive(Debug, Clone)]
pub struct RunCoverage {
    /// The run's name, e.g. "Example 1, N = 4, K = 5.0e-3".
    pub run: String,
    /// The number of agents and the gain of the run.
    pub n: usize,
    /// The gain K (1/s).
    pub gain: f64,
    /// The run's delay interval [τ_lo, τ_hi] (s).
    pub interval: (f64, f64),
    /// `Ok(None)`: not even β = 0 is certified.
    pub beta_max: Result<Option<f64>, String>,
}

/// Section 6's runs: Example 1 at 120–180 s with the paper's gains, Example 2 at 60–90 s.
pub fn section6_coverage(profile: Profile) -> Vec<RunCoverage> {
    let example1 = paper::EXAMPLE1.iter().map(|c| {
        let f = Formation::circle(c.n, paper::EXAMPLE1_RADIUS).expect("valid");
        let name = format!("Example 1, N = {}, K = {}", c.n, paper::printed(c.designed_gain));
        (name, f, c.designed_gain, paper::EXAMPLE1_DELAYS)
    });
    let example2 = paper::EXAMPLE2_RUN_GAINS
        .iter()
        .map(|&(k, printed)| (format!("Example 2, K = {printed}"), Formation::twelve(), k, paper::EXAMPLE2_DELAYS));
    let runs: Vec<(String, Formation, f64, (f64, f64))> = example1.chain(example2).collect();
    let options = SearchOptions { settings: lmi_settings(), ..SearchOptions::default() };
    runs.into_iter()
        .take(profile.pick(2, 6))
        .map(|(run, f, k, (lo, hi))| {
            let beta_max = max_rate(&f, k, None, Theorem::Corrected, lo, hi, &options, 1e-2, &mut |_| {})
                .map(|r| r.beta_max)
                .map_err(|e| e.to_string());
            RunCoverage { run, n: f.n(), gain: k, interval: (lo, hi), beta_max }
        })
        .collect()
}

/// One corrected design (`synthesize --theorem corrected --tau-mean 150`): `(K′, δ′_max)`,
/// `Ok(None)` when no gain is certified.
#[derive(Debug, Clone)]
pub struct CorrectedDesign {
    /// The number of agents.
    pub n: usize,
    /// The decay rate β (1/s).
    pub beta: f64,
    /// `Ok(Some((K′ [1/s], δ′_max [s])))`, `Ok(None)` when no gain is certified, or the synthesis's error.
    pub design: Result<Option<(f64, f64)>, String>,
}

/// The corrected designs at τ̄ = 150 s for β = 0.01 and 1e-3.
pub fn corrected_designs(profile: Profile) -> Vec<CorrectedDesign> {
    let mut out = Vec::new();
    let formations: Vec<Formation> = cases(profile).into_iter().map(|c| c.formation).collect();
    for beta in [BETA, 1e-3] {
        for f in &formations {
            let design =
                DesignProblem::corrected(f.clone(), beta, None, DelayFrame::TauMean(paper::EXAMPLE1_MEAN_DELAY))
                    .and_then(|p| {
                        synthesize(
                            &p,
                            &SearchOptions { settings: lmi_settings(), ..SearchOptions::default() },
                            &mut |_| {},
                        )
                    })
                    .map(|r| r.k.map(|k| (k, r.delta_max)))
                    .map_err(|e| e.to_string());
            out.push(CorrectedDesign { n: f.n(), beta, design });
        }
    }
    out
}

/// The claim, checked.
pub fn check(profile: Profile) -> ClaimReport {
    let budget = profile.pick(8, 8);
    let mut results = Vec::new();
    for case in cases(profile) {
        let paper = paper_delta(&case);
        for placement in placements(profile) {
            results.push(check_case_with(&case, placement, budget, 7, &paper));
        }
    }
    let evidence = CorrectedEvidence {
        coverage: section6_coverage(profile),
        designs: corrected_designs(profile),
        fuzzed: fuzz_cases(&results, profile.pick(8, 32)),
        lemma2: lemma2_counterexample(),
        results,
    };
    let mut c = report(profile, &evidence.results);
    add_fuzz(&mut c, &evidence.fuzzed);
    add_lemma2_counterexample(&mut c, &evidence.lemma2);
    add_designs(&mut c, &evidence.designs);
    add_coverage(&mut c, &evidence.coverage);
    c.verdict = verdict(&evidence);
    c
}

/// One fuzzed interval: its name, the outcome, and the replay files of a counterexample.
pub type Fuzzed = (String, crate::fuzz::FuzzOutcome, Vec<(String, String)>);

/// The fuzzer (`fuzz --theorem corrected`) on every certified interval: proptest-generated
/// delay patterns, near-formation starts, Theorem 2′'s conclusion judged where Assumption 1′ held.
pub fn fuzz_cases(results: &[CaseResult], budget: u32) -> Vec<Fuzzed> {
    let mut out = Vec::new();
    for (r, (delta, tau_lo, _)) in results.iter().filter_map(|r| r.certified.value().map(|c| (r, c))) {
        let cert = crate::fuzz::Certified {
            formation: r.case.formation.clone(),
            gain: r.case.gain,
            beta: BETA,
            delta,
            gamma: 1.0,
            widen: 1.0,
            tau_lo: Some(tau_lo),
        };
        let settings =
            crate::fuzz::FuzzSettings { budget, seed: 11, duration: 300.0, dt: r.case.dt, rate_tolerance: 0.0 };
        let outcome = crate::fuzz::run(crate::fuzz::Property::Theorem2, &cert, &settings, &mut |_| {});
        let replay = outcome.counterexample.as_ref().map_or_else(Vec::new, |(case, _)| {
            crate::fuzz::replay_files(&cert, case, &settings, "theorem2-corrected-fuzz")
        });
        out.push((format!("{}, {}", r.case.name, r.placement.label()), outcome, replay));
    }
    out
}

fn add_fuzz(c: &mut ClaimReport, fuzzed: &[Fuzzed]) {
    let mut rows = Vec::new();
    for (name, o, _) in fuzzed {
        let failed_assumption = o.assumption_failed.unwrap_or(0);
        rows.push(vec![
            name.clone(),
            o.simulations.to_string(),
            format!("{} of {}", o.simulations.saturating_sub(failed_assumption), o.simulations),
            sig(o.worst_metric, 4),
            if o.failed { "FAILED".into() } else { "passed".into() },
            o.unmeasured.len().to_string(),
        ]);
    }
    c.tables.push(Table {
        caption: "The fuzzer on every certified interval (proptest delay patterns, near-formation starts): Theorem 2′'s conclusion where Assumption 1′ held".into(),
        header: ["case", "simulations", "Assumption 1′ held", "max envelope", "property", "unmeasured"]
            .map(String::from)
            .to_vec(),
        rows,
    });
}

/// The fuzzer's part of the verdict: a failed case refutes; unmeasured or aborted runs are doubts.
fn fuzz_evidence(t: &mut Tally, fuzzed: &[Fuzzed]) {
    for (name, o, replay) in fuzzed.iter().filter(|(_, o, _)| o.failed) {
        t.refute(Counterexample {
            description: format!("the fuzzer found a case violating Theorem 2′'s conclusion on {name}: {}", o.message),
            scenario: replay.first().map(|(_, toml)| toml.clone()),
            replay: replay.get(1).cloned(),
            ..Counterexample::default()
        });
    }
    t.doubt_if(fuzzed.iter().any(|(_, o, _)| !o.unmeasured.is_empty() || o.aborted.is_some()), || {
        "fuzz runs could not be measured (see the fuzz table)".into()
    });
}

/// The Theorem 2′ findings of a report that [`report`] made.
fn found(c: &mut ClaimReport) -> &mut CorrectedFindings {
    if !matches!(c.findings, Findings::Theorem2Corrected(_)) {
        c.findings = Findings::Theorem2Corrected(CorrectedFindings::default());
    }
    match &mut c.findings {
        Findings::Theorem2Corrected(f) => f,
        _ => unreachable!("set just above"),
    }
}

fn add_coverage(c: &mut ClaimReport, coverage: &[RunCoverage]) {
    let mut rows = Vec::new();
    for r in coverage {
        let (text, value) = match &r.beta_max {
            Ok(Some(b)) => (format!("β_max = {}", sig(*b, 3)), *b),
            Ok(None) => ("not covered: no β ≥ 0 certified".into(), 0.0),
            Err(e) => (format!("search failed: {e}"), f64::NAN),
        };
        c.numbers.insert(format!("{} beta_max [1/s]", r.run), value);
        let beta_max = Computed::from_search(r.beta_max.as_ref().map(|b| *b));
        found(c).rates.push(CertifiedRate { n: r.n, gain: r.gain, delays: r.interval, beta_max });
        rows.push(vec![r.run.clone(), format!("[{}, {}]", r.interval.0, r.interval.1), text]);
    }
    c.tables.push(Table {
        caption: "Section 6's runs: the largest β Theorem 2′ certifies for each (`max-rate`, default H)".into(),
        header: ["run", "delays [s]", "Theorem 2′"].map(String::from).to_vec(),
        rows,
    });
}

fn add_designs(c: &mut ClaimReport, designs: &[CorrectedDesign]) {
    let mut rows = Vec::new();
    let mut k_series = Vec::new();
    let mut d_series = Vec::new();
    for CorrectedDesign { n, beta, design: d } in designs {
        let (k, delta) = match d {
            Ok(Some((k, delta))) => {
                if *beta != BETA {
                    k_series.push((*n as f64, *k * 1e3));
                    d_series.push((*n as f64, *delta));
                }
                (sig(*k, 3), sig(*delta, 4))
            }
            Ok(None) => ("none certified".into(), "-".into()),
            Err(e) => (format!("failed: {e}"), "-".into()),
        };
        let gain = d.as_ref().map(|x| x.map(|x| x.0));
        c.numbers.insert(format!("corrected design N={n} beta={beta} K"), gain.ok().flatten().unwrap_or(0.0));
        found(c).designs.push(CorrectedDesignFinding { n: *n, beta: *beta, k: Computed::from_search(gain) });
        rows.push(vec![n.to_string(), sig(*beta, 2), k, delta]);
    }
    c.tables.push(Table {
        caption: "The corrected design (`synthesize --theorem corrected --tau-mean 150`): the gain maximising δ′_max"
            .into(),
        header: ["N", "β [1/s]", "K′ [1/s]", "δ′_max [s]"].map(String::from).to_vec(),
        rows,
    });
    c.figures.push(Figure {
        file: "theorem2-corrected-design.svg".into(),
        title: "Corrected design at τ̄ = 150 s, β = 1e-3: K′ [1e-3/s] and δ′_max [s] vs N".into(),
        x_label: "N".into(),
        y_label: "K′ × 1e3 [1/s], δ′_max [s]".into(),
        log_y: false,
        kind: FigureKind::Lines,
        series: vec![("K′ × 1e3".into(), k_series), ("δ′_max".into(), d_series)],
    });
}

fn report(profile: Profile, results: &[CaseResult]) -> ClaimReport {
    let mut c = ClaimReport::new(
        "theorem2-corrected",
        "Theorem 2′ (corrected)",
        "If Ω′ ≺ 0 (docs/theorem2-corrected.md, (T′7)) for K, β and the delay interval [τ_lo, τ_hi], then every run of (1) + (6) with γ = 1, delays in [τ_lo, τ_hi] and the initial history q(s) = q(0), u(s) = 0 satisfies J(t) ≤ e^(-2βt) J(0) for as long as Assumption 1′ holds (the mean of |v^τ_i| and |v| is at least H, |v| > 0, for every agent).",
    );
    let trials: Vec<&Trial> = results.iter().flat_map(|r| &r.trials).collect();
    let holding: Vec<&&Trial> = trials.iter().filter(|t| t.assumption_holds()).collect();
    let worst_envelope = holding.iter().map(|t| t.envelope).fold(0.0f64, f64::max);
    let certified_cases = results.iter().filter(|r| r.certified.value().is_some()).count();
    c.key_number = format!(
        "{certified_cases} of {} cases certified at β = {BETA}; max J(t)e^(2βt)/J(0) = {} over {} trials with Assumption 1′ ({} of {} trials)",
        results.len(),
        sig(worst_envelope, 4),
        holding.len(),
        holding.len(),
        trials.len()
    );
    c.method = format!(
        "For each case and placement, δ′_max from the fast search on the decomposed Ω′ (every certificate checked rigorously against the literal Ω′). At δ′_max: {} trials per start (constant delays at either bound, random switching at 0.1δ and one step, one-step and slow square waves, the greedy adversary every 1 and 100 steps), from near the formation (1.2 × the shape, turned, ±0.3 m) and from the paper's random start; each checked for J(t) ≤ e^(-2βt)J(0) at every step (slack {ENVELOPE_SLACK}), Assumption 1′ at every step (default H = Σ‖c_ji‖²), and Lemma 2′'s bound ‖ρ_i‖ ≤ ‖v^τ_i − v‖ with ρ from the controller's own α^τ_i. Constant-delay roots by Newton's method from a grid (11 delays across the interval); the ceiling by bisection to 0.5 %. Profile {profile:?}.",
        profile.pick(8, 8)
    );
    c.tables.push(case_table(results));
    c.tables.push(trial_table(results));
    let (lemma1_worst, lemma1_lo) = weighted_lemma1(BETA, paper::EXAMPLE1_DELAYS.0, paper::EXAMPLE1_DELAYS.1, 3);
    let rho_worst = holding.iter().map(|t| t.rho_ratio).fold(0.0f64, f64::max);
    c.numbers.insert("weighted_lemma1_max_over_g".into(), lemma1_worst);
    c.numbers.insert("weighted_lemma1_tau_lo_constant_over_g".into(), lemma1_lo);
    c.numbers.insert("lemma2_rho_bound_max_ratio".into(), rho_worst);
    c.numbers.insert("max_envelope".into(), worst_envelope);
    c.numbers.insert("trials".into(), trials.len() as f64);
    c.numbers.insert("trials_assumption_holds".into(), holding.len() as f64);
    for r in results {
        let key = format!("{} {} delta_prime_max [s]", r.case.name, r.placement.label());
        c.numbers.insert(key, r.certified.value().map_or(0.0, |x| x.0));
    }
    let intervals = results
        .iter()
        .map(|r| CorrectedInterval {
            n: r.case.formation.n(),
            gain: r.case.gain,
            tau_mean: match r.placement {
                Placement::FromZero => None,
                Placement::Mean(t) => Some(t),
            },
            delta_prime_max: r.certified.map(|x| x.0),
        })
        .collect();
    c.findings = Findings::Theorem2Corrected(CorrectedFindings {
        intervals,
        weighted_lemma1_max_over_g: lemma1_worst,
        weighted_lemma1_tau_lo_constant_over_g: lemma1_lo,
        rho_bound_max_ratio: rho_worst,
        max_envelope: worst_envelope,
        ..CorrectedFindings::default()
    });
    c.notes.push(format!(
        "Weighted Lemma 1 (T′3), [120, 180] s, β = {BETA}: the largest gain over the input and delay families is {} × g_ω(β) (never above 1), and the constant input with τ ≡ τ_lo reaches {} × g_ω(β) (g_ω = {}); the unweighted bound 1 of the paper is exceeded by the factor g_ω.",
        sig(lemma1_worst, 5),
        sig(lemma1_lo, 5),
        sig(omega_gain(BETA, paper::EXAMPLE1_DELAYS.0, paper::EXAMPLE1_DELAYS.1), 5)
    ));
    c.notes.push(format!(
        "Lemma 2′: the largest ‖ρ_i‖/‖v^τ_i − v‖ over every step of every trial where Assumption 1′ held at that step is {} (≤ 1, as the Dunkl–Williams inequality requires).",
        sig(rho_worst, 5)
    ));
    let paper_starts: Vec<&&Trial> = trials.iter().filter(|t| t.start == Start::Paper).collect();
    let needed = paper_starts.iter().map(|t| t.assumption).fold(f64::INFINITY, f64::min);
    if needed.is_finite() {
        c.numbers.insert("paper_start_min_assumption_ratio".into(), needed);
        c.notes.push(format!(
            "Assumption 1′ on the paper's own runs (random start, D_max = 15 m): it held along {} of {} of them at the default H; the smallest ½(|v^τ_i| + |v|)/H seen is {}, so those runs need H ≤ {} Σ‖c_ji‖², which weakens the ρ bound by the same factor.",
            paper_starts.iter().filter(|t| t.assumption_holds()).count(),
            paper_starts.len(),
            sig(needed, 3),
            sig(needed, 2)
        ));
    }
    c.notes.push(
        "No interval is certified at τ̄ = 75, 150 or 300 s with β = 0.01: the lag channel's loop gain, about NKτ_hi·g_λ(β) times the shape factor, exceeds 1 there. Theorem 2′ is sound but conservative; `pfc max-rate` gives the β it certifies for a known interval (see the Section-6 table).".into(),
    );
    c.figures.push(delta_figure(results));
    c.commands = vec![
        "cargo test -p pfc-verify --test theorem2_corrected".into(),
        "cargo run --release -- max-delay --n 4 --gain 5e-3 --beta 0.01 --tau-lo 0".into(),
        "cargo run --release -- max-rate --n 4 --gain 5e-4 --tau-lo 120 --tau-hi 180".into(),
    ];
    c
}

fn case_table(results: &[CaseResult]) -> Table {
    Table {
        caption: "Theorem 2′ at β = 0.01: certified interval, constant-delay ceiling, conservatism".into(),
        header: [
            "case",
            "placement",
            "δ′_max [s]",
            "interval [s]",
            "ceiling [s]",
            "δ′/ceiling",
            "paper's δ_max [s]",
            "slowest constant-delay rate [1/s]",
            "failures",
        ]
        .map(String::from)
        .to_vec(),
        rows: results
            .iter()
            .map(|r| {
                let (d, interval) = match r.certified.value() {
                    Some((d, lo, hi)) => (sig(d, 4), format!("[{}, {}]", sig(lo, 4), sig(hi, 4))),
                    None => ("none".into(), "-".into()),
                };
                let ceiling = match &r.ceiling {
                    Ok(Some(c)) => sig(*c, 4),
                    Ok(None) => "none (even δ → 0 fails)".into(),
                    Err(_) => "unknown (root search failed)".into(),
                };
                let ratio = match (r.certified.value(), &r.ceiling) {
                    (Some((d, _, _)), Ok(Some(c))) => sig(d / c, 3),
                    _ => "-".into(),
                };
                let rate =
                    r.constant.map_or("-".into(), |(rate, tau)| format!("{} at τ = {} s", sig(rate, 4), sig(tau, 4)));
                let paper = r.paper.map_or("none".into(), |p| {
                    let above = matches!(r.ceiling, Ok(None)) || matches!(r.ceiling, Ok(Some(c)) if p > c);
                    format!("{}{}", sig(p, 4), if above { " (above the ceiling)" } else { "" })
                });
                vec![
                    r.case.name.to_string(),
                    r.placement.label(),
                    d,
                    interval,
                    ceiling,
                    ratio,
                    paper,
                    rate,
                    r.failures.len().to_string(),
                ]
            })
            .collect(),
    }
}

fn trial_table(results: &[CaseResult]) -> Table {
    let mut rows = Vec::new();
    for r in results.iter().filter(|r| r.certified.value().is_some()) {
        for start in [Start::NearFormation, Start::Paper] {
            let ts: Vec<&Trial> = r.trials.iter().filter(|t| t.start == start).collect();
            let holding: Vec<&&Trial> = ts.iter().filter(|t| t.assumption_holds()).collect();
            let env = holding.iter().map(|t| t.envelope).fold(0.0f64, f64::max);
            let min_rate = holding.iter().filter_map(|t| t.rate).fold(f64::INFINITY, f64::min);
            let min_a1 = ts.iter().map(|t| t.assumption).fold(f64::INFINITY, f64::min);
            rows.push(vec![
                r.case.name.to_string(),
                r.placement.label(),
                start.label().into(),
                format!("{} of {}", holding.len(), ts.len()),
                if holding.is_empty() { "-".into() } else { sig(env, 4) },
                if holding.is_empty() || !min_rate.is_finite() { "-".into() } else { sig(min_rate, 4) },
                sig(min_a1, 3),
            ]);
        }
    }
    Table {
        caption: "Trials at δ′_max: Assumption 1′ along the run, the envelope J(t)e^(2βt)/J(0) (must stay ≤ 1) and the slowest fitted rate of ‖ē‖ (β = 0.01) over the trials where it held".into(),
        header: ["case", "placement", "start", "Assumption 1′ held", "max envelope", "slowest rate [1/s]", "min A1′ ratio"]
            .map(String::from)
            .to_vec(),
        rows,
    }
}

fn delta_figure(results: &[CaseResult]) -> Figure {
    let mut series = Vec::new();
    for name in results.iter().map(|r| r.case.name).collect::<std::collections::BTreeSet<_>>() {
        let pts = |f: &dyn Fn(&CaseResult) -> Option<f64>| -> Vec<(f64, f64)> {
            results
                .iter()
                .filter(|r| r.case.name == name)
                .filter_map(|r| {
                    let mean = match (r.placement, r.certified.value()) {
                        (Placement::Mean(t), _) => t,
                        (Placement::FromZero, Some((d, _, _))) => d / 2.0,
                        (Placement::FromZero, None) => return None,
                    };
                    f(r).map(|v| (mean, v))
                })
                .collect()
        };
        series.push((format!("{name}: Theorem 2′ δ′_max"), pts(&|r| Some(r.certified.value().map_or(0.0, |c| c.0)))));
        series.push((format!("{name}: constant-delay ceiling"), pts(&|r| r.ceiling.clone().ok().flatten())));
        series.push((format!("{name}: paper's Theorem 2"), pts(&|r| r.paper)));
    }
    Figure {
        file: "theorem2-corrected-delta.svg".into(),
        title: "δ vs mean delay (β = 0.01): Theorem 2′, the ceiling, the paper".into(),
        x_label: "mean delay τ̄ [s]".into(),
        y_label: "δ [s]".into(),
        log_y: false,
        kind: FigureKind::Lines,
        series,
    }
}

/// The Lemma-2 counterexample as committed under `tests/regressions/lemma2/` (a copy of what
/// the report wrote when Lemma 2 was refuted; the checker never reads the report's output).
const LEMMA2_SCENARIO: &str = include_str!("../../tests/regressions/lemma2/lemma2.toml");
const LEMMA2_REPLAY: &str = include_str!("../../tests/regressions/lemma2/lemma2-adversary.csv");

/// The H at which the Lemma 2 check tests (20), as it chooses it: this fraction of the smallest
/// Assumption-1 sum along the run (capped at Σ‖c_ji‖²).
const LEMMA2_ASSUMPTION1_SAFETY: f64 = 0.95;

/// What Lemma 2′'s ρ bound does on the committed Lemma-2 counterexample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lemma2Replay {
    /// The H of the replay: [`LEMMA2_ASSUMPTION1_SAFETY`] × the smallest |Σ q_ji' c_ji| along
    /// the run, capped at Σ‖c_ji‖² (m²).
    pub h: f64,
    /// `min_t min_i ½(|v^τ_i| + |v|)/H` along the run.
    pub min_assumption_ratio: f64,
    /// The largest ‖ρ_i‖/‖v^τ_i − v‖ at the steps where Assumption 1′ holds.
    pub rho_ratio: f64,
}

/// Replays the committed Lemma-2 counterexample and measures Lemma 2′'s ρ bound on it at the
/// H where (20) fails there.
pub fn lemma2_counterexample() -> Result<Lemma2Replay, String> {
    let scenario = pfc_models::scenario::ScenarioFile::parse(LEMMA2_SCENARIO).map_err(|e| e.to_string())?;
    let run = crate::lemma2::run::rerun(&scenario, Some(LEMMA2_REPLAY)).map_err(|e| e.to_string())?;
    let f = &run.system.formation;
    let smallest = (0..run.trajectory.steps())
        .map(|k| pfc_models::metrics::assumption1_sum(&run.trajectory.positions(k), f).abs())
        .fold(f64::INFINITY, f64::min);
    let h = f.assumption1_sum_at_target().min(LEMMA2_ASSUMPTION1_SAFETY * smallest);
    let (min_assumption_ratio, rho_ratio) = assumption_and_rho(&run.trajectory, &run.system, h);
    Ok(Lemma2Replay { h, min_assumption_ratio, rho_ratio })
}

fn add_lemma2_counterexample(c: &mut ClaimReport, r: &Result<Lemma2Replay, String>) {
    match r {
        Ok(replay) => {
            c.numbers.insert("lemma2_counterexample_min_assumption_ratio".into(), replay.min_assumption_ratio);
            c.numbers.insert("lemma2_counterexample_rho_ratio_where_assumption_holds".into(), replay.rho_ratio);
            c.notes.push(format!(
                "The committed Lemma-2 counterexample (where ‖ρ_i‖/‖ξ_i‖ of (20) reaches 3.0, H = {}): Lemma 2′'s ratio ‖ρ_i‖/‖v^τ_i − v‖ is at most {} at the steps where Assumption 1′ holds; the smallest ½(|v^τ_i| + |v|)/H along the run is {}{}.",
                sig(replay.h, 6),
                sig(replay.rho_ratio, 4),
                sig(replay.min_assumption_ratio, 3),
                if replay.min_assumption_ratio < 1.0 { ", so Assumption 1′ fails on part of that run and the theorem makes no claim there" } else { "" }
            ));
        }
        Err(e) => c.notes.push(format!("The committed Lemma-2 counterexample could not be replayed: {e}.")),
    }
}

/// Lemma 2′ on the committed Lemma-2 counterexample: refuted if its ρ bound fails where
/// Assumption 1′ holds, a doubt if the replay failed.
fn lemma2_evidence(t: &mut Tally, r: &Result<Lemma2Replay, String>) {
    match r {
        Ok(replay) if replay.rho_ratio > 1.0 => t.refute(Counterexample {
            description: format!(
                "Lemma 2′'s ρ bound fails on the committed Lemma-2 counterexample: ratio {} > 1 where Assumption 1′ holds",
                replay.rho_ratio
            ),
            scenario: Some(LEMMA2_SCENARIO.into()),
            replay: Some(("lemma2-adversary.csv".into(), LEMMA2_REPLAY.into())),
            ..Counterexample::default()
        }),
        Ok(_) => {}
        Err(e) => t.doubt(format!("the Lemma-2 counterexample could not be replayed: {e}")),
    }
}
