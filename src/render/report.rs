//! REPORT.md and its figures: a rendering of the checkers' [`ClaimReport`]s, nothing typed
//! by hand. The text is byte-deterministic (no times, no machine facts).

use crate::output::FileSet;
use crate::render::figures::{
    grouped_line_chart, line_chart, styled_chart, trajectories_outlined, Chart, Series, TARGET_EDGES_LABEL,
};
use pfc_verify::report::{Composed, Summary};
use pfc_verify::{ClaimReport, Command, Figure, FigureKind, Table, Verdict};
use std::fmt::Write;

/// At most this many points per curve reach an SVG (the report's figures stay small).
const MAX_POINTS: usize = 400;

/// Every k-th point, keeping the last, so that a curve has at most [`MAX_POINTS`].
fn thin(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let stride = points.len().div_ceil(MAX_POINTS).max(1);
    let mut out: Vec<(f64, f64)> = points.iter().copied().step_by(stride).collect();
    if let (Some(last), Some(kept)) = (points.last(), out.last()) {
        if last != kept {
            out.push(*last);
        }
    }
    out
}

/// Renders one figure to SVG. Errors: data no axis can show.
pub fn render_figure(fig: &Figure) -> Result<String, String> {
    let chart = Chart { title: &fig.title, x_label: &fig.x_label, y_label: &fig.y_label, log_y: fig.log_y };
    let series = || -> Vec<Series> {
        fig.series.iter().map(|(label, points)| Series { label: label.clone(), points: thin(points) }).collect()
    };
    match &fig.kind {
        FigureKind::Lines => line_chart(&chart, &series()),
        FigureKind::GroupedLines { kinds } => {
            let groups: Vec<String> = fig
                .series
                .iter()
                .step_by(kinds.len().max(1))
                .map(|(label, _)| label.split(": ").next().unwrap_or(label).to_string())
                .collect();
            grouped_line_chart(&chart, &series(), &groups, kinds)
        }
        FigureKind::Styled(styled) => styled_chart(&chart, &series(), styled),
        FigureKind::Paths { outline } => {
            let paths: Vec<Vec<(f64, f64)>> = fig.series.iter().map(|(_, p)| thin(p)).collect();
            trajectories_outlined(&fig.title, &paths, None, outline, TARGET_EDGES_LABEL)
        }
    }
}

/// The anchor GitHub gives a heading: lower case, every character but letters, digits,
/// spaces, `-` and `_` dropped, spaces turned into `-`.
pub fn github_anchor(heading: &str) -> String {
    heading
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || matches!(c, ' ' | '-' | '_'))
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// A table as CSV text (RFC 4180: a cell with a comma, a quote or a line break is quoted).
pub fn table_csv(t: &Table) -> String {
    let cell = |c: &String| {
        if c.contains([',', '"', '\n']) {
            format!("\"{}\"", c.replace('"', "\"\""))
        } else {
            c.clone()
        }
    };
    let line = |cells: &[String]| cells.iter().map(cell).collect::<Vec<_>>().join(",");
    std::iter::once(line(&t.header)).chain(t.rows.iter().map(|r| line(r))).collect::<Vec<_>>().join("\n") + "\n"
}

/// A claim's bulk tables, with their indices: every table but the one shown.
fn bulk_tables(r: &ClaimReport) -> impl Iterator<Item = (usize, &Table)> {
    r.tables.iter().enumerate().filter(move |(k, _)| Some(*k) != r.shown_table)
}

/// The CSV file of claim `id`'s table number `k` (0-based), under `figures/`.
fn table_file(id: &str, k: usize) -> String {
    format!("{id}-table-{}.csv", k + 1)
}

fn escape(cell: &str) -> String {
    cell.replace('|', "\\|").replace('\n', " ")
}

/// A table as the report renders it (caption in italics, then the Markdown table).
pub fn table_md(t: &Table) -> String {
    let mut out = String::new();
    table(&mut out, t);
    out
}

fn table(out: &mut String, t: &Table) {
    if !t.caption.is_empty() {
        writeln!(out, "*{}*\n", t.caption).ok();
    }
    writeln!(out, "| {} |", t.header.iter().map(|h| escape(h)).collect::<Vec<_>>().join(" | ")).ok();
    writeln!(out, "|{}|", t.header.iter().map(|_| "---").collect::<Vec<_>>().join("|")).ok();
    for row in &t.rows {
        writeln!(out, "| {} |", row.iter().map(|c| escape(c)).collect::<Vec<_>>().join(" | ")).ok();
    }
    out.push('\n');
}

