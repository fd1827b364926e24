//! Separation distance of the real geometry: the object's polygon (or, without one, its discs)
//! against the obstacle polygons and the explicit obstacle discs.
//!
//! Polygons may be non-convex. The distance is edge based: the obstacle edges form one parry
//! [`Polyline`] (with its BVH) and the explicit discs one parry [`Compound`] of solid balls, so a
//! query visits only the obstacles near the object. Two simple polygons whose boundaries do not
//! meet are either disjoint or one contains the other; the containment cases are settled by
//! point-in-polygon tests on candidates found through an R-tree of obstacle bounding boxes.
//!
//! The result of [`PolygonModel::signed_distance`] is positive when the object is separated
//! from every obstacle (the distance: every motion that moves each object point less than it
//! stays free), `0.0` when boundaries meet (touching or crossing), and negative when one shape
//! lies inside another without the boundaries meeting (minus the boundary distance).

use crate::geometry::{Disc, Polygon, Pose, P2};
use crate::scene::Scene;
use parry2d_f64::math::{Isometry, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, Compound, Polyline, SharedShape};
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{RTree, AABB};

type BoxEntry = GeomWithData<Rectangle<[f64; 2]>, usize>;
type PointEntry = GeomWithData<[f64; 2], usize>;

/// The real object in its frame (G at the origin).
enum ObjectShape {
    /// The object polygon and its boundary as a closed polyline.
    Polygon {
        polygon: Polygon,
        boundary: Polyline,
    },
    /// No polygon: the object's discs are the real object.
    Discs(Vec<Disc>),
}

/// The real geometry of a scene, indexed for distance queries.
pub struct PolygonModel {
    polygons: Vec<Polygon>,
    /// Every obstacle polygon edge, `None` without polygons.
    edges: Option<Polyline>,
    /// Explicit obstacle discs as solid balls, `None` without discs.
    discs: Option<Compound>,
    explicit_discs: Vec<Disc>,
    polygon_boxes: RTree<BoxEntry>,
    disc_centres: RTree<PointEntry>,
    object: ObjectShape,
    /// Distances below this count as meeting boundaries: parry's segment distance returns a
    /// few ulps instead of zero for crossing segments (1e-12 of the geometry's extent).
    zero_below: f64,
}

fn closed_polyline(polygons: &[&Polygon]) -> Option<Polyline> {
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    for p in polygons {
        let base = vertices.len() as u32;
        let n = p.len() as u32;
        vertices.extend_from_slice(p.vertices());
        indices.extend((0..n).map(|i| [base + i, base + (i + 1) % n]));
    }
    if indices.is_empty() {
        None
    } else {
        Some(Polyline::new(vertices, Some(indices)))
    }
}

fn iso(pose: &Pose) -> Isometry<f64> {
    Isometry::new(Vector::new(pose.x, pose.y), pose.theta)
}

impl PolygonModel {
    /// Indexes the scene's real obstacles and object.
    pub fn new(scene: &Scene) -> Self {
        let object = match &scene.object.polygon {
            Some(p) => ObjectShape::Polygon {
                polygon: p.clone(),
                boundary: closed_polyline(&[p]).expect("a polygon has edges"),
            },
            None => ObjectShape::Discs(scene.object.discs.clone()),
        };
        Self::from_parts(
            scene.obstacles.polygons.clone(),
            scene.obstacles.explicit_discs.clone(),
            object,
        )
    }

    /// A model from explicit parts: obstacle polygons and discs, and the object as a polygon
    /// (object frame) or, when `object_polygon` is `None`, as `object_discs`.
    pub fn from_geometry(
        polygons: Vec<Polygon>,
        discs: Vec<Disc>,
        object_polygon: Option<Polygon>,
        object_discs: Vec<Disc>,
    ) -> Self {
        let object = match object_polygon {
            Some(p) => {
                let boundary = closed_polyline(&[&p]).expect("a polygon has edges");
                ObjectShape::Polygon {
                    polygon: p,
                    boundary,
                }
            }
            None => ObjectShape::Discs(object_discs),
        };
        Self::from_parts(polygons, discs, object)
    }

