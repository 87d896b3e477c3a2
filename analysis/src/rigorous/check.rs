//! The rigorous check: Ω of (27), assembled in ball arithmetic, is proven negative definite
//! with every rounding error accounted for, or the check says no.
//!
//! 1. Balance: `Ω_s = DΩD`, `D` diagonal with powers of two (exact in floating point), chosen
//!    so that the diagonal of Ω_s lies in `[−2, −½)`.
//! 2. `‖Ω_s − Ω_s,computed‖₂ ≤ E`, `E` the largest row or column sum of the radii.
//! 3. Floating-point Cholesky of `A = −Ω_s,computed − cI`. By Higham, *Accuracy and Stability
//!    of Numerical Algorithms* (2nd ed.), Thm 10.3 — whose proof needs only that the algorithm
//!    runs to completion, not that A is definite (Rump, BIT 46 (2006), "Verification of positive
//!    definiteness") — the computed factor satisfies `RᵀR = A + ΔA`, `|ΔA| ≤ γ_{n+1}|Rᵀ||R|`,
//!    hence `‖ΔA‖₂ ≤ γ_{n+1} ‖R‖²_F ≤ γ_{n+1}/(1 − γ_{n+1}) tr(A)`. Then
//!    `−Ω_s ⪰ (c − ‖ΔA‖₂ − ‖Δdiag‖₂ − E) I`, where Δdiag is the rounding of forming A's
//!    diagonal, `|Δdiag_ii| ≤ u (|Ω_s,ii| + c)`; c is chosen to exceed the three bounds.

use crate::rigorous::ball::{gamma, upper_bound, BallMatrix, UNIT_ROUNDOFF};
use faer::Side;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// The outcome of the rigorous check, with the margin of the balanced matrix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// `−λ_max(Ω_s) / ‖Ω_s‖₂` of the balanced Ω (floating-point eigenvalues, not rigorous):
    /// positive when Ω appears negative definite. `None` in JSON when not computed.
    pub margin: Option<f64>,
    /// The relative margin the proof needs: `c / ‖Ω_s‖₂` (with ‖Ω_s‖₂ estimated as for margin).
    pub needed: Option<f64>,
    /// True when Ω ≺ 0 is proven for the exact data and multipliers of the certificate.
    pub rigorous: bool,
}

/// Proves `Ω ≺ 0` or fails; `with_margin` adds the (O(n³), eigenvalue-based) margin report.
pub fn check_negative_definite(omega: &BallMatrix, with_margin: bool) -> Check {
    let Some(balanced) = balance(omega) else {
        return Check { margin: None, needed: None, rigorous: false };
    };
    let shift = proof_shift(&balanced);
    let rigorous = shift.is_finite() && cholesky_completes(&balanced.mid, shift);
    let (margin, needed) = if with_margin {
        let (lambda_max, norm) = extreme_eigenvalues(&balanced.mid);
        (Some(-lambda_max / norm), Some(shift / norm))
    } else {
        (None, None)
    };
    Check { margin, needed, rigorous }
}

/// `DΩD` with `D_ii = 2^{−round(log₂(−Ω_ii)/2)}`; `None` if a diagonal entry is not negative
/// (then Ω is not negative definite) or an entry is not finite.
fn balance(omega: &BallMatrix) -> Option<BallMatrix> {
    let n = omega.nrows();
    if omega.mid.iter().chain(omega.rad.iter()).any(|x| !x.is_finite()) {
        return None;
    }
    let mut scale = Vec::with_capacity(n);
    for i in 0..n {
        let d = omega.mid[(i, i)];
        if d >= 0.0 {
            return None;
        }
        let exponent = -((-d).log2() / 2.0).round() as i32;
        scale.push(2f64.powi(exponent));
    }
    let mid = omega.mid.map_with_location(|i, j, x| x * scale[i] * scale[j]);
    // powers of two scale exactly unless the result underflows: cover that by 2⁻¹⁰²² per entry
    let rad = omega.rad.map_with_location(|i, j, r| r * scale[i] * scale[j] + f64::MIN_POSITIVE);
    (mid.iter().all(|x| x.is_finite())).then_some(BallMatrix { mid, rad })
}

