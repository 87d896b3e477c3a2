//! The report's fuzzing section: Theorem 2's property over generated delay patterns (random
//! with shrinking, and the greedy adversary at the same budget), frame invariance, and a
//! planted bug that the property must catch; the engine is [`crate::evidence::fuzz`].

use crate::command::Command;
use crate::error::VerifyError;
use crate::evidence::decay::failed_runs_note;
use crate::evidence::fuzz::{
    adversarial_search, comparison_tau_lo, random_search, replay_files, run, Case, Certified, DelayGenome, FuzzOutcome,
    FuzzSettings, Judged, Property, SearchOutcome,
};
use crate::evidence::trials::DelayKind;
use crate::verdict::{sig, ClaimReport, Counterexample, Profile, Table, Tally, Verdict};
use pfc_analysis::bracket::{delay_end, LmiSearch};
use pfc_analysis::theorems::Paper;
use pfc_analysis::DelayFrame;
use pfc_models::Formation;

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
    if let Some(why) = o.aborted() {
        out += &format!(" (aborted: {why})");
    }
    out
}

/// A counterexample from a generated case, with the files that replay it.
fn case_counterexample(cert: &Certified, case: &Case, s: &FuzzSettings, description: String) -> Counterexample {
    let files = replay_files(cert, case, s, "fuzz");
    Counterexample {
        description,
        parameters: [("delays".to_string(), case.genome.label()), ("seed".to_string(), case.seed.to_string())]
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
        [("adversary".to_string(), kind.label()), ("seed".to_string(), seed.to_string())].into_iter().collect();
    let replay = match setup.run(kind, seed, true) {
        Ok((tr, system)) => Some(setup.scenario(name, seed, &tr, &system, &format!("{name}.delays.csv"))),
        Err(e) => {
            parameters.insert("replay error".into(), e.to_string());
            None
        }
    };
    Counterexample {
        description: format!(
            "{} (seed {seed}), τ_lo = {} s, interval width δ = {} s: decay rate {} 1/s < β",
            kind.label(),
            sig(case.tau_lo, 4),
            sig(cert.delta, 4),
            sig(rate, 4)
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
    fn new(cert: Certified, profile: Profile) -> Self {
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
    fn search_table(&self) -> Table {
        let (beta, budget) = (self.cert.beta, self.settings.budget);
        let (adv_kind, adv_seed) = self.adversary_worst();
        let below = |rate: f64| self.below_beta(rate).to_string();
        Table {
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
                    format!("{}{}", if self.random.failed() { "yes" } else { "none" }, unmeasured_suffix(&self.random)),
                ],
                vec![
                    "proptest random".into(),
                    "τ̄ = 150 s".into(),
                    budget.to_string(),
                    sig(self.fixed.worst_rate, 4),
                    below(self.fixed.worst_rate),
                ],
                vec![
                    format!("{} (seed {adv_seed})", adv_kind.label()),
                    "τ̄ = 150 s".into(),
                    budget.to_string(),
                    sig(self.adversary.worst_rate, 4),
                    below(self.adversary.worst_rate),
                ],
            ],
        }
    }

    /// The table of frame invariance and the planted bug.
    fn properties_table(&self) -> Table {
        let (invariance, planted) = (&self.invariance, &self.planted);
        Table {
            caption: "Other properties and the planted bug".into(),
            header: vec!["property".into(), "simulations".into(), "outcome".into()],
            rows: vec![
                vec![
                    "frame invariance (global trajectories unchanged by local frames)".into(),
                    invariance.simulations.to_string(),
                    format!(
                        "{} (largest relative gap {}){}",
                        if invariance.failed() { "FAILED" } else { "holds" },
                        sig(invariance.worst_metric, 2),
                        unmeasured_suffix(invariance)
                    ),
                ],
                vec![
                    "planted bug: γ forced to 0, Theorem 2 property".into(),
                    planted.simulations.to_string(),
                    match planted.counterexample() {
                        Some((case, m)) => {
                            format!("caught; shrunk to {} switching segments, rate {}", case.genome.size(), sig(m, 3))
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
        if inv.failed() {
            Some(format!("largest relative gap {}", sig(inv.worst_metric, 2)))
        } else if !inv.unmeasured.is_empty() || inv.aborted().is_some() {
            Some(format!(
                "{} of {} runs unmeasured{}",
                inv.unmeasured.len(),
                inv.simulations,
                inv.aborted().map_or(String::new(), |a| format!(", aborted: {a}"))
            ))
        } else {
            None
        }
    }

    /// Everything the verdict rests on. Counterexamples are built (one replay simulation
    /// each) only until one is found: the shrunk random case, the worst random case at
    /// τ̄ = 150 s, the adversary's worst run.
    fn evidence(&self) -> FuzzEvidence {
        let delta = self.cert.delta;
        let (random, fixed, adversary) = (&self.random, &self.fixed, &self.adversary);
        let mut evidence = FuzzEvidence {
            planted_caught: self.planted.counterexample().is_some(),
            invariance_broken: self.invariance_broken(),
            counterexamples: Vec::new(),
            failed: [&random.unmeasured, &fixed.failed, &adversary.failed].into_iter().flatten().cloned().collect(),
            runs: random.simulations + fixed.runs + adversary.runs,
        };
        if let Some(why) = random.aborted() {
            evidence.failed.push(format!("the random search aborted: {why}"));
        }
        if let Some((case, m)) = random.counterexample() {
            let description = format!(
                "shrunk to {} switching segments (τ_lo = {} s, interval width δ = {} s): decay rate {} 1/s < β",
                case.genome.size(),
                sig(case.tau_lo, 4),
                sig(delta, 4),
                sig(m, 4)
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
fn fuzzed_interval() -> Result<Certified, VerifyError> {
    let formation = Formation::circle(4, 6.0).expect("valid");
    let (beta, gain) = (0.01, 5e-3);
    let at = (gain, beta, DelayFrame::TauLo(0.0));
    let end = delay_end(&Paper, &formation, at, None, LmiSearch::defaults(), &mut |_| {})?;
    match end.value {
        Some(delta) => Ok(Certified { formation, gain, beta, delta, gamma: 1.0, widen: 1.0, judged: Judged::Paper }),
        None => Err(VerifyError::NothingCertified(format!(
            "no δ is certified for N = 4, K = {gain}, β = {beta} (after {} LMI solves)",
            end.attempts
        ))),
    }
}

/// The report's fuzzing section: Theorem 2's property over generated patterns (random with
/// shrinking, and the adversary at the same budget), frame invariance, and a planted bug that
/// the property must catch.
pub fn check(profile: Profile) -> ClaimReport {
    let mut r = ClaimReport::new(
        "fuzz",
        "Fuzzing: Theorem 2 over generated delay patterns",
        "Theorem 2 promises decay at rate β for every delay pattern in the certified interval, however fast it switches.",
    );
    let cert = match fuzzed_interval() {
        Ok(cert) => cert,
        Err(e) => {
            r.verdict = Verdict::Inconclusive { why: e.to_string() };
            r.key_number = "no certified δ".into();
            return r;
        }
    };
    let (beta, delta) = (cert.beta, cert.delta);
    let fuzz = FuzzRun::new(cert, profile);
    r.tables.push(fuzz.search_table());
    r.tables.push(fuzz.properties_table());
    r.show_real("certified δ", delta, "s");
    r.show_real("worst decay rate of ‖ē‖, random search", fuzz.random_worst(), "1/s");
    r.show_real("worst decay rate of ‖ē‖, greedy adversary", fuzz.adversary.worst_rate, "1/s");
    r.show_count("simulations of the random search, shrinking included", fuzz.random.simulations as usize);
    let evidence = fuzz.evidence();
    r.notes.extend(failed_runs_note(&evidence.failed, evidence.runs as usize, ""));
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
    r.commands.push(Command::pfc([
        "fuzz",
        "--property",
        "theorem2",
        "--theorem",
        "paper",
        "--budget",
        "300",
        "--seed",
        "1",
        "--compare",
    ]));
    r.commands.push(Command::test("pfc", "fuzz::"));
    r
}
