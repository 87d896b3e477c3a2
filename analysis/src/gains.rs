//! The exponentially weighted gains of Theorem 2′'s delay channels
//! (`docs/theorem2-corrected.md`, §2). β-stability is L2 stability of `e^{βt}x(t)`; an operator
//! Δ then acts as `Δ_β = e^{βt} Δ e^{−βt}`, and Schur's test bounds its L2 gain by the L1 norm of
//! the envelope of its weighted kernel:
//!
//! - (T′3) Lemma 1's `ω = (1/δ)∫_{−τ_hi}^{−τ_lo} κ(θ) ψ(t+θ) dθ`: kernel `e^{βr}/δ` on
//!   `r ∈ [τ_lo, τ_hi]`, so `g_ω(β) = (e^{βτ_hi} − e^{βτ_lo}) / (βδ)`;
//! - (T′4) the lag channel `λ = (1/τ_hi)∫_{t−τ(t)}^{t} ψ(s) ds`: envelope `e^{βr}/τ_hi` on
//!   `r ∈ [0, τ_hi]`, so `g_λ(β) = (e^{βτ_hi} − 1) / (βτ_hi)`.
//!
//! Both tend to 1 as β → 0 (Lemma 1's bound), and both are attained by constant delays (at
//! τ_lo, resp. τ_hi) and slowly varying inputs.

use crate::rigorous::ball::Ball;

/// (T′3): `g_ω(β) = e^{βτ_lo} (e^{βδ} − 1)/(βδ)`, δ = τ_hi − τ_lo; 1 at β = 0.
///
/// Preconditions: β ≥ 0, 0 ≤ τ_lo ≤ τ_hi, all finite.
pub fn omega_gain(beta: f64, tau_lo: f64, tau_hi: f64) -> f64 {
    (beta * tau_lo).exp() * exp_m1_ratio(beta * (tau_hi - tau_lo))
}

/// (T′4): `g_λ(β) = (e^{βτ_hi} − 1)/(βτ_hi)`; 1 at β = 0 or τ_hi = 0.
///
/// Preconditions: β ≥ 0, τ_hi ≥ 0, both finite.
pub fn lambda_gain(beta: f64, tau_hi: f64) -> f64 {
    exp_m1_ratio(beta * tau_hi)
}

/// [`omega_gain`] enclosed in ball arithmetic, for the rigorous check; δ is `τ_hi − τ_lo`.
pub fn omega_gain_ball(beta: f64, tau_lo: f64, tau_hi: f64) -> Ball {
    let b = Ball::exact(beta);
    let delta = Ball::exact(tau_hi) - Ball::exact(tau_lo);
    (b * Ball::exact(tau_lo)).exp() * (b * delta).exp_m1_ratio()
}

/// [`lambda_gain`] enclosed in ball arithmetic, for the rigorous check.
pub fn lambda_gain_ball(beta: f64, tau_hi: f64) -> Ball {
    (Ball::exact(beta) * Ball::exact(tau_hi)).exp_m1_ratio()
}

fn exp_m1_ratio(y: f64) -> f64 {
    if y == 0.0 {
        1.0
    } else {
        y.exp_m1() / y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed forms are the L1 norms of the weighted kernels, computed by quadrature.
    #[test]
    fn gains_are_the_l1_norms_of_the_weighted_kernels() {
        let (beta, lo, hi) = (0.01, 120.0, 180.0);
        let n = 200_000;
        let quad = |a: f64, b: f64, scale: f64| {
            let h = (b - a) / n as f64;
            (0..n).map(|i| (beta * (a + (i as f64 + 0.5) * h)).exp() * h).sum::<f64>() / scale
        };
        assert!((omega_gain(beta, lo, hi) - quad(lo, hi, hi - lo)).abs() < 1e-8);
        assert!((lambda_gain(beta, hi) - quad(0.0, hi, hi)).abs() < 1e-8);
    }

    #[test]
    fn beta_to_zero_recovers_the_unweighted_gains() {
        assert_eq!(omega_gain(0.0, 120.0, 180.0), 1.0);
        assert_eq!(lambda_gain(0.0, 180.0), 1.0);
        assert!((omega_gain(1e-12, 120.0, 180.0) - 1.0).abs() < 1e-9);
        assert!((lambda_gain(1e-12, 180.0) - 1.0).abs() < 1e-9);
        assert_eq!(omega_gain(0.01, 150.0, 150.0), (1.5f64).exp());
    }

    #[test]
    fn ball_gains_enclose_the_float_gains() {
        for (beta, lo, hi) in [(0.01, 120.0, 180.0), (0.1, 0.0, 60.0), (1e-9, 5.0, 5.0), (0.0, 1.0, 2.0)] {
            let g = omega_gain_ball(beta, lo, hi);
            assert!((g.mid - omega_gain(beta, lo, hi)).abs() <= g.rad.max(1e-15 * g.mid), "{beta} {lo} {hi}");
            assert!(g.rad < 1e-12 * g.mid.max(1.0));
            let l = lambda_gain_ball(beta, hi);
            assert!((l.mid - lambda_gain(beta, hi)).abs() <= l.rad.max(1e-15 * l.mid));
        }
    }
}
