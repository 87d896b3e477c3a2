//! Mutation tests of the verdict layer: inject failed solves, failed, diverging and NaN
//! simulations, and empty searches into each checker's verdict function, and check that none
//! of them can come out *verified*, and that every refutation carries a counterexample that
//! says what failed (and, for a simulation, a scenario that replays it).

use pfc_models::{DelayBounds, DelayPattern, Formation};
use pfc_verify::decay::{DecayTrial, DelayKind, TrialSetup};
use pfc_verify::{design, fuzz, theorem2, Counterexample, Profile, Verdict};

fn assert_inconclusive(v: &Verdict, reason: &str) {
    match v {
        Verdict::Inconclusive { why } => assert!(why.contains(reason), "reason {why:?} does not mention {reason:?}"),
        other => panic!("expected inconclusive ({reason}), got {other:?}"),
    }
}

/// A refuted verdict must say what failed; `simulation` also demands a replay scenario.
fn assert_honest_refutation(v: &Verdict, simulation: bool) {
    let Verdict::Refuted { counterexample } = v else { panic!("expected refuted, got {v:?}") };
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
    let note = theorem2::failed_runs_note(&e).expect("failed runs are shown in the section");
    assert!(note.starts_with("Failed runs: 3 of 3"), "{note}");
    assert!(note.contains("step size too large"), "the note says why: {note}");
    assert_eq!(theorem2::failed_runs_note(&theorem2::Evidence { runs: 3, ..Default::default() }), None);
}

#[test]
fn theorem2_diverged_and_nan_runs_are_counted_not_dropped_and_block_a_pass() {
    let results = vec![
        (kind(), 1, Ok(trial(1, Some(0.02), false))),
        (kind(), 2, Ok(trial(2, Some(f64::NEG_INFINITY), true))),
        (kind(), 3, Ok(trial(3, Some(f64::NAN), false))),
        (kind(), 4, Ok(trial(4, None, false))),
    ];
    let batch = theorem2::Batch::from_results(setup(), results);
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
    // Even a replayable counterexample is not trusted from a checker that misses planted bugs.
    let e = fuzz::FuzzEvidence { planted_caught: false, counterexamples: vec![replayable("slow")], ..complete_fuzz() };
    assert_inconclusive(&fuzz::verdict_from(&e), "NOT caught");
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
    let note = fuzz::failed_runs_note(&e).expect("failed runs are shown in the section");
    assert!(note.contains("1 of 60") && note.contains("adversary seed 3"), "{note}");
    assert_eq!(fuzz::failed_runs_note(&complete_fuzz()), None);
    let e = fuzz::FuzzEvidence { runs: 0, ..complete_fuzz() };
    assert_inconclusive(&fuzz::verdict_from(&e), "no simulation ran");
}

#[test]
fn figures_verdict_names_the_failed_search_instead_of_too_few_points() {
    let untested = [("δ_max decreasing in β", None), ("smaller δ_max at H/2", None)];
    let failures = vec!["designs versus β: LMI solver failed".to_string()];
    let v = design::figures_verdict(&untested, &failures, None, 0.0);
    assert_inconclusive(&v, "a search failed: designs versus β: LMI solver failed");
    let tested = [("δ_max decreasing in β", Some(true))];
    assert_inconclusive(&design::figures_verdict(&tested, &failures, Some(true), 0.0), "LMI solver failed");
    assert_eq!(design::figures_verdict(&tested, &[], Some(true), 0.0), Verdict::Verified);
    assert_honest_refutation(&design::figures_verdict(&[("same K at H/2", Some(false))], &[], Some(true), 0.0), false);
}

#[test]
fn algorithms_verdict_is_inconclusive_when_a_search_fails() {
    let refute = || Verdict::Refuted {
        counterexample: Counterexample { description: "stops early".into(), ..Default::default() },
    };
    let failures = vec!["Algorithm 1 (printed): infeasible".to_string()];
    assert_inconclusive(
        &design::algorithms_verdict(f64::NAN, 124.7, &failures, refute),
        "Algorithm 1 (printed): infeasible",
    );
    let synthesis = vec!["Algorithm 2 (fast): no gain found".to_string()];
    assert_inconclusive(&design::algorithms_verdict(124.7, 124.7, &synthesis, refute), "no gain found");
    assert_eq!(design::algorithms_verdict(124.7, 124.7, &[], refute), Verdict::Verified);
    assert_honest_refutation(&design::algorithms_verdict(99.0, 124.7, &[], refute), false);
}

#[test]
fn fuzz_quick_refutation_carries_a_description_and_a_replay_scenario() {
    let r = fuzz::check(Profile::Quick);
    assert_honest_refutation(&r.verdict, true);
}

fn circle_case(gain: f64, dt: f64) -> theorem2::Case {
    theorem2::Case { name: "circle N=4", formation: Formation::circle(4, 6.0).unwrap(), gain, dt }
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
    let cert = fuzz::Certified {
        formation: Formation::circle(4, 6.0).unwrap(),
        gain: 5e-3,
        beta: 0.01,
        delta: 50.0,
        gamma: 1.0,
        widen: 1.0,
        tau_lo: None,
    };
    let settings = fuzz::FuzzSettings { budget: 3, seed: 1, duration: 300.0, dt: -1.0, rate_tolerance: 2e-4 };
    let o = fuzz::adversarial_search(&cert, &settings, &mut |_| {});
    assert_eq!((o.runs, o.failed.len()), (3, 3), "every failed run is kept: {:?}", o.failed);
    assert!(o.worst.is_none(), "no run gave a rate, so there is no worst run");
    let e = fuzz::FuzzEvidence { failed: o.failed, runs: o.runs, ..complete_fuzz() };
    assert_inconclusive(&fuzz::verdict_from(&e), "failed runs: 3 of 3");
}

#[test]
fn lemma2_verdicts_are_inconclusive_when_nothing_was_run() {
    use pfc_verify::lemma2::check::{identity_verdict, ode_verdict, Lemma2Findings};
    let empty = Lemma2Findings { runs: vec![], ode: vec![] };
    assert_inconclusive(&identity_verdict(&empty), "no run gave residuals");
    // Before: an empty ODE comparison gave the observed order NaN and a refutation.
    assert_inconclusive(&ode_verdict(&empty), "no observed order");
}

#[test]
fn lemma2_ode_verdict_is_inconclusive_when_an_integration_fails() {
    use pfc_verify::lemma2::check::{ode_verdict, Lemma2Findings};
    use pfc_verify::lemma2::ode::OdeComparison;
    use pfc_verify::lemma2::AlphaReading;
    let ode = AlphaReading::BOTH
        .iter()
        .flat_map(|r| {
            [(0.04, 1e-3), (0.02, f64::NAN)].map(|(dt, deviation)| OdeComparison { reading: *r, dt, deviation })
        })
        .collect();
    assert_inconclusive(&ode_verdict(&Lemma2Findings { runs: vec![], ode }), "no observed order");
}
