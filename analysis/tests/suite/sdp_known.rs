//! End-to-end SDPs with known answers, solved by Clarabel through lapack-faer.

use nalgebra::DMatrix;
use pfc_analysis::sdp::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_sym(r: &mut ChaCha8Rng, n: usize) -> DMatrix<f64> {
    let a = DMatrix::from_fn(n, n, |_, _| r.gen_range(-1.0..1.0));
    (&a + a.transpose()) * 0.5
}

fn lambda_min(a: &DMatrix<f64>) -> f64 {
    a.clone().symmetric_eigenvalues().min()
}

fn both_solvers() -> [SdpSettings; 2] {
    [
        SdpSettings { kkt_solver: KktSolver::Faer, ..SdpSettings::default() },
        SdpSettings { kkt_solver: KktSolver::Qdldl, ..SdpSettings::default() },
    ]
}

/// min tr(CX) s.t. tr X = 1, X ⪰ 0 has value λ_min(C), and the dual matrix of the
/// LMI is C − λ_min(C)·I.
#[test]
fn min_trace_cx_is_lambda_min() {
    let mut r = ChaCha8Rng::seed_from_u64(100);
    for &n in &[2usize, 3, 4, 7, 12, 24] {
        let c = random_sym(&mut r, n);
        let lmin = lambda_min(&c);
        for settings in both_solvers() {
            let mut p = SdpProblem::new();
            let x = p.add_sym(n);
            let mut lmi = Lmi::new(n);
            lmi.sym_block(0, 0, &x, 1.0);
            let id = p.add_psd(lmi);
            let diag: Vec<(Var, f64)> = (0..n).map(|i| (x.entry(i, i), 1.0)).collect();
            p.add_eq(&diag, 1.0);
            let mut obj = Vec::new();
            for j in 0..n {
                for i in 0..=j {
                    obj.push((x.entry(i, j), if i == j { c[(i, i)] } else { 2.0 * c[(i, j)] }));
                }
            }
            p.minimize(&obj);
            let out = p.solve(&settings);
            let SdpOutcome::Solved { x: sol, primal, dual, iterations, .. } = &out else {
                panic!("n={n} {:?}: {}", settings.kkt_solver, out.status());
            };
            assert!((primal - lmin).abs() < 1e-6 * (1.0 + lmin.abs()), "n={n}: {primal} vs {lmin}");
            assert!((dual - lmin).abs() < 1e-6 * (1.0 + lmin.abs()));
            assert!(*iterations > 0);
            let xv = x.value(sol).unwrap();
            assert!((xv.trace() - 1.0).abs() < 1e-7);
            assert!(lambda_min(&xv) > -1e-7);
            let z = out.dual_matrix(id).unwrap();
            let expect = &c - DMatrix::identity(n, n) * lmin;
            assert!((z - &expect).amax() < 1e-5, "n={n}: dual matrix off by {}", (z - &expect).amax());
            assert!(xv.dot(z).abs() < 1e-6, "complementarity");
        }
    }
}

/// max t s.t. A_k − tI ⪰ 0 over blocks of sizes 4, 22 and 60 equals min_k λ_min(A_k)
/// (default KKT solver; the 60×60 cone makes this the slowest test, a dense 1830×1830
/// KKT block), and over 4, 22, 4 with QDLDL.
#[test]
fn max_t_below_several_blocks_is_min_lambda_min() {
    let mut r = ChaCha8Rng::seed_from_u64(101);
    let cases = [
        (SdpSettings::default(), vec![4usize, 22, 60]),
        (SdpSettings { kkt_solver: KktSolver::Qdldl, ..SdpSettings::default() }, vec![4, 22, 4]),
    ];
    for (settings, sizes) in cases {
        let blocks: Vec<DMatrix<f64>> = sizes.iter().map(|&n| random_sym(&mut r, n) * 3.0).collect();
        let expect = blocks.iter().map(lambda_min).fold(f64::INFINITY, f64::min);
        let mut p = SdpProblem::new();
        let t = p.add_var();
        let mut ids = Vec::new();
        for a in &blocks {
            let n = a.nrows();
            let mut lmi = Lmi::new(n);
            for j in 0..n {
                for i in 0..=j {
                    lmi.constant(i, j, a[(i, j)]);
                }
                lmi.term(j, j, t, -1.0);
            }
            ids.push(p.add_psd(lmi));
        }
        p.minimize(&[(t, -1.0)]);
        let out = p.solve(&settings);
        let SdpOutcome::Solved { x, primal, .. } = &out else { panic!("{:?}: {}", settings.kkt_solver, out.status()) };
        assert!((x[0] - expect).abs() < 1e-6 * (1.0 + expect.abs()), "{sizes:?}: {} vs {expect}", x[0]);
        assert!((primal + expect).abs() < 1e-6 * (1.0 + expect.abs()));
        // Every block's slack A_k − tI is PSD at the solution (to tolerance).
        for (a, &id) in blocks.iter().zip(&ids) {
            let m = p.lmi(id).unwrap().evaluate(x).unwrap();
            assert!((&m - (a - DMatrix::identity(a.nrows(), a.nrows()) * x[0])).amax() < 1e-12);
            assert!(lambda_min(&m) > -1e-6);
        }
        // Dual: Σ tr Z_k = 1 (stationarity in t), all Z_k ⪰ 0.
        let tr: f64 = ids.iter().map(|&id| out.dual_matrix(id).unwrap().trace()).sum();
        assert!((tr - 1.0).abs() < 1e-6);
    }
}

