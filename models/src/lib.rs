//! The physical system of the paper: formations, local frames, delay patterns, the
//! predictor-feedback controller (6)–(8) and the delayed closed-loop simulator.
//!
//! Simulate a scenario (the format of [`scenario`]) and read its summary:
//!
//! ```
//! use pfc_models::scenario::ScenarioFile;
//! use pfc_models::summary::run_scenario;
//!
//! let text = r#"
//! name = "doc-example"
//! [formation]
//! kind = "circle"
//! n = 4
//! radius = 6.0
//! [initial]
//! kind = "paper"
//! seed = 1
//! d_max = 15.0
//! [controller]
//! gain = 5.0e-3
//! gamma = 1.0
//! [delay]
//! lo = 12.0
//! hi = 18.0
//! pattern = "constant"
//! tau = 15.0
//! [simulation]
//! duration = 60.0
//! dt = 0.1
//! "#;
//! let scenario = ScenarioFile::parse(text)?.build(std::path::Path::new("."))?;
//! let (trajectory, _samples, summary) = run_scenario(&scenario)?;
//! assert_eq!(trajectory.steps(), 600);
//! assert!(!summary.diverged && summary.final_error_ratio < 1.0);
//! # Ok::<(), pfc_models::ModelError>(())
//! ```

#![warn(missing_docs)]

pub mod controller;
pub mod delay;
pub mod error;
pub mod formation;
pub mod frames;
pub mod initial;
pub mod json;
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
