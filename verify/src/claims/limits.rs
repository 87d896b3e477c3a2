//! What controller (6) can reach at all (docs/limits.md), and the linearised Theorem L
//! (docs/theorem-l.md) checked against it.
//!
//! Two claims from one set of computations:
//!
//! * `limits` — the paper's design target, "Example 1's β = 0.01 on 120–180 s is reachable by
//!   some K": refuted by a proof over every gain (a cover of a = NK ∈ (0, ∞) by enclosed roots,
//!   re-checked by [`check_cover`]) and a replayable counterexample at the paper's gain (the
//!   simulator must see J leave its envelope); beside it, for every report case, the proven
//!   upper end of δ and the equal-constant-delay bound, and β against K on 120–180 s.
//! * `theorem-l` — Theorem L's certificates: each re-checked rigorously ([`theorem_l::check`]),
//!   never above the proven upper end of the same case, with no obstruction at the certified
//!   interval, nothing certified where the rigid rotation is slower than β, and simulated
//!   trials near the formation inside `c²·e^{−2βt}J(0)`.
//!
//! The obstructions come from `pfc_analysis::linear`; the independent routes here are the
//! simulator (replays and trials) and this crate's own Newton root finder for equal delays.

use crate::brackets;
use crate::command::Command;
use crate::error::VerifyError;
use crate::evidence::envelope::{leaves_linearised_bound, LINEARISED_SLACK};
use crate::evidence::linearised_search::{largest_beta, largest_delta, largest_delta_below_upper_end};
use crate::evidence::obstruction::{counterexample, obstruction_within, pattern_text, replay_check, ReplayCheck};
use crate::evidence::placement::{cases, placements, Placement};
use crate::evidence::roots::Quasipolynomial;
use crate::evidence::trials::{horizon, slow_mode_horizon, Case, DelayKind, Start, TrialSetup};
use crate::findings::{
    CaseLimit, Computed, Findings, LimitsFindings, LinearisedConstant, MapPoint, RateLimit, SoundRate,
};
use crate::paper;
use crate::quantity::Value;
use crate::verdict::plain;
use crate::verdict::{sig, ClaimReport, Counterexample, Profile, Table, Tally};
use pfc_analysis::bracket::gain_grid;
use pfc_analysis::design::max_rate as design_max_rate;
use pfc_analysis::limits::obstruction::{Obstruction, SearchBudget};
use pfc_analysis::limits::upper::{
    best_rate_over_gains, check_cover, cover_all_gains, delay_upper_end, rate_upper_end, DeltaSearch, DeltaUpper,
    GainCover,
};
use pfc_analysis::linear::theorem_l::{self, LinearisedCertificate};
use pfc_analysis::theorems::search::DelaySteps;
use pfc_analysis::{SearchOptions, Theorem};
use pfc_models::{DelayBounds, DelayPattern, Formation};

/// The decay rate of every δ bracket, and the paper's design target.
pub const BETA: f64 = paper::EXAMPLE1_BETA;

/// Relative δ tolerance of Theorem L's bisection.
const L_TOLERANCE: f64 = 0.02;

/// Theorem L's δ search: from 1 s to [`L_TOLERANCE`].
const L_STEPS: DelaySteps = DelaySteps { tolerance: L_TOLERANCE, ..DelaySteps::DEFAULT };

/// One case and placement: the proven upper ends and what Theorem L certifies.
#[derive(Debug, Clone)]
pub struct CaseBounds {
    /// The formation and gain.
    pub case: Case,
    /// Where the interval sits.
    pub placement: Placement,
    /// The proven upper end over per-pair constant patterns (equal delays included).
    pub upper: Result<DeltaUpper, VerifyError>,
    /// The proven upper end with equal constant delays only (the "ceiling" of equal delays).
    pub equal: Result<DeltaUpper, VerifyError>,
    /// Theorem L's largest certified δ and its certificate; `None`: not computed in this profile.
    pub linearised: Option<Option<LinearisedCertificate>>,
}

impl CaseBounds {
    fn upper_delta(&self) -> Option<f64> {
        self.upper.as_ref().ok().and_then(DeltaUpper::delta)
    }

    fn rigid_slower(&self) -> bool {
        matches!(self.upper, Ok(DeltaUpper::Refuted { rigid_slower_than_beta: true, .. }))
    }

    fn linearised_delta(&self) -> Option<f64> {
        self.linearised.as_ref()?.as_ref().map(|c| c.tau_hi - c.tau_lo)
    }
}

