use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self_adjoint_evd, self_adjoint_evd_scratch, ComputeEigenvectors};
use faer::{Mat, Par};
use std::time::Instant;

fn main() {
    nalgebra_part();
    for n in [4usize, 5, 8, 16, 24] {
        let a = Mat::<f64>::from_fn(n, n, |i, j| 1.0 / (1.0 + i as f64 + j as f64) + if i == j { 1.0 } else { 0.0 });
        let iters = 20000;
        let mut s = faer::diag::Diag::<f64>::zeros(n);
        let mut buf = MemBuffer::new(self_adjoint_evd_scratch::<f64>(n, ComputeEigenvectors::No, Par::Seq, Default::default()));
        let t = Instant::now();
        for _ in 0..iters {
            self_adjoint_evd(a.as_ref(), s.as_mut(), None, Par::Seq, MemStack::new(&mut buf), Default::default()).unwrap();
        }
        let evd = t.elapsed().as_secs_f64() / iters as f64;
        let t = Instant::now();
        for _ in 0..iters {
            let _ = a.svd().unwrap();
        }
        let svd = t.elapsed().as_secs_f64() / iters as f64;
        let t = Instant::now();
        for _ in 0..iters {
            let mut m = a.clone();
            let mut b = MemBuffer::new(faer::linalg::cholesky::llt::factor::cholesky_in_place_scratch::<f64>(n, Par::Seq, Default::default()));
            faer::linalg::cholesky::llt::factor::cholesky_in_place(m.as_mut(), Default::default(), Par::Seq, MemStack::new(&mut b), Default::default()).unwrap();
        }
        let chol = t.elapsed().as_secs_f64() / iters as f64;
        println!("n={n}: evd(no vec) {:.2} us, svd {:.2} us, chol {:.2} us", evd * 1e6, svd * 1e6, chol * 1e6);
    }
}

#[allow(dead_code)]
fn nalgebra_part() {
    for n in [4usize, 5, 8, 16, 24, 48] {
        let a = nalgebra::DMatrix::<f64>::from_fn(n, n, |i, j| 1.0 / (1.0 + i as f64 + j as f64) + if i == j { 1.0 } else { 0.0 });
        let iters = 20000;
        let t = Instant::now();
        let mut acc = 0.0;
        for _ in 0..iters {
            acc += a.clone().symmetric_eigenvalues()[0];
        }
        let evd = t.elapsed().as_secs_f64() / iters as f64;
        let t = Instant::now();
        for _ in 0..iters {
            acc += nalgebra::linalg::SVD::new(a.clone(), true, true).singular_values[0];
        }
        let svd = t.elapsed().as_secs_f64() / iters as f64;
        println!("nalgebra n={n}: evd(no vec) {:.2} us, svd {:.2} us ({acc:.1})", evd * 1e6, svd * 1e6);
    }
}
