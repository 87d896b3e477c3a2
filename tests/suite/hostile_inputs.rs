//! Hostile input, round two: no abort, no hang, no vacuous certificate, and messages that say
//! what to fix. Every run is guarded (a cap on address space, a time limit: a hang fails the
//! test instead of blocking it).

use std::path::Path;
use std::process::Output;
use std::time::{Duration, Instant};

use crate::common::{pfc_capped, pfc_guarded, scratch, stderr, write, HANG, SHORT};

/// Runs `pfc` in the temporary folder (a relative `--out never` that a bug would create lands
/// there, not in the repository).
fn run(args: &[&str]) -> Output {
    run_env(args, &[])
}

fn run_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    pfc_guarded(&std::env::temp_dir(), args, env, HANG)
}

/// Exit code 2, a message that mentions each of `says`, no panic and no abort.
fn refused(o: &Output, says: &[&str], what: &str) {
    for s in if says.is_empty() { &[""][..] } else { says } {
        crate::common::refused(o, s, what);
    }
}

/// A well-formed Theorem 2′ certificate of the N circle (radius 6 m, H = Σ‖c_ji‖²), with
/// identity multipliers: a check runs on it (and does not prove it).
fn certificate(n: usize) -> String {
    let f = pfc_models::Formation::circle(n, 6.0).unwrap();
    let eye = serde_json::json!([[1.0, 0.0], [0.0, 1.0]]);
    serde_json::to_string_pretty(&serde_json::json!({
        "theorem": "corrected", "tau_lo": 0.0, "tau_hi": 10.0, "N": n, "K": 5e-3, "beta": 0.01, "delta": 10.0,
        "H": f.assumption1_sum_at_target(),
        "points": f.points().iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
        "mu": 1.0, "mus": vec![1.0; n - 1],
        "S": vec![eye.clone(); n * (n - 1)], "S_lambda": vec![eye; n * (n - 1)],
    }))
    .unwrap()
}

