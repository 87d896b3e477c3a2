//! Lemma 2's checker: its quick verdict and numbers (snapshot), planted sign errors in B1 and
//! B2 that it must catch, the replay of its counterexample from files, and the derivations
//! its notes rest on.

use nalgebra::Complex;
use pfc_verify::claims::lemma2::check::{analyse, identity_verdict, investigate, printed_for, Lemma2Findings};
use pfc_verify::claims::lemma2::gain::GainStudy;
use pfc_verify::claims::lemma2::run::{RunSpec, REPLAY_FILE};
use pfc_verify::claims::lemma2::signals::{signals, wrap};
use pfc_verify::claims::lemma2::*;
use pfc_verify::evidence::replay::{rerun, run_scenario, turned_scenario, DelayedRun};
use pfc_verify::verdict::ClaimReport;
use pfc_verify::{Profile, Verdict};
use std::sync::OnceLock;

/// The quick report, computed once for all tests that read it.
fn quick_report() -> &'static ClaimReport {
    static REPORT: OnceLock<ClaimReport> = OnceLock::new();
    REPORT.get_or_init(|| check(Profile::Quick))
}

fn quick_run() -> (DelayedRun, f64, Matrices) {
    let spec = Lemma2Setup::for_profile(Profile::Quick).runs[0].clone();
    let run = run_scenario(&RunSpec { duration: 400.0, dt: 0.5, ..spec }.scenario()).unwrap();
    let h = run.system.formation.assumption1_sum_at_target();
    let m = Matrices::printed(&run.system.formation, h).unwrap();
    (run, h, m)
}

/// Verdict, key number, numbers and the gain and ODE tables, rounded; rounding-level values
/// as a bound.
fn rounded(report: &ClaimReport) -> String {
    let mut out = format!("verdict: {}\n", report.verdict.label());
    for q in &report.quantities {
        let shown = match q.value {
            pfc_verify::Value::Real { v, .. } if v.abs() < 1e-10 => "< 1e-10".to_string(),
            value => value.to_string(),
        };
        out.push_str(&format!("{} = {shown}\n", q.label));
    }
    for table in report.tables.iter().skip(1) {
        out.push_str(&format!("table: {}\n", table.header.join(" | ")));
        for row in &table.rows {
            out.push_str(&format!("  {}\n", row.join(" | ")));
        }
    }
    if let Verdict::Refuted { counterexample } = &report.verdict {
        out.push_str(&format!("counterexample: {}\n", counterexample.description));
        for (k, v) in &counterexample.parameters {
            out.push_str(&format!("  {k} = {v}\n"));
        }
    }
    out
}

#[test]
fn quick_profile_refutes_the_gain_claim_of_20_with_these_numbers() {
    let setup = Lemma2Setup::for_profile(Profile::Quick);
    let findings = investigate(&setup, &printed_for(&setup).unwrap()).unwrap();
    for run in &findings.runs {
        for (reading, r) in &run.residuals {
            for (eq, value) in [("(15)", r.artstein), ("(16)", r.control), ("(25)", r.model), ("(26)", r.xi)] {
                assert!(value < check::RESIDUAL_TOLERANCE, "{eq} = {value} ({}, {reading:?})", run.label);
            }
        }
    }
    let nominal = &findings.runs[0];
    for reading in AlphaReading::BOTH {
        let comparisons: Vec<_> = findings.ode.iter().filter(|c| c.reading == reading).copied().collect();
        let order = *ode::observed_orders(&comparisons).last().unwrap();
        assert!((0.8..1.2).contains(&order), "ODE order {order} for {reading:?}");
        let worst = check::worst_gain(&findings, reading).unwrap();
        assert!(worst.ratio > 1.0 + check::GAIN_MARGIN, "{worst:?}");
        let studies = findings.runs.iter().flat_map(|r| r.gains.iter().filter(|g| g.reading == reading));
        let h_max = studies.map(|g| g.largest_h(g.in_simulation_frame().1)).fold(f64::INFINITY, f64::min);
        let nominal_h = nominal.gains[0].assumption1_h(0.0);
        assert!(h_max < nominal_h, "{reading:?}: largest H {h_max} vs Assumption 1's minimum {nominal_h}");
    }
    let report = quick_report();
    let Verdict::Refuted { counterexample } = &report.verdict else { panic!("{:?}", report.verdict) };
    assert!(counterexample.description.contains("ρ"), "{}", counterexample.description);
    assert_eq!(counterexample.parameters["replays bit for bit"], "true");
    insta::assert_snapshot!("lemma2_quick", rounded(report));
}

