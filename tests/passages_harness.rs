//! The narrow-passage harness (issue 15, part C): the `passages` suite keys, the columns of
//! `passages.csv`, the `passages` table and plot, designed widths in `show --json`, the
//! `passages` command's argument checks.
//! The end-to-end tests at the end run the real bounds (`crate::passages::compute`).

use cagebench::harness::case::expand;
use cagebench::harness::passages::{
    example_passage, holds_designed, load_passages, PassageRow, PASSAGES,
};
use cagebench::harness::rows::{example_run, header_of, write_rows, Results};
use cagebench::harness::suite::{load_suite, parse_suite};
use cagebench::harness::table::{table, Format};
use cagebench::harness::Registry;
use std::path::Path;
use std::process::Command;

fn suite_file() -> String {
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/suites/passages.toml"
    )
    .to_string()
}

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cagebench"))
        .args(args)
        .output()
        .expect("binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn shipped_suite_parses_and_expands() {
    let s = load_suite(Path::new(&suite_file())).unwrap();
    let p = s.passages.as_ref().expect("passages = true");
    assert!(!p.escape);
    assert_eq!((p.max_builds, p.max_witnesses), (6, 8));
    assert_eq!(p.witness_time, 0.5);
    let cases = expand(&s, &Registry::standard()).unwrap();
    // Corridor at 5 kappas and paper R = 4, each with slice at 2 eps, cells and mccarthy.
    assert_eq!(cases.len(), 6 * 4);
    assert!(cases.iter().all(|c| c.passages));
    let kappas: std::collections::BTreeSet<&str> = cases
        .iter()
        .filter_map(|c| c.scene.params.get("kappa").map(String::as_str))
        .collect();
    assert_eq!(kappas.len(), 5);
    let corridor = cases
        .iter()
        .find(|c| c.scene.family.as_deref() == Some("corridor"))
        .unwrap();
    assert_eq!(
        corridor.scene.pairs[0],
        ["left-a".to_string(), "right-a".to_string()]
    );
    let methods: std::collections::BTreeSet<&str> =
        cases.iter().map(|c| c.method.name.as_str()).collect();
    assert_eq!(methods.len(), 3);
}

const SUITE: &str = r#"
name = "t"
passages = true
[[scene]]
family = "corridor"
pairs = ["left-a:right-a"]
[[method]]
name = "slice"
"#;

fn problems(text: &str) -> String {
    match parse_suite(text, "s.toml", Path::new(".")) {
        Ok(_) => String::new(),
        Err(e) => e.to_string(),
    }
}

#[test]
fn suite_keys_are_validated() {
    let s = parse_suite(SUITE, "s.toml", Path::new(".")).unwrap();
    let p = s.passages.unwrap();
    // Defaults: the library's.
    let d = cagebench::passages::PassageOptions::default();
    assert!(p.escape);
    assert_eq!(p.max_builds, d.max_builds);
    assert_eq!(s.scenes[0].pairs.len(), 1);
    // Settings without `passages = true`, bad pairs, bad budgets: file, field and value.
    let e = problems(&SUITE.replace("passages = true", "passages_max_builds = 4"));
    assert!(
        e.contains("s.toml") && e.contains("passages_max_builds") && e.contains("passages = true"),
        "{e}"
    );
    let e = problems(&SUITE.replace("passages = true", "passages = false"));
    assert!(e.contains("scene[0].pairs"), "{e}");
    let e = problems(&SUITE.replace("left-a:right-a", "left-a"));
    assert!(
        e.contains("scene[0].pairs[0]") && e.contains("left-a"),
        "{e}"
    );
    let e = problems(&SUITE.replace(
        "passages = true",
        "passages = true\npassages_max_builds = 0",
    ));
    assert!(e.contains("passages_max_builds") && e.contains('0'), "{e}");
    let e = problems(&SUITE.replace(
        "passages = true",
        "passages = true\npassages_witness_time = -1.0",
    ));
    assert!(e.contains("passages_witness_time"), "{e}");
    // Pairs enter the case id; a suite without them keeps the ids it had.
    let with = expand(&s_of(SUITE), &Registry::standard()).unwrap();
    let without = expand(
        &s_of(&SUITE.replace("pairs = [\"left-a:right-a\"]", "")),
        &Registry::standard(),
    )
    .unwrap();
    assert_ne!(with[0].id, without[0].id);
    let plain = expand(
        &s_of(
            &SUITE
                .replace("pairs = [\"left-a:right-a\"]", "")
                .replace("passages = true", ""),
        ),
        &Registry::standard(),
    )
    .unwrap();
    assert_eq!(plain[0].id, without[0].id);
    assert!(!plain[0].passages && without[0].passages);
}

