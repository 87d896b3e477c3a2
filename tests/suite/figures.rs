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
