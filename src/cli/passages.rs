//! `passages`: certified narrow-passage width intervals of a scene's probe pairs (issue 15,
//! METHOD.md section 3 "Narrow passages").
//!
//! `cagebench passages SCENE [--method M] [--set K=V]... [--pairs a:b,...] [--escape]
//! [--json] [--svg F] [--threads N] [--bisection]`
//!
//! Text: one line per pair, `a - b  [lower, upper]  designed=..  bottleneck slice k at
//! (x, y, theta rad)`, widths in the scene's length units (clearances of the ball model).
//! `--json`: the whole report. `--svg F`: the narrowest bottleneck, drawn on the slice at its
//! orientation (slice method) or on the scene, with the object posed there.

use super::{outln, print_json, write_file, MethodArgs};
use crate::families::load_scene;
use crate::harness::passages::{compute, narrowest, parse_pairs, status_word};
use crate::passages::{PairStatus, PairWidth, PassageOptions, PassagesReport};
use crate::scene::Scene;
use anyhow::{bail, Result};

#[derive(clap::Args, Clone)]
pub struct PassagesArgs {
    /// `family[:key=value,...]` or a scene file.
    pub scene: String,
    #[command(flatten)]
    pub method: MethodArgs,
    /// Probe pairs, `a:b,c:d` (default: every pair of probes).
    #[arg(long)]
    pub pairs: Option<String>,
    /// Also each probe's way out (pair `probe - infinity`).
    #[arg(long)]
    pub escape: bool,
    #[arg(long)]
    pub json: bool,
    /// Draw the narrowest bottleneck into this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<String>,
    /// Slice method: bisection by repeated builds instead of the one-build filtration.
    #[arg(long)]
    pub bisection: bool,
    /// Geometry the lower bound's witnesses are checked against: `ball` (default; the
    /// interval is then the ball model's) or `polygons` (the lower bound then holds for the
    /// real geometry too).
    #[arg(long, value_name = "GEOMETRY")]
    pub lower_geometry: Option<String>,
}

/// The options of a `passages` command line, checked against the scene.
pub fn options(a: &PassagesArgs, scene: &Scene) -> Result<PassageOptions> {
    let params = a.method.given()?;
    if params.contains_key("grow") {
        bail!("--set grow=..: passages sets `grow` itself (the bisection grows the object)");
    }
    let pairs = match &a.pairs {
        Some(text) => Some(parse_pairs(scene, text)?),
        None => None,
    };
    if a.bisection && a.method.method != "slice" {
        bail!(
            "--bisection: only the slice method has a one-build filtration to replace; \
             --method {} always bisects",
            a.method.method
        );
    }
    let lower_geometry = match &a.lower_geometry {
        Some(g) => g
            .parse()
            .map_err(|e| anyhow::anyhow!("--lower-geometry: {e}"))?,
        None => crate::truth::Geometry::Ball,
    };
    Ok(PassageOptions {
        method: a.method.method.clone(),
        params,
        pairs,
        lower_geometry,
        escape: a.escape,
        force_bisection: a.bisection,
        threads: a.method.threads()?,
        ..Default::default()
    })
}

fn num(x: Option<f64>) -> String {
    match x {
        Some(v) => format!("{v:.6}"),
        None => "?".to_string(),
    }
}

/// One pair's text line (see the module doc).
pub fn pair_line(p: &PairWidth) -> String {
    let head = format!("{} - {}", p.a, p.b);
    let designed = p
        .designed_width
        .map(|d| format!("  designed={d:.6}"))
        .unwrap_or_default();
    match p.status {
        PairStatus::Interval => {
            let bottleneck = match &p.bottleneck {
                Some(b) => format!(
                    "  bottleneck {}at ({:.4}, {:.4}, {:.4} rad) [{}]",
                    b.slice.map(|k| format!("slice {k} ")).unwrap_or_default(),
                    b.x,
                    b.y,
                    b.theta,
                    b.kind
                ),
                None => String::new(),
            };
            format!(
                "{head}  [{}, {}]{designed}{bottleneck}  (upper: {}; this pair {:.1} ms)",
                num(p.width_lower),
                num(p.width_upper),
                p.upper_source,
                p.time_ms
            )
        }
        s => format!("{head}  {}{designed}", status_word(s)),
    }
}

/// The text report: a header, one line per pair, the time split.
pub fn report_text(r: &PassagesReport) -> String {
    let mut out = String::new();
    // The upper bound is certified for the ball model, which bounds the polygons' width too;
    // the lower bound's witness is checked against the geometry the run names.
    let lower = match r.settings.get("lower_geometry") {
        Some(crate::method::ParamValue::Str(g)) if g == "polygons" => {
            "witness checked on the polygons"
        }
        _ => "witness checked on the ball model",
    };
    outln!(
        out,
        "{}: narrow passages by {} ({} build(s)); widths are clearances in scene units, \
         [lower = {lower}, upper = certified for the ball model, so for the polygons too]",
        r.scene,
        r.method,
        r.builds
    );
    let settings: Vec<String> = r.settings.iter().map(|(k, v)| format!("{k}={v}")).collect();
    outln!(out, "  settings: {}", settings.join(" "));
    for p in &r.pairs {
        outln!(out, "  {}", pair_line(p));
    }
    outln!(
        out,
        "  time: upper bounds {:.1} ms, lower bounds {:.1} ms, total {:.1} ms",
        r.upper_ms,
        r.lower_ms,
        r.time_ms
    );
    out
}

pub fn passages(a: &PassagesArgs, out: &mut String) -> Result<i32> {
    let scene = load_scene(&a.scene)?;
    let opts = options(a, &scene)?;
    let report = compute(&scene, &opts)?;
    if let Some(file) = &a.svg {
        let Some(p) = narrowest(&report) else {
            bail!("--svg {file}: no pair has a bottleneck to draw (no interval was found)");
        };
        let b = p.bottleneck.as_ref().expect("narrowest has a bottleneck");
        let pose = crate::geometry::Pose::new(b.x, b.y, b.theta);
        let caption = format!(
            "{}: narrowest passage {} - {}, width in [{}, {}], bottleneck ({:.4}, {:.4}, {:.4} rad), {}",
            scene.name,
            p.a,
            p.b,
            num(p.width_lower),
            num(p.width_upper),
            b.x,
            b.y,
            b.theta,
            b.kind
        );
        let svg = if opts.method == "slice" {
            let sol = crate::slice::build_slice_solution(&scene, &opts.params, opts.threads)?;
            crate::render::render_bottleneck(
                &scene,
                Some(&sol.slice_view(b.theta)),
                &pose,
                p.width_upper,
                &caption,
            )
        } else {
            crate::render::render_bottleneck(&scene, None, &pose, p.width_upper, &caption)
        };
        write_file(file, &svg)?;
        eprintln!("wrote {file}");
    }
    if a.json {
        return print_json(out, &report);
    }
    out.push_str(&report_text(&report));
    Ok(0)
}
