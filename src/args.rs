//! The arguments layer: the flags of every command parsed by clap into typed arguments
//! (closed sets as [`clap::ValueEnum`], `--theorem` resolved once into a theorem of
//! [`pfc_analysis::theorems::ALL`]), with the validated requests built from them. Commands
//! receive these and only run.

use crate::error::CliError;
use clap::{Args, ValueEnum};
use pfc_analysis::theorems::DecayTheorem;
use pfc_analysis::{
    lmi_settings, Algorithm, DelayFrame, DesignProblem, Formulation, SearchOptions, Theorem, TheoremChoice,
};
use pfc_models::Formation;
use std::path::PathBuf;

/// A built-in shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Shape {
    /// Example 2's twelve agents.
    Twelve,
}

/// A `fuzz` property.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PropertyArg {
    /// A certified (K, β, δ) ⇒ the theorem's conclusion on every generated run.
    Theorem2,
    /// Trajectories under different frames agree.
    FrameInvariance,
}

impl PropertyArg {
    /// The property the fuzzer tests.
    pub fn property(self) -> pfc_verify::evidence::fuzz::Property {
        match self {
            PropertyArg::Theorem2 => pfc_verify::evidence::fuzz::Property::Theorem2,
            PropertyArg::FrameInvariance => pfc_verify::evidence::fuzz::Property::FrameInvariance,
        }
    }

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            PropertyArg::Theorem2 => "theorem2",
            PropertyArg::FrameInvariance => "frame-invariance",
        }
    }
}

impl std::fmt::Display for PropertyArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Which formation: a circle, the built-in 12-agent shape, or a scenario file's formation.
#[derive(Args, Debug, Clone)]
pub struct FormationArgs {
    /// Number of agents of a circle formation (with --radius).
    #[arg(long, conflicts_with_all = ["shape", "scenario"])]
    pub n: Option<usize>,
    /// Radius of the circle formation [m] (default 6; only with --n).
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["shape", "scenario"])]
    pub radius: Option<f64>,
    /// A built-in shape: `twelve` (Example 2).
    #[arg(long, value_enum, conflicts_with = "scenario")]
    pub shape: Option<Shape>,
    /// Take the formation of a scenario file.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

impl FormationArgs {
    /// The formation, refused from its N alone (before anything of size N is built) when
    /// `fits` refuses N: what the command builds for N agents must fit the memory limit.
    pub fn formation(&self, fits: &dyn Fn(usize) -> Result<(), CliError>) -> Result<Formation, CliError> {
        if let Some(path) = &self.scenario {
            let formation = pfc_models::scenario::load(path)?.system.formation;
            fits(formation.n())?;
            return Ok(formation);
        }
        match (self.n, self.shape) {
            (Some(n), None) => {
                if n < 2 {
                    return Err(pfc_models::ModelError::TooFewAgents(n).into());
                }
                fits(n)?;
                Ok(Formation::circle(n, self.radius.unwrap_or(6.0))?)
            }
            (None, Some(Shape::Twelve)) => {
                fits(12)?;
                Ok(Formation::twelve())
            }
            _ => {
                Err(CliError::Usage("choose a formation: --n N [--radius R], --shape twelve or --scenario FILE".into()))
            }
        }
    }
}

/// Settings shared by `max-delay` and `synthesize`.
#[derive(Args, Debug, Clone)]
pub struct DesignArgs {
    #[command(flatten)]
    pub formation: FormationArgs,
    /// Decay rate β [1/s] to certify.
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    pub beta: f64,
    /// H of Assumption 1 (1′ for Theorem 2′) [m²]; default H₀ = Σ_j Σ_i ‖c_ji‖² for the paper's
    /// theorem, H₀/4 for Theorem 2′ (its certificates then hold for every start with
    /// J(0) < H₀(1 − 2H/H₀)², which is empty for H ≥ H₀/2: a smaller H trades δ for region).
    #[arg(long, allow_hyphen_values = true)]
    pub h: Option<f64>,
    #[command(flatten)]
    pub lmi: LmiArgs,
    /// Theorem 2′ needs where the delays lie: the mean delay T [s]; δ is searched on [T − δ/2, T + δ/2] (δ ≤ 2T).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "tau_lo")]
    pub tau_mean: Option<f64>,
    /// ... or the lower delay bound A [s]; δ is searched on [A, A + δ].
    #[arg(long, allow_hyphen_values = true)]
    pub tau_lo: Option<f64>,
    /// `printed`: Algorithms 1–2 exactly as in the paper; `fast` (the default): bisection/bracketing with far
    /// fewer solves. LMI theorems only.
    #[arg(long, value_parser = parse::<Algorithm>)]
    pub algorithm: Option<Algorithm>,
    /// Write the certificate of the result to this JSON file (for `certify`).
    #[arg(long)]
    pub certificate_out: Option<PathBuf>,
    /// Print one JSON object instead of a summary (no progress bar).
    #[arg(long)]
    pub json: bool,
}

