//! The synthetic Theorem-2-structured problems used by the `sdp` bench: right block
//! counts, the coupling of the real LMI, strictly feasible, and solved to a point whose
//! blocks are PSD with a matching dual.

use super::synthetic::theorem2_like;
use super::*;
use std::collections::BTreeMap;

#[test]
fn block_structure_and_coupling_match_the_fully_split_lmi() {
    for n in [3usize, 4, 6] {
        let t = theorem2_like(n, 3);
        let p = &t.problem;
        let pairs = n * (n - 1);
        assert_eq!(t.shape.pair_blocks, pairs);
        assert_eq!(p.num_lmis(), 2 * pairs + n + 1);
        let dims: Vec<usize> = (0..p.num_lmis()).map(|k| p.lmi(LmiId(k)).unwrap().dim()).collect();
        assert_eq!(dims.iter().filter(|&&d| d == 4).count(), pairs);
        assert_eq!(dims.iter().filter(|&&d| d == 5).count(), pairs + n);
        assert_eq!(dims.iter().filter(|&&d| d == 2 * n).count(), 1); // n >= 3, so 2n is neither 4 nor 5
        assert_eq!(p.num_eqs(), 6 * n);
        // Variables: µ, x_2..x_N, S/P (3 each) and R_(k,m) (6) per pair, R_m (6), T_m (3).
        assert_eq!(p.num_vars(), 1 + (n - 1) + pairs * (3 + 3 + 6) + n * (6 + 3));
        // Which LMIs each variable touches.
        let mut touch: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for k in 0..p.num_lmis() {
            let mut vs: Vec<usize> = p.lmi(LmiId(k)).unwrap().vars().map(|v| v.0).collect();
            vs.sort_unstable();
            vs.dedup();
            for v in vs {
                touch.entry(v).or_default().push(k);
            }
        }
        let kind = |k: usize| -> &str {
            if k < pairs {
                "pair"
            } else if k < 2 * pairs {
                "arrow"
            } else if k < 2 * pairs + n {
                "agent"
            } else {
                "laplacian"
            }
        };
        let kinds = |v: usize| -> Vec<&str> {
            touch.get(&v).map(|ks| ks.iter().map(|&k| kind(k)).collect()).unwrap_or_default()
        };
        let base = n; // µ and x_2..x_N come first
        for a in 0..pairs {
            let s = base + 3 * a;
            let pp = base + 3 * pairs + 3 * a;
            for off in 0..3 {
                assert_eq!(kinds(s + off), vec!["pair", "arrow"], "S_a in one pair and one arrow block");
                assert_eq!(kinds(pp + off), vec!["pair", "laplacian"], "P_a in one pair block and the Laplacian");
            }
        }
        // µ is in every pair block and nothing else; x_m in one agent block.
        assert_eq!(kinds(0).len(), pairs);
        assert!(kinds(0).iter().all(|k| *k == "pair"));
        for m in 1..n {
            assert_eq!(kinds(m), vec!["agent"]);
        }
        // R_m: its agent block and the N−1 arrow blocks of group m; T_m: agent + Laplacian.
        let rm0 = base + 12 * pairs;
        for m in 0..n {
            let ks = kinds(rm0 + 6 * m);
            assert_eq!(ks.iter().filter(|k| **k == "arrow").count(), n - 1);
            assert_eq!(ks.iter().filter(|k| **k == "agent").count(), 1);
            let tm = rm0 + 6 * n + 3 * m;
            assert_eq!(kinds(tm), vec!["agent", "laplacian"]);
        }
        // x* is strictly feasible: every block positive definite there.
        for k in 0..p.num_lmis() {
            let m = p.lmi(LmiId(k)).unwrap().evaluate(&t.x_star).unwrap();
            assert!(m.symmetric_eigenvalues().min() > 0.4, "block {k} at x*");
        }
    }
}

#[test]
fn synthetic_problem_solves_with_consistent_duals() {
    let t = theorem2_like(4, 9);
    let p = &t.problem;
    for kkt in [KktSolver::Faer, KktSolver::Qdldl] {
        let out = p.solve(&SdpSettings { kkt_solver: kkt, ..SdpSettings::default() });
        let SdpOutcome::Solved { x, primal, dual, duals, .. } = &out else { panic!("{kkt:?}: {}", out.status()) };
        assert!((primal - dual).abs() < 1e-6 * (1.0 + primal.abs()));
        // Objective recomputed from x; below the value at the feasible x*.
        let c = p.objective_vector();
        let cx: f64 = c.iter().zip(x).map(|(a, b)| a * b).sum();
        let cxs: f64 = c.iter().zip(&t.x_star).map(|(a, b)| a * b).sum();
        assert!((cx - primal).abs() < 1e-6 * (1.0 + primal.abs()));
        assert!(cx <= cxs + 1e-9);
        for k in 0..p.num_lmis() {
            let m = p.lmi(LmiId(k)).unwrap().evaluate(x).unwrap();
            let z = &duals.lmi[k];
            assert!(m.symmetric_eigenvalues().min() > -1e-7, "primal block {k}");
            assert!(z.clone().symmetric_eigenvalues().min() > -1e-7, "dual block {k}");
            assert!(m.dot(z).abs() < 1e-5, "complementarity in block {k}");
        }
    }
}
