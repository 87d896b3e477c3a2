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

/// The nominal map in the pair frames, `M′(s) = Qᵀ M(s) Q = σ₁(s)(L′ + σ₂(s) u′ f′ᵀ)` (real L′,
/// u′, f′; Q = blkdiag(R_p)), and scaled by `Λ^{1/2}·Λ^{−1/2}` for log-scales x. L′ is kept as
/// its factors `(QᵀE)(BQ)` of (TL4): both sparse (a pair touches two agents, an agent's forcing
/// N − 1 pairs), so a product costs O(N̄), not the O(N̄²) of the dense L′.
pub struct RotatedMap {
    left: Sparse,
    right: Sparse,
    u: DVector<f64>,
    f: DVector<f64>,
}

/// [`RotatedMap`] scaled by x: `A(s) = σ₁(L̃ + σ₂ ũ f̃ᵀ)` with `L̃ = (Λ^{1/2}QᵀE)(BQΛ^{−1/2})`.
struct ScaledMap {
    left: Sparse,
    right: Sparse,
    left_t: Sparse,
    right_t: Sparse,
    u: DVector<f64>,
    f: DVector<f64>,
}

/// A real sparse matrix as (row, column, value) triplets.
#[derive(Clone)]
struct Sparse {
    rows: usize,
    cols: usize,
    entries: Vec<(usize, usize, f64)>,
}

impl Sparse {
    fn from_dense(m: &DMatrix<f64>) -> Self {
        let entries = (0..m.ncols())
            .flat_map(|j| (0..m.nrows()).map(move |i| (i, j)))
            .filter(|&(i, j)| m[(i, j)] != 0.0)
            .map(|(i, j)| (i, j, m[(i, j)]))
            .collect();
        Self { rows: m.nrows(), cols: m.ncols(), entries }
    }

    fn transpose(&self) -> Self {
        Self { rows: self.cols, cols: self.rows, entries: self.entries.iter().map(|&(i, j, v)| (j, i, v)).collect() }
    }

    /// `diag(row) · self · diag(col)`.
    fn scaled(&self, row: &[f64], col: &[f64]) -> Self {
        let entries = self.entries.iter().map(|&(i, j, v)| (i, j, row[i] * v * col[j])).collect();
        Self { rows: self.rows, cols: self.cols, entries }
    }

    fn times(&self, v: &DVector<Complex<f64>>) -> DVector<Complex<f64>> {
        let mut out = DVector::zeros(self.rows);
        for &(i, j, m) in &self.entries {
            out[i] += v[j] * m;
        }
        out
    }
}

impl RotatedMap {
    /// `QᵀE`, `BQ`, `Qᵀu`, `Qᵀf` of the nominal map.
    pub fn new(nominal: &NominalLoop, frames: &[[[f64; 2]; 2]]) -> Self {
        let dim = 2 * frames.len();
        let q = DMatrix::from_fn(dim, dim, |i, j| if i / 2 == j / 2 { frames[i / 2][i % 2][j % 2] } else { 0.0 });
        let real = |m: &crate::rigorous::cball::CBallMatrix| m.mid().map(|z| z.re);
        let left = Sparse::from_dense(&(q.transpose() * real(&nominal.difference())));
        let right = Sparse::from_dense(&(real(nominal.forcing()) * &q));
        let (u, f) = nominal.rank_one();
        let u = DVector::from_iterator(dim, u.iter().map(|b| b.mid.re));
        let f = DVector::from_iterator(dim, f.iter().map(|b| b.mid.re));
        Self { left, right, u: q.transpose() * u, f: q.transpose() * f }
    }

    fn scaled(&self, x: &[f64]) -> ScaledMap {
        let d: Vec<f64> = x.iter().map(|v| (0.5 * v).exp()).collect();
        let inverse: Vec<f64> = d.iter().map(|v| 1.0 / v).collect();
        let agents = vec![1.0; self.right.rows];
        let left = self.left.scaled(&d, &agents);
        let right = self.right.scaled(&agents, &inverse);
        let u = DVector::from_fn(self.u.len(), |i, _| self.u[i] * d[i]);
        let f = DVector::from_fn(self.f.len(), |i, _| self.f[i] / d[i]);
        ScaledMap { left_t: left.transpose(), right_t: right.transpose(), left, right, u, f }
    }
}

