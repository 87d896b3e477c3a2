//! The simulated trials at a certified δ′_max, and the fuzzer on every certified interval.

use super::cases::CaseResult;
use super::BETA;
use crate::evidence::envelope::EnvelopeTrial;
use crate::evidence::fuzz::{self, Certified, FuzzOutcome, FuzzSettings, Judged, Property};
use crate::evidence::trials::{trial_kinds, Case, Start, TrialSetup};
use crate::verdict::{Counterexample, Tally};
use pfc_models::DelayBounds;

/// The trials at one certified interval: every delay kind of the budget from near the
/// formation and from the paper's random start, and the first half of them from the shrunken
/// shape; failed runs are kept as messages.
pub fn trials_at(case: &Case, bounds: DelayBounds, budget: usize, seed: u64) -> (Vec<EnvelopeTrial>, Vec<String>) {
    let (mut trials, mut failures) = (Vec::new(), Vec::new());
    for (start, count) in [(Start::NearFormation, budget), (Start::Shrunken, budget / 2), (Start::Paper, budget)] {
        let setup = TrialSetup::for_case(case, bounds, start);
        for (kind, s) in
            trial_kinds(bounds, case.dt, case.formation.pairs().len(), budget, seed).into_iter().take(count)
        {
            match setup.envelope_trial(&kind, s, BETA) {
                Ok((t, _, _)) => trials.push(t),
                Err(e) => failures.push(format!("{} trial ({}): {e}", start.label(), kind.label())),
            }
        }
    }
    (trials, failures)
}

/// One fuzzed interval: its name, the outcome, and the replay files of a counterexample.
pub type Fuzzed = (String, FuzzOutcome, Vec<(String, String)>);

/// The fuzzer (`fuzz --theorem corrected`) on every certified interval: proptest-generated
/// delay patterns, near-formation starts, Theorem 2′'s conclusion judged where Assumption 1′ held.
pub fn fuzz_cases(results: &[CaseResult], budget: u32) -> Vec<Fuzzed> {
    let mut out = Vec::new();
    for (r, (delta, tau_lo, _)) in results.iter().filter_map(|r| r.certified.value().map(|c| (r, c))) {
        let cert = Certified {
            formation: r.case.formation.clone(),
            gain: r.case.gain,
            beta: BETA,
            delta,
            gamma: 1.0,
            widen: 1.0,
            judged: Judged::Corrected { tau_lo },
        };
        let settings = FuzzSettings { budget, seed: 11, duration: 300.0, dt: r.case.dt, rate_tolerance: 0.0 };
        let outcome = fuzz::run(Property::Theorem2, &cert, &settings, &mut |_| {});
        let replay = outcome
            .counterexample()
            .map_or_else(Vec::new, |(case, _)| fuzz::replay_files(&cert, case, &settings, "theorem2-corrected-fuzz"));
        out.push((format!("{}, {}", r.case.name, r.placement.label()), outcome, replay));
    }
    out
}

/// The fuzzer's part of the verdict: a failed case refutes; unmeasured or aborted runs are doubts.
pub(super) fn fuzz_evidence(t: &mut Tally, fuzzed: &[Fuzzed]) {
    for (name, o, replay) in fuzzed.iter().filter(|(_, o, _)| o.failed()) {
        t.refute(Counterexample {
            description: format!(
                "the fuzzer found a case violating Theorem 2′'s conclusion on {name}: {}",
                o.message()
            ),
            scenario: replay.first().map(|(_, toml)| toml.clone()),
            replay: replay.get(1).cloned(),
            ..Counterexample::default()
        });
    }
    t.doubt_if(fuzzed.iter().any(|(_, o, _)| !o.unmeasured.is_empty() || o.aborted().is_some()), || {
        "fuzz runs could not be measured (see the fuzz table)".into()
    });
}
