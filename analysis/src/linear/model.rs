//! The closed loop (1) + (6)–(8) with γ = 1, linearised about the formation, with one constant
//! delay per ordered pair (docs/limits.md §1, (L3)–(L5)).
//!
//! Positions are stacked as `x = (x_1, …, x_N) ∈ R^{2N}`, `x_i = q_i − c̃_i` (c̃ the centred
//! target). With the history at rest, `∫_{t−θ}^t u_i = q_i(t) − q_i(t−θ)`, and the loop is the
//! delay equation `ẋ = K A x` whose characteristic matrix is (L5)
//!
//! ```text
//! Δ(s) = s I − K A(s),   A(s)_(i,k) = e^{−sτ_ki} G_ik            (k ≠ i),
//!                        A(s)_(i,i) = −Σ_{k≠i} e^{−sτ_ki} G_ik + N (m(s) − 1) I₂,
//! G_ik = I₂ + (N/C) r_i r_kᵀ,   r_k = R(π/2) c̃_k,   C = Σ_k ‖c̃_k‖²,   m(s) = ½(e^{−sτ_lo} + e^{−sτ_hi}),
//! ```
//!
//! in 2 × 2 blocks, τ_ki the delay with which agent i sees agent k and τ_lo, τ_hi the bounds
//! the predictor integrals of (6) use. The rigid motions (translations, the rotation r) span
//! the kernel of Δ(0) for every delay pattern (L6).

use super::error::{LinearError, Result};
use crate::rigorous::cball::{CBall, CBallMatrix};
use nalgebra::{Complex, DMatrix};
use pfc_models::{DelayBounds, Formation};

/// One constant delay per ordered pair `(j, i)` (agent i sees agent j), in the order of (9).
#[derive(Debug, Clone, PartialEq)]
pub struct PairDelays {
    n: usize,
    taus: Vec<f64>,
}

impl PairDelays {
    /// Every pair at the same delay τ. Errors: τ not finite or negative, N < 2.
    pub fn equal(n: usize, tau: f64) -> Result<Self> {
        Self::new(n, vec![tau; n * n.saturating_sub(1)])
    }

    /// The delays `taus[a]` of the pairs `a` in the order of (9). Errors: N < 2, a length
    /// other than N(N − 1), a delay that is not finite or negative.
    pub fn new(n: usize, taus: Vec<f64>) -> Result<Self> {
        if n < 2 {
            return Err(LinearError::TooFewAgents(n));
        }
        if taus.len() != n * (n - 1) {
            return Err(LinearError::PatternLength { expected: n * (n - 1), got: taus.len() });
        }
        if let Some((pair, &tau)) = taus.iter().enumerate().find(|(_, t)| !(t.is_finite() && **t >= 0.0)) {
            return Err(LinearError::Delay { pair, tau });
        }
        Ok(Self { n, taus })
    }

    /// The number of agents N.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The delays in the order of (9).
    pub fn taus(&self) -> &[f64] {
        &self.taus
    }

    /// The delay with which agent `i` sees agent `k` (`k ≠ i`), τ_ki.
    pub fn tau(&self, k: usize, i: usize) -> f64 {
        self.taus[pair_index(self.n, k, i)]
    }

    /// Whether every pair has the same delay.
    pub fn all_equal(&self) -> bool {
        self.taus.windows(2).all(|w| w[0] == w[1])
    }

    /// The smallest and the largest delay.
    pub fn range(&self) -> (f64, f64) {
        let lo = self.taus.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = self.taus.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    }
}

/// The index in the order of (9) of the pair `(j, i)`, `j ≠ i`: grouped by i, inside a group by j.
pub fn pair_index(n: usize, j: usize, i: usize) -> usize {
    i * (n - 1) + if j < i { j } else { j - 1 }
}

/// The linearised loop of one formation, gain, predictor bounds and constant delay pattern.
#[derive(Debug, Clone)]
pub struct LinearisedLoop {
    n: usize,
    gain: f64,
    bounds: DelayBounds,
    delays: PairDelays,
    /// `G_ik` for every ordered pair, indexed like the delays (pair (k, i)): enclosures.
    couplings: Vec<[[CBall; 2]; 2]>,
    /// The centred target c̃_k, enclosed.
    centred: Vec<[CBall; 2]>,
}

