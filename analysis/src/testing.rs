//! Test support shared by the unit tests: random data and the written-out quadratic form of Ω.

use crate::lmi::certificate::Multipliers;
use nalgebra::{DVector, Vector2};
use pfc_models::Formation;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// N distinct random points in [−6, 6]².
pub fn random_formation(rng: &mut ChaCha8Rng, n: usize) -> Formation {
    Formation::from_points((0..n).map(|_| Vector2::new(rng.gen_range(-6.0..6.0), rng.gen_range(-6.0..6.0))).collect())
        .expect("random points are distinct")
}

/// Positive µ, µ_i and positive definite S_a, entries of order one.
pub fn random_multipliers(rng: &mut ChaCha8Rng, n: usize) -> Multipliers {
    let s = (0..n * (n - 1))
        .map(|_| {
            let (a, b, c) = (rng.gen_range(0.5..2.0), rng.gen_range(-0.3..0.3), rng.gen_range(0.5..2.0));
            [[a, b], [b, c]]
        })
        .collect();
    Multipliers {
        mu: rng.gen_range(0.5..2.0),
        mus: (1..n).map(|_| rng.gen_range(0.5..2.0)).collect(),
        s,
        s_lambda: vec![],
    }
}

/// The written-out quadratic form that the decomposition starts from:
/// `F = Σ_a f_a(e_a, v_a) + δ² Σ_m x_m ζ_m² − Σ_a ω_a' S_a ω_a − Σ_m x_m ‖ρ_m‖²`,
/// `f_a = 2µK e'(v − Ne) + 2µβ‖e‖² + K²(v − Ne)' S_a (v − Ne)`, `v_(j,i) = φ_j − φ_i`,
/// `φ_m = (δ/2) Σ_k ω_km − h_m ρ_m`, `ζ_m = Σ_{k≠m} c̄_k' ω_km`.
#[allow(clippy::too_many_arguments)]
pub fn written_out_form(
    f: &Formation,
    h: f64,
    k: f64,
    beta: f64,
    delta: f64,
    m: &Multipliers,
    e: &DVector<f64>,
    w: &DVector<f64>,
    r: &DVector<f64>,
) -> f64 {
    let n = f.n();
    let nf = n as f64;
    let p = f.pairs();
    let two = |v: &DVector<f64>, a: usize| Vector2::new(v[2 * a], v[2 * a + 1]);
    let s_of = |a: usize| nalgebra::Matrix2::new(m.s[a][0][0], m.s[a][0][1], m.s[a][1][0], m.s[a][1][1]);
    let x_of = |i: usize| if i == 0 { 1.0 } else { m.mus[i - 1] };
    let c_bar = |kk: usize| {
        let s: Vector2<f64> = (0..n).map(|j| f.c(kk, j)).sum();
        Vector2::new(s.y, -s.x)
    };
    let phi = |i: usize| {
        let om: Vector2<f64> = (0..n).filter(|&kk| kk != i).map(|kk| two(w, p.index(kk, i))).sum();
        om * (delta / 2.0) - two(r, i) * (f.sum_c_into(i).norm() / h)
    };
    let mut total = 0.0;
    for (a, (j, i)) in p.iter().enumerate() {
        let (ea, va) = (two(e, a), phi(j) - phi(i));
        let g = va - ea * nf;
        total += 2.0 * m.mu * k * ea.dot(&g) + 2.0 * m.mu * beta * ea.norm_squared() + k * k * g.dot(&(s_of(a) * g));
        total -= two(w, a).dot(&(s_of(a) * two(w, a)));
    }
    for i in 0..n {
        let zeta: f64 = (0..n).filter(|&kk| kk != i).map(|kk| c_bar(kk).dot(&two(w, p.index(kk, i)))).sum();
        total += delta * delta * x_of(i) * zeta * zeta - x_of(i) * two(r, i).norm_squared();
    }
    total
}

/// Knuth's two-sum: `s + e` is exactly `a + b` (for exact reference recomputations in tests).
pub fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `p + e` is exactly `a b` (fused multiply–add).
pub fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}
