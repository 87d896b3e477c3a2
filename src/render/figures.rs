//! SVG figures with plotters: line charts (optionally log-scaled) and planar trajectories.
//!
//! Laid out for a reader: tick labels short (`1e-4`, `0.25`, `150`), titles shrunk or wrapped
//! to the figure's width, legends in a margin of their own (right of the plot area, so that
//! they never cover data), and trajectory plots with the achieved formation drawn.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One named curve.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// Axis labels, title and scaling of a chart.
pub struct Chart<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub log_y: bool,
}

/// The plot part of a line chart (title and legend come on top of it and beside it).
const PLOT: (u32, u32) = (720, 440);
/// The plot part of a trajectory figure.
const PATHS_PLOT: (u32, u32) = (560, 560);
/// Largest and smallest title font sizes, in px.
const TITLE_FONT: (u32, u32) = (18, 12);
/// Legend font size, in px.
const LEGEND_FONT: u32 = 13;
/// A conservative width of one sans-serif character, as a fraction of the nominal font size
/// (plotters writes SVG fonts at the nominal size / 1.24, and a sans-serif character averages
/// about 0.55 of its rendered size).
const CHAR_WIDTH: f64 = 0.5;

fn colour(k: usize) -> RGBColor {
    const P: [RGBColor; 12] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
        RGBColor(0, 0, 128),
        RGBColor(128, 0, 0),
    ];
    P[k % P.len()]
}

/// The axis range of `values` (the finite ones; the positive ones on a log axis), padded.
/// A range whose width or padding is not a finite float (data near ±1.8e308) is an error: no
/// axis can be drawn for it.
fn range(values: impl Iterator<Item = f64>, log: bool) -> Result<(f64, f64), String> {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return Ok(if log { (1e-3, 1.0) } else { (0.0, 1.0) });
    }
    let padded = if log {
        (lo / 1.5, hi * 1.5)
    } else if hi - lo < 1e-12 * (1.0 + hi.abs()) {
        // a flat curve: ±1, or ±10⁻⁶ of its value where 1 would be lost to rounding
        let pad = 1e-6 * hi.abs().max(lo.abs()).max(1e6);
        (lo - pad, hi + pad)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    };
    if padded.0.is_finite() && padded.1.is_finite() && (padded.1 - padded.0).is_finite() && padded.1 > padded.0 {
        Ok(padded)
    } else {
        Err(format!(
            "the data span [{}, {}], which no axis can show (its width is not a finite number)",
            pfc_models::error::num(lo),
            pfc_models::error::num(hi)
        ))
    }
}

fn legend_needed(series: &[Series]) -> bool {
    series.len() > 1 && series.len() <= 12
}

/// A tick value as a reader writes it: at most 6 significant digits with trailing zeros
/// dropped (so `9.999999999e-5` prints `1e-4` and `0.30000000000000004` prints `0.3`), plain
/// for 0.01 ≤ |v| < 10⁴ and in scientific notation otherwise.
pub fn tick_label(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let sci = format!("{v:.5e}");
    let (mantissa, exponent) = sci.split_once('e').expect("{:e} has an exponent");
    let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
    if mantissa == "0" || mantissa == "-0" {
        return "0".into();
    }
    let exponent: i32 = exponent.parse().expect("{:e} writes an integer exponent");
    if (-2..4).contains(&exponent) {
        let rounded: f64 = format!("{mantissa}e{exponent}").parse().expect("a number");
        let decimals = (mantissa.trim_start_matches('-').len().saturating_sub(2) as i32 - exponent).max(0);
        format!("{rounded:.*}", decimals as usize)
    } else {
        format!("{mantissa}e{exponent}")
    }
}

/// Tick values of a log axis on `[lo, hi]`: the decades inside it, thinned to at most eight,
/// and, when fewer than three decades fall inside, the 2× and 5× (then every 1…9×) values too.
/// Each value is the double nearest its decimal, so that it labels as `1e-4`, `2e-3`, ….
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let decimal = |m: u32, k: i32| -> f64 { format!("{m}e{k}").parse().expect("a number") };
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let inside = |mults: &[u32]| -> Vec<f64> {
        (k0..=k1).flat_map(|k| mults.iter().map(move |&m| decimal(m, k))).filter(|v| (lo..=hi).contains(v)).collect()
    };
    let decades = inside(&[1]);
    if decades.len() >= 3 {
        let stride = decades.len().div_ceil(8);
        let first = decades.len() % stride;
        return decades.into_iter().skip(first).step_by(stride).collect();
    }
    let some = inside(&[1, 2, 5]);
    if some.len() >= 3 {
        return some;
    }
    inside(&[1, 2, 3, 4, 5, 6, 7, 8, 9])
}

