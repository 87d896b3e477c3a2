//! `report`: runs the claim checkers and writes REPORT.md, figures/ and counterexamples/ (or,
//! with `--only`, one claim's section) into the output folder.

use crate::error::{emit_json_noting, emit_noting, CliError};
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
    let (claims, files) = match &only {
        Some(id) => {
            let mut claim = crate::claims::run_one(id, profile, !json)
                .ok_or_else(|| CliError::Usage(format!("no checker reports the claim {id:?}")))?;
            crate::claims::complete_figures(std::slice::from_mut(&mut claim));
            let command = format!("pfc report --only {id}{}", if quick { " --quick" } else { "" });
            let files = crate::render::report::render_only(&claim, &command).map_err(CliError::Usage)?;
            (vec![claim], files)
        }
        None => {
            let mut claims = crate::claims::run_all(profile, !json);
            crate::claims::complete_figures(&mut claims);
            let paper = crate::claims::paper_vs_toolkit(&claims);
            let parts = crate::claims::parts(&claims);
            let bracket = crate::claims::bracket_summary(&claims);
            let files = crate::render::report::render(&parts, &crate::claims::preamble(), &bracket, &paper)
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
