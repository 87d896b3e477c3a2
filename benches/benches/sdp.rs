//! Criterion bench `sdp`: Clarabel on random feasible problems with the block
//! structure of the fully split Theorem-2 LMI (see `pfc_analysis::sdp::synthetic`),
//! N = 8, 12, 24, for both KKT solvers. Before timing, each configuration is solved once
//! and its status, iterations, Clarabel solve time and the share of time spent in the
//! lapack-faer shim are printed.
//!
//! `SDP_BENCH_N=8,12` restricts the agent counts.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use pfc_analysis::sdp::synthetic::theorem2_like;
use pfc_analysis::sdp::{KktSolver, SdpOutcome, SdpSettings};
use std::time::{Duration, Instant};

fn agent_counts() -> Vec<usize> {
    std::env::var("SDP_BENCH_N")
        .ok()
        .map(|s| s.split(',').filter_map(|t| t.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![8, 12, 24])
}

fn settings(kkt: KktSolver) -> SdpSettings {
    SdpSettings { kkt_solver: kkt, ..SdpSettings::default() }
}

fn kkt_name(k: KktSolver) -> &'static str {
    match k {
        KktSolver::Faer => "faer",
        KktSolver::Qdldl => "qdldl",
    }
}

fn report(n: usize, kkt: KktSolver) {
    let t = theorem2_like(n, 1);
    let s = &t.shape;
    lapack_faer::reset_call_stats();
    lapack_faer::set_timing(true);
    let start = Instant::now();
    let out = t.problem.solve(&settings(kkt));
    let wall = start.elapsed().as_secs_f64();
    lapack_faer::set_timing(false);
    let shim: f64 = lapack_faer::call_stats().iter().map(|c| c.2).sum();
    let (status, iters, clarabel_time) = match &out {
        SdpOutcome::Solved { iterations, solve_time, .. } => ("Solved".to_string(), *iterations, *solve_time),
        other => (other.status().to_string(), other.iterations().unwrap_or(0), f64::NAN),
    };
    eprintln!(
        "sdp N={n:2} kkt={:5}: {} vars, {}x4 + {}x5 + {}x5 + 1x{} blocks, {} eqs | {status}, {iters} iterations, \
         clarabel {clarabel_time:.3} s, wall {wall:.3} s, shim {:.1} %",
        kkt_name(kkt),
        t.problem.num_vars(),
        s.pair_blocks,
        s.arrow_blocks,
        s.agent_blocks,
        s.laplacian_dim,
        s.equalities,
        100.0 * shim / wall
    );
    let per: Vec<String> = lapack_faer::call_stats()
        .iter()
        .filter(|c| c.1 > 0)
        .map(|c| format!("{} {}x {:.1}us", c.0, c.1, 1e6 * c.2 / c.1 as f64))
        .collect();
    eprintln!("    shim calls: {}", per.join(", "));
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("sdp");
    g.sample_size(10).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3));
    for n in agent_counts() {
        let t = theorem2_like(n, 1);
        let st = t.problem.assembly_stats().expect("valid problem");
        eprintln!(
            "sdp N={n:2}: {} rows x {} columns, {} nonzeros, {} PSD cones (largest {}), sum of KKT block entries {}",
            st.rows, st.columns, st.nonzeros, st.psd_cones, st.largest_psd_cone, st.kkt_block_entries
        );
        g.bench_with_input(BenchmarkId::new("assemble", n), &n, |b, _| b.iter(|| t.problem.assembly_stats()));
        for kkt in [KktSolver::Faer, KktSolver::Qdldl] {
            report(n, kkt);
            let s = settings(kkt);
            g.bench_with_input(BenchmarkId::new(format!("solve_{}", kkt_name(kkt)), n), &n, |b, _| {
                b.iter(|| t.problem.solve(&s))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
