//! Lemma 1 (the paper's [26, Lemma 2]). For `y_d = q̇` and a delay `τ(t) ∈ [τ_lo, τ_hi]`,
//! `δ = τ_hi − τ_lo`:
//!
//! - definition: `ω(t) = (2/δ) (q(t − τ(t)) − ½ (q(t − τ_lo) + q(t − τ_hi)))`;
//! - integral form: `Δ_d y_d (t) = (1/δ) ∫_{−τ_hi}^{−τ_lo} κ(θ) y_d(t + θ) dθ`, `κ(θ) = 1` for
//!   `θ ≤ −τ(t)`, `−1` otherwise;
//! - claim: `‖Δ_d‖_∞ ≤ 1` (L2-induced, zero initial conditions).
//!
//! The route does not use the proof (Cauchy–Schwarz on the window). (a) The integral form is
//! computed by Gauss–Legendre quadrature of `y_d` and compared with the definition evaluated from
//! the exact antiderivative `q`. (b) The gain is computed exactly on a subset of the admissible
//! cases: inputs constant on cells of width `h`, delays that are multiples of `h` held on each
//! output cell, `h` dividing `τ_lo` and `τ_hi`. Then `q` is piecewise linear, `ω` is linear on every
//! output cell, and `∫ ω² = h (a² + ab + b²)/3` from its end values `a, b` is exact: the matrix
//! built this way *is* `Δ_d` restricted to that subset, so its largest singular value must be
//! `≤ 1` with no discretisation error at all; only floating-point rounding remains, covered by
//! [`GAIN_TOLERANCE`]. Delays are sampled (random, square waves) and built adversarially: for a
//! given input the per-cell maximiser of `∫ω²` (the point of the window where `q` is extremal,
//! i.e. where `y_d` changes sign, as κ suggests), alternated with the top singular vector.

use crate::command::Command;
use crate::verdict::{sig, ClaimReport, Counterexample, Figure, FigureKind, Profile, Table, Tally, Verdict};
use nalgebra::{DMatrix, SymmetricEigen};
use pfc_models::rng::{seeded, unit_hash};
use rand::Rng;
use std::collections::BTreeMap;
use std::f64::consts::PI;
use thiserror::Error;

/// Slack on `gain ≤ 1` for rounding: sums of ≤ 10⁵ terms and a symmetric eigensolver carry
/// relative errors ≲ 10⁻¹¹; the restriction itself is exact.
pub const GAIN_TOLERANCE: f64 = 1e-9;

/// Slack on `|integral form − definition| / max |y_d|` (`|ω| ≤ max |y_d|`): the composite
/// 5-point Gauss–Legendre rule on smooth pieces, panels ≤ δ/64, errs by ≲ 10⁻¹².
pub const INTEGRAL_TOLERANCE: f64 = 1e-9;

/// Why a Lemma 1 check could not run: its setup or input is inadmissible.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Lemma1Error {
    /// The delay bounds do not satisfy `0 ≤ τ_lo < τ_hi` (or are not finite).
    #[error("Lemma 1 needs 0 ≤ τ_lo < τ_hi (it divides by δ), got τ_lo = {lo}, τ_hi = {hi}")]
    Bounds {
        /// The lower delay bound τ_lo given (s).
        lo: f64,
        /// The upper delay bound τ_hi given (s).
        hi: f64,
    },
    /// A width or horizon (`h`, `horizon`) is not a finite number > 0.
    #[error("{what} must be a finite number > 0, got {value}")]
    NotPositive {
        /// The parameter's name.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The cell width `h` does not divide `τ_lo`, `τ_hi` and the horizon (or the grid is empty).
    #[error("the grid step h = {h} must divide τ_lo = {lo}, τ_hi = {hi} and the horizon {horizon}")]
    Misaligned {
        /// The cell width h (s).
        h: f64,
        /// τ_lo (s).
        lo: f64,
        /// τ_hi (s).
        hi: f64,
        /// The input horizon (s).
        horizon: f64,
    },
    /// A gain's input does not have one value per input cell of the grid.
    #[error("the input of a gain must have {expected} cells, got {got}")]
    InputLength {
        /// The grid's number of input cells.
        expected: usize,
        /// The input's length.
        got: usize,
    },
    /// A count (`search_rounds`, `integral_times`) is below its minimum.
    #[error("{what} must be at least {min}, got {got}")]
    TooFew {
        /// The count's name.
        what: &'static str,
        /// The smallest allowed value.
        min: usize,
        /// The value given.
        got: usize,
    },
}

/// The result of a Lemma 1 check.
pub type Result<T> = std::result::Result<T, Lemma1Error>;

/// The operator under test: `(q(t − τ(t)), q(t − τ_lo), q(t − τ_hi), δ) ↦ ω(t)`. A planted bug
/// is a different map.
pub type OmegaMap = dyn Fn(f64, f64, f64, f64) -> f64;

/// Lemma 1: `ω = (2/δ) (q(t − τ(t)) − ½ (q(t − τ_lo) + q(t − τ_hi)))`.
pub fn omega_definition(q_tau: f64, q_lo: f64, q_hi: f64, delta: f64) -> f64 {
    (2.0 / delta) * (q_tau - 0.5 * (q_lo + q_hi))
}

