//! Hostile input is refused: unsafe names, mixed output folders, inputs that would
//! exhaust memory or never end, unwritable stdout, and silent wrong successes.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::{listing, pfc, pfc_in, refused, scratch, stderr, write, SHORT};

#[test]
fn scenario_names_that_would_escape_the_output_folder_are_rejected() {
    let dir = scratch("names");
    let work = dir.join("a").join("b");
    std::fs::create_dir_all(&work).unwrap();
    let absolute = dir.join("abs").display().to_string();
    for name in [absolute.as_str(), "../../x", "sub/dir", "back\\\\slash", "two\\nlines", "bell\\u0007", "..", ""] {
        let scenario = write(&dir, "s.toml", &SHORT.replace("name = \"short\"", &format!("name = \"{name}\"")));
        let o = pfc_in(&work, &["simulate", "--scenario", &scenario]);
        refused(&o, "name", name);
    }
    assert!(!dir.join("abs").exists() && !dir.join("x").exists(), "{:?}", listing(&dir));
    assert!(!work.join("out").exists(), "nothing written under out/");
}

#[test]
fn two_runs_into_one_folder_at_once_leave_one_whole_set_and_no_temporary_files() {
    let dir = scratch("race");
    let a = write(&dir, "a.toml", &SHORT.replace("name = \"short\"", "name = \"run-a\""));
    let b =
        write(&dir, "b.toml", &SHORT.replace("name = \"short\"", "name = \"run-b\"").replace("seed = 2", "seed = 5"));
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    for _ in 0..4 {
        let spawn = |s: &str| {
            Command::new(env!("CARGO_BIN_EXE_pfc"))
                .args(["simulate", "--scenario", s, "--out", out_s])
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        };
        let (pa, pb) = (spawn(&a), spawn(&b));
        for p in [pa, pb] {
            let o = p.wait_with_output().unwrap();
            assert!(o.status.success(), "{}", stderr(&o));
        }
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        let name = summary["name"].as_str().unwrap().to_string();
        for svg in ["trajectories.svg", "cost.svg", "speed.svg", "alpha.svg"] {
            let text = std::fs::read_to_string(out.join(svg)).unwrap();
            assert!(text.contains(&name), "{svg} is not from the run {name} that wrote summary.json");
        }
        assert_eq!(
            listing(&out),
            [
                ".pfc-manifest.json",
                "alpha.svg",
                "cost.svg",
                "speed.svg",
                "summary.json",
                "timeseries.csv",
                "trajectories.svg"
            ]
        );
        assert_eq!(listing(&dir), ["a.toml", "b.toml", "out"], "staging folders or partial files left beside");
    }
}

#[test]
fn an_output_folder_holding_other_files_is_refused_and_left_whole() {
    let dir = scratch("foreign");
    let scenario = write(&dir, "s.toml", SHORT);
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("thesis.tex"), "mine").unwrap();
    let o = pfc(&["simulate", "--scenario", &scenario, "--out", out.to_str().unwrap()]);
    refused(&o, "thesis.tex", "foreign file in --out");
    assert_eq!(listing(&out), ["thesis.tex"]);
    assert_eq!(listing(&dir), ["out", "s.toml"]);
}

#[test]
fn runs_that_would_exhaust_memory_are_refused_at_once_naming_the_limit() {
    let dir = scratch("memory");
    let cases = [("duration = 30.0", "duration = 1e6"), ("n = 4", "n = 20000")];
    for (from, to) in cases {
        let scenario = write(&dir, "s.toml", &SHORT.replace(from, to));
        let start = Instant::now();
        let o = pfc(&["simulate", "--scenario", &scenario, "--out", dir.join("never").to_str().unwrap()]);
        refused(&o, "PFC_MAX_MEMORY_MIB", to);
        assert!(stderr(&o).contains("2048 MiB"), "{to}: {}", stderr(&o));
        assert!(start.elapsed() < Duration::from_secs(20), "{to} took {:?}", start.elapsed());
    }
    // the limit is the one documented knob: lowering it refuses even a small run
    let scenario = SHORT.replace("duration = 30.0", "duration = 3000.0");
    let scenario = write(&dir, "s.toml", &scenario);
    let o = Command::new(env!("CARGO_BIN_EXE_pfc"))
        .args(["simulate", "--scenario", &scenario, "--out", dir.join("never").to_str().unwrap()])
        .env("PFC_MAX_MEMORY_MIB", "1")
        .output()
        .unwrap();
    refused(&o, "limit of 1 MiB", "PFC_MAX_MEMORY_MIB=1");
    for extra in [&["--n", "3000"][..], &["--budget", "4000000000"][..]] {
        let mut args = vec!["fuzz", "--property", "theorem2", "--delta", "10", "--out", "never"];
        args.extend_from_slice(extra);
        let o = pfc_in(&dir, &args);
        refused(&o, "PFC_MAX_MEMORY_MIB", &format!("fuzz {extra:?}"));
    }
    assert!(!dir.join("never").exists());
}

