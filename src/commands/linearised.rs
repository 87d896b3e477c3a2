//! `max-delay`, `synthesize`, `max-rate` and `certify` for every theorem that is not an LMI of
//! the paper's Algorithms 1–2 (today Theorem L, docs/theorem-l.md, and Theorem N,
//! docs/theorem-local.md), through the theorem interface and its searches
//! ([`pfc_analysis::theorems`]): what a theorem proves, its conditions and its region come from
//! the theorem, so a new one needs no edit here. Theorem L speaks of the linearised loop about
//! the formation only; Theorem N of the real closed loop, for starts at rest in a region
//! `J(0) ≤ J*` that it proves, with its own constant c′. Every output says which, beside the
//! number.

use crate::args::{DesignArgs, RateArgs, TheoremRef};
use crate::certificate_files::{check_certificate_out, write_certificate_text};
use crate::error::{emit_json_noting, emit_noting, CliError};
use crate::print::{num, unreachable_text};
use pfc_analysis::bracket::{delay_bracket, rate_bracket, Bracket, LmiSearch, Unreachable};
use pfc_analysis::linear::local::LocalRegion;
use pfc_analysis::linear::theorem_l::LinearisedCertificate;
use pfc_analysis::theorems::search::{best_gain, DelaySteps};
use pfc_analysis::theorems::{Proof, ProofDetail, Proven, Scope, TheoremCertificate};
use pfc_analysis::DelayFrame;
use pfc_models::{DelayBounds, Formation};
use serde::Serialize;
use std::fmt::Write;
use std::path::PathBuf;
use std::time::Instant;

/// A Theorem L certificate, checked, as the outputs show it.
#[derive(Debug, Serialize)]
struct Certified {
    tau_lo: f64,
    tau_hi: f64,
    delta: f64,
    beta: f64,
    theta: f64,
    /// The constant c of (TL9): `‖Px(t)‖ ≤ c e^{−βt}‖Px(0)‖`.
    c: Option<f64>,
    /// c², rounded up: `J(t) ≤ c² e^{−2βt} J(0)` to first order (TL8).
    c_squared: Option<f64>,
    /// Proven frequency intervals (the tail included).
    intervals: usize,
    rigorous: bool,
    /// Theorem N: the region of starts and the constant c′ for the real loop.
    #[serde(skip_serializing_if = "Option::is_none")]
    region: Option<LocalRegion>,
    /// Theorem N: why no region was proven.
    #[serde(skip_serializing_if = "Option::is_none")]
    region_failure: Option<String>,
}

impl Certified {
    /// A frequency-test certificate with its theorem's proof (Theorem N's region, when it has one).
    fn of(cert: &LinearisedCertificate, proof: &Proof) -> Self {
        let ProofDetail::Frequency { check, .. } = &proof.detail else {
            unreachable!("a frequency-test certificate has a frequency-test proof")
        };
        Self {
            region: proof.region().cloned(),
            region_failure: proof.region_failure().map(str::to_string),
            rigorous: proof.proven,
            tau_lo: cert.tau_lo,
            tau_hi: cert.tau_hi,
            delta: cert.tau_hi - cert.tau_lo,
            beta: cert.beta,
            theta: cert.theta,
            c: check.constant,
            c_squared: check.j_constant(),
            intervals: check.intervals,
        }
    }

    fn of_proven(p: &Proven) -> Option<Self> {
        p.frequency().map(|c| Self::of(c, &p.proof))
    }
}

/// The JSON of every `--theorem linearised` command.
#[derive(Debug, Serialize)]
struct LinearisedOutput {
    #[serde(skip)]
    kind: TheoremRef,
    theorem: &'static str,
    #[serde(rename = "N")]
    n: usize,
    #[serde(rename = "K")]
    k: f64,
    certified: Option<Certified>,
    /// The proven-unreachable end (docs/limits.md), none found, or the error of its search.
    refuted: Unreachable,
    holds_for: &'static str,
    attempts: usize,
    /// `synthesize`: every gain of the grid, its proven upper end on δ and whether it was searched.
    #[serde(skip_serializing_if = "Option::is_none")]
    gains: Option<Vec<Gain>>,
    time_s: f64,
}

/// One gain of `synthesize --theorem linearised`.
#[derive(Debug, Serialize)]
struct Gain {
    #[serde(rename = "K")]
    k: f64,
    /// The proven upper end on δ (s; 0: no δ > 0), or null when none was found.
    upper_end: Option<f64>,
    /// `false`: skipped, its upper end being at most the δ already certified.
    searched: bool,
}

