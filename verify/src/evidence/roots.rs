//! Characteristic roots of the loop when every delay is one constant τ, found by one routine:
//! Newton's method on the quasi-polynomial `f(s) = s + c₀ + Σ_k c_k e^{−sθ_k}` from given
//! starts, keeping the rightmost root it converges to. A search that converges nowhere says
//! so ([`NoRootFound`]); it never returns a sentinel that could pass a check.
//!
//! Two loops use it (`docs/refutations.md`, Section 6's γ = 0 claims), with `a = NK`:
//!
//! - γ = 1: `s + a + a e^{−sτ} − (a/2)(e^{−sτ_lo} + e^{−sτ_hi})` ([`Quasipolynomial::predictor`]);
//! - γ = 0: `s + a e^{−sτ}` ([`Quasipolynomial::uncompensated`]).
//!
//! The roots are floating-point estimates; `pfc_analysis::rigorous::roots` encloses a γ = 1 root in a
//! disc proven to hold exactly one ([`proven_root`]).

use nalgebra::Complex;
use pfc_analysis::rigorous::roots::{ConstantDelayLoop, RootEnclosure};
use thiserror::Error;

/// Newton's method converged to no root from any start: the decay rate is unknown.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("Newton's method found no characteristic root of {loop_}")]
pub struct NoRootFound {
    /// The loop searched, in words.
    pub loop_: String,
}

/// `f(s) = s + c₀ + Σ_k c_k e^{−sθ_k}`.
#[derive(Debug, Clone, PartialEq)]
pub struct Quasipolynomial {
    constant: f64,
    terms: Vec<(f64, f64)>,
    label: String,
    starts: Starts,
}

/// Where Newton's method starts.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Starts {
    /// 161 × 5 points: imaginary parts up to 40π/max(τ_lo, 1), real parts 0 to −0.02 and −a.
    Grid { a: f64, lo: f64 },
    /// One start in the region of the rightmost root of `s + a e^{−sτ}`: real in (−1/τ, 0)
    /// below aτ = 1/e, a complex pair with imaginary part in (0, π/τ) above.
    Uncompensated { a: f64, tau: f64 },
}

/// Newton steps per start (a double root, at aτ = 1/e for γ = 0, converges linearly).
const ITERATIONS: usize = 100;

/// A converged point counts as a root when `|f(s)|` is below this.
const RESIDUAL: f64 = 1e-10;

impl Quasipolynomial {
    /// The loop with γ = 1 and every delay equal to `tau`, the predictor on `[lo, hi]`.
    pub fn predictor(a: f64, tau: f64, lo: f64, hi: f64) -> Self {
        Self {
            constant: a,
            terms: vec![(a, tau), (-a / 2.0, lo), (-a / 2.0, hi)],
            label: format!(
                "s + a + a e^(−sτ) − (a/2)(e^(−sτ_lo) + e^(−sτ_hi)), a = {a}, τ = {tau} s on [{lo}, {hi}] s"
            ),
            starts: Starts::Grid { a, lo },
        }
    }

    /// The uncompensated loop (γ = 0) with every delay equal to `tau`: `ė = −a e(t − τ)`.
    pub fn uncompensated(a: f64, tau: f64) -> Self {
        Self {
            constant: 0.0,
            terms: vec![(a, tau)],
            label: format!("s + a e^(−sτ), a = {a}, τ = {tau} s"),
            starts: Starts::Uncompensated { a, tau },
        }
    }

    fn f(&self, s: Complex<f64>) -> Complex<f64> {
        self.terms.iter().fold(s + self.constant, |acc, (c, theta)| acc + (-s * *theta).exp() * *c)
    }

    fn df(&self, s: Complex<f64>) -> Complex<f64> {
        self.terms.iter().fold(Complex::new(1.0, 0.0), |acc, (c, theta)| acc - (-s * *theta).exp() * (*c * *theta))
    }

