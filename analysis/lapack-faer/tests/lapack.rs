//! dpotrf_, dpotrs_, dsyevr_, dgesdd_, dgesvd_ against references (naive products,
//! nalgebra eigen/singular values).
#![allow(
    clippy::too_many_arguments,
    clippy::type_complexity,
    clippy::byte_char_slices,
    clippy::manual_ignore_case_cmp,
    clippy::needless_range_loop
)]

mod common;
use common::*;
use lapack_faer::{dgesdd_, dgesvd_, dpotrf_, dpotrs_, dsyevr_, take_xerbla, Xerbla};
use rand::Rng;

fn potrf(ul: u8, a: &mut Cm) -> i32 {
    let (n, lda, mut info) = (a.n as i32, a.ld as i32, 12345);
    // SAFETY: a is n×n with leading dimension lda.
    unsafe { dpotrf_(&c(ul), &n, a.mptr(), &lda, &mut info) };
    info
}

const SIZES: [usize; 12] = [1, 2, 3, 4, 5, 6, 9, 17, 24, 33, 64, 70];

#[test]
fn dpotrf_factors_and_writes_only_the_requested_triangle() {
    let mut r = rng(10);
    for &ul in &[b'U', b'L', b'u', b'l'] {
        let upper = ul.to_ascii_uppercase() == b'U';
        for &n in &SIZES {
            let pad = r.gen_range(0..3);
            let mut a = spd(&mut r, n, n + pad);
            let orig = a.sub(0, 0, n, n);
            // Finite sentinels in the untouched triangle: NaN would survive arithmetic
            // bit-for-bit and could not reveal an overwrite.
            fill_other_triangle(&mut a, upper, SENTINEL);
            assert_eq!(potrf(ul, &mut a), 0, "{ul} n={n}");
            let mut f = Cm::filled(n, n, n, 0.0);
            for j in 0..n {
                for i in 0..n {
                    if in_triangle(upper, i, j) {
                        f.set(i, j, a.get(i, j));
                    } else if i != j {
                        assert_eq!(
                            a.get(i, j).to_bits(),
                            SENTINEL.to_bits(),
                            "{ul} n={n}: other triangle written at ({i},{j})"
                        );
                    }
                }
            }
            assert!(a.padding_intact());
            // A = UᵀU or LLᵀ.
            let prod = if upper { f.transpose().mul(&f) } else { f.mul(&f.transpose()) };
            let err = prod.max_abs_diff(&orig);
            assert!(err < 1e-12 * n as f64 * n as f64, "{ul} n={n}: reconstruction error {err}");
            for i in 0..n {
                assert!(f.get(i, i) > 0.0);
            }
        }
    }
}

#[test]
fn dpotrf_reports_the_failing_leading_minor() {
    let mut r = rng(11);
    for &ul in &[b'U', b'L'] {
        for &n in &[1usize, 2, 4, 7, 24, 70] {
            for k in [1, n.div_ceil(2), n] {
                // A = B Bᵀ with B lower triangular; lowering A_kk below the sum of squares
                // of row k of B (excluding the diagonal) makes pivot k exactly -1 while
                // the leading minors 1..k-1 stay positive definite.
                let mut b = Cm::filled(n, n, n, 0.0);
                for j in 0..n {
                    for i in j..n {
                        b.set(i, j, if i == j { 1.0 + r.gen::<f64>() } else { r.gen_range(-1.0..1.0) });
                    }
                }
                let mut a = b.mul(&b.transpose());
                let off: f64 = (0..k - 1).map(|j| b.get(k - 1, j).powi(2)).sum();
                a.set(k - 1, k - 1, off - 1.0);
                let before = a.data.clone();
                assert_eq!(potrf(ul, &mut a), k as i32, "{ul} n={n} k={k}");
                assert_eq!(a.data, before, "A must be left unchanged on failure");
            }
            // A NaN pivot is also a failure, not a silent NaN factor.
            let mut a = spd(&mut r, n, n);
            a.set(n - 1, n - 1, f64::NAN);
            assert_eq!(potrf(ul, &mut a), n as i32);
        }
    }
}

