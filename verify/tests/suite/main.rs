//! The checkers' integration tests, in one test binary (one link and one instantiation of
//! the generics instead of one per file).

mod conventions;
mod corollary1;
mod lemma1;
mod lemma2;
mod limits;
mod module_graph;
mod section6;
mod theorem2;
mod theorem2_corrected;
mod theorem_local;
mod verdict_integrity;
