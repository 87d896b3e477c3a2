//! The list of claim checkers the report runs, in the order the report shows them.

use indicatif::{ProgressBar, ProgressStyle};
use pfc_verify::{
    conventions, corollary1, design, fuzz, lemma1, lemma2, section6, theorem2, theorem2_corrected, ClaimReport, Profile,
};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

type Checker = fn(Profile) -> Vec<ClaimReport>;

/// A checker: its name (for progress lines), the ids of the claims it reports, and the check.
type Entry = (&'static str, &'static [&'static str], Checker);

const CHECKERS: [Entry; 13] = [
    ("Theorem 2′ (corrected)", &["theorem2-corrected"], |p| vec![theorem2_corrected::check(p)]),
    ("Lemma 1", &["lemma1"], |p| vec![lemma1::check(p)]),
    ("Lemma 2", &["lemma2"], |p| vec![lemma2::check(p)]),
    ("Theorem 2", &["theorem2"], |p| vec![theorem2::check(p)]),
    ("Corollary 1", &["corollary1"], |p| vec![corollary1::check(p)]),
    ("fuzzing", &["fuzz"], |p| vec![fuzz::check(p)]),
    ("designed gains", &["designs"], |p| vec![design::check_gains(p)]),
    ("Algorithms 1-2 as printed", &["algorithms"], |p| vec![design::check_algorithms(p)]),
    ("Figs 2, 3, 6", &["figures"], |p| vec![design::check_figures(p)]),
    ("c⊥ sign of (8)", &["cperp"], |p| vec![conventions::check_perp_sign(p)]),
    ("Assumption 1", &["assumption1"], |p| vec![conventions::check_assumption1(p)]),
    ("γ = 0 claims of Example 1", &["gamma0-unstable", "gamma0-slow"], section6::check_uncompensated),
    ("Section 6 runs", &["section6"], |p| vec![section6::check_examples(p)]),
];

/// The id of every claim the report checks, in the report's order (`report --only` takes one).
pub fn claim_ids() -> Vec<&'static str> {
    CHECKERS.iter().flat_map(|(_, ids, _)| ids.iter().copied()).collect()
}

/// Runs every checker, on as many threads as the machine has cores (each checker is
/// deterministic and single-threaded, and the results keep the list's order); shows progress
/// on stderr when `progress`: a bar on a terminal, a line per checker otherwise.
pub fn run_all(profile: Profile, progress: bool) -> Vec<ClaimReport> {
    run_checkers(&CHECKERS, profile, progress)
}

/// Runs only the checker that reports claim `id` and returns that claim's report; `None` for
/// an id no checker reports (see [`claim_ids`]).
pub fn run_one(id: &str, profile: Profile, progress: bool) -> Option<ClaimReport> {
    let entry = CHECKERS.iter().find(|(_, ids, _)| ids.contains(&id))?;
    run_checkers(std::slice::from_ref(entry), profile, progress).into_iter().find(|r| r.id == id)
}

fn run_checkers(checkers: &[Entry], profile: Profile, progress: bool) -> Vec<ClaimReport> {
    use std::io::IsTerminal;
    // A bar on a terminal; one plain line per checker started and finished elsewhere (CI logs).
    let terminal = std::io::stderr().is_terminal();
    let plain_lines = progress && !terminal;
    let bar = if progress && terminal { ProgressBar::new(checkers.len() as u64) } else { ProgressBar::hidden() };
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} checkers done, running {msg}").expect("valid template"),
    );
    let next = AtomicUsize::new(0);
    let results: Vec<Mutex<Vec<ClaimReport>>> = checkers.iter().map(|_| Mutex::new(Vec::new())).collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(checkers.len());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some((name, _, check)) = checkers.get(i) else { break };
                bar.set_message(*name);
                let start = std::time::Instant::now();
                if plain_lines {
                    eprintln!("report: started {name}");
                }
                let reports = check(profile);
                if plain_lines {
                    eprintln!("report: finished {name} in {:.1} s", start.elapsed().as_secs_f64());
                }
                *results[i].lock().expect("no checker panics while holding the lock") = reports;
                bar.inc(1);
            });
        }
    });
    bar.finish_and_clear();
    results.into_iter().flat_map(|m| m.into_inner().expect("not poisoned")).collect()
}

