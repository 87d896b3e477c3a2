//! What the solver sees: Theorem 2's LMI as a set of small LMIs
//! (`docs/lmi-decomposition.md`), or, for reference, the printed Ω of (27) as one.
//!
//! Every block is stored as a quadratic form `Q(x)` (affine in the decision variables x) that
//! must be negative definite; the solver is asked for `Q(x) + tI ⪯ 0` with the margin t
//! maximised. Starting from the form `F` of Ω after the Schur complement on −W2,
//! `F = Σ_a f_a(e_a, v_a) + δ²Σ_m x_m ζ_m² − Σ_a ω_a'S_aω_a − Σ_m x_m‖ρ_m‖²`, with
//! `f_a = 2µK e'(v − Ne) + 2µβ‖e‖² + K²(v − Ne)'S_a(v − Ne)`, `v_(j,i) = φ_j − φ_i`,
//! `φ_m = (δ/2)Ω_m − h_mρ_m`, `Ω_m = Σ_k ω_km`, `ζ_m = Σ_{k≠m} c̄_k'ω_km`:
//!
//! - pair block a (4×4, in (e_a, v_a)): `f_a − v'P_a v`;
//! - group block m (2(N−1) square, in ω_m): `w_m'R_m w_m − ω_m'Z_mω_m`, `w_m = A_mω_m = (Ω_m, ζ_m)`;
//! - arrow block (k,m) (5×5, in (ω_km, y)): `−[ω; y]'[[S_km, A_k'R_m], [R_mA_k, R_km]][ω; y]`,
//!   `Σ_k R_km = R_m` (the chordal split of the group block);
//! - global block (5N square, in u = (Ω_m, ζ_m, ρ_m)_m):
//!   `Σ_a v_a'P_a v_a + Σ_m g_m`, `g_m = δ²x_mζ_m² − x_m‖ρ_m‖² − w_m'R_m w_m`;
//! - agent block m (5×5, in u_m): `g_m + φ_m'T_mφ_m`; Laplacian block (2N square, in φ):
//!   `Σ_a v_a'P_a v_a − Σ_m φ_m'T_mφ_m` (the split of the global block).
//!
//! Summing the blocks over the coordinates that link them gives F back exactly (tests below),
//! which is the (⇐) direction of every split; the (⇒) directions are checked numerically by
//! comparing the δ_max of each formulation.

use crate::error::{AnalysisError, Result};
use crate::gains::{lambda_gain, omega_gain};
use crate::lmi::certificate::Multipliers;
use crate::lmi::lemma2::Lemma2;
use crate::lmi::lmi_data::LmiData;
use crate::lmi::omega::{omega, omega_size};
use crate::lmi::omega_corrected::{omega_corrected, omega_corrected_size, CorrectedData};
use crate::lmi::theorem::Theorem;
use crate::sdp::{Lmi, SdpProblem, SymVar, Var};
use nalgebra::{DMatrix, Vector2};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Which form of Theorem 2's LMI the solver is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Formulation {
    /// The printed Ω of (27) as a single cone of size 6N̄ + 3N (small N only).
    Full,
    /// Pair blocks, group blocks, one 5N × 5N global block.
    Unsplit,
    /// Pair blocks, group blocks, agent blocks and the 2N × 2N Laplacian block.
    GlobalSplit,
    /// Pair blocks, arrow blocks, agent blocks and the Laplacian block: the default.
    #[default]
    Decomposed,
}

impl Formulation {
    /// Every formulation, from the printed Ω to the default.
    pub const ALL: [Formulation; 4] =
        [Formulation::Full, Formulation::Unsplit, Formulation::GlobalSplit, Formulation::Decomposed];

    /// The command-line name (`full`, `unsplit`, `global-split`, `decomposed`).
    pub fn name(self) -> &'static str {
        match self {
            Formulation::Full => "full",
            Formulation::Unsplit => "unsplit",
            Formulation::GlobalSplit => "global-split",
            Formulation::Decomposed => "decomposed",
        }
    }
}

impl std::str::FromStr for Formulation {
    type Err = AnalysisError;

    /// `full`, `unsplit`, `global-split` or `decomposed`.
    fn from_str(s: &str) -> Result<Self> {
        Formulation::ALL.into_iter().find(|f| f.name() == s).ok_or_else(|| AnalysisError::SearchParameter {
            what: "formulation",
            why: format!("unknown formulation \"{s}\"; use full, unsplit, global-split or decomposed"),
        })
    }
}

/// The decision variables of a formulation.
#[derive(Debug, Clone, PartialEq)]
pub struct Variables {
    /// µ of Theorem 2.
    pub mu: Var,
    /// µ_1 … µ_{N−1}.
    pub mus: Vec<Var>,
    /// S_a, in the pair order of (9).
    pub s: Vec<SymVar>,
    /// S^λ_a of the lag channel, in the pair order of (9) (Theorem 2′ only).
    pub s_lambda: Vec<SymVar>,
    /// P_(j,i) (2×2) for the pairs with j > i (not in [`Formulation::Full`]). The reversed
    /// pair's matrix is `P_(i,j) = W_{ij} − P_(j,i)`: see `Variables::pair_weight`.
    pub p: Vec<SymVar>,
    /// W_{ij} = P_(j,i) + P_(i,j) (2×2), one per unordered pair i < j: the edge weights of the
    /// Laplacian `Σ_a v_a'P_a v_a = Σ_{i<j} (φ_j − φ_i)'W_{ij}(φ_j − φ_i)`. Only these enter the
    /// Laplacian (or global) block, which halves the variables coupled there (a lossless,
    /// invertible change of variables).
    pub w: Vec<SymVar>,
    /// R_m (3×3 for Theorem 2, 2×2 for 2′, whose w_m = Ω_m has no ζ_m), one per agent (not in
    /// [`Formulation::Full`]).
    pub r: Vec<SymVar>,
    /// R_(k,m) (as R_m), one per pair, summing to R_m ([`Formulation::Decomposed`] only).
    pub r_parts: Vec<SymVar>,
    /// R^λ_(k,m) (2×2), one per pair, summing to `x_m (2Nτ_hi)² I2` (Theorem 2′,
    /// [`Formulation::Decomposed`] only).
    pub lambda_parts: Vec<SymVar>,
    /// T_m (2×2), one per agent (the split formulations only).
    pub t: Vec<SymVar>,
    /// The margin t: every block must satisfy `Q + tI ⪯ 0`.
    pub margin: Var,
    /// The number of scalar variables: `Var(0) … Var(count − 1)`.
    pub count: usize,
}

