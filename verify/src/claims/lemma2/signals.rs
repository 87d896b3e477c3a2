//! The proof's signals recomputed from a delayed run, global frame, at the grid times `t_k`:
//! `ē` (10), `ω̄` (17), `ρ̄` (18), `ξ̄` (20)/(26), `z` (15), `α^τ` (8), and the residuals of
//! (15), (16), (25) and (26).
//!
//! Nothing here is taken from the controller's code: delayed positions come from
//! `position_at` (exact for the zero-order hold), integrals of (6) from `input_integral_to`,
//! `α^τ_i` from (8)'s double sum over agent i's own-frame measurements. The simulator's `u`
//! (held on `[t_k, t_{k+1})`, so `q̄̇ = u_j − u_i` exactly) is the left-hand side.

use super::{AlphaReading, Lemma2Error, Matrices, Result};
use crate::evidence::replay::DelayedRun;
use nalgebra::{DVector, Rotation2};
use pfc_models::controller::{atan2_paper, rot};
use pfc_models::{Formation, Vec2};

/// The proof's signals at one grid time.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSignals {
    /// The grid time t (s).
    pub t: f64,
    /// (9): `q̄`, current relative positions.
    pub q_bar: DVector<f64>,
    /// `q̄̇ = (u_j − u_i)` over the pairs of (9).
    pub q_bar_dot: DVector<f64>,
    /// (10): `ē`, `e_ji = q_ji − R(α) c_ji` with the common no-delay α.
    pub e_bar: DVector<f64>,
    /// (17): `ω̄`, pairs in the order of (9).
    pub omega_bar: DVector<f64>,
    /// (18): `ρ̄ = [ρ_1; …; ρ_N]`.
    pub rho_bar: DVector<f64>,
    /// (20) written out: `ξ_i = δ Σ_k Σ_j c⊥_kj' ω_ki` (equal to (26)'s `δ D ω̄`, a residual).
    pub xi: DVector<f64>,
    /// `ξ_i` of a global frame turned by π/2: `−δ Σ_k c̄_k' R(π/2) ω_ki`; in a frame turned by
    /// φ, `ξ_i(φ) = cos φ ξ_i + sin φ ξ⊥_i`.
    pub xi_perp: DVector<f64>,
    /// The common no-delay α of the chosen reading, global frame.
    pub alpha: f64,
    /// (8): `α^τ_i`, global frame (`θ_i` + agent i's own-frame value).
    pub alpha_tau: Vec<f64>,
}

/// Largest relative residuals over all grid times: `‖lhs − rhs‖_∞ / (largest term)_∞`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Residuals {
    /// (15): `z_j − z_i + N q_ji`.
    pub artstein: f64,
    /// (16): `u_i − (K z_i + (δK/2) Σ_k ω_ki − K R(α) Σ_k c_ki − K h_i ρ_i)`.
    pub control: f64,
    /// (25): `q̄̇ − (−N K ē + (δK/2) B1 ω̄ + K B2 ρ̄)`.
    pub model: f64,
    /// (26) against (20) written out: `δ D ω̄ − δ Σ_k Σ_j c⊥_kj' ω_ki`.
    pub xi: f64,
    /// `|α^τ_i` of (8) recomputed − the simulator's record`|`, radians (mod 2π).
    pub alpha_record: f64,
}

impl Residuals {
    fn absorb(&mut self, other: &Self) {
        // A NaN residual propagates: f64::max would drop it and leave a clean-looking maximum.
        let max = |a: f64, b: f64| if a.is_nan() || b.is_nan() { f64::NAN } else { a.max(b) };
        self.artstein = max(self.artstein, other.artstein);
        self.control = max(self.control, other.control);
        self.model = max(self.model, other.model);
        self.xi = max(self.xi, other.xi);
        self.alpha_record = max(self.alpha_record, other.alpha_record);
    }
}

/// Every step's signals and the largest residuals.
#[derive(Debug, Clone, PartialEq)]
pub struct Signals {
    /// The α reading the signals were computed under.
    pub reading: AlphaReading,
    /// The signals at every grid time.
    pub steps: Vec<StepSignals>,
    /// The largest residual of each checked equation over the run.
    pub residuals: Residuals,
}

