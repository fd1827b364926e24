//! The harness end to end on a mock method and mock scenes: outputs parse, resume after an
//! interruption, shards merge to the single run, compare catches each kind of regression,
//! tables and plots come from the CSVs.

mod harness_common;

use cagebench::harness::case::Shard;
use cagebench::harness::compare::{compare_with, CompareOptions};
use cagebench::harness::merge::merge;
use cagebench::harness::rows::{read_meta, Results, RunRow, PAIRS, RUNS};
use cagebench::harness::run::{run_suite_with, select_cases, ProgressMode, RunOptions};
use cagebench::harness::suite::load_suite;
use cagebench::harness::table::{table, Format};
use harness_common::{registry, write_suite, DELTA, SUITE};
use std::path::Path;

fn opts(suite: &Path, out: &Path) -> RunOptions {
    let mut o = RunOptions::new(suite, out);
    o.progress = ProgressMode::Quiet;
    o.shard = Some(Shard::parse("1/1").unwrap());
    o
}

/// Rows with every time blanked, for comparing runs.
fn untimed(dir: &Path) -> Results {
    let mut r = Results::load(dir).unwrap();
    for x in &mut r.runs {
        blank(x);
    }
    r
}

fn blank(x: &mut RunRow) {
    x.total_ms = None;
    x.prepare_ms = None;
    x.build_ms = None;
    x.query_ms = None;
    x.volume_ms = None;
    x.stages_ms.clear();
}

fn same(a: &Results, b: &Results) {
    assert_eq!(a.runs, b.runs);
    assert_eq!(a.pairs, b.pairs);
    assert_eq!(a.components, b.components);
}

#[test]
fn run_writes_every_output_and_they_parse() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = write_suite(tmp.path(), "s", SUITE);
    let out = tmp.path().join("out");
    let s = run_suite_with(&opts(&suite, &out), &registry()).unwrap();
    assert_eq!(
        (s.cases_total, s.cases_run, s.runs_written, s.cases_failed),
        (12, 12, 36, 0)
    );
    let r = Results::load(&out).unwrap();
    assert_eq!(r.runs.len(), 36);
    assert_eq!(r.pairs.len(), 36 * 3);
    // cut = 50 splits a from b (2 components), cut = 200 does not (1).
    assert_eq!(r.components.len(), 18 * 2 + 18);
    let ids: std::collections::BTreeSet<&str> = r.runs.iter().map(|x| x.case_id.as_str()).collect();
    assert_eq!(ids.len(), 12);
    for x in &r.runs {
        assert!(x.ok(), "{x:?}");
        // Derived seeds reach the scene (family has `seed`) and the method (method has `seed`).
        let scene_seed = x.scene_param("seed").unwrap();
        assert_ne!(scene_seed, "0");
        assert_eq!(x.method_param("seed").unwrap(), x.seed.to_string());
        assert!(x.method_params.contains("cut="), "{}", x.method_params);
        assert!(x.build_ms.is_some() && x.total_ms.is_some());
        assert_eq!(x.object_min_radius, Some(1.0));
        // No ground truth in this suite: score columns stay empty.
        assert_eq!(x.soundness_violations, None);
        let split = x.method_param("cut").unwrap() == "50";
        assert_eq!(x.components_found, Some(if split { 2 } else { 1 }));
        assert_eq!(x.pairs_disconnected, Some(if split { 2 } else { 0 }));
    }
    // The scene seed is shared by every method on the scene.
    let r15: Vec<&RunRow> = r
        .runs
        .iter()
        .filter(|x| x.scene_param("R").as_deref() == Some("15"))
        .collect();
    assert!(r15
        .iter()
        .all(|x| x.scene_param("seed") == r15[0].scene_param("seed")));
    let a1b1 = r.pairs.iter().find(|p| p.a == "a1" && p.b == "b1").unwrap();
    assert_eq!(
        (a1b1.region_a.as_str(), a1b1.designed.as_str()),
        ("a", "disconnected")
    );
    let bounded = r.components.iter().find(|c| c.bounded).unwrap();
    assert_eq!(bounded.regions, "a");
    assert_eq!(bounded.volume_lower, Some(100.0));
    let meta = read_meta(&out).unwrap();
    assert_eq!(meta.suite_name, "mock-suite");
    assert_eq!(meta.suite_hash.len(), 16);
    assert_eq!(meta.schedule, "sequential");
    assert_eq!(meta.cases_total, 12);
    assert!(!meta.git_commit.is_empty() && !meta.cpu.is_empty() && meta.start_time.ends_with('Z'));

    // Tables from the CSVs.
    let t1 = table("table1", &out, Format::Markdown).unwrap();
    assert!(t1.contains("| eps | R = 15 | R = 10 | R = 4 |"), "{t1}");
    assert!(t1.contains("| 0.30 r | 2 c.; "), "{t1}");
    assert!(t1.contains("| 0.40 r | 1 c.; "), "{t1}");
    let t2 = table("table2", &out, Format::Csv).unwrap();
    assert!(
        t2.contains("component a") && t2.contains("[100.0, 170.0]"),
        "{t2}"
    );
    let tm = table("methods", &out, Format::Latex).unwrap();
    assert!(
        tm.contains("\\begin{tabular}") && tm.contains("mock cut=50 eps\\_frac=0.30"),
        "{tm}"
    );
    // The scene parameters are the resolved ones (defaults included): kappa = -1 everywhere.
    let td = table("delta", &out, Format::Markdown).unwrap();
    assert!(td.contains("| -1 | proved | proved |"), "{td}");
    assert!(table("nosuch", &out, Format::Markdown)
        .unwrap_err()
        .to_string()
        .contains("nosuch"));
    for name in ["time-eps", "components-eps", "volume-eps"] {
        let svg = tmp.path().join(format!("{name}.svg"));
        cagebench::harness::plot::plot(name, &out, &svg).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(
            text.starts_with("<svg") && text.contains("eps (fraction"),
            "{name}"
        );
    }
}

