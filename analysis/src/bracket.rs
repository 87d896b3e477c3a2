//! One bracket for every command and the fuzzer (docs/limits.md): each theorem's certified end
//! beside the end proven unreachable by controller (6) whatever the theorem, or the error of
//! that end's search, which never reads as a result. The two ends are different kinds of
//! proof (a certificate that passed its theorem's check; an enclosed root that Theorem U
//! carries to the nonlinear loop), and the gap between them measures each theorem.
//!
//! Each end is searched once, here: a theorem decided by an LMI of the paper ([`DecayTheorem::lmi`])
//! by the paper's Algorithms 1–2 (or the fast search) with its H and options, every other
//! theorem by the interface's searches ([`crate::theorems::search`]) below the proven upper
//! end, so that a new theorem needs no edit here.

use crate::design::{
    max_delay, max_rate, CertifiedDelay, DelayFrame, DesignProblem, RateReport, SearchOptions, TheoremChoice,
};
use crate::error::Result;
use crate::limits::obstruction::{Obstruction, SearchBudget};
use crate::limits::upper::{
    best_rate_over_gains, cover_all_gains, delay_upper_end, rate_upper_end, DeltaSearch, DeltaUpper, GainCover,
};
use crate::linear::local::LocalRegion;
use crate::lmi::theorem::Theorem;
use crate::rigorous::check::Check;
use crate::search::Progress;
use crate::theorems::search::{delta_ceiling, largest_beta, largest_delta, DelaySteps, RATE_TOLERANCE};
use crate::theorems::{by_name, listed_name, CertificateData, DecayTheorem, Proof, Proven, Scope, TheoremCertificate};
use crate::Certificate;
use pfc_models::{DelayBounds, Formation};
use serde::Serialize;

/// The relative tolerance of the LMI theorems' β bisection in a bracket (their own searches').
pub const LMI_RATE_TOLERANCE: f64 = 1e-3;

/// What a bracket is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// The width δ (s) of the delay interval, at one gain, rate and placement.
    Delay,
    /// The decay rate β (1/s), on one interval.
    Rate,
}

/// One theorem's certified end: its certificate (which passed the theorem's check) at the
/// largest δ or β its search found, none, or why the theorem was not searched here.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifiedEnd {
    theorem: &'static str,
    /// The certified δ (s) or β (1/s) (`None`: none certified, or not searched).
    pub value: Option<f64>,
    /// The certificate and its check.
    pub proven: Option<Proven>,
    /// Why the theorem was not searched here (N above its limit), if so.
    pub not_searched: Option<String>,
    /// What the search cost: certificates attempted (an LMI theorem's: solves).
    pub attempts: usize,
}

impl CertifiedEnd {
    /// The end `proven` of `theorem` at `value` (`None`: its search certified nothing), after
    /// `attempts`.
    pub fn found(theorem: &dyn DecayTheorem, value: Option<f64>, proven: Option<Proven>, attempts: usize) -> Self {
        Self { theorem: listed_name(theorem), value, proven, not_searched: None, attempts }
    }

    /// The end of a theorem that was not searched, and why.
    pub fn not_searched(theorem: &dyn DecayTheorem, why: String) -> Self {
        Self { theorem: listed_name(theorem), value: None, proven: None, not_searched: Some(why), attempts: 0 }
    }

    /// An LMI search's value (its δ_max or β_max) with its certificate and final check, as an
    /// end of `theorem`, after `solves` LMI solves.
    pub fn of_lmi(theorem: &dyn DecayTheorem, found: Option<(f64, &Certificate, &Check)>, solves: usize) -> Self {
        let proven = found.map(|(_, certificate, check)| Proven {
            certificate: TheoremCertificate::new(theorem, CertificateData::Lmi(Box::new(certificate.clone()))),
            proof: Proof::of_lmi(*check),
        });
        let value = found.map(|f| f.0);
        Self { theorem: listed_name(theorem), value, proven, not_searched: None, attempts: solves }
    }

    /// The theorem of this end.
    pub fn theorem(&self) -> &'static dyn DecayTheorem {
        by_name(self.theorem).expect("constructed from a listed theorem")
    }
}

