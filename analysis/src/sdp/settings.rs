//! Solver settings.

/// Clarabel's sparse LDLᵀ solver for the KKT system.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum KktSolver {
    /// Clarabel's default, QDLDL.
    Qdldl,
    /// faer's sparse LDLᵀ (`direct_solve_method = "faer"`).
    Faer,
}

impl KktSolver {
    pub(crate) fn clarabel_name(self) -> &'static str {
        match self {
            KktSolver::Qdldl => "qdldl",
            KktSolver::Faer => "faer",
        }
    }
}

/// Settings passed to Clarabel. The defaults are the measured best choices on the
/// fully split Theorem-2 structure (`cargo bench -p pfc-benches --bench sdp`, 2 shared cores):
/// * `kkt_solver = Faer`: per solve 42 / 171 / 1290 ms at N = 8 / 12 / 24 against
///   QDLDL's 42 / 196 / 4150 ms (a tie at N = 8, 3.2× faster at N = 24);
/// * `max_threads = 1`: deterministic, and 2 threads were slower on this machine;
/// * `iterative_refinement = false`: identical iterates, ~25 % faster (N = 12);
/// * tolerances at Clarabel's 1e-8: 1e-7 saves one of 13 iterations (~10 %) at N = 12
///   but the certificates downstream want the accuracy;
/// * chordal decomposition on: it finds nothing to split in the fully split LMI
///   (~5 % overhead) but matters for the printed, sparse Ω used as a reference.
#[derive(Clone, Debug, PartialEq)]
pub struct SdpSettings {
    /// Clarabel's iteration limit (> 0).
    pub max_iter: u32,
    /// Seconds; `f64::INFINITY` for none.
    pub time_limit: f64,
    /// Whether Clarabel prints its progress.
    pub verbose: bool,
    /// Absolute duality-gap tolerance.
    pub tol_gap_abs: f64,
    /// Relative duality-gap tolerance.
    pub tol_gap_rel: f64,
    /// Primal and dual feasibility tolerance.
    pub tol_feas: f64,
    /// Absolute tolerance of the infeasibility test.
    pub tol_infeas_abs: f64,
    /// Relative tolerance of the infeasibility test.
    pub tol_infeas_rel: f64,
    /// Clarabel's tolerance on the κ/τ ratio of its homogeneous embedding.
    pub tol_ktratio: f64,
    /// The sparse LDLᵀ solver of the KKT system.
    pub kkt_solver: KktSolver,
    /// Threads for the faer KKT solver (0 = Clarabel's choice). 1 keeps runs
    /// deterministic and was as fast on this 2-core machine.
    pub max_threads: u32,
    /// Iterative refinement of the KKT solves.
    pub iterative_refinement: bool,
    /// Clarabel's presolve.
    pub presolve: bool,
    /// Chordal decomposition of the PSD cones.
    pub chordal_decomposition: bool,
    /// Equilibration (scaling) of the problem data.
    pub equilibrate: bool,
}

impl Default for SdpSettings {
    fn default() -> Self {
        SdpSettings {
            max_iter: 200,
            time_limit: f64::INFINITY,
            verbose: false,
            tol_gap_abs: 1e-8,
            tol_gap_rel: 1e-8,
            tol_feas: 1e-8,
            tol_infeas_abs: 1e-8,
            tol_infeas_rel: 1e-8,
            tol_ktratio: 1e-6,
            kkt_solver: KktSolver::Faer,
            max_threads: 1,
            iterative_refinement: false,
            presolve: true,
            chordal_decomposition: true,
            equilibrate: true,
        }
    }
}

impl SdpSettings {
    pub(crate) fn to_clarabel(&self) -> clarabel::solver::DefaultSettings<f64> {
        clarabel::solver::DefaultSettings {
            max_iter: self.max_iter,
            time_limit: self.time_limit,
            verbose: self.verbose,
            tol_gap_abs: self.tol_gap_abs,
            tol_gap_rel: self.tol_gap_rel,
            tol_feas: self.tol_feas,
            tol_infeas_abs: self.tol_infeas_abs,
            tol_infeas_rel: self.tol_infeas_rel,
            tol_ktratio: self.tol_ktratio,
            direct_solve_method: self.kkt_solver.clarabel_name().to_string(),
            max_threads: self.max_threads,
            iterative_refinement_enable: self.iterative_refinement,
            presolve_enable: self.presolve,
            chordal_decomposition_enable: self.chordal_decomposition,
            equilibrate_enable: self.equilibrate,
            ..Default::default()
        }
    }
}
