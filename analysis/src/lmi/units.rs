//! Nondimensionalisation. Theorem 2's LMI is dimensionally consistent (e ~ m, ω ~ m/s,
//! ρ, ξ ~ m², S ~ µ·s, x_m ~ µK/m² with x_1 = 1), so a change of the time unit T₀ and the
//! length unit L₀ maps feasible multipliers onto feasible multipliers:
//! substituting `e = L₀ẽ, ω = (L₀/T₀)ω̃, ρ = L₀²ρ̃` turns the quadratic form of Ω into
//! `L₀⁴` times the same form on the data `K̃ = KT₀, β̃ = βT₀, δ̃ = δ/T₀, c̃ = c/L₀, H̃ = H/L₀²`
//! with multipliers `µ̃ = µ/(T₀L₀²), µ̃_i = µ_i, S̃ = S/(T₀²L₀²)`.
//!
//! The units are powers of two near `T₀ = 1/(NK)` and `L₀ = √H`, so every scaling is exact in
//! floating point: the scaled problem is the SI problem, exactly, in other units.

use crate::error::Result;
use crate::lmi::certificate::Multipliers;
use crate::lmi::lmi_data::LmiData;
use pfc_models::{Formation, Vec2};

/// The time and length units of the solver's problem, both powers of two.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    /// T₀ ≈ 1/(NK), in s.
    pub time: f64,
    /// L₀ ≈ √H, in m.
    pub length: f64,
}

fn nearest_power_of_two(x: f64) -> f64 {
    2f64.powi(x.log2().round() as i32)
}

impl Units {
    /// `T₀ ≈ 1/(NK)`, `L₀ ≈ √H`, rounded to powers of two.
    pub fn natural(data: &LmiData) -> Self {
        let n = data.formation.n() as f64;
        Self { time: nearest_power_of_two(1.0 / (n * data.k)), length: nearest_power_of_two(data.h.sqrt()) }
    }

    /// The same data in these units: `K T₀, β T₀, δ/T₀, τ_lo/T₀, c/L₀, H/L₀²` (all exact
    /// barring under- or overflow, which the validation of the scaled data would report).
    pub fn scale(&self, data: &LmiData) -> Result<LmiData> {
        let points: Vec<Vec2> = data.formation.points().iter().map(|p| p / self.length).collect();
        LmiData::new(
            Formation::from_points(points)?,
            data.k * self.time,
            data.beta * self.time,
            data.delta / self.time,
            data.h / (self.length * self.length),
        )?
        .with_theorem(data.theorem, data.tau_lo / self.time)
    }

    /// Multipliers found in these units, back in SI: `µ = µ̃T₀L₀², µ_i = µ̃_i, S = S̃T₀²L₀²`,
    /// and `S^λ` as S (λ has the units of ω).
    pub fn multipliers_to_si(&self, scaled: &Multipliers) -> Multipliers {
        let l2 = self.length * self.length;
        let s_factor = self.time * self.time * l2;
        let scale = |list: &[[[f64; 2]; 2]]| list.iter().map(|s| s.map(|row| row.map(|x| x * s_factor))).collect();
        Multipliers {
            mu: scaled.mu * self.time * l2,
            mus: scaled.mus.clone(),
            s: scale(&scaled.s),
            s_lambda: scale(&scaled.s_lambda),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lmi::lemma2::Lemma2;
    use crate::lmi::omega::omega;
    use crate::testing::{random_formation, random_multipliers};
    use nalgebra::{DMatrix, DVector};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// `C Ω_SI C = L₀⁴ Ω̃` with `C = diag(L₀ on ē, L₀/T₀ on ω̄, L₀² on ρ̄, L₀/T₀ on ψ, L₀² on ξ)`:
    /// Ω in SI and Ω in other units, at multipliers mapped by [`Units::multipliers_to_si`], are
    /// congruent (any units, here not powers of two).
    #[test]
    fn a_change_of_units_is_a_congruence_of_omega() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let n = 4;
        let f = random_formation(&mut rng, n);
        let si = LmiData::new(f.clone(), 3e-3, 0.02, 70.0, f.assumption1_sum_at_target() * 0.6).unwrap();
        let units = Units { time: 37.0, length: 5.3 };
        let scaled = units.scale(&si).unwrap();
        let m_scaled = random_multipliers(&mut rng, n);
        let m_si = units.multipliers_to_si(&m_scaled);
        let omega_si = omega(&Lemma2::new(&si.formation, si.h).unwrap(), si.k, si.beta, si.delta, &m_si).mid;
        let omega_scaled =
            omega(&Lemma2::new(&scaled.formation, scaled.h).unwrap(), scaled.k, scaled.beta, scaled.delta, &m_scaled)
                .mid;
        let (l, t) = (units.length, units.time);
        let nb2 = 2 * n * (n - 1);
        let c = DVector::from_iterator(
            omega_si.nrows(),
            std::iter::repeat_n(l, nb2)
                .chain(std::iter::repeat_n(l / t, nb2))
                .chain(std::iter::repeat_n(l * l, 2 * n))
                .chain(std::iter::repeat_n(l / t, nb2))
                .chain(std::iter::repeat_n(l * l, n)),
        );
        let congruent = DMatrix::from_fn(omega_si.nrows(), omega_si.ncols(), |r, k| c[r] * omega_si[(r, k)] * c[k]);
        let expected = omega_scaled * l.powi(4);
        let scale = expected.abs().max();
        assert!((congruent - &expected).abs().max() < 1e-12 * scale);
    }

    #[test]
    fn natural_units_are_powers_of_two_and_exact() {
        let f = Formation::circle(12, 6.0).unwrap();
        let data = LmiData::new(f.clone(), 1.7e-3, 0.01, 44.0, f.assumption1_sum_at_target()).unwrap();
        let u = Units::natural(&data);
        assert_eq!(u.time, 64.0); // 1/(12 · 1.7e-3) = 49
        assert_eq!(u.length.log2().fract(), 0.0);
        let back = u.scale(&data).unwrap();
        assert_eq!(back.delta * u.time, data.delta);
        assert_eq!(back.k / u.time, data.k);
    }
}
