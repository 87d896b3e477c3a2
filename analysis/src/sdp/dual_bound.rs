//! A rigorous upper bound on the margin of an SDP from (approximate) dual multipliers:
//! the dual half of the rigorous checks (`docs/lmi-infeasibility.md`).
//!
//! For LMIs `M_i(x) = F_0^i + Σ_k x_k F_k^i ⪰ 0`, rows `a_jᵀx ≤ r_j`, `g_eᵀx = h_e`, and any
//! `Z_i ⪰ 0`, `λ ≥ 0`, `y`, every feasible x satisfies (module docs of [`super`])
//!
//! `0 ≤ Σ_i ⟨M_i(x), Z_i⟩ + Σ_j λ_j (r_j − a_jᵀx) + Σ_e y_e (h_e − g_eᵀx) = D + Σ_k x_k ρ_k`,
//!
//! `D = Σ_i ⟨F_0^i, Z_i⟩ + λᵀr + yᵀh`, `ρ_k = Σ_i ⟨F_k^i, Z_i⟩ − Σ_j λ_j a_jk − Σ_e y_e g_ek`.
//! With a margin variable t entering every block as `−t I` (so that `ρ_t = −Σ_i tr Z_i`), this
//! reads `t Σ tr Z_i ≤ D + Σ_{k ≠ t} x_k ρ_k`. If `D < 0`, no x with `‖x‖_∞ < R = −D/Σ|ρ_k|`
//! (over k ≠ t) has a t ≥ 0: no point of that box makes every block `−M_i` negative definite
//! (not even semidefinite).
//!
//! The multipliers are the solver's, made exactly admissible first: each `Z_i` whose
//! floating-point eigenvalues are only slightly negative is shifted to `Z_i + η_i I` (computed
//! in floating point; the computed matrix is the multiplier used), and that matrix is proven
//! positive definite by the rigorous Cholesky test of [`crate::rigorous::check`]; `λ` is clipped at 0.
//! Then `D`, `ρ` and `Σ tr Z_i` are enclosed in ball arithmetic ([`crate::rigorous::ball`]). Every
//! statement is about the SDP as given: its floating-point coefficients taken as exact.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::{DualSolution, SdpProblem, Var};
use crate::rigorous::ball::{upper_bound, Ball, BallMatrix};
use crate::rigorous::check::check_negative_definite;

/// How negative a dual matrix's smallest floating-point eigenvalue may be, relative to its
/// largest absolute eigenvalue, and still be shifted to a positive definite one. A `Z` further
/// from the PSD cone is refused: it is not a near-optimal multiplier but something else.
pub const SHIFT_TOLERANCE: f64 = 1e-6;

/// A proven bound: for every x satisfying the equalities and `≤` rows with
/// `M_i(x) ⪰ 0` for all i (margin t included in x),
/// `t · trace_lower ≤ constant_upper + ‖x‖_∞ · residual_upper` (the sup over k ≠ t),
/// and, when `constant_upper < 0`, no such x with `‖x‖_∞ < radius` has t ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DualBound {
    /// An upper bound of `D`, the dual value at the admissible multipliers.
    pub constant_upper: f64,
    /// A lower bound of `−ρ_t = Σ tr Z_i` (the margin's coefficient).
    pub trace_lower: f64,
    /// An upper bound of `Σ_{k ≠ t} |ρ_k|`.
    pub residual_upper: f64,
    /// `R = −D/Σ|ρ_k|` rounded down (`+∞` when every ρ_k is 0); 0 when D is not proven negative.
    pub radius: f64,
    /// The largest shift η_i applied to a dual matrix, relative to its largest eigenvalue.
    pub largest_shift: f64,
}

impl DualBound {
    /// True when `D < 0` is proven, so that the box `‖x‖_∞ < radius` holds no point with t ≥ 0.
    pub fn excludes_nonnegative_margin(&self) -> bool {
        self.constant_upper < 0.0 && self.radius > 0.0
    }
}

