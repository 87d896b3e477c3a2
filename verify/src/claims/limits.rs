//! What controller (6) can reach at all (docs/limits.md): the paper's design target, "Example
//! 1's β = 0.01 on 120–180 s is reachable by some K", refuted by a proof over every gain (a
//! cover of a = NK ∈ (0, ∞) by enclosed roots, re-checked by [`check_cover`]) and a replayable
//! counterexample at the paper's gain (the simulator must see J leave its envelope); beside it,
//! for every report case, the proven upper end of δ and the equal-constant-delay bound, β
//! against K on 120–180 s, and Theorem L's values beside the upper ends (the same shared
//! evidence as the `theorem-l` claim, [`crate::evidence::linear`]).
//!
//! The obstructions come from `pfc_analysis::linear`; the independent routes here are the
//! simulator (replays) and this crate's own Newton root finder for equal delays.

use crate::brackets;
use crate::command::Command;
use crate::error::VerifyError;
use crate::evidence::linear::{circle, example1_bounds, CaseBounds, Linearised, RatePoint, L_STEPS};
use crate::evidence::linearised_search::largest_delta_below_upper_end;
use crate::evidence::obstruction::{counterexample, pattern_text, replay_check, ReplayCheck};
use crate::evidence::placement::{cases, Placement};
use crate::evidence::roots::Quasipolynomial;
use crate::evidence::shared::SharedEvidence;
use crate::findings::{CaseLimit, Computed, Findings, LimitsFindings, MapPoint, RateLimit, SoundRate};
use crate::paper;
use crate::quantity::Value;
use crate::verdict::plain;
use crate::verdict::{sig, ClaimReport, Profile, Table, Tally};
use pfc_analysis::bracket::gain_grid;
use pfc_analysis::design::max_rate as design_max_rate;
use pfc_analysis::limits::obstruction::{Obstruction, SearchBudget};
use pfc_analysis::limits::upper::{
    best_rate_over_gains, check_cover, cover_all_gains, delay_upper_end, rate_upper_end, DeltaSearch, DeltaUpper,
    GainCover,
};
use pfc_analysis::{SearchOptions, Theorem};

pub use crate::evidence::linear::BETA;

/// The `limits` claim, from the run's shared brackets and rate curve, the proof over all
/// gains, Theorem 2′'s β per gain and the δ map.
pub fn check(shared: &SharedEvidence) -> ClaimReport {
    let profile = shared.profile();
    let linear = shared.linear();
    let over = over_gains();
    let mut limits = limits_report(profile, &linear.brackets, &over, &linear.rates);
    if let Findings::Limits(l) = &mut limits.findings {
        l.sound_rates = sound_rates(profile);
    }
    limits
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
    /// The N = 4 obstruction at the paper's gain and its replay (`Err`: the obstruction's
    /// search failed, with its error).
    pub replay: Result<Option<ObstructionReplay>, String>,
    /// The crate's own Newton root: the slowest equal-delay decay rate at the paper's gain.
    pub newton_rate: Option<f64>,
}

/// An obstruction and its replay by the nonlinear loop.
pub type ObstructionReplay = (Obstruction, Result<ReplayCheck, VerifyError>);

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

/// No gain reaches β = 0.01 on Example 1's interval: the cover, its re-check, and the replay.
pub fn over_gains() -> OverGains {
    let bounds = example1_bounds();
    let estimate = best_rate_over_gains(bounds);
    let cover = [1.0, 2.0, 4.0].iter().find_map(|m| cover_all_gains(bounds, estimate * (1.0 + 0.01 * m)));
    let cover_check = cover.as_ref().map_or(Err("no cover closed".into()), check_cover);
    let f = circle(4);
    let k = paper::EXAMPLE1[0].designed_gain;
    let replay = rate_upper_end(&f, k, bounds, SearchBudget::DEFAULT).map_err(|e| e.to_string()).map(|o| {
        o.filter(|o| o.refutes(BETA)).map(|o| {
            let r = replay_check(&f, &o, BETA, "limits");
            (o, r)
        })
    });
    let newton_rate = (0..=10)
        .filter_map(|g| {
            let tau = bounds.lo() + bounds.delta() * g as f64 / 10.0;
            Quasipolynomial::predictor(4.0 * k, tau, bounds.lo(), bounds.hi()).decay_rate().ok()
        })
        .reduce(f64::min);
    OverGains { estimate, cover, cover_check, replay, newton_rate }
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
        tau_mean: b.tau_mean(),
        upper: b.upper_delta(),
        equal_delays: b.equal.as_ref().ok().and_then(DeltaUpper::delta),
        rigid_slower_than_beta: b.rigid_slower(),
    }
}

