//! `show`, `render`, `export`, `export-log`: scenes and the files made from them.

use super::{outln, print_json, write_file, MethodArgs};
use crate::families::load_scene;
use crate::interop::ompl_problem::SolutionReport;
use crate::summary::SceneSummary;
use anyhow::{bail, Result};
use std::path::Path;

#[derive(clap::Args, Clone)]
pub struct ShowArgs {
    /// `family[:key=value,...]` or a scene file.
    pub scene: String,
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args, Clone)]
pub struct RenderArgs {
    pub scene: String,
    #[arg(long)]
    pub out: String,
    /// Draw the slice containing this orientation (radians) instead of the scene.
    #[arg(long, allow_hyphen_values = true)]
    pub theta: Option<f64>,
    #[command(flatten)]
    pub method: MethodArgs,
}

#[derive(clap::Args, Clone)]
pub struct ExportArgs {
    pub scene: String,
    #[arg(long)]
    pub out: String,
}

#[derive(clap::Args, Clone)]
pub struct ExportLogArgs {
    pub dir: String,
    #[arg(long)]
    pub out: String,
}

pub fn show(a: &ShowArgs, out: &mut String) -> Result<i32> {
    let s = load_scene(&a.scene)?;
    let summary = SceneSummary::of(&s);
    let solution = ompl_solution_report(&a.scene)?;
    if a.json {
        let mut v = serde_json::to_value(&summary)?;
        if let Some(rep) = &solution {
            v["ompl_solution"] = serde_json::to_value(rep)?;
        }
        v["designed_widths"] = serde_json::to_value(&s.designed_widths)?;
        return print_json(out, &v);
    }
    out.push_str(&summary.to_text());
    print_solution_line(solution.as_ref(), out);
    for w in &s.designed_widths {
        let poly = w
            .polygon_width
            .map(|p| format!(", polygons {p}"))
            .unwrap_or_default();
        outln!(
            out,
            "  designed width {} - {}: {} (ball model{poly}): {}",
            w.a,
            w.b,
            w.width,
            w.derivation
        );
    }
    Ok(0)
}

pub fn render(a: &RenderArgs) -> Result<i32> {
    let s = load_scene(&a.scene)?;
    let svg = match a.theta {
        None => crate::render::render_scene(&s),
        Some(t) => {
            if a.method.method != "slice" {
                bail!(
                    "render --theta draws a slice of the slice method; --method {} has no slices",
                    a.method.method
                );
            }
            if !t.is_finite() {
                bail!("--theta {t}: must be a finite number");
            }
            let sol =
                crate::slice::build_slice_solution(&s, &a.method.given()?, a.method.threads()?)?;
            crate::render::render_slice(&s, &sol.slice_view(t))
        }
    };
    write_file(&a.out, &svg)?;
    eprintln!("wrote {}", a.out);
    Ok(0)
}

pub fn export(a: &ExportArgs) -> Result<i32> {
    let s = load_scene(&a.scene)?;
    let text = if a.out.ends_with(".json") {
        crate::interop::export::export_json(&s)?
    } else if a.out.ends_with(".txt") {
        crate::interop::export::export_txt(&s)
    } else {
        bail!("--out {}: expected a .json or .txt file name", a.out);
    };
    write_file(&a.out, &text)?;
    eprintln!("wrote {}", a.out);
    Ok(0)
}

pub fn export_log(a: &ExportLogArgs) -> Result<i32> {
    let text = crate::interop::ompl_log::export_log(Path::new(&a.dir))?;
    write_file(&a.out, &text)?;
    eprintln!("wrote {}", a.out);
    Ok(0)
}

/// For an OMPL.app problem with a `.path` beside it: that path checked as a witness.
pub(crate) fn ompl_solution_report(spec: &str) -> Result<Option<SolutionReport>> {
    Ok(crate::interop::ompl_problem::solution_report_for_spec(
        spec,
    )?)
}

/// The one-line text form of an OMPL.app problem's shipped path, checked.
pub(crate) fn print_solution_line(solution: Option<&SolutionReport>, out: &mut String) {
    if let Some(rep) = solution {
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
