//! The fuzzer can fail, shrinks, and its counterexamples replay bit for bit.

use pfc_models::Formation;
use pfc_verify::evidence::fuzz::{replay_files, run, Certified, FuzzSettings, Property};

fn settings(budget: u32) -> FuzzSettings {
    FuzzSettings { budget, seed: 7, duration: 300.0, dt: 0.05, rate_tolerance: 1e-3 }
}

fn planted(gamma: f64) -> Certified {
    Certified {
        formation: Formation::circle(4, 6.0).unwrap(),
        gain: 5e-3,
        beta: 0.01,
        delta: 10.0,
        gamma,
        widen: 1.0,
        tau_lo: None,
    }
}

#[test]
fn theorem2_property_catches_a_predictor_forced_off_and_shrinks_it() {
    let out = run(Property::Theorem2, &planted(0.0), &settings(64), &mut |_| {});
    assert!(out.failed(), "γ = 0 must fail within the quick budget: {}", out.message());
    let (case, rate) = out.counterexample().expect("a shrunk case");
    assert!(rate < 0.01 - 1e-3, "shrunk case must still fail, rate {rate}");
    assert!(
        case.genome.size() <= 4,
        "shrinking should leave a small pattern, got {} segments: {:?}",
        case.genome.size(),
        case.genome
    );
}

#[test]
fn written_counterexample_replays_the_same_decay_rate_exactly() {
    let cert = planted(0.0);
    let s = settings(16);
    let out = run(Property::Theorem2, &cert, &s, &mut |_| {});
    let (case, rate) = out.counterexample().expect("fails");
    let dir = std::env::temp_dir().join(format!("pfc-fuzz-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in replay_files(&cert, case, &s, "cx") {
        std::fs::write(dir.join(name), text).unwrap();
    }
    let sc = pfc_models::scenario::load(&dir.join("cx.toml")).unwrap();
    let tr =
        pfc_models::simulate_pattern(&sc.system, &sc.pattern, sc.bounds, pfc_models::SimOptions::default()).unwrap();
    let replayed = pfc_verify::evidence::decay::measure(
        &tr,
        &sc.system.formation,
        pfc_verify::evidence::trials::DelayKind::Adversary { every: 0 },
        0,
        sc.bounds.hi(),
    );
    assert_eq!(replayed.rate.unwrap().to_bits(), rate.to_bits(), "replay {} vs found {rate}", replayed.rate.unwrap());
}

#[test]
fn frame_invariance_holds_on_generated_cases() {
    let out = run(Property::FrameInvariance, &planted(1.0), &settings(16), &mut |_| {});
    assert!(!out.failed(), "{}", out.message());
    assert!(out.worst_metric < 1e-8);
}

/// Every counterexample the fuzzer found and shrank is kept in tests/regressions/ and re-run
/// forever: its delay interval must still be one Theorem 2 certifies for its gain (β = 0.01),
/// and its decay must still be slower than β.
#[test]
fn committed_fuzz_counterexamples_still_refute_theorem2() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/regressions");
    let mut found = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let sc = pfc_models::scenario::load(&path).unwrap();
            let problem = pfc_analysis::DesignProblem::paper(sc.system.formation.clone(), 0.01, None).unwrap();
            let options = pfc_analysis::SearchOptions { settings: pfc_analysis::lmi_settings(), ..Default::default() };
            let design = pfc_analysis::max_delay(&problem, sc.system.controller.gain(), &options, &mut |_| {}).unwrap();
            // The certificate, moved to the scenario's own width hi − lo (which may differ from δ_max by rounding).
            let mut at_scenario = design.certificate().cloned().expect("a certified δ for the counterexample's gain");
            at_scenario.delta = sc.bounds.delta();
            let check = pfc_analysis::theorem2::certify(&at_scenario, false).unwrap();
            assert!(
                check.rigorous,
                "{}: Ω ≺ 0 is no longer proven at the scenario's δ = {}",
                path.display(),
                at_scenario.delta
            );
            let tr =
                pfc_models::simulate_pattern(&sc.system, &sc.pattern, sc.bounds, pfc_models::SimOptions::default())
                    .unwrap();
            let kind = pfc_verify::evidence::trials::DelayKind::Adversary { every: 0 };
            let a =
                pfc_verify::evidence::decay::measure(&tr, &sc.system.formation, kind, 0, sc.bounds.hi()).rate.unwrap();
            assert!(a < 0.01 * 0.98, "{}: rate {a} no longer below β = 0.01", path.display());
            found += 1;
        }
    }
    assert!(found >= 1, "no committed counterexample in {}", dir.display());
}

