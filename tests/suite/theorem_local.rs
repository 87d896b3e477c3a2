//! `--theorem local` (Theorem N, docs/theorem-local.md) on the command line: the design
//! commands print the region and c′, `certify` checks a `local` certificate (its region too),
//! a tampered one fails first with its condition, and `fuzz --theorem local` is refused.

use crate::common::{pfc, pfc_in, scratch, stderr};

#[test]
fn max_delay_with_theorem_local_prints_the_region_and_its_certificate_recertifies() {
    let dir = scratch("theorem-local");
    let o = pfc_in(
        &dir,
        &[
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
            "local",
            "--certificate-out",
            "n.json",
        ],
    );
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{text}{}", stderr(&o));
    assert!(text.contains("δ_N        56 s") && text.contains("region     ‖y(0)‖ ≤ r* = "), "{text}");
    assert!(text.contains("J(t) ≤ c′² e^(−2βt) J(0) with c′ = "), "{text}");
    let cert = std::fs::read_to_string(dir.join("n.json")).unwrap();
    assert!(cert.contains("\"theorem\": \"local\""));
    let ok = pfc_in(&dir, &["certify", "--certificate", "n.json", "--json"]);
    assert!(ok.status.success(), "{}", stderr(&ok));
    let json: serde_json::Value = serde_json::from_slice(&ok.stdout).unwrap();
    assert_eq!(json["theorem"], "local");
    assert!(json["certificate"]["region"]["radius"].as_f64().unwrap() > 0.0);
    let tampered = cert.replace("\"beta\": 0.01", "\"beta\": 0.02");
    std::fs::write(dir.join("bad.json"), tampered).unwrap();
    let bad = pfc_in(&dir, &["certify", "--certificate", "bad.json"]);
    let text = String::from_utf8_lossy(&bad.stdout);
    assert_eq!(bad.status.code(), Some(1), "{text}");
    assert!(text.starts_with("NOT proven: certificate of Theorem N") && !text.contains("holds for"), "{text}");
}

#[test]
fn fuzz_with_theorem_local_is_refused_with_the_reason() {
    let o = pfc(&["fuzz", "--property", "theorem2", "--theorem", "local", "--budget", "2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not built yet"), "{}", stderr(&o));
}
