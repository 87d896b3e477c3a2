//! The paper-vs-toolkit table: every number the paper states ([`crate::paper`]) beside this
//! toolkit's, Theorem 2′'s and the proven upper end, read from the checkers' typed findings
//! only ([`crate::findings`]); a finding that is absent reads "not computed", never a number.

use crate::findings::{Computed, CorrectedFindings, CorrectedInterval, Findings, LimitsFindings, SearchCost};
use crate::verdict::{plain, sig};
use crate::{paper, ClaimReport, Table, Verdict};

use crate::claims::designs::EXAMPLE2_LABEL;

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

/// Every number the paper states ([`crate::paper`]), beside this toolkit's and Theorem 2′'s,
/// from the checkers' typed findings.
pub fn paper_vs_toolkit(claims: &[ClaimReport]) -> Table {
    let found = Found(claims);
    let corrected = found.corrected();
    let limits = found.limits();
    let mut rows = minimum_gain_rows(&found);
    rows.extend(design_rows(&found, corrected, limits));
    rows.extend(algorithm_rows(&found));
    rows.extend(interval_rows(&found, corrected, limits));
    rows.push(gamma0_row(&found));
    Table {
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

/// One interval row: the paper's simulated δ of Example 1 (N = `n`) against Theorem 2's
/// interval at the paper's gain, Theorem 2′'s case at τ̄ (at that case's own gain) and the
/// proven upper end of the same case; each side absent when its checker did not compute it.
struct IntervalRow<'a> {
    n: usize,
    paper_gain: f64,
    /// Theorem 2's δ_max at the paper's gain.
    delta_max: Option<f64>,
    /// Theorem 2′'s gain for this circle (the case list's, e.g. 2.5e-3 for N = 8).
    case_gain: Option<f64>,
    /// Theorem 2′'s δ′_max at τ̄ at that gain.
    delta_prime: Option<Computed<f64>>,
    /// Theorem 2′'s β on 120–180 s at the paper's gain.
    rate: Option<Computed<f64>>,
    limits: Option<&'a LimitsFindings>,
}

impl<'a> IntervalRow<'a> {
    fn of(
        found: &Found,
        corrected: Option<&'a CorrectedFindings>,
        limits: Option<&'a LimitsFindings>,
        n: usize,
        paper_gain: f64,
    ) -> Self {
        let mean = paper::EXAMPLE1_MEAN_DELAY;
        let sound_case: Option<&CorrectedInterval> =
            corrected.and_then(|f| f.intervals.iter().find(|i| i.n == n && i.tau_mean == Some(mean)));
        let limits_gain = limits.and_then(|l| l.cases.iter().find(|c| c.n == n && c.tau_mean == Some(mean)));
        IntervalRow {
            n,
            paper_gain,
            delta_max: found.theorem2_interval(n, paper_gain),
            case_gain: sound_case.map(|i| i.gain).or(limits_gain.map(|c| c.gain)),
            delta_prime: sound_case.map(|i| i.delta_prime_max),
            rate: corrected.and_then(|f| f.rate(n, paper_gain, paper::EXAMPLE1_DELAYS)),
            limits,
        }
    }

    fn cells(&self) -> Vec<String> {
        let (lo, hi) = paper::EXAMPLE1_DELAYS;
        let mean = paper::EXAMPLE1_MEAN_DELAY;
        let at_gain = self.case_gain.map_or(String::new(), |k| format!(", K = {}", sig(k, 2)));
        vec![
            format!("simulated δ of Example 1, N = {} ({lo}–{hi} s), inside Theorem 2's certified interval", self.n),
            format!("{} s, implied certified", hi - lo),
            format!(
                "δ_max = {} s at K = {}",
                self.delta_max.map_or("not computed (quick profile)".into(), |d| plain(d, 3)),
                sig(self.paper_gain, 2)
            ),
            format!(
                "δ′_max at τ̄ = {mean} s{at_gain}: {}; β certified on {lo}–{hi} s at K = {}: {}",
                sound(self.delta_prime, " s", "δ′ search"),
                sig(self.paper_gain, 2),
                sound(self.rate, " 1/s", "max-rate search")
            ),
            match self.case_gain {
                Some(k) => reachable_delta(self.limits, self.n, k, mean),
                None => "not computed (quick profile)".into(),
            },
            match self.delta_max {
                Some(d) if d < hi - lo => {
                    "the paper's own simulation lies outside the interval its theorem certifies".into()
                }
                Some(_) => "inside the certified interval".into(),
                None => "—".into(),
            },
        ]
    }
}

fn interval_rows(
    found: &Found,
    corrected: Option<&CorrectedFindings>,
    limits: Option<&LimitsFindings>,
) -> Vec<Vec<String>> {
    paper::EXAMPLE1.iter().map(|c| IntervalRow::of(found, corrected, limits, c.n, c.designed_gain).cells()).collect()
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::findings::{CertifiedInterval, DesignedGain};

    fn claim(id: &str, findings: Findings) -> ClaimReport {
        let mut c = ClaimReport::new(id, id, "");
        c.findings = findings;
        c
    }

    fn row<'a>(table: &'a Table, starts: &str) -> &'a [String] {
        table.rows.iter().find(|r| r[0].starts_with(starts)).expect("row present")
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
