//! Proven characteristic roots of the linearised loop with a per-pair delay pattern, and the
//! two facts that make such a root break β-decay of J from a start at rest
//! (docs/limits.md §3, Proposition L). Everything is done on the relative matrix Δ̂ of (L7):
//! translations never couple (their roots, those of g, are double in det Δ for every pattern
//! and invisible to J), so they are removed first.
//!
//! 1. **A simple root, enclosed** (Krawczyk's test, Banach form). The unknowns are the
//!    eigenvector v, normalised by `v_k = 1`, and s; `F(v, s) = Δ̂(s)v`, whose Jacobian is Δ̂(s)
//!    with column k replaced by `Δ̂′(s)v`. With `Y ≈ J(z̃)⁻¹` and the polydisc Z of radius r
//!    about z̃, if `‖Y F(z̃)‖_∞ + ‖I − Y J(Z)‖_∞ r < r` (J(Z) enclosing J on Z in ball
//!    arithmetic), then `z ↦ z − Y F(z)` maps Z into itself and contracts, so Z holds exactly
//!    one eigenpair, and the Jacobian is nonsingular there: the root is algebraically simple.
//! 2. **Visible and excited.** v is not the relative rigid rotation Π r (a 2 × 2 minor of
//!    `[Π r, v]` excludes 0), and the left null vector w (`wᵀΔ̂(s*) = 0`, enclosed by a
//!    bordered linear system over the root's disc) has `wᵀΔ̂(0) ≠ 0`: then some start at rest
//!    near the formation puts a non-zero multiple of `e^{s* t}` into the shape error.

use super::model::LinearisedLoop;
use crate::rigorous::cball::{CBall, CBallMatrix};
use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

/// A disc of the complex plane proven to hold a root (1/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RootDisc {
    /// The real part of the centre.
    pub re: f64,
    /// The imaginary part of the centre.
    pub im: f64,
    /// The radius.
    pub radius: f64,
}

impl RootDisc {
    /// The disc as a ball.
    pub fn ball(&self) -> CBall {
        CBall::disc(Complex::new(self.re, self.im), self.radius)
    }

    /// The smallest real part of a point of the disc, rounded down.
    pub fn re_lower(&self) -> f64 {
        self.ball().re_lower()
    }

    /// The largest real part of a point of the disc, rounded up.
    pub fn re_upper(&self) -> f64 {
        self.ball().re_upper()
    }

    /// Whether every point of the disc lies right of −β (`Re s > −β`).
    pub fn right_of(&self, minus_beta: f64) -> bool {
        self.re_lower() > minus_beta
    }

    /// Whether 0 lies outside the disc: the root is not one of the rigid roots at 0.
    pub fn excludes_zero(&self) -> bool {
        self.ball().excludes_zero()
    }
}

/// A simple eigenpair of Δ enclosed by Krawczyk's test.
#[derive(Debug, Clone, PartialEq)]
pub struct EigenEnclosure {
    /// The root's disc.
    pub root: RootDisc,
    /// The eigenvector's enclosure in relative positions (L7), normalised by `v_k = 1` (entry k
    /// exact).
    pub vector: Vec<CBall>,
    /// The normalised entry k.
    pub normalised: usize,
    /// `‖I − Y J(Z)‖_∞` (< 1), the contraction constant of the proof.
    pub contraction: f64,
}

/// The evidence that a root of the linearised loop breaks β-decay of J (Proposition L).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeakEvidence {
    /// The root, proven simple.
    pub root: RootDisc,
    /// The contraction constant of Krawczyk's test (< 1).
    pub contraction: f64,
    /// The lower bound of |det| of a 2 × 2 minor of `[Π r, v]` (> 0: v has a shape component).
    pub shape_minor: f64,
    /// The lower bound of the largest `|(wᵀΔ(0))_j|` (> 0: a start at rest excites the root).
    pub excitation: f64,
    /// `‖Px‖/‖x‖` in floating point for the mode x in positions (centred), P the orthogonal
    /// projection onto the shape subspace: how much of the mode J sees (an estimate, not part
    /// of the proof).
    pub shape_fraction: f64,
}

