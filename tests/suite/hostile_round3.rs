//! Hostile input, round three (issue 27): Theorem L's certificates, flags and limits, `limits`,
//! `fuzz` and output paths held to the rules the older commands keep — refusals at once and
//! naming the limit, no flag accepted and ignored, a certificate parsed by its own format.

use std::path::Path;
use std::process::{Command, Output};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use crate::common::{listing, pfc, pfc_in, refused, scratch, stderr, write, SHORT};

/// How long a refusal may take, process start included (the rule is 0.1 s of work; a debug
/// binary's start on a loaded machine is given the rest).
const AT_ONCE: Duration = Duration::from_millis(1500);

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Runs `pfc args`, asserts a refusal (exit 2) that mentions `says`, fast.
fn refused_at_once(args: &[&str], says: &str) -> Output {
    let start = Instant::now();
    let o = pfc(args);
    let took = start.elapsed();
    refused(&o, says, &format!("{args:?}"));
    assert!(took < AT_ONCE, "{args:?} took {took:?}");
    o
}

/// One Theorem L certificate of the N = 4 circle (K = 5e-3, β = 0.01, from τ_lo = 0), made once.
fn theorem_l_certificate() -> serde_json::Value {
    static CERT: OnceLock<serde_json::Value> = OnceLock::new();
    CERT.get_or_init(|| {
        let dir = scratch("round3-cert");
        let path = dir.join("l.json");
        let o = pfc(&[
            "max-delay",
            "--n",
            "4",
            "--gain",
            "5e-3",
            "--tau-lo",
            "0",
            "--theorem",
            "linearised",
            "--certificate-out",
            path.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
    })
    .clone()
}

fn certify(dir: &Path, name: &str, cert: &serde_json::Value, json: bool) -> Output {
    let path = write(dir, name, &cert.to_string());
    let mut args = vec!["certify", "--certificate", path.as_str()];
    if json {
        args.push("--json");
    }
    pfc(&args)
}

#[test]
fn theorem_l_certificates_carry_their_tag_and_old_untagged_files_are_still_checked() {
    let dir = scratch("round3-tag");
    let cert = theorem_l_certificate();
    assert_eq!(cert["theorem"], "linearised", "{cert}");
    let o = certify(&dir, "tagged.json", &cert, false);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("PROVEN"), "{}", stdout(&o));
    let mut old = cert.clone();
    old.as_object_mut().unwrap().remove("theorem");
    let o = certify(&dir, "untagged.json", &old, false);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// A hand edit of a certificate.
type Edit = Box<dyn Fn(&mut serde_json::Value)>;

#[test]
fn malformed_theorem_l_certificates_are_refused_naming_their_own_fields_with_exit_2() {
    let dir = scratch("round3-malformed");
    let cert = theorem_l_certificate();
    let edits: Vec<(&str, Edit)> = vec![
        ("theta missing", Box::new(|c| drop(c.as_object_mut().unwrap().remove("theta")))),
        ("theta a string", Box::new(|c| c["theta"] = "0.5".into())),
        ("N negative", Box::new(|c| c["N"] = (-4).into())),
        ("N 1e20", Box::new(|c| c["N"] = 1e20.into())),
        ("a D block of 2 numbers", Box::new(|c| c["scalings"][0] = serde_json::json!([1.0, 0.0]))),
        ("a D block of 4 numbers", Box::new(|c| c["scalings"][0] = serde_json::json!([1.0, 0.0, 1.0, 2.0]))),
        ("a point with 3 coordinates", Box::new(|c| c["points"][0] = serde_json::json!([1.0, 0.0, 2.0]))),
        ("an added H", Box::new(|c| c["H"] = 1.0.into())),
        ("K negative", Box::new(|c| c["K"] = (-5e-3).into())),
        ("tau_hi below tau_lo", Box::new(|c| c["tau_hi"] = (-1.0).into())),
        ("frequencies decreasing", Box::new(|c| c["frequencies"] = serde_json::json!([0.0, 2.0, 1.0]))),
        ("a scaling block missing", Box::new(|c| drop(c["scalings"].as_array_mut().unwrap().pop()))),
    ];
    for (what, edit) in edits {
        let mut c = cert.clone();
        edit(&mut c);
        let o = certify(&dir, "bad.json", &c, false);
        refused(&o, "Theorem L", what);
        let err = stderr(&o);
        assert!(!err.contains("S_lambda") && !err.contains("mus,"), "{what}: the LMI's fields named: {err}");
    }
    let mut tagged_unknown = cert.clone();
    tagged_unknown["theorem"] = "lineraised".into();
    refused(&certify(&dir, "bad.json", &tagged_unknown, false), "linearised", "an unknown tag");
}

#[test]
fn a_failing_theorem_l_certificate_says_so_first_names_the_failed_condition_and_holds_for_nothing() {
    let dir = scratch("round3-failing");
    let mut cert = theorem_l_certificate();
    cert["theta"] = (cert["theta"].as_f64().unwrap() * 0.3).into();
    let o = certify(&dir, "low-theta.json", &cert, false);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.starts_with("NOT proven"), "{text}");
    assert!(text.contains("failed     the condition is not proven"), "{text}");
    assert!(!text.contains("holds for") && !text.contains("proven for the linearised loop"), "{text}");
    assert!(!stderr(&o).contains('Ω') && stderr(&o).contains("not proven"), "{}", stderr(&o));
    let o = certify(&dir, "low-theta.json", &cert, true);
    assert_eq!(o.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["proven"], false);
    assert!(v["failure"].as_str().unwrap().contains("not proven"), "{v}");
    assert!(v["holds_for"].is_null(), "{v}");
}

/// A Theorem L certificate of `n` circle agents with `frequencies` grid points (not a proof:
/// its limits are checked before its proof).
fn synthetic(n: usize, frequencies: usize) -> serde_json::Value {
    let points: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / n as f64;
            [6.0 * a.cos(), 6.0 * a.sin()]
        })
        .collect();
    serde_json::json!({
        "theorem": "linearised", "N": n, "K": 5e-3, "beta": 0.01, "tau_lo": 0.0, "tau_hi": 10.0,
        "points": points, "theta": 0.9, "scalings": vec![[1.0, 0.0, 1.0]; n * (n - 1)],
        "frequencies": (0..frequencies).map(|k| k as f64 * 1e-3).collect::<Vec<_>>(),
    })
}

