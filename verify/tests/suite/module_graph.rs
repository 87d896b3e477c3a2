//! The layers of the verify crate: report → claims → evidence → the vocabulary (verdict,
//! findings, paper, error) → analysis → models. The report (registry, summary, cross-claim
//! tables) may use every layer below it and nothing uses the report; no claim imports another
//! claim, the shared machinery imports no claim, and the vocabulary imports neither.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`, recursively.
fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(sources(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    out.sort();
    out
}

/// Where a file sits: `("claims", Some("lemma2"))`, `("evidence", Some("fuzz"))`, or a
/// top-level module such as `("verdict", None)`.
fn place(src: &Path, file: &Path) -> (String, Option<String>) {
    let rel: Vec<String> = file
        .strip_prefix(src)
        .unwrap()
        .iter()
        .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    match rel.as_slice() {
        [layer, unit, ..] if unit != "mod" => (layer.clone(), Some(unit.clone())),
        [layer, ..] => (layer.clone(), None),
        [] => unreachable!(),
    }
}

/// The `crate::a::b` paths a file names outside comments and test modules, as `(a, b)`; and
/// whether it names `super::` outside a folder of its own.
fn crate_paths(file: &Path) -> BTreeSet<(String, String)> {
    let text = std::fs::read_to_string(file).unwrap();
    let code = text.split("#[cfg(test)]").next().unwrap_or("");
    let ident = |s: &str| s.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect::<String>();
    let mut out = BTreeSet::new();
    for line in code.lines().filter(|l| !l.trim_start().starts_with("//")) {
        for part in line.split("crate::").skip(1) {
            let first = ident(part);
            let second = part.strip_prefix(&format!("{first}::")).map(ident).unwrap_or_default();
            out.insert((first, second));
        }
    }
    out
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn no_claim_imports_another_and_the_machinery_imports_no_claim() {
    let src = src();
    let mut violations = Vec::new();
    let mut claims_seen = BTreeSet::new();
    let mut report_seen = BTreeSet::new();
    for file in sources(&src) {
        let (layer, unit) = place(&src, &file);
        let name = file.strip_prefix(&src).unwrap().display().to_string();
        for (first, second) in crate_paths(&file) {
            if violates(&layer, unit.as_deref(), &first, &second) {
                violations.push(format!("{name} uses crate::{first}::{second}"));
            }
        }
        // `super::` in a top-level claim file reaches the other claims
        let text = std::fs::read_to_string(&file).unwrap();
        let code = text.split("#[cfg(test)]").next().unwrap_or("");
        if layer == "claims" && file.parent() == Some(&src.join("claims")) && code.contains("super::") {
            violations.push(format!("{name} uses super:: (another claim)"));
        }
        if layer == "claims" {
            claims_seen.extend(unit);
        } else if layer == "report" {
            report_seen.extend(unit);
        }
    }
    assert!(violations.is_empty(), "layering broken:\n{}", violations.join("\n"));
    assert!(claims_seen.len() >= 10, "the test must see the claims: {claims_seen:?}");
    for unit in ["registry", "summary", "paper_table"] {
        assert!(report_seen.contains(unit), "the test must see the report's {unit}: {report_seen:?}");
    }
}

/// Whether a file of `layer` (and `unit` inside it) may not name `crate::first::second`.
fn violates(layer: &str, unit: Option<&str>, first: &str, second: &str) -> bool {
    match (layer, first) {
        // the report composes everything below it
        ("report", _) => false,
        // nothing below the report uses it
        (_, "report") => true,
        // a claim may use evidence and the vocabulary, and its own folder only
        ("claims", "claims") => unit != Some(second),
        ("claims", _) => false,
        // the shared machinery uses the vocabulary and itself
        ("evidence", f) => f == "claims",
        // the vocabulary uses only the vocabulary
        (_, f) => f == "claims" || f == "evidence" && layer != "error",
    }
}

/// The rules can fail: the report above everything, nothing below it reaching up.
#[test]
fn the_report_may_use_every_layer_and_no_layer_may_use_the_report() {
    assert!(!violates("report", Some("registry"), "claims", "limits"));
    assert!(!violates("report", Some("summary"), "evidence", "shared"));
    assert!(violates("claims", Some("limits"), "report", "registry"));
    assert!(violates("evidence", Some("shared"), "report", "summary"));
    assert!(violates("findings", None, "report", "summary"));
    assert!(violates("claims", Some("theorem_l"), "claims", "limits"), "Theorem L may not import the limits claim");
    assert!(!violates("claims", Some("theorem_l"), "evidence", "linear"));
}

/// The test can fail: a planted import of one claim by another is caught.
#[test]
fn a_claim_importing_another_is_caught() {
    let dir = std::env::temp_dir().join(format!("pfc-module-graph-{}", std::process::id()));
    let claims = dir.join("claims");
    std::fs::create_dir_all(&claims).unwrap();
    std::fs::write(claims.join("lemma1.rs"), "use crate::claims::lemma2::run::RunSpec;\n").unwrap();
    let paths = crate_paths(&claims.join("lemma1.rs"));
    let (layer, unit) = place(&dir, &claims.join("lemma1.rs"));
    assert_eq!((layer.as_str(), unit.as_deref()), ("claims", Some("lemma1")));
    assert!(paths.contains(&("claims".to_string(), "lemma2".to_string())), "{paths:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}
