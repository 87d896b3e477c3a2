//! The searches on synthetic oracles: no solver needed.

use super::*;
use crate::lmi::decision::{Feasibility, NotProvenReason};
use crate::rigorous::check::Check;

const BETA: f64 = 0.01;
const N: usize = 4;

/// A synthetic δ_max(K) = D(κ − 1)/κ², κ = KN/β, maximal (D/4) at κ = 2, zero at κ ≤ 1.
fn truth(k: f64, d: f64) -> f64 {
    let kappa = k * N as f64 / BETA;
    if kappa <= 1.0 {
        0.0
    } else {
        d * (kappa - 1.0) / (kappa * kappa)
    }
}

/// A synthetic outcome: the searches never read the certificate, so the feasible side
/// carries a placeholder one and a passing check.
fn synthetic_outcome(feasible: bool) -> Feasibility {
    if feasible {
        Feasibility::ProvenFeasible {
            certificate: Certificate {
                theorem: crate::lmi::theorem::Theorem::Paper,
                tau_lo: 0.0,
                tau_hi: 1.0,
                n: 2,
                k: 1.0,
                beta: 0.0,
                delta: 1.0,
                h: 1.0,
                points: vec![[0.0, 0.0], [1.0, 0.0]],
                multipliers: crate::lmi::certificate::Multipliers {
                    mu: 1.0,
                    mus: vec![1.0],
                    s: vec![[[1.0, 0.0], [0.0, 1.0]]; 2],
                    s_lambda: vec![],
                },
            },
            check: Check { margin: None, needed: None, rigorous: true },
        }
    } else {
        Feasibility::NotProven { why: NotProvenReason::NoSolution }
    }
}

/// An oracle feasible exactly below `truth`, with a margin linear in δ (curved in K).
fn oracle(d: f64) -> impl FnMut(f64, f64) -> Result<Decision> {
    move |k, delta| {
        let t = truth(k, d);
        let margin = if t > 0.0 { 0.1 * (t - delta) / t } else { -1.0 };
        Ok(Decision {
            outcome: synthetic_outcome(delta < t),
            solver_margin: margin,
            status: "synthetic".into(),
            iterations: 0,
        })
    }
}

fn run<T>(d: f64, f: impl FnOnce(&mut Session) -> Result<T>) -> (T, Vec<Progress>) {
    let mut o = oracle(d);
    let mut log = Vec::new();
    let mut progress = |p: Progress| log.push(p);
    let mut session = Session::new(&mut o, &mut progress);
    let out = f(&mut session).unwrap();
    (out, log)
}

#[test]
fn algorithm1_printed_ends_within_twice_eps_below_delta_max() {
    let k = 2.0 * BETA / N as f64;
    let t = truth(k, 320.0); // 80 s
    let (r, log) = run(320.0, |s| algorithm1_printed(s, k, &PrintedParameters::default()));
    assert_eq!(r.stop, Stop::Converged);
    assert!(r.delta_max < t && r.delta_max > t * (1.0 - 0.02), "{} vs {t}", r.delta_max);
    assert_eq!(r.solves, log.len());
    // 1 s steps up to 80 s, then halvings: about 80 solves
    assert!(r.solves > 80 && r.solves < 100, "{}", r.solves);
}

/// A property of the printed Algorithm 1 with Δδ = 1 s and εδ = 1 %: once δ ≥ 100 s a
/// feasible 1-s step passes the stopping test, so it never returns more than ~100 s.
#[test]
fn algorithm1_printed_saturates_near_one_hundred_seconds() {
    let k = 2.0 * BETA / N as f64;
    assert!(truth(k, 2000.0) > 400.0);
    let (r, _) = run(2000.0, |s| algorithm1_printed(s, k, &PrintedParameters::default()));
    assert!(r.delta_max >= 99.0 && r.delta_max <= 101.0, "{}", r.delta_max);
}

#[test]
fn algorithm1_printed_with_an_infeasible_start_returns_zero() {
    let (r, log) = run(320.0, |s| algorithm1_printed(s, 0.5 * BETA / N as f64, &PrintedParameters::default()));
    assert_eq!((r.delta_max, r.stop, log.len()), (0.0, Stop::StartNotProven, 1));
}

