//! Figs 2, 3 and 6: δ_max and the designed K against β, N, K and H, and the trends the paper
//! states about them.

use crate::command::Command;
use crate::verdict::{ClaimReport, Counterexample, Figure, FigureKind, Profile, Tally, Verdict};
use pfc_analysis::sweeps::{delay_versus_gain, designs_versus_beta, designs_versus_n, FigurePoint};
use pfc_analysis::{Algorithm, SearchOptions};
use pfc_models::Formation;

/// Figs 2, 3 and 6's verdict from the H-independent trends (`None`: untested), every failed
/// search, and the N trend, decided once ([`Tally`]): a trend not reproduced refutes; a failed
/// search makes the claim inconclusive with its error, never "too few points".
pub fn figures_verdict(
    checks: &[(&str, Option<bool>)],
    search_failures: &[String],
    decreasing_in_n: Option<bool>,
    spread_n: f64,
) -> Verdict {
    let mut t = Tally::new();
    let failed: Vec<&str> = checks.iter().filter(|(_, t)| *t == Some(false)).map(|(name, _)| *name).collect();
    let untested: Vec<&str> = checks.iter().filter(|(_, t)| t.is_none()).map(|(name, _)| *name).collect();
    if !failed.is_empty() {
        t.refute(Counterexample {
            description: format!("trend not reproduced: {}", failed.join(", ")),
            ..Default::default()
        });
    }
    if !search_failures.is_empty() {
        t.doubt(format!("a search failed: {}", search_failures.join("; ")));
    } else if !untested.is_empty() {
        t.doubt(format!("too few points in this profile to test: {}", untested.join(", ")));
    }
    t.doubt_if(decreasing_in_n != Some(true), || {
        format!(
            "every H-independent trend holds, but 'δ_max diminishes as N grows' is not reproduced at H = Σ‖c_ji‖² of \
             each N (flat to {:.1} %), and the paper's H is unknown",
            100.0 * spread_n.max(pfc_analysis::SearchOptions::default().fast.delta_tolerance)
        )
    });
    t.decide()
}

fn lines(
    points: &[FigurePoint],
    x: impl Fn(&FigurePoint) -> f64,
    y: impl Fn(&FigurePoint) -> f64,
    group: impl Fn(&FigurePoint) -> String,
) -> Vec<(String, Vec<(f64, f64)>)> {
    let mut out: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for p in points {
        let g = group(p);
        match out.iter_mut().find(|(name, _)| *name == g) {
            Some((_, pts)) => pts.push((x(p), y(p))),
            None => out.push((g, vec![(x(p), y(p))])),
        }
    }
    out
}

fn fig(
    file: &str,
    title: &str,
    x_label: &str,
    y_label: &str,
    log_y: bool,
    series: Vec<(String, Vec<(f64, f64)>)>,
) -> Figure {
    Figure {
        file: file.into(),
        title: title.into(),
        x_label: x_label.into(),
        y_label: y_label.into(),
        log_y,
        kind: FigureKind::Lines,
        series,
    }
}

/// Figs 2, 3 and 6 recomputed.
/// Fig. 3's gains, as multiples of β/N: three in the quick profile; in the full profile 16
/// spread over (β/N, 4β/N], denser near 2β/N where the earlier runs peaked.
fn fig3_coarse_factors(profile: Profile) -> Vec<f64> {
    profile.pick(
        vec![1.5, 2.0, 3.0],
        vec![1.05, 1.15, 1.25, 1.4, 1.55, 1.7, 1.85, 2.0, 2.2, 2.4, 2.6, 2.85, 3.1, 3.4, 3.7, 4.0],
    )
}

/// The eight gains (multiples of β/N) of the smaller-H curves of Fig. 3 in the full profile.
const FIG3_SMALLER_H_FACTORS: [f64; 8] = [1.1, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 4.0];

/// How many gains the full profile adds between the coarse neighbours of the largest δ_max.
const FIG3_REFINED: usize = 10;

/// [`FIG3_REFINED`] evenly spaced factors strictly between the neighbours of the factor whose
/// δ_max (`deltas`, in the order of `factors`) is largest: where the peak of δ_max(K) lies.
fn refined_around_peak(factors: &[f64], deltas: &[f64]) -> Vec<f64> {
    let Some(peak) = (0..deltas.len()).max_by(|&a, &b| deltas[a].total_cmp(&deltas[b])) else { return Vec::new() };
    let (lo, hi) = (factors[peak.saturating_sub(1)], factors[(peak + 1).min(factors.len() - 1)]);
    let step = (hi - lo) / (FIG3_REFINED + 1) as f64;
    (1..=FIG3_REFINED).map(|i| lo + step * i as f64).filter(|g| !factors.contains(g)).collect()
}

