//! The linearised loop of docs/limits.md against the delayed simulator: the rigid-mode
//! function (L2) predicts how a moving formation settles, equal delays give no leak, and
//! unequal ones leak at the size §2 derives.

use pfc_analysis::limits::obstruction::rigid_root;
use pfc_analysis::linear::{prove_leak, LinearisedLoop, PairDelays};
use pfc_models::metrics::{best_alpha, error_norm_sq};
use pfc_models::{
    simulate_pattern, Controller, DelayBounds, DelayPattern, Formation, Frames, InitialHistory, PerpConvention,
    SimOptions, System, Trajectory, Vec2,
};

fn run(lo: f64, hi: f64, pattern: DelayPattern, history: InitialHistory, duration: f64, dt: f64) -> Trajectory {
    let formation = Formation::circle(4, 6.0).unwrap();
    let bounds = DelayBounds::new(lo, hi).unwrap();
    let system = System {
        initial: formation.points().to_vec(),
        frames: Frames::seeded(4, 3),
        controller: Controller::new(5e-3, 1.0, PerpConvention::Corrected, bounds).unwrap(),
        history,
        duration,
        dt,
        formation,
    };
    simulate_pattern(&system, &pattern, bounds, SimOptions::default()).unwrap()
}

/// The least-squares decay rate and the mean period of the local maxima of |signal(t)| from
/// `from` on, down to 1e-8 of the largest (below, rounding noise).
fn peak_decay(samples: &[(f64, f64)], from: f64) -> (f64, f64) {
    let largest = samples.iter().filter(|s| s.0 >= from).map(|s| s.1.abs()).fold(0.0, f64::max);
    let peaks: Vec<(f64, f64)> = samples
        .windows(3)
        .filter(|w| w[1].0 >= from && w[1].1.abs() > w[0].1.abs() && w[1].1.abs() >= w[2].1.abs())
        .filter(|w| w[1].1.abs() > 1e-8 * largest)
        .map(|w| (w[1].0, w[1].1.abs()))
        .collect();
    assert!(peaks.len() >= 6, "too few peaks: {peaks:?}");
    let rate = pfc_models::metrics::fitted_decay_rate(&peaks, from, 0.0).unwrap();
    let period = 2.0 * (peaks.last().unwrap().0 - peaks[0].0) / (peaks.len() - 1) as f64;
    (rate, period)
}

/// (L2) against the simulator, N = 4, K = 5e-3, every delay equal: a formation started
/// translating (centroid velocity) and one started turning (angular velocity of the best α)
/// both settle at the rate and frequency of g's rightmost non-zero root, on two intervals.
#[test]
fn the_rigid_mode_root_matches_the_centroid_and_angular_velocity_decay_in_simulation() {
    for (lo, hi, tau) in [(140.0, 160.0, 150.0), (60.0, 90.0, 70.0)] {
        let root = rigid_root(0.02, lo, hi, 0.05).expect("a rigid root");
        let rate = -root.re;
        let period = 2.0 * std::f64::consts::PI / root.im;
        let f = Formation::circle(4, 6.0).unwrap();
        let dt = 0.5;
        // translating: every agent at 1 mm/s before t = 0
        let moving = run(
            lo,
            hi,
            DelayPattern::Constant { tau },
            InitialHistory::ConstantVelocity(vec![Vec2::new(1e-3, 0.0); 4]),
            3000.0,
            dt,
        );
        let centroid: Vec<(f64, f64)> = (0..moving.steps())
            .step_by(4)
            .map(|k| (moving.time(k), (0..4).map(|i| moving.u(k, i).x).sum::<f64>() / 4.0))
            .collect();
        let (fitted, fitted_period) = peak_decay(&centroid, 2.0 * hi);
        assert!((fitted - rate).abs() < 0.03 * rate, "[{lo}, {hi}] centroid: fitted {fitted} vs root {rate}");
        assert!((fitted_period - period).abs() < 0.03 * period, "{fitted_period} vs {period}");
        // turning: 1e-4 rad/s before t = 0
        let turn: Vec<Vec2> = f.points().iter().map(|c| Vec2::new(-c.y, c.x) * 1e-4).collect();
        let turning = run(lo, hi, DelayPattern::Constant { tau }, InitialHistory::ConstantVelocity(turn), 3000.0, dt);
        let angle: Vec<(f64, f64)> =
            (0..turning.steps()).step_by(4).map(|k| (turning.time(k), best_alpha(&turning.positions(k), &f))).collect();
        let spin: Vec<(f64, f64)> = angle.windows(2).map(|w| (w[0].0, (w[1].1 - w[0].1) / (w[1].0 - w[0].0))).collect();
        let (fitted, _) = peak_decay(&spin, 2.0 * hi);
        assert!((fitted - rate).abs() < 0.03 * rate, "[{lo}, {hi}] angular: fitted {fitted} vs root {rate}");
    }
}

