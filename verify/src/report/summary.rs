//! The summary's bracket: for each case family, what is certified for the real loop
//! (Theorem 2′ with its large region, Theorem N with its small one), what the linearised
//! Theorem L certifies, what is proven unreachable, and what the paper claims and simulates —
//! built from the checkers' typed findings only ([`crate::findings`]), so that the two sides of
//! every row come from one computation each.

use crate::findings::{Computed, CorrectedFindings, LimitsFindings, LocalFindings, TheoremLFindings};
use crate::verdict::{plain, sig};
use crate::{paper, ClaimReport, Table};

/// Where the delays of a row's cases lie.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Family {
    /// Intervals [0, δ] (τ̄ = δ/2): the largest δ.
    FromZero,
    /// Intervals [τ̄ − δ/2, τ̄ + δ/2]: the largest δ.
    Mean(f64),
    /// Example 1's 120–180 s over every gain K: the largest β.
    OverGains,
}

impl Family {
    /// The families of the summary, in order.
    pub const ALL: [Family; 5] =
        [Family::FromZero, Family::Mean(75.0), Family::Mean(150.0), Family::Mean(300.0), Family::OverGains];

    fn tau_mean(self) -> Option<f64> {
        match self {
            Family::Mean(t) => Some(t),
            _ => None,
        }
    }

    fn label(self) -> String {
        let (lo, hi) = paper::EXAMPLE1_DELAYS;
        match self {
            Family::FromZero => "δ from τ_lo = 0".into(),
            Family::Mean(t) => format!("δ at τ̄ = {t} s"),
            Family::OverGains => format!("β on {lo}–{hi} s, best K"),
        }
    }

    fn unit(self) -> &'static str {
        match self {
            Family::OverGains => "1/s",
            _ => "s",
        }
    }
}

/// One side of a bracket: a value (with the gain it is reached at, over gains), nothing, or
/// not known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End {
    /// The value, and the gain K it was found at (over gains only).
    Value {
        /// The value (s or 1/s).
        value: f64,
        /// The gain K it was found at (over gains only).
        at_gain: Option<f64>,
    },
    /// The search completed and certified nothing.
    NoneCertified,
    /// Every δ > 0 is refuted (the rigid rotation decays slower than β): the truth is none.
    Everything,
    /// The search failed: never read as none.
    Failed,
    /// Not computed in this profile.
    NotComputed,
}

impl End {
    fn of(c: Option<Computed<f64>>) -> Self {
        match c {
            Some(Computed::Certified(value)) => End::Value { value, at_gain: None },
            Some(Computed::NoneCertified) => End::NoneCertified,
            Some(Computed::Failed) => End::Failed,
            None => End::NotComputed,
        }
    }

    fn at(best: Option<(f64, f64)>, computed: bool) -> Self {
        match best {
            Some((k, value)) => End::Value { value, at_gain: Some(k) },
            None if computed => End::NoneCertified,
            None => End::NotComputed,
        }
    }

    fn value(self) -> Option<f64> {
        match self {
            End::Value { value, .. } => Some(value),
            _ => None,
        }
    }

    fn text(self, unit: &str, unreachable: bool) -> String {
        match self {
            End::Value { value, at_gain: Some(k) } => format!("{} {unit} at K = {}", plain(value, 3), sig(k, 2)),
            End::Value { value, at_gain: None } => format!("{} {unit}", plain(value, 3)),
            End::NoneCertified if unreachable => "none found".into(),
            End::NoneCertified => "none".into(),
            End::Everything => "every δ > 0 (rigid rotation slower than β)".into(),
            End::Failed => "search failed".into(),
            End::NotComputed => "not computed (quick profile)".into(),
        }
    }
}

/// One row of the summary's bracket, typed.
#[derive(Debug, Clone, PartialEq)]
pub struct BracketRow {
    /// The case family.
    pub family: Family,
    /// Theorem 2′: certified for the real (nonlinear) loop.
    pub sound: End,
    /// Theorem L: certified for the linearised loop.
    pub linearised: End,
    /// Theorem N (docs/theorem-local.md): certified for the real loop from starts in its region;
    /// `None` where its checker did not run (the column appears once a row has it).
    pub local: Option<End>,
    /// The local theorem's region J* (m²) beside its value.
    pub local_region: Option<f64>,
    /// Proven unreachable from here on (docs/limits.md).
    pub unreachable: End,
    /// What the paper claims for this family.
    pub paper_claim: String,
    /// What the paper simulates for it, beside this toolkit's run of that simulation.
    pub paper_simulated: String,
}

