//! `max-delay`, `synthesize`, `max-rate` and `certify` for the LMI theorems: Theorem 2′ (the
//! default) or the paper's Theorem 2, searched by the paper's Algorithms 1–2 (or the fast search).

use crate::args::{DesignArgs, RateArgs};
use crate::certificate_files::{check_certificate_out, write_certificate_text};
use crate::error::{emit, emit_json, emit_json_noting, emit_noting, CliError};
use crate::print::{num, progress_bar, unreachable_text};
use indicatif::ProgressBar;
use pfc_analysis::bracket::Unreachable;
use pfc_analysis::limits::obstruction::SearchBudget;
use pfc_analysis::limits::upper::{delay_upper_end, rate_upper_end, DeltaSearch};
use pfc_analysis::lmi::region::Region;
use pfc_analysis::theorems::Scope;
use pfc_analysis::{
    max_delay, max_rate, synthesize, Algorithm, Certificate, CertifyReport, DelayFrame, DesignProblem, DesignReport,
    Progress, RateEvidence, RateReport, Theorem, UpperEvidence,
};
use pfc_models::{DelayBounds, Formation};
use serde::Serialize;
use std::fmt::Write;
use std::path::PathBuf;

/// What a certificate of `theorem` says, for the human summaries.
fn theorem_text(theorem: Theorem) -> &'static str {
    match theorem {
        Theorem::Corrected => "Theorem 2′: Ω′ ≺ 0 proven rigorously",
        Theorem::Paper => {
            "the paper's Theorem 2, refuted by this toolkit's REPORT.md: Ω ≺ 0 proven, which certifies nothing"
        }
    }
}

/// Writes the certificate to `path` atomically; an existing file there is replaced only if
/// it is a certificate. Returns what was written, for a message about a failed stdout.
fn write_certificate(path: Option<&PathBuf>, certificate: Option<&Certificate>) -> Result<String, CliError> {
    let Some(path) = path else { return Ok(String::new()) };
    let Some(cert) = certificate else {
        return Ok(format!("no certificate was written to {} (nothing certified)", path.display()));
    };
    write_certificate_text(path, &cert.to_json())
}

/// The proven-unreachable end of δ (docs/limits.md) at the report's gain and placement, when
/// it has both (null otherwise), or the error of its search.
fn delay_refuted(problem: &DesignProblem, report: &DesignReport) -> Unreachable {
    let (Some(k), Some(frame)) = (report.k, problem.choice.frame()) else { return Unreachable::Delay(None) };
    Unreachable::delay(delay_upper_end(&problem.formation, k, problem.beta, frame, DeltaSearch::DEFAULT))
}

/// What a certificate of `theorem` rests on: for Theorem 2′ its region of starts (Corollary 2′)
/// and its theorem's conditions; the paper's theorem is refuted and rests on nothing.
#[derive(Debug, Serialize)]
struct HoldsFor {
    region: Option<Region>,
    region_text: String,
    conditions: Option<&'static str>,
}

impl HoldsFor {
    fn of(formation: &Formation, h: f64, theorem: Theorem) -> Self {
        match pfc_analysis::theorems::by_name(theorem.name()) {
            Ok(t) if t.scope() != Scope::Refuted => {
                let region = Region::of(formation, h);
                Self { region: Some(region), region_text: region.text(), conditions: Some(t.conditions()) }
            }
            Ok(t) => Self { region: None, region_text: t.conditions().to_string(), conditions: None },
            Err(e) => Self { region: None, region_text: e.to_string(), conditions: None },
        }
    }

    fn text(&self) -> String {
        let mut o = format!("  holds for  {}\n", self.region_text);
        if let Some(c) = self.conditions {
            o += &format!("  given      {c}\n");
        }
        o
    }
}

