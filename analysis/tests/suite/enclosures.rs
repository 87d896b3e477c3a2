//! The trusted base under test: every operation of `Ball`, `BallMatrix`, `CBall`, `CBallMatrix`
//! and `elementary` encloses the exact value, judged by exact rational and outward-rounded
//! fixed-point arithmetic (`reference`), at random points of the operand balls; and the
//! judgement is sharp enough to catch a radius one ulp short of the true error or an operation
//! that forgets a rounding term. Fixed seed: the same cases every run.

use super::reference::{self as exact, ball_holds, ball_holds_q, disc_holds, disc_holds_q, q, Iv, Q};
use nalgebra::{Complex, DMatrix};
use num_traits::{One, Signed, Zero};
use pfc_analysis::gains::{lambda_gain_ball, omega_gain_ball};
use pfc_analysis::linear::nominal::reciprocal;
use pfc_analysis::linear::scalar::ExpSum;
use pfc_analysis::rigorous::ball::{Ball, BallMatrix};
use pfc_analysis::rigorous::cball::{CBall, CBallMatrix};
use pfc_analysis::rigorous::elementary::{self, LN2_HI, LN2_LO, LN2_RESIDUAL};
use pfc_analysis::rigorous::elementary::{PIO2_1, PIO2_2, PIO2_3, PIO2_3T, PIO2_RESIDUAL};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};

fn config(cases: u32) -> Config {
    Config { cases, rng_seed: RngSeed::Fixed(25), failure_persistence: None, ..Config::default() }
}

/// Floats of every sign and of magnitudes `2^{−40}` to `2^{40}` (and zero).
fn float() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        12 => (-1.0f64..1.0, -40i32..40).prop_map(|(m, e)| m * 2f64.powi(e)),
    ]
}

/// A ball: a float midpoint, a radius 0, relative (`2^{−52}` to `2^{−4}` of |mid|) or
/// absolute, and a point of it, `mid + t rad` with t a dyadic in [−1, 1] (exact, rational).
fn ball() -> impl Strategy<Value = (Ball, Q)> {
    (float(), prop_oneof![Just(0i32), -52i32..-4], prop_oneof![Just(0.0), 1e-12f64..1e-3], -64i64..=64).prop_map(
        |(mid, rel, abs, t)| {
            let rad = if rel == 0 { abs } else { mid.abs() * 2f64.powi(rel) + abs };
            let point = q(mid) + q(rad) * Q::new(t.into(), 64.into());
            (Ball { mid, rad }, point)
        },
    )
}

/// A disc and a point of it: `mid + rad (t₁ + i t₂)`, `t₁² + t₂² ≤ 1` on a dyadic grid.
fn disc() -> impl Strategy<Value = (CBall, Q, Q)> {
    (float(), float(), prop_oneof![Just(0.0), 1e-12f64..1e-2], -16i64..=16, -16i64..=16)
        .prop_filter("the point lies in the unit disc", |(_, _, _, a, b)| a * a + b * b <= 256)
        .prop_map(|(re, im, rad, a, b)| {
            let (x, y) = (q(re) + q(rad) * Q::new(a.into(), 16.into()), q(im) + q(rad) * Q::new(b.into(), 16.into()));
            (CBall::disc(Complex::new(re, im), rad), x, y)
        })
}

fn holds(ball: Ball, x: &Q) -> Result<(), TestCaseError> {
    prop_assert!(ball_holds_q(ball.mid, ball.rad, x), "{ball:?} misses {}", x.to_string());
    Ok(())
}

fn holds_iv(ball: Ball, x: &Iv) -> Result<(), TestCaseError> {
    prop_assert!(ball_holds(ball.mid, ball.rad, x), "{ball:?} misses [{}, {}]", x.lo(), x.hi());
    Ok(())
}

fn cholds(b: CBall, x: &Q, y: &Q) -> Result<(), TestCaseError> {
    prop_assert!(disc_holds_q((b.mid.re, b.mid.im), b.rad, x, y), "{b:?} misses ({x}, {y})");
    Ok(())
}

