//! The result folder: one typed row per CSV line and the provenance in `meta.json`.
//!
//! - `runs.csv` ([`RunRow`]): one row per run (case x repeat);
//! - `pairs.csv` ([`PairRow`]): one row per run and probe pair;
//! - `components.csv` ([`ComponentRow`]): one row per run and component holding probes;
//! - `meta.json` ([`Meta`]).
//!
//! Parameter maps are written `key=value;key=value` in key order (`;` and `%` in values are
//! written `%3B` and `%25`), see [`encode_params`] / [`decode_params`].

use crate::error::{Error, Result};
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

pub const RUNS: &str = "runs.csv";
pub const PAIRS: &str = "pairs.csv";
pub const COMPONENTS: &str = "components.csv";
pub const META: &str = "meta.json";

/// One run of a case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRow {
    pub case_id: String,
    /// Position of the case in the suite's full expansion.
    pub case_index: usize,
    pub repeat: usize,
    pub suite: String,
    /// What the scene loader got: `family:key=value,...` or a file path.
    pub scene_spec: String,
    /// The scene's name.
    pub scene: String,
    /// The family (empty for a scene file).
    pub family: String,
    /// The scene's parameters, defaults included (family scenes).
    pub scene_params: String,
    pub method: String,
    /// The parameters handed to the method.
    pub method_given: String,
    /// Every parameter that shaped the result, as the method resolved them (plus `threads`).
    pub method_params: String,
    /// The case seed.
    pub seed: u64,
    pub threads: usize,
    /// `ok` or `error`.
    pub status: String,
    pub error: String,
    pub obstacle_discs: Option<usize>,
    pub object_discs: Option<usize>,
    pub object_min_radius: Option<f64>,
    pub object_rho: Option<f64>,
    pub object_diam: Option<f64>,
    pub probes: Option<usize>,
    pub total_ms: Option<f64>,
    pub prepare_ms: Option<f64>,
    pub build_ms: Option<f64>,
    pub query_ms: Option<f64>,
    pub volume_ms: Option<f64>,
    /// Build stages in pipeline order, `stage=ms;...`.
    pub stages_ms: String,
    /// Distinct components among the probes not in collision.
    pub components_found: Option<usize>,
    pub components_true: Option<usize>,
    /// Probe pairs proved disconnected.
    pub pairs_disconnected: Option<usize>,
    /// Probes proved caged.
    pub probes_caged: Option<usize>,
    pub soundness_violations: Option<usize>,
    pub completeness: Option<f64>,
    /// The method's counts, compact JSON.
    pub stats: String,
}

impl RunRow {
    pub fn ok(&self) -> bool {
        self.status == "ok"
    }
    pub fn scene_param(&self, key: &str) -> Option<String> {
        decode_params(&self.scene_params).remove(key)
    }
    /// A method parameter: the resolved value, else the given one.
    pub fn method_param(&self, key: &str) -> Option<String> {
        decode_params(&self.method_params)
            .remove(key)
            .or_else(|| decode_params(&self.method_given).remove(key))
    }
    /// `method key=value ...` with the given parameters, minus `seed`.
    pub fn method_label(&self) -> String {
        let mut s = self.method.clone();
        for (k, v) in decode_params(&self.method_given) {
            if k != "seed" {
                s.push_str(&format!(" {k}={v}"));
            }
        }
        s
    }
}

/// One probe pair of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairRow {
    pub case_id: String,
    pub repeat: usize,
    pub a: String,
    pub b: String,
    pub region_a: String,
    pub region_b: String,
    /// `disconnected`, `unknown`, `connected` or `collision`.
    pub verdict: String,
    /// The scene designer's word on the regions: `connected`, `disconnected` or empty.
    pub designed: String,
    /// Ground truth (empty when not computed).
    pub truth: String,
}

/// One component (holding probes) of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComponentRow {
    pub case_id: String,
    pub repeat: usize,
    /// The method's component id (meaningful within one run only).
    pub component: usize,
    pub bounded: bool,
    /// Probe names, `;`-separated.
    pub probes: String,
    /// Distinct designed regions of the probes, `;`-separated.
    pub regions: String,
    pub volume_lower: Option<f64>,
    pub volume_upper: Option<f64>,
}

/// Provenance of a result folder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    pub cagebench_version: String,
    /// The commit the binary was built from (baked in at build time), or `unknown`.
    pub git_commit: String,
    /// `true` when that build had uncommitted changes, `false`, or `unknown`.
    #[serde(default = "unknown")]
    pub git_dirty: String,
    pub host: String,
    pub cpu: String,
    /// Cases run at the same time.
    pub worker_threads: usize,
    /// Threads each build may use.
    pub build_threads: usize,
    /// `sequential` (one case at a time: times undisturbed) or `parallel`.
    pub schedule: String,
    pub timing_note: String,
    pub start_time: String,
    pub suite_name: String,
    pub suite_file: String,
    pub suite_hash: String,
    pub repeats: usize,
    pub truth: bool,
    /// Cases in the whole suite.
    pub cases_total: usize,
    /// `K/N`, empty when unsharded.
    pub shard: String,
    /// Times the run was resumed.
    #[serde(default)]
    pub resumed_at: Vec<String>,
    /// For merged folders: the shards merged.
    #[serde(default)]
    pub merged_from: Vec<String>,
    /// For merged folders: every host involved.
    #[serde(default)]
    pub hosts: Vec<String>,
    /// The resource limits in force ([`crate::limits`]).
    #[serde(default)]
    pub limits: Option<crate::limits::Limits>,
}