/// A trial of Theorem L's conclusion at a certified interval.
#[derive(Debug, Clone)]
pub struct LinearisedTrial {
    /// The case and placement's label.
    pub case: String,
    /// The delays.
    pub kind: DelayKind,
    /// The seed.
    pub seed: u64,
    /// `max_t J(t)e^{2βt}/J(0)`, or the run's error.
    pub envelope: Result<f64, String>,
    /// The decay rate of √J fitted over the run's second half (1/s), if one could be fitted.
    pub late_rate: Option<f64>,
    /// The bound c² on `J(t)e^{2βt}/J(0)` of the certificate (TL8).
    pub constant: f64,
    /// The horizon (s).
    pub duration: f64,
}

/// The proof over all gains on Example 1's interval and its replay at the paper's gain.
#[derive(Debug, Clone)]
pub struct OverGains {
    /// The floating-point best rate over gains.
    pub estimate: f64,
    /// The cover, if one closed.
    pub cover: Option<GainCover>,
    /// The independent re-check of the cover.
    pub cover_check: Result<(), String>,
    /// The N = 4 obstruction at the paper's gain and its replay.
    pub replay: Option<(Obstruction, Result<ReplayCheck, VerifyError>)>,
    /// The crate's own Newton root: the slowest equal-delay decay rate at the paper's gain.
    pub newton_rate: Option<f64>,
}

/// β against K on 120–180 s for N = 4: upper end and Theorem L at each gain.
#[derive(Debug, Clone, Copy)]
pub struct RatePoint {
    /// K (1/s).
    pub gain: f64,
    /// Every β above this is proven unreachable at K (1/s).
    pub upper: Option<f64>,
    /// Theorem L's largest certified β (1/s); `None`: none certified.
    pub linearised: Option<f64>,
}

/// Both claims.
pub fn check(profile: Profile) -> Vec<ClaimReport> {
    let brackets = case_bounds(profile);
    let trials = linearised_trials(profile, &brackets);
    let over = over_gains();
    let rates = rate_curve(profile);
    let mut limits = limits_report(profile, &brackets, &over, &rates);
    if let Findings::Limits(l) = &mut limits.findings {
        l.sound_rates = sound_rates(profile);
        l.constants = linearised_constants(&trials);
    }
    vec![limits, theorem_l_report(profile, &brackets, &trials, &rates)]
}

/// Theorem 2′'s largest β on Example 1's interval for N = 4 at each gain of the grid that
/// `limits --n 4 --tau-lo 120 --tau-hi 180` uses (10 gains, NK log-spaced over [1e-4, 1e-1]),
/// at the default H; a failed search is recorded as failed, never as none.
pub fn sound_rates(profile: Profile) -> Vec<SoundRate> {
    let f = circle(4);
    let (lo, hi) = paper::EXAMPLE1_DELAYS;
    let gains = gain_grid(4, profile.pick(3, 10));
    gains
        .into_iter()
        .map(|gain| {
            let r = design_max_rate(
                &f,
                gain,
                None,
                Theorem::Corrected,
                lo,
                hi,
                &SearchOptions::default(),
                1e-3,
                &mut |_| {},
            );
            SoundRate { n: 4, gain, beta_max: Computed::from_search(r.map(|r| r.beta_max)) }
        })
        .collect()
}

/// Each certificate's c² against the largest J(t)e^{2βt}/J(0) its trials reached.
fn linearised_constants(trials: &[LinearisedTrial]) -> Vec<LinearisedConstant> {
    let mut out: Vec<(String, LinearisedConstant)> = Vec::new();
    for t in trials {
        let observed = t.envelope.as_ref().ok().copied().unwrap_or(f64::NAN);
        match out.iter_mut().find(|(case, _)| *case == t.case) {
            Some((_, c)) => c.observed = c.observed.max(observed),
            None => out.push((t.case.clone(), LinearisedConstant { c_squared: t.constant, observed })),
        }
    }
    out.into_iter().map(|(_, c)| c).collect()
}

