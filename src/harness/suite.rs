//! Experiment suites: TOML files (under `scenarios/suites/`) that say which scenes to run
//! which methods on, with which parameter grids, how often, and whether to score against
//! ground truth.
//!
//! ```toml
//! name = "paper-table1"      # required: letters, digits, `-`, `_`, `.`
//! description = "..."        # optional
//! repeats = 5                # runs of every case (default 1); times are medians over them
//! truth = false              # compute ground truth and score every run (default false)
//! seed = 0                   # base seed mixed into every derived seed (default 0)
//! threads = 1                # build threads of every run (default 1)
//! volumes = true             # compute volume bounds of bounded components (default true)
//! timed = true               # true (default): cases run one at a time, so times are not
//!                            # disturbed; false: cases run in parallel (times not comparable)
//! passages = false           # also the narrow-passage width bounds of every run
//!                            # (`passages.csv`, issue 15; default false), with:
//! passages_escape = true     #   each probe's way out too (default true)
//! passages_max_builds = 24   #   builds per pair of the bisection (default 24)
//! passages_max_witnesses = 12  # witness searches per pair (default 12)
//! passages_witness_time = 2.0  # seconds per witness search (default 2)
//!
//! [[scene]]                  # one or more
//! family = "paper"           # a family (`cagebench scenes`), or instead:
//! # file = "../ring.toml"    # a scene file, relative to the suite file (no params, no grid)
//! params = { }               # fixed family parameters
//! grid = { R = ["15", "10", "4"] }   # every combination of these values
//! pairs = ["r1a:r2a"]        # passages: the probe pairs to bound (default: every pair)
//!
//! [[method]]                 # one or more
//! name = "slice"
//! params = { mode = "paper" }
//! grid = { eps_frac = ["0.30", "0.33", "0.37", "0.40", "0.43"] }
//! ```
//!
//! Values may be strings, integers, floats or booleans; write numbers as strings
//! (`"0.30"`) to keep their spelling in case ids and tables. Grid keys are expanded in key
//! order, each key's values in the order written. A family's `seed` and a method's `seed`,
//! when they have that key and the suite does not set it, are derived from the case (see
//! [`super::case`]).
//!
//! Every problem is reported with the file, the field and its value.

use super::{fnv1a64, Registry};
use crate::error::{Error, FieldProblem, Result};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SuiteFile {
    name: String,
    description: Option<String>,
    repeats: Option<i64>,
    truth: Option<bool>,
    seed: Option<i64>,
    threads: Option<i64>,
    volumes: Option<bool>,
    timed: Option<bool>,
    passages: Option<bool>,
    passages_escape: Option<bool>,
    passages_max_builds: Option<i64>,
    passages_max_witnesses: Option<i64>,
    passages_witness_time: Option<f64>,
    #[serde(default)]
    scene: Vec<SceneFileEntry>,
    #[serde(default)]
    method: Vec<MethodFileEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFileEntry {
    family: Option<String>,
    file: Option<String>,
    #[serde(default)]
    params: BTreeMap<String, toml::Value>,
    #[serde(default)]
    grid: BTreeMap<String, toml::Value>,
    pairs: Option<Vec<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MethodFileEntry {
    name: String,
    #[serde(default)]
    params: BTreeMap<String, toml::Value>,
    #[serde(default)]
    grid: BTreeMap<String, toml::Value>,
}

/// Where a suite's scene comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneSource {
    Family(String),
    /// A scene file: the path as written, and resolved against the suite's folder.
    File {
        written: String,
        path: PathBuf,
    },
}

/// A validated `[[scene]]` entry.
#[derive(Clone, Debug)]
pub struct SceneEntry {
    pub source: SceneSource,
    pub params: BTreeMap<String, String>,
    /// Grid keys in key order, values in the order written.
    pub grid: Vec<(String, Vec<String>)>,
    /// Passages: the probe pairs to bound (empty: every pair).
    pub pairs: Vec<[String; 2]>,
}

/// A validated `[[method]]` entry.
#[derive(Clone, Debug)]
pub struct MethodEntry {
    pub name: String,
    pub params: BTreeMap<String, String>,
    pub grid: Vec<(String, Vec<String>)>,
}

/// A validated suite.
#[derive(Clone, Debug)]
pub struct Suite {
    /// The suite file as given.
    pub file: String,
    pub name: String,
    pub description: String,
    pub repeats: usize,
    pub truth: bool,
    pub seed: u64,
    pub threads: usize,
    pub volumes: bool,
    pub timed: bool,
    /// Narrow-passage bounds of every run (`passages = true`), with their settings.
    pub passages: Option<PassageSettings>,
    pub scenes: Vec<SceneEntry>,
    pub methods: Vec<MethodEntry>,
    /// FNV-1a 64 of the file's bytes, as 16 hex digits.
    pub hash: String,
}

/// The suite's narrow-passage settings (see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct PassageSettings {
    pub escape: bool,
    pub max_builds: usize,
    pub max_witnesses: usize,
    pub witness_time: f64,
}

