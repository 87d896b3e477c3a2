//! Obstructions: constant delay patterns whose linearised loop has a proven root that J sees
//! and a start at rest excites (docs/limits.md, Propositions S and L), and the search for them
//! at one gain and one delay interval.
//!
//! Two kinds of pattern are searched:
//!
//! - **Equal delays** τ ∈ [τ_lo, τ_hi]: the shape function (L1) of [`crate::linear::scalar`]. Its
//!   roots are seen by J and excited from rest for every τ (f(0) = a ≠ 0). The worst τ is not
//!   always an end: a grid over the interval is refined by golden-section search.
//! - **Per-pair delays**: the relative matrix Δ̂ of (L7), roots proven by
//!   [`crate::linear::eigen::prove_leak`]. They start from the rigid rotation root of (L2), which no
//!   pattern with equal delays lets J see, in two-level patterns (pairs at either end), and are
//!   then improved pair by pair over the ends and interior values.

use crate::linear::eigen::{prove_leak, refine, LeakEvidence, RootDisc};
use crate::linear::error::{LinearError, Result};
use crate::linear::model::{LinearisedLoop, PairDelays};
use crate::linear::scalar::{enclose, roots_right_of, ExpSum, GainForm};
use crate::linear::CBall;
use nalgebra::Complex;
use pfc_models::{DelayBounds, Formation};
use serde::Serialize;

/// The constant delay pattern of an obstruction.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ObstructionPattern {
    /// Every pair at the delay τ (s).
    Equal {
        /// τ (s).
        tau: f64,
    },
    /// One delay per ordered pair, in the order of (9) (s).
    PerPair {
        /// The delays (s).
        taus: Vec<f64>,
    },
}

impl ObstructionPattern {
    /// The delays of every pair, in the order of (9), for N agents.
    pub fn taus(&self, n: usize) -> Vec<f64> {
        match self {
            Self::Equal { tau } => vec![*tau; n * (n - 1)],
            Self::PerPair { taus } => taus.clone(),
        }
    }
}

/// The proof that the pattern's root is seen and excited.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RootProof {
    /// A root of the shape function (L1), enclosed (Proposition S: seen and excited for every
    /// shape start, since f(0) = a ≠ 0).
    Shape {
        /// The root's disc.
        root: RootDisc,
    },
    /// A simple root of Δ̂ with a shape component and `wᵀΔ̂(0) ≠ 0` (Proposition L).
    Leak(LeakEvidence),
}

impl RootProof {
    /// The root's disc.
    pub fn root(&self) -> RootDisc {
        match self {
            Self::Shape { root } => *root,
            Self::Leak(leak) => leak.root,
        }
    }
}

/// A constant delay pattern in `[τ_lo, τ_hi]` whose proven root breaks β-decay of J for every
/// `β > −Re s` (docs/limits.md, Theorem U).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Obstruction {
    /// The gain K (1/s).
    pub gain: f64,
    /// τ_lo (s), as the predictor uses it.
    pub tau_lo: f64,
    /// τ_hi (s), as the predictor uses it.
    pub tau_hi: f64,
    /// The delays.
    pub pattern: ObstructionPattern,
    /// The root and its proof.
    pub proof: RootProof,
}

impl Obstruction {
    /// The root's disc.
    pub fn root(&self) -> RootDisc {
        self.proof.root()
    }

    /// Every β strictly above this is refuted: `−(smallest real part of the disc)`.
    pub fn refutes_above(&self) -> f64 {
        -self.root().re_lower()
    }

    /// Whether the root lies right of −β, i.e. the obstruction refutes β.
    pub fn refutes(&self, beta: f64) -> bool {
        self.root().right_of(-beta)
    }
}

/// How much the per-pair search may spend.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchBudget {
    /// Grid points of the equal-delay scan over [τ_lo, τ_hi] (≥ 2).
    pub tau_grid: usize,
    /// Sweeps of the pair-by-pair improvement (0: none).
    pub sweeps: usize,
}

impl SearchBudget {
    /// The defaults: 17 delays in the scan, one sweep of pair-by-pair improvement.
    pub const DEFAULT: Self = Self { tau_grid: 17, sweeps: 1 };
}

/// The rightmost root of the shape function (L1) at τ right of `−sigma` (floating point).
fn shape_root(a: f64, tau: f64, lo: f64, hi: f64, sigma: f64) -> Option<Complex<f64>> {
    roots_right_of(&ExpSum::shape(tau, lo, hi), a, sigma).into_iter().next()
}

/// The rightmost non-zero root of the rigid-mode function (L2) right of `−sigma`.
pub fn rigid_root(a: f64, lo: f64, hi: f64, sigma: f64) -> Option<Complex<f64>> {
    roots_right_of(&ExpSum::rigid(lo, hi), a, sigma).into_iter().next()
}

