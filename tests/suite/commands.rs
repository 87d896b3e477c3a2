//! Every command REPORT.md and README.md quote works: each `cargo run --release -- …` line
//! parses with the command line's own parser, each `cargo test -p … --test …` names a target
//! and tests that exist, each `cargo bench -p … --bench …` a bench that exists, and the cheap
//! ones (N = 4 designs and simulations, `certify`) run to an answer.

use pfc_verify::{ClaimReport, Command};
use std::path::{Path, PathBuf};
use std::process::Output;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The folder of a workspace package.
fn package_dir(package: &str) -> PathBuf {
    let dir = match package {
        "pfc" => ".",
        "pfc-models" => "models",
        "pfc-analysis" => "analysis",
        "pfc-verify" => "verify",
        "lapack-faer" => "analysis/lapack-faer",
        "pfc-benches" => "benches",
        other => panic!("no package {other} in the workspace"),
    };
    root().join(dir)
}

/// `module::test_name` of every `#[test]` in `tests/<target>/`.
fn test_paths(package: &str, target: &str) -> Vec<String> {
    let dir = package_dir(package).join("tests").join(target);
    assert!(dir.join("main.rs").is_file(), "{package} has no test target {target} ({})", dir.display());
    let mut out = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        let module = path.file_stem().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&path).unwrap();
        for line in text.lines().map(str::trim).filter(|l| l.starts_with("fn ")) {
            let name: String = line[3..].chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            out.push(format!("{module}::{name}"));
        }
    }
    out
}

/// Checks a test command: its target exists and its filter selects at least one test.
fn check_test(package: &str, target: &str, filter: &str) {
    let paths = test_paths(package, target);
    assert!(
        paths.iter().any(|p| p.contains(filter)),
        "`cargo test -p {package} --test {target} {filter}` runs no test"
    );
}

/// A command line split as the shell would (the quoted commands have no quotes).
fn words(line: &str) -> Vec<String> {
    line.split_whitespace().map(String::from).collect()
}

/// Checks one `cargo …` line of a document; returns the `pfc` arguments of a `cargo run` line.
fn check_line(line: &str) -> Option<Vec<String>> {
    let w = words(line);
    let arg = |flag: &str| w.iter().position(|x| x == flag).map(|i| w[i + 1].clone());
    match w.get(1).map(String::as_str) {
        Some("run") => {
            assert_eq!(&w[..4], ["cargo", "run", "--release", "--"], "{line}");
            let args = w[4..].to_vec();
            pfc::cli::parse(&args).unwrap_or_else(|e| panic!("`{line}` does not parse: {e}"));
            Some(args)
        }
        Some("test") => {
            if let (Some(package), Some(target)) = (arg("-p"), arg("--test")) {
                let filter = w.last().filter(|f| !f.starts_with('-') && **f != target).cloned().unwrap_or_default();
                check_test(&package, &target, &filter);
            }
            None
        }
        Some("bench") => {
            let package = arg("-p").unwrap_or_else(|| panic!("`{line}` names no package"));
            if let Some(bench) = arg("--bench") {
                let file = package_dir(&package).join("benches").join(format!("{bench}.rs"));
                assert!(file.is_file(), "`{line}`: no bench {}", file.display());
            }
            None
        }
        _ => panic!("`{line}` is not a cargo command the documents should quote"),
    }
}

/// Whether a `pfc` command is cheap enough to run in a test: N = 4 designs and checks with
/// the fast search, Example 1's N = 4 simulations, `certify`, `fuzz --theorem linearised` on the
/// default N = 4 circle with a budget of at most 200.
fn cheap(args: &[String]) -> bool {
    let has = |s: &str| args.iter().any(|a| a == s);
    match args.first().map(String::as_str) {
        Some(command @ ("max-delay" | "max-rate" | "synthesize")) => {
            let slow_synthesis = command == "synthesize" && has("--tau-mean");
            args.windows(2).any(|w| w[0] == "--n" && w[1] == "4") && !has("printed") && !slow_synthesis
        }
        Some("simulate") => args.iter().any(|a| a.contains("example1-n4")),
        Some("certify") => true,
        // Theorem L's fuzzing of the N = 4 default at a small budget: seconds
        Some("fuzz") => {
            let budget = args.windows(2).find(|w| w[0] == "--budget").and_then(|w| w[1].parse::<u32>().ok());
            args.windows(2).any(|w| w[0] == "--theorem" && w[1] == "linearised")
                && budget.is_some_and(|b| b <= 200)
                && !has("--n")
                && !has("--shape")
        }
        _ => false,
    }
}

