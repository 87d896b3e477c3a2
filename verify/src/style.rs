//! How a figure's curves look, as data: who each curve speaks for ([`Role`], one look per
//! role in every figure — the renderer's style table), whether it is a known curve (a line)
//! or sparse samples (markers only, nothing drawn between them), and the shaded brackets
//! between a certified and a proven-unreachable end.

use serde::Serialize;

/// Who a curve speaks for. The renderer gives each role one colour, dash and marker, the same
/// in every figure, so that "Theorem 2′" reads the same wherever it appears.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Theorem 2′: the sound certificate for the real (nonlinear) loop.
    Theorem2Prime,
    /// Theorem L: the certificate of the linearised loop.
    TheoremL,
    /// Theorem U: proven unreachable above (per-pair constant delays).
    Unreachable,
    /// Proven unreachable with equal constant delays only (a weaker upper end).
    EqualDelays,
    /// The paper's Theorem 2 (refuted): what its LMI certifies.
    PaperTheorem2,
    /// A value the paper states or simulates (β = 0.01, Example 1's δ = 60 s).
    PaperValue,
    /// A geometric limit, e.g. δ ≤ 2τ̄ (the interval cannot start below 0).
    Limit,
    /// Any other curve: the k-th colour of the palette.
    Curve(usize),
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Draw {
    /// A curve known between its points (dense samples or an exact line): joined; a NaN
    /// point breaks it (a gap, never a zero).
    Line,
    /// Sparse samples: markers only, nothing drawn between them.
    Markers,
}

/// One series' look: its role, how it is drawn, the case it belongs to (a marker shape of
/// its own, so that coinciding cases stay distinguishable) and its panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Look {
    /// Who the curve speaks for.
    pub role: Role,
    /// Line or markers.
    pub draw: Draw,
    /// The case (e.g. N = 4, 6, 8), when a figure holds several: its marker shape.
    pub case: Option<usize>,
    /// The panel (0: the first) the series is drawn in.
    pub panel: usize,
}

impl Look {
    /// A known curve of `role` in the first panel.
    pub fn line(role: Role) -> Self {
        Look { role, draw: Draw::Line, case: None, panel: 0 }
    }

    /// Sparse samples of `role` in the first panel.
    pub fn markers(role: Role) -> Self {
        Look { role, draw: Draw::Markers, case: None, panel: 0 }
    }

    /// The same look for case `k`.
    pub fn case(self, k: usize) -> Self {
        Look { case: Some(k), ..self }
    }

    /// The same look in panel `p`.
    pub fn in_panel(self, p: usize) -> Self {
        Look { panel: p, ..self }
    }
}

/// What a shaded bracket at one sample means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BandKind {
    /// Neither certified nor proven unreachable (between the two ends).
    Unknown,
    /// Every value in the band is proven unreachable (e.g. every δ > 0).
    Refuted,
}

/// A shaded vertical bracket `[lo, hi]` at the sample `x` (drawn a few px wide: nothing is
/// shaded between samples, where neither end is known).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Band {
    /// The panel.
    pub panel: usize,
    /// What the shading means.
    pub kind: BandKind,
    /// The sample.
    pub x: f64,
    /// Its lower end.
    pub lo: f64,
    /// Its upper end.
    pub hi: f64,
}

/// One panel's axes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axes {
    /// The panel's own title (above it).
    pub title: String,
    /// The x-axis label (with units).
    pub x_label: String,
    /// The y-axis label (with units).
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
}

/// A styled figure: a look per series (in the order of [`Figure::series`](crate::Figure)),
/// brackets, the panels' axes and the legend.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Styled {
    /// One look per series.
    pub looks: Vec<Look>,
    /// Shaded brackets.
    pub bands: Vec<Band>,
    /// The panels side by side, left to right; empty: one panel with the figure's own axis
    /// labels and `log_x` below.
    pub panels: Vec<Axes>,
    /// A logarithmic x axis (one-panel figures).
    pub log_x: bool,
    /// The legend's entries; empty: one per labelled series (empty labels skipped).
    pub legend: Vec<(Legend, String)>,
}

/// A legend entry's sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Legend {
    /// A series' look.
    Look(Look),
    /// A case's marker shape (black).
    Case(usize),
    /// A bracket's shading.
    Band(BandKind),
}
