//! The Theorem 2′ section's text: its tables, figure, numbers, findings and notes.

use super::cases::{CaseResult, Placement};
use super::coverage::RunCoverage;
use super::designs::CorrectedDesign;
use super::lemmas::{weighted_lemma1, Lemma2Replay};
use super::trials::Fuzzed;
use super::BETA;
use crate::command::Command;
use crate::error::Result;
use crate::evidence::envelope::{EnvelopeTrial, ENVELOPE_SLACK};
use crate::evidence::trials::Start;
use crate::findings::{
    CertifiedRate, Computed, CorrectedDesignFinding, CorrectedFindings, CorrectedInterval, Findings,
};
use crate::paper;
use crate::verdict::plain;
use crate::verdict::{sig, ClaimReport, Figure, FigureKind, Profile, Table};
use pfc_analysis::gains::omega_gain;
use pfc_analysis::lmi::region::{default_h, Region};
use pfc_analysis::Theorem;

pub(super) fn add_fuzz(c: &mut ClaimReport, fuzzed: &[Fuzzed]) {
    let mut rows = Vec::new();
    for (name, o, _) in fuzzed {
        let failed_assumption = o.assumption_failed.unwrap_or(0);
        rows.push(vec![
            name.clone(),
            o.simulations.to_string(),
            format!("{} of {}", o.simulations.saturating_sub(failed_assumption), o.simulations),
            sig(o.worst_metric, 4),
            if o.failed() { "FAILED".into() } else { "passed".into() },
            o.unmeasured.len().to_string(),
        ]);
    }
    c.tables.push(Table {
        caption: "The fuzzer on every certified interval (proptest delay patterns, near-formation starts): Theorem 2′'s conclusion where Assumption 1′ held".into(),
        header: ["case", "simulations", "Assumption 1′ held", "max envelope", "property", "unmeasured"]
            .map(String::from)
            .to_vec(),
        rows,
    });
}

/// The Theorem 2′ findings of a report that [`report`] made.
fn found(c: &mut ClaimReport) -> &mut CorrectedFindings {
    if !matches!(c.findings, Findings::Theorem2Corrected(_)) {
        c.findings = Findings::Theorem2Corrected(CorrectedFindings::default());
    }
    match &mut c.findings {
        Findings::Theorem2Corrected(f) => f,
        _ => unreachable!("set just above"),
    }
}

pub(super) fn add_coverage(c: &mut ClaimReport, coverage: &[RunCoverage]) {
    let mut rows = Vec::new();
    for r in coverage {
        let text = match &r.beta_max {
            Ok(Some(b)) => format!("β_max = {}", sig(*b, 3)),
            Ok(None) => "not covered: no β ≥ 0 certified".into(),
            Err(e) => format!("search failed: {e}"),
        };
        let beta_max = Computed::from_search(r.beta_max.as_ref().map(|b| *b));
        found(c).rates.push(CertifiedRate { n: r.n, gain: r.gain, delays: r.interval, beta_max });
        rows.push(vec![r.run.clone(), format!("[{}, {}]", r.interval.0, r.interval.1), text]);
    }
    c.tables.push(Table {
        caption: "Section 6's runs: the largest β Theorem 2′ certifies for each (`max-rate`, default H)".into(),
        header: ["run", "delays [s]", "Theorem 2′"].map(String::from).to_vec(),
        rows,
    });
}

