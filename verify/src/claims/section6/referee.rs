//! What a referee asks of Section 6's runs beyond the shipped ones: do the verdicts survive
//! other delay seeds and a moving initial history (the paper leaves the past s < 0 open; the
//! runs take q(s) = q(0), u(s) = 0), and does the simulator converge as dt → 0 at the order
//! it states (O(dt), the zero-order hold of `pfc_models::sim`)?

use super::{reproduced, PaperSays, Run};
use crate::evidence::scenarios;
use crate::style::{Look, Role, Styled};
use crate::verdict::{sig, Figure, FigureKind, Table};
use pfc_models::scenario::{HistoryKind, ScenarioFile};
use pfc_models::summary::run_scenario;
use pfc_models::{DelayPattern, Vec2};

/// The delay seeds beside each run's own: `seed + 1000·k` for these k.
pub const SEED_OFFSETS: [u64; 4] = [1, 2, 3, 4];

/// The speed (m/s) of every agent in the moving history.
pub const HISTORY_SPEED: f64 = 0.01;

/// The scenario and horizon of the dt study, and its steps (s): each divides the 1 s dwell.
pub const DT_SCENARIO: &str = "example1-n4-gamma1";
/// The dt study's horizon (s).
pub const DT_HORIZON: f64 = 300.0;
/// The steps compared with the finest, [`DT_REFERENCE`].
pub const DT_STEPS: [f64; 4] = [0.1, 0.05, 0.025, 0.0125];
/// The reference step (s).
pub const DT_REFERENCE: f64 = 0.00625;
/// The simulator's stated order is 1; a fitted slope outside this range fails the check.
pub const ORDER_RANGE: (f64, f64) = (0.8, 1.3);

/// One variant of the shipped runs: its name and every run.
pub struct Variant {
    /// E.g. "seed + 1000", "moving history".
    pub label: String,
    /// The runs, in the shipped order.
    pub runs: Vec<Run>,
}

/// Every shipped scenario with `edit` applied, simulated.
fn runs_with(edit: &dyn Fn(&mut ScenarioFile)) -> Vec<Run> {
    scenarios::SECTION6
        .iter()
        .map(|(name, _)| {
            let mut file = scenarios::file(name);
            edit(&mut file);
            let result = file.build(std::path::Path::new(".")).and_then(|sc| run_scenario(&sc));
            Run { name, result }
        })
        .collect()
}

/// The delay pattern's seed moved by `1000·k` (patterns without a seed are left as they are).
fn reseed(file: &mut ScenarioFile, k: u64) {
    if let DelayPattern::Random { seed, .. } = &mut file.delay.pattern {
        *seed += 1000 * k;
    }
}

/// A moving past: every agent at [`HISTORY_SPEED`] in its own direction (golden-angle
/// spaced) for s < 0, q(s) = q(0) + s v_i, u(s) = v_i.
fn moving_history(file: &mut ScenarioFile) {
    let n = scenarios::build(file).system.formation.n();
    let v = (0..n).map(|i| {
        let a = 2.399_963_229_728_653 * i as f64;
        [HISTORY_SPEED * a.cos(), HISTORY_SPEED * a.sin()]
    });
    file.simulation.history = HistoryKind::ConstantVelocity;
    file.simulation.velocities = Some(v.collect());
}

/// The shipped runs' variants: the other delay seeds, then the moving history.
pub fn variants() -> Vec<Variant> {
    let mut out: Vec<Variant> = SEED_OFFSETS
        .iter()
        .map(|&k| Variant { label: format!("seed + {}", 1000 * k), runs: runs_with(&|f| reseed(f, k)) })
        .collect();
    out.push(Variant { label: "moving history".into(), runs: runs_with(&moving_history) });
    out
}

/// A run's statements as one cell: each "yes" or "NO", and the fitted rate.
fn cell(run: &Run, runs: &[Run]) -> String {
    let verdicts: Vec<&str> =
        PaperSays::of(run.name).iter().map(|&s| if reproduced(s, run, runs) { "yes" } else { "NO" }).collect();
    let rate = match run.rate() {
        Some(r) if r == f64::NEG_INFINITY => "diverged".to_string(),
        Some(r) => format!("r = {}", sig(r, 2)),
        None => "run failed".into(),
    };
    format!("{} ({rate})", verdicts.join(", "))
}

/// Statements reproduced and checked in one variant.
pub fn tally(runs: &[Run]) -> (usize, usize) {
    let mut t = (0, 0);
    for run in runs {
        for &s in PaperSays::of(run.name) {
            t.0 += reproduced(s, run, runs) as usize;
            t.1 += 1;
        }
    }
    t
}