/// What to check and with how much effort.
#[derive(Debug, Clone, PartialEq)]
pub struct Lemma1Setup {
    /// The lower delay bound τ_lo (s).
    pub tau_lo: f64,
    /// The upper delay bound τ_hi (s).
    pub tau_hi: f64,
    /// Cell width of (b), dividing `τ_lo`, `τ_hi` and `horizon`.
    pub h: f64,
    /// Inputs live on `[0, horizon]`; outputs are kept on `[0, horizon + τ_hi]`, where they end.
    pub horizon: f64,
    /// The seed of the random inputs and delays.
    pub seed: u64,
    /// Random band-limited inputs and random delay patterns sampled in (b).
    pub random_inputs: usize,
    /// Random delay patterns sampled in (b).
    pub random_delays: usize,
    /// Rounds of the alternating worst-case search (delays ↔ top singular vector).
    pub search_rounds: usize,
    /// Times t at which (a) compares the two forms, per input and delay.
    pub integral_times: usize,
    /// Horizons (in multiples of δ) of the gap scaling.
    pub gap_multiples: Vec<usize>,
}

impl Lemma1Setup {
    /// Example 1's bounds `[120, 180]` s; the quick profile uses coarser cells and fewer samples.
    pub fn for_profile(profile: Profile) -> Self {
        Self {
            tau_lo: 120.0,
            tau_hi: 180.0,
            h: profile.pick(4.0, 2.0),
            horizon: profile.pick(480.0, 1200.0),
            seed: 1,
            random_inputs: profile.pick(4, 16),
            random_delays: profile.pick(3, 6),
            search_rounds: 3,
            gap_multiples: profile.pick(vec![2, 4, 8], vec![2, 4, 8, 16]),
            integral_times: profile.pick(40, 200),
        }
    }

    /// The width of the delay interval δ = τ_hi − τ_lo (s).
    pub fn delta(&self) -> f64 {
        self.tau_hi - self.tau_lo
    }

    fn validate(&self) -> Result<()> {
        let (lo, hi) = (self.tau_lo, self.tau_hi);
        if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo) {
            return Err(Lemma1Error::Bounds { lo, hi });
        }
        for (what, value) in [("h", self.h), ("horizon", self.horizon)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(Lemma1Error::NotPositive { what, value });
            }
        }
        for (what, got, min) in [("search_rounds", self.search_rounds, 1), ("integral_times", self.integral_times, 1)] {
            if got < min {
                return Err(Lemma1Error::TooFew { what, min, got });
            }
        }
        Ok(())
    }

    /// The grid of (b): `τ_lo = L h`, `τ_hi = U h`, horizon `n h`.
    pub fn grid(&self) -> Result<Grid> {
        self.validate()?;
        let steps = |x: f64| {
            let r = (x / self.h).round();
            ((x / self.h - r).abs() < 1e-9).then_some(r as usize)
        };
        match (steps(self.tau_lo), steps(self.tau_hi), steps(self.horizon)) {
            (Some(lo), Some(hi), Some(cells)) if cells > 0 && hi > lo => Ok(Grid { h: self.h, lo, hi, cells }),
            _ => Err(Lemma1Error::Misaligned { h: self.h, lo: self.tau_lo, hi: self.tau_hi, horizon: self.horizon }),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// (a) integral form against the definition

/// A test input `y_d` on `[0, until]` (zero elsewhere) with its exact antiderivative `q`,
/// `q(t) = 0` for `t ≤ 0`.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// `y_d = Σ a cos(2π f t + φ)` over the tones `(a, f, φ)`.
    BandLimited {
        /// The tones `(a, f [Hz], φ [rad])`.
        tones: Vec<(f64, f64, f64)>,
        /// The end of the input's support (s).
        until: f64,
    },
    /// `q = sin(2π (f0 t + (f1 − f0) t² / (2 until)))`, frequency sweeping f0 → f1.
    Chirp {
        /// The start frequency (Hz).
        f0: f64,
        /// The end frequency, reached at `until` (Hz).
        f1: f64,
        /// The end of the input's support (s).
        until: f64,
    },
    /// `y_d = 1` on `[start, until]`.
    Step {
        /// Where the step starts (s).
        start: f64,
        /// Where it ends (s).
        until: f64,
    },
}

impl Input {
    /// Tones of total amplitude 1, frequencies uniform in `(0, f_max)`, seeded.
    pub fn random_band_limited(seed: u64, tones: usize, f_max: f64, until: f64) -> Self {
        let mut rng = seeded(seed, 0x6c31_696e);
        let raw: Vec<(f64, f64, f64)> = (0..tones)
            .map(|_| (rng.gen_range(-1.0..1.0), rng.gen_range(0.0..f_max), rng.gen_range(0.0..2.0 * PI)))
            .collect();
        let total: f64 = raw.iter().map(|t| t.0.abs()).sum();
        Self::BandLimited { tones: raw.into_iter().map(|(a, f, p)| (a / total, f, p)).collect(), until }
    }

    /// A short description of the input, for tables and counterexamples.
    pub fn label(&self) -> String {
        match self {
            Self::BandLimited { tones, .. } => format!("band-limited ({} tones)", tones.len()),
            Self::Chirp { f0, f1, .. } => format!("chirp {} → {} Hz", sig(*f0, 3), sig(*f1, 3)),
            Self::Step { start, until } => format!("step on [{start}, {until}] s"),
        }
    }

    fn until(&self) -> f64 {
        match self {
            Self::BandLimited { until, .. } | Self::Chirp { until, .. } | Self::Step { until, .. } => *until,
        }
    }

    fn chirp_phase(f0: f64, f1: f64, until: f64, t: f64) -> (f64, f64) {
        let phase = 2.0 * PI * (f0 * t + (f1 - f0) * t * t / (2.0 * until));
        let rate = 2.0 * PI * (f0 + (f1 - f0) * t / until);
        (phase, rate)
    }

    /// `q(t) = ∫_0^t y_d`.
    pub fn q(&self, t: f64) -> f64 {
        let s = t.clamp(0.0, self.until());
        match self {
            Self::BandLimited { tones, .. } => {
                tones.iter().map(|(a, f, p)| a * ((2.0 * PI * f * s + p).sin() - p.sin()) / (2.0 * PI * f)).sum()
            }
            Self::Chirp { f0, f1, until } => Self::chirp_phase(*f0, *f1, *until, s).0.sin(),
            Self::Step { start, .. } => (s - start).max(0.0),
        }
    }

    /// `y_d(t) = q̇(t)`.
    pub fn y(&self, t: f64) -> f64 {
        if t < 0.0 || t > self.until() {
            return 0.0;
        }
        match self {
            Self::BandLimited { tones, .. } => tones.iter().map(|(a, f, p)| a * (2.0 * PI * f * t + p).cos()).sum(),
            Self::Chirp { f0, f1, until } => {
                let (phase, rate) = Self::chirp_phase(*f0, *f1, *until, t);
                rate * phase.cos()
            }
            Self::Step { start, .. } => f64::from(u8::from(t >= *start)),
        }
    }

    /// Where `y_d` jumps: the quadrature splits there.
    fn breaks(&self) -> Vec<f64> {
        match self {
            Self::Step { start, until } => vec![*start, *until],
            _ => vec![0.0, self.until()],
        }
    }

    /// Cell averages `(q((k+1)h) − q(kh))/h`: the piecewise-constant input of (b).
    pub fn cell_averages(&self, grid: &Grid) -> Vec<f64> {
        (0..grid.cells).map(|k| (self.q((k + 1) as f64 * grid.h) - self.q(k as f64 * grid.h)) / grid.h).collect()
    }
}

/// A delay function `τ(t) ∈ [τ_lo, τ_hi]` for (a).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DelayFunction {
    /// A fresh uniform value at every t (arbitrarily fast).
    Random {
        /// The seed of the uniform values.
        seed: u64,
    },
    /// `τ_hi` for `half_period`, then `τ_lo`.
    Square {
        /// The time spent at each bound (s).
        half_period: f64,
    },
    /// The τ of a 513-point grid on `[τ_lo, τ_hi]` that maximises `|ω(t)|`.
    WorstCase,
}

