use pfc_verify::section6::{check_examples, check_uncompensated, constant_delay_rate, rightmost_root};
use pfc_verify::Profile;

#[test]
fn characteristic_roots_match_the_known_limits() {
    // stability boundary aτ = π/2: a purely imaginary pair at ω = a
    let tau = 100.0;
    let a = std::f64::consts::FRAC_PI_2 / tau;
    let s = rightmost_root(a, tau);
    assert!(s.re.abs() < 1e-12 && (s.im - a).abs() < 1e-12, "{s}");
    // double real root s = −1/τ at aτ = 1/e: the fastest decay any gain reaches
    assert!((constant_delay_rate((-1.0f64).exp() / tau, tau) - 1.0 / tau).abs() < 1e-6);
    // no delay: rate a
    assert!((constant_delay_rate(0.02, 1e-9) - 0.02).abs() < 1e-9);
}

#[test]
fn uncompensated_claims_have_the_expected_verdicts() {
    let r = check_uncompensated(Profile::Quick);
    let summary: Vec<String> =
        r.iter().map(|c| format!("{}: {} ({})", c.id, c.verdict.label(), c.key_number)).collect();
    insta::assert_snapshot!(summary.join("\n"));
}

#[test]
fn section6_runs_are_classified_as_snapshotted() {
    let r = check_examples(Profile::Quick);
    let rows: Vec<String> = r.tables[0].rows.iter().map(|row| format!("{} {} {}", row[0], row[3], row[6])).collect();
    insta::assert_snapshot!(format!("{}\n{}", r.verdict.label(), rows.join("\n")));
    let pfc_verify::Findings::Section6 { statements_checked, statements_reproduced } = r.findings else {
        panic!("no Section 6 findings")
    };
    assert_eq!(statements_checked, 14);
    assert!(statements_reproduced >= 11, "{statements_reproduced}");
}
