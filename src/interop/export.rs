//! Ball-model interchange: the whole instance as JSON (itself a loadable scene), and the plain
//! ball model as text for other implementations.
//!
//! The JSON keeps the ball model exactly as it was computed (obstacle cover discs, object discs
//! in the object frame with G at the origin): loading it does not re-cover, so a method sees the
//! very same discs (serde_json writes every f64 with round-trip precision).
//!
//! ```json
//! { "format": "cagebench-scene", "version": 1, "name": "paper",
//!   "bounds": [xmin, ymin, xmax, ymax],
//!   "cover": { "obstacle_radius": 4.0, "object_radius": 1.0 },
//!   "obstacles": { "polygons": [[[x, y], ...]], "explicit_discs": [[x, y, r]],
//!                  "discs": [[x, y, r]], "cover_counts": [n0, n1, ...] },
//!   "object": { "discs": [[x, y, r]], "polygon": [[x, y], ...] | null,
//!               "reference": "enclosing", "origin_in_input": [x, y] },
//!   "probes": [{ "name": "a", "x": 0.0, "y": 0.0, "theta": 0.0, "region": null }],
//!   "truth": { "regions": [...], "connected": [...] },
//!   "designed_widths": [{ "a": "left", "b": "right", "width": 0.27, "derivation": "..." }],
//!   "source": {...}, "warnings": [...] }
//! ```
//!
//! `obstacles.discs` is the ball model: the explicit discs first, then each polygon's cover discs
//! in polygon order (`cover_counts[i]` of them for polygon `i`).

use super::CoverRadii;
use crate::error::{Error, FieldProblem, Result};
use crate::geometry::{Bounds, Disc, Polygon, Pose, P2};
use crate::scene::{
    CoverSettings, DesignedTruth, DesignedWidth, KnownPath, Object, Obstacles, Probe,
    ReferencePoint, Region, Scene, SceneSource,
};
use serde::{Deserialize, Serialize};

