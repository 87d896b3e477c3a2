use pfc_models::controller::PerpConvention;
use pfc_verify::claims::assumption1::check_assumption1;
use pfc_verify::claims::cperp::{check_perp_sign, worst_alpha_error};
use pfc_verify::Profile;

fn rounded(r: &pfc_verify::ClaimReport) -> String {
    let mut out = format!("{}: {}\n", r.id, r.verdict.label());
    for q in &r.quantities {
        out.push_str(&format!("{} = {}\n", q.label, q.value));
    }
    out
}

#[test]
fn printed_perp_sign_is_refuted_and_corrected_sign_minimises_j() {
    let r = check_perp_sign(Profile::Quick);
    insta::assert_snapshot!(rounded(&r));
    assert_eq!(r.verdict.label(), "false as printed, true corrected");
}

#[test]
fn corrected_sign_error_is_at_search_precision() {
    let (err, _, _) = worst_alpha_error(PerpConvention::Corrected, 10);
    assert!(err < 1e-6, "{err}");
}

#[test]
fn assumption1_with_default_h_is_checked_along_section6_runs() {
    let r = check_assumption1(Profile::Quick);
    let rows: Vec<String> = r.tables[0].rows.iter().map(|row| row.join(" ")).collect();
    insta::assert_snapshot!(format!("{}{}\n{}", rounded(&r), r.key_number, rows.join("\n")));
}