/// The JSON of `max-delay`, `synthesize` and `max-rate`: the search's report, the proven-unreachable
/// end and what a certificate holds for.
#[derive(Debug, Serialize)]
struct LmiOutput<'a, R: Serialize> {
    #[serde(flatten)]
    report: &'a R,
    refuted: Unreachable,
    holds_for: HoldsFor,
}

/// The JSON of `certify` on an LMI certificate: the check, and what it holds for when proven.
#[derive(Debug, Serialize)]
struct CertifyOutput<'a> {
    #[serde(flatten)]
    report: &'a CertifyReport,
    holds_for: Option<HoldsFor>,
}

fn finish(args: &DesignArgs, problem: &DesignProblem, report: &DesignReport) -> Result<(), CliError> {
    let written = write_certificate(args.certificate_out.as_ref(), report.certificate())?;
    let out = LmiOutput {
        report,
        refuted: delay_refuted(problem, report),
        holds_for: HoldsFor::of(&problem.formation, problem.h, problem.theorem()),
    };
    if args.json {
        emit_json_noting(&out, &written)?;
    } else {
        let text = human_design(report, args.certificate_out.as_ref())
            + &out.holds_for.text()
            + &unreachable_text(&out.refuted);
        emit_noting(&text, &written)?;
    }
    match (report.certified.is_some(), report.k) {
        (true, _) => Ok(()),
        (false, None) => {
            Err(CliError::NothingCertified("no gain certified: no K tried has a proven certificate".into()))
        }
        (false, Some(_)) => Err(CliError::NothingCertified("no delay interval certified (no certificate)".into())),
    }
}

/// The human summary of `max-delay` / `synthesize`: the δ bracket, whose upper end is called
/// infeasible only when a dual bound proves it.
fn human_design(report: &DesignReport, certificate_out: Option<&PathBuf>) -> String {
    let mut o = String::new();
    writeln!(
        o,
        "N = {}, K = {}, β = {} 1/s, H = {:.4e} m², theorem {}{}",
        report.n,
        report.k.map_or("none: no gain certified".into(), |k| format!("{k:.4e} 1/s")),
        num(report.beta),
        report.h,
        report.choice.theorem(),
        frame_text(report.choice.frame())
    )
    .ok();
    match &report.certified {
        Some(c) => writeln!(
            o,
            "  δ_max      {} s on [{}, {}] s  ({})",
            num(c.delta_max),
            num(c.certificate.tau_lo),
            num(c.certificate.tau_hi),
            theorem_text(report.choice.theorem())
        ),
        None => writeln!(o, "  δ_max      none: no δ tried was certified (no certificate)"),
    }
    .ok();
    if let Some(up) = &report.upper_end {
        writeln!(
            o,
            "  bracket    [{}, {}) s; at {} s {}",
            report.delta_max().map_or("0".into(), num),
            num(up.delta),
            num(up.delta),
            evidence_text(&up.evidence)
        )
        .ok();
    }
    if let Some(c) = &report.certified {
        writeln!(o, "  check      rigorous = {}, margin = {}", c.check.rigorous, margin_text(c.check.margin)).ok();
    }
    writeln!(
        o,
        "  LMI solves {}, iterations {}, stop: {}, {} / {}",
        report.lmi_solves,
        report.iterations,
        report.stop,
        report.formulation.name(),
        match report.algorithm {
            Algorithm::Printed => "printed",
            Algorithm::Fast => "fast",
        }
    )
    .ok();
    writeln!(o, "  time       {:.2} s", report.time_s).ok();
    if let Some(path) = certificate_out {
        match report.certified {
            Some(_) => writeln!(o, "  wrote      {}", path.display()),
            None => writeln!(o, "  not written {} (nothing to certify)", path.display()),
        }
        .ok();
    }
    o
}

/// The upper end's evidence for people: "infeasible" only with a proof.
fn evidence_text(e: &UpperEvidence) -> String {
    match e {
        UpperEvidence::ProvenInfeasible { bound } => format!(
            "proven infeasible by a checked dual bound: no multipliers of the solved (nondimensional) system with every entry below R = {} in magnitude, X1's weight normalised to 1",
            radius_text(bound.radius)
        ),
        UpperEvidence::NotProven { why } => format!("not proven either way ({why})"),
    }
}

