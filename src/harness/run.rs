//! Running a suite into a result folder.
//!
//! Every finished case (all its repeats) is appended to the CSVs and flushed at once, in the
//! order `passages.csv` (suites with `passages = true`), `pairs.csv`, `components.csv`,
//! `runs.csv`: a case counts as finished when all its rows are in `runs.csv`. `--resume`
//! keeps exactly the finished cases (dropping the rows of a case cut by an interruption from
//! every file) and runs the rest, so no row is ever duplicated. A folder holding anything is never overwritten without `--force`, which
//! removes only the harness's own files.
//!
//! Scheduling: a timed suite (the default) runs one case at a time, so a build is never
//! disturbed by another case; an untimed suite runs cases in parallel on a rayon pool. The
//! schedule is written to `meta.json`. Scenes (and their truth tables) are built once per
//! scene spec and shared by all cases on them; scene building is not timed.

use super::case::{expand, Case, Shard};
use super::passages::{self as passage_rows, PassageRow, PASSAGES};
use super::rows::{
    self, decode_params, encode_params, ComponentRow, Meta, PairRow, Results, RunRow, COMPONENTS,
    META, PAIRS, RUNS,
};
use super::suite::{load_suite, Suite};
use super::truth_adapter::{self, SceneTruth};
use super::Registry;
use crate::error::{Error, Result};
use crate::method::{CageVerdict, PairVerdict};
use crate::scene::{Scene, SceneSource};
use crate::solve::{solve, Report, SolveOptions};
use rayon::prelude::*;
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fs::{File, OpenOptions};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::Instant;

/// How progress is shown on stderr.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProgressMode {
    /// A progress bar on a terminal, plain lines otherwise.
    Auto,
    Bar,
    Lines,
    Quiet,
}

/// Options of [`run_suite`].
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub suite: PathBuf,
    pub out: PathBuf,
    /// Cases run at once (default: 1 for a timed suite, every core otherwise).
    pub workers: Option<usize>,
    pub resume: bool,
    pub force: bool,
    /// The share to run; `None`: from `SLURM_ARRAY_TASK_ID` / `SLURM_ARRAY_TASK_COUNT`, else all.
    pub shard: Option<Shard>,
    /// Run only these case ids (empty: all).
    pub only: Vec<String>,
    /// Stop after this many cases (a deliberate interruption, for tests and trial runs).
    pub max_cases: Option<usize>,
    pub progress: ProgressMode,
}

impl RunOptions {
    pub fn new(suite: impl Into<PathBuf>, out: impl Into<PathBuf>) -> Self {
        RunOptions {
            suite: suite.into(),
            out: out.into(),
            workers: None,
            resume: false,
            force: false,
            shard: None,
            only: Vec::new(),
            max_cases: None,
            progress: ProgressMode::Auto,
        }
    }
}

/// What a run did.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    pub suite: String,
    /// Cases in the whole suite.
    pub cases_total: usize,
    /// Cases in this run's share (shard and `only`).
    pub cases_selected: usize,
    /// Cases already finished in the folder (resume).
    pub cases_skipped: usize,
    pub cases_run: usize,
    pub runs_written: usize,
    /// Cases whose scene or method failed (recorded with `status = error`).
    pub cases_failed: usize,
    pub elapsed_s: f64,
    pub schedule: String,
}

