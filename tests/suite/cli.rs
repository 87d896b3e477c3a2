//! The command-line program end to end: outputs, JSON, and bad input.

use std::path::Path;

use crate::common::{pfc, scratch, write, SHORT};

fn write_scenario(dir: &Path, text: &str) -> String {
    write(dir, "s.toml", text)
}

#[test]
fn simulate_writes_csv_summary_and_figures_and_json_on_request() {
    let dir = scratch("ok");
    let scenario = write_scenario(&dir, SHORT);
    let out = dir.join("out");
    let o = pfc(&["simulate", "--scenario", &scenario, "--out", out.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("--json prints one JSON object");
    assert_eq!(v["summary"]["n"], 4);
    for f in ["timeseries.csv", "summary.json", "trajectories.svg", "cost.svg", "speed.svg", "alpha.svg"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(csv.starts_with("t,J_over_J0,error_over_error0,assumption1_sum,q1_x"));
    assert_eq!(
        csv.lines().count(),
        1 + 600 / 10 + 1,
        "header + a sample every 10 of the 600 steps, both ends included"
    );
}

#[test]
fn simulate_is_byte_deterministic() {
    let dir = scratch("det");
    let scenario = write_scenario(&dir, SHORT);
    let (a, b) = (dir.join("a"), dir.join("b"));
    for d in [&a, &b] {
        assert!(pfc(&["simulate", "--scenario", &scenario, "--out", d.to_str().unwrap()]).status.success());
    }
    for f in ["timeseries.csv", "summary.json", "trajectories.svg", "cost.svg"] {
        assert_eq!(std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap(), "{f} differs");
    }
}

#[test]
fn bad_scenarios_fail_with_a_message_and_write_nothing() {
    let dir = scratch("bad");
    let cases = [
        ("n = 4", "n = 1", "at least 2"),
        ("lo = 12.0", "lo = 20.0", "tau_lo <= tau_hi"),
        ("dt = 0.05", "dt = -0.05", "dt"),
        ("gain = 5e-3", "gain = nan", "gain"),
        ("dwell = 1.0", "dwell = 1.0\nspeed = 3", "unknown field"),
        (
            "kind = \"circle\"\nn = 4\nradius = 6.0",
            "kind = \"points\"\npoints = [[0.0, 0.0], [1.0, 1.0], [0.0, 0.0]]",
            "coincide",
        ),
    ];
    for (from, to, says) in cases {
        let scenario = write_scenario(&dir, &SHORT.replace(from, to));
        let out = dir.join("never");
        let o = pfc(&["simulate", "--scenario", &scenario, "--out", out.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains(says), "{to}: message `{err}` should mention `{says}`");
        assert!(!err.contains("panicked"), "{to} panicked");
        assert!(!out.exists(), "{to}: output written despite the error");
    }
    let o = pfc(&["simulate", "--scenario", "/no/such/file.toml"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn max_delay_certificate_is_proven_by_certify_and_a_tampered_one_is_not() {
    let dir = scratch("cert");
    let cert = dir.join("cert.json");
    let cert_s = cert.to_str().unwrap();
    let design = ["max-delay", "--n", "4", "--radius", "6", "--gain", "5e-3", "--beta", "0.01"];
    let o = pfc(&[&design[..], &["--tau-lo", "0", "--certificate-out", cert_s, "--json"]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).expect("--json prints one JSON object");
    assert!(report["certified"]["delta_max"].as_f64().unwrap() > 0.0);
    assert_eq!(report["theorem"], "corrected");
    let written: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&cert).unwrap()).unwrap();
    assert_eq!(written["theorem"], "corrected");
    assert_eq!(written["tau_lo"], 0.0);
    assert_eq!(pfc(&["certify", "--certificate", cert_s]).status.code(), Some(0));

    // the same width moved to later delays is not covered: Theorem 2′ depends on τ_lo, τ_hi
    let mut moved = written.clone();
    moved["tau_lo"] = serde_json::json!(100.0);
    moved["tau_hi"] = serde_json::json!(100.0 + written["delta"].as_f64().unwrap());
    std::fs::write(&cert, moved.to_string()).unwrap();
    let o = pfc(&["certify", "--certificate", cert_s]);
    assert_eq!(o.status.code(), Some(1), "a certificate moved to [100, 100 + δ] s must not be proven");
    assert!(String::from_utf8_lossy(&o.stdout).contains("NOT proven"));

    let mut no_theorem = written.clone();
    no_theorem.as_object_mut().unwrap().remove("theorem");
    std::fs::write(&cert, no_theorem.to_string()).unwrap();
    let o = pfc(&["certify", "--certificate", cert_s]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("theorem"));
}

#[test]
fn a_paper_certificate_is_not_valid_for_theorem_2_prime() {
    let dir = scratch("paper-cert");
    let cert = dir.join("paper.json");
    let cert_s = cert.to_str().unwrap();
    let o = pfc(&[
        "max-delay",
        "--n",
        "4",
        "--gain",
        "5e-3",
        "--beta",
        "0.01",
        "--theorem",
        "paper",
        "--tau-mean",
        "150",
        "--certificate-out",
        cert_s,
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut c: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&cert).unwrap()).unwrap();
    assert_eq!(c["theorem"], "paper");
    assert_eq!(pfc(&["certify", "--certificate", cert_s]).status.code(), Some(0));
    c["theorem"] = "corrected".into();
    std::fs::write(&cert, c.to_string()).unwrap();
    let o = pfc(&["certify", "--certificate", cert_s]);
    assert_eq!(o.status.code(), Some(2), "a paper certificate has no S_lambda");
    assert!(String::from_utf8_lossy(&o.stderr).contains("S_lambda"));
    c["S_lambda"] = c["S"].clone();
    std::fs::write(&cert, c.to_string()).unwrap();
    let o = pfc(&["certify", "--certificate", cert_s]);
    assert_eq!(o.status.code(), Some(1), "the paper's δ_max at τ̄ = 150 s is not certified by Theorem 2′");
}

#[test]
fn max_rate_prints_beta_max_and_theorem_2_prime_needs_an_interval() {
    let o = pfc(&["max-rate", "--n", "4", "--gain", "2e-4", "--tau-lo", "120", "--tau-hi", "180", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let beta = r["beta_max"].as_f64().expect("Theorem 2′ certifies a small β here");
    assert!(beta > 0.0 && beta < 4.0 * 2e-4, "{beta}");
    assert!(r["holds_for"]["region"]["j0_below"].as_f64().is_some(), "the default H = H₀/4 gives a region");
    let refuted = r["refuted"]["beta"].as_f64().expect("a proven-unreachable end");
    assert!(refuted > beta, "the bracket is ordered: {beta} < {refuted}");
    let upper = &r["beta_upper"];
    let beta_upper = upper["beta"].as_f64().expect("the bracket's upper end");
    assert!(beta < beta_upper && beta_upper <= 4.0 * 2e-4 * (1.0 + f64::EPSILON), "{upper}");
    assert!(["at_least_nk", "solved"].contains(&upper["evidence"]["kind"].as_str().unwrap()), "{upper}");
    let o = pfc(&["max-rate", "--n", "4", "--gain", "2e-4", "--tau-lo", "120", "--tau-hi", "180"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("bracket") && text.contains("holds for") && text.contains("unreachable"), "{text}");
    assert!(text.matches("infeasible").count() == text.matches("proven infeasible").count(), "{text}");
    let o = pfc(&["max-delay", "--n", "4", "--gain", "5e-3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--tau-mean"));
}

#[test]
fn design_commands_reject_bad_input_with_a_message_and_write_nothing() {
    let dir = scratch("design-bad");
    let cert = dir.join("never.json");
    let base = ["--n", "4", "--radius", "6", "--gain", "5e-3", "--beta", "0.01", "--tau-lo", "0"];
    let cases: [(&str, &str, &str); 6] = [
        ("--tau-lo", "-1", "τ_lo"),
        ("--n", "1", "at least 2"),
        ("--gain", "-5e-3", "gain K"),
        ("--gain", "NaN", "gain K"),
        ("--beta", "-1", "beta"),
        ("--radius", "0", "radius"),
    ];
    for (flag, value, says) in cases {
        let mut args = vec!["max-delay"];
        for pair in base.chunks(2) {
            args.extend([pair[0], if pair[0] == flag { value } else { pair[1] }]);
        }
        args.extend(["--certificate-out", cert.to_str().unwrap()]);
        let o = pfc(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {err}");
        assert!(err.contains(says), "{flag} {value}: message `{err}` should mention `{says}`");
        assert!(!err.contains("panicked"), "{flag} {value} panicked");
        assert!(!cert.exists(), "{flag} {value}: certificate written despite the error");
    }
    let not_json = dir.join("s.toml");
    std::fs::write(&not_json, SHORT).unwrap();
    let o = pfc(&["certify", "--certificate", not_json.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not a certificate"));
}

#[test]
fn fuzz_rejects_bad_numbers_with_a_message_instead_of_panicking() {
    let dir = scratch("fuzz-bad");
    let out = dir.join("never");
    let cases: [(&[&str], &str); 8] = [
        (&["--gain", "0", "--delta", "10"], "gain K"),
        (&["--gain", "-1", "--delta", "10"], "gain K"),
        (&["--beta", "NaN", "--delta", "10"], "β"),
        (&["--delta", "-1"], "δ"),
        (&["--delta", "1e300"], "steps"),
        (&["--widen", "1e300", "--delta", "10"], "--widen"),
        (&["--dt", "1e-9", "--delta", "10"], "steps"),
        (&["--dt", "100", "--delta", "10"], "fewer than 8 steps"),
    ];
    for (extra, says) in cases {
        let mut args = vec!["fuzz", "--property", "theorem2", "--budget", "2", "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = pfc(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(says), "{extra:?}: message `{err}` should mention `{says}`");
        assert!(!err.contains("panicked"), "{extra:?} panicked");
        assert!(!out.exists(), "{extra:?}: output written despite the error");
    }
}

#[test]
fn design_commands_refuse_impossible_h_oversized_lmis_and_conflicting_formations() {
    let o = pfc(&["max-delay", "--n", "4", "--gain", "5e-3", "--tau-lo", "0", "--h", "1e300"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot hold near the formation"));
    let o = pfc(&["max-delay", "--n", "1000", "--gain", "5e-5", "--tau-lo", "0"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("MiB") && err.contains("PFC_MAX_MEMORY_MIB"), "{err}");
    let o = pfc(&["max-delay", "--shape", "twelve", "--gain", "1.7e-3", "--tau-lo", "0", "--formulation", "full"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("decomposed"));
    let o = pfc(&["max-delay", "--shape", "twelve", "--radius", "3", "--gain", "1.7e-3", "--tau-lo", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--radius"));
    let o = pfc(&["certify", "--certificate", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
}

#[test]
fn fuzz_tests_theorem_2_prime_by_default_on_its_certified_interval() {
    let dir = scratch("fuzz-corrected");
    let out = dir.join("out");
    let o = pfc(&["fuzz", "--property", "theorem2", "--budget", "6", "--out", out.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["certified"]["tau_lo"], 0.0, "Theorem 2′'s interval starts at --tau-lo (default 0)");
    let delta = r["certified"]["delta"].as_f64().unwrap();
    assert!(delta > 5.0 && delta < 40.0, "δ′ of N = 4, K = 5e-3 at H = H₀/4: {delta}");
    assert!(r["outcome"]["assumption_failed"].is_u64());
    assert!(!r["outcome"]["failed"].as_bool().unwrap());
    let replay = pfc(&[
        "simulate",
        "--scenario",
        out.join("worst.toml").to_str().unwrap(),
        "--out",
        dir.join("sim").to_str().unwrap(),
    ]);
    assert!(replay.status.success(), "{}", String::from_utf8_lossy(&replay.stderr));
    let o = pfc(&[
        "fuzz",
        "--property",
        "theorem2",
        "--budget",
        "2",
        "--tau-lo",
        "150",
        "--out",
        dir.join("x").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("certifies no delay interval"));
}

#[test]
fn report_only_writes_one_section_into_a_scratch_folder_and_never_report_md() {
    let dir = scratch("report-only");
    let o = crate::common::pfc_in(&dir, &["report", "--only", "cperp", "--quick", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("--json prints one JSON object");
    let claims = v["claims"].as_array().expect("a claims list");
    assert_eq!(claims.len(), 1, "{v}");
    let kinds: Vec<&str> = pfc_verify::Verdict::KINDS.iter().map(|k| k.0).collect();
    assert!(kinds.contains(&claims[0]["verdict"].as_str().unwrap()), "{v}");
    let out = dir.join("out/report-only");
    let section = std::fs::read_to_string(out.join("cperp.md")).expect("the section file in the default folder");
    assert!(section.contains("### (8) returns argmin J_i") && section.contains("**Verdict:**"), "{section}");
    assert!(!section.contains("### Lemma 1"), "only the one claim's section");
    assert!(out.join("figures/cperp-cost.svg").is_file(), "its figure");
    assert!(!dir.join("REPORT.md").exists() && !out.join("REPORT.md").exists(), "REPORT.md is never written");
    assert_eq!(
        v["files"].as_u64(),
        Some(
            std::fs::read_dir(out.join("figures")).unwrap().count() as u64 + 1 + {
                let cx = out.join("counterexamples");
                if cx.is_dir() {
                    std::fs::read_dir(cx).unwrap().count() as u64
                } else {
                    0
                }
            }
        )
    );
}

#[test]
fn report_only_names_the_claim_ids_in_its_help_and_refuses_an_unknown_one() {
    let o = pfc(&["report", "--only", "lemma3"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    for id in pfc_verify::report::claim_ids() {
        assert!(err.contains(id), "the error lists {id}: {err}");
    }
    let help = String::from_utf8_lossy(&pfc(&["report", "--help"]).stdout).to_string();
    for id in ["lemma1", "theorem2-corrected", "gamma0-slow", "section6"] {
        assert!(help.contains(id), "--help lists {id}: {help}");
    }
}

#[test]
fn theorem_l_max_delay_certifies_above_theorem_2_prime_below_the_unreachable_end_and_certify_rechecks_it() {
    let dir = scratch("linearised");
    let cert = dir.join("l.json");
    let o = pfc(&[
        "max-delay",
        "--n",
        "4",
        "--gain",
        "5e-3",
        "--beta",
        "0.01",
        "--tau-lo",
        "0",
        "--theorem",
        "linearised",
        "--certificate-out",
        cert.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let delta = r["certified"]["delta"].as_f64().expect("Theorem L certifies");
    let refuted = r["refuted"]["delta"].as_f64().expect("a proven-unreachable end");
    assert!(delta > 30.0 && delta < refuted, "Theorem L {delta} vs unreachable {refuted}");
    assert!(r["certified"]["c"].as_f64().unwrap() > 1.0);
    assert!(r["holds_for"].as_str().unwrap().contains("linearised"));
    let o = pfc(&["certify", "--certificate", cert.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("rigorous = true"));
    let mut tampered: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&cert).unwrap()).unwrap();
    tampered["theta"] = serde_json::json!(tampered["theta"].as_f64().unwrap() * 0.3);
    std::fs::write(&cert, tampered.to_string()).unwrap();
    let o = pfc(&["certify", "--certificate", cert.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "a lowered θ fails its own check");
    let o = pfc(&["max-delay", "--n", "13", "--gain", "5e-3", "--tau-lo", "0", "--theorem", "linearised"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("N = 12"));
}
