//! A replayable run of an obstruction: the start at rest that excites its root (the y₀ of
//! Theorem U's proof, docs/limits.md §3), the linear prediction of when J leaves the envelope
//! `e^{−2βt}J(0)`, and a scenario file with its delay CSV that `pfc simulate` replays.

use crate::limits::obstruction::{Obstruction, ObstructionPattern};
use crate::linear::eigen::{null_vector, refine};
use crate::linear::error::{LinearError, Result};
use crate::linear::model::{LinearisedLoop, PairDelays};
use crate::linear::scalar::ExpSum;
use nalgebra::{Complex, DMatrix, DVector};
use pfc_models::scenario::{
    ControllerSpec, DelaySpec, FormationSpec, FramesSpec, HistoryKind, InitialSpec, ReplayFile, ScenarioFile,
    SimulationSpec,
};
use pfc_models::{DelayBounds, DelayPattern, Formation, PerpConvention, ReplayTable};
use serde::Serialize;

/// The start and the linear prediction of a refuting run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExcitingStart {
    /// `x_k = q_k(0) − c_k` (m), global frame, scaled to `size` in the largest entry.
    pub offsets: Vec<[f64; 2]>,
    /// The slow mode's share of J in the linear prediction: J's slow part starts at about
    /// `ratio × J(0)`.
    pub ratio: f64,
    /// When the slow part, decaying at `2 Re s*`, rises above `e^{−2βt} J(0)` (s):
    /// `ln(1/ratio) / (2(β + Re s*))`.
    pub violation_time: f64,
}

impl ExcitingStart {
    /// Whether a run shows the violation within `max_duration` with J still far above
    /// rounding: `t ≤ max_duration` and `e^{−2βt} ≥ 1e-12` (J then is at least 1e-12 J(0)).
    pub fn visible(&self, beta: f64, max_duration: f64) -> bool {
        self.violation_time <= max_duration && 2.0 * beta * self.violation_time <= 12.0 * std::f64::consts::LN_10
    }
}

/// The start at rest that excites the obstruction's root, of size `size` (m), for rate β.
pub fn exciting_start(formation: &Formation, obstruction: &Obstruction, beta: f64, size: f64) -> Result<ExcitingStart> {
    let root = obstruction.root();
    let s = Complex::new(root.re, root.im);
    let (offsets, ratio) = match &obstruction.pattern {
        ObstructionPattern::Equal { tau } => shape_start(formation, obstruction, *tau, s),
        ObstructionPattern::PerPair { taus } => leak_start(formation, obstruction, taus, s)?,
    };
    let largest = offsets.iter().flat_map(|p| p.iter()).fold(0.0_f64, |m, v| m.max(v.abs()));
    let scale = if largest > 0.0 { size / largest } else { 0.0 };
    let offsets = offsets.iter().map(|p| [p[0] * scale, p[1] * scale]).collect();
    let rate = beta + root.re;
    let violation_time = if ratio >= 1.0 { 0.0 } else { (1.0 / ratio).ln() / (2.0 * rate) };
    Ok(ExcitingStart { offsets, ratio, violation_time })
}

/// Proposition S: the radial scaling `x_k = c̃_k` is a shape vector, and the shape part has
/// `W(s) = (1/s)(1 − a/f(s))w₀`, so the root's coefficient is `−a w₀/(s* f′(s*))`.
fn shape_start(formation: &Formation, o: &Obstruction, tau: f64, s: Complex<f64>) -> (Vec<[f64; 2]>, f64) {
    let n = formation.n();
    let mean = formation.points().iter().sum::<pfc_models::Vec2>() / n as f64;
    let offsets = formation.points().iter().map(|c| [c.x - mean.x, c.y - mean.y]).collect();
    let a = n as f64 * o.gain;
    let h = ExpSum::shape(tau, o.tau_lo, o.tau_hi);
    let df = Complex::new(1.0, 0.0) + h.derivative(s) * a;
    let coefficient = (a / (s * df)).norm();
    (offsets, pair_factor(s) * coefficient * coefficient)
}

/// A complex pair puts `2|c|` into the real solution (its peak); a real root `|c|`.
fn pair_factor(s: Complex<f64>) -> f64 {
    if s.im.abs() > 1e-12 * s.norm() {
        4.0
    } else {
        1.0
    }
}

/// Proposition L: `y₀ = Re conj(Δ̂(0)ᵀw)` (or its imaginary part) excites the root, whose
/// coefficient in (L8) is `−v (wᵀΔ̂(0)y₀)/(s* wᵀΔ̂′(s*)v)`.
fn leak_start(formation: &Formation, o: &Obstruction, taus: &[f64], s: Complex<f64>) -> Result<(Vec<[f64; 2]>, f64)> {
    let bounds = DelayBounds::new(o.tau_lo, o.tau_hi)?;
    let loop_ = LinearisedLoop::new(formation, o.gain, bounds, PairDelays::new(formation.n(), taus.to_vec())?)?;
    let not_found = || LinearError::Parameter { what: "obstruction", why: "its root no longer refines".into() };
    let (s, v, _) = refine(&loop_, s).ok_or_else(not_found)?;
    let w = null_vector(&loop_.relative(s).transpose()).ok_or_else(not_found)?;
    let d0 = loop_.relative(Complex::new(0.0, 0.0));
    let z = d0.transpose() * &w;
    let re: DVector<f64> = z.map(|c| c.re);
    let im: DVector<f64> = z.map(|c| c.im);
    let y0 = if re.norm() >= im.norm() { re } else { im };
    let y0c: DVector<Complex<f64>> = y0.map(|x| Complex::new(x, 0.0));
    let drive = (w.transpose() * &d0 * &y0c)[0];
    let slope = (w.transpose() * loop_.relative_derivative(s) * &v)[0];
    let coefficient = &v * (-drive / (s * slope));
    let ratio = pair_factor(s) * shape_norm(&loop_, &coefficient).powi(2) / shape_norm(&loop_, &y0c).powi(2);
    let offsets =
        (0..formation.n()).map(|k| if k == 0 { [0.0, 0.0] } else { [y0[2 * k - 2], y0[2 * k - 1]] }).collect();
    Ok((offsets, ratio))
}

