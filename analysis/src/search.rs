//! Algorithms 1 and 2 of Section 5, exactly as printed, and a faster search that reaches the
//! same answer with far fewer LMI solves. Both run on a feasibility oracle `(K, δ) ↦ Decision`
//! (one LMI solve per call), so they are testable without a solver.
//!
//! Clarabel has no warm start: every solve starts from scratch. The fast search saves solves
//! instead: it brackets δ_max and then interpolates the solver's margin t*(δ), which crosses
//! zero at δ_max; it warm-starts each bracket from the previous gain's δ_max; and it maximises
//! δ_max(K) by Brent's method on K.

use crate::certificate::Certificate;
use crate::check::Check;
use crate::error::{AnalysisError, Result};
use crate::sdp::{DualBound, DualBoundFailure};
use pfc_models::error::num;
use serde::{Deserialize, Serialize};

/// The verdict of one LMI solve at (K, δ): what was proven, and the solver's numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Decision {
    /// Proven feasible (the certificate passed the rigorous check against the theorem's
    /// matrix), proven infeasible (a rigorously checked dual bound), or neither, with why.
    pub outcome: Feasibility,
    /// The solver's optimal margin t* (nondimensional); t* > 0 claims feasibility. −∞ (null
    /// in JSON) when the solver returned no primal point.
    pub solver_margin: f64,
    /// The solver's status.
    pub status: String,
    /// The solver's iterations (0 when nothing was solved).
    pub iterations: u32,
}

/// What one LMI solve proved. Only `ProvenFeasible` and `ProvenInfeasible` are proofs;
/// "infeasible" is never said of `NotProven`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum Feasibility {
    /// The solver's multipliers, mapped to SI, passed the rigorous check.
    ProvenFeasible {
        /// The certificate, in SI units.
        certificate: Certificate,
        /// Its rigorous check.
        check: Check,
    },
    /// A dual bound (`docs/lmi-infeasibility.md`) proves that no multipliers of the solved
    /// system with every entry below `bound.radius` in magnitude (nondimensional, X1's weight
    /// normalised to 1) make every block negative definite.
    ProvenInfeasible {
        /// The proven dual bound.
        bound: DualBound,
    },
    /// Neither: see the reason.
    NotProven {
        /// Why nothing was proven.
        why: NotProvenReason,
    },
}

/// Why a solve proved neither feasibility nor infeasibility.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum NotProvenReason {
    /// δ > 2τ̄: the interval does not fit the delay frame; nothing was solved.
    OutsideFrame,
    /// The solver's margin t* > 0, but its certificate failed the rigorous check.
    CheckFailed {
        /// The failed check.
        check: Check,
    },
    /// t* ≤ 0 (or no primal point), and the dual bound was not proven.
    DualBoundNotProven {
        /// Why the bound failed.
        failure: DualBoundFailure,
    },
    /// The solver returned neither a primal point nor usable multipliers.
    NoSolution,
}

impl std::fmt::Display for NotProvenReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NotProvenReason::OutsideFrame => write!(f, "outside the delay frame (delta > 2 tau_mean)"),
            NotProvenReason::CheckFailed { .. } => {
                write!(f, "the solver claimed feasibility but its certificate failed the rigorous check")
            }
            NotProvenReason::DualBoundNotProven { failure } => write!(f, "no dual bound proven: {failure}"),
            NotProvenReason::NoSolution => write!(f, "the solver returned no usable point or multipliers"),
        }
    }
}

impl Feasibility {
    /// The evidence at a point that is not proven feasible (`None` if it is).
    pub fn upper_evidence(&self) -> Option<UpperEvidence> {
        match self {
            Feasibility::ProvenFeasible { .. } => None,
            Feasibility::ProvenInfeasible { bound } => Some(UpperEvidence::ProvenInfeasible { bound: *bound }),
            Feasibility::NotProven { why } => Some(UpperEvidence::NotProven { why: why.clone() }),
        }
    }
}

/// What is known at the upper end of a δ bracket: the first δ above the last proven feasible
/// one is either proven infeasible (with the dual bound's radius R) or not proven (why).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum UpperEvidence {
    /// Proven infeasible by a rigorously checked dual bound.
    ProvenInfeasible {
        /// The proven dual bound.
        bound: DualBound,
    },
    /// Not proven either way.
    NotProven {
        /// Why nothing was proven.
        why: NotProvenReason,
    },
}

