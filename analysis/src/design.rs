//! The entry points the command line calls: the largest delay interval for a gain
//! (`max-delay`), the gain that maximises it (`synthesize`), and the rigorous check of a
//! certificate file (`certify`). Each returns a serialisable report.

use crate::error::{check_decay_rate, check_gain, check_h, check_h_attainable, check_tau_lo, AnalysisError, Result};
use crate::lmi::certificate::Certificate;
use crate::lmi::decision::{Decision, UpperEnd, UpperEvidence};
use crate::lmi::decomposition::Formulation;
use crate::lmi::theorem::Theorem;
use crate::lmi::theorem2::{certify, decide, LmiData};
use crate::rigorous::check::Check;
use crate::sdp::SdpSettings;
use crate::search::{
    algorithm1_printed, algorithm2_fast, algorithm2_printed, max_delay_fast, Algorithm, DelayGuess, DelaySearch,
    FastParameters, GainSearch, PrintedParameters, Progress, Session, Stop,
};
use pfc_models::error::num;
use pfc_models::Formation;
use serde::Serialize;
use std::time::Instant;

pub use crate::placement::DelayFrame;

/// The frame with a valid τ̄ (finite, > 0) or τ_lo (finite, ≥ 0).
fn validate_frame(frame: DelayFrame) -> Result<DelayFrame> {
    let ok = match frame {
        DelayFrame::TauMean(v) => v.is_finite() && v > 0.0,
        DelayFrame::TauLo(v) => v.is_finite() && v >= 0.0,
    };
    match (ok, frame) {
        (true, _) => Ok(frame),
        (false, DelayFrame::TauMean(v)) => Err(AnalysisError::DelayBounds(format!(
            "the mean delay τ̄ of the delay frame must be a finite number > 0 (in s), got {}",
            num(v)
        ))),
        (false, DelayFrame::TauLo(v)) => Err(AnalysisError::DelayBounds(format!(
            "the lower delay bound τ_lo of the delay frame must be a finite number ≥ 0 (in s), got {}",
            num(v)
        ))),
    }
}

/// Which theorem a design uses, with where its delay interval sits: Theorem 2′ depends on both
/// bounds and so always has a frame; the paper's Theorem 2 depends on δ alone, and a frame only
/// places the interval its certificates name (`[0, δ]` without one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TheoremChoice {
    /// The paper's Theorem 2 (Ω of (27)), which this toolkit's report refutes: for comparison only.
    Paper(Option<DelayFrame>),
    /// Theorem 2′ (docs/theorem2-corrected.md, Ω′ of (T′7)) on delays placed by the frame.
    Corrected(DelayFrame),
}

impl TheoremChoice {
    /// `theorem` with its interval placed by `frame` (the paper's theorem depends on δ alone;
    /// the frame only places the interval its certificates name).
    pub fn placed(theorem: Theorem, frame: DelayFrame) -> Self {
        match theorem {
            Theorem::Paper => TheoremChoice::Paper(Some(frame)),
            Theorem::Corrected => TheoremChoice::Corrected(frame),
        }
    }

    /// The theorem.
    pub fn theorem(self) -> Theorem {
        match self {
            TheoremChoice::Paper(_) => Theorem::Paper,
            TheoremChoice::Corrected(_) => Theorem::Corrected,
        }
    }

    /// Where the delay interval sits, if given.
    pub fn frame(self) -> Option<DelayFrame> {
        match self {
            TheoremChoice::Paper(frame) => frame,
            TheoremChoice::Corrected(frame) => Some(frame),
        }
    }

    /// The choice with its frame validated.
    fn validate(self) -> Result<Self> {
        Ok(match self {
            TheoremChoice::Paper(frame) => TheoremChoice::Paper(frame.map(validate_frame).transpose()?),
            TheoremChoice::Corrected(frame) => TheoremChoice::Corrected(validate_frame(frame)?),
        })
    }
}

