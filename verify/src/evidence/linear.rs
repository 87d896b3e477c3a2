//! The δ brackets and the β-against-K curve of the linearised loop, shared by the `limits`
//! `theorem-l` and `theorem-n` checkers (docs/limits.md, docs/theorem-l.md): for every report case and
//! placement the proven upper ends (per-pair and equal constant delays) and Theorem L's
//! largest certified δ; for Example 1's interval, per gain, the proven upper end of β and
//! Theorem L's largest β. Computed once per report run ([`crate::evidence::shared`]).

use crate::error::VerifyError;
use crate::evidence::linearised_search::{largest_beta, largest_delta};
use crate::evidence::placement::{cases, placements, Placement};
use crate::evidence::trials::Case;
use crate::paper;
use crate::verdict::Profile;
use pfc_analysis::limits::obstruction::SearchBudget;
use pfc_analysis::limits::upper::{delay_upper_end, rate_upper_end, DeltaSearch, DeltaUpper};
use pfc_analysis::linear::theorem_l::LinearisedCertificate;
use pfc_analysis::theorems::search::DelaySteps;
use pfc_models::{DelayBounds, Formation};

/// The decay rate of every δ bracket, and the paper's design target.
pub const BETA: f64 = paper::EXAMPLE1_BETA;

/// Relative δ tolerance of Theorem L's bisection.
pub const L_TOLERANCE: f64 = 0.02;

/// Theorem L's δ search: from 1 s to [`L_TOLERANCE`].
pub const L_STEPS: DelaySteps = DelaySteps { tolerance: L_TOLERANCE, ..DelaySteps::DEFAULT };

/// Theorem L's δ at one case and placement.
#[derive(Debug, Clone)]
pub enum Linearised {
    /// Not searched in this profile (N = 6, 8 always; N = 12 in the quick profile).
    NotComputed,
    /// The search ran and certified nothing.
    NoneCertified,
    /// The largest certified δ's certificate.
    Certified(LinearisedCertificate),
}

impl Linearised {
    /// The certificate, if one was found.
    pub fn certificate(&self) -> Option<&LinearisedCertificate> {
        match self {
            Linearised::Certified(c) => Some(c),
            _ => None,
        }
    }

    /// Whether the search ran (certified or not).
    pub fn computed(&self) -> bool {
        !matches!(self, Linearised::NotComputed)
    }

    /// The certified δ (s).
    pub fn delta(&self) -> Option<f64> {
        self.certificate().map(|c| c.tau_hi - c.tau_lo)
    }
}

/// One case and placement: the proven upper ends and what Theorem L certifies.
#[derive(Debug, Clone)]
pub struct CaseBounds {
    /// The formation and gain.
    pub case: Case,
    /// Where the interval sits.
    pub placement: Placement,
    /// The proven upper end over per-pair constant patterns (equal delays included).
    pub upper: Result<DeltaUpper, VerifyError>,
    /// The proven upper end with equal constant delays only (the "ceiling" of equal delays).
    pub equal: Result<DeltaUpper, VerifyError>,
    /// Theorem L's largest certified δ and its certificate.
    pub linearised: Linearised,
}

impl CaseBounds {
    /// The proven upper end of δ, if one was found.
    pub fn upper_delta(&self) -> Option<f64> {
        self.upper.as_ref().ok().and_then(DeltaUpper::delta)
    }

    /// The rigid rotation decays slower than β: every δ > 0 is refuted.
    pub fn rigid_slower(&self) -> bool {
        matches!(self.upper, Ok(DeltaUpper::Refuted { rigid_slower_than_beta: true, .. }))
    }

    /// The case and placement as tables print them.
    pub fn label(&self) -> String {
        format!("{}, {}", self.case.name, self.placement.label())
    }

    /// The placement's τ̄ (`None`: from τ_lo = 0), as the findings record it.
    pub fn tau_mean(&self) -> Option<f64> {
        self.placement.tau_mean()
    }
}