fn verdict_badge(v: &Verdict) -> String {
    match v {
        Verdict::Inconclusive { .. } => format!("*{}*", v.label()),
        _ => format!("**{}**", v.label()),
    }
}

/// The verdict kinds, each defined once: the list the report's preamble opens with.
pub fn verdict_kinds() -> String {
    let mut out = String::from("## Verdicts\n\nEach claim gets one verdict, by kind, in order of severity:\n\n");
    for (label, definition) in Verdict::KINDS {
        writeln!(out, "- **{label}**: {definition}.").ok();
    }
    out.push('\n');
    out
}

/// One claim's section: the statement, the verdict and its counterexample or reason, the
/// table and the figure that carry it, the notes, the method, the labelled quantities, links
/// to the bulk data (tables as CSV, further figures) and the commands that reproduce it.
fn claim_section(out: &mut String, r: &ClaimReport) {
    writeln!(out, "### {}\n", r.title).ok();
    writeln!(out, "**Claim.** {}\n", r.statement).ok();
    writeln!(out, "**Verdict:** {} — {}\n", verdict_badge(&r.verdict), r.key_number).ok();
    match &r.verdict {
        Verdict::Corrected { correction, .. } => {
            writeln!(out, "**Correction.** {correction}\n").ok();
        }
        Verdict::Stricter { holds, .. } => {
            writeln!(out, "**Holds as stated.** {holds}\n").ok();
        }
        Verdict::RestsOnRefuted { on } => {
            writeln!(
                out,
                "**Rests on.** {on}, false as stated: the numbers are reproduced, but they certify nothing.\n"
            )
            .ok();
        }
        _ => {}
    }
    match &r.verdict {
        v @ (Verdict::Refuted { .. } | Verdict::Corrected { .. } | Verdict::Stricter { .. }) => {
            let counterexample = v.counterexample().expect("a failing verdict has its counterexample");
            writeln!(out, "**Counterexample.** {}\n", counterexample.description).ok();
            for (k, v) in &counterexample.parameters {
                writeln!(out, "- {k}: {v}").ok();
            }
            if !counterexample.parameters.is_empty() {
                out.push('\n');
            }
            if counterexample.scenario.is_some() {
                let replay = Command::simulate(&format!("counterexamples/{}.toml", r.id));
                writeln!(out, "Replay: `{replay}`\n").ok();
            }
        }
        Verdict::Inconclusive { why } => {
            writeln!(out, "**Why inconclusive.** {why}\n").ok();
        }
        Verdict::Verified | Verdict::RestsOnRefuted { .. } => {}
    }
    if let Some(t) = r.shown_table.and_then(|k| r.tables.get(k)) {
        table(out, t);
    }
    if let Some(f) = r.figures.first() {
        writeln!(out, "![{}](figures/{})\n", f.title, f.file).ok();
    }
    for n in &r.notes {
        writeln!(out, "> {n}\n").ok();
    }
    if !r.method.is_empty() {
        writeln!(out, "**Method.** {}\n", r.method).ok();
    }
    if !r.quantities.is_empty() {
        writeln!(out, "| quantity | value |\n|---|---|").ok();
        for q in &r.quantities {
            writeln!(out, "| {} | {} |", escape(&q.label), q.value).ok();
        }
        out.push('\n');
    }
    let tables = bulk_tables(r).map(|(k, t)| format!("[{}](figures/{})", escape(&t.caption), table_file(&r.id, k)));
    let figures = r.figures.iter().skip(1).map(|f| format!("[{}](figures/{})", f.title, f.file));
    let data = r.data.iter().map(|(name, _)| format!("[{name}](figures/{name})"));
    let links: Vec<String> = tables.chain(figures).chain(data).collect();
    if !links.is_empty() {
        writeln!(out, "More data: {}.\n", links.join(" · ")).ok();
    }
    if !r.commands.is_empty() {
        let lines: Vec<String> = r.commands.iter().map(|c| c.to_string()).collect();
        writeln!(out, "Reproduce:\n```\n{}\n```\n", lines.join("\n")).ok();
    }
}

/// A part of the report: its heading, a sentence that says what it holds, and its claims
/// (composed by `pfc_verify::report`).
pub use pfc_verify::report::PartClaims as Part;

