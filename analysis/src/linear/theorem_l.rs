//! Theorem L (docs/theorem-l.md): a certificate of β-decay of the **linearised** loop for
//! every delay pattern in [τ_lo, τ_hi], with the known dynamics (the delay-free shape loop and
//! the rigid-mode loop) in the nominal map M of (TL4) and only the Lemma-1 mismatch uncertain.
//!
//! The certificate holds (K, β, τ_lo, τ_hi, the formation), a level θ < 1, the scalings D
//! (one 2 × 2 block per pair) and the frequency intervals on which the condition was proven.
//! [`check`] proves, independently of how the certificate was made:
//!
//! 1. `a = NK > β`;
//! 2. no zero of `g(s)/s` with `Re s ≥ −β` (argument principle on a rectangle that holds every
//!    such zero, in ball arithmetic): the rigid modes decay faster than β;
//! 3. every block of D positive definite;
//! 4. `θ² D − g_ω(β)² M(s)* D M(s) ≻ 0` for every s on `Re s = −β` — on each interval of the
//!    certificate through a disc covering it, and beyond the last frequency Ω through discs
//!    that hold every value of σ₁, σ₂ there (`|σ₁ − 1| ≤ a/Ω`,
//!    `|σ₂| ≤ a m_β/(C(Ω − a(1 + m_β)))`, `m_β = ½(e^{βτ_lo} + e^{βτ_hi})`);
//!
//! and computes the constant c of `‖Px(t)‖ ≤ c e^{−βt} ‖Px(0)‖` (TL9).

use super::nominal::{reciprocal, NominalLoop};
use super::scaling::{blocks, optimise, pair_frames, scaled_gain};
use crate::gains::{omega_gain, omega_gain_ball};
use crate::rigorous::ball::{gamma, upper_bound, Ball, BallMatrix, UNIT_ROUNDOFF};
use crate::rigorous::cball::{modulus_lower, modulus_upper, CBall};
use crate::rigorous::check::check_negative_definite;
use nalgebra::{Complex, DMatrix};
use pfc_models::{DelayBounds, Formation, Vec2};
use serde::{Deserialize, Serialize};

/// A certificate of Theorem L.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearisedCertificate {
    /// N.
    #[serde(rename = "N")]
    pub n: usize,
    /// K (1/s).
    #[serde(rename = "K")]
    pub gain: f64,
    /// β (1/s), > 0.
    pub beta: f64,
    /// τ_lo (s), as the predictor uses it.
    pub tau_lo: f64,
    /// τ_hi (s), as the predictor uses it.
    pub tau_hi: f64,
    /// The formation's target points.
    pub points: Vec<[f64; 2]>,
    /// The level θ < 1 of the scaled loop gain.
    pub theta: f64,
    /// The blocks `[s11, s12, s22]` of D, one per ordered pair in the order of (9).
    pub scalings: Vec<[f64; 3]>,
    /// The frequencies `0 = ω_0 < ω_1 < … < ω_m = Ω` (1/s) bounding the proven intervals.
    pub frequencies: Vec<f64>,
}

/// What [`check`] proved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearisedCheck {
    /// Every step proven.
    pub rigorous: bool,
    /// The first step that failed, in words.
    pub failure: Option<String>,
    /// The constant c, when proven: the smaller of (TL9) and (TL9′) (docs/theorem-local.md §3).
    pub constant: Option<f64>,
    /// The number of frequency intervals checked (the tail included).
    pub intervals: usize,
}

impl LinearisedCheck {
    /// The constant of (TL8) for J: `J(t) ≤ c² e^{−2βt} J(0)` to first order (c bounds `‖Px‖`),
    /// rounded up.
    pub fn j_constant(&self) -> Option<f64> {
        self.constant.map(|c| upper_bound(c * c, 1))
    }

    fn fail(why: impl Into<String>, intervals: usize) -> Self {
        Self { rigorous: false, failure: Some(why.into()), constant: None, intervals }
    }
}