fn pair(v: &DVector<f64>, a: usize) -> Vec2 {
    Vec2::new(v[2 * a], v[2 * a + 1])
}

fn stack(vectors: impl IntoIterator<Item = Vec2>) -> DVector<f64> {
    DVector::from_vec(vectors.into_iter().flat_map(|v| [v.x, v.y]).collect())
}

fn relative(num: f64, scale: f64) -> f64 {
    if scale > 0.0 {
        num / scale
    } else {
        num
    }
}

pub use pfc_models::controller::wrap_angle as wrap;

/// `R(π/2) c`: the `c⊥` for which `atan2(Σ q'c⊥, Σ q'c)` is `argmin_α Σ ‖q − R(α) c‖²`.
fn quarter_turn(c: Vec2) -> Vec2 {
    Vec2::new(-c.y, c.x)
}

/// `c⊥` as printed below (8) and used in (13), (20): `[c^y, −c^x]`.
fn printed_perp(c: Vec2) -> Vec2 {
    Vec2::new(c.y, -c.x)
}

/// The no-delay α: `argmin_α Σ_k Σ_j ‖p_kj − R(α) c_kj‖²` of positions `p` (global frame),
/// by the double sum.
pub fn no_delay_alpha(p: &[Vec2], formation: &Formation) -> f64 {
    let n = formation.n();
    let (mut y, mut x) = (0.0, 0.0);
    for k in 0..n {
        for j in 0..n {
            let (d, c) = (p[k] - p[j], formation.c(k, j));
            x += d.dot(&c);
            y += d.dot(&quarter_turn(c));
        }
    }
    atan2_paper(y, x)
}

/// The same α from stacked relative positions `q̄` (each ordered pair once, as in the double
/// sum): what the delay-free model evaluates on its own state.
pub fn no_delay_alpha_stacked(q_bar: &DVector<f64>, formation: &Formation) -> f64 {
    let (mut y, mut x) = (0.0, 0.0);
    for (a, (j, i)) in formation.pairs().iter().enumerate() {
        let (d, c) = (pair(q_bar, a), formation.c(j, i));
        x += d.dot(&c);
        y += d.dot(&quarter_turn(c));
    }
    atan2_paper(y, x)
}

/// (8) in agent i's own frame: `m[k] = R(−θ_i) q_ki(t − τ_ki)`, `m[i] = 0`, so that
/// `q^τ_ki − q^τ_ji = m[k] − m[j]`; the double sum as printed, with the controller's `c⊥`.
fn alpha_tau_local(m: &[Vec2], formation: &Formation, perp: &dyn Fn(Vec2) -> Vec2) -> f64 {
    let n = formation.n();
    let (mut y, mut x) = (0.0, 0.0);
    for k in 0..n {
        for j in 0..n {
            let (d, c) = (m[k] - m[j], formation.c(k, j));
            x += d.dot(&c);
            y += d.dot(&perp(c));
        }
    }
    atan2_paper(y, x)
}

/// `c̄_k = Σ_j c⊥_kj` of (13), printed `c⊥`.
pub fn c_bar(formation: &Formation, k: usize) -> Vec2 {
    (0..formation.n()).map(|j| printed_perp(formation.c(k, j))).sum()
}

/// The positions of all agents at time s.
fn positions_at(run: &DelayedRun, s: f64) -> Vec<Vec2> {
    (0..run.system.formation.n()).map(|i| run.trajectory.position_at(i, s)).collect()
}

/// Computes the signals of one reading at every grid time of the run.
pub fn signals(run: &DelayedRun, matrices: &Matrices, h: f64, reading: AlphaReading) -> Result<Signals> {
    let n = run.system.formation.n();
    let sums: Vec<Vec2> = (0..n).map(|i| run.system.formation.sum_c_into(i)).collect();
    if let Some(i) = sums.iter().position(|s| s.norm() == 0.0) {
        return Err(Lemma2Error::CentroidAgent(i));
    }
    if !(h.is_finite() && h > 0.0) {
        return Err(Lemma2Error::AssumptionH(h));
    }
    if run.trajectory.steps() > 0 && run.trajectory.tau(0, 0).is_none() {
        return Err(Lemma2Error::DelaysNotRecorded);
    }
    let mut out =
        Signals { reading, steps: Vec::with_capacity(run.trajectory.steps()), residuals: Residuals::default() };
    for k in 0..run.trajectory.steps() {
        let (step, residuals) = step_signals(run, matrices, h, reading, &sums, k);
        out.residuals.absorb(&residuals);
        out.steps.push(step);
    }
    Ok(out)
}

