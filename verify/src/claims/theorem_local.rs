//! Theorem N (docs/theorem-local.md): Theorem L's certificate extended to the real closed loop,
//! checked against the delayed simulator of (1) + (6)–(8).
//!
//! For each report case (and, for N = 4, at fractions of the largest δ: the trade of δ for c′
//! and region) the certificate is re-checked and its region proven ([`local_region`]); the
//! certified δ is compared with the proven-unreachable end of the same case; and the real loop
//! is run from starts at rest **on the region's edge** (`‖y(0)‖ = r*`) under constant delays at
//! either end, one per pair at alternating ends, and the greedy adversary. Each run is judged by
//! the envelope `J(t) ≤ c′² e^{−2βt} J(0)` and by its rate: the decay rate of `√J` fitted over
//! the run's second half must not be below `β(1 − RATE_TOLERANCE)`. The largest observed
//! `e^{βt}‖y(t)‖/‖y(0)‖` is c′'s lower side: no valid constant is below it.

use crate::command::Command;
use crate::evidence::adversary::GreedyAdversary;
use crate::evidence::linear::{CaseBounds, Linearised, RatePoint, L_STEPS};
use crate::evidence::linearised_search::largest_delta;
use crate::evidence::placement::{cases, Placement};
use crate::evidence::shared::SharedEvidence;
use crate::evidence::trials::{horizon, slow_mode_horizon, Case};
use crate::findings::{Computed, Findings, LocalCase, LocalFindings};
use crate::paper;
use crate::verdict::{plain, sig, ClaimReport, Counterexample, Profile, Table, Tally};
use pfc_analysis::limits::upper::{delay_upper_end, DeltaSearch, DeltaUpper};
use pfc_analysis::linear::local::{local_region, LocalOptions, LocalRegion};
use pfc_analysis::linear::theorem_l::{certify, CertifyOptions, LinearisedCertificate};
use pfc_models::metrics::{error_norm_sq, fitted_decay_rate};
use pfc_models::{
    simulate, simulate_pattern, Controller, DelayBounds, DelayPattern, Formation, Frames, InitialHistory,
    PerpConvention, SimOptions, System, Vec2,
};

/// The decay rate of every case.
pub const BETA: f64 = paper::EXAMPLE1_BETA;

/// The fractions of the largest δ at which the N = 4 certificates are traded for c′ and region.
pub const FRACTIONS: [f64; 4] = [1.0, 0.9, 0.75, 0.5];

/// A run's fitted rate may fall this fraction below β (the fit of a sampled, oscillating
/// envelope over a finite window): small against β, and large against nothing else.
pub const RATE_TOLERANCE: f64 = 0.05;

/// One certificate of one case: the interval, its region, the upper end of the case.
#[derive(Debug, Clone)]
pub struct Row {
    /// The case and placement.
    pub case: String,
    /// N.
    pub n: usize,
    /// K (1/s).
    pub gain: f64,
    /// τ̄ of the placement (`None`: from τ_lo = 0).
    pub tau_mean: Option<f64>,
    /// The fraction of the largest certified δ.
    pub fraction: f64,
    /// The certificate (`None`: none certified at this fraction).
    pub certificate: Option<LinearisedCertificate>,
    /// Its region, or why none.
    pub region: Option<Result<LocalRegion, String>>,
    /// The case's proven-unreachable δ (s), if one was proven.
    pub upper: Option<f64>,
    /// The upper end's search failed: its error (then `upper` is `None` for that reason).
    pub upper_failure: Option<String>,
    /// The rigid rotation is slower than β: nothing can be certified.
    pub rigid_slower: bool,
}

impl Row {
    fn delta(&self) -> Option<f64> {
        self.certificate.as_ref().map(|c| c.tau_hi - c.tau_lo)
    }

    fn region_ok(&self) -> Option<&LocalRegion> {
        self.region.as_ref()?.as_ref().ok()
    }
}

/// One run of the real loop from the region's edge.
#[derive(Debug, Clone)]
pub struct Trial {
    /// The case and fraction.
    pub case: String,
    /// The delays.
    pub delays: String,
    /// `max_t J(t)e^{2βt}/J(0)` and the fitted decay rate of √J over the second half, or the error.
    pub outcome: Result<(f64, Option<f64>), String>,
    /// c′² of the certificate.
    pub j_constant: f64,
    /// The rate it is judged at (1/s).
    pub beta: f64,
    /// The horizon (s).
    pub duration: f64,
}

