//! Properties of Theorem 2's LMI (decomposed system, every verdict rigorously checked):
//! the gain bound K > β/N, Corollary 1, monotonicity in δ, and the time-scaling law.

use pfc_analysis::lmi::theorem2::decide;
use pfc_analysis::{lmi_settings, max_delay, AnalysisError, DesignProblem, Formulation, SearchOptions};
use pfc_models::Formation;

const BETA: f64 = 0.01;

fn circle(n: usize, beta: f64) -> DesignProblem {
    DesignProblem::paper(Formation::circle(n, 6.0).unwrap(), beta, None).unwrap()
}

fn feasible(p: &DesignProblem, k: f64, delta: f64, formulation: Formulation) -> bool {
    decide(&p.at(k, delta).unwrap().unwrap(), formulation, &lmi_settings()).unwrap().is_proven_feasible()
}

/// With µ > 0 the (1,1) block `2µ(β − KN)I + K²N²Z` of the Schur complement is positive
/// definite when K ≤ β/N, whatever δ.
#[test]
fn gains_at_or_below_beta_over_n_are_infeasible_at_every_delta() {
    for n in [4, 6] {
        let p = circle(n, BETA);
        for k in [BETA / n as f64, 0.9 * BETA / n as f64, 0.2 * BETA / n as f64] {
            for delta in [1e-6, 1e-2, 1.0, 30.0] {
                assert!(!feasible(&p, k, delta, Formulation::Decomposed), "N = {n}, K = {k}, δ = {delta}");
            }
        }
    }
    let p = circle(4, BETA);
    assert!(!feasible(&p, BETA / 4.0, 1e-6, Formulation::Full));
}

/// Corollary 1: any K > β/N is feasible for small enough δ.
#[test]
fn gains_slightly_above_beta_over_n_are_feasible_at_small_delta() {
    for n in [4, 8] {
        let p = circle(n, BETA);
        let k = 1.01 * BETA / n as f64;
        assert!(feasible(&p, k, 1e-3, Formulation::Decomposed), "N = {n}");
        assert!(!feasible(&p, k, 30.0, Formulation::Decomposed), "N = {n}: K barely above β/N certifies little");
    }
    assert!(feasible(&circle(4, BETA), 1.01 * BETA / 4.0, 1e-3, Formulation::Full));
}

/// Feasible at δ implies feasible at every smaller δ, on a grid crossing δ_max.
#[test]
fn feasibility_is_monotone_in_delta() {
    for (n, k) in [(4, 4e-3), (6, 4e-3)] {
        let p = circle(n, BETA);
        let verdicts: Vec<bool> = (1..=24).map(|i| feasible(&p, k, 2.5 * i as f64, Formulation::Decomposed)).collect();
        let first_infeasible = verdicts.iter().position(|f| !f).expect("the grid crosses δ_max");
        assert!(first_infeasible > 0, "N = {n}");
        assert!(verdicts[first_infeasible..].iter().all(|f| !f), "N = {n}: not monotone: {verdicts:?}");
    }
}

/// Time scaling: the LMI at (K, β, δ) is the LMI at (λK, λβ, δ/λ) in other units, so
/// δ_max(λK, λβ) = δ_max(K, β)/λ; the brackets found must overlap after rescaling. With
/// β = 0 this makes δ_max(K) K constant. (λ = 10 and 3 are not powers of two, so the solver's
/// nondimensional problems differ.)
#[test]
fn delta_max_follows_the_time_scaling_law() {
    let options = SearchOptions::default();
    let slow = max_delay(&circle(6, 0.01), 4e-3, &options, &mut |_| {}).unwrap();
    let fast = max_delay(&circle(6, 0.1), 4e-2, &options, &mut |_| {}).unwrap();
    assert!(
        slow.delta_max().unwrap_or(0.0) < 10.0 * fast.upper_end.as_ref().map(|u| u.delta).unwrap()
            && 10.0 * fast.delta_max().unwrap_or(0.0) < slow.upper_end.as_ref().map(|u| u.delta).unwrap()
    );
    let a = max_delay(&circle(4, 0.0), 2e-3, &options, &mut |_| {}).unwrap();
    let b = max_delay(&circle(4, 0.0), 6e-3, &options, &mut |_| {}).unwrap();
    assert!(
        a.delta_max().unwrap_or(0.0) < 3.0 * b.upper_end.as_ref().map(|u| u.delta).unwrap()
            && 3.0 * b.delta_max().unwrap_or(0.0) < a.upper_end.as_ref().map(|u| u.delta).unwrap()
    );
}

#[test]
fn bad_input_is_a_typed_error() {
    let p = circle(4, BETA);
    assert_eq!(p.at(0.0, 1.0).unwrap_err(), AnalysisError::Gain(0.0));
    assert_eq!(p.at(-1e-3, 1.0).unwrap_err(), AnalysisError::Gain(-1e-3));
    assert_eq!(p.at(1e-3, -1.0).unwrap_err(), AnalysisError::DelayInterval(-1.0));
    assert_eq!(
        DesignProblem::paper(Formation::circle(4, 6.0).unwrap(), -0.1, None).unwrap_err(),
        AnalysisError::DecayRate(-0.1)
    );
    assert_eq!(
        DesignProblem::paper(Formation::circle(4, 6.0).unwrap(), 0.1, Some(0.0)).unwrap_err(),
        AnalysisError::AssumptionH(0.0)
    );
    assert!(matches!(max_delay(&p, f64::NAN, &SearchOptions::default(), &mut |_| {}), Err(AnalysisError::Gain(_))));
    let two = DesignProblem::paper(Formation::circle(2, 6.0).unwrap(), BETA, None).unwrap();
    let e = decide(&two.at(1e-2, 1.0).unwrap().unwrap(), Formulation::Decomposed, &lmi_settings()).unwrap_err();
    assert!(e.to_string().contains("use the full formulation"), "{e}");
    assert!(pfc_models::Formation::circle(1, 6.0).is_err());
}