impl DelayFunction {
    /// A short description of the delay function, for tables and counterexamples.
    pub fn label(&self) -> String {
        match self {
            Self::Random { seed } => format!("random (seed {seed})"),
            Self::Square { half_period } => format!("square wave, half period {half_period} s"),
            Self::WorstCase => "worst case |ω(t)|".into(),
        }
    }

    fn tau(&self, input: &Input, lo: f64, hi: f64, t: f64) -> f64 {
        match self {
            Self::Random { seed } => lo + (hi - lo) * unit_hash(*seed, 0, t.to_bits()),
            Self::Square { half_period } => {
                if (t / half_period).floor() as i64 % 2 == 0 {
                    hi
                } else {
                    lo
                }
            }
            Self::WorstCase => (0..=512)
                .map(|s| lo + (hi - lo) * s as f64 / 512.0)
                .max_by(|a, b| {
                    let w =
                        |tau: f64| omega_definition(input.q(t - tau), input.q(t - lo), input.q(t - hi), hi - lo).abs();
                    w(*a).total_cmp(&w(*b))
                })
                .unwrap_or(lo),
        }
    }
}

/// 5-point Gauss–Legendre nodes and weights on [−1, 1].
const GAUSS_5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// `∫_a^b f` by composite 5-point Gauss–Legendre on panels no wider than `panel`.
fn gauss_legendre(f: &dyn Fn(f64) -> f64, a: f64, b: f64, panel: f64) -> f64 {
    let panels = ((b - a) / panel).ceil().max(1.0) as usize;
    let w = (b - a) / panels as f64;
    (0..panels)
        .map(|p| {
            let mid = a + (p as f64 + 0.5) * w;
            GAUSS_5.iter().map(|(x, wt)| wt * f(mid + 0.5 * w * x)).sum::<f64>() * 0.5 * w
        })
        .sum()
}