/// The `format` tag of a scene JSON.
pub const JSON_FORMAT: &str = "cagebench-scene";
/// The version of the scene JSON layout.
pub const JSON_VERSION: u32 = 1;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneJson {
    format: String,
    version: u32,
    name: String,
    bounds: [f64; 4],
    cover: CoverSettings,
    obstacles: ObstaclesJson,
    object: ObjectJson,
    #[serde(default)]
    probes: Vec<ProbeJson>,
    #[serde(default)]
    truth: TruthJson,
    /// Where the exported scene came from (informative; not read back).
    #[serde(default)]
    source: Option<serde_json::Value>,
    #[serde(default)]
    warnings: Vec<String>,
    /// Paths that came with the scene (checked by the truth table, never trusted).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    known_paths: Vec<KnownPath>,
    /// The probe pairs asked about (empty: every pair).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    queries: Vec<[String; 2]>,
    /// Designed passage widths (narrow passages), as the family stated them.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    designed_widths: Vec<DesignedWidth>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObstaclesJson {
    polygons: Vec<Vec<[f64; 2]>>,
    explicit_discs: Vec<[f64; 3]>,
    discs: Vec<[f64; 3]>,
    cover_counts: Vec<usize>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectJson {
    discs: Vec<[f64; 3]>,
    polygon: Option<Vec<[f64; 2]>>,
    reference: ReferencePoint,
    origin_in_input: [f64; 2],
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ProbeJson {
    name: String,
    x: f64,
    y: f64,
    theta: f64,
    #[serde(default)]
    region: Option<String>,
}

#[derive(Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TruthJson {
    #[serde(default)]
    regions: Vec<Region>,
    #[serde(default)]
    connected: Vec<[String; 2]>,
}

fn arrays(d: &[Disc]) -> Vec<[f64; 3]> {
    d.iter().map(|d| [d.x, d.y, d.r]).collect()
}

fn discs(v: &[[f64; 3]]) -> Vec<Disc> {
    v.iter().map(|d| Disc::new(d[0], d[1], d[2])).collect()
}

fn vertices(p: &Polygon) -> Vec<[f64; 2]> {
    p.vertices().iter().map(|v| [v.x, v.y]).collect()
}

/// The whole instance as pretty JSON: polygons, the ball model (cover discs as computed),
/// explicit discs, object discs in the object frame with its reference point, the object
/// polygon, probes, designed truth, cover settings, bounds and name. [`load_scene_json`] reads it
/// back to the same scene.
pub fn export_json(scene: &Scene) -> Result<String> {
    let o = &scene.obstacles;
    let doc = SceneJson {
        format: JSON_FORMAT.to_string(),
        version: JSON_VERSION,
        name: scene.name.clone(),
        bounds: scene.bounds.to_array(),
        cover: scene.cover,
        obstacles: ObstaclesJson {
            polygons: o.polygons.iter().map(vertices).collect(),
            explicit_discs: arrays(&o.explicit_discs),
            discs: arrays(&o.discs),
            cover_counts: o.cover_counts.clone(),
        },
        object: ObjectJson {
            discs: arrays(&scene.object.discs),
            polygon: scene.object.polygon.as_ref().map(vertices),
            reference: scene.object.reference,
            origin_in_input: scene.object.origin_in_input,
        },
        probes: scene
            .probes
            .iter()
            .map(|p| ProbeJson {
                name: p.name.clone(),
                x: p.pose.x,
                y: p.pose.y,
                theta: p.pose.theta,
                region: p.region.clone(),
            })
            .collect(),
        truth: TruthJson {
            regions: scene.truth.regions.clone(),
            connected: scene.truth.connected.clone(),
        },
        source: serde_json::to_value(&scene.source).ok(),
        warnings: scene.warnings.clone(),
        known_paths: scene.known_paths.clone(),
        queries: scene.queries.clone(),
        designed_widths: scene.designed_widths.clone(),
    };
    serde_json::to_string_pretty(&doc)
        .map(|s| s + "\n")
        .map_err(|e| Error::Other(format!("scene `{}`: cannot write JSON: {e}", scene.name)))
}

fn check_finite(out: &mut Vec<FieldProblem>, field: &str, v: f64) -> bool {
    if v.is_finite() {
        return true;
    }
    out.push(FieldProblem::new(field, v, "must be a finite number"));
    false
}

fn check_discs(out: &mut Vec<FieldProblem>, field: &str, d: &[[f64; 3]]) -> bool {
    let mut ok = true;
    for (k, d) in d.iter().enumerate() {
        ok &= check_finite(out, &format!("{field}[{k}][0]"), d[0]);
        ok &= check_finite(out, &format!("{field}[{k}][1]"), d[1]);
        let f = format!("{field}[{k}][2]");
        if check_finite(out, &f, d[2]) && d[2] <= 0.0 {
            out.push(FieldProblem::new(f, d[2], "a radius must be positive"));
            ok = false;
        } else if !d[2].is_finite() {
            ok = false;
        }
    }
    ok
}

fn check_polygon(out: &mut Vec<FieldProblem>, field: &str, v: &[[f64; 2]]) -> Option<Polygon> {
    let p = Polygon::from(v.to_vec());
    let problems = p.validation_problems();
    if problems.is_empty() {
        return Some(p);
    }
    let summary = format!("[{} vertices]", v.len());
    for pr in problems {
        out.push(FieldProblem::new(field, &summary, pr.to_string()));
    }
    None
}

/// A disc lies inside a polygon: its centre inside and at least `r` from the boundary. No
/// tolerance in its favour: a ball model that sticks out of the real geometry is refused, since
/// certificates for the ball model would then not hold for the polygons.
fn disc_inside(p: &Polygon, d: &[f64; 3]) -> bool {
    let c = P2::new(d[0], d[1]);
    p.contains(&c) && p.boundary_distance(&c) >= d[2]
}

/// Marks a number token quoted by [`exact_value`]; a JSON string can only start with it through
/// the escape `\u0001`.
const NUMBER_MARK: char = '\u{1}';

/// Parses JSON with every number converted by Rust's correctly rounded `str::parse`, so that
/// f64s written by serde_json read back bit-identically (serde_json's own parser may be off by
/// an ulp without its `float_roundtrip` feature). Numbers are quoted with [`NUMBER_MARK`]
/// outside strings, parsed to a value, and the marked strings turned back into numbers.
fn exact_value(text: &str) -> std::result::Result<serde_json::Value, serde_json::Error> {
    let mut quoted = String::with_capacity(text.len() + text.len() / 4);
    let (mut in_string, mut escaped) = (false, false);
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if in_string {
            quoted.push(c);
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
        } else if c == '"' {
            in_string = true;
            quoted.push(c);
        } else if c == '-' || c.is_ascii_digit() {
            quoted.push('"');
            quoted.push_str("\\u0001");
            quoted.push(c);
            while let Some(&d) = chars.peek() {
                if d.is_ascii_digit() || matches!(d, '.' | 'e' | 'E' | '+' | '-') {
                    quoted.push(d);
                    chars.next();
                } else {
                    break;
                }
            }
            quoted.push('"');
        } else {
            quoted.push(c);
        }
    }
    let mut v: serde_json::Value = serde_json::from_str(&quoted)?;
    unmark(&mut v).map_err(<serde_json::Error as serde::de::Error>::custom)?;
    Ok(v)
}

