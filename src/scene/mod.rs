//! The scene model: obstacles, object, cover settings, probes, designed truth and bounds.
//!
//! A [`Scene`] is always fully resolved: the ball model (obstacle discs in the workspace,
//! object discs in the object frame with G at the origin) is computed when the scene is built,
//! from explicit discs and from the inner covers of the polygons.

mod file;

pub(crate) use file::{check_probes_and_truth, check_queries};
pub use file::{load_scene_file, parse_scene_toml, SceneFile};

use crate::cover::{inner_cover, CoverParameters};
use crate::geometry::{smallest_enclosing_circle, Bounds, Disc, Polygon, Pose, P2};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How the reference point G of the object is chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ReferencePoint {
    /// Centre of the smallest circle enclosing the object's disc centres (keeps `rho` small).
    #[default]
    Enclosing,
    /// The object polygon's area centroid, as in the paper (falls back to the disc centres'
    /// mean when the object has no polygon).
    Centroid,
}

/// The rigid object, in its own frame with G at the origin.
#[derive(Clone, Debug, Serialize)]
pub struct Object {
    /// Ball model of the object: discs lying inside the object.
    pub discs: Vec<Disc>,
    /// The real object, when known.
    pub polygon: Option<Polygon>,
    pub reference: ReferencePoint,
    /// Where G sits in the coordinates the object was given in.
    pub origin_in_input: [f64; 2],
}

impl Object {
    /// [`Object::from_input`], refused before any work when the polygon's cover of radius
    /// `cover_r` passes [`crate::limits`].
    pub fn try_from_input(
        discs: Vec<Disc>,
        polygon: Option<Polygon>,
        cover_r: Option<f64>,
        reference: ReferencePoint,
    ) -> crate::error::Result<Object> {
        if let (Some(p), Some(r)) = (&polygon, cover_r) {
            crate::limits::check(
                &format!("the object cover with r = {r:?}"),
                "discs",
                crate::cover::cover_estimate(p, &CoverParameters::new(r)),
                crate::limits::BYTES_PER_DISC,
            )?;
        }
        Ok(Self::from_input(discs, polygon, cover_r, reference))
    }

    /// Builds the object from discs and/or a polygon given in input coordinates. Discs are
    /// added from the polygon's inner cover of radius `cover_r` when `cover_r` is given.
    pub fn from_input(
        discs: Vec<Disc>,
        polygon: Option<Polygon>,
        cover_r: Option<f64>,
        reference: ReferencePoint,
    ) -> Object {
        let mut all = discs;
        if let (Some(p), Some(r)) = (&polygon, cover_r) {
            all.extend(inner_cover(p, &CoverParameters::new(r)).discs);
        }
        let g = match reference {
            ReferencePoint::Enclosing => {
                let pts: Vec<P2> = all.iter().map(|d| d.center()).collect();
                smallest_enclosing_circle(&pts).0
            }
            ReferencePoint::Centroid => match &polygon {
                Some(p) => p.centroid(),
                None => {
                    let k = all.len().max(1) as f64;
                    P2::new(
                        all.iter().map(|d| d.x).sum::<f64>() / k,
                        all.iter().map(|d| d.y).sum::<f64>() / k,
                    )
                }
            },
        };
        Object {
            discs: all
                .iter()
                .map(|d| Disc::new(d.x - g.x, d.y - g.y, d.r))
                .collect(),
            polygon: polygon.map(|p| p.translated(-g.x, -g.y)),
            reference,
            origin_in_input: [g.x, g.y],
        }
    }

    /// `rho = max_i |Y_i|`: how far a disc centre lies from G.
    pub fn rho(&self) -> f64 {
        self.discs
            .iter()
            .map(|d| (d.x * d.x + d.y * d.y).sqrt())
            .fold(0.0, f64::max)
    }

    /// The paper's `diam`: the largest distance from G to any point of the object (its discs,
    /// and its polygon where given).
    pub fn diam(&self) -> f64 {
        let discs = self
            .discs
            .iter()
            .map(|d| (d.x * d.x + d.y * d.y).sqrt() + d.r)
            .fold(0.0, f64::max);
        let poly = self
            .polygon
            .as_ref()
            .map(|p| {
                p.vertices()
                    .iter()
                    .map(|v| v.coords.norm())
                    .fold(0.0, f64::max)
            })
            .unwrap_or(0.0);
        discs.max(poly)
    }

    /// Radius of the object about G (same as [`Object::diam`]).
    pub fn radius(&self) -> f64 {
        self.diam()
    }