/// The delayed measurements `delayed[i][j] = q_ji(t − τ_ji(t))` and (17)'s `ω_ji`, pairs in
/// the order of (9).
fn measurements(run: &DelayedRun, k: usize, p_lo: &[Vec2], p_hi: &[Vec2]) -> (Vec<Vec<Vec2>>, Vec<Vec2>) {
    let (f, traj) = (&run.system.formation, &run.trajectory);
    let bounds = run.system.controller.bounds();
    let (n, t, delta) = (f.n(), traj.time(k), bounds.delta());
    let mut delayed = vec![vec![Vec2::zeros(); n]; n];
    let mut omega = Vec::with_capacity(f.pairs().len());
    for (a, (j, i)) in f.pairs().iter().enumerate() {
        let tau = traj.tau(k, a).unwrap_or(bounds.lo());
        let d = traj.position_at(j, t - tau) - traj.position_at(i, t - tau);
        delayed[i][j] = d;
        // (17): ω_ji = (2/δ)(q_ji(t − τ_ji(t)) − ½ q_ji(t − τ_lo) − ½ q_ji(t − τ_hi))
        omega.push((2.0 / delta) * (d - 0.5 * (p_lo[j] - p_lo[i]) - 0.5 * (p_hi[j] - p_hi[i])));
    }
    (delayed, omega)
}

/// (8) per agent from its own-frame measurements, turned to the global frame (`θ_i + α`),
/// with the largest difference from the simulator's record.
fn alpha_tau_global(run: &DelayedRun, k: usize, delayed: &[Vec<Vec2>]) -> (Vec<f64>, f64) {
    let convention = run.system.controller.convention();
    let mut record = 0.0_f64;
    let alphas = delayed
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let theta = run.system.frames.angles()[i];
            let m: Vec<Vec2> = row.iter().map(|d| Rotation2::new(-theta) * d).collect();
            let local = alpha_tau_local(&m, &run.system.formation, &|c| convention.perp(c));
            record = record.max(wrap(local - run.trajectory.alpha(k, i)).abs());
            theta + local
        })
        .collect();
    (alphas, record)
}

/// (15): `z_i = ½(Σ_k q_ki(t − τ_lo) + Σ_k q_ki(t − τ_hi)) − (N/2)∫_{t−τ_lo}^t u_i − (N/2)∫_{t−τ_hi}^t u_i`.
fn artstein(run: &DelayedRun, k: usize, p_lo: &[Vec2], p_hi: &[Vec2]) -> Vec<Vec2> {
    let traj = &run.trajectory;
    let bounds = run.system.controller.bounds();
    let (n, t) = (p_lo.len(), traj.time(k));
    let since = |i: usize, tau: f64| traj.input_integral_to(i, t) - traj.input_integral_to(i, t - tau);
    (0..n)
        .map(|i| {
            let window: Vec2 = (0..n).map(|m| 0.5 * ((p_lo[m] - p_lo[i]) + (p_hi[m] - p_hi[i]))).sum();
            window - (n as f64 / 2.0) * (since(i, bounds.lo()) + since(i, bounds.hi()))
        })
        .collect()
}

/// `‖lhs − Σ terms‖_∞ / max(‖lhs‖_∞, ‖term‖_∞)` for 2-vectors.
fn residual2(lhs: Vec2, terms: &[Vec2]) -> f64 {
    let rhs: Vec2 = terms.iter().sum();
    relative((lhs - rhs).amax(), terms.iter().map(|v| v.amax()).fold(lhs.amax(), f64::max))
}

/// The same for stacked vectors.
fn residual_stacked(lhs: &DVector<f64>, terms: &[DVector<f64>]) -> f64 {
    let rhs = terms.iter().fold(DVector::zeros(lhs.len()), |acc, v| acc + v);
    relative((lhs - rhs).amax(), terms.iter().map(|v| v.amax()).fold(lhs.amax(), f64::max))
}

