//! What the paper's Theorem 2 and Theorem 2′ share: one LMI solve at a point, its certificate
//! checked rigorously against the printed Ω or Ω′.

use super::{CertificateData, DecayTheorem, Proof, Proven, TheoremCertificate};
use crate::design::{lmi_settings, DelayFrame, DesignProblem, TheoremChoice};
use crate::error::{AnalysisError, Result};
use crate::lmi::theorem::Theorem;
use crate::lmi::theorem2::certify;
use crate::Formulation;
use pfc_models::{DelayBounds, Formation};

/// One decomposed LMI solve of `theorem` at (K, β, `bounds`), with the default H, and the
/// rigorous check of its certificate.
pub(super) fn certify_at(
    own: &dyn DecayTheorem,
    theorem: Theorem,
    formation: &Formation,
    gain: f64,
    beta: f64,
    bounds: DelayBounds,
) -> Result<Option<Proven>> {
    let choice = TheoremChoice::placed(theorem, DelayFrame::TauLo(bounds.lo()));
    let problem = DesignProblem::new(formation.clone(), beta, None, choice)?;
    let decision = problem.decide(gain, bounds.delta(), Formulation::Decomposed, &lmi_settings())?;
    let Some(certificate) = decision.certificate() else { return Ok(None) };
    let certificate = TheoremCertificate::new(own, CertificateData::Lmi(Box::new(certificate.clone())));
    let proof = check(theorem, &certificate)?;
    Ok(proof.proven.then_some(Proven { certificate, proof }))
}

/// The rigorous check of an LMI certificate of `theorem`.
pub(super) fn check(theorem: Theorem, certificate: &TheoremCertificate) -> Result<Proof> {
    let Some(cert) = certificate.lmi() else {
        return Err(AnalysisError::Certificate(format!("a {theorem} certificate holds multipliers of an LMI")));
    };
    if cert.theorem != theorem {
        return Err(AnalysisError::Certificate(format!(
            "the certificate is for theorem \"{}\", not \"{theorem}\"",
            cert.theorem
        )));
    }
    Ok(Proof::of_lmi(certify(cert, true)?))
}
