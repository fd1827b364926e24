//! The connectivity graph across slices (METHOD.md section 2, step 5; Varava et al.): component
//! A of slice k and B of slice k + 1 are joined iff their regions (closed unions of free
//! triangles; the outer face is the complement of the open convex hull) intersect. The
//! intersection tests are exact (`robust::orient2d`) on closed sets, so touching counts as
//! overlap: the graph may over-connect, never under-connect.

use super::cells::{FreeTriangle, SliceFree};
use robust::{orient2d, Coord};
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{RTree, AABB};
use std::sync::OnceLock;

/// An R-tree entry: a free triangle's bounding box and its index in the slice.
pub type TriEntry = GeomWithData<Rectangle<[f64; 2]>, u32>;

#[inline]
fn c(p: [f64; 2]) -> Coord<f64> {
    Coord { x: p[0], y: p[1] }
}

#[inline]
pub(crate) fn orient(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    orient2d(c(a), c(b), c(p))
}

/// Bounding box of a triangle.
pub fn tri_box(t: &[[f64; 2]; 3]) -> ([f64; 2], [f64; 2]) {
    let lo = [
        t[0][0].min(t[1][0]).min(t[2][0]),
        t[0][1].min(t[1][1]).min(t[2][1]),
    ];
    let hi = [
        t[0][0].max(t[1][0]).max(t[2][0]),
        t[0][1].max(t[1][1]).max(t[2][1]),
    ];
    (lo, hi)
}

/// The R-tree of a slice's free triangles.
pub fn triangle_tree(slice: &SliceFree) -> RTree<TriEntry> {
    let entries: Vec<TriEntry> = slice
        .triangles
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let (lo, hi) = tri_box(&t.p);
            GeomWithData::new(Rectangle::from_corners(lo, hi), i as u32)
        })
        .collect();
    RTree::bulk_load(entries)
}

/// Whether some edge of `a` (counter-clockwise) has every vertex of `b` strictly outside.
fn separated_by_edge_of(a: &[[f64; 2]; 3], b: &[[f64; 2]; 3]) -> bool {
    (0..3).any(|i| {
        let (p, q) = (a[i], a[(i + 1) % 3]);
        b.iter().all(|&v| orient(p, q, v) < 0.0)
    })
}

/// Closed counter-clockwise triangles intersect. Exact: two disjoint convex polygons are
/// separated by the supporting line of an edge of one of them (their Minkowski difference has
/// only edges parallel to theirs).
/// The intersection of two counter-clockwise triangles (Sutherland-Hodgman clipping of `a` by
/// the edges of `b`; float arithmetic, so only approximately the exact intersection).
fn clip(a: &[[f64; 2]; 3], b: &[[f64; 2]; 3]) -> Vec<[f64; 2]> {
    let mut poly: Vec<[f64; 2]> = a.to_vec();
    for i in 0..3 {
        let (p, q) = (b[i], b[(i + 1) % 3]);
        let side = |x: [f64; 2]| (q[0] - p[0]) * (x[1] - p[1]) - (q[1] - p[1]) * (x[0] - p[0]);
        let mut out = Vec::with_capacity(poly.len() + 1);
        for k in 0..poly.len() {
            let (c, d) = (poly[k], poly[(k + 1) % poly.len()]);
            let (sc, sd) = (side(c), side(d));
            if sc >= 0.0 {
                out.push(c);
            }
            if (sc >= 0.0) != (sd >= 0.0) {
                let t = sc / (sc - sd);
                out.push([c[0] + t * (d[0] - c[0]), c[1] + t * (d[1] - c[1])]);
            }
        }
        poly = out;
        if poly.is_empty() {
            break;
        }
    }
    poly
}

/// Whether the common part of two overlapping free triangles of adjacent slices lies inside
/// one of their six collision discs, with a margin covering the clipping error. Such a part is
/// in collision at the orientation both slices share (each slice's collision discs stay in
/// collision over its whole orientation interval), so no free path crosses there and the
/// triangles need not be joined. `false` when in doubt (empty clip, no single disc).
pub fn overlap_in_one_disc(t: &FreeTriangle, u: &FreeTriangle) -> bool {
    let poly = clip(&t.p, &u.p);
    if poly.is_empty() {
        return false;
    }
    let scale =
        t.p.iter()
            .chain(u.p.iter())
            .map(|v| v[0].abs().max(v[1].abs()))
            .fold(1.0, f64::max);
    let margin = 1e-9 * scale;
    (0..3)
        .map(|k| (t.p[k], t.rad[k]))
        .chain((0..3).map(|k| (u.p[k], u.rad[k])))
        .any(|(c, r)| {
            let lim = r - margin;
            lim > 0.0
                && poly
                    .iter()
                    .all(|v| (v[0] - c[0]).powi(2) + (v[1] - c[1]).powi(2) < lim * lim)
        })
}

