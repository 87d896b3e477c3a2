//! The machinery the claim checkers share: simulated trials and what they measure (decay,
//! Theorem 2′'s envelope), the delay adversary, the fuzz engine, constant-delay roots, replays
//! of scenario files, the shipped Section 6 scenarios, the linearised loop's δ brackets and rate
//! curve, and the per-run cache of evidence several checkers read. Nothing here imports a claim.

pub mod adversary;
pub mod decay;
pub mod envelope;
pub mod fuzz;
pub mod linear;
pub mod linearised_search;
pub mod obstruction;
pub mod placement;
pub mod replay;
pub mod roots;
pub mod scenarios;
pub mod shared;
pub mod trials;
