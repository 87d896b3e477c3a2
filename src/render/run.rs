//! The files of one simulated run: its time series as CSV and its figures (the paper's
//! Figs 4–10 for one run).

use crate::render::figures::{line_chart, trajectories, Chart, Series};
use pfc_models::metrics::best_alpha;
use pfc_models::scenario::Scenario;
use pfc_models::summary::Samples;
use pfc_models::Trajectory;
use std::fmt::Write;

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

fn per_agent(s: &Samples, value: impl Fn(&pfc_models::summary::AgentSample) -> f64) -> Vec<Series> {
    let n = s.agents.first().map_or(0, Vec::len);
    (0..n)
        .map(|i| Series {
            label: format!("agent {}", i + 1),
            points: s.t.iter().zip(&s.agents).map(|(t, a)| (*t, value(&a[i]))).collect(),
        })
        .collect()
}

/// The four figures of one run: trajectories, J/J0 (log), ‖v_i‖, α_i. Errors: data no axis
/// can show ([`crate::render::figures::line_chart`]).
pub fn figures(sc: &Scenario, tr: &Trajectory, s: &Samples) -> Result<Vec<(String, String)>, String> {
    let title = |what: &str| format!("{what} — {}", sc.name);
    let paths: Vec<Vec<(f64, f64)>> =
        (0..tr.n()).map(|i| s.agents.iter().map(|a| (a[i].0[0], a[i].0[1])).collect()).collect();
    let f = &sc.system.formation;
    let q_end = tr.positions(tr.steps());
    let r = pfc_models::controller::rot(best_alpha(&q_end, f));
    let centre_q: pfc_models::Vec2 = q_end.iter().sum::<pfc_models::Vec2>() / tr.n() as f64;
    let centre_c: pfc_models::Vec2 = f.points().iter().sum::<pfc_models::Vec2>() / tr.n() as f64;
    let target: Vec<(f64, f64)> =
        f.points().iter().map(|c| r * (c - centre_c) + centre_q).map(|p| (p.x, p.y)).collect();
    let cost = Series { label: "J/J0".into(), points: s.t.iter().copied().zip(s.cost_ratio.iter().copied()).collect() };
    Ok(vec![
        (
            "trajectories.svg".into(),
            trajectories(
                &title("trajectories (o start, × end, grey: target)"),
                &paths,
                (!tr.diverged()).then_some(&target[..]),
            )?,
        ),
        (
            "cost.svg".into(),
            line_chart(
                &Chart { title: &title("normalised cost J(t)/J(0)"), x_label: "t [s]", y_label: "J/J0", log_y: true },
                &[cost],
            )?,
        ),
        (
            "speed.svg".into(),
            line_chart(
                &Chart {
                    title: &title("velocity norms ‖v_i‖"),
                    x_label: "t [s]",
                    y_label: "‖v_i‖ [m/s]",
                    log_y: false,
                },
                &per_agent(s, |a| (a.1[0] * a.1[0] + a.1[1] * a.1[1]).sqrt()),
            )?,
        ),
        (
            "alpha.svg".into(),
            line_chart(
                &Chart {
                    title: &title("rotation angles α_i (own frames)"),
                    x_label: "t [s]",
                    y_label: "α_i [rad]",
                    log_y: false,
                },
                &per_agent(s, |a| a.2),
            )?,
        ),
    ])
}
