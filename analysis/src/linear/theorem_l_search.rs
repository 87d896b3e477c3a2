//! Theorem L's searches (docs/theorem-l.md §4): the largest δ at one gain, the largest β on
//! one interval, and the gain of a grid with the largest δ. Every result is a certificate that
//! [`check`](super::theorem_l::check) proves; how it was searched for is no part of the proof.
//!
//! The condition is not monotone in δ or β, so the searches scan and then bisect above the
//! largest success. A proven upper end (docs/limits.md) bounds the δ search from above: no
//! interval as wide as an obstruction's can be certified by any sound theorem, and with nested
//! intervals (fixed τ_lo, or fixed τ̄) every wider one contains the obstruction's delays.

use super::theorem_l::{certify, CertifyOptions, LinearisedCertificate};
use super::upper::{delay_upper_end, DeltaSearch, DeltaUpper};
use crate::placement::DelayFrame;
use pfc_models::{DelayBounds, Formation};
use serde::Serialize;

/// The largest δ Theorem L certifies at one gain, rate and placement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearisedDelay {
    /// The certificate at the largest δ certified, if any.
    pub certificate: Option<LinearisedCertificate>,
    /// The smallest δ tried above it that was not certified (s), if any was tried.
    pub not_certified: Option<f64>,
    /// Certificates attempted.
    pub attempts: usize,
}

impl LinearisedDelay {
    /// The certified δ (s).
    pub fn delta(&self) -> Option<f64> {
        self.certificate.as_ref().map(|c| c.tau_hi - c.tau_lo)
    }
}

/// How [`max_delay`] searches.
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
    /// How hard each certificate is searched for.
    pub options: CertifyOptions,
}

impl DelaySteps {
    /// From 1 s, to 2 %, no ceiling, [`CertifyOptions::DEFAULT`].
    pub const DEFAULT: Self = Self { floor: 1.0, tolerance: 0.02, ceiling: None, options: CertifyOptions::DEFAULT };
}

