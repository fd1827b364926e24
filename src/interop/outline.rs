//! Polygon outlines of a triangle soup in the plane: the union of the triangles, split into
//! simple polygons (no holes) that cagebench's [`Polygon`] and inner cover take.
//!
//! The union is computed with `i_overlay` (non-zero fill rule over the triangles, all oriented
//! counter-clockwise) on its 64-bit integer engine: i_overlay maps the input's bounding box onto
//! `2^61` integer steps, finer than the 53-bit mantissa of the input coordinates, so the outline
//! is the exact union up to the rounding of the coordinates of new crossing points.
//!
//! A union with holes (a closed ring of walls, say) is split into hole-free pieces that
//! **overlap**: a hole `h` is cut by a line through the middle of its bounding box, along its
//! longer side, and the shape becomes the two pieces `shape ∩ {x <= c + d}` and
//! `shape ∩ {x >= c - d}` (or the same in y), which repeats on pieces that keep holes. Both cut
//! lines cross `h` while `d` is below half of `h`'s extent, so `h` is opened in both pieces and
//! the number of holes per piece drops each time. The pieces' union is the shape, so they are
//! the real geometry as well as the shape itself. With the overlap `d` at least the cover
//! radius `R`, every disc of radius `R` inside the shape lies inside one of the two pieces
//! (if its centre has `x <= c` it lies in `{x <= c + R}`, else in `{x >= c - R}`), so covering
//! the pieces loses nothing of the shape's opening at the cuts; a smaller hole (extent below
//! `4 R`) gets `d` of a quarter of its extent, which is still sound but may leave a gap in the
//! ball model there.

use crate::geometry::{orient, Polygon, P2};
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::simplify::SimplifyShape;
use i_overlay::float::single::SingleFloatOverlay;

/// A shape as i_overlay writes it: the outer contour first, then its holes.
type Shape = Vec<Vec<[f64; 2]>>;

/// Deepest recursion of the hole split (each level opens at least one hole).
const MAX_SPLIT_DEPTH: usize = 64;

/// The outlines of a triangle soup.
#[derive(Clone, Debug)]
pub struct Outlines {
    /// Hole-free simple polygons whose union is the union of the triangles.
    pub polygons: Vec<Polygon>,
    /// Connected pieces of the union (before the hole split).
    pub shapes: usize,
    /// Holes of the union, over all shapes.
    pub holes: usize,
}

/// Why a union could not be turned into simple polygons.
#[derive(Clone, Debug, PartialEq)]
pub enum OutlineProblem {
    /// The union is empty (every triangle degenerate).
    Empty,
    /// A piece of the union is not a valid simple polygon (e.g. two parts touching at a
    /// vertex); the message says which and why.
    Invalid(String),
    /// The hole split did not finish within its depth bound.
    TooManyHoles(usize),
}

impl std::fmt::Display for OutlineProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OutlineProblem::Empty => write!(f, "the union of the triangles is empty"),
            OutlineProblem::Invalid(m) => write!(f, "{m}"),
            OutlineProblem::TooManyHoles(n) => {
                write!(
                    f,
                    "{n} holes could not be split within {MAX_SPLIT_DEPTH} cuts"
                )
            }
        }
    }
}

fn ccw(t: &[P2; 3]) -> Vec<[f64; 2]> {
    let v: Vec<[f64; 2]> = t.iter().map(|p| [p.x, p.y]).collect();
    if orient(&t[0], &t[1], &t[2]) < 0.0 {
        vec![v[0], v[2], v[1]]
    } else {
        v
    }
}

fn contour_bounds(c: &[[f64; 2]]) -> [f64; 4] {
    c.iter().fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| {
            [
                b[0].min(p[0]),
                b[1].min(p[1]),
                b[2].max(p[0]),
                b[3].max(p[1]),
            ]
        },
    )
}

/// Splits one shape into hole-free contours (module doc); `overlap` is the wanted `d`.
fn split_holes(shape: Shape, overlap: f64, depth: usize, out: &mut Vec<Vec<[f64; 2]>>) -> bool {
    if shape.len() <= 1 {
        out.extend(shape);
        return true;
    }
    if depth >= MAX_SPLIT_DEPTH {
        return false;
    }
    let outer = contour_bounds(&shape[0]);
    let h = contour_bounds(&shape[1]);
    let (wx, wy) = (h[2] - h[0], h[3] - h[1]);
    let along_x = wx >= wy;
    let (c, extent) = if along_x {
        (0.5 * (h[0] + h[2]), wx)
    } else {
        (0.5 * (h[1] + h[3]), wy)
    };
    let d = overlap.min(0.25 * extent);
    // Half-planes as boxes reaching past the shape.
    let pad = (outer[2] - outer[0]).max(outer[3] - outer[1]) + 1.0;
    let rect = |lo: f64, hi: f64| -> Vec<[f64; 2]> {
        if along_x {
            vec![
                [lo, outer[1] - pad],
                [hi, outer[1] - pad],
                [hi, outer[3] + pad],
                [lo, outer[3] + pad],
            ]
        } else {
            vec![
                [outer[0] - pad, lo],
                [outer[2] + pad, lo],
                [outer[2] + pad, hi],
                [outer[0] - pad, hi],
            ]
        }
    };
    let (lo, hi) = if along_x {
        (outer[0] - pad, outer[2] + pad)
    } else {
        (outer[1] - pad, outer[3] + pad)
    };
    for half in [rect(lo, c + d), rect(c - d, hi)] {
        let pieces = shape.overlay_as::<i64>(&half, OverlayRule::Intersect, FillRule::NonZero);
        for p in pieces {
            if !split_holes(p, overlap, depth + 1, out) {
                return false;
            }
        }
    }
    true
}

