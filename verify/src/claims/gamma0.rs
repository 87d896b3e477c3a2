//! Example 1's statements about the uncompensated controller (γ = 0) of the paper's reference
//! \[9\]: unstable above 150 s, and β = 0.01 out of reach.
//!
//! With γ = 0 and one constant delay τ for every pair, (6) gives `ė = −NK e(t − τ)` for every
//! `e_ji` (α stays constant), whose characteristic equation `s + a e^{−sτ} = 0`, `a = NK`, is
//! solved by Newton's method ([`crate::evidence::roots`]): an independent route to stability (`aτ < π/2`)
//! and decay.

use crate::command::Command;
use crate::error::VerifyError;
use crate::evidence::roots::{NoRootFound, Quasipolynomial};
use crate::evidence::scenarios;
use crate::paper;
use crate::verdict::{sig, ClaimReport, Counterexample, Profile, Table, Tally, Verdict};
use pfc_models::metrics::error_norm_sq;
use pfc_models::scenario::ScenarioFile;
use pfc_models::summary::run_scenario;

/// A simulated rate below this (1/s) does not contradict an unstable root: runs near the
/// margin fit rates of a few 1e-7 1/s either way.
const SIM_MARGIN: f64 = 1e-5;

/// β of Section 6 (settling time ≈ 300 s).
const BETA: f64 = paper::EXAMPLE1_BETA;

/// The decay rate of ‖e‖ for `ė = −a e(t − τ)`: `−Re` of the rightmost root of `s + a e^{−sτ}`.
pub fn constant_delay_rate(a: f64, tau: f64) -> Result<f64, NoRootFound> {
    Quasipolynomial::uncompensated(a, tau).decay_rate()
}