impl UpperEvidence {
    /// Whether the upper end is proven infeasible.
    pub fn is_proven_infeasible(&self) -> bool {
        matches!(self, UpperEvidence::ProvenInfeasible { .. })
    }
}

/// The upper end of a δ bracket, with its evidence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UpperEnd {
    /// δ (s).
    pub delta: f64,
    /// What is known at δ.
    pub evidence: UpperEvidence,
}

impl Decision {
    /// The decision at a δ that does not fit the delay frame (δ > 2τ̄): nothing solved,
    /// nothing proven.
    pub fn outside_frame() -> Self {
        Self {
            outcome: Feasibility::NotProven { why: NotProvenReason::OutsideFrame },
            solver_margin: f64::NEG_INFINITY,
            status: "delta > 2 tau_mean: outside the delay frame".into(),
            iterations: 0,
        }
    }

    /// True only when the certificate passed the rigorous check.
    pub fn is_proven_feasible(&self) -> bool {
        matches!(self.outcome, Feasibility::ProvenFeasible { .. })
    }

    /// True only when a dual bound proved the LMI infeasible.
    pub fn is_proven_infeasible(&self) -> bool {
        matches!(self.outcome, Feasibility::ProvenInfeasible { .. })
    }

    /// The checked certificate, when proven feasible.
    pub fn certificate(&self) -> Option<&Certificate> {
        match &self.outcome {
            Feasibility::ProvenFeasible { certificate, .. } => Some(certificate),
            _ => None,
        }
    }

    /// The rigorous check of the primal certificate, when one was run (t* > 0).
    pub fn check(&self) -> Option<&Check> {
        match &self.outcome {
            Feasibility::ProvenFeasible { check, .. }
            | Feasibility::NotProven { why: NotProvenReason::CheckFailed { check } } => Some(check),
            _ => None,
        }
    }
}

/// One report per LMI solve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Progress {
    /// The solves so far, this one included.
    pub solves: usize,
    /// The gain K (1/s) of this solve.
    pub k: f64,
    /// The δ (s) of this solve (β (1/s) in `max_rate`).
    pub delta: f64,
    /// Proven feasible (a rigorously checked certificate).
    pub feasible: bool,
}

/// The printed algorithms or the fast search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Algorithms 1–2 as printed in Section 5.
    Printed,
    /// The fast search (bracket and margin interpolation; Brent's method on K).
    #[default]
    Fast,
}

impl std::str::FromStr for Algorithm {
    type Err = AnalysisError;

    /// `printed` or `fast`.
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "printed" => Ok(Algorithm::Printed),
            "fast" => Ok(Algorithm::Fast),
            _ => Err(AnalysisError::SearchParameter {
                what: "algorithm",
                why: format!("unknown algorithm \"{s}\"; use printed or fast"),
            }),
        }
    }
}

/// Why a search stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stop {
    /// The algorithm's own stopping rule.
    Converged,
    /// The iteration limit p_max.
    IterationLimit,
    /// Algorithm 1's start δ* (or the fast search's floor) was not proven feasible
    /// (Corollary 1 needs K > β/N): δ_max = 0. The bracket's upper end says whether that
    /// start was proven infeasible.
    StartNotProven,
}

/// The parameters of Algorithms 1–2; the defaults are the paper's (Section 6.1), except the
/// iteration limits p_max, which the paper does not give.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PrintedParameters {
    /// ΔK = 1e-3 (1/s).
    pub delta_k: f64,
    /// γK = 0.5.
    pub gamma_k: f64,
    /// Δδ = 1 s.
    pub delta_delta: f64,
    /// γδ = 0.5.
    pub gamma_delta: f64,
    /// εK = 1 (%).
    pub eps_k_percent: f64,
    /// εδ = 1 (%).
    pub eps_delta_percent: f64,
    /// K* = β/N + 1e-6: this is the 1e-6.
    pub k_start_offset: f64,
    /// δ* = 1e-6 s.
    pub delta_start: f64,
    /// p_max of Algorithm 1 (each iteration one solve); 1000.
    pub p_max_delay: usize,
    /// p_max of Algorithm 2; 25, the top of the paper's reported 15–25 iterations. It matters:
    /// Algorithm 1 returns δ on a grid of its step sizes, so near the optimum neighbouring
    /// gains tie, a tie counts as "no increase", and the K loop reverses and halves its step
    /// without ever meeting its stopping test.
    pub p_max_gain: usize,
}

