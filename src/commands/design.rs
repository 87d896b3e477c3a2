//! `max-delay`, `synthesize`, `max-rate` and `certify`: the LMI of Theorem 2′ (default) or of the
//! paper's Theorem 2 from the command line.

use crate::error::{emit, emit_json, emit_json_noting, emit_noting, CliError};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use pfc_analysis::linear::obstruction::{Obstruction, SearchBudget};
use pfc_analysis::linear::upper::{delay_upper_end, rate_upper_end, DeltaSearch, DeltaUpper};
use pfc_analysis::region::{self, Region};
use pfc_analysis::theorems::DecayTheorem;
use pfc_analysis::{
    lmi_settings, max_delay, max_rate, synthesize, Algorithm, Certificate, CertifyReport, DelayFrame, DesignProblem,
    DesignReport, Formulation, Progress, RateEvidence, RateReport, SearchOptions, Theorem, TheoremChoice,
    UpperEvidence,
};
use pfc_models::{DelayBounds, Formation};
use std::fmt::Write;
use std::path::PathBuf;

/// Which formation: a circle, the built-in 12-agent shape, or a scenario file's formation.
#[derive(Args, Debug, Clone)]
pub struct FormationArgs {
    /// Number of agents of a circle formation (with --radius).
    #[arg(long, conflicts_with_all = ["shape", "scenario"])]
    pub n: Option<usize>,
    /// Radius of the circle formation [m] (default 6; only with --n).
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["shape", "scenario"])]
    pub radius: Option<f64>,
    /// A built-in shape: `twelve` (Example 2).
    #[arg(long, conflicts_with = "scenario")]
    pub shape: Option<String>,
    /// Take the formation of a scenario file.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

