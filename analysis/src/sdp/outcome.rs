//! Results: solutions, dual multipliers, infeasibility certificates.

use nalgebra::DMatrix;

use super::{LmiId, SdpError, SdpProblem};

/// Dual multipliers, one per constraint, in the order the constraints were added:
/// `lmi[i] = Z_i ⪰ 0` (symmetric, `dim × dim`), `le[j] = λ_j ≥ 0`, `eq[e] = y_e` (free).
/// See the module docs for the Lagrangian they belong to.
#[derive(Clone, Debug, PartialEq)]
pub struct DualSolution {
    /// `Z_i ⪰ 0`, one per LMI.
    pub lmi: Vec<DMatrix<f64>>,
    /// `λ_j ≥ 0`, one per `≤` row.
    pub le: Vec<f64>,
    /// `y_e` (free), one per equality.
    pub eq: Vec<f64>,
}

impl DualSolution {
    /// The dual matrix `Z` of LMI `id`; `None` if there is no such LMI.
    pub fn dual_matrix(&self, id: LmiId) -> Option<&DMatrix<f64>> {
        self.lmi.get(id.0)
    }
}

/// What Clarabel concluded. "Almost" statuses and iteration/time limits are never
/// reported as `Solved` or `Infeasible`.
#[derive(Clone, Debug, PartialEq)]
pub enum SdpOutcome {
    /// Clarabel's `Solved`: primal and dual feasible to tolerance, gap closed.
    /// `x` has one entry per problem variable; `duals` are the optimal multipliers.
    Solved {
        /// The primal point.
        x: Vec<f64>,
        /// The primal objective `cᵀx`.
        primal: f64,
        /// The dual objective.
        dual: f64,
        /// Clarabel's iterations.
        iterations: u32,
        /// Clarabel's solve time (s).
        solve_time: f64,
        /// The optimal multipliers.
        duals: DualSolution,
    },
    /// Clarabel's `PrimalInfeasible`, with the dual ray it found.
    Infeasible {
        /// The dual ray.
        certificate: InfeasibilityCertificate,
        /// Clarabel's iterations.
        iterations: u32,
    },
    /// Anything short of a definite answer with a usable last iterate: `AlmostSolved`,
    /// `AlmostPrimalInfeasible`, `MaxIterations`, `MaxTime`, `InsufficientProgress`,
    /// `NumericalError` (the status names are Clarabel's).
    Inaccurate {
        /// Clarabel's status name.
        status: String,
        /// The last primal iterate.
        x: Vec<f64>,
        /// Its primal objective.
        primal: f64,
        /// The last dual objective.
        dual: f64,
        /// Clarabel's iterations.
        iterations: u32,
        /// The last dual iterate.
        duals: DualSolution,
    },
    /// No usable result: invalid input or settings, an unbounded objective
    /// (`DualInfeasible`/`AlmostDualInfeasible`), non-finite iterates, or a solver panic.
    Failed {
        /// What went wrong.
        reason: String,
    },
}

impl SdpOutcome {
    /// Whether Clarabel reported `Solved`.
    pub fn is_solved(&self) -> bool {
        matches!(self, SdpOutcome::Solved { .. })
    }

    /// Whether Clarabel reported `PrimalInfeasible` (with a certificate; see
    /// [`InfeasibilityCertificate::check`]).
    pub fn is_infeasible(&self) -> bool {
        matches!(self, SdpOutcome::Infeasible { .. })
    }

    /// The primal point, for `Solved` and `Inaccurate`.
    pub fn x(&self) -> Option<&[f64]> {
        match self {
            SdpOutcome::Solved { x, .. } | SdpOutcome::Inaccurate { x, .. } => Some(x),
            _ => None,
        }
    }

    /// The dual matrix `Z` of an LMI: the optimal multiplier for `Solved`, the last
    /// iterate for `Inaccurate`, the certificate's matrix for `Infeasible`.
    pub fn dual_matrix(&self, id: LmiId) -> Option<&DMatrix<f64>> {
        self.duals().and_then(|d| d.dual_matrix(id))
    }

    /// The dual multipliers: optimal (`Solved`), the last iterate (`Inaccurate`), or the
    /// Farkas ray (`Infeasible`); `None` for `Failed`.
    pub fn duals(&self) -> Option<&DualSolution> {
        match self {
            SdpOutcome::Solved { duals, .. } | SdpOutcome::Inaccurate { duals, .. } => Some(duals),
            SdpOutcome::Infeasible { certificate, .. } => Some(&certificate.duals),
            SdpOutcome::Failed { .. } => None,
        }
    }

    /// Clarabel's iterations; `None` for `Failed`.
    pub fn iterations(&self) -> Option<u32> {
        match self {
            SdpOutcome::Solved { iterations, .. }
            | SdpOutcome::Inaccurate { iterations, .. }
            | SdpOutcome::Infeasible { iterations, .. } => Some(*iterations),
            SdpOutcome::Failed { .. } => None,
        }
    }