struct Allocator(usize);

impl Allocator {
    fn scalar(&mut self) -> Var {
        self.0 += 1;
        Var(self.0 - 1)
    }

    /// The SDP's own layout ([`SymVar`]), so that variable `Var(i)` of the system is variable
    /// `i` of [`LmiSystem::to_sdp`].
    fn sym(&mut self, dim: usize) -> SymVar {
        let v = SymVar::new(dim, self.0);
        self.0 += v.vars().len();
        v
    }

    fn syms(&mut self, count: usize, dim: usize) -> Vec<SymVar> {
        (0..count).map(|_| self.sym(dim)).collect()
    }
}

impl Variables {
    fn new(n: usize, formulation: Formulation, theorem: Theorem) -> Self {
        let nb = n * (n - 1);
        let corrected = theorem == Theorem::Corrected;
        let wdim = w_dim(theorem);
        let mut a = Allocator(0);
        let mu = a.scalar();
        let mus = (1..n).map(|_| a.scalar()).collect();
        let s = a.syms(nb, 2);
        let s_lambda = if corrected { a.syms(nb, 2) } else { vec![] };
        let decomposed = formulation != Formulation::Full;
        let p = if decomposed { a.syms(nb / 2, 2) } else { vec![] };
        let w = if decomposed { a.syms(nb / 2, 2) } else { vec![] };
        let r = if decomposed { a.syms(n, wdim) } else { vec![] };
        let arrows = formulation == Formulation::Decomposed;
        let r_parts = if arrows { a.syms(nb, wdim) } else { vec![] };
        let lambda_parts = if arrows && corrected { a.syms(nb, 2) } else { vec![] };
        let split = matches!(formulation, Formulation::GlobalSplit | Formulation::Decomposed);
        let t = if split { a.syms(n, 2) } else { vec![] };
        let margin = a.scalar();
        Self { mu, mus, s, s_lambda, p, w, r, r_parts, lambda_parts, t, margin, count: a.0 }
    }

    /// `P_a` of pair a = (j, i) as a combination of variables: `P_(j,i)` if j > i, else
    /// `W_{ji} − P_(i,j)`.
    fn pair_weight(&self, (j, i): (usize, usize)) -> Vec<(&SymVar, f64)> {
        let e = edge_index(i.min(j), i.max(j));
        if j > i {
            vec![(&self.p[e], 1.0)]
        } else {
            vec![(&self.w[e], 1.0), (&self.p[e], -1.0)]
        }
    }

    /// `x_m`: 1 for the first agent, `µ_m` otherwise (X1, X2 of (27)).
    fn weight(&self, m: usize) -> Weight {
        if m == 0 {
            Weight::One
        } else {
            Weight::Var(self.mus[m - 1])
        }
    }

    /// The theorem's multipliers `(µ, µ_i, S_a[, S^λ_a])` read from a solution vector.
    pub fn multipliers(&self, x: &[f64]) -> Multipliers {
        let two_by_two = |list: &[SymVar]| {
            list.iter()
                .map(|s| {
                    let v = |i, j| x[s.entry(i, j).0];
                    [[v(0, 0), v(0, 1)], [v(1, 0), v(1, 1)]]
                })
                .collect()
        };
        Multipliers {
            mu: x[self.mu.0],
            mus: self.mus.iter().map(|v| x[v.0]).collect(),
            s: two_by_two(&self.s),
            s_lambda: two_by_two(&self.s_lambda),
        }
    }
}

#[derive(Debug, Clone, Copy)]
enum Weight {
    One,
    Var(Var),
}

impl Weight {
    fn var(self) -> Option<Var> {
        match self {
            Weight::One => None,
            Weight::Var(v) => Some(v),
        }
    }
}

/// The position of the unordered pair {i, j}, i < j, in the order (0,1), (0,2), (1,2), (0,3), …
fn edge_index(i: usize, j: usize) -> usize {
    j * (j - 1) / 2 + i
}

/// The unordered pairs i < j in the order of [`edge_index`].
fn edges(n: usize) -> impl Iterator<Item = (usize, usize)> {
    (1..n).flat_map(|j| (0..j).map(move |i| (i, j)))
}

/// The dimension of `w_m`: `(Ω_m, ζ_m)` for Theorem 2, `Ω_m` for Theorem 2′ (whose ρ bound
/// does not use ζ).
fn w_dim(theorem: Theorem) -> usize {
    match theorem {
        Theorem::Paper => 3,
        Theorem::Corrected => 2,
    }
}

/// Which block of which formulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum BlockKind {
    /// The printed Ω of (27) or Ω′ of (T′7) ([`Formulation::Full`]).
    Omega,
    /// Theorem 2′'s lag group m: `x_m‖ξ′_m‖² − λ_m'Z^λ_mλ_m`.
    LambdaGroup(usize),
    /// Theorem 2′'s lag arrow block of pair a (the chordal split of the lag group).
    LambdaArrow(usize),
    /// Pair block a (4×4, in (e_a, v_a)).
    Pair(usize),
    /// Group block m (2(N − 1) square, in ω_m).
    Group(usize),
    /// Arrow block of pair a = (k, m) (in (ω_km, y)): group block m split chordally.
    Arrow(usize),
    /// The global block (5N square for Theorem 2, 4N for 2′, in u = (w_m, ρ_m)_m).
    Global,
    /// Agent block m (5×5 for Theorem 2, 4×4 for 2′, in u_m = (w_m, ρ_m)).
    Agent(usize),
    /// The Laplacian block (2N square, in φ).
    Laplacian,
}

/// A sparse linear form on a block's coordinates: `(coordinate, coefficient)` pairs.
type Row = Vec<(usize, f64)>;

/// The identity rows of coordinates `offset .. offset + len`.
fn select(offset: usize, len: usize) -> Vec<Row> {
    (offset..offset + len).map(|p| vec![(p, 1.0)]).collect()
}

/// One entry of an affine symmetric matrix: `Q_rc = Q_cr += coef · x_var` (or `coef`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Entry {
    /// The row, ≤ `col`.
    pub row: usize,
    /// The column.
    pub col: usize,
    /// The variable the coefficient multiplies; `None` for a constant.
    pub var: Option<Var>,
    /// The coefficient.
    pub coef: f64,
}

/// A block `Q(x)` of the system, required `Q(x) + tI ⪯ 0`; entries on the upper triangle.
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    /// Which block.
    pub kind: BlockKind,
    /// Its size (the number of its coordinates).
    pub dim: usize,
    entries: BTreeMap<(usize, usize, Option<Var>), f64>,
}

