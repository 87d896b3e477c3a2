//! Certificates of Theorem 2: the data `(N, K, β, δ, H, formation)` and the multipliers
//! `(µ, µ_i, S_a)` for which Ω of (27) is claimed negative definite, as JSON.

use crate::error::{check_decay_rate, check_delay_interval, check_gain, check_h, AnalysisError, Result};
use crate::theorem2::LmiData;
use pfc_models::{Formation, Vec2};
use serde::{Deserialize, Serialize};

/// The decision variables of Theorem 2: `µ > 0`, `µ_1 … µ_{N−1}`, and the symmetric 2×2
/// matrices `S_1 … S_N̄`, `S_a` belonging to the pair at position `a` of (9).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Multipliers {
    pub mu: f64,
    pub mus: Vec<f64>,
    #[serde(rename = "S")]
    pub s: Vec<[[f64; 2]; 2]>,
}

impl Multipliers {
    /// Lengths of Theorem 2 for N agents, finite entries, exactly symmetric S_a.
    pub fn validate(&self, n: usize) -> Result<()> {
        let bad = |why: String| Err(AnalysisError::Certificate(why));
        if self.mus.len() != n - 1 {
            return bad(format!("expected N - 1 = {} values in \"mus\", got {}", n - 1, self.mus.len()));
        }
        if self.s.len() != n * (n - 1) {
            return bad(format!("expected N(N - 1) = {} matrices in \"S\", got {}", n * (n - 1), self.s.len()));
        }
        if !self.mu.is_finite() || self.mus.iter().any(|x| !x.is_finite()) {
            return bad("\"mu\" and \"mus\" must be finite numbers".into());
        }
        for (a, s) in self.s.iter().enumerate() {
            if s.iter().flatten().any(|x| !x.is_finite()) {
                return bad(format!("S[{a}] has a non-finite entry"));
            }
            if s[0][1] != s[1][0] {
                return bad(format!("S[{a}] must be symmetric, got off-diagonal {} and {}", s[0][1], s[1][0]));
            }
        }
        Ok(())
    }
}

/// A claimed solution of Theorem 2's LMI, in SI units (m, s), self-contained: the formation
/// points travel with it, so a certificate can be checked without any other input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    #[serde(rename = "N")]
    pub n: usize,
    #[serde(rename = "K")]
    pub k: f64,
    pub beta: f64,
    pub delta: f64,
    #[serde(rename = "H")]
    pub h: f64,
    /// The target points `c_i`, `[x, y]` in metres.
    pub points: Vec<[f64; 2]>,
    #[serde(flatten)]
    pub multipliers: Multipliers,
}

impl Certificate {
    /// The certificate of the given SI multipliers for `data`.
    pub fn new(data: &LmiData, multipliers: Multipliers) -> Self {
        Certificate {
            n: data.formation.n(),
            k: data.k,
            beta: data.beta,
            delta: data.delta,
            h: data.h,
            points: data.formation.points().iter().map(|p| [p.x, p.y]).collect(),
            multipliers,
        }
    }

    /// Reads and validates a certificate; every malformation is an error saying what to fix.
    pub fn from_json(text: &str) -> Result<Self> {
        let cert: Self = serde_json::from_str(text).map_err(|e| {
            AnalysisError::Certificate(format!(
                "not a certificate in the JSON format `max-delay --certificate-out` writes: {e}"
            ))
        })?;
        cert.validate()?;
        Ok(cert)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a certificate of finite numbers always serialises")
    }

    /// The formation of the certificate's points.
    pub fn formation(&self) -> Result<Formation> {
        Ok(Formation::from_points(self.points.iter().map(|p| Vec2::new(p[0], p[1])).collect())?)
    }

    /// Checks every field: N ≥ 2 matching the points, K > 0, β ≥ 0, δ ≥ 0, H > 0, multipliers.
    pub fn validate(&self) -> Result<()> {
        if self.n < 2 {
            return Err(pfc_models::ModelError::TooFewAgents(self.n).into());
        }
        if self.points.len() != self.n {
            return Err(AnalysisError::Certificate(format!(
                "\"N\" is {} but there are {} points",
                self.n,
                self.points.len()
            )));
        }
        check_gain(self.k)?;
        check_decay_rate(self.beta)?;
        check_delay_interval(self.delta)?;
        check_h(self.h)?;
        self.formation()?;
        self.multipliers.validate(self.n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Certificate {
        Certificate {
            n: 2,
            k: 1e-3,
            beta: 0.01,
            delta: 0.1 + 0.2,
            h: 72.0,
            points: vec![[6.0, 0.0], [-6.0, 1.0 / 3.0]],
            multipliers: Multipliers { mu: 1.0 / 7.0, mus: vec![2.0f64.sqrt()], s: vec![[[1.0, 0.1], [0.1, 2.0]]; 2] },
        }
    }

    #[test]
    fn json_round_trip_is_bit_exact() {
        let c = sample();
        let back = Certificate::from_json(&c.to_json()).unwrap();
        assert_eq!(back, c);
        assert_eq!(back.delta.to_bits(), c.delta.to_bits());
        assert!(c.to_json().contains("\"mus\"") && c.to_json().contains("\"S\""));
    }

    /// Certificates are proven as read: a round trip through JSON must not move any number
    /// (serde_json's `float_roundtrip` parsing).
    #[test]
    fn json_round_trip_keeps_every_bit_of_random_numbers() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut c = sample();
        for _ in 0..2000 {
            let x = f64::from_bits(rng.gen::<u64>() >> 2 | 0x3000_0000_0000_0000);
            c.multipliers.mu = x;
            let back = Certificate::from_json(&c.to_json()).unwrap();
            assert_eq!(back.multipliers.mu.to_bits(), x.to_bits(), "{x:e}");
        }
    }

    #[test]
    fn malformed_certificates_are_errors_that_say_what_to_fix() {
        let mut c = sample();
        c.multipliers.mus.clear();
        let e = Certificate::from_json(&c.to_json()).unwrap_err().to_string();
        assert!(e.contains("mus"), "{e}");
        let mut c = sample();
        c.multipliers.s[1][0][1] = 0.2;
        assert!(Certificate::from_json(&c.to_json()).unwrap_err().to_string().contains("symmetric"));
        let mut c = sample();
        c.k = -1.0;
        assert_eq!(Certificate::from_json(&c.to_json()), Err(AnalysisError::Gain(-1.0)));
        let mut c = sample();
        c.n = 3;
        assert!(Certificate::from_json(&c.to_json()).unwrap_err().to_string().contains("points"));
        assert!(Certificate::from_json("{\"N\": 2}").unwrap_err().to_string().contains("missing field"));
        assert!(Certificate::from_json("not json").is_err());
    }
}
