//! The certificate kinds `certify` reads and `--certificate-out` writes, told apart by their
//! `theorem` tag ([`Kind`]): each kind is parsed by its own format (so that an error names that
//! kind's fields), bounded by its own file size and cost estimate, and checked by its own
//! checker. A new theorem is one more variant of [`Kind`].

use super::linearised::FrequencyTheorem;
use crate::error::CliError;
use pfc_analysis::linear::theorem_l::LinearisedCertificate;
use pfc_analysis::{AnalysisError, Certificate, Theorem};
use serde::Serialize;

/// Every kind of certificate, by the value of its `theorem` tag. Each kind has its own format
/// ([`parse`]), file cap ([`Kind::file_cap`]), limits and cost estimate (applied before any
/// matrix is built) and checker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `"corrected"` or `"paper"`: an LMI certificate (Ω′ of Theorem 2′ or Ω of (27)); its
    /// limit is the memory of its rigorous check, decided from N.
    Lmi,
    /// `"linearised"`: a Theorem L certificate (docs/theorem-l.md); its limits are N ≤ 12 and
    /// [`linearised_cost`] of N and its frequency grid.
    Linearised,
    /// `"local"`: a Theorem N certificate (docs/theorem-local.md): a Theorem L certificate whose
    /// region of starts `certify` proves too; the same format and limits.
    Local,
}

/// The tag of Theorem N certificates.
pub const LOCAL_TAG: &str = "local";

/// The tag of Theorem L certificates.
pub const LINEARISED_TAG: &str = "linearised";

/// The fields of a Theorem L certificate file, its tag first.
pub const LINEARISED_FIELDS: [&str; 10] =
    ["theorem", "N", "K", "beta", "tau_lo", "tau_hi", "points", "theta", "scalings", "frequencies"];

/// The most frequencies a Theorem L certificate may hold (the grids `max-delay --theorem
/// linearised` writes have hundreds): bounds the file read before its cost is known.
pub const MAX_FREQUENCIES: usize = 200_000;

/// The largest [`linearised_cost`] that `certify` runs (about a minute on one core; a
/// certificate `max-delay --theorem linearised` writes at N = 12 costs a small part of it).
pub const MAX_LINEARISED_COST: f64 = 6e11;

/// The largest Theorem L certificate file `certify` reads (bytes): 64 bytes per number of a
/// certificate of [`super::linearised::MAX_AGENTS`] agents and [`MAX_FREQUENCIES`] frequencies.
pub const LINEARISED_FILE_CAP: u64 = {
    let n = super::linearised::MAX_AGENTS;
    (64 * (MAX_FREQUENCIES + 3 * n * (n - 1) + 2 * n + 8) + 4096) as u64
};

impl Kind {
    /// Every kind.
    pub const ALL: [Kind; 3] = [Kind::Lmi, Kind::Linearised, Kind::Local];

    /// The tags of every kind, for messages.
    pub const TAGS: &'static str =
        "\"corrected\", \"paper\" (LMI certificates), \"linearised\" (Theorem L) or \"local\" (Theorem N)";

    /// The kind a tag names; `None` for an unknown tag.
    pub fn of_tag(tag: &str) -> Option<Self> {
        match tag {
            LINEARISED_TAG | "linearized" => Some(Kind::Linearised),
            LOCAL_TAG => Some(Kind::Local),
            other => other.parse::<Theorem>().ok().map(|_| Kind::Lmi),
        }
    }

    /// The largest file of this kind that can be checked (bytes), and that certificate in words.
    pub fn file_cap(self) -> Result<(u64, String), CliError> {
        match self {
            Kind::Lmi => {
                let (cap, largest) = pfc_analysis::theorem2::certificate_file_cap()?;
                Ok((cap, format!("an LMI certificate of N = {largest} agents, the most whose rigorous check fits the memory limit (raise it with the environment variable {})", pfc_models::sim::MEMORY_LIMIT_ENV)))
            }
            Kind::Linearised | Kind::Local => Ok((
                LINEARISED_FILE_CAP,
                format!(
                    "a Theorem L certificate of N = {} agents and {MAX_FREQUENCIES} frequencies",
                    super::linearised::MAX_AGENTS
                ),
            )),
        }
    }

