//! The delayed closed loop (1) + (6)–(8), simulated with a fixed step and zero-order-hold
//! inputs.
//!
//! Inputs are held constant on `[t_n, t_{n+1})`, so positions are piecewise linear and both
//! the delayed positions `q(t − τ)` (linear interpolation of the stored samples) and the
//! integrals of (6) (differences of the input's prefix sums) are exact for the simulated
//! trajectory; the only error against the continuous-time loop is the zero-order hold, O(dt).

use crate::controller::{atan2_paper, row_sums, Controller};
use crate::delay::{random_phase, random_segment, DelayBounds, DelayPattern};
use crate::error::{finite, num, positive, ModelError, Result};
use crate::formation::{Formation, Vec2};
use crate::frames::Frames;
use crate::rng::unit_hash;

/// The past for `s < 0`, which the paper leaves open.
#[derive(Debug, Clone, PartialEq)]
pub enum InitialHistory {
    /// `q(s) = q(0)`, `u(s) = 0` for `s < 0` (the default).
    AtRest,
    /// `q(s) = q(0) + s v_i`, `u(s) = v_i` for `s < 0` (global frame): consistent with (1).
    ConstantVelocity(Vec<Vec2>),
}

/// Everything that defines one closed-loop run except the delays.
#[derive(Debug, Clone)]
pub struct System {
    /// The target formation `c_i`.
    pub formation: Formation,
    /// Each agent's local frame (measurements arrive turned by θ_i).
    pub frames: Frames,
    /// `q_i(0)`, global frame.
    pub initial: Vec<Vec2>,
    /// The control law (6).
    pub controller: Controller,
    /// The history before time 0.
    pub history: InitialHistory,
    /// Simulated time (s); a whole number of steps `dt`.
    pub duration: f64,
    /// The step (s) of the zero-order hold.
    pub dt: f64,
}

impl System {
    /// Checks that every part fits the formation's N and that times are positive and finite.
    pub fn validate(&self) -> Result<()> {
        let n = self.formation.n();
        self.frames.check_len(n)?;
        if self.initial.len() != n {
            return Err(ModelError::WrongLength {
                what: "initial positions".into(),
                expected: n,
                got: self.initial.len(),
            });
        }
        for (i, q) in self.initial.iter().enumerate() {
            finite(&format!("initial x of agent {}", i + 1), q.x)?;
            finite(&format!("initial y of agent {}", i + 1), q.y)?;
        }
        crate::formation::check_scale(
            "the largest |x| or |y| of the initial positions",
            n,
            crate::formation::largest_coordinate(&self.initial),
        )?;
        if let InitialHistory::ConstantVelocity(v) = &self.history {
            if v.len() != n {
                return Err(ModelError::WrongLength { what: "history velocities".into(), expected: n, got: v.len() });
            }
            for (i, vi) in v.iter().enumerate() {
                // each component: the norm of a finite (1e300, 1e300) overflows to inf
                finite(&format!("history velocity x of agent {}", i + 1), vi.x)?;
                finite(&format!("history velocity y of agent {}", i + 1), vi.y)?;
            }
            // q(s) = q(0) + s v for s ∈ [−τ_hi, 0]: the past must be representable too
            let reach = self
                .initial
                .iter()
                .zip(v)
                .map(|(q, vi)| q.abs().max() + vi.abs().max() * self.controller.bounds().hi());
            crate::formation::check_scale(
                "the largest |x| or |y| of the initial history q(0) + s v, s >= -tau_hi",
                n,
                reach.fold(0.0, f64::max),
            )?;
        }
        positive("dt", self.dt)?;
        positive("duration", self.duration)?;
        self.check_gain_scale(n)?;
        if self.duration / self.dt > 1e9 {
            return Err(ModelError::Scenario(format!(
                "duration / dt = {} steps is too many",
                num(self.duration / self.dt)
            )));
        }
        Ok(())
    }

