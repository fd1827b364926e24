//! OMPL.app planar SE(2) problems as scenes: a `.cfg` problem file, its COLLADA 1.4 `.dae`
//! meshes for robot and world, and an optional `.path` solution beside it.
//!
//! # Conventions
//!
//! - **Up axis and plane of motion.** Meshes are brought into a Y-up frame the way Assimp (the
//!   mesh loader OMPL.app uses) does: `Z_UP` maps `(x, y, z) -> (x, z, -y)`, `X_UP` maps
//!   `(x, y, z) -> (-y, x, z)`, `Y_UP` (the COLLADA default) is kept. OMPL.app's SE(2) state
//!   takes `x` and `y` of that frame, so the plane of motion is its x-y plane and shapes are
//!   extruded along its z axis; the footprint is the projection `(x, y, z) -> (x, y)`.
//! - **Transforms.** Each `instance_geometry` of the visual scene (the one named by
//!   `scene/instance_visual_scene`, else the first) is placed by the product of its nodes'
//!   `matrix` (row-major 4x4), `translate`, `rotate` (axis, degrees) and `scale` elements, in
//!   document order. A file without a visual scene places every geometry at the identity.
//! - **Footprint.** Triangles are grouped into connected components (shared positions); each
//!   projected triangle of zero area (up to `1e-12 x diag^2`) is dropped, which is exact for
//!   closed extruded meshes (their side faces project onto the caps' outlines). A component
//!   whose projection is convex becomes one polygon, its convex hull: this is accepted only when
//!   pairwise interior-disjoint projected triangles (chosen greedily, largest first) fill the
//!   hull's area up to a relative `1e-9`, so the hull lies in the real footprint up to slivers
//!   of that relative size. Any other component is kept as its projected triangles, each an
//!   obstacle polygon of its own: their union is the footprint exactly, but the inner disc
//!   cover of a thin triangle may be empty (a scene warning says so), which weakens but never
//!   unsounds the ball model. The robot's footprint must come out as one convex polygon.
//! - **Poses.** OMPL poses place the robot mesh's origin; cagebench poses place the object's
//!   reference point G, which sits at `origin_in_input` in mesh coordinates. An OMPL pose
//!   `(x, y, theta)` becomes `(x, y) + Rot(theta) origin_in_input` with the same `theta`.
//! - **Cover radii.** Defaults: `r = R = w / 4` with `w` the smaller side of the robot
//!   footprint's bounding box (gaps that matter are of the robot's size).
//! - **Bounds.** The scene bounds are the `.cfg` volume joined with the obstacles' bounds. The
//!   volume is not a wall: cagebench's free space is unbounded.

use crate::error::{Error, FieldProblem, Result};
use crate::geometry::{orient, Bounds, Polygon, Pose, P2};
use crate::scene::{
    CoverSettings, DesignedTruth, Object, Obstacles, Probe, ReferencePoint, Scene, SceneSource,
};
use crate::truth::{check_witness, ClearanceModel, Geometry, PathCheck, Target};
use nalgebra::{Matrix4, Rotation3, Unit, Vector3};
use serde::Serialize;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// An OMPL.app problem loaded as a scene.
#[derive(Clone, Debug)]
pub struct OmplProblem {
    /// The scene, with probes `start` and `goal`.
    pub scene: Scene,
    /// The `.path` file beside the `.cfg`, if any.
    pub solution_file: Option<PathBuf>,
    /// Its poses, converted to poses of G.
    pub solution: Option<Vec<Pose>>,
}

/// What the shipped solution path shows.
#[derive(Clone, Debug, Serialize)]
pub struct SolutionReport {
    pub file: String,
    pub poses: usize,
    /// Clearance of `start` and `goal` for the polygons and the ball model.
    pub start_clearance: [f64; 2],
    pub goal_clearance: [f64; 2],
    /// `start -> path -> goal` checked as a witness for the polygons (certified segments).
    pub polygons: PathCheck,
    /// The same for the ball model.
    pub ball: PathCheck,
}

impl SolutionReport {
    /// Start and goal free and the path certified, for both geometries.
    pub fn is_witness(&self) -> bool {
        self.polygons.valid && self.ball.valid
    }
}

fn parse_err(file: &Path, message: impl Into<String>) -> Error {
    Error::Parse {
        file: file.display().to_string(),
        message: message.into(),
    }
}

