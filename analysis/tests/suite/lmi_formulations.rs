//! The printed Ω of (27), solved as one cone, and every split of the decomposition give the
//! same δ_max: the (⇒) directions of the splits, checked numerically (the (⇐) directions are
//! identities, tested in the unit tests of `decomposition`).

use pfc_analysis::lmi::decomposition::LmiSystem;
use pfc_analysis::lmi::theorem2::decide;
use pfc_analysis::{lmi_settings, max_delay, DesignProblem, DesignReport, FastParameters, Formulation, SearchOptions};
use pfc_models::Formation;

const BETA: f64 = 0.01;

fn circle(n: usize) -> DesignProblem {
    DesignProblem::paper(Formation::circle(n, 6.0).unwrap(), BETA, None).unwrap()
}

fn search(p: &DesignProblem, k: f64, formulation: Formulation, tolerance: f64) -> DesignReport {
    let options = SearchOptions {
        formulation,
        fast: FastParameters { delta_tolerance: tolerance, ..Default::default() },
        ..Default::default()
    };
    max_delay(p, k, &options, &mut |_| {}).unwrap()
}

/// At N = 4 the printed Ω can be solved directly (one 84 × 84 cone). The decomposed δ_max
/// bracket [lo, hi) is found first; the printed Ω must then be feasible at lo(1 − ε) and
/// infeasible at hi(1 + ε), ε = 1 %: the same δ_max within the search tolerance. The gains
/// cover both branches of δ_max(K): below, at and above the optimum 2β/N.
#[test]
fn printed_omega_and_decomposed_system_agree_at_n4() {
    let p = circle(4);
    for k in [3.5e-3, 5e-3, 6e-3] {
        let r = search(&p, k, Formulation::Decomposed, 0.01);
        let hi = r.upper_end.as_ref().map(|u| u.delta).expect("bracketed");
        let below =
            decide(&p.at(k, r.delta_max().unwrap_or(0.0) * 0.99).unwrap().unwrap(), Formulation::Full, &lmi_settings())
                .unwrap();
        let above = decide(&p.at(k, hi * 1.01).unwrap().unwrap(), Formulation::Full, &lmi_settings()).unwrap();
        assert!(
            below.is_proven_feasible(),
            "K = {k}: printed Ω infeasible at {} (decomposed δ_max {})",
            r.delta_max().unwrap_or(0.0) * 0.99,
            r.delta_max().unwrap_or(0.0)
        );
        assert!(!above.is_proven_feasible(), "K = {k}: printed Ω feasible at {} (decomposed bound {hi})", hi * 1.01);
    }
}

/// Every formulation's δ_max lies in its own bracket [lo, hi), 0.2 % wide; equal δ_max
/// means overlapping brackets. A split losing 0.5 % would fail this.
#[test]
fn every_split_is_lossless_at_n4_and_n6() {
    for (n, gains) in [(4, vec![4e-3, 6e-3]), (6, vec![2.8e-3])] {
        let p = circle(n);
        for k in gains {
            let brackets: Vec<(Formulation, f64, f64)> =
                [Formulation::Unsplit, Formulation::GlobalSplit, Formulation::Decomposed]
                    .into_iter()
                    .map(|f| {
                        let r = search(&p, k, f, 0.002);
                        (f, r.delta_max().unwrap_or(0.0), r.upper_end.as_ref().map(|u| u.delta).expect("bracketed"))
                    })
                    .collect();
            let lo = brackets.iter().map(|b| b.1).fold(0.0, f64::max);
            let hi = brackets.iter().map(|b| b.2).fold(f64::INFINITY, f64::min);
            assert!(lo < hi, "N = {n}, K = {k}: brackets do not overlap: {brackets:?}");
        }
    }
}

/// Why the solver gets nondimensional data: in SI units (K ~ 1e-3 1/s, δ ~ 10 s, H ~ 1e3 m²)
/// the uniform margin `Q + tI ⪯ 0` weighs blocks of very different scales, and at N = 8,
/// K = 2β/N the margin turns negative at δ = 30 s, although δ_max ≈ 50 s (the scaled
/// problem certifies 40 s).
#[test]
fn without_nondimensionalisation_the_margin_loses_delta_max() {
    let p = circle(8);
    let data = p.at(2.0 * BETA / 8.0, 30.0).unwrap().unwrap();
    let sys = LmiSystem::build(&data, Formulation::Decomposed).unwrap();
    let outcome = sys.to_sdp().solve(&lmi_settings());
    assert!(outcome.x().unwrap()[sys.vars.margin.0] < 0.0);
    assert!(decide(&p.at(2.0 * BETA / 8.0, 40.0).unwrap().unwrap(), Formulation::Decomposed, &lmi_settings())
        .unwrap()
        .is_proven_feasible());
}
