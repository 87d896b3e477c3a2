//! Delay patterns of Assumption 4: one `τ_ji(t)` per ordered pair (asymmetric), inside
//! `[τ_lo, τ_hi]`, possibly switching arbitrarily fast.

use crate::error::{finite, num, positive, ModelError, Result};
use crate::rng::unit_hash;
use serde::{Deserialize, Serialize};

/// The known bounds `0 ≤ τ_lo ≤ τ_ji(t) ≤ τ_hi`, `δ = τ_hi − τ_lo`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DelayBounds {
    lo: f64,
    hi: f64,
}

impl DelayBounds {
    /// `[τ_lo, τ_hi]`. Errors: a bound not finite, `τ_lo < 0` or `τ_lo > τ_hi`.
    pub fn new(lo: f64, hi: f64) -> Result<Self> {
        finite("tau_lo", lo)?;
        finite("tau_hi", hi)?;
        if lo < 0.0 || lo > hi {
            return Err(ModelError::DelayBounds { lo, hi });
        }
        Ok(Self { lo, hi })
    }

    /// The interval `[τ̄ − δ/2, τ̄ + δ/2]` of Theorem 2 around a mean delay; δ > 2τ̄ is rejected.
    /// Its floating-point width never exceeds δ (see [`DelayBounds::with_width`]).
    pub fn centred(mean: f64, delta: f64) -> Result<Self> {
        finite("mean delay", mean)?;
        finite("delta", delta)?;
        if delta < 0.0 || delta > 2.0 * mean {
            return Err(ModelError::DelayBounds { lo: mean - delta / 2.0, hi: mean + delta / 2.0 });
        }
        Self::with_width((mean - delta / 2.0).max(0.0), delta)
    }

    /// `[τ_lo, τ_lo + δ]` with `τ_hi` rounded down where needed so that `τ_hi − τ_lo ≤ δ` holds
    /// in floating point: an interval a certificate for δ covers, to the last bit.
    pub fn with_width(lo: f64, delta: f64) -> Result<Self> {
        finite("delta", delta)?;
        let mut hi = lo + delta;
        while hi - lo > delta && hi > lo {
            hi = hi.next_down();
        }
        Self::new(lo, hi)
    }

    /// `τ_lo`.
    pub fn lo(&self) -> f64 {
        self.lo
    }

    /// `τ_hi`.
    pub fn hi(&self) -> f64 {
        self.hi
    }

    /// `δ = τ_hi − τ_lo`.
    pub fn delta(&self) -> f64 {
        self.hi - self.lo
    }

    /// `τ̄ = (τ_lo + τ_hi)/2`.
    pub fn mean(&self) -> f64 {
        0.5 * (self.lo + self.hi)
    }

    fn check(&self, pair: usize, value: f64) -> Result<f64> {
        if value.is_finite() && value >= self.lo && value <= self.hi {
            Ok(value)
        } else {
            Err(ModelError::DelayOutOfBounds { pair, value, lo: self.lo, hi: self.hi })
        }
    }
}

/// Samples of `τ_a(t)` held constant from each sample time to the next (zero-order hold);
/// before the first sample the first row applies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayTable {
    /// Sample times (s), increasing, the first at or before 0.
    pub times: Vec<f64>,
    /// `taus[k][a]`: the delay of pair a (order (9)) from `times[k]` on.
    pub taus: Vec<Vec<f64>>,
}

impl ReplayTable {
    /// The bytes a table of `rows` rows of `pairs` delays holds: the times, and one vector of
    /// delays per row (its values and its header).
    pub fn estimate_bytes(rows: f64, pairs: usize) -> f64 {
        rows * (8.0 * (pairs as f64 + 1.0) + 48.0)
    }

    /// The bytes this table holds ([`ReplayTable::estimate_bytes`]).
    pub fn heap_bytes(&self) -> f64 {
        Self::estimate_bytes(self.times.len() as f64, self.taus.first().map_or(0, Vec::len))
    }

