//! The certificate files `certify` reads and `--certificate-out` writes (atomically, replacing
//! only a certificate), told apart by their
//! `theorem` tag: the tag names a theorem of [`pfc_analysis::theorems::ALL`], and the theorem's
//! [`CertificateFormat`] says how the file is parsed (so that an error names that format's
//! fields), its file cap and cost estimate, and the theorem's limits apply. A new theorem in an
//! existing format needs no edit here.

use crate::error::CliError;
use pfc_analysis::linear::theorem_l::LinearisedCertificate;
use pfc_analysis::theorems::{self, CertificateData, CertificateFormat, DecayTheorem, TheoremCertificate};
use pfc_analysis::{AnalysisError, Certificate};
use std::path::PathBuf;

/// The fields of a frequency-test certificate file, its tag first.
pub const LINEARISED_FIELDS: [&str; 10] =
    ["theorem", "N", "K", "beta", "tau_lo", "tau_hi", "points", "theta", "scalings", "frequencies"];

/// The most frequencies a frequency-test certificate may hold (the grids `max-delay --theorem
/// linearised` writes have hundreds): bounds the file read before its cost is known.
pub const MAX_FREQUENCIES: usize = 200_000;

/// The largest [`linearised_cost`] that `certify` runs (about a minute on one core; a
/// certificate `max-delay --theorem linearised` writes at N = 12 costs a small part of it).
pub const MAX_LINEARISED_COST: f64 = 6e11;

/// The largest frequency-test certificate file `certify` reads (bytes): 64 bytes per number of
/// a certificate of [`theorems::MAX_AGENTS`] agents and [`MAX_FREQUENCIES`] frequencies.
pub const LINEARISED_FILE_CAP: u64 = {
    let n = theorems::MAX_AGENTS;
    (64 * (MAX_FREQUENCIES + 3 * n * (n - 1) + 2 * n + 8) + 4096) as u64
};

/// Every format of certificate file.
const FORMATS: [CertificateFormat; 2] = [CertificateFormat::Lmi, CertificateFormat::Frequency];

/// The tags of every theorem, for messages.
fn tags() -> String {
    let tags: Vec<String> = theorems::ALL.iter().map(|t| format!("\"{}\" ({})", t.name(), t.title())).collect();
    tags.join(", ")
}

/// The largest file of this format that can be checked (bytes), and that certificate in words.
fn file_cap(format: CertificateFormat) -> Result<(u64, String), CliError> {
    match format {
        CertificateFormat::Lmi => {
            let (cap, largest) = pfc_analysis::lmi::theorem2::certificate_file_cap()?;
            Ok((cap, format!("an LMI certificate of N = {largest} agents, the most whose rigorous check fits the memory limit (raise it with the environment variable {})", pfc_models::sim::MEMORY_LIMIT_ENV)))
        }
        CertificateFormat::Frequency => Ok((
            LINEARISED_FILE_CAP,
            format!("a Theorem L certificate of N = {} agents and {MAX_FREQUENCIES} frequencies", theorems::MAX_AGENTS),
        )),
    }
}

/// The largest file of any format that can be checked, and each format's largest in words.
pub fn largest_file() -> Result<(u64, String), CliError> {
    let caps = FORMATS.iter().map(|&f| file_cap(f)).collect::<Result<Vec<_>, _>>()?;
    let cap = caps.iter().map(|c| c.0).max().unwrap_or(0);
    Ok((cap, caps.into_iter().map(|c| c.1).collect::<Vec<_>>().join(", or ")))
}

/// The theorem of a certificate file: its `theorem` tag, or (old Theorem L files, written
/// before the tag) the Theorem L fields `frequencies` and `scalings`. A file with neither is
/// given to the LMI parser, whose message says that the tag is missing.
fn theorem_of(value: &serde_json::Value) -> Result<&'static dyn DecayTheorem, CliError> {
    match value.get("theorem") {
        Some(serde_json::Value::String(tag)) => theorems::by_name(tag)
            .map_err(|_| bad(format!("unknown theorem \"{tag}\" (a certificate's \"theorem\" is one of {})", tags()))),
        Some(other) => Err(bad(format!("\"theorem\" must be a string, one of {}, got {other}", tags()))),
        None if value.get("frequencies").is_some() && value.get("scalings").is_some() => Ok(&theorems::Linearised),
        None => Ok(&theorems::Corrected),
    }
}

fn bad(message: String) -> CliError {
    AnalysisError::Certificate(message).into()
}

/// Parses a certificate file by the format of its theorem, within that format's file cap and
/// the theorem's limits. Malformed files are errors (exit 2) naming the fields of the format.
pub fn parse(text: &str) -> Result<TheoremCertificate, CliError> {
    let not_json = |e: serde_json::Error| bad(format!("not a certificate (not JSON): {e}"));
    pfc_models::json::check_unique_keys(text).map_err(not_json)?;
    let mut value: serde_json::Value = serde_json::from_str(text).map_err(not_json)?;
    if !value.is_object() {
        return Err(bad("not a certificate: the file is JSON but not an object".into()));
    }
    let theorem = theorem_of(&value)?;
    let (cap, largest) = file_cap(theorem.format())?;
    if text.len() as u64 > cap {
        return Err(pfc_models::ModelError::Limit(format!(
            "the certificate has {} bytes, more than {cap} bytes, what the largest certificate of its kind that can be checked takes: {largest}",
            text.len()
        ))
        .into());
    }
    match theorem.format() {
        CertificateFormat::Lmi => {
            let cert = Certificate::from_json(text)?;
            let theorem = theorems::by_name(cert.theorem.name())?;
            Ok(TheoremCertificate::new(theorem, CertificateData::Lmi(Box::new(cert))))
        }
        CertificateFormat::Frequency => {
            if let Some(map) = value.as_object_mut() {
                map.remove("theorem");
            }
            let cert: LinearisedCertificate = serde_json::from_value(value).map_err(|e| {
                bad(format!(
                    "not a Theorem L certificate in the format `max-delay --theorem linearised --certificate-out` writes: {e} (its fields are {})",
                    LINEARISED_FIELDS.join(", ")
                ))
            })?;
            validate_linearised(&cert, theorem)?;
            Ok(TheoremCertificate::new(theorem, CertificateData::Frequency(Box::new(cert))))
        }
    }
}

/// Writes a certificate's text to `path` (replacing only a certificate of either kind) and
/// says so.
pub fn write_certificate_text(path: &std::path::Path, text: &str) -> Result<String, CliError> {
    crate::output::write_file(path, text.as_bytes(), "certificate", &is_any)
        .map_err(|source| CliError::Write { path: path.display().to_string(), source })?;
    Ok(format!("the certificate {} was written", path.display()))
}

/// Refuses, before the search, a `--certificate-out` that names a file that is not a
/// certificate (it would not be overwritten after the search either).
pub fn check_certificate_out(path: Option<&PathBuf>) -> Result<(), CliError> {
    let Some(path) = path else { return Ok(()) };
    crate::output::check_file(path, "certificate", &is_any)
        .map_err(|source| CliError::Write { path: path.display().to_string(), source })
}

/// Whether `text` is a certificate of any kind (a file that `--certificate-out` may replace).
pub fn is_any(text: &str) -> bool {
    parse(text).is_ok()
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
pub fn validate_linearised(c: &LinearisedCertificate, theorem: &dyn DecayTheorem) -> Result<(), CliError> {
    let max = theorem.limits().max_agents.unwrap_or(usize::MAX);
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
