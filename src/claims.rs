//! The list of claim checkers the report runs, in the order the report shows them, each with
//! the part of the report its claims go in.

use indicatif::{ProgressBar, ProgressStyle};
use pfc_verify::claims::designs::EXAMPLE2_LABEL;
use pfc_verify::claims::{
    algorithms, assumption1, corollary1, cperp, designs, figures, fuzz, gamma0, lemma1, lemma2, limits, section6,
    theorem2, theorem2_corrected, theorem_local,
};
use pfc_verify::findings::{Computed, CorrectedFindings, Findings, LimitsFindings, SearchCost};
use pfc_verify::verdict::plain;
use pfc_verify::verdict::sig;
use pfc_verify::{paper, ClaimReport, Profile, Verdict};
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
/// they go in, the check, and its measured cost in the full profile (seconds on one core),
/// which only orders the work. A new claim is one more entry.
struct Checker {
    name: &'static str,
    claims: &'static [&'static str],
    part: Part,
    check: fn(Profile) -> Vec<ClaimReport>,
    cost: u32,
}

/// Every checker, in the report's order: the paper's claims in the paper's order, then the
/// toolkit's.
const CHECKERS: [Checker; 15] = [
    Checker {
        name: "Assumption 1",
        claims: &["assumption1"],
        part: Part::Paper,
        check: |p| vec![assumption1::check_assumption1(p)],
        cost: 1,
    },
    Checker { name: "Lemma 1", claims: &["lemma1"], part: Part::Paper, check: |p| vec![lemma1::check(p)], cost: 8 },
    Checker {
        name: "c⊥ sign of (8)",
        claims: &["cperp"],
        part: Part::Paper,
        check: |p| vec![cperp::check_perp_sign(p)],
        cost: 3,
    },
    Checker { name: "Lemma 2", claims: &["lemma2"], part: Part::Paper, check: |p| vec![lemma2::check(p)], cost: 7 },
    Checker {
        name: "Theorem 2",
        claims: &["theorem2"],
        part: Part::Paper,
        check: |p| vec![theorem2::check(p)],
        cost: 66,
    },
    Checker { name: "fuzzing", claims: &["fuzz"], part: Part::Paper, check: |p| vec![fuzz::check(p)], cost: 44 },
    Checker {
        name: "Corollary 1",
        claims: &["corollary1"],
        part: Part::Paper,
        check: |p| vec![corollary1::check(p)],
        cost: 106,
    },
    Checker {
        name: "Algorithms 1-2 as printed",
        claims: &["algorithms"],
        part: Part::Paper,
        check: |p| vec![algorithms::check_algorithms(p)],
        cost: 41,
    },
    Checker {
        name: "designed gains",
        claims: &["designs"],
        part: Part::Paper,
        check: |p| vec![designs::check_gains(p)],
        cost: 87,
    },
    Checker {
        name: "Figs 2, 3, 6",
        claims: &["figures"],
        part: Part::Paper,
        check: |p| vec![figures::check_figures(p)],
        cost: FIGURES_COST,
    },
    Checker {
        name: "γ = 0 claims of Example 1",
        claims: &["gamma0-unstable", "gamma0-slow"],
        part: Part::Paper,
        check: gamma0::check_uncompensated,
        cost: 8,
    },
    Checker {
        name: "Section 6 runs",
        claims: &["section6"],
        part: Part::Paper,
        check: |p| vec![section6::check_examples(p)],
        cost: 2,
    },
    Checker {
        name: "Theorem 2′ (corrected)",
        claims: &["theorem2-corrected"],
        part: Part::Toolkit,
        check: |p| vec![theorem2_corrected::check(p)],
        cost: 230,
    },
    Checker {
        name: "limits and Theorem L",
        claims: &["limits", "theorem-l"],
        part: Part::Toolkit,
        check: limits::check,
        cost: 60,
    },
    Checker {
        name: "Theorem N (local)",
        claims: &["theorem-n"],
        part: Part::Toolkit,
        check: |p| vec![theorem_local::check(p)],
        cost: 60,
    },
];

/// The figures checker's cost (s), the largest.
const FIGURES_COST: u32 = 400;

