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
/// u′, f′; Q = blkdiag(R_p)), and scaled by `Λ^{1/2}·Λ^{−1/2}` for log-scales x.
pub struct RotatedMap {
    l: DMatrix<f64>,
    u: DVector<f64>,
    f: DVector<f64>,
}

/// [`RotatedMap`] scaled by x: `A(s) = σ₁(L̃ + σ₂ ũ f̃ᵀ)`.
struct ScaledMap {
    l: DMatrix<f64>,
    lt: DMatrix<f64>,
    u: DVector<f64>,
    f: DVector<f64>,
}

impl RotatedMap {
    /// `QᵀL₀Q`, `Qᵀu`, `Qᵀf` of the nominal map.
    pub fn new(nominal: &NominalLoop, frames: &[[[f64; 2]; 2]]) -> Self {
        let dim = 2 * frames.len();
        let q = DMatrix::from_fn(dim, dim, |i, j| if i / 2 == j / 2 { frames[i / 2][i % 2][j % 2] } else { 0.0 });
        let l0 = nominal.feedthrough().mid().map(|z| z.re);
        let (u, f) = nominal.rank_one();
        let u = DVector::from_iterator(dim, u.iter().map(|b| b.mid.re));
        let f = DVector::from_iterator(dim, f.iter().map(|b| b.mid.re));
        Self { l: q.transpose() * l0 * &q, u: q.transpose() * u, f: q.transpose() * f }
    }

    fn scaled(&self, x: &[f64]) -> ScaledMap {
        let d: Vec<f64> = x.iter().map(|v| (0.5 * v).exp()).collect();
        let l = DMatrix::from_fn(self.l.nrows(), self.l.ncols(), |i, j| self.l[(i, j)] * d[i] / d[j]);
        let u = DVector::from_fn(self.u.len(), |i, _| self.u[i] * d[i]);
        let f = DVector::from_fn(self.f.len(), |i, _| self.f[i] / d[i]);
        ScaledMap { lt: l.transpose(), l, u, f }
    }
}

impl ScaledMap {
    fn real_times(m: &DMatrix<f64>, v: &DVector<Complex<f64>>) -> DVector<Complex<f64>> {
        let re = m * v.map(|z| z.re);
        let im = m * v.map(|z| z.im);
        DVector::from_fn(re.len(), |i, _| Complex::new(re[i], im[i]))
    }

    /// `A v`.
    fn apply(&self, s1: Complex<f64>, s2: Complex<f64>, v: &DVector<Complex<f64>>) -> DVector<Complex<f64>> {
        let ft: Complex<f64> = self.f.iter().zip(v.iter()).map(|(f, x)| x * *f).sum();
        (Self::real_times(&self.l, v) + self.u.map(|u| Complex::new(u, 0.0)) * (s2 * ft)) * s1
    }

    /// `A* w`.
    fn adjoint(&self, s1: Complex<f64>, s2: Complex<f64>, w: &DVector<Complex<f64>>) -> DVector<Complex<f64>> {
        let ut: Complex<f64> = self.u.iter().zip(w.iter()).map(|(u, x)| x * *u).sum();
        (Self::real_times(&self.lt, w) + self.f.map(|f| Complex::new(f, 0.0)) * (s2.conj() * ut)) * s1.conj()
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
    nominal.sigmas(super::cball::CBall::exact(Complex::new(-beta, omega))).map(|(a, b)| (a.mid, b.mid))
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
