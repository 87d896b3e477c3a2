//! Lemma 2's checker: runs, findings, verdict, report.

use super::adversary::{Adversary, Goal};
use super::gain::GainStudy;
use super::ode::{self, OdeComparison};
use super::run::{RunSpec, REPLAY_FILE};
use super::signals::{signals, Residuals, Signals};
use super::{AlphaReading, Lemma2Error, Matrices, Result};
use crate::command::Command;
use crate::evidence::replay::{replays_exactly, rerun, run_scenario, run_with_schedule, turned_scenario, DelayedRun};
use crate::verdict::{sig, ClaimReport, Counterexample, Figure, FigureKind, Profile, Table, Tally, Verdict};
use pfc_models::scenario::{FramesSpec, InitialSpec};
use std::collections::BTreeMap;

/// Slack on the relative residuals of (15), (16), (25), (26): they are identities of the
/// zero-order-hold trajectory, so only rounding (≲ 10⁻¹¹ after cancellations) remains.
pub const RESIDUAL_TOLERANCE: f64 = 1e-9;

/// Slack on `|α^τ_i` recomputed − recorded`|` (radians): both are atan2 of the same sums.
pub const ALPHA_TOLERANCE: f64 = 1e-9;

/// The gain claim counts as violated above `1 + GAIN_MARGIN`: the L2 norms are rectangle
/// sums on the grid of the run, whose relative error is O(dt · rate of change).
pub const GAIN_MARGIN: f64 = 1e-2;

/// Assumption 1 is checked at the grid times only; the H tested is this fraction of its
/// grid minimum so that it also holds between them.
pub const ASSUMPTION1_SAFETY: f64 = 0.95;

/// The smallest observed order of the ODE comparison accepted as O(dt).
pub const MIN_ORDER: f64 = 0.8;

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct Lemma2Setup {
    /// Runs with random delays; the first one's system also serves the ODE study and the
    /// adversaries.
    pub runs: Vec<RunSpec>,
    /// H of Assumption 1 and (13); `None`: `Σ_j Σ_i ‖c_ji‖²` of the formation.
    pub h: Option<f64>,
    /// Time steps of the ODE comparison (first run), decreasing.
    pub ode_dts: Vec<f64>,
    /// Time steps of the adversarial runs, decreasing: the violation must persist as dt shrinks.
    pub adversary_dts: Vec<f64>,
    /// What the adversarial runs maximise (one set of runs per goal).
    pub adversary_goals: Vec<Goal>,
    /// Delay candidates per pair of the adversary, evenly spaced in `[τ_lo, τ_hi]`.
    pub candidates: usize,
}

/// Example 1 of the paper: K from its Fig. 4/5 (inputs to the check, not results).
fn example1(n: usize, gain: f64, dt: f64, duration: f64) -> RunSpec {
    RunSpec { n, radius: 6.0, gain, tau_lo: 120.0, tau_hi: 180.0, seed: 4, dwell: 1.0, duration, dt }
}

impl Lemma2Setup {
    /// Example 1's circles (N = 4; N = 4, 6, 8 in the full profile) with the paper's gains, and the profile's
    /// time steps and budgets.
    pub fn for_profile(profile: Profile) -> Self {
        let runs = match profile {
            Profile::Quick => vec![example1(4, 5.0e-3, 0.2, 600.0)],
            Profile::Full => {
                vec![example1(4, 5.0e-3, 0.05, 600.0), example1(6, 3.3e-3, 0.1, 600.0), example1(8, 2.6e-3, 0.1, 600.0)]
            }
        };
        Self {
            runs,
            h: None,
            ode_dts: profile.pick(vec![0.4, 0.2, 0.1], vec![0.4, 0.2, 0.1, 0.05, 0.025]),
            adversary_dts: profile.pick(vec![0.5, 0.25], vec![0.5, 0.25, 0.125]),
            adversary_goals: profile.pick(vec![Goal::RhoOverXi], vec![Goal::RhoOverXi, Goal::Rotation]),
            candidates: profile.pick(5, 9),
        }
    }

    fn validate(&self) -> Result<()> {
        for (what, got) in [
            ("runs", self.runs.len()),
            ("ode_dts", self.ode_dts.len()),
            ("adversary_dts", self.adversary_dts.len()),
            ("adversary_goals", self.adversary_goals.len()),
        ] {
            if got < 1 {
                return Err(Lemma2Error::TooFew { what, min: 1, got });
            }
        }
        if self.ode_dts.len() < 2 {
            return Err(Lemma2Error::TooFew { what: "ode_dts (a convergence study)", min: 2, got: self.ode_dts.len() });
        }
        Ok(())
    }
}