/// Turns the marked strings back into numbers; a token that is no finite JSON number (`1e400`,
/// a lone `-`) is an error naming it.
fn unmark(v: &mut serde_json::Value) -> std::result::Result<(), String> {
    use serde_json::{Number, Value};
    match v {
        Value::String(s) => {
            if let Some(t) = s.strip_prefix(NUMBER_MARK) {
                let n = if t.contains(['.', 'e', 'E']) {
                    t.parse::<f64>().ok().and_then(Number::from_f64)
                } else {
                    t.parse::<u64>()
                        .map(Number::from)
                        .or_else(|_| t.parse::<i64>().map(Number::from))
                        .ok()
                        .or_else(|| t.parse::<f64>().ok().and_then(Number::from_f64))
                };
                match n {
                    Some(n) => *v = Value::Number(n),
                    None => return Err(format!("the number `{t}` is not a finite double")),
                }
            }
        }
        Value::Array(a) => a.iter_mut().try_for_each(unmark)?,
        Value::Object(o) => o.values_mut().try_for_each(unmark)?,
        _ => {}
    }
    Ok(())
}

/// Parses and validates a scene JSON written by [`export_json`]; `file` names the source in
/// every error. The ball model is taken as stored (not re-covered); it must be consistent with
/// the polygons (`cover_counts`, the explicit discs first, every cover disc inside its polygon,
/// every object disc inside the object polygon).
pub fn load_scene_json(text: &str, file: &str) -> Result<Scene> {
    let parse_error = |e: serde_json::Error| Error::Parse {
        file: file.to_string(),
        message: e.to_string(),
    };
    let doc: SceneJson =
        serde_json::from_value(exact_value(text).map_err(parse_error)?).map_err(parse_error)?;
    let mut out = Vec::new();
    if doc.format != JSON_FORMAT {
        out.push(FieldProblem::new(
            "format",
            &doc.format,
            format!("expected `{JSON_FORMAT}`"),
        ));
    }
    if doc.version != JSON_VERSION {
        out.push(FieldProblem::new(
            "version",
            doc.version,
            format!("this cagebench reads version {JSON_VERSION}"),
        ));
    }
    let [xmin, ymin, xmax, ymax] = doc.bounds;
    let mut bounds_ok = true;
    for (k, v) in doc.bounds.iter().enumerate() {
        bounds_ok &= check_finite(&mut out, &format!("bounds[{k}]"), *v);
    }
    if bounds_ok && (xmin >= xmax || ymin >= ymax) {
        out.push(FieldProblem::new(
            "bounds",
            format!("{:?}", doc.bounds),
            "must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax",
        ));
        bounds_ok = false;
    }
    for (f, v) in [
        ("cover.obstacle_radius", doc.cover.obstacle_radius),
        ("cover.object_radius", doc.cover.object_radius),
    ] {
        if check_finite(&mut out, f, v) && v <= 0.0 {
            out.push(FieldProblem::new(f, v, "must be positive"));
        }
    }
    // Obstacles: polygons, the ball model and its layout.
    let ob = &doc.obstacles;
    let polygons: Vec<Option<Polygon>> = ob
        .polygons
        .iter()
        .enumerate()
        .map(|(i, v)| check_polygon(&mut out, &format!("obstacles.polygons[{i}]"), v))
        .collect();
    let explicit_ok = check_discs(&mut out, "obstacles.explicit_discs", &ob.explicit_discs);
    let discs_ok = check_discs(&mut out, "obstacles.discs", &ob.discs);
    if ob.cover_counts.len() != ob.polygons.len() {
        out.push(FieldProblem::new(
            "obstacles.cover_counts",
            format!("[{} entries]", ob.cover_counts.len()),
            format!("needs one count per polygon ({})", ob.polygons.len()),
        ));
    } else {
        // Checked: counts read from a file may sum past usize (a wrapped sum would pass the
        // test below and index out of bounds).
        let expected = ob
            .cover_counts
            .iter()
            .try_fold(ob.explicit_discs.len(), |acc, &n| acc.checked_add(n));
        if expected != Some(ob.discs.len()) {
            out.push(FieldProblem::new(
                "obstacles.discs",
                format!("[{} discs]", ob.discs.len()),
                match expected {
                    Some(e) => format!("expected explicit discs plus cover counts = {e} discs"),
                    None => "obstacles.cover_counts sum past any possible disc count".to_string(),
                },
            ));
        } else if explicit_ok && discs_ok {
            for (k, d) in ob.explicit_discs.iter().enumerate() {
                if ob.discs[k] != *d {
                    out.push(FieldProblem::new(
                        format!("obstacles.discs[{k}]"),
                        format!("{:?}", ob.discs[k]),
                        format!("must repeat obstacles.explicit_discs[{k}] = {d:?}"),
                    ));
                }
            }
            let mut k = ob.explicit_discs.len();
            for (i, (p, &n)) in polygons.iter().zip(&ob.cover_counts).enumerate() {
                if let Some(p) = p {
                    for j in k..k + n {
                        if !disc_inside(p, &ob.discs[j]) {
                            out.push(FieldProblem::new(
                                format!("obstacles.discs[{j}]"),
                                format!("{:?}", ob.discs[j]),
                                format!("a cover disc must lie inside its polygon {i}"),
                            ));
                        }
                    }
                }
                k += n;
            }
        }
    }
    if !ob.polygons.is_empty() && ob.discs.is_empty() {
        out.push(FieldProblem::new(
            "obstacles.discs",
            "[]",
            "the scene has obstacle polygons but an empty ball model",
        ));
    }
    // Object, in its own frame.
    let oj = &doc.object;
    let object_discs_ok = check_discs(&mut out, "object.discs", &oj.discs);
    if oj.discs.is_empty() {
        out.push(FieldProblem::new(
            "object.discs",
            "[]",
            "the object needs discs",
        ));
    }
    let object_polygon = oj
        .polygon
        .as_ref()
        .and_then(|v| check_polygon(&mut out, "object.polygon", v));
    if let (Some(p), true) = (&object_polygon, object_discs_ok) {
        for (k, d) in oj.discs.iter().enumerate() {
            if !disc_inside(p, d) {
                out.push(FieldProblem::new(
                    format!("object.discs[{k}]"),
                    format!("{d:?}"),
                    "an object disc must lie inside the object polygon",
                ));
            }
        }
    }
    for (k, v) in oj.origin_in_input.iter().enumerate() {
        check_finite(&mut out, &format!("object.origin_in_input[{k}]"), *v);
    }
    // Probes and truth: the same rules as scene files.
    let probes: Vec<Probe> = doc
        .probes
        .iter()
        .map(|p| Probe {
            name: p.name.clone(),
            pose: Pose::new(p.x, p.y, p.theta),
            region: p.region.clone(),
        })
        .collect();
    let truth = DesignedTruth {
        regions: doc.truth.regions.clone(),
        connected: doc.truth.connected.clone(),
    };
    crate::scene::check_probes_and_truth(
        &mut out,
        "probes",
        &probes,
        &truth,
        bounds_ok.then_some(doc.bounds),
    );
    crate::scene::check_queries(&mut out, "queries", &probes, &doc.queries);
    for (i, k) in doc.known_paths.iter().enumerate() {
        for (f, name) in [("from", &k.from), ("to", &k.to)] {
            if !probes.iter().any(|p| &p.name == name) {
                out.push(FieldProblem::new(
                    format!("known_paths[{i}].{f}"),
                    name,
                    "no probe has this name",
                ));
            }
        }
        for (j, p) in k.poses.iter().enumerate() {
            for (c, v) in [("x", p.x), ("y", p.y), ("theta", p.theta)] {
                check_finite(&mut out, &format!("known_paths[{i}].poses[{j}].{c}"), v);
            }
        }
    }
    for (i, w) in doc.designed_widths.iter().enumerate() {
        for (f, name) in [("a", &w.a), ("b", &w.b)] {
            let known = name == "infinity"
                || probes.iter().any(|p| &p.name == name)
                || truth.regions.iter().any(|r| &r.name == name);
            if !known {
                out.push(FieldProblem::new(
                    format!("designed_widths[{i}].{f}"),
                    name,
                    "names no probe, region or `infinity`",
                ));
            }
        }
        for (f, v) in [("width", Some(w.width)), ("polygon_width", w.polygon_width)] {
            if let Some(v) = v {
                if !(v.is_finite() && v >= 0.0) {
                    out.push(FieldProblem::new(
                        format!("designed_widths[{i}].{f}"),
                        v.to_string(),
                        "must be a finite width >= 0",
                    ));
                }
            }
        }
    }
    if !out.is_empty() {
        return Err(Error::Invalid {
            file: file.to_string(),
            problems: out,
        });
    }
    let SceneJson {
        name,
        cover,
        obstacles,
        object,
        probes,
        truth,
        warnings,
        known_paths,
        queries,
        designed_widths,
        ..
    } = doc;
    Ok(Scene {
        name,
        source: SceneSource::File {
            path: file.to_string(),
        },
        bounds: Bounds::new(xmin, ymin, xmax, ymax),
        obstacles: Obstacles {
            polygons: polygons.into_iter().flatten().collect(),
            explicit_discs: discs(&obstacles.explicit_discs),
            discs: discs(&obstacles.discs),
            cover_counts: obstacles.cover_counts,
        },
        object: Object {
            discs: discs(&object.discs),
            polygon: object_polygon,
            reference: object.reference,
            origin_in_input: object.origin_in_input,
        },
        cover,
        probes: probes
            .into_iter()
            .map(|p| Probe {
                name: p.name,
                pose: Pose::new(p.x, p.y, p.theta),
                region: p.region,
            })
            .collect(),
        truth: DesignedTruth {
            regions: truth.regions,
            connected: truth.connected,
        },
        warnings,
        known_paths,
        queries,
        designed_widths,
    })
}