/// A certificate that `max-delay` proves, written into `dir`.
fn proven_certificate(dir: &Path) -> serde_json::Value {
    let path = dir.join("proven.json");
    let o =
        // H = H₀ (not the default H₀/4): the tests scale H up from the largest the formation holds
        run(&["max-delay", "--n", "4", "--gain", "5e-3", "--tau-lo", "0", "--h", "1152", "--certificate-out", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

/// `SHORT` with `[initial]` at the given points.
fn starting_at(points: &[(f64, f64)]) -> String {
    let list: Vec<String> = points.iter().map(|(x, y)| format!("[{x:?}, {y:?}]")).collect();
    SHORT.replace("kind = \"paper\"\nseed = 1", &format!("kind = \"points\"\npoints = [{}]", list.join(", ")))
}

#[test]
fn certify_refuses_from_n_a_certificate_whose_check_would_not_fit_the_memory_limit() {
    let dir = scratch("certify-large");
    let n45 = write(&dir, "n45.json", &certificate(45));
    let start = Instant::now();
    refused(&run(&["certify", "--certificate", &n45]), &["N = 45", "up to N =", "PFC_MAX_MEMORY_MIB"], "N = 45");
    assert!(start.elapsed() < Duration::from_secs(5), "refused only after {:?}", start.elapsed());
    // a file larger than any certificate the check can hold is not even read
    let n100 = write(&dir, "n100.json", &certificate(100));
    refused(&run(&["certify", "--certificate", &n100]), &["bytes", "PFC_MAX_MEMORY_MIB"], "N = 100");
    // the file cap and the check follow the limit: N = 8 is checked (exit 1: identity
    // multipliers prove nothing), and refused at a limit of 1 MiB
    let n8 = write(&dir, "n8.json", &certificate(8));
    let o = run(&["certify", "--certificate", &n8]);
    assert_eq!(o.status.code(), Some(1), "N = 8 is checked: {}", stderr(&o));
    let o = run_env(&["certify", "--certificate", &n8], &[("PFC_MAX_MEMORY_MIB", "1")]);
    refused(&o, &["limit of 1 MiB"], "N = 8 at 1 MiB");
}

#[test]
fn huge_n_is_refused_from_n_alone_at_once_with_a_remedy_that_exists() {
    let commands: [&[&str]; 4] = [
        &["max-delay", "--gain", "5e-3", "--tau-lo", "0"],
        &["synthesize", "--tau-lo", "0"],
        &["max-rate", "--gain", "5e-3", "--tau-lo", "0", "--tau-hi", "10"],
        &["fuzz", "--property", "theorem2", "--out", "never"],
    ];
    for command in commands {
        for n in ["100000", "100000000", "1000000000", "18446744073709551615"] {
            let mut args = command.to_vec();
            args.extend(["--n", n]);
            let start = Instant::now();
            let o = pfc_guarded(&scratch("huge-n"), &args, &[], Duration::from_secs(20));
            let what = args.join(" ");
            refused(&o, &[&format!("N = {n}"), "PFC_MAX_MEMORY_MIB"], &what);
            assert!(
                !stderr(&o).contains("--formulation decomposed"),
                "{what}: it is decomposed already: {}",
                stderr(&o)
            );
            assert!(start.elapsed() < Duration::from_secs(5), "{what}: refused only after {:?}", start.elapsed());
        }
    }
    // where the decomposed formulation would fit, it is the advice
    let o = run(&["max-delay", "--n", "8", "--gain", "5e-3", "--tau-lo", "0", "--formulation", "full"]);
    refused(&o, &["--formulation decomposed"], "N = 8, full");
}

#[test]
fn a_start_whose_cost_would_overflow_is_refused_not_reported_as_diverged() {
    let dir = scratch("overflow");
    let out = dir.join("out");
    for scale in [1e308, 1e200, 1e154] {
        let text = starting_at(&[(scale, 0.0), (0.0, scale), (-scale, 0.0), (0.0, -scale)]);
        let scenario = write(&dir, "s.toml", &text);
        let o = run(&["simulate", "--scenario", &scenario, "--out", out.to_str().unwrap()]);
        refused(&o, &["initial positions", "overflow"], &format!("start at {scale:e}"));
    }
    let scenario = write(&dir, "s.toml", &SHORT.replace("radius = 6.0", "radius = 1e300"));
    refused(&run(&["simulate", "--scenario", &scenario]), &["radius", "overflow"], "radius 1e300");
    assert!(!out.exists(), "nothing written");
    // just inside the limit the run is computed, and converging positions are not divergence
    let scale = 1e149;
    let text = starting_at(&[(scale, 0.0), (0.0, scale), (-scale, 0.0), (0.0, -scale)]);
    let scenario = write(&dir, "s.toml", &text);
    let o = run(&["simulate", "--scenario", &scenario, "--out", out.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["summary"]["diverged"], false, "{}", v["summary"]);
    assert!(out.join("trajectories.svg").is_file());
    // a figure of data no axis can show is an error, not a panic or an endless tick loop
    let chart = pfc::render::figures::Chart { title: "t", x_label: "x", y_label: "y", log_y: false };
    let wide = pfc::render::figures::Series { label: "s".into(), points: vec![(0.0, -1.7e308), (1.0, 1.7e308)] };
    assert!(pfc::render::figures::line_chart(&chart, &[wide]).is_err());
}

#[test]
fn max_rate_refuses_a_tolerance_below_the_float_spacing_and_its_bisection_ends() {
    let base = ["max-rate", "--n", "4", "--gain", "5e-3", "--tau-lo", "0", "--tau-hi", "8"];
    for tolerance in ["1e-17", "0", "1", "NaN"] {
        let mut args = base.to_vec();
        args.extend(["--rate-tolerance", tolerance]);
        refused(
            &pfc_guarded(&std::env::temp_dir(), &args, &[], Duration::from_secs(30)),
            &["--rate-tolerance"],
            tolerance,
        );
    }
    let mut args = base.to_vec();
    args.extend(["--rate-tolerance", "1e-12", "--json"]);
    let o = pfc_guarded(&std::env::temp_dir(), &args, &[], Duration::from_secs(60));
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["lmi_solves"].as_u64().unwrap() <= 45, "{}", v["lmi_solves"]);
}

#[test]
fn a_fifo_as_scenario_replay_file_or_certificate_is_refused_at_once() {
    let dir = scratch("fifo");
    let fifo = dir.join("fifo");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let fifo_s = fifo.to_str().unwrap();
    let limit = Duration::from_secs(10);
    let o = pfc_guarded(&dir, &["simulate", "--scenario", fifo_s], &[], limit);
    refused(&o, &["not a regular file"], "FIFO scenario");
    let replay = SHORT.replace("pattern = \"random\"\nseed = 2\ndwell = 1.0", "pattern = \"replay\"\nfile = \"fifo\"");
    let scenario = write(&dir, "r.toml", &replay);
    refused(
        &pfc_guarded(&dir, &["simulate", "--scenario", &scenario], &[], limit),
        &["not a regular file"],
        "FIFO replay",
    );
    refused(
        &pfc_guarded(&dir, &["certify", "--certificate", fifo_s], &[], limit),
        &["not a regular file"],
        "FIFO cert",
    );
}

#[test]
fn certify_applies_the_hypotheses_of_the_design_commands_to_h() {
    let dir = scratch("certify-h");
    let cert = proven_certificate(&dir);
    let h = cert["H"].as_f64().unwrap();
    let mut cases: Vec<(String, serde_json::Value)> = Vec::new();
    for factor in [1.01, 10.0, 1e6] {
        let mut c = cert.clone();
        c["H"] = serde_json::json!(h * factor);
        cases.push((format!("H x {factor}"), c));
    }
    let mut c = cert.clone();
    c["H"] = serde_json::json!(1e300);
    cases.push(("H = 1e300".into(), c));
    let mut c = cert.clone();
    let half: Vec<[f64; 2]> = c["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_f64().unwrap() / 2.0, p[1].as_f64().unwrap() / 2.0])
        .collect();
    c["points"] = serde_json::json!(half);
    cases.push(("points x 0.5, H kept".into(), c));
    for (what, c) in cases {
        let path = write(&dir, "c.json", &c.to_string());
        refused(&run(&["certify", "--certificate", &path]), &["cannot hold near the formation"], &what);
    }
    let path = write(&dir, "c.json", &cert.to_string());
    assert_eq!(run(&["certify", "--certificate", &path]).status.code(), Some(0), "the certificate itself is proven");
}

#[test]
fn a_run_that_starts_at_the_formation_says_nothing_to_decay_instead_of_fitting_noise() {
    let dir = scratch("at-formation");
    let f = pfc_models::Formation::circle(4, 6.0).unwrap();
    let points: Vec<(f64, f64)> = f.points().iter().map(|p| (p.x, p.y)).collect();
    let scenario = write(&dir, "s.toml", &starting_at(&points));
    let o = run(&["simulate", "--scenario", &scenario, "--out", dir.join("a").to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let s = &v["summary"];
    assert_eq!(s["at_formation"], true, "{s}");
    assert!(s["error_decay_rate"].is_null() && s["final_cost_ratio"].is_null(), "no rate fitted to noise: {s}");
    let o = run(&["simulate", "--scenario", &scenario, "--out", dir.join("b").to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("at the formation: nothing to decay") && !text.contains("decay rate of"), "{text}");
    // a start one metre off is not the formation
    let moved: Vec<(f64, f64)> = points.iter().map(|(x, y)| (x + 1.0, *y)).collect();
    let scenario = write(&dir, "m.toml", &starting_at(&[moved[0], points[1], points[2], points[3]]));
    let o = run(&["simulate", "--scenario", &scenario, "--out", dir.join("c").to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["summary"]["at_formation"], false);
}

#[test]
fn synthesize_that_certifies_no_gain_says_so_and_exits_with_code_1() {
    let dir = scratch("no-gain");
    let cert = dir.join("cert.json");
    let args = ["synthesize", "--n", "4", "--algorithm", "printed", "--tau-lo", "150", "--certificate-out"];
    let mut json = args.to_vec();
    json.extend([cert.to_str().unwrap(), "--json"]);
    let o = run(&json);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["K"].is_null(), "no gain: K is null, got {}", v["K"]);
    assert!(stderr(&o).contains("no gain certified"), "{}", stderr(&o));
    assert!(!cert.exists(), "no certificate written");
    let mut human = args.to_vec();
    human.push(cert.to_str().unwrap());
    let o = run(&human);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("no gain certified") && !text.contains("K = 0.0000e0"), "{text}");
}

#[test]
fn duplicate_keys_are_refused_in_certificates_and_in_json_scenarios() {
    let dir = scratch("duplicates");
    let cert = proven_certificate(&dir);
    let text = cert.to_string().replacen('{', "{\"K\": 1.0,", 1);
    let path = write(&dir, "dup.json", &text);
    refused(&run(&["certify", "--certificate", &path]), &["\"K\"", "twice"], "certificate");
    let scenario = r#"{"name": "j",
        "formation": {"kind": "circle", "n": 4, "radius": 6.0},
        "initial": {"kind": "paper", "seed": 1},
        "controller": {"gain": 5e-3, "gamma": 1.0},
        "delay": {"lo": 12.0, "hi": 18.0, "pattern": "constant", "tau": 15.0, "tau": 18.0},
        "simulation": {"duration": 30.0, "dt": 0.05}}"#;
    let path = write(&dir, "s.json", scenario);
    refused(&run(&["simulate", "--scenario", &path, "--out", "never"]), &["\"tau\"", "twice"], "JSON scenario");
    let toml = SHORT.replace("gain = 5e-3", "gain = 5e-3\ngain = 1.0");
    let path = write(&dir, "s.toml", &toml);
    refused(&run(&["simulate", "--scenario", &path, "--out", "never"]), &["gain"], "TOML scenario");
}

#[test]
fn out_of_range_numbers_name_the_flag_instead_of_a_solver_failure() {
    let base = ["max-delay", "--n", "4"];
    let cases: [(&[&str], &str); 4] = [
        (&["--gain", "1e300", "--tau-lo", "0"], "--gain"),
        (&["--gain", "1e-300", "--tau-lo", "0"], "--gain"),
        (&["--gain", "5e-3", "--tau-lo", "1e6"], "--tau-lo"),
        (&["--gain", "5e-3", "--tau-mean", "1e6"], "--tau-mean"),
    ];
    for (extra, flag) in cases {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        let o = run(&args);
        refused(&o, &[flag], &args.join(" "));
        assert!(!stderr(&o).contains("SDP solver failed"), "{}", stderr(&o));
    }
}

#[test]
fn numbers_in_messages_are_never_hundreds_of_digits() {
    let dir = scratch("digits");
    let mut probes: Vec<Vec<String>> = [
        &["max-delay", "--n", "4", "--gain", "5e-3", "--beta", "-1e300", "--tau-lo", "0"][..],
        &["max-delay", "--n", "4", "--gain", "5e-3", "--tau-lo", "-1e300"],
        &["max-delay", "--n", "4", "--gain", "1e300", "--tau-lo", "0"],
        &["max-delay", "--n", "4", "--gain", "5e-3", "--tau-lo", "0", "--h", "1e300"],
        &["max-rate", "--n", "4", "--gain", "5e-3", "--tau-lo", "1", "--tau-hi", "-1e300"],
        &["max-rate", "--n", "4", "--gain", "5e-3", "--tau-lo", "0", "--tau-hi", "1", "--rate-tolerance", "1e300"],
        &["fuzz", "--property", "theorem2", "--gain", "-1e300", "--delta", "10", "--out", "never"],
        &["fuzz", "--property", "theorem2", "--beta", "-1e300", "--out", "never"],
        &["fuzz", "--property", "theorem2", "--delta", "-1e300", "--out", "never"],
        &["fuzz", "--property", "theorem2", "--gamma", "1e300", "--delta", "10", "--out", "never"],
        &["fuzz", "--property", "theorem2", "--widen", "-1e300", "--delta", "10", "--out", "never"],
        &["fuzz", "--property", "theorem2", "--tau-lo", "-1e300", "--out", "never"],
    ]
    .iter()
    .map(|a| a.iter().map(|s| s.to_string()).collect())
    .collect();
    let scenario_edits = [
        ("gamma = 1.0", "gamma = 1e300"),
        ("dt = 0.05", "dt = 1e-300"),
        ("duration = 30.0", "duration = 1e300"),
        ("pattern = \"random\"\nseed = 2\ndwell = 1.0", "pattern = \"constant\"\ntau = 1e300"),
        ("lo = 12.0", "lo = -1e300"),
        ("seed = 1\n[controller]", "seed = 1\nd_max = 1e300\n[controller]"),
        ("gain = 5e-3", "gain = -1e300"),
    ];
    for (k, (from, to)) in scenario_edits.iter().enumerate() {
        let path = write(&dir, &format!("s{k}.toml"), &SHORT.replace(from, to));
        probes.push(vec!["simulate".into(), "--scenario".into(), path, "--out".into(), "never".into()]);
    }
    for probe in probes {
        let args: Vec<&str> = probe.iter().map(String::as_str).collect();
        let o = run(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{}: {err}", args.join(" "));
        let longest = err.split(|c: char| !c.is_ascii_digit()).map(str::len).max().unwrap_or(0);
        assert!(longest < 25, "{}: a {longest}-digit number in `{err}`", args.join(" "));
    }
}

#[test]
fn messages_blame_the_input_that_is_wrong() {
    let dir = scratch("blame");
    let o = run(&["max-rate", "--n", "4", "--gain", "5e-3", "--tau-lo", "NaN", "--tau-hi", "1"]);
    refused(&o, &["--tau-lo"], "--tau-lo NaN");
    assert!(!stderr(&o).contains("--tau-hi"), "{}", stderr(&o));
    let o = run(&["max-delay", "--n", "4", "--radius", "1e300", "--gain", "5e-3", "--tau-lo", "0"]);
    refused(&o, &["radius"], "--radius 1e300");
    assert!(!stderr(&o).contains("got inf"), "{}", stderr(&o));
    let sinusoid = SHORT
        .replace("lo = 12.0\nhi = 18.0", "lo = 0.5\nhi = 1.0")
        .replace("pattern = \"random\"\nseed = 2\ndwell = 1.0", "pattern = \"sinusoid\"\nperiod = 1e-320");
    let path = write(&dir, "sin.toml", &sinusoid);
    let o = run(&["simulate", "--scenario", &path, "--out", "never"]);
    refused(&o, &["period"], "period 1e-320");
    assert!(!stderr(&o).contains("inf"), "{}", stderr(&o));
    // a JSON scenario with a byte-order mark is read as JSON
    let json = "\u{feff}".to_string()
        + r#"{"name": "bom", "formation": {"kind": "circle", "n": 4, "radius": 6.0},
        "initial": {"kind": "paper", "seed": 1}, "controller": {"gain": 5e-3, "gamma": 1.0},
        "delay": {"lo": 12.0, "hi": 18.0, "pattern": "constant", "tau": 15.0},
        "simulation": {"duration": 30.0, "dt": 0.05}}"#;
    let path = write(&dir, "bom.json", &json);
    let o = run(&["simulate", "--scenario", &path, "--out", dir.join("bom").to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // a certificate that cannot be read is not called a scenario
    for what in [dir.to_str().unwrap(), "/nonexistent/cert.json"] {
        let o = run(&["certify", "--certificate", what]);
        refused(&o, &["certificate"], what);
        assert!(!stderr(&o).contains("scenario"), "{}", stderr(&o));
    }
}

#[test]
fn long_input_is_cut_in_messages_names_must_be_visible_and_long_out_names_fit() {
    let dir = scratch("long");
    let deep = format!("a = {}{}\n", "[".repeat(100_000), "]".repeat(100_000));
    let path = write(&dir, "deep.toml", &deep);
    let o = run(&["simulate", "--scenario", &path, "--out", "never"]);
    refused(&o, &[], "100 000-deep TOML");
    assert!(o.stderr.len() < 4000, "the message echoes {} bytes", o.stderr.len());
    for name in ["evil\u{202e}txt.toml", "zero\u{200b}width", "bom\u{feff}"] {
        let path = write(&dir, "n.toml", &SHORT.replace("name = \"short\"", &format!("name = \"{name}\"")));
        refused(&pfc_guarded(&dir, &["simulate", "--scenario", &path], &[], HANG), &["name", "invisible"], name);
    }
    assert!(!dir.join("out").exists());
    let long = dir.join("x".repeat(250));
    let path = write(&dir, "s.toml", SHORT);
    let o = run(&["simulate", "--scenario", &path, "--out", long.to_str().unwrap()]);
    assert!(o.status.success(), "a legal 250-byte folder name: {}", stderr(&o));
    assert!(long.join("summary.json").is_file());
    let o = run(&["simulate", "--scenario", &path, "--out", long.to_str().unwrap()]);
    assert!(o.status.success(), "and it is replaced again: {}", stderr(&o));
}

#[test]
fn a_scenario_listing_a_huge_formation_is_refused_before_it_is_parsed() {
    let dir = scratch("many-points");
    let points: Vec<String> = (0..600_000).map(|i| format!("[{i}.5, {}.25]", 2 * i)).collect();
    let text = SHORT.replace(
        "kind = \"circle\"\nn = 4\nradius = 6.0",
        &format!("kind = \"points\"\npoints = [{}]", points.join(", ")),
    );
    let path = write(&dir, "big.toml", &text);
    // parsing it would take half a GiB: with 256 MiB of address space only a refusal before
    // parsing passes
    let o = pfc_capped(&dir, &["simulate", "--scenario", &path, "--out", "never"], &[], HANG, 256 << 20);
    refused(&o, &["N = 600000", "PFC_MAX_MEMORY_MIB"], "600 000 points");
}

#[test]
fn pfc_max_memory_mib_is_validated_and_limits_replay_tables_too() {
    let dir = scratch("memory-env");
    let scenario = write(&dir, "s.toml", SHORT);
    for value in ["abc", "-1", "", "0", "1.5"] {
        let o = run_env(&["simulate", "--scenario", &scenario, "--out", "never"], &[("PFC_MAX_MEMORY_MIB", value)]);
        refused(&o, &["PFC_MAX_MEMORY_MIB", &format!("{value:?}")], &format!("PFC_MAX_MEMORY_MIB={value:?}"));
    }
    let labels = pfc_models::PairOrder::new(4).delay_labels().join(",");
    let mut csv = format!("t,{labels}\n");
    for k in 0..100_000 {
        csv += &format!("{},{}\n", k as f64 * 1e-3, ["15"; 12].join(","));
    }
    write(&dir, "d.csv", &csv);
    let replay = SHORT.replace("pattern = \"random\"\nseed = 2\ndwell = 1.0", "pattern = \"replay\"\nfile = \"d.csv\"");
    let scenario = write(&dir, "r.toml", &replay);
    let o = run(&["simulate", "--scenario", &scenario, "--out", dir.join("ok").to_str().unwrap()]);
    assert!(o.status.success(), "the replay runs under the default limit: {}", stderr(&o));
    let never = dir.join("never");
    for limit in ["2", "8"] {
        let args = ["simulate", "--scenario", &scenario, "--out", never.to_str().unwrap()];
        let o = run_env(&args, &[("PFC_MAX_MEMORY_MIB", limit)]);
        refused(&o, &["replay", &format!("limit of {limit} MiB")], &format!("replay under {limit} MiB"));
    }
    assert!(!never.exists());
}