pub(super) fn add_designs(c: &mut ClaimReport, designs: &[CorrectedDesign]) {
    let mut rows = Vec::new();
    let mut k_series = Vec::new();
    let mut d_series = Vec::new();
    for CorrectedDesign { n, beta, tau_mean, design: d } in designs {
        let placement = tau_mean.map_or("τ_lo = 0".to_string(), |t| format!("τ̄ = {t} s"));
        let (k, delta) = match d {
            Ok(Some((k, delta))) => {
                if tau_mean.is_none() {
                    k_series.push((*n as f64, *k * 1e3));
                    d_series.push((*n as f64, *delta));
                }
                (sig(*k, 3), sig(*delta, 4))
            }
            Ok(None) => ("none certified".into(), "-".into()),
            Err(e) => (format!("failed: {e}"), "-".into()),
        };
        let gain = Computed::from_search(d.as_ref().map(|x| x.map(|x| x.0)));
        found(c).designs.push(CorrectedDesignFinding { n: *n, beta: *beta, tau_mean: *tau_mean, k: gain });
        rows.push(vec![n.to_string(), sig(*beta, 2), placement, k, delta]);
    }
    c.tables.push(Table {
        caption: "The corrected design (`synthesize --theorem corrected --tau-mean 150`, `--tau-lo 0`): the gain maximising δ′_max"
            .into(),
        header: ["N", "β [1/s]", "placement", "K′ [1/s]", "δ′_max [s]"].map(String::from).to_vec(),
        rows,
    });
    c.figures.push(Figure {
        file: "theorem2-corrected-design.svg".into(),
        title: "Corrected design from τ_lo = 0, β = 0.01: K′ [1e-3/s] and δ′_max [s] vs N".into(),
        x_label: "N".into(),
        y_label: "K′ × 1e3 [1/s], δ′_max [s]".into(),
        log_y: false,
        kind: FigureKind::Lines,
        series: vec![("K′ × 1e3".into(), k_series), ("δ′_max".into(), d_series)],
    });
}