/// The equal-delay shape root, enclosed: the rightmost root over a grid of τ, refined by
/// golden-section search on the real part.
pub fn equal_delay_obstruction(
    formation: &Formation,
    gain: f64,
    bounds: DelayBounds,
    sigma: f64,
    budget: SearchBudget,
) -> Option<Obstruction> {
    let a = formation.n() as f64 * gain;
    let (lo, hi) = (bounds.lo(), bounds.hi());
    let points = budget.tau_grid.max(2);
    let grid: Vec<f64> = (0..points).map(|k| lo + (hi - lo) * k as f64 / (points - 1) as f64).collect();
    let re_at = |tau: f64| shape_root(a, tau, lo, hi, sigma).map_or(f64::NEG_INFINITY, |s| s.re);
    let values: Vec<f64> = grid.iter().map(|&t| re_at(t)).collect();
    let (best, _) = values.iter().enumerate().max_by(|x, y| x.1.total_cmp(y.1))?;
    let tau = if hi > lo {
        golden_section_max(
            &re_at,
            grid[best.saturating_sub(1)],
            grid[(best + 1).min(points - 1)],
            values[best],
            grid[best],
        )
    } else {
        lo
    };
    let s = shape_root(a, tau, lo, hi, sigma)?;
    let root = enclose(&ExpSum::shape(tau, lo, hi), GainForm::Gain, CBall::real(a), s, 1e-3 * s.norm().max(1e-9))?;
    root.excludes_zero().then_some(Obstruction {
        gain,
        tau_lo: lo,
        tau_hi: hi,
        pattern: ObstructionPattern::Equal { tau },
        proof: RootProof::Shape { root },
    })
}

/// The argmax of `f` on `[a, b]` by golden-section search (20 steps), never worse than the
/// grid's best `(value, at)`.
fn golden_section_max(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64, value: f64, at: f64) -> f64 {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - ratio * (b - a), a + ratio * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..20 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - ratio * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + ratio * (b - a);
            fd = f(d);
        }
    }
    let (x, fx) = if fc > fd { (c, fc) } else { (d, fd) };
    if fx > value {
        x
    } else {
        at
    }
}

/// Two-level patterns (every pair at τ_lo or τ_hi) that break the symmetry of equal delays:
/// by pair parity, by receiving agent, by sending agent, and one seeded mix.
fn two_level_patterns(n: usize, lo: f64, hi: f64) -> Vec<Vec<f64>> {
    let pick = |hi_if: &dyn Fn(usize, usize, usize) -> bool| -> Vec<f64> {
        let mut taus = Vec::with_capacity(n * (n - 1));
        for i in 0..n {
            for j in (0..n).filter(|&j| j != i) {
                taus.push(if hi_if(taus.len(), j, i) { hi } else { lo });
            }
        }
        taus
    };
    vec![
        pick(&|a, _, _| a % 2 == 1),
        pick(&|_, _, i| i % 2 == 1),
        pick(&|_, j, _| j % 2 == 1),
        pick(&|a, _, _| pfc_models::rng::unit_hash(17, a as u64, 0) < 0.5),
    ]
}

/// The rigid rotation root leaking into J through unequal delays: the best proven root over
/// the two-level patterns, started from the rigid root of (L2).
pub fn leak_obstruction(formation: &Formation, gain: f64, bounds: DelayBounds, sigma: f64) -> Option<Obstruction> {
    let (lo, hi) = (bounds.lo(), bounds.hi());
    if hi <= lo {
        return None;
    }
    let a = formation.n() as f64 * gain;
    let guess = rigid_root(a, lo, hi, sigma)?;
    two_level_patterns(formation.n(), lo, hi)
        .into_iter()
        .filter_map(|taus| per_pair_obstruction(formation, gain, bounds, taus, guess))
        .max_by(|x, y| x.root().re_lower().total_cmp(&y.root().re_lower()))
}

/// The proven root of a per-pair pattern near `guess`, as an obstruction.
pub fn per_pair_obstruction(
    formation: &Formation,
    gain: f64,
    bounds: DelayBounds,
    taus: Vec<f64>,
    guess: Complex<f64>,
) -> Option<Obstruction> {
    let delays = PairDelays::new(formation.n(), taus.clone()).ok()?;
    let loop_ = LinearisedLoop::new(formation, gain, bounds, delays).ok()?;
    let leak = prove_leak(&loop_, guess)?;
    Some(Obstruction {
        gain,
        tau_lo: bounds.lo(),
        tau_hi: bounds.hi(),
        pattern: ObstructionPattern::PerPair { taus },
        proof: RootProof::Leak(leak),
    })
}

