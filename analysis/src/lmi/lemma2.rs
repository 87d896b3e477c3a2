//! The matrices of Lemma 2, (9)–(13), exactly as printed, in ball arithmetic so that the
//! rounding of c̄ and h̄ is carried into the rigorous check of Ω.
//!
//! Stacked vectors follow (9): pair `(j, i)` (0-based) sits at `PairOrder::index(j, i)`, each
//! pair occupying two consecutive entries (x, y).

use crate::error::{check_h, Result};
use crate::rigorous::ball::{Ball, BallMatrix};
use nalgebra::DMatrix;
use pfc_models::Formation;

/// The sign of `c⊥` is the controller's [`PerpConvention`]: as printed below (8),
/// `c⊥_kj' = [c^y_kj, −c^x_kj]`. The opposite choice negates c̄, which maps Ω onto a congruent
/// matrix (the ξ rows change sign), so the LMI's feasibility does not depend on it; the
/// controller's α of (8) does.
pub use pfc_models::PerpConvention;

/// The matrices of Lemma 2 that depend only on the formation and H.
#[derive(Debug, Clone)]
pub struct Lemma2 {
    n: usize,
    /// (13): `Q1 = [I¹_N; I²_N; …; I^N_N]`, N̄ × N.
    pub q1: BallMatrix,
    /// (13): `Q2 = I_N ⊗ 1_{(N−1)×1}`, N̄ × N.
    pub q2: BallMatrix,
    /// (13): `c̄ = [Σ_j c⊥_1j; …; Σ_j c⊥_Nj]`, 2N × 1.
    pub c_bar: BallMatrix,
    /// (13): `h̄ = [h_1 … h_N]'`, `h_i = ‖Σ_k c_ki‖ / H`.
    pub h_bar: Vec<Ball>,
    /// (13): `B1 = ((Q1 − Q2) ⊗ 1_{1×(N−1)}) ⊗ I2`, 2N̄ × 2N̄.
    pub b1: BallMatrix,
    /// (13): `B2 = −((Q1 − Q2) diag(h̄)) ⊗ I2`, 2N̄ × 2N.
    pub b2: BallMatrix,
    /// (13): `D = blkdiag(c̄'(I¹_N ⊗ I2)', …, c̄'(I^N_N ⊗ I2)')`, N × 2N̄.
    pub d: BallMatrix,
}

impl Lemma2 {
    /// The printed matrices for a formation and Assumption 1's H.
    pub fn new(formation: &Formation, h: f64) -> Result<Self> {
        Self::with_perp(formation, h, PerpConvention::Printed)
    }

    /// As [`Lemma2::new`], with a choice of the sign of c⊥.
    pub fn with_perp(formation: &Formation, h: f64, perp: PerpConvention) -> Result<Self> {
        check_h(h)?;
        let n = formation.n();
        let q1 = q1(n);
        let q2 = q2(n);
        let c_bar = c_bar(formation, perp);
        let h_bar = h_bar(formation, h);
        let incidence = q1.sub(&q2);
        let b1 = incidence.kron(&ones(1, n - 1)).kron(&BallMatrix::identity(2));
        let b2 = incidence.mul(&BallMatrix::diagonal(&h_bar)).kron(&BallMatrix::identity(2)).neg();
        let d = d(&c_bar, n);
        Ok(Self { n, q1, q2, c_bar, h_bar, b1, b2, d })
    }

    /// N, the number of agents.
    pub fn n(&self) -> usize {
        self.n
    }

    /// `N̄ = N(N − 1)`, the number of ordered pairs.
    pub fn n_bar(&self) -> usize {
        self.n * (self.n - 1)
    }

    /// (12): `As = −N I_{2N̄}`.
    pub fn a_s(&self) -> BallMatrix {
        BallMatrix::identity(2 * self.n_bar()).scale(Ball::exact(-(self.n as f64)))
    }

    /// (12): `Bs = [½B1, B2]`.
    pub fn b_s(&self) -> BallMatrix {
        BallMatrix::hstack(&[self.b1.scale(Ball::exact(0.5)), self.b2.clone()])
    }

    /// (12): `Cs = [−N I_{2N̄}; 0_{N×2N̄}]`.
    pub fn c_s(&self) -> BallMatrix {
        BallMatrix::vstack(&[self.a_s(), BallMatrix::zeros(self.n, 2 * self.n_bar())])
    }

    /// (12): `Ds = [[½B1, B2], [D, 0_{N×2N}]]`.
    pub fn d_s(&self) -> BallMatrix {
        let lower = BallMatrix::hstack(&[self.d.clone(), BallMatrix::zeros(self.n, 2 * self.n)]);
        BallMatrix::vstack(&[self.b_s(), lower])
    }