/// Checks a certificate (module doc, steps 1–4) and computes c.
pub fn check(cert: &LinearisedCertificate) -> LinearisedCheck {
    let fail = |why: String, intervals: usize| LinearisedCheck::fail(why, intervals);
    let points: Vec<Vec2> = cert.points.iter().map(|p| Vec2::new(p[0], p[1])).collect();
    let Ok(formation) = Formation::from_points(points) else { return fail("the points are not a formation".into(), 0) };
    let n = formation.n();
    let finite = [cert.gain, cert.beta, cert.tau_lo, cert.tau_hi, cert.theta].iter().all(|v| v.is_finite());
    if !finite || n != cert.n || cert.gain <= 0.0 || cert.beta <= 0.0 || !(cert.theta > 0.0 && cert.theta < 1.0) {
        return fail("K, β, θ or N out of range (K > 0, β > 0, 0 < θ < 1, N = number of points)".into(), 0);
    }
    let Ok(bounds) = DelayBounds::new(cert.tau_lo, cert.tau_hi) else { return fail("bad delay bounds".into(), 0) };
    if bounds.delta() <= 0.0 {
        return fail("τ_hi must exceed τ_lo".into(), 0);
    }
    if cert.scalings.len() != n * (n - 1) {
        return fail("one scaling block per ordered pair is needed".into(), 0);
    }
    let nominal = NominalLoop::new(&formation, cert.gain, bounds);
    if nominal.a().re_lower() <= cert.beta {
        return fail("a = NK must exceed β".into(), 0);
    }
    match rigid_roots_right_of(&nominal, cert.beta) {
        Some(0) => {}
        Some(k) => return fail(format!("{k} zeros of g(s)/s lie right of −β: the rigid modes are slower than β"), 0),
        None => return fail("the rigid-mode count did not close".into(), 0),
    }
    let Some(d) = scaling_matrix(&cert.scalings) else {
        return fail("a scaling block is not positive definite".into(), 0);
    };
    let form = QuadraticForm::new(&nominal, &d, cert.beta, bounds, cert.theta);
    let f = &cert.frequencies;
    let ordered = f.len() >= 2 && f[0] == 0.0 && f.windows(2).all(|w| w[1] > w[0]) && f.iter().all(|v| v.is_finite());
    if !ordered {
        return fail("the frequencies must start at 0 and increase".into(), 0);
    }
    for (k, w) in f.windows(2).enumerate() {
        let Some((_, s2)) = nominal.sigmas(segment_disc(cert.beta, w[0], w[1])) else {
            return fail(format!("s + a or g vanishes near ω ∈ [{}, {}]", w[0], w[1]), k + 1);
        };
        if !form.definite(sigma1_sq_on_segment(&nominal, cert.beta, w[0], w[1]), s2, true) {
            return fail(format!("the condition is not proven on ω ∈ [{}, {}]", w[0], w[1]), k + 1);
        }
    }
    let intervals = f.len();
    let omega = *f.last().expect("two frequencies at least");
    match tail_sigmas(&nominal, cert.beta, bounds, omega) {
        Some((_, s2)) if form.definite(sigma1_sq_beyond(&nominal, cert.beta, omega), s2, true) => {}
        _ => return fail(format!("the condition is not proven beyond ω = {omega}"), intervals),
    }
    let frobenius = decay_constant(&nominal, &cert.scalings, cert.beta, bounds, cert.theta);
    let sharp = super::local::sharp_constant(&formation, &nominal, &cert.scalings, cert.beta, cert.theta);
    let constant = sharp.map_or(frobenius, |c| c.min(frobenius));
    LinearisedCheck { rigorous: constant.is_finite(), failure: None, constant: Some(constant), intervals }
}

/// The disc that covers the segment `−β + iω`, `ω ∈ [w0, w1]`.
pub(crate) fn segment_disc(beta: f64, w0: f64, w1: f64) -> CBall {
    let mid = 0.5 * (w0 + w1);
    CBall::disc(Complex::new(-beta, mid), upper_bound((mid - w0).max(w1 - mid), 2))
}

/// Discs holding σ₁ and σ₂ of (TL4) for every s with `Re s = −β`, `|Im s| ≥ Ω`.
/// An upper bound of `|σ₁(s)|² = (β² + ω²)/((a − β)² + ω²)` on `s = −β + iω`, `ω ∈ [w0, w1]`
/// (a > β): monotone in ω², so the larger of its ends. Exact where a disc is not: at a = 2β
/// it is 1 on the whole line, and a disc's `|σ₁|` bound would exceed 1 by the disc's radius
/// (pushing the level ladder a rung up, and A₀ towards singular).
pub(crate) fn sigma1_sq_on_segment(nominal: &NominalLoop, beta: f64, w0: f64, w1: f64) -> f64 {
    let a = nominal.a();
    let a = Ball { mid: a.mid.re, rad: upper_bound(a.rad + a.mid.im.abs(), 1) };
    let beta = Ball::exact(beta);
    let gap = a - beta;
    let at = |w: f64| {
        let w2 = Ball::exact(w) * Ball::exact(w);
        let num = beta * beta + w2;
        let den = gap * gap + w2;
        match reciprocal_real(den) {
            Some(r) => {
                let q = num * r;
                upper_bound(q.mid + q.rad, 1)
            }
            None => f64::INFINITY,
        }
    };
    at(w0).max(at(w1))
}

/// [`sigma1_sq_on_segment`] over `ω ≥ omega`: the larger of its value at `omega` and its limit 1.
pub(crate) fn sigma1_sq_beyond(nominal: &NominalLoop, beta: f64, omega: f64) -> f64 {
    sigma1_sq_on_segment(nominal, beta, omega, omega).max(1.0)
}

pub(crate) fn tail_sigmas(nominal: &NominalLoop, beta: f64, bounds: DelayBounds, omega: f64) -> Option<(CBall, CBall)> {
    let a = nominal.a().abs_upper();
    let m_beta = m_beta_upper(beta, bounds);
    let g_lower = omega - upper_bound(a * (1.0 + m_beta), 3);
    if g_lower <= 0.0 {
        return None;
    }
    let c_lower = nominal_norm2_lower(nominal);
    let s1 = CBall::disc(Complex::new(1.0, 0.0), upper_bound(a / omega, 2));
    let s2 = CBall::disc(Complex::new(0.0, 0.0), upper_bound(a * m_beta / (c_lower * g_lower), 4));
    Some((s1, s2))
}

