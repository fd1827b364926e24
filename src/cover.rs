//! Inner disc cover: a polygon becomes a set of equal-radius discs lying strictly inside it.
//!
//! The union of all discs of radius `R` inside a polygon P is P's morphological opening: parts
//! of P thinner than `2R` vanish (this is why the paper's `R = 15` cover loses thin walls).
//! We sample the centres of that opening, i.e. the eroded polygon
//! `E = { p in P : dist(p, boundary) >= R + margin }`, in two deterministic passes:
//!
//! 1. along every edge's inward offset at distance `R + margin` (and around reflex vertices),
//!    spaced `boundary_spacing * R`, so that the outline of the opening is followed closely,
//!    including strips of E far thinner than the interior grid;
//! 2. on a hexagonal grid of spacing `sqrt(3) R` over the polygon's bounding box, which is the
//!    coarsest lattice whose discs of radius R cover the plane, so the interior has no holes.
//!
//! A candidate is kept iff it is inside P and its distance to every edge is at least
//! `R + margin`: the disc then lies strictly inside P. Candidates closer than
//! `dedup_frac * R` to a kept disc are dropped (they add nothing to the union).

use crate::geometry::{Disc, Polygon, P2, V2};
use serde::Serialize;

/// Parameters of the inner cover.
#[derive(Clone, Debug, Serialize)]
pub struct CoverParameters {
    /// Disc radius `R`.
    pub radius: f64,
    /// Spacing of boundary samples as a fraction of `R` (default 0.5).
    pub boundary_spacing: f64,
    /// Fill the interior with a hexagonal grid (default true).
    pub fill_interior: bool,
    /// Margin kept between every disc and every edge, as a fraction of `R` (default 1e-6).
    pub margin_frac: f64,
    /// Drop a candidate closer than this fraction of `R` to a kept disc (default 0.25).
    pub dedup_frac: f64,
}

impl CoverParameters {
    pub fn new(radius: f64) -> Self {
        CoverParameters {
            radius,
            boundary_spacing: 0.5,
            fill_interior: true,
            margin_frac: 1e-6,
            dedup_frac: 0.25,
        }
    }
    pub fn with_fill_interior(mut self, fill: bool) -> Self {
        self.fill_interior = fill;
        self
    }
    pub fn with_boundary_spacing(mut self, s: f64) -> Self {
        self.boundary_spacing = s;
        self
    }
}

/// What the cover produced.
#[derive(Clone, Debug)]
pub struct CoverResult {
    pub discs: Vec<Disc>,
}

impl CoverResult {
    pub fn disc_count(&self) -> usize {
        self.discs.len()
    }
}

/// An upper estimate of the candidates [`inner_cover`] generates for this polygon (edge
/// samples, reflex arcs, the interior grid), from its size alone: what the cover would
/// allocate, checked against [`crate::limits`] before any work.
pub fn cover_estimate(polygon: &Polygon, params: &CoverParameters) -> f64 {
    let r = params.radius;
    let step = params.boundary_spacing * r;
    let verts = polygon.vertices();
    let n = verts.len();
    let mut count = 0.0;
    for i in 0..n {
        let len = (verts[(i + 1) % n] - verts[i]).norm();
        // Edge samples, the convex corner, and at most a full turn of reflex arc.
        count += len / step + 3.0 + std::f64::consts::TAU * r / step;
    }
    if params.fill_interior {
        let bb = polygon.bounds();
        count += (bb.height() / (1.5 * r) + 1.0) * (bb.width() / (3f64.sqrt() * r) + 2.0);
    }
    if count.is_finite() {
        count
    } else {
        f64::INFINITY
    }
}