/// A scratch folder that sees the repository's scenarios and counterexamples, so that quoted
/// commands run as written without writing into the repository.
fn sandbox(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pfc-commands-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for sub in ["scenarios", "counterexamples"] {
        std::os::unix::fs::symlink(root().join(sub), dir.join(sub)).unwrap();
    }
    dir
}

/// Runs a cheap command in `dir`: it must answer (exit 0, or 1 for "ran and proved nothing").
fn run_cheap(dir: &Path, args: &[String]) {
    let o: Output = std::process::Command::new(env!("CARGO_BIN_EXE_pfc")).args(args).current_dir(dir).output().unwrap();
    let code = o.status.code();
    assert!(
        matches!(code, Some(0 | 1)),
        "`pfc {}` exited with {code:?}: {}",
        args.join(" "),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Every command a claim's section quotes: parsed, its test filter selecting tests, and the
/// cheap ones run.
pub fn check_report_commands(claims: &[ClaimReport]) {
    let dir = sandbox("report");
    for c in claims.iter().flat_map(|r| &r.commands) {
        match c {
            Command::Pfc { args } => {
                pfc::cli::parse(args).unwrap_or_else(|e| panic!("`{c}` does not parse: {e}"));
                if cheap(args) {
                    run_cheap(&dir, args);
                }
            }
            Command::Test { package, target, filter } => check_test(package, target, filter),
        }
        assert_eq!(check_line(&c.to_string()).is_some(), matches!(c, Command::Pfc { .. }), "{c}");
    }
    let replay = Command::simulate("counterexamples/lemma2.toml");
    let Command::Pfc { args } = &replay else { unreachable!() };
    pfc::cli::parse(args).expect("the replay line of a refuted claim parses");
}

#[test]
fn every_command_the_readme_quotes_parses_and_the_cheap_ones_run() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let mut in_block = false;
    let dir = sandbox("readme");
    let mut checked = 0;
    for line in readme.lines() {
        if line.starts_with("```") {
            in_block = !in_block;
            continue;
        }
        let quoted: Vec<&str> = if in_block { vec![line.trim()] } else { line.split('`').skip(1).step_by(2).collect() };
        // a command, not the bare `cargo run --release --` prefix or `cargo test` alone
        for q in
            quoted.into_iter().filter(|q| q.starts_with("cargo ") && words(q).len() > 4 || q.starts_with("cargo bench"))
        {
            if let Some(args) = check_line(q) {
                if cheap(&args) {
                    run_cheap(&dir, &args);
                }
            }
            checked += 1;
        }
    }
    assert!(checked >= 15, "only {checked} commands found in README.md");
}

/// The check can fail: a command that does not parse, a missing test target and a filter
/// that selects nothing are caught.
#[test]
fn a_wrong_command_a_missing_target_and_an_empty_filter_are_caught() {
    assert!(pfc::cli::parse(&words("max-delay --n 4 --gain")).is_err());
    assert!(pfc::cli::parse(&words("max-delay --n 4 --gain 5e-3 --tau-lo 0")).is_ok());
    assert!(std::panic::catch_unwind(|| check_test("pfc-verify", "lemma1", "")).is_err(), "no target lemma1");
    assert!(std::panic::catch_unwind(|| check_test("pfc-verify", "suite", "no_such_test")).is_err());
    check_test("pfc-verify", "suite", "lemma1::");
}

/// The program's layers: `cli` parses and dispatches to `commands`, which use `error`,
/// `render` and `output`; no command and no renderer uses the parser, no renderer a command.
#[test]
fn the_commands_and_the_renderers_never_import_the_argument_parser() {
    let mut violations = Vec::new();
    for (folder, banned) in [("commands", &["crate::cli"][..]), ("render", &["crate::cli", "crate::commands"][..])] {
        for entry in std::fs::read_dir(root().join("src").join(folder)).unwrap() {
            let path = entry.unwrap().path();
            let text = std::fs::read_to_string(&path).unwrap();
            let code = text.split("#[cfg(test)]").next().unwrap_or("");
            for b in banned.iter().filter(|b| code.lines().any(|l| !l.trim_start().starts_with("//") && l.contains(*b)))
            {
                violations.push(format!("{} uses {b}", path.display()));
            }
        }
    }
    let error = std::fs::read_to_string(root().join("src/error.rs")).unwrap();
    assert!(!error.contains("crate::cli"), "error.rs sits below the parser");
    assert!(violations.is_empty(), "{violations:?}");
}

/// REPORT.md as committed, or the report at `PFC_REPORT` (to check a report written elsewhere,
/// e.g. `report --out /tmp/r`, before it is committed).
fn report_text() -> String {
    let path = std::env::var_os("PFC_REPORT").map_or_else(|| root().join("REPORT.md"), PathBuf::from);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The line of `report` that starts with `prefix` (a table row).
fn report_line<'a>(report: &'a str, prefix: &str) -> &'a str {
    report.lines().find(|l| l.starts_with(prefix)).unwrap_or_else(|| panic!("REPORT.md has no line `{prefix}…`"))
}

