//! SVG figures with plotters: line charts (optionally log-scaled) and planar trajectories.

use plotters::prelude::*;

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

const SIZE: (u32, u32) = (720, 440);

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

fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return if log { (1e-3, 1.0) } else { (0.0, 1.0) };
    }
    if log {
        (lo / 1.5, hi * 1.5)
    } else if hi - lo < 1e-12 * (1.0 + hi.abs()) {
        (lo - 1.0, hi + 1.0)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

fn legend_needed(series: &[Series]) -> bool {
    series.len() > 1 && series.len() <= 12
}

/// A line chart as an SVG document.
pub fn line_chart(chart: &Chart<'_>, series: &[Series]) -> String {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).ok();
        let (x0, x1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)), false);
        let (y0, y1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)), chart.log_y);
        let mut builder = ChartBuilder::on(&root);
        builder.caption(chart.title, ("sans-serif", 18)).margin(12).x_label_area_size(36).y_label_area_size(64);
        macro_rules! draw {
            ($ctx:expr) => {{
                let mut ctx = $ctx;
                ctx.configure_mesh().x_desc(chart.x_label).y_desc(chart.y_label).draw().ok();
                for (k, s) in series.iter().enumerate() {
                    let c = colour(k);
                    let pts = s.points.iter().copied().filter(|p| p.1.is_finite() && (!chart.log_y || p.1 > 0.0));
                    if let Ok(drawn) = ctx.draw_series(LineSeries::new(pts, c.stroke_width(2))) {
                        drawn
                            .label(s.label.clone())
                            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], c));
                    }
                }
                if legend_needed(series) {
                    ctx.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().ok();
                }
            }};
        }
        if chart.log_y {
            if let Ok(ctx) = builder.build_cartesian_2d(x0..x1, (y0..y1).log_scale()) {
                draw!(ctx);
            }
        } else if let Ok(ctx) = builder.build_cartesian_2d(x0..x1, y0..y1) {
            draw!(ctx);
        }
        root.present().ok();
    }
    svg
}

/// Planar paths, one per agent, with "o" at the start and "+" at the end (as in the paper's
/// Figs 4 and 7), and optionally the target shape placed where the agents ended.
pub fn trajectories(title: &str, paths: &[Vec<(f64, f64)>], target: Option<&[(f64, f64)]>) -> String {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (560, 560)).into_drawing_area();
        root.fill(&WHITE).ok();
        let all = paths.iter().flatten().chain(target.into_iter().flatten());
        let (x0, x1) = range(all.clone().map(|p| p.0), false);
        let (y0, y1) = range(all.map(|p| p.1), false);
        let half = 0.5 * (x1 - x0).max(y1 - y0);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let mut builder = ChartBuilder::on(&root);
        builder.caption(title, ("sans-serif", 18)).margin(12).x_label_area_size(36).y_label_area_size(48);
        if let Ok(mut ctx) = builder.build_cartesian_2d(cx - half..cx + half, cy - half..cy + half) {
            ctx.configure_mesh().x_desc("x [m]").y_desc("y [m]").draw().ok();
            if let Some(t) = target {
                ctx.draw_series(t.iter().map(|p| Circle::new(*p, 7, BLACK.mix(0.4).stroke_width(1)))).ok();
            }
            for (k, path) in paths.iter().enumerate() {
                let c = colour(k);
                ctx.draw_series(LineSeries::new(path.iter().copied(), c.stroke_width(1))).ok();
                if let (Some(first), Some(last)) = (path.first(), path.last()) {
                    ctx.draw_series([Circle::new(*first, 4, c.stroke_width(2))]).ok();
                    ctx.draw_series([Cross::new(*last, 5, c.stroke_width(2))]).ok();
                }
            }
        }
        root.present().ok();
    }
    svg
}