fn invalid(file: &Path, field: &str, value: impl std::fmt::Display, message: &str) -> Error {
    Error::Invalid {
        file: file.display().to_string(),
        problems: vec![FieldProblem::new(field, value, message)],
    }
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|err| Error::Io {
        file: path.display().to_string(),
        err,
    })
}

/// The `[problem]` section of a `.cfg` file (other sections and unknown keys are ignored).
fn parse_cfg(path: &Path, text: &str) -> Result<BTreeMap<String, String>> {
    let mut section = String::new();
    let mut keys = BTreeMap::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with(';') {
            continue;
        }
        if let Some(rest) = line.strip_prefix('[') {
            let name = rest.strip_suffix(']').ok_or_else(|| {
                parse_err(path, format!("line {}: unclosed section `{line}`", i + 1))
            })?;
            section = name.trim().to_string();
            continue;
        }
        let (k, v) = line.split_once('=').ok_or_else(|| {
            parse_err(
                path,
                format!("line {}: expected `key = value`, found `{line}`", i + 1),
            )
        })?;
        if section == "problem" {
            keys.insert(k.trim().to_string(), v.trim().to_string());
        }
    }
    Ok(keys)
}

fn cfg_str<'a>(path: &Path, keys: &'a BTreeMap<String, String>, key: &str) -> Result<&'a str> {
    keys.get(key).map(|s| s.as_str()).ok_or_else(|| {
        invalid(
            path,
            &format!("problem.{key}"),
            "(missing)",
            "required key is missing",
        )
    })
}

fn cfg_num(path: &Path, keys: &BTreeMap<String, String>, key: &str) -> Result<f64> {
    let s = cfg_str(path, keys, key)?;
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(invalid(
            path,
            &format!("problem.{key}"),
            format!("`{s}`"),
            "expected a finite number",
        )),
    }
}

/// A triangle soup placed in the Y-up frame.
struct Mesh {
    positions: Vec<[f64; 3]>,
    triangles: Vec<[usize; 3]>,
}

fn numbers(file: &Path, what: &str, text: &str) -> Result<Vec<f64>> {
    text.split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| parse_err(file, format!("{what}: `{t}` is not a finite number")))
        })
        .collect()
}

fn indices(file: &Path, what: &str, text: &str) -> Result<Vec<usize>> {
    text.split_whitespace()
        .map(|t| {
            t.parse::<usize>()
                .map_err(|_| parse_err(file, format!("{what}: `{t}` is not an index")))
        })
        .collect()
}

fn child<'a, 'i>(n: roxmltree::Node<'a, 'i>, name: &str) -> Option<roxmltree::Node<'a, 'i>> {
    n.children().find(|c| c.has_tag_name(name))
}

fn children<'a, 'i>(
    n: roxmltree::Node<'a, 'i>,
    name: &'a str,
) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> + 'a {
    n.children().filter(move |c| c.has_tag_name(name))
}

