//! Speed targets of the simulator: N = 12 and N = 48, 300 s at dt = 0.01 s, random piecewise-constant
//! delays (Example 2's interval, 60–90 s), predictor on.

use criterion::{criterion_group, criterion_main, Criterion};
use pfc_models::initial::paper_random;
use pfc_models::*;

fn system(n: usize) -> (System, DelayBounds) {
    let bounds = DelayBounds::new(60.0, 90.0).unwrap();
    let formation = if n == 12 { Formation::twelve() } else { Formation::circle(n, 6.0).unwrap() };
    let sys = System {
        initial: paper_random(n, 15.0, 1).unwrap(),
        frames: Frames::seeded(n, 2),
        controller: Controller::new(1.7e-3, 1.0, PerpConvention::Corrected, bounds).unwrap(),
        history: InitialHistory::AtRest,
        formation,
        duration: 300.0,
        dt: 0.01,
    };
    (sys, bounds)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulate");
    group.sample_size(10);
    for n in [12, 48] {
        let (sys, bounds) = system(n);
        let pattern = DelayPattern::Random { seed: 3, dwell: 1.0 };
        group.bench_function(format!("N={n} 300s dt=0.01 random"), |b| {
            b.iter(|| simulate_pattern(&sys, &pattern, bounds, SimOptions::default()).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