impl FormationArgs {
    /// The formation, refused from its N alone (before anything of size N is built) when
    /// `fits` refuses N: what the command builds for N agents must fit the memory limit.
    pub fn formation(&self, fits: &dyn Fn(usize) -> Result<(), CliError>) -> Result<Formation, CliError> {
        if let Some(path) = &self.scenario {
            let formation = pfc_models::scenario::load(path)?.system.formation;
            fits(formation.n())?;
            return Ok(formation);
        }
        match (self.n, self.shape.as_deref()) {
            (Some(n), None) => {
                if n < 2 {
                    return Err(pfc_models::ModelError::TooFewAgents(n).into());
                }
                fits(n)?;
                Ok(Formation::circle(n, self.radius.unwrap_or(6.0))?)
            }
            (None, Some("twelve")) => {
                fits(12)?;
                Ok(Formation::twelve())
            }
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
    /// Decay rate β [1/s] to certify.
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    pub beta: f64,
    /// H of Assumption 1 (1′ for Theorem 2′) [m²]; default H₀ = Σ_j Σ_i ‖c_ji‖² for the paper's
    /// theorem, H₀/4 for Theorem 2′ (its certificates then hold for every start with
    /// J(0) < H₀(1 − 2H/H₀)², which is empty for H ≥ H₀/2: a smaller H trades δ for region).
    #[arg(long, allow_hyphen_values = true)]
    pub h: Option<f64>,
    #[command(flatten)]
    pub lmi: LmiArgs,
    /// Theorem 2′ needs where the delays lie: the mean delay T [s]; δ is searched on [T − δ/2, T + δ/2] (δ ≤ 2T).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "tau_lo")]
    pub tau_mean: Option<f64>,
    /// ... or the lower delay bound A [s]; δ is searched on [A, A + δ].
    #[arg(long, allow_hyphen_values = true)]
    pub tau_lo: Option<f64>,
    /// `printed`: Algorithms 1–2 exactly as in the paper; `fast` (the default): bisection/bracketing with far
    /// fewer solves. LMI theorems only.
    #[arg(long, value_parser = parse::<Algorithm>)]
    pub algorithm: Option<Algorithm>,
    /// Write the certificate of the result to this JSON file (for `certify`).
    #[arg(long)]
    pub certificate_out: Option<PathBuf>,
    /// Print one JSON object instead of a summary (no progress bar).
    #[arg(long)]
    pub json: bool,
}

/// The theorem and the solver's form of its LMI (shared by every design command).
#[derive(Args, Debug, Clone)]
pub struct LmiArgs {
    /// `corrected`: Theorem 2′ (docs/theorem2-corrected.md), sound, with a region of starts; `local`: Theorem N
    /// (docs/theorem-local.md), sound for the real loop from starts at rest with J(0) ≤ J* (a small region, a large
    /// δ; max-delay, synthesize, max-rate; N ≤ 12); `linearised`: Theorem L (docs/theorem-l.md), proven for the
    /// linearised loop about the formation only (same commands and limit); `paper`: the paper's Theorem 2, which this toolkit's report refutes (for
    /// comparison only).
    #[arg(long, default_value = "corrected", value_parser = parse_theorem)]
    pub theorem: TheoremRef,
    /// The LMI form given to the solver: full (the literal Ω or Ω′ as one cone; practical at N = 4), unsplit,
    /// global-split, decomposed (the default). LMI theorems only.
    #[arg(long, value_parser = parse::<Formulation>)]
    pub formulation: Option<Formulation>,
}

/// `--theorem`: one of [`pfc_analysis::theorems::ALL`], resolved once.
pub type TheoremRef = &'static dyn DecayTheorem;

pub(crate) fn parse_theorem(s: &str) -> Result<TheoremRef, String> {
    pfc_analysis::theorems::by_name(s).map_err(|e| e.to_string())
}

/// Parses a value through its `FromStr` (whose error names the values that exist).
fn parse<T: std::str::FromStr<Err = pfc_analysis::AnalysisError>>(s: &str) -> Result<T, String> {
    s.parse::<T>().map_err(|e| e.to_string())
}

impl DesignArgs {
    fn frame(&self) -> Option<DelayFrame> {
        self.tau_mean.map(DelayFrame::TauMean).or(self.tau_lo.map(DelayFrame::TauLo))
    }

    /// `--theorem` with its frame: Theorem 2′ needs `--tau-mean` or `--tau-lo`.
    fn choice(&self) -> Result<TheoremChoice, CliError> {
        match (self.lmi.lmi_theorem()?, self.frame()) {
            (Theorem::Paper, frame) => Ok(TheoremChoice::Paper(frame)),
            (Theorem::Corrected, Some(frame)) => Ok(TheoremChoice::Corrected(frame)),
            (Theorem::Corrected, None) => Err(CliError::Usage(
                "Theorem 2′ depends on where the delays lie, not only on δ: give --tau-mean T (the interval \
                 [T − δ/2, T + δ/2]) or --tau-lo A (the interval [A, A + δ]); --theorem paper is the paper's \
                 Theorem 2, for comparison only"
                    .into(),
            )),
        }
    }

    fn problem(&self) -> Result<DesignProblem, CliError> {
        Ok(DesignProblem::new(self.formation.formation(&|n| self.lmi.fits(n))?, self.beta, self.h, self.choice()?)?)
    }

    fn options(&self) -> SearchOptions {
        SearchOptions { algorithm: self.algorithm.unwrap_or(Algorithm::Fast), ..self.lmi.options() }
    }
}

impl LmiArgs {
    /// Refuses, from N alone, an LMI of N agents in this formulation above the memory limit.
    pub fn fits(&self, n: usize) -> Result<(), CliError> {
        self.theorem.fits(n)?;
        match self.theorem.lmi() {
            Some(t) => Ok(pfc_analysis::theorem2::check_lmi_memory(n, self.formulation(), t)?),
            None => Ok(()),
        }
    }

    /// The LMI theorem; `--theorem linearised` has none (its commands dispatch before asking).
    fn lmi_theorem(&self) -> Result<Theorem, CliError> {
        self.theorem.lmi().ok_or_else(|| {
            CliError::Usage(format!(
                "--theorem {} is taken by max-delay, synthesize and max-rate only",
                self.theorem.name()
            ))
        })
    }

    /// `--formulation`, default decomposed.
    fn formulation(&self) -> Formulation {
        self.formulation.unwrap_or(Formulation::Decomposed)
    }

    fn options(&self) -> SearchOptions {
        SearchOptions { formulation: self.formulation(), settings: lmi_settings(), ..SearchOptions::default() }
    }
}

/// What a certificate of `theorem` says, for the human summaries.
fn theorem_text(theorem: Theorem) -> &'static str {
    match theorem {
        Theorem::Corrected => "Theorem 2′: Ω′ ≺ 0 proven rigorously",
        Theorem::Paper => {
            "the paper's Theorem 2, refuted by this toolkit's REPORT.md: Ω ≺ 0 proven, which certifies nothing"
        }
    }
}

/// A spinner on stderr showing solves, K and δ (hidden with --json).
pub(crate) fn progress_bar(json: bool) -> ProgressBar {
    let bar = if json { ProgressBar::hidden() } else { ProgressBar::new_spinner() };
    bar.set_style(ProgressStyle::with_template("{spinner} {msg}").expect("valid template"));
    bar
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

/// Writes a certificate's text to `path` (replacing only a certificate of either kind) and
/// says so.
pub(super) fn write_certificate_text(path: &std::path::Path, text: &str) -> Result<String, CliError> {
    crate::output::write_file(path, text.as_bytes(), "certificate", &super::certificates::is_any)
        .map_err(|source| CliError::Write { path: path.display().to_string(), source })?;
    Ok(format!("the certificate {} was written", path.display()))
}

/// Refuses, before the search, a `--certificate-out` that names a file that is not a
/// certificate (it would not be overwritten after the search either).
pub(super) fn check_certificate_out(path: Option<&PathBuf>) -> Result<(), CliError> {
    let Some(path) = path else { return Ok(()) };
    crate::output::check_file(path, "certificate", &super::certificates::is_any)
        .map_err(|source| CliError::Write { path: path.display().to_string(), source })
}

/// The proven-unreachable end of δ (docs/limits.md) at the report's gain and placement, when
/// it has both; `None` otherwise (no gain, no placement, or the search refused its inputs).
fn delay_refuted(problem: &DesignProblem, report: &DesignReport) -> Option<DeltaUpper> {
    let (k, frame) = (report.k?, problem.choice.frame()?);
    delay_upper_end(&problem.formation, k, problem.beta, frame, DeltaSearch::DEFAULT).ok()
}

/// The refuted end in words, under the bracket.
pub(super) fn delay_refuted_text(refuted: Option<&DeltaUpper>) -> String {
    match refuted {
        Some(DeltaUpper::Refuted { delta, rigid_slower_than_beta, obstruction, .. }) => format!(
            "  unreachable from δ = {} s, proven (docs/limits.md): {}{}\n",
            num(*delta),
            super::limits::obstruction_text(obstruction),
            if *rigid_slower_than_beta {
                "; the rigid rotation decays slower than β, so no δ > 0 reaches it"
            } else {
                ""
            }
        ),
        Some(DeltaUpper::NotFound { searched_up_to }) => {
            format!("  unreachable none proven up to δ = {} s\n", num(*searched_up_to))
        }
        None => String::new(),
    }
}

/// `report` as JSON with `refuted` (the proven-unreachable end, or null) beside its fields.
fn with_refuted(report: &impl serde::Serialize, refuted: serde_json::Value) -> serde_json::Value {
    let mut v = serde_json::to_value(report).expect("reports serialise");
    if let Some(map) = v.as_object_mut() {
        map.insert("refuted".into(), refuted);
    }
    v
}

/// What a certificate of `theorem` rests on: for Theorem 2′ its region of starts (Corollary 2′)
/// and conditions; the paper's theorem is refuted and rests on nothing.
fn holds_for(formation: &Formation, h: f64, theorem: Theorem) -> serde_json::Value {
    match theorem {
        Theorem::Corrected => serde_json::json!({
            "region": Region::of(formation, h),
            "region_text": Region::of(formation, h).text(),
            "conditions": region::CONDITIONS,
        }),
        Theorem::Paper => serde_json::json!({
            "region": null,
            "region_text": "none: the paper's Theorem 2 is refuted (REPORT.md); this is for comparison only",
            "conditions": null,
        }),
    }
}

fn holds_for_text(v: &serde_json::Value) -> String {
    let mut o = format!("  holds for  {}\n", v["region_text"].as_str().unwrap_or(""));
    if let Some(c) = v["conditions"].as_str() {
        o += &format!("  given      {c}\n");
    }
    o
}

fn finish(args: &DesignArgs, problem: &DesignProblem, report: &DesignReport) -> Result<(), CliError> {
    let written = write_certificate(args.certificate_out.as_ref(), report.certificate())?;
    let refuted = delay_refuted(problem, report);
    let holds = holds_for(&problem.formation, problem.h, problem.theorem());
    if args.json {
        let mut v = with_refuted(report, serde_json::to_value(&refuted).expect("serialises"));
        v["holds_for"] = holds;
        emit_json_noting(&v, &written)?;
    } else {
        let text = human_design(report, args.certificate_out.as_ref())
            + &holds_for_text(&holds)
            + &delay_refuted_text(refuted.as_ref());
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

/// A number as a reader writes it: plain for 0.01 ≤ |x| < 10⁴, scientific otherwise
/// (`1e-12`, not `0.000000000001`; `1.35385e8`, not `135385469.1341`).
pub(crate) fn num(x: f64) -> String {
    crate::render::figures::tick_label(x)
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
    if args.lmi.theorem.lmi().is_none() {
        return super::linearised::max_delay_cmd(args, gain, args.lmi.theorem);
    }
    check_certificate_out(args.certificate_out.as_ref())?;
    let bar = progress_bar(args.json);
    let problem = args.problem()?;
    let report = max_delay(&problem, gain, &args.options(), &mut |p: Progress| show(&bar, &p))?;
    bar.finish_and_clear();
    finish(args, &problem, &report)
}

pub fn synthesize_cmd(args: &DesignArgs) -> Result<(), CliError> {
    if args.lmi.theorem.lmi().is_none() {
        return super::linearised::synthesize_cmd(args, args.lmi.theorem);
    }
    check_certificate_out(args.certificate_out.as_ref())?;
    let bar = progress_bar(args.json);
    let problem = args.problem()?;
    let report = synthesize(&problem, &args.options(), &mut |p: Progress| show(&bar, &p))?;
    bar.finish_and_clear();
    finish(args, &problem, &report)
}

/// `certify`: reads the file (capped at the largest certificate of any kind that can be
/// checked), parses it by the format its `theorem` tag names, and runs that kind's checker.
pub fn certify_cmd(path: &std::path::Path, json: bool) -> Result<(), CliError> {
    let (cap, largest) = super::certificates::largest_file()?;
    let text = pfc_models::scenario::read_capped(path, cap, "certificate").map_err(|e| match e {
        pfc_models::ModelError::Limit(m) => pfc_models::ModelError::Limit(format!(
            "{m}, what the largest certificate that can be checked takes: {largest}"
        )),
        other => other,
    })?;
    super::certificates::certify(&super::certificates::parse(&text)?, json)
}

/// `certify` on an LMI certificate (parsed and validated): the rigorous check of Ω′ ≺ 0 or
/// Ω ≺ 0, its memory refused from N before the matrix is built.
pub(super) fn certify_lmi(certificate: &Certificate, json: bool) -> Result<(), CliError> {
    let start = std::time::Instant::now();
    let check = pfc_analysis::theorem2::certify(certificate, true)?;
    let report = CertifyReport { certificate: certificate.clone(), check, time_s: start.elapsed().as_secs_f64() };
    let c = &report.certificate;
    let formation = Formation::from_points(c.points.iter().map(|p| pfc_models::Vec2::new(p[0], p[1])).collect())
        .map_err(pfc_analysis::AnalysisError::from)?;
    let holds = holds_for(&formation, c.h, c.theorem);
    let lmi = match c.theorem {
        Theorem::Corrected => "Ω′ ≺ 0 (Theorem 2′)",
        Theorem::Paper => "Ω ≺ 0 (the paper's Theorem 2, refuted: certifies nothing)",
    };
    if json {
        let mut v = serde_json::to_value(&report).expect("reports serialise");
        v["holds_for"] = if report.check.rigorous { holds } else { serde_json::Value::Null };
        emit_json(&v)?;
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
            if report.check.rigorous { holds_for_text(&holds) } else { String::new() }
        ))?;
    }
    if report.check.rigorous {
        Ok(())
    } else {
        Err(CliError::NotProven(format!("the certificate does not prove {lmi}")))
    }
}

/// The arguments of `max-rate`.
#[derive(Args, Debug, Clone)]
pub struct RateArgs {
    /// The control gain K [1/s].
    #[arg(long, allow_hyphen_values = true)]
    pub gain: f64,
    #[command(flatten)]
    pub formation: FormationArgs,
    /// Lower delay bound τ_lo [s].
    #[arg(long, allow_hyphen_values = true)]
    pub tau_lo: f64,
    /// Upper delay bound τ_hi [s].
    #[arg(long, allow_hyphen_values = true)]
    pub tau_hi: f64,
    /// H of Assumption 1′ [m²]; default H₀/4 for Theorem 2′ (H₀ = Σ_j Σ_i ‖c_ji‖², the paper's
    /// theorem's default); the certificate's region of starts is J(0) < H₀(1 − 2H/H₀)².
    #[arg(long, allow_hyphen_values = true)]
    pub h: Option<f64>,
    #[command(flatten)]
    pub lmi: LmiArgs,
    /// Stop when the bracket of β is narrower than this fraction of NK (default 1e-3; LMI theorems only).
    #[arg(long, allow_hyphen_values = true)]
    pub rate_tolerance: Option<f64>,
    /// Write the certificate at β_max to this JSON file (for `certify`).
    #[arg(long)]
    pub certificate_out: Option<PathBuf>,
    /// Print one JSON object instead of a summary (no progress bar).
    #[arg(long)]
    pub json: bool,
}

pub fn max_rate_cmd(args: &RateArgs) -> Result<(), CliError> {
    if args.lmi.theorem.lmi().is_none() {
        return super::linearised::max_rate_cmd(args, args.lmi.theorem);
    }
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
    let refuted = DelayBounds::new(args.tau_lo, args.tau_hi)
        .ok()
        .and_then(|b| rate_upper_end(&formation, args.gain, b, SearchBudget::DEFAULT).ok().flatten());
    let holds = holds_for(&formation, report.h, report.theorem);
    if args.json {
        let refuted_json = refuted.as_ref().map(|o| serde_json::json!({ "beta": o.refutes_above(), "obstruction": o }));
        let mut v = with_refuted(&report, refuted_json.unwrap_or(serde_json::Value::Null));
        v["holds_for"] = holds;
        emit_json_noting(&v, &written)?;
    } else {
        let text = human_rate(&report, args.certificate_out.as_ref())
            + &holds_for_text(&holds)
            + &rate_refuted_text(refuted.as_ref());
        emit_noting(&text, &written)?;
    }
    match report.certificate {
        Some(_) => Ok(()),
        None => Err(CliError::NothingCertified("no decay rate certified, not even beta = 0 (no certificate)".into())),
    }
}

/// The proven-unreachable end of β in words.
pub(super) fn rate_refuted_text(refuted: Option<&Obstruction>) -> String {
    match refuted {
        Some(o) => format!(
            "  unreachable every β above {} 1/s, proven (docs/limits.md): {}\n",
            num(o.refutes_above()),
            super::limits::obstruction_text(o)
        ),
        None => "  unreachable none proven\n".into(),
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
