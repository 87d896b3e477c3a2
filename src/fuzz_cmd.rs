//! `fuzz`: property-based search for delay patterns that break a claim, with a progress bar,
//! shrinking, replayable counterexamples, and an adversarial search to compare with.

use crate::cli::CliError;
use crate::design_cmd::FormationArgs;
use crate::output::FileSet;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use pfc_analysis::{lmi_settings, max_delay, DesignProblem, SearchOptions};
use pfc_verify::fuzz::{adversarial, random_worst, replay_files, run, Certified, FuzzSettings, Property};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug, Clone)]
pub struct FuzzArgs {
    /// The property: `theorem2` (certified (K, β, δ) ⇒ simulated decay rate ≥ β) or `frame-invariance`.
    #[arg(long)]
    pub property: String,
    /// Number of generated cases (shrinking runs come on top).
    #[arg(long, default_value_t = 200)]
    pub budget: u32,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub formation: FormationArgs,
    /// Gain K [1/s]; default 2β/N.
    #[arg(long, allow_hyphen_values = true)]
    pub gain: Option<f64>,
    /// Decay rate β [1/s] the property demands.
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    pub beta: f64,
    /// Delay interval δ [s]; default: the δ_max that Theorem 2 certifies for (K, β).
    #[arg(long, allow_hyphen_values = true)]
    pub delta: Option<f64>,
    /// γ of the simulated controller (0 plants a bug: the predictor off).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub gamma: f64,
    /// Draw delays from an interval this many times wider than δ (> 1 plants a bug).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub widen: f64,
    /// Simulation step [s].
    #[arg(long, default_value_t = 0.02, allow_hyphen_values = true)]
    pub dt: f64,
    /// Also compare random sampling with the greedy adversary at the same budget.
    #[arg(long)]
    pub compare: bool,
    /// Output folder for the worst case and any counterexample; default out/fuzz-<property>-<seed>.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[arg(long)]
    pub json: bool,
}

fn bar(json: bool, len: u64, what: &str) -> ProgressBar {
    let b = if json { ProgressBar::hidden() } else { ProgressBar::new(len) };
    b.set_style(
        ProgressStyle::with_template("{msg} {bar:30} {pos}/{len} simulations ({per_sec})").expect("valid template"),
    );
    b.set_message(what.to_string());
    b
}

pub fn fuzz_cmd(a: &FuzzArgs) -> Result<(), CliError> {
    let property = Property::parse(&a.property).ok_or_else(|| {
        CliError::Usage(format!("unknown property `{}`; use one of {}", a.property, Property::NAMES.join(", ")))
    })?;
    let formation = if a.formation.n.is_none() && a.formation.shape.is_none() && a.formation.scenario.is_none() {
        pfc_models::Formation::circle(4, a.formation.radius)?
    } else {
        a.formation.formation()?
    };
    let n = formation.n() as f64;
    let gain = a.gain.unwrap_or(2.0 * a.beta / n);
    let settings =
        FuzzSettings { budget: a.budget, seed: a.seed, duration: 300.0, dt: a.dt, rate_tolerance: 0.02 * a.beta };
    let mut cert =
        Certified { formation, gain, beta: a.beta, delta: a.delta.unwrap_or(0.0), gamma: a.gamma, widen: a.widen };
    cert.validate(&settings).map_err(CliError::Usage)?;
    if a.delta.is_none() {
        let problem = DesignProblem::new(cert.formation.clone(), a.beta, None)?;
        let options = SearchOptions { settings: lmi_settings(), ..SearchOptions::default() };
        cert.delta = max_delay(&problem, gain, &options, &mut |_| {})?.delta_max;
        cert.validate(&settings).map_err(CliError::Usage)?;
    }
    let start = Instant::now();
    let b = bar(a.json, a.budget as u64, "random + shrink");
    let outcome = run(property, &cert, &settings, &mut |k| {
        if k as u64 > b.length().unwrap_or(0) {
            b.set_length(k as u64);
        }
        b.set_position(k as u64);
    });
    b.finish_and_clear();
    let elapsed = start.elapsed().as_secs_f64();
    let compare = a.compare.then(|| {
        let b = bar(a.json, a.budget as u64, "random");
        let random = random_worst(&cert, &settings, &mut |k| b.set_position(k as u64));
        b.finish_and_clear();
        let b = bar(a.json, a.budget as u64, "adversarial");
        let (adv, kind, seed) = adversarial(&cert, &settings, &mut |k| b.set_position(k as u64));
        b.finish_and_clear();
        serde_json::json!({ "budget": a.budget, "random_worst_rate": random, "adversarial_worst_rate": adv, "adversarial_kind": kind, "adversarial_seed": seed })
    });
    let dir = a.out.clone().unwrap_or_else(|| PathBuf::from("out").join(format!("fuzz-{}-{}", a.property, a.seed)));
    let mut files = FileSet::new();
    for (name, text) in replay_files(&cert, &outcome.worst_case, &settings, "worst") {
        files.add(name, text);
    }
    if let Some((case, _)) = &outcome.counterexample {
        for (name, text) in replay_files(&cert, case, &settings, "counterexample") {
            files.add(name, text);
        }
    }
    let written =
        files.write_all(&dir).map_err(|source| CliError::Write { path: dir.display().to_string(), source })?;
    let per_minute = outcome.simulations as f64 / elapsed * 60.0;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({
                "outcome": outcome, "certified": cert, "time_s": elapsed, "simulations_per_minute": per_minute,
                "compare": compare, "files": written,
            }))
            .expect("serialises")
        );
    } else {
        println!(
            "{}: N = {}, K = {:.4e}, β = {}, δ = {:.4} s (×{} drawn), γ = {}",
            a.property,
            cert.formation.n(),
            gain,
            a.beta,
            cert.delta,
            a.widen,
            a.gamma
        );
        println!(
            "  {} ({} simulations in {:.1} s, {:.0} per minute)",
            outcome.message, outcome.simulations, elapsed, per_minute
        );
        println!(
            "  worst metric {:.5e} (decay rate of ‖ē‖ for theorem2, position gap for frame-invariance)",
            outcome.worst_metric
        );
        if let Some((case, m)) = &outcome.counterexample {
            println!(
                "  shrunk counterexample: metric {m:.5e}, {} switching segments, τ_lo = {:.3} s",
                case.genome.size(),
                case.tau_lo
            );
        }
        if let Some(c) = &compare {
            println!(
                "  random worst rate {}, adversarial worst rate {} (same budget)",
                c["random_worst_rate"], c["adversarial_worst_rate"]
            );
        }
        for f in &written {
            println!("  wrote {} (replay: pfc simulate --scenario …)", f.display());
        }
    }
    Ok(())
}
