use pfc_verify::claims::gamma0::check_uncompensated;
use pfc_verify::claims::section6::check_examples;
use pfc_verify::Profile;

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
    let pfc_verify::Findings::Section6 { statements_checked, statements_reproduced, .. } = r.findings else {
        panic!("no Section 6 findings")
    };
    assert_eq!(statements_checked, 14);
    assert!(statements_reproduced >= 11, "{statements_reproduced}");
}