/// The integral form `(1/δ) ∫_{−τ_hi}^{−τ_lo} κ(θ) y_d(t + θ) dθ`, by quadrature over
/// `s = t + θ`, split at κ's jump `s = t − τ(t)` and at the input's jumps.
pub fn integral_form(input: &Input, t: f64, tau: f64, lo: f64, hi: f64) -> f64 {
    let (a, b) = (t - hi, t - lo);
    let mut cuts = vec![a, t - tau, b];
    cuts.extend(input.breaks().into_iter().filter(|s| *s > a && *s < b));
    cuts.sort_by(f64::total_cmp);
    let kink = t - tau;
    let panel = (hi - lo) / 64.0;
    let integral: f64 = cuts
        .windows(2)
        .map(|w| {
            let kappa = if w[1] <= kink { 1.0 } else { -1.0 };
            kappa * gauss_legendre(&|s| input.y(s), w[0], w[1], panel)
        })
        .sum();
    integral / (hi - lo)
}

/// The largest mismatch of (a) and where it occurred.
#[derive(Debug, Clone, PartialEq)]
pub struct IntegralFormCheck {
    /// `max |integral form − ω| / max |y_d|` over all samples.
    pub worst_relative_error: f64,
    /// The input, delay function, t and τ of the worst mismatch.
    pub worst_case: String,
    /// The number of (input, delay, t) samples compared.
    pub samples: usize,
}

/// (a) for every input and delay function at `times` instants spread over `[0, until + τ_hi]`.
pub fn check_integral_form(
    setup: &Lemma1Setup,
    inputs: &[Input],
    delays: &[DelayFunction],
    omega: &OmegaMap,
) -> Result<IntegralFormCheck> {
    setup.validate()?;
    let (lo, hi) = (setup.tau_lo, setup.tau_hi);
    let mut worst = IntegralFormCheck { worst_relative_error: 0.0, worst_case: String::new(), samples: 0 };
    for input in inputs {
        let end = input.until() + hi;
        let y_max = (0..=4000).map(|s| input.y(end * s as f64 / 4000.0).abs()).fold(f64::MIN_POSITIVE, f64::max);
        for delay in delays {
            for s in 0..setup.integral_times {
                // irrational spacing: the samples avoid the grid of the square wave and the cuts
                let t = end * ((s as f64 + 0.5) * 0.618_033_988_749_895).fract();
                let tau = delay.tau(input, lo, hi, t);
                let defined = omega(input.q(t - tau), input.q(t - lo), input.q(t - hi), hi - lo);
                let error = (integral_form(input, t, tau, lo, hi) - defined).abs() / y_max;
                worst.samples += 1;
                if error > worst.worst_relative_error {
                    worst.worst_relative_error = error;
                    worst.worst_case =
                        format!("{}, {}, t = {} s, τ = {} s", input.label(), delay.label(), sig(t, 6), sig(tau, 6));
                }
            }
        }
    }
    Ok(worst)
}

// ---------------------------------------------------------------------------------------------
// (b) exact gains on the grid

/// `τ_lo = lo·h`, `τ_hi = hi·h`, inputs on `cells` cells of width `h`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    h: f64,
    lo: usize,
    hi: usize,
    cells: usize,
}

impl Grid {
    /// Output cells: `ω` vanishes after `horizon + τ_hi`.
    pub fn output_cells(&self) -> usize {
        self.cells + self.hi
    }

    /// Input cells: the input lives on `[0, horizon]`.
    pub fn cells(&self) -> usize {
        self.cells
    }

    fn delta(&self) -> f64 {
        (self.hi - self.lo) as f64 * self.h
    }

    /// `Q_j = q(j h) = h Σ_{k<j} y_k` for `j = 0..=cells`.
    fn antiderivative(&self, y: &[f64]) -> Vec<f64> {
        let mut q = Vec::with_capacity(y.len() + 1);
        q.push(0.0);
        for (k, v) in y.iter().enumerate() {
            q.push(q[k] + self.h * v);
        }
        q
    }

    /// `q(j h)`: zero before the input starts, constant after it ends.
    fn q_at(q: &[f64], j: isize) -> f64 {
        if j <= 0 {
            0.0
        } else {
            q[(j as usize).min(q.len() - 1)]
        }
    }

    /// `ω` at the two ends of output cell m with the delay held at `p` cells: linear in
    /// between, since each delayed argument stays inside one input cell.
    fn cell_ends(&self, q: &[f64], m: usize, p: usize, omega: &OmegaMap) -> (f64, f64) {
        let at = |end: isize| {
            let m = m as isize + end;
            omega(
                Self::q_at(q, m - p as isize),
                Self::q_at(q, m - self.lo as isize),
                Self::q_at(q, m - self.hi as isize),
                self.delta(),
            )
        };
        (at(0), at(1))
    }

    /// `∫_cell ω² = h (a² + ab + b²)/3`, exact for linear ω.
    fn cell_energy(&self, (a, b): (f64, f64)) -> f64 {
        self.h * (a * a + a * b + b * b) / 3.0
    }

    fn check_input(&self, y: &[f64]) -> Result<()> {
        if y.len() == self.cells {
            Ok(())
        } else {
            Err(Lemma1Error::InputLength { expected: self.cells, got: y.len() })
        }
    }

    /// `‖ω‖ / ‖y_d‖` for an input and per-output-cell delays (in cells), both exact.
    pub fn gain(&self, y: &[f64], delays: &[usize], omega: &OmegaMap) -> Result<f64> {
        self.check_input(y)?;
        let q = self.antiderivative(y);
        let out: f64 = delays.iter().enumerate().map(|(m, p)| self.cell_energy(self.cell_ends(&q, m, *p, omega))).sum();
        let input: f64 = self.h * y.iter().map(|v| v * v).sum::<f64>();
        Ok(if input > 0.0 { (out / input).sqrt() } else { 0.0 })
    }