/// What the reader needs before the claims: the modelling choices.
pub fn preamble() -> String {
    "## Modelling choices\n\n\
     - Simulation: fixed step, zero-order-hold inputs; delayed positions by linear interpolation and the integrals \
       of (6) from input prefix sums, both exact for the simulated trajectory.\n\
     - Initial history (the paper leaves it open): q(s) = q(0), u(s) = 0 for s < 0.\n\
     - Sign of c⊥ in (8): simulations use the corrected c⊥ = [−c^y, c^x] (see the c⊥ section); the LMI does not \
       depend on it.\n\
     - H of Assumption 1 (never given in the paper): H = Σ_j Σ_i ‖c_ji‖² unless stated; sensitivity to smaller H is \
       reported.\n\
     - Example 2's shape is the toolkit's own (two hexagons of radii 3 m and 6 m), the paper's being only drawn.\n\
     - Delay patterns of Section 6: uniform random, piecewise constant with a 1 s dwell, seeded.\n\n"
        .to_string()
}

/// Every number the paper states, beside ours (taken from the checkers' reports by key).
pub fn paper_vs_toolkit(claims: &[ClaimReport]) -> pfc_verify::Table {
    use pfc_verify::verdict::sig;
    let claim = |id: &str| claims.iter().find(|c| c.id == id);
    let verdict = |id: &str| claim(id).map(|c| c.verdict.label());
    let number = |id: &str, key: &str| claim(id).and_then(|c| c.numbers.get(key).copied());
    let shown =
        |v: Option<f64>, digits: usize| v.map_or("not computed (quick profile)".to_string(), |x| sig(x, digits));
    let mut rows = Vec::new();
    let corollary1 = verdict("corollary1").unwrap_or("not run");
    for (n, paper) in [(4usize, "2.5e-3"), (6, "1.7e-3"), (8, "1.3e-3")] {
        rows.push(vec![
            format!("minimum gain β/N, N = {n} (Example 1)"),
            paper.into(),
            format!("β/N = {}", sig(0.01 / n as f64, 4)),
            format!(
                "Ω's leading block 2µ(β − NK) forbids K ≤ β/N; the Corollary 1 check of infeasibility below and \
                 feasibility above (circles N = 4, 6, 8 and the 12-agent shape): {corollary1}"
            ),
        ]);
    }
    for (name, beta, paper) in [
        ("circle N = 4", 0.01, "5.0e-3"),
        ("circle N = 6", 0.01, "3.3e-3"),
        ("circle N = 8", 0.01, "2.6e-3"),
        ("12 agents (shape differs)", 0.01, "1.7e-3"),
        ("12 agents (shape differs)", 0.1, "1.6e-2"),
    ] {
        rows.push(vec![
            format!("designed K, {name}, β = {beta}"),
            paper.into(),
            shown(number("designs", &format!("{name} β={beta} K")), 4),
            "fast synthesis, H = Σ‖c_ji‖²".into(),
        ]);
    }
    rows.push(vec![
        "LMI solves of Algorithms 1 + 2".into(),
        "200–300".into(),
        shown(number("algorithms", "printed: LMI solves"), 4),
        "printed algorithms, N = 4, β = 0.01; Algorithm 1 walks in 1-s steps".into(),
    ]);
    rows.push(vec![
        "iterations of Algorithm 2".into(),
        "15–25".into(),
        shown(number("algorithms", "printed: iterations"), 3),
        "printed Algorithm 2, N = 4".into(),
    ]);
    for (case, n) in [("circle N=4, K=5.0e-3", 4), ("circle N=6, K=3.3e-3", 6), ("circle N=8, K=2.6e-3", 8)] {
        let delta_max = number("theorem2", &format!("{case} δ_max [s]"));
        rows.push(vec![
            format!("simulated δ of Example 1, N = {n} (120–180 s), inside Theorem 2's certified interval"),
            "60 s, implied certified".into(),
            format!("δ_max = {} s", shown(delta_max, 4)),
            match delta_max {
                Some(d) if d < 60.0 => {
                    "the paper's own simulation lies outside the interval its theorem certifies".into()
                }
                Some(_) => "inside the certified interval".into(),
                None => "—".into(),
            },
        ]);
    }
    rows.push(vec![
        "γ = 0 unstable for delays above 150 s (any K > β/N)".into(),
        "150 s".into(),
        format!(
            "π/(2β) = {} s",
            shown(number("gamma0-unstable", "π/(2β) [s]: longest constant delay with a stable K > β/N"), 5)
        ),
        match verdict("gamma0-unstable") {
            Some("refuted") => {
                "constant delays between 150 s and π/(2β) are stable for K just above β/N (see that section)".into()
            }
            Some(label) => format!("the γ = 0 check says: {label}"),
            None => "not run".into(),
        },
    ]);
    for row in &mut rows {
        let sound = sound_value(&row[0], &number);
        row.insert(3, sound);
    }
    pfc_verify::Table {
        caption: "Every number the paper states, beside this toolkit's".into(),
        header: vec![
            "quantity".into(),
            "paper".into(),
            "this toolkit".into(),
            "Theorem 2′ (sound)".into(),
            "how / why they differ".into(),
        ],
        rows,
    }
}