/// Reads and validates a suite file (syntax and shape, not the registry: see [`Suite::check`]).
pub fn load_suite(path: &Path) -> Result<Suite> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|err| Error::Io {
        file: file.clone(),
        err,
    })?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse_suite(&text, &file, &base)
}

/// Parses and validates suite text; `base` is the folder scene file paths are relative to.
pub fn parse_suite(text: &str, file: &str, base: &Path) -> Result<Suite> {
    let raw: SuiteFile = toml::from_str(text).map_err(|e| Error::Parse {
        file: file.to_string(),
        message: e.to_string(),
    })?;
    let mut p: Vec<FieldProblem> = Vec::new();

    if raw.name.is_empty()
        || !raw
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
    {
        p.push(FieldProblem::new(
            "name",
            format!("{:?}", raw.name),
            "must be non-empty and use only letters, digits, `-`, `_`, `.`",
        ));
    }
    let repeats = match raw.repeats {
        None => 1,
        Some(r) if (1..=100_000).contains(&r) => r as usize,
        Some(r) => {
            p.push(FieldProblem::new(
                "repeats",
                r,
                "must be between 1 and 100000",
            ));
            1
        }
    };
    let threads = match raw.threads {
        None => 1,
        Some(t) if (1..=4096).contains(&t) => t as usize,
        Some(t) => {
            p.push(FieldProblem::new(
                "threads",
                t,
                "must be between 1 and 4096",
            ));
            1
        }
    };
    let seed = match raw.seed {
        None => 0,
        Some(s) if s >= 0 => s as u64,
        Some(s) => {
            p.push(FieldProblem::new("seed", s, "must be non-negative"));
            0
        }
    };
    let defaults = crate::passages::PassageOptions::default();
    let mut count = |field: &str, v: Option<i64>, default: usize| match v {
        None => default,
        Some(k) if (1..=1000).contains(&k) => k as usize,
        Some(k) => {
            p.push(FieldProblem::new(field, k, "must be between 1 and 1000"));
            default
        }
    };
    let max_builds = count(
        "passages_max_builds",
        raw.passages_max_builds,
        defaults.max_builds,
    );
    let max_witnesses = count(
        "passages_max_witnesses",
        raw.passages_max_witnesses,
        defaults.max_witnesses,
    );
    let witness_time = match raw.passages_witness_time {
        None => defaults.witness_time,
        Some(t) if t.is_finite() && t > 0.0 && t <= 3600.0 => t,
        Some(t) => {
            p.push(FieldProblem::new(
                "passages_witness_time",
                t,
                "must be a number of seconds in (0, 3600]",
            ));
            defaults.witness_time
        }
    };
    let passages = raw.passages.unwrap_or(false);
    if !passages {
        for (field, given) in [
            ("passages_escape", raw.passages_escape.is_some()),
            ("passages_max_builds", raw.passages_max_builds.is_some()),
            (
                "passages_max_witnesses",
                raw.passages_max_witnesses.is_some(),
            ),
            ("passages_witness_time", raw.passages_witness_time.is_some()),
        ] {
            if given {
                p.push(FieldProblem::new(field, "given", "needs `passages = true`"));
            }
        }
    }
    let passages = passages.then(|| PassageSettings {
        escape: raw.passages_escape.unwrap_or(true),
        max_builds,
        max_witnesses,
        witness_time,
    });
    if raw.scene.is_empty() {
        p.push(FieldProblem::new(
            "scene",
            "[]",
            "a suite needs at least one [[scene]]",
        ));
    }
    if raw.method.is_empty() {
        p.push(FieldProblem::new(
            "method",
            "[]",
            "a suite needs at least one [[method]]",
        ));
    }

    let mut scenes = Vec::new();
    for (i, s) in raw.scene.iter().enumerate() {
        let at = format!("scene[{i}]");
        let source = match (&s.family, &s.file) {
            (Some(f), None) => {
                if !is_word(f) {
                    p.push(FieldProblem::new(
                        format!("{at}.family"),
                        format!("{f:?}"),
                        "not a family name",
                    ));
                }
                SceneSource::Family(f.clone())
            }
            (None, Some(f)) => {
                let path = base.join(f);
                if !path.is_file() {
                    p.push(FieldProblem::new(
                        format!("{at}.file"),
                        format!("{f:?}"),
                        format!("no such scene file ({})", path.display()),
                    ));
                }
                if f.contains(':') || f.contains(',') {
                    p.push(FieldProblem::new(
                        format!("{at}.file"),
                        format!("{f:?}"),
                        "must not contain `:` or `,`",
                    ));
                }
                if !s.params.is_empty() || !s.grid.is_empty() {
                    p.push(FieldProblem::new(
                        format!("{at}.file"),
                        format!("{f:?}"),
                        "a scene file takes no params or grid",
                    ));
                }
                SceneSource::File {
                    written: f.clone(),
                    path,
                }
            }
            (Some(_), Some(f)) => {
                p.push(FieldProblem::new(
                    format!("{at}.file"),
                    format!("{f:?}"),
                    "give `family` or `file`, not both",
                ));
                continue;
            }
            (None, None) => {
                p.push(FieldProblem::new(
                    at.clone(),
                    "{}",
                    "needs `family` or `file`",
                ));
                continue;
            }
        };
        let params = values_map(&s.params, &format!("{at}.params"), &mut p);
        let grid = grid_list(&s.grid, &format!("{at}.grid"), &params, &mut p);
        let mut pairs = Vec::new();
        for (j, item) in s.pairs.iter().flatten().enumerate() {
            let field = format!("{at}.pairs[{j}]");
            match item.split_once(':') {
                Some((a, b)) if is_probe_name(a.trim()) && is_probe_name(b.trim()) => {
                    pairs.push([a.trim().to_string(), b.trim().to_string()])
                }
                _ => p.push(FieldProblem::new(
                    field,
                    format!("{item:?}"),
                    "expected a probe pair `a:b`",
                )),
            }
        }
        if !pairs.is_empty() && passages.is_none() {
            p.push(FieldProblem::new(
                format!("{at}.pairs"),
                "given",
                "needs `passages = true`",
            ));
        }
        scenes.push(SceneEntry {
            source,
            params,
            grid,
            pairs,
        });
    }

    let mut methods = Vec::new();
    for (i, m) in raw.method.iter().enumerate() {
        let at = format!("method[{i}]");
        if !is_word(&m.name) {
            p.push(FieldProblem::new(
                format!("{at}.name"),
                format!("{:?}", m.name),
                "not a method name",
            ));
        }
        let params = values_map(&m.params, &format!("{at}.params"), &mut p);
        let grid = grid_list(&m.grid, &format!("{at}.grid"), &params, &mut p);
        methods.push(MethodEntry {
            name: m.name.clone(),
            params,
            grid,
        });
    }

    if !p.is_empty() {
        return Err(Error::Invalid {
            file: file.to_string(),
            problems: p,
        });
    }
    Ok(Suite {
        file: file.to_string(),
        name: raw.name,
        description: raw.description.unwrap_or_default(),
        repeats,
        truth: raw.truth.unwrap_or(false),
        seed,
        threads,
        volumes: raw.volumes.unwrap_or(true),
        timed: raw.timed.unwrap_or(true),
        passages,
        scenes,
        methods,
        hash: format!("{:016x}", fnv1a64(text.as_bytes())),
    })
}

