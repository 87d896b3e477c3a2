//! `fuzz`: property-based search for delay patterns that break a claim, with a progress bar,
//! shrinking, replayable counterexamples, and an adversarial search to compare with (with
//! `--theorem linearised`, the adversary's runs are part of the property).

use crate::args::FuzzArgs;
use crate::error::CliError;
use crate::output::FileSet;
use crate::print::num;
use indicatif::{ProgressBar, ProgressStyle};
use pfc_analysis::bracket::{delay_bracket, delay_end, LmiSearch};
use pfc_analysis::linear::theorem_l::LinearisedCertificate;
use pfc_analysis::theorems::{self, DecayTheorem, Scope};
use pfc_analysis::{DelayFrame, Theorem};
use pfc_models::{DelayBounds, Formation};
use pfc_verify::evidence::envelope::LINEARISED_SLACK;
use pfc_verify::evidence::fuzz::{
    adversarial, adversary_replay_files, random_worst, replay_files, run, Certified, FuzzOutcome, FuzzSettings, Judged,
    Property, ADVERSARY_PERIODS, TAU_LO_MAX,
};
use pfc_verify::evidence::trials::DelayKind;
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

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

/// A validated `fuzz` request: the property, the settings, the case to fuzz (δ still to be
/// found when `--delta` is not given) and the output folder.
struct Request<'a> {
    args: &'a FuzzArgs,
    property: Property,
    settings: FuzzSettings,
    cert: Certified,
    /// Theorem 2′'s, Theorem L's or the paper's case.
    judged: Kind,
    /// The fixed lower bound of Theorem 2′ or Theorem L (0 for the paper's theorem).
    fixed_tau_lo: f64,
    dir: PathBuf,
}

/// Which theorem a `theorem2` run judges.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Corrected,
    Linearised,
    Paper,
}

impl<'a> Request<'a> {
    fn new(a: &'a FuzzArgs) -> Result<Self, CliError> {
        let property = a.property.property();
        crate::requests::fuzz(a, property)?;
        if !(a.beta.is_finite() && a.beta > 0.0) {
            return Err(CliError::Usage(format!(
                "β (--beta) must be a positive, finite decay rate [1/s], got {}",
                num(a.beta)
            )));
        }
        let judged = judged_kind(a, property)?;
        let settings =
            FuzzSettings { budget: a.budget, seed: a.seed, duration: 300.0, dt: a.dt, rate_tolerance: 0.02 * a.beta };
        let fixed_tau_lo = if judged != Kind::Paper && a.tau_lo.is_finite() { a.tau_lo.max(0.0) } else { 0.0 };
        let formation = formation(a, judged, fixed_tau_lo, &settings)?;
        if judged != Kind::Paper && !(a.tau_lo.is_finite() && a.tau_lo >= 0.0) {
            return Err(CliError::Usage(format!("--tau-lo must be a finite number >= 0 [s], got {}", num(a.tau_lo))));
        }
        let gain = a.gain.unwrap_or(2.0 * a.beta / formation.n() as f64);
        let cert = Certified {
            formation,
            gain,
            beta: a.beta,
            delta: a.delta.unwrap_or(0.0),
            gamma: a.gamma,
            widen: a.widen,
            // Theorem L's constant is the checked certificate's, set before any simulation
            judged: match judged {
                Kind::Linearised => Judged::Linearised { tau_lo: a.tau_lo, constant: 1.0 },
                Kind::Corrected => Judged::Corrected { tau_lo: a.tau_lo },
                Kind::Paper => Judged::Paper,
            },
        };
        let dir = a.out.clone().unwrap_or_else(|| PathBuf::from("out").join(format!("fuzz-{}-{}", a.property, a.seed)));
        let request = Self { args: a, property, settings, cert, judged, fixed_tau_lo, dir };
        request.validate()?;
        crate::output::check_replaceable_dir(&request.dir, COMMAND).map_err(|e| request.write_error(e))?;
        Ok(request)
    }

    /// The case's own limits and its memory, checked again whenever δ changes.
    fn validate(&self) -> Result<(), CliError> {
        self.cert.validate(&self.settings).map_err(|e| CliError::Usage(e.to_string()))?;
        check_memory(self.cert.formation.n(), self.cert.delta, self.cert.widen, self.fixed_tau_lo, &self.settings)
    }

    fn write_error(&self, source: std::io::Error) -> CliError {
        CliError::Write { path: self.dir.display().to_string(), source }
    }

