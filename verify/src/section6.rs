//! Section 6 reproduced: the shipped Example 1 and 2 runs (Figs 4–10), and the paper's
//! statements about the uncompensated controller (γ = 0) of its reference \[9\].
//!
//! With γ = 0 and one constant delay τ for every pair, (6) gives `ė = −NK e(t − τ)` for every
//! `e_ji` (α stays constant), whose characteristic equation `s + a e^{−sτ} = 0`, `a = NK`, is
//! solved by Newton's method ([`crate::roots`]): an independent route to stability (`aτ < π/2`)
//! and decay.

use crate::paper;
use crate::roots::{NoRootFound, Quasipolynomial};
use crate::scenarios;
use crate::verdict::{sig, ClaimReport, Counterexample, Figure, FigureKind, Profile, Table, Tally, Verdict};
use pfc_models::metrics::error_norm_sq;
use pfc_models::scenario::ScenarioFile;
use pfc_models::sim::Trajectory;
use pfc_models::summary::{run_scenario, RunSummary, Samples};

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
    let mut failed = Vec::new();
    for n in [4usize, 6, 8] {
        let k = 1.01 * beta / n as f64;
        for tau in [150.0, 152.0, 156.0, 158.0] {
            let a = n as f64 * k;
            let root = constant_delay_rate(a, tau).map_err(|e| e.to_string());
            let sim = simulate_constant(n, k, tau, profile).map_err(|e| e.to_string());
            for e in [root.as_ref().err(), sim.as_ref().err()].into_iter().flatten() {
                failed.push(format!("N = {n}, τ = {tau} s: {e}"));
            }
            let shown = |r: &Result<f64, String>| r.as_ref().map_or("failed".to_string(), |v| sig(*v, 3));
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
    unstable.tables.push(table.clone());
    unstable.method = "Constant delays are one admissible pattern. For them the error obeys ė = −NK e(t − τ) exactly \
                       (derived and tested in models/tests/closed_loop.rs), stable iff NKτ < π/2; the rightmost \
                       characteristic root is found by Newton's method, and the delayed closed loop is simulated \
                       (shipped simulator, γ = 0) to confirm the sign of the rate."
        .into();
    let longest_stable_constant_delay = std::f64::consts::FRAC_PI_2 / beta;
    unstable.findings = crate::Findings::Gamma0 { longest_stable_constant_delay };
    unstable
        .numbers
        .insert("π/(2β) [s]: longest constant delay with a stable K > β/N".into(), longest_stable_constant_delay);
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
            parameters: [("N", n.to_string()), ("K", format!("{k:?}")), ("tau", format!("{tau}"))]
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
    unstable.verdict = unstable_verdict(refutation, &failed);
    unstable.notes.push(
        "The claim holds in the slightly weaker form 'unstable for delays above π/(2β) ≈ 157 s', or read as \
         'not β-stable', which the next claim checks."
            .into(),
    );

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
            slow.numbers.insert(format!("best γ = 0 rate over K at constant τ = {t} s [1/s]"), *r);
        }
    }
    slow.verdict = slow_verdict(&rates);
    let at_120 = rates[0].1.as_ref().map_or_else(|e| e.to_string(), |r| sig(*r, 3));
    slow.key_number = format!("best rate over all K at τ = 120 s is {at_120} < β = {beta}");
    slow.method = "For any constant delay τ in (120, 180) s (admissible patterns) the best decay rate of ė = −NK e(t − τ) \
                   over all gains is 1/τ, reached at NKτ = 1/e; scanned over NKτ ∈ (0, 3] with the characteristic roots."
        .into();
    slow.tables.push(table);
    vec![unstable, slow]
}

