//! Theorem N (docs/theorem-local.md): a Theorem L certificate extended to the **real** closed
//! loop (6)–(8), with an explicit, rigorously enclosed region of starts.
//!
//! In the co-rotating coordinates of (N1) — `y = e^{−iθ}z − c̃` with θ the current best angle,
//! `x = y + (θ − θ₀) r` — the nonlinear loop is the linearised loop (TL3) forced by a remainder d
//! (N3), and `J = 2N‖y‖²` exactly. The remainder is bounded by products of a small factor
//! (the shape size Y* and the angle swept over a delay window Θ*, both assumed on [0, T]) and a
//! factor whose weighted L2 norm the small-gain loop bounds (N4–N5). The bootstrap (N6) closes
//! when the bounds it derives are strictly below the ones it assumed: then, for every start at
//! rest with `‖y(0)‖ ≤ r*`,
//!
//! ```text
//! ‖y(t)‖ ≤ c′ e^{−βt} ‖y(0)‖,   i.e.   J(t) ≤ c′² e^{−2βt} J(0)   exactly.      (N7)
//! ```
//!
//! Every quantity here is an upper (or, where it divides, a lower) bound computed in ball
//! arithmetic; [`sharp_constant`] is (TL9′), the linear constant with operator norms in place of
//! (TL9)'s Frobenius norm and condition number.

use super::model::centred_target;
use super::nominal::NominalLoop;
use super::theorem_l::{
    check, reciprocal_real, scaling_matrix, segment_disc, sigma1_sq_beyond, sigma1_sq_on_segment, tail_sigmas,
    LinearisedCertificate,
};
use crate::gains::omega_gain_ball;
use crate::rigorous::ball::{upper_bound, Ball, BallMatrix};
use crate::rigorous::cball::{CBall, CBallMatrix};
use crate::rigorous::check::check_negative_definite;
use nalgebra::DMatrix;
use pfc_models::{DelayBounds, Formation, Vec2};
use serde::Serialize;

/// How the region is traded against the constant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LocalOptions {
    /// ε of (N6): the bootstrap assumes bounds `(1 + ε)` times the linear ones, so
    /// `c′ ≤ (1 + ε) c_L`; a larger ε buys a larger radius r* with a larger constant.
    pub inflation: f64,
}

impl LocalOptions {
    /// ε = 0.25: c′ at most 25 % above the linear constant.
    pub const DEFAULT: Self = Self { inflation: 0.25 };
}

/// What the local theorem proves for the real loop (N7), every number rounded the safe way.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocalRegion {
    /// r* (m): every start at rest with `‖y(0)‖ = √(J(0)/(2N)) ≤ r*` is covered.
    pub radius: f64,
    /// `J* = 2N r*²` (m²): the same region in J.
    pub cost_radius: f64,
    /// `r*/√C = √(J*/H₀)`: the region relative to the formation's size.
    pub relative_radius: f64,
    /// c′ of (N7).
    pub constant: f64,
    /// c′², the constant for J.
    pub j_constant: f64,
    /// `ln(c′)/β` (s): after it the bound on J is below J(0).
    pub settling_time: f64,
    /// c_L of (TL9′): the constant of the linearised loop with the same certificate.
    pub linear_constant: f64,
    /// The largest turn of the formation, `|θ(∞) − θ(0)|`, per metre of `‖y(0)‖` (rad/m).
    pub drift_per_metre: f64,
    /// `G_d` of (N5): the weighted gain from the remainder to the relative velocities.
    pub channel_gain: f64,
    /// ε used.
    pub inflation: f64,
}

/// Why the local theorem gives no region.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum LocalFailure {
    /// Theorem L's check failed: its reason.
    Linear(String),
    /// ε not in (0, 10].
    Inflation,
    /// A norm of (N5) could not be enclosed.
    Norms,
    /// The bootstrap does not close at any radius tried (its margin `1 − θ` is used up).
    NoRadius,
}

impl std::fmt::Display for LocalFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Linear(why) => write!(f, "Theorem L's check failed: {why}"),
            Self::Inflation => write!(f, "the inflation ε must be in (0, 10]"),
            Self::Norms => write!(f, "a norm of the remainder channel could not be enclosed"),
            Self::NoRadius => write!(f, "the bootstrap does not close at any radius"),
        }
    }
}