/// One run, analysed under both readings.
#[derive(Debug, Clone)]
pub struct RunFindings {
    /// The run's name, as the report shows it.
    pub label: String,
    /// The run itself, with the scenario that reproduces it.
    pub run: DelayedRun,
    /// The H the signals were computed with.
    pub h: f64,
    /// The largest residuals of (15), (16), (25), (26) under each α reading.
    pub residuals: Vec<(AlphaReading, Residuals)>,
    /// The gain claim of (20) under each α reading.
    pub gains: Vec<GainStudy>,
}

/// Everything the checker found.
#[derive(Debug, Clone)]
pub struct Lemma2Findings {
    /// Each random-delay run, analysed.
    pub runs: Vec<RunFindings>,
    /// The deviation of the integrated model (25) from the first run, per time step and reading.
    pub ode: Vec<OdeComparison>,
}

fn h_of(setup: &Lemma2Setup, run: &DelayedRun) -> f64 {
    setup.h.unwrap_or_else(|| run.system.formation.assumption1_sum_at_target())
}

/// Both readings' residuals and gain studies of one run.
pub fn analyse(label: String, run: DelayedRun, h: f64, matrices: &Matrices) -> Result<RunFindings> {
    matrices.validate(run.system.formation.n())?;
    let gamma = run.system.controller.gamma();
    if gamma != 1.0 {
        return Err(Lemma2Error::NotPredictor(gamma));
    }
    let delta = run.system.controller.bounds().delta();
    if delta <= 0.0 {
        return Err(Lemma2Error::NoDelayInterval(delta));
    }
    let mut found = RunFindings { label, h, residuals: Vec::new(), gains: Vec::new(), run };
    for reading in AlphaReading::BOTH {
        let s = signals(&found.run, matrices, h, reading)?;
        found.residuals.push((reading, s.residuals));
        let frames = found.run.system.frames.angles();
        found.gains.push(GainStudy::new(&s, &found.run.system.formation, h, frames, found.run.trajectory.dt()));
    }
    Ok(found)
}

/// (25) integrated and compared at every time step of `dts`, both readings.
pub fn ode_study(spec: &RunSpec, dts: &[f64], h: f64, matrices: &Matrices) -> Result<Vec<OdeComparison>> {
    let mut out = Vec::new();
    for dt in dts {
        let run = run_scenario(&RunSpec { dt: *dt, ..spec.clone() }.scenario())?;
        for reading in AlphaReading::BOTH {
            let s: Signals = signals(&run, matrices, h, reading)?;
            let model = ode::integrate(&run, &s, matrices)?;
            out.push(OdeComparison { reading, dt: *dt, deviation: ode::deviation(&model, &s) });
        }
    }
    Ok(out)
}

/// Runs the setup's nominal and adversarial runs and the ODE study with the given matrices
/// (built for the first run's formation; the other runs get the printed ones).
pub fn investigate(setup: &Lemma2Setup, first_matrices: &Matrices) -> Result<Lemma2Findings> {
    setup.validate()?;
    let mut runs = Vec::new();
    for (r, spec) in setup.runs.iter().enumerate() {
        let run = run_scenario(&spec.scenario())?;
        let h = h_of(setup, &run);
        let printed;
        let matrices = if r == 0 {
            first_matrices
        } else {
            printed = Matrices::printed(&run.system.formation, h)?;
            &printed
        };
        runs.push(analyse(format!("N={} random delays, dt={}", spec.n, spec.dt), run, h, matrices)?);
    }
    let first = &setup.runs[0];
    let h = runs[0].h;
    for goal in &setup.adversary_goals {
        for reading in AlphaReading::BOTH {
            for dt in &setup.adversary_dts {
                let scenario = RunSpec { dt: *dt, ..first.clone() }.scenario();
                let base = rerun(&scenario, None)?;
                let sys = &base.system;
                let mut adversary = Adversary::new(
                    &sys.formation,
                    sys.frames.angles(),
                    base.bounds,
                    sys.controller.convention(),
                    reading,
                    h,
                    *goal,
                    setup.candidates,
                );
                let run = run_with_schedule(&scenario, &mut adversary, REPLAY_FILE)?;
                let label = format!("N={} adversary {} ({}), dt={}", first.n, goal.label(), reading.label(), dt);
                runs.push(analyse(label, run, h, first_matrices)?);
            }
        }
    }
    let ode = ode_study(first, &setup.ode_dts, h, first_matrices)?;
    Ok(Lemma2Findings { runs, ode })
}