    /// Reads `t,tau_2_1,tau_3_1,…` rows (a header line first, pairs in the order of (9)).
    /// Refuses, before parsing a row, a table whose size (counted from the text's lines)
    /// would not fit the memory limit beside the text ([`crate::sim::check_memory`]).
    pub fn from_csv(text: &str, pairs: usize) -> Result<Self> {
        let rows = line_count(text);
        crate::sim::check_memory(
            text.len() as f64 + Self::estimate_bytes(rows, pairs),
            &format!("a replay table of {} rows of {pairs} delays (and its CSV text)", num(rows)),
            "replay a shorter or coarser table",
        )?;
        let mut reader = csv::ReaderBuilder::new().has_headers(true).trim(csv::Trim::All).from_reader(text.as_bytes());
        let header = reader.headers().map_err(|e| ModelError::Replay(e.to_string()))?.clone();
        if header.len() != pairs + 1 {
            return Err(ModelError::Replay(format!(
                "expected {} columns (t and one per ordered pair), found {}",
                pairs + 1,
                header.len()
            )));
        }
        // N from N(N − 1) = pairs; the labels name the pairs in the order of (9)
        let n = (1..=pairs + 1).find(|n| n * (n - 1) >= pairs).unwrap_or(2);
        if n * (n - 1) != pairs {
            return Err(ModelError::Replay(format!("{pairs} delay columns is not N(N − 1) for any N")));
        }
        let expected: Vec<String> =
            std::iter::once("t".to_string()).chain(crate::formation::PairOrder::new(n).delay_labels()).collect();
        for (k, (got, want)) in header.iter().zip(&expected).enumerate() {
            if got != want {
                return Err(ModelError::Replay(format!(
                    "column {} of the header is `{got}`, expected `{want}`: the header must be `{}` \
                     (pairs in the order of (9))",
                    k + 1,
                    expected[..expected.len().min(4)].join(",") + if expected.len() > 4 { ",…" } else { "" }
                )));
            }
        }
        let (mut times, mut taus) = (Vec::new(), Vec::new());
        for (line, record) in reader.records().enumerate() {
            let record = record.map_err(|e| ModelError::Replay(e.to_string()))?;
            let values: std::result::Result<Vec<f64>, _> = record.iter().map(str::parse::<f64>).collect();
            let values = values.map_err(|e| ModelError::Replay(format!("row {}: {e}", line + 2)))?;
            times.push(values[0]);
            taus.push(values[1..].to_vec());
        }
        Ok(Self { times, taus })
    }

    /// The CSV text read back by [`ReplayTable::from_csv`], with shortest round-trip decimals.
    pub fn to_csv(&self, labels: &[String]) -> String {
        let mut out = String::from("t");
        for l in labels {
            out.push(',');
            out.push_str(l);
        }
        out.push('\n');
        for (t, row) in self.times.iter().zip(&self.taus) {
            out.push_str(&format!("{t:?}"));
            for v in row {
                out.push_str(&format!(",{v:?}"));
            }
            out.push('\n');
        }
        out
    }

    fn validate(&self, bounds: &DelayBounds, pairs: usize) -> Result<()> {
        if self.times.is_empty() {
            return Err(ModelError::Replay("no samples".into()));
        }
        for (k, (t, row)) in self.times.iter().zip(&self.taus).enumerate() {
            finite(&format!("replay time of row {}", k + 1), *t)?;
            if k > 0 && *t <= self.times[k - 1] {
                return Err(ModelError::Replay(format!("times must increase strictly (row {})", k + 1)));
            }
            if row.len() != pairs {
                return Err(ModelError::WrongLength {
                    what: "replay delays per row".into(),
                    expected: pairs,
                    got: row.len(),
                });
            }
            for (a, v) in row.iter().enumerate() {
                bounds.check(a, *v)?;
            }
        }
        Ok(())
    }

    fn row_at(&self, t: f64) -> &[f64] {
        let k = self.times.partition_point(|s| *s <= t);
        &self.taus[k.saturating_sub(1)]
    }
}

/// The number of lines of `text`, an upper bound on its CSV rows.
fn line_count(text: &str) -> f64 {
    text.bytes().filter(|b| *b == b'\n').count() as f64 + 1.0
}

/// How the delays vary in time, one function per ordered pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "pattern", rename_all = "snake_case", deny_unknown_fields)]
pub enum DelayPattern<R = ReplayTable> {
    /// One delay for every pair.
    Constant {
        /// τ (s), within the bounds.
        tau: f64,
    },
    /// One constant delay per ordered pair, in the order of (9).
    PerPair {
        /// `τ_a` (s), one per pair.
        taus: Vec<f64>,
    },
    /// Piecewise constant: each pair switches every `dwell` seconds (with its own random
    /// phase) to a value drawn uniformly from `[τ_lo, τ_hi]`.
    Random {
        /// The seed of the draws and phases.
        seed: u64,
        /// The time between switches (s).
        dwell: f64,
    },
    /// Square wave between the bounds: `τ_hi` for `half_period` seconds, then `τ_lo`; a
    /// half-period of one step switches at every step. `seed` = Some gives each pair a random phase.
    Square {
        /// The time at each bound (s).
        half_period: f64,
        /// `Some`: each pair gets a seeded random phase; `None`: all switch together.
        #[serde(default)]
        seed: Option<u64>,
    },
    /// `τ̄ + (δ/2) sin(2π t / period + φ_a)` with seeded phases φ_a.
    Sinusoid {
        /// The period (s).
        period: f64,
        /// The seed of the phases (default 0).
        #[serde(default)]
        seed: u64,
    },
    /// Recorded samples, zero-order hold: the table, or in a scenario file the CSV's name
    /// ([`crate::scenario::ReplayFile`]).
    Replay(R),
}

