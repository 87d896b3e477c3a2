//! The trusted base: outward-rounded real and complex ball arithmetic, elementary functions that
//! do not trust the platform library (docs/elementary.md), the shifted-Cholesky proof of
//! negative definiteness, and the root enclosures of Theorem 2's scalar equation. Two root
//! enclosers exist on purpose: `roots` (Theorem 2's scalar equation, for the refutation) and
//! `crate::linear::scalar` (the shape function (L1) in complex balls), cross-tested in the report.

pub mod ball;
pub mod cball;
pub mod check;
pub mod elementary;
pub mod roots;
