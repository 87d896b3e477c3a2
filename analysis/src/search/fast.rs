//! The fast search: bracket δ_max and interpolate the solver's margin t*(δ), which crosses zero
//! at δ_max; warm-start each bracket from the previous gain's δ_max; maximise δ_max(K) by
//! Brent's method on K. It reaches the printed algorithms' answer with far fewer solves.

use super::{zero_delay, DelaySearch, GainSearch, Session, Stop};
use crate::error::{AnalysisError, Result};
use crate::lmi::certificate::Certificate;
use crate::lmi::decision::{UpperEnd, UpperEvidence};
use pfc_models::error::num;
use serde::{Deserialize, Serialize};

/// The parameters of the fast search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FastParameters {
    /// Relative width of the final δ bracket: `δ_hi/δ_lo ≤ 1 + delta_tolerance`.
    pub delta_tolerance: f64,
    /// Relative width of the final K bracket.
    pub k_tolerance: f64,
    /// The smallest δ tried before declaring δ_max = 0 (as δ* of the printed algorithm).
    pub delta_floor: f64,
    /// A limit on solves per δ search.
    pub max_solves: usize,
    /// The largest δ the delay frame admits (2τ̄ when the interval is centred on τ̄): a
    /// certificate at the cap ends the search there.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delta_cap: Option<f64>,
}

impl Default for FastParameters {
    fn default() -> Self {
        Self { delta_tolerance: 1e-2, k_tolerance: 1e-2, delta_floor: 1e-6, max_solves: 60, delta_cap: None }
    }
}

impl FastParameters {
    /// Tolerances in (0, 1), `delta_floor` finite and > 0, `max_solves ≥ 2`; otherwise
    /// [`AnalysisError::SearchParameter`].
    pub fn validate(&self) -> Result<()> {
        for (what, v) in [("delta_tolerance", self.delta_tolerance), ("k_tolerance", self.k_tolerance)] {
            if !(v > 0.0 && v < 1.0) {
                return Err(AnalysisError::SearchParameter {
                    what,
                    why: format!("must lie in (0, 1), got {}", num(v)),
                });
            }
        }
        if !(self.delta_floor.is_finite() && self.delta_floor > 0.0) {
            return Err(AnalysisError::SearchParameter {
                what: "delta_floor",
                why: format!("must be finite and > 0, got {}", num(self.delta_floor)),
            });
        }
        if self.max_solves < 2 {
            return Err(AnalysisError::SearchParameter { what: "max_solves", why: "must be at least 2".into() });
        }
        Ok(())
    }
}

/// A probed point of the δ search: δ and the solver margin t*(δ), taken positive when the
/// certificate passed the rigorous check and ≤ 0 otherwise.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Probe {
    delta: f64,
    margin: f64,
}

/// The zero of the line through `(lo, t_lo)` and `(hi, t_hi)`, `t_lo > 0 ≥ t_hi`.
fn secant_root(lo: Probe, hi: Probe) -> f64 {
    lo.delta + (hi.delta - lo.delta) * lo.margin / (lo.margin - hi.margin)
}

/// The solver margin t*(δ) near its zero crossing, as two lines: it is typically kinked
/// there (the constraint that binds changes), steeper on the feasible side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MarginModel {
    /// `δ · dt*/dδ` on the feasible side of the crossing (negative).
    pub elasticity: f64,
    /// The feasible-side slope over the infeasible-side slope (clamped to [1/16, 16]).
    pub kink: f64,
}

impl MarginModel {
    /// The model seen by a search's probes: one-sided slopes from the two probes nearest the
    /// crossing on each side, the chord where a side has only one.
    fn fit(feasible: &[Probe], infeasible: &[Probe]) -> Option<Self> {
        let (lo, hi) = (*feasible.last()?, *infeasible.first()?);
        let chord = (hi.margin - lo.margin) / (hi.delta - lo.delta);
        let slope = |a: Probe, b: Probe| (b.margin - a.margin) / (b.delta - a.delta);
        let s_f = if feasible.len() >= 2 { slope(feasible[feasible.len() - 2], lo) } else { chord };
        let s_i = if infeasible.len() >= 2 { slope(hi, infeasible[1]) } else { chord };
        let (s_f, s_i) = (if s_f < 0.0 { s_f } else { chord }, if s_i < 0.0 { s_i } else { chord });
        let root = secant_root(lo, hi);
        (chord < 0.0).then(|| Self { elasticity: root * s_f, kink: (s_f / s_i).clamp(1.0 / 16.0, 16.0) })
    }
}

