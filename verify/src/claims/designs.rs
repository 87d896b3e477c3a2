//! Algorithm 2's designs for Section 6's formations, beside the gains the paper prints.

use crate::command::Command;
use crate::findings::{DesignedGain, Findings};
use crate::paper;
use crate::verdict::{sig, ClaimReport, Profile, Table, Tally, Verdict};
use pfc_analysis::{synthesize, Algorithm, DesignProblem, SearchOptions};
use pfc_models::Formation;

/// The label of Example 2's shape, which is the toolkit's own.
pub const EXAMPLE2_LABEL: &str = "12 agents (shape differs)";

/// The designs Section 6 prints for Algorithm 2 ([`paper::EXAMPLE1`], [`paper::EXAMPLE2`]):
/// (formation label, formation, β, K).
fn paper_gains() -> Vec<(String, Formation, f64, f64)> {
    let circles = paper::EXAMPLE1.iter().map(|c| {
        let f = Formation::circle(c.n, paper::EXAMPLE1_RADIUS).expect("valid");
        (format!("circle N = {}", c.n), f, paper::EXAMPLE1_BETA, c.designed_gain)
    });
    let twelve =
        paper::EXAMPLE2.iter().map(|d| (EXAMPLE2_LABEL.to_string(), Formation::twelve(), d.beta, d.designed_gain));
    circles.chain(twelve).collect()
}

/// Designed gains against the paper's.
pub fn check_gains(profile: Profile) -> ClaimReport {
    let [a, b, c] = paper::EXAMPLE1.map(|c| paper::printed(c.designed_gain));
    let [d, e] = paper::EXAMPLE2;
    let statement = format!(
        "Algorithm 2 gives K = {a}, {b}, {c} for the circles N = 4, 6, 8 (β = {}), and K = {} (β = {}), {} (β = {}) \
         for Example 2's 12-agent shape.",
        paper::EXAMPLE1_BETA,
        paper::printed(d.designed_gain),
        d.beta,
        paper::printed(e.designed_gain),
        e.beta
    );
    let mut r = ClaimReport::new("designs", "Designed gains (Algorithm 2)", &statement);
    let mut t = Table {
        caption: "Paper vs this toolkit (fast search, decomposed LMI, H = Σ‖c_ji‖²; every δ_max rigorously certified)"
            .into(),
        header: vec![
            "formation".into(),
            "β".into(),
            "paper: K".into(),
            "ours: K".into(),
            "difference".into(),
            "ours: δ_max at our K [s]".into(),
            "ours: 2β/N".into(),
            "LMI solves".into(),
        ],
        rows: vec![],
    };
    let mut worst = 0.0_f64;
    let mut failures = Vec::new();
    let mut designs = Vec::new();
    // Largest |K / (2β/N) − 1| and the range of δ_max·2β over the designs: the pattern every design follows.
    let (mut off_two_beta_over_n, mut delta_times_2beta) = (0.0_f64, (f64::INFINITY, 0.0_f64));
    for (name, f, beta, paper_k) in paper_gains().into_iter().take(profile.pick(1, 5)) {
        let problem = DesignProblem::paper(f.clone(), beta, None).expect("valid");
        let rep = match synthesize(
            &problem,
            &SearchOptions { algorithm: Algorithm::Fast, ..SearchOptions::default() },
            &mut |_| {},
        ) {
            Ok(rep) => rep,
            Err(e) => {
                failures.push(format!("{name}, β = {beta}: {e}"));
                continue;
            }
        };
        let (Some(k), Some(delta_max)) = (rep.k, rep.delta_max()) else {
            failures.push(format!("{name}, β = {beta}: no gain certified"));
            continue;
        };
        let diff = (k - paper_k) / paper_k;
        if name != EXAMPLE2_LABEL {
            worst = worst.max(diff.abs());
        }
        off_two_beta_over_n = off_two_beta_over_n.max((k * f.n() as f64 / (2.0 * beta) - 1.0).abs());
        let scaled = delta_max * 2.0 * beta;
        delta_times_2beta = (delta_times_2beta.0.min(scaled), delta_times_2beta.1.max(scaled));
        t.rows.push(vec![
            name.clone(),
            format!("{beta}"),
            sig(paper_k, 2),
            sig(k, 4),
            format!("{:+.1} %", 100.0 * diff),
            crate::verdict::plain(delta_max, 3),
            sig(2.0 * beta / f.n() as f64, 4),
            rep.lmi_solves.to_string(),
        ]);
        designs.push(DesignedGain { n: f.n(), beta, k, delta_max });
    }
    let designs_made = designs.len();
    r.findings = Findings::Designs(designs);
    r.tables.push(t);
    r.show_real("largest relative gap to the paper's K (circles)", worst, "");
    r.show_real("largest |K / (2β/N) − 1|", off_two_beta_over_n, "");
    r.verdict = gains_verdict(&failures, designs_made, worst);
    // its numbers are Theorem 2's LMI: settled against that claim's verdict (verdict::settle)
    r.rests_on = Some("theorem2".into());
    let pattern = if off_two_beta_over_n <= 0.01 { "; ours are K = 2β/N" } else { "" };
    r.key_number = format!("circles: within {:.1} % of the paper's gains{pattern}", 100.0 * worst);
    r.method = "The fast gain search (Brent on K over δ_max(K), each δ_max a bisection on rigorously checked \
                certificates) at β = 0.01 (and 0.1 for the 12-agent shape). The 12-agent rows are recorded, not \
                compared: the paper's shape is only drawn."
        .into();
    let k_tolerance = SearchOptions { algorithm: Algorithm::Fast, ..SearchOptions::default() }.fast.k_tolerance;
    let within = if off_two_beta_over_n < k_tolerance {
        format!("equals K = 2β/N to the gain search's resolution ({} %)", 100.0 * k_tolerance)
    } else {
        format!(
            "lies within {:.1} % of K = 2β/N (the gain search resolves K to {} %)",
            100.0 * off_two_beta_over_n,
            100.0 * k_tolerance
        )
    };
    r.notes.push(format!(
        "Every design found here {within}, and δ_max · 2β lies in [{}, {}] (δ_max ≈ 1/(2β) when both ends are near 1). The δ_max here is at our designed K; the Theorem 2 section's is at the paper's K.",
        sig(delta_times_2beta.0, 3),
        sig(delta_times_2beta.1, 3)
    ));
    r.commands.push(Command::pfc(["synthesize", "--n", "4", "--beta", "0.01", "--theorem", "paper"]));
    r.commands.push(Command::pfc(["synthesize", "--shape", "twelve", "--beta", "0.1", "--theorem", "paper"]));
    r
}

/// The designed gains' verdict, decided once ([`Tally`]): inconclusive when a synthesis
/// failed, nothing was designed, or a circle's K differs from the paper's by more than 15 %
/// (the paper's H is unknown, so a difference cannot refute it); verified otherwise.
pub fn gains_verdict(failures: &[String], designs: usize, worst_relative_gap: f64) -> Verdict {
    let mut t = Tally::new();
    t.doubt_if(!failures.is_empty(), || format!("synthesis failed: {}", failures.join("; ")));
    t.doubt_if(designs == 0, || "no design was computed".into());
    t.doubt_if(worst_relative_gap.is_nan() || worst_relative_gap > 0.15, || {
        format!("designed K differs from the paper's by {:.0} %", 100.0 * worst_relative_gap)
    });
    t.decide()
}