/// Why no bound was proven.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DualBoundFailure {
    /// The multipliers' counts or sizes do not match the problem (or the margin variable is
    /// not one of its variables).
    #[error("the dual solution does not match the problem's constraints")]
    Shape,
    /// A multiplier is NaN or infinite.
    #[error("a dual multiplier is not finite")]
    NonFinite,
    /// A dual matrix too far from the PSD cone to be shifted ([`SHIFT_TOLERANCE`]).
    #[error("dual matrix {block} is not near positive semidefinite (smallest eigenvalue {relative_eigenvalue:.3e} of its largest)")]
    NotPsd {
        /// The LMI's index.
        block: usize,
        /// Its smallest eigenvalue over its largest absolute one.
        relative_eigenvalue: f64,
    },
    /// The shifted dual matrix was not proven positive definite.
    #[error("dual matrix {block}, shifted, could not be proven positive definite")]
    ShiftNotProven {
        /// The LMI's index.
        block: usize,
    },
    /// `Σ tr Z_i`, the margin's coefficient, not proven ≥ 0.
    #[error("the margin's coefficient Σ tr Z is not proven positive (lower bound {trace_lower:.3e})")]
    NoMarginCoefficient {
        /// Its lower bound.
        trace_lower: f64,
    },
    /// `D < 0` not proven.
    #[error("the dual value D is not proven negative (upper bound {constant_upper:.3e})")]
    ConstantNotNegative {
        /// The upper bound of D.
        constant_upper: f64,
    },
}

/// The largest `x` in a ball, rounded up.
fn sup(b: Ball) -> f64 {
    (b.mid + b.rad).next_up()
}

/// The smallest `x` in a ball, rounded down.
fn inf(b: Ball) -> f64 {
    (b.mid - b.rad).next_down()
}

/// The symmetric part of `z` with the shift that makes it provably positive definite (the
/// returned matrix is the exact multiplier used), and the relative shift; `None`-like errors
/// when `z` is far from the PSD cone or the proof fails.
fn admissible_matrix(block: usize, z: &DMatrix<f64>) -> Result<(DMatrix<f64>, f64), DualBoundFailure> {
    let sym = (z + z.transpose()) * 0.5;
    if sym.iter().all(|&v| v == 0.0) {
        return Ok((sym, 0.0));
    }
    let eig = sym.clone().symmetric_eigenvalues();
    let scale = eig.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let lambda_min = eig.min();
    if !(scale.is_finite() && lambda_min.is_finite()) {
        return Err(DualBoundFailure::NonFinite);
    }
    if lambda_min < -SHIFT_TOLERANCE * scale {
        return Err(DualBoundFailure::NotPsd { block, relative_eigenvalue: lambda_min / scale });
    }
    let n = sym.nrows() as f64;
    // the proof's resolution is about n²u of the scale: start a little above it
    let mut eta = 2.0 * (-lambda_min).max(0.0) + 64.0 * n * n * f64::EPSILON * scale;
    for _ in 0..4 {
        let mut shifted = sym.clone();
        for i in 0..sym.nrows() {
            shifted[(i, i)] += eta;
        }
        if check_negative_definite(&BallMatrix::exact(-&shifted), false).rigorous {
            return Ok((shifted, eta / scale));
        }
        eta *= 64.0;
    }
    Err(DualBoundFailure::ShiftNotProven { block })
}

/// The ball enclosure of `D` and of every `ρ_k` at admissible multipliers.
struct Enclosure {
    constant: Ball,
    residuals: Vec<Ball>,
}