fn nominal_norm2_lower(nominal: &NominalLoop) -> f64 {
    // C from u = E r: Σ_pairs |r_k − r_i|² = 2N C
    let (u, _) = nominal.rank_one();
    let sum: f64 = u.iter().map(|b| b.abs_lower().powi(2)).sum();
    sum * (1.0 - 1e-12) / (2.0 * nominal.n() as f64)
}

/// D as a ball matrix (exact entries), if every block is positive definite.
pub(crate) fn scaling_matrix(blocks: &[[f64; 3]]) -> Option<BallMatrix> {
    let dim = 2 * blocks.len();
    let mut d = DMatrix::zeros(dim, dim);
    for (p, [s11, s12, s22]) in blocks.iter().enumerate() {
        let det = Ball::exact(*s11) * Ball::exact(*s22) - Ball::exact(*s12) * Ball::exact(*s12);
        if !(s11.is_finite() && s12.is_finite() && s22.is_finite() && *s11 > 0.0 && det.mid - det.rad > 0.0) {
            return None;
        }
        d[(2 * p, 2 * p)] = *s11;
        d[(2 * p, 2 * p + 1)] = *s12;
        d[(2 * p + 1, 2 * p)] = *s12;
        d[(2 * p + 1, 2 * p + 1)] = *s22;
    }
    Some(BallMatrix::exact(d))
}

/// `H = θ²D − g²|σ₁|²(G₀ + σ₂ h fᵀ + conj(σ₂) f hᵀ + |σ₂|² κ f fᵀ)` with `G₀ = L₀ᵀDL₀`,
/// `h = L₀ᵀDu`, `κ = uᵀDu` (all real), the Hermitian form of condition 4, is proven positive
/// definite through a rank-two reduction (docs/theorem-l.md §3): with `t ≤ t̄` (H decreases in
/// t, since `G₀ + UCU* = (L₀ + σ₂ufᵀ)*D(L₀ + σ₂ufᵀ) ⪰ 0`), `A₀ = θ²D − t̄G₀ ≻ 0` proven
/// once per level t̄, `U = [f, h]` and `Z = UᵀA₀⁻¹U`, the condition `A₀ − t̄UCU* ≻ 0` is the
/// 2 × 2 condition `Z⁻¹/t̄ − C(σ₂) ≻ 0`, `C = [[|σ₂|²κ, conj σ₂], [σ₂, 0]]`.
/// Levels t̄ per halving of `|σ₁|²` (finer: less lost to rounding t up, more Z inversions).
const LEVELS_PER_OCTAVE: i32 = 64;

/// `t̄_k`'s headroom over `g²·2^{−k/64}`.
const LEVEL_HEADROOM: f64 = 1.0 + 1e-9;

struct QuadraticForm {
    theta2_d: BallMatrix,
    g0: BallMatrix,
    u: [Vec<Ball>; 2],
    kappa: Ball,
    g2_upper: f64,
    levels: std::cell::RefCell<std::collections::BTreeMap<i64, Option<[[Ball; 2]; 2]>>>,
}