/// Example 1's 120–180 s: the largest β Theorem N certifies over a gain grid, with its region.
#[derive(Debug, Clone)]
pub struct RateRow {
    /// K (1/s).
    pub gain: f64,
    /// The certificate at the largest β.
    pub certificate: Option<LinearisedCertificate>,
    /// Its region.
    pub region: Option<Result<LocalRegion, String>>,
}

/// The claim, on the run's shared evidence: Theorem L's certificates and the upper ends where
/// the `limits` checker computed them (the same searches), its own elsewhere.
pub fn check(evidence: &SharedEvidence) -> ClaimReport {
    let profile = evidence.profile();
    let linear = evidence.linear();
    let rows = rows(profile, &linear.brackets);
    let trials = trials(profile, &rows);
    let rates = rate_rows(&linear.rates);
    report(profile, &rows, &trials, &rates)
}

/// The certificates of the circles N = 4, 6, 8 from τ_lo = 0 (N = 4 also at τ̄ = 75 s in the full
/// profile): the largest δ, and for N = 4 the fractions of it. The upper end and Theorem L's
/// largest δ come from `shared`'s bracket of the same case and placement where it has them.
pub fn rows(profile: Profile, shared: &[CaseBounds]) -> Vec<Row> {
    let mut out = Vec::new();
    // the twelve-agent shape's certificates are Theorem L's section's (the same search, 40 s more here)
    for case in cases(profile).into_iter().filter(|c| c.formation.n() <= 8) {
        // τ̄ = 75 s for N = 4 only in the full profile: the larger cases' searches cost tens of seconds each
        let both = case.formation.n() == 4 && profile.pick(false, true);
        let placements =
            if both { vec![Placement::FromZero, Placement::Mean(75.0)] } else { vec![Placement::FromZero] };
        for &placement in &placements {
            let bracket = shared.iter().find(|b| b.case.name == case.name && b.placement == placement);
            let upper = match bracket {
                Some(b) => b.upper.clone().map_err(|e| e.to_string()),
                None => delay_upper_end(&case.formation, case.gain, BETA, placement.frame(), DeltaSearch::DEFAULT)
                    .map_err(|e| e.to_string()),
            };
            let upper_failure = upper.as_ref().err().cloned();
            let upper = upper.ok();
            let rigid_slower = matches!(upper, Some(DeltaUpper::Refuted { rigid_slower_than_beta: true, .. }));
            let upper = upper.as_ref().and_then(DeltaUpper::delta);
            let best = match bracket.map(|b| &b.linearised) {
                Some(Linearised::Certified(c)) => Some(c.clone()),
                Some(Linearised::NoneCertified) => None,
                Some(Linearised::NotComputed) | None => {
                    largest_delta(&case.formation, case.gain, BETA, placement.frame(), L_STEPS)
                }
            };
            let largest = best.as_ref().map(|c| c.tau_hi - c.tau_lo);
            let fractions: &[f64] = if case.formation.n() == 4 { &FRACTIONS } else { &FRACTIONS[..1] };
            for &fraction in fractions {
                let certificate = if fraction == 1.0 {
                    best.clone()
                } else {
                    largest.and_then(|d| at_fraction(&case, placement, d * fraction))
                };
                let region =
                    certificate.as_ref().map(|c| local_region(c, LocalOptions::DEFAULT).map_err(|e| e.to_string()));
                out.push(Row {
                    case: format!("{}, {}", case.name, placement.label()),
                    n: case.formation.n(),
                    gain: case.gain,
                    tau_mean: placement.tau_mean(),
                    fraction,
                    certificate,
                    region,
                    upper,
                    upper_failure: upper_failure.clone(),
                    rigid_slower,
                });
            }
        }
    }
    out
}

fn at_fraction(case: &Case, placement: Placement, delta: f64) -> Option<LinearisedCertificate> {
    let (lo, hi) = placement.bounds(delta)?;
    certify(&case.formation, case.gain, BETA, DelayBounds::new(lo, hi).ok()?, CertifyOptions::DEFAULT)
}

