use pfc_models::{DelayBounds, DelayPattern, Formation};
use pfc_verify::claims::theorem2::check;
use pfc_verify::evidence::roots::Quasipolynomial;
use pfc_verify::evidence::trials::{DelayKind, Start, TrialSetup};
use pfc_verify::{Profile, Verdict};

#[test]
fn characteristic_roots_predict_the_simulated_decay_at_the_lower_bound() {
    let (lo, hi) = (125.0, 175.0);
    let setup = TrialSetup {
        formation: Formation::circle(4, 6.0).unwrap(),
        gain: 5e-3,
        gamma: 1.0,
        bounds: DelayBounds::new(lo, hi).unwrap(),
        duration: 1500.0,
        dt: 0.02,
        start: Start::Paper,
    };
    let (trial, _) = setup.decay_trial(&DelayKind::Pattern(DelayPattern::Constant { tau: lo }), 3, false).unwrap();
    let simulated = trial.rate.unwrap();
    let root = Quasipolynomial::predictor(0.02, lo, lo, hi).decay_rate().unwrap();
    assert!((simulated - root).abs() < 0.1 * root, "simulated {simulated} vs root {root}");
    assert!(root < 0.01, "this constant pattern decays slower than β = 0.01: {root}");
}

#[test]
fn theorem2_quick_check_reports_a_counterexample_or_a_budgeted_pass() {
    let r = check(Profile::Quick);
    insta::assert_snapshot!(format!("{}: {}", r.verdict.label(), r.key_number));
    if let Verdict::Refuted { counterexample } = &r.verdict {
        assert!(!counterexample.description.is_empty(), "a refutation says what failed");
        assert!(counterexample.scenario.is_some(), "a simulated refutation replays: {counterexample:?}");
    }
}
