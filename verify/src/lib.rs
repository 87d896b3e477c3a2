//! Independent checkers of the paper's claims. Each returns a [`ClaimReport`] with a typed
//! [`Verdict`] and the evidence behind it; each takes a route independent of the code that
//! produced the claim.

#![warn(missing_docs)]

pub mod adversary;
pub mod conventions;
pub mod corollary1;
pub mod decay;
pub mod design;
pub mod findings;
pub mod fuzz;
pub mod lemma1;
pub mod lemma2;
pub mod paper;
pub mod roots;
pub mod scenarios;
pub mod section6;
pub mod theorem2;
pub mod theorem2_corrected;
pub mod verdict;

pub use findings::Findings;
pub use verdict::{ClaimReport, Counterexample, Figure, FigureKind, Profile, Table, Verdict};
