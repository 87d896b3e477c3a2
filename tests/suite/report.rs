//! The report in the quick profile: every checker runs, the summary table is snapshot-tested,
//! and two independent runs of every checker render byte for byte the same report.

use pfc::claims::{claim_ids, paper_vs_toolkit, preamble, run_all};
use pfc::report::{render, render_only, section_file, summary_rows};
use pfc_verify::{ClaimReport, Counterexample, Figure, FigureKind, Profile, Table, Verdict};

#[test]
fn quick_report_summary_table_matches_its_snapshot_and_two_runs_render_the_same_bytes() {
    let claims = run_all(Profile::Quick, false);
    let rows: Vec<String> = summary_rows(&claims).into_iter().map(|(c, v, _)| format!("{v:>12}  {c}")).collect();
    insta::assert_snapshot!(rows.join("\n"));
    let a = render(&claims, &preamble(), &paper_vs_toolkit(&claims)).unwrap();
    let again = run_all(Profile::Quick, false);
    let b = render(&again, &preamble(), &paper_vs_toolkit(&again)).unwrap();
    assert_eq!(a.names(), b.names());
    let dir = std::env::temp_dir().join(format!("pfc-report-{}", std::process::id()));
    let (da, db) = (dir.join("a"), dir.join("b"));
    a.write_into(&da, "pfc report", &[]).unwrap();
    b.write_into(&db, "pfc report", &[]).unwrap();
    for name in a.names() {
        assert_eq!(std::fs::read(da.join(&name)).unwrap(), std::fs::read(db.join(&name)).unwrap(), "{name}");
    }
    let md = std::fs::read_to_string(da.join("REPORT.md")).unwrap();
    for r in &claims {
        assert!(md.contains(&format!("{{#{}}}", r.id)), "section {} missing", r.id);
    }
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
    r.numbers.insert("rate".into(), -1.0);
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
    let full = render(std::slice::from_ref(&r), "", &Table::default()).unwrap();
    let only = render_only(&r, "pfc report --only sample").unwrap();
    let dir = std::env::temp_dir().join(format!("pfc-report-only-{}", std::process::id()));
    let (df, d1) = (dir.join("full"), dir.join("only"));
    full.write_into(&df, "pfc report", &[]).unwrap();
    only.write_into(&d1, "pfc report", &[]).unwrap();
    let report = std::fs::read_to_string(df.join("REPORT.md")).unwrap();
    let section = std::fs::read_to_string(d1.join(section_file("sample"))).unwrap();
    let body = &section[section.find("## Sample claim").expect("the section heading")..];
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
