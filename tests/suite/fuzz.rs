//! The fuzzer can fail, shrinks, and its counterexamples replay bit for bit.

use pfc_models::Formation;
use pfc_verify::evidence::fuzz::{replay_files, run, Certified, FuzzSettings, Judged, Property};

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
        judged: Judged::Paper,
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
            let check = pfc_analysis::lmi::theorem2::certify(&at_scenario, false).unwrap();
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

/// Theorem L's certificate for the quick case (N = 4 circle of radius 6, K = 5e-3, β = 0.01,
/// τ_lo = 0): the largest δ it certifies, and the bound c² of its checked certificate.
fn theorem_l_certified(widen: f64) -> Certified {
    use pfc_analysis::linear::theorem_l::check;
    use pfc_analysis::theorems::search::DelaySteps;
    use pfc_verify::evidence::linearised_search::largest_delta_below_upper_end;
    let formation = Formation::circle(4, 6.0).unwrap();
    let frame = pfc_analysis::DelayFrame::TauLo(0.0);
    let (_, cert) = largest_delta_below_upper_end(&formation, 5e-3, 0.01, frame, DelaySteps::DEFAULT);
    let cert = cert.expect("Theorem L certifies an interval from τ_lo = 0");
    let checked = check(&cert);
    assert!(checked.rigorous, "{checked:?}");
    let constant = checked.j_constant().unwrap();
    Certified {
        formation,
        gain: 5e-3,
        beta: 0.01,
        delta: cert.tau_hi - cert.tau_lo,
        gamma: 1.0,
        widen,
        judged: Judged::Linearised { tau_lo: cert.tau_lo, constant },
    }
}

fn constant(cert: &Certified) -> f64 {
    match cert.judged {
        Judged::Linearised { constant, .. } => constant,
        _ => unreachable!("a Theorem L certificate"),
    }
}

/// At Theorem L's certified interval every generated case and every run of the greedy adversary
/// (decisions every 1, 10, 100, 1000 steps) stays inside `c²·e^(−2βt)J(0)`, started near the
/// formation and run for the slow rigid mode's horizon.
#[test]
fn theorem_l_fuzz_passes_at_its_certified_interval_cases_and_adversary() {
    let cert = theorem_l_certified(1.0);
    let c = constant(&cert);
    assert!(cert.delta > 20.0 && c > 1.0 && c.is_finite(), "δ = {}, c = {c}", cert.delta);
    let s = settings(12);
    let mut calls = 0;
    let out = run(Property::Theorem2, &cert, &s, &mut |_| calls += 1);
    assert!(!out.failed(), "{}", out.message());
    assert!(out.unmeasured.is_empty() && out.aborted().is_none(), "{:?}", out.unmeasured);
    assert_eq!(out.simulations, 12, "no case failed, so nothing was shrunk");
    assert_eq!(calls, 12 + 4, "the adversary's runs report progress too");
    assert!(out.worst_metric >= 1.0 && out.worst_metric <= c, "max J e^(2βt)/J(0) = {}", out.worst_metric);
    let periods: Vec<usize> = out.adversary.iter().map(|r| r.every).collect();
    assert_eq!(periods, [1, 10, 100, 1000]);
    for r in &out.adversary {
        assert!(!r.leaves && r.error.is_none() && r.envelope.is_finite() && r.envelope <= c, "{r:?}");
    }
    assert!(out.message().contains("4 of 4 greedy adversary runs inside"), "{}", out.message());
    // every case runs at least as long as the report's Theorem L trials
    let setup = cert.setup(&out.worst_case, &s);
    let slow = pfc_verify::evidence::trials::slow_mode_horizon(&cert.formation, cert.gain, setup.bounds, cert.beta);
    assert!(setup.duration >= slow && setup.start == pfc_verify::evidence::trials::Start::NearFormation);
    assert_eq!((setup.bounds.lo(), setup.bounds.hi()), (0.0, cert.delta));
}