/// The δ brackets of every report case and placement; Theorem L for N = 4, and for N = 12 in
/// the full profile (its searches take seconds per certificate in release, minutes in the
/// unoptimised tests).
pub fn case_bounds(profile: Profile) -> Vec<CaseBounds> {
    let mut out = Vec::new();
    for case in cases(profile) {
        for placement in placements(profile) {
            let upper = |s: DeltaSearch| {
                delay_upper_end(&case.formation, case.gain, BETA, placement.frame(), s).map_err(VerifyError::from)
            };
            let n = case.formation.n();
            let linearised = (n == 4 || (n == 12 && profile.pick(false, true))).then(|| {
                // no ceiling here: the table checks Theorem L against the upper end independently
                largest_delta(&case.formation, case.gain, BETA, placement.frame(), L_STEPS)
            });
            out.push(CaseBounds {
                upper: upper(DeltaSearch::DEFAULT),
                equal: upper(DeltaSearch::EQUAL_DELAYS),
                linearised,
                case: case.clone(),
                placement,
            });
        }
    }
    out
}

/// No gain reaches β = 0.01 on Example 1's interval: the cover, its re-check, and the replay.
pub fn over_gains() -> OverGains {
    let bounds = example1_bounds();
    let estimate = best_rate_over_gains(bounds);
    let cover = [1.0, 2.0, 4.0].iter().find_map(|m| cover_all_gains(bounds, estimate * (1.0 + 0.01 * m)));
    let cover_check = cover.as_ref().map_or(Err("no cover closed".into()), check_cover);
    let f = circle(4);
    let k = paper::EXAMPLE1[0].designed_gain;
    let replay =
        rate_upper_end(&f, k, bounds, SearchBudget::DEFAULT).ok().flatten().filter(|o| o.refutes(BETA)).map(|o| {
            let r = replay_check(&f, &o, BETA, "limits");
            (o, r)
        });
    let newton_rate = (0..=10)
        .filter_map(|g| {
            let tau = bounds.lo() + bounds.delta() * g as f64 / 10.0;
            Quasipolynomial::predictor(4.0 * k, tau, bounds.lo(), bounds.hi()).decay_rate().ok()
        })
        .reduce(f64::min);
    OverGains { estimate, cover, cover_check, replay, newton_rate }
}

/// β against K on Example 1's interval for N = 4.
pub fn rate_curve(profile: Profile) -> Vec<RatePoint> {
    let f = circle(4);
    let bounds = example1_bounds();
    let gains: Vec<f64> = profile.pick(vec![2e-3, 5e-3], (0..9).map(|j| 1e-3 * 10f64.powf(j as f64 / 8.0)).collect());
    gains
        .into_iter()
        .map(|gain| RatePoint {
            gain,
            upper: rate_upper_end(&f, gain, bounds, SearchBudget::DEFAULT).ok().flatten().map(|o| o.refutes_above()),
            linearised: largest_beta(&f, gain, bounds, 0.02).map(|c| c.beta),
        })
        .collect()
}

fn circle(n: usize) -> Formation {
    Formation::circle(n, paper::EXAMPLE1_RADIUS).expect("Example 1's circle is valid")
}

fn example1_bounds() -> DelayBounds {
    let (lo, hi) = paper::EXAMPLE1_DELAYS;
    DelayBounds::new(lo, hi).expect("Example 1's interval is valid")
}

/// Trials at every Theorem L certificate: constant delays at either end, one per pair at
/// alternating ends, random switching; horizon from the slowest rigid root.
pub fn linearised_trials(profile: Profile, brackets: &[CaseBounds]) -> Vec<LinearisedTrial> {
    let mut out = Vec::new();
    for b in brackets {
        let Some(Some(cert)) = &b.linearised else { continue };
        let check = theorem_l::check(cert);
        let constant = check.j_constant().unwrap_or(f64::NAN);
        let Ok(bounds) = DelayBounds::new(cert.tau_lo, cert.tau_hi) else { continue };
        let mut setup = TrialSetup::for_case(&b.case, bounds, Start::NearFormation);
        setup.duration =
            horizon(slow_mode_horizon(&b.case.formation, b.case.gain, bounds, BETA), bounds.hi(), b.case.dt);
        let pairs = b.case.formation.pairs().len();
        let alternating = (0..pairs).map(|p| if p % 2 == 0 { bounds.lo() } else { bounds.hi() }).collect();
        let kinds = [
            DelayPattern::Constant { tau: bounds.lo() },
            DelayPattern::Constant { tau: bounds.hi() },
            DelayPattern::PerPair { taus: alternating },
            DelayPattern::Random { seed: 7, dwell: 0.1 * bounds.delta().max(b.case.dt) },
        ];
        for (j, p) in kinds.into_iter().take(profile.pick(3, 4)).enumerate() {
            let kind = DelayKind::Pattern(p);
            let seed = 100 + j as u64;
            let run = setup.envelope_trial(&kind, seed, BETA).map_err(|e| e.to_string());
            let late_rate = run.as_ref().ok().and_then(|(_, tr, system)| late_rate(tr, &system.formation));
            let envelope = run.and_then(|(t, _, _)| if t.diverged { Err("diverged".into()) } else { Ok(t.envelope) });
            out.push(LinearisedTrial {
                case: label(b),
                kind,
                seed,
                envelope,
                late_rate,
                constant,
                duration: setup.duration,
            });
        }
    }
    out
}

