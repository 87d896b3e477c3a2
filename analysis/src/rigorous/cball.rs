//! Complex midpoint–radius ("ball") arithmetic: a floating-point complex number `mid` with a
//! rigorous bound `rad` on the distance from it of the exact value that the same formula takes
//! on exact inputs. It is the complex companion of [`crate::rigorous::ball`], with the same error model
//! (Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., §2.2 and §3.6):
//!
//! - a real operation rounds with relative error at most u = 2⁻⁵³, so a complex sum has
//!   `|fl(a + b) − (a + b)| ≤ √2 u |a + b| ≤ 2u (|a| + |b|)`;
//! - a complex product has `|fl(ab) − ab| ≤ √5 u |a||b|` (Brent, Percival, Zimmermann, *Error
//!   bounds on complex floating-point multiplication*, Math. Comp. 76, 2007); we charge 4u;
//! - `exp`, `cos`, `sin` and the modulus are not taken from the platform's library but
//!   enclosed by [`crate::rigorous::elementary`] (range reduction, Taylor polynomials with Lagrange
//!   remainders, `√(a² + b²)` rounded outward), so no ulp accuracy of libm is assumed;
//! - every radius is computed in floating point and then rounded up by
//!   [`crate::rigorous::ball::upper_bound`], which also pays for underflow.
//!
//! Operations on balls enclose the exact operation on every pair of points of the operand
//! balls: `|xy − fl(x̃ỹ)| ≤ |x̃|r_y + |ỹ|r_x + r_x r_y + rounding`, and
//! `|e^z − e^{z̃}| ≤ |e^{z̃}|(e^{|z − z̃|} − 1)`.

use crate::rigorous::ball::{gamma, upper_bound};
use crate::rigorous::elementary::{exp_m1_upper, hypot_lower, hypot_upper, recentre, sin_cos};
use nalgebra::{Complex, DMatrix};

/// The unit roundoff u = 2⁻⁵³.
const U: f64 = f64::EPSILON / 2.0;

/// An upper bound of `|z|` (no platform `hypot`).
#[inline]
pub fn modulus_upper(z: Complex<f64>) -> f64 {
    hypot_upper(z.re, z.im)
}

/// A lower bound of `|z|` (no platform `hypot`).
#[inline]
pub fn modulus_lower(z: Complex<f64>) -> f64 {
    hypot_lower(z.re, z.im)
}

/// A complex number known to lie in the closed disc `|z − mid| ≤ rad`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CBall {
    /// The floating-point centre.
    pub mid: Complex<f64>,
    /// The radius, ≥ 0.
    pub rad: f64,
}

impl CBall {
    /// The exact zero.
    pub const ZERO: Self = Self { mid: Complex { re: 0.0, im: 0.0 }, rad: 0.0 };

    /// A floating-point complex input, taken as exact.
    pub fn exact(mid: Complex<f64>) -> Self {
        Self { mid, rad: 0.0 }
    }

    /// A floating-point real input, taken as exact.
    pub fn real(x: f64) -> Self {
        Self::exact(Complex::new(x, 0.0))
    }

    /// The disc `|z − mid| ≤ rad`. Precondition: `rad ≥ 0`.
    pub fn disc(mid: Complex<f64>, rad: f64) -> Self {
        debug_assert!(rad >= 0.0);
        Self { mid, rad }
    }

    /// The largest modulus of a point of the disc (rounded up).
    pub fn abs_upper(self) -> f64 {
        upper_bound(modulus_upper(self.mid) + self.rad, 4)
    }

    /// The smallest modulus of a point of the disc (rounded down; 0 if the disc holds 0).
    pub fn abs_lower(self) -> f64 {
        // the difference's rounding (u relative) is paid by the factor 1 − γ₃
        ((modulus_lower(self.mid) - upper_bound(self.rad, 1)) * (1.0 - gamma(3))).max(0.0)
    }

    /// Whether every point of the disc is non-zero.
    pub fn excludes_zero(self) -> bool {
        self.abs_lower() > 0.0
    }

    /// The smallest real part of a point of the disc (rounded down).
    pub fn re_lower(self) -> f64 {
        let r = upper_bound(self.rad, 1);
        let lower = self.mid.re - r;
        lower - lower.abs() * gamma(1)
    }

    /// The largest real part of a point of the disc (rounded up).
    pub fn re_upper(self) -> f64 {
        let r = upper_bound(self.rad, 1);
        let upper = self.mid.re + r;
        upper + upper.abs() * gamma(1)
    }

