//! Theorem N (docs/theorem-local.md): Theorem L's certificate extended to the real closed loop,
//! checked against the delayed simulator of (1) + (6)–(8).

use pfc_analysis::linear::local::{local_region, LocalOptions, LocalRegion};
use pfc_analysis::linear::theorem_l::{certify, check, CertifyOptions, LinearisedCertificate};
use pfc_models::metrics::error_norm_sq;
use pfc_models::{
    simulate_pattern, Controller, DelayBounds, DelayPattern, Formation, Frames, InitialHistory, PerpConvention,
    SimOptions, System, Vec2,
};

const GAIN: f64 = 5e-3;
const BETA: f64 = 0.01;

fn certificate(delta: f64) -> (Formation, LinearisedCertificate) {
    let f = Formation::circle(4, 6.0).unwrap();
    let cert = certify(&f, GAIN, BETA, DelayBounds::new(0.0, delta).unwrap(), CertifyOptions::DEFAULT)
        .expect("Theorem L certifies this interval");
    (f, cert)
}

/// A start at rest whose shape error `‖y(0)‖ = √(J(0)/(2N))` is `size` (m): the target
/// stretched along x, turned by 0.3 rad and moved (J does not see either).
fn start(f: &Formation, size: f64) -> Vec<Vec2> {
    let stretched = |s: f64| -> Vec<Vec2> { f.points().iter().map(|c| Vec2::new(c.x * (1.0 + s), c.y)).collect() };
    let y_of = |s: f64| (error_norm_sq(&stretched(s), f) / (2.0 * f.n() as f64)).sqrt();
    let s = size / y_of(1.0) * 1.0;
    let mut s = s.min(0.5);
    for _ in 0..60 {
        s *= size / y_of(s);
    }
    let (sin, cos) = 0.3f64.sin_cos();
    stretched(s).iter().map(|p| Vec2::new(cos * p.x - sin * p.y + 2.0, sin * p.x + cos * p.y - 1.0)).collect()
}

/// `J(t) e^{2βt}/J(0)` at every 8th step of a run from `initial` with one constant delay per pair
/// at alternating ends of the interval (the worst family found for Theorem L's intervals).
fn envelope(
    f: &Formation,
    cert: &LinearisedCertificate,
    initial: Vec<Vec2>,
    beta: f64,
    duration: f64,
) -> Vec<(f64, f64)> {
    let bounds = DelayBounds::new(cert.tau_lo, cert.tau_hi).unwrap();
    let system = System {
        initial,
        frames: Frames::seeded(4, 3),
        controller: Controller::new(cert.gain, 1.0, PerpConvention::Corrected, bounds).unwrap(),
        history: InitialHistory::AtRest,
        duration,
        dt: 0.25,
        formation: f.clone(),
    };
    let taus = (0..12).map(|a| if a % 2 == 0 { bounds.lo() } else { bounds.hi() }).collect();
    let tr = simulate_pattern(&system, &DelayPattern::PerPair { taus }, bounds, SimOptions::default()).unwrap();
    let j0 = error_norm_sq(&tr.positions(0), f);
    (0..tr.steps())
        .step_by(8)
        .map(|k| (tr.time(k), error_norm_sq(&tr.positions(k), f) * (2.0 * beta * tr.time(k)).exp() / j0))
        .collect()
}

fn region(cert: &LinearisedCertificate) -> LocalRegion {
    local_region(cert, LocalOptions::DEFAULT).expect("a region")
}

/// At Theorem L's certificates on [0, 14] and [0, 28] s the bootstrap closes: r* > 0, c′ between
/// the linear constant and (1 + ε) times it, c_L (TL9′) no larger than the check's constant,
/// J* = 2N r*², and the settling time ln(c′)/β.
#[test]
fn theorem_n_gives_a_region_at_theorem_l_certificates_with_c_prime_just_above_the_linear_constant() {
    for delta in [14.0, 28.0] {
        let (_, cert) = certificate(delta);
        let r = region(&cert);
        assert!(r.radius > 0.0 && r.radius.is_finite(), "{r:?}");
        assert!(r.constant >= r.linear_constant && r.constant <= 1.25 * r.linear_constant * (1.0 + 1e-12), "{r:?}");
        assert!(r.linear_constant <= check(&cert).constant.unwrap() * (1.0 + 1e-12));
        assert!((r.cost_radius - 8.0 * r.radius * r.radius).abs() <= 1e-9 * r.cost_radius);
        assert!((r.settling_time - r.constant.ln() / BETA).abs() <= 1e-6 * r.settling_time);
        assert!(r.relative_radius > 0.0 && r.relative_radius < 0.5);
    }
}

