//! The physical system of the paper: formations, local frames, delay patterns, the
//! predictor-feedback controller (6)–(8) and the delayed closed-loop simulator.

pub mod error;
pub mod formation;

pub use error::{ModelError, Result};
pub use formation::{Formation, PairOrder, Vec2};
