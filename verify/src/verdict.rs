//! What a checker returns: a typed verdict with the evidence behind it. The report renders
//! these values and nothing else.

use crate::command::Command;
use crate::findings::Findings;
use crate::quantity::{Quantity, Value};
use serde::Serialize;
use std::collections::BTreeMap;

/// How much effort a check spends: `Quick` for `cargo test`, `Full` for the report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Profile {
    /// Small budgets, for `cargo test`.
    Quick,
    /// The report's budgets.
    Full,
}

impl Profile {
    /// The profile as text: `quick` or `full`.
    pub fn label(self) -> &'static str {
        self.pick("quick", "full")
    }

    /// `quick` in the quick profile, `full` otherwise.
    pub fn pick<T>(self, quick: T, full: T) -> T {
        match self {
            Self::Quick => quick,
            Self::Full => full,
        }
    }
}

/// The outcome of checking one claim, by kind: what the evidence says about the claim as the
/// paper states it. Each checker picks the kind from its evidence (a counterexample, a
/// corrected reading that passes, the verdict of the result it rests on), never from text;
/// the report's preamble defines every kind once ([`Verdict::KINDS`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Verdict {
    /// Holds: backed by a checked certificate or by the stated sampling budget.
    Verified,
    /// False as stated: with a counterexample that reproduces it, and no correction of the
    /// printed text that the check found to pass.
    Refuted {
        /// The failing case, with everything needed to replay it.
        counterexample: Counterexample,
    },
    /// False as printed, true once corrected (a typo, a rounding): the printed claim fails on
    /// the counterexample, the corrected one passes the same check.
    Corrected {
        /// The failing case of the printed claim.
        counterexample: Counterexample,
        /// The correction, and the evidence that the corrected claim passes.
        correction: String,
    },
    /// Holds as the paper states it, but the toolkit's stricter reading (a value the paper
    /// leaves open, fixed by the toolkit) fails.
    Stricter {
        /// The failing case of the stricter reading.
        counterexample: Counterexample,
        /// In what form the claim holds, with the number that shows it.
        holds: String,
    },
    /// Reproduced numerically, but resting on a result that is false as stated: the numbers
    /// match the paper and certify nothing.
    RestsOnRefuted {
        /// The claim rested on (its title).
        on: String,
    },
    /// Neither: why not.
    Inconclusive {
        /// Why the check could neither confirm nor refute the claim.
        why: String,
    },
}

impl Verdict {
    /// Every kind's label with its definition, in order of severity, for the report's preamble.
    pub const KINDS: [(&'static str, &'static str); 6] = [
        ("false as stated", "a counterexample, replayable, refutes the claim as printed and no correction of the text was found that passes"),
        ("false as printed, true corrected", "the printed claim fails on a counterexample; a stated correction (a typo, a rounding) passes the same check"),
        ("holds; stricter reading fails", "the claim holds as the paper states it (the number that shows it is given); the toolkit's stricter reading, a value the paper leaves open, fails"),
        ("reproduced; rests on a refuted result", "the paper's numbers are reproduced, but they come from a result that is false as stated, so they certify nothing"),
        ("verified", "a checked certificate, or no counterexample within the stated budget, supports the claim"),
        ("inconclusive", "the evidence decides neither way (a failed solve or run, a NaN, too few cases); never read as verified"),
    ];

    /// The verdict's kind as the report prints it (one of [`Verdict::KINDS`]).
    pub fn label(&self) -> &'static str {
        Self::KINDS[self.rank()].0
    }

    /// The kind's index in [`Verdict::KINDS`] (0: false as stated … 5: inconclusive).
    pub fn rank(&self) -> usize {
        match self {
            Self::Refuted { .. } => 0,
            Self::Corrected { .. } => 1,
            Self::Stricter { .. } => 2,
            Self::RestsOnRefuted { .. } => 3,
            Self::Verified => 4,
            Self::Inconclusive { .. } => 5,
        }
    }

    /// The counterexample of a failing claim or reading, if any.
    pub fn counterexample(&self) -> Option<&Counterexample> {
        match self {
            Self::Refuted { counterexample }
            | Self::Corrected { counterexample, .. }
            | Self::Stricter { counterexample, .. } => Some(counterexample),
            _ => None,
        }
    }

    /// False as stated (a [`Verdict::Refuted`]): what a result resting on it inherits.
    pub fn is_false_as_stated(&self) -> bool {
        matches!(self, Self::Refuted { .. })
    }

    /// A refutation whose correction passes: [`Verdict::Corrected`] when `correction` is
    /// `Some`, the refutation unchanged otherwise (any other verdict is kept).
    pub fn corrected_by(self, correction: Option<String>) -> Self {
        match (self, correction) {
            (Self::Refuted { counterexample }, Some(correction)) => Self::Corrected { counterexample, correction },
            (v, _) => v,
        }
    }

    /// A refutation of the stricter reading while the claim as stated holds:
    /// [`Verdict::Stricter`] when `holds` is `Some`, the refutation unchanged otherwise.
    pub fn holding_as_stated(self, holds: Option<String>) -> Self {
        match (self, holds) {
            (Self::Refuted { counterexample }, Some(holds)) => Self::Stricter { counterexample, holds },
            (v, _) => v,
        }
    }
}