#[test]
fn dpotrf_and_dpotrs_argument_errors() {
    let mut a = Cm::filled(3, 3, 3, 1.0);
    assert_eq!(potrf(b'X', &mut a), -1);
    assert_eq!(take_xerbla(), Some(Xerbla { routine: "DPOTRF", arg: 1 }));
    let (n, lda, mut info) = (3, 2, 0);
    // SAFETY: lda < n is rejected before any access.
    unsafe { dpotrf_(&c(b'L'), &n, a.mptr(), &lda, &mut info) };
    assert_eq!(info, -4);
    let neg = -2;
    // SAFETY: n < 0 is rejected before any access.
    unsafe { dpotrf_(&c(b'L'), &neg, a.mptr(), &n, &mut info) };
    assert_eq!(info, -2);
    let zero = 0;
    // SAFETY: n = 0 is a quick return.
    unsafe { dpotrf_(&c(b'L'), &zero, core::ptr::null_mut(), &1, &mut info) };
    assert_eq!(info, 0);
    let mut b = Cm::filled(3, 2, 3, 1.0);
    let (two, ldb) = (2, 2);
    // SAFETY: ldb < n is rejected before any access.
    unsafe { dpotrs_(&c(b'L'), &n, &two, a.ptr(), &n, b.mptr(), &ldb, &mut info) };
    assert_eq!(info, -7);
    // SAFETY: nrhs < 0 rejected before any access.
    unsafe { dpotrs_(&c(b'L'), &n, &neg, a.ptr(), &n, b.mptr(), &n, &mut info) };
    assert_eq!(info, -3);
    // A null info pointer must not crash.
    // SAFETY: the null info pointer is skipped.
    unsafe { dpotrf_(&c(b'Q'), &n, a.mptr(), &n, core::ptr::null_mut()) };
    assert_eq!(take_xerbla(), Some(Xerbla { routine: "DPOTRF", arg: 1 }));
}

#[test]
fn dpotrs_solves_and_reads_only_the_factor_triangle() {
    let mut r = rng(12);
    for &ul in &[b'U', b'L'] {
        let upper = ul == b'U';
        for &n in &SIZES {
            for nrhs in [1usize, 3] {
                let mut a = spd(&mut r, n, n + 1);
                let orig = a.sub(0, 0, n, n);
                assert_eq!(potrf(ul, &mut a), 0);
                // dpotrs must read only the factor's triangle: NaN elsewhere would leak.
                fill_other_triangle(&mut a, upper, f64::NAN);
                let x = Cm::random(&mut r, n, nrhs, n);
                let bm = orig.mul(&x);
                let mut b = Cm::filled(n, nrhs, n + 2, SENTINEL);
                for j in 0..nrhs {
                    for i in 0..n {
                        b.set(i, j, bm.get(i, j));
                    }
                }
                let (ni, nr, lda, ldb, mut info) = (n as i32, nrhs as i32, a.ld as i32, b.ld as i32, 99);
                // SAFETY: arrays sized for their shapes and leading dimensions.
                unsafe { dpotrs_(&c(ul), &ni, &nr, a.ptr(), &lda, b.mptr(), &ldb, &mut info) };
                assert_eq!(info, 0);
                let err = b.sub(0, 0, n, nrhs).max_abs_diff(&x);
                assert!(err < 1e-9, "{ul} n={n}: err {err}");
                assert!(b.padding_intact());
            }
        }
    }
}

struct Eig {
    info: i32,
    m: usize,
    w: Vec<f64>,
    z: Option<Cm>,
    isuppz: Vec<i32>,
}

#[allow(clippy::too_many_arguments)]
fn syevr(jobz: u8, range: u8, ul: u8, a: &mut Cm, vl: f64, vu: f64, il: i32, iu: i32) -> Eig {
    let n = a.n;
    let ni = n as i32;
    let lda = a.ld as i32;
    let (mut m, mut info) = (-7, 0);
    let mut w = vec![SENTINEL; n.max(1)];
    let wantz = jobz.to_ascii_uppercase() == b'V';
    let ldz = if wantz { n + 1 } else { 1 };
    let mut z = if wantz { Cm::filled(n, n, ldz, SENTINEL) } else { Cm::filled(1, 1, 1, SENTINEL) };
    let mut isuppz = vec![-1; 2 * n.max(1)];
    // Workspace query first, as Clarabel does.
    let (mut work, mut iwork) = (vec![0.0; 1], vec![0; 1]);
    let (q, abstol) = (-1, -1.0);
    let ldzi = ldz as i32;
    // SAFETY: all arrays sized as LAPACK documents; query touches only work[0], iwork[0].
    unsafe {
        dsyevr_(
            &c(jobz),
            &c(range),
            &c(ul),
            &ni,
            a.mptr(),
            &lda,
            &vl,
            &vu,
            &il,
            &iu,
            &abstol,
            &mut m,
            w.as_mut_ptr(),
            z.mptr(),
            &ldzi,
            isuppz.as_mut_ptr(),
            work.as_mut_ptr(),
            &q,
            iwork.as_mut_ptr(),
            &q,
            &mut info,
        );
    }
    assert_eq!(info, 0, "query failed");
    let (lw, liw) = (work[0] as usize, iwork[0] as usize);
    assert!(lw >= 26 * n.max(1) && liw >= 10 * n.max(1), "query below LAPACK minimum: {lw} {liw}");
    work.resize(lw, 0.0);
    iwork.resize(liw, 0);
    let (lwi, liwi) = (lw as i32, liw as i32);
    // SAFETY: as above, with the queried sizes.
    unsafe {
        dsyevr_(
            &c(jobz),
            &c(range),
            &c(ul),
            &ni,
            a.mptr(),
            &lda,
            &vl,
            &vu,
            &il,
            &iu,
            &abstol,
            &mut m,
            w.as_mut_ptr(),
            z.mptr(),
            &ldzi,
            isuppz.as_mut_ptr(),
            work.as_mut_ptr(),
            &lwi,
            iwork.as_mut_ptr(),
            &liwi,
            &mut info,
        );
    }
    let m = m.max(0) as usize;
    Eig { info, m, w, z: wantz.then_some(z), isuppz }
}