impl LinearisedLoop {
    /// The loop of `formation` with gain `K > 0`, predictor bounds `bounds` (the τ_lo, τ_hi of
    /// (6)) and the constant delays `delays`. Errors: K not finite and positive, a pattern for
    /// another N, a delay outside `bounds`.
    pub fn new(formation: &Formation, gain: f64, bounds: DelayBounds, delays: PairDelays) -> Result<Self> {
        let n = formation.n();
        if !(gain.is_finite() && gain > 0.0) {
            return Err(LinearError::Gain(gain));
        }
        if delays.n() != n {
            return Err(LinearError::PatternLength { expected: n * (n - 1), got: delays.taus().len() });
        }
        if let Some((pair, &tau)) =
            delays.taus().iter().enumerate().find(|(_, t)| **t < bounds.lo() || **t > bounds.hi())
        {
            return Err(LinearError::OutsideBounds { pair, tau, lo: bounds.lo(), hi: bounds.hi() });
        }
        let centred_balls = centred_target(formation);
        let norm2: CBall = centred_balls.iter().map(|[x, y]| *x * *x + *y * *y).sum();
        let n_over_c = reciprocal_times(n as f64, norm2);
        let r = |k: usize| [-centred_balls[k][1], centred_balls[k][0]];
        let mut couplings = vec![[[CBall::ZERO; 2]; 2]; n * (n - 1)];
        for i in 0..n {
            for k in (0..n).filter(|&k| k != i) {
                let (ri, rk) = (r(i), r(k));
                let mut g = [[CBall::ZERO; 2]; 2];
                for (p, row) in g.iter_mut().enumerate() {
                    for (q, entry) in row.iter_mut().enumerate() {
                        let identity = if p == q { CBall::real(1.0) } else { CBall::ZERO };
                        *entry = identity + n_over_c * ri[p] * rk[q];
                    }
                }
                couplings[pair_index(n, k, i)] = g;
            }
        }
        Ok(Self { n, gain, bounds, delays, couplings, centred: centred_balls })
    }

    /// The number of agents N.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The gain K (1/s).
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// The predictor bounds τ_lo, τ_hi.
    pub fn bounds(&self) -> DelayBounds {
        self.bounds
    }

    /// The constant delay pattern.
    pub fn delays(&self) -> &PairDelays {
        &self.delays
    }

    /// The same loop with another delay pattern. Errors as [`LinearisedLoop::new`].
    pub fn with_delays(&self, delays: PairDelays) -> Result<Self> {
        if delays.n() != self.n {
            return Err(LinearError::PatternLength { expected: self.n * (self.n - 1), got: delays.taus().len() });
        }
        if let Some((pair, &tau)) =
            delays.taus().iter().enumerate().find(|(_, t)| **t < self.bounds.lo() || **t > self.bounds.hi())
        {
            return Err(LinearError::OutsideBounds { pair, tau, lo: self.bounds.lo(), hi: self.bounds.hi() });
        }
        Ok(Self { delays, ..self.clone() })
    }

    /// A basis of the rigid motions, enclosed: x translation, y translation, rotation
    /// `r_k = R(π/2) c̃_k` (L6).
    pub fn rigid_basis_ball(&self) -> [Vec<CBall>; 3] {
        let mut tx = vec![CBall::ZERO; 2 * self.n];
        let mut ty = vec![CBall::ZERO; 2 * self.n];
        let mut rot = vec![CBall::ZERO; 2 * self.n];
        for (k, c) in self.centred.iter().enumerate() {
            tx[2 * k] = CBall::real(1.0);
            ty[2 * k + 1] = CBall::real(1.0);
            rot[2 * k] = -c[1];
            rot[2 * k + 1] = c[0];
        }
        [tx, ty, rot]
    }

    /// The rigid basis of [`LinearisedLoop::rigid_basis_ball`] in floating point.
    pub fn rigid_basis(&self) -> [Vec<f64>; 3] {
        self.rigid_basis_ball().map(|v| v.iter().map(|b| b.mid.re).collect())
    }

