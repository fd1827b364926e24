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

/// The margin of the coverage tests of skipped joins: `1e-9` times the largest coordinate
/// magnitude (at least 1), which covers the clipping's rounding.
fn join_margin(t: &FreeTriangle, u: &[[f64; 2]]) -> f64 {
    let scale =
        t.p.iter()
            .chain(u.iter())
            .map(|v| v[0].abs().max(v[1].abs()))
            .fold(1.0, f64::max);
    1e-9 * scale
}

/// The collision discs `(centre, radius - margin)` of two triangles' vertices that keep a
/// positive radius.
fn shrunk_discs(t: &FreeTriangle, u: Option<&FreeTriangle>, margin: f64) -> Vec<([f64; 2], f64)> {
    let mut out: Vec<([f64; 2], f64)> = (0..3).map(|k| (t.p[k], t.rad[k] - margin)).collect();
    if let Some(u) = u {
        out.extend((0..3).map(|k| (u.p[k], u.rad[k] - margin)));
    }
    out.retain(|d| d.1 > 0.0);
    out
}

fn in_open_disc(p: [f64; 2], d: &([f64; 2], f64)) -> bool {
    (p[0] - d.0[0]).powi(2) + (p[1] - d.0[1]).powi(2) < d.1 * d.1
}

/// Whether the closed segment `a b` lies in the union of the open discs: the parameter
/// intervals of the chords (computed relative to `a`, so far from the origin too) must cover
/// `[0, 1]`, each point strictly inside one of them. `false` when in doubt.
pub fn segment_covered(a: [f64; 2], b: [f64; 2], discs: &[([f64; 2], f64)]) -> bool {
    let d = [b[0] - a[0], b[1] - a[1]];
    let dd = d[0] * d[0] + d[1] * d[1];
    if dd == 0.0 {
        return discs.iter().any(|c| in_open_disc(a, c));
    }
    // |w + s d|^2 < r^2 with w = a - c: s in (s0, s1).
    let mut chords: Vec<(f64, f64)> = discs
        .iter()
        .filter_map(|&(c, r)| {
            let w = [a[0] - c[0], a[1] - c[1]];
            let half_b = (w[0] * d[0] + w[1] * d[1]) / dd;
            let cc = (w[0] * w[0] + w[1] * w[1] - r * r) / dd;
            let disc = half_b * half_b - cc;
            if disc.is_nan() || disc <= 0.0 {
                return None;
            }
            let h = disc.sqrt();
            // Shrink the open interval by its rounding (relative 1e-12, and 1e-12 absolute).
            let slack = 1e-12 * (1.0 + half_b.abs() + h);
            Some((-half_b - h + slack, -half_b + h - slack))
        })
        .filter(|&(s0, s1)| s0 < s1)
        .collect();
    chords.sort_by(|x, y| x.0.total_cmp(&y.0));
    // Greedy sweep: `cur` is the first point not yet known covered; it must lie strictly
    // inside an interval that starts before it.
    let (mut cur, mut i) = (0.0f64, 0);
    loop {
        let mut best = cur;
        while i < chords.len() && chords[i].0 < cur {
            best = best.max(chords[i].1);
            i += 1;
        }
        if best <= cur {
            return false;
        }
        cur = best;
        if cur > 1.0 {
            return true;
        }
    }
}

