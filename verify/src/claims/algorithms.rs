//! Algorithms 1–2 exactly as printed: their cost against the paper's, and Algorithm 1's
//! stopping rule where δ_max exceeds 100 s.

use crate::command::Command;
use crate::findings::{Findings, SearchCost};
use crate::paper;
use crate::verdict::{sig, ClaimReport, Counterexample, Profile, Table, Tally, Verdict};
use pfc_analysis::{max_delay, synthesize, Algorithm, DesignProblem, SearchOptions};
use pfc_models::Formation;

/// The paper's cost of Algorithms 1 + 2, as it states it.
fn paper_cost() -> String {
    let (s, i) = (paper::LMI_SOLVES, paper::ALGORITHM2_ITERATIONS);
    format!("{}–{} solves, {}–{} iterations", s.0, s.1, i.0, i.1)
}

/// The printed algorithms' cost and stopping rule.
pub fn check_algorithms(profile: Profile) -> ClaimReport {
    let mut r = ClaimReport::new(
        "algorithms",
        "Algorithms 1–2 as printed",
        "Algorithm 1 finds the maximum δ for (K, β) by dichotomic search; with ΔK = 1e-3, γ_K = 0.5, Δδ = 1 s, γ_δ = 0.5, \
         ε = 1 %, K* = β/N + 1e-6, δ* = 1e-6 the total number of LMI solves is 200–300 and Algorithm 2 takes 15–25 \
         iterations.",
    );
    let f = Formation::circle(4, 6.0).expect("valid");
    let problem = DesignProblem::paper(f.clone(), 0.01, None).expect("valid");
    let mut t = Table {
        caption: "Algorithm 2, N = 4 circle, β = 0.01: printed vs fast".into(),
        header: vec![
            "algorithm".into(),
            "K".into(),
            "δ_max [s]".into(),
            "LMI solves".into(),
            "iterations".into(),
            "paper says".into(),
        ],
        rows: vec![],
    };
    let algorithms: Vec<Algorithm> = profile.pick(vec![Algorithm::Fast], vec![Algorithm::Printed, Algorithm::Fast]);
    let mut synthesis_failures = Vec::new();
    for a in algorithms {
        let label = if a == Algorithm::Printed { "printed" } else { "fast" };
        match synthesize(&problem, &SearchOptions { algorithm: a, ..SearchOptions::default() }, &mut |_| {}) {
            Err(e) => {
                synthesis_failures.push(format!("Algorithm 2 ({label}): {e}"));
                t.rows.push(vec![
                    label.into(),
                    "—".into(),
                    "—".into(),
                    "—".into(),
                    "—".into(),
                    format!("search failed: {e}"),
                ]);
            }
            Ok(rep) => {
                t.rows.push(vec![
                    label.into(),
                    rep.k.map_or("none certified".into(), |k| sig(k, 4)),
                    rep.delta_max().map_or("none certified".into(), |d| sig(d, 4)),
                    rep.lmi_solves.to_string(),
                    rep.iterations.to_string(),
                    if a == Algorithm::Printed { paper_cost() } else { "—".into() },
                ]);
                if a == Algorithm::Printed {
                    let cost = SearchCost { lmi_solves: rep.lmi_solves, iterations: rep.iterations };
                    r.findings = Findings::Algorithms { printed: Some(cost) };
                }
                r.show_count(format!("Algorithm 2 ({label}): LMI solves"), rep.lmi_solves);
                r.show_count(format!("Algorithm 2 ({label}): iterations"), rep.iterations);
            }
        }
    }
    r.tables.push(t);
    // Algorithm 1's stopping test |δ − δ_prev|/δ < 1 % passes after one feasible 1-s step once δ ≥ 100 s.
    let beta = 0.004;
    let small_beta = DesignProblem::paper(f.clone(), beta, None).expect("valid");
    let k = 2.0 * beta / 4.0;
    let printed = max_delay(
        &small_beta,
        k,
        &SearchOptions { algorithm: Algorithm::Printed, ..SearchOptions::default() },
        &mut |_| {},
    );
    let fast = max_delay(
        &small_beta,
        k,
        &SearchOptions { algorithm: Algorithm::Fast, ..SearchOptions::default() },
        &mut |_| {},
    );
    let (dp, df) = (delta_or_nan(&printed), delta_or_nan(&fast));
    r.tables.push(Table {
        caption: format!("Algorithm 1 where δ_max > 100 s: N = 4 circle, β = {beta}, K = {k}"),
        header: vec!["algorithm".into(), "δ returned [s]".into(), "LMI solves".into()],
        rows: vec![
            vec!["printed".into(), sig(dp, 5), printed.as_ref().map_or(0, |d| d.lmi_solves).to_string()],
            vec!["fast".into(), sig(df, 5), fast.as_ref().map_or(0, |d| d.lmi_solves).to_string()],
        ],
    });
    // the stopping rule carries the verdict; the cost table goes with the data
    r.shown_table = Some(1);
    let search = |name: &str, d: &Result<pfc_analysis::DesignReport, pfc_analysis::AnalysisError>| {
        d.as_ref().err().map(|e| format!("Algorithm 1 ({name}): {e}"))
    };
    let search_failures: Vec<String> =
        [search("printed", &printed), search("fast", &fast)].into_iter().flatten().chain(synthesis_failures).collect();
    r.verdict = algorithms_verdict(dp, df, &search_failures, || {
        Verdict::Refuted {
            counterexample: Counterexample {
                description: format!(
                    "N = 4 circle, β = {beta}, K = {k}: Algorithm 1 with the printed parameters stops at δ = {} s while a \
                     rigorously certified δ = {} s exists: once δ ≥ 100 s a feasible step of Δδ = 1 s already satisfies \
                     |δ − δ_prev|/δ < ε = 1 %",
                    sig(dp, 5),
                    sig(df, 5)
                ),
                parameters: [("β (1/s)", format!("{beta}")), ("K (1/s)", format!("{k}"))].into_iter().map(|(a, b)| (a.to_string(), b)).collect(),
                scenario: None,
                replay: None,
            },
        }
    });
    r.key_number = format!("Algorithm 1 stops at {} s where {} s is certified (β = {beta})", sig(dp, 4), sig(df, 4));
    r.method =
        "The printed algorithms, step by step, with the paper's parameters (p_max, which the paper omits: 1000 for \
                Algorithm 1, 25 for Algorithm 2), each LMI solve counted, against the fast search on the same LMI."
            .into();
    r.notes.push(
        "Algorithm 1 walks up from δ* in steps of Δδ = 1 s, so each call costs about δ_max solves: ~50 calls of ~50 s \
         make the printed Algorithm 2 cost far more than the 200–300 solves the paper reports. Algorithm 2 can also \
         loop: Algorithm 1 returns δ on a grid, neighbouring gains tie, and a tie counts as 'no increase'."
            .into(),
    );
    r.commands.push(Command::pfc(["synthesize", "--n", "4", "--algorithm", "printed", "--theorem", "paper"]));
    let (beta, k) = (beta.to_string(), k.to_string());
    r.commands.push(Command::pfc([
        "max-delay",
        "--n",
        "4",
        "--beta",
        &beta,
        "--gain",
        &k,
        "--algorithm",
        "printed",
        "--theorem",
        "paper",
    ]));
    r
}

/// δ_max of a search, NaN when it failed or certified nothing (the verdict treats both as missing).
fn delta_or_nan(d: &Result<pfc_analysis::DesignReport, pfc_analysis::AnalysisError>) -> f64 {
    d.as_ref().ok().and_then(|d| d.delta_max()).unwrap_or(f64::NAN)
}

/// Algorithms 1–2's verdict from Algorithm 1's δ (printed `dp`, fast `df`) and every failed
/// search, decided once ([`Tally`]): refuted (by `refutation`) when the printed stop falls short
/// of the certified δ, whatever else failed; inconclusive when a δ is missing or any search
/// failed; verified otherwise.
pub fn algorithms_verdict(dp: f64, df: f64, failures: &[String], refutation: impl FnOnce() -> Verdict) -> Verdict {
    let mut t = Tally::new();
    let both = dp.is_finite() && df.is_finite();
    if both && dp < 0.95 * df {
        t.absorb(refutation());
    }
    if !both {
        let detail = if failures.is_empty() { String::new() } else { format!(" ({})", failures.join("; ")) };
        t.doubt(format!("a search failed: see the table{detail}"));
    } else if !failures.is_empty() {
        t.doubt(format!("a search failed: {}", failures.join("; ")));
    }
    t.decide()
}