/// An end as JSON: the theorem, what it proves, the value, its interval and β, the constant of
/// J, Theorem N's region, and the certificate (as its file).
impl Serialize for CertifiedEnd {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct End<'a> {
            theorem: &'static str,
            symbol: &'static str,
            scope: Scope,
            value: Option<f64>,
            tau_lo: Option<f64>,
            tau_hi: Option<f64>,
            beta: Option<f64>,
            c_squared: Option<f64>,
            #[serde(skip_serializing_if = "Option::is_none")]
            region: Option<&'a LocalRegion>,
            #[serde(skip_serializing_if = "Option::is_none")]
            not_searched: Option<&'a str>,
            attempts: usize,
            #[serde(skip_serializing_if = "Option::is_none")]
            certificate: Option<&'a TheoremCertificate>,
        }
        let theorem = self.theorem();
        let case = self.proven.as_ref().map(|p| p.certificate.case());
        End {
            theorem: theorem.name(),
            symbol: theorem.symbol(),
            scope: theorem.scope(),
            value: self.value,
            tau_lo: case.map(|c| c.3),
            tau_hi: case.map(|c| c.4),
            beta: case.map(|c| c.2),
            c_squared: self.proven.as_ref().and_then(|p| p.proof.j_constant()),
            region: self.proven.as_ref().and_then(|p| p.proof.region()),
            not_searched: self.not_searched.as_deref(),
            attempts: self.attempts,
            certificate: self.proven.as_ref().map(|p| &p.certificate),
        }
        .serialize(serializer)
    }
}

/// The proven-unreachable end (docs/limits.md): δ's, β's or β's over every gain; none found; or
/// the error of its search (an error is not a result: it is shown as one).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Unreachable {
    /// δ's end: an obstruction, or none found up to a δ (`None`: not searched; null).
    Delay(Option<DeltaUpper>),
    /// β's end: every β above `beta` is unreachable.
    Rate {
        /// The refuted rate (1/s).
        beta: f64,
        /// Its proof.
        obstruction: Obstruction,
    },
    /// β over every gain: no gain K > 0 reaches β at or above `beta_at_least`.
    AllGains {
        /// The rate no gain reaches (1/s).
        beta_at_least: f64,
        /// The cover of every a = NK > 0 that proves it.
        cover: GainCover,
    },
    /// β's search found none, or the cover over gains did not close (null).
    NoneFound,
    /// The search failed: its error.
    Failed {
        /// The error, in words.
        error: String,
    },
}

impl Unreachable {
    /// δ's end from its search's result.
    pub fn delay<E: std::fmt::Display>(upper: std::result::Result<DeltaUpper, E>) -> Self {
        match upper {
            Ok(u) => Unreachable::Delay(Some(u)),
            Err(e) => Unreachable::Failed { error: e.to_string() },
        }
    }

    /// β's end from its search's result.
    pub fn rate<E: std::fmt::Display>(upper: std::result::Result<Option<Obstruction>, E>) -> Self {
        match upper {
            Ok(Some(o)) => Unreachable::Rate { beta: o.refutes_above(), obstruction: o },
            Ok(None) => Unreachable::NoneFound,
            Err(e) => Unreachable::Failed { error: e.to_string() },
        }
    }

    /// The δ (s) or β (1/s) from which everything is proven unreachable, if proven.
    pub fn value(&self) -> Option<f64> {
        match self {
            Unreachable::Delay(upper) => upper.as_ref().and_then(DeltaUpper::delta),
            Unreachable::Rate { beta, .. } => Some(*beta),
            Unreachable::AllGains { beta_at_least, .. } => Some(*beta_at_least),
            Unreachable::NoneFound | Unreachable::Failed { .. } => None,
        }
    }
}

/// One theorem's gap: its certified end against the proven-unreachable one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Gap {
    /// The theorem's `--theorem` name.
    pub theorem: &'static str,
    /// Its certified δ or β (`None`: nothing certified).
    pub certified: Option<f64>,
    /// The proven-unreachable δ or β.
    pub refuted: f64,
    /// certified / refuted (0 when nothing is certified).
    pub ratio: f64,
}

/// A bracket: every theorem's certified end beside the proven-unreachable end.
#[derive(Debug, Clone, PartialEq)]
pub struct Bracket {
    /// What it is on.
    pub quantity: Quantity,
    /// Each theorem's end, in the order searched.
    pub certified: Vec<CertifiedEnd>,
    /// The end proven unreachable, none, or its search's error.
    pub unreachable: Unreachable,
}

impl Bracket {
    /// The end of the theorem named `theorem`, if it was searched.
    pub fn end(&self, theorem: &str) -> Option<&CertifiedEnd> {
        self.certified.iter().find(|e| e.theorem == theorem)
    }

