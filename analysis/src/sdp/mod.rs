//! A small SDP front end over Clarabel's PSD cones.
//!
//! Build a problem from scalar variables ([`Var`]), symmetric matrix variables
//! ([`SymVar`]), affine symmetric matrix expressions ([`Lmi`], `M = F0 + Σ_k x_k F_k`)
//! constrained `M ⪰ 0`, linear equalities and inequalities, and a linear objective;
//! then [`SdpProblem::solve`] returns a typed [`SdpOutcome`].
//!
//! Conventions (all checked against Clarabel 0.11's source):
//! * Clarabel solves `min qᵀx  s.t.  b − A x ∈ K`. Equalities are zero-cone rows,
//!   `≤` constraints non-negative-cone rows, and each LMI one PSD-triangle cone whose
//!   slack is `svec(M(x))`: `b = svec(F0)`, column `k` of `A` is `−svec(F_k)`.
//! * `svec` is the scaled upper triangle in column-major order,
//!   `(0,0), (0,1), (1,1), (0,2), (1,2), (2,2), …`, off-diagonals multiplied by √2, so
//!   that `svec(X)ᵀsvec(Y) = ⟨X, Y⟩`.
//! * Duals: the Lagrangian is
//!   `cᵀx − Σ_i ⟨M_i(x), Z_i⟩ − Σ_j λ_j (r_j − a_jᵀx) − Σ_e y_e (h_e − g_eᵀx)`
//!   with `Z_i ⪰ 0`, `λ ≥ 0`, `y` free ([`DualSolution`]).
//!
//! Nothing here turns "almost solved" into "solved": Clarabel's reduced-accuracy and
//! limit statuses come back as [`SdpOutcome::Inaccurate`], an infeasibility
//! certificate as [`SdpOutcome::Infeasible`] with a [`InfeasibilityCertificate::check`]
//! that recomputes its residuals from the problem data.
//!
//! Bad input never panics: builder methods record the first error, and `solve`
//! returns [`SdpOutcome::Failed`] (see [`SdpProblem::validate`] for the typed
//! [`SdpError`]). A panic inside Clarabel is caught and reported as `Failed` too.

mod dual_bound;
mod lmi;
mod outcome;
mod problem;
mod settings;
mod solve;
#[cfg(any(test, feature = "fixtures"))]
pub mod synthetic;
#[cfg(test)]
mod synthetic_tests;

pub use dual_bound::{prove_dual_bound, DualBound, DualBoundFailure, SHIFT_TOLERANCE};
pub use lmi::Lmi;
pub use outcome::{CertificateCheck, DualSolution, InfeasibilityCertificate, SdpOutcome};
pub use problem::{AssemblyStats, SdpProblem};
pub use settings::{KktSolver, SdpSettings};

/// A scalar decision variable: an index into the problem's variables.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var(pub usize);

impl Var {
    /// The marker [`SymVar::entry`] returns for indices out of range; any use of it
    /// makes the problem invalid.
    pub const INVALID: Var = Var(usize::MAX);
}

/// A symmetric `dim × dim` matrix variable: `dim(dim+1)/2` scalar variables, one per
/// entry of the upper triangle.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SymVar {
    dim: usize,
    /// Upper triangle, column-major: entry (i, j), i <= j, at `j(j+1)/2 + i`.
    vars: Vec<Var>,
}

impl SymVar {
    pub(crate) fn new(dim: usize, first: usize) -> SymVar {
        let len = dim * (dim + 1) / 2;
        SymVar { dim, vars: (first..first + len).map(Var).collect() }
    }

    /// The matrix size `dim`.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The variable of entry `(i, j)` (either order). Out of range gives
    /// [`Var::INVALID`], which makes any problem using it fail validation.
    pub fn entry(&self, i: usize, j: usize) -> Var {
        self.try_entry(i, j).unwrap_or(Var::INVALID)
    }

    /// The variable of entry `(i, j)`, or `None` if out of range.
    pub fn try_entry(&self, i: usize, j: usize) -> Option<Var> {
        if i >= self.dim || j >= self.dim {
            return None;
        }
        let (i, j) = if i <= j { (i, j) } else { (j, i) };
        Some(self.vars[j * (j + 1) / 2 + i])
    }

    /// All variables, upper triangle in column-major order.
    pub fn vars(&self) -> &[Var] {
        &self.vars
    }

    /// The symmetric matrix of this variable's values in `x`; `None` if `x` is too short.
    pub fn value(&self, x: &[f64]) -> Option<nalgebra::DMatrix<f64>> {
        let mut m = nalgebra::DMatrix::zeros(self.dim, self.dim);
        for j in 0..self.dim {
            for i in 0..=j {
                let v = *x.get(self.vars[j * (j + 1) / 2 + i].0)?;
                m[(i, j)] = v;
                m[(j, i)] = v;
            }
        }
        Some(m)
    }
}

/// Identifies an LMI constraint of a problem (in the order added).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LmiId(pub usize);

/// Why a problem cannot be solved as given.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SdpError {
    /// A NaN or infinite coefficient, constant or right-hand side.
    #[error("non-finite value {value} in {context}")]
    NonFinite {
        /// Where it was given.
        context: String,
        /// The value.
        value: f64,
    },
    /// A variable that the problem does not have (or [`Var::INVALID`]).
    #[error("variable {var} out of range ({num_vars} variables) in {context}")]
    VarOutOfRange {
        /// Where it was used.
        context: String,
        /// Its index.
        var: usize,
        /// The problem's number of variables (0 when reported by an LMI, which does not know it).
        num_vars: usize,
    },
    /// An LMI entry outside the matrix.
    #[error("entry ({i}, {j}) out of range for a {dim}x{dim} LMI")]
    IndexOutOfRange {
        /// The row.
        i: usize,
        /// The column.
        j: usize,
        /// The LMI's size.
        dim: usize,
    },
    /// A [`Lmi::sym_block`] that does not fit the LMI.
    #[error("block of size {size} at ({row0}, {col0}) does not fit a {dim}x{dim} LMI")]
    BlockOutOfRange {
        /// The block's first row.
        row0: usize,
        /// The block's first column.
        col0: usize,
        /// The block's size.
        size: usize,
        /// The LMI's size.
        dim: usize,
    },
    /// An off-diagonal [`Lmi::sym_block`] that overlaps the diagonal.
    #[error("off-diagonal block of size {size} at ({row0}, {col0}) overlaps the diagonal")]
    BlockOverlapsDiagonal {
        /// The block's first row.
        row0: usize,
        /// The block's first column.
        col0: usize,
        /// The block's size.
        size: usize,
    },
    /// An LMI of size 0.
    #[error("LMI of dimension 0")]
    EmptyLmi,
    /// No variables, no constraints, or no variable in any constraint (or an unbounded
    /// objective: a variable with a cost in no constraint).
    #[error("empty problem: {0}")]
    Empty(&'static str),
    /// A size beyond Clarabel's index types (what overflowed).
    #[error("too large for Clarabel's index types: {0}")]
    TooLarge(&'static str),
    /// Invalid settings, or a certificate that does not match the problem.
    #[error("invalid settings: {0}")]
    Settings(String),
}

#[cfg(test)]
mod tests;
