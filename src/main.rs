//! The `cagebench` command line: a thin edge over the library.

use anyhow::{bail, Context, Result};
use cagebench::families::{families, load_scene};
use cagebench::geometry::Pose;
use cagebench::method::{cage_verdict, pair_verdict};
use cagebench::solve::{method, methods, solve, SolveOptions};
use cagebench::summary::SceneSummary;
use cagebench::truth::{
    find_escape, find_path, score, truth_table, Geometry, TruthOptions, WitnessOptions,
};
use clap::{Args, Parser, Subcommand};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

/// Output is collected and written once at the end, so that a closed pipe (`| head`) ends the
/// program quietly instead of with a panic.
macro_rules! outln {
    ($out:expr, $($arg:tt)*) => {{ let _ = writeln!($out, $($arg)*); }};
}
macro_rules! outp {
    ($out:expr, $($arg:tt)*) => {{ let _ = write!($out, $($arg)*); }};
}

#[derive(Parser)]
#[command(
    name = "cagebench",
    version,
    about = "Certified path non-existence and caging for a rigid object in the plane"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args, Clone)]
struct MethodArgs {
    /// Proving method (see `cagebench methods`).
    #[arg(long, default_value = "slice")]
    method: String,
    /// Slice method: `tight` (centred slices) or `paper` (the paper's slices).
    #[arg(long)]
    mode: Option<String>,
    /// Slice method: eps as a fraction of the smallest object disc radius.
    #[arg(long, conflicts_with = "slices")]
    eps_frac: Option<String>,
    /// Slice method: the number of slices (instead of --eps-frac).
    #[arg(long)]
    slices: Option<String>,
    /// Method parameter KEY=VALUE (repeatable; see `cagebench methods`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Threads the build (and the volume bounds, one component per thread) may use.
    #[arg(long, default_value_t = 1)]
    threads: usize,
}

impl MethodArgs {
    fn given(&self) -> Result<BTreeMap<String, String>> {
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
}

#[derive(Subcommand)]
enum Command {
    /// List the scene families and their parameters with defaults.
    Scenes {
        #[arg(long)]
        json: bool,
    },
    /// List the methods and their parameters with defaults.
    Methods {
        #[arg(long)]
        json: bool,
    },
    /// Summarise a scene: disc counts, bounds, probes, designed truth.
    Show {
        /// `family[:key=value,...]` or a scene file.
        scene: String,
        #[arg(long)]
        json: bool,
    },
    /// Draw a scene as SVG (polygons, cover discs, the object at each probe), or with
    /// `--theta` the slice method's slice at that orientation (discs, free cells by component).
    Render {
        scene: String,
        #[arg(long)]
        out: String,
        /// Draw the slice containing this orientation (radians) instead of the scene.
        #[arg(long)]
        theta: Option<f64>,
        #[command(flatten)]
        method: MethodArgs,
    },
    /// Run a method on a scene and answer every probe and probe pair.
    Solve {
        scene: String,
        #[command(flatten)]
        method: MethodArgs,
        /// Skip volume bounds.
        #[arg(long)]
        no_volumes: bool,
        /// Also compute the truth table (witness paths, designed truth) and score the run.
        #[arg(long)]
        truth: bool,
        /// Seed of the witness searches behind --truth.
        #[arg(long, default_value_t = 1)]
        truth_seed: u64,
        #[arg(long)]
        json: bool,
    },
    /// Write a scene: `.json` (the whole instance, itself a valid SCENE) or `.txt` (the plain
    /// ball model: obstacles, object discs with G at the origin, probes).
    Export {
        scene: String,
        #[arg(long)]
        out: String,
    },
    /// Turn a harness result folder into an OMPL benchmark log (Planner Arena).
    ExportLog {
        dir: String,
        #[arg(long)]
        out: String,
    },
    /// Run an experiment suite into a result folder.
    Run(cagebench::harness::cli::RunArgs),
    /// Merge shard result folders (their meta must agree).
    Merge(cagebench::harness::cli::MergeArgs),
    /// Print a table (table1, table2, methods, delta, volume) computed from a result folder's CSVs.
    Table(cagebench::harness::cli::TableArgs),
    /// Draw a figure (time-eps, components-eps, volume-eps, delta, time-completeness, volume-refine, volume-time) as SVG.
    Plot(cagebench::harness::cli::PlotArgs),
    /// Compare two result folders; exit 1 on a regression.
    Compare(cagebench::harness::cli::CompareArgs),
    /// Find a certified witness path (to a configuration, or an escape) and check it.
    Witness {
        scene: String,
        #[arg(long, allow_hyphen_values = true, value_name = "X,Y,THETA")]
        from: String,
        #[arg(
            long,
            allow_hyphen_values = true,
            value_name = "X,Y,THETA",
            conflicts_with = "escape",
            required_unless_present = "escape"
        )]
        to: Option<String>,
        /// Search an escape to infinity instead of a path to --to.
        #[arg(long)]
        escape: bool,
        /// `ball` or `polygons` (default: polygons where the scene has them, else ball).
        #[arg(long)]
        geometry: Option<String>,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Wall-time budget of the search, in seconds.
        #[arg(long, default_value_t = 5.0)]
        max_time: f64,
        /// Iteration budget of the search.
        #[arg(long, default_value_t = 200_000)]
        max_iterations: usize,
        /// Draw the path into this SVG file.
        #[arg(long)]
        svg: Option<String>,
        #[arg(long)]
        json: bool,
    },
    /// Ask one question: are two configurations disconnected, or is one caged?
    Query {
        scene: String,
        #[arg(
            long,
            allow_hyphen_values = true,
            value_name = "X,Y,THETA",
            requires = "to",
            conflicts_with = "caged"
        )]
        from: Option<String>,
        #[arg(long, allow_hyphen_values = true, value_name = "X,Y,THETA")]
        to: Option<String>,
        #[arg(long, allow_hyphen_values = true, value_name = "X,Y,THETA")]
        caged: Option<String>,
        #[command(flatten)]
        method: MethodArgs,
        #[arg(long)]
        json: bool,
    },
}

