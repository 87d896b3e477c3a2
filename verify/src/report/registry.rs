//! The registry of claim checkers: each with the ids of the claims it reports, the part of the
//! report they go in and its cost, in the order the report shows them; and the runner, which
//! runs them on every core, costliest first, with one [`SharedEvidence`] per run.

use crate::claims::{
    algorithms, assumption1, corollary1, cperp, designs, figures, fuzz, gamma0, lemma1, lemma2, limits, section6,
    theorem2, theorem2_corrected, theorem_l, theorem_local,
};
use crate::evidence::shared::SharedEvidence;
use crate::verdict::{ClaimReport, Profile};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Where a claim's section goes: the paper's own claims, in the paper's order, or what this
/// toolkit adds beside them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// A claim the paper makes.
    Paper,
    /// A result of this toolkit: a corrected theorem, limits, a new theorem.
    Toolkit,
}

impl Part {
    /// Both parts, in the report's order.
    pub const ALL: [Part; 2] = [Part::Paper, Part::Toolkit];

    /// The part's heading in the report.
    pub fn heading(self) -> &'static str {
        match self {
            Part::Paper => "The paper's claims",
            Part::Toolkit => "What the toolkit adds",
        }
    }

    /// What the part holds, in one sentence.
    pub fn intro(self) -> &'static str {
        match self {
            Part::Paper => {
                "In the paper's order: Assumption 1 and (8) (Section 3), Lemmas 1–2, Theorem 2 and Corollary 1 \
                 (Section 4), Algorithms 1–2 (Section 5), the designs, figures and runs of Section 6."
            }
            Part::Toolkit => "Results of this toolkit that the paper does not state: each with its own proof in docs/.",
        }
    }
}

/// One checker: its name (for progress lines), the ids of the claims it reports, the part
/// they go in, the check (given the run's shared evidence, which carries the profile), and
/// its measured cost in the full profile (seconds on one core, release build, 2026-12-23),
/// which only orders the work.
/// A new claim is one more entry.
pub struct Checker {
    /// The checker's name, as progress lines show it.
    pub name: &'static str,
    /// The ids of the claims it reports, in the report's order.
    pub claims: &'static [&'static str],
    /// The part of the report its claims go in.
    pub part: Part,
    /// The check.
    pub check: fn(&SharedEvidence) -> Vec<ClaimReport>,
    /// Its cost in the full profile (s on one core); orders the work only.
    pub cost: u32,
}

/// Every checker, in the report's order: the paper's claims in the paper's order, then the
/// toolkit's.
pub const CHECKERS: [Checker; 16] = [
    Checker {
        name: "Assumption 1",
        claims: &["assumption1"],
        part: Part::Paper,
        check: |e| vec![assumption1::check_assumption1(e.profile())],
        cost: 1,
    },
    Checker {
        name: "Lemma 1",
        claims: &["lemma1"],
        part: Part::Paper,
        check: |e| vec![lemma1::check(e.profile())],
        cost: 4,
    },
    Checker {
        name: "c⊥ sign of (8)",
        claims: &["cperp"],
        part: Part::Paper,
        check: |e| vec![cperp::check_perp_sign(e.profile())],
        cost: 2,
    },
    Checker {
        name: "Lemma 2",
        claims: &["lemma2"],
        part: Part::Paper,
        check: |e| vec![lemma2::check(e.profile())],
        cost: 5,
    },
    Checker {
        name: "Theorem 2",
        claims: &["theorem2"],
        part: Part::Paper,
        check: |e| vec![theorem2::check(e.profile())],
        cost: 55,
    },
    Checker {
        name: "fuzzing",
        claims: &["fuzz"],
        part: Part::Paper,
        check: |e| vec![fuzz::check(e.profile())],
        cost: 23,
    },
    Checker {
        name: "Corollary 1",
        claims: &["corollary1"],
        part: Part::Paper,
        check: |e| vec![corollary1::check(e.profile())],
        cost: 64,
    },
    Checker {
        name: "Algorithms 1-2 as printed",
        claims: &["algorithms"],
        part: Part::Paper,
        check: |e| vec![algorithms::check_algorithms(e.profile())],
        cost: 18,
    },
    Checker {
        name: "designed gains",
        claims: &["designs"],
        part: Part::Paper,
        check: |e| vec![designs::check_gains(e.profile())],
        cost: 38,
    },
    Checker {
        name: "Figs 2, 3, 6",
        claims: &["figures"],
        part: Part::Paper,
        check: |e| vec![figures::check_figures(e.profile())],
        cost: FIGURES_COST,
    },
    Checker {
        name: "γ = 0 claims of Example 1",
        claims: &["gamma0-unstable", "gamma0-slow"],
        part: Part::Paper,
        check: |e| gamma0::check_uncompensated(e.profile()),
        cost: 4,
    },
    Checker {
        name: "Section 6 runs",
        claims: &["section6"],
        part: Part::Paper,
        check: |e| vec![section6::check_examples(e.profile())],
        cost: 7,
    },
    Checker {
        name: "Theorem 2′ (corrected)",
        claims: &["theorem2-corrected"],
        part: Part::Toolkit,
        check: |e| vec![theorem2_corrected::check(e.profile())],
        cost: 108,
    },
    // limits computes the brackets it shares with Theorem L (the larger part of both); Theorem
    // L's cost is its own trials, so that it starts after limits and finds them computed
    Checker { name: "limits", claims: &["limits"], part: Part::Toolkit, check: |e| vec![limits::check(e)], cost: 100 },
    Checker {
        name: "Theorem L",
        claims: &["theorem-l"],
        part: Part::Toolkit,
        check: |e| vec![theorem_l::check(e)],
        cost: THEOREM_L_COST,
    },
    Checker {
        name: "Theorem N (local)",
        claims: &["theorem-n"],
        part: Part::Toolkit,
        check: |e| vec![theorem_local::check(e)],
        cost: THEOREM_N_COST,
    },
];