#[cfg(unix)]
#[test]
fn endless_and_oversized_input_files_are_refused_without_reading_them_whole() {
    let dir = scratch("files");
    let start = Instant::now();
    refused(&pfc(&["simulate", "--scenario", "/dev/zero"]), "not a text file", "/dev/zero scenario");
    let replay =
        SHORT.replace("pattern = \"random\"\nseed = 2\ndwell = 1.0", "pattern = \"replay\"\nfile = \"/dev/zero\"");
    let scenario = write(&dir, "r.toml", &replay);
    refused(&pfc(&["simulate", "--scenario", &scenario]), "not a text file", "/dev/zero replay");
    assert!(start.elapsed() < Duration::from_secs(10), "took {:?}", start.elapsed());
    let huge = format!("{SHORT}\n{}", "# padding padding padding padding padding padding padding\n".repeat(300_000));
    let scenario = write(&dir, "huge.toml", &huge);
    refused(&pfc(&["simulate", "--scenario", &scenario]), "limit", "17 MB scenario");
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_stdout_is_an_error_with_exit_code_2_not_a_panic() {
    let dir = scratch("full");
    let scenario = write(&dir, "s.toml", SHORT);
    let out = dir.join("out");
    let runs: [Vec<&str>; 4] = [
        vec!["--help"],
        vec!["simulate", "--scenario", &scenario, "--out", out.to_str().unwrap()],
        vec!["simulate", "--scenario", &scenario, "--out", out.to_str().unwrap(), "--json"],
        vec!["fuzz", "--property", "frame-invariance", "--budget", "2", "--delta", "10", "--dt", "0.5", "--out"],
    ];
    for mut args in runs {
        let fuzz_out = dir.join("fuzz");
        if args[0] == "fuzz" {
            args.push(fuzz_out.to_str().unwrap());
        }
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_pfc")).args(&args).stdout(full).output().unwrap();
        refused(&o, "cannot write to standard output", &args.join(" "));
    }
}

#[test]
fn dt_must_divide_duration() {
    let dir = scratch("grid");
    let scenario = write(&dir, "s.toml", &SHORT.replace("duration = 30.0", "duration = 30.01"));
    refused(&pfc(&["simulate", "--scenario", &scenario, "--out", "never"]), "does not divide", "30.01 / 0.05");
}

#[test]
fn two_d_vectors_with_extra_elements_are_rejected_in_toml() {
    let dir = scratch("vectors");
    let text = SHORT.replace(
        "kind = \"circle\"\nn = 4\nradius = 6.0",
        "kind = \"points\"\npoints = [[0.0, 0.0], [1.0, 0.0, 5.0], [0.0, 1.0]]",
    );
    let scenario = write(&dir, "s.toml", &text);
    refused(&pfc(&["simulate", "--scenario", &scenario, "--out", "never"]), "exactly 2", "[1, 0, 5]");
}

#[test]
fn a_replay_header_in_another_pair_order_is_rejected() {
    let dir = scratch("replay");
    let csv =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("counterexamples/fuzz.delays.csv")).unwrap();
    let text = SHORT
        .replace("lo = 12.0\nhi = 18.0", "lo = 100.0\nhi = 170.0")
        .replace("pattern = \"random\"\nseed = 2\ndwell = 1.0", "pattern = \"replay\"\nfile = \"d.csv\"")
        .replace("duration = 30.0", "duration = 20.0");
    let scenario = write(&dir, "s.toml", &text);
    write(&dir, "d.csv", &csv);
    let o = pfc(&["simulate", "--scenario", &scenario, "--out", dir.join("ok").to_str().unwrap()]);
    assert!(o.status.success(), "the toolkit's own header is accepted: {}", stderr(&o));
    write(&dir, "d.csv", &csv.replacen("tau_2_1,tau_3_1", "tau_1_2,tau_3_1", 1));
    refused(&pfc(&["simulate", "--scenario", &scenario, "--out", "never"]), "order of (9)", "swapped header");
}

