//! The command-line program of the toolkit and what it renders: `cli` parses and dispatches,
//! `commands` runs each command, `error` is what they return, `render` writes figures, runs and
//! the report, `claims` lists the report's checkers, `output` writes files atomically.
pub mod args;
pub mod bracket;
pub mod certificate_files;
pub mod claims;
pub mod cli;
pub mod commands;
pub mod error;
pub mod output;
pub mod print;
pub mod render;
pub mod requests;
