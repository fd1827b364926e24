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
//!   document order; an `<instance_node url="#id">` places the node `id` of
//!   `<library_nodes>` (with its own transforms and children) as a child, as Assimp's COLLADA
//!   loader resolves node instances. Nesting is followed to [`MAX_NODE_DEPTH`] levels and a
//!   file places at most [`MAX_INSTANCES`] geometry instances and [`MAX_TRIANGLES`]
//!   triangles; deeper or larger files are refused with an error naming the node. A file
//!   without a visual scene places every geometry at the identity.
//! - **Units.** `<asset><unit meter="s">` scales every coordinate by `s`: Assimp's COLLADA
//!   loader turns the unit into a scaling of the root node (unless the importer is told
//!   `AI_CONFIG_IMPORT_COLLADA_IGNORE_UNIT_SIZE`, which OMPL.app does not set).
//! - **Footprint.** Triangles are projected `(x, y, z) -> (x, y)`; projected triangles of zero
//!   area (up to `1e-12 x diag^2`) are dropped (the side faces of extruded meshes). The rest
//!   are merged into the outlines of their union ([`crate::interop::outline`]), so a wall built
//!   of many thin triangles is one polygon and is covered as one; holes of the union are split
//!   into overlapping hole-free pieces (overlap `R`) whose union is the same set. The robot's
//!   footprint must come out as one simple polygon without holes (non-convex is fine).
//! - **Poses: OMPL.app's robot reference point.** OMPL.app does not place the robot mesh's
//!   origin: `RigidBodyGeometry::computeGeometrySpecification` (omplapp
//!   `src/omplapp/geometry/RigidBodyGeometry.cpp`) records as `robotShift` the robot's centre
//!   from `getRobotCenter`, which is `scene::sceneCenter` (`geometry/detail/assimpUtil.cpp`):
//!   the mean of all vertices of the robot's meshes, placed by their node transforms; for
//!   `Motion_2D` its z is set to 0. The FCL checker (`geometry/detail/FCLMethodWrapper.h`,
//!   `getFCLModelFromScene`) subtracts that centre from every robot vertex before a state's
//!   transform is applied. So an OMPL pose `(x, y, theta)` puts the centre `c` at `(x, y)`
//!   and rotates about it. cagebench's G sits at `origin_in_input` in mesh coordinates, so the
//!   pose of G is `(x, y) + Rot(theta) (origin_in_input - c)` with the same `theta`; start,
//!   goal and every pose of the `.path` are mapped by this one rule. cagebench's centre is the
//!   mean of the distinct placed positions of each geometry instance (Assimp's
//!   `aiProcess_JoinIdenticalVertices` merges identical vertices; a vertex repeated only with
//!   other normals or texture coordinates counts once here and may count more than once in
//!   Assimp, which then gives another centre for meshes that are not symmetric about it).
//! - **Cover radii.** Defaults: `r = R = w / 4` with `w` the smaller side of the robot
//!   footprint's bounding box (gaps that matter are of the robot's size); for a robot whose
//!   inradius (sampled on a 64 x 64 grid) is below 90 % of `w / 2` (a thin non-convex robot)
//!   half that inradius instead, and halved until the footprint holds a disc; either can be set
//!   ([`CoverRadii`], the `SCENE` spec `problem.cfg:R=..,r=..`).
//! - **Bounds.** The scene bounds are the `.cfg` volume joined with the obstacles' bounds. The
//!   volume is not a wall: cagebench's free space is unbounded.

