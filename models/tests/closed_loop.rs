//! The simulator against what can be derived by hand.

use pfc_models::controller::alpha_double_sum;
use pfc_models::initial::paper_random;
use pfc_models::metrics::{cost, error_norm_sq};
use pfc_models::*;

fn system(f: Formation, k: f64, gamma: f64, bounds: DelayBounds, duration: f64, dt: f64) -> System {
    let n = f.n();
    System {
        initial: paper_random(n, 15.0, 11).unwrap(),
        frames: Frames::seeded(n, 5),
        controller: Controller::new(k, gamma, PerpConvention::Corrected, bounds).unwrap(),
        history: InitialHistory::AtRest,
        formation: f,
        duration,
        dt,
    }
}

fn run(sys: &System, pattern: &DelayPattern, bounds: DelayBounds) -> Trajectory {
    simulate_pattern(sys, pattern, bounds, SimOptions::default()).unwrap()
}

/// The paper's plotted cost `J = Σ_i J_i(α_i)` with each agent's own α (turned to global).
fn paper_cost(sys: &System, tr: &Trajectory, k: usize) -> f64 {
    let q = tr.positions(k);
    let kk = k.min(tr.steps() - 1);
    (0..tr.n()).map(|i| cost(&q, &sys.formation, tr.alpha(kk, i) + sys.frames.angles()[i])).sum()
}

fn max_position_gap(a: &Trajectory, b: &Trajectory) -> f64 {
    (0..=a.steps().min(b.steps()))
        .flat_map(|k| (0..a.n()).map(move |i| (k, i)))
        .map(|(k, i)| (a.q(k, i) - b.q(k, i)).norm())
        .fold(0.0, f64::max)
}

#[test]
fn zero_delays_corrected_convention_decays_as_exp_minus_2nkt() {
    let (n, k) = (4, 5e-3);
    let b = DelayBounds::new(0.0, 0.0).unwrap();
    let mut errors = Vec::new();
    for dt in [0.1, 0.05] {
        let sys = system(Formation::circle(n, 6.0).unwrap(), k, 1.0, b, 200.0, dt);
        let tr = run(&sys, &DelayPattern::Constant { tau: 0.0 }, b);
        let j0 = paper_cost(&sys, &tr, 0);
        let worst = (0..tr.steps())
            .step_by(50)
            .map(|s| (paper_cost(&sys, &tr, s) / j0 - (-2.0 * n as f64 * k * tr.time(s)).exp()).abs())
            .fold(0.0, f64::max);
        errors.push(worst);
    }
    assert!(errors[0] < 2e-3, "J/J0 off the closed form by {}", errors[0]);
    let ratio = errors[0] / errors[1];
    assert!((1.8..2.2).contains(&ratio), "error should halve with dt (first order), ratio {ratio}");
}

#[test]
fn zero_delays_printed_convention_misses_the_closed_form() {
    let (n, k) = (4, 5e-3);
    let b = DelayBounds::new(0.0, 0.0).unwrap();
    let mut sys = system(Formation::circle(n, 6.0).unwrap(), k, 1.0, b, 300.0, 0.05);
    sys.controller = Controller::new(k, 1.0, PerpConvention::Printed, b).unwrap();
    let tr = run(&sys, &DelayPattern::Constant { tau: 0.0 }, b);
    let q_end = tr.positions(tr.steps());
    let ratio = error_norm_sq(&q_end, &sys.formation) / error_norm_sq(&tr.positions(0), &sys.formation);
    let closed = (-2.0 * n as f64 * k * 300.0).exp();
    // The corrected sign reaches `closed` (6e-6); the printed one does not even shrink the error by 10×.
    assert!(ratio > 0.1, "printed c⊥ with local frames should not reach the formation: {ratio} vs {closed}");
}

#[test]
fn equal_constant_delays_with_predictor_reproduce_the_delay_free_run() {
    let tau = 37.3;
    let b = DelayBounds::new(tau, tau).unwrap();
    let f = Formation::twelve();
    let free_b = DelayBounds::new(0.0, 0.0).unwrap();
    let free = run(&system(f.clone(), 1.7e-3, 1.0, free_b, 150.0, 0.05), &DelayPattern::Constant { tau: 0.0 }, free_b);
    let delayed = run(&system(f, 1.7e-3, 1.0, b, 150.0, 0.05), &DelayPattern::Constant { tau }, b);
    let gap = max_position_gap(&free, &delayed);
    assert!(gap < 1e-9, "predictor with equal delays differs from the delay-free loop by {gap} m");
}

/// ġ = −a g(t − τ), g = 1 on [−τ, 0], by Euler with a fine step (an independent route).
fn scalar_dde(a: f64, tau: f64, t_end: f64, h: f64) -> Vec<f64> {
    let lag = (tau / h).round() as usize;
    let steps = (t_end / h).round() as usize;
    let mut g = vec![1.0; steps + 1];
    for s in 0..steps {
        let past = if s >= lag { g[s - lag] } else { 1.0 };
        g[s + 1] = g[s] - h * a * past;
    }
    g
}