// ---------------------------------------------------------------------------------------------
// verdict

fn max_residual(findings: &Lemma2Findings, pick: impl Fn(&Residuals) -> f64) -> (f64, usize, AlphaReading) {
    let mut worst = (0.0, 0, AlphaReading::Current);
    for (r, run) in findings.runs.iter().enumerate() {
        for (reading, res) in &run.residuals {
            if pick(res) > worst.0 {
                worst = (pick(res), r, *reading);
            }
        }
    }
    worst
}

fn scenario_counterexample(
    run: &RunFindings,
    description: String,
    mut parameters: BTreeMap<String, String>,
) -> Counterexample {
    let spec = &run.run.scenario;
    parameters.insert("run".into(), run.label.clone());
    parameters.insert("dt (s)".into(), spec.simulation.dt.to_string());
    parameters.insert("duration (s)".into(), spec.simulation.duration.to_string());
    let seed = match (&spec.frames, &spec.initial) {
        (FramesSpec::Seeded { seed }, _) | (_, InitialSpec::Paper { seed, .. }) => seed.to_string(),
        _ => "given".into(),
    };
    parameters.insert("seed".into(), seed);
    parameters.insert(
        "replays bit for bit".into(),
        replays_exactly(&run.run).map_or_else(|e| e.to_string(), |b| b.to_string()),
    );
    Counterexample {
        description,
        parameters,
        scenario: Some(spec.to_toml()),
        replay: run.run.replay.clone().map(|csv| (REPLAY_FILE.to_string(), csv)),
    }
}

/// The identity part: (15), (16), (25), (26) at rounding level, α of (8) as recorded.
pub fn identity_verdict(findings: &Lemma2Findings) -> Verdict {
    if findings.runs.iter().all(|r| r.residuals.is_empty()) {
        return Verdict::Inconclusive { why: "no run gave residuals to check the identities on".into() };
    }
    let finite = |x: &Residuals| [x.artstein, x.control, x.model, x.xi, x.alpha_record].iter().all(|v| v.is_finite());
    for run in &findings.runs {
        if let Some((reading, _)) = run.residuals.iter().find(|(_, x)| !finite(x)) {
            return Verdict::Inconclusive {
                why: format!(
                    "a residual is not finite in run {} (α of the {}): the identities could not be evaluated",
                    run.label,
                    reading.label()
                ),
            };
        }
    }
    let (alpha, r, _) = max_residual(findings, |x| x.alpha_record);
    if alpha > ALPHA_TOLERANCE {
        return Verdict::Inconclusive {
            why: format!(
                "α of (8) recomputed differs from the simulator's by {} rad in run {}",
                sig(alpha, 3),
                findings.runs[r].label
            ),
        };
    }
    type Pick = fn(&Residuals) -> f64;
    let parts: [(&str, Pick); 4] = [
        ("(15) z_j - z_i = -N q_ji", |x| x.artstein),
        ("(16) u_i = K z_i + (δK/2) Σ ω_ki − K R(α) Σ c_ki − K h_i ρ_i", |x| x.control),
        ("(25) q̄̇ = −NKē + (δK/2) B1 ω̄ + K B2 ρ̄", |x| x.model),
        ("(26) ξ̄ = δ D ω̄ against (20)", |x| x.xi),
    ];
    for (name, pick) in parts {
        let (value, r, reading) = max_residual(findings, pick);
        if value > RESIDUAL_TOLERANCE {
            let description = format!(
                "{name} fails: relative residual {} (tolerance {RESIDUAL_TOLERANCE:e}) with α of the {}",
                sig(value, 3),
                reading.label()
            );
            let parameters = BTreeMap::from([
                ("residual".to_string(), sig(value, 6)),
                ("α reading".to_string(), reading.label().to_string()),
            ]);
            return Verdict::Refuted {
                counterexample: scenario_counterexample(&findings.runs[r], description, parameters),
            };
        }
    }
    Verdict::Verified
}

fn ode_of(findings: &Lemma2Findings, reading: AlphaReading) -> Vec<OdeComparison> {
    findings.ode.iter().filter(|c| c.reading == reading).copied().collect()
}

