//! The problem builder.

use super::{Lmi, LmiId, SdpError, SdpOutcome, SdpSettings, SymVar, Var};

/// A linear row `Σ a_k x_k (= or ≤) rhs`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Row {
    pub terms: Vec<(usize, f64)>,
    pub rhs: f64,
}

/// An SDP: minimise `cᵀx` subject to LMIs `M_i(x) ⪰ 0`, equalities and `≤` rows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SdpProblem {
    pub(crate) num_vars: usize,
    pub(crate) lmis: Vec<Lmi>,
    pub(crate) eqs: Vec<Row>,
    pub(crate) les: Vec<Row>,
    pub(crate) objective: Vec<(usize, f64)>,
    pub(crate) error: Option<SdpError>,
}

impl SdpProblem {
    /// An empty problem.
    pub fn new() -> Self {
        Self::default()
    }

    /// A new scalar variable.
    pub fn add_var(&mut self) -> Var {
        self.num_vars += 1;
        Var(self.num_vars - 1)
    }

    /// A symmetric `dim × dim` matrix variable (`dim(dim+1)/2` new scalar variables).
    pub fn add_sym(&mut self, dim: usize) -> SymVar {
        let s = SymVar::new(dim, self.num_vars);
        self.num_vars += s.vars().len();
        s
    }

    /// Adds the constraint `M ⪰ 0`. An invalid LMI is kept (so ids stay in order) and
    /// makes `solve` fail with its error.
    pub fn add_psd(&mut self, lmi: Lmi) -> LmiId {
        self.lmis.push(lmi);
        LmiId(self.lmis.len() - 1)
    }

    fn row(&mut self, terms: &[(Var, f64)], rhs: f64, what: &str) -> Row {
        if !rhs.is_finite() {
            self.fail(SdpError::NonFinite { context: format!("{what} right-hand side"), value: rhs });
        }
        for &(v, a) in terms {
            if !a.is_finite() {
                self.fail(SdpError::NonFinite { context: format!("{what} coefficient of x{}", v.0), value: a });
            }
        }
        Row { terms: terms.iter().map(|&(v, a)| (v.0, a)).collect(), rhs }
    }

    /// Adds `Σ a x = rhs`.
    pub fn add_eq(&mut self, terms: &[(Var, f64)], rhs: f64) {
        let r = self.row(terms, rhs, "equality");
        self.eqs.push(r);
    }

    /// Adds `Σ a x ≤ rhs`.
    pub fn add_le(&mut self, terms: &[(Var, f64)], rhs: f64) {
        let r = self.row(terms, rhs, "inequality");
        self.les.push(r);
    }

    /// Sets the objective `min Σ c x` (replacing any previous one; repeated variables add).
    pub fn minimize(&mut self, terms: &[(Var, f64)]) {
        for &(v, c) in terms {
            if !c.is_finite() {
                self.fail(SdpError::NonFinite { context: format!("objective coefficient of x{}", v.0), value: c });
            }
        }
        self.objective = terms.iter().map(|&(v, c)| (v.0, c)).collect();
    }

    /// The number of scalar variables.
    pub fn num_vars(&self) -> usize {
        self.num_vars
    }

    /// The number of LMI constraints.
    pub fn num_lmis(&self) -> usize {
        self.lmis.len()
    }

    /// The number of equalities.
    pub fn num_eqs(&self) -> usize {
        self.eqs.len()
    }

    /// The number of `≤` rows.
    pub fn num_les(&self) -> usize {
        self.les.len()
    }

    /// The LMI behind an id.
    pub fn lmi(&self, id: LmiId) -> Option<&Lmi> {
        self.lmis.get(id.0)
    }

    /// Objective coefficients as a dense vector of length `num_vars` (repeats summed).
    pub fn objective_vector(&self) -> Vec<f64> {
        let mut c = vec![0.0; self.num_vars];
        for &(v, a) in &self.objective {
            if let Some(x) = c.get_mut(v) {
                *x += a;
            }
        }
        c
    }

    fn fail(&mut self, e: SdpError) {
        if self.error.is_none() {
            self.error = Some(e);
        }
    }

    /// Checks everything `solve` needs: finite data, variables and indices in range,
    /// at least one variable and one constraint.
    pub fn validate(&self) -> Result<(), SdpError> {
        if let Some(e) = &self.error {
            return Err(e.clone());
        }
        if self.num_vars == 0 {
            return Err(SdpError::Empty("no variables"));
        }
        if self.lmis.is_empty() && self.eqs.is_empty() && self.les.is_empty() {
            return Err(SdpError::Empty("no constraints"));
        }
        let n = self.num_vars;
        let check = |v: usize, context: &dyn Fn() -> String| {
            if v >= n {
                Err(SdpError::VarOutOfRange { context: context(), var: v, num_vars: n })
            } else {
                Ok(())
            }
        };
        for (k, lmi) in self.lmis.iter().enumerate() {
            if let Some(e) = &lmi.error {
                return Err(e.clone());
            }
            for &(_, _, v, _) in &lmi.terms {
                check(v, &|| format!("LMI {k}"))?;
            }
        }
        for (k, r) in self.eqs.iter().enumerate() {
            for &(v, _) in &r.terms {
                check(v, &|| format!("equality {k}"))?;
            }
        }
        for (k, r) in self.les.iter().enumerate() {
            for &(v, _) in &r.terms {
                check(v, &|| format!("inequality {k}"))?;
            }
        }
        for &(v, _) in &self.objective {
            check(v, &|| "objective".to_string())?;
        }
        Ok(())
    }

    /// Builds Clarabel's data (without solving) and reports its size: what dominates
    /// solve time is `kkt_block_entries`, the sum over PSD cones of `d²` with
    /// `d = n(n+1)/2` (each cone's dense Hessian block in the KKT matrix).
    pub fn assembly_stats(&self) -> Result<AssemblyStats, SdpError> {
        self.validate()?;
        let a = super::solve::assemble(self)?;
        let kkt_block_entries = self
            .lmis
            .iter()
            .map(|l| {
                let d = l.dim() * (l.dim() + 1) / 2;
                d * d
            })
            .sum();
        Ok(AssemblyStats {
            rows: a.a.m,
            columns: a.a.n,
            nonzeros: a.a.nzval.len(),
            psd_cones: self.lmis.len(),
            largest_psd_cone: self.lmis.iter().map(|l| l.dim()).max().unwrap_or(0),
            kkt_block_entries,
        })
    }

    /// Solves with Clarabel. Never panics; see [`SdpOutcome`].
    pub fn solve(&self, settings: &SdpSettings) -> SdpOutcome {
        super::solve::solve(self, settings)
    }
}

/// Size of the data handed to Clarabel (see [`SdpProblem::assembly_stats`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AssemblyStats {
    /// Constraint rows (equalities, inequalities, svec entries of every LMI).
    pub rows: usize,
    /// Variables that appear in some constraint (the others are fixed at 0).
    pub columns: usize,
    /// Stored non-zeros of the constraint matrix A.
    pub nonzeros: usize,
    /// The number of PSD cones (one per LMI).
    pub psd_cones: usize,
    /// The size of the largest LMI.
    pub largest_psd_cone: usize,
    /// `Σ d²` over the PSD cones, `d = n(n+1)/2` for an n × n LMI.
    pub kkt_block_entries: usize,
}