/// The estimated width of `text` at `size` px, in px.
pub fn text_width(text: &str, size: u32) -> f64 {
    text.chars().count() as f64 * CHAR_WIDTH * f64::from(size)
}

/// Breaks `text` at spaces into at most `lines` lines no wider than `width` px at `size` px;
/// `None` when it does not fit.
fn wrap(text: &str, size: u32, width: f64, lines: usize) -> Option<Vec<String>> {
    let mut out: Vec<String> = Vec::new();
    for word in text.split(' ') {
        match out.last_mut() {
            Some(line) if text_width(&format!("{line} {word}"), size) <= width => {
                line.push(' ');
                line.push_str(word);
            }
            _ => out.push(word.to_string()),
        }
    }
    (out.len() <= lines && out.iter().all(|l| text_width(l, size) <= width)).then_some(out)
}

/// The title's font size and lines for a figure `width` px wide: one line at 18–15 px, else
/// two at 16–13 px, else three at 14–12 px (the largest size that fits); a title that fits
/// none of these is cut at the smallest size.
pub fn title_layout(title: &str, width: u32) -> (u32, Vec<String>) {
    let room = f64::from(width) - 24.0;
    for (lines, sizes) in [(1, 15..=TITLE_FONT.0), (2, 13..=16), (3, TITLE_FONT.1..=14)] {
        for size in sizes.rev() {
            if let Some(wrapped) = wrap(title, size, room, lines) {
                return (size, wrapped);
            }
        }
    }
    let size = TITLE_FONT.1;
    let fit = (room / (CHAR_WIDTH * f64::from(size))) as usize;
    (size, vec![title.chars().take(fit.saturating_sub(1)).chain(['…']).collect()])
}