/// The sound (Theorem 2′) value beside a row of the paper-vs-toolkit table, from the
/// corrected checker's numbers: gains and intervals at τ̄ = 150 s (Example 1's delays), β = 0.01.
fn sound_value(quantity: &str, number: &dyn Fn(&str, &str) -> Option<f64>) -> String {
    use pfc_verify::verdict::sig;
    let id = "theorem2-corrected";
    let none_or = |v: Option<f64>, unit: &str| match v {
        None => "not computed (quick profile)".to_string(),
        Some(0.0) => "none certified".to_string(),
        Some(x) => format!("{}{unit}", sig(x, 4)),
    };
    if quantity.starts_with("minimum gain") {
        return "β/N (Ω′ has the same leading block)".into();
    }
    if let Some(rest) = quantity.strip_prefix("designed K, circle N = ") {
        let n = rest.split(',').next().unwrap_or("");
        let beta = if quantity.ends_with("β = 0.01") { "0.01" } else { "other" };
        return format!(
            "{} at τ̄ = 150 s",
            none_or(number(id, &format!("corrected design N={n} beta={beta} K")), " 1/s")
        );
    }
    if quantity.starts_with("designed K, 12 agents") && quantity.ends_with("β = 0.01") {
        return format!("{} at τ̄ = 150 s", none_or(number(id, "corrected design N=12 beta=0.01 K"), " 1/s"));
    }
    if let Some(rest) = quantity.strip_prefix("simulated δ of Example 1, N = ") {
        let n = rest.split(' ').next().unwrap_or("");
        let (k, run_k) = match n {
            "4" => ("5.0e-3", "5.0e-3"),
            "6" => ("3.3e-3", "3.3e-3"),
            _ => ("2.5e-3", "2.6e-3"),
        };
        let delta = number(id, &format!("circle N={n}, K={k} τ̄ = 150 s delta_prime_max [s]"));
        let beta = number(id, &format!("Example 1, N = {n}, K = {run_k} beta_max [1/s]"));
        return format!(
            "δ′_max at τ̄ = 150 s: {}; β certified on 120–180 s: {}",
            none_or(delta, " s"),
            none_or(beta, " 1/s")
        );
    }
    "—".into()
}