fn parse_pose(s: &str, flag: &str) -> Result<Pose> {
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
    Ok(Pose::new(v[0], v[1], v[2]))
}

fn write_file(path: &str, text: &str) -> Result<()> {
    if let Some(dir) = Path::new(path).parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create folder {}", dir.display()))?;
        }
    }
    std::fs::write(path, text).with_context(|| format!("cannot write {path}"))
}

fn print_json<T: serde::Serialize>(out: &mut String, v: &T) -> Result<i32> {
    outln!(out, "{}", serde_json::to_string_pretty(v)?);
    Ok(0)
}

fn run(cli: Cli, out: &mut String) -> Result<i32> {
    match cli.command {
        Command::Run(a) => return cagebench::harness::cli::main_run(&a),
        Command::Merge(a) => return cagebench::harness::cli::main_merge(&a),
        Command::Table(a) => return cagebench::harness::cli::main_table(&a),
        Command::Plot(a) => return cagebench::harness::cli::main_plot(&a),
        Command::Compare(a) => return cagebench::harness::cli::main_compare(&a),
        Command::Scenes { json } => {
            let fams = families();
            if json {
                let v: Vec<serde_json::Value> = fams
                    .iter()
                    .map(|f| {
                        serde_json::json!({
                            "name": f.name(),
                            "description": f.description(),
                            "parameters": f.parameters(),
                        })
                    })
                    .collect();
                return print_json(out, &v);
            }
            for f in fams {
                outln!(out, "{}: {}", f.name(), f.description());
                for p in f.parameters() {
                    outln!(out, "    {:<10} default {:<8} {}", p.key, p.default, p.doc);
                }
            }
        }
        Command::Methods { json } => {
            let ms = methods();
            if json {
                let v: Vec<serde_json::Value> = ms
                    .iter()
                    .map(|m| {
                        serde_json::json!({
                            "name": m.name(),
                            "description": m.description(),
                            "parameters": m.parameters(),
                        })
                    })
                    .collect();
                return print_json(out, &v);
            }
            for m in ms {
                outln!(out, "{}: {}", m.name(), m.description());
                for p in m.parameters() {
                    let d = p
                        .default
                        .map(|d| d.to_string())
                        .unwrap_or_else(|| "(derived)".to_string());
                    outln!(out, "    {:<12} default {:<10} {}", p.key, d, p.doc);
                }
            }
        }
        Command::Export { scene, out: path } => {
            let s = load_scene(&scene)?;
            let text = if path.ends_with(".json") {
                cagebench::interop::export::export_json(&s)?
            } else if path.ends_with(".txt") {
                cagebench::interop::export::export_txt(&s)
            } else {
                bail!("--out {path}: expected a .json or .txt file name");
            };
            write_file(&path, &text)?;
            eprintln!("wrote {path}");
        }
        Command::ExportLog { dir, out: path } => {
            let text = cagebench::interop::ompl_log::export_log(Path::new(&dir))?;
            write_file(&path, &text)?;
            eprintln!("wrote {path}");
        }
        Command::Show { scene, json } => {
            let s = load_scene(&scene)?;
            let summary = SceneSummary::of(&s);
            let solution = ompl_solution_report(&scene)?;
            if json {
                let mut v = serde_json::to_value(&summary)?;
                if let Some(rep) = &solution {
                    v["ompl_solution"] = serde_json::to_value(rep)?;
                }
                return print_json(out, &v);
            }
            outp!(out, "{}", summary.to_text());
            if let Some(rep) = &solution {
                outln!(
                    out,
                    "  OMPL solution {}: {} poses; witness for the polygons {}, for the ball model {}",
                    rep.file,
                    rep.poses,
                    rep.polygons.valid,
                    rep.ball.valid
                );
            }
        }
        Command::Render {
            scene,
            out: path,
            theta,
            method: margs,
        } => {
            let s = load_scene(&scene)?;
            let svg = match theta {
                None => cagebench::render::render_scene(&s),
                Some(t) => {
                    if margs.method != "slice" {
                        bail!("render --theta draws a slice of the slice method; --method {} has no slices", margs.method);
                    }
                    if !t.is_finite() {
                        bail!("--theta {t}: must be a finite number");
                    }
                    let sol =
                        cagebench::slice::build_slice_solution(&s, &margs.given()?, margs.threads)?;
                    cagebench::render::render_slice(&s, &sol.slice_view(t))
                }
            };
            write_file(&path, &svg)?;
            eprintln!("wrote {path}");
        }
        Command::Solve {
            scene,
            method: margs,
            no_volumes,
            truth,
            truth_seed,
            json,
        } => {
            let s = load_scene(&scene)?;
            let m = method(&margs.method)?;
            let opts = SolveOptions {
                threads: margs.threads,
                volumes: !no_volumes,
            };
            let run = solve(&s, m.as_ref(), &margs.given()?, &opts)?;
            let r = &run.report;
            let scored = truth.then(|| {
                let mut topts = TruthOptions::default();
                topts.witness.seed = truth_seed;
                let table = truth_table(&s, &topts);
                let sc = score(r, &table);
                (table, sc)
            });
            let solution = ompl_solution_report(&scene)?;
            if json {
                let mut v = serde_json::to_value(r)?;
                if let Some((table, sc)) = &scored {
                    v["truth"] = serde_json::to_value(table)?;
                    v["score"] = serde_json::to_value(sc)?;
                }
                if let Some(rep) = &solution {
                    v["ompl_solution"] = serde_json::to_value(rep)?;
                }
                return print_json(out, &v);
            }
            if let Some(rep) = &solution {
                outln!(
                    out,
                    "  OMPL solution {}: {} poses; witness for the polygons {}, for the ball model {}",
                    rep.file,
                    rep.poses,
                    rep.polygons.valid,
                    rep.ball.valid
                );
            }
            outln!(
                out,
                "{} on {}: {} components among the probes, {:.2} ms (build {:.2} ms)",
                r.method,
                r.scene,
                r.components_found,
                r.timing_ms["total"],
                r.timing_ms["build"]
            );
            let p: Vec<String> = r.params.iter().map(|(k, v)| format!("{k}={v}")).collect();
            outln!(out, "  params: {}", p.join(", "));
            for p in &r.probes {
                outln!(
                    out,
                    "  probe {:<12} region {:<8} {:<12} component {}",
                    p.name,
                    p.region.as_deref().unwrap_or("-"),
                    p.verdict.to_string(),
                    p.component.map(|c| c.to_string()).unwrap_or("-".into())
                );
            }
            for c in &r.components {
                outln!(
                    out,
                    "  component {:<6} {:<9} probes {:?} volume [{}, {}]",
                    c.id,
                    if c.bounded { "bounded" } else { "unbounded" },
                    c.probes,
                    c.volume_lower
                        .map(|v| format!("{v:.1}"))
                        .unwrap_or("-".into()),
                    c.volume_upper
                        .map(|v| format!("{v:.1}"))
                        .unwrap_or("-".into()),
                );
            }
            if let Some((table, sc)) = &scored {
                outln!(
                    out,
                    "  score: {} soundness violations, completeness {}, components true {}; truth table {:.0} ms",
                    sc.soundness_violations,
                    sc.completeness.map(|c| format!("{c:.3}")).unwrap_or("-".into()),
                    sc.components_true.map(|c| c.to_string()).unwrap_or("-".into()),
                    table.time_ms
                );
                for v in &sc.violations {
                    outln!(out, "  VIOLATION: {v}");
                }
                for c in &table.conflicts {
                    outln!(out, "  truth conflict: {c}");
                }
            }
        }
        Command::Witness {
            scene,
            from,
            to,
            escape,
            geometry,
            seed,
            max_time,
            max_iterations,
            svg,
            json,
        } => {
            let a = parse_pose(&from, "--from")?;
            let b = to.map(|t| parse_pose(&t, "--to")).transpose()?;
            if !(max_time.is_finite() && max_time > 0.0) {
                bail!("--max-time {max_time}: must be a positive number of seconds");
            }
            let s = load_scene(&scene)?;
            let geometry: Geometry = match geometry {
                Some(g) => g.parse().map_err(|e| anyhow::anyhow!("--geometry: {e}"))?,
                None if s.has_polygons() => Geometry::Polygons,
                None => Geometry::Ball,
            };
            let wopts = WitnessOptions::default()
                .with_seed(seed)
                .with_max_time(max_time)
                .with_max_iterations(max_iterations);
            let result = match (escape, b) {
                (true, _) => find_escape(&s, &a, geometry, &wopts),
                (false, Some(b)) => find_path(&s, &a, &b, geometry, &wopts),
                (false, None) => bail!("witness needs --to or --escape"),
            };
            if let Some(path) = &svg {
                let title = format!(
                    "{}: {} witness for the {} ({} poses, {})",
                    s.name,
                    if escape { "escape" } else { "path" },
                    geometry,
                    result.path.len(),
                    if result.is_witness() {
                        "checked"
                    } else {
                        "NOT a witness"
                    }
                );
                write_file(
                    path,
                    &cagebench::render::render_path(&s, &result.poses(), &title),
                )?;
                eprintln!("wrote {path}");
            }
            if json {
                return print_json(out, &result);
            }
            outln!(
                out,
                "found {}, checked {}, {} poses, {} iterations, {:.1} ms{}",
                result.found,
                result.checked,
                result.path.len(),
                result.iterations,
                result.time_ms,
                result
                    .failure
                    .as_ref()
                    .map(|f| format!(" ({f})"))
                    .unwrap_or_default()
            );
        }
        Command::Query {
            scene,
            from,
            to,
            caged,
            method: margs,
            json,
        } => {
            // Parse the configurations before any work.
            let caged = caged.map(|c| parse_pose(&c, "--caged")).transpose()?;
            let from = from.map(|c| parse_pose(&c, "--from")).transpose()?;
            let to = to.map(|c| parse_pose(&c, "--to")).transpose()?;
            let s = load_scene(&scene)?;
            let m = method(&margs.method)?;
            let opts = SolveOptions {
                threads: margs.threads,
                volumes: false,
            };
            let run = solve(&s, m.as_ref(), &margs.given()?, &opts)?;
            let sol = run.solution.as_ref();
            let value = if let Some(pose) = caged {
                let loc = sol.locate(&pose);
                serde_json::json!({
                    "question": "caged",
                    "verdict": cage_verdict(sol, loc),
                    "configuration": pose.to_array(),
                    "component": component_of(loc),
                    "method": run.report.method,
                    "params": run.report.params,
                })
            } else {
                let (Some(a), Some(b)) = (from, to) else {
                    bail!("query needs --from and --to, or --caged");
                };
                let (la, lb) = (sol.locate(&a), sol.locate(&b));
                serde_json::json!({
                    "question": "path",
                    "verdict": pair_verdict(la, lb),
                    "from": a.to_array(),
                    "to": b.to_array(),
                    "components": [component_of(la), component_of(lb)],
                    "method": run.report.method,
                    "params": run.report.params,
                })
            };
            if json {
                return print_json(out, &value);
            }
            outln!(out, "{}", value["verdict"].as_str().unwrap_or("?"));
        }
    }
    Ok(0)
}

/// For an OMPL.app problem with a `.path` beside it: that path checked as a witness.
fn ompl_solution_report(
    spec: &str,
) -> Result<Option<cagebench::interop::ompl_problem::SolutionReport>> {
    if !spec.ends_with(".cfg") {
        return Ok(None);
    }
    let problem = cagebench::interop::ompl_problem::load_ompl_problem(Path::new(spec), None)?;
    Ok(cagebench::interop::ompl_problem::check_solution(&problem))
}

fn component_of(l: cagebench::method::Location) -> Option<usize> {
    match l {
        cagebench::method::Location::Component(c) => Some(c),
        cagebench::method::Location::Collision => None,
    }
}

fn flush(out: &str) {
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout
        .write_all(out.as_bytes())
        .and_then(|_| stdout.flush())
    {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("error: cannot write to stdout: {e}");
            std::process::exit(2);
        }
    }
}

fn main() {
    let cli = Cli::parse();
    let mut out = String::new();
    let result = run(cli, &mut out);
    flush(&out);
    match result {
        Ok(0) => {}
        Ok(code) => std::process::exit(code),
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::exit(2);
        }
    }
}
