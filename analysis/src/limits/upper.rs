//! The proven upper ends of the brackets (docs/limits.md §4): the smallest δ at which some
//! constant pattern is an obstruction, the largest β a gain can reach on an interval, and the
//! largest β any gain can reach (a proof over the continuum of gains).

use crate::limits::obstruction::equal_delay_obstruction;
use crate::limits::obstruction::{leak_obstruction, obstructions, rigid_root, Obstruction, SearchBudget};
use crate::linear::error::{LinearError, Result};
use crate::linear::scalar::{check_disc, enclose, interval_ball, newton, roots_right_of, ExpSum, GainForm};
use crate::linear::{eigen::RootDisc, CBall};
use crate::placement::DelayFrame;
use nalgebra::Complex;
use pfc_models::{DelayBounds, Formation};
use serde::Serialize;

/// Where the delay interval sits as δ varies (as for the design commands).
fn bounds_at(frame: DelayFrame, delta: f64) -> Option<DelayBounds> {
    let lo = frame.tau_lo(delta)?;
    DelayBounds::with_width(lo, delta).ok()
}

/// The search settings of [`delay_upper_end`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeltaSearch {
    /// The smallest δ tried (s); a refutation there is reported as holding "down to" it.
    pub floor: f64,
    /// The largest δ tried (s), clipped to 2τ̄ for a centred interval.
    pub cap: f64,
    /// The bisection stops when the bracket is this narrow relative to δ.
    pub relative_tolerance: f64,
    /// The per-δ search.
    pub budget: SearchBudget,
    /// Whether per-pair patterns (the rigid leak) are searched; without them the upper end is
    /// the proven equal-constant-delay bound.
    pub per_pair: bool,
}

impl DeltaSearch {
    /// δ from 0.01 s up to 1000 s, to 0.5 %.
    pub const DEFAULT: Self = Self {
        floor: 0.01,
        cap: 1000.0,
        relative_tolerance: 5e-3,
        budget: SearchBudget { tau_grid: 17, sweeps: 0 },
        per_pair: true,
    };

    /// Equal constant delays only: the proven equal-constant-delay bound on δ.
    pub const EQUAL_DELAYS: Self = Self { per_pair: false, ..Self::DEFAULT };
}

/// The proven upper end in δ at one gain, rate and placement.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum DeltaUpper {
    /// An obstruction at `delta`: no bound `J(t) ≤ c e^{−2βt} J(0)` holds near the formation
    /// on that interval.
    Refuted {
        /// The δ of the obstruction (s).
        delta: f64,
        /// The largest δ below it at which the search found none (s); `None` when the
        /// obstruction holds already at the search floor.
        clear_below: Option<f64>,
        /// The rigid rotation at that interval decays slower than β (L2): unequal delays make
        /// it visible for every δ > 0, so the truth is no interval at all.
        rigid_slower_than_beta: bool,
        /// The pattern and its proof.
        obstruction: Obstruction,
    },
    /// No obstruction found up to δ = `searched_up_to` (s): nothing proven from above.
    NotFound {
        /// The largest δ searched (s).
        searched_up_to: f64,
    },
}

impl DeltaUpper {
    /// The δ of the obstruction, if any.
    pub fn delta(&self) -> Option<f64> {
        match self {
            Self::Refuted { delta, .. } => Some(*delta),
            Self::NotFound { .. } => None,
        }
    }
}

/// An obstruction refuting β at width δ, the cheap kinds first (equal delays, then the rigid
/// leak); `None` if neither is proven.
fn refuting_at(
    formation: &Formation,
    gain: f64,
    beta: f64,
    bounds: DelayBounds,
    search: DeltaSearch,
) -> Option<Obstruction> {
    let sigma = beta.max(1e-6);
    if let Some(o) = equal_delay_obstruction(formation, gain, bounds, sigma, search.budget).filter(|o| o.refutes(beta))
    {
        return Some(o);
    }
    search.per_pair.then(|| leak_obstruction(formation, gain, bounds, sigma)).flatten().filter(|o| o.refutes(beta))
}