impl Suite {
    /// Checks the suite against a registry: known families and methods, known keys.
    pub fn check(&self, registry: &Registry) -> Result<()> {
        let mut p = Vec::new();
        for (i, s) in self.scenes.iter().enumerate() {
            let SceneSource::Family(name) = &s.source else {
                continue;
            };
            let Some(fam) = registry.family(name) else {
                let known: Vec<&str> = registry.families.iter().map(|f| f.name.as_str()).collect();
                p.push(FieldProblem::new(
                    format!("scene[{i}].family"),
                    format!("{name:?}"),
                    format!("unknown family (known: {})", known.join(", ")),
                ));
                continue;
            };
            let keys = s
                .params
                .keys()
                .map(|k| ("params", k))
                .chain(s.grid.iter().map(|(k, _)| ("grid", k)));
            for (part, k) in keys {
                if !fam.keys.iter().any(|x| x == k) {
                    p.push(FieldProblem::new(
                        format!("scene[{i}].{part}.{k}"),
                        k,
                        format!(
                            "unknown key for family `{name}` (known: {})",
                            fam.keys.join(", ")
                        ),
                    ));
                }
            }
        }
        for (i, m) in self.methods.iter().enumerate() {
            let Some(method) = registry.method(&m.name) else {
                let known: Vec<&str> = registry.methods.iter().map(|m| m.name()).collect();
                p.push(FieldProblem::new(
                    format!("method[{i}].name"),
                    format!("{:?}", m.name),
                    format!("unknown method (known: {})", known.join(", ")),
                ));
                continue;
            };
            let specs = method.parameters();
            let keys = m
                .params
                .keys()
                .map(|k| ("params", k))
                .chain(m.grid.iter().map(|(k, _)| ("grid", k)));
            for (part, k) in keys {
                if !specs.iter().any(|s| s.key == k) {
                    let names: Vec<&str> = specs.iter().map(|s| s.key).collect();
                    p.push(FieldProblem::new(
                        format!("method[{i}].{part}.{k}"),
                        k,
                        format!(
                            "unknown key for method `{}` (known: {})",
                            m.name,
                            names.join(", ")
                        ),
                    ));
                }
            }
        }
        if p.is_empty() {
            Ok(())
        } else {
            Err(Error::Invalid {
                file: self.file.clone(),
                problems: p,
            })
        }
    }
}