    /// Refuses a gain whose one step of (6) moves a unit offset beyond the largest coordinate a
    /// run of N agents represents ([`crate::formation::max_coordinate`]): `N·K·dt` would make
    /// the first step overflow (K = 1e308 gave NaN and inf after one step), which is
    /// arithmetic, not the loop's divergence.
    fn check_gain_scale(&self, n: usize) -> Result<()> {
        let step = n as f64 * self.controller.gain() * self.dt;
        let limit = crate::formation::max_coordinate(n);
        if step.is_nan() || step > limit {
            return Err(ModelError::Scenario(format!(
                "the gain K = {} 1/s (controller.gain) is out of scale: one step moves a unit offset by N·K·dt = {} m, beyond {} m, the largest coordinate a run of N = {n} agents represents, so the run would overflow after one step (arithmetic, not the loop's divergence); give a smaller gain or dt",
                num(self.controller.gain()),
                num(step),
                crate::error::approx(limit)
            )));
        }
        Ok(())
    }

    /// Checks that `dt` divides `duration` (to a relative tolerance of 1e-9 steps per step), so
    /// that the run ends at the time asked for instead of a rounded one.
    pub fn check_step_grid(&self) -> Result<()> {
        check_step_grid(self.duration, self.dt)
    }

    /// Number of steps: `round(duration / dt)`.
    pub fn steps(&self) -> usize {
        (self.duration / self.dt).round().max(1.0) as usize
    }
}

/// `dt` must divide `duration`: `|duration/dt − round(duration/dt)| ≤ 1e-9 · duration/dt`.
pub fn check_step_grid(duration: f64, dt: f64) -> Result<()> {
    positive("dt", dt)?;
    positive("duration", duration)?;
    let ratio = duration / dt;
    if (ratio - ratio.round()).abs() > 1e-9 * ratio.max(1.0) || ratio.round() < 1.0 {
        return Err(ModelError::Scenario(format!(
            "[simulation] dt = {} does not divide duration = {} (duration / dt = {}); \
             the run would end at {} s instead: choose a duration that is a whole number of steps",
            num(dt),
            num(duration),
            num(ratio),
            num(ratio.round().max(1.0) * dt)
        )));
    }
    Ok(())
}

/// The shortest run on the step grid that lasts at least `duration`: `⌈duration / dt⌉ · dt`
/// (a duration already on the grid, to [`check_step_grid`]'s tolerance, is kept).
pub fn round_up_to_step_grid(duration: f64, dt: f64) -> f64 {
    let ratio = duration / dt;
    let on_grid = (ratio - ratio.round()).abs() <= 1e-9 * ratio.max(1.0);
    let steps = if on_grid { ratio.round() } else { ratio.ceil() };
    steps.max(1.0) * dt
}

/// The memory limit of one command, in MiB, unless the environment variable
/// `PFC_MAX_MEMORY_MIB` sets another.
pub const DEFAULT_MEMORY_LIMIT_MIB: u64 = 2048;

/// The environment variable that raises (or lowers) [`DEFAULT_MEMORY_LIMIT_MIB`].
pub const MEMORY_LIMIT_ENV: &str = "PFC_MAX_MEMORY_MIB";

/// The memory limit in MiB: `PFC_MAX_MEMORY_MIB` when set, else the default.
///
/// # Errors
/// The variable is set but is not a whole number of MiB ≥ 1 (`abc`, `-1`, empty, `0`):
/// an invalid limit is refused, never silently replaced by the default.
pub fn memory_limit_mib() -> Result<u64> {
    let Some(raw) = std::env::var_os(MEMORY_LIMIT_ENV) else {
        return Ok(DEFAULT_MEMORY_LIMIT_MIB);
    };
    let text = raw.to_string_lossy();
    match text.trim().parse::<u64>() {
        Ok(mib) if mib >= 1 => Ok(mib),
        _ => Err(ModelError::Input(format!(
            "the environment variable {MEMORY_LIMIT_ENV} must be a whole number of MiB >= 1 (default \
             {DEFAULT_MEMORY_LIMIT_MIB}), got {text:?}; set it to e.g. 4096, or unset it"
        ))),
    }
}