    /// The delays that maximise `‖ω‖` for this input: on each output cell independently, the
    /// `p ∈ [lo, hi]` of largest cell energy (ω on a cell depends only on that cell's delay).
    pub fn worst_delays(&self, y: &[f64], omega: &OmegaMap) -> Result<Vec<usize>> {
        self.check_input(y)?;
        let q = self.antiderivative(y);
        Ok((0..self.output_cells())
            .map(|m| {
                (self.lo..=self.hi)
                    .max_by(|a, b| {
                        let e = |p: usize| self.cell_energy(self.cell_ends(&q, m, p, omega));
                        e(*a).total_cmp(&e(*b))
                    })
                    .unwrap_or(self.lo)
            })
            .collect())
    }

    /// The restricted operator as a matrix: column k is the weighted response to `y = e_k`,
    /// rows `(a/√3 + b √3/6, b/2)` per output cell so that the squared row norm is
    /// `(a² + ab + b²)/3`; its singular values are gains.
    fn matrix(&self, delays: &[usize], omega: &OmegaMap) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(2 * delays.len(), self.cells);
        for k in 0..self.cells {
            let mut unit = vec![0.0; self.cells];
            unit[k] = 1.0;
            let q = self.antiderivative(&unit);
            for (cell, p) in delays.iter().enumerate() {
                let (a, b) = self.cell_ends(&q, cell, *p, omega);
                m[(2 * cell, k)] = a / 3f64.sqrt() + b * 3f64.sqrt() / 6.0;
                m[(2 * cell + 1, k)] = b / 2.0;
            }
        }
        m
    }

    /// Largest singular value of the restricted operator for these delays, with its input
    /// singular vector (from the symmetric eigenproblem of `M'M`).
    pub fn largest_singular_value(&self, delays: &[usize], omega: &OmegaMap) -> (f64, Vec<f64>) {
        let m = self.matrix(delays, omega);
        let eig = SymmetricEigen::new(m.tr_mul(&m));
        let top = eig.eigenvalues.imax();
        (eig.eigenvalues[top].max(0.0).sqrt(), eig.eigenvectors.column(top).iter().copied().collect())
    }
}

/// A delay pattern on the grid, one value (in cells) per output cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GridDelay {
    /// Uniform in `[lo, hi]` cells, switching every `dwell` cells.
    Random {
        /// The seed of the uniform values.
        seed: u64,
        /// Output cells between switches.
        dwell: usize,
    },
    /// `hi` for `half_period` cells, then `lo`.
    Square {
        /// Output cells spent at each bound.
        half_period: usize,
    },
    /// [`Grid::worst_delays`] of the input.
    WorstCase,
}

impl GridDelay {
    /// A short description of the delay pattern, for tables and counterexamples.
    pub fn label(&self) -> String {
        match self {
            Self::Random { seed, dwell } => format!("random (seed {seed}, dwell {dwell} cells)"),
            Self::Square { half_period } => format!("square wave ({half_period} cells)"),
            Self::WorstCase => "worst case for the input".into(),
        }
    }

    /// The delay of each output cell, in cells in `[lo, hi]`, for input `y`; fails only for
    /// [`GridDelay::WorstCase`] with an input of the wrong length.
    pub fn delays(&self, grid: &Grid, y: &[f64], omega: &OmegaMap) -> Result<Vec<usize>> {
        let span = (grid.hi - grid.lo + 1) as f64;
        Ok(match self {
            Self::Random { seed, dwell } => (0..grid.output_cells())
                .map(|m| {
                    grid.lo
                        + ((unit_hash(*seed, 1, (m / (*dwell).max(1)) as u64) * span) as usize).min(grid.hi - grid.lo)
                })
                .collect(),
            Self::Square { half_period } => (0..grid.output_cells())
                .map(|m| if (m / (*half_period).max(1)) % 2 == 0 { grid.hi } else { grid.lo })
                .collect(),
            Self::WorstCase => grid.worst_delays(y, omega)?,
        })
    }
}

/// One gain found in (b).
#[derive(Debug, Clone, PartialEq)]
pub struct GainSample {
    /// The input, described.
    pub input: String,
    /// The delay pattern, described.
    pub delay: String,
    /// The L2 gain ‖ω‖/‖y_d‖ found (Lemma 1 says ≤ 1).
    pub gain: f64,
}

/// The gains of every input under every delay pattern.
pub fn sampled_gains(grid: &Grid, inputs: &[Input], delays: &[GridDelay], omega: &OmegaMap) -> Result<Vec<GainSample>> {
    let mut out = Vec::new();
    for input in inputs {
        let y = input.cell_averages(grid);
        for delay in delays {
            let taus = delay.delays(grid, &y, omega)?;
            out.push(GainSample { input: input.label(), delay: delay.label(), gain: grid.gain(&y, &taus, omega)? });
        }
    }
    Ok(out)
}