/// One row per shipped run: what the paper says, then each statement's verdict with the
/// fitted decay rate r of ‖ē‖ (1/s) for the shipped run and every variant.
pub fn variants_table(shipped: &[Run], variants: &[Variant]) -> Table {
    let mut header = vec!["scenario".to_string(), "paper says".into(), "shipped".into()];
    header.extend(variants.iter().map(|v| v.label.clone()));
    let rows = shipped
        .iter()
        .enumerate()
        .map(|(i, run)| {
            let says: Vec<&str> = PaperSays::of(run.name).iter().map(|s| s.text()).collect();
            let mut row = vec![run.name.to_string(), says.join(", "), cell(run, shipped)];
            row.extend(variants.iter().map(|v| v.runs.get(i).map_or("—".into(), |r| cell(r, &v.runs))));
            row
        })
        .collect();
    Table {
        caption: format!(
            "Section 6's verdicts over delay seeds and under a moving past (every agent at {HISTORY_SPEED} m/s for s < 0 \
             instead of q(s) = q(0), u(s) = 0): reproduced yes/NO, and the fitted rate r [1/s] against β = 0.01"
        ),
        header,
        rows,
    }
}

/// The dt study: the largest position difference from the finest step, at each step.
#[derive(Debug, Clone, PartialEq)]
pub struct DtStudy {
    /// `(dt, max_{t, i} ‖q_i(t; dt) − q_i(t; reference)‖)` (s, m).
    pub errors: Vec<(f64, f64)>,
    /// The least-squares slope of log error against log dt: the observed order.
    pub slope: f64,
}

/// The least-squares slope of `log y` against `log x` (NaN for fewer than two positive points).
pub fn log_log_slope(points: &[(f64, f64)]) -> f64 {
    let logs: Vec<(f64, f64)> =
        points.iter().filter(|p| p.0 > 0.0 && p.1 > 0.0).map(|p| (p.0.ln(), p.1.ln())).collect();
    let n = logs.len() as f64;
    if logs.len() < 2 {
        return f64::NAN;
    }
    let (mx, my) = (logs.iter().map(|p| p.0).sum::<f64>() / n, logs.iter().map(|p| p.1).sum::<f64>() / n);
    let sxy: f64 = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

/// Whether an observed order lies in [`ORDER_RANGE`].
pub fn order_holds(slope: f64) -> bool {
    (ORDER_RANGE.0..=ORDER_RANGE.1).contains(&slope)
}

/// Runs `scenario` over `horizon` s at each of `steps` and at `reference`, and compares the
/// positions every second. Errors: a run that fails.
pub fn dt_study(scenario: &str, horizon: f64, steps: &[f64], reference: f64) -> Result<DtStudy, String> {
    let run = |dt: f64| {
        let mut file = scenarios::file(scenario);
        file.simulation.duration = horizon;
        file.simulation.dt = dt;
        file.simulation.output_every = 1;
        let sc = file.build(std::path::Path::new(".")).map_err(|e| e.to_string())?;
        pfc_models::simulate_pattern(&sc.system, &sc.pattern, sc.bounds, pfc_models::SimOptions::default())
            .map_err(|e| e.to_string())
    };
    let fine = run(reference)?;
    let mut errors = Vec::new();
    for &dt in steps {
        let tr = run(dt)?;
        let mut worst = 0.0_f64;
        for s in 0..=horizon as usize {
            for i in 0..tr.n() {
                let d: Vec2 = tr.position_at(i, s as f64) - fine.position_at(i, s as f64);
                worst = worst.max(d.norm());
            }
        }
        errors.push((dt, worst));
    }
    let slope = log_log_slope(&errors);
    Ok(DtStudy { errors, slope })
}

/// The dt study on a log–log plot: the differences as markers, and a line of slope 1 through
/// the finest one (the stated order).
pub fn dt_figure(study: &DtStudy) -> Figure {
    let reference = study.errors.last().map(|&(dt, e)| {
        let through = |x: f64| (x, e * x / dt);
        vec![through(DT_STEPS[DT_STEPS.len() - 1]), through(DT_STEPS[0])]
    });
    let mut series = vec![("max_t,i ‖q_i(t; dt) − q_i(t; dt_ref)‖".to_string(), study.errors.clone())];
    let mut looks = vec![Look::markers(Role::Curve(0))];
    if let Some(r) = reference {
        series.push(("slope 1 (the stated order, O(dt))".into(), r));
        looks.push(Look::line(Role::Limit));
    }
    Figure {
        file: "section6-dt-convergence.svg".into(),
        title: format!(
            "Simulator convergence: {DT_SCENARIO} over {DT_HORIZON} s against dt_ref = {DT_REFERENCE} s (fitted order {})",
            crate::brackets::plain(study.slope, 3)
        ),
        x_label: "dt [s]".into(),
        y_label: "largest position difference [m]".into(),
        log_y: true,
        kind: FigureKind::Styled(Box::new(Styled { looks, log_x: true, ..Styled::default() })),
        series,
    }
}
