//! Only does something with the `system-lapack` feature: link the system BLAS/LAPACK
//! in place of the exported pure-Rust symbols. Nothing is downloaded or compiled.

fn main() {
    println!("cargo:rerun-if-env-changed=LAPACK_FAER_SYSTEM_LIBS");
    if std::env::var_os("CARGO_FEATURE_SYSTEM_LAPACK").is_some() {
        let libs = std::env::var("LAPACK_FAER_SYSTEM_LIBS").unwrap_or_else(|_| "lapack,blas".to_string());
        for lib in libs.split(',').map(str::trim).filter(|l| !l.is_empty()) {
            println!("cargo:rustc-link-lib={lib}");
        }
    }
}