    /// The certified δ or β of the theorem named `theorem`.
    pub fn certified_value(&self, theorem: &str) -> Option<f64> {
        self.end(theorem)?.value
    }

    /// Each searched theorem's gap, when the unreachable end is proven.
    pub fn gaps(&self) -> Vec<Gap> {
        let Some(refuted) = self.unreachable.value() else { return Vec::new() };
        self.certified
            .iter()
            .filter(|e| e.not_searched.is_none())
            .map(|e| {
                let certified = e.value;
                Gap { theorem: e.theorem, certified, refuted, ratio: certified.unwrap_or(0.0) / refuted }
            })
            .collect()
    }

    /// Whether either end is proven: some theorem certified, or the unreachable end proven.
    pub fn proven(&self) -> bool {
        self.unreachable.value().is_some() || self.certified.iter().any(|e| e.proven.is_some())
    }
}

/// As JSON: `quantity`, `certified` (each theorem's end by name, in order), `refuted` and `gap`.
impl Serialize for Bracket {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        struct Ends<'a>(&'a [CertifiedEnd]);
        impl Serialize for Ends<'_> {
            fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
                use serde::ser::SerializeMap;
                let mut map = serializer.serialize_map(Some(self.0.len()))?;
                for e in self.0 {
                    map.serialize_entry(e.theorem, e)?;
                }
                map.end()
            }
        }
        let mut s = serializer.serialize_struct("Bracket", 4)?;
        s.serialize_field("quantity", &self.quantity)?;
        s.serialize_field("certified", &Ends(&self.certified))?;
        s.serialize_field("refuted", &self.unreachable)?;
        s.serialize_field("gap", &self.gaps())?;
        s.end()
    }
}

/// How an LMI theorem's end is searched: H of Assumption 1 (`None`: the theorem's default)
/// and the search's options (Algorithms 1–2 or the fast search). The other theorems need
/// neither.
#[derive(Debug, Clone, Copy)]
pub struct LmiSearch<'a> {
    /// H (m²).
    pub h: Option<f64>,
    /// The search's options.
    pub options: &'a SearchOptions,
}

impl LmiSearch<'static> {
    /// Each theorem's default H and the default search.
    pub fn defaults() -> Self {
        static OPTIONS: std::sync::OnceLock<SearchOptions> = std::sync::OnceLock::new();
        LmiSearch { h: None, options: OPTIONS.get_or_init(SearchOptions::default) }
    }
}

