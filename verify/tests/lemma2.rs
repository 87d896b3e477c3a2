use pfc_verify::lemma2::*;
use pfc_verify::lemma2::run::*;

fn report(run: &DelayedRun, m: &Matrices, h: f64, reading: AlphaReading) {
    let s = signals::signals(run, m, h, reading).unwrap();
    let g = gain::GainStudy::new(&s, &run.system.formation, h, run.system.frames.angles(), run.trajectory.dt());
    println!("{reading:?} res {:?}", s.residuals);
    println!("  sim {:?} own {:?} worst {:?} best {:?} pw {:.3}", g.in_simulation_frame(), g.in_own_frames(), g.extreme_frame(true), g.extreme_frame(false), g.pointwise_fraction());
    println!("  A1 H sim frame {:.3} admissible ratio sim {:.4} worst admissible {:?}", g.assumption1_h(0.0), g.admissible_ratio(0.0, h), g.worst_admissible_frame(h));
}

#[test]
fn explore() {
    let dt = 0.5;
    let spec = RunSpec { n: 4, radius: 6.0, gain: 5e-3, tau_lo: 120.0, tau_hi: 180.0, seed: 4, dwell: 1.0, duration: 600.0, dt };
    let run = run_scenario(&spec.scenario()).unwrap();
    let f = &run.system.formation;
    let h = f.assumption1_sum_at_target();
    let m = Matrices::printed(f, h).unwrap();
    for reading in AlphaReading::BOTH { report(&run, &m, h, reading); }
    for goal in [adversary::Goal::RhoOverXi, adversary::Goal::Rotation] {
    for (hh, reading) in [(h, AlphaReading::MidDelay), (77.0, AlphaReading::MidDelay), (h, AlphaReading::Current)] {
        let t0 = std::time::Instant::now();
        let mut adv = adversary::Adversary::new(f, run.system.frames.angles(), run.bounds, run.system.controller.convention(), reading, hh, goal, 5);
        let arun = run_with_schedule(&run.scenario, &mut adv).unwrap();
        println!("adversary {goal:?} H={hh} {reading:?} {:.2}s", t0.elapsed().as_secs_f64());
        report(&arun, &m, h, reading);
    }
    }
}