/// The smallest δ (on the bisection's grid) at which a constant pattern is an obstruction for
/// β at gain K: doubling from the floor until one is found, then bisection to the tolerance.
pub fn delay_upper_end(
    formation: &Formation,
    gain: f64,
    beta: f64,
    frame: DelayFrame,
    search: DeltaSearch,
) -> Result<DeltaUpper> {
    check_inputs(gain, beta)?;
    let cap = match frame {
        DelayFrame::TauMean(mean) => search.cap.min(2.0 * mean),
        DelayFrame::TauLo(_) => search.cap,
    };
    if !(search.floor > 0.0 && search.floor <= cap) {
        return Err(LinearError::Parameter {
            what: "delta search",
            why: format!(
                "the smallest δ searched, {} s, is above the widest interval searched, {} s (at most 2τ̄ for delays centred on τ̄)",
                pfc_models::error::num(search.floor),
                pfc_models::error::num(cap)
            ),
        });
    }
    let at = |delta: f64| bounds_at(frame, delta).and_then(|b| refuting_at(formation, gain, beta, b, search));
    let (mut clear, mut refuted) = (None::<f64>, None::<(f64, Obstruction)>);
    let mut delta = search.floor;
    while refuted.is_none() {
        match at(delta) {
            Some(o) => refuted = Some((delta, o)),
            None if delta >= cap => return Ok(DeltaUpper::NotFound { searched_up_to: cap }),
            None => {
                clear = Some(delta);
                delta = (2.0 * delta).min(cap);
            }
        }
    }
    let (mut hi, mut obstruction) = refuted.expect("set by the loop");
    if let Some(mut lo) = clear {
        while hi - lo > search.relative_tolerance * hi {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            match at(mid) {
                Some(o) => (hi, obstruction) = (mid, o),
                None => lo = mid,
            }
        }
        clear = Some(lo);
    }
    let bounds = DelayBounds::new(obstruction.tau_lo, obstruction.tau_hi)?;
    let a = formation.n() as f64 * gain;
    let rigid_slower_than_beta = rigid_root(a, bounds.lo(), bounds.hi(), beta).is_some_and(|s| s.re > -beta);
    Ok(DeltaUpper::Refuted { delta: hi, clear_below: clear, rigid_slower_than_beta, obstruction })
}

/// The proven upper end in β at one gain on one interval: every β above
/// `obstruction.refutes_above()` is refuted.
pub fn rate_upper_end(
    formation: &Formation,
    gain: f64,
    bounds: DelayBounds,
    budget: SearchBudget,
) -> Result<Option<Obstruction>> {
    check_inputs(gain, 0.0)?;
    let sigma = depth(formation.n() as f64 * gain, bounds.hi());
    Ok(obstructions(formation, gain, bounds, sigma, budget)?.into_iter().next())
}

/// How far left of the imaginary axis to look for roots: a few times the slower of 1/τ_hi and
/// the gain, so that `e^{στ_hi}` stays moderate.
fn depth(a: f64, tau_hi: f64) -> f64 {
    (3.0 / tau_hi.max(1e-9)).min(2.0 * a).max(1e-6)
}

fn check_inputs(gain: f64, beta: f64) -> Result<()> {
    if !(gain.is_finite() && gain > 0.0) {
        return Err(LinearError::Gain(gain));
    }
    if !(beta.is_finite() && beta >= 0.0) {
        return Err(LinearError::DecayRate(beta));
    }
    Ok(())
}

