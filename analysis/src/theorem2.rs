//! Theorem 2's data and the feasibility decision at one point (K, δ): scale, solve, map the
//! multipliers back to SI, check them rigorously against the printed Ω of (27).

use crate::certificate::Certificate;
use crate::check::{check_negative_definite, Check};
use crate::decision::{Decision, Feasibility, NotProvenReason};
use crate::decomposition::{Formulation, LmiSystem};
use crate::error::{AnalysisError, Result};
use crate::lemma2::Lemma2;
use crate::omega::{omega, omega_size};
use crate::omega_corrected::{omega_corrected, omega_corrected_size, CorrectedData};
use crate::sdp::{prove_dual_bound, DualBoundFailure, SdpOutcome, SdpProblem, SdpSettings, Var};
use crate::theorem::Theorem;
use crate::units::Units;

pub use crate::lmi_data::LmiData;

/// Checks a certificate rigorously against the LMI of the theorem it names (SI data, ball
/// arithmetic): the printed Ω of (27), or Ω′ of (T′7) assembled literally on the
/// certificate's `[τ_lo, τ_hi]`. Proven when µ > 0 and the matrix is ≺ 0 with all rounding
/// accounted for. `with_margin` adds the eigenvalue-based margin report (O(n³) more work).
pub fn certify(cert: &Certificate, with_margin: bool) -> Result<Check> {
    cert.validate()?;
    let formation = cert.formation()?;
    let lemma2 = Lemma2::new(&formation, cert.h)?;
    let matrix = match cert.theorem {
        Theorem::Paper => omega(&lemma2, cert.k, cert.beta, cert.delta, &cert.multipliers),
        Theorem::Corrected => {
            let d = CorrectedData { k: cert.k, beta: cert.beta, tau_lo: cert.tau_lo, tau_hi: cert.tau_hi };
            omega_corrected(&lemma2, &formation, d, &cert.multipliers)
        }
    };
    let check = check_negative_definite(&matrix, with_margin);
    Ok(Check { rigorous: check.rigorous && cert.multipliers.mu > 0.0, ..check })
}

/// One LMI solve at the data's (K, δ): nondimensionalise ([`Units`]), solve `formulation`
/// for the largest margin t, map (µ, µ_i, S_a) back to SI, and — when t > 0 — check the
/// certificate rigorously against the printed Ω: proven feasible only if that check passes.
/// When t* ≤ 0 (or the solver returned only a Farkas ray) the solver's multipliers are checked
/// instead as a dual bound ([`prove_dual_bound`], `docs/lmi-infeasibility.md`): proven
/// infeasible only if that bound proves D < 0. Otherwise not proven, with the reason.
pub fn decide(data: &LmiData, formulation: Formulation, settings: &SdpSettings) -> Result<Decision> {
    check_lmi_memory(data.formation.n(), formulation, data.theorem)?;
    let units = Units::natural(data);
    let system = LmiSystem::build(&units.scale(data)?, formulation)?;
    let sdp = system.to_sdp();
    let outcome = sdp.solve(settings);
    let status = outcome.status().to_string();
    let iterations = outcome.iterations().unwrap_or(0);
    if let SdpOutcome::Failed { reason } = &outcome {
        return Err(AnalysisError::Solver(reason.clone()));
    }
    let solver_margin = outcome.x().map_or(f64::NEG_INFINITY, |x| x[system.vars.margin.0]);
    let decided = |outcome| Ok(Decision { outcome, solver_margin, status: status.clone(), iterations });
    if let Some(x) = outcome.x().filter(|_| solver_margin > 0.0) {
        let certificate = Certificate::new(data, units.multipliers_to_si(&system.vars.multipliers(x)));
        let check = certify(&certificate, false)?;
        return decided(if check.rigorous {
            Feasibility::ProvenFeasible { certificate, check }
        } else {
            Feasibility::NotProven { why: NotProvenReason::CheckFailed { check } }
        });
    }
    decided(dual_outcome(&sdp, &outcome, Var(system.vars.margin.0)))
}

/// The dual bound of a solve that did not claim feasibility: proven infeasible, or not proven.
fn dual_outcome(sdp: &SdpProblem, outcome: &SdpOutcome, margin: Var) -> Feasibility {
    let Some(duals) = outcome.duals() else {
        return Feasibility::NotProven { why: NotProvenReason::NoSolution };
    };
    match prove_dual_bound(sdp, duals, margin) {
        Ok(bound) if bound.excludes_nonnegative_margin() => Feasibility::ProvenInfeasible { bound },
        Ok(bound) => Feasibility::NotProven {
            why: NotProvenReason::DualBoundNotProven {
                failure: DualBoundFailure::ConstantNotNegative { constant_upper: bound.constant_upper },
            },
        },
        Err(failure) => Feasibility::NotProven { why: NotProvenReason::DualBoundNotProven { failure } },
    }
}

/// An upper estimate, in bytes, of one decision: the solver's dense NT-scaling block of its
/// largest PSD cone (`(d(d+1)/2)²` f64 for a d × d cone: the literal matrix for
/// [`Formulation::Full`], the 2N × 2N Laplacian or 5N global block otherwise, plus its small
/// blocks), and the rigorous check's dense ball matrices (three n × n f64 copies of the
/// literal matrix of size n).
pub fn lmi_memory_estimate(n: usize, formulation: Formulation, theorem: Theorem) -> f64 {
    let nf = n as f64;
    let pairs = nf * (nf - 1.0);
    let literal = match theorem {
        Theorem::Paper => omega_size(n),
        Theorem::Corrected => omega_corrected_size(n),
    } as f64;
    let largest = match formulation {
        Formulation::Full => literal,
        Formulation::Unsplit => 5.0 * nf,
        Formulation::GlobalSplit | Formulation::Decomposed => 2.0 * nf,
    };
    let svec = |d: f64| d * (d + 1.0) / 2.0;
    let solver = 8.0 * (svec(largest).powi(2) + 4.0 * pairs * svec(5.0).powi(2));
    let check = 24.0 * literal * literal;
    solver + check
}

/// Refuses a decision whose [`lmi_memory_estimate`] exceeds the memory limit
/// (`PFC_MAX_MEMORY_MIB`, default 2048 MiB), before anything is allocated.
fn check_lmi_memory(n: usize, formulation: Formulation, theorem: Theorem) -> Result<()> {
    let limit = pfc_models::sim::memory_limit_mib();
    let mib = lmi_memory_estimate(n, formulation, theorem) / (1024.0 * 1024.0);
    if mib > limit as f64 {
        return Err(AnalysisError::TooLarge(format!(
            "N = {n} with the {} formulation needs about {mib:.0} MiB, above the limit of {limit} MiB; use the decomposed formulation, fewer agents, or raise the limit with the environment variable {}",
            formulation.name(),
            pfc_models::sim::MEMORY_LIMIT_ENV
        )));
    }
    Ok(())
}