/// Where a δ search starts: a δ and, if known, the margin model of a neighbouring gain,
/// which predicts the crossing from a single probe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DelayGuess {
    /// The first δ (s) to probe (finite and > 0).
    pub delta: f64,
    /// The margin model of a neighbouring gain, if any.
    pub model: Option<MarginModel>,
}

/// Which end of the bracket the last probe moved (for the Illinois rule).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Side {
    Lo,
    Hi,
}

/// The state of one fast δ search.
struct DelayRun<'s, 'a, 'b> {
    session: &'s mut Session<'a, 'b>,
    k: f64,
    par: FastParameters,
    lo: Option<Probe>,
    hi: Option<Probe>,
    /// The evidence at `hi`.
    hi_evidence: Option<UpperEvidence>,
    /// Every feasible probe, by increasing δ, and every infeasible one.
    feasible: Vec<Probe>,
    infeasible: Vec<Probe>,
    certificate: Option<Certificate>,
    start: usize,
}

impl DelayRun<'_, '_, '_> {
    fn budget_left(&self) -> bool {
        self.session.solves - self.start < self.par.max_solves
    }

    /// One solve; keeps the largest feasible and the smallest infeasible δ. A solve without
    /// a margin (no primal point) counts as infeasible with margin 0 and is left out of the
    /// margin model.
    fn probe(&mut self, delta: f64) -> Result<Probe> {
        let d = self.session.decide(self.k, delta)?;
        let feasible = d.is_proven_feasible();
        let p = Probe {
            delta,
            margin: match (feasible, d.solver_margin.is_finite()) {
                (true, _) => d.solver_margin.max(f64::MIN_POSITIVE),
                (false, true) => d.solver_margin.min(0.0),
                (false, false) => 0.0,
            },
        };
        if feasible && self.lo.is_none_or(|l| delta > l.delta) {
            self.lo = Some(p);
            self.certificate = d.certificate().cloned();
        }
        if !feasible && self.hi.is_none_or(|h| delta < h.delta) {
            self.hi = Some(p);
            self.hi_evidence = d.outcome.upper_evidence();
        }
        if d.solver_margin.is_finite() {
            let side = if feasible { &mut self.feasible } else { &mut self.infeasible };
            side.push(p);
            side.sort_by(|a, b| a.delta.total_cmp(&b.delta));
        }
        Ok(p)
    }

    /// The kink of the margin seen so far, once one side of the crossing has two probes.
    fn kink(&self) -> Option<f64> {
        (self.feasible.len() >= 2 || self.infeasible.len() >= 2)
            .then(|| MarginModel::fit(&self.feasible, &self.infeasible).map(|m| m.kink))
            .flatten()
    }

    /// A point just beyond the predicted crossing `root`, on the far side from `from`, so
    /// that the probe there is expected to close the bracket.
    fn beyond(&self, root: f64, from: Probe) -> f64 {
        let offset = self.par.delta_tolerance / 3.0;
        if from.margin > 0.0 {
            root * (1.0 + offset)
        } else {
            root * (1.0 - offset)
        }
    }

    /// Probe the guess; then just beyond the crossing predicted by the line through the two
    /// probes nearest to it on the side reached so far, or by the guess's margin model after
    /// one probe, or else by a factor 1.1, squared at each step (which also bounds the
    /// predicted steps, by at least 1.5), until δ_max is bracketed. `Some(stop)` if it cannot be.
    fn bracket(&mut self, guess: DelayGuess) -> Result<Option<Stop>> {
        let floor = self.par.delta_floor;
        let cap = self.par.delta_cap.unwrap_or(f64::INFINITY);
        let mut delta = guess.delta.max(floor).min(cap);
        let mut factor = 1.1f64;
        while self.lo.is_none() || self.hi.is_none() {
            if !self.budget_left() {
                return Ok(Some(if self.lo.is_some() { Stop::IterationLimit } else { Stop::StartNotProven }));
            }
            let p = self.probe(delta)?;
            if p.margin <= 0.0 && delta <= floor {
                return Ok(Some(Stop::StartNotProven));
            }
            if p.margin > 0.0 && delta >= cap {
                return Ok(Some(Stop::Converged));
            }
            let (side, nearest) = if p.margin > 0.0 {
                (&self.feasible, self.feasible.iter().rev().take(2).copied().collect::<Vec<_>>())
            } else {
                (&self.infeasible, self.infeasible.iter().take(2).copied().collect::<Vec<_>>())
            };
            let predicted = match (side.len(), guess.model) {
                (2.., _) => Some(secant_root(nearest[0], nearest[1])).filter(|r| r.is_finite() && *r > 0.0),
                (_, Some(m)) => {
                    let elasticity = if p.margin > 0.0 { m.elasticity } else { m.elasticity / m.kink };
                    Some(delta * (1.0 - p.margin / elasticity))
                }
                _ => None,
            };
            delta = match predicted {
                Some(root) => self.beyond(root, p).clamp(delta / factor.max(1.5), delta * factor.max(1.5)),
                None if p.margin > 0.0 => delta * factor,
                None => delta / factor,
            }
            .max(floor)
            .min(cap);
            factor = (factor * factor).min(1e3);
        }
        Ok(None)
    }

    /// Illinois-type regula falsi on t*(δ): probe just beyond the root of the chord, with
    /// the infeasible margin weighted by the kink (as seen by this search's probes once a
    /// side has two, else the guess's), on the side opposite to the last move, so that two
    /// good probes close the bracket; when the same end moved twice in a row, halve the stale
    /// end's weight. Stops when `hi/lo ≤ 1 + delta_tolerance`.
    fn refine(&mut self, model: Option<MarginModel>) -> Result<Stop> {
        let tol = self.par.delta_tolerance;
        let mut last: Option<Side> = None;
        let (mut lo_weight, mut hi_weight) = (1.0, 1.0);
        while let (Some(l), Some(h)) = (self.lo, self.hi) {
            let kink = self.kink().or(model.map(|m| m.kink)).unwrap_or(1.0);
            if h.delta <= l.delta * (1.0 + tol) {
                return Ok(Stop::Converged);
            }
            if !self.budget_left() {
                return Ok(Stop::IterationLimit);
            }
            let weighted_lo = Probe { margin: l.margin * lo_weight, ..l };
            let weighted_hi = Probe { margin: h.margin * hi_weight * kink, ..h };
            let root = secant_root(weighted_lo, weighted_hi);
            let toward = if last == Some(Side::Hi) { h } else { l };
            let (min, max) = (l.delta * (1.0 + tol / 4.0), h.delta / (1.0 + tol / 4.0));
            let next = if min < max { self.beyond(root, toward).clamp(min, max) } else { (l.delta * h.delta).sqrt() };
            let side = if self.probe(next)?.margin > 0.0 { Side::Lo } else { Side::Hi };
            (lo_weight, hi_weight) = match (last == Some(side), side) {
                (true, Side::Lo) => (1.0, hi_weight / 2.0),
                (true, Side::Hi) => (lo_weight / 2.0, 1.0),
                (false, _) => (1.0, 1.0),
            };
            last = Some(side);
        }
        Ok(Stop::Converged)
    }
}

