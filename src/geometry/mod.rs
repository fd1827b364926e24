//! Planar geometry: discs, SE(2) poses, simple polygons and the motion bounds of
//! METHOD.md section 1.
//!
//! Everything is `f64`. Points are `nalgebra::Point2<f64>`.

mod bins;
mod enclosing;
pub mod interval;
mod polygon;

pub use bins::PointBins;
pub use enclosing::smallest_enclosing_circle;
pub use polygon::{orient, point_segment_distance, segments_intersect, Polygon, PolygonProblem};

use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// A point of the plane.
pub type P2 = nalgebra::Point2<f64>;
/// A vector of the plane.
pub type V2 = nalgebra::Vector2<f64>;

/// A closed disc; collision is the overlap of open interiors, so contact is free.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Disc {
    pub x: f64,
    pub y: f64,
    pub r: f64,
}

impl Disc {
    pub fn new(x: f64, y: f64, r: f64) -> Self {
        Disc { x, y, r }
    }
    pub fn center(&self) -> P2 {
        P2::new(self.x, self.y)
    }
    /// Interiors overlap.
    pub fn overlaps(&self, other: &Disc) -> bool {
        let d = ((self.x - other.x).powi(2) + (self.y - other.y).powi(2)).sqrt();
        d < self.r + other.r
    }
}

/// A configuration in SE(2): translation of the reference point G and rotation about it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
}

impl Pose {
    pub fn new(x: f64, y: f64, theta: f64) -> Self {
        Pose { x, y, theta }
    }
    pub fn t(&self) -> V2 {
        V2::new(self.x, self.y)
    }
    /// Maps a point of the object frame (G at the origin) to the workspace.
    pub fn apply(&self, p: &P2) -> P2 {
        let (s, c) = self.theta.sin_cos();
        P2::new(c * p.x - s * p.y + self.x, s * p.x + c * p.y + self.y)
    }
    /// The pose as `[x, y, theta]`.
    pub fn to_array(&self) -> [f64; 3] {
        [self.x, self.y, self.theta]
    }
}

/// Rotates a vector by `theta`.
/// Points of the closed triangle `t` on the barycentric grid of step `1 / n` (vertices,
/// edges and interior; `(n + 1)(n + 2) / 2` points). For sampling checks.
pub fn barycentric_grid(t: [[f64; 2]; 3], n: usize) -> impl Iterator<Item = [f64; 2]> {
    let n = n.max(1);
    (0..=n).flat_map(move |i| {
        (0..=(n - i)).map(move |j| {
            let (a, b) = (i as f64 / n as f64, j as f64 / n as f64);
            let c = 1.0 - a - b;
            [
                a * t[0][0] + b * t[1][0] + c * t[2][0],
                a * t[0][1] + b * t[1][1] + c * t[2][1],
            ]
        })
    })
}

/// Squared distance from `p` to the closed box `[lo, hi]` (0 inside): no more than the
/// distance to anything the box holds.
pub fn point_box_distance2(lo: [f64; 2], hi: [f64; 2], p: [f64; 2]) -> f64 {
    let gx = (lo[0] - p[0]).max(p[0] - hi[0]).max(0.0);
    let gy = (lo[1] - p[1]).max(p[1] - hi[1]).max(0.0);
    gx * gx + gy * gy
}