/// The ODE part: the deviation of (25) integrated from the simulation falls like O(dt).
pub fn ode_verdict(findings: &Lemma2Findings) -> Verdict {
    for reading in AlphaReading::BOTH {
        let comparisons = ode_of(findings, reading);
        if comparisons.len() < 2 || comparisons.iter().any(|c| !c.deviation.is_finite()) {
            // No observed order to judge (too few step sizes, or a failed integration): not a refutation.
            return Verdict::Inconclusive {
                why: format!(
                    "the ODE comparison ({} reading) has {} step size(s) with deviations {}: no observed order",
                    reading.label(),
                    comparisons.len(),
                    comparisons.iter().map(|c| sig(c.deviation, 3)).collect::<Vec<_>>().join(", ")
                ),
            };
        }
        let orders = ode::observed_orders(&comparisons);
        let last = orders.last().copied().unwrap_or(f64::NAN);
        if last.is_nan() || last < MIN_ORDER {
            let description = format!(
                "(25) integrated from the recorded eta does not approach the delayed simulation as dt halves ({} reading): \
                 deviations {}, last observed order {}",
                reading.label(),
                comparisons.iter().map(|c| sig(c.deviation, 3)).collect::<Vec<_>>().join(", "),
                sig(last, 3)
            );
            let parameters = BTreeMap::from([("α reading".to_string(), reading.label().to_string())]);
            return Verdict::Refuted {
                counterexample: scenario_counterexample(&findings.runs[0], description, parameters),
            };
        }
    }
    Verdict::Verified
}

/// A sampled case of the gain claim: the largest ratio of one run, reading and frame at the
/// admissible H.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainCase {
    /// The run's index in [`Lemma2Findings::runs`].
    pub run: usize,
    /// The agent (0-based) with the largest ratio.
    pub agent: usize,
    /// Turn of the global frame (0: the simulation's).
    pub phi: f64,
    /// `‖ρ_i‖_2 / ‖ξ_i‖_2` at `h`.
    pub ratio: f64,
    /// `min(H, 0.95 · Assumption 1's grid minimum in that frame)`.
    pub h: f64,
    /// Assumption 1's grid minimum in that frame.
    pub h_assumption1: f64,
}

fn gain_case(findings: &Lemma2Findings, r: usize, g: &GainStudy, phi: f64) -> GainCase {
    let cap = findings.runs[r].h;
    let (agent, ratio) = g.admissible_ratio(phi, cap, ASSUMPTION1_SAFETY);
    GainCase {
        run: r,
        agent,
        phi,
        ratio,
        h: g.admissible_h(phi, cap, ASSUMPTION1_SAFETY),
        h_assumption1: g.assumption1_h(phi),
    }
}

/// The worst case of a reading: in the simulation frame if some run violates the claim there,
/// else in the worst turned frame of any run.
pub fn worst_gain(findings: &Lemma2Findings, reading: AlphaReading) -> Option<GainCase> {
    let studies = || {
        findings
            .runs
            .iter()
            .enumerate()
            .filter_map(|(r, run)| run.gains.iter().find(|g| g.reading == reading).map(|g| (r, g)))
    };
    let largest = |cases: Vec<GainCase>| cases.into_iter().max_by(|a, b| a.ratio.total_cmp(&b.ratio));
    let in_simulation = largest(studies().map(|(r, g)| gain_case(findings, r, g, 0.0)).collect())?;
    if in_simulation.ratio > 1.0 + GAIN_MARGIN {
        return Some(in_simulation);
    }
    largest(
        studies()
            .map(|(r, g)| gain_case(findings, r, g, g.worst_admissible_frame(findings.runs[r].h, ASSUMPTION1_SAFETY).0))
            .collect(),
    )
}

