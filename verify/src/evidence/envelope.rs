//! What Theorem 2′ promises of a trial, measured: the envelope `max_t J(t)e^{2βt}/J(0)`,
//! Assumption 1′ along the run and Lemma 2′'s ρ bound at every step (the evidence of the
//! Theorem 2′ checker and of the fuzzer's `theorem2` property with `--theorem corrected`); and
//! the one rule by which a trial is judged against Theorem L's `c²·e^{−2βt}J(0)`
//! ([`leaves_linearised_bound`], the report's Theorem L trials and `fuzz --theorem linearised`).

use crate::evidence::trials::{DelayKind, Start, TrialSetup};
use pfc_models::metrics::{alignment_sums, error_decay_rate, error_norm_sq, error_samples};
use pfc_models::{System, Trajectory, Vec2};

/// `max_t J(t)e^{2βt}/J(0)` may exceed 1 by this much (zero-order hold, O(dt) per unit time).
pub const ENVELOPE_SLACK: f64 = 0.01;

/// Theorem L's `c²·e^{−2βt}J(0)` (first order) may be exceeded by this much in a
/// simulated trial (zero-order hold, second-order terms of the start's size).
pub const LINEARISED_SLACK: f64 = 0.02;

/// Whether a trial whose `max_t J(t)e^{2βt}/J(0)` is `envelope` (∞ for a diverged run, NaN for
/// one that could not be measured) leaves Theorem L's bound: `envelope > bound·(1 + LINEARISED_SLACK)`
/// with `bound = c²` of a checked certificate
/// ([`pfc_analysis::linear::theorem_l::LinearisedCheck::j_constant`]): (TL8) bounds `‖Px‖` by
/// `c·e^{−βt}‖Px(0)‖`, i.e. `J` by `c²·e^{−2βt}J(0)` to first order. The one judging rule of the
/// report's Theorem L trials and of `fuzz --theorem linearised`.
pub fn leaves_linearised_bound(envelope: f64, bound: f64) -> bool {
    envelope.is_nan() || envelope > bound * (1.0 + LINEARISED_SLACK)
}

/// `max_t J(t)e^{2βt}/J(0)` of a finished run over its whole length (∞ if it diverged): what
/// Theorem L's trials measure (Assumption 1′ plays no role there).
pub fn linearised_envelope(tr: &Trajectory, formation: &pfc_models::Formation, beta: f64) -> f64 {
    let (envelope, _) = envelopes(tr, formation, beta, None);
    if tr.diverged() || !envelope.is_finite() {
        f64::INFINITY
    } else {
        envelope
    }
}

/// `(max_t J(t)e^{2βt}/J(0), the same over the steps before failed_step)`, both starting at 1.
fn envelopes(tr: &Trajectory, f: &pfc_models::Formation, beta: f64, failed_step: Option<usize>) -> (f64, f64) {
    let j0 = error_norm_sq(&tr.positions(0), f);
    let (mut envelope, mut envelope_while_assumed) = (1.0f64, 1.0f64);
    for k in 0..=tr.steps() {
        let j = error_norm_sq(&tr.positions(k), f);
        let t = tr.time(k);
        if j > 1e-24 * j0 {
            let e = j * (2.0 * beta * t).exp() / j0;
            envelope = envelope.max(e);
            if failed_step.is_none_or(|s| k < s) {
                envelope_while_assumed = envelope_while_assumed.max(e);
            }
        }
    }
    (envelope, envelope_while_assumed)
}

/// One simulated trial, measured against Theorem 2′.
#[derive(Debug, Clone)]
pub struct EnvelopeTrial {
    /// How the trial's delays were chosen.
    pub kind: DelayKind,
    /// Where the trial starts.
    pub start: Start,
    /// The seed of the trial's frames, start and random delays.
    pub seed: u64,
    /// `max_t J(t)e^{2βt}/J(0)`: Theorem 2′ claims ≤ 1 where Assumption 1′ holds.
    pub envelope: f64,
    /// Least-squares rate of ‖ē‖ (informative).
    pub rate: Option<f64>,
    /// `min_t min_i ½(|v^τ_i| + |v|) / H` and `min_t |v| / H`: Assumption 1′ holds iff both ≥ 1 and > 0.
    pub assumption: f64,
    /// Lemma 2′: `max ‖ρ_i‖/‖v^τ_i − v‖` over the steps where Assumption 1′ holds at that step.
    pub rho_ratio: f64,
    /// Whether the simulator stopped the run as diverged.
    pub diverged: bool,
    /// `J(0)` (m²): whether the start lies in the certificate's region of starts.
    pub j0: f64,
    /// When Assumption 1′ first failed (s), if it did.
    pub assumption_failed_at: Option<f64>,
    /// `max J(t)e^{2βt}/J(0)` over the steps before Assumption 1′ first failed (the whole run
    /// if it never did): Theorem 2′ claims ≤ 1 there.
    pub envelope_while_assumed: f64,
}

impl EnvelopeTrial {
    /// Whether Assumption 1′ held along the whole run (`assumption ≥ 1`) and the run did not diverge.
    pub fn assumption_holds(&self) -> bool {
        self.assumption >= 1.0 && !self.diverged
    }

    /// Whether the trial contradicts Theorem 2′: before Assumption 1′ first failed (along the
    /// whole run if it never did), `J(t)e^{2βt}/J(0)` exceeded `1 + ENVELOPE_SLACK`. A run that
    /// leaves the assumption is tested up to that time, not discarded.
    pub fn refutes(&self) -> bool {
        !self.diverged && self.envelope_while_assumed > 1.0 + ENVELOPE_SLACK
    }
}

