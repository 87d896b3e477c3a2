//! What one run amounts to: sampled time series and a summary, shared by `simulate`, the
//! checkers and the report.

use crate::metrics::{assumption1_sum, cost, error_decay_rate, error_norm_sq, error_samples, fit_start};
use crate::scenario::Scenario;
use crate::sim::Trajectory;
use serde::Serialize;

/// What a run amounts to; `--json` prints this.
#[derive(Debug, Clone, Serialize)]
pub struct RunSummary {
    /// The scenario's name.
    pub name: String,
    /// The number of agents N.
    pub n: usize,
    /// The gain K.
    pub gain: f64,
    /// The prediction weight γ.
    pub gamma: f64,
    /// The c⊥ convention of (8).
    pub convention: String,
    /// τ_lo (s).
    pub tau_lo: f64,
    /// τ_hi (s).
    pub tau_hi: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// The step (s).
    pub dt: f64,
    /// Steps taken.
    pub steps: usize,
    /// True when the run starts at rest in the formation ([`at_formation`]): there is nothing
    /// to decay, so the ratios below are NaN (null in JSON) and no rate is fitted to rounding
    /// noise.
    pub at_formation: bool,
    /// `J(T)/J(0)` with each agent's own α (the cost of the paper's Figs 5 and 10); NaN (null
    /// in JSON) at the formation.
    pub final_cost_ratio: f64,
    /// `‖ē(T)‖ / ‖ē(0)‖`, ē with the current best α; NaN (null in JSON) at the formation.
    pub final_error_ratio: f64,
    /// Least-squares rate r of `‖ē(t)‖ ≈ ‖ē(0)‖ e^{−r t}` over `t ≥ τ_hi` (J and V decay at 2r);
    /// `None` without enough samples or at the formation.
    pub error_decay_rate: Option<f64>,
    /// Smallest `|Σ_j Σ_i q_ji' c_ji|` along the run (Assumption 1 needs it ≥ H).
    pub min_assumption1_sum: f64,
    /// The largest ‖u_i‖ along the run.
    pub max_input_norm: f64,
    /// True when J, ‖u‖ or a position stopped being finite.
    pub diverged: bool,
}

/// Time series sampled from a trajectory, shared by the CSV, the figures and the summary.
pub struct Samples {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// `J(t)/J(0)` at each sample.
    pub cost_ratio: Vec<f64>,
    /// `‖ē(t)‖/‖ē(0)‖` at each sample.
    pub error_ratio: Vec<f64>,
    /// Assumption 1's sum `Σ_j Σ_i q_ji' c_ji` at each sample.
    pub assumption1: Vec<f64>,
    /// per sample, per agent
    pub agents: Vec<Vec<AgentSample>>,
}

/// One agent at one sample time: `(q, u, α in its own frame)`, global frame for q and u.
pub type AgentSample = ([f64; 2], [f64; 2], f64);

/// The paper's cost `J(t_k)` with each agent's own α.
fn paper_cost(sc: &Scenario, tr: &Trajectory, k: usize) -> f64 {
    let (f, theta) = (&sc.system.formation, sc.system.frames.angles());
    let q = tr.positions(k);
    let kk = k.min(tr.steps().saturating_sub(1));
    (0..tr.n()).map(|i| cost(&q, f, tr.alpha(kk, i) + theta[i])).sum::<f64>()
}

/// True when J (at t = 0, at the end, or at a sample), ‖u‖ or a position is not finite.
fn non_finite(sc: &Scenario, tr: &Trajectory, s: &Samples, max_u: f64) -> bool {
    let positions = (0..=tr.steps()).any(|k| (0..tr.n()).any(|i| !tr.q(k, i).iter().all(|v| v.is_finite())));
    let inputs = (0..tr.steps()).any(|k| (0..tr.n()).any(|i| !tr.u(k, i).norm().is_finite()));
    let j0 = paper_cost(sc, tr, 0);
    let j_ends = !j0.is_finite() || !paper_cost(sc, tr, tr.steps()).is_finite();
    // J/J0 is finite whenever J and J0 are, unless J0 = 0 (a start in formation)
    let j_samples = j0 != 0.0 && s.cost_ratio.iter().any(|r| !r.is_finite());
    positions || inputs || !max_u.is_finite() || j_ends || j_samples
}