/// The suite's cases in this share: shard (given, else from the environment) and `only`.
pub fn select_cases(
    suite: &Suite,
    registry: &Registry,
    shard: Option<Shard>,
    only: &[String],
) -> Result<(Vec<Case>, usize, Option<Shard>)> {
    let all = expand(suite, registry)?;
    let total = all.len();
    let shard = match shard {
        Some(s) => Some(s),
        None => Shard::from_env()?,
    };
    let mut cases: Vec<Case> = all
        .into_iter()
        .filter(|c| shard.is_none_or(|s| s.contains(c.index)))
        .collect();
    if !only.is_empty() {
        let missing: Vec<&String> = only
            .iter()
            .filter(|id| !cases.iter().any(|c| &c.id == *id))
            .collect();
        if !missing.is_empty() {
            return Err(Error::Other(format!(
                "{}: no case {} in this suite{}",
                suite.file,
                missing
                    .iter()
                    .map(|s| format!("`{s}`"))
                    .collect::<Vec<_>>()
                    .join(", "),
                shard.map(|s| format!(" (shard {s})")).unwrap_or_default()
            )));
        }
        cases.retain(|c| only.contains(&c.id));
    }
    Ok((cases, total, shard))
}

/// The case ids of a suite's share, in order (for `--list`).
pub fn list_cases(suite: &Path, shard: Option<Shard>, registry: &Registry) -> Result<Vec<Case>> {
    let s = load_suite(suite)?;
    Ok(select_cases(&s, registry, shard, &[])?.0)
}

/// Runs a suite with the crate's methods and families.
pub fn run_suite(opts: &RunOptions) -> Result<RunSummary> {
    run_suite_with(opts, &Registry::standard())
}

type Shared<T> = OnceLock<std::result::Result<T, String>>;

struct Context<'a> {
    registry: &'a Registry,
    scenes: HashMap<String, Shared<Arc<Scene>>>,
    truths: HashMap<String, Shared<Option<Arc<SceneTruth>>>>,
}

impl Context<'_> {
    fn scene(&self, case: &Case) -> std::result::Result<Arc<Scene>, String> {
        self.scenes[&case.scene.spec]
            .get_or_init(|| {
                (self.registry.loader)(&case.scene.spec)
                    .map(Arc::new)
                    .map_err(|e| format!("scene `{}`: {e}", case.scene.spec))
            })
            .clone()
    }

    fn truth(
        &self,
        case: &Case,
        scene: &Scene,
    ) -> std::result::Result<Option<Arc<SceneTruth>>, String> {
        let seed = super::fnv1a64(format!("truth/{}", case.scene.spec).as_bytes());
        self.truths[&case.scene.spec]
            .get_or_init(|| {
                truth_adapter::scene_truth(scene, seed)
                    .map(|t| t.map(Arc::new))
                    .map_err(|e| format!("truth of scene `{}`: {e}", case.scene.spec))
            })
            .clone()
    }
}

/// The rows of one finished case.
struct CaseOutput {
    id: String,
    runs: Vec<RunRow>,
    pairs: Vec<PairRow>,
    components: Vec<ComponentRow>,
    passages: Vec<PassageRow>,
    failed: bool,
}

fn one_line(s: &str) -> String {
    s.replace(['\n', '\r'], " | ")
}

fn base_row(case: &Case, suite: &Suite, repeat: usize) -> RunRow {
    let mut r = rows::example_run();
    r.case_id = case.id.clone();
    r.case_index = case.index;
    r.repeat = repeat;
    r.suite = suite.name.clone();
    r.scene_spec = case.scene.spec.clone();
    r.family = case.scene.family.clone().unwrap_or_default();
    r.scene_params = encode_params(&case.scene.params);
    r.method = case.method.name.clone();
    r.method_given = encode_params(&case.method.given);
    r.seed = case.seed;
    r.threads = case.threads;
    r.status = "ok".to_string();
    r
}

fn error_output(case: &Case, suite: &Suite, message: &str) -> CaseOutput {
    let runs = (0..case.repeats)
        .map(|k| {
            let mut r = base_row(case, suite, k);
            r.status = "error".to_string();
            r.error = one_line(message);
            r
        })
        .collect();
    CaseOutput {
        id: case.id.clone(),
        runs,
        pairs: Vec::new(),
        components: Vec::new(),
        passages: Vec::new(),
        failed: true,
    }
}

fn verdict_word<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|x| x.as_str().map(str::to_string))
        .unwrap_or_default()
}