fn write_certificate(path: Option<&PathBuf>, proven: Option<&Proven>) -> Result<String, CliError> {
    let (Some(path), Some(proven)) = (path, proven) else { return Ok(String::new()) };
    write_certificate_text(path, &proven.certificate.to_json())
}

fn human(out: &LinearisedOutput, what: &str) -> String {
    let kind = out.kind;
    let mut o = String::new();
    writeln!(o, "N = {}, K = {:.4e} 1/s, theorem {} ({})", out.n, out.k, kind.name(), kind.title()).ok();
    match &out.certified {
        Some(c) if c.region_failure.is_some() => {
            writeln!(
                o,
                "  none certified (Theorem N: {})",
                c.region_failure.as_deref().unwrap_or("no region of starts proven")
            )
            .ok();
        }
        Some(c) => {
            let scope = match kind.scope() {
                Scope::LinearisedLoop => "proven for the linearised loop",
                Scope::RealLoop => "proven for the real closed loop (6)–(8), from the region below",
                Scope::Refuted => "a theorem this toolkit refutes: for comparison only",
            };
            writeln!(
                o,
                "  {what} on [{}, {}] s at β = {} 1/s (Theorem {}: {scope})",
                num(c.tau_lo),
                num(c.tau_hi),
                num(c.beta),
                kind.symbol()
            )
            .ok();
            o += &check_text(c, "");
            writeln!(o, "  given      {}", kind.conditions()).ok();
        }
        None => {
            writeln!(
                o,
                "  none certified (Theorem {}; where the rigid rotation is slower than β nothing can be)",
                kind.symbol()
            )
            .ok();
        }
    }
    o += &unreachable_text(&out.refuted);
    if let Some(gains) = &out.gains {
        let searched: Vec<String> = gains.iter().filter(|g| g.searched).map(|g| format!("{:.3e}", g.k)).collect();
        writeln!(
            o,
            "  gains      searched {} of {} (K = {}); the others' proven upper ends are at most the δ certified",
            searched.len(),
            gains.len(),
            searched.join(", ")
        )
        .ok();
    }
    writeln!(o, "  attempts   {}, time {:.2} s", out.attempts, out.time_s).ok();
    o
}

/// The check's line, then what the certificate holds for: Theorem N's region and c′, or Theorem
/// L's c² (with `scope` after it).
fn check_text(c: &Certified, scope: &str) -> String {
    let mut o = format!(
        "  check      rigorous = {}, c = {}, θ = {:.4}, {} proven frequency intervals\n",
        c.rigorous,
        c.c.map_or("—".into(), |c| format!("{c:.4e}")),
        c.theta,
        c.intervals
    );
    match &c.region {
        Some(r) => o += &region_text(r),
        None => {
            o += &format!(
                "  holds for  ‖Px(t)‖ ≤ c e^(−βt) ‖Px(0)‖, i.e. J(t) ≤ c² e^(−2βt) J(0) to first order (c² = {}), for every delay pattern in [τ_lo, τ_hi]{scope}\n",
                c.c_squared.map_or("—".into(), |c| format!("{c:.4e}"))
            )
        }
    }
    o
}

/// Theorem N's region and constant, in words (docs/theorem-local.md (N7)).
fn region_text(r: &LocalRegion) -> String {
    format!(
        "  region     ‖y(0)‖ ≤ r* = {:.3e} m, i.e. J(0) ≤ J* = {:.3e} m² (r* is {:.2e} of the formation's size √C; ε = {})\n\
         \x20 holds for  J(t) ≤ c′² e^(−2βt) J(0) with c′ = {:.4} (c′² = {:.4}; the bound is below J(0) after ln c′/β = {:.0} s; \
         the linear constant c_L = {:.4}), for every delay pattern in [τ_lo, τ_hi]; the formation turns by at most \
         {:.3e} rad per metre of ‖y(0)‖\n",
        r.radius,
        r.cost_radius,
        r.relative_radius,
        r.inflation,
        r.constant,
        r.j_constant,
        r.settling_time,
        r.linear_constant,
        r.drift_per_metre
    )
}

