//! Affine symmetric matrices `M = F0 + Σ_k x_k F_k`.

use super::{SdpError, SymVar, Var};

/// An affine symmetric matrix `M = F0 + Σ_k x_k F_k` of size `dim`, stored sparsely as
/// upper-triangle entries. Entries added twice accumulate.
#[derive(Clone, Debug, PartialEq)]
pub struct Lmi {
    dim: usize,
    /// `(i, j, value)` with `i <= j`: adds `value` to `M_ij` (and `M_ji`).
    pub(crate) constants: Vec<(u32, u32, f64)>,
    /// `(i, j, var, coef)` with `i <= j`: adds `coef·x_var` to `M_ij` (and `M_ji`).
    pub(crate) terms: Vec<(u32, u32, usize, f64)>,
    /// The first invalid input, reported when the LMI is used.
    pub(crate) error: Option<SdpError>,
}

impl Lmi {
    /// The zero `dim × dim` LMI; `dim = 0` (or beyond `u32`) is recorded as its error.
    pub fn new(dim: usize) -> Self {
        let error = if dim == 0 {
            Some(SdpError::EmptyLmi)
        } else if dim > u32::MAX as usize {
            Some(SdpError::TooLarge("LMI dimension"))
        } else {
            None
        };
        Lmi { dim, constants: Vec::new(), terms: Vec::new(), error }
    }

    /// The matrix size.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The first invalid input given to this LMI, if any.
    pub fn error(&self) -> Option<&SdpError> {
        self.error.as_ref()
    }

    fn fail(&mut self, e: SdpError) {
        if self.error.is_none() {
            self.error = Some(e);
        }
    }

    fn place(&mut self, i: usize, j: usize, value: f64, what: &str) -> Option<(u32, u32)> {
        if i >= self.dim || j >= self.dim {
            self.fail(SdpError::IndexOutOfRange { i, j, dim: self.dim });
            return None;
        }
        if !value.is_finite() {
            self.fail(SdpError::NonFinite { context: format!("LMI {what} at ({i}, {j})"), value });
            return None;
        }
        let (i, j) = if i <= j { (i, j) } else { (j, i) };
        Some((i as u32, j as u32))
    }

    /// Adds `value` to `M_ij` and `M_ji` (once if `i == j`).
    pub fn constant(&mut self, i: usize, j: usize, value: f64) {
        if let Some((i, j)) = self.place(i, j, value, "constant") {
            if value != 0.0 {
                self.constants.push((i, j, value));
            }
        }
    }

    /// Adds `coef·x_var` to `M_ij` and `M_ji` (once if `i == j`).
    pub fn term(&mut self, i: usize, j: usize, var: Var, coef: f64) {
        if var == Var::INVALID {
            self.fail(SdpError::VarOutOfRange { context: format!("LMI term at ({i}, {j})"), var: var.0, num_vars: 0 });
            return;
        }
        if let Some((i, j)) = self.place(i, j, coef, "coefficient") {
            if coef != 0.0 {
                self.terms.push((i, j, var.0, coef));
            }
        }
    }

    /// Adds `coef·S` as the block with top-left corner `(row0, col0)`: on the diagonal
    /// (`row0 == col0`) a symmetric block; elsewhere the block and, by symmetry, its
    /// transpose at `(col0, row0)`. An off-diagonal block must not overlap the diagonal.
    pub fn sym_block(&mut self, row0: usize, col0: usize, s: &SymVar, coef: f64) {
        let d = s.dim();
        let fits =
            row0.checked_add(d).is_some_and(|r| r <= self.dim) && col0.checked_add(d).is_some_and(|c| c <= self.dim);
        if !fits {
            self.fail(SdpError::BlockOutOfRange { row0, col0, size: d, dim: self.dim });
            return;
        }
        if !coef.is_finite() {
            self.fail(SdpError::NonFinite {
                context: format!("sym_block coefficient at ({row0}, {col0})"),
                value: coef,
            });
            return;
        }
        if row0 == col0 {
            for j in 0..d {
                for i in 0..=j {
                    self.term(row0 + i, col0 + j, s.entry(i, j), coef);
                }
            }
        } else {
            if row0 < col0 + d && col0 < row0 + d {
                self.fail(SdpError::BlockOverlapsDiagonal { row0, col0, size: d });
                return;
            }
            for j in 0..d {
                for i in 0..d {
                    self.term(row0 + i, col0 + j, s.entry(i, j), coef);
                }
            }
        }
    }

    /// `M(x)` as a dense symmetric matrix (`None` if `x` is too short for a variable used).
    pub fn evaluate(&self, x: &[f64]) -> Option<nalgebra::DMatrix<f64>> {
        let mut m = self.constant_matrix();
        for &(i, j, v, c) in &self.terms {
            let add = c * *x.get(v)?;
            m[(i as usize, j as usize)] += add;
            if i != j {
                m[(j as usize, i as usize)] += add;
            }
        }
        Some(m)
    }

    /// `F0` as a dense symmetric matrix.
    pub fn constant_matrix(&self) -> nalgebra::DMatrix<f64> {
        let mut m = nalgebra::DMatrix::zeros(self.dim, self.dim);
        for &(i, j, c) in &self.constants {
            m[(i as usize, j as usize)] += c;
            if i != j {
                m[(j as usize, i as usize)] += c;
            }
        }
        m
    }

    /// `⟨F_k, Z⟩` for every variable `k` that appears, as `(k, value)` pairs in term
    /// order (a variable may appear more than once; sum them), for a symmetric `Z`.
    pub fn adjoint_terms<'a>(&'a self, z: &'a nalgebra::DMatrix<f64>) -> impl Iterator<Item = (usize, f64)> + 'a {
        self.terms.iter().map(move |&(i, j, v, c)| {
            let (i, j) = (i as usize, j as usize);
            let zij = if i == j { z[(i, i)] } else { z[(i, j)] + z[(j, i)] };
            (v, c * zij)
        })
    }

    /// Variables used by this LMI (with repetitions).
    pub fn vars(&self) -> impl Iterator<Item = Var> + '_ {
        self.terms.iter().map(|t| Var(t.2))
    }
}