fn cholds_iv(b: CBall, re: &Iv, im: &Iv) -> Result<(), TestCaseError> {
    prop_assert!(
        disc_holds((b.mid.re, b.mid.im), b.rad, re, im),
        "{b:?} misses [{}, {}] × [{}, {}]",
        re.lo(),
        re.hi(),
        im.lo(),
        im.hi()
    );
    Ok(())
}

/// `e^{x + iy}` for exact rationals, as a box.
fn cexp(x: &Q, y: &Q) -> (Iv, Iv) {
    let e = exact::exp(&Iv::from_q(x));
    let (s, c) = exact::sin_cos(&Iv::from_q(y));
    (e.mul(&c), e.mul(&s))
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn ball_sum_difference_product_and_exact_quotient_enclose_every_point_result(
        (a, x) in ball(), (b, y) in ball(), d in float().prop_filter("non-zero", |d| *d != 0.0)
    ) {
        holds(a + b, &(&x + &y))?;
        holds(a - b, &(&x - &y))?;
        holds(a * b, &(&x * &y))?;
        holds(-a, &(-x.clone()))?;
        holds(a.div_exact(d), &(&x / q(d)))?;
    }

    #[test]
    fn ball_sqrt_encloses_the_root_of_every_point((a, x) in ball()) {
        prop_assume!(x >= Q::zero());
        holds_iv(a.sqrt(), &exact::sqrt(&x))?;
    }

    #[test]
    fn ball_exp_encloses_e_to_every_point_of_the_ball(
        (m, rel, t) in (-745.0f64..709.0, prop_oneof![Just(0i32), -52i32..-2], -8i64..=8)
    ) {
        let rad = if rel == 0 { 0.0 } else { 2f64.powi(rel) };
        let x = q(m) + q(rad) * Q::new(t.into(), 8.into());
        holds_iv(Ball { mid: m, rad }.exp(), &exact::exp(&Iv::from_q(&x)))?;
    }

    #[test]
    fn exp_of_small_and_extreme_arguments_is_enclosed_and_sharp(
        x in prop_oneof![float(), -800.0f64..-700.0, 700.0f64..=708.0]
    ) {
        prop_assume!(x.abs() < 1000.0);
        let e = elementary::exp(x);
        holds_iv(e, &exact::exp(&Iv::from_f64(x)))?;
        if x >= -700.0 {
            // a few units of roundoff: the Horner steps, the reduction and the remainder
            prop_assert!(e.rad <= 8.0 * f64::EPSILON / 2.0 * e.mid, "{e:?}: not sharp");
        }
    }

    #[test]
    fn exp_m1_upper_bounds_e_to_the_r_minus_1_sharply(r in prop_oneof![Just(0.0), 0.0f64..0.5, 0.5f64..5.0, (-1.0f64..0.0, -60i32..0).prop_map(|(m, e)| -m * 2f64.powi(e))]) {
        let up = elementary::exp_m1_upper(r);
        let exact_value = exact::exp(&Iv::from_f64(r)).sub(&Iv::from_f64(1.0));
        prop_assert!(q(up) >= exact_value.hi(), "e^{r} − 1 ≤ {up} fails");
        // sharp: the radius of a disc's exponential grows by e^r − 1, not by a multiple of it
        prop_assert!(q(up) <= exact_value.hi() * q(1.0 + 1e-9) + q(1e-300), "{up} is loose for r = {r}");
    }

    #[test]
    fn ball_exp_m1_ratio_encloses_the_ratio_at_every_point((a, x) in ball()) {
        prop_assume!(a.mid.abs() + a.rad < 40.0);
        let r = a.exp_m1_ratio();
        if x.is_zero() {
            holds(r, &Q::one())?;
        } else {
            let num = exact::exp(&Iv::from_q(&x)).sub(&Iv::from_f64(1.0));
            holds_iv(r, &num.div_q(&x))?;
        }
    }

    #[test]
    fn sin_and_cos_are_enclosed_far_out_and_next_to_multiples_of_half_pi(
        x in prop_oneof![
            float(),
            -1.6e6f64..1.6e6,
            (0i64..950_000, -1e-9f64..1e-9).prop_map(|(k, d)| k as f64 * std::f64::consts::FRAC_PI_2 + d),
        ]
    ) {
        let (s, c) = elementary::sin_cos(x);
        if x == 0.0 {
            // exactly sin 0 = 0 and cos 0 = 1 (the reference's intervals have width)
            holds(s, &Q::zero())?;
            return holds(c, &Q::one());
        }
        let (rs, rc) = exact::sin_cos(&Iv::from_f64(x));
        holds_iv(s, &rs)?;
        holds_iv(c, &rc)?;
        if x.abs() <= 1.5e6 {
            prop_assert!(s.rad <= 1e-15 && c.rad <= 1e-15, "sin {s:?} cos {c:?}: not sharp");
        }
    }

    #[test]
    fn hypot_bounds_bracket_the_modulus(
        a in prop_oneof![float(), (-1.0f64..1.0, -1074i32..1023).prop_map(|(m, e)| m * 2f64.powi(e))],
        b in prop_oneof![float(), (-1.0f64..1.0, -1074i32..1023).prop_map(|(m, e)| m * 2f64.powi(e))],
    ) {
        let sq = q(a) * q(a) + q(b) * q(b);
        let (up, lo) = (elementary::hypot_upper(a, b), elementary::hypot_lower(a, b));
        prop_assert!(lo <= up);
        prop_assert!(q(lo) * q(lo) <= sq, "lower {lo} of |({a}, {b})|");
        prop_assert!(up.is_infinite() || q(up) * q(up) >= sq, "upper {up} of |({a}, {b})|");
    }

    #[test]
    fn delay_gains_enclose_the_exact_gains(beta in 1e-6f64..0.1, lo in 0.0f64..200.0, spread in 0.05f64..100.0) {
        let hi = lo + spread;
        let (b, l, h) = (q(beta), q(lo), q(hi));
        let e = |t: &Q| exact::exp(&Iv::from_q(&(&b * t)));
        let bd = &b * (&h - &l);
        // g_ω = e^{βτ_lo}(e^{βδ} − 1)/(βδ), g_λ = (e^{βτ_hi} − 1)/(βτ_hi)
        let omega = e(&l).mul(&exact::exp(&Iv::from_q(&bd)).sub(&Iv::from_f64(1.0))).div_q(&bd);
        let lambda = e(&h).sub(&Iv::from_f64(1.0)).div_q(&(&b * &h));
        holds_iv(omega_gain_ball(beta, lo, hi), &omega)?;
        holds_iv(lambda_gain_ball(beta, hi), &lambda)?;
    }
}

