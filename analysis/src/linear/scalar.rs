//! The characteristic functions of the linearised loop with every pair at one delay τ
//! (docs/limits.md §1): the shape function (L1) `f(s) = s + a h_f(s)`,
//! `h_f(s) = 1 + e^{−sτ} − m(s)`, and the rigid-mode function (L2) `g(s) = s + a h_g(s)`,
//! `h_g(s) = 1 − m(s)`, with `a = NK` and `m(s) = ½(e^{−sτ_lo} + e^{−sτ_hi})`.
//!
//! Roots are enclosed for a whole interval of gains at once: with the parameter p a real ball
//! (p = a in the form `s + p h(s)`, or p = ε = 1/a in the form `ε s + h(s)`, which holds the
//! limit a → ∞ at ε = 0), the disc `|s − m| ≤ r` holds exactly one root for every p in the
//! ball when `|Y q_P(m)| + |1 − Y q′_P(D)| r < r`, `Y = 1/q′(m)` at the ball's centre
//! (Krawczyk's test in one variable, Banach form; q_P and q′_P in ball arithmetic).

use super::eigen::RootDisc;
use crate::rigorous::cball::CBall;
use nalgebra::Complex;
use serde::Serialize;

/// `h(s) = Σ_k c_k e^{−sθ_k}`, real coefficients, delays θ_k ≥ 0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExpSum {
    terms: Vec<(f64, f64)>,
}

impl ExpSum {
    /// `h_f` of the shape function (L1) with every pair at τ and predictor bounds `lo`, `hi`.
    pub fn shape(tau: f64, lo: f64, hi: f64) -> Self {
        Self { terms: vec![(1.0, 0.0), (1.0, tau), (-0.5, lo), (-0.5, hi)] }
    }

    /// `h_g` of the rigid-mode function (L2) with predictor bounds `lo`, `hi`.
    pub fn rigid(lo: f64, hi: f64) -> Self {
        Self { terms: vec![(1.0, 0.0), (-0.5, lo), (-0.5, hi)] }
    }

    /// `h(s)` in floating point.
    pub fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        self.terms.iter().map(|&(c, t)| (-s * t).exp() * c).sum()
    }

    /// `h′(s)` in floating point.
    pub fn derivative(&self, s: Complex<f64>) -> Complex<f64> {
        self.terms.iter().map(|&(c, t)| (-s * t).exp() * (-c * t)).sum()
    }

    /// `h(S)` for every s in the disc.
    pub fn eval_ball(&self, s: CBall) -> CBall {
        self.terms.iter().map(|&(c, t)| s.exp_delay(t).scale(c)).sum()
    }

    /// `h′(S)` for every s in the disc.
    pub fn derivative_ball(&self, s: CBall) -> CBall {
        self.terms.iter().map(|&(c, t)| s.exp_delay(t).scale(-c * t)).sum()
    }

    /// `h(x)` for a real x, enclosed.
    pub fn real_ball(&self, x: f64) -> CBall {
        self.eval_ball(CBall::real(x))
    }

    /// `Σ_k |c_k| e^{σθ_k}`: on `Re s ≥ −σ`, `|h(s)|` is at most this.
    pub fn modulus_bound(&self, sigma: f64) -> f64 {
        self.terms.iter().map(|&(c, t)| c.abs() * (sigma * t).exp()).sum()
    }

    /// The largest delay θ_k.
    pub fn longest_delay(&self) -> f64 {
        self.terms.iter().map(|t| t.1).fold(0.0, f64::max)
    }
}

/// How the gain enters: `s + a h(s)` or, for large gains, `ε s + h(s)` with ε = 1/a.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GainForm {
    /// `q(s) = s + a h(s)`, a = NK.
    Gain,
    /// `p(s) = ε s + h(s)`, ε = 1/(NK): at ε = 0 the limit of infinite gain.
    InverseGain,
}

