//! The mathematics of Sections 4–5 of the paper: Lemma-2 matrices, Ω of (27) and its exact
//! decomposition that the solver sees, certificates with a rigorous check, Algorithms 1–2.
//!
//! Solve Ω ≺ 0 of (27) at one point (K, β, δ) and check the certificate rigorously:
//!
//! ```
//! use pfc_analysis::theorem2::{certify, decide};
//! use pfc_analysis::{lmi_settings, Formulation, LmiData};
//! use pfc_models::Formation;
//!
//! let formation = Formation::circle(4, 6.0)?;
//! let h = formation.assumption1_sum_at_target();
//! let data = LmiData::new(formation, 5.0e-3, 0.01, 10.0, h)?;
//! let decision = decide(&data, Formulation::default(), &lmi_settings())?;
//! let certificate = decision.certificate().expect("δ = 10 s is certified for K = 5e-3");
//! assert!(certify(certificate, false)?.rigorous);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

use lapack_faer as _;

pub mod ball;
pub mod bracket;
pub mod certificate;
pub mod check;
pub mod decision;
pub mod decomposition;
pub mod design;
pub mod elementary;
pub mod error;
pub mod figures;
pub mod gains;
pub mod lemma2;
pub mod linear;
pub mod lmi_data;
pub mod omega;
pub mod omega_corrected;
pub mod placement;
pub mod region;
pub mod roots;
pub mod sdp;
pub mod search;
pub mod theorem;
pub mod theorem2;
pub mod theorems;
pub mod units;

#[cfg(test)]
mod testing;

pub use certificate::{Certificate, Multipliers};
pub use check::Check;
pub use decision::{Decision, Feasibility, NotProvenReason, UpperEnd, UpperEvidence};
pub use decomposition::Formulation;
pub use design::{
    certify_json, lmi_settings, max_delay, max_rate, synthesize, CertifiedDelay, CertifyReport, DelayFrame,
    DesignProblem, DesignReport, RateEvidence, RateReport, RateUpperEnd, SearchOptions, TheoremChoice,
};
pub use error::{AnalysisError, Result};
pub use lemma2::{Lemma2, PerpConvention};
pub use sdp::{DualBound, DualBoundFailure};
pub use search::{Algorithm, FastParameters, PrintedParameters, Progress, Stop};
pub use theorem::Theorem;
pub use theorem2::LmiData;
