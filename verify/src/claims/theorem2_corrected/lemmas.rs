//! Theorem 2′'s lemmas checked on their own: the weighted gain of Lemma 1's operator (T′3)
//! against g_ω(β), and Lemma 2′'s ρ bound on the committed Lemma-2 counterexample.

use crate::error::Result;
use crate::evidence::envelope::assumption_and_rho;
use crate::evidence::replay::rerun;
use crate::verdict::{Counterexample, Tally};
use pfc_analysis::gains::omega_gain;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A delay as a function of the cell index (and a random source).
type DelayLaw = Box<dyn Fn(usize, &mut ChaCha8Rng) -> f64>;

/// The weighted gain of Lemma 1's operator (T′3) on a fine grid: inputs constant, random
/// piecewise constant and a chirp; delays constant at either bound, random and a one-cell
/// square wave. Returns `(largest ratio / g_ω, ratio at τ ≡ τ_lo for the constant input / g_ω)`.
pub fn weighted_lemma1(beta: f64, lo: f64, hi: f64, seed: u64) -> (f64, f64) {
    let delta = hi - lo;
    let h = delta / 200.0;
    let cells = ((20.0 * delta + hi) / h).round() as usize;
    let g = omega_gain(beta, lo, hi);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let inputs: Vec<Vec<f64>> = vec![
        vec![1.0; cells],
        (0..cells).map(|_| rng.gen_range(-1.0..1.0)).collect(),
        (0..cells).map(|c| (0.002 * (c as f64 * h).powi(2) / delta).sin()).collect(),
    ];
    let delays: Vec<DelayLaw> = vec![
        Box::new(move |_, _| lo),
        Box::new(move |_, _| hi),
        Box::new(move |_, r| lo + delta * r.gen_range(0.0..1.0)),
        Box::new(move |c, _| if c % 2 == 0 { lo } else { hi }),
    ];
    let (mut worst, mut at_lo) = (0.0f64, 0.0);
    for (ii, w) in inputs.iter().enumerate() {
        // y(t) = e^{−βt} w(t): the weighted input is w; q = ∫y exactly (piecewise exponential).
        let mut q = vec![0.0; cells + 1];
        for c in 0..cells {
            let (a, b) = (c as f64 * h, (c + 1) as f64 * h);
            let integral = if beta == 0.0 { h } else { ((-beta * a).exp() - (-beta * b).exp()) / beta };
            q[c + 1] = q[c] + w[c] * integral;
        }
        let q_at = |s: f64| {
            if s <= 0.0 {
                return 0.0;
            }
            let c = ((s / h).floor() as usize).min(cells - 1);
            let a = c as f64 * h;
            let part = if beta == 0.0 { s - a } else { ((-beta * a).exp() - (-beta * s).exp()) / beta };
            q[c] + w[c] * part
        };
        for (di, tau) in delays.iter().enumerate() {
            let (mut num, mut den) = (0.0, 0.0);
            for (c, wc) in w.iter().enumerate() {
                let t = (c as f64 + 0.5) * h;
                let omega = (2.0 / delta) * (q_at(t - tau(c, &mut rng)) - 0.5 * (q_at(t - lo) + q_at(t - hi)));
                num += (omega * (beta * t).exp()).powi(2);
                den += wc * wc;
            }
            let ratio = (num / den).sqrt() / g;
            worst = worst.max(ratio);
            if ii == 0 && di == 0 {
                at_lo = ratio;
            }
        }
    }
    (worst, at_lo)
}

/// The Lemma-2 counterexample as committed under `tests/regressions/lemma2/` (a copy of what
/// the report wrote when Lemma 2 was refuted; the checker never reads the report's output).
const LEMMA2_SCENARIO: &str = include_str!("../../../../tests/regressions/lemma2/lemma2.toml");
const LEMMA2_REPLAY: &str = include_str!("../../../../tests/regressions/lemma2/lemma2-adversary.csv");

/// The H at which the Lemma 2 check tests (20), as it chooses it: this fraction of the smallest
/// Assumption-1 sum along the run (capped at Σ‖c_ji‖²).
const LEMMA2_ASSUMPTION1_SAFETY: f64 = 0.95;

/// What Lemma 2′'s ρ bound does on the committed Lemma-2 counterexample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lemma2Replay {
    /// The H of the replay: [`LEMMA2_ASSUMPTION1_SAFETY`] × the smallest |Σ q_ji' c_ji| along
    /// the run, capped at Σ‖c_ji‖² (m²).
    pub h: f64,
    /// `min_t min_i ½(|v^τ_i| + |v|)/H` along the run.
    pub min_assumption_ratio: f64,
    /// The largest ‖ρ_i‖/‖v^τ_i − v‖ at the steps where Assumption 1′ holds.
    pub rho_ratio: f64,
}

/// Replays the committed Lemma-2 counterexample and measures Lemma 2′'s ρ bound on it at the
/// H where (20) fails there.
pub fn lemma2_counterexample() -> Result<Lemma2Replay> {
    let scenario = pfc_models::scenario::ScenarioFile::parse(LEMMA2_SCENARIO)?;
    let run = rerun(&scenario, Some(LEMMA2_REPLAY))?;
    let f = &run.system.formation;
    let smallest = (0..run.trajectory.steps())
        .map(|k| pfc_models::metrics::assumption1_sum(&run.trajectory.positions(k), f).abs())
        .fold(f64::INFINITY, f64::min);
    let h = f.assumption1_sum_at_target().min(LEMMA2_ASSUMPTION1_SAFETY * smallest);
    let (min_assumption_ratio, rho_ratio) = assumption_and_rho(&run.trajectory, &run.system, h);
    Ok(Lemma2Replay { h, min_assumption_ratio, rho_ratio })
}

/// Lemma 2′ on the committed Lemma-2 counterexample: refuted if its ρ bound fails where
/// Assumption 1′ holds, a doubt if the replay failed.
pub(super) fn lemma2_evidence(t: &mut Tally, r: &Result<Lemma2Replay>) {
    match r {
        Ok(replay) if replay.rho_ratio > 1.0 => t.refute(Counterexample {
            description: format!(
                "Lemma 2′'s ρ bound fails on the committed Lemma-2 counterexample: ratio {} > 1 where Assumption 1′ holds",
                replay.rho_ratio
            ),
            scenario: Some(LEMMA2_SCENARIO.into()),
            replay: Some(("lemma2-adversary.csv".into(), LEMMA2_REPLAY.into())),
            ..Counterexample::default()
        }),
        Ok(_) => {}
        Err(e) => t.doubt(format!("the Lemma-2 counterexample could not be replayed: {e}")),
    }
}