/// The theorem and the solver's form of its LMI (shared by every design command).
#[derive(Args, Debug, Clone)]
pub struct LmiArgs {
    /// `corrected`: Theorem 2′ (docs/theorem2-corrected.md), sound, with a region of starts; `local`: Theorem N
    /// (docs/theorem-local.md), sound for the real loop from starts at rest with J(0) ≤ J* (a small region, a large
    /// δ; max-delay, synthesize, max-rate; N ≤ 12); `linearised`: Theorem L (docs/theorem-l.md), proven for the
    /// linearised loop about the formation only (same commands and limit); `paper`: the paper's Theorem 2, which this toolkit's report refutes (for
    /// comparison only).
    #[arg(long, default_value = "corrected", value_parser = parse_theorem)]
    pub theorem: TheoremRef,
    /// The LMI form given to the solver: full (the literal Ω or Ω′ as one cone; practical at N = 4), unsplit,
    /// global-split, decomposed (the default). LMI theorems only.
    #[arg(long, value_parser = parse::<Formulation>)]
    pub formulation: Option<Formulation>,
}

/// `--theorem`: one of [`pfc_analysis::theorems::ALL`], resolved once.
pub type TheoremRef = &'static dyn DecayTheorem;

pub fn parse_theorem(s: &str) -> Result<TheoremRef, String> {
    pfc_analysis::theorems::by_name(s).map_err(|e| e.to_string())
}

/// Parses a value through its `FromStr` (whose error names the values that exist).
fn parse<T: std::str::FromStr<Err = pfc_analysis::AnalysisError>>(s: &str) -> Result<T, String> {
    s.parse::<T>().map_err(|e| e.to_string())
}

impl DesignArgs {
    /// Where the delays lie: `--tau-mean` or `--tau-lo`.
    pub fn frame(&self) -> Option<DelayFrame> {
        self.tau_mean.map(DelayFrame::TauMean).or(self.tau_lo.map(DelayFrame::TauLo))
    }

    /// `--theorem` with its frame: Theorem 2′ needs `--tau-mean` or `--tau-lo`.
    pub fn choice(&self) -> Result<TheoremChoice, CliError> {
        match (self.lmi.lmi_theorem()?, self.frame()) {
            (Theorem::Paper, frame) => Ok(TheoremChoice::Paper(frame)),
            (Theorem::Corrected, Some(frame)) => Ok(TheoremChoice::Corrected(frame)),
            (Theorem::Corrected, None) => Err(CliError::Usage(
                "Theorem 2′ depends on where the delays lie, not only on δ: give --tau-mean T (the interval \
                 [T − δ/2, T + δ/2]) or --tau-lo A (the interval [A, A + δ]); --theorem paper is the paper's \
                 Theorem 2, for comparison only"
                    .into(),
            )),
        }
    }

    /// The LMI design problem.
    pub fn problem(&self) -> Result<DesignProblem, CliError> {
        Ok(DesignProblem::new(self.formation.formation(&|n| self.lmi.fits(n))?, self.beta, self.h, self.choice()?)?)
    }

    /// The search's options (the fast algorithm by default).
    pub fn options(&self) -> SearchOptions {
        SearchOptions { algorithm: self.algorithm.unwrap_or(Algorithm::Fast), ..self.lmi.options() }
    }
}

impl LmiArgs {
    /// Refuses, from N alone, an LMI of N agents in this formulation above the memory limit.
    pub fn fits(&self, n: usize) -> Result<(), CliError> {
        self.theorem.fits(n)?;
        match self.theorem.lmi() {
            Some(t) => Ok(pfc_analysis::lmi::theorem2::check_lmi_memory(n, self.formulation(), t)?),
            None => Ok(()),
        }
    }

    /// The LMI theorem; `--theorem linearised` has none (its commands dispatch before asking).
    pub fn lmi_theorem(&self) -> Result<Theorem, CliError> {
        self.theorem.lmi().ok_or_else(|| {
            CliError::Usage(format!(
                "--theorem {} is taken by max-delay, synthesize and max-rate only",
                self.theorem.name()
            ))
        })
    }

    /// `--formulation`, default decomposed.
    pub fn formulation(&self) -> Formulation {
        self.formulation.unwrap_or(Formulation::Decomposed)
    }