/// Fig. 3's points for one formation: the first H's curve at the coarse gains and, in the
/// full profile up to [`FIG3_REFINED_UP_TO`] agents, at gains refined around its peak (26 gains); the other H's curves at
/// [`FIG3_SMALLER_H_FACTORS`] (the full report's time budget); sorted by H (in
/// `h_fractions`' order), then K.
fn fig3_points(
    f: &Formation,
    beta: f64,
    profile: Profile,
    h_fractions: &[f64],
    opt: &SearchOptions,
) -> pfc_analysis::Result<Vec<FigurePoint>> {
    let n = f.n() as f64;
    let gains = |factors: &[f64]| -> Vec<f64> { factors.iter().map(|g| g * beta / n).collect() };
    let Some((first, rest)) = h_fractions.split_first() else { return Ok(Vec::new()) };
    let coarse = fig3_coarse_factors(profile);
    let mut pts = delay_versus_gain(f, beta, &gains(&coarse), &[*first], opt, &mut |_| {})?;
    if profile == Profile::Full && f.n() <= FIG3_REFINED_UP_TO {
        let deltas: Vec<f64> = pts.iter().map(|p| p.delta_max).collect();
        let refined = refined_around_peak(&coarse, &deltas);
        pts.extend(delay_versus_gain(f, beta, &gains(&refined), &[*first], opt, &mut |_| {})?);
    }
    if !rest.is_empty() {
        let smaller = profile.pick(coarse.clone(), FIG3_SMALLER_H_FACTORS.to_vec());
        pts.extend(delay_versus_gain(f, beta, &gains(&smaller), rest, opt, &mut |_| {})?);
    }
    let rank = |p: &FigurePoint| h_fractions.iter().position(|h| *h == p.h_fraction).unwrap_or(usize::MAX);
    pts.sort_by(|a, b| rank(a).cmp(&rank(b)).then(a.k.total_cmp(&b.k)));
    Ok(pts)
}

/// Fig. 6's gains, as multiples of β/N over (β/N, 4β/N] (two more than the first six: a
/// 12-agent search costs seconds per gain).
const FIG6_FACTORS: [f64; 8] = [1.1, 1.3, 1.5, 1.75, 2.0, 2.5, 3.0, 4.0];

/// Fig. 2's H/2 curve stops at this N: a synthesis costs about N³ (36 s at N = 12), and
/// N = 9…12 at H/2 would add a quarter of the report's time for the same trend.
const FIG2_HALF_H_UP_TO: usize = 8;

/// Fig. 3's gains are refined around the peak only up to this N (the time budget).
const FIG3_REFINED_UP_TO: usize = 6;

/// Figs 2, 3 and 6's points, as computed; a failed search leaves its points empty and is kept
/// in `search_failures`, so that it cannot pass for "too few points".
struct FigureData {
    /// The circles' sizes of Fig. 2.
    ns: Vec<usize>,
    /// Fig. 2: designs versus N, at each H fraction.
    versus_n: Vec<FigurePoint>,
    /// Fig. 2: designs versus β (N = 4).
    versus_beta: Vec<FigurePoint>,
    /// Fig. 3: δ_max versus K for each N.
    fig3: Vec<(usize, Vec<FigurePoint>)>,
    /// Fig. 6: δ_max versus K for the 12-agent shape at each β (full profile only).
    fig6: Vec<(f64, Vec<FigurePoint>)>,
    /// Each failed search: what it computed, and its error.
    search_failures: Vec<String>,
}

