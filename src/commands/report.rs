//! `report`: runs the claim checkers and writes REPORT.md, figures/ and counterexamples/ (or,
//! with `--only`, one claim's section) into the output folder.

use crate::error::{emit_json_noting, emit_noting, CliError};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

/// Where `report --only` writes when no `--out` is given.
pub const REPORT_ONLY_DIR: &str = "out/report-only";

/// The command that the report's manifests name (`report` and `report --only` alike).
pub const REPORT_COMMAND: &str = "pfc report";

/// Runs `report [--out DIR] [--quick] [--json] [--only CLAIM]`.
pub fn report(out: Option<PathBuf>, quick: bool, json: bool, only: Option<String>) -> Result<(), CliError> {
    let profile = if quick { pfc_verify::Profile::Quick } else { pfc_verify::Profile::Full };
    let out = out.unwrap_or_else(|| PathBuf::from(if only.is_some() { REPORT_ONLY_DIR } else { "." }));
    let write_error = |source| CliError::Write { path: out.display().to_string(), source };
    // what the full report prunes: the stale files of earlier reports (outside the repository
    // only those its manifest lists); `--only` removes nothing
    let prune: &[&str] = if only.is_some() { &[] } else { &["figures", "counterexamples"] };
    let first = match &only {
        Some(id) => vec![format!("{id}.md")],
        None => vec!["REPORT.md".to_string()],
    };
    // refuse a folder with files of its own before running the checkers, not after
    crate::output::check_folder(&out, REPORT_COMMAND, prune, &first).map_err(write_error)?;
    let progress = Shown::new(!json);
    let (claims, files) = match &only {
        Some(id) => {
            let claim = pfc_verify::report::run_one(id, profile, &progress)
                .ok_or_else(|| CliError::Usage(format!("no checker reports the claim {id:?}")))?;
            let command = format!("pfc report --only {id}{}", if quick { " --quick" } else { "" });
            let files = crate::render::report::render_only(&claim, &command).map_err(CliError::Usage)?;
            (vec![claim], files)
        }
        None => {
            let claims = pfc_verify::report::run_all(profile, &progress);
            let files = crate::render::report::render_composed(&pfc_verify::report::compose(&claims))
                .map_err(CliError::Usage)?;
            (claims, files)
        }
    };
    let done = files.write_into(&out, REPORT_COMMAND, prune).map_err(write_error)?;
    for stale in &done.removed {
        crate::output::warn(&format!("removed stale {}", stale.display()));
    }
    let written = done.files;
    let note = format!("{} files were written under {}", written.len(), out.display());
    if json {
        let rows: Vec<_> = crate::render::report::summary_rows(&claims)
            .into_iter()
            .map(|(claim, verdict, key)| serde_json::json!({ "claim": claim, "verdict": verdict, "key_number": key }))
            .collect();
        emit_json_noting(&serde_json::json!({ "claims": rows, "files": written.len() }), &note)
    } else {
        let mut text = String::new();
        for (claim, verdict, key) in crate::render::report::summary_rows(&claims) {
            text += &format!("{verdict:>12}  {claim}: {key}\n");
        }
        text += &format!("wrote {} files under {}\n", written.len(), out.display());
        emit_noting(&text, &note)
    }
}

/// The run's progress on stderr: a bar on a terminal, one plain line per checker started and
/// finished elsewhere (CI logs), nothing when not `shown`.
struct Shown {
    bar: ProgressBar,
    lines: bool,
}

impl Shown {
    fn new(shown: bool) -> Self {
        use std::io::IsTerminal;
        let terminal = std::io::stderr().is_terminal();
        let bar = if shown && terminal { ProgressBar::new(0) } else { ProgressBar::hidden() };
        bar.set_style(
            ProgressStyle::with_template("{bar:30} {pos}/{len} checkers done, running {msg}").expect("valid template"),
        );
        Shown { bar, lines: shown && !terminal }
    }
}

impl pfc_verify::report::Progress for Shown {
    fn begin(&self, checkers: usize) {
        self.bar.set_length(checkers as u64);
    }

    fn started(&self, name: &str) {
        self.bar.set_message(name.to_string());
        if self.lines {
            eprintln!("report: started {name}");
        }
    }

    fn finished(&self, name: &str, seconds: f64) {
        if self.lines {
            eprintln!("report: finished {name} in {seconds:.1} s");
        }
        self.bar.inc(1);
    }

    fn end(&self) {
        self.bar.finish_and_clear();
    }
}
