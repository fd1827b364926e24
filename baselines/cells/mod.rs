//! Baseline: certified cell decomposition of (x, y, theta) (METHOD.md section 5), after
//! Zhang, Kim and Manocha, "Efficient cell labelling and path non-existence computation using
//! C-obstacle query", IJRR 2008.
//!
//! Pipeline: [`subdivide`] the box `bounds grown by the object's radius x [0, 2 pi)` into
//! leaves labelled FULL / FREE / MIXED by one certified distance query each ([`label`]), then
//! [`connect`] the non-FULL leaves by face adjacency (theta wraps; the outside is free and
//! unbounded). A component not joined to infinity is a proved cage; two configurations in
//! different components are proved disconnected.
//!
//! Soundness rests on: FULL leaves collide (ball model) on their whole closed box with margin
//! `tolerance`; leaves tile the box; the outside of the box is free (the box holds every
//! obstacle grown by the object's radius); face adjacency loses no path (see [`connect`]).

mod connect;
mod label;
mod subdivide;

pub use connect::{Components, UnionFind, NO_COMPONENT};
pub use label::{Bounded, BoundedBallQuery, Labeller};
pub use subdivide::{Frame, IBox, Label, Leaf, Node, Subdivision, N};

use crate::collision::{BallModel, PolygonModel};
use crate::error::{Error, Result};
use crate::geometry::{wrap_angle, Bounds, Pose};
use crate::method::{
    ComponentInfo, Location, Method, ParamReader, ParamSpec, ParamValue, Params, Prepared,
    Solution, VolumeBounds,
};
use crate::scene::Scene;
use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::time::Instant;
use subdivide::SubdivisionSettings;

/// Default smallest cell, as a fraction of the object's radius.
pub const DEFAULT_MIN_CELL: f64 = 0.05;
/// Default memory guard on the number of leaves.
pub const DEFAULT_MAX_CELLS: usize = 20_000_000;

/// The cell-decomposition method. Build it with `CellMethod::default()`; its parameters come
/// with each run (see [`Method::parameters`]).
#[derive(Clone, Debug, Default)]
pub struct CellMethod {
    _private: (),
}

/// Which geometry decides FREE.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellGeometry {
    Ball,
    Polygons,
}

impl CellGeometry {
    fn name(self) -> &'static str {
        match self {
            CellGeometry::Ball => "ball",
            CellGeometry::Polygons => "polygons",
        }
    }
}

/// Resolved parameters of one run.
#[derive(Clone, Debug)]
pub struct CellParameters {
    /// Smallest cell as a fraction of the object's radius.
    pub min_cell: f64,
    pub max_cells: usize,
    /// Geometry asked for.
    pub geometry: CellGeometry,
    /// Geometry used to decide FREE (`Ball` when the scene has no polygons).
    pub free_geometry: CellGeometry,
    /// Certificate margin (a length).
    pub tolerance: f64,
    /// The object is grown by this much (see the `grow` parameter).
    pub grow: f64,
}

impl Method for CellMethod {
    fn name(&self) -> &'static str {
        "cells"
    }

    fn description(&self) -> &'static str {
        "certified cell decomposition of (x, y, theta): adaptive subdivision into FREE / FULL / \
         MIXED cells, components by face adjacency (Zhang, Kim, Manocha, IJRR 2008)"
    }

    fn parameters(&self) -> Vec<ParamSpec> {
        vec![
            ParamSpec {
                key: "min_cell",
                default: Some(ParamValue::Float(DEFAULT_MIN_CELL)),
                doc: "smallest cell: MIXED cells are split while their longest extent in the \
                      motion metric (x, y, rho * theta) exceeds min_cell x the object's radius",
            },
            ParamSpec {
                key: "max_cells",
                default: Some(ParamValue::Int(DEFAULT_MAX_CELLS as i64)),
                doc: "memory guard: refuse the scene when the subdivision would need more leaves",
            },
            ParamSpec {
                key: "geometry",
                default: Some(ParamValue::Str("ball".to_string())),
                doc: "geometry that decides FREE: ball (the ball model) or polygons (the real \
                      polygons where the scene has them; FULL is always decided on the ball model)",
            },
            ParamSpec {
                key: "tolerance",
                default: None,
                doc:
                    "certificate margin, a length (default: the scene's tolerance, 1e-9 x (bounds \
                      diagonal + 1e-5 x largest coordinate magnitude)); FULL and FREE need the distance to beat the cell's motion bound by it",
            },
            ParamSpec {
                key: "grow",
                default: Some(ParamValue::Float(0.0)),
                doc: "grow the object by DELTA >= 0: every certificate then holds for the object offset by DELTA (ball model: discs r_i + DELTA; polygons: the polygon separation minus DELTA decides FREE; the box grows by DELTA more); the motion bounds and min_cell keep the object as given",
            },
        ]
    }

    fn prepare(
        &self,
        scene: &Scene,
        given: &BTreeMap<String, String>,
    ) -> Result<Box<dyn Prepared>> {
        Ok(Box::new(self.prepare_cells(scene, given)?))
    }
}

