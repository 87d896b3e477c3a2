//! The delay-free model (25), `q̄̇ = −N K ē + (δK/2) B1 ω̄ + K B2 ρ̄`, integrated with
//! Dopri5 and driven by the recorded `η = (ω̄, ρ̄)`, held on every `[t_k, t_{k+1})` as the
//! simulation holds its inputs. `ē = q̄ − R(α) c̄` takes α from the model's own state: the
//! current `q̄` (current reading) or `½(q̄(t − τ_lo) + q̄(t − τ_hi))` of its own past (mid-delay
//! reading; then (25) still has delays, in α). The simulation is the explicit Euler scheme of
//! the same equation, so the two differ by O(dt).

use super::signals::{no_delay_alpha_stacked, Signals};
use super::{AlphaReading, Lemma2Error, Matrices, Result};
use crate::evidence::replay::DelayedRun;
use nalgebra::DVector;
use ode_solvers::{Dopri5, System};
use pfc_models::controller::rot;
use pfc_models::{Formation, Vec2};

/// Dopri5 tolerances: far below the O(dt) difference being measured.
const RTOL: f64 = 1e-10;
const ATOL: f64 = 1e-12;

/// `(δK/2) B1 ω̄_k + K B2 ρ̄_k` at every grid time.
fn forcing(run: &DelayedRun, signals: &Signals, matrices: &Matrices) -> Vec<DVector<f64>> {
    let ctrl = &run.system.controller;
    let (delta, gain) = (ctrl.bounds().delta(), ctrl.gain());
    signals
        .steps
        .iter()
        .map(|s| (delta * gain / 2.0) * (&matrices.b1 * &s.omega_bar) + gain * (&matrices.b2 * &s.rho_bar))
        .collect()
}

/// `R(α) c̄`: the target relative positions turned by α, pairs in the order of (9).
fn turned_targets(formation: &Formation, alpha: f64) -> DVector<f64> {
    let r = rot(alpha);
    DVector::from_vec(
        formation
            .pairs()
            .iter()
            .flat_map(|(j, i)| {
                let v: Vec2 = r * formation.c(j, i);
                [v.x, v.y]
            })
            .collect(),
    )
}

/// The model's own `q̄` at time s from its grid samples (linear in between; `q̄(0)` before 0,
/// the latest sample beyond it).
fn past_value(history: &[DVector<f64>], dt: f64, s: f64) -> DVector<f64> {
    let last = history.len() - 1;
    if s <= 0.0 {
        return history[0].clone();
    }
    let x = s / dt;
    let k = (x.floor() as usize).min(last);
    if k == last {
        return history[last].clone();
    }
    let f = x - k as f64;
    &history[k] * (1.0 - f) + &history[k + 1] * f
}

/// (25) on one hold interval.
struct HoldInterval<'a> {
    formation: &'a Formation,
    reading: AlphaReading,
    n_gain: f64,
    forcing: &'a DVector<f64>,
    history: &'a [DVector<f64>],
    dt: f64,
    bounds: (f64, f64),
}

impl HoldInterval<'_> {
    fn alpha(&self, t: f64, q_bar: &DVector<f64>) -> f64 {
        match self.reading {
            AlphaReading::Current => no_delay_alpha_stacked(q_bar, self.formation),
            AlphaReading::MidDelay => {
                let mid = 0.5
                    * (past_value(self.history, self.dt, t - self.bounds.0)
                        + past_value(self.history, self.dt, t - self.bounds.1));
                no_delay_alpha_stacked(&mid, self.formation)
            }
        }
    }
}

impl System<f64, DVector<f64>> for HoldInterval<'_> {
    /// (25): `q̄̇ = −N K (q̄ − R(α) c̄) + (δK/2) B1 ω̄ + K B2 ρ̄`.
    fn system(&self, t: f64, q_bar: &DVector<f64>, dq: &mut DVector<f64>) {
        let e_bar = q_bar - turned_targets(self.formation, self.alpha(t, q_bar));
        *dq = -self.n_gain * e_bar + self.forcing;
    }
}

/// `q̄` of the delay-free model at every grid time, from the run's `q̄(0)`.
pub fn integrate(run: &DelayedRun, signals: &Signals, matrices: &Matrices) -> Result<Vec<DVector<f64>>> {
    let Some(first) = signals.steps.first() else { return Ok(Vec::new()) };
    let ctrl = &run.system.controller;
    let dt = run.trajectory.dt();
    let drive = forcing(run, signals, matrices);
    let mut history = vec![first.q_bar.clone()];
    for (k, f) in drive.iter().enumerate() {
        let interval = HoldInterval {
            formation: &run.system.formation,
            reading: signals.reading,
            n_gain: run.system.formation.n() as f64 * ctrl.gain(),
            forcing: f,
            history: &history,
            dt,
            bounds: (ctrl.bounds().lo(), ctrl.bounds().hi()),
        };
        let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
        let mut solver = Dopri5::new(interval, t0, t1, dt, history[k].clone(), RTOL, ATOL);
        solver.integrate().map_err(|e| Lemma2Error::Ode(format!("{e:?}")))?;
        let end = solver.results().get().1.last().cloned().ok_or_else(|| Lemma2Error::Ode("no output".into()))?;
        history.push(end);
    }
    Ok(history)
}

/// `max_k ‖q̄_model(t_k) − q̄_sim(t_k)‖_∞ / max_k ‖q̄_sim(t_k)‖_∞` over the grid times of the
/// signals.
pub fn deviation(model: &[DVector<f64>], signals: &Signals) -> f64 {
    let scale = signals.steps.iter().map(|s| s.q_bar.amax()).fold(0.0, f64::max);
    let worst = signals.steps.iter().zip(model).map(|(s, m)| (&s.q_bar - m).amax()).fold(0.0, f64::max);
    if scale > 0.0 {
        worst / scale
    } else {
        worst
    }
}

/// The deviation of (25) integrated from the run, for one reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdeComparison {
    /// The α reading the model was driven under.
    pub reading: AlphaReading,
    /// The run's time step (s).
    pub dt: f64,
    /// The relative deviation of the model from the run ([`deviation`]).
    pub deviation: f64,
}

/// Observed orders `log2(e(dt) / e(dt/2))` between successive comparisons of one reading
/// (sorted by decreasing dt).
pub fn observed_orders(comparisons: &[OdeComparison]) -> Vec<f64> {
    comparisons.windows(2).map(|w| (w[0].deviation / w[1].deviation).log2() / (w[0].dt / w[1].dt).log2()).collect()
}
