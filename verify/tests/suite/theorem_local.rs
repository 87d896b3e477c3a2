//! The Theorem N claim (verify/src/claims/theorem_local.rs) on the quick profile, and planted
//! errors it must catch: a certificate above the proven upper end, a raised β in the runs'
//! envelope, a rate judged above the one the loop has.

use pfc_verify::claims::theorem_local::{report, rows, trials, Row, Trial};
use pfc_verify::{Profile, Verdict};

fn evidence() -> (Vec<Row>, Vec<Trial>) {
    let rows = rows(Profile::Quick, &[]);
    let trials = trials(Profile::Quick, &rows);
    (rows, trials)
}

#[test]
fn theorem_n_holds_on_the_quick_profile_with_a_region_and_rate_at_least_beta() {
    let (rows, trials) = evidence();
    let c = report(Profile::Quick, &rows, &trials, &[]);
    assert!(matches!(c.verdict, Verdict::Verified), "{:?}\n{}", c.verdict, c.key_number);
    assert!(rows.iter().all(|r| r.region.as_ref().is_some_and(|g| g.as_ref().is_ok_and(|g| g.radius > 0.0))));
    for t in &trials {
        let (env, rate) = t.outcome.clone().unwrap();
        assert!(env <= t.j_constant && rate.unwrap() >= 0.95 * t.beta, "{t:?}");
    }
}

#[test]
fn theorem_n_refutes_a_certificate_above_the_upper_end_and_a_run_that_leaves_its_bound() {
    let (rows, trials) = evidence();
    let mut widened = rows.clone();
    widened[0].upper = Some(0.5 * (widened[0].certificate.as_ref().unwrap().tau_hi));
    assert!(matches!(report(Profile::Quick, &widened, &trials, &[]).verdict, Verdict::Refuted { .. }));
    let mut raised = trials.clone();
    raised[0].j_constant = 0.5;
    assert!(matches!(report(Profile::Quick, &rows, &raised, &[]).verdict, Verdict::Refuted { .. }));
    let mut faster = trials.clone();
    let rate = faster[0].outcome.as_ref().unwrap().1.unwrap();
    faster[0].beta = 1.2 * rate;
    assert!(matches!(report(Profile::Quick, &rows, &faster, &[]).verdict, Verdict::Refuted { .. }));
}