/// Flips the sign of one entry of a matrix: row of pair (2,1)'s x, its first nonzero column.
fn flip_one(m: &mut nalgebra::DMatrix<f64>) {
    let col = (0..m.ncols()).find(|c| m[(0, *c)] != 0.0).expect("row 0 has a nonzero entry");
    m[(0, col)] = -m[(0, col)];
}

fn identity_of(run: &DelayedRun, h: f64, m: &Matrices) -> Verdict {
    let found = analyse("planted".into(), run.clone(), h, m).unwrap();
    identity_verdict(&Lemma2Findings { runs: vec![found], ode: Vec::new() })
}

#[test]
fn printed_matrices_satisfy_15_16_25_26_pointwise() {
    let (run, h, m) = quick_run();
    assert_eq!(identity_of(&run, h, &m), Verdict::Verified);
}

#[test]
fn one_sign_flipped_in_b2_refutes_equation_25() {
    let (run, h, mut m) = quick_run();
    flip_one(&mut m.b2);
    let Verdict::Refuted { counterexample } = identity_of(&run, h, &m) else { panic!("flipped B2 not refuted") };
    assert!(counterexample.description.starts_with("(25)"), "{}", counterexample.description);
    assert!(counterexample.scenario.is_some());
}

#[test]
fn one_sign_flipped_in_b1_refutes_equation_25_and_the_whole_check() {
    let setup = Lemma2Setup::for_profile(Profile::Quick);
    let mut m = printed_for(&setup).unwrap();
    flip_one(&mut m.b1);
    let report = check_with(&setup, &m);
    let Verdict::Refuted { counterexample } = &report.verdict else { panic!("flipped B1 not refuted") };
    assert!(counterexample.description.starts_with("(25)"), "{}", counterexample.description);
    let pfc_verify::Findings::Lemma2 { residual_25_model } = report.findings else { panic!("no Lemma 2 findings") };
    assert!(residual_25_model > 1e-3);
}

#[test]
fn counterexample_replays_from_its_scenario_file_and_csv() {
    let Verdict::Refuted { counterexample } = &quick_report().verdict else { panic!("not refuted") };
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("lemma2-counterexample");
    std::fs::create_dir_all(&dir).unwrap();
    let toml = counterexample.scenario.as_ref().expect("a scenario");
    std::fs::write(dir.join("scenario.toml"), toml).unwrap();
    if let Some((file, csv)) = &counterexample.replay {
        assert_eq!(file, REPLAY_FILE);
        std::fs::write(dir.join(file), csv).unwrap();
    }
    let loaded = pfc_models::scenario::load(&dir.join("scenario.toml")).unwrap();
    let trajectory = pfc_models::simulate_pattern(
        &loaded.system,
        &loaded.pattern,
        loaded.bounds,
        pfc_models::SimOptions { record_delays: true },
    )
    .unwrap();
    let file = pfc_models::scenario::ScenarioFile::parse(toml).unwrap();
    let original = rerun(&file, counterexample.replay.as_ref().map(|r| r.1.as_str())).unwrap();
    assert_eq!(trajectory.steps(), original.trajectory.steps());
    let k = trajectory.steps();
    for i in 0..trajectory.n() {
        assert_eq!(trajectory.q(k, i), original.trajectory.q(k, i), "agent {i} at the end");
    }
    // and the replayed run shows the same violation
    let h: f64 = counterexample.parameters["H tested (m²)"].parse().unwrap();
    let agent: usize = counterexample.parameters["agent"].parse::<usize>().unwrap() - 1;
    let replayed = DelayedRun { trajectory, ..original };
    let m = Matrices::printed(&replayed.system.formation, h).unwrap();
    let s = signals(&replayed, &m, h, AlphaReading::MidDelay).unwrap();
    let g =
        GainStudy::new(&s, &replayed.system.formation, h, replayed.system.frames.angles(), replayed.trajectory.dt());
    let phi: f64 = counterexample.parameters["global frame turned by (rad)"].parse().unwrap();
    assert!(g.ratio(agent, phi) > 1.0 + check::GAIN_MARGIN, "replayed ratio {}", g.ratio(agent, phi));
}

