//! OMPL benchmark log export: a real harness run (the smoke suite) written as a log and parsed
//! back by the grammar of OMPL's `doc/markdown/benchmark.md`.

use cagebench::harness::case::Shard;
use cagebench::harness::rows::Results;
use cagebench::harness::run::{run_suite, ProgressMode, RunOptions};
use cagebench::interop::ompl_log::{export_log, RUN_PROPERTIES, STATUS_NAMES};

struct Planner {
    name: String,
    properties: Vec<(String, String)>,
    runs: Vec<Vec<String>>,
}

struct Log {
    experiment: String,
    runs_per_planner: Option<usize>,
    enums: Vec<Vec<String>>,
    planners: Vec<Planner>,
}

/// `int SUFFIX` on one line.
fn count(line: &str, suffix: &str) -> usize {
    let n = line
        .strip_suffix(suffix)
        .unwrap_or_else(|| panic!("`{line}` should end with `{suffix}`"));
    n.parse()
        .unwrap_or_else(|_| panic!("`{n}` in `{line}` is not an int"))
}

fn float(line: &str, suffix: &str) -> f64 {
    let n = line
        .strip_suffix(suffix)
        .unwrap_or_else(|| panic!("`{line}` should end with `{suffix}`"));
    n.parse().unwrap()
}

fn multi_line<'a>(l: &mut impl Iterator<Item = &'a str>) {
    assert_eq!(l.next(), Some("<<<|"));
    let body: Vec<&str> = l.by_ref().take_while(|line| *line != "|>>>").collect();
    assert!(
        !body.is_empty(),
        "a multi-line string holds at least one string"
    );
}

/// The documented grammar: preamble, then planners_data (no progress properties here).
fn parse(text: &str) -> Log {
    let mut lines = text.lines().peekable();
    let l = &mut lines;
    let first = l.next().unwrap();
    assert!(first.starts_with("cagebench version "), "{first}");
    let experiment = l
        .next()
        .unwrap()
        .strip_prefix("Experiment ")
        .unwrap()
        .to_string();
    assert!(l.next().unwrap().starts_with("Running on "));
    assert!(l.next().unwrap().starts_with("Starting at "));
    multi_line(l); // setup
    if l.peek() == Some(&"<<<|") {
        multi_line(l); // cpuinfo
    }
    count(l.next().unwrap(), " is the random seed");
    assert!(float(l.next().unwrap(), " seconds per run") >= 0.0);
    assert!(float(l.next().unwrap(), " MB per run") >= 0.0);
    let mut runs_per_planner = None;
    if l.peek().unwrap().ends_with(" runs per planner") {
        runs_per_planner = Some(count(l.next().unwrap(), " runs per planner"));
    }
    assert!(float(l.next().unwrap(), " seconds spent to collect the data") > 0.0);
    let mut enums = Vec::new();
    if l.peek().unwrap().ends_with(" enum type") {
        let n = count(l.next().unwrap(), " enum type");
        for _ in 0..n {
            enums.push(l.next().unwrap().split('|').map(str::to_string).collect());
        }
    }
    let np = count(l.next().unwrap(), " planners");
    let mut planners = Vec::new();
    for _ in 0..np {
        let name = l.next().unwrap().to_string();
        let nc = count(l.next().unwrap(), " common properties");
        for _ in 0..nc {
            assert!(l.next().unwrap().contains(" = "));
        }
        let nprop = count(l.next().unwrap(), " properties for each run");
        let properties: Vec<(String, String)> = (0..nprop)
            .map(|_| {
                let (n, t) = l.next().unwrap().rsplit_once(' ').unwrap();
                (n.to_string(), t.to_string())
            })
            .collect();
        let nr = count(l.next().unwrap(), " runs");
        let runs = (0..nr)
            .map(|_| {
                let line = l.next().unwrap();
                // run_measurement ::= data "; " | data "; " run_measurement
                let body = line
                    .strip_suffix("; ")
                    .unwrap_or_else(|| panic!("`{line}`"));
                body.split("; ").map(str::to_string).collect()
            })
            .collect();
        assert_eq!(l.next(), Some("."));
        planners.push(Planner {
            name,
            properties,
            runs,
        });
    }
    assert_eq!(l.next(), None, "nothing after the last planner");
    Log {
        experiment,
        runs_per_planner,
        enums,
        planners,
    }
}