fn run_case(case: &Case, suite: &Suite, ctx: &Context) -> CaseOutput {
    let scene = match ctx.scene(case) {
        Ok(s) => s,
        Err(e) => return error_output(case, suite, &e),
    };
    let Some(method) = ctx.registry.method(&case.method.name) else {
        return error_output(
            case,
            suite,
            &format!("unknown method `{}`", case.method.name),
        );
    };
    let truth = if case.truth {
        match ctx.truth(case, &scene) {
            Ok(t) => t,
            Err(e) => return error_output(case, suite, &e),
        }
    } else {
        None
    };
    let options = SolveOptions {
        threads: case.threads,
        volumes: case.volumes,
    };
    let region: BTreeMap<&str, &str> = scene
        .probes
        .iter()
        .filter_map(|p| p.region.as_deref().map(|r| (p.name.as_str(), r)))
        .collect();
    let mut out = CaseOutput {
        id: case.id.clone(),
        runs: Vec::new(),
        pairs: Vec::new(),
        components: Vec::new(),
        passages: Vec::new(),
        failed: false,
    };
    for repeat in 0..case.repeats {
        let report: Report = match solve(&scene, method, &case.method.given, &options) {
            Ok(run) => run.report,
            Err(e) => return error_output(case, suite, &e.to_string()),
        };
        let mut r = base_row(case, suite, repeat);
        r.scene = scene.name.clone();
        if let SceneSource::Family { params, .. } = &scene.source {
            r.scene_params = encode_params(params);
        }
        r.method_params = encode_params(&report.params);
        r.obstacle_discs = Some(scene.obstacles.discs.len());
        r.object_discs = Some(scene.object.discs.len());
        r.object_min_radius = Some(scene.object.min_radius());
        r.object_rho = Some(scene.object.rho());
        r.object_diam = Some(scene.object.diam());
        r.probes = Some(scene.probes.len());
        let t = &report.timing_ms;
        r.total_ms = t.get("total").copied();
        r.prepare_ms = t.get("prepare").copied();
        r.build_ms = t.get("build").copied();
        r.query_ms = t.get("query").copied();
        r.volume_ms = t.get("volume").copied();
        let stages: BTreeMap<String, String> = t
            .iter()
            .filter(|(k, _)| {
                !["total", "prepare", "build", "query", "volume"].contains(&k.as_str())
            })
            .map(|(k, v)| (k.clone(), format!("{v:.4}")))
            .collect();
        r.stages_ms = encode_params(&stages);
        r.components_found = Some(report.components_found);
        r.pairs_disconnected = Some(
            report
                .pairs
                .iter()
                .filter(|p| p.verdict == PairVerdict::Disconnected)
                .count(),
        );
        r.probes_caged = Some(
            report
                .probes
                .iter()
                .filter(|p| p.verdict == CageVerdict::Caged)
                .count(),
        );
        r.stats = serde_json::to_string(&report.stats).unwrap_or_default();
        if let Some(truth) = &truth {
            if let Some(score) = truth_adapter::score(&scene, truth, &report) {
                r.soundness_violations = Some(score.soundness_violations);
                r.completeness = score.completeness;
                r.components_true = score.components_true;
            }
        }
        for p in &report.pairs {
            let ra = region.get(p.a.as_str()).copied().unwrap_or("");
            let rb = region.get(p.b.as_str()).copied().unwrap_or("");
            let designed = match scene.truth.regions_connected(ra, rb) {
                Some(true) => "connected",
                Some(false) => "disconnected",
                None => "",
            };
            out.pairs.push(PairRow {
                case_id: case.id.clone(),
                repeat,
                a: p.a.clone(),
                b: p.b.clone(),
                region_a: ra.to_string(),
                region_b: rb.to_string(),
                verdict: verdict_word(&p.verdict),
                designed: designed.to_string(),
                truth: truth
                    .as_ref()
                    .and_then(|t| t.pair(&p.a, &p.b))
                    .unwrap_or_default(),
            });
        }
        for c in &report.components {
            let regions: BTreeSet<&str> = c
                .probes
                .iter()
                .filter_map(|p| region.get(p.as_str()).copied())
                .collect();
            out.components.push(ComponentRow {
                case_id: case.id.clone(),
                repeat,
                component: c.id,
                bounded: c.bounded,
                probes: c.probes.join(";"),
                regions: regions.into_iter().collect::<Vec<_>>().join(";"),
                volume_lower: c.volume_lower,
                volume_upper: c.volume_upper,
            });
        }
        if let (true, Some(settings)) = (case.passages, &suite.passages) {
            let opts = crate::passages::PassageOptions {
                method: case.method.name.clone(),
                params: case.method.given.clone(),
                pairs: (!case.scene.pairs.is_empty()).then(|| case.scene.pairs.clone()),
                escape: settings.escape,
                max_builds: settings.max_builds,
                max_witnesses: settings.max_witnesses,
                witness_time: settings.witness_time,
                threads: case.threads,
                seed: case.seed,
                ..Default::default()
            };
            let report = passage_rows::check_pairs(&scene, &case.scene.pairs)
                .and_then(|_| passage_rows::compute(&scene, &opts));
            match report {
                Ok(rep) => out
                    .passages
                    .extend(passage_rows::rows_of(&case.id, repeat, &rep)),
                Err(e) => return error_output(case, suite, &format!("passages: {e}")),
            }
        }
        out.runs.push(r);
    }
    out
}

