//! The thin unsafe layer: raw Fortran-style pointers in, checked faer views out.
//!
//! Every pointer handed to an exported routine goes through one of the functions
//! below before it is dereferenced. They check what can be checked (null,
//! alignment, sizes that overflow, overlap between a written region and any other
//! region) and rely on the BLAS/LAPACK calling contract for the rest: a non-null
//! pointer passed for an `m × n` array with leading dimension `ld` points to at
//! least `ld·(n−1) + m` valid, initialised `f64`s that nobody else accesses for the
//! duration of the call (Fortran's no-aliasing rule for output arguments).
//!
//! Nothing outside this module creates references from raw pointers.

use core::ffi::c_char;
use faer::{MatMut, MatRef};

/// Why a pointer could not be turned into a view.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum ViewError {
    Null,
    Misaligned,
    Overflow,
    /// Leading dimension smaller than the number of rows (columns would overlap).
    BadLeadingDim,
}

/// Number of elements an `m × n` column-major array with leading dimension `ld`
/// occupies (0 if it is empty). `None` on overflow.
pub(crate) fn mat_len(m: usize, n: usize, ld: usize) -> Option<usize> {
    if m == 0 || n == 0 {
        return Some(0);
    }
    ld.checked_mul(n - 1)?.checked_add(m)
}

/// A memory region `[start, start + bytes)` used to reject overlapping arguments
/// before any reference to them exists.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Region {
    start: usize,
    bytes: usize,
}

impl Region {
    pub(crate) fn of<T>(ptr: *const T, len: usize) -> Region {
        Region { start: ptr as usize, bytes: len.saturating_mul(core::mem::size_of::<T>()) }
    }

    pub(crate) fn overlaps(&self, other: &Region) -> bool {
        if self.bytes == 0 || other.bytes == 0 {
            return false;
        }
        let a_end = self.start.saturating_add(self.bytes);
        let b_end = other.start.saturating_add(other.bytes);
        self.start < b_end && other.start < a_end
    }
}

/// True if any written region overlaps any other region (written or read).
pub(crate) fn any_overlap(written: &[Region], read: &[Region]) -> bool {
    for (i, w) in written.iter().enumerate() {
        if written[i + 1..].iter().any(|o| w.overlaps(o)) || read.iter().any(|r| w.overlaps(r)) {
            return true;
        }
    }
    false
}

fn check_ptr<T>(ptr: *const T, len: usize) -> Result<(), ViewError> {
    if len == 0 {
        return Ok(());
    }
    if ptr.is_null() {
        return Err(ViewError::Null);
    }
    if !ptr.is_aligned() {
        return Err(ViewError::Misaligned);
    }
    if len.checked_mul(core::mem::size_of::<T>()).is_none_or(|b| b > isize::MAX as usize) {
        return Err(ViewError::Overflow);
    }
    Ok(())
}

/// Reads a scalar argument passed by pointer (Fortran passes everything by
/// reference). `None` if the pointer is null or misaligned.
///
/// # Safety
/// A non-null, aligned `ptr` must point to an initialised `T`.
pub(crate) unsafe fn read<T: Copy>(ptr: *const T) -> Option<T> {
    if ptr.is_null() || !ptr.is_aligned() {
        return None;
    }
    // SAFETY: non-null and aligned checked above; the caller guarantees it points to an
    // initialised T. A by-value read creates no lasting reference, so it cannot conflict
    // with a mutable view created later, even if the caller aliased the argument.
    Some(unsafe { core::ptr::read(ptr) })
}

/// Reads a character flag and upper-cases it (LAPACK's `LSAME` is case-insensitive).
///
/// # Safety
/// As for [`read`].
pub(crate) unsafe fn flag(ptr: *const c_char) -> Option<u8> {
    // SAFETY: forwarded contract of `read`.
    unsafe { read(ptr) }.map(|c| (c as u8).to_ascii_uppercase())
}

/// A shared slice of `len` elements. For `len == 0` the pointer is not touched
/// (LAPACK allows dummy pointers for empty arrays).
///
/// # Safety
/// If `len > 0`, `ptr` must point to `len` initialised `T`s, not written by anyone for `'a`.
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, len: usize) -> Result<&'a [T], ViewError> {
    check_ptr(ptr, len)?;
    if len == 0 {
        return Ok(&[]);
    }
    // SAFETY: non-null, aligned, size fits in isize (checked); validity and absence of
    // concurrent writers are the caller's contract.
    Ok(unsafe { core::slice::from_raw_parts(ptr, len) })
}

/// A mutable slice of `len` elements (see [`slice`]).
///
/// # Safety
/// If `len > 0`, `ptr` must point to `len` initialised `T`s, accessed by nobody else for `'a`.
pub(crate) unsafe fn slice_mut<'a, T>(ptr: *mut T, len: usize) -> Result<&'a mut [T], ViewError> {
    check_ptr(ptr, len)?;
    if len == 0 {
        return Ok(&mut []);
    }
    // SAFETY: non-null, aligned, size fits in isize (checked); validity and exclusivity are
    // the caller's contract (callers check overlap with `any_overlap` first).
    Ok(unsafe { core::slice::from_raw_parts_mut(ptr, len) })
}

/// A read-only faer view of an `m × n` column-major array with leading dimension `ld`.
/// Rejects `ld < max(1, m)`, which would make columns overlap.
///
/// # Safety
/// As for [`slice`] with `len = mat_len(m, n, ld)`.
pub(crate) unsafe fn mat_ref<'a>(ptr: *const f64, m: usize, n: usize, ld: usize) -> Result<MatRef<'a, f64>, ViewError> {
    if ld < m.max(1) {
        return Err(ViewError::BadLeadingDim);
    }
    let len = mat_len(m, n, ld).ok_or(ViewError::Overflow)?;
    // SAFETY: forwarded contract.
    let s = unsafe { slice(ptr, len) }?;
    if len == 0 {
        return Ok(MatRef::from_column_major_slice_with_stride(&[], m, n, m.max(1)));
    }
    Ok(MatRef::from_column_major_slice_with_stride(s, m, n, ld))
}

/// A mutable faer view of an `m × n` column-major array with leading dimension `ld`.
///
/// # Safety
/// As for [`slice_mut`] with `len = mat_len(m, n, ld)`.
pub(crate) unsafe fn mat_mut<'a>(ptr: *mut f64, m: usize, n: usize, ld: usize) -> Result<MatMut<'a, f64>, ViewError> {
    if ld < m.max(1) {
        return Err(ViewError::BadLeadingDim);
    }
    let len = mat_len(m, n, ld).ok_or(ViewError::Overflow)?;
    // SAFETY: forwarded contract.
    let s = unsafe { slice_mut(ptr, len) }?;
    if len == 0 {
        return Ok(MatMut::from_column_major_slice_with_stride_mut(&mut [], m, n, m.max(1)));
    }
    Ok(MatMut::from_column_major_slice_with_stride_mut(s, m, n, ld))
}

/// Writes a scalar output argument. Returns false (and writes nothing) if the pointer
/// is null or misaligned.
///
/// # Safety
/// A non-null, aligned `ptr` must be valid for a write of `T`.
pub(crate) unsafe fn write<T>(ptr: *mut T, value: T) -> bool {
    if ptr.is_null() || !ptr.is_aligned() {
        return false;
    }
    // SAFETY: non-null and aligned checked above; validity for writes is the caller's
    // contract. A by-value write creates no lasting reference.
    unsafe { core::ptr::write(ptr, value) };
    true
}
