//! What a checker found, as typed values: the numbers that leave a checker for the
//! paper-vs-toolkit table and the tests. [`ClaimReport::numbers`](crate::ClaimReport) is for
//! display only; anything read back is a field here.

use pfc_analysis::theorems::{Corrected, DecayTheorem, Linearised, Local};
use serde::Serialize;

/// One checker's typed findings.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
#[serde(tag = "claim", rename_all = "snake_case")]
pub enum Findings {
    /// The checker exports nothing beyond its verdict and its report.
    #[default]
    None,
    /// Lemma 1: the largest L2 gain of the delay operator found by the search.
    Lemma1 {
        /// The largest gain found (Lemma 1 says ≤ 1).
        largest_gain: f64,
    },
    /// Lemma 2: how far the model's ρ is from the simulated one.
    Lemma2 {
        /// The largest residual of (25) along the model's run.
        residual_25_model: f64,
    },
    /// Theorem 2: the intervals the paper's LMI certifies.
    Theorem2(Vec<CertifiedInterval>),
    /// Algorithm 2's designs beside the paper's.
    Designs(Vec<DesignedGain>),
    /// The cost of Algorithms 1–2 as printed (N = 4, β = 0.01).
    Algorithms {
        /// LMI solves and iterations of the printed algorithms, if the search ran.
        printed: Option<SearchCost>,
    },
    /// The γ = 0 claims of Example 1.
    Gamma0 {
        /// π/(2β): the longest constant delay with a stable K > β/N (s).
        longest_stable_constant_delay: f64,
    },
    /// Section 6's runs against the paper's statements about them.
    Section6 {
        /// Statements checked.
        statements_checked: usize,
        /// Statements the simulations reproduce.
        statements_reproduced: usize,
        /// Each run's fitted decay rate of ‖ē‖ (−∞ for a diverged run; `None` if it failed).
        runs: Vec<RunRate>,
    },
    /// Theorem 2′: what the sound theorem certifies.
    Theorem2Corrected(CorrectedFindings),
    /// What (6) can reach at all: proven upper ends (and, for the limits' figures, Theorem L
    /// beside them).
    Limits(LimitsFindings),
    /// Theorem L: what it certifies for the linearised loop, per case and per gain.
    TheoremL(TheoremLFindings),
    /// Theorem N: δ certified for the real loop per case, and β on 120–180 s, with regions.
    Local(LocalFindings),
}

/// Theorem N's findings: per case from τ_lo = 0 (and τ̄ = 75 s for N = 4), and β on 120–180 s
/// over a gain grid (N = 4).
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct LocalFindings {
    /// The δ certified for the real loop per case and placement.
    pub cases: Vec<LocalCase>,
    /// `(K, β certified with a region, J*)` on 120–180 s, N = 4.
    pub rates: Vec<(f64, Option<f64>, Option<f64>)>,
}

impl LocalFindings {
    /// The case of `n` agents at gain `k` and placement `tau_mean`.
    pub fn case(&self, n: usize, k: f64, tau_mean: Option<f64>) -> Option<&LocalCase> {
        self.cases.iter().find(|c| c.n == n && same(c.gain, k) && c.tau_mean == tau_mean)
    }
}

/// Theorem N at one case and placement (β = 0.01): the δ certified for the real loop and its region.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LocalCase {
    /// The number of agents.
    pub n: usize,
    /// K (1/s).
    pub gain: f64,
    /// τ̄ of the placement (`None`: from τ_lo = 0).
    pub tau_mean: Option<f64>,
    /// The δ certified with a region (s).
    pub delta: Computed<f64>,
    /// r* (m): starts at rest with ‖y(0)‖ ≤ r*.
    pub radius: Option<f64>,
    /// J* = 2N r*² (m²).
    pub cost_radius: Option<f64>,
    /// c′ of J(t) ≤ c′² e^(−2βt) J(0).
    pub constant: Option<f64>,
}