    /// δ (and Theorem L's constant) from a checked certificate, unless `--delta` gave it: the
    /// Theorem L certificate, if it is Theorem L's case.
    fn certify(&mut self) -> Result<Option<LinearisedCertificate>, CliError> {
        let a = self.args;
        match self.judged {
            Kind::Linearised => {
                let (l, constant) =
                    fuzz_certificate(a.theorem, &self.cert.formation, self.cert.gain, a.beta, a.tau_lo, a.delta)?;
                // δ with τ_lo + δ inside the certificate's τ_hi (no wider by rounding)
                let mut delta = l.tau_hi - l.tau_lo;
                while l.tau_lo + delta > l.tau_hi {
                    delta = f64::from_bits(delta.to_bits() - 1);
                }
                self.cert.delta = delta;
                self.cert.judged = Judged::Linearised { tau_lo: l.tau_lo, constant };
                self.validate()?;
                Ok(Some(l))
            }
            _ if a.delta.is_some() => Ok(None),
            kind => {
                self.cert.delta = self.lmi_delta(kind == Kind::Corrected)?;
                self.validate()?;
                Ok(None)
            }
        }
    }

    /// The δ_max the LMI theorem certifies for (K, β): its end of the bracket ([`delay_end`]).
    fn lmi_delta(&self, corrected: bool) -> Result<f64, CliError> {
        let a = self.args;
        let (theorem, tau_lo): (&'static dyn DecayTheorem, f64) =
            if corrected { (&theorems::Corrected, a.tau_lo) } else { (&theorems::Paper, 0.0) };
        let case = (self.cert.gain, a.beta, DelayFrame::TauLo(tau_lo));
        let end = delay_end(theorem, &self.cert.formation, case, None, LmiSearch::defaults(), &mut |_| {})?;
        end.value.ok_or_else(|| {
            CliError::Usage(format!(
                "the {} theorem certifies no delay interval for K = {}, β = {} (from τ_lo = {} s): give --delta, or a smaller --beta, --gain or --tau-lo",
                theorem.name(),
                num(self.cert.gain),
                num(a.beta),
                num(a.tau_lo)
            ))
        })
    }
}

/// The certificate of a theorem of the linearised loop (`fuzz --theorem linearised`) and its
/// constant c² for J, from a checked
/// certificate only: without `delta`, the largest δ certified from `tau_lo` (as `max-delay`);
/// with it, `[tau_lo, tau_lo + delta]`, refused (a usage error) when Theorem L does not certify it.
fn fuzz_certificate(
    theorem: &'static dyn DecayTheorem,
    formation: &Formation,
    gain: f64,
    beta: f64,
    tau_lo: f64,
    delta: Option<f64>,
) -> Result<(LinearisedCertificate, f64), CliError> {
    let interval = |d: f64| format!("[{}, {}] s", num(tau_lo), num(tau_lo + d));
    let case = format!("N = {}, K = {}, β = {} 1/s", formation.n(), num(gain), num(beta));
    let (t, name) = (format!("Theorem {}", theorem.symbol()), theorem.name());
    let proven = match delta {
        None => {
            let at = (gain, beta, DelayFrame::TauLo(tau_lo));
            let b = delay_bracket(formation, at, &[theorem], LmiSearch::defaults(), &mut |_| {})?;
            b.certified.into_iter().next().and_then(|end| end.proven).ok_or_else(|| {
                CliError::Usage(format!(
                    "{t} certifies no delay interval for {case} from τ_lo = {} s (where the rigid rotation is slower than β nothing can be): give a smaller --beta, --tau-lo or another --gain",
                    num(tau_lo)
                ))
            })?
        }
        Some(d) => {
            let bounds = DelayBounds::with_width(tau_lo, d).map_err(|e| CliError::Usage(e.to_string()))?;
            theorem.certify_at(formation, gain, beta, bounds)?.ok_or_else(|| {
                CliError::Usage(format!(
                    "{t} does not certify {} for {case} (--delta {}): give a smaller --delta, or leave it out for the largest δ {t} certifies from --tau-lo (`pfc max-delay --theorem {name}`)",
                    interval(d),
                    num(d)
                ))
            })?
        }
    };
    let Some(cert) = proven.frequency().cloned() else {
        return Err(CliError::NothingCertified(format!("{t} gave a certificate of another format")));
    };
    match proven.proof.j_constant().filter(|c| c.is_finite() && *c > 0.0) {
        Some(c) => Ok((cert, c)),
        None => Err(CliError::NothingCertified(format!(
            "{t}'s certificate for {} did not pass its check ({}): no constant c to judge by",
            interval(cert.tau_hi - cert.tau_lo),
            proven.proof.failure.unwrap_or_else(|| "no finite c".into())
        ))),
    }
}

/// The theorem a run judges, from `--theorem` and the property: Theorem 2′, a theorem of the
/// linearised loop (judged by its c²), or the paper's; a theorem with a region of starts is refused.
fn judged_kind(a: &FuzzArgs, property: Property) -> Result<Kind, CliError> {
    let t = a.theorem;
    Ok(match (property, t.lmi(), t.scope()) {
        (Property::Theorem2, Some(Theorem::Corrected), _) => Kind::Corrected,
        (Property::Theorem2, None, Scope::LinearisedLoop) => Kind::Linearised,
        (Property::Theorem2, None, _) => {
            return Err(CliError::Usage(format!(
                "fuzz --theorem {} is not built yet: {}'s region of starts is far smaller than the fuzzer's starts; \
                 use --theorem linearised (the same certificate and intervals, judged by c²) or the report's trials, \
                 which start on the region's edge",
                t.name(),
                t.title()
            )))
        }
        _ => Kind::Paper,
    })
}

/// The formation (a 4-agent circle unless given), refused from N alone when the theorem's
/// size, the simulations or, without --delta, the LMI that finds δ would not fit.
fn formation(a: &FuzzArgs, judged: Kind, fixed_tau_lo: f64, settings: &FuzzSettings) -> Result<Formation, CliError> {
    let fits = |n: usize| -> Result<(), CliError> {
        if judged == Kind::Linearised {
            a.theorem.fits(n)?;
        }
        let delta = a.delta.filter(|d| d.is_finite()).unwrap_or(0.0).max(0.0);
        check_memory(n, delta, a.widen.max(1.0), fixed_tau_lo, settings)?;
        if a.delta.is_none() && judged != Kind::Linearised {
            let theorem = if judged == Kind::Corrected { Theorem::Corrected } else { Theorem::Paper };
            pfc_analysis::lmi::theorem2::check_lmi_memory(n, pfc_analysis::Formulation::Decomposed, theorem)?;
        }
        Ok(())
    };
    if a.formation.n.is_none() && a.formation.shape.is_none() && a.formation.scenario.is_none() {
        return Ok(Formation::circle(4, a.formation.radius.unwrap_or(6.0))?);
    }
    a.formation.formation(&fits)
}

/// `--compare`: random sampling against the greedy adversary at the same budget, by decay rate.
#[derive(Debug, Serialize)]
struct Compare {
    budget: u32,
    random_worst_rate: f64,
    adversarial_worst_rate: f64,
    adversarial_kind: DelayKind,
    adversarial_seed: u64,
}

fn compare(request: &Request) -> Compare {
    let (a, cert, settings) = (request.args, &request.cert, &request.settings);
    let b = bar(a.json, a.budget as u64, "random");
    let random = random_worst(cert, settings, &mut |k| b.set_position(k as u64));
    b.finish_and_clear();
    let b = bar(a.json, a.budget as u64, "adversarial");
    let (adv, kind, seed) = adversarial(cert, settings, &mut |k| b.set_position(k as u64));
    b.finish_and_clear();
    Compare {
        budget: a.budget,
        random_worst_rate: random,
        adversarial_worst_rate: adv,
        adversarial_kind: kind,
        adversarial_seed: seed,
    }
}

/// The worst case, the shrunk counterexample and the adversary's, as replay files.
fn files(request: &Request, outcome: &FuzzOutcome) -> FileSet {
    let (cert, settings) = (&request.cert, &request.settings);
    let mut files = FileSet::new();
    for (name, text) in replay_files(cert, &outcome.worst_case, settings, "worst") {
        files.add(name, text);
    }
    if let Some((case, _)) = outcome.counterexample() {
        for (name, text) in replay_files(cert, case, settings, "counterexample") {
            files.add(name, text);
        }
    }
    if let Some(r) = outcome.adversary_counterexample() {
        for (name, text) in adversary_replay_files(cert, r, settings, "adversary-counterexample") {
            files.add(name, text);
        }
    }
    files
}

/// Theorem L's part of the output: its interval, the drawn one, c² and the bound judged.
#[derive(Debug, Serialize)]
struct TheoremLOutput {
    theorem: &'static str,
    interval: [f64; 2],
    drawn: [f64; 2],
    c_squared: f64,
    bound: f64,
    theta: f64,
    linearised: &'static str,
    evidence: &'static str,
}

/// The JSON of `fuzz`.
#[derive(Debug, Serialize)]
struct FuzzOutput<'a> {
    outcome: &'a FuzzOutcome,
    certified: &'a Certified,
    time_s: f64,
    simulations_per_minute: f64,
    compare: Option<Compare>,
    files: Vec<PathBuf>,
    coverage: String,
    #[serde(flatten)]
    theorem_l: Option<TheoremLOutput>,
}

