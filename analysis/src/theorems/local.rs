//! Theorem N (docs/theorem-local.md): a Theorem L certificate and a proven region of starts
//! `J(0) ≤ J*` certify the real closed loop (1) + (6)–(8), `J(t) ≤ c′² e^{−2βt} J(0)`.

use super::linearised::{attempt, frequency, proof, MAX_AGENTS};
use super::TheoremCertificate;
use super::{CertificateFormat, DecayTheorem, Limits, Proof, ProofDetail, Proven, Scope};
use crate::error::Result;
use crate::linear::local::{local_region, LocalOptions};
use crate::linear::theorem_l::{check, LinearisedCheck};
use pfc_models::{DelayBounds, Formation};

/// Theorem N.
#[derive(Debug, Clone, Copy)]
pub struct Local;

impl DecayTheorem for Local {
    fn name(&self) -> &'static str {
        "local"
    }
    fn title(&self) -> &'static str {
        "Theorem N, docs/theorem-local.md"
    }
    fn symbol(&self) -> &'static str {
        "N"
    }
    fn scope(&self) -> Scope {
        Scope::RealLoop
    }
    fn conditions(&self) -> &'static str {
        "a start at rest (history q(s) = q(0), u(s) = 0) with J(0) ≤ J*, γ = 1, the corrected c⊥, \
         predictor bounds equal to the certified τ_lo and τ_hi, every delay in [τ_lo, τ_hi] (measurable, arbitrarily fast), \
         frames fixed in time; for the closed loop (1) + (6)–(8) itself"
    }
    fn limits(&self) -> Limits {
        Limits { max_agents: Some(MAX_AGENTS) }
    }
    fn format(&self) -> CertificateFormat {
        CertificateFormat::Frequency
    }
    fn certify_at(&self, formation: &Formation, gain: f64, beta: f64, bounds: DelayBounds) -> Result<Option<Proven>> {
        attempt(self, formation, gain, beta, bounds, with_region)
    }
    /// Theorem L's check, then the region of starts (N7).
    fn check(&self, certificate: &TheoremCertificate) -> Result<Proof> {
        with_region(certificate, check(frequency(certificate)?))
    }
}

/// Theorem L's check as a proof, then (when it passed) the region of starts.
fn with_region(certificate: &TheoremCertificate, check: LinearisedCheck) -> Result<Proof> {
    let linear = proof(check);
    let (ProofDetail::Frequency { check, .. }, None) = (&linear.detail, &linear.failure) else { return Ok(linear) };
    let check = check.clone();
    let (region, failure) = match local_region(frequency(certificate)?, LocalOptions::DEFAULT) {
        Ok(r) => (Some(Ok(r)), None),
        Err(e) => (Some(Err(e.to_string())), Some(format!("Theorem N's region: {e}"))),
    };
    Ok(Proof { proven: failure.is_none(), failure, detail: ProofDetail::Frequency { check, region } })
}