/// Whether the closed (possibly degenerate) triangle lies in the union of the open discs:
/// each piece of a longest-edge bisection must lie in one disc (a triangle lies in a disc iff
/// its corners do); a corner outside every disc, or a piece budget spent, answers `false`.
fn triangle_in_discs(t: [[f64; 2]; 3], discs: &[([f64; 2], f64)], budget: &mut usize) -> bool {
    let mut stack = vec![t];
    while let Some(p) = stack.pop() {
        if discs.iter().any(|d| p.iter().all(|&v| in_open_disc(v, d))) {
            continue;
        }
        if p.iter().any(|&v| !discs.iter().any(|d| in_open_disc(v, d))) || *budget == 0 {
            return false;
        }
        *budget -= 1;
        let len = |i: usize| {
            let (a, b) = (p[i], p[(i + 1) % 3]);
            (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
        };
        let i = (0..3)
            .max_by(|&x, &y| len(x).total_cmp(&len(y)))
            .unwrap_or(0);
        let (a, b, c) = (p[i], p[(i + 1) % 3], p[(i + 2) % 3]);
        let m = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        stack.push([a, m, c]);
        stack.push([m, b, c]);
    }
    true
}

/// Pieces the general coverage test of one skipped join may cut.
const JOIN_PIECES: usize = 256;

/// Where the closed triangles `t` and `u` (counter-clockwise, overlapping) can meet, when they
/// only touch: on the supporting line of an edge of one of them with the other wholly on its
/// closed outer side (exact predicates). Returns the segment (or point, `a == b`) that holds
/// their common part, or `None` when they overlap with area.
fn contact_part(t: &[[f64; 2]; 3], u: &[[f64; 2]; 3]) -> Option<([f64; 2], [f64; 2])> {
    for (a, b) in [(t, u), (u, t)] {
        for i in 0..3 {
            let (p, q) = (a[i], a[(i + 1) % 3]);
            let o = b.map(|v| orient(p, q, v));
            if o.iter().any(|&x| x > 0.0) {
                continue;
            }
            let on: Vec<[f64; 2]> = (0..3).filter(|&k| o[k] == 0.0).map(|k| b[k]).collect();
            match on.len() {
                // One vertex of `b` on the line, the rest strictly outside: that vertex.
                1 => return Some((on[0], on[0])),
                // An edge of `b` on the line: the common part lies on the edge `p q`, within
                // the span of that edge (parameters widened a little against rounding).
                2 => {
                    let d = [q[0] - p[0], q[1] - p[1]];
                    let dd = d[0] * d[0] + d[1] * d[1];
                    let s = |v: [f64; 2]| ((v[0] - p[0]) * d[0] + (v[1] - p[1]) * d[1]) / dd;
                    let (s0, s1) = (s(on[0]), s(on[1]));
                    let lo = (s0.min(s1) - 1e-9).max(0.0);
                    let hi = (s0.max(s1) + 1e-9).min(1.0);
                    let at = |x: f64| [p[0] + x * d[0], p[1] + x * d[1]];
                    return Some((at(lo), at(hi)));
                }
                _ => {}
            }
        }
    }
    None
}

/// Whether two overlapping free triangles of adjacent slices need no join: their common part
/// lies in the union of their six collision discs (slice `k`'s three and slice `l`'s three),
/// each shrunk by a margin that covers the clipping's rounding. Every one of those discs is in
/// collision over its slice's whole closed orientation interval, so at the orientation both
/// slices share: no free path crosses from one triangle to the other there (METHOD.md 2.5,
/// 5b). Three tests, cheapest first: the common part inside one disc; a contact (the
/// triangles only touch along a segment or at a point, decided by exact predicates) covered
/// by the discs; the clipped common part covered piece by piece. `false` when in doubt.
pub fn overlap_covered(t: &FreeTriangle, u: &FreeTriangle) -> bool {
    let margin = join_margin(t, &u.p);
    let discs = shrunk_discs(t, Some(u), margin);
    if let Some((a, b)) = contact_part(&t.p, &u.p) {
        return segment_covered(a, b, &discs);
    }
    let poly = clip(&t.p, &u.p);
    if poly.is_empty() {
        return false;
    }
    if discs
        .iter()
        .any(|d| poly.iter().all(|&v| in_open_disc(v, d)))
    {
        return true;
    }
    let mut budget = JOIN_PIECES;
    (1..poly.len().saturating_sub(1))
        .all(|i| triangle_in_discs([poly[0], poly[i], poly[i + 1]], &discs, &mut budget))
        && poly.len() >= 3
}

/// The delta-filtration's threshold of a join (`filtration.rs`): `None` when the two
/// overlapping free triangles need no join at all ([`overlap_covered`] at delta = 0);
/// otherwise a delta, at most `cap`, above which their common part is certainly covered by
/// their six collision discs grown by delta, so the join can end there (rounded up: a join
/// kept longer only over-connects). A contact (segment or point) is bisected with
/// [`segment_covered`] (the kept end is one where the cover was proved); an overlap with area
/// takes the exact threshold of its clipped part lying in one grown disc.
pub(crate) fn join_threshold(t: &FreeTriangle, u: &FreeTriangle, cap: f64) -> Option<f64> {
    // At delta = 0 this is exactly `overlap_covered` (kept in step with it), then the
    // threshold.
    let margin = join_margin(t, &u.p);
    let discs = shrunk_discs(t, Some(u), margin);
    let grow = |x: &FreeTriangle, d: f64| FreeTriangle {
        rad: x.rad.map(|r| r + d),
        ..*x
    };
    if let Some((a, b)) = contact_part(&t.p, &u.p) {
        if segment_covered(a, b, &discs) {
            return None;
        }
        let covered =
            |d: f64| segment_covered(a, b, &shrunk_discs(&grow(t, d), Some(&grow(u, d)), margin));
        if !covered(cap) {
            return Some(cap);
        }
        let (mut lo, mut hi) = (0.0, cap);
        for _ in 0..JOIN_BISECT_STEPS {
            let mid = 0.5 * (lo + hi);
            if covered(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        return Some(hi);
    }
    let poly = clip(&t.p, &u.p);
    if poly.is_empty() {
        return Some(cap);
    }
    if discs
        .iter()
        .any(|d| poly.iter().all(|&v| in_open_disc(v, d)))
    {
        return None;
    }
    let mut budget = JOIN_PIECES;
    if poly.len() >= 3
        && (1..poly.len() - 1)
            .all(|i| triangle_in_discs([poly[0], poly[i], poly[i + 1]], &discs, &mut budget))
    {
        return None;
    }
    let mut th = cap;
    for (c, r) in (0..3)
        .map(|k| (t.p[k], t.rad[k]))
        .chain((0..3).map(|k| (u.p[k], u.rad[k])))
    {
        let far2 = poly
            .iter()
            .map(|v| (v[0] - c[0]).powi(2) + (v[1] - c[1]).powi(2))
            .fold(0.0, f64::max);
        let far = far2.sqrt();
        // Inside the open disc of radius r + d - margin iff d > far - r + margin.
        th = th.min(far - r + margin + 16.0 * f64::EPSILON * (far + r + margin));
    }
    Some(th.max(0.0))
}

/// Bisection steps of a contact's join threshold.
const JOIN_BISECT_STEPS: usize = 16;

/// Whether a free triangle of one slice that is not inside the other slice's open hull needs
/// no join with infinity: it lies in the closed hull, touching the boundary only at its own
/// vertices (each inside its own collision disc) or along its own edges, each covered by its
/// three discs (METHOD.md 2.5, 5b: the contact is in collision at the shared orientation).
/// Exact predicates decide where it touches; `false` when in doubt.
pub fn hull_contact_covered(t: &FreeTriangle, hull: &[[f64; 2]]) -> bool {
    let n = hull.len();
    if n < 3 {
        return false;
    }
    let margin = join_margin(t, hull);
    let discs = shrunk_discs(t, None, margin);
    for i in 0..n {
        let (p, q) = (hull[i], hull[(i + 1) % n]);
        let o = t.p.map(|v| orient(p, q, v));
        if o.iter().any(|&x| x < 0.0) {
            // A vertex outside the closed hull: the triangle meets the outer face with area.
            return false;
        }
        let on: Vec<usize> = (0..3).filter(|&k| o[k] == 0.0).collect();
        let covered = match on.len() {
            0 => true,
            1 => discs.iter().any(|d| in_open_disc(t.p[on[0]], d)),
            2 => segment_covered(t.p[on[0]], t.p[on[1]], &discs),
            _ => false,
        };
        if !covered {
            return false;
        }
    }
    true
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
    // The rays to h[1] .. h[n - 2]: `p` is left of (or on) a prefix of them, at least the
    // first (it is strictly left of h[0] h[1]); the wedge is at the prefix's last ray.
    let lo = h[1..n - 1].partition_point(|&q| orient(h[0], q, p) >= 0.0);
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

/// The global index of a local vertex of a pair of adjacent slices (`0..nk` slice k's,
/// `nk..nk + nl` slice l's, `nk + nl` infinity), given each slice's global offset.
pub(crate) fn pair_to_global(
    x: u32,
    nk: u32,
    nl: u32,
    off_k: usize,
    off_l: usize,
    inf: usize,
) -> usize {
    if x == nk + nl {
        inf
    } else if x < nk {
        off_k + x as usize
    } else {
        off_l + (x - nk) as usize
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
            if uf.find(va) != uf.find(inf)
                && !inside_open_hull_fast(&t.p, &b.hull, &b.hull_core)
                && !hull_contact_covered(t, &b.hull)
            {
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
            if triangles_overlap(&t.p, &u.p) && !overlap_covered(t, u) {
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
    fn skipped_overlaps_are_certified_by_sampling() {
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
            if !triangles_overlap(&t.p, &u.p) || !overlap_covered(&t, &u) {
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

    fn tri(p: [[f64; 2]; 3], r: f64) -> FreeTriangle {
        ccw(FreeTriangle {
            p,
            rad: [r; 3],
            comp: 0,
        })
    }

    #[test]
    fn segment_cover_needs_every_point_strictly_inside() {
        let d = |x: f64, r: f64| ([x, 0.0], r);
        // Two unit discs 1.9 apart cover the segment between their centres, 2.0 apart do not
        // (the touching point is free).
        assert!(segment_covered(
            [0.0, 0.0],
            [1.9, 0.0],
            &[d(0.0, 1.0), d(1.9, 1.0)]
        ));
        assert!(!segment_covered(
            [0.0, 0.0],
            [2.0, 0.0],
            &[d(0.0, 1.0), d(2.0, 1.0)]
        ));
        // A gap in the middle, and an end left out.
        let three = [d(0.0, 1.0), d(1.9, 1.0), d(4.0, 1.0)];
        assert!(!segment_covered([0.0, 0.0], [4.0, 0.0], &three));
        assert!(!segment_covered(
            [-1.5, 0.0],
            [1.0, 0.0],
            &[d(0.0, 1.0), d(1.9, 1.0)]
        ));
        // Far from the origin, the same answers.
        let o = 1e9;
        let far = |x: f64| ([o + x, o], 1.0);
        assert!(segment_covered([o, o], [o + 1.9, o], &[far(0.0), far(1.9)]));
        assert!(!segment_covered(
            [o, o],
            [o + 2.0, o],
            &[far(0.0), far(2.0)]
        ));
        // A point.
        assert!(segment_covered([0.5, 0.0], [0.5, 0.0], &[d(0.0, 1.0)]));
        assert!(!segment_covered([1.5, 0.0], [1.5, 0.0], &[d(0.0, 1.0)]));
    }

    #[test]
    fn touching_triangles_need_no_join_only_where_the_contact_is_covered() {
        // Two triangles on either side of the edge (0,0)-(1.6,0), as in two identical slices
        // whose cells lie on either side of a blocked edge.
        let a = tri([[0.0, 0.0], [1.6, 0.0], [0.8, 3.0]], 1.0);
        let b = tri([[0.0, 0.0], [1.6, 0.0], [0.8, -3.0]], 1.0);
        assert!(triangles_overlap(&a.p, &b.p));
        assert!(
            overlap_covered(&a, &b),
            "blocked edge: the contact is covered"
        );
        // The same edge unblocked (radii 0.7: the middle 0.2 of the edge is free): join.
        let a = tri(a.p, 0.7);
        let b = tri(b.p, 0.7);
        assert!(!overlap_covered(&a, &b));
        // Touching at a vertex of one of them: covered by that vertex's own disc.
        let c = tri([[1.6, 0.0], [3.0, -1.0], [3.0, 1.0]], 0.1);
        let d = tri([[-2.0, -1.0], [1.6, 0.0], [-2.0, 1.0]], 0.1);
        assert!(triangles_overlap(&c.p, &d.p));
        assert!(overlap_covered(&c, &d));
        // Overlapping with area, not covered: join.
        let e = tri([[0.5, -1.0], [1.0, 1.0], [0.0, 1.0]], 0.1);
        let f = tri([[0.5, 1.0], [0.0, -1.0], [1.0, -1.0]], 0.1);
        assert!(!overlap_covered(&e, &f));
        // ... and covered when one disc holds it all.
        let g = tri(e.p, 3.0);
        assert!(overlap_covered(&g, &f));
    }

    #[test]
    fn hull_contact_is_covered_along_blocked_hull_edges_only() {
        let hull = [[0.0, 0.0], [1.6, 0.0], [1.6, 3.0], [0.0, 3.0]];
        // A triangle on the hull edge (0,0)-(1.6,0) with radius 1: that edge is covered.
        let t = tri([[0.0, 0.0], [1.6, 0.0], [0.8, 1.0]], 1.0);
        assert!(hull_contact_covered(&t, &hull));
        // Radius 0.7: the middle of the edge touches the outer face freely.
        assert!(!hull_contact_covered(&tri(t.p, 0.7), &hull));
        // Touching the boundary at one vertex only.
        let v = tri([[0.8, 0.0], [1.2, 1.0], [0.4, 1.0]], 0.01);
        assert!(hull_contact_covered(&v, &hull));
        // A vertex outside the closed hull: always joined.
        let w = tri([[0.8, -0.1], [1.2, 1.0], [0.4, 1.0]], 5.0);
        assert!(!hull_contact_covered(&w, &hull));
        assert!(!hull_contact_covered(&t, &[]));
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
}