/// As JSON: `"theorem": "paper" | "corrected"` and `"frame": null | {"tau_mean": T} | {"tau_lo": A}`.
impl Serialize for TheoremChoice {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(2))?;
        map.serialize_entry("theorem", &self.theorem())?;
        map.serialize_entry("frame", &self.frame())?;
        map.end()
    }
}

/// What stays fixed during a design: the formation, the decay rate β (1/s), H (m²), and the
/// theorem with where its delay interval sits.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignProblem {
    /// The target formation.
    pub formation: Formation,
    /// The decay rate β (1/s).
    pub beta: f64,
    /// H of Assumption 1 (m²).
    pub h: f64,
    /// The theorem whose LMI is solved, and its delay frame.
    pub choice: TheoremChoice,
}

impl DesignProblem {
    /// The paper's Theorem 2 (δ only), which this toolkit's report refutes: for comparison
    /// with the paper, never to certify a design ([`DesignProblem::corrected`] is the sound
    /// one). β ≥ 0; H defaults to Assumption 1's sum at the target shape, Σ_j Σ_i ‖c_ji‖².
    ///
    /// # Errors
    /// β negative or not finite; H not finite and > 0, or not attainable by the formation.
    pub fn paper(formation: Formation, beta: f64, h: Option<f64>) -> Result<Self> {
        Self::new(formation, beta, h, TheoremChoice::Paper(None))
    }

    /// Theorem 2′ (docs/theorem2-corrected.md), sound, on delays placed by `frame`; otherwise as
    /// [`DesignProblem::paper`], except that H defaults to `H₀/4`
    /// ([`crate::lmi::region::default_h`]), which gives every certificate the region of starts
    /// `J(0) < H₀/4` ([`crate::lmi::region::Region`]).
    ///
    /// # Errors
    /// As [`DesignProblem::paper`], and a frame with a negative or non-finite τ̄ or τ_lo.
    pub fn corrected(formation: Formation, beta: f64, h: Option<f64>, frame: DelayFrame) -> Result<Self> {
        Self::new(formation, beta, h, TheoremChoice::Corrected(frame))
    }

    /// The problem for `choice`.
    ///
    /// # Errors
    /// As [`DesignProblem::corrected`].
    pub fn new(formation: Formation, beta: f64, h: Option<f64>, choice: TheoremChoice) -> Result<Self> {
        check_decay_rate(beta)?;
        let h = check_h(h.unwrap_or_else(|| crate::lmi::region::default_h(&formation, choice.theorem())))?;
        check_h_attainable(&formation, h)?;
        Ok(Self { formation, beta, h, choice: choice.validate()? })
    }

    /// The theorem whose LMI is solved.
    pub fn theorem(&self) -> Theorem {
        self.choice.theorem()
    }

    /// The fast search's parameters with the frame's largest δ (2τ̄) as its cap.
    fn capped(&self, fast: &FastParameters) -> FastParameters {
        let cap = match self.choice.frame() {
            Some(DelayFrame::TauMean(mean)) => Some(2.0 * mean),
            _ => None,
        };
        FastParameters { delta_cap: cap.or(fast.delta_cap), ..*fast }
    }

    /// One solve of the theorem's LMI at (K, δ) in `formulation`, its outcome checked
    /// rigorously; not proven (outside the frame) when δ does not fit the frame (δ > 2τ̄).
    pub fn decide(&self, k: f64, delta: f64, formulation: Formulation, settings: &SdpSettings) -> Result<Decision> {
        match self.at(k, delta)? {
            Some(data) => decide(&data, formulation, settings),
            None => Ok(Decision::outside_frame()),
        }
    }

    /// The theorem's data at (K, δ); `None` when δ does not fit the frame (δ > 2τ̄).
    pub fn at(&self, k: f64, delta: f64) -> Result<Option<LmiData>> {
        let Some(tau_lo) = self.choice.frame().map_or(Some(0.0), |f| f.tau_lo(delta)) else {
            return Ok(None);
        };
        Ok(Some(
            LmiData::new(self.formation.clone(), k, self.beta, delta, self.h)?.with_theorem(self.theorem(), tau_lo)?,
        ))
    }
}

