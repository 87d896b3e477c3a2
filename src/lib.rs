//! The command-line program of the toolkit and what it renders: figures, output files, the report.
pub mod claims;
pub mod cli;
pub mod design_cmd;
pub mod figures;
pub mod fuzz_cmd;
pub mod limits_cmd;
pub mod output;
pub mod report;
pub mod simulate;
