//! The entry points the command line calls: the largest delay interval for a gain
//! (`max-delay`), the gain that maximises it (`synthesize`), and the rigorous check of a
//! certificate file (`certify`). Each returns a serialisable report.

use crate::certificate::Certificate;
use crate::check::Check;
use crate::decomposition::Formulation;
use crate::error::{check_decay_rate, check_gain, check_h, Result};
use crate::sdp::SdpSettings;
use crate::search::{
    algorithm1_printed, algorithm2_fast, algorithm2_printed, max_delay_fast, Algorithm, DelayGuess, DelaySearch,
    FastParameters, GainSearch, PrintedParameters, Progress, Session, Stop,
};
use crate::theorem2::{certify, decide, LmiData};
use pfc_models::Formation;
use serde::Serialize;
use std::time::Instant;

/// What stays fixed during a design: the formation, the decay rate β (1/s) and H (m²).
#[derive(Debug, Clone, PartialEq)]
pub struct DesignProblem {
    pub formation: Formation,
    pub beta: f64,
    pub h: f64,
}

impl DesignProblem {
    /// β ≥ 0; H defaults to Assumption 1's sum at the target shape, Σ_j Σ_i ‖c_ji‖².
    pub fn new(formation: Formation, beta: f64, h: Option<f64>) -> Result<Self> {
        check_decay_rate(beta)?;
        let h = check_h(h.unwrap_or_else(|| formation.assumption1_sum_at_target()))?;
        Ok(Self { formation, beta, h })
    }

    /// Theorem 2's data at (K, δ).
    pub fn at(&self, k: f64, delta: f64) -> Result<LmiData> {
        LmiData::new(self.formation.clone(), k, self.beta, delta, self.h)
    }
}

/// How to search: algorithm, formulation, their parameters, the solver's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchOptions {
    pub algorithm: Algorithm,
    pub formulation: Formulation,
    pub printed: PrintedParameters,
    pub fast: FastParameters,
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

/// The result of `max-delay` or `synthesize`, in SI units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    #[serde(rename = "N")]
    pub n: usize,
    #[serde(rename = "K")]
    pub k: f64,
    pub beta: f64,
    #[serde(rename = "H")]
    pub h: f64,
    /// The largest δ (s) with a rigorously checked certificate (0 if none).
    pub delta_max: f64,
    /// The smallest δ found infeasible, when the search found one.
    pub delta_upper: Option<f64>,
    pub lmi_solves: usize,
    /// Iterations of the outer loop (Algorithm 2 or the K search; Algorithm 1 for max-delay).
    pub iterations: usize,
    pub formulation: Formulation,
    pub algorithm: Algorithm,
    pub stop: Stop,
    pub certificate: Option<Certificate>,
    /// The final check of the certificate, with its margin.
    pub check: Option<Check>,
    pub time_s: f64,
    /// `(K, δ_max)` of every gain evaluated (synthesize only).
    pub curve: Vec<(f64, f64)>,
}

/// Runs a search with an oracle that solves `options.formulation` at (K, δ).
pub(crate) fn with_session<T>(
    problem: &DesignProblem,
    options: &SearchOptions,
    progress: &mut dyn FnMut(Progress),
    search: impl FnOnce(&mut Session) -> Result<T>,
) -> Result<T> {
    let mut oracle = |k: f64, delta: f64| decide(&problem.at(k, delta)?, options.formulation, &options.settings);
    let mut session = Session::new(&mut oracle, progress);
    search(&mut session)
}

/// The largest δ for which Theorem 2 certifies the gain K (Algorithm 1 or the fast search).
pub fn max_delay(
    problem: &DesignProblem,
    k: f64,
    options: &SearchOptions,
    progress: &mut dyn FnMut(Progress),
) -> Result<DesignReport> {
    check_gain(k)?;
    let start = Instant::now();
    let guess = DelayGuess { delta: 1.0 / (problem.formation.n() as f64 * k), model: None };
    let search = with_session(problem, options, progress, |s| match options.algorithm {
        Algorithm::Printed => algorithm1_printed(s, k, &options.printed),
        Algorithm::Fast => max_delay_fast(s, k, guess, &options.fast),
    })?;
    report(problem, options, search.solves, search.iterations, search.stop, search, Vec::new(), start)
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
    let gain: GainSearch = with_session(problem, options, progress, |s| match options.algorithm {
        Algorithm::Printed => algorithm2_printed(s, n, problem.beta, &options.printed),
        Algorithm::Fast => algorithm2_fast(s, n, problem.beta, &options.fast),
    })?;
    report(problem, options, gain.solves, gain.iterations, gain.stop, gain.delta, gain.curve, start)
}

#[allow(clippy::too_many_arguments)]
fn report(
    problem: &DesignProblem,
    options: &SearchOptions,
    lmi_solves: usize,
    iterations: usize,
    stop: Stop,
    search: DelaySearch,
    curve: Vec<(f64, f64)>,
    start: Instant,
) -> Result<DesignReport> {
    let check = search.certificate.as_ref().map(|c| certify(c, true)).transpose()?;
    Ok(DesignReport {
        n: problem.formation.n(),
        k: search.k,
        beta: problem.beta,
        h: problem.h,
        delta_max: search.delta_max,
        delta_upper: search.delta_upper,
        lmi_solves,
        iterations,
        formulation: options.formulation,
        algorithm: options.algorithm,
        stop,
        certificate: search.certificate,
        check,
        time_s: start.elapsed().as_secs_f64(),
        curve,
    })
}

/// The report of `certify`: the certificate's data and the rigorous check with its margin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CertifyReport {
    #[serde(rename = "N")]
    pub n: usize,
    #[serde(rename = "K")]
    pub k: f64,
    pub beta: f64,
    pub delta: f64,
    #[serde(rename = "H")]
    pub h: f64,
    pub check: Check,
    pub time_s: f64,
}

/// Reads a certificate (JSON) and checks it rigorously against the printed Ω of (27).
pub fn certify_json(text: &str) -> Result<CertifyReport> {
    let start = Instant::now();
    let cert = Certificate::from_json(text)?;
    let check = certify(&cert, true)?;
    Ok(CertifyReport {
        n: cert.n,
        k: cert.k,
        beta: cert.beta,
        delta: cert.delta,
        h: cert.h,
        check,
        time_s: start.elapsed().as_secs_f64(),
    })
}
