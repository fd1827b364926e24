//! A harness result folder as an OMPL benchmark log, the text format that OMPL's
//! `ompl_benchmark_statistics.py` turns into the SQLite database Planner Arena shows (grammar in
//! OMPL's `doc/markdown/benchmark.md`, section "The benchmark logfile format").
//!
//! One "planner" per method and parameter set as given in the suite (the run row's
//! [`RunRow::method_label`], e.g. `slice eps_frac=0.30`); one run per row of `runs.csv`, over all
//! scenes of the suite (the `case_id` and `scene` properties tell them apart; the setup block
//! also lists each case's scene). Per-run properties, in this order: see [`RUN_PROPERTIES`].
//!
//! # What `ompl_benchmark_statistics.py` needs (OMPL `scripts/`)
//!
//! `readBenchmarkLog` adds one column to its `runs` table per property, by
//! `ALTER TABLE runs ADD <name> <type>` with the name and type pasted into the SQL unquoted
//! (the name's words joined by `_`), and inserts the values split at `"; "`, empty, `nan` and
//! `inf` becoming NULL. So a property name must be a plain identifier that is no SQL keyword
//! (a property once named `case` stopped the script with a syntax error; it is `case_id` now,
//! and [`SQL_KEYWORDS`] guards the rest), a type one word, and no value may hold `"; "` or a
//! line break. Its views (`computeViews`) read the columns `solved` and `time`; its plots take
//! only BOOLEAN, ENUM, INTEGER and REAL columns (the `scene` text column is skipped there).
//! The planner's common properties become its `settings` text: here the method parameters
//! that are the same in all of the planner's runs, as `name TYPE = value` lines like OMPL's
//! own planner parameters.
//!
//! # Values
//!
//! - `status` uses OMPL's `ompl::base::PlannerStatus` values ([`STATUS_NAMES`], in OMPL's
//!   order): a run that proved some probe pair disconnected or some probe caged is
//!   `Infeasible`; a run that showed a checked path for a pair (ground-truth planners) and
//!   certified nothing is `Exact solution`; a run that failed is `Abort`; any other run is
//!   `Unknown status` (it proved nothing).
//! - `solved`: the run answered, with a certificate (`Infeasible`) or a checked witness
//!   (`Exact solution`); `certified` tells the two apart.
//! - `time`: the run's total time in seconds (preparation, build, queries, volumes).
//! - memory: the harness does not measure it, so there is no `memory` property (a column of
//!   zeros would read as measured); the limits are 0 (none).
use crate::error::{Error, Result};
use crate::harness::rows::{decode_params, read_meta, Meta, PairRow, Results, RunRow};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// OMPL's `PlannerStatus::StatusType` names, index = value written in the log.
pub const STATUS_NAMES: [&str; 10] = [
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Abort",
    "Infeasible",
];
const UNKNOWN: usize = 0;
const EXACT: usize = 6;
const ABORT: usize = 8;
const INFEASIBLE: usize = 9;

/// The per-run properties written for every planner: `(name, type)`.
pub const RUN_PROPERTIES: [(&str, &str); 13] = [
    ("time", "REAL"),
    ("status", "ENUM"),
    ("solved", "BOOLEAN"),
    ("certified", "BOOLEAN"),
    ("slices", "INTEGER"),
    ("components_found", "INTEGER"),
    ("eps", "REAL"),
    ("soundness_violations", "INTEGER"),
    ("pairs_disconnected", "INTEGER"),
    ("probes_caged", "INTEGER"),
    ("case_id", "INTEGER"),
    ("repeat", "INTEGER"),
    ("scene", "VARCHAR(512)"),
];

