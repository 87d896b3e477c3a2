//! The list of claim checkers the report runs, in the order the report shows them.

use indicatif::{ProgressBar, ProgressStyle};
use pfc_verify::{conventions, corollary1, fuzz, lemma1, lemma2, section6, theorem2, ClaimReport, Profile};

type Checker = fn(Profile) -> Vec<ClaimReport>;

const CHECKERS: [(&str, Checker); 9] = [
    ("Lemma 1", |p| vec![lemma1::check(p)]),
    ("Lemma 2", |p| vec![lemma2::check(p)]),
    ("Theorem 2", |p| vec![theorem2::check(p)]),
    ("Corollary 1", |p| vec![corollary1::check(p)]),
    ("fuzzing", |p| vec![fuzz::check(p)]),
    ("c⊥ sign of (8)", |p| vec![conventions::check_perp_sign(p)]),
    ("Assumption 1", |p| vec![conventions::check_assumption1(p)]),
    ("γ = 0 claims of Example 1", section6::check_uncompensated),
    ("Section 6 runs", |p| vec![section6::check_examples(p)]),
];

/// Runs every checker; shows a progress bar on stderr when `progress`.
pub fn run_all(profile: Profile, progress: bool) -> Vec<ClaimReport> {
    let bar = if progress { ProgressBar::new(CHECKERS.len() as u64) } else { ProgressBar::hidden() };
    bar.set_style(ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}").expect("valid template"));
    let out = CHECKERS
        .iter()
        .flat_map(|(name, check)| {
            bar.set_message(*name);
            let r = check(profile);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    out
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