/// The decay rate of √J fitted over a run's second half, above 1e-9 of √J(0) (rounding).
fn late_rate(tr: &pfc_models::Trajectory, f: &Formation) -> Option<f64> {
    let j0 = pfc_models::metrics::error_norm_sq(&tr.positions(0), f);
    let last = tr.time(tr.steps().saturating_sub(1));
    let step = (tr.steps() / 2000).max(1);
    let samples: Vec<(f64, f64)> = (0..tr.steps())
        .step_by(step)
        .map(|k| (tr.time(k), pfc_models::metrics::error_norm_sq(&tr.positions(k), f).sqrt()))
        .collect();
    pfc_models::metrics::fitted_decay_rate(&samples, 0.5 * last, 1e-9 * j0.sqrt())
}

/// A trial's fitted rate may fall this fraction below β (a sampled, oscillating envelope).
pub const RATE_TOLERANCE: f64 = 0.05;

fn label(b: &CaseBounds) -> String {
    format!("{}, {}", b.case.name, b.placement.label())
}

/// An upper end in words; `per_pair`: the search included per-pair patterns, so a rigid
/// rotation slower than β refutes every δ > 0 (equal delays never make it visible).
fn upper_text(u: &Result<DeltaUpper, VerifyError>, per_pair: bool) -> String {
    match u {
        Ok(DeltaUpper::Refuted { rigid_slower_than_beta: true, delta, .. }) if per_pair => {
            format!(
                "every δ > 0: root enclosed at δ = {} s, below by the rigid rotation (slower than β)",
                plain(*delta, 2)
            )
        }
        Ok(DeltaUpper::Refuted { delta, clear_below: None, .. }) => {
            format!("≤ {} s (at the search floor)", sig(*delta, 4))
        }
        Ok(DeltaUpper::Refuted { delta, .. }) => format!("{} s", sig(*delta, 4)),
        Ok(DeltaUpper::NotFound { searched_up_to }) => format!("none found up to {} s", sig(*searched_up_to, 3)),
        Err(e) => format!("failed: {e}"),
    }
}

fn pattern_of(u: &Result<DeltaUpper, VerifyError>) -> String {
    match u {
        Ok(DeltaUpper::Refuted { obstruction, .. }) => pattern_text(&obstruction.pattern),
        _ => "—".into(),
    }
}

fn case_limit(b: &CaseBounds) -> CaseLimit {
    CaseLimit {
        n: b.case.formation.n(),
        gain: b.case.gain,
        tau_mean: match b.placement {
            Placement::FromZero => None,
            Placement::Mean(t) => Some(t),
        },
        upper: b.upper_delta(),
        equal_delays: b.equal.as_ref().ok().and_then(DeltaUpper::delta),
        rigid_slower_than_beta: b.rigid_slower(),
        linearised: b.linearised.as_ref().map(|c| match c {
            Some(c) => Computed::Certified(c.tau_hi - c.tau_lo),
            None => Computed::NoneCertified,
        }),
    }
}

fn linearised_text(b: &CaseBounds) -> String {
    match &b.linearised {
        None => "not computed (N > 4)".into(),
        Some(None) if b.rigid_slower() => "none (rigid rotation slower than β: the truth is none)".into(),
        Some(None) => "none certified".into(),
        Some(Some(c)) => format!("{} s", sig(c.tau_hi - c.tau_lo, 4)),
    }
}