/// Settles the verdicts of claims that rest on another claim ([`ClaimReport::rests_on`]): a
/// verified claim whose basis is false as stated becomes [`Verdict::RestsOnRefuted`]. Every
/// other verdict is kept (an inconclusive claim stays inconclusive, a refutation stays), and a
/// basis that was not run leaves the claim as it is.
pub fn settle(claims: &mut [ClaimReport]) {
    let basis: Vec<Option<String>> = claims
        .iter()
        .map(|c| {
            let on = c.rests_on.as_deref()?;
            claims.iter().find(|b| b.id == on && b.verdict.is_false_as_stated()).map(|b| b.title.clone())
        })
        .collect();
    for (c, on) in claims.iter_mut().zip(basis) {
        if let (Verdict::Verified, Some(on)) = (&c.verdict, on) {
            c.verdict = Verdict::RestsOnRefuted { on };
        }
    }
}

/// Everything a checker's verdict rests on, gathered before anything is decided: refutations
/// (each with its counterexample) and doubts (failed solves or runs, missing evidence). The
/// verdict is decided once, by [`Tally::decide`]: refuted if any refutation was recorded,
/// whatever failed beside it; else inconclusive if any doubt was; else verified. The order in
/// which evidence arrives does not matter, so a later failure cannot overwrite a refutation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tally {
    refutations: Vec<Counterexample>,
    doubts: Vec<String>,
}

impl Tally {
    /// An empty tally: it decides *verified*, so a checker must record a doubt when it has
    /// nothing to go on.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records a refutation with the counterexample that shows it.
    pub fn refute(&mut self, counterexample: Counterexample) {
        self.refutations.push(counterexample);
    }

    /// Records why the evidence is incomplete (a failed solve or run, too few trials, …).
    pub fn doubt(&mut self, why: impl Into<String>) {
        self.doubts.push(why.into());
    }

    /// Records a doubt when `condition` holds.
    pub fn doubt_if(&mut self, condition: bool, why: impl FnOnce() -> String) {
        if condition {
            self.doubt(why());
        }
    }

    /// Records a partial verdict: a refutation, a doubt, or nothing for *verified*.
    pub fn absorb(&mut self, v: Verdict) {
        match v {
            Verdict::Verified | Verdict::RestsOnRefuted { .. } => {}
            Verdict::Refuted { counterexample }
            | Verdict::Corrected { counterexample, .. }
            | Verdict::Stricter { counterexample, .. } => self.refute(counterexample),
            Verdict::Inconclusive { why } => self.doubt(why),
        }
    }

    /// Refuted > inconclusive > verified: the first refutation recorded, else every doubt
    /// joined, else verified.
    pub fn decide(self) -> Verdict {
        match self.refutations.into_iter().next() {
            Some(counterexample) => Verdict::Refuted { counterexample },
            None if !self.doubts.is_empty() => Verdict::Inconclusive { why: self.doubts.join("; ") },
            None => Verdict::Verified,
        }
    }
}

/// A reproducible failure: what was run, with every parameter, and where applicable a scenario
/// file (TOML) that `pfc simulate --scenario` replays, with its delay table.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Counterexample {
    /// What was run and what failed, in words.
    pub description: String,
    /// Every parameter of the failing run, by name (values as printed).
    pub parameters: BTreeMap<String, String>,
    /// A scenario file (TOML text) that replays the failure, if it is a simulation.
    pub scenario: Option<String>,
    /// The replay CSV the scenario refers to (file name, text).
    pub replay: Option<(String, String)>,
}

/// A table of numbers, rendered as Markdown.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Table {
    /// The caption printed above the table.
    pub caption: String,
    /// The column headings.
    pub header: Vec<String>,
    /// The rows, one cell per column, already formatted.
    pub rows: Vec<Vec<String>>,
}

/// A figure as data; the report renders it to SVG.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figure {
    /// File name under `figures/`, e.g. `lemma1-gains.svg`.
    pub file: String,
    /// The figure's title.
    pub title: String,
    /// The x-axis label (with units).
    pub x_label: String,
    /// The y-axis label (with units).
    pub y_label: String,
    /// Whether the y axis is logarithmic.
    pub log_y: bool,
    /// Whether the series are curves y(x) or planar paths.
    pub kind: FigureKind,
    /// The named series, each a list of points `(x, y)`.
    pub series: Vec<(String, Vec<(f64, f64)>)>,
}

