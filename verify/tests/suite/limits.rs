//! What (6) can reach (docs/limits.md) and Theorem L (docs/theorem-l.md), through the checkers
//! of the report's "limits" and "theorem-l" sections and the evidence they share.

use pfc_analysis::limits::upper::DeltaUpper;
use pfc_analysis::theorems::Corrected;
use pfc_verify::claims::limits::over_gains;
use pfc_verify::claims::theorem2_corrected::{certified, Placement};
use pfc_verify::claims::theorem_l::{linearised_trials, theorem_l_report};
use pfc_verify::evidence::linear::{case_bounds, rate_curve, Linearised};
use pfc_verify::verdict::Verdict;
use pfc_verify::Profile;

#[test]
fn limits_no_gain_reaches_the_papers_target_and_the_replay_leaves_the_envelope() {
    let over = over_gains();
    let cover = over.cover.as_ref().expect("a proof over all gains");
    assert!(over.cover_check.is_ok(), "{:?}", over.cover_check);
    assert!(cover.bound < 0.01 && cover.bound >= over.estimate, "bound {} estimate {}", cover.bound, over.estimate);
    let (o, replay) =
        over.replay.as_ref().ok().and_then(Option::as_ref).expect("an obstruction at the paper's N = 4 gain");
    assert!(o.refutes(0.01));
    let replay = replay.as_ref().expect("the replay ran");
    let seen = replay.seen.expect("J leaves e^(-2βt)J(0) in the replay");
    assert!(seen <= replay.duration, "{seen} {}", replay.duration);
}

#[test]
fn limits_brackets_are_ordered_over_the_quick_cases() {
    for b in case_bounds(Profile::Quick) {
        let upper = b.upper.as_ref().expect("the upper-end search ran");
        let equal = b.equal.as_ref().expect("the equal-delay search ran");
        let (Some(u), Some(e)) = (upper.delta(), equal.delta()) else { panic!("both ends found for {}", b.case.name) };
        assert!(u <= e * (1.0 + 1e-9), "per-pair patterns include equal ones: {u} > {e}");
        if let Some(cert) = b.linearised.certificate() {
            assert!(cert.tau_hi - cert.tau_lo <= u, "Theorem L above the proven upper end at {:?}", b.placement);
        }
        let theorem2 = certified(&b.case.formation, b.case.gain, b.placement, &Corrected).unwrap();
        if let Some((d, _, _)) = theorem2 {
            assert!(d <= u, "Theorem 2′ above the proven upper end at {:?}: {d} > {u}", b.placement);
        }
        if b.placement == Placement::Mean(150.0) {
            assert!(matches!(upper, DeltaUpper::Refuted { rigid_slower_than_beta: true, .. }));
            assert!(
                matches!(b.linearised, Linearised::NoneCertified),
                "nothing certified where the rigid mode is slower than β"
            );
        }
    }
}

#[test]
fn theorem_l_quick_claim_is_verified_with_trials_inside_its_envelope() {
    let brackets = case_bounds(Profile::Quick);
    let trials = linearised_trials(Profile::Quick, &brackets);
    assert!(!trials.is_empty());
    assert!(trials.iter().all(|t| t.envelope.as_ref().is_ok_and(|e| *e <= t.constant)));
    let rates = rate_curve(Profile::Quick);
    assert!(rates.iter().all(|r| match (r.linearised(), r.unreachable_above()) {
        (Some(l), Some(u)) => l <= u,
        _ => true,
    }));
    let c = theorem_l_report(Profile::Quick, &brackets, &trials, &rates);
    assert_eq!(c.verdict, Verdict::Verified, "{:?}", c.verdict);
}

#[test]
fn theorem_l_claim_refutes_a_certificate_above_a_planted_upper_end() {
    let mut brackets = case_bounds(Profile::Quick);
    let b = brackets.iter_mut().find(|b| b.linearised.certificate().is_some()).expect("a certificate");
    let Ok(DeltaUpper::Refuted { obstruction, .. }) = b.upper.clone() else { panic!("an upper end") };
    b.upper =
        Ok(DeltaUpper::Refuted { delta: 1.0, clear_below: Some(0.5), rigid_slower_than_beta: false, obstruction });
    let c = theorem_l_report(Profile::Quick, &brackets, &[], &[]);
    assert!(
        matches!(&c.verdict, Verdict::Refuted { counterexample } if counterexample.description.contains("above the proven upper end"))
    );
}
