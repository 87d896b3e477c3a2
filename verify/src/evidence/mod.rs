//! The machinery the claim checkers share: simulated trials and what they measure (decay,
//! Theorem 2′'s envelope), the delay adversary, the fuzz engine, constant-delay roots, replays
//! of scenario files, and the shipped Section 6 scenarios. Nothing here imports a claim.

pub mod adversary;
pub mod decay;
pub mod envelope;
pub mod fuzz;
pub mod linearised_search;
pub mod obstruction;
pub mod placement;
pub mod replay;
pub mod roots;
pub mod scenarios;
pub mod trials;