impl Findings {
    /// The certified interval of Theorem 2 for `n` agents at gain `k`, if computed.
    pub fn theorem2_interval(&self, n: usize, k: f64) -> Option<f64> {
        match self {
            Findings::Theorem2(intervals) => {
                intervals.iter().find(|i| i.n == n && same(i.gain, k)).map(|i| i.delta_max)
            }
            _ => None,
        }
    }

    /// The designed gain for `n` agents at decay rate β, if computed.
    pub fn designed_gain(&self, n: usize, beta: f64) -> Option<f64> {
        match self {
            Findings::Designs(designs) => designs.iter().find(|d| d.n == n && same(d.beta, beta)).map(|d| d.k),
            _ => None,
        }
    }

    /// The limits findings, if this is that checker's.
    pub fn limits(&self) -> Option<&LimitsFindings> {
        match self {
            Findings::Limits(l) => Some(l),
            _ => None,
        }
    }

    /// Theorem L's findings, if these are they.
    pub fn theorem_l(&self) -> Option<&TheoremLFindings> {
        match self {
            Findings::TheoremL(l) => Some(l),
            _ => None,
        }
    }

    /// The fitted decay rate of the Section 6 run `scenario`, if this is that checker's.
    pub fn section6_rate(&self, scenario: &str) -> Option<f64> {
        match self {
            Findings::Section6 { runs, .. } => runs.iter().find(|r| r.scenario == scenario).and_then(|r| r.rate),
            _ => None,
        }
    }

    /// The Theorem 2′ findings, if this is that checker's.
    pub fn corrected(&self) -> Option<&CorrectedFindings> {
        match self {
            Findings::Theorem2Corrected(c) => Some(c),
            _ => None,
        }
    }

    /// Theorem N's findings, if these are they.
    pub fn local(&self) -> Option<&LocalFindings> {
        match self {
            Findings::Local(l) => Some(l),
            _ => None,
        }
    }
}

impl Findings {
    /// The side of the summary's bracket these findings offer for `n` agents at gain `k`: the
    /// certified δ per placement and the best β over gains of the theorem their checker checks
    /// (`None`: these findings certify no sound theorem).
    pub fn bracket_side(&self, n: usize, k: f64) -> Option<BracketSide> {
        match self {
            Findings::Theorem2Corrected(c) => Some(c.side(n, k)),
            Findings::Limits(l) => l.side(),
            Findings::TheoremL(l) => Some(l.side(n, k)),
            Findings::Local(l) => Some(l.side(n, k)),
            _ => None,
        }
    }
}

/// A sound theorem's side of the summary's bracket at one formation and gain, as the claim
/// that checks the theorem found it. The summary reads only these, so that a new theorem's
/// claim brings its column with no edit there; the sides of one theorem from two claims
/// (Theorem 2′'s δ from its own checker, its β from limits) are merged by symbol.
#[derive(Debug, Clone, PartialEq)]
pub struct BracketSide {
    /// The theorem's symbol in the theorem registry (`2′`, `L`, `N`).
    pub symbol: &'static str,
    /// The column's header: what the certificates prove, for which starts (`None`: this claim
    /// does not state it).
    pub header: Option<String>,
    /// The certified δ per placement, where the claim searched.
    pub deltas: Vec<SideDelta>,
    /// The largest β on Example 1's interval over the gains searched (`None`: not searched by
    /// this claim).
    pub best_rate: Option<Computed<SideRate>>,
}

/// One side's δ at one placement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideDelta {
    /// τ̄ of the placement (`None`: from τ_lo = 0).
    pub tau_mean: Option<f64>,
    /// The largest certified δ (s).
    pub delta: Computed<f64>,
    /// The region of starts J* (m²) the certificate names, where it names one per case.
    pub region: Option<f64>,
}

/// One side's best β over gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideRate {
    /// The gain it is reached at (1/s).
    pub gain: f64,
    /// The largest certified β (1/s).
    pub beta: f64,
    /// The region of starts J* (m²) the certificate names, where it names one.
    pub region: Option<f64>,
}

