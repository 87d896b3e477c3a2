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

/// The outcome of checking one claim.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Verdict {
    /// Holds: backed by a checked certificate or by the stated sampling budget.
    Verified,
    /// Fails: with a counterexample that reproduces it.
    Refuted {
        /// The failing case, with everything needed to replay it.
        counterexample: Counterexample,
    },
    /// Neither: why not.
    Inconclusive {
        /// Why the check could neither confirm nor refute the claim.
        why: String,
    },
}

impl Verdict {
    /// The verdict's status as the report prints it: `verified`, `refuted` or `inconclusive`.
    pub fn label(&self) -> &'static str {
        match self {
            Self::Verified => "verified",
            Self::Refuted { .. } => "refuted",
            Self::Inconclusive { .. } => "inconclusive",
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
            Verdict::Verified => {}
            Verdict::Refuted { counterexample } => self.refute(counterexample),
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
    /// The outcome: verified, refuted (with a counterexample) or inconclusive.
    pub verdict: Verdict,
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
}
