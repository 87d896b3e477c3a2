//! Unit tests of the assembly against Clarabel's PSD-cone format.

use super::solve::{assemble, smat, svec_index};
use super::*;

#[test]
fn svec_order_is_clarabels_upper_triangle_by_columns() {
    // Clarabel: for col in 0..n { for row in 0..=col { idx += 1 } }.
    let mut idx = 0;
    for j in 0..6 {
        for i in 0..=j {
            assert_eq!(svec_index(i, j), idx);
            idx += 1;
        }
    }
}

#[test]
fn lmi_rows_are_minus_scaled_svec_and_b_is_svec_f0() {
    let mut p = SdpProblem::new();
    let x = p.add_var();
    let y = p.add_var();
    let mut l = Lmi::new(3);
    l.constant(0, 0, 2.0);
    l.constant(2, 1, 0.5); // (1,2) entry
    l.term(0, 2, x, 3.0);
    l.term(2, 0, x, 1.0); // accumulates with the previous one
    l.term(1, 1, y, -4.0);
    p.add_psd(l);
    p.add_eq(&[(y, 1.0)], 7.0);
    let a = assemble(&p).unwrap();
    // Row 0 is the equality; the cone starts at row 1.
    assert_eq!(a.lmi_rows, vec![1]);
    assert_eq!(a.b.len(), 1 + 6);
    assert_eq!(a.b[0], 7.0);
    let s2 = std::f64::consts::SQRT_2;
    let mut expect_b = [0.0; 6];
    expect_b[svec_index(0, 0)] = 2.0;
    expect_b[svec_index(1, 2)] = 0.5 * s2;
    assert_eq!(&a.b[1..], &expect_b[..]);
    // Column of x: only (0,2) with -(3+1)·√2; column of y: eq row 1.0 and (1,1) with +4.
    assert_eq!(a.a.colptr, vec![0, 1, 3]);
    assert_eq!(a.a.rowval, vec![1 + svec_index(0, 2), 0, 1 + svec_index(1, 1)]);
    assert_eq!(a.a.nzval, vec![-4.0 * s2, 1.0, 4.0]);
}

#[test]
fn smat_inverts_svec_scaling() {
    let z = smat(2, &[1.0, std::f64::consts::SQRT_2 * 3.0, 5.0]);
    assert_eq!(z[(0, 0)], 1.0);
    assert!((z[(0, 1)] - 3.0).abs() < 1e-15 && (z[(1, 0)] - 3.0).abs() < 1e-15);
    assert_eq!(z[(1, 1)], 5.0);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let mut p = SdpProblem::new();
    assert_eq!(p.validate(), Err(SdpError::Empty("no variables")));
    let x = p.add_var();
    assert_eq!(p.validate(), Err(SdpError::Empty("no constraints")));
    let mut l = Lmi::new(2);
    l.term(0, 5, x, 1.0);
    p.add_psd(l);
    assert!(matches!(p.validate(), Err(SdpError::IndexOutOfRange { i: 0, j: 5, dim: 2 })));
    assert!(matches!(p.solve(&SdpSettings::default()), SdpOutcome::Failed { .. }));

    let mut p = SdpProblem::new();
    let x = p.add_var();
    let mut l = Lmi::new(2);
    l.term(0, 1, x, f64::NAN);
    p.add_psd(l);
    assert!(matches!(p.validate(), Err(SdpError::NonFinite { .. })));

    let mut p = SdpProblem::new();
    let x = p.add_var();
    p.add_le(&[(Var(7), 1.0)], 1.0);
    p.minimize(&[(x, 1.0)]);
    assert!(matches!(p.validate(), Err(SdpError::VarOutOfRange { var: 7, .. })));

    let mut p = SdpProblem::new();
    let s = p.add_sym(2);
    assert_eq!(s.entry(3, 0), Var::INVALID);
    let mut l = Lmi::new(2);
    l.term(0, 0, s.entry(3, 0), 1.0);
    p.add_psd(l);
    assert!(p.validate().is_err());

    let mut l = Lmi::new(4);
    let s = SdpProblem::new().add_sym(2);
    l.sym_block(1, 2, &s, 1.0); // overlaps the diagonal
    assert!(matches!(l.error(), Some(SdpError::BlockOverlapsDiagonal { .. })));
    let mut l = Lmi::new(4);
    l.sym_block(3, 0, &s, 1.0);
    assert!(matches!(l.error(), Some(SdpError::BlockOutOfRange { .. })));
    assert!(matches!(Lmi::new(0).error(), Some(SdpError::EmptyLmi)));

    let mut p = SdpProblem::new();
    let x = p.add_var();
    p.add_le(&[(x, 1.0)], 1.0);
    let bad = SdpSettings { tol_feas: f64::NAN, ..SdpSettings::default() };
    assert!(matches!(p.solve(&bad), SdpOutcome::Failed { .. }));
}

#[test]
fn sym_block_off_diagonal_places_s_and_its_transpose() {
    let mut p = SdpProblem::new();
    let s = p.add_sym(2);
    let mut l = Lmi::new(4);
    l.sym_block(0, 2, &s, 2.0);
    let x: Vec<f64> = (1..=3).map(f64::from).collect(); // s00 = 1, s01 = 2, s11 = 3
    let m = l.evaluate(&x).unwrap();
    let sv = s.value(&x).unwrap();
    for i in 0..2 {
        for j in 0..2 {
            assert_eq!(m[(i, 2 + j)], 2.0 * sv[(i, j)]);
            assert_eq!(m[(2 + j, i)], 2.0 * sv[(i, j)]);
            assert_eq!(m[(i, j)], 0.0);
            assert_eq!(m[(2 + i, 2 + j)], 0.0);
        }
    }
    let mut d = Lmi::new(3);
    d.sym_block(1, 1, &s, -1.0);
    let m = d.evaluate(&x).unwrap();
    assert_eq!(m[(1, 2)], -2.0);
    assert_eq!(m[(2, 1)], -2.0);
    assert_eq!(m[(2, 2)], -3.0);
}

#[test]
fn unused_variables_are_fixed_at_zero_and_stats_count_cones() {
    let mut p = SdpProblem::new();
    let unused = p.add_var();
    let x = p.add_var();
    let mut l = Lmi::new(1);
    l.term(0, 0, x, 1.0);
    l.constant(0, 0, -1.0); // x - 1 >= 0, a 1x1 PSD cone
    p.add_psd(l);
    p.minimize(&[(x, 1.0)]);
    let st = p.assembly_stats().unwrap();
    assert_eq!((st.rows, st.columns, st.nonzeros, st.psd_cones, st.kkt_block_entries), (1, 1, 1, 1, 1));
    let out = p.solve(&SdpSettings::default());
    let SdpOutcome::Solved { x: sol, primal, .. } = &out else { panic!("{}", out.status()) };
    assert_eq!(sol[unused.0], 0.0);
    assert!((sol[x.0] - 1.0).abs() < 1e-7 && (primal - 1.0).abs() < 1e-7);
    // An unused variable with a cost: unbounded, reported as Failed.
    p.minimize(&[(x, 1.0), (unused, 1.0)]);
    assert!(matches!(p.solve(&SdpSettings::default()), SdpOutcome::Failed { .. }));
}
