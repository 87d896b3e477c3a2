//! The dual half of the rigorous checks (`docs/lmi-infeasibility.md`): a solve is called
//! infeasible only with a checked dual bound, the bound refuses multipliers that are not
//! admissible, and the δ brackets say which kind of upper end they have.

use pfc_analysis::lmi::decomposition::LmiSystem;
use pfc_analysis::lmi::theorem2::{decide, LmiData};
use pfc_analysis::lmi::units::Units;
use pfc_analysis::sdp::{prove_dual_bound, DualBoundFailure, Var};
use pfc_analysis::{
    lmi_settings, max_delay, DelayFrame, DesignProblem, Feasibility, Formulation, NotProvenReason, SearchOptions,
    Theorem, TheoremChoice, UpperEvidence,
};
use pfc_models::Formation;

const BETA: f64 = 0.01;

fn circle(n: usize) -> Formation {
    Formation::circle(n, 6.0).unwrap()
}

fn data(f: Formation, k: f64, delta: f64, theorem: Theorem) -> LmiData {
    let h = f.assumption1_sum_at_target();
    LmiData::new(f, k, BETA, delta, h).unwrap().with_theorem(theorem, 0.0).unwrap()
}

/// The SDP of a point, its solver outcome's duals, and the margin variable.
fn solved(
    d: &LmiData,
    formulation: Formulation,
) -> (pfc_analysis::sdp::SdpProblem, pfc_analysis::sdp::DualSolution, Var) {
    let system = LmiSystem::build(&Units::natural(d).scale(d).unwrap(), formulation).unwrap();
    let sdp = system.to_sdp();
    let duals = sdp.solve(&lmi_settings()).duals().expect("a usable outcome").clone();
    (sdp, duals, Var(system.vars.margin.0))
}

/// At K < β/N the margin problem's supremum is only just below 0 (the blocks' obstruction,
/// `(2µβ − 2µKN)I + K²N²S_a ⪰ K²N²S_a`, vanishes as S_a → 0), so the dual value D ≈ t* is
/// tiny: the solver's default tolerances (1e-8) are needed to prove it negative with a box
/// radius R above 1 (nondimensional); the searches' looser `lmi_settings` may leave it not proven.
#[test]
fn dual_bound_proves_infeasible_below_beta_over_n() {
    let settings = pfc_analysis::sdp::SdpSettings::default();
    let mut report = Vec::new();
    let mut unproven = Vec::new();
    for theorem in [Theorem::Paper, Theorem::Corrected] {
        for (n, formulation) in [(4, Formulation::Decomposed), (6, Formulation::Decomposed), (4, Formulation::Full)] {
            for factor in [0.5, 0.9] {
                let k = factor * BETA / n as f64;
                let d = decide(&data(circle(n), k, 1.0, theorem), formulation, &settings).unwrap();
                assert!(!d.is_proven_feasible());
                let case = format!("{theorem} N = {n} {formulation:?} K = {factor}β/N");
                match &d.outcome {
                    Feasibility::ProvenInfeasible { bound } => {
                        assert!(bound.constant_upper < 0.0 && bound.radius > 0.0, "{bound:?}");
                        report.push(format!("{case}: t* = {:.3e}, R = {:.3e}", d.solver_margin, bound.radius));
                    }
                    other => unproven.push(format!("{case}: t* = {:.3e}, {other:?}", d.solver_margin)),
                }
            }
        }
    }
    println!("{}", report.join("\n"));
    assert!(unproven.is_empty(), "{}\nproven:\n{}", unproven.join("\n"), report.join("\n"));
}

#[test]
fn dual_bound_refuses_a_certificate_with_a_non_psd_z() {
    let d = data(circle(4), 0.9 * BETA / 4.0, 1.0, Theorem::Paper);
    let (sdp, duals, margin) = solved(&d, Formulation::Decomposed);
    assert!(prove_dual_bound(&sdp, &duals, margin).unwrap().excludes_nonnegative_margin());
    // the block with the largest dual matrix: flipping its sign must be caught
    let block = (0..duals.lmi.len()).max_by(|&a, &b| duals.lmi[a].norm().total_cmp(&duals.lmi[b].norm())).unwrap();
    let mut tampered = duals.clone();
    tampered.lmi[block] = -&tampered.lmi[block];
    let err = prove_dual_bound(&sdp, &tampered, margin).unwrap_err();
    assert!(matches!(err, DualBoundFailure::NotPsd { block: b, .. } if b == block), "{err}");
    // a negative diagonal entry alone (an indefinite Z) too
    let mut tampered = duals.clone();
    let z = &mut tampered.lmi[block];
    z[(0, 0)] = -z.norm();
    assert!(matches!(prove_dual_bound(&sdp, &tampered, margin), Err(DualBoundFailure::NotPsd { .. })));
}