/// Appending CSV writers of a result folder.
struct Sink {
    dir: PathBuf,
    runs: csv::Writer<File>,
    pairs: csv::Writer<File>,
    components: csv::Writer<File>,
    /// Only for suites with `passages = true`.
    passages: Option<csv::Writer<File>>,
}

fn io_err(file: &Path, err: std::io::Error) -> Error {
    Error::Io {
        file: file.display().to_string(),
        err,
    }
}

fn appender(file: &Path, header: &[String]) -> Result<csv::Writer<File>> {
    let f = OpenOptions::new()
        .create(true)
        .append(true)
        .open(file)
        .map_err(|e| io_err(file, e))?;
    let empty = f.metadata().map_err(|e| io_err(file, e))?.len() == 0;
    let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(f);
    if empty {
        w.write_record(header)
            .map_err(|e| Error::Other(format!("{}: {e}", file.display())))?;
        w.flush().map_err(|e| io_err(file, e))?;
    }
    Ok(w)
}

impl Sink {
    fn open(dir: &Path, passages: bool) -> Result<Sink> {
        Ok(Sink {
            passages: if passages {
                Some(appender(
                    &dir.join(PASSAGES),
                    &rows::header_of(&passage_rows::example_passage()),
                )?)
            } else {
                None
            },
            dir: dir.to_path_buf(),
            runs: appender(&dir.join(RUNS), &rows::header_of(&rows::example_run()))?,
            pairs: appender(&dir.join(PAIRS), &rows::header_of(&rows::example_pair()))?,
            components: appender(
                &dir.join(COMPONENTS),
                &rows::header_of(&rows::example_component()),
            )?,
        })
    }

    fn write(&mut self, out: &CaseOutput) -> Result<()> {
        fn put<T: serde::Serialize>(
            w: &mut csv::Writer<File>,
            rows: &[T],
            file: &Path,
        ) -> Result<()> {
            for r in rows {
                w.serialize(r)
                    .map_err(|e| Error::Other(format!("{}: {e}", file.display())))?;
            }
            w.flush().map_err(|e| io_err(file, e))
        }
        if let Some(w) = &mut self.passages {
            put(w, &out.passages, &self.dir.join(PASSAGES))?;
        }
        put(&mut self.pairs, &out.pairs, &self.dir.join(PAIRS))?;
        put(
            &mut self.components,
            &out.components,
            &self.dir.join(COMPONENTS),
        )?;
        put(&mut self.runs, &out.runs, &self.dir.join(RUNS))
    }
}