/// The title block's height in px.
fn title_height(layout: &(u32, Vec<String>)) -> u32 {
    8 + layout.1.len() as u32 * (layout.0 + 4)
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// Draws the title lines centred at the top of `area`.
fn draw_title(area: &Area<'_>, layout: &(u32, Vec<String>)) {
    let (size, lines) = layout;
    let style = TextStyle::from(("sans-serif", *size).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
    let centre = area.dim_in_pixel().0 as i32 / 2;
    for (k, line) in lines.iter().enumerate() {
        area.draw_text(line, &style, (centre, 6 + k as i32 * (*size as i32 + 4))).ok();
    }
}

/// One legend entry: its sample (a line, or a marker) and its label.
enum Swatch {
    Line(RGBColor),
    /// A line of a colour and a dash pattern.
    Styled(RGBColor, Dash),
    Start,
    End,
    Target,
}

/// The grey ring that marks a target position.
fn target_style() -> ShapeStyle {
    BLACK.mix(0.4).stroke_width(1)
}

/// The legend margin's width for these labels, in px.
fn legend_width(labels: &[String]) -> u32 {
    let longest = labels.iter().map(|l| text_width(l, LEGEND_FONT)).fold(0.0, f64::max);
    (longest + 44.0).clamp(80.0, 320.0) as u32
}

/// Draws a framed legend into `area` (a margin beside the plot, never over it).
fn draw_legend(area: &Area<'_>, entries: &[(Swatch, String)]) {
    let row = LEGEND_FONT as i32 + 7;
    let (w, _) = area.dim_in_pixel();
    let top = 24;
    let bottom = top + row * entries.len() as i32 + 6;
    area.draw(&Rectangle::new([(4, top), (w as i32 - 6, bottom)], BLACK.mix(0.5).stroke_width(1))).ok();
    let style = TextStyle::from(("sans-serif", LEGEND_FONT).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, (swatch, label)) in entries.iter().enumerate() {
        let y = top + 3 + row / 2 + k as i32 * row;
        match swatch {
            Swatch::Line(c) => {
                area.draw(&PathElement::new(vec![(10, y), (30, y)], c.stroke_width(2))).ok();
            }
            Swatch::Styled(c, dash) => {
                let (on, off) = dash.pattern();
                area.draw(&DashedPathElement::new(vec![(10, y), (30, y)], on, off, c.stroke_width(2))).ok();
            }
            Swatch::Start => {
                area.draw(&Circle::new((20, y), 4, BLACK.stroke_width(2))).ok();
            }
            Swatch::End => {
                area.draw(&Cross::new((20, y), 5, BLACK.stroke_width(2))).ok();
            }
            Swatch::Target => {
                area.draw(&Circle::new((20, y), 7, target_style())).ok();
            }
        }
        area.draw_text(label, &style, (36, y)).ok();
    }
}

/// A line's dash pattern: the kind of a curve in a grouped chart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dash {
    /// Unbroken.
    Solid,
    /// Long dashes.
    Dashed,
    /// Short dashes.
    Dotted,
}

impl Dash {
    /// The line styles of the kinds, in order (a fourth kind repeats the first).
    pub const KINDS: [Dash; 3] = [Dash::Solid, Dash::Dashed, Dash::Dotted];

    /// `(dash, gap)` in px.
    fn pattern(self) -> (u32, u32) {
        match self {
            Dash::Solid => (1, 0),
            Dash::Dashed => (9, 5),
            Dash::Dotted => (3, 4),
        }
    }
}

/// A line chart as an SVG document: the plot, the title above it and, for 2–12 curves, the
/// legend in a margin on its right. Errors: data whose range no axis can show.
pub fn line_chart(chart: &Chart<'_>, series: &[Series]) -> Result<String, String> {
    let styles: Vec<(RGBColor, Dash)> = (0..series.len()).map(|k| (colour(k), Dash::Solid)).collect();
    let legend = if legend_needed(series) {
        series.iter().enumerate().map(|(k, s)| (Swatch::Line(colour(k)), s.label.clone())).collect()
    } else {
        Vec::new()
    };
    draw_lines(chart, series, &styles, legend)
}

/// A line chart whose curves come in groups of `kinds.len()` consecutive series: one colour
/// per group (named `groups[g]`), one line style per kind (named `kinds[k]`), and a legend of
/// the groups' colours and the kinds' styles. Errors: as [`line_chart`], and series that do
/// not fill whole groups.
pub fn grouped_line_chart(
    chart: &Chart<'_>,
    series: &[Series],
    groups: &[String],
    kinds: &[String],
) -> Result<String, String> {
    if kinds.is_empty() || series.len() != groups.len() * kinds.len() {
        return Err(format!(
            "figure \"{}\": {} curves are not {} groups of {} kinds",
            chart.title,
            series.len(),
            groups.len(),
            kinds.len()
        ));
    }
    let dash = |k: usize| Dash::KINDS[k % Dash::KINDS.len()];
    let styles: Vec<(RGBColor, Dash)> =
        (0..series.len()).map(|i| (colour(i / kinds.len()), dash(i % kinds.len()))).collect();
    let legend = groups
        .iter()
        .enumerate()
        .map(|(g, name)| (Swatch::Line(colour(g)), name.clone()))
        .chain(kinds.iter().enumerate().map(|(k, name)| (Swatch::Styled(BLACK, dash(k)), name.clone())))
        .collect();
    draw_lines(chart, series, &styles, legend)
}

/// The plot of a line chart with each series in its `(colour, dash)` and the legend entries
/// given (none: no legend margin).
fn draw_lines(
    chart: &Chart<'_>,
    series: &[Series],
    styles: &[(RGBColor, Dash)],
    legend_entries: Vec<(Swatch, String)>,
) -> Result<String, String> {
    let labels: Vec<String> = legend_entries.iter().map(|e| e.1.clone()).collect();
    let legend_w = if labels.is_empty() { 0 } else { legend_width(&labels) };
    let width = PLOT.0 + legend_w;
    let title = title_layout(chart.title, width);
    let title_h = title_height(&title);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, PLOT.1 + title_h)).into_drawing_area();
        root.fill(&WHITE).ok();
        let (top, body) = root.split_vertically(title_h);
        draw_title(&top, &title);
        let (plot, legend) = body.split_horizontally(PLOT.0);
        let figure = |e: String| format!("figure \"{}\": {e}", chart.title);
        let (x0, x1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)), false).map_err(figure)?;
        let (y0, y1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)), chart.log_y).map_err(figure)?;
        let mut builder = ChartBuilder::on(&plot);
        builder.margin(12).x_label_area_size(40).y_label_area_size(64);
        let x_fmt = |v: &f64| tick_label(*v);
        let y_fmt = |v: &f64| tick_label(*v);
        macro_rules! draw {
            ($ctx:expr) => {{
                let mut ctx = $ctx;
                ctx.configure_mesh()
                    .x_desc(chart.x_label)
                    .y_desc(chart.y_label)
                    .x_label_formatter(&x_fmt)
                    .y_label_formatter(&y_fmt)
                    .draw()
                    .ok();
                for (s, (c, dash)) in series.iter().zip(styles) {
                    let pts: Vec<(f64, f64)> =
                        s.points.iter().copied().filter(|p| p.1.is_finite() && (!chart.log_y || p.1 > 0.0)).collect();
                    match dash {
                        Dash::Solid => ctx.draw_series(LineSeries::new(pts, c.stroke_width(2))).ok(),
                        _ => {
                            let (on, off) = dash.pattern();
                            ctx.draw_series(DashedLineSeries::new(pts, on, off, c.stroke_width(2))).ok()
                        }
                    };
                }
            }};
        }
        if chart.log_y {
            let y = (y0..y1).log_scale().with_key_points(log_ticks(y0, y1));
            if let Ok(ctx) = builder.build_cartesian_2d(x0..x1, y) {
                draw!(ctx);
            }
        } else if let Ok(ctx) = builder.build_cartesian_2d(x0..x1, y0..y1) {
            draw!(ctx);
        }
        if legend_w > 0 {
            draw_legend(&legend, &legend_entries);
        }
        root.present().ok();
    }
    Ok(svg)
}

