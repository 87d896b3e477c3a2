//! The command-line program of the toolkit.
pub mod cli;
