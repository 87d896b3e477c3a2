//! Theorem 2′'s LMI: solves, certificates, and the role of the weighted gains.

use pfc_analysis::lmi::decomposition::LmiSystem;
use pfc_analysis::lmi::theorem2::decide;
use pfc_analysis::lmi::units::Units;
use pfc_analysis::{lmi_settings, Formulation, LmiData, Theorem};
use pfc_models::Formation;

fn data(delta: f64, tau_lo: f64) -> LmiData {
    let f = Formation::circle(4, 6.0).unwrap();
    let h = f.assumption1_sum_at_target();
    LmiData::new(f, 5e-3, 0.01, delta, h).unwrap().with_theorem(Theorem::Corrected, tau_lo).unwrap()
}

/// The solver's margin at δ with the given gains (scaled problem).
fn margin(d: &LmiData, gains: Option<(f64, f64)>) -> f64 {
    let units = Units::natural(d);
    let scaled = units.scale(d).unwrap();
    let sys = match gains {
        Some(g) => LmiSystem::build_with_gains(&scaled, Formulation::Decomposed, g).unwrap(),
        None => LmiSystem::build(&scaled, Formulation::Decomposed).unwrap(),
    };
    let out = sys.to_sdp().solve(&lmi_settings());
    out.x().map_or(f64::NEG_INFINITY, |x| x[sys.vars.margin.0])
}

/// The largest δ on [0, δ] (τ_lo = 0) with a positive solver margin, by bisection.
fn solver_delta(gains: Option<(f64, f64)>) -> f64 {
    let (mut lo, mut hi) = (1.0f64, 400.0f64);
    while hi / lo > 1.01 {
        let mid = (lo * hi).sqrt();
        if margin(&data(mid, 0.0), gains) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[test]
fn decomposed_and_full_corrected_formulations_agree_and_certify_rigorously() {
    let d = data(20.0, 0.0);
    let decomposed = decide(&d, Formulation::Decomposed, &lmi_settings()).unwrap();
    let full = decide(&d, Formulation::Full, &lmi_settings()).unwrap();
    assert!(decomposed.is_proven_feasible() && full.is_proven_feasible(), "{decomposed:?} {full:?}");
    let cert = decomposed.certificate().cloned().unwrap();
    assert_eq!(cert.theorem, Theorem::Corrected);
    assert_eq!(cert.multipliers.s_lambda.len(), 12);
    let beyond = data(40.0, 0.0);
    assert!(!decide(&beyond, Formulation::Decomposed, &lmi_settings()).unwrap().is_proven_feasible());
    assert!(!decide(&beyond, Formulation::Full, &lmi_settings()).unwrap().is_proven_feasible());
}

/// Dropping the weighting (g_ω = g_λ = 1) lets the solver claim a longer interval than the
/// true gains allow: the weighting is what the proof needs, and it costs δ.
#[test]
fn unit_gains_claim_more_than_the_weighted_condition() {
    let weighted = solver_delta(None);
    let unit = solver_delta(Some((1.0, 1.0)));
    assert!(unit > 1.1 * weighted, "g = 1: {unit} s vs weighted {weighted} s");
    // and that claim is not a certificate: the rigorous check uses the true gains
    assert!(!decide(&data(unit * 0.99, 0.0), Formulation::Decomposed, &lmi_settings()).unwrap().is_proven_feasible());
}
