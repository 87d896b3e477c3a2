//! `max-delay`, `synthesize` and `certify`: Theorem 2's LMI from the command line.

use crate::cli::CliError;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use pfc_analysis::{
    certify_json, lmi_settings, max_delay, synthesize, Algorithm, CertifyReport, DesignProblem, DesignReport,
    Formulation, Progress, SearchOptions,
};
use pfc_models::Formation;
use std::path::PathBuf;

/// Which formation: a circle, the built-in 12-agent shape, or a scenario file's formation.
#[derive(Args, Debug, Clone)]
pub struct FormationArgs {
    /// Number of agents of a circle formation (with --radius).
    #[arg(long, conflicts_with_all = ["shape", "scenario"])]
    pub n: Option<usize>,
    /// Radius of the circle formation [m].
    #[arg(long, default_value_t = 6.0, allow_hyphen_values = true)]
    pub radius: f64,
    /// A built-in shape: `twelve` (Example 2).
    #[arg(long, conflicts_with = "scenario")]
    pub shape: Option<String>,
    /// Take the formation of a scenario file.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

impl FormationArgs {
    pub fn formation(&self) -> Result<Formation, CliError> {
        if let Some(path) = &self.scenario {
            return Ok(pfc_models::scenario::load(path)?.system.formation);
        }
        match (self.n, self.shape.as_deref()) {
            (Some(n), None) => Ok(Formation::circle(n, self.radius)?),
            (None, Some("twelve")) => Ok(Formation::twelve()),
            (None, Some(other)) => {
                Err(CliError::Usage(format!("unknown shape `{other}` (the built-in shape is `twelve`)")))
            }
            _ => {
                Err(CliError::Usage("choose a formation: --n N [--radius R], --shape twelve or --scenario FILE".into()))
            }
        }
    }
}

/// Settings shared by `max-delay` and `synthesize`.
#[derive(Args, Debug, Clone)]
pub struct DesignArgs {
    #[command(flatten)]
    pub formation: FormationArgs,
    /// Decay rate β [1/s] that Theorem 2 certifies.
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    pub beta: f64,
    /// H of Assumption 1 [m²]; default Σ_j Σ_i ‖c_ji‖².
    #[arg(long, allow_hyphen_values = true)]
    pub h: Option<f64>,
    /// The LMI form given to the solver: full (the printed Ω as one cone; practical at N = 4), unsplit, global-split, decomposed.
    #[arg(long, default_value = "decomposed", value_parser = parse_formulation)]
    pub formulation: Formulation,
    /// `printed`: Algorithms 1–2 exactly as in the paper; `fast`: bisection/bracketing with far fewer solves.
    #[arg(long, default_value = "fast", value_parser = parse_algorithm)]
    pub algorithm: Algorithm,
    /// Write the certificate of the result to this JSON file (for `certify`).
    #[arg(long)]
    pub certificate_out: Option<PathBuf>,
    /// Print one JSON object instead of a summary (no progress bar).
    #[arg(long)]
    pub json: bool,
}

fn parse_formulation(s: &str) -> Result<Formulation, String> {
    Formulation::ALL
        .into_iter()
        .find(|f| f.name() == s)
        .ok_or_else(|| format!("use one of full, unsplit, global-split, decomposed (got `{s}`)"))
}

fn parse_algorithm(s: &str) -> Result<Algorithm, String> {
    match s {
        "printed" => Ok(Algorithm::Printed),
        "fast" => Ok(Algorithm::Fast),
        _ => Err(format!("use printed or fast (got `{s}`)")),
    }
}

impl DesignArgs {
    fn problem(&self) -> Result<DesignProblem, CliError> {
        Ok(DesignProblem::new(self.formation.formation()?, self.beta, self.h)?)
    }