impl TrialSetup {
    /// Runs trial `seed` under `kind` and measures `max_t J(t)e^{2βt}/J(0)` over the whole run
    /// ([`linearised_envelope`], ∞ if it diverged): the measure of Theorem L's trials, to be judged
    /// by [`leaves_linearised_bound`]. `record` keeps the delays (for replay files).
    pub fn linearised_trial(
        &self,
        kind: &DelayKind,
        seed: u64,
        beta: f64,
        record: bool,
    ) -> pfc_models::Result<(f64, Trajectory, System)> {
        let (tr, system) = self.run(kind, seed, record)?;
        Ok((linearised_envelope(&tr, &system.formation, beta), tr, system))
    }

    /// Runs trial `seed` under `kind` with recorded delays and measures it against Theorem 2′ at
    /// rate β and its default H = H₀/4 ([`pfc_analysis::lmi::region::default_h`]).
    pub fn envelope_trial(
        &self,
        kind: &DelayKind,
        seed: u64,
        beta: f64,
    ) -> pfc_models::Result<(EnvelopeTrial, Trajectory, System)> {
        let (tr, system) = self.run(kind, seed, true)?;
        let h = pfc_analysis::lmi::region::default_h(&self.formation, pfc_analysis::Theorem::Corrected);
        let trial = measure(&tr, &system, kind.clone(), self.start, seed, beta, h);
        Ok((trial, tr, system))
    }
}

/// Envelope, rate, Assumption 1′ and Lemma 2′'s ρ ratio of a finished run.
/// `beta` is the rate of the envelope, `h` the H of Assumption 1′.
pub fn measure(
    tr: &Trajectory,
    system: &System,
    kind: DelayKind,
    start: Start,
    seed: u64,
    beta: f64,
    h: f64,
) -> EnvelopeTrial {
    let f = &system.formation;
    let j0 = error_norm_sq(&tr.positions(0), f);
    let (assumption, rho_ratio, failed_step) = assumption_rho_and_failure(tr, system, h);
    let (envelope, envelope_while_assumed) = envelopes(tr, f, beta, failed_step);
    let diverged = tr.diverged() || !envelope.is_finite();
    let rate = error_decay_rate(&error_samples(tr, f), 0.0);
    EnvelopeTrial {
        kind,
        start,
        seed,
        envelope: if diverged { f64::INFINITY } else { envelope },
        rate,
        assumption,
        rho_ratio,
        diverged,
        j0,
        assumption_failed_at: failed_step.map(|k| tr.time(k)),
        envelope_while_assumed: if diverged { f64::INFINITY } else { envelope_while_assumed },
    }
}

/// `(min_t A1′ ratio, max ρ ratio where A1′ holds and the gap is above rounding)`: `v` is the (X, Y) of (8) for the current
/// positions, `v^τ_i` for agent i's delayed measurement set `q_ki(t − τ_ki(t))`;
/// `‖ρ_i‖ = H‖e^{iα^τ_i} − e^{iα}‖` with `α^τ_i` the controller's own angle turned into the
/// global frame.
pub fn assumption_and_rho(tr: &Trajectory, system: &System, h: f64) -> (f64, f64) {
    let (assumption, rho, _) = assumption_rho_and_failure(tr, system, h);
    (assumption, rho)
}

/// [`assumption_and_rho`] and the first step at which Assumption 1′ fails, if any.
fn assumption_rho_and_failure(tr: &Trajectory, system: &System, h: f64) -> (f64, f64, Option<usize>) {
    let f = &system.formation;
    let n = f.n();
    let pairs = f.pairs();
    let theta = system.frames.angles();
    let (mut assumption, mut rho_ratio, mut failed) = (f64::INFINITY, 0.0f64, None);
    let mut p = vec![Vec2::zeros(); n];
    for k in 0..tr.steps() {
        let t = tr.time(k);
        let (x, y) = alignment_sums(&tr.positions(k), f);
        let v = Vec2::new(x, y);
        for (i, theta_i) in theta.iter().enumerate() {
            for (m, slot) in p.iter_mut().enumerate() {
                *slot = if m == i {
                    Vec2::zeros()
                } else {
                    let tau = tr.tau(k, pairs.index(m, i)).unwrap_or(0.0);
                    tr.position_at(m, t - tau) - tr.position_at(i, t - tau)
                };
            }
            let (xt, yt) = alignment_sums(&p, f);
            let vt = Vec2::new(xt, yt);
            let a1 = if v.norm() > 0.0 { 0.5 * (vt.norm() + v.norm()) / h } else { 0.0 };
            assumption = assumption.min(a1);
            if a1 < 1.0 && failed.is_none() {
                failed = Some(k);
            }
            let alpha_tau = tr.alpha(k, i) + theta_i;
            let alpha = y.atan2(x);
            let rho = h * (Vec2::new(alpha_tau.cos(), alpha_tau.sin()) - Vec2::new(alpha.cos(), alpha.sin())).norm();
            let gap = (vt - v).norm();
            // Below 1e-8 H the gap is at the level of the rounding of α^τ_i (≈ 1e-16 rad × H).
            if a1 >= 1.0 && gap > 1e-8 * h {
                rho_ratio = rho_ratio.max(rho / gap);
            }
        }
    }
    (assumption, rho_ratio, failed)
}
