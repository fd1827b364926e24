//! OMPL's circle test scenes (OMPL `tests/resources/circle_obstacles.txt` and
//! `circle_queries.txt`, read by `Circles2D` in `tests/resources/circles2D.h`) as scenes.
//!
//! # Format, as OMPL reads it
//!
//! - The obstacle file: two header lines (OMPL skips them unread, e.g. `units: meter` and
//!   `x y r`), then one circle per line, `id x y r`.
//! - Queries: lines `id: start: x y` followed by `id: goal: x y` (OMPL reads two tokens, then
//!   the two coordinates, start first). They may follow the circles in the same file, or sit
//!   in a sibling file whose name is the obstacle file's with `obstacles` replaced by
//!   `queries` (`circle_obstacles.txt` -> `circle_queries.txt`).
//!
//! # The scene
//!
//! The circles are explicit obstacle discs (the real geometry and the ball model alike). OMPL's
//! robot is a point; cagebench's object is one disc of radius `r` at G (default `r = 0.01 x`
//! the smallest circle radius, set with `circles.txt:r=..`). A disc robot has less free space
//! than a point, so a certificate for it is a certificate for a robot of that radius only;
//! with `r` small it approaches the point's answer. Each query `id` gives the probes
//! `q<id>_start` and `q<id>_goal` (theta 0) and the query pair between them: the scene's
//! [`Scene::queries`], so the truth table and the score look at those pairs only.

use super::CoverRadii;
use crate::error::{Error, FieldProblem, Result};
use crate::geometry::{Bounds, Disc, Pose};
use crate::scene::{
    CoverSettings, DesignedTruth, Object, Obstacles, Probe, ReferencePoint, Scene, SceneSource,
};
use std::path::{Path, PathBuf};

/// Default object radius as a fraction of the smallest circle radius.
pub const DEFAULT_OBJECT_FRACTION: f64 = 0.01;

fn parse_err(file: &Path, message: String) -> Error {
    Error::Parse {
        file: file.display().to_string(),
        message,
    }
}

fn numbers(tokens: &[&str]) -> Option<Vec<f64>> {
    tokens
        .iter()
        .map(|t| t.parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect()
}

/// Whether the file reads as a circle scene: after two header lines, a line `id x y r`.
pub fn looks_like_circles(path: &Path) -> bool {
    let Ok(text) = std::fs::read_to_string(path) else {
        return false;
    };
    let mut lines = text.lines().skip(2).filter(|l| !l.trim().is_empty());
    lines.next().is_some_and(|l| {
        let t: Vec<&str> = l.split_whitespace().collect();
        t.len() == 4 && numbers(&t).is_some()
    })
}

/// One query: start and goal points.
#[derive(Clone, Debug, PartialEq)]
struct Query {
    id: String,
    start: [f64; 2],
    goal: Option<[f64; 2]>,
}

/// Parses a query line (`id: start: x y` / `id: goal: x y`); `None` if it is not one.
fn query_line(line: &str) -> Option<(String, String, [f64; 2])> {
    let t: Vec<&str> = line.split_whitespace().collect();
    if t.len() != 4 {
        return None;
    }
    let kind = t[1].trim_end_matches(':');
    if kind != "start" && kind != "goal" {
        return None;
    }
    let v = numbers(&t[2..])?;
    Some((
        t[0].trim_end_matches(':').to_string(),
        kind.to_string(),
        [v[0], v[1]],
    ))
}

fn read_queries(file: &Path, lines: &[(usize, &str)], out: &mut Vec<Query>) -> Result<()> {
    for &(n, line) in lines {
        let (id, kind, p) = query_line(line).ok_or_else(|| {
            parse_err(
                file,
                format!("line {n}: expected `id: start: x y` or `id: goal: x y`, found `{line}`"),
            )
        })?;
        if kind == "start" {
            if out.iter().any(|q| q.id == id) {
                return Err(parse_err(
                    file,
                    format!("line {n}: query `{id}` is given twice"),
                ));
            }
            out.push(Query {
                id,
                start: p,
                goal: None,
            });
        } else {
            match out.last_mut() {
                Some(q) if q.id == id && q.goal.is_none() => q.goal = Some(p),
                _ => {
                    return Err(parse_err(
                        file,
                        format!("line {n}: goal of query `{id}` without its start just before"),
                    ))
                }
            }
        }
    }
    if let Some(q) = out.iter().find(|q| q.goal.is_none()) {
        return Err(parse_err(
            file,
            format!("query `{}` has a start but no goal", q.id),
        ));
    }
    Ok(())
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|err| Error::Io {
        file: path.display().to_string(),
        err,
    })
}