/// Checks the certificate (Theorem L), then proves the region of (N7).
pub fn local_region(cert: &LinearisedCertificate, options: LocalOptions) -> Result<LocalRegion, LocalFailure> {
    if !(options.inflation > 0.0 && options.inflation <= 10.0) {
        return Err(LocalFailure::Inflation);
    }
    let linear = check(cert);
    if !linear.rigorous {
        return Err(LocalFailure::Linear(linear.failure.unwrap_or_else(|| "not proven".into())));
    }
    let constants = Constants::new(cert).ok_or(LocalFailure::Norms)?;
    constants.region(options.inflation).ok_or(LocalFailure::NoRadius)
}

/// (TL9′): `c_L = 1 + a g_ω ‖PBD^{−1/2}‖ ‖D^{1/2}EP‖ / (2(a − β)(1 − θ))`, rounded up; `None`
/// if a norm could not be enclosed. Never above (TL9): `‖D^{1/2}EP‖ ≤ √(2N λ_max(D))` and
/// `‖PBD^{−1/2}‖ ≤ ‖B‖_F/√λ_min(D)`.
pub fn sharp_constant(
    formation: &Formation,
    nominal: &NominalLoop,
    scalings: &[[f64; 3]],
    beta: f64,
    theta: f64,
) -> Option<f64> {
    let norms = Norms::new(nominal, &centred_balls(formation), scalings)?;
    let k = Scalars::new(nominal, beta, theta)?;
    let psi = k.a * Ball::exact(norms.e_p) * recip(k.sqrt_2gap * k.margin)?;
    Some(upper(Ball::exact(1.0) + Ball::exact(norms.b_p) * k.g * psi * recip(k.sqrt_2gap)?))
}

/// Rigorous norms of the certificate's matrices (N5), each an upper bound.
struct Norms {
    /// `‖D^{1/2} E P‖`.
    e_p: f64,
    /// `‖P B D^{−1/2}‖`.
    b_p: f64,
    /// `‖D^{1/2} E‖`.
    e_d: f64,
    /// `√(uᵀDu)`, `u = Er`.
    u_d: f64,
    /// `λ_min(D)^{−1/2}`.
    nu: f64,
}

impl Norms {
    fn new(nominal: &NominalLoop, centred: &[[Ball; 2]], scalings: &[[f64; 3]]) -> Option<Self> {
        let d = scaling_matrix(scalings)?;
        let d_inv = block_inverse(scalings)?;
        let e = real_matrix(&nominal.difference());
        let b = real_matrix(nominal.forcing());
        let p = shape_projection(centred)?;
        let ep = e.mul(&p);
        let bp = p.mul(&b);
        let (u, _) = nominal.rank_one();
        let u = BallMatrix::column(
            &u.iter().map(|c| Ball { mid: c.mid.re, rad: c.rad + c.mid.im.abs() }).collect::<Vec<_>>(),
        );
        let u_d2 = u.transpose().mul(&d.mul(&u));
        Some(Self {
            e_p: lambda_max_upper(&ep.transpose().mul(&d.mul(&ep)))?.sqrt() * (1.0 + 4.0 * f64::EPSILON),
            b_p: lambda_max_upper(&bp.mul(&d_inv.mul(&bp.transpose())))?.sqrt() * (1.0 + 4.0 * f64::EPSILON),
            e_d: lambda_max_upper(&e.transpose().mul(&d.mul(&e)))?.sqrt() * (1.0 + 4.0 * f64::EPSILON),
            u_d: upper(Ball { mid: u_d2.mid[(0, 0)], rad: u_d2.rad[(0, 0)] }.sqrt()),
            nu: recip(Ball::exact(lambda_min_lower(scalings)?).sqrt()).map(upper)?,
        })
    }
}

/// The scalars every bound uses, enclosed.
struct Scalars {
    a: Ball,
    g: Ball,
    /// `1 − θ`.
    margin: Ball,
    /// `a − β`, > 0.
    gap: Ball,
    /// `√(2(a − β))`.
    sqrt_2gap: Ball,
}

