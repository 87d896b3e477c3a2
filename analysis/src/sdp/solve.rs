//! Assembly of Clarabel's data and the status mapping.

use std::panic::{catch_unwind, AssertUnwindSafe};

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::DMatrix;

use super::{DualSolution, InfeasibilityCertificate, SdpError, SdpOutcome, SdpProblem, SdpSettings};

const SQRT2: f64 = std::f64::consts::SQRT_2;

/// Index of upper-triangle entry `(i, j)`, `i <= j`, in Clarabel's svec ordering.
#[inline]
pub(crate) fn svec_index(i: usize, j: usize) -> usize {
    j * (j + 1) / 2 + i
}

/// Clarabel's data for `min qᵀx s.t. b − Ax ∈ K`, over the used variables only.
pub(crate) struct Assembled {
    pub a: CscMatrix<f64>,
    pub b: Vec<f64>,
    pub q: Vec<f64>,
    pub cones: Vec<SupportedConeT<f64>>,
    /// Problem variable → Clarabel column.
    pub column: Vec<Option<usize>>,
    /// First row of each LMI's cone.
    pub lmi_rows: Vec<usize>,
}

pub(crate) fn assemble(p: &SdpProblem) -> Result<Assembled, SdpError> {
    let n = p.num_vars;
    let m_eq = p.eqs.len();
    let m_le = p.les.len();
    let mut lmi_rows = Vec::with_capacity(p.lmis.len());
    let mut rows = m_eq + m_le;
    for l in &p.lmis {
        lmi_rows.push(rows);
        let d = l.dim();
        rows = d
            .checked_mul(d + 1)
            .map(|x| x / 2)
            .and_then(|x| rows.checked_add(x))
            .ok_or(SdpError::TooLarge("number of rows"))?;
    }
    let m = rows;

    // Triplets (var, row, value) of A.
    let nnz_hint = p.eqs.iter().chain(&p.les).map(|r| r.terms.len()).sum::<usize>()
        + p.lmis.iter().map(|l| l.terms.len()).sum::<usize>();
    let mut trip: Vec<(usize, usize, f64)> = Vec::with_capacity(nnz_hint);
    for (r, row) in p.eqs.iter().chain(&p.les).enumerate() {
        for &(v, a) in &row.terms {
            trip.push((v, r, a));
        }
    }
    let mut b = vec![0.0; m];
    for (r, row) in p.eqs.iter().chain(&p.les).enumerate() {
        b[r] = row.rhs;
    }
    for (l, &off) in p.lmis.iter().zip(&lmi_rows) {
        for &(i, j, c) in &l.constants {
            let (i, j) = (i as usize, j as usize);
            b[off + svec_index(i, j)] += if i == j { c } else { SQRT2 * c };
        }
        for &(i, j, v, c) in &l.terms {
            let (i, j) = (i as usize, j as usize);
            trip.push((v, off + svec_index(i, j), if i == j { -c } else { -SQRT2 * c }));
        }
    }

    // Used variables become columns; the others are fixed at 0 (an unused variable
    // with a nonzero cost makes the problem unbounded).
    let mut used = vec![false; n];
    for &(v, _, _) in &trip {
        used[v] = true;
    }
    let cost = p.objective_vector();
    let mut column = vec![None; n];
    let mut ncol = 0;
    for v in 0..n {
        if used[v] {
            column[v] = Some(ncol);
            ncol += 1;
        } else if cost[v] != 0.0 {
            return Err(SdpError::Empty("a variable with nonzero cost appears in no constraint: unbounded"));
        }
    }
    if ncol == 0 {
        return Err(SdpError::Empty("no variable appears in any constraint"));
    }
    let mut q = vec![0.0; ncol];
    for v in 0..n {
        if let Some(c) = column[v] {
            q[c] = cost[v];
        }
    }

    // CSC by counting sort on the column, then sort + merge each column by row.
    let mut colptr = vec![0usize; ncol + 1];
    for &(v, _, _) in &trip {
        colptr[column[v].unwrap_or(0) + 1] += 1;
    }
    for c in 0..ncol {
        colptr[c + 1] += colptr[c];
    }
    let mut next = colptr.clone();
    let mut entries = vec![(0usize, 0.0f64); trip.len()];
    for &(v, r, a) in &trip {
        let c = column[v].unwrap_or(0);
        entries[next[c]] = (r, a);
        next[c] += 1;
    }
    drop(trip);
    let mut rowval = Vec::with_capacity(entries.len());
    let mut nzval = Vec::with_capacity(entries.len());
    let mut newptr = vec![0usize; ncol + 1];
    for c in 0..ncol {
        let seg = &mut entries[colptr[c]..colptr[c + 1]];
        seg.sort_unstable_by_key(|e| e.0);
        let mut k = 0;
        while k < seg.len() {
            let r = seg[k].0;
            let mut s = 0.0;
            while k < seg.len() && seg[k].0 == r {
                s += seg[k].1;
                k += 1;
            }
            if s != 0.0 {
                rowval.push(r);
                nzval.push(s);
            }
        }
        newptr[c + 1] = rowval.len();
    }
    let a = CscMatrix::new(m, ncol, newptr, rowval, nzval);

    let mut cones = Vec::with_capacity(2 + p.lmis.len());
    if m_eq > 0 {
        cones.push(SupportedConeT::ZeroConeT(m_eq));
    }
    if m_le > 0 {
        cones.push(SupportedConeT::NonnegativeConeT(m_le));
    }
    for l in &p.lmis {
        cones.push(SupportedConeT::PSDTriangleConeT(l.dim()));
    }
    Ok(Assembled { a, b, q, cones, column, lmi_rows })
}