#[test]
fn a_full_folder_is_not_replaced_without_force() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = write_suite(tmp.path(), "s", SUITE);
    let out = tmp.path().join("out");
    run_suite_with(&opts(&suite, &out), &registry()).unwrap();
    let before = std::fs::read(out.join(RUNS)).unwrap();
    let e = run_suite_with(&opts(&suite, &out), &registry())
        .unwrap_err()
        .to_string();
    assert!(e.contains("not empty") && e.contains("--force"), "{e}");
    assert_eq!(std::fs::read(out.join(RUNS)).unwrap(), before);
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let mut o = opts(&suite, &out);
    o.force = true;
    let s = run_suite_with(&o, &registry()).unwrap();
    assert_eq!(s.cases_run, 12);
    assert_eq!(Results::load(&out).unwrap().runs.len(), 36);
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
}

#[test]
fn resume_after_an_interruption_equals_a_full_run() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = write_suite(tmp.path(), "s", SUITE);
    let full = tmp.path().join("full");
    run_suite_with(&opts(&suite, &full), &registry()).unwrap();

    let part = tmp.path().join("part");
    let mut o = opts(&suite, &part);
    o.max_cases = Some(5);
    let s = run_suite_with(&o, &registry()).unwrap();
    assert_eq!(s.cases_run, 5);
    // The interruption cut the next case while it was written: a pair row without its runs,
    // and half a line in runs.csv.
    let r = Results::load(&part).unwrap();
    let mut pairs = std::fs::read_to_string(part.join(PAIRS)).unwrap();
    let dangling = r.pairs[0].clone();
    pairs.push_str(&format!(
        "other-case,0,{},{},a,b,unknown,,\n",
        dangling.a, dangling.b
    ));
    std::fs::write(part.join(PAIRS), pairs).unwrap();
    let mut runs = std::fs::read_to_string(part.join(RUNS)).unwrap();
    runs.push_str("mock_R=4__mock_cut=50_eps_frac=0.30__");
    std::fs::write(part.join(RUNS), runs).unwrap();

    let mut o = opts(&suite, &part);
    o.resume = true;
    let s = run_suite_with(&o, &registry()).unwrap();
    assert_eq!((s.cases_skipped, s.cases_run), (5, 7));
    same(&untimed(&part), &untimed(&full));
    // Resuming a finished folder runs nothing and duplicates nothing.
    let s = run_suite_with(&o, &registry()).unwrap();
    assert_eq!((s.cases_skipped, s.cases_run), (12, 0));
    same(&untimed(&part), &untimed(&full));
    assert_eq!(read_meta(&part).unwrap().resumed_at.len(), 2);

    // A different suite in the same folder is refused.
    let other = write_suite(
        tmp.path(),
        "s",
        &SUITE.replace("repeats = 3", "repeats = 2"),
    );
    let mut o = opts(&other, &part);
    o.resume = true;
    let e = run_suite_with(&o, &registry()).unwrap_err().to_string();
    assert!(e.contains("suite_hash"), "{e}");
}

