use pfc_analysis::sdp::synthetic::theorem2_like;
use pfc_analysis::sdp::*;
use std::time::Instant;
fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(12);
    let t = theorem2_like(n, 1);
    let base = SdpSettings::default();
    let configs: Vec<(&str, SdpSettings)> = vec![
        ("default", base.clone()),
        ("tol 1e-7", SdpSettings { tol_gap_abs: 1e-7, tol_gap_rel: 1e-7, tol_feas: 1e-7, ..base.clone() }),
        ("no chordal", SdpSettings { chordal_decomposition: false, ..base.clone() }),
        ("qdldl", SdpSettings { kkt_solver: KktSolver::Qdldl, ..base.clone() }),
        ("qdldl nochd", SdpSettings { kkt_solver: KktSolver::Qdldl, chordal_decomposition: false, ..base.clone() }),
    ];
    let mut best = vec![f64::INFINITY; configs.len()];
    let mut info = vec![String::new(); configs.len()];
    for _round in 0..8 {
        for (k, (_, s)) in configs.iter().enumerate() {
            let t0 = Instant::now();
            let out = t.problem.solve(s);
            best[k] = best[k].min(t0.elapsed().as_secs_f64());
            info[k] = format!("{} {:?} primal {:?}", out.status(), out.iterations(), match &out { SdpOutcome::Solved { primal, .. } => *primal, _ => f64::NAN });
        }
    }
    for (k, (name, _)) in configs.iter().enumerate() {
        println!("{name:12} {:.1} ms  {}", best[k] * 1e3, info[k]);
    }
}
