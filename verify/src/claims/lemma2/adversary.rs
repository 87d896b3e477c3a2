//! Delays chosen in closed loop against the gain claim of (20): at every step and for every
//! agent i, the delays `τ_ki ∈ [τ_lo, τ_hi]` (from a grid of candidates) that maximise
//! `‖ρ_i‖ − |ξ_i|` (simulation frame) or the rotation `|α^τ_i − α_i|`, by coordinate ascent
//! over the N − 1 delays of the agent. Any such choice is admissible (Assumption 4 allows
//! arbitrarily fast, asymmetric delays); the run records them for a replay.

use super::signals::{c_bar, no_delay_alpha, wrap};
use super::AlphaReading;
use nalgebra::Rotation2;
use pfc_models::controller::atan2_paper;
use pfc_models::sim::{DelaySchedule, Past};
use pfc_models::{DelayBounds, Formation, PerpConvention, Vec2};
use serde::Serialize;

/// What the adversary maximises at each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Goal {
    /// `‖ρ_i(t)‖ − |ξ_i(t)|`, simulation frame.
    RhoOverXi,
    /// `|α^τ_i(t) − α_i(t)|`.
    Rotation,
}

impl Goal {
    /// The goal as the report prints it.
    pub fn label(self) -> &'static str {
        match self {
            Self::RhoOverXi => "max |ρ_i| − |ξ_i|",
            Self::Rotation => "max |α^τ_i − α_i|",
        }
    }
}

/// Coordinate-ascent sweeps over an agent's delays per step.
const SWEEPS: usize = 2;

/// The adversarial schedule.
pub struct Adversary {
    formation: Formation,
    frames: Vec<f64>,
    bounds: DelayBounds,
    convention: PerpConvention,
    reading: AlphaReading,
    /// H of (18).
    h: f64,
    goal: Goal,
    candidates: Vec<f64>,
    /// `S_k = Σ_j c_kj`: (8)'s double sum is `2 Σ_k m_k' S_k` (and `c⊥` likewise).
    row_sums: Vec<Vec2>,
}

/// One agent's options at one step.
struct AgentOptions {
    i: usize,
    /// `options[k][c] = q_ki(t − candidate_c)`, global frame (zero for k = i).
    options: Vec<Vec<Vec2>>,
    /// `½(q_ki(t − τ_lo) + q_ki(t − τ_hi))`.
    mid: Vec<Vec2>,
    alpha: f64,
}

impl Adversary {
    /// An adversary for `formation` with frame angles `frames`, delays in `bounds` (`candidates` evenly
    /// spaced values, at least 2), α read as `reading` with sign `convention`, H = `h` in (18), maximising
    /// `goal`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        formation: &Formation,
        frames: &[f64],
        bounds: DelayBounds,
        convention: PerpConvention,
        reading: AlphaReading,
        h: f64,
        goal: Goal,
        candidates: usize,
    ) -> Self {
        let count = candidates.max(2);
        let candidates = (0..count).map(|c| bounds.lo() + bounds.delta() * c as f64 / (count - 1) as f64).collect();
        let row_sums = (0..formation.n()).map(|k| (0..formation.n()).map(|j| formation.c(k, j)).sum()).collect();
        Self {
            formation: formation.clone(),
            frames: frames.to_vec(),
            bounds,
            convention,
            reading,
            h,
            goal,
            candidates,
            row_sums,
        }
    }

    /// The goal for agent i with delay choice `choice[k]` (candidate indices).
    fn objective(&self, o: &AgentOptions, choice: &[usize]) -> f64 {
        let n = self.formation.n();
        let back = Rotation2::new(-self.frames[o.i]);
        let (mut x, mut y, mut xi) = (0.0, 0.0, 0.0);
        for k in (0..n).filter(|k| *k != o.i) {
            let m = o.options[k][choice[k]];
            let local = back * m;
            x += 2.0 * local.dot(&self.row_sums[k]);
            y += 2.0 * local.dot(&self.convention.perp(self.row_sums[k]));
            // (20) with (17): ξ_i = δ Σ_k c̄_k' ω_ki, δ ω_ki = 2 (q_ki(t − τ_ki) − mid_ki)
            xi += 2.0 * c_bar(&self.formation, k).dot(&(m - o.mid[k]));
        }
        let turn = wrap(self.frames[o.i] + atan2_paper(y, x) - o.alpha);
        match self.goal {
            Goal::RhoOverXi => self.h * 2.0 * (turn / 2.0).sin().abs() - xi.abs(),
            Goal::Rotation => turn.abs(),
        }
    }

    /// Coordinate ascent from the best common candidate.
    fn choose(&self, o: &AgentOptions) -> Vec<usize> {
        let n = self.formation.n();
        let cands = self.candidates.len();
        let mut choice = (0..cands)
            .map(|c| vec![c; n])
            .max_by(|a, b| self.objective(o, a).total_cmp(&self.objective(o, b)))
            .unwrap_or_else(|| vec![0; n]);
        for _ in 0..SWEEPS {
            for k in (0..n).filter(|k| *k != o.i) {
                let best = (0..cands)
                    .max_by(|a, b| {
                        let mut ca = choice.clone();
                        ca[k] = *a;
                        let mut cb = choice.clone();
                        cb[k] = *b;
                        self.objective(o, &ca).total_cmp(&self.objective(o, &cb))
                    })
                    .unwrap_or(0);
                choice[k] = best;
            }
        }
        choice
    }
}

impl DelaySchedule for Adversary {
    fn delays(&mut self, step: usize, t: f64, past: &Past<'_>, taus: &mut [f64]) {
        let traj = past.trajectory();
        let n = self.formation.n();
        let at = |s: f64| -> Vec<Vec2> { (0..n).map(|i| traj.position_at(i, s)).collect() };
        let (p_lo, p_hi) = (at(t - self.bounds.lo()), at(t - self.bounds.hi()));
        let alpha = match self.reading {
            AlphaReading::Current => no_delay_alpha(&traj.positions(step), &self.formation),
            AlphaReading::MidDelay => {
                let mid: Vec<Vec2> = p_lo.iter().zip(&p_hi).map(|(a, b)| 0.5 * (a + b)).collect();
                no_delay_alpha(&mid, &self.formation)
            }
        };
        let delayed: Vec<Vec<Vec2>> = self.candidates.iter().map(|c| at(t - c)).collect();
        let pairs = self.formation.pairs();
        for i in 0..n {
            let options = (0..n).map(|k| delayed.iter().map(|p| p[k] - p[i]).collect()).collect();
            let mid = (0..n).map(|k| 0.5 * ((p_lo[k] - p_lo[i]) + (p_hi[k] - p_hi[i]))).collect();
            let o = AgentOptions { i, options, mid, alpha };
            let choice = self.choose(&o);
            for k in (0..n).filter(|k| *k != i) {
                taus[pairs.index(k, i)] = self.candidates[choice[k]];
            }
        }
    }
}
