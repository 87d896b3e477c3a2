//! The report's figures read well: short tick labels, titles that fit, legends beside the
//! data (never over it), and trajectory plots that show the achieved formation.

use crate::common::svg;
use pfc::render::figures::{line_chart, log_ticks, text_width, tick_label, title_layout, trajectories, Chart, Series};
use pfc::render::report::render_figure;
use pfc_verify::{Figure, FigureKind};

/// Example 1's cost plot: J/J0 falling from 1 to about 1e-5 over 600 s, two curves.
fn cost_figure() -> Figure {
    let curve = |rate: f64| (0..=600).map(|t| (t as f64, (-rate * t as f64).exp())).collect::<Vec<_>>();
    Figure {
        file: "cost.svg".into(),
        title: "Example 1: J(t)/J(0) (Fig. 5)".into(),
        x_label: "t [s]".into(),
        y_label: "J/J0".into(),
        log_y: true,
        kind: FigureKind::Lines,
        series: vec![("example1-n4-gamma1".into(), curve(0.02)), ("example1-n4-gamma0".into(), curve(0.015))],
    }
}

/// The texts of a figure that are neither its title, its axis descriptions nor its legend.
fn tick_labels(fig: &Figure, rendered: &str) -> Vec<String> {
    let width = svg::size(rendered).0 as u32;
    let (_, title) = title_layout(&fig.title, width);
    let known: Vec<&str> = title
        .iter()
        .map(String::as_str)
        .chain([fig.x_label.as_str(), fig.y_label.as_str()])
        .chain(fig.series.iter().map(|s| s.0.as_str()))
        .collect();
    svg::texts(rendered).into_iter().filter(|t| !known.contains(&t.as_str())).collect()
}

#[test]
fn tick_values_print_short_and_exact() {
    for (v, shown) in [
        (9.999999999e-5, "1e-4"),
        (1e-4, "1e-4"),
        (2.0000000001e-3, "2e-3"),
        (0.0025, "2.5e-3"),
        (0.30000000000000004, "0.3"),
        (0.25, "0.25"),
        (0.05, "0.05"),
        (150.0, "150"),
        (12.5, "12.5"),
        (-7.5, "-7.5"),
        (0.0, "0"),
        (1e6, "1e6"),
        (1.5e-12, "1.5e-12"),
    ] {
        assert_eq!(tick_label(v), shown, "{v:e}");
    }
}

#[test]
fn log_ticks_are_decades_or_round_multiples_inside_the_range() {
    let wide = log_ticks(1e-13, 1.5);
    assert!(wide.len() >= 3 && wide.len() <= 8, "{wide:?}");
    let narrow = log_ticks(8e-4, 7.5e-3);
    assert!(narrow.len() >= 3, "{narrow:?}");
    for t in wide.iter().chain(&narrow) {
        let label = tick_label(*t);
        let leading = label.trim_start_matches(['0', '.']);
        assert!(leading.starts_with(['1', '2', '3', '4', '5', '6', '7', '8', '9']) && label.len() <= 6, "{label}");
        assert!(label.parse::<f64>().is_ok(), "{label}");
    }
    assert!(narrow.iter().all(|t| (8e-4..=7.5e-3).contains(t)));
}

#[test]
fn log_axis_tick_labels_parse_as_numbers_of_at_most_six_characters() {
    let fig = cost_figure();
    let rendered = render_figure(&fig).expect("finite data");
    let ticks = tick_labels(&fig, &rendered);
    assert!(ticks.len() >= 6, "too few tick labels: {ticks:?}");
    for t in &ticks {
        assert!(t.parse::<f64>().is_ok() && t.chars().count() <= 6, "tick label {t:?} of {ticks:?}");
    }
    assert!(ticks.iter().any(|t| t == "1e-4"), "the decade 1e-4 is labelled: {ticks:?}");
}

