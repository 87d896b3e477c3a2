//! The nominal map of Theorem L (docs/theorem-l.md §1): the linearised loop in tracking form,
//! with the Lemma-1 mismatch signals ω̄ as inputs and the relative velocities ψ̄ as outputs,
//!
//! ```text
//! M(s) = σ₁(s) (L₀ + σ₂(s) u fᵀ),   σ₁(s) = s/(s + a),   σ₂(s) = a m(s) / (C g(s)),      (TL4)
//! ```
//!
//! 2N̄ × 2N̄, with constant `L₀ = E B`, `u = E r`, f (every ordered pair (k, i) in the order of
//! (9), agent i seeing k): `B` maps ω̄ to the forcing `a r_j w_j + (Kδ/2) Ω_j` of each agent
//! (`Ω_j = Σ_{k≠j} ω_kj`, `w_j = (δ/2C) Σ_{k≠j} r_k·ω_kj`), `r` stacks the rigid rotation,
//! `fᵀω̄ = a Σ_j |c̃_j|² w_j + (Kδ/2) Σ_j r_j·Ω_j` drives the formation angle, and E takes the
//! relative differences `z_k − z_i` of pair (k, i). The shape displacement is `N(s)ω̄ =
//! P B ω̄ /(s + a)` (TL5): P removes the rotation, the only place g enters.

use super::model::pair_index;
use crate::rigorous::ball::upper_bound;
use crate::rigorous::cball::{modulus_lower, modulus_upper, CBall, CBallMatrix};
use nalgebra::{Complex, DMatrix, DVector};
use pfc_models::{DelayBounds, Formation};

/// The constants of (TL4) for one formation, gain and delay interval, enclosed.
#[derive(Debug, Clone)]
pub struct NominalLoop {
    n: usize,
    gain: f64,
    bounds: DelayBounds,
    /// `a = NK`, enclosed.
    a: CBall,
    /// `C = Σ_k |c̃_k|²`, enclosed.
    norm2: CBall,
    /// `L₀ = E B` (2N̄ × 2N̄), real.
    l0: CBallMatrix,
    /// `u = E r` (2N̄).
    u: Vec<CBall>,
    /// f (2N̄).
    f: Vec<CBall>,
    /// B (2N × 2N̄).
    b: CBallMatrix,
}

impl NominalLoop {
    /// The nominal map of `formation` with gain K and predictor bounds `bounds` (δ > 0 is not
    /// required: at δ = 0 the mismatch vanishes and M = 0).
    pub fn new(formation: &Formation, gain: f64, bounds: DelayBounds) -> Self {
        let n = formation.n();
        let pairs = n * (n - 1);
        let centred = super::model::centred_target(formation);
        let norm2: CBall = centred.iter().map(|[x, y]| *x * *x + *y * *y).sum();
        let r: Vec<[CBall; 2]> = centred.iter().map(|[x, y]| [-*y, *x]).collect();
        let a = CBall::real(n as f64) * CBall::real(gain);
        let delta = CBall::real(bounds.hi()) - CBall::real(bounds.lo());
        let half_k_delta = CBall::real(0.5 * gain) * delta;
        let w_weight = delta * reciprocal(norm2.scale(2.0)); // δ/(2C)
        let mut b = CBallMatrix::zeros(2 * n, 2 * pairs);
        let mut f = vec![CBall::ZERO; 2 * pairs];
        for i in 0..n {
            for k in (0..n).filter(|&k| k != i) {
                let p = pair_index(n, k, i);
                let c2 = centred[i][0] * centred[i][0] + centred[i][1] * centred[i][1];
                for q in 0..2 {
                    // w_i picks up (δ/2C) r_k·ω_p; agent i's forcing a r_i w_i and (Kδ/2) ω_p
                    let w_coefficient = w_weight * r[k][q];
                    for (row, r_i) in r[i].iter().enumerate() {
                        let mut entry = a * *r_i * w_coefficient;
                        if row == q {
                            entry = entry + half_k_delta;
                        }
                        b.set(2 * i + row, 2 * p + q, entry);
                    }
                    f[2 * p + q] = a * c2 * w_coefficient + half_k_delta * r[i][q];
                }
            }
        }
        let r_flat: Vec<CBall> = r.iter().flat_map(|v| v.iter().copied()).collect();
        let e = difference_matrix(n);
        let l0 = e.mul(&b);
        let u = e.mul(&CBallMatrix::column(r_flat)).entries().to_vec();
        Self { n, gain, bounds, a, norm2, l0, u, f, b }
    }

    /// N, the number of agents.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The gain K.
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// The predictor bounds.
    pub fn bounds(&self) -> DelayBounds {
        self.bounds
    }

    /// `a = NK`, enclosed.
    pub fn a(&self) -> CBall {
        self.a
    }

    /// `L₀ = M(∞)`, the feedthrough (enclosed).
    pub fn feedthrough(&self) -> &CBallMatrix {
        &self.l0
    }

    /// E of (TL4): pair (k, i)'s rows take `z_k − z_i` (exact).
    pub fn difference(&self) -> CBallMatrix {
        difference_matrix(self.n)
    }

    /// `u` and `f` of the rank-one term.
    pub fn rank_one(&self) -> (&[CBall], &[CBall]) {
        (&self.u, &self.f)
    }

    /// B of (TL5) (enclosed).
    pub fn forcing(&self) -> &CBallMatrix {
        &self.b
    }