fn bracket_table(brackets: &[CaseBounds]) -> Table {
    Table {
        caption: format!(
            "δ at β = {BETA}: the proven upper ends (per-pair constant delays; equal constant delays only) and Theorem L's certified δ, per case"
        ),
        header: [
            "case",
            "placement",
            "equal-delay bound δ",
            "proven unreachable from δ",
            "pattern that proves it",
            "rigid slower than β",
            "Theorem L δ",
            "Theorem L / upper",
        ]
        .map(String::from)
        .to_vec(),
        rows: brackets
            .iter()
            .map(|b| {
                let ratio = match (b.linearised_delta(), b.upper_delta()) {
                    (Some(l), Some(u)) => sig(l / u, 3),
                    (None, Some(_)) if b.linearised.is_some() => "0".into(),
                    _ => "—".into(),
                };
                vec![
                    b.case.name.clone(),
                    b.placement.label(),
                    upper_text(&b.equal, false),
                    upper_text(&b.upper, true),
                    pattern_of(&b.upper),
                    if b.rigid_slower() { "yes".into() } else { "no".into() },
                    linearised_text(b),
                    ratio,
                ]
            })
            .collect(),
    }
}

/// δ against τ̄ for N = 4 at its gain: per-pair upper end, equal-delay bound, Theorem L, at
/// each sampled τ̄ (the δ map's data).
fn map_points(profile: Profile) -> Vec<MapPoint> {
    let case = cases(profile).into_iter().next().expect("at least one case");
    let means: Vec<f64> =
        profile.pick(vec![50.0, 150.0], vec![10.0, 25.0, 50.0, 75.0, 100.0, 125.0, 150.0, 200.0, 300.0]);
    means
        .into_iter()
        .map(|m| {
            let frame = Placement::Mean(m).frame();
            // the map's Theorem L is searched below the proven upper end (the table checks it)
            let (per_pair, l) = largest_delta_below_upper_end(&case.formation, case.gain, BETA, frame, L_STEPS);
            let equal_only = delay_upper_end(&case.formation, case.gain, BETA, frame, DeltaSearch::EQUAL_DELAYS).ok();
            MapPoint {
                n: case.formation.n(),
                gain: case.gain,
                tau_mean: m,
                upper: per_pair.as_ref().and_then(DeltaUpper::delta),
                every_delta_refuted: matches!(per_pair, Some(DeltaUpper::Refuted { rigid_slower_than_beta: true, .. })),
                equal_delays: equal_only.as_ref().and_then(DeltaUpper::delta),
                linearised: l
                    .as_ref()
                    .map(|c| c.tau_hi - c.tau_lo)
                    .map_or(Computed::NoneCertified, Computed::Certified),
            }
        })
        .collect()
}