impl Scalars {
    fn new(nominal: &NominalLoop, beta: f64, theta: f64) -> Option<Self> {
        let a = nominal.a();
        let a = Ball { mid: a.mid.re, rad: upper_bound(a.rad + a.mid.im.abs(), 1) };
        let gap = a - Ball::exact(beta);
        let margin = Ball::exact(1.0) - Ball::exact(theta);
        if lower(gap) <= 0.0 || lower(margin) <= 0.0 {
            return None;
        }
        let bounds = nominal.bounds();
        let g = omega_gain_ball(beta, bounds.lo(), bounds.hi());
        Some(Self { a, g, margin, gap, sqrt_2gap: (gap + gap).sqrt() })
    }
}

/// Everything (N4)–(N6) needs, fixed by the certificate.
struct Constants {
    n: usize,
    k: Scalars,
    norms: Norms,
    /// `G_d`, (N5).
    channel: f64,
    beta: Ball,
    tau_hi: Ball,
    /// `L_τ = (e^{βτ_hi} − 1)/β`.
    window: Ball,
    /// `√C`.
    sqrt_c: Ball,
    /// The remainder's coefficients (N3).
    remainder: Remainder,
}

#[derive(Clone, Copy)]
struct AgentConstants {
    size: Ball,
    a: Ball,
    b: Ball,
    spread: Ball,
}

/// The second-order remainder of (N3): `‖d(t)‖ ≤ p Θ(t) + q Y(t) + Y* |θ̇(t)|` while `‖y‖ ≤ Y*`
/// and `Θ ≤ Θ*` on the window.
pub struct Remainder {
    n: usize,
    a: Ball,
    gain: Ball,
    agents: Vec<AgentConstants>,
}

impl Remainder {
    /// The remainder of the loop of `formation` with gain K; `None` if C is not enclosed away from 0.
    pub fn new(formation: &Formation, gain: f64) -> Option<Self> {
        let centred = centred_balls(formation);
        let c: Ball = centred.iter().fold(Ball::exact(0.0), |s, [x, y]| s + *x * *x + *y * *y);
        let gain = Ball::exact(gain);
        Some(Self {
            n: formation.n(),
            a: Ball::exact(formation.n() as f64) * gain,
            gain,
            agents: agent_constants(&centred, c)?,
        })
    }

    /// `(p, q)` of (N3) at the assumed `(Y*, Θ*)`, rounded up; `None` when `W̄ > ½` (outside
    /// the region where the expansion of atan2 is bounded).
    pub fn coefficients(&self, y_star: f64, sweep_star: f64) -> Option<(f64, f64)> {
        let (ys, ts) = (Ball::exact(y_star), Ball::exact(sweep_star));
        let w_bar = self.agents.iter().map(|g| upper(g.a * ts + g.b * ys)).fold(0.0, f64::max);
        if w_bar > 0.5 {
            return None;
        }
        let w = Ball::exact(w_bar);
        let one = Ball::exact(1.0);
        let half = Ball::exact(0.5);
        // κ_W = (λ_W²/2 + 1/(2(1 − W̄))) W̄, λ_W = 1/√(1 − W̄²) ≥ arcsin(W̄)/W̄
        let kappa_w = (half * recip(one - w * w)? + half * recip(one - w)?) * w;
        let sqrt2 = Ball::exact(2.0).sqrt();
        let others = Ball::exact((self.n - 1) as f64);
        let (mut p2, mut q2) = (Ball::exact(0.0), Ball::exact(0.0));
        for g in &self.agents {
            let rotation = self.a * g.size;
            let p = rotation * (kappa_w + half * ts) * g.a + self.gain * ts * (g.spread + others * sqrt2 * ys);
            let q = rotation * (kappa_w + ts) * g.b + Ball::exact(2.0) * sqrt2 * self.gain * others * ts;
            p2 = p2 + p * p;
            q2 = q2 + q * q;
        }
        Some((upper(p2.sqrt()), upper(q2.sqrt())))
    }
}