impl Default for PrintedParameters {
    fn default() -> Self {
        Self {
            delta_k: 1e-3,
            gamma_k: 0.5,
            delta_delta: 1.0,
            gamma_delta: 0.5,
            eps_k_percent: 1.0,
            eps_delta_percent: 1.0,
            k_start_offset: 1e-6,
            delta_start: 1e-6,
            p_max_delay: 1000,
            p_max_gain: 25,
        }
    }
}

impl PrintedParameters {
    /// Steps and tolerances finite and > 0, γK and γδ in (0, 1), iteration limits ≥ 1;
    /// otherwise [`AnalysisError::SearchParameter`].
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("delta_k", self.delta_k),
            ("delta_delta", self.delta_delta),
            ("eps_k_percent", self.eps_k_percent),
            ("eps_delta_percent", self.eps_delta_percent),
            ("k_start_offset", self.k_start_offset),
            ("delta_start", self.delta_start),
        ];
        for (what, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(AnalysisError::SearchParameter {
                    what,
                    why: format!("must be finite and > 0, got {}", num(v)),
                });
            }
        }
        for (what, v) in [("gamma_k", self.gamma_k), ("gamma_delta", self.gamma_delta)] {
            if !(v > 0.0 && v < 1.0) {
                return Err(AnalysisError::SearchParameter {
                    what,
                    why: format!("must lie in (0, 1), got {}", num(v)),
                });
            }
        }
        for (what, v) in [("p_max_delay", self.p_max_delay), ("p_max_gain", self.p_max_gain)] {
            if v == 0 {
                return Err(AnalysisError::SearchParameter { what, why: "must be at least 1".into() });
            }
        }
        Ok(())
    }
}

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

/// The feasibility oracle: one LMI solve at (K, δ).
pub type Oracle<'a> = dyn FnMut(f64, f64) -> Result<Decision> + 'a;

/// Counts solves and reports progress.
pub struct Session<'a, 'b> {
    oracle: &'a mut Oracle<'b>,
    progress: &'a mut dyn FnMut(Progress),
    /// The solves made so far.
    pub solves: usize,
}

impl<'a, 'b> Session<'a, 'b> {
    /// A session with no solves yet; `progress` is called after every solve.
    pub fn new(oracle: &'a mut Oracle<'b>, progress: &'a mut dyn FnMut(Progress)) -> Self {
        Self { oracle, progress, solves: 0 }
    }

    fn decide(&mut self, k: f64, delta: f64) -> Result<Decision> {
        let d = (self.oracle)(k, delta)?;
        self.solves += 1;
        (self.progress)(Progress { solves: self.solves, k, delta, feasible: d.is_proven_feasible() });
        Ok(d)
    }
}

/// The largest δ proven feasible for one K, and what is known just above it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DelaySearch {
    /// The gain K (1/s).
    pub k: f64,
    /// The certified δ_max (0 if none was proven feasible).
    pub delta_max: f64,
    /// The smallest δ tried above it that was not proven feasible, if any: the bracket
    /// `[delta_max, delta_upper)`. Not a proof of infeasibility: see `upper_end`.
    pub delta_upper: Option<f64>,
    /// The evidence at `delta_upper`: proven infeasible (with the dual bound's radius R) or
    /// not proven, with why.
    pub upper_end: Option<UpperEnd>,
    /// The solver-margin interpolation of the crossing (fast search only).
    pub delta_estimate: Option<f64>,
    /// The solver margin near the crossing, from the probes (fast search only).
    pub margin_model: Option<MarginModel>,
    /// The certificate at `delta_max`, if one was proven.
    pub certificate: Option<Certificate>,
    /// The LMI solves of this search.
    pub solves: usize,
    /// Iterations of the search loop (Algorithm 1's p; the solves for the fast search).
    pub iterations: usize,
    /// Why the search stopped.
    pub stop: Stop,
}