/// The union of the triangles as hole-free simple polygons; holes are split with overlap
/// `overlap` (use the cover radius `R`; module doc).
pub fn triangle_outlines(triangles: &[[P2; 3]], overlap: f64) -> Result<Outlines, OutlineProblem> {
    let contours: Vec<Vec<[f64; 2]>> = triangles.iter().map(ccw).collect();
    let shapes = contours.simplify_shape_as::<i64>(FillRule::NonZero);
    if shapes.is_empty() {
        return Err(OutlineProblem::Empty);
    }
    let n_shapes = shapes.len();
    let holes: usize = shapes.iter().map(|s| s.len().saturating_sub(1)).sum();
    let mut contours = Vec::new();
    for s in shapes {
        if !split_holes(s, overlap, 0, &mut contours) {
            return Err(OutlineProblem::TooManyHoles(holes));
        }
    }
    let mut polygons = Vec::with_capacity(contours.len());
    for (i, c) in contours.into_iter().enumerate() {
        let p = Polygon::from(c);
        let problems = p.validation_problems();
        if let Some(first) = problems.first() {
            return Err(OutlineProblem::Invalid(format!(
                "outline piece {i} ({} vertices) is not a simple polygon: {first}",
                p.len()
            )));
        }
        polygons.push(p);
    }
    Ok(Outlines {
        polygons,
        shapes: n_shapes,
        holes,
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

    /// A strip `[x0, x1] x [y0, y1]` as `n` pairs of thin triangles (a zigzag).
    fn strip(x0: f64, y0: f64, x1: f64, y1: f64, n: usize) -> Vec<[P2; 3]> {
        let mut out = vec![];
        for i in 0..n {
            let (a, b) = (
                x0 + (x1 - x0) * i as f64 / n as f64,
                x0 + (x1 - x0) * (i + 1) as f64 / n as f64,
            );
            out.push(tri([a, y0], [b, y0], [a, y1]));
            out.push(tri([b, y0], [b, y1], [a, y1]));
        }
        out
    }

    #[test]
    fn empty_and_degenerate() {
        assert_eq!(
            triangle_outlines(&[], 1.0).unwrap_err(),
            OutlineProblem::Empty
        );
        let flat = [tri([0., 0.], [1., 0.], [2., 0.])];
        assert!(triangle_outlines(&flat, 1.0).is_err());
    }

    #[test]
    fn thin_triangles_merge_into_one_wall() {
        let t = strip(0.0, 0.0, 40.0, 3.0, 40);
        let o = triangle_outlines(&t, 1.0).unwrap();
        assert_eq!((o.shapes, o.holes, o.polygons.len()), (1, 0, 1));
        let p = &o.polygons[0];
        assert!((p.area() - 120.0).abs() < 1e-9, "{}", p.area());
        // the cover of the merged wall is not empty, while no single triangle has a disc
        let c = crate::cover::inner_cover(p, &crate::cover::CoverParameters::new(1.0));
        assert!(c.disc_count() > 10);
        for t in &t {
            let c = crate::cover::inner_cover(
                &Polygon::new(t.to_vec()),
                &crate::cover::CoverParameters::new(1.0),
            );
            assert_eq!(c.disc_count(), 0);
        }
    }

    #[test]
    fn a_ring_is_split_into_overlapping_hole_free_pieces() {
        let mut t = strip(0.0, 0.0, 40.0, 3.0, 20);
        t.extend(strip(0.0, 37.0, 40.0, 40.0, 20));
        // side walls as strips in y: swap coordinates of a strip
        for s in [
            strip(3.0, 0.0, 37.0, 3.0, 17),
            strip(3.0, 37.0, 37.0, 40.0, 17),
        ] {
            t.extend(
                s.iter()
                    .map(|tr| tr.map(|p| P2::new(p.y, p.x)))
                    .collect::<Vec<_>>(),
            );
        }
        let o = triangle_outlines(&t, 1.0).unwrap();
        assert_eq!((o.shapes, o.holes), (1, 1));
        assert!(o.polygons.len() >= 2);
        // pieces cover the ring and never the hole
        for p in &o.polygons {
            assert!(p.is_valid());
            assert!(!p.contains(&P2::new(20.0, 20.0)));
        }
        for q in [
            [1.5, 20.0],
            [20.0, 1.5],
            [38.5, 20.0],
            [20.0, 38.5],
            [1.0, 1.0],
        ] {
            let q = P2::new(q[0], q[1]);
            assert!(o.polygons.iter().any(|p| p.contains(&q)), "{q:?}");
        }
        // a disc of radius 1 centred on the cut line (x = 20) in the bottom wall fits in a piece
        let c = P2::new(20.0, 1.5);
        assert!(o
            .polygons
            .iter()
            .any(|p| p.contains(&c) && p.boundary_distance(&c) >= 1.0 - 1e-9));
    }
}
