//! The sign of c⊥ in (8): which sign makes α_i of (8) the minimiser of `J_i`, and what the
//! printed sign does in closed loop.

use crate::evidence::scenarios;
use crate::verdict::{sig, ClaimReport, Counterexample, Figure, FigureKind, Profile, Tally, Verdict};
use pfc_models::controller::{alpha_double_sum, rot, wrap_angle, PerpConvention};
use pfc_models::initial::paper_random;
use pfc_models::summary::run_scenario;
use pfc_models::{Formation, Vec2};

/// `J_i(α)` by the double sum of its definition (not the factored form the simulator uses).
fn cost_by_definition(q: &[Vec2], f: &Formation, a: f64) -> f64 {
    let r = rot(a);
    let n = f.n();
    (0..n).flat_map(|k| (0..n).map(move |j| (k, j))).map(|(k, j)| (q[k] - q[j] - r * f.c(k, j)).norm_squared()).sum()
}

/// `argmin_α J_i(α)` by brute force: a 3600-point grid, then golden-section refinement.
fn argmin_by_search(q: &[Vec2], f: &Formation) -> f64 {
    let grid = 3600;
    let step = 2.0 * std::f64::consts::PI / grid as f64;
    let best = (0..grid)
        .map(|s| -std::f64::consts::PI + s as f64 * step)
        .min_by(|a, b| cost_by_definition(q, f, *a).total_cmp(&cost_by_definition(q, f, *b)));
    let (mut lo, mut hi) = (best.unwrap_or(0.0) - step, best.unwrap_or(0.0) + step);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if cost_by_definition(q, f, x1) < cost_by_definition(q, f, x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    0.5 * (lo + hi)
}

/// The worst angle error of (8) against the brute-force minimiser over random configurations.
pub fn worst_alpha_error(convention: PerpConvention, trials: usize) -> (f64, Vec<Vec2>, Formation) {
    let mut worst = (0.0, Vec::new(), Formation::twelve());
    for t in 0..trials {
        let f = if t % 2 == 0 { Formation::twelve() } else { Formation::circle(3 + t % 6, 6.0).expect("valid") };
        let q = paper_random(f.n(), 15.0, 1000 + t as u64).expect("valid");
        let m: Vec<Vec2> = q.iter().map(|qk| qk - q[0]).collect();
        let err = wrap_angle(alpha_double_sum(&m, &f, convention) - argmin_by_search(&q, &f)).abs();
        if err > worst.0 {
            worst = (err, q, f);
        }
    }
    worst
}

/// The c⊥ sign: (8) with each convention against a brute-force minimiser of `J_i`, and the
/// printed sign in closed loop.
pub fn check_perp_sign(profile: Profile) -> ClaimReport {
    let mut r = ClaimReport::new(
        "cperp",
        "(8) returns argmin J_i",
        "α_i of (8), with c⊥' = [c^y, −c^x] as printed, is the minimiser of J_i = Σ_k Σ_j ‖q_kj − R(α_i) c_kj‖² \
         (used in the proof of Theorem 2: ∂V/∂α_i = 0).",
    );
    let trials = profile.pick(20, 200);
    let (printed_err, printed_q, printed_f) = worst_alpha_error(PerpConvention::Printed, trials);
    let (corrected_err, _, _) = worst_alpha_error(PerpConvention::Corrected, trials);
    r.method = format!(
        "{trials} seeded random configurations (12-agent shape and circles of 3–8 agents, q_i uniform on a 15 m square); \
         α of (8) by its double sum against a brute-force minimiser of J_i (3600-point grid on (−π, π], then golden \
         section on the definition of J_i). Then Example 1 (N = 4) in closed loop with each sign."
    );
    r.show_real("worst |α of (8) − argmin J_i|, printed c⊥", printed_err, "rad");
    r.show_real("worst |α of (8) − argmin J_i|, corrected c⊥", corrected_err, "rad");

    let name = "example1-n4-gamma1";
    let mut file = scenarios::file(name);
    let corrected = run_scenario(&scenarios::build(&file));
    file.controller.convention = PerpConvention::Printed;
    file.name = Some(format!("{name}-printed-cperp"));
    let printed = run_scenario(&scenarios::build(&file));
    let mut series = Vec::new();
    let mut failed = Vec::new();
    for (label, key, run) in
        [("corrected c⊥ = [−c^y, c^x]", "corrected", &corrected), ("printed c⊥ = [c^y, −c^x]", "printed", &printed)]
    {
        match run {
            Ok((_, samples, summary)) => {
                r.show_real(format!("Example 1, N = 4: J(T)/J(0) with the {key} c⊥"), summary.final_cost_ratio, "");
                series.push((
                    label.to_string(),
                    samples.t.iter().copied().zip(samples.cost_ratio.iter().copied()).collect(),
                ));
            }
            Err(e) => failed.push(format!("the closed-loop run with the {key} sign failed: {e}")),
        }
    }
    r.figures.push(Figure {
        file: "cperp-cost.svg".into(),
        title: "Example 1, N = 4: J(t)/J(0) with each sign of c⊥".into(),
        x_label: "t [s]".into(),
        y_label: "J/J0".into(),
        log_y: true,
        kind: FigureKind::Lines,
        series,
    });
    let points: Vec<String> = printed_q.iter().map(|p| format!("[{:?}, {:?}]", p.x, p.y)).collect();
    let refutation = Counterexample {
        description: format!(
            "with the printed c⊥, (8) misses argmin J_i by {} rad (it returns −argmin); positions below, \
             formation of {} agents",
            sig(printed_err, 4),
            printed_f.n()
        ),
        parameters: [("positions".to_string(), points.join(", ")), ("agents".to_string(), printed_f.n().to_string())]
            .into_iter()
            .collect(),
        scenario: Some(file.to_toml()),
        replay: None,
    };
    r.verdict = perp_verdict(printed_err, corrected_err, refutation, &failed);
    r.key_number = format!(
        "printed sign misses argmin by up to {} rad; corrected sign within {} rad",
        sig(printed_err, 3),
        sig(corrected_err, 2)
    );
    r.notes.push(
        "J_i(α) = const − 2(cos α Σ q_kj'c_kj + sin α Σ q_kj' R(π/2) c_kj) is minimised at \
         α = atan2(Σ q_kj' R(π/2)c_kj, Σ q_kj' c_kj): the minimiser needs c⊥ = R(π/2)c = [−c^y, c^x]. \
         The printed c⊥ = −R(π/2)c returns −argmin. The toolkit simulates with the corrected sign by default; \
         the LMI of Theorem 2 is unaffected (c̄ enters it only through congruences that flip its sign)."
            .into(),
    );
    r.commands.push(scenarios::command(name));
    r
}

/// (8) is the minimiser of J_i up to this angle (rad): the brute-force search resolves 1e-9.
pub const ALPHA_TOLERANCE: f64 = 1e-6;

/// The c⊥ sign's verdict, decided once ([`Tally`]): false as printed when (8) with the printed
/// sign misses the minimiser, whatever else failed, and true corrected when the corrected sign
/// meets it (a refutation stays false as stated otherwise); inconclusive when the corrected sign misses it
/// too (the brute force would be wrong), an error is not finite, or a closed-loop run failed.
pub fn perp_verdict(printed_err: f64, corrected_err: f64, refutation: Counterexample, failed: &[String]) -> Verdict {
    let mut t = Tally::new();
    if printed_err > ALPHA_TOLERANCE {
        t.refute(refutation);
    }
    t.doubt_if(!(printed_err.is_finite() && corrected_err <= ALPHA_TOLERANCE), || {
        format!("the angle errors could not be trusted (printed {printed_err}, corrected {corrected_err} rad)")
    });
    t.doubt_if(!failed.is_empty(), || failed.join("; "));
    // a sign typo: the corrected c⊥ passes the same check
    let correction = (corrected_err <= ALPHA_TOLERANCE).then(|| {
        format!(
            "c⊥ = [−c^y, c^x] (the printed [c^y, −c^x] has the wrong sign): with it (8) returns argmin J_i within {} rad on every configuration (tolerance {ALPHA_TOLERANCE:e} rad).",
            sig(corrected_err, 2)
        )
    });
    t.decide().corrected_by(correction)
}