pub(super) fn report(profile: Profile, results: &[CaseResult]) -> ClaimReport {
    let mut c = ClaimReport::new(
        "theorem2-corrected",
        "Theorem 2′ (corrected)",
        "If Ω′ ≺ 0 (docs/theorem2-corrected.md, (T′7)) for K, β and the delay interval [τ_lo, τ_hi], then every run of (1) + (6) with γ = 1, delays in [τ_lo, τ_hi] and the initial history q(s) = q(0), u(s) = 0 satisfies J(t) ≤ e^(-2βt) J(0) for as long as Assumption 1′ holds (the mean of |v^τ_i| and |v| is at least H, |v| > 0, for every agent); with H < H₀/2 (default H₀/4) that is every t ≥ 0 for every start with J(0) < H₀(1 − 2H/H₀)² (Corollary 2′).",
    );
    let trials: Vec<&EnvelopeTrial> = results.iter().flat_map(|r| &r.trials).collect();
    let holding: Vec<&&EnvelopeTrial> = trials.iter().filter(|t| t.assumption_holds()).collect();
    let worst_envelope = holding.iter().map(|t| t.envelope).fold(0.0f64, f64::max);
    let certified_cases = results.iter().filter(|r| r.certified.value().is_some()).count();
    let slowest = holding.iter().filter_map(|t| t.rate).fold(f64::INFINITY, f64::min);
    let slowest = slowest.is_finite().then_some(slowest);
    c.key_number = format!(
        "{certified_cases} of {} cases certified at β = {BETA}; slowest rate of ‖ē‖ in the {} trials where Assumption 1′ held (of {}): {}",
        results.len(),
        holding.len(),
        trials.len(),
        slowest.map_or("none fitted".into(), |r| format!("{} 1/s = {:.2} β", plain(r, 3), r / BETA)),
    );
    c.method = format!(
        "For each case and placement, δ′_max from the fast search on the decomposed Ω′ (every certificate checked rigorously against the literal Ω′). At δ′_max: {} trials per start (constant delays at either bound, random switching at 0.1δ and one step, one-step and slow square waves, the greedy adversary every 1 and 100 steps, one constant delay per pair at alternating ends run for the rigid mode's horizon, up to 3000 s), from near the formation (1.2 × the shape, turned, ±0.3 m), from the shrunken shape (0.7 ×, turned, ±0.3 m; half the kinds) — both inside the region J(0) < H₀/4, where Corollary 2′ says Assumption 1′ never fails — and from the paper's random start; each checked for J(t) ≤ e^(-2βt)J(0) at every step before Assumption 1′ first fails (slack {ENVELOPE_SLACK}; a run that leaves the assumption is tested up to then, not discarded), Assumption 1′ at every step (default H = H₀/4, H₀ = Σ‖c_ji‖²), and Lemma 2′'s bound ‖ρ_i‖ ≤ ‖v^τ_i − v‖ with ρ from the controller's own α^τ_i. Constant-delay roots by Newton's method from a grid (11 delays across the interval); the equal-constant-delay bound by bisection to 0.5 % (a ceiling only for equal constant delays); the proven upper end over per-pair constant delays and an obstruction search at every certified interval by docs/limits.md. Budgets of the {} profile.",
        profile.pick(9, 9),
        profile.label()
    );
    // shown: the rows where an interval could exist; those where the rigid rotation is slower
    // than β (nothing can be certified) are in the CSV
    let all = case_table(results);
    let mut shown = all.clone();
    shown.rows =
        results.iter().zip(&all.rows).filter(|(r, _)| !r.rigid_slower_than_beta).map(|(_, row)| row.clone()).collect();
    shown.caption = format!(
        "{} (where the rigid rotation is slower than β nothing can be certified: those rows in the CSV)",
        all.caption
    );
    c.tables.push(shown);
    c.tables.push(all);
    c.tables.push(trial_table(results));
    let (lemma1_worst, lemma1_lo) = weighted_lemma1(BETA, paper::EXAMPLE1_DELAYS.0, paper::EXAMPLE1_DELAYS.1, 3);
    let rho_worst = holding.iter().map(|t| t.rho_ratio).fold(0.0f64, f64::max);
    // the weighted gains and the ρ bound are in the notes below, with their meaning
    c.show_real("largest J(t)e^(2βt)/J(0) where Assumption 1′ held (1: at t = 0)", worst_envelope, "");
    c.show_count("trials", trials.len());
    c.show_count("trials along which Assumption 1′ held", holding.len());
    let intervals = results
        .iter()
        .map(|r| CorrectedInterval {
            n: r.case.formation.n(),
            gain: r.case.gain,
            tau_mean: r.placement.tau_mean(),
            delta_prime_max: r.certified.map(|x| x.0),
        })
        .collect();
    c.findings = Findings::Theorem2Corrected(CorrectedFindings {
        intervals,
        weighted_lemma1_max_over_g: lemma1_worst,
        weighted_lemma1_tau_lo_constant_over_g: lemma1_lo,
        rho_bound_max_ratio: rho_worst,
        max_envelope: worst_envelope,
        slowest_rate: slowest,
        region_j0_over_h0: results.first().and_then(|r| {
            let f = &r.case.formation;
            Region::of(f, default_h(f, Theorem::Corrected)).j0_below.map(|b| b / f.assumption1_sum_at_target())
        }),
        ..CorrectedFindings::default()
    });
    c.notes.push(format!(
        "Weighted Lemma 1 (T′3), [120, 180] s, β = {BETA}: the largest gain over the input and delay families is {} × g_ω(β) (never above 1), and the constant input with τ ≡ τ_lo reaches {} × g_ω(β) (g_ω = {}); the unweighted bound 1 of the paper is exceeded by the factor g_ω.",
        sig(lemma1_worst, 5),
        sig(lemma1_lo, 5),
        sig(omega_gain(BETA, paper::EXAMPLE1_DELAYS.0, paper::EXAMPLE1_DELAYS.1), 5)
    ));
    c.notes.push(format!(
        "Lemma 2′: the largest ‖ρ_i‖/‖v^τ_i − v‖ over every step of every trial where Assumption 1′ held at that step is {} (≤ 1, as the Dunkl–Williams inequality requires).",
        sig(rho_worst, 5)
    ));
    let paper_starts: Vec<&&EnvelopeTrial> = trials.iter().filter(|t| t.start == Start::Paper).collect();
    let needed = paper_starts.iter().map(|t| t.assumption).fold(f64::INFINITY, f64::min);
    if needed.is_finite() {
        c.notes.push(format!(
            "Assumption 1′ on the paper's own runs (random start, D_max = 15 m): it held along {} of {} of them at the default H = H₀/4; the smallest ½(|v^τ_i| + |v|)/H seen is {}, so those runs need H ≲ {} × H₀/4 = {} Σ‖c_ji‖², which weakens the ρ bound by the same factor.",
            paper_starts.iter().filter(|t| t.assumption_holds()).count(),
            paper_starts.len(),
            plain(needed, 2),
            plain(needed, 2),
            plain(needed * 0.25, 2)
        ));
    }
    c.notes.push(
        "No interval is certified at τ̄ = 75, 150 or 300 s with β = 0.01: the lag channel's loop gain, about NKτ_hi·g_λ(β) times the shape factor, exceeds 1 there. Theorem 2′ is sound but conservative; `pfc max-rate` gives the β it certifies for a known interval (see the Section-6 table).".into(),
    );
    c.figures.push(delta_figure(results));
    c.commands = vec![
        Command::test("pfc-verify", "theorem2_corrected::"),
        Command::pfc(["max-delay", "--n", "4", "--gain", "5e-3", "--beta", "0.01", "--tau-lo", "0"]),
        Command::pfc(["max-rate", "--n", "4", "--gain", "2.5e-4", "--tau-lo", "120", "--tau-hi", "180"]),
    ];
    c
}