fn is_probe_name(s: &str) -> bool {
    !s.is_empty() && !s.contains([',', ';', '=', ':', '%']) && !s.chars().any(char::is_whitespace)
}

fn is_word(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_".contains(c))
}

/// A scalar TOML value as the string handed to a family or method.
fn scalar(v: &toml::Value, field: &str, p: &mut Vec<FieldProblem>) -> Option<String> {
    let s = match v {
        toml::Value::String(s) => s.trim().to_string(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(x) if x.is_finite() => x.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        other => {
            p.push(FieldProblem::new(
                field,
                other.to_string(),
                "expected a string, number or boolean",
            ));
            return None;
        }
    };
    if s.is_empty() || s.contains([',', ';', '=', ':', '%']) || s.chars().any(char::is_whitespace) {
        p.push(FieldProblem::new(
            field,
            format!("{s:?}"),
            "must be non-empty, without spaces, `,`, `;`, `=`, `:` or `%`",
        ));
        return None;
    }
    Some(s)
}

fn check_key(k: &str, field: &str, p: &mut Vec<FieldProblem>) -> bool {
    if is_word(k) {
        true
    } else {
        p.push(FieldProblem::new(
            field,
            format!("{k:?}"),
            "a key uses only letters, digits, `-`, `_`",
        ));
        false
    }
}

fn values_map(
    m: &BTreeMap<String, toml::Value>,
    at: &str,
    p: &mut Vec<FieldProblem>,
) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    for (k, v) in m {
        let field = format!("{at}.{k}");
        if check_key(k, &field, p) {
            if let Some(s) = scalar(v, &field, p) {
                out.insert(k.clone(), s);
            }
        }
    }
    out
}

