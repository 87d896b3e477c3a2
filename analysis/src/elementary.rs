//! Elementary functions enclosed without trusting the platform's mathematical library: `e^x`,
//! `(e^x − 1)/x`, `sin x`, `cos x` and `|(a, b)|` of a floating-point argument, as [`Ball`]s.
//!
//! Only IEEE 754 basic operations are used (`+ − × ÷ √`, correctly rounded by the standard,
//! and exact scaling by powers of two), each inside [`Ball`] arithmetic, whose error model is
//! stated in [`crate::ball`]. The argument (docs/elementary.md has it at length):
//!
//! 1. **Range reduction.** `x = k c + r`, `c = ln 2` (exp) or `c = π/2` (sin, cos), `k` an
//!    integer. `c` is split as `c₁ + c₂ (+ c₃ + c₄)`, the leading parts with enough trailing zero
//!    bits that `k c₁`, `k c₂`, `k c₃` are exact floating-point products for the `k` allowed
//!    here (the Cody–Waite constants of fdlibm); the remaining error `|c − Σ cᵢ| ≤ D` is a
//!    stated constant, checked by a test against `c` computed in exact rational arithmetic.
//!    `r` is then formed in [`Ball`] arithmetic, with `|k| D` added to its radius.
//! 2. **Taylor polynomial with Lagrange remainder.** For every real `R` with `|R| ≤ ρ`,
//!    `e^R = Σ_{j≤n} R^j/j! + θ ρ^{n+1} e^ρ/(n+1)!` and `sin R`, `cos R` equal their Taylor
//!    polynomials of degree `n` up to `ρ^{n+1}/(n+1)!` (every derivative is bounded by 1),
//!    `|θ| ≤ 1`. The polynomial is evaluated in [`Ball`] arithmetic in Horner form with exact
//!    integer divisors (`1 + R(1 + R/2(1 + R/3(…)))`), so no coefficient is rounded, and the
//!    remainder bound, rounded up, is added to the radius. `ρ = |mid(r)| + rad(r)`, so the
//!    enclosure holds for the exact reduced argument wherever it lies in its ball.
//! 3. **Reconstruction.** `e^x = 2^k e^r` (exact scaling in the normal range), and `sin`, `cos`
//!    by the quadrant `k mod 4`.
//!
//! Outside the ranges where the reduction is proven (`|x| > 708` for exp, `|x| > 1.5·10⁶` for
//! sin and cos) the result is a true but wide enclosure (`[0, 2^{−1021}]`, `[−1, 1]`) or, where
//! e^x overflows, an infinite radius: the callers' checks then fail, never pass.

use crate::ball::{upper_bound, Ball};

/// The leading part of `ln 2 = LN2_HI + LN2_LO + δ`, `|δ| ≤ LN2_RESIDUAL` (fdlibm's `ln2_hi`):
/// 32 significant bits, so `k · LN2_HI` is exact for `|k| < 2²¹`.
pub const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
/// The second part of ln 2 (fdlibm's `ln2_lo`).
pub const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);
/// A bound of `|ln 2 − LN2_HI − LN2_LO|` (the test `ln2_split_is_within_its_residual` checks it
/// against ln 2 computed to 240 bits; the true value is about 5.5·10⁻²⁷).
pub const LN2_RESIDUAL: f64 = 2e-26;

/// The leading part of `π/2 = PIO2_1 + PIO2_2 + PIO2_3 + PIO2_3T + δ`, `|δ| ≤ PIO2_RESIDUAL`
/// (fdlibm's `__ieee754_rem_pio2` constants). `PIO2_1`, `PIO2_2`, `PIO2_3` have 31, 32 and 28
/// significant bits, so `k · PIO2_i` is exact for `|k| < 2²⁰`.
pub const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
/// The second part of π/2.
pub const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
/// The third part of π/2.
pub const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
/// The fourth part of π/2 (inexact products: charged in ball arithmetic).
pub const PIO2_3T: f64 = f64::from_bits(0x397B_839A_2520_49C1);
/// A bound of `|π/2 − PIO2_1 − PIO2_2 − PIO2_3 − PIO2_3T|` (checked by the test
/// `pio2_split_is_within_its_residual` against π computed to 240 bits).
pub const PIO2_RESIDUAL: f64 = 1e-46;

