//! The `cagebench` command line. One file per command group; `src/main.rs` only parses and
//! dispatches:
//! - [`catalog`]: `scenes`, `methods` (what can be asked for);
//! - [`scene`]: `show`, `render`, `export`, `export-log` (scenes and files);
//! - [`solve`]: `solve`, `query`, `witness` (answers on one scene);
//! - [`harness`]: `run`, `merge`, `table`, `plot`, `compare` (experiment suites);
//! - [`passages`]: `passages` (certified narrow-passage widths, issue 15).
//!
//! Every entry point writes its standard output into a `String` (written once at the end by
//! the binary, so that a closed pipe ends the program quietly) and returns the exit code.

pub mod catalog;
pub mod harness;
pub mod passages;
pub mod scene;
pub mod solve;

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};
use std::collections::BTreeMap;
use std::path::Path;

/// `writeln!` into the output buffer (a `String` cannot fail).
macro_rules! outln {
    ($out:expr, $($arg:tt)*) => {{ use std::fmt::Write as _; let _ = writeln!($out, $($arg)*); }};
}
pub(crate) use outln;

#[derive(Parser)]
#[command(
    name = "cagebench",
    version,
    about = "Certified path non-existence and caging for a rigid object in the plane"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// Raise or lower a resource limit, KEY=VALUE (repeatable; keys: discs, vertices,
    /// centres, cells, samples, cases, memory, coordinate; see ARCHITECTURE.md "Limits").
    #[arg(long = "limit", value_name = "KEY=VALUE", global = true)]
    pub limits: Vec<String>,
    /// The memory an input may be estimated to need, e.g. 16G (default 8G).
    #[arg(long, value_name = "SIZE", global = true)]
    pub max_memory: Option<String>,
}

#[derive(Subcommand)]
pub enum Command {
    /// List the scene families and their parameters with defaults.
    Scenes(catalog::ListArgs),
    /// List the methods and their parameters with defaults.
    Methods(catalog::ListArgs),
    /// Summarise a scene: disc counts, bounds, probes, designed truth.
    Show(scene::ShowArgs),
    /// Draw a scene as SVG (polygons, cover discs, the object at each probe), or with
    /// `--theta` the slice method's slice at that orientation (discs, free cells by component).
    Render(scene::RenderArgs),
    /// Run a method on a scene and answer every probe and probe pair.
    Solve(solve::SolveArgs),
    /// Write a scene: `.json` (the whole instance, itself a valid SCENE) or `.txt` (the plain
    /// ball model: obstacles, object discs with G at the origin, probes).
    Export(scene::ExportArgs),
    /// Turn a harness result folder into an OMPL benchmark log (Planner Arena).
    ExportLog(scene::ExportLogArgs),
    /// Run an experiment suite into a result folder.
    Run(harness::RunArgs),
    /// Merge shard result folders (their meta must agree).
    Merge(harness::MergeArgs),
    /// Print a table (table1, table2, methods, delta, volume, passages) computed from a result
    /// folder's CSVs.
    Table(harness::TableArgs),
    /// Draw a figure (time-eps, components-eps, volume-eps, delta, time-completeness,
    /// volume-refine, volume-time, passages) as SVG.
    Plot(harness::PlotArgs),
    /// Compare two result folders; exit 1 on a regression.
    Compare(harness::CompareArgs),
    /// Find a certified witness path (to a configuration, or an escape) and check it.
    Witness(solve::WitnessArgs),
    /// Ask one question: are two configurations disconnected, or is one caged?
    Query(solve::QueryArgs),
    /// Certified narrow-passage width intervals of probe pairs (and ways out), with the
    /// bottleneck of each.
    Passages(passages::PassagesArgs),
}

