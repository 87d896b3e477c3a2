//! The searches over any [`DecayTheorem`] (docs/theorem-l.md §4): the largest δ at one gain,
//! the largest β on one interval, and the gain of a grid with the largest δ. Every result is a
//! certificate that passed its theorem's check; how it was searched for is no part of the proof.
//!
//! A theorem's condition need not be monotone in δ or β, so the searches scan and then bisect
//! above the largest success; every bisection stops when its midpoint stops moving. A proven
//! upper end (docs/limits.md) bounds the δ search from above: no interval as wide as an
//! obstruction's can be certified by any sound theorem, and with nested intervals (fixed
//! τ_lo, or fixed τ̄) every wider one contains the obstruction's delays.
//!
//! The LMI theorems' own searches are the paper's Algorithms 1–2 ([`crate::search`]), which the
//! report checks as claims of the paper; these are the toolkit's.

use super::{DecayTheorem, Proven};
use crate::error::Result;
use crate::limits::upper::{delay_upper_end, DeltaSearch, DeltaUpper};
use crate::linear::error::LinearError;
use crate::placement::DelayFrame;
use pfc_models::{DelayBounds, Formation};
use serde::Serialize;

/// The largest δ a theorem certifies at one gain, rate and placement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DelayAnswer {
    /// The certificate at the largest δ certified, with its check, if any.
    pub proven: Option<Proven>,
    /// The smallest δ tried above it that was not certified (s), if any was tried.
    pub not_certified: Option<f64>,
    /// Certificates attempted.
    pub attempts: usize,
}

impl DelayAnswer {
    /// The certified δ (s).
    pub fn delta(&self) -> Option<f64> {
        self.proven.as_ref().map(|p| {
            let (_, _, _, lo, hi) = p.certificate.case();
            hi - lo
        })
    }
}

/// How [`largest_delta`] searches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DelaySteps {
    /// The first δ tried (s); the search doubles from it.
    pub floor: f64,
    /// Relative δ tolerance of the bisection.
    pub tolerance: f64,
    /// A δ proven out of reach (s), e.g. a proven upper end: nothing at or above it is tried,
    /// and it closes the bisection from above. `None`: the search runs to its cap (2τ̄, or
    /// 10⁴ s from τ_lo).
    pub ceiling: Option<f64>,
}

impl DelaySteps {
    /// From 1 s, to 2 %, no ceiling.
    pub const DEFAULT: Self = Self { floor: 1.0, tolerance: 0.02, ceiling: None };
}

/// δ by doubling from the floor up to the cap (2τ̄, or 10⁴ s from τ_lo) or below the ceiling,
/// and bisection to the tolerance above the largest δ certified (a certificate at δ is not
/// proven to give one below it: the result is the largest δ certified on the way).
///
/// # Errors
/// Those of the theorem's [`DecayTheorem::certify_at`].
pub fn largest_delta(
    theorem: &dyn DecayTheorem,
    formation: &Formation,
    gain: f64,
    beta: f64,
    frame: DelayFrame,
    steps: DelaySteps,
) -> Result<DelayAnswer> {
    let mut attempts = 0;
    let mut at = |delta: f64| -> Result<Option<Proven>> {
        attempts += 1;
        let Some(lo) = frame.tau_lo(delta) else { return Ok(None) };
        let Ok(bounds) = DelayBounds::with_width(lo, delta) else { return Ok(None) };
        theorem.certify_at(formation, gain, beta, bounds)
    };
    let cap = match frame {
        DelayFrame::TauMean(mean) => 2.0 * mean,
        DelayFrame::TauLo(_) => 1e4,
    };
    let below_ceiling = |delta: f64| steps.ceiling.is_none_or(|c| delta < c);
    // every doubling up to the cap (the condition is not monotone in δ), then bisection
    // between the largest δ certified and the next δ tried above it (or the ceiling)
    let mut best: Option<(f64, Proven)> = None;
    let mut fail: Option<f64> = None;
    let mut delta = steps.floor.min(cap);
    while below_ceiling(delta) {
        match at(delta)? {
            Some(p) => {
                best = Some((delta, p));
                fail = None;
            }
            None if fail.is_none() => fail = Some(delta),
            None => {}
        }
        if delta >= cap {
            break;
        }
        delta = (2.0 * delta).min(cap);
    }
    let fail = fail.or(steps.ceiling.filter(|&c| c <= cap));
    let (Some(mut lo), Some(mut hi)) = (best.as_ref().map(|b| b.0), fail) else {
        return Ok(DelayAnswer { proven: best.map(|b| b.1), not_certified: fail, attempts });
    };
    while hi - lo > steps.tolerance * hi {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        match at(mid)? {
            Some(p) => {
                lo = mid;
                best = Some((mid, p));
            }
            None => hi = mid,
        }
    }
    Ok(DelayAnswer { proven: best.map(|b| b.1), not_certified: Some(hi), attempts })
}