#[test]
fn shards_merge_to_the_single_run() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = write_suite(tmp.path(), "s", SUITE);
    let single = tmp.path().join("single");
    run_suite_with(&opts(&suite, &single), &registry()).unwrap();
    let mut dirs = Vec::new();
    let mut counts = Vec::new();
    for k in 1..=2 {
        let d = tmp.path().join(format!("shard{k}"));
        let mut o = opts(&suite, &d);
        o.shard = Some(Shard::parse(&format!("{k}/2")).unwrap());
        counts.push(run_suite_with(&o, &registry()).unwrap().cases_run);
        dirs.push(d);
    }
    assert_eq!(counts, vec![6, 6]);
    let merged = tmp.path().join("merged");
    let m = merge(&dirs, &merged, false).unwrap();
    assert!(m.complete);
    assert_eq!((m.cases, m.runs), (12, 36));
    let mut a = untimed(&merged);
    let mut b = untimed(&single);
    // Shard runs differ from the single run only in meta, times and row order.
    for r in [&mut a, &mut b] {
        r.runs.sort_by_key(|x| (x.case_index, x.repeat));
    }
    same(&a, &b);
    assert_eq!(read_meta(&merged).unwrap().merged_from.len(), 2);
    assert!(merge(&dirs, &merged, false)
        .unwrap_err()
        .to_string()
        .contains("not empty"));
    // Shards of different suites do not merge.
    let mut meta = read_meta(&dirs[1]).unwrap();
    meta.suite_hash = "0000000000000000".into();
    cagebench::harness::rows::write_meta(&dirs[1], &meta).unwrap();
    let e = merge(&dirs, &tmp.path().join("m2"), false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("suite_hash"), "{e}");
    // The same shard twice does not merge.
    let e = merge(
        &[dirs[0].clone(), dirs[0].clone()],
        &tmp.path().join("m3"),
        false,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("twice"), "{e}");
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
    }
}

/// A doctored copy of `dir`: `edit` changes its rows.
fn doctored(dir: &Path, to: &Path, edit: impl Fn(&mut Results)) {
    copy_dir(dir, to);
    let mut r = Results::load(to).unwrap();
    edit(&mut r);
    r.write(to).unwrap();
}

