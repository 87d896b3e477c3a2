//! Elementary functions enclosed without trusting the platform's mathematical library: `e^x`,
//! `(e^x − 1)/x`, `sin x`, `cos x` and `|(a, b)|` of a floating-point argument, as [`Ball`]s.
//!
//! Only IEEE 754 basic operations are used (`+ − × ÷ √`, correctly rounded by the standard,
//! and exact scaling by powers of two), with Higham's error model as stated in [`crate::rigorous::ball`]
//! (`|fl(y) − y| ≤ u|fl(y)|`, plus `2^{−1075}` below the normal range). The argument
//! (docs/elementary.md has it at length):
//!
//! 1. **Range reduction.** `x = k c + r`, `c = ln 2` (exp) or `c = π/2` (sin, cos), `k` an
//!    integer. `c` is split as `c₁ + c₂ (+ c₃ + c₄)`, the leading parts with enough trailing zero
//!    bits that `k c₁`, `k c₂`, `k c₃` are exact floating-point products for the `k` allowed
//!    here (the Cody–Waite constants of fdlibm); the remaining error `|c − Σ cᵢ| ≤ D` is a
//!    stated constant, checked by a test against `c` computed to 1400 bits. The computed r
//!    carries a bound of the subtractions' roundings plus `|k| D`.
//! 2. **Taylor polynomial with Lagrange remainder.** At the reduced midpoint r̃,
//!    `e^{r̃} = Σ_{j≤n} r̃^j/j! + θ |r̃|^{n+1} e^{|r̃|}/(n+1)!`, `|θ| ≤ 1`, and `sin r̃`, `cos r̃`
//!    equal their Taylor polynomials of degree n up to `|r̃|^{n+1}/(n+1)!` (every derivative is
//!    bounded by 1). The polynomial is evaluated by Horner's scheme in floating point with a
//!    rigorous running bound of its rounding errors (`horner`), its coefficients `fl(1/j!)`
//!    ([`INV_FACTORIALS`]) each within `u fl(1/j!)` of `1/j!`; the remainder, rounded up, and the
//!    reduced argument's own radius (through `e^{r̃}(e^ρ − 1)`, resp. 1-Lipschitz) are added.
//! 3. **Reconstruction.** `e^x = 2^k e^r` (exact scaling in the normal range), and `sin`, `cos`
//!    by the quadrant `k mod 4`.
//!
//! Outside the ranges where the reduction is proven (`|x| > 708` for exp, `|x| > 1.5·10⁶` for
//! sin and cos) the result is a true but wide enclosure (`[0, 2^{−1021}]`, `[−1, 1]`) or, where
//! e^x overflows, an infinite radius: the callers' checks then fail, never pass.

use crate::rigorous::ball::{upper_bound, Ball, UNIT_ROUNDOFF};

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

/// The degree of the Taylor polynomial of `e^r`, `|r| ≤ 0.35`: remainder `< 2·10⁻¹⁹`.
const EXP_DEGREE: usize = 14;
/// The degree of the series of `(e^y − 1)/y`, `|y| ≤ 1/2`: remainder `< 2·10⁻²¹`.
const RATIO_DEGREE: usize = 16;
/// The degree of the upper sum of `e^r − 1` in [`exp_m1_upper`].
const EXP_M1_DEGREE: usize = 10;
/// The number of odd terms of sin and even terms of cos, `|r| ≤ 0.79`: remainders `< 3·10⁻¹⁸`.
const TRIG_TERMS: usize = 9;

impl Ball {
    /// `e^X` for every X in the ball, without trusting the platform's `exp`: the midpoint's
    /// value enclosed by [`crate::exp`] (range reduction and a Taylor polynomial
    /// with its Lagrange remainder), widened by `e^x (e^r − 1)` for the radius r, since
    /// `e^{x ± r} ⊂ e^x [e^{−r}, e^r]`.
    pub fn exp(self) -> Self {
        let e = recentre(exp(self.mid), self.mid.exp());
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
        let y = self.mid;
        let q = recentre(exp_m1_ratio(y), if y == 0.0 { 1.0 } else { y.exp_m1() / y });
        if self.rad == 0.0 {
            return q;
        }
        let slope = exp_upper(upper_bound(self.mid.abs() + self.rad, 1));
        Self { mid: q.mid, rad: upper_bound(q.rad + self.rad * slope, 2) }
    }
}