/// The fast δ search for one K: bracket δ_max from a guess (e.g. from neighbouring gains),
/// then close the bracket `[lo, hi)` (lo certified feasible, hi not) around the zero of the
/// solver margin t*(δ) until `hi/lo ≤ 1 + delta_tolerance`.
pub fn max_delay_fast(session: &mut Session, k: f64, guess: DelayGuess, par: &FastParameters) -> Result<DelaySearch> {
    par.validate()?;
    if !(guess.delta.is_finite() && guess.delta > 0.0) {
        return Err(AnalysisError::SearchParameter {
            what: "guess",
            why: format!("must be finite and > 0, got {}", num(guess.delta)),
        });
    }
    let start = session.solves;
    let mut run = DelayRun {
        session,
        k,
        par: *par,
        lo: None,
        hi: None,
        hi_evidence: None,
        feasible: Vec::new(),
        infeasible: Vec::new(),
        certificate: None,
        start,
    };
    let stop = match run.bracket(guess)? {
        Some(stop) => stop,
        None => run.refine(guess.model)?,
    };
    let solves = run.session.solves - start;
    let model = MarginModel::fit(&run.feasible, &run.infeasible);
    let estimate = run.lo.zip(run.hi).map(|(l, h)| {
        let kink = model.map_or(1.0, |m| m.kink);
        secant_root(l, Probe { margin: h.margin * kink, ..h })
    });
    Ok(DelaySearch {
        k,
        delta_max: run.lo.map_or(0.0, |p| p.delta),
        upper_end: run.hi.zip(run.hi_evidence).map(|(p, evidence)| UpperEnd { delta: p.delta, evidence }),
        delta_estimate: estimate,
        margin_model: model,
        certificate: run.certificate,
        solves,
        iterations: solves,
        stop,
    })
}

