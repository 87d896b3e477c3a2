//! Mutation tests of the verdict layer: inject failed solves, failed, diverging and NaN
//! simulations, and empty searches into each checker's verdict function, and check that none
//! of them can come out *verified*, and that every refutation carries a counterexample that
//! says what failed (and, for a simulation, a scenario that replays it).

use pfc_models::{DelayBounds, DelayPattern, Formation};
use pfc_verify::claims::{algorithms, designs, figures, fuzz, theorem2};
use pfc_verify::evidence::decay::failed_runs_note;
use pfc_verify::evidence::decay::DecayTrial;
use pfc_verify::evidence::fuzz as engine;
use pfc_verify::evidence::trials::Case;
use pfc_verify::evidence::trials::{DelayKind, Start, TrialSetup};
use pfc_verify::VerifyError;
use pfc_verify::{Counterexample, Profile, Verdict};

fn assert_inconclusive(v: &Verdict, reason: &str) {
    match v {
        Verdict::Inconclusive { why } => assert!(why.contains(reason), "reason {why:?} does not mention {reason:?}"),
        other => panic!("expected inconclusive ({reason}), got {other:?}"),
    }
}

/// A refuted verdict must say what failed; `simulation` also demands a replay scenario.
fn assert_honest_refutation(v: &Verdict, simulation: bool) {
    let Some(counterexample) = v.counterexample() else { panic!("expected refuted, got {v:?}") };
    assert!(!counterexample.description.trim().is_empty(), "refuted without a description: {counterexample:?}");
    if simulation {
        assert!(
            counterexample.scenario.as_ref().is_some_and(|s| !s.is_empty()),
            "no replay scenario: {counterexample:?}"
        );
    }
}

fn replayable(description: &str) -> Counterexample {
    Counterexample { description: description.into(), scenario: Some("name = \"x\"\n".into()), ..Default::default() }
}

fn setup() -> TrialSetup {
    TrialSetup {
        formation: Formation::circle(4, 6.0).unwrap(),
        gain: 5e-3,
        gamma: 1.0,
        bounds: DelayBounds::centred(150.0, 50.0).unwrap(),
        duration: 300.0,
        dt: 0.02,
        start: Start::Paper,
    }
}

fn trial(seed: u64, rate: Option<f64>, diverged: bool) -> DecayTrial {
    DecayTrial {
        kind: DelayKind::Pattern(DelayPattern::Constant { tau: 125.0 }),
        seed,
        rate,
        envelope_rate: rate.unwrap_or(f64::NAN),
        diverged,
    }
}

fn kind() -> DelayKind {
    DelayKind::Adversary { every: 1 }
}

#[test]
fn theorem2_verdict_is_inconclusive_when_every_simulation_fails() {
    let results = (0..3).map(|s| (kind(), s, Err::<DecayTrial, _>("step size too large".to_string()))).collect();
    let batch = theorem2::Batch::from_results(setup(), results);
    assert!(batch.trials.is_empty());
    assert_eq!(batch.failed.len(), 3, "every failed run is kept");
    let mut e = theorem2::Evidence::default();
    e.record("case", &batch);
    assert_eq!(e.runs, 3);
    assert_inconclusive(&theorem2::verdict_from(&e), "failed runs: 3 of 3");
    let note = failed_runs_note(&e.failed, e.runs, "").expect("failed runs are shown in the section");
    assert!(note.starts_with("Failed runs: 3 of 3"), "{note}");
    assert!(note.contains("step size too large"), "the note says why: {note}");
    assert_eq!(failed_runs_note(&[], 3, ""), None);
}