use super::outline::{triangle_outlines, Outlines};
use super::CoverRadii;
use crate::cover::{inner_cover, CoverParameters};
use crate::error::{Error, FieldProblem, Result};
use crate::geometry::{orient, Bounds, Polygon, Pose, P2};
use crate::scene::{
    CoverSettings, DesignedTruth, KnownPath, Object, Obstacles, Probe, ReferencePoint, Scene,
    SceneSource,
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
    /// OMPL.app's reference point of the robot (its vertex centroid, z dropped) in mesh
    /// coordinates: the point an OMPL pose places.
    pub reference: [f64; 2],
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
    /// The vertex centroid (module doc, "Poses").
    centre: [f64; 3],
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
    // Surface primitives this reader does not triangulate: refused, since dropping them would
    // lose obstacles (Assimp triangulates them).
    if let Some(p) = mesh.children().find(|c| {
        c.has_tag_name("polygons") || c.has_tag_name("trifans") || c.has_tag_name("tristrips")
    }) {
        return Err(parse_err(
            file,
            format!(
                "geometry `{gid}` <{}>: not supported (only <triangles> and <polylist> of triangles)",
                p.tag_name().name()
            ),
        ));
    }
    let mut out = vec![];
    for prim in mesh
        .children()
        .filter(|c| c.has_tag_name("triangles") || c.has_tag_name("polylist"))
    {
        let what = format!("geometry `{gid}` <{}>", prim.tag_name().name());
        let inputs: Vec<_> = children(prim, "input").collect();
        let max_offset = inputs
            .iter()
            .filter_map(|i| i.attribute("offset").and_then(|o| o.parse::<usize>().ok()))
            .max()
            .unwrap_or(0);
        if max_offset > 64 {
            return Err(parse_err(
                file,
                format!("{what} <input offset>: {max_offset} is too large (at most 64)"),
            ));
        }
        let stride = max_offset + 1;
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
                let base = idx.saturating_mul(*pstride);
                if base.checked_add(3).is_none_or(|end| end > pos.len()) {
                    return Err(parse_err(
                        file,
                        format!(
                            "{what} <p>: vertex index {idx} out of range ({} positions)",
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

/// Deepest nesting of `<node>` elements (an `<instance_node>` counts as one level more) that
/// is followed; deeper files are refused rather than risking the stack.
pub const MAX_NODE_DEPTH: usize = 256;
/// Most geometry instances one file may place (bounds the fan-out of `<instance_node>`).
pub const MAX_INSTANCES: usize = 100_000;
/// Most triangles one file may place.
pub const MAX_TRIANGLES: usize = 5_000_000;

/// What the node walk needs: the file (for errors) and the library nodes by id.
struct Walk<'a, 'i> {
    file: &'a Path,
    library: HashMap<&'a str, roxmltree::Node<'a, 'i>>,
}

fn walk_nodes(
    w: &Walk,
    node: roxmltree::Node,
    parent: &Matrix4<f64>,
    depth: usize,
    out: &mut Vec<(String, Matrix4<f64>)>,
) -> Result<()> {
    let id = node.attribute("id").unwrap_or("?");
    if depth >= MAX_NODE_DEPTH {
        return Err(parse_err(
            w.file,
            format!(
                "node `{id}`: <node> / <instance_node> nesting deeper than {MAX_NODE_DEPTH} levels"
            ),
        ));
    }
    let m = parent * node_transform(w.file, node)?;
    for c in node.children().filter(|c| c.is_element()) {
        if c.has_tag_name("instance_geometry") {
            if out.len() >= MAX_INSTANCES {
                return Err(parse_err(
                    w.file,
                    format!("node `{id}`: more than {MAX_INSTANCES} geometry instances"),
                ));
            }
            let url = c.attribute("url").unwrap_or("").trim_start_matches('#');
            out.push((url.to_string(), m));
        } else if c.has_tag_name("node") {
            walk_nodes(w, c, &m, depth + 1, out)?;
        } else if c.has_tag_name("instance_node") {
            let url = c.attribute("url").unwrap_or("");
            let target = url
                .strip_prefix('#')
                .and_then(|u| w.library.get(u))
                .ok_or_else(|| {
                    parse_err(
                        w.file,
                        format!(
                            "node `{id}` <instance_node url=\"{url}\">: no such node in <library_nodes>"
                        ),
                    )
                })?;
            walk_nodes(w, *target, &m, depth + 1, out)?;
        }
    }
    Ok(())
}

/// The `<asset><unit meter>` scale (Assimp applies it to the root node).
fn unit_scale(file: &Path, root: roxmltree::Node) -> Result<f64> {
    let Some(unit) = child(root, "asset").and_then(|a| child(a, "unit")) else {
        return Ok(1.0);
    };
    let Some(m) = unit.attribute("meter") else {
        return Ok(1.0);
    };
    match m.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(invalid(
            file,
            "asset/unit@meter",
            format!("`{m}`"),
            "expected a positive finite number",
        )),
    }
}

/// Deepest XML element nesting a `.dae` may have: the XML parser recurses per level, so a
/// deeper file is refused before it is parsed.
pub const MAX_XML_DEPTH: usize = 1024;

/// The line at which the element nesting of `text` first exceeds `limit`, if it does. A
/// lexical scan: comments, CDATA sections, processing instructions, declarations and quoted
/// attribute values are skipped; `<a>` opens, `</a>` closes, `<a/>` does neither.
fn xml_too_deep(text: &str, limit: usize) -> Option<usize> {
    let b = text.as_bytes();
    let (mut i, mut depth, mut line) = (0usize, 0usize, 1usize);
    let skip_to = |from: usize, pat: &[u8]| -> usize {
        b[from..]
            .windows(pat.len())
            .position(|w| w == pat)
            .map_or(b.len(), |k| from + k + pat.len())
    };
    while i < b.len() {
        if b[i] == b'\n' {
            line += 1;
        }
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        let end = if rest.starts_with(b"<!--") {
            skip_to(i + 4, b"-->")
        } else if rest.starts_with(b"<![CDATA[") {
            skip_to(i + 9, b"]]>")
        } else if rest.starts_with(b"<?") {
            skip_to(i + 2, b"?>")
        } else if rest.starts_with(b"<!") || rest.starts_with(b"</") {
            if rest.starts_with(b"</") {
                depth = depth.saturating_sub(1);
            }
            skip_to(i + 2, b">")
        } else {
            // a start tag: find its end outside quotes
            let mut j = i + 1;
            let mut quote = 0u8;
            while j < b.len() {
                let c = b[j];
                if quote != 0 {
                    if c == quote {
                        quote = 0;
                    }
                } else if c == b'"' || c == b'\'' {
                    quote = c;
                } else if c == b'>' {
                    break;
                }
                j += 1;
            }
            if j < b.len() && b[j - 1] != b'/' {
                depth += 1;
                if depth > limit {
                    return Some(line);
                }
            }
            j + 1
        };
        line += b[i + 1..end.min(b.len())]
            .iter()
            .filter(|&&c| c == b'\n')
            .count();
        i = end;
    }
    None
}

/// Reads a COLLADA file into a triangle mesh in the Y-up frame (module doc).
fn load_dae(file: &Path) -> Result<Mesh> {
    let text = read(file)?;
    if let Some(line) = xml_too_deep(&text, MAX_XML_DEPTH) {
        return Err(parse_err(
            file,
            format!("line {line}: XML elements nested deeper than {MAX_XML_DEPTH} levels"),
        ));
    }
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
    let root_matrix = up_matrix * Matrix4::new_scaling(unit_scale(file, root)?);
    let mut geoms: HashMap<String, Vec<[[f64; 3]; 3]>> = HashMap::new();
    let mut order = vec![];
    for lib in children(root, "library_geometries") {
        for g in children(lib, "geometry") {
            let id = g.attribute("id").unwrap_or("").to_string();
            geoms.insert(id.clone(), geometry_triangles(file, g)?);
            order.push(id);
        }
    }
    let mut library = HashMap::new();
    for lib in children(root, "library_nodes") {
        for n in children(lib, "node") {
            if let Some(id) = n.attribute("id") {
                library.insert(id, n);
            }
        }
    }
    let walk = Walk { file, library };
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
                walk_nodes(&walk, n, &Matrix4::identity(), 0, &mut instances)?;
            }
        }
        None => instances.extend(order.iter().map(|id| (id.clone(), Matrix4::identity()))),
    }
    let mut mesh = Mesh {
        positions: vec![],
        triangles: vec![],
        centre: [0.0; 3],
    };
    let mut index: HashMap<[u64; 3], usize> = HashMap::new();
    let (mut centre_sum, mut centre_count) = ([0.0f64; 3], 0usize);
    for (id, m) in &instances {
        let tris = geoms.get(id).ok_or_else(|| {
            parse_err(
                file,
                format!("instance_geometry url `#{id}`: no such geometry"),
            )
        })?;
        if mesh.triangles.len() + tris.len() > MAX_TRIANGLES {
            return Err(parse_err(
                file,
                format!("the visual scene places more than {MAX_TRIANGLES} triangles"),
            ));
        }
        let m = root_matrix * m;
        // The distinct positions of this instance, for the vertex centroid (module doc).
        let mut seen: std::collections::HashSet<[u64; 3]> = std::collections::HashSet::new();
        for t in tris {
            let mut tri = [0usize; 3];
            for (k, p) in t.iter().enumerate() {
                let q = m.transform_point(&nalgebra::Point3::new(p[0], p[1], p[2]));
                if !(q.x.is_finite() && q.y.is_finite() && q.z.is_finite()) {
                    return Err(parse_err(
                        file,
                        format!("instance of geometry `{id}`: a placed vertex is not finite"),
                    ));
                }
                let key = [q.x.to_bits(), q.y.to_bits(), q.z.to_bits()];
                if seen.insert(key) {
                    centre_sum[0] += q.x;
                    centre_sum[1] += q.y;
                    centre_sum[2] += q.z;
                    centre_count += 1;
                }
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
    let k = centre_count.max(1) as f64;
    mesh.centre = centre_sum.map(|v| v / k);
    Ok(mesh)
}

fn tri_area(t: &[P2; 3]) -> f64 {
    0.5 * orient(&t[0], &t[1], &t[2]).abs()
}

/// The largest distance to the boundary over an `n x n` grid of the polygon's bounding box
/// (a lower bound on its inradius; 0 if no grid point is inside).
fn sampled_inradius(p: &Polygon, n: usize) -> f64 {
    let b = p.bounds();
    let mut best: f64 = 0.0;
    for i in 0..n {
        for j in 0..n {
            let q = P2::new(
                b.xmin + b.width() * (i as f64 + 0.5) / n as f64,
                b.ymin + b.height() * (j as f64 + 0.5) / n as f64,
            );
            if p.contains(&q) {
                best = best.max(p.boundary_distance(&q));
            }
        }
    }
    best
}

/// The footprint of a mesh in the plane of motion: the union of its projected triangles as
/// hole-free simple polygons ([`crate::interop::outline`]), holes split with overlap `overlap`.
fn footprint(file: &Path, mesh: &Mesh, overlap: f64) -> Result<Outlines> {
    let mut b = Bounds::empty();
    for p in &mesh.positions {
        b.include_point(&P2::new(p[0], p[1]));
    }
    let diag = b.diagonal();
    let tris: Vec<[P2; 3]> = mesh
        .triangles
        .iter()
        .map(|t| t.map(|i| P2::new(mesh.positions[i][0], mesh.positions[i][1])))
        .filter(|t| tri_area(t) > 1e-12 * diag * diag)
        .collect();
    if tris.is_empty() {
        return Err(invalid(
            file,
            "footprint",
            format!("{} triangles", mesh.triangles.len()),
            "empty: every triangle projects to zero area in the plane of motion (x-y after up_axis)",
        ));
    }
    triangle_outlines(&tris, overlap).map_err(|e| {
        invalid(
            file,
            "footprint",
            format!("{} triangles", tris.len()),
            &format!("cannot outline the union of the projected triangles: {e}"),
        )
    })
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

/// The pose of G for an OMPL pose of the robot's reference point, G sitting at `offset` from
/// that point in mesh coordinates (module doc).
fn g_pose(x: f64, y: f64, theta: f64, origin: [f64; 2]) -> Pose {
    let (s, c) = theta.sin_cos();
    Pose::new(
        x + c * origin[0] - s * origin[1],
        y + s * origin[0] + c * origin[1],
        theta,
    )
}

/// Loads an OMPL.app planar problem `.cfg`, its meshes and the `.path` beside it (same stem),
/// with the cover radii asked for (each defaults as in the module doc). A `.path` that exists
/// is attached to the scene as a [`KnownPath`] `start -> goal` for the truth table.
pub fn load_ompl_problem(path: &Path, cover: impl Into<CoverRadii>) -> Result<OmplProblem> {
    let cover: CoverRadii = cover.into();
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
    let robot_mesh = load_dae(&robot_file)?;
    let robot = footprint(&robot_file, &robot_mesh, 0.0)?;
    if robot.polygons.len() != 1 || robot.holes > 0 {
        return Err(invalid(
            &robot_file,
            "footprint",
            format!("{} pieces, {} holes", robot.shapes, robot.holes),
            "the robot's footprint must be one simple polygon without holes",
        ));
    }
    let robot = robot
        .polygons
        .into_iter()
        .next()
        .unwrap_or_else(|| Polygon::new(vec![]));
    let rb = robot.bounds();
    let mut default = 0.25 * rb.width().min(rb.height());
    // A non-convex robot thinner than its bounding box (an L, say): half its (sampled)
    // inradius instead, so that its arms are covered too.
    let inradius = sampled_inradius(&robot, 64);
    if inradius < 0.9 * 2.0 * default {
        default = 0.5 * inradius;
    }
    // Should no disc of that radius fit after all: halve it until one does.
    for _ in 0..16 {
        // A sliver would halve the radius until the cover explodes: stop at the disc limit
        // (the cover below is then refused with the limit's message).
        let estimate = crate::cover::cover_estimate(&robot, &CoverParameters::new(default));
        if estimate > crate::limits::current().discs {
            break;
        }
        if !inner_cover(&robot, &CoverParameters::new(default))
            .discs
            .is_empty()
        {
            break;
        }
        default *= 0.5;
    }
    let (big_r, small_r) = (
        cover.obstacle.unwrap_or(default),
        cover.object.unwrap_or(default),
    );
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
    let world = footprint(&world_file, &load_dae(&world_file)?, big_r)?;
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
    let obstacles = Obstacles::try_new(world.polygons, vec![], big_r)
        .map_err(|e| invalid(path, "cover.R", big_r, &e.to_string()))?;
    let mut warnings = Scene::cover_warnings(&obstacles, big_r);
    if world.holes > 0 {
        warnings.push(format!(
            "{}: the world's footprint has {} holes; split into {} overlapping hole-free polygons",
            world_file.display(),
            world.holes,
            obstacles.polygons.len()
        ));
    }
    let mut bounds = obstacles.bounds();
    bounds.include_point(&P2::new(vmin[0], vmin[1]));
    bounds.include_point(&P2::new(vmax[0], vmax[1]));
    // OMPL.app's reference point: the robot's vertex centroid with z = 0 (module doc).
    let reference = [robot_mesh.centre[0], robot_mesh.centre[1]];
    let offset = [
        object.origin_in_input[0] - reference[0],
        object.origin_in_input[1] - reference[1],
    ];
    let probe = |name: &str, p: [f64; 3]| Probe {
        name: name.to_string(),
        pose: g_pose(p[0], p[1], p[2], offset),
        region: None,
    };
    let path_file = path.with_extension("path");
    let solution = if path_file.is_file() {
        Some(parse_path_file(&path_file, offset)?)
    } else {
        None
    };
    let known_paths = solution
        .iter()
        .map(|poses| KnownPath {
            from: "start".to_string(),
            to: "goal".to_string(),
            poses: poses.clone(),
            source: path_file.display().to_string(),
        })
        .collect();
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
        known_paths,
        queries: vec![],
        designed_widths: vec![],
    };
    Ok(OmplProblem {
        scene,
        solution_file: solution.as_ref().map(|_| path_file),
        solution,
        reference,
    })
}

/// [`load_ompl_problem`] keeping only the scene.
pub fn load_ompl_scene(path: &Path, cover: impl Into<CoverRadii>) -> Result<Scene> {
    Ok(load_ompl_problem(path, cover)?.scene)
}

/// The shipped solution's check for a `SCENE` argument naming an OMPL.app problem (with its
/// cover radii, `problem.cfg:R=..,r=..`); `None` for other specs or without a `.path`.
pub fn solution_report_for_spec(spec: &str) -> Result<Option<SolutionReport>> {
    let Some((file, params)) = super::split_file_spec(spec) else {
        return Ok(None);
    };
    if !file.ends_with(".cfg") {
        return Ok(None);
    }
    let cover = CoverRadii::parse(params, spec)?;
    Ok(check_solution(&load_ompl_problem(Path::new(file), cover)?))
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

    #[test]
    fn xml_depth_scan() {
        assert_eq!(xml_too_deep("", 2), None);
        assert_eq!(xml_too_deep("<a><b/><b></b></a>", 2), None);
        assert_eq!(xml_too_deep("<a>\n<b>\n<c>", 2), Some(3));
        assert_eq!(xml_too_deep("<a><!-- <b><c> --><x a='>'/></a>", 1), None);
        assert_eq!(xml_too_deep("<?xml version=\"1.0\"?><a/>", 0), None);
        assert_eq!(xml_too_deep("<?xml version=\"1.0\"?><a>", 0), Some(1));
    }

    #[test]
    fn g_pose_rotates_the_offset() {
        let p = g_pose(1.0, 2.0, std::f64::consts::FRAC_PI_2, [0.5, 0.0]);
        assert!((p.x - 1.0).abs() < 1e-12 && (p.y - 2.5).abs() < 1e-12);
    }
}
