//! The decay theorems behind a certificate, behind one interface: each theorem is one file of
//! this folder implementing [`DecayTheorem`] (what it proves, on what conditions, its limits,
//! one attempt to certify at (formation, K, β, interval) and the check of its certificates),
//! and [`ALL`] lists them. The searches ([`search`]: the largest δ, the largest β, the best
//! gain) and the tagged certificate ([`TheoremCertificate`]) are written once over the
//! interface, so that a new theorem is one new file here and one line in [`ALL`].
//!
//! As Clarabel.rs keeps its engine's traits apart from the solver built on them, this module
//! knows no theorem by name; the theorems know nothing of each other.

mod certificate;
mod corrected;
mod linearised;
mod lmi;
mod local;
mod paper;
pub mod search;

pub use certificate::{CertificateData, CertificateFormat, TheoremCertificate};
pub use corrected::Corrected;
pub use linearised::Linearised;
pub use linearised::MAX_AGENTS;
pub use local::Local;
pub use paper::Paper;

use crate::error::Result;
use crate::linear::local::LocalRegion;
use crate::linear::theorem_l::LinearisedCheck;
use crate::rigorous::check::Check;
use pfc_models::{DelayBounds, Formation};
use serde::Serialize;

/// What a theorem's certificate is a proof of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scope {
    /// The real closed loop (1) + (6)–(8), from the region of starts the certificate names.
    RealLoop,
    /// The loop linearised about the formation: evidence near the formation, not a proof for
    /// the real loop.
    LinearisedLoop,
    /// A theorem this toolkit's report refutes: for comparison with the paper only.
    Refuted,
}

/// The largest problem a theorem takes, decided from N before any matrix is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Limits {
    /// The most agents (`None`: only the memory check of the LMI decides).
    pub max_agents: Option<usize>,
}

/// A sound (or, for comparison, refuted) decay theorem: `J(t) ≤ c² e^{−2βt} J(0)` for every
/// delay pattern in an interval, on the conditions it names.
pub trait DecayTheorem: Sync + std::fmt::Debug {
    /// The `--theorem` value and the certificate tag (`corrected`, `local`, …).
    fn name(&self) -> &'static str;
    /// Its name and where it is proven (`"Theorem N, docs/theorem-local.md"`).
    fn title(&self) -> &'static str;
    /// Its symbol in tables and subscripts (`2′`, `L`, `N`, `2`).
    fn symbol(&self) -> &'static str;
    /// What its certificates prove.
    fn scope(&self) -> Scope;
    /// What every certificate rests on besides its matrix test, in words.
    fn conditions(&self) -> &'static str;
    /// Its limits.
    fn limits(&self) -> Limits;
    /// The file format of its certificates.
    fn format(&self) -> CertificateFormat;
    /// The LMI (Ω of (27) or Ω′ of (T′7)) that the paper's Algorithms 1–2 search, if this
    /// theorem is decided by one; the toolkit's own searches ([`search`]) take every theorem.
    fn lmi(&self) -> Option<crate::Theorem> {
        None
    }
    /// One attempt at gain K, rate β on `bounds`: a certificate that passed [`check`]
    /// (`None`: not certified here, which proves nothing either way).
    ///
    /// [`check`]: DecayTheorem::check
    ///
    /// # Errors
    /// What its solver reports as a failure (not a failed attempt: those are `None`).
    fn certify_at(&self, formation: &Formation, gain: f64, beta: f64, bounds: DelayBounds) -> Result<Option<Proven>>;
    /// Checks a certificate of this theorem (already within [`limits`](DecayTheorem::limits)).
    ///
    /// # Errors
    /// A certificate of another format, or malformed data.
    fn check(&self, certificate: &TheoremCertificate) -> Result<Proof>;

    /// Refuses N above [`Limits::max_agents`], naming the limit.
    ///
    /// # Errors
    /// [`crate::AnalysisError::SearchParameter`] when N is too large.
    fn fits(&self, n: usize) -> Result<()> {
        match self.limits().max_agents {
            Some(max) if n > max => Err(crate::AnalysisError::SearchParameter {
                what: "N",
                why: format!(
                    "--theorem {} takes at most N = {max} agents (got {n}): a certificate at N = {max} takes \
                     seconds and the cost of its matrix tests grows with (N(N − 1))³",
                    self.name()
                ),
            }),
            _ => Ok(()),
        }
    }
}

/// Every theorem, the default (Theorem 2′) first. A new theorem is one more entry.
pub const ALL: [&dyn DecayTheorem; 4] = [&Corrected, &Local, &Linearised, &Paper];

/// The theorem named `name` (its `--theorem` value; `linearized` is `linearised`).
///
/// # Errors
/// An unknown name, with the names that exist.
pub fn by_name(name: &str) -> Result<&'static dyn DecayTheorem> {
    let name = if name == "linearized" { "linearised" } else { name };
    ALL.into_iter().find(|t| t.name() == name).ok_or_else(|| crate::AnalysisError::SearchParameter {
        what: "theorem",
        why: format!("unknown theorem \"{name}\"; use {}", names()),
    })
}