/// ε trades constant for region: a larger ε gives a larger c′ bound; planted errors (θ ≥ 1, a
/// raised β the certificate was not made for) fail.
#[test]
fn theorem_n_refuses_what_theorem_l_refuses() {
    let (_, cert) = certificate(28.0);
    let mut raised = cert.clone();
    raised.beta = 0.02;
    assert!(local_region(&raised, LocalOptions::DEFAULT).is_err());
    let mut widened = cert.clone();
    widened.tau_hi = 80.0;
    assert!(local_region(&widened, LocalOptions::DEFAULT).is_err());
    assert!(local_region(&cert, LocalOptions { inflation: 0.0 }).is_err());
    let wide = local_region(&cert, LocalOptions { inflation: 1.0 }).unwrap();
    assert!(wide.constant > region(&cert).constant);
}

/// The real loop from a start at rest on the region's edge (‖y(0)‖ = r*) with per-pair constant
/// delays at alternating ends stays below `J(t) ≤ c′² e^{−2βt} J(0)` for 1500 s, and decays
/// faster than β; the same envelope judged at a raised β (3β) leaves the bound — the check can fail.
#[test]
fn the_real_loop_from_the_region_edge_stays_below_the_theorem_n_bound() {
    let (f, cert) = certificate(28.0);
    let r = region(&cert);
    let env = envelope(&f, &cert, start(&f, r.radius), BETA, 1500.0);
    let worst = env.iter().map(|e| e.1).fold(0.0, f64::max);
    assert!(worst <= r.j_constant, "J e^(2βt)/J(0) reached {worst} > c′² = {}", r.j_constant);
    let late = env.last().unwrap().1;
    assert!(late < 1.0, "no decay at rate β: {late}");
    let raised = envelope(&f, &cert, start(&f, r.radius), 3.0 * BETA, 1500.0);
    let worst_raised = raised.iter().map(|e| e.1).fold(0.0, f64::max);
    assert!(worst_raised > r.j_constant, "a raised β was not caught: {worst_raised}");
}

/// Far outside the region the theorem says nothing; the run there is shown only to document
/// how conservative r* is: from 100 r* the envelope still holds (no claim is made of it).
#[test]
fn the_region_is_conservative_a_start_far_outside_still_decays() {
    let (f, cert) = certificate(28.0);
    let r = region(&cert);
    let env = envelope(&f, &cert, start(&f, 100.0 * r.radius), BETA, 600.0);
    let worst = env.iter().map(|e| e.1).fold(0.0, f64::max);
    assert!(worst.is_finite() && worst < r.j_constant, "{worst}");
}

/// (N2)–(N3) on simulated trajectories of the real loop: the remainder
/// `d = ẋ − (the linearised loop (L3) at x)` in the co-rotating coordinates x of (N1) is bounded
/// by `p Θ(t) + q Y(t) + Y*|θ̇(t)|` with the sups of the run as Y*, Θ*, and is second order:
/// doubling the start roughly quadruples it.
#[test]
fn the_remainder_of_the_nonlinear_loop_is_second_order() {
    use pfc_analysis::linear::local::Remainder;
    let f = Formation::circle(4, 6.0).unwrap();
    let (lo, hi) = (0.0, 28.0);
    let bounds = DelayBounds::new(lo, hi).unwrap();
    let taus: Vec<f64> = (0..12).map(|a| lo + (hi - lo) * ((a * 5) % 12) as f64 / 11.0).collect();
    let remainder = Remainder::new(&f, GAIN).unwrap();
    let mut largest = Vec::new();
    for size in [0.15, 0.3] {
        let dt = 0.05;
        let system = System {
            initial: start(&f, size),
            frames: Frames::seeded(4, 3),
            controller: Controller::new(GAIN, 1.0, PerpConvention::Corrected, bounds).unwrap(),
            history: InitialHistory::AtRest,
            duration: 200.0,
            dt,
            formation: f.clone(),
        };
        let tr =
            simulate_pattern(&system, &DelayPattern::PerPair { taus: taus.clone() }, bounds, SimOptions::default())
                .unwrap();
        let co = CoRotating::new(&f, &tr);
        let steps: Vec<usize> = (0..tr.steps() - 1).step_by(20).collect();
        let y_star = steps.iter().map(|&k| co.y_norm(tr.time(k))).fold(0.0, f64::max);
        let sweep = |t: f64| co.sweep(t - hi, t);
        let sweep_star = steps.iter().map(|&k| sweep(tr.time(k))).fold(0.0, f64::max);
        let (p, q) = remainder.coefficients(y_star, sweep_star).unwrap();
        let mut worst: f64 = 0.0;
        for &k in steps.iter().filter(|&&k| tr.time(k) > 1.0) {
            let t = tr.time(k);
            let d = co.remainder(t, dt, &taus, lo, hi);
            let window_y = (0..=20).map(|j| co.y_norm(t - hi * j as f64 / 20.0)).fold(0.0, f64::max);
            let bound = p * sweep(t) + q * window_y + y_star * co.turn_rate(t, dt).abs();
            assert!(d <= bound * 1.05 + 1e-7, "t = {t}: ‖d‖ = {d} above the bound {bound}");
            worst = worst.max(d);
        }
        largest.push(worst);
    }
    let ratio = largest[1] / largest[0];
    assert!((3.0..5.0).contains(&ratio), "doubling the start multiplied ‖d‖ by {ratio}: not second order");
}