#[test]
fn theorem2_diverged_and_nan_runs_are_counted_not_dropped_and_block_a_pass() {
    let results = vec![
        (kind(), 1, Ok(trial(1, Some(0.02), false))),
        (kind(), 2, Ok(trial(2, Some(f64::NEG_INFINITY), true))),
        (kind(), 3, Ok(trial(3, Some(f64::NAN), false))),
        (kind(), 4, Ok(trial(4, None, false))),
    ];
    let batch = theorem2::Batch::from_results::<String>(setup(), results);
    assert_eq!(batch.trials.len(), 1, "only the finite, converged run is a usable trial");
    let whys: Vec<&str> = batch.failed.iter().map(|f| f.why.as_str()).collect();
    assert_eq!(whys, ["diverged", "fitted rate is NaN", "no decay rate could be fitted"]);
    let mut e = theorem2::Evidence::default();
    e.record("case", &batch);
    assert_inconclusive(&theorem2::verdict_from(&e), "failed runs: 3 of 4");
}

#[test]
fn theorem2_verdict_is_inconclusive_when_the_certificate_search_fails() {
    let e = theorem2::Evidence {
        uncertified: vec!["circle N=4: the δ_max search failed: solver diverged".into()],
        ..Default::default()
    };
    assert_inconclusive(&theorem2::verdict_from(&e), "solver diverged");
}

#[test]
fn theorem2_verdict_is_inconclusive_when_nothing_was_simulated() {
    assert_inconclusive(&theorem2::verdict_from(&theorem2::Evidence::default()), "no simulation ran");
}

#[test]
fn theorem2_complete_evidence_without_a_slow_trial_is_verified() {
    let e = theorem2::Evidence { runs: 6, ..Default::default() };
    assert_eq!(theorem2::verdict_from(&e), Verdict::Verified);
}

#[test]
fn theorem2_counterexample_that_cannot_be_replayed_is_not_a_refutation() {
    let mut cx = Counterexample { description: "slow".into(), ..Default::default() };
    cx.parameters.insert("replay error".into(), "simulation error".into());
    let e = theorem2::Evidence { runs: 6, counterexample: Some(cx), ..Default::default() };
    assert_inconclusive(&theorem2::verdict_from(&e), "cannot be replayed (simulation error)");
}

#[test]
fn theorem2_replayable_counterexample_refutes_even_beside_failed_runs() {
    let e = theorem2::Evidence {
        runs: 6,
        failed: vec!["a run diverged".into()],
        counterexample: Some(replayable("rate 7e-3 < β")),
        ..Default::default()
    };
    assert_honest_refutation(&theorem2::verdict_from(&e), true);
}

fn complete_fuzz() -> fuzz::FuzzEvidence {
    fuzz::FuzzEvidence { planted_caught: true, runs: 60, ..Default::default() }
}

#[test]
fn fuzz_complete_evidence_without_a_counterexample_is_verified() {
    assert_eq!(fuzz::verdict_from(&complete_fuzz()), Verdict::Verified);
}

#[test]
fn fuzz_verdict_is_inconclusive_when_the_planted_bug_is_not_caught() {
    let e = fuzz::FuzzEvidence { planted_caught: false, ..complete_fuzz() };
    assert_inconclusive(&fuzz::verdict_from(&e), "planted bug");
}

#[test]
fn fuzz_verdict_is_inconclusive_when_frame_invariance_fails() {
    let e = fuzz::FuzzEvidence { invariance_broken: Some("largest relative gap 3e-2".into()), ..complete_fuzz() };
    assert_inconclusive(&fuzz::verdict_from(&e), "frame invariance failed");
}

#[test]
fn fuzz_adversary_below_beta_with_a_replay_is_refuted() {
    let e = fuzz::FuzzEvidence {
        counterexamples: vec![replayable("greedy adversary: decay rate 7.1e-3 1/s < β")],
        ..complete_fuzz()
    };
    assert_honest_refutation(&fuzz::verdict_from(&e), true);
}

#[test]
fn fuzz_counterexample_without_a_replay_is_inconclusive() {
    let e = fuzz::FuzzEvidence {
        counterexamples: vec![Counterexample { description: "slow".into(), ..Default::default() }],
        ..complete_fuzz()
    };
    assert_inconclusive(&fuzz::verdict_from(&e), "cannot be replayed");
}