/// "γ = 0 unstable above 150 s", decided once ([`Tally`]): refuted by a constant delay above
/// 150 s that both the root and the simulation show stable, whatever else failed; inconclusive
/// when a root search or a simulation failed; verified otherwise.
pub fn unstable_verdict(refutation: Option<Counterexample>, failed: &[String]) -> Verdict {
    let mut t = Tally::new();
    if let Some(cx) = refutation {
        t.refute(cx);
    }
    t.doubt_if(!failed.is_empty(), || format!("root searches or simulations failed: {}", failed.join("; ")));
    t.decide()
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
fn simulate_constant(n: usize, k: f64, tau: f64, profile: Profile) -> Result<f64, String> {
    let sc = scenarios::build(&constant_scenario(n, k, tau, profile));
    let (tr, _, _) = run_scenario(&sc).map_err(|e| format!("the simulation failed: {e}"))?;
    // oscillating decay: compare the peaks of ‖ē‖ over the second and last quarters
    let e = |k: usize| error_norm_sq(&tr.positions(k), &sc.system.formation).sqrt();
    let q = tr.steps() / 4;
    let peak = |a: usize, b: usize| (a..b).step_by(5).map(e).fold(0.0, f64::max);
    let (p1, p2) = (peak(q, 2 * q), peak(3 * q, 4 * q));
    let rate = -(p2 / p1).ln() / (2.0 * q as f64 * tr.dt());
    if rate.is_finite() {
        Ok(rate)
    } else {
        Err(format!("no finite decay rate from the peaks {p1} and {p2}"))
    }
}

/// The shipped Section 6 runs: trajectories, J/J0, ‖v_i‖, α_i, and what the paper says of each.
/// What the paper says about one of its runs (Section 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PaperSays {
    /// "the target formation is achieved": ‖ē‖ decays at β or faster.
    Converges,
    /// Converges, with the smallest J(T)/J(0) of Example 2's predictor runs.
    ConvergesBest,
    /// "unstable": ‖ē‖ does not decay (or the run diverges).
    Unstable,
    /// "slow convergence": ‖ē‖ decays, slower than β.
    TooSlow,
    /// γ = 1 ends with a smaller J(T)/J(0) than the same K with γ = 0.
    ImprovesOnGamma0,
}

impl PaperSays {
    /// The statement as the report's table shows it.
    pub fn text(self) -> &'static str {
        match self {
            Self::Converges => "converges",
            Self::ConvergesBest => "converges, best",
            Self::Unstable => "unstable",
            Self::TooSlow => "too slow",
            Self::ImprovesOnGamma0 => "improves on γ = 0",
        }
    }

    /// What the paper reports of a shipped scenario: one or more statements.
    pub fn of(name: &str) -> &'static [PaperSays] {
        use PaperSays::*;
        let example1 = name.starts_with("example1");
        let gamma1 = name.ends_with("gamma1");
        match name {
            _ if example1 && gamma1 => &[Converges],
            _ if example1 => &[Unstable],
            "example2-k0.4e-3-gamma0" => &[TooSlow],
            "example2-k0.4e-3-gamma1" => &[TooSlow, ImprovesOnGamma0],
            "example2-k1.7e-3-gamma1" => &[ConvergesBest, ImprovesOnGamma0],
            _ if gamma1 => &[ImprovesOnGamma0],
            _ => &[Unstable],
        }
    }
}

/// One shipped scenario, run (or why it could not be).
struct Run {
    name: &'static str,
    result: Result<(Trajectory, Samples, RunSummary), String>,
}

impl Run {
    fn summary(&self) -> Option<&RunSummary> {
        self.result.as_ref().ok().map(|r| &r.2)
    }

    /// The fitted decay rate of ‖ē‖, −∞ for a diverged run.
    fn rate(&self) -> Option<f64> {
        self.summary().map(|s| if s.diverged { f64::NEG_INFINITY } else { s.error_decay_rate.unwrap_or(f64::NAN) })
    }
}

/// Whether `run` shows what the paper says (false when a run it depends on failed).
fn reproduced(says: PaperSays, run: &Run, runs: &[Run]) -> bool {
    let (Some(rate), Some(sum)) = (run.rate(), run.summary()) else { return false };
    match says {
        PaperSays::Converges => rate >= BETA,
        PaperSays::ConvergesBest => {
            rate >= BETA
                && runs
                    .iter()
                    .filter(|o| o.name.starts_with("example2") && o.name.ends_with("gamma1"))
                    .all(|o| o.summary().is_some_and(|x| x.final_cost_ratio >= sum.final_cost_ratio))
        }
        PaperSays::Unstable => rate <= 0.0,
        PaperSays::TooSlow => rate > 0.0 && rate < BETA,
        PaperSays::ImprovesOnGamma0 => {
            let gamma0 = run.name.replace("gamma1", "gamma0");
            runs.iter()
                .find(|o| o.name == gamma0)
                .and_then(Run::summary)
                .is_some_and(|o| sum.final_cost_ratio < o.final_cost_ratio)
        }
    }
}