/// The gain claim of (20): refuted when it fails under both readings of α.
pub fn gain_verdict(findings: &Lemma2Findings) -> Verdict {
    let (Some(current), Some(mid)) =
        (worst_gain(findings, AlphaReading::Current), worst_gain(findings, AlphaReading::MidDelay))
    else {
        return Verdict::Inconclusive { why: "no run to measure the gain claim on".into() };
    };
    if !(current.ratio.is_finite() && mid.ratio.is_finite()) {
        return Verdict::Inconclusive {
            why: format!("the gain ratio could not be computed ({} and {})", current.ratio, mid.ratio),
        };
    }
    if current.ratio <= 1.0 + GAIN_MARGIN || mid.ratio <= 1.0 + GAIN_MARGIN {
        return Verdict::Verified;
    }
    let found = &findings.runs[mid.run];
    let mut parameters = BTreeMap::from([
        ("α reading".to_string(), "mid-delay positions (the current-positions reading fails too)".to_string()),
        ("agent".to_string(), (mid.agent + 1).to_string()),
        ("H tested (m²)".to_string(), sig(mid.h, 6)),
        ("Assumption 1's minimum on the grid (m²)".to_string(), sig(mid.h_assumption1, 6)),
        ("‖ρ_i‖/‖ξ_i‖".to_string(), sig(mid.ratio, 6)),
        ("‖ρ_i‖/‖ξ_i‖, α of the current positions".to_string(), sig(current.ratio, 6)),
        ("global frame turned by (rad)".to_string(), sig(mid.phi, 6)),
    ]);
    let description = format!(
        "‖ρ_{i}‖_2 / ‖ξ_{i}‖_2 = {} > 1 at H = {} (Assumption 1 holds along the run: its minimum on the grid is {}), \
         α of the mid-delay positions{}, delays of run \"{}\"; with α of the current positions the worst ratio is {}",
        sig(mid.ratio, 4),
        sig(mid.h, 4),
        sig(mid.h_assumption1, 4),
        if mid.phi == 0.0 { String::new() } else { format!(", global frame turned by {} rad", sig(mid.phi, 4)) },
        found.label,
        sig(current.ratio, 4),
        i = mid.agent + 1,
    );
    let mut cx = scenario_counterexample(found, description, parameters.clone());
    if mid.phi != 0.0 {
        let turned = turned_scenario(&found.run, mid.phi);
        let replays = rerun(&turned, found.run.replay.as_deref()).map_or_else(|e| e.to_string(), |_| "yes".into());
        parameters.insert("the turned scenario runs".into(), replays);
        cx.parameters.extend(parameters);
        cx.scenario = Some(turned.to_toml());
    }
    Verdict::Refuted { counterexample: cx }
}

/// The overall verdict, decided once from the three parts ([`Tally`]): a refutation of the
/// identities, of the ODE or of the gain claim stands whatever failed in another part.
pub fn verdict(findings: &Lemma2Findings) -> Verdict {
    let mut t = Tally::new();
    for part in [identity_verdict(findings), ode_verdict(findings), gain_verdict(findings)] {
        t.absorb(part);
    }
    t.decide()
}

// ---------------------------------------------------------------------------------------------
// report

/// The printed matrices for the first run of a setup.
pub fn printed_for(setup: &Lemma2Setup) -> Result<Matrices> {
    setup.validate()?;
    let spec = &setup.runs[0];
    let formation = pfc_models::Formation::circle(spec.n, spec.radius)?;
    let h = setup.h.unwrap_or_else(|| formation.assumption1_sum_at_target());
    Matrices::printed(&formation, h)
}

/// Lemma 2 with the printed matrices.
pub fn check(profile: Profile) -> ClaimReport {
    let setup = Lemma2Setup::for_profile(profile);
    match printed_for(&setup) {
        Ok(m) => check_with(&setup, &m),
        Err(e) => inconclusive(e),
    }
}

fn blank() -> ClaimReport {
    let mut report = ClaimReport::new(
        "lemma2",
        "Lemma 2",
        "The loop (1) + (6) with γ = 1 equals the delay-free interconnection (11): q̄̇ = −NKē + (δK/2) B1 \
         ω̄ + K B2 ρ̄ (25), η = (ω̄, ρ̄) = Δ y with ‖Δ‖ ≤ 1, where ρ_i = Δ_ρ,i ξ_i \
         has L2 gain ≤ 1 (20).",
    );
    report.method = format!(
        "Delayed runs of Example 1 (models crate; random delays, and adversaries that pick every delay at every step to \
         maximise |ρ_i| − |ξ_i| or the turn of α^τ_i). From each record, in the global frame: ω (17), α^τ of \
         (8) from each agent's own-frame measurements, ρ (18), ξ (20), z (15), for α = argmin J of the current or of the \
         mid-delay positions. Pointwise: (15), (16), (25) with B1, B2 of the analysis crate, (26) with its D, relative \
         tolerance {RESIDUAL_TOLERANCE:e}. (25) integrated by Dopri5 (rtol 1e-10) driven by the recorded eta held on each step, \
         compared with the simulation at dt halving (expected O(dt), observed order ≥ {MIN_ORDER}). Gain claim: L2 norms on the \
         grid; ξ in every global frame (ξ_i(φ) = cos φ ξ_i + sin φ ξ⊥_i, 0.5 degree grid); H capped by \
         {ASSUMPTION1_SAFETY} × Assumption 1's minimum along the run; violation above 1 + {GAIN_MARGIN}."
    );
    report.commands = vec![Command::test("pfc-verify", "lemma2::"), Command::pfc(["report", "--only", "lemma2"])];
    report
}

