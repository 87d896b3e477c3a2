//! Safe numerical kernels on faer views. No `unsafe` here: the exported routines in
//! `ffi` check their arguments, build views with `raw`, and call these.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::matmul::matmul;
use faer::linalg::svd::ComputeSvdVectors;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{Accum, Mat, MatMut, MatRef, Par};

use crate::small;

/// `C := beta·C`, with BLAS semantics for `beta = 0` (C is overwritten, never read).
fn scale_in_place(mut c: MatMut<'_, f64>, beta: f64) {
    if beta == 0.0 {
        c.fill(0.0);
    } else if beta != 1.0 {
        for j in 0..c.ncols() {
            for i in 0..c.nrows() {
                c[(i, j)] *= beta;
            }
        }
    }
}

/// `C := alpha·opA·opB + beta·C` where `opA`, `opB` are already transposed as requested.
pub(crate) fn gemm(alpha: f64, op_a: MatRef<'_, f64>, op_b: MatRef<'_, f64>, beta: f64, mut c: MatMut<'_, f64>) {
    if c.nrows() == 0 || c.ncols() == 0 {
        return;
    }
    scale_in_place(c.rb_mut(), beta);
    if alpha == 0.0 || op_a.ncols() == 0 {
        return;
    }
    let (m, n, k) = (c.nrows(), c.ncols(), op_a.ncols());
    if m * n * k <= small::LOOP_MAX_FLOPS && small::gemm_acc(alpha, op_a, op_b, c.rb_mut()) {
        return;
    }
    matmul(c, Accum::Add, op_a, op_b, alpha, Par::Seq);
}

/// Updates one triangle of `C` (`upper` or lower, diagonal included) with
/// `C_ij := alpha·T_ij + beta·C_ij` where `T_ij = t(i, j)`; the other triangle is untouched.
fn update_triangle(upper: bool, alpha: f64, beta: f64, mut c: MatMut<'_, f64>, t: impl Fn(usize, usize) -> f64) {
    let n = c.nrows();
    for j in 0..n {
        let (lo, hi) = if upper { (0, j + 1) } else { (j, n) };
        for i in lo..hi {
            let v = alpha * t(i, j);
            c[(i, j)] = if beta == 0.0 { v } else { v + beta * c[(i, j)] };
        }
    }
}

/// Symmetric rank-k update of one triangle: `C := alpha·opA·opAᵀ + beta·C`.
pub(crate) fn syrk(upper: bool, alpha: f64, op_a: MatRef<'_, f64>, beta: f64, c: MatMut<'_, f64>) {
    let n = c.nrows();
    if n == 0 {
        return;
    }
    let t = product_abt(op_a, op_a, alpha);
    update_triangle(upper, alpha, beta, c, |i, j| t[i + j * n]);
}

/// Symmetric rank-2k update of one triangle: `C := alpha·(opA·opBᵀ + opB·opAᵀ) + beta·C`.
pub(crate) fn syr2k(
    upper: bool,
    alpha: f64,
    op_a: MatRef<'_, f64>,
    op_b: MatRef<'_, f64>,
    beta: f64,
    c: MatMut<'_, f64>,
) {
    let n = c.nrows();
    if n == 0 {
        return;
    }
    let t = product_abt(op_a, op_b, alpha);
    update_triangle(upper, alpha, beta, c, |i, j| t[i + j * n] + t[j + i * n]);
}

/// `opA·opBᵀ` (zero if `alpha = 0` or `k = 0`, without reading A or B), column-major.
fn product_abt(op_a: MatRef<'_, f64>, op_b: MatRef<'_, f64>, alpha: f64) -> small::Buf {
    let (n, k) = (op_a.nrows(), op_a.ncols());
    if alpha == 0.0 || k == 0 {
        return small::Buf::zeros(n * n);
    }
    if n * n * k <= small::LOOP_MAX_FLOPS {
        let mut t = small::Buf::zeros(n * n);
        if small::gemm_acc(1.0, op_a, op_b.transpose(), MatMut::from_column_major_slice_mut(&mut t, n, n)) {
            return t;
        }
    }
    let mut t = Mat::<f64>::zeros(n, n);
    matmul(t.as_mut(), Accum::Replace, op_a, op_b.transpose(), 1.0, Par::Seq);
    small::dense(t.as_ref())
}

/// A private lower-triangular copy of the requested triangle of `a` (zeros above):
/// for `upper`, the transpose of the upper triangle.
fn lower_copy(upper: bool, a: MatRef<'_, f64>) -> Mat<f64> {
    let n = a.nrows();
    let mut l = Mat::<f64>::zeros(n, n);
    for j in 0..n {
        for i in j..n {
            l[(i, j)] = if upper { a[(j, i)] } else { a[(i, j)] };
        }
    }
    l
}