/// The same enclosure about another centre: `[m − r, m + r] ⊂ [c ± (|c − m| + r)]`. The
/// callers centre their balls on the platform's value (`exp`, `sin`, `cos` of libm), which is
/// then used as a midpoint only, never trusted: the radius pays for its distance from the
/// enclosure computed here, whatever libm's accuracy. Keeping libm's midpoints keeps every
/// floating-point decision downstream (searches, subdivisions) where it was, and costs the
/// radius about one ulp. A non-finite centre keeps the enclosure as it is.
pub fn recentre(b: Ball, centre: f64) -> Ball {
    if !centre.is_finite() || !b.mid.is_finite() {
        return b;
    }
    Ball { mid: centre, rad: upper_bound((centre - b.mid).abs() + b.rad, 2) }
}

/// An integer near `y` (`|y| < 2⁵¹`) by IEEE arithmetic alone (`(y + 1.5·2⁵²) − 1.5·2⁵²`,
/// whose sum has no fraction bits). Any integer would do for correctness: the reductions
/// check the size of what is left.
#[inline]
fn nearest_integer(y: f64) -> f64 {
    const SHIFT: f64 = 6755399441055744.0;
    (y + SHIFT) - SHIFT
}

/// `2^k` for `−1022 ≤ k ≤ 1023`, exactly.
#[inline]
fn pow2(k: i64) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// `fl(1/j!)`, `j ≤ 20`: every `j!` here is an exact float (below 2⁵³ up to 18!; 19! and 20!
/// carry enough factors of two), so each entry is a correctly rounded quotient, within
/// `u · fl(1/j!)` of `1/j!` (checked against exact rationals by the test
/// `inverse_factorials_are_within_one_rounding`). Evaluated at compile time, in IEEE arithmetic.
pub const INV_FACTORIALS: [f64; 21] = inv_factorials();

const fn inv_factorials() -> [f64; 21] {
    let mut out = [1.0; 21];
    let mut factorial = 1.0;
    let mut j = 1;
    while j < 21 {
        factorial *= j as f64;
        out[j] = 1.0 / factorial;
        j += 1;
    }
    out
}

/// `±1/j!` as a ball: `fl(1/j!)` with radius `u fl(1/j!)` (0 for the exact 1, 1, 1/2).
#[inline]
fn coefficient(j: usize, negative: bool) -> Ball {
    let c = INV_FACTORIALS[j];
    Ball { mid: if negative { -c } else { c }, rad: if j <= 2 { 0.0 } else { UNIT_ROUNDOFF * c } }
}

/// `ρ^m / k!` rounded up, for `ρ ≥ 0`, `k ≤ 20`: m products and one by `fl(1/k!)` (an error of
/// at most u, counted as one more rounding).
fn power_over_factorial(rho: f64, m: usize, k: usize) -> f64 {
    // binary powering: at most 2 log₂ m + 1 ≤ m + 1 roundings of non-negative products
    let (mut t, mut base, mut e) = (1.0, rho, m);
    while e > 0 {
        if e & 1 == 1 {
            t *= base;
        }
        base *= base;
        e >>= 1;
    }
    upper_bound(t * INV_FACTORIALS[k], m + 2)
}

/// A ball with the same midpoint and `extra ≥ 0` added to the radius.
#[inline]
fn widen(b: Ball, extra: f64) -> Ball {
    Ball { mid: b.mid, rad: upper_bound(b.rad + extra, 1) }
}

/// The largest modulus of a point of the ball, rounded up.
#[inline]
fn magnitude(b: Ball) -> f64 {
    upper_bound(b.mid.abs() + b.rad, 1)
}

/// `x − k(c₁ + c₂ + … + tail)` with a bound of its error: each `k cᵢ` is exact (the callers'
/// ranges of k), so only the subtractions `sᵢ = fl(sᵢ₋₁ − k cᵢ)`, the product `t = fl(k tail)`
/// and the last difference round, each by at most u times its computed magnitude (plus
/// `2^{−1075}` below the normal range); `|k| residual` pays for the rest of the constant.
#[inline]
fn reduce(x: f64, k: f64, exact_parts: &[f64], inexact_tail: f64, residual: f64) -> Ball {
    let mut s = x;
    let mut magnitudes = 0.0;
    for &c in exact_parts {
        s -= k * c;
        magnitudes += s.abs();
    }
    let t = k * inexact_tail;
    let r = s - t;
    let n = exact_parts.len() + 2;
    let err = UNIT_ROUNDOFF * (magnitudes + t.abs() + r.abs()) + k.abs() * residual;
    Ball { mid: r, rad: upper_bound(err, n + 3) + n as f64 * f64::MIN_POSITIVE }
}