/// The sibling query file (module doc), if it exists.
fn sibling_queries(path: &Path) -> Option<PathBuf> {
    let name = path.file_name()?.to_str()?;
    if !name.contains("obstacles") {
        return None;
    }
    let q = path.with_file_name(name.replace("obstacles", "queries"));
    q.is_file().then_some(q)
}

/// Loads a circle scene (module doc); `cover.object` sets the object radius `r`.
pub fn load_circles(path: &Path, cover: CoverRadii) -> Result<Scene> {
    let text = read(path)?;
    let invalid = |field: String, value: String, msg: &str| Error::Invalid {
        file: path.display().to_string(),
        problems: vec![FieldProblem::new(field, value, msg)],
    };
    if let Some(big_r) = cover.obstacle {
        return Err(invalid(
            "R".into(),
            big_r.to_string(),
            "circle obstacles are discs already; only the object radius r can be set",
        ));
    }
    let body: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .skip(2)
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty())
        .collect();
    let mut circles = Vec::new();
    let mut k = 0;
    while k < body.len() {
        let (n, line) = body[k];
        let t: Vec<&str> = line.split_whitespace().collect();
        if t.len() != 4 || query_line(line).is_some() {
            break;
        }
        let v = numbers(&t).ok_or_else(|| {
            parse_err(
                path,
                format!("line {n}: expected `id x y r` (finite numbers), found `{line}`"),
            )
        })?;
        if v[3] <= 0.0 {
            return Err(invalid(
                format!("line {n}: r"),
                v[3].to_string(),
                "a circle radius must be positive",
            ));
        }
        circles.push(Disc::new(v[1], v[2], v[3]));
        k += 1;
    }
    if circles.is_empty() {
        return Err(parse_err(
            path,
            "no circles: expected two header lines, then lines `id x y r`".into(),
        ));
    }
    let mut queries = Vec::new();
    read_queries(path, &body[k..], &mut queries)?;
    if let Some(qf) = sibling_queries(path) {
        let qtext = read(&qf)?;
        let lines: Vec<(usize, &str)> = qtext
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty())
            .collect();
        read_queries(&qf, &lines, &mut queries)?;
    }
    let rmin = circles.iter().map(|d| d.r).fold(f64::INFINITY, f64::min);
    let rmax = circles.iter().map(|d| d.r).fold(0.0, f64::max);
    let r = cover.object.unwrap_or(DEFAULT_OBJECT_FRACTION * rmin);
    let obstacles = Obstacles::new(vec![], circles, rmax);
    let object = Object::from_input(
        vec![Disc::new(0.0, 0.0, r)],
        None,
        None,
        ReferencePoint::Enclosing,
    );
    let mut probes = Vec::new();
    let mut pairs = Vec::new();
    let mut bounds = obstacles.bounds();
    for q in &queries {
        let goal = q.goal.unwrap_or(q.start);
        let (a, b) = (format!("q{}_start", q.id), format!("q{}_goal", q.id));
        for (name, p) in [(&a, q.start), (&b, goal)] {
            bounds.include_point(&crate::geometry::P2::new(p[0], p[1]));
            probes.push(Probe {
                name: name.clone(),
                pose: Pose::new(p[0], p[1], 0.0),
                region: None,
            });
        }
        pairs.push([a, b]);
    }
    let bounds: Bounds = bounds.grown(r);
    Ok(Scene {
        name: path.file_stem().map_or_else(
            || path.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        ),
        source: SceneSource::File {
            path: path.display().to_string(),
        },
        bounds,
        obstacles,
        object,
        cover: CoverSettings {
            obstacle_radius: rmax,
            object_radius: r,
        },
        probes,
        truth: DesignedTruth::default(),
        warnings: vec![],
        known_paths: vec![],
        queries: pairs,
        designed_widths: vec![],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn query_lines() {
        assert_eq!(
            query_line("0:  start:  0   9.7"),
            Some(("0".into(), "start".into(), [0.0, 9.7]))
        );
        assert_eq!(
            query_line("1 goal: 20 0"),
            Some(("1".into(), "goal".into(), [20.0, 0.0]))
        );
        assert_eq!(query_line("1 10 10 5"), None);
        assert_eq!(query_line("0: start: x 1"), None);
    }
}
