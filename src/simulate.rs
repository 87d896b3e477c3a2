//! `simulate`: one closed-loop run from a scenario file, with its time series, summary and
//! figures (the paper's Figs 4–10 for one run).

use crate::figures::{line_chart, trajectories, Chart, Series};
use crate::output::FileSet;
use pfc_models::metrics::{assumption1_sum, best_alpha, cost, error_norm_sq, fitted_decay_rate};
use pfc_models::scenario::Scenario;
use pfc_models::{simulate_pattern, SimOptions, Trajectory};
use serde::Serialize;
use std::fmt::Write;

/// What a run amounts to; `--json` prints this.
#[derive(Debug, Clone, Serialize)]
pub struct RunSummary {
    pub name: String,
    pub n: usize,
    pub gain: f64,
    pub gamma: f64,
    pub convention: String,
    pub tau_lo: f64,
    pub tau_hi: f64,
    pub duration: f64,
    pub dt: f64,
    pub steps: usize,
    /// `J(T)/J(0)` with each agent's own α (the cost of the paper's Figs 5 and 10).
    pub final_cost_ratio: f64,
    /// `‖ē(T)‖ / ‖ē(0)‖`, ē with the current best α.
    pub final_error_ratio: f64,
    /// Least-squares rate r of `‖ē(t)‖ ≈ ‖ē(0)‖ e^{−r t}` over `t ≥ τ_hi` (J and V decay at 2r).
    pub error_decay_rate: Option<f64>,
    /// Smallest `|Σ_j Σ_i q_ji' c_ji|` along the run (Assumption 1 needs it ≥ H).
    pub min_assumption1_sum: f64,
    pub max_input_norm: f64,
    pub diverged: bool,
}

/// Time series sampled from a trajectory, shared by the CSV, the figures and the summary.
pub struct Samples {
    pub t: Vec<f64>,
    pub cost_ratio: Vec<f64>,
    pub error_ratio: Vec<f64>,
    pub assumption1: Vec<f64>,
    /// per sample, per agent: (q, u, α in own frame)
    pub agents: Vec<Vec<([f64; 2], [f64; 2], f64)>>,
}

/// Samples every `every` steps and the last one.
pub fn sample(sc: &Scenario, tr: &Trajectory, every: usize) -> Samples {
    let f = &sc.system.formation;
    let theta = sc.system.frames.angles();
    let mut ks: Vec<usize> = (0..=tr.steps()).step_by(every.max(1)).collect();
    if ks.last() != Some(&tr.steps()) {
        ks.push(tr.steps());
    }
    let last_input = tr.steps().saturating_sub(1);
    let paper_cost = |k: usize| {
        let q = tr.positions(k);
        (0..tr.n()).map(|i| cost(&q, f, tr.alpha(k.min(last_input), i) + theta[i])).sum::<f64>()
    };
    let (j0, e0) = (paper_cost(0), error_norm_sq(&tr.positions(0), f).sqrt());
    let mut s = Samples { t: vec![], cost_ratio: vec![], error_ratio: vec![], assumption1: vec![], agents: vec![] };
    for &k in &ks {
        let q = tr.positions(k);
        s.t.push(tr.time(k));
        s.cost_ratio.push(paper_cost(k) / j0);
        s.error_ratio.push(error_norm_sq(&q, f).sqrt() / e0);
        s.assumption1.push(assumption1_sum(&q, f));
        let kk = k.min(last_input);
        s.agents.push(
            (0..tr.n())
                .map(|i| {
                    let u = tr.u(kk, i);
                    ([q[i].x, q[i].y], [u.x, u.y], tr.alpha(kk, i))
                })
                .collect(),
        );
    }
    s
}

pub fn summarise(sc: &Scenario, tr: &Trajectory, s: &Samples) -> RunSummary {
    let ctrl = &sc.system.controller;
    let every_step: Vec<(f64, f64)> = (0..=tr.steps())
        .step_by((tr.steps() / 4000).max(1))
        .map(|k| (tr.time(k), error_norm_sq(&tr.positions(k), &sc.system.formation).sqrt()))
        .collect();
    let e0 = every_step[0].1;
    let t_start = if ctrl.bounds().hi() < 0.5 * sc.system.duration { ctrl.bounds().hi() } else { 0.0 };
    let max_u = (0..tr.steps()).flat_map(|k| (0..tr.n()).map(move |i| (k, i))).map(|(k, i)| tr.u(k, i).norm()).fold(0.0, f64::max);
    RunSummary {
        name: sc.name.clone(),
        n: tr.n(),
        gain: ctrl.gain(),
        gamma: ctrl.gamma(),
        convention: format!("{:?}", ctrl.convention()).to_lowercase(),
        tau_lo: sc.bounds.lo(),
        tau_hi: sc.bounds.hi(),
        duration: sc.system.duration,
        dt: sc.system.dt,
        steps: tr.steps(),
        final_cost_ratio: *s.cost_ratio.last().unwrap_or(&f64::NAN),
        final_error_ratio: *s.error_ratio.last().unwrap_or(&f64::NAN),
        error_decay_rate: fitted_decay_rate(&every_step, t_start, 1e-10 * e0),
        min_assumption1_sum: s.assumption1.iter().map(|v| v.abs()).fold(f64::INFINITY, f64::min),
        max_input_norm: max_u,
        diverged: tr.diverged(),
    }
}