#[test]
fn dual_bound_is_not_proven_for_a_feasible_problem() {
    let d = data(circle(4), 2.0 * BETA / 4.0, 10.0, Theorem::Paper);
    let (sdp, duals, margin) = solved(&d, Formulation::Decomposed);
    let err = prove_dual_bound(&sdp, &duals, margin).unwrap_err();
    assert!(matches!(err, DualBoundFailure::ConstantNotNegative { constant_upper } if constant_upper > 0.0), "{err}");
    assert!(decide(&d, Formulation::Decomposed, &lmi_settings()).unwrap().is_proven_feasible());
}

/// The dual check runs only when the primal is not proven: at a feasible point nothing
/// infeasible is claimed, and above δ_max the outcome is one of the two typed non-proofs.
#[test]
fn delta_bracket_upper_end_is_proven_or_labelled_not_proven() {
    let options = SearchOptions::default();
    for theorem in [Theorem::Paper, Theorem::Corrected] {
        let choice = match theorem {
            Theorem::Paper => TheoremChoice::Paper(None),
            Theorem::Corrected => TheoremChoice::Corrected(DelayFrame::TauLo(0.0)),
        };
        let p = DesignProblem::new(circle(4), BETA, None, choice).unwrap();
        let r = max_delay(&p, 2.0 * BETA / 4.0, &options, &mut |_| {}).unwrap();
        assert!(r.delta_max().unwrap_or(0.0) > 0.0 && r.certificate().cloned().is_some());
        let up = r.upper_end.as_ref().expect("the fast search brackets δ_max");
        assert!(up.delta > r.delta_max().unwrap());
        let json = serde_json::to_value(&r).unwrap();
        let outcome = json["upper_end"]["evidence"]["outcome"].as_str().unwrap();
        match &up.evidence {
            UpperEvidence::ProvenInfeasible { bound } => {
                assert_eq!(outcome, "proven_infeasible");
                assert!(bound.constant_upper < 0.0 && bound.radius > 0.0);
            }
            UpperEvidence::NotProven { why } => {
                assert_eq!(outcome, "not_proven");
                assert!(!why.to_string().is_empty());
            }
        }
        // below β/N nothing is feasible; the upper end is proven, or not proven by the dual
        // bound (with its failure): never a certificate, never an unlabelled "infeasible"
        let below = max_delay(&p, 0.5 * BETA / 4.0, &options, &mut |_| {}).unwrap();
        assert_eq!(below.delta_max().unwrap_or(0.0), 0.0);
        assert!(below.certificate().cloned().is_none());
        match below.upper_end.expect("probed").evidence {
            UpperEvidence::ProvenInfeasible { bound } => assert!(bound.constant_upper < 0.0),
            UpperEvidence::NotProven { why } => {
                assert!(matches!(why, NotProvenReason::DualBoundNotProven { .. }), "{why:?}")
            }
        }
    }
}

#[test]
fn a_point_outside_the_frame_is_not_proven_with_that_reason() {
    let p = DesignProblem::corrected(circle(4), BETA, None, DelayFrame::TauMean(1.0)).unwrap();
    assert!(p.at(2.0 * BETA / 4.0, 3.0).unwrap().is_none());
    let d = pfc_analysis::Decision::outside_frame();
    assert_eq!(d.outcome, Feasibility::NotProven { why: NotProvenReason::OutsideFrame });
    assert!(!d.is_proven_feasible() && !d.is_proven_infeasible());
}

/// The dual check runs in the searches at every probe with t* ≤ 0: it must cost far less than
/// the solve (Theorem 2 at K = 2β/N, δ = 80 s, above δ_max; N = 8 circle and N = 12 twelve).
#[test]
fn dual_check_costs_well_under_the_solve_at_n_8_and_12() {
    use std::time::Instant;
    for f in [circle(8), Formation::twelve()] {
        let n = f.n();
        let d = data(f, 2.0 * BETA / n as f64, 80.0, Theorem::Paper);
        let system = LmiSystem::build(&Units::natural(&d).scale(&d).unwrap(), Formulation::Decomposed).unwrap();
        let sdp = system.to_sdp();
        let start = Instant::now();
        let out = sdp.solve(&lmi_settings());
        let solve = start.elapsed().as_secs_f64();
        let duals = out.duals().unwrap().clone();
        let margin = Var(system.vars.margin.0);
        let start = Instant::now();
        let reps = 5;
        for _ in 0..reps {
            std::hint::black_box(prove_dual_bound(&sdp, &duals, margin).ok());
        }
        let dual = start.elapsed().as_secs_f64() / reps as f64;
        let bound = prove_dual_bound(&sdp, &duals, margin);
        println!(
            "N = {n}: solve {solve:.3} s, dual check {:.2} ms, t* = {:?}, {bound:?}",
            1e3 * dual,
            out.x().map(|x| x[margin.0])
        );
        assert!(dual < 0.1 * solve, "N = {n}: dual check {dual} s vs solve {solve} s");
    }
}