#[test]
fn fuzz_verdict_is_inconclusive_when_runs_fail_or_nothing_ran() {
    let e = fuzz::FuzzEvidence { failed: vec!["adversary seed 3: no finite decay rate".into()], ..complete_fuzz() };
    assert_inconclusive(&fuzz::verdict_from(&e), "failed runs: 1 of 60");
    let note = failed_runs_note(&e.failed, e.runs as usize, "").expect("failed runs are shown in the section");
    assert!(note.contains("1 of 60") && note.contains("adversary seed 3"), "{note}");
    assert_eq!(failed_runs_note(&complete_fuzz().failed, 60, ""), None);
    let e = fuzz::FuzzEvidence { runs: 0, ..complete_fuzz() };
    assert_inconclusive(&fuzz::verdict_from(&e), "no simulation ran");
}

#[test]
fn figures_verdict_names_the_failed_search_instead_of_too_few_points() {
    let untested = [("δ_max decreasing in β", None), ("smaller δ_max at H/2", None)];
    let failures = vec!["designs versus β: LMI solver failed".to_string()];
    let v = figures::figures_verdict(&untested, &failures, None, 0.0);
    assert_inconclusive(&v, "a search failed: designs versus β: LMI solver failed");
    let tested = [("δ_max decreasing in β", Some(true))];
    assert_inconclusive(&figures::figures_verdict(&tested, &failures, Some(true), 0.0), "LMI solver failed");
    assert_eq!(figures::figures_verdict(&tested, &[], Some(true), 0.0), Verdict::Verified);
    assert_honest_refutation(&figures::figures_verdict(&[("same K at H/2", Some(false))], &[], Some(true), 0.0), false);
}

#[test]
fn algorithms_verdict_is_inconclusive_when_a_search_fails() {
    let refute = || Verdict::Refuted {
        counterexample: Counterexample { description: "stops early".into(), ..Default::default() },
    };
    let failures = vec!["Algorithm 1 (printed): infeasible".to_string()];
    assert_inconclusive(
        &algorithms::algorithms_verdict(f64::NAN, 124.7, &failures, refute),
        "Algorithm 1 (printed): infeasible",
    );
    let synthesis = vec!["Algorithm 2 (fast): no gain found".to_string()];
    assert_inconclusive(&algorithms::algorithms_verdict(124.7, 124.7, &synthesis, refute), "no gain found");
    assert_eq!(algorithms::algorithms_verdict(124.7, 124.7, &[], refute), Verdict::Verified);
    assert_honest_refutation(&algorithms::algorithms_verdict(99.0, 124.7, &[], refute), false);
}

#[test]
fn fuzz_quick_refutation_carries_a_description_and_a_replay_scenario() {
    let r = fuzz::check(Profile::Quick);
    assert_honest_refutation(&r.verdict, true);
}

fn circle_case(gain: f64, dt: f64) -> Case {
    Case { name: "circle N=4".into(), formation: Formation::circle(4, 6.0).unwrap(), gain, dt }
}

#[test]
fn theorem2_trials_keep_simulations_that_error_out() {
    let batch = theorem2::trials(&circle_case(5e-3, -1.0), 150.0, 50.0, 3, 1);
    assert_eq!(batch.runs(), 3, "no run vanishes");
    assert!(batch.trials.is_empty());
    assert!(batch.failed.iter().all(|f| f.why.starts_with("simulation error")), "{:?}", batch.failed);
    let mut e = theorem2::Evidence::default();
    e.record("circle N=4", &batch);
    assert_inconclusive(&theorem2::verdict_from(&e), "failed runs: 3 of 3");
}

#[test]
fn theorem2_trials_keep_simulations_that_diverge() {
    let batch = theorem2::trials(&circle_case(1e3, 0.02), 150.0, 50.0, 2, 1);
    assert_eq!(batch.runs(), 2, "no run vanishes");
    assert!(batch.failed.iter().any(|f| f.why == "diverged"), "{:?}", batch.failed);
    let mut e = theorem2::Evidence::default();
    e.record("circle N=4", &batch);
    assert!(!matches!(theorem2::verdict_from(&e), Verdict::Verified));
}