/// Triangles of one `<geometry>`, as position triples.
fn geometry_triangles(file: &Path, geom: roxmltree::Node) -> Result<Vec<[[f64; 3]; 3]>> {
    let gid = geom.attribute("id").unwrap_or("?");
    let Some(mesh) = child(geom, "mesh") else {
        return Ok(vec![]);
    };
    let mut sources: HashMap<String, (Vec<f64>, usize)> = HashMap::new();
    for s in children(mesh, "source") {
        let id = s.attribute("id").unwrap_or("").to_string();
        let Some(fa) = child(s, "float_array") else {
            continue;
        };
        let v = numbers(
            file,
            &format!("geometry `{gid}` source `{id}`"),
            fa.text().unwrap_or(""),
        )?;
        let stride = child(s, "technique_common")
            .and_then(|t| child(t, "accessor"))
            .and_then(|a| a.attribute("stride"))
            .and_then(|t| t.parse::<usize>().ok())
            .unwrap_or(3);
        sources.insert(id, (v, stride.max(1)));
    }
    let mut vertices: HashMap<String, String> = HashMap::new();
    for v in children(mesh, "vertices") {
        if let Some(inp) =
            children(v, "input").find(|i| i.attribute("semantic") == Some("POSITION"))
        {
            let src = inp
                .attribute("source")
                .unwrap_or("")
                .trim_start_matches('#');
            vertices.insert(v.attribute("id").unwrap_or("").to_string(), src.to_string());
        }
    }
    let mut out = vec![];
    for prim in mesh
        .children()
        .filter(|c| c.has_tag_name("triangles") || c.has_tag_name("polylist"))
    {
        let what = format!("geometry `{gid}` <{}>", prim.tag_name().name());
        let inputs: Vec<_> = children(prim, "input").collect();
        let stride = inputs
            .iter()
            .filter_map(|i| i.attribute("offset").and_then(|o| o.parse::<usize>().ok()))
            .max()
            .map_or(1, |m| m + 1);
        let vin = inputs
            .iter()
            .find(|i| i.attribute("semantic") == Some("VERTEX"))
            .ok_or_else(|| parse_err(file, format!("{what}: no VERTEX input")))?;
        let offset = vin
            .attribute("offset")
            .and_then(|o| o.parse::<usize>().ok())
            .unwrap_or(0);
        let vid = vin
            .attribute("source")
            .unwrap_or("")
            .trim_start_matches('#');
        let pos_id = vertices.get(vid).map(|s| s.as_str()).unwrap_or(vid);
        let (pos, pstride) = sources.get(pos_id).ok_or_else(|| {
            parse_err(
                file,
                format!("{what}: position source `{pos_id}` not found"),
            )
        })?;
        if *pstride < 3 {
            return Err(parse_err(
                file,
                format!("{what}: positions have stride {pstride} < 3"),
            ));
        }
        if prim.has_tag_name("polylist") {
            let vc = child(prim, "vcount").and_then(|n| n.text()).unwrap_or("");
            if let Some(bad) = indices(file, &format!("{what} <vcount>"), vc)?
                .iter()
                .find(|&&c| c != 3)
            {
                return Err(parse_err(
                    file,
                    format!("{what}: a polygon has {bad} vertices; only triangles are supported"),
                ));
            }
        }
        let p = indices(
            file,
            &format!("{what} <p>"),
            child(prim, "p").and_then(|n| n.text()).unwrap_or(""),
        )?;
        if p.len() % (3 * stride) != 0 {
            return Err(parse_err(
                file,
                format!(
                    "{what}: <p> has {} indices, not a multiple of 3 x {stride}",
                    p.len()
                ),
            ));
        }
        for tri in p.chunks(3 * stride) {
            let mut t = [[0.0; 3]; 3];
            for (k, corner) in t.iter_mut().enumerate() {
                let idx = tri[k * stride + offset];
                let base = idx * pstride;
                if base + 3 > pos.len() {
                    return Err(parse_err(
                        file,
                        format!(
                            "{what}: vertex index {idx} out of range ({} positions)",
                            pos.len() / pstride
                        ),
                    ));
                }
                *corner = [pos[base], pos[base + 1], pos[base + 2]];
            }
            out.push(t);
        }
    }
    Ok(out)
}

fn node_transform(file: &Path, node: roxmltree::Node) -> Result<Matrix4<f64>> {
    let mut m = Matrix4::identity();
    for c in node.children().filter(|c| c.is_element()) {
        let name = c.tag_name().name();
        let what = format!("node `{}` <{name}>", node.attribute("id").unwrap_or("?"));
        let need = |n: usize| -> Result<Vec<f64>> {
            let v = numbers(file, &what, c.text().unwrap_or(""))?;
            if v.len() != n {
                return Err(parse_err(
                    file,
                    format!("{what}: expected {n} numbers, found {}", v.len()),
                ));
            }
            Ok(v)
        };
        let local = match name {
            "matrix" => Matrix4::from_row_slice(&need(16)?),
            "translate" => {
                let v = need(3)?;
                Matrix4::new_translation(&Vector3::new(v[0], v[1], v[2]))
            }
            "scale" => {
                let v = need(3)?;
                Matrix4::new_nonuniform_scaling(&Vector3::new(v[0], v[1], v[2]))
            }
            "rotate" => {
                let v = need(4)?;
                let axis = Vector3::new(v[0], v[1], v[2]);
                if axis.norm() == 0.0 {
                    return Err(parse_err(file, format!("{what}: zero rotation axis")));
                }
                Rotation3::from_axis_angle(&Unit::new_normalize(axis), v[3].to_radians())
                    .to_homogeneous()
            }
            "lookat" | "skew" => {
                return Err(parse_err(file, format!("{what}: transform not supported")));
            }
            _ => continue,
        };
        m *= local;
    }
    Ok(m)
}