fn s_of(text: &str) -> cagebench::harness::suite::Suite {
    parse_suite(text, "s.toml", Path::new(".")).unwrap()
}

#[test]
fn csv_columns_are_the_documented_ones() {
    assert_eq!(
        header_of(&example_passage()),
        [
            "case_id",
            "repeat",
            "method",
            "a",
            "b",
            "status",
            "width_lower",
            "width_upper",
            "designed_width",
            "bottleneck_slice",
            "bottleneck_x",
            "bottleneck_y",
            "bottleneck_theta",
            "time_ms"
        ]
    );
}

fn passage(case: &str, repeat: usize, lower: Option<f64>, upper: Option<f64>) -> PassageRow {
    PassageRow {
        case_id: case.into(),
        repeat,
        method: "slice".into(),
        a: "left-a".into(),
        b: "right-a".into(),
        status: "interval".into(),
        width_lower: lower,
        width_upper: upper,
        designed_width: Some(0.52),
        bottleneck_slice: Some(0),
        bottleneck_x: Some(17.0),
        bottleneck_y: Some(6.0),
        bottleneck_theta: Some(0.0),
        time_ms: 12.0,
    }
}

/// A result folder with two slice cases (eps 0.05 and 0.30) and their passages rows.
fn folder(dir: &Path, rows: &[PassageRow]) {
    let mut runs = Vec::new();
    for (i, (id, eps)) in [("c1", "0.05"), ("c2", "0.30")].iter().enumerate() {
        for repeat in 0..2 {
            let mut r = example_run();
            r.case_id = id.to_string();
            r.case_index = i;
            r.repeat = repeat;
            r.scene_spec = "corridor:kappa=1".into();
            r.method = "slice".into();
            r.method_given = format!("eps_frac={eps}");
            r.status = "ok".into();
            runs.push(r);
        }
    }
    Results {
        runs,
        pairs: vec![],
        components: vec![],
    }
    .write(dir)
    .unwrap();
    write_rows(&dir.join(PASSAGES), rows, &header_of(&example_passage())).unwrap();
}

#[test]
fn table_and_plot_from_csv_rows() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let mut bad = passage("c2", 0, Some(0.4), Some(0.5));
    bad.a = "left-b".into();
    let rows = vec![
        passage("c1", 0, Some(0.51), Some(0.53)),
        passage("c1", 1, Some(0.50), Some(0.54)),
        passage("c2", 0, None, Some(0.6)),
        passage("c2", 1, Some(0.45), Some(0.6)),
        bad,
    ];
    folder(dir, &rows);
    assert_eq!(load_passages(dir).unwrap(), rows);
    assert_eq!(holds_designed(&rows[4]), Some(false));
    let md = table("passages", dir, Format::Markdown).unwrap();
    // Over the repeats: smallest lower, largest upper; an unknown lower stays unknown.
    assert!(md.contains("| corridor:kappa=1 | slice eps_frac=0.05 | left-a - right-a | interval | [0.5000, 0.5400] | 0.5200 | yes | 1.038 |"), "{md}");
    assert!(md.contains("[-, 0.6000] | 0.5200 | yes | 1.154 |"), "{md}");
    assert!(
        md.contains("| left-b - right-a | interval | [0.4000, 0.5000] | 0.5200 | NO |"),
        "{md}"
    );
    assert!(md.contains("slice 0 (17.00, 6.000, 0.000 rad)"), "{md}");
    let tex = table("passages", dir, Format::Latex).unwrap();
    assert!(
        tex.contains("left-a - right-a") && tex.contains("\\\\"),
        "{tex}"
    );
    let csv = table("passages", dir, Format::Csv).unwrap();
    assert!(
        csv.lines()
            .any(|l| l.starts_with("scene,method,pair,status")),
        "{csv}"
    );
    let out = dir.join("passages.svg");
    cagebench::harness::plot::plot("passages", dir, &out).unwrap();
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("<svg") && svg.contains("designed"), "{svg}");
    // A folder without passages rows has no such table.
    let empty = tempfile::tempdir().unwrap();
    folder(empty.path(), &[]);
    let e = table("passages", empty.path(), Format::Markdown)
        .unwrap_err()
        .to_string();
    assert!(e.contains("passages = true"), "{e}");
}

