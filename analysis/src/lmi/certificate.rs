//! Certificates of Theorem 2 or 2′: the theorem, the data `(N, K, β, δ, τ_lo, τ_hi, H,
//! formation)` and the multipliers `(µ, µ_i, S_a[, S^λ_a])` for which Ω of (27), or Ω′ of (T′7),
//! is claimed negative definite, as JSON.

use crate::error::{
    check_decay_rate, check_delay_interval, check_gain, check_h, check_h_attainable, check_tau_lo, AnalysisError,
    Result,
};
use crate::lmi::lmi_data::LmiData;
use crate::lmi::theorem::Theorem;
use pfc_models::error::num;
use pfc_models::{Formation, Vec2};
use serde::{Deserialize, Serialize};

/// The decision variables of Theorem 2: `µ > 0`, `µ_1 … µ_{N−1}`, and the symmetric 2×2
/// matrices `S_1 … S_N̄`, `S_a` belonging to the pair at position `a` of (9); Theorem 2′ adds
/// the lag channel's `S^λ_1 … S^λ_N̄` (empty for the paper's theorem).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Multipliers {
    /// µ of Theorem 2 (the rigorous check requires µ > 0).
    pub mu: f64,
    /// µ_1 … µ_{N−1}: the weights x_2 … x_N of X1 and X2 in (27) (x_1 = 1).
    pub mus: Vec<f64>,
    /// S_a, N̄ = N(N − 1) symmetric 2×2 matrices in the pair order of (9) (`"S"` in JSON).
    #[serde(rename = "S")]
    pub s: Vec<[[f64; 2]; 2]>,
    /// S^λ_a of Theorem 2′'s lag channel, N̄ matrices in the pair order of (9); empty for the
    /// paper's theorem (`"S_lambda"` in JSON, omitted when empty).
    #[serde(rename = "S_lambda", default, skip_serializing_if = "Vec::is_empty")]
    pub s_lambda: Vec<[[f64; 2]; 2]>,
}

impl Multipliers {
    /// Lengths of `theorem` for N agents, finite entries, exactly symmetric S_a (and S^λ_a).
    pub fn validate_for(&self, n: usize, theorem: Theorem) -> Result<()> {
        self.validate(n)?;
        let expected = match theorem {
            Theorem::Paper => 0,
            Theorem::Corrected => n * (n - 1),
        };
        if self.s_lambda.len() != expected {
            return Err(AnalysisError::Certificate(format!(
                "theorem \"{theorem}\" needs {expected} matrices in \"S_lambda\", got {}",
                self.s_lambda.len()
            )));
        }
        check_symmetric_finite("S_lambda", &self.s_lambda)
    }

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
        check_symmetric_finite("S", &self.s)
    }
}

fn check_symmetric_finite(name: &str, matrices: &[[[f64; 2]; 2]]) -> Result<()> {
    for (a, s) in matrices.iter().enumerate() {
        if s.iter().flatten().any(|x| !x.is_finite()) {
            return Err(AnalysisError::Certificate(format!("{name}[{a}] has a non-finite entry")));
        }
        if s[0][1] != s[1][0] {
            return Err(AnalysisError::Certificate(format!(
                "{name}[{a}] must be symmetric, got off-diagonal {} and {}",
                num(s[0][1]),
                num(s[1][0])
            )));
        }
    }
    Ok(())
}

/// A claimed solution of Theorem 2's LMI, in SI units (m, s), self-contained: the formation
/// points travel with it, so a certificate can be checked without any other input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// The theorem whose LMI the multipliers solve; `certify` checks against that one.
    pub theorem: Theorem,
    /// The delay interval `[τ_lo, τ_hi]` (s) the certificate is for; `δ = τ_hi − τ_lo`. The
    /// paper's Ω depends on δ alone; Ω′ on both bounds.
    pub tau_lo: f64,
    /// τ_hi (s), the upper end of the delay interval.
    pub tau_hi: f64,
    /// N, the number of agents (`"N"` in JSON).
    #[serde(rename = "N")]
    pub n: usize,
    /// The control gain K (1/s) (`"K"` in JSON).
    #[serde(rename = "K")]
    pub k: f64,
    /// The decay rate β (1/s).
    pub beta: f64,
    /// The width δ = τ_hi − τ_lo (s) of the delay interval.
    pub delta: f64,
    /// H of Assumption 1 (m²) (`"H"` in JSON).
    #[serde(rename = "H")]
    pub h: f64,
    /// The target points `c_i`, `[x, y]` in metres.
    pub points: Vec<[f64; 2]>,
    /// The multipliers, flattened into the certificate's JSON object.
    #[serde(flatten)]
    pub multipliers: Multipliers,
}

