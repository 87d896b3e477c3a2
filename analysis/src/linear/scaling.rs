//! The constant scalings D of Theorem L's small-gain test (docs/theorem-l.md §3): one 2 × 2
//! block per ordered pair, diagonal in the pair's own frame (along `c_k − c_i` and across it),
//! `S_p = R_p diag(e^{x_2p}, e^{x_2p+1}) R_pᵀ`. Each commutes with the Lemma-1 operator of its
//! pair (`Δ_p ⊗ I₂`). They are found in floating point by minimising the largest scaled gain
//! `‖Λ^{1/2} Qᵀ M(jω − β) Q Λ^{−1/2}‖` over a set of frequencies — a convex function of x
//! (the log of a diagonal scaling; Sezginer & Overton, 1990) — with a smoothed subgradient
//! method; how D was found does not matter to the proof, which checks the D it is given.

use super::nominal::NominalLoop;
use nalgebra::{Complex, DMatrix, DVector};
use pfc_models::Formation;

/// The pair frames `R_p = [d, R(π/2)d]`, `d` along `c_k − c_i`, in the order of (9).
pub fn pair_frames(formation: &Formation) -> Vec<[[f64; 2]; 2]> {
    let n = formation.n();
    let mut frames = Vec::with_capacity(n * (n - 1));
    for i in 0..n {
        for k in (0..n).filter(|&k| k != i) {
            let d = formation.c(k, i).normalize();
            frames.push([[d.x, -d.y], [d.y, d.x]]);
        }
    }
    frames
}

/// The blocks `S_p = R_p diag(e^{x_2p}, e^{x_2p+1}) R_pᵀ` as `[s11, s12, s22]`.
pub fn blocks(frames: &[[[f64; 2]; 2]], x: &[f64]) -> Vec<[f64; 3]> {
    frames
        .iter()
        .enumerate()
        .map(|(p, r)| {
            let (l1, l2) = (x[2 * p].exp(), x[2 * p + 1].exp());
            let s11 = r[0][0] * r[0][0] * l1 + r[0][1] * r[0][1] * l2;
            let s12 = r[0][0] * r[1][0] * l1 + r[0][1] * r[1][1] * l2;
            let s22 = r[1][0] * r[1][0] * l1 + r[1][1] * r[1][1] * l2;
            [s11, s12, s22]
        })
        .collect()
}

/// `Qᵀ M Q` for the block-diagonal `Q = blkdiag(R_p)`.
fn rotate(m: &DMatrix<Complex<f64>>, frames: &[[[f64; 2]; 2]]) -> DMatrix<Complex<f64>> {
    let q = DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| {
        if i / 2 == j / 2 {
            Complex::new(frames[i / 2][i % 2][j % 2], 0.0)
        } else {
            Complex::new(0.0, 0.0)
        }
    });
    q.transpose() * m * q
}

/// The largest singular value of `Λ^{1/2} A Λ^{−1/2}` and its gradient in x,
/// `(σ/2)(|u_c|² − |v_c|²)` for the top singular pair (u, v), by power iteration from `start`.
fn top(a: &DMatrix<Complex<f64>>, x: &[f64], start: &mut DVector<Complex<f64>>, iterations: usize) -> (f64, Vec<f64>) {
    let d: Vec<f64> = x.iter().map(|v| (0.5 * v).exp()).collect();
    let scaled = DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * (d[i] / d[j]));
    let adjoint = scaled.adjoint();
    let mut v = start.clone();
    let mut sigma = 0.0;
    for _ in 0..iterations {
        let u = &scaled * &v;
        let w = &adjoint * &u;
        let norm = w.norm();
        if norm == 0.0 {
            break;
        }
        v = w / Complex::new(norm, 0.0);
        let previous = sigma;
        sigma = (&scaled * &v).norm();
        // σ converges even where the top singular value is repeated (symmetric formations)
        if (sigma - previous).abs() <= 1e-9 * sigma {
            break;
        }
    }
    *start = v.clone();
    let u = if sigma > 0.0 { (&scaled * &v) / Complex::new(sigma, 0.0) } else { v.clone() };
    let grad = (0..x.len()).map(|c| 0.5 * sigma * (u[c].norm_sqr() - v[c].norm_sqr())).collect();
    (sigma, grad)
}

/// A start vector for power iterations with no symmetry (a uniform one can lie in an
/// invariant subspace of a symmetric formation and miss the top singular vector).
fn generic_start(dim: usize) -> DVector<Complex<f64>> {
    let v = DVector::from_fn(dim, |k, _| Complex::new((1.0 + 3.1 * k as f64).sin(), (2.0 + 1.7 * k as f64).cos()));
    let norm = v.norm();
    v / Complex::new(norm, 0.0)
}

/// Log-scales x (zero mean) minimising the largest scaled gain of M over the frequencies
/// `omegas` at `Re s = −β`; returns x and that gain.
pub fn optimise(nominal: &NominalLoop, frames: &[[[f64; 2]; 2]], beta: f64, omegas: &[f64], iterations: usize) -> (Vec<f64>, f64) {
    let rotated: Vec<DMatrix<Complex<f64>>> = omegas
        .iter()
        .filter_map(|&w| nominal.matrix(Complex::new(-beta, w)).map(|m| rotate(&m, frames)))
        .collect();
    let dim = frames.len() * 2;
    let mut x = vec![0.0; dim];
    let mut starts: Vec<DVector<Complex<f64>>> = rotated.iter().map(|_| generic_start(dim)).collect();
    let mut best = (f64::INFINITY, x.clone());
    let mut step = 0.3;
    for _ in 0..iterations {
        let values: Vec<(f64, Vec<f64>)> = rotated.iter().zip(starts.iter_mut()).map(|(a, s)| top(a, &x, s, 12)).collect();
        let worst = values.iter().map(|v| v.0).fold(0.0, f64::max);
        if worst < best.0 {
            best = (worst, x.clone());
        }
        if worst == 0.0 {
            break;
        }
        // a soft maximum over the frequencies, then a normalised step
        let weights: Vec<f64> = values.iter().map(|v| (80.0 * (v.0 - worst) / worst).exp()).collect();
        let total: f64 = weights.iter().sum();
        let mut grad = vec![0.0; dim];
        for (w, v) in weights.iter().zip(&values) {
            for (g, vg) in grad.iter_mut().zip(&v.1) {
                *g += w / total * vg;
            }
        }
        let norm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
        if norm == 0.0 {
            break;
        }
        for (xi, g) in x.iter_mut().zip(&grad) {
            *xi -= step * g / norm;
        }
        let mean = x.iter().sum::<f64>() / dim as f64;
        x.iter_mut().for_each(|v| *v -= mean);
        step *= 0.993;
    }
    (best.1, best.0)
}

/// The largest scaled gain over `omegas` for given log-scales (floating point).
pub fn scaled_gain(nominal: &NominalLoop, frames: &[[[f64; 2]; 2]], beta: f64, x: &[f64], omegas: &[f64]) -> Vec<f64> {
    omegas
        .iter()
        .map(|&w| match nominal.matrix(Complex::new(-beta, w)) {
            Some(m) => {
                let mut start = generic_start(x.len());
                top(&rotate(&m, frames), x, &mut start, 400).0
            }
            None => f64::INFINITY,
        })
        .collect()
}