fn walk_nodes(
    file: &Path,
    node: roxmltree::Node,
    parent: &Matrix4<f64>,
    out: &mut Vec<(String, Matrix4<f64>)>,
) -> Result<()> {
    let m = parent * node_transform(file, node)?;
    for c in node.children().filter(|c| c.is_element()) {
        if c.has_tag_name("instance_geometry") {
            let url = c.attribute("url").unwrap_or("").trim_start_matches('#');
            out.push((url.to_string(), m));
        } else if c.has_tag_name("node") {
            walk_nodes(file, c, &m, out)?;
        }
    }
    Ok(())
}

/// Reads a COLLADA file into a triangle mesh in the Y-up frame (module doc).
fn load_dae(file: &Path) -> Result<Mesh> {
    let text = read(file)?;
    let doc =
        roxmltree::Document::parse(&text).map_err(|e| parse_err(file, format!("not XML: {e}")))?;
    let root = doc.root_element();
    if !root.has_tag_name("COLLADA") {
        return Err(parse_err(
            file,
            format!(
                "root element is <{}>, not <COLLADA>",
                root.tag_name().name()
            ),
        ));
    }
    let up = child(root, "asset")
        .and_then(|a| child(a, "up_axis"))
        .and_then(|u| u.text())
        .map(|t| t.trim().to_string())
        .unwrap_or_else(|| "Y_UP".to_string());
    let up_matrix = match up.as_str() {
        "Y_UP" => Matrix4::identity(),
        "Z_UP" => Matrix4::new(
            1., 0., 0., 0., 0., 0., 1., 0., 0., -1., 0., 0., 0., 0., 0., 1.,
        ),
        "X_UP" => Matrix4::new(
            0., -1., 0., 0., 1., 0., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.,
        ),
        other => {
            return Err(parse_err(
                file,
                format!("up_axis `{other}`: expected X_UP, Y_UP or Z_UP"),
            ))
        }
    };
    let mut geoms: HashMap<String, Vec<[[f64; 3]; 3]>> = HashMap::new();
    let mut order = vec![];
    for lib in children(root, "library_geometries") {
        for g in children(lib, "geometry") {
            let id = g.attribute("id").unwrap_or("").to_string();
            geoms.insert(id.clone(), geometry_triangles(file, g)?);
            order.push(id);
        }
    }
    let wanted = child(root, "scene")
        .and_then(|s| child(s, "instance_visual_scene"))
        .and_then(|i| i.attribute("url"))
        .map(|u| u.trim_start_matches('#').to_string());
    let scenes: Vec<_> = children(root, "library_visual_scenes")
        .flat_map(|l| children(l, "visual_scene"))
        .collect();
    let vs = match &wanted {
        Some(id) => scenes
            .iter()
            .find(|s| s.attribute("id") == Some(id.as_str()))
            .or(scenes.first()),
        None => scenes.first(),
    };
    let mut instances = vec![];
    match vs {
        Some(vs) => {
            for n in children(*vs, "node") {
                walk_nodes(file, n, &Matrix4::identity(), &mut instances)?;
            }
        }
        None => instances.extend(order.iter().map(|id| (id.clone(), Matrix4::identity()))),
    }
    let mut mesh = Mesh {
        positions: vec![],
        triangles: vec![],
    };
    let mut index: HashMap<[u64; 3], usize> = HashMap::new();
    for (id, m) in &instances {
        let tris = geoms.get(id).ok_or_else(|| {
            parse_err(
                file,
                format!("instance_geometry url `#{id}`: no such geometry"),
            )
        })?;
        let m = up_matrix * m;
        for t in tris {
            let mut tri = [0usize; 3];
            for (k, p) in t.iter().enumerate() {
                let q = m.transform_point(&nalgebra::Point3::new(p[0], p[1], p[2]));
                let key = [q.x.to_bits(), q.y.to_bits(), q.z.to_bits()];
                let n = mesh.positions.len();
                tri[k] = *index.entry(key).or_insert_with(|| {
                    mesh.positions.push([q.x, q.y, q.z]);
                    n
                });
            }
            mesh.triangles.push(tri);
        }
    }
    if mesh.triangles.is_empty() {
        return Err(parse_err(
            file,
            "no triangles (no <triangles> or <polylist> placed by the visual scene)",
        ));
    }
    Ok(mesh)
}