/// SQLite's keywords (sqlite.org, "SQL As Understood By SQLite": keywords), upper case. A
/// property name the log writes must be none of them (module doc).
pub const SQL_KEYWORDS: [&str; 147] = [
    "ABORT",
    "ACTION",
    "ADD",
    "AFTER",
    "ALL",
    "ALTER",
    "ALWAYS",
    "ANALYZE",
    "AND",
    "AS",
    "ASC",
    "ATTACH",
    "AUTOINCREMENT",
    "BEFORE",
    "BEGIN",
    "BETWEEN",
    "BY",
    "CASCADE",
    "CASE",
    "CAST",
    "CHECK",
    "COLLATE",
    "COLUMN",
    "COMMIT",
    "CONFLICT",
    "CONSTRAINT",
    "CREATE",
    "CROSS",
    "CURRENT",
    "CURRENT_DATE",
    "CURRENT_TIME",
    "CURRENT_TIMESTAMP",
    "DATABASE",
    "DEFAULT",
    "DEFERRABLE",
    "DEFERRED",
    "DELETE",
    "DESC",
    "DETACH",
    "DISTINCT",
    "DO",
    "DROP",
    "EACH",
    "ELSE",
    "END",
    "ESCAPE",
    "EXCEPT",
    "EXCLUDE",
    "EXCLUSIVE",
    "EXISTS",
    "EXPLAIN",
    "FAIL",
    "FILTER",
    "FIRST",
    "FOLLOWING",
    "FOR",
    "FOREIGN",
    "FROM",
    "FULL",
    "GENERATED",
    "GLOB",
    "GROUP",
    "GROUPS",
    "HAVING",
    "IF",
    "IGNORE",
    "IMMEDIATE",
    "IN",
    "INDEX",
    "INDEXED",
    "INITIALLY",
    "INNER",
    "INSERT",
    "INSTEAD",
    "INTERSECT",
    "INTO",
    "IS",
    "ISNULL",
    "JOIN",
    "KEY",
    "LAST",
    "LEFT",
    "LIKE",
    "LIMIT",
    "MATCH",
    "MATERIALIZED",
    "NATURAL",
    "NO",
    "NOT",
    "NOTHING",
    "NOTNULL",
    "NULL",
    "NULLS",
    "OF",
    "OFFSET",
    "ON",
    "OR",
    "ORDER",
    "OTHERS",
    "OUTER",
    "OVER",
    "PARTITION",
    "PLAN",
    "PRAGMA",
    "PRECEDING",
    "PRIMARY",
    "QUERY",
    "RAISE",
    "RANGE",
    "RECURSIVE",
    "REFERENCES",
    "REGEXP",
    "REINDEX",
    "RELEASE",
    "RENAME",
    "REPLACE",
    "RESTRICT",
    "RETURNING",
    "RIGHT",
    "ROLLBACK",
    "ROW",
    "ROWS",
    "SAVEPOINT",
    "SELECT",
    "SET",
    "TABLE",
    "TEMP",
    "TEMPORARY",
    "THEN",
    "TIES",
    "TO",
    "TRANSACTION",
    "TRIGGER",
    "UNBOUNDED",
    "UNION",
    "UNIQUE",
    "UPDATE",
    "USING",
    "VACUUM",
    "VALUES",
    "VIEW",
    "VIRTUAL",
    "WHEN",
    "WHERE",
    "WINDOW",
    "WITH",
    "WITHOUT",
];

/// Whether `name` can be a column name in the script's unquoted SQL: an identifier
/// (`[A-Za-z_][A-Za-z0-9_]*`) that is no SQL keyword.
pub fn is_plain_column_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !SQL_KEYWORDS.contains(&name.to_ascii_uppercase().as_str())
}

/// The OMPL status of a run (index into [`STATUS_NAMES`]) and whether it is certified.
fn status_of(run: &RunRow, pairs: &[&PairRow]) -> (usize, bool) {
    if !run.ok() {
        return (ABORT, false);
    }
    let certified = run.pairs_disconnected.unwrap_or(0) > 0 || run.probes_caged.unwrap_or(0) > 0;
    if certified {
        (INFEASIBLE, true)
    } else if pairs.iter().any(|p| p.verdict == "connected") {
        (EXACT, false)
    } else {
        (UNKNOWN, false)
    }
}

fn opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

fn bool01(b: bool) -> &'static str {
    if b {
        "1"
    } else {
        "0"
    }
}

/// The number of slices: the method's `slices` count, else its resolved `slices` parameter.
fn slices_of(run: &RunRow) -> Option<i64> {
    serde_json::from_str::<serde_json::Value>(&run.stats)
        .ok()
        .and_then(|v| v.get("slices").and_then(|s| s.as_i64()))
        .or_else(|| run.method_param("slices").and_then(|s| s.parse().ok()))
}

/// A value in a run line: no `"; "` separator and no line break inside.
fn run_value(s: &str) -> String {
    s.replace(['\n', '\r'], " ").replace(';', ",")
}

