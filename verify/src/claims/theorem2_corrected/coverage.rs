//! Section 6's runs under Theorem 2′: the largest β it certifies for each run's gain and delay
//! interval (`max-rate`).

use crate::error::Result;
use crate::paper;
use crate::verdict::Profile;
use pfc_analysis::{lmi_settings, max_rate, SearchOptions, Theorem};
use pfc_models::Formation;

/// The β that Theorem 2′ certifies for one of Section 6's runs (`max-rate`).
#[derive(Debug, Clone)]
pub struct RunCoverage {
    /// The run's name, e.g. "Example 1, N = 4, K = 5.0e-3".
    pub run: String,
    /// The number of agents and the gain of the run.
    pub n: usize,
    /// The gain K (1/s).
    pub gain: f64,
    /// The run's delay interval [τ_lo, τ_hi] (s).
    pub interval: (f64, f64),
    /// `Ok(None)`: not even β = 0 is certified.
    pub beta_max: Result<Option<f64>>,
}

/// Section 6's runs: Example 1 at 120–180 s with the paper's gains, Example 2 at 60–90 s.
pub fn section6_coverage(profile: Profile) -> Vec<RunCoverage> {
    let example1 = paper::EXAMPLE1.iter().map(|c| {
        let f = Formation::circle(c.n, paper::EXAMPLE1_RADIUS).expect("valid");
        let name = format!("Example 1, N = {}, K = {}", c.n, paper::printed(c.designed_gain));
        (name, f, c.designed_gain, paper::EXAMPLE1_DELAYS)
    });
    let example2 = paper::EXAMPLE2_RUN_GAINS
        .iter()
        .map(|&(k, printed)| (format!("Example 2, K = {printed}"), Formation::twelve(), k, paper::EXAMPLE2_DELAYS));
    let runs: Vec<(String, Formation, f64, (f64, f64))> = example1.chain(example2).collect();
    let options = SearchOptions { settings: lmi_settings(), ..SearchOptions::default() };
    runs.into_iter()
        .take(profile.pick(2, 6))
        .map(|(run, f, k, (lo, hi))| {
            let beta_max = max_rate(&f, k, None, Theorem::Corrected, lo, hi, &options, 1e-2, &mut |_| {})
                .map(|r| r.beta_max)
                .map_err(Into::into);
            RunCoverage { run, n: f.n(), gain: k, interval: (lo, hi), beta_max }
        })
        .collect()
}