fn limits_report(profile: Profile, brackets: &[CaseBounds], over: &OverGains, rates: &[RatePoint]) -> ClaimReport {
    let (lo, hi) = paper::EXAMPLE1_DELAYS;
    let mut c = ClaimReport::new(
        "limits",
        "What (6) can reach: Example 1's design target",
        &format!(
            "Example 1 designs gains for β = {BETA} with delays in ({lo}, {hi}) s: the target is reachable by some gain K of (6) (γ = 1, the predictor's bounds the interval's)."
        ),
    );
    let bound = over.cover.as_ref().filter(|_| over.cover_check.is_ok()).map(|c| c.bound);
    c.verdict = limits_verdict(over, bound);
    c.key_number = match bound {
        Some(b) => format!(
            "no K > 0 reaches β ≥ {} 1/s on {lo}–{hi} s (proof over all gains, {} pieces); the paper's target is {BETA}",
            sig(b, 4),
            over.cover.as_ref().map_or(0, |c| c.pieces.len())
        ),
        None => "no proof over all gains closed".into(),
    };
    c.method = format!(
        "Upper ends by Theorem U (docs/limits.md): a root of the linearised loop with per-pair constant delays, enclosed by ball arithmetic (Krawczyk on the shape function (L1) for equal delays, on Δ̂ (L7) for per-pair ones), right of −β and seen by J, refutes β for starts arbitrarily near the formation. Over all gains: enclosed roots over intervals of a = NK, of ε = 1/a up to a → ∞, and an intermediate-value argument for small a, re-checked independently of their construction. Each δ bound by doubling from 0.01 s and bisection to 0.5 %. The counterexample's pattern is simulated by the nonlinear loop from the start that excites its root (independent of the proof). Budgets of the {} profile.",
        profile.label()
    );
    // shown: the cases Theorem L was computed for; every case (N = 6, 8 too) in the CSV
    let all = bracket_table(brackets);
    let mut shown = all.clone();
    shown.rows =
        brackets.iter().zip(&all.rows).filter(|(b, _)| b.linearised.is_some()).map(|(_, r)| r.clone()).collect();
    shown.caption = format!("{} (the cases of Theorem L; every case in the CSV)", all.caption);
    c.tables.push(shown);
    c.tables.push(all);
    c.show_real("best rate over all gains in floating point", over.estimate, "1/s");
    c.show("proven: no gain reaches β at or above", bound.map_or(Value::Failed, |b| Value::real(b, "1/s")));
    if let Some(r) = over.newton_rate {
        c.show_real("slowest equal-delay decay at the paper's N = 4 gain (this crate's Newton)", r, "1/s");
    }
    if let Some((o, Ok(r))) = &over.replay {
        c.show_real("N = 4 counterexample: root's real part", o.root().re, "1/s");
        c.show(
            "replay: J e^(2βt)/J(0) first above 1.01 at",
            r.seen.map_or(Value::Flag(false), |t| Value::real(t, "s")),
        );
        c.show_real("the root's mode alone would cross e^(−2βt)J(0) at (linear prediction)", r.predicted, "s");
    }
    c.findings = Findings::Limits(LimitsFindings {
        cases: brackets.iter().map(case_limit).collect(),
        over_gains: bound,
        rates: rates
            .iter()
            .map(|r| RateLimit { n: 4, gain: r.gain, upper: r.upper, linearised: r.linearised })
            .collect(),
        map: map_points(profile),
        ..LimitsFindings::default()
    });
    if let Some(l) = c.findings.limits() {
        // the limits' own data; the report adds Theorem 2′ and Theorem 2 beside them
        // (`brackets::Beside`) once every checker has run
        let beside = crate::brackets::Beside::default();
        c.figures = vec![brackets::delta_map_figure(l, beside), brackets::rate_figure(l, beside)];
    }
    c.notes = vec![
        "\"Ceiling\" means the equal-constant-delay bound only: unequal constant delays per pair make the rigid rotation visible in J (docs/limits.md, §2), so the true limit is lower. Where the rotation itself decays slower than β, the proof is an enclosed root at the first δ of the search's grid and, below it, the argument of docs/limits.md §2: unequal delays leak the slow rigid rotation into J at every δ > 0, by an amount that shrinks with δ, so the violation comes later the smaller δ is (no size or time is claimed below the grid point). The truth there is no interval at all: certifying nothing is not conservatism.".into(),
        "The bound over all gains depends only on a = NK and the interval: it holds for every N and every shape.".into(),
    ];
    c.commands = vec![
        Command::pfc(["limits", "--n", "4", "--tau-lo", "120", "--tau-hi", "180"]),
        Command::pfc(["limits", "--n", "4", "--gain", "5e-3", "--beta", "0.01", "--tau-lo", "0"]),
        Command::simulate("counterexamples/limits.toml"),
        Command::test("pfc-verify", "limits::limits"),
        Command::test("pfc-analysis", "linear_loop"),
    ];
    c
}

fn limits_verdict(over: &OverGains, bound: Option<f64>) -> crate::verdict::Verdict {
    let mut t = Tally::new();
    if let Err(e) = &over.cover_check {
        t.doubt(format!("the proof over all gains did not pass its check: {e}"));
    }
    match (&over.replay, bound) {
        (Some((o, Ok(r))), Some(b)) if b < BETA => {
            let mut cx = counterexample(
                o,
                r,
                &format!(
                    "No gain reaches β = {BETA} on Example 1's interval: for every a = NK > 0 some equal constant delay has an enclosed shape root right of −{}. At the paper's N = 4 gain, the delays below ({}) have the enclosed root below, right of −β; replayed from the start at rest that excites it, the nonlinear loop leaves the envelope",
                    sig(b, 4),
                    pattern_text(&o.pattern)
                ),
            );
            cx.parameters.insert("bound over all gains (1/s)".into(), sig(b, 6));
            if r.left_envelope() {
                t.refute(cx);
            } else {
                t.doubt("the replay stayed inside the envelope for its whole run, against the proven root");
            }
        }
        (Some((_, Err(e))), _) => t.doubt(format!("the replay failed: {e}")),
        (_, Some(b)) if b >= BETA => t.doubt(format!("the proven bound {} is above β: not refuted", sig(b, 4))),
        _ => t.doubt("no obstruction at the paper's gain"),
    }
    t.decide()
}