/// Squared distance from `p` to the closed triangle `t` (0 inside).
pub fn point_triangle_distance2(t: &[[f64; 2]; 3], p: [f64; 2]) -> f64 {
    let cross =
        |a: [f64; 2], b: [f64; 2]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
    let s = [cross(t[0], t[1]), cross(t[1], t[2]), cross(t[2], t[0])];
    if s.iter().all(|&v| v >= 0.0) || s.iter().all(|&v| v <= 0.0) {
        return 0.0;
    }
    (0..3)
        .map(|i| {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let w = [p[0] - a[0], p[1] - a[1]];
            let l2 = d[0] * d[0] + d[1] * d[1];
            let u = if l2 > 0.0 {
                ((w[0] * d[0] + w[1] * d[1]) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (w[0] - u * d[0]).powi(2) + (w[1] - u * d[1]).powi(2)
        })
        .fold(f64::INFINITY, f64::min)
}

pub fn rotate(v: &V2, theta: f64) -> V2 {
    let (s, c) = theta.sin_cos();
    V2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Wraps an angle into `[0, 2 pi)`.
pub fn wrap_angle(theta: f64) -> f64 {
    let t = theta.rem_euclid(TAU);
    if t >= TAU {
        0.0
    } else {
        t
    }
}

/// Distance of two angles on the circle, in `[0, pi]`.
pub fn angle_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    if d > PI {
        TAU - d
    } else {
        d
    }
}

/// How far a point at distance `radius` from G moves when the object turns by `angle`:
/// the chord `2 |sin(angle / 2)| radius`.
pub fn rotation_displacement(angle: f64, radius: f64) -> f64 {
    2.0 * (angle_distance(angle, 0.0) / 2.0).sin() * radius
}

/// Motion bound between two poses (METHOD.md section 1): every point of an object whose
/// points lie within `rho` of G moves at most `|t1 - t2| + 2 sin(|th1 - th2| / 2) rho`
/// along the straight interpolation (translation linear, rotation along the shorter arc).
pub fn motion_bound(a: &Pose, b: &Pose, rho: f64) -> f64 {
    (a.t() - b.t()).norm() + rotation_displacement(angle_distance(a.theta, b.theta), rho)
}

/// The looser linear form of the motion bound, `|t1 - t2| + rho |th1 - th2|`.
pub fn motion_bound_linear(a: &Pose, b: &Pose, rho: f64) -> f64 {
    (a.t() - b.t()).norm() + rho * angle_distance(a.theta, b.theta)
}

/// Axis-aligned bounds `[xmin, ymin, xmax, ymax]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    pub xmin: f64,
    pub ymin: f64,
    pub xmax: f64,
    pub ymax: f64,
}

impl Bounds {
    pub fn new(xmin: f64, ymin: f64, xmax: f64, ymax: f64) -> Self {
        Bounds {
            xmin,
            ymin,
            xmax,
            ymax,
        }
    }
    pub fn empty() -> Self {
        Bounds::new(
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        )
    }
    pub fn is_empty(&self) -> bool {
        !(self.xmin <= self.xmax && self.ymin <= self.ymax)
    }
    pub fn include_point(&mut self, p: &P2) {
        self.xmin = self.xmin.min(p.x);
        self.ymin = self.ymin.min(p.y);
        self.xmax = self.xmax.max(p.x);
        self.ymax = self.ymax.max(p.y);
    }
    pub fn include_disc(&mut self, d: &Disc) {
        self.xmin = self.xmin.min(d.x - d.r);
        self.ymin = self.ymin.min(d.y - d.r);
        self.xmax = self.xmax.max(d.x + d.r);
        self.ymax = self.ymax.max(d.y + d.r);
    }
    pub fn grown(&self, by: f64) -> Bounds {
        Bounds::new(
            self.xmin - by,
            self.ymin - by,
            self.xmax + by,
            self.ymax + by,
        )
    }
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.xmin && x <= self.xmax && y >= self.ymin && y <= self.ymax
    }
    pub fn width(&self) -> f64 {
        self.xmax - self.xmin
    }
    pub fn height(&self) -> f64 {
        self.ymax - self.ymin
    }
    pub fn diagonal(&self) -> f64 {
        (self.width().powi(2) + self.height().powi(2)).sqrt()
    }
    pub fn to_array(&self) -> [f64; 4] {
        [self.xmin, self.ymin, self.xmax, self.ymax]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angle_distance_wraps() {
        assert_eq!(angle_distance(0.0, 0.0), 0.0);
        assert!((angle_distance(0.1, TAU - 0.1) - 0.2).abs() < 1e-12);
        assert!((angle_distance(-PI, PI) - 0.0).abs() < 1e-12);
        assert!((angle_distance(0.0, PI) - PI).abs() < 1e-12);
        assert!((angle_distance(3.0 * TAU + 0.5, 0.0) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn wrap_angle_range() {
        for t in [-10.0, -TAU, -1e-18, 0.0, 1.0, TAU, 20.0] {
            let w = wrap_angle(t);
            assert!((0.0..TAU).contains(&w), "{t} -> {w}");
        }
    }

    #[test]
    fn rotation_displacement_is_chord() {
        // A quarter turn moves a point at radius 1 by sqrt(2).
        assert!((rotation_displacement(PI / 2.0, 1.0) - 2f64.sqrt()).abs() < 1e-12);
        // A half turn moves it across the diameter.
        assert!((rotation_displacement(PI, 3.0) - 6.0).abs() < 1e-12);
        // Symmetric and periodic.
        assert!((rotation_displacement(-0.3, 2.0) - rotation_displacement(0.3, 2.0)).abs() < 1e-12);
        assert!(
            (rotation_displacement(TAU - 0.3, 2.0) - rotation_displacement(0.3, 2.0)).abs() < 1e-12
        );
    }

    #[test]
    fn motion_bound_dominates_every_point() {
        // Sample object points within rho of G, interpolate the motion and check that no point
        // moves further than the bound from its start position at any time.
        let rho = 2.5;
        let a = Pose::new(1.0, -2.0, 0.3);
        let b = Pose::new(1.7, -1.1, 1.9);
        let bound = motion_bound(&a, &b, rho);
        assert!(bound <= motion_bound_linear(&a, &b, rho) + 1e-12);
        for k in 0..16 {
            let ang = k as f64 * TAU / 16.0;
            let p = P2::new(rho * ang.cos(), rho * ang.sin());
            let start = a.apply(&p);
            for s in 0..=50 {
                let u = s as f64 / 50.0;
                let q = Pose::new(
                    a.x + u * (b.x - a.x),
                    a.y + u * (b.y - a.y),
                    a.theta + u * (b.theta - a.theta),
                );
                let d = (q.apply(&p) - start).norm();
                assert!(d <= bound + 1e-12, "point moved {d} > bound {bound}");
            }
        }
    }

    #[test]
    fn motion_bound_zero_for_same_pose_modulo_turns() {
        let a = Pose::new(1.0, 1.0, 0.2);
        let b = Pose::new(1.0, 1.0, 0.2 + TAU);
        assert!(motion_bound(&a, &b, 10.0) < 1e-9);
    }

    #[test]
    fn bounds_grow_and_contain() {
        let mut b = Bounds::empty();
        assert!(b.is_empty());
        b.include_disc(&Disc::new(0.0, 0.0, 1.0));
        assert_eq!(b.to_array(), [-1.0, -1.0, 1.0, 1.0]);
        assert!(b.grown(1.0).contains(1.9, -1.9));
        assert!(!b.contains(1.1, 0.0));
    }
}