    /// Clarabel's status name (or `"Failed"`).
    pub fn status(&self) -> &str {
        match self {
            SdpOutcome::Solved { .. } => "Solved",
            SdpOutcome::Infeasible { .. } => "PrimalInfeasible",
            SdpOutcome::Inaccurate { status, .. } => status,
            SdpOutcome::Failed { .. } => "Failed",
        }
    }
}

/// A Farkas certificate of primal infeasibility: `Z_i ⪰ 0`, `λ ≥ 0`, `y` with
///
/// * `Σ_i ⟨F_k^i, Z_i⟩ − Σ_j λ_j a_jk − Σ_e y_e g_ek = 0` for every variable `k`, and
/// * `Σ_i ⟨F_0^i, Z_i⟩ + Σ_j λ_j r_j + Σ_e y_e h_e < 0`,
///
/// for LMIs `F_0^i + Σ_k x_k F_k^i ⪰ 0`, rows `a_jᵀx ≤ r_j`, `g_eᵀx = h_e`. Any feasible
/// `x` would make `Σ ⟨M_i(x), Z_i⟩ + Σ λ_j (r_j − a_jᵀx) + Σ y_e (h_e − g_eᵀx)` both
/// `≥ 0` (each term is) and equal to the (negative) second line.
#[derive(Clone, Debug, PartialEq)]
pub struct InfeasibilityCertificate {
    /// The multipliers `(Z, λ, y)` of the ray.
    pub duals: DualSolution,
}

/// The certificate's numbers recomputed from the problem, after scaling it so that the
/// value `Σ⟨F_0,Z⟩ + λᵀr + yᵀh` is −1 (if it is negative at all).
#[derive(Clone, Debug, PartialEq)]
pub struct CertificateCheck {
    /// The value before normalisation: must be negative.
    pub raw_value: f64,
    /// `max_k |Σ_i ⟨F_k^i, Z_i⟩ − Σ_j λ_j a_jk − Σ_e y_e g_ek|` after normalisation.
    pub max_residual: f64,
    /// The smallest eigenvalue over all normalised `Z_i` (`+∞` if there are no LMIs).
    pub min_eigenvalue: f64,
    /// The smallest normalised `λ_j` (`+∞` if there are no `≤` rows).
    pub min_multiplier: f64,
}

impl CertificateCheck {
    /// `raw_value < 0`, `Z_i ⪰ −tol·I`, `λ ≥ −tol`, residuals `≤ tol`.
    pub fn is_valid(&self, tol: f64) -> bool {
        self.raw_value < 0.0 && self.max_residual <= tol && self.min_eigenvalue >= -tol && self.min_multiplier >= -tol
    }

    /// With exact `Z_i ⪰ 0`, `λ ≥ 0` and residual vector ρ, a feasible `x` would satisfy
    /// `0 ≤ −1 + ρᵀx`: so no feasible point has `‖x‖₁ < 1 / max|ρ_k|` (this radius).
    pub fn excluded_radius(&self) -> f64 {
        if self.max_residual == 0.0 {
            f64::INFINITY
        } else {
            1.0 / self.max_residual
        }
    }
}

impl InfeasibilityCertificate {
    /// Recomputes the certificate's residuals from `problem`'s data (not from anything
    /// Clarabel reported).
    pub fn check(&self, problem: &SdpProblem) -> Result<CertificateCheck, SdpError> {
        problem.validate()?;
        let d = &self.duals;
        if d.lmi.len() != problem.lmis.len() || d.le.len() != problem.les.len() || d.eq.len() != problem.eqs.len() {
            return Err(SdpError::Settings("certificate does not match the problem's constraints".into()));
        }
        let mut value = 0.0;
        let mut grad = vec![0.0; problem.num_vars];
        for (lmi, z) in problem.lmis.iter().zip(&d.lmi) {
            if z.nrows() != lmi.dim() || z.ncols() != lmi.dim() {
                return Err(SdpError::Settings("certificate matrix of the wrong size".into()));
            }
            value += lmi.constant_matrix().dot(z);
            for (k, v) in lmi.adjoint_terms(z) {
                grad[k] += v;
            }
        }
        for (row, &l) in problem.les.iter().zip(&d.le) {
            value += l * row.rhs;
            for &(k, a) in &row.terms {
                grad[k] -= l * a;
            }
        }
        for (row, &y) in problem.eqs.iter().zip(&d.eq) {
            value += y * row.rhs;
            for &(k, a) in &row.terms {
                grad[k] -= y * a;
            }
        }
        let scale = if value < 0.0 { -1.0 / value } else { 1.0 };
        let max_residual = grad.iter().fold(0.0f64, |m, g| m.max((g * scale).abs()));
        let min_eigenvalue = d
            .lmi
            .iter()
            .map(|z| {
                let sym = (z + z.transpose()) * 0.5;
                sym.symmetric_eigenvalues().min() * scale
            })
            .fold(f64::INFINITY, f64::min);
        let min_multiplier = d.le.iter().map(|l| l * scale).fold(f64::INFINITY, f64::min);
        Ok(CertificateCheck { raw_value: value, max_residual, min_eigenvalue, min_multiplier })
    }
}
