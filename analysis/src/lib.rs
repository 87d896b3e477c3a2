//! The mathematics of the toolkit, one topic a folder: `rigorous/` (ball arithmetic, elementary
//! functions, the shifted-Cholesky check, root enclosures), `lmi/` (Lemma 2, Ω of (27), Ω′ of
//! (T′7), their decomposition and units, certificates and decisions), `sdp/` (the solver's
//! front end), `search/` (Algorithms 1–2 and the fast search), `linear/` (the linearised loop,
//! its nominal map, roots, Theorem L and N's enclosures), `limits/` (obstructions, upper ends and
//! their replays), `theorems/` (the one theorem interface and its searches); `design` and
//! `bracket` are the entry points the commands call.
//!
//! Solve Ω ≺ 0 of (27) at one point (K, β, δ) and check the certificate rigorously:
//!
//! ```
//! use pfc_analysis::lmi::theorem2::{certify, decide};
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

pub mod bracket;
pub mod design;
pub mod error;
pub mod gains;
pub mod limits;
pub mod linear;
pub mod lmi;
pub mod placement;
pub mod rigorous;
pub mod sdp;
pub mod search;
pub mod sweeps;
pub mod theorems;

#[cfg(test)]
mod testing;

pub use design::{
    certify_json, lmi_settings, max_delay, max_rate, synthesize, CertifiedDelay, CertifyReport, DelayFrame,
    DesignProblem, DesignReport, RateEvidence, RateReport, RateUpperEnd, SearchOptions, TheoremChoice,
};
pub use error::{AnalysisError, Result};
pub use lmi::certificate::{Certificate, Multipliers};
pub use lmi::decision::{Decision, Feasibility, NotProvenReason, UpperEnd, UpperEvidence};
pub use lmi::decomposition::Formulation;
pub use lmi::lemma2::{Lemma2, PerpConvention};
pub use lmi::theorem::Theorem;
pub use lmi::theorem2::LmiData;
pub use rigorous::check::Check;
pub use sdp::{DualBound, DualBoundFailure};
pub use search::{Algorithm, FastParameters, PrintedParameters, Progress, Stop};