impl Block {
    fn new(kind: BlockKind, dim: usize, margin: Var) -> Self {
        let mut b = Self { kind, dim, entries: BTreeMap::new() };
        for p in 0..dim {
            b.add_outer(&vec![(p, 1.0)], &vec![(p, 1.0)], Some(margin), 1.0);
        }
        b
    }

    /// The entries, merged and without zeros, in a fixed order.
    pub fn entries(&self) -> impl Iterator<Item = Entry> + '_ {
        self.entries.iter().filter(|(_, &c)| c != 0.0).map(|(&(row, col, var), &coef)| Entry { row, col, var, coef })
    }

    /// `x'Qx += coef · var · (f·x)(g·x)`.
    fn add_outer(&mut self, f: &Row, g: &Row, var: Option<Var>, coef: f64) {
        for &(p, fp) in f {
            for &(q, gq) in g {
                let c = coef * fp * gq;
                let (key, value) = if p == q { ((p, p, var), c) } else { ((p.min(q), p.max(q), var), c / 2.0) };
                *self.entries.entry(key).or_insert(0.0) += value;
            }
        }
    }

    /// `x'Qx += coef · (Fx)'V(Gx)` for a symmetric matrix variable V.
    fn add_sym_form(&mut self, f: &[Row], v: &SymVar, g: &[Row], coef: f64) {
        self.add_sym_combination(f, &[(v, 1.0)], g, coef);
    }

    /// `x'Qx += coef · (Fx)'(Σ c_k V_k)(Gx)` for symmetric matrix variables V_k.
    fn add_sym_combination(&mut self, f: &[Row], v: &[(&SymVar, f64)], g: &[Row], coef: f64) {
        for (a, fa) in f.iter().enumerate() {
            for (b, gb) in g.iter().enumerate() {
                for &(vk, ck) in v {
                    self.add_outer(fa, gb, Some(vk.entry(a, b)), coef * ck);
                }
            }
        }
    }

    /// `x'Qx += coef · w · (Fx)'(Gx)` for a scalar weight w.
    fn add_weighted_form(&mut self, f: &[Row], g: &[Row], w: Weight, coef: f64) {
        for (fa, ga) in f.iter().zip(g) {
            self.add_outer(fa, ga, w.var(), coef);
        }
    }

    /// The symmetric matrix `Q(x) + x_t I` at a point x.
    pub fn matrix(&self, x: &[f64]) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(self.dim, self.dim);
        for e in self.entries() {
            let v = e.coef * e.var.map_or(1.0, |v| x[v.0]);
            m[(e.row, e.col)] += v;
            if e.row != e.col {
                m[(e.col, e.row)] += v;
            }
        }
        m
    }
}

/// A linear equality `Σ coef·x = rhs`.
#[derive(Debug, Clone, PartialEq)]
pub struct Equality {
    /// The `(variable, coefficient)` terms.
    pub terms: Vec<(Var, f64)>,
    /// The right-hand side.
    pub rhs: f64,
}

/// A formulation built for given (scaled) data: blocks, linear equalities, and the constraint
/// µ ≥ 0 (Theorem 2's µ > 0; strict follows from Ω ≺ 0 when K > β/N).
#[derive(Debug, Clone)]
pub struct LmiSystem {
    /// The formulation built.
    pub formulation: Formulation,
    /// The theorem of the data.
    pub theorem: Theorem,
    /// The decision variables.
    pub vars: Variables,
    /// The blocks, each required `Q(x) + tI ⪯ 0`.
    pub blocks: Vec<Block>,
    /// The linear equalities (the sums of the chordal splits).
    pub equalities: Vec<Equality>,
}

/// The scalars of the data that the blocks use.
struct Coefficients {
    n: usize,
    k: f64,
    beta: f64,
    delta: f64,
    theorem: Theorem,
    /// c̄_k = Σ_j c⊥_kj with c⊥' = [c^y, −c^x].
    c_bar: Vec<Vector2<f64>>,
    /// h_m = ‖Σ_k c_km‖ / H.
    h: Vec<f64>,
    /// The weights of S_a and S^λ_a on ψ_a: 1, 0 (Theorem 2); g_ω², g_λ² (Theorem 2′).
    psi_weights: (f64, f64),
    /// `2Nτ_hi` and the centred target points c̃_k of the lag matrix E of (T′5).
    lag: f64,
    c_tilde: Vec<Vector2<f64>>,
}

impl Coefficients {
    fn new(data: &LmiData) -> Self {
        let f = &data.formation;
        let n = f.n();
        let c_bar = (0..n)
            .map(|k| {
                let s: Vector2<f64> = (0..n).map(|j| f.c(k, j)).sum();
                Vector2::new(s.y, -s.x)
            })
            .collect();
        let h = (0..n).map(|m| f.sum_c_into(m).norm() / data.h).collect();
        let mean: Vector2<f64> = f.points().iter().sum::<Vector2<f64>>() / n as f64;
        let c_tilde = f.points().iter().map(|p| p - mean).collect();
        let psi_weights = match data.theorem {
            Theorem::Paper => (1.0, 0.0),
            Theorem::Corrected => (
                omega_gain(data.beta, data.tau_lo, data.tau_hi()).powi(2),
                lambda_gain(data.beta, data.tau_hi()).powi(2),
            ),
        };
        Self {
            n,
            k: data.k,
            beta: data.beta,
            delta: data.delta,
            theorem: data.theorem,
            c_bar,
            h,
            psi_weights,
            lag: 2.0 * n as f64 * data.tau_hi(),
            c_tilde,
        }
    }

    fn w_dim(&self) -> usize {
        w_dim(self.theorem)
    }

    /// `A_k ω = (ω, c̄_k'ω)` (Theorem 2) or `ω` (Theorem 2′) as rows on the coordinates
    /// `offset, offset + 1`.
    fn a_rows(&self, k: usize, offset: usize) -> Vec<Row> {
        let c = self.c_bar[k];
        let mut rows = vec![vec![(offset, 1.0)], vec![(offset + 1, 1.0)]];
        if self.theorem == Theorem::Paper {
            rows.push(vec![(offset, c.x), (offset + 1, c.y)]);
        }
        rows
    }

    /// `C_k λ = (c̃_k'λ, c̃⊥_k'λ)` as rows on the coordinates `offset, offset + 1`.
    fn lag_rows(&self, k: usize, offset: usize) -> Vec<Row> {
        let c = self.c_tilde[k];
        vec![vec![(offset, c.x), (offset + 1, c.y)], vec![(offset, -c.y), (offset + 1, c.x)]]
    }