/// `Certified` at the best of `rates`, `NoneCertified` if none is; `None` for no rates.
fn best_of(rates: impl Iterator<Item = (f64, Computed<f64>, Option<f64>)> + Clone) -> Option<Computed<SideRate>> {
    rates.clone().next()?;
    let best = rates
        .filter_map(|(gain, b, region)| b.value().map(|beta| SideRate { gain, beta, region }))
        .max_by(|x, y| x.beta.total_cmp(&y.beta));
    Some(best.map_or(Computed::NoneCertified, Computed::Certified))
}

/// The δ of the cases of `n` agents at gain `k`, from `(N, K, δ)` of each case.
fn deltas_at(n: usize, k: f64, cases: impl Iterator<Item = (usize, f64, SideDelta)>) -> Vec<SideDelta> {
    cases.filter(|&(m, gain, _)| m == n && same(gain, k)).map(|(_, _, d)| d).collect()
}

impl CorrectedFindings {
    fn side(&self, n: usize, k: f64) -> BracketSide {
        let region = self
            .region_j0_over_h0
            .map_or(String::new(), |r| format!(", every start at rest with J(0) < {} H₀", crate::verdict::plain(r, 2)));
        BracketSide {
            symbol: Corrected.symbol(),
            header: Some(format!("Theorem {}: real loop{region}", Corrected.symbol())),
            deltas: deltas_at(
                n,
                k,
                self.intervals
                    .iter()
                    .map(|i| (i.n, i.gain, SideDelta { tau_mean: i.tau_mean, delta: i.delta_prime_max, region: None })),
            ),
            best_rate: None,
        }
    }
}

impl LimitsFindings {
    /// Theorem 2′'s β over the gain grid, which this checker searches beside its upper ends.
    fn side(&self) -> Option<BracketSide> {
        let best_rate = best_of(self.sound_rates.iter().map(|r| (r.gain, r.beta_max, None)))?;
        Some(BracketSide { symbol: Corrected.symbol(), header: None, deltas: Vec::new(), best_rate: Some(best_rate) })
    }
}

impl TheoremLFindings {
    fn side(&self, n: usize, k: f64) -> BracketSide {
        BracketSide {
            symbol: Linearised.symbol(),
            header: Some(format!("Theorem {}: linearised loop", Linearised.symbol())),
            deltas: deltas_at(
                n,
                k,
                self.cases
                    .iter()
                    .map(|c| (c.n, c.gain, SideDelta { tau_mean: c.tau_mean, delta: c.delta, region: None })),
            ),
            best_rate: best_of(self.rates.iter().map(|r| (r.gain, r.beta_max, None))),
        }
    }
}

impl LocalFindings {
    fn side(&self, n: usize, k: f64) -> BracketSide {
        let rate = |b: Option<f64>| b.map_or(Computed::NoneCertified, Computed::Certified);
        BracketSide {
            symbol: Local.symbol(),
            header: Some(format!("Theorem {} (local): real loop, starts at rest with J(0) ≤ J*", Local.symbol())),
            deltas: deltas_at(
                n,
                k,
                self.cases
                    .iter()
                    .map(|c| (c.n, c.gain, SideDelta { tau_mean: c.tau_mean, delta: c.delta, region: c.cost_radius })),
            ),
            best_rate: best_of(self.rates.iter().map(|&(k, b, j)| (k, rate(b), j))),
        }
    }
}

/// Equal up to the last bits (the gains and rates here are typed as decimal constants).
pub(crate) fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

/// The same placement: both from τ_lo = 0 (`None`), or means τ̄ equal up to the last bits.
pub(crate) fn same_placement(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => same(a, b),
        (a, b) => a.is_none() && b.is_none(),
    }
}

/// One Section 6 run's decay.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunRate {
    /// The shipped scenario's name, e.g. `example1-n4-gamma1`.
    pub scenario: String,
    /// The fitted decay rate of ‖ē‖ (1/s); `None` if the run failed.
    pub rate: Option<f64>,
}

