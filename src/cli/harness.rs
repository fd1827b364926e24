//! The harness commands: `run`, `merge`, `table`, `plot`, `compare`. Each `main_*` returns
//! the process exit code.

use crate::harness::case::Shard;
use crate::harness::run::{list_cases, run_suite, ProgressMode, RunOptions};
use crate::harness::table::Format;
use crate::harness::Registry;
use anyhow::Result;
use std::path::PathBuf;

/// `cagebench run SUITE --out DIR [--threads N] [--resume] [--force] [--shard K/N] [--list]`
#[derive(clap::Args, Clone, Debug)]
pub struct RunArgs {
    /// Suite file (see scenarios/suites/).
    pub suite: PathBuf,
    /// Result folder (runs.csv, pairs.csv, components.csv, meta.json).
    #[arg(long, required_unless_present = "list")]
    pub out: Option<PathBuf>,
    /// Cases run at once (default: 1 for a timed suite, every core otherwise).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Continue an interrupted run in the same folder: finished cases are kept and skipped.
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Replace the results in a non-empty folder.
    #[arg(long)]
    pub force: bool,
    /// Run shard K of N (default: from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Print the case ids (of the shard) one per line and exit.
    #[arg(long)]
    pub list: bool,
    /// Run only this case id (repeatable; e.g. one line of --list, for GNU parallel).
    #[arg(long = "case", value_name = "ID")]
    pub cases: Vec<String>,
    /// Plain progress lines even on a terminal.
    #[arg(long)]
    pub no_bar: bool,
}

pub fn main_run(args: &RunArgs, out: &mut String) -> Result<i32> {
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    if args.list {
        for c in list_cases(&args.suite, shard, &Registry::standard())? {
            out.push_str(&c.id);
            out.push('\n');
        }
        return Ok(0);
    }
    let out = args
        .out
        .clone()
        .ok_or_else(|| anyhow::anyhow!("run: --out DIR is required"))?;
    let mut opts = RunOptions::new(&args.suite, out);
    opts.workers = args
        .threads
        .map(|n| super::check_threads(n, "--threads"))
        .transpose()?;
    opts.resume = args.resume;
    opts.force = args.force;
    opts.shard = shard;
    opts.only = args.cases.clone();
    if args.no_bar {
        opts.progress = ProgressMode::Lines;
    }
    let s = run_suite(&opts)?;
    eprintln!(
        "suite {}: {} case(s) run, {} skipped (finished before), {} run rows written, {} failed; {:.1} s, {} -> {}",
        s.suite,
        s.cases_run,
        s.cases_skipped,
        s.runs_written,
        s.cases_failed,
        s.elapsed_s,
        s.schedule,
        opts.out.display()
    );
    Ok(if s.cases_failed > 0 { 1 } else { 0 })
}

/// `cagebench merge DIR... --out DIR [--force]`
#[derive(clap::Args, Clone, Debug)]
pub struct MergeArgs {
    /// Shard result folders.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    #[arg(long)]
    pub out: PathBuf,
    /// Replace the results in a non-empty output folder.
    #[arg(long)]
    pub force: bool,
}

pub fn main_merge(args: &MergeArgs) -> Result<i32> {
    let s = crate::harness::merge::merge(&args.dirs, &args.out, args.force)?;
    eprintln!(
        "merged {} folder(s): {} case(s), {} run rows{} -> {}",
        s.folders,
        s.cases,
        s.runs,
        if s.complete {
            ""
        } else {
            " (some shards missing)"
        },
        args.out.display()
    );
    Ok(0)
}

/// `cagebench table NAME DIR [--format markdown|latex|csv]`
#[derive(clap::Args, Clone, Debug)]
pub struct TableArgs {
    /// table1, table2, methods, delta, volume or passages.
    pub name: String,
    /// Result folder.
    pub dir: PathBuf,
    #[arg(long, value_enum, default_value = "markdown")]
    pub format: Format,
}

pub fn main_table(args: &TableArgs, out: &mut String) -> Result<i32> {
    out.push_str(&crate::harness::table::table(
        &args.name,
        &args.dir,
        args.format,
    )?);
    Ok(0)
}

/// `cagebench plot NAME DIR --out FILE.svg`
#[derive(clap::Args, Clone, Debug)]
pub struct PlotArgs {
    /// time-eps, components-eps, volume-eps, delta, time-completeness, volume-refine,
    /// volume-time or passages.
    pub name: String,
    /// Result folder.
    pub dir: PathBuf,
    #[arg(long)]
    pub out: PathBuf,
}

pub fn main_plot(args: &PlotArgs) -> Result<i32> {
    crate::harness::plot::plot(&args.name, &args.dir, &args.out)?;
    eprintln!("wrote {}", args.out.display());
    Ok(0)
}

/// `cagebench compare OLD NEW [--time-tolerance 1.25] [--min-time-ms 5] [--time-gate]`
#[derive(clap::Args, Clone, Debug)]
pub struct CompareArgs {
    /// Reference result folder.
    pub old: PathBuf,
    /// New result folder.
    pub new: PathBuf,
    /// Largest allowed ratio of median times, new / old.
    #[arg(long, default_value_t = 1.25, allow_hyphen_values = true)]
    pub time_tolerance: f64,
    /// Cases whose old median time is below this (ms) are not timed.
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub min_time_ms: f64,
    /// Fail on time ratios above the tolerance (default: time ratios are advisory, since a
    /// reference from another or a loaded machine says little about this one's speed).
    #[arg(long)]
    pub time_gate: bool,
}

/// Exit code of `compare` when nothing could be compared (different suites, no matching case,
/// an empty or unreadable folder).
pub const EXIT_NOTHING_COMPARED: i32 = 3;

/// Prints the markdown summary; exit 0 when at least one case was compared and nothing
/// regressed, 1 on a regression, 3 when nothing could be compared.
pub fn main_compare(args: &CompareArgs, out: &mut String) -> Result<i32> {
    use crate::harness::compare::CompareStatus;
    let opts = crate::harness::compare::CompareOptions {
        time_tolerance: args.time_tolerance,
        min_time_ms: args.min_time_ms,
        time_gate: args.time_gate,
    };
    opts.check()?;
    let o = match crate::harness::compare::compare_with(&args.old, &args.new, &opts) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: nothing compared: {e}");
            return Ok(EXIT_NOTHING_COMPARED);
        }
    };
    out.push_str(&o.markdown);
    Ok(match o.status {
        CompareStatus::Pass => 0,
        CompareStatus::Regressed => 1,
        CompareStatus::NothingCompared(why) => {
            eprintln!("error: nothing compared: {why}");
            EXIT_NOTHING_COMPARED
        }
    })
}