/// A planted error: the same certificate's c, but delays (and the predictor's bounds) on an
/// interval four times as wide. The rigid mode there decays slower than β, so J leaves
/// `c²·e^(−2βt)J(0)` over the 3000-s horizon: both the generated cases (shrunk) and the adversary
/// must fail, and the shrunk case must replay to the same envelope.
#[test]
fn theorem_l_fuzz_catches_delays_outside_the_certified_interval() {
    let cert = theorem_l_certified(4.0);
    let c = constant(&cert);
    let s = settings(2);
    let out = run(Property::Theorem2, &cert, &s, &mut |_| {});
    assert!(out.failed(), "widened ×4 must fail: {}", out.message());
    let (case, envelope) = out.counterexample().expect("a shrunk failing case");
    assert!(envelope > c * 1.02, "the shrunk case still fails: {envelope} vs c = {c}");
    let adversary = out.adversary_counterexample().expect("the adversary leaves the bound too");
    assert!(adversary.leaves && adversary.envelope > c * 1.02, "{adversary:?}");
    let dir = std::env::temp_dir().join(format!("pfc-fuzz-linearised-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let files = replay_files(&cert, case, &s, "cx")
        .into_iter()
        .chain(pfc_verify::evidence::fuzz::adversary_replay_files(&cert, adversary, &s, "adv"));
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    for (name, found) in [("cx", envelope), ("adv", adversary.envelope)] {
        let sc = pfc_models::scenario::load(&dir.join(format!("{name}.toml"))).unwrap();
        assert_eq!(sc.system.duration, 3000.0, "{name}: the rigid mode's horizon");
        let tr = pfc_models::simulate_pattern(&sc.system, &sc.pattern, sc.bounds, pfc_models::SimOptions::default())
            .unwrap();
        let replayed = pfc_verify::evidence::envelope::linearised_envelope(&tr, &sc.system.formation, 0.01);
        assert_eq!(replayed.to_bits(), found.to_bits(), "{name}: replay {replayed} vs found {found}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `fuzz --theorem linearised` from the command line: δ and c from Theorem L's checked
/// certificate, the cases and the adversary pass, and the output says what is judged and that
/// the theorem is linearised.
#[test]
fn fuzz_theorem_linearised_passes_from_the_command_line_and_says_it_is_linearised() {
    let dir = std::env::temp_dir().join(format!("pfc-fuzz-linearised-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let args = ["fuzz", "--property", "theorem2", "--theorem", "linearised", "--dt", "0.05"];
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_pfc"))
        .args(args)
        .args(["--budget", "6", "--json", "--out", dir.join("json").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["theorem"], "linearised");
    assert_eq!(r["certified"]["theorem"], "linearised");
    let (lo, hi, c) =
        (r["interval"][0].as_f64().unwrap(), r["interval"][1].as_f64().unwrap(), r["c_squared"].as_f64().unwrap());
    assert_eq!(lo, 0.0);
    assert!(hi > 20.0 && hi < 69.4, "Theorem L's δ from τ_lo = 0, below the proven-unreachable 69.4 s: {hi}");
    assert!(c > 1.0 && c.is_finite() && r["certified"]["constant"].as_f64() == Some(c), "{r}");
    assert!(!r["outcome"]["failed"].as_bool().unwrap(), "{r}");
    assert_eq!(r["outcome"]["adversary"].as_array().unwrap().len(), 4);
    assert!(r["evidence"].as_str().unwrap().contains("not a proof"));
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_pfc"))
        .args(args)
        .args(["--delta", "40", "--budget", "2", "--out", dir.join("text").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    for says in ["theorem linearised", "certified on [0, 40] s", "c² = ", "greedy adversary", "not a proof"] {
        assert!(text.contains(says), "`{says}` missing from:\n{text}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The planted error from the command line: `--widen 4` fails with exit code 1 and writes the
/// shrunk case and the adversary's run, which `simulate --scenario` replays.
#[test]
fn fuzz_theorem_linearised_fails_with_widened_delays_and_writes_replayable_scenarios() {
    let dir = std::env::temp_dir().join(format!("pfc-fuzz-linearised-widen-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("out");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_pfc"))
        .args(["fuzz", "--property", "theorem2", "--theorem", "linearised", "--budget", "1", "--dt", "0.05"])
        .args(["--widen", "4", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("left c²·e^(−2βt)J(0)"));
    for name in ["counterexample", "adversary-counterexample"] {
        let replay = std::process::Command::new(env!("CARGO_BIN_EXE_pfc"))
            .args(["simulate", "--scenario", out.join(format!("{name}.toml")).to_str().unwrap()])
            .args(["--out", dir.join(name).to_str().unwrap()])
            .output()
            .unwrap();
        assert!(replay.status.success(), "{name}: {}", String::from_utf8_lossy(&replay.stderr));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// An interval Theorem L does not certify is refused before any simulation (usage error, exit
/// code 2), and so is N = 13.
#[test]
fn fuzz_theorem_linearised_refuses_uncertified_intervals_and_more_than_twelve_agents() {
    let dir = std::env::temp_dir().join(format!("pfc-fuzz-linearised-refused-{}", std::process::id()));
    let out = dir.join("never");
    let base = ["fuzz", "--property", "theorem2", "--theorem", "linearised", "--budget", "2", "--dt", "0.05"];
    for (extra, says) in [
        (&["--delta", "100"][..], "Theorem L does not certify [0, 100] s"),
        (&["--delta", "40", "--tau-lo", "150"][..], "Theorem L does not certify [150, 190] s"),
        (&["--n", "13", "--gain", "1e-3"][..], "at most N = 12"),
    ] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_pfc"))
            .args(base)
            .args(extra)
            .args(["--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(says), "{extra:?}: `{err}` should say `{says}`");
        assert!(!out.exists(), "{extra:?}: nothing is written");
    }
}

/// A run of Theorem L's adversary that cannot be simulated is kept with its error and never
/// counted as inside the bound (the command then fails: a failed run is not a pass).
#[test]
fn theorem_l_adversary_keeps_runs_that_error_out_and_does_not_pass_them() {
    let cert = Certified { judged: Judged::Linearised { tau_lo: 0.0, constant: 26.0 }, delta: 40.0, ..planted(1.0) };
    let s = FuzzSettings { dt: -1.0, ..settings(1) };
    let runs = pfc_verify::evidence::fuzz::linearised_adversary(&cert, &s, &mut |_| {});
    assert_eq!(runs.len(), 4);
    for r in &runs {
        assert!(r.error.is_some() && r.envelope.is_nan() && !r.leaves, "{r:?}");
    }
    assert!(pfc_verify::evidence::fuzz::linearised_adversary(&planted(1.0), &s, &mut |_| {}).is_empty());
}