    /// The smallest object disc radius `r`.
    pub fn min_radius(&self) -> f64 {
        self.discs.iter().map(|d| d.r).fold(f64::INFINITY, f64::min)
    }

    /// The object's discs grown by `delta` (`r_i + delta`, centres unchanged): the ball model
    /// of the object offset by `delta`, which lies inside the real object's `delta`-offset
    /// (METHOD.md section 3, "Narrow passages"). `delta = 0` gives the discs unchanged.
    pub fn grown_discs(&self, delta: f64) -> Vec<Disc> {
        self.discs
            .iter()
            .map(|d| Disc::new(d.x, d.y, d.r + delta))
            .collect()
    }

    /// Object discs placed at a pose, in the workspace.
    pub fn discs_at(&self, pose: &Pose) -> Vec<Disc> {
        self.discs
            .iter()
            .map(|d| {
                let c = pose.apply(&d.center());
                Disc::new(c.x, c.y, d.r)
            })
            .collect()
    }
}

/// Obstacles: the real polygons and the ball model.
#[derive(Clone, Debug, Serialize)]
pub struct Obstacles {
    pub polygons: Vec<Polygon>,
    /// Discs given explicitly (part of the real geometry).
    pub explicit_discs: Vec<Disc>,
    /// The ball model: explicit discs plus the inner covers of the polygons.
    pub discs: Vec<Disc>,
    /// Cover discs per polygon, in order (the cover discs follow the explicit ones in `discs`).
    pub cover_counts: Vec<usize>,
}

impl Obstacles {
    /// Builds the ball model: explicit discs first, then each polygon's inner cover of radius `R`.
    pub fn new(polygons: Vec<Polygon>, explicit_discs: Vec<Disc>, cover_radius: f64) -> Self {
        Self::with_cover(
            polygons,
            explicit_discs,
            &CoverParameters::new(cover_radius),
        )
    }

    /// [`Obstacles::with_cover`], refused before any work when the cover's estimated size
    /// passes [`crate::limits`] (`discs`, `memory`).
    pub fn try_with_cover(
        polygons: Vec<Polygon>,
        explicit_discs: Vec<Disc>,
        cover: &CoverParameters,
    ) -> crate::error::Result<Self> {
        let what = format!("the obstacle cover with R = {:?}", cover.radius);
        let coordinate = polygons
            .iter()
            .flat_map(|p| p.vertices().iter())
            .map(|v| v.x.abs().max(v.y.abs()))
            .fold(
                0.0f64,
                |m, v| if v.is_nan() { f64::INFINITY } else { m.max(v) },
            );
        crate::limits::check_coordinate("obstacle polygon", coordinate)?;
        let mut estimate = explicit_discs.len() as f64;
        let mut work = 0.0;
        for p in &polygons {
            let c = crate::cover::cover_estimate(p, cover);
            estimate += c;
            // Every candidate is tested against every edge of its polygon.
            work += c * p.vertices().len() as f64;
        }
        crate::limits::check(&what, "discs", estimate, crate::limits::BYTES_PER_DISC)?;
        crate::limits::check(&what, "work", work, 0.0)?;
        Ok(Self::with_cover(polygons, explicit_discs, cover))
    }

    /// [`Obstacles::new`] with the limit check of [`Obstacles::try_with_cover`].
    pub fn try_new(
        polygons: Vec<Polygon>,
        explicit_discs: Vec<Disc>,
        cover_radius: f64,
    ) -> crate::error::Result<Self> {
        Self::try_with_cover(
            polygons,
            explicit_discs,
            &CoverParameters::new(cover_radius),
        )
    }

    pub fn with_cover(
        polygons: Vec<Polygon>,
        explicit_discs: Vec<Disc>,
        cover: &CoverParameters,
    ) -> Self {
        let mut discs = explicit_discs.clone();
        let mut cover_counts = Vec::with_capacity(polygons.len());
        for p in &polygons {
            let c = inner_cover(p, cover);
            cover_counts.push(c.disc_count());
            discs.extend(c.discs);
        }
        Obstacles {
            polygons,
            explicit_discs,
            discs,
            cover_counts,
        }
    }

    /// Bounding box of the real obstacles (polygons and explicit discs).
    pub fn bounds(&self) -> Bounds {
        let mut b = Bounds::empty();
        for p in &self.polygons {
            for v in p.vertices() {
                b.include_point(v);
            }
        }
        for d in &self.explicit_discs {
            b.include_disc(d);
        }
        if b.is_empty() {
            for d in &self.discs {
                b.include_disc(d);
            }
        }
        b
    }
}