/// `D` and `ρ` in ball arithmetic, from the problem's data (nothing the solver reported but
/// the multipliers themselves).
fn enclose(problem: &SdpProblem, z: &[DMatrix<f64>], lambda: &[f64], y: &[f64]) -> Enclosure {
    let mut constant = Ball::exact(0.0);
    let mut residuals = vec![Ball::exact(0.0); problem.num_vars];
    let pair = |z: &DMatrix<f64>, i: usize, j: usize| {
        if i == j {
            Ball::exact(z[(i, i)])
        } else {
            Ball::exact(z[(i, j)]) + Ball::exact(z[(j, i)])
        }
    };
    for (lmi, z) in problem.lmis.iter().zip(z) {
        for &(i, j, c) in &lmi.constants {
            constant = constant + Ball::exact(c) * pair(z, i as usize, j as usize);
        }
        for &(i, j, v, c) in &lmi.terms {
            residuals[v] = residuals[v] + Ball::exact(c) * pair(z, i as usize, j as usize);
        }
    }
    for (row, &l) in problem.les.iter().zip(lambda) {
        constant = constant + Ball::exact(l) * Ball::exact(row.rhs);
        for &(k, a) in &row.terms {
            residuals[k] = residuals[k] - Ball::exact(l) * Ball::exact(a);
        }
    }
    for (row, &ye) in problem.eqs.iter().zip(y) {
        constant = constant + Ball::exact(ye) * Ball::exact(row.rhs);
        for &(k, a) in &row.terms {
            residuals[k] = residuals[k] - Ball::exact(ye) * Ball::exact(a);
        }
    }
    Enclosure { constant, residuals }
}