/// The formation and gain of the bracket's rows: Example 1's circle N = 4 at the paper's gain.
const N: usize = 4;

fn gain() -> f64 {
    paper::EXAMPLE1[0].designed_gain
}

/// The findings the bracket reads, each from its own checker.
#[derive(Debug, Clone, Copy, Default)]
struct Sources<'a> {
    corrected: Option<&'a CorrectedFindings>,
    limits: Option<&'a LimitsFindings>,
    theorem_l: Option<&'a TheoremLFindings>,
    theorem2: Option<f64>,
    run: Option<f64>,
}

/// The rows, from the findings of the Theorem 2, Theorem 2′, limits, Theorem L, Theorem N and
/// Section 6 checkers.
pub fn rows(claims: &[ClaimReport]) -> Vec<BracketRow> {
    let sources = Sources {
        corrected: claims.iter().find_map(|c| c.findings.corrected()),
        limits: claims.iter().find_map(|c| c.findings.limits()),
        theorem_l: claims.iter().find_map(|c| c.findings.theorem_l()),
        theorem2: claims.iter().find_map(|c| c.findings.theorem2_interval(N, gain())),
        run: claims.iter().find_map(|c| c.findings.section6_rate(RUN)),
    };
    let local = claims.iter().find_map(|c| c.findings.local());
    Family::ALL.iter().map(|&f| with_local(row(f, sources), local)).collect()
}

/// Theorem N's side of a row, where its checker ran: its δ or β with its region J*; "none"
/// where the rigid rotation is slower than β (nothing can be certified there).
fn with_local(mut row: BracketRow, local: Option<&LocalFindings>) -> BracketRow {
    let Some(local) = local else { return row };
    let (end, region) = match row.family {
        Family::OverGains => match local.best_rate() {
            Some((k, b, j)) => (End::Value { value: b, at_gain: Some(k) }, j),
            None if local.rates.is_empty() => (End::NotComputed, None),
            None => (End::NoneCertified, None),
        },
        f => match local.case(N, gain(), f.tau_mean()) {
            Some(c) => (End::of(Some(c.delta)), c.cost_radius),
            None if row.unreachable == End::Everything => (End::NoneCertified, None),
            None => (End::NotComputed, None),
        },
    };
    row.local = Some(end);
    row.local_region = region;
    row
}

/// The paper's simulated Example 1 run (N = 4, γ = 1) as this toolkit ships it.
const RUN: &str = "example1-n4-gamma1";

fn row(family: Family, sources: Sources<'_>) -> BracketRow {
    let Sources { corrected, limits, theorem_l, theorem2, run } = sources;
    let (lo, hi) = paper::EXAMPLE1_DELAYS;
    let ran = run.map_or("not run".into(), |r| format!("rate {} 1/s here (seeded random delays)", plain(r, 3)));
    let claimed = theorem2.map_or("Theorem 2 not run".to_string(), |d| {
        format!("Theorem 2: δ_max = {} s at any τ̄ (β = {})", plain(d, 3), paper::EXAMPLE1_BETA)
    });
    match family {
        Family::OverGains => BracketRow {
            family,
            sound: End::at(
                limits.and_then(LimitsFindings::best_sound_rate),
                limits.is_some_and(|l| !l.sound_rates.is_empty()),
            ),
            linearised: End::at(
                theorem_l.and_then(TheoremLFindings::best_rate),
                theorem_l.is_some_and(|l| !l.rates.is_empty()),
            ),
            local: None,
            local_region: None,
            unreachable: match limits {
                None => End::NotComputed,
                Some(l) => l.over_gains.map_or(End::Failed, |b| End::Value { value: b, at_gain: None }),
            },
            paper_claim: format!("β = {} at K = {}", paper::EXAMPLE1_BETA, sig(gain(), 2)),
            paper_simulated: format!("converges on {lo}–{hi} s; {ran}"),
        },
        _ => {
            let case = limits.and_then(|l| l.case(N, gain(), family.tau_mean()));
            BracketRow {
                family,
                sound: End::of(corrected.and_then(|c| c.interval_at(N, gain(), family.tau_mean()))),
                linearised: End::of(theorem_l.and_then(|l| l.case(N, gain(), family.tau_mean())).map(|c| c.delta)),
                local: None,
                local_region: None,
                unreachable: match case {
                    None => End::NotComputed,
                    Some(c) if c.rigid_slower_than_beta => End::Everything,
                    Some(c) => c.upper.map_or(End::NoneCertified, |u| End::Value { value: u, at_gain: None }),
                },
                paper_claim: claimed,
                paper_simulated: if family == Family::Mean(0.5 * (lo + hi)) {
                    format!("δ = {} s ({lo}–{hi} s) converges; {ran}", hi - lo)
                } else {
                    "—".into()
                },
            }
        }
    }
}