#[test]
fn fuzz_adversarial_search_keeps_simulations_that_error_out() {
    let cert = engine::Certified {
        formation: Formation::circle(4, 6.0).unwrap(),
        gain: 5e-3,
        beta: 0.01,
        delta: 50.0,
        gamma: 1.0,
        widen: 1.0,
        judged: engine::Judged::Paper,
    };
    let settings = engine::FuzzSettings { budget: 3, seed: 1, duration: 300.0, dt: -1.0, rate_tolerance: 2e-4 };
    let o = engine::adversarial_search(&cert, &settings, &mut |_| {});
    assert_eq!((o.runs, o.failed.len()), (3, 3), "every failed run is kept: {:?}", o.failed);
    assert!(o.worst.is_none(), "no run gave a rate, so there is no worst run");
    let e = fuzz::FuzzEvidence { failed: o.failed, runs: o.runs, ..complete_fuzz() };
    assert_inconclusive(&fuzz::verdict_from(&e), "failed runs: 3 of 3");
}

#[test]
fn lemma2_verdicts_are_inconclusive_when_nothing_was_run() {
    use pfc_verify::claims::lemma2::check::{identity_verdict, ode_verdict, Lemma2Findings};
    let empty = Lemma2Findings { runs: vec![], ode: vec![] };
    assert_inconclusive(&identity_verdict(&empty), "no run gave residuals");
    // Before: an empty ODE comparison gave the observed order NaN and a refutation.
    assert_inconclusive(&ode_verdict(&empty), "no observed order");
}

#[test]
fn lemma2_ode_verdict_is_inconclusive_when_an_integration_fails() {
    use pfc_verify::claims::lemma2::check::{ode_verdict, Lemma2Findings};
    use pfc_verify::claims::lemma2::ode::OdeComparison;
    use pfc_verify::claims::lemma2::AlphaReading;
    let ode = AlphaReading::BOTH
        .iter()
        .flat_map(|r| {
            [(0.04, 1e-3), (0.02, f64::NAN)].map(|(dt, deviation)| OdeComparison { reading: *r, dt, deviation })
        })
        .collect();
    assert_inconclusive(&ode_verdict(&Lemma2Findings { runs: vec![], ode }), "no observed order");
}

// ---------------------------------------------------------------------------------------------
// One mutation test per checker: a planted refutation, then a planted failure, must stay
// refuted (the verdict is decided once from all evidence: refuted > inconclusive > verified).
// Checkers that cannot refute their claim show that a planted failure is never verified.

fn planted() -> Counterexample {
    replayable("planted refutation")
}

fn assert_planted_refutation_stands(v: &Verdict) {
    match v.counterexample() {
        Some(_) => {}
        None => panic!("a later failure overwrote the planted refutation: {v:?}"),
    }
}

#[test]
fn theorem2_corrected_refutation_survives_a_later_failed_design_coverage_fuzz_and_replay() {
    use pfc_verify::claims::theorem2_corrected::{
        verdict, CaseResult, CorrectedDesign, CorrectedEvidence, Placement, RunCoverage,
    };
    use pfc_verify::evidence::envelope::EnvelopeTrial;
    use pfc_verify::evidence::trials::Start;
    let case = circle_case(5e-3, 0.05);
    let trial = |envelope| EnvelopeTrial {
        kind: kind(),
        start: Start::NearFormation,
        seed: 1,
        envelope,
        rate: Some(0.02),
        assumption: 1.5,
        rho_ratio: 0.5,
        diverged: false,
        j0: 1.0,
        assumption_failed_at: None,
        envelope_while_assumed: envelope,
    };
    let result = CaseResult {
        case,
        placement: Placement::FromZero,
        certified: pfc_verify::findings::Computed::Certified((10.0, 0.0, 10.0)),
        paper: None,
        ceiling: Ok(Some(20.0)),
        constant: Some((0.02, 0.0)),
        upper: Some(69.0),
        rigid_slower_than_beta: false,
        obstruction: None,
        trials: vec![trial(1.0), trial(1.5)],
        failures: vec![],
    };
    let evidence = CorrectedEvidence {
        results: vec![result],
        fuzzed: vec![],
        lemma2: Err(VerifyError::NothingCertified("replay failed".into())),
        designs: vec![CorrectedDesign {
            n: 4,
            beta: 0.01,
            tau_mean: Some(150.0),
            design: Err(VerifyError::NothingCertified("solver failed".into())),
        }],
        coverage: vec![RunCoverage {
            run: "Example 1".into(),
            n: 4,
            gain: 5e-3,
            interval: (120.0, 180.0),
            beta_max: Err(VerifyError::NothingCertified("solver failed".into())),
        }],
    };
    assert_planted_refutation_stands(&verdict(&evidence));
    let mut clean = evidence.clone();
    clean.results[0].trials.pop();
    assert_inconclusive(&verdict(&clean), "corrected synthesis failed");
}