const OWN_FILES: [&str; 5] = [RUNS, PAIRS, COMPONENTS, PASSAGES, META];

/// Readies the folder; gives the ids of cases already finished (resume) and the old meta.
fn prepare_folder(
    opts: &RunOptions,
    suite: &Suite,
    meta: &Meta,
) -> Result<(BTreeSet<String>, Option<Meta>)> {
    let dir = &opts.out;
    let non_empty = dir.is_dir()
        && std::fs::read_dir(dir)
            .map_err(|e| io_err(dir, e))?
            .next()
            .is_some();
    if dir.exists() && !dir.is_dir() {
        return Err(Error::Other(format!(
            "--out {}: exists and is not a folder",
            dir.display()
        )));
    }
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    if !non_empty {
        return Ok((BTreeSet::new(), None));
    }
    if opts.force {
        for f in OWN_FILES {
            let p = dir.join(f);
            if p.exists() {
                std::fs::remove_file(&p).map_err(|e| io_err(&p, e))?;
            }
        }
        return Ok((BTreeSet::new(), None));
    }
    if !opts.resume {
        return Err(Error::Other(format!(
            "result folder {} is not empty: pass --resume to continue it or --force to replace its results",
            dir.display()
        )));
    }
    let old = rows::read_meta(dir).map_err(|e| {
        Error::Other(format!(
            "--resume: {} is not a cagebench result folder ({e})",
            dir.display()
        ))
    })?;
    for (field, a, b) in [
        ("suite_hash", &old.suite_hash, &meta.suite_hash),
        ("suite_name", &old.suite_name, &meta.suite_name),
        ("shard", &old.shard, &meta.shard),
        (
            "cagebench_version",
            &old.cagebench_version,
            &meta.cagebench_version,
        ),
        ("git_commit", &old.git_commit, &meta.git_commit),
        ("git_dirty", &old.git_dirty, &meta.git_dirty),
    ] {
        if a != b {
            return Err(Error::Other(format!(
                "--resume: {}/meta.json has {field} = `{a}` but this run has `{b}`; use --force to start over",
                dir.display()
            )));
        }
    }
    let (runs, _) = rows::read_rows_lenient::<RunRow>(&dir.join(RUNS))?;
    let mut repeats: HashMap<&str, BTreeSet<usize>> = HashMap::new();
    for r in &runs {
        repeats
            .entry(r.case_id.as_str())
            .or_default()
            .insert(r.repeat);
    }
    let finished: BTreeSet<String> = repeats
        .iter()
        .filter(|(_, set)| set.len() == suite.repeats && set.iter().all(|&k| k < suite.repeats))
        .map(|(id, _)| id.to_string())
        .collect();
    // Keep exactly the rows of finished cases (one row per run: drop duplicates too).
    let mut seen = BTreeSet::new();
    let runs: Vec<RunRow> = runs
        .into_iter()
        .filter(|r| finished.contains(&r.case_id) && seen.insert((r.case_id.clone(), r.repeat)))
        .collect();
    let (pairs, _) = rows::read_rows_lenient::<PairRow>(&dir.join(PAIRS))?;
    let pairs: Vec<PairRow> = pairs
        .into_iter()
        .filter(|r| finished.contains(&r.case_id))
        .collect();
    let (comps, _) = rows::read_rows_lenient::<ComponentRow>(&dir.join(COMPONENTS))?;
    let comps: Vec<ComponentRow> = comps
        .into_iter()
        .filter(|r| finished.contains(&r.case_id))
        .collect();
    let passages_file = dir.join(PASSAGES);
    if passages_file.exists() {
        let (rows, _) = rows::read_rows_lenient::<PassageRow>(&passages_file)?;
        let rows: Vec<PassageRow> = rows
            .into_iter()
            .filter(|r| finished.contains(&r.case_id))
            .collect();
        rows::write_rows(
            &passages_file,
            &rows,
            &rows::header_of(&passage_rows::example_passage()),
        )?;
    }
    Results {
        runs,
        pairs,
        components: comps,
    }
    .write(dir)?;
    Ok((finished, Some(old)))
}

