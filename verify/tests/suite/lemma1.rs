//! Lemma 1's checker: its quick verdict and numbers (snapshot), bugs it must catch, and the
//! exactness of the grid computation it relies on.

use pfc_verify::claims::lemma1::*;
use pfc_verify::verdict::ClaimReport;
use pfc_verify::{Profile, Verdict};

/// Verdict, key number, numbers (4 significant digits; rounding-level values as a bound) and
/// tables: what the snapshot pins down.
fn rounded(report: &ClaimReport) -> String {
    let mut out = format!("verdict: {}\nkey: {}\n", report.verdict.label(), report.key_number);
    for q in &report.quantities {
        let shown = match q.value {
            pfc_verify::Value::Real { v, .. } if v.abs() < 1e-10 => "< 1e-10".to_string(),
            value => value.to_string(),
        };
        out.push_str(&format!("{} = {shown}\n", q.label));
    }
    for table in &report.tables {
        out.push_str(&format!("table: {}\n", table.caption));
        for row in &table.rows {
            out.push_str(&format!("  {}\n", row.join(" | ")));
        }
    }
    out
}

fn largest_gain(report: &pfc_verify::ClaimReport) -> f64 {
    match report.findings {
        pfc_verify::Findings::Lemma1 { largest_gain } => largest_gain,
        ref other => panic!("Lemma 1's checker reported {other:?}"),
    }
}

fn quick() -> Lemma1Setup {
    Lemma1Setup::for_profile(Profile::Quick)
}

#[test]
fn quick_profile_verifies_lemma_1_with_these_numbers() {
    let report = check(Profile::Quick);
    assert_eq!(report.verdict, Verdict::Verified, "{:?}", report.verdict);
    let gain = largest_gain(&report);
    assert!(gain > 0.99 && gain <= 1.0 + GAIN_TOLERANCE, "largest gain {gain}");
    insta::assert_snapshot!("lemma1_quick", rounded(&report));
}

#[test]
fn omega_scaled_by_1_1_is_refuted_with_a_gain_above_one() {
    let scaled = |a: f64, b: f64, c: f64, d: f64| 1.1 * omega_definition(a, b, c, d);
    let setup = quick();
    let findings = investigate(&setup, &scaled).unwrap();
    assert!(findings.largest_gain().gain > 1.05, "{}", findings.largest_gain().gain);
    // (a) alone also catches it; check (b) on its own by skipping (a)'s verdict path
    let report = check_with(&setup, &scaled);
    let Verdict::Refuted { counterexample } = report.verdict else { panic!("scaled omega not refuted") };
    assert!(counterexample.description.contains("integral form") || counterexample.description.contains("> 1"));
    let gain_only = Lemma1Findings {
        integral: IntegralFormCheck { worst_relative_error: 0.0, ..findings.integral.clone() },
        ..findings
    };
    let Verdict::Refuted { counterexample } = verdict(&setup, &gain_only) else { panic!("gain above 1 not refuted") };
    assert!(counterexample.description.contains("> 1"), "{}", counterexample.description);
    assert!(counterexample.parameters.contains_key("gain"));
}

#[test]
fn a_kernel_with_the_wrong_sign_fails_the_integral_form_though_its_gain_is_below_one() {
    // −ω has the same gains, so only (a) can tell it from ω
    let flipped = |a: f64, b: f64, c: f64, d: f64| -omega_definition(a, b, c, d);
    let report = check_with(&quick(), &flipped);
    assert!(largest_gain(&report) <= 1.0 + GAIN_TOLERANCE);
    let Verdict::Refuted { counterexample } = report.verdict else { panic!("wrong-sign kernel not refuted") };
    assert!(counterexample.description.contains("integral form"), "{}", counterexample.description);
}

#[test]
fn integral_form_matches_the_definition_for_every_input_and_delay_kind() {
    let setup = quick();
    let inputs = test_inputs(&setup);
    let delays =
        [DelayFunction::Random { seed: 3 }, DelayFunction::Square { half_period: 11.0 }, DelayFunction::WorstCase];
    let found = check_integral_form(&setup, &inputs, &delays, &omega_definition).unwrap();
    assert_eq!(found.samples, inputs.len() * delays.len() * setup.integral_times);
    assert!(found.worst_relative_error < INTEGRAL_TOLERANCE, "{} at {}", found.worst_relative_error, found.worst_case);
}

