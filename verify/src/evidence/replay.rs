//! Runs of a scenario file with recorded delays, and their replays: a scenario's own delay
//! pattern, another schedule (an adversary) recorded into a replay CSV, a replay again, and
//! the same run seen from a turned global frame. Every run a checker reports is replayable by
//! `pfc simulate --scenario`.

use pfc_models::scenario::{DelaySpec, FramesSpec, InitialSpec, ScenarioFile};
use pfc_models::sim::{simulate, DelaySchedule, PatternSchedule};
use pfc_models::{DelayBounds, DelayPattern, ReplayTable, Result, SimOptions, System, Trajectory, Vec2};
use std::path::Path;

/// A simulated run with the scenario that reproduces it.
#[derive(Debug, Clone)]
pub struct DelayedRun {
    /// The scenario file that reproduces the run.
    pub scenario: ScenarioFile,
    /// The replay CSV the scenario refers to, when the delays came from a schedule.
    pub replay: Option<String>,
    /// The simulated system.
    pub system: System,
    /// The delay interval [τ_lo, τ_hi] of the run.
    pub bounds: DelayBounds,
    /// The simulated trajectory, with its recorded delays.
    pub trajectory: Trajectory,
}

/// The system and delay bounds a scenario describes (a replay scenario's delays are not read).
fn system_of(scenario: &ScenarioFile) -> Result<(System, DelayBounds)> {
    let mut plain = scenario.clone();
    if matches!(plain.delay.pattern, DelayPattern::Replay(_)) {
        plain.delay.pattern = DelayPattern::Constant { tau: plain.delay.lo };
    }
    let built = plain.build(Path::new("."))?;
    Ok((built.system, built.bounds))
}

/// Simulates a scenario's own delay pattern, recording the delays.
pub fn run_scenario(scenario: &ScenarioFile) -> Result<DelayedRun> {
    let built = scenario.build(Path::new("."))?;
    let pairs = built.system.formation.pairs().len();
    let mut schedule = PatternSchedule::new(built.pattern, built.bounds, pairs)?;
    let trajectory = simulate(&built.system, &mut schedule, SimOptions { record_delays: true })?;
    Ok(DelayedRun { scenario: scenario.clone(), replay: None, system: built.system, bounds: built.bounds, trajectory })
}

/// Simulates a scenario's system under another delay schedule (an adversary); the returned
/// scenario, named `<name>-adversary`, replays the recorded delays from `replay_file`.
pub fn run_with_schedule(
    scenario: &ScenarioFile,
    schedule: &mut dyn DelaySchedule,
    replay_file: &str,
) -> Result<DelayedRun> {
    let (system, bounds) = system_of(scenario)?;
    let trajectory = simulate(&system, schedule, SimOptions { record_delays: true })?;
    let table = trajectory.replay_table().expect("the run recorded its delays");
    let labels = system.formation.pairs().delay_labels();
    let mut replayed = scenario.clone();
    replayed.name = Some(format!("{}-adversary", scenario.name.clone().unwrap_or_default()));
    replayed.delay = DelaySpec::replay(bounds, replay_file);
    Ok(DelayedRun { scenario: replayed, replay: Some(table.to_csv(&labels)), system, bounds, trajectory })
}

/// Runs a scenario again: its own pattern, or the replay CSV for a replay scenario.
pub fn rerun(scenario: &ScenarioFile, replay: Option<&str>) -> Result<DelayedRun> {
    let Some(csv) = replay else { return run_scenario(scenario) };
    let (system, bounds) = system_of(scenario)?;
    let pattern = DelayPattern::Replay(ReplayTable::from_csv(csv, system.formation.pairs().len())?);
    let trajectory = pfc_models::simulate_pattern(&system, &pattern, bounds, SimOptions { record_delays: true })?;
    Ok(DelayedRun { scenario: scenario.clone(), replay: Some(csv.to_string()), system, bounds, trajectory })
}

/// Whether a run's scenario (and replay CSV) reproduces its positions bit for bit.
pub fn replays_exactly(run: &DelayedRun) -> Result<bool> {
    let again = rerun(&run.scenario, run.replay.as_deref())?.trajectory;
    let (a, b) = (&again, &run.trajectory);
    Ok(a.steps() == b.steps()
        && (0..=a.steps()).all(|k| {
            (0..a.n()).all(|i| a.q(k, i).iter().zip(b.q(k, i).iter()).all(|(x, y)| x.to_bits() == y.to_bits()))
        }))
}

/// The same run seen from a global frame turned by `φ`: every vector `v` becomes `R(−φ) v`,
/// so the initial positions turn by `−φ` and every agent's frame angle by `−φ`; the agents
/// measure and do exactly the same.
pub fn turned_scenario(run: &DelayedRun, phi: f64) -> ScenarioFile {
    let back = pfc_models::controller::rot(-phi);
    let points: Vec<[f64; 2]> = run
        .system
        .initial
        .iter()
        .map(|q| {
            let v: Vec2 = back * q;
            [v.x, v.y]
        })
        .collect();
    let angles: Vec<f64> = run.system.frames.angles().iter().map(|t| t - phi).collect();
    let mut turned = run.scenario.clone();
    turned.name = Some(format!("{}-frame-turned", run.scenario.name.clone().unwrap_or_default()));
    turned.initial = InitialSpec::Points { points };
    turned.frames = FramesSpec::Given { angles };
    turned
}
