//! Theorem 2's and Theorem 2′'s LMIs at scale: one decomposed solve (N = 8, 12), the rigorous check, and —
//! measured once, printed — the fast synthesis at N = 12, a solve at N = 24, and the solve
//! counts and times of Algorithm 2 as printed against the fast search.
//!
//! `cargo bench -p pfc-benches --bench lmi`; `LMI_BENCH_ONCE=0` skips the one-shot part;
//! `cargo bench -p pfc-benches --bench lmi -- dual` runs only the dual-bound check (N = 8, 12).

use criterion::{BenchmarkId, Criterion};
use pfc_analysis::lmi::decomposition::LmiSystem;
use pfc_analysis::lmi::theorem2::{certify, decide, LmiData};
use pfc_analysis::lmi::units::Units;
use pfc_analysis::sdp::{prove_dual_bound, Var};
use pfc_analysis::{
    lmi_settings, synthesize, Algorithm, DelayFrame, DesignProblem, Formulation, SearchOptions, Theorem,
};
use pfc_models::Formation;
use std::time::Instant;

const BETA: f64 = 0.01;

/// Theorem 2's data at the designed gain 2β/N and δ = 40 s (feasible, δ_max ≈ 44–50 s).
fn data(formation: Formation) -> LmiData {
    let k = 2.0 * BETA / formation.n() as f64;
    let h = formation.assumption1_sum_at_target();
    LmiData::new(formation, k, BETA, 40.0, h).unwrap()
}

fn cases() -> Vec<(&'static str, LmiData)> {
    vec![("N=8 circle", data(Formation::circle(8, 6.0).unwrap())), ("N=12 twelve", data(Formation::twelve()))]
}

/// Theorem 2′'s data at the same gains on [0, δ] just inside δ′_max (22.4 s at N = 8, 19.2 s
/// at N = 12): feasible, so every solve ends with a certificate.
fn corrected_cases() -> Vec<(&'static str, LmiData)> {
    let at = |f: Formation, delta: f64| {
        let k = 2.0 * BETA / f.n() as f64;
        let h = f.assumption1_sum_at_target();
        LmiData::new(f, k, BETA, delta, h).unwrap().with_theorem(Theorem::Corrected, 0.0).unwrap()
    };
    vec![("N=8 circle", at(Formation::circle(8, 6.0).unwrap(), 20.0)), ("N=12 twelve", at(Formation::twelve(), 17.0))]
}

fn solves(c: &mut Criterion) {
    let mut group = c.benchmark_group("decomposed solve");
    for (name, d) in cases() {
        let problem =
            LmiSystem::build(&Units::natural(&d).scale(&d).unwrap(), Formulation::Decomposed).unwrap().to_sdp();
        group.bench_function(BenchmarkId::from_parameter(name), |b| b.iter(|| problem.solve(&lmi_settings())));
    }
    group.finish();
    let mut group = c.benchmark_group("solve and rigorous check");
    for (name, d) in cases() {
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| decide(&d, Formulation::Decomposed, &lmi_settings()).unwrap())
        });
    }
    group.finish();
    let mut group = c.benchmark_group("corrected decomposed solve");
    for (name, d) in corrected_cases() {
        let problem =
            LmiSystem::build(&Units::natural(&d).scale(&d).unwrap(), Formulation::Decomposed).unwrap().to_sdp();
        group.bench_function(BenchmarkId::from_parameter(name), |b| b.iter(|| problem.solve(&lmi_settings())));
    }
    group.finish();
    let mut group = c.benchmark_group("corrected solve and rigorous check");
    for (name, d) in corrected_cases() {
        assert!(decide(&d, Formulation::Decomposed, &lmi_settings()).unwrap().is_proven_feasible(), "{name}");
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| decide(&d, Formulation::Decomposed, &lmi_settings()).unwrap())
        });
    }
    group.finish();
    let mut group = c.benchmark_group("rigorous check");
    for (name, d) in cases() {
        let cert = decide(&d, Formulation::Decomposed, &lmi_settings()).unwrap().certificate().cloned().unwrap();
        group.bench_function(BenchmarkId::from_parameter(name), |b| b.iter(|| certify(&cert, false).unwrap()));
    }
    group.finish();
}