/// certified / unreachable, "0" where nothing is certified below a proven end, "—" otherwise.
fn ratio(certified: End, unreachable: End) -> String {
    match (certified, unreachable) {
        (End::Value { value: c, .. }, End::Value { value: u, .. }) if c / u >= 0.01 => format!("{:.2}", c / u),
        (End::Value { value: c, .. }, End::Value { value: u, .. }) => plain(c / u, 2),
        (End::NoneCertified, End::Value { .. } | End::Everything) => "0".into(),
        _ => "—".into(),
    }
}

/// The bracket as a table: the local theorem's column only once a row carries it.
pub fn table(rows: &[BracketRow], region: Option<f64>) -> Table {
    let with_local = rows.iter().any(|r| r.local.is_some());
    let region = region.map_or(String::new(), |r| format!(", every start at rest with J(0) < {} H₀", plain(r, 2)));
    let mut header =
        vec!["case family".to_string(), format!("Theorem 2′: real loop{region}"), "Theorem L: linearised loop".into()];
    if with_local {
        header.push("Theorem N (local): real loop, starts at rest with J(0) ≤ J*".into());
    }
    let ratios = if with_local { "certified / unreachable (2′; L; N)" } else { "certified / unreachable (2′; L)" };
    header.extend(["proven unreachable from", ratios, "paper claims", "paper simulates"].map(String::from));
    let rows = rows
        .iter()
        .map(|r| {
            let unit = r.family.unit();
            let mut cells = vec![r.family.label(), r.sound.text(unit, false), r.linearised.text(unit, false)];
            if with_local {
                let region = r.local_region.map_or(String::new(), |j| format!(", J* = {} m²", sig(j, 2)));
                cells.push(r.local.map_or("—".into(), |l| l.text(unit, false) + &region));
            }
            cells.push(r.unreachable.text(unit, true));
            let local =
                r.local.filter(|_| with_local).map_or(String::new(), |l| format!("; {}", ratio(l, r.unreachable)));
            cells.push(format!("{}; {}{local}", ratio(r.sound, r.unreachable), ratio(r.linearised, r.unreachable)));
            cells.push(r.paper_claim.clone());
            cells.push(r.paper_simulated.clone());
            cells
        })
        .collect();
    Table {
        caption: format!(
            "What controller (6) reaches at β = {}: circle N = {N}, K = {} (the paper's design), delays per pair in the interval",
            paper::EXAMPLE1_BETA,
            sig(gain(), 2)
        ),
        header,
        rows,
    }
}

/// Why the paper's simulation meets β where no gain does for every pattern: its delays switch
/// at random, the worst case is one constant delay per pair. `None` when either side is missing
/// or there is nothing to reconcile.
pub fn reconcile(rows: &[BracketRow], run: Option<f64>) -> Option<String> {
    let over = rows.iter().find(|r| r.family == Family::OverGains)?;
    let bound = over.unreachable.value()?;
    let rate = run?;
    let (lo, hi) = paper::EXAMPLE1_DELAYS;
    (rate >= bound).then(|| {
        format!(
            "The Section 6 run {RUN} decays at {} 1/s, above β = {}, although no gain reaches {} 1/s for every delay pattern in {lo}–{hi} s: the proof's worst case is one constant delay per pair (counterexamples/limits.toml replays one at K = {}), while the run's delays switch at random every second and average out. A simulation on random delays is not the worst case and certifies nothing about the interval.",
            plain(rate, 3),
            paper::EXAMPLE1_BETA,
            plain(bound, 3),
            sig(gain(), 2)
        )
    })
}

/// The summary above the claims: the bracket's table and, where the paper's random-delay run
/// beats the proven bound, the note that reconciles the two.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// The bracket as a table.
    pub table: Table,
    /// Why the paper's run meets β where no gain does for every pattern, if it does.
    pub reconciliation: Option<String>,
}

