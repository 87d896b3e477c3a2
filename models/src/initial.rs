//! Initial positions: explicit, or the paper's `q_i(0) = D_max (Θ_q − ½ [1 1]')` with Θ_q
//! uniform on (0, 1)² (Section 6, D_max = 15 m).

use crate::error::{positive, Result};
use crate::formation::Vec2;
use crate::rng::seeded;
use rand::Rng;

/// `q_i(0) = D_max (Θ_q − ½ [1 1]')` for N agents, seeded.
pub fn paper_random(n: usize, d_max: f64, seed: u64) -> Result<Vec<Vec2>> {
    positive("D_max", d_max)?;
    let mut rng = seeded(seed, 0x696e_6974);
    Ok((0..n).map(|_| Vec2::new(rng.gen::<f64>() - 0.5, rng.gen::<f64>() - 0.5) * d_max).collect())
}