/// One run's values, in [`RUN_PROPERTIES`] order.
fn run_values(run: &RunRow, pairs: &[&PairRow]) -> Vec<String> {
    let (status, certified) = status_of(run, pairs);
    vec![
        opt(run.total_ms.map(|ms| ms / 1e3)),
        status.to_string(),
        bool01(status == EXACT || status == INFEASIBLE).to_string(),
        bool01(certified).to_string(),
        opt(slices_of(run)),
        opt(run.components_found),
        opt(run.method_param("eps").and_then(|s| s.parse::<f64>().ok())),
        opt(run.soundness_violations),
        opt(run.pairs_disconnected),
        opt(run.probes_caged),
        run.case_index.to_string(),
        run.repeat.to_string(),
        run_value(&run.scene_spec),
    ]
}

/// The planner's common properties: the method parameters (given, else resolved; `seed`
/// left out) whose value is the same in every run, as `name TYPE = value` lines (TYPE `REAL`
/// for numbers, `BOOLEAN` for true/false, else `STRING`).
fn common_properties(runs: &[&RunRow]) -> Vec<String> {
    let all: Vec<BTreeMap<String, String>> = runs
        .iter()
        .map(|r| {
            let mut m = decode_params(&r.method_params);
            for (k, v) in decode_params(&r.method_given) {
                m.insert(k, v);
            }
            m.remove("seed");
            m
        })
        .collect();
    let Some(first) = all.first() else {
        return vec![];
    };
    first
        .iter()
        .filter(|(k, v)| all.iter().all(|m| m.get(*k) == Some(v)))
        .map(|(k, v)| {
            let ty = if v.parse::<f64>().is_ok() {
                "REAL"
            } else if v == "true" || v == "false" {
                "BOOLEAN"
            } else {
                "STRING"
            };
            let name: String = k
                .chars()
                .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                .collect();
            format!("{name} {ty} = {}", block_line(v))
        })
        .collect()
}

/// A line of a multi-line string block: never the closing marker, never a line break.
fn block_line(s: &str) -> String {
    let s = s.replace(['\n', '\r'], " ");
    if s.trim() == "|>>>" {
        format!(" {s}")
    } else {
        s
    }
}

/// A single-line field (host, name): no line breaks.
fn one_line(s: &str) -> String {
    let s = s.replace(['\n', '\r'], " ");
    if s.trim().is_empty() {
        "unknown".to_string()
    } else {
        s
    }
}

/// Writes the OMPL benchmark log of a harness result folder (`runs.csv`, `pairs.csv`,
/// `meta.json`, as written by [`crate::harness::run`]).
pub fn export_log(result_dir: &Path) -> Result<String> {
    let results = Results::load(result_dir)?;
    let meta = read_meta(result_dir)?;
    log_text(&results, &meta).map_err(|e| {
        Error::Other(format!(
            "{}: cannot write the OMPL log: {e}",
            result_dir.display()
        ))
    })
}