/// Cholesky factorisation of the requested triangle of `a`, written back into that
/// triangle only (`A = UᵀU` for `upper`, `A = LLᵀ` otherwise). Returns LAPACK's `info`:
/// 0, or `k > 0` if the leading minor of order `k` is not positive definite (then `a`
/// is left unchanged).
///
/// The factorisation runs on a private copy: faer's kernel may write into the other
/// triangle of its workspace, which LAPACK leaves untouched and Clarabel relies on.
pub(crate) fn potrf(upper: bool, mut a: MatMut<'_, f64>) -> i32 {
    use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};
    let n = a.nrows();
    if n == 0 {
        return 0;
    }
    let mut l = lower_copy(upper, a.rb());
    let mut buf = MemBuffer::new(cholesky_in_place_scratch::<f64>(n, Par::Seq, Default::default()));
    let res = cholesky_in_place(l.as_mut(), Default::default(), Par::Seq, MemStack::new(&mut buf), Default::default());
    match res {
        Ok(_) => {
            for j in 0..n {
                for i in j..n {
                    if upper {
                        a[(j, i)] = l[(i, j)];
                    } else {
                        a[(i, j)] = l[(i, j)];
                    }
                }
            }
            0
        }
        Err(faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index }) => {
            i32::try_from(index + 1).unwrap_or(i32::MAX)
        }
    }
}

/// Solves `A X = B` in place given the Cholesky factor in the requested triangle of `a`.
pub(crate) fn potrs(upper: bool, a: MatRef<'_, f64>, mut b: MatMut<'_, f64>) {
    use faer::linalg::triangular_solve::{solve_lower_triangular_in_place, solve_upper_triangular_in_place};
    if a.nrows() == 0 || b.ncols() == 0 {
        return;
    }
    // A = L Lᵀ with L the lower factor, or L = Uᵀ for the upper one.
    let l = lower_copy(upper, a);
    solve_lower_triangular_in_place(l.as_ref(), b.rb_mut(), Par::Seq);
    solve_upper_triangular_in_place(l.transpose(), b, Par::Seq);
}

/// Full symmetric copy of the matrix whose requested triangle is stored in `a`.
fn symmetric_copy(upper: bool, a: MatRef<'_, f64>) -> Mat<f64> {
    let n = a.nrows();
    Mat::from_fn(n, n, |i, j| {
        let (r, c) = if (i <= j) == upper { (i, j) } else { (j, i) };
        a[(r, c)]
    })
}

fn all_finite(a: MatRef<'_, f64>) -> bool {
    (0..a.ncols()).all(|j| (0..a.nrows()).all(|i| a[(i, j)].is_finite()))
}

/// Eigenvalues (ascending) and optionally eigenvectors (columns, same order) of the
/// symmetric matrix stored in one triangle of `a`. Non-finite input gives NaN output
/// (as LAPACK does in practice) rather than an error. `Err(())` if faer fails to converge.
pub(crate) fn sym_eig(upper: bool, a: MatRef<'_, f64>, vectors: bool) -> Result<(Vec<f64>, Option<Mat<f64>>), ()> {
    use faer::linalg::evd::{self_adjoint_evd, self_adjoint_evd_scratch, ComputeEigenvectors};
    let n = a.nrows();
    let full = symmetric_copy(upper, a);
    if !all_finite(full.as_ref()) {
        let z = vectors.then(|| Mat::from_fn(n, n, |_, _| f64::NAN));
        return Ok((vec![f64::NAN; n], z));
    }
    if n == 0 {
        return Ok((Vec::new(), vectors.then(|| Mat::zeros(0, 0))));
    }
    let scale = small::pow2_scale(&small::dense(full.as_ref()));
    let full = Mat::from_fn(n, n, |i, j| full[(i, j)] / scale);
    let mut s = Diag::<f64>::zeros(n);
    let mut u = vectors.then(|| Mat::<f64>::zeros(n, n));
    let job = if vectors { ComputeEigenvectors::Yes } else { ComputeEigenvectors::No };
    let mut buf = MemBuffer::new(self_adjoint_evd_scratch::<f64>(n, job, Par::Seq, Default::default()));
    self_adjoint_evd(
        full.as_ref(),
        s.as_mut(),
        u.as_mut().map(|u| u.as_mut()),
        Par::Seq,
        MemStack::new(&mut buf),
        Default::default(),
    )
    .map_err(|_| ())?;
    let vals: Vec<f64> = (0..n).map(|i| s.column_vector()[i] * scale).collect();
    // faer documents nondecreasing order; sort anyway so the contract does not rest on it.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| vals[i].total_cmp(&vals[j]));
    let w = order.iter().map(|&i| vals[i]).collect();
    let z = u.map(|u| Mat::from_fn(n, n, |i, j| u[(i, order[j])]));
    Ok((w, z))
}

/// Which singular vectors to compute.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum SvdVectors {
    None,
    /// The first `min(m, n)`.
    Thin,
    /// All of them (square `U` or `V`).
    Full,
}

impl SvdVectors {
    fn faer(self) -> ComputeSvdVectors {
        match self {
            SvdVectors::None => ComputeSvdVectors::No,
            SvdVectors::Thin => ComputeSvdVectors::Thin,
            SvdVectors::Full => ComputeSvdVectors::Full,
        }
    }
    fn cols(self, dim: usize, mn: usize) -> usize {
        match self {
            SvdVectors::None => 0,
            SvdVectors::Thin => mn,
            SvdVectors::Full => dim,
        }
    }
}