#[test]
fn show_json_lists_designed_widths() {
    let (code, out, err) = run(&["show", "corridor:kappa=1", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let w = &v["designed_widths"];
    assert_eq!(w.as_array().unwrap().len(), 1, "{w}");
    assert_eq!(w[0]["a"], "left");
    assert_eq!(w[0]["b"], "right");
    let width = w[0]["width"].as_f64().unwrap();
    assert!(width > 0.52 && width < 0.52 + 1e-5, "{width}");
    assert_eq!(w[0]["polygon_width"].as_f64(), Some(0.5));
    assert!(w[0]["derivation"]
        .as_str()
        .unwrap()
        .contains("(t + kappa)/2 - r"));
    // A blocked corridor states none; an open ring states its way out.
    let (_, out, _) = run(&["show", "corridor:kappa=-0.5", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["designed_widths"], serde_json::json!([]));
    let (_, out, _) = run(&["show", "ring:gap=3", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["designed_widths"][0]["b"], "infinity");
    let (_, text, _) = run(&["show", "corridor:kappa=1"]);
    assert!(text.contains("designed width left - right: 0.52"), "{text}");
}

#[test]
fn passages_command_checks_its_arguments() {
    let (code, _, err) = run(&["passages", "corridor:kappa=1", "--pairs", "left-a:nosuch"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("nosuch") && err.contains("known: left-a, left-b, right-a, right-b"),
        "{err}"
    );
    let (code, _, err) = run(&["passages", "corridor:kappa=1", "--set", "grow=0.1"]);
    assert_eq!(code, 2);
    assert!(err.contains("grow"), "{err}");
    let (code, _, err) = run(&[
        "passages",
        "corridor:kappa=1",
        "--method",
        "cells",
        "--bisection",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--bisection"), "{err}");
}

// ---- End to end: these need crate::passages::compute (enable at the merge). ----

/// Issue 15's first "must show": on the corridor at 5 passage widths, every method's interval
/// holds the designed width. The slice method's upper bound at eps 0.05 r exceeds it by at
/// most the core's shrink (about 0.05 r, a property of the method: the core is thinner than
/// the object by that much over its whole slice), so it is within 5 % once the width is at
/// least r (kappa = 2 here).
#[test]
fn corridor_intervals_hold_the_designed_width() {
    use cagebench::passages::{PairStatus, PassageOptions};
    for kappa in ["0.25", "0.5", "1", "1.5", "2"] {
        let scene = cagebench::families::load_scene(&format!("corridor:kappa={kappa}")).unwrap();
        let designed = scene.designed_widths[0].width;
        for (method, params) in [
            ("slice", vec![("eps_frac", "0.05")]),
            ("cells", vec![("min_cell", "0.1")]),
            ("mccarthy", vec![("samples", "1500")]),
        ] {
            let opts = PassageOptions {
                method: method.into(),
                params: params
                    .iter()
                    .map(|(k, v)| (k.to_string(), v.to_string()))
                    .collect(),
                pairs: Some(vec![["left-a".into(), "right-a".into()]]),
                max_builds: 5,
                max_witnesses: 5,
                witness_time: 0.5,
                ..Default::default()
            };
            let r = cagebench::harness::passages::compute(&scene, &opts).unwrap();
            let p = &r.pairs[0];
            assert_eq!(p.status, PairStatus::Interval, "{kappa} {method}");
            assert_eq!(p.designed_width, Some(designed));
            let (lo, up) = (p.width_lower.unwrap_or(0.0), p.width_upper.unwrap());
            assert!(
                lo <= designed && designed <= up,
                "{kappa} {method}: [{lo}, {up}] vs {designed}"
            );
            if method == "slice" {
                let shrink = match r.params.get("shrink") {
                    Some(cagebench::method::ParamValue::Float(x)) => *x,
                    other => panic!("shrink: {other:?}"),
                };
                assert!(
                    up <= designed + shrink + 1e-6,
                    "{kappa}: upper {up} vs designed {designed} + shrink {shrink}"
                );
                if designed >= 1.0 {
                    assert!(up <= 1.05 * designed, "{kappa}: upper {up} vs {designed}");
                }
            }
        }
    }
}

/// The shipped suite end to end: passages.csv filled, every designed width held, resume
/// after an interruption keeps no duplicate row, the table and the plot render.
#[test]
fn shipped_suite_end_to_end_with_resume() {
    use cagebench::harness::case::Shard;
    use cagebench::harness::run::{run_suite, ProgressMode, RunOptions};
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("passages");
    let mut o = RunOptions::new(suite_file(), &out);
    o.progress = ProgressMode::Quiet;
    o.shard = Some(Shard::parse("1/1").unwrap());
    o.max_cases = Some(3);
    let first = run_suite(&o).unwrap();
    assert_eq!(first.cases_failed, 0, "{first:?}");
    // Three more cases after the interruption (the whole suite is `scripts/paper-tables.sh`'s).
    o.max_cases = Some(3);
    o.resume = true;
    let s = run_suite(&o).unwrap();
    assert_eq!(s.cases_failed, 0, "{s:?}");
    assert_eq!(s.cases_skipped, 3);
    let rows = load_passages(&out).unwrap();
    let mut seen = std::collections::BTreeSet::new();
    for r in &rows {
        assert!(
            seen.insert((r.case_id.clone(), r.repeat, r.a.clone(), r.b.clone())),
            "{r:?}"
        );
        assert_ne!(holds_designed(r), Some(false), "{r:?}");
    }
    // Six corridor cases, one pair each.
    assert_eq!(rows.len(), 6, "{rows:?}");
    table("passages", &out, Format::Markdown).unwrap();
    cagebench::harness::plot::plot("passages", &out, &out.join("p.svg")).unwrap();
}

/// Issue 15's last "must show": an interval for every probe pair and every way out of
/// paper:R=4 and an SVG of the narrowest bottleneck.
#[test]
fn paper_json_has_every_pair_and_way_out_and_an_svg() {
    let tmp = tempfile::tempdir().unwrap();
    let svg = tmp.path().join("b.svg");
    let (code, out, err) = run(&[
        "passages",
        "paper:R=4",
        "--escape",
        "--json",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let pairs = v["pairs"].as_array().unwrap();
    // 8 probes: 28 pairs and 8 ways out.
    assert_eq!(pairs.len(), 28 + 8);
    assert!(pairs.iter().all(|p| p["status"] != "collision"));
    assert!(std::fs::read_to_string(&svg)
        .unwrap()
        .contains("narrowest passage"));
}

/// A grown build cannot be scored against the truth (its witnesses are for the object as
/// given) and passages grow the object themselves: `grow` is refused there, in suites and on
/// the command line; `witness --clearance` finds a path below the corridor's width and none
/// above it.
#[test]
fn grow_is_refused_where_it_would_misreport_and_witness_takes_a_clearance() {
    let grown = SUITE.replace(
        "name = \"slice\"",
        "name = \"slice\"\nparams = { grow = \"0.2\" }",
    );
    let s = parse_suite(&grown, "s.toml", Path::new(".")).unwrap();
    let e = expand(&s, &Registry::standard()).unwrap_err().to_string();
    assert!(
        e.contains("s.toml") && e.contains("grow") && e.contains("0.2"),
        "{e}"
    );
    let truth = "name = \"t\"\ntruth = true\n[[scene]]\nfamily = \"corridor\"\n[[method]]\nname = \"cells\"\nparams = { grow = \"0.1\" }\n";
    let s = parse_suite(truth, "t.toml", Path::new(".")).unwrap();
    let e = expand(&s, &Registry::standard()).unwrap_err().to_string();
    assert!(e.contains("t.toml") && e.contains("truth = true"), "{e}");
    // grow = 0 is the object as given: accepted.
    let zero = truth.replace("0.1", "0");
    let s = parse_suite(&zero, "t.toml", Path::new(".")).unwrap();
    assert!(expand(&s, &Registry::standard()).is_ok());
    let (code, _, err) = run(&["solve", "corridor:kappa=1", "--set", "grow=0.3", "--truth"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--truth") && err.contains("grow=0.3"), "{err}");
    // The corridor's ball-model width at kappa = 1 is 0.52.
    let w = |c: &str| {
        run(&[
            "witness",
            "corridor:kappa=1",
            "--from",
            "6,6,0",
            "--to",
            "28,6,0",
            "--geometry",
            "ball",
            "--max-time",
            "2",
            "--clearance",
            c,
            "--json",
        ])
    };
    let (code, out, err) = w("0.5");
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["checked"], true, "{out}");
    let (_, out, _) = w("0.53");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["checked"], false, "{out}");
    let (code, _, err) = w("-1");
    assert_eq!(code, 2);
    assert!(err.contains("--clearance"), "{err}");
}
