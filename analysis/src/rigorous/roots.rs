//! Proven characteristic roots of the constant-delay loop: with every delay equal to τ, the
//! shape error obeys `ẇ = −a w − a w(t−τ) + (a/2)(w(t−τ_lo) + w(t−τ_hi))`, `a = NK`
//! (`docs/refutations.md`), whose characteristic function is
//! `f(s) = s + a + a e^{−sτ} − (a/2)(e^{−sτ_lo} + e^{−sτ_hi})`.
//!
//! A disc `|s − m| ≤ r` holds exactly one root when the simplified Newton map
//! `N(s) = s − f(s)/f′(m)` maps it into itself and contracts it (Banach's fixed-point theorem,
//! the disc form of Krawczyk's test): `|f(m)|/|f′(m)| + r·E(r)/|f′(m)| < r`, with
//! `E(r) ≥ sup_{|s−m|≤r} |f′(s) − f′(m)|`. Since `|e^{−(s−m)θ} − 1| ≤ e^{rθ} − 1`,
//! `E(r) = aτ|e^{−mτ}|(e^{rτ} − 1) + (a/2)(τ_lo|e^{−mτ_lo}|(e^{rτ_lo} − 1) + τ_hi|e^{−mτ_hi}|(e^{rτ_hi} − 1))`.
//!
//! Rounding: f(m) and f′(m) are evaluated in floating point; their errors are bounded by
//! `16u(1 + |m|τ_max)` times the sum of the magnitudes of their terms (the `|m|τ` factor covers
//! the rounding of the exponent's argument), assuming the platform's `exp`, `cos` and `sin`
//! are accurate to 1 ulp, as for the weighted gains. The test compares with these bounds
//! added against it, and E(r) is rounded up generously (factor 1 + 1e-12).

use nalgebra::Complex;
use serde::Serialize;

/// A disc of the complex plane proven to hold exactly one root of f.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RootEnclosure {
    /// The real part of the disc's centre (1/s).
    pub re: f64,
    /// The imaginary part of the disc's centre (1/s).
    pub im: f64,
    /// The disc's radius (1/s).
    pub radius: f64,
}

impl RootEnclosure {
    /// The largest real part any point of the disc has.
    pub fn re_upper(&self) -> f64 {
        self.re + self.radius
    }

    /// The smallest real part any point of the disc has.
    pub fn re_lower(&self) -> f64 {
        self.re - self.radius
    }
}

/// The constant-delay quasi-polynomial of the loop with every delay equal to `tau`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantDelayLoop {
    /// `a = NK` (1/s).
    pub a: f64,
    /// The common constant delay τ (s).
    pub tau: f64,
    /// The lower delay bound τ_lo (s), as the controller's predictor terms use it.
    pub lo: f64,
    /// The upper delay bound τ_hi (s), as the controller's predictor terms use it.
    pub hi: f64,
}

const U: f64 = f64::EPSILON / 2.0;

impl ConstantDelayLoop {
    fn e(s: Complex<f64>, t: f64) -> Complex<f64> {
        (-s * t).exp()
    }

    /// `(f(s), f′(s))` and bounds of their rounding errors.
    fn eval(&self, s: Complex<f64>) -> (Complex<f64>, f64, Complex<f64>, f64) {
        let (a, tau, lo, hi) = (self.a, self.tau, self.lo, self.hi);
        let (et, el, eh) = (Self::e(s, tau), Self::e(s, lo), Self::e(s, hi));
        let f = s + a + et * a - (el + eh) * (a / 2.0);
        let df = Complex::new(1.0, 0.0) - et * (a * tau) + (el * lo + eh * hi) * (a / 2.0);
        let scale = 16.0 * U * (1.0 + s.norm() * tau.max(hi));
        let f_err = scale * (s.norm() + a + a * et.norm() + 0.5 * a * (el.norm() + eh.norm()));
        let df_err = scale * (1.0 + a * tau * et.norm() + 0.5 * a * (lo * el.norm() + hi * eh.norm()));
        (f, f_err, df, df_err)
    }

    /// `E(r)` of the module doc, rounded up.
    fn derivative_spread(&self, m: Complex<f64>, r: f64) -> f64 {
        let term = |theta: f64| theta * Self::e(m, theta).norm() * (r * theta).exp_m1();
        (self.a * term(self.tau) + 0.5 * self.a * (term(self.lo) + term(self.hi))) * (1.0 + 1e-12) + f64::MIN_POSITIVE
    }

    /// Newton's method from `guess`, then the disc test at radii from 1e-12 to 1e-4 relative to
    /// |m| (+ 1e-12 absolute); `None` if Newton does not settle or no radius passes.
    pub fn enclose(&self, guess: Complex<f64>) -> Option<RootEnclosure> {
        let mut m = guess;
        for _ in 0..100 {
            let (f, _, df, _) = self.eval(m);
            let step = f / df;
            m -= step;
            if !m.re.is_finite() {
                return None;
            }
            if step.norm() <= 1e-15 * m.norm().max(1e-3) {
                break;
            }
        }
        let (f, f_err, df, df_err) = self.eval(m);
        let d = df.norm() - df_err;
        if d <= 0.0 {
            return None;
        }
        let offset = (f.norm() + f_err) / d;
        for k in 0..=8 {
            let r = (m.norm() * 10f64.powi(-12 + k) + 1e-12).max(2.0 * offset);
            if offset + r * self.derivative_spread(m, r) / d < r * (1.0 - 1e-12) {
                return Some(RootEnclosure { re: m.re, im: m.im, radius: r });
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The root the report's Theorem-2 refutation rests on: N = 4, K = 5e-3, every delay at
    /// τ_lo = 125.06 s of [125.06, 174.94] s: −5.80e-3 ± 0.0256i, right of −β = −0.01.
    #[test]
    fn the_theorem2_counterexample_root_is_enclosed_right_of_minus_beta() {
        let l = ConstantDelayLoop { a: 0.02, tau: 125.06, lo: 125.06, hi: 174.94 };
        let root = l.enclose(Complex::new(-5.8e-3, 0.0256)).expect("a proven disc");
        assert!(root.radius < 1e-9, "{root:?}");
        assert!(root.re_lower() > -0.01, "{root:?}");
        assert!((root.im - 0.0256).abs() < 1e-3, "{root:?}");
    }

    /// The test can fail: a point that is not near a root is not enclosed, and a disc from a
    /// wrong model (a perturbed a) does not contain the true root's center.
    #[test]
    fn no_disc_is_claimed_where_there_is_no_root() {
        let l = ConstantDelayLoop { a: 0.02, tau: 125.06, lo: 125.06, hi: 174.94 };
        let true_root = l.enclose(Complex::new(-5.8e-3, 0.0256)).unwrap();
        let other = ConstantDelayLoop { a: 0.021, ..l }.enclose(Complex::new(-5.8e-3, 0.0256)).unwrap();
        let distance = ((true_root.re - other.re).powi(2) + (true_root.im - other.im).powi(2)).sqrt();
        assert!(distance > true_root.radius + other.radius, "distinct models give disjoint discs");
        // a function with no root near the start: Newton wanders off or the test fails
        let far = ConstantDelayLoop { a: 1e-9, tau: 1.0, lo: 1.0, hi: 1.0 };
        let r = far.enclose(Complex::new(5.0, 5.0));
        assert!(r.is_none_or(|r| (r.re + 1e-9).abs() < 1e-6 && r.im.abs() < 1e-6), "{r:?}");
    }
}