impl QuadraticForm {
    fn new(nominal: &NominalLoop, d: &BallMatrix, beta: f64, bounds: DelayBounds, theta: f64) -> Self {
        let real = |m: &crate::rigorous::cball::CBallMatrix| BallMatrix {
            mid: DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m.get(i, j).mid.re),
            rad: DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| {
                let e = m.get(i, j);
                upper_bound(e.rad + e.mid.im.abs(), 1)
            }),
        };
        let l0 = real(nominal.feedthrough());
        let (u, f) = nominal.rank_one();
        let column = |v: &[CBall]| BallMatrix {
            mid: DMatrix::from_iterator(v.len(), 1, v.iter().map(|b| b.mid.re)),
            rad: DMatrix::from_iterator(v.len(), 1, v.iter().map(|b| upper_bound(b.rad + b.mid.im.abs(), 1))),
        };
        let (u, f) = (column(u), column(f));
        let dl0 = d.mul(&l0);
        let du = d.mul(&u);
        let g0 = l0.transpose().mul(&dl0).symmetrize();
        let h = l0.transpose().mul(&du);
        let kappa = u.transpose().mul(&du);
        let kappa = Ball { mid: kappa.mid[(0, 0)], rad: kappa.rad[(0, 0)] };
        let theta2 = Ball::exact(theta) * Ball::exact(theta);
        let theta2_d = d.scale(theta2);
        let g = omega_gain_ball(beta, bounds.lo(), bounds.hi());
        let g2 = g * g;
        let entries =
            |m: &BallMatrix| (0..m.nrows()).map(|i| Ball { mid: m.mid[(i, 0)], rad: m.rad[(i, 0)] }).collect();
        Self {
            theta2_d,
            g0,
            u: [entries(&f), entries(&h)],
            kappa,
            g2_upper: upper_bound(g2.mid + g2.rad, 1),
            levels: Default::default(),
        }
    }

    /// The level index of `|σ₁|²`'s upper bound `u`: the largest k with `t̄_k ≥ g²u`, where
    /// `t̄_k = g²(1 + 10⁻⁹)·2^{−k/64}`. The factor `1 + 10⁻⁹` keeps `|σ₁| = 1` (which it is at
    /// ω = 0 and ω → ∞ when a = 2β) on level 0 despite the disc's rounding.
    fn level(&self, s1_sq: f64) -> i64 {
        let mut k = (-(LEVELS_PER_OCTAVE as f64) * (s1_sq / LEVEL_HEADROOM).log2()).floor() as i64;
        let needed = upper_bound(self.g2_upper * s1_sq, 1);
        while self.t_bar(k) < needed {
            k -= 1;
        }
        k
    }

    /// `Z⁻¹` at level k, enclosed (computed once per level): `None` if `A₀ ≻ 0` is not proven
    /// or Z is not invertible.
    fn inverse_z(&self, k: i64) -> Option<[[Ball; 2]; 2]> {
        if let Some(y) = self.levels.borrow().get(&k) {
            return *y;
        }
        let y = self.compute_inverse_z(self.t_bar(k));
        self.levels.borrow_mut().insert(k, y);
        y
    }

    fn t_bar(&self, k: i64) -> f64 {
        upper_bound(self.g2_upper * LEVEL_HEADROOM * 2f64.powf(-(k as f64) / LEVELS_PER_OCTAVE as f64), 3)
    }

    fn compute_inverse_z(&self, t_bar: f64) -> Option<[[Ball; 2]; 2]> {
        let a0 = self.theta2_d.sub(&self.g0.scale(Ball::exact(t_bar))).symmetrize();
        let n = a0.nrows();
        // λ_min(A₀) ≥ μ: half the floating-point smallest eigenvalue, proven by A₀ − μI ≻ 0
        let mu = 0.5 * a0.mid.clone().symmetric_eigenvalues().min();
        if mu.is_nan() || mu <= 0.0 {
            return None;
        }
        let shifted = a0.sub(&BallMatrix::exact(DMatrix::identity(n, n) * mu));
        if !check_negative_definite(&shifted.neg(), false).rigorous {
            return None;
        }
        let chol = a0.mid.clone().cholesky()?;
        let mut z = [[Ball::exact(0.0); 2]; 2];
        let u_mat: Vec<BallMatrix> = self
            .u
            .iter()
            .map(|c| BallMatrix {
                mid: DMatrix::from_iterator(n, 1, c.iter().map(|b| b.mid)),
                rad: DMatrix::from_iterator(n, 1, c.iter().map(|b| b.rad)),
            })
            .collect();
        // Z_ij = u_iᵀx_j with x_j = A₀⁻¹u_j = x̃_j + e_j, e_j = A₀⁻¹r_j, r_j = u_j − A₀x̃_j:
        // u_iᵀe_j = x_iᵀr_j = x̃_iᵀr_j + e_iᵀr_j and |e_iᵀr_j| ≤ ‖r_i‖‖r_j‖/μ — the residual
        // correction leaves an error second order in the residual (first order, ‖U‖‖r‖/μ,
        // made the 2 × 2 test inconclusive where A₀ is ill-conditioned)
        let mut x = Vec::new();
        let mut residuals = Vec::new();
        let mut norms = Vec::new();
        for uc in &u_mat {
            let xc = chol.solve(&uc.mid);
            let residual = uc.sub(&a0.mul(&BallMatrix::exact(xc.clone())));
            norms.push(upper_bound(
                (0..n).map(|i| (residual.mid[(i, 0)].abs() + residual.rad[(i, 0)]).powi(2)).sum::<f64>().sqrt(),
                n + 4,
            ));
            residuals.push(residual);
            x.push(BallMatrix::exact(xc));
        }
        for (i, ui) in u_mat.iter().enumerate() {
            for j in 0..2 {
                let dot = ui.transpose().mul(&x[j]);
                let correction = x[i].transpose().mul(&residuals[j]);
                let second = upper_bound(upper_bound(norms[i] * norms[j], 1) / mu, 1);
                z[i][j] = Ball {
                    mid: dot.mid[(0, 0)] + correction.mid[(0, 0)],
                    rad: upper_bound(
                        dot.rad[(0, 0)]
                            + correction.rad[(0, 0)]
                            + second
                            + f64::EPSILON * (dot.mid[(0, 0)] + correction.mid[(0, 0)]).abs(),
                        4,
                    ),
                };
            }
        }
        // Z is symmetric: use the intersection-free symmetric enclosure (the larger radius)
        let off = Ball {
            mid: 0.5 * (z[0][1].mid + z[1][0].mid),
            rad: upper_bound(z[0][1].rad.max(z[1][0].rad) + 0.5 * (z[0][1].mid - z[1][0].mid).abs(), 2),
        };
        let det = z[0][0] * z[1][1] - off * off;
        if det.mid - det.rad <= 0.0 {
            return None;
        }
        let r = reciprocal_real(det)?;
        Some([[z[1][1] * r, -(off * r)], [-(off * r), z[0][0] * r]])
    }

    /// Whether H ≻ 0 is proven for every σ₂ in the given disc and every `|σ₁|² ≤ s1_sq`;
    /// `direct`: an inconclusive rank-two test may be settled by the costly direct test.
    fn definite(&self, s1_sq: f64, s2: CBall, direct: bool) -> bool {
        let k = self.level(s1_sq);
        let Some(y) = self.inverse_z(k) else {
            let t = upper_bound(self.g2_upper * s1_sq, 1);
            return self.definite_directly(t, s2);
        };
        let t = self.t_bar(k);
        let real = |b: Ball| CBall::disc(Complex::new(b.mid, 0.0), b.rad);
        let y = [[real(y[0][0]), real(y[0][1])], [real(y[1][0]), real(y[1][1])]];
        let inv_t = CBall::disc(Complex::new(1.0 / t, 0.0), upper_bound(2.0 * f64::EPSILON / t, 1));
        let kappa = real(self.kappa);
        // Y/t̄ − C(σ₂) ≻ 0
        let p = y[0][0] * inv_t - s2 * s2.conj() * kappa;
        let q = y[1][1] * inv_t;
        let off = y[0][1] * inv_t - s2.conj();
        let det = p * q - off * off.conj();
        if p.re_lower() > 0.0 && q.re_lower() > 0.0 && det.re_lower() > 0.0 {
            return true;
        }
        // The reduction is exact but can be ill-conditioned (det a small difference of large
        // terms, as near ω = 0 when a = 2β): where its midpoints still say "definite", the
        // direct test decides.
        direct && p.mid.re > 0.0 && q.mid.re > 0.0 && det.mid.re > 0.0 && self.definite_directly(t, s2)
    }
}