#[test]
fn compare_catches_each_kind_of_regression() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = write_suite(tmp.path(), "s", SUITE);
    let old = tmp.path().join("old");
    run_suite_with(&opts(&suite, &old), &registry()).unwrap();
    // Give one case a measurable time in the reference.
    let timed_case = Results::load(&old).unwrap().runs[0].case_id.clone();
    let base = tmp.path().join("base");
    doctored(&old, &base, |r| {
        for x in r.runs.iter_mut().filter(|x| x.case_id == timed_case) {
            x.total_ms = Some(10.0);
        }
    });
    // Time gated here, so that a slower case is a regression; see
    // `time_is_advisory_by_default_and_nothing_compared_never_passes` for the default.
    let o = CompareOptions {
        time_gate: true,
        ..CompareOptions::default()
    };
    let same_run = tmp.path().join("same");
    copy_dir(&base, &same_run);
    let c = compare_with(&base, &same_run, &o).unwrap();
    assert!(c.ok, "{}", c.markdown);
    assert!(c.markdown.contains("**PASS**"));
    // A new run of the same build passes too (mock times are far below 5 ms, but the
    // reference's 10 ms case is timed: keep it equal).
    let rerun = tmp.path().join("rerun");
    run_suite_with(&opts(&suite, &rerun), &registry()).unwrap();
    let rerun2 = tmp.path().join("rerun2");
    doctored(&rerun, &rerun2, |r| {
        for x in r.runs.iter_mut().filter(|x| x.case_id == timed_case) {
            x.total_ms = Some(11.0);
        }
    });
    let c = compare_with(&base, &rerun2, &o).unwrap();
    assert!(c.ok, "{}", c.markdown);

    let first = |r: &Results| r.runs[0].case_id.clone();
    type Edit = Box<dyn Fn(&mut Results)>;
    let kinds: Vec<(&str, Edit)> = vec![
        (
            "soundness",
            Box::new(|r: &mut Results| r.runs[3].soundness_violations = Some(1)),
        ),
        (
            "soundness",
            Box::new(|r: &mut Results| {
                let p = r
                    .pairs
                    .iter_mut()
                    .find(|p| p.designed == "connected")
                    .unwrap();
                p.verdict = "disconnected".into();
            }),
        ),
        (
            "components",
            Box::new(move |r: &mut Results| {
                let id = first(r);
                for x in r.runs.iter_mut().filter(|x| x.case_id == id) {
                    x.components_found = Some(1);
                }
            }),
        ),
        (
            "completeness",
            Box::new(|r: &mut Results| {
                // The reference had full completeness on every run, the new run less on one.
                r.runs[0].completeness = Some(0.5);
            }),
        ),
        (
            "proofs",
            Box::new(|r: &mut Results| {
                let p = r
                    .pairs
                    .iter_mut()
                    .find(|p| p.verdict == "disconnected")
                    .unwrap();
                p.verdict = "unknown".into();
            }),
        ),
        (
            "time",
            Box::new(move |r: &mut Results| {
                for x in r.runs.iter_mut().filter(|x| x.case_id == timed_case) {
                    x.total_ms = Some(13.0);
                }
            }),
        ),
        (
            "failed",
            Box::new(|r: &mut Results| {
                r.runs[5].status = "error".into();
                r.runs[5].error = "boom".into();
            }),
        ),
    ];
    // For the completeness check the reference needs completeness values.
    let base_c = tmp.path().join("base_c");
    doctored(&base, &base_c, |r| {
        for x in &mut r.runs {
            x.completeness = Some(1.0);
        }
    });
    for (i, (kind, edit)) in kinds.into_iter().enumerate() {
        let reference = if kind == "completeness" {
            &base_c
        } else {
            &base
        };
        let new = tmp.path().join(format!("bad{i}"));
        doctored(reference, &new, edit);
        let c = compare_with(reference, &new, &o).unwrap();
        assert!(!c.ok, "{kind}: {}", c.markdown);
        assert!(
            c.regressions.iter().any(|r| r.check == kind),
            "{kind}: {:?}",
            c.regressions
        );
        assert!(
            c.markdown.contains("**FAIL**") && c.markdown.contains(kind),
            "{}",
            c.markdown
        );
    }
}

#[test]
fn a_real_injected_soundness_bug_is_caught() {
    // A method that cuts between a1 and a2 (same region) claims a false disconnection.
    let tmp = tempfile::tempdir().unwrap();
    let good = write_suite(tmp.path(), "good", "name = \"x\"\n[[scene]]\nfamily = \"mock\"\n[[method]]\nname = \"mock\"\nparams = { cut = \"50\" }\n");
    let bad = write_suite(tmp.path(), "bad", "name = \"x\"\n[[scene]]\nfamily = \"mock\"\n[[method]]\nname = \"mock\"\nparams = { cut = \"15\" }\n");
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    run_suite_with(&opts(&good, &a), &registry()).unwrap();
    run_suite_with(&opts(&bad, &b), &registry()).unwrap();
    let c = compare_with(&a, &b, &CompareOptions::default()).unwrap();
    assert!(!c.ok);
    assert!(
        c.regressions
            .iter()
            .any(|r| r.check == "soundness" && r.new.contains("a1-a2")),
        "{}",
        c.markdown
    );
}