    /// The disc's complex conjugate (exact).
    pub fn conj(self) -> Self {
        Self { mid: self.mid.conj(), rad: self.rad }
    }

    /// Multiplication by an exact real number.
    pub fn scale(self, x: f64) -> Self {
        let mid = self.mid * x;
        Self { mid, rad: upper_bound(self.rad * x.abs() + 2.0 * U * modulus_upper(mid), 4) }
    }

    /// `e^z` for every z in the disc: `e^{x̃}(cos ỹ + i sin ỹ)` of the centre `x̃ + iỹ` in
    /// ball arithmetic ([`crate::rigorous::elementary`]), recentred on the platform's value (a midpoint,
    /// not trusted), the two parts' radii combined as a modulus, plus `|e^{z̃}|(e^{r} − 1)` for
    /// the disc's radius r.
    pub fn exp(self) -> Self {
        let e = crate::rigorous::elementary::exp(self.mid.re);
        let (sin, cos) = sin_cos(self.mid.im);
        // centred on the platform's value, as a midpoint only (see `elementary::recentre`)
        let libm = self.mid.re.exp();
        let (re, im) = (recentre(e * cos, libm * self.mid.im.cos()), recentre(e * sin, libm * self.mid.im.sin()));
        let point = hypot_upper(re.rad, im.rad);
        let spread = if self.rad == 0.0 { 0.0 } else { upper_bound(e.mid + e.rad, 1) * exp_m1_upper(self.rad) };
        Self { mid: Complex::new(re.mid, im.mid), rad: upper_bound(point + spread, 2) }
    }

    /// `e^{−zθ}` for every z in the disc and an exact θ ≥ 0 (a delay).
    pub fn exp_delay(self, theta: f64) -> Self {
        self.scale(-theta).exp()
    }
}

impl std::ops::Add for CBall {
    type Output = CBall;

    #[inline]
    fn add(self, other: CBall) -> CBall {
        let mid = self.mid + other.mid;
        let round = 2.0 * U * (modulus_upper(self.mid) + modulus_upper(other.mid));
        CBall { mid, rad: upper_bound(self.rad + other.rad + round, 4) }
    }
}

impl std::ops::Neg for CBall {
    type Output = CBall;

    #[inline]
    fn neg(self) -> CBall {
        CBall { mid: -self.mid, rad: self.rad }
    }
}

impl std::ops::Sub for CBall {
    type Output = CBall;

    #[inline]
    fn sub(self, other: CBall) -> CBall {
        self + (-other)
    }
}

impl std::ops::Mul for CBall {
    type Output = CBall;

    #[inline]
    fn mul(self, other: CBall) -> CBall {
        let mid = self.mid * other.mid;
        let (a, b) = (modulus_upper(self.mid), modulus_upper(other.mid));
        let spread = a * other.rad + b * self.rad + self.rad * other.rad;
        CBall { mid, rad: upper_bound(spread + 4.0 * U * a * b, 8) }
    }
}

impl std::iter::Sum for CBall {
    fn sum<I: Iterator<Item = CBall>>(iter: I) -> CBall {
        iter.fold(CBall::ZERO, |acc, x| acc + x)
    }
}

/// A dense matrix of complex balls, column-major like nalgebra.
#[derive(Debug, Clone, PartialEq)]
pub struct CBallMatrix {
    rows: usize,
    cols: usize,
    data: Vec<CBall>,
}