/// An upper estimate, in bytes, of what one run of `steps` steps with N agents holds: the
/// trajectory (`q`, `u`, `∫u`, `α`: 7 N f64 per step), the per-pair tables (N(N−1) pairs), the
/// recorded delays when asked for, and the output samples every `output_every` steps
/// (in memory and as CSV/SVG text). Computed in f64 so that absurd inputs cannot overflow.
pub fn memory_estimate(n: usize, steps: f64, record_delays: bool, output_every: usize) -> f64 {
    let (n, pairs) = (n as f64, n as f64 * (n as f64 - 1.0));
    let trajectory = 8.0 * 7.0 * n * (steps + 1.0);
    let per_pair = 8.0 * 10.0 * pairs;
    let recorded = if record_delays { 8.0 * pairs * steps } else { 0.0 };
    let samples = (steps / output_every.max(1) as f64 + 2.0) * (64.0 + 400.0 * n);
    trajectory + per_pair + recorded + samples
}

/// Refuses, before it is allocated, work whose memory `estimate` (bytes) exceeds the limit
/// ([`memory_limit_mib`]); `what` names the work, `remedy` says how to make it smaller. The
/// message names the limit and the variable that raises it.
pub fn check_memory(estimate: f64, what: &str, remedy: &str) -> Result<()> {
    let limit = memory_limit_mib()?;
    let mib = estimate / (1024.0 * 1024.0);
    if mib.is_nan() || mib > limit as f64 {
        return Err(ModelError::Limit(format!(
            "{what} needs about {} MiB of memory, above the limit of {limit} MiB; {remedy}, or raise the \
             limit with the environment variable {MEMORY_LIMIT_ENV} (in MiB)",
            crate::error::approx(mib)
        )));
    }
    probe_allocation(estimate, what, remedy)
}

/// Asks the system, fallibly (`try_reserve`), for the `estimate` bytes that the limit allows,
/// and gives them back at once (untouched, so nothing is committed): a run the machine cannot
/// hold is refused with a message instead of aborting at its first failed allocation.
fn probe_allocation(estimate: f64, what: &str, remedy: &str) -> Result<()> {
    let bytes = estimate.max(0.0).min(usize::MAX as f64 / 2.0) as usize;
    if bytes < 256 << 20 {
        return Ok(());
    }
    Vec::<u8>::new().try_reserve_exact(bytes).map_err(|_| {
        ModelError::Limit(format!(
            "{what} needs about {} MiB of memory, which this machine cannot provide (the allocation failed although \
             the limit {MEMORY_LIMIT_ENV} allows it); {remedy}",
            crate::error::approx(estimate / (1024.0 * 1024.0))
        ))
    })
}

/// An empty vector with room for `len` values, or an error (not an abort) when the system
/// cannot provide it.
fn reserved<T>(len: usize) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| {
        ModelError::Limit(format!(
            "a run's table of {len} values could not be allocated (the machine cannot provide it); make the run smaller \
             or lower {MEMORY_LIMIT_ENV}"
        ))
    })?;
    Ok(v)
}

/// The trajectory so far, as a delay schedule may look at it (adversarial schedules do).
pub struct Past<'a> {
    traj: &'a Trajectory,
}

impl Past<'_> {
    /// The run so far.
    pub fn trajectory(&self) -> &Trajectory {
        self.traj
    }
}

