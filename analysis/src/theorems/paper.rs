//! The paper's Theorem 2: Ω of (27) ≺ 0. This toolkit's report refutes it; it is here so that
//! the paper's designs can be reproduced and compared, never to certify.

use super::{lmi, CertificateFormat, DecayTheorem, Limits, Proof, Proven, Scope, TheoremCertificate};
use crate::error::Result;
use crate::lmi::theorem::Theorem;
use pfc_models::{DelayBounds, Formation};

/// The paper's Theorem 2.
#[derive(Debug, Clone, Copy)]
pub struct Paper;

impl DecayTheorem for Paper {
    fn name(&self) -> &'static str {
        "paper"
    }
    fn title(&self) -> &'static str {
        "the paper's Theorem 2, refuted by this toolkit's REPORT.md"
    }
    fn symbol(&self) -> &'static str {
        "2"
    }
    fn scope(&self) -> Scope {
        Scope::Refuted
    }
    fn conditions(&self) -> &'static str {
        "none: the paper's Theorem 2 is refuted (REPORT.md); this is for comparison only"
    }
    fn limits(&self) -> Limits {
        Limits { max_agents: None }
    }
    fn format(&self) -> CertificateFormat {
        CertificateFormat::Lmi
    }
    fn lmi(&self) -> Option<Theorem> {
        Some(Theorem::Paper)
    }
    fn certify_at(&self, formation: &Formation, gain: f64, beta: f64, bounds: DelayBounds) -> Result<Option<Proven>> {
        lmi::certify_at(self, Theorem::Paper, formation, gain, beta, bounds)
    }
    fn check(&self, certificate: &TheoremCertificate) -> Result<Proof> {
        lmi::check(Theorem::Paper, certificate)
    }
}
