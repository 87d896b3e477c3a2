//! Theorem 2 against simulated decay: for certified (K, δ), the delayed
//! closed loop — simulated, not the delay-free model — must decay at rate ≥ β for every delay
//! pattern in [τ̄ − δ/2, τ̄ + δ/2]: random, fast-switching, and adversarial.

use crate::command::Command;
use crate::error::Result;
use crate::evidence::decay::{classify, failed_runs_note, DecayTrial, FailedRun};
use crate::evidence::roots::{proven_root, Quasipolynomial};
use crate::evidence::scenarios;
use crate::evidence::trials::{example_cases, trial_kinds, Case, DelayKind, Start, TrialSetup};
use crate::findings::{CertifiedInterval, Findings};
use crate::paper;
use crate::verdict::{sig, ClaimReport, Counterexample, Profile, Table, Tally, Verdict};
use pfc_analysis::{lmi_settings, max_delay, DesignProblem, DesignReport, SearchOptions};
use pfc_models::{DelayBounds, Formation};

/// The decay rate the checked certificates claim.
const BETA: f64 = paper::EXAMPLE1_BETA;

/// A fitted rate counts as below β only beyond this relative slack (fit noise, O(dt)).
const RATE_SLACK: f64 = 0.02;

/// Example 1's circles with the paper's gains and Example 2's shape at K = 1.7e-3; the quick
/// profile keeps the first.
fn cases(profile: Profile) -> Vec<Case> {
    let [n4, n6, n8] = paper::EXAMPLE1.map(|c| c.designed_gain);
    example_cases(profile, [(n4, 0.01), (n6, 0.01), (n8, 0.02), (paper::EXAMPLE2[0].designed_gain, 0.02)])
}

/// The certified δ_max of a gain (β = 0.01, default H), or why the search failed.
pub fn certified(f: &Formation, k: f64, beta: f64) -> Result<DesignReport> {
    let problem = DesignProblem::paper(f.clone(), beta, None)?;
    let options = SearchOptions { settings: lmi_settings(), ..SearchOptions::default() };
    Ok(max_delay(&problem, k, &options, &mut |_| {})?)
}

/// The runs of one interval: the usable trials, worst first, and every run that failed.
pub struct Batch {
    /// What every run of the batch shares: formation, gain, interval, horizon.
    pub setup: TrialSetup,
    /// The runs that gave a decay rate, slowest first.
    pub trials: Vec<DecayTrial>,
    /// The runs that gave no usable rate, and why.
    pub failed: Vec<FailedRun>,
}

impl Batch {
    /// Sorts raw run results (as [`TrialSetup::run`] gives them, errors as text) into a batch.
    pub fn from_results<E: std::fmt::Display>(
        setup: TrialSetup,
        results: Vec<(DelayKind, u64, std::result::Result<DecayTrial, E>)>,
    ) -> Self {
        let (mut trials, failed) = classify(results);
        trials.sort_by(|a, b| rate_of(a).total_cmp(&rate_of(b)));
        Self { setup, trials, failed }
    }

    /// The number of runs made: usable trials plus failed runs.
    pub fn runs(&self) -> usize {
        self.trials.len() + self.failed.len()
    }

    /// `" (k of n runs failed)"`, or nothing when every run gave a rate.
    fn failed_suffix(&self) -> String {
        failed_suffix(self.failed.len(), self.runs())
    }
}

fn failed_suffix(failed: usize, runs: usize) -> String {
    if failed == 0 {
        String::new()
    } else {
        format!(" ({failed} of {runs} runs failed)")
    }
}

/// Runs `budget` trials in `[τ̄ − δ/2, τ̄ + δ/2]`; returns them with the worst first, and the failed runs.
pub fn trials(case: &Case, mean: f64, delta: f64, budget: usize, seed: u64) -> Batch {
    let bounds = DelayBounds::centred(mean, delta).expect("δ ≤ 2τ̄ by construction");
    let setup = TrialSetup::for_case(case, bounds, Start::Paper);
    let results = trial_kinds(bounds, case.dt, case.formation.pairs().len(), budget, seed)
        .into_iter()
        .map(|(kind, s)| {
            let result = setup.decay_trial(&kind, s, false).map(|(t, _)| t);
            (kind, s, result)
        })
        .collect();
    Batch::from_results(setup, results)
}

/// Everything Theorem 2's verdict rests on.
#[derive(Debug, Clone, Default)]
pub struct Evidence {
    /// Cases with no rigorous certificate to test, each with its reason.
    pub uncertified: Vec<String>,
    /// Simulations attempted at certified intervals.
    pub runs: usize,
    /// Simulations that gave no usable decay rate, described.
    pub failed: Vec<String>,
    /// The first trial slower than β, as a counterexample.
    pub counterexample: Option<Counterexample>,
}