/// `‖P x‖` for the relative vector y (x_1 = 0, x_i = y_i, centred, rotation removed).
fn shape_norm(loop_: &LinearisedLoop, y: &DVector<Complex<f64>>) -> f64 {
    crate::linear::eigen::shape_fraction(loop_, y) * centred_norm(loop_.n(), y)
}

fn centred_norm(n: usize, y: &DVector<Complex<f64>>) -> f64 {
    let mut x = DMatrix::zeros(2, n);
    for k in 1..n {
        x[(0, k)] = y[2 * k - 2];
        x[(1, k)] = y[2 * k - 1];
    }
    let mean = x.column_mean();
    (0..n).map(|k| (x.column(k) - &mean).norm_squared()).sum::<f64>().sqrt()
}

/// A scenario file and its delay CSV that replay an obstruction from its exciting start.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RefutingRun {
    /// The scenario (TOML via [`ScenarioFile::to_toml`]).
    pub scenario: ScenarioFile,
    /// The delay CSV's file name, beside the scenario.
    pub replay_file: String,
    /// The delay CSV (`t,tau_2_1,…`, one row: the constant delays).
    pub replay_csv: String,
    /// The start and the prediction.
    pub start: ExcitingStart,
}

/// The replay of `obstruction` for rate β named `name`: the formation as points, identity
/// frames, the start at rest `c + x₀` (x₀ of `size` m), the predictor bounds of the
/// obstruction, and a duration long enough to see the violation (the linear prediction × 1.25
/// plus two τ_hi, on a grid of `dt`, at most `max_duration`).
pub fn refuting_run(
    formation: &Formation,
    obstruction: &Obstruction,
    beta: f64,
    name: &str,
    size: f64,
    max_duration: f64,
) -> Result<RefutingRun> {
    let start = exciting_start(formation, obstruction, beta, size)?;
    let n = formation.n();
    let dt = step(n as f64 * obstruction.gain);
    let wanted = 1.25 * start.violation_time + 2.0 * obstruction.tau_hi + 200.0;
    let duration = (wanted.min(max_duration) / dt).ceil() * dt;
    let initial: Vec<[f64; 2]> =
        formation.points().iter().zip(&start.offsets).map(|(c, x)| [c.x + x[0], c.y + x[1]]).collect();
    let labels = formation.pairs().delay_labels();
    let taus = obstruction.pattern.taus(n);
    let table = ReplayTable::from_csv(&csv_of(&labels, &taus), n * (n - 1))?;
    let replay_file = format!("{name}.delays.csv");
    let scenario = ScenarioFile {
        name: Some(name.to_string()),
        description: Some(format!(
            "an obstruction of docs/limits.md: K = {}, delays in [{}, {}] s, root {:.6e} {:+.6e}i; J leaves e^(-2 beta t) J(0), beta = {beta}, after about {:.0} s",
            obstruction.gain,
            obstruction.tau_lo,
            obstruction.tau_hi,
            obstruction.root().re,
            obstruction.root().im,
            start.violation_time
        )),
        formation: FormationSpec::Points { points: formation.points().iter().map(|p| [p.x, p.y]).collect() },
        frames: FramesSpec::Identity {},
        initial: InitialSpec::Points { points: initial },
        controller: ControllerSpec {
            gain: obstruction.gain,
            gamma: 1.0,
            convention: PerpConvention::Corrected,
            tau_lo: None,
            tau_hi: None,
        },
        delay: DelaySpec {
            lo: obstruction.tau_lo,
            hi: obstruction.tau_hi,
            pattern: DelayPattern::Replay(ReplayFile { file: replay_file.clone() }),
        },
        simulation: SimulationSpec {
            duration,
            dt,
            history: HistoryKind::Rest,
            velocities: None,
            output_every: ((duration / dt) / 2000.0).ceil().max(1.0) as usize,
        },
    };
    Ok(RefutingRun { scenario, replay_file, replay_csv: table.to_csv(&labels), start })
}

/// The simulation step: 1 % of the loop's time constant 1/a, at most 0.5 s, a power of two.
fn step(a: f64) -> f64 {
    let wanted = (0.01 / a).min(0.5);
    2f64.powi(wanted.log2().floor() as i32)
}

fn csv_of(labels: &[String], taus: &[f64]) -> String {
    let mut text = String::from("t");
    for l in labels {
        text += &format!(",{l}");
    }
    text += "\n0";
    for t in taus {
        text += &format!(",{t}");
    }
    text + "\n"
}