/// [`largest_delta`] below the case's proven upper end (docs/limits.md, [`delta_ceiling`]):
/// the upper end, or the error of its search (then no ceiling: it costs time, never
/// soundness), and δ's search.
///
/// # Errors
/// Those of [`largest_delta`].
pub fn largest_delta_below_upper_end(
    theorem: &dyn DecayTheorem,
    formation: &Formation,
    gain: f64,
    beta: f64,
    frame: DelayFrame,
    steps: DelaySteps,
) -> Result<(std::result::Result<DeltaUpper, LinearError>, DelayAnswer)> {
    let upper = delay_upper_end(formation, gain, beta, frame, DeltaSearch::DEFAULT);
    let steps = DelaySteps { ceiling: delta_ceiling(upper.as_ref().ok()), ..steps };
    Ok((upper, largest_delta(theorem, formation, gain, beta, frame, steps)?))
}

/// The ceiling a proven upper end puts on δ (docs/limits.md): every interval at least this wide
/// (in a nested placement) is refuted; 0 when the rigid rotation is slower than β (no δ > 0),
/// `None` without an obstruction.
pub fn delta_ceiling(upper: Option<&DeltaUpper>) -> Option<f64> {
    match upper? {
        DeltaUpper::Refuted { rigid_slower_than_beta: true, .. } => Some(0.0),
        u => u.delta(),
    }
}

/// One gain of [`best_gain`]: its proven upper end and whether the theorem was searched at it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainSearch {
    /// K (1/s).
    pub gain: f64,
    /// The proven upper end on δ at K (`None` where its search failed).
    pub upper: Option<DeltaUpper>,
    /// `false`: its upper end is at most the best δ already certified, or no δ > 0 is reachable.
    pub searched: bool,
}

impl GainSearch {
    /// The ceiling its upper end puts on δ ([`delta_ceiling`]).
    pub fn ceiling(&self) -> Option<f64> {
        delta_ceiling(self.upper.as_ref())
    }
}

/// What [`best_gain`] found: the gain with the largest δ certified, and how the gains fared.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BestGain {
    /// The gain of the largest δ certified (1/s), with its search; `None`: none certified.
    pub best: Option<(f64, DelayAnswer)>,
    /// Every gain, in increasing order.
    pub gains: Vec<GainSearch>,
    /// Certificates attempted, over every gain.
    pub attempts: usize,
}

/// The gain of `gains` with the largest δ the theorem certifies, by branch and bound on the
/// proven upper ends: gains in decreasing order of their upper end, each searched only above
/// the best δ so far and below its own upper end, and skipped when its upper end is at most the
/// best δ (no sound theorem certifies an interval its upper end refutes).
///
/// # Errors
/// Those of [`largest_delta`].
pub fn best_gain(
    theorem: &dyn DecayTheorem,
    formation: &Formation,
    gains: &[f64],
    beta: f64,
    frame: DelayFrame,
    steps: DelaySteps,
) -> Result<BestGain> {
    let mut ranked: Vec<GainSearch> = gains
        .iter()
        .map(|&gain| GainSearch {
            gain,
            upper: delay_upper_end(formation, gain, beta, frame, DeltaSearch::DEFAULT).ok(),
            searched: false,
        })
        .collect();
    let unbounded = |g: &GainSearch| g.ceiling().unwrap_or(f64::INFINITY);
    ranked.sort_by(|x, y| unbounded(y).total_cmp(&unbounded(x)));
    let mut best: Option<(f64, DelayAnswer)> = None;
    let mut attempts = 0;
    for g in &mut ranked {
        let to_beat = best.as_ref().and_then(|b| b.1.delta()).unwrap_or(0.0);
        let ceiling = g.ceiling();
        g.searched = ceiling.is_none_or(|u| u > to_beat && u > 0.0);
        if !g.searched {
            continue;
        }
        let floor = if to_beat > 0.0 { to_beat * (1.0 + steps.tolerance) } else { steps.floor };
        let r = largest_delta(theorem, formation, g.gain, beta, frame, DelaySteps { floor, ceiling, ..steps })?;
        attempts += r.attempts;
        if r.delta().is_some_and(|d| d > to_beat) {
            best = Some((g.gain, r));
        }
    }
    ranked.sort_by(|x, y| x.gain.total_cmp(&y.gain));
    Ok(BestGain { best, gains: ranked, attempts })
}