/// `q(s)` and `q′(s)` of the form at parameter p, floating point.
fn value(h: &ExpSum, form: GainForm, p: f64, s: Complex<f64>) -> (Complex<f64>, Complex<f64>) {
    match form {
        GainForm::Gain => (s + h.eval(s) * p, Complex::new(1.0, 0.0) + h.derivative(s) * p),
        GainForm::InverseGain => (s * p + h.eval(s), h.derivative(s) + p),
    }
}

/// `q_P(S)` and `q′_P(S)` in ball arithmetic.
fn value_ball(h: &ExpSum, form: GainForm, p: CBall, s: CBall) -> (CBall, CBall) {
    match form {
        GainForm::Gain => (s + p * h.eval_ball(s), CBall::real(1.0) + p * h.derivative_ball(s)),
        GainForm::InverseGain => (p * s + h.eval_ball(s), p + h.derivative_ball(s)),
    }
}

/// Newton's method on the form at the exact parameter p; `None` if it does not settle.
pub fn newton(h: &ExpSum, form: GainForm, p: f64, guess: Complex<f64>) -> Option<Complex<f64>> {
    let mut s = guess;
    for _ in 0..80 {
        let (q, dq) = value(h, form, p, s);
        let step = q / dq;
        s -= step;
        if !(s.re.is_finite() && s.im.is_finite()) {
            return None;
        }
        if step.norm() <= 1e-15 * s.norm().max(1e-9) {
            return Some(s);
        }
    }
    let (q, dq) = value(h, form, p, s);
    ((q / dq).norm() <= 1e-12 * s.norm().max(1e-9)).then_some(s)
}

/// The roots of `s + a h(s)` with `Re s ≥ −sigma` and `Im s ≥ 0` that Newton's method finds
/// from a grid of starts (floating point, de-duplicated, rightmost first). Every such root has
/// `|s| ≤ a Σ|c_k| e^{σθ_k}`, which bounds the grid. The zero root, if any, is dropped.
pub fn roots_right_of(h: &ExpSum, a: f64, sigma: f64) -> Vec<Complex<f64>> {
    let reach = a * h.modulus_bound(sigma);
    let spacing = std::f64::consts::PI / h.longest_delay().max(1e-9);
    let rows = ((reach / spacing).ceil() as usize).clamp(1, 200);
    let mut found: Vec<Complex<f64>> = Vec::new();
    for row in 0..=rows {
        let im = (row as f64 * spacing).min(reach);
        for re in [-sigma, -0.5 * sigma, 0.0, 0.5 * sigma] {
            let Some(s) = newton(h, GainForm::Gain, a, Complex::new(re, im)) else { continue };
            let s = if s.im < 0.0 { s.conj() } else { s };
            let zero = s.norm() <= 1e-9 * a.max(1e-12);
            if zero || s.re < -sigma || found.iter().any(|f| (f - s).norm() <= 1e-9 * s.norm()) {
                continue;
            }
            found.push(s);
        }
    }
    found.sort_by(|x, y| y.re.total_cmp(&x.re));
    found
}

/// Krawczyk's test (module doc) on the disc of radius r about m for every parameter in the
/// real ball `p`: `Some(contraction)` if it passes.
pub fn check_disc(h: &ExpSum, form: GainForm, p: CBall, m: Complex<f64>, r: f64) -> Option<f64> {
    let (_, dq) = value(h, form, p.mid.re, m);
    let y = CBall::exact(Complex::new(1.0, 0.0) / dq);
    let (q_m, _) = value_ball(h, form, p, CBall::exact(m));
    let (_, dq_disc) = value_ball(h, form, p, CBall::disc(m, r));
    let offset = (y * q_m).abs_upper();
    let contraction = (CBall::real(1.0) - y * dq_disc).abs_upper();
    (contraction < 1.0 && crate::rigorous::ball::upper_bound(offset + contraction * r, 4) < r).then_some(contraction)
}

