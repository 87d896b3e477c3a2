//! Section 6 reproduced: the shipped Example 1 and 2 runs (Figs 4–10) against what the paper
//! says of each.

pub mod referee;

use crate::evidence::roots::Quasipolynomial;
use crate::evidence::scenarios;
use crate::paper;
use crate::verdict::{sig, ClaimReport, Figure, FigureKind, Profile, Table, Tally, Verdict};
use pfc_models::sim::Trajectory;
use pfc_models::summary::{run_scenario, RunSummary, Samples};
use pfc_models::{Formation, Vec2};

/// β of Section 6 (settling time ≈ 300 s).
const BETA: f64 = paper::EXAMPLE1_BETA;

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
pub struct Run {
    /// The shipped scenario's name.
    pub name: &'static str,
    /// The run, or why it failed.
    pub result: Result<(Trajectory, Samples, RunSummary), pfc_models::ModelError>,
}

impl Run {
    fn summary(&self) -> Option<&RunSummary> {
        self.result.as_ref().ok().map(|r| &r.2)
    }

    /// The fitted decay rate of ‖ē‖, −∞ for a diverged run.
    pub fn rate(&self) -> Option<f64> {
        self.summary().map(|s| if s.diverged { f64::NEG_INFINITY } else { s.error_decay_rate.unwrap_or(f64::NAN) })
    }
}