impl FigureData {
    /// Runs every search of the three figures.
    fn compute(profile: Profile) -> Self {
        let opt = SearchOptions { algorithm: Algorithm::Fast, ..SearchOptions::default() };
        let mut data = FigureData {
            ns: profile.pick(vec![4], (4..=12).collect()),
            versus_n: Vec::new(),
            versus_beta: Vec::new(),
            fig3: Vec::new(),
            fig6: Vec::new(),
            search_failures: Vec::new(),
        };
        for n in data.ns.clone() {
            let h_fractions = if n <= FIG2_HALF_H_UP_TO { profile.pick(vec![1.0], vec![1.0, 0.5]) } else { vec![1.0] };
            let pts = designs_versus_n(&[n], 6.0, 0.01, &h_fractions, &opt, &mut |_| {});
            let pts = data.kept(&format!("designs versus N, N = {n}"), pts);
            data.versus_n.extend(pts);
        }
        let betas = profile.pick(vec![0.01], vec![0.005, 0.01, 0.02, 0.05, 0.1]);
        let circle4 = Formation::circle(4, 6.0).expect("valid");
        data.versus_beta =
            data.kept("designs versus β", designs_versus_beta(&circle4, &betas, &[1.0], &opt, &mut |_| {}));
        let fig3_h = profile.pick(vec![1.0], vec![1.0, 0.5, 0.25]);
        for n in profile.pick(vec![4], vec![4, 6, 8]) {
            let f = Formation::circle(n, 6.0).expect("valid");
            let pts = data.kept(&format!("Fig. 3, N = {n}"), fig3_points(&f, 0.01, profile, &fig3_h, &opt));
            data.fig3.push((n, pts));
        }
        if profile == Profile::Full {
            let f = Formation::twelve();
            for beta in [0.01, 0.1] {
                let gains: Vec<f64> = FIG6_FACTORS.iter().map(|g| g * beta / 12.0).collect();
                let pts = data.kept(
                    &format!("Fig. 6, β = {beta}"),
                    delay_versus_gain(&f, beta, &gains, &[1.0], &opt, &mut |_| {}),
                );
                data.fig6.push((beta, pts));
            }
        }
        data
    }

    /// The points of a search, or none with the failure recorded.
    fn kept(&mut self, what: &str, result: pfc_analysis::Result<Vec<FigurePoint>>) -> Vec<FigurePoint> {
        result.unwrap_or_else(|e| {
            self.search_failures.push(format!("{what}: {e}"));
            Vec::new()
        })
    }

    /// Fig. 6's largest δ_max over the gain grid at each β whose search returned points.
    fn fig6_peaks(&self) -> Vec<(f64, f64)> {
        self.fig6
            .iter()
            .filter(|(_, pts)| !pts.is_empty())
            .map(|(beta, pts)| (*beta, pts.iter().map(|p| p.delta_max).fold(0.0, f64::max)))
            .collect()
    }
}

/// The trends the three figures state, each `None` when this profile computed too few points
/// to test it.
struct FigureTrends {
    decreasing_in_beta: Option<bool>,
    smaller_h_smaller_delta: Option<bool>,
    same_k: Option<bool>,
    /// Strictly decreasing in N at each N's default H (which the paper never gives).
    decreasing_in_n: Option<bool>,
    /// The relative spread of δ_max over N at each N's default H.
    spread_n: f64,
    fig6_smaller_at_larger_beta: Option<bool>,
}

impl FigureTrends {
    fn of(data: &FigureData) -> Self {
        let trend = |values: &[f64], holds: fn(f64, f64) -> bool| {
            (values.len() >= 2).then(|| values.windows(2).all(|w| holds(w[0], w[1])))
        };
        let by_beta: Vec<f64> = data.versus_beta.iter().map(|p| p.delta_max).collect();
        let at = |n: usize, h: f64| data.versus_n.iter().find(|p| p.n == n && p.h_fraction == h);
        let h_pairs: Vec<(&FigurePoint, &FigurePoint)> =
            data.ns.iter().filter_map(|&n| Some((at(n, 1.0)?, at(n, 0.5)?))).collect();
        let at_every_n = |holds: fn(&FigurePoint, &FigurePoint) -> bool| {
            (!h_pairs.is_empty()).then(|| h_pairs.iter().all(|(full, half)| holds(full, half)))
        };
        let by_n: Vec<f64> = data.versus_n.iter().filter(|p| p.h_fraction == 1.0).map(|p| p.delta_max).collect();
        let spread_n =
            by_n.iter().fold(0.0_f64, |m, v| m.max(*v)) / by_n.iter().fold(f64::INFINITY, |m, v| m.min(*v)) - 1.0;
        let peaks: Vec<f64> = data.fig6_peaks().iter().map(|p| p.1).collect();
        FigureTrends {
            decreasing_in_beta: trend(&by_beta, |a, b| b <= a),
            smaller_h_smaller_delta: at_every_n(|full, half| half.delta_max < full.delta_max),
            same_k: at_every_n(|full, half| ((half.k - full.k) / full.k).abs() < 0.05),
            decreasing_in_n: trend(&by_n, |a, b| b < a),
            spread_n,
            fig6_smaller_at_larger_beta: trend(&peaks, |a, b| b < a),
        }
    }