impl Evidence {
    /// Counts the runs of a batch of `case` and keeps every failure.
    pub fn record(&mut self, case: &str, batch: &Batch) {
        self.runs += batch.runs();
        self.failed
            .extend(batch.failed.iter().map(|f| format!("{case}, {}, seed {}: {}", f.kind.label(), f.seed, f.why)));
    }
}

/// The verdict, decided once ([`Tally`]): refuted by a counterexample that replays, whatever
/// failed beside it; verified only when every case was certified and every simulation gave a
/// rate; inconclusive otherwise.
pub fn verdict_from(e: &Evidence) -> Verdict {
    let mut t = Tally::new();
    if let Some(cx) = &e.counterexample {
        if !cx.description.is_empty() && cx.scenario.is_some() {
            t.refute(cx.clone());
        } else {
            let error = cx.parameters.get("replay error").map_or("no scenario", String::as_str);
            t.doubt(format!("a trial decays slower than β but cannot be replayed ({error}): {}", cx.description));
        }
    }
    t.doubt_if(!e.failed.is_empty(), || {
        format!("failed runs: {} of {} ({})", e.failed.len(), e.runs, e.failed.join("; "))
    });
    t.doubt_if(!e.uncertified.is_empty(), || {
        format!("{} case(s) had no rigorous certificate to test ({})", e.uncertified.len(), e.uncertified.join("; "))
    });
    t.doubt_if(e.runs == 0 && e.uncertified.is_empty(), || "no simulation ran".into());
    t.decide()
}

fn rate_of(t: &DecayTrial) -> f64 {
    t.rate.unwrap_or(f64::NEG_INFINITY)
}

/// The multiples of δ_max at which the conservatism search simulates (below 1: inside the
/// certified interval, where a slow trial means the certificate is wrong, not conservative).
const CONSERVATISM_GRID: [f64; 8] = [0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0];

/// The claim, checked: for each case, the certified δ_max, simulations inside it (two placements),
/// and the conservatism search beyond it.
pub fn check(profile: Profile) -> ClaimReport {
    let mut run = Theorem2Run::new(profile);
    for case in cases(profile) {
        run.check_case(&case);
    }
    run.report()
}

/// What the check has found so far, case by case.
struct Theorem2Run {
    profile: Profile,
    budget: usize,
    table: Table,
    conservatism: Table,
    evidence: Evidence,
    worst_overall: f64,
    largest_root_gap: f64,
    conservatism_runs: usize,
    conservatism_failed: Vec<String>,
    /// Each certified case's name and interval.
    intervals: Vec<(String, CertifiedInterval)>,
}

impl Theorem2Run {
    fn new(profile: Profile) -> Self {
        let beta = BETA;
        let budget = profile.pick(6, 24);
        let table = Table {
            caption: format!("Certified δ_max (β = {beta}, H = Σ‖c_ji‖²) and the simulated decay of ‖ē‖ over {budget} trials per mean delay"),
            header: vec![
                "case".into(),
                "δ_max [s]".into(),
                "rigorous".into(),
                "τ̄ [s]".into(),
                "worst fitted rate [1/s]".into(),
                "worst envelope rate [1/s]".into(),
                "worst trial".into(),
                "all delays = τ_lo: simulated / characteristic-root rate [1/s]".into(),
            ],
            rows: vec![],
        };
        let conservatism = Table {
            caption: format!(
                "Conservatism: the smallest δ on the grid {{{}}} × δ_max at which some trial decays slower than β (within {}%), τ̄ = 150 s",
                CONSERVATISM_GRID.map(|m| m.to_string()).join(", "),
                RATE_SLACK * 100.0
            ),
            header: vec!["case".into(), "δ_max certified [s]".into(), "first δ with a trial below β [s]".into(), "ratio".into()],
            rows: vec![],
        };
        Self {
            profile,
            budget,
            table,
            conservatism,
            evidence: Evidence::default(),
            worst_overall: f64::INFINITY,
            largest_root_gap: 0.0,
            conservatism_runs: 0,
            conservatism_failed: Vec::new(),
            intervals: Vec::new(),
        }
    }

