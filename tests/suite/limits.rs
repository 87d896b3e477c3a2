//! `pfc limits`: both ends of a bracket, ordered, in JSON and in words, and a refuting run that
//! `simulate` replays and that leaves the envelope e^(−2βt) J(0) (docs/limits.md, Theorem U).

use crate::common::{pfc, refused, scratch};

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(out.status.success() || out.status.code() == Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

/// The largest `J(t) e^{2βt} / J(0)` of a `simulate` run, from its time series (J of the current
/// best α: `error_over_error0` squared).
fn largest_envelope_ratio(dir: &std::path::Path, beta: f64) -> f64 {
    let text = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let mut rows = text.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let (t, e) = (0, header.iter().position(|h| *h == "error_over_error0").unwrap());
    rows.map(|r| r.split(',').collect::<Vec<_>>())
        .map(|c| c[e].parse::<f64>().unwrap().powi(2) * (2.0 * beta * c[t].parse::<f64>().unwrap()).exp())
        .fold(0.0, f64::max)
}

/// τ_lo = 0, N = 4, K = 5e-3, β = 0.01: Theorem 2′ certifies about 24 s, an equal-delay shape
/// root refutes about 69 s, the ends are ordered, and the refuting pattern, replayed by
/// `simulate`, leaves the envelope within its horizon.
#[test]
fn limits_brackets_delta_from_both_sides_and_its_replay_leaves_the_envelope() {
    let dir = scratch("limits-delta");
    let out_dir = dir.join("limits");
    let out = pfc(&[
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
        out_dir.to_str().unwrap(),
        "--json",
    ]);
    let v = json(&out);
    let gaps = v["gap"].as_array().unwrap();
    assert_eq!(gaps.len(), 3, "Theorem 2′, N and L: {}", v["gap"]);
    for gap in gaps {
        let certified = gap["certified"].as_f64().unwrap();
        let refuted = gap["refuted"].as_f64().unwrap();
        assert!(certified > 5.0 && refuted > 60.0 && certified < refuted, "{gap}");
    }
    assert_eq!(gaps[0]["theorem"], "corrected");
    assert_eq!(v["certified"]["corrected"]["value"], gaps[0]["certified"]);
    assert!(v["certified"]["local"]["region"].is_object(), "Theorem N's end names its region");
    assert_eq!(v["refuted"]["obstruction"]["pattern"]["kind"], "equal");
    let root = &v["refuted"]["obstruction"]["proof"]["root"];
    assert!(root["re"].as_f64().unwrap() - root["radius"].as_f64().unwrap() > -0.01, "{root}");
    let sim = dir.join("sim");
    let run = pfc(&[
        "simulate",
        "--scenario",
        out_dir.join("refutation.toml").to_str().unwrap(),
        "--out",
        sim.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let ratio = largest_envelope_ratio(&sim, 0.01);
    assert!(ratio > 1.0, "the replay stays inside the envelope: {ratio}");
}

/// τ̄ = 150 s: nothing certified, refuted at the search floor through the rigid leak, and the
/// words say it is not conservatism.
#[test]
fn limits_says_when_certifying_nothing_is_right() {
    let dir = scratch("limits-rigid");
    let out = pfc(&[
        "limits",
        "--n",
        "4",
        "--gain",
        "5e-3",
        "--beta",
        "0.01",
        "--tau-mean",
        "150",
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("corrected  none certified by Theorem 2′"), "{text}");
    assert!(text.contains("rigid rotation decays slower than β"), "{text}");
    assert!(text.contains("not conservatism"), "{text}");
}

/// Over all gains on 120–180 s: Theorem 2′'s best on its grid lies below the rate no gain
/// reaches, which lies below the paper's β = 0.01.
#[test]
fn limits_over_all_gains_proves_that_no_gain_reaches_the_papers_rate_on_120_to_180_seconds() {
    let v = json(&pfc(&["limits", "--n", "4", "--tau-lo", "120", "--tau-hi", "180", "--json"]));
    let bound = v["refuted"]["beta_at_least"].as_f64().unwrap();
    let best = v["certified"]["corrected"]["value"].as_f64().unwrap();
    assert!(best < bound && bound < 0.01, "certified {best}, refuted {bound}");
}

#[test]
fn limits_without_a_bracket_to_draw_says_what_to_give() {
    refused(&pfc(&["limits", "--n", "4", "--gain", "5e-3"]), "choose a bracket", "limits without β or τ_hi");
    refused(
        &pfc(&["limits", "--n", "4", "--gain", "5e-3", "--beta", "0.01", "--tau-lo", "0", "--tau-hi", "9"]),
        "--beta brackets δ",
        "β with τ_hi",
    );
}