/// The scene re-covered with other radii (the `SCENE` spec `scene.json:R=..,r=..`): the
/// obstacle polygons get new inner covers of radius `R` (explicit discs are kept), and the
/// object polygon a new cover of radius `r`. A new object cover moves the reference point G,
/// so every probe and known path is moved with it (the object is placed the same). `file`
/// names the source in errors.
pub fn recover(scene: &Scene, cover: CoverRadii, file: &str) -> Result<Scene> {
    let bad = |field: &str, value: String, msg: &str| Error::Invalid {
        file: file.to_string(),
        problems: vec![FieldProblem::new(field, value, msg)],
    };
    let mut s = scene.clone();
    if let Some(big_r) = cover.obstacle {
        if s.obstacles.polygons.is_empty() {
            return Err(bad(
                "cover.obstacle_radius",
                big_r.to_string(),
                "the scene has no obstacle polygons to re-cover (its obstacles are discs)",
            ));
        }
        s.obstacles = Obstacles::try_new(
            s.obstacles.polygons.clone(),
            s.obstacles.explicit_discs.clone(),
            big_r,
        )
        .map_err(|e| bad("cover.obstacle_radius", big_r.to_string(), &e.to_string()))?;
        s.cover.obstacle_radius = big_r;
        s.warnings = Scene::cover_warnings(&s.obstacles, big_r);
    }
    if let Some(r) = cover.object {
        let Some(poly) = s.object.polygon.clone() else {
            return Err(bad(
                "cover.object_radius",
                r.to_string(),
                "the object has no polygon to re-cover (its discs are the object)",
            ));
        };
        let o = Object::try_from_input(vec![], Some(poly), Some(r), s.object.reference)
            .map_err(|e| bad("cover.object_radius", r.to_string(), &e.to_string()))?;
        if o.discs.is_empty() {
            return Err(bad(
                "cover.object_radius",
                r.to_string(),
                "too large: no disc of this radius fits inside the object polygon",
            ));
        }
        // G moved to `g` of the old object frame: the new pose of G for an old pose p is
        // p's position plus Rot(theta) g.
        let g = o.origin_in_input;
        let moved = |p: &Pose| {
            let q = p.apply(&P2::new(g[0], g[1]));
            Pose::new(q.x, q.y, p.theta)
        };
        for p in &mut s.probes {
            p.pose = moved(&p.pose);
        }
        for k in &mut s.known_paths {
            k.poses = k.poses.iter().map(moved).collect();
        }
        s.object = Object {
            origin_in_input: [
                scene.object.origin_in_input[0] + g[0],
                scene.object.origin_in_input[1] + g[1],
            ],
            ..o
        };
        s.cover.object_radius = r;
    }
    Ok(s)
}