/// The summary's bracket in Markdown: its table, then the reconciliation of the paper's runs
/// as a quote.
pub fn summary_md(s: &Summary) -> String {
    let mut md = table_md(&s.table);
    if let Some(note) = &s.reconciliation {
        writeln!(md, "> {note}\n").ok();
    }
    md
}

/// The whole report as `pfc_verify::report::compose` composed it (see [`render`]).
pub fn render_composed(c: &Composed<'_>) -> Result<FileSet, String> {
    render(&c.parts, &c.preamble, &summary_md(&c.summary), &c.paper)
}

/// The whole report: REPORT.md, figures/ (SVG, and CSV for the figures' data and the bulk
/// tables) and counterexamples/; `paper` is the side-by-side table of the paper's numbers.
/// Errors: a figure no axis can show.
pub fn render(parts: &[Part<'_>], preamble: &str, bracket: &str, paper: &Table) -> Result<FileSet, String> {
    let mut md = String::new();
    writeln!(md, "# Verification report\n").ok();
    writeln!(md, "_Generated by `cargo run --release -- report`; every number below comes from the code. Do not edit by hand._\n").ok();
    md.push_str(&verdict_kinds());
    writeln!(md, "## Summary\n").ok();
    md.push_str(bracket);
    writeln!(md, "*The paper's claims and the toolkit's results, by verdict ([kinds](#verdicts))*\n").ok();
    writeln!(md, "| claim | verdict | key number |\n|---|---|---|").ok();
    for r in parts.iter().flat_map(|p| &p.claims) {
        writeln!(
            md,
            "| [{}](#{}) | {} | {} |",
            escape(&r.title),
            github_anchor(&r.title),
            r.verdict.label(),
            escape(&r.key_number)
        )
        .ok();
    }
    md.push('\n');
    writeln!(md, "## Paper vs this toolkit\n").ok();
    table(&mut md, paper);
    md.push_str(preamble);
    let mut files = FileSet::new();
    for part in parts {
        writeln!(md, "## {}\n\n{}\n", part.heading, part.intro).ok();
        for r in &part.claims {
            claim_section(&mut md, r);
            add_claim_files(&mut files, r)?;
        }
    }
    files.add("REPORT.md", md);
    Ok(files)
}

/// A claim's figures, their data and its counterexample files, under `figures/` and
/// `counterexamples/`.
fn add_claim_files(files: &mut FileSet, r: &ClaimReport) -> Result<(), String> {
    for f in &r.figures {
        files.add(format!("figures/{}", f.file), render_figure(f)?);
    }
    for (k, t) in bulk_tables(r) {
        files.add(format!("figures/{}", table_file(&r.id, k)), table_csv(t));
    }
    for (name, csv) in &r.data {
        files.add(format!("figures/{name}"), csv.clone());
    }
    if let Some(counterexample) = r.verdict.counterexample() {
        if let Some(toml) = &counterexample.scenario {
            files.add(format!("counterexamples/{}.toml", r.id), toml.clone());
        }
        if let Some((name, csv)) = &counterexample.replay {
            files.add(format!("counterexamples/{name}"), csv.clone());
        }
    }
    Ok(())
}

/// The name of the Markdown file `report --only` writes for claim `id`: `<id>.md` (never
/// `REPORT.md`, so the full report is not overwritten by one of its sections).
pub fn section_file(id: &str) -> String {
    format!("{id}.md")
}

/// One claim's section, as `report --only` writes it: `<id>.md` with the section exactly as
/// the full report renders it, and the claim's figures and counterexample files.
pub fn render_only(r: &ClaimReport, command: &str) -> Result<FileSet, String> {
    let mut md = String::new();
    writeln!(md, "# {} (one section of the verification report)\n", r.title).ok();
    writeln!(md, "_Generated by `{command}`; the full report is REPORT.md._\n").ok();
    claim_section(&mut md, r);
    let mut files = FileSet::new();
    add_claim_files(&mut files, r)?;
    files.add(section_file(&r.id), md);
    Ok(files)
}

/// The summary table as plain text, for snapshots and `--json`.
pub fn summary_rows(claims: &[ClaimReport]) -> Vec<(String, String, String)> {
    claims.iter().map(|r| (r.title.clone(), r.verdict.label().to_string(), r.key_number.clone())).collect()
}