/// (L7): a translating formation is never seen by J, whatever the delays (J stays at
/// rounding level with a per-pair pattern too). A turning formation is seen only through
/// unequal delays: with equal ones J holds only the second-order part of the turn, far below
/// the first-order leak of a per-pair pattern.
#[test]
fn translations_never_leak_and_a_turn_leaks_only_through_unequal_delays() {
    let f = Formation::circle(4, 6.0).unwrap();
    let largest_j = |tr: &Trajectory| (0..=tr.steps()).map(|k| error_norm_sq(&tr.positions(k), &f)).fold(0.0, f64::max);
    let two_level: Vec<f64> = (0..12).map(|a| if a % 2 == 0 { 140.0 } else { 160.0 }).collect();
    let translate = || InitialHistory::ConstantVelocity(vec![Vec2::new(1e-3, 0.0); 4]);
    let translating = run(140.0, 160.0, DelayPattern::PerPair { taus: two_level.clone() }, translate(), 1500.0, 0.5);
    assert!(largest_j(&translating) < 1e-20, "{}", largest_j(&translating));
    let turn = || InitialHistory::ConstantVelocity(f.points().iter().map(|c| Vec2::new(-c.y, c.x) * 1e-6).collect());
    let equal = largest_j(&run(140.0, 160.0, DelayPattern::Constant { tau: 150.0 }, turn(), 1500.0, 0.5));
    let unequal = largest_j(&run(140.0, 160.0, DelayPattern::PerPair { taus: two_level }, turn(), 1500.0, 0.5));
    assert!(unequal > 1e4 * equal, "equal delays {equal:e}, unequal {unequal:e}");
}

/// §2: a formation started turning, with the spread of a per-pair pattern about τ̄ halved,
/// shows a quarter of the shape error once the fast shape modes have died (J's slow part ∝ δ²),
/// and that late J decays at twice the rate of the proven slow root of Δ̂.
#[test]
fn the_leak_of_a_turning_formation_scales_with_the_square_of_the_spread() {
    let f = Formation::circle(4, 6.0).unwrap();
    let turn: Vec<Vec2> = f.points().iter().map(|c| Vec2::new(-c.y, c.x) * 1e-4).collect();
    let spread = |d: f64| -> Vec<f64> { (0..12).map(|a| 150.0 + d * (((a * 7) % 11) as f64 / 10.0 - 0.5)).collect() };
    let late = |d: f64| -> (f64, Vec<(f64, f64)>) {
        let tr = run(
            140.0,
            160.0,
            DelayPattern::PerPair { taus: spread(d) },
            InitialHistory::ConstantVelocity(turn.clone()),
            2400.0,
            0.5,
        );
        let samples: Vec<(f64, f64)> =
            (0..=tr.steps()).step_by(20).map(|k| (tr.time(k), error_norm_sq(&tr.positions(k), &f))).collect();
        let tail: Vec<f64> = samples.iter().filter(|(t, _)| *t >= 1200.0).map(|s| s.1).collect();
        (tail.iter().sum::<f64>() / tail.len() as f64, samples)
    };
    let (full, samples) = late(10.0);
    let (half, _) = late(5.0);
    let ratio = full / half;
    assert!((ratio - 4.0).abs() < 0.4, "J(δ)/J(δ/2) = {ratio}");
    // the slow mode of the pattern, proven, sets the late decay of J
    let bounds = DelayBounds::new(140.0, 160.0).unwrap();
    let l = LinearisedLoop::new(&f, 5e-3, bounds, PairDelays::new(4, spread(10.0)).unwrap()).unwrap();
    let guess = rigid_root(0.02, 140.0, 160.0, 0.05).unwrap();
    let leak = prove_leak(&l, guess).expect("the slow rigid root leaks");
    let peaks: Vec<(f64, f64)> = samples.iter().map(|(t, j)| (*t, j.sqrt())).collect();
    let (fitted, _) = peak_decay(&peaks, 1200.0);
    assert!((fitted + leak.root.re).abs() < 0.05 * leak.root.re.abs(), "fitted {fitted} vs root {:?}", leak.root);
}

/// Theorem U in simulation: the obstructions' replays (the rigid leak at τ̄ = 150 s, the
/// equal-delay shape root on [0, 70] s; N = 4, K = 5e-3, β = 0.01), run by the nonlinear
/// simulator from their exciting starts at rest, leave the envelope e^{−2βt}J(0) within the
/// predicted horizon.
#[test]
fn the_refuting_runs_replayed_by_the_simulator_leave_the_envelope() {
    use pfc_analysis::limits::obstruction::{obstructions, SearchBudget};
    use pfc_analysis::limits::replay::refuting_run;
    let f = Formation::circle(4, 6.0).unwrap();
    for (lo, hi) in [(140.0, 160.0), (0.0, 70.0)] {
        let bounds = DelayBounds::new(lo, hi).unwrap();
        let best = obstructions(&f, 5e-3, bounds, 0.05, SearchBudget::DEFAULT).unwrap().remove(0);
        assert!(best.refutes(0.01), "{best:?}");
        let run = refuting_run(&f, &best, 0.01, "refutation", 0.3, 20000.0).unwrap();
        let dir = std::env::temp_dir().join(format!("pfc-linear-loop-{}-{lo}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(&run.replay_file), &run.replay_csv).unwrap();
        let path = dir.join("refutation.toml");
        std::fs::write(&path, run.scenario.to_toml()).unwrap();
        let scenario = pfc_models::scenario::load(&path).unwrap();
        let tr = simulate_pattern(&scenario.system, &scenario.pattern, scenario.bounds, SimOptions::default()).unwrap();
        let j0 = error_norm_sq(&tr.positions(0), &f);
        let first =
            (0..=tr.steps()).find(|&k| error_norm_sq(&tr.positions(k), &f) * (0.02 * tr.time(k)).exp() > 1.01 * j0);
        let t = first.map(|k| tr.time(k)).unwrap_or(f64::INFINITY);
        eprintln!(
            "[{lo}, {hi}]: predicted {:.0} s, seen {t:.0} s, ratio {:e}",
            run.start.violation_time, run.start.ratio
        );
        assert!(
            t <= 1.25 * run.start.violation_time + 2.0 * hi + 200.0,
            "[{lo}, {hi}]: left the envelope at {t} s, predicted {:.0} s",
            run.start.violation_time
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}
