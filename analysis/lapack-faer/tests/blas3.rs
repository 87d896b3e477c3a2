//! dgemm_, dsyrk_, dsyr2k_ against naive references.
#![allow(
    clippy::too_many_arguments,
    clippy::type_complexity,
    clippy::byte_char_slices,
    clippy::manual_ignore_case_cmp,
    clippy::needless_range_loop
)]

mod common;
use common::*;
use lapack_faer::{dgemm_, dsyr2k_, dsyrk_, take_xerbla, Xerbla};
use rand::Rng;

fn op(a: &Cm, t: bool) -> Cm {
    if t {
        a.transpose()
    } else {
        a.clone()
    }
}

const TRANS: [u8; 6] = [b'N', b'T', b'C', b'n', b't', b'c'];

/// C = alpha·op(A)·op(B) + beta·C, naive; with beta = 0 the old C is ignored.
fn gemm_ref(ta: bool, tb: bool, alpha: f64, a: &Cm, b: &Cm, beta: f64, c: &Cm) -> Cm {
    let p = op(a, ta).mul(&op(b, tb));
    let mut r = Cm::filled(c.m, c.n, c.m.max(1), 0.0);
    for j in 0..c.n {
        for i in 0..c.m {
            let old = if beta == 0.0 { 0.0 } else { beta * c.get(i, j) };
            let prod = if alpha == 0.0 { 0.0 } else { alpha * p.get(i, j) };
            r.set(i, j, prod + old);
        }
    }
    r
}

fn call_gemm(ta: u8, tb: u8, m: usize, n: usize, k: usize, alpha: f64, a: &Cm, b: &Cm, beta: f64, cc: &mut Cm) {
    let (m, n, k) = (m as i32, n as i32, k as i32);
    let (lda, ldb, ldc) = (a.ld as i32, b.ld as i32, cc.ld as i32);
    // SAFETY: all arrays are sized for their declared shapes and leading dimensions.
    unsafe {
        dgemm_(&c(ta), &c(tb), &m, &n, &k, &alpha, a.ptr(), &lda, b.ptr(), &ldb, &beta, cc.mptr(), &ldc);
    }
}