fn unknown() -> String {
    "unknown".to_string()
}

/// Writes a parameter map as `key=value;...`.
pub fn encode_params<V: std::fmt::Display>(m: &BTreeMap<String, V>) -> String {
    m.iter()
        .map(|(k, v)| {
            let v = v.to_string().replace('%', "%25").replace(';', "%3B");
            format!("{k}={v}")
        })
        .collect::<Vec<_>>()
        .join(";")
}

/// Reads a map written by [`encode_params`].
pub fn decode_params(s: &str) -> BTreeMap<String, String> {
    s.split(';')
        .filter(|p| !p.is_empty())
        .filter_map(|p| p.split_once('='))
        .map(|(k, v)| (k.to_string(), v.replace("%3B", ";").replace("%25", "%")))
        .collect()
}

fn io(file: &Path, err: std::io::Error) -> Error {
    Error::Io {
        file: file.display().to_string(),
        err,
    }
}

fn csv_err(file: &Path, e: csv::Error) -> Error {
    Error::Parse {
        file: file.display().to_string(),
        message: e.to_string(),
    }
}

/// Reads every row of a CSV file; a missing file has no rows.
pub fn read_rows<T: DeserializeOwned>(file: &Path) -> Result<Vec<T>> {
    if !file.exists() {
        return Ok(Vec::new());
    }
    let mut r = csv::Reader::from_path(file).map_err(|e| csv_err(file, e))?;
    r.deserialize()
        .map(|x| x.map_err(|e| csv_err(file, e)))
        .collect()
}

/// Reads the rows of a CSV file up to the first line that does not parse (a line cut by an
/// interruption), and says whether such a line was met.
pub fn read_rows_lenient<T: DeserializeOwned>(file: &Path) -> Result<(Vec<T>, bool)> {
    if !file.exists() {
        return Ok((Vec::new(), false));
    }
    let text = std::fs::read(file).map_err(|e| io(file, e))?;
    // A last line without its newline was cut while being written.
    let complete = match text.iter().rposition(|&b| b == b'\n') {
        Some(i) => &text[..=i],
        None => &text[..0],
    };
    let cut = complete.len() != text.len();
    let mut r = csv::ReaderBuilder::new()
        .flexible(false)
        .from_reader(complete);
    let mut rows = Vec::new();
    for x in r.deserialize() {
        match x {
            Ok(row) => rows.push(row),
            Err(_) => return Ok((rows, true)),
        }
    }
    Ok((rows, cut))
}

/// Writes rows to a new CSV file (with header), replacing it atomically.
pub fn write_rows<T: Serialize>(file: &Path, rows: &[T], header: &[String]) -> Result<()> {
    let tmp = file.with_extension("csv.tmp");
    {
        let f = std::fs::File::create(&tmp).map_err(|e| io(&tmp, e))?;
        let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(f);
        w.write_record(header).map_err(|e| csv_err(&tmp, e))?;
        for r in rows {
            w.serialize(r).map_err(|e| csv_err(&tmp, e))?;
        }
        w.flush().map_err(|e| io(&tmp, e))?;
    }
    std::fs::rename(&tmp, file).map_err(|e| io(file, e))
}

/// The CSV header of a row type (its field names, in order).
pub fn header_of<T: Serialize>(example: &T) -> Vec<String> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(true)
        .from_writer(Vec::new());
    w.serialize(example).expect("rows serialize");
    let bytes = w.into_inner().expect("in memory");
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(&bytes[..]);
    r.records()
        .next()
        .and_then(|x| x.ok())
        .map(|rec| rec.iter().map(str::to_string).collect())
        .unwrap_or_default()
}

/// Example rows, for headers.
pub fn example_run() -> RunRow {
    RunRow {
        case_id: String::new(),
        case_index: 0,
        repeat: 0,
        suite: String::new(),
        scene_spec: String::new(),
        scene: String::new(),
        family: String::new(),
        scene_params: String::new(),
        method: String::new(),
        method_given: String::new(),
        method_params: String::new(),
        seed: 0,
        threads: 0,
        status: String::new(),
        error: String::new(),
        obstacle_discs: None,
        object_discs: None,
        object_min_radius: None,
        object_rho: None,
        object_diam: None,
        probes: None,
        total_ms: None,
        prepare_ms: None,
        build_ms: None,
        query_ms: None,
        volume_ms: None,
        stages_ms: String::new(),
        components_found: None,
        components_true: None,
        pairs_disconnected: None,
        probes_caged: None,
        soundness_violations: None,
        completeness: None,
        stats: String::new(),
    }
}