/// Pair-by-pair improvement of a per-pair obstruction: each pair tried at τ_lo, τ_hi and the
/// interior quartiles, the root tracked by Newton's method, a change kept when the root moves
/// right; the result proven again (the input is returned if nothing better is proven).
pub fn improve(formation: &Formation, start: Obstruction, sweeps: usize) -> Obstruction {
    let ObstructionPattern::PerPair { taus } = &start.pattern else { return start };
    let Ok(bounds) = DelayBounds::new(start.tau_lo, start.tau_hi) else { return start };
    let (lo, hi) = (bounds.lo(), bounds.hi());
    let candidates = [lo, hi, lo + 0.25 * (hi - lo), lo + 0.5 * (hi - lo), lo + 0.75 * (hi - lo)];
    let mut taus = taus.clone();
    let root = start.root();
    let mut s = Complex::new(root.re, root.im);
    let track = |taus: &[f64], from: Complex<f64>| -> Option<Complex<f64>> {
        let delays = PairDelays::new(formation.n(), taus.to_vec()).ok()?;
        let loop_ = LinearisedLoop::new(formation, start.gain, bounds, delays).ok()?;
        refine(&loop_, from).map(|(s, _, _)| s).filter(|t| (t - from).norm() < 0.1 * from.norm())
    };
    for _ in 0..sweeps {
        for pair in 0..taus.len() {
            let current = taus[pair];
            for &value in candidates.iter().filter(|&&v| v != current) {
                taus[pair] = value;
                match track(&taus, s) {
                    Some(t) if t.re > s.re => s = t,
                    _ => taus[pair] = current,
                }
                if taus[pair] != current {
                    break;
                }
            }
        }
    }
    per_pair_obstruction(formation, start.gain, bounds, taus, s)
        .filter(|better| better.root().re_lower() > start.root().re_lower())
        .unwrap_or(start)
}

/// Every obstruction the search proves at one gain and interval, rightmost root first:
/// the equal-delay shape root, the rigid leak, and the leak improved pair by pair.
pub fn obstructions(
    formation: &Formation,
    gain: f64,
    bounds: DelayBounds,
    sigma: f64,
    budget: SearchBudget,
) -> Result<Vec<Obstruction>> {
    if !(gain.is_finite() && gain > 0.0) {
        return Err(LinearError::Gain(gain));
    }
    if !(sigma.is_finite() && sigma > 0.0) {
        return Err(LinearError::Parameter { what: "search depth sigma", why: format!("must be > 0, got {sigma}") });
    }
    let mut found: Vec<Obstruction> =
        equal_delay_obstruction(formation, gain, bounds, sigma, budget).into_iter().collect();
    if let Some(leak) = leak_obstruction(formation, gain, bounds, sigma) {
        found.push(improve(formation, leak, budget.sweeps));
    }
    found.sort_by(|x, y| y.root().re_lower().total_cmp(&x.root().re_lower()));
    Ok(found)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Formation {
        Formation::circle(4, 6.0).unwrap()
    }

    /// At τ̄ = 150 s (δ = 20 s) the rigid rotation of K = 5e-3, N = 4 decays at 4.6e-3 < β:
    /// the leak is proven right of −0.01 while the equal-delay shape roots are faster.
    #[test]
    fn at_a_long_mean_delay_the_rigid_leak_is_the_binding_obstruction() {
        let b = DelayBounds::new(140.0, 160.0).unwrap();
        let found = obstructions(&square(), 5e-3, b, 0.05, SearchBudget::DEFAULT).unwrap();
        let best = &found[0];
        assert!(matches!(best.pattern, ObstructionPattern::PerPair { .. }), "{best:?}");
        assert!(best.refutes(0.01) && best.refutes_above() < 0.0047, "{best:?}");
        let equal = found.iter().find(|o| matches!(o.pattern, ObstructionPattern::Equal { .. })).unwrap();
        assert!(!equal.refutes(0.01), "{equal:?}");
    }

    /// On [0, 69] s the equal-delay shape root at τ = 0 is the obstruction (the constant-delay
    /// ceiling of the report); its real part is −0.01003.
    #[test]
    fn near_tau_lo_zero_the_equal_delay_shape_root_binds() {
        let b = DelayBounds::new(0.0, 69.0).unwrap();
        let found = obstructions(&square(), 5e-3, b, 0.05, SearchBudget::DEFAULT).unwrap();
        let best = &found[0];
        assert!(matches!(best.pattern, ObstructionPattern::Equal { tau } if tau < 1.0), "{best:?}");
        assert!((best.root().re + 0.010026).abs() < 1e-5, "{best:?}");
    }
}