    fn options(&self) -> SearchOptions {
        SearchOptions {
            algorithm: self.algorithm,
            formulation: self.formulation,
            settings: lmi_settings(),
            ..SearchOptions::default()
        }
    }
}

/// A spinner on stderr showing solves, K and δ (hidden with --json).
fn progress_bar(json: bool) -> ProgressBar {
    let bar = if json { ProgressBar::hidden() } else { ProgressBar::new_spinner() };
    bar.set_style(ProgressStyle::with_template("{spinner} {msg}").expect("valid template"));
    bar
}

fn finish(args: &DesignArgs, report: &DesignReport) -> Result<(), CliError> {
    if let (Some(path), Some(cert)) = (&args.certificate_out, &report.certificate) {
        std::fs::write(path, cert.to_json())
            .map_err(|source| CliError::Write { path: path.display().to_string(), source })?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(report).expect("reports serialise"));
        return Ok(());
    }
    println!("N = {}, K = {:.4e} 1/s, β = {} 1/s, H = {:.4e} m²", report.n, report.k, report.beta, report.h);
    if report.certificate.is_some() {
        println!(
            "  δ_max      {:.4} s  (certificate checked rigorously against the printed Ω of (27))",
            report.delta_max
        );
    } else {
        println!("  δ_max      none: no δ tried was certified (no certificate)");
    }
    if let Some(up) = report.delta_upper {
        println!("  infeasible {up:.4} s");
    }
    if let Some(c) = &report.check {
        println!("  check      rigorous = {}, margin = {}", c.rigorous, margin_text(c.margin));
    }
    println!(
        "  LMI solves {}, iterations {}, stop {:?}, {} / {}",
        report.lmi_solves,
        report.iterations,
        report.stop,
        report.formulation.name(),
        match report.algorithm {
            Algorithm::Printed => "printed",
            Algorithm::Fast => "fast",
        }
    );
    println!("  time       {:.2} s", report.time_s);
    if let Some(path) = &args.certificate_out {
        match report.certificate {
            Some(_) => println!("  wrote      {}", path.display()),
            None => println!("  not written {} (nothing to certify)", path.display()),
        }
    }
    Ok(())
}

fn show(bar: &ProgressBar, p: &Progress) {
    let verdict = if p.feasible { "feasible" } else { "infeasible" };
    bar.set_message(format!("solve {}: K = {:.4e}, δ = {:.4} s, {verdict}", p.solves, p.k, p.delta));
    bar.tick();
}

/// A margin for people: `1.234e-5`, or `not computed`.
fn margin_text(m: Option<f64>) -> String {
    m.map_or_else(|| "not computed".to_string(), |m| format!("{m:.3e}"))
}

pub fn max_delay_cmd(args: &DesignArgs, gain: f64) -> Result<(), CliError> {
    let bar = progress_bar(args.json);
    let report = max_delay(&args.problem()?, gain, &args.options(), &mut |p: Progress| show(&bar, &p))?;
    bar.finish_and_clear();
    finish(args, &report)
}

pub fn synthesize_cmd(args: &DesignArgs) -> Result<(), CliError> {
    let bar = progress_bar(args.json);
    let report = synthesize(&args.problem()?, &args.options(), &mut |p: Progress| show(&bar, &p))?;
    bar.finish_and_clear();
    finish(args, &report)
}

pub fn certify_cmd(path: &PathBuf, json: bool) -> Result<(), CliError> {
    let text =
        std::fs::read_to_string(path).map_err(|e| CliError::Usage(format!("cannot read {}: {e}", path.display())))?;
    let report: CertifyReport = certify_json(&text)?;
    if json {
        println!("{}", serde_json::to_string_pretty(&report).expect("reports serialise"));
    } else {
        println!(
            "N = {}, K = {:.4e}, β = {}, δ = {} s, H = {:.4e}",
            report.n, report.k, report.beta, report.delta, report.h
        );
        println!(
            "  Ω ≺ 0 {} (margin {}, needed {})",
            if report.check.rigorous { "PROVEN" } else { "NOT proven" },
            margin_text(report.check.margin),
            margin_text(report.check.needed)
        );
    }
    if report.check.rigorous {
        Ok(())
    } else {
        Err(CliError::NotProven)
    }
}
