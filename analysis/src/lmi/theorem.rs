//! Which theorem a condition, a search or a certificate uses: the paper's Theorem 2 (refuted by
//! this toolkit's report, kept for reference) or Theorem 2′ (`docs/theorem2-corrected.md`), the
//! default of every design command.

use crate::error::{AnalysisError, Result};
use serde::{Deserialize, Serialize};

/// The theorem behind an LMI.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Theorem {
    /// The paper's Theorem 2, Ω of (27): unweighted gains, ρ bounded by the scalar ξ of (20).
    Paper,
    /// Theorem 2′, Ω′ of (T′7): weighted gains g_ω(β), g_λ(β), ρ bounded through the lag
    /// channel λ under Assumption 1′. Depends on τ_lo and τ_hi, not on δ alone.
    #[default]
    Corrected,
}

impl Theorem {
    /// Both theorems.
    pub const ALL: [Theorem; 2] = [Theorem::Paper, Theorem::Corrected];

    /// The command-line and JSON name (`paper`, `corrected`).
    pub fn name(self) -> &'static str {
        match self {
            Theorem::Paper => "paper",
            Theorem::Corrected => "corrected",
        }
    }
}

impl std::fmt::Display for Theorem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Theorem {
    type Err = AnalysisError;

    /// `paper` or `corrected`.
    fn from_str(s: &str) -> Result<Self> {
        Theorem::ALL.into_iter().find(|t| t.name() == s).ok_or_else(|| AnalysisError::SearchParameter {
            what: "theorem",
            why: format!("unknown theorem \"{s}\"; use corrected or paper"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn theorems_parse_from_their_names_and_corrected_is_the_default() {
        for t in Theorem::ALL {
            assert_eq!(t.name().parse::<Theorem>(), Ok(t));
        }
        assert_eq!(Theorem::default(), Theorem::Corrected);
        assert!("2".parse::<Theorem>().unwrap_err().to_string().contains("corrected or paper"));
    }
}