fn inconclusive(e: Lemma2Error) -> ClaimReport {
    let mut report = blank();
    report.verdict = Verdict::Inconclusive { why: e.to_string() };
    report
}

/// Lemma 2 with explicit matrices for the first run (tests plant bugs in them).
pub fn check_with(setup: &Lemma2Setup, first_matrices: &Matrices) -> ClaimReport {
    let findings = match investigate(setup, first_matrices) {
        Ok(f) => f,
        Err(e) => return inconclusive(e),
    };
    let mut report = blank();
    report.verdict = verdict(&findings);
    fill(&mut report, &findings);
    report
}

fn residual_table(findings: &Lemma2Findings) -> Table {
    let mut rows = Vec::new();
    for run in &findings.runs {
        for (reading, r) in &run.residuals {
            rows.push(vec![
                run.label.clone(),
                reading.label().into(),
                sig(r.artstein, 2),
                sig(r.control, 2),
                sig(r.model, 2),
                sig(r.xi, 2),
                sig(r.alpha_record, 2),
            ]);
        }
    }
    Table {
        caption: "Largest relative residuals over all grid times".into(),
        header: ["run", "α of", "(15)", "(16)", "(25)", "(26)", "α (8) vs record [rad]"].map(String::from).to_vec(),
        rows,
    }
}

fn ode_table(findings: &Lemma2Findings) -> Table {
    let mut rows = Vec::new();
    for reading in AlphaReading::BOTH {
        let comparisons = ode_of(findings, reading);
        let orders = ode::observed_orders(&comparisons);
        for (c, comparison) in comparisons.iter().enumerate() {
            let order = if c == 0 { "-".to_string() } else { sig(orders[c - 1], 3) };
            rows.push(vec![reading.label().into(), comparison.dt.to_string(), sig(comparison.deviation, 3), order]);
        }
    }
    Table {
        caption: "Delay-free model (25) by Dopri5 vs the delayed simulation: max |q̄_model − q̄_sim| / max |q̄_sim|"
            .into(),
        header: ["α of", "dt [s]", "deviation", "observed order"].map(String::from).to_vec(),
        rows,
    }
}

