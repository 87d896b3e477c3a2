//! The sweeps behind the paper's Fig. 2 (designed K and δ_max versus N and versus β) and
//! Fig. 3 (δ_max versus K for several H), as typed points (the report writes them as CSV).
//!
//! H is given as a fraction of Assumption 1's sum at the target shape, the default H: the
//! paper never states the H of its figures.

use crate::design::{synthesize, with_session, DesignProblem, SearchOptions};
use crate::error::Result;
use crate::search::{max_delay_fast, DelayGuess, Progress};
use pfc_models::Formation;
use serde::Serialize;

/// One (N, β, H, K, δ_max) point: a design of the fast search (Fig. 2), or a point of a
/// δ_max(K) curve (Fig. 3).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigurePoint {
    /// N, the number of agents.
    #[serde(rename = "N")]
    pub n: usize,
    /// The decay rate β (1/s).
    pub beta: f64,
    /// H as a fraction of Σ_j Σ_i ‖c_ji‖².
    pub h_fraction: f64,
    /// H of Assumption 1 (m²).
    #[serde(rename = "H")]
    pub h: f64,
    /// The gain K (1/s): designed (Fig. 2) or given (Fig. 3).
    #[serde(rename = "K")]
    pub k: f64,
    /// The certified δ_max (s); 0 where no δ was certified (the curve's value there).
    pub delta_max: f64,
    /// The bracket's upper end: the first δ above δ_max not proven feasible (not by itself a
    /// proof of infeasibility).
    pub delta_upper: Option<f64>,
    /// The LMI solves this point took.
    pub lmi_solves: usize,
}

/// The problem with H = `h_fraction` × Σ_j Σ_i ‖c_ji‖².
fn problem(formation: &Formation, beta: f64, h_fraction: f64) -> Result<DesignProblem> {
    let h = formation.assumption1_sum_at_target() * h_fraction;
    DesignProblem::paper(formation.clone(), beta, Some(h))
}

/// Designs for every (formation, β, H fraction) given for which a gain is certified.
pub fn designs(
    cases: &[(Formation, f64)],
    h_fractions: &[f64],
    options: &SearchOptions,
    progress: &mut dyn FnMut(Progress),
) -> Result<Vec<FigurePoint>> {
    let mut rows = Vec::new();
    for (formation, beta) in cases {
        for &h_fraction in h_fractions {
            let p = problem(formation, *beta, h_fraction)?;
            let r = synthesize(&p, options, progress)?;
            let Some(k) = r.k else { continue };
            rows.push(FigurePoint {
                n: r.n,
                beta: r.beta,
                h_fraction,
                h: r.h,
                k,
                delta_max: r.delta_max().unwrap_or(0.0),
                delta_upper: r.upper_end.as_ref().map(|u| u.delta),
                lmi_solves: r.lmi_solves,
            });
        }
    }
    Ok(rows)
}

/// Fig. 2, upper row: circles of `radius` with N agents, one β.
pub fn designs_versus_n(
    ns: &[usize],
    radius: f64,
    beta: f64,
    h_fractions: &[f64],
    options: &SearchOptions,
    progress: &mut dyn FnMut(Progress),
) -> Result<Vec<FigurePoint>> {
    let cases = ns.iter().map(|&n| Ok((Formation::circle(n, radius)?, beta))).collect::<Result<Vec<_>>>()?;
    designs(&cases, h_fractions, options, progress)
}

/// Fig. 2, lower row: one formation, several β.
pub fn designs_versus_beta(
    formation: &Formation,
    betas: &[f64],
    h_fractions: &[f64],
    options: &SearchOptions,
    progress: &mut dyn FnMut(Progress),
) -> Result<Vec<FigurePoint>> {
    let cases: Vec<(Formation, f64)> = betas.iter().map(|&b| (formation.clone(), b)).collect();
    designs(&cases, h_fractions, options, progress)
}

/// Fig. 3: δ_max along a grid of gains (fast search, each δ search warm-started from the
/// previous gain's), for each H fraction.
pub fn delay_versus_gain(
    formation: &Formation,
    beta: f64,
    gains: &[f64],
    h_fractions: &[f64],
    options: &SearchOptions,
    progress: &mut dyn FnMut(Progress),
) -> Result<Vec<FigurePoint>> {
    let mut rows = Vec::new();
    for &h_fraction in h_fractions {
        let p = problem(formation, beta, h_fraction)?;
        let curve = with_session(&p, options, progress, |session| {
            let mut out = Vec::new();
            let mut guess: Option<DelayGuess> = None;
            for &k in gains {
                crate::error::check_gain(k)?;
                let g = guess.unwrap_or(DelayGuess { delta: 1.0 / (formation.n() as f64 * k), model: None });
                let d = max_delay_fast(session, k, g, &options.fast)?;
                if d.delta_max > 0.0 {
                    guess = Some(DelayGuess { delta: d.delta_estimate.unwrap_or(d.delta_max), model: d.margin_model });
                }
                out.push(d);
            }
            Ok(out)
        })?;
        rows.extend(curve.into_iter().map(|d| FigurePoint {
            n: formation.n(),
            beta,
            h_fraction,
            h: p.h,
            k: d.k,
            delta_max: d.delta_max,
            delta_upper: d.upper_end.as_ref().map(|u| u.delta),
            lmi_solves: d.solves,
        }));
    }
    Ok(rows)
}