/// The summary's bracket from the findings: the table and the reconciliation of the paper's runs.
pub fn summary(claims: &[ClaimReport]) -> Summary {
    let rows = rows(claims);
    let region = claims.iter().find_map(|c| c.findings.corrected()).and_then(|c| c.region_j0_over_h0);
    let run = claims.iter().find_map(|c| c.findings.section6_rate(RUN));
    Summary { table: table(&rows, region), reconciliation: reconcile(&rows, run) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::findings::{CaseLimit, CorrectedInterval, Findings, LinearisedCase, LinearisedRate, RunRate, SoundRate};

    fn claim(id: &str, findings: Findings) -> ClaimReport {
        let mut c = ClaimReport::new(id, id, "");
        c.findings = findings;
        c
    }

    fn planted() -> Vec<ClaimReport> {
        let k = gain();
        let limits = LimitsFindings {
            cases: vec![
                CaseLimit {
                    n: 4,
                    gain: k,
                    tau_mean: None,
                    upper: Some(69.44),
                    equal_delays: Some(69.44),
                    rigid_slower_than_beta: false,
                },
                CaseLimit {
                    n: 4,
                    gain: k,
                    tau_mean: Some(150.0),
                    upper: Some(0.01),
                    equal_delays: Some(22.3),
                    rigid_slower_than_beta: true,
                },
            ],
            over_gains: Some(6.408e-3),
            sound_rates: vec![
                SoundRate { n: 4, gain: 2.5e-4, beta_max: Computed::Certified(5.09e-4) },
                SoundRate { n: 4, gain: 2.5e-3, beta_max: Computed::NoneCertified },
            ],
            ..LimitsFindings::default()
        };
        let corrected = CorrectedFindings {
            intervals: vec![CorrectedInterval {
                n: 4,
                gain: k,
                tau_mean: None,
                delta_prime_max: Computed::Certified(8.656),
            }],
            region_j0_over_h0: Some(0.25),
            ..CorrectedFindings::default()
        };
        let theorem_l = TheoremLFindings {
            cases: vec![
                LinearisedCase { n: 4, gain: k, tau_mean: None, delta: Computed::Certified(56.0) },
                LinearisedCase { n: 4, gain: k, tau_mean: Some(150.0), delta: Computed::NoneCertified },
            ],
            rates: vec![LinearisedRate { n: 4, gain: 2e-3, beta_max: Computed::Certified(4.0e-3) }],
            ..TheoremLFindings::default()
        };
        let runs = vec![RunRate { scenario: RUN.into(), rate: Some(1.22e-2) }];
        vec![
            claim("limits", Findings::Limits(limits)),
            claim("theorem-l", Findings::TheoremL(theorem_l)),
            claim("theorem2-corrected", Findings::Theorem2Corrected(corrected)),
            claim("section6", Findings::Section6 { statements_checked: 1, statements_reproduced: 1, runs }),
        ]
    }

    #[test]
    fn each_family_row_pairs_the_certified_end_with_the_unreachable_end_of_the_same_findings() {
        let rows = rows(&planted());
        let t = table(&rows, Some(0.25));
        assert_eq!(t.rows.len(), 5);
        let zero = &t.rows[0];
        assert_eq!(&zero[1..5], ["8.66 s", "56.0 s", "69.4 s", "0.12; 0.81"]);
        let at150 = &t.rows[2];
        assert_eq!(at150[1], "not computed (quick profile)", "a missing interval is never none");
        assert_eq!(at150[3], "every δ > 0 (rigid rotation slower than β)");
        let over = &t.rows[4];
        assert_eq!(over[1], "5.09e-4 1/s at K = 2.5e-4");
        assert_eq!(over[2], "4.00e-3 1/s at K = 2.0e-3", "Theorem L's β from its own findings");
        assert_eq!(over[3], "6.41e-3 1/s");
        assert!(t.header[1].contains("J(0) < 0.25 H₀"), "{:?}", t.header);
        assert!(!t.header.iter().any(|h| h.contains("local")), "no local column before the lead's theorem");
    }

    #[test]
    fn the_local_theorem_gets_its_column_once_a_row_carries_it() {
        let mut rows = rows(&planted());
        rows[0].local = Some(End::Value { value: 40.0, at_gain: None });
        let t = table(&rows, None);
        let col = t.header.iter().position(|h| h.contains("local")).expect("the local column");
        assert_eq!(t.rows[0][col], "40.0 s");
        assert_eq!(t.rows[1][col], "—");
    }

    #[test]
    fn a_random_delay_run_above_the_proven_bound_is_reconciled_and_one_below_it_is_not() {
        let claims = planted();
        let rows = rows(&claims);
        let note = reconcile(&rows, Some(1.22e-2)).expect("a run above the bound needs the reconciliation");
        assert!(note.contains("one constant delay per pair") && note.contains("6.41e-3"), "{note}");
        assert!(reconcile(&rows, Some(5e-3)).is_none());
        assert!(summary(&claims).reconciliation.is_some_and(|n| n.starts_with("The Section 6 run")));
    }
}
