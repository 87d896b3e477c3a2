//! The exported routines (re-exported at the crate root, declared once by `routine!`): argument
//! checking in the order reference BLAS/LAPACK
//! checks them, then the call into the safe kernels.
//!
//! Each function returns `Err(p)` for an invalid argument number `p` (BLAS `xerbla`
//! numbering); LAPACK routines return `Ok(info)` otherwise. Pointers become views only
//! through [`crate::raw`]. Two disciplines keep views from aliasing:
//! * BLAS-3 and `dpotrs` hold a read view and a write view at once, so they first
//!   check that the written region overlaps no other region (overlap is an invalid
//!   argument, the output's number);
//! * the eigen/SVD routines read the input into owned memory, drop that view, and then
//!   write each output through its own short-lived view, so no two views coexist.

use core::ffi::{c_char, c_int};

use faer::{Mat, MatRef};

use crate::kernels::{self, SvdFail, SvdVectors};
use crate::raw::{self, any_overlap, mat_len, Region};
use crate::small;

type Res<T> = Result<T, i32>;

/// One exported routine, its C signature written once: the checking function
/// `ffi::<inner>` (returning `Err(p)` for an invalid argument `p`, and for LAPACK `Ok(info)`)
/// and the exported symbol that runs it under the routine's guard (which reports through
/// `xerbla`, catches panics and records the call).
macro_rules! routine {
    ($(#[$doc:meta])* blas $export:ident => $inner:ident($name:literal, $slot:literal)($($arg:ident: $ty:ty),+ $(,)?) $body:block) => {
        #[allow(clippy::too_many_arguments)]
        pub(crate) unsafe fn $inner($($arg: $ty),+) -> Res<()> $body

        $(#[$doc])*
        #[cfg_attr(not(feature = "system-lapack"), no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $export($($arg: $ty),+) {
            // SAFETY: forwarded BLAS contract.
            crate::blas_guard($name, $slot, || unsafe { $inner($($arg),+) })
        }
    };
    ($(#[$doc:meta])* lapack $export:ident => $inner:ident($name:literal, $slot:literal)($($arg:ident: $ty:ty),+; $info:ident $(,)?) $body:block) => {
        #[allow(clippy::too_many_arguments)]
        pub(crate) unsafe fn $inner($($arg: $ty),+) -> Res<i32> $body

        $(#[$doc])*
        #[cfg_attr(not(feature = "system-lapack"), no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $export($($arg: $ty,)+ $info: *mut c_int) {
            // SAFETY: forwarded LAPACK contract.
            unsafe { crate::lapack_guard($name, $slot, $info, || $inner($($arg),+)) }
        }
    };
}

unsafe fn int(p: *const c_int, pos: i32) -> Res<i32> {
    // SAFETY: BLAS/LAPACK contract: scalar arguments point to initialised values.
    unsafe { raw::read(p) }.ok_or(pos)
}

unsafe fn dbl(p: *const f64, pos: i32) -> Res<f64> {
    // SAFETY: as above.
    unsafe { raw::read(p) }.ok_or(pos)
}

unsafe fn flg(p: *const c_char, pos: i32) -> Res<u8> {
    // SAFETY: as above.
    unsafe { raw::flag(p) }.ok_or(pos)
}

/// `Some(transposed)` for `N`, `T`, `C` (conjugate = transpose for real data).
fn trans(c: u8) -> Option<bool> {
    match c {
        b'N' => Some(false),
        b'T' | b'C' => Some(true),
        _ => None,
    }
}

/// `Some(upper)` for `U`, `L`.
fn uplo(c: u8) -> Option<bool> {
    match c {
        b'U' => Some(true),
        b'L' => Some(false),
        _ => None,
    }
}

fn nonneg(v: i32, pos: i32) -> Res<usize> {
    usize::try_from(v).map_err(|_| pos)
}

/// `ld >= max(1, rows)`, as a usize.
fn lead(ld: i32, rows: usize, pos: i32) -> Res<usize> {
    match usize::try_from(ld) {
        Ok(l) if l >= rows.max(1) => Ok(l),
        _ => Err(pos),
    }
}

fn len(m: usize, n: usize, ld: usize, pos: i32) -> Res<usize> {
    mat_len(m, n, ld).ok_or(pos)
}

fn empty(m: usize) -> MatRef<'static, f64> {
    MatRef::from_column_major_slice(&[], m, 0)
}

/// Reads an `m × n` input into owned memory.
unsafe fn load(p: *const f64, m: usize, n: usize, ld: usize, pos: i32) -> Res<Mat<f64>> {
    // SAFETY: caller's contract for an m×n input array with leading dimension ld;
    // the view is dropped before this function returns.
    let v = unsafe { raw::mat_ref(p, m, n, ld) }.map_err(|_| pos)?;
    Ok(v.to_owned())
}

/// Writes `src` into an output array with leading dimension `ld` through a view that
/// lives only for this call.
unsafe fn store(p: *mut f64, ld: usize, src: MatRef<'_, f64>, pos: i32) -> Res<()> {
    // SAFETY: caller's contract for an output array of at least src's shape.
    let mut v = unsafe { raw::mat_mut(p, src.nrows(), src.ncols(), ld) }.map_err(|_| pos)?;
    v.copy_from(src);
    Ok(())
}

unsafe fn store_slice<T: Copy>(p: *mut T, src: &[T], pos: i32) -> Res<()> {
    // SAFETY: caller's contract for an output array of at least src.len() elements.
    let v = unsafe { raw::slice_mut(p, src.len()) }.map_err(|_| pos)?;
    v.copy_from_slice(src);
    Ok(())
}

routine! {
    /// BLAS `DGEMM`: `C := alpha·op(A)·op(B) + beta·C`.
    ///
    /// # Safety
    /// The BLAS calling contract: every pointer valid for the array or scalar it denotes
    /// (`A`: `lda × ka`, `B`: `ldb × kb`, `C`: `ldc × n`), initialised, and the output not
    /// accessed by anyone else during the call.
    blas dgemm_ => dgemm("DGEMM", 0)(
        transa: *const c_char,
        transb: *const c_char,
        m: *const c_int,
        n: *const c_int,
        k: *const c_int,
        alpha: *const f64,
        a: *const f64,
        lda: *const c_int,
        b: *const f64,
        ldb: *const c_int,
        beta: *const f64,
        c: *mut f64,
        ldc: *const c_int,
    ) {
        // SAFETY (all reads in this function): scalar arguments per the BLAS contract.
        let ta = trans(unsafe { flg(transa, 1) }?).ok_or(1)?;
        let tb = trans(unsafe { flg(transb, 2) }?).ok_or(2)?;
        let m = nonneg(unsafe { int(m, 3) }?, 3)?;
        let n = nonneg(unsafe { int(n, 4) }?, 4)?;
        let k = nonneg(unsafe { int(k, 5) }?, 5)?;
        let alpha = unsafe { dbl(alpha, 6) }?;
        let (ra, ca) = if ta { (k, m) } else { (m, k) };
        let (rb, cb) = if tb { (n, k) } else { (k, n) };
        let lda = lead(unsafe { int(lda, 8) }?, ra, 8)?;
        let ldb = lead(unsafe { int(ldb, 10) }?, rb, 10)?;
        let beta = unsafe { dbl(beta, 11) }?;
        let ldc = lead(unsafe { int(ldc, 13) }?, m, 13)?;
        if m == 0 || n == 0 || ((alpha == 0.0 || k == 0) && beta == 1.0) {
            return Ok(());
        }
        let reads_ab = alpha != 0.0 && k > 0;
        let rc = [Region::of(c, len(m, n, ldc, 12)?)];
        if reads_ab {
            let inputs = [Region::of(a, len(ra, ca, lda, 7)?), Region::of(b, len(rb, cb, ldb, 9)?)];
            if any_overlap(&rc, &inputs) {
                return Err(12);
            }
        }
        // SAFETY: shapes and leading dimensions checked above; C overlaps neither A nor B.
        let av = if reads_ab { unsafe { raw::mat_ref(a, ra, ca, lda) }.map_err(|_| 7)? } else { empty(m) };
        let bv = if reads_ab { unsafe { raw::mat_ref(b, rb, cb, ldb) }.map_err(|_| 9)? } else { empty(0) };
        let cv = unsafe { raw::mat_mut(c, m, n, ldc) }.map_err(|_| 12)?;
        let (opa, opb) = if reads_ab {
            (if ta { av.transpose() } else { av }, if tb { bv.transpose() } else { bv })
        } else {
            (empty(m), MatRef::from_column_major_slice(&[], 0, n))
        };
        kernels::gemm(alpha, opa, opb, beta, cv);
        Ok(())
    }
}

routine! {
    /// BLAS `DSYRK`: one triangle of `C := alpha·op(A)·op(A)ᵀ + beta·C`.
    ///
    /// # Safety
    /// As for [`dgemm_`].
    blas dsyrk_ => dsyrk("DSYRK", 1)(
        uplo_: *const c_char,
        trans_: *const c_char,
        n: *const c_int,
        k: *const c_int,
        alpha: *const f64,
        a: *const f64,
        lda: *const c_int,
        beta: *const f64,
        c: *mut f64,
        ldc: *const c_int,
    ) {
        // SAFETY (all reads in this function): scalar arguments per the BLAS contract.
        let upper = uplo(unsafe { flg(uplo_, 1) }?).ok_or(1)?;
        let t = trans(unsafe { flg(trans_, 2) }?).ok_or(2)?;
        let n = nonneg(unsafe { int(n, 3) }?, 3)?;
        let k = nonneg(unsafe { int(k, 4) }?, 4)?;
        let alpha = unsafe { dbl(alpha, 5) }?;
        let (ra, ca) = if t { (k, n) } else { (n, k) };
        let lda = lead(unsafe { int(lda, 7) }?, ra, 7)?;
        let beta = unsafe { dbl(beta, 8) }?;
        let ldc = lead(unsafe { int(ldc, 10) }?, n, 10)?;
        if n == 0 || ((alpha == 0.0 || k == 0) && beta == 1.0) {
            return Ok(());
        }
        let reads_a = alpha != 0.0 && k > 0;
        let rc = [Region::of(c, len(n, n, ldc, 9)?)];
        if reads_a && any_overlap(&rc, &[Region::of(a, len(ra, ca, lda, 6)?)]) {
            return Err(9);
        }
        // SAFETY: shapes checked above; C does not overlap A.
        let av = if reads_a { unsafe { raw::mat_ref(a, ra, ca, lda) }.map_err(|_| 6)? } else { empty(n) };
        let cv = unsafe { raw::mat_mut(c, n, n, ldc) }.map_err(|_| 9)?;
        let opa = if t && reads_a { av.transpose() } else { av };
        kernels::syrk(upper, alpha, opa, beta, cv);
        Ok(())
    }
}

routine! {
    /// BLAS `DSYR2K`: one triangle of `C := alpha·(op(A)·op(B)ᵀ + op(B)·op(A)ᵀ) + beta·C`.
    ///
    /// # Safety
    /// As for [`dgemm_`].
    blas dsyr2k_ => dsyr2k("DSYR2K", 2)(
        uplo_: *const c_char,
        trans_: *const c_char,
        n: *const c_int,
        k: *const c_int,
        alpha: *const f64,
        a: *const f64,
        lda: *const c_int,
        b: *const f64,
        ldb: *const c_int,
        beta: *const f64,
        c: *mut f64,
        ldc: *const c_int,
    ) {
        // SAFETY (all reads in this function): scalar arguments per the BLAS contract.
        let upper = uplo(unsafe { flg(uplo_, 1) }?).ok_or(1)?;
        let t = trans(unsafe { flg(trans_, 2) }?).ok_or(2)?;
        let n = nonneg(unsafe { int(n, 3) }?, 3)?;
        let k = nonneg(unsafe { int(k, 4) }?, 4)?;
        let alpha = unsafe { dbl(alpha, 5) }?;
        let (ra, ca) = if t { (k, n) } else { (n, k) };
        let lda = lead(unsafe { int(lda, 7) }?, ra, 7)?;
        let ldb = lead(unsafe { int(ldb, 9) }?, ra, 9)?;
        let beta = unsafe { dbl(beta, 10) }?;
        let ldc = lead(unsafe { int(ldc, 12) }?, n, 12)?;
        if n == 0 || ((alpha == 0.0 || k == 0) && beta == 1.0) {
            return Ok(());
        }
        let reads_ab = alpha != 0.0 && k > 0;
        let rc = [Region::of(c, len(n, n, ldc, 11)?)];
        if reads_ab {
            let inputs = [Region::of(a, len(ra, ca, lda, 6)?), Region::of(b, len(ra, ca, ldb, 8)?)];
            if any_overlap(&rc, &inputs) {
                return Err(11);
            }
        }
        // SAFETY: shapes checked above; C overlaps neither A nor B.
        let av = if reads_ab { unsafe { raw::mat_ref(a, ra, ca, lda) }.map_err(|_| 6)? } else { empty(n) };
        let bv = if reads_ab { unsafe { raw::mat_ref(b, ra, ca, ldb) }.map_err(|_| 8)? } else { empty(n) };
        let cv = unsafe { raw::mat_mut(c, n, n, ldc) }.map_err(|_| 11)?;
        let (opa, opb) = if t && reads_ab { (av.transpose(), bv.transpose()) } else { (av, bv) };
        kernels::syr2k(upper, alpha, opa, opb, beta, cv);
        Ok(())
    }
}

routine! {
    /// LAPACK `DPOTRF`: Cholesky factorisation of one triangle, in place.
    ///
    /// # Safety
    /// The LAPACK calling contract (as for [`dgemm_`]).
    lapack dpotrf_ => dpotrf("DPOTRF", 3)(
        uplo_: *const c_char,
        n: *const c_int,
        a: *mut f64,
        lda: *const c_int;
        info,
    ) {
        // SAFETY (all reads in this function): scalar arguments per the LAPACK contract.
        let upper = uplo(unsafe { flg(uplo_, 1) }?).ok_or(1)?;
        let n = nonneg(unsafe { int(n, 2) }?, 2)?;
        let lda = lead(unsafe { int(lda, 4) }?, n, 4)?;
        if n == 0 {
            return Ok(0);
        }
        // SAFETY: A is n×n with leading dimension lda (checked); it is the only view.
        let av = unsafe { raw::mat_mut(a, n, n, lda) }.map_err(|_| 3)?;
        Ok(kernels::potrf(upper, av))
    }
}

routine! {
    /// LAPACK `DPOTRS`: solves `A X = B` with the factor from [`dpotrf_`].
    ///
    /// # Safety
    /// The LAPACK calling contract.
    lapack dpotrs_ => dpotrs("DPOTRS", 4)(
        uplo_: *const c_char,
        n: *const c_int,
        nrhs: *const c_int,
        a: *const f64,
        lda: *const c_int,
        b: *mut f64,
        ldb: *const c_int;
        info,
    ) {
        // SAFETY (all reads in this function): scalar arguments per the LAPACK contract.
        let upper = uplo(unsafe { flg(uplo_, 1) }?).ok_or(1)?;
        let n = nonneg(unsafe { int(n, 2) }?, 2)?;
        let nrhs = nonneg(unsafe { int(nrhs, 3) }?, 3)?;
        let lda = lead(unsafe { int(lda, 5) }?, n, 5)?;
        let ldb = lead(unsafe { int(ldb, 7) }?, n, 7)?;
        if n == 0 || nrhs == 0 {
            return Ok(0);
        }
        let rb = [Region::of(b, len(n, nrhs, ldb, 6)?)];
        if any_overlap(&rb, &[Region::of(a, len(n, n, lda, 4)?)]) {
            return Err(6);
        }
        // SAFETY: shapes checked above; B does not overlap A.
        let av = unsafe { raw::mat_ref(a, n, n, lda) }.map_err(|_| 4)?;
        let bv = unsafe { raw::mat_mut(b, n, nrhs, ldb) }.map_err(|_| 6)?;
        kernels::potrs(upper, av, bv);
        Ok(0)
    }
}

/// Workspace sizes dsyevr accepts and reports (LAPACK: `LWORK >= max(1, 26N)`,
/// `LIWORK >= max(1, 10N)`; LAPACK >= 3.12 accepts 1 for `N <= 1`, so do we).
pub(crate) fn syevr_workspace(n: usize) -> (usize, usize) {
    (26 * n.max(1), 10 * n.max(1))
}

routine! {
    /// LAPACK `DSYEVR`: selected eigenvalues (and eigenvectors) of a symmetric matrix.
    ///
    /// # Safety
    /// The LAPACK calling contract. With `jobz = 'N'`, `z` is not accessed (it may be a
    /// one-element dummy, as Clarabel passes); `vl`/`vu` are read only for `range = 'V'`,
    /// `il`/`iu` only for `range = 'I'`, `abstol` never.
    lapack dsyevr_ => dsyevr("DSYEVR", 5)(
        jobz: *const c_char,
        range: *const c_char,
        uplo_: *const c_char,
        n: *const c_int,
        a: *mut f64,
        lda: *const c_int,
        vl: *const f64,
        vu: *const f64,
        il: *const c_int,
        iu: *const c_int,
        _abstol: *const f64,
        m: *mut c_int,
        w: *mut f64,
        z: *mut f64,
        ldz: *const c_int,
        isuppz: *mut c_int,
        work: *mut f64,
        lwork: *const c_int,
        iwork: *mut c_int,
        liwork: *const c_int;
        info,
    ) {
        // SAFETY (all scalar reads in this function): per the LAPACK contract.
        let wantz = match unsafe { flg(jobz, 1) }? {
            b'V' => true,
            b'N' => false,
            _ => return Err(1),
        };
        let range = match unsafe { flg(range, 2) }? {
            c @ (b'A' | b'V' | b'I') => c,
            _ => return Err(2),
        };
        let upper = uplo(unsafe { flg(uplo_, 3) }?).ok_or(3)?;
        let n = nonneg(unsafe { int(n, 4) }?, 4)?;
        let lda = lead(unsafe { int(lda, 6) }?, n, 6)?;
        let mut interval = (f64::NEG_INFINITY, f64::INFINITY);
        let mut index = (1usize, n);
        if range == b'V' {
            let l = unsafe { dbl(vl, 7) }?;
            let u = unsafe { dbl(vu, 8) }?;
            // Negated so that a NaN bound is rejected too.
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            if n > 0 && !(u > l) {
                return Err(8);
            }
            interval = (l, u);
        }
        if range == b'I' {
            let l = unsafe { int(il, 9) }?;
            if l < 1 || l as usize > n.max(1) {
                return Err(9);
            }
            let u = unsafe { int(iu, 10) }?;
            if u < (n as i32).min(l) || u as usize > n {
                return Err(10);
            }
            index = (l as usize, u as usize);
        }
        let ldz = unsafe { int(ldz, 15) }?;
        if ldz < 1 || (wantz && (ldz as usize) < n) {
            return Err(15);
        }
        let ldz = ldz as usize;
        let lwork = unsafe { int(lwork, 18) }?;
        let liwork = unsafe { int(liwork, 20) }?;
        let lquery = lwork == -1 || liwork == -1;
        let (lwopt, liwopt) = syevr_workspace(n);
        let (lwmin, liwmin) = if n <= 1 { (1, 1) } else { (lwopt, liwopt) };
        if !lquery && (lwork < 0 || (lwork as usize) < lwmin) {
            return Err(18);
        }
        if !lquery && (liwork < 0 || (liwork as usize) < liwmin) {
            return Err(20);
        }
        // SAFETY: WORK and IWORK have at least one element (LAPACK: dimension max(1, LWORK)).
        let report =
            |pw: *mut f64, pi: *mut c_int| unsafe { raw::write(pw, lwopt as f64) && raw::write(pi, liwopt as c_int) };
        if lquery {
            return if report(work, iwork) { Ok(0) } else { Err(17) };
        }
        if n == 0 {
            // SAFETY: M is a scalar output.
            if !unsafe { raw::write(m, 0) } {
                return Err(12);
            }
            report(work, iwork);
            return Ok(0);
        }
        if !wantz && n <= small::EIG_MAX {
            // Clarabel's call (eigenvalues only, several per cone and iteration): no heap
            // allocation for n <= 8. Falls through to faer if the QL iteration fails.
            let mut full = small::Buf::zeros(n * n);
            {
                // SAFETY: A is n×n with leading dimension lda (checked); the view is
                // dropped at the end of this block, before any output is written.
                let av = unsafe { raw::mat_ref(a, n, n, lda) }.map_err(|_| 5)?;
                for j in 0..n {
                    for i in 0..n {
                        let (r, c) = if (i <= j) == upper { (i, j) } else { (j, i) };
                        full[i + j * n] = av[(r, c)];
                    }
                }
            }
            let mut d = [0.0; small::EIG_MAX];
            let finite = full.iter().all(|x| x.is_finite());
            let scale = small::pow2_scale(&full);
            full.iter_mut().for_each(|x| *x /= scale);
            if !finite || small::sym_eigenvalues(n, &mut full, &mut d[..n]) {
                if !finite {
                    d[..n].fill(f64::NAN);
                }
                let order = small::order_by(n, |i| d[i]);
                let mut wsel = [0.0; small::EIG_MAX];
                let mut mcount = 0;
                for (k, &i) in order[..n].iter().enumerate() {
                    let x = d[i] * scale;
                    let keep = match range {
                        b'A' => true,
                        b'V' => x > interval.0 && x <= interval.1,
                        _ => k + 1 >= index.0 && k < index.1,
                    };
                    if keep {
                        wsel[mcount] = x;
                        mcount += 1;
                    }
                }
                // SAFETY: M is a scalar output; W has n >= mcount elements.
                unsafe {
                    if !raw::write(m, mcount as c_int) {
                        return Err(12);
                    }
                    store_slice(w, &wsel[..mcount], 13)?;
                }
                report(work, iwork);
                return Ok(0);
            }
        }
        // SAFETY: A is n×n with leading dimension lda (checked); read into owned memory.
        let amat = unsafe { load(a, n, n, lda, 5) }?;
        let Ok((vals, vecs)) = kernels::sym_eig(upper, amat.as_ref(), wantz) else {
            return Ok(1);
        };
        let chosen: Vec<usize> = match range {
            b'A' => (0..n).collect(),
            b'V' => (0..n).filter(|&i| vals[i] > interval.0 && vals[i] <= interval.1).collect(),
            _ => (index.0 - 1..index.1).collect(),
        };
        let mcount = chosen.len();
        let wsel: Vec<f64> = chosen.iter().map(|&i| vals[i]).collect();
        // SAFETY: M is a scalar output; W has n >= mcount elements; Z (if wanted) is n×mcount
        // with ldz >= n (checked); ISUPPZ has 2·max(1, M) elements. Each output is written
        // through its own view, dropped before the next is created.
        unsafe {
            if !raw::write(m, mcount as c_int) {
                return Err(12);
            }
            store_slice(w, &wsel, 13)?;
        }
        if let Some(v) = vecs {
            if mcount > 0 {
                let zsel = Mat::from_fn(n, mcount, |i, j| v[(i, chosen[j])]);
                let mut supp = Vec::with_capacity(2 * mcount);
                for j in 0..mcount {
                    let nz: Vec<usize> = (0..n).filter(|&i| zsel[(i, j)] != 0.0).collect();
                    let (first, last) = match (nz.first(), nz.last()) {
                        (Some(&f), Some(&l)) => (f + 1, l + 1),
                        _ => (1, n),
                    };
                    supp.push(first as c_int);
                    supp.push(last as c_int);
                }
                // SAFETY: see above.
                unsafe {
                    store(z, ldz, zsel.as_ref(), 14)?;
                    store_slice(isuppz, &supp, 16)?;
                }
            }
        }
        report(work, iwork);
        Ok(0)
    }
}

/// dgesdd's documented minimum workspace.
pub(crate) fn gesdd_min_work(jobz: u8, m: usize, n: usize) -> usize {
    let (mn, mx) = (m.min(n), m.max(n));
    if mn == 0 {
        return 1;
    }
    match jobz {
        b'N' => 3 * mn + mx.max(7 * mn),
        b'O' => 3 * mn + mx.max(5 * mn * mn + 4 * mn),
        b'S' => 4 * mn * mn + 7 * mn,
        _ => 4 * mn * mn + 6 * mn + mx,
    }
}

/// dgesvd's documented minimum workspace.
pub(crate) fn gesvd_min_work(m: usize, n: usize) -> usize {
    let (mn, mx) = (m.min(n), m.max(n));
    if mn == 0 {
        return 1;
    }
    (3 * mn + mx).max(5 * mn)
}

/// Writes the SVD outputs: `s`, and `U`/`Vᵀ` to `u`/`vt` or over `a` as the jobs say.
#[allow(clippy::too_many_arguments)]
unsafe fn store_svd(
    out: &kernels::SvdOut,
    u_to: Option<(*mut f64, usize, i32)>,
    vt_to: Option<(*mut f64, usize, i32)>,
    s: *mut f64,
    s_pos: i32,
) -> Res<()> {
    // SAFETY: shapes and leading dimensions of every destination were checked by the
    // caller; each output is written through its own short-lived view.
    unsafe {
        store_slice(s, &out.s, s_pos)?;
        if let (Some((p, ld, pos)), Some(u)) = (u_to, out.u.as_ref()) {
            store(p, ld, u.as_ref(), pos)?;
        }
        if let (Some((p, ld, pos)), Some(v)) = (vt_to, out.v.as_ref()) {
            store(p, ld, v.transpose(), pos)?;
        }
    }
    Ok(())
}

routine! {
    /// LAPACK `DGESDD`: singular value decomposition (divide-and-conquer driver).
    ///
    /// # Safety
    /// The LAPACK calling contract.
    lapack dgesdd_ => dgesdd("DGESDD", 6)(
        jobz: *const c_char,
        m: *const c_int,
        n: *const c_int,
        a: *mut f64,
        lda: *const c_int,
        s: *mut f64,
        u: *mut f64,
        ldu: *const c_int,
        vt: *mut f64,
        ldvt: *const c_int,
        work: *mut f64,
        lwork: *const c_int,
        _iwork: *mut c_int;
        info,
    ) {
        // SAFETY (all scalar reads in this function): per the LAPACK contract.
        let job = match unsafe { flg(jobz, 1) }? {
            c @ (b'N' | b'S' | b'A' | b'O') => c,
            _ => return Err(1),
        };
        let m = nonneg(unsafe { int(m, 2) }?, 2)?;
        let n = nonneg(unsafe { int(n, 3) }?, 3)?;
        let mn = m.min(n);
        let lda = lead(unsafe { int(lda, 5) }?, m, 5)?;
        let ldu = unsafe { int(ldu, 8) }?;
        let needs_u = job == b'S' || job == b'A' || (job == b'O' && m < n);
        if ldu < 1 || (needs_u && (ldu as usize) < m) {
            return Err(8);
        }
        let ldvt = unsafe { int(ldvt, 10) }?;
        let vt_rows = match job {
            b'A' => n,
            b'S' => mn,
            b'O' if m >= n => n,
            _ => 0,
        };
        if ldvt < 1 || (ldvt as usize) < vt_rows {
            return Err(10);
        }
        let (ldu, ldvt) = (ldu as usize, ldvt as usize);
        let lwork = unsafe { int(lwork, 12) }?;
        let minwrk = gesdd_min_work(job, m, n);
        let lquery = lwork == -1;
        if !lquery && (lwork < 0 || (lwork as usize) < minwrk) {
            return Err(12);
        }
        // SAFETY: WORK has at least one element.
        let report = || unsafe { raw::write(work, minwrk as f64) };
        if lquery {
            return if report() { Ok(0) } else { Err(11) };
        }
        if mn == 0 {
            report();
            return Ok(0);
        }
        // SAFETY: A is m×n with leading dimension lda (checked); read into owned memory.
        let amat = unsafe { load(a, m, n, lda, 4) }?;
        let (ju, jv) = match job {
            b'N' => (SvdVectors::None, SvdVectors::None),
            b'A' => (SvdVectors::Full, SvdVectors::Full),
            _ => (SvdVectors::Thin, SvdVectors::Thin),
        };
        let out = match kernels::svd(amat.as_ref(), ju, jv) {
            Ok(o) => o,
            Err(SvdFail::NonFinite) => return Ok(-4),
            Err(SvdFail::NoConvergence) => return Ok(1),
        };
        let (u_to, vt_to) = match job {
            b'N' => (None, None),
            b'O' if m >= n => (Some((a, lda, 4)), Some((vt, ldvt, 9))),
            b'O' => (Some((u, ldu, 7)), Some((a, lda, 4))),
            _ => (Some((u, ldu, 7)), Some((vt, ldvt, 9))),
        };
        // SAFETY: destinations checked above (U: ldu >= m; VT: ldvt >= its row count; A: lda >= m).
        unsafe { store_svd(&out, u_to, vt_to, s, 6) }?;
        report();
        Ok(0)
    }
}

routine! {
    /// LAPACK `DGESVD`: singular value decomposition (QR driver).
    ///
    /// # Safety
    /// The LAPACK calling contract.
    lapack dgesvd_ => dgesvd("DGESVD", 7)(
        jobu: *const c_char,
        jobvt: *const c_char,
        m: *const c_int,
        n: *const c_int,
        a: *mut f64,
        lda: *const c_int,
        s: *mut f64,
        u: *mut f64,
        ldu: *const c_int,
        vt: *mut f64,
        ldvt: *const c_int,
        work: *mut f64,
        lwork: *const c_int;
        info,
    ) {
        // SAFETY (all scalar reads in this function): per the LAPACK contract.
        let ju = match unsafe { flg(jobu, 1) }? {
            c @ (b'N' | b'S' | b'A' | b'O') => c,
            _ => return Err(1),
        };
        let jv = match unsafe { flg(jobvt, 2) }? {
            c @ (b'N' | b'S' | b'A' | b'O') if !(c == b'O' && ju == b'O') => c,
            _ => return Err(2),
        };
        let m = nonneg(unsafe { int(m, 3) }?, 3)?;
        let n = nonneg(unsafe { int(n, 4) }?, 4)?;
        let mn = m.min(n);
        let lda = lead(unsafe { int(lda, 6) }?, m, 6)?;
        let ldu = unsafe { int(ldu, 9) }?;
        if ldu < 1 || ((ju == b'A' || ju == b'S') && (ldu as usize) < m) {
            return Err(9);
        }
        let ldvt = unsafe { int(ldvt, 11) }?;
        let vt_rows = match jv {
            b'A' => n,
            b'S' => mn,
            _ => 0,
        };
        if ldvt < 1 || (ldvt as usize) < vt_rows {
            return Err(11);
        }
        let (ldu, ldvt) = (ldu as usize, ldvt as usize);
        let lwork = unsafe { int(lwork, 13) }?;
        let minwrk = gesvd_min_work(m, n);
        let lquery = lwork == -1;
        if !lquery && (lwork < 0 || (lwork as usize) < minwrk) {
            return Err(13);
        }
        // SAFETY: WORK has at least one element.
        let report = || unsafe { raw::write(work, minwrk as f64) };
        if lquery {
            return if report() { Ok(0) } else { Err(12) };
        }
        if mn == 0 {
            report();
            return Ok(0);
        }
        // SAFETY: A is m×n with leading dimension lda (checked); read into owned memory.
        let amat = unsafe { load(a, m, n, lda, 5) }?;
        let kind = |j: u8| match j {
            b'N' => SvdVectors::None,
            b'A' => SvdVectors::Full,
            _ => SvdVectors::Thin,
        };
        let out = match kernels::svd(amat.as_ref(), kind(ju), kind(jv)) {
            Ok(o) => o,
            Err(_) => return Ok(mn.max(1) as i32),
        };
        let u_to = match ju {
            b'N' => None,
            b'O' => Some((a, lda, 5)),
            _ => Some((u, ldu, 8)),
        };
        let vt_to = match jv {
            b'N' => None,
            b'O' => Some((a, lda, 5)),
            _ => Some((vt, ldvt, 10)),
        };
        // SAFETY: destinations checked above.
        unsafe { store_svd(&out, u_to, vt_to, s, 7) }?;
        report();
        Ok(0)
    }
}