    /// `φ_m = (δ/2)Ω_m − h_mρ_m` on an agent's coordinates `u_m = (w, ρ)` at `offset`.
    fn phi_rows(&self, m: usize, offset: usize, sign: f64) -> Vec<Row> {
        let rho = offset + self.w_dim();
        (0..2).map(|c| vec![(offset + c, sign * self.delta / 2.0), (rho + c, -sign * self.h[m])]).collect()
    }

    /// The agent coordinates' dimension, `dim w + 2`.
    fn agent_dim(&self) -> usize {
        self.w_dim() + 2
    }
}

impl LmiSystem {
    /// The blocks of `formulation` for `data` (give it scaled data: see [`crate::lmi::units`]).
    pub fn build(data: &LmiData, formulation: Formulation) -> Result<Self> {
        Self::build_with(data, formulation, None)
    }

    /// As [`LmiSystem::build`], with Theorem 2′'s gains `(g_ω, g_λ)` replaced: for the test
    /// that the weighting matters (with `(1, 1)` the solver may claim intervals that the
    /// constant-delay loop refutes). Solutions are not certificates: [`crate::lmi::theorem2::certify`]
    /// always uses the true gains.
    pub fn build_with_gains(data: &LmiData, formulation: Formulation, gains: (f64, f64)) -> Result<Self> {
        Self::build_with(data, formulation, Some(gains))
    }

    fn build_with(data: &LmiData, formulation: Formulation, gains: Option<(f64, f64)>) -> Result<Self> {
        let n = data.formation.n();
        if formulation != Formulation::Full && n < 3 && data.theorem == Theorem::Paper {
            // A_m of the group block has rank 2 < 3 at N = 2: the split would lose feasibility.
            return Err(AnalysisError::TooFewAgentsFor { formulation: formulation.name(), min: 3, n });
        }
        let vars = Variables::new(n, formulation, data.theorem);
        let mut co = Coefficients::new(data);
        if let (Some((g_omega, g_lambda)), Theorem::Corrected) = (gains, data.theorem) {
            co.psi_weights = (g_omega * g_omega, g_lambda * g_lambda);
        }
        let corrected = data.theorem == Theorem::Corrected;
        let mut blocks = Vec::new();
        let mut equalities = Vec::new();
        match formulation {
            Formulation::Full => blocks.push(full_block(data, &vars)?),
            _ => {
                let pairs = data.formation.pairs();
                blocks.extend((0..pairs.len()).map(|a| pair_block(&co, &vars, a)));
                if formulation == Formulation::Decomposed {
                    blocks.extend((0..pairs.len()).map(|a| arrow_block(&co, &vars, pairs.pair(a), a)));
                    equalities.extend(arrow_sums(&vars, n, co.w_dim()));
                    if corrected {
                        blocks.extend((0..pairs.len()).map(|a| lambda_arrow_block(&co, &vars, pairs.pair(a), a)));
                        equalities.extend(lambda_arrow_sums(&co, &vars));
                    }
                } else {
                    blocks.extend((0..n).map(|m| group_block(&co, &vars, m)));
                    if corrected {
                        blocks.extend((0..n).map(|m| lambda_group_block(&co, &vars, m)));
                    }
                }
                if formulation == Formulation::Unsplit {
                    blocks.push(global_block(&co, &vars));
                } else {
                    blocks.extend((0..n).map(|m| agent_block(&co, &vars, m)));
                    blocks.push(laplacian_block(&co, &vars));
                }
            }
        }
        Ok(Self { formulation, theorem: data.theorem, vars, blocks, equalities })
    }
}

impl LmiSystem {
    /// The SDP: every block as `−(Q + tI) ⪰ 0`, the equalities, µ ≥ 0, maximise t.
    /// Variable `Var(i)` of the system is variable `i` of the SDP.
    pub fn to_sdp(&self) -> SdpProblem {
        let mut problem = SdpProblem::new();
        for _ in 0..self.vars.count {
            problem.add_var();
        }
        for block in &self.blocks {
            let mut lmi = Lmi::new(block.dim);
            for e in block.entries() {
                match e.var {
                    None => lmi.constant(e.row, e.col, -e.coef),
                    Some(v) => lmi.term(e.row, e.col, v, -e.coef),
                }
            }
            problem.add_psd(lmi);
        }
        for eq in &self.equalities {
            problem.add_eq(&eq.terms, eq.rhs);
        }
        problem.add_le(&[(self.vars.mu, -1.0)], 0.0);
        problem.minimize(&[(self.vars.margin, -1.0)]);
        problem
    }
}

/// Pair block a = (j, i), coordinates (e, v):
/// `[[(2µβ − 2µKN)I + K²N²S̃_a, µKI − K²NS̃_a], [∗, K²S̃_a − P_a]]`, with the weight of ψ_a
/// `S̃_a = S_a` (Theorem 2) or `g_ω²S_a + g_λ²S^λ_a` (Theorem 2′, (T′7)).
fn pair_block(co: &Coefficients, vars: &Variables, a: usize) -> Block {
    let (k, nf) = (co.k, co.n as f64);
    let mut b = Block::new(BlockKind::Pair(a), 4, vars.margin);
    let (e, v) = (select(0, 2), select(2, 2));
    b.add_weighted_form(&e, &v, Weight::Var(vars.mu), 2.0 * k);
    b.add_weighted_form(&e, &e, Weight::Var(vars.mu), 2.0 * co.beta - 2.0 * k * nf);
    let v_minus_ne: Vec<Row> = (0..2).map(|c| vec![(c, -nf), (2 + c, 1.0)]).collect();
    let (w_omega, w_lambda) = co.psi_weights;
    let mut psi_weight = vec![(&vars.s[a], w_omega)];
    if co.theorem == Theorem::Corrected {
        psi_weight.push((&vars.s_lambda[a], w_lambda));
    }
    b.add_sym_combination(&v_minus_ne, &psi_weight, &v_minus_ne, k * k);
    b.add_sym_combination(&v, &vars.pair_weight(pfc_models::PairOrder::new(co.n).pair(a)), &v, -1.0);
    b
}

/// The other agents k ≠ m of group m, in increasing order.
fn others(n: usize, m: usize) -> impl Iterator<Item = usize> {
    (0..n).filter(move |&k| k != m)
}

