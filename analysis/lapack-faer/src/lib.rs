//! Pure-Rust providers of the Fortran BLAS/LAPACK symbols used by Clarabel's PSD cones (in progress).