/// Section 6's runs against what the paper says of each.
pub fn check_examples(_profile: Profile) -> ClaimReport {
    let mut r = ClaimReport::new(
        "section6",
        "Section 6 simulations",
        "Example 1 (Figs 4–5): with the designed gains the predictor converges for N = 4, 6, 8 under delays in \
         (120, 180) s and γ = 0 is unstable. Example 2 (Figs 7–10, N = 12, delays in (60, 90) s): γ = 0 is too slow \
         (K = 0.4e-3) or unstable (K = 1.7e-3, 10e-3); γ = 1 improves, K = 1.7e-3 best.",
    );
    let runs: Vec<Run> = scenarios::SECTION6
        .iter()
        .map(|(name, _)| Run {
            name,
            result: run_scenario(&scenarios::build(&scenarios::file(name))).map_err(|e| e.to_string()),
        })
        .collect();
    let (met, checked) = add_run_table(&mut r, &runs);
    add_run_figures(&mut r, &runs);
    r.commands.extend(runs.iter().map(|run| scenarios::command(run.name)));
    r.notes.extend(gamma0_note(&runs));
    let failed: Vec<String> =
        runs.iter().filter_map(|run| run.result.as_ref().err().map(|e| format!("{}: {e}", run.name))).collect();
    r.findings = crate::Findings::Section6 { statements_checked: checked, statements_reproduced: met };
    r.numbers.insert("paper statements reproduced".into(), met as f64);
    r.numbers.insert("paper statements checked".into(), checked as f64);
    r.verdict = examples_verdict(&failed, runs.len(), met, checked);
    r.key_number = format!("{met} of {checked} statements on the {} runs reproduced", runs.len());
    r.method = "Each shipped scenario is simulated (dt = 0.01 s) and classified by the fitted decay rate r of ‖ē‖ \
                against the paper's β = 0.01 (settling ≈ 300 s): 'converges' r ≥ β, 'too slow' 0 < r < β, 'unstable' \
                r ≤ 0 or divergence; 'best' = smallest J(T)/J(0) of the Example 2 predictor runs; 'improves' = \
                smaller J(T)/J(0) than the same K with γ = 0. The shape of Example 2, the initial positions, \
                frames and delay samples are the toolkit's (seeded), so curves are comparable in kind, not point by \
                point."
        .into();
    r
}

/// Section 6's verdict, decided once ([`Tally`]): inconclusive when a run failed, or when a
/// statement is not reproduced (the shape, starts and delay samples of the paper are not
/// given, so a mismatch cannot refute it); verified when every statement is reproduced.
pub fn examples_verdict(failed: &[String], runs: usize, met: usize, checked: usize) -> Verdict {
    let mut t = Tally::new();
    t.doubt_if(!failed.is_empty(), || format!("{} of {runs} runs failed: {}", failed.len(), failed.join("; ")));
    t.doubt_if(met != checked || checked == 0, || {
        format!("{met} of {checked} statements on the runs reproduced; see the table")
    });
    t.decide()
}

/// The table of runs and what the paper says of each; returns (statements reproduced, checked).
fn add_run_table(r: &mut ClaimReport, runs: &[Run]) -> (usize, usize) {
    let mut table = Table {
        caption: "The shipped scenarios (300 s for Example 2, 600 s for Example 1)".into(),
        header: vec![
            "scenario".into(),
            "K".into(),
            "γ".into(),
            "J(T)/J(0)".into(),
            "decay rate of ‖ē‖ [1/s]".into(),
            "diverged".into(),
            "paper says".into(),
        ],
        rows: vec![],
    };
    let (mut met, mut checked) = (0, 0);
    for run in runs {
        let mut said = Vec::new();
        for &says in PaperSays::of(run.name) {
            let ok = reproduced(says, run, runs);
            checked += 1;
            met += ok as usize;
            said.push(format!("{}{}", says.text(), if ok { "" } else { " (NOT reproduced)" }));
        }
        let row = match &run.result {
            Ok((_, _, sum)) => vec![
                run.name.to_string(),
                sig(sum.gain, 2),
                format!("{}", sum.gamma),
                sig(sum.final_cost_ratio, 3),
                sum.error_decay_rate.map_or("—".into(), |v| sig(v, 3)),
                sum.diverged.to_string(),
                said.join("; "),
            ],
            Err(e) => {
                let dash = || "—".to_string();
                vec![run.name.to_string(), dash(), dash(), dash(), dash(), format!("run failed: {e}"), said.join("; ")]
            }
        };
        table.rows.push(row);
    }
    r.tables.push(table);
    (met, checked)
}