#[test]
fn smoke_results_as_ompl_log() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("smoke");
    let suite = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/suites/smoke.toml");
    let mut o = RunOptions::new(suite, &out);
    o.progress = ProgressMode::Quiet;
    o.shard = Some(Shard::parse("1/1").unwrap());
    let s = run_suite(&o).unwrap();
    assert_eq!(s.cases_failed, 0, "{s:?}");
    let results = Results::load(&out).unwrap();

    let text = export_log(&out).unwrap();
    if let Ok(path) = std::env::var("CAGEBENCH_LOG_OUT") {
        std::fs::write(path, &text).unwrap(); // to look at the log by hand
    }
    let log = parse(&text);
    assert_eq!(log.experiment, "smoke");
    // The smoke suite: one method with one parameter set, 3 cases x 2 repeats.
    assert_eq!(log.planners.len(), 1);
    assert_eq!(log.planners[0].name, "slice eps_frac=0.30");
    assert_eq!(log.runs_per_planner, Some(6));
    assert_eq!(log.enums.len(), 1);
    assert_eq!(log.enums[0][0], "status");
    assert_eq!(&log.enums[0][1..], &STATUS_NAMES[..]);
    let p = &log.planners[0];
    assert_eq!(p.runs.len(), results.runs.len());
    assert_eq!(p.properties.len(), RUN_PROPERTIES.len());
    for (want, got) in RUN_PROPERTIES.iter().zip(&p.properties) {
        assert_eq!((want.0, want.1), (got.0.as_str(), got.1.as_str()));
    }
    let col = |name: &str| p.properties.iter().position(|x| x.0 == name).unwrap();
    let (status, certified, slices) = (col("status"), col("certified"), col("slices"));
    let (time, comps, viol) = (
        col("time"),
        col("components_found"),
        col("soundness_violations"),
    );
    let (case, repeat) = (col("case_id"), col("repeat"));
    for run in &p.runs {
        assert_eq!(run.len(), RUN_PROPERTIES.len(), "{run:?}");
        let row = results
            .runs
            .iter()
            .find(|r| r.case_index.to_string() == run[case] && r.repeat.to_string() == run[repeat])
            .unwrap();
        let cert = row.pairs_disconnected.unwrap() > 0 || row.probes_caged.unwrap() > 0;
        assert_eq!(run[certified], if cert { "1" } else { "0" });
        let st: usize = run[status].parse().unwrap();
        assert_eq!(
            STATUS_NAMES[st],
            if cert { "Infeasible" } else { "Unknown status" }
        );
        assert!(run[slices].parse::<usize>().unwrap() > 0);
        assert_eq!(run[comps], row.components_found.unwrap().to_string());
        assert_eq!(run[viol], "0");
        let t: f64 = run[time].parse().unwrap();
        assert!((t - row.total_ms.unwrap() / 1e3).abs() <= 1e-12 * t.max(1.0));
        assert_eq!(run[col("solved")], if cert { "1" } else { "0" });
        assert_eq!(run[col("scene")], row.scene_spec);
    }
    // The smoke suite's ring is caged: some run is certified, and the open corridor is not.
    assert!(p.runs.iter().any(|r| r[certified] == "1"));

    // OMPL's ompl_benchmark_statistics.py rules, reimplemented in Python (SQLite), load it.
    sqlite_load(&text, results.runs.len());
}

/// Loads the log with `tests/fixtures/ompl_log_sqlite.py` (the column rules of OMPL's
/// `scripts/ompl_benchmark_statistics.py`, written for cagebench) and checks one row per run.
/// Skips, saying so, without python3.
fn sqlite_load(text: &str, runs: usize) {
    let tmp = tempfile::tempdir().unwrap();
    let log = tmp.path().join("smoke.log");
    std::fs::write(&log, text).unwrap();
    let db = tmp.path().join("smoke.db");
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/ompl_log_sqlite.py"
    );
    let out = match std::process::Command::new("python3")
        .arg(script)
        .arg(&db)
        .arg(&log)
        .output()
    {
        Ok(o) => o,
        Err(e) => {
            eprintln!("SKIPPED the SQLite load: cannot run python3 ({e})");
            return;
        }
    };
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "loader failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(v["runs"].as_u64().unwrap() as usize, runs, "{v}");
    assert_eq!(v["planners"], 1, "{v}");
    assert_eq!(v["experiments"], 1, "{v}");
    assert_eq!(
        v["distinct_case_repeat"].as_u64().unwrap() as usize,
        runs,
        "{v}"
    );
    assert_eq!(v["null_time"], 0, "{v}");
    assert!(
        v["settings"]
            .as_str()
            .unwrap()
            .contains("eps_frac REAL = 0.30"),
        "{v}"
    );
    assert!(v["solved"].as_u64().unwrap() > 0, "{v}");
    assert!(v["views"].as_u64().unwrap() > 0, "{v}");
}
