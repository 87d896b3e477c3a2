//! Property-based tests of the simulator's invariants over generated delay patterns,
//! formations, frames and initial conditions. Failures shrink, and proptest stores
//! them in a regression file beside this source (none has been found yet): commit that file
//! so that every found case is re-run forever.

use pfc_models::initial::paper_random;
use pfc_models::{
    simulate, Controller, DelayBounds, Frames, InitialHistory, PatternSchedule, PerpConvention, SimOptions, System,
};
use pfc_verify::evidence::fuzz::{delay_genome, formation, DelayGenome};
use proptest::prelude::*;

const DT: f64 = 0.05;
const STEPS: u32 = 800;

fn system(f: pfc_models::Formation, frames: Frames, seed: u64, bounds: DelayBounds) -> System {
    System {
        initial: paper_random(f.n(), 15.0, seed).unwrap(),
        frames,
        controller: Controller::new(2e-2, 1.0, PerpConvention::Corrected, bounds).unwrap(),
        history: InitialHistory::AtRest,
        formation: f,
        duration: STEPS as f64 * DT,
        dt: DT,
    }
}

fn run(sys: &System, genome: &DelayGenome, bounds: DelayBounds) -> pfc_models::Trajectory {
    let pairs = sys.formation.n() * (sys.formation.n() - 1);
    let mut schedule = PatternSchedule::new(genome.pattern(bounds, DT), bounds, pairs).unwrap();
    simulate(sys, &mut schedule, SimOptions::default()).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn local_frames_never_change_global_trajectories(
        f in formation(4),
        genome in delay_genome(12, STEPS),
        seed in 0..1_000_000u64,
        tau_lo in 0.0..20.0f64,
    ) {
        let bounds = DelayBounds::new(tau_lo, tau_lo + 8.0).unwrap();
        let turned = run(&system(f.clone(), Frames::seeded(4, seed), seed, bounds), &genome, bounds);
        let shared = run(&system(f, Frames::identity(4), seed, bounds), &genome, bounds);
        for k in (0..=turned.steps()).step_by(13) {
            for i in 0..4 {
                prop_assert!((turned.q(k, i) - shared.q(k, i)).norm() < 1e-8 * (1.0 + shared.q(0, i).norm()));
            }
        }
    }

    #[test]
    fn generated_delays_stay_inside_their_interval(genome in delay_genome(12, STEPS), tau_lo in 0.0..100.0f64, delta in 0.0..60.0f64) {
        let bounds = DelayBounds::new(tau_lo, tau_lo + delta).unwrap();
        let pattern = genome.pattern(bounds, DT);
        prop_assert!(pattern.validate(&bounds, 12).is_ok());
        for a in 0..12 {
            for k in (0..STEPS).step_by(17) {
                let tau = pattern.tau(&bounds, a, k as f64 * DT);
                prop_assert!(tau >= bounds.lo() && tau <= bounds.hi());
            }
        }
    }

    #[test]
    fn relabelling_agents_relabels_trajectories(
        genome in delay_genome(12, STEPS),
        seed in 0..1_000_000u64,
        perm in Just([0usize, 1, 2, 3]).prop_shuffle(),
    ) {
        let bounds = DelayBounds::new(5.0, 13.0).unwrap();
        let f = pfc_models::Formation::from_points(vec![
            pfc_models::Vec2::new(0.0, 0.0), pfc_models::Vec2::new(4.0, 1.0),
            pfc_models::Vec2::new(1.0, 5.0), pfc_models::Vec2::new(-3.0, 2.0),
        ]).unwrap();
        let sys = system(f.clone(), Frames::seeded(4, seed), seed, bounds);
        let base = run(&sys, &genome, bounds);
        let order = f.pairs();
        let pattern = genome.pattern(bounds, DT);
        let taus_at = |t: f64| (0..12).map(|a| pattern.tau(&bounds, a, t)).collect::<Vec<_>>();
        // relabel: new agent p is old agent perm[p]; delays follow their pair
        let mut psys = system(
            pfc_models::Formation::from_points(perm.iter().map(|&o| f.points()[o]).collect()).unwrap(),
            Frames::given(perm.iter().map(|&o| sys.frames.angles()[o]).collect()).unwrap(),
            seed,
            bounds,
        );
        psys.initial = perm.iter().map(|&o| sys.initial[o]).collect();
        let times: Vec<f64> = (0..STEPS).map(|k| k as f64 * DT).collect();
        let table = pfc_models::ReplayTable {
            times: times.clone(),
            taus: times.iter().map(|t| {
                let old = taus_at(*t);
                (0..12).map(|a| { let (j, i) = order.pair(a); old[order.index(perm[j], perm[i])] }).collect()
            }).collect(),
        };
        let mut schedule = PatternSchedule::new(pfc_models::DelayPattern::Replay(table), bounds, 12).unwrap();
        let permuted = simulate(&psys, &mut schedule, SimOptions::default()).unwrap();
        for k in (0..=base.steps()).step_by(11) {
            for (p, &o) in perm.iter().enumerate() {
                prop_assert!((permuted.q(k, p) - base.q(k, o)).norm() < 1e-9 * (1.0 + base.q(0, o).norm()));
            }
        }
    }
}