/// Runs from the region's edge at every N = 4 certificate with a region.
pub fn trials(profile: Profile, rows: &[Row]) -> Vec<Trial> {
    let mut out = Vec::new();
    for row in rows.iter().filter(|r| r.n == 4) {
        let (Some(cert), Some(region)) = (&row.certificate, row.region_ok()) else { continue };
        let Ok(bounds) = DelayBounds::new(cert.tau_lo, cert.tau_hi) else { continue };
        let formation = formation_of(cert);
        let dt = 0.25;
        let duration = horizon(slow_mode_horizon(&formation, cert.gain, bounds, BETA).min(1500.0), bounds.hi(), dt);
        let runs = profile.pick(2, 4);
        for delays in run_kinds(bounds, formation.pairs().len()).into_iter().take(runs) {
            let outcome = run(&formation, cert, region.radius, &delays, duration, dt);
            out.push(Trial {
                case: format!("{}, {} δ", row.case, plain(row.fraction, 2)),
                delays: delays.label(),
                outcome,
                j_constant: region.j_constant,
                beta: BETA,
                duration,
            });
        }
    }
    out
}

/// The delays of a trial.
#[derive(Debug, Clone)]
pub enum Delays {
    /// A pattern.
    Pattern(DelayPattern),
    /// The greedy adversary deciding every this many steps.
    Greedy(usize),
}

impl Delays {
    fn label(&self) -> String {
        match self {
            Delays::Pattern(DelayPattern::Constant { tau }) => format!("all τ = {} s", sig(*tau, 3)),
            Delays::Pattern(DelayPattern::PerPair { .. }) => "per pair, alternating ends".into(),
            Delays::Pattern(_) => "pattern".into(),
            Delays::Greedy(every) => format!("greedy adversary, every {every} steps"),
        }
    }
}

fn run_kinds(bounds: DelayBounds, pairs: usize) -> Vec<Delays> {
    let alternating = (0..pairs).map(|p| if p % 2 == 0 { bounds.lo() } else { bounds.hi() }).collect();
    vec![
        Delays::Pattern(DelayPattern::PerPair { taus: alternating }),
        Delays::Greedy(40),
        Delays::Pattern(DelayPattern::Constant { tau: bounds.hi() }),
        Delays::Pattern(DelayPattern::Constant { tau: bounds.lo() }),
    ]
}

fn formation_of(cert: &LinearisedCertificate) -> Formation {
    Formation::from_points(cert.points.iter().map(|p| Vec2::new(p[0], p[1])).collect()).expect("a checked certificate")
}

/// A start at rest with `‖y(0)‖ = √(J(0)/(2N)) = size`: the target stretched along x, turned
/// and moved (J sees neither).
pub fn edge_start(f: &Formation, size: f64) -> Vec<Vec2> {
    let stretched = |s: f64| -> Vec<Vec2> { f.points().iter().map(|c| Vec2::new(c.x * (1.0 + s), c.y)).collect() };
    let y_of = |s: f64| (error_norm_sq(&stretched(s), f) / (2.0 * f.n() as f64)).sqrt();
    let mut s = 1e-3;
    for _ in 0..60 {
        s *= size / y_of(s);
    }
    let (sin, cos) = 0.3f64.sin_cos();
    stretched(s).iter().map(|p| Vec2::new(cos * p.x - sin * p.y + 2.0, sin * p.x + cos * p.y - 1.0)).collect()
}

/// One run: `max J e^{2βt}/J(0)` and the fitted rate of √J over the second half (above 1e-9 of
/// its start, where rounding does not yet show).
pub fn run(
    f: &Formation,
    cert: &LinearisedCertificate,
    size: f64,
    delays: &Delays,
    duration: f64,
    dt: f64,
) -> Result<(f64, Option<f64>), String> {
    let bounds = DelayBounds::new(cert.tau_lo, cert.tau_hi).map_err(|e| e.to_string())?;
    let system = System {
        initial: edge_start(f, size),
        frames: Frames::seeded(f.n(), 3),
        controller: Controller::new(cert.gain, 1.0, PerpConvention::Corrected, bounds).map_err(|e| e.to_string())?,
        history: InitialHistory::AtRest,
        duration,
        dt,
        formation: f.clone(),
    };
    let tr = match delays {
        Delays::Pattern(p) => simulate_pattern(&system, p, bounds, SimOptions::default()),
        Delays::Greedy(every) => {
            simulate(&system, &mut GreedyAdversary::new(f.clone(), bounds, *every), SimOptions::default())
        }
    }
    .map_err(|e| e.to_string())?;
    if tr.diverged() {
        return Err("diverged".into());
    }
    let j0 = error_norm_sq(&tr.positions(0), f);
    let samples: Vec<(f64, f64)> =
        (0..tr.steps()).step_by(4).map(|k| (tr.time(k), error_norm_sq(&tr.positions(k), f))).collect();
    let envelope = samples.iter().map(|(t, j)| j * (2.0 * cert.beta * t).exp() / j0).fold(0.0, f64::max);
    let roots: Vec<(f64, f64)> = samples.iter().map(|(t, j)| (*t, j.sqrt())).collect();
    let rate = fitted_decay_rate(&roots, 0.5 * duration, 1e-9 * j0.sqrt());
    Ok((envelope, rate))
}