    /// (12): `LK = blkdiag(K I_{2N̄}, I_N)`.
    pub fn l_k(&self, k: f64) -> BallMatrix {
        let m = 2 * self.n_bar();
        BallMatrix::exact(DMatrix::from_fn(m + self.n, m + self.n, |i, j| match (i == j, i < m) {
            (true, true) => k,
            (true, false) => 1.0,
            _ => 0.0,
        }))
    }

    /// (12): `Lδ = blkdiag(δ I_{2N̄}, I_{2N})`.
    pub fn l_delta(&self, delta: f64) -> BallMatrix {
        let m = 2 * self.n_bar();
        let size = m + 2 * self.n;
        BallMatrix::exact(DMatrix::from_fn(size, size, |i, j| match (i == j, i < m) {
            (true, true) => delta,
            (true, false) => 1.0,
            _ => 0.0,
        }))
    }

    /// (11): `M = [[K As, K Bs Lδ], [LK Cs, LK Ds Lδ]]`, mapping `[ē; η]` to `[q̄̇; y]`.
    pub fn m(&self, k: f64, delta: f64) -> BallMatrix {
        let kb = Ball::exact(k);
        let l_k = self.l_k(k);
        let l_delta = self.l_delta(delta);
        let upper = BallMatrix::hstack(&[self.a_s().scale(kb), self.b_s().mul(&l_delta).scale(kb)]);
        let lower = BallMatrix::hstack(&[l_k.mul(&self.c_s()), l_k.mul(&self.d_s()).mul(&l_delta)]);
        BallMatrix::vstack(&[upper, lower])
    }
}

fn ones(rows: usize, cols: usize) -> BallMatrix {
    BallMatrix::exact(DMatrix::from_element(rows, cols, 1.0))
}

/// `I^p_N`: the identity with its p-th row removed, (N − 1) × N.
fn identity_without_row(n: usize, p: usize) -> BallMatrix {
    BallMatrix::exact(DMatrix::from_fn(n - 1, n, |r, c| {
        let row = if r < p { r } else { r + 1 };
        if row == c {
            1.0
        } else {
            0.0
        }
    }))
}

/// (13): `Q1 = [I¹_N; …; I^N_N]`.
fn q1(n: usize) -> BallMatrix {
    BallMatrix::vstack(&(0..n).map(|p| identity_without_row(n, p)).collect::<Vec<_>>())
}

/// (13): `Q2 = I_N ⊗ 1_{(N−1)×1}`.
fn q2(n: usize) -> BallMatrix {
    BallMatrix::identity(n).kron(&ones(n - 1, 1))
}

/// `c_kj = c_k − c_j` of (2), in ball arithmetic.
fn c_ball(formation: &Formation, k: usize, j: usize) -> [Ball; 2] {
    let (ck, cj) = (formation.points()[k], formation.points()[j]);
    [Ball::exact(ck.x) - Ball::exact(cj.x), Ball::exact(ck.y) - Ball::exact(cj.y)]
}

/// `c⊥` of a vector, with the chosen sign.
fn perp(c: [Ball; 2], convention: PerpConvention) -> [Ball; 2] {
    match convention {
        PerpConvention::Printed => [c[1], -c[0]],
        PerpConvention::Corrected => [-c[1], c[0]],
    }
}

/// (13): `c̄ = [Σ_j c⊥_1j; …; Σ_j c⊥_Nj]`.
fn c_bar(formation: &Formation, convention: PerpConvention) -> BallMatrix {
    let n = formation.n();
    let entries: Vec<Ball> = (0..n)
        .flat_map(|k| {
            let sum = (0..n).fold([Ball::exact(0.0); 2], |acc, j| {
                let p = perp(c_ball(formation, k, j), convention);
                [acc[0] + p[0], acc[1] + p[1]]
            });
            sum.into_iter()
        })
        .collect();
    BallMatrix::column(&entries)
}

/// (13): `h_i = ‖Σ_k c_ki‖ / H`.
fn h_bar(formation: &Formation, h: f64) -> Vec<Ball> {
    let n = formation.n();
    (0..n)
        .map(|i| {
            let s = (0..n).fold([Ball::exact(0.0); 2], |acc, k| {
                let c = c_ball(formation, k, i);
                [acc[0] + c[0], acc[1] + c[1]]
            });
            (s[0] * s[0] + s[1] * s[1]).sqrt().div_exact(h)
        })
        .collect()
}