/// Newton's method on the bordered system from a guess of the root; the refined `(s, v)` with
/// `v_k = 1` at its largest entry, or `None` if it does not settle.
pub fn refine(loop_: &LinearisedLoop, guess: Complex<f64>) -> Option<(Complex<f64>, DVector<Complex<f64>>, usize)> {
    let mut s = guess;
    let mut v = null_vector(&loop_.relative(s))?;
    let mut k = v.icamax();
    v /= v[k];
    for _ in 0..60 {
        let d = loop_.relative(s);
        let dd = loop_.relative_derivative(s);
        let f = &d * &v;
        let mut jac = d;
        jac.set_column(k, &(&dd * &v));
        let step = jac.lu().solve(&(-f))?;
        let ds = step[k];
        for (j, x) in step.iter().enumerate() {
            if j != k {
                v[j] += *x;
            }
        }
        s += ds;
        if !(s.re.is_finite() && s.im.is_finite()) {
            return None;
        }
        let small = ds.norm() <= 1e-15 * s.norm().max(1e-6) && step.norm() <= 1e-13 * v.norm();
        let k_new = v.icamax();
        if v[k_new].norm() > 2.0 {
            k = k_new;
            let pivot = v[k];
            v /= pivot;
        }
        if small {
            return Some((s, v, k));
        }
    }
    let d = loop_.relative(s);
    ((&d * &v).norm() <= 1e-10 * d.norm() * v.norm()).then_some((s, v, k))
}

/// The right singular vector of the smallest singular value.
pub(crate) fn null_vector(d: &DMatrix<Complex<f64>>) -> Option<DVector<Complex<f64>>> {
    let svd = d.clone().svd(false, true);
    let v_t = svd.v_t?;
    let (idx, _) = svd.singular_values.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1))?;
    Some(v_t.row(idx).adjoint().into_owned())
}

/// Krawczyk's test about a refined eigenpair, at radii from 1e-13 to 1e-5 relative to |s|:
/// the first radius that passes [`check_enclosure`].
pub fn enclose(loop_: &LinearisedLoop, s: Complex<f64>, v: &DVector<Complex<f64>>, k: usize) -> Option<EigenEnclosure> {
    let offset = newton_offset(loop_, s, v, k)?;
    let scale = s.norm().max(1e-12);
    [-13, -12, -11, -10, -9, -8, -7, -6, -5]
        .into_iter()
        .map(|e| (scale * 10f64.powi(e)).max(4.0 * offset))
        .find_map(|r| check_enclosure(loop_, s, v, k, r))
}

/// Krawczyk's test (module doc, step 1) on the polydisc of radius `r` about `(s, v)`, `v_k = 1`:
/// the enclosure if `‖Y F(z̃)‖_∞ + ‖I − Y J(Z)‖_∞ r < r` holds in ball arithmetic.
pub fn check_enclosure(
    loop_: &LinearisedLoop,
    s: Complex<f64>,
    v: &DVector<Complex<f64>>,
    k: usize,
    r: f64,
) -> Option<EigenEnclosure> {
    let n = v.len();
    let y = CBallMatrix::exact(&jacobian(loop_, CBall::exact(s), &exact_vector(v), k).mid().try_inverse()?);
    let offset = newton_offset(loop_, s, v, k)?;
    let s_ball = CBall::disc(s, r);
    let v_ball: Vec<CBall> =
        v.iter().enumerate().map(|(j, x)| if j == k { CBall::exact(*x) } else { CBall::disc(*x, r) }).collect();
    let identity = CBallMatrix::exact(&DMatrix::identity(n, n));
    let contraction = identity.sub(&y.mul(&jacobian(loop_, s_ball, &v_ball, k))).inf_norm_upper();
    (contraction < 1.0 && crate::rigorous::ball::upper_bound(offset + contraction * r, 4) < r).then_some(
        EigenEnclosure { root: RootDisc { re: s.re, im: s.im, radius: r }, vector: v_ball, normalised: k, contraction },
    )
}