/// The value a K search compares: the margin-interpolated crossing when bracketed.
fn delay_value(d: &DelaySearch) -> f64 {
    d.delta_estimate.unwrap_or(d.delta_max)
}

/// The fast K search: maximise δ_max(K) over K > β/N by bracketing and Brent's method on
/// κ = KN/β, each δ_max warm-started from the nearest gain already evaluated; the first one
/// starts from δ = 1/(NK) (one nondimensional time unit). Needs β > 0: with β = 0 the LMI is
/// invariant under (K, δ) ↦ (λK, δ/λ), so δ_max(K) ∝ 1/K has no maximum.
pub fn algorithm2_fast(session: &mut Session, n: usize, beta: f64, par: &FastParameters) -> Result<GainSearch> {
    par.validate()?;
    if !(beta.is_finite() && beta > 0.0) {
        return Err(AnalysisError::SearchParameter {
            what: "beta",
            why: format!(
                "the gain search needs beta > 0, got {}: at beta = 0, delta_max(K) is proportional to 1/K and has no maximum",
                num(beta)
            ),
        });
    }
    let start = session.solves;
    let mut gains = GainEvaluator { n, beta, par: *par, evaluated: Vec::new() };
    let stop = match gains.bracket(session)? {
        Some(bracket) => {
            gains.brent(session, bracket)?;
            Stop::Converged
        }
        None => Stop::IterationLimit,
    };
    let best = gains.best();
    let curve = gains.evaluated.iter().map(|(d, _)| (d.k, d.delta_max)).collect();
    let iterations = gains.evaluated.len();
    Ok(GainSearch { k: best.k, delta: best, curve, solves: session.solves - start, iterations, stop })
}

/// The K points of a fast gain search, in the variable κ = KN/β.
struct GainEvaluator {
    n: usize,
    beta: f64,
    par: FastParameters,
    /// Every δ search made, with the δ tolerance it was made to.
    evaluated: Vec<(DelaySearch, f64)>,
}

/// The δ tolerance of the points that only bracket the optimal gain: their δ_max are compared
/// once, and far apart unless they are close to the optimum (then they are refined).
const BRACKET_TOLERANCE: f64 = 0.05;

impl GainEvaluator {
    fn k_of(&self, kappa: f64) -> f64 {
        kappa * self.beta / self.n as f64
    }

    /// δ_max at κ to the given δ tolerance (cached; a coarser result is refined, starting
    /// from itself), else from the gains evaluated nearby.
    fn value(&mut self, session: &mut Session, kappa: f64, tolerance: f64) -> Result<f64> {
        let k = self.k_of(kappa);
        let cached = self.evaluated.iter().position(|(d, _)| d.k == k);
        if let Some(i) = cached.filter(|&i| self.evaluated[i].1 <= tolerance) {
            return Ok(delay_value(&self.evaluated[i].0));
        }
        let guess = match cached {
            Some(i) => {
                let (d, _) = self.evaluated.remove(i);
                match delay_value(&d) {
                    v if v > 0.0 => DelayGuess { delta: v, model: d.margin_model },
                    _ => self.guess(k),
                }
            }
            None => self.guess(k),
        };
        let d = max_delay_fast(session, k, guess, &FastParameters { delta_tolerance: tolerance, ..self.par })?;
        let v = delay_value(&d);
        self.evaluated.push((d, tolerance));
        Ok(v)
    }

    /// `δ(x) > δ(y)`, refining both to the fine tolerance when their coarse values are within
    /// the coarse tolerance of each other.
    fn greater(&mut self, session: &mut Session, x: f64, y: f64) -> Result<bool> {
        let (fx, fy) = (self.value(session, x, BRACKET_TOLERANCE)?, self.value(session, y, BRACKET_TOLERANCE)?);
        if (fx - fy).abs() > BRACKET_TOLERANCE * fx.max(fy) {
            return Ok(fx > fy);
        }
        let fine = self.par.delta_tolerance;
        Ok(self.value(session, x, fine)? > self.value(session, y, fine)?)
    }

