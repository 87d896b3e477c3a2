//! Lemma 2: the delayed loop (1) + (6) with γ = 1 equals the delay-free interconnection
//! (11)/(25), `q̄̇ = −N K ē + (δK/2) B1 ω̄ + K B2 ρ̄`, with `η = (ω̄, ρ̄) = Δ y` and `‖Δ‖ ≤ 1`.
//!
//! Route: simulate the delayed loop (models crate), recompute every signal of the proof from
//! the record alone ([`signals`]), check (15), (16), (25), (26) pointwise with the printed
//! matrices (analysis crate), integrate (25) with Dopri5 driven by the recorded η ([`ode`]),
//! and measure the gain claim of (20) in every global frame ([`gain`]), also under delays
//! chosen by an adversary ([`adversary`]).

pub mod adversary;
pub mod check;
pub mod gain;
pub mod ode;
pub mod run;
pub mod signals;

use nalgebra::DMatrix;
use pfc_models::{Formation, ModelError};
use serde::Serialize;
use thiserror::Error;

/// Why a Lemma 2 check could not run.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Lemma2Error {
    /// The simulator (models crate) rejected the run.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The analysis crate failed to build the matrices of (13).
    #[error(transparent)]
    Analysis(#[from] pfc_analysis::AnalysisError),
    /// The H of Assumption 1 is not a finite number > 0.
    #[error("H of Assumption 1 must be a finite number > 0, got {0}")]
    AssumptionH(f64),
    /// An agent (index 0-based like every index of the API; the message numbers agents from 1
    /// as the paper does) sits at the formation's centroid, so h_i = 0 and ρ_i of (18) is undefined.
    #[error("agent {} sits at the formation's centroid: h_i = 0 and ρ_i of (18) is undefined", .0 + 1)]
    CentroidAgent(usize),
    /// The run did not record its delays, so the signals of the proof cannot be recomputed.
    #[error("the run did not record its delays (use SimOptions {{ record_delays: true }})")]
    DelaysNotRecorded,
    /// The run's γ is not 1: Lemma 2 is about the predictor.
    #[error("the run has gamma = {0}; Lemma 2 is about the predictor, γ = 1")]
    NotPredictor(f64),
    /// δ = τ_hi − τ_lo is not > 0, so ω of (17) is undefined.
    #[error("δ = τ_hi - τ_lo must be > 0 (ω of (17) divides by it), got {0}")]
    NoDelayInterval(f64),
    /// A matrix of (13) has the wrong shape for the formation.
    #[error("matrix {name} is {rows}x{cols}, expected {expected_rows}x{expected_cols}")]
    MatrixShape {
        /// The matrix's name in (13).
        name: &'static str,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
        /// The rows the formation's size requires.
        expected_rows: usize,
        /// The columns the formation's size requires.
        expected_cols: usize,
    },
    /// Dopri5 failed to integrate the delay-free model (25), or returned no output.
    #[error("the delay-free model could not be integrated: {0}")]
    Ode(String),
    /// A setting has too few entries (budgets, or fewer than two `ode_dts` for a convergence study).
    #[error("{what} needs at least {min}, got {got}")]
    TooFew {
        /// The setting's name.
        what: &'static str,
        /// The smallest allowed count.
        min: usize,
        /// The count given.
        got: usize,
    },
}

/// The result of a Lemma 2 check.
pub type Result<T> = std::result::Result<T, Lemma2Error>;

pub use check::{check, check_with, Lemma2Setup};

/// Which α the proof's "computed assuming no delays" means (the same for every agent).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AlphaReading {
    /// `argmin_α J` of the current positions `q(t)`.
    Current,
    /// `argmin_α J` of the mid-delay positions `½(q(t − τ_lo) + q(t − τ_hi))`.
    MidDelay,
}

impl AlphaReading {
    /// Both readings, in the order the report shows them.
    pub const BOTH: [Self; 2] = [Self::Current, Self::MidDelay];

    /// The reading as the report prints it.
    pub fn label(self) -> &'static str {
        match self {
            Self::Current => "current positions",
            Self::MidDelay => "mid-delay positions",
        }
    }

    /// The reading as a snake_case key, for number names and file names.
    pub fn key(self) -> &'static str {
        match self {
            Self::Current => "current",
            Self::MidDelay => "mid_delay",
        }
    }
}

/// The matrices of (13) that (25) and (26) use. [`Matrices::printed`] takes them from the
/// analysis crate; tests plant bugs by editing entries.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrices {
    /// (13): `B1`, 2N̄ × 2N̄.
    pub b1: DMatrix<f64>,
    /// (13): `B2`, 2N̄ × 2N.
    pub b2: DMatrix<f64>,
    /// (13): `D`, N × 2N̄.
    pub d: DMatrix<f64>,
}

impl Matrices {
    /// The matrices as printed, for a formation and H.
    pub fn printed(formation: &Formation, h: f64) -> Result<Self> {
        let l = pfc_analysis::Lemma2::new(formation, h)?;
        Ok(Self { b1: l.b1.mid, b2: l.b2.mid, d: l.d.mid })
    }

    /// Checks the shapes against N.
    pub fn validate(&self, n: usize) -> Result<()> {
        let pairs = n * (n - 1);
        for (name, m, rows, cols) in
            [("B1", &self.b1, 2 * pairs, 2 * pairs), ("B2", &self.b2, 2 * pairs, 2 * n), ("D", &self.d, n, 2 * pairs)]
        {
            if m.shape() != (rows, cols) {
                return Err(Lemma2Error::MatrixShape {
                    name,
                    rows: m.nrows(),
                    cols: m.ncols(),
                    expected_rows: rows,
                    expected_cols: cols,
                });
            }
        }
        Ok(())
    }
}