/// The order in which the workers take the checkers: the costliest first (longest processing
/// time first), so that no long checker starts last and runs alone. The results keep the
/// list's order whatever the schedule.
fn start_order(checkers: &[Checker]) -> Vec<usize> {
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

/// The report's parts with their claims, in the report's order.
pub fn parts(claims: &[ClaimReport]) -> Vec<crate::render::report::Part<'_>> {
    Part::ALL
        .iter()
        .map(|&part| crate::render::report::Part {
            heading: part.heading(),
            intro: part.intro(),
            claims: claims.iter().filter(|c| part_of(&c.id) == part).collect(),
        })
        .collect()
}

/// Runs every checker, on as many threads as the machine has cores, costliest first (each
/// checker is deterministic and single-threaded, and the results keep the list's order); shows progress
/// on stderr when `progress`: a bar on a terminal, a line per checker otherwise.
pub fn run_all(profile: Profile, progress: bool) -> Vec<ClaimReport> {
    let mut claims = run_checkers(&CHECKERS, profile, progress);
    pfc_verify::verdict::settle(&mut claims);
    claims
}

/// Runs only the checker that reports claim `id` and returns that claim's report; `None` for
/// an id no checker reports (see [`claim_ids`]).
pub fn run_one(id: &str, profile: Profile, progress: bool) -> Option<ClaimReport> {
    let entry = CHECKERS.iter().find(|c| c.claims.contains(&id))?;
    run_checkers(std::slice::from_ref(entry), profile, progress).into_iter().find(|r| r.id == id)
}

fn run_checkers(checkers: &[Checker], profile: Profile, progress: bool) -> Vec<ClaimReport> {
    use std::io::IsTerminal;
    // A bar on a terminal; one plain line per checker started and finished elsewhere (CI logs).
    let terminal = std::io::stderr().is_terminal();
    let plain_lines = progress && !terminal;
    let bar = if progress && terminal { ProgressBar::new(checkers.len() as u64) } else { ProgressBar::hidden() };
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} checkers done, running {msg}").expect("valid template"),
    );
    let order = start_order(checkers);
    let next = AtomicUsize::new(0);
    let results: Vec<Mutex<Vec<ClaimReport>>> = checkers.iter().map(|_| Mutex::new(Vec::new())).collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(checkers.len());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                while let Some(&i) = order.get(next.fetch_add(1, Ordering::SeqCst)) {
                    let Checker { name, check, .. } = &checkers[i];
                    bar.set_message(*name);
                    let start = std::time::Instant::now();
                    if plain_lines {
                        eprintln!("report: started {name}");
                    }
                    let reports = check(profile);
                    if plain_lines {
                        eprintln!("report: finished {name} in {:.1} s", start.elapsed().as_secs_f64());
                    }
                    *results[i].lock().expect("no checker panics while holding the lock") = reports;
                    bar.inc(1);
                }
            });
        }
    });
    bar.finish_and_clear();
    results.into_iter().flat_map(|m| m.into_inner().expect("not poisoned")).collect()
}

/// The summary's bracket (certified, linearised, unreachable, the paper) from the findings.
pub fn bracket_summary(claims: &[ClaimReport]) -> String {
    crate::bracket::summary(claims)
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

/// The claims' typed findings, looked up by kind (not by a number's name).
struct Found<'a>(&'a [ClaimReport]);

impl<'a> Found<'a> {
    fn first<T>(&self, pick: impl Fn(&'a ClaimReport) -> Option<T>) -> Option<T> {
        self.0.iter().find_map(pick)
    }

    fn verdict(&self, id: &str) -> Option<&'static str> {
        self.0.iter().find(|c| c.id == id).map(|c| c.verdict.label())
    }

    fn theorem2_interval(&self, n: usize, k: f64) -> Option<f64> {
        self.first(|c| c.findings.theorem2_interval(n, k))
    }

    fn designed_gain(&self, n: usize, beta: f64) -> Option<f64> {
        self.first(|c| c.findings.designed_gain(n, beta))
    }

    fn printed_cost(&self) -> Option<SearchCost> {
        self.first(|c| match c.findings {
            Findings::Algorithms { printed } => printed,
            _ => None,
        })
    }

    fn gamma0(&self) -> Option<(f64, &'a Verdict)> {
        self.first(|c| match c.findings {
            Findings::Gamma0 { longest_stable_constant_delay } => Some((longest_stable_constant_delay, &c.verdict)),
            _ => None,
        })
    }

