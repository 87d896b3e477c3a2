//! The command-line program: parses the arguments, runs one command ([`crate::commands`]) and
//! turns its error into a message on stderr and an exit code ([`crate::error`]).

use crate::commands;
use crate::error::shorten;
use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "pfc",
    version,
    about = "Proof-check toolkit for predictor-feedback formation control under time-varying delays",
    long_about = "Implements the closed loop of the paper (N single-integrator agents, local frames, unknown \
                  time-varying delays, predictor feedback (6)-(8)) and checks its claims: Assumption 1, (8), \
                  Lemmas 1-2, Theorem 2's LMI, Corollary 1, Algorithms 1-2 and the examples of Section 6. Beside \
                  them, the toolkit's own results: Theorem 2′ (a sound corrected theorem for the real loop, with \
                  its region of starts), Theorem L (the linearised loop), and the end proven unreachable by any \
                  gain (limits): max-delay, max-rate, synthesize and limits print both sides of the bracket.",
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
        design: crate::args::DesignArgs,
    },
    /// The gain K that maximises the certified δ for a decay rate β (Algorithm 2 or a fast search).
    Synthesize {
        #[command(flatten)]
        design: crate::args::DesignArgs,
    },
    /// Largest decay rate β that Theorem 2′ certifies for a gain K on a known delay interval [τ_lo, τ_hi].
    MaxRate {
        #[command(flatten)]
        args: crate::args::RateArgs,
    },
    /// The bracket of what controller (6) can reach: Theorem 2′'s certified δ or β beside the δ or β proven
    /// unreachable by an enclosed root of the linearised loop (docs/limits.md), with a replayable refuting run.
    Limits {
        #[command(flatten)]
        args: crate::commands::limits::LimitsArgs,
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
        args: crate::args::FuzzArgs,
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
        #[arg(long, value_name = "CLAIM", value_parser = clap::builder::PossibleValuesParser::new(pfc_verify::report::claim_ids()))]
        only: Option<String>,
    },
}

/// `certify`: reads the file (capped at the largest certificate of any format that can be
/// checked), parses it by the format its theorem's tag names, and runs that theorem's check
/// through the command that prints certificates of its format.
fn certify(path: &std::path::Path, json: bool) -> Result<(), crate::error::CliError> {
    let (cap, largest) = crate::certificate_files::largest_file()?;
    let text = pfc_models::scenario::read_capped(path, cap, "certificate").map_err(|e| match e {
        pfc_models::ModelError::Limit(m) => pfc_models::ModelError::Limit(format!(
            "{m}, what the largest certificate that can be checked takes: {largest}"
        )),
        other => other,
    })?;
    let certificate = crate::certificate_files::parse(&text)?;
    match certificate.data() {
        pfc_analysis::theorems::CertificateData::Lmi(cert) => commands::design::certify_lmi(cert, json),
        pfc_analysis::theorems::CertificateData::Frequency(_) => commands::linearised::certify(&certificate, json),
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
        Command::Simulate { scenario, out, json } => commands::simulate::simulate(scenario, out, json),
        // the paper's Algorithms 1–2 search an LMI theorem; the theorem interface's searches every other
        Command::MaxDelay { gain, design } => match design.lmi.theorem.lmi() {
            Some(_) => commands::design::max_delay_cmd(&design, gain),
            None => commands::linearised::max_delay_cmd(&design, gain, design.lmi.theorem),
        },
        Command::Synthesize { design } => match design.lmi.theorem.lmi() {
            Some(_) => commands::design::synthesize_cmd(&design),
            None => commands::linearised::synthesize_cmd(&design, design.lmi.theorem),
        },
        Command::MaxRate { args } => match args.lmi.theorem.lmi() {
            Some(_) => commands::design::max_rate_cmd(&args),
            None => commands::linearised::max_rate_cmd(&args, args.lmi.theorem),
        },
        Command::Limits { args } => commands::limits::limits_cmd(&args),
        Command::Certify { certificate, json } => certify(&certificate, json),
        Command::Fuzz { args } => commands::fuzz::fuzz_cmd(&args),
        Command::Report { out, quick, json, only } => commands::report::report(out, quick, json, only),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            crate::output::warn(&shorten(&format!("error: {e}")));
            e.exit_code()
        }
    }
}