fn case_table(results: &[CaseResult]) -> Table {
    Table {
        caption: "Theorem 2′ at β = 0.01: certified interval, the end proven unreachable (per-pair constant delays), the gap; the equal-delay bound is in the limits section".into(),
        header: [
            "case",
            "placement",
            "δ′_max [s]",
            "interval [s]",
            "proven unreachable from δ [s]",
            "δ′/upper",
            "paper's δ_max [s]",
            "slowest constant-delay rate [1/s]",
            "failures",
        ]
        .map(String::from)
        .to_vec(),
        rows: results
            .iter()
            .map(|r| {
                let (d, interval) = match r.certified.value() {
                    Some((d, lo, hi)) => (plain(d, 3), format!("[{}, {}]", plain(lo, 3), plain(hi, 3))),
                    None => ("none".into(), "-".into()),
                };
                let upper = match r.upper {
                    _ if r.rigid_slower_than_beta => "every δ > 0 (rigid rotation slower than β)".into(),
                    Some(u) => plain(u, 3),
                    None => "none found".into(),
                };
                let ratio = match (r.certified.value(), r.upper) {
                    (Some((d, _, _)), Some(u)) => plain(d / u, 2),
                    (None, Some(_)) => "0".into(),
                    _ => "-".into(),
                };
                let rate =
                    r.constant.map_or("-".into(), |(rate, tau)| format!("{} at τ = {} s", sig(rate, 3), plain(tau, 3)));
                let paper = r.paper.map_or("none".into(), |p| {
                    let above = r.rigid_slower_than_beta || r.upper.is_some_and(|u| p > u);
                    format!("{}{}", plain(p, 3), if above { " (in the unreachable range)" } else { "" })
                });
                vec![
                    r.case.name.to_string(),
                    r.placement.label(),
                    d,
                    interval,
                    upper,
                    ratio,
                    paper,
                    rate,
                    r.failures.len().to_string(),
                ]
            })
            .collect(),
    }
}

fn trial_table(results: &[CaseResult]) -> Table {
    let mut rows = Vec::new();
    for r in results.iter().filter(|r| r.certified.value().is_some()) {
        for start in [Start::NearFormation, Start::Shrunken, Start::Paper] {
            let ts: Vec<&EnvelopeTrial> = r.trials.iter().filter(|t| t.start == start).collect();
            let holding: Vec<&&EnvelopeTrial> = ts.iter().filter(|t| t.assumption_holds()).collect();
            let env = holding.iter().map(|t| t.envelope).fold(0.0f64, f64::max);
            let min_rate = holding.iter().filter_map(|t| t.rate).fold(f64::INFINITY, f64::min);
            let min_a1 = ts.iter().map(|t| t.assumption).fold(f64::INFINITY, f64::min);
            rows.push(vec![
                r.case.name.to_string(),
                r.placement.label(),
                start.label().into(),
                format!("{} of {}", holding.len(), ts.len()),
                if holding.is_empty() { "-".into() } else { sig(env, 4) },
                if holding.is_empty() || !min_rate.is_finite() { "-".into() } else { sig(min_rate, 4) },
                sig(min_a1, 3),
            ]);
        }
    }
    Table {
        caption: "Trials at δ′_max: Assumption 1′ along the run, the envelope J(t)e^(2βt)/J(0) (must stay ≤ 1) and the slowest fitted rate of ‖ē‖ (β = 0.01) over the trials where it held".into(),
        header: ["case", "placement", "start", "Assumption 1′ held", "max envelope", "slowest rate [1/s]", "min A1′ ratio"]
            .map(String::from)
            .to_vec(),
        rows,
    }
}

