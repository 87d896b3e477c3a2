//! Request validation: every check of a command's flags that needs no computation, run before
//! the work so that a refusal is immediate (exit 2) and names the flag and the limit. A flag
//! that the chosen theorem or property does not use is refused naming the theorem, never
//! accepted and ignored.

use crate::args::{DesignArgs, FuzzArgs, RateArgs};
use crate::error::CliError;
use pfc_models::error::num;

/// The smallest β Theorem L's search is run at (1/s). It certifies 76–77 s at β = 1e-9 … 1e-5
/// (N = 4, K = 5e-3, τ_lo = 0) but nothing at β = 1e-308, a numerical failure that would read as
/// a result; a certificate at a larger β bounds the decay at every smaller rate too.
pub const LINEARISED_MIN_BETA: f64 = 1e-9;

/// A positive, finite value of `flag`, in `unit`.
pub fn positive(flag: &str, what: &str, v: f64, unit: &str) -> Result<(), CliError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(CliError::Usage(format!("{what} ({flag}) must be a finite number > 0 [{unit}], got {}", num(v))))
    }
}

/// A finite value ≥ 0 of `flag`.
fn non_negative(flag: &str, what: &str, v: f64) -> Result<(), CliError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(CliError::Usage(format!("{what} ({flag}) must be a finite number ≥ 0 [s], got {}", num(v))))
    }
}

/// Refuses `flag` when it was given: `theorem` does not use it.
fn unused(given: bool, flag: &str, theorem: &str, why: &str) -> Result<(), CliError> {
    if given {
        return Err(CliError::Usage(format!("{flag} is not used by {theorem} ({why}): leave it out")));
    }
    Ok(())
}

const THEOREM_L: &str = "--theorem linearised or local (Theorem L, on which Theorem N rests)";

/// β of Theorem L: finite, positive and at least [`LINEARISED_MIN_BETA`].
fn linearised_beta(beta: f64) -> Result<(), CliError> {
    positive("--beta", "the decay rate β", beta, "1/s")?;
    if beta < LINEARISED_MIN_BETA {
        return Err(CliError::Usage(format!(
            "the decay rate β (--beta) = {} 1/s is below {} 1/s, the smallest at which {THEOREM_L} is run (far below it the search fails numerically: at β = 1e-308 it certified nothing, which is not a result); a certificate at β = 1e-9 bounds the decay at every smaller rate too",
            num(beta),
            num(LINEARISED_MIN_BETA)
        )));
    }
    Ok(())
}

/// `max-delay` / `synthesize --theorem linearised`: no `--h`, `--formulation` or
/// `--algorithm` (Theorem L has no H and no LMI); a valid β, gain and placement.
pub fn linearised_design(args: &DesignArgs, gain: Option<f64>) -> Result<(), CliError> {
    unused(args.h.is_some(), "--h", THEOREM_L, "it has no Assumption 1 and no H: it is about the linearised loop")?;
    unused(args.lmi.formulation.is_some(), "--formulation", THEOREM_L, "it solves no LMI")?;
    unused(args.algorithm.is_some(), "--algorithm", THEOREM_L, "its search is its own, not Algorithms 1–2")?;
    linearised_beta(args.beta)?;
    if let Some(k) = gain {
        positive("--gain", "the gain K", k, "1/s")?;
    }
    match (args.tau_mean, args.tau_lo) {
        (Some(t), _) => positive("--tau-mean", "the mean delay τ̄", t, "s"),
        (None, Some(a)) => non_negative("--tau-lo", "the lower delay bound τ_lo", a),
        (None, None) => Err(CliError::Usage(
            "--theorem linearised needs where the delays lie: give --tau-mean T or --tau-lo A".into(),
        )),
    }
}

/// `max-rate --theorem linearised`: no `--h`, `--formulation` or `--rate-tolerance` (its own
/// bisection of β has a fixed tolerance); a valid gain and an interval of positive width.
pub fn linearised_rate(args: &RateArgs) -> Result<(), CliError> {
    unused(args.h.is_some(), "--h", THEOREM_L, "it has no Assumption 1 and no H: it is about the linearised loop")?;
    unused(args.lmi.formulation.is_some(), "--formulation", THEOREM_L, "it solves no LMI")?;
    unused(args.rate_tolerance.is_some(), "--rate-tolerance", THEOREM_L, "its bisection of β stops at 2 %")?;
    positive("--gain", "the gain K", args.gain, "1/s")?;
    delay_interval(args.tau_lo, args.tau_hi)
}

/// A delay interval `[lo, hi]` of positive width.
pub fn delay_interval(lo: f64, hi: f64) -> Result<(), CliError> {
    non_negative("--tau-lo", "the lower delay bound τ_lo", lo)?;
    if !(hi.is_finite() && hi > lo) {
        return Err(CliError::Usage(format!(
            "the upper delay bound τ_hi (--tau-hi) must be a finite number above τ_lo = {} s, got {} (an interval of zero width certifies nothing)",
            num(lo),
            num(hi)
        )));
    }
    Ok(())
}

/// The widest `fuzz --widen` (a planted error draws delays from an interval this many times
/// wider than δ; beyond it the cases' runs would be of astronomical length).
pub const MAX_WIDEN: f64 = 1000.0;

/// `fuzz`: a positive, finite `--dt`, a `--widen` in [1, [`MAX_WIDEN`]], and no `--theorem
/// linearised` for a property that judges no theorem.
pub fn fuzz(a: &FuzzArgs, property: pfc_verify::evidence::fuzz::Property) -> Result<(), CliError> {
    positive("--dt", "the simulation step dt", a.dt, "s")?;
    if !(a.widen.is_finite() && (1.0..=MAX_WIDEN).contains(&a.widen)) {
        return Err(CliError::Usage(format!(
            "--widen must be a number in [1, {}] (delays drawn from an interval that many times wider than δ), got {}",
            num(MAX_WIDEN),
            num(a.widen)
        )));
    }
    let judges_a_theorem = property == pfc_verify::evidence::fuzz::Property::Theorem2;
    if judges_a_theorem && a.theorem.lmi().is_none() {
        linearised_beta(a.beta)?;
    }
    if !judges_a_theorem && a.theorem.lmi().is_none() {
        return Err(CliError::Usage(format!(
            "--theorem linearised (Theorem L) is not used by the property `{}`: it compares trajectories under different frames and judges no theorem; leave --theorem out",
            a.property
        )));
    }
    Ok(())
}

/// What a passing fuzz run of `cases` random cases can and cannot find: a failure that at
/// least about 3/cases of random cases show would have been seen with 95 % probability (the
/// rule of three); rarer failures can go unseen.
pub fn coverage_text(cases: u32) -> String {
    let share = 3.0 / f64::from(cases.max(1));
    if share >= 1.0 {
        return format!(
            "{cases} random cases find only a failure that nearly every case shows; a failure that needs a particular delay pattern (a planted error such as --widen 2 or --gamma 0 often does) can go unseen: raise --budget"
        );
    }
    format!(
        "{cases} random cases find (with 95 % probability) a failure that at least {}% of cases show; rarer failures, such as a planted error that needs a particular delay pattern, can go unseen{}",
        num(100.0 * share),
        if cases < 100 { ": raise --budget" } else { "" }
    )
}
