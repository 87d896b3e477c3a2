//! Control synthesis (Algorithm 2 and the fast search) against the paper's Example 1, and
//! the printed algorithms against the fast ones.

use pfc_analysis::{
    max_delay, synthesize, Algorithm, AnalysisError, DesignProblem, FastParameters, SearchOptions, Stop,
};
use pfc_models::Formation;

const BETA: f64 = 0.01;

fn circle(n: usize) -> DesignProblem {
    DesignProblem::paper(Formation::circle(n, 6.0).unwrap(), BETA, None).unwrap()
}

/// Example 1 (circles of radius 6 m, β = 0.01): the paper designs K = 5.0e-3, 3.3e-3 and
/// 2.6e-3 for N = 4, 6, 8 with Algorithm 2. Ours must lie within 15 %. (A 2 % gain
/// tolerance keeps the test quick; the paper's values are as printed, not computed.)
#[test]
fn designed_gains_match_example_1_within_15_percent() {
    let paper_says = [(4, 5.0e-3), (6, 3.3e-3), (8, 2.6e-3)];
    let options =
        SearchOptions { fast: FastParameters { k_tolerance: 0.02, ..Default::default() }, ..Default::default() };
    for (n, paper_k) in paper_says {
        let r = synthesize(&circle(n), &options, &mut |_| {}).unwrap();
        assert_eq!(r.stop, Stop::Converged);
        assert!(r.certified.as_ref().is_some_and(|c| c.check.rigorous), "N = {n}: the design's certificate must check");
        let k = r.k.expect("a gain is certified");
        let off = (k / paper_k - 1.0).abs();
        assert!(off < 0.15, "N = {n}: K = {k:.4e}, paper says {paper_k:.1e} ({:.0} % off)", 100.0 * off);
    }
}

/// Algorithm 1 as printed and the fast δ search find the same δ_max for the same K: the
/// printed one returns δ_prev within about 2εδ below δ_max, the fast one a certified lower end
/// of a bracket at most εδ wide.
#[test]
fn printed_and_fast_algorithm_1_agree() {
    let p = circle(4);
    for k in [4e-3, 5e-3] {
        let printed =
            max_delay(&p, k, &SearchOptions { algorithm: Algorithm::Printed, ..Default::default() }, &mut |_| {})
                .unwrap();
        let fast = max_delay(&p, k, &SearchOptions::default(), &mut |_| {}).unwrap();
        let upper = fast.upper_end.as_ref().map(|u| u.delta).unwrap();
        assert!(
            printed.delta_max().unwrap_or(0.0) < upper
                && printed.delta_max().unwrap_or(0.0) > fast.delta_max().unwrap_or(0.0) * (1.0 - 0.02),
            "{printed:?} {fast:?}"
        );
        assert!(fast.lmi_solves * 5 < printed.lmi_solves, "fast {} vs printed {}", fast.lmi_solves, printed.lmi_solves);
    }
}

/// Algorithm 2 as printed and the fast gain search agree to the stated tolerance (εK = 1 %
/// on K up to the flatness of δ_max(K), εδ = 1 % on δ, twice for the printed δ_prev).
#[test]
fn printed_and_fast_algorithm_2_agree() {
    let p = circle(3);
    let printed =
        synthesize(&p, &SearchOptions { algorithm: Algorithm::Printed, ..Default::default() }, &mut |_| {}).unwrap();
    let fast = synthesize(&p, &SearchOptions::default(), &mut |_| {}).unwrap();
    let (kp, kf) = (printed.k.expect("printed certifies a gain"), fast.k.expect("fast certifies a gain"));
    assert!((kp / kf - 1.0).abs() < 0.02, "K: printed {kp:.4e}, fast {kf:.4e}");
    let (dp, df) = (printed.delta_max().unwrap(), fast.delta_max().unwrap());
    assert!((dp / df - 1.0).abs() < 0.02, "δ: {dp} vs {df}");
    assert!(fast.lmi_solves * 10 < printed.lmi_solves, "fast {} vs printed {}", fast.lmi_solves, printed.lmi_solves);
}

#[test]
fn synthesis_needs_a_positive_decay_rate() {
    let p = DesignProblem::paper(Formation::circle(4, 6.0).unwrap(), 0.0, None).unwrap();
    let e = synthesize(&p, &SearchOptions::default(), &mut |_| {}).unwrap_err();
    assert!(matches!(e, AnalysisError::SearchParameter { what: "beta", .. }), "{e}");
}
