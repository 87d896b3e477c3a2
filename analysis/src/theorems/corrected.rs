//! Theorem 2′ (docs/theorem2-corrected.md): Ω′ of (T′7) ≺ 0 certifies the real closed loop
//! from the region of starts of Corollary 2′. The default of every design command.

use super::{lmi, CertificateFormat, DecayTheorem, Limits, Proof, Proven, Scope, TheoremCertificate};
use crate::error::Result;
use crate::lmi::theorem::Theorem;
use pfc_models::{DelayBounds, Formation};

/// Theorem 2′.
#[derive(Debug, Clone, Copy)]
pub struct Corrected;

impl DecayTheorem for Corrected {
    fn name(&self) -> &'static str {
        "corrected"
    }
    fn title(&self) -> &'static str {
        "Theorem 2′, docs/theorem2-corrected.md"
    }
    fn symbol(&self) -> &'static str {
        "2′"
    }
    fn scope(&self) -> Scope {
        Scope::RealLoop
    }
    fn conditions(&self) -> &'static str {
        crate::lmi::region::CONDITIONS
    }
    fn limits(&self) -> Limits {
        Limits { max_agents: None }
    }
    fn format(&self) -> CertificateFormat {
        CertificateFormat::Lmi
    }
    fn lmi(&self) -> Option<Theorem> {
        Some(Theorem::Corrected)
    }
    fn certify_at(&self, formation: &Formation, gain: f64, beta: f64, bounds: DelayBounds) -> Result<Option<Proven>> {
        lmi::certify_at(self, Theorem::Corrected, formation, gain, beta, bounds)
    }
    fn check(&self, certificate: &TheoremCertificate) -> Result<Proof> {
        lmi::check(Theorem::Corrected, certificate)
    }
}