/// How a [`Figure`]'s series are drawn.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FigureKind {
    /// Curves y(x), one colour per series.
    Lines,
    /// Curves y(x) in consecutive groups of `kinds.len()` series: one colour per group (named
    /// by its first series' label up to `": "`), one line style per kind (named `kinds[k]`).
    GroupedLines {
        /// The kinds' names, in the order of the series within a group.
        kinds: Vec<String>,
    },
    /// Planar paths (x, y), one per agent, start and end marked; the final positions are
    /// joined along `outline`, cycles of agent indices (the target shape's own edges).
    Paths {
        /// The target's edges as closed cycles of agent indices (0-based).
        outline: Vec<Vec<usize>>,
    },
    /// Curves each in the look of its role (the shared style table), lines or markers,
    /// with shaded brackets, optional log axes and panels side by side.
    Styled(Box<crate::style::Styled>),
}

/// One claim of the paper, checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimReport {
    /// Short id used for anchors and snapshots, e.g. `lemma1`.
    pub id: String,
    /// The claim's name, e.g. "Lemma 1".
    pub title: String,
    /// What the paper states, in one or two sentences.
    pub statement: String,
    /// The outcome, by kind ([`Verdict::KINDS`]).
    pub verdict: Verdict,
    /// The id of the claim this one's conclusion depends on (e.g. Corollary 1 on Theorem 2):
    /// [`settle`] turns *verified* into *reproduced; rests on a refuted result* when that claim
    /// is false as stated.
    pub rests_on: Option<String>,
    /// The one number that matters most, with its meaning, e.g. "largest L2 gain found 0.998".
    pub key_number: String,
    /// How the check was made: the independent route, budgets, tolerances.
    pub method: String,
    /// Labelled numbers behind the verdict, in the order they were added, for display only:
    /// what other code reads is in [`ClaimReport::findings`].
    pub quantities: Vec<Quantity>,
    /// The typed findings the paper-vs-toolkit table and the tests read.
    pub findings: Findings,
    /// Tables of evidence: the one at [`ClaimReport::shown_table`], which carries the claim, is
    /// shown in the section; the others (bulk data) are written as CSV beside the figures and
    /// linked.
    pub tables: Vec<Table>,
    /// The index of the table shown in the section (`None`: every table is bulk data).
    pub shown_table: Option<usize>,
    /// Figures of evidence, rendered to SVG: the first is shown in the section, the others linked.
    pub figures: Vec<Figure>,
    /// Data files written beside the figures: `(file name under figures/, CSV text)`.
    pub data: Vec<(String, String)>,
    /// Free-form remarks (ambiguities settled, modelling choices, differences from the paper).
    pub notes: Vec<String>,
    /// Commands that reproduce the numbers.
    pub commands: Vec<Command>,
}

impl ClaimReport {
    /// Adds a labelled quantity to the section.
    pub fn show(&mut self, label: impl Into<String>, value: Value) {
        self.quantities.push(Quantity { label: label.into(), value });
    }

    /// Adds a real number with its unit (`""` for a ratio).
    pub fn show_real(&mut self, label: impl Into<String>, v: f64, unit: &'static str) {
        self.show(label, Value::real(v, unit));
    }

    /// Adds a count.
    pub fn show_count(&mut self, label: impl Into<String>, n: usize) {
        self.show(label, Value::Count(n));
    }

    /// A report for claim `id` titled `title` stating `statement`, not yet checked: the verdict is
    /// inconclusive ("not checked") and the evidence empty.
    pub fn new(id: &str, title: &str, statement: &str) -> Self {
        Self {
            id: id.into(),
            title: title.into(),
            statement: statement.into(),
            verdict: Verdict::Inconclusive { why: "not checked".into() },
            rests_on: None,
            key_number: String::new(),
            method: String::new(),
            quantities: Vec::new(),
            findings: Findings::None,
            tables: Vec::new(),
            shown_table: Some(0),
            figures: Vec::new(),
            data: Vec::new(),
            notes: Vec::new(),
            commands: Vec::new(),
        }
    }
}

/// Rounds to `digits` significant digits, for snapshots and tables that must not flicker in
/// the last bits.
pub fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    format!("{:.*e}", digits.saturating_sub(1), x)
}