/// The dual bound's radius R for people (∞ when every residual is 0).
fn radius_text(r: f64) -> String {
    if r.is_infinite() {
        "∞".to_string()
    } else {
        format!("{r:.3e}")
    }
}

fn show(bar: &ProgressBar, p: &Progress) {
    let verdict = if p.feasible { "certified" } else { "not proven" };
    bar.set_message(format!("solve {}: K = {:.4e}, δ = {:.4} s, {verdict}", p.solves, p.k, p.delta));
    bar.tick();
}

fn frame_text(frame: Option<DelayFrame>) -> String {
    match frame {
        Some(DelayFrame::TauMean(t)) => format!(", delays centred on τ̄ = {t} s"),
        Some(DelayFrame::TauLo(a)) => format!(", delays from τ_lo = {a} s"),
        None => String::new(),
    }
}

/// A margin for people: `1.234e-5`, or `not computed`.
fn margin_text(m: Option<f64>) -> String {
    m.map_or_else(|| "not computed".to_string(), |m| format!("{m:.3e}"))
}

pub fn max_delay_cmd(args: &DesignArgs, gain: f64) -> Result<(), CliError> {
    check_certificate_out(args.certificate_out.as_ref())?;
    let bar = progress_bar(args.json);
    let problem = args.problem()?;
    let report = max_delay(&problem, gain, &args.options(), &mut |p: Progress| show(&bar, &p))?;
    bar.finish_and_clear();
    finish(args, &problem, &report)
}

pub fn synthesize_cmd(args: &DesignArgs) -> Result<(), CliError> {
    check_certificate_out(args.certificate_out.as_ref())?;
    let bar = progress_bar(args.json);
    let problem = args.problem()?;
    let report = synthesize(&problem, &args.options(), &mut |p: Progress| show(&bar, &p))?;
    bar.finish_and_clear();
    finish(args, &problem, &report)
}

/// `certify` on an LMI certificate (parsed and validated): the rigorous check of Ω′ ≺ 0 or
/// Ω ≺ 0, its memory refused from N before the matrix is built.
pub fn certify_lmi(certificate: &Certificate, json: bool) -> Result<(), CliError> {
    let start = std::time::Instant::now();
    let check = pfc_analysis::lmi::theorem2::certify(certificate, true)?;
    let report = CertifyReport { certificate: certificate.clone(), check, time_s: start.elapsed().as_secs_f64() };
    let c = &report.certificate;
    let formation = Formation::from_points(c.points.iter().map(|p| pfc_models::Vec2::new(p[0], p[1])).collect())
        .map_err(pfc_analysis::AnalysisError::from)?;
    let holds = HoldsFor::of(&formation, c.h, c.theorem);
    let lmi = match c.theorem {
        Theorem::Corrected => "Ω′ ≺ 0 (Theorem 2′)",
        Theorem::Paper => "Ω ≺ 0 (the paper's Theorem 2, refuted: certifies nothing)",
    };
    let proven = report.check.rigorous;
    if json {
        emit_json(&CertifyOutput { report: &report, holds_for: proven.then_some(holds) })?;
    } else {
        let verdict = if report.check.rigorous { "PROVEN" } else { "NOT proven" };
        emit(&format!(
            "{verdict}: N = {}, K = {:.4e}, β = {}, δ = {} s on [{}, {}] s, H = {:.4e}, theorem {}\n  {lmi} {verdict} (margin {}, needed {})\n{}",
            c.n,
            c.k,
            num(c.beta),
            num(c.delta),
            num(c.tau_lo),
            num(c.tau_hi),
            c.h,
            c.theorem,
            margin_text(report.check.margin),
            margin_text(report.check.needed),
            if proven { holds.text() } else { String::new() }
        ))?;
    }
    if report.check.rigorous {
        Ok(())
    } else {
        Err(CliError::NotProven(format!("the certificate does not prove {lmi}")))
    }
}

