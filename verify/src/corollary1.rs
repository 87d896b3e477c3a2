//! Corollary 1: for every K > β/N, Ω ≺ 0 is feasible for all δ below some δ* > 0.
//!
//! Route 1 (no solver): the proof's construction made explicit. At δ = 0 the ω̄ columns of
//! (27) vanish but for −Z, and with `µ_i = 1`, `S_a = w1 I` the Schur complement of Ω is
//! `F = −2µ(NK−β)‖ē‖² + 2µK ē'B2ρ̄ + K²w1‖B2ρ̄ − Nē‖² − w1‖ω̄‖² − ‖ρ̄‖²`. With
//! `b ≥ ‖B2‖₂`, `µ = (NK−β)/(8K²b²)` and `w1 ≤ ½ min(µ(NK−β)/(K²N²), 1/(2K²b²), µ/(KN))`,
//! every cross term is dominated: `(µK + K²w1N)² b² ≤ 2.25µ²K²b² < ½ µ(NK−β)`. The proof's
//! "w1 and 1/w2 small" is the same certificate after normalising X1's fixed first block to 1.
//! These multipliers are checked rigorously against the printed Ω at δ = 0, and the largest δ
//! for which the *same* multipliers still pass is found by bisection: a δ* by continuity.
//!
//! Route 2 (solver): on a grid of K ∈ (β/N, 10β/N] the largest certified δ is positive.
//!
//! K ≤ β/N, proven two ways (`docs/lmi-infeasibility.md` §4): analytically — the pair block's
//! (e,e) entry of the decomposed system is `(2µβ − 2µKN)I + K²N²S_a` and its arrow block's
//! (ω,ω) entry is `−S_a`, so with µ ≥ 0 no choice makes both negative definite (Ω's own leading
//! block is `2µ(β − NK)I`); and by the solver — two solves: one at the δ search's floor
//! (no certificate may pass), one at δ = 1 s whose dual bound, checked in ball arithmetic, proves
//! that no multipliers of the solved system below its radius R make every block negative
//! definite. Each K is labelled proven infeasible only with such a
//! proof, and inconclusive otherwise, with the reason.

use crate::verdict::{sig, ClaimReport, Profile, Table, Verdict};
use pfc_analysis::sdp::SdpSettings;
use pfc_analysis::theorem2::certify;
use pfc_analysis::{
    lmi_settings, max_delay, Certificate, DesignProblem, FastParameters, Feasibility, Formulation, Multipliers,
    SearchOptions,
};
use pfc_models::Formation;

/// `‖B2‖_F = (4(N−1) Σ_m h_m²)^{1/2} ≥ ‖B2‖₂`, from (13) written out: row (j,i) of B2ρ̄ is
/// `−(h_j ρ_j − h_i ρ_i)`.
pub fn b2_frobenius(f: &Formation, h: f64) -> f64 {
    let n = f.n();
    let sum: f64 = (0..n).map(|m| (f.sum_c_into(m).norm() / h).powi(2)).sum();
    (4.0 * (n - 1) as f64 * sum).sqrt()
}

/// The explicit δ = 0 certificate of the proof of Corollary 1 (K > β/N required).
pub fn proof_multipliers(f: &Formation, k: f64, beta: f64, h: f64) -> Multipliers {
    let n = f.n() as f64;
    let gap = n * k - beta;
    let b = b2_frobenius(f, h).max(1e-300);
    let mu = gap / (8.0 * k * k * b * b);
    let w1 = 0.5 * (mu * gap / (k * k * n * n)).min(1.0 / (2.0 * k * k * b * b)).min(mu / (k * n));
    Multipliers {
        mu,
        mus: vec![1.0; f.n() - 1],
        s: vec![[[w1, 0.0], [0.0, w1]]; f.n() * (f.n() - 1)],
        s_lambda: vec![],
    }
}

fn certificate(f: &Formation, k: f64, beta: f64, delta: f64, h: f64, m: &Multipliers) -> Certificate {
    Certificate {
        theorem: pfc_analysis::Theorem::Paper,
        tau_lo: 0.0,
        tau_hi: delta,
        n: f.n(),
        k,
        beta,
        delta,
        h,
        points: f.points().iter().map(|p| [p.x, p.y]).collect(),
        multipliers: m.clone(),
    }
}