/// δ_max of Theorem 2 for one formation and gain (β = 0.01, delays centred at τ̄ = 150 s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CertifiedInterval {
    /// The number of agents.
    pub n: usize,
    /// The gain K (1/s).
    pub gain: f64,
    /// The largest δ whose certificate passed the rigorous check (s).
    pub delta_max: f64,
}

/// One design of Algorithm 2 (fast search).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DesignedGain {
    /// The number of agents (12 for Example 2's shape).
    pub n: usize,
    /// The decay rate (1/s).
    pub beta: f64,
    /// The designed gain (1/s).
    pub k: f64,
    /// Its certified δ_max (s).
    pub delta_max: f64,
}

/// What a search cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct SearchCost {
    /// LMI solves.
    pub lmi_solves: usize,
    /// Iterations of Algorithm 2.
    pub iterations: usize,
}

/// What Theorem 2′ certifies, and the checks of its lemmas.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct CorrectedFindings {
    /// δ′_max per formation, gain and delay placement.
    pub intervals: Vec<CorrectedInterval>,
    /// The corrected designs (`synthesize --theorem corrected`).
    pub designs: Vec<CorrectedDesignFinding>,
    /// The largest β certified for each of Section 6's runs.
    pub rates: Vec<CertifiedRate>,
    /// The largest weighted gain found over the input and delay families, over g_ω(β) (T′3).
    pub weighted_lemma1_max_over_g: f64,
    /// The weighted gain of the constant input with τ ≡ τ_lo, over g_ω(β).
    pub weighted_lemma1_tau_lo_constant_over_g: f64,
    /// The largest ‖ρ_i‖ / ‖v^τ_i − v‖ where Assumption 1′ held (Lemma 2′ says ≤ 1).
    pub rho_bound_max_ratio: f64,
    /// The largest J(t)e^{2βt}/J(0) over the trials where Assumption 1′ held.
    pub max_envelope: f64,
    /// The slowest fitted decay rate of ‖ē‖ over the trials where Assumption 1′ held (1/s);
    /// `None` when no such trial has a fitted rate.
    pub slowest_rate: Option<f64>,
    /// The region of starts at the default H (Corollary 2′): J(0) below this fraction of H₀.
    pub region_j0_over_h0: Option<f64>,
}

impl CorrectedFindings {
    /// δ′_max for `n` agents at gain `k` with delays centred at `tau_mean`; `None` if not
    /// computed (quick profile).
    pub fn interval(&self, n: usize, k: f64, tau_mean: f64) -> Option<Computed<f64>> {
        self.interval_at(n, k, Some(tau_mean))
    }

    /// δ′_max for `n` agents at gain `k` at placement `tau_mean` (`None`: from τ_lo = 0).
    pub fn interval_at(&self, n: usize, k: f64, tau_mean: Option<f64>) -> Option<Computed<f64>> {
        self.intervals
            .iter()
            .find(|i| i.n == n && same(i.gain, k) && same_placement(i.tau_mean, tau_mean))
            .map(|i| i.delta_prime_max)
    }

    /// The corrected design's gain for `n` agents at β centred on `tau_mean` (`None`: from
    /// τ_lo = 0); `None` if not computed.
    pub fn design(&self, n: usize, beta: f64, tau_mean: Option<f64>) -> Option<Computed<f64>> {
        self.designs.iter().find(|d| d.n == n && same(d.beta, beta) && d.tau_mean == tau_mean).map(|d| d.k)
    }

    /// The largest β certified for `n` agents at gain `k` on `delays`; `None` if not computed.
    pub fn rate(&self, n: usize, k: f64, delays: (f64, f64)) -> Option<Computed<f64>> {
        self.rates.iter().find(|r| r.n == n && same(r.gain, k) && r.delays == delays).map(|r| r.beta_max)
    }
}

/// What a search computed: a certified value, a completed search that certified nothing, or a
/// search that failed (never read as "none certified").
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "outcome", content = "value", rename_all = "snake_case")]
pub enum Computed<T> {
    /// The certified value.
    Certified(T),
    /// The search ran to its end and certified nothing.
    NoneCertified,
    /// The search failed (solver error, budget); its message is in the checker's notes.
    Failed,
}

