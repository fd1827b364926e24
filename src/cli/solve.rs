//! `solve`, `query`, `witness`: answers on one scene.

use super::scene::{ompl_solution_report, print_solution_line};
use super::{outln, parse_pose, print_json, write_file, MethodArgs};
use crate::families::load_scene;
use crate::method::{cage_verdict, pair_verdict, Location};
use crate::solve::{method, solve as run_solve, SolveOptions};
use crate::truth::{
    find_escape, find_path, score, truth_table, Geometry, TruthOptions, WitnessOptions,
};
use anyhow::{bail, Result};

#[derive(clap::Args, Clone)]
pub struct SolveArgs {
    pub scene: String,
    #[command(flatten)]
    pub method: MethodArgs,
    /// Skip volume bounds.
    #[arg(long)]
    pub no_volumes: bool,
    /// Also compute the truth table (witness paths, designed truth) and score the run.
    #[arg(long)]
    pub truth: bool,
    /// Seed of the witness searches behind --truth.
    #[arg(long, default_value_t = 1)]
    pub truth_seed: u64,
    /// Only these probe pairs for the truth table and the score (`a-b,c-d`; default: the
    /// scene's `queries`, else every pair).
    #[arg(long, value_name = "A-B,...")]
    pub pairs: Option<String>,
    /// Print every resolved parameter, not only the ones given.
    #[arg(long)]
    pub verbose: bool,
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args, Clone)]
pub struct WitnessArgs {
    pub scene: String,
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,THETA")]
    pub from: String,
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "X,Y,THETA",
        conflicts_with = "escape",
        required_unless_present = "escape"
    )]
    pub to: Option<String>,
    /// Search an escape to infinity instead of a path to --to.
    #[arg(long)]
    pub escape: bool,
    /// `ball` or `polygons` (default: polygons where the scene has them, else ball).
    #[arg(long)]
    pub geometry: Option<String>,
    /// Clearance delta: the path must keep clearance above it all along (the object grown by
    /// delta; a checked path proves the passage is wider than delta).
    #[arg(
        long,
        default_value_t = 0.0,
        value_name = "DELTA",
        allow_hyphen_values = true
    )]
    pub clearance: f64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Wall-time budget of the search, in seconds.
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub max_time: f64,
    /// Iteration budget of the search.
    #[arg(long, default_value_t = 200_000)]
    pub max_iterations: usize,
    /// Draw the path into this SVG file.
    #[arg(long)]
    pub svg: Option<String>,
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args, Clone)]
pub struct QueryArgs {
    pub scene: String,
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "X,Y,THETA",
        requires = "to",
        conflicts_with = "caged"
    )]
    pub from: Option<String>,
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,THETA")]
    pub to: Option<String>,
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,THETA")]
    pub caged: Option<String>,
    #[command(flatten)]
    pub method: MethodArgs,
    #[arg(long)]
    pub json: bool,
}