    fn check_case(&mut self, case: &Case) {
        let Some(delta) = self.certified_delta(case) else { return };
        for mean in [0.5 * delta, paper::EXAMPLE1_MEAN_DELAY.max(0.5 * delta)] {
            self.simulate_inside(case, mean, delta);
        }
        if self.profile == Profile::Full || self.conservatism.rows.is_empty() {
            self.conservatism_row(case, delta);
        }
        self.intervals
            .push((case.name.clone(), CertifiedInterval { n: case.formation.n(), gain: case.gain, delta_max: delta }));
    }

    /// The rigorously certified δ_max of a case, or a table row saying why there is none.
    fn certified_delta(&mut self, case: &Case) -> Option<f64> {
        let rep = match certified(&case.formation, case.gain, BETA) {
            Ok(rep) => rep,
            Err(e) => {
                self.evidence.uncertified.push(format!("{}: the δ_max search failed: {e}", case.name));
                self.no_certificate_row(
                    case,
                    "—".into(),
                    "—".into(),
                    format!("no certificate: the search failed ({e})"),
                );
                return None;
            }
        };
        match &rep.certified {
            Some(c) if c.check.rigorous => Some(c.delta_max),
            Some(c) => {
                let delta = sig(c.delta_max, 4);
                self.evidence.uncertified.push(format!("{}: δ_max = {delta}, its final check failed", case.name));
                self.no_certificate_row(case, delta, "false".into(), "no certificate".into());
                None
            }
            None => {
                self.evidence.uncertified.push(format!("{}: no δ certified", case.name));
                self.no_certificate_row(case, "none certified".into(), "—".into(), "no certificate".into());
                None
            }
        }
    }

    fn no_certificate_row(&mut self, case: &Case, delta: String, rigorous: String, why: String) {
        let dash = || "—".to_string();
        self.table.rows.push(vec![case.name.clone(), delta, rigorous, dash(), dash(), dash(), why, dash()]);
    }

    /// Simulates the trials at mean delay `mean` inside the certified interval δ and records the
    /// worst one (a counterexample if it decays slower than β).
    fn simulate_inside(&mut self, case: &Case, mean: f64, delta: f64) {
        let (beta, rigorous) = (BETA, true);
        let batch = trials(case, mean, delta, self.budget, 17);
        self.evidence.record(&case.name, &batch);
        let (setup, ts) = (&batch.setup, &batch.trials);
        let Some(worst) = ts.first() else {
            self.table.rows.push(vec![
                case.name.clone(),
                sig(delta, 4),
                rigorous.to_string(),
                sig(mean, 4),
                "—".into(),
                "—".into(),
                format!("all {} runs failed", batch.runs()),
                "—".into(),
            ]);
            return;
        };
        let envelope = ts.iter().map(|t| t.envelope_rate).fold(f64::INFINITY, f64::min);
        self.worst_overall = self.worst_overall.min(rate_of(worst));
        let lo = mean - 0.5 * delta;
        let at_lo = ts
            .iter()
            .find(|t| t.kind == DelayKind::Pattern(pfc_models::DelayPattern::Constant { tau: setup.bounds.lo() }));
        let root = Quasipolynomial::predictor(case.formation.n() as f64 * case.gain, lo, lo, lo + delta).decay_rate();
        if let (Some(t), Ok(root)) = (at_lo, &root) {
            self.largest_root_gap = self.largest_root_gap.max((rate_of(t) - root).abs() / root);
        }
        let root = root.map_or_else(|e| e.to_string(), |r| sig(r, 3));
        self.table.rows.push(vec![
            case.name.clone(),
            sig(delta, 4),
            rigorous.to_string(),
            sig(mean, 4),
            sig(rate_of(worst), 4),
            sig(envelope, 4),
            format!("{}{}", worst.kind.label(), batch.failed_suffix()),
            format!("{} / {root}", at_lo.map_or("—".into(), |t| sig(rate_of(t), 3))),
        ]);
        if rate_of(worst) < beta * (1.0 - RATE_SLACK) && self.evidence.counterexample.is_none() {
            self.evidence.counterexample = Some(counterexample(case, setup, worst, delta, mean));
        }
    }

