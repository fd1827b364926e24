//! Simple polygons (convex or not), with validation as its own API.

use super::{Bounds, P2};
use robust::{orient2d, Coord};
use serde::{Deserialize, Serialize};

/// A simple polygon given by its vertices in order (either orientation on input; stored
/// counter-clockwise). No repeated closing vertex.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "Vec<[f64; 2]>", into = "Vec<[f64; 2]>")]
pub struct Polygon {
    vertices: Vec<P2>,
}

/// Why a polygon is not a valid simple polygon.
#[derive(Clone, Debug, PartialEq)]
pub enum PolygonProblem {
    TooFewVertices(usize),
    NonFinite { vertex: usize },
    RepeatedVertex { vertex: usize },
    ZeroArea,
    SelfIntersection { edge_a: usize, edge_b: usize },
}

impl std::fmt::Display for PolygonProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PolygonProblem::TooFewVertices(n) => {
                write!(f, "a polygon needs at least 3 vertices, got {n}")
            }
            PolygonProblem::NonFinite { vertex } => {
                write!(f, "vertex {vertex} is not a finite number")
            }
            PolygonProblem::RepeatedVertex { vertex } => {
                write!(f, "vertex {vertex} repeats the previous vertex")
            }
            PolygonProblem::ZeroArea => write!(f, "the polygon has zero area (degenerate)"),
            PolygonProblem::SelfIntersection { edge_a, edge_b } => {
                write!(
                    f,
                    "edges {edge_a} and {edge_b} intersect: the polygon is not simple"
                )
            }
        }
    }
}

fn coord(p: &P2) -> Coord<f64> {
    Coord { x: p.x, y: p.y }
}

/// Sign of the exact orientation of (a, b, c): > 0 counter-clockwise.
pub fn orient(a: &P2, b: &P2, c: &P2) -> f64 {
    orient2d(coord(a), coord(b), coord(c))
}

