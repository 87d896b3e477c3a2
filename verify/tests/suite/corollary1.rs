use pfc_analysis::lmi::theorem2::certify;
use pfc_analysis::Certificate;
use pfc_models::Formation;
use pfc_verify::claims::corollary1::{b2_frobenius, check, proof_multipliers};
use pfc_verify::Profile;

fn cert(f: &Formation, k: f64, delta: f64, m: pfc_analysis::Multipliers) -> Certificate {
    let h = f.assumption1_sum_at_target();
    Certificate {
        theorem: pfc_analysis::Theorem::Paper,
        tau_lo: 0.0,
        tau_hi: delta,
        n: f.n(),
        k,
        beta: 0.01,
        delta,
        h,
        points: f.points().iter().map(|p| [p.x, p.y]).collect(),
        multipliers: m,
    }
}

#[test]
fn the_proofs_explicit_multipliers_prove_omega_negative_at_delta_zero() {
    let f = Formation::twelve();
    let k = 2.0 * 0.01 / 12.0;
    let m = proof_multipliers(&f, k, 0.01, f.assumption1_sum_at_target());
    assert!(certify(&cert(&f, k, 0.0, m), false).unwrap().rigorous);
}

#[test]
fn the_explicit_multipliers_fail_when_mu_is_too_large() {
    // the construction needs µ ≤ (NK − β)/(8K²b²); a thousand times that must break the proof
    let f = Formation::circle(4, 6.0).unwrap();
    let k = 5e-3;
    let mut m = proof_multipliers(&f, k, 0.01, f.assumption1_sum_at_target());
    m.mu *= 1000.0;
    assert!(!certify(&cert(&f, k, 0.0, m), false).unwrap().rigorous);
}

#[test]
fn frobenius_bound_of_b2_matches_the_printed_matrix() {
    let f = Formation::twelve();
    let h = f.assumption1_sum_at_target();
    let l = pfc_analysis::Lemma2::new(&f, h).unwrap();
    let b2 = l.b_s().mid.columns(2 * 12 * 11, 2 * 12).into_owned();
    assert!((b2.norm() - b2_frobenius(&f, h)).abs() < 1e-12 * b2.norm());
}

#[test]
fn corollary1_quick_check_is_verified() {
    let r = check(Profile::Quick);
    insta::assert_snapshot!(format!("{}: {}", r.verdict.label(), r.key_number));
}

/// Every K ≤ β/N case of the quick check is proven infeasible twice: by the exact analytic
/// argument (NK ≤ β decided with one rounding), for every δ, and by a checked dual bound of the
/// solver at δ = 1 s only; each row says which.
#[test]
fn gains_at_or_below_beta_over_n_are_proven_infeasible_in_every_case() {
    let r = check(Profile::Quick);
    let table = r.tables.iter().find(|t| t.caption.starts_with("K ≤ β/N")).expect("the K ≤ β/N table");
    let column = |name: &str| table.header.iter().position(|h| h.starts_with(name)).expect(name);
    let (exact, proven, solver) = (column("NK ≤ β"), column("proven"), column("solver"));
    assert_eq!(table.rows.len(), 3);
    for row in &table.rows {
        assert_eq!(row[exact], "true", "NK ≤ β must hold exactly: {row:?}");
        assert!(row[proven].starts_with("infeasible for every δ"), "{row:?}");
        // the probe at the search's floor δ = 1e-6 s finds no certificate and no proof (D ≈ +1e-9
        // there) and says so; the solve at δ = 1 s with tolerance 1e-8 is a proof at that δ
        assert!(row[solver].starts_with("not proven at δ = 1.00e-6 s"), "{row:?}");
        assert!(row[solver].contains("proven infeasible at δ = 1.00e0 s"), "{row:?}");
    }
    assert!(pfc_verify::claims::corollary1::gain_at_most_beta_over_n(4, 0.01 / 4.0, 0.01));
    assert!(!pfc_verify::claims::corollary1::gain_at_most_beta_over_n(4, 1.001 * 0.01 / 4.0, 0.01));
}