impl CellMethod {
    /// [`Method::prepare`] with the concrete type (tests and tools inspect the leaves).
    pub fn prepare_cells(
        &self,
        scene: &Scene,
        given: &BTreeMap<String, String>,
    ) -> Result<PreparedCells> {
        let reader = ParamReader {
            method: self.name(),
            given,
        };
        reader.check_known(&self.parameters())?;
        let min_cell = reader.positive_f64("min_cell")?.unwrap_or(DEFAULT_MIN_CELL);
        let max_cells = reader.usize("max_cells")?.unwrap_or(DEFAULT_MAX_CELLS);
        if max_cells == 0 {
            return Err(reader.reject("max_cells", max_cells, "must be at least 1"));
        }
        if let Err(e) = crate::limits::check_count(
            "the cell budget",
            "cells",
            max_cells as f64,
            crate::limits::BYTES_PER_CELL,
        ) {
            return Err(reader.reject("max_cells", max_cells, e));
        }
        let geometry = match reader.choice("geometry", &["ball", "polygons"])?.as_deref() {
            Some("polygons") => CellGeometry::Polygons,
            _ => CellGeometry::Ball,
        };
        let tolerance = reader
            .positive_f64("tolerance")?
            .unwrap_or(scene.tolerance());
        let grow = match reader.f64("grow")? {
            Some(g) if g < 0.0 => return Err(reader.reject("grow", g, "must be >= 0")),
            Some(g) => g,
            None => 0.0,
        };
        let refuse = |reason: String| Error::Refused {
            method: self.name().to_string(),
            scene: scene.name.clone(),
            reason,
        };
        if scene.object.discs.is_empty() {
            return Err(refuse(
                "the object has no discs (empty ball model)".to_string(),
            ));
        }
        let radius = scene.object.diam();
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(refuse(format!(
                "the object's radius is {radius}, not positive"
            )));
        }
        let free_geometry = if geometry == CellGeometry::Polygons && scene.has_polygons() {
            CellGeometry::Polygons
        } else {
            CellGeometry::Ball
        };
        // The box holds every obstacle, grown by the (grown) object's radius: outside it the
        // object touches nothing, so the outside is free (and connected).
        let mut b: Bounds = scene.bounds;
        let ob = scene.obstacles.bounds();
        for d in &scene.obstacles.discs {
            b.include_disc(d);
        }
        if !ob.is_empty() {
            b.include_point(&crate::geometry::P2::new(ob.xmin, ob.ymin));
            b.include_point(&crate::geometry::P2::new(ob.xmax, ob.ymax));
        }
        if b.is_empty() {
            return Err(refuse("the scene's bounds are empty".to_string()));
        }
        let b = b.grown(radius + grow + tolerance);
        let params = CellParameters {
            min_cell,
            max_cells,
            geometry,
            free_geometry,
            tolerance,
            grow,
        };
        // The ball model of the grown object: its signed distance is the grown object's.
        // Motion bounds (`rho`, `diam`) stay those of the object as given: the grown object at
        // a pose is the given one offset by `grow`, so its separation at a nearby pose is the
        // given object's separation there minus `grow`, and that moves no more than the given
        // object's points do.
        let ball = BallModel::from_discs(
            scene.obstacles.discs.clone(),
            scene.object.grown_discs(grow),
        );
        let labeller = Labeller {
            ball: BoundedBallQuery::new(&ball),
            rho_ball: scene.object.rho(),
            polygons: (free_geometry == CellGeometry::Polygons).then(|| PolygonModel::new(scene)),
            diam: radius,
            tol: tolerance,
            grow,
        };
        Ok(PreparedCells {
            scene_name: scene.name.clone(),
            params,
            radius,
            frame: Frame::new(b.xmin, b.ymin, b.xmax, b.ymax),
            labeller,
            ball,
        })
    }
}

