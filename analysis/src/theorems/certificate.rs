//! One tagged certificate type: the file's `"theorem"` names the theorem whose check it is
//! for, and the theorem's [`CertificateFormat`] says how the rest of the file is read.

use super::{by_name, listed_name, DecayTheorem};
use crate::linear::theorem_l::LinearisedCertificate;
use crate::lmi::certificate::Certificate;
use serde::Serialize;

/// How a theorem's certificate files are laid out (several theorems may share one).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CertificateFormat {
    /// Multipliers of an LMI (Ω of (27) or Ω′ of (T′7)), [`Certificate`].
    Lmi,
    /// Scalings, a level θ and a frequency grid (docs/theorem-l.md), [`LinearisedCertificate`].
    Frequency,
}

/// A certificate's data, in its format.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum CertificateData {
    /// An LMI certificate.
    Lmi(Box<Certificate>),
    /// A frequency-test certificate.
    Frequency(Box<LinearisedCertificate>),
}

impl CertificateData {
    /// The format of this data.
    pub fn format(&self) -> CertificateFormat {
        match self {
            CertificateData::Lmi(_) => CertificateFormat::Lmi,
            CertificateData::Frequency(_) => CertificateFormat::Frequency,
        }
    }
}

/// A certificate with the theorem it is for.
#[derive(Debug, Clone, PartialEq)]
pub struct TheoremCertificate {
    theorem: &'static str,
    data: CertificateData,
}

impl TheoremCertificate {
    /// The certificate `data` of `theorem`.
    ///
    /// # Panics
    /// When the data is not in the theorem's format, or `theorem` is not one of
    /// [`super::ALL`] (a programming error: parsers dispatch on the format first).
    pub fn new(theorem: &dyn DecayTheorem, data: CertificateData) -> Self {
        assert_eq!(theorem.format(), data.format(), "a {} certificate in another format", theorem.name());
        Self { theorem: listed_name(theorem), data }
    }

    /// The theorem it is for.
    pub fn theorem(&self) -> &'static dyn DecayTheorem {
        by_name(self.theorem).expect("constructed from a listed theorem")
    }

    /// Its data.
    pub fn data(&self) -> &CertificateData {
        &self.data
    }

    /// The LMI certificate, if it is one.
    pub fn lmi(&self) -> Option<&Certificate> {
        match &self.data {
            CertificateData::Lmi(c) => Some(c),
            CertificateData::Frequency(_) => None,
        }
    }

    /// The frequency-test certificate, if it is one.
    pub fn frequency(&self) -> Option<&LinearisedCertificate> {
        match &self.data {
            CertificateData::Frequency(c) => Some(c),
            CertificateData::Lmi(_) => None,
        }
    }

    /// N, K (1/s), β (1/s), τ_lo and τ_hi (s).
    pub fn case(&self) -> (usize, f64, f64, f64, f64) {
        let (n, k, beta, lo, hi) = match &self.data {
            CertificateData::Lmi(c) => (c.n, c.k, c.beta, c.tau_lo, c.tau_hi),
            CertificateData::Frequency(c) => (c.n, c.gain, c.beta, c.tau_lo, c.tau_hi),
        };
        (n, k, beta, lo, hi)
    }

    /// The certificate file's text: the tag `"theorem"` first, then its fields.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("certificates of finite numbers serialise") + "\n"
    }
}

/// As the file: an LMI certificate carries its own `theorem`; a frequency-test certificate is
/// tagged `"theorem": name` before its fields.
impl Serialize for TheoremCertificate {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Tagged<'a> {
            theorem: &'static str,
            #[serde(flatten)]
            cert: &'a LinearisedCertificate,
        }
        match &self.data {
            CertificateData::Lmi(c) => c.serialize(serializer),
            CertificateData::Frequency(c) => Tagged { theorem: self.theorem, cert: c }.serialize(serializer),
        }
    }
}
