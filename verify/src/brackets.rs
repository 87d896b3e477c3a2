//! The bracket figures: δ against τ̄ and β against K, with every theorem in its own look
//! (the style table of [`crate::style`]), sparse samples as markers (nothing drawn between
//! them, where no end is known), "none" as a gap (never a zero), and at each sample the
//! unknown band between the certified and the proven-unreachable end shaded.
//!
//! The data are the checkers' typed findings: the limits checker's map and rate samples,
//! Theorem 2′'s intervals and rates, and Theorem 2's interval, so that the same numbers
//! appear wherever a figure shows them. [`summary_figure`] is the report's top figure.

use crate::findings::{CorrectedFindings, Findings, LimitsFindings, MapPoint, RateLimit};
use crate::paper;
use crate::style::{Axes, Band, BandKind, Legend, Look, Role, Styled};
use crate::verdict::{ClaimReport, Figure, FigureKind};

/// The report's summary figure: δ against τ̄ and β against K, side by side.
pub const SUMMARY_FILE: &str = "summary-bracket.svg";
/// δ against τ̄ alone.
pub const MAP_FILE: &str = "limits-delta-map.svg";
/// β against K alone.
pub const RATE_FILE: &str = "limits-rate-vs-gain.svg";

/// `x` to `digits` significant digits as a reader writes it: plain for 0.01 ≤ |x| < 10⁴
/// (`49.9`, `150`, `0.01`), else `6.41e-3`; trailing zeros dropped.
pub fn plain(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let sci = format!("{:.*e}", digits.saturating_sub(1), x);
    let (mantissa, exponent) = sci.split_once('e').expect("{:e} has an exponent");
    let exponent: i32 = exponent.parse().expect("an integer exponent");
    let trim = |t: &str| {
        if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t.to_string()
        }
    };
    if (-2..4).contains(&exponent) {
        let rounded: f64 = sci.parse().expect("a number");
        let decimals = (digits as i32 - 1 - exponent).max(0) as usize;
        trim(&format!("{rounded:.decimals$}"))
    } else {
        format!("{}e{exponent}", trim(mantissa))
    }
}

/// What other checkers found, drawn beside the limits: Theorem 2′ and the paper's Theorem 2.
#[derive(Debug, Clone, Copy, Default)]
pub struct Beside<'a> {
    /// Theorem 2′'s findings, if its checker ran.
    pub corrected: Option<&'a CorrectedFindings>,
    /// Theorem 2's findings, if its checker ran.
    pub theorem2: Option<&'a Findings>,
}

impl<'a> Beside<'a> {
    /// The findings of Theorem 2′ and Theorem 2 among `claims` (absent ones stay `None`).
    pub fn of(claims: &'a [ClaimReport]) -> Self {
        Beside {
            corrected: claims.iter().find_map(|c| c.findings.corrected()),
            theorem2: claims.iter().map(|c| &c.findings).find(|f| matches!(f, Findings::Theorem2(_))),
        }
    }
}

/// Series, looks and brackets of one panel.
#[derive(Default)]
struct Panel {
    series: Vec<(String, Vec<(f64, f64)>)>,
    looks: Vec<Look>,
    bands: Vec<Band>,
}

impl Panel {
    fn push(&mut self, label: String, look: Look, points: Vec<(f64, f64)>) {
        self.series.push((label, points));
        self.looks.push(look);
    }

    /// Both panels' series in one figure (the second's looks and bands moved to panel 1).
    fn beside(mut self, mut right: Panel) -> Panel {
        self.series.append(&mut right.series);
        self.looks.extend(right.looks.into_iter().map(|l| l.in_panel(1)));
        self.bands.extend(right.bands.into_iter().map(|b| Band { panel: 1, ..b }));
        self
    }

    fn figure(self, file: &str, title: String, axes: Vec<Axes>, legend: Vec<(Legend, String)>) -> Figure {
        let first = axes.first().cloned().expect("at least one panel");
        Figure {
            file: file.into(),
            title,
            x_label: first.x_label.clone(),
            y_label: first.y_label.clone(),
            log_y: first.log_y,
            kind: FigureKind::Styled(Box::new(Styled {
                looks: self.looks,
                bands: self.bands,
                log_x: first.log_x,
                panels: if axes.len() > 1 { axes } else { Vec::new() },
                legend,
            })),
            series: self.series,
        }
    }
}