#[test]
fn theorem_l_certificates_beyond_twelve_agents_or_the_cost_limit_are_refused_at_once() {
    let dir = scratch("round3-limits");
    for n in [13, 20, 60, 100] {
        let path = write(&dir, "big.json", &synthetic(n, 50).to_string());
        let o = refused_at_once(&["certify", "--certificate", &path], "N = 12");
        assert!(stderr(&o).contains(&format!("N = {n}")), "{}", stderr(&o));
    }
    let path = write(&dir, "fine.json", &synthetic(12, 150_000).to_string());
    refused_at_once(&["certify", "--certificate", &path], "operations");
}

#[test]
fn a_cheap_theorem_l_certificate_on_a_fine_grid_is_checked_not_refused_by_the_lmi_file_cap() {
    let dir = scratch("round3-fine");
    let mut cert = theorem_l_certificate();
    // 40 000 points: each proven interval split into equal parts (a finer cover of the same line)
    let coarse: Vec<f64> = cert["frequencies"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let parts = 40_000 / (coarse.len() - 1) + 1;
    let mut fine = vec![0.0];
    for w in coarse.windows(2) {
        for k in 1..=parts {
            fine.push(if k == parts { w[1] } else { w[0] + (w[1] - w[0]) * k as f64 / parts as f64 });
        }
    }
    assert!(fine.len() >= 40_000);
    cert["frequencies"] = serde_json::json!(fine);
    let o = certify(&dir, "fine.json", &cert, false);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn flags_theorem_l_does_not_use_are_refused_naming_it() {
    let base = ["max-delay", "--n", "4", "--gain", "5e-3", "--tau-lo", "0", "--theorem", "linearised"];
    for extra in [&["--h", "1"][..], &["--formulation", "full"], &["--algorithm", "printed"], &["--algorithm", "fast"]]
    {
        let args: Vec<&str> = base.iter().chain(extra).copied().collect();
        refused_at_once(&args, "Theorem L");
    }
    let rate = ["max-rate", "--n", "4", "--gain", "5e-3", "--tau-lo", "0", "--tau-hi", "10", "--theorem", "linearised"];
    for extra in [&["--rate-tolerance", "1e-9"][..], &["--rate-tolerance", "NaN"], &["--h", "2"]] {
        let args: Vec<&str> = rate.iter().chain(extra).copied().collect();
        refused_at_once(&args, "Theorem L");
    }
    refused_at_once(
        &["fuzz", "--property", "frame-invariance", "--theorem", "linearised", "--budget", "2", "--out", "never"],
        "Theorem L",
    );
    refused_at_once(
        &[
            "fuzz",
            "--property",
            "theorem2",
            "--theorem",
            "linearised",
            "--beta",
            "1e-308",
            "--budget",
            "2",
            "--out",
            "never",
        ],
        "not a result",
    );
    assert!(!Path::new("never").exists());
}

#[test]
fn theorem_l_validates_beta_gain_and_delays_before_searching_and_blames_no_rigid_rotation() {
    let delay = |beta: &str, gain: &str, place: &str, at: &str| {
        vec![
            "max-delay".to_string(),
            "--n".into(),
            "4".into(),
            "--gain".into(),
            gain.into(),
            "--beta".into(),
            beta.into(),
            place.into(),
            at.into(),
            "--theorem".into(),
            "linearised".into(),
        ]
    };
    let cases = [
        (delay("0", "5e-3", "--tau-lo", "0"), "--beta"),
        (delay("-0.01", "5e-3", "--tau-lo", "0"), "--beta"),
        (delay("NaN", "5e-3", "--tau-lo", "0"), "--beta"),
        (delay("inf", "5e-3", "--tau-lo", "0"), "--beta"),
        (delay("1e-308", "5e-3", "--tau-lo", "0"), "not a result"),
        (delay("0.01", "0", "--tau-lo", "0"), "--gain"),
        (delay("0.01", "NaN", "--tau-lo", "0"), "--gain"),
        (delay("0.01", "-inf", "--tau-lo", "0"), "--gain"),
        (delay("0.01", "5e-3", "--tau-lo", "-1"), "--tau-lo"),
        (delay("0.01", "5e-3", "--tau-lo", "NaN"), "--tau-lo"),
        (delay("0.01", "5e-3", "--tau-mean", "-5"), "--tau-mean"),
        (delay("0.01", "5e-3", "--tau-mean", "0"), "--tau-mean"),
    ];
    for (args, says) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = refused_at_once(&args, says);
        assert!(!stderr(&o).contains("rigid rotation"), "{args:?}: {}", stderr(&o));
    }
    let rate =
        ["max-rate", "--n", "4", "--gain", "5e-3", "--tau-lo", "20", "--tau-hi", "20", "--theorem", "linearised"];
    refused_at_once(&rate, "zero width");
}

#[test]
fn limits_refuses_more_than_twelve_agents_and_wide_all_gain_intervals_at_once() {
    for n in ["13", "20", "40", "59"] {
        refused_at_once(&["limits", "--n", n, "--gain", "5e-3", "--beta", "0.01", "--tau-lo", "0"], "N = 12");
        refused_at_once(&["limits", "--n", n, "--tau-lo", "120", "--tau-hi", "180"], "N = 12");
    }
    refused_at_once(&["limits", "--n", "4", "--tau-lo", "0", "--tau-hi", "20"], "τ_hi/τ_lo");
    refused_at_once(&["limits", "--n", "2", "--tau-lo", "0", "--tau-hi", "20"], "τ_hi/τ_lo");
    refused_at_once(&["limits", "--n", "2", "--tau-lo", "0", "--tau-hi", "1e-9"], "τ_hi/τ_lo");
    refused_at_once(&["limits", "--n", "4", "--tau-lo", "1", "--tau-hi", "1000"], "τ_hi/τ_lo");
    refused_at_once(&["limits", "--n", "12", "--tau-lo", "120", "--tau-hi", "180"], "N = 8");
}

#[test]
fn limits_validates_its_numbers_and_says_when_h0_underflows() {
    let d = |k: &str, b: &str, at: &str| {
        ["limits", "--n", "4", "--gain", k, "--beta", b, "--tau-mean", at].map(String::from)
    };
    for (args, says) in [
        (d("0", "0.01", "150"), "--gain"),
        (d("5e-3", "NaN", "150"), "--beta"),
        (d("5e-3", "0.01", "-5"), "--tau-mean"),
        (d("5e-3", "0.01", "0"), "--tau-mean"),
    ] {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        refused_at_once(&args, says);
    }
    let o = refused_at_once(
        &["limits", "--n", "4", "--radius", "1e-300", "--gain", "5e-3", "--beta", "0.01", "--tau-lo", "0"],
        "H₀",
    );
    assert!(!stderr(&o).contains("must be > 0, got 0"), "{}", stderr(&o));
}

#[test]
fn limits_over_all_gains_prints_no_capped_estimate_as_a_result_and_exits_1_when_nothing_is_proven() {
    let o = pfc(&["limits", "--n", "2", "--tau-lo", "1e-9", "--tau-hi", "2e-9"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stdout(&o).contains("no estimate of the supremum"), "{}", stdout(&o));
    assert!(!stdout(&o).contains("estimate of the supremum 10"), "{}", stdout(&o));
    assert!(stderr(&o).contains("neither end of the bracket is proven"), "{}", stderr(&o));
}

#[test]
fn limits_prints_tiny_numbers_briefly() {
    let dir = scratch("round3-tiny");
    let o =
        pfc_in(&dir, &["limits", "--n", "4", "--gain", "5e-3", "--beta", "0.01", "--tau-mean", "1e-308", "--out", "o"]);
    let all = stdout(&o) + &stderr(&o);
    assert!(!all.contains("0000000000000000000000"), "a number written out in full: {all}");
    assert!(!all.contains("panicked"), "{all}");
}

#[cfg(unix)]
#[test]
fn limits_says_what_it_wrote_when_stdout_fails_and_why_a_replay_is_at_another_beta() {
    let dir = scratch("round3-full");
    let out = dir.join("o");
    let args =
        ["limits", "--n", "4", "--gain", "5e-4", "--tau-lo", "120", "--tau-hi", "180", "--out", out.to_str().unwrap()];
    let o = Command::new(env!("CARGO_BIN_EXE_pfc"))
        .args(args)
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("the refuting run was written to"), "{}", stderr(&o));
    assert!(out.join("refutation.toml").exists());
    let o = pfc(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("why: β = "), "{}", stdout(&o));
    assert!(!stdout(&o).contains("after about 0 s"), "{}", stdout(&o));
    let o = pfc(&[
        "limits",
        "--n",
        "4",
        "--gain",
        "5e-3",
        "--beta",
        "0.01",
        "--tau-lo",
        "0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("why: at the refuted δ = 69.44 s"), "{}", stdout(&o));
}

#[test]
fn fuzz_refuses_a_zero_or_nan_step_and_an_absurd_widening_by_their_flags() {
    for (extra, says) in [
        (&["--dt", "NaN"][..], "--dt"),
        (&["--dt", "0"], "--dt"),
        (&["--widen", "1e308"], "--widen"),
        (&["--widen", "0.5"], "--widen"),
    ] {
        let mut args = vec!["fuzz", "--property", "theorem2", "--delta", "10", "--budget", "2", "--out", "never"];
        args.extend_from_slice(extra);
        let o = refused_at_once(&args, says);
        assert!(!stderr(&o).contains("MiB") && !stderr(&o).contains("inf s"), "{extra:?}: {}", stderr(&o));
    }
}

#[test]
fn a_small_fuzz_budget_says_what_it_can_and_cannot_find() {
    let dir = scratch("round3-budget");
    let o = pfc_in(
        &dir,
        &[
            "fuzz",
            "--property",
            "theorem2",
            "--theorem",
            "paper",
            "--delta",
            "1",
            "--budget",
            "2",
            "--dt",
            "0.1",
            "--out",
            "o",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("coverage   2 random cases find only"), "{}", stdout(&o));
    assert!(stdout(&o).contains("can go unseen"), "{}", stdout(&o));
}

#[test]
fn output_paths_below_a_file_at_a_file_at_the_root_or_in_a_missing_folder_are_refused_at_once() {
    let dir = scratch("round3-paths");
    let scenario = write(&dir, "s.toml", SHORT);
    let file = write(&dir, "results.csv", "mine");
    let below = format!("{file}/run");
    let o = refused_at_once(&["simulate", "--scenario", &scenario, "--out", &below], "not a folder");
    assert!(!stderr(&o).contains("os error"), "{}", stderr(&o));
    for at in [file.as_str(), "/dev/full"] {
        let o = refused_at_once(&["report", "--only", "lemma1", "--quick", "--out", at], "not a folder");
        assert!(!stderr(&o).contains("Permission denied"), "{}", stderr(&o));
    }
    let o = refused_at_once(&["simulate", "--scenario", &scenario, "--out", "/"], "root of the file system");
    assert!(!stderr(&o).contains("Permission denied"), "{}", stderr(&o));
    let missing = dir.join("missing").join("c.json");
    refused_at_once(
        &["max-delay", "--n", "4", "--gain", "5e-3", "--tau-lo", "0", "--certificate-out", missing.to_str().unwrap()],
        "does not exist",
    );
    let report = dir.join("report");
    std::fs::create_dir_all(&report).unwrap();
    std::fs::write(report.join("limits.md"), "my notes").unwrap();
    refused_at_once(&["report", "--only", "limits", "--quick", "--out", report.to_str().unwrap()], "limits.md");
    assert_eq!(std::fs::read_to_string(report.join("limits.md")).unwrap(), "my notes");
    assert_eq!(listing(&dir), ["report", "results.csv", "s.toml"]);
}

#[test]
fn an_overflowing_gain_is_refused_and_a_large_finite_velocity_is_not_called_inf() {
    let dir = scratch("round3-scale");
    let out = dir.join("never");
    let scenario = write(&dir, "g.toml", &SHORT.replace("gain = 5e-3", "gain = 1e308"));
    let o = pfc(&["simulate", "--scenario", &scenario, "--out", out.to_str().unwrap()]);
    refused(&o, "controller.gain", "gain 1e308");
    assert!(!out.exists());
    for v in ["1e300", "1e200"] {
        let text = SHORT.replace(
            "dt = 0.05",
            &format!("dt = 0.05\nhistory = \"constant_velocity\"\nvelocities = [[{v}, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]]"),
        );
        let scenario = write(&dir, "v.toml", &text);
        let o = pfc(&["simulate", "--scenario", &scenario, "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{v}: {}", stderr(&o));
        assert!(!stderr(&o).contains("got inf"), "{v}: {}", stderr(&o));
        assert!(!out.exists());
    }
}

#[test]
fn simulate_beyond_the_machine_with_a_raised_memory_limit_fails_cleanly() {
    let dir = scratch("round3-huge");
    let scenario = write(&dir, "h.toml", &SHORT.replace("n = 4", "n = 100000"));
    let o = Command::new(env!("CARGO_BIN_EXE_pfc"))
        .args(["simulate", "--scenario", &scenario, "--out", dir.join("never").to_str().unwrap()])
        .env("PFC_MAX_MEMORY_MIB", "1000000000")
        .output()
        .unwrap();
    refused(&o, "memory", "N = 1e5 at a limit of 1e9 MiB");
    assert!(!dir.join("never").exists());
}