/// Group block m, coordinates ω_m = (ω_km)_{k≠m}: `A_m'R_mA_m − Z_m`.
fn group_block(co: &Coefficients, vars: &Variables, m: usize) -> Block {
    let n = co.n;
    let pairs = pfc_models::PairOrder::new(n);
    let mut b = Block::new(BlockKind::Group(m), 2 * (n - 1), vars.margin);
    let mut a_m: Vec<Row> = vec![vec![]; co.w_dim()];
    for (l, k) in others(n, m).enumerate() {
        for (row, part) in a_m.iter_mut().zip(co.a_rows(k, 2 * l)) {
            row.extend(part);
        }
        let e = select(2 * l, 2);
        b.add_sym_form(&e, &vars.s[pairs.index(k, m)], &e, -1.0);
    }
    b.add_sym_form(&a_m, &vars.r[m], &a_m, 1.0);
    b
}

/// Arrow block a = (k, m), coordinates (ω, y): `−[[S_a, A_k'R_m], [R_mA_k, R_a]]`.
fn arrow_block(co: &Coefficients, vars: &Variables, (k, m): (usize, usize), a: usize) -> Block {
    let wdim = co.w_dim();
    let mut b = Block::new(BlockKind::Arrow(a), 2 + wdim, vars.margin);
    let (omega, y) = (select(0, 2), select(2, wdim));
    b.add_sym_form(&omega, &vars.s[a], &omega, -1.0);
    b.add_sym_form(&co.a_rows(k, 0), &vars.r[m], &y, -2.0);
    b.add_sym_form(&y, &vars.r_parts[a], &y, -1.0);
    b
}

/// `R_m − Σ_k R_(k,m) = 0`, entry by entry.
fn arrow_sums(vars: &Variables, n: usize, wdim: usize) -> Vec<Equality> {
    let pairs = pfc_models::PairOrder::new(n);
    let mut out = Vec::new();
    for m in 0..n {
        for i in 0..wdim {
            for j in i..wdim {
                let mut terms = vec![(vars.r[m].entry(i, j), 1.0)];
                terms.extend(others(n, m).map(|k| (vars.r_parts[pairs.index(k, m)].entry(i, j), -1.0)));
                out.push(Equality { terms, rhs: 0.0 });
            }
        }
    }
    out
}

/// Lag group block m (Theorem 2′), coordinates λ_m = (λ_km)_{k≠m}:
/// `x_m‖ξ′_m‖² − λ_m'Z^λ_mλ_m`, `ξ′_m = 2Nτ_hi Σ_k C_kλ_km` ((T′5); the λ̄ block of (T′7)).
fn lambda_group_block(co: &Coefficients, vars: &Variables, m: usize) -> Block {
    let n = co.n;
    let pairs = pfc_models::PairOrder::new(n);
    let mut b = Block::new(BlockKind::LambdaGroup(m), 2 * (n - 1), vars.margin);
    let mut xi: Vec<Row> = vec![vec![]; 2];
    for (l, k) in others(n, m).enumerate() {
        for (row, part) in xi.iter_mut().zip(co.lag_rows(k, 2 * l)) {
            row.extend(part);
        }
        let e = select(2 * l, 2);
        b.add_sym_form(&e, &vars.s_lambda[pairs.index(k, m)], &e, -1.0);
    }
    b.add_weighted_form(&xi, &xi, vars.weight(m), co.lag * co.lag);
    b
}

/// Lag arrow block a = (k, m) (Theorem 2′), coordinates (λ, y):
/// `−[λ; y]'[[S^λ_a, C_k'R], [RC_k, R^λ_a]][λ; y]` with `R = x_m(2Nτ_hi)² I2` and
/// `Σ_k R^λ_(k,m) = R`: the chordal split of the lag group block, as for the ω groups.
fn lambda_arrow_block(co: &Coefficients, vars: &Variables, (k, m): (usize, usize), a: usize) -> Block {
    let mut b = Block::new(BlockKind::LambdaArrow(a), 4, vars.margin);
    let (lambda, y) = (select(0, 2), select(2, 2));
    b.add_sym_form(&lambda, &vars.s_lambda[a], &lambda, -1.0);
    b.add_weighted_form(&co.lag_rows(k, 0), &y, vars.weight(m), -2.0 * co.lag * co.lag);
    b.add_sym_form(&y, &vars.lambda_parts[a], &y, -1.0);
    b
}

/// `Σ_k R^λ_(k,m) = x_m(2Nτ_hi)² I2`, entry by entry (x_1 = 1 gives a constant right side).
fn lambda_arrow_sums(co: &Coefficients, vars: &Variables) -> Vec<Equality> {
    let n = co.n;
    let pairs = pfc_models::PairOrder::new(n);
    let c2 = co.lag * co.lag;
    let mut out = Vec::new();
    for m in 0..n {
        for (i, j) in [(0, 0), (0, 1), (1, 1)] {
            let mut terms: Vec<(Var, f64)> =
                others(n, m).map(|k| (vars.lambda_parts[pairs.index(k, m)].entry(i, j), 1.0)).collect();
            let diagonal = i == j;
            let rhs = match (diagonal, vars.weight(m)) {
                (false, _) => 0.0,
                (true, Weight::One) => c2,
                (true, Weight::Var(x)) => {
                    terms.push((x, -c2));
                    0.0
                }
            };
            out.push(Equality { terms, rhs });
        }
    }
    out
}

/// `g_m = δ²x_mζ_m² − x_m‖ρ_m‖² − w_m'R_m w_m` (Theorem 2), or `−x_m‖ρ_m‖² − Ω_m'R_mΩ_m`
/// (Theorem 2′, where ρ is bounded through λ, not ζ) on the agent coordinates at `offset`.
fn add_agent_terms(b: &mut Block, co: &Coefficients, vars: &Variables, m: usize, offset: usize) {
    let wdim = co.w_dim();
    let rho = select(offset + wdim, 2);
    let w = select(offset, wdim);
    if co.theorem == Theorem::Paper {
        let zeta = vec![vec![(offset + 2, 1.0)]];
        b.add_weighted_form(&zeta, &zeta, vars.weight(m), co.delta * co.delta);
    }
    b.add_weighted_form(&rho, &rho, vars.weight(m), -1.0);
    b.add_sym_form(&w, &vars.r[m], &w, -1.0);
}