/// Progress on stderr: an indicatif bar on a terminal, plain lines otherwise.
struct Progress {
    mode: ProgressMode,
    total: usize,
    done: usize,
    start: Instant,
    bar: Option<indicatif::ProgressBar>,
}

fn human(secs: f64) -> String {
    if secs < 60.0 {
        format!("{secs:.1} s")
    } else if secs < 3600.0 {
        format!("{}m{:02}s", (secs / 60.0) as u64, (secs % 60.0) as u64)
    } else {
        format!(
            "{}h{:02}m",
            (secs / 3600.0) as u64,
            ((secs % 3600.0) / 60.0) as u64
        )
    }
}

impl Progress {
    fn new(mode: ProgressMode, total: usize) -> Progress {
        let mode = match mode {
            ProgressMode::Auto if std::io::stderr().is_terminal() => ProgressMode::Bar,
            ProgressMode::Auto => ProgressMode::Lines,
            m => m,
        };
        let bar = (mode == ProgressMode::Bar).then(|| {
            let b = indicatif::ProgressBar::new(total as u64);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "[{bar:30}] {pos}/{len} cases  {elapsed} elapsed  ETA {eta}  {msg}",
            ) {
                b.set_style(style.progress_chars("#>-"));
            }
            b
        });
        Progress {
            mode,
            total,
            done: 0,
            start: Instant::now(),
            bar,
        }
    }

    fn tick(&mut self, id: &str, failed: bool) {
        self.done += 1;
        if let Some(b) = &self.bar {
            let short: String = id.chars().take(48).collect();
            b.set_message(if failed {
                format!("FAILED {short}")
            } else {
                short
            });
            b.inc(1);
            return;
        }
        if self.mode != ProgressMode::Lines {
            return;
        }
        let el = self.start.elapsed().as_secs_f64();
        let eta = el / self.done as f64 * (self.total - self.done.min(self.total)) as f64;
        let mut e = std::io::stderr().lock();
        let _ = writeln!(
            e,
            "case {}/{} {} {id} ({} elapsed, ETA {})",
            self.done,
            self.total,
            if failed { "FAILED" } else { "done" },
            human(el),
            human(eta)
        );
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish();
        }
    }
}

