//! Kernels for the small matrices that dominate Clarabel's PSD cones (n = 4, 5 and the
//! 2N × 2N Laplacian block for the split Theorem-2 LMI). faer 0.21's dense eigen/SVD
//! drivers cost 2.5–7 µs at n = 4–5 and ~50 µs for eigenvalues at n = 24 (measured:
//! `examples/micro.rs`), which made the shim ~60 % of solve time. Larger matrices, and
//! anything these kernels do not converge on, go to faer.

use faer::reborrow::ReborrowMut;
use faer::MatRef;

/// Largest dimension handled by the one-sided Jacobi SVD (at n = 8 it is no faster
/// than faer).
pub(crate) const JACOBI_MAX: usize = 6;

/// Largest dimension handled by the tridiagonal-QL eigenvalue kernel (covers the
/// 2N × 2N Laplacian block up to N = 32).
pub(crate) const EIG_MAX: usize = 64;

/// Largest `m·n·k` for which the BLAS-3 kernels use plain loops instead of faer.
pub(crate) const LOOP_MAX_FLOPS: usize = 12 * 12 * 12;

#[allow(clippy::large_enum_variant)] // the point: 512 bytes on the stack, no allocation
/// A scratch buffer on the stack when small (no allocation in the hot path), on the heap
/// otherwise.
pub(crate) enum Buf {
    Stack([f64; STACK], usize),
    Heap(Vec<f64>),
}

const STACK: usize = 64;

impl Buf {
    pub(crate) fn zeros(len: usize) -> Buf {
        if len <= STACK {
            Buf::Stack([0.0; STACK], len)
        } else {
            Buf::Heap(vec![0.0; len])
        }
    }
}

impl core::ops::Deref for Buf {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        match self {
            Buf::Stack(a, n) => &a[..*n],
            Buf::Heap(v) => v,
        }
    }
}

impl core::ops::DerefMut for Buf {
    fn deref_mut(&mut self) -> &mut [f64] {
        match self {
            Buf::Stack(a, n) => &mut a[..*n],
            Buf::Heap(v) => v,
        }
    }
}

/// Column-major copy of a (possibly transposed, strided) view.
pub(crate) fn dense(a: MatRef<'_, f64>) -> Buf {
    let (m, n) = (a.nrows(), a.ncols());
    let mut v = Buf::zeros(m * n);
    for j in 0..n {
        for i in 0..m {
            v[i + j * m] = a[(i, j)];
        }
    }
    v
}

/// Column `j` of a view with unit row stride, as a slice.
fn col(a: MatRef<'_, f64>, j: usize) -> Option<&[f64]> {
    a.col(j).try_as_col_major().map(|c| c.as_slice())
}

/// `C += alpha · opA · opB` by plain loops over contiguous columns (the views come from
/// column-major arrays, so `opX` or `opXᵀ` has unit row stride). Returns `false`, having
/// changed nothing, for any other layout.
pub(crate) fn gemm_acc(alpha: f64, op_a: MatRef<'_, f64>, op_b: MatRef<'_, f64>, mut c: faer::MatMut<'_, f64>) -> bool {
    let (m, k, n) = (op_a.nrows(), op_a.ncols(), op_b.ncols());
    // Exactly the condition under which `col` (faer's `try_as_col_major`) succeeds, so
    // the loops below never meet a `None` after C has been changed.
    let unit = |a: MatRef<'_, f64>| a.row_stride() == 1;
    let a_cols = unit(op_a);
    let b_cols = unit(op_b);
    if c.row_stride() != 1 || !(a_cols || unit(op_a.transpose())) || !(b_cols || unit(op_b.transpose())) {
        return false;
    }
    let (at, bt) = (op_a.transpose(), op_b.transpose());
    let mut gathered = Buf::zeros(if b_cols { 0 } else { k });
    for j in 0..n {
        // opB(:, j): a column of B, or row j of the stored Bᵀ gathered.
        let bj: &[f64] = if b_cols {
            match col(op_b, j) {
                Some(s) => s,
                None => return false,
            }
        } else {
            for p in 0..k {
                gathered[p] = col(bt, p).map_or(f64::NAN, |s| s[j]);
            }
            &gathered
        };
        let Some(cj) = c.rb_mut().col_mut(j).try_as_col_major_mut().map(|c| c.as_slice_mut()) else {
            return false;
        };
        if a_cols {
            for (p, &b) in bj.iter().enumerate() {
                let s = alpha * b;
                if let Some(ap) = col(op_a, p) {
                    for (ci, &x) in cj.iter_mut().zip(ap) {
                        *ci += s * x;
                    }
                }
            }
        } else {
            for (i, ci) in cj.iter_mut().enumerate().take(m) {
                if let Some(ai) = col(at, i) {
                    let dot: f64 = ai.iter().zip(bj).map(|(x, y)| x * y).sum();
                    *ci += alpha * dot;
                }
            }
        }
    }
    true
}

