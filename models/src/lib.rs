//! The physical system of the paper: formations, local frames, delay patterns, the
//! predictor-feedback controller (6)–(8) and the delayed closed-loop simulator.

pub mod controller;
pub mod delay;
pub mod error;
pub mod formation;
pub mod frames;
pub mod initial;
pub mod metrics;
pub mod rng;
pub mod scenario;
pub mod sim;
pub mod summary;

pub use controller::{Controller, PerpConvention};
pub use delay::{DelayBounds, DelayPattern, ReplayTable};
pub use error::{ModelError, Result};
pub use formation::{Formation, PairOrder, Vec2};
pub use frames::Frames;
pub use sim::{
    simulate, simulate_pattern, DelaySchedule, InitialHistory, Past, PatternSchedule, SimOptions, System, Trajectory,
};
