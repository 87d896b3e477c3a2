//! Ω of Theorem 2, (27), assembled literally from the Lemma-2 matrices of (12)–(13), in ball
//! arithmetic. This is the reference every certificate is checked against; it shares no code
//! with the decomposed system the solver sees.

use crate::lmi::certificate::Multipliers;
use crate::lmi::lemma2::Lemma2;
use crate::rigorous::ball::{Ball, BallMatrix};
use nalgebra::DMatrix;

/// The size of Ω, `6N̄ + 3N` (84 at N = 4, 828 at N = 12).
pub fn omega_size(n: usize) -> usize {
    6 * n * (n - 1) + 3 * n
}

/// (27):
/// `Ω = [[2µK As + 2µβ I_{2N̄}, µK Bs Lδ, Cs' LK W2], [∗, −W1, Lδ Ds' LK W2], [∗, ∗, −W2]]`.
///
/// The multipliers must have the lengths of Theorem 2 (`N − 1` values µ_i, `N̄` matrices S_a);
/// [`Multipliers::validate`] checks that before a certificate gets here.
pub fn omega(l: &Lemma2, k: f64, beta: f64, delta: f64, m: &Multipliers) -> BallMatrix {
    let (nb2, n) = (2 * l.n_bar(), l.n());
    let mu = Ball::exact(m.mu);
    let (kb, betab) = (Ball::exact(k), Ball::exact(beta));
    let two_mu = mu + mu;
    let w1 = w1(m);
    let w2 = w2(m);
    let l_k = l.l_k(k);
    let l_delta = l.l_delta(delta);
    let omega11 = l.a_s().scale(two_mu * kb).add(&BallMatrix::identity(nb2).scale(two_mu * betab));
    let omega12 = l.b_s().mul(&l_delta).scale(mu * kb);
    let omega13 = l.c_s().transpose().mul(&l_k).mul(&w2);
    let omega23 = l_delta.mul(&l.d_s().transpose()).mul(&l_k).mul(&w2);
    let sizes = [nb2, nb2 + 2 * n, nb2 + n];
    let offsets = [0, sizes[0], sizes[0] + sizes[1]];
    let mut out = BallMatrix::zeros(omega_size(n), omega_size(n));
    let blocks =
        [(0, 0, omega11), (0, 1, omega12), (0, 2, omega13), (1, 1, w1.neg()), (1, 2, omega23), (2, 2, w2.neg())];
    for (r, c, block) in blocks {
        if r != c {
            out.set_block(offsets[c], offsets[r], &block.transpose());
        }
        out.set_block(offsets[r], offsets[c], &block);
    }
    out
}

/// (27): `Z = blkdiag(S_1, …, S_N̄)`.
pub fn z(m: &Multipliers) -> BallMatrix {
    let blocks: Vec<BallMatrix> =
        m.s.iter().map(|s| BallMatrix::exact(DMatrix::from_fn(2, 2, |i, j| s[i][j]))).collect();
    BallMatrix::block_diagonal(&blocks)
}

/// `x_1 = 1, x_{m+1} = µ_m`: the weights shared by X1 and X2 in (27).
fn x_weights(m: &Multipliers) -> Vec<f64> {
    std::iter::once(1.0).chain(m.mus.iter().copied()).collect()
}

/// (27): `X1 = blkdiag(I2, µ_1 I2, …, µ_{N−1} I2)`.
pub fn x1(m: &Multipliers) -> BallMatrix {
    let diag: Vec<Ball> = x_weights(m).iter().flat_map(|&x| [Ball::exact(x); 2]).collect();
    BallMatrix::diagonal(&diag)
}

/// (27): `X2 = diag(1, µ_1, …, µ_{N−1})`.
pub fn x2(m: &Multipliers) -> BallMatrix {
    let diag: Vec<Ball> = x_weights(m).iter().map(|&x| Ball::exact(x)).collect();
    BallMatrix::diagonal(&diag)
}

/// (27): `W1 = blkdiag(Z, X1)`.
pub fn w1(m: &Multipliers) -> BallMatrix {
    BallMatrix::block_diagonal(&[z(m), x1(m)])
}