impl QuadraticForm {
    /// Whether `H = θ²D − t(G₀ + σ₂hfᵀ + conj(σ₂)fhᵀ + |σ₂|²κffᵀ) ≻ 0` for every σ₂ in the disc,
    /// proven on H's real form `[[Re H, −Im H], [Im H, Re H]]` by the rigorous Cholesky test:
    /// the fallback where `A₀ = θ²D − tG₀` is not proven positive definite (the rank-one term
    /// cancels much of L₀, as at ω = 0 when a = 2β) or the rank-two test is inconclusive, at
    /// the cost of one 2p × 2p test.
    fn definite_directly(&self, t: f64, s2: CBall) -> bool {
        let x = Ball { mid: s2.mid.re, rad: s2.rad };
        let y = Ball { mid: s2.mid.im, rad: s2.rad };
        let lo = ((modulus_lower(s2.mid) - s2.rad) * (1.0 - gamma(3))).max(0.0);
        let hi = upper_bound(modulus_upper(s2.mid) + s2.rad, 1);
        let modulus_sq = Ball { mid: 0.5 * (lo * lo + hi * hi), rad: upper_bound(0.5 * (hi * hi - lo * lo), 2) };
        let f = BallMatrix::column(&self.u[0]);
        let h = BallMatrix::column(&self.u[1]);
        let hf = h.mul(&f.transpose());
        let fh = hf.transpose();
        let coupling = self.g0.add(&hf.add(&fh).scale(x)).add(&f.mul(&f.transpose()).scale(self.kappa * modulus_sq));
        let t = Ball { mid: t, rad: 0.0 };
        let re = self.theta2_d.sub(&coupling.scale(t));
        let im = hf.sub(&fh).scale(y).scale(-t);
        let real_form =
            BallMatrix::vstack(&[BallMatrix::hstack(&[re.clone(), im.neg()]), BallMatrix::hstack(&[im, re])]);
        check_negative_definite(&real_form.symmetrize().neg(), false).rigorous
    }
}

/// `1/b` for a real ball that excludes 0.
pub(crate) fn reciprocal_real(b: Ball) -> Option<Ball> {
    let lower = b.mid.abs() - b.rad;
    if lower.is_nan() || lower <= 0.0 {
        return None;
    }
    let mid = 1.0 / b.mid;
    Some(Ball { mid, rad: upper_bound(b.rad / (b.mid.abs() * lower) + f64::EPSILON * mid.abs(), 6) })
}