/// How to search: algorithm, formulation, their parameters, the solver's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchOptions {
    /// The printed Algorithms 1–2 or the fast search.
    pub algorithm: Algorithm,
    /// The form of the LMI given to the solver.
    pub formulation: Formulation,
    /// The parameters of the printed algorithms.
    pub printed: PrintedParameters,
    /// The parameters of the fast search.
    pub fast: FastParameters,
    /// The solver's settings.
    pub settings: SdpSettings,
}

impl Default for SearchOptions {
    /// The fast search on the decomposed system, the paper's parameters for the printed
    /// algorithms, and [`lmi_settings`] for the solver.
    fn default() -> Self {
        Self {
            algorithm: Algorithm::Fast,
            formulation: Formulation::Decomposed,
            printed: PrintedParameters::default(),
            fast: FastParameters::default(),
            settings: lmi_settings(),
        }
    }
}

/// Clarabel's defaults with tolerances 1e-6 instead of 1e-8: four to six iterations fewer (of ~30).
/// Safe, because no decision rests on the solver's accuracy: every certificate is checked
/// rigorously against the printed Ω.
pub fn lmi_settings() -> SdpSettings {
    SdpSettings {
        tol_gap_abs: 1e-6,
        tol_gap_rel: 1e-6,
        tol_feas: 1e-6,
        tol_infeas_abs: 1e-6,
        tol_infeas_rel: 1e-6,
        ..SdpSettings::default()
    }
}

/// The certified end of a δ bracket: the largest δ with a rigorously checked certificate, the
/// certificate and its final check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CertifiedDelay {
    /// δ_max (s): the largest δ the search proved feasible.
    pub delta_max: f64,
    /// The certificate at δ_max.
    pub certificate: Certificate,
    /// Its final rigorous check, with the margin.
    pub check: Check,
}

/// The result of `max-delay` or `synthesize`, in SI units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    /// N, the number of agents.
    #[serde(rename = "N")]
    pub n: usize,
    /// The gain K (1/s): given (max-delay), or found (synthesize: `None`, null in JSON, when no
    /// gain was certified).
    #[serde(rename = "K")]
    pub k: Option<f64>,
    /// The decay rate β (1/s).
    pub beta: f64,
    /// H of Assumption 1 (m²).
    #[serde(rename = "H")]
    pub h: f64,
    /// The theorem used and where its interval sits (JSON `theorem`, `frame`).
    #[serde(flatten)]
    pub choice: TheoremChoice,
    /// The bracket's lower end: δ_max with its certificate and check; `None` when no δ tried
    /// was certified.
    pub certified: Option<CertifiedDelay>,
    /// The bracket's upper end `[δ_max, δ)`: the first δ tried above δ_max that was not proven
    /// feasible, with what is known there (proven infeasible by a rigorously checked dual bound
    /// with its radius R, or not proven, and why); `None` when the search tried none.
    pub upper_end: Option<UpperEnd>,
    /// The number of LMI solves.
    pub lmi_solves: usize,
    /// Iterations of the outer loop (Algorithm 2 or the K search; Algorithm 1 for max-delay).
    pub iterations: usize,
    /// The formulation solved.
    pub formulation: Formulation,
    /// The search used.
    pub algorithm: Algorithm,
    /// Why the search stopped.
    pub stop: Stop,
    /// Wall-clock time (s).
    pub time_s: f64,
    /// `(K, δ_max)` of every gain evaluated (synthesize only; δ_max 0 where none was certified).
    pub curve: Vec<(f64, f64)>,
}

impl DesignReport {
    /// δ_max (s), if any δ was certified.
    pub fn delta_max(&self) -> Option<f64> {
        self.certified.as_ref().map(|c| c.delta_max)
    }

    /// The certificate at δ_max, if any δ was certified.
    pub fn certificate(&self) -> Option<&Certificate> {
        self.certified.as_ref().map(|c| &c.certificate)
    }
}