pub fn triangles_overlap(a: &[[f64; 2]; 3], b: &[[f64; 2]; 3]) -> bool {
    !(separated_by_edge_of(a, b) || separated_by_edge_of(b, a))
}

/// The closed triangle lies in the open interior of the counter-clockwise convex `hull`
/// (i.e. it misses the closed outer region). An empty hull has an empty interior.
/// An axis-parallel rectangle `[x0, y0, x1, y1]` whose corners lie strictly inside the convex
/// polygon `h` (exact tests), so that every point of the closed rectangle does too; `None` when
/// none was found. It lets most points skip the exact hull test.
pub fn hull_core(h: &[[f64; 2]]) -> Option<[f64; 4]> {
    if h.len() < 3 {
        return None;
    }
    let n = h.len() as f64;
    let cx = h.iter().map(|p| p[0]).sum::<f64>() / n;
    let cy = h.iter().map(|p| p[1]).sum::<f64>() / n;
    let (mut x0, mut y0, mut x1, mut y1) = (cx, cy, cx, cy);
    for p in h {
        x0 = x0.min(p[0]);
        y0 = y0.min(p[1]);
        x1 = x1.max(p[0]);
        y1 = y1.max(p[1]);
    }
    let rect = |t: f64| {
        [
            cx - t * (cx - x0),
            cy - t * (cy - y0),
            cx + t * (x1 - cx),
            cy + t * (y1 - cy),
        ]
    };
    let fits = |r: [f64; 4]| {
        [[r[0], r[1]], [r[2], r[1]], [r[2], r[3]], [r[0], r[3]]]
            .iter()
            .all(|&c| strictly_inside_convex(h, c))
    };
    // Largest scale (by bisection) at which the rectangle about the vertex centroid fits.
    let (mut lo, mut hi) = (0.0, 1.0);
    if !fits(rect(1e-9)) {
        return None;
    }
    for _ in 0..16 {
        let mid = 0.5 * (lo + hi);
        if fits(rect(mid)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo > 0.0).then(|| rect(lo)).filter(|&r| fits(r))
}

/// [`inside_open_hull`], with the points inside `core` (from [`hull_core`]) accepted at once.
pub fn inside_open_hull_fast(
    t: &[[f64; 2]; 3],
    hull: &[[f64; 2]],
    core: &Option<[f64; 4]>,
) -> bool {
    t.iter().all(|&v| {
        core.is_some_and(|r| v[0] >= r[0] && v[0] <= r[2] && v[1] >= r[1] && v[1] <= r[3])
            || strictly_inside_convex(hull, v)
    })
}

pub fn inside_open_hull(t: &[[f64; 2]; 3], hull: &[[f64; 2]]) -> bool {
    t.iter().all(|&v| strictly_inside_convex(hull, v))
}

/// `p` is strictly inside the counter-clockwise convex polygon `h` (collinear vertices
/// allowed). Exact, O(log n): `p` must be strictly left of the two edges at `h[0]`; a binary
/// search over the fan of rays from `h[0]` (monotone in angle for a convex polygon) finds the
/// wedge `h[0], h[i], h[i + 1]` holding `p`, which must then be strictly left of `h[i] h[i+1]`.
pub fn strictly_inside_convex(h: &[[f64; 2]], p: [f64; 2]) -> bool {
    let n = h.len();
    if n < 3 {
        return false;
    }
    if orient(h[0], h[1], p) <= 0.0 || orient(h[n - 1], h[0], p) <= 0.0 {
        return false;
    }
    let (mut lo, mut hi) = (1usize, n - 1);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if orient(h[0], h[mid], p) >= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    orient(h[lo], h[lo + 1], p) > 0.0
}

/// Normalises a triangle to counter-clockwise order.
pub fn ccw(mut t: FreeTriangle) -> FreeTriangle {
    if orient(t.p[0], t.p[1], t.p[2]) < 0.0 {
        t.p.swap(1, 2);
        t.rad.swap(1, 2);
    }
    t
}

/// Above this many components, a slice's component boxes are not used to skip queries.
const FEW_COMPONENTS: usize = 32;

struct Local {
    parent: Vec<u32>,
}

impl Local {
    fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let g = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = g;
            x = g;
        }
        x
    }
    fn union(&mut self, a: u32, b: u32) -> bool {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            return false;
        }
        self.parent[ra as usize] = rb;
        true
    }
}