/// Largest singular value of the restricted operator for each delay pattern (built from a
/// constant input for [`GridDelay::WorstCase`]); of the random patterns only the first two.
pub fn singular_values(grid: &Grid, delays: &[GridDelay], omega: &OmegaMap) -> Result<Vec<GainSample>> {
    let constant = vec![1.0; grid.cells];
    let random_kept = delays.iter().filter(|d| matches!(d, GridDelay::Random { .. })).take(2).count();
    let mut random_seen = 0;
    delays
        .iter()
        .filter(|d| {
            let random = matches!(d, GridDelay::Random { .. });
            random_seen += usize::from(random);
            !random || random_seen <= random_kept
        })
        .map(|d| {
            let taus = d.delays(grid, &constant, omega)?;
            Ok(GainSample {
                input: "top singular vector".into(),
                delay: d.label(),
                gain: grid.largest_singular_value(&taus, omega).0,
            })
        })
        .collect()
}

/// The alternating worst-case search: from a constant input, repeat (worst delays for the input;
/// top singular vector for those delays). Both steps can only raise the gain. Returns the gain
/// after each round.
pub fn worst_case_search(grid: &Grid, rounds: usize, omega: &OmegaMap) -> Result<Vec<f64>> {
    let mut taus = grid.worst_delays(&vec![1.0; grid.cells], omega)?;
    let mut gains = Vec::with_capacity(rounds);
    for _ in 0..rounds {
        let (_, v) = grid.largest_singular_value(&taus, omega);
        taus = grid.worst_delays(&v, omega)?;
        gains.push(grid.gain(&v, &taus, omega)?);
    }
    Ok(gains)
}

/// `(T/δ, 1 − σ_max)` for the worst delays of a constant input (`τ = τ_lo` throughout) at
/// horizons `T` of `multiples` δ: how fast the gain approaches the bound as the horizon grows.
pub fn gap_scaling(setup: &Lemma1Setup, multiples: &[usize], omega: &OmegaMap) -> Result<Vec<(f64, f64)>> {
    multiples
        .iter()
        .map(|m| {
            let horizon = *m as f64 * setup.delta();
            let grid = Lemma1Setup { horizon, ..setup.clone() }.grid()?;
            let taus = grid.worst_delays(&vec![1.0; grid.cells], omega)?;
            Ok((horizon / setup.delta(), 1.0 - grid.largest_singular_value(&taus, omega).0))
        })
        .collect()
}

/// The exponent p of `gap ≈ c (T/δ)^(−p)`, least squares in log–log; `None` if a gap is not
/// positive or fewer than two points.
pub fn gap_exponent(points: &[(f64, f64)]) -> Option<f64> {
    if points.len() < 2 || points.iter().any(|(_, g)| *g <= 0.0) {
        return None;
    }
    let logs: Vec<(f64, f64)> = points.iter().map(|(x, g)| (x.ln(), g.ln())).collect();
    let m = logs.len() as f64;
    let (mx, my) = (logs.iter().map(|p| p.0).sum::<f64>() / m, logs.iter().map(|p| p.1).sum::<f64>() / m);
    let sxy: f64 = logs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = logs.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    Some(-sxy / sxx)
}

// ---------------------------------------------------------------------------------------------
// the checker

/// The inputs of (a) and (b): random band-limited (up to 4 cycles per δ), two chirps, two steps.
pub fn test_inputs(setup: &Lemma1Setup) -> Vec<Input> {
    let (t, delta) = (setup.horizon, setup.delta());
    let mut inputs: Vec<Input> = (0..setup.random_inputs)
        .map(|r| Input::random_band_limited(setup.seed + r as u64, 6, 4.0 / delta, t))
        .collect();
    inputs.push(Input::Chirp { f0: 0.0, f1: 4.0 / delta, until: t });
    inputs.push(Input::Chirp { f0: 0.05 / delta, f1: 0.5 / delta, until: t });
    inputs.push(Input::Step { start: 0.0, until: t });
    inputs.push(Input::Step { start: 0.25 * t, until: 0.5 * t });
    inputs
}

fn grid_delays(setup: &Lemma1Setup, grid: &Grid) -> Vec<GridDelay> {
    let span = grid.hi - grid.lo;
    let mut delays: Vec<GridDelay> =
        (0..setup.random_delays).map(|r| GridDelay::Random { seed: setup.seed + r as u64, dwell: 1 + r % 3 }).collect();
    delays.push(GridDelay::Square { half_period: 1 });
    delays.push(GridDelay::Square { half_period: span / 2 });
    delays.push(GridDelay::WorstCase);
    delays
}

fn delay_functions(setup: &Lemma1Setup) -> Vec<DelayFunction> {
    vec![
        DelayFunction::Random { seed: setup.seed },
        DelayFunction::Square { half_period: setup.delta() / 7.0 },
        DelayFunction::WorstCase,
    ]
}

/// Everything (a) and (b) found, for a given ω map.
#[derive(Debug, Clone, PartialEq)]
pub struct Lemma1Findings {
    /// (a): the integral form against the definition.
    pub integral: IntegralFormCheck,
    /// (b): the gain of every sampled input under every delay pattern.
    pub samples: Vec<GainSample>,
    /// (b): the largest singular value for each delay pattern.
    pub singular: Vec<GainSample>,
    /// (b): the gain after each round of the alternating worst-case search.
    pub search: Vec<f64>,
    /// `(T/δ, 1 − σ_max)` of [`gap_scaling`].
    pub gaps: Vec<(f64, f64)>,
}

