//! Theorem 2′ survives the checks that refute the paper's Theorem 2.

use pfc_models::Formation;
use pfc_verify::claims::theorem2_corrected::{check, check_case, constant_delay_ceiling, Placement};
use pfc_verify::evidence::trials::Case;
use pfc_verify::{Profile, Verdict};

#[test]
fn theorem2_corrected_quick_check_is_verified() {
    let c = check(Profile::Quick);
    assert_eq!(c.verdict, Verdict::Verified, "{}", c.key_number);
    let found = c.findings.corrected().expect("Theorem 2′ findings");
    assert!(found.rho_bound_max_ratio <= 1.0);
    assert!(found.weighted_lemma1_max_over_g <= 1.0 + 1e-9);
    assert!(found.weighted_lemma1_tau_lo_constant_over_g > 0.9, "the weighted bound is nearly reached");
}

/// No sound certificate exceeds the constant-delay ceiling, and every certified interval keeps
/// the constant-delay roots left of −β, for several formations, gains and placements.
#[test]
fn corrected_delta_max_never_exceeds_the_constant_delay_ceiling() {
    let circle = |n| Formation::circle(n, 6.0).unwrap();
    let cases = [
        (circle(4), 5e-3, Placement::FromZero),
        (circle(4), 5e-3, Placement::Mean(5.0)),
        (circle(6), 3.3e-3, Placement::FromZero),
        (circle(4), 2e-3, Placement::FromZero),
    ];
    let mut certified = 0;
    for (f, k, placement) in cases {
        let case = Case { name: "test".into(), formation: f, gain: k, dt: 0.05 };
        let r = check_case(&case, placement, 0, 1);
        assert!(r.failures.is_empty(), "{:?}", r.failures);
        if let Some((delta, _, _)) = r.certified.value() {
            certified += 1;
            let ceiling = r.ceiling.clone().unwrap().expect("a certified case has a ceiling");
            assert!(delta <= ceiling * 1.005, "δ′ = {delta} > ceiling {ceiling} ({placement:?}, K = {k})");
            let (rate, tau) = r.constant.unwrap();
            assert!(rate >= 0.01 * (1.0 - 1e-6), "constant delay {tau}: rate {rate} < β");
        }
    }
    assert!(certified >= 3, "the test must certify something to test");
}

/// The ceiling test can fail: the paper's Theorem 2 certifies, at τ̄ = 150 s (N = 4,
/// K = 5e-3, β = 0.01), a δ_max above the constant-delay ceiling, which is how it fails.
#[test]
fn the_paper_theorem_exceeds_the_constant_delay_ceiling_where_theorem_2_prime_certifies_nothing() {
    let f = Formation::circle(4, 6.0).unwrap();
    let choice = pfc_analysis::TheoremChoice::Paper(Some(pfc_analysis::DelayFrame::TauMean(150.0)));
    let problem = pfc_analysis::DesignProblem::new(f.clone(), 0.01, None, choice).unwrap();
    let paper = pfc_analysis::max_delay(&problem, 5e-3, &pfc_analysis::SearchOptions::default(), &mut |_| {}).unwrap();
    let ceiling = constant_delay_ceiling(4.0 * 5e-3, Placement::Mean(150.0)).unwrap().unwrap();
    let paper = paper.delta_max().unwrap();
    assert!(paper > ceiling, "paper {paper} vs ceiling {ceiling}");
    let corrected =
        check_case(&Case { name: "N=4".into(), formation: f, gain: 5e-3, dt: 0.05 }, Placement::Mean(150.0), 0, 1);
    assert!(corrected.certified.value().is_none_or(|(d, _, _)| d <= ceiling));
}

/// Lemma 2′'s bound holds on the committed counterexample of the paper's (20), wherever
/// Assumption 1′ holds on it.
#[test]
fn lemma2_prime_bound_holds_on_the_committed_lemma2_counterexample() {
    let replay = pfc_verify::claims::theorem2_corrected::lemma2_counterexample().unwrap();
    assert!(replay.rho_ratio <= 1.0, "{replay:?}");
    assert!(replay.min_assumption_ratio.is_finite(), "{replay:?}");
    // the H of the Lemma 2 refutation (0.95 × its Assumption-1 minimum 76.9728 m²), computed
    assert!((replay.h - 73.1241).abs() < 1e-3, "{replay:?}");
}

/// Lemma R of docs/theorem2-corrected.md §8: `|v| ≥ H₀ − √(H₀ J)` for any positions, v the
/// (X, Y) of (8) and J = min_α J(α); with equality on the shape shrunk by s ∈ (0, 1], where
/// |v| = sH₀ and J = (1 − s)²H₀ (so the bound cannot be improved).
#[test]
fn lemma_r_v_is_at_least_h0_minus_the_root_of_h0_j_for_random_positions() {
    use pfc_models::metrics::{alignment_sums, error_norm_sq};
    use pfc_models::Vec2;
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let slack = |q: &[Vec2], f: &Formation| {
        let h0 = f.assumption1_sum_at_target();
        let (x, y) = alignment_sums(q, f);
        ((x * x + y * y).sqrt() - (h0 - (h0 * error_norm_sq(q, f)).sqrt())) / h0
    };
    for n in [3usize, 4, 6, 12] {
        let f = if n == 12 { Formation::twelve() } else { Formation::circle(n, 6.0).unwrap() };
        for trial in 0..2000 {
            let spread = [0.1, 1.0, 5.0, 20.0][trial % 4];
            let scale = rng.gen_range(0.0..2.0);
            let q: Vec<Vec2> = f
                .points()
                .iter()
                .map(|c| c * scale + Vec2::new(rng.gen_range(-spread..spread), rng.gen_range(-spread..spread)))
                .collect();
            assert!(slack(&q, &f) >= -1e-8, "N = {n}, trial {trial}: slack {}", slack(&q, &f));
        }
        for s in [0.1, 0.5, 0.9, 1.0] {
            let q: Vec<Vec2> = f.points().iter().map(|c| c * s).collect();
            assert!(slack(&q, &f).abs() < 1e-9, "N = {n}, s = {s}: equality expected, slack {}", slack(&q, &f));
        }
    }
}