/// Chooses `τ_a(t_n)` for every ordered pair a (order (9)) at each step.
pub trait DelaySchedule {
    /// Writes `τ_a(t)` for step `step` at time `t` into `taus`, given the run so far.
    fn delays(&mut self, step: usize, t: f64, past: &Past<'_>, taus: &mut [f64]);
}

/// A [`DelayPattern`] evaluated step by step, caching what does not change between steps.
pub struct PatternSchedule {
    pattern: DelayPattern,
    bounds: DelayBounds,
    phases: Vec<f64>,
    segments: Vec<u64>,
    /// Before this time pair a's segment cannot have changed (exact check only after it).
    recheck: Vec<f64>,
    filled: bool,
}

impl PatternSchedule {
    /// Evaluates `pattern` within `bounds` for `pairs` ordered pairs. Errors: the pattern does not fit
    /// the bounds or the number of pairs.
    pub fn new(pattern: DelayPattern, bounds: DelayBounds, pairs: usize) -> Result<Self> {
        pattern.validate(&bounds, pairs)?;
        let phases = match &pattern {
            DelayPattern::Random { seed, dwell } => (0..pairs).map(|a| random_phase(*seed, a, *dwell)).collect(),
            _ => Vec::new(),
        };
        Ok(Self {
            pattern,
            bounds,
            phases,
            segments: vec![u64::MAX; pairs],
            recheck: vec![f64::NEG_INFINITY; pairs],
            filled: false,
        })
    }

    /// The pattern evaluated.
    pub fn pattern(&self) -> &DelayPattern {
        &self.pattern
    }
}

impl DelaySchedule for PatternSchedule {
    fn delays(&mut self, _step: usize, t: f64, _past: &Past<'_>, taus: &mut [f64]) {
        match &self.pattern {
            DelayPattern::Constant { .. } | DelayPattern::PerPair { .. } if self.filled => {}
            DelayPattern::Random { seed, dwell } => {
                let (lo, hi) = (self.bounds.lo(), self.bounds.hi());
                for (a, tau) in taus.iter_mut().enumerate() {
                    if t < self.recheck[a] {
                        continue;
                    }
                    let segment = random_segment(t, self.phases[a], *dwell);
                    self.recheck[a] = (segment + 1) as f64 * dwell - self.phases[a] - 1e-6 * dwell;
                    if segment != self.segments[a] {
                        self.segments[a] = segment;
                        *tau = lo + (hi - lo) * unit_hash(*seed, a as u64, segment);
                    }
                }
            }
            pattern => {
                for (a, tau) in taus.iter_mut().enumerate() {
                    *tau = pattern.tau(&self.bounds, a, t);
                }
            }
        }
        self.filled = true;
    }
}

/// A simulated run: samples at `t_k = k·dt`.
#[derive(Debug, Clone)]
pub struct Trajectory {
    n: usize,
    dt: f64,
    history: InitialHistory,
    /// `q_i(t_k)`, global frame, `(steps + 1) × 2N`.
    q: Vec<f64>,
    /// `u_i(t_k)`, global frame, held on `[t_k, t_{k+1})`, `steps × 2N`.
    u: Vec<f64>,
    /// `∫_0^{t_k} u_i`, global frame, `(steps + 1) × 2N`.
    u_integral: Vec<f64>,
    /// `α^τ_i(t_k)` of (8), each in agent i's own frame, `steps × N`.
    alpha: Vec<f64>,
    /// `τ_a(t_k)`, `steps × N̄`, when recorded.
    taus: Option<Vec<f64>>,
    diverged: bool,
}

impl Trajectory {
    /// The number of agents N.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Number of input steps taken; positions exist at `0..=steps()`.
    pub fn steps(&self) -> usize {
        self.u.len() / (2 * self.n)
    }

    /// The time `t_k = k·dt` of step k.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.dt
    }

    /// True when the run was stopped because positions blew up or stopped being finite.
    pub fn diverged(&self) -> bool {
        self.diverged
    }

    /// The history before time 0 the run used.
    pub fn history(&self) -> &InitialHistory {
        &self.history
    }

    /// `q_i(t_k)`, global frame.
    pub fn q(&self, k: usize, i: usize) -> Vec2 {
        let o = k * 2 * self.n + 2 * i;
        Vec2::new(self.q[o], self.q[o + 1])
    }

    /// Every `q_i(t_k)`, global frame.
    pub fn positions(&self, k: usize) -> Vec<Vec2> {
        (0..self.n).map(|i| self.q(k, i)).collect()
    }

