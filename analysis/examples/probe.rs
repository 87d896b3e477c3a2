use pfc_analysis::*;
use pfc_models::Formation;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args[1].as_str();
    let n: usize = args[2].parse().unwrap();
    let beta: f64 = args[3].parse().unwrap();
    let form = match args[4].as_str() { "full" => Formulation::Full, "unsplit" => Formulation::Unsplit, "global-split" => Formulation::GlobalSplit, _ => Formulation::Decomposed };
    let alg = if args[5] == "printed" { Algorithm::Printed } else { Algorithm::Fast };
    let f = if args.get(7).map(|s| s.as_str()) == Some("twelve") { Formation::twelve() } else { Formation::circle(n, 6.0).unwrap() };
    let p = DesignProblem::new(f, beta, None).unwrap();
    let opts = SearchOptions { algorithm: alg, formulation: form, ..Default::default() };
    let mut prog = |pr: Progress| eprintln!("  solve {} K={:.6e} delta={:.6} {}", pr.solves, pr.k, pr.delta, pr.feasible);
    let r = match what {
        "max" => max_delay(&p, args[6].parse().unwrap(), &opts, &mut prog).unwrap(),
        _ => synthesize(&p, &opts, &mut prog).unwrap(),
    };
    let mut r2 = r.clone(); r2.certificate = None;
    println!("{}", serde_json::to_string(&r2).unwrap());
}
