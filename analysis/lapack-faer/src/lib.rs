//! The f64 BLAS/LAPACK routines Clarabel's PSD cones link against, in pure Rust on
//! top of [faer]: `dgemm_ dsyrk_ dsyr2k_ dpotrf_ dpotrs_ dsyevr_ dgesdd_ dgesvd_`.
//!
//! Clarabel (feature `sdp`) calls these through `blas-sys` 0.7 / `lapack-sys` 0.14
//! declarations: every argument by pointer, `i32` integers, one `c_char` per flag, no
//! hidden string lengths, column-major arrays with leading dimensions. This crate
//! exports them under those unmangled names so that the build needs nothing but cargo.
//! A crate that uses Clarabel must reference this one (`use lapack_faer as _;`) or the
//! linker drops it.
//!
//! Semantics follow reference BLAS/LAPACK:
//! * all `trans` (`N`, `T`, `C`), `uplo` (`U`, `L`), `jobz`/`jobu`/`jobvt` (`N`, `S`,
//!   `A`, `O`) and `range` (`A`, `V`, `I`) flags, case-insensitive;
//! * BLAS `beta = 0`: C is overwritten, never read (NaN in C does not leak);
//!   `alpha = 0`: A and B are not read;
//! * `dpotrf_` writes only the requested triangle (it factors a private copy) and
//!   returns `info = k > 0` if the leading minor of order `k` is not positive definite,
//!   leaving A unchanged in that case;
//! * workspace queries (`lwork = -1` / `liwork = -1`) report at least LAPACK's
//!   documented minimums, and undersized real calls are rejected with the LAPACK
//!   `info` code;
//! * an invalid argument never panics: LAPACK routines return `info = -i`, BLAS
//!   routines return without touching their output; both record the event like
//!   `xerbla` would (see [`take_xerbla`]). Overlap between an output array and another
//!   array is treated as an invalid argument of the output.
//!
//! Deviations, all harmless for Clarabel: `dsyevr_` ignores `abstol` (faer's accuracy)
//! and leaves A intact instead of destroying it; `dgesdd_`/`dgesvd_` do not use
//! `work`/`iwork` beyond reporting sizes in `work[0]`; `dgesdd_` returns `info = -4`
//! for any non-finite entry (LAPACK: NaN only).
//!
//! Implementation: faer for everything except the small sizes that dominate Clarabel's
//! PSD cones, where faer 0.21's drivers cost several microseconds per call: eigenvalues
//! (`dsyevr_` with `jobz = 'N'`, n ≤ 64) by Householder tridiagonalisation + implicit
//! QL, SVDs with n ≤ 6 by one-sided Jacobi (full rank only), and BLAS-3 products with
//! `m·n·k ≤ 1728` by plain loops. Any failure of a small kernel falls back to faer.
//! Inputs to the eigen/SVD drivers are scaled by a power of two first (faer's SVD lost
//! accuracy on entries near 1e-200). See `examples/micro.rs` for per-call costs.
//!
//! With the feature `system-lapack` the symbols are not exported (the functions stay
//! callable from Rust), and the build script links the system libraries named by
//! `LAPACK_FAER_SYSTEM_LIBS` (default `lapack,blas`) instead.
//!
//! All `unsafe` code lives in the private `raw` module (pointers to checked faer views)
//! and in the argument-checking layer that uses it; every block carries a SAFETY note.

#![deny(unsafe_op_in_unsafe_fn)]

use core::ffi::c_int;
use std::cell::Cell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

mod ffi;
mod kernels;
mod raw;
mod small;

pub use ffi::{dgemm_, dgesdd_, dgesvd_, dpotrf_, dpotrs_, dsyevr_, dsyr2k_, dsyrk_};

/// `info` returned by a LAPACK routine if an internal panic was caught (none is known;
/// this only keeps a bug from unwinding across the FFI boundary).
pub const INTERNAL_ERROR_INFO: c_int = -1000;

/// What `xerbla` would have been told: the routine and the number of the first invalid
/// argument (`0` for a caught internal panic).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Xerbla {
    pub routine: &'static str,
    pub arg: i32,
}

thread_local! {
    static LAST_XERBLA: Cell<Option<Xerbla>> = const { Cell::new(None) };
}

fn record(routine: &'static str, arg: i32) {
    LAST_XERBLA.with(|c| c.set(Some(Xerbla { routine, arg })));
}

/// Takes (and clears) the last invalid-argument report on this thread.
pub fn take_xerbla() -> Option<Xerbla> {
    LAST_XERBLA.with(|c| c.take())
}

/// The exported routines, in the order of [`call_stats`].
pub const ROUTINES: [&str; 8] = ["DGEMM", "DSYRK", "DSYR2K", "DPOTRF", "DPOTRS", "DSYEVR", "DGESDD", "DGESVD"];

thread_local! {
    static CALLS: [Cell<u64>; 8] = const { [const { Cell::new(0) }; 8] };
    static NANOS: [Cell<u64>; 8] = const { [const { Cell::new(0) }; 8] };
    static TIMING: Cell<bool> = const { Cell::new(false) };
}

/// `(routine, calls, total seconds)` for each exported routine, counted on the calling
/// thread since it started (or the last [`reset_call_stats`]). Seconds are only
/// accumulated while [`set_timing`] is on (off by default: it costs two clock reads per
/// call). Clarabel runs on the thread that calls `solve`, so this measures the shim's
/// share of a solve.
pub fn call_stats() -> Vec<(&'static str, u64, f64)> {
    ROUTINES
        .iter()
        .enumerate()
        .map(|(i, r)| (*r, CALLS.with(|c| c[i].get()), NANOS.with(|c| c[i].get()) as f64 * 1e-9))
        .collect()
}

/// Resets this thread's [`call_stats`].
pub fn reset_call_stats() {
    CALLS.with(|c| c.iter().for_each(|x| x.set(0)));
    NANOS.with(|c| c.iter().for_each(|x| x.set(0)));
}

/// Turns per-routine timing on or off for this thread.
pub fn set_timing(on: bool) {
    TIMING.with(|t| t.set(on));
}

struct Timed(usize, Option<Instant>);

impl Drop for Timed {
    fn drop(&mut self) {
        let i = self.0;
        CALLS.with(|c| c[i].set(c[i].get() + 1));
        if let Some(t) = self.1 {
            let ns = t.elapsed().as_nanos() as u64;
            NANOS.with(|c| c[i].set(c[i].get() + ns));
        }
    }
}

fn timed(index: usize) -> Timed {
    Timed(index, TIMING.with(|t| t.get()).then(Instant::now))
}

pub(crate) fn blas_guard(routine: &'static str, index: usize, f: impl FnOnce() -> Result<(), i32>) {
    let _t = timed(index);
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => {}
        Ok(Err(arg)) => record(routine, arg),
        Err(_) => record(routine, 0),
    }
}

/// # Safety
/// `info` must be null or valid for a write of `c_int`.
pub(crate) unsafe fn lapack_guard(
    routine: &'static str,
    index: usize,
    info: *mut c_int,
    f: impl FnOnce() -> Result<c_int, i32>,
) {
    let _t = timed(index);
    let v = match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(v)) => v,
        Ok(Err(arg)) => {
            record(routine, arg);
            -arg
        }
        Err(_) => {
            record(routine, 0);
            INTERNAL_ERROR_INFO
        }
    };
    // SAFETY: caller's contract; a null or misaligned info is skipped by `raw::write`.
    unsafe { raw::write(info, v) };
}