/// The CSV time series: t, J/J0, ‖ē‖/‖ē0‖, Assumption-1 sum, then per agent q, u, α, ‖v‖.
pub fn csv(s: &Samples) -> String {
    let n = s.agents.first().map_or(0, Vec::len);
    let mut out = String::from("t,J_over_J0,error_over_error0,assumption1_sum");
    for i in 1..=n {
        write!(out, ",q{i}_x,q{i}_y,u{i}_x,u{i}_y,alpha{i},speed{i}").ok();
    }
    out.push('\n');
    for (k, t) in s.t.iter().enumerate() {
        write!(out, "{t},{:e},{:e},{:e}", s.cost_ratio[k], s.error_ratio[k], s.assumption1[k]).ok();
        for (q, u, a) in &s.agents[k] {
            let speed = (u[0] * u[0] + u[1] * u[1]).sqrt();
            write!(out, ",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}", q[0], q[1], u[0], u[1], a, speed).ok();
        }
        out.push('\n');
    }
    out
}

fn per_agent(s: &Samples, value: impl Fn(&([f64; 2], [f64; 2], f64)) -> f64) -> Vec<Series> {
    let n = s.agents.first().map_or(0, Vec::len);
    (0..n)
        .map(|i| Series {
            label: format!("agent {}", i + 1),
            points: s.t.iter().zip(&s.agents).map(|(t, a)| (*t, value(&a[i]))).collect(),
        })
        .collect()
}

/// The four figures of one run: trajectories, J/J0 (log), ‖v_i‖, α_i.
pub fn figures(sc: &Scenario, tr: &Trajectory, s: &Samples) -> Vec<(String, String)> {
    let title = |what: &str| format!("{what} — {}", sc.name);
    let paths: Vec<Vec<(f64, f64)>> =
        (0..tr.n()).map(|i| s.agents.iter().map(|a| (a[i].0[0], a[i].0[1])).collect()).collect();
    let f = &sc.system.formation;
    let q_end = tr.positions(tr.steps());
    let r = pfc_models::controller::rot(best_alpha(&q_end, f));
    let centre_q: pfc_models::Vec2 = q_end.iter().sum::<pfc_models::Vec2>() / tr.n() as f64;
    let centre_c: pfc_models::Vec2 = f.points().iter().sum::<pfc_models::Vec2>() / tr.n() as f64;
    let target: Vec<(f64, f64)> = f.points().iter().map(|c| r * (c - centre_c) + centre_q).map(|p| (p.x, p.y)).collect();
    let cost = Series { label: "J/J0".into(), points: s.t.iter().copied().zip(s.cost_ratio.iter().copied()).collect() };
    vec![
        ("trajectories.svg".into(), trajectories(&title("trajectories (o start, × end, grey: target)"), &paths, (!tr.diverged()).then_some(&target[..]))),
        (
            "cost.svg".into(),
            line_chart(&Chart { title: &title("normalised cost J(t)/J(0)"), x_label: "t [s]", y_label: "J/J0", log_y: true }, &[cost]),
        ),
        (
            "speed.svg".into(),
            line_chart(
                &Chart { title: &title("velocity norms ‖v_i‖"), x_label: "t [s]", y_label: "‖v_i‖ [m/s]", log_y: false },
                &per_agent(s, |a| (a.1[0] * a.1[0] + a.1[1] * a.1[1]).sqrt()),
            ),
        ),
        (
            "alpha.svg".into(),
            line_chart(
                &Chart { title: &title("rotation angles α_i (own frames)"), x_label: "t [s]", y_label: "α_i [rad]", log_y: false },
                &per_agent(s, |a| a.2),
            ),
        ),
    ]
}

/// Runs a scenario; returns its summary and the files it produces.
pub fn run(sc: &Scenario) -> Result<(RunSummary, FileSet), pfc_models::ModelError> {
    let tr = simulate_pattern(&sc.system, &sc.pattern, sc.bounds, SimOptions::default())?;
    let s = sample(sc, &tr, sc.output_every);
    let summary = summarise(sc, &tr, &s);
    let mut files = FileSet::new();
    files.add("timeseries.csv", csv(&s));
    files.add("summary.json", serde_json::to_string_pretty(&summary).expect("summary serialises") + "\n");
    for (name, svg) in figures(sc, &tr, &s) {
        files.add(name, svg);
    }
    Ok((summary, files))
}
