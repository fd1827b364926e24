//! End to end on the real methods and families: the shipped smoke suite into a temporary
//! folder, every output parsed, its table rendered; no soundness violation.

use cagebench::harness::case::Shard;
use cagebench::harness::rows::{read_meta, Results};
use cagebench::harness::run::{run_suite, ProgressMode, RunOptions};
use cagebench::harness::table::{table, Format};

#[test]
fn smoke_suite_end_to_end() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("smoke");
    let suite = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/suites/smoke.toml");
    let mut o = RunOptions::new(suite, &out);
    o.progress = ProgressMode::Quiet;
    o.shard = Some(Shard::parse("1/1").unwrap());
    let s = run_suite(&o).unwrap();
    assert_eq!(s.cases_failed, 0, "{s:?}");
    assert_eq!(s.cases_run, 3);
    let r = Results::load(&out).unwrap();
    assert_eq!(r.runs.len(), 3 * 2);
    for x in &r.runs {
        assert!(x.ok(), "{}: {}", x.case_id, x.error);
        assert_eq!(x.method, "slice");
        // Every resolved parameter of the method is recorded.
        assert!(
            x.method_params.contains("eps_frac=") && x.method_params.contains("threads="),
            "{}",
            x.method_params
        );
        assert!(x.build_ms.unwrap() > 0.0);
        assert_eq!(x.soundness_violations, Some(0), "{}", x.case_id);
    }
    assert!(!r.pairs.is_empty() && !r.components.is_empty());
    // The open corridor is never proved disconnected; the truth column is filled.
    for p in &r.pairs {
        assert!(
            !(p.verdict == "disconnected" && p.designed == "connected"),
            "{p:?}"
        );
    }
    assert!(r.pairs.iter().any(|p| !p.truth.is_empty()));
    let meta = read_meta(&out).unwrap();
    assert_eq!(meta.suite_name, "smoke");
    assert!(meta.truth);
    let t = table("methods", &out, Format::Markdown).unwrap();
    assert!(
        t.contains("| ring |") && t.contains("corridor:kappa=-0.5"),
        "{t}"
    );
    let t = table("delta", &out, Format::Markdown).unwrap();
    assert!(t.contains("| 0.5 | no |"), "{t}");
}