impl ScaledMap {
    /// `A v`.
    fn apply(&self, s1: Complex<f64>, s2: Complex<f64>, v: &DVector<Complex<f64>>) -> DVector<Complex<f64>> {
        let ft: Complex<f64> = self.f.iter().zip(v.iter()).map(|(f, x)| x * *f).sum();
        (self.left.times(&self.right.times(v)) + self.u.map(|u| Complex::new(u, 0.0)) * (s2 * ft)) * s1
    }

    /// `A* w`.
    fn adjoint(&self, s1: Complex<f64>, s2: Complex<f64>, w: &DVector<Complex<f64>>) -> DVector<Complex<f64>> {
        let ut: Complex<f64> = self.u.iter().zip(w.iter()).map(|(u, x)| x * *u).sum();
        (self.right_t.times(&self.left_t.times(w)) + self.f.map(|f| Complex::new(f, 0.0)) * (s2.conj() * ut))
            * s1.conj()
    }

    /// The top singular value of A with its right vector (unit) and left vector, by Lanczos on
    /// `A*A` (full reorthogonalisation, `steps` steps) from `start`.
    fn top(
        &self,
        s1: Complex<f64>,
        s2: Complex<f64>,
        start: &DVector<Complex<f64>>,
        steps: usize,
    ) -> (f64, DVector<Complex<f64>>, DVector<Complex<f64>>) {
        let n = start.len();
        let steps = steps.min(n);
        let mut basis: Vec<DVector<Complex<f64>>> = Vec::with_capacity(steps);
        let mut alpha = Vec::with_capacity(steps);
        let mut beta: Vec<f64> = Vec::with_capacity(steps);
        let mut q = start.clone() / Complex::new(start.norm(), 0.0);
        for k in 0..steps {
            let mut w = self.adjoint(s1, s2, &self.apply(s1, s2, &q));
            let a = q.dotc(&w).re;
            for b in &basis {
                let c = b.dotc(&w);
                w -= b * c;
            }
            let c = q.dotc(&w);
            w -= &q * c;
            alpha.push(a);
            basis.push(q.clone());
            let norm = w.norm();
            if norm <= 1e-14 * a.abs().max(1e-300) || k + 1 == steps {
                break;
            }
            beta.push(norm);
            q = w / Complex::new(norm, 0.0);
        }
        let m = alpha.len();
        let t = DMatrix::from_fn(m, m, |i, j| {
            if i == j {
                alpha[i]
            } else if i + 1 == j || j + 1 == i {
                beta[i.min(j)]
            } else {
                0.0
            }
        });
        let eig = t.symmetric_eigen();
        let (top, _) = eig.eigenvalues.iter().enumerate().max_by(|x, y| x.1.total_cmp(y.1)).expect("one step at least");
        let y = eig.eigenvectors.column(top);
        let mut v = DVector::zeros(n);
        for (b, c) in basis.iter().zip(y.iter()) {
            v += b * Complex::new(*c, 0.0);
        }
        let v = &v / Complex::new(v.norm(), 0.0);
        let av = self.apply(s1, s2, &v);
        let sigma = av.norm();
        let u = if sigma > 0.0 { av / Complex::new(sigma, 0.0) } else { v.clone() };
        (sigma, v, u)
    }
}

/// A start vector with no symmetry (a uniform one can lie in an invariant subspace of a
/// symmetric formation and miss the top singular vector).
fn generic_start(dim: usize) -> DVector<Complex<f64>> {
    let v = DVector::from_fn(dim, |k, _| Complex::new((1.0 + 3.1 * k as f64).sin(), (2.0 + 1.7 * k as f64).cos()));
    let norm = v.norm();
    v / Complex::new(norm, 0.0)
}

/// σ₁, σ₂ at `s = −β + iω` in floating point.
fn sigmas_at(nominal: &NominalLoop, beta: f64, omega: f64) -> Option<(Complex<f64>, Complex<f64>)> {
    nominal.sigmas(crate::rigorous::cball::CBall::exact(Complex::new(-beta, omega))).map(|(a, b)| (a.mid, b.mid))
}