/// Inner cover of a valid simple polygon.
pub fn inner_cover(polygon: &Polygon, params: &CoverParameters) -> CoverResult {
    let r = params.radius;
    let clearance = r * (1.0 + params.margin_frac);
    // Candidates are placed a little beyond `clearance` so that the keep-test below
    // (`boundary_distance >= clearance`) does not reject them by one rounding error.
    let place = clearance * (1.0 + 1e-9);
    let step = (params.boundary_spacing * r).max(f64::MIN_POSITIVE);
    let mut candidates: Vec<P2> = Vec::new();
    let verts = polygon.vertices();
    let n = verts.len();
    // Pass 1: inward offsets of the edges (polygon is counter-clockwise: inward normal is left).
    for i in 0..n {
        let a = verts[i];
        let b = verts[(i + 1) % n];
        let d = b - a;
        let len = d.norm();
        if len == 0.0 {
            continue;
        }
        let normal = V2::new(-d.y, d.x) / len;
        let k = (len / step).ceil().max(1.0) as usize;
        for s in 0..=k {
            let t = s as f64 / k as f64;
            candidates.push(a + d * t + normal * place);
        }
        // Around a reflex vertex (interior angle > pi) the offset is an arc about the vertex.
        let c = verts[(i + 2) % n];
        let e = c - b;
        let cross = d.x * e.y - d.y * e.x;
        if cross > 0.0 && e.norm() > 0.0 {
            // A convex vertex: the eroded polygon's corner lies on the bisector, where both
            // edges' offsets meet. Without it a thin strip of E loses its ends.
            let n2 = V2::new(-e.y, e.x) / e.norm();
            let denom = 1.0 + normal.dot(&n2);
            if denom > 1e-12 {
                candidates.push(b + (normal + n2) * (place / denom));
            }
        }
        if cross < 0.0 {
            let n2 = V2::new(-e.y, e.x) / e.norm();
            let a0 = normal.y.atan2(normal.x);
            let mut a1 = n2.y.atan2(n2.x);
            while a1 > a0 {
                a1 -= std::f64::consts::TAU;
            }
            let arc = (a0 - a1) * clearance;
            let m = (arc / step).ceil().max(1.0) as usize;
            for s in 1..m {
                let ang = a0 + (a1 - a0) * s as f64 / m as f64;
                candidates.push(b + V2::new(ang.cos(), ang.sin()) * place);
            }
        }
    }
    // Pass 2: hexagonal interior grid.
    if params.fill_interior {
        let bb = polygon.bounds();
        let dx = 3f64.sqrt() * r;
        let dy = 1.5 * r;
        let rows = ((bb.height() / dy).floor() as usize) + 1;
        let cols = ((bb.width() / dx).floor() as usize) + 2;
        for row in 0..rows {
            let y = bb.ymin + row as f64 * dy + 0.5 * (bb.height() - (rows - 1) as f64 * dy);
            let shift = if row % 2 == 1 { 0.5 * dx } else { 0.0 };
            for col in 0..cols {
                let x = bb.xmin + shift + col as f64 * dx;
                candidates.push(P2::new(x, y));
            }
        }
    }
    let dedup2 = (params.dedup_frac * r).powi(2);
    let mut kept: Vec<P2> = Vec::new();
    // A uniform hash grid for the dedup test keeps this near-linear.
    let cell = (params.dedup_frac * r).max(f64::MIN_POSITIVE);
    let mut grid: std::collections::HashMap<(i64, i64), Vec<usize>> =
        std::collections::HashMap::new();
    for p in candidates {
        if !p.x.is_finite() || !p.y.is_finite() || !polygon.contains(&p) {
            continue;
        }
        if polygon.boundary_distance(&p) < clearance {
            continue;
        }
        let key = ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64);
        let mut close = false;
        'outer: for gx in key.0 - 1..=key.0 + 1 {
            for gy in key.1 - 1..=key.1 + 1 {
                if let Some(list) = grid.get(&(gx, gy)) {
                    for &k in list {
                        if (kept[k] - p).norm_squared() < dedup2 {
                            close = true;
                            break 'outer;
                        }
                    }
                }
            }
        }
        if close {
            continue;
        }
        grid.entry(key).or_default().push(kept.len());
        kept.push(p);
    }
    CoverResult {
        discs: kept.into_iter().map(|p| Disc::new(p.x, p.y, r)).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Independent check: every disc strictly inside the polygon.
    fn assert_strictly_inside(poly: &Polygon, discs: &[Disc]) {
        for d in discs {
            let c = d.center();
            assert!(poly.contains(&c), "centre {c:?} outside");
            for (a, b) in poly.edges() {
                let dist = crate::geometry::point_segment_distance(&c, &a, &b);
                assert!(dist > d.r, "disc {d:?} reaches edge {a:?}-{b:?}: {dist}");
            }
        }
    }

    #[test]
    fn too_thin_polygon_gives_no_disc() {
        let wall = Polygon::rect(0.0, 0.0, 100.0, 7.9);
        let c = inner_cover(&wall, &CoverParameters::new(4.0));
        assert_eq!(c.disc_count(), 0);
    }

    #[test]
    fn just_thick_enough_wall_is_followed() {
        // Width 8.1 with R = 4: E is a strip of width 0.1, far thinner than the grid.
        let wall = Polygon::rect(0.0, 0.0, 100.0, 8.1);
        let c = inner_cover(&wall, &CoverParameters::new(4.0));
        assert!(c.disc_count() > 20, "{}", c.disc_count());
        assert_strictly_inside(&wall, &c.discs);
        // The union blocks the wall along its length: consecutive discs overlap.
        let mut xs: Vec<f64> = c.discs.iter().map(|d| d.x).collect();
        xs.sort_by(f64::total_cmp);
        for w in xs.windows(2) {
            assert!(w[1] - w[0] < 8.0);
        }
    }

    #[test]
    fn nonconvex_cover_strictly_inside_and_deterministic() {
        let l = Polygon::from(vec![
            [0.0, 0.0],
            [40.0, 0.0],
            [40.0, 10.0],
            [10.0, 10.0],
            [10.0, 40.0],
            [0.0, 40.0],
        ]);
        let p = CoverParameters::new(3.0);
        let a = inner_cover(&l, &p);
        let b = inner_cover(&l, &p);
        assert_eq!(a.discs, b.discs);
        assert!(a.disc_count() > 10);
        assert_strictly_inside(&l, &a.discs);
    }

    #[test]
    fn interior_has_no_holes_larger_than_the_grid() {
        let sq = Polygon::rect(0.0, 0.0, 50.0, 50.0);
        let c = inner_cover(&sq, &CoverParameters::new(5.0));
        // Every point at distance >= 2R from the boundary is covered by some disc.
        for i in 0..=30 {
            for j in 0..=30 {
                let p = P2::new(10.0 + i as f64 * 1.0, 10.0 + j as f64 * 1.0);
                let covered = c
                    .discs
                    .iter()
                    .any(|d| (d.center() - p).norm() <= d.r + 1e-9);
                assert!(covered, "{p:?} not covered");
            }
        }
    }

    /// Regression: edge samples placed at exactly the clearance were rejected by one rounding
    /// error, depending on the coordinates' binade (this rectangle, 32 wide, got no disc at
    /// R = 15).
    #[test]
    fn regression_rounding_does_not_drop_edge_samples() {
        let wall = Polygon::rect(190.0, -32.0, 222.0, 23.5);
        let c = inner_cover(&wall, &CoverParameters::new(15.0));
        assert!(c.disc_count() >= 3, "{}", c.disc_count());
        assert_strictly_inside(&wall, &c.discs);
    }

    /// Regression: a thin strip of the eroded polygon keeps its ends (the convex corners of E).
    #[test]
    fn regression_thin_strip_keeps_its_ends() {
        let wall = Polygon::rect(0.0, 0.0, 25.0, 100.0);
        let c = inner_cover(&wall, &CoverParameters::new(10.0));
        let top = c.discs.iter().map(|d| d.y + d.r).fold(f64::MIN, f64::max);
        let bottom = c.discs.iter().map(|d| d.y - d.r).fold(f64::MAX, f64::min);
        assert!(top > 100.0 - 1e-3 && bottom < 1e-3, "{bottom} {top}");
    }
}