impl<R> DelayPattern<R> {
    /// The same pattern with the replay payload mapped by `f` (e.g. a file name read into a
    /// table); the other patterns are unchanged.
    pub fn map_replay<S>(self, f: impl FnOnce(R) -> Result<S>) -> Result<DelayPattern<S>> {
        Ok(match self {
            Self::Constant { tau } => DelayPattern::Constant { tau },
            Self::PerPair { taus } => DelayPattern::PerPair { taus },
            Self::Random { seed, dwell } => DelayPattern::Random { seed, dwell },
            Self::Square { half_period, seed } => DelayPattern::Square { half_period, seed },
            Self::Sinusoid { period, seed } => DelayPattern::Sinusoid { period, seed },
            Self::Replay(r) => DelayPattern::Replay(f(r)?),
        })
    }
}

/// Guards `floor(t / T)` against `t = n·T` landing a rounding error below an integer.
const GRID_EPS: f64 = 1e-9;

/// The random phase of pair a's switching instants, in `[0, dwell)`.
pub(crate) fn random_phase(seed: u64, a: usize, dwell: f64) -> f64 {
    unit_hash(seed, a as u64, u64::MAX) * dwell
}

/// The index of the dwell segment that contains `t`.
pub(crate) fn random_segment(t: f64, phase: f64, dwell: f64) -> u64 {
    ((t + phase) / dwell + GRID_EPS).floor().max(0.0) as u64
}

/// The shortest dwell, half period or period a pattern may have (s): below it the phase
/// `t / period` of a run of any length loses every digit (and at 1e-320 overflows to ∞).
pub const MIN_TIME_SCALE: f64 = 1e-9;

fn time_scale(what: &str, value: f64) -> Result<()> {
    positive(what, value)?;
    if value < MIN_TIME_SCALE {
        return Err(ModelError::Scenario(format!(
            "{what} = {} s is shorter than {} s, the shortest time scale a delay pattern may have; \
             use a longer one (a pattern that switches every step has the step dt as its time scale)",
            num(value),
            num(MIN_TIME_SCALE)
        )));
    }
    Ok(())
}

impl DelayPattern {
    /// The bytes the pattern's tables hold (the replay table's samples; 0 for the others but
    /// `per_pair`'s list).
    pub fn heap_bytes(&self) -> f64 {
        match self {
            Self::PerPair { taus } => 8.0 * taus.len() as f64,
            Self::Replay(table) => table.heap_bytes(),
            _ => 0.0,
        }
    }

    /// Checks the pattern against the bounds and the number of ordered pairs.
    pub fn validate(&self, bounds: &DelayBounds, pairs: usize) -> Result<()> {
        match self {
            Self::Constant { tau } => bounds.check(0, *tau).map(|_| ()),
            Self::PerPair { taus } => {
                if taus.len() != pairs {
                    return Err(ModelError::WrongLength {
                        what: "per-pair delays".into(),
                        expected: pairs,
                        got: taus.len(),
                    });
                }
                taus.iter().enumerate().try_for_each(|(a, v)| bounds.check(a, *v).map(|_| ()))
            }
            Self::Random { dwell, .. } => time_scale("[delay] dwell", *dwell),
            Self::Square { half_period, .. } => time_scale("[delay] half_period", *half_period),
            Self::Sinusoid { period, .. } => time_scale("[delay] period", *period),
            Self::Replay(table) => table.validate(bounds, pairs),
        }
    }