#[test]
fn long_titles_fit_the_figure_width_on_at_most_three_lines() {
    let longest =
        "Lemma 2: |rho_4(t)| at H = 1.15e3 and |xi_4(t)|, adversarial bang-bang delays switching every 10 steps, \
                   N = 4 circle of radius 6 m";
    for (title, width) in [(longest, 720), ("Example 1: J(t)/J(0) (Fig. 5)", 720), (longest, 560)] {
        let (size, lines) = title_layout(title, width);
        assert!(lines.len() <= 3, "{lines:?}");
        assert_eq!(lines.join(" "), title, "no word is lost");
        for line in &lines {
            assert!(text_width(line, size) <= f64::from(width) - 24.0, "{line:?} at {size} px");
        }
    }
    assert_eq!(title_layout("Example 1: J(t)/J(0) (Fig. 5)", 720).1.len(), 1, "a short title stays on one line");
    let fig = Figure { title: longest.into(), ..cost_figure() };
    let rendered = render_figure(&fig).expect("finite data");
    let (_, lines) = title_layout(longest, svg::size(&rendered).0 as u32);
    assert!(lines.len() >= 2);
    for line in lines {
        assert!(svg::texts(&rendered).contains(&line), "title line {line:?} drawn");
    }
}

#[test]
fn the_legend_frame_lies_beside_the_plot_and_covers_no_plotted_point() {
    let fig = cost_figure();
    let rendered = render_figure(&fig).expect("finite data");
    let frames = svg::frames(&rendered);
    assert_eq!(frames.len(), 1, "one legend frame: {frames:?}");
    let (x0, y0, x1, y1) = frames[0];
    let curves = svg::polylines(&rendered);
    let points: Vec<(f64, f64)> = curves.iter().filter(|(_, p)| p.len() > 2).flat_map(|(_, p)| p.clone()).collect();
    assert!(points.len() > 100, "the curves are drawn");
    for (x, y) in &points {
        assert!(!(x0..=x1).contains(x) || !(y0..=y1).contains(y), "point ({x}, {y}) under the legend {:?}", frames[0]);
    }
    let rightmost = points.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    assert!(x0 > rightmost, "the legend starts right of every point: {x0} vs {rightmost}");
    for (label, _) in &fig.series {
        assert!(svg::texts(&rendered).contains(label), "legend names {label}");
    }
}

#[test]
fn a_single_curve_gets_no_legend() {
    let chart = Chart { title: "one", x_label: "t", y_label: "y", log_y: false };
    let rendered = line_chart(&chart, &[Series { label: "only".into(), points: vec![(0.0, 1.0), (1.0, 2.0)] }])
        .expect("finite data");
    assert!(svg::frames(&rendered).is_empty());
    assert!(!svg::texts(&rendered).contains(&"only".to_string()));
}

