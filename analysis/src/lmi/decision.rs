//! What one LMI solve at (K, δ) proved: the decision vocabulary that every search, the
//! command line and the checkers read. Only `ProvenFeasible` and `ProvenInfeasible` are proofs.

use crate::lmi::certificate::Certificate;
use crate::rigorous::check::Check;
use crate::sdp::{DualBound, DualBoundFailure};
use serde::Serialize;

/// The verdict of one LMI solve at (K, δ): what was proven, and the solver's numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Decision {
    /// Proven feasible (the certificate passed the rigorous check against the theorem's
    /// matrix), proven infeasible (a rigorously checked dual bound), or neither, with why.
    pub outcome: Feasibility,
    /// The solver's optimal margin t* (nondimensional); t* > 0 claims feasibility. −∞ (null
    /// in JSON) when the solver returned no primal point.
    pub solver_margin: f64,
    /// The solver's status.
    pub status: String,
    /// The solver's iterations (0 when nothing was solved).
    pub iterations: u32,
}

/// What one LMI solve proved. Only `ProvenFeasible` and `ProvenInfeasible` are proofs;
/// "infeasible" is never said of `NotProven`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum Feasibility {
    /// The solver's multipliers, mapped to SI, passed the rigorous check.
    ProvenFeasible {
        /// The certificate, in SI units.
        certificate: Certificate,
        /// Its rigorous check.
        check: Check,
    },
    /// A dual bound (`docs/lmi-infeasibility.md`) proves that no multipliers of the solved
    /// system with every entry below `bound.radius` in magnitude (nondimensional, X1's weight
    /// normalised to 1) make every block negative definite.
    ProvenInfeasible {
        /// The proven dual bound.
        bound: DualBound,
    },
    /// Neither: see the reason.
    NotProven {
        /// Why nothing was proven.
        why: NotProvenReason,
    },
}

/// Why a solve proved neither feasibility nor infeasibility.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum NotProvenReason {
    /// δ > 2τ̄: the interval does not fit the delay frame; nothing was solved.
    OutsideFrame,
    /// The solver's margin t* > 0, but its certificate failed the rigorous check.
    CheckFailed {
        /// The failed check.
        check: Check,
    },
    /// t* ≤ 0 (or no primal point), and the dual bound was not proven.
    DualBoundNotProven {
        /// Why the bound failed.
        failure: DualBoundFailure,
    },
    /// The solver returned neither a primal point nor usable multipliers.
    NoSolution,
}

impl std::fmt::Display for NotProvenReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NotProvenReason::OutsideFrame => write!(f, "outside the delay frame (delta > 2 tau_mean)"),
            NotProvenReason::CheckFailed { .. } => {
                write!(f, "the solver claimed feasibility but its certificate failed the rigorous check")
            }
            NotProvenReason::DualBoundNotProven { failure } => write!(f, "no dual bound proven: {failure}"),
            NotProvenReason::NoSolution => write!(f, "the solver returned no usable point or multipliers"),
        }
    }
}

impl Feasibility {
    /// The evidence at a point that is not proven feasible (`None` if it is).
    pub fn upper_evidence(&self) -> Option<UpperEvidence> {
        match self {
            Feasibility::ProvenFeasible { .. } => None,
            Feasibility::ProvenInfeasible { bound } => Some(UpperEvidence::ProvenInfeasible { bound: *bound }),
            Feasibility::NotProven { why } => Some(UpperEvidence::NotProven { why: why.clone() }),
        }
    }
}

/// What is known at the upper end of a δ bracket: the first δ above the last proven feasible
/// one is either proven infeasible (with the dual bound's radius R) or not proven (why).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum UpperEvidence {
    /// Proven infeasible by a rigorously checked dual bound.
    ProvenInfeasible {
        /// The proven dual bound.
        bound: DualBound,
    },
    /// Not proven either way.
    NotProven {
        /// Why nothing was proven.
        why: NotProvenReason,
    },
}

impl UpperEvidence {
    /// Whether the upper end is proven infeasible.
    pub fn is_proven_infeasible(&self) -> bool {
        matches!(self, UpperEvidence::ProvenInfeasible { .. })
    }
}

/// The upper end of a δ bracket, with its evidence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UpperEnd {
    /// δ (s).
    pub delta: f64,
    /// What is known at δ.
    pub evidence: UpperEvidence,
}

impl Decision {
    /// The decision at a δ that does not fit the delay frame (δ > 2τ̄): nothing solved,
    /// nothing proven.
    pub fn outside_frame() -> Self {
        Self {
            outcome: Feasibility::NotProven { why: NotProvenReason::OutsideFrame },
            solver_margin: f64::NEG_INFINITY,
            status: "delta > 2 tau_mean: outside the delay frame".into(),
            iterations: 0,
        }
    }

    /// True only when the certificate passed the rigorous check.
    pub fn is_proven_feasible(&self) -> bool {
        matches!(self.outcome, Feasibility::ProvenFeasible { .. })
    }

    /// True only when a dual bound proved the LMI infeasible.
    pub fn is_proven_infeasible(&self) -> bool {
        matches!(self.outcome, Feasibility::ProvenInfeasible { .. })
    }

    /// The checked certificate, when proven feasible.
    pub fn certificate(&self) -> Option<&Certificate> {
        match &self.outcome {
            Feasibility::ProvenFeasible { certificate, .. } => Some(certificate),
            _ => None,
        }
    }

    /// The rigorous check of the primal certificate, when one was run (t* > 0).
    pub fn check(&self) -> Option<&Check> {
        match &self.outcome {
            Feasibility::ProvenFeasible { check, .. }
            | Feasibility::NotProven { why: NotProvenReason::CheckFailed { check } } => Some(check),
            _ => None,
        }
    }
}
