//! Ω′ of Theorem 2′, (T′7) of `docs/theorem2-corrected.md`, assembled literally in ball
//! arithmetic from the Lemma-2 matrices B1, B2 of (13), the lag matrix E of (T′5) and the
//! weighted gains of (T′3)–(T′4). It is the reference every Theorem-2′ certificate is checked
//! against and shares no code with the decomposed system the solver sees.
//!
//! Coordinates `(ē, ω̄, λ̄, ρ̄, s)`, sizes `2N̄, 2N̄, 2N̄, 2N, 2N̄` (`8N̄ + 2N`: 104 at N = 4, 1080
//! at N = 12), where s is the Schur variable of the output ψ̄ = q̄̇:
//!
//! ```text
//! Ω′ = [ 2µ(β − NK) I   µK(δ/2)B1   0             µK B2   −NK P ]
//!      [ ∗              −Z          0             0       (δK/2)B1'P ]
//!      [ ∗              ∗           −Z_λ + E'XE   0       0 ]
//!      [ ∗              ∗           ∗             −X      K B2'P ]
//!      [ ∗              ∗           ∗             ∗       −P ]
//! P = g_ω² Z + g_λ² Z_λ,  Z = blkdiag(S_a),  Z_λ = blkdiag(S^λ_a),  X = blkdiag(x_m I2)
//! ```

use crate::gains::{lambda_gain_ball, omega_gain_ball};
use crate::lmi::certificate::Multipliers;
use crate::lmi::lemma2::Lemma2;
use crate::lmi::omega::z;
use crate::rigorous::ball::{Ball, BallMatrix};
use nalgebra::DMatrix;
use pfc_models::Formation;

/// The size of Ω′, `8N̄ + 2N`.
pub fn omega_corrected_size(n: usize) -> usize {
    8 * n * (n - 1) + 2 * n
}

/// The data of Ω′ besides the multipliers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrectedData {
    /// The gain K (1/s).
    pub k: f64,
    /// The decay rate β (1/s).
    pub beta: f64,
    /// The lower delay bound τ_lo (s).
    pub tau_lo: f64,
    /// The upper delay bound τ_hi (s).
    pub tau_hi: f64,
}

/// (T′7). `l` must be the Lemma-2 matrices of `formation` (same H); the multipliers must have
/// the lengths of Theorem 2′ ([`Multipliers::validate_for`]). δ is enclosed as `τ_hi − τ_lo`.
pub fn omega_corrected(l: &Lemma2, formation: &Formation, d: CorrectedData, m: &Multipliers) -> BallMatrix {
    let (nb2, n) = (2 * l.n_bar(), l.n());
    let nf = Ball::exact(n as f64);
    let mu = Ball::exact(m.mu);
    let (k, beta) = (Ball::exact(d.k), Ball::exact(d.beta));
    let half_delta = (Ball::exact(d.tau_hi) - Ball::exact(d.tau_lo)).div_exact(2.0);
    let (g_omega, g_lambda) = (omega_gain_ball(d.beta, d.tau_lo, d.tau_hi), lambda_gain_ball(d.beta, d.tau_hi));
    let z_omega = z(m);
    let z_lambda = z_of(&m.s_lambda);
    let p = z_omega.scale(g_omega * g_omega).add(&z_lambda.scale(g_lambda * g_lambda));
    let x = x_matrix(m);
    let e = lag_matrix(formation, d.tau_hi);
    let two_mu = mu + mu;
    let b1_scaled = l.b1.scale(half_delta * k);
    let blocks = [
        (0, 0, BallMatrix::identity(nb2).scale(two_mu * (beta - nf * k))),
        (0, 1, b1_scaled.scale(mu)),
        (0, 3, l.b2.scale(mu * k)),
        (0, 4, p.scale(-(nf * k))),
        (1, 1, z_omega.neg()),
        (1, 4, b1_scaled.transpose().mul(&p)),
        (2, 2, z_lambda.neg().add(&e.transpose().mul(&x).mul(&e).symmetrize())),
        (3, 3, x.neg()),
        (3, 4, l.b2.transpose().mul(&p).scale(k)),
        (4, 4, p.neg()),
    ];
    let offsets = [0, nb2, 2 * nb2, 3 * nb2, 3 * nb2 + 2 * n];
    let size = omega_corrected_size(n);
    let mut out = BallMatrix::zeros(size, size);
    for (r, c, block) in blocks {
        if r != c {
            out.set_block(offsets[c], offsets[r], &block.transpose());
        }
        out.set_block(offsets[r], offsets[c], &block);
    }
    out
}

/// `blkdiag(S_1, …)` of 2×2 matrices.
fn z_of(s: &[[[f64; 2]; 2]]) -> BallMatrix {
    let blocks: Vec<BallMatrix> = s.iter().map(|s| BallMatrix::exact(DMatrix::from_fn(2, 2, |i, j| s[i][j]))).collect();
    BallMatrix::block_diagonal(&blocks)
}

