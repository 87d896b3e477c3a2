//! Theorem 2′ (`docs/theorem2-corrected.md`) checked like the paper's Theorem 2, by routes
//! independent of the LMI that certifies it:
//!
//! 1. its conclusion `J(t) ≤ e^{−2βt} J(0)` on every simulated trial at the certified δ′_max
//!    where Assumption 1′ holds along the run (random, one-step and slow square waves, constant
//!    delays at either bound, the greedy adversary; from near the formation and from the
//!    paper's random start);
//! 2. the characteristic roots of the loop with every delay equal and constant, τ on a grid of
//!    the certified interval: all must lie left of −β, so δ′_max must not exceed the
//!    constant-delay ceiling (reported beside it, as a ratio);
//! 3. Lemma 2′'s ρ bound `‖ρ_i‖ ≤ ‖v^τ_i − v‖` at every step of every trial where
//!    Assumption 1′ holds at that step, with ρ_i from the controller's own α^τ_i;
//! 4. the weighted gain of Lemma 1's operator against g_ω(β).

mod cases;
mod coverage;
mod designs;
mod lemmas;
mod tables;
mod trials;

pub use cases::{
    cases, certified, check_case, constant_delay_ceiling, placements, slowest_constant_rate, CaseResult, Placement,
};
pub use coverage::{section6_coverage, RunCoverage};
pub use designs::{corrected_designs, CorrectedDesign};
pub use lemmas::{lemma2_counterexample, weighted_lemma1, Lemma2Replay};
pub use trials::{fuzz_cases, trials_at, Fuzzed};

use crate::error::Result;
use crate::evidence::envelope::EnvelopeTrial;
use crate::evidence::obstruction::{pattern_text, proof_text};
use crate::paper;
use crate::verdict::{ClaimReport, Counterexample, Profile, Tally, Verdict};
use cases::{check_case_with, paper_delta};
use lemmas::lemma2_evidence;
use pfc_analysis::lmi::region::{default_h, Region};
use pfc_analysis::Theorem;
use tables::{add_coverage, add_designs, add_fuzz, add_lemma2_counterexample, report};
use trials::fuzz_evidence;

/// Decay rate of every case.
pub const BETA: f64 = paper::EXAMPLE1_BETA;
/// A constant-delay root counts as right of −β only beyond this relative slack (Newton's tolerance).
const ROOT_SLACK: f64 = 1e-6;

/// Everything Theorem 2′'s verdict rests on.
#[derive(Debug, Clone)]
pub struct CorrectedEvidence {
    /// Each (case, placement): the certified interval, its constant-delay roots and trials.
    pub results: Vec<CaseResult>,
    /// The fuzzer on every certified interval.
    pub fuzzed: Vec<Fuzzed>,
    /// Lemma 2′'s ρ bound on the committed Lemma-2 counterexample.
    pub lemma2: Result<Lemma2Replay>,
    /// The corrected designs.
    pub designs: Vec<CorrectedDesign>,
    /// The β certified for each of Section 6's runs.
    pub coverage: Vec<RunCoverage>,
}

/// The verdict, decided once from all the evidence ([`Tally`]): refuted by a trial where
/// Assumption 1′ held and J left its envelope, a constant-delay root right of −β inside a
/// certified interval, a fuzzed counterexample, or Lemma 2′'s ρ bound failing on the Lemma-2
/// counterexample, whatever failed beside it; else inconclusive on any failed search,
/// simulation, fuzz run, design or replay, with no certified interval, or when fewer than half
/// the trials satisfy Assumption 1′; else verified.
pub fn verdict(e: &CorrectedEvidence) -> Verdict {
    let mut t = Tally::new();
    cases_evidence(&mut t, &e.results);
    fuzz_evidence(&mut t, &e.fuzzed);
    lemma2_evidence(&mut t, &e.lemma2);
    t.doubt_if(e.designs.iter().any(|d| d.design.is_err()), || {
        "a corrected synthesis failed (see the design table)".into()
    });
    t.doubt_if(e.coverage.iter().any(|r| r.beta_max.is_err()), || {
        "a max-rate search failed (see the Section-6 table)".into()
    });
    t.decide()
}