/// The largest β a theorem certifies at one gain on one interval.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateAnswer {
    /// The certificate at the largest β certified, with its check, if any.
    pub proven: Option<Proven>,
    /// The smallest β tried above it that was not certified (1/s).
    pub not_certified: f64,
    /// Certificates attempted.
    pub attempts: usize,
}

impl RateAnswer {
    /// The certified β (1/s).
    pub fn beta(&self) -> Option<f64> {
        self.proven.as_ref().map(|p| p.certificate.case().2)
    }
}

/// The relative tolerance (of NK) of β's bisection in the commands and brackets.
pub const RATE_TOLERANCE: f64 = 0.02;

/// The largest β the theorem certifies at one gain on one interval: a scan of (0, NK) in
/// sixteenths (and 10⁻³NK), then bisection above the largest β certified (the condition is not
/// assumed monotone in β: the result is the largest β certified).
///
/// # Errors
/// Those of the theorem's [`DecayTheorem::certify_at`].
pub fn largest_beta(
    theorem: &dyn DecayTheorem,
    formation: &Formation,
    gain: f64,
    bounds: DelayBounds,
    relative_tolerance: f64,
) -> Result<RateAnswer> {
    let a = formation.n() as f64 * gain;
    let mut attempts = 0;
    let mut at = |beta: f64| {
        attempts += 1;
        theorem.certify_at(formation, gain, beta, bounds)
    };
    let mut best = None;
    let (mut lo, mut hi) = (0.0, 1e-3 * a);
    for j in std::iter::once(0.016).chain((1..16).map(f64::from)) {
        let beta = a * j / 16.0;
        if let Some(p) = at(beta)? {
            lo = beta;
            hi = a * (j.floor() + 1.0) / 16.0;
            best = Some(p);
        }
    }
    while best.is_some() && hi - lo > relative_tolerance * a {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        match at(mid)? {
            Some(p) => {
                lo = mid;
                best = Some(p);
            }
            None => hi = mid,
        }
    }
    Ok(RateAnswer { proven: best, not_certified: hi, attempts })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theorems::{Linearised, Local};

    /// Branch and bound: every skipped gain's proven upper end is at most the δ certified (so it
    /// could not have won), the winner's δ lies below its own upper end, and its certificate
    /// re-checks.
    #[test]
    fn best_gain_skips_only_gains_whose_upper_end_cannot_beat_the_best_delta() {
        let f = Formation::circle(4, 6.0).unwrap();
        let steps = DelaySteps { tolerance: 0.1, ..DelaySteps::DEFAULT };
        // K = 5e-3 reaches about 69 s; K = 1.25e-2 far less (the shape roots move right)
        let r = best_gain(&Linearised, &f, &[5e-3, 1.25e-2], 0.01, DelayFrame::TauLo(0.0), steps).unwrap();
        let (gain, search) = r.best.as_ref().expect("a certificate");
        let delta = search.delta().unwrap();
        let proven = search.proven.as_ref().unwrap();
        assert!(Linearised.check(&proven.certificate).unwrap().proven);
        let own = r.gains.iter().find(|g| g.gain == *gain).unwrap();
        assert!(own.searched && own.ceiling().is_some_and(|u| delta < u), "{r:?}");
        for g in &r.gains {
            if !g.searched {
                let upper = g.ceiling();
                assert!(
                    upper.is_some_and(|u| u <= delta),
                    "gain {} skipped with upper end {upper:?} > δ = {delta}",
                    g.gain
                );
            }
        }
        assert!(r.gains.iter().any(|g| !g.searched), "the second gain's upper end is below the first's δ: {r:?}");
    }

    /// Theorem N's search certifies only intervals with a proven region: its certificate at the
    /// largest δ re-checks with a region, and a planted failure (a start region the check cannot
    /// prove: θ raised to 1) is refused by its check.
    #[test]
    fn local_search_returns_certificates_whose_region_is_proven_and_a_forged_one_fails() {
        let f = Formation::circle(4, 6.0).unwrap();
        let steps = DelaySteps { tolerance: 0.1, ..DelaySteps::DEFAULT };
        let r = largest_delta(&Local, &f, 5e-3, 0.01, DelayFrame::TauLo(0.0), steps).unwrap();
        let proven = r.proven.expect("Theorem N certifies an interval from τ_lo = 0");
        let again = Local.check(&proven.certificate).unwrap();
        assert!(again.proven && again.region().is_some_and(|g| g.radius > 0.0), "{again:?}");
        let mut forged = proven.frequency().unwrap().clone();
        forged.theta = 1.0 - 1e-12;
        forged.beta *= 3.0;
        let forged = crate::theorems::TheoremCertificate::new(
            &Local,
            crate::theorems::CertificateData::Frequency(Box::new(forged)),
        );
        assert!(!Local.check(&forged).unwrap().proven);
    }
}