/// Recomputes `Σ⟨F_0,Z⟩` and `⟨F_k, Z⟩ = ⟨M(e_k) − M(0), Z⟩` by evaluating the LMIs,
/// independently of the certificate checker.
fn independent_farkas(p: &SdpProblem, cert: &InfeasibilityCertificate, ids: &[LmiId]) -> (f64, f64) {
    let n = p.num_vars();
    let zero = vec![0.0; n];
    let mut value = 0.0;
    let mut grad = vec![0.0; n];
    for (&id, z) in ids.iter().zip(&cert.duals.lmi) {
        let lmi = p.lmi(id).unwrap();
        let f0 = lmi.evaluate(&zero).unwrap();
        value += f0.dot(z);
        for (k, g) in grad.iter_mut().enumerate() {
            let mut e = zero.clone();
            e[k] = 1.0;
            *g += (lmi.evaluate(&e).unwrap() - &f0).dot(z);
        }
    }
    (value, grad.iter().fold(0.0f64, |m, g| m.max(g.abs())) / value.abs())
}

/// x·I − A ⪰ 0 and B − x·I ⪰ 0 with λ_max(A) > λ_min(B) + 1 is infeasible.
#[test]
fn infeasible_lmi_pair_has_a_checkable_certificate() {
    let mut r = ChaCha8Rng::seed_from_u64(102);
    for settings in both_solvers() {
        for &n in &[3usize, 6, 10] {
            let a = random_sym(&mut r, n);
            let shift = a.clone().symmetric_eigenvalues().max() + 1.0;
            let b = random_sym(&mut r, n) * 0.5;
            let b = &b - DMatrix::identity(n, n) * (lambda_min(&b) - shift + 1.0 + 1.0); // λ_min(B) = λ_max(A) − 1
            assert!(lambda_min(&b) < a.clone().symmetric_eigenvalues().max() - 0.5);
            let mut p = SdpProblem::new();
            let x = p.add_var();
            let mut l1 = Lmi::new(n);
            let mut l2 = Lmi::new(n);
            for j in 0..n {
                for i in 0..=j {
                    l1.constant(i, j, -a[(i, j)]);
                    l2.constant(i, j, b[(i, j)]);
                }
                l1.term(j, j, x, 1.0);
                l2.term(j, j, x, -1.0);
            }
            let ids = [p.add_psd(l1), p.add_psd(l2)];
            p.minimize(&[(x, 1.0)]);
            let out = p.solve(&settings);
            let SdpOutcome::Infeasible { certificate, iterations } = &out else {
                panic!("n={n}: expected Infeasible, got {}", out.status())
            };
            assert!(*iterations > 0);
            let check = certificate.check(&p).unwrap();
            assert!(check.is_valid(1e-6), "{check:?}");
            assert!(check.excluded_radius() > 1e5);
            let (value, residual) = independent_farkas(&p, certificate, &ids);
            assert!(value < 0.0);
            assert!(residual < 1e-6, "independent residual {residual}");
            for z in &certificate.duals.lmi {
                assert!(lambda_min(z) >= -1e-8 * z.amax());
            }
        }
    }
}

/// Infeasibility through a linear row: X ⪰ 0 with tr X ≤ −1.
#[test]
fn infeasible_with_linear_rows() {
    let mut p = SdpProblem::new();
    let x = p.add_sym(4);
    let mut l = Lmi::new(4);
    l.sym_block(0, 0, &x, 1.0);
    p.add_psd(l);
    let tr: Vec<(Var, f64)> = (0..4).map(|i| (x.entry(i, i), 1.0)).collect();
    p.add_le(&tr, -1.0);
    let t = p.add_var();
    p.add_eq(&[(t, 1.0)], 3.0);
    p.minimize(&[(x.entry(0, 0), 1.0)]);
    let out = p.solve(&SdpSettings::default());
    let SdpOutcome::Infeasible { certificate, .. } = &out else { panic!("{}", out.status()) };
    let check = certificate.check(&p).unwrap();
    assert!(check.is_valid(1e-6), "{check:?}");
    assert!(certificate.duals.le[0] > 0.0);
}