fn nalgebra_eigs(a: &Cm) -> Vec<f64> {
    let mut e: Vec<f64> =
        nalgebra::SymmetricEigen::new(a.sub(0, 0, a.n, a.n).to_na()).eigenvalues.iter().copied().collect();
    e.sort_by(f64::total_cmp);
    e
}

#[test]
fn dsyevr_all_eigenvalues_and_vectors() {
    let mut r = rng(13);
    for &jobz in &[b'N', b'V', b'n', b'v'] {
        for &ul in &[b'U', b'L'] {
            let upper = ul == b'U';
            for &n in &SIZES {
                let a0 = random_symmetric(&mut r, n, n + 2);
                let reference = nalgebra_eigs(&a0);
                let mut a = a0.clone();
                // Only the named triangle may be read.
                fill_other_triangle(&mut a, upper, f64::NAN);
                let e = syevr(jobz, b'A', ul, &mut a, 0.0, 0.0, 0, 0);
                assert_eq!(e.info, 0);
                assert_eq!(e.m, n);
                for i in 0..n {
                    assert!((e.w[i] - reference[i]).abs() < 1e-12 * n as f64, "{jobz} {ul} n={n}");
                }
                assert!(e.w.windows(2).take(n.saturating_sub(1)).all(|p| p[0] <= p[1]));
                if let Some(z) = e.z {
                    let z = z.sub(0, 0, n, n);
                    let sym = a0.sub(0, 0, n, n);
                    let az = sym.mul(&z);
                    for j in 0..n {
                        for i in 0..n {
                            assert!((az.get(i, j) - e.w[j] * z.get(i, j)).abs() < 1e-11 * n as f64);
                        }
                        let (f, l) = (e.isuppz[2 * j] as usize, e.isuppz[2 * j + 1] as usize);
                        assert!(1 <= f && f <= l && l <= n);
                        assert!((0..n).all(|i| (i + 1 >= f && i < l) || z.get(i, j) == 0.0));
                    }
                    assert!(z.orthonormality_error() < 1e-12 * n as f64);
                }
            }
        }
    }
}

#[test]
fn dsyevr_clarabel_dummy_z() {
    // Clarabel passes jobz = 'N' with ldz = n and a one-element z: z must not be touched.
    let mut r = rng(14);
    let n = 9;
    let mut a = random_symmetric(&mut r, n, n);
    let reference = nalgebra_eigs(&a);
    let ni = n as i32;
    let (mut m, mut info) = (0, 0);
    let mut w = vec![0.0; n];
    let mut z = [SENTINEL];
    let mut isuppz = vec![0; 2 * n];
    let mut work = vec![1.0];
    let mut iwork = vec![1];
    let (mut lwork, mut liwork) = (-1, -1);
    for i in 0..2 {
        // SAFETY: as Clarabel calls it: arrays sized per the query; z unused for jobz = 'N'.
        unsafe {
            dsyevr_(
                &c(b'N'),
                &c(b'A'),
                &c(b'U'),
                &ni,
                a.mptr(),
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
                &lwork,
                iwork.as_mut_ptr(),
                &liwork,
                &mut info,
            );
        }
        assert_eq!(info, 0);
        if i == 0 {
            lwork = work[0] as i32;
            liwork = iwork[0];
            work.resize(lwork as usize, 0.0);
            iwork.resize(liwork as usize, 0);
        }
    }
    assert_eq!(m, n as i32);
    assert_eq!(z[0].to_bits(), SENTINEL.to_bits());
    for i in 0..n {
        assert!((w[i] - reference[i]).abs() < 1e-12);
    }
}