impl<T> Computed<T> {
    /// `Certified(v)` for `Ok(Some(v))`, `NoneCertified` for `Ok(None)`, `Failed` for `Err`.
    pub fn from_search<E>(r: Result<Option<T>, E>) -> Self {
        match r {
            Ok(Some(v)) => Self::Certified(v),
            Ok(None) => Self::NoneCertified,
            Err(_) => Self::Failed,
        }
    }

    /// The certified value, if there is one.
    pub fn value(self) -> Option<T> {
        match self {
            Self::Certified(v) => Some(v),
            Self::NoneCertified | Self::Failed => None,
        }
    }

    /// The same outcome with the certified value mapped by `f`.
    pub fn map<U>(self, f: impl FnOnce(T) -> U) -> Computed<U> {
        match self {
            Self::Certified(v) => Computed::Certified(f(v)),
            Self::NoneCertified => Computed::NoneCertified,
            Self::Failed => Computed::Failed,
        }
    }
}

/// δ′_max of one case and placement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CorrectedInterval {
    /// The number of agents.
    pub n: usize,
    /// The gain K (1/s).
    pub gain: f64,
    /// The delays' centre τ̄ (s); `None` for intervals starting at τ_lo = 0.
    pub tau_mean: Option<f64>,
    /// The largest certified δ′ (s).
    pub delta_prime_max: Computed<f64>,
}

/// A corrected design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CorrectedDesignFinding {
    /// The number of agents.
    pub n: usize,
    /// The decay rate (1/s).
    pub beta: f64,
    /// Where the interval sits: `Some(τ̄)` centred, `None` from τ_lo = 0.
    pub tau_mean: Option<f64>,
    /// The gain maximising δ′_max.
    pub k: Computed<f64>,
}

/// The largest β Theorem 2′ certifies for a run's gain and delay interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CertifiedRate {
    /// The number of agents.
    pub n: usize,
    /// The gain K (1/s).
    pub gain: f64,
    /// The delay interval [τ_lo, τ_hi] (s).
    pub delays: (f64, f64),
    /// The largest certified β (1/s).
    pub beta_max: Computed<f64>,
}

/// What (6) can reach at all (docs/limits.md); the δ map and the rate samples carry Theorem L
/// beside the upper ends for the limits' figures (Theorem L's own findings are
/// [`TheoremLFindings`]).
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct LimitsFindings {
    /// The δ brackets' upper ends per case and placement (β = 0.01).
    pub cases: Vec<CaseLimit>,
    /// No gain K > 0 reaches any β at or above this on Example 1's 120–180 s (proven), if a
    /// proof over all gains closed.
    pub over_gains: Option<f64>,
    /// β against K on 120–180 s.
    pub rates: Vec<RateLimit>,
    /// Theorem 2′'s largest certified β at each gain of a log grid on 120–180 s, N = 4 (the
    /// grid of `limits --n 4 --tau-lo 120 --tau-hi 180`).
    pub sound_rates: Vec<SoundRate>,
    /// δ against τ̄ for the first case (N = 4 at its gain): the map's samples.
    pub map: Vec<MapPoint>,
}

/// Theorem 2′'s largest β at one gain.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SoundRate {
    /// The number of agents.
    pub n: usize,
    /// The gain K (1/s).
    pub gain: f64,
    /// The largest certified β (1/s).
    pub beta_max: Computed<f64>,
}

/// One Theorem L certificate's constant against its trials.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearisedConstant {
    /// The bound c² on J(t)e^{2βt}/J(0).
    pub c_squared: f64,
    /// The largest J(t)e^{2βt}/J(0) seen in the certificate's trials.
    pub observed: f64,
}

