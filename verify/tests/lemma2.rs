use pfc_verify::lemma2::*;
use pfc_verify::Profile;

#[test]
fn explore() {
    for p in [Profile::Quick, Profile::Full] {
        let t = std::time::Instant::now();
        let r = check(p);
        println!("{:?} {:.2}s {} {}", p, t.elapsed().as_secs_f64(), r.verdict.label(), r.key_number);
        println!("{:#?}", r.numbers);
        for tb in &r.tables { println!("{}", tb.caption); for row in &tb.rows { println!("  {}", row.join(" | ")); } }
        if let pfc_verify::Verdict::Refuted{counterexample} = &r.verdict { println!("{}\n{:?}\n{}", counterexample.description, counterexample.parameters, counterexample.scenario.clone().unwrap_or_default()); }
        if let pfc_verify::Verdict::Inconclusive{why} = &r.verdict { println!("{why}"); }
    }
}