/// δ against τ̄ for every case: Theorem 2′, the equal-delay bound, the proven upper end and
/// the paper's Theorem 2, each in its role's look (the style table), one marker shape per
/// case, samples as markers only (nothing is known between them), "none" as a gap, and where
/// every δ > 0 is refuted a shaded bar. An interval from τ_lo = 0 of width δ sits at τ̄ = δ/2,
/// on the line δ = 2τ̄.
fn delta_figure(results: &[CaseResult]) -> Figure {
    use crate::style::{Band, BandKind, Legend, Look, Role, Styled};
    type Kind = (Role, &'static str, fn(&CaseResult) -> Option<f64>);
    let kinds: [Kind; 4] = [
        (Role::Theorem2Prime, "Theorem 2′ certifies below (real loop)", |r| r.certified.value().map(|c| c.0)),
        (Role::EqualDelays, "proven unreachable above, equal delays only", |r| {
            r.ceiling.clone().ok().flatten().filter(|_| !r.rigid_slower_than_beta)
        }),
        (Role::Unreachable, "proven unreachable above (per-pair delays)", |r| {
            r.upper.filter(|_| !r.rigid_slower_than_beta)
        }),
        (Role::PaperTheorem2, "the paper's Theorem 2 (refuted)", |r| r.paper),
    ];
    let names: Vec<&str> =
        results.iter().map(|r| r.case.name.as_str()).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    let at = |r: &CaseResult, v: f64| match r.placement {
        Placement::Mean(t) => (t, v),
        Placement::FromZero => (v / 2.0, v),
    };
    let mut series = Vec::new();
    let mut looks = Vec::new();
    let mut bands = Vec::new();
    let top = 1.1 * results.iter().flat_map(|r| kinds.iter().filter_map(|k| k.2(r))).fold(0.0, f64::max);
    for (k, name) in names.iter().enumerate() {
        let mine: Vec<&CaseResult> = results.iter().filter(|r| r.case.name == *name).collect();
        for (role, kind, value) in &kinds {
            series.push((format!("{name}: {kind}"), mine.iter().filter_map(|r| value(r).map(|v| at(r, v))).collect()));
            looks.push(Look::markers(*role).case(k));
        }
        for r in mine.iter().filter(|r| r.rigid_slower_than_beta) {
            if let Placement::Mean(t) = r.placement {
                bands.push(Band { panel: 0, kind: BandKind::Refuted, x: t, lo: 0.0, hi: (2.0 * t).min(top) });
            }
        }
    }
    series.push(("δ ≤ 2τ̄".into(), vec![(0.0, 0.0), (top / 2.0, top)]));
    looks.push(Look::line(Role::Limit));
    let mut legend: Vec<(Legend, String)> =
        kinds.iter().map(|(role, kind, _)| (Legend::Look(Look::markers(*role)), kind.to_string())).collect();
    legend.extend(names.iter().enumerate().map(|(k, name)| (Legend::Case(k), name.to_string())));
    legend.push((Legend::Look(Look::line(Role::Limit)), "δ ≤ 2τ̄: the interval starts at τ_lo ≥ 0".into()));
    legend.push((Legend::Band(BandKind::Refuted), "every δ > 0 proven unreachable (rigid rotation)".into()));
    Figure {
        file: "theorem2-corrected-delta.svg".into(),
        title: "δ against τ̄ (β = 0.01): Theorem 2′, the bounds from above, the paper; missing marks: none".into(),
        x_label: "mean delay τ̄ [s]".into(),
        y_label: "δ [s]".into(),
        log_y: false,
        kind: FigureKind::Styled(Box::new(Styled { looks, bands, legend, ..Styled::default() })),
        series,
    }
}

pub(super) fn add_lemma2_counterexample(c: &mut ClaimReport, r: &Result<Lemma2Replay>) {
    match r {
        Ok(replay) => {
            c.notes.push(format!(
                "The committed Lemma-2 counterexample (where ‖ρ_i‖/‖ξ_i‖ of (20) reaches 3.0, H = {}): Lemma 2′'s ratio ‖ρ_i‖/‖v^τ_i − v‖ is at most {} at the steps where Assumption 1′ holds; the smallest ½(|v^τ_i| + |v|)/H along the run is {}{}.",
                sig(replay.h, 6),
                sig(replay.rho_ratio, 4),
                sig(replay.min_assumption_ratio, 3),
                if replay.min_assumption_ratio < 1.0 { ", so Assumption 1′ fails on part of that run and the theorem makes no claim there" } else { "" }
            ));
        }
        Err(e) => c.notes.push(format!("The committed Lemma-2 counterexample could not be replayed: {e}.")),
    }
}
