//! Local frames (Assumption 2): agent i measures and acts in a frame turned by a fixed
//! angle θ_i from the global one, unknown to the other agents.

use crate::error::{finite, ModelError, Result};
use crate::formation::Vec2;
use crate::rng::seeded;
use nalgebra::Rotation2;
use rand::Rng;

/// One fixed rotation θ_i per agent.
#[derive(Debug, Clone, PartialEq)]
pub struct Frames {
    theta: Vec<f64>,
}

impl Frames {
    /// All agents share the global frame.
    pub fn identity(n: usize) -> Self {
        Self { theta: vec![0.0; n] }
    }

    /// Given angles (radians).
    pub fn given(theta: Vec<f64>) -> Result<Self> {
        for (i, t) in theta.iter().enumerate() {
            finite(&format!("frame angle of agent {}", i + 1), *t)?;
        }
        Ok(Self { theta })
    }

    /// Angles drawn uniformly from [−π, π) with a seed.
    pub fn seeded(n: usize, seed: u64) -> Self {
        let mut rng = seeded(seed, 0x6672_616d_6573);
        let theta = (0..n).map(|_| rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI)).collect();
        Self { theta }
    }

    /// The frame angles θ_i, one per agent.
    pub fn angles(&self) -> &[f64] {
        &self.theta
    }

    /// Refuses a frame set whose length is not `n`.
    pub fn check_len(&self, n: usize) -> Result<()> {
        if self.theta.len() == n {
            Ok(())
        } else {
            Err(ModelError::WrongLength { what: "frame angles".into(), expected: n, got: self.theta.len() })
        }
    }

    /// A global vector as agent i sees it: `R(−θ_i) v`.
    pub fn to_local(&self, i: usize, v: Vec2) -> Vec2 {
        Rotation2::new(-self.theta[i]) * v
    }

    /// A vector of agent i's frame in the global frame: `R(θ_i) v`.
    pub fn to_global(&self, i: usize, v: Vec2) -> Vec2 {
        Rotation2::new(self.theta[i]) * v
    }
}