    /// The smallest multiple of δ_max on [`CONSERVATISM_GRID`] at which a trial decays slower than β.
    fn conservatism_row(&mut self, case: &Case, delta: f64) {
        let (beta, profile) = (BETA, self.profile);
        let (runs_before, failed_before) = (self.conservatism_runs, self.conservatism_failed.len());
        let first_bad = CONSERVATISM_GRID.iter().map(|m| m * delta).filter(|d| *d <= 300.0).find(|d| {
            let batch = trials(case, paper::EXAMPLE1_MEAN_DELAY, *d, profile.pick(4, 12), 5);
            self.conservatism_runs += batch.runs();
            self.conservatism_failed.extend(batch.failed.iter().map(|f| {
                format!("{}, δ = {} s, {}, seed {}: {}", case.name, sig(*d, 4), f.kind.label(), f.seed, f.why)
            }));
            batch.trials.first().is_some_and(|t| rate_of(t) < beta * (1.0 - RATE_SLACK))
        });
        let suffix =
            failed_suffix(self.conservatism_failed.len() - failed_before, self.conservatism_runs - runs_before);
        self.conservatism.rows.push(vec![
            case.name.clone(),
            sig(delta, 4),
            first_bad.map_or("none up to 4 δ_max (or 300 s)".into(), |d| sig(d, 4)) + &suffix,
            first_bad.map_or("—".into(), |d| sig(d / delta, 3)),
        ]);
    }

    fn report(mut self) -> ClaimReport {
        let (beta, profile) = (BETA, self.profile);
        let mut r = ClaimReport::new(
            "theorem2",
            "Theorem 2",
            "If Ω ≺ 0 of (27) is feasible for (K, δ, β), the loop (1) + (6) with γ = 1 is robustly β-stable for all delays \
             τ_ji(t) ∈ [τ_lo, τ_hi] with τ_hi − τ_lo = δ (V of (28) decays at 2β, so ‖ē‖ at β).",
        );
        r.findings = Findings::Theorem2(self.intervals.iter().map(|(_, i)| *i).collect());
        r.tables.push(std::mem::take(&mut self.table));
        r.tables.push(std::mem::take(&mut self.conservatism));
        r.tables.push(paper_scenarios_inside(profile));
        r.commands.push(Command::test("pfc-verify", "theorem2::"));
        r.commands.push(Command::pfc([
            "max-delay",
            "--n",
            "4",
            "--gain",
            "5e-3",
            "--beta",
            "0.01",
            "--theorem",
            "paper",
            "--tau-mean",
            "150",
        ]));
        // the worst rate is the key number: no quantity table repeats it
        r.verdict = verdict_from(&self.evidence);
        r.notes.extend(failed_runs_note(&self.evidence.failed, self.evidence.runs, " at certified intervals"));
        if !self.conservatism_failed.is_empty() {
            r.notes.push(format!(
                "Failed runs in the conservatism search: {} of {}: {}.",
                self.conservatism_failed.len(),
                self.conservatism_runs,
                self.conservatism_failed.join("; ")
            ));
        }
        let proven =
            self.evidence.counterexample.as_ref().and_then(|c| c.parameters.get("proven root (every delay = τ_lo)"));
        r.key_number = match proven {
        Some(_) => format!(
            "proven root right of −β with every delay at τ_lo; worst simulated rate {} 1/s vs β = {beta} at the certified δ_max",
            sig(self.worst_overall, 3)
        ),
        None => format!("worst simulated rate {} 1/s vs β = {beta} at the certified δ_max", sig(self.worst_overall, 3)),
    };
        r.method = format!(
        "For each case, δ_max of the decomposed LMI (fast search; every certificate re-checked rigorously against the \
         printed Ω). Then the delayed closed loop is simulated with delays in [τ̄ − δ/2, τ̄ + δ/2] for τ̄ = δ/2 \
         (τ_lo = 0) and τ̄ = 150 s: uniform random with dwell δ/10 and one step, one-step square waves, slow square \
         waves, and a greedy adversary choosing τ_lo or τ_hi per pair to maximise the growth of V (every step and \
         every 100 steps). Fitted rate: least squares of ln‖ē‖ over t ≥ τ_hi; verified when every trial reaches β \
         within {}%. Envelope rate: min over t ≥ T/4 of −ln(‖ē(t)‖/‖ē(0)‖)/t, the constant-free form.",
        RATE_SLACK * 100.0
    );
        r.notes.push(
            "Why Theorem 2 can fail: its β enters (32) with the unweighted bounds ‖Δ‖ ≤ 1 of Lemma 1 and (20), but an \
         exponential-decay certificate needs the weighted operators e^{βt}Δe^{−βt}, whose gain for a delay up to τ_hi \
         is up to e^{βτ_hi} (4.5 at τ_hi = 150 s, β = 0.01). The LMI does not depend on the mean delay, the closed \
         loop does: with every delay at τ_lo the predictor's two integrals leave ė = −a e + (a/2)(e(t−τ_hi) − \
         e(t−τ_lo)), whose delay-chain roots decay only at about ln(2|s+a|/a)/τ, slower than β once τ is large."
                .into(),
        );
        if self.largest_root_gap > 0.1 {
            r.notes.push(format!(
            "The simulated and characteristic-root rates of the all-τ_lo trial differ by up to {:.0} %: the root gives the \
             asymptotic rate, while the fit over [τ_hi, 3τ_hi] still sees faster modes. On a 1500 s run they agree within \
             10 % (`cargo test`, test characteristic_roots_predict_the_simulated_decay_at_the_lower_bound); where the \
             root rate is below β, so is the true asymptotic decay of that constant-delay loop.",
            100.0 * self.largest_root_gap
        ));
        }
        r.notes.push(
        "The fitted rate of a single run can exceed β by much even when the certificate is tight: the check can refute \
         Theorem 2 (a certified δ with a slower trial) but a pass only means no counterexample was found within the \
         budget."
            .into(),
    );
        r
    }
}