/// Proves the bound of [`DualBound`] for `problem` from `duals` (a solver's optimal
/// multipliers, its last iterate, or a Farkas ray), with `margin` the variable t that enters
/// every block as `−tI`. Fails, with the reason, when the multipliers cannot be made
/// admissible or `D < 0` is not proven: then nothing is claimed.
pub fn prove_dual_bound(
    problem: &SdpProblem,
    duals: &DualSolution,
    margin: Var,
) -> Result<DualBound, DualBoundFailure> {
    if duals.lmi.len() != problem.lmis.len()
        || duals.le.len() != problem.les.len()
        || duals.eq.len() != problem.eqs.len()
        || margin.0 >= problem.num_vars
        || problem.lmis.iter().zip(&duals.lmi).any(|(l, z)| z.nrows() != l.dim() || z.ncols() != l.dim())
    {
        return Err(DualBoundFailure::Shape);
    }
    let finite = duals.lmi.iter().flat_map(|z| z.iter()).chain(&duals.le).chain(&duals.eq).all(|v| v.is_finite());
    if !finite {
        return Err(DualBoundFailure::NonFinite);
    }
    let mut z = Vec::with_capacity(duals.lmi.len());
    let mut largest_shift = 0.0f64;
    for (block, zi) in duals.lmi.iter().enumerate() {
        let (m, shift) = admissible_matrix(block, zi)?;
        largest_shift = largest_shift.max(shift);
        z.push(m);
    }
    let lambda: Vec<f64> = duals.le.iter().map(|&l| l.max(0.0)).collect();
    let e = enclose(problem, &z, &lambda, &duals.eq);
    let trace_lower = inf(-e.residuals[margin.0]);
    let constant_upper = sup(e.constant);
    let mut residual_sum = 0.0;
    let mut terms = 0;
    for (k, r) in e.residuals.iter().enumerate() {
        if k != margin.0 {
            residual_sum += r.mid.abs() + r.rad;
            terms += 2;
        }
    }
    let residual_upper = upper_bound(residual_sum, terms);
    if trace_lower.is_nan() || trace_lower < 0.0 {
        return Err(DualBoundFailure::NoMarginCoefficient { trace_lower });
    }
    if constant_upper.is_nan() || constant_upper >= 0.0 {
        return Err(DualBoundFailure::ConstantNotNegative { constant_upper });
    }
    let radius = if residual_upper == 0.0 {
        f64::INFINITY
    } else {
        // −D/Σ|ρ| rounded down: one rounding of a quotient of positive numbers
        (-constant_upper / residual_upper * (1.0 - f64::EPSILON)).next_down().max(0.0)
    };
    Ok(DualBound { constant_upper, trace_lower, residual_upper, radius, largest_shift })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sdp::{Lmi, SdpSettings};

    /// `max t s.t. [[−1 − t, x], [x, −1 − t]] ⪰ 0` … shifted: the block `−(Q + tI)` with
    /// `Q = [[c, x], [x, c]]`, c > 0, is never negative definite at t ≥ 0.
    fn toy(c: f64) -> (SdpProblem, Var) {
        let mut p = SdpProblem::new();
        let x = p.add_var();
        let t = p.add_var();
        let mut m = Lmi::new(2);
        m.constant(0, 0, -c);
        m.constant(1, 1, -c);
        m.term(0, 1, x, -1.0);
        m.term(0, 0, t, -1.0);
        m.term(1, 1, t, -1.0);
        p.add_psd(m);
        p.add_le(&[(x, 1.0)], 10.0);
        p.minimize(&[(t, -1.0)]);
        (p, t)
    }

    #[test]
    fn toy_infeasible_block_is_proven_from_the_solver_duals() {
        let (p, t) = toy(0.5);
        let out = p.solve(&SdpSettings::default());
        let duals = out.duals().expect("solved");
        let b = prove_dual_bound(&p, duals, t).unwrap();
        assert!(b.excludes_nonnegative_margin(), "{b:?}");
        // Z = I/2 at the optimum x = 0, t = −0.5: D = −0.5, ρ_x = 0 up to the solver's tolerance
        assert!((b.constant_upper + 0.5).abs() < 1e-5, "{b:?}");
        assert!(b.radius > 1e3, "{b:?}");
    }

    #[test]
    fn toy_feasible_block_is_not_proven_infeasible() {
        let (p, t) = toy(-0.5);
        let out = p.solve(&SdpSettings::default());
        let err = prove_dual_bound(&p, out.duals().unwrap(), t).unwrap_err();
        assert!(matches!(err, DualBoundFailure::ConstantNotNegative { .. }), "{err}");
    }

    #[test]
    fn a_negative_dual_matrix_is_refused() {
        let (p, t) = toy(0.5);
        let mut duals = p.solve(&SdpSettings::default()).duals().unwrap().clone();
        duals.lmi[0] = -&duals.lmi[0];
        let err = prove_dual_bound(&p, &duals, t).unwrap_err();
        assert!(matches!(err, DualBoundFailure::NotPsd { block: 0, .. }), "{err}");
    }

    use crate::testing::{two_prod, two_sum};

    /// A double-double accumulator (far more precise than the enclosure's radii), with the
    /// sum of the terms' magnitudes.
    #[derive(Clone, Copy, Default)]
    struct Dd(f64, f64, f64);

    impl Dd {
        fn add_product(self, a: f64, (bh, bl): (f64, f64)) -> Dd {
            let (p, e) = two_prod(a, bh);
            let (s, f) = two_sum(self.0, p);
            Dd(s, self.1 + f + e + a * bl, self.2 + p.abs())
        }
    }

    /// `D` and `ρ` recomputed in double-double from the same data.
    fn compensated(p: &SdpProblem, z: &[DMatrix<f64>], lambda: &[f64], y: &[f64]) -> (Dd, Vec<Dd>) {
        let mut constant = Dd::default();
        let mut res = vec![Dd::default(); p.num_vars];
        let pair = |z: &DMatrix<f64>, i: usize, j: usize| {
            if i == j {
                (z[(i, i)], 0.0)
            } else {
                two_sum(z[(i, j)], z[(j, i)])
            }
        };
        for (lmi, z) in p.lmis.iter().zip(z) {
            for &(i, j, c) in &lmi.constants {
                constant = constant.add_product(c, pair(z, i as usize, j as usize));
            }
            for &(i, j, v, c) in &lmi.terms {
                res[v] = res[v].add_product(c, pair(z, i as usize, j as usize));
            }
        }
        for (rows, mult) in [(&p.les, lambda), (&p.eqs, y)] {
            for (row, &l) in rows.iter().zip(mult) {
                constant = constant.add_product(l, (row.rhs, 0.0));
                for &(k, a) in &row.terms {
                    res[k] = res[k].add_product(-l, (a, 0.0));
                }
            }
        }
        (constant, res)
    }

    fn encloses(b: Ball, x: Dd) -> bool {
        ((x.0 - b.mid) + x.1).abs() <= b.rad
    }

    /// A random problem with `blocks` LMIs over `vars` variables, dense random data of mixed
    /// magnitudes, random (not PSD: the enclosure does not care) multipliers.
    fn random_case(seed: u64, blocks: usize, vars: usize) -> (SdpProblem, Vec<DMatrix<f64>>, Vec<f64>, Vec<f64>) {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut value = |rng: &mut rand_chacha::ChaCha8Rng| {
            let m: f64 = rng.gen_range(-1.0..1.0);
            m * 10f64.powi(rng.gen_range(-8..8))
        };
        let mut p = SdpProblem::new();
        let xs: Vec<Var> = (0..vars).map(|_| p.add_var()).collect();
        let mut z = Vec::new();
        for _ in 0..blocks {
            let dim = rng.gen_range(1..6);
            let mut m = Lmi::new(dim);
            for j in 0..dim {
                for i in 0..=j {
                    m.constant(i, j, value(&mut rng));
                    for &x in &xs {
                        if rng.gen_bool(0.5) {
                            m.term(i, j, x, value(&mut rng));
                        }
                    }
                }
            }
            p.add_psd(m);
            z.push(DMatrix::from_fn(dim, dim, |_, _| value(&mut rng)));
        }
        let row = |rng: &mut rand_chacha::ChaCha8Rng, value: &mut dyn FnMut(&mut rand_chacha::ChaCha8Rng) -> f64| {
            xs.iter().map(|&x| (x, value(rng))).collect::<Vec<_>>()
        };
        let (le, eq) = (row(&mut rng, &mut value), row(&mut rng, &mut value));
        p.add_le(&le, value(&mut rng));
        p.add_eq(&eq, value(&mut rng));
        let lambda = vec![value(&mut rng).abs()];
        let y = vec![value(&mut rng)];
        (p, z, lambda, y)
    }

    /// The balls of `D` and every `ρ_k` contain the values recomputed in double-double, on
    /// random small problems with entries spanning 16 orders of magnitude.
    #[test]
    fn enclosure_of_the_dual_residuals_contains_a_compensated_recomputation() {
        for seed in 0..300 {
            let (p, z, lambda, y) = random_case(seed, 1 + (seed as usize % 4), 1 + (seed as usize % 5));
            let e = enclose(&p, &z, &lambda, &y);
            let (d, rho) = compensated(&p, &z, &lambda, &y);
            let sharp = |b: Ball, x: Dd| b.rad <= 1e-13 * x.2 + 1e-300;
            assert!(encloses(e.constant, d) && sharp(e.constant, d), "seed {seed}: D {:?} vs {}", e.constant, d.0);
            for (k, (b, x)) in e.residuals.iter().zip(&rho).enumerate() {
                assert!(encloses(*b, *x), "seed {seed}: ρ_{k} {b:?} vs {}", x.0);
                assert!(sharp(*b, *x), "seed {seed}: ρ_{k} radius {} for magnitudes {}", b.rad, x.2);
            }
        }
    }

    #[test]
    fn mismatched_duals_are_a_shape_error() {
        let (p, t) = toy(0.5);
        let duals = DualSolution { lmi: vec![], le: vec![], eq: vec![] };
        assert_eq!(prove_dual_bound(&p, &duals, t), Err(DualBoundFailure::Shape));
    }
}