/// The δ bracket at gain K, rate β and placement `frame`: the proven upper end first, then each
/// theorem's largest δ (the interface's searches below that end). Errors: a theorem's search
/// failing (not the upper end's, which is kept as [`Unreachable::Failed`]).
pub fn delay_bracket(
    formation: &Formation,
    (gain, beta, frame): (f64, f64, DelayFrame),
    theorems: &[&'static dyn DecayTheorem],
    lmi: LmiSearch,
    progress: &mut dyn FnMut(Progress),
) -> Result<Bracket> {
    let upper = delay_upper_end(formation, gain, beta, frame, DeltaSearch::DEFAULT);
    let ceiling = delta_ceiling(upper.as_ref().ok());
    let certified = theorems
        .iter()
        .map(|t| delay_end(*t, formation, (gain, beta, frame), ceiling, lmi, progress))
        .collect::<Result<Vec<_>>>()?;
    Ok(Bracket { quantity: Quantity::Delay, certified, unreachable: Unreachable::delay(upper) })
}

/// One theorem's largest δ at (K, β, `frame`): an LMI theorem's by its search (`max_delay`),
/// any other's by [`largest_delta`] below `ceiling` (a proven upper end, if known); refused
/// theorems (N above their limit) are not searched. The δ every command certifies and fuzzes on.
///
/// # Errors
/// Those of the theorem's search.
pub fn delay_end(
    theorem: &'static dyn DecayTheorem,
    formation: &Formation,
    (gain, beta, frame): (f64, f64, DelayFrame),
    ceiling: Option<f64>,
    lmi: LmiSearch,
    progress: &mut dyn FnMut(Progress),
) -> Result<CertifiedEnd> {
    if let Err(e) = theorem.fits(formation.n()) {
        return Ok(CertifiedEnd::not_searched(theorem, e.to_string()));
    }
    match theorem.lmi() {
        Some(which) => {
            let problem = DesignProblem::new(formation.clone(), beta, lmi.h, TheoremChoice::placed(which, frame))?;
            let report = max_delay(&problem, gain, lmi.options, progress)?;
            let found = report.certified.as_ref().map(|c: &CertifiedDelay| (c.delta_max, &c.certificate, &c.check));
            Ok(CertifiedEnd::of_lmi(theorem, found, report.lmi_solves))
        }
        None => {
            let steps = DelaySteps { ceiling, ..DelaySteps::DEFAULT };
            let answer = largest_delta(theorem, formation, gain, beta, frame, steps)?;
            Ok(CertifiedEnd::found(theorem, answer.delta(), answer.proven, answer.attempts))
        }
    }
}

/// The β bracket at gain K on `bounds`: the proven upper end, then each theorem's largest β.
pub fn rate_bracket(
    formation: &Formation,
    gain: f64,
    bounds: DelayBounds,
    theorems: &[&'static dyn DecayTheorem],
    lmi: LmiSearch,
    progress: &mut dyn FnMut(Progress),
) -> Result<Bracket> {
    let unreachable = Unreachable::rate(rate_upper_end(formation, gain, bounds, SearchBudget::DEFAULT));
    let certified =
        theorems.iter().map(|t| rate_end(*t, formation, gain, bounds, lmi, progress)).collect::<Result<_>>()?;
    Ok(Bracket { quantity: Quantity::Rate, certified, unreachable })
}

/// One theorem's largest β at K on `bounds`: an LMI theorem's by its bisection (`max_rate`, to
/// [`LMI_RATE_TOLERANCE`]), any other's by [`largest_beta`] (to [`RATE_TOLERANCE`]).
///
/// # Errors
/// Those of the theorem's search.
pub fn rate_end(
    theorem: &'static dyn DecayTheorem,
    formation: &Formation,
    gain: f64,
    bounds: DelayBounds,
    lmi: LmiSearch,
    progress: &mut dyn FnMut(Progress),
) -> Result<CertifiedEnd> {
    if let Err(e) = theorem.fits(formation.n()) {
        return Ok(CertifiedEnd::not_searched(theorem, e.to_string()));
    }
    match theorem.lmi() {
        Some(which) => {
            let report = lmi_rate(formation, gain, which, bounds, lmi, progress)?;
            let found = lmi_found(&report);
            Ok(CertifiedEnd::of_lmi(theorem, found, report.lmi_solves))
        }
        None => {
            let answer = largest_beta(theorem, formation, gain, bounds, RATE_TOLERANCE)?;
            Ok(CertifiedEnd::found(theorem, answer.beta(), answer.proven, answer.attempts))
        }
    }
}

/// A β search's β_max with its certificate and check, when all three exist.
fn lmi_found(r: &RateReport) -> Option<(f64, &Certificate, &Check)> {
    Some((r.beta_max?, r.certificate.as_ref()?, r.check.as_ref()?))
}

fn lmi_rate(
    formation: &Formation,
    gain: f64,
    which: Theorem,
    bounds: DelayBounds,
    lmi: LmiSearch,
    progress: &mut dyn FnMut(Progress),
) -> Result<RateReport> {
    let (lo, hi) = (bounds.lo(), bounds.hi());
    max_rate(formation, gain, lmi.h, which, lo, hi, lmi.options, LMI_RATE_TOLERANCE, progress)
}

/// β over all gains on one interval: the best an LMI theorem certifies on a grid of gains, and
/// the rate no gain reaches (a cover of every a = NK > 0).
#[derive(Debug, Clone, PartialEq)]
pub struct GainsBracket {
    /// The LMI theorem's β at each gain of the grid.
    pub grid: Vec<RateReport>,
    /// The floating-point supremum over a log grid of gains of the best rate with equal delays
    /// (1/s): the estimate the cover proves from above.
    pub estimate: f64,
    /// The best of the grid beside the cover: a β bracket over every gain.
    pub bracket: Bracket,
}

impl GainsBracket {
    /// The largest β on the grid, with its gain.
    pub fn best_certified(&self) -> Option<(f64, f64)> {
        self.grid.iter().filter_map(|r| r.beta_max.map(|b| (r.k, b))).max_by(|x, y| x.1.total_cmp(&y.1))
    }
}

/// The β bracket over all gains on `bounds`: `theorem` (an LMI theorem) at `gains` (1/s), and a
/// cover of every gain at the estimate raised by `margin` (relative, > 0), then by 2, 4, 8 times
/// that if the cover does not close. Errors: a theorem that is not an LMI's, and its searches'.
pub fn gains_bracket(
    formation: &Formation,
    theorem: &'static dyn DecayTheorem,
    bounds: DelayBounds,
    gains: &[f64],
    margin: f64,
    lmi: LmiSearch,
    progress: &mut dyn FnMut(Progress),
) -> Result<GainsBracket> {
    let which = theorem.lmi().ok_or_else(|| crate::AnalysisError::SearchParameter {
        what: "theorem",
        why: format!("the bracket over all gains searches an LMI theorem's grid, not {}", theorem.name()),
    })?;
    let grid =
        gains.iter().map(|&k| lmi_rate(formation, k, which, bounds, lmi, progress)).collect::<Result<Vec<_>>>()?;
    let estimate = best_rate_over_gains(bounds);
    let unreachable = [1.0, 2.0, 4.0, 8.0]
        .iter()
        .find_map(|m| cover_all_gains(bounds, estimate * (1.0 + margin * m)))
        .map_or(Unreachable::NoneFound, |cover| Unreachable::AllGains { beta_at_least: cover.bound, cover });
    let best = grid.iter().filter_map(|r| r.beta_max.map(|b| (r, b))).max_by(|x, y| x.1.total_cmp(&y.1)).map(|x| x.0);
    let solves = grid.iter().map(|r| r.lmi_solves).sum();
    let end = CertifiedEnd::of_lmi(theorem, best.and_then(lmi_found), solves);
    Ok(GainsBracket {
        grid,
        estimate,
        bracket: Bracket { quantity: Quantity::Rate, certified: vec![end], unreachable },
    })
}

/// The gains of `gains_bracket`'s grid: `count` values of K = a/N with a log-spaced over
/// [1e-4, 1e-1] 1/s (for N agents).
pub fn gain_grid(n: usize, count: usize) -> Vec<f64> {
    (0..count).map(|j| 1e-4 * 1e3f64.powf(j as f64 / (count.max(2) - 1) as f64) / n as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theorems::{Corrected, Linearised, Local};

    /// N = 4, K = 5e-3, β = 0.01 from τ_lo = 0: every sound theorem's δ lies below the proven
    /// unreachable end, Theorem 2′'s is the LMI search's own δ_max, and each gap is its ratio.
    #[test]
    fn a_delay_bracket_orders_every_theorems_end_below_the_unreachable_end() {
        let f = Formation::circle(4, 6.0).unwrap();
        let theorems: [&'static dyn DecayTheorem; 3] = [&Corrected, &Local, &Linearised];
        let frame = DelayFrame::TauLo(0.0);
        let b = delay_bracket(&f, (5e-3, 0.01, frame), &theorems, LmiSearch::defaults(), &mut |_| {}).unwrap();
        let up = b.unreachable.value().expect("an obstruction near 69 s");
        assert!(b.proven() && b.gaps().len() == 3);
        for g in b.gaps() {
            let c = g.certified.unwrap_or_else(|| panic!("{} certifies", g.theorem));
            assert!(c > 5.0 && c < up && (g.ratio - c / up).abs() < 1e-15, "{g:?}");
        }
        let problem = DesignProblem::corrected(f.clone(), 0.01, None, frame).unwrap();
        let own = max_delay(&problem, 5e-3, &SearchOptions::default(), &mut |_| {}).unwrap();
        assert_eq!(b.certified_value("corrected"), own.delta_max());
        let json = serde_json::to_value(&b).unwrap();
        assert_eq!(json["certified"]["local"]["theorem"], "local");
        assert!(json["certified"]["local"]["region"].is_object() && json["refuted"]["outcome"] == "refuted");
    }

    /// A failed upper-end search is kept as an error, never as "none proven".
    #[test]
    fn an_unreachable_end_whose_search_failed_reads_as_its_error() {
        let failed = Unreachable::delay::<&str>(Err("the search ran out of budget"));
        assert_eq!(failed.value(), None);
        assert_eq!(serde_json::to_value(&failed).unwrap()["error"], "the search ran out of budget");
        let b = Bracket { quantity: Quantity::Delay, certified: vec![], unreachable: failed };
        assert!(!b.proven() && b.gaps().is_empty());
    }
}