/// Eigenvalues (unsorted, into `d`) of the symmetric `n × n` matrix `a` (full storage,
/// column-major, destroyed), `n <= EIG_MAX`: Householder tridiagonalisation and the
/// implicit QL iteration with Wilkinson-type shifts (`tred2` + `tqli` without
/// eigenvectors, Numerical Recipes §11.2–11.3; the same Pal–Walker–Kahan family as
/// LAPACK's `dsterf`). `false` if an eigenvalue needs more than 30 iterations or the
/// result is not finite; the caller then uses faer.
pub(crate) fn sym_eigenvalues(n: usize, a: &mut [f64], d: &mut [f64]) -> bool {
    debug_assert!(n <= EIG_MAX && a.len() == n * n && d.len() == n);
    if n == 0 {
        return true;
    }
    // a[i][k] is row i, column k; the matrix is symmetric, so storage order is moot.
    let at = |i: usize, k: usize| i + k * n;
    let mut e = [0.0f64; EIG_MAX];
    for i in (1..n).rev() {
        let l = i - 1;
        let mut h = 0.0;
        if l > 0 {
            let scale: f64 = (0..=l).map(|k| a[at(i, k)].abs()).sum();
            if scale == 0.0 {
                e[i] = a[at(i, l)];
            } else {
                for k in 0..=l {
                    a[at(i, k)] /= scale;
                    h += a[at(i, k)] * a[at(i, k)];
                }
                let f = a[at(i, l)];
                let g = if f >= 0.0 { -h.sqrt() } else { h.sqrt() };
                e[i] = scale * g;
                h -= f * g;
                a[at(i, l)] = f - g;
                let mut f = 0.0;
                for j in 0..=l {
                    let mut g = 0.0;
                    for k in 0..=j {
                        g += a[at(j, k)] * a[at(i, k)];
                    }
                    for k in j + 1..=l {
                        g += a[at(k, j)] * a[at(i, k)];
                    }
                    e[j] = g / h;
                    f += e[j] * a[at(i, j)];
                }
                let hh = f / (h + h);
                for j in 0..=l {
                    let f = a[at(i, j)];
                    let g = e[j] - hh * f;
                    e[j] = g;
                    for k in 0..=j {
                        a[at(j, k)] -= f * e[k] + g * a[at(i, k)];
                    }
                }
            }
        } else {
            e[i] = a[at(i, l)];
        }
    }
    for (i, di) in d.iter_mut().enumerate() {
        *di = a[at(i, i)];
    }
    // QL on the tridiagonal (d, e): shift the subdiagonal down first.
    for i in 1..n {
        e[i - 1] = e[i];
    }
    e[n - 1] = 0.0;
    for l in 0..n {
        let mut iter = 0;
        loop {
            let mut m = l;
            while m + 1 < n {
                let dd = d[m].abs() + d[m + 1].abs();
                if e[m].abs() + dd == dd {
                    break;
                }
                m += 1;
            }
            if m == l {
                break;
            }
            iter += 1;
            if iter > 30 {
                return false;
            }
            let mut g = (d[l + 1] - d[l]) / (2.0 * e[l]);
            let mut r = g.hypot(1.0);
            g = d[m] - d[l] + e[l] / (g + r.copysign(g));
            let (mut s, mut c, mut p) = (1.0, 1.0, 0.0);
            let mut underflow = false;
            let mut i = m;
            while i > l {
                i -= 1;
                let f = s * e[i];
                let b = c * e[i];
                r = f.hypot(g);
                e[i + 1] = r;
                if r == 0.0 {
                    d[i + 1] -= p;
                    e[m] = 0.0;
                    underflow = true;
                    break;
                }
                s = f / r;
                c = g / r;
                g = d[i + 1] - p;
                r = (d[i] - g) * s + 2.0 * c * b;
                p = s * r;
                d[i + 1] = g + p;
                g = c * r - b;
            }
            if underflow {
                continue;
            }
            d[l] -= p;
            e[l] = g;
            e[m] = 0.0;
        }
    }
    d.iter().all(|x| x.is_finite())
}