/// (27): `W2 = blkdiag(Z, X2)`.
pub fn w2(m: &Multipliers) -> BallMatrix {
    BallMatrix::block_diagonal(&[z(m), x2(m)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{random_formation, random_multipliers, written_out_form};
    use nalgebra::DVector;
    use pfc_models::Formation;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Maximising Ω's quadratic form over its last block (the Schur complement on −W2, as in
    /// (33)–(34)) gives the written-out form F, for random data and multipliers.
    #[test]
    fn schur_complement_of_omega_is_the_written_out_form() {
        let mut rng = ChaCha8Rng::seed_from_u64(27);
        for n in [3, 4, 5] {
            let f = random_formation(&mut rng, n);
            let h = f.assumption1_sum_at_target() * rng.gen_range(0.2..1.0);
            let (k, beta, delta) = (rng.gen_range(1e-3..1e-2), rng.gen_range(0.0..0.1), rng.gen_range(1.0..100.0));
            let m = random_multipliers(&mut rng, n);
            let l = Lemma2::new(&f, h).unwrap();
            let om = omega(&l, k, beta, delta, &m).mid;
            let nb2 = 2 * n * (n - 1);
            let top = 2 * nb2 + 2 * n;
            let a = om.view((0, 0), (top, top));
            let b = om.view((0, top), (top, nb2 + n));
            let w2inv = w2(&m).mid.try_inverse().unwrap();
            let schur = a + b * w2inv * b.transpose();
            for _ in 0..3 {
                let e = DVector::from_fn(nb2, |_, _| rng.gen_range(-1.0..1.0));
                let w = DVector::from_fn(nb2, |_, _| rng.gen_range(-1.0..1.0));
                let r = DVector::from_fn(2 * n, |_, _| rng.gen_range(-1.0..1.0));
                let x = DVector::from_iterator(top, e.iter().chain(w.iter()).chain(r.iter()).copied());
                let from_omega = (x.transpose() * &schur * &x)[(0, 0)];
                let written = written_out_form(&f, h, k, beta, delta, &m, &e, &w, &r);
                assert!(
                    (from_omega - written).abs() <= 1e-9 * (1.0 + written.abs()),
                    "N = {n}: {from_omega} vs {written}"
                );
            }
        }
    }

    /// Flipping the sign of c⊥ negates c̄ and D; Ω changes by the congruence J Ω J with
    /// J = −1 on the N entries of the ξ part of the last block row, +1 elsewhere: the LMI's
    /// feasibility cannot depend on the convention.
    #[test]
    fn opposite_perp_convention_is_a_congruence() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let f = random_formation(&mut rng, 5);
        let m = random_multipliers(&mut rng, 5);
        let h = f.assumption1_sum_at_target();
        let printed = omega(&Lemma2::new(&f, h).unwrap(), 2e-3, 0.01, 40.0, &m).mid;
        let opposite =
            omega(&Lemma2::with_perp(&f, h, crate::PerpConvention::Corrected).unwrap(), 2e-3, 0.01, 40.0, &m).mid;
        let size = printed.nrows();
        let j = DVector::from_fn(size, |i, _| if i >= size - 5 { -1.0 } else { 1.0 });
        let congruent = DMatrix::from_fn(size, size, |r, c| j[r] * printed[(r, c)] * j[c]);
        assert_ne!(printed, opposite);
        assert_eq!(congruent, opposite);
    }

    #[test]
    fn omega_is_symmetric_with_the_printed_size() {
        let f = Formation::circle(4, 6.0).unwrap();
        let l = Lemma2::new(&f, f.assumption1_sum_at_target()).unwrap();
        let m = random_multipliers(&mut ChaCha8Rng::seed_from_u64(1), 4);
        let om = omega(&l, 5e-3, 0.01, 60.0, &m);
        assert_eq!(om.nrows(), 84);
        assert_eq!(om.mid, om.mid.transpose());
        assert_eq!(omega_size(12), 828);
    }
}