    fn from_parts(polygons: Vec<Polygon>, explicit_discs: Vec<Disc>, object: ObjectShape) -> Self {
        let refs: Vec<&Polygon> = polygons.iter().filter(|p| p.len() >= 3).collect();
        let edges = closed_polyline(&refs);
        let discs = if explicit_discs.is_empty() {
            None
        } else {
            Some(Compound::new(
                explicit_discs
                    .iter()
                    .map(|d| {
                        (
                            Isometry::translation(d.x, d.y),
                            SharedShape::new(Ball::new(d.r)),
                        )
                    })
                    .collect(),
            ))
        };
        let polygon_boxes = RTree::bulk_load(
            polygons
                .iter()
                .enumerate()
                .filter(|(_, p)| p.len() >= 3)
                .map(|(i, p)| {
                    let b = p.bounds();
                    GeomWithData::new(
                        Rectangle::from_corners([b.xmin, b.ymin], [b.xmax, b.ymax]),
                        i,
                    )
                })
                .collect(),
        );
        let disc_centres = RTree::bulk_load(
            explicit_discs
                .iter()
                .enumerate()
                .map(|(i, d)| GeomWithData::new([d.x, d.y], i))
                .collect(),
        );
        let mut extent = crate::geometry::Bounds::empty();
        for v in polygons.iter().flat_map(|p| p.vertices()) {
            extent.include_point(v);
        }
        for d in &explicit_discs {
            extent.include_disc(d);
        }
        let object_size = match &object {
            ObjectShape::Polygon { polygon, .. } => polygon.bounds().diagonal(),
            ObjectShape::Discs(d) => d
                .iter()
                .map(|d| d.center().coords.norm() + d.r)
                .fold(0.0, f64::max),
        };
        let diag = if extent.is_empty() {
            0.0
        } else {
            extent.diagonal()
        };
        PolygonModel {
            zero_below: 1e-12 * (diag + object_size),
            polygons,
            edges,
            discs,
            explicit_discs,
            polygon_boxes,
            disc_centres,
            object,
        }
    }

    /// Distance from a shape placed at `pos` to the obstacle boundaries and discs
    /// (`0.0` when they meet, `+inf` without obstacles).
    fn boundary_distance(&self, pos: &Isometry<f64>, shape: &dyn parry2d_f64::shape::Shape) -> f64 {
        let id = Isometry::identity();
        let mut best = f64::INFINITY;
        if let Some(e) = &self.edges {
            // Composite against composite is supported by the default dispatcher.
            let d = query::distance(pos, shape, &id, e).unwrap_or(0.0);
            best = best.min(d);
        }
        if best > 0.0 {
            if let Some(c) = &self.discs {
                let d = query::distance(pos, shape, &id, c).unwrap_or(0.0);
                best = best.min(d);
            }
        }
        best
    }

    /// Whether workspace point `p` lies inside an obstacle polygon.
    fn inside_obstacle_polygon(&self, p: &P2) -> bool {
        let env = AABB::from_point([p.x, p.y]);
        self.polygon_boxes
            .locate_in_envelope_intersecting(&env)
            .any(|e| self.polygons[e.data].contains(p))
    }

    /// Signed distance of the real object at `pose` to the real obstacles: positive separation,
    /// `0.0` when boundaries meet, negative when a shape lies inside another (see module doc).
    pub fn signed_distance(&self, pose: &Pose) -> f64 {
        let pos = iso(pose);
        match &self.object {
            ObjectShape::Polygon { polygon, boundary } => {
                let d = self.boundary_distance(&pos, boundary);
                if d <= self.zero_below {
                    return 0.0;
                }
                // Object inside an obstacle polygon: test one object vertex.
                let v0 = pose.apply(&polygon.vertices()[0]);
                if self.inside_obstacle_polygon(&v0) {
                    return -d;
                }
                // An obstacle inside the object: its bounding box lies in the object's.
                let b = polygon.transformed(pose).bounds();
                let env = AABB::from_corners([b.xmin, b.ymin], [b.xmax, b.ymax]);
                let inv = pos.inverse();
                let inside_object = |w: &P2| polygon.contains(&(inv * w));
                if self
                    .polygon_boxes
                    .locate_in_envelope_intersecting(&env)
                    .any(|e| inside_object(&self.polygons[e.data].vertices()[0]))
                {
                    return -d;
                }
                if self
                    .disc_centres
                    .locate_in_envelope(&env)
                    .any(|e| inside_object(&self.explicit_discs[e.data].center()))
                {
                    return -d;
                }
                d
            }
            ObjectShape::Discs(discs) => {
                let mut best = f64::INFINITY;
                let mut inside = false;
                for disc in discs {
                    let c = pose.apply(&disc.center());
                    let ball = Ball::new(disc.r);
                    let d = self.boundary_distance(&Isometry::translation(c.x, c.y), &ball);
                    if d <= self.zero_below {
                        return 0.0;
                    }
                    // Solid balls settle disc-disc and polygon-in-disc; a disc inside an
                    // obstacle polygon has its centre inside.
                    inside = inside || self.inside_obstacle_polygon(&c);
                    best = best.min(d);
                }
                if inside {
                    -best
                } else {
                    best
                }
            }
        }
    }