#[test]
fn dsyevr_value_and_index_ranges() {
    let mut r = rng(15);
    for &jobz in &[b'N', b'V'] {
        for &ul in &[b'U', b'L'] {
            for &n in &[1usize, 5, 12, 30] {
                let a0 = random_symmetric(&mut r, n, n);
                let reference = nalgebra_eigs(&a0);
                // range = 'V': eigenvalues in (vl, vu].
                let (vl, vu) = (-0.3, 0.4);
                let e = syevr(jobz, b'V', ul, &mut a0.clone(), vl, vu, 0, 0);
                assert_eq!(e.info, 0);
                let want: Vec<f64> = reference.iter().copied().filter(|&x| x > vl && x <= vu).collect();
                assert_eq!(e.m, want.len());
                for (g, w) in e.w.iter().zip(&want) {
                    assert!((g - w).abs() < 1e-12 * n as f64);
                }
                // range = 'I': eigenvalues il..=iu.
                let il = 1 + n / 3;
                let iu = n - n / 4;
                let e = syevr(jobz, b'I', ul, &mut a0.clone(), 0.0, 0.0, il as i32, iu as i32);
                assert_eq!(e.info, 0);
                assert_eq!(e.m, iu - il + 1);
                for k in 0..e.m {
                    assert!((e.w[k] - reference[il - 1 + k]).abs() < 1e-12 * n as f64);
                }
                if let Some(zfull) = &e.z {
                    let z = zfull.sub(0, 0, n, e.m);
                    let az = a0.sub(0, 0, n, n).mul(&z);
                    for j in 0..e.m {
                        for i in 0..n {
                            assert!((az.get(i, j) - e.w[j] * z.get(i, j)).abs() < 1e-11 * n as f64);
                        }
                    }
                    assert!(z.orthonormality_error() < 1e-12 * n as f64);
                    // Columns past m untouched.
                    for j in e.m..n {
                        assert!((0..n).all(|i| zfull.get(i, j).to_bits() == SENTINEL.to_bits()));
                    }
                }
            }
        }
    }
}

#[test]
fn dsyevr_argument_and_workspace_errors() {
    let n = 6usize;
    let mut r = rng(16);
    let mut a = random_symmetric(&mut r, n, n);
    let ni = n as i32;
    let call = |a: &mut Cm,
                jobz: u8,
                range: u8,
                ul: u8,
                vl: f64,
                vu: f64,
                il: i32,
                iu: i32,
                ldz: i32,
                lwork: i32,
                liwork: i32| {
        let (mut m, mut info) = (0, 0);
        let mut w = vec![0.0; n];
        let mut z = vec![0.0; (n + 1) * n];
        let mut isuppz = vec![0; 2 * n];
        let mut work = vec![0.0; 26 * n];
        let mut iwork = vec![0; 10 * n];
        // SAFETY: arrays are at least as large as LAPACK's minimums for n.
        unsafe {
            dsyevr_(
                &c(jobz),
                &c(range),
                &c(ul),
                &ni,
                a.mptr(),
                &ni,
                &vl,
                &vu,
                &il,
                &iu,
                &-1.0,
                &mut m,
                w.as_mut_ptr(),
                z.as_mut_ptr(),
                &ldz,
                isuppz.as_mut_ptr(),
                work.as_mut_ptr(),
                &lwork,
                iwork.as_mut_ptr(),
                &liwork,
                &mut info,
            );
        }
        info
    };
    let (lw, liw) = (26 * ni, 10 * ni);
    assert_eq!(call(&mut a, b'X', b'A', b'U', 0.0, 0.0, 0, 0, ni, lw, liw), -1);
    assert_eq!(call(&mut a, b'N', b'X', b'U', 0.0, 0.0, 0, 0, ni, lw, liw), -2);
    assert_eq!(call(&mut a, b'N', b'A', b'X', 0.0, 0.0, 0, 0, ni, lw, liw), -3);
    assert_eq!(call(&mut a, b'N', b'V', b'U', 1.0, 1.0, 0, 0, ni, lw, liw), -8);
    assert_eq!(call(&mut a, b'N', b'I', b'U', 0.0, 0.0, 0, 3, ni, lw, liw), -9);
    assert_eq!(call(&mut a, b'N', b'I', b'U', 0.0, 0.0, 3, 2, ni, lw, liw), -10);
    assert_eq!(call(&mut a, b'N', b'I', b'U', 0.0, 0.0, 3, ni + 1, ni, lw, liw), -10);
    assert_eq!(call(&mut a, b'V', b'A', b'U', 0.0, 0.0, 0, 0, ni - 1, lw, liw), -15);
    assert_eq!(call(&mut a, b'N', b'A', b'U', 0.0, 0.0, 0, 0, ni, lw - 1, liw), -18);
    assert_eq!(call(&mut a, b'N', b'A', b'U', 0.0, 0.0, 0, 0, ni, lw, liw - 1), -20);
    assert_eq!(take_xerbla(), Some(Xerbla { routine: "DSYEVR", arg: 20 }));
    assert_eq!(call(&mut a, b'N', b'A', b'U', 0.0, 0.0, 0, 0, ni, lw, liw), 0);
}

