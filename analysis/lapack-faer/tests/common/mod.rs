//! Column-major test matrices with padding, naive references, and call wrappers.
#![allow(dead_code)]

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Sentinel for padding / untouched triangles: finite (NaN survives arithmetic
/// bit-for-bit and would hide overwrites), and recognisable.
pub const SENTINEL: f64 = -123456.78125;

/// An `m × n` column-major matrix stored with leading dimension `ld >= m`.
#[derive(Clone, Debug)]
pub struct Cm {
    pub m: usize,
    pub n: usize,
    pub ld: usize,
    pub data: Vec<f64>,
}

impl Cm {
    pub fn filled(m: usize, n: usize, ld: usize, v: f64) -> Cm {
        assert!(ld >= m.max(1));
        Cm { m, n, ld, data: vec![v; (ld * n).max(1)] }
    }
    pub fn random(r: &mut ChaCha8Rng, m: usize, n: usize, ld: usize) -> Cm {
        let mut c = Cm::filled(m, n, ld, SENTINEL);
        for j in 0..n {
            for i in 0..m {
                c.set(i, j, r.gen_range(-1.0..1.0));
            }
        }
        c
    }
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.data[i + j * self.ld]
    }
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        self.data[i + j * self.ld] = v;
    }
    pub fn ptr(&self) -> *const f64 {
        self.data.as_ptr()
    }
    pub fn mptr(&mut self) -> *mut f64 {
        self.data.as_mut_ptr()
    }
    /// Padding rows (i >= m) are all still the sentinel.
    pub fn padding_intact(&self) -> bool {
        (0..self.n).all(|j| (self.m..self.ld).all(|i| self.data[i + j * self.ld].to_bits() == SENTINEL.to_bits()))
    }
    pub fn transpose(&self) -> Cm {
        let mut t = Cm::filled(self.n, self.m, self.n.max(1), 0.0);
        for j in 0..self.n {
            for i in 0..self.m {
                t.set(j, i, self.get(i, j));
            }
        }
        t
    }
    pub fn mul(&self, b: &Cm) -> Cm {
        assert_eq!(self.n, b.m);
        let mut c = Cm::filled(self.m, b.n, self.m.max(1), 0.0);
        for j in 0..b.n {
            for i in 0..self.m {
                let mut s = 0.0;
                for p in 0..self.n {
                    s += self.get(i, p) * b.get(p, j);
                }
                c.set(i, j, s);
            }
        }
        c
    }
    pub fn max_abs_diff(&self, o: &Cm) -> f64 {
        assert_eq!((self.m, self.n), (o.m, o.n));
        let mut d: f64 = 0.0;
        for j in 0..self.n {
            for i in 0..self.m {
                let x = (self.get(i, j) - o.get(i, j)).abs();
                d = if x.is_nan() { f64::INFINITY } else { d.max(x) };
            }
        }
        d
    }
    pub fn sub(&self, r0: usize, c0: usize, m: usize, n: usize) -> Cm {
        let mut s = Cm::filled(m, n, m.max(1), 0.0);
        for j in 0..n {
            for i in 0..m {
                s.set(i, j, self.get(r0 + i, c0 + j));
            }
        }
        s
    }
    pub fn to_na(&self) -> nalgebra::DMatrix<f64> {
        nalgebra::DMatrix::from_fn(self.m, self.n, |i, j| self.get(i, j))
    }
    /// ‖QᵀQ − I‖_max for the columns of self.
    pub fn orthonormality_error(&self) -> f64 {
        let g = self.transpose().mul(self);
        let mut d: f64 = 0.0;
        for j in 0..g.n {
            for i in 0..g.m {
                let e = if i == j { 1.0 } else { 0.0 };
                d = d.max((g.get(i, j) - e).abs());
            }
        }
        d
    }
}

/// A random symmetric positive definite matrix `B Bᵀ + n I`.
pub fn spd(r: &mut ChaCha8Rng, n: usize, ld: usize) -> Cm {
    let b = Cm::random(r, n, n, n.max(1));
    let bb = b.mul(&b.transpose());
    let mut a = Cm::filled(n, n, ld, SENTINEL);
    for j in 0..n {
        for i in 0..n {
            a.set(i, j, bb.get(i, j) + if i == j { n as f64 } else { 0.0 });
        }
    }
    a
}

pub fn random_symmetric(r: &mut ChaCha8Rng, n: usize, ld: usize) -> Cm {
    let mut a = Cm::filled(n, n, ld, SENTINEL);
    for j in 0..n {
        for i in 0..=j {
            let v = r.gen_range(-1.0..1.0);
            a.set(i, j, v);
            a.set(j, i, v);
        }
    }
    a
}

pub fn in_triangle(upper: bool, i: usize, j: usize) -> bool {
    if upper {
        i <= j
    } else {
        i >= j
    }
}

/// Fills the triangle *not* named by `upper` (strictly) with `v`.
pub fn fill_other_triangle(a: &mut Cm, upper: bool, v: f64) {
    for j in 0..a.n {
        for i in 0..a.m {
            if i != j && !in_triangle(upper, i, j) {
                a.set(i, j, v);
            }
        }
    }
}

pub fn c(ch: u8) -> core::ffi::c_char {
    ch as core::ffi::c_char
}