#[test]
fn delta_sweep_runs_in_parallel_and_tables_against_the_theory() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = write_suite(tmp.path(), "d", DELTA);
    let out = tmp.path().join("delta");
    let s = run_suite_with(&opts(&suite, &out), &registry()).unwrap();
    assert_eq!(s.cases_run, 12);
    let meta = read_meta(&out).unwrap();
    if meta.worker_threads > 1 {
        assert_eq!(meta.schedule, "parallel");
        assert!(meta.timing_note.contains("not comparable"));
    }
    let t = table("delta", &out, Format::Markdown).unwrap();
    // kappa = -2 is below every line (-0.4, -0.8, -1.2): proved; -0.5 only below none.
    assert!(t.contains("| -2 | proved | proved | proved |"), "{t}");
    assert!(t.contains("| -1 | proved | proved | no |"), "{t}");
    assert!(t.contains("| -0.5 | proved | no | no |"), "{t}");
    assert!(t.contains("| 0.5 | no | no | no |"), "{t}");
    assert!(
        t.contains("| theory: proved below kappa | -0.4000 | -0.8000 | -1.200 |"),
        "{t}"
    );
    let svg = tmp.path().join("delta.svg");
    cagebench::harness::plot::plot("delta", &out, &svg).unwrap();
    assert!(std::fs::read_to_string(&svg).unwrap().contains("theory"));
}

#[test]
fn failures_are_recorded_and_the_run_goes_on() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = write_suite(
        tmp.path(),
        "f",
        "name = \"f\"\nrepeats = 2\n[[scene]]\nfamily = \"mock\"\n[[method]]\nname = \"mock\"\ngrid = { fail = [\"true\", \"false\"] }\n",
    );
    let out = tmp.path().join("f");
    let s = run_suite_with(&opts(&suite, &out), &registry()).unwrap();
    assert_eq!((s.cases_run, s.cases_failed, s.runs_written), (2, 1, 4));
    let r = Results::load(&out).unwrap();
    let bad: Vec<&RunRow> = r.runs.iter().filter(|x| !x.ok()).collect();
    assert_eq!(bad.len(), 2);
    assert!(bad[0].error.contains("asked to fail"), "{}", bad[0].error);
}

#[test]
fn suite_errors_name_file_field_and_value() {
    let tmp = tempfile::tempdir().unwrap();
    let reg = registry();
    let check = |text: &str| {
        let p = write_suite(tmp.path(), "e", text);
        let s = load_suite(&p).unwrap();
        select_cases(&s, &reg, Some(Shard::parse("1/1").unwrap()), &[])
            .unwrap_err()
            .to_string()
    };
    let e = check("name = \"e\"\n[[scene]]\nfamily = \"nosuch\"\n[[method]]\nname = \"mock\"\n");
    assert!(
        e.contains("e.toml")
            && e.contains("scene[0].family")
            && e.contains("nosuch")
            && e.contains("mock"),
        "{e}"
    );
    let e = check("name = \"e\"\n[[scene]]\nfamily = \"mock\"\ngrid = { W = [\"1\"] }\n[[method]]\nname = \"mock\"\n");
    assert!(e.contains("scene[0].grid.W") && e.contains("kappa"), "{e}");
    let e = check("name = \"e\"\n[[scene]]\nfamily = \"mock\"\n[[method]]\nname = \"other\"\n");
    assert!(e.contains("method[0].name") && e.contains("other"), "{e}");
    let e = check("name = \"e\"\n[[scene]]\nfamily = \"mock\"\n[[method]]\nname = \"mock\"\nparams = { eps = \"1\" }\n");
    assert!(
        e.contains("method[0].params.eps") && e.contains("cut"),
        "{e}"
    );
    // Two entries giving the same case.
    let e = check("name = \"e\"\n[[scene]]\nfamily = \"mock\"\n[[scene]]\nfamily = \"mock\"\n[[method]]\nname = \"mock\"\n");
    assert!(e.contains("same case"), "{e}");
    // Case ids are stable: the same suite expands to the same ids, and an unrelated entry
    // does not change them.
    let p = write_suite(tmp.path(), "ok", SUITE);
    let a = select_cases(
        &load_suite(&p).unwrap(),
        &reg,
        Some(Shard::parse("1/1").unwrap()),
        &[],
    )
    .unwrap()
    .0;
    let p2 = write_suite(
        tmp.path(),
        "ok2",
        &SUITE.replace(
            "name = \"mock-suite\"",
            "name = \"other\"\ndescription = \"x\"",
        ),
    );
    let b = select_cases(
        &load_suite(&p2).unwrap(),
        &reg,
        Some(Shard::parse("1/1").unwrap()),
        &[],
    )
    .unwrap()
    .0;
    assert_eq!(
        a.iter().map(|c| &c.id).collect::<Vec<_>>(),
        b.iter().map(|c| &c.id).collect::<Vec<_>>()
    );
    assert!(
        a[0].id
            .starts_with("mock_R=15__mock_cut=50_eps_frac=0.30__"),
        "{}",
        a[0].id
    );
}

