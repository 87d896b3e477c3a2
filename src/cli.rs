//! The command-line program: parses arguments, runs one command, prints a human summary or
//! (with `--json`) one JSON object, and turns every error into a message on stderr.

use clap::{Parser, Subcommand};
use pfc_models::summary::RunSummary;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "pfc",
    version,
    about = "Proof-check toolkit for predictor-feedback formation control under time-varying delays",
    long_about = "Implements the closed loop of the paper (N single-integrator agents, local frames, unknown \
                  time-varying delays, predictor feedback (6)-(8)) and checks its claims: Lemmas 1-2, \
                  Theorem 2's LMI, Corollary 1, Algorithms 1-2 and the examples of Section 6.",
    after_help = "Exit codes: 0 success; 1 the check ran and the claim did not hold (certify: Ω ≺ 0 not proven; \
                  fuzz: the property failed, its counterexample is written); 2 bad input, a resource limit \
                  exceeded (memory: raise it with PFC_MAX_MEMORY_MIB, in MiB, default 2048), or an output file \
                  or standard output could not be written (e.g. `> /dev/full`)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one scenario file (TOML or JSON): writes timeseries.csv, summary.json and SVG figures.
    Simulate {
        /// Scenario file (see README, "Scenario files"); examples in scenarios/.
        #[arg(long)]
        scenario: PathBuf,
        /// Output folder (created if needed); default: out/<scenario name>.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the summary as one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Largest delay interval δ that Theorem 2′ (or, with --theorem paper, the paper's Theorem 2) certifies for a gain K.
    MaxDelay {
        /// The control gain K [1/s].
        #[arg(long, allow_hyphen_values = true)]
        gain: f64,
        #[command(flatten)]
        design: crate::design_cmd::DesignArgs,
    },
    /// The gain K that maximises the certified δ for a decay rate β (Algorithm 2 or a fast search).
    Synthesize {
        #[command(flatten)]
        design: crate::design_cmd::DesignArgs,
    },
    /// Largest decay rate β that Theorem 2′ certifies for a gain K on a known delay interval [τ_lo, τ_hi].
    MaxRate {
        #[command(flatten)]
        args: crate::design_cmd::RateArgs,
    },
    /// The bracket of what controller (6) can reach: Theorem 2′'s certified δ or β beside the δ or β proven
    /// unreachable by an enclosed root of the linearised loop (docs/limits.md), with a replayable refuting run.
    Limits {
        #[command(flatten)]
        args: crate::limits_cmd::LimitsArgs,
    },
    /// Check a certificate file rigorously against the LMI of the theorem it names (Ω′ of Theorem 2′ or Ω of (27)).
    Certify {
        /// Certificate JSON (as written by --certificate-out).
        #[arg(long)]
        certificate: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Hunt for delay patterns that break a claim: property-based search with shrinking, replayable
    /// counterexamples (scenario + delay CSV) and an optional adversarial comparison.
    Fuzz {
        #[command(flatten)]
        args: crate::fuzz_cmd::FuzzArgs,
    },
    /// Regenerate REPORT.md, figures/ and counterexamples/ from the claim checkers.
    Report {
        /// Folder to write into (default: the current folder, i.e. the repository root; with
        /// --only: out/report-only).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Small budgets (what `cargo test` uses) instead of the full ones.
        #[arg(long)]
        quick: bool,
        /// Print the summary table as JSON.
        #[arg(long)]
        json: bool,
        /// Run only the checker of this claim and write its section as <CLAIM>.md (never
        /// REPORT.md), with its figures and counterexample files, into --out; nothing else there
        /// is touched or removed.
        #[arg(long, value_name = "CLAIM", value_parser = clap::builder::PossibleValuesParser::new(crate::claims::claim_ids()))]
        only: Option<String>,
    },
}

#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error(transparent)]
    Model(#[from] pfc_models::ModelError),
    #[error(transparent)]
    Analysis(#[from] pfc_analysis::AnalysisError),
    #[error("{0}")]
    Usage(String),
    #[error("the certificate does not prove Ω ≺ 0")]
    NotProven,
    #[error("cannot write {path}: {source}")]
    Write { path: String, source: std::io::Error },
    #[error("cannot write to standard output: {0}")]
    Stdout(std::io::Error),
    /// The command ran and found what it looks for (a fuzzed property that fails).
    #[error("{0}")]
    Failed(String),
}

impl CliError {
    /// 1: the check ran and did not prove the claim (or found a counterexample); 2: the input,
    /// a resource limit, or a write (a file or standard output) failed.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::NotProven | CliError::Failed(_) => 1,
            _ => 2,
        }
    }
}

/// Prints text on stdout; a failed write becomes [`CliError::Stdout`].
pub fn emit(text: &str) -> Result<(), CliError> {
    crate::output::emit(text).map_err(CliError::Stdout)
}

/// Prints one JSON object (and a newline) on stdout.
pub fn emit_json(value: &impl serde::Serialize) -> Result<(), CliError> {
    emit(&(serde_json::to_string_pretty(value).expect("outputs serialise") + "\n"))
}