/// The name of `theorem`, which must be one of [`ALL`] (what a certificate or a bracket's end
/// records of its theorem, to find it again by [`by_name`]).
///
/// # Panics
/// When `theorem` is not listed (a programming error: every theorem is constructed from `ALL`).
pub fn listed_name(theorem: &dyn DecayTheorem) -> &'static str {
    by_name(theorem.name()).expect("a listed theorem").name()
}

/// The names of every theorem, for messages (`corrected, local, linearised or paper`).
pub fn names() -> String {
    let names: Vec<&str> = ALL.iter().map(|t| t.name()).collect();
    let (last, rest) = names.split_last().expect("theorems");
    format!("{} or {last}", rest.join(", "))
}

/// A certificate that passed its theorem's check, with the check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Proven {
    /// The certificate.
    pub certificate: TheoremCertificate,
    /// Its check (proven).
    pub proof: Proof,
}

impl Proven {
    /// The frequency-test certificate (Theorems L and N), if it is one.
    pub fn frequency(&self) -> Option<&crate::linear::theorem_l::LinearisedCertificate> {
        self.certificate.frequency()
    }
}

/// What a theorem's check found for one certificate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Proof {
    /// Every step proven.
    pub proven: bool,
    /// The first condition that failed, in words (`None` when proven).
    pub failure: Option<String>,
    /// The theorem's own evidence.
    pub detail: ProofDetail,
}

/// The evidence of one theorem's check.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ProofDetail {
    /// An LMI: Ω ≺ 0 (or Ω′ ≺ 0) proven in ball arithmetic, with its margin.
    Lmi(Check),
    /// A frequency test (Theorem L), and for Theorem N its region of starts.
    Frequency {
        /// Theorem L's check and constant.
        check: LinearisedCheck,
        /// Theorem N's region, or why none was proven (`None` for Theorem L).
        region: Option<std::result::Result<LocalRegion, String>>,
    },
}

impl Proof {
    /// An LMI's rigorous check as a proof: proven when Ω (or Ω′) ≺ 0 is.
    pub fn of_lmi(check: Check) -> Self {
        let failure = (!check.rigorous).then(|| "the LMI is not proven negative definite".to_string());
        Proof { proven: check.rigorous, failure, detail: ProofDetail::Lmi(check) }
    }

    /// The constant of J, `J(t) ≤ c² e^{−2βt} J(0)`: c² rounded up (Theorem L: to first order;
    /// Theorem N: c′²; the LMI theorems: 1).
    pub fn j_constant(&self) -> Option<f64> {
        match &self.detail {
            _ if !self.proven => None,
            ProofDetail::Lmi(_) => Some(1.0),
            ProofDetail::Frequency { region: Some(Ok(r)), .. } => Some(r.j_constant),
            ProofDetail::Frequency { check, .. } => check.j_constant(),
        }
    }

    /// Theorem N's region, if this is one.
    pub fn region(&self) -> Option<&LocalRegion> {
        match &self.detail {
            ProofDetail::Frequency { region: Some(Ok(r)), .. } => Some(r),
            _ => None,
        }
    }

    /// Why Theorem N's region was not proven, if that is what failed.
    pub fn region_failure(&self) -> Option<&str> {
        match &self.detail {
            ProofDetail::Frequency { region: Some(Err(why)), .. } => Some(why),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_theorem_is_listed_once_and_found_by_its_name() {
        for t in ALL {
            assert_eq!(by_name(t.name()).unwrap().name(), t.name());
            assert_eq!(ALL.iter().filter(|u| u.name() == t.name()).count(), 1);
        }
        assert_eq!(by_name("linearized").unwrap().name(), "linearised");
        let e = by_name("2").err().unwrap().to_string();
        assert!(e.contains("corrected, local, linearised or paper"), "{e}");
    }

    /// Theorem 2′ through the interface: one solve at a certified point passes its check, and
    /// the certificate is refused by the paper's theorem (it is Ω′'s, not Ω's) and by Theorem L
    /// (another format).
    #[test]
    fn an_lmi_theorem_certifies_through_the_interface_and_refuses_another_theorems_certificate() {
        let f = pfc_models::Formation::circle(4, 6.0).unwrap();
        let bounds = DelayBounds::new(0.0, 8.0).unwrap();
        let proven =
            Corrected.certify_at(&f, 5e-3, 0.01, bounds).unwrap().expect("[0, 8] s is certified (δ′_max is 8.66 s)");
        assert!(proven.proof.proven && proven.proof.j_constant() == Some(1.0));
        assert_eq!(proven.certificate.theorem().name(), "corrected");
        assert!(Corrected.check(&proven.certificate).unwrap().proven);
        assert!(Paper.check(&proven.certificate).is_err());
        assert!(Linearised.check(&proven.certificate).is_err());
        assert!(Corrected.certify_at(&f, 5e-3, 0.01, DelayBounds::new(0.0, 5e3).unwrap()).unwrap().is_none());
    }

    #[test]
    fn a_theorem_with_a_limit_refuses_more_agents_and_names_the_limit() {
        let l = by_name("local").unwrap();
        assert!(l.fits(12).is_ok());
        assert!(l.fits(13).unwrap_err().to_string().contains("at most N = 12"));
        assert!(by_name("corrected").unwrap().fits(40).is_ok());
    }
}