fn on_segment(a: &P2, b: &P2, p: &P2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Closed segments ab and cd share a point (exact predicates).
pub fn segments_intersect(a: &P2, b: &P2, c: &P2, d: &P2) -> bool {
    let o1 = orient(a, b, c);
    let o2 = orient(a, b, d);
    let o3 = orient(c, d, a);
    let o4 = orient(c, d, b);
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
    {
        return true;
    }
    (o1 == 0.0 && on_segment(a, b, c))
        || (o2 == 0.0 && on_segment(a, b, d))
        || (o3 == 0.0 && on_segment(c, d, a))
        || (o4 == 0.0 && on_segment(c, d, b))
}

/// Distance from `p` to the closed segment ab.
pub fn point_segment_distance(p: &P2, a: &P2, b: &P2) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 == 0.0 {
        return (p - a).norm();
    }
    let t = ((p - a).dot(&ab) / len2).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

impl From<Vec<[f64; 2]>> for Polygon {
    fn from(v: Vec<[f64; 2]>) -> Self {
        Polygon::new(v.into_iter().map(|[x, y]| P2::new(x, y)).collect())
    }
}

impl From<Polygon> for Vec<[f64; 2]> {
    fn from(p: Polygon) -> Self {
        p.vertices.iter().map(|v| [v.x, v.y]).collect()
    }
}

impl Polygon {
    /// Takes the vertices as given and orients them counter-clockwise. Call
    /// [`Polygon::validation_problems`] before trusting the result.
    pub fn new(mut vertices: Vec<P2>) -> Self {
        if vertices.len() >= 2 && vertices.first() == vertices.last() {
            vertices.pop();
        }
        let mut p = Polygon { vertices };
        if p.signed_area() < 0.0 {
            p.vertices.reverse();
        }
        p
    }

    /// An axis-aligned rectangle.
    pub fn rect(xmin: f64, ymin: f64, xmax: f64, ymax: f64) -> Self {
        Polygon::new(vec![
            P2::new(xmin, ymin),
            P2::new(xmax, ymin),
            P2::new(xmax, ymax),
            P2::new(xmin, ymax),
        ])
    }

    pub fn vertices(&self) -> &[P2] {
        &self.vertices
    }

    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// Edges as (start, end) in counter-clockwise order.
    pub fn edges(&self) -> impl Iterator<Item = (P2, P2)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| (self.vertices[i], self.vertices[(i + 1) % n]))
    }

    pub fn signed_area(&self) -> f64 {
        let n = self.vertices.len();
        let mut s = 0.0;
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            s += a.x * b.y - b.x * a.y;
        }
        0.5 * s
    }

    pub fn area(&self) -> f64 {
        self.signed_area().abs()
    }

    /// Area centroid (the paper's "geometric centre").
    pub fn centroid(&self) -> P2 {
        let n = self.vertices.len();
        let (mut cx, mut cy, mut a2) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let p = self.vertices[i];
            let q = self.vertices[(i + 1) % n];
            let w = p.x * q.y - q.x * p.y;
            a2 += w;
            cx += (p.x + q.x) * w;
            cy += (p.y + q.y) * w;
        }
        if a2 == 0.0 {
            let k = n.max(1) as f64;
            let sx: f64 = self.vertices.iter().map(|v| v.x).sum();
            let sy: f64 = self.vertices.iter().map(|v| v.y).sum();
            return P2::new(sx / k, sy / k);
        }
        P2::new(cx / (3.0 * a2), cy / (3.0 * a2))
    }

    pub fn bounds(&self) -> Bounds {
        let mut b = Bounds::empty();
        for v in &self.vertices {
            b.include_point(v);
        }
        b
    }

    /// Every problem that keeps this from being a simple polygon, in vertex order.
    pub fn validation_problems(&self) -> Vec<PolygonProblem> {
        let n = self.vertices.len();
        let mut out = Vec::new();
        if n < 3 {
            out.push(PolygonProblem::TooFewVertices(n));
            return out;
        }
        for (i, v) in self.vertices.iter().enumerate() {
            if !v.x.is_finite() || !v.y.is_finite() {
                out.push(PolygonProblem::NonFinite { vertex: i });
            }
        }
        if !out.is_empty() {
            return out;
        }
        for i in 0..n {
            if self.vertices[i] == self.vertices[(i + n - 1) % n] {
                out.push(PolygonProblem::RepeatedVertex { vertex: i });
            }
        }
        if !out.is_empty() {
            return out;
        }
        let v = &self.vertices;
        if (2..n).all(|k| orient(&v[0], &v[1], &v[k]) == 0.0) {
            out.push(PolygonProblem::ZeroArea);
            return out;
        }
        // Non-adjacent edges must not meet; adjacent edges must meet only at their shared vertex.
        // Only edges whose bounding boxes overlap can meet: a sweep in x over the edges' boxes
        // finds those pairs (near-linear for the long arcs of generated scenes).
        let edge_box = |i: usize| {
            let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
            (a.x.min(b.x), a.x.max(b.x), a.y.min(b.y), a.y.max(b.y))
        };
        let boxes: Vec<(f64, f64, f64, f64)> = (0..n).map(edge_box).collect();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&p, &q| boxes[p].0.total_cmp(&boxes[q].0));
        let mut pairs = Vec::new();
        for (k, &p) in order.iter().enumerate() {
            for &q in &order[k + 1..] {
                if boxes[q].0 > boxes[p].1 {
                    break;
                }
                if boxes[q].2 <= boxes[p].3 && boxes[p].2 <= boxes[q].3 {
                    pairs.push((p.min(q), p.max(q)));
                }
            }
        }
        // Adjacent edges always share a vertex, so their boxes always meet.
        pairs.sort_unstable();
        for (i, j) in pairs {
            let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
            let (c, d) = (self.vertices[j], self.vertices[(j + 1) % n]);
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if adjacent {
                // Shared vertex: fold-back (collinear overlap) is the only failure.
                let (shared, other_a, other_b) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                if orient(&other_a, &shared, &other_b) == 0.0
                    && (other_a - shared).dot(&(other_b - shared)) > 0.0
                {
                    out.push(PolygonProblem::SelfIntersection {
                        edge_a: i,
                        edge_b: j,
                    });
                }
            } else if segments_intersect(&a, &b, &c, &d) {
                out.push(PolygonProblem::SelfIntersection {
                    edge_a: i,
                    edge_b: j,
                });
            }
        }
        if out.is_empty() && self.signed_area() == 0.0 {
            out.push(PolygonProblem::ZeroArea);
        }
        out
    }

    pub fn is_valid(&self) -> bool {
        self.validation_problems().is_empty()
    }

    /// Point in polygon (even-odd crossing rule; points on the boundary may go either way).
    pub fn contains(&self, p: &P2) -> bool {
        let n = self.vertices.len();
        let mut inside = false;
        let mut j = n - 1;
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[j];
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if p.x < x {
                    inside = !inside;
                }
            }
            j = i;
        }
        inside
    }

    /// Distance from `p` to the polygon's boundary.
    pub fn boundary_distance(&self, p: &P2) -> f64 {
        self.edges()
            .map(|(a, b)| point_segment_distance(p, &a, &b))
            .fold(f64::INFINITY, f64::min)
    }

    /// Signed distance: negative inside, positive outside.
    pub fn signed_distance(&self, p: &P2) -> f64 {
        let d = self.boundary_distance(p);
        if self.contains(p) {
            -d
        } else {
            d
        }
    }

    /// The polygon moved by a rigid motion.
    pub fn transformed(&self, pose: &super::Pose) -> Polygon {
        Polygon {
            vertices: self.vertices.iter().map(|v| pose.apply(v)).collect(),
        }
    }

    /// The polygon shifted by `-origin` (to put a reference point at the origin).
    pub fn translated(&self, dx: f64, dy: f64) -> Polygon {
        Polygon {
            vertices: self
                .vertices
                .iter()
                .map(|v| P2::new(v.x + dx, v.y + dy))
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly(v: &[[f64; 2]]) -> Polygon {
        Polygon::from(v.to_vec())
    }

    #[test]
    fn degenerate_polygons_are_reported() {
        assert_eq!(
            poly(&[[0.0, 0.0], [1.0, 0.0]]).validation_problems(),
            vec![PolygonProblem::TooFewVertices(2)]
        );
        assert_eq!(
            poly(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]).validation_problems(),
            vec![PolygonProblem::ZeroArea]
        );
        assert_eq!(
            poly(&[[0.0, 0.0], [f64::NAN, 0.0], [2.0, 1.0]]).validation_problems(),
            vec![PolygonProblem::NonFinite { vertex: 1 }]
        );
        assert_eq!(
            poly(&[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).validation_problems(),
            vec![PolygonProblem::RepeatedVertex { vertex: 2 }]
        );
    }

    #[test]
    fn bowtie_is_not_simple() {
        let p = poly(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]);
        assert!(matches!(
            p.validation_problems()[0],
            PolygonProblem::SelfIntersection { .. }
        ));
    }

    #[test]
    fn closing_vertex_is_dropped_and_orientation_fixed() {
        let p = poly(&[[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]]);
        assert_eq!(p.len(), 4);
        assert!(p.signed_area() > 0.0);
        assert!(p.is_valid());
    }

    #[test]
    fn nonconvex_contains_and_distance() {
        // A U shape.
        let u = poly(&[
            [0.0, 0.0],
            [3.0, 0.0],
            [3.0, 3.0],
            [2.0, 3.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 3.0],
            [0.0, 3.0],
        ]);
        assert!(u.is_valid());
        assert!(u.contains(&P2::new(0.5, 2.0)));
        assert!(!u.contains(&P2::new(1.5, 2.0)));
        assert!((u.boundary_distance(&P2::new(1.5, 2.0)) - 0.5).abs() < 1e-12);
        assert!(u.signed_distance(&P2::new(0.5, 0.5)) < 0.0);
        assert!((u.area() - 7.0).abs() < 1e-12);
    }

    #[test]
    fn centroid_of_rectangle() {
        let r = Polygon::rect(0.0, 0.0, 4.0, 2.0);
        let c = r.centroid();
        assert!((c.x - 2.0).abs() < 1e-12 && (c.y - 1.0).abs() < 1e-12);
    }
}