/// Cover settings of a scene.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CoverSettings {
    /// Obstacle disc radius `R`.
    pub obstacle_radius: f64,
    /// Object disc radius `r` (for covering an object polygon).
    pub object_radius: f64,
}

/// A named configuration of the object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Probe {
    pub name: String,
    pub pose: Pose,
    /// The designed region this probe lies in, if the scene's designer knows it.
    pub region: Option<String>,
}

/// A designed region of the free space.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Region {
    pub name: String,
    /// `true`: the object cannot escape from this region (caged).
    pub bounded: bool,
}

/// What the scene's designer knows, for the real geometry (the polygons, or the explicit discs
/// where the scene has no polygons). Regions are the designed free-space regions; two regions
/// are connected iff the `connected` pairs join them (transitively); regions not so joined are
/// designed to be disconnected. Unbounded regions are all connected through infinity.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DesignedTruth {
    pub regions: Vec<Region>,
    pub connected: Vec<[String; 2]>,
}

impl DesignedTruth {
    /// Index of each region's class under the `connected` relation (unbounded regions join one
    /// class with infinity).
    pub fn classes(&self) -> BTreeMap<String, usize> {
        let n = self.regions.len();
        let mut parent: Vec<usize> = (0..=n).collect(); // n = infinity
        fn find(p: &mut [usize], mut x: usize) -> usize {
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        let index: BTreeMap<&str, usize> = self
            .regions
            .iter()
            .enumerate()
            .map(|(i, r)| (r.name.as_str(), i))
            .collect();
        for (i, r) in self.regions.iter().enumerate() {
            if !r.bounded {
                let (a, b) = (find(&mut parent, i), find(&mut parent, n));
                parent[a] = b;
            }
        }
        for [a, b] in &self.connected {
            if let (Some(&i), Some(&j)) = (index.get(a.as_str()), index.get(b.as_str())) {
                let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                parent[a] = b;
            }
        }
        self.regions
            .iter()
            .enumerate()
            .map(|(i, r)| (r.name.clone(), find(&mut parent, i)))
            .collect()
    }

    /// Designed connectivity of two regions: `Some(true)` connected, `Some(false)` disconnected,
    /// `None` when a region is unknown.
    pub fn regions_connected(&self, a: &str, b: &str) -> Option<bool> {
        let c = self.classes();
        Some(c.get(a)? == c.get(b)?)
    }

    pub fn region(&self, name: &str) -> Option<&Region> {
        self.regions.iter().find(|r| r.name == name)
    }

    /// Number of designed components (classes), counting the unbounded class once.
    pub fn component_count(&self) -> usize {
        let c = self.classes();
        let set: std::collections::BTreeSet<usize> = c.values().copied().collect();
        set.len()
    }
}

/// The designed width of a passage (METHOD.md section 3, "Narrow passages"): the largest
/// clearance any path between `a` and `b` keeps, for the **ball model** (the obstacle discs
/// against the object discs, "Clearance of a pose"). `a` and `b` name designed regions or
/// probes; `b` is `"infinity"` for the way out. A family states a width only where its
/// derivation is sure (the bottleneck is the designed passage, and every probe of the
/// regions reaches the passage with more clearance than the width).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignedWidth {
    pub a: String,
    pub b: String,
    /// The ball-model width.
    pub width: f64,
    /// The width for the polygons (object polygon against obstacle polygons), where it
    /// differs from `width`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon_width: Option<f64>,
    /// How the width is derived, in one line.
    pub derivation: String,
}

/// A path between two probes that came with the scene (e.g. the `.path` solution an OMPL.app
/// problem ships), as poses of G. It is a claim, not a fact: the truth table checks it for each
/// geometry with the independent checker and uses it only where it passes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KnownPath {
    /// Probe the path starts at (the path's first pose should be near it; the checker joins
    /// the probe to the first pose by a certified segment).
    pub from: String,
    /// Probe the path ends at.
    pub to: String,
    pub poses: Vec<Pose>,
    /// Where the path came from (a file name), for reports.
    pub source: String,
}

/// Where a scene came from.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum SceneSource {
    Family {
        family: String,
        params: BTreeMap<String, String>,
    },
    File {
        path: String,
    },
}

/// Weight of the largest coordinate magnitude in [`Scene::scale`].
pub const COORDINATE_SCALE: f64 = 1e-5;

