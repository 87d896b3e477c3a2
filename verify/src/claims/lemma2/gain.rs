//! The claim around (20): the operator `ξ_i ↦ ρ_i` has L2 gain ≤ 1.
//!
//! `‖ρ_i‖ = H · 2 |sin((α^τ_i − α)/2)|` does not depend on the global frame, while
//! `ξ_i = δ Σ_k c̄_k' ω_ki` does: in a global frame turned by φ every `ω_ki` becomes
//! `R(−φ) ω_ki` and `ξ_i(φ) = cos φ ξ_i + sin φ ξ⊥_i`. So `‖ξ_i(φ)‖² = [cos φ, sin φ] G_i
//! [cos φ, sin φ]'` with the 2×2 Gram matrix `G_i` of `(ξ_i, ξ⊥_i)`, and the ratio is known in
//! every frame from one run. `ρ_i` scales with H (`1/h_i = H/‖Σ_k c_ki‖`), ξ does not: the
//! largest H for which the sampled ratio stays ≤ 1 is `H / ratio`.

use super::signals::Signals;
use super::AlphaReading;
use nalgebra::DVector;
use pfc_models::{Formation, Vec2};
use std::f64::consts::PI;

/// One agent's L2 sums (rectangle rule on the grid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgentSums {
    /// `∫ ‖ρ_i‖²`.
    pub rho: f64,
    /// `∫ [ξ_i, ξ⊥_i]' [ξ_i, ξ⊥_i]`.
    pub xi_gram: [[f64; 2]; 2],
    /// Grid times where `‖ρ_i(t)‖ > |ξ_i(t)|` (simulation frame).
    pub pointwise_violations: usize,
}

/// The gain claim's numbers for one run and reading, with the H they were computed at.
#[derive(Debug, Clone, PartialEq)]
pub struct GainStudy {
    /// The α reading the signals were computed under.
    pub reading: AlphaReading,
    /// The H of Assumption 1 and (18) the signals were computed at (m²).
    pub h: f64,
    /// Each agent's L2 sums.
    pub agents: Vec<AgentSums>,
    /// Frame angles θ_i (for the own-frame ratio).
    pub frames: Vec<f64>,
    /// The number of grid times summed.
    pub steps: usize,
    /// Assumption 1's sums at every grid time, simulation frame: `(Σ q_ji' c_ji,
    /// Σ q_ji' R(π/2) c_ji)`; in a frame turned by φ the first becomes `cos φ X + sin φ Y`.
    pub alignment: Vec<(f64, f64)>,
}

/// `(Σ q_ji' c_ji, Σ q_ji' R(π/2) c_ji)` over the pairs of (9).
fn alignment(q_bar: &DVector<f64>, formation: &Formation) -> (f64, f64) {
    formation.pairs().iter().enumerate().fold((0.0, 0.0), |(x, y), (a, (j, i))| {
        let (q, c) = (Vec2::new(q_bar[2 * a], q_bar[2 * a + 1]), formation.c(j, i));
        (x + q.dot(&c), y + q.dot(&Vec2::new(-c.y, c.x)))
    })
}

/// Frames tried for the worst and best global frame: every 0.5°.
const FRAME_GRID: usize = 720;

impl GainStudy {
    /// The sums of `signals` (computed at `h`, run with frame angles `frames` and time step `dt`) for
    /// `formation`.
    pub fn new(signals: &Signals, formation: &Formation, h: f64, frames: &[f64], dt: f64) -> Self {
        let n = frames.len();
        let mut agents = vec![AgentSums { rho: 0.0, xi_gram: [[0.0; 2]; 2], pointwise_violations: 0 }; n];
        for s in &signals.steps {
            for (i, a) in agents.iter_mut().enumerate() {
                let rho = (s.rho_bar[2 * i].powi(2) + s.rho_bar[2 * i + 1].powi(2)).sqrt();
                let (x, y) = (s.xi[i], s.xi_perp[i]);
                a.rho += rho * rho * dt;
                a.xi_gram[0][0] += x * x * dt;
                a.xi_gram[0][1] += x * y * dt;
                a.xi_gram[1][1] += y * y * dt;
                a.pointwise_violations += usize::from(rho > x.abs());
            }
        }
        for a in &mut agents {
            a.xi_gram[1][0] = a.xi_gram[0][1];
        }
        let alignment = signals.steps.iter().map(|s| alignment(&s.q_bar, formation)).collect();
        Self { reading: signals.reading, h, agents, frames: frames.to_vec(), steps: signals.steps.len(), alignment }
    }