/// `X = blkdiag(x_m I2)`, `x_1 = 1`, `x_{m+1} = µ_m` (as X1 of (27)).
fn x_matrix(m: &Multipliers) -> BallMatrix {
    let diag: Vec<Ball> = std::iter::once(1.0).chain(m.mus.iter().copied()).flat_map(|x| [Ball::exact(x); 2]).collect();
    BallMatrix::diagonal(&diag)
}

/// (T′5): `ξ′ = E λ̄`, 2N × 2N̄: row block m, column block of pair (k, m) is `2Nτ_hi C_k`, with
/// `C_k = [[c̃_x, c̃_y], [−c̃_y, c̃_x]]` the rows `c̃_k'`, `c̃⊥_k'` of the centred target point
/// `c̃_k = c_k − (1/N)Σ_j c_j` (ξ′_m = v^τ_m − v, up to sign, with v the (X, Y) of (8)).
pub fn lag_matrix(formation: &Formation, tau_hi: f64) -> BallMatrix {
    let n = formation.n();
    let pairs = formation.pairs();
    let pts = formation.points();
    let sum = |f: &dyn Fn(usize) -> f64| (0..n).fold(Ball::exact(0.0), |acc, j| acc + Ball::exact(f(j)));
    let mean = [sum(&|j| pts[j].x).div_exact(n as f64), sum(&|j| pts[j].y).div_exact(n as f64)];
    let scale = Ball::exact(2.0 * n as f64) * Ball::exact(tau_hi);
    let mut e = BallMatrix::zeros(2 * n, 2 * n * (n - 1));
    let mut put = |r: usize, c: usize, b: Ball| {
        e.mid[(r, c)] = b.mid;
        e.rad[(r, c)] = b.rad;
    };
    for (a, (k, m)) in pairs.iter().enumerate() {
        let cx = (Ball::exact(pts[k].x) - mean[0]) * scale;
        let cy = (Ball::exact(pts[k].y) - mean[1]) * scale;
        put(2 * m, 2 * a, cx);
        put(2 * m, 2 * a + 1, cy);
        put(2 * m + 1, 2 * a, -cy);
        put(2 * m + 1, 2 * a + 1, cx);
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{random_formation, random_multipliers};
    use nalgebra::{DVector, Vector2};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// ξ′_m = E λ̄ with λ_km = (q_km(t − τ_km) − q_km(t))/τ_hi equals 2N·(v^τ_m − v)/... : the
    /// lag matrix maps the measurement changes onto the change of (X, Y) of (8), up to the
    /// factor −1 and rotation conventions that leave norms unchanged.
    #[test]
    fn lag_matrix_maps_measurement_changes_onto_the_change_of_atan2_arguments() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let f = random_formation(&mut rng, 5);
        let n = f.n();
        let tau_hi = 7.0;
        let e = lag_matrix(&f, tau_hi).mid;
        let pairs = f.pairs();
        // arguments (X, Y) of (8) for agent m from a measurement set p_k (p_m = 0)
        let args = |p: &[Vector2<f64>]| {
            let (mut x, mut y) = (0.0, 0.0);
            for k in 0..n {
                for j in 0..n {
                    let c = f.c(k, j);
                    let d = p[k] - p[j];
                    x += d.dot(&c);
                    y += d.x * (-c.y) + d.y * c.x;
                }
            }
            Vector2::new(x, y)
        };
        for m in 0..n {
            let now: Vec<Vector2<f64>> =
                (0..n).map(|k| if k == m { Vector2::zeros() } else { Vector2::new(rng.gen(), rng.gen()) }).collect();
            let delayed: Vec<Vector2<f64>> = now
                .iter()
                .enumerate()
                .map(|(k, p)| if k == m { *p } else { p + Vector2::new(rng.gen(), rng.gen()) })
                .collect();
            let mut lambda = DVector::zeros(2 * pairs.len());
            for k in (0..n).filter(|&k| k != m) {
                let a = pairs.index(k, m);
                let d = (delayed[k] - now[k]) / tau_hi;
                lambda[2 * a] = d.x;
                lambda[2 * a + 1] = d.y;
            }
            let xi = &e * lambda;
            let change = args(&delayed) - args(&now);
            assert!((Vector2::new(xi[2 * m], xi[2 * m + 1]).norm() - change.norm()).abs() < 1e-9 * change.norm());
        }
    }

    #[test]
    fn omega_corrected_is_symmetric_with_its_size() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let f = Formation::circle(4, 6.0).unwrap();
        let l = Lemma2::new(&f, f.assumption1_sum_at_target()).unwrap();
        let mut m = random_multipliers(&mut rng, 4);
        m.s_lambda = m.s.clone();
        let d = CorrectedData { k: 5e-3, beta: 0.01, tau_lo: 120.0, tau_hi: 180.0 };
        let om = omega_corrected(&l, &f, d, &m);
        assert_eq!(om.nrows(), 104);
        assert!(om.mid == om.mid.transpose(), "Ω′ must be exactly symmetric");
        assert_eq!(omega_corrected_size(12), 1080);
    }
}