impl FuzzOutput<'_> {
    fn simulations(&self) -> u32 {
        self.outcome.simulations + self.outcome.adversary.len() as u32
    }
}

fn theorem_l_output(request: &Request, certificate: Option<&LinearisedCertificate>) -> Option<TheoremLOutput> {
    let (Judged::Linearised { tau_lo, constant }, Some(l)) = (request.cert.judged, certificate) else { return None };
    let cert = &request.cert;
    Some(TheoremLOutput {
        theorem: "linearised",
        interval: [tau_lo, tau_lo + cert.delta],
        drawn: [tau_lo, tau_lo + cert.widen * cert.delta],
        c_squared: constant,
        bound: constant * (1.0 + LINEARISED_SLACK),
        theta: l.theta,
        linearised: request.args.theorem.conditions(),
        evidence: LINEARISED_EVIDENCE,
    })
}

pub fn fuzz_cmd(a: &FuzzArgs) -> Result<(), CliError> {
    let mut request = Request::new(a)?;
    let certificate = request.certify()?;
    let start = Instant::now();
    let adversary_runs = if request.judged == Kind::Linearised { ADVERSARY_PERIODS.len() as u64 } else { 0 };
    let b = bar(a.json, a.budget as u64 + adversary_runs, "random + shrink");
    let outcome = run(request.property, &request.cert, &request.settings, &mut |k| {
        if k as u64 + adversary_runs > b.length().unwrap_or(0) {
            b.set_length(k as u64 + adversary_runs);
        }
        b.set_position(k as u64);
    });
    b.finish_and_clear();
    let elapsed = start.elapsed().as_secs_f64();
    let compare = a.compare.then(|| compare(&request));
    let files = files(&request, &outcome).replace_dir(&request.dir, COMMAND).map_err(|e| request.write_error(e))?;
    let note = format!("the output folder {} was written in full", request.dir.display());
    let mut out = FuzzOutput {
        outcome: &outcome,
        certified: &request.cert,
        time_s: elapsed,
        simulations_per_minute: 0.0,
        compare,
        files,
        coverage: crate::requests::coverage_text(a.budget),
        theorem_l: theorem_l_output(&request, certificate.as_ref()),
    };
    out.simulations_per_minute = out.simulations() as f64 / elapsed * 60.0;
    if a.json {
        crate::error::emit_json_noting(&out, &note)?;
    } else {
        crate::error::emit_noting(&human(&request, &out), &note)?;
    }
    verdict(&request, &outcome)
}

