//! The command-line, report, figure, fuzzing and property tests of the `pfc` binary, in one
//! test binary (one link and one instantiation of the libraries' generics instead of six).

mod cli;
mod commands;
mod common;
mod figures;
mod fuzz;
mod hostile;
mod hostile_inputs;
mod hostile_outputs;
mod hostile_round3;
mod limits;
mod module_graph;
mod properties;
mod report;
mod theorem_local;