#[test]
fn no_predictor_equal_delay_obeys_the_scalar_delay_equation_and_its_pi_over_2_limit() {
    let (n, k) = (4, 5e-3);
    let a = n as f64 * k;
    for (nk_tau, should_decay) in [(1.45, true), (1.70, false)] {
        let tau = nk_tau / a;
        let b = DelayBounds::new(tau, tau).unwrap();
        let sys = system(Formation::circle(n, 6.0).unwrap(), k, 0.0, b, 12.0 * tau, 0.01);
        let tr = run(&sys, &DelayPattern::Constant { tau }, b);
        let g = scalar_dde(a, tau, 4.0 * tau, 0.001);
        let e0 = error_norm_sq(&tr.positions(0), &sys.formation).sqrt();
        let e = |s: usize| error_norm_sq(&tr.positions(s), &sys.formation).sqrt() / e0;
        for s in (0..g.len() / 10).step_by(500) {
            let reference = g[s * 10].abs();
            assert!((e(s) - reference).abs() < 5e-3, "NKτ = {nk_tau}, t = {}: {} vs {reference}", tr.time(s), e(s));
        }
        let third = tr.steps() / 3;
        let peak = |from: usize, to: usize| (from..to).step_by(10).map(e).fold(0.0, f64::max);
        let (middle, last) = (peak(third, 2 * third), peak(2 * third, 3 * third));
        assert_eq!(last < middle, should_decay, "NKτ = {nk_tau}: peaks {middle} then {last}");
    }
}

#[test]
fn halving_dt_changes_the_result_at_first_order() {
    let b = DelayBounds::new(60.0, 90.0).unwrap();
    let pattern = DelayPattern::Random { seed: 4, dwell: 3.0 };
    let end: Vec<Vec<Vec2>> = [0.04, 0.02, 0.01]
        .iter()
        .map(|dt| {
            let tr = run(&system(Formation::twelve(), 1.7e-3, 1.0, b, 120.0, *dt), &pattern, b);
            tr.positions(tr.steps())
        })
        .collect();
    let gap = |x: &[Vec2], y: &[Vec2]| x.iter().zip(y).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max);
    let ratio = gap(&end[0], &end[1]) / gap(&end[1], &end[2]);
    assert!((1.6..2.5).contains(&ratio), "successive dt halvings should halve the change, ratio {ratio}");
}

#[test]
fn local_frames_do_not_change_global_trajectories() {
    let b = DelayBounds::new(60.0, 90.0).unwrap();
    let pattern = DelayPattern::Random { seed: 8, dwell: 1.0 };
    let mut sys = system(Formation::twelve(), 1.7e-3, 1.0, b, 100.0, 0.05);
    let turned = run(&sys, &pattern, b);
    sys.frames = Frames::identity(12);
    let aligned = run(&sys, &pattern, b);
    let gap = max_position_gap(&turned, &aligned);
    assert!(gap < 1e-9, "frames changed the global trajectory by {gap} m");
}

#[test]
fn permuting_agent_labels_permutes_the_trajectories() {
    let n = 5;
    let b = DelayBounds::new(1.0, 9.0).unwrap();
    let f = Formation::from_points((0..n).map(|k| Vec2::new(k as f64, (k * k) as f64 * 0.3)).collect()).unwrap();
    let sys = system(f.clone(), 2e-2, 1.0, b, 40.0, 0.01);
    let order = PairOrder::new(n);
    let taus: Vec<f64> = (0..order.len()).map(|a| 1.0 + 8.0 * ((a * 7 % 11) as f64 / 10.0)).collect();
    let base = run(&sys, &DelayPattern::PerPair { taus: taus.clone() }, b);

    let perm = [3, 0, 4, 1, 2]; // new label p ↦ old label perm[p]
    let pf = Formation::from_points(perm.iter().map(|&o| f.points()[o]).collect()).unwrap();
    let mut psys = system(pf, 2e-2, 1.0, b, 40.0, 0.01);
    psys.initial = perm.iter().map(|&o| sys.initial[o]).collect();
    psys.frames = Frames::given(perm.iter().map(|&o| sys.frames.angles()[o]).collect()).unwrap();
    let ptaus = (0..order.len())
        .map(|a| {
            let (j, i) = order.pair(a);
            taus[order.index(perm[j], perm[i])]
        })
        .collect();
    let permuted = run(&psys, &DelayPattern::PerPair { taus: ptaus }, b);
    for k in (0..=base.steps()).step_by(97) {
        for (p, &o) in perm.iter().enumerate() {
            assert!((permuted.q(k, p) - base.q(k, o)).norm() < 1e-10);
        }
    }
}