/// Re-checks a claimed root disc independently of how it was found: the eigenvector is
/// recomputed at the disc's centre (s held fixed) and Krawczyk's test run at the claimed radius.
pub fn verify_root_disc(loop_: &LinearisedLoop, claimed: RootDisc) -> Option<EigenEnclosure> {
    let s = Complex::new(claimed.re, claimed.im);
    let mut v = null_vector(&loop_.relative(s))?;
    let k = v.icamax();
    v /= v[k];
    check_enclosure(loop_, s, &v, k, claimed.radius)
}

fn exact_vector(v: &DVector<Complex<f64>>) -> Vec<CBall> {
    v.iter().map(|x| CBall::exact(*x)).collect()
}

/// J(Z): Δ(S) with column k replaced by Δ′(S)V.
fn jacobian(loop_: &LinearisedLoop, s: CBall, v: &[CBall], k: usize) -> CBallMatrix {
    let mut j = loop_.relative_ball(s);
    let column = loop_.relative_derivative_ball(s).mul(&CBallMatrix::column(v.to_vec()));
    for i in 0..v.len() {
        j.set(i, k, column.get(i, 0));
    }
    j
}

/// `‖Y F(z̃)‖_∞` in ball arithmetic (rounded up).
fn newton_offset(loop_: &LinearisedLoop, s: Complex<f64>, v: &DVector<Complex<f64>>, k: usize) -> Option<f64> {
    let v_exact = exact_vector(v);
    let y = CBallMatrix::exact(&jacobian(loop_, CBall::exact(s), &v_exact, k).mid().try_inverse()?);
    let residual = loop_.relative_ball(CBall::exact(s)).mul(&CBallMatrix::column(v_exact));
    Some(y.mul(&residual).entries().iter().map(|b| b.abs_upper()).fold(0.0, f64::max))
}

/// The left null vector w of Δ(s*), `wᵀΔ(s*) = 0`, enclosed for every s in the root's disc by
/// the bordered system `[Δ(s)ᵀ e_k; e_lᵀ 0] [w; μ] = [0; 1]` (a Krawczyk test for linear
/// systems). At the root μ = 0 because `v*ᵀ e_k = v*_k = 1`, so the enclosure of w holds the
/// left null vector.
pub fn left_null_vector(loop_: &LinearisedLoop, pair: &EigenEnclosure) -> Option<Vec<CBall>> {
    let n = pair.vector.len();
    let k = pair.normalised;
    let centre = Complex::new(pair.root.re, pair.root.im);
    let bordered = |d_t: CBallMatrix, l: usize| -> CBallMatrix {
        let mut b = CBallMatrix::zeros(n + 1, n + 1);
        for i in 0..n {
            for j in 0..n {
                b.set(i, j, d_t.get(i, j));
            }
        }
        b.set(k, n, CBall::real(1.0));
        b.set(n, l, CBall::real(1.0));
        b
    };
    let w_guess = null_vector(&loop_.relative(centre).transpose())?;
    let l = w_guess.icamax();
    let b_mid = bordered(loop_.relative_ball(CBall::exact(centre)).transpose(), l).mid();
    let mut rhs = DVector::zeros(n + 1);
    rhs[n] = Complex::new(1.0, 0.0);
    let x = b_mid.clone().lu().solve(&rhs)?;
    let y = CBallMatrix::exact(&b_mid.try_inverse()?);
    let b_disc = bordered(loop_.relative_ball(pair.root.ball()).transpose(), l);
    let x_ball = CBallMatrix::column(x.iter().map(|z| CBall::exact(*z)).collect());
    let rhs_ball = CBallMatrix::column(rhs.iter().map(|z| CBall::exact(*z)).collect());
    let defect = y.mul(&rhs_ball.sub(&b_disc.mul(&x_ball)));
    let contraction = CBallMatrix::exact(&DMatrix::identity(n + 1, n + 1)).sub(&y.mul(&b_disc)).inf_norm_upper();
    let offset = defect.entries().iter().map(|b| b.abs_upper()).fold(0.0, f64::max);
    if contraction >= 1.0 {
        return None;
    }
    let rho = crate::rigorous::ball::upper_bound(offset / (1.0 - contraction), 6) * 2.0 + f64::MIN_POSITIVE;
    Some(x.iter().take(n).map(|z| CBall::disc(*z, rho)).collect())
}