/// Log-scales x (zero mean) minimising the largest scaled gain of M over the frequencies
/// `omegas` at `Re s = −β`; returns x and that gain.
pub fn optimise(
    nominal: &NominalLoop,
    frames: &[[[f64; 2]; 2]],
    beta: f64,
    omegas: &[f64],
    iterations: usize,
) -> (Vec<f64>, f64) {
    let rotated = RotatedMap::new(nominal, frames);
    let points: Vec<(Complex<f64>, Complex<f64>)> =
        omegas.iter().filter_map(|&w| sigmas_at(nominal, beta, w)).collect();
    let dim = frames.len() * 2;
    let mut x = vec![0.0; dim];
    let mut starts: Vec<DVector<Complex<f64>>> = points.iter().map(|_| generic_start(dim)).collect();
    let mut best = (f64::INFINITY, x.clone());
    let mut step = 0.3;
    for iteration in 0..iterations {
        let scaled = rotated.scaled(&x);
        let steps = if iteration == 0 { 40 } else { 6 };
        let values: Vec<(f64, Vec<f64>)> = points
            .iter()
            .zip(starts.iter_mut())
            .map(|(&(s1, s2), start)| {
                let (sigma, v, u) = scaled.top(s1, s2, start, steps);
                *start = v.clone();
                (sigma, (0..dim).map(|c| 0.5 * sigma * (u[c].norm_sqr() - v[c].norm_sqr())).collect())
            })
            .collect();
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

/// The scaled gain `‖Λ^{1/2}QᵀMQΛ^{−1/2}‖` at each of `omegas` for log-scales x (floating
/// point; each frequency's Lanczos starts from its neighbour's top vector).
pub fn scaled_gain(nominal: &NominalLoop, frames: &[[[f64; 2]; 2]], beta: f64, x: &[f64], omegas: &[f64]) -> Vec<f64> {
    let scaled = RotatedMap::new(nominal, frames).scaled(x);
    let mut start = generic_start(x.len());
    omegas
        .iter()
        .map(|&w| match sigmas_at(nominal, beta, w) {
            Some((s1, s2)) => {
                let mixed = &start + generic_start(x.len()) * Complex::new(0.1, 0.0);
                let (sigma, v, _) = scaled.top(s1, s2, &mixed, 40);
                start = v;
                sigma
            }
            None => f64::INFINITY,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use pfc_models::DelayBounds;

    /// The factored, sparse products equal the dense `Λ^{1/2} Qᵀ M(s) Q Λ^{−1/2}` and its adjoint.
    #[test]
    fn the_sparse_scaled_map_is_the_dense_scaled_nominal_map() {
        let f = Formation::circle(4, 6.0).unwrap();
        let nominal = NominalLoop::new(&f, 5e-3, DelayBounds::new(20.0, 60.0).unwrap());
        let frames = pair_frames(&f);
        let dim = 2 * frames.len();
        let x: Vec<f64> = (0..dim).map(|k| 0.3 * (k as f64 * 1.3).sin()).collect();
        let s = Complex::new(-0.01, 0.02);
        let (s1, s2) = sigmas_at(&nominal, 0.01, 0.02).unwrap();
        let q = DMatrix::from_fn(dim, dim, |i, j| {
            Complex::new(if i / 2 == j / 2 { frames[i / 2][i % 2][j % 2] } else { 0.0 }, 0.0)
        });
        let d = |i: usize| Complex::new((0.5 * x[i]).exp(), 0.0);
        let rotated = q.adjoint() * nominal.matrix(s).unwrap() * &q;
        let dense = DMatrix::from_fn(dim, dim, |i, j| rotated[(i, j)] * d(i) / d(j));
        let map = RotatedMap::new(&nominal, &frames).scaled(&x);
        let v = generic_start(dim);
        let apply = map.apply(s1, s2, &v);
        let adjoint = map.adjoint(s1, s2, &v);
        assert!((&apply - &dense * &v).norm() < 1e-12 * apply.norm(), "A v");
        assert!((&adjoint - dense.adjoint() * &v).norm() < 1e-12 * adjoint.norm(), "A* v");
    }
}