/// (TL9): `c = 1 + ‖B‖_F g_ω √(λ_max(D)/λ_min(D)) a √N / (√2 (a − β)(1 − θ))`, rounded up.
fn decay_constant(nominal: &NominalLoop, scalings: &[[f64; 3]], beta: f64, bounds: DelayBounds, theta: f64) -> f64 {
    let (mut l_max, mut l_min) = (0.0_f64, f64::INFINITY);
    for [s11, s12, s22] in scalings {
        let half_trace = 0.5 * (s11 + s22);
        let spread = (0.25 * (s11 - s22).powi(2) + s12 * s12).sqrt();
        l_max = l_max.max(upper_bound(half_trace + spread, 6));
        l_min = l_min.min((half_trace - spread) * (1.0 - 1e-12));
    }
    if l_min <= 0.0 {
        return f64::INFINITY;
    }
    let g = omega_gain_ball(beta, bounds.lo(), bounds.hi());
    let g_up = upper_bound(g.mid + g.rad, 1);
    let a = nominal.a();
    let gap = (a.re_lower() - beta) * (1.0 - 1e-12);
    let numerator =
        nominal.forcing_frobenius_upper() * g_up * (l_max / l_min).sqrt() * a.abs_upper() * (nominal.n() as f64).sqrt();
    upper_bound(1.0 + numerator / (std::f64::consts::SQRT_2 * gap * (1.0 - theta) * (1.0 - 1e-12)), 12)
}

/// `m_β = (e^{βτ_lo} + e^{βτ_hi})/2`, rounded up (ball exponentials, no platform `exp`).
fn m_beta_upper(beta: f64, bounds: DelayBounds) -> f64 {
    let up = |t: f64| {
        let e = (Ball::exact(beta) * Ball::exact(t)).exp();
        upper_bound(e.mid + e.rad, 1)
    };
    upper_bound(0.5 * (up(bounds.lo()) + up(bounds.hi())), 2)
}

/// The number of zeros of `g(s)/s` in `Re s ≥ −β` (β > 0), by the argument principle on the
/// rectangle `[−β, R] × [−R, R]`, `R = a(1 + m_β)` (every zero of g with `Re s ≥ −β` has
/// `|s| = a|1 − m(s)| ≤ R`); `None` if the boundary walk does not close.
pub fn rigid_roots_right_of(nominal: &NominalLoop, beta: f64) -> Option<usize> {
    let bounds = nominal.bounds();
    let a = nominal.a();
    let m_beta = m_beta_upper(beta, bounds);
    let r = upper_bound(a.abs_upper() * (1.0 + m_beta), 4) * 1.01 + beta;
    let corners = [
        Complex::new(-beta, -r),
        Complex::new(r, -r),
        Complex::new(r, r),
        Complex::new(-beta, r),
        Complex::new(-beta, -r),
    ];
    let value = |s: CBall| -> Option<CBall> {
        let m = (s.exp_delay(bounds.lo()) + s.exp_delay(bounds.hi())).scale(0.5);
        let g = s + a * (CBall::real(1.0) - m);
        s.excludes_zero().then(|| g * reciprocal(s))
    };
    let mut total = 0.0;
    let mut budget = 200_000usize;
    for edge in corners.windows(2) {
        let mut stack = vec![(edge[0], edge[1])];
        while let Some((z0, z1)) = stack.pop() {
            budget = budget.checked_sub(1)?;
            let mid = (z0 + z1) * 0.5;
            // half the segment, plus the rounding of its computed centre (u per component)
            let half = 0.5 * modulus_upper(z1 - z0) + UNIT_ROUNDOFF * modulus_upper(mid);
            let disc = CBall::disc(mid, upper_bound(half, 4));
            match value(disc) {
                Some(v) if v.rad < 0.7 * v.mid.norm() => {
                    let (a0, a1) = (value(CBall::exact(z0))?.mid, value(CBall::exact(z1))?.mid);
                    total += (a1 / a0).arg();
                }
                _ if (z1 - z0).norm() < 1e-12 * r => return None,
                _ => {
                    stack.push((mid, z1));
                    stack.push((z0, mid));
                }
            }
        }
    }
    let turns = total / (2.0 * std::f64::consts::PI);
    ((turns - turns.round()).abs() < 0.25 && turns.round() >= 0.0).then_some(turns.round() as usize)
}

/// How hard [`certify`] tries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CertifyOptions {
    /// Frequencies of the floating-point grid.
    pub grid: usize,
    /// Iterations of the scaling optimisation.
    pub iterations: usize,
    /// The largest number of proven intervals.
    pub max_intervals: usize,
}

impl CertifyOptions {
    /// 240 grid frequencies, 300 iterations, at most 4000 intervals.
    pub const DEFAULT: Self = Self { grid: 240, iterations: 300, max_intervals: 4000 };
}

/// Finds scalings and a level θ and proves them: the certificate, or `None` when the
/// floating-point test already fails or the proof does not close within the budget.
pub fn certify(
    formation: &Formation,
    gain: f64,
    beta: f64,
    bounds: DelayBounds,
    options: CertifyOptions,
) -> Option<LinearisedCertificate> {
    certify_with_check(formation, gain, beta, bounds, options).map(|(cert, _)| cert)
}