fn log_text(results: &Results, meta: &Meta) -> std::result::Result<String, std::fmt::Error> {
    let mut pairs_of: BTreeMap<(&str, usize), Vec<&PairRow>> = BTreeMap::new();
    for p in &results.pairs {
        pairs_of
            .entry((p.case_id.as_str(), p.repeat))
            .or_default()
            .push(p);
    }
    // Planners in order of first appearance; runs in case and repeat order.
    let mut planners: Vec<(String, Vec<&RunRow>)> = Vec::new();
    let mut runs: Vec<&RunRow> = results.runs.iter().collect();
    runs.sort_by_key(|r| (r.case_index, r.repeat));
    for r in runs {
        let label = r.method_label();
        match planners.iter_mut().find(|(l, _)| *l == label) {
            Some((_, v)) => v.push(r),
            None => planners.push((label, vec![r])),
        }
    }
    let total_s: f64 = results.runs.iter().filter_map(|r| r.total_ms).sum::<f64>() / 1e3;
    let mut s = String::new();
    writeln!(s, "cagebench version {}", one_line(&meta.cagebench_version))?;
    writeln!(s, "Experiment {}", one_line(&meta.suite_name))?;
    writeln!(s, "Running on {}", one_line(&meta.host))?;
    writeln!(s, "Starting at {}", one_line(&meta.start_time))?;
    writeln!(s, "<<<|")?;
    for line in [
        format!(
            "cagebench harness suite {} ({})",
            meta.suite_name, meta.suite_file
        ),
        format!(
            "suite hash {}, git commit {}",
            meta.suite_hash, meta.git_commit
        ),
        format!("schedule {}: {}", meta.schedule, meta.timing_note),
        "time = total time of a run in seconds; memory is not measured (no memory property)".into(),
        "solved = answered with a certificate (status Infeasible) or a checked witness (Exact solution)".into(),
        "status Infeasible = certified: some probe pair disconnected or some probe caged".into(),
        "each case derives its own seed; the random seed below is not used".into(),
    ] {
        writeln!(s, "{}", block_line(&line))?;
    }
    let mut cases: BTreeMap<usize, &str> = BTreeMap::new();
    for r in &results.runs {
        cases.insert(r.case_index, &r.scene_spec);
    }
    for (i, spec) in cases {
        writeln!(s, "{}", block_line(&format!("case {i}: {spec}")))?;
    }
    writeln!(s, "|>>>")?;
    writeln!(s, "<<<|")?;
    writeln!(s, "{}", block_line(&meta.cpu))?;
    writeln!(s, "|>>>")?;
    writeln!(s, "0 is the random seed")?;
    writeln!(s, "0 seconds per run")?;
    writeln!(s, "0 MB per run")?;
    // Always written (older `ompl_benchmark_statistics.py` reads it by position): the common
    // run count, or the largest when planners differ (each planner block gives its own count).
    let runs_per_planner = planners.iter().map(|(_, r)| r.len()).max().unwrap_or(0);
    writeln!(s, "{runs_per_planner} runs per planner")?;
    writeln!(s, "{total_s} seconds spent to collect the data")?;
    writeln!(s, "1 enum type")?;
    writeln!(s, "status|{}", STATUS_NAMES.join("|"))?;
    writeln!(s, "{} planners", planners.len())?;
    for (label, runs) in &planners {
        writeln!(s, "{}", one_line(label))?;
        let common = common_properties(runs);
        writeln!(s, "{} common properties", common.len())?;
        for c in &common {
            writeln!(s, "{c}")?;
        }
        writeln!(s, "{} properties for each run", RUN_PROPERTIES.len())?;
        for (name, ty) in RUN_PROPERTIES {
            writeln!(s, "{name} {ty}")?;
        }
        writeln!(s, "{} runs", runs.len())?;
        for r in runs {
            let pairs = pairs_of
                .get(&(r.case_id.as_str(), r.repeat))
                .map(|v| v.as_slice())
                .unwrap_or(&[]);
            for v in run_values(r, pairs) {
                write!(s, "{v}; ")?;
            }
            writeln!(s)?;
        }
        writeln!(s, ".")?;
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::rows::{example_pair, example_run};

    fn meta() -> Meta {
        serde_json::from_value(serde_json::json!({
            "cagebench_version": "0.1.0", "git_commit": "abc", "host": "h", "cpu": "c",
            "worker_threads": 1, "build_threads": 1, "schedule": "sequential",
            "timing_note": "n", "start_time": "2026-01-01T00:00:00Z", "suite_name": "s",
            "suite_file": "s.toml", "suite_hash": "0", "repeats": 1, "truth": false,
            "cases_total": 4, "shard": ""
        }))
        .unwrap()
    }

    fn run(case: usize, given: &str) -> RunRow {
        let mut r = example_run();
        r.case_id = format!("c{case}");
        r.case_index = case;
        r.method = "slice".into();
        r.method_given = given.into();
        r.method_params = "eps=0.25;slices=7".into();
        r.status = "ok".into();
        r.build_ms = Some(1500.0);
        r.total_ms = Some(2000.0);
        r.components_found = Some(2);
        r.pairs_disconnected = Some(0);
        r.probes_caged = Some(0);
        r
    }

    /// The value lines of each planner block: (name, rows of values).
    fn blocks(text: &str) -> Vec<(String, Vec<Vec<String>>)> {
        let lines: Vec<&str> = text.lines().collect();
        let mut out = Vec::new();
        let mut i = lines.iter().position(|l| l.ends_with(" planners")).unwrap() + 1;
        while i < lines.len() {
            let name = lines[i].to_string();
            let nc: usize = lines[i + 1].split(' ').next().unwrap().parse().unwrap();
            i += nc;
            let np: usize = lines[i + 2].split(' ').next().unwrap().parse().unwrap();
            let nr_line = i + 3 + np;
            let nr: usize = lines[nr_line].split(' ').next().unwrap().parse().unwrap();
            let rows = lines[nr_line + 1..nr_line + 1 + nr]
                .iter()
                .map(|l| {
                    l.strip_suffix("; ")
                        .unwrap()
                        .split("; ")
                        .map(str::to_string)
                        .collect()
                })
                .collect();
            assert_eq!(lines[nr_line + 1 + nr], ".");
            out.push((name, rows));
            i = nr_line + 2 + nr;
        }
        out
    }

    #[test]
    fn statuses_planners_and_empty_values() {
        let mut failed = run(0, "eps_frac=0.3");
        failed.status = "error".into();
        failed.build_ms = None;
        failed.total_ms = None;
        failed.components_found = None;
        failed.pairs_disconnected = None;
        failed.probes_caged = None;
        failed.stats = String::new();
        let unknown = run(1, "eps_frac=0.3");
        let mut caged = run(2, "eps_frac=0.3");
        caged.probes_caged = Some(1);
        let mut path = run(3, "eps_frac=0.5;seed=9");
        path.case_id = "c3".into();
        let mut pair = example_pair();
        pair.case_id = "c3".into();
        pair.verdict = "connected".into();
        let results = Results {
            runs: vec![caged, failed, path, unknown],
            pairs: vec![pair],
            components: vec![],
        };
        let text = log_text(&results, &meta()).unwrap();
        let b = blocks(&text);
        assert_eq!(b.len(), 2);
        assert!(text.contains("\n2 planners\n") && text.contains("\n3 runs per planner\n"));
        assert_eq!(b[0].0, "slice eps_frac=0.3");
        assert_eq!(
            b[1].0, "slice eps_frac=0.5",
            "seed is not part of the planner"
        );
        let col = |n: &str| RUN_PROPERTIES.iter().position(|p| p.0 == n).unwrap();
        let (st, solved, cert) = (col("status"), col("solved"), col("certified"));
        let name = |row: &Vec<String>| STATUS_NAMES[row[st].parse::<usize>().unwrap()];
        // Runs in case order: failed (0), unknown (1), caged (2).
        let rows = &b[0].1;
        assert_eq!(rows.len(), 3);
        assert_eq!(name(&rows[0]), "Abort");
        assert_eq!(rows[0][col("time")], "");
        assert_eq!(rows[0][col("components_found")], "");
        assert_eq!(
            rows[0][col("slices")],
            "7",
            "falls back to the resolved parameter"
        );
        assert_eq!(name(&rows[1]), "Unknown status");
        assert_eq!(
            (rows[1][solved].as_str(), rows[1][cert].as_str()),
            ("0", "0")
        );
        assert_eq!(rows[1][col("time")], "2");
        assert_eq!(rows[1][col("eps")], "0.25");
        assert_eq!(name(&rows[2]), "Infeasible");
        assert_eq!(
            (rows[2][solved].as_str(), rows[2][cert].as_str()),
            ("1", "1"),
            "a certificate answers the run"
        );
        let rows = &b[1].1;
        assert_eq!(name(&rows[0]), "Exact solution");
        assert_eq!(
            (rows[0][solved].as_str(), rows[0][cert].as_str()),
            ("1", "0")
        );
        for rows in b.iter().map(|x| &x.1) {
            assert!(rows.iter().all(|r| r.len() == RUN_PROPERTIES.len()));
        }
    }

    #[test]
    fn property_names_are_plain_columns() {
        for (name, ty) in RUN_PROPERTIES {
            assert!(is_plain_column_name(name), "{name}");
            assert!(!ty.contains(' '), "{ty}");
        }
        for bad in ["case", "CASE", "order", "group", "", "1x", "a b", "a-b"] {
            assert!(!is_plain_column_name(bad), "{bad}");
        }
        assert!(is_plain_column_name("case_id"));
    }

    #[test]
    fn common_properties_are_the_shared_parameters() {
        let a = run(0, "eps_frac=0.3;seed=1");
        let mut b = run(1, "eps_frac=0.3;seed=2");
        b.method_params = "eps=0.5;slices=7".into();
        let c = common_properties(&[&a, &b]);
        assert_eq!(c, ["eps_frac REAL = 0.3", "slices REAL = 7"]);
    }

    #[test]
    fn not_a_result_folder() {
        let tmp = std::env::temp_dir().join("cagebench-no-such-results-folder");
        let e = export_log(&tmp).unwrap_err().to_string();
        assert!(e.contains("runs.csv"), "{e}");
    }
}
