//! Midpoint–radius ("ball") arithmetic: a floating-point value `mid` with a rigorous bound `rad`
//! on its distance from the exact value that the same formula takes on the same floating-point
//! inputs. Ω of (27) is assembled in it, so that the rigorous check of a certificate accounts
//! for every rounding made while forming Ω.
//!
//! Error model (Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., §2.2):
//! `fl(x op y) = (x op y)(1 + ε)`, `|ε| ≤ u = 2⁻⁵³`, plus an absolute error below
//! `2⁻¹⁰⁷⁴` when the result underflows. Fused multiply–adds and any order of summation only
//! satisfy these bounds more tightly. Every radius is itself computed in floating point and then
//! rounded up by [`upper_bound`], so the enclosures hold for the computed radii too.
//!
//! `Ball::exp` and `Ball::exp_m1_ratio` live with the other elementary functions in
//! [`crate::rigorous::elementary`], which builds them from these operations without the platform's libm.

use nalgebra::DMatrix;

/// The unit roundoff u = 2⁻⁵³ of IEEE double precision.
pub const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// γ_k = k u / (1 − k u) (Higham (3.8)), rounded up.
#[inline]
pub fn gamma(k: usize) -> f64 {
    let ku = k as f64 * UNIT_ROUNDOFF;
    ku / (1.0 - ku) * (1.0 + 4.0 * UNIT_ROUNDOFF)
}

/// An upper bound of an exact non-negative quantity whose floating-point evaluation, a formula
/// of sums and products of non-negative terms with at most `roundings` roundings on any path,
/// gave `computed`: then `computed ≥ exact (1 − u)^roundings`, so `exact ≤ computed (1 + γ_r)`;
/// two more roundings pay for this multiplication, and `roundings · 2⁻¹⁰²²` for underflow.
#[inline]
pub fn upper_bound(computed: f64, roundings: usize) -> f64 {
    computed * (1.0 + gamma(roundings + 4)) + roundings as f64 * f64::MIN_POSITIVE
}

/// A real number known to lie in `[mid − rad, mid + rad]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball {
    /// The floating-point midpoint.
    pub mid: f64,
    /// The radius, ≥ 0: the exact value is within `rad` of `mid`.
    pub rad: f64,
}

impl Ball {
    /// A floating-point input, taken as exact.
    #[inline]
    pub fn exact(x: f64) -> Self {
        Self { mid: x, rad: 0.0 }
    }

    /// Division by an exact, non-zero floating-point number.
    #[inline]
    pub fn div_exact(self, divisor: f64) -> Self {
        let mid = self.mid / divisor;
        Self { mid, rad: upper_bound(self.rad / divisor.abs() + gamma(1) * mid.abs(), 4) }
    }

    /// `√X` for `X ≥ 0`: `|√X − √x| ≤ r/√x` when `x > r`; otherwise `√X ∈ [0, √(x + r)]`.
    pub fn sqrt(self) -> Self {
        let mid = self.mid.max(0.0).sqrt();
        let rad = if self.mid > self.rad && mid > 0.0 {
            upper_bound(self.rad / mid * (1.0 + gamma(1)) + gamma(1) * mid, 8)
        } else {
            upper_bound((self.mid + self.rad).max(0.0).sqrt() * (1.0 + gamma(1)) + mid, 6)
        };
        Self { mid, rad }
    }
}

impl std::ops::Add for Ball {
    type Output = Ball;

    #[inline]
    fn add(self, other: Ball) -> Ball {
        let mid = self.mid + other.mid;
        Ball { mid, rad: upper_bound(self.rad + other.rad + gamma(1) * mid.abs(), 3) }
    }
}

impl std::ops::Neg for Ball {
    type Output = Ball;

    #[inline]
    fn neg(self) -> Ball {
        Ball { mid: -self.mid, rad: self.rad }
    }
}

impl std::ops::Sub for Ball {
    type Output = Ball;

    #[inline]
    fn sub(self, other: Ball) -> Ball {
        self + (-other)
    }
}

impl std::ops::Mul for Ball {
    type Output = Ball;