#[test]
fn dsyevr_non_finite_input_gives_nan_not_a_hang() {
    let mut a = Cm::filled(5, 5, 5, 1.0);
    a.set(2, 3, f64::INFINITY);
    a.set(3, 2, f64::INFINITY);
    let e = syevr(b'N', b'A', b'U', &mut a, 0.0, 0.0, 0, 0);
    assert_eq!(e.info, 0);
    assert!(e.w.iter().all(|x| x.is_nan()));
}

struct Svd {
    info: i32,
    s: Vec<f64>,
    u: Cm,
    vt: Cm,
    a: Cm,
}

fn gesdd(jobz: u8, a0: &Cm, pad: usize) -> Svd {
    let (m, n) = (a0.m, a0.n);
    let mn = m.min(n);
    let mut a = Cm::filled(m, n, m.max(1) + pad, SENTINEL);
    for j in 0..n {
        for i in 0..m {
            a.set(i, j, a0.get(i, j));
        }
    }
    let mut s = vec![SENTINEL; mn.max(1)];
    let mut u = Cm::filled(m, m, m.max(1) + pad, SENTINEL);
    let mut vt = Cm::filled(n, n, n.max(1) + pad, SENTINEL);
    let mut iwork = vec![0; 8 * mn.max(1)];
    let mut work = vec![0.0; 1];
    let (mi, ni, lda, ldu, ldvt, mut info) = (m as i32, n as i32, a.ld as i32, u.ld as i32, vt.ld as i32, 0);
    let q = -1;
    // SAFETY: arrays sized for full U (m×m) and VT (n×n) with their leading dimensions.
    unsafe {
        dgesdd_(
            &c(jobz),
            &mi,
            &ni,
            a.mptr(),
            &lda,
            s.as_mut_ptr(),
            u.mptr(),
            &ldu,
            vt.mptr(),
            &ldvt,
            work.as_mut_ptr(),
            &q,
            iwork.as_mut_ptr(),
            &mut info,
        );
    }
    assert_eq!(info, 0);
    let lw = work[0] as usize;
    work.resize(lw, 0.0);
    let lwi = lw as i32;
    // SAFETY: as above.
    unsafe {
        dgesdd_(
            &c(jobz),
            &mi,
            &ni,
            a.mptr(),
            &lda,
            s.as_mut_ptr(),
            u.mptr(),
            &ldu,
            vt.mptr(),
            &ldvt,
            work.as_mut_ptr(),
            &lwi,
            iwork.as_mut_ptr(),
            &mut info,
        );
    }
    Svd { info, s, u, vt, a }
}

fn nalgebra_svals(a: &Cm) -> Vec<f64> {
    let mut s: Vec<f64> = a.to_na().singular_values().iter().copied().collect();
    s.sort_by(|x, y| y.total_cmp(x));
    s
}

/// Checks U·diag(s)·Vᵀ = A with the first mn columns of U / rows of Vᵀ, orthonormality,
/// and the singular values against nalgebra.
fn check_svd(a0: &Cm, s: &[f64], u: &Cm, vt: &Cm, what: &str) {
    let (m, n) = (a0.m, a0.n);
    let mn = m.min(n);
    let reference = nalgebra_svals(a0);
    for i in 0..mn {
        assert!((s[i] - reference[i]).abs() < 1e-12 * (m + n) as f64, "{what}: s[{i}]");
    }
    let mut us = u.sub(0, 0, m, mn);
    for j in 0..mn {
        for i in 0..m {
            us.set(i, j, us.get(i, j) * s[j]);
        }
    }
    let rec = us.mul(&vt.sub(0, 0, mn, n));
    assert!(rec.max_abs_diff(a0) < 1e-12 * (m + n) as f64, "{what}: reconstruction");
    assert!(u.orthonormality_error() < 1e-12 * (m + n) as f64, "{what}: U");
    assert!(vt.transpose().orthonormality_error() < 1e-12 * (m + n) as f64, "{what}: V");
}

const SHAPES: [(usize, usize); 9] = [(1, 1), (4, 4), (5, 5), (24, 24), (7, 3), (3, 7), (40, 9), (9, 40), (70, 70)];