    fn corrected(&self) -> Option<&'a CorrectedFindings> {
        self.first(|c| c.findings.corrected())
    }

    fn limits(&self) -> Option<&'a LimitsFindings> {
        self.first(|c| c.findings.limits())
    }
}

/// The "reachable at all" cell of a design row at β: the proof over all gains on Example 1's
/// interval (it holds for every N).
fn reachable_rate(limits: Option<&LimitsFindings>, beta: f64) -> String {
    let (lo, hi) = paper::EXAMPLE1_DELAYS;
    match limits.map(|l| l.over_gains) {
        None => "not computed (quick profile)".into(),
        Some(None) => "no proof over all gains closed".into(),
        Some(Some(b)) if beta >= b => {
            format!("no: no K reaches β ≥ {} on {lo}–{hi} s (proof over all gains)", plain(b, 3))
        }
        Some(Some(b)) => format!("not excluded: the proof over all gains bounds β by {} on {lo}–{hi} s", plain(b, 3)),
    }
}

/// The "reachable at all" cell of an interval row: the proven upper end of δ at τ̄.
fn reachable_delta(limits: Option<&LimitsFindings>, n: usize, gain: f64, tau_mean: f64) -> String {
    match limits.and_then(|l| l.case(n, gain, Some(tau_mean))) {
        None => "not computed (quick profile)".into(),
        Some(c) if c.rigid_slower_than_beta => format!(
            "no δ > 0 at τ̄ = {tau_mean} s, K = {}: the rigid rotation decays slower than β (proven)",
            sig(gain, 2)
        ),
        Some(c) => match c.upper {
            Some(u) => format!("δ < {} s at τ̄ = {tau_mean} s, K = {} (proven)", plain(u, 3), sig(gain, 2)),
            None => "no upper end found".into(),
        },
    }
}

/// A count, or "not computed" when absent.
fn count(n: Option<usize>) -> String {
    n.map_or("not computed (quick profile)".to_string(), |n| n.to_string())
}

fn shown(v: Option<f64>, digits: usize) -> String {
    v.map_or("not computed (quick profile)".to_string(), |x| sig(x, digits))
}

/// A Theorem 2′ value: the number, "none certified", "`search` failed", or "not computed" when
/// absent.
fn sound(v: Option<Computed<f64>>, unit: &str, search: &str) -> String {
    match v {
        None => "not computed (quick profile)".to_string(),
        Some(Computed::NoneCertified) => "none certified".to_string(),
        Some(Computed::Failed) => format!("the {search} failed"),
        Some(Computed::Certified(x)) => format!("{}{unit}", plain(x, 3)),
    }
}

/// Every number the paper states ([`pfc_verify::paper`]), beside this toolkit's and Theorem 2′'s,
/// from the checkers' typed findings.
pub fn paper_vs_toolkit(claims: &[ClaimReport]) -> pfc_verify::Table {
    let found = Found(claims);
    let corrected = found.corrected();
    let limits = found.limits();
    let mut rows = minimum_gain_rows(&found);
    rows.extend(design_rows(&found, corrected, limits));
    rows.extend(algorithm_rows(&found));
    rows.extend(interval_rows(&found, corrected, limits));
    rows.push(gamma0_row(&found));
    pfc_verify::Table {
        caption: "Every number the paper states, beside this toolkit's".into(),
        header: vec![
            "quantity".into(),
            "paper".into(),
            "this toolkit".into(),
            "Theorem 2′ (sound)".into(),
            "reachable at all (proven upper end)".into(),
            "how / why they differ".into(),
        ],
        rows,
    }
}

fn minimum_gain_rows(found: &Found) -> Vec<Vec<String>> {
    let corollary1 = found.verdict("corollary1").unwrap_or("not run");
    paper::EXAMPLE1
        .iter()
        .map(|c| {
            vec![
                format!("minimum gain β/N, N = {} (Example 1)", c.n),
                paper::printed(c.minimum_gain),
                format!("β/N = {}", sig(paper::EXAMPLE1_BETA / c.n as f64, 4)),
                "β/N (Ω′ has the same leading block)".into(),
                "—".into(),
                format!(
                    "Ω's leading block 2µ(β − NK) forbids K ≤ β/N; the Corollary 1 check of infeasibility below and \
                     feasibility above (circles N = 4, 6, 8 and the 12-agent shape): {corollary1}"
                ),
            ]
        })
        .collect()
}