/// The largest |x| for which exp reduces its argument (`|k| ≤ 1022`, 2^k normal).
const EXP_LIMIT: f64 = 708.0;
/// The largest |x| for which sin and cos reduce their argument (`|k| < 2²⁰`).
const TRIG_LIMIT: f64 = 1.5e6;

/// The degree of the Taylor polynomial of `e^r`, `|r| ≤ 0.35`: remainder `< 10⁻²²`.
const EXP_DEGREE: usize = 16;
/// The number of odd terms of sin and even terms of cos, `|r| ≤ 0.79`: remainders `< 3·10⁻¹⁸`.
const TRIG_TERMS: usize = 9;

impl Ball {
    /// `e^X` for every X in the ball, without trusting the platform's `exp`: the midpoint's
    /// value enclosed by [`crate::exp`] (range reduction and a Taylor polynomial
    /// with its Lagrange remainder), widened by `e^x (e^r − 1)` for the radius r, since
    /// `e^{x ± r} ⊂ e^x [e^{−r}, e^r]`.
    pub fn exp(self) -> Self {
        let e = exp(self.mid);
        if self.rad == 0.0 {
            return e;
        }
        let spread = upper_bound(e.mid.abs() + e.rad, 1) * exp_m1_upper(self.rad);
        Self { mid: e.mid, rad: upper_bound(e.rad + spread, 2) }
    }

    /// `(e^Y − 1)/Y` (1 at Y = 0) for every Y in the ball: the gain factor of an exponentially
    /// weighted window. The midpoint's value by [`crate::exp_m1_ratio`] (its own
    /// series near 0, no platform `expm1`); the derivative `Σ_j j y^{j−1}/(j+1)!` is at most
    /// `e^{|y|}`, so the radius r adds at most `r e^{|y| + r}`.
    pub fn exp_m1_ratio(self) -> Self {
        let q = exp_m1_ratio(self.mid);
        if self.rad == 0.0 {
            return q;
        }
        let slope = exp_upper(upper_bound(self.mid.abs() + self.rad, 1));
        Self { mid: q.mid, rad: upper_bound(q.rad + self.rad * slope, 2) }
    }
}

/// `2^k` for `−1022 ≤ k ≤ 1023`, exactly.
fn pow2(k: i64) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// `ρ^m / m!` rounded up, for `ρ ≥ 0` (m + 1 roundings of non-negative products and exact
/// divisions' roundings, all counted).
fn power_over_factorial(rho: f64, m: usize) -> f64 {
    let mut t = 1.0;
    for j in 1..=m {
        t = t * rho / j as f64;
    }
    upper_bound(t, 2 * m + 1)
}

/// A ball with the same midpoint and `extra ≥ 0` added to the radius.
fn widen(b: Ball, extra: f64) -> Ball {
    Ball { mid: b.mid, rad: upper_bound(b.rad + extra, 1) }
}

/// The largest modulus of a point of the ball, rounded up.
fn magnitude(b: Ball) -> f64 {
    upper_bound(b.mid.abs() + b.rad, 1)
}

/// `x − k(c₁ + c₂ + …)` in ball arithmetic, each `k cᵢ` exact (the callers' ranges of k), plus
/// `|k| residual` for the rest of the constant.
fn reduce(x: f64, k: f64, exact_parts: &[f64], inexact_tail: f64, residual: f64) -> Ball {
    let mut r = Ball::exact(x);
    for &c in exact_parts {
        r = r - Ball::exact(k * c);
    }
    r = r - Ball::exact(k) * Ball::exact(inexact_tail);
    widen(r, upper_bound(k.abs() * residual, 1))
}