#[test]
fn dgesdd_every_job_and_shape() {
    let mut r = rng(17);
    for &job in &[b'N', b'S', b'A', b'O', b's', b'a'] {
        let jobu = job.to_ascii_uppercase();
        for &(m, n) in &SHAPES {
            let mn = m.min(n);
            let a0 = Cm::random(&mut r, m, n, m);
            let out = gesdd(job, &a0, 2);
            assert_eq!(out.info, 0, "{job} {m}x{n}");
            assert!(out.s.windows(2).take(mn.saturating_sub(1)).all(|p| p[0] >= p[1]));
            match jobu {
                b'N' => {
                    let reference = nalgebra_svals(&a0);
                    for i in 0..mn {
                        assert!((out.s[i] - reference[i]).abs() < 1e-12 * (m + n) as f64);
                    }
                    assert!(out.u.data.iter().all(|x| x.to_bits() == SENTINEL.to_bits()));
                    assert!(out.vt.data.iter().all(|x| x.to_bits() == SENTINEL.to_bits()));
                }
                b'S' => check_svd(&a0, &out.s, &out.u.sub(0, 0, m, mn), &out.vt.sub(0, 0, mn, n), "S"),
                b'A' => check_svd(&a0, &out.s, &out.u.sub(0, 0, m, m), &out.vt.sub(0, 0, n, n), "A"),
                _ => {
                    if m >= n {
                        check_svd(&a0, &out.s, &out.a.sub(0, 0, m, n), &out.vt.sub(0, 0, n, n), "O tall");
                    } else {
                        check_svd(&a0, &out.s, &out.u.sub(0, 0, m, m), &out.a.sub(0, 0, m, n), "O wide");
                    }
                }
            }
            assert!(out.u.padding_intact() && out.vt.padding_intact() && out.a.padding_intact());
        }
    }
}

#[test]
fn dgesdd_workspace_and_errors() {
    let mut r = rng(18);
    let (m, n) = (6usize, 4usize);
    let a0 = Cm::random(&mut r, m, n, m);
    let call = |job: u8, a: &mut Cm, ldu: i32, ldvt: i32, lwork: i32| {
        let mut s = vec![0.0; 4];
        let mut u = vec![0.0; 64];
        let mut vt = vec![0.0; 64];
        let mut work = vec![0.0; 1000];
        let mut iwork = vec![0; 32];
        let (mi, ni, lda, mut info) = (m as i32, n as i32, m as i32, 0);
        // SAFETY: arrays far larger than any shape used here.
        unsafe {
            dgesdd_(
                &c(job),
                &mi,
                &ni,
                a.mptr(),
                &lda,
                s.as_mut_ptr(),
                u.as_mut_ptr(),
                &ldu,
                vt.as_mut_ptr(),
                &ldvt,
                work.as_mut_ptr(),
                &lwork,
                iwork.as_mut_ptr(),
                &mut info,
            );
        }
        (info, work[0])
    };
    // Query returns at least the documented minimum: S: 4·mn² + 7·mn.
    let (info, w) = call(b'S', &mut a0.clone(), 6, 4, -1);
    assert_eq!(info, 0);
    assert!(w >= (4 * 16 + 7 * 4) as f64);
    assert_eq!(call(b'S', &mut a0.clone(), 6, 4, 4 * 16 + 7 * 4 - 1).0, -12);
    assert_eq!(call(b'S', &mut a0.clone(), 6, 4, 4 * 16 + 7 * 4).0, 0);
    assert_eq!(call(b'N', &mut a0.clone(), 1, 1, 3 * 4 + 28 - 1).0, -12);
    assert_eq!(call(b'A', &mut a0.clone(), 6, 4, 4 * 16 + 24 + 6 - 1).0, -12);
    assert_eq!(call(b'O', &mut a0.clone(), 1, 4, 3 * 4 + (5 * 16 + 16) - 1).0, -12); // 3mn + max(mx, 5mn² + 4mn)
    assert_eq!(call(b'X', &mut a0.clone(), 6, 4, 500).0, -1);
    assert_eq!(call(b'S', &mut a0.clone(), 5, 4, 500).0, -8);
    assert_eq!(call(b'S', &mut a0.clone(), 6, 3, 500).0, -10);
    assert_eq!(call(b'A', &mut a0.clone(), 6, 3, 500).0, -10);
    // NaN entry: info = -4 (LAPACK >= 3.7), no panic.
    let mut bad = a0.clone();
    bad.set(2, 1, f64::NAN);
    assert_eq!(call(b'S', &mut bad, 6, 4, 500).0, -4);
}