/// The lower bound of `max_j |(wᵀΔ(0))_j|`: positive when a start at rest excites the root.
pub fn excitation(loop_: &LinearisedLoop, w: &[CBall]) -> f64 {
    let d0_t = loop_.relative_ball(CBall::ZERO).transpose();
    let y = d0_t.mul(&CBallMatrix::column(w.to_vec()));
    y.entries().iter().map(|b| b.abs_lower()).fold(0.0, f64::max)
}

/// The lower bound of the largest |2 × 2 minor| of `[Π r, ŷ]`: positive when the relative
/// eigenvector ŷ is not a rigid rotation, i.e. when the mode has a shape component.
pub fn shape_minor(loop_: &LinearisedLoop, y: &[CBall]) -> f64 {
    let rot = loop_.relative_rotation_ball();
    let (p, q) = pivot_pair(&rot, y);
    determinant(&[vec![rot[p], y[p]], vec![rot[q], y[q]]]).abs_lower()
}

/// Two rows of `[Π r, ŷ]` with a large minor: the largest entry of Π r, then the row where ŷ
/// differs most from its multiple of Π r (floating point; the minor itself is in balls).
fn pivot_pair(rot: &[CBall], y: &[CBall]) -> (usize, usize) {
    let p = (0..rot.len()).max_by(|&a, &b| rot[a].mid.norm().total_cmp(&rot[b].mid.norm())).unwrap_or(0);
    let factor = y[p].mid / rot[p].mid;
    let q = (0..rot.len())
        .filter(|&i| i != p)
        .max_by(|&a, &b| (y[a].mid - factor * rot[a].mid).norm().total_cmp(&(y[b].mid - factor * rot[b].mid).norm()))
        .unwrap_or(p);
    (p, q)
}

/// The determinant of a small square ball matrix by Laplace expansion along the first row.
fn determinant(m: &[Vec<CBall>]) -> CBall {
    let size = m.len();
    if size == 1 {
        return m[0][0];
    }
    (0..size)
        .map(|j| {
            let minor: Vec<Vec<CBall>> = m[1..]
                .iter()
                .map(|row| row.iter().enumerate().filter(|(c, _)| *c != j).map(|(_, x)| *x).collect())
                .collect();
            let term = m[0][j] * determinant(&minor);
            if j % 2 == 0 {
                term
            } else {
                -term
            }
        })
        .sum()
}

/// `‖Px‖/‖x‖` for the mode x in centred positions rebuilt from the relative eigenvector
/// (x_1 = 0, x_i = y_i, then centred), P the orthogonal projection onto the shape subspace.
pub fn shape_fraction(loop_: &LinearisedLoop, y: &DVector<Complex<f64>>) -> f64 {
    let n = loop_.n();
    let mut x = DVector::zeros(2 * n);
    x.rows_mut(2, 2 * n - 2).copy_from(y);
    for d in 0..2 {
        let mean = (0..n).map(|i| x[2 * i + d]).sum::<Complex<f64>>() / Complex::new(n as f64, 0.0);
        for i in 0..n {
            x[2 * i + d] -= mean;
        }
    }
    let [_, _, rot] = loop_.rigid_basis();
    let rot = DVector::from_iterator(2 * n, rot.iter().map(|&t| Complex::new(t, 0.0)));
    let along = rot.dotc(&x) / rot.dotc(&rot);
    (&x - rot * along).norm() / x.norm()
}