/// The legend label of the achieved-formation polygon.
pub const FINAL_FORMATION_LABEL: &str = "final positions, agent order (closed)";

/// Planar paths, one per agent, with "o" at the start and "×" at the end (as in the paper's
/// Figs 4 and 7), and the achieved formation: the final positions joined in agent order as a
/// closed polygon (the figure data carries no edge structure; for the circles of Example 1
/// that polygon is the target shape). Optionally the target shape placed where the agents
/// ended (grey rings). The legend, in a right-hand margin, says so. Errors: positions whose
/// range no axis can show.
pub fn trajectories(title: &str, paths: &[Vec<(f64, f64)>], target: Option<&[(f64, f64)]>) -> Result<String, String> {
    let agent_order: Vec<usize> = (0..paths.len()).collect();
    trajectories_outlined(title, paths, target, &[agent_order], FINAL_FORMATION_LABEL)
}

/// The legend label of the achieved formation drawn along the target's own edges.
pub const TARGET_EDGES_LABEL: &str = "final positions, joined along the target edges";

/// [`trajectories`] with the final positions joined along `outline`: closed cycles of agent
/// indices (the target shape's own edges, e.g. two hexagons), labelled `outline_label`.
pub fn trajectories_outlined(
    title: &str,
    paths: &[Vec<(f64, f64)>],
    target: Option<&[(f64, f64)]>,
    outline: &[Vec<usize>],
    outline_label: &str,
) -> Result<String, String> {
    let finals: Vec<(f64, f64)> = paths.iter().filter_map(|p| p.last().copied()).collect();
    let mut entries = vec![
        (Swatch::Start, "start".to_string()),
        (Swatch::End, "end".to_string()),
        (Swatch::Line(BLACK), outline_label.to_string()),
    ];
    if target.is_some() {
        entries.push((Swatch::Target, "target shape, fitted".to_string()));
    }
    let legend_w = legend_width(&entries.iter().map(|e| e.1.clone()).collect::<Vec<_>>());
    let width = PATHS_PLOT.0 + legend_w;
    let layout = title_layout(title, width);
    let title_h = title_height(&layout);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, PATHS_PLOT.1 + title_h)).into_drawing_area();
        root.fill(&WHITE).ok();
        let (top, body) = root.split_vertically(title_h);
        draw_title(&top, &layout);
        let (plot, legend) = body.split_horizontally(PATHS_PLOT.0);
        let all = paths.iter().flatten().chain(target.into_iter().flatten());
        let figure = |e: String| format!("figure \"{title}\": {e}");
        let (x0, x1) = range(all.clone().map(|p| p.0), false).map_err(figure)?;
        let (y0, y1) = range(all.map(|p| p.1), false).map_err(figure)?;
        let half = 0.5 * (x1 - x0).max(y1 - y0);
        if !(0.5 * (x0 + x1) - half).is_finite() || !(0.5 * (y0 + y1) + half).is_finite() {
            return Err(figure("a square axis around the paths is not finite".into()));
        }
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let mut builder = ChartBuilder::on(&plot);
        builder.margin(12).x_label_area_size(40).y_label_area_size(52);
        if let Ok(mut ctx) = builder.build_cartesian_2d(cx - half..cx + half, cy - half..cy + half) {
            let fmt = |v: &f64| tick_label(*v);
            ctx.configure_mesh()
                .x_desc("x [m]")
                .y_desc("y [m]")
                .x_label_formatter(&fmt)
                .y_label_formatter(&fmt)
                .draw()
                .ok();
            if let Some(t) = target {
                ctx.draw_series(t.iter().map(|p| Circle::new(*p, 7, target_style()))).ok();
            }
            for (k, path) in paths.iter().enumerate() {
                ctx.draw_series(LineSeries::new(path.iter().copied(), colour(k).stroke_width(1))).ok();
            }
            if finals.len() == paths.len() && finals.len() >= 2 {
                for cycle in outline.iter().filter(|c| c.len() >= 2 && c.iter().all(|&i| i < finals.len())) {
                    let closed = cycle.iter().chain(cycle.first()).map(|&i| finals[i]);
                    ctx.draw_series(LineSeries::new(closed, BLACK.stroke_width(2))).ok();
                }
            }
            for (k, path) in paths.iter().enumerate() {
                let c = colour(k);
                if let (Some(first), Some(last)) = (path.first(), path.last()) {
                    ctx.draw_series([Circle::new(*first, 4, c.stroke_width(2))]).ok();
                    ctx.draw_series([Cross::new(*last, 5, c.stroke_width(2))]).ok();
                }
            }
        }
        draw_legend(&legend, &entries);
        root.present().ok();
    }
    Ok(svg)
}

