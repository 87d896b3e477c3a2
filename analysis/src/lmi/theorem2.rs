//! Theorem 2's data and the feasibility decision at one point (K, δ): scale, solve, map the
//! multipliers back to SI, check them rigorously against the printed Ω of (27).

use crate::error::{AnalysisError, Result};
use crate::lmi::certificate::Certificate;
use crate::lmi::decision::{Decision, Feasibility, NotProvenReason};
use crate::lmi::decomposition::{Formulation, LmiSystem};
use crate::lmi::lemma2::Lemma2;
use crate::lmi::omega::omega;
use crate::lmi::omega_corrected::{omega_corrected, CorrectedData};
use crate::lmi::theorem::Theorem;
use crate::lmi::units::Units;
use crate::rigorous::check::{check_negative_definite, Check};
use crate::sdp::{prove_dual_bound, DualBoundFailure, SdpOutcome, SdpProblem, SdpSettings, Var};
use pfc_models::error::num;

pub use crate::lmi::lmi_data::LmiData;

/// Checks a certificate rigorously against the LMI of the theorem it names (SI data, ball
/// arithmetic): the printed Ω of (27), or Ω′ of (T′7) assembled literally on the
/// certificate's `[τ_lo, τ_hi]`. Proven when µ > 0 and the matrix is ≺ 0 with all rounding
/// accounted for. `with_margin` adds the eigenvalue-based margin report (O(n³) more work).
pub fn certify(cert: &Certificate, with_margin: bool) -> Result<Check> {
    check_certify_memory(cert.n, cert.theorem)?;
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
    if matrix.mid.iter().chain(matrix.rad.iter()).any(|x| !x.is_finite()) {
        return Err(out_of_range(&cert.data()?, "the literal matrix has entries that overflow"));
    }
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
    let scaled = units.scale(data).map_err(|e| out_of_range(data, &e.to_string()))?;
    let system = LmiSystem::build(&scaled, formulation)?;
    let sdp = system.to_sdp();
    if let Err(e) = sdp.validate() {
        return Err(out_of_range(data, &e.to_string()));
    }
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

/// The data's dimensionless numbers, each with the inputs it comes from: the LMI is formed in
/// units of the loop's time constant 1/(NK), so its coefficients hold powers of `N·K·τ_hi`,
/// `e^(2βτ_hi)` and `β/(NK)`, and overflow when one of them is far from 1.
fn dimensionless(data: &LmiData) -> [(&'static str, f64, &'static str); 3] {
    let nk = data.formation.n() as f64 * data.k;
    [
        ("N·K·tau_hi", nk * data.tau_hi(), "--gain and the delays: --tau-lo, --tau-mean, --tau-hi or the δ searched"),
        ("beta·tau_hi", data.beta * data.tau_hi(), "--beta and the delays"),
        ("beta/(N·K)", data.beta / nk, "--beta and --gain"),
    ]
}

/// The error of an LMI that cannot be formed in floating point (`detail`: what overflowed):
/// it names the dimensionless numbers and the inputs (command-line flags) they come from.
fn out_of_range(data: &LmiData, detail: &str) -> AnalysisError {
    let groups: Vec<String> =
        dimensionless(data).iter().map(|(name, value, from)| format!("{name} = {} ({from})", num(*value))).collect();
    AnalysisError::OutOfRange(format!(
        "the LMI at K = {} 1/s, beta = {} 1/s on the delays [{}, {}] s cannot be formed in floating point ({detail}); \
         its dimensionless numbers are {}: bring the extreme one nearer 1 (beta·tau_hi below about 300)",
        num(data.k),
        num(data.beta),
        num(data.tau_lo),
        num(data.tau_hi()),
        groups.join(", ")
    ))
}

/// The bytes the rigorous check of one certificate of N agents holds: the literal matrix (of
/// the theorem's size n) in dense ball arithmetic, three n × n f64 copies (midpoints, radii,
/// the Cholesky factor).
pub fn check_memory_estimate(n: usize, theorem: Theorem) -> f64 {
    let literal = literal_size(n, theorem);
    24.0 * literal * literal
}

/// The size of the theorem's literal matrix, Ω of (27) or Ω′ of (T′7), for N agents:
/// [`crate::lmi::omega::omega_size`] and [`crate::lmi::omega_corrected::omega_corrected_size`] in f64,
/// so that an absurd N (from the command line) cannot overflow.
fn literal_size(n: usize, theorem: Theorem) -> f64 {
    let nf = n as f64;
    match theorem {
        Theorem::Paper => 6.0 * nf * (nf - 1.0) + 3.0 * nf,
        Theorem::Corrected => 8.0 * nf * (nf - 1.0) + 2.0 * nf,
    }
}

/// An upper estimate, in bytes, of one decision: the solver's dense NT-scaling block of its
/// largest PSD cone (`(d(d+1)/2)²` f64 for a d × d cone: the literal matrix for
/// [`Formulation::Full`], the 2N × 2N Laplacian or 5N global block otherwise, plus its small
/// blocks), and the rigorous check ([`check_memory_estimate`]).
pub fn lmi_memory_estimate(n: usize, formulation: Formulation, theorem: Theorem) -> f64 {
    let nf = n as f64;
    let pairs = nf * (nf - 1.0);
    let largest = match formulation {
        Formulation::Full => literal_size(n, theorem),
        Formulation::Unsplit => 5.0 * nf,
        Formulation::GlobalSplit | Formulation::Decomposed => 2.0 * nf,
    };
    let svec = |d: f64| d * (d + 1.0) / 2.0;
    let solver = 8.0 * (svec(largest).powi(2) + 4.0 * pairs * svec(5.0).powi(2));
    solver + check_memory_estimate(n, theorem)
}

/// The largest N ≥ 2 whose `estimate` fits the memory limit (1 when not even N = 2 does); the
/// estimates grow with N.
fn largest_n(estimate: impl Fn(usize) -> f64) -> Result<usize> {
    let limit = pfc_models::sim::memory_limit_mib()? as f64 * 1024.0 * 1024.0;
    let (mut fits, mut too_large) = (1usize, 1usize << 20);
    while too_large - fits > 1 {
        let mid = fits + (too_large - fits) / 2;
        if estimate(mid) <= limit {
            fits = mid;
        } else {
            too_large = mid;
        }
    }
    Ok(fits)
}

/// Refuses, from N alone and before anything is built, a decision whose
/// [`lmi_memory_estimate`] exceeds the memory limit (`PFC_MAX_MEMORY_MIB`, default 2048 MiB);
/// the message says up to which N the limit suffices, and suggests the decomposed
/// formulation only where it would fit.
pub fn check_lmi_memory(n: usize, formulation: Formulation, theorem: Theorem) -> Result<()> {
    let estimate = lmi_memory_estimate(n, formulation, theorem);
    let largest = largest_n(|m| lmi_memory_estimate(m, Formulation::Decomposed, theorem))?;
    let remedy = match formulation {
        Formulation::Decomposed => format!(
            "at this limit the {theorem} theorem's LMI can be solved and checked up to N = {largest} agents; use fewer agents"
        ),
        _ if largest >= n => "use the decomposed formulation (it fits), or fewer agents".to_string(),
        _ => format!(
            "at this limit the {theorem} theorem's LMI can be solved and checked up to N = {largest} agents, \
             with the decomposed formulation; use fewer agents"
        ),
    };
    let what = format!(
        "an LMI of N = {n} agents in the {} formulation (its solver and the rigorous check of the literal matrix)",
        formulation.name()
    );
    Ok(pfc_models::sim::check_memory(estimate, &what, &remedy)?)
}

/// Refuses, from N alone, the rigorous check of a certificate whose
/// [`check_memory_estimate`] exceeds the memory limit.
pub fn check_certify_memory(n: usize, theorem: Theorem) -> Result<()> {
    let largest = largest_n(|m| check_memory_estimate(m, theorem))?;
    Ok(pfc_models::sim::check_memory(
        check_memory_estimate(n, theorem),
        &format!("checking a certificate of N = {n} agents (the literal matrix in ball arithmetic)"),
        &format!("at this limit certificates of the {theorem} theorem up to N = {largest} agents can be checked"),
    )?)
}

/// The largest certificate file `certify` reads, in bytes: what a certificate of the largest N
/// whose check fits the memory limit takes, at 64 bytes per number (pretty-printed, 17
/// significant digits), and 4 KiB for the rest. Also returns that N.
pub fn certificate_file_cap() -> Result<(u64, usize)> {
    let mut cap = (0u64, 0usize);
    for theorem in [Theorem::Paper, Theorem::Corrected] {
        let n = largest_n(|m| check_memory_estimate(m, theorem))?;
        let matrices = match theorem {
            Theorem::Paper => 1,
            Theorem::Corrected => 2,
        } * n
            * (n - 1);
        let numbers = 8 + 2 * n + (n - 1) + 4 * matrices;
        cap = cap.max(((64 * numbers + 4096) as u64, n));
    }
    Ok(cap)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literal_sizes_in_f64_are_the_sizes_of_the_matrices() {
        for n in 2..40 {
            assert_eq!(literal_size(n, Theorem::Paper), crate::lmi::omega::omega_size(n) as f64);
            assert_eq!(
                literal_size(n, Theorem::Corrected),
                crate::lmi::omega_corrected::omega_corrected_size(n) as f64
            );
        }
        assert!(literal_size(usize::MAX, Theorem::Corrected).is_finite(), "no overflow at absurd N");
    }
}