/// Convex hull (counter-clockwise, collinear points dropped), Andrew's monotone chain.
fn convex_hull(points: &[P2]) -> Vec<P2> {
    let mut p: Vec<P2> = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let mut hull: Vec<P2> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &P2>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for q in iter {
            while hull.len() >= start + 2
                && orient(&hull[hull.len() - 2], &hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(*q);
        }
        hull.pop();
    }
    hull
}

fn tri_area(t: &[P2; 3]) -> f64 {
    0.5 * orient(&t[0], &t[1], &t[2]).abs()
}

/// Whether two triangles have interiors disjoint (up to an overlap of width `eps`): some edge
/// line of one has the other triangle on its outer side.
fn interiors_disjoint(a: &[P2; 3], b: &[P2; 3], eps: f64) -> bool {
    let separated = |s: &[P2; 3], o: &[P2; 3]| {
        let sign = orient(&s[0], &s[1], &s[2]).signum();
        (0..3).any(|i| {
            let (p, q) = (s[i], s[(i + 1) % 3]);
            let len = (q - p).norm();
            len > 0.0 && o.iter().all(|v| sign * orient(&p, &q, v) / len <= eps)
        })
    };
    separated(a, b) || separated(b, a)
}

/// Footprint polygons of projected triangles of one component (module doc): the hull when the
/// triangles provably fill it, else the triangles themselves.
fn component_footprint(tris: &[[P2; 3]], eps: f64) -> Vec<Polygon> {
    let pts: Vec<P2> = tris.iter().flatten().copied().collect();
    let hull = convex_hull(&pts);
    if hull.len() >= 3 {
        let hull_area = Polygon::new(hull.clone()).area();
        let mut sorted: Vec<&[P2; 3]> = tris.iter().collect();
        sorted.sort_by(|a, b| tri_area(b).total_cmp(&tri_area(a)));
        let mut picked: Vec<&[P2; 3]> = vec![];
        let mut filled = 0.0;
        for t in sorted {
            if picked.iter().all(|p| interiors_disjoint(p, t, eps)) {
                filled += tri_area(t);
                picked.push(t);
            }
        }
        if filled >= hull_area * (1.0 - 1e-9) {
            return vec![Polygon::new(hull)];
        }
    }
    let mut seen = std::collections::HashSet::new();
    let mut out = vec![];
    for t in tris {
        let mut key: Vec<[u64; 2]> = t.iter().map(|p| [p.x.to_bits(), p.y.to_bits()]).collect();
        key.sort();
        if seen.insert(key) {
            out.push(Polygon::new(t.to_vec()));
        }
    }
    out
}

/// The footprint of a mesh in the plane of motion, one entry per connected component.
fn footprint(file: &Path, mesh: &Mesh) -> Result<Vec<Polygon>> {
    let mut b = Bounds::empty();
    for p in &mesh.positions {
        b.include_point(&P2::new(p[0], p[1]));
    }
    let diag = b.diagonal();
    let eps = 1e-9 * diag;
    let n = mesh.positions.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for t in &mesh.triangles {
        for k in 1..3 {
            let (a, c) = (find(&mut parent, t[0]), find(&mut parent, t[k]));
            parent[a] = c;
        }
    }
    let mut groups: BTreeMap<usize, Vec<[P2; 3]>> = BTreeMap::new();
    for t in &mesh.triangles {
        let pr = t.map(|i| P2::new(mesh.positions[i][0], mesh.positions[i][1]));
        if tri_area(&pr) <= 1e-12 * diag * diag {
            continue;
        }
        groups.entry(find(&mut parent, t[0])).or_default().push(pr);
    }
    if groups.is_empty() {
        return Err(invalid(
            file,
            "footprint",
            format!("{} triangles", mesh.triangles.len()),
            "empty: every triangle projects to zero area in the plane of motion (x-y after up_axis)",
        ));
    }
    Ok(groups
        .values()
        .flat_map(|g| component_footprint(g, eps))
        .collect())
}

