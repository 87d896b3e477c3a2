//! Independent checkers of the paper's claims. Each returns a [`ClaimReport`] with a typed
//! [`Verdict`] and the evidence behind it; each takes a route independent of the code that
//! produced the claim.
//!
//! The layers, each using only those below it: [`report`] (the registry of checkers and what
//! stands above the claims: preamble, summary, cross-claim tables) → [`claims`] (one checker per claim) →
//! [`evidence`] (trials, fits, roots, adversary, fuzz engine) → the vocabulary ([`verdict`],
//! [`findings`], [`paper`], [`error`]) → `pfc_analysis` → `pfc_models`.

#![warn(missing_docs)]

pub mod brackets;
pub mod claims;
pub mod command;
pub mod error;
pub mod evidence;
pub mod findings;
pub mod paper;
pub mod quantity;
pub mod report;
pub mod style;
pub mod verdict;

pub use command::Command;
pub use error::VerifyError;
pub use findings::Findings;
pub use quantity::{Quantity, Value};
pub use verdict::{ClaimReport, Counterexample, Figure, FigureKind, Profile, Table, Tally, Verdict};