    /// (L5) `Δ(s)` in floating point.
    pub fn characteristic(&self, s: Complex<f64>) -> DMatrix<Complex<f64>> {
        self.assemble_float(s, false)
    }

    /// `Δ′(s)` in floating point.
    pub fn characteristic_derivative(&self, s: Complex<f64>) -> DMatrix<Complex<f64>> {
        self.assemble_float(s, true)
    }

    /// (L5) `Δ(s)` for every s in the disc, as a ball matrix.
    pub fn characteristic_ball(&self, s: CBall) -> CBallMatrix {
        self.assemble_ball(s, false)
    }

    /// `Δ′(s)` for every s in the disc, as a ball matrix.
    pub fn derivative_ball(&self, s: CBall) -> CBallMatrix {
        self.assemble_ball(s, true)
    }

    /// (L7) `Δ̂(s) = Π Δ(s) W` on the positions relative to agent 1, `y_i = x_i − x_1`
    /// (i = 2…N): translations are eigenvectors of Δ(s) with eigenvalue g(s) for every delay
    /// pattern (they cancel in every relative measurement), so Δ(s) maps them into themselves
    /// and `det Δ(s) = g(s)² det Δ̂(s)`. Floating point.
    pub fn relative(&self, s: Complex<f64>) -> DMatrix<Complex<f64>> {
        self.relative_ball(CBall::exact(s)).mid()
    }

    /// `Δ̂′(s)` in floating point.
    pub fn relative_derivative(&self, s: Complex<f64>) -> DMatrix<Complex<f64>> {
        self.relative_derivative_ball(CBall::exact(s)).mid()
    }

    /// (L7) `Δ̂(s)` for every s in the disc.
    pub fn relative_ball(&self, s: CBall) -> CBallMatrix {
        self.reduce(&self.assemble_ball(s, false))
    }

    /// `Δ̂′(s)` for every s in the disc.
    pub fn relative_derivative_ball(&self, s: CBall) -> CBallMatrix {
        self.reduce(&self.assemble_ball(s, true))
    }

    /// The rigid rotation in relative positions, `(r_i − r_1)_{i ≥ 2}`, enclosed: the only rigid
    /// motion left in the relative coordinates.
    pub fn relative_rotation_ball(&self) -> Vec<CBall> {
        let [_, _, rot] = self.rigid_basis_ball();
        (2..2 * self.n).map(|d| rot[d] - rot[d % 2]).collect()
    }

    /// `Π M W`: block (i, k) of the result is `M_(i,k) − M_(1,k)` for agents i, k = 2…N.
    fn reduce(&self, full: &CBallMatrix) -> CBallMatrix {
        let m = 2 * self.n - 2;
        let mut out = CBallMatrix::zeros(m, m);
        for row in 0..m {
            for col in 0..m {
                out.set(row, col, full.get(row + 2, col + 2) - full.get(row % 2, col + 2));
            }
        }
        out
    }

    fn assemble_float(&self, s: Complex<f64>, derivative: bool) -> DMatrix<Complex<f64>> {
        let balls = self.assemble_ball(CBall::exact(s), derivative);
        balls.mid()
    }

    /// Δ(S) = S I − K A(S) or Δ′(S) = I − K A′(S), block by block.
    fn assemble_ball(&self, s: CBall, derivative: bool) -> CBallMatrix {
        let n = self.n;
        let k_gain = CBall::real(self.gain);
        let mut out = CBallMatrix::zeros(2 * n, 2 * n);
        let (lo, hi) = (self.bounds.lo(), self.bounds.hi());
        let (e_lo, e_hi) = (s.exp_delay(lo), s.exp_delay(hi));
        // −K N (m(s) − 1) on the diagonal, or −K N m′(s) for Δ′
        let diagonal_term = if derivative {
            (e_lo.scale(lo) + e_hi.scale(hi)).scale(0.5 * n as f64) * k_gain
        } else {
            (CBall::real(1.0) - (e_lo + e_hi).scale(0.5)).scale(n as f64) * k_gain
        };
        let leading = if derivative { CBall::real(1.0) } else { s };
        for d in 0..2 * n {
            out.set(d, d, leading + diagonal_term);
        }
        for i in 0..n {
            for k in (0..n).filter(|&k| k != i) {
                let a = pair_index(n, k, i);
                let tau = self.delays.taus[a];
                let e = s.exp_delay(tau);
                // A_(i,k) = e G_ik and A′_(i,k) = −τ e G_ik; Δ = sI − KA, Δ′ = I − KA′
                let weight = if derivative { (e * k_gain).scale(tau) } else { -(e * k_gain) };
                for p in 0..2 {
                    for q in 0..2 {
                        let term = weight * self.couplings[a][p][q];
                        out.add_to(2 * i + p, 2 * k + q, term);
                        out.add_to(2 * i + p, 2 * i + q, -term);
                    }
                }
            }
        }
        out
    }
}