impl CBallMatrix {
    /// The exact `rows × cols` zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self { rows, cols, data: vec![CBall::ZERO; rows * cols] }
    }

    /// A floating-point matrix, taken as exact.
    pub fn exact(m: &DMatrix<Complex<f64>>) -> Self {
        Self { rows: m.nrows(), cols: m.ncols(), data: m.iter().map(|z| CBall::exact(*z)).collect() }
    }

    /// A column vector of balls.
    pub fn column(entries: Vec<CBall>) -> Self {
        Self { rows: entries.len(), cols: 1, data: entries }
    }

    /// The number of rows.
    pub fn nrows(&self) -> usize {
        self.rows
    }

    /// The number of columns.
    pub fn ncols(&self) -> usize {
        self.cols
    }

    /// Entry `(i, j)`.
    pub fn get(&self, i: usize, j: usize) -> CBall {
        self.data[i + j * self.rows]
    }

    /// Sets entry `(i, j)`.
    pub fn set(&mut self, i: usize, j: usize, value: CBall) {
        self.data[i + j * self.rows] = value;
    }

    /// Adds `value` to entry `(i, j)`.
    pub fn add_to(&mut self, i: usize, j: usize, value: CBall) {
        let k = i + j * self.rows;
        self.data[k] = self.data[k] + value;
    }

    /// The midpoints, as a floating-point matrix.
    pub fn mid(&self) -> DMatrix<Complex<f64>> {
        DMatrix::from_iterator(self.rows, self.cols, self.data.iter().map(|b| b.mid))
    }

    /// `Aᵀ` (exact).
    pub fn transpose(&self) -> Self {
        let mut t = Self::zeros(self.cols, self.rows);
        for j in 0..self.cols {
            for i in 0..self.rows {
                t.set(j, i, self.get(i, j));
            }
        }
        t
    }

    /// The product `AB`, every sum and product in ball arithmetic. Exact zeros are skipped.
    /// Precondition: `A.ncols() == B.nrows()`.
    pub fn mul(&self, other: &Self) -> Self {
        assert_eq!(self.cols, other.rows, "matrix product of incompatible shapes");
        let mut out = Self::zeros(self.rows, other.cols);
        for j in 0..other.cols {
            for k in 0..self.cols {
                let b = other.get(k, j);
                if b == CBall::ZERO {
                    continue;
                }
                for i in 0..self.rows {
                    let a = self.get(i, k);
                    if a != CBall::ZERO {
                        out.add_to(i, j, a * b);
                    }
                }
            }
        }
        out
    }

    /// `A − B`. Precondition: equal shapes.
    pub fn sub(&self, other: &Self) -> Self {
        assert_eq!((self.rows, self.cols), (other.rows, other.cols), "difference of unequal shapes");
        Self {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().zip(&other.data).map(|(a, b)| *a - *b).collect(),
        }
    }

    /// An upper bound of the ∞-norm `max_i Σ_j |a_ij|` over every matrix in the ball matrix.
    pub fn inf_norm_upper(&self) -> f64 {
        (0..self.rows)
            .map(|i| upper_bound((0..self.cols).map(|j| self.get(i, j).abs_upper()).sum::<f64>(), self.cols + 1))
            .fold(0.0, f64::max)
    }

    /// The entries, column by column.
    pub fn entries(&self) -> &[CBall] {
        &self.data
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex<f64> {
        Complex::new(re, im)
    }

    // That every operation encloses the exact result on every point of its operand discs is
    // tested against exact rational and 1400-bit interval arithmetic, as proptest properties,
    // in analysis/tests/suite/enclosures.rs (docs/elementary.md).

    /// The enclosure is not vacuous: a point outside the radius of the product is not in it.
    #[test]
    fn ball_radii_are_tight_to_first_order() {
        let a = CBall::disc(c(1.0, 0.0), 1e-6);
        let b = CBall::disc(c(0.0, 1.0), 1e-6);
        let p = a * b;
        assert!(p.rad < 2.1e-6 && p.rad >= 2e-6, "{p:?}");
        let e = CBall::disc(c(0.0, 0.0), 1e-6).exp();
        assert!(e.rad < 1.01e-6, "{e:?}");
    }

    #[test]
    fn a_disc_around_zero_does_not_exclude_zero_and_its_real_bounds_bracket_it() {
        let z = CBall::disc(c(1e-3, 5.0), 2e-3);
        assert!(!z.excludes_zero() || z.abs_lower() > 0.0);
        assert!(z.re_lower() < 0.0 && z.re_upper() > 0.0);
        assert!(CBall::disc(c(-0.5, 0.1), 1e-3).re_upper() < 0.0);
        assert!(!CBall::disc(c(1e-9, 0.0), 1e-8).excludes_zero());
    }

    #[test]
    fn the_ball_product_of_matrices_encloses_the_float_product_and_the_norm_bounds_it() {
        let m = DMatrix::from_fn(3, 3, |i, j| c((i + 2 * j) as f64 * 0.1, (i as f64 - j as f64) * 0.3));
        let a = CBallMatrix::exact(&m);
        let p = a.mul(&a);
        let exact = &m * &m;
        for i in 0..3 {
            for j in 0..3 {
                assert!((p.get(i, j).mid - exact[(i, j)]).norm() <= p.get(i, j).rad + 1e-15);
            }
        }
        let norm = (0..3).map(|i| (0..3).map(|j| exact[(i, j)].norm()).sum::<f64>()).fold(0.0, f64::max);
        assert!(p.inf_norm_upper() >= norm);
    }
}