/// Runs a search with an oracle that solves `options.formulation` at (K, δ).
pub(crate) fn with_session<T>(
    problem: &DesignProblem,
    options: &SearchOptions,
    progress: &mut dyn FnMut(Progress),
    search: impl FnOnce(&mut Session) -> Result<T>,
) -> Result<T> {
    let mut oracle = |k: f64, delta: f64| problem.decide(k, delta, options.formulation, &options.settings);
    let mut session = Session::new(&mut oracle, progress);
    search(&mut session)
}

/// The largest δ for which Theorem 2 certifies the gain K (Algorithm 1 or the fast search).
///
/// `δ_max` in the report has a rigorously checked certificate (0 if none was proven); the
/// bracket's upper end says what is known just above it. Errors: K not finite and > 0
/// ([`AnalysisError::Gain`]), invalid search parameters, a solver failure, or an LMI above the
/// memory limit.
///
/// ```
/// use pfc_analysis::{max_delay, DelayFrame, DesignProblem, SearchOptions, Theorem};
/// use pfc_models::Formation;
///
/// // Theorem 2′ (sound) on delays [0, δ]
/// let problem = DesignProblem::corrected(Formation::circle(4, 6.0)?, 0.01, None, DelayFrame::TauLo(0.0))?;
/// assert_eq!(problem.theorem(), Theorem::Corrected);
/// let report = max_delay(&problem, 5e-3, &SearchOptions::default(), &mut |_| {})?;
/// let certified = report.certified.expect("K = 5e-3 has a certified δ on [0, δ]");
/// assert!(certified.delta_max > 0.0 && certified.check.rigorous);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn max_delay(
    problem: &DesignProblem,
    k: f64,
    options: &SearchOptions,
    progress: &mut dyn FnMut(Progress),
) -> Result<DesignReport> {
    check_gain(k)?;
    let start = Instant::now();
    let guess = DelayGuess { delta: 1.0 / (problem.formation.n() as f64 * k), model: None };
    let fast = problem.capped(&options.fast);
    let search = with_session(problem, options, progress, |s| match options.algorithm {
        Algorithm::Printed => algorithm1_printed(s, k, &options.printed),
        Algorithm::Fast => max_delay_fast(s, k, guess, &fast),
    })?;
    let given = Some(search.k);
    report(problem, options, given, search.solves, search.iterations, search.stop, search, Vec::new(), start)
}

/// The gain K maximising the certified δ (Algorithm 2 or the fast K search). Needs β > 0 for
/// the fast search (see [`algorithm2_fast`]).
pub fn synthesize(
    problem: &DesignProblem,
    options: &SearchOptions,
    progress: &mut dyn FnMut(Progress),
) -> Result<DesignReport> {
    let start = Instant::now();
    let n = problem.formation.n();
    let fast = problem.capped(&options.fast);
    let gain: GainSearch = with_session(problem, options, progress, |s| match options.algorithm {
        Algorithm::Printed => algorithm2_printed(s, n, problem.beta, &options.printed),
        Algorithm::Fast => algorithm2_fast(s, n, problem.beta, &fast),
    })?;
    let found = gain.delta.certificate.as_ref().map(|_| gain.delta.k);
    report(problem, options, found, gain.solves, gain.iterations, gain.stop, gain.delta, gain.curve, start)
}

#[allow(clippy::too_many_arguments)]
fn report(
    problem: &DesignProblem,
    options: &SearchOptions,
    k: Option<f64>,
    lmi_solves: usize,
    iterations: usize,
    stop: Stop,
    search: DelaySearch,
    curve: Vec<(f64, f64)>,
    start: Instant,
) -> Result<DesignReport> {
    let certified = match search.certificate {
        Some(certificate) => {
            let check = certify(&certificate, true)?;
            Some(CertifiedDelay { delta_max: search.delta_max, certificate, check })
        }
        None => None,
    };
    Ok(DesignReport {
        n: problem.formation.n(),
        k,
        beta: problem.beta,
        h: problem.h,
        choice: problem.choice,
        certified,
        upper_end: search.upper_end,
        lmi_solves,
        iterations,
        formulation: options.formulation,
        algorithm: options.algorithm,
        stop,
        time_s: start.elapsed().as_secs_f64(),
        curve,
    })
}