#[test]
fn lemma1_refutation_survives_a_gain_that_could_not_be_computed() {
    use pfc_verify::claims::lemma1::{verdict, GainSample, IntegralFormCheck, Lemma1Findings, Lemma1Setup};
    let sample = |gain| GainSample { input: "step".into(), delay: "square".into(), gain };
    let findings = Lemma1Findings {
        integral: IntegralFormCheck { worst_relative_error: 1e-12, worst_case: String::new(), samples: 1 },
        samples: vec![sample(1.5), sample(f64::NAN)],
        singular: vec![],
        search: vec![0.9],
        gaps: vec![],
    };
    let setup = Lemma1Setup::for_profile(Profile::Quick);
    assert_planted_refutation_stands(&verdict(&setup, &findings));
    let failed = Lemma1Findings { samples: vec![sample(0.5), sample(f64::NAN)], ..findings };
    assert_inconclusive(&verdict(&setup, &failed), "not finite");
}

#[test]
fn lemma2_gain_refutation_survives_a_failed_ode_comparison() {
    use pfc_verify::claims::lemma2::check::{verdict, Lemma2Findings, RunFindings};
    use pfc_verify::claims::lemma2::gain::{AgentSums, GainStudy};
    use pfc_verify::claims::lemma2::ode::OdeComparison;
    use pfc_verify::claims::lemma2::run::RunSpec;
    use pfc_verify::claims::lemma2::signals::Residuals;
    use pfc_verify::claims::lemma2::AlphaReading;
    use pfc_verify::evidence::replay::run_scenario;
    let spec = RunSpec {
        n: 3,
        radius: 6.0,
        gain: 5e-3,
        tau_lo: 1.0,
        tau_hi: 2.0,
        seed: 1,
        dwell: 1.0,
        duration: 4.0,
        dt: 0.5,
    };
    let run = run_scenario(&spec.scenario()).unwrap();
    // ‖ρ‖² = 9 against ‖ξ‖² = 1 for every agent: ratio 3 at an admissible H.
    let sums = AgentSums { rho: 9.0, xi_gram: [[1.0, 0.0], [0.0, 1.0]], pointwise_violations: 1 };
    let study = |reading| GainStudy {
        reading,
        h: 10.0,
        agents: vec![sums; 3],
        frames: vec![0.0; 3],
        steps: 1,
        alignment: vec![(100.0, 0.0)],
    };
    let residuals = Residuals { artstein: 0.0, control: 0.0, model: 0.0, xi: 0.0, alpha_record: 0.0 };
    let found = RunFindings {
        label: "planted".into(),
        run,
        h: 10.0,
        residuals: AlphaReading::BOTH.iter().map(|r| (*r, residuals)).collect(),
        gains: AlphaReading::BOTH.iter().map(|r| study(*r)).collect(),
    };
    let ode = AlphaReading::BOTH
        .iter()
        .flat_map(|r| {
            [(0.04, 1e-3), (0.02, f64::NAN)].map(|(dt, deviation)| OdeComparison { reading: *r, dt, deviation })
        })
        .collect();
    assert_planted_refutation_stands(&verdict(&Lemma2Findings { runs: vec![found], ode }));
}