/// The figures checker's cost (s), the largest.
const FIGURES_COST: u32 = 133;

/// Theorem L's own cost (s): its trials, beyond the brackets it shares with limits.
const THEOREM_L_COST: u32 = 2;

/// Theorem N's own cost (s): its regions and runs, beyond the brackets it shares with limits;
/// below limits', so that it starts after limits and finds them computed.
const THEOREM_N_COST: u32 = 33;

/// The order in which the workers take the checkers: the costliest first (longest processing
/// time first), so that no long checker starts last and runs alone. The results keep the
/// list's order whatever the schedule.
pub fn start_order(checkers: &[Checker]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..checkers.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(checkers[i].cost));
    order
}

/// The id of every claim the report checks, in the report's order (`report --only` takes one).
pub fn claim_ids() -> Vec<&'static str> {
    CHECKERS.iter().flat_map(|c| c.claims.iter().copied()).collect()
}

/// The part claim `id` goes in (the paper's, for an id no checker reports).
pub fn part_of(id: &str) -> Part {
    CHECKERS.iter().find(|c| c.claims.contains(&id)).map_or(Part::Paper, |c| c.part)
}

/// What a run tells whoever watches it; every method does nothing unless overridden.
pub trait Progress: Sync {
    /// The run starts `checkers` checkers.
    fn begin(&self, _checkers: usize) {}
    /// Checker `name` started.
    fn started(&self, _name: &str) {}
    /// Checker `name` finished after `seconds`.
    fn finished(&self, _name: &str, _seconds: f64) {}
    /// Every checker finished.
    fn end(&self) {}
}

/// A run nobody watches.
pub struct Silent;

impl Progress for Silent {}

/// Runs every checker (see [`run_checkers`]) and settles the verdicts that rest on others.
pub fn run_all(profile: Profile, progress: &dyn Progress) -> Vec<ClaimReport> {
    let mut claims = run_checkers(&CHECKERS, profile, progress);
    crate::verdict::settle(&mut claims);
    claims
}

/// Runs only the checker that reports claim `id` and returns that claim's report; `None` for
/// an id no checker reports (see [`claim_ids`]).
pub fn run_one(id: &str, profile: Profile, progress: &dyn Progress) -> Option<ClaimReport> {
    let entry = CHECKERS.iter().find(|c| c.claims.contains(&id))?;
    run_checkers(std::slice::from_ref(entry), profile, progress).into_iter().find(|r| r.id == id)
}