fn proven(f: &Formation, k: f64, beta: f64, delta: f64, h: f64, m: &Multipliers) -> bool {
    certify(&certificate(f, k, beta, delta, h, m), false).is_ok_and(|c| c.rigorous)
}

/// The largest δ (to 1 %) for which the fixed multipliers `m` still prove Ω ≺ 0.
pub fn continuity_delta(f: &Formation, k: f64, beta: f64, h: f64, m: &Multipliers) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    while proven(f, k, beta, hi, h, m) && hi < 1e6 {
        lo = hi;
        hi *= 4.0;
    }
    while hi - lo > 0.01 * hi {
        let mid = 0.5 * (lo + hi);
        if proven(f, k, beta, mid, h, m) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Whether the exact data satisfy `NK ≤ β` (the analytic argument's hypothesis): the fused
/// `N·K − β` is rounded once, and rounding keeps the sign.
pub fn gain_at_most_beta_over_n(n: usize, k: f64, beta: f64) -> bool {
    (n as f64).mul_add(k, -beta) <= 0.0
}

/// The δ (s) of the solver's look for a certificate at K ≤ β/N: the δ search's floor, where
/// Ω is closest to its δ = 0 form and a certificate, if any existed, would be easiest to find.
pub fn probe_delta() -> f64 {
    FastParameters::default().delta_floor
}

/// The δ (s) of the dual bound at K ≤ β/N. At the floor δ = 1e-6 s the margin's supremum is 0
/// to within 1e-9 and D cannot be proven negative; at δ = 1 s it is about −1e-5 and the bound
/// proves it at tolerance 1e-8.
pub const DUAL_DELTA: f64 = 1.0;

/// What the solver shows at K ≤ β/N: a probe at [`probe_delta`] with the search's settings
/// (a certificate there would contradict the corollary), then a dual bound at [`DUAL_DELTA`]
/// with the solver's default tolerances (1e-8, tighter than the search's 1e-6: the margin's
/// supremum is only just below 0). The label says what each solve proved.
pub fn below_evidence(problem: &DesignProblem, k: f64) -> BelowEvidence {
    let probe = problem.decide(k, probe_delta(), Formulation::Decomposed, &lmi_settings());
    let tight = problem.decide(k, DUAL_DELTA, Formulation::Decomposed, &SdpSettings::default());
    let passed = |d: &pfc_analysis::Result<pfc_analysis::Decision>| d.as_ref().is_ok_and(|d| d.is_proven_feasible());
    let contradicted = passed(&probe) || passed(&tight);
    let dual_proven = tight.as_ref().is_ok_and(|d| d.is_proven_infeasible());
    let probe_label = outcome_label(probe_delta(), &probe, "");
    let label = format!("{probe_label}; {}", outcome_label(DUAL_DELTA, &tight, " at tolerance 1e-8"));
    BelowEvidence { contradicted, dual_proven, label, solve_failed: probe.is_err() || tight.is_err() }
}

/// The solver's evidence at one K ≤ β/N (two solves; see [`below_evidence`]).
pub struct BelowEvidence {
    /// A certificate passed at one of the two δ (contradicts the corollary).
    pub contradicted: bool,
    /// The dual bound at [`DUAL_DELTA`] was proven.
    pub dual_proven: bool,
    /// A solve returned an error.
    pub solve_failed: bool,
    /// What each solve proved, for the table.
    pub label: String,
}

fn outcome_label(delta: f64, decided: &pfc_analysis::Result<pfc_analysis::Decision>, tolerance: &str) -> String {
    let at = sig(delta, 3);
    match decided {
        Ok(d) => match &d.outcome {
            Feasibility::ProvenInfeasible { bound } => {
                format!("proven infeasible at δ = {at} s (dual bound{tolerance}, R = {})", radius(bound.radius))
            }
            Feasibility::ProvenFeasible { .. } => {
                format!("a certificate passed at δ = {at} s (contradicts the corollary)")
            }
            Feasibility::NotProven { why } => format!("not proven at δ = {at} s: {why}"),
        },
        Err(e) => format!("solve failed at δ = {at} s: {e}"),
    }
}

fn radius(r: f64) -> String {
    if r.is_infinite() {
        "∞".into()
    } else {
        sig(r, 3)
    }
}

/// Corollary 1, checked by both routes of the module doc (the proof's multipliers with their continuity δ*,
/// and the solver on a grid of K > β/N), and K ≤ β/N proven infeasible (or labelled inconclusive, with the
/// reason).
pub fn check(profile: Profile) -> ClaimReport {
    let mut r = ClaimReport::new(
        "corollary1",
        "Corollary 1",
        "Ω ≺ 0 of Theorem 2 holds for every δ < δ* with δ* > 0 small enough, provided K > β/N (γ = 1).",
    );
    let beta = 0.01;
    let shapes: Vec<(String, Formation)> = profile.pick(
        vec![("circle N=4".to_string(), Formation::circle(4, 6.0).expect("valid"))],
        vec![
            ("circle N=4".to_string(), Formation::circle(4, 6.0).expect("valid")),
            ("circle N=6".to_string(), Formation::circle(6, 6.0).expect("valid")),
            ("circle N=8".to_string(), Formation::circle(8, 6.0).expect("valid")),
            ("twelve".to_string(), Formation::twelve()),
        ],
    );
    let factors: Vec<f64> = profile.pick(vec![1.01, 2.0, 10.0], vec![1.001, 1.01, 1.5, 2.0, 3.0, 5.0, 10.0]);
    let below: Vec<f64> = vec![0.5, 0.9, 1.0];
    let mut proof_table = Table {
        caption: "Route 1: the proof's explicit multipliers (no solver), checked rigorously".into(),
        header: vec![
            "formation".into(),
            "K / (β/N)".into(),
            "µ".into(),
            "w1".into(),
            "proven at δ = 0".into(),
            "same multipliers proven up to δ [s]".into(),
        ],
        rows: vec![],
    };
    let mut grid_table = Table {
        caption: "Route 2: largest δ with a rigorously checked solver certificate (fast search, decomposed LMI)".into(),
        header: vec!["formation".into(), "K / (β/N)".into(), "K [1/s]".into(), "δ_max [s]".into(), "LMI solves".into()],
        rows: vec![],
    };
    let mut below_table = Table {
        caption: "K ≤ β/N: proven infeasible analytically (pair and arrow blocks, µ ≥ 0) and by a checked dual bound of the solver".into(),
        header: vec![
            "formation".into(),
            "K / (β/N)".into(),
            "K [1/s]".into(),
            "NK ≤ β (exact)".into(),
            format!("solver at δ = {} s and δ = {} s", sig(probe_delta(), 1), sig(DUAL_DELTA, 1)),
        ],
        rows: vec![],
    };
    let (mut ok, mut proofs_hold, mut below_infeasible) = (true, true, true);
    // K ≤ β/N cases without a proof of infeasibility, with the reason.
    let mut below_unproven: Vec<String> = Vec::new();
    let mut below_dual_proven = 0usize;
    let mut below_cases = 0usize;
    // Failed δ_max searches: named in their row and in the verdict, never read as a number.
    let mut search_failures: Vec<String> = Vec::new();
    let mut smallest_star = f64::INFINITY;
    for (name, f) in &shapes {
        let n = f.n() as f64;
        let h = f.assumption1_sum_at_target();
        let problem = DesignProblem::paper(f.clone(), beta, Some(h)).expect("valid problem");
        let options = SearchOptions { settings: lmi_settings(), ..SearchOptions::default() };
        for &factor in &factors {
            let k = factor * beta / n;
            if factor <= 2.0 {
                let m = proof_multipliers(f, k, beta, h);
                let at_zero = proven(f, k, beta, 0.0, h, &m);
                let star = if at_zero { continuity_delta(f, k, beta, h, &m) } else { 0.0 };
                proofs_hold &= at_zero && star > 0.0;
                smallest_star = smallest_star.min(star);
                proof_table.rows.push(vec![
                    name.clone(),
                    format!("{factor}"),
                    sig(m.mu, 3),
                    sig(m.s[0][0][0], 3),
                    at_zero.to_string(),
                    sig(star, 3),
                ]);
            }
            let rep = max_delay(&problem, k, &options, &mut |_| {});
            let (delta, solves) = rep.as_ref().map_or((f64::NAN, 0), |d| (d.delta_max, d.lmi_solves));
            ok &= delta > 0.0;
            let shown = match &rep {
                Ok(_) => sig(delta, 4),
                Err(e) => {
                    search_failures.push(format!("{name}, K = {}: {e}", sig(k, 4)));
                    format!("search failed: {e}")
                }
            };
            grid_table.rows.push(vec![name.clone(), format!("{factor}"), sig(k, 4), shown, solves.to_string()]);
        }
        for &factor in &below {
            let k = factor * beta / n;
            below_cases += 1;
            let analytic = gain_at_most_beta_over_n(f.n(), k, beta);
            let evidence = below_evidence(&problem, k);
            if evidence.solve_failed {
                ok = false;
                search_failures.push(format!("{name}, K = {}: {}", sig(k, 4), evidence.label));
            }
            below_dual_proven += usize::from(evidence.dual_proven);
            if evidence.contradicted || !(analytic || evidence.dual_proven) {
                below_infeasible = false;
                below_unproven.push(format!("{name}, K/(β/N) = {factor}: {}", evidence.label));
            }
            below_table.rows.push(vec![
                name.clone(),
                format!("{factor}"),
                sig(k, 4),
                analytic.to_string(),
                evidence.label,
            ]);
        }
    }
    r.tables.push(proof_table);
    r.tables.push(grid_table);
    r.tables.push(below_table);
    r.numbers.insert("K ≤ β/N cases with a checked dual bound".into(), below_dual_proven as f64);
    r.numbers.insert("K ≤ β/N cases".into(), below_cases as f64);
    r.numbers.insert("smallest continuity δ* of the explicit certificates [s]".into(), smallest_star);
    let ok = ok && proofs_hold && below_infeasible;
    r.verdict = if ok { Verdict::Verified } else { corollary1_shortfall(&search_failures, &below_unproven) };
    if !search_failures.is_empty() {
        r.notes.push(format!("Failed searches or solves: {}.", search_failures.join("; ")));
    }
    r.key_number = format!(
        "explicit certificates {} at δ = 0 and up to δ* ≥ {} s; K ≤ β/N {} (dual bound checked in {below_dual_proven} of {below_cases})",
        if proofs_hold { "proven" } else { "NOT all proven" },
        sig(smallest_star, 3),
        if below_infeasible { "proven infeasible" } else { "NOT proven infeasible everywhere" }
    );
    r.method = "Two independent routes: the proof's construction made explicit and checked rigorously (no solver), \
                then the solver on a K grid above and below β/N. For K ≤ β/N: Ω's leading block 2µK As + 2µβI = \
                2µ(β − NK)I, and the decomposed pair block's (e,e) entry (2µβ − 2µKN)I + K²N²S_a with the arrow \
                block's −S_a, forbid every block negative definite whatever the multipliers (µ ≥ 0); independently, \
                the solver finds no certificate at the search's floor δ = 1e-6 s, and the dual multipliers of a \
                solve at δ = 1 s (tolerance 1e-8) are checked in ball arithmetic as a dual bound \
                (docs/lmi-infeasibility.md)."
        .into();
    r.commands.push("cargo run --release -- max-delay --n 4 --gain 2.5e-3 --beta 0.01".into());
    r
}

/// The verdict when some grid point or proof did not behave as the corollary says: inconclusive,
/// naming the failed searches when there were any.
fn corollary1_shortfall(search_failures: &[String], below_unproven: &[String]) -> Verdict {
    if !below_unproven.is_empty() {
        Verdict::Inconclusive {
            why: format!("K ≤ β/N not proven infeasible for {}; see the tables", below_unproven.join("; ")),
        }
    } else if search_failures.is_empty() {
        Verdict::Inconclusive { why: "a grid point did not behave as the corollary says; see the tables".into() }
    } else {
        Verdict::Inconclusive {
            why: format!("a search or solve failed ({}); see the tables", search_failures.join("; ")),
        }
    }
}
