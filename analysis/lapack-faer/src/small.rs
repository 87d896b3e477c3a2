//! Kernels for the tiny matrices that dominate Clarabel's PSD cones (n = 4, 5 for the
//! split Theorem-2 LMI). faer 0.21's dense eigen/SVD drivers cost 2.5–7 µs at these
//! sizes (measured: `examples/micro.rs`), which made the shim ~60 % of solve time;
//! these are 5–10× faster. Larger matrices, and anything these kernels do not
//! converge on, go to faer.

use faer::{Mat, MatRef};

/// Largest dimension handled by the Jacobi kernels.
pub(crate) const JACOBI_MAX: usize = 8;

/// Largest `m·n·k` for which the BLAS-3 kernels use plain loops instead of faer.
pub(crate) const LOOP_MAX_FLOPS: usize = 12 * 12 * 12;

/// Column-major owned copy of a (possibly transposed, strided) view.
pub(crate) fn dense(a: MatRef<'_, f64>) -> Vec<f64> {
    let (m, n) = (a.nrows(), a.ncols());
    let mut v = Vec::with_capacity(m * n);
    for j in 0..n {
        for i in 0..m {
            v.push(a[(i, j)]);
        }
    }
    v
}

/// `T = opA · opBᵀ` (`n × n`, column-major) by plain loops; `opA`, `opB` are `n × k`.
pub(crate) fn abt(op_a: MatRef<'_, f64>, op_b: MatRef<'_, f64>) -> Vec<f64> {
    let (n, k) = (op_a.nrows(), op_a.ncols());
    let (a, b) = (dense(op_a), dense(op_b));
    let mut t = vec![0.0; n * n];
    for p in 0..k {
        let ap = &a[p * n..(p + 1) * n];
        let bp = &b[p * n..(p + 1) * n];
        for j in 0..n {
            let bj = bp[j];
            let col = &mut t[j * n..(j + 1) * n];
            for (c, &x) in col.iter_mut().zip(ap) {
                *c += x * bj;
            }
        }
    }
    t
}

/// `opA · opB` (`m × n`, column-major) by plain loops.
pub(crate) fn ab(op_a: MatRef<'_, f64>, op_b: MatRef<'_, f64>) -> Vec<f64> {
    let (m, k, n) = (op_a.nrows(), op_a.ncols(), op_b.ncols());
    let a = dense(op_a);
    let mut t = vec![0.0; m * n];
    for j in 0..n {
        let col = &mut t[j * m..(j + 1) * m];
        for p in 0..k {
            let bpj = op_b[(p, j)];
            if bpj != 0.0 {
                for (c, &x) in col.iter_mut().zip(&a[p * m..(p + 1) * m]) {
                    *c += x * bpj;
                }
            }
        }
    }
    t
}

/// Eigenvalues (unsorted) and optionally eigenvectors (columns) of the symmetric `n × n`
/// matrix `a` (full storage, column-major) by the cyclic Jacobi method with threshold
/// (Rutishauser's `jacobi`, as in Numerical Recipes §11.1). `None` if it has not
/// converged after 50 sweeps.
pub(crate) fn jacobi_eig(n: usize, a: &mut [f64], vectors: bool) -> Option<(Vec<f64>, Option<Vec<f64>>)> {
    let idx = |i: usize, j: usize| i + j * n;
    let mut v = if vectors {
        let mut v = vec![0.0; n * n];
        for i in 0..n {
            v[idx(i, i)] = 1.0;
        }
        Some(v)
    } else {
        None
    };
    let mut d: Vec<f64> = (0..n).map(|i| a[idx(i, i)]).collect();
    let mut b = d.clone();
    let mut z = vec![0.0; n];
    // Only the strict upper triangle a[(p, q)], p < q, is used as the off-diagonal.
    let rot = |a: &mut [f64], s: f64, tau: f64, i: usize, j: usize, k: usize, l: usize| {
        let g = a[idx(i, j)];
        let h = a[idx(k, l)];
        a[idx(i, j)] = g - s * (h + g * tau);
        a[idx(k, l)] = h + s * (g - h * tau);
    };
    for sweep in 1..=50 {
        let mut sm = 0.0;
        for q in 1..n {
            for p in 0..q {
                sm += a[idx(p, q)].abs();
            }
        }
        if sm == 0.0 {
            if d.iter().chain(v.iter().flatten()).any(|x| !x.is_finite()) {
                return None;
            }
            return Some((d, v));
        }
        if !sm.is_finite() {
            return None;
        }
        let tresh = if sweep < 4 { 0.2 * sm / (n * n) as f64 } else { 0.0 };
        for p in 0..n.saturating_sub(1) {
            for q in p + 1..n {
                let apq = a[idx(p, q)];
                let g = 100.0 * apq.abs();
                if sweep > 4 && d[p].abs() + g == d[p].abs() && d[q].abs() + g == d[q].abs() {
                    a[idx(p, q)] = 0.0;
                } else if apq.abs() > tresh {
                    let h = d[q] - d[p];
                    let t = if h.abs() + g == h.abs() {
                        apq / h
                    } else {
                        let theta = 0.5 * h / apq;
                        let t = 1.0 / (theta.abs() + (1.0 + theta * theta).sqrt());
                        if theta < 0.0 {
                            -t
                        } else {
                            t
                        }
                    };
                    let c = 1.0 / (1.0 + t * t).sqrt();
                    let s = t * c;
                    let tau = s / (1.0 + c);
                    let h = t * apq;
                    z[p] -= h;
                    z[q] += h;
                    d[p] -= h;
                    d[q] += h;
                    a[idx(p, q)] = 0.0;
                    for j in 0..p {
                        rot(a, s, tau, j, p, j, q);
                    }
                    for j in p + 1..q {
                        rot(a, s, tau, p, j, j, q);
                    }
                    for j in q + 1..n {
                        rot(a, s, tau, p, j, q, j);
                    }
                    if let Some(v) = v.as_mut() {
                        for j in 0..n {
                            rot(v, s, tau, j, p, j, q);
                        }
                    }
                }
            }
        }
        for p in 0..n {
            b[p] += z[p];
            d[p] = b[p];
            z[p] = 0.0;
        }
    }
    None
}

/// Thin SVD of the `m × n` matrix `a` (column-major), `m >= n`, by one-sided (Hestenes)
/// Jacobi: returns unsorted `(σ, U (m × n), V (n × n))`. `None` if it did not converge
/// in 60 sweeps or `a` is numerically rank deficient (U's columns would not be
/// well defined); the caller then uses faer.
pub(crate) fn jacobi_svd(m: usize, n: usize, a: &[f64]) -> Option<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    debug_assert!(m >= n);
    let mut u = a.to_vec();
    let mut v = vec![0.0; n * n];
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
        return None;
    }
    let sigma: Vec<f64> = (0..n).map(|j| u[j * m..(j + 1) * m].iter().map(|x| x * x).sum::<f64>().sqrt()).collect();
    let smax = sigma.iter().copied().fold(0.0, f64::max);
    if sigma.iter().chain(&v).any(|x| !x.is_finite()) || !(smax > 0.0) || sigma.iter().any(|&s| s <= (m as f64) * eps * smax) {
        return None;
    }
    for j in 0..n {
        let inv = 1.0 / sigma[j];
        for x in &mut u[j * m..(j + 1) * m] {
            *x *= inv;
        }
    }
    Some((sigma, u, v))
}

pub(crate) fn to_mat(m: usize, n: usize, v: &[f64]) -> Mat<f64> {
    Mat::from_fn(m, n, |i, j| v[i + j * m])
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
