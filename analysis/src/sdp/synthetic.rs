//! Random, strictly feasible SDPs with the block structure and variable coupling of the
//! fully split Theorem-2 LMI (`docs/lmi-decomposition.md`), for benches and
//! tests. The *data* are random; only the structure is the paper's.
//!
//! For `N` agents and the `N(N−1)` ordered pairs `a = (k, m)`, the variables are
//! `µ`, `x_m` (m ≥ 2; `x_1 = 1`), symmetric `S_a`, `P_a` (2×2), `R_a` (3×3) per pair,
//! and `R_m` (3×3), `T_m` (2×2) per agent. The constraints:
//!
//! * pair block `a` (4×4): `µ`, `S_a`, `P_a`, shaped like `[[α µ I + γ S, α' µ I + γ' S],
//!   [·, γ'' S − P]]`;
//! * arrow block `(k, m)` (5×5): `[[S_(k,m), A_kᵀ R_m], [R_m A_k, R_(k,m)]]`,
//!   `A_k = [I₂; c_kᵀ]`;
//! * agent block `m` (5×5) in `(Ω, ζ, ρ)`: `x_m`, `R_m`, `T_m`, as
//!   `δ² x ζ² − x ‖ρ‖² − (Ω, ζ)ᵀ R (Ω, ζ) + φᵀ T φ`, `φ = (δ/2) Ω − h ρ`;
//! * one Laplacian block (2N × 2N): `blkdiag(T_m) − L_P`, `L_P` the matrix-weighted
//!   Laplacian of the complete graph with edge weights `P_(k,m)`;
//! * equalities `Σ_k R_(k,m) = R_m` (6 per agent).
//!
//! Every constant term is then replaced so that a random point `x*` makes each block a
//! random positive definite matrix (primal strictly feasible), and the objective is
//! built from random positive definite dual matrices and random equality multipliers
//! (dual strictly feasible), so the optimum exists and is finite.

use super::{Lmi, SdpProblem, SymVar, Var};
use nalgebra::DMatrix;

/// SplitMix64: a tiny deterministic generator (no dependency needed).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
    /// A random symmetric matrix with eigenvalues in [lo, hi].
    fn pd(&mut self, n: usize, lo: f64, hi: f64) -> DMatrix<f64> {
        let g = DMatrix::from_fn(n, n, |_, _| self.uniform(-1.0, 1.0));
        let q = g.qr().q();
        let d = DMatrix::from_diagonal(&nalgebra::DVector::from_fn(n, |_, _| self.uniform(lo, hi)));
        let m = &q * d * q.transpose();
        (&m + m.transpose()) * 0.5
    }
}

/// Block counts of a generated problem.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Theorem2Shape {
    /// N.
    pub agents: usize,
    /// Pair blocks, N(N − 1).
    pub pair_blocks: usize,
    /// Arrow blocks, N(N − 1).
    pub arrow_blocks: usize,
    /// Agent blocks, N.
    pub agent_blocks: usize,
    /// The Laplacian block's size, 2N.
    pub laplacian_dim: usize,
    /// Equalities, 6N.
    pub equalities: usize,
}

/// A generated problem with its strictly feasible primal point.
pub struct Theorem2Like {
    /// The SDP.
    pub problem: SdpProblem,
    /// The strictly feasible point x*: every block `M_i(x*)` is a random positive definite
    /// matrix (up to rounding), and the equalities' right-hand sides are their values at x*.
    pub x_star: Vec<f64>,
    /// Its block counts.
    pub shape: Theorem2Shape,
}