fn human_run(s: &RunSummary, files: &[PathBuf]) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    writeln!(
        o,
        "{}: N = {}, K = {:e}, γ = {}, c⊥ {}, delays in [{}, {}] s, {} s at dt = {} s",
        s.name, s.n, s.gain, s.gamma, s.convention, s.tau_lo, s.tau_hi, s.duration, s.dt
    )
    .ok();
    writeln!(o, "  J(T)/J(0)            {:.3e}", s.final_cost_ratio).ok();
    writeln!(o, "  ‖ē(T)‖/‖ē(0)‖        {:.3e}", s.final_error_ratio).ok();
    match s.error_decay_rate {
        Some(r) => writeln!(o, "  decay rate of ‖ē‖    {r:.4e} 1/s (J decays at {:.4e})", 2.0 * r),
        None => writeln!(o, "  decay rate of ‖ē‖    (not enough samples)"),
    }
    .ok();
    writeln!(o, "  min Assumption-1 sum {:.4e} m²", s.min_assumption1_sum).ok();
    writeln!(o, "  max ‖u‖              {:.4e} m/s", s.max_input_norm).ok();
    writeln!(o, "  diverged             {}", s.diverged).ok();
    for f in files {
        writeln!(o, "  wrote {}", f.display()).ok();
    }
    o
}

fn simulate(scenario: PathBuf, out: Option<PathBuf>, json: bool) -> Result<(), CliError> {
    let sc = pfc_models::scenario::load(&scenario)?;
    let (summary, files) = crate::simulate::run(&sc)?;
    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&sc.name));
    let written = files
        .replace_dir(&dir, &crate::simulate::is_output)
        .map_err(|source| CliError::Write { path: dir.display().to_string(), source })?;
    if json {
        emit_json(&serde_json::json!({ "summary": summary, "files": written }))
    } else {
        emit(&human_run(&summary, &written))
    }
}

/// Where `report --only` writes when no `--out` is given.
pub const REPORT_ONLY_DIR: &str = "out/report-only";

fn report(out: Option<PathBuf>, quick: bool, json: bool, only: Option<String>) -> Result<(), CliError> {
    let profile = if quick { pfc_verify::Profile::Quick } else { pfc_verify::Profile::Full };
    let out = out.unwrap_or_else(|| PathBuf::from(if only.is_some() { REPORT_ONLY_DIR } else { "." }));
    let write_error = |source| CliError::Write { path: out.display().to_string(), source };
    let (claims, written) = match &only {
        Some(id) => {
            let claim = crate::claims::run_one(id, profile, !json)
                .ok_or_else(|| CliError::Usage(format!("no checker reports the claim {id:?}")))?;
            let command = format!("pfc report --only {id}{}", if quick { " --quick" } else { "" });
            let written = crate::report::render_only(&claim, &command).write_all(&out).map_err(write_error)?;
            (vec![claim], written)
        }
        None => {
            let claims = crate::claims::run_all(profile, !json);
            let paper = crate::claims::paper_vs_toolkit(&claims);
            let files = crate::report::render(&claims, &crate::claims::preamble(), &paper);
            let written = files.write_all(&out).map_err(write_error)?;
            for sub in ["figures", "counterexamples"] {
                for stale in files.remove_stale(&out, sub).map_err(write_error)? {
                    crate::output::warn(&format!("removed stale {}", stale.display()));
                }
            }
            (claims, written)
        }
    };
    if json {
        let rows: Vec<_> = crate::report::summary_rows(&claims)
            .into_iter()
            .map(|(claim, verdict, key)| serde_json::json!({ "claim": claim, "verdict": verdict, "key_number": key }))
            .collect();
        emit_json(&serde_json::json!({ "claims": rows, "files": written.len() }))
    } else {
        let mut text = String::new();
        for (claim, verdict, key) in crate::report::summary_rows(&claims) {
            text += &format!("{verdict:>12}  {claim}: {key}\n");
        }
        text += &format!("wrote {} files under {}\n", written.len(), out.display());
        emit(&text)
    }
}

/// Runs the program; returns the process exit code.
pub fn run() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // --help, --version and usage errors: clap's own text, but a failed write is reported
        Err(e) => {
            return match e.print() {
                Ok(()) => e.exit_code(),
                Err(io) => {
                    crate::output::warn(&format!("error: cannot write to standard output: {io}"));
                    2
                }
            }
        }
    };
    let result = match cli.command {
        Command::Simulate { scenario, out, json } => simulate(scenario, out, json),
        Command::MaxDelay { gain, design } => crate::design_cmd::max_delay_cmd(&design, gain),
        Command::Synthesize { design } => crate::design_cmd::synthesize_cmd(&design),
        Command::MaxRate { args } => crate::design_cmd::max_rate_cmd(&args),
        Command::Limits { args } => crate::limits_cmd::limits_cmd(&args),
        Command::Certify { certificate, json } => crate::design_cmd::certify_cmd(&certificate, json),
        Command::Fuzz { args } => crate::fuzz_cmd::fuzz_cmd(&args),
        Command::Report { out, quick, json, only } => report(out, quick, json, only),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            crate::output::warn(&format!("error: {e}"));
            e.exit_code()
        }
    }
}