/// The smallest disc about the root near `guess` (Newton at the ball's centre) that passes
/// [`check_disc`] for every parameter in `p`, trying radii from 1e-13 |m| up to `max_radius`.
pub fn enclose(h: &ExpSum, form: GainForm, p: CBall, guess: Complex<f64>, max_radius: f64) -> Option<RootDisc> {
    let m = newton(h, form, p.mid.re, guess)?;
    let mut r = 1e-13 * m.norm().max(1e-9);
    while r <= max_radius {
        if check_disc(h, form, p, m, r).is_some() {
            return Some(RootDisc { re: m.re, im: m.im, radius: r });
        }
        r *= 4.0;
    }
    None
}

/// The real ball that holds every point of `[lo, hi]` (centre rounded, radius rounded up).
pub fn interval_ball(lo: f64, hi: f64) -> CBall {
    let mid = 0.5 * (lo + hi);
    let rad = crate::rigorous::ball::upper_bound((hi - mid).max(mid - lo), 2);
    CBall::disc(Complex::new(mid, 0.0), rad)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The refutation of Theorem 2 (docs/refutations.md §3): N = 4, K = 5e-3, every delay at
    /// τ_lo = 125.06 s of [125.06, 174.94] s, the root −5.80e-3 + 0.0256i.
    #[test]
    fn the_shape_root_of_the_theorem2_refutation_is_found_and_enclosed() {
        let h = ExpSum::shape(125.06, 125.06, 174.94);
        let roots = roots_right_of(&h, 0.02, 0.01);
        let best = roots[0];
        assert!((best.re + 5.80e-3).abs() < 1e-4 && (best.im - 0.0256).abs() < 1e-3, "{roots:?}");
        let disc = enclose(&h, GainForm::Gain, CBall::real(0.02), best, 1e-3).unwrap();
        assert!(disc.radius < 1e-12 && disc.right_of(-0.01), "{disc:?}");
    }

    /// One disc for a whole interval of gains: the root moves continuously with a, and the
    /// disc that holds it for every a in [0.019, 0.021] is wider than the one for a = 0.02.
    #[test]
    fn a_disc_holds_a_root_for_every_gain_of_an_interval() {
        let h = ExpSum::shape(125.06, 125.06, 174.94);
        let point = enclose(&h, GainForm::Gain, CBall::real(0.02), Complex::new(-5.8e-3, 0.0256), 1e-2).unwrap();
        let wide =
            enclose(&h, GainForm::Gain, interval_ball(0.019, 0.021), Complex::new(-5.8e-3, 0.0256), 1e-2).unwrap();
        assert!(wide.radius > 1e3 * point.radius, "{wide:?} vs {point:?}");
        for a in [0.019, 0.0195, 0.02, 0.0205, 0.021] {
            let s = newton(&h, GainForm::Gain, a, Complex::new(-5.8e-3, 0.0256)).unwrap();
            assert!((s - Complex::new(wide.re, wide.im)).norm() <= wide.radius, "a = {a}: {s}");
        }
    }

    /// The inverse-gain form at ε = 0 is the infinite-gain limit h(s) = 0, and it agrees with
    /// the gain form at ε = 1/a.
    #[test]
    fn the_inverse_gain_form_matches_the_gain_form_and_holds_the_limit() {
        let h = ExpSum::shape(120.0, 120.0, 180.0);
        let a = 4.0;
        let direct = roots_right_of(&h, a, 0.01)[0];
        let inverse = newton(&h, GainForm::InverseGain, 1.0 / a, direct).unwrap();
        assert!((direct - inverse).norm() < 1e-12);
        let limit = enclose(&h, GainForm::InverseGain, CBall::real(0.0), direct, 1e-3).unwrap();
        assert!(h.eval(Complex::new(limit.re, limit.im)).norm() < 1e-12);
    }

    /// A radius below the Newton offset does not pass: the test can fail.
    #[test]
    fn a_disc_too_small_for_its_offset_fails_the_check() {
        let h = ExpSum::shape(125.06, 125.06, 174.94);
        let off = Complex::new(-5.8e-3, 0.0256);
        assert!(check_disc(&h, GainForm::Gain, CBall::real(0.02), off, 1e-9).is_none());
    }
}