fn gesvd(ju: u8, jv: u8, a0: &Cm) -> Svd {
    let (m, n) = (a0.m, a0.n);
    let mn = m.min(n);
    let mut a = Cm::filled(m, n, m + 1, SENTINEL);
    for j in 0..n {
        for i in 0..m {
            a.set(i, j, a0.get(i, j));
        }
    }
    let mut s = vec![SENTINEL; mn.max(1)];
    let mut u = Cm::filled(m, m, m + 3, SENTINEL);
    let mut vt = Cm::filled(n, n, n + 1, SENTINEL);
    let (mi, ni, lda, ldu, ldvt, mut info) = (m as i32, n as i32, a.ld as i32, u.ld as i32, vt.ld as i32, 0);
    let mut work = vec![0.0; 1];
    let q = -1;
    // SAFETY: arrays sized for full U and VT with their leading dimensions.
    unsafe {
        dgesvd_(
            &c(ju),
            &c(jv),
            &mi,
            &ni,
            a.mptr(),
            &lda,
            s.as_mut_ptr(),
            u.mptr(),
            &ldu,
            vt.mptr(),
            &ldvt,
            work.as_mut_ptr(),
            &q,
            &mut info,
        );
    }
    assert_eq!(info, 0);
    let lw = work[0] as usize;
    assert!(lw >= (3 * mn + m.max(n)).max(5 * mn));
    work.resize(lw, 0.0);
    let lwi = lw as i32;
    // SAFETY: as above.
    unsafe {
        dgesvd_(
            &c(ju),
            &c(jv),
            &mi,
            &ni,
            a.mptr(),
            &lda,
            s.as_mut_ptr(),
            u.mptr(),
            &ldu,
            vt.mptr(),
            &ldvt,
            work.as_mut_ptr(),
            &lwi,
            &mut info,
        );
    }
    Svd { info, s, u, vt, a }
}

#[test]
fn dgesvd_every_job_pair() {
    let mut r = rng(19);
    let jobs = [b'N', b'S', b'A', b'O'];
    for &ju in &jobs {
        for &jv in &jobs {
            if ju == b'O' && jv == b'O' {
                continue;
            }
            for &(m, n) in &[(5usize, 5usize), (8, 3), (3, 8), (30, 30)] {
                let mn = m.min(n);
                let a0 = Cm::random(&mut r, m, n, m);
                let out = gesvd(ju, jv, &a0);
                assert_eq!(out.info, 0);
                let reference = nalgebra_svals(&a0);
                for i in 0..mn {
                    assert!((out.s[i] - reference[i]).abs() < 1e-12 * (m + n) as f64);
                }
                let u = match ju {
                    b'N' => None,
                    b'O' => Some(out.a.sub(0, 0, m, mn)),
                    b'S' => Some(out.u.sub(0, 0, m, mn)),
                    _ => Some(out.u.sub(0, 0, m, m)),
                };
                let vt = match jv {
                    b'N' => None,
                    b'O' => Some(out.a.sub(0, 0, mn, n)),
                    b'S' => Some(out.vt.sub(0, 0, mn, n)),
                    _ => Some(out.vt.sub(0, 0, n, n)),
                };
                if ju == b'N' {
                    assert!(out.u.data.iter().all(|x| x.to_bits() == SENTINEL.to_bits()));
                }
                if jv == b'N' {
                    assert!(out.vt.data.iter().all(|x| x.to_bits() == SENTINEL.to_bits()));
                }
                if let (Some(u), Some(vt)) = (&u, &vt) {
                    check_svd(&a0, &out.s, u, vt, "gesvd");
                }
                if let Some(u) = &u {
                    assert!(u.orthonormality_error() < 1e-12 * (m + n) as f64);
                }
                if let Some(vt) = &vt {
                    assert!(vt.transpose().orthonormality_error() < 1e-12 * (m + n) as f64);
                }
                assert!(out.u.padding_intact() && out.vt.padding_intact() && out.a.padding_intact());
            }
        }
    }
}

#[test]
fn dgesvd_rejects_two_overwrites_and_small_workspace() {
    let mut a = Cm::filled(4, 4, 4, 1.0);
    let mut s = vec![0.0; 4];
    let mut u = vec![0.0; 16];
    let mut vt = vec![0.0; 16];
    let mut work = vec![0.0; 100];
    let (four, mut info) = (4, 0);
    let run = |ju: u8,
               jv: u8,
               lwork: i32,
               a: &mut Cm,
               s: &mut [f64],
               u: &mut [f64],
               vt: &mut [f64],
               work: &mut [f64],
               info: &mut i32| {
        // SAFETY: 4×4 arrays with ld 4, work of 100.
        unsafe {
            dgesvd_(
                &c(ju),
                &c(jv),
                &four,
                &four,
                a.mptr(),
                &four,
                s.as_mut_ptr(),
                u.as_mut_ptr(),
                &four,
                vt.as_mut_ptr(),
                &four,
                work.as_mut_ptr(),
                &lwork,
                info,
            );
        }
    };
    run(b'O', b'O', 100, &mut a, &mut s, &mut u, &mut vt, &mut work, &mut info);
    assert_eq!(info, -2);
    run(b'S', b'S', 15, &mut a, &mut s, &mut u, &mut vt, &mut work, &mut info);
    assert_eq!(info, -13);
    run(b'S', b'S', 20, &mut a, &mut s, &mut u, &mut vt, &mut work, &mut info);
    assert_eq!(info, 0);
}

