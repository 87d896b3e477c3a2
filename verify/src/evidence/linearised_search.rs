//! Theorem L's searches as the claims use them: the theorem interface's searches
//! ([`pfc_analysis::theorems::search`]) with Theorem L, reduced to the certificate found.
//! Theorem L's attempts cannot fail with an error (a failed attempt is "not certified"), so
//! none is dropped here.

use pfc_analysis::limits::upper::DeltaUpper;
use pfc_analysis::linear::theorem_l::LinearisedCertificate;
use pfc_analysis::theorems::search::{self, DelaySteps};
use pfc_analysis::theorems::Linearised;
use pfc_analysis::DelayFrame;
use pfc_models::{DelayBounds, Formation};

fn certificate(proven: Option<pfc_analysis::theorems::Proven>) -> Option<LinearisedCertificate> {
    proven.and_then(|p| p.frequency().cloned())
}

/// The certificate at the largest δ Theorem L certifies ([`search::largest_delta`]).
pub fn largest_delta(
    formation: &Formation,
    gain: f64,
    beta: f64,
    frame: DelayFrame,
    steps: DelaySteps,
) -> Option<LinearisedCertificate> {
    let answer = search::largest_delta(&Linearised, formation, gain, beta, frame, steps);
    certificate(answer.expect("Theorem L's attempts return no error").proven)
}

/// The proven upper end (or its search's error, in words) and the certificate at the largest δ
/// Theorem L certifies below it ([`search::largest_delta_below_upper_end`]).
pub fn largest_delta_below_upper_end(
    formation: &Formation,
    gain: f64,
    beta: f64,
    frame: DelayFrame,
    steps: DelaySteps,
) -> (Result<DeltaUpper, String>, Option<LinearisedCertificate>) {
    let answer = search::largest_delta_below_upper_end(&Linearised, formation, gain, beta, frame, steps);
    let (upper, r) = answer.expect("Theorem L's attempts return no error");
    (upper.map_err(|e| e.to_string()), certificate(r.proven))
}

/// The certificate at the largest β Theorem L certifies ([`search::largest_beta`]).
pub fn largest_beta(
    formation: &Formation,
    gain: f64,
    bounds: DelayBounds,
    tolerance: f64,
) -> Option<LinearisedCertificate> {
    let answer = search::largest_beta(&Linearised, formation, gain, bounds, tolerance);
    certificate(answer.expect("Theorem L's attempts return no error").proven)
}
