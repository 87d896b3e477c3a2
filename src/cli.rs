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
    #[error("{}", command_line_words(&.0.to_string()))]
    Model(#[from] pfc_models::ModelError),
    #[error("{}", command_line_words(&.0.to_string()))]
    Analysis(#[from] pfc_analysis::AnalysisError),
    #[error("{0}")]
    Usage(String),
    #[error("the certificate does not prove Ω ≺ 0")]
    NotProven,
    /// A design command ran and certified nothing (no gain, no δ, no β).
    #[error("{0}")]
    NothingCertified(String),
    #[error("cannot write {path}: {source}")]
    Write { path: String, source: std::io::Error },
    /// Standard output failed; `written` says what the command had written before.
    #[error("cannot write to standard output: {source}{}", if written.is_empty() { String::new() } else { format!("; {written}") })]
    Stdout { source: std::io::Error, written: String },
    /// The command ran and found what it looks for (a fuzzed property that fails).
    #[error("{0}")]
    Failed(String),
}

/// The libraries' messages name what to change in their own terms; on the command line each
/// of these terms is set by a flag, which the message names instead.
const FLAG_WORDS: [(&str, &str); 8] = [
    ("search parameter rate_tolerance", "--rate-tolerance"),
    ("the lower delay bound τ_lo", "the lower delay bound τ_lo (--tau-lo)"),
    ("the upper delay bound τ_hi", "the upper delay bound τ_hi (--tau-hi)"),
    ("the mean delay τ̄", "the mean delay τ̄ (--tau-mean)"),
    ("; use H <= ", "; use --h <= "),
    ("use the decomposed formulation", "use --formulation decomposed"),
    ("with the decomposed formulation", "with --formulation decomposed"),
    ("use the full formulation", "use --formulation full"),
];

/// A library message in the command line's words ([`FLAG_WORDS`]).
fn command_line_words(message: &str) -> String {
    FLAG_WORDS.iter().fold(message.to_string(), |m, (library, flag)| m.replace(library, flag))
}

impl CliError {
    /// 1: the check ran and did not prove the claim (or found a counterexample); 2: the input,
    /// a resource limit, or a write (a file or standard output) failed.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::NotProven | CliError::NothingCertified(_) | CliError::Failed(_) => 1,
            _ => 2,
        }
    }
}

/// Prints text on stdout; a failed write becomes [`CliError::Stdout`].
pub fn emit(text: &str) -> Result<(), CliError> {
    emit_noting(text, "")
}

/// Prints text on stdout; a failed write becomes [`CliError::Stdout`] saying what the
/// command had `written` already (the output folder, the certificate), so that the user
/// knows what exists although the summary was lost.
pub fn emit_noting(text: &str, written: &str) -> Result<(), CliError> {
    crate::output::emit(text).map_err(|source| CliError::Stdout { source, written: written.into() })
}

/// Prints one JSON object (and a newline) on stdout.
pub fn emit_json(value: &impl serde::Serialize) -> Result<(), CliError> {
    emit_json_noting(value, "")
}

/// [`emit_json`] with what was written ([`emit_noting`]).
pub fn emit_json_noting(value: &impl serde::Serialize, written: &str) -> Result<(), CliError> {
    emit_noting(&(serde_json::to_string_pretty(value).expect("outputs serialise") + "\n"), written)
}