pub fn max_rate_cmd(args: &RateArgs) -> Result<(), CliError> {
    let bar = progress_bar(args.json);
    let mut show_rate = |p: Progress| {
        let verdict = if p.feasible { "certified" } else { "not proven" };
        bar.set_message(format!("solve {}: β = {:.4e} 1/s, {verdict}", p.solves, p.delta));
        bar.tick();
    };
    check_certificate_out(args.certificate_out.as_ref())?;
    let formation = args.formation.formation(&|n| args.lmi.fits(n))?;
    let report = max_rate(
        &formation,
        args.gain,
        args.h,
        args.lmi.lmi_theorem()?,
        args.tau_lo,
        args.tau_hi,
        &args.lmi.options(),
        args.rate_tolerance.unwrap_or(1e-3),
        &mut show_rate,
    )?;
    bar.finish_and_clear();
    let written = write_certificate(args.certificate_out.as_ref(), report.certificate.as_ref())?;
    let refuted = Unreachable::rate(
        DelayBounds::new(args.tau_lo, args.tau_hi)
            .map_err(|e| e.to_string())
            .and_then(|b| rate_upper_end(&formation, args.gain, b, SearchBudget::DEFAULT).map_err(|e| e.to_string())),
    );
    let out = LmiOutput { report: &report, refuted, holds_for: HoldsFor::of(&formation, report.h, report.theorem) };
    if args.json {
        emit_json_noting(&out, &written)?;
    } else {
        let text = human_rate(&report, args.certificate_out.as_ref())
            + &out.holds_for.text()
            + &unreachable_text(&out.refuted);
        emit_noting(&text, &written)?;
    }
    match report.certificate {
        Some(_) => Ok(()),
        None => Err(CliError::NothingCertified("no decay rate certified, not even beta = 0 (no certificate)".into())),
    }
}

fn human_rate(report: &RateReport, certificate_out: Option<&PathBuf>) -> String {
    let mut o = String::new();
    writeln!(
        o,
        "N = {}, K = {:.4e} 1/s, delays in [{}, {}] s, H = {:.4e} m², theorem {}",
        report.n,
        report.k,
        num(report.tau_lo),
        num(report.tau_hi),
        report.h,
        report.theorem
    )
    .ok();
    match report.beta_max {
        Some(b) => writeln!(o, "  β_max      {b:.4e} 1/s  ({})", theorem_text(report.theorem)),
        None => {
            writeln!(o, "  β_max      none: not even β = 0 is certified for this gain and interval (no certificate)")
        }
    }
    .ok();
    let up = &report.beta_upper;
    let at = match &up.evidence {
        RateEvidence::AtLeastNk => "β ≥ NK: proven infeasible analytically (Ω's leading block 2µ(β − NK)I ⪰ 0)".into(),
        RateEvidence::Solved(e) => evidence_text(e),
    };
    match report.beta_max {
        Some(b) => writeln!(o, "  bracket    [{}, {}) 1/s; at {} 1/s {at}", num(b), num(up.beta), num(up.beta)),
        None => writeln!(o, "  at β = {}   {at}", num(up.beta)),
    }
    .ok();
    if let Some(c) = &report.check {
        writeln!(o, "  check      rigorous = {}, margin = {}", c.rigorous, margin_text(c.margin)).ok();
    }
    writeln!(o, "  LMI solves {}, time {:.2} s", report.lmi_solves, report.time_s).ok();
    if let Some(path) = certificate_out {
        match report.certificate {
            Some(_) => writeln!(o, "  wrote      {}", path.display()),
            None => writeln!(o, "  not written {} (nothing to certify)", path.display()),
        }
        .ok();
    }
    o
}