    /// The largest file of any kind that can be checked, and each kind's largest in words.
    pub fn largest_file() -> Result<(u64, String), CliError> {
        let caps = Kind::ALL.iter().map(|k| k.file_cap()).collect::<Result<Vec<_>, _>>()?;
        let cap = caps.iter().map(|c| c.0).max().unwrap_or(0);
        Ok((cap, caps.into_iter().map(|c| c.1).collect::<Vec<_>>().join(", or ")))
    }
}

/// A certificate file, parsed by the format of its kind.
#[derive(Debug)]
pub enum Parsed {
    Lmi(Box<Certificate>),
    Linearised(Box<LinearisedCertificate>),
    Local(Box<LinearisedCertificate>),
}

impl Parsed {
    /// Runs the certificate's own checker and prints its verdict (`certify`).
    pub fn certify(&self, json: bool) -> Result<(), CliError> {
        match self {
            Parsed::Lmi(cert) => super::design::certify_lmi(cert, json),
            Parsed::Linearised(cert) => super::linearised::certify(cert, json, FrequencyTheorem::Linearised),
            Parsed::Local(cert) => super::linearised::certify(cert, json, FrequencyTheorem::Local),
        }
    }
}

/// The kind of a certificate file: its `theorem` tag, or (old Theorem L files, written before
/// the tag) the Theorem L fields `frequencies` and `scalings`. A file with neither is given to the
/// LMI parser, whose message says that the tag is missing.
fn kind_of(value: &serde_json::Value) -> Result<Kind, CliError> {
    match value.get("theorem") {
        Some(serde_json::Value::String(tag)) => Kind::of_tag(tag)
            .ok_or_else(|| bad(format!("unknown theorem \"{tag}\" (a certificate's \"theorem\" is {})", Kind::TAGS))),
        Some(other) => Err(bad(format!("\"theorem\" must be a string, {}, got {other}", Kind::TAGS))),
        None if value.get("frequencies").is_some() && value.get("scalings").is_some() => Ok(Kind::Linearised),
        None => Ok(Kind::Lmi),
    }
}

fn bad(message: String) -> CliError {
    AnalysisError::Certificate(message).into()
}

/// Parses a certificate file by the format of its kind, within that kind's file cap.
/// Malformed files are errors (exit 2) naming the fields of the kind the file's tag names.
pub fn parse(text: &str) -> Result<Parsed, CliError> {
    let not_json = |e: serde_json::Error| bad(format!("not a certificate (not JSON): {e}"));
    pfc_models::json::check_unique_keys(text).map_err(not_json)?;
    let mut value: serde_json::Value = serde_json::from_str(text).map_err(not_json)?;
    if !value.is_object() {
        return Err(bad("not a certificate: the file is JSON but not an object".into()));
    }
    let kind = kind_of(&value)?;
    let (cap, largest) = kind.file_cap()?;
    if text.len() as u64 > cap {
        return Err(pfc_models::ModelError::Limit(format!(
            "the certificate has {} bytes, more than {cap} bytes, what the largest certificate of its kind that can be checked takes: {largest}",
            text.len()
        ))
        .into());
    }
    match kind {
        Kind::Lmi => Ok(Parsed::Lmi(Box::new(Certificate::from_json(text)?))),
        Kind::Linearised | Kind::Local => {
            if let Some(map) = value.as_object_mut() {
                map.remove("theorem");
            }
            let cert: LinearisedCertificate = serde_json::from_value(value).map_err(|e| {
                bad(format!(
                    "not a Theorem L certificate in the format `max-delay --theorem linearised --certificate-out` writes: {e} (its fields are {})",
                    LINEARISED_FIELDS.join(", ")
                ))
            })?;
            validate_linearised(&cert)?;
            Ok(if kind == Kind::Local { Parsed::Local(Box::new(cert)) } else { Parsed::Linearised(Box::new(cert)) })
        }
    }
}

/// Whether `text` is a certificate of any kind (a file that `--certificate-out` may replace).
pub fn is_any(text: &str) -> bool {
    parse(text).is_ok()
}

/// A Theorem L certificate as written: its tag, then its fields.
#[derive(Serialize)]
struct Tagged<'a> {
    theorem: &'static str,
    #[serde(flatten)]
    cert: &'a LinearisedCertificate,
}