fn grid_list(
    m: &BTreeMap<String, toml::Value>,
    at: &str,
    fixed: &BTreeMap<String, String>,
    p: &mut Vec<FieldProblem>,
) -> Vec<(String, Vec<String>)> {
    let mut out = Vec::new();
    for (k, v) in m {
        let field = format!("{at}.{k}");
        if !check_key(k, &field, p) {
            continue;
        }
        if fixed.contains_key(k) {
            p.push(FieldProblem::new(
                &field,
                k,
                "given both in params and in grid",
            ));
        }
        let toml::Value::Array(items) = v else {
            p.push(FieldProblem::new(
                &field,
                v.to_string(),
                "a grid entry is a list of values",
            ));
            continue;
        };
        if items.is_empty() {
            p.push(FieldProblem::new(
                &field,
                "[]",
                "a grid list needs at least one value",
            ));
            continue;
        }
        let mut values = Vec::new();
        for (j, item) in items.iter().enumerate() {
            let f = format!("{field}[{j}]");
            if let Some(s) = scalar(item, &f, p) {
                if values.contains(&s) {
                    p.push(FieldProblem::new(
                        &f,
                        format!("{s:?}"),
                        "value repeated in the grid",
                    ));
                } else {
                    values.push(s);
                }
            }
        }
        out.push((k.clone(), values));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
name = "t"
repeats = 2
[[scene]]
family = "paper"
grid = { R = ["15", 10, 4.5] }
[[method]]
name = "slice"
params = { mode = "paper" }
grid = { eps_frac = ["0.30", "0.40"] }
"#;

    fn problems(text: &str) -> String {
        match parse_suite(text, "s.toml", Path::new(".")) {
            Ok(_) => String::new(),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn good_suite_parses() {
        let s = parse_suite(GOOD, "s.toml", Path::new(".")).unwrap();
        assert_eq!(s.repeats, 2);
        assert_eq!(s.scenes[0].grid[0].1, vec!["15", "10", "4.5"]);
        assert_eq!(s.methods[0].params["mode"], "paper");
        assert!(s.timed && s.volumes && !s.truth);
        assert_eq!(s.hash.len(), 16);
    }

    #[test]
    fn errors_name_file_field_and_value() {
        let e = problems(&GOOD.replace("repeats = 2", "repeats = 0"));
        assert!(
            e.contains("s.toml") && e.contains("repeats") && e.contains('0'),
            "{e}"
        );
        let e = problems(&GOOD.replace("repeats = 2", "repeat = 2"));
        assert!(
            e.contains("s.toml") && e.contains("unknown field") && e.contains("repeat"),
            "{e}"
        );
        let e = problems(&GOOD.replace("\"0.40\"", "\"0,40\""));
        assert!(
            e.contains("method[0].grid.eps_frac[1]") && e.contains("0,40"),
            "{e}"
        );
        let e = problems(&GOOD.replace("[\"0.30\", \"0.40\"]", "[]"));
        assert!(
            e.contains("method[0].grid.eps_frac") && e.contains("at least one"),
            "{e}"
        );
        let e = problems(&GOOD.replace(
            "params = { mode = \"paper\" }",
            "params = { eps_frac = \"0.3\" }",
        ));
        assert!(
            e.contains("method[0].grid.eps_frac") && e.contains("both"),
            "{e}"
        );
        let e = problems(&GOOD.replace("family = \"paper\"", "file = \"nosuch.toml\""));
        assert!(
            e.contains("scene[0].file") && e.contains("nosuch.toml"),
            "{e}"
        );
        let e = problems(&GOOD.replace("\"15\", 10", "\"15\", [1]"));
        assert!(e.contains("scene[0].grid.R[1]"), "{e}");
        let e = problems(&GOOD.replace("\"0.30\", \"0.40\"", "\"0.30\", \"0.30\""));
        assert!(e.contains("repeated"), "{e}");
        let e = problems("name = \"t\"\n");
        assert!(
            e.contains("at least one [[scene]]") && e.contains("at least one [[method]]"),
            "{e}"
        );
    }
}