    fn starts(&self) -> Vec<Complex<f64>> {
        match self.starts {
            Starts::Grid { a, lo } => {
                let top = 40.0 * std::f64::consts::PI / lo.max(1.0);
                (0..=160)
                    .flat_map(|wi| {
                        (0..=4).map(move |si| {
                            let re = if si == 4 { -0.02 - a } else { -0.005 * si as f64 };
                            Complex::new(re, top * wi as f64 / 160.0)
                        })
                    })
                    .collect()
            }
            Starts::Uncompensated { a, tau } => vec![if a * tau <= (-1.0f64).exp() {
                Complex::new(-a, 0.0)
            } else {
                Complex::new(0.0, a.min(0.99 * std::f64::consts::PI / tau))
            }],
        }
    }

    /// Newton's method from one start; the point it settles at, if `f` vanishes there.
    fn newton(&self, mut s: Complex<f64>) -> Option<Complex<f64>> {
        for _ in 0..ITERATIONS {
            let step = self.f(s) / self.df(s);
            s -= step;
            if !s.re.is_finite() || step.norm() < 1e-14 * (1.0 + s.norm()) {
                break;
            }
        }
        (s.re.is_finite() && self.f(s).norm() < RESIDUAL && s.re < 1.0).then_some(Complex::new(s.re, s.im.abs()))
    }

    /// The rightmost root Newton's method converges to from the starts, imaginary part ≥ 0.
    pub fn rightmost_root(&self) -> Result<Complex<f64>, NoRootFound> {
        self.starts()
            .into_iter()
            .filter_map(|s| self.newton(s))
            .reduce(|best, s| if s.re > best.re { s } else { best })
            .ok_or_else(|| NoRootFound { loop_: self.label.clone() })
    }

    /// The decay rate of the loop: `−Re` of the rightmost root.
    pub fn decay_rate(&self) -> Result<f64, NoRootFound> {
        self.rightmost_root().map(|s| -s.re)
    }
}

/// The rightmost root of the γ = 1 loop with every delay equal to `tau`, enclosed in a disc
/// proven to hold exactly one root (`pfc_analysis::rigorous::roots`); `None` if the search or the proof fails.
pub fn proven_root(a: f64, tau: f64, lo: f64, hi: f64) -> Option<RootEnclosure> {
    let guess = Quasipolynomial::predictor(a, tau, lo, hi).rightmost_root().ok()?;
    ConstantDelayLoop { a, tau, lo, hi }.enclose(guess)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_bounds_leave_only_the_delay_free_root() {
        let rate = Quasipolynomial::predictor(0.02, 150.0, 150.0, 150.0).decay_rate().unwrap();
        assert!((rate - 0.02).abs() < 1e-9, "{rate}");
    }

    #[test]
    fn uncompensated_roots_match_the_known_limits() {
        // stability boundary aτ = π/2: a purely imaginary pair at ω = a
        let tau = 100.0;
        let a = std::f64::consts::FRAC_PI_2 / tau;
        let s = Quasipolynomial::uncompensated(a, tau).rightmost_root().unwrap();
        assert!(s.re.abs() < 1e-12 && (s.im - a).abs() < 1e-12, "{s}");
        // double real root s = −1/τ at aτ = 1/e: the fastest decay any gain reaches
        let rate = Quasipolynomial::uncompensated((-1.0f64).exp() / tau, tau).decay_rate().unwrap();
        assert!((rate - 1.0 / tau).abs() < 1e-6, "{rate}");
        // no delay: rate a
        assert!((Quasipolynomial::uncompensated(0.02, 1e-9).decay_rate().unwrap() - 0.02).abs() < 1e-9);
    }

    #[test]
    fn a_search_that_converges_nowhere_is_an_error_not_a_rate() {
        let broken = Quasipolynomial::predictor(f64::NAN, 150.0, 120.0, 180.0);
        let e = broken.decay_rate().unwrap_err();
        assert!(e.to_string().contains("no characteristic root"), "{e}");
    }
}
