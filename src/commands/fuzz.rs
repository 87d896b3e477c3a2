//! `fuzz`: property-based search for delay patterns that break a claim, with a progress bar,
//! shrinking, replayable counterexamples, and an adversarial search to compare with (with
//! `--theorem linearised`, the adversary's runs are part of the property).

use crate::commands::design::{num, parse_theorem, FormationArgs, TheoremRef};
use crate::commands::linearised;
use crate::error::CliError;
use crate::output::FileSet;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use pfc_analysis::theorems::DecayTheorem;
use pfc_analysis::{max_delay, DelayFrame, DesignProblem, SearchOptions, Theorem, TheoremChoice};
use pfc_verify::evidence::envelope::LINEARISED_SLACK;
use pfc_verify::evidence::fuzz::{
    adversarial, adversary_replay_files, random_worst, replay_files, run, Certified, FuzzSettings, Judged, Property,
    ADVERSARY_PERIODS, TAU_LO_MAX,
};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug, Clone)]
pub struct FuzzArgs {
    /// The property: `theorem2` (a certified (K, β, δ) ⇒ the theorem's conclusion on every generated run:
    /// the envelope J(t) ≤ e^(−2βt)J(0) with the default `--theorem corrected`, ≤ c²e^(−2βt)J(0) with
    /// `linearised`, the decay rate of ‖ē‖ ≥ β only with `paper`) or `frame-invariance`.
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
    /// Delay interval δ [s]; default: the δ_max that the theorem certifies for (K, β) (with `--theorem
    /// linearised`, an interval Theorem L does not certify is refused).
    #[arg(long, allow_hyphen_values = true)]
    pub delta: Option<f64>,
    /// `corrected` (Theorem 2′: delays in [--tau-lo, --tau-lo + δ], starts near the formation, judged by
    /// J(t) ≤ e^(−2βt)J(0) where Assumption 1′ holds), `linearised` (Theorem L, N ≤ 12: δ and the
    /// bound c² from its checked certificate on [--tau-lo, --tau-lo + δ]; every case starts near the
    /// formation, runs for the slow rigid mode's horizon (300–3000 s) and fails when max J(t)e^(2βt)/J(0)
    /// exceeds c²·(1 + 0.02) or the run diverges; after the cases, the greedy adversary runs 4 times on the
    /// same interval, deciding every 1, 10, 100 and 1000 steps, judged alike and part of the property;
    /// proven for the linearised loop only, so a pass is evidence near the formation, not a proof) or
    /// `paper` (Theorem 2: τ_lo drawn, decay rate judged).
    #[arg(long, default_value = "corrected", value_parser = parse_theorem)]
    pub theorem: TheoremRef,
    /// Lower delay bound τ_lo [s] of Theorem 2′'s or Theorem L's interval.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub tau_lo: f64,
    /// γ of the simulated controller (0 plants a bug: the predictor off).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub gamma: f64,
    /// Draw delays from an interval this many times wider than δ (> 1 plants a bug).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub widen: f64,
    /// Simulation step [s].
    #[arg(long, default_value_t = 0.02, allow_hyphen_values = true)]
    pub dt: f64,
    /// Also compare random sampling with the greedy adversary at the same budget, by decay rate (on
    /// τ̄ = 150 s; with `--theorem linearised` on its certified interval).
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

/// What a pass of `fuzz --theorem linearised` is evidence of.
const LINEARISED_EVIDENCE: &str = "Theorem L is proven for the linearised loop only (Theorem N, --theorem local, carries it to the real loop in a proven region far smaller than these starts): a pass is evidence for the nonlinear loop near the formation, not a proof";

/// The command that the output folder's manifest names.
pub const COMMAND: &str = "pfc fuzz";

/// Refuses a fuzz run whose largest simulation (N agents, the longest case for delays up to
/// `widen · δ` above the longest lower bound, its delays recorded for the replay files) and
/// per-case bookkeeping (`--budget`) would not fit the memory limit, before anything is
/// allocated.
/// `tau_lo`: the fixed lower bound of Theorem 2′ or Theorem L (0 for the paper's theorem); the
/// longest case starts from it or from [`TAU_LO_MAX`], whichever is larger, and runs for at most
/// the rigid mode's horizon cap (Theorem L's cases, and one constant delay per pair).
fn check_memory(n: usize, delta: f64, widen: f64, tau_lo: f64, s: &FuzzSettings) -> Result<(), CliError> {
    let longest = s
        .duration
        .max(3.0 * (TAU_LO_MAX.max(tau_lo) + widen * delta))
        .max(pfc_verify::evidence::trials::SLOW_HORIZON_CAP);
    let steps = (longest / s.dt).ceil();
    let estimate = pfc_models::sim::memory_estimate(n, steps, true, usize::MAX) + 256.0 * s.budget as f64;
    pfc_models::sim::check_memory(
        estimate,
        &format!(
            "a fuzz run of N = {n} agents, up to {} steps per case and --budget {}",
            pfc_models::error::num(steps),
            s.budget
        ),
        "use a smaller --n, δ, --widen, --budget or a larger --dt",
    )
    .map_err(CliError::Model)
}

pub fn fuzz_cmd(a: &FuzzArgs) -> Result<(), CliError> {
    let property = Property::parse(&a.property).ok_or_else(|| {
        CliError::Usage(format!("unknown property `{}`; use one of {}", a.property, Property::NAMES.join(", ")))
    })?;
    super::requests::fuzz(a, property)?;
    if !(a.beta.is_finite() && a.beta > 0.0) {
        return Err(CliError::Usage(format!(
            "β (--beta) must be a positive, finite decay rate [1/s], got {}",
            pfc_models::error::num(a.beta)
        )));
    }
    let settings =
        FuzzSettings { budget: a.budget, seed: a.seed, duration: 300.0, dt: a.dt, rate_tolerance: 0.02 * a.beta };
    let corrected = a.theorem.lmi() == Some(Theorem::Corrected) && property == Property::Theorem2;
    if a.theorem.name() == pfc_analysis::theorems::Local.name() {
        return Err(CliError::Usage(
            "fuzz --theorem local is not built yet: Theorem N's region J(0) ≤ J* is far smaller than the fuzzer's starts; \
             use --theorem linearised (the same certificate and intervals, judged by c²) or the report's Theorem N trials, \
             which start on the region's edge"
                .into(),
        ));
    }
    let linearised = a.theorem.name() == pfc_analysis::theorems::Linearised.name() && property == Property::Theorem2;
    let theorem = if corrected { Theorem::Corrected } else { Theorem::Paper };
    let fixed_tau_lo = if corrected || linearised { a.tau_lo.max(0.0) } else { 0.0 };
    let fixed_tau_lo = if fixed_tau_lo.is_finite() { fixed_tau_lo } else { 0.0 };
    // refused from N alone: Theorem L's size, the simulations and, without --delta, the LMI that finds δ
    let fits = |n: usize| -> Result<(), CliError> {
        if linearised {
            a.theorem.fits(n)?;
        }
        check_memory(
            n,
            a.delta.filter(|d| d.is_finite()).unwrap_or(0.0).max(0.0),
            a.widen.max(1.0),
            fixed_tau_lo,
            &settings,
        )?;
        if a.delta.is_none() && !linearised {
            pfc_analysis::theorem2::check_lmi_memory(n, pfc_analysis::Formulation::Decomposed, theorem)?;
        }
        Ok(())
    };
    let formation = if a.formation.n.is_none() && a.formation.shape.is_none() && a.formation.scenario.is_none() {
        pfc_models::Formation::circle(4, a.formation.radius.unwrap_or(6.0))?
    } else {
        a.formation.formation(&fits)?
    };
    let n = formation.n() as f64;
    let gain = a.gain.unwrap_or(2.0 * a.beta / n);
    if (corrected || linearised) && !(a.tau_lo.is_finite() && a.tau_lo >= 0.0) {
        return Err(CliError::Usage(format!(
            "--tau-lo must be a finite number >= 0 [s], got {}",
            pfc_models::error::num(a.tau_lo)
        )));
    }
    let mut cert = Certified {
        formation,
        gain,
        beta: a.beta,
        delta: a.delta.unwrap_or(0.0),
        gamma: a.gamma,
        widen: a.widen,
        // Theorem L's constant is the checked certificate's, set below before any simulation
        judged: if linearised {
            Judged::Linearised { tau_lo: a.tau_lo, constant: 1.0 }
        } else if corrected {
            Judged::Corrected { tau_lo: a.tau_lo }
        } else {
            Judged::Paper
        },
    };
    cert.validate(&settings).map_err(|e| CliError::Usage(e.to_string()))?;
    check_memory(cert.formation.n(), cert.delta, cert.widen, fixed_tau_lo, &settings)?;
    let dir = a.out.clone().unwrap_or_else(|| PathBuf::from("out").join(format!("fuzz-{}-{}", a.property, a.seed)));
    let write_error = |source| CliError::Write { path: dir.display().to_string(), source };
    crate::output::check_replaceable_dir(&dir, COMMAND).map_err(write_error)?;
    let mut certificate = None;
    if linearised {
        let (l, constant) = linearised::fuzz_certificate(&cert.formation, gain, a.beta, a.tau_lo, a.delta)?;
        // δ with τ_lo + δ inside the certificate's τ_hi (no wider by rounding)
        let mut delta = l.tau_hi - l.tau_lo;
        while l.tau_lo + delta > l.tau_hi {
            delta = f64::from_bits(delta.to_bits() - 1);
        }
        cert.delta = delta;
        cert.judged = Judged::Linearised { tau_lo: l.tau_lo, constant };
        cert.validate(&settings).map_err(|e| CliError::Usage(e.to_string()))?;
        check_memory(cert.formation.n(), cert.delta, cert.widen, fixed_tau_lo, &settings)?;
        certificate = Some(l);
    } else if a.delta.is_none() {
        let choice =
            if corrected { TheoremChoice::Corrected(DelayFrame::TauLo(a.tau_lo)) } else { TheoremChoice::Paper(None) };
        let problem = DesignProblem::new(cert.formation.clone(), a.beta, None, choice)?;
        let report = max_delay(&problem, gain, &SearchOptions::default(), &mut |_| {})?;
        let Some(delta) = report.delta_max() else {
            return Err(CliError::Usage(format!(
                "the {} theorem certifies no delay interval for K = {}, β = {} (from τ_lo = {} s): give --delta, or a smaller --beta, --gain or --tau-lo",
                choice.theorem(),
                pfc_models::error::num(gain),
                pfc_models::error::num(a.beta),
                pfc_models::error::num(a.tau_lo)
            )));
        };
        cert.delta = delta;
        cert.validate(&settings).map_err(|e| CliError::Usage(e.to_string()))?;
        check_memory(cert.formation.n(), cert.delta, cert.widen, fixed_tau_lo, &settings)?;
    }
    let start = Instant::now();
    let adversary_runs = if linearised { ADVERSARY_PERIODS.len() as u64 } else { 0 };
    let b = bar(a.json, a.budget as u64 + adversary_runs, "random + shrink");
    let outcome = run(property, &cert, &settings, &mut |k| {
        if k as u64 + adversary_runs > b.length().unwrap_or(0) {
            b.set_length(k as u64 + adversary_runs);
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
    let mut files = FileSet::new();
    for (name, text) in replay_files(&cert, &outcome.worst_case, &settings, "worst") {
        files.add(name, text);
    }
    if let Some((case, _)) = outcome.counterexample() {
        for (name, text) in replay_files(&cert, case, &settings, "counterexample") {
            files.add(name, text);
        }
    }
    if let Some(r) = outcome.adversary_counterexample() {
        for (name, text) in adversary_replay_files(&cert, r, &settings, "adversary-counterexample") {
            files.add(name, text);
        }
    }
    let written = files.replace_dir(&dir, COMMAND).map_err(write_error)?;
    let note = format!("the output folder {} was written in full", dir.display());
    let simulations = outcome.simulations + outcome.adversary.len() as u32;
    let per_minute = simulations as f64 / elapsed * 60.0;
    let theorem_l = match (cert.judged, &certificate) {
        (Judged::Linearised { tau_lo, constant }, Some(l)) => Some((tau_lo, tau_lo + cert.delta, constant, l)),
        _ => None,
    };
    if a.json {
        let mut json = serde_json::json!({
            "outcome": outcome, "certified": cert, "time_s": elapsed, "simulations_per_minute": per_minute,
            "compare": compare, "files": written, "coverage": super::requests::coverage_text(a.budget),
        });
        if let Some((lo, hi, c, l)) = theorem_l {
            let extra = serde_json::json!({
                "theorem": "linearised",
                "interval": [lo, hi],
                "drawn": [lo, lo + cert.widen * cert.delta],
                "c_squared": c,
                "bound": c * (1.0 + LINEARISED_SLACK),
                "theta": l.theta,
                "linearised": a.theorem.conditions(),
                "evidence": LINEARISED_EVIDENCE,
            });
            json.as_object_mut().expect("an object").extend(extra.as_object().expect("an object").clone());
        }
        crate::error::emit_json_noting(&json, &note)?;
    } else {
        use std::fmt::Write;
        let mut o = String::new();
        writeln!(
            o,
            "{}: N = {}, K = {:.4e}, β = {}, δ = {} s (×{} drawn), γ = {}",
            a.property,
            cert.formation.n(),
            gain,
            crate::render::figures::tick_label(a.beta),
            crate::render::figures::tick_label(cert.delta),
            a.widen,
            a.gamma
        )
        .ok();
        if let Some((lo, hi, c, l)) = theorem_l {
            writeln!(
                o,
                "  theorem linearised (Theorem L, docs/theorem-l.md): certified on [{}, {}] s at β = {} 1/s, J(t) ≤ c² e^(−2βt) J(0) to first order with c² = {c:.4e}, θ = {:.4} (checked certificate)",
                num(lo),
                num(hi),
                num(a.beta),
                l.theta
            )
            .ok();
            writeln!(
                o,
                "  judged     {} cases and {} greedy adversary runs (decisions every {} steps) on {} from near the formation, {} s each; a run fails if max J(t)e^(2βt)/J(0) > c²·(1 + {LINEARISED_SLACK}) = {:.4e} or it diverges",
                a.budget,
                outcome.adversary.len(),
                ADVERSARY_PERIODS.map(|p| p.to_string()).join(", "),
                if cert.widen > 1.0 {
                    format!(
                        "[{}, {}] s (--widen {}: delays outside the certificate, a planted error)",
                        num(lo),
                        num(lo + cert.widen * cert.delta),
                        cert.widen
                    )
                } else {
                    "that interval".to_string()
                },
                num(cert.setup(&outcome.worst_case, &settings).duration),
                c * (1.0 + LINEARISED_SLACK)
            )
            .ok();
            writeln!(o, "  linearised {LINEARISED_EVIDENCE}").ok();
        }
        writeln!(
            o,
            "  {} ({} simulations in {:.1} s, {:.0} per minute)",
            outcome.message(),
            simulations,
            elapsed,
            per_minute
        )
        .ok();
        let meaning = match (property, cert.judged) {
            (Property::Theorem2, Judged::Corrected { tau_lo: lo }) => format!(
                "max J(t)e^(2βt)/J(0) over the runs where Assumption 1′ held, Theorem 2′ on [{lo}, {}] s",
                lo + cert.delta
            ),
            (Property::Theorem2, Judged::Linearised { tau_lo: lo, constant }) => format!(
                "max J(t)e^(2βt)/J(0) over the cases, Theorem L on [{}, {}] s with c² = {constant:.4e}",
                num(lo),
                num(lo + cert.delta)
            ),
            (Property::Theorem2, Judged::Paper) => "decay rate of ‖ē‖, the paper's Theorem 2".into(),
            (Property::FrameInvariance, _) => "position gap".into(),
        };
        writeln!(o, "  worst metric {:.5e} ({meaning})", outcome.worst_metric).ok();
        if !outcome.failed() {
            writeln!(o, "  coverage   {}", super::requests::coverage_text(a.budget)).ok();
        }
        if let Some(k) = outcome.assumption_failed {
            writeln!(
                o,
                "  Assumption 1′ failed along {k} of {} cases (they neither refute nor confirm)",
                outcome.simulations
            )
            .ok();
        }
        if let Some((case, m)) = outcome.counterexample() {
            writeln!(
                o,
                "  shrunk counterexample: metric {m:.5e}, {} switching segments, τ_lo = {:.3} s",
                case.genome.size(),
                case.tau_lo
            )
            .ok();
        }
        for r in &outcome.adversary {
            writeln!(
                o,
                "  greedy adversary every {} steps (seed {}): max J(t)e^(2βt)/J(0) = {}{}",
                r.every,
                r.seed,
                match &r.error {
                    Some(e) => format!("not simulated ({e})"),
                    None => format!("{:.5e}", r.envelope),
                },
                if r.leaves { " — LEFT c²·e^(−2βt)J(0)" } else { "" }
            )
            .ok();
        }
        if let Some(c) = &compare {
            writeln!(
                o,
                "  random worst rate {}, adversarial worst rate {} (same budget)",
                c["random_worst_rate"], c["adversarial_worst_rate"]
            )
            .ok();
        }
        for f in &written {
            writeln!(o, "  wrote {} (replay: pfc simulate --scenario …)", f.display()).ok();
        }
        crate::error::emit_noting(&o, &note)?;
    }
    if let Some(why) = outcome.aborted() {
        return Err(CliError::Failed(format!(
            "property `{}` not checked to its budget: the run aborted ({why}); nothing is verified",
            a.property
        )));
    }
    if outcome.failed() {
        return Err(CliError::Failed(format!(
            "property `{}` failed: {} (counterexample written under {})",
            a.property,
            outcome.message(),
            dir.display()
        )));
    }
    if linearised && !outcome.unmeasured.is_empty() {
        return Err(CliError::Failed(format!(
            "property `{}` not checked to its budget under Theorem L: {} runs could not be simulated ({}); a failed run is not a pass",
            a.property,
            outcome.unmeasured.len(),
            outcome.unmeasured.join("; ")
        )));
    }
    Ok(())
}
