//! A closed-loop adversary for the delays: at each decision instant it picks, for every
//! ordered pair, the delay bound (τ_lo or τ_hi) that makes `V = ‖ē‖²` grow fastest.
//!
//! `V̇ = 2 ē' q̄̇ = 4N Σ_i u_i'(x_i − x̄)` with `x_i = q_i − R(α) c_i` (α the current best
//! angle), and `u_i` is linear in the delayed measurements `q_ji(t − τ_ji)`. Ignoring their
//! effect on α^τ_i, the fastest growth takes each τ_ji to the bound whose delayed measurement
//! has the larger component along agent i's own error direction, seen in agent i's frame:
//! the bang-bang structure of Lemma 1's kernel κ.

use pfc_models::controller::rot;
use pfc_models::metrics::best_alpha;
use pfc_models::{DelayBounds, DelaySchedule, Formation, Past, Vec2};

/// The greedy delay adversary: every `every` steps it sets each τ_ji to whichever of τ_lo, τ_hi makes `V =
/// ‖ē‖²` grow fastest (see the module doc).
pub struct GreedyAdversary {
    formation: Formation,
    bounds: DelayBounds,
    /// Decide every this many steps (1 = at every step: arbitrarily fast switching).
    every: usize,
}

impl GreedyAdversary {
    /// An adversary for `formation` with delays in `bounds`, deciding every `every` steps (0 is taken as 1).
    pub fn new(formation: Formation, bounds: DelayBounds, every: usize) -> Self {
        Self { formation, bounds, every: every.max(1) }
    }
}

impl DelaySchedule for GreedyAdversary {
    fn delays(&mut self, step: usize, t: f64, past: &Past<'_>, taus: &mut [f64]) {
        if !step.is_multiple_of(self.every) {
            return;
        }
        let tr = past.trajectory();
        let n = tr.n();
        let q: Vec<Vec2> = (0..n).map(|i| tr.q(step, i)).collect();
        let r = rot(best_alpha(&q, &self.formation));
        let x: Vec<Vec2> = q.iter().zip(self.formation.points()).map(|(qi, ci)| qi - r * ci).collect();
        let mean: Vec2 = x.iter().sum::<Vec2>() / n as f64;
        let (lo, hi) = (self.bounds.lo(), self.bounds.hi());
        for i in 0..n {
            let push = x[i] - mean;
            for r in 0..n - 1 {
                let j = if r < i { r } else { r + 1 };
                let at = |tau: f64| (tr.position_at(j, t - tau) - tr.position_at(i, t - tau)).dot(&push);
                taus[i * (n - 1) + r] = if at(hi) > at(lo) { hi } else { lo };
            }
        }
    }
}