/// `e^r` for every point of `r`, `|r| ≤ 1/2`: Horner with exact divisors plus the remainder
/// `ρ^{n+1} e^ρ/(n+1)!`, `e^ρ ≤ 1.65`.
fn exp_taylor(r: Ball) -> Ball {
    let rho = magnitude(r);
    debug_assert!(rho <= 0.5);
    let one = Ball::exact(1.0);
    let mut q = one;
    for j in (1..=EXP_DEGREE).rev() {
        q = one + (r * q).div_exact(j as f64);
    }
    widen(q, upper_bound(1.65 * power_over_factorial(rho, EXP_DEGREE + 1), 1))
}

/// `e^x` for a floating-point `x` (exact input).
pub fn exp(x: f64) -> Ball {
    if x.is_nan() || x > EXP_LIMIT {
        return Ball { mid: f64::INFINITY, rad: f64::INFINITY };
    }
    if x < -EXP_LIMIT {
        // 0 < e^x < e^{−708} < 2^{−1021}
        let tiny = pow2(-1021);
        return Ball { mid: 0.0, rad: tiny };
    }
    let k = (x * std::f64::consts::LOG2_E).round();
    let r = reduce(x, k, &[LN2_HI], LN2_LO, LN2_RESIDUAL);
    if magnitude(r) > 0.5 {
        return Ball { mid: f64::INFINITY, rad: f64::INFINITY };
    }
    let e = exp_taylor(r);
    let scale = pow2(k as i64);
    // scaling by 2^k (k ≥ −1021, e^r ≥ 0.7) stays normal: exact. The radius's product is exact
    // too unless it is subnormal, when it is off by at most 2^{−1075}: one subnormal ulp pays
    // for that (and the sum is then exact).
    Ball { mid: e.mid * scale, rad: e.rad * scale + f64::from_bits(1) }
}

/// An upper bound of `e^r − 1` for `r ≥ 0` (∞ for ∞ or NaN): `r + 0.825 r²` when `r ≤ 1/2`
/// (`e^r − 1 − r = r² Σ r^j/(j+2)! ≤ r² e^r/2`), else the upper end of [`exp`] minus 1.
pub fn exp_m1_upper(r: f64) -> f64 {
    if r.is_nan() {
        return f64::INFINITY;
    }
    if r <= 0.5 {
        return upper_bound(r + 0.825 * r * r, 3);
    }
    let e = exp(r);
    upper_bound(upper_bound(e.mid + e.rad, 1) - 1.0, 1)
}

/// An upper bound of `e^x` for every `x ≤ x_up` (∞ for overflow or NaN).
pub fn exp_upper(x_up: f64) -> f64 {
    magnitude(exp(x_up))
}

/// `(e^y − 1)/y` (1 at y = 0) for a floating-point `y`. For `|y| ≤ 1/2` its own series
/// `Σ_j y^j/(j+1)!` (Horner `1 + y/2(1 + y/3(…))`), remainder `|y|^{n+1} e^{|y|}/(n+2)!`; beyond,
/// `(e^y − 1)/y` in ball arithmetic, where no cancellation is severe (`|e^y − 1| ≥ 0.39`).
pub fn exp_m1_ratio(y: f64) -> Ball {
    if y.is_nan() {
        return Ball { mid: f64::NAN, rad: f64::INFINITY };
    }
    if y.abs() <= 0.5 {
        let yb = Ball::exact(y);
        let one = Ball::exact(1.0);
        let mut q = one;
        for j in (1..=EXP_DEGREE).rev() {
            q = one + (yb * q).div_exact((j + 1) as f64);
        }
        let tail = power_over_factorial(y.abs(), EXP_DEGREE + 1) / (EXP_DEGREE + 2) as f64;
        return widen(q, upper_bound(1.65 * tail, 2));
    }
    (exp(y) - Ball::exact(1.0)).div_exact(y)
}