#[test]
fn factored_alpha_equals_the_printed_double_sum_of_8() {
    let b = DelayBounds::new(2.0, 6.0).unwrap();
    let sys = system(Formation::circle(6, 6.0).unwrap(), 1e-2, 1.0, b, 20.0, 0.01);
    let pattern = DelayPattern::Random { seed: 1, dwell: 0.37 };
    let tr = simulate_pattern(&sys, &pattern, b, SimOptions { record_delays: true }).unwrap();
    let order = PairOrder::new(6);
    for step in (0..tr.steps()).step_by(131) {
        let t = tr.time(step);
        for i in 0..6 {
            let m: Vec<Vec2> = (0..6)
                .map(|k| {
                    if k == i {
                        return Vec2::zeros();
                    }
                    let s = t - tr.tau(step, order.index(k, i)).unwrap();
                    sys.frames.to_local(i, tr.position_at(k, s) - tr.position_at(i, s))
                })
                .collect();
            let reference = alpha_double_sum(&m, &sys.formation, PerpConvention::Corrected);
            assert!((reference - tr.alpha(step, i)).abs() < 1e-12, "step {step}, agent {i}");
        }
    }
}

#[test]
fn same_seed_gives_bit_identical_runs() {
    let b = DelayBounds::new(60.0, 90.0).unwrap();
    let pattern = DelayPattern::Random { seed: 8, dwell: 1.0 };
    let sys = system(Formation::twelve(), 1.7e-3, 1.0, b, 30.0, 0.05);
    let (x, y) = (run(&sys, &pattern, b), run(&sys, &pattern, b));
    let bits = |t: &Trajectory| (0..=t.steps()).map(|k| t.q(k, 3).x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&x), bits(&y));
}

#[test]
fn bad_systems_are_errors_not_panics() {
    let b = DelayBounds::new(1.0, 2.0).unwrap();
    let mut sys = system(Formation::circle(3, 1.0).unwrap(), 1e-2, 1.0, b, 10.0, 0.01);
    sys.dt = 0.0;
    assert!(simulate_pattern(&sys, &DelayPattern::Constant { tau: 1.5 }, b, SimOptions::default()).is_err());
    sys.dt = 0.01;
    sys.initial[1].x = f64::NAN;
    assert!(simulate_pattern(&sys, &DelayPattern::Constant { tau: 1.5 }, b, SimOptions::default()).is_err());
    sys.initial[1].x = 0.0;
    sys.initial.pop();
    assert!(simulate_pattern(&sys, &DelayPattern::Constant { tau: 1.5 }, b, SimOptions::default()).is_err());
}

#[test]
fn the_step_schedule_gives_exactly_the_random_access_delays() {
    let b = DelayBounds::new(60.0, 90.0).unwrap();
    let sys = system(Formation::circle(4, 6.0).unwrap(), 5e-3, 1.0, b, 50.0, 0.01);
    for pattern in [
        DelayPattern::Random { seed: 2, dwell: 0.013 },
        DelayPattern::Random { seed: 2, dwell: 0.01 },
        DelayPattern::Square { half_period: 0.03, seed: Some(1) },
        DelayPattern::Sinusoid { period: 7.0, seed: 4 },
    ] {
        let tr = simulate_pattern(&sys, &pattern, b, SimOptions { record_delays: true }).unwrap();
        for k in 0..tr.steps() {
            for a in 0..12 {
                assert_eq!(
                    tr.tau(k, a).unwrap().to_bits(),
                    pattern.tau(&b, a, tr.time(k)).to_bits(),
                    "{pattern:?} k={k} a={a}"
                );
            }
        }
    }
}

#[test]
fn a_recorded_runs_replay_table_reproduces_it_bit_for_bit() {
    let b = DelayBounds::new(2.0, 6.0).unwrap();
    let sys = system(Formation::circle(4, 6.0).unwrap(), 1e-2, 1.0, b, 30.0, 0.01);
    let pattern = DelayPattern::Random { seed: 5, dwell: 0.73 };
    let first = simulate_pattern(&sys, &pattern, b, SimOptions { record_delays: true }).unwrap();
    let table = first.replay_table().unwrap();
    assert!(table.times.len() < first.steps() / 3, "rows only where a delay switches");
    let csv = table.to_csv(&PairOrder::new(4).delay_labels());
    let replay = DelayPattern::Replay(ReplayTable::from_csv(&csv, 12).unwrap());
    let second = simulate_pattern(&sys, &replay, b, SimOptions::default()).unwrap();
    for k in 0..=first.steps() {
        for i in 0..4 {
            assert_eq!(first.q(k, i).x.to_bits(), second.q(k, i).x.to_bits());
        }
    }
    assert!(simulate_pattern(&sys, &pattern, b, SimOptions::default()).unwrap().replay_table().is_none());
}