/// Everything of Proposition L for the root near `guess`: refined, enclosed, visible and
/// excited; `None` when any step fails (the root is then not used).
pub fn prove_leak(loop_: &LinearisedLoop, guess: Complex<f64>) -> Option<LeakEvidence> {
    let (s, v, k) = refine(loop_, guess)?;
    let pair = enclose(loop_, s, &v, k)?;
    if !pair.root.excludes_zero() {
        return None;
    }
    let shape_minor = shape_minor(loop_, &pair.vector);
    let w = left_null_vector(loop_, &pair)?;
    let excitation = excitation(loop_, &w);
    (shape_minor > 0.0 && excitation > 0.0).then(|| LeakEvidence {
        root: pair.root,
        contraction: pair.contraction,
        shape_minor,
        excitation,
        shape_fraction: shape_fraction(loop_, &v),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::model::PairDelays;
    use pfc_models::{DelayBounds, Formation};

    fn spread_pattern(n: usize, mean: f64, spread: f64) -> PairDelays {
        let taus = (0..n * (n - 1)).map(|a| mean + spread * (((a * 7) % 11) as f64 / 10.0 - 0.5)).collect();
        PairDelays::new(n, taus).unwrap()
    }

    /// τ̄ = 150 s, K = 5e-3, N = 4: the rigid mode −0.00457 ± 0.0341i (slower than β = 0.01)
    /// leaks into J when the per-pair delays differ, and the proof says so.
    #[test]
    fn the_slow_rigid_root_leaks_into_the_shape_when_the_pair_delays_differ() {
        let b = DelayBounds::new(140.0, 160.0).unwrap();
        let l =
            LinearisedLoop::new(&Formation::circle(4, 6.0).unwrap(), 5e-3, b, spread_pattern(4, 150.0, 5.0)).unwrap();
        let leak = prove_leak(&l, Complex::new(-0.00457, 0.0341)).expect("a proven, visible, excited root");
        assert!(leak.root.right_of(-0.01), "{leak:?}");
        assert!(leak.root.radius < 1e-8 && leak.contraction < 1.0, "{leak:?}");
        assert!(leak.shape_fraction > 1e-3 && leak.shape_fraction < 0.1, "{leak:?}");
    }

    /// With every delay equal the rigid rotation root is a pure rotation, invisible to J: no
    /// proof is claimed.
    #[test]
    fn an_equal_delay_rigid_root_is_not_claimed_as_a_leak() {
        let b = DelayBounds::new(140.0, 160.0).unwrap();
        let l = LinearisedLoop::new(&Formation::circle(4, 6.0).unwrap(), 5e-3, b, PairDelays::equal(4, 150.0).unwrap())
            .unwrap();
        assert!(prove_leak(&l, Complex::new(-0.00457, 0.0341)).is_none());
    }

    /// A planted error is caught: the claimed disc re-checks at its radius, and the same disc
    /// with its radius shrunk a thousandfold, or its centre moved, fails the check.
    #[test]
    fn a_shrunk_or_moved_root_disc_fails_the_independent_check() {
        let b = DelayBounds::new(140.0, 160.0).unwrap();
        let l =
            LinearisedLoop::new(&Formation::circle(4, 6.0).unwrap(), 5e-3, b, spread_pattern(4, 150.0, 5.0)).unwrap();
        let leak = prove_leak(&l, Complex::new(-0.00457, 0.0341)).unwrap();
        assert!(verify_root_disc(&l, leak.root).is_some());
        let shrunk = RootDisc { radius: leak.root.radius * 1e-3, ..leak.root };
        assert!(verify_root_disc(&l, shrunk).is_none(), "{shrunk:?}");
        let moved = RootDisc { re: leak.root.re + 50.0 * leak.root.radius, ..leak.root };
        assert!(verify_root_disc(&l, moved).is_none(), "{moved:?}");
    }
}