/// Reads and loads a scene JSON file (see [`load_scene_json`]).
pub fn load_scene_json_file(path: &std::path::Path) -> Result<Scene> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|err| Error::Io {
        file: file.clone(),
        err,
    })?;
    load_scene_json(&text, &file)
}

/// The plain ball model: a line `obstacles N`, then N lines `x y r`; `object M`, then M lines
/// `x y r` in the object frame (reference point G at the origin); `probes K`, then K lines
/// `name x y theta` (the name is everything before the last three fields). Numbers use Rust's
/// shortest round-trip formatting, so parsing them gives the same f64 bits.
pub fn export_txt(scene: &Scene) -> String {
    let mut s = String::new();
    s.push_str(&format!("obstacles {}\n", scene.obstacles.discs.len()));
    for d in &scene.obstacles.discs {
        s.push_str(&format!("{} {} {}\n", d.x, d.y, d.r));
    }
    s.push_str(&format!("object {}\n", scene.object.discs.len()));
    for d in &scene.object.discs {
        s.push_str(&format!("{} {} {}\n", d.x, d.y, d.r));
    }
    s.push_str(&format!("probes {}\n", scene.probes.len()));
    for p in &scene.probes {
        s.push_str(&format!(
            "{} {} {} {}\n",
            p.name, p.pose.x, p.pose.y, p.pose.theta
        ));
    }
    s
}