pub fn solve(a: &SolveArgs, out: &mut String) -> Result<i32> {
    let threads = a.method.threads()?;
    let given = a.method.given()?;
    let mut s = load_scene(&a.scene)?;
    if let Some(p) = &a.pairs {
        s.queries = crate::interop::parse_pairs(p, &s)?;
    }
    if let Some(g) = given
        .get("grow")
        .filter(|g| g.trim().parse::<f64>().is_ok_and(|x| x != 0.0))
    {
        if a.truth {
            bail!(
                "--truth with --set grow={g}: the truth table's witnesses are for the object as \
                 given, so a build for the grown object cannot be scored against them (a true \
                 certificate would count as a violation); leave out --truth, or use \
                 `cagebench passages` for passage widths"
            );
        }
    }
    let m = method(&a.method.method)?;
    let opts = SolveOptions {
        threads,
        volumes: !a.no_volumes,
    };
    let run = run_solve(&s, m.as_ref(), &given, &opts)?;
    let r = &run.report;
    let scored = a.truth.then(|| {
        let mut topts = TruthOptions::default();
        topts.witness.seed = a.truth_seed;
        let table = truth_table(&s, &topts);
        let sc = score(r, &table);
        (table, sc)
    });
    let solution = ompl_solution_report(&a.scene)?;
    if a.json {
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
    print_solution_line(solution.as_ref(), out);
    let t = |k: &str| r.timing_ms.get(k).copied().unwrap_or(0.0);
    outln!(
        out,
        "{} on {}: {} components among the probes, {:.2} ms (build {:.2}, queries {:.2}, volumes {}) on {} thread(s)",
        r.method,
        r.scene,
        r.components_found,
        t("total"),
        t("build"),
        t("query"),
        if a.no_volumes {
            "skipped".to_string()
        } else {
            format!("{:.2}", t("volume"))
        },
        threads
    );
    outln!(
        out,
        "  params: {}",
        params_line(&r.params, &given, a.verbose)
    );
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
    let bound = |v: Option<f64>| v.map(|v| format!("{v:.1}")).unwrap_or("-".into());
    for c in &r.components {
        outln!(
            out,
            "  component {:<6} {:<9} probes {:?} volume [{}, {}] (area x radians)",
            c.id,
            if c.bounded { "bounded" } else { "unbounded" },
            c.probes,
            bound(c.volume_lower),
            bound(c.volume_upper),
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
    Ok(0)
}

/// The parameters the user gave first, then (with `verbose`) every other resolved one, else
/// how many there are.
fn params_line<V: std::fmt::Display>(
    all: &std::collections::BTreeMap<String, V>,
    given: &std::collections::BTreeMap<String, String>,
    verbose: bool,
) -> String {
    let mut parts: Vec<String> = all
        .iter()
        .filter(|(k, _)| given.contains_key(*k))
        .map(|(k, v)| format!("{k}={v}"))
        .collect();
    if parts.is_empty() {
        parts.push("defaults".into());
    }
    let rest: Vec<String> = all
        .iter()
        .filter(|(k, _)| !given.contains_key(*k))
        .map(|(k, v)| format!("{k}={v}"))
        .collect();
    if rest.is_empty() {
        parts.join(", ")
    } else if verbose {
        format!("{}; resolved: {}", parts.join(", "), rest.join(", "))
    } else {
        format!(
            "{} (+{} resolved: --verbose or --json)",
            parts.join(", "),
            rest.len()
        )
    }
}

pub fn witness(a: &WitnessArgs, out: &mut String) -> Result<i32> {
    let from = parse_pose(&a.from, "--from")?;
    let to = a.to.as_ref().map(|t| parse_pose(t, "--to")).transpose()?;
    if !(a.max_time.is_finite() && a.max_time > 0.0) {
        bail!(
            "--max-time {}: must be a positive number of seconds",
            a.max_time
        );
    }
    let s = load_scene(&a.scene)?;
    let geometry: Geometry = match &a.geometry {
        Some(g) => g.parse().map_err(|e| anyhow::anyhow!("--geometry: {e}"))?,
        None if s.has_polygons() => Geometry::Polygons,
        None => Geometry::Ball,
    };
    if !(a.clearance.is_finite() && a.clearance >= 0.0) {
        bail!("--clearance {}: must be a finite number >= 0", a.clearance);
    }
    let wopts = WitnessOptions::default()
        .with_clearance(a.clearance)
        .with_seed(a.seed)
        .with_max_time(a.max_time)
        .with_max_iterations(a.max_iterations);
    let result = match (a.escape, to) {
        (true, _) => find_escape(&s, &from, geometry, &wopts),
        (false, Some(to)) => find_path(&s, &from, &to, geometry, &wopts),
        (false, None) => bail!("witness needs --to or --escape"),
    };
    if let Some(path) = &a.svg {
        let title = format!(
            "{}: {} witness for the {} ({} poses, {})",
            s.name,
            if a.escape { "escape" } else { "path" },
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
            &crate::render::render_path(&s, &result.poses(), &title),
        )?;
        eprintln!("wrote {path}");
    }
    if a.json {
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
    Ok(0)
}

pub fn query(a: &QueryArgs, out: &mut String) -> Result<i32> {
    // Parse the configurations before any work.
    let caged = a
        .caged
        .as_ref()
        .map(|c| parse_pose(c, "--caged"))
        .transpose()?;
    let from = a
        .from
        .as_ref()
        .map(|c| parse_pose(c, "--from"))
        .transpose()?;
    let to = a.to.as_ref().map(|c| parse_pose(c, "--to")).transpose()?;
    let threads = a.method.threads()?;
    let given = a.method.given()?;
    let s = load_scene(&a.scene)?;
    let m = method(&a.method.method)?;
    let opts = SolveOptions {
        threads,
        volumes: false,
    };
    let run = run_solve(&s, m.as_ref(), &given, &opts)?;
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
    if a.json {
        return print_json(out, &value);
    }
    outln!(out, "{}", value["verdict"].as_str().unwrap_or("?"));
    Ok(0)
}

fn component_of(l: Location) -> Option<usize> {
    match l {
        Location::Component(c) => Some(c),
        Location::Collision => None,
    }
}
