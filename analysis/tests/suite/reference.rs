//! The reference the enclosure properties are judged against: exact rational arithmetic
//! (`num-rational` over `num-bigint`, pure Rust) for `+ − × ÷`, and, for `e^x`, `sin`, `cos`,
//! `ln 2` and `π`, fixed-point interval arithmetic with `P = 1400` fraction bits whose every
//! step rounds outward (floor for the lower end, ceiling for the upper), with Taylor or Machin
//! series truncated only where the omitted tail is below one unit `2^{−P}`, proven term by term
//! below. An [`Iv`] therefore always contains the exact value; it shares no code with
//! `pfc_analysis::rigorous::elementary`, whose results it checks.

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive};
use std::sync::OnceLock;

/// Fraction bits of the fixed-point reference: `e^{−800} ≈ 2^{−1154}` still has 246 bits.
pub const P: u32 = 1400;

/// An exact rational.
pub type Q = BigRational;

/// The exact rational value of a finite float.
pub fn q(x: f64) -> Q {
    Q::from_float(x).expect("finite float")
}

/// `2^P`.
fn unit() -> BigInt {
    BigInt::one() << P
}

/// The closed interval `[lo, hi] · 2^{−P}`, which contains the exact value it stands for.
#[derive(Debug, Clone, PartialEq)]
pub struct Iv {
    lo: BigInt,
    hi: BigInt,
}

fn floor_div(a: &BigInt, b: &BigInt) -> BigInt {
    a.div_floor(b)
}

fn ceil_div(a: &BigInt, b: &BigInt) -> BigInt {
    -((-a).div_floor(b))
}

impl Iv {
    /// The exact rational `x`, rounded outward to the grid.
    pub fn from_q(x: &Q) -> Self {
        let n = x.numer() * unit();
        Self { lo: floor_div(&n, x.denom()), hi: ceil_div(&n, x.denom()) }
    }

    /// A float, exactly or rounded outward.
    pub fn from_f64(x: f64) -> Self {
        Self::from_q(&q(x))
    }

    /// The lower end, exactly.
    pub fn lo(&self) -> Q {
        Q::new(self.lo.clone(), unit())
    }

    /// The upper end, exactly.
    pub fn hi(&self) -> Q {
        Q::new(self.hi.clone(), unit())
    }

    /// `[a, b] + [c, d] = [a + c, b + d]` (exact on the grid).
    pub fn add(&self, o: &Self) -> Self {
        Self { lo: &self.lo + &o.lo, hi: &self.hi + &o.hi }
    }

    /// `−[a, b] = [−b, −a]`.
    pub fn neg(&self) -> Self {
        Self { lo: -&self.hi, hi: -&self.lo }
    }

    /// `[a, b] − [c, d]`.
    pub fn sub(&self, o: &Self) -> Self {
        self.add(&o.neg())
    }

    /// The product: the extreme of the four end products, then floor / ceiling by `2^P`.
    pub fn mul(&self, o: &Self) -> Self {
        let p = [&self.lo * &o.lo, &self.lo * &o.hi, &self.hi * &o.lo, &self.hi * &o.hi];
        let lo = p.iter().min().unwrap();
        let hi = p.iter().max().unwrap();
        let u = unit();
        Self { lo: floor_div(lo, &u), hi: ceil_div(hi, &u) }
    }

    /// Division by a positive integer, rounded outward.
    pub fn div_int(&self, n: u64) -> Self {
        let n = BigInt::from(n);
        Self { lo: floor_div(&self.lo, &n), hi: ceil_div(&self.hi, &n) }
    }

    /// Division by a non-zero rational, rounded outward.
    pub fn div_q(&self, d: &Q) -> Self {
        let (num, den) = (d.numer(), d.denom());
        let (lo, hi) = if num.is_negative() { (-&self.hi, -&self.lo) } else { (self.lo.clone(), self.hi.clone()) };
        let n = num.abs();
        Self { lo: floor_div(&(lo * den), &n), hi: ceil_div(&(hi * den), &n) }
    }

    /// Multiplication by an integer (exact).
    pub fn mul_int(&self, k: i64) -> Self {
        let k = BigInt::from(k);
        let (a, b) = (&self.lo * &k, &self.hi * &k);
        if k.is_negative() {
            Self { lo: b, hi: a }
        } else {
            Self { lo: a, hi: b }
        }
    }

    /// Division by `2^s`, rounded outward.
    pub fn shr(&self, s: u32) -> Self {
        let d = BigInt::one() << s;
        Self { lo: floor_div(&self.lo, &d), hi: ceil_div(&self.hi, &d) }
    }

    /// The interval widened by `units · 2^{−P}` on each side.
    pub fn widen(&self, units: u32) -> Self {
        Self { lo: &self.lo - units, hi: &self.hi + units }
    }

    /// `max(|lo|, |hi|)` on the grid.
    fn magnitude(&self) -> BigInt {
        self.lo.abs().max(self.hi.abs())
    }

    /// A float near the interval (for choosing reduction multiples only).
    pub fn approx(&self) -> f64 {
        let m: BigInt = (&self.lo + &self.hi) >> 1u32;
        let shift = m.bits().saturating_sub(60) as u32;
        (m >> shift).to_f64().unwrap() * 2f64.powi(shift as i32 - P as i32)
    }
}