    /// `u_i(t_k)`, global frame (held on `[t_k, t_{k+1})`).
    pub fn u(&self, k: usize, i: usize) -> Vec2 {
        let o = k * 2 * self.n + 2 * i;
        Vec2::new(self.u[o], self.u[o + 1])
    }

    /// `α^τ_i(t_k)` of (8), in agent i's own frame.
    pub fn alpha(&self, k: usize, i: usize) -> f64 {
        self.alpha[k * self.n + i]
    }

    /// `τ_a(t_k)` if the run recorded its delays.
    pub fn tau(&self, k: usize, a: usize) -> Option<f64> {
        let pairs = self.n * (self.n - 1);
        self.taus.as_ref().map(|t| t[k * pairs + a])
    }

    /// The recorded delays as a replay table (zero-order hold: a row only where some delay
    /// changes, at `t_k = k·dt` exactly as the simulator computes it), or `None` if the run did
    /// not record them. Replaying it reproduces the run bit for bit.
    pub fn replay_table(&self) -> Option<crate::delay::ReplayTable> {
        let pairs = self.n * (self.n - 1);
        let mut table = crate::delay::ReplayTable { times: Vec::new(), taus: Vec::new() };
        for k in 0..self.steps() {
            let row: Vec<f64> = (0..pairs).map(|a| self.tau(k, a)).collect::<Option<_>>()?;
            if table.taus.last() != Some(&row) {
                table.times.push(self.time(k));
                table.taus.push(row);
            }
        }
        Some(table)
    }

    /// `q_i(s)` for any `s ≤ t_steps`: the initial history for `s < 0`, else linear
    /// interpolation (exact for the zero-order-hold trajectory).
    pub fn position_at(&self, i: usize, s: f64) -> Vec2 {
        interpolate(&self.q, self.n, self.steps(), 1.0 / self.dt, i, s, self.history_offset(i, s, true))
    }

    /// `∫_0^s u_i` (negative for `s < 0`), exact for the zero-order hold.
    pub fn input_integral_to(&self, i: usize, s: f64) -> Vec2 {
        interpolate(&self.u_integral, self.n, self.steps(), 1.0 / self.dt, i, s, self.history_offset(i, s, false))
    }

    fn history_offset(&self, i: usize, s: f64, with_start: bool) -> Vec2 {
        if s >= 0.0 {
            return Vec2::zeros();
        }
        let start = if with_start { Vec2::new(self.q[2 * i], self.q[2 * i + 1]) } else { Vec2::zeros() };
        match &self.history {
            InitialHistory::AtRest => start,
            InitialHistory::ConstantVelocity(v) => start + v[i] * s,
        }
    }
}

/// Linear interpolation of sample rows (`2N` values per time step) at time `s`; `before`
/// is returned for `s < 0`.
#[inline]
fn interpolate(rows: &[f64], n: usize, last: usize, inv_dt: f64, i: usize, s: f64, before: Vec2) -> Vec2 {
    if s < 0.0 {
        return before;
    }
    let x = s * inv_dt;
    let k = x as usize;
    let w = 2 * n;
    if k >= last {
        let o = last * w + 2 * i;
        return Vec2::new(rows[o], rows[o + 1]);
    }
    let f = x - k as f64;
    let (o0, o1) = (k * w + 2 * i, (k + 1) * w + 2 * i);
    Vec2::new(rows[o0] + f * (rows[o1] - rows[o0]), rows[o0 + 1] + f * (rows[o1 + 1] - rows[o0 + 1]))
}

/// `q_j(s) − q_i(s)` from the samples up to row `last` (the initial history for `s < 0`),
/// interpolating both agents with one index computation.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn relative_at(
    rows: &[f64],
    w: usize,
    last: usize,
    inv_dt: f64,
    s: f64,
    j: usize,
    i: usize,
    q0: &[Vec2],
    v: &[Vec2],
) -> Vec2 {
    if s < 0.0 {
        return q0[j] - q0[i] + (v[j] - v[i]) * s;
    }
    let x = s * inv_dt;
    let k = (x as usize).min(last);
    let f = x - k as f64;
    let o = k * w;
    let d0 = Vec2::new(rows[o + 2 * j] - rows[o + 2 * i], rows[o + 2 * j + 1] - rows[o + 2 * i + 1]);
    if k == last {
        return d0;
    }
    let o = o + w;
    let d1 = Vec2::new(rows[o + 2 * j] - rows[o + 2 * i], rows[o + 2 * j + 1] - rows[o + 2 * i + 1]);
    d0 + (d1 - d0) * f
}