/// Horner's scheme `q = c₀ + x(c₁ + x(c₂ + … + x c_n))` in floating point at a float `x`, with
/// a rigorous bound `e` of `|q − Σ_j C_j x^j|`, `C_j` the exact coefficients of which `c(j)` are
/// the floats, each within `u|c(j)|`. A step `t = fl(x q)`, `q′ = fl(t + c_j)` errs by at most
/// `u(|t| + |q′|)` (round to nearest, |fl(y) − y| ≤ u|fl(y)|), and earlier errors are
/// multiplied by `|x|`, so the rounding error is at most `u μ`, `μ = Σ_j |x|^j (|t_j| + |q_j|)`,
/// accumulated as `μ ← |x| μ + |t| + |q′|`; the coefficients add `u Σ_j |c_j| |x|^j`. Both sums
/// have non-negative terms and 3n roundings on a path, paid by [`upper_bound`], which also pays
/// for underflow. The sums run beside q, off its chain of dependent operations.
#[inline]
fn horner(x: f64, n: usize, c: impl Fn(usize) -> f64) -> (f64, f64) {
    let ax = x.abs();
    let mut q = c(n);
    let (mut mu, mut nu) = (0.0, q.abs());
    for j in (0..n).rev() {
        let cj = c(j);
        let t = x * q;
        q = t + cj;
        mu = ax * mu + t.abs() + q.abs();
        nu = ax * nu + cj.abs();
    }
    (q, upper_bound(UNIT_ROUNDOFF * (mu + nu), 3 * n + 2))
}

/// `e^R` for every point R of the ball `r`, `|mid r| ≤ 1/2`: Horner for the Taylor polynomial of
/// degree n at the midpoint r̃, its remainder `|r̃|^{n+1} e^{|r̃|}/(n+1)! ≤ 1.65 |r̃|^{n+1}/(n+1)!`
/// (Lagrange), and `|e^R − e^{r̃}| ≤ e^{r̃}(e^{rad r} − 1)` for the ball's radius.
fn exp_taylor(r: Ball) -> Ball {
    let x = r.mid;
    debug_assert!(x.abs() <= 0.5);
    let (q, rounding) = horner(x, EXP_DEGREE, |j| INV_FACTORIALS[j]);
    let remainder = 1.65 * power_over_factorial(x.abs(), EXP_DEGREE + 1, EXP_DEGREE + 1);
    let err = upper_bound(rounding + remainder, 2);
    let spread = upper_bound(q.abs() + err, 1) * exp_m1_upper(r.rad);
    Ball { mid: q, rad: upper_bound(err + spread, 2) }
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
    let k = nearest_integer(x * std::f64::consts::LOG2_E);
    let r = reduce(x, k, &[LN2_HI], LN2_LO, LN2_RESIDUAL);
    if r.mid.abs() > 0.5 || r.rad > 0.5 {
        return Ball { mid: f64::INFINITY, rad: f64::INFINITY };
    }
    let e = exp_taylor(r);
    let scale = pow2(k as i64);
    // scaling by 2^k (k ≥ −1021, e^r ≥ 0.7) stays normal: exact. The radius's product is exact
    // too unless it is subnormal, when it is off by at most 2^{−1075}: one subnormal ulp pays
    // for that (and the sum is then exact).
    Ball { mid: e.mid * scale, rad: e.rad * scale + f64::from_bits(1) }
}

/// An upper bound of `e^r − 1` for `r ≥ 0` (∞ for ∞ or NaN). For `r ≤ 1/2` the Taylor sum
/// `r(1 + r/2(1 + r/3(… (1 + r/10))))` of positive terms, evaluated in floating point (three
/// roundings a step, 30 in all, paid by [`upper_bound`]), plus the remainder
/// `r^{11} e^r/11! ≤ 1.65 r^{11}/11!`: sharp to about `10⁻¹⁰` relative, so the radius of a
/// disc's exponential grows by `e^r − 1`, not more. Beyond, the upper end of [`exp`] minus 1.
pub fn exp_m1_upper(r: f64) -> f64 {
    if r.is_nan() {
        return f64::INFINITY;
    }
    if r <= 1.0 / 1048576.0 {
        // e^r − 1 − r − r²/2 = r³ Σ_j r^j/(j+3)! ≤ r³ e^r/6 ≤ r³/2 for r ≤ 2⁻²⁰
        let r = r.max(0.0);
        return upper_bound(r + 0.5 * r * r * (1.0 + r), 4);
    }
    if r <= 0.5 {
        let mut q = INV_FACTORIALS[EXP_M1_DEGREE];
        for j in (1..EXP_M1_DEGREE).rev() {
            q = INV_FACTORIALS[j] + r * q;
        }
        let tail = 1.65 * power_over_factorial(r, EXP_M1_DEGREE + 1, EXP_M1_DEGREE + 1);
        return upper_bound(r * q + tail, 3 * EXP_M1_DEGREE + 2);
    }
    let e = exp(r);
    upper_bound(upper_bound(e.mid + e.rad, 1) - 1.0, 1)
}