    /// `|XY − fl(xy)| ≤ |x| r_Y + |y| r_X + r_X r_Y + γ₁ |fl(xy)|`.
    #[inline]
    fn mul(self, other: Ball) -> Ball {
        let mid = self.mid * other.mid;
        let spread = self.mid.abs() * other.rad + other.mid.abs() * self.rad + self.rad * other.rad;
        Ball { mid, rad: upper_bound(spread + gamma(1) * mid.abs(), 7) }
    }
}

/// A matrix of balls, stored as a matrix of midpoints and a matrix of radii.
#[derive(Debug, Clone, PartialEq)]
pub struct BallMatrix {
    /// The midpoints.
    pub mid: DMatrix<f64>,
    /// The radii (non-negative), entry by entry.
    pub rad: DMatrix<f64>,
}

impl BallMatrix {
    /// A floating-point matrix, taken as exact.
    pub fn exact(mid: DMatrix<f64>) -> Self {
        let rad = DMatrix::zeros(mid.nrows(), mid.ncols());
        Self { mid, rad }
    }

    /// The exact `rows × cols` zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self::exact(DMatrix::zeros(rows, cols))
    }

    /// The exact `n × n` identity.
    pub fn identity(n: usize) -> Self {
        Self::exact(DMatrix::identity(n, n))
    }

    /// A column vector of balls.
    pub fn column(entries: &[Ball]) -> Self {
        Self {
            mid: DMatrix::from_iterator(entries.len(), 1, entries.iter().map(|b| b.mid)),
            rad: DMatrix::from_iterator(entries.len(), 1, entries.iter().map(|b| b.rad)),
        }
    }

    /// `diag(v)` for a vector of balls.
    pub fn diagonal(entries: &[Ball]) -> Self {
        let n = entries.len();
        let mut out = Self::zeros(n, n);
        for (i, b) in entries.iter().enumerate() {
            out.mid[(i, i)] = b.mid;
            out.rad[(i, i)] = b.rad;
        }
        out
    }

    /// The number of rows.
    pub fn nrows(&self) -> usize {
        self.mid.nrows()
    }

    /// The number of columns.
    pub fn ncols(&self) -> usize {
        self.mid.ncols()
    }

    /// `Aᵀ` (exact: no rounding).
    pub fn transpose(&self) -> Self {
        Self { mid: self.mid.transpose(), rad: self.rad.transpose() }
    }

    /// `−A` (exact: no rounding).
    pub fn neg(&self) -> Self {
        Self { mid: -&self.mid, rad: self.rad.clone() }
    }

    /// Exact zeros (mid and radius 0) stay exact: `0 + 0` and `0 · s` are exact, and keeping
    /// them lets [`BallMatrix::mul`] skip them.
    pub fn add(&self, other: &Self) -> Self {
        let mid = &self.mid + &other.mid;
        let spread = &self.rad + &other.rad;
        let rad = spread
            .zip_map(&mid, |s, m| if s == 0.0 && m == 0.0 { 0.0 } else { upper_bound(s + gamma(1) * m.abs(), 3) });
        Self { mid, rad }
    }

    /// `A − B`, as `A + (−B)`.
    pub fn sub(&self, other: &Self) -> Self {
        self.add(&other.neg())
    }

    /// `s A` for a ball scalar `s`.
    pub fn scale(&self, s: Ball) -> Self {
        let mid = &self.mid * s.mid;
        let rad = DMatrix::from_fn(self.nrows(), self.ncols(), |i, j| {
            let (a, r) = (self.mid[(i, j)], self.rad[(i, j)]);
            if a == 0.0 && r == 0.0 {
                return 0.0;
            }
            let spread = a.abs() * s.rad + s.mid.abs() * r + r * s.rad;
            upper_bound(spread + gamma(1) * mid[(i, j)].abs(), 7)
        });
        Self { mid, rad }
    }

    /// `AB` with `|ÂB̂ − fl(ab)| ≤ γ_m |a||b| + |a| r_B + r_A (|b| + r_B)` (Higham (3.13)),
    /// where m is the number of terms of the inner product that are not exactly zero: terms
    /// with a zero factor are skipped, which changes no rounding. Column j of the product is
    /// `Σ_k A[:, k] B[k, j]` over the structurally non-zero k, in increasing order.
    pub fn mul(&self, other: &Self) -> Self {
        let (rows, cols) = (self.nrows(), other.ncols());
        let a_columns = self.column_patterns();
        let b_columns = other.column_patterns();
        let mut mid = DMatrix::zeros(rows, cols);
        let mut rad = DMatrix::zeros(rows, cols);
        let mut abs_sum = vec![0.0; rows];
        let mut spread = vec![0.0; rows];
        for (j, b_pattern) in b_columns.iter().enumerate() {
            abs_sum.iter_mut().for_each(|x| *x = 0.0);
            spread.iter_mut().for_each(|x| *x = 0.0);
            let mut out = mid.column_mut(j);
            for &k in b_pattern {
                let (b, rb) = (other.mid[(k, j)], other.rad[(k, j)]);
                for &i in &a_columns[k] {
                    let (a, ra) = (self.mid[(i, k)], self.rad[(i, k)]);
                    out[i] += a * b;
                    abs_sum[i] += a.abs() * b.abs();
                    spread[i] += a.abs() * rb + ra * (b.abs() + rb);
                }
            }
            let m = b_pattern.len();
            let g = gamma(m);
            for i in 0..rows {
                rad[(i, j)] = upper_bound(g * abs_sum[i] + spread[i], m + 6);
            }
        }
        Self { mid, rad }
    }

    /// For each column, the rows where the midpoint or the radius is not zero.
    fn column_patterns(&self) -> Vec<Vec<usize>> {
        (0..self.ncols())
            .map(|j| (0..self.nrows()).filter(|&i| self.mid[(i, j)] != 0.0 || self.rad[(i, j)] != 0.0).collect())
            .collect()
    }

    /// The Kronecker product `A ⊗ B`: one product per entry.
    pub fn kron(&self, other: &Self) -> Self {
        let mid = self.mid.kronecker(&other.mid);
        let spread = self.mid.abs().kronecker(&other.rad)
            + self.rad.kronecker(&other.mid.abs())
            + self.rad.kronecker(&other.rad);
        let rad = spread.zip_map(&mid, |s, m| upper_bound(s + gamma(1) * m.abs(), 5));
        Self { mid, rad }
    }

    /// `blkdiag(A₁, …, A_k)`.
    pub fn block_diagonal(blocks: &[Self]) -> Self {
        let rows = blocks.iter().map(Self::nrows).sum();
        let cols = blocks.iter().map(Self::ncols).sum();
        let mut out = Self::zeros(rows, cols);
        let (mut r, mut c) = (0, 0);
        for b in blocks {
            out.set_block(r, c, b);
            r += b.nrows();
            c += b.ncols();
        }
        out
    }

    /// `[A₁ A₂ …]`, all with the same number of rows.
    pub fn hstack(blocks: &[Self]) -> Self {
        let rows = blocks.first().map_or(0, Self::nrows);
        let cols = blocks.iter().map(Self::ncols).sum();
        let mut out = Self::zeros(rows, cols);
        let mut c = 0;
        for b in blocks {
            out.set_block(0, c, b);
            c += b.ncols();
        }
        out
    }

    /// `[A₁; A₂; …]`, all with the same number of columns.
    pub fn vstack(blocks: &[Self]) -> Self {
        let rows = blocks.iter().map(Self::nrows).sum();
        let cols = blocks.first().map_or(0, Self::ncols);
        let mut out = Self::zeros(rows, cols);
        let mut r = 0;
        for b in blocks {
            out.set_block(r, 0, b);
            r += b.nrows();
        }
        out
    }

    /// `(A + Aᵀ)/2` of a matrix whose exact value is symmetric: each entry's two enclosures
    /// enclose the same number, so their mean does, with the mean's rounding added.
    pub fn symmetrize(&self) -> Self {
        let n = self.nrows();
        let mut out = self.clone();
        for i in 0..n {
            for j in 0..i {
                let mid = 0.5 * (self.mid[(i, j)] + self.mid[(j, i)]);
                let rad = upper_bound(
                    0.5 * (self.rad[(i, j)] + self.rad[(j, i)])
                        + 0.5 * (self.mid[(i, j)] - self.mid[(j, i)]).abs()
                        + gamma(1) * mid.abs(),
                    4,
                );
                for (r, c) in [(i, j), (j, i)] {
                    out.mid[(r, c)] = mid;
                    out.rad[(r, c)] = rad;
                }
            }
        }
        out
    }

    /// Overwrites the block starting at `(row0, col0)` with `block` (which must fit).
    pub fn set_block(&mut self, row0: usize, col0: usize, block: &Self) {
        let (r, c) = (block.nrows(), block.ncols());
        self.mid.view_mut((row0, col0), (r, c)).copy_from(&block.mid);
        self.rad.view_mut((row0, col0), (r, c)).copy_from(&block.rad);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::testing::{two_prod, two_sum};

    #[test]
    fn inexact_sum_is_enclosed_with_a_positive_radius() {
        let (hi, lo) = two_sum(0.1, 0.2);
        assert_ne!(lo, 0.0, "the test needs an inexact sum");
        let s = Ball::exact(0.1) + Ball::exact(0.2);
        assert!(((hi - s.mid) + lo).abs() <= s.rad);
        assert!(s.rad < 1e-15);
    }

    #[test]
    fn inexact_product_is_enclosed() {
        let (p, e) = two_prod(0.1, 0.3);
        assert_ne!(e, 0.0);
        let b = Ball::exact(0.1) * Ball::exact(0.3);
        assert!(((p - b.mid) + e).abs() <= b.rad);
    }

    #[test]
    fn matrix_product_radius_covers_the_exact_error() {
        let a = DMatrix::from_fn(5, 7, |i, j| 0.1 * (i as f64 + 1.0) - 0.3 * j as f64);
        let b = DMatrix::from_fn(7, 4, |i, j| 1.0 / (1.0 + i as f64 + 2.0 * j as f64));
        let c = BallMatrix::exact(a.clone()).mul(&BallMatrix::exact(b.clone()));
        for i in 0..5 {
            for j in 0..4 {
                // the exact inner product, accumulated as an unevaluated sum hi + lo
                let (mut hi, mut lo) = (0.0, 0.0);
                for k in 0..7 {
                    let (p, e) = two_prod(a[(i, k)], b[(k, j)]);
                    let (s, f) = two_sum(hi, p);
                    hi = s;
                    lo += f + e;
                }
                assert!(((hi - c.mid[(i, j)]) + lo).abs() <= c.rad[(i, j)]);
            }
        }
    }

    #[test]
    fn sqrt_encloses_the_root_of_every_point_of_the_ball() {
        let x = Ball { mid: 2.0, rad: 1e-6 };
        let r = x.sqrt();
        for y in [2.0f64 - 1e-6, 2.0, 2.0 + 1e-6] {
            assert!((y.sqrt() - r.mid).abs() <= r.rad);
        }
        let z = Ball { mid: 1e-20, rad: 1e-18 }.sqrt();
        assert!((1.01e-18f64.sqrt() - z.mid).abs() <= z.rad);
    }

    #[test]
    fn radii_propagate_through_products() {
        let a = BallMatrix { mid: DMatrix::from_element(2, 2, 1.0), rad: DMatrix::from_element(2, 2, 1e-3) };
        let p = a.mul(&a);
        // every entry is (1 ± 1e-3)(1 ± 1e-3) + (1 ± 1e-3)(1 ± 1e-3), exactly 2 at the midpoint
        let worst = 2.0 * (2e-3 + 1e-6);
        assert!(p.rad[(0, 0)] >= worst);
        assert!(p.rad[(0, 0)] <= worst * (1.0 + 1e-12));
    }

    #[test]
    fn kronecker_radius_is_one_rounding_per_entry() {
        let ones = BallMatrix::exact(DMatrix::from_element(1, 3, 1.0));
        let a = BallMatrix::exact(DMatrix::from_fn(2, 2, |i, j| (i + 2 * j) as f64 - 1.5));
        let k = a.kron(&ones);
        assert_eq!(k.mid, a.mid.kronecker(&ones.mid));
        for (r, m) in k.rad.iter().zip(k.mid.iter()) {
            assert!(*r <= 1.01 * UNIT_ROUNDOFF * m.abs() + 5.0 * f64::MIN_POSITIVE);
        }
    }
}