    /// The trends the paper states whatever H is; the N trend depends on the H of each N, which
    /// the paper never gives, so it cannot refute the claim, only fail to confirm it.
    fn h_independent(&self) -> [(&'static str, Option<bool>); 4] {
        [
            ("δ_max decreasing in β", self.decreasing_in_beta),
            ("smaller δ_max at H/2", self.smaller_h_smaller_delta),
            ("same K at H/2", self.same_k),
            ("Fig. 6: smaller δ_max at β = 0.1", self.fig6_smaller_at_larger_beta),
        ]
    }
}

fn h_label(p: &FigurePoint) -> String {
    format!("H × {}", p.h_fraction)
}

/// Fig. 2's four plots and the CSVs of their data.
fn add_fig2(r: &mut ClaimReport, data: &FigureData) {
    let (versus_n, versus_beta) = (&data.versus_n, &data.versus_beta);
    r.figures.push(fig(
        "fig2-k-vs-n.svg",
        "Fig. 2: designed K vs N (circles, β = 0.01)",
        "N",
        "K [1/s]",
        true,
        lines(versus_n, |p| p.n as f64, |p| p.k, h_label),
    ));
    r.figures.push(fig(
        "fig2-delta-vs-n.svg",
        "Fig. 2: δ_max vs N (circles, β = 0.01)",
        "N",
        "δ_max [s]",
        false,
        lines(versus_n, |p| p.n as f64, |p| p.delta_max, h_label),
    ));
    r.figures.push(fig(
        "fig2-k-vs-beta.svg",
        "Fig. 2: designed K vs β (N = 4)",
        "β [1/s]",
        "K [1/s]",
        true,
        lines(versus_beta, |p| p.beta, |p| p.k, |_| "N = 4".into()),
    ));
    r.figures.push(fig(
        "fig2-delta-vs-beta.svg",
        "Fig. 2: δ_max vs β (N = 4)",
        "β [1/s]",
        "δ_max [s]",
        true,
        lines(versus_beta, |p| p.beta, |p| p.delta_max, |_| "N = 4".into()),
    ));
    r.data.push(("fig2-versus-n.csv".into(), csv(versus_n)));
    r.data.push(("fig2-versus-beta.csv".into(), csv(versus_beta)));
}

/// The CSV header of [`csv`], in the order of [`csv_row`].
const CSV_HEADER: &str = "N,beta,h_fraction,H,K,delta_max,delta_upper,lmi_solves";

/// One point as a CSV row (an empty field when `delta_upper` is `None`).
fn csv_row(p: &FigurePoint) -> String {
    let upper = p.delta_upper.map_or(String::new(), |v| v.to_string());
    format!("{},{},{},{},{},{},{},{}", p.n, p.beta, p.h_fraction, p.h, p.k, p.delta_max, upper, p.lmi_solves)
}

/// Points as CSV text, header first (numbers only: nothing to quote).
fn csv(points: &[FigurePoint]) -> String {
    std::iter::once(CSV_HEADER.to_string()).chain(points.iter().map(csv_row)).collect::<Vec<_>>().join("\n") + "\n"
}

/// Fig. 3's plot and CSV for each N.
fn add_fig3(r: &mut ClaimReport, data: &FigureData) {
    for (n, pts) in &data.fig3 {
        r.data.push((format!("fig3-n{n}.csv"), csv(pts)));
        r.figures.push(fig(
            &format!("fig3-n{n}.svg"),
            &format!("Fig. 3: δ_max vs K, N = {n} (β = 0.01)"),
            "K [1/s]",
            "δ_max [s]",
            false,
            lines(pts, |p| p.k, |p| p.delta_max, h_label),
        ));
    }
}

/// Fig. 6's plot and CSVs (full profile only).
fn add_fig6(r: &mut ClaimReport, data: &FigureData) {
    if data.fig6.is_empty() {
        return;
    }
    use crate::style::{Look, Role, Styled};
    let mut series = Vec::new();
    for (beta, pts) in &data.fig6 {
        r.data.push((format!("fig6-beta{beta}.csv"), csv(pts)));
        series.extend(lines(pts, |p| p.k, |p| p.delta_max, |p| format!("β = {}", p.beta)));
    }
    // the two β's gains differ tenfold: a log K axis shows both; samples as markers
    let looks = (0..series.len()).map(|k| Look::markers(Role::Curve(k)).case(k)).collect();
    r.figures.push(Figure {
        kind: FigureKind::Styled(Box::new(Styled { looks, log_x: true, ..Styled::default() })),
        ..fig("fig6-twelve.svg", "Fig. 6: δ_max vs K, 12-agent shape (log K)", "K [1/s]", "δ_max [s]", false, series)
    });
}

/// The trends as numbers, the verdict, the key number and the notes.
fn add_trends(r: &mut ClaimReport, data: &FigureData, t: &FigureTrends) {
    // the trends' yes/no are the key number; the quantities give what it does not
    r.show_real("relative spread of δ_max over N at H = Σ‖c_ji‖²", t.spread_n, "");
    for (beta, peak) in data.fig6_peaks() {
        r.show_real(format!("Fig. 6: largest δ_max over the gain grid at β = {beta}"), peak, "s");
    }
    r.verdict = figures_verdict(&t.h_independent(), &data.search_failures, t.decreasing_in_n, t.spread_n);
    // its numbers are Theorem 2's LMI: settled against that claim's verdict (verdict::settle)
    r.rests_on = Some("theorem2".into());
    if !data.search_failures.is_empty() {
        r.notes.push(format!("Failed searches (their points are missing): {}.", data.search_failures.join("; ")));
    }
    let word = |t: Option<bool>| match t {
        Some(true) => "yes",
        Some(false) => "NO",
        None => "untested",
    };
    // a spread below the δ search's resolution is "flat", not a number
    let resolution = pfc_analysis::SearchOptions::default().fast.delta_tolerance;
    let in_n = if t.decreasing_in_n == Some(false) && t.spread_n < resolution {
        format!("flat within the δ search's resolution ({} %) at each N's default H", 100.0 * resolution)
    } else {
        format!("decreasing {} (spread {:.1} % at each N's default H)", word(t.decreasing_in_n), 100.0 * t.spread_n)
    };
    r.key_number = format!(
        "β: δ_max decreases {}; H/2: smaller δ_max {}, same K {}; Fig. 6 {}; N: δ_max {in_n}",
        word(t.decreasing_in_beta),
        word(t.smaller_h_smaller_delta),
        word(t.same_k),
        word(t.fig6_smaller_at_larger_beta),
    );
    if t.decreasing_in_n == Some(false) {
        r.notes.push(format!(
            "The paper's 'δ_max diminishes when N grows' is not reproduced with H = Σ‖c_ji‖² of each N (which grows with \
             N): δ_max is flat over N = {}…{} to the δ search's resolution ({} %). The paper never states its H, so this trend cannot be checked as printed.",
            data.ns.first().copied().unwrap_or(0),
            data.ns.last().copied().unwrap_or(0),
            100.0 * pfc_analysis::SearchOptions::default().fast.delta_tolerance
        ));
    }
}

/// Figs 2, 3 and 6, checked: δ_max falls as β and N grow, a smaller H lowers δ_max but barely moves the
/// designed K, and Example 2's δ_max is smaller at β = 0.1 than at β = 0.01.
pub fn check_figures(profile: Profile) -> ClaimReport {
    let mut r = ClaimReport::new(
        "figures",
        "Figs 2, 3 and 6 (designs and δ_max)",
        "δ_max diminishes as β increases and as N grows; a smaller H gives a smaller δ_max but nearly the same designed K \
         (Figs 2–3); for Example 2 the maximum δ is smaller at β = 0.1 than at β = 0.01 (Fig. 6).",
    );
    let data = FigureData::compute(profile);
    add_fig2(&mut r, &data);
    add_fig3(&mut r, &data);
    add_fig6(&mut r, &data);
    add_trends(&mut r, &data, &FigureTrends::of(&data));
    r.commands.push(Command::pfc(["report", "--only", "figures"]));
    r.method = "Fast synthesis for each N and β (Fig. 2; the H/2 curve up to N = 8) and fast δ_max along gain grids for \
                several fractions of H = Σ‖c_ji‖² (Figs 3 and 6). Each H fraction here scales the default H of each N, so the dependence on \
                N at one absolute H is not what these curves show."
        .into();
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_csv_has_its_header_then_one_row_per_point_with_an_empty_field_for_no_upper_end() {
        let p = FigurePoint {
            n: 4,
            beta: 0.01,
            h_fraction: 0.5,
            h: 72.0,
            k: 5e-3,
            delta_max: 49.9,
            delta_upper: None,
            lmi_solves: 7,
        };
        let q = FigurePoint { delta_upper: Some(50.0), ..p.clone() };
        let text = csv(&[p, q]);
        assert_eq!(text, format!("{CSV_HEADER}\n4,0.01,0.5,72,0.005,49.9,,7\n4,0.01,0.5,72,0.005,49.9,50,7\n"));
    }
}