    /// `τ_a(t)` for pair a (order (9)).
    pub fn tau(&self, bounds: &DelayBounds, a: usize, t: f64) -> f64 {
        let (lo, hi) = (bounds.lo(), bounds.hi());
        match self {
            Self::Constant { tau } => *tau,
            Self::PerPair { taus } => taus[a],
            Self::Random { seed, dwell } => {
                let segment = random_segment(t, random_phase(*seed, a, *dwell), *dwell);
                lo + (hi - lo) * unit_hash(*seed, a as u64, segment)
            }
            Self::Square { half_period, seed } => {
                let phase = seed.map_or(0.0, |s| unit_hash(s, a as u64, u64::MAX) * 2.0 * half_period);
                let segment = ((t + phase) / half_period + GRID_EPS).floor() as i64;
                if segment.rem_euclid(2) == 0 {
                    hi
                } else {
                    lo
                }
            }
            Self::Sinusoid { period, seed } => {
                let phase = unit_hash(*seed, a as u64, 0) * 2.0 * std::f64::consts::PI;
                let s = (2.0 * std::f64::consts::PI * t / period + phase).sin();
                (bounds.mean() + 0.5 * (hi - lo) * s).clamp(lo, hi)
            }
            Self::Replay(table) => table.row_at(t)[a],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_reject_bad_intervals() {
        assert!(DelayBounds::new(-1.0, 2.0).is_err());
        assert!(DelayBounds::new(3.0, 2.0).is_err());
        assert!(DelayBounds::new(f64::NAN, 2.0).is_err());
        assert!(DelayBounds::centred(10.0, 21.0).is_err());
        assert_eq!(DelayBounds::centred(150.0, 60.0).unwrap(), DelayBounds::new(120.0, 180.0).unwrap());
        // 111.43… + 49.875… rounds up in floating point: the width is brought back to at most δ.
        let (lo, delta) = (111.4305073023089, 49.87531172069826);
        assert!((lo + delta) - lo > delta);
        let b = DelayBounds::with_width(lo, delta).unwrap();
        assert!(b.delta() <= delta && b.delta() > delta - 1e-13 && b.lo() == lo);
    }

    #[test]
    fn every_pattern_stays_inside_the_bounds() {
        let b = DelayBounds::new(60.0, 90.0).unwrap();
        let patterns = [
            DelayPattern::Random { seed: 3, dwell: 0.7 },
            DelayPattern::Square { half_period: 0.01, seed: Some(2) },
            DelayPattern::Sinusoid { period: 13.0, seed: 5 },
        ];
        for p in &patterns {
            p.validate(&b, 12).unwrap();
            for a in 0..12 {
                for k in 0..2000 {
                    let v = p.tau(&b, a, k as f64 * 0.01);
                    assert!((60.0..=90.0).contains(&v), "{p:?} gave {v}");
                }
            }
        }
    }

    #[test]
    fn square_wave_of_one_step_switches_every_step() {
        let b = DelayBounds::new(1.0, 2.0).unwrap();
        let p = DelayPattern::Square { half_period: 0.01, seed: None };
        let vals: Vec<f64> = (0..6).map(|k| p.tau(&b, 0, k as f64 * 0.01)).collect();
        assert_eq!(vals, vec![2.0, 1.0, 2.0, 1.0, 2.0, 1.0]);
    }

    #[test]
    fn random_pattern_is_piecewise_constant_and_asymmetric() {
        let b = DelayBounds::new(120.0, 180.0).unwrap();
        let p = DelayPattern::Random { seed: 9, dwell: 5.0 };
        let distinct: std::collections::BTreeSet<u64> =
            (0..300).map(|k| p.tau(&b, 0, k as f64 * 0.1).to_bits()).collect();
        assert!((6..=8).contains(&distinct.len()), "30 s at dwell 5 s: 6 or 7 values, got {}", distinct.len());
        assert_ne!(p.tau(&b, 0, 50.0), p.tau(&b, 1, 50.0));
    }

    #[test]
    fn replay_round_trips_through_csv_bit_for_bit() {
        let table = ReplayTable { times: vec![0.0, 0.1 + 0.2], taus: vec![vec![1.0 + 1.0 / 3.0, 2.0], vec![1.5, 1.0]] };
        let text = table.to_csv(&["tau_2_1".into(), "tau_1_2".into()]);
        assert_eq!(ReplayTable::from_csv(&text, 2).unwrap(), table);
        assert!(ReplayTable::from_csv(&text, 3).is_err());
        let swapped = text.replacen("t,tau_2_1,tau_1_2", "t,tau_1_2,tau_2_1", 1);
        let e = ReplayTable::from_csv(&swapped, 2).unwrap_err().to_string();
        assert!(e.contains("column 2") && e.contains("tau_2_1"), "{e}");
        assert!(ReplayTable::from_csv(&text.replacen("t,", "time,", 1), 2).is_err());
        let b = DelayBounds::new(1.0, 2.0).unwrap();
        let p = DelayPattern::Replay(table);
        p.validate(&b, 2).unwrap();
        assert_eq!(p.tau(&b, 0, 0.2), 1.0 + 1.0 / 3.0);
        assert_eq!(p.tau(&b, 0, 0.3 + 1e-12), 1.5);
    }

    #[test]
    fn out_of_bounds_patterns_are_errors() {
        let b = DelayBounds::new(1.0, 2.0).unwrap();
        assert!(DelayPattern::Constant { tau: 2.5 }.validate(&b, 2).is_err());
        assert!(DelayPattern::PerPair { taus: vec![1.0] }.validate(&b, 2).is_err());
        assert!(DelayPattern::Random { seed: 1, dwell: 0.0 }.validate(&b, 2).is_err());
    }
}