/// δ by doubling from the floor up to the cap (2τ̄, or 10⁴ s from τ_lo) or below the ceiling,
/// and bisection to the tolerance above the largest δ certified (a certificate at δ is not
/// proven to give one below it: the result is the largest δ certified on the way).
pub fn max_delay(formation: &Formation, gain: f64, beta: f64, frame: DelayFrame, steps: DelaySteps) -> LinearisedDelay {
    let mut attempts = 0;
    let mut at = |delta: f64| -> Option<LinearisedCertificate> {
        attempts += 1;
        let lo = frame.tau_lo(delta)?;
        certify(formation, gain, beta, DelayBounds::with_width(lo, delta).ok()?, steps.options)
    };
    let cap = match frame {
        DelayFrame::TauMean(mean) => 2.0 * mean,
        DelayFrame::TauLo(_) => 1e4,
    };
    let below_ceiling = |delta: f64| steps.ceiling.is_none_or(|c| delta < c);
    // every doubling up to the cap (the condition is not monotone in δ), then bisection
    // between the largest δ certified and the next δ tried above it (or the ceiling)
    let mut best: Option<(f64, LinearisedCertificate)> = None;
    let mut fail: Option<f64> = None;
    let mut delta = steps.floor.min(cap);
    while below_ceiling(delta) {
        match at(delta) {
            Some(c) => {
                best = Some((delta, c));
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
    if let (Some((mut lo, _)), Some(mut hi)) = (best.as_ref().map(|b| (b.0, ())), fail) {
        while hi - lo > steps.tolerance * hi {
            let mid = 0.5 * (lo + hi);
            match at(mid) {
                Some(c) => {
                    lo = mid;
                    best = Some((mid, c));
                }
                None => hi = mid,
            }
        }
        return LinearisedDelay { certificate: best.map(|b| b.1), not_certified: Some(hi), attempts };
    }
    LinearisedDelay { certificate: best.map(|b| b.1), not_certified: fail, attempts }
}

/// [`max_delay`] below the case's proven upper end (docs/limits.md, [`delta_ceiling`]): the
/// upper end (`None` where its search failed: then no ceiling) and δ's search.
pub fn max_delay_below_upper_end(
    formation: &Formation,
    gain: f64,
    beta: f64,
    frame: DelayFrame,
    steps: DelaySteps,
) -> (Option<DeltaUpper>, LinearisedDelay) {
    let upper = delay_upper_end(formation, gain, beta, frame, DeltaSearch::DEFAULT).ok();
    let steps = DelaySteps { ceiling: delta_ceiling(upper.as_ref()), ..steps };
    (upper, max_delay(formation, gain, beta, frame, steps))
}

/// One gain of [`best_gain`]: its proven upper end and whether Theorem L was searched at it.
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
    pub best: Option<(f64, LinearisedDelay)>,
    /// Every gain, in increasing order.
    pub gains: Vec<GainSearch>,
    /// Certificates attempted, over every gain.
    pub attempts: usize,
}

/// The ceiling a proven upper end puts on δ (docs/limits.md): every interval at least this wide
/// (in a nested placement) is refuted; 0 when the rigid rotation is slower than β (no δ > 0),
/// `None` without an obstruction (no ceiling: it costs time, never soundness).
pub fn delta_ceiling(upper: Option<&DeltaUpper>) -> Option<f64> {
    match upper? {
        DeltaUpper::Refuted { rigid_slower_than_beta: true, .. } => Some(0.0),
        u => u.delta(),
    }
}

/// The gain of `gains` with the largest δ Theorem L certifies, by branch and bound on the
/// proven upper ends: gains in decreasing order of their upper end, each searched only above
/// the best δ so far and below its own upper end, and skipped when its upper end is at most the
/// best δ (no sound theorem certifies an interval its upper end refutes).
pub fn best_gain(formation: &Formation, gains: &[f64], beta: f64, frame: DelayFrame, steps: DelaySteps) -> BestGain {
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
    let mut best: Option<(f64, LinearisedDelay)> = None;
    let mut attempts = 0;
    for g in &mut ranked {
        let to_beat = best.as_ref().and_then(|b| b.1.delta()).unwrap_or(0.0);
        let ceiling = g.ceiling();
        g.searched = ceiling.is_none_or(|u| u > to_beat && u > 0.0);
        if !g.searched {
            continue;
        }
        let floor = if to_beat > 0.0 { to_beat * (1.0 + steps.tolerance) } else { steps.floor };
        let r = max_delay(formation, g.gain, beta, frame, DelaySteps { floor, ceiling, ..steps });
        attempts += r.attempts;
        if r.delta().is_some_and(|d| d > to_beat) {
            best = Some((g.gain, r));
        }
    }
    ranked.sort_by(|x, y| x.gain.total_cmp(&y.gain));
    BestGain { best, gains: ranked, attempts }
}

/// The largest β Theorem L certifies at one gain on one interval: a scan of (0, NK) in
/// sixteenths (and 10⁻³NK), then bisection above the largest β certified (the condition is not
/// proven monotone in β: the result is the largest β certified).
pub fn max_rate(
    formation: &Formation,
    gain: f64,
    bounds: DelayBounds,
    relative_tolerance: f64,
    options: CertifyOptions,
) -> LinearisedRate {
    let a = formation.n() as f64 * gain;
    let mut attempts = 0;
    let mut at = |beta: f64| {
        attempts += 1;
        certify(formation, gain, beta, bounds, options)
    };
    // a scan of β = a·j/16 (the condition is not monotone in β), then bisection between the
    // largest β certified and the next β of the scan
    let mut best = None;
    let (mut lo, mut hi) = (0.0, 1e-3 * a);
    for j in std::iter::once(0.016).chain((1..16).map(f64::from)) {
        let beta = a * j / 16.0;
        if let Some(c) = at(beta) {
            lo = beta;
            hi = a * (j.floor() + 1.0) / 16.0;
            best = Some(c);
        }
    }
    while best.is_some() && hi - lo > relative_tolerance * a {
        let mid = 0.5 * (lo + hi);
        match at(mid) {
            Some(c) => {
                lo = mid;
                best = Some(c);
            }
            None => hi = mid,
        }
    }
    LinearisedRate { certificate: best, not_certified: hi, attempts }
}

/// The largest β Theorem L certifies at one gain on one interval.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearisedRate {
    /// The certificate at the largest β certified, if any.
    pub certificate: Option<LinearisedCertificate>,
    /// The smallest β tried above it that was not certified (1/s).
    pub not_certified: f64,
    /// Certificates attempted.
    pub attempts: usize,
}

impl LinearisedRate {
    /// The certified β (1/s).
    pub fn beta(&self) -> Option<f64> {
        self.certificate.as_ref().map(|c| c.beta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Branch and bound: every skipped gain's proven upper end is at most the δ certified (so it
    /// could not have won), the winner's δ lies below its own upper end, and its certificate
    /// re-checks.
    #[test]
    fn best_gain_skips_only_gains_whose_upper_end_cannot_beat_the_best_delta() {
        let f = Formation::circle(4, 6.0).unwrap();
        let steps = DelaySteps { tolerance: 0.1, ..DelaySteps::DEFAULT };
        // K = 5e-3 reaches about 69 s; K = 1.25e-2 far less (the shape roots move right)
        let r = best_gain(&f, &[5e-3, 1.25e-2], 0.01, DelayFrame::TauLo(0.0), steps);
        let (gain, search) = r.best.as_ref().expect("a certificate");
        let delta = search.delta().unwrap();
        let cert = search.certificate.as_ref().unwrap();
        assert!(crate::linear::theorem_l::check(cert).rigorous);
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
}
