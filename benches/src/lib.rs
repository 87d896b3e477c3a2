//! Criterion benches of the workspace (`benches/*.rs`), in a crate of their own that is not a
//! default member: `cargo test` and the default `cargo clippy` never build criterion, and
//! `cargo bench -p pfc-benches --bench <name>` runs one of them (`simulate`, `lmi`, `linear`,
//! `sdp`). The library is empty.