/// The shift c: twice the sum of the Cholesky backward-error bound, the diagonal rounding and
/// the assembly error E, so that `c > γ'tr(A)(1 + u) + u(max|Ω_s,ii| + c) + E + (underflow)`
/// holds with room to spare (γ' = γ_{n+1}/(1 − γ_{n+1}); the factor 2 dominates the O(u)
/// relative errors of evaluating this very bound).
fn proof_shift(balanced: &BallMatrix) -> f64 {
    let n = balanced.nrows();
    let rad = &balanced.rad;
    let row_sums = (0..n).map(|i| rad.row(i).sum());
    let col_sums = (0..n).map(|j| rad.column(j).sum());
    let assembly = upper_bound(row_sums.chain(col_sums).fold(0.0, f64::max), n);
    let diagonal: Vec<f64> = (0..n).map(|i| -balanced.mid[(i, i)]).collect();
    let trace = upper_bound(diagonal.iter().sum(), n);
    let max_diagonal = diagonal.iter().copied().fold(0.0, f64::max);
    let g = gamma(n + 1);
    let cholesky = g / (1.0 - g) * trace * (1.0 + UNIT_ROUNDOFF);
    let underflow = 4.0 * n as f64 * (2.0 * (n as f64 + 1.0) + max_diagonal) * f64::MIN_POSITIVE;
    2.0 * (cholesky + UNIT_ROUNDOFF * max_diagonal + assembly + underflow)
}

/// The block size of the Cholesky factorisation.
const BLOCK: usize = 64;

/// Whether the floating-point Cholesky factorisation of `A = −Ω_s − cI` runs to completion
/// (every pivot positive and finite). Blocked, right-looking: each diagonal block and its
/// panel by scalar loops, the trailing matrix by matrix products (matrixmultiply's GEMM, which
/// evaluates inner products in some order, with or without fused multiply–adds). Every entry
/// is still `l_ij = (a_ij − Σ_k l_ik l_jk)/l_jj` (or its square root on the diagonal), the sum
/// evaluated in some order — all that Thm 10.3 (through Higham's Lemma 8.4) assumes.
fn cholesky_completes(omega_s: &DMatrix<f64>, shift: f64) -> bool {
    let n = omega_s.nrows();
    let mut a = -omega_s;
    for i in 0..n {
        a[(i, i)] -= shift;
    }
    for k0 in (0..n).step_by(BLOCK) {
        let kb = BLOCK.min(n - k0);
        if !factor_diagonal_block(&mut a, k0, kb) {
            return false;
        }
        solve_panel(&mut a, k0, kb);
        update_trailing(&mut a, k0, kb);
    }
    true
}

/// Unblocked Cholesky of the diagonal block at (k0, k0) of size kb, in place (lower).
fn factor_diagonal_block(a: &mut DMatrix<f64>, k0: usize, kb: usize) -> bool {
    for j in k0..k0 + kb {
        let mut d = a[(j, j)];
        for t in k0..j {
            d -= a[(j, t)] * a[(j, t)];
        }
        if d.is_nan() || d <= 0.0 || d.is_infinite() {
            return false;
        }
        let pivot = d.sqrt();
        a[(j, j)] = pivot;
        for i in j + 1..k0 + kb {
            let mut s = a[(i, j)];
            for t in k0..j {
                s -= a[(i, t)] * a[(j, t)];
            }
            a[(i, j)] = s / pivot;
        }
    }
    true
}

/// The panel below the diagonal block: `l_ij = (a_ij − Σ_{k0 ≤ t < j} l_it l_jt)/l_jj`.
fn solve_panel(a: &mut DMatrix<f64>, k0: usize, kb: usize) {
    let n = a.nrows();
    for j in k0..k0 + kb {
        let pivot = a[(j, j)];
        for i in k0 + kb..n {
            let mut s = a[(i, j)];
            for t in k0..j {
                s -= a[(i, t)] * a[(j, t)];
            }
            a[(i, j)] = s / pivot;
        }
    }
}

