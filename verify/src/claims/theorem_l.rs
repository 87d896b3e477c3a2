//! The linearised Theorem L (docs/theorem-l.md), checked against what (6) can reach: each
//! certificate re-checked rigorously ([`theorem_l::check`]), never above the proven upper end
//! of the same case, with no obstruction at the certified interval, nothing certified where the
//! rigid rotation is slower than β, and simulated trials near the formation inside
//! `c²·e^{−2βt}J(0)`. The certificates and the upper ends are the run's shared evidence
//! ([`crate::evidence::linear`]), the same the `limits` claim shows.

use crate::command::Command;
use crate::evidence::envelope::{leaves_linearised_bound, LINEARISED_SLACK};
use crate::evidence::linear::{CaseBounds, Linearised, RatePoint, BETA, L_TOLERANCE};
use crate::evidence::obstruction::{obstruction_within, pattern_text};
use crate::evidence::shared::SharedEvidence;
use crate::evidence::trials::{horizon, slow_mode_horizon, DelayKind, Start, TrialSetup};
use crate::findings::{Computed, Findings, LinearisedCase, LinearisedConstant, LinearisedRate, TheoremLFindings};
use crate::verdict::plain;
use crate::verdict::{sig, ClaimReport, Counterexample, Profile, Table, Tally};
use pfc_analysis::linear::theorem_l;
use pfc_models::{DelayBounds, DelayPattern, Formation};

/// The `theorem-l` claim, from the run's shared brackets and rate curve and its own trials.
pub fn check(shared: &SharedEvidence) -> ClaimReport {
    let profile = shared.profile();
    let linear = shared.linear();
    let trials = linearised_trials(profile, &linear.brackets);
    theorem_l_report(profile, &linear.brackets, &trials, &linear.rates)
}

/// Theorem L's typed findings: δ per case where it was searched, β per gain, the constants.
pub fn findings(brackets: &[CaseBounds], trials: &[LinearisedTrial], rates: &[RatePoint]) -> TheoremLFindings {
    let delta = |l: &Linearised| match l {
        Linearised::Certified(c) => Some(Computed::Certified(c.tau_hi - c.tau_lo)),
        Linearised::NoneCertified => Some(Computed::NoneCertified),
        Linearised::NotComputed => None,
    };
    TheoremLFindings {
        cases: brackets
            .iter()
            .filter_map(|b| {
                let delta = delta(&b.linearised)?;
                Some(LinearisedCase { n: b.case.formation.n(), gain: b.case.gain, tau_mean: b.tau_mean(), delta })
            })
            .collect(),
        rates: rates
            .iter()
            .map(|r| LinearisedRate {
                n: 4,
                gain: r.gain,
                beta_max: r.linearised().map_or(Computed::NoneCertified, Computed::Certified),
            })
            .collect(),
        constants: linearised_constants(trials),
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

/// Trials at every Theorem L certificate: constant delays at either end, one per pair at
/// alternating ends, random switching; horizon from the slowest rigid root.
pub fn linearised_trials(profile: Profile, brackets: &[CaseBounds]) -> Vec<LinearisedTrial> {
    let mut out = Vec::new();
    for b in brackets {
        let Some(cert) = b.linearised.certificate() else { continue };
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
                case: b.label(),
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
        match &b.linearised {
            Linearised::NotComputed => continue,
            Linearised::NoneCertified => rows.push(vec![b.label(), "none".into(), "—".into(), "—".into(), "—".into()]),
            Linearised::Certified(cert) => {
                let check = theorem_l::check(cert);
                let delta = cert.tau_hi - cert.tau_lo;
                if !check.rigorous {
                    t.doubt(format!("{}: the certificate did not pass its check ({:?})", b.label(), check.failure));
                }
                if b.rigid_slower() {
                    t.refute(plain_cx(format!("{}: certified where the rigid rotation is slower than β", b.label())));
                }
                if let Some(u) = b.upper_delta().filter(|&u| delta > u) {
                    t.refute(plain_cx(format!(
                        "{}: certifies δ = {} s above the proven upper end {} s",
                        b.label(),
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
                        b.label(),
                        sig(o.root().re, 4),
                        pattern_text(&o.pattern)
                    )));
                }
                rows.push(vec![
                    b.label(),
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
    let certified = brackets.iter().filter(|b| b.linearised.delta().is_some()).count();
    t.doubt_if(certified == 0, || "Theorem L certified no case".into());
    t.doubt_if(trials.is_empty(), || "no trial was run".into());
    c.verdict = t.decide();
    c.findings = Findings::TheoremL(findings(brackets, trials, rates));
    let worst = trials.iter().filter_map(|t| t.envelope.as_ref().ok().map(|e| e / t.constant)).fold(0.0f64, f64::max);
    let sizes = profile.pick("", " and N = 12");
    c.key_number = format!(
        "{certified} of {} cases (N = 4{sizes}) certified at β = {BETA}; {}",
        brackets.iter().filter(|b| b.linearised.computed()).count(),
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
                    r.linearised().map_or("none certified".into(), |b| sig(b, 4)),
                    match &r.upper {
                        Ok(upper) => upper.map_or("—".into(), |b| sig(b, 4)),
                        Err(_) => "search failed".into(),
                    },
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