/// The global block, coordinates u = (w_m, ρ_m)_m: `Σ_{i<j} v'W_{ij}v + Σ_m g_m`,
/// `v = φ_j − φ_i`.
fn global_block(co: &Coefficients, vars: &Variables) -> Block {
    let (n, d) = (co.n, co.agent_dim());
    let mut b = Block::new(BlockKind::Global, d * n, vars.margin);
    for (e, (i, j)) in edges(n).enumerate() {
        let v: Vec<Row> = co
            .phi_rows(j, d * j, 1.0)
            .into_iter()
            .zip(co.phi_rows(i, d * i, -1.0))
            .map(|(x, y)| [x, y].concat())
            .collect();
        b.add_sym_form(&v, &vars.w[e], &v, 1.0);
    }
    for m in 0..n {
        add_agent_terms(&mut b, co, vars, m, d * m);
    }
    b
}

/// Agent block m, coordinates u_m: `g_m + φ_m'T_mφ_m`.
fn agent_block(co: &Coefficients, vars: &Variables, m: usize) -> Block {
    let mut b = Block::new(BlockKind::Agent(m), co.agent_dim(), vars.margin);
    add_agent_terms(&mut b, co, vars, m, 0);
    let phi = co.phi_rows(m, 0, 1.0);
    b.add_sym_form(&phi, &vars.t[m], &phi, 1.0);
    b
}

/// The Laplacian block, coordinates φ = (φ_m)_m: `Σ_{i<j} v'W_{ij}v − Σ_m φ_m'T_mφ_m`.
fn laplacian_block(co: &Coefficients, vars: &Variables) -> Block {
    let n = co.n;
    let mut b = Block::new(BlockKind::Laplacian, 2 * n, vars.margin);
    for (e, (i, j)) in edges(n).enumerate() {
        let v: Vec<Row> = (0..2).map(|c| vec![(2 * j + c, 1.0), (2 * i + c, -1.0)]).collect();
        b.add_sym_form(&v, &vars.w[e], &v, 1.0);
    }
    for m in 0..n {
        let phi = select(2 * m, 2);
        b.add_sym_form(&phi, &vars.t[m], &phi, -1.0);
    }
    b
}

/// The printed Ω of (27), or Ω′ of (T′7), as one block: it is affine in the multipliers
/// (x_1 = 1 is its constant part), so its coefficient matrices are read off the literal
/// assembly at unit multipliers.
fn full_block(data: &LmiData, vars: &Variables) -> Result<Block> {
    let n = data.formation.n();
    let lemma2 = Lemma2::new(&data.formation, data.h)?;
    let corrected = data.theorem == Theorem::Corrected;
    let at = |m: &Multipliers| match data.theorem {
        Theorem::Paper => omega(&lemma2, data.k, data.beta, data.delta, m).mid,
        Theorem::Corrected => omega_corrected(&lemma2, &data.formation, corrected_data(data), m).mid,
    };
    let nb = n * (n - 1);
    let zero = Multipliers {
        mu: 0.0,
        mus: vec![0.0; n - 1],
        s: vec![[[0.0; 2]; 2]; nb],
        s_lambda: if corrected { vec![[[0.0; 2]; 2]; nb] } else { vec![] },
    };
    let constant = at(&zero);
    let size = if corrected { omega_corrected_size(n) } else { omega_size(n) };
    let mut b = Block::new(BlockKind::Omega, size, vars.margin);
    let mut add = |matrix: &DMatrix<f64>, var: Option<Var>| {
        for c in 0..matrix.ncols() {
            for r in 0..=c {
                if matrix[(r, c)] != 0.0 {
                    b.entries.insert((r, c, var), matrix[(r, c)]);
                }
            }
        }
    };
    add(&constant, None);
    let mut unit = |set: &dyn Fn(&mut Multipliers), var: Var| {
        let mut m = zero.clone();
        set(&mut m);
        add(&(at(&m) - &constant), Some(var));
    };
    unit(&|m| m.mu = 1.0, vars.mu);
    for (i, &v) in vars.mus.iter().enumerate() {
        unit(&|m| m.mus[i] = 1.0, v);
    }
    for (a, s) in vars.s.iter().enumerate() {
        unit(&|m| m.s[a][0][0] = 1.0, s.entry(0, 0));
        unit(&|m| (m.s[a][0][1], m.s[a][1][0]) = (1.0, 1.0), s.entry(0, 1));
        unit(&|m| m.s[a][1][1] = 1.0, s.entry(1, 1));
    }
    for (a, s) in vars.s_lambda.iter().enumerate() {
        unit(&|m| m.s_lambda[a][0][0] = 1.0, s.entry(0, 0));
        unit(&|m| (m.s_lambda[a][0][1], m.s_lambda[a][1][0]) = (1.0, 1.0), s.entry(0, 1));
        unit(&|m| m.s_lambda[a][1][1] = 1.0, s.entry(1, 1));
    }
    Ok(b)
}