/// The fuzzer's run length `max(duration, 3 τ_hi)` is rounded up to whole steps, so its replay
/// scenarios pass the step-grid rule that every scenario obeys.
#[test]
fn fuzz_run_lengths_are_whole_numbers_of_steps_at_least_three_delays_long() {
    let cert = planted(1.0);
    for (dt, tau_lo) in [(0.05, 111.4305073023089), (0.02, 125.06234413965088), (0.01, 0.3), (0.3, 97.0)] {
        let s = FuzzSettings { dt, ..settings(1) };
        let case = pfc_verify::evidence::fuzz::Case {
            genome: pfc_verify::evidence::fuzz::DelayGenome::Constant(vec![]),
            seed: 0,
            tau_lo,
        };
        let setup = cert.setup(&case, &s);
        let wanted = s.duration.max(3.0 * setup.bounds.hi());
        pfc_models::sim::check_step_grid(setup.duration, dt).unwrap();
        assert!(
            setup.duration >= wanted && setup.duration < wanted + dt,
            "{} for {wanted} at dt = {dt}",
            setup.duration
        );
    }
}

/// The decay rate a report section prints in its counterexample line (`… decay rate X 1/s …`):
/// the counterexample line above the section's replay command for `counterexamples/<id>.toml`.
fn printed_rate(report: &str, id: &str) -> f64 {
    let replay = format!("--scenario counterexamples/{id}.toml`");
    let before = &report[..report.find(&replay).unwrap_or_else(|| panic!("no replay command for {id}"))];
    let line = before.lines().rev().find(|l| l.starts_with("**Counterexample.**")).expect("a counterexample line");
    let after = &line[line.rfind("decay rate ").expect("a printed decay rate") + "decay rate ".len()..];
    after.split_whitespace().next().unwrap().parse().unwrap()
}

/// `simulate --scenario counterexamples/<id>.toml` reproduces the decay rate the report prints
/// for that counterexample (to the digits printed; the replay is bit for bit, so the rate is the
/// checker's own).
#[test]
fn committed_replay_counterexamples_reproduce_the_rate_the_report_prints() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let report = std::fs::read_to_string(root.join("REPORT.md")).unwrap();
    let mut checked = 0;
    for id in ["fuzz", "theorem2"] {
        let path = root.join(format!("counterexamples/{id}.toml"));
        if !path.is_file() {
            continue; // that claim is not refuted by a replayable run today
        }
        checked += 1;
        let sc = pfc_models::scenario::load(&path).unwrap();
        let (_, _, summary) = pfc_models::summary::run_scenario(&sc).unwrap();
        let replayed = summary.error_decay_rate.expect("a fitted rate");
        assert_eq!(
            pfc_verify::verdict::sig(replayed, 4),
            pfc_verify::verdict::sig(printed_rate(&report, id), 4),
            "{id}: the replay's rate {replayed:e} is not the printed one"
        );
    }
    assert!(checked >= 1, "no committed replay counterexample to check");
}

/// The planted case of docs/limits.md: with δ = 5 s no equal constant delay breaks β = 0.01
/// (the equal-delay bound is above 5 s for every τ̄ the fuzzer draws), but where the rigid
/// rotation decays slower than β, one constant delay per pair, run for the rigid mode's
/// horizon, does: the fuzzer must find it.
#[test]
fn fuzz_with_the_paper_theorem_catches_the_rigid_mode_with_per_pair_constant_delays() {
    let dir = std::env::temp_dir().join(format!("pfc-fuzz-rigid-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("out");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_pfc"))
        .args(["fuzz", "--property", "theorem2", "--theorem", "paper", "--delta", "5", "--budget", "30", "--seed", "1"])
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    let toml = std::fs::read_to_string(out.join("counterexample.toml")).unwrap();
    assert!(toml.contains("duration = 3000"), "run for the rigid mode's horizon:\n{toml}");
    let csv = std::fs::read_to_string(out.join("counterexample.delays.csv")).unwrap();
    let row: Vec<f64> = csv.lines().nth(1).unwrap().split(',').skip(1).map(|x| x.parse().unwrap()).collect();
    let spread =
        row.iter().copied().fold(f64::NEG_INFINITY, f64::max) - row.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(spread > 0.0, "unequal per-pair delays: {row:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
