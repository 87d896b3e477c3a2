//! The report in the quick profile: every checker runs, the summary table is snapshot-tested,
//! and two independent runs of every checker render byte for byte the same report.

use pfc::claims::{paper_vs_toolkit, preamble, run_all};
use pfc::report::{render, summary_rows};
use pfc_verify::Profile;

#[test]
fn quick_report_summary_table_matches_its_snapshot_and_two_runs_render_the_same_bytes() {
    let claims = run_all(Profile::Quick, false);
    let rows: Vec<String> = summary_rows(&claims).into_iter().map(|(c, v, _)| format!("{v:>12}  {c}")).collect();
    insta::assert_snapshot!(rows.join("\n"));
    let a = render(&claims, &preamble(), &paper_vs_toolkit(&claims));
    let again = run_all(Profile::Quick, false);
    let b = render(&again, &preamble(), &paper_vs_toolkit(&again));
    assert_eq!(a.names(), b.names());
    let dir = std::env::temp_dir().join(format!("pfc-report-{}", std::process::id()));
    let (da, db) = (dir.join("a"), dir.join("b"));
    a.write_all(&da).unwrap();
    b.write_all(&db).unwrap();
    for name in a.names() {
        assert_eq!(std::fs::read(da.join(&name)).unwrap(), std::fs::read(db.join(&name)).unwrap(), "{name}");
    }
    let md = std::fs::read_to_string(da.join("REPORT.md")).unwrap();
    for r in &claims {
        assert!(md.contains(&format!("{{#{}}}", r.id)), "section {} missing", r.id);
    }
}