/// `x` to `digits` significant digits in plain notation ("49.9", "0.125", "875") when
/// 0.1 ≤ |x| < 1e5, in scientific notation otherwise ("5.09e-4", "4.1e7"): the report's
/// numbers at the precision their method resolves.
pub fn plain(x: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if !(1e-1..1e5).contains(&a) {
        return sig(x, digits);
    }
    let rounded: f64 = sig(x, digits).parse().unwrap_or(x);
    let magnitude = rounded.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    format!("{rounded:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cx(what: &str) -> Counterexample {
        Counterexample { description: what.into(), ..Counterexample::default() }
    }

    #[test]
    fn a_refutation_outranks_every_doubt_in_either_order() {
        let mut early = Tally::new();
        early.refute(cx("planted"));
        early.doubt("a later solve failed");
        let mut late = Tally::new();
        late.doubt("an earlier run failed");
        late.refute(cx("planted"));
        for t in [early, late] {
            assert!(
                matches!(t.decide(), Verdict::Refuted { counterexample } if counterexample.description == "planted")
            );
        }
    }

    #[test]
    fn doubts_join_and_an_empty_tally_verifies() {
        let mut t = Tally::new();
        t.absorb(Verdict::Verified);
        t.absorb(Verdict::Inconclusive { why: "a".into() });
        t.doubt_if(true, || "b".into());
        t.doubt_if(false, || "c".into());
        assert_eq!(t.decide(), Verdict::Inconclusive { why: "a; b".into() });
        assert_eq!(Tally::new().decide(), Verdict::Verified);
    }

    #[test]
    fn plain_numbers_keep_their_significant_digits_and_fall_back_to_scientific_far_from_one() {
        assert_eq!(plain(49.875, 3), "49.9");
        assert_eq!(plain(8.656, 3), "8.66");
        assert_eq!(plain(0.12512, 3), "0.125");
        assert_eq!(plain(874.6, 3), "875");
        assert_eq!(plain(99.96, 3), "100");
        assert_eq!(plain(5.08789e-4, 3), "5.09e-4");
        assert_eq!(plain(4.1e7, 2), "4.1e7");
        assert_eq!(plain(-0.0046, 2), "-4.6e-3");
    }

    fn claim(id: &str, verdict: Verdict, rests_on: Option<&str>) -> ClaimReport {
        let mut c = ClaimReport::new(id, &format!("Title {id}"), "");
        c.verdict = verdict;
        c.rests_on = rests_on.map(String::from);
        c
    }

    #[test]
    fn a_verified_claim_resting_on_a_claim_false_as_stated_is_settled_as_reproduced_only() {
        let refuted = || Verdict::Refuted { counterexample: cx("root") };
        let mut claims = vec![
            claim("base", refuted(), None),
            claim("on-base", Verdict::Verified, Some("base")),
            claim("doubtful", Verdict::Inconclusive { why: "x".into() }, Some("base")),
            claim("on-missing", Verdict::Verified, Some("absent")),
            claim("on-corrected", Verdict::Verified, Some("typo")),
            claim("typo", refuted().corrected_by(Some("sign".into())), None),
        ];
        settle(&mut claims);
        assert_eq!(claims[1].verdict, Verdict::RestsOnRefuted { on: "Title base".into() });
        assert_eq!(claims[1].verdict.label(), "reproduced; rests on a refuted result");
        assert!(matches!(claims[2].verdict, Verdict::Inconclusive { .. }), "a doubt is kept");
        assert_eq!(claims[3].verdict, Verdict::Verified, "a basis not run changes nothing");
        assert_eq!(claims[4].verdict, Verdict::Verified, "a corrected basis is not false as stated");
    }

    #[test]
    fn a_refutation_becomes_corrected_or_stricter_only_with_the_evidence_that_the_other_reading_passes() {
        let refuted = || Verdict::Refuted { counterexample: cx("c") };
        assert_eq!(refuted().corrected_by(None), refuted());
        assert_eq!(refuted().holding_as_stated(None), refuted());
        assert_eq!(Verdict::Verified.corrected_by(Some("x".into())), Verdict::Verified);
        let corrected = refuted().corrected_by(Some("sign".into()));
        assert_eq!(corrected.label(), "false as printed, true corrected");
        assert_eq!(corrected.counterexample().map(|c| c.description.as_str()), Some("c"));
        let stricter = refuted().holding_as_stated(Some("H ≤ 0.03 H₀".into()));
        assert_eq!(stricter.label(), "holds; stricter reading fails");
        let mut t = Tally::new();
        t.absorb(stricter);
        assert!(t.decide().is_false_as_stated(), "a partial verdict's counterexample is a refutation of the whole");
        let labels: Vec<&str> = Verdict::KINDS.iter().map(|k| k.0).collect();
        let mut unique = labels.clone();
        unique.dedup();
        assert_eq!(unique.len(), 6, "{labels:?}");
    }
}