#[test]
fn printed_and_fast_gain_searches_agree_and_fast_needs_far_fewer_solves() {
    let (printed, _) = run(320.0, |s| algorithm2_printed(s, N, BETA, &PrintedParameters::default()));
    let (fast, _) = run(320.0, |s| algorithm2_fast(s, N, BETA, &FastParameters::default()));
    let k_opt = 2.0 * BETA / N as f64;
    // Algorithm 1's quantised δ ties near the optimum: the printed K loop never stops
    assert_eq!(printed.stop, Stop::IterationLimit);
    assert_eq!(printed.iterations, 25);
    assert_eq!(fast.stop, Stop::Converged);
    assert!((printed.k / k_opt - 1.0).abs() < 0.1, "printed K = {}", printed.k);
    assert!((fast.k / k_opt - 1.0).abs() < 0.01, "fast K = {}", fast.k);
    let best = truth(k_opt, 320.0);
    assert!(fast.delta.delta_max > best * 0.99 && fast.delta.delta_max <= best);
    assert!(printed.delta.delta_max > best * 0.97 && printed.delta.delta_max <= best);
    assert!(fast.solves * 10 < printed.solves, "fast {} vs printed {}", fast.solves, printed.solves);
}

#[test]
fn fast_delay_search_brackets_delta_max_tightly() {
    let k = 1.5 * BETA / N as f64;
    let t = truth(k, 320.0);
    for guess in [1.0, t * 0.9, t * 1.2, 1e4] {
        let g = DelayGuess { delta: guess, model: None };
        let (r, _) = run(320.0, |s| max_delay_fast(s, k, g, &FastParameters::default()));
        let hi = r.upper_end.as_ref().unwrap().delta;
        assert!(r.delta_max < t && t <= hi && hi <= r.delta_max * 1.01, "guess {guess}: {r:?}");
        assert!(r.solves <= 14, "guess {guess}: {} solves", r.solves);
    }
    let g = DelayGuess { delta: t * 0.9, model: None };
    let (near, _) = run(320.0, |s| max_delay_fast(s, k, g, &FastParameters::default()));
    assert!(near.solves <= 5, "{}", near.solves);
    // the margin's elasticity δ·dt*/dδ at the crossing is −0.1, without a kink: from a
    // probe near the crossing the prediction lands just beyond it, one more closes it
    let g = DelayGuess { delta: t * 0.97, model: Some(MarginModel { elasticity: -0.1, kink: 1.0 }) };
    let (predicted, _) = run(320.0, |s| max_delay_fast(s, k, g, &FastParameters::default()));
    assert!(predicted.solves <= 3, "{}", predicted.solves);
}

/// Infeasible solves that return no primal point (margin −∞) still bracket δ_max.
#[test]
fn fast_delay_search_survives_solves_without_a_margin() {
    let k = 2.0 * BETA / N as f64;
    let t = truth(k, 320.0);
    let mut inner = oracle(320.0);
    let mut o = |k: f64, delta: f64| {
        let d = inner(k, delta)?;
        Ok(if d.is_proven_feasible() { d } else { Decision { solver_margin: f64::NEG_INFINITY, ..d } })
    };
    let mut progress = |_: Progress| {};
    let mut s = Session::new(&mut o, &mut progress);
    let r = max_delay_fast(&mut s, k, DelayGuess { delta: 10.0, model: None }, &FastParameters::default()).unwrap();
    let hi = r.upper_end.as_ref().unwrap().delta;
    assert!(r.delta_max < t && t <= hi && hi <= r.delta_max * 1.01, "{r:?}");
}

#[test]
fn fast_delay_search_with_nothing_feasible_returns_zero() {
    let g = DelayGuess { delta: 10.0, model: None };
    let (r, _) = run(320.0, |s| max_delay_fast(s, 0.9 * BETA / N as f64, g, &FastParameters::default()));
    assert_eq!((r.delta_max, r.stop), (0.0, Stop::StartNotProven));
}

#[test]
fn algorithms_parse_from_their_names() {
    assert_eq!("printed".parse::<Algorithm>(), Ok(Algorithm::Printed));
    assert_eq!("fast".parse::<Algorithm>(), Ok(Algorithm::Fast));
    assert!("quick".parse::<Algorithm>().unwrap_err().to_string().contains("printed or fast"));
}

#[test]
fn bad_search_parameters_are_errors() {
    let p = PrintedParameters { gamma_delta: 1.0, ..Default::default() };
    assert!(p.validate().unwrap_err().to_string().contains("gamma_delta"));
    let p = PrintedParameters { p_max_gain: 0, ..Default::default() };
    assert!(p.validate().unwrap_err().to_string().contains("p_max_gain"));
    let f = FastParameters { delta_tolerance: 0.0, ..Default::default() };
    assert!(f.validate().is_err());
    let mut o = oracle(1.0);
    let mut progress = |_: Progress| {};
    let mut s = Session::new(&mut o, &mut progress);
    assert!(algorithm2_fast(&mut s, N, 0.0, &FastParameters::default()).unwrap_err().to_string().contains("beta"));
    let g = DelayGuess { delta: f64::NAN, model: None };
    assert!(max_delay_fast(&mut s, 1.0, g, &FastParameters::default()).is_err());
}