#[test]
fn theorem2_refutation_survives_failed_runs_and_an_uncertified_case() {
    let e = theorem2::Evidence {
        uncertified: vec!["twelve: the δ_max search failed".into()],
        runs: 6,
        failed: vec!["a run diverged".into()],
        counterexample: Some(planted()),
    };
    assert_planted_refutation_stands(&theorem2::verdict_from(&e));
}

#[test]
fn corollary1_certificate_below_beta_over_n_survives_failed_searches() {
    use pfc_verify::claims::corollary1::{verdict, BelowEvidence, BelowRow, Corollary1Evidence, GridRow, ProofRow};
    let below = |contradicted| BelowRow {
        formation: "circle N=4".into(),
        factor: 1.0,
        k: 2.5e-3,
        n: 4,
        solver: BelowEvidence { contradicted, dual_proven: true, solve_failed: false, label: "planted".into() },
    };
    let e = Corollary1Evidence {
        proofs: vec![ProofRow {
            formation: "circle N=4".into(),
            factor: 1.01,
            mu: 1.0,
            w1: 1.0,
            at_zero: false,
            star: 0.0,
        }],
        grid: vec![GridRow {
            formation: "circle N=4".into(),
            factor: 2.0,
            k: 5e-3,
            search: Err(pfc_analysis::AnalysisError::Solver("solver failed".into())),
        }],
        below: vec![below(true)],
    };
    assert_planted_refutation_stands(&verdict(&e));
    let failed = Corollary1Evidence { below: vec![below(false)], ..e };
    assert_inconclusive(&verdict(&failed), "solver failed");
}

#[test]
fn fuzz_replayable_counterexample_survives_a_missed_planted_bug_and_failed_runs() {
    let e = fuzz::FuzzEvidence {
        planted_caught: false,
        invariance_broken: Some("gap 1e-2".into()),
        counterexamples: vec![planted()],
        failed: vec!["seed 3: no finite decay rate".into()],
        runs: 60,
    };
    assert_planted_refutation_stands(&fuzz::verdict_from(&e));
}

#[test]
fn designs_cannot_be_refuted_and_a_failed_synthesis_is_never_verified() {
    assert_eq!(designs::gains_verdict(&[], 5, 0.04), Verdict::Verified);
    assert_inconclusive(&designs::gains_verdict(&["N = 6: solver failed".into()], 5, 0.04), "synthesis failed");
    assert_inconclusive(&designs::gains_verdict(&[], 0, 0.0), "no design");
    assert_inconclusive(&designs::gains_verdict(&[], 5, f64::NAN), "differs");
}

#[test]
fn algorithms_refutation_survives_a_failed_synthesis() {
    let refute = || Verdict::Refuted { counterexample: planted() };
    let failures = vec!["Algorithm 2 (printed): solver failed".to_string()];
    assert_planted_refutation_stands(&algorithms::algorithms_verdict(99.0, 124.7, &failures, refute));
}

#[test]
fn figures_refutation_survives_a_failed_search_and_an_untested_trend() {
    let checks = [("same K at H/2", Some(false)), ("δ_max decreasing in β", None)];
    let failures = vec!["Fig. 3, N = 6: solver failed".to_string()];
    assert_planted_refutation_stands(&figures::figures_verdict(&checks, &failures, None, 0.0));
}

#[test]
fn cperp_refutation_survives_a_failed_closed_loop_run() {
    use pfc_verify::claims::cperp::perp_verdict;
    let failed = vec!["the closed-loop run with the printed sign failed".to_string()];
    assert_planted_refutation_stands(&perp_verdict(3.1, 1e-9, planted(), &failed));
    assert_inconclusive(&perp_verdict(1e-9, 1e-9, planted(), &failed), "printed sign failed");
    assert_eq!(perp_verdict(1e-9, 1e-9, planted(), &[]), Verdict::Verified);
}