/// Algorithm 1, as printed: from δ* step up by Δδ while feasible; on an infeasible step go
/// back and shrink the step by γδ; stop at a feasible δ with `|δ − δ_prev|/δ < εδ/100` and
/// return δ_prev. "Feasible" is read as proven feasible, "infeasible" as not proven feasible
/// (the upper end records which). If δ* itself is not proven the printed loop would step to
/// negative δ;
/// this returns δ_max = 0 with [`Stop::StartNotProven`] instead.
pub fn algorithm1_printed(session: &mut Session, k: f64, par: &PrintedParameters) -> Result<DelaySearch> {
    par.validate()?;
    let start = session.solves;
    let (mut delta_prev, mut delta, mut step) = (0.0, par.delta_start, par.delta_delta);
    let mut certificate = None;
    let mut upper: Option<UpperEnd> = None;
    let mut p = 0;
    let mut stop = Stop::IterationLimit;
    while p < par.p_max_delay {
        let d = session.decide(k, delta)?;
        if let Some(evidence) = d.outcome.upper_evidence() {
            if upper.as_ref().is_none_or(|u| delta < u.delta) {
                upper = Some(UpperEnd { delta, evidence });
            }
            if delta_prev == 0.0 {
                stop = Stop::StartNotProven;
                p += 1;
                break;
            }
            delta -= step;
            step *= par.gamma_delta;
        } else {
            if ((delta - delta_prev) / delta).abs() < par.eps_delta_percent / 100.0 {
                stop = Stop::Converged;
                break;
            }
            delta_prev = delta;
            certificate = d.certificate().cloned();
        }
        delta += step;
        p += 1;
    }
    Ok(DelaySearch {
        k,
        delta_max: delta_prev,
        delta_upper: upper.as_ref().map(|u| u.delta),
        upper_end: upper,
        delta_estimate: None,
        margin_model: None,
        certificate,
        solves: session.solves - start,
        iterations: p,
        stop,
    })
}

/// The gain that maximises δ_max, with the evaluated curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainSearch {
    /// The best gain K (1/s).
    pub k: f64,
    /// The δ search at that gain.
    pub delta: DelaySearch,
    /// Every (K, δ_max) evaluated, in order.
    pub curve: Vec<(f64, f64)>,
    /// The LMI solves of the whole search.
    pub solves: usize,
    /// Iterations of the K loop.
    pub iterations: usize,
    /// Why the K search stopped.
    pub stop: Stop,
}

/// Algorithm 2, as printed: from K* = β/N + 1e-6 step K by ΔK; whenever δ_max does not
/// increase, reverse and shrink the step (ΔK := −γK ΔK); stop when δ_max increased and
/// `|K − K_prev|/K < εK/100`, returning that K. A K ≤ 0 (Theorem 2 needs K > 0) counts as
/// δ_max = 0 without a solve. When p_max is reached, the gain of the last increase is returned.
pub fn algorithm2_printed(session: &mut Session, n: usize, beta: f64, par: &PrintedParameters) -> Result<GainSearch> {
    par.validate()?;
    let start = session.solves;
    let (mut k_prev, mut delta_prev) = (0.0, 0.0);
    let mut k = beta / n as f64 + par.k_start_offset;
    let mut step = par.delta_k;
    let mut curve = Vec::new();
    let mut best: Option<DelaySearch> = None;
    let mut p = 0;
    let mut stop = Stop::IterationLimit;
    while p < par.p_max_gain {
        let search = if k > 0.0 { algorithm1_printed(session, k, par)? } else { zero_delay(k) };
        curve.push((k, search.delta_max));
        let delta = search.delta_max;
        if delta > delta_prev {
            let converged = ((k - k_prev) / k).abs() < par.eps_k_percent / 100.0;
            best = Some(search);
            if converged {
                stop = Stop::Converged;
                p += 1;
                break;
            }
            k_prev = k;
        } else {
            step *= -par.gamma_k;
        }
        k += step;
        delta_prev = delta;
        p += 1;
    }
    let delta = best.unwrap_or_else(|| zero_delay(k_prev));
    Ok(GainSearch { k: delta.k, delta, curve, solves: session.solves - start, iterations: p, stop })
}