// ---------------------------------------------------------------------------------------
// Styled figures: one look per role (the style table), markers for sparse samples, gaps
// for "none", shaded brackets, log axes and panels side by side.

use pfc_verify::style::{Axes, BandKind, Draw, Legend, Look, Role, Styled};

/// A marker shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// A filled disc.
    Disc,
    /// A filled square.
    Square,
    /// A filled triangle.
    Triangle,
    /// A hollow diamond.
    Diamond,
    /// A cross.
    Cross,
    /// A hollow ring with a cross (a value the paper states).
    Star,
}

/// The style table: each role's colour, dash and marker, the same in every figure (a reader
/// who has learnt "green disc, solid = Theorem 2′" reads every figure with it).
pub fn role_style(role: Role) -> (RGBColor, Dash, Marker) {
    match role {
        Role::Theorem2Prime => (RGBColor(0, 140, 60), Dash::Solid, Marker::Disc),
        Role::TheoremL => (RGBColor(31, 119, 180), Dash::Dashed, Marker::Triangle),
        Role::Unreachable => (RGBColor(214, 39, 40), Dash::Solid, Marker::Square),
        Role::EqualDelays => (RGBColor(230, 120, 0), Dash::Dotted, Marker::Diamond),
        Role::PaperTheorem2 => (RGBColor(148, 103, 189), Dash::Dashed, Marker::Cross),
        Role::PaperValue => (BLACK, Dash::Dotted, Marker::Star),
        Role::Limit => (RGBColor(110, 110, 110), Dash::Dotted, Marker::Cross),
        Role::Curve(k) => (colour(k), Dash::Solid, Marker::Disc),
    }
}

/// The hollow marker of case `k` (cases that coincide stay visible: shapes and sizes differ).
fn case_marker(k: usize) -> (Marker, i32) {
    [(Marker::Disc, 7), (Marker::Square, 5), (Marker::Triangle, 8), (Marker::Diamond, 6)][k % 4]
}

/// A bracket's fill.
fn band_fill(kind: BandKind) -> RGBAColor {
    match kind {
        BandKind::Unknown => RGBColor(120, 120, 120).mix(0.28),
        BandKind::Refuted => RGBColor(214, 39, 40).mix(0.16),
    }
}