    /// `σ₁(S) = S/(S + a)` and `σ₂(S) = a m(S)/(C g(S))` for every s in the disc, or `None`
    /// when the disc meets a zero of `s + a` or of g.
    pub fn sigmas(&self, s: CBall) -> Option<(CBall, CBall)> {
        let (lo, hi) = (self.bounds.lo(), self.bounds.hi());
        let m = (s.exp_delay(lo) + s.exp_delay(hi)).scale(0.5);
        let g = s + self.a * (CBall::real(1.0) - m);
        let s_plus_a = s + self.a;
        if !(g.excludes_zero() && s_plus_a.excludes_zero()) {
            return None;
        }
        Some((s * reciprocal(s_plus_a), self.a * m * reciprocal(self.norm2 * g)))
    }

    /// M(s) of (TL4) in floating point.
    pub fn matrix(&self, s: Complex<f64>) -> Option<DMatrix<Complex<f64>>> {
        let (s1, s2) = self.sigmas(CBall::exact(s))?;
        let (s1, s2) = (s1.mid, s2.mid);
        let p = self.l0.nrows();
        Some(DMatrix::from_fn(p, p, |i, j| s1 * (self.l0.get(i, j).mid + s2 * self.u[i].mid * self.f[j].mid)))
    }

    /// `‖B‖_F`, rounded up: a bound of `‖P B‖_F` in the constant c of Theorem L.
    pub fn forcing_frobenius_upper(&self) -> f64 {
        let sum: f64 = self.b.entries().iter().map(|e| e.abs_upper().powi(2)).sum();
        upper_bound(upper_bound(sum, self.b.entries().len() + 2).sqrt(), 2)
    }

    /// `M(s)` applied to a vector (floating point), for power iterations.
    pub fn apply(&self, s1: Complex<f64>, s2: Complex<f64>, x: &DVector<Complex<f64>>) -> DVector<Complex<f64>> {
        let mid = self.l0.mid();
        let ft: Complex<f64> = self.f.iter().zip(x.iter()).map(|(f, x)| f.mid * x).sum();
        (&mid * x + DVector::from_iterator(x.len(), self.u.iter().map(|u| u.mid * s2 * ft))) * s1
    }
}

/// The reciprocal of a disc that excludes 0: `|1/Z − 1/z| ≤ r/(|z|(|z| − r))`, plus rounding.
pub fn reciprocal(z: CBall) -> CBall {
    let lower = z.abs_lower();
    let mid = Complex::new(1.0, 0.0) / z.mid;
    let rad = if lower > 0.0 { z.rad / (modulus_lower(z.mid) * lower) } else { f64::INFINITY };
    CBall::disc(mid, upper_bound(rad + 4.0 * f64::EPSILON * modulus_upper(mid), 6))
}

/// E: row block of pair (k, i) is `+I` at agent k, `−I` at agent i (exact).
fn difference_matrix(n: usize) -> CBallMatrix {
    let pairs = n * (n - 1);
    let mut e = CBallMatrix::zeros(2 * pairs, 2 * n);
    for i in 0..n {
        for k in (0..n).filter(|&k| k != i) {
            let p = pair_index(n, k, i);
            for q in 0..2 {
                e.set(2 * p + q, 2 * k + q, CBall::real(1.0));
                e.set(2 * p + q, 2 * i + q, CBall::real(-1.0));
            }
        }
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::model::{LinearisedLoop, PairDelays};

    /// (TL4) against (L7): with constant delays the Lemma-1 operator of pair (k, i) is
    /// `Δ_ki(s) = (2/δ)(e^{−sτ_ki} − m(s))/s`, and the loop `ω̄ = Δ(s) M(s) ω̄` has the roots of
    /// the relative characteristic matrix: `det(I − Δ(s)M(s))` vanishes where `det Δ̂(s)` does.
    #[test]
    fn the_nominal_map_closed_with_constant_delays_has_the_roots_of_the_linearised_loop() {
        let f = Formation::circle(4, 6.0).unwrap();
        let bounds = DelayBounds::new(140.0, 160.0).unwrap();
        let taus: Vec<f64> = (0..12).map(|a| 150.0 + 10.0 * (((a * 7) % 11) as f64 / 10.0 - 0.5)).collect();
        let loop_ = LinearisedLoop::new(&f, 5e-3, bounds, PairDelays::new(4, taus.clone()).unwrap()).unwrap();
        let leak = crate::linear::prove_leak(&loop_, Complex::new(-0.00457, 0.0341)).unwrap();
        let s = Complex::new(leak.root.re, leak.root.im);
        let nominal = NominalLoop::new(&f, 5e-3, bounds);
        let closed = |s: Complex<f64>| -> Complex<f64> {
            let m = nominal.matrix(s).unwrap();
            let mid = ((-s * 140.0).exp() + (-s * 160.0).exp()) * 0.5;
            let delta = DMatrix::from_fn(24, 24, |i, j| {
                if i == j {
                    ((-s * taus[i / 2]).exp() - mid) * (2.0 / 20.0) / s
                } else {
                    Complex::new(0.0, 0.0)
                }
            });
            (DMatrix::identity(24, 24) - delta * m).determinant()
        };
        let at_root = closed(s).norm();
        let away = closed(s + Complex::new(2e-4, 1e-4)).norm();
        assert!(at_root < 1e-6 * away, "det(I − ΔM) = {at_root:e} at the root, {away:e} beside it");
    }

    /// At high frequency M tends to its feedthrough L₀, and σ₂ to 0.
    #[test]
    fn the_nominal_map_tends_to_its_feedthrough() {
        let f = Formation::circle(4, 6.0).unwrap();
        let nominal = NominalLoop::new(&f, 5e-3, DelayBounds::new(60.0, 90.0).unwrap());
        let m = nominal.matrix(Complex::new(-0.01, 1e4)).unwrap();
        let l0 = nominal.feedthrough().mid();
        assert!((&m - &l0).norm() < 1e-5 * l0.norm(), "{}", (&m - &l0).norm());
    }
}