#[test]
fn a_paths_figure_joins_the_final_positions_into_a_closed_polygon() {
    // Four agents spiralling onto a square.
    let path = |k: usize| -> Vec<(f64, f64)> {
        let a0 = std::f64::consts::FRAC_PI_2 * k as f64;
        (0..=50)
            .map(|s| s as f64 / 50.0)
            .map(|s| (a0 + s).cos() * (10.0 - 4.0 * s))
            .zip((0..=50).map(|s| s as f64 / 50.0).map(|s| (a0 + s).sin() * (10.0 - 4.0 * s)))
            .collect()
    };
    let paths: Vec<Vec<(f64, f64)>> = (0..4).map(path).collect();
    let fig = Figure {
        file: "p.svg".into(),
        title: "trajectories (o start, × end)".into(),
        x_label: "x [m]".into(),
        y_label: "y [m]".into(),
        log_y: false,
        kind: FigureKind::Paths { outline: vec![(0..4).collect()] },
        series: paths.iter().enumerate().map(|(i, p)| (format!("agent {}", i + 1), p.clone())).collect(),
    };
    let rendered = render_figure(&fig).expect("finite data");
    let polygon = svg::polylines(&rendered)
        .into_iter()
        .find(|(stroke, p)| stroke == "#000000" && p.len() == 5)
        .expect("a black polyline through the four final positions and back");
    assert_eq!(polygon.1.first(), polygon.1.last(), "closed");
    // Its corners are the paths' end points, in agent order.
    let ends: Vec<(f64, f64)> = svg::polylines(&rendered)
        .into_iter()
        .filter(|(_, p)| p.len() > 5)
        .filter_map(|(_, p)| p.last().copied())
        .collect();
    assert_eq!(ends.len(), 4);
    for (corner, end) in polygon.1.iter().zip(&ends) {
        assert!((corner.0 - end.0).abs() <= 1.0 && (corner.1 - end.1).abs() <= 1.0, "{corner:?} vs {end:?}");
    }
    let texts = svg::texts(&rendered);
    assert!(
        texts.contains(&pfc::render::figures::TARGET_EDGES_LABEL.to_string()),
        "the legend says what the polygon is"
    );
    assert!(texts.contains(&"start".to_string()) && texts.contains(&"end".to_string()));
    let (x0, ..) = svg::frames(&rendered)[0];
    assert!(ends.iter().all(|e| e.0 < x0), "the legend sits right of the plot");
    let with_target = trajectories("t", &paths, Some(&[(6.0, 0.0), (0.0, 6.0), (-6.0, 0.0), (0.0, -6.0)])).unwrap();
    assert!(svg::texts(&with_target).contains(&"target shape, fitted".to_string()));
}

/// The δ-vs-τ̄ figure's layout: one colour per case and one line style per kind (not one
/// colour per curve), and a legend naming both.
#[test]
fn a_grouped_chart_colours_by_group_and_styles_by_kind() {
    let kinds = ["bound", "ceiling", "paper"].map(String::from).to_vec();
    let mut series = Vec::new();
    for case in ["case A", "case B"] {
        for (k, kind) in kinds.iter().enumerate() {
            series
                .push((format!("{case}: {kind}"), vec![(0.0, k as f64), (1.0, k as f64 + 1.0), (2.0, k as f64 + 0.5)]));
        }
    }
    let fig = Figure {
        file: "g.svg".into(),
        title: "grouped".into(),
        x_label: "x".into(),
        y_label: "y".into(),
        log_y: false,
        kind: FigureKind::GroupedLines { kinds },
        series,
    };
    let rendered = render_figure(&fig).expect("finite data");
    let texts = svg::texts(&rendered);
    for name in ["case A", "case B", "bound", "ceiling", "paper"] {
        assert!(texts.contains(&name.to_string()), "legend lacks {name}: {texts:?}");
    }
    let colours: std::collections::BTreeSet<String> =
        svg::polylines(&rendered).into_iter().map(|(stroke, _)| stroke).filter(|s| s != "#000000").collect();
    assert_eq!(colours.len(), 2, "one colour per case: {colours:?}");
    let wrong = Figure {
        kind: FigureKind::GroupedLines { kinds: vec!["a".into(), "b".into(), "c".into(), "d".into()] },
        ..fig
    };
    assert!(render_figure(&wrong).is_err(), "6 curves are not groups of 4");
}

/// A formation drawn along its own edges: the 12-agent shape's final positions form two
/// hexagons, not one zigzag through the agents in their numbering.
#[test]
fn a_paths_figure_draws_the_targets_own_edges() {
    let f = pfc_models::Formation::twelve();
    let outline = pfc_verify::claims::section6::outline(&f);
    let paths: Vec<Vec<(f64, f64)>> = f.points().iter().map(|p| vec![(p.x * 2.0, p.y * 2.0), (p.x, p.y)]).collect();
    let fig = Figure {
        file: "twelve.svg".into(),
        title: "twelve".into(),
        x_label: "x [m]".into(),
        y_label: "y [m]".into(),
        log_y: false,
        kind: FigureKind::Paths { outline },
        series: paths.iter().enumerate().map(|(i, p)| (format!("agent {}", i + 1), p.clone())).collect(),
    };
    let rendered = render_figure(&fig).expect("finite data");
    let polygons: Vec<Vec<(f64, f64)>> =
        svg::polylines(&rendered).into_iter().filter(|(s, p)| s == "#000000" && p.len() == 7).map(|(_, p)| p).collect();
    assert_eq!(polygons.len(), 2, "{polygons:?}");
    assert!(polygons.iter().all(|p| p.len() == 7 && p.first() == p.last()), "two closed hexagons: {polygons:?}");
}