/// A cell decomposition ready to build.
pub struct PreparedCells {
    scene_name: String,
    params: CellParameters,
    radius: f64,
    frame: Frame,
    labeller: Labeller,
    /// The ball model every query pose is tested against before it is located.
    ball: BallModel,
}

impl Prepared for PreparedCells {
    fn resolved_params(&self) -> Params {
        let p = &self.params;
        let mut out = Params::new();
        out.insert("min_cell".into(), ParamValue::Float(p.min_cell));
        out.insert(
            "min_cell_length".into(),
            ParamValue::Float(p.min_cell * self.radius),
        );
        out.insert("max_cells".into(), ParamValue::Int(p.max_cells as i64));
        out.insert("geometry".into(), ParamValue::Str(p.geometry.name().into()));
        out.insert(
            "free_geometry".into(),
            ParamValue::Str(p.free_geometry.name().into()),
        );
        out.insert("tolerance".into(), ParamValue::Float(p.tolerance));
        out.insert("grow".into(), ParamValue::Float(p.grow));
        out.insert("rho".into(), ParamValue::Float(self.labeller.rho_ball));
        out.insert("object_radius".into(), ParamValue::Float(self.radius));
        out
    }

    fn build(self: Box<Self>, threads: usize) -> Result<Box<dyn Solution>> {
        Ok(Box::new(self.build_cells(threads)?))
    }
}

impl PreparedCells {
    /// The labeller (ball model, polygon model, margins) the build uses.
    pub fn labeller(&self) -> &Labeller {
        &self.labeller
    }

    /// [`Prepared::build`] with the concrete type.
    pub fn build_cells(self, threads: usize) -> Result<CellSolution> {
        let pool = crate::method::thread_pool(threads, "cells")?;
        let PreparedCells {
            scene_name,
            params,
            radius,
            frame,
            labeller,
            ball,
        } = self;
        let settings = SubdivisionSettings {
            min_extent: params.min_cell * radius,
            rho_split: labeller.rho_free(),
            max_cells: params.max_cells,
        };
        let t0 = Instant::now();
        let sub = pool.install(|| {
            subdivide::subdivide(frame, &labeller, &settings, |reason| Error::Refused {
                method: "cells".to_string(),
                scene: scene_name.clone(),
                reason,
            })
        })?;
        let subdivide_ms = t0.elapsed().as_secs_f64() * 1e3;
        let t1 = Instant::now();
        let comps = connect::connect(&sub);
        let mut volumes = vec![(0.0f64, 0.0f64); comps.count];
        for (leaf, &c) in sub.leaves.iter().zip(&comps.of_leaf) {
            if c == NO_COMPONENT {
                continue;
            }
            let v = sub.frame.volume(&leaf.b);
            match leaf.label {
                Label::Free => volumes[c as usize].0 += v,
                _ => volumes[c as usize].1 += v,
            }
        }
        let connect_ms = t1.elapsed().as_secs_f64() * 1e3;
        let rho_full = labeller.rho_ball.max(1e-300);
        let slack_len = 0.25 * params.tolerance;
        Ok(CellSolution {
            ball,
            tol: params.tolerance,
            slack: [slack_len, slack_len, (slack_len / rho_full).min(1e-9)],
            sub,
            comps,
            volumes,
            timings: vec![
                ("subdivide".to_string(), subdivide_ms),
                ("connect".to_string(), connect_ms),
            ],
        })
    }
}

/// The built decomposition.
pub struct CellSolution {
    pub sub: Subdivision,
    pub comps: Components,
    /// Per component: (FREE volume, MIXED volume).
    volumes: Vec<(f64, f64)>,
    /// Per-axis slack of `locate`: a pose this close to a FULL leaf collides (the FULL margin
    /// `tolerance` exceeds the motion of the slack).
    slack: [f64; 3],
    timings: Vec<(String, f64)>,
    ball: BallModel,
    /// The certificate margin: a query pose with less ball-model clearance collides.
    tol: f64,
}