/// The co-rotating coordinates of (N1) along a simulated run: θ the best angle of the current
/// positions (unwrapped), `y = e^{−iθ}z − c̃`, `x = y + (θ − θ₀) r`.
struct CoRotating<'a> {
    f: &'a Formation,
    tr: &'a pfc_models::Trajectory,
    centred: Vec<Vec2>,
    theta0: f64,
}

impl<'a> CoRotating<'a> {
    fn new(f: &'a Formation, tr: &'a pfc_models::Trajectory) -> Self {
        let mean: Vec2 = f.points().iter().sum::<Vec2>() / f.n() as f64;
        let centred = f.points().iter().map(|c| c - mean).collect();
        let mut s = Self { f, tr, centred, theta0: 0.0 };
        s.theta0 = s.theta(0.0);
        s
    }

    fn positions(&self, t: f64) -> Vec<Vec2> {
        (0..self.f.n()).map(|i| self.tr.position_at(i, t.max(-1.0).min(self.tr.time(self.tr.steps() - 1)))).collect()
    }

    /// θ near θ₀ (the runs turn by far less than π).
    fn theta(&self, t: f64) -> f64 {
        let q = self.positions(t);
        let mean: Vec2 = q.iter().sum::<Vec2>() / q.len() as f64;
        let (mut x, mut y) = (0.0, 0.0);
        for (z, c) in q.iter().zip(&self.centred) {
            let z = z - mean;
            x += z.dot(c);
            y += c.x * z.y - c.y * z.x;
        }
        y.atan2(x)
    }

    fn x(&self, t: f64) -> Vec<Vec2> {
        let q = self.positions(t);
        let mean: Vec2 = q.iter().sum::<Vec2>() / q.len() as f64;
        let th = self.theta(t);
        let (s, c) = (-th).sin_cos();
        q.iter()
            .zip(&self.centred)
            .map(|(p, ct)| {
                let z = p - mean;
                let y = Vec2::new(c * z.x - s * z.y, s * z.x + c * z.y) - ct;
                y + Vec2::new(-ct.y, ct.x) * (th - self.theta0)
            })
            .collect()
    }

    fn y_norm(&self, t: f64) -> f64 {
        let th = self.theta(t) - self.theta0;
        self.x(t)
            .iter()
            .zip(&self.centred)
            .map(|(x, c)| (x - Vec2::new(-c.y, c.x) * th).norm_squared())
            .sum::<f64>()
            .sqrt()
    }

    fn turn_rate(&self, t: f64, dt: f64) -> f64 {
        (self.theta(t + dt) - self.theta(t)) / dt
    }

    /// `∫_a^b |θ̇|`, by the run's steps.
    fn sweep(&self, a: f64, b: f64) -> f64 {
        let dt = self.tr.dt();
        let n = ((b - a.max(0.0)) / dt).ceil().max(0.0) as usize;
        (0..n)
            .map(|j| (self.theta(a.max(0.0) + (j + 1) as f64 * dt) - self.theta(a.max(0.0) + j as f64 * dt)).abs())
            .sum()
    }

    /// `‖d(t)‖`: the forward difference of x (exact for the zero-order hold up to the change of
    /// coordinates) minus (L3) at x, centred.
    fn remainder(&self, t: f64, dt: f64, taus: &[f64], lo: f64, hi: f64) -> f64 {
        let n = self.f.n();
        let c: f64 = self.centred.iter().map(|v| v.norm_squared()).sum();
        let r: Vec<Vec2> = self.centred.iter().map(|v| Vec2::new(-v.y, v.x)).collect();
        let (now, next) = (self.x(t), self.x(t + dt));
        let mid = |i: usize| (self.x(t - lo)[i] + self.x(t - hi)[i]) * 0.5;
        let mut d: Vec<Vec2> = (0..n)
            .map(|i| {
                let mut rhs = (mid(i) - now[i]) * n as f64;
                for k in (0..n).filter(|&k| k != i) {
                    let tau = taus[pfc_analysis::linear::pair_index(n, k, i)];
                    let past = self.x(t - tau);
                    let rel = past[k] - past[i];
                    rhs += rel + r[i] * (n as f64 / c * r[k].dot(&rel));
                }
                (next[i] - now[i]) / dt - rhs * GAIN
            })
            .collect();
        let mean: Vec2 = d.iter().sum::<Vec2>() / n as f64;
        d.iter_mut().for_each(|v| *v -= mean);
        d.iter().map(|v| v.norm_squared()).sum::<f64>().sqrt()
    }
}