/// One piece of a proof over all gains `a = NK ∈ (0, ∞)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum CoverPiece {
    /// For every `a ∈ (0, a_max]` the shape function with every delay at τ has a real root in
    /// `(−x0, 0)`: `f(0) = a > 0 > −x0 + a h(−x0) ≥ f(−x0)` (intermediate values).
    SmallGains {
        /// The largest a covered (1/s).
        a_max: f64,
        /// The left end of the root's interval (1/s).
        x0: f64,
        /// The common delay (s).
        tau: f64,
    },
    /// For every `a` in `[a_lo, a_hi]` the shape function at τ has a root in the disc.
    Gains {
        /// The smallest a covered (1/s).
        a_lo: f64,
        /// The largest a covered (1/s).
        a_hi: f64,
        /// The common delay (s).
        tau: f64,
        /// The disc.
        root: RootDisc,
    },
    /// For every `ε = 1/a` in `[0, eps_hi]` (every `a ≥ 1/eps_hi`, and the limit a → ∞) the
    /// function `ε s + h(s)` has a root in the disc.
    LargeGains {
        /// The largest ε covered (s).
        eps_hi: f64,
        /// The common delay (s).
        tau: f64,
        /// The disc.
        root: RootDisc,
    },
}

/// A proof that for every gain K > 0 (every a = NK > 0) some equal delay in `[τ_lo, τ_hi]`
/// gives a shape root with real part above `−bound`: no gain makes (6) reach any β ≥ `bound`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainCover {
    /// τ_lo (s).
    pub tau_lo: f64,
    /// τ_hi (s).
    pub tau_hi: f64,
    /// The rate no gain reaches (1/s).
    pub bound: f64,
    /// The pieces, in increasing a; the last holds a → ∞.
    pub pieces: Vec<CoverPiece>,
}