/// β on Example 1's 120–180 s over the rate curve's gains (N = 4): Theorem L's certificate at
/// the largest β of each gain, and its region.
pub fn rate_rows(curve: &[RatePoint]) -> Vec<RateRow> {
    curve
        .iter()
        .map(|p| {
            let region =
                p.certificate.as_ref().map(|c| local_region(c, LocalOptions::DEFAULT).map_err(|e| e.to_string()));
            RateRow { gain: p.gain, certificate: p.certificate.clone(), region }
        })
        .collect()
}

/// The claim from its evidence (public for tests that plant errors in it).
pub fn report(profile: Profile, rows: &[Row], trials: &[Trial], rates: &[RateRow]) -> ClaimReport {
    let mut c = ClaimReport::new(
        "theorem-n",
        "Theorem N (local, the real loop)",
        "If a Theorem L certificate passes its check and the bootstrap of docs/theorem-local.md closes at a radius r*, then every solution of the closed loop (1) + (6)–(8) itself (γ = 1, predictor bounds τ_lo, τ_hi, frames fixed in time) with delays in [τ_lo, τ_hi] and a start at rest with J(0) ≤ J* = 2N r*² satisfies J(t) ≤ c′² e^(−2βt) J(0) for all t ≥ 0.",
    );
    let mut t = Tally::new();
    judge_rows(&mut t, rows);
    judge_trials(&mut t, trials);
    let certified = rows.iter().filter(|r| r.fraction == 1.0 && r.region_ok().is_some()).count();
    t.doubt_if(certified == 0, || "Theorem N certified no case".into());
    t.doubt_if(trials.is_empty(), || "no trial was run".into());
    c.verdict = t.decide();
    let lower_side = trials.iter().filter_map(|t| t.outcome.as_ref().ok().map(|o| o.0.sqrt())).fold(0.0, f64::max);
    let slowest = trials.iter().filter_map(|t| t.outcome.as_ref().ok().and_then(|o| o.1)).fold(f64::INFINITY, f64::min);
    c.key_number = format!(
        "{certified} of {} cases certified for the real loop at β = {BETA}; over {} runs from the region's edge the slowest fitted rate is {} 1/s (β = {BETA}) and the largest e^(βt)‖y(t)‖/‖y(0)‖ is {} (c′'s lower side)",
        rows.iter().filter(|r| r.fraction == 1.0).count(),
        trials.len(),
        plain(slowest, 3),
        plain(lower_side, 3)
    );
    c.method = format!(
        "Theorem L's δ by doubling from 1 s and bisection to 2 % (no ceiling from the upper end, so that the comparison with it can fail); for N = 4 also certificates at {} of the largest δ. Each certificate re-checked by Theorem L's proof checker, then the bootstrap of docs/theorem-local.md in ball arithmetic (ε = {}: c′ ≤ 1.25 c_L). Against it: the proven upper end of the same case, and runs of the real loop from a start at rest on the region's edge (‖y(0)‖ = r*, the target stretched, turned and moved) under {} delay families (per-pair constant at alternating ends, the greedy adversary, constant at either end), dt = 0.25 s, horizon three e-foldings of the rigid mode's excess over β (300–1500 s), each judged by J(t)e^(2βt)/J(0) ≤ c′² and by its fitted rate (√J over the second half) ≥ β(1 − {RATE_TOLERANCE}). Budgets of the {} profile.",
        FRACTIONS.map(|f| plain(f, 2)).join(", "),
        LocalOptions::DEFAULT.inflation,
        profile.pick(2, 4),
        profile.label()
    );
    c.tables.push(trade_table(rows));
    c.tables.push(rate_table(rates));
    c.tables.push(trial_table(trials));
    c.shown_table = Some(0);
    c.findings = Findings::Local(LocalFindings { cases: local_cases(rows), rates: local_rates(rates) });
    c.notes = vec![
        "The region is small: r* is set by the second-order remainder fed through the same small-gain loop (docs/theorem-local.md §5), and grows where Theorem L's margin 1 − θ is large (smaller δ). It is a proven region, not an estimate of the true basin: the runs from 100 r* in analysis/tests/suite/theorem_local.rs decay as well.".into(),
        "c′ bounds ‖y(t)‖e^(βt)/‖y(0)‖ for every delay pattern; its lower side is the largest value the runs observed. The settling time ln(c′)/β is when the bound on J falls below J(0).".into(),
    ];
    c.commands = vec![
        Command::pfc("max-delay --n 4 --gain 5e-3 --beta 0.01 --tau-lo 0 --theorem local".split(' ')),
        Command::test("pfc-verify", "theorem_local"),
    ];
    c
}