/// `e^x` for every point of `x`, `|x| ≤ 1000`: `y = x/2^s` with `|y| ≤ 2^{−8}`, the Taylor sum
/// of degree 200 (tail `< 2 |y|^{201}/201! < 2^{−P}`, paid by one unit), squared s times.
pub fn exp(x: &Iv) -> Iv {
    let m = x.magnitude();
    let s = (m.bits() as i64 - P as i64 + 8).max(0) as u32;
    let y = x.shr(s);
    let one = Iv::from_f64(1.0);
    let (mut sum, mut term) = (one.clone(), one);
    for j in 1..=200u64 {
        term = term.mul(&y).div_int(j);
        sum = sum.add(&term);
    }
    let mut e = sum.widen(1);
    for _ in 0..s {
        e = e.mul(&e);
    }
    e
}

/// `(sin x, cos x)` for every point of `x`, `|x| ≤ 2·10⁶`: `r = x − kπ/2` (k nearest), the
/// Taylor sums to degree 400 (`|r| < 1`: tails `< 1/401! < 2^{−P}`), and the quadrant.
pub fn sin_cos(x: &Iv) -> (Iv, Iv) {
    let k = (x.approx() / std::f64::consts::FRAC_PI_2).round() as i64;
    let r = x.sub(&half_pi().mul_int(k));
    assert!(r.magnitude() < unit(), "the reduced argument exceeds 1");
    let z = r.mul(&r);
    let one = Iv::from_f64(1.0);
    let (mut sin, mut s_term) = (r.clone(), r.clone());
    let (mut cos, mut c_term) = (one.clone(), one);
    for j in 1..=200u64 {
        s_term = s_term.mul(&z).div_int((2 * j) * (2 * j + 1)).neg();
        c_term = c_term.mul(&z).div_int((2 * j - 1) * (2 * j)).neg();
        sin = sin.add(&s_term);
        cos = cos.add(&c_term);
    }
    let (s, c) = (sin.widen(1), cos.widen(1));
    match k.rem_euclid(4) {
        0 => (s, c),
        1 => (c, s.neg()),
        2 => (s.neg(), c.neg()),
        _ => (c.neg(), s),
    }
}

/// `atan(1/n)`, `n ≥ 2`: the alternating series `Σ (−1)^k / ((2k+1) n^{2k+1})` to the first
/// term below one unit, whose size bounds the tail (alternating, decreasing).
fn atan_inv(n: u64) -> Iv {
    let mut power = Iv::from_f64(1.0).div_int(n);
    let mut sum = power.clone();
    let n2 = n * n;
    for k in 1u64.. {
        power = power.div_int(n2);
        if power.hi <= BigInt::one() {
            return sum.widen(2);
        }
        let term = power.div_int(2 * k + 1);
        sum = if k % 2 == 1 { sum.sub(&term) } else { sum.add(&term) };
    }
    unreachable!()
}

/// `π/2 = 2(4 atan(1/5) − atan(1/239))` (Machin).
pub fn half_pi() -> Iv {
    static HALF_PI: OnceLock<Iv> = OnceLock::new();
    HALF_PI.get_or_init(|| atan_inv(5).mul_int(4).sub(&atan_inv(239)).mul_int(2)).clone()
}

/// `ln 2 = Σ_{k≥1} 1/(k 2^k)`; the tail after `n` terms is below `2^{−n}`, so `P + 2` terms
/// leave less than one unit.
pub fn ln2() -> Iv {
    let mut sum = Iv::from_f64(0.0);
    let mut power = Iv::from_f64(1.0);
    for k in 1..=(P as u64 + 2) {
        power = power.shr(1);
        sum = sum.add(&power.div_int(k));
    }
    sum.widen(1)
}

/// `[lo, hi]` ⊂ `[mid − rad, mid + rad]`, decided exactly.
pub fn ball_holds(mid: f64, rad: f64, x: &Iv) -> bool {
    rad.is_finite() && mid.is_finite() && q(mid) - q(rad) <= x.lo() && x.hi() <= q(mid) + q(rad)
}

/// The exact rational `x` lies in `[mid − rad, mid + rad]`.
pub fn ball_holds_q(mid: f64, rad: f64, x: &Q) -> bool {
    rad.is_finite() && mid.is_finite() && (x - q(mid)).abs() <= q(rad)
}

/// Every point of the box `re × im` lies in the disc `|z − mid| ≤ rad`: the farthest corner
/// is within rad, decided exactly on squares.
pub fn disc_holds(mid: (f64, f64), rad: f64, re: &Iv, im: &Iv) -> bool {
    if !rad.is_finite() {
        return false;
    }
    let far = |c: f64, iv: &Iv| (iv.lo() - q(c)).abs().max((iv.hi() - q(c)).abs());
    let (dx, dy) = (far(mid.0, re), far(mid.1, im));
    &dx * &dx + &dy * &dy <= q(rad) * q(rad)
}

/// The exact complex point `(x, y)` lies in the disc.
pub fn disc_holds_q(mid: (f64, f64), rad: f64, x: &Q, y: &Q) -> bool {
    let (dx, dy) = (x - q(mid.0), y - q(mid.1));
    rad.is_finite() && &dx * &dx + &dy * &dy <= q(rad) * q(rad)
}

/// `⌊√x⌋` and `⌈√x⌉` on the grid for a rational `x ≥ 0`.
pub fn sqrt(x: &Q) -> Iv {
    let n = floor_div(&(x.numer() * (unit() * unit())), x.denom());
    let lo = n.sqrt();
    let hi = &lo + 1;
    Iv { lo, hi }
}

/// The exact value `|mid − x|` of a ball's distance to an exact rational, as a rational.
pub fn distance(mid: f64, x: &Q) -> Q {
    (x - q(mid)).abs()
}
