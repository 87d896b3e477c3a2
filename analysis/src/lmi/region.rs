//! The region of starts a Theorem 2′ certificate covers (docs/theorem2-corrected.md §8,
//! Lemma R and Corollary 2′), and the default H that gives every certificate one.
//!
//! With `H₀ = Σ_j Σ_i ‖c_ji‖²` (Assumption 1's sum at the target), Lemma R gives
//! `|v| ≥ H₀ − √(H₀ J)` for any positions; so if `H < H₀/2` and Ω′(H) ≺ 0, every run with the
//! history at rest and `J(0) < J_H = H₀(1 − 2H/H₀)²` keeps Assumption 1′ and satisfies
//! `J(t) ≤ e^{−2βt} J(0)` for all t.

use crate::lmi::theorem::Theorem;
use pfc_models::Formation;
use serde::Serialize;

/// What every Theorem 2′ certificate rests on besides Ω′ ≺ 0, in words.
pub const CONDITIONS: &str = "history at rest (q(s) = q(0), u(s) = 0 for s < 0), γ = 1, the corrected c⊥, \
     predictor bounds equal to the certified τ_lo and τ_hi, every delay in [τ_lo, τ_hi], frames fixed in time";

/// The default H of `theorem`: the paper's `H₀` for Theorem 2 (as the paper uses it), `H₀/4`
/// for Theorem 2′ (its region is `J(0) < H₀/4`: a relative shape error below one half).
pub fn default_h(formation: &Formation, theorem: Theorem) -> f64 {
    let h0 = formation.assumption1_sum_at_target();
    match theorem {
        Theorem::Paper => h0,
        Theorem::Corrected => 0.25 * h0,
    }
}

/// The starts Corollary 2′ covers at one H.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Region {
    /// `H₀ = Σ_j Σ_i ‖c_ji‖²` (m²).
    pub h0: f64,
    /// The H of the certificate (m²).
    pub h: f64,
    /// Every start at rest with `J(0)` below this is covered (m²); `None` when `H ≥ H₀/2`
    /// (the region is empty: the bound holds only along runs where Assumption 1′ holds).
    pub j0_below: Option<f64>,
}

impl Region {
    /// The region of a certificate with this H for this formation.
    pub fn of(formation: &Formation, h: f64) -> Self {
        let h0 = formation.assumption1_sum_at_target();
        let j0_below = (h < 0.5 * h0).then(|| h0 * (1.0 - 2.0 * h / h0).powi(2));
        Self { h0, h, j0_below }
    }

    /// Whether a start with this J(0) is covered.
    pub fn contains(&self, j0: f64) -> bool {
        self.j0_below.is_some_and(|b| j0 < b)
    }

    /// The region in words, for the design commands and the report.
    pub fn text(&self) -> String {
        match self.j0_below {
            Some(b) => format!(
                "every start at rest with J(0) < {b:.4e} m² (= {:.3} H₀, Corollary 2′)",
                b / self.h0
            ),
            None => format!(
                "no start known in advance: at H = {:.4e} m² ≥ H₀/2 = {:.4e} m² only runs along which Assumption 1′ holds (give --h below H₀/2 for a region)",
                self.h,
                0.5 * self.h0
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_region_of_theorem2_prime_is_a_quarter_of_h0() {
        let f = Formation::circle(4, 6.0).unwrap();
        let h = default_h(&f, Theorem::Corrected);
        let r = Region::of(&f, h);
        assert!((r.j0_below.unwrap() - 0.25 * r.h0).abs() < 1e-9 * r.h0);
        assert!(Region::of(&f, 0.5 * r.h0).j0_below.is_none());
        assert!(r.contains(0.2 * r.h0) && !r.contains(0.3 * r.h0));
    }
}