    /// The δ_max at K interpolated (linearly in log K, or extrapolated) from the two nearest
    /// evaluated gains, with the nearest one's margin model; δ = 1/(NK) at first.
    fn guess(&self, k: f64) -> DelayGuess {
        let mut near: Vec<&DelaySearch> = self.evaluated.iter().map(|(d, _)| d).filter(|d| d.delta_max > 0.0).collect();
        near.sort_by(|a, b| (a.k / k).ln().abs().total_cmp(&(b.k / k).ln().abs()));
        let delta = match near[..] {
            [] => 1.0 / (self.n as f64 * k),
            [a] => delay_value(a),
            [a, b, ..] => {
                let s = (k / a.k).ln() / (b.k / a.k).ln();
                (delay_value(a) + s * (delay_value(b) - delay_value(a))).max(0.25 * delay_value(a))
            }
        };
        DelayGuess { delta, model: near.first().and_then(|d| d.margin_model) }
    }

    /// The best gain evaluated to the fine tolerance.
    fn best(&self) -> DelaySearch {
        self.evaluated
            .iter()
            .filter(|(_, t)| *t <= self.par.delta_tolerance)
            .map(|(d, _)| d)
            .max_by(|a, b| delay_value(a).total_cmp(&delay_value(b)))
            .cloned()
            .unwrap_or_else(|| zero_delay(self.k_of(2.0)))
    }

    /// `(a, b, c)`, a < b < c in κ, with δ(b) ≥ δ(a), δ(c): from κ = 2 and 3 upwards by
    /// golden steps, or downwards halving the distance to κ = 1 (where δ_max → 0).
    fn bracket(&mut self, session: &mut Session) -> Result<Option<(f64, f64, f64)>> {
        const GOLDEN: f64 = 1.618_033_988_749_895;
        let (mut a, mut b, mut c) = (1.5, 2.0, 3.0);
        for _ in 0..40 {
            if self.greater(session, c, b)? {
                (a, b) = (b, c);
                c = b + GOLDEN * (b - a);
            } else if self.greater(session, a, b)? {
                (c, b) = (b, a);
                a = 1.0 + (a - 1.0) / 2.0;
            } else {
                let fb = self.value(session, b, BRACKET_TOLERANCE)?;
                return Ok((fb > 0.0).then_some((a, b, c)));
            }
        }
        Ok(None)
    }

    /// Brent's method (golden section with parabolic steps; Brent, *Algorithms for
    /// Minimization without Derivatives*, 1973, ch. 5) maximising δ_max on the bracket, to a
    /// final bracket of relative width k_tolerance.
    fn brent(&mut self, session: &mut Session, (mut a, b, mut c): (f64, f64, f64)) -> Result<()> {
        const CGOLD: f64 = 0.381_966_011_250_105;
        let tol = self.par.k_tolerance / 4.0;
        let (mut x, mut w, mut v) = (b, b, b);
        let fine = self.par.delta_tolerance;
        let fb = -self.value(session, b, fine)?;
        let (mut fx, mut fw, mut fv) = (fb, fb, fb);
        let (mut d, mut e) = (0.0f64, 0.0f64);
        for _ in 0..100 {
            let xm = 0.5 * (a + c);
            let tol1 = tol * x.abs();
            let tol2 = 2.0 * tol1;
            if (x - xm).abs() <= tol2 - 0.5 * (c - a) {
                break;
            }
            let mut golden = true;
            if e.abs() > tol1 {
                let r = (x - w) * (fx - fv);
                let q = (x - v) * (fx - fw);
                let mut p = (x - v) * q - (x - w) * r;
                let mut q = 2.0 * (q - r);
                if q > 0.0 {
                    p = -p;
                }
                q = q.abs();
                let e_old = e;
                e = d;
                if p.abs() < (0.5 * q * e_old).abs() && p > q * (a - x) && p < q * (c - x) {
                    d = p / q;
                    let u = x + d;
                    if u - a < tol2 || c - u < tol2 {
                        d = tol1.copysign(xm - x);
                    }
                    golden = false;
                }
            }
            if golden {
                e = if x >= xm { a - x } else { c - x };
                d = CGOLD * e;
            }
            let u = if d.abs() >= tol1 { x + d } else { x + tol1.copysign(d) };
            let fu = -self.value(session, u, fine)?;
            if fu <= fx {
                if u >= x {
                    a = x;
                } else {
                    c = x;
                }
                (v, w, x) = (w, x, u);
                (fv, fw, fx) = (fw, fx, fu);
            } else {
                if u < x {
                    a = u;
                } else {
                    c = u;
                }
                if fu <= fw || w == x {
                    (v, w) = (w, u);
                    (fv, fw) = (fw, fu);
                } else if fu <= fv || v == x || v == w {
                    v = u;
                    fv = fu;
                }
            }
        }
        Ok(())
    }
}