/// The text of a Theorem L certificate file (tagged `"theorem": "linearised"`).
pub fn linearised_json(cert: &LinearisedCertificate) -> String {
    tagged_json(cert, LINEARISED_TAG)
}

/// The text of a Theorem L or N certificate file, tagged `"theorem": tag`.
pub fn tagged_json(cert: &LinearisedCertificate, tag: &'static str) -> String {
    serde_json::to_string_pretty(&Tagged { theorem: tag, cert }).expect("certificates serialise") + "\n"
}

/// The cost of checking a Theorem L certificate of `n` agents on `frequencies` grid points:
/// one definiteness test of a 2N(N − 1)-square matrix per interval and for the tail, each
/// about (2N(N − 1))³ operations.
pub fn linearised_cost(n: usize, frequencies: usize) -> f64 {
    let dim = 2.0 * n as f64 * (n as f64 - 1.0);
    (frequencies as f64 + 1.0) * dim.powi(3)
}

/// The shape of a Theorem L certificate and its limits, before any matrix is built: N ≤ 12
/// and the points' count, finite positive K and β, 0 < θ < 1, a valid interval of positive
/// width, one scaling block per ordered pair, an increasing grid from 0, and a cost within
/// [`MAX_LINEARISED_COST`]. A breach is malformed input (exit 2), not a failed proof.
pub fn validate_linearised(c: &LinearisedCertificate) -> Result<(), CliError> {
    let max = super::linearised::MAX_AGENTS;
    if c.n > max || c.points.len() > max {
        return Err(CliError::Usage(format!(
            "the Theorem L certificate has N = {} agents ({} points); `certify` checks at most N = {max} (the cost of its matrix tests grows with (N(N − 1))³)",
            c.n,
            c.points.len()
        )));
    }
    if c.frequencies.len() > MAX_FREQUENCIES {
        return Err(CliError::Usage(format!(
            "the Theorem L certificate has {} frequencies; `certify` takes at most {MAX_FREQUENCIES}",
            c.frequencies.len()
        )));
    }
    let field = |name: &str, v: f64, ok: bool, want: &str| {
        if ok && v.is_finite() {
            Ok(())
        } else {
            Err(bad(format!("the Theorem L certificate's \"{name}\" must be {want}, got {v}")))
        }
    };
    field("K", c.gain, c.gain > 0.0, "a finite number > 0")?;
    field("beta", c.beta, c.beta > 0.0, "a finite number > 0")?;
    field("theta", c.theta, c.theta > 0.0 && c.theta < 1.0, "in (0, 1)")?;
    field("tau_lo", c.tau_lo, c.tau_lo >= 0.0, "a finite number ≥ 0")?;
    field("tau_hi", c.tau_hi, c.tau_hi > c.tau_lo, "a finite number above tau_lo")?;
    if c.n != c.points.len() || c.n < 2 {
        return Err(bad(format!(
            "the Theorem L certificate's \"N\" = {} must be the number of its \"points\" ({}), at least 2",
            c.n,
            c.points.len()
        )));
    }
    if let Some(p) = c.points.iter().find(|p| !p.iter().all(|v| v.is_finite())) {
        return Err(bad(format!("the Theorem L certificate's points must be finite, got {p:?}")));
    }
    if c.scalings.len() != c.n * (c.n - 1) {
        return Err(bad(format!(
            "the Theorem L certificate has {} scaling blocks; N = {} needs one per ordered pair, {}",
            c.scalings.len(),
            c.n,
            c.n * (c.n - 1)
        )));
    }
    let f = &c.frequencies;
    let ordered = f.len() >= 2 && f[0] == 0.0 && f.windows(2).all(|w| w[1] > w[0]) && f.iter().all(|v| v.is_finite());
    if !ordered {
        return Err(bad(
            "the Theorem L certificate's \"frequencies\" must be at least two finite numbers, starting at 0 and increasing"
                .into(),
        ));
    }
    let cost = linearised_cost(c.n, f.len());
    if cost > MAX_LINEARISED_COST {
        return Err(CliError::Usage(format!(
            "checking this Theorem L certificate (N = {}, {} frequencies) costs about {cost:.1e} operations, above the limit of {MAX_LINEARISED_COST:.0e} (about a minute): use a coarser grid or fewer agents",
            c.n,
            f.len()
        )));
    }
    Ok(())
}
