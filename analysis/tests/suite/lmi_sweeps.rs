//! The data of Figs 2 and 3 against the paper's qualitative claims: a smaller H gives a
//! smaller δ_max but nearly the same best gain; a larger β a smaller δ_max.

use pfc_analysis::sweeps::{delay_versus_gain, designs_versus_beta, FigurePoint};
use pfc_analysis::SearchOptions;
use pfc_models::Formation;

/// Fig. 3 (N = 4, β = 0.01): δ_max(K) for H and H/2 on a grid around 2β/N.
#[test]
fn smaller_h_gives_smaller_delay_but_the_same_best_gain() {
    let f = Formation::circle(4, 6.0).unwrap();
    let gains = [4e-3, 5e-3, 6e-3];
    let rows = delay_versus_gain(&f, 0.01, &gains, &[1.0, 0.5], &SearchOptions::default(), &mut |_| {}).unwrap();
    let (full, half): (Vec<&FigurePoint>, Vec<&FigurePoint>) = rows.iter().partition(|r| r.h_fraction == 1.0);
    for (a, b) in full.iter().zip(&half) {
        assert_eq!(a.k, b.k);
        assert!(
            b.delta_upper.unwrap() < a.delta_max,
            "K = {}: H/2 must certify less ({} vs {})",
            a.k,
            b.delta_max,
            a.delta_max
        );
    }
    let best = |curve: &[&FigurePoint]| curve.iter().max_by(|a, b| a.delta_max.total_cmp(&b.delta_max)).unwrap().k;
    assert_eq!(best(&full), 5e-3);
    assert_eq!(best(&half), 5e-3);
    assert_eq!(rows.len(), 6, "one point per gain and H");
}

/// Fig. 2, lower row: by the time-scaling law the designed K grows and δ_max falls in
/// proportion to β.
#[test]
fn designs_scale_with_the_decay_rate() {
    let f = Formation::circle(4, 6.0).unwrap();
    let rows = designs_versus_beta(&f, &[0.01, 0.03], &[1.0], &SearchOptions::default(), &mut |_| {}).unwrap();
    let (slow, fast) = (&rows[0], &rows[1]);
    assert!((fast.k / slow.k / 3.0 - 1.0).abs() < 0.02, "K: {} vs {}", slow.k, fast.k);
    assert!((3.0 * fast.delta_max / slow.delta_max - 1.0).abs() < 0.02, "δ: {} vs {}", slow.delta_max, fast.delta_max);
}