/// The human summary: the case, Theorem L's certificate and what is judged, the outcome, the
/// worst metric and its meaning, the counterexamples and files.
fn human(request: &Request, out: &FuzzOutput) -> String {
    let (a, cert, outcome) = (request.args, &request.cert, out.outcome);
    let mut o = format!(
        "{}: N = {}, K = {:.4e}, β = {}, δ = {} s (×{} drawn), γ = {}\n",
        a.property,
        cert.formation.n(),
        cert.gain,
        num(a.beta),
        num(cert.delta),
        a.widen,
        a.gamma
    );
    if let Some(l) = &out.theorem_l {
        o += &theorem_l_text(request, l, outcome);
    }
    o += &format!(
        "  {} ({} simulations in {:.1} s, {:.0} per minute)\n",
        outcome.message(),
        out.simulations(),
        out.time_s,
        out.simulations_per_minute
    );
    o += &format!("  worst metric {:.5e} ({})\n", outcome.worst_metric, meaning(request));
    if !outcome.failed() {
        o += &format!("  coverage   {}\n", out.coverage);
    }
    o += &findings_text(outcome);
    if let Some(c) = &out.compare {
        o += &format!(
            "  random worst rate {}, adversarial worst rate {} (same budget)\n",
            num(c.random_worst_rate),
            num(c.adversarial_worst_rate)
        );
    }
    for f in &out.files {
        o += &format!("  wrote {} (replay: pfc simulate --scenario …)\n", f.display());
    }
    o
}

