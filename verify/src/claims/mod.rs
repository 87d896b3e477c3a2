//! One checker per claim, each in its own file or folder, in the paper's order: Lemma 1 …
//! Section 6, then what the toolkit adds. A checker uses [`crate::evidence`] and the vocabulary
//! ([`crate::verdict`], [`crate::findings`], [`crate::paper`]) and never another claim
//! (`tests/suite/module_graph.rs` checks it).

pub mod algorithms;
pub mod assumption1;
pub mod corollary1;
pub mod cperp;
pub mod designs;
pub mod figures;
pub mod fuzz;
pub mod gamma0;
pub mod lemma1;
pub mod lemma2;
pub mod limits;
pub mod section6;
pub mod theorem2;
pub mod theorem2_corrected;
pub mod theorem_l;
pub mod theorem_local;