/// The dual check (`docs/lmi-infeasibility.md`) where the searches run it: above δ_max, where
/// t* < 0 (Theorem 2 at δ = 80 s, about 1.6 δ_max). Compare with "decomposed solve".
fn dual_checks(c: &mut Criterion) {
    let mut group = c.benchmark_group("dual bound check");
    for (name, d) in cases() {
        let d = LmiData { delta: 80.0, ..d };
        let system = LmiSystem::build(&Units::natural(&d).scale(&d).unwrap(), Formulation::Decomposed).unwrap();
        let problem = system.to_sdp();
        let out = problem.solve(&lmi_settings());
        let duals = out.duals().expect("usable duals").clone();
        let margin = Var(system.vars.margin.0);
        let bound = prove_dual_bound(&problem, &duals, margin);
        println!("dual bound check, {name}: t* = {:?}, {bound:?}", out.x().map(|x| x[margin.0]));
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| prove_dual_bound(&problem, &duals, margin))
        });
    }
    group.finish();
}

fn seconds(start: Instant) -> f64 {
    start.elapsed().as_secs_f64()
}

/// Measured once: too slow for criterion's ten samples.
fn once() {
    let start = Instant::now();
    let d = data(Formation::circle(24, 6.0).unwrap());
    let r = decide(&d, Formulation::Decomposed, &lmi_settings()).unwrap();
    println!(
        "once: N=24 circle, K = 2β/N, δ = 40 s: proven feasible {}, status {}, {} iterations, solve + check {:.1} s",
        r.is_proven_feasible(),
        r.status,
        r.iterations,
        seconds(start)
    );
    let twelve = DesignProblem::paper(Formation::twelve(), BETA, None).unwrap();
    let r = synthesize(&twelve, &SearchOptions::default(), &mut |_| {}).unwrap();
    println!(
        "once: synthesize fast, N=12 twelve, β = {BETA}: K = {:.4e}, δ_max = {:.3} s, {} solves, {:.1} s",
        r.k.unwrap_or(f64::NAN),
        r.delta_max().unwrap_or(f64::NAN),
        r.lmi_solves,
        r.time_s
    );
    for (beta, frame) in [(BETA, DelayFrame::TauLo(0.0)), (1e-3, DelayFrame::TauMean(150.0))] {
        let p = DesignProblem::corrected(Formation::twelve(), beta, None, frame).unwrap();
        let r = synthesize(&p, &SearchOptions::default(), &mut |_| {}).unwrap();
        println!(
            "once: synthesize --theorem corrected, N=12 twelve, β = {beta}, {frame:?}: K = {:.4e}, δ′_max = {:.3} s, {} solves, {:.1} s",
            r.k.unwrap_or(f64::NAN), r.delta_max().unwrap_or(f64::NAN), r.lmi_solves, r.time_s
        );
    }
    for n in [4, 6] {
        let p = DesignProblem::paper(Formation::circle(n, 6.0).unwrap(), BETA, None).unwrap();
        for algorithm in [Algorithm::Printed, Algorithm::Fast] {
            let r = synthesize(&p, &SearchOptions { algorithm, ..Default::default() }, &mut |_| {}).unwrap();
            println!(
                "once: Algorithm 2 {algorithm:?}, N={n} circle: K = {:.4e}, δ_max = {:.3} s, {} solves, {} iterations, {:?}, {:.1} s (paper says 200-300 solves, 15-25 iterations)",
                r.k.unwrap_or(f64::NAN), r.delta_max().unwrap_or(f64::NAN), r.lmi_solves, r.iterations, r.stop, r.time_s
            );
        }
    }
}

fn main() {
    let mut c = Criterion::default().sample_size(10).configure_from_args();
    solves(&mut c);
    dual_checks(&mut c);
    c.final_summary();
    let benching = std::env::args().any(|a| a == "--bench");
    if benching && std::env::var("LMI_BENCH_ONCE").map_or(true, |v| v != "0") {
        once();
    }
}