/// `A22 ← A22 − L21 L21'` on the lower triangle, block column by block column.
fn update_trailing(a: &mut DMatrix<f64>, k0: usize, kb: usize) {
    let n = a.nrows();
    let start = k0 + kb;
    if start >= n {
        return;
    }
    let panel = a.view((start, k0), (n - start, kb)).clone_owned();
    let panel_t = panel.transpose();
    for j0 in (start..n).step_by(BLOCK) {
        let jb = BLOCK.min(n - j0);
        let rows = n - j0;
        let left = panel.view((j0 - start, 0), (rows, kb));
        let right = panel_t.view((0, j0 - start), (kb, jb));
        a.view_mut((j0, j0), (rows, jb)).gemm(-1.0, &left, &right, 1.0);
    }
}

/// `(λ_max, max |λ|)` of a symmetric matrix (faer's self-adjoint eigensolver).
fn extreme_eigenvalues(a: &DMatrix<f64>) -> (f64, f64) {
    let m = faer::Mat::<f64>::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)]);
    match m.self_adjoint_eigenvalues(Side::Lower) {
        Ok(ev) => {
            let max = ev.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let norm = ev.iter().fold(0.0f64, |acc, x| acc.max(x.abs()));
            (max, norm)
        }
        Err(_) => (f64::NAN, f64::NAN),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn exact(m: DMatrix<f64>) -> BallMatrix {
        BallMatrix::exact(m)
    }

    /// `−I + ε J` (J all ones off the diagonal, n × n) has λ_max = −1 + ε(n − 1).
    fn near_singular(n: usize, eps: f64) -> DMatrix<f64> {
        DMatrix::from_fn(n, n, |i, j| if i == j { -1.0 } else { eps })
    }

    #[test]
    fn clearly_definite_and_indefinite_matrices() {
        let yes = check_negative_definite(&exact(near_singular(50, 0.01)), true);
        assert!(yes.rigorous);
        // eigenvalues −1 + 49ε = −0.51 (all-ones vector) and −1 − ε = −1.01
        assert!((yes.margin.unwrap() - 0.51 / 1.01).abs() < 1e-10);
        let no = check_negative_definite(&exact(near_singular(50, 1.0 / 48.0)), false);
        assert!(!no.rigorous, "λ_max = +1/48 > 0 must not be proven");
    }

    /// The proof's resolution: margins far above n²u are proven, a zero eigenvalue never is.
    #[test]
    fn margin_at_the_edge_of_resolution() {
        let n = 256;
        // λ_max = −1 + (n−1)ε = −1e-9, far above the resolution ~2n²u ≈ 1.5e-11
        let eps = (1.0 - 1e-9) / (n as f64 - 1.0);
        assert!(check_negative_definite(&exact(near_singular(n, eps)), false).rigorous);
        // −I + J/n with dyadic entries: exactly singular (the all-ones vector)
        let singular = DMatrix::from_fn(n, n, |i, j| if i == j { -1.0 + 1.0 / n as f64 } else { 1.0 / n as f64 });
        assert!(!check_negative_definite(&exact(singular), false).rigorous);
    }

    #[test]
    fn assembly_radii_are_charged() {
        let m = near_singular(20, 0.01);
        let margin = 1.0 - 0.19;
        // a radius of margin/20 per entry makes ‖ΔΩ‖ up to `margin`: no longer provable
        let fuzzy = BallMatrix { mid: m.clone(), rad: DMatrix::from_element(20, 20, margin / 20.0) };
        assert!(!check_negative_definite(&fuzzy, false).rigorous);
        let sharp = BallMatrix { mid: m, rad: DMatrix::from_element(20, 20, margin / 80.0) };
        assert!(check_negative_definite(&sharp, false).rigorous);
    }

    #[test]
    fn badly_scaled_definite_matrix_is_proven_after_balancing() {
        // diag(−1e-12, −1e12) with a coupling that a unit shift would swamp
        let d = DMatrix::from_row_slice(2, 2, &[-1e-12, 0.9, 0.9, -1e12]);
        let c = check_negative_definite(&exact(d), true);
        assert!(c.rigorous);
        assert!(c.margin.unwrap() > 0.03);
    }

    #[test]
    fn non_negative_diagonal_or_nan_fails() {
        let d = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, 0.0]);
        assert!(!check_negative_definite(&exact(d), true).rigorous);
        let d = DMatrix::from_row_slice(2, 2, &[-1.0, f64::NAN, f64::NAN, -1.0]);
        assert!(!check_negative_definite(&exact(d), false).rigorous);
    }
}