#[test]
fn time_is_advisory_by_default_and_nothing_compared_never_passes() {
    use cagebench::harness::compare::CompareStatus;
    let tmp = tempfile::tempdir().unwrap();
    let suite = write_suite(tmp.path(), "s", SUITE);
    let old = tmp.path().join("old");
    run_suite_with(&opts(&suite, &old), &registry()).unwrap();
    let timed_case = Results::load(&old).unwrap().runs[0].case_id.clone();
    let slow = |ms: f64, dir: &std::path::Path| {
        let id = timed_case.clone();
        doctored(&old, dir, move |r| {
            for x in r.runs.iter_mut().filter(|x| x.case_id == id) {
                x.total_ms = Some(ms);
            }
        });
    };
    let (base, slower) = (tmp.path().join("base"), tmp.path().join("slower"));
    slow(10.0, &base);
    slow(30.0, &slower);
    // Three times slower: advisory by default (listed, passing), a regression when gated.
    let c = compare_with(&base, &slower, &CompareOptions::default()).unwrap();
    assert_eq!(c.status, CompareStatus::Pass, "{}", c.markdown);
    assert!(
        c.advisories.iter().any(|r| r.check == "time"),
        "{}",
        c.markdown
    );
    assert!(c.markdown.contains("advisory"), "{}", c.markdown);
    let gated = CompareOptions {
        time_gate: true,
        ..CompareOptions::default()
    };
    let c = compare_with(&base, &slower, &gated).unwrap();
    assert_eq!(c.status, CompareStatus::Regressed, "{}", c.markdown);

    // A header-only candidate, and a folder of another suite: nothing compared, never PASS.
    let empty = tmp.path().join("empty");
    doctored(&old, &empty, |r| {
        r.runs.clear();
        r.pairs.clear();
        r.components.clear();
    });
    let c = compare_with(&base, &empty, &CompareOptions::default()).unwrap();
    assert!(
        matches!(c.status, CompareStatus::NothingCompared(_)),
        "{}",
        c.markdown
    );
    assert!(!c.ok && !c.markdown.contains("**PASS**"), "{}", c.markdown);
    let other_suite = write_suite(
        tmp.path(),
        "t",
        &SUITE.replace("\"mock-suite\"", "\"other-suite\""),
    );
    let other = tmp.path().join("other");
    run_suite_with(&opts(&other_suite, &other), &registry()).unwrap();
    let c = compare_with(&base, &other, &CompareOptions::default()).unwrap();
    assert!(
        matches!(&c.status, CompareStatus::NothingCompared(w) if w.contains("different suites")),
        "{}",
        c.markdown
    );
    // Tolerances that cannot be judged are refused.
    for bad in [f64::NAN, -1.0, 0.0, f64::INFINITY] {
        let o = CompareOptions {
            time_tolerance: bad,
            ..CompareOptions::default()
        };
        assert!(compare_with(&base, &base, &o).is_err(), "{bad}");
    }
}