/// The report of `certify`: the certificate and the rigorous check with its margin.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifyReport {
    /// The certificate checked.
    pub certificate: Certificate,
    /// The rigorous check, with its margin.
    pub check: Check,
    /// Wall-clock time (s).
    pub time_s: f64,
}

/// As JSON: the certificate's data (`N`, `K`, `beta`, `delta`, `H`, `theorem`, `tau_lo`,
/// `tau_hi`, without its points and multipliers), the check and the time.
impl Serialize for CertifyReport {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let c = &self.certificate;
        let mut map = serializer.serialize_map(Some(10))?;
        map.serialize_entry("N", &c.n)?;
        map.serialize_entry("K", &c.k)?;
        map.serialize_entry("beta", &c.beta)?;
        map.serialize_entry("delta", &c.delta)?;
        map.serialize_entry("H", &c.h)?;
        map.serialize_entry("theorem", &c.theorem)?;
        map.serialize_entry("tau_lo", &c.tau_lo)?;
        map.serialize_entry("tau_hi", &c.tau_hi)?;
        map.serialize_entry("check", &self.check)?;
        map.serialize_entry("time_s", &self.time_s)?;
        map.end()
    }
}

/// Reads a certificate (JSON) and checks it rigorously against the LMI of the theorem it names.
pub fn certify_json(text: &str) -> Result<CertifyReport> {
    let start = Instant::now();
    let certificate = Certificate::from_json(text)?;
    let check = certify(&certificate, true)?;
    Ok(CertifyReport { certificate, check, time_s: start.elapsed().as_secs_f64() })
}

/// The result of `max-rate`: the largest β that the theorem certifies for a gain on a delay
/// interval, in SI units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateReport {
    /// N, the number of agents.
    #[serde(rename = "N")]
    pub n: usize,
    /// The gain K (1/s).
    #[serde(rename = "K")]
    pub k: f64,
    /// H of Assumption 1 (m²).
    #[serde(rename = "H")]
    pub h: f64,
    /// The theorem used.
    pub theorem: Theorem,
    /// τ_lo (s).
    pub tau_lo: f64,
    /// τ_hi (s).
    pub tau_hi: f64,
    /// The largest β (1/s) with a rigorously checked certificate; `None` if not even β = 0 is
    /// certified.
    pub beta_max: Option<f64>,
    /// The upper end of the bracket `[beta_max, beta_upper)`: the smallest β tried whose
    /// certificate was not proven, with what is known there.
    pub beta_upper: RateUpperEnd,
    /// The number of LMI solves.
    pub lmi_solves: usize,
    /// The certificate at `beta_max`, if one was proven.
    pub certificate: Option<Certificate>,
    /// Its final check, with the margin.
    pub check: Option<Check>,
    /// Wall-clock time (s).
    pub time_s: f64,
}

/// The upper end of a β bracket, with its evidence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateUpperEnd {
    /// β (1/s).
    pub beta: f64,
    /// What is known at β.
    pub evidence: RateEvidence,
}

/// What is known at the upper end of a β bracket.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RateEvidence {
    /// β ≥ NK exactly: Ω's (and Ω′'s) leading block `2µ(β − NK)I` is positive semidefinite for
    /// every µ ≥ 0, so no certificate exists (docs/lmi-infeasibility.md §4). Not solved.
    AtLeastNk,
    /// The solve at β: proven infeasible (a checked dual bound) or not proven (why).
    Solved(UpperEvidence),
}

impl RateEvidence {
    /// Whether no certificate exists at the bracket's upper end.
    pub fn is_proven_infeasible(&self) -> bool {
        match self {
            RateEvidence::AtLeastNk => true,
            RateEvidence::Solved(e) => e.is_proven_infeasible(),
        }
    }
}

/// The smallest float β with `β ≥ NK` exactly: `fl(N·K)`, or the next float up when the
/// rounding went down (decided exactly by one fused multiply-add).
fn nk_ceiling(n: usize, k: f64) -> f64 {
    let nk = n as f64 * k;
    if (n as f64).mul_add(k, -nk) > 0.0 {
        nk.next_up()
    } else {
        nk
    }
}

