//! The report in the quick profile: every checker runs, and the whole REPORT.md it renders is
//! snapshot-tested byte for byte against the recorded run (a run that differs by one byte, from
//! a changed number or from nondeterminism, fails); the verdict table is its own snapshot.

use pfc::render::report::{github_anchor, render, render_composed, render_only, section_file, summary_rows, Part};
use pfc_verify::report::{claim_ids, compose, run_all, Silent};
use pfc_verify::{ClaimReport, Counterexample, Figure, FigureKind, Profile, Table, Verdict};

#[test]
fn quick_report_renders_the_recorded_bytes_and_its_verdicts_match_their_snapshot() {
    let claims = run_all(Profile::Quick, &Silent);
    let rows: Vec<String> = summary_rows(&claims).into_iter().map(|(c, v, _)| format!("{v:>12}  {c}")).collect();
    insta::assert_snapshot!("quick_report_verdicts", rows.join("\n"));
    let a = render_composed(&compose(&claims)).unwrap();
    let da = std::env::temp_dir().join(format!("pfc-report-{}", std::process::id()));
    a.write_into(&da, "pfc report", &[]).unwrap();
    let md = std::fs::read_to_string(da.join("REPORT.md")).unwrap();
    insta::assert_snapshot!("quick_report", md);
    for r in &claims {
        assert!(md.contains(&format!("\n### {}\n", r.title)), "section {} missing", r.id);
        assert!(md.contains(&format!("](#{})", github_anchor(&r.title))), "no link to section {}", r.id);
    }
    assert!(!md.contains("{#"), "GitHub ignores {{#id}} anchors");
    let paper = md.find("## The paper's claims").expect("the paper's part");
    let toolkit = md.find("## What the toolkit adds").expect("the toolkit's part");
    assert!(paper < toolkit && md.find("### Lemma 1").unwrap() < md.find("### Theorem 2′ (corrected)").unwrap());
    crate::commands::check_report_commands(&claims);
    // `report --only` offers exactly these ids, in this order.
    assert_eq!(claims.iter().map(|r| r.id.as_str()).collect::<Vec<_>>(), claim_ids());
}

/// A refuted claim with a figure, data and a replayable counterexample.
fn sample_claim() -> ClaimReport {
    let mut r = ClaimReport::new("sample", "Sample claim", "x decays.");
    r.verdict = Verdict::Refuted {
        counterexample: Counterexample {
            description: "it grows".into(),
            scenario: Some("name = \"s\"\n".into()),
            replay: Some(("sample.delays.csv".into(), "t\n0\n".into())),
            ..Default::default()
        },
    };
    r.key_number = "rate −1".into();
    r.show_real("rate", -1.0, "1/s");
    r.tables.push(Table { caption: "c".into(), header: vec!["a".into()], rows: vec![vec!["1".into()]] });
    r.figures.push(Figure {
        file: "sample.svg".into(),
        title: "sample".into(),
        x_label: "t".into(),
        y_label: "x".into(),
        log_y: true,
        kind: FigureKind::Lines,
        series: vec![("x".into(), vec![(0.0, 1.0), (1.0, 0.1)])],
    });
    r.data.push(("sample.csv".into(), "t,x\n".into()));
    r
}

#[test]
fn one_claims_section_renders_as_in_the_full_report_with_the_same_files() {
    let r = sample_claim();
    let full = render(&[Part { heading: "Part", intro: "", claims: vec![&r] }], "", "", &Table::default()).unwrap();
    let only = render_only(&r, "pfc report --only sample").unwrap();
    let dir = std::env::temp_dir().join(format!("pfc-report-only-{}", std::process::id()));
    let (df, d1) = (dir.join("full"), dir.join("only"));
    full.write_into(&df, "pfc report", &[]).unwrap();
    only.write_into(&d1, "pfc report", &[]).unwrap();
    let report = std::fs::read_to_string(df.join("REPORT.md")).unwrap();
    let section = std::fs::read_to_string(d1.join(section_file("sample"))).unwrap();
    let body = &section[section.find("### Sample claim").expect("the section heading")..];
    assert!(report.ends_with(body), "the section is the full report's, byte for byte:\n{body}\n---\n{report}");
    let mut expected: Vec<String> = full.names().into_iter().filter(|n| n != "REPORT.md").collect();
    expected.push(section_file("sample"));
    let mut got = only.names();
    expected.sort();
    got.sort();
    assert_eq!(got, expected, "the same figures, data and counterexample files, and no REPORT.md");
    for name in full.names().into_iter().filter(|n| n != "REPORT.md") {
        assert_eq!(std::fs::read(df.join(&name)).unwrap(), std::fs::read(d1.join(&name)).unwrap(), "{name}");
    }
}

/// GitHub's anchors: lower case, punctuation but `-` and `_` dropped, spaces as `-`.
#[test]
fn headings_link_as_github_links_them() {
    assert_eq!(github_anchor("Theorem 2′ (corrected)"), "theorem-2-corrected");
    assert_eq!(github_anchor("Figs 2, 3 and 6 (designs and δ_max)"), "figs-2-3-and-6-designs-and-δ_max");
    assert_eq!(github_anchor("(8) returns argmin J_i"), "8-returns-argmin-j_i");
    assert_eq!(github_anchor("Example 1: γ = 0 unstable above 150 s"), "example-1-γ--0-unstable-above-150-s");
}

/// Bulk tables go to CSV beside the figures, linked from the section; the first table stays.
#[test]
fn every_table_but_the_first_is_a_linked_csv_file() {
    let mut r = sample_claim();
    r.tables.push(Table {
        caption: "bulk, with a comma".into(),
        header: vec!["a".into(), "b".into()],
        rows: vec![vec!["1,5".into(), "x".into()]],
    });
    let files = render(&[Part { heading: "Part", intro: "", claims: vec![&r] }], "", "", &Table::default()).unwrap();
    let dir = std::env::temp_dir().join(format!("pfc-report-csv-{}", std::process::id()));
    files.write_into(&dir, "pfc report", &[]).unwrap();
    let md = std::fs::read_to_string(dir.join("REPORT.md")).unwrap();
    assert!(md.contains("[bulk, with a comma](figures/sample-table-2.csv)"), "{md}");
    assert!(!md.contains("| 1,5 |"), "the bulk table is not inlined");
    assert_eq!(std::fs::read_to_string(dir.join("figures/sample-table-2.csv")).unwrap(), "a,b\n\"1,5\",x\n");
    assert!(md.contains("| rate | -1.000 1/s |"), "quantities are typed: {md}");
}