/// One grid time: signals and residuals.
fn step_signals(
    run: &DelayedRun,
    matrices: &Matrices,
    h: f64,
    reading: AlphaReading,
    sums: &[Vec2],
    k: usize,
) -> (StepSignals, Residuals) {
    let (f, traj) = (&run.system.formation, &run.trajectory);
    let (n, pairs) = (f.n(), f.pairs());
    let nf = n as f64;
    let ctrl = &run.system.controller;
    let (delta, gain) = (ctrl.bounds().delta(), ctrl.gain());
    let t = traj.time(k);
    let (p_now, p_lo, p_hi) =
        (traj.positions(k), positions_at(run, t - ctrl.bounds().lo()), positions_at(run, t - ctrl.bounds().hi()));
    let (delayed, omega) = measurements(run, k, &p_lo, &p_hi);
    let (alpha_tau, alpha_record) = alpha_tau_global(run, k, &delayed);
    let alpha = match reading {
        AlphaReading::Current => no_delay_alpha(&p_now, f),
        AlphaReading::MidDelay => {
            let mid: Vec<Vec2> = p_lo.iter().zip(&p_hi).map(|(a, b)| 0.5 * (a + b)).collect();
            no_delay_alpha(&mid, f)
        }
    };
    // (18): h_i ρ_i = (R(α^τ_i) − R(α)) Σ_k c_ki, h_i = ‖Σ_k c_ki‖ / H
    let h_rho: Vec<Vec2> = (0..n).map(|i| rot(alpha_tau[i]) * sums[i] - rot(alpha) * sums[i]).collect();
    let rho: Vec<Vec2> = (0..n).map(|i| h_rho[i] * (h / sums[i].norm())).collect();
    let z = artstein(run, k, &p_lo, &p_hi);
    let omega_into = |i: usize| -> Vec2 { (0..n).filter(|m| *m != i).map(|m| omega[pairs.index(m, i)]).sum() };

    let mut residuals = Residuals { alpha_record, ..Residuals::default() };
    for (j, i) in pairs.iter() {
        residuals.artstein = residuals.artstein.max(residual2(z[j] - z[i], &[-nf * (p_now[j] - p_now[i])]));
    }
    for i in 0..n {
        let terms =
            [gain * z[i], (delta * gain / 2.0) * omega_into(i), -gain * (rot(alpha) * sums[i]), -gain * h_rho[i]];
        residuals.control = residuals.control.max(residual2(traj.u(k, i), &terms));
    }
    let q_bar = stack(pairs.iter().map(|(j, i)| p_now[j] - p_now[i]));
    let q_bar_dot = stack(pairs.iter().map(|(j, i)| traj.u(k, j) - traj.u(k, i)));
    let e_bar = stack(pairs.iter().map(|(j, i)| (p_now[j] - p_now[i]) - rot(alpha) * f.c(j, i)));
    let omega_bar = stack(omega.iter().copied());
    let rho_bar = stack(rho.iter().copied());
    let model_terms =
        [-(nf * gain) * &e_bar, (delta * gain / 2.0) * (&matrices.b1 * &omega_bar), gain * (&matrices.b2 * &rho_bar)];
    residuals.model = residual_stacked(&q_bar_dot, &model_terms);

    // (20) written out, ξ_i = δ Σ_k Σ_j c⊥_kj' ω_ki, against (26)'s δ D ω̄
    let xi_sum = |turn: &dyn Fn(Vec2) -> Vec2, i: usize| -> f64 {
        delta * (0..n).filter(|m| *m != i).map(|m| c_bar(f, m).dot(&turn(omega[pairs.index(m, i)]))).sum::<f64>()
    };
    let xi = DVector::from_fn(n, |i, _| xi_sum(&|w| w, i));
    let xi_perp = DVector::from_fn(n, |i, _| -xi_sum(&quarter_turn, i));
    residuals.xi = residual_stacked(&(delta * (&matrices.d * &omega_bar)), std::slice::from_ref(&xi));

    let step = StepSignals { t, q_bar, q_bar_dot, e_bar, omega_bar, rho_bar, xi, xi_perp, alpha, alpha_tau };
    (step, residuals)
}