/// The scalars of Ω′ for Theorem-2′ data.
pub fn corrected_data(data: &LmiData) -> CorrectedData {
    CorrectedData { k: data.k, beta: data.beta, tau_lo: data.tau_lo, tau_hi: data.tau_hi() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{random_formation, random_multipliers, written_out_form};
    use nalgebra::DVector;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn quad(q: &DMatrix<f64>, z: &[f64]) -> f64 {
        let z = DVector::from_column_slice(z);
        (z.transpose() * q * &z)[(0, 0)]
    }

    /// A solution vector with the given multipliers, random P, R, R_parts, T, and t = 0.
    fn point(vars: &Variables, m: &Multipliers, rng: &mut ChaCha8Rng) -> Vec<f64> {
        let mut x: Vec<f64> = (0..vars.count).map(|_| rng.gen_range(-1.0..1.0)).collect();
        x[vars.mu.0] = m.mu;
        for (v, &val) in vars.mus.iter().zip(&m.mus) {
            x[v.0] = val;
        }
        for (s, val) in vars.s.iter().zip(&m.s).chain(vars.s_lambda.iter().zip(&m.s_lambda)) {
            x[s.entry(0, 0).0] = val[0][0];
            x[s.entry(0, 1).0] = val[0][1];
            x[s.entry(1, 1).0] = val[1][1];
        }
        x[vars.margin.0] = 0.0;
        x
    }

    /// Sets the first variable of every equality so that it holds (the arrow parts sum to R_m).
    fn satisfy_equalities(sys: &LmiSystem, x: &mut [f64]) {
        for eq in &sys.equalities {
            let (first, c0) = eq.terms[0];
            let rest: f64 = eq.terms[1..].iter().map(|(v, c)| c * x[v.0]).sum();
            x[first.0] = (eq.rhs - rest) / c0;
        }
    }

    /// Theorem 2′: the blocks of every formulation, evaluated on the coordinates that link them
    /// (y = −Ω_m on ω arrows, y = −Σ_k C_kλ_km on lag arrows), sum to the Schur complement of
    /// the literal Ω′ of (T′7) on its last block, for random data and multipliers.
    #[test]
    fn corrected_blocks_sum_to_the_schur_form_of_omega_corrected() {
        let mut rng = ChaCha8Rng::seed_from_u64(31);
        for formulation in [Formulation::Unsplit, Formulation::GlobalSplit, Formulation::Decomposed, Formulation::Full]
        {
            for n in [2, 3, 5] {
                let f = random_formation(&mut rng, n);
                let h = f.assumption1_sum_at_target() * 0.7;
                let data =
                    LmiData::new(f.clone(), 0.3, 0.05, 1.7, h).unwrap().with_theorem(Theorem::Corrected, 0.9).unwrap();
                let sys = LmiSystem::build(&data, formulation).unwrap();
                let mut m = random_multipliers(&mut rng, n);
                m.s_lambda = random_multipliers(&mut rng, n).s;
                let mut x = point(&sys.vars, &m, &mut rng);
                satisfy_equalities(&sys, &mut x);
                let nb2 = 2 * n * (n - 1);
                let rand_vec =
                    |len: usize, rng: &mut ChaCha8Rng| DVector::from_fn(len, |_, _| rng.gen_range(-1.0..1.0));
                let (e, w, lam, r) = (
                    rand_vec(nb2, &mut rng),
                    rand_vec(nb2, &mut rng),
                    rand_vec(nb2, &mut rng),
                    rand_vec(2 * n, &mut rng),
                );
                let om = omega_corrected(&Lemma2::new(&f, h).unwrap(), &f, corrected_data(&data), &m).mid;
                let top = 3 * nb2 + 2 * n;
                let schur = om.view((0, 0), (top, top))
                    + om.view((0, top), (top, nb2))
                        * (-om.view((top, top), (nb2, nb2))).try_inverse().unwrap()
                        * om.view((0, top), (top, nb2)).transpose();
                let z =
                    DVector::from_iterator(top, e.iter().chain(w.iter()).chain(lam.iter()).chain(r.iter()).copied());
                let expected = (z.transpose() * &schur * &z)[(0, 0)];
                let co = Coefficients::new(&data);
                let total: f64 = sys
                    .blocks
                    .iter()
                    .map(|b| {
                        let coords = if b.kind == BlockKind::Omega {
                            let s = DVector::from_iterator(
                                top + nb2,
                                z.iter().copied().chain(std::iter::repeat_n(0.0, nb2)),
                            );
                            let best = (-om.view((top, top), (nb2, nb2))).try_inverse().unwrap()
                                * om.view((0, top), (top, nb2)).transpose()
                                * &z;
                            let mut s = s;
                            s.rows_mut(top, nb2).copy_from(&best);
                            s.as_slice().to_vec()
                        } else {
                            corrected_coordinates(b.kind, &co, &e, &w, &lam, &r)
                        };
                        quad(&b.matrix(&x), &coords)
                    })
                    .sum();
                assert!(
                    (total - expected).abs() < 1e-8 * (1.0 + expected.abs()),
                    "{formulation:?}, N = {n}: {total} vs {expected}"
                );
            }
        }
    }

    /// The coordinates of a Theorem-2′ block from (ē, ω̄, λ̄, ρ̄).
    fn corrected_coordinates(
        kind: BlockKind,
        co: &Coefficients,
        e: &DVector<f64>,
        w: &DVector<f64>,
        lam: &DVector<f64>,
        r: &DVector<f64>,
    ) -> Vec<f64> {
        let n = co.n;
        let p = pfc_models::PairOrder::new(n);
        let two = |v: &DVector<f64>, a: usize| Vector2::new(v[2 * a], v[2 * a + 1]);
        let omega_sum = |m: usize| -> Vector2<f64> { others(n, m).map(|k| two(w, p.index(k, m))).sum() };
        let phi = |m: usize| omega_sum(m) * (co.delta / 2.0) - two(r, m) * co.h[m];
        let lag = |m: usize| -> Vector2<f64> {
            others(n, m)
                .map(|k| {
                    let (c, l) = (co.c_tilde[k], two(lam, p.index(k, m)));
                    Vector2::new(c.x * l.x + c.y * l.y, -c.y * l.x + c.x * l.y)
                })
                .sum()
        };
        let agent = |m: usize| {
            let (o, rho) = (omega_sum(m), two(r, m));
            vec![o.x, o.y, rho.x, rho.y]
        };
        match kind {
            BlockKind::Pair(a) => {
                let (j, i) = p.pair(a);
                let (ea, va) = (two(e, a), phi(j) - phi(i));
                vec![ea.x, ea.y, va.x, va.y]
            }
            BlockKind::Group(m) => others(n, m).flat_map(|k| two(w, p.index(k, m)).as_slice().to_vec()).collect(),
            BlockKind::Arrow(a) => {
                let (_, m) = p.pair(a);
                let (o, s) = (two(w, a), omega_sum(m));
                vec![o.x, o.y, -s.x, -s.y]
            }
            BlockKind::LambdaGroup(m) => {
                others(n, m).flat_map(|k| two(lam, p.index(k, m)).as_slice().to_vec()).collect()
            }
            BlockKind::LambdaArrow(a) => {
                let (_, m) = p.pair(a);
                let (l, s) = (two(lam, a), lag(m));
                vec![l.x, l.y, -s.x, -s.y]
            }
            BlockKind::Global => (0..n).flat_map(agent).collect(),
            BlockKind::Agent(m) => agent(m),
            BlockKind::Laplacian => (0..n).flat_map(|m| phi(m).as_slice().to_vec()).collect(),
            BlockKind::Omega => unreachable!("handled by the caller"),
        }
    }

    struct Coordinates {
        e: DVector<f64>,
        w: DVector<f64>,
        r: DVector<f64>,
    }

    impl Coordinates {
        fn pair(&self, v: &DVector<f64>, a: usize) -> Vector2<f64> {
            Vector2::new(v[2 * a], v[2 * a + 1])
        }
        fn omega_sum(&self, n: usize, m: usize) -> Vector2<f64> {
            let p = pfc_models::PairOrder::new(n);
            others(n, m).map(|k| self.pair(&self.w, p.index(k, m))).sum()
        }
        fn zeta(&self, co: &Coefficients, m: usize) -> f64 {
            let p = pfc_models::PairOrder::new(co.n);
            others(co.n, m).map(|k| co.c_bar[k].dot(&self.pair(&self.w, p.index(k, m)))).sum()
        }
        fn phi(&self, co: &Coefficients, m: usize) -> Vector2<f64> {
            self.omega_sum(co.n, m) * (co.delta / 2.0) - self.pair(&self.r, m) * co.h[m]
        }
        /// u_m = (Ω_m, ζ_m, ρ_m).
        fn agent(&self, co: &Coefficients, m: usize) -> Vec<f64> {
            let (o, rho) = (self.omega_sum(co.n, m), self.pair(&self.r, m));
            vec![o.x, o.y, self.zeta(co, m), rho.x, rho.y]
        }
    }

    /// The coordinates on which each block is evaluated, from (ē, ω̄, ρ̄).
    fn block_coordinates(kind: BlockKind, co: &Coefficients, z: &Coordinates) -> Vec<f64> {
        let n = co.n;
        let p = pfc_models::PairOrder::new(n);
        match kind {
            BlockKind::Pair(a) => {
                let (j, i) = p.pair(a);
                let (e, v) = (z.pair(&z.e, a), z.phi(co, j) - z.phi(co, i));
                vec![e.x, e.y, v.x, v.y]
            }
            BlockKind::Group(m) => others(n, m).flat_map(|k| z.pair(&z.w, p.index(k, m)).as_slice().to_vec()).collect(),
            BlockKind::Arrow(a) => {
                // y = −A_mω_m: the vector that turns Σ_k arrow forms into the group form
                let (_, m) = p.pair(a);
                let (o, w) = (z.pair(&z.w, a), z.agent(co, m));
                vec![o.x, o.y, -w[0], -w[1], -w[2]]
            }
            BlockKind::Global => (0..n).flat_map(|m| z.agent(co, m)).collect(),
            BlockKind::Agent(m) => z.agent(co, m),
            BlockKind::Laplacian => (0..n).flat_map(|m| z.phi(co, m).as_slice().to_vec()).collect(),
            BlockKind::Omega => unreachable!("the full block is tested against Ω itself"),
            BlockKind::LambdaGroup(_) | BlockKind::LambdaArrow(_) => unreachable!("Theorem 2 has no lag blocks"),
        }
    }

    /// The (⇐) direction of every split, as an identity: the blocks' forms, evaluated on the
    /// coordinates that link them, sum to the written-out F of Ω for any multipliers and any
    /// P, R, R_(k,m) (with Σ_k R_(k,m) = R_m), T.
    #[test]
    fn blocks_sum_to_the_form_of_omega() {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        for formulation in [Formulation::Unsplit, Formulation::GlobalSplit, Formulation::Decomposed] {
            for n in [3, 4, 6] {
                let f = random_formation(&mut rng, n);
                let h = f.assumption1_sum_at_target() * 0.7;
                let data = LmiData::new(f.clone(), 0.3, 0.05, 1.7, h).unwrap();
                let sys = LmiSystem::build(&data, formulation).unwrap();
                let m = random_multipliers(&mut rng, n);
                let mut x = point(&sys.vars, &m, &mut rng);
                satisfy_equalities(&sys, &mut x);
                let co = Coefficients::new(&data);
                let nb2 = 2 * n * (n - 1);
                let z = Coordinates {
                    e: DVector::from_fn(nb2, |_, _| rng.gen_range(-1.0..1.0)),
                    w: DVector::from_fn(nb2, |_, _| rng.gen_range(-1.0..1.0)),
                    r: DVector::from_fn(2 * n, |_, _| rng.gen_range(-1.0..1.0)),
                };
                let total: f64 =
                    sys.blocks.iter().map(|b| quad(&b.matrix(&x), &block_coordinates(b.kind, &co, &z))).sum();
                let expected = written_out_form(&f, h, data.k, data.beta, data.delta, &m, &z.e, &z.w, &z.r);
                assert!(
                    (total - expected).abs() < 1e-9 * (1.0 + expected.abs()),
                    "{formulation:?}, N = {n}: {total} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn full_block_reproduces_omega() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let f = random_formation(&mut rng, 4);
        let h = f.assumption1_sum_at_target();
        let data = LmiData::new(f.clone(), 0.2, 0.01, 2.5, h).unwrap();
        let sys = LmiSystem::build(&data, Formulation::Full).unwrap();
        let m = random_multipliers(&mut rng, 4);
        let x = point(&sys.vars, &m, &mut rng);
        let expected = omega(&Lemma2::new(&f, h).unwrap(), 0.2, 0.01, 2.5, &m).mid;
        let got = sys.blocks[0].matrix(&x);
        assert!((got - &expected).abs().max() < 1e-12 * (1.0 + expected.abs().max()));
    }

    #[test]
    fn block_counts_and_sizes() {
        let f = pfc_models::Formation::circle(12, 6.0).unwrap();
        let data = LmiData::new(f, 1e-3, 0.01, 60.0, 100.0).unwrap();
        let sizes = |form| {
            let sys = LmiSystem::build(&data, form).unwrap();
            let mut s: Vec<usize> = sys.blocks.iter().map(|b| b.dim).collect();
            s.sort();
            s.dedup_by(|a, b| a == b);
            (sys.blocks.len(), s)
        };
        assert_eq!(sizes(Formulation::Unsplit), (132 + 12 + 1, vec![4, 22, 60]));
        assert_eq!(sizes(Formulation::GlobalSplit), (132 + 12 + 12 + 1, vec![4, 5, 22, 24]));
        assert_eq!(sizes(Formulation::Decomposed), (132 + 132 + 12 + 1, vec![4, 5, 24]));
    }

    #[test]
    fn formulations_parse_from_their_names() {
        for f in Formulation::ALL {
            assert_eq!(f.name().parse::<Formulation>(), Ok(f));
        }
        assert!("split".parse::<Formulation>().unwrap_err().to_string().contains("global-split"));
    }

    #[test]
    fn two_agents_need_the_full_formulation() {
        let f = pfc_models::Formation::circle(2, 1.0).unwrap();
        let data = LmiData::new(f, 1.0, 0.1, 1.0, 8.0).unwrap();
        assert!(matches!(
            LmiSystem::build(&data, Formulation::Decomposed),
            Err(AnalysisError::TooFewAgentsFor { min: 3, n: 2, .. })
        ));
        assert!(LmiSystem::build(&data, Formulation::Full).is_ok());
    }
}