/// The bounds the bootstrap derives per metre of `‖y(0)‖` from assumed `(Y*, Θ*)`.
struct Derived {
    /// `c′`: `sup e^{βt}‖y(t)‖ ≤ c′‖y(0)‖`.
    constant: f64,
    /// `Θ̂`: `sup Θ(t) ≤ Θ̂ ‖y(0)‖`.
    sweep: f64,
    /// `‖θ̇_β‖ ≤ this · ‖y(0)‖`.
    rate_l2: f64,
}

impl Constants {
    fn new(cert: &LinearisedCertificate) -> Option<Self> {
        let formation = Formation::from_points(cert.points.iter().map(|p| Vec2::new(p[0], p[1])).collect()).ok()?;
        let bounds = DelayBounds::new(cert.tau_lo, cert.tau_hi).ok()?;
        let nominal = NominalLoop::new(&formation, cert.gain, bounds);
        let k = Scalars::new(&nominal, cert.beta, cert.theta)?;
        let centred = centred_balls(&formation);
        let norms = Norms::new(&nominal, &centred, &cert.scalings)?;
        let channel = channel_gain(&nominal, cert, &norms)?;
        let c: Ball = centred.iter().fold(Ball::exact(0.0), |s, [x, y]| s + *x * *x + *y * *y);
        if lower(c) <= 0.0 {
            return None;
        }
        let beta = Ball::exact(cert.beta);
        let tau_hi = Ball::exact(cert.tau_hi);
        Some(Self {
            n: formation.n(),
            remainder: Remainder::new(&formation, cert.gain)?,
            k,
            norms,
            channel,
            beta,
            tau_hi,
            window: (beta * tau_hi).exp_m1_ratio() * tau_hi,
            sqrt_c: c.sqrt(),
        })
    }