fn emit(json: bool, out: &LinearisedOutput, what: &str, written: &str) -> Result<(), CliError> {
    if json {
        emit_json_noting(out, written)?;
    } else {
        emit_noting(&human(out, what), written)?;
    }
    match &out.certified {
        Some(c) if c.rigorous => Ok(()),
        _ => {
            Err(CliError::NothingCertified(format!("Theorem {} certified nothing (no certificate)", out.kind.symbol())))
        }
    }
}

fn frame(args: &DesignArgs, theorem: TheoremRef) -> Result<DelayFrame, CliError> {
    args.tau_mean.map(DelayFrame::TauMean).or(args.tau_lo.map(DelayFrame::TauLo)).ok_or_else(|| {
        CliError::Usage(format!(
            "--theorem {} needs where the delays lie: give --tau-mean T or --tau-lo A",
            theorem.name()
        ))
    })
}

/// A one-theorem bracket's certificate, attempts and unreachable end.
fn only_end(b: Bracket) -> (Option<Proven>, usize, Unreachable) {
    let end = b.certified.into_iter().next().expect("one theorem searched");
    (end.proven, end.attempts, b.unreachable)
}

/// `max-delay`: the largest δ the theorem certifies at K, searched below the proven upper end.
pub fn max_delay_cmd(args: &DesignArgs, gain: f64, theorem: TheoremRef) -> Result<(), CliError> {
    let start = Instant::now();
    crate::requests::linearised_design(args, Some(gain))?;
    check_certificate_out(args.certificate_out.as_ref())?;
    let formation = args.formation.formation(&|n| Ok(theorem.fits(n)?))?;
    let frame = frame(args, theorem)?;
    let b = delay_bracket(&formation, (gain, args.beta, frame), &[theorem], LmiSearch::defaults(), &mut |_| {})?;
    let (proven, attempts, refuted) = only_end(b);
    let found = Found { gain, proven, attempts, gains: None };
    finish_delay(args, &formation, found, refuted, start, theorem)
}

/// The gains of `synthesize`: K = (β/N)·{1.25, …, 6}.
const GAIN_MULTIPLES: [f64; 7] = [1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0];

/// `synthesize`: the gain of the grid [`GAIN_MULTIPLES`] with the largest δ the theorem
/// certifies, by branch and bound on the gains' proven upper ends.
pub fn synthesize_cmd(args: &DesignArgs, theorem: TheoremRef) -> Result<(), CliError> {
    let start = Instant::now();
    crate::requests::linearised_design(args, None)?;
    check_certificate_out(args.certificate_out.as_ref())?;
    let formation = args.formation.formation(&|n| Ok(theorem.fits(n)?))?;
    let frame = frame(args, theorem)?;
    let n = formation.n() as f64;
    let gains: Vec<f64> = GAIN_MULTIPLES.iter().map(|m| m * args.beta / n).collect();
    let r = best_gain(theorem, &formation, &gains, args.beta, frame, DelaySteps::DEFAULT)?;
    let gain = r.best.as_ref().map_or(2.0 * args.beta / n, |b| b.0);
    // the shown gain's upper end as the search found it (2β/N, shown when none is certified, is on the grid)
    let upper = r.gains.iter().find(|g| g.gain == gain).and_then(|g| g.upper.clone());
    let searched = r.gains.iter().map(|g| Gain { k: g.gain, upper_end: g.ceiling(), searched: g.searched }).collect();
    let proven = r.best.and_then(|b| b.1.proven);
    let found = Found { gain, proven, attempts: r.attempts, gains: Some(searched) };
    finish_delay(args, &formation, found, Unreachable::Delay(upper), start, theorem)
}

/// What a δ search found: the gain, its certificate, the attempts, and (synthesize) the gains.
struct Found {
    gain: f64,
    proven: Option<Proven>,
    attempts: usize,
    gains: Option<Vec<Gain>>,
}

fn finish_delay(
    args: &DesignArgs,
    formation: &Formation,
    found: Found,
    refuted: Unreachable,
    start: Instant,
    theorem: TheoremRef,
) -> Result<(), CliError> {
    let written = write_certificate(args.certificate_out.as_ref(), found.proven.as_ref())?;
    let out = LinearisedOutput {
        kind: theorem,
        theorem: theorem.name(),
        n: formation.n(),
        k: found.gain,
        certified: found.proven.as_ref().and_then(Certified::of_proven),
        refuted,
        holds_for: theorem.conditions(),
        attempts: found.attempts,
        gains: found.gains,
        time_s: start.elapsed().as_secs_f64(),
    };
    let what =
        out.certified.as_ref().map_or(String::new(), |c| format!("δ_{}        {} s", theorem.symbol(), num(c.delta)));
    emit(args.json, &out, &what, &written)
}