/// The Theorem L claim from its evidence (public for tests that plant errors in it).
pub fn theorem_l_report(
    profile: Profile,
    brackets: &[CaseBounds],
    trials: &[LinearisedTrial],
    rates: &[RatePoint],
) -> ClaimReport {
    let mut c = ClaimReport::new(
        "theorem-l",
        "Theorem L (linearised)",
        "If a > β, the rigid roots lie left of −β and the scaled frequency test (TL10) passes on [0, ∞] (docs/theorem-l.md), then the linearised error dynamics about the formation satisfy ‖Px(t)‖ ≤ c e^(−βt) ‖Px(0)‖, i.e. J(t) ≤ c² e^(−2βt) J(0) to first order, for every delay pattern in [τ_lo, τ_hi] (γ = 1, rest history). This is a statement about the linearised loop only; Theorem N (its own section) carries the same certificates to the real loop in a proven region of starts.",
    );
    let mut t = Tally::new();
    let mut rows = Vec::new();
    for b in brackets {
        let Some(lin) = &b.linearised else { continue };
        match lin {
            None => rows.push(vec![label(b), "none".into(), "—".into(), "—".into(), "—".into()]),
            Some(cert) => {
                let check = theorem_l::check(cert);
                let delta = cert.tau_hi - cert.tau_lo;
                if !check.rigorous {
                    t.doubt(format!("{}: the certificate did not pass its check ({:?})", label(b), check.failure));
                }
                if b.rigid_slower() {
                    t.refute(plain_cx(format!("{}: certified where the rigid rotation is slower than β", label(b))));
                }
                if let Some(u) = b.upper_delta().filter(|&u| delta > u) {
                    t.refute(plain_cx(format!(
                        "{}: certifies δ = {} s above the proven upper end {} s",
                        label(b),
                        sig(delta, 4),
                        sig(u, 4)
                    )));
                }
                let obstruction = DelayBounds::new(cert.tau_lo, cert.tau_hi)
                    .ok()
                    .and_then(|bounds| obstruction_within(&b.case.formation, b.case.gain, bounds, BETA));
                if let Some(o) = &obstruction {
                    t.refute(plain_cx(format!(
                        "{}: an enclosed root at {} right of −β inside the certified interval ({})",
                        label(b),
                        sig(o.root().re, 4),
                        pattern_text(&o.pattern)
                    )));
                }
                rows.push(vec![
                    label(b),
                    format!("{} s", sig(delta, 4)),
                    check.constant.map_or("—".into(), |k| sig(k, 4)),
                    check.intervals.to_string(),
                    if obstruction.is_some() { "FOUND".into() } else { "none".into() },
                ]);
            }
        }
    }
    for tr in trials {
        match &tr.envelope {
            Err(e) => t.doubt(format!("{}: a trial failed ({e})", tr.case)),
            Ok(env) if leaves_linearised_bound(*env, tr.constant) => t.refute(plain_cx(format!(
                "{}: {} left c²·e^(−2βt)J(0): max J e^(2βt)/J(0) = {} > c² = {}",
                tr.case,
                tr.kind.label(),
                sig(*env, 4),
                sig(tr.constant, 4)
            ))),
            Ok(_) => {}
        }
        if let Some(rate) = tr.late_rate.filter(|r| *r < BETA * (1.0 - RATE_TOLERANCE)) {
            t.refute(plain_cx(format!(
                "{}: {} decays at {} 1/s over its second half, below β = {BETA} (tolerance {RATE_TOLERANCE})",
                tr.case,
                tr.kind.label(),
                sig(rate, 4)
            )));
        }
    }
    let certified = brackets.iter().filter(|b| b.linearised_delta().is_some()).count();
    t.doubt_if(certified == 0, || "Theorem L certified no case".into());
    t.doubt_if(trials.is_empty(), || "no trial was run".into());
    c.verdict = t.decide();
    let worst = trials.iter().filter_map(|t| t.envelope.as_ref().ok().map(|e| e / t.constant)).fold(0.0f64, f64::max);
    let sizes = profile.pick("", " and N = 12");
    c.key_number = format!(
        "{certified} of {} cases (N = 4{sizes}) certified at β = {BETA}; {}",
        brackets.iter().filter(|b| b.linearised.is_some()).count(),
        constants_text(&linearised_constants(trials))
    );
    c.method = format!(
        "Theorem L's δ by doubling from 1 s and bisection to {}% (N = 4{}; no ceiling from the upper end, so that the comparison with it can fail). Each certificate re-checked by its own proof checker (rigid roots counted by the argument principle, the frequency test on proven intervals, the tail). Against it: the proven upper end of the same case, an obstruction search (equal delays and the rigid leak) at the certified interval, and simulated trials from near the formation ({} per certificate: constant delays at either end, alternating ends per pair, random switching) with horizon three e-foldings of the rigid mode's excess over β (300–3000 s), each checked for J(t) ≤ c²·e^(−2βt)J(0) (slack {LINEARISED_SLACK}) and for its rate: √J's decay fitted over the second half of the run must not fall below β(1 − {RATE_TOLERANCE}). Budgets of the {} profile.",
        L_TOLERANCE * 100.0,
        sizes,
        profile.pick(3, 4),
        profile.label()
    );
    c.tables.push(Table {
        caption: "Theorem L's certificates: δ, the constant c (‖Px(t)‖ ≤ c e^(−βt)‖Px(0)‖), the proven frequency intervals, an obstruction at the certified interval".into(),
        header: ["case", "δ certified", "c", "proven intervals", "obstruction at the interval"].map(String::from).to_vec(),
        rows,
    });
    c.tables.push(Table {
        caption: "Theorem L's trials".into(),
        header: ["case", "delays", "horizon [s]", "max J e^(2βt)/J(0)", "c²", "late rate [1/s]"]
            .map(String::from)
            .to_vec(),
        rows: trials
            .iter()
            .map(|t| {
                vec![
                    t.case.clone(),
                    t.kind.label(),
                    sig(t.duration, 4),
                    t.envelope.as_ref().map_or_else(|e| format!("failed: {e}"), |e| sig(*e, 4)),
                    sig(t.constant, 4),
                    t.late_rate.map_or("—".into(), |r| sig(r, 4)),
                ]
            })
            .collect(),
    });
    c.shown_table = Some(0);
    c.show_count("certificates", certified);
    c.show_count("trials", trials.len());
    c.show_real("largest J e^(2βt)/(c² J(0)) in a trial", worst, "");
    c.tables.push(Table {
        caption: "circle N = 4 on 120–180 s: Theorem L's largest β and the β proven unreachable, per gain".into(),
        header: ["K [1/s]", "Theorem L's β [1/s]", "unreachable above [1/s]"].map(String::from).to_vec(),
        rows: rates
            .iter()
            .map(|r| {
                vec![
                    sig(r.gain, 3),
                    r.linearised.map_or("none certified".into(), |b| sig(b, 4)),
                    r.upper.map_or("—".into(), |b| sig(b, 4)),
                ]
            })
            .collect(),
    });
    c.notes = vec![
        "Linearised: the step from the linearised loop to the nonlinear one (a radius of starts) is not proven (docs/theorem-l.md); the trials start near the formation and are evidence, not a proof, of the nonlinear step.".into(),
    ];
    c.commands = vec![Command::test("pfc-verify", "limits::theorem_l")];
    c
}