/// The relative size of ‖ē(0)‖ below which a start counts as the formation itself: some
/// 10⁴ times the rounding of positions built from the shape (a circle's cos and sin), far
/// below any offset a run is meant to remove.
pub const AT_FORMATION: f64 = 1e-12;

/// Whether a run starts at rest in its formation: `‖ē(0)‖ ≤ 10⁻¹² (N Σ_j Σ_i ‖c_ji‖²)^½` (ē
/// with the best α, the scale that of ē for a start of the formation's size) and the history
/// at rest. Such a run has nothing to decay: what moves is rounding noise.
pub fn at_formation(sc: &Scenario) -> bool {
    let f = &sc.system.formation;
    let scale = (f.n() as f64 * f.assumption1_sum_at_target()).sqrt();
    matches!(sc.system.history, crate::sim::InitialHistory::AtRest)
        && error_norm_sq(&sc.system.initial, f).sqrt() <= AT_FORMATION * scale
}

/// Samples every `every` steps and the last one.
pub fn sample(sc: &Scenario, tr: &Trajectory, every: usize) -> Samples {
    let f = &sc.system.formation;
    let mut ks: Vec<usize> = (0..=tr.steps()).step_by(every.max(1)).collect();
    if ks.last() != Some(&tr.steps()) {
        ks.push(tr.steps());
    }
    let last_input = tr.steps().saturating_sub(1);
    let paper_cost = |k: usize| paper_cost(sc, tr, k);
    let (j0, e0) = (paper_cost(0), error_norm_sq(&tr.positions(0), f).sqrt());
    let mut s = Samples { t: vec![], cost_ratio: vec![], error_ratio: vec![], assumption1: vec![], agents: vec![] };
    for &k in &ks {
        let q = tr.positions(k);
        s.t.push(tr.time(k));
        s.cost_ratio.push(paper_cost(k) / j0);
        s.error_ratio.push(error_norm_sq(&q, f).sqrt() / e0);
        s.assumption1.push(assumption1_sum(&q, f));
        let kk = k.min(last_input);
        s.agents.push(
            (0..tr.n())
                .map(|i| {
                    let u = tr.u(kk, i);
                    ([q[i].x, q[i].y], [u.x, u.y], tr.alpha(kk, i))
                })
                .collect(),
        );
    }
    s
}

/// The summary of a finished run of `sc`, from its trajectory and samples.
pub fn summarise(sc: &Scenario, tr: &Trajectory, s: &Samples) -> RunSummary {
    let ctrl = &sc.system.controller;
    let samples = error_samples(tr, &sc.system.formation);
    let t_start = fit_start(ctrl.bounds().hi(), sc.system.duration);
    let max_u = (0..tr.steps())
        .flat_map(|k| (0..tr.n()).map(move |i| (k, i)))
        .map(|(k, i)| tr.u(k, i).norm())
        .fold(0.0, f64::max);
    let at_formation = at_formation(sc);
    let unless_at_formation = |v: f64| if at_formation { f64::NAN } else { v };
    RunSummary {
        name: sc.name.clone(),
        n: tr.n(),
        gain: ctrl.gain(),
        gamma: ctrl.gamma(),
        convention: format!("{:?}", ctrl.convention()).to_lowercase(),
        tau_lo: sc.bounds.lo(),
        tau_hi: sc.bounds.hi(),
        duration: sc.system.duration,
        dt: sc.system.dt,
        steps: tr.steps(),
        at_formation,
        final_cost_ratio: unless_at_formation(*s.cost_ratio.last().unwrap_or(&f64::NAN)),
        final_error_ratio: unless_at_formation(*s.error_ratio.last().unwrap_or(&f64::NAN)),
        error_decay_rate: error_decay_rate(&samples, t_start).filter(|_| !at_formation),
        min_assumption1_sum: s.assumption1.iter().map(|v| v.abs()).fold(f64::INFINITY, f64::min),
        max_input_norm: max_u,
        diverged: tr.diverged() || non_finite(sc, tr, s, max_u),
    }
}

/// Simulates a scenario with its own delay pattern and samples it at its output rate.
pub fn run_scenario(sc: &Scenario) -> crate::Result<(Trajectory, Samples, RunSummary)> {
    let tr = crate::sim::simulate_pattern(&sc.system, &sc.pattern, sc.bounds, crate::sim::SimOptions::default())?;
    let s = sample(sc, &tr, sc.output_every);
    let summary = summarise(sc, &tr, &s);
    Ok((tr, s, summary))
}