/// `max-rate`: the largest β the theorem certifies at K on the interval.
pub fn max_rate_cmd(args: &RateArgs, theorem: TheoremRef) -> Result<(), CliError> {
    let start = Instant::now();
    crate::requests::linearised_rate(args)?;
    check_certificate_out(args.certificate_out.as_ref())?;
    let formation = args.formation.formation(&|n| Ok(theorem.fits(n)?))?;
    let bounds = DelayBounds::new(args.tau_lo, args.tau_hi)?;
    let b = rate_bracket(&formation, args.gain, bounds, &[theorem], LmiSearch::defaults(), &mut |_| {})?;
    let (proven, attempts, refuted) = only_end(b);
    let written = write_certificate(args.certificate_out.as_ref(), proven.as_ref())?;
    let out = LinearisedOutput {
        kind: theorem,
        theorem: theorem.name(),
        n: formation.n(),
        k: args.gain,
        certified: proven.as_ref().and_then(Certified::of_proven),
        refuted,
        holds_for: theorem.conditions(),
        attempts,
        gains: None,
        time_s: start.elapsed().as_secs_f64(),
    };
    let what =
        out.certified.as_ref().map_or(String::new(), |c| format!("β_{}        {:.4e} 1/s", theorem.symbol(), c.beta));
    emit(args.json, &out, &what, &written)
}

/// What `certify --json` prints for a Theorem L certificate: whether it is proven, and if not
/// the condition that failed; `holds_for` only when proven.
#[derive(Debug, Serialize)]
struct CertifyOutput {
    #[serde(skip)]
    kind: TheoremRef,
    theorem: &'static str,
    #[serde(rename = "N")]
    n: usize,
    #[serde(rename = "K")]
    k: f64,
    proven: bool,
    /// The first condition of the check that failed (null when proven).
    failure: Option<String>,
    certificate: Certified,
    holds_for: Option<&'static str>,
    time_s: f64,
}

/// The human summary of a checked certificate: the verdict first, the failed condition when it
/// fails, and what it holds for only when it is proven.
fn certify_human(out: &CertifyOutput) -> String {
    let c = &out.certificate;
    let mut o = String::new();
    let verdict = if out.proven { "PROVEN" } else { "NOT proven" };
    writeln!(
        o,
        "{verdict}: certificate of {}, N = {}, K = {:.4e} 1/s, δ = {} s on [{}, {}] s at β = {} 1/s",
        out.kind.title(),
        out.n,
        out.k,
        num(c.delta),
        num(c.tau_lo),
        num(c.tau_hi),
        num(c.beta)
    )
    .ok();
    if let Some(f) = &out.failure {
        writeln!(o, "  failed     {f}").ok();
        return o;
    }
    o += &check_text(c, ", proven for the linearised loop");
    writeln!(o, "  given      {}", out.kind.conditions()).ok();
    o
}

/// `certify` on a frequency-test certificate (already parsed and within its theorem's limits,
/// [`crate::certificate_files::validate_linearised`]): its theorem's check (Theorem N's adds the
/// region), then the verdict.
pub fn certify(certificate: &TheoremCertificate, json: bool) -> Result<(), CliError> {
    let start = Instant::now();
    let theorem = certificate.theorem();
    let Some(cert) = certificate.frequency() else {
        return Err(CliError::Usage(format!("a {} certificate holds scalings, θ and frequencies", theorem.name())));
    };
    let proof = theorem.check(certificate)?;
    let out = CertifyOutput {
        kind: theorem,
        theorem: theorem.name(),
        n: cert.n,
        k: cert.gain,
        proven: proof.proven,
        failure: proof.failure.clone(),
        certificate: Certified::of(cert, &proof),
        holds_for: proof.proven.then_some(theorem.conditions()),
        time_s: start.elapsed().as_secs_f64(),
    };
    if json {
        emit_json_noting(&out, "")?;
    } else {
        emit_noting(&certify_human(&out), "")?;
    }
    match proof.failure {
        None => Ok(()),
        Some(f) => Err(CliError::NotProven(format!("the Theorem {} certificate is not proven: {f}", theorem.symbol()))),
    }
}