mod claims {
    use pfc_verify::claims::lemma1::{omega_definition, Lemma1Setup};
    use pfc_verify::claims::lemma2::run::RunSpec;
    use pfc_verify::claims::lemma2::signals::signals;
    use pfc_verify::claims::lemma2::{AlphaReading, Matrices};
    use pfc_verify::evidence::fuzz::delay_genome;
    use pfc_verify::evidence::replay::run_with_schedule;
    use pfc_verify::Profile;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

        /// Lemma 1: ‖Δ_d y‖ ≤ ‖y‖ for any input and any delay function (exact on the grid).
        #[test]
        fn lemma1_gain_never_exceeds_one(
            y in proptest::collection::vec(-1.0..1.0f64, 120),
            delays in proptest::collection::vec(30usize..=45, 120 + 45),
        ) {
            let setup = Lemma1Setup { tau_lo: 120.0, tau_hi: 180.0, h: 4.0, horizon: 480.0, ..Lemma1Setup::for_profile(Profile::Quick) };
            let grid = setup.grid().unwrap();
            let delays = &delays[..grid.output_cells()];
            let gain = grid.gain(&y, delays, &omega_definition).unwrap();
            prop_assert!(gain <= 1.0 + 1e-9, "gain {gain}");
        }

        /// Lemma 2: the delayed loop satisfies (25) at rounding level for generated delay patterns.
        #[test]
        fn lemma2_model_residual_is_at_rounding_level(genome in delay_genome(12, 2000), seed in 0..1000u64) {
            let spec = RunSpec { n: 4, radius: 6.0, gain: 5e-3, tau_lo: 10.0, tau_hi: 25.0, seed, dwell: 1.0, duration: 100.0, dt: 0.05 };
            let file = spec.scenario();
            let bounds = pfc_models::DelayBounds::new(spec.tau_lo, spec.tau_hi).unwrap();
            let pattern = genome.pattern(bounds, spec.dt);
            let mut schedule = pfc_models::PatternSchedule::new(pattern, bounds, 12).unwrap();
            let run = run_with_schedule(&file, &mut schedule, "replay.csv").unwrap();
            let f = pfc_models::Formation::circle(4, 6.0).unwrap();
            let h = f.assumption1_sum_at_target();
            let s = signals(&run, &Matrices::printed(&f, h).unwrap(), h, AlphaReading::Current).unwrap();
            prop_assert!(s.residuals.model < 1e-9, "(25) residual {}", s.residuals.model);
            prop_assert!(s.residuals.artstein < 1e-9, "(15) residual {}", s.residuals.artstein);
        }
    }
}