    /// Whether the object at `pose` meets an obstacle (touching counts: no clearance).
    pub fn in_collision(&self, pose: &Pose) -> bool {
        self.signed_distance(pose) <= 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{point_segment_distance, segments_intersect};

    fn seg_seg(a: &P2, b: &P2, c: &P2, d: &P2) -> f64 {
        if segments_intersect(a, b, c, d) {
            return 0.0;
        }
        point_segment_distance(a, c, d)
            .min(point_segment_distance(b, c, d))
            .min(point_segment_distance(c, a, b))
            .min(point_segment_distance(d, a, b))
    }

    /// Brute force over every edge pair and every containment case.
    fn brute(
        polys: &[Polygon],
        discs: &[Disc],
        obj_poly: Option<&Polygon>,
        obj_discs: &[Disc],
        pose: &Pose,
    ) -> f64 {
        match obj_poly {
            Some(op) => {
                let w = op.transformed(pose);
                let mut d = f64::INFINITY;
                for p in polys {
                    for (a, b) in w.edges() {
                        for (c, e) in p.edges() {
                            d = d.min(seg_seg(&a, &b, &c, &e));
                        }
                    }
                }
                for disc in discs {
                    d = d.min((w.boundary_distance(&disc.center()) - disc.r).max(0.0));
                }
                if d <= 0.0 {
                    return 0.0;
                }
                for p in polys {
                    if p.contains(&w.vertices()[0]) || w.contains(&p.vertices()[0]) {
                        return -1.0;
                    }
                }
                if discs.iter().any(|disc| w.contains(&disc.center())) {
                    return -1.0;
                }
                d
            }
            None => {
                let mut d = f64::INFINITY;
                let mut inside = false;
                for od in obj_discs {
                    let c = pose.apply(&od.center());
                    for p in polys {
                        d = d.min((p.boundary_distance(&c) - od.r).max(0.0));
                        inside |= p.contains(&c);
                    }
                    for disc in discs {
                        d = d.min(((c - disc.center()).norm() - od.r - disc.r).max(0.0));
                    }
                }
                if d > 0.0 && inside {
                    -1.0
                } else {
                    d
                }
            }
        }
    }

    fn lcg(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64) / ((1u64 << 53) as f64)
        }
    }

    fn u_shape(x: f64, y: f64, s: f64) -> Polygon {
        Polygon::from(
            [
                [0.0, 0.0],
                [3.0, 0.0],
                [3.0, 3.0],
                [2.0, 3.0],
                [2.0, 1.0],
                [1.0, 1.0],
                [1.0, 3.0],
                [0.0, 3.0],
            ]
            .iter()
            .map(|[a, b]| [x + s * a, y + s * b])
            .collect::<Vec<_>>(),
        )
    }

    fn check_class(a: f64, b: f64) {
        if b > 0.0 {
            assert!((a - b).abs() < 1e-9, "distance {a} vs brute {b}");
        } else if b == 0.0 {
            assert_eq!(a, 0.0, "brute says boundaries meet, model {a}");
        } else {
            assert!(a < 0.0, "brute says containment, model {a}");
        }
    }

    #[test]
    fn no_obstacles_is_infinitely_far() {
        let m = PolygonModel::from_geometry(
            vec![],
            vec![],
            Some(Polygon::rect(-1.0, -1.0, 1.0, 1.0)),
            vec![],
        );
        assert_eq!(m.signed_distance(&Pose::new(0.0, 0.0, 0.0)), f64::INFINITY);
    }

    #[test]
    fn containment_both_ways_is_negative() {
        let big = Polygon::rect(-10.0, -10.0, 10.0, 10.0);
        let small = Polygon::rect(-1.0, -1.0, 1.0, 1.0);
        // Object inside an obstacle.
        let m = PolygonModel::from_geometry(vec![big.clone()], vec![], Some(small.clone()), vec![]);
        let d = m.signed_distance(&Pose::new(0.0, 0.0, 0.3));
        assert!(d < 0.0, "{d}");
        // Obstacle inside the object.
        let m = PolygonModel::from_geometry(vec![small.clone()], vec![], Some(big.clone()), vec![]);
        assert!(m.signed_distance(&Pose::new(0.5, 0.0, 0.1)) < 0.0);
        // Obstacle disc inside the object.
        let m = PolygonModel::from_geometry(
            vec![],
            vec![Disc::new(3.0, 3.0, 1.0)],
            Some(big.clone()),
            vec![],
        );
        assert!(m.signed_distance(&Pose::new(0.0, 0.0, 0.0)) < 0.0);
        // Object disc inside an obstacle.
        let m =
            PolygonModel::from_geometry(vec![big], vec![], None, vec![Disc::new(1.0, 0.0, 1.0)]);
        assert!(m.signed_distance(&Pose::new(0.0, 0.0, 0.0)) < 0.0);
        // Separated: exact distance.
        let m =
            PolygonModel::from_geometry(vec![small], vec![], None, vec![Disc::new(0.0, 0.0, 1.0)]);
        assert!((m.signed_distance(&Pose::new(4.0, 0.0, 0.0)) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn touching_is_zero() {
        let m = PolygonModel::from_geometry(
            vec![Polygon::rect(0.0, 0.0, 1.0, 1.0)],
            vec![],
            Some(Polygon::rect(-1.0, -0.5, 0.0, 0.5)),
            vec![],
        );
        assert_eq!(m.signed_distance(&Pose::new(0.0, 0.5, 0.0)), 0.0);
        assert!(m.in_collision(&Pose::new(0.0, 0.5, 0.0)));
        assert!(!m.in_collision(&Pose::new(-0.1, 0.5, 0.0)));
    }

    #[test]
    fn matches_brute_force_nonconvex() {
        let mut rnd = lcg(7);
        let mut polys = Vec::new();
        for _ in 0..25 {
            polys.push(u_shape(rnd() * 80.0, rnd() * 80.0, 1.0 + rnd() * 4.0));
        }
        let discs: Vec<Disc> = (0..20)
            .map(|_| Disc::new(rnd() * 90.0, rnd() * 90.0, 0.5 + rnd() * 3.0))
            .collect();
        // A non-convex object (an L) and a disc object.
        let l = Polygon::from(vec![
            [-2.0, -1.0],
            [2.0, -1.0],
            [2.0, 0.0],
            [-1.0, 0.0],
            [-1.0, 2.0],
            [-2.0, 2.0],
        ]);
        let obj_discs = vec![Disc::new(-2.0, 0.0, 1.0), Disc::new(2.0, 0.0, 1.0)];
        let mp = PolygonModel::from_geometry(polys.clone(), discs.clone(), Some(l.clone()), vec![]);
        let md = PolygonModel::from_geometry(polys.clone(), discs.clone(), None, obj_discs.clone());
        let mut classes = [0usize; 3];
        for _ in 0..3000 {
            let pose = Pose::new(rnd() * 100.0 - 5.0, rnd() * 100.0 - 5.0, rnd() * 7.0);
            let a = mp.signed_distance(&pose);
            let b = brute(&polys, &discs, Some(&l), &[], &pose);
            check_class(a, b);
            classes[if b > 0.0 {
                0
            } else if b == 0.0 {
                1
            } else {
                2
            }] += 1;
            let a = md.signed_distance(&pose);
            let b = brute(&polys, &discs, None, &obj_discs, &pose);
            check_class(a, b);
        }
        // The sample must exercise separation and meeting boundaries.
        assert!(classes[0] > 100 && classes[1] > 20, "{classes:?}");
    }

    #[test]
    fn contained_samples_are_negative() {
        // Large obstacles, small object: many poses fully inside.
        let mut rnd = lcg(11);
        let polys: Vec<Polygon> = (0..6)
            .map(|i| u_shape(i as f64 * 40.0, 0.0, 10.0))
            .collect();
        let obj = Polygon::rect(-0.5, -0.3, 0.5, 0.3);
        let m = PolygonModel::from_geometry(polys.clone(), vec![], Some(obj.clone()), vec![]);
        let mut inside = 0;
        for _ in 0..2000 {
            let pose = Pose::new(rnd() * 240.0, rnd() * 30.0, rnd() * 7.0);
            let a = m.signed_distance(&pose);
            let b = brute(&polys, &[], Some(&obj), &[], &pose);
            check_class(a, b);
            if b < 0.0 {
                inside += 1;
            }
        }
        assert!(inside > 100, "{inside}");
    }
}