fn design_rows(
    found: &Found,
    corrected: Option<&CorrectedFindings>,
    limits: Option<&LimitsFindings>,
) -> Vec<Vec<String>> {
    let sound_at_mean = |n: usize| {
        let k = sound(
            corrected.and_then(|f| f.design(n, paper::EXAMPLE1_BETA, Some(paper::EXAMPLE1_MEAN_DELAY))),
            " 1/s",
            "synthesis",
        );
        format!("{k} at τ̄ = {} s", paper::EXAMPLE1_MEAN_DELAY)
    };
    let circles = paper::EXAMPLE1
        .iter()
        .map(|c| (format!("circle N = {}", c.n), c.n, paper::EXAMPLE1_BETA, c.designed_gain, sound_at_mean(c.n)));
    // Theorem 2′'s designs are computed at Example 1's β only.
    let twelve = paper::EXAMPLE2.iter().map(|d| {
        let sound_cell = if d.beta == paper::EXAMPLE1_BETA { sound_at_mean(12) } else { "—".into() };
        (EXAMPLE2_LABEL.to_string(), 12, d.beta, d.designed_gain, sound_cell)
    });
    circles
        .chain(twelve)
        .map(|(name, n, beta, paper_k, sound_cell)| {
            vec![
                format!("designed K, {name}, β = {beta}"),
                paper::printed(paper_k),
                shown(found.designed_gain(n, beta), 4),
                sound_cell,
                if beta == paper::EXAMPLE1_BETA { reachable_rate(limits, beta) } else { "—".into() },
                "fast synthesis, H = Σ‖c_ji‖²".into(),
            ]
        })
        .collect()
}

fn algorithm_rows(found: &Found) -> Vec<Vec<String>> {
    let cost = found.printed_cost();
    let range = |r: (usize, usize)| format!("{}–{}", r.0, r.1);
    vec![
        vec![
            "LMI solves of Algorithms 1 + 2".into(),
            range(paper::LMI_SOLVES),
            count(cost.map(|c| c.lmi_solves)),
            "—".into(),
            "—".into(),
            "printed algorithms, N = 4, β = 0.01; Algorithm 1 walks in 1-s steps".into(),
        ],
        vec![
            "iterations of Algorithm 2".into(),
            range(paper::ALGORITHM2_ITERATIONS),
            count(cost.map(|c| c.iterations)),
            "—".into(),
            "—".into(),
            "printed Algorithm 2, N = 4".into(),
        ],
    ]
}

/// The gain Theorem 2′'s cases use for the circle with `n` agents (N = 8 uses 2.5e-3).
fn corrected_case_gain(n: usize) -> f64 {
    theorem2_corrected::cases(pfc_verify::Profile::Full)
        .into_iter()
        .find(|c| c.formation.n() == n)
        .map_or(f64::NAN, |c| c.gain)
}

fn interval_rows(
    found: &Found,
    corrected: Option<&CorrectedFindings>,
    limits: Option<&LimitsFindings>,
) -> Vec<Vec<String>> {
    let (lo, hi) = paper::EXAMPLE1_DELAYS;
    let mean = paper::EXAMPLE1_MEAN_DELAY;
    paper::EXAMPLE1
        .iter()
        .map(|c| {
            let delta_max = found.theorem2_interval(c.n, c.designed_gain);
            let delta_prime = corrected.and_then(|f| f.interval(c.n, corrected_case_gain(c.n), mean));
            let beta = sound(
                corrected.and_then(|f| f.rate(c.n, c.designed_gain, paper::EXAMPLE1_DELAYS)),
                " 1/s",
                "max-rate search",
            );
            let k_sound = corrected_case_gain(c.n);
            vec![
                format!("simulated δ of Example 1, N = {} ({lo}–{hi} s), inside Theorem 2's certified interval", c.n),
                format!("{} s, implied certified", hi - lo),
                format!(
                    "δ_max = {} s at K = {}",
                    delta_max.map_or("not computed (quick profile)".into(), |d| plain(d, 3)),
                    sig(c.designed_gain, 2)
                ),
                format!(
                    "δ′_max at τ̄ = {mean} s, K = {}: {}; β certified on {lo}–{hi} s at K = {}: {}",
                    sig(k_sound, 2),
                    sound(delta_prime, " s", "δ′ search"),
                    sig(c.designed_gain, 2),
                    beta
                ),
                reachable_delta(limits, c.n, k_sound, mean),
                match delta_max {
                    Some(d) if d < hi - lo => {
                        "the paper's own simulation lies outside the interval its theorem certifies".into()
                    }
                    Some(_) => "inside the certified interval".into(),
                    None => "—".into(),
                },
            ]
        })
        .collect()
}