/// Whether `run` shows what the paper says (false when a run it depends on failed).
pub fn reproduced(says: PaperSays, run: &Run, runs: &[Run]) -> bool {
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
        .map(|(name, _)| Run { name, result: run_scenario(&scenarios::build(&scenarios::file(name))) })
        .collect();
    let (met, checked) = add_run_table(&mut r, &runs);
    add_run_figures(&mut r, &runs);
    // every run replays by `simulate --scenario scenarios/<name>.toml`; quoted: Example 1's N = 4
    // pair and the Example 2 runs the paper's statement is not reproduced on
    let quoted = ["example1-n4-gamma0", "example1-n4-gamma1", "example2-k0.4e-3-gamma1", "example2-k1.7e-3-gamma0"];
    r.commands.extend(runs.iter().filter(|run| quoted.contains(&run.name)).map(|run| scenarios::command(run.name)));
    r.notes.extend(gamma0_note(&runs));
    let failed: Vec<String> =
        runs.iter().filter_map(|run| run.result.as_ref().err().map(|e| format!("{}: {e}", run.name))).collect();
    let rates =
        runs.iter().map(|run| crate::findings::RunRate { scenario: run.name.to_string(), rate: run.rate() }).collect();
    r.findings = crate::Findings::Section6 { statements_checked: checked, statements_reproduced: met, runs: rates };
    r.verdict = examples_verdict(&failed, runs.len(), met, checked);
    add_referee_checks(&mut r, &runs);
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

/// The referee's checks: the verdicts over other delay seeds and under a moving past (a
/// table), and the simulator's order in dt (a figure; an order outside
/// [`referee::ORDER_RANGE`] or a failed run makes the claim inconclusive: its runs could not
/// be trusted to the digits shown).
fn add_referee_checks(r: &mut ClaimReport, runs: &[Run]) {
    use self::referee;
    let variants = referee::variants();
    for v in &variants {
        let (met, checked) = referee::tally(&v.runs);
        r.show_count(format!("statements reproduced, {} (of {checked})", v.label), met);
    }
    r.tables.push(referee::variants_table(runs, &variants));
    let study = referee::dt_study(referee::DT_SCENARIO, referee::DT_HORIZON, &referee::DT_STEPS, referee::DT_REFERENCE);
    let doubt = match &study {
        Ok(s) => {
            r.show_real("observed order of the simulator in dt (stated: 1)", s.slope, "");
            r.figures.push(referee::dt_figure(s));
            (!referee::order_holds(s.slope)).then(|| {
                format!(
                    "the simulator's observed order in dt is {} (stated 1, accepted {}–{}): its runs are not converged as stated",
                    sig(s.slope, 3),
                    referee::ORDER_RANGE.0,
                    referee::ORDER_RANGE.1
                )
            })
        }
        Err(e) => Some(format!("the dt study failed: {e}")),
    };
    if let Some(why) = doubt {
        r.verdict = match std::mem::replace(&mut r.verdict, Verdict::Verified) {
            Verdict::Inconclusive { why: earlier } => Verdict::Inconclusive { why: format!("{earlier}; {why}") },
            Verdict::Verified => Verdict::Inconclusive { why },
            refuted => refuted,
        };
    }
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
            format!("N = {}, K = {}, γ = {}", tr.n(), sig(sum.gain, 2), sum.gamma),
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
        let formation = scenarios::build(&scenarios::file(name)).system.formation;
        r.figures.push(Figure {
            file: format!("{name}-trajectories.svg"),
            title: format!("{name}: trajectories (o start, × end)"),
            x_label: "x [m]".into(),
            y_label: "y [m]".into(),
            log_y: false,
            kind: FigureKind::Paths { outline: outline(&formation) },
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
                title: format!("{name}: α_i in each agent's frame, unwrapped (Fig. 9)"),
                x_label: "t [s]".into(),
                y_label: "α_i [rad], unwrapped".into(),
                log_y: false,
                kind: FigureKind::Lines,
                series: per_agent(&|a| a.2).into_iter().map(|(l, p)| (l, unwrap_angles(&p))).collect(),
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

/// An angle series made continuous: each jump of more than π between samples is taken as a
/// wrap of ±2π and undone, so that α drifting across ±π reads as one curve, not a spike.
pub fn unwrap_angles(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let tau = std::f64::consts::TAU;
    let mut offset = 0.0;
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for (k, &(t, a)) in points.iter().enumerate() {
        if k > 0 {
            let step = a - points[k - 1].1;
            offset -= tau * (step / tau).round();
        }
        out.push((t, a + offset));
    }
    out
}

/// The target shape's own edges: its points grouped into concentric rings about the centroid
/// (equal distance to 1e-9), each ring joined in the order of its points' angles and listed
/// from its lowest agent. A circle is
/// one ring; the 12-agent shape is two hexagons.
pub fn outline(f: &Formation) -> Vec<Vec<usize>> {
    let points = f.points();
    let centre: Vec2 = points.iter().sum::<Vec2>() / points.len() as f64;
    let mut rings: Vec<(f64, Vec<usize>)> = Vec::new();
    for (i, p) in points.iter().enumerate() {
        let r = (p - centre).norm();
        match rings.iter_mut().find(|(ring, _)| (ring - r).abs() <= 1e-9 * r.max(1.0)) {
            Some((_, members)) => members.push(i),
            None => rings.push((r, vec![i])),
        }
    }
    let angle = |i: usize| (points[i].y - centre.y).atan2(points[i].x - centre.x);
    rings
        .into_iter()
        .map(|(_, mut members)| {
            members.sort_by(|&a, &b| angle(a).total_cmp(&angle(b)));
            let first = (0..members.len()).min_by_key(|&k| members[k]).unwrap_or(0);
            members.rotate_left(first);
            members
        })
        .collect()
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
            Quasipolynomial::uncompensated(12.0 * k, mean).decay_rate().map_or_else(|e| e.to_string(), |r| sig(r, 3))
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_twelve_agent_shape_is_drawn_as_two_hexagons_and_a_circle_as_one_ring() {
        let rings = outline(&Formation::twelve());
        assert_eq!(rings.len(), 2, "{rings:?}");
        assert!(rings.iter().all(|r| r.len() == 6), "{rings:?}");
        let mut inner = rings[0].clone();
        inner.sort_unstable();
        assert_eq!(inner, (0..6).collect::<Vec<_>>(), "agents 1–6 form the inner hexagon");
        assert_eq!(outline(&Formation::circle(8, 6.0).unwrap()), vec![(0..8).collect::<Vec<_>>()]);
    }
}