#[test]
fn dgemm_matches_naive_for_every_flag_and_shape() {
    let mut r = rng(1);
    let mut cases = 0;
    for &ta in &TRANS {
        for &tb in &TRANS {
            let (tat, tbt) = (ta.to_ascii_uppercase() != b'N', tb.to_ascii_uppercase() != b'N');
            for &(m, n, k) in
                &[(1, 1, 1), (3, 5, 2), (7, 4, 9), (17, 13, 11), (0, 3, 2), (4, 0, 3), (4, 3, 0), (70, 65, 66)]
            {
                for &(alpha, beta) in &[(1.0, 0.0), (-0.7, 0.0), (1.3, 1.0), (0.5, -2.0), (0.0, 0.3), (0.0, 0.0)] {
                    let pad = r.gen_range(0..4);
                    let (ra, ca) = if tat { (k, m) } else { (m, k) };
                    let (rb, cb) = if tbt { (n, k) } else { (k, n) };
                    let a = Cm::random(&mut r, ra, ca, ra.max(1) + pad);
                    let b = Cm::random(&mut r, rb, cb, rb.max(1) + pad);
                    let mut cc = Cm::random(&mut r, m, n, m.max(1) + 1 + pad);
                    if beta == 0.0 {
                        // BLAS: C is not read when beta = 0, so NaN must not leak.
                        for j in 0..n {
                            for i in 0..m {
                                cc.set(i, j, f64::NAN);
                            }
                        }
                    }
                    let expect = gemm_ref(tat, tbt, alpha, &a, &b, beta, &cc);
                    call_gemm(ta, tb, m, n, k, alpha, &a, &b, beta, &mut cc);
                    assert_eq!(take_xerbla(), None);
                    let got = cc.sub(0, 0, m, n);
                    let err = got.max_abs_diff(&expect);
                    assert!(err <= 1e-12 * (k as f64 + 1.0), "{ta} {tb} {m}x{n}x{k} a={alpha} b={beta}: err {err}");
                    assert!(cc.padding_intact(), "dgemm wrote outside C");
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 36 * 8 * 6);
}

#[test]
fn dgemm_alpha_zero_does_not_read_a_or_b() {
    let mut r = rng(2);
    let a = Cm::filled(3, 2, 3, f64::NAN);
    let b = Cm::filled(2, 4, 2, f64::NAN);
    let mut cc = Cm::random(&mut r, 3, 4, 3);
    let before = cc.clone();
    call_gemm(b'N', b'N', 3, 4, 2, 0.0, &a, &b, 2.0, &mut cc);
    for j in 0..4 {
        for i in 0..3 {
            assert_eq!(cc.get(i, j), 2.0 * before.get(i, j));
        }
    }
}

#[test]
fn dgemm_rejects_bad_arguments_without_touching_c() {
    let mut r = rng(3);
    let a = Cm::random(&mut r, 4, 4, 4);
    let b = Cm::random(&mut r, 4, 4, 4);
    let mut cc = Cm::random(&mut r, 4, 4, 4);
    let before = cc.data.clone();
    call_gemm(b'X', b'N', 4, 4, 4, 1.0, &a, &b, 0.0, &mut cc);
    assert_eq!(take_xerbla(), Some(Xerbla { routine: "DGEMM", arg: 1 }));
    call_gemm(b'N', b'Q', 4, 4, 4, 1.0, &a, &b, 0.0, &mut cc);
    assert_eq!(take_xerbla(), Some(Xerbla { routine: "DGEMM", arg: 2 }));
    let (m, n, k, lda, ldb, ldc) = (4, 4, 4, 3, 4, 4); // lda < m
                                                       // SAFETY: arrays are 4x4 with ld 4; the invalid lda is rejected before any access.
    unsafe {
        dgemm_(&c(b'N'), &c(b'N'), &m, &n, &k, &1.0, a.ptr(), &lda, b.ptr(), &ldb, &0.0, cc.mptr(), &ldc);
    }
    assert_eq!(take_xerbla(), Some(Xerbla { routine: "DGEMM", arg: 8 }));
    let neg = -1;
    // SAFETY: as above; m < 0 is rejected first.
    unsafe {
        dgemm_(&c(b'N'), &c(b'N'), &neg, &n, &k, &1.0, a.ptr(), &lda, b.ptr(), &ldb, &0.0, cc.mptr(), &ldc);
    }
    assert_eq!(take_xerbla(), Some(Xerbla { routine: "DGEMM", arg: 3 }));
    // C aliasing A: rejected, as Fortran forbids it.
    let mut shared = Cm::random(&mut r, 4, 4, 4);
    let p = shared.mptr();
    let (four, zero) = (4, 0.0);
    // SAFETY: both pointers denote the same valid 4x4 array; the overlap is detected
    // before any view is created.
    unsafe {
        dgemm_(&c(b'N'), &c(b'N'), &four, &four, &four, &1.0, p, &four, b.ptr(), &four, &zero, p, &four);
    }
    assert_eq!(take_xerbla(), Some(Xerbla { routine: "DGEMM", arg: 12 }));
    assert_eq!(cc.data, before);
    // Null scalar pointer: rejected, not dereferenced.
    // SAFETY: the null pointer is checked before use.
    unsafe {
        dgemm_(
            &c(b'N'),
            &c(b'N'),
            &four,
            core::ptr::null(),
            &four,
            &1.0,
            a.ptr(),
            &four,
            b.ptr(),
            &four,
            &zero,
            cc.mptr(),
            &four,
        );
    }
    assert_eq!(take_xerbla(), Some(Xerbla { routine: "DGEMM", arg: 4 }));
    assert_eq!(cc.data, before);
}

fn rank_update_ref(two: bool, upper: bool, t: bool, alpha: f64, a: &Cm, b: &Cm, beta: f64, cc: &Cm) -> Cm {
    let (oa, ob) = (op(a, t), op(b, t));
    let p = if two {
        let x = oa.mul(&ob.transpose());
        let y = ob.mul(&oa.transpose());
        let mut s = x.clone();
        for j in 0..s.n {
            for i in 0..s.m {
                s.set(i, j, x.get(i, j) + y.get(i, j));
            }
        }
        s
    } else {
        oa.mul(&oa.transpose())
    };
    let n = cc.m;
    let mut res = cc.sub(0, 0, n, n);
    for j in 0..n {
        for i in 0..n {
            if in_triangle(upper, i, j) {
                let old = if beta == 0.0 { 0.0 } else { beta * cc.get(i, j) };
                let prod = if alpha == 0.0 { 0.0 } else { alpha * p.get(i, j) };
                res.set(i, j, prod + old);
            }
        }
    }
    res
}

#[test]
fn dsyrk_and_dsyr2k_match_naive_and_leave_the_other_triangle_alone() {
    let mut r = rng(4);
    let mut cases = 0;
    for two in [false, true] {
        for &ul in &[b'U', b'L', b'u', b'l'] {
            let upper = ul.to_ascii_uppercase() == b'U';
            for &t in &TRANS {
                let tt = t.to_ascii_uppercase() != b'N';
                for &(n, k) in &[(1, 1), (4, 3), (6, 6), (10, 2), (0, 3), (5, 0), (24, 24), (66, 40)] {
                    for &(alpha, beta) in &[(1.0, 0.0), (0.5, 0.0), (-1.5, 1.0), (2.0, 0.25), (0.0, -1.0)] {
                        let pad = r.gen_range(0..3);
                        let (ra, ca) = if tt { (k, n) } else { (n, k) };
                        let a = Cm::random(&mut r, ra, ca, ra.max(1) + pad);
                        let b = Cm::random(&mut r, ra, ca, ra.max(1) + 2 * pad);
                        let mut cc = Cm::random(&mut r, n, n, n.max(1) + pad + 1);
                        fill_other_triangle(&mut cc, upper, SENTINEL);
                        if beta == 0.0 {
                            for j in 0..n {
                                for i in 0..n {
                                    if in_triangle(upper, i, j) {
                                        cc.set(i, j, f64::NAN);
                                    }
                                }
                            }
                        }
                        let expect = rank_update_ref(two, upper, tt, alpha, &a, &b, beta, &cc);
                        let (ni, ki, lda, ldb, ldc) = (n as i32, k as i32, a.ld as i32, b.ld as i32, cc.ld as i32);
                        // SAFETY: arrays sized for their shapes and leading dimensions.
                        unsafe {
                            if two {
                                dsyr2k_(
                                    &c(ul),
                                    &c(t),
                                    &ni,
                                    &ki,
                                    &alpha,
                                    a.ptr(),
                                    &lda,
                                    b.ptr(),
                                    &ldb,
                                    &beta,
                                    cc.mptr(),
                                    &ldc,
                                );
                            } else {
                                dsyrk_(&c(ul), &c(t), &ni, &ki, &alpha, a.ptr(), &lda, &beta, cc.mptr(), &ldc);
                            }
                        }
                        assert_eq!(take_xerbla(), None);
                        let got = cc.sub(0, 0, n, n);
                        // Compare bit-for-bit off the triangle (sentinels), numerically on it.
                        for j in 0..n {
                            for i in 0..n {
                                if in_triangle(upper, i, j) {
                                    let e = (got.get(i, j) - expect.get(i, j)).abs();
                                    assert!(e <= 1e-12 * (k as f64 + 1.0), "two={two} {ul} {t} n={n} k={k}: err {e}");
                                } else {
                                    assert_eq!(
                                        got.get(i, j).to_bits(),
                                        SENTINEL.to_bits(),
                                        "wrote outside the triangle"
                                    );
                                }
                            }
                        }
                        assert!(cc.padding_intact());
                        cases += 1;
                    }
                }
            }
        }
    }
    assert_eq!(cases, 2 * 4 * 6 * 8 * 5);
}

#[test]
fn dsyrk_clarabel_call_pattern() {
    // Clarabel: RRt.syrk(&R, 1, 0, Triu) on an n×n R after zeroing RRt; i.e.
    // dsyrk('U', 'N', n, n, 1, R, n, 0, C, n). The lower triangle stays zero.
    let mut r = rng(5);
    let n = 7;
    let a = Cm::random(&mut r, n, n, n);
    let mut cc = Cm::filled(n, n, n, 0.0);
    let (ni, one, zero) = (n as i32, 1.0, 0.0);
    // SAFETY: n×n arrays with ld n.
    unsafe { dsyrk_(&c(b'U'), &c(b'N'), &ni, &ni, &one, a.ptr(), &ni, &zero, cc.mptr(), &ni) };
    let full = a.mul(&a.transpose());
    for j in 0..n {
        for i in 0..n {
            if i <= j {
                assert!((cc.get(i, j) - full.get(i, j)).abs() < 1e-13);
            } else {
                assert_eq!(cc.get(i, j), 0.0);
            }
        }
    }
}

#[test]
fn dsyrk_rejects_bad_flags() {
    let mut r = rng(6);
    let a = Cm::random(&mut r, 3, 3, 3);
    let mut cc = Cm::random(&mut r, 3, 3, 3);
    let before = cc.data.clone();
    let three = 3;
    // SAFETY: 3x3 arrays, the bad flag is rejected first.
    unsafe { dsyrk_(&c(b'X'), &c(b'N'), &three, &three, &1.0, a.ptr(), &three, &0.0, cc.mptr(), &three) };
    assert_eq!(take_xerbla(), Some(Xerbla { routine: "DSYRK", arg: 1 }));
    // SAFETY: as above.
    unsafe {
        dsyr2k_(&c(b'U'), &c(b'Z'), &three, &three, &1.0, a.ptr(), &three, a.ptr(), &three, &0.0, cc.mptr(), &three)
    };
    assert_eq!(take_xerbla(), Some(Xerbla { routine: "DSYR2K", arg: 2 }));
    assert_eq!(cc.data, before);
}

#[test]
fn call_stats_count_calls_on_this_thread() {
    use lapack_faer::{call_stats, reset_call_stats, set_timing, ROUTINES};
    assert_eq!(ROUTINES[0], "DGEMM");
    reset_call_stats();
    set_timing(true);
    let mut r = rng(7);
    let a = Cm::random(&mut r, 30, 30, 30);
    let mut cc = Cm::filled(30, 30, 30, 0.0);
    call_gemm(b'N', b'N', 30, 30, 30, 1.0, &a, &a, 0.0, &mut cc);
    call_gemm(b'N', b'N', 30, 30, 30, 1.0, &a, &a, 0.0, &mut cc);
    set_timing(false);
    let s = call_stats();
    assert_eq!(s[0].0, "DGEMM");
    assert_eq!(s[0].1, 2);
    assert!(s[0].2 > 0.0);
    assert!(s[1..].iter().all(|x| x.1 == 0));
    std::thread::spawn(|| assert_eq!(lapack_faer::call_stats()[0].1, 0)).join().unwrap();
}