/// The grid gain claims exactness: compare it with a fine midpoint quadrature of ω(t)² where
/// ω(t) comes from the definition at every sub-cell time, q interpolated linearly.
#[test]
fn grid_gain_equals_fine_quadrature_of_the_continuous_omega() {
    let setup = Lemma1Setup { horizon: 240.0, ..quick() };
    let grid = setup.grid().unwrap();
    let input = Input::random_band_limited(7, 5, 4.0 / setup.delta(), setup.horizon);
    let y = input.cell_averages(&grid);
    let taus = GridDelay::Random { seed: 5, dwell: 2 }.delays(&grid, &y, &omega_definition).unwrap();
    let exact = grid.gain(&y, &taus, &omega_definition).unwrap();

    let h = setup.h;
    let q = |s: f64| -> f64 {
        let s = s.clamp(0.0, setup.horizon);
        let k = ((s / h).floor() as usize).min(y.len() - 1);
        h * y[..k].iter().sum::<f64>() + (s - k as f64 * h) * y[k]
    };
    let sub = 200;
    let mut energy = 0.0;
    for (m, p) in taus.iter().enumerate() {
        for s in 0..sub {
            let t = (m as f64 + (s as f64 + 0.5) / sub as f64) * h;
            let w = omega_definition(q(t - *p as f64 * h), q(t - setup.tau_lo), q(t - setup.tau_hi), setup.delta());
            energy += w * w * h / sub as f64;
        }
    }
    let quadrature = (energy / (h * y.iter().map(|v| v * v).sum::<f64>())).sqrt();
    assert!((exact - quadrature).abs() < 1e-5 * exact, "grid {exact} vs quadrature {quadrature}");
}

#[test]
fn worst_delays_beat_every_other_delay_pattern_for_the_same_input() {
    let setup = quick();
    let grid = setup.grid().unwrap();
    for input in test_inputs(&setup) {
        let y = input.cell_averages(&grid);
        let worst = grid.gain(&y, &grid.worst_delays(&y, &omega_definition).unwrap(), &omega_definition).unwrap();
        for d in [GridDelay::Random { seed: 2, dwell: 1 }, GridDelay::Square { half_period: 3 }] {
            let taus = d.delays(&grid, &y, &omega_definition).unwrap();
            assert!(grid.gain(&y, &taus, &omega_definition).unwrap() <= worst + 1e-12, "{}", input.label());
        }
    }
}

#[test]
fn alternating_search_never_lowers_the_gain() {
    let grid = quick().grid().unwrap();
    let gains = worst_case_search(&grid, 4, &omega_definition).unwrap();
    assert!(gains.windows(2).all(|w| w[1] >= w[0] - 1e-12), "{gains:?}");
}

#[test]
fn bad_setups_are_typed_errors_and_an_inconclusive_verdict() {
    let swapped = Lemma1Setup { tau_lo: 180.0, tau_hi: 120.0, ..quick() };
    assert!(matches!(swapped.grid(), Err(Lemma1Error::Bounds { .. })));
    let misaligned = Lemma1Setup { h: 7.0, ..quick() };
    assert!(matches!(misaligned.grid(), Err(Lemma1Error::Misaligned { .. })));
    let nan = Lemma1Setup { h: f64::NAN, ..quick() };
    assert!(matches!(nan.grid(), Err(Lemma1Error::NotPositive { what: "h", .. })));
    let grid = quick().grid().unwrap();
    assert!(matches!(grid.gain(&[1.0; 3], &[30; 3], &omega_definition), Err(Lemma1Error::InputLength { .. })));
    let report = check_with(&swapped, &omega_definition);
    assert!(matches!(report.verdict, Verdict::Inconclusive { .. }));
}

#[test]
fn the_same_setup_gives_the_same_bits() {
    let a = check(Profile::Quick);
    let b = check(Profile::Quick);
    assert_eq!(a, b, "two runs of the same setup give the same report");
    assert_eq!(largest_gain(&a).to_bits(), largest_gain(&b).to_bits());
}
