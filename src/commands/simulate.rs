//! `simulate`: one closed-loop run from a scenario file, written as a set into its output
//! folder, with a human summary or one JSON object.

use crate::error::{emit_json_noting, emit_noting, CliError};
use crate::output::FileSet;
use crate::render::run::{csv, figures};
use pfc_models::scenario::Scenario;
use pfc_models::summary::{run_scenario, RunSummary};
use std::path::PathBuf;

fn human_run(s: &RunSummary, files: &[PathBuf]) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    writeln!(
        o,
        "{}: N = {}, K = {:e}, γ = {}, c⊥ {}, delays in [{}, {}] s, {} s at dt = {} s",
        s.name, s.n, s.gain, s.gamma, s.convention, s.tau_lo, s.tau_hi, s.duration, s.dt
    )
    .ok();
    if s.at_formation {
        writeln!(
            o,
            "  at the formation: nothing to decay (the run starts at rest in its shape; what moves is rounding noise)"
        )
        .ok();
    } else {
        writeln!(o, "  J(T)/J(0)            {:.3e}", s.final_cost_ratio).ok();
        writeln!(o, "  ‖ē(T)‖/‖ē(0)‖        {:.3e}", s.final_error_ratio).ok();
        match s.error_decay_rate {
            Some(r) => writeln!(o, "  decay rate of ‖ē‖    {r:.4e} 1/s (J decays at {:.4e})", 2.0 * r),
            None => writeln!(o, "  decay rate of ‖ē‖    (not enough samples)"),
        }
        .ok();
    }
    writeln!(o, "  min Assumption-1 sum {:.4e} m²", s.min_assumption1_sum).ok();
    writeln!(o, "  max ‖u‖              {:.4e} m/s", s.max_input_norm).ok();
    writeln!(o, "  diverged             {}", s.diverged).ok();
    for f in files {
        writeln!(o, "  wrote {}", f.display()).ok();
    }
    o
}

/// Runs `simulate --scenario FILE [--out DIR] [--json]`.
pub fn simulate(scenario: PathBuf, out: Option<PathBuf>, json: bool) -> Result<(), CliError> {
    let sc = pfc_models::scenario::load(&scenario)?;
    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&sc.name));
    let write_error = |source| CliError::Write { path: dir.display().to_string(), source };
    // refuse a folder that may not be replaced before the run, not after it
    crate::output::check_replaceable_dir(&dir, COMMAND).map_err(write_error)?;
    let (summary, files) = run(&sc)?;
    let written = files.replace_dir(&dir, COMMAND).map_err(write_error)?;
    let note = format!("the output folder {} was written in full", dir.display());
    if json {
        emit_json_noting(&serde_json::json!({ "summary": summary, "files": written }), &note)
    } else {
        emit_noting(&human_run(&summary, &written), &note)
    }
}

/// The command that the output folder's manifest names.
pub const COMMAND: &str = "pfc simulate";

/// Runs a scenario; returns its summary and the files it produces.
pub fn run(sc: &Scenario) -> Result<(RunSummary, FileSet), CliError> {
    let (tr, s, summary) = run_scenario(sc)?;
    let mut files = FileSet::new();
    files.add("timeseries.csv", csv(&s));
    files.add("summary.json", serde_json::to_string_pretty(&summary).expect("summary serialises") + "\n");
    for (name, svg) in figures(sc, &tr, &s).map_err(CliError::Usage)? {
        files.add(name, svg);
    }
    Ok((summary, files))
}