    /// The LMI's options: the formulation and the solver's settings.
    pub fn options(&self) -> SearchOptions {
        SearchOptions { formulation: self.formulation(), settings: lmi_settings(), ..SearchOptions::default() }
    }
}

/// The arguments of `max-rate`.
#[derive(Args, Debug, Clone)]
pub struct RateArgs {
    /// The control gain K [1/s].
    #[arg(long, allow_hyphen_values = true)]
    pub gain: f64,
    #[command(flatten)]
    pub formation: FormationArgs,
    /// Lower delay bound τ_lo [s].
    #[arg(long, allow_hyphen_values = true)]
    pub tau_lo: f64,
    /// Upper delay bound τ_hi [s].
    #[arg(long, allow_hyphen_values = true)]
    pub tau_hi: f64,
    /// H of Assumption 1′ [m²]; default H₀/4 for Theorem 2′ (H₀ = Σ_j Σ_i ‖c_ji‖², the paper's
    /// theorem's default); the certificate's region of starts is J(0) < H₀(1 − 2H/H₀)².
    #[arg(long, allow_hyphen_values = true)]
    pub h: Option<f64>,
    #[command(flatten)]
    pub lmi: LmiArgs,
    /// Stop when the bracket of β is narrower than this fraction of NK (default 1e-3; LMI theorems only).
    #[arg(long, allow_hyphen_values = true)]
    pub rate_tolerance: Option<f64>,
    /// Write the certificate at β_max to this JSON file (for `certify`).
    #[arg(long)]
    pub certificate_out: Option<PathBuf>,
    /// Print one JSON object instead of a summary (no progress bar).
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug, Clone)]
pub struct FuzzArgs {
    /// The property: `theorem2` (a certified (K, β, δ) ⇒ the theorem's conclusion on every generated run:
    /// the envelope J(t) ≤ e^(−2βt)J(0) with the default `--theorem corrected`, ≤ c²e^(−2βt)J(0) with
    /// `linearised`, the decay rate of ‖ē‖ ≥ β only with `paper`) or `frame-invariance`.
    #[arg(long, value_enum)]
    pub property: PropertyArg,
    /// Number of generated cases (shrinking runs come on top).
    #[arg(long, default_value_t = 200)]
    pub budget: u32,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub formation: FormationArgs,
    /// Gain K [1/s]; default 2β/N.
    #[arg(long, allow_hyphen_values = true)]
    pub gain: Option<f64>,
    /// Decay rate β [1/s] the property demands.
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    pub beta: f64,
    /// Delay interval δ [s]; default: the δ_max that the theorem certifies for (K, β) (with `--theorem
    /// linearised`, an interval Theorem L does not certify is refused).
    #[arg(long, allow_hyphen_values = true)]
    pub delta: Option<f64>,
    /// `corrected` (Theorem 2′: delays in [--tau-lo, --tau-lo + δ], starts near the formation, judged by
    /// J(t) ≤ e^(−2βt)J(0) where Assumption 1′ holds), `linearised` (Theorem L, N ≤ 12: δ and the
    /// bound c² from its checked certificate on [--tau-lo, --tau-lo + δ]; every case starts near the
    /// formation, runs for the slow rigid mode's horizon (300–3000 s) and fails when max J(t)e^(2βt)/J(0)
    /// exceeds c²·(1 + 0.02) or the run diverges; after the cases, the greedy adversary runs 4 times on the
    /// same interval, deciding every 1, 10, 100 and 1000 steps, judged alike and part of the property;
    /// proven for the linearised loop only, so a pass is evidence near the formation, not a proof) or
    /// `paper` (Theorem 2: τ_lo drawn, decay rate judged).
    #[arg(long, default_value = "corrected", value_parser = parse_theorem)]
    pub theorem: TheoremRef,
    /// Lower delay bound τ_lo [s] of Theorem 2′'s or Theorem L's interval.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub tau_lo: f64,
    /// γ of the simulated controller (0 plants a bug: the predictor off).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub gamma: f64,
    /// Draw delays from an interval this many times wider than δ (> 1 plants a bug).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub widen: f64,
    /// Simulation step [s].
    #[arg(long, default_value_t = 0.02, allow_hyphen_values = true)]
    pub dt: f64,
    /// Also compare random sampling with the greedy adversary at the same budget, by decay rate (on
    /// τ̄ = 150 s; with `--theorem linearised` on its certified interval).
    #[arg(long)]
    pub compare: bool,
    /// Output folder for the worst case and any counterexample; default out/fuzz-<property>-<seed>.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[arg(long)]
    pub json: bool,
}