    /// `‖ρ_i‖ / ‖ξ_i(φ)‖` in a global frame turned by φ.
    pub fn ratio(&self, i: usize, phi: f64) -> f64 {
        let a = &self.agents[i];
        let (c, s) = (phi.cos(), phi.sin());
        let g = a.xi_gram;
        let xi = c * c * g[0][0] + 2.0 * c * s * g[0][1] + s * s * g[1][1];
        (a.rho / xi).sqrt()
    }

    fn worst_agent(&self, phi: impl Fn(usize) -> f64) -> (usize, f64) {
        (0..self.agents.len()).map(|i| (i, self.ratio(i, phi(i)))).fold((0, f64::NEG_INFINITY), |a, b| {
            if b.1 > a.1 {
                b
            } else {
                a
            }
        })
    }

    /// The largest ratio over the agents in the simulation's global frame, and its agent.
    pub fn in_simulation_frame(&self) -> (usize, f64) {
        self.worst_agent(|_| 0.0)
    }

    /// The same with each `ξ_i` in agent i's own frame (turned by θ_i).
    pub fn in_own_frames(&self) -> (usize, f64) {
        self.worst_agent(|i| self.frames[i])
    }

    /// `(φ, agent, value)` of the global frame on a 0.5° grid with the largest (worst) or
    /// smallest (best) `value(φ)`, the largest-over-agents `‖ρ_i‖ / ‖ξ_i(φ)‖` times `scale(φ)`.
    fn extreme(&self, worst: bool, scale: impl Fn(f64) -> f64) -> (f64, usize, f64) {
        let mut pick = (0.0, 0, if worst { f64::NEG_INFINITY } else { f64::INFINITY });
        for g in 0..FRAME_GRID {
            let phi = 2.0 * PI * g as f64 / FRAME_GRID as f64;
            let (i, r) = self.worst_agent(|_| phi);
            let v = r * scale(phi);
            if (worst && v > pick.2) || (!worst && v < pick.2) {
                pick = (phi, i, v);
            }
        }
        pick
    }

    /// The worst (`worst = true`) or best global frame for the ratio at `self.h`.
    pub fn extreme_frame(&self, worst: bool) -> (f64, usize, f64) {
        self.extreme(worst, |_| 1.0)
    }

    /// Assumption 1's largest H along the run in a frame turned by φ:
    /// `min_t |cos φ Σ q_ji' c_ji + sin φ Σ q_ji' R(π/2) c_ji|`.
    pub fn assumption1_h(&self, phi: f64) -> f64 {
        self.alignment.iter().map(|(x, y)| (phi.cos() * x + phi.sin() * y).abs()).fold(f64::INFINITY, f64::min)
    }

    /// The H tested in frame φ: `min(h_cap, safety · Assumption 1's H)`.
    pub fn admissible_h(&self, phi: f64, h_cap: f64, safety: f64) -> f64 {
        h_cap.min(safety * self.assumption1_h(phi))
    }

    /// `(agent, ratio)` in frame φ at [`GainStudy::admissible_h`] (ρ scales with H).
    pub fn admissible_ratio(&self, phi: f64, h_cap: f64, safety: f64) -> (usize, f64) {
        let (i, r) = self.worst_agent(|_| phi);
        (i, r * self.admissible_h(phi, h_cap, safety) / self.h)
    }

    /// The frame where the ratio at the admissible H is worst: `(φ, agent, ratio)`.
    pub fn worst_admissible_frame(&self, h_cap: f64, safety: f64) -> (f64, usize, f64) {
        self.extreme(true, |phi| self.admissible_h(phi, h_cap, safety) / self.h)
    }

    /// Fraction of (agent, time) samples with `‖ρ_i(t)‖ > |ξ_i(t)|`.
    pub fn pointwise_fraction(&self) -> f64 {
        let v: usize = self.agents.iter().map(|a| a.pointwise_violations).sum();
        v as f64 / (self.steps * self.agents.len()).max(1) as f64
    }

    /// The largest H for which a ratio computed at `self.h` stays ≤ 1.
    pub fn largest_h(&self, ratio: f64) -> f64 {
        self.h / ratio
    }
}