impl Certificate {
    /// The certificate of the given SI multipliers for `data`.
    pub fn new(data: &LmiData, multipliers: Multipliers) -> Self {
        Certificate {
            theorem: data.theorem,
            tau_lo: data.tau_lo,
            tau_hi: data.tau_hi(),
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
        let not_json = |e: serde_json::Error| AnalysisError::Certificate(format!("not a certificate (not JSON): {e}"));
        pfc_models::json::check_unique_keys(text).map_err(not_json)?;
        let value: serde_json::Value = serde_json::from_str(text).map_err(not_json)?;
        const FIELDS: [&str; 13] =
            ["theorem", "tau_lo", "tau_hi", "N", "K", "beta", "delta", "H", "points", "mu", "mus", "S", "S_lambda"];
        if let Some(object) = value.as_object() {
            if let Some(unknown) = object.keys().find(|k| !FIELDS.contains(&k.as_str())) {
                return Err(AnalysisError::Certificate(format!(
                    "unknown field \"{unknown}\" (the fields are {})",
                    FIELDS.join(", ")
                )));
            }
        }
        for field in ["theorem", "tau_lo", "tau_hi"] {
            if value.get(field).is_none() {
                return Err(AnalysisError::Certificate(format!(
                    "the file has no \"{field}\": a certificate must name its theorem (\"corrected\" or \"paper\") and its delay interval (\"tau_lo\", \"tau_hi\"); regenerate it with `max-delay --certificate-out`"
                )));
            }
        }
        let cert: Self = serde_json::from_value(value).map_err(|e| {
            AnalysisError::Certificate(format!(
                "not a certificate in the JSON format `max-delay --certificate-out` writes: {e}"
            ))
        })?;
        cert.validate()?;
        Ok(cert)
    }

    /// The certificate as pretty-printed JSON, the format [`Certificate::from_json`] reads; every
    /// finite number round-trips bit for bit.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a certificate of finite numbers always serialises")
    }

    /// The formation of the certificate's points.
    pub fn formation(&self) -> Result<Formation> {
        Ok(Formation::from_points(self.points.iter().map(|p| Vec2::new(p[0], p[1])).collect())?)
    }

    /// Checks every field and the hypotheses the design commands check before they produce a
    /// certificate: N ≥ 2 matching the points (finite, distinct, within
    /// [`pfc_models::formation::max_coordinate`]), K > 0, β ≥ 0, δ ≥ 0, 0 < H ≤ Σ_j Σ_i ‖c_ji‖²
    /// (Assumption 1 can hold near the formation: else Ω ≺ 0 certifies nothing), the interval,
    /// and multipliers of the theorem's lengths.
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
        check_tau_lo(self.tau_lo)?;
        let width = self.tau_hi - self.tau_lo;
        if !(self.tau_hi.is_finite() && (width - self.delta).abs() <= 4.0 * f64::EPSILON * self.tau_hi.abs()) {
            return Err(AnalysisError::Certificate(format!(
                "\"tau_hi\" - \"tau_lo\" = {} must equal \"delta\" = {}",
                num(width),
                num(self.delta)
            )));
        }
        if self.theorem == Theorem::Corrected && self.tau_hi <= 0.0 {
            return Err(AnalysisError::Certificate("Theorem 2' needs tau_hi > 0".into()));
        }
        check_h_attainable(&self.formation()?, self.h)?;
        self.multipliers.validate_for(self.n, self.theorem)
    }

    /// The data of the certificate (theorem, interval and all).
    pub fn data(&self) -> Result<LmiData> {
        LmiData::new(self.formation()?, self.k, self.beta, self.delta, self.h)?.with_theorem(self.theorem, self.tau_lo)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Certificate {
        Certificate {
            theorem: Theorem::Paper,
            tau_lo: 0.0,
            tau_hi: 0.1 + 0.2,
            n: 2,
            k: 1e-3,
            beta: 0.01,
            delta: 0.1 + 0.2,
            h: 72.0,
            points: vec![[6.0, 0.0], [-6.0, 1.0 / 3.0]],
            multipliers: Multipliers {
                mu: 1.0 / 7.0,
                mus: vec![2.0f64.sqrt()],
                s: vec![[[1.0, 0.1], [0.1, 2.0]]; 2],
                s_lambda: vec![],
            },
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
        assert!(Certificate::from_json("{\"N\": 2}").unwrap_err().to_string().contains("\"theorem\""));
        let mut v: serde_json::Value = serde_json::from_str(&sample().to_json()).unwrap();
        v.as_object_mut().unwrap().remove("K");
        assert!(Certificate::from_json(&v.to_string()).unwrap_err().to_string().contains("missing field"));
        assert!(Certificate::from_json("not json").is_err());
    }

    #[test]
    fn a_certificate_without_theorem_or_interval_is_an_error_that_says_so() {
        for field in ["theorem", "tau_lo", "tau_hi"] {
            let mut v: serde_json::Value = serde_json::from_str(&sample().to_json()).unwrap();
            v.as_object_mut().unwrap().remove(field);
            let e = Certificate::from_json(&v.to_string()).unwrap_err().to_string();
            assert!(e.contains(field) && e.contains("theorem"), "{e}");
        }
        let mut c = sample();
        c.theorem = Theorem::Corrected;
        let e = Certificate::from_json(&c.to_json()).unwrap_err().to_string();
        assert!(e.contains("S_lambda"), "{e}");
        let mut c = sample();
        c.tau_hi = 5.0;
        assert!(Certificate::from_json(&c.to_json()).unwrap_err().to_string().contains("tau_hi"));
        let mut v: serde_json::Value = serde_json::from_str(&sample().to_json()).unwrap();
        v.as_object_mut().unwrap().insert("extra".into(), 1.into());
        assert!(Certificate::from_json(&v.to_string()).is_err(), "unknown fields are rejected");
    }
}