    /// The largest radius (within a factor 1 + 2⁻²⁰ of the bisection) at which the bootstrap
    /// closes with bounds `(1 + ε)` times the linear ones, and what it proves there.
    fn region(&self, inflation: f64) -> Option<LocalRegion> {
        let linear = self.derive(0.0, 0.0)?;
        let scale = 1.0 + inflation;
        let (y_per, sweep_per) = (linear.constant * scale, linear.sweep * scale);
        let closes = |r: f64| self.closes(r, y_per * r, sweep_per * r);
        let mut hi = upper(self.sqrt_c) / (2.0 * y_per);
        if closes(hi) {
            return self.at(hi, y_per * hi, sweep_per * hi, linear.constant, inflation);
        }
        let mut lo = hi;
        while !closes(lo) {
            lo *= 0.5;
            if lo < hi * 1e-15 {
                return None;
            }
        }
        for _ in 0..60 {
            let mid = (lo * hi).sqrt();
            if closes(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi / lo < 1.0 + 2f64.powi(-20) {
                break;
            }
        }
        self.at(lo, y_per * lo, sweep_per * lo, linear.constant, inflation)
    }

    /// Whether every start with `‖y(0)‖ ≤ r` keeps `‖y‖ < Y*` and `Θ < Θ*` (N6).
    fn closes(&self, r: f64, y_star: f64, sweep_star: f64) -> bool {
        self.derive(y_star, sweep_star).is_some_and(|d| d.constant * r < y_star && d.sweep * r < sweep_star)
    }

    fn at(&self, r: f64, y_star: f64, sweep_star: f64, linear: f64, inflation: f64) -> Option<LocalRegion> {
        let d = self.derive(y_star, sweep_star)?;
        let two_n = Ball::exact(2.0 * self.n as f64);
        let r_ball = Ball::exact(r);
        let constant = Ball::exact(d.constant);
        let ln_c = d.constant.ln() * (1.0 + 1e-12) + 1e-300;
        Some(LocalRegion {
            radius: r,
            cost_radius: lower(two_n * r_ball * r_ball) * (1.0 - 1e-15),
            relative_radius: r / upper(self.sqrt_c),
            constant: d.constant,
            j_constant: upper(constant * constant),
            settling_time: upper(Ball::exact(ln_c) * recip(self.beta)?),
            linear_constant: linear,
            drift_per_metre: upper(Ball::exact(d.rate_l2) * recip((self.beta + self.beta).sqrt())?),
            channel_gain: self.channel,
            inflation,
        })
    }

    /// (N4)–(N6): the bounds derived from the assumed `(Y*, Θ*)`, per metre of `‖y(0)‖`; `None`
    /// when the assumed bounds leave the region where (N3) holds (`W̄ ≤ ½`, `Y* ≤ √C/2`) or
    /// the loop gain reaches 1.
    fn derive(&self, y_star: f64, sweep_star: f64) -> Option<Derived> {
        let ys = Ball::exact(y_star);
        if y_star > 0.5 * lower(self.sqrt_c) {
            return None;
        }
        let (p, q) = self.remainder.coefficients(y_star, sweep_star)?;
        let (p, q) = (Ball::exact(p), Ball::exact(q));
        let one = Ball::exact(1.0);
        let k = &self.k;
        let nu = Ball::exact(self.norms.nu);
        let sqrt_2n = Ball::exact(2.0 * self.n as f64).sqrt();
        let b_g = Ball::exact(self.norms.b_p) * k.g;
        let k_psi =
            nu * (p * self.window * recip(self.sqrt_c)? + ys * recip(self.sqrt_c)? + q * self.window) * recip(sqrt_2n)?
                + q * b_g * recip(k.gap)?;
        let k_0 = q * recip(k.sqrt_2gap)?;
        let k_d = q * recip(k.gap)?;
        let rest = one - k_d;
        let g_d = Ball::exact(self.channel);
        let den = k.margin - g_d * k_psi * recip(rest)?;
        let psi = (k.a * Ball::exact(self.norms.e_p) * recip(k.sqrt_2gap)? + g_d * k_0 * recip(rest)?) * recip(den)?;
        let d = (k_psi * psi + k_0) * recip(rest)?;
        let constant = one + (b_g * psi + d) * recip(k.sqrt_2gap)?;
        let rate = nu * psi * recip(sqrt_2n * self.sqrt_c)?;
        let sweep = self.tau_hi.sqrt() * rate;
        Some(Derived { constant: upper(constant), sweep: upper(sweep), rate_l2: upper(rate) })
    }
}

/// `|c̃_i|`, `A_i = Σ_k |c̃_k||c̃_k − c̃_i|/C`, `B_i = √2 Σ_{k≠i}|c̃_k|/C` and
/// `Σ_{k≠i}|c̃_k − c̃_i|` (N3).
fn agent_constants(centred: &[[Ball; 2]], c: Ball) -> Option<Vec<AgentConstants>> {
    let modulus = |[x, y]: [Ball; 2]| Ball::exact(upper((x * x + y * y).sqrt()));
    let inv_c = recip(c)?;
    let sqrt2 = Ball::exact(2.0).sqrt();
    let sizes: Vec<Ball> = centred.iter().map(|p| modulus(*p)).collect();
    let agents = (0..centred.len())
        .map(|i| {
            let (mut a, mut b, mut spread) = (Ball::exact(0.0), Ball::exact(0.0), Ball::exact(0.0));
            for k in (0..centred.len()).filter(|&k| k != i) {
                let l = modulus([centred[k][0] - centred[i][0], centred[k][1] - centred[i][1]]);
                a = a + sizes[k] * l;
                b = b + sizes[k];
                spread = spread + l;
            }
            AgentConstants { size: sizes[i], a: a * inv_c, b: sqrt2 * b * inv_c, spread }
        })
        .collect();
    Some(agents)
}

/// `G_d ≥ sup_ω ‖D^{1/2} M_d(iω − β)‖`, `M_d = σ₁(E + σ₂ u rᵀ)` (N5): per frequency interval of
/// the certificate (and beyond its last frequency) `|σ₁| ‖D^{1/2}E‖ + |σ₁σ₂| √(uᵀDu) √C`.
fn channel_gain(nominal: &NominalLoop, cert: &LinearisedCertificate, norms: &Norms) -> Option<f64> {
    let sqrt_c = upper(centred_norm(nominal)?.sqrt());
    let bound = |s1_sq: f64, s1: CBall, s2: CBall| {
        let s1_abs = upper(Ball::exact(s1_sq).sqrt());
        let s12 = (s1 * s2).abs_upper().min(upper_bound(s1_abs * s2.abs_upper(), 1));
        upper_bound(s1_abs * norms.e_d + s12 * norms.u_d * sqrt_c, 3)
    };
    let mut worst: f64 = 0.0;
    for w in cert.frequencies.windows(2) {
        let (s1, s2) = nominal.sigmas(segment_disc(cert.beta, w[0], w[1]))?;
        worst = worst.max(bound(sigma1_sq_on_segment(nominal, cert.beta, w[0], w[1]), s1, s2));
    }
    let omega = *cert.frequencies.last()?;
    let (s1, s2) = tail_sigmas(nominal, cert.beta, nominal.bounds(), omega)?;
    worst = worst.max(bound(sigma1_sq_beyond(nominal, cert.beta, omega), s1, s2));
    worst.is_finite().then_some(worst)
}

/// C, enclosed, from `u = Er`: `‖u‖² = 2N C`.
fn centred_norm(nominal: &NominalLoop) -> Option<Ball> {
    let (u, _) = nominal.rank_one();
    let sum = u.iter().fold(Ball::exact(0.0), |s, c| {
        let b = Ball { mid: c.mid.re, rad: c.rad + c.mid.im.abs() };
        s + b * b
    });
    Some(sum * recip(Ball::exact(2.0 * nominal.n() as f64))?)
}

/// P, the orthogonal projection onto the shape subspace (orthogonal to the two translations and
/// the rotation r), enclosed: `P = I − (1/N)(𝟙𝟙ᵀ ⊗ I₂) − r rᵀ/C`, `r_k = i c̃_k`.
fn shape_projection(centred: &[[Ball; 2]]) -> Option<BallMatrix> {
    let n = centred.len();
    let r: Vec<Ball> = centred.iter().flat_map(|[x, y]| [-*y, *x]).collect();
    let inv_c = recip(r.iter().fold(Ball::exact(0.0), |s, v| s + *v * *v))?;
    let inv_n = Ball::exact(1.0).div_exact(n as f64);
    let mut p = BallMatrix::zeros(2 * n, 2 * n);
    for i in 0..2 * n {
        for j in 0..2 * n {
            let mut v = Ball::exact(if i == j { 1.0 } else { 0.0 });
            if i % 2 == j % 2 {
                v = v - inv_n;
            }
            v = v - r[i] * r[j] * inv_c;
            p.mid[(i, j)] = v.mid;
            p.rad[(i, j)] = v.rad;
        }
    }
    Some(p)
}

/// The centred target `c̃_k` as real balls.
fn centred_balls(formation: &Formation) -> Vec<[Ball; 2]> {
    centred_target(formation).iter().map(|[x, y]| [real_ball(*x), real_ball(*y)]).collect()
}

/// D⁻¹, block by block (each block `[[s11, s12], [s12, s22]]` inverted in ball arithmetic).
fn block_inverse(scalings: &[[f64; 3]]) -> Option<BallMatrix> {
    let mut inv = BallMatrix::zeros(2 * scalings.len(), 2 * scalings.len());
    for (p, [s11, s12, s22]) in scalings.iter().enumerate() {
        let (a, b, c) = (Ball::exact(*s11), Ball::exact(*s12), Ball::exact(*s22));
        let r = recip(a * c - b * b)?;
        for (i, j, v) in [(0, 0, c * r), (0, 1, -(b * r)), (1, 0, -(b * r)), (1, 1, a * r)] {
            inv.mid[(2 * p + i, 2 * p + j)] = v.mid;
            inv.rad[(2 * p + i, 2 * p + j)] = v.rad;
        }
    }
    Some(inv)
}

/// A lower bound of `λ_min(D)` over the 2 × 2 blocks.
fn lambda_min_lower(scalings: &[[f64; 3]]) -> Option<f64> {
    let mut least = f64::INFINITY;
    for [s11, s12, s22] in scalings {
        let (a, b, c) = (Ball::exact(*s11), Ball::exact(*s12), Ball::exact(*s22));
        let half = Ball::exact(0.5);
        let diff = (a - c) * half;
        let spread = (diff * diff + b * b).sqrt();
        least = least.min(lower((a + c) * half - spread));
    }
    (least > 0.0).then_some(least)
}

/// An upper bound of `λ_max` of a symmetric positive semi-definite ball matrix, proven by the
/// rigorous Cholesky test of `λI − G ≻ 0`.
fn lambda_max_upper(g: &BallMatrix) -> Option<f64> {
    let g = g.symmetrize();
    let n = g.nrows();
    let estimate = g.mid.clone().symmetric_eigenvalues().max();
    if !estimate.is_finite() {
        return None;
    }
    let scale = g.mid.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE);
    for slack in [1e-9, 1e-6, 1e-3, 1e-1] {
        let lambda = estimate.max(0.0) + slack * scale;
        let shifted = g.sub(&BallMatrix::exact(DMatrix::identity(n, n) * lambda));
        if check_negative_definite(&shifted, false).rigorous {
            return Some(lambda);
        }
    }
    None
}