impl Lemma1Findings {
    /// The largest gain of all samples, singular values and search rounds.
    pub fn largest_gain(&self) -> GainSample {
        let search = self.search.iter().copied().fold(0.0, f64::max);
        let from_search =
            GainSample { input: "alternating search".into(), delay: "worst case for the input".into(), gain: search };
        self.samples.iter().chain(&self.singular).cloned().chain([from_search]).fold(
            GainSample { input: String::new(), delay: String::new(), gain: f64::NEG_INFINITY },
            |a, b| if b.gain > a.gain { b } else { a },
        )
    }
}

/// Runs (a) and (b) on `omega` (the definition, or a planted bug).
pub fn investigate(setup: &Lemma1Setup, omega: &OmegaMap) -> Result<Lemma1Findings> {
    let grid = setup.grid()?;
    let inputs = test_inputs(setup);
    let delays = grid_delays(setup, &grid);
    Ok(Lemma1Findings {
        integral: check_integral_form(setup, &inputs, &delay_functions(setup), omega)?,
        samples: sampled_gains(&grid, &inputs, &delays, omega)?,
        singular: singular_values(&grid, &delays, omega)?,
        search: worst_case_search(&grid, setup.search_rounds, omega)?,
        gaps: gap_scaling(setup, &setup.gap_multiples, omega)?,
    })
}