/// The smallest `rate_tolerance` of [`max_rate`]: 2⁻⁴⁰ ≈ 9e-13 of NK, some 2¹² float spacings
/// (and 40 bisection steps).
pub const MIN_RATE_TOLERANCE: f64 = 1.0 / (1u64 << 40) as f64;

/// The largest β that `theorem` certifies for gain K on `[τ_lo, τ_hi]`: bisection on
/// β ∈ [0, NK) (every certificate at β is one at any β′ < β, since β enters Ω and Ω′
/// monotonically), to a relative width `rate_tolerance` of NK.
#[allow(clippy::too_many_arguments)]
pub fn max_rate(
    formation: &Formation,
    k: f64,
    h: Option<f64>,
    theorem: Theorem,
    tau_lo: f64,
    tau_hi: f64,
    options: &SearchOptions,
    rate_tolerance: f64,
    progress: &mut dyn FnMut(Progress),
) -> Result<RateReport> {
    check_gain(k)?;
    let start = Instant::now();
    check_tau_lo(tau_lo)?;
    if !(tau_hi.is_finite() && tau_hi >= tau_lo) {
        return Err(AnalysisError::DelayBounds(format!(
            "the upper delay bound τ_hi must be finite and ≥ τ_lo = {} (in s), got {}",
            num(tau_lo),
            num(tau_hi)
        )));
    }
    if !(MIN_RATE_TOLERANCE..1.0).contains(&rate_tolerance) {
        return Err(AnalysisError::SearchParameter {
            what: "rate_tolerance",
            why: format!(
                "must lie in [{}, 1), got {}: a narrower bracket of beta is below the float spacing near N·K",
                num(MIN_RATE_TOLERANCE),
                num(rate_tolerance)
            ),
        });
    }
    let choice = TheoremChoice::placed(theorem, DelayFrame::TauLo(tau_lo));
    let problem = DesignProblem::new(formation.clone(), 0.0, h, choice)?;
    let ceiling = nk_ceiling(formation.n(), k);
    let mut solves = 0;
    let mut decide_at = |beta: f64| -> Result<Decision> {
        let at_beta = DesignProblem { beta, ..problem.clone() };
        let d = at_beta.decide(k, tau_hi - tau_lo, options.formulation, &options.settings)?;
        solves += 1;
        progress(Progress { solves, k, delta: beta, feasible: d.is_proven_feasible() });
        Ok(d)
    };
    let mut best: Option<(f64, Decision)> = None;
    let first = decide_at(0.0)?;
    let mut upper = RateUpperEnd { beta: ceiling, evidence: RateEvidence::AtLeastNk };
    match first.outcome.upper_evidence() {
        Some(evidence) => upper = RateUpperEnd { beta: 0.0, evidence: RateEvidence::Solved(evidence) },
        None => {
            best = Some((0.0, first));
            let mut lower = 0.0;
            while upper.beta - lower > rate_tolerance * ceiling {
                let mid = 0.5 * (lower + upper.beta);
                // the bracket is as narrow as floats can make it
                if mid <= lower || mid >= upper.beta {
                    break;
                }
                let d = decide_at(mid)?;
                match d.outcome.upper_evidence() {
                    Some(evidence) => upper = RateUpperEnd { beta: mid, evidence: RateEvidence::Solved(evidence) },
                    None => {
                        lower = mid;
                        best = Some((mid, d));
                    }
                }
            }
        }
    }
    let certificate = best.as_ref().and_then(|(_, d)| d.certificate().cloned());
    let check = certificate.as_ref().map(|c| certify(c, true)).transpose()?;
    Ok(RateReport {
        n: formation.n(),
        k,
        h: problem.h,
        theorem,
        tau_lo,
        tau_hi,
        beta_max: best.map(|(b, _)| b),
        beta_upper: upper,
        lmi_solves: solves,
        certificate,
        check,
        time_s: start.elapsed().as_secs_f64(),
    })
}