pub fn example_pair() -> PairRow {
    PairRow {
        case_id: String::new(),
        repeat: 0,
        a: String::new(),
        b: String::new(),
        region_a: String::new(),
        region_b: String::new(),
        verdict: String::new(),
        designed: String::new(),
        truth: String::new(),
    }
}

pub fn example_component() -> ComponentRow {
    ComponentRow {
        case_id: String::new(),
        repeat: 0,
        component: 0,
        bounded: false,
        probes: String::new(),
        regions: String::new(),
        volume_lower: None,
        volume_upper: None,
    }
}

/// All rows of a result folder.
#[derive(Clone, Debug, Default)]
pub struct Results {
    pub runs: Vec<RunRow>,
    pub pairs: Vec<PairRow>,
    pub components: Vec<ComponentRow>,
}

impl Results {
    /// Writes the three CSVs of a folder anew (each replaced atomically; `runs.csv` last).
    pub fn write(&self, dir: &Path) -> Result<()> {
        write_rows(&dir.join(PAIRS), &self.pairs, &header_of(&example_pair()))?;
        write_rows(
            &dir.join(COMPONENTS),
            &self.components,
            &header_of(&example_component()),
        )?;
        write_rows(&dir.join(RUNS), &self.runs, &header_of(&example_run()))
    }

    /// Reads `runs.csv`, `pairs.csv` and `components.csv` of a folder (strictly).
    pub fn load(dir: &Path) -> Result<Results> {
        let runs_file = dir.join(RUNS);
        if !runs_file.is_file() {
            return Err(Error::Other(format!(
                "{}: no runs.csv here (not a result folder?)",
                dir.display()
            )));
        }
        Ok(Results {
            runs: read_rows(&runs_file)?,
            pairs: read_rows(&dir.join(PAIRS))?,
            components: read_rows(&dir.join(COMPONENTS))?,
        })
    }
}

pub fn read_meta(dir: &Path) -> Result<Meta> {
    let file = dir.join(META);
    let text = std::fs::read_to_string(&file).map_err(|e| io(&file, e))?;
    serde_json::from_str(&text).map_err(|e| Error::Parse {
        file: file.display().to_string(),
        message: e.to_string(),
    })
}

pub fn write_meta(dir: &Path, meta: &Meta) -> Result<()> {
    let file = dir.join(META);
    let tmp = dir.join("meta.json.tmp");
    let text = serde_json::to_string_pretty(meta).expect("meta serializes");
    std::fs::write(&tmp, text + "\n").map_err(|e| io(&tmp, e))?;
    std::fs::rename(&tmp, &file).map_err(|e| io(&file, e))
}

/// The git commit this binary was built from (baked in by build.rs), or `unknown`.
pub fn git_commit() -> String {
    env!("CAGEBENCH_GIT_COMMIT").to_string()
}

/// Whether the source tree had uncommitted changes to tracked files when this binary was
/// built: `true`, `false` or `unknown` (baked in by build.rs).
pub fn git_dirty() -> String {
    env!("CAGEBENCH_GIT_DIRTY").to_string()
}

/// The host name, or `unknown`.
pub fn host_name() -> String {
    let from_file = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| std::fs::read_to_string("/etc/hostname"))
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty());
    from_file
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown".to_string())
}

/// The CPU model from `/proc/cpuinfo`, or `unknown`.
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".to_string())
}

/// Now as `YYYY-MM-DDTHH:MM:SSZ` (UTC).
pub fn now_utc() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    utc_string(secs)
}

/// Seconds since 1970 as a UTC timestamp (days to civil date after H. Hinnant's algorithm).
pub fn utc_string(secs: i64) -> String {
    let days = secs.div_euclid(86_400);
    let rem = secs.rem_euclid(86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + if m <= 2 { 1 } else { 0 };
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        (rem % 3600) / 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_round_trip() {
        let m: BTreeMap<String, String> = [
            ("a".to_string(), "x;y%z".to_string()),
            ("b".to_string(), "1".to_string()),
        ]
        .into();
        let s = encode_params(&m);
        assert_eq!(s, "a=x%3By%25z;b=1");
        assert_eq!(decode_params(&s), m);
        assert!(decode_params("").is_empty());
    }

    #[test]
    fn utc_dates() {
        assert_eq!(utc_string(0), "1970-01-01T00:00:00Z");
        assert_eq!(utc_string(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(utc_string(1_700_000_000), "2023-11-14T22:13:20Z");
    }

    #[test]
    fn header_lists_fields() {
        let h = header_of(&example_pair());
        assert_eq!(h[0], "case_id");
        assert_eq!(h.len(), 9);
        assert!(header_of(&example_run()).contains(&"completeness".to_string()));
    }

    #[test]
    fn lenient_reader_drops_a_cut_line() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("p.csv");
        let mut p = example_pair();
        p.a = "x".into();
        write_rows(&f, &[p.clone(), p.clone()], &header_of(&p)).unwrap();
        let mut text = std::fs::read_to_string(&f).unwrap();
        text.push_str("cut,0,x");
        std::fs::write(&f, text).unwrap();
        let (rows, cut): (Vec<PairRow>, bool) = read_rows_lenient(&f).unwrap();
        assert_eq!(rows.len(), 2);
        assert!(cut);
    }
}
