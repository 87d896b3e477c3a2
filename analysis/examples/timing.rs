use pfc_analysis::decomposition::LmiSystem;
use pfc_analysis::sdp::SdpSettings;
use pfc_analysis::theorem2::{certify, LmiData};
use pfc_analysis::units::Units;
use pfc_analysis::*;
use pfc_models::Formation;
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args[1].parse().unwrap();
    let k: f64 = args[2].parse().unwrap();
    let delta: f64 = args[3].parse().unwrap();
    let f = Formation::circle(n, 6.0).unwrap();
    let h = f.assumption1_sum_at_target();
    let data = LmiData::new(f, k, 0.01, delta, h).unwrap();
    for form in [Formulation::Decomposed] {
        let t = Instant::now();
        let units = Units::natural(&data);
        let sys = LmiSystem::build(&units.scale(&data).unwrap(), form).unwrap();
        let prob = sys.to_sdp();
        let t_build = t.elapsed().as_secs_f64();
        let reps: usize = std::env::var("REPS").map(|r| r.parse().unwrap()).unwrap_or(1);
        let mut best = f64::INFINITY;
        for _ in 1..reps { let t = Instant::now(); let _ = prob.solve(&SdpSettings { tol_gap_abs: 1e-6, tol_gap_rel: 1e-6, tol_feas: 1e-6, chordal_decomposition: std::env::var("NOCHORD").is_err(), ..Default::default() }); best = best.min(t.elapsed().as_secs_f64()); }
        let t = Instant::now();
        let mut st = SdpSettings::default(); st.verbose = std::env::var("VERBOSE").is_ok(); st.chordal_decomposition = std::env::var("NOCHORD").is_err(); if let Ok(t) = std::env::var("TOL") { let t: f64 = t.parse().unwrap(); st.tol_gap_abs = t; st.tol_gap_rel = t; st.tol_feas = t; st.tol_infeas_abs = t; st.tol_infeas_rel = t; } let out = prob.solve(&st);
        let t_solve = t.elapsed().as_secs_f64().min(best);
        let x = out.x().unwrap();
        let cert = Certificate::new(&data, units.multipliers_to_si(&sys.vars.multipliers(x)));
        let t = Instant::now();
        let c = certify(&cert, false).unwrap();
        let t_check = t.elapsed().as_secs_f64();
        println!("{form:?} N={n} vars={} build {t_build:.3}s solve {t_solve:.3}s ({} it, {}) t*={:e} check {t_check:.3}s {}", sys.vars.count, out.iterations().unwrap(), out.status(), x[sys.vars.margin.0], c.rigorous);
    }
}