/// Runs `pfc <args> --json` in a sandbox and reads the number at JSON `pointer`.
fn json_value(dir: &Path, args: &str, pointer: &str) -> f64 {
    let mut argv = words(args);
    argv.push("--json".into());
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_pfc")).args(&argv).current_dir(dir).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!("`pfc {args} --json` printed no JSON ({e}): {}", String::from_utf8_lossy(&o.stderr))
    });
    v.pointer(pointer)
        .and_then(serde_json::Value::as_f64)
        .unwrap_or_else(|| panic!("`pfc {args}`: no number at {pointer}"))
}

/// The cheap commands the report and the docs quote print what the report states: each runs
/// with `--json`, its value rounded as the report rounds it (three significant digits) must be
/// in the report's row for it — the summary's bracket (N = 4 circle, K = 5e-3) — so a quoted
/// command whose output drifts from the report fails here.
#[test]
fn quoted_commands_print_the_values_the_report_states() {
    use pfc_verify::verdict::plain;
    let report = report_text();
    let dir = sandbox("values");
    let sound_zero = "max-delay --n 4 --gain 5e-3 --beta 0.01 --tau-lo 0";
    let from_zero = report_line(&report, "| δ from τ_lo = 0 |");
    for (pointer, unit) in [("/certified/delta_max", " s"), ("/refuted/delta", " s")] {
        let shown = format!("| {}{unit} |", plain(json_value(&dir, sound_zero, pointer), 3));
        assert!(from_zero.contains(&shown), "`{sound_zero}` {pointer} prints {shown}, the report: {from_zero}");
    }
    let rate = "max-rate --n 4 --gain 2.5e-4 --tau-lo 120 --tau-hi 180";
    let shown = format!("{} 1/s at K = 2.5e-4", plain(json_value(&dir, rate, "/beta_max"), 3));
    let over = report_line(&report, "| β on 120–180 s, best K |");
    assert!(over.contains(&shown), "`{rate}` prints {shown}, the report: {over}");
    let paper = "max-delay --n 4 --gain 5e-3 --beta 0.01 --theorem paper --tau-mean 150";
    let shown = format!("Theorem 2: δ_max = {} s", plain(json_value(&dir, paper, "/certified/delta_max"), 3));
    assert!(from_zero.contains(&shown), "`{paper}` prints {shown}, the report: {from_zero}");
}

/// The numbers the docs quote from the report (in backticks, listed here) are the report's: a
/// doc whose number drifts from the regenerated report fails here.
#[test]
fn numbers_the_docs_quote_from_the_report_are_in_the_report() {
    let report = report_text();
    let quotes: [(&str, &[&str]); 2] = [
        (
            "docs/theorem2-corrected.md",
            &["8.66 s", "69.4 s", "56.0 s", "46.9 s", "5.09e-4 1/s at K = 2.5e-4", "6.41e-3 1/s"],
        ),
        ("docs/limits.md", &["6.41e-3"]),
    ];
    for (file, numbers) in quotes {
        let doc = std::fs::read_to_string(root().join(file)).unwrap();
        for n in numbers {
            assert!(doc.contains(n), "{file} no longer quotes `{n}`: update this list");
            assert!(report.contains(n), "{file} quotes `{n}`, which REPORT.md does not state");
        }
    }
}