/// [`certify`], with the [`check`] the certificate passed.
pub fn certify_with_check(
    formation: &Formation,
    gain: f64,
    beta: f64,
    bounds: DelayBounds,
    options: CertifyOptions,
) -> Option<(LinearisedCertificate, LinearisedCheck)> {
    let n = formation.n();
    let a = n as f64 * gain;
    if !(beta > 0.0 && a > beta && bounds.delta() > 0.0) {
        return None;
    }
    let nominal = NominalLoop::new(formation, gain, bounds);
    if rigid_roots_right_of(&nominal, beta) != Some(0) {
        return None;
    }
    let g_omega = omega_gain(beta, bounds.lo(), bounds.hi());
    let frames = pair_frames(formation);
    let top = 50.0 * a.max(10.0 / bounds.hi().max(1.0 / a));
    let low = 1e-3 * (1.0 / bounds.hi()).min(a);
    let grid: Vec<f64> = std::iter::once(0.0)
        .chain((0..options.grid).map(|k| low * (top / low).powf(k as f64 / (options.grid - 1) as f64)))
        .collect();
    let unscaled = scaled_gain(&nominal, &frames, beta, &vec![0.0; 2 * n * (n - 1)], &grid);
    let mut chosen: Vec<f64> = local_maxima(&grid, &unscaled, 12);
    chosen.push(*grid.last().expect("a grid"));
    let mut x = vec![0.0; 2 * n * (n - 1)];
    for _ in 0..3 {
        x = optimise(&nominal, &frames, beta, &chosen, options.iterations).0;
        let gains = scaled_gain(&nominal, &frames, beta, &x, &grid);
        let (worst, _) = gains.iter().enumerate().max_by(|p, q| p.1.total_cmp(q.1))?;
        if chosen.contains(&grid[worst]) {
            break;
        }
        chosen.push(grid[worst]);
    }
    let gains = scaled_gain(&nominal, &frames, beta, &x, &grid);
    let worst = gains.iter().copied().fold(0.0, f64::max) * g_omega;
    if worst.is_nan() || worst >= 0.995 {
        return None;
    }
    let scalings = blocks(&frames, &x);
    for theta in [worst + 0.1 * (1.0 - worst), worst + 0.4 * (1.0 - worst), worst + 0.8 * (1.0 - worst)] {
        let theta = theta.min(1.0 - 1e-9);
        if let Some(frequencies) =
            prove_intervals(&nominal, &scalings, beta, bounds, theta, &grid, options.max_intervals)
        {
            let cert = LinearisedCertificate {
                n,
                gain,
                beta,
                tau_lo: bounds.lo(),
                tau_hi: bounds.hi(),
                points: formation.points().iter().map(|p| [p.x, p.y]).collect(),
                theta,
                scalings,
                frequencies,
            };
            let proof = check(&cert);
            return proof.rigorous.then_some((cert, proof));
        }
    }
    None
}

/// The indices of up to `count` largest local maxima of `values`, as their abscissae.
fn local_maxima(grid: &[f64], values: &[f64], count: usize) -> Vec<f64> {
    let mut peaks: Vec<(f64, f64)> = (0..values.len())
        .filter(|&i| (i == 0 || values[i] >= values[i - 1]) && (i + 1 == values.len() || values[i] >= values[i + 1]))
        .map(|i| (values[i], grid[i]))
        .collect();
    peaks.sort_by(|x, y| y.0.total_cmp(&x.0));
    peaks.into_iter().take(count).map(|p| p.1).collect()
}