/// An upper bound of `e^x` for every `x ≤ x_up` (∞ for overflow or NaN).
pub fn exp_upper(x_up: f64) -> f64 {
    magnitude(exp(x_up))
}

/// `(e^y − 1)/y` (1 at y = 0) for a floating-point `y`. For `|y| ≤ 1/2` its own series
/// `Σ_j y^j/(j+1)!` (Horner, coefficients as balls), remainder `|y|^{n+1} e^{|y|}/(n+2)!`; beyond,
/// `(e^y − 1)/y` in ball arithmetic, where no cancellation is severe (`|e^y − 1| ≥ 0.39`).
pub fn exp_m1_ratio(y: f64) -> Ball {
    if y.is_nan() {
        return Ball { mid: f64::NAN, rad: f64::INFINITY };
    }
    if y.abs() <= 0.5 {
        let yb = Ball::exact(y);
        let mut q = coefficient(RATIO_DEGREE + 1, false);
        for j in (0..RATIO_DEGREE).rev() {
            q = coefficient(j + 1, false) + yb * q;
        }
        let tail = power_over_factorial(y.abs(), RATIO_DEGREE + 1, RATIO_DEGREE + 2);
        return widen(q, upper_bound(1.65 * tail, 1));
    }
    (exp(y) - Ball::exact(1.0)).div_exact(y)
}

/// `sin R` and `cos R` for every point R of the ball `r`, `|mid r| ≤ 0.8`: at the midpoint r̃,
/// `sin r̃ = r̃ P_s(r̃²)`, `cos r̃ = P_c(r̃²)`, `P_s = Σ_{j<n} (−1)^j z^j/(2j+1)!`,
/// `P_c = Σ_{j<n} (−1)^j z^j/(2j)!`, by [`horner`] at `z̃ = fl(r̃²)`; `|z̃ − r̃²| ≤ u z̃` moves
/// `P_s`, `P_c` by at most 0.2 and 0.6 times that (`|P_s′| ≤ 0.18`, `|P_c′| ≤ 0.56` on
/// `[0, 0.65]`); the remainders are `|r̃|^{2n+1}/(2n+1)!` and `|r̃|^{2n}/(2n)!` (every derivative
/// of sin and cos is bounded by 1; the terms of degree 2n and 2n − 1 vanish); and both
/// functions are 1-Lipschitz, so the ball's radius adds itself.
fn sin_cos_taylor(r: Ball) -> (Ball, Ball) {
    let x = r.mid;
    debug_assert!(x.abs() <= 0.8);
    let z = x * x;
    let dz = upper_bound(UNIT_ROUNDOFF * z, 1) + f64::MIN_POSITIVE;
    let last = TRIG_TERMS - 1;
    let sign = |j: usize| if j % 2 == 1 { -1.0 } else { 1.0 };
    let (ps, es) = horner(z, last, |j| sign(j) * INV_FACTORIALS[2 * j + 1]);
    let (pc, ec) = horner(z, last, |j| sign(j) * INV_FACTORIALS[2 * j]);
    let m = 2 * TRIG_TERMS;
    let sin = x * ps;
    let sin_err = UNIT_ROUNDOFF * sin.abs() + x.abs() * (es + 0.2 * dz) + power_over_factorial(x.abs(), m + 1, m + 1);
    let cos_err = ec + 0.6 * dz + power_over_factorial(x.abs(), m, m);
    (
        Ball { mid: sin, rad: upper_bound(sin_err + r.rad, 7) + f64::MIN_POSITIVE },
        Ball { mid: pc, rad: upper_bound(cos_err + r.rad, 5) },
    )
}

/// `(sin x, cos x)` for a floating-point `x` (exact input); `[−1, 1]` each beyond 1.5·10⁶.
pub fn sin_cos(x: f64) -> (Ball, Ball) {
    let unit = Ball { mid: 0.0, rad: 1.0 };
    if x == 0.0 {
        // exact, keeping the sign of a zero (sin(−0) = −0), as the callers' midpoints expect
        return (Ball::exact(x), Ball::exact(1.0));
    }
    if x.is_nan() || x.abs() > TRIG_LIMIT {
        return (unit, unit);
    }
    let k = nearest_integer(x * std::f64::consts::FRAC_2_PI);
    let r = reduce(x, k, &[PIO2_1, PIO2_2, PIO2_3], PIO2_3T, PIO2_RESIDUAL);
    if r.mid.abs() > 0.8 || r.rad > 0.01 {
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
    let sq = (sa * sa + sb * sb) * (1.0 - crate::rigorous::ball::gamma(4)) - 3.0 * f64::MIN_POSITIVE;
    let root = sq.max(0.0).sqrt() * (1.0 - crate::rigorous::ball::gamma(2));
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