/// The SVD pieces: singular values (nonincreasing), `U` (`m × ·`), `V` (`n × ·`, not transposed).
pub(crate) struct SvdOut {
    pub s: Vec<f64>,
    pub u: Option<Mat<f64>>,
    pub v: Option<Mat<f64>>,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum SvdFail {
    NonFinite,
    NoConvergence,
}

pub(crate) fn svd(a: MatRef<'_, f64>, ju: SvdVectors, jv: SvdVectors) -> Result<SvdOut, SvdFail> {
    let (m, n) = (a.nrows(), a.ncols());
    let mn = m.min(n);
    if !all_finite(a) {
        return Err(SvdFail::NonFinite);
    }
    let ucols = ju.cols(m, mn);
    let vcols = jv.cols(n, mn);
    if mn == 0 {
        // Empty matrix: no singular values; any requested full basis is the identity.
        let u = (ju != SvdVectors::None).then(|| Mat::from_fn(m, ucols, |i, j| if i == j { 1.0 } else { 0.0 }));
        let v = (jv != SvdVectors::None).then(|| Mat::from_fn(n, vcols, |i, j| if i == j { 1.0 } else { 0.0 }));
        return Ok(SvdOut { s: Vec::new(), u, v });
    }
    if mn <= small::JACOBI_MAX && (ju != SvdVectors::Full || m <= n) && (jv != SvdVectors::Full || n <= m) {
        if let Some(out) = small_svd(a, ju, jv) {
            return Ok(out);
        }
    }
    // Scale to unit magnitude by a power of two (exact), as LAPACK does for tiny or huge
    // norms: faer 0.21 loses accuracy on entries near 1e-200 (found by the tests).
    let scale = small::pow2_scale(&small::dense(a));
    let scaled = Mat::from_fn(m, n, |i, j| a[(i, j)] / scale);
    let mut s = Diag::<f64>::zeros(mn);
    let mut u = (ju != SvdVectors::None).then(|| Mat::<f64>::zeros(m, ucols));
    let mut v = (jv != SvdVectors::None).then(|| Mat::<f64>::zeros(n, vcols));
    let mut buf =
        MemBuffer::new(faer::linalg::svd::svd_scratch::<f64>(m, n, ju.faer(), jv.faer(), Par::Seq, Default::default()));
    faer::linalg::svd::svd(
        scaled.as_ref(),
        s.as_mut(),
        u.as_mut().map(|u| u.as_mut()),
        v.as_mut().map(|v| v.as_mut()),
        Par::Seq,
        MemStack::new(&mut buf),
        Default::default(),
    )
    .map_err(|_| SvdFail::NoConvergence)?;
    let vals: Vec<f64> = (0..mn).map(|i| s.column_vector()[i] * scale).collect();
    if vals.iter().any(|x| !x.is_finite() || *x < 0.0) {
        return Err(SvdFail::NoConvergence);
    }
    // faer documents nonincreasing order; sort anyway (stable, so ties keep faer's order)
    // and permute the first min(m, n) singular vectors along.
    let mut order: Vec<usize> = (0..mn).collect();
    order.sort_by(|&i, &j| vals[j].total_cmp(&vals[i]));
    let perm = |k: usize| if k < mn { order[k] } else { k };
    let s = order.iter().map(|&i| vals[i]).collect();
    let u = u.map(|u| Mat::from_fn(u.nrows(), u.ncols(), |i, j| u[(i, perm(j))]));
    let v = v.map(|v| Mat::from_fn(v.nrows(), v.ncols(), |i, j| v[(i, perm(j))]));
    Ok(SvdOut { s, u, v })
}

/// One-sided Jacobi SVD for small matrices (thin factors only; the caller checked that
/// thin = requested). `None` to fall back to faer.
fn small_svd(a: MatRef<'_, f64>, ju: SvdVectors, jv: SvdVectors) -> Option<SvdOut> {
    let (m, n) = (a.nrows(), a.ncols());
    let mn = m.min(n);
    // Work on the tall one: A = U Σ Vᵀ, or Aᵀ = V Σ Uᵀ.
    let tall = if m >= n { a } else { a.transpose() };
    let (tm, tn) = (tall.nrows(), tall.ncols());
    let mut left = small::dense(tall);
    let scale = small::pow2_scale(&left);
    left.iter_mut().for_each(|x| *x /= scale);
    let mut right = small::Buf::zeros(tn * tn);
    let mut sig = [0.0; small::JACOBI_MAX];
    if !small::jacobi_svd(tm, tn, &mut left, &mut right, &mut sig[..tn]) {
        return None;
    }
    let order = small::order_by(mn, |i| -sig[i]);
    let s = order[..mn].iter().map(|&i| sig[i] * scale).collect();
    let left = Mat::from_fn(tm, mn, |i, j| left[i + order[j] * tm]);
    let right = Mat::from_fn(tn, mn, |i, j| right[i + order[j] * tn]);
    let (u, v) = if m >= n { (left, right) } else { (right, left) };
    Some(SvdOut { s, u: (ju != SvdVectors::None).then_some(u), v: (jv != SvdVectors::None).then_some(v) })
}