/// The note's derivation: with `S = Σ_k Σ_j (p_k − p_j) conj(c_kj)` of the mid-delay
/// positions and agent i's delayed sum `S + dS_i`: `ξ_i = −Im dS_i` and `α^τ_i − α =
/// arg(1 + dS_i / S)`.
#[test]
fn xi_is_minus_the_imaginary_part_of_the_delayed_sums_change() {
    let (run, h, m) = quick_run();
    let s = signals(&run, &m, h, AlphaReading::MidDelay).unwrap();
    let f = &run.system.formation;
    let n = f.n();
    let to_c = |v: pfc_models::Vec2| Complex::new(v.x, v.y);
    let (lo, hi) = (run.bounds.lo(), run.bounds.hi());
    for k in (0..s.steps.len()).step_by(97) {
        let step = &s.steps[k];
        let t = step.t;
        for i in 0..n {
            let rel = |kk: usize, at: f64| run.trajectory.position_at(kk, at) - run.trajectory.position_at(i, at);
            let sum = |m: &dyn Fn(usize) -> pfc_models::Vec2| -> Complex<f64> {
                (0..n)
                    .flat_map(|a| (0..n).map(move |b| (a, b)))
                    .map(|(a, b)| to_c(m(a) - m(b)) * to_c(f.c(a, b)).conj())
                    .sum()
            };
            let mid = sum(&|a| 0.5 * (rel(a, t - lo) + rel(a, t - hi)));
            let delayed = sum(&|a| {
                if a == i {
                    pfc_models::Vec2::zeros()
                } else {
                    rel(a, t - run.trajectory.tau(k, f.pairs().index(a, i)).unwrap())
                }
            });
            let ds = delayed - mid;
            let scale = ds.norm().max(1e-9 * mid.norm());
            assert!((step.xi[i] + ds.im).abs() <= 1e-9 * scale.max(1.0), "xi {} vs -Im dS {}", step.xi[i], -ds.im);
            if mid.norm() > 0.0 && ds.norm() > 1e-9 * mid.norm() {
                let turn = (Complex::new(1.0, 0.0) + ds / mid).arg();
                assert!(wrap(step.alpha_tau[i] - step.alpha - turn).abs() < 1e-9, "turn at t = {t}");
            }
        }
    }
}

/// ξ in a turned frame by the Gram formula equals ξ of the run re-simulated in that frame.
#[test]
fn frame_formula_matches_a_resimulation_in_the_turned_frame() {
    let (run, h, m) = quick_run();
    let study = |r: &DelayedRun| {
        let s = signals(r, &m, h, AlphaReading::MidDelay).unwrap();
        GainStudy::new(&s, &r.system.formation, h, r.system.frames.angles(), r.trajectory.dt())
    };
    let phi = 1.1;
    let turned = rerun(&turned_scenario(&run, phi), None).unwrap();
    let (original, again) = (study(&run), study(&turned));
    for i in 0..run.system.formation.n() {
        let (a, b) = (original.ratio(i, phi), again.ratio(i, 0.0));
        assert!((a - b).abs() < 1e-6 * a, "agent {i}: formula {a}, turned run {b}");
        assert!((original.assumption1_h(phi) - again.assumption1_h(0.0)).abs() < 1e-6 * again.assumption1_h(0.0));
    }
}

#[test]
fn bad_inputs_are_typed_errors_and_an_inconclusive_verdict() {
    let (run, h, m) = quick_run();
    assert!(matches!(signals(&run, &m, 0.0, AlphaReading::Current), Err(Lemma2Error::AssumptionH(_))));
    let small = Matrices::printed(&pfc_models::Formation::circle(3, 6.0).unwrap(), h).unwrap();
    assert!(matches!(analyse("x".into(), run.clone(), h, &small), Err(Lemma2Error::MatrixShape { name: "B1", .. })));
    let mut scenario = run.scenario.clone();
    scenario.controller.gamma = 0.0;
    let no_predictor = run_scenario(&scenario).unwrap();
    assert!(matches!(analyse("x".into(), no_predictor, h, &m), Err(Lemma2Error::NotPredictor(_))));
    let one_dt = Lemma2Setup { ode_dts: vec![0.1], ..Lemma2Setup::for_profile(Profile::Quick) };
    assert!(matches!(investigate(&one_dt, &m), Err(Lemma2Error::TooFew { .. })));
    assert!(matches!(check_with(&one_dt, &m).verdict, Verdict::Inconclusive { .. }));
    let no_goal = Lemma2Setup { adversary_goals: vec![], ..Lemma2Setup::for_profile(Profile::Quick) };
    assert!(matches!(investigate(&no_goal, &m), Err(Lemma2Error::TooFew { what: "adversary_goals", .. })));
}

#[test]
fn the_same_setup_gives_the_same_bits() {
    let again = check(Profile::Quick);
    assert_eq!(quick_report(), &again, "two runs of the same setup give the same report");
}