/// Matrices that stress the small-size Jacobi kernels (n <= 8) and their fallback to
/// faer: repeated eigenvalues, zero and rank-deficient matrices, extreme scales.
fn special_matrices(r: &mut rand_chacha::ChaCha8Rng, m: usize, n: usize) -> Vec<(String, Cm)> {
    let mut out = Vec::new();
    out.push(("zero".into(), Cm::filled(m, n, m, 0.0)));
    let mut id = Cm::filled(m, n, m, 0.0);
    for i in 0..m.min(n) {
        id.set(i, i, 1.0);
    }
    out.push(("identity".into(), id));
    let u = Cm::random(r, m, 1, m);
    let v = Cm::random(r, 1, n, 1);
    out.push(("rank one".into(), u.mul(&v)));
    let mut graded = Cm::random(r, m, n, m);
    for j in 0..n {
        for i in 0..m {
            graded.set(i, j, graded.get(i, j) * 10f64.powi(i as i32 * 3 - 10));
        }
    }
    out.push(("graded rows".into(), graded));
    for &sc in &[1e-200, 1e200] {
        let mut a = Cm::random(r, m, n, m);
        for x in a.data.iter_mut() {
            *x *= sc;
        }
        out.push((format!("scaled {sc:e}"), a));
    }
    out
}

fn symmetrize(a: &Cm) -> Cm {
    let n = a.n;
    let mut s = Cm::filled(n, n, n, 0.0);
    for j in 0..n {
        for i in 0..n {
            s.set(i, j, 0.5 * (a.get(i, j) + a.get(j, i)));
        }
    }
    s
}

#[test]
fn dsyevr_special_matrices_every_small_size() {
    let mut r = rng(20);
    for n in (1..=10usize).chain([16, 24, 33, 48, 64, 65]) {
        for (name, a) in special_matrices(&mut r, n, n) {
            let sym = symmetrize(&a);
            let scale = sym.data.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(f64::MIN_POSITIVE);
            let reference = nalgebra_eigs(&sym);
            for &jobz in &[b'N', b'V'] {
                let e = syevr(jobz, b'A', b'L', &mut sym.clone(), 0.0, 0.0, 0, 0);
                assert_eq!(e.info, 0, "{name} n={n}");
                for i in 0..n {
                    assert!(
                        (e.w[i] - reference[i]).abs() <= 1e-13 * n as f64 * scale,
                        "{name} n={n} {jobz}: {} vs {}",
                        e.w[i],
                        reference[i]
                    );
                }
                if let Some(z) = &e.z {
                    let z = z.sub(0, 0, n, n);
                    assert!(z.orthonormality_error() < 1e-13 * n as f64, "{name} n={n}");
                    let az = sym.mul(&z);
                    for j in 0..n {
                        for i in 0..n {
                            assert!(
                                (az.get(i, j) - e.w[j] * z.get(i, j)).abs() <= 1e-13 * n as f64 * scale,
                                "{name} n={n}"
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn dgesdd_special_matrices_every_small_shape() {
    let mut r = rng(21);
    for m in 1..=9usize {
        for n in [1, m.saturating_sub(2).max(1), m, m + 3] {
            for (name, a0) in special_matrices(&mut r, m, n) {
                let scale = a0.data.iter().fold(0.0f64, |mx, x| mx.max(x.abs())).max(f64::MIN_POSITIVE);
                let mn = m.min(n);
                for &job in &[b'S', b'A', b'N'] {
                    let out = gesdd(job, &a0, 1);
                    assert_eq!(out.info, 0);
                    let reference = nalgebra_svals(&a0);
                    for i in 0..mn {
                        assert!(
                            (out.s[i] - reference[i]).abs() <= 1e-13 * (m + n) as f64 * scale,
                            "{name} {m}x{n} {job}: {:?} vs {:?}",
                            &out.s[..mn],
                            &reference
                        );
                    }
                    if job == b'N' {
                        continue;
                    }
                    let (u, vt) = if job == b'S' {
                        (out.u.sub(0, 0, m, mn), out.vt.sub(0, 0, mn, n))
                    } else {
                        (out.u.sub(0, 0, m, m), out.vt.sub(0, 0, n, n))
                    };
                    assert!(u.orthonormality_error() < 1e-12 * (m + n) as f64, "{name} {m}x{n} {job}: U");
                    assert!(vt.transpose().orthonormality_error() < 1e-12 * (m + n) as f64, "{name} {m}x{n} {job}: V");
                    let mut us = u.sub(0, 0, m, mn);
                    for j in 0..mn {
                        for i in 0..m {
                            us.set(i, j, us.get(i, j) * out.s[j]);
                        }
                    }
                    let rec = us.mul(&vt.sub(0, 0, mn, n));
                    assert!(
                        rec.max_abs_diff(&a0) <= 1e-13 * (m + n) as f64 * scale,
                        "{name} {m}x{n} {job}: reconstruction"
                    );
                }
            }
        }
    }
}