fn zero_delay(k: f64) -> DelaySearch {
    DelaySearch {
        k,
        delta_max: 0.0,
        delta_upper: None,
        upper_end: None,
        delta_estimate: None,
        margin_model: None,
        certificate: None,
        solves: 0,
        iterations: 0,
        stop: Stop::StartNotProven,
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
        delta_upper: run.hi.map(|p| p.delta),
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

#[cfg(test)]
mod tests {
    use super::*;

    const BETA: f64 = 0.01;
    const N: usize = 4;

    /// A synthetic δ_max(K) = D(κ − 1)/κ², κ = KN/β, maximal (D/4) at κ = 2, zero at κ ≤ 1.
    fn truth(k: f64, d: f64) -> f64 {
        let kappa = k * N as f64 / BETA;
        if kappa <= 1.0 {
            0.0
        } else {
            d * (kappa - 1.0) / (kappa * kappa)
        }
    }

    /// A synthetic outcome: the searches never read the certificate, so the feasible side
    /// carries a placeholder one and a passing check.
    fn synthetic_outcome(feasible: bool) -> Feasibility {
        if feasible {
            Feasibility::ProvenFeasible {
                certificate: Certificate {
                    theorem: crate::theorem::Theorem::Paper,
                    tau_lo: 0.0,
                    tau_hi: 1.0,
                    n: 2,
                    k: 1.0,
                    beta: 0.0,
                    delta: 1.0,
                    h: 1.0,
                    points: vec![[0.0, 0.0], [1.0, 0.0]],
                    multipliers: crate::certificate::Multipliers {
                        mu: 1.0,
                        mus: vec![1.0],
                        s: vec![[[1.0, 0.0], [0.0, 1.0]]; 2],
                        s_lambda: vec![],
                    },
                },
                check: Check { margin: None, needed: None, rigorous: true },
            }
        } else {
            Feasibility::NotProven { why: NotProvenReason::NoSolution }
        }
    }

    /// An oracle feasible exactly below `truth`, with a margin linear in δ (curved in K).
    fn oracle(d: f64) -> impl FnMut(f64, f64) -> Result<Decision> {
        move |k, delta| {
            let t = truth(k, d);
            let margin = if t > 0.0 { 0.1 * (t - delta) / t } else { -1.0 };
            Ok(Decision {
                outcome: synthetic_outcome(delta < t),
                solver_margin: margin,
                status: "synthetic".into(),
                iterations: 0,
            })
        }
    }

    fn run<T>(d: f64, f: impl FnOnce(&mut Session) -> Result<T>) -> (T, Vec<Progress>) {
        let mut o = oracle(d);
        let mut log = Vec::new();
        let mut progress = |p: Progress| log.push(p);
        let mut session = Session::new(&mut o, &mut progress);
        let out = f(&mut session).unwrap();
        (out, log)
    }

    #[test]
    fn algorithm1_printed_ends_within_twice_eps_below_delta_max() {
        let k = 2.0 * BETA / N as f64;
        let t = truth(k, 320.0); // 80 s
        let (r, log) = run(320.0, |s| algorithm1_printed(s, k, &PrintedParameters::default()));
        assert_eq!(r.stop, Stop::Converged);
        assert!(r.delta_max < t && r.delta_max > t * (1.0 - 0.02), "{} vs {t}", r.delta_max);
        assert_eq!(r.solves, log.len());
        // 1 s steps up to 80 s, then halvings: about 80 solves
        assert!(r.solves > 80 && r.solves < 100, "{}", r.solves);
    }

    /// A property of the printed Algorithm 1 with Δδ = 1 s and εδ = 1 %: once δ ≥ 100 s a
    /// feasible 1-s step passes the stopping test, so it never returns more than ~100 s.
    #[test]
    fn algorithm1_printed_saturates_near_one_hundred_seconds() {
        let k = 2.0 * BETA / N as f64;
        assert!(truth(k, 2000.0) > 400.0);
        let (r, _) = run(2000.0, |s| algorithm1_printed(s, k, &PrintedParameters::default()));
        assert!(r.delta_max >= 99.0 && r.delta_max <= 101.0, "{}", r.delta_max);
    }

    #[test]
    fn algorithm1_printed_with_an_infeasible_start_returns_zero() {
        let (r, log) = run(320.0, |s| algorithm1_printed(s, 0.5 * BETA / N as f64, &PrintedParameters::default()));
        assert_eq!((r.delta_max, r.stop, log.len()), (0.0, Stop::StartNotProven, 1));
    }

    #[test]
    fn printed_and_fast_gain_searches_agree_and_fast_needs_far_fewer_solves() {
        let (printed, _) = run(320.0, |s| algorithm2_printed(s, N, BETA, &PrintedParameters::default()));
        let (fast, _) = run(320.0, |s| algorithm2_fast(s, N, BETA, &FastParameters::default()));
        let k_opt = 2.0 * BETA / N as f64;
        // Algorithm 1's quantised δ ties near the optimum: the printed K loop never stops
        assert_eq!(printed.stop, Stop::IterationLimit);
        assert_eq!(printed.iterations, 25);
        assert_eq!(fast.stop, Stop::Converged);
        assert!((printed.k / k_opt - 1.0).abs() < 0.1, "printed K = {}", printed.k);
        assert!((fast.k / k_opt - 1.0).abs() < 0.01, "fast K = {}", fast.k);
        let best = truth(k_opt, 320.0);
        assert!(fast.delta.delta_max > best * 0.99 && fast.delta.delta_max <= best);
        assert!(printed.delta.delta_max > best * 0.97 && printed.delta.delta_max <= best);
        assert!(fast.solves * 10 < printed.solves, "fast {} vs printed {}", fast.solves, printed.solves);
    }

    #[test]
    fn fast_delay_search_brackets_delta_max_tightly() {
        let k = 1.5 * BETA / N as f64;
        let t = truth(k, 320.0);
        for guess in [1.0, t * 0.9, t * 1.2, 1e4] {
            let g = DelayGuess { delta: guess, model: None };
            let (r, _) = run(320.0, |s| max_delay_fast(s, k, g, &FastParameters::default()));
            let hi = r.delta_upper.unwrap();
            assert!(r.delta_max < t && t <= hi && hi <= r.delta_max * 1.01, "guess {guess}: {r:?}");
            assert!(r.solves <= 14, "guess {guess}: {} solves", r.solves);
        }
        let g = DelayGuess { delta: t * 0.9, model: None };
        let (near, _) = run(320.0, |s| max_delay_fast(s, k, g, &FastParameters::default()));
        assert!(near.solves <= 5, "{}", near.solves);
        // the margin's elasticity δ·dt*/dδ at the crossing is −0.1, without a kink: from a
        // probe near the crossing the prediction lands just beyond it, one more closes it
        let g = DelayGuess { delta: t * 0.97, model: Some(MarginModel { elasticity: -0.1, kink: 1.0 }) };
        let (predicted, _) = run(320.0, |s| max_delay_fast(s, k, g, &FastParameters::default()));
        assert!(predicted.solves <= 3, "{}", predicted.solves);
    }

    /// Infeasible solves that return no primal point (margin −∞) still bracket δ_max.
    #[test]
    fn fast_delay_search_survives_solves_without_a_margin() {
        let k = 2.0 * BETA / N as f64;
        let t = truth(k, 320.0);
        let mut inner = oracle(320.0);
        let mut o = |k: f64, delta: f64| {
            let d = inner(k, delta)?;
            Ok(if d.is_proven_feasible() { d } else { Decision { solver_margin: f64::NEG_INFINITY, ..d } })
        };
        let mut progress = |_: Progress| {};
        let mut s = Session::new(&mut o, &mut progress);
        let r = max_delay_fast(&mut s, k, DelayGuess { delta: 10.0, model: None }, &FastParameters::default()).unwrap();
        let hi = r.delta_upper.unwrap();
        assert!(r.delta_max < t && t <= hi && hi <= r.delta_max * 1.01, "{r:?}");
    }

    #[test]
    fn fast_delay_search_with_nothing_feasible_returns_zero() {
        let g = DelayGuess { delta: 10.0, model: None };
        let (r, _) = run(320.0, |s| max_delay_fast(s, 0.9 * BETA / N as f64, g, &FastParameters::default()));
        assert_eq!((r.delta_max, r.stop), (0.0, Stop::StartNotProven));
    }

    #[test]
    fn algorithms_parse_from_their_names() {
        assert_eq!("printed".parse::<Algorithm>(), Ok(Algorithm::Printed));
        assert_eq!("fast".parse::<Algorithm>(), Ok(Algorithm::Fast));
        assert!("quick".parse::<Algorithm>().unwrap_err().to_string().contains("printed or fast"));
    }

    #[test]
    fn bad_search_parameters_are_errors() {
        let p = PrintedParameters { gamma_delta: 1.0, ..Default::default() };
        assert!(p.validate().unwrap_err().to_string().contains("gamma_delta"));
        let p = PrintedParameters { p_max_gain: 0, ..Default::default() };
        assert!(p.validate().unwrap_err().to_string().contains("p_max_gain"));
        let f = FastParameters { delta_tolerance: 0.0, ..Default::default() };
        assert!(f.validate().is_err());
        let mut o = oracle(1.0);
        let mut progress = |_: Progress| {};
        let mut s = Session::new(&mut o, &mut progress);
        assert!(algorithm2_fast(&mut s, N, 0.0, &FastParameters::default()).unwrap_err().to_string().contains("beta"));
        let g = DelayGuess { delta: f64::NAN, model: None };
        assert!(max_delay_fast(&mut s, 1.0, g, &FastParameters::default()).is_err());
    }
}
