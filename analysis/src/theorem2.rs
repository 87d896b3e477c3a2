//! Theorem 2's data and the feasibility decision at one point (K, δ): scale, solve, map the
//! multipliers back to SI, check them rigorously against the printed Ω of (27).

use crate::certificate::Certificate;
use crate::check::{check_negative_definite, Check};
use crate::decomposition::{Formulation, LmiSystem};
use crate::error::{check_decay_rate, check_delay_interval, check_gain, check_h, AnalysisError, Result};
use crate::lemma2::Lemma2;
use crate::omega::omega;
use crate::sdp::{SdpOutcome, SdpSettings};
use crate::search::Decision;
use crate::units::Units;
use pfc_models::Formation;

/// The data of Theorem 2: formation, gain K (1/s), decay rate β (1/s), delay interval
/// δ = τ_hi − τ_lo (s), and H of Assumption 1 (m²).
#[derive(Debug, Clone, PartialEq)]
pub struct LmiData {
    pub formation: Formation,
    pub k: f64,
    pub beta: f64,
    pub delta: f64,
    pub h: f64,
}

impl LmiData {
    /// Validated data: K > 0, β ≥ 0, δ ≥ 0, H > 0, all finite.
    pub fn new(formation: Formation, k: f64, beta: f64, delta: f64, h: f64) -> Result<Self> {
        check_gain(k)?;
        check_decay_rate(beta)?;
        check_delay_interval(delta)?;
        check_h(h)?;
        Ok(Self { formation, k, beta, delta, h })
    }
}

/// Checks a certificate rigorously against the printed Ω of (27) (SI data, ball arithmetic):
/// proven when µ > 0 and Ω ≺ 0 with all rounding accounted for. `with_margin` adds the
/// eigenvalue-based margin report (O(n³) more work).
pub fn certify(cert: &Certificate, with_margin: bool) -> Result<Check> {
    cert.validate()?;
    let lemma2 = Lemma2::new(&cert.formation()?, cert.h)?;
    let omega = omega(&lemma2, cert.k, cert.beta, cert.delta, &cert.multipliers);
    let check = check_negative_definite(&omega, with_margin);
    Ok(Check { rigorous: check.rigorous && cert.multipliers.mu > 0.0, ..check })
}

/// One LMI solve at the data's (K, δ): nondimensionalise ([`Units`]), solve `formulation`
/// for the largest margin t, map (µ, µ_i, S_a) back to SI, and — when t > 0 — check the
/// certificate rigorously against the printed Ω. Feasible only if that check passes.
pub fn decide(data: &LmiData, formulation: Formulation, settings: &SdpSettings) -> Result<Decision> {
    let units = Units::natural(data);
    let system = LmiSystem::build(&units.scale(data)?, formulation)?;
    let outcome = system.to_sdp().solve(settings);
    let status = outcome.status().to_string();
    let iterations = outcome.iterations().unwrap_or(0);
    if let SdpOutcome::Failed { reason } = &outcome {
        return Err(AnalysisError::Solver(reason.clone()));
    }
    let Some(x) = outcome.x() else {
        return Ok(Decision {
            feasible: false,
            solver_margin: f64::NEG_INFINITY,
            certificate: None,
            check: None,
            status,
            iterations,
        });
    };
    let solver_margin = x[system.vars.margin.0];
    let certificate = Certificate::new(data, units.multipliers_to_si(&system.vars.multipliers(x)));
    let check = if solver_margin > 0.0 { Some(certify(&certificate, false)?) } else { None };
    let feasible = check.is_some_and(|c| c.rigorous);
    Ok(Decision { feasible, solver_margin, certificate: feasible.then_some(certificate), check, status, iterations })
}
