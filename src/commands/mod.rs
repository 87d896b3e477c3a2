//! One module per command: each parses nothing (the arguments arrive typed from
//! [`crate::cli`]), runs, and prints through [`crate::error`].

pub mod design;
pub mod fuzz;
pub mod limits;
pub mod linearised;
pub mod report;
pub mod simulate;