/// Example 1's claim about \[9\]: "all three systems become unstable for delays larger than
/// 150 s … with any control gain K larger than" β/N, and "a settling time of 300 s is not
/// possible without delay compensation".
pub fn check_uncompensated(profile: Profile) -> Vec<ClaimReport> {
    let beta = BETA;
    let mut unstable = ClaimReport::new(
        "gamma0-unstable",
        "Example 1: γ = 0 unstable above 150 s",
        "Without compensation (γ = 0) the Example 1 systems (N = 4, 6, 8) are unstable for delays larger than 150 s \
         with any K above β/N (β = 0.01).",
    );
    let mut slow = ClaimReport::new(
        "gamma0-slow",
        "Example 1: β = 0.01 unreachable with γ = 0",
        "A settling time of 300 s (β = 0.01) is not possible without delay compensation for delays in (120, 180) s.",
    );
    let mut table = Table {
        caption: "γ = 0, one constant delay τ for all pairs: decay rate of ‖ē‖ = −Re(rightmost root of s + NK e^{−sτ})"
            .into(),
        header: vec![
            "N".into(),
            "β/N".into(),
            "K".into(),
            "τ [s]".into(),
            "NKτ".into(),
            "root decay rate [1/s]".into(),
            "simulated rate [1/s]".into(),
        ],
        rows: vec![],
    };
    let mut counter: Option<(usize, f64, f64, f64, f64)> = None;
    // (τ, unstable by both the root and the simulation) of every delay tried
    let mut tried: Vec<(f64, bool)> = Vec::new();
    let mut failed = Vec::new();
    for n in [4usize, 6, 8] {
        let k = 1.01 * beta / n as f64;
        for tau in [150.0, 152.0, 156.0, 158.0] {
            let a = n as f64 * k;
            let root = constant_delay_rate(a, tau).map_err(VerifyError::from);
            let sim = simulate_constant(n, k, tau, profile);
            for e in [root.as_ref().err(), sim.as_ref().err()].into_iter().flatten() {
                failed.push(format!("N = {n}, τ = {tau} s: {e}"));
            }
            // unstable: the exact root right of 0, and a simulation that does not clearly decay
            // (a short run near the margin may fit a rate within SIM_MARGIN of 0 either way)
            let unstable_root = root.as_ref().is_ok_and(|v| *v < 0.0);
            let sim_agrees = sim.as_ref().is_ok_and(|v| *v < SIM_MARGIN);
            tried.push((tau, unstable_root && sim_agrees));
            let shown = |r: &Result<f64, VerifyError>| r.as_ref().map_or("failed".to_string(), |v| sig(*v, 3));
            table.rows.push(vec![
                n.to_string(),
                sig(beta / n as f64, 3),
                sig(k, 4),
                format!("{tau}"),
                sig(a * tau, 4),
                shown(&root),
                shown(&sim),
            ]);
            if let (true, Ok(root), Ok(sim), None) = (tau > 150.0, &root, &sim, &counter) {
                if *root > 0.0 && *sim > 0.0 {
                    counter = Some((n, k, tau, *root, *sim));
                }
            }
        }
    }
    // N = 6 and 8 have the same NK, hence the same roots: the section shows N = 4, the CSV all
    let mut shown = table.clone();
    shown.rows.retain(|row| row[0] == "4");
    shown.caption = format!("{} (N = 4; N = 6, 8 share NK and the roots: CSV)", table.caption);
    unstable.tables.push(shown);
    unstable.tables.push(table);
    unstable.method = "Constant delays are one admissible pattern. For them the error obeys ė = −NK e(t − τ) exactly \
                       (derived and tested in models/tests/closed_loop.rs), stable iff NKτ < π/2; the rightmost \
                       characteristic root is found by Newton's method, and the delayed closed loop is simulated \
                       (shipped simulator, γ = 0) to confirm the sign of the rate."
        .into();
    let longest_stable_constant_delay = std::f64::consts::FRAC_PI_2 / beta;
    unstable.findings = crate::Findings::Gamma0 { longest_stable_constant_delay };
    let refutation = counter.map(|(n, k, tau, root, sim)| {
        unstable.key_number = format!("stable at τ = {tau} s with K = 1.01 β/N (rate {} 1/s)", sig(root, 2));
        let file = constant_scenario(n, k, tau, profile);
        Counterexample {
            description: format!(
                "N = {n}, K = {} (> β/N), one constant delay τ = {tau} s > 150 s for every pair, γ = 0: \
                 stable (root decay rate {}, simulated {} 1/s); every K ∈ (β/N, π/(2Nτ)) is stable for \
                 τ < π/(2β) = {} s",
                sig(k, 4),
                sig(root, 3),
                sig(sim, 3),
                sig(std::f64::consts::FRAC_PI_2 / beta, 5)
            ),
            parameters: [("N", n.to_string()), ("K (1/s)", format!("{k:?}")), ("τ (s)", format!("{tau}"))]
                .into_iter()
                .map(|(a, b)| (a.to_string(), b))
                .collect(),
            scenario: Some(file.to_toml()),
            replay: None,
        }
    });
    if refutation.is_none() {
        unstable.key_number = "no stable constant-delay case above 150 s".into();
    }
    // the rounding: above π/(2β) every K > β/N has NKτ > π/2; every row above it must be unstable
    let threshold = std::f64::consts::FRAC_PI_2 / beta;
    let above: Vec<bool> = tried.iter().filter(|(tau, _)| *tau > threshold).map(|(_, unstable)| *unstable).collect();
    let corrected_holds = !above.is_empty() && above.iter().all(|&u| u);
    unstable.verdict = unstable_verdict(refutation, &failed, corrected_holds.then_some(threshold));

    // β-stability: the best decay rate of ė = −a e(t − τ) over a is 1/τ (at aτ = 1/e).
    let best_rate = |tau: f64| -> Result<f64, NoRootFound> {
        let grid = profile.pick(200, 2000);
        let mut best = f64::NEG_INFINITY;
        for g in 1..=grid {
            best = best.max(constant_delay_rate(3.0 * g as f64 / grid as f64 / tau, tau)?);
        }
        Ok(best)
    };
    let rates: Vec<(f64, Result<f64, NoRootFound>)> =
        [120.0, 150.0, 180.0].iter().map(|t| (*t, best_rate(*t))).collect();
    for (t, r) in &rates {
        if let Ok(r) = r {
            slow.show_real(format!("best γ = 0 decay rate over K at constant τ = {t} s"), *r, "1/s");
        }
    }
    slow.verdict = slow_verdict(&rates);
    let at_120 = rates[0].1.as_ref().map_or_else(|e| e.to_string(), |r| sig(*r, 3));
    slow.key_number = format!("best rate over all K at τ = 120 s is {at_120} < β = {beta}");
    slow.method = "For any constant delay τ in (120, 180) s (admissible patterns) the best decay rate of ė = −NK e(t − τ) \
                   over all gains is 1/τ, reached at NKτ = 1/e; scanned over NKτ ∈ (0, 3] with the characteristic roots."
        .into();
    // the same table as the claim above: shown there only
    slow.shown_table = None;
    for c in [&mut unstable, &mut slow] {
        c.commands.push(Command::test("pfc-verify", "uncompensated"));
    }
    vec![unstable, slow]
}