/// A `fuzz` run whose property fails: Theorem 2's conclusion without the predictor (γ = 0).
const FAILING_FUZZ: [&str; 15] = [
    "fuzz",
    "--property",
    "theorem2",
    "--theorem",
    "paper",
    "--gamma",
    "0",
    "--gain",
    "5e-3",
    "--delta",
    "10",
    "--budget",
    "16",
    "--dt",
    "0.05",
];

#[test]
fn fuzz_exits_with_code_1_when_its_property_fails_and_names_beta() {
    let dir = scratch("fuzz");
    let out = dir.join("out");
    let mut all = FAILING_FUZZ.to_vec();
    all.extend(["--out", out.to_str().unwrap()]);
    let o = pfc(&all);
    assert_eq!(o.status.code(), Some(1), "γ = 0 must fail: {}", stderr(&o));
    assert!(stderr(&o).contains("failed"), "{}", stderr(&o));
    assert!(out.join("counterexample.toml").is_file() && out.join("worst.toml").is_file());
    let o = pfc(&["fuzz", "--property", "theorem2", "--beta", "0", "--delta", "10", "--out", "never"]);
    refused(&o, "β", "--beta 0");
    assert!(!stderr(&o).contains("gain K"), "{}", stderr(&o));
}

#[test]
fn every_committed_scenario_still_loads() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut count = 0;
    for sub in ["scenarios", "counterexamples", "tests/regressions"] {
        for entry in std::fs::read_dir(root.join(sub)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                pfc_models::scenario::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                count += 1;
            }
        }
        if sub == "scenarios" {
            assert!(count >= 12, "Section 6 needs 12 scenario files, found {count}");
        }
    }
    assert!(count >= 19, "found {count}");
}

#[test]
fn a_replay_scenario_off_the_step_grid_is_refused_like_any_other() {
    let dir = scratch("replay-grid");
    let csv =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("counterexamples/fuzz.delays.csv")).unwrap();
    write(&dir, "d.csv", &csv);
    let text = SHORT
        .replace("lo = 12.0\nhi = 18.0", "lo = 100.0\nhi = 170.0")
        .replace("pattern = \"random\"\nseed = 2\ndwell = 1.0", "pattern = \"replay\"\nfile = \"d.csv\"");
    let scenario = write(&dir, "s.toml", &text.replace("duration = 30.0", "duration = 20.01"));
    refused(&pfc(&["simulate", "--scenario", &scenario, "--out", "never"]), "does not divide", "replay off the grid");
    let scenario = write(&dir, "s.toml", &text.replace("duration = 30.0", "duration = 20.0"));
    let o = pfc(&["simulate", "--scenario", &scenario, "--out", dir.join("ok").to_str().unwrap()]);
    assert!(o.status.success(), "on the grid it runs: {}", stderr(&o));
}

#[test]
fn replaying_a_fuzz_counterexample_prints_the_fuzzers_metric_bit_for_bit() {
    let dir = scratch("fuzz-replay");
    let out = dir.join("out");
    let mut all = FAILING_FUZZ.to_vec();
    all.extend(["--json", "--out", out.to_str().unwrap()]);
    let o = pfc(&all);
    assert_eq!(o.status.code(), Some(1), "γ = 0 must fail: {}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("--json prints one JSON object");
    let printed = v["outcome"]["counterexample"][1].as_f64().expect("the counterexample's decay rate");
    let scenario = out.join("counterexample.toml");
    let o = pfc(&[
        "simulate",
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        dir.join("r").to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "the replay runs (its duration is on the step grid): {}", stderr(&o));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let replayed = s["summary"]["error_decay_rate"].as_f64().expect("a fitted rate");
    assert_eq!(replayed.to_bits(), printed.to_bits(), "replay {replayed:e} vs fuzz {printed:e}");
}

#[test]
fn design_commands_print_tiny_and_huge_numbers_in_scientific_notation() {
    let out = pfc(&["max-rate", "--gain", "5e-3", "--n", "4", "--tau-lo", "1e-7", "--tau-hi", "2e-7"]);
    let text = String::from_utf8_lossy(&out.stdout);
    // exit 1 when nothing is certified on so short an interval; the summary is printed either way
    assert!(matches!(out.status.code(), Some(0 | 1)), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("delays in [1e-7, 2e-7] s"), "{text}");
    assert!(!text.contains("0.0000001"), "{text}");
}
