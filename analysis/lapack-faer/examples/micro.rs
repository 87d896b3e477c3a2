//! Per-call cost of the exported routines at Clarabel's cone sizes, next to faer's own
//! dense drivers (the reason for the small-size kernels in `src/small.rs`).
//!
//! `cargo run --release -p lapack-faer --example micro`

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self_adjoint_evd, self_adjoint_evd_scratch, ComputeEigenvectors};
use faer::{Mat, Par};
use lapack_faer::{dgemm_, dgesdd_, dpotrf_, dsyevr_};
use std::time::Instant;

fn per_call(iters: usize, mut f: impl FnMut()) -> f64 {
    f();
    let t = Instant::now();
    for _ in 0..iters {
        f();
    }
    t.elapsed().as_secs_f64() / iters as f64 * 1e6
}

fn main() {
    println!("microseconds per call (Clarabel's call patterns)");
    println!("   n | faer evd | dsyevr_ N | faer svd | dgesdd_ S | dpotrf_ | dgemm_ NN");
    for n in [4usize, 5, 8, 16, 24] {
        let a = Mat::<f64>::from_fn(n, n, |i, j| 1.0 / (1.0 + i as f64 + j as f64) + if i == j { 1.0 } else { 0.0 });
        let data: Vec<f64> = (0..n * n).map(|k| a[(k % n, k / n)]).collect();
        let iters = 200_000 / (n * n);
        let ni = n as i32;

        let mut s = faer::diag::Diag::<f64>::zeros(n);
        let mut buf =
            MemBuffer::new(self_adjoint_evd_scratch::<f64>(n, ComputeEigenvectors::No, Par::Seq, Default::default()));
        let faer_evd = per_call(iters, || {
            self_adjoint_evd(a.as_ref(), s.as_mut(), None, Par::Seq, MemStack::new(&mut buf), Default::default())
                .unwrap();
        });
        let faer_svd = per_call(iters, || {
            let _ = a.thin_svd().unwrap();
        });

        let (mut w, mut z, mut isuppz) = (vec![0.0; n], [0.0], vec![0; 2 * n]);
        let (mut work, mut iwork) = (vec![0.0; 26 * n], vec![0; 10 * n]);
        let (lw, liw, mut m, mut info) = (26 * ni, 10 * ni, 0, 0);
        let syevr = per_call(iters, || {
            let mut x = data.clone();
            // SAFETY: arrays sized per LAPACK's documented minimums for n.
            unsafe {
                dsyevr_(
                    &(b'N' as _),
                    &(b'A' as _),
                    &(b'U' as _),
                    &ni,
                    x.as_mut_ptr(),
                    &ni,
                    &0.0,
                    &0.0,
                    &0,
                    &0,
                    &-1.0,
                    &mut m,
                    w.as_mut_ptr(),
                    z.as_mut_ptr(),
                    &ni,
                    isuppz.as_mut_ptr(),
                    work.as_mut_ptr(),
                    &lw,
                    iwork.as_mut_ptr(),
                    &liw,
                    &mut info,
                );
            }
        });

        let (mut sv, mut u, mut vt) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n * n]);
        let lws = (4 * n * n + 7 * n) as i32;
        let mut work = vec![0.0; lws as usize];
        let mut iwork = vec![0; 8 * n];
        let gesdd = per_call(iters, || {
            let mut x = data.clone();
            // SAFETY: arrays sized per LAPACK's documented minimums for n.
            unsafe {
                dgesdd_(
                    &(b'S' as _),
                    &ni,
                    &ni,
                    x.as_mut_ptr(),
                    &ni,
                    sv.as_mut_ptr(),
                    u.as_mut_ptr(),
                    &ni,
                    vt.as_mut_ptr(),
                    &ni,
                    work.as_mut_ptr(),
                    &lws,
                    iwork.as_mut_ptr(),
                    &mut info,
                );
            }
        });
        let potrf = per_call(iters, || {
            let mut x = data.clone();
            // SAFETY: n×n array.
            unsafe { dpotrf_(&(b'L' as _), &ni, x.as_mut_ptr(), &ni, &mut info) };
        });
        let mut c = vec![0.0; n * n];
        let gemm = per_call(iters, || {
            // SAFETY: n×n arrays.
            unsafe {
                dgemm_(
                    &(b'N' as _),
                    &(b'N' as _),
                    &ni,
                    &ni,
                    &ni,
                    &1.0,
                    data.as_ptr(),
                    &ni,
                    data.as_ptr(),
                    &ni,
                    &0.0,
                    c.as_mut_ptr(),
                    &ni,
                );
            }
        });
        println!("{n:4} | {faer_evd:8.2} | {syevr:9.2} | {faer_svd:8.2} | {gesdd:9.2} | {potrf:7.2} | {gemm:9.2}");
    }
}