/// The cost curves of both examples (Figs 5, 10), every run's paths, and the speed and α plots
/// of Example 2's K = 1.7e-3 and 10e-3 runs (Figs 8–9).
fn add_run_figures(r: &mut ClaimReport, runs: &[Run]) {
    let mut cost1 = vec![];
    let mut cost2 = vec![];
    for run in runs {
        let (name, Ok((tr, s, sum))) = (run.name, &run.result) else { continue };
        let series = (
            format!("K = {}, γ = {}", sig(sum.gain, 2), sum.gamma),
            s.t.iter().copied().zip(s.cost_ratio.iter().copied()).collect(),
        );
        if name.starts_with("example1") {
            cost1.push(series);
        } else {
            cost2.push(series);
        }
        let paths = (0..tr.n())
            .map(|i| (format!("agent {}", i + 1), s.agents.iter().map(|a| (a[i].0[0], a[i].0[1])).collect()))
            .collect();
        r.figures.push(Figure {
            file: format!("{name}-trajectories.svg"),
            title: format!("{name}: trajectories (o start, × end)"),
            x_label: "x [m]".into(),
            y_label: "y [m]".into(),
            log_y: false,
            kind: FigureKind::Paths,
            series: paths,
        });
        if name.starts_with("example2-k1.7e-3") || name.starts_with("example2-k10e-3") {
            let per_agent = |f: &dyn Fn(&pfc_models::summary::AgentSample) -> f64| -> Vec<(String, Vec<(f64, f64)>)> {
                (0..tr.n())
                    .map(|i| {
                        (format!("agent {}", i + 1), s.t.iter().zip(&s.agents).map(|(t, a)| (*t, f(&a[i]))).collect())
                    })
                    .collect()
            };
            r.figures.push(Figure {
                file: format!("{name}-speed.svg"),
                title: format!("{name}: velocity norms ‖v_i‖ (Fig. 8)"),
                x_label: "t [s]".into(),
                y_label: "‖v_i‖ [m/s]".into(),
                log_y: false,
                kind: FigureKind::Lines,
                series: per_agent(&|a| a.1[0].hypot(a.1[1])),
            });
            r.figures.push(Figure {
                file: format!("{name}-alpha.svg"),
                title: format!("{name}: α_i in each agent's frame (Fig. 9)"),
                x_label: "t [s]".into(),
                y_label: "α_i [rad]".into(),
                log_y: false,
                kind: FigureKind::Lines,
                series: per_agent(&|a| a.2),
            });
        }
    }
    for (file, title, series) in [
        ("example1-cost.svg", "Example 1: J(t)/J(0) (Fig. 5)", cost1),
        ("example2-cost.svg", "Example 2: J(t)/J(0) (Fig. 10)", cost2),
    ] {
        r.figures.insert(
            0,
            Figure {
                file: file.into(),
                title: title.into(),
                x_label: "t [s]".into(),
                y_label: "J/J0".into(),
                log_y: true,
                kind: FigureKind::Lines,
                series,
            },
        );
    }
}

/// Why Example 2's K = 1.7e-3, γ = 0 run decays here though the paper reports instability.
fn gamma0_note(runs: &[Run]) -> Option<String> {
    let k = paper::EXAMPLE2[0].designed_gain;
    let mean = 0.5 * (paper::EXAMPLE2_DELAYS.0 + paper::EXAMPLE2_DELAYS.1);
    let a_tau = 12.0 * k * mean;
    let rate = runs.iter().find(|r| r.name == "example2-k1.7e-3-gamma0").and_then(Run::rate)?;
    (rate > 0.0).then(|| {
        format!(
            "Example 2, K = 1.7e-3, γ = 0: the paper reports instability; here ‖ē‖ decays at {} 1/s. With every delay \
             at the mean 75 s the loop would be stable (NKτ = {} < π/2, root decay rate {} 1/s): instability needs \
             delay variation the toolkit's seeded 1 s-dwell pattern does not produce, and the paper's own pattern \
             and shape are not given.",
            sig(rate, 3),
            sig(a_tau, 3),
            constant_delay_rate(12.0 * k, mean).map_or_else(|e| e.to_string(), |r| sig(r, 3))
        )
    })
}