/// The cases' part of the verdict: refutations by a root or a trial, doubts from failures,
/// missing trials, Assumption 1′ and the ceiling.
fn cases_evidence(t: &mut Tally, results: &[CaseResult]) {
    for r in results {
        if let (Some((delta, lo, hi)), Some((rate, tau))) = (r.certified.value(), r.constant) {
            if rate < BETA * (1.0 - ROOT_SLACK) {
                t.refute(Counterexample {
                    description: format!(
                        "{} at {}: δ′_max = {delta:.4} s certified on [{lo:.4}, {hi:.4}] s, yet with every delay constant at τ = {tau:.4} s the loop's rightmost root has real part {:.4e} > −β",
                        r.case.name, r.placement.label(), -rate
                    ),
                    ..Counterexample::default()
                });
            }
        }
        if let (Some((delta, lo, hi)), Some(o)) = (r.certified.value(), &r.obstruction) {
            t.refute(Counterexample {
                description: format!(
                    "{} at {}: δ′_max = {delta:.4} s certified on [{lo:.4}, {hi:.4}] s, yet the linearised loop with {} has an enclosed root at {:.4e} {:+.4e}i right of −β (docs/limits.md, Theorem U; {})",
                    r.case.name, r.placement.label(), pattern_text(&o.pattern), o.root().re, o.root().im, proof_text(&o.proof)
                ),
                ..Counterexample::default()
            });
        }
        let region = Region::of(&r.case.formation, default_h(&r.case.formation, Theorem::Corrected));
        if let Some(tr) = r.trials.iter().find(|t| region.contains(t.j0) && t.assumption_failed_at.is_some()) {
            t.refute(Counterexample {
                description: format!(
                    "{} at {}: trial {} from the {} (seed {}) starts inside the region (J(0) = {:.4} < {:.4}) yet leaves Assumption 1′ at t = {:.1} s, against Corollary 2′",
                    r.case.name, r.placement.label(), tr.kind.label(), tr.start.label(), tr.seed, tr.j0,
                    region.j0_below.unwrap_or(f64::NAN), tr.assumption_failed_at.unwrap_or(f64::NAN)
                ),
                ..Counterexample::default()
            });
        }
        if let Some(tr) = r.trials.iter().find(|t| t.refutes()) {
            t.refute(Counterexample {
                description: format!(
                    "{} at {}: trial {} from the {} (seed {}) has max J(t)e^(2βt)/J(0) = {:.4} > 1 before Assumption 1′ first failed (min ratio {:.4}); replay with `cargo test -p pfc-verify --test suite theorem2_corrected`",
                    r.case.name, r.placement.label(), tr.kind.label(), tr.start.label(), tr.seed, tr.envelope_while_assumed, tr.assumption
                ),
                ..Counterexample::default()
            });
        }
    }
    let failures: usize = results.iter().map(|r| r.failures.len()).sum();
    t.doubt_if(failures > 0, || format!("{failures} searches or simulations failed (listed in the section)"));
    let trials: Vec<&EnvelopeTrial> = results.iter().flat_map(|r| &r.trials).collect();
    let holding = trials.iter().filter(|t| t.assumption_holds()).count();
    if trials.is_empty() {
        t.doubt("Theorem 2′ certified no interval in any case: nothing to test");
    } else if 2 * holding < trials.len() {
        t.doubt(format!("Assumption 1′ held along only {holding} of {} trials: too few to confirm", trials.len()));
    }
    let above = results
        .iter()
        .find(|r| matches!((r.certified.value(), &r.ceiling), (Some((d, _, _)), Ok(Some(c))) if d > c * 1.005));
    if let Some(r) = above {
        t.doubt(format!(
            "{} at {}: δ′_max exceeds the equal-constant-delay bound on the grid",
            r.case.name,
            r.placement.label()
        ));
    }
    let unordered =
        results.iter().find(|r| matches!((r.certified.value(), r.upper), (Some((d, _, _)), Some(u)) if d > u));
    if let Some(r) = unordered {
        t.doubt(format!(
            "{} at {}: δ′_max lies above the proven upper end: the bracket's sides are out of order",
            r.case.name,
            r.placement.label()
        ));
    }
}

/// The claim, checked.
pub fn check(profile: Profile) -> ClaimReport {
    let budget = profile.pick(9, 9);
    let mut results = Vec::new();
    for case in cases(profile) {
        let paper = paper_delta(&case);
        for placement in placements(profile) {
            results.push(check_case_with(&case, placement, budget, 7, &paper));
        }
    }
    let evidence = CorrectedEvidence {
        coverage: section6_coverage(profile),
        designs: corrected_designs(profile),
        fuzzed: fuzz_cases(&results, profile.pick(8, 32)),
        lemma2: lemma2_counterexample(),
        results,
    };
    let mut c = report(profile, &evidence.results);
    add_fuzz(&mut c, &evidence.fuzzed);
    add_lemma2_counterexample(&mut c, &evidence.lemma2);
    add_designs(&mut c, &evidence.designs);
    add_coverage(&mut c, &evidence.coverage);
    c.verdict = verdict(&evidence);
    c
}
