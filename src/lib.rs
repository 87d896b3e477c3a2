//! The command-line program of the toolkit and what it renders: `cli` parses and dispatches,
//! `commands` runs each command, `error` is what they return, `render` writes figures, runs and
//! the report (whose composition, the registry of checkers included, is
//! `pfc_verify::report`), `output` writes files atomically; `args` → `commands` → `print` are the
//! command line's layers.
pub mod args;
pub mod certificate_files;
pub mod cli;
pub mod commands;
pub mod error;
pub mod output;
pub mod print;
pub mod render;
pub mod requests;