impl LinearisedConstant {
    /// How long the bound c²e^{−2βt}J(0) stays above J(0): ln(c²)/(2β) (s).
    pub fn time_above_start(&self, beta: f64) -> f64 {
        self.c_squared.ln().max(0.0) / (2.0 * beta)
    }
}

/// One sample τ̄ of the δ map (β = 0.01): the proven upper ends and Theorem L's δ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MapPoint {
    /// The number of agents.
    pub n: usize,
    /// The gain K (1/s).
    pub gain: f64,
    /// The delays' centre τ̄ (s).
    pub tau_mean: f64,
    /// δ proven unreachable (per-pair constant delays), if an obstruction was found above the
    /// search floor (s).
    pub upper: Option<f64>,
    /// Every δ > 0 is proven unreachable (the rigid rotation decays slower than β).
    pub every_delta_refuted: bool,
    /// δ proven unreachable with equal constant delays only (s).
    pub equal_delays: Option<f64>,
    /// Theorem L's certified δ (searched below the proven upper end).
    pub linearised: Computed<f64>,
}

impl LimitsFindings {
    /// The case of `n` agents at gain `k` and placement `tau_mean` (`None`: from τ_lo = 0).
    pub fn case(&self, n: usize, k: f64, tau_mean: Option<f64>) -> Option<&CaseLimit> {
        self.cases.iter().find(|c| c.n == n && same(c.gain, k) && c.tau_mean == tau_mean)
    }
}

/// The proven upper ends in δ of one case and placement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CaseLimit {
    /// The number of agents.
    pub n: usize,
    /// The gain K (1/s).
    pub gain: f64,
    /// The delays' centre τ̄ (s); `None` for intervals starting at τ_lo = 0.
    pub tau_mean: Option<f64>,
    /// δ proven unreachable (per-pair constant delays), if an obstruction was found (s).
    pub upper: Option<f64>,
    /// δ proven unreachable with equal constant delays only (s).
    pub equal_delays: Option<f64>,
    /// The rigid rotation decays slower than β: every δ > 0 is refuted.
    pub rigid_slower_than_beta: bool,
}

/// β against K on Example 1's interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RateLimit {
    /// The number of agents.
    pub n: usize,
    /// The gain K (1/s).
    pub gain: f64,
    /// Every β above this is proven unreachable at K (1/s).
    pub upper: Option<f64>,
    /// Theorem L's largest certified β (1/s).
    pub linearised: Option<f64>,
}

/// What Theorem L (docs/theorem-l.md) certifies for the linearised loop: δ per case and
/// placement where it was searched, β per gain on Example 1's 120–180 s (N = 4), and each
/// certificate's constant against its trials.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct TheoremLFindings {
    /// δ per case and placement (β = 0.01), only where the search ran.
    pub cases: Vec<LinearisedCase>,
    /// The largest β per gain on 120–180 s, N = 4.
    pub rates: Vec<LinearisedRate>,
    /// Theorem L's constants c² (TL8) and what the trials of each certificate needed.
    pub constants: Vec<LinearisedConstant>,
}

impl TheoremLFindings {
    /// The case of `n` agents at gain `k` and placement `tau_mean` (`None`: from τ_lo = 0).
    pub fn case(&self, n: usize, k: f64, tau_mean: Option<f64>) -> Option<&LinearisedCase> {
        self.cases.iter().find(|c| c.n == n && same(c.gain, k) && c.tau_mean == tau_mean)
    }
}

/// Theorem L's δ at one case and placement (β = 0.01).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearisedCase {
    /// The number of agents.
    pub n: usize,
    /// The gain K (1/s).
    pub gain: f64,
    /// The delays' centre τ̄ (s); `None` for intervals starting at τ_lo = 0.
    pub tau_mean: Option<f64>,
    /// The largest certified δ (s).
    pub delta: Computed<f64>,
}

/// Theorem L's largest β at one gain on 120–180 s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearisedRate {
    /// The number of agents.
    pub n: usize,
    /// The gain K (1/s).
    pub gain: f64,
    /// The largest certified β (1/s).
    pub beta_max: Computed<f64>,
}