/// Theorem 2′'s certified δ′ for `n` agents at `gain`, each at its τ̄ (an interval from
/// τ_lo = 0 sits at τ̄ = δ′/2); none certified: no point.
fn theorem2_prime_deltas(c: &CorrectedFindings, n: usize, gain: f64) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = c
        .intervals
        .iter()
        .filter(|i| i.n == n && crate::findings::same(i.gain, gain))
        .filter_map(|i| {
            let d = i.delta_prime_max.value()?;
            Some((i.tau_mean.unwrap_or(d / 2.0), d))
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts
}

/// The δ panel: the geometric limit δ ≤ 2τ̄, the proven upper ends, Theorem L, Theorem 2′,
/// the paper's Theorem 2 and Example 1's δ = 60 s at τ̄ = 150 s, and at each sampled τ̄ the
/// unknown band (or, where every δ > 0 is refuted, that refutation) shaded.
fn delta_panel(map: &[MapPoint], beside: Beside<'_>) -> Panel {
    let mut p = Panel::default();
    let Some(first) = map.first() else { return p };
    let (n, gain) = (first.n, first.gain);
    let prime = beside.corrected.map(|c| theorem2_prime_deltas(c, n, gain)).unwrap_or_default();
    let theorem2 = beside.theorem2.and_then(|f| f.theorem2_interval(n, gain));
    let (lo, hi) = paper::EXAMPLE1_DELAYS;
    let paper_point = (0.5 * (lo + hi), hi - lo);
    let x_max = map.iter().map(|m| m.tau_mean).fold(paper_point.0, f64::max);
    let values = map
        .iter()
        .flat_map(|m| [m.upper, m.equal_delays, m.linearised.value()])
        .flatten()
        .chain(prime.iter().map(|q| q.1))
        .chain(theorem2)
        .chain([paper_point.1]);
    let top = 1.1 * values.fold(0.0, f64::max);
    p.push(
        "δ ≤ 2τ̄: the interval starts at τ_lo ≥ 0".into(),
        Look::line(Role::Limit),
        vec![(0.0, 0.0), (top / 2.0, top)],
    );
    let at = |f: &dyn Fn(&MapPoint) -> Option<f64>| -> Vec<(f64, f64)> {
        map.iter().filter_map(|m| f(m).map(|v| (m.tau_mean, v))).collect()
    };
    p.push(
        "proven unreachable above (Theorem U, per-pair delays)".into(),
        Look::markers(Role::Unreachable),
        at(&|m| m.upper.filter(|_| !m.every_delta_refuted)),
    );
    p.push(
        "proven unreachable above, equal delays only".into(),
        Look::markers(Role::EqualDelays),
        at(&|m| m.equal_delays.filter(|_| !m.every_delta_refuted)),
    );
    p.push(
        "Theorem L certifies below (linearised loop)".into(),
        Look::markers(Role::TheoremL),
        at(&|m| m.linearised.value()),
    );
    if beside.corrected.is_some() {
        p.push("Theorem 2′ certifies below (real loop)".into(), Look::markers(Role::Theorem2Prime), prime.clone());
    }
    if let Some(d) = theorem2 {
        p.push(
            format!("the paper's Theorem 2: δ = {} s (refuted)", plain(d, 3)),
            Look::line(Role::PaperTheorem2),
            vec![(0.0, d), (x_max, d)],
        );
    }
    p.push(
        format!("the paper's Example 1: δ = {} s at τ̄ = {} s", plain(paper_point.1, 3), plain(paper_point.0, 3)),
        Look::markers(Role::PaperValue),
        vec![paper_point],
    );
    for m in map {
        let limit = (2.0 * m.tau_mean).min(top);
        let certified = m.linearised.value().into_iter().chain(prime.iter().filter(|q| q.0 == m.tau_mean).map(|q| q.1));
        let certified = certified.fold(0.0, f64::max);
        let (kind, lo, hi) = if m.every_delta_refuted {
            (BandKind::Refuted, 0.0, limit)
        } else {
            (BandKind::Unknown, certified, m.upper.unwrap_or(limit).min(limit))
        };
        p.bands.push(Band { panel: 0, kind, x: m.tau_mean, lo, hi });
    }
    p
}

/// Theorem 2′'s certified β for `n` agents on `delays`, at each gain it was computed for.
fn theorem2_prime_rates(c: &CorrectedFindings, n: usize, delays: (f64, f64)) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = c
        .rates
        .iter()
        .filter(|r| r.n == n && r.delays == delays)
        .filter_map(|r| Some((r.gain, r.beta_max.value()?)))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts
}

