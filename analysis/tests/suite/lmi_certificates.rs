//! Certificates of the decomposed system pass the rigorous check against the printed Ω of
//! (27) at N = 4, 8 and 12; altered certificates fail it; malformed ones are typed errors.

use pfc_analysis::lmi::theorem2::{certify, decide};
use pfc_analysis::{certify_json, lmi_settings, AnalysisError, Certificate, DesignProblem, Formulation};
use pfc_models::Formation;

const BETA: f64 = 0.01;

/// A certificate from the decomposed system at K = 2β/N, δ = 40 s (δ_max ≈ 50 s there).
fn certificate(formation: Formation) -> Certificate {
    let k = 2.0 * BETA / formation.n() as f64;
    let p = DesignProblem::paper(formation, BETA, None).unwrap();
    let d = decide(&p.at(k, 40.0).unwrap().unwrap(), Formulation::Decomposed, &lmi_settings()).unwrap();
    assert!(d.is_proven_feasible(), "N = {}: {d:?}", p.formation.n());
    d.certificate().cloned().unwrap()
}

#[test]
fn decomposed_certificates_pass_the_rigorous_check_at_n4_n8_n12() {
    for formation in [Formation::circle(4, 6.0).unwrap(), Formation::circle(8, 6.0).unwrap(), Formation::twelve()] {
        let n = formation.n();
        let cert = certificate(formation);
        let report = certify_json(&cert.to_json()).unwrap();
        let (margin, needed) = (report.check.margin.unwrap(), report.check.needed.unwrap());
        assert!(report.check.rigorous, "N = {n}: {report:?}");
        assert!(margin > 1e3 * needed, "N = {n}: margin {margin:e} too close to the proof's resolution {needed:e}");
    }
}

#[test]
fn altered_certificates_fail_the_check() {
    let cert = certificate(Formation::circle(4, 6.0).unwrap());
    assert!(certify(&cert, false).unwrap().rigorous);
    // Theorem 2 needs µ > 0
    let mut c = cert.clone();
    c.multipliers.mu = -c.multipliers.mu;
    assert!(!certify(&c, false).unwrap().rigorous);
    // the same multipliers do not certify twice the delay interval
    let mut c = cert.clone();
    c.delta *= 2.0;
    c.tau_hi = c.tau_lo + c.delta;
    assert!(!certify(&c, true).unwrap().rigorous);
    // nor a gain at β/N, where the (1,1) block of the Schur complement is positive definite
    let mut c = cert.clone();
    c.k = BETA / 4.0;
    assert!(!certify(&c, false).unwrap().rigorous);
}

#[test]
fn malformed_certificate_files_are_errors_that_name_the_problem() {
    let cert = certificate(Formation::circle(4, 6.0).unwrap());
    let json = cert.to_json();
    let missing = json.replacen("\"mu\"", "\"nu\"", 1);
    assert!(matches!(certify_json(&missing), Err(AnalysisError::Certificate(m)) if m.contains("\"nu\"")));
    let without_mu = json.replacen("\"mu\"", "\"S_lambda\"", 1);
    assert!(certify_json(&without_mu).is_err());
    let mut short = cert.clone();
    short.multipliers.s.pop();
    assert!(matches!(certify_json(&short.to_json()), Err(AnalysisError::Certificate(m)) if m.contains("S")));
    let mut negative = cert.clone();
    negative.delta = -1.0;
    assert_eq!(certify_json(&negative.to_json()).unwrap_err(), AnalysisError::DelayInterval(-1.0));
    let mut lonely = cert;
    lonely.n = 1;
    lonely.points.truncate(1);
    assert!(matches!(certify_json(&lonely.to_json()), Err(AnalysisError::Model(_))));
    assert!(certify_json("{").is_err());
}
