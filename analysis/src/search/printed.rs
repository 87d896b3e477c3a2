//! Algorithms 1 and 2 of Section 5 exactly as printed, with the paper's parameters.

use super::{zero_delay, DelaySearch, GainSearch, Session, Stop};
use crate::error::{AnalysisError, Result};
use crate::lmi::decision::UpperEnd;
use pfc_models::error::num;
use serde::{Deserialize, Serialize};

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
        upper_end: upper,
        delta_estimate: None,
        margin_model: None,
        certificate,
        solves: session.solves - start,
        iterations: p,
        stop,
    })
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
