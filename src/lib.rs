//! The command-line program of the toolkit and what it renders: figures, output files.
pub mod cli;
pub mod figures;
pub mod output;
pub mod simulate;