/// The β panel on Example 1's 120–180 s: the proven upper end at each K, the bound over all
/// gains, Theorem L, Theorem 2′ where computed, the paper's β = 0.01, and the unknown bands.
fn rate_panel(rates: &[RateLimit], over_gains: Option<f64>, beside: Beside<'_>) -> Panel {
    let mut p = Panel::default();
    let Some(first) = rates.first() else { return p };
    let prime = beside.corrected.map(|c| theorem2_prime_rates(c, first.n, paper::EXAMPLE1_DELAYS)).unwrap_or_default();
    let gains = rates.iter().map(|r| r.gain).chain(prime.iter().map(|q| q.0));
    let (k0, k1) = gains.fold((f64::INFINITY, 0.0_f64), |(a, b), k| (a.min(k), b.max(k)));
    p.push(
        "proven unreachable above at K (Theorem U)".into(),
        Look::markers(Role::Unreachable),
        rates.iter().filter_map(|r| Some((r.gain, r.upper?))).collect(),
    );
    if let Some(b) = over_gains {
        p.push(
            format!("no K reaches β ≥ {} (proof over all gains)", plain(b, 3)),
            Look::line(Role::Unreachable),
            vec![(k0, b), (k1, b)],
        );
    }
    p.push(
        "Theorem L certifies (linearised)".into(),
        Look::markers(Role::TheoremL),
        rates.iter().filter_map(|r| Some((r.gain, r.linearised?))).collect(),
    );
    if beside.corrected.is_some() {
        p.push("Theorem 2′ certifies (real loop)".into(), Look::markers(Role::Theorem2Prime), prime.clone());
    }
    p.push(
        format!("the paper's target β = {}", paper::EXAMPLE1_BETA),
        Look::line(Role::PaperValue),
        vec![(k0, paper::EXAMPLE1_BETA), (k1, paper::EXAMPLE1_BETA)],
    );
    for r in rates {
        let certified = r.linearised.into_iter().chain(prime.iter().filter(|q| q.0 == r.gain).map(|q| q.1));
        let lo = certified.fold(0.0, f64::max);
        if let Some(hi) = r.upper.or(over_gains) {
            p.bands.push(Band { panel: 0, kind: BandKind::Unknown, x: r.gain, lo, hi });
        }
    }
    p
}

fn delta_axes(title: String) -> Axes {
    Axes { title, x_label: "mean delay τ̄ [s]".into(), y_label: "δ [s]".into(), log_x: false, log_y: false }
}

fn rate_axes(title: String) -> Axes {
    Axes { title, x_label: "K [1/s]".into(), y_label: "β [1/s]".into(), log_x: true, log_y: false }
}

/// The legend entries of the shadings (the curves name themselves).
fn band_legend() -> Vec<(Legend, String)> {
    vec![
        (Legend::Band(BandKind::Unknown), "unknown: neither certified nor proven unreachable".into()),
        (Legend::Band(BandKind::Refuted), "every δ > 0 proven unreachable (rigid rotation)".into()),
    ]
}

/// The series' own legend entries, then the shadings'.
fn legend(p: &Panel) -> Vec<(Legend, String)> {
    let mut out: Vec<(Legend, String)> = Vec::new();
    for ((label, _), look) in p.series.iter().zip(&p.looks) {
        if !out.iter().any(|(_, l)| l == label) {
            out.push((Legend::Look(*look), label.clone()));
        }
    }
    out.extend(band_legend());
    out
}

fn case_name(map: &[MapPoint]) -> String {
    map.first().map_or_else(|| "no case".into(), |m| format!("circle N = {}, K = {}", m.n, plain(m.gain, 2)))
}

/// δ against τ̄ (β = 0.01) for the map's case, with what `beside` holds.
pub fn delta_map_figure(limits: &LimitsFindings, beside: Beside<'_>) -> Figure {
    let p = delta_panel(&limits.map, beside);
    let legend = legend(&p);
    let title = format!(
        "{}: δ against τ̄ at β = {} (bars: the unknown band at each sample)",
        case_name(&limits.map),
        paper::EXAMPLE1_BETA
    );
    p.figure(MAP_FILE, title, vec![delta_axes(String::new())], legend)
}

/// β against K on Example 1's interval, with what `beside` holds.
pub fn rate_figure(limits: &LimitsFindings, beside: Beside<'_>) -> Figure {
    let p = rate_panel(&limits.rates, limits.over_gains, beside);
    let mut legend = legend(&p);
    legend.pop(); // no δ refutation in this panel
    let (lo, hi) = paper::EXAMPLE1_DELAYS;
    let title = format!("circle N = 4 on {lo}–{hi} s: β against K (bars: the unknown band at each K)");
    p.figure(RATE_FILE, title, vec![rate_axes(String::new())], legend)
}

/// The report's summary figure: δ against τ̄ (left) and β against K on 120–180 s (right),
/// each theorem in its own look, the unknown bands shaded, the paper's Theorem 2, 60 s and
/// β = 0.01 marked.
pub fn summary_figure(limits: &LimitsFindings, beside: Beside<'_>) -> Figure {
    let (lo, hi) = paper::EXAMPLE1_DELAYS;
    let left = delta_panel(&limits.map, beside);
    let right = rate_panel(&limits.rates, limits.over_gains, beside);
    let mut entries = legend(&left);
    entries.truncate(entries.len() - 2);
    for e in legend(&right) {
        if !entries.iter().any(|x| x.1 == e.1) {
            entries.push(e);
        }
    }
    let p = left.beside(right);
    let axes = vec![
        delta_axes(format!("δ against τ̄ ({}, β = {})", case_name(&limits.map), paper::EXAMPLE1_BETA)),
        rate_axes(format!("β against K (N = 4, delays {lo}–{hi} s)")),
    ];
    p.figure(
        SUMMARY_FILE,
        "What (6) can reach: certified below, proven unreachable above, unknown between".into(),
        axes,
        entries,
    )
}
