//! Theorem L (docs/theorem-l.md): a frequency test with rigorous enclosures certifies the loop
//! linearised about the formation, `‖Px(t)‖ ≤ c e^{−βt}‖Px(0)‖`. Evidence near the formation,
//! not a proof for the real loop (that is Theorem N, [`super::Local`]).

use super::TheoremCertificate;
use super::{CertificateData, CertificateFormat, DecayTheorem, Limits, Proof, ProofDetail, Proven, Scope};
use crate::error::{AnalysisError, Result};
use crate::linear::theorem_l::{certify_with_check, check, CertifyOptions, LinearisedCertificate, LinearisedCheck};
use pfc_models::{DelayBounds, Formation};

/// The most agents: a certificate at N = 12 takes seconds, and its cost grows with (N(N − 1))³.
pub const MAX_AGENTS: usize = 12;

/// Theorem L.
#[derive(Debug, Clone, Copy)]
pub struct Linearised;

impl DecayTheorem for Linearised {
    fn name(&self) -> &'static str {
        "linearised"
    }
    fn title(&self) -> &'static str {
        "Theorem L, docs/theorem-l.md"
    }
    fn symbol(&self) -> &'static str {
        "L"
    }
    fn scope(&self) -> Scope {
        Scope::LinearisedLoop
    }
    fn conditions(&self) -> &'static str {
        "the linearised error dynamics about the formation (the real loop, in a region of starts, is Theorem N: --theorem local), \
         history at rest, γ = 1, the corrected c⊥, predictor bounds equal to the certified τ_lo and τ_hi, every delay in \
         [τ_lo, τ_hi], frames fixed in time"
    }
    fn limits(&self) -> Limits {
        Limits { max_agents: Some(MAX_AGENTS) }
    }
    fn format(&self) -> CertificateFormat {
        CertificateFormat::Frequency
    }
    fn certify_at(&self, formation: &Formation, gain: f64, beta: f64, bounds: DelayBounds) -> Result<Option<Proven>> {
        attempt(self, formation, gain, beta, bounds, |_, check| Ok(proof(check)))
    }
    fn check(&self, certificate: &TheoremCertificate) -> Result<Proof> {
        Ok(proof(check(frequency(certificate)?)))
    }
}

/// One frequency-test attempt of `theorem`: Theorem L's certificate and check, made a proof by
/// `prove` (Theorem N adds its region); the certificate only if the proof holds.
pub(super) fn attempt(
    theorem: &dyn DecayTheorem,
    formation: &Formation,
    gain: f64,
    beta: f64,
    bounds: DelayBounds,
    prove: impl FnOnce(&TheoremCertificate, LinearisedCheck) -> Result<Proof>,
) -> Result<Option<Proven>> {
    let found = certify_with_check(formation, gain, beta, bounds, CertifyOptions::DEFAULT);
    let Some((cert, check)) = found else { return Ok(None) };
    let certificate = TheoremCertificate::new(theorem, CertificateData::Frequency(Box::new(cert)));
    let proof = prove(&certificate, check)?;
    Ok(proof.proven.then_some(Proven { certificate, proof }))
}

/// Theorem L's check as a proof: proven when every step is and c is finite.
pub(super) fn proof(check: LinearisedCheck) -> Proof {
    let failure = match &check.failure {
        Some(f) => Some(f.clone()),
        None if !check.rigorous || check.constant.is_none_or(|c| !c.is_finite()) => {
            Some("the constant c is not finite".into())
        }
        None => None,
    };
    Proof { proven: failure.is_none(), failure, detail: ProofDetail::Frequency { check, region: None } }
}

/// The frequency-test certificate of `certificate`, or an error naming the format.
pub(super) fn frequency(certificate: &TheoremCertificate) -> Result<&LinearisedCertificate> {
    certificate.frequency().ok_or_else(|| {
        AnalysisError::Certificate("a Theorem L or N certificate holds scalings, θ and frequencies".into())
    })
}