/// "γ = 0 unstable above 150 s", decided once ([`Tally`]): false by a constant delay above
/// 150 s that both the root and the simulation show stable, whatever else failed — a rounding
/// (*false as printed, true corrected*) when `corrected` carries π/(2β) and every delay tried
/// above it was unstable by root and simulation; inconclusive when a root search or a
/// simulation failed; verified otherwise.
pub fn unstable_verdict(refutation: Option<Counterexample>, failed: &[String], corrected: Option<f64>) -> Verdict {
    let mut t = Tally::new();
    if let Some(cx) = refutation {
        t.refute(cx);
    }
    t.doubt_if(!failed.is_empty(), || format!("root searches or simulations failed: {}", failed.join("; ")));
    t.decide().corrected_by(corrected.map(|threshold| {
        format!(
            "150 s is π/(2β) = {} s rounded down: above π/(2β) every K > β/N gives NKτ > π/2, unstable (every delay tried above it has its root right of 0, and no simulation of it decays).",
            crate::verdict::plain(threshold, 4)
        )
    }))
}

/// "β = 0.01 unreachable with γ = 0", decided once ([`Tally`]): verified when the best rate
/// over all gains stays below β at every constant delay tried (an admissible pattern no gain
/// makes β-stable proves the claim); inconclusive when some gain reaches β at a constant delay
/// (other patterns might still be slower: no refutation), or a root search failed.
pub fn slow_verdict(rates: &[(f64, Result<f64, NoRootFound>)]) -> Verdict {
    let mut t = Tally::new();
    for (tau, rate) in rates {
        match rate {
            Ok(r) if *r < BETA => {}
            Ok(r) => t.doubt(format!("a constant delay τ = {tau} s reaches rate {r}")),
            Err(e) => t.doubt(format!("τ = {tau} s: {e}")),
        }
    }
    t.doubt_if(rates.is_empty(), || "no delay was checked".into());
    t.decide()
}

fn constant_scenario(n: usize, k: f64, tau: f64, profile: Profile) -> ScenarioFile {
    let mut file = scenarios::file(&format!("example1-n{n}-gamma0"));
    file.name = Some(format!("example1-n{n}-gamma0-constant-{tau}s"));
    file.description = Some(format!("γ = 0 with one constant delay {tau} s and K = {k:e}: stable although τ > 150 s"));
    file.controller.gain = k;
    file.delay.lo = tau;
    file.delay.hi = tau;
    file.delay.pattern = pfc_models::DelayPattern::Constant { tau };
    file.simulation.duration = profile.pick(6000.0, 30000.0);
    file.simulation.dt = 0.1;
    file.simulation.output_every = 100;
    file
}

/// Simulated decay rate of ‖ē‖ for a constant delay (fit of the log of the peaks).
fn simulate_constant(n: usize, k: f64, tau: f64, profile: Profile) -> Result<f64, VerifyError> {
    let sc = scenarios::build(&constant_scenario(n, k, tau, profile));
    let (tr, _, _) = run_scenario(&sc)?;
    // oscillating decay: compare the peaks of ‖ē‖ over the second and last quarters
    let e = |k: usize| error_norm_sq(&tr.positions(k), &sc.system.formation).sqrt();
    let q = tr.steps() / 4;
    let peak = |a: usize, b: usize| (a..b).step_by(5).map(e).fold(0.0, f64::max);
    let (p1, p2) = (peak(q, 2 * q), peak(3 * q, 4 * q));
    let rate = -(p2 / p1).ln() / (2.0 * q as f64 * tr.dt());
    if rate.is_finite() {
        Ok(rate)
    } else {
        Err(VerifyError::NotFinite {
            what: format!("the decay rate from the peaks {p1} and {p2} of ‖ē‖"), value: rate
        })
    }
}
