//! The one error type of the claim checkers' machinery: a search or simulation that failed,
//! with the library's own error. A checker turns each into a doubt (its verdict becomes
//! inconclusive), never into a pass.

use crate::evidence::roots::NoRootFound;
use thiserror::Error;

/// Why a search, a simulation or a root search behind a claim failed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum VerifyError {
    /// The analysis crate refused the problem or the solver failed.
    #[error(transparent)]
    Analysis(#[from] pfc_analysis::AnalysisError),
    /// The linearised loop refused its input ([`pfc_analysis::linear`]).
    #[error(transparent)]
    Linear(#[from] pfc_analysis::linear::LinearError),
    /// The models crate refused the system or the simulation failed.
    #[error(transparent)]
    Model(#[from] pfc_models::ModelError),
    /// Newton's method found no characteristic root.
    #[error(transparent)]
    Roots(#[from] NoRootFound),
    /// A measurement that came out not finite (a fit over a diverged or flat run).
    #[error("{what} is not finite ({value})")]
    NotFinite {
        /// What was measured.
        what: String,
        /// The value obtained.
        value: f64,
    },
    /// A search ran to its end and certified nothing where the check needs a certificate.
    #[error("nothing to check: {0}")]
    NothingCertified(String),
}

/// The result type of the checkers' machinery.
pub type Result<T> = std::result::Result<T, VerifyError>;
