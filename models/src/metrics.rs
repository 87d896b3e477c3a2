//! Quantities the paper plots and the checkers test, computed from positions alone.
//!
//! Sums over all ordered pairs factor through centroids: with `x_k = q_k − R(α) c_k`,
//! `Σ_k Σ_j ‖x_k − x_j‖² = 2N Σ_k ‖x_k − x̄‖²`, which is O(N) and free of the cancellation
//! that expanding the square would bring near convergence.

use crate::controller::{atan2_paper, rot};
use crate::formation::{Formation, Vec2};

fn centred(v: &[Vec2]) -> Vec<Vec2> {
    let mean: Vec2 = v.iter().sum::<Vec2>() / v.len() as f64;
    v.iter().map(|x| x - mean).collect()
}

/// `J_i(α) = Σ_k Σ_j ‖q_kj − R(α) c_kj‖²`, global frame.
pub fn cost(q: &[Vec2], f: &Formation, alpha: f64) -> f64 {
    let r = rot(alpha);
    let x: Vec<Vec2> = q.iter().zip(f.points()).map(|(qk, ck)| qk - r * ck).collect();
    2.0 * q.len() as f64 * centred(&x).iter().map(|v| v.norm_squared()).sum::<f64>()
}

/// `(Σ q_kj' c_kj, Σ q_kj' R(π/2) c_kj)` over all ordered pairs, global frame.
pub fn alignment_sums(q: &[Vec2], f: &Formation) -> (f64, f64) {
    let (qc, cc) = (centred(q), centred(f.points()));
    let two_n = 2.0 * q.len() as f64;
    let (mut x, mut y) = (0.0, 0.0);
    for (a, c) in qc.iter().zip(&cc) {
        x += a.dot(c);
        y += a.dot(&Vec2::new(-c.y, c.x));
    }
    (two_n * x, two_n * y)
}

/// `α = argmin_α J_i(α)` of the current positions (the "no-delay" α of Lemma 2's proof).
pub fn best_alpha(q: &[Vec2], f: &Formation) -> f64 {
    let (x, y) = alignment_sums(q, f);
    atan2_paper(y, x)
}

/// `‖ē‖² = min_α J_i(α)`: the error of (10) with the current best α; `V = µ‖ē‖²` in (28).
pub fn error_norm_sq(q: &[Vec2], f: &Formation) -> f64 {
    cost(q, f, best_alpha(q, f))
}

/// Assumption 1's sum `Σ_j Σ_i q_ji' c_ji`, global frame.
pub fn assumption1_sum(q: &[Vec2], f: &Formation) -> f64 {
    alignment_sums(q, f).0
}

/// Assumption 1's sum as agent i evaluates it, with every `q_ji` in its own frame (turned
/// by `θ_i`): `Σ (R(−θ_i) q_kj)' c_kj`.
pub fn assumption1_sum_in_frame(q: &[Vec2], f: &Formation, theta: f64) -> f64 {
    let (x, y) = alignment_sums(q, f);
    theta.cos() * x + theta.sin() * y
}

/// At most about this many samples of a run enter a decay fit.
pub const DECAY_FIT_SAMPLES: usize = 3000;

/// The samples `(t, ‖ē(t)‖)` a decay fit of a run uses: every k-th step from the first to the
/// last, `k = max(1, ⌊steps / DECAY_FIT_SAMPLES⌋)`.
pub fn error_samples(tr: &crate::sim::Trajectory, f: &Formation) -> Vec<(f64, f64)> {
    let stride = (tr.steps() / DECAY_FIT_SAMPLES).max(1);
    (0..=tr.steps()).step_by(stride).map(|k| (tr.time(k), error_norm_sq(&tr.positions(k), f).sqrt())).collect()
}

/// When a decay fit starts: after the largest delay `tau_hi` (the transient of the initial
/// history) if that leaves at least half of the run, else at 0.
pub fn fit_start(tau_hi: f64, end: f64) -> f64 {
    if tau_hi < 0.5 * end {
        tau_hi
    } else {
        0.0
    }
}

/// The toolkit's one estimator of a run's decay rate: the least-squares rate of ‖ē‖
/// ([`fitted_decay_rate`]) over [`error_samples`] from `t_start`, ignoring values below
/// `1e-10 ‖ē(0)‖` (rounding). `None` with fewer than 3 usable samples.
pub fn error_decay_rate(samples: &[(f64, f64)], t_start: f64) -> Option<f64> {
    let e0 = samples.first()?.1;
    fitted_decay_rate(samples, t_start, 1e-10 * e0)
}

/// Least-squares decay rate `r` of `y(t) ≈ y0 e^{−r t}` over the samples with `t ≥ t_start`
/// and `y` above `floor` (below it, rounding dominates). `None` with fewer than 3 samples.
pub fn fitted_decay_rate(samples: &[(f64, f64)], t_start: f64, floor: f64) -> Option<f64> {
    let pts: Vec<(f64, f64)> = samples
        .iter()
        .filter(|(t, y)| *t >= t_start && *y > floor && y.is_finite())
        .map(|(t, y)| (*t, y.ln()))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let m = pts.len() as f64;
    let (st, sy) = pts.iter().fold((0.0, 0.0), |(a, b), (t, y)| (a + t, b + y));
    let (mt, my) = (st / m, sy / m);
    let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |(a, b), (t, y)| (a + (t - mt) * (y - my), b + (t - mt) * (t - mt)));
    (sxx > 0.0).then(|| -sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factored_cost_equals_the_double_sum() {
        let f = Formation::twelve();
        let q: Vec<Vec2> =
            (0..12).map(|k| Vec2::new((k as f64 * 1.3).sin() * 5.0, (k as f64 * 0.7).cos() * 4.0)).collect();
        for &a in &[0.0, 0.4, -2.0] {
            let direct: f64 = (0..12)
                .flat_map(|k| (0..12).map(move |j| (k, j)))
                .map(|(k, j)| (q[k] - q[j] - rot(a) * f.c(k, j)).norm_squared())
                .sum();
            assert!((cost(&q, &f, a) - direct).abs() < 1e-9 * direct);
        }
        let direct: f64 =
            (0..12).flat_map(|k| (0..12).map(move |j| (k, j))).map(|(k, j)| (q[k] - q[j]).dot(&f.c(k, j))).sum();
        assert!((assumption1_sum(&q, &f) - direct).abs() < 1e-9 * direct.abs());
    }

    #[test]
    fn best_alpha_minimises_the_cost() {
        let f = Formation::circle(6, 6.0).unwrap();
        let q: Vec<Vec2> =
            f.points().iter().enumerate().map(|(k, c)| rot(2.5) * c + Vec2::new(0.3 * k as f64, 0.0)).collect();
        let a = best_alpha(&q, &f);
        for d in [-1e-3, 1e-3] {
            assert!(cost(&q, &f, a) < cost(&q, &f, a + d));
        }
    }

    #[test]
    fn decay_fit_recovers_an_exponential() {
        let s: Vec<(f64, f64)> = (0..100).map(|k| (k as f64, 3.0 * (-0.02 * k as f64).exp())).collect();
        assert!((fitted_decay_rate(&s, 0.0, 0.0).unwrap() - 0.02).abs() < 1e-12);
        assert!(fitted_decay_rate(&s[..2], 0.0, 0.0).is_none());
    }
}