/// The centred target `c̃_k = c_k − (1/N) Σ_j c_j`, enclosed.
pub(crate) fn centred_target(formation: &Formation) -> Vec<[CBall; 2]> {
    let n = formation.n() as f64;
    let points = formation.points();
    let sum_x: CBall = points.iter().map(|p| CBall::real(p.x)).sum();
    let sum_y: CBall = points.iter().map(|p| CBall::real(p.y)).sum();
    let mean = [reciprocal_times(1.0, CBall::real(n)) * sum_x, reciprocal_times(1.0, CBall::real(n)) * sum_y];
    points.iter().map(|p| [CBall::real(p.x) - mean[0], CBall::real(p.y) - mean[1]]).collect()
}

/// `x / y` for an exact x and a real ball y whose disc excludes 0 (which the callers ensure:
/// N ≥ 2 and C > 0 for distinct points).
fn reciprocal_times(x: f64, y: CBall) -> CBall {
    let lower = y.abs_lower();
    let mid = x / y.mid.re;
    // |x/Y − x/y| ≤ |x| r/(|y|(|y| − r)), plus the rounding of the division
    let rad = if lower > 0.0 { x.abs() * y.rad / (y.mid.re.abs() * lower) } else { f64::INFINITY };
    CBall::disc(Complex::new(mid, 0.0), crate::rigorous::ball::upper_bound(rad + f64::EPSILON * mid.abs(), 6))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Formation {
        Formation::circle(4, 6.0).unwrap()
    }

    fn unequal(n: usize, lo: f64, hi: f64) -> PairDelays {
        let taus = (0..n * (n - 1)).map(|a| lo + (hi - lo) * ((a * 7 % 11) as f64 / 10.0)).collect();
        PairDelays::new(n, taus).unwrap()
    }

    /// (L6): translations and the rigid rotation are in the kernel of Δ(0), whatever the delays.
    #[test]
    fn rigid_motions_span_the_kernel_of_the_characteristic_matrix_at_zero() {
        let b = DelayBounds::new(120.0, 180.0).unwrap();
        let l = LinearisedLoop::new(&square(), 5e-3, b, unequal(4, 120.0, 180.0)).unwrap();
        let d0 = l.characteristic(Complex::new(0.0, 0.0));
        for v in l.rigid_basis() {
            let x = DMatrix::from_iterator(8, 1, v.iter().map(|&t| Complex::new(t, 0.0)));
            assert!((&d0 * &x).norm() < 1e-15, "{}", (&d0 * &x).norm());
        }
        // and a shape vector is not
        let mut shape = vec![Complex::new(0.0, 0.0); 8];
        shape[0] = Complex::new(1.0, 0.0);
        shape[4] = Complex::new(-1.0, 0.0);
        let x = DMatrix::from_vec(8, 1, shape);
        assert!((&d0 * &x).norm() > 1e-3);
    }

    /// With every delay equal, a shape vector is an eigenvector of Δ(s) with eigenvalue f(s) of
    /// docs/refutations.md §1, and the rigid rotation one with eigenvalue g(s) (docs/limits.md (L2)).
    #[test]
    fn equal_delays_reduce_to_the_shape_and_rigid_quasi_polynomials() {
        let (lo, hi, tau, k) = (120.0, 180.0, 150.0, 5e-3);
        let b = DelayBounds::new(lo, hi).unwrap();
        let l = LinearisedLoop::new(&square(), k, b, PairDelays::equal(4, tau).unwrap()).unwrap();
        let s = Complex::new(-0.004, 0.03);
        let a = 4.0 * k;
        let m = ((-s * lo).exp() + (-s * hi).exp()) * 0.5;
        let f = s + a + (-s * tau).exp() * a - m * a;
        let g = s + a - m * a;
        let d = l.characteristic(s);
        let [_, _, rot] = l.rigid_basis();
        let rot = DMatrix::from_iterator(8, 1, rot.iter().map(|&t| Complex::new(t, 0.0)));
        assert!((&d * &rot - &rot * g).norm() < 1e-13 * rot.norm());
        // a shape vector: the x-scaling of agents 1 and 3 against 2 and 4 (orthogonal to rigid motions)
        let shape: Vec<Complex<f64>> =
            [1.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0, 1.0].iter().map(|&t| Complex::new(t, 0.0)).collect();
        let x = DMatrix::from_vec(8, 1, shape);
        assert!((&d * &x - &x * f).norm() < 1e-13 * x.norm(), "{}", (&d * &x - &x * f).norm());
    }

    #[test]
    fn the_derivative_matches_a_difference_quotient_and_the_ball_matrix_encloses_points() {
        let b = DelayBounds::new(0.0, 40.0).unwrap();
        let l = LinearisedLoop::new(&Formation::twelve(), 1.7e-3, b, unequal(12, 0.0, 40.0)).unwrap();
        let s = Complex::new(-0.01, 0.05);
        let h = 1e-6;
        let quotient = (l.characteristic(s + h) - l.characteristic(s - h)) / Complex::new(2.0 * h, 0.0);
        let exact = l.characteristic_derivative(s);
        assert!((&quotient - &exact).norm() < 1e-6 * exact.norm());
        let disc = CBall::disc(s, 1e-4);
        let enclosure = l.characteristic_ball(disc);
        let point = l.characteristic(s + Complex::new(6e-5, -7e-5));
        for (e, p) in enclosure.entries().iter().zip(point.iter()) {
            assert!((e.mid - p).norm() <= e.rad, "{e:?} vs {p}");
        }
    }

    /// (L7): translations are eigenvectors with eigenvalue g(s) for unequal delays too, and
    /// `det Δ = g² det Δ̂`.
    #[test]
    fn translations_never_couple_and_the_relative_matrix_carries_the_rest() {
        let (lo, hi, k) = (120.0, 180.0, 5e-3);
        let b = DelayBounds::new(lo, hi).unwrap();
        let l = LinearisedLoop::new(&square(), k, b, unequal(4, lo, hi)).unwrap();
        let s = Complex::new(-0.004, 0.03);
        let g = s + 4.0 * k - ((-s * lo).exp() + (-s * hi).exp()) * (0.5 * 4.0 * k);
        let d = l.characteristic(s);
        let [tx, ..] = l.rigid_basis();
        let tx = DMatrix::from_iterator(8, 1, tx.iter().map(|&t| Complex::new(t, 0.0)));
        assert!((&d * &tx - &tx * g).norm() < 1e-14);
        let ratio = d.determinant() / (l.relative(s).determinant() * g * g);
        assert!((ratio - 1.0).norm() < 1e-9, "{ratio}");
    }

    #[test]
    fn patterns_outside_the_bounds_or_of_the_wrong_length_are_refused() {
        let b = DelayBounds::new(1.0, 2.0).unwrap();
        assert!(LinearisedLoop::new(&square(), 1e-3, b, PairDelays::equal(4, 3.0).unwrap()).is_err());
        assert!(LinearisedLoop::new(&square(), 1e-3, b, PairDelays::equal(3, 1.5).unwrap()).is_err());
        assert!(LinearisedLoop::new(&square(), 0.0, b, PairDelays::equal(4, 1.5).unwrap()).is_err());
        assert!(PairDelays::new(4, vec![1.0; 11]).is_err());
        assert!(PairDelays::new(4, vec![f64::NAN; 12]).is_err());
    }
}