fn parse_path_file(file: &Path, origin: [f64; 2]) -> Result<Vec<Pose>> {
    let text = read(file)?;
    let mut poses = vec![];
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let v: Vec<&str> = line.split_whitespace().collect();
        let nums: Option<Vec<f64>> = v
            .iter()
            .map(|t| t.parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect();
        match nums {
            Some(n) if n.len() == 3 => poses.push(g_pose(n[0], n[1], n[2], origin)),
            _ => {
                return Err(parse_err(
                    file,
                    format!(
                        "line {}: expected three finite numbers `x y theta`, found `{}`",
                        i + 1,
                        line.trim()
                    ),
                ))
            }
        }
    }
    if poses.is_empty() {
        return Err(parse_err(file, "no poses"));
    }
    Ok(poses)
}

/// The pose of G for an OMPL pose of the mesh origin (module doc).
fn g_pose(x: f64, y: f64, theta: f64, origin: [f64; 2]) -> Pose {
    let (s, c) = theta.sin_cos();
    Pose::new(
        x + c * origin[0] - s * origin[1],
        y + s * origin[0] + c * origin[1],
        theta,
    )
}

/// Loads an OMPL.app planar problem `.cfg`, its meshes and the `.path` beside it (same stem),
/// with cover radii `(R, r)` or the defaults of the module doc.
pub fn load_ompl_problem(path: &Path, cover: Option<(f64, f64)>) -> Result<OmplProblem> {
    let keys = parse_cfg(path, &read(path)?)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let robot_file = dir.join(cfg_str(path, &keys, "robot")?);
    let world_file = dir.join(cfg_str(path, &keys, "world")?);
    let num = |k: &str| cfg_num(path, &keys, k);
    let start = [num("start.x")?, num("start.y")?, num("start.theta")?];
    let goal = [num("goal.x")?, num("goal.y")?, num("goal.theta")?];
    let vmin = [num("volume.min.x")?, num("volume.min.y")?];
    let vmax = [num("volume.max.x")?, num("volume.max.y")?];
    for (name, f) in [("robot", &robot_file), ("world", &world_file)] {
        if !f.is_file() {
            return Err(invalid(
                path,
                &format!("problem.{name}"),
                f.display(),
                "mesh file not found",
            ));
        }
    }
    let robot = footprint(&robot_file, &load_dae(&robot_file)?)?;
    let world = footprint(&world_file, &load_dae(&world_file)?)?;
    if robot.len() != 1 {
        return Err(invalid(
            &robot_file,
            "footprint",
            format!("{} polygons", robot.len()),
            "the robot's footprint must be one convex polygon",
        ));
    }
    let robot = robot
        .into_iter()
        .next()
        .unwrap_or_else(|| Polygon::new(vec![]));
    let rb = robot.bounds();
    let default = 0.25 * rb.width().min(rb.height());
    let (big_r, small_r) = cover.unwrap_or((default, default));
    for (k, v) in [("R", big_r), ("r", small_r)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(invalid(
                path,
                &format!("cover.{k}"),
                v,
                "must be a positive number",
            ));
        }
    }
    let object = Object::try_from_input(
        vec![],
        Some(robot),
        Some(small_r),
        ReferencePoint::Enclosing,
    )
    .map_err(|e| invalid(path, "cover.r", small_r, &e.to_string()))?;
    if object.discs.is_empty() {
        return Err(invalid(
            path,
            "cover.r",
            small_r,
            "too large: no disc of this radius fits inside the robot footprint",
        ));
    }
    let obstacles = Obstacles::try_new(world, vec![], big_r)
        .map_err(|e| invalid(path, "cover.R", big_r, &e.to_string()))?;
    let warnings = Scene::cover_warnings(&obstacles, big_r);
    let mut bounds = obstacles.bounds();
    bounds.include_point(&P2::new(vmin[0], vmin[1]));
    bounds.include_point(&P2::new(vmax[0], vmax[1]));
    let origin = object.origin_in_input;
    let probe = |name: &str, p: [f64; 3]| Probe {
        name: name.to_string(),
        pose: g_pose(p[0], p[1], p[2], origin),
        region: None,
    };
    let scene = Scene {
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
            obstacle_radius: big_r,
            object_radius: small_r,
        },
        probes: vec![probe("start", start), probe("goal", goal)],
        truth: DesignedTruth::default(),
        warnings,
    };
    let path_file = path.with_extension("path");
    let solution = if path_file.is_file() {
        Some(parse_path_file(&path_file, origin)?)
    } else {
        None
    };
    Ok(OmplProblem {
        scene,
        solution_file: solution.as_ref().map(|_| path_file),
        solution,
    })
}