/// `sin r` and `cos r` for every point of `r`, `|r| ≤ 0.8`: `r(1 − r²/(2·3)(1 − r²/(4·5)(…)))`
/// and `1 − r²/(1·2)(1 − r²/(3·4)(…))`, remainders `ρ^{2n+1}/(2n+1)!` and `ρ^{2n}/(2n)!`.
fn sin_cos_taylor(r: Ball) -> (Ball, Ball) {
    let rho = magnitude(r);
    debug_assert!(rho <= 0.8);
    let z = r * r;
    let one = Ball::exact(1.0);
    let (mut s, mut c) = (one, one);
    for j in (1..TRIG_TERMS).rev() {
        let j = j as f64;
        s = one - (z * s).div_exact((2.0 * j) * (2.0 * j + 1.0));
        c = one - (z * c).div_exact((2.0 * j - 1.0) * (2.0 * j));
    }
    let sin = widen(r * s, power_over_factorial(rho, 2 * TRIG_TERMS + 1));
    let cos = widen(c, power_over_factorial(rho, 2 * TRIG_TERMS));
    (sin, cos)
}

/// `(sin x, cos x)` for a floating-point `x` (exact input); `[−1, 1]` each beyond 1.5·10⁶.
pub fn sin_cos(x: f64) -> (Ball, Ball) {
    let unit = Ball { mid: 0.0, rad: 1.0 };
    if !(x.abs() <= TRIG_LIMIT) {
        return (unit, unit);
    }
    let k = (x * std::f64::consts::FRAC_2_PI).round();
    let r = reduce(x, k, &[PIO2_1, PIO2_2, PIO2_3], PIO2_3T, PIO2_RESIDUAL);
    if magnitude(r) > 0.8 {
        return (unit, unit);
    }
    let (s, c) = sin_cos_taylor(r);
    // sin(r + kπ/2), cos(r + kπ/2) by the quadrant
    match (k as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// An upper bound of `√(a² + b²)`, without the platform's `hypot`: squares, sum and root,
/// correctly rounded, then rounded up, with exact power-of-two scaling out of the range where
/// the squares could overflow or lose more than an absolute `2^{−1074}` each to underflow.
pub fn hypot_upper(a: f64, b: f64) -> f64 {
    let (a, b) = (a.abs(), b.abs());
    let m = a.max(b);
    if a.is_nan() || b.is_nan() || m.is_infinite() {
        return f64::INFINITY;
    }
    if m == 0.0 {
        return 0.0;
    }
    let (scale, unscale) = scaling(m);
    let (a, b) = (a * scale, b * scale);
    let sq = upper_bound(a * a + b * b, 3);
    upper_bound(upper_bound(sq.sqrt(), 1) * unscale, 1)
}

/// A lower bound of `√(a² + b²)`: the root of the sum rounded down, never below `max(|a|, |b|)`.
pub fn hypot_lower(a: f64, b: f64) -> f64 {
    let (a, b) = (a.abs(), b.abs());
    let m = a.max(b);
    if a.is_nan() || b.is_nan() {
        return 0.0;
    }
    if m == 0.0 || m.is_infinite() {
        return m;
    }
    let (scale, unscale) = scaling(m);
    let (sa, sb) = (a * scale, b * scale);
    // the squares' and the sum's roundings (γ₃ relative) and the underflow of the smaller square
    let sq = (sa * sa + sb * sb) * (1.0 - crate::ball::gamma(4)) - 3.0 * f64::MIN_POSITIVE;
    let root = sq.max(0.0).sqrt() * (1.0 - crate::ball::gamma(2));
    // unscaling by a power of two is exact, or loses at most 2^{−1074} to underflow
    (root * unscale - f64::MIN_POSITIVE).max(m)
}

/// Powers of two `(s, 1/s)` that bring `m` into `[2^{−500}, 2^{500}]` (`(1, 1)` if it is).
fn scaling(m: f64) -> (f64, f64) {
    if m > pow2(500) {
        (pow2(-600), pow2(600))
    } else if m < pow2(-500) {
        (pow2(600), pow2(-600))
    } else {
        (1.0, 1.0)
    }
}
