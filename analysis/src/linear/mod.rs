//! The closed loop linearised about the formation, with one constant delay per ordered pair:
//! its characteristic matrix, proven roots, and the limits they put on what controller (6) can
//! reach (docs/limits.md).
//!
//! Constant delays are admissible time-varying delays, so a root of the linearised loop right
//! of −β whose mode J sees and a start at rest excites proves that no bound
//! `J(t) ≤ c e^{−2βt} J(0)` holds near the formation for that delay interval, whatever the
//! theorem: the upper end of every bracket the toolkit prints.

pub mod eigen;
pub mod error;
pub mod local;
pub mod model;
pub mod nominal;
pub mod scalar;
pub mod scaling;
pub mod theorem_l;

pub use crate::rigorous::cball::{CBall, CBallMatrix};
pub use eigen::{prove_leak, verify_root_disc, EigenEnclosure, LeakEvidence, RootDisc};
pub use error::LinearError;
pub use model::{pair_index, LinearisedLoop, PairDelays};