/// What the style of a case's or role's sample is: colour, marker, size, filled.
fn marker_of(look: &Look) -> (RGBColor, Marker, i32, bool) {
    let (c, _, m) = role_style(look.role);
    match look.case {
        Some(k) => {
            let (shape, size) = case_marker(k);
            (c, shape, size, false)
        }
        None => (c, m, 5, !matches!(m, Marker::Diamond | Marker::Star | Marker::Cross)),
    }
}

/// Draws a marker centred at the pixel `p` of `area`.
fn draw_marker(area: &Area<'_>, p: (i32, i32), colour: RGBColor, shape: Marker, size: i32, filled: bool) {
    let style = if filled { colour.filled() } else { colour.stroke_width(2) };
    let (x, y) = p;
    let ok = match shape {
        Marker::Disc => area.draw(&Circle::new(p, size, style)),
        Marker::Square => area.draw(&Rectangle::new([(x - size, y - size), (x + size, y + size)], style)),
        Marker::Triangle => {
            let pts = vec![(x, y - size), (x + size, y + size * 3 / 4), (x - size, y + size * 3 / 4)];
            if filled {
                area.draw(&Polygon::new(pts, style))
            } else {
                let closed: Vec<_> = pts.iter().chain(pts.first()).copied().collect();
                area.draw(&PathElement::new(closed, style))
            }
        }
        Marker::Diamond => {
            let pts = vec![(x, y - size), (x + size, y), (x, y + size), (x - size, y), (x, y - size)];
            area.draw(&PathElement::new(pts, colour.stroke_width(2)))
        }
        Marker::Cross => area.draw(&Cross::new(p, size, colour.stroke_width(2))),
        Marker::Star => {
            area.draw(&Circle::new(p, size + 2, colour.stroke_width(2))).ok();
            area.draw(&Cross::new(p, size, colour.stroke_width(2)))
        }
    };
    ok.ok();
}

/// Draws a polyline in a dash pattern on `area` (pixel coordinates).
fn draw_path(area: &Area<'_>, pts: Vec<(i32, i32)>, colour: RGBColor, dash: Dash) {
    if pts.len() < 2 {
        return;
    }
    match dash {
        Dash::Solid => area.draw(&PathElement::new(pts, colour.stroke_width(2))).ok(),
        _ => {
            let (on, off) = dash.pattern();
            area.draw(&DashedPathElement::new(pts, on, off, colour.stroke_width(2))).ok()
        }
    };
}

/// A styled legend entry's sample, drawn at the pixel row `y` of the legend area.
fn draw_legend_sample(area: &Area<'_>, entry: &Legend, y: i32) {
    match entry {
        Legend::Look(look) => {
            let (c, dash, _) = role_style(look.role);
            if look.draw == Draw::Line {
                draw_path(area, vec![(8, y), (32, y)], c, dash);
            }
            if look.draw == Draw::Markers || look.case.is_some() {
                let (c, m, s, f) = marker_of(look);
                draw_marker(area, (20, y), c, m, s.min(6), f);
            }
        }
        Legend::Case(k) => {
            let (m, s) = case_marker(*k);
            draw_marker(area, (20, y), BLACK, m, s.min(7), false);
        }
        Legend::Band(kind) => {
            area.draw(&Rectangle::new([(14, y - 7), (26, y + 7)], band_fill(*kind).filled())).ok();
        }
    }
}

/// The legend of a styled figure: its own entries, or one per labelled series.
fn styled_legend(series: &[Series], styled: &Styled) -> Vec<(Legend, String)> {
    if !styled.legend.is_empty() {
        return styled.legend.clone();
    }
    let mut out: Vec<(Legend, String)> = Vec::new();
    for (s, look) in series.iter().zip(&styled.looks) {
        if !s.label.is_empty() && !out.iter().any(|(_, l)| *l == s.label) {
            out.push((Legend::Look(*look), s.label.clone()));
        }
    }
    out
}

/// The legend margin of a styled figure: wide enough for its longest label (never clipped).
pub fn styled_legend_width(labels: &[String]) -> u32 {
    let longest = labels.iter().map(|l| text_width(l, LEGEND_FONT)).fold(0.0, f64::max);
    (longest + 48.0).clamp(80.0, 560.0) as u32
}