fn judge_rows(t: &mut Tally, rows: &[Row]) {
    for row in rows {
        if let Some(e) = &row.upper_failure {
            t.doubt(format!(
                "{}: the proven upper end's search failed ({e}), so δ was not checked against it",
                row.case
            ));
        }
        let Some(delta) = row.delta() else { continue };
        if row.rigid_slower {
            t.refute(described(format!("{}: certified where the rigid rotation is slower than β", row.case)));
        }
        if let Some(u) = row.upper.filter(|&u| delta > u) {
            t.refute(described(format!(
                "{}: certifies δ = {} s above the proven upper end {} s",
                row.case,
                sig(delta, 4),
                sig(u, 4)
            )));
        }
        if let Some(Err(e)) = &row.region {
            t.doubt(format!("{} at {} δ: no region ({e})", row.case, sig(row.fraction, 2)));
        }
    }
}

fn judge_trials(t: &mut Tally, trials: &[Trial]) {
    for tr in trials {
        match &tr.outcome {
            Err(e) => t.doubt(format!("{}: a run failed ({e})", tr.case)),
            Ok((env, _)) if *env > tr.j_constant => t.refute(described(format!(
                "{}: {} left c′²e^(−2βt)J(0): max J e^(2βt)/J(0) = {} > c′² = {}",
                tr.case,
                tr.delays,
                sig(*env, 4),
                sig(tr.j_constant, 4)
            ))),
            Ok((_, Some(rate))) if *rate < tr.beta * (1.0 - RATE_TOLERANCE) => t.refute(described(format!(
                "{}: {} decays at {} 1/s, below β = {} (tolerance {RATE_TOLERANCE})",
                tr.case,
                tr.delays,
                sig(*rate, 4),
                tr.beta
            ))),
            Ok((_, None)) => t.doubt(format!("{}: {}: no rate could be fitted", tr.case, tr.delays)),
            Ok(_) => {}
        }
    }
}

fn described(what: String) -> Counterexample {
    Counterexample { description: what, ..Counterexample::default() }
}

fn local_cases(rows: &[Row]) -> Vec<LocalCase> {
    rows.iter()
        .filter(|r| r.fraction == 1.0)
        .map(|r| LocalCase {
            n: r.n,
            gain: r.gain,
            tau_mean: r.tau_mean,
            delta: match (r.delta(), r.region_ok()) {
                (Some(d), Some(_)) => Computed::Certified(d),
                (Some(_), None) => Computed::Failed,
                (None, _) => Computed::NoneCertified,
            },
            radius: r.region_ok().map(|g| g.radius),
            cost_radius: r.region_ok().map(|g| g.cost_radius),
            constant: r.region_ok().map(|g| g.constant),
        })
        .collect()
}

fn local_rates(rates: &[RateRow]) -> Vec<(f64, Option<f64>, Option<f64>)> {
    rates
        .iter()
        .map(|r| match (&r.certificate, &r.region) {
            (Some(c), Some(Ok(g))) => (r.gain, Some(c.beta), Some(g.cost_radius)),
            _ => (r.gain, None, None),
        })
        .collect()
}