fn real_matrix(m: &CBallMatrix) -> BallMatrix {
    BallMatrix {
        mid: DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m.get(i, j).mid.re),
        rad: DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| {
            let e = m.get(i, j);
            upper_bound(e.rad + e.mid.im.abs(), 1)
        }),
    }
}

fn real_ball(c: CBall) -> Ball {
    Ball { mid: c.mid.re, rad: upper_bound(c.rad + c.mid.im.abs(), 1) }
}

fn recip(b: Ball) -> Option<Ball> {
    (lower(b) > 0.0).then(|| reciprocal_real(b)).flatten()
}

fn upper(b: Ball) -> f64 {
    upper_bound(b.mid + b.rad, 1)
}

fn lower(b: Ball) -> f64 {
    let v = b.mid - b.rad;
    v - v.abs() * f64::EPSILON - f64::MIN_POSITIVE
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::theorem_l::{certify, CertifyOptions};
    use nalgebra::Complex;

    /// (N5): `‖D^{1/2} M_d(iω − β)‖`, sampled in floating point on a fine grid (and at large ω),
    /// stays below G_d; and G_d is not vacuous (the sampled supremum is at least a tenth of it).
    #[test]
    fn remainder_channel_gain_bounds_the_sampled_gain() {
        let f = Formation::circle(4, 6.0).unwrap();
        let bounds = DelayBounds::new(0.0, 28.0).unwrap();
        let cert = certify(&f, 5e-3, 0.01, bounds, CertifyOptions::DEFAULT).unwrap();
        let g_d = local_region(&cert, LocalOptions::DEFAULT).unwrap().channel_gain;
        let nominal = NominalLoop::new(&f, 5e-3, bounds);
        let d = scaling_matrix(&cert.scalings).unwrap().mid;
        let eig = d.clone().symmetric_eigen();
        let half =
            &eig.eigenvectors * DMatrix::from_diagonal(&eig.eigenvalues.map(f64::sqrt)) * eig.eigenvectors.transpose();
        let e = nominal.difference().mid().map(|z| z.re);
        let (u, _) = nominal.rank_one();
        let u: Vec<f64> = u.iter().map(|z| z.mid.re).collect();
        let r: Vec<f64> = centred_balls(&f).iter().flat_map(|[x, y]| [-y.mid, x.mid]).collect();
        let mut sampled: f64 = 0.0;
        for k in 0..4000 {
            let w = 1e-5 * 1e7f64.powf(k as f64 / 3999.0);
            let (s1, s2) = nominal.sigmas(CBall::exact(Complex::new(-0.01, w))).unwrap();
            let (s1, s2) = (s1.mid, s2.mid);
            let md = DMatrix::from_fn(e.nrows(), e.ncols(), |i, j| s1 * (e[(i, j)] + s2 * u[i] * r[j]));
            let scaled = half.map(|x| Complex::new(x, 0.0)) * md;
            sampled = sampled.max(scaled.singular_values().max());
        }
        assert!(sampled <= g_d, "sampled {sampled} above G_d = {g_d}");
        assert!(sampled >= 0.1 * g_d, "G_d = {g_d} is vacuous against the sampled {sampled}");
    }
}