proptest! {
    #![proptest_config(config(128))]

    #[test]
    fn cball_sum_difference_product_and_scale_enclose_every_point_result(
        (a, x1, y1) in disc(), (b, x2, y2) in disc(), s in float()
    ) {
        cholds(a + b, &(&x1 + &x2), &(&y1 + &y2))?;
        cholds(a - b, &(&x1 - &x2), &(&y1 - &y2))?;
        cholds(a * b, &(&x1 * &x2 - &y1 * &y2), &(&x1 * &y2 + &y1 * &x2))?;
        cholds(a.scale(s), &(&x1 * q(s)), &(&y1 * q(s)))?;
        cholds(a.conj(), &x1, &(-y1.clone()))?;
        let modulus_sq = &x1 * &x1 + &y1 * &y1;
        prop_assert!(q(a.abs_upper()) * q(a.abs_upper()) >= modulus_sq);
        prop_assert!(q(a.abs_lower()) * q(a.abs_lower()) <= modulus_sq);
        prop_assert!(q(a.re_lower()) <= x1 && x1 <= q(a.re_upper()));
    }

    #[test]
    fn cball_exp_and_exp_delay_enclose_every_point_exponential(
        (re, im, rad, t1, t2) in (-30.0f64..5.0, -2e3f64..2e3, prop_oneof![Just(0.0), 1e-12f64..1e-3], -8i64..=8, -8i64..=8),
        theta in prop_oneof![Just(0.0), 0.0f64..200.0],
    ) {
        prop_assume!(t1 * t1 + t2 * t2 <= 64);
        let z = CBall::disc(Complex::new(re, im), rad);
        let x = q(re) + q(rad) * Q::new(t1.into(), 8.into());
        let y = q(im) + q(rad) * Q::new(t2.into(), 8.into());
        let (er, ei) = cexp(&x, &y);
        cholds_iv(z.exp(), &er, &ei)?;
        prop_assume!((re * theta).abs() < 600.0 && (im * theta).abs() < 1.5e6);
        let (dr, di) = cexp(&(-&x * q(theta)), &(-&y * q(theta)));
        cholds_iv(z.exp_delay(theta), &dr, &di)?;
    }

    #[test]
    fn cball_reciprocal_encloses_the_reciprocal_of_every_point((a, x, y) in disc()) {
        prop_assume!(a.excludes_zero());
        let m = &x * &x + &y * &y;
        cholds(reciprocal(a), &(&x / &m), &(-&y / &m))?;
    }

    #[test]
    fn the_shape_function_in_balls_encloses_the_exact_shape_function(
        (re, im, rad, t1, t2) in (-0.05f64..0.05, -3.0f64..3.0, prop_oneof![Just(0.0), 1e-9f64..1e-4], -4i64..=4, -4i64..=4),
        tau in 0.0f64..200.0, lo in 0.0f64..100.0, spread in 0.0f64..100.0,
    ) {
        prop_assume!(t1 * t1 + t2 * t2 <= 16);
        let hi = lo + spread;
        let s = CBall::disc(Complex::new(re, im), rad);
        let x = q(re) + q(rad) * Q::new(t1.into(), 4.into());
        let y = q(im) + q(rad) * Q::new(t2.into(), 4.into());
        // h_f(s) = 1 + e^{−sτ} − ½(e^{−sτ_lo} + e^{−sτ_hi})
        let (mut hr, mut hi_) = (Iv::from_f64(1.0), Iv::from_f64(0.0));
        for (c, t) in [(1.0, tau), (-0.5, lo), (-0.5, hi)] {
            let (er, ei) = cexp(&(-&x * q(t)), &(-&y * q(t)));
            hr = hr.add(&er.mul(&Iv::from_f64(c)));
            hi_ = hi_.add(&ei.mul(&Iv::from_f64(c)));
        }
        cholds_iv(ExpSum::shape(tau, lo, hi).eval_ball(s), &hr, &hi_)?;
    }
}

