//! Assumption 1 along the simulated trajectories, for the H the analysis uses by default.

use crate::evidence::scenarios;
use crate::verdict::{sig, ClaimReport, Counterexample, Profile, Table, Tally, Verdict};
use pfc_models::metrics::{alignment_sums, assumption1_sum, assumption1_sum_in_frame};
use pfc_models::summary::run_scenario;

/// Assumption 1's verdict, decided once ([`Tally`]): the toolkit's reading (H = Σ‖c_ji‖²)
/// fails when the smallest own-frame sum over the runs measured falls below H, whatever else
/// failed; the claim as stated ("for some H > 0") still holds on these runs when that smallest
/// sum stays positive, with H up to it (*holds; stricter reading fails*); a sum reaching zero
/// refutes it as stated. Inconclusive when a run failed or none was measured.
pub fn assumption1_verdict(worst_ratio: f64, refutation: Counterexample, failed: &[String]) -> Verdict {
    let mut t = Tally::new();
    if worst_ratio < 1.0 {
        t.refute(refutation);
    }
    t.doubt_if(!failed.is_empty(), || format!("runs failed: {}", failed.join("; ")));
    t.doubt_if(!worst_ratio.is_finite(), || "no run was measured".into());
    let holds = (worst_ratio > 0.0 && worst_ratio.is_finite()).then(|| {
        format!(
            "on every shipped run the own-frame sum stays ≥ {} × Σ‖c_ji‖² > 0, so \"|Σ q_ji' c_ji| ≥ H > 0\" holds along them with any H ≤ {} H₀ (H₀ = Σ‖c_ji‖²); it fails at the default H = H₀ that the toolkit's LMI reads.",
            sig(worst_ratio, 2),
            sig(worst_ratio, 2)
        )
    });
    t.decide().holding_as_stated(holds)
}

/// Assumption 1 along the Section 6 runs for `H = Σ_j Σ_i ‖c_ji‖²` (the analysis's default).
pub fn check_assumption1(profile: Profile) -> ClaimReport {
    let mut r = ClaimReport::new(
        "assumption1",
        "Assumption 1 along trajectories",
        "|Σ_j Σ_i q_ji' c_ji| ≥ H > 0 for all t ≥ 0 (used for the gain claim (20) and hence Theorem 2).",
    );
    let names: Vec<&str> = scenarios::SECTION6
        .iter()
        .map(|(n, _)| *n)
        .filter(|n| n.ends_with("gamma1"))
        .take(profile.pick(2, 6))
        .collect();
    let mut table = Table {
        caption: "Smallest Assumption-1 sum along each predictor run, relative to H = Σ‖c_ji‖²".into(),
        header: vec![
            "scenario".into(),
            "H [m²]".into(),
            "min global-frame sum / H".into(),
            "min own-frame sum / H (worst agent)".into(),
            "min rotation-invariant |S| / H".into(),
        ],
        rows: vec![],
    };
    let (mut worst_ratio, mut worst_run) = (f64::INFINITY, names[0]);
    let mut failed = Vec::new();
    for name in &names {
        let sc = scenarios::build(&scenarios::file(name));
        let tr = match run_scenario(&sc) {
            Ok((tr, _, _)) => tr,
            Err(e) => {
                failed.push(format!("{name}: {e}"));
                let dash = || "—".to_string();
                table.rows.push(vec![name.to_string(), dash(), dash(), format!("run failed: {e}"), dash()]);
                continue;
            }
        };
        let f = &sc.system.formation;
        let h = f.assumption1_sum_at_target();
        let (mut global, mut own, mut invariant) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        for k in (0..=tr.steps()).step_by(10) {
            let q = tr.positions(k);
            global = global.min(assumption1_sum(&q, f).abs());
            for &theta in sc.system.frames.angles() {
                own = own.min(assumption1_sum_in_frame(&q, f, theta).abs());
            }
            let (x, y) = alignment_sums(&q, f);
            invariant = invariant.min(x.hypot(y));
        }
        if own / h < worst_ratio {
            (worst_ratio, worst_run) = (own / h, name);
        }
        table.rows.push(vec![name.to_string(), sig(h, 4), sig(global / h, 3), sig(own / h, 3), sig(invariant / h, 3)]);
    }
    r.tables.push(table);
    r.method = "The shipped Section 6 predictor runs, sampled every 10 steps: the sum in the global frame, in each \
                agent's own frame (what agent i could evaluate), and its rotation-invariant magnitude \
                |S| = |(Σ q'c, Σ q'R(π/2)c)| = max over frames."
        .into();
    let refutation = Counterexample {
        description: format!(
            "along {} the own-frame Assumption-1 sum drops to {} × H with H = Σ‖c_ji‖²: Assumption 1 does not \
             hold for the H the analysis uses by default; only H below the minimum of each run is justified",
            worst_run,
            sig(worst_ratio, 3)
        ),
        parameters: [("H".to_string(), "sum of ‖c_ji‖² over ordered pairs".to_string())].into_iter().collect(),
        scenario: Some(scenarios::file(worst_run).to_toml()),
        replay: None,
    };
    r.verdict = assumption1_verdict(worst_ratio, refutation, &failed);
    r.key_number = format!(
        "holds for H ≤ {} H₀ on every shipped run (smallest own-frame sum); fails at the default H = H₀ = Σ‖c_ji‖²",
        sig(worst_ratio, 2)
    );
    r.notes.push(
        "In a frame turned by θ the sum at the target shape is cos(α − θ)·Σ‖c_ji‖²: it equals the default H only \
         when the formation ends exactly aligned with that frame, so Assumption 1 with that H fails in general; \
         the LMI's H must be read as a lower bound of the sum along the run, and the report shows the sensitivity \
         of δ_max to smaller H."
            .into(),
    );
    // the runs are Section 6's (quoted there); the counterexample's replay line replays the worst
    r.commands.push(crate::command::Command::test("pfc-verify", "assumption1_with_default_h"));
    r
}