/// Proves the condition on intervals between the grid's frequencies, splitting those that fail,
/// and extends the last frequency until the tail check passes; the boundaries, or `None`.
fn prove_intervals(
    nominal: &NominalLoop,
    scalings: &[[f64; 3]],
    beta: f64,
    bounds: DelayBounds,
    theta: f64,
    grid: &[f64],
    max_intervals: usize,
) -> Option<Vec<f64>> {
    let d = scaling_matrix(scalings)?;
    let form = QuadraticForm::new(nominal, &d, beta, bounds, theta);
    // the direct test (one 2p × 2p Cholesky) only where halving twice did not settle the
    // rank-two test (its cancellation is then intrinsic, not the disc's width), or where an
    // interval can no longer be split
    let passes = |w0: f64, w1: f64, direct: bool| {
        let s1_sq = sigma1_sq_on_segment(nominal, beta, w0, w1);
        nominal.sigmas(segment_disc(beta, w0, w1)).is_some_and(|(_, s2)| form.definite(s1_sq, s2, direct))
    };
    let mut proven = vec![0.0];
    let mut pending: Vec<(f64, f64, u32)> = grid.windows(2).rev().map(|w| (w[0], w[1], 0)).collect();
    let mut omega = *grid.last()?;
    loop {
        while let Some((w0, w1, halvings)) = pending.pop() {
            let splittable = w1 - w0 > 1e-9 * w1.max(1e-9) && proven.len() + pending.len() < max_intervals;
            if passes(w0, w1, halvings == 2 || !splittable) {
                proven.push(w1);
            } else if splittable {
                let mid = 0.5 * (w0 + w1);
                pending.push((mid, w1, halvings + 1));
                pending.push((w0, mid, halvings + 1));
            } else {
                return None;
            }
        }
        match tail_sigmas(nominal, beta, bounds, omega) {
            Some((_, s2)) if form.definite(sigma1_sq_beyond(nominal, beta, omega), s2, true) => return Some(proven),
            _ if proven.len() < max_intervals && omega < 1e8 => {
                pending.push((omega, 2.0 * omega, 0));
                omega *= 2.0;
            }
            _ => return None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// τ_lo = 0, N = 4, K = 5e-3, β = 0.01: Theorem L certifies δ = 40 s (Theorem 2′: 24 s;
    /// the equal-constant-delay bound is 69 s), and the certificate re-checks.
    #[test]
    fn theorem_l_certifies_forty_seconds_from_tau_lo_zero_and_the_check_agrees() {
        let f = Formation::circle(4, 6.0).unwrap();
        let cert = certify(&f, 5e-3, 0.01, DelayBounds::new(0.0, 40.0).unwrap(), CertifyOptions::DEFAULT)
            .expect("a certificate");
        let c = check(&cert);
        assert!(c.rigorous, "{c:?}");
        assert!(c.constant.unwrap() > 1.0);
    }

    /// Planted errors are caught: g_ω forced to 1 (θ scaled down by g_ω, as if the weighted
    /// gain were Lemma 1's 1), a check of the grid points alone (intervals of zero width miss
    /// the peaks between them), or a scaling block made indefinite.
    #[test]
    fn a_tampered_linearised_certificate_fails_its_check() {
        let f = Formation::circle(4, 6.0).unwrap();
        let cert = certify(&f, 5e-3, 0.01, DelayBounds::new(0.0, 40.0).unwrap(), CertifyOptions::DEFAULT).unwrap();
        let mut low = cert.clone();
        low.theta = cert.theta / omega_gain(0.01, 0.0, 40.0) * 0.9;
        assert!(!check(&low).rigorous);
        let mut indefinite = cert.clone();
        indefinite.scalings[3] = [1.0, 2.0, 1.0];
        assert!(!check(&indefinite).rigorous);
        // a θ just above the largest gain at 24 grid points, below the true supremum
        let nominal = NominalLoop::new(&f, 5e-3, DelayBounds::new(0.0, 40.0).unwrap());
        let coarse: Vec<f64> = (0..24).map(|k| 1e-4 * 1e4f64.powf(k as f64 / 23.0)).collect();
        let fine: Vec<f64> = (0..2000).map(|k| 1e-4 * 1e4f64.powf(k as f64 / 1999.0)).collect();
        let frames = pair_frames(&f);
        let identity = vec![0.0; 24];
        let g = omega_gain(0.01, 0.0, 40.0);
        let at_grid = scaled_gain(&nominal, &frames, 0.01, &identity, &coarse).into_iter().fold(0.0, f64::max) * g;
        let true_sup = scaled_gain(&nominal, &frames, 0.01, &identity, &fine).into_iter().fold(0.0, f64::max) * g;
        assert!(true_sup > at_grid * 1.002, "the coarse grid must miss the peak: {at_grid} vs {true_sup}");
        let grid_only = LinearisedCertificate {
            theta: at_grid * 1.001,
            scalings: blocks(&frames, &identity),
            frequencies: std::iter::once(0.0).chain(coarse.iter().copied()).collect(),
            ..cert
        };
        assert!(!check(&grid_only).rigorous, "a grid check without the bound between points would have passed");
    }

    /// The segment bound of |σ₁|² holds at sampled points of the segment and is 1 (to
    /// rounding) on the whole line when a = 2β.
    #[test]
    fn the_segment_bound_of_sigma1_encloses_it_and_is_one_at_a_equal_two_beta() {
        let f = Formation::circle(4, 6.0).unwrap();
        for (gain, beta) in [(5e-3, 0.01), (2e-3, 0.001), (1e-2, 0.015)] {
            let nominal = NominalLoop::new(&f, gain, DelayBounds::new(0.0, 40.0).unwrap());
            let a = 4.0 * gain;
            for (w0, w1) in [(0.0, 1e-3), (0.01, 0.03), (0.5, 2.0)] {
                let bound = sigma1_sq_on_segment(&nominal, beta, w0, w1);
                for j in 0..=20 {
                    let s = Complex::new(-beta, w0 + (w1 - w0) * j as f64 / 20.0);
                    let exact = (s / (s + a)).norm_sqr();
                    assert!(exact <= bound * (1.0 + 1e-15), "|σ₁|² = {exact} above {bound}");
                }
                if (a - 2.0 * beta).abs() < 1e-15 {
                    assert!((bound - 1.0).abs() < 1e-12, "a = 2β: {bound}");
                }
            }
        }
    }

    /// Where the rigid mode is slower than β (τ̄ = 150 s, K = 5e-3, N = 4) nothing is certified.
    #[test]
    fn theorem_l_certifies_nothing_where_the_rigid_mode_is_slower_than_beta() {
        let f = Formation::circle(4, 6.0).unwrap();
        let nominal = NominalLoop::new(&f, 5e-3, DelayBounds::new(145.0, 155.0).unwrap());
        assert!(rigid_roots_right_of(&nominal, 0.01).unwrap() >= 1);
        assert!(certify(&f, 5e-3, 0.01, DelayBounds::new(145.0, 155.0).unwrap(), CertifyOptions::DEFAULT).is_none());
    }
}