/// [`load_ompl_problem`] keeping only the scene.
pub fn load_ompl_scene(path: &Path, cover: Option<(f64, f64)>) -> Result<Scene> {
    Ok(load_ompl_problem(path, cover)?.scene)
}

/// Checks the shipped solution as a witness `start -> path -> goal` for the polygons and the
/// ball model (certified segments, METHOD.md section 6); `None` without a `.path` file.
pub fn check_solution(problem: &OmplProblem) -> Option<SolutionReport> {
    let path = problem.solution.as_ref()?;
    let scene = &problem.scene;
    let (start, goal) = (scene.probe("start")?.pose, scene.probe("goal")?.pose);
    let clr = |p: &Pose| {
        [Geometry::Polygons, Geometry::Ball].map(|g| ClearanceModel::new(scene, g).clearance(p))
    };
    Some(SolutionReport {
        file: problem
            .solution_file
            .as_ref()
            .map_or_else(String::new, |f| f.display().to_string()),
        poses: path.len(),
        start_clearance: clr(&start),
        goal_clearance: clr(&goal),
        polygons: check_witness(scene, Geometry::Polygons, &start, &Target::Pose(goal), path),
        ball: check_witness(scene, Geometry::Ball, &start, &Target::Pose(goal), path),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> [P2; 3] {
        [
            P2::new(a[0], a[1]),
            P2::new(b[0], b[1]),
            P2::new(c[0], c[1]),
        ]
    }

    #[test]
    fn degenerate_hull_inputs() {
        assert!(convex_hull(&[]).is_empty());
        assert_eq!(
            convex_hull(&[P2::new(1.0, 1.0), P2::new(1.0, 1.0)]).len(),
            1
        );
        let line = [P2::new(0.0, 0.0), P2::new(1.0, 0.0), P2::new(2.0, 0.0)];
        assert_eq!(convex_hull(&line).len(), 2);
    }

    #[test]
    fn square_caps_become_one_hull() {
        // top and bottom caps of a unit box: four triangles, two of them duplicates
        let t = vec![
            tri([0., 0.], [1., 0.], [1., 1.]),
            tri([0., 0.], [1., 1.], [0., 1.]),
            tri([0., 0.], [1., 1.], [1., 0.]),
            tri([0., 0.], [0., 1.], [1., 1.]),
        ];
        let f = component_footprint(&t, 1e-9);
        assert_eq!(f.len(), 1);
        assert!((f[0].area() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn l_shape_is_kept_as_triangles() {
        // L = [0,2]x[0,1] joined with [0,1]x[1,2]; its hull would cover the notch
        let t = vec![
            tri([0., 0.], [2., 0.], [2., 1.]),
            tri([0., 0.], [2., 1.], [0., 1.]),
            tri([0., 1.], [1., 1.], [1., 2.]),
            tri([0., 1.], [1., 2.], [0., 2.]),
        ];
        let f = component_footprint(&t, 1e-9);
        assert_eq!(f.len(), 4);
        let notch = P2::new(1.5, 1.5);
        assert!(f.iter().all(|p| !p.contains(&notch)));
        let area: f64 = f.iter().map(|p| p.area()).sum();
        assert!((area - 3.0).abs() < 1e-12);
    }

    #[test]
    fn overlapping_triangles_do_not_fill_a_hull() {
        // two overlapping triangles that do not fill their hull
        let t = vec![
            tri([0., 0.], [2., 0.], [0., 2.]),
            tri([2., 0.], [2., 2.], [0.5, 0.5]),
        ];
        let f = component_footprint(&t, 1e-9);
        assert_eq!(f.len(), 2);
    }

    #[test]
    fn g_pose_rotates_the_origin_offset() {
        let p = g_pose(1.0, 2.0, std::f64::consts::FRAC_PI_2, [0.5, 0.0]);
        assert!((p.x - 1.0).abs() < 1e-12 && (p.y - 2.5).abs() < 1e-12);
    }
}