/// The kinds come from the evidence: a printed sign that fails while the corrected one passes is
/// a typo (false as printed, true corrected); if the corrected sign fails too it stays false.
#[test]
fn cperp_is_a_typo_only_when_the_corrected_sign_passes_the_same_check() {
    use pfc_verify::claims::cperp::perp_verdict;
    let typo = perp_verdict(3.1, 1e-9, planted(), &[]);
    assert!(matches!(&typo, Verdict::Corrected { correction, .. } if correction.contains("[−c^y, c^x]")), "{typo:?}");
    assert!(matches!(perp_verdict(3.1, 0.5, planted(), &[]), Verdict::Refuted { .. }));
}

/// Assumption 1 holds as stated (for some H > 0) while its minimum stays positive, and only
/// the default H fails; a sum that reaches zero refutes the claim itself.
#[test]
fn assumption1_holds_as_stated_with_a_positive_minimum_and_is_false_at_zero() {
    use pfc_verify::claims::assumption1::assumption1_verdict;
    let v = assumption1_verdict(0.0361, planted(), &[]);
    assert!(matches!(&v, Verdict::Stricter { holds, .. } if holds.contains("3.6e-2 H₀")), "{v:?}");
    assert!(matches!(assumption1_verdict(0.0, planted(), &[]), Verdict::Refuted { .. }));
    assert_eq!(assumption1_verdict(1.2, planted(), &[]), Verdict::Verified);
}

/// γ = 0's 150 s is a rounding only when every delay tried above π/(2β) was unstable.
#[test]
fn gamma0_threshold_is_a_rounding_only_with_every_delay_above_pi_over_2beta_unstable() {
    use pfc_verify::claims::gamma0::unstable_verdict;
    let v = unstable_verdict(Some(planted()), &[], Some(157.08));
    assert!(matches!(&v, Verdict::Corrected { correction, .. } if correction.contains("157.1")), "{v:?}");
    assert!(matches!(unstable_verdict(Some(planted()), &[], None), Verdict::Refuted { .. }));
}

#[test]
fn assumption1_refutation_survives_a_failed_run() {
    use pfc_verify::claims::assumption1::assumption1_verdict;
    let failed = vec!["example1-n6-gamma1: diverged".to_string()];
    assert_planted_refutation_stands(&assumption1_verdict(0.04, planted(), &failed));
    assert_inconclusive(&assumption1_verdict(f64::INFINITY, planted(), &failed), "no run was measured");
}

#[test]
fn gamma0_unstable_refutation_survives_a_failed_root_search() {
    use pfc_verify::claims::gamma0::unstable_verdict;
    let failed = vec!["N = 8, τ = 158 s: Newton's method found no root".to_string()];
    assert_planted_refutation_stands(&unstable_verdict(Some(planted()), &failed, None));
    assert_inconclusive(&unstable_verdict(None, &failed, None), "no root");
}

#[test]
fn gamma0_slow_cannot_be_refuted_and_a_failed_root_search_is_never_verified() {
    use pfc_verify::claims::gamma0::slow_verdict;
    use pfc_verify::evidence::roots::NoRootFound;
    let missing = Err(NoRootFound { loop_: "s + a e^(−sτ)".into() });
    assert_inconclusive(&slow_verdict(&[(120.0, Ok(8e-3)), (150.0, missing)]), "no characteristic root");
    assert_inconclusive(&slow_verdict(&[(120.0, Ok(0.02))]), "reaches rate");
    assert_eq!(slow_verdict(&[(120.0, Ok(8e-3))]), Verdict::Verified);
}

#[test]
fn section6_cannot_be_refuted_and_a_failed_run_is_never_verified() {
    use pfc_verify::claims::section6::examples_verdict;
    assert_inconclusive(
        &examples_verdict(&["example2-k10e-3-gamma0: diverged".into()], 12, 14, 14),
        "1 of 12 runs failed",
    );
    assert_inconclusive(&examples_verdict(&[], 12, 12, 14), "12 of 14");
    assert_eq!(examples_verdict(&[], 12, 14, 14), Verdict::Verified);
}