fn theorem_l_text(request: &Request, l: &TheoremLOutput, outcome: &FuzzOutcome) -> String {
    let (a, cert) = (request.args, &request.cert);
    let [lo, hi] = l.interval;
    let drawn = if cert.widen > 1.0 {
        format!(
            "[{}, {}] s (--widen {}: delays outside the certificate, a planted error)",
            num(lo),
            num(l.drawn[1]),
            cert.widen
        )
    } else {
        "that interval".to_string()
    };
    format!(
        "  theorem linearised (Theorem L, docs/theorem-l.md): certified on [{}, {}] s at β = {} 1/s, J(t) ≤ c² e^(−2βt) J(0) to first order with c² = {:.4e}, θ = {:.4} (checked certificate)\n\
         \x20 judged     {} cases and {} greedy adversary runs (decisions every {} steps) on {drawn} from near the formation, {} s each; a run fails if max J(t)e^(2βt)/J(0) > c²·(1 + {LINEARISED_SLACK}) = {:.4e} or it diverges\n\
         \x20 linearised {LINEARISED_EVIDENCE}\n",
        num(lo),
        num(hi),
        num(a.beta),
        l.c_squared,
        l.theta,
        a.budget,
        outcome.adversary.len(),
        ADVERSARY_PERIODS.map(|p| p.to_string()).join(", "),
        num(cert.setup(&outcome.worst_case, &request.settings).duration),
        l.bound
    )
}

/// What the worst metric measures.
fn meaning(request: &Request) -> String {
    let delta = request.cert.delta;
    match (request.property, request.cert.judged) {
        (Property::Theorem2, Judged::Corrected { tau_lo: lo }) => format!(
            "max J(t)e^(2βt)/J(0) over the runs where Assumption 1′ held, Theorem 2′ on [{lo}, {}] s",
            lo + delta
        ),
        (Property::Theorem2, Judged::Linearised { tau_lo: lo, constant }) => format!(
            "max J(t)e^(2βt)/J(0) over the cases, Theorem L on [{}, {}] s with c² = {constant:.4e}",
            num(lo),
            num(lo + delta)
        ),
        (Property::Theorem2, Judged::Paper) => "decay rate of ‖ē‖, the paper's Theorem 2".into(),
        (Property::FrameInvariance, _) => "position gap".into(),
    }
}

/// Assumption 1′'s failures, the shrunk counterexample and the adversary's runs.
fn findings_text(outcome: &FuzzOutcome) -> String {
    let mut o = String::new();
    if let Some(k) = outcome.assumption_failed {
        o += &format!(
            "  Assumption 1′ failed along {k} of {} cases (they neither refute nor confirm)\n",
            outcome.simulations
        );
    }
    if let Some((case, m)) = outcome.counterexample() {
        o += &format!(
            "  shrunk counterexample: metric {m:.5e}, {} switching segments, τ_lo = {:.3} s\n",
            case.genome.size(),
            case.tau_lo
        );
    }
    for r in &outcome.adversary {
        let value = match &r.error {
            Some(e) => format!("not simulated ({e})"),
            None => format!("{:.5e}", r.envelope),
        };
        let left = if r.leaves { " — LEFT c²·e^(−2βt)J(0)" } else { "" };
        o += &format!(
            "  greedy adversary every {} steps (seed {}): max J(t)e^(2βt)/J(0) = {value}{left}\n",
            r.every, r.seed
        );
    }
    o
}

/// The exit: an aborted run, a failure, or (Theorem L) runs not simulated are errors.
fn verdict(request: &Request, outcome: &FuzzOutcome) -> Result<(), CliError> {
    let property = &request.args.property;
    if let Some(why) = outcome.aborted() {
        return Err(CliError::Failed(format!(
            "property `{property}` not checked to its budget: the run aborted ({why}); nothing is verified"
        )));
    }
    if outcome.failed() {
        return Err(CliError::Failed(format!(
            "property `{property}` failed: {} (counterexample written under {})",
            outcome.message(),
            request.dir.display()
        )));
    }
    if request.judged == Kind::Linearised && !outcome.unmeasured.is_empty() {
        return Err(CliError::Failed(format!(
            "property `{property}` not checked to its budget under Theorem L: {} runs could not be simulated ({}); a failed run is not a pass",
            outcome.unmeasured.len(),
            outcome.unmeasured.join("; ")
        )));
    }
    Ok(())
}
