//! Scene files (TOML) and their validation.
//!
//! ```toml
//! name = "two-rooms"
//! bounds = [0.0, 0.0, 100.0, 60.0]          # xmin, ymin, xmax, ymax
//!
//! [cover]
//! obstacle_radius = 2.0                      # R, for covering obstacle polygons
//! object_radius = 1.0                        # r, for covering an object polygon
//!
//! [[obstacle]]
//! polygon = [[0, 0], [10, 0], [10, 5]]
//! [[obstacle]]
//! discs = [[50, 30, 2.5]]                    # x, y, radius
//!
//! [object]
//! discs = [[-2, 0, 1], [0, 0, 1], [2, 0, 1]]
//! polygon = [[-3, -1], [3, -1], [3, 1], [-3, 1]]   # optional
//! reference = "enclosing"                    # or "centroid"
//!
//! [[probe]]
//! name = "a"
//! x = 20.0
//! y = 30.0
//! theta = 0.0
//! region = "left"
//!
//! [truth]
//! regions = [{ name = "left", bounded = true }, { name = "right", bounded = true }]
//! connected = [["left", "right"]]
//! ```

use super::{
    CoverSettings, DesignedTruth, Object, Obstacles, Probe, ReferencePoint, Region, Scene,
    SceneSource,
};
use crate::error::{Error, FieldProblem, Result};
use crate::geometry::{Bounds, Disc, Polygon, Pose};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub name: Option<String>,
    pub bounds: [f64; 4],
    pub cover: CoverFile,
    #[serde(default)]
    pub obstacle: Vec<ObstacleFile>,
    pub object: ObjectFile,
    #[serde(default)]
    pub probe: Vec<ProbeFile>,
    #[serde(default)]
    pub truth: TruthFile,
    /// The probe pairs asked about (default: every pair); see [`Scene::queries`].
    #[serde(default)]
    pub queries: Vec<[String; 2]>,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoverFile {
    pub obstacle_radius: f64,
    pub object_radius: f64,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleFile {
    pub polygon: Option<Vec<[f64; 2]>>,
    pub discs: Option<Vec<[f64; 3]>>,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectFile {
    pub polygon: Option<Vec<[f64; 2]>>,
    pub discs: Option<Vec<[f64; 3]>>,
    #[serde(default)]
    pub reference: ReferencePoint,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeFile {
    pub name: String,
    pub x: f64,
    pub y: f64,
    #[serde(default)]
    pub theta: f64,
    pub region: Option<String>,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TruthFile {
    #[serde(default)]
    pub regions: Vec<Region>,
    #[serde(default)]
    pub connected: Vec<[String; 2]>,
}

/// Reads, parses and validates a scene file.
pub fn load_scene_file(path: &std::path::Path) -> Result<Scene> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|err| Error::Io {
        file: file.clone(),
        err,
    })?;
    parse_scene_toml(&text, &file)
}

/// Parses and validates scene TOML; `file` names the source in every error.
pub fn parse_scene_toml(text: &str, file: &str) -> Result<Scene> {
    let parsed: SceneFile = toml::from_str(text).map_err(|e| Error::Parse {
        file: file.to_string(),
        message: e.to_string().trim_end().to_string(),
    })?;
    parsed.into_scene(file)
}

fn check_positive(out: &mut Vec<FieldProblem>, field: &str, v: f64) {
    if !v.is_finite() {
        out.push(FieldProblem::new(field, v, "must be a finite number"));
    } else if v <= 0.0 {
        out.push(FieldProblem::new(field, v, "must be positive"));
    }
}

fn check_finite(out: &mut Vec<FieldProblem>, field: &str, v: f64) {
    if !v.is_finite() {
        out.push(FieldProblem::new(field, v, "must be a finite number"));
    }
}

fn check_discs(out: &mut Vec<FieldProblem>, field: &str, discs: &[[f64; 3]]) {
    for (k, d) in discs.iter().enumerate() {
        check_finite(out, &format!("{field}[{k}][0]"), d[0]);
        check_finite(out, &format!("{field}[{k}][1]"), d[1]);
        check_positive(out, &format!("{field}[{k}][2]"), d[2]);
    }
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

/// Checks probes (non-empty distinct names, finite poses, inside `bounds` when given, known
/// regions) and designed truth (distinct region names, `connected` naming known regions).
/// `probe_field` names the probe list in the input (`probe` in TOML, `probes` in JSON).
/// Every query names two different probes of the scene.
pub(crate) fn check_queries(
    out: &mut Vec<FieldProblem>,
    field: &str,
    probes: &[Probe],
    queries: &[[String; 2]],
) {
    for (i, q) in queries.iter().enumerate() {
        for (k, name) in q.iter().enumerate() {
            if !probes.iter().any(|p| &p.name == name) {
                out.push(FieldProblem::new(
                    format!("{field}[{i}][{k}]"),
                    name,
                    "no probe has this name",
                ));
            }
        }
        if q[0] == q[1] {
            out.push(FieldProblem::new(
                format!("{field}[{i}]"),
                format!("{q:?}"),
                "a query needs two different probes",
            ));
        }
    }
}

pub(crate) fn check_probes_and_truth(
    out: &mut Vec<FieldProblem>,
    probe_field: &str,
    probes: &[Probe],
    truth: &DesignedTruth,
    bounds: Option<[f64; 4]>,
) {
    let mut names = std::collections::BTreeSet::new();
    for (i, p) in probes.iter().enumerate() {
        let f = format!("{probe_field}[{i}]");
        if p.name.is_empty() {
            out.push(FieldProblem::new(
                format!("{f}.name"),
                "\"\"",
                "must not be empty",
            ));
        } else if !names.insert(p.name.as_str()) {
            out.push(FieldProblem::new(
                format!("{f}.name"),
                &p.name,
                "another probe has this name",
            ));
        }
        let (x, y) = (p.pose.x, p.pose.y);
        check_finite(out, &format!("{f}.x"), x);
        check_finite(out, &format!("{f}.y"), y);
        check_finite(out, &format!("{f}.theta"), p.pose.theta);
        if let Some(b) = bounds {
            if x.is_finite() && y.is_finite() && !Bounds::new(b[0], b[1], b[2], b[3]).contains(x, y)
            {
                out.push(FieldProblem::new(
                    f.clone(),
                    format!("({x}, {y})"),
                    format!("probe lies outside the bounds {b:?}"),
                ));
            }
        }
        if let Some(r) = &p.region {
            if !truth.regions.iter().any(|x| &x.name == r) {
                out.push(FieldProblem::new(
                    format!("{f}.region"),
                    r,
                    "no region of this name in truth.regions",
                ));
            }
        }
    }
    let mut region_names = std::collections::BTreeSet::new();
    for (i, r) in truth.regions.iter().enumerate() {
        if !region_names.insert(r.name.as_str()) {
            out.push(FieldProblem::new(
                format!("truth.regions[{i}].name"),
                &r.name,
                "another region has this name",
            ));
        }
    }
    for (i, pair) in truth.connected.iter().enumerate() {
        for (k, n) in pair.iter().enumerate() {
            if !region_names.contains(n.as_str()) {
                out.push(FieldProblem::new(
                    format!("truth.connected[{i}][{k}]"),
                    n,
                    "no region of this name in truth.regions",
                ));
            }
        }
    }
}

fn to_discs(v: &[[f64; 3]]) -> Vec<Disc> {
    v.iter().map(|d| Disc::new(d[0], d[1], d[2])).collect()
}

impl SceneFile {
    /// Validates every field and builds the scene, reporting every problem at once.
    pub fn into_scene(self, file: &str) -> Result<Scene> {
        let mut out = Vec::new();
        let [xmin, ymin, xmax, ymax] = self.bounds;
        for (k, v) in self.bounds.iter().enumerate() {
            check_finite(&mut out, &format!("bounds[{k}]"), *v);
        }
        if xmin.is_finite() && xmax.is_finite() && xmin >= xmax {
            out.push(FieldProblem::new(
                "bounds",
                format!("{:?}", self.bounds),
                "xmin must be below xmax",
            ));
        }
        if ymin.is_finite() && ymax.is_finite() && ymin >= ymax {
            out.push(FieldProblem::new(
                "bounds",
                format!("{:?}", self.bounds),
                "ymin must be below ymax",
            ));
        }
        let big_r = self.cover.obstacle_radius;
        let small_r = self.cover.object_radius;
        check_positive(&mut out, "cover.obstacle_radius", big_r);
        check_positive(&mut out, "cover.object_radius", small_r);
        let mut polygons = Vec::new();
        let mut explicit = Vec::new();
        for (i, o) in self.obstacle.iter().enumerate() {
            if o.polygon.is_none() && o.discs.is_none() {
                out.push(FieldProblem::new(
                    format!("obstacle[{i}]"),
                    "{}",
                    "an obstacle needs `polygon` or `discs`",
                ));
            }
            if let Some(v) = &o.polygon {
                let f = format!("obstacle[{i}].polygon");
                if let Some(p) = check_polygon(&mut out, &f, v) {
                    polygons.push(p);
                }
            }
            if let Some(d) = &o.discs {
                check_discs(&mut out, &format!("obstacle[{i}].discs"), d);
                explicit.extend(to_discs(d));
            }
        }
        let mut object_polygon = None;
        if let Some(v) = &self.object.polygon {
            object_polygon = check_polygon(&mut out, "object.polygon", v);
        }
        let object_discs = self.object.discs.clone().unwrap_or_default();
        check_discs(&mut out, "object.discs", &object_discs);
        if self.object.polygon.is_none() && object_discs.is_empty() {
            out.push(FieldProblem::new(
                "object",
                "{}",
                "the object is empty: give `discs` or `polygon`",
            ));
        }
        let probes: Vec<Probe> = self
            .probe
            .iter()
            .map(|p| Probe {
                name: p.name.clone(),
                pose: Pose::new(p.x, p.y, p.theta),
                region: p.region.clone(),
            })
            .collect();
        check_queries(&mut out, "queries", &probes, &self.queries);
        let truth = DesignedTruth {
            regions: self.truth.regions.clone(),
            connected: self.truth.connected.clone(),
        };
        let finite_bounds = self.bounds.iter().all(|v| v.is_finite());
        check_probes_and_truth(
            &mut out,
            "probe",
            &probes,
            &truth,
            finite_bounds.then_some(self.bounds),
        );
        if !out.is_empty() {
            return Err(Error::Invalid {
                file: file.to_string(),
                problems: out,
            });
        }
        // Geometry is valid: build the ball model and check the covers.
        let obstacles =
            Obstacles::try_new(polygons, explicit, big_r).map_err(|e| Error::Parse {
                file: file.to_string(),
                message: format!("cover.obstacle_radius = {big_r}: {e}"),
            })?;
        let warnings: Vec<String> = Scene::cover_warnings(&obstacles, big_r)
            .into_iter()
            .map(|w| format!("{file}: {w}"))
            .collect();
        if !obstacles.polygons.is_empty() && obstacles.discs.is_empty() {
            out.push(FieldProblem::new(
                "cover.obstacle_radius",
                big_r,
                "too large: no disc of this radius fits inside any obstacle polygon",
            ));
        }
        // Explicit object discs are the ball model; an object polygon alone is covered with r.
        if let Some(poly) = &object_polygon {
            for (k, d) in object_discs.iter().enumerate() {
                let c = crate::geometry::P2::new(d[0], d[1]);
                if !poly.contains(&c) || poly.boundary_distance(&c) < d[2] {
                    out.push(FieldProblem::new(
                        format!("object.discs[{k}]"),
                        format!("{d:?}"),
                        "an object disc must lie inside the object polygon",
                    ));
                }
            }
        }
        let object = Object::try_from_input(
            to_discs(&object_discs),
            object_polygon.clone(),
            if object_discs.is_empty() {
                Some(small_r)
            } else {
                None
            },
            self.object.reference,
        )
        .map_err(|e| Error::Parse {
            file: file.to_string(),
            message: format!("cover.object_radius = {small_r}: {e}"),
        })?;
        if object.discs.is_empty() {
            out.push(FieldProblem::new(
                "cover.object_radius",
                small_r,
                "too large: no disc of this radius fits inside the object polygon",
            ));
        }
        if !out.is_empty() {
            return Err(Error::Invalid {
                file: file.to_string(),
                problems: out,
            });
        }
        let name = self.name.clone().unwrap_or_else(|| {
            std::path::Path::new(file)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| file.to_string())
        });
        Ok(Scene {
            name,
            source: SceneSource::File {
                path: file.to_string(),
            },
            bounds: Bounds::new(xmin, ymin, xmax, ymax),
            obstacles,
            object,
            cover: CoverSettings {
                obstacle_radius: big_r,
                object_radius: small_r,
            },
            probes: self
                .probe
                .iter()
                .map(|p| Probe {
                    name: p.name.clone(),
                    pose: Pose::new(p.x, p.y, p.theta),
                    region: p.region.clone(),
                })
                .collect(),
            truth: DesignedTruth {
                regions: self.truth.regions.clone(),
                connected: self.truth.connected.clone(),
            },
            warnings,
            known_paths: vec![],
            queries: self.queries.clone(),
            designed_widths: vec![],
        })
    }
}

fn explicit_to_arrays(d: &[Disc]) -> Vec<[f64; 3]> {
    d.iter().map(|d| [d.x, d.y, d.r]).collect()
}

impl Scene {
    /// The scene as a scene file (explicit discs and polygons as given; the object in its own
    /// frame with G at the origin). Loading it gives the same scene.
    pub fn to_scene_file(&self) -> SceneFile {
        // The object is written in its own frame, G at the origin, discs explicit.
        let explicit_object_discs = explicit_to_arrays(&self.object.discs);
        let mut obstacle: Vec<ObstacleFile> = self
            .obstacles
            .polygons
            .iter()
            .map(|p| ObstacleFile {
                polygon: Some(p.clone().into()),
                discs: None,
            })
            .collect();
        if !self.obstacles.explicit_discs.is_empty() {
            obstacle.push(ObstacleFile {
                polygon: None,
                discs: Some(explicit_to_arrays(&self.obstacles.explicit_discs)),
            });
        }
        SceneFile {
            name: Some(self.name.clone()),
            bounds: self.bounds.to_array(),
            cover: CoverFile {
                obstacle_radius: self.cover.obstacle_radius,
                object_radius: self.cover.object_radius,
            },
            obstacle,
            object: ObjectFile {
                polygon: self.object.polygon.clone().map(Into::into),
                discs: if explicit_object_discs.is_empty() {
                    None
                } else {
                    Some(explicit_object_discs)
                },
                reference: self.object.reference,
            },
            probe: self
                .probes
                .iter()
                .map(|p| ProbeFile {
                    name: p.name.clone(),
                    x: p.pose.x,
                    y: p.pose.y,
                    theta: p.pose.theta,
                    region: p.region.clone(),
                })
                .collect(),
            truth: TruthFile {
                regions: self.truth.regions.clone(),
                connected: self.truth.connected.clone(),
            },
            queries: self.queries.clone(),
        }
    }
}