fn counterexample(case: &Case, setup: &TrialSetup, worst: &DecayTrial, delta: f64, mean: f64) -> Counterexample {
    let name = "theorem2-counterexample";
    let replay = setup
        .run(&worst.kind, worst.seed, true)
        .map(|(tr, system)| setup.scenario(name, worst.seed, &tr, &system, &format!("{name}.delays.csv")));
    let mut parameters: std::collections::BTreeMap<String, String> =
        [("K (1/s)", format!("{:?}", case.gain)), ("δ (s)", format!("{delta:?}")), ("τ̄ (s)", format!("{mean:?}"))]
            .into_iter()
            .map(|(a, b)| (a.to_string(), b))
            .collect();
    let replay = match replay {
        Ok(r) => Some(r),
        Err(e) => {
            parameters.insert("replay error".into(), e.to_string());
            None
        }
    };
    let (lo, hi) = (mean - delta / 2.0, mean + delta / 2.0);
    let proof = proven_root(case.formation.n() as f64 * case.gain, lo, lo, hi);
    if let Some(root) = proof {
        parameters.insert(
            "proven root (every delay = τ_lo)".into(),
            format!("disc centre {:?} + {:?}i, radius {:e}", root.re, root.im, root.radius),
        );
    }
    let proven = match proof {
        Some(root) if root.re_lower() > -BETA => format!(
            "Proven: with every delay constant at τ_lo = {} s the loop has a characteristic root in the disc |s − ({} + {}i)| ≤ {} (real part > −β; docs/refutations.md carries it to the nonlinear loop). Corroborated by simulation: ",
            sig(lo, 5),
            sig(root.re, 4),
            sig(root.im, 4),
            sig(root.radius, 2)
        ),
        _ => String::new(),
    };
    Counterexample {
        description: format!(
            "{proven}{}: certified δ_max = {} s, delays in [{}, {}] s ({}), seed {}: fitted decay rate {} 1/s < β",
            case.name,
            sig(delta, 4),
            sig(mean - delta / 2.0, 4),
            sig(mean + delta / 2.0, 4),
            worst.kind.label(),
            worst.seed,
            sig(rate_of(worst), 4)
        ),
        parameters,
        scenario: replay.as_ref().map(|(file, _)| file.to_toml()),
        replay: replay.map(|(_, csv)| (format!("{name}.delays.csv"), csv)),
    }
}

/// Whether each of the paper's own simulated predictor scenarios lies inside the region its
/// theorem certifies: δ of the scenario ≤ δ_max(K).
fn paper_scenarios_inside(profile: Profile) -> Table {
    let mut t = Table {
        caption: "The paper's simulated predictor runs (Section 6) against the interval Theorem 2 certifies for their gain (β = 0.01, H = Σ‖c_ji‖²)".into(),
        header: vec!["scenario".into(), "K".into(), "δ simulated [s]".into(), "δ_max certified [s]".into(), "inside".into()],
        rows: vec![],
    };
    let names: Vec<&str> = scenarios::SECTION6.iter().map(|(n, _)| *n).filter(|n| n.ends_with("gamma1")).collect();
    for name in names.into_iter().take(profile.pick(1, 6)) {
        let sc = scenarios::build(&scenarios::file(name));
        let k = sc.system.controller.gain();
        let delta = sc.bounds.delta();
        let row = match certified(&sc.system.formation, k, BETA) {
            Ok(rep) => match rep.delta_max() {
                Some(dmax) => vec![sig(dmax, 4), if dmax >= delta { "yes".into() } else { "NO".into() }],
                None => vec!["none certified".into(), "NO".into()],
            },
            Err(e) => vec!["—".into(), format!("unknown: the δ_max search failed ({e})")],
        };
        t.rows.push([vec![name.into(), sig(k, 2), sig(delta, 3)], row].concat());
    }
    t
}