/// Overlaps between the components of two adjacent slices `k` and `l`: the joins found, as
/// pairs of local vertex ids where `0..n_k` are slice k's components, `n_k..n_k + n_l` slice
/// l's, and `n_k + n_l` is infinity. Pairs already joined (through earlier joins of this pair
/// of slices) are skipped.
pub fn slice_pair_joins(
    k: &SliceFree,
    l: &SliceFree,
    tree_l: &OnceLock<RTree<TriEntry>>,
) -> Vec<(u32, u32)> {
    let nk = k.n_comps;
    let nl = l.n_comps;
    let inf = nk + nl;
    let mut uf = Local {
        parent: (0..=inf).collect(),
    };
    // Each slice's component 0 holds its outer face, which is infinity.
    uf.union(0, inf);
    uf.union(nk, inf);
    let mut joins = Vec::new();
    // Bounding boxes of the components of a slice with few of them: a triangle whose box
    // meets only components already joined with its own needs no R-tree query.
    let comp_boxes = |s: &SliceFree| -> Option<Vec<([f64; 2], [f64; 2])>> {
        if s.n_comps as usize > FEW_COMPONENTS {
            return None;
        }
        let mut b = vec![([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]); s.n_comps as usize];
        for t in &s.triangles {
            let (lo, hi) = tri_box(&t.p);
            let e = &mut b[t.comp as usize];
            e.0 = [e.0[0].min(lo[0]), e.0[1].min(lo[1])];
            e.1 = [e.1[0].max(hi[0]), e.1[1].max(hi[1])];
        }
        Some(b)
    };
    let boxes_l = comp_boxes(l);
    // Triangles of one slice that meet the outer region of the other join infinity.
    let mut outer = |a: &SliceFree, oa: u32, b: &SliceFree, uf: &mut Local| {
        for t in &a.triangles {
            let va = oa + t.comp;
            if uf.find(va) != uf.find(inf) && !inside_open_hull_fast(&t.p, &b.hull, &b.hull_core) {
                uf.union(va, inf);
                joins.push((va, inf));
            }
        }
    };
    outer(k, 0, l, &mut uf);
    outer(l, nk, k, &mut uf);
    // Triangles of k against the triangles of l.
    for t in &k.triangles {
        let va = t.comp;
        let (lo, hi) = tri_box(&t.p);
        if let Some(boxes) = &boxes_l {
            let root = uf.find(va);
            let open = boxes.iter().enumerate().any(|(cb, (blo, bhi))| {
                blo[0] <= hi[0]
                    && lo[0] <= bhi[0]
                    && blo[1] <= hi[1]
                    && lo[1] <= bhi[1]
                    && uf.find(nk + cb as u32) != root
            });
            if !open {
                continue;
            }
        }
        let env = AABB::from_corners(lo, hi);
        let tree = tree_l.get_or_init(|| triangle_tree(l));
        for e in tree.locate_in_envelope_intersecting(&env) {
            let u = &l.triangles[e.data as usize];
            let vb = nk + u.comp;
            if uf.find(va) == uf.find(vb) {
                continue;
            }
            if triangles_overlap(&t.p, &u.p) && !overlap_in_one_disc(t, u) {
                uf.union(va, vb);
                joins.push((va, vb));
            }
        }
    }
    joins
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlap_inside_one_disc_is_certified_by_sampling() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut yes = 0;
        for _ in 0..4000 {
            let tri = |rng: &mut rand_chacha::ChaCha8Rng| {
                ccw(FreeTriangle {
                    p: [0, 1, 2].map(|_| [rng.random_range(0.0..4.0), rng.random_range(0.0..4.0)]),
                    rad: [0, 1, 2].map(|_| rng.random_range(0.5..3.0)),
                    comp: 0,
                })
            };
            let (t, u) = (tri(&mut rng), tri(&mut rng));
            if !triangles_overlap(&t.p, &u.p) || !overlap_in_one_disc(&t, &u) {
                continue;
            }
            yes += 1;
            // Every sampled point of t inside u lies in one of the six discs.
            for p in crate::geometry::barycentric_grid(t.p, 30) {
                let in_u = (0..3).all(|k| orient(u.p[k], u.p[(k + 1) % 3], p) >= 0.0);
                if !in_u {
                    continue;
                }
                let covered = (0..3)
                    .map(|k| (t.p[k], t.rad[k]))
                    .chain((0..3).map(|k| (u.p[k], u.rad[k])))
                    .any(|(c, r)| (p[0] - c[0]).hypot(p[1] - c[1]) < r);
                assert!(covered, "{p:?} in the overlap of {t:?} and {u:?} is free");
            }
        }
        assert!(yes > 100, "{yes}");
    }

    #[test]
    fn hull_core_lies_inside_the_hull() {
        let h = vec![
            [0.0, 0.0],
            [10.0, 0.0],
            [12.0, 5.0],
            [5.0, 9.0],
            [-1.0, 4.0],
        ];
        let r = hull_core(&h).expect("a core");
        for i in 0..=20 {
            for j in 0..=20 {
                let p = [
                    r[0] + (r[2] - r[0]) * i as f64 / 20.0,
                    r[1] + (r[3] - r[1]) * j as f64 / 20.0,
                ];
                assert!(strictly_inside_convex(&h, p), "{p:?}");
            }
        }
        assert!((r[2] - r[0]) * (r[3] - r[1]) > 20.0, "{r:?}");
        let t = [[2.0, 2.0], [3.0, 2.0], [2.0, 3.0]];
        assert_eq!(
            inside_open_hull_fast(&t, &h, &Some(r)),
            inside_open_hull(&t, &h)
        );
        let t = [[2.0, 2.0], [30.0, 2.0], [2.0, 3.0]];
        assert!(!inside_open_hull_fast(&t, &h, &Some(r)));
        assert!(hull_core(&[[0.0, 0.0], [1.0, 1.0]]).is_none());
    }

    #[test]
    fn overlap_is_closed_and_exact() {
        let a = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        // Shares only the vertex (1, 0).
        let b = [[1.0, 0.0], [2.0, 0.0], [2.0, 1.0]];
        assert!(triangles_overlap(&a, &b));
        // Shares the hypotenuse.
        let c = [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!(triangles_overlap(&a, &c));
        // Just apart.
        let d = [[1.0 + 1e-12, 0.0], [2.0, 0.0], [2.0, 1.0]];
        assert!(!triangles_overlap(&a, &d));
        // One inside the other.
        let e = [[0.1, 0.1], [0.2, 0.1], [0.1, 0.2]];
        assert!(triangles_overlap(&a, &e) && triangles_overlap(&e, &a));
        // Tips pointing at each other with a gap: separated by an edge's line.
        let f = [[0.0, 0.0], [-1.0, -0.1], [-1.0, 0.1]];
        let g = [[0.01, 0.0], [2.0, 5.0], [2.0, -5.0]];
        let g = ccw(FreeTriangle {
            p: g,
            rad: [0.0; 3],
            comp: 0,
        })
        .p;
        let f = ccw(FreeTriangle {
            p: f,
            rad: [0.0; 3],
            comp: 0,
        })
        .p;
        assert!(!triangles_overlap(&f, &g));
    }

    #[test]
    fn hull_interior_is_open() {
        let hull = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];
        assert!(inside_open_hull(
            &[[1.0, 1.0], [2.0, 1.0], [1.0, 2.0]],
            &hull
        ));
        assert!(!inside_open_hull(
            &[[0.0, 1.0], [2.0, 1.0], [1.0, 2.0]],
            &hull
        ));
        assert!(!inside_open_hull(
            &[[1.0, 1.0], [2.0, 1.0], [1.0, 2.0]],
            &[]
        ));
    }

    #[test]
    fn fan_test_agrees_with_brute_force() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for n in [3usize, 4, 7, 30] {
            // A convex polygon with some collinear vertices (points on a square's sides too).
            let mut h: Vec<[f64; 2]> = (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    [3.0 * a.cos(), 2.0 * a.sin()]
                })
                .collect();
            if n == 4 {
                h = vec![
                    [0.0, 0.0],
                    [1.0, 0.0],
                    [2.0, 0.0],
                    [2.0, 2.0],
                    [1.0, 2.0],
                    [0.0, 2.0],
                    [0.0, 1.0],
                ];
            }
            for _ in 0..4000 {
                let p = [rng.random_range(-3.5..3.5), rng.random_range(-2.5..2.5)];
                let p = if rng.random_range(0..4) == 0 {
                    h[rng.random_range(0..h.len())]
                } else {
                    p
                };
                let brute = (0..h.len()).all(|i| orient(h[i], h[(i + 1) % h.len()], p) > 0.0);
                assert_eq!(strictly_inside_convex(&h, p), brute, "{h:?} {p:?}");
            }
        }
    }
}