fn setup_parameters(setup: &Lemma1Setup) -> BTreeMap<String, String> {
    [
        ("τ_lo", setup.tau_lo.to_string()),
        ("τ_hi", setup.tau_hi.to_string()),
        ("h", setup.h.to_string()),
        ("horizon", setup.horizon.to_string()),
        ("seed", setup.seed.to_string()),
        ("random_inputs", setup.random_inputs.to_string()),
        ("random_delays", setup.random_delays.to_string()),
        ("search_rounds", setup.search_rounds.to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

/// The verdict, decided once ([`Tally`]): refuted if (a) mismatches or any gain exceeds 1
/// beyond the tolerances; inconclusive if a mismatch or a gain could not be computed (not
/// finite); verified otherwise.
pub fn verdict(setup: &Lemma1Setup, findings: &Lemma1Findings) -> Verdict {
    let mut t = Tally::new();
    let integral = &findings.integral;
    if integral.worst_relative_error > INTEGRAL_TOLERANCE {
        let mut parameters = setup_parameters(setup);
        parameters.insert("case".into(), integral.worst_case.clone());
        let description = format!(
            "the integral form and the definition of ω differ by {} max|y_d| at {}",
            sig(integral.worst_relative_error, 3),
            integral.worst_case
        );
        t.refute(Counterexample { description, parameters, ..Default::default() });
    }
    let top = findings.largest_gain();
    if top.gain > 1.0 + GAIN_TOLERANCE {
        let mut parameters = setup_parameters(setup);
        parameters.insert("input".into(), top.input.clone());
        parameters.insert("delay".into(), top.delay.clone());
        parameters.insert("gain".into(), sig(top.gain, 12));
        let description = format!("‖ω‖/‖y_d‖ = {} > 1 for {} under {}", sig(top.gain, 6), top.input, top.delay);
        t.refute(Counterexample { description, parameters, ..Default::default() });
    }
    t.doubt_if(!integral.worst_relative_error.is_finite(), || {
        format!("the integral form could not be compared with the definition (error {})", integral.worst_relative_error)
    });
    let unmeasured: Vec<String> = findings
        .samples
        .iter()
        .chain(&findings.singular)
        .filter(|s| !s.gain.is_finite())
        .map(|s| format!("{} under {}", s.input, s.delay))
        .chain(findings.search.iter().filter(|g| !g.is_finite()).map(|_| "a round of the alternating search".into()))
        .collect();
    t.doubt_if(!unmeasured.is_empty(), || format!("gains that are not finite: {}", unmeasured.join("; ")));
    t.decide()
}

fn gains_table(findings: &Lemma1Findings) -> Table {
    let mut rows: BTreeMap<String, f64> = BTreeMap::new();
    for s in findings.samples.iter().chain(&findings.singular) {
        let family = s.input.split(" (").next().unwrap_or(&s.input).to_string();
        let delay = s.delay.split(" (").next().unwrap_or(&s.delay).to_string();
        let e = rows.entry(format!("{family}|{delay}")).or_insert(f64::NEG_INFINITY);
        *e = e.max(s.gain);
    }
    Table {
        caption: "Largest L2 gain ‖ω‖/‖y_d‖ per input family and delay family".into(),
        header: vec!["input".into(), "delay".into(), "largest gain".into()],
        rows: rows
            .into_iter()
            .map(|(k, g)| {
                let (a, b) = k.split_once('|').unwrap_or((&k, ""));
                vec![a.to_string(), b.to_string(), sig(g, 6)]
            })
            .collect(),
    }
}

/// Lemma 1 with the paper's definition of ω.
pub fn check(profile: Profile) -> ClaimReport {
    check_with(&Lemma1Setup::for_profile(profile), &omega_definition)
}

/// Lemma 1 for an explicit setup and ω map (tests plant bugs through `omega`).
pub fn check_with(setup: &Lemma1Setup, omega: &OmegaMap) -> ClaimReport {
    let mut report = ClaimReport::new(
        "lemma1",
        "Lemma 1",
        "For y_d = q' and any delay τ(t) in [τ_lo, τ_hi], ω = (2/δ)(q(t − τ(t)) − (q(t − τ_lo) + q(t − τ_hi))/2) \
         equals (1/δ) ∫_{−τ_hi}^{−τ_lo} κ(θ) y_d(t + θ) dθ, and the operator y_d ↦ ω has L2 gain ≤ 1.",
    );
    report.method = format!(
        "(a) integral form by composite 5-point Gauss-Legendre (panels ≤ δ/64, split at κ's jump and the input's jumps) \
         against the definition from the exact antiderivative, tolerance {INTEGRAL_TOLERANCE:e} max|y_d|. (b) exact L2 gains of \
         Δ_d restricted to inputs constant on cells of width h and delays that are multiples of h held per cell: ω is then \
         linear on each cell and ∫ω² = h(a² + ab + b²)/3 is exact, so the discretisation error is zero and the \
         restricted operator's norm must be ≤ 1; tolerance {GAIN_TOLERANCE:e} for rounding. Inputs: random band-limited (up to 4 \
         cycles per δ), chirps, steps; delays: random (dwell 1-3 cells), square waves, and per cell the maximiser of ∫ω² \
         (the extremum of q over the window, where y_d changes sign); largest singular values of the restricted operator; an \
         alternating search (worst delays for the input, top singular vector for the delays)."
    );
    report.commands = vec![Command::test("pfc-verify", "lemma1::"), Command::pfc(["report", "--only", "lemma1"])];
    let findings = match investigate(setup, omega) {
        Ok(f) => f,
        Err(e) => {
            report.verdict = Verdict::Inconclusive { why: e.to_string() };
            return report;
        }
    };
    fill(&mut report, setup, &findings);
    report.verdict = verdict(setup, &findings);
    report
}

fn fill(report: &mut ClaimReport, setup: &Lemma1Setup, findings: &Lemma1Findings) {
    let top = findings.largest_gain();
    report.key_number = format!("largest L2 gain found {} (1 − gain = {})", sig(top.gain, 6), sig(1.0 - top.gain, 3));
    report.findings = crate::Findings::Lemma1 { largest_gain: top.gain };
    report.show_real("largest L2 gain ‖ω‖/‖y_d‖ found", top.gain, "");
    report.show_real("1 − largest gain", 1.0 - top.gain, "");
    if let Some(last) = findings.search.last() {
        report.show_real("gain after the last round of the alternating search", *last, "");
    }
    report.show_real("largest |integral form − definition| / max|y_d|", findings.integral.worst_relative_error, "");
    report.show_count("(input, delay, t) samples of the integral form", findings.integral.samples);
    report.show_count("gains computed", findings.samples.len() + findings.singular.len());
    report.show_real("horizon T/δ", setup.horizon / setup.delta(), "");
    if let Some(p) = gap_exponent(&findings.gaps) {
        report.show_real("exponent p of 1 − σ_max ≈ c (T/δ)^(−p)", p, "");
    }
    report.tables.push(gains_table(findings));
    // the quantities below carry the claim; the families' table is bulk data (CSV)
    report.shown_table = None;
    report.figures.push(Figure {
        file: "lemma1-search.svg".into(),
        title: "Lemma 1: distance of the alternating worst-case search's gain below the bound 1".into(),
        x_label: "round".into(),
        y_label: "1 − ‖ω‖/‖y_d‖".into(),
        log_y: true,
        kind: FigureKind::Lines,
        series: vec![(
            "1 − gain".into(),
            findings.search.iter().enumerate().map(|(r, g)| ((r + 1) as f64, 1.0 - *g)).collect(),
        )],
    });
    report.figures.push(Figure {
        file: "lemma1-gap.svg".into(),
        title: "Lemma 1: 1 − largest singular value vs horizon (τ = τ_lo, the worst delay of a constant input)".into(),
        x_label: "horizon / δ".into(),
        y_label: "1 − σ_max".into(),
        log_y: true,
        kind: FigureKind::Lines,
        series: vec![("1 − σ_max".into(), findings.gaps.clone())],
    });
    report.notes.push(format!(
        "The largest gain comes from {} under {}. A constant input with τ = τ_lo gives ω = y_d away from the ends, so \
         the bound 1 is the supremum, approached as the horizon T grows but not attained: 1 − σ_max falls like (T/δ)^(−p) \
         with p = {} fitted over T/δ = {}. Here the search horizon is T/δ = {}.",
        top.input,
        top.delay,
        gap_exponent(&findings.gaps).map_or("(no fit)".into(), |p| sig(p, 3)),
        findings.gaps.iter().map(|g| g.0.to_string()).collect::<Vec<_>>().join(", "),
        sig(setup.horizon / setup.delta(), 3)
    ));
    report.notes.push(
        "Vector signals (the paper's 2-D ω_ji) need no separate check: for every fixed delay function the operator on ℝ² \
         is Δ_d ⊗ I_2, whose norm is that of Δ_d, so the supremum over delays is the same."
            .into(),
    );
}