// ---------------------------------------------------------------------------------------
// Styled figures: one look per role, markers for sparse samples, gaps, brackets, panels.

use pfc::render::figures::{finite_runs, role_style, styled_chart};
use pfc_verify::brackets::{delta_map_figure, rate_figure, summary_figure, Beside};
use pfc_verify::findings::{
    Computed, CorrectedFindings, CorrectedInterval, Findings, LimitsFindings, MapPoint, RateLimit,
};
use pfc_verify::style::{Band, BandKind, Look, Role, Styled};

/// Every element of the SVG whose tag is `tag`, with its `fill` (or stroke) colour.
fn elements<'a>(svg: &'a str, tag: &str) -> Vec<&'a str> {
    svg.lines().filter(|l| l.trim_start().starts_with(&format!("<{tag} "))).collect()
}

fn hex(c: plotters::style::RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

fn styled_figure(series: Vec<(String, Vec<(f64, f64)>)>, styled: Styled) -> Figure {
    Figure {
        file: "s.svg".into(),
        title: "styled".into(),
        x_label: "x".into(),
        y_label: "y".into(),
        log_y: false,
        kind: FigureKind::Styled(Box::new(styled)),
        series,
    }
}

#[test]
fn each_theorem_has_a_look_of_its_own() {
    let roles = [
        Role::Theorem2Prime,
        Role::TheoremL,
        Role::Unreachable,
        Role::EqualDelays,
        Role::PaperTheorem2,
        Role::PaperValue,
        Role::Limit,
    ];
    for (i, a) in roles.iter().enumerate() {
        for b in &roles[i + 1..] {
            let (sa, sb) = (role_style(*a), role_style(*b));
            assert!(sa.0 != sb.0, "{a:?} and {b:?} share a colour");
        }
    }
}

/// The same role is drawn in the same colour in two different figures (the style table is
/// the renderer's, not the figure's).
#[test]
fn a_role_looks_the_same_in_every_figure() {
    let prime = hex(role_style(Role::Theorem2Prime).0);
    for extra in [0, 3] {
        let mut series = vec![("2′".to_string(), vec![(1.0, 2.0), (2.0, 3.0)])];
        let mut looks = vec![Look::markers(Role::Theorem2Prime)];
        for k in 0..extra {
            series.push((format!("c{k}"), vec![(0.0, k as f64), (3.0, 1.0)]));
            looks.push(Look::line(Role::Curve(k)));
        }
        let svg = render_figure(&styled_figure(series, Styled { looks, ..Styled::default() })).unwrap();
        let discs = elements(&svg, "circle").into_iter().filter(|c| c.contains(&format!("fill=\"{prime}\""))).count();
        assert_eq!(discs, 3, "two Theorem 2′ discs in {prime} and the legend's: {svg}");
    }
}

#[test]
fn a_nan_breaks_a_line_into_runs_and_never_draws_a_zero() {
    let pts = vec![(0.0, 1.0), (1.0, 2.0), (2.0, f64::NAN), (3.0, 2.0), (4.0, 1.0)];
    assert_eq!(finite_runs(&pts, false, false).len(), 2);
    let svg = render_figure(&styled_figure(
        vec![("curve".into(), pts), ("other".into(), vec![(0.0, 1.0), (4.0, 1.5)])],
        Styled { looks: vec![Look::line(Role::Unreachable), Look::line(Role::Theorem2Prime)], ..Styled::default() },
    ))
    .unwrap();
    let red = hex(role_style(Role::Unreachable).0);
    let runs: Vec<_> = svg::polylines(&svg).into_iter().filter(|(s, p)| *s == red && p.len() >= 2).collect();
    // the legend sample is one more dashed run in the same colour
    assert_eq!(runs.len(), 3, "two runs and the legend's sample: {runs:?}");
}

#[test]
fn sparse_samples_are_markers_and_nothing_joins_them() {
    let red = hex(role_style(Role::Unreachable).0);
    let svg = render_figure(&styled_figure(
        vec![("upper".into(), vec![(10.0, 50.0), (75.0, 47.0), (150.0, 20.0)])],
        Styled { looks: vec![Look::markers(Role::Unreachable)], ..Styled::default() },
    ))
    .unwrap();
    assert!(svg::polylines(&svg).iter().all(|(s, _)| *s != red), "no line in the samples' colour");
    let squares = elements(&svg, "rect").into_iter().filter(|r| r.contains(&format!("fill=\"{red}\""))).count();
    assert_eq!(squares, 4, "one square per sample and the legend's: {svg}");
}

#[test]
fn brackets_are_shaded_at_their_samples_only() {
    let bands = vec![
        Band { panel: 0, kind: BandKind::Unknown, x: 50.0, lo: 20.0, hi: 45.0 },
        Band { panel: 0, kind: BandKind::Refuted, x: 150.0, lo: 0.0, hi: 60.0 },
    ];
    let svg = render_figure(&styled_figure(
        vec![("certified".into(), vec![(50.0, 20.0)])],
        Styled { looks: vec![Look::markers(Role::TheoremL)], bands, ..Styled::default() },
    ))
    .unwrap();
    let shaded: Vec<&str> = elements(&svg, "rect").into_iter().filter(|r| r.contains("opacity=\"0.")).collect();
    // two brackets and the two legend samples (the legend frame has opacity 0.5 but no fill)
    let filled = shaded.iter().filter(|r| svg::attr(r, "fill") != Some("none")).count();
    assert_eq!(filled, 2, "{shaded:?}");
    let widths: Vec<f64> = shaded
        .iter()
        .filter(|r| svg::attr(r, "fill") != Some("none"))
        .map(|r| svg::attr(r, "width").unwrap().parse().unwrap())
        .collect();
    assert!(widths.iter().all(|w| *w < 30.0), "a narrow bar at the sample, not a span: {widths:?}");
}

#[test]
fn looks_that_do_not_match_the_series_are_an_error() {
    let fig = styled_figure(vec![("a".into(), vec![(0.0, 1.0)])], Styled::default());
    assert!(render_figure(&fig).is_err());
}

#[test]
fn a_styled_legend_is_never_clipped() {
    let long = "proven unreachable above (Theorem U, per-pair constant delays, enclosed roots)".to_string();
    let chart = Chart { title: "t", x_label: "x", y_label: "y", log_y: false };
    let series = vec![
        Series { label: long.clone(), points: vec![(0.0, 1.0), (1.0, 2.0)] },
        Series { label: "b".into(), points: vec![(0.0, 2.0)] },
    ];
    let styled =
        Styled { looks: vec![Look::line(Role::Unreachable), Look::markers(Role::TheoremL)], ..Styled::default() };
    let svg = styled_chart(&chart, &series, &styled).unwrap();
    let (width, _) = svg::size(&svg);
    let (x0, ..) = svg::frames(&svg)[0];
    assert!(
        x0 + 40.0 + text_width(&long, 13) <= width,
        "the label fits the figure: {x0} + {} > {width}",
        text_width(&long, 13)
    );
}

fn map_point(tau_mean: f64, upper: Option<f64>, every: bool, linearised: Option<f64>) -> MapPoint {
    MapPoint {
        n: 4,
        gain: 5e-3,
        tau_mean,
        upper,
        every_delta_refuted: every,
        equal_delays: upper.map(|u| u + 5.0),
        linearised: linearised.map_or(Computed::NoneCertified, Computed::Certified),
    }
}

fn limits_findings() -> LimitsFindings {
    LimitsFindings {
        map: vec![
            map_point(25.0, Some(48.0), false, Some(45.0)),
            map_point(75.0, Some(47.0), false, Some(30.0)),
            map_point(150.0, Some(0.01), true, None),
        ],
        rates: vec![
            RateLimit { n: 4, gain: 1e-3, upper: Some(3.3e-3), linearised: Some(3e-3) },
            RateLimit { n: 4, gain: 5e-3, upper: Some(5e-3), linearised: None },
        ],
        over_gains: Some(6.4e-3),
        ..LimitsFindings::default()
    }
}

fn corrected_findings() -> CorrectedFindings {
    CorrectedFindings {
        intervals: vec![
            CorrectedInterval { n: 4, gain: 5e-3, tau_mean: None, delta_prime_max: Computed::Certified(8.0) },
            CorrectedInterval { n: 4, gain: 5e-3, tau_mean: Some(150.0), delta_prime_max: Computed::NoneCertified },
        ],
        designs: vec![],
        rates: vec![],
        weighted_lemma1_max_over_g: 0.0,
        weighted_lemma1_tau_lo_constant_over_g: 0.0,
        rho_bound_max_ratio: 0.0,
        max_envelope: 0.0,
        slowest_rate: None,
        region_j0_over_h0: None,
    }
}

/// The δ map names Theorem 2 (with its value), the paper's 60 s, Theorem 2′ and δ ≤ 2τ̄;
/// "every δ > 0" is a shaded bar, never an unreachable mark at δ ≈ 0; the mark of Theorem
/// 2′ sits at τ̄ = δ′/2 for an interval from τ_lo = 0.
#[test]
fn the_delta_map_marks_every_theorem_and_draws_no_zero_for_every_delta() {
    let theorem2 =
        Findings::Theorem2(vec![pfc_verify::findings::CertifiedInterval { n: 4, gain: 5e-3, delta_max: 49.88 }]);
    let corrected = corrected_findings();
    let limits = limits_findings();
    let beside = Beside { corrected: Some(&corrected), theorem2: Some(&theorem2) };
    let fig = delta_map_figure(&limits, beside);
    let texts = svg::texts(&render_figure(&fig).unwrap());
    for needle in
        ["Theorem 2′", "the paper's Theorem 2: δ = 49.9 s", "δ = 60 s at τ̄ = 150 s", "δ ≤ 2τ̄", "unknown", "every δ > 0"]
    {
        assert!(texts.iter().any(|t| t.contains(needle)), "{needle:?} not in {texts:?}");
    }
    let unreachable = fig.series.iter().find(|s| s.0.starts_with("proven unreachable above (")).unwrap();
    assert_eq!(unreachable.1, vec![(25.0, 48.0), (75.0, 47.0)], "no mark where every δ > 0 is refuted");
    let prime = fig.series.iter().find(|s| s.0.starts_with("Theorem 2′")).unwrap();
    assert_eq!(prime.1, vec![(4.0, 8.0)], "from τ_lo = 0 at τ̄ = δ′/2; none certified is a gap");
    let FigureKind::Styled(styled) = &fig.kind else { panic!("styled") };
    assert!(styled.bands.iter().any(|b| b.kind == BandKind::Refuted && b.x == 150.0));
    let at75 = styled.bands.iter().find(|b| b.x == 75.0).unwrap();
    assert_eq!((at75.lo, at75.hi), (30.0, 47.0), "unknown between certified and unreachable");
}

/// Without the other checkers the map draws the limits' own data, and nothing it lacks.
#[test]
fn the_delta_map_alone_draws_no_theorem_it_was_not_given() {
    let fig = delta_map_figure(&limits_findings(), Beside::default());
    assert!(fig.series.iter().all(|s| !s.0.contains("Theorem 2′") && !s.0.contains("Theorem 2:")));
}

#[test]
fn the_summary_figure_has_both_panels_and_every_theorem() {
    let corrected = corrected_findings();
    let beside = Beside { corrected: Some(&corrected), theorem2: None };
    let limits = limits_findings();
    let fig = summary_figure(&limits, beside);
    assert_eq!(fig.file, pfc_verify::brackets::SUMMARY_FILE);
    let svg = render_figure(&fig).unwrap();
    let texts = svg::texts(&svg);
    assert!(
        texts.iter().any(|t| t.starts_with("δ against τ̄")) && texts.iter().any(|t| t.starts_with("β against K")),
        "{texts:?}"
    );
    for needle in ["no K reaches β ≥ 6.4e-3", "the paper's target β = 0.01", "Theorem L", "Theorem 2′", "δ = 60 s"]
    {
        assert!(texts.iter().any(|t| t.contains(needle)), "{needle:?} not in {texts:?}");
    }
    assert_eq!(svg, render_figure(&summary_figure(&limits, beside)).unwrap(), "deterministic");
    let rate = rate_figure(&limits, beside);
    let l = rate.series.iter().find(|s| s.0.starts_with("Theorem L")).unwrap();
    assert_eq!(l.1, vec![(1e-3, 3e-3)], "none certified at K = 5e-3 is a gap, not β = 0");
}

#[test]
fn numbers_print_plain_at_the_precision_asked() {
    use pfc_verify::brackets::plain;
    for (x, d, shown) in [
        (49.88, 3, "49.9"),
        (60.0, 3, "60"),
        (150.0, 3, "150"),
        (0.01, 3, "0.01"),
        (6.408e-3, 3, "6.41e-3"),
        (6.4e-3, 3, "6.4e-3"),
    ] {
        assert_eq!(plain(x, d), shown);
    }
}

#[test]
fn unwrapping_removes_the_jump_where_alpha_crosses_pi() {
    let pts = vec![(0.0, 3.0), (1.0, 3.1), (2.0, -3.1), (3.0, -3.0), (4.0, 3.1)];
    let u = pfc_verify::claims::section6::unwrap_angles(&pts);
    for w in u.windows(2) {
        assert!((w[1].1 - w[0].1).abs() < 0.5, "{u:?}");
    }
    assert!((u[2].1 - (std::f64::consts::TAU - 3.1)).abs() < 1e-12);
}

/// The fitted order tells first from second or half order (the check can fail).
#[test]
fn the_log_log_slope_recovers_planted_orders() {
    use pfc_verify::claims::section6::referee::{log_log_slope, order_holds};
    for (p, holds) in [(1.0, true), (2.0, false), (0.5, false)] {
        let pts: Vec<(f64, f64)> = [0.1, 0.05, 0.025, 0.0125].iter().map(|&dt: &f64| (dt, 3.0 * dt.powf(p))).collect();
        let s = log_log_slope(&pts);
        assert!((s - p).abs() < 1e-9, "{s} vs {p}");
        assert_eq!(order_holds(s), holds);
    }
    assert!(log_log_slope(&[(0.1, 0.0), (0.05, 0.0)]).is_nan(), "no positive error: no order");
}

/// The simulator converges at the order it states (O(dt)): the report's own dt study.
#[test]
fn the_simulator_converges_at_first_order_in_dt() {
    use pfc_verify::claims::section6::referee::*;
    let study = dt_study(DT_SCENARIO, DT_HORIZON, &DT_STEPS, DT_REFERENCE).expect("runs");
    assert!(order_holds(study.slope), "observed order {} from {:?}", study.slope, study.errors);
    assert!(study.errors.windows(2).all(|w| w[1].1 < w[0].1), "errors fall with dt: {:?}", study.errors);
}