/// A styled figure's panel axes (its own, or one panel from the figure's labels).
fn panel_axes(chart: &Chart<'_>, styled: &Styled) -> Vec<Axes> {
    if styled.panels.is_empty() {
        vec![Axes {
            title: String::new(),
            x_label: chart.x_label.into(),
            y_label: chart.y_label.into(),
            log_x: styled.log_x,
            log_y: chart.log_y,
        }]
    } else {
        styled.panels.clone()
    }
}

/// A styled chart as an SVG document: panels side by side (each its own axes), every series
/// in its role's look, brackets shaded at their samples only, and a legend margin on the
/// right. Errors: looks that do not match the series, data no axis can show.
pub fn styled_chart(chart: &Chart<'_>, series: &[Series], styled: &Styled) -> Result<String, String> {
    let figure = |e: String| format!("figure \"{}\": {e}", chart.title);
    if styled.looks.len() != series.len() {
        return Err(figure(format!("{} looks for {} series", styled.looks.len(), series.len())));
    }
    let axes = panel_axes(chart, styled);
    if let Some(l) = styled.looks.iter().find(|l| l.panel >= axes.len()) {
        return Err(figure(format!("a series in panel {} of {}", l.panel + 1, axes.len())));
    }
    let legend = styled_legend(series, styled);
    let labels: Vec<String> = legend.iter().map(|e| e.1.clone()).collect();
    let legend_w = if legend.is_empty() { 0 } else { styled_legend_width(&labels) };
    let panel_w = if axes.len() == 1 { PLOT.0 } else { 560 };
    let row = LEGEND_FONT as i32 + 9;
    let plot_h = PLOT.1.max(40 + (row * legend.len() as i32) as u32);
    let width = panel_w * axes.len() as u32 + legend_w;
    let title = title_layout(chart.title, width);
    let title_h = title_height(&title);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, plot_h + title_h)).into_drawing_area();
        root.fill(&WHITE).ok();
        let (top, body) = root.split_vertically(title_h);
        draw_title(&top, &title);
        let (plots, legend_area) = body.split_horizontally(panel_w * axes.len() as u32);
        let areas = plots.split_evenly((1, axes.len()));
        for (p, (area, ax)) in areas.iter().zip(&axes).enumerate() {
            draw_styled_panel(&root, area, ax, series, styled, p).map_err(figure)?;
        }
        if legend_w > 0 {
            draw_styled_legend(&legend_area, &legend);
        }
        root.present().ok();
    }
    Ok(svg)
}

fn draw_styled_legend(area: &Area<'_>, entries: &[(Legend, String)]) {
    let row = LEGEND_FONT as i32 + 9;
    let (w, _) = area.dim_in_pixel();
    let top = 24;
    let bottom = top + row * entries.len() as i32 + 6;
    area.draw(&Rectangle::new([(4, top), (w as i32 - 6, bottom)], BLACK.mix(0.5).stroke_width(1))).ok();
    let style = TextStyle::from(("sans-serif", LEGEND_FONT).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, (entry, label)) in entries.iter().enumerate() {
        let y = top + 3 + row / 2 + k as i32 * row;
        draw_legend_sample(area, entry, y);
        area.draw_text(label, &style, (40, y)).ok();
    }
}