/// The constants c² in words: their range, how long the bound stays above J(0)
/// (ln(c²)/(2β)), and the largest J(t)e^{2βt}/J(0) the trials reached (the bound's lower side).
fn constants_text(constants: &[LinearisedConstant]) -> String {
    let range = |f: &dyn Fn(&LinearisedConstant) -> f64| {
        let v: Vec<f64> = constants.iter().map(f).filter(|x| x.is_finite()).collect();
        (v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(0.0f64, f64::max))
    };
    if constants.is_empty() {
        return "no certificate, no constant".into();
    }
    let (c_lo, c_hi) = range(&|c| c.c_squared);
    let (t_lo, t_hi) = range(&|c| c.time_above_start(BETA));
    let (_, seen) = range(&|c| c.observed);
    let span = |lo: f64, hi: f64, digits: usize| {
        if plain(lo, digits) == plain(hi, digits) {
            plain(lo, digits)
        } else {
            format!("{}–{}", plain(lo, digits), plain(hi, digits))
        }
    };
    let observed = if seen <= 1.0 + 1e-9 {
        "the trials never rose above J(0)e^(−2βt) (max J e^(2βt)/J(0) = 1, its t = 0 value)".to_string()
    } else {
        format!("the trials reached at most J e^(2βt)/J(0) = {}", plain(seen, 2))
    };
    format!(
        "c² = {}: the bound c²e^(−2βt)J(0) stays above J(0) until ln(c²)/(2β) = {} s; {observed}",
        span(c_lo, c_hi, 2),
        span(t_lo, t_hi, 3),
    )
}

fn plain_cx(what: String) -> Counterexample {
    Counterexample { description: what, ..Counterexample::default() }
}