fn gamma0_row(found: &Found) -> Vec<String> {
    let gamma0 = found.gamma0();
    let stated = paper::GAMMA0_UNSTABLE_ABOVE;
    vec![
        format!("γ = 0 unstable for delays above {stated} s (any K > β/N)"),
        format!("{stated} s"),
        format!("π/(2β) = {} s", gamma0.map_or("not computed (quick profile)".into(), |g| plain(g.0, 4))),
        "—".into(),
        "—".into(),
        match gamma0.map(|g| g.1) {
            Some(v) if v.counterexample().is_some() => {
                format!(
                    "{}: constant delays between {stated} s and π/(2β) are stable for K just above β/N (see that section)",
                    v.label()
                )
            }
            Some(v) => format!("the γ = 0 check says: {}", v.label()),
            None => "not run".into(),
        },
    ]
}

/// The figures that draw several checkers' findings, completed once every checker has run:
/// the limits claim's δ map and β-against-K figure redrawn with Theorem 2′ and the paper's
/// Theorem 2 beside them, and the report's summary figure
/// ([`brackets::summary_figure`](pfc_verify::brackets::summary_figure), file
/// [`SUMMARY_FILE`](pfc_verify::brackets::SUMMARY_FILE)) added as the limits claim's
/// first figure. A run without the limits checker is left as it is.
pub fn complete_figures(claims: &mut [ClaimReport]) {
    use pfc_verify::brackets::{delta_map_figure, rate_figure, summary_figure, Beside};
    let Some(limits) = claims.iter().find_map(|c| c.findings.limits()) else { return };
    let beside = Beside::of(claims);
    let figures = vec![summary_figure(limits, beside), delta_map_figure(limits, beside), rate_figure(limits, beside)];
    if let Some(c) = claims.iter_mut().find(|c| c.id == "limits") {
        c.figures = figures;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pfc_verify::findings::{CertifiedInterval, DesignedGain};

    fn claim(id: &str, findings: Findings) -> ClaimReport {
        let mut c = ClaimReport::new(id, id, "");
        c.findings = findings;
        c
    }

    fn row<'a>(table: &'a pfc_verify::Table, starts: &str) -> &'a [String] {
        table.rows.iter().find(|r| r[0].starts_with(starts)).expect("row present")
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

    #[test]
    fn paper_table_reads_typed_findings_and_says_not_computed_when_absent() {
        let theorem2 = Findings::Theorem2(vec![CertifiedInterval { n: 4, gain: 5.0e-3, delta_max: 43.0 }]);
        let designs = Findings::Designs(vec![DesignedGain { n: 6, beta: 0.01, k: 3.2e-3, delta_max: 50.0 }]);
        let t = paper_vs_toolkit(&[claim("theorem2", theorem2), claim("designs", designs)]);
        let n4 = row(&t, "simulated δ of Example 1, N = 4");
        assert_eq!(n4[2], "δ_max = 43.0 s at K = 5.0e-3");
        assert!(n4[5].contains("outside the interval"), "{}", n4[5]);
        assert!(row(&t, "simulated δ of Example 1, N = 6")[2].contains("not computed"));
        assert_eq!(row(&t, "designed K, circle N = 6")[2], "3.200e-3");
        assert!(row(&t, "designed K, circle N = 4")[2].contains("not computed"));
    }

    #[test]
    fn paper_table_states_the_paper_numbers_from_the_paper_module() {
        let t = paper_vs_toolkit(&[]);
        assert_eq!(row(&t, "designed K, circle N = 8")[1], paper::printed(paper::EXAMPLE1[2].designed_gain));
        assert_eq!(row(&t, "minimum gain β/N, N = 6")[1], "1.7e-3");
        assert_eq!(row(&t, "LMI solves")[1], "200–300");
    }
}