/// Runs a suite with the given registry (methods, families, scene loader).
pub fn run_suite_with(opts: &RunOptions, registry: &Registry) -> Result<RunSummary> {
    let start = Instant::now();
    let suite = load_suite(&opts.suite)?;
    let (cases, total, shard) = select_cases(&suite, registry, opts.shard, &opts.only)?;
    let workers = opts
        .workers
        .unwrap_or_else(|| {
            if suite.timed {
                1
            } else {
                std::thread::available_parallelism()
                    .map(|n| n.get())
                    .unwrap_or(1)
            }
        })
        .max(1);
    let schedule = if workers == 1 {
        "sequential"
    } else {
        "parallel"
    };
    let timing_note = if workers == 1 {
        format!(
            "one case at a time; each build used {} thread(s); scene building not timed",
            suite.threads
        )
    } else {
        format!(
            "{workers} cases at a time: times include interference between concurrent cases and \
             are not comparable with sequential runs"
        )
    };
    let meta = Meta {
        cagebench_version: env!("CARGO_PKG_VERSION").to_string(),
        git_commit: rows::git_commit(),
        host: rows::host_name(),
        cpu: rows::cpu_model(),
        worker_threads: workers,
        build_threads: suite.threads,
        schedule: schedule.to_string(),
        timing_note,
        start_time: rows::now_utc(),
        suite_name: suite.name.clone(),
        suite_file: suite.file.clone(),
        suite_hash: suite.hash.clone(),
        repeats: suite.repeats,
        truth: suite.truth,
        cases_total: total,
        shard: shard.map(|s| s.to_string()).unwrap_or_default(),
        resumed_at: Vec::new(),
        merged_from: Vec::new(),
        hosts: Vec::new(),
        git_dirty: rows::git_dirty(),
        limits: Some(crate::limits::current()),
    };
    let (finished, old) = prepare_folder(opts, &suite, &meta)?;
    let meta = match old {
        Some(mut m) => {
            m.resumed_at.push(meta.start_time.clone());
            if m.schedule != meta.schedule || m.worker_threads != meta.worker_threads {
                m.schedule = "mixed".to_string();
                m.timing_note = format!("{}; resumed with: {}", m.timing_note, meta.timing_note);
            }
            m
        }
        None => meta,
    };
    rows::write_meta(&opts.out, &meta)?;

    let selected = cases.len();
    let mut pending: Vec<Case> = cases
        .into_iter()
        .filter(|c| !finished.contains(&c.id))
        .collect();
    let skipped = selected - pending.len();
    if let Some(k) = opts.max_cases {
        pending.truncate(k);
    }
    let ctx = Context {
        registry,
        scenes: pending
            .iter()
            .map(|c| (c.scene.spec.clone(), OnceLock::new()))
            .collect(),
        truths: pending
            .iter()
            .map(|c| (c.scene.spec.clone(), OnceLock::new()))
            .collect(),
    };
    let mut sink = Sink::open(&opts.out, suite.passages.is_some())?;
    let mut progress = Progress::new(opts.progress, pending.len());
    let mut runs_written = 0;
    let mut failed = 0;
    let mut run_count = 0;

    if workers == 1 {
        for case in &pending {
            let out = run_case(case, &suite, &ctx);
            sink.write(&out)?;
            runs_written += out.runs.len();
            failed += out.failed as usize;
            run_count += 1;
            progress.tick(&out.id, out.failed);
        }
    } else {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(workers)
            .build()
            .map_err(|e| Error::Other(format!("cannot start {workers} worker threads: {e}")))?;
        let stop = AtomicBool::new(false);
        let (tx, rx) = std::sync::mpsc::channel::<CaseOutput>();
        let mut write_error = None;
        std::thread::scope(|s| {
            let (pending, ctx, suite, stop) = (&pending, &ctx, &suite, &stop);
            s.spawn(move || {
                pool.install(|| {
                    pending.par_iter().for_each_with(tx, |tx, case| {
                        if !stop.load(Ordering::Relaxed) {
                            let _ = tx.send(run_case(case, suite, ctx));
                        }
                    })
                })
            });
            for out in rx {
                if write_error.is_some() {
                    continue;
                }
                if let Err(e) = sink.write(&out) {
                    stop.store(true, Ordering::Relaxed);
                    write_error = Some(e);
                    continue;
                }
                runs_written += out.runs.len();
                failed += out.failed as usize;
                run_count += 1;
                progress.tick(&out.id, out.failed);
            }
        });
        if let Some(e) = write_error {
            return Err(e);
        }
    }
    progress.finish();
    Ok(RunSummary {
        suite: suite.name.clone(),
        cases_total: total,
        cases_selected: selected,
        cases_skipped: skipped,
        cases_run: run_count,
        runs_written,
        cases_failed: failed,
        elapsed_s: start.elapsed().as_secs_f64(),
        schedule: schedule.to_string(),
    })
}

/// The parameters of a run row as a map (a convenience for callers of the library).
pub fn params_of(encoded: &str) -> BTreeMap<String, String> {
    decode_params(encoded)
}
