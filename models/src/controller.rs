//! The predictor-feedback controller (6)–(8).

use crate::delay::DelayBounds;
use crate::error::{finite, positive, ModelError, Result};
use crate::formation::{Formation, Vec2};
use nalgebra::Rotation2;
use serde::{Deserialize, Serialize};

/// The sign convention of `c⊥` in (8).
///
/// (8) must return `α_i = argmin_α J_i(α)`, `J_i = Σ_k Σ_j ‖q_kj − R(α) c_kj‖²`. Expanding,
/// `J_i(α) = const − 2 (cos α Σ q_kj'c_kj + sin α Σ q_kj' R(π/2) c_kj)`, minimised at
/// `α = atan2(Σ q_kj' R(π/2) c_kj, Σ q_kj' c_kj)`: the minimiser needs `c⊥ = R(π/2) c =
/// [−c^y, c^x]`. The paper prints `c⊥ = [c^y, −c^x] = −R(π/2) c`, which returns `−argmin`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PerpConvention {
    /// `c⊥' = [c^y, −c^x]`, as printed after (8).
    Printed,
    /// `c⊥' = [−c^y, c^x]`, the one for which (8) is the minimiser of `J_i`.
    #[default]
    Corrected,
}

impl PerpConvention {
    /// `c⊥` of (8) under this convention.
    pub fn perp(self, c: Vec2) -> Vec2 {
        match self {
            Self::Printed => Vec2::new(c.y, -c.x),
            Self::Corrected => Vec2::new(-c.y, c.x),
        }
    }
}

/// An angle difference reduced to (−π, π], the range of [`atan2_paper`].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::PI;
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w == -PI {
        PI
    } else {
        w
    }
}

/// The paper's four-quadrant arctangent: values in (−π, π], `atan2(0, 0) = 0`.
pub fn atan2_paper(y: f64, x: f64) -> f64 {
    if x == 0.0 && y == 0.0 {
        return 0.0;
    }
    let a = y.atan2(x);
    if a == -std::f64::consts::PI {
        std::f64::consts::PI
    } else {
        a
    }
}

/// (5): `R(a)`.
pub fn rot(a: f64) -> Rotation2<f64> {
    Rotation2::new(a)
}

/// Gains of (6): `K`, `γ` and the predictor's delay bounds (the known `τ_lo`, `τ_hi`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller {
    gain: f64,
    gamma: f64,
    convention: PerpConvention,
    bounds: DelayBounds,
}

impl Controller {
    /// The controller (6) with gain `K > 0`, `γ ∈ [0, 1]` (0: no prediction, 1: the paper's
    /// predictor), the sign convention of c⊥ in (8) and the delay bounds the predictor integrals use.
    /// Errors: `K` not positive or not finite, `γ` outside [0, 1].
    pub fn new(gain: f64, gamma: f64, convention: PerpConvention, bounds: DelayBounds) -> Result<Self> {
        positive("gain K", gain)?;
        finite("gamma", gamma)?;
        if !(0.0..=1.0).contains(&gamma) {
            return Err(ModelError::Gamma(gamma));
        }
        Ok(Self { gain, gamma, convention, bounds })
    }

    /// The gain K of (6).
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// The prediction weight γ of (6).
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// The sign convention of c⊥ in (8).
    pub fn convention(&self) -> PerpConvention {
        self.convention
    }

    /// The bounds `τ_lo`, `τ_hi` the predictor integrals of (6) use.
    pub fn bounds(&self) -> DelayBounds {
        self.bounds
    }
}

/// `s_k = Σ_j c_kj`: (8)'s double sums factor through these, since
/// `Σ_k Σ_j (q_ki − q_ji)' c_kj = 2 Σ_k q_ki' s_k` (use `c_kj = −c_jk`), and likewise for `c⊥`.
pub fn row_sums(formation: &Formation) -> Vec<Vec2> {
    (0..formation.n()).map(|k| -formation.sum_c_into(k)).collect()
}

/// (8) written as printed, with the double sum: `α_i` from agent i's delayed measurements
/// `m[k] = q^τ_ki` (its own frame, `m[i] = 0`), so that `q^τ_ki − q^τ_ji = m[k] − m[j]`. O(N²); the simulator uses the factored form.
pub fn alpha_double_sum(m: &[Vec2], formation: &Formation, convention: PerpConvention) -> f64 {
    let n = formation.n();
    let (mut y, mut x) = (0.0, 0.0);
    for k in 0..n {
        for j in 0..n {
            let d = m[k] - m[j];
            let c = formation.c(k, j);
            y += d.dot(&convention.perp(c));
            x += d.dot(&c);
        }
    }
    atan2_paper(y, x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_atan2_matches_its_definition() {
        // f(x, y) = arctan(y/x) + (π/2) sign(y) (1 − sign(x)), sign(0) = 1.
        let sign = |a: f64| if a >= 0.0 { 1.0 } else { -1.0 };
        let f = |x: f64, y: f64| (y / x).atan() + std::f64::consts::FRAC_PI_2 * sign(y) * (1.0 - sign(x));
        for &(x, y) in &[(1.0, 2.0), (-1.0, 2.0), (-1.0, -2.0), (3.0, -0.5), (-2.0, 0.0), (0.5, 0.0)] {
            assert!((atan2_paper(y, x) - f(x, y)).abs() < 1e-14, "({x}, {y})");
        }
        assert_eq!(atan2_paper(0.0, 0.0), 0.0);
        assert_eq!(atan2_paper(-0.0, -1.0), std::f64::consts::PI);
    }

    #[test]
    fn corrected_convention_gives_the_minimiser_of_j_and_printed_its_negative() {
        let f = Formation::twelve();
        let truth = 0.7_f64;
        // positions: the target turned by `truth` plus a perturbation
        let q: Vec<Vec2> = f
            .points()
            .iter()
            .enumerate()
            .map(|(k, c)| rot(truth) * c + Vec2::new(0.1 * (k as f64).sin(), 0.05 * k as f64 % 0.3))
            .collect();
        let m: Vec<Vec2> = q.iter().map(|qk| qk - q[0]).collect();
        let cost = |a: f64| -> f64 {
            (0..f.n())
                .flat_map(|k| (0..f.n()).map(move |j| (k, j)))
                .map(|(k, j)| (q[k] - q[j] - rot(a) * f.c(k, j)).norm_squared())
                .sum()
        };
        let best = (0..200_000)
            .map(|s| -std::f64::consts::PI + s as f64 * 2.0 * std::f64::consts::PI / 200_000.0)
            .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))
            .unwrap();
        let corrected = alpha_double_sum(&m, &f, PerpConvention::Corrected);
        let printed = alpha_double_sum(&m, &f, PerpConvention::Printed);
        assert!((corrected - best).abs() < 1e-4, "corrected {corrected} vs grid minimiser {best}");
        assert!((printed + best).abs() < 1e-4, "printed {printed} should be −{best}");
    }

    #[test]
    fn bad_gains_are_errors() {
        let b = DelayBounds::new(1.0, 2.0).unwrap();
        assert!(Controller::new(0.0, 1.0, PerpConvention::Corrected, b).is_err());
        assert!(Controller::new(f64::NAN, 1.0, PerpConvention::Corrected, b).is_err());
        assert!(Controller::new(1e-3, 1.5, PerpConvention::Corrected, b).is_err());
    }
}
