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

use crate::command::Command;
use crate::verdict::{sig, ClaimReport, Counterexample, Profile, Table, Tally, Verdict};
use pfc_analysis::lmi::theorem2::certify;
use pfc_analysis::sdp::SdpSettings;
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
        if mid <= lo || mid >= hi {
            break;
        }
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

/// The gain `factor · β/N` for `factor ≤ 1`, rounded down where the rounded quotient lies
/// above β/N (at factor 1, `fl(β/N)·N` can exceed β by an ulp): the largest float at most
/// `factor · β/N` in exact arithmetic, so that NK ≤ β holds for the data the solver sees.
pub fn gain_at_most(factor: f64, beta: f64, n: usize) -> f64 {
    let mut k = factor * beta / n as f64;
    while !gain_at_most_beta_over_n(n, k, beta) {
        k = k.next_down();
    }
    k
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

/// One row of route 1: the proof's multipliers for one formation and gain.
#[derive(Debug, Clone, PartialEq)]
pub struct ProofRow {
    /// The formation's name.
    pub formation: String,
    /// K / (β/N).
    pub factor: f64,
    /// The multipliers µ and w1 of the construction.
    pub mu: f64,
    /// The common scale w1 of the S_a.
    pub w1: f64,
    /// Whether they pass the rigorous check at δ = 0.
    pub at_zero: bool,
    /// The largest δ (s) at which the same multipliers still pass (0 if not at δ = 0).
    pub star: f64,
}

/// One row of route 2: the solver's largest certified δ at one gain K > β/N.
#[derive(Debug, Clone, PartialEq)]
pub struct GridRow {
    /// The formation's name.
    pub formation: String,
    /// K / (β/N).
    pub factor: f64,
    /// The gain K (1/s).
    pub k: f64,
    /// `(δ_max, LMI solves)`, `δ_max = None` when nothing was certified, or the search's error.
    pub search: Result<(Option<f64>, usize), pfc_analysis::AnalysisError>,
}

/// One row of the K ≤ β/N check.
pub struct BelowRow {
    /// The formation's name.
    pub formation: String,
    /// K / (β/N) as tabulated (the gain is [`gain_at_most`] of it).
    pub factor: f64,
    /// The gain K (1/s).
    pub k: f64,
    /// N, for the analytic test.
    pub n: usize,
    /// What the two solves showed.
    pub solver: BelowEvidence,
}

impl BelowRow {
    /// Whether the analytic argument applies: NK ≤ β for the exact data.
    pub fn analytic(&self) -> bool {
        gain_at_most_beta_over_n(self.n, self.k, BETA)
    }

    /// What this row proves, in words: infeasible for every δ (analytically), or only what the
    /// solver shows at its two δ.
    pub fn proven(&self) -> String {
        match (self.analytic(), self.solver.dual_proven) {
            (true, _) => "infeasible for every δ > 0 (NK ≤ β exactly: Ω's leading block)".into(),
            (false, true) => format!(
                "infeasible at δ = {} s only (dual bound): NK > β for the rounded K, so the analytic argument does not apply",
                sig(DUAL_DELTA, 1)
            ),
            (false, false) => "nothing: NK > β for the rounded K and no dual bound was proven".into(),
        }
    }
}

/// Everything Corollary 1's verdict rests on.
pub struct Corollary1Evidence {
    /// Route 1.
    pub proofs: Vec<ProofRow>,
    /// Route 2.
    pub grid: Vec<GridRow>,
    /// K ≤ β/N.
    pub below: Vec<BelowRow>,
}

/// β of the check (1/s).
const BETA: f64 = 0.01;

/// The verdict, decided once ([`Tally`]): refuted if a rigorously checked certificate exists
/// at some K ≤ β/N (it would contradict the minimum gain and the analytic argument); else
/// inconclusive if the proof's multipliers fail, a solver search fails or certifies nothing at a
/// K > β/N, or a K ≤ β/N row is not proven infeasible for every δ; else verified. Corollary 1
/// itself (feasible for *some* small δ) cannot be refuted by finitely many solves.
pub fn verdict(e: &Corollary1Evidence) -> Verdict {
    let mut t = Tally::new();
    for row in e.below.iter().filter(|r| r.solver.contradicted) {
        t.refute(Counterexample {
            description: format!(
                "{}, K = {} ≤ β/N: a rigorously checked certificate passed ({})",
                row.formation,
                sig(row.k, 6),
                row.solver.label
            ),
            parameters: [("K (1/s)", format!("{:?}", row.k)), ("β (1/s)", format!("{BETA}")), ("N", row.n.to_string())]
                .into_iter()
                .map(|(a, b)| (a.to_string(), b))
                .collect(),
            ..Counterexample::default()
        });
    }
    let unproven: Vec<String> = e
        .proofs
        .iter()
        .filter(|p| !(p.at_zero && p.star > 0.0))
        .map(|p| format!("{}, K/(β/N) = {}", p.formation, p.factor))
        .collect();
    t.doubt_if(!unproven.is_empty(), || format!("the proof's multipliers are not proven for {}", unproven.join("; ")));
    for row in &e.grid {
        match &row.search {
            Err(err) => t.doubt(format!("{}, K = {}: the δ_max search failed: {err}", row.formation, sig(row.k, 4))),
            Ok((None, _)) => {
                t.doubt(format!("{}, K = {} > β/N: the solver certified no δ", row.formation, sig(row.k, 4)))
            }
            Ok(_) => {}
        }
    }
    for row in &e.below {
        t.doubt_if(row.solver.solve_failed, || {
            format!("{}, K = {}: {}", row.formation, sig(row.k, 4), row.solver.label)
        });
        t.doubt_if(!row.analytic(), || {
            format!(
                "K ≤ β/N not proven infeasible for every δ for {}, K/(β/N) = {}: {}",
                row.formation,
                row.factor,
                row.proven()
            )
        });
    }
    t.decide()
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
    let evidence = investigate(profile);
    r.tables.push(proof_table(&evidence.proofs));
    r.tables.push(grid_table(&evidence.grid));
    r.tables.push(below_table(&evidence.below));
    // the key number and the quantities carry the claim; every table is bulk data (CSV)
    r.shown_table = None;
    let below_cases = evidence.below.len();
    let below_dual_proven = evidence.below.iter().filter(|b| b.solver.dual_proven).count();
    let below_analytic = evidence.below.iter().filter(|b| b.analytic()).count();
    let smallest_star = evidence.proofs.iter().map(|p| p.star).fold(f64::INFINITY, f64::min);
    let proofs_hold = evidence.proofs.iter().all(|p| p.at_zero && p.star > 0.0);
    r.show_count("K ≤ β/N cases", below_cases);
    r.show_count("K ≤ β/N cases proven infeasible for every δ (NK ≤ β exactly)", below_analytic);
    r.show_count("K ≤ β/N cases with a checked dual bound at δ = 1 s", below_dual_proven);
    r.show_real("smallest continuity δ* of the explicit certificates", smallest_star, "s");
    r.verdict = verdict(&evidence);
    // its numbers are Theorem 2's LMI: settled against that claim's verdict (verdict::settle)
    r.rests_on = Some("theorem2".into());
    let failures: Vec<String> = evidence
        .grid
        .iter()
        .filter_map(|g| g.search.as_ref().err().map(|e| format!("{}, K = {}: {e}", g.formation, sig(g.k, 4))))
        .chain(
            evidence
                .below
                .iter()
                .filter(|b| b.solver.solve_failed)
                .map(|b| format!("{}, K = {}: {}", b.formation, sig(b.k, 4), b.solver.label)),
        )
        .collect();
    if !failures.is_empty() {
        r.notes.push(format!("Failed searches or solves: {}.", failures.join("; ")));
    }
    r.key_number = format!(
        "explicit certificates {} at δ = 0 and up to δ* ≥ {} s; K ≤ β/N proven infeasible for every δ in {below_analytic} of {below_cases} (NK ≤ β exactly), and by a checked dual bound at δ = {} s in {below_dual_proven} of {below_cases}",
        if proofs_hold { "proven" } else { "NOT all proven" },
        sig(smallest_star, 3),
        sig(DUAL_DELTA, 1),
    );
    r.method = "Two independent routes: the proof's construction made explicit and checked rigorously (no solver), \
                then the solver on a K grid above and below β/N. For K ≤ β/N (at K/(β/N) = 1 the largest float K with \
                NK ≤ β exactly): Ω's leading block 2µK As + 2µβI = 2µ(β − NK)I, and the decomposed pair block's (e,e) \
                entry (2µβ − 2µKN)I + K²N²S_a with the arrow block's −S_a, forbid every block negative definite \
                whatever the multipliers (µ ≥ 0), for every δ; independently, the solver finds no certificate at the \
                search's floor δ = 1e-6 s, and the dual multipliers of a solve at δ = 1 s (tolerance 1e-8) are checked \
                in ball arithmetic as a dual bound, which proves infeasibility at that δ only \
                (docs/lmi-infeasibility.md)."
        .into();
    r.commands.push(Command::test("pfc-verify", "corollary1::"));
    r.commands.push(Command::pfc([
        "max-delay",
        "--n",
        "4",
        "--gain",
        "2.75e-3",
        "--beta",
        "0.01",
        "--theorem",
        "paper",
    ]));
    r.notes.push(
        "The quoted `max-delay` certifies a δ > 0 at K = 1.1 β/N (feasibility just above β/N). At K ≤ β/N a solver \
         can only answer 'not proven either way' at its search floor: the infeasibility for every δ is the analytic \
         argument of the method, run by the quoted test."
            .into(),
    );
    r
}

/// The formations of the check: the N = 4 circle; the full profile adds N = 6, 8 and the 12-agent shape.
fn shapes(profile: Profile) -> Vec<(String, Formation)> {
    let circle = |n| (format!("circle N={n}"), Formation::circle(n, 6.0).expect("valid"));
    profile.pick(vec![circle(4)], vec![circle(4), circle(6), circle(8), ("twelve".to_string(), Formation::twelve())])
}

/// Runs both routes and the K ≤ β/N solves.
fn investigate(profile: Profile) -> Corollary1Evidence {
    let factors: Vec<f64> = profile.pick(vec![1.01, 2.0, 10.0], vec![1.001, 1.01, 1.5, 2.0, 3.0, 5.0, 10.0]);
    let below = [0.5, 0.9, 1.0];
    let mut e = Corollary1Evidence { proofs: Vec::new(), grid: Vec::new(), below: Vec::new() };
    for (name, f) in shapes(profile) {
        let n = f.n() as f64;
        let h = f.assumption1_sum_at_target();
        let problem = DesignProblem::paper(f.clone(), BETA, Some(h)).expect("valid problem");
        let options = SearchOptions { settings: lmi_settings(), ..SearchOptions::default() };
        for &factor in &factors {
            let k = factor * BETA / n;
            if factor <= 2.0 {
                let m = proof_multipliers(&f, k, BETA, h);
                let at_zero = proven(&f, k, BETA, 0.0, h, &m);
                let star = if at_zero { continuity_delta(&f, k, BETA, h, &m) } else { 0.0 };
                e.proofs.push(ProofRow { formation: name.clone(), factor, mu: m.mu, w1: m.s[0][0][0], at_zero, star });
            }
            let search = max_delay(&problem, k, &options, &mut |_| {}).map(|d| (d.delta_max(), d.lmi_solves));
            e.grid.push(GridRow { formation: name.clone(), factor, k, search });
        }
        for factor in below {
            let k = gain_at_most(factor, BETA, f.n());
            let solver = below_evidence(&problem, k);
            e.below.push(BelowRow { formation: name.clone(), factor, k, n: f.n(), solver });
        }
    }
    e
}

fn proof_table(rows: &[ProofRow]) -> Table {
    Table {
        caption: "Route 1: the proof's explicit multipliers (no solver), checked rigorously".into(),
        header: ["formation", "K / (β/N)", "µ", "w1", "proven at δ = 0", "same multipliers proven up to δ [s]"]
            .map(String::from)
            .to_vec(),
        rows: rows
            .iter()
            .map(|p| {
                vec![
                    p.formation.clone(),
                    format!("{}", p.factor),
                    sig(p.mu, 3),
                    sig(p.w1, 3),
                    p.at_zero.to_string(),
                    sig(p.star, 3),
                ]
            })
            .collect(),
    }
}

fn grid_table(rows: &[GridRow]) -> Table {
    Table {
        caption: "Route 2: largest δ with a rigorously checked solver certificate (fast search, decomposed LMI)".into(),
        header: ["formation", "K / (β/N)", "K [1/s]", "δ_max [s]", "LMI solves"].map(String::from).to_vec(),
        rows: rows
            .iter()
            .map(|g| {
                let (shown, solves) = match &g.search {
                    Ok((Some(d), solves)) => (sig(*d, 4), *solves),
                    Ok((None, solves)) => ("none certified".into(), *solves),
                    Err(e) => (format!("search failed: {e}"), 0),
                };
                vec![g.formation.clone(), format!("{}", g.factor), sig(g.k, 4), shown, solves.to_string()]
            })
            .collect(),
    }
}

fn below_table(rows: &[BelowRow]) -> Table {
    Table {
        caption: "K ≤ β/N: proven infeasible analytically (pair and arrow blocks, µ ≥ 0) for every δ, and by a checked dual bound of the solver at one δ".into(),
        header: vec![
            "formation".into(),
            "K / (β/N)".into(),
            "K [1/s]".into(),
            "NK ≤ β (exact)".into(),
            "proven".into(),
            format!("solver at δ = {} s and δ = {} s", sig(probe_delta(), 1), sig(DUAL_DELTA, 1)),
        ],
        rows: rows
            .iter()
            .map(|b| {
                vec![
                    b.formation.clone(),
                    format!("{}", b.factor),
                    sig(b.k, 4),
                    b.analytic().to_string(),
                    b.proven(),
                    b.solver.label.clone(),
                ]
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At K = β/N the rounded quotient lies above β/N for some N (N = 6 and 12 among the
    /// report's shapes): the row's gain is moved down so that NK ≤ β holds exactly, for every N.
    #[test]
    fn every_tabulated_gain_at_or_below_beta_over_n_satisfies_nk_at_most_beta_exactly() {
        let rounded_above: Vec<usize> =
            (2..=200).filter(|&n| !gain_at_most_beta_over_n(n, BETA / n as f64, BETA)).collect();
        assert!(rounded_above.contains(&6) && rounded_above.contains(&12), "{rounded_above:?}");
        for n in 2..=200 {
            for factor in [0.5, 0.9, 1.0] {
                let k = gain_at_most(factor, BETA, n);
                assert!(gain_at_most_beta_over_n(n, k, BETA), "N = {n}, factor {factor}: K = {k:e}");
                let exact = factor * BETA / n as f64;
                assert!(k <= exact && k >= exact * (1.0 - 4.0 * f64::EPSILON), "N = {n}: K = {k:e} vs {exact:e}");
            }
        }
    }

    /// A row says what it proves: every δ when NK ≤ β exactly, one δ when only the dual bound
    /// holds, nothing otherwise.
    #[test]
    fn a_row_above_beta_over_n_by_rounding_claims_only_the_dual_bound_at_one_delta() {
        let row = |k: f64, dual_proven| BelowRow {
            formation: "circle N=6".into(),
            factor: 1.0,
            k,
            n: 6,
            solver: BelowEvidence { contradicted: false, dual_proven, solve_failed: false, label: String::new() },
        };
        let rounded = BETA / 6.0;
        assert!(row(gain_at_most(1.0, BETA, 6), false).proven().starts_with("infeasible for every δ"));
        assert!(row(rounded, true).proven().starts_with("infeasible at δ = 1e0 s only"));
        assert!(row(rounded, false).proven().starts_with("nothing"));
        let e = Corollary1Evidence { proofs: vec![], grid: vec![], below: vec![row(rounded, true)] };
        assert!(
            matches!(verdict(&e), Verdict::Inconclusive { why } if why.contains("not proven infeasible for every δ"))
        );
    }
}