/// Runs `checkers` on as many threads as the machine has cores, costliest first (each checker
/// is deterministic and single-threaded, and the results keep the list's order), with one
/// [`SharedEvidence`] for the whole run.
pub fn run_checkers(checkers: &[Checker], profile: Profile, progress: &dyn Progress) -> Vec<ClaimReport> {
    let shared = SharedEvidence::new(profile);
    progress.begin(checkers.len());
    let order = start_order(checkers);
    let next = AtomicUsize::new(0);
    let results: Vec<Mutex<Vec<ClaimReport>>> = checkers.iter().map(|_| Mutex::new(Vec::new())).collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(checkers.len());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                while let Some(&i) = order.get(next.fetch_add(1, Ordering::SeqCst)) {
                    let Checker { name, check, .. } = &checkers[i];
                    progress.started(name);
                    let start = std::time::Instant::now();
                    let reports = check(&shared);
                    progress.finished(name, start.elapsed().as_secs_f64());
                    *results[i].lock().expect("no checker panics while holding the lock") = reports;
                }
            });
        }
    });
    progress.end();
    results.into_iter().flat_map(|m| m.into_inner().expect("not poisoned")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    #[test]
    fn the_registry_lists_every_claim_id_once_with_theorem_l_right_after_limits() {
        let ids = claim_ids();
        let unique: BTreeSet<&str> = ids.iter().copied().collect();
        assert_eq!(unique.len(), ids.len(), "an id listed twice: {ids:?}");
        assert!(CHECKERS.iter().all(|c| !c.claims.is_empty()), "a checker that reports no claim");
        let at = |id: &str| ids.iter().position(|&i| i == id).unwrap_or_else(|| panic!("{id} not listed"));
        assert_eq!(at("theorem-l"), at("limits") + 1, "the report's order: Theorem L right after limits");
        assert_eq!(at("theorem-n"), at("theorem-l") + 1);
        let limits = CHECKERS.iter().find(|c| c.claims == ["limits"]).expect("limits is a checker of its own");
        let theorem_l = CHECKERS.iter().find(|c| c.claims == ["theorem-l"]).expect("Theorem L is a checker of its own");
        let theorem_n = CHECKERS.iter().find(|c| c.claims == ["theorem-n"]).expect("Theorem N is a checker of its own");
        for reader in [theorem_l, theorem_n] {
            assert!(
                reader.cost < limits.cost,
                "{} starts after limits, which computes their shared brackets",
                reader.name
            );
        }
        assert_eq!(part_of("theorem-l"), Part::Toolkit);
        assert_eq!(part_of("lemma1"), Part::Paper);
    }

    #[test]
    fn checkers_start_costliest_first_and_each_exactly_once() {
        let order = start_order(&CHECKERS);
        let mut seen = order.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..CHECKERS.len()).collect::<Vec<_>>());
        assert_eq!(CHECKERS[order[0]].name, "Figs 2, 3, 6");
        assert!(order.windows(2).all(|w| CHECKERS[w[0]].cost >= CHECKERS[w[1]].cost));
    }

    static SEEN: Mutex<Vec<usize>> = Mutex::new(Vec::new());

    fn record(e: &SharedEvidence, id: &'static str) -> Vec<ClaimReport> {
        SEEN.lock().unwrap().push(e as *const SharedEvidence as usize);
        vec![ClaimReport::new(id, id, "")]
    }

    /// Every checker of one run reads the same shared evidence, and the results keep the
    /// list's order whatever the schedule (the cheap one is listed first and starts last).
    #[test]
    fn one_run_hands_every_checker_the_same_shared_evidence_and_keeps_the_list_order() {
        let checkers = [
            Checker { name: "a", claims: &["a"], part: Part::Paper, check: |e| record(e, "a"), cost: 1 },
            Checker { name: "b", claims: &["b"], part: Part::Toolkit, check: |e| record(e, "b"), cost: 9 },
        ];
        let claims = run_checkers(&checkers, Profile::Quick, &Silent);
        assert_eq!(claims.iter().map(|c| c.id.as_str()).collect::<Vec<_>>(), ["a", "b"]);
        let seen = SEEN.lock().unwrap();
        assert_eq!(seen.len(), 2);
        assert_eq!(seen[0], seen[1], "one SharedEvidence per run");
    }
}
