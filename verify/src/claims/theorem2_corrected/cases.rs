//! The cases of the Theorem 2′ check: formations, gains and placements of the delay interval,
//! what Theorem 2′ and the paper's Theorem 2 certify for each, and the constant-delay roots
//! and ceiling beside them.

use super::trials::trials_at;
use super::BETA;
use crate::error::VerifyError;
use crate::evidence::envelope::EnvelopeTrial;
use crate::evidence::obstruction::obstruction_within;
use crate::evidence::roots::{NoRootFound, Quasipolynomial};
use crate::evidence::trials::Case;
use crate::findings::Computed;
use pfc_analysis::bracket::{delay_end, LmiSearch};
use pfc_analysis::limits::obstruction::Obstruction;
use pfc_analysis::limits::upper::{delay_upper_end, DeltaSearch, DeltaUpper};
use pfc_analysis::theorems::{Corrected, DecayTheorem, Paper};
use pfc_models::{DelayBounds, Formation};

pub use crate::evidence::placement::{cases, placements, Placement};

/// The δ_max that `theorem` certifies for a gain on a placement (β = 0.01, default H), with
/// its interval: its end of the bracket ([`delay_end`], the search every command uses).
pub fn certified(
    f: &Formation,
    k: f64,
    placement: Placement,
    theorem: &'static dyn DecayTheorem,
) -> Result<Option<(f64, f64, f64)>, VerifyError> {
    let end = delay_end(theorem, f, (k, BETA, placement.frame()), None, LmiSearch::defaults(), &mut |_| {})?;
    Ok(end.value.zip(end.proven).map(|(delta, p)| {
        let (_, _, _, lo, hi) = p.certificate.case();
        (delta, lo, hi)
    }))
}

/// `min over τ of the constant-delay decay rate` and its τ, τ on an 11-point grid of `[lo, hi]`;
/// an error if the root search fails at any τ of the grid.
pub fn slowest_constant_rate(a: f64, lo: f64, hi: f64) -> Result<(f64, f64), NoRootFound> {
    let mut slowest = (f64::INFINITY, lo);
    for g in 0..=10 {
        let tau = lo + (hi - lo) * g as f64 / 10.0;
        let rate = Quasipolynomial::predictor(a, tau, lo, hi).decay_rate()?;
        if rate < slowest.0 {
            slowest = (rate, tau);
        }
    }
    Ok(slowest)
}