/// Runs one command; standard output goes into `out`, the result is the exit code.
pub fn run(cli: Cli, out: &mut String) -> Result<i32> {
    let mut limits = crate::limits::current();
    for kv in &cli.limits {
        limits.apply(kv).map_err(anyhow::Error::msg)?;
    }
    if let Some(m) = &cli.max_memory {
        limits
            .apply(&format!("memory={m}"))
            .map_err(|_| anyhow::anyhow!("--max-memory `{m}`: expected a size such as 16G"))?;
    }
    crate::limits::set(limits);
    match cli.command {
        Command::Scenes(a) => catalog::scenes(&a, out),
        Command::Methods(a) => catalog::methods(&a, out),
        Command::Show(a) => scene::show(&a, out),
        Command::Render(a) => scene::render(&a),
        Command::Export(a) => scene::export(&a),
        Command::ExportLog(a) => scene::export_log(&a),
        Command::Solve(a) => solve::solve(&a, out),
        Command::Witness(a) => solve::witness(&a, out),
        Command::Query(a) => solve::query(&a, out),
        Command::Passages(a) => passages::passages(&a, out),
        Command::Run(a) => harness::main_run(&a, out),
        Command::Merge(a) => harness::main_merge(&a),
        Command::Table(a) => harness::main_table(&a, out),
        Command::Plot(a) => harness::main_plot(&a),
        Command::Compare(a) => harness::main_compare(&a, out),
    }
}

/// The method flags shared by `solve`, `query` and `render`.
#[derive(Args, Clone)]
pub struct MethodArgs {
    /// Proving method (see `cagebench methods`).
    #[arg(long, default_value = "slice")]
    pub method: String,
    /// Slice method: `tight` (centred slices) or `paper` (the paper's slices).
    #[arg(long)]
    pub mode: Option<String>,
    /// Slice method: eps as a fraction of the smallest object disc radius.
    #[arg(long, conflicts_with = "slices", allow_hyphen_values = true)]
    pub eps_frac: Option<String>,
    /// Slice method: the number of slices (instead of --eps-frac).
    #[arg(long, allow_hyphen_values = true)]
    pub slices: Option<String>,
    /// Method parameter KEY=VALUE (repeatable; see `cagebench methods`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Threads the build (and the volume bounds, one component per thread) may use.
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
}

impl MethodArgs {
    /// The user's method parameters, as given (`--set` and the shorthand flags).
    pub fn given(&self) -> Result<BTreeMap<String, String>> {
        let mut g = BTreeMap::new();
        for kv in &self.set {
            let (k, v) = kv
                .split_once('=')
                .with_context(|| format!("--set `{kv}`: expected KEY=VALUE"))?;
            g.insert(k.trim().to_string(), v.trim().to_string());
        }
        for (k, v) in [
            ("mode", &self.mode),
            ("eps_frac", &self.eps_frac),
            ("slices", &self.slices),
        ] {
            if let Some(v) = v {
                g.insert(k.to_string(), v.clone());
            }
        }
        Ok(g)
    }

    /// `--threads`, checked: at least 1 and at most the machine's cores times 4.
    pub fn threads(&self) -> Result<usize> {
        check_threads(self.threads, "--threads")
    }
}

/// A thread count given on the command line: at least 1, at most 4 x the machine's cores.
pub fn check_threads(n: usize, flag: &str) -> Result<usize> {
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    if n == 0 {
        bail!("{flag} 0: must be at least 1");
    }
    if n > 4 * cores {
        bail!(
            "{flag} {n}: at most 4 x the {cores} core(s) of this machine ({})",
            4 * cores
        );
    }
    Ok(n)
}

/// `X,Y,THETA` of a pose flag, every part a finite number.
pub fn parse_pose(s: &str, flag: &str) -> Result<crate::geometry::Pose> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        bail!("{flag} `{s}`: expected x,y,theta");
    }
    let mut v = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        v[k] = p
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .with_context(|| format!("{flag} `{s}`: `{p}` is not a finite number"))?;
    }
    Ok(crate::geometry::Pose::new(v[0], v[1], v[2]))
}

/// Writes a file, creating its folder.
pub fn write_file(path: &str, text: &str) -> Result<()> {
    if let Some(dir) = Path::new(path).parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create folder {}", dir.display()))?;
        }
    }
    std::fs::write(path, text).with_context(|| format!("cannot write {path}"))
}

/// Pretty JSON into the output; exit code 0.
pub fn print_json<T: serde::Serialize>(out: &mut String, v: &T) -> Result<i32> {
    outln!(out, "{}", serde_json::to_string_pretty(v)?);
    Ok(0)
}