/// A `rows × cols` ball matrix with random entries and, for each entry, a point of its ball.
fn ball_matrix(rows: usize, cols: usize) -> impl Strategy<Value = (BallMatrix, Vec<Q>)> {
    proptest::collection::vec(ball(), rows * cols).prop_map(move |entries| {
        let mid = DMatrix::from_iterator(rows, cols, entries.iter().map(|(b, _)| b.mid));
        let rad = DMatrix::from_iterator(rows, cols, entries.iter().map(|(b, _)| b.rad));
        (BallMatrix { mid, rad }, entries.into_iter().map(|(_, p)| p).collect())
    })
}

/// The exact product of two column-major rational matrices.
fn product(a: &[Q], b: &[Q], rows: usize, inner: usize, cols: usize) -> Vec<Q> {
    let mut out = vec![Q::zero(); rows * cols];
    for j in 0..cols {
        for i in 0..rows {
            out[i + j * rows] = (0..inner).map(|k| &a[i + k * rows] * &b[k + j * inner]).sum();
        }
    }
    out
}

fn matrix_holds(m: &BallMatrix, exact: &[Q]) -> Result<(), TestCaseError> {
    for (k, x) in exact.iter().enumerate() {
        let (i, j) = (k % m.nrows(), k / m.nrows());
        holds(Ball { mid: m.mid[(i, j)], rad: m.rad[(i, j)] }, x)?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn ball_matrix_products_sums_and_kronecker_products_enclose_every_point_result(
        (a, pa) in ball_matrix(3, 5), (b, pb) in ball_matrix(5, 2), (c, pc) in ball_matrix(3, 5), (s, ps) in ball(),
    ) {
        matrix_holds(&a.mul(&b), &product(&pa, &pb, 3, 5, 2))?;
        matrix_holds(&a.add(&c), &pa.iter().zip(&pc).map(|(x, y)| x + y).collect::<Vec<_>>())?;
        matrix_holds(&a.sub(&c), &pa.iter().zip(&pc).map(|(x, y)| x - y).collect::<Vec<_>>())?;
        matrix_holds(&a.scale(s), &pa.iter().map(|x| x * &ps).collect::<Vec<_>>())?;
        let k = a.kron(&b);
        let mut kron = vec![Q::zero(); 15 * 10];
        for (ja, jb, ia, ib) in itertools(3, 5, 5, 2) {
            kron[(ia * 5 + ib) + (ja * 2 + jb) * 15] = &pa[ia + ja * 3] * &pb[ib + jb * 5];
        }
        matrix_holds(&k, &kron)?;
    }

    #[test]
    fn cball_matrix_product_encloses_every_point_product(
        entries in proptest::collection::vec(disc(), 12)
    ) {
        let (a, b) = (&entries[..6], &entries[6..]);
        let (mut ma, mut mb) = (CBallMatrix::zeros(2, 3), CBallMatrix::zeros(3, 2));
        for (k, (d, _, _)) in a.iter().enumerate() {
            ma.set(k % 2, k / 2, *d);
        }
        for (k, (d, _, _)) in b.iter().enumerate() {
            mb.set(k % 3, k / 3, *d);
        }
        let p = ma.mul(&mb);
        for i in 0..2 {
            for j in 0..2 {
                let (mut re, mut im) = (Q::zero(), Q::zero());
                for k in 0..3 {
                    let (_, x1, y1) = &a[i + 2 * k];
                    let (_, x2, y2) = &b[k + 3 * j];
                    re += x1 * x2 - y1 * y2;
                    im += x1 * y2 + y1 * x2;
                }
                cholds(p.get(i, j), &re, &im)?;
            }
        }
    }
}

/// Every (column of A, column of B, row of A, row of B).
fn itertools(ra: usize, ca: usize, rb: usize, cb: usize) -> Vec<(usize, usize, usize, usize)> {
    let mut out = Vec::new();
    for ja in 0..ca {
        for jb in 0..cb {
            for ia in 0..ra {
                for ib in 0..rb {
                    out.push((ja, jb, ia, ib));
                }
            }
        }
    }
    out
}

/// The splits of ln 2 and π/2 that the range reductions use are as accurate as stated.
#[test]
fn ln2_and_half_pi_splits_are_within_their_stated_residuals() {
    let within = |exact: &Iv, parts: &[f64], residual: f64| {
        let sum: Q = parts.iter().map(|&p| q(p)).sum();
        let far = (exact.lo() - &sum).abs().max((exact.hi() - &sum).abs());
        assert!(far <= q(residual), "{} > {residual}", far);
        // and not vacuously: the residual is within a factor 10 of the true error
        assert!(far * Q::from_integer(10.into()) >= q(residual) || residual < 1e-40, "{residual} is loose");
    };
    within(&exact::ln2(), &[LN2_HI, LN2_LO], LN2_RESIDUAL);
    within(&exact::half_pi(), &[PIO2_1, PIO2_2, PIO2_3, PIO2_3T], PIO2_RESIDUAL);
    // the leading parts have the trailing zero bits the exact products k·cᵢ need
    for (c, bits) in [(LN2_HI, 21), (PIO2_1, 22), (PIO2_2, 21), (PIO2_3, 25)] {
        assert!(c.to_bits().trailing_zeros() >= bits, "{c:e}");
    }
}

/// The judgement is sharp: a radius one ulp below the true error of an inexact operation is
/// rejected, the true error rounded up is accepted.
#[test]
fn a_radius_one_ulp_below_the_true_error_is_rejected() {
    for (a, b) in [(0.1, 0.2), (1.0 / 3.0, 2.0 / 7.0), (1e300, 1e-300)] {
        let mid = a + b;
        let error = exact::distance(mid, &(q(a) + q(b)));
        assert!(error > Q::zero(), "the sum must be inexact");
        let below = error_float_below(&error);
        let short = Ball { mid, rad: f64::from_bits(below.to_bits() - 1) };
        assert!(!ball_holds_q(short.mid, short.rad, &(q(a) + q(b))), "{short:?}");
        let up = f64::from_bits(below.to_bits() + 1);
        assert!(ball_holds_q(mid, up, &(q(a) + q(b))));
    }
    // and for e^x: the enclosure's own radius, cut to one ulp below the distance to e^x
    let e = elementary::exp(1.0);
    let r = exact::exp(&Iv::from_f64(1.0));
    let gap = exact::distance(e.mid, &r.lo()).max(exact::distance(e.mid, &r.hi()));
    let short = f64::from_bits(error_float_below(&gap).to_bits() - 1);
    assert!(!ball_holds(e.mid, short, &r));
}

/// The largest float ≤ a positive rational.
fn error_float_below(x: &Q) -> f64 {
    use num_traits::ToPrimitive;
    let mut f = x.to_f64().unwrap();
    while q(f) > *x {
        f = f64::from_bits(f.to_bits() - 1);
    }
    while q(f64::from_bits(f.to_bits() + 1)) <= *x {
        f = f64::from_bits(f.to_bits() + 1);
    }
    f
}

/// The properties catch planted errors: a sum that forgets its rounding term, and an `e^x`
/// that trusts the platform's `exp` to a quarter ulp, both fail the same checks.
#[test]
fn the_properties_catch_a_planted_underestimated_radius() {
    let mut runner = TestRunner::new(config(256));
    let forgetful_sum = runner.run(&(ball(), ball()), |((a, x), (b, y))| {
        let sum = Ball { mid: a.mid + b.mid, rad: a.rad + b.rad };
        holds(sum, &(&x + &y))
    });
    assert!(forgetful_sum.is_err(), "a sum without its rounding term must be caught");
    let mut runner = TestRunner::new(config(256));
    let trusting_exp = runner.run(&(-700.0f64..700.0), |x| {
        let mid = x.exp();
        let quarter_ulp = 0.25 * (f64::from_bits(mid.to_bits() + 1) - mid);
        holds_iv(Ball { mid, rad: quarter_ulp }, &exact::exp(&Iv::from_f64(x)))
    });
    assert!(trusting_exp.is_err(), "an exp trusted to a quarter ulp must be caught");
    // the honest versions pass the same runs
    let mut runner = TestRunner::new(config(256));
    assert!(runner.run(&(-700.0f64..700.0), |x| holds_iv(elementary::exp(x), &exact::exp(&Iv::from_f64(x)))).is_ok());
}

/// The coefficients `fl(1/j!)` of the Taylor polynomials are within one rounding of `1/j!`.
#[test]
fn inverse_factorials_are_within_one_rounding() {
    let mut factorial = Q::one();
    for (j, &c) in elementary::INV_FACTORIALS.iter().enumerate() {
        if j > 0 {
            factorial *= Q::from_integer((j as i64).into());
        }
        let exact_value = factorial.recip();
        assert!((q(c) - &exact_value).abs() <= q(c) * q(f64::EPSILON / 2.0), "1/{j}!");
    }
}