/// Generates the fully split Theorem-2 structure for `n` agents (`n >= 2`).
pub fn theorem2_like(n: usize, seed: u64) -> Theorem2Like {
    let n = n.max(2);
    let mut rng = Rng(seed ^ 0x5DEE_CE66_D1CE_5EED);
    let mut p = SdpProblem::new();
    let mu = p.add_var();
    let xs: Vec<Option<Var>> = (0..n).map(|m| if m == 0 { None } else { Some(p.add_var()) }).collect();
    let pairs: Vec<(usize, usize)> =
        (0..n).flat_map(|m| (0..n).filter(move |&k| k != m).map(move |k| (k, m))).collect();
    let s: Vec<SymVar> = pairs.iter().map(|_| p.add_sym(2)).collect();
    let pp: Vec<SymVar> = pairs.iter().map(|_| p.add_sym(2)).collect();
    let rkm: Vec<SymVar> = pairs.iter().map(|_| p.add_sym(3)).collect();
    let rm: Vec<SymVar> = (0..n).map(|_| p.add_sym(3)).collect();
    let tm: Vec<SymVar> = (0..n).map(|_| p.add_sym(2)).collect();
    let cbar: Vec<[f64; 2]> = (0..n).map(|_| [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)]).collect();
    let (delta, h): (f64, Vec<f64>) = (1.5, (0..n).map(|_| rng.uniform(0.5, 1.5)).collect());

    let mut lmis: Vec<Lmi> = Vec::new();
    // Pair blocks.
    for (a, _) in pairs.iter().enumerate() {
        let (al, al2, g, g2, g3) = (rng.uniform(0.5, 1.5), rng.uniform(-1.0, 1.0), 1.0, -0.7, 0.5);
        let mut l = Lmi::new(4);
        for i in 0..2 {
            l.term(i, i, mu, al);
            l.term(i, 2 + i, mu, al2);
        }
        for i in 0..2 {
            for j in i..2 {
                let v = s[a].entry(i, j);
                l.term(i, j, v, g);
                l.term(2 + i, 2 + j, v, g3);
                // off-diagonal block: γ' S at (i, 2 + j) and (j, 2 + i)
                l.term(i, 2 + j, v, g2);
                if i != j {
                    l.term(j, 2 + i, v, g2);
                }
            }
        }
        l.sym_block(2, 2, &pp[a], -1.0);
        lmis.push(l);
    }
    // Arrow blocks: [[S_(k,m), A_kᵀ R_m], [R_m A_k, R_(k,m)]].
    for (a, &(k, m)) in pairs.iter().enumerate() {
        let mut l = Lmi::new(5);
        l.sym_block(0, 0, &s[a], 1.0);
        l.sym_block(2, 2, &rkm[a], 1.0);
        // A_k = [I2; c_kᵀ] is 3×2: A[r][p].
        let ak = |r: usize, pc: usize| -> f64 {
            if r < 2 {
                if r == pc {
                    1.0
                } else {
                    0.0
                }
            } else {
                cbar[k][pc]
            }
        };
        for pc in 0..2 {
            for q in 0..3 {
                // (A_kᵀ R_m)_{pc,q} = Σ_r A_k[r][pc] R_m[r][q]
                for r in 0..3 {
                    let c = ak(r, pc);
                    if c != 0.0 {
                        l.term(pc, 2 + q, rm[m].entry(r, q), c);
                    }
                }
            }
        }
        lmis.push(l);
    }
    // Agent blocks in u = (Ω (0,1), ζ (2), ρ (3,4)).
    for m in 0..n {
        let mut l = Lmi::new(5);
        // −(δ² x ζ² − x ‖ρ‖² − (Ω,ζ)ᵀR(Ω,ζ) + φᵀTφ) ⪰ 0
        match xs[m] {
            Some(x) => {
                l.term(2, 2, x, -delta * delta);
                l.term(3, 3, x, 1.0);
                l.term(4, 4, x, 1.0);
            }
            None => {
                l.constant(2, 2, -delta * delta);
                l.constant(3, 3, 1.0);
                l.constant(4, 4, 1.0);
            }
        }
        l.sym_block(0, 0, &rm[m], 1.0);
        // φ = Φ u with Φ = [(δ/2) I2, 0, −h I2]: (ΦᵀTΦ)_{uv} = Σ_{pq} Φ[p][u] T_pq Φ[q][v].
        let phi = |p: usize, u: usize| -> f64 {
            match u {
                0 | 1 if u == p => delta / 2.0,
                3 | 4 if u - 3 == p => -h[m],
                _ => 0.0,
            }
        };
        for u in 0..5 {
            for v in u..5 {
                for pi in 0..2 {
                    for qi in 0..2 {
                        let c = phi(pi, u) * phi(qi, v);
                        if c != 0.0 {
                            // term(u, v) adds to both (u,v) and (v,u); for u == v the
                            // (p,q) and (q,p) products are both enumerated.
                            l.term(u, v, tm[m].entry(pi, qi), -c);
                        }
                    }
                }
            }
        }
        lmis.push(l);
    }
    // Laplacian block: blkdiag(T_m) − L_P ⪰ 0.
    let mut lap = Lmi::new(2 * n);
    for (m, t) in tm.iter().enumerate() {
        lap.sym_block(2 * m, 2 * m, t, 1.0);
    }
    for (a, &(k, m)) in pairs.iter().enumerate() {
        lap.sym_block(2 * k, 2 * k, &pp[a], -1.0);
        lap.sym_block(2 * m, 2 * m, &pp[a], -1.0);
        let (r0, c0) = if k < m { (2 * k, 2 * m) } else { (2 * m, 2 * k) };
        lap.sym_block(r0, c0, &pp[a], 1.0);
    }
    lmis.push(lap);

    // Equalities Σ_k R_(k,m) − R_m = 0.
    let mut eqs: Vec<Vec<(Var, f64)>> = Vec::new();
    for (m, r) in rm.iter().enumerate() {
        for j in 0..3 {
            for i in 0..=j {
                let mut row = vec![(r.entry(i, j), -1.0)];
                for (a, &(_, mm)) in pairs.iter().enumerate() {
                    if mm == m {
                        row.push((rkm[a].entry(i, j), 1.0));
                    }
                }
                eqs.push(row);
            }
        }
    }

    // Strictly feasible primal point x*: each block M_i(x*) = Q_i ≻ 0.
    let nv = p.num_vars();
    let x_star: Vec<f64> = (0..nv).map(|_| rng.uniform(-1.0, 1.0)).collect();
    let mut objective = vec![0.0; nv];
    let zero = vec![0.0; nv];
    for l in &mut lmis {
        let d = l.dim();
        let q = rng.pd(d, 0.5, 1.5);
        let mx = l.evaluate(&x_star).unwrap_or_else(|| DMatrix::zeros(d, d))
            - l.evaluate(&zero).unwrap_or_else(|| DMatrix::zeros(d, d));
        // Replace F0 by Q − Σ x*_k F_k: clear the structural constants first.
        l.constants.clear();
        let f0 = q - mx;
        for j in 0..d {
            for i in 0..=j {
                l.constant(i, j, f0[(i, j)]);
            }
        }
        // Dual: c_k += ⟨F_k, W⟩ with W ≻ 0.
        let w = rng.pd(d, 0.5, 1.5);
        for (k, v) in l.adjoint_terms(&w) {
            objective[k] += v;
        }
    }
    let n_eq = eqs.len();
    for row in &eqs {
        let y = rng.uniform(-1.0, 1.0);
        let rhs: f64 = row.iter().map(|&(v, a)| a * x_star[v.0]).sum();
        // c_k −= y g_k
        for &(v, a) in row {
            objective[v.0] -= y * a;
        }
        p.add_eq(row, rhs);
    }
    let nl = lmis.len();
    for l in lmis {
        p.add_psd(l);
    }
    let obj: Vec<(Var, f64)> = objective.iter().enumerate().map(|(k, &c)| (Var(k), c)).collect();
    p.minimize(&obj);
    let shape = Theorem2Shape {
        agents: n,
        pair_blocks: pairs.len(),
        arrow_blocks: pairs.len(),
        agent_blocks: n,
        laplacian_dim: 2 * n,
        equalities: n_eq,
    };
    debug_assert_eq!(nl, 2 * pairs.len() + n + 1);
    Theorem2Like { problem: p, x_star, shape }
}