/// An error message as printed: every line longer than [`MESSAGE_LINE`] characters (a parser
/// quoting a 200 KB line of the input) is cut, saying how much was left out.
pub fn shorten(message: &str) -> String {
    message
        .lines()
        .map(|line| match line.char_indices().nth(MESSAGE_LINE) {
            Some((cut, _)) => {
                format!("{}… ({} more characters)", &line[..cut], line[cut..].chars().count())
            }
            None => line.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The longest line of an error message that is printed whole.
pub const MESSAGE_LINE: usize = 1000;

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

fn simulate(scenario: PathBuf, out: Option<PathBuf>, json: bool) -> Result<(), CliError> {
    let sc = pfc_models::scenario::load(&scenario)?;
    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&sc.name));
    let write_error = |source| CliError::Write { path: dir.display().to_string(), source };
    // refuse a folder that may not be replaced before the run, not after it
    crate::output::check_replaceable_dir(&dir, crate::simulate::COMMAND).map_err(write_error)?;
    let (summary, files) = crate::simulate::run(&sc)?;
    let written = files.replace_dir(&dir, crate::simulate::COMMAND).map_err(write_error)?;
    let note = format!("the output folder {} was written in full", dir.display());
    if json {
        emit_json_noting(&serde_json::json!({ "summary": summary, "files": written }), &note)
    } else {
        emit_noting(&human_run(&summary, &written), &note)
    }
}

/// Where `report --only` writes when no `--out` is given.
pub const REPORT_ONLY_DIR: &str = "out/report-only";

/// The command that the report's manifests name (`report` and `report --only` alike).
pub const REPORT_COMMAND: &str = "pfc report";

fn report(out: Option<PathBuf>, quick: bool, json: bool, only: Option<String>) -> Result<(), CliError> {
    let profile = if quick { pfc_verify::Profile::Quick } else { pfc_verify::Profile::Full };
    let out = out.unwrap_or_else(|| PathBuf::from(if only.is_some() { REPORT_ONLY_DIR } else { "." }));
    let write_error = |source| CliError::Write { path: out.display().to_string(), source };
    // what the full report prunes: the stale files of earlier reports (outside the repository
    // only those its manifest lists); `--only` removes nothing
    let prune: &[&str] = if only.is_some() { &[] } else { &["figures", "counterexamples"] };
    let first = if only.is_some() { vec![] } else { vec!["REPORT.md".to_string()] };
    // refuse a folder with files of its own before running the checkers, not after
    crate::output::check_folder(&out, REPORT_COMMAND, prune, &first).map_err(write_error)?;
    let (claims, files) = match &only {
        Some(id) => {
            let claim = crate::claims::run_one(id, profile, !json)
                .ok_or_else(|| CliError::Usage(format!("no checker reports the claim {id:?}")))?;
            let command = format!("pfc report --only {id}{}", if quick { " --quick" } else { "" });
            let files = crate::report::render_only(&claim, &command).map_err(CliError::Usage)?;
            (vec![claim], files)
        }
        None => {
            let claims = crate::claims::run_all(profile, !json);
            let paper = crate::claims::paper_vs_toolkit(&claims);
            let parts = crate::claims::parts(&claims);
            let files = crate::report::render(&parts, &crate::claims::preamble(), &paper).map_err(CliError::Usage)?;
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
        let rows: Vec<_> = crate::report::summary_rows(&claims)
            .into_iter()
            .map(|(claim, verdict, key)| serde_json::json!({ "claim": claim, "verdict": verdict, "key_number": key }))
            .collect();
        emit_json_noting(&serde_json::json!({ "claims": rows, "files": written.len() }), &note)
    } else {
        let mut text = String::new();
        for (claim, verdict, key) in crate::report::summary_rows(&claims) {
            text += &format!("{verdict:>12}  {claim}: {key}\n");
        }
        text += &format!("wrote {} files under {}\n", written.len(), out.display());
        emit_noting(&text, &note)
    }
}

/// Parses `pfc <args>` as the command line does, without running anything: `Ok` if `args`
/// name a command with valid options, else clap's message. Tests check every quoted command
/// with it.
pub fn parse(args: &[String]) -> Result<(), String> {
    Cli::try_parse_from(std::iter::once("pfc".to_string()).chain(args.iter().cloned()))
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// Runs the program; returns the process exit code.
pub fn run() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // --help, --version and usage errors: clap's own text, but a failed write is reported
        Err(e) => {
            let printed =
                if e.use_stderr() { e.print() } else { crate::output::check_stdout_open().and_then(|()| e.print()) };
            return match printed {
                Ok(()) => e.exit_code(),
                Err(io) => {
                    crate::output::warn(&format!("error: cannot write to standard output: {io}"));
                    2
                }
            };
        }
    };
    // an invalid memory limit is refused at once, whatever the command
    if let Err(e) = pfc_models::sim::memory_limit_mib() {
        crate::output::warn(&format!("error: {e}"));
        return 2;
    }
    let result = match cli.command {
        Command::Simulate { scenario, out, json } => simulate(scenario, out, json),
        Command::MaxDelay { gain, design } => crate::design_cmd::max_delay_cmd(&design, gain),
        Command::Synthesize { design } => crate::design_cmd::synthesize_cmd(&design),
        Command::MaxRate { args } => crate::design_cmd::max_rate_cmd(&args),
        Command::Certify { certificate, json } => crate::design_cmd::certify_cmd(&certificate, json),
        Command::Fuzz { args } => crate::fuzz_cmd::fuzz_cmd(&args),
        Command::Report { out, quick, json, only } => report(out, quick, json, only),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            crate::output::warn(&shorten(&format!("error: {e}")));
            e.exit_code()
        }
    }
}

#[cfg(test)]
mod flag_words {
    use super::*;

    /// The libraries name quantities; the command line names the flags that set them.
    #[test]
    fn library_terms_become_flags_on_the_command_line() {
        let e = CliError::from(pfc_analysis::AnalysisError::DelayBounds(
            "the lower delay bound τ_lo must be a finite number ≥ 0 (in s), got NaN".into(),
        ));
        assert!(e.to_string().contains("τ_lo (--tau-lo)"), "{e}");
        assert_eq!(
            command_line_words("use the decomposed formulation (it fits)"),
            "use --formulation decomposed (it fits)"
        );
        assert_eq!(command_line_words("in the decomposed formulation"), "in the decomposed formulation");
    }
}