/// The supremum over gains of the best rate `−max_τ Re s(a, τ)` in floating point on a log grid
/// of a (and the limit a → ∞): the estimate that [`cover_all_gains`] then proves from above.
pub fn best_rate_over_gains(bounds: DelayBounds) -> f64 {
    let (lo, hi) = (bounds.lo(), bounds.hi());
    let taus: Vec<f64> = (0..9).map(|k| lo + (hi - lo) * k as f64 / 8.0).collect();
    let best_at = |a: f64| -> f64 {
        taus.iter()
            .filter_map(|&t| roots_right_of(&ExpSum::shape(t, lo, hi), a, depth(a, hi)).first().map(|s| s.re))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let mut rate: f64 = 0.0;
    for k in 0..=60 {
        let a = 1e-5 * 10f64.powf(k as f64 / 10.0);
        let best = best_at(a);
        if best.is_finite() {
            rate = rate.max(-best);
        }
    }
    rate
}

/// Proves that every gain leaves a shape root right of `−bound` (pieces in increasing a:
/// intermediate values for small a, interval discs in a, interval discs in ε = 1/a up to the
/// limit). `None` if some range of gains could not be covered.
pub fn cover_all_gains(bounds: DelayBounds, bound: f64) -> Option<GainCover> {
    let (lo, hi) = (bounds.lo(), bounds.hi());
    if !(bound.is_finite() && bound > 0.0) || hi <= 0.0 {
        return None;
    }
    let mut pieces = Vec::new();
    let small = small_gain_piece(lo, hi, bound)?;
    let mut a = match small {
        CoverPiece::SmallGains { a_max, .. } => a_max,
        _ => unreachable!("small_gain_piece returns SmallGains"),
    };
    pieces.push(small);
    if a.is_infinite() {
        return Some(GainCover { tau_lo: lo, tau_hi: hi, bound, pieces });
    }
    for _ in 0..2000 {
        if let Some(tail) = large_gain_piece(lo, hi, bound, a) {
            pieces.push(tail);
            return Some(GainCover { tau_lo: lo, tau_hi: hi, bound, pieces });
        }
        let mut step = 2.0;
        let piece = loop {
            if let Some(p) = gain_piece(lo, hi, bound, a, a * step) {
                break p;
            }
            step = 1.0 + (step - 1.0) / 4.0;
            if step < 1.0 + 1e-6 {
                return None;
            }
        };
        a = match piece {
            CoverPiece::Gains { a_hi, .. } => a_hi,
            _ => unreachable!("gain_piece returns Gains"),
        };
        pieces.push(piece);
    }
    None
}

/// The equal delay whose shape root is rightmost at gain a (floating point), with the root.
fn worst_tau(lo: f64, hi: f64, form: GainForm, p: f64) -> Option<(f64, Complex<f64>)> {
    let grid = (0..17).map(|k| lo + (hi - lo) * k as f64 / 16.0);
    grid.filter_map(|t| {
        let h = ExpSum::shape(t, lo, hi);
        let a = match form {
            GainForm::Gain => p,
            GainForm::InverseGain => 1.0 / p.max(1e-300),
        };
        let start = roots_right_of(&h, a.min(1e6), depth(a.min(1e6), hi)).into_iter().next()?;
        newton(&h, form, p, start).map(|s| (t, s))
    })
    .max_by(|x, y| x.1.re.total_cmp(&y.1.re))
}

fn small_gain_piece(lo: f64, hi: f64, bound: f64) -> Option<CoverPiece> {
    // h_τ(−x0) = 1 + e^{x0 τ} − m(−x0) is smallest at τ = τ_lo.
    let x0 = bound;
    let h = ExpSum::shape(lo, lo, hi).real_ball(-x0);
    let h_upper = h.mid.re + h.rad;
    if h_upper <= 0.0 {
        return Some(CoverPiece::SmallGains { a_max: f64::INFINITY, x0, tau: lo });
    }
    let mut a_max = x0 / h_upper * (1.0 - 1e-9);
    // −x0 + a_max h(−x0) < 0, checked in ball arithmetic
    while (CBall::real(-x0) + CBall::real(a_max) * h).re_upper() >= 0.0 {
        a_max *= 1.0 - 1e-6;
    }
    Some(CoverPiece::SmallGains { a_max, x0, tau: lo })
}

fn gain_piece(lo: f64, hi: f64, bound: f64, a_lo: f64, a_hi: f64) -> Option<CoverPiece> {
    let (tau, guess) = worst_tau(lo, hi, GainForm::Gain, 0.5 * (a_lo + a_hi))?;
    let h = ExpSum::shape(tau, lo, hi);
    let p = interval_ball(a_lo, a_hi);
    let root = enclose(&h, GainForm::Gain, p, guess, 0.5 * bound)?;
    (root.right_of(-bound) && root.excludes_zero()).then_some(CoverPiece::Gains { a_lo, a_hi, tau, root })
}

fn large_gain_piece(lo: f64, hi: f64, bound: f64, a_from: f64) -> Option<CoverPiece> {
    let eps_hi = (1.0 / a_from) * (1.0 + 8.0 * f64::EPSILON);
    let (tau, guess) = worst_tau(lo, hi, GainForm::InverseGain, 0.5 * eps_hi)?;
    let h = ExpSum::shape(tau, lo, hi);
    let p = interval_ball(0.0, eps_hi);
    let root = enclose(&h, GainForm::InverseGain, p, guess, 0.5 * bound)?;
    (root.right_of(-bound) && root.excludes_zero()).then_some(CoverPiece::LargeGains { eps_hi, tau, root })
}

/// Re-checks every piece of a cover from its stored numbers (independently of how it was
/// built) and that the pieces leave no gain out: `Err` names the first failure.
pub fn check_cover(cover: &GainCover) -> std::result::Result<(), String> {
    let (lo, hi, bound) = (cover.tau_lo, cover.tau_hi, cover.bound);
    let mut covered_to = 0.0_f64;
    for (k, piece) in cover.pieces.iter().enumerate() {
        let ok = match piece {
            CoverPiece::SmallGains { a_max, x0, tau } => {
                let h = ExpSum::shape(*tau, lo, hi).real_ball(-x0);
                let f_at = if a_max.is_infinite() {
                    h.re_upper() <= 0.0
                } else {
                    (CBall::real(-x0) + CBall::real(*a_max) * h).re_upper() < 0.0
                };
                let fine = f_at && *x0 > 0.0 && *x0 <= bound && (*tau >= lo && *tau <= hi) && covered_to == 0.0;
                covered_to = *a_max;
                fine
            }
            CoverPiece::Gains { a_lo, a_hi, tau, root } => {
                let h = ExpSum::shape(*tau, lo, hi);
                let fine = *a_lo <= covered_to
                    && *tau >= lo
                    && *tau <= hi
                    && root.right_of(-bound)
                    && root.excludes_zero()
                    && check_disc(
                        &h,
                        GainForm::Gain,
                        interval_ball(*a_lo, *a_hi),
                        Complex::new(root.re, root.im),
                        root.radius,
                    )
                    .is_some();
                covered_to = covered_to.max(*a_hi);
                fine
            }
            CoverPiece::LargeGains { eps_hi, tau, root } => {
                let h = ExpSum::shape(*tau, lo, hi);
                let fine = eps_hi * covered_to * (1.0 - 4.0 * f64::EPSILON) >= 1.0
                    && *tau >= lo
                    && *tau <= hi
                    && root.right_of(-bound)
                    && root.excludes_zero()
                    && check_disc(
                        &h,
                        GainForm::InverseGain,
                        interval_ball(0.0, *eps_hi),
                        Complex::new(root.re, root.im),
                        root.radius,
                    )
                    .is_some();
                covered_to = f64::INFINITY;
                fine
            }
        };
        if !ok {
            return Err(format!("piece {} of the cover does not check: {piece:?}", k + 1));
        }
    }
    if covered_to.is_infinite() {
        Ok(())
    } else {
        Err(format!("the cover stops at a = {covered_to}: larger gains are not covered"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Example 1's design target: β = 0.01 on 120–180 s is reached by no gain (every K leaves
    /// a shape root right of −0.0065 with every delay at some τ in the interval), and the
    /// cover re-checks.
    #[test]
    fn no_gain_reaches_beta_0_01_on_120_to_180_seconds() {
        let bounds = DelayBounds::new(120.0, 180.0).unwrap();
        let best = best_rate_over_gains(bounds);
        assert!(best > 0.005 && best < 0.0065, "{best}");
        let cover = cover_all_gains(bounds, best * 1.05).expect("a cover");
        check_cover(&cover).unwrap();
        assert!(cover.bound < 0.01);
        assert!(matches!(cover.pieces.last(), Some(CoverPiece::LargeGains { .. })));
    }

    /// A planted error: a cover whose bound is lowered below what its discs prove, or with a
    /// piece removed, fails the check.
    #[test]
    fn a_tampered_cover_fails_its_check() {
        let bounds = DelayBounds::new(120.0, 180.0).unwrap();
        let cover = cover_all_gains(bounds, 0.0068).expect("a cover");
        let mut lowered = cover.clone();
        lowered.bound = 0.004;
        assert!(check_cover(&lowered).is_err());
        let mut gap = cover.clone();
        if gap.pieces.len() > 2 {
            gap.pieces.remove(1);
            assert!(check_cover(&gap).is_err());
        }
    }

    /// δ's upper end at τ̄ = 150 s for N = 4, K = 5e-3, β = 0.01: already at the floor (the
    /// rigid rotation decays slower than β); at τ_lo = 0 near the constant-delay ceiling 69 s.
    #[test]
    fn the_delta_upper_end_is_tiny_at_a_long_mean_delay_and_the_ceiling_near_zero() {
        let f = Formation::circle(4, 6.0).unwrap();
        let long = delay_upper_end(&f, 5e-3, 0.01, DelayFrame::TauMean(150.0), DeltaSearch::DEFAULT).unwrap();
        assert!(
            matches!(long, DeltaUpper::Refuted { clear_below: None, rigid_slower_than_beta: true, .. }),
            "{long:?}"
        );
        let near = delay_upper_end(&f, 5e-3, 0.01, DelayFrame::TauLo(0.0), DeltaSearch::DEFAULT).unwrap();
        let delta = near.delta().unwrap();
        assert!((delta - 69.0).abs() < 1.0, "{near:?}");
    }
}