fn trade_table(rows: &[Row]) -> Table {
    Table {
        caption: format!(
            "Theorem N at β = {BETA}: δ certified for the real loop (at fractions of the largest for N = 4), with Theorem L's θ, the linear constant c_L (TL9′), c′, the region r* (‖y(0)‖, m) and J* (m²), and the settling time ln(c′)/β"
        ),
        header: ["case", "fraction", "δ", "δ / upper end", "θ", "c_L", "c′", "r* [m]", "r*/√C", "J* [m²]", "settles [s]"]
            .map(String::from)
            .to_vec(),
        rows: rows
            .iter()
            .map(|r| {
                let mut row = vec![r.case.clone(), plain(r.fraction, 2)];
                match (&r.certificate, &r.region) {
                    (Some(cert), Some(Ok(g))) => {
                        let d = cert.tau_hi - cert.tau_lo;
                        row.extend([
                            format!("{} s", plain(d, 3)),
                            r.upper.map_or("—".into(), |u| plain(d / u, 2)),
                            plain(cert.theta, 3),
                            plain(g.linear_constant, 3),
                            plain(g.constant, 3),
                            plain(g.radius, 2),
                            plain(g.relative_radius, 2),
                            plain(g.cost_radius, 2),
                            plain(g.settling_time, 3),
                        ]);
                    }
                    (Some(_), Some(Err(e))) => row.extend([format!("no region: {e}")].into_iter().chain(std::iter::repeat_n("—".to_string(), 8))),
                    _ => {
                        let why = if r.rigid_slower { "none (rigid rotation slower than β)" } else { "none certified" };
                        row.extend([why.to_string()].into_iter().chain(std::iter::repeat_n("—".to_string(), 8)));
                    }
                }
                row
            })
            .collect(),
    }
}

fn rate_table(rates: &[RateRow]) -> Table {
    Table {
        caption: "Theorem N on Example 1's 120–180 s (N = 4): the largest β certified for the real loop at each gain, with its region".into(),
        header: ["K [1/s]", "β certified [1/s]", "c′", "r* [m]", "J* [m²]"].map(String::from).to_vec(),
        rows: rates
            .iter()
            .map(|r| match (&r.certificate, &r.region) {
                (Some(cert), Some(Ok(g))) => vec![
                    plain(r.gain, 3),
                    plain(cert.beta, 3),
                    plain(g.constant, 3),
                    plain(g.radius, 2),
                    plain(g.cost_radius, 2),
                ],
                _ => vec![plain(r.gain, 3), "none".into(), "—".into(), "—".into(), "—".into()],
            })
            .collect(),
    }
}

fn trial_table(trials: &[Trial]) -> Table {
    Table {
        caption: "Theorem N's runs from the region's edge".into(),
        header: ["case", "delays", "horizon [s]", "max J e^(2βt)/J(0)", "c′²", "fitted rate [1/s]"]
            .map(String::from)
            .to_vec(),
        rows: trials
            .iter()
            .map(|t| {
                let (env, rate) = match &t.outcome {
                    Ok((e, r)) => (plain(*e, 4), r.map_or("—".into(), |r| plain(r, 4))),
                    Err(e) => (format!("failed: {e}"), "—".into()),
                };
                vec![t.case.clone(), t.delays.clone(), plain(t.duration, 4), env, plain(t.j_constant, 4), rate]
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verdict::Verdict;

    /// A row whose proven upper end could not be searched is not judged silently: the verdict
    /// is inconclusive and names the failed search.
    #[test]
    fn a_row_whose_upper_end_search_failed_is_a_doubt_not_a_pass() {
        let row = Row {
            case: "circle N = 4, from 0".into(),
            n: 4,
            gain: 5e-3,
            tau_mean: None,
            fraction: 1.0,
            certificate: None,
            region: None,
            upper: None,
            upper_failure: Some("out of budget".into()),
            rigid_slower: false,
        };
        let mut t = Tally::new();
        judge_rows(&mut t, &[row]);
        match t.decide() {
            Verdict::Inconclusive { why } => {
                assert!(why.contains("upper end's search failed (out of budget)"), "{why}")
            }
            other => panic!("not inconclusive: {other:?}"),
        }
    }
}