/// The δ brackets of every report case and placement; Theorem L for N = 4, and for N = 12 in
/// the full profile (its searches take seconds per certificate in release, minutes in the
/// unoptimised tests).
pub fn case_bounds(profile: Profile) -> Vec<CaseBounds> {
    let mut out = Vec::new();
    for case in cases(profile) {
        for placement in placements(profile) {
            let upper = |s: DeltaSearch| {
                delay_upper_end(&case.formation, case.gain, BETA, placement.frame(), s).map_err(VerifyError::from)
            };
            let n = case.formation.n();
            let linearised = if n == 4 || (n == 12 && profile.pick(false, true)) {
                // no ceiling here: the checkers compare Theorem L with the upper end independently
                match largest_delta(&case.formation, case.gain, BETA, placement.frame(), L_STEPS) {
                    Some(c) => Linearised::Certified(c),
                    None => Linearised::NoneCertified,
                }
            } else {
                Linearised::NotComputed
            };
            out.push(CaseBounds {
                upper: upper(DeltaSearch::DEFAULT),
                equal: upper(DeltaSearch::EQUAL_DELAYS),
                linearised,
                case: case.clone(),
                placement,
            });
        }
    }
    out
}

/// β against K on 120–180 s for N = 4: upper end and Theorem L at each gain.
#[derive(Debug, Clone)]
pub struct RatePoint {
    /// K (1/s).
    pub gain: f64,
    /// Every β above this is proven unreachable at K (1/s); `Ok(None)`: no obstruction found;
    /// `Err`: its search failed, with the error (never read as "none found").
    pub upper: Result<Option<f64>, String>,
    /// The certificate of Theorem L's largest certified β; `None`: none certified.
    pub certificate: Option<LinearisedCertificate>,
}

impl RatePoint {
    /// The β above which every rate is proven unreachable at K, if proven.
    pub fn unreachable_above(&self) -> Option<f64> {
        self.upper.as_ref().ok().copied().flatten()
    }

    /// Theorem L's largest certified β (1/s); `None`: none certified.
    pub fn linearised(&self) -> Option<f64> {
        self.certificate.as_ref().map(|c| c.beta)
    }
}

/// Relative β tolerance of Theorem L's bisection.
pub const BETA_TOLERANCE: f64 = 0.02;

/// β against K on Example 1's interval for N = 4, at [`rate_gains`].
pub fn rate_curve(profile: Profile) -> Vec<RatePoint> {
    let f = circle(4);
    let bounds = example1_bounds();
    rate_gains(profile)
        .into_iter()
        .map(|gain| RatePoint {
            gain,
            upper: rate_upper_end(&f, gain, bounds, SearchBudget::DEFAULT)
                .map(|o| o.map(|o| o.refutes_above()))
                .map_err(|e| e.to_string()),
            certificate: largest_beta(&f, gain, bounds, BETA_TOLERANCE),
        })
        .collect()
}

/// The gains of the rate curve: 1e-3 to 1e-2 on a log grid of 9 (2e-3 and 5e-3 in the quick
/// profile).
pub fn rate_gains(profile: Profile) -> Vec<f64> {
    profile.pick(vec![2e-3, 5e-3], (0..9).map(|j| 1e-3 * 10f64.powf(j as f64 / 8.0)).collect())
}

/// Example 1's circle with `n` agents.
pub fn circle(n: usize) -> Formation {
    Formation::circle(n, paper::EXAMPLE1_RADIUS).expect("Example 1's circle is valid")
}

/// Example 1's delay interval, 120–180 s.
pub fn example1_bounds() -> DelayBounds {
    let (lo, hi) = paper::EXAMPLE1_DELAYS;
    DelayBounds::new(lo, hi).expect("Example 1's interval is valid")
}

/// Everything of this module one run computes: the brackets and the rate curve.
#[derive(Debug, Clone)]
pub struct LinearEvidence {
    /// The δ brackets per case and placement.
    pub brackets: Vec<CaseBounds>,
    /// β against K on Example 1's interval.
    pub rates: Vec<RatePoint>,
}

impl LinearEvidence {
    /// Computes the brackets and the rate curve of `profile`.
    pub fn compute(profile: Profile) -> Self {
        LinearEvidence { brackets: case_bounds(profile), rates: rate_curve(profile) }
    }
}