fn gain_table(findings: &Lemma2Findings) -> Table {
    let mut rows = Vec::new();
    for (r, run) in findings.runs.iter().enumerate() {
        for g in &run.gains {
            let sim = g.in_simulation_frame().1;
            let case = gain_case(findings, r, g, 0.0);
            let worst_frame = g.worst_admissible_frame(run.h, ASSUMPTION1_SAFETY);
            rows.push(vec![
                run.label.clone(),
                g.reading.label().into(),
                sig(run.h, 4),
                sig(sim, 4),
                sig(g.in_own_frames().1, 4),
                sig(g.extreme_frame(true).2, 4),
                sig(g.extreme_frame(false).2, 4),
                sig(g.largest_h(sim), 4),
                sig(case.h_assumption1, 4),
                sig(case.ratio, 4),
                sig(worst_frame.2, 4),
                sig(g.pointwise_fraction(), 3),
            ]);
        }
    }
    Table {
        caption:
            "Gain claim of (20): L2 ratio max_i ‖ρ_i‖/‖ξ_i‖ at the formation's default H = Σ‖c_ji‖² (simulation \
             frame, agents' own frames, worst and best global frame), the largest H with ratio ≤ 1 (simulation frame), \
             Assumption 1's minimum along the run, the ratio at the admissible H (simulation frame, worst frame), and the \
             fraction of samples with |ρ_i(t)| > |ξ_i(t)|"
                .into(),
        header: [
            "run",
            "α of",
            "default H",
            "ratio",
            "own frames",
            "worst frame",
            "best frame",
            "largest H",
            "Assumption 1 min",
            "ratio at admissible H",
            "worst frame, admissible H",
            "pointwise",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

/// `|ρ_i(t)|` at the tested H and `|ξ_i(t)|` of the worst mid-delay case, at most 400 points.
fn case_figure(findings: &Lemma2Findings, case: &GainCase) -> Result<Figure> {
    let found = &findings.runs[case.run];
    let matrices = Matrices::printed(&found.run.system.formation, found.h)?;
    let s = signals(&found.run, &matrices, found.h, AlphaReading::MidDelay)?;
    let every = (s.steps.len() / 400).max(1);
    let i = case.agent;
    let (c, sn) = (case.phi.cos(), case.phi.sin());
    let rho =
        s.steps.iter().step_by(every).map(|x| (x.t, x.rho_bar.rows(2 * i, 2).norm() * case.h / found.h)).collect();
    let xi = s.steps.iter().step_by(every).map(|x| (x.t, (c * x.xi[i] + sn * x.xi_perp[i]).abs())).collect();
    Ok(Figure {
        file: "lemma2-rho-xi.svg".into(),
        title: format!("Lemma 2: |ρ_{}(t)| at H = {} and |ξ_{}(t)|, {}", i + 1, sig(case.h, 3), i + 1, found.label),
        x_label: "t [s]".into(),
        y_label: "magnitude [m²]".into(),
        log_y: false,
        kind: FigureKind::Lines,
        series: vec![("|ρ_i| [m²]".into(), rho), ("|ξ_i| [m²]".into(), xi)],
    })
}

/// The ODE comparison on a log–log plot against dt: one marker shape per reading of α (the
/// two readings' points nearly coincide, so both stay visible), the observed order of each
/// in the legend, and a line of slope 1 through the finest point (the order (25) predicts).
fn ode_figure(findings: &Lemma2Findings) -> Figure {
    use crate::style::{Look, Role, Styled};
    let mut series = Vec::new();
    let mut looks = Vec::new();
    for (k, r) in AlphaReading::BOTH.iter().enumerate() {
        let cmp = ode_of(findings, *r);
        let order = ode::observed_orders(&cmp).last().map_or("—".into(), |o| sig(*o, 3));
        series.push((
            format!("α of {} (observed order {order})", r.label()),
            cmp.iter().map(|c| (c.dt, c.deviation)).collect::<Vec<_>>(),
        ));
        looks.push(Look::markers(Role::Curve(k)).case(k));
    }
    let finest = series.iter().flat_map(|s| s.1.iter().copied()).min_by(|a, b| a.0.total_cmp(&b.0));
    let coarsest = series.iter().flat_map(|s| s.1.iter().map(|p| p.0)).fold(0.0, f64::max);
    if let Some((dt, e)) = finest {
        series.push(("slope 1 (first order in dt)".into(), vec![(dt, e), (coarsest, e * coarsest / dt)]));
        looks.push(Look::line(Role::Limit));
    }
    Figure {
        file: "lemma2-ode.svg".into(),
        title: "Lemma 2: delay-free model (25) vs delayed simulation, log–log against dt".into(),
        x_label: "dt [s]".into(),
        y_label: "relative deviation".into(),
        log_y: true,
        kind: FigureKind::Styled(Box::new(Styled { looks, log_x: true, ..Styled::default() })),
        series,
    }
}

fn fill(report: &mut ClaimReport, findings: &Lemma2Findings) {
    let worst_res = |pick: fn(&Residuals) -> f64| max_residual(findings, pick).0;
    report.findings = crate::Findings::Lemma2 { residual_25_model: worst_res(|r| r.model) };
    // (15), (16), (26): in the residuals' CSV; (25), the model the proof rests on, here
    report.show_real("largest relative residual of (25)", worst_res(|r| r.model), "");
    report.show_real("largest |α of (8) recomputed − recorded|", worst_res(|r| r.alpha_record), "rad");
    let mut cases = Vec::new();
    for reading in AlphaReading::BOTH {
        if let Some(o) = ode::observed_orders(&ode_of(findings, reading)).last() {
            report.show_real(format!("observed order of the ODE comparison, α of the {}", reading.label()), *o, "");
        }
        // the largest H is compared within the first run's formation (other N have other H scales)
        let first_n = findings.runs.first().map_or(0, |r| r.run.system.formation.n());
        let studies: Vec<(&RunFindings, &GainStudy)> = findings
            .runs
            .iter()
            .filter(|r| r.run.system.formation.n() == first_n)
            .filter_map(|r| r.gains.iter().find(|g| g.reading == reading).map(|g| (r, g)))
            .collect();
        let h_max = studies.iter().map(|(_, g)| g.largest_h(g.in_simulation_frame().1)).fold(f64::INFINITY, f64::min);
        let h_max_frames =
            studies.iter().map(|(_, g)| g.largest_h(g.extreme_frame(true).2)).fold(f64::INFINITY, f64::min);
        let of = reading.label();
        report.show_real(format!("largest H with ratio ≤ 1, simulation frame, α of the {of}"), h_max, "m²");
        report.show_real(format!("largest H with ratio ≤ 1 in every frame, α of the {of}"), h_max_frames, "m²");
        if let Some((_, g)) = studies.first() {
            report.show_real(
                format!("ratio ‖ρ_i‖/‖ξ_i‖ at the default H, α of the {of}"),
                g.in_simulation_frame().1,
                "",
            );
        }
        if let Some(case) = worst_gain(findings, reading) {
            report.show_real(format!("worst ratio at an admissible H, α of the {of}"), case.ratio, "");
            report.show_real(format!("H tested, α of the {of}"), case.h, "m²");
            cases.push((reading, case));
        }
    }
    if let Some(run) = findings.runs.first() {
        report.show_real("default H = Σ‖c_ji‖²", run.h, "m²");
        if let Some(g) = run.gains.first() {
            report.show_real("Assumption 1's minimum along the first run", g.assumption1_h(0.0), "m²");
        }
    }
    let ratio = |r: AlphaReading| cases.iter().find(|c| c.0 == r).map_or(f64::NAN, |c| c.1.ratio);
    report.key_number = format!(
        "L2 gain ‖ρ_i‖/‖ξ_i‖ up to {} (α of mid-delay positions), {} (current positions) at an H satisfying \
         Assumption 1; (25) residual {}",
        sig(ratio(AlphaReading::MidDelay), 3),
        sig(ratio(AlphaReading::Current), 3),
        sig(worst_res(|r| r.model), 2)
    );
    report.tables = vec![gain_table(findings), residual_table(findings), ode_table(findings)];
    report.shown_table = None;
    report.figures.push(ode_figure(findings));
    let mut figure_error = None;
    if let Some((_, case)) = cases.iter().find(|c| c.0 == AlphaReading::MidDelay) {
        let figure = case_figure(findings, case);
        match figure {
            Ok(f) => report.figures.insert(0, f),
            Err(e) => figure_error = Some(e),
        }
    }
    report.notes = notes();
    if let Some(e) = figure_error {
        report.notes.push(format!("The ρ/ξ figure of the worst mid-delay case could not be computed: {e}."));
    }
}

fn notes() -> Vec<String> {
    vec![
        "(15), (16) and (25) hold at rounding level for either reading of α: (25) only needs one α common to all agents. \
         With the mid-delay reading ē depends on delayed positions, so the 'delay-free' model still has delays (in α); \
         the model integration takes them from its own past."
            .into(),
        "Why the gain claim of (20) fails. With S = Σ_k Σ_j (q_ki - q_ji) conj(c_kj) (complex notation), α = arg S. \
         For the mid-delay reading the delayed sum of agent i is S + dS_i with dS_i = δ Σ_k ω_ki conj(S_k), \
         S_k = sum_j c_kj, exactly, and ξ_i = -Im dS_i. But ρ_i turns by arg(1 + dS_i/S), about Im(dS_i e^{-i α}) / |S|: \
         ξ_i sees the right component only in a global frame turned to α (mod π), and the bound |ρ_i| ≤ |ξ_i| needs \
         |1 + dS_i/S| cos(turn/2) ≥ H/|S|, which fails when the delayed sum shrinks. An adversary achieves both."
            .into(),
        "Assumption 1's sum Σ q_ji' c_ji = Re S depends on the global frame too (it vanishes where α = π/2), and for the \
         paper's random initial positions it is far below the default H = Σ‖c_ji‖² at t = 0: the gain claim is therefore \
         tested at the admissible H = min(default, 0.95 x its minimum along the run)."
            .into(),
        "The simulator's α of (8) (factored sums) and this checker's (double sum of (8) on own-frame measurements) agree to \
         rounding; both use the corrected c⊥ (the printed one turns (8) into -argmin J, see the conventions check)."
            .into(),
    ]
}