fn linearised_text(b: &CaseBounds) -> String {
    match &b.linearised {
        Linearised::NotComputed => "not computed (N > 4)".into(),
        Linearised::NoneCertified if b.rigid_slower() => {
            "none (rigid rotation slower than β: the truth is none)".into()
        }
        Linearised::NoneCertified => "none certified".into(),
        Linearised::Certified(c) => format!("{} s", sig(c.tau_hi - c.tau_lo, 4)),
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
                let ratio = match (b.linearised.delta(), b.upper_delta()) {
                    (Some(l), Some(u)) => sig(l / u, 3),
                    (None, Some(_)) if b.linearised.computed() => "0".into(),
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
/// each sampled τ̄ (the δ map's data); each upper-end search that failed goes to `failures`
/// with its error (its point then draws no end: a gap, never a result).
fn map_points(profile: Profile, failures: &mut Vec<String>) -> Vec<MapPoint> {
    let case = cases(profile).into_iter().next().expect("at least one case");
    let means: Vec<f64> =
        profile.pick(vec![50.0, 150.0], vec![10.0, 25.0, 50.0, 75.0, 100.0, 125.0, 150.0, 200.0, 300.0]);
    means
        .into_iter()
        .map(|m| {
            let frame = Placement::Mean(m).frame();
            // the map's Theorem L is searched below the proven upper end (the table checks it)
            let (per_pair, l) = largest_delta_below_upper_end(&case.formation, case.gain, BETA, frame, L_STEPS);
            let equal_only = delay_upper_end(&case.formation, case.gain, BETA, frame, DeltaSearch::EQUAL_DELAYS)
                .map_err(|e| e.to_string());
            for (what, r) in [("per-pair", per_pair.as_ref().err()), ("equal-delay", equal_only.as_ref().err())] {
                if let Some(e) = r {
                    failures.push(format!("the {what} upper end at τ̄ = {} s: {e}", plain(m, 3)));
                }
            }
            let (per_pair, equal_only) = (per_pair.ok(), equal_only.ok());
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
    let mut failures = rate_failures(rates);
    let map = map_points(profile, &mut failures);
    c.verdict = limits_verdict(over, bound, &failures);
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
        brackets.iter().zip(&all.rows).filter(|(b, _)| b.linearised.computed()).map(|(_, r)| r.clone()).collect();
    shown.caption = format!("{} (the cases of Theorem L; every case in the CSV)", all.caption);
    c.tables.push(shown);
    c.tables.push(all);
    c.show_real("best rate over all gains in floating point", over.estimate, "1/s");
    c.show("proven: no gain reaches β at or above", bound.map_or(Value::Failed, |b| Value::real(b, "1/s")));
    if let Some(r) = over.newton_rate {
        c.show_real("slowest equal-delay decay at the paper's N = 4 gain (this crate's Newton)", r, "1/s");
    }
    if let Ok(Some((o, Ok(r)))) = &over.replay {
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
            .map(|r| RateLimit { n: 4, gain: r.gain, upper: r.unreachable_above(), linearised: r.linearised() })
            .collect(),
        map,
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

/// Each gain of the rate curve whose upper end's search failed, with its error.
fn rate_failures(rates: &[RatePoint]) -> Vec<String> {
    rates.iter().filter_map(|r| r.upper.as_ref().err().map(|e| format!("β at K = {}: {e}", sig(r.gain, 3)))).collect()
}

/// The verdict: refuted by the replayed obstruction below the proven bound over all gains;
/// inconclusive when a proof, a replay or a search failed (an error is never "none found").
fn limits_verdict(over: &OverGains, bound: Option<f64>, failures: &[String]) -> crate::verdict::Verdict {
    let mut t = Tally::new();
    if let Err(e) = &over.cover_check {
        t.doubt(format!("the proof over all gains did not pass its check: {e}"));
    }
    t.doubt_if(!failures.is_empty(), || format!("an upper end's search failed: {}", failures.join("; ")));
    match (&over.replay, bound) {
        (Err(e), _) => t.doubt(format!("the obstruction search at the paper's gain failed: {e}")),
        (Ok(Some((o, Ok(r)))), Some(b)) if b < BETA => {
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
        (Ok(Some((_, Err(e)))), _) => t.doubt(format!("the replay failed: {e}")),
        (_, Some(b)) if b >= BETA => t.doubt(format!("the proven bound {} is above β: not refuted", sig(b, 4))),
        _ => t.doubt("no obstruction at the paper's gain"),
    }
    t.decide()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verdict::Verdict;

    /// A failed search is never "none found": a failed upper end of β, or a failed obstruction
    /// search at the paper's gain, makes the verdict inconclusive and says which search failed.
    #[test]
    fn a_failed_upper_end_search_makes_the_limits_verdict_inconclusive_with_its_error() {
        let over = |replay| OverGains { estimate: 6.3e-3, cover: None, cover_check: Ok(()), replay, newton_rate: None };
        let why = |v: Verdict| match v {
            Verdict::Inconclusive { why } => why,
            other => panic!("not inconclusive: {other:?}"),
        };
        let failed = why(limits_verdict(&over(Ok(None)), Some(6.4e-3), &["β at K = 5e-3: out of budget".into()]));
        assert!(failed.contains("an upper end's search failed: β at K = 5e-3: out of budget"), "{failed}");
        let replay = why(limits_verdict(&over(Err("no root enclosed".into())), Some(6.4e-3), &[]));
        assert!(replay.contains("the obstruction search at the paper's gain failed: no root enclosed"), "{replay}");
    }
}