/// The constant-delay ceiling: the largest δ (to 0.5 %) at which every equal constant delay
/// of the placement's interval keeps the rightmost root ≤ −β; no sound certificate exceeds it.
/// `Ok(None)` if already δ → 0 fails; an error if a root search failed on the way.
pub fn constant_delay_ceiling(a: f64, placement: Placement) -> Result<Option<f64>, NoRootFound> {
    let ok = |delta: f64| match placement.bounds(delta) {
        Some((lo, hi)) => slowest_constant_rate(a, lo, hi).map(|(rate, _)| rate >= BETA),
        None => Ok(false),
    };
    let start = match placement {
        Placement::FromZero => 1e-3,
        Placement::Mean(t) => 1e-3 * t,
    };
    if !ok(start)? {
        return Ok(None);
    }
    let cap = placement.cap();
    let (mut lo, mut hi) = (start, start * 2.0);
    while ok(hi)? {
        lo = hi;
        hi *= 2.0;
        if hi >= cap {
            if ok(cap)? {
                return Ok(Some(cap));
            }
            hi = cap;
            break;
        }
    }
    while hi / lo > 1.005 {
        let mid = (lo * hi).sqrt();
        if ok(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Some(lo))
}

/// Everything measured for one (case, placement).
#[derive(Debug, Clone)]
pub struct CaseResult {
    /// The formation, gain and time step.
    pub case: Case,
    /// Where the delay interval sits.
    pub placement: Placement,
    /// `(δ′_max, τ_lo, τ_hi)` of Theorem 2′, none certified, or the search failed (its message
    /// is in `failures`).
    pub certified: Computed<(f64, f64, f64)>,
    /// The paper's Theorem 2 on the same placement, for comparison (`None`: nothing certified).
    pub paper: Option<f64>,
    /// The constant-delay ceiling on δ ([`constant_delay_ceiling`]) (s), `Ok(None)` if even
    /// δ → 0 fails, an error if a root search failed (also in `failures`).
    pub ceiling: Result<Option<f64>, NoRootFound>,
    /// The slowest constant-delay rate on the certified interval and its τ.
    pub constant: Option<(f64, f64)>,
    /// The proven upper end of δ at the placement (docs/limits.md: per-pair constant delays),
    /// if an obstruction was found (s).
    pub upper: Option<f64>,
    /// The rigid rotation decays slower than β there: every δ > 0 is refuted.
    pub rigid_slower_than_beta: bool,
    /// An obstruction of the linearised loop (docs/limits.md) inside the certified interval,
    /// if one is proven: it would contradict the certificate.
    pub obstruction: Option<Obstruction>,
    /// The trials simulated at δ′_max.
    pub trials: Vec<EnvelopeTrial>,
    /// Failed searches or simulations, with their messages.
    pub failures: Vec<String>,
}

/// Runs the check of one (case, placement).
pub fn check_case(case: &Case, placement: Placement, budget: usize, seed: u64) -> CaseResult {
    check_case_with(case, placement, budget, seed, &paper_delta(case))
}

/// The paper's δ_max for a case. Its LMI depends on δ alone, so one search serves every
/// placement (each capped at the largest δ it admits).
pub(super) fn paper_delta(case: &Case) -> Result<Option<f64>, VerifyError> {
    certified(&case.formation, case.gain, Placement::FromZero, &Paper).map(|c| c.map(|c| c.0))
}

/// [`check_case`] with the paper's δ_max already searched.
pub(super) fn check_case_with(
    case: &Case,
    placement: Placement,
    budget: usize,
    seed: u64,
    paper: &Result<Option<f64>, VerifyError>,
) -> CaseResult {
    let a = case.formation.n() as f64 * case.gain;
    let upper = delay_upper_end(&case.formation, case.gain, BETA, placement.frame(), DeltaSearch::DEFAULT);
    // a failed search of the upper end is a failure of the case, never "none proven"
    let upper_failure = upper.as_ref().err().map(|e| format!("the proven upper end's search failed: {e}"));
    let upper = upper.ok();
    let mut result = CaseResult {
        case: case.clone(),
        placement,
        certified: Computed::NoneCertified,
        paper: None,
        ceiling: constant_delay_ceiling(a, placement),
        constant: None,
        upper: upper.as_ref().and_then(DeltaUpper::delta),
        rigid_slower_than_beta: matches!(upper, Some(DeltaUpper::Refuted { rigid_slower_than_beta: true, .. })),
        obstruction: None,
        trials: Vec::new(),
        failures: Vec::new(),
    };
    result.failures.extend(upper_failure);
    if let Err(e) = &result.ceiling {
        result.failures.push(format!("the constant-delay ceiling is unknown: {e}"));
    }
    let search = certified(&case.formation, case.gain, placement, &Corrected);
    if let Err(e) = &search {
        result.failures.push(format!("δ′ search failed: {e}"));
    }
    result.certified = Computed::from_search(search);
    match paper {
        Ok(d) => result.paper = d.map(|d| d.min(placement.cap())),
        Err(e) => result.failures.push(format!("the paper's δ search failed: {e}")),
    }
    let Some((delta, lo, hi)) = result.certified.value() else { return result };
    match slowest_constant_rate(a, lo, hi) {
        Ok(c) => result.constant = Some(c),
        Err(e) => result.failures.push(format!("the slowest constant-delay rate is unknown: {e}")),
    }
    let bounds = match DelayBounds::with_width(lo, delta) {
        Ok(b) => b,
        Err(e) => {
            result.failures.push(format!("interval [{lo}, {hi}]: {e}"));
            return result;
        }
    };
    result.obstruction = obstruction_within(&case.formation, case.gain, bounds, BETA);
    let (trials, failures) = trials_at(case, bounds, budget, seed);
    result.trials = trials;
    result.failures.extend(failures);
    result
}
