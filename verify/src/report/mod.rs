//! The report's composition, above the claims: the registry of checkers (which claims, in
//! which order and part, [`registry`]), the runner that gives them one shared evidence per run,
//! and what stands above the claims' sections — the preamble, the summary's bracket
//! ([`summary`]), the paper-vs-toolkit table ([`paper_table`]) and the figures that draw
//! several claims at once — each read from the claims' typed findings ([`crate::findings`])
//! only. Rendering to Markdown and SVG is the command line's.

pub mod paper_table;
pub mod registry;
pub mod summary;

pub use paper_table::paper_vs_toolkit;
pub use registry::{claim_ids, part_of, Part, Progress, Silent};
pub use summary::Summary;

use crate::brackets::{delta_map_figure, rate_figure, summary_figure, Beside};
use crate::verdict::{ClaimReport, Profile, Table};

/// One part of the report with its claims, in the report's order.
#[derive(Debug, Clone)]
pub struct PartClaims<'a> {
    /// The part's heading.
    pub heading: &'static str,
    /// What the part holds, in one sentence.
    pub intro: &'static str,
    /// Its claims, in order.
    pub claims: Vec<&'a ClaimReport>,
}

/// The report's parts with their claims, in the report's order.
pub fn parts(claims: &[ClaimReport]) -> Vec<PartClaims<'_>> {
    Part::ALL
        .iter()
        .map(|&part| PartClaims {
            heading: part.heading(),
            intro: part.intro(),
            claims: claims.iter().filter(|c| part_of(&c.id) == part).collect(),
        })
        .collect()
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

/// The figures that draw several checkers' findings, completed once every checker has run:
/// the limits claim's δ map and β-against-K figure redrawn with Theorem 2′ and the paper's
/// Theorem 2 beside them, and the report's summary figure
/// ([`summary_figure`], file [`SUMMARY_FILE`](crate::brackets::SUMMARY_FILE)) added as the
/// limits claim's first figure. A run without the limits checker is left as it is.
pub fn complete_figures(claims: &mut [ClaimReport]) {
    let Some(limits) = claims.iter().find_map(|c| c.findings.limits()) else { return };
    let beside = Beside::of(claims);
    let figures = vec![summary_figure(limits, beside), delta_map_figure(limits, beside), rate_figure(limits, beside)];
    if let Some(c) = claims.iter_mut().find(|c| c.id == "limits") {
        c.figures = figures;
    }
}

/// Every checker run (verdicts settled) and the figures across claims completed.
pub fn run_all(profile: Profile, progress: &dyn Progress) -> Vec<ClaimReport> {
    let mut claims = registry::run_all(profile, progress);
    complete_figures(&mut claims);
    claims
}

/// The claim `id` alone, its checker run and its figures completed; `None` for an id no
/// checker reports ([`claim_ids`]).
pub fn run_one(id: &str, profile: Profile, progress: &dyn Progress) -> Option<ClaimReport> {
    let mut claim = registry::run_one(id, profile, progress)?;
    complete_figures(std::slice::from_mut(&mut claim));
    Some(claim)
}

/// The whole report above the rendering: the claims in their parts, the preamble, the
/// summary's bracket and the paper-vs-toolkit table, composed from the claims' findings.
#[derive(Debug, Clone)]
pub struct Composed<'a> {
    /// The parts with their claims.
    pub parts: Vec<PartClaims<'a>>,
    /// The modelling choices.
    pub preamble: String,
    /// The summary's bracket.
    pub summary: Summary,
    /// Every number the paper states, beside this toolkit's.
    pub paper: Table,
}

/// The report composed from `claims` (as [`run_all`] returns them): nothing here runs a
/// checker, everything is read from the claims' findings.
pub fn compose(claims: &[ClaimReport]) -> Composed<'_> {
    Composed {
        parts: parts(claims),
        preamble: preamble(),
        summary: summary::summary(claims),
        paper: paper_vs_toolkit(claims),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::findings::{CaseLimit, Computed, Findings, LimitsFindings, LinearisedCase, TheoremLFindings};

    fn claim(id: &str, findings: Findings) -> ClaimReport {
        let mut c = ClaimReport::new(id, id, "");
        c.findings = findings;
        c
    }

    fn fixture(theorem_l_delta: f64) -> Vec<ClaimReport> {
        let k = paper::EXAMPLE1[0].designed_gain;
        let limits = LimitsFindings {
            cases: vec![CaseLimit {
                n: 4,
                gain: k,
                tau_mean: None,
                upper: Some(70.0),
                equal_delays: Some(70.0),
                rigid_slower_than_beta: false,
            }],
            ..LimitsFindings::default()
        };
        let theorem_l = TheoremLFindings {
            cases: vec![LinearisedCase { n: 4, gain: k, tau_mean: None, delta: Computed::Certified(theorem_l_delta) }],
            ..TheoremLFindings::default()
        };
        vec![claim("limits", Findings::Limits(limits)), claim("theorem-l", Findings::TheoremL(theorem_l))]
    }

    use crate::paper;

    /// The summary is a function of the findings: a hand-made fixture (no checker runs) gives
    /// its numbers, a changed finding changes the cell, and no finding reads "not computed".
    #[test]
    fn the_summary_reads_only_the_claims_findings() {
        let claims = fixture(35.0);
        let c = compose(&claims);
        let zero = &c.summary.table.rows[0];
        assert_eq!(&zero[1..3], ["35.0 s", "70.0 s"], "Theorem L's δ and the proven end from the fixture");
        assert_eq!(zero[3], "0.50");
        assert!(
            c.summary.table.header[1].starts_with("Theorem L"),
            "one column per side offered: {:?}",
            c.summary.table.header
        );
        let claims = fixture(14.0);
        let changed = compose(&claims);
        assert_eq!(changed.summary.table.rows[0][1], "14.0 s");
        let empty = compose(&[]);
        assert!(empty.summary.table.rows.iter().all(|r| r[1].starts_with("not computed")));
        assert!(empty.summary.reconciliation.is_none());
        assert!(empty.parts.iter().all(|p| p.claims.is_empty()));
    }

    /// Without Theorem 2′'s findings the paper table's interval rows name no gain and no
    /// number (the NaN sentinel of old is gone): every side reads "not computed".
    #[test]
    fn interval_rows_without_findings_say_not_computed_and_never_nan() {
        let t = paper_vs_toolkit(&[]);
        let rows: Vec<&Vec<String>> = t.rows.iter().filter(|r| r[0].starts_with("simulated δ")).collect();
        assert_eq!(rows.len(), 3);
        for r in rows {
            assert!(r.iter().all(|c| !c.contains("NaN")), "{r:?}");
            assert!(r[3].starts_with("δ′_max at τ̄ = 150 s: not computed (quick profile); β certified"), "{}", r[3]);
            assert!(r[3].ends_with(": not computed (quick profile)"), "{}", r[3]);
            assert_eq!(r[4], "not computed (quick profile)");
        }
    }

    #[test]
    fn parts_put_each_claim_in_its_registry_part_in_the_claims_order() {
        let claims =
            [claim("theorem-l", Findings::None), claim("lemma1", Findings::None), claim("limits", Findings::None)];
        let p = parts(&claims);
        assert_eq!(p[0].claims.iter().map(|c| c.id.as_str()).collect::<Vec<_>>(), ["lemma1"]);
        assert_eq!(p[1].claims.iter().map(|c| c.id.as_str()).collect::<Vec<_>>(), ["theorem-l", "limits"]);
    }
}