/// An iteration limit gives Inaccurate, never Solved.
#[test]
fn iteration_limit_is_inaccurate_not_solved() {
    let mut r = ChaCha8Rng::seed_from_u64(103);
    let c = random_sym(&mut r, 8);
    let mut p = SdpProblem::new();
    let x = p.add_sym(8);
    let mut l = Lmi::new(8);
    l.sym_block(0, 0, &x, 1.0);
    p.add_psd(l);
    p.add_eq(&(0..8).map(|i| (x.entry(i, i), 1.0)).collect::<Vec<_>>(), 1.0);
    let mut obj = Vec::new();
    for j in 0..8 {
        for i in 0..=j {
            obj.push((x.entry(i, j), if i == j { c[(i, i)] } else { 2.0 * c[(i, j)] }));
        }
    }
    p.minimize(&obj);
    let out = p.solve(&SdpSettings { max_iter: 2, ..SdpSettings::default() });
    match &out {
        SdpOutcome::Inaccurate { status, x, iterations, .. } => {
            assert_eq!(status, "MaxIterations");
            assert_eq!(x.len(), p.num_vars());
            assert_eq!(*iterations, 2);
        }
        other => panic!("expected Inaccurate, got {}", other.status()),
    }
    assert!(!out.is_solved());
}

/// min −t s.t. tI + A ⪰ 0 is unbounded: Failed, with Clarabel's reason.
#[test]
fn unbounded_is_failed() {
    let mut p = SdpProblem::new();
    let t = p.add_var();
    let mut l = Lmi::new(3);
    for i in 0..3 {
        l.term(i, i, t, 1.0);
        l.constant(i, i, 1.0);
    }
    l.constant(0, 1, 0.3);
    p.add_psd(l);
    p.minimize(&[(t, -1.0)]);
    // Unbounded in the feasible direction t → +∞ with cost −t.
    match p.solve(&SdpSettings::default()) {
        SdpOutcome::Failed { reason } => assert!(reason.contains("DualInfeasible"), "{reason}"),
        other => panic!("expected Failed, got {}", other.status()),
    }
}

/// A banded LMI that Clarabel's chordal decomposition splits into overlapping cliques
/// (its dual completion solves with separators of size >= 4 through dpotrs_) gives the
/// same optimum with decomposition on and off.
#[test]
fn chordal_decomposition_agrees() {
    let mut r = ChaCha8Rng::seed_from_u64(104);
    let (n, band) = (40, 5);
    // Banded data plus t on the diagonal: max t s.t. A − tI ⪰ 0.
    let mut a = DMatrix::zeros(n, n);
    for i in 0..n {
        a[(i, i)] = r.gen_range(1.0..3.0);
        for j in i + 1..(i + band + 1).min(n) {
            let v = r.gen_range(-0.5..0.5);
            a[(i, j)] = v;
            a[(j, i)] = v;
        }
    }
    let expect = lambda_min(&a);
    let mut p = SdpProblem::new();
    let t = p.add_var();
    let mut l = Lmi::new(n);
    for j in 0..n {
        for i in j.saturating_sub(band)..=j {
            l.constant(i, j, a[(i, j)]);
        }
        l.term(j, j, t, -1.0);
    }
    let id = p.add_psd(l);
    p.minimize(&[(t, -1.0)]);
    let potrs_calls = || lapack_faer::call_stats().iter().find(|s| s.0 == "DPOTRS").unwrap().1;
    for chordal in [true, false] {
        let before = potrs_calls();
        let out = p.solve(&SdpSettings { chordal_decomposition: chordal, ..SdpSettings::default() });
        let SdpOutcome::Solved { x, .. } = &out else { panic!("chordal={chordal}: {}", out.status()) };
        assert!((x[0] - expect).abs() < 1e-6, "chordal={chordal}: {} vs {expect}", x[0]);
        let z = out.dual_matrix(id).unwrap();
        assert!((z.trace() - 1.0).abs() < 1e-6);
        assert!(lambda_min(z) > -1e-6);
        if chordal {
            assert!(potrs_calls() > before, "the decomposed cone's dual completion should call dpotrs_");
        }
    }
}

#[test]
fn solves_are_deterministic() {
    let mut r = ChaCha8Rng::seed_from_u64(105);
    let c = random_sym(&mut r, 6);
    let build = || {
        let mut p = SdpProblem::new();
        let x = p.add_sym(6);
        let mut l = Lmi::new(6);
        l.sym_block(0, 0, &x, 1.0);
        p.add_psd(l);
        p.add_eq(&(0..6).map(|i| (x.entry(i, i), 1.0)).collect::<Vec<_>>(), 1.0);
        let mut obj = Vec::new();
        for j in 0..6 {
            for i in 0..=j {
                obj.push((x.entry(i, j), if i == j { c[(i, i)] } else { 2.0 * c[(i, j)] }));
            }
        }
        p.minimize(&obj);
        p
    };
    let s = SdpSettings::default();
    let (a, b) = (build().solve(&s), build().solve(&s));
    assert_eq!(a.x(), b.x());
    assert_eq!(a.iterations(), b.iterations());
}