/// The symmetric matrix of an svec slice.
pub(crate) fn smat(dim: usize, v: &[f64]) -> DMatrix<f64> {
    let mut z = DMatrix::zeros(dim, dim);
    for j in 0..dim {
        for i in 0..=j {
            let x = v[svec_index(i, j)];
            if i == j {
                z[(i, i)] = x;
            } else {
                z[(i, j)] = x / SQRT2;
                z[(j, i)] = x / SQRT2;
            }
        }
    }
    z
}

fn check_settings(s: &SdpSettings) -> Result<(), SdpError> {
    let tols = [
        ("tol_gap_abs", s.tol_gap_abs),
        ("tol_gap_rel", s.tol_gap_rel),
        ("tol_feas", s.tol_feas),
        ("tol_infeas_abs", s.tol_infeas_abs),
        ("tol_infeas_rel", s.tol_infeas_rel),
        ("tol_ktratio", s.tol_ktratio),
    ];
    for (name, t) in tols {
        if !(t.is_finite() && t > 0.0) {
            return Err(SdpError::Settings(format!("{name} = {t} must be finite and positive")));
        }
    }
    if s.time_limit.is_nan() || s.time_limit <= 0.0 {
        return Err(SdpError::Settings(format!("time_limit = {} must be positive", s.time_limit)));
    }
    if s.max_iter == 0 {
        return Err(SdpError::Settings("max_iter must be positive".into()));
    }
    Ok(())
}

pub(crate) fn solve(p: &SdpProblem, settings: &SdpSettings) -> SdpOutcome {
    let failed = |reason: String| SdpOutcome::Failed { reason };
    if let Err(e) = p.validate().and_then(|_| check_settings(settings)) {
        return failed(e.to_string());
    }
    let asm = match assemble(p) {
        Ok(a) => a,
        Err(e) => return failed(e.to_string()),
    };
    let run = catch_unwind(AssertUnwindSafe(|| {
        let pmat = CscMatrix::<f64>::zeros((asm.q.len(), asm.q.len()));
        let mut solver = DefaultSolver::new(&pmat, &asm.q, &asm.a, &asm.b, &asm.cones, settings.to_clarabel())
            .map_err(|e| format!("Clarabel setup: {e}"))?;
        solver.solve();
        Ok::<_, String>(solver.solution)
    }));
    let sol = match run {
        Ok(Ok(s)) => s,
        Ok(Err(reason)) => return failed(reason),
        Err(panic) => {
            let msg = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            return failed(format!("Clarabel panicked: {msg}"));
        }
    };

    let x: Vec<f64> = asm.column.iter().map(|c| c.map_or(0.0, |c| sol.x[c])).collect();
    let (m_eq, m_le) = (p.eqs.len(), p.les.len());
    let duals = DualSolution {
        eq: sol.z[..m_eq].to_vec(),
        le: sol.z[m_eq..m_eq + m_le].to_vec(),
        lmi: p
            .lmis
            .iter()
            .zip(&asm.lmi_rows)
            .map(|(l, &off)| {
                let d = l.dim();
                smat(d, &sol.z[off..off + d * (d + 1) / 2])
            })
            .collect(),
    };
    let iterations = sol.iterations;
    let finite = x.iter().chain(&sol.z).all(|v| v.is_finite());
    match sol.status {
        SolverStatus::Solved if finite => SdpOutcome::Solved {
            x,
            primal: sol.obj_val,
            dual: sol.obj_val_dual,
            iterations,
            solve_time: sol.solve_time,
            duals,
        },
        SolverStatus::PrimalInfeasible if finite => {
            SdpOutcome::Infeasible { certificate: InfeasibilityCertificate { duals }, iterations }
        }
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
            failed(format!("{:?}: the objective is unbounded below on the feasible set", sol.status))
        }
        SolverStatus::Unsolved | SolverStatus::CallbackTerminated => failed(format!("{:?}", sol.status)),
        status if finite => SdpOutcome::Inaccurate {
            status: format!("{status:?}"),
            x,
            primal: sol.obj_val,
            dual: sol.obj_val_dual,
            iterations,
            duals,
        },
        status => failed(format!("{status:?} with non-finite iterates")),
    }
}