/// Runs of consecutive finite points (a NaN or infinite value ends a run: a gap).
pub fn finite_runs(points: &[(f64, f64)], log_x: bool, log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let shown = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite() && (!log_x || p.0 > 0.0) && (!log_y || p.1 > 0.0);
    let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for p in points {
        if shown(p) {
            runs.last_mut().expect("never empty").push(*p);
        } else if !runs.last().expect("never empty").is_empty() {
            runs.push(Vec::new());
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// One panel: its mesh from its own data range, then brackets, lines and markers in pixels.
fn draw_styled_panel(
    root: &Area<'_>,
    area: &Area<'_>,
    ax: &Axes,
    series: &[Series],
    styled: &Styled,
    panel: usize,
) -> Result<(), String> {
    let mine: Vec<(&Series, &Look)> = series.iter().zip(&styled.looks).filter(|(_, l)| l.panel == panel).collect();
    let bands: Vec<_> = styled.bands.iter().filter(|b| b.panel == panel).collect();
    let xs = mine.iter().flat_map(|(s, _)| s.points.iter().map(|p| p.0)).chain(bands.iter().map(|b| b.x));
    let ys = mine.iter().flat_map(|(s, _)| s.points.iter().map(|p| p.1)).chain(bands.iter().flat_map(|b| [b.lo, b.hi]));
    let (x0, x1) = range(xs, ax.log_x)?;
    let (y0, y1) = range(ys, ax.log_y)?;
    let (y0, y1) =
        if !ax.log_y && y0 < 0.0 && mine.iter().all(|(s, _)| s.points.iter().all(|p| p.1 >= 0.0 || p.1.is_nan())) {
            (0.0, y1) // a non-negative quantity's axis starts at 0
        } else {
            (y0, y1)
        };
    let mut builder = ChartBuilder::on(area);
    builder.margin(12).x_label_area_size(40).y_label_area_size(64);
    if !ax.title.is_empty() {
        builder.caption(&ax.title, ("sans-serif", 14));
    }
    let fmt = |v: &f64| tick_label(*v);
    macro_rules! mesh_then_paint {
        ($ctx:expr) => {{
            let mut ctx = $ctx;
            ctx.configure_mesh()
                .x_desc(ax.x_label.as_str())
                .y_desc(ax.y_label.as_str())
                .x_label_formatter(&fmt)
                .y_label_formatter(&fmt)
                .draw()
                .ok();
            let px = |p: (f64, f64)| ctx.backend_coord(&p);
            paint(root, &px, (x0, x1), ax, &mine, &bands);
        }};
    }
    let ticks = |log: bool, lo: f64, hi: f64| if log { log_ticks(lo, hi) } else { Vec::new() };
    let (lx, ly) = (ticks(ax.log_x, x0, x1), ticks(ax.log_y, y0, y1));
    match (ax.log_x, ax.log_y) {
        (false, false) => mesh_then_paint!(builder.build_cartesian_2d(x0..x1, y0..y1).map_err(|e| e.to_string())?),
        (true, false) => mesh_then_paint!(builder
            .build_cartesian_2d((x0..x1).log_scale().with_key_points(lx), y0..y1)
            .map_err(|e| e.to_string())?),
        (false, true) => mesh_then_paint!(builder
            .build_cartesian_2d(x0..x1, (y0..y1).log_scale().with_key_points(ly))
            .map_err(|e| e.to_string())?),
        (true, true) => mesh_then_paint!(builder
            .build_cartesian_2d((x0..x1).log_scale().with_key_points(lx), (y0..y1).log_scale().with_key_points(ly))
            .map_err(|e| e.to_string())?),
    }
    Ok(())
}

/// Brackets, then lines, then markers, of one panel, in pixels on `root`.
fn paint(
    root: &Area<'_>,
    px: &dyn Fn((f64, f64)) -> (i32, i32),
    (x0, x1): (f64, f64),
    ax: &Axes,
    series: &[(&Series, &Look)],
    bands: &[&pfc_verify::style::Band],
) {
    let half = (px((x1, 0.0)).0 - px((x0, 0.0)).0).abs() / 90 + 3;
    for b in bands {
        let (lo, hi) = if ax.log_y { (b.lo.max(f64::MIN_POSITIVE), b.hi) } else { (b.lo, b.hi) };
        if !(b.x.is_finite() && lo.is_finite() && hi.is_finite() && hi > lo) {
            continue;
        }
        let (x, top) = px((b.x, hi));
        let (_, bottom) = px((b.x, lo));
        root.draw(&Rectangle::new([(x - half, top), (x + half, bottom)], band_fill(b.kind).filled())).ok();
    }
    for (s, look) in series.iter().filter(|(_, l)| l.draw == Draw::Line) {
        let (c, dash, _) = role_style(look.role);
        for run in finite_runs(&s.points, ax.log_x, ax.log_y) {
            draw_path(root, run.into_iter().map(px).collect(), c, dash);
        }
    }
    for (s, look) in series.iter().filter(|(_, l)| l.draw == Draw::Markers) {
        let (c, m, size, filled) = marker_of(look);
        for run in finite_runs(&s.points, ax.log_x, ax.log_y) {
            for p in run {
                draw_marker(root, px(p), c, m, size, filled);
            }
        }
    }
}