/// Options of a run that do not change the physics.
#[derive(Debug, Clone, Copy, Default)]
pub struct SimOptions {
    /// Keep every `τ_a(t_k)` (memory `steps × N̄`).
    pub record_delays: bool,
}

/// Positions beyond this multiple of the initial spread count as divergence.
const DIVERGENCE_FACTOR: f64 = 1e6;

/// Runs the closed loop (1) + (6)–(8) with the delays the schedule chooses.
pub fn simulate(system: &System, schedule: &mut dyn DelaySchedule, options: SimOptions) -> Result<Trajectory> {
    system.validate()?;
    let f = &system.formation;
    let n = f.n();
    let w = 2 * n;
    let pairs = n * (n - 1);
    let steps = system.steps();
    check_memory(
        memory_estimate(n, steps as f64, options.record_delays, usize::MAX),
        &format!("a run of N = {n} agents over {steps} steps"),
        "make the run smaller",
    )?;
    let dt = system.dt;
    let ctrl = &system.controller;
    let (k_gain, gamma) = (ctrl.gain(), ctrl.gamma());
    let (tau_lo, tau_hi) = (ctrl.bounds().lo(), ctrl.bounds().hi());
    let conv = ctrl.convention();
    let rows = row_sums(f);
    let rows_perp: Vec<Vec2> = rows.iter().map(|s| conv.perp(*s)).collect();
    let sum_c: Vec<Vec2> = (0..n).map(|i| f.sum_c_into(i)).collect();
    let cos_sin: Vec<(f64, f64)> = system.frames.angles().iter().map(|t| (t.cos(), t.sin())).collect();
    // R(θ_i) s_j and R(θ_i) s⊥_j, so that (8)'s sums need no rotation per pair
    let rows_turned: Vec<(Vec2, Vec2)> = (0..n)
        .flat_map(|i| {
            let r = nalgebra::Rotation2::new(system.frames.angles()[i]);
            rows.iter().zip(&rows_perp).map(move |(a, b)| (r * a, r * b)).collect::<Vec<_>>()
        })
        .collect();
    let inv_dt = 1.0 / dt;
    let hist_v: Vec<Vec2> = match &system.history {
        InitialHistory::AtRest => vec![Vec2::zeros(); n],
        InitialHistory::ConstantVelocity(v) => v.clone(),
    };
    let spread = system.initial.iter().map(|p| p.norm()).fold(1.0, f64::max);
    let limit = DIVERGENCE_FACTOR * spread;

    let mut traj = Trajectory {
        n,
        dt,
        history: system.history.clone(),
        q: reserved((steps + 1) * w)?,
        u: reserved(steps * w)?,
        u_integral: reserved((steps + 1) * w)?,
        alpha: reserved(steps * n)?,
        taus: if options.record_delays { Some(reserved(steps * pairs)?) } else { None },
        diverged: false,
    };
    for p in &system.initial {
        traj.q.extend_from_slice(&[p.x, p.y]);
    }
    traj.u_integral.resize(w, 0.0);
    let mut taus = vec![0.0; pairs];
    let mut u_now = vec![0.0; w];

    for step in 0..steps {
        let t = step as f64 * dt;
        schedule.delays(step, t, &Past { traj: &traj }, &mut taus);
        if let Some((a, &v)) = taus.iter().enumerate().find(|(_, v)| !(v.is_finite() && **v >= 0.0)) {
            return Err(ModelError::InvalidDelay { pair: a, t, value: v });
        }
        if let Some(rec) = traj.taus.as_mut() {
            rec.extend_from_slice(&taus);
        }
        let integral_since = |i: usize, tau: f64| -> Vec2 {
            let s = t - tau;
            let now = Vec2::new(traj.u_integral[step * w + 2 * i], traj.u_integral[step * w + 2 * i + 1]);
            now - interpolate(&traj.u_integral, n, step, inv_dt, i, s, hist_v[i] * s.min(0.0))
        };
        for i in 0..n {
            let (c, s) = cos_sin[i];
            let to_local = |v: Vec2| Vec2::new(c * v.x + s * v.y, -s * v.x + c * v.y);
            let (mut sum_d, mut x, mut y) = (Vec2::zeros(), 0.0, 0.0);
            let group = &taus[i * (n - 1)..(i + 1) * (n - 1)];
            let turned = &rows_turned[i * n..(i + 1) * n];
            for (r, &tau) in group.iter().enumerate() {
                let j = if r < i { r } else { r + 1 };
                // (7): the delayed relative measurement q_ji(t − τ_ji(t)), global frame here
                let d = relative_at(&traj.q, w, step, inv_dt, t - tau, j, i, &system.initial, &hist_v);
                sum_d += d;
                // m = R(−θ_i) d is what agent i sees; m's_j = d'R(θ_i)s_j
                x += d.dot(&turned[j].0);
                y += d.dot(&turned[j].1);
            }
            let sum_m = to_local(sum_d);
            // (8), factored: Σ_k Σ_j (q^τ_ki − q^τ_ji)' c_kj = 2 Σ_k q^τ_ki' s_k
            let alpha = atan2_paper(2.0 * y, 2.0 * x);
            // cos α, sin α of α = atan2(y, x) without evaluating them (α = 0 when x = y = 0)
            let r = x.hypot(y);
            let (ca, sa) = if r > 0.0 { (x / r, y / r) } else { (1.0, 0.0) };
            let rc = Vec2::new(ca * sum_c[i].x - sa * sum_c[i].y, sa * sum_c[i].x + ca * sum_c[i].y);
            let mut e = sum_m - rc;
            if gamma != 0.0 {
                // the predictor of (6): −γ (N/2) (∫_{t−τ_lo}^t u_i + ∫_{t−τ_hi}^t u_i)
                let integrals = to_local(integral_since(i, tau_lo) + integral_since(i, tau_hi));
                e -= integrals * (gamma * n as f64 / 2.0);
            }
            let u_local = e * k_gain;
            u_now[2 * i] = c * u_local.x - s * u_local.y;
            u_now[2 * i + 1] = s * u_local.x + c * u_local.y;
            traj.alpha.push(alpha);
        }
        let base = step * w;
        for (o, u) in u_now.iter().enumerate() {
            let next_q = traj.q[base + o] + dt * u;
            let next_i = traj.u_integral[base + o] + dt * u;
            traj.q.push(next_q);
            traj.u_integral.push(next_i);
        }
        traj.u.extend_from_slice(&u_now);
        let last = &traj.q[(step + 1) * w..];
        if last.iter().any(|v| !v.is_finite() || v.abs() > limit) {
            traj.diverged = true;
            break;
        }
    }
    Ok(traj)
}

/// Convenience: simulate with a [`DelayPattern`] whose values must lie in `bounds`.
pub fn simulate_pattern(
    system: &System,
    pattern: &DelayPattern,
    bounds: DelayBounds,
    options: SimOptions,
) -> Result<Trajectory> {
    let n = system.formation.n();
    // the run holds the pattern's tables twice: the caller's and the schedule's copy
    check_memory(
        memory_estimate(n, system.steps() as f64, options.record_delays, usize::MAX) + 2.0 * pattern.heap_bytes(),
        &format!("a run of N = {n} agents over {} steps with its delay table", system.steps()),
        "make the run or its delay table smaller",
    )?;
    let mut schedule = PatternSchedule::new(pattern.clone(), bounds, n * (n - 1))?;
    simulate(system, &mut schedule, options)
}
