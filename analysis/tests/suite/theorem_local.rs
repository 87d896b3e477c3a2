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