/// Thin SVD of the `m × n` matrix in `u` (column-major), `m >= n`, n <= 8, by one-sided
/// (Hestenes) Jacobi: on success `u` holds U (`m × n`), `v` V (`n × n`) and `sigma` the
/// singular values, unsorted. `false` if it did not converge in 60 sweeps or the matrix
/// is numerically rank deficient (U's columns would not be well defined); the caller
/// then uses faer.
pub(crate) fn jacobi_svd(m: usize, n: usize, u: &mut [f64], v: &mut [f64], sigma: &mut [f64]) -> bool {
    debug_assert!(m >= n && n <= JACOBI_MAX && u.len() == m * n && v.len() == n * n && sigma.len() == n);
    v.fill(0.0);
    for i in 0..n {
        v[i + i * n] = 1.0;
    }
    let eps = f64::EPSILON;
    let mut converged = false;
    for _ in 0..60 {
        let mut rotated = false;
        for p in 0..n.saturating_sub(1) {
            for q in p + 1..n {
                let (up, uq) = (&u[p * m..(p + 1) * m], &u[q * m..(q + 1) * m]);
                let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                for (x, y) in up.iter().zip(uq) {
                    alpha += x * x;
                    beta += y * y;
                    gamma += x * y;
                }
                if gamma == 0.0 || gamma.abs() <= eps * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for i in 0..m {
                    let (x, y) = (u[i + p * m], u[i + q * m]);
                    u[i + p * m] = c * x - s * y;
                    u[i + q * m] = s * x + c * y;
                }
                for i in 0..n {
                    let (x, y) = (v[i + p * n], v[i + q * n]);
                    v[i + p * n] = c * x - s * y;
                    v[i + q * n] = s * x + c * y;
                }
            }
        }
        if !rotated {
            converged = true;
            break;
        }
    }
    if !converged {
        return false;
    }
    for j in 0..n {
        sigma[j] = u[j * m..(j + 1) * m].iter().map(|x| x * x).sum::<f64>().sqrt();
    }
    let smax = sigma.iter().copied().fold(0.0, f64::max);
    if sigma.iter().chain(v.iter()).any(|x| !x.is_finite())
        || smax <= 0.0
        || sigma.iter().any(|&s| s <= (m as f64) * eps * smax)
    {
        return false;
    }
    for j in 0..n {
        let inv = 1.0 / sigma[j];
        for x in &mut u[j * m..(j + 1) * m] {
            *x *= inv;
        }
    }
    true
}

/// Sorts `0..n` by `key` (ascending) into a fixed array: the permutation for n <= 64.
pub(crate) fn order_by(n: usize, key: impl Fn(usize) -> f64) -> [usize; EIG_MAX] {
    let mut o = [0usize; EIG_MAX];
    for (i, x) in o.iter_mut().enumerate().take(n) {
        *x = i;
    }
    o[..n].sort_by(|&i, &j| key(i).total_cmp(&key(j)));
    o
}

/// A power of two close to `max |a_ij|` (1 for a zero matrix), so that scaling by it is
/// exact and keeps the Jacobi kernels away from overflow and underflow.
pub(crate) fn pow2_scale(a: &[f64]) -> f64 {
    let amax = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if amax == 0.0 || !amax.is_finite() {
        return 1.0;
    }
    2f64.powi(amax.log2().round() as i32)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// The fast paths must actually be taken on ordinary input (not silently fall back).
    #[test]
    fn kernels_converge_on_random_input() {
        let mut seed = 7;
        for n in 1..=EIG_MAX {
            let mut a = vec![0.0; n * n];
            for j in 0..n {
                for i in 0..=j {
                    let v = lcg(&mut seed);
                    a[i + j * n] = v;
                    a[j + i * n] = v;
                }
            }
            let trace: f64 = (0..n).map(|i| a[i + i * n]).sum();
            let frob2: f64 = a.iter().map(|x| x * x).sum();
            let mut d = vec![0.0; n];
            assert!(sym_eigenvalues(n, &mut a.clone(), &mut d), "n={n}");
            assert!((d.iter().sum::<f64>() - trace).abs() < 1e-12 * n as f64);
            assert!((d.iter().map(|x| x * x).sum::<f64>() - frob2).abs() < 1e-12 * n as f64 * frob2.max(1.0));
        }
        for n in 1..=JACOBI_MAX {
            for m in [n, n + 3] {
                let mut u: Vec<f64> = (0..m * n).map(|_| lcg(&mut seed)).collect();
                let frob2: f64 = u.iter().map(|x| x * x).sum();
                let (mut v, mut s) = (vec![0.0; n * n], vec![0.0; n]);
                assert!(jacobi_svd(m, n, &mut u, &mut v, &mut s), "{m}x{n}");
                assert!((s.iter().map(|x| x * x).sum::<f64>() - frob2).abs() < 1e-12 * frob2);
            }
        }
    }
}