/// A fully resolved scene.
#[derive(Clone, Debug, Serialize)]
pub struct Scene {
    pub name: String,
    pub source: SceneSource,
    pub bounds: Bounds,
    pub obstacles: Obstacles,
    pub object: Object,
    pub cover: CoverSettings,
    pub probes: Vec<Probe>,
    pub truth: DesignedTruth,
    /// Non-fatal remarks found while building (e.g. a polygon too thin for the cover).
    pub warnings: Vec<String>,
    /// Paths that came with the scene, checked by the truth table ([`KnownPath`]).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub known_paths: Vec<KnownPath>,
    /// The probe pairs that are asked about; empty means every pair. The truth table searches
    /// and lists only these pairs, so the score counts only them.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub queries: Vec<[String; 2]>,
    /// Designed passage widths between regions or probes ([`DesignedWidth`]).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub designed_widths: Vec<DesignedWidth>,
}

impl Scene {
    /// A discs-only scene (the explicit obstacle discs and the object discs are the real
    /// geometry), bounds from the obstacles grown by the object's radius, probes `p0, p1, ...`
    /// at `poses` without designed regions: for tests and for scenes built in code.
    pub fn discs_only(
        name: &str,
        obstacles: Vec<Disc>,
        object: Vec<Disc>,
        poses: &[Pose],
    ) -> Scene {
        let r_obs = obstacles.iter().map(|d| d.r).fold(0.0, f64::max);
        let r_obj = object.iter().map(|d| d.r).fold(0.0, f64::max);
        let obstacles = Obstacles::new(vec![], obstacles, r_obs);
        let object = Object::from_input(object, None, None, ReferencePoint::Enclosing);
        let bounds = obstacles.bounds().grown(object.radius());
        Scene {
            name: name.into(),
            source: SceneSource::File {
                path: "code".into(),
            },
            bounds,
            obstacles,
            object,
            cover: CoverSettings {
                obstacle_radius: r_obs,
                object_radius: r_obj,
            },
            probes: poses
                .iter()
                .enumerate()
                .map(|(i, p)| Probe {
                    name: format!("p{i}"),
                    pose: *p,
                    region: None,
                })
                .collect(),
            truth: DesignedTruth::default(),
            warnings: vec![],
            known_paths: vec![],
            queries: vec![],
            designed_widths: vec![],
        }
    }

    /// A length scale for tolerances: the diagonal of the bounds grown by the object radius,
    /// plus [`COORDINATE_SCALE`] times the largest coordinate magnitude of those bounds. The
    /// second term makes a relative tolerance cover the rounding of the coordinates
    /// themselves (about `2.2e-16 |x|` each) far from the origin, where the diagonal alone
    /// does not (METHOD.md section 5b): a 30-unit scene at offset 1e9 has coordinates rounded
    /// by about 1e-7, above `1e-9 x 30`.
    pub fn scale(&self) -> f64 {
        let b = self.bounds.grown(self.object.radius());
        let magnitude = [b.xmin, b.ymin, b.xmax, b.ymax]
            .iter()
            .map(|v| v.abs())
            .fold(0.0, f64::max);
        (b.diagonal() + COORDINATE_SCALE * magnitude).max(1e-300)
    }

    /// The scene's geometric tolerance, `1e-9` times its scale (METHOD.md sections 0 and 5b):
    /// `1e-9 x diagonal + 1e-14 x largest coordinate magnitude`, the second term about 45
    /// units in the last place of that magnitude (a coordinate computed from the scene's
    /// data, such as a collision disc centre `X_j - Rot(phi) Y_i`, is off by one or two).
    pub fn tolerance(&self) -> f64 {
        1e-9 * self.scale()
    }

    /// Whether the real geometry is polygons (else explicit discs are the real geometry).
    pub fn has_polygons(&self) -> bool {
        !self.obstacles.polygons.is_empty() || self.object.polygon.is_some()
    }

    /// Whether the pair `a`-`b` (either order) is asked about ([`Scene::queries`]).
    pub fn is_queried(&self, a: &str, b: &str) -> bool {
        self.queries.is_empty()
            || self
                .queries
                .iter()
                .any(|[x, y]| (x == a && y == b) || (x == b && y == a))
    }

    pub fn probe(&self, name: &str) -> Option<&Probe> {
        self.probes.iter().find(|p| p.name == name)
    }

    /// Warnings for polygons whose cover came out empty.
    pub fn cover_warnings(obstacles: &Obstacles, cover_radius: f64) -> Vec<String> {
        obstacles
            .cover_counts
            .iter()
            .enumerate()
            .filter(|(_, &c)| c == 0)
            .map(|(i, _)| {
                format!(
                    "obstacle polygon {i} is thinner than 2R = {}: its cover is empty",
                    2.0 * cover_radius
                )
            })
            .collect()
    }
}
