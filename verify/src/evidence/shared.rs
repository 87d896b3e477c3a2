//! Evidence that more than one checker reads, computed once per report run: the report's
//! registry makes one [`SharedEvidence`] per run and hands it to every checker; the first
//! checker that asks for a piece computes it (a second one asking meanwhile waits for it),
//! later ones read it. A new run (a new value) computes everything afresh, so two runs stay
//! independent.

use crate::evidence::linear::LinearEvidence;
use crate::verdict::Profile;
use std::sync::OnceLock;

/// One run's shared evidence, for one profile.
#[derive(Debug)]
pub struct SharedEvidence {
    profile: Profile,
    linear: OnceLock<LinearEvidence>,
}

impl SharedEvidence {
    /// Nothing computed yet, for `profile`.
    pub fn new(profile: Profile) -> Self {
        SharedEvidence { profile, linear: OnceLock::new() }
    }

    /// The run's profile.
    pub fn profile(&self) -> Profile {
        self.profile
    }

    /// The linearised loop's δ brackets and rate curve (the `limits` and `theorem-l`
    /// checkers'), computed on first use.
    pub fn linear(&self) -> &LinearEvidence {
        self.linear.get_or_init(|| LinearEvidence::compute(self.profile))
    }
}
