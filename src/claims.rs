//! The list of claim checkers the report runs, in the order the report shows them.

use indicatif::{ProgressBar, ProgressStyle};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use pfc_verify::{conventions, corollary1, design, fuzz, lemma1, lemma2, section6, theorem2, ClaimReport, Profile};

type Checker = fn(Profile) -> Vec<ClaimReport>;

const CHECKERS: [(&str, Checker); 12] = [
    ("Lemma 1", |p| vec![lemma1::check(p)]),
    ("Lemma 2", |p| vec![lemma2::check(p)]),
    ("Theorem 2", |p| vec![theorem2::check(p)]),
    ("Corollary 1", |p| vec![corollary1::check(p)]),
    ("fuzzing", |p| vec![fuzz::check(p)]),
    ("designed gains", |p| vec![design::check_gains(p)]),
    ("Algorithms 1-2 as printed", |p| vec![design::check_algorithms(p)]),
    ("Figs 2, 3, 6", |p| vec![design::check_figures(p)]),
    ("c⊥ sign of (8)", |p| vec![conventions::check_perp_sign(p)]),
    ("Assumption 1", |p| vec![conventions::check_assumption1(p)]),
    ("γ = 0 claims of Example 1", section6::check_uncompensated),
    ("Section 6 runs", |p| vec![section6::check_examples(p)]),
];

/// Runs every checker, on as many threads as the machine has cores (each checker is
/// deterministic and single-threaded, and the results keep the list's order); shows a
/// progress bar on stderr when `progress`.
pub fn run_all(profile: Profile, progress: bool) -> Vec<ClaimReport> {
    let bar = if progress { ProgressBar::new(CHECKERS.len() as u64) } else { ProgressBar::hidden() };
    bar.set_style(ProgressStyle::with_template("{bar:30} {pos}/{len} checkers done, running {msg}").expect("valid template"));
    let next = AtomicUsize::new(0);
    let results: Vec<Mutex<Vec<ClaimReport>>> = CHECKERS.iter().map(|_| Mutex::new(Vec::new())).collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(CHECKERS.len());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some((name, check)) = CHECKERS.get(i) else { break };
                bar.set_message(*name);
                let reports = check(profile);
                *results[i].lock().expect("no checker panics while holding the lock") = reports;
                bar.inc(1);
            });
        }
    });
    bar.finish_and_clear();
    results.into_iter().flat_map(|m| m.into_inner().expect("not poisoned")).collect()
}

/// What the reader needs before the claims: the modelling choices.
pub fn preamble() -> String {
    "## Modelling choices\n\n\
     - Simulation: fixed step, zero-order-hold inputs; delayed positions by linear interpolation and the integrals \
       of (6) from input prefix sums, both exact for the simulated trajectory.\n\
     - Initial history (the paper leaves it open): q(s) = q(0), u(s) = 0 for s < 0.\n\
     - Sign of c⊥ in (8): simulations use the corrected c⊥ = [−c^y, c^x] (see the c⊥ section); the LMI does not \
       depend on it.\n\
     - H of Assumption 1 (never given in the paper): H = Σ_j Σ_i ‖c_ji‖² unless stated; sensitivity to smaller H is \
       reported.\n\
     - Example 2's shape is the toolkit's own (two hexagons of radii 3 m and 6 m), the paper's being only drawn.\n\
     - Delay patterns of Section 6: uniform random, piecewise constant with a 1 s dwell, seeded.\n\n"
        .to_string()
}