impl CellSolution {
    /// Counts of leaves by label: (full, free, mixed).
    pub fn label_counts(&self) -> (usize, usize, usize) {
        let mut n = (0, 0, 0);
        for l in &self.sub.leaves {
            match l.label {
                Label::Full => n.0 += 1,
                Label::Free => n.1 += 1,
                Label::Mixed => n.2 += 1,
            }
        }
        n
    }

    /// Whether the (real) point lies in the closed box of `leaf`, up to `slack`.
    fn contains(&self, leaf: &Leaf, p: &[f64; 3], slack: &[f64; 3]) -> bool {
        (0..3).all(|a| {
            p[a] >= self.sub.frame.coord(a, leaf.b.lo[a]) - slack[a]
                && p[a] <= self.sub.frame.coord(a, leaf.b.hi[a]) + slack[a]
        })
    }
}

impl Solution for CellSolution {
    /// A pose with ball-model clearance below the tolerance collides (a MIXED leaf may hold
    /// colliding poses; METHOD.md section 5b). A pose outside the box is free and joined to
    /// infinity. Inside, every leaf whose closed box comes within `slack` of the pose is
    /// looked at (also across the theta seam): if one is FULL the pose collides; else the pose
    /// gets the component of a leaf containing it.
    fn locate(&self, pose: &Pose) -> Location {
        let finite = pose.x.is_finite() && pose.y.is_finite() && pose.theta.is_finite();
        if finite && self.ball.query_collides(pose, self.tol) {
            return Location::Collision;
        }
        let f = &self.sub.frame;
        let t = wrap_angle(pose.theta);
        let s = self.slack;
        let inside_x = pose.x >= f.coord(0, 0) - s[0] && pose.x <= f.max(0) + s[0];
        let inside_y = pose.y >= f.coord(1, 0) - s[1] && pose.y <= f.max(1) + s[1];
        if !(inside_x && inside_y) {
            return Location::Component(self.comps.infinity as usize);
        }
        let mut full = false;
        let mut exact: Option<usize> = None;
        let mut near: Option<usize> = None;
        let mut thetas = vec![t];
        if t <= s[2] {
            thetas.push(t + TAU);
        }
        if t >= TAU - s[2] {
            thetas.push(t - TAU);
        }
        for th in thetas {
            let p = [pose.x, pose.y, th];
            self.sub.leaves_near(p, s, &mut |i| {
                let leaf = &self.sub.leaves[i];
                if leaf.label == Label::Full {
                    full = true;
                } else {
                    if exact.is_none() && self.contains(leaf, &p, &[0.0; 3]) {
                        exact = Some(i);
                    }
                    near.get_or_insert(i);
                }
            });
        }
        if full {
            return Location::Collision;
        }
        let outside_box = pose.x < f.coord(0, 0)
            || pose.x > f.max(0)
            || pose.y < f.coord(1, 0)
            || pose.y > f.max(1);
        if outside_box {
            return Location::Component(self.comps.infinity as usize);
        }
        match exact.or(near) {
            Some(i) => Location::Component(self.comps.of_leaf[i] as usize),
            // Unreachable: the leaves tile the box. Answer the uncertified way.
            None => Location::Component(self.comps.infinity as usize),
        }
    }

    fn component(&self, id: usize) -> ComponentInfo {
        ComponentInfo {
            bounded: id != self.comps.infinity as usize,
        }
    }

    fn volume_bounds(&self, id: usize) -> Option<VolumeBounds> {
        let &(free, mixed) = self.volumes.get(id)?;
        Some(VolumeBounds {
            lower: free,
            upper: free + mixed,
        })
    }

    fn stage_timings(&self) -> Vec<(String, f64)> {
        self.timings.clone()
    }

    fn stats(&self) -> serde_json::Value {
        let (full, free, mixed) = self.label_counts();
        let bounded = self.comps.count - 1;
        let f = &self.sub.frame;
        serde_json::json!({
            "leaves": self.sub.leaves.len(),
            "nodes": self.sub.nodes.len(),
            "full": full,
            "free": free,
            "mixed": mixed,
            "mixed_at_min_cell": self.sub.mixed_at_min,
            "depth": self.sub.depth,
            "components": self.comps.count,
            "bounded_components": bounded,
            "adjacencies": self.comps.adjacencies,
            "box": [f.coord(0, 0), f.coord(1, 0), f.max(0), f.max(1)],
        })
    }
}

#[cfg(test)]
mod tests;