/// (13): `D = blkdiag(c̄'(I¹_N ⊗ I2)', …, c̄'(I^N_N ⊗ I2)')`.
fn d(c_bar: &BallMatrix, n: usize) -> BallMatrix {
    let rows: Vec<BallMatrix> = (0..n)
        .map(|p| c_bar.transpose().mul(&identity_without_row(n, p).kron(&BallMatrix::identity(2)).transpose()))
        .collect();
    BallMatrix::block_diagonal(&rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_vector(rng: &mut ChaCha8Rng, n: usize) -> DVector<f64> {
        DVector::from_fn(n, |_, _| rng.gen_range(-1.0..1.0))
    }

    fn pair_slice(v: &DVector<f64>, a: usize) -> nalgebra::Vector2<f64> {
        nalgebra::Vector2::new(v[2 * a], v[2 * a + 1])
    }

    #[test]
    fn q1_minus_q2_is_the_pair_incidence_matrix() {
        let f = Formation::circle(4, 6.0).unwrap();
        let l = Lemma2::new(&f, f.assumption1_sum_at_target()).unwrap();
        let incidence = &l.q1.mid - &l.q2.mid;
        for (a, (j, i)) in f.pairs().iter().enumerate() {
            for m in 0..4 {
                let expected = if m == j {
                    1.0
                } else if m == i {
                    -1.0
                } else {
                    0.0
                };
                assert_eq!(incidence[(a, m)], expected, "row ({j},{i}) column {m}");
            }
        }
    }

    /// Row (j,i) of (13): `(B1 ω̄)_(j,i) = Σ_k ω_kj − Σ_k ω_ki`, `(B2 ρ̄)_(j,i) = −(h_j ρ_j − h_i ρ_i)`,
    /// `(D ω̄)_m = Σ_{k≠m} c̄_k' ω_km`.
    #[test]
    fn lemma2_matrices_act_as_the_written_out_sums() {
        let f = Formation::twelve();
        let n = f.n();
        let h = f.assumption1_sum_at_target();
        let l = Lemma2::new(&f, h).unwrap();
        let pairs = f.pairs();
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let omega = random_vector(&mut rng, 2 * pairs.len());
        let rho = random_vector(&mut rng, 2 * n);
        let b1w = &l.b1.mid * &omega;
        let b2r = &l.b2.mid * &rho;
        let dw = &l.d.mid * &omega;
        let group_sum = |m: usize| -> nalgebra::Vector2<f64> {
            (0..n).filter(|&k| k != m).map(|k| pair_slice(&omega, pairs.index(k, m))).sum()
        };
        let h_of = |m: usize| f.sum_c_into(m).norm() / h;
        let c_bar_of = |k: usize| {
            let s: nalgebra::Vector2<f64> = (0..n).map(|j| f.c(k, j)).sum();
            nalgebra::Vector2::new(s.y, -s.x)
        };
        for (a, (j, i)) in pairs.iter().enumerate() {
            let expected_b1 = group_sum(j) - group_sum(i);
            assert!((pair_slice(&b1w, a) - expected_b1).norm() < 1e-12);
            let expected_b2 = -(pair_slice(&rho, j) * h_of(j) - pair_slice(&rho, i) * h_of(i));
            assert!((pair_slice(&b2r, a) - expected_b2).norm() < 1e-12);
        }
        for m in 0..n {
            let zeta: f64 =
                (0..n).filter(|&k| k != m).map(|k| c_bar_of(k).dot(&pair_slice(&omega, pairs.index(k, m)))).sum();
            assert!((dw[m] - zeta).abs() < 1e-9 * (1.0 + zeta.abs()));
        }
    }

    #[test]
    fn shapes_follow_equation_12() {
        let f = Formation::circle(5, 2.0).unwrap();
        let l = Lemma2::new(&f, 3.0).unwrap();
        let nb = 20;
        assert_eq!((l.b1.nrows(), l.b1.ncols()), (2 * nb, 2 * nb));
        assert_eq!((l.b2.nrows(), l.b2.ncols()), (2 * nb, 10));
        assert_eq!((l.d.nrows(), l.d.ncols()), (5, 2 * nb));
        assert_eq!((l.d_s().nrows(), l.d_s().ncols()), (2 * nb + 5, 2 * nb + 10));
        assert_eq!((l.m(1e-3, 10.0).nrows(), l.m(1e-3, 10.0).ncols()), (4 * nb + 5, 4 * nb + 10));
    }

    #[test]
    fn opposite_perp_negates_c_bar() {
        let f = Formation::twelve();
        let a = Lemma2::new(&f, 10.0).unwrap();
        let b = Lemma2::with_perp(&f, 10.0, PerpConvention::Corrected).unwrap();
        assert_eq!(a.c_bar.mid, -b.c_bar.mid);
        assert_eq!(a.d.mid, -b.d.mid);
    }

    #[test]
    fn bad_h_is_an_error() {
        let f = Formation::circle(3, 1.0).unwrap();
        assert!(Lemma2::new(&f, 0.0).is_err());
        assert!(Lemma2::new(&f, f64::NAN).is_err());
    }
}
