//! Nondimensionalisation. Theorem 2's LMI is dimensionally consistent (e ~ m, ω ~ m/s,
//! ρ, ξ ~ m², S ~ µ·s, x_m ~ µK/m² with x_1 = 1), so a change of the time unit T₀ and the
//! length unit L₀ maps feasible multipliers onto feasible multipliers:
//! substituting `e = L₀ẽ, ω = (L₀/T₀)ω̃, ρ = L₀²ρ̃` turns the quadratic form of Ω into
//! `L₀⁴` times the same form on the data `K̃ = KT₀, β̃ = βT₀, δ̃ = δ/T₀, c̃ = c/L₀, H̃ = H/L₀²`
//! with multipliers `µ̃ = µ/(T₀L₀²), µ̃_i = µ_i, S̃ = S/(T₀²L₀²)`.
//!
//! The units are powers of two near `T₀ = 1/(NK)` and `L₀ = √H`, so every scaling is exact in
//! floating point: the scaled problem is the SI problem, exactly, in other units.

use crate::certificate::Multipliers;
use crate::error::Result;
use crate::theorem2::LmiData;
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

    /// The same data in these units: `K T₀, β T₀, δ/T₀, c/L₀, H/L₀²` (all exact barring
    /// under- or overflow, which the validation of the scaled data would report).
    pub fn scale(&self, data: &LmiData) -> Result<LmiData> {
        let points: Vec<Vec2> = data.formation.points().iter().map(|p| p / self.length).collect();
        LmiData::new(
            Formation::from_points(points)?,
            data.k * self.time,
            data.beta * self.time,
            data.delta / self.time,
            data.h / (self.length * self.length),
        )
    }

    /// Multipliers found in these units, back in SI: `µ = µ̃T₀L₀², µ_i = µ̃_i, S = S̃T₀²L₀²`.
    pub fn multipliers_to_si(&self, scaled: &Multipliers) -> Multipliers {
        let l2 = self.length * self.length;
        let s_factor = self.time * self.time * l2;
        Multipliers {
            mu: scaled.mu * self.time * l2,
            mus: scaled.mus.clone(),
            s: scaled.s.iter().map(|s| s.map(|row| row.map(|x| x * s_factor))).collect(),
        }
    }
}
