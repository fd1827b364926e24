//! An independent checker of the slice method's certificates, written apart from the builder
//! and used by the tests (the spade-style `sanity_check`). It re-derives every claim by other
//! means: blocked edges and covered triangles against their discs (sampling and the exact cover
//! test [`triangle_in_union`]), walking the unblocked adjacency, every removed (void) triangle
//! against the slice's full collision discs computed here from the definition
//! ([`full_collision_discs`]), overlapping free triangles of adjacent slices by brute force with
//! segment-crossing tests, and `collision` answers against the ball-model distance in both
//! directions.

use super::cells::SliceCells;
use super::solution::SliceSolution;
use crate::collision::BallModel;
use crate::geometry::{barycentric_grid, orient, segments_intersect, Disc, Pose, P2};
use crate::method::{Location, Solution};
use rand::{Rng, SeedableRng};
use rstar::{RTree, RTreeObject, AABB};

fn in_disc(p: &P2, d: &Disc) -> bool {
    (p.x - d.x).powi(2) + (p.y - d.y).powi(2) < d.r * d.r
}

/// Problems with one slice's cells: blocked edges and covered triangles not covered by their
/// discs (exactly: radii sum against length, and [`triangle_in_union`]; before that a quick
/// search for a free point at `samples` points per edge, about `samples^2 / 2` per triangle),
/// and components not closed under adjacency through unblocked edges.
pub fn check_cells(cells: &SliceCells, samples: usize) -> Vec<String> {
    let mut problems = Vec::new();
    let n = samples.max(2);
    for (i, e) in cells.edges.iter().enumerate() {
        if !e.blocked {
            continue;
        }
        let (a, b) = (cells.discs[e.a], cells.discs[e.b]);
        // Exact: the open discs cover the segment iff their radii sum exceeds its length.
        let len = ((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt();
        if !(a.r > 0.0 && b.r > 0.0 && len < a.r + b.r) {
            problems.push(format!(
                "blocked edge {i} ({a:?}, {b:?}): length {len} is not below the radii sum"
            ));
            continue;
        }
        for s in 0..=n {
            let t = s as f64 / n as f64;
            let p = P2::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
            if !in_disc(&p, &a) && !in_disc(&p, &b) {
                problems.push(format!(
                    "blocked edge {i} ({a:?}, {b:?}): point {p:?} is free"
                ));
                break;
            }
        }
    }
    for (i, tri) in cells.triangles.iter().enumerate() {
        let d = tri.map(|v| cells.discs[v]);
        if cells.covered[i] {
            if cells.triangle_comp[i].is_some() {
                problems.push(format!("covered triangle {i} has a component"));
            }
            let corners = d.map(|x| [x.x, x.y]);
            if let Some(p) = barycentric_grid(corners, n)
                .map(p2)
                .find(|p| !d.iter().any(|x| in_disc(p, x)))
            {
                problems.push(format!("covered triangle {i} {d:?}: point {p:?} is free"));
            } else {
                match triangle_in_union(&corners, &d) {
                    Cover::Covered => {}
                    Cover::Free(q) => problems.push(format!(
                        "covered triangle {i} {d:?}: exact cover test finds the point {q:?} outside its discs"
                    )),
                    Cover::Undecided { pieces } => problems.push(format!(
                        "covered triangle {i} {d:?}: cover by its discs undecided after {pieces} pieces"
                    )),
                }
            }
        } else if cells.triangle_comp[i].is_none() && !cells.void[i] {
            problems.push(format!("free triangle {i} has no component"));
        }
    }
    let comp_of = |f: Option<usize>| -> Option<Option<u32>> {
        match f {
            None => Some(Some(0)),
            Some(t) if cells.covered[t] => None,
            // Void triangles (removed holes) must form whole components of their own: `None`
            // differs from every component.
            Some(t) => Some(cells.triangle_comp[t]),
        }
    };
    for (i, e) in cells.edges.iter().enumerate() {
        if e.blocked {
            continue;
        }
        if let (Some(a), Some(b)) = (comp_of(e.faces[0]), comp_of(e.faces[1])) {
            if a != b {
                problems.push(format!(
                    "unblocked edge {i} joins free cells of components {a:?} and {b:?}"
                ));
            }
        }
    }
    problems
}

/// The full (unpruned) collision discs of the core at orientation `phi` with shrink `shrink`,
/// from the definition (METHOD.md section 2, step 3): for every obstacle disc `(X_j, R_j)` and
/// object disc `(Y_i, r_i)`, the disc centred `X_j - Rot(phi) Y_i` with radius
/// `R_j + r_i - shrink`. Computed here on purpose, apart from the builder's own code.
pub fn full_collision_discs(
    obstacles: &[Disc],
    object: &[Disc],
    phi: f64,
    shrink: f64,
) -> Vec<Disc> {
    let (c, s) = (phi.cos(), phi.sin());
    let mut out = Vec::with_capacity(obstacles.len() * object.len());
    for x in obstacles {
        for y in object {
            let (ry_x, ry_y) = (c * y.x - s * y.y, s * y.x + c * y.y);
            out.push(Disc::new(x.x - ry_x, x.y - ry_y, x.r + y.r - shrink));
        }
    }
    out
}

/// A disc in the checker's R-tree, its envelope grown a little so that rounding of the box
/// never leaves out a disc that reaches a point.
struct DiscEntry(Disc);

impl RTreeObject for DiscEntry {
    type Envelope = AABB<[f64; 2]>;
    fn envelope(&self) -> AABB<[f64; 2]> {
        let d = &self.0;
        let r = d.r.max(0.0) + 1e-12 * (d.x.abs() + d.y.abs() + d.r.abs());
        AABB::from_corners([d.x - r, d.y - r], [d.x + r, d.y + r])
    }
}

/// A spatial index of collision discs (open discs with positive radius).
struct DiscIndex {
    tree: RTree<DiscEntry>,
}

impl DiscIndex {
    fn new(discs: &[Disc]) -> Self {
        DiscIndex {
            tree: RTree::bulk_load(
                discs
                    .iter()
                    .filter(|d| d.r > 0.0)
                    .map(|&d| DiscEntry(d))
                    .collect(),
            ),
        }
    }

    /// The discs whose (grown) boxes meet the box `[lo, hi]`: a superset of those meeting it.
    fn meeting(&self, lo: [f64; 2], hi: [f64; 2]) -> Vec<Disc> {
        self.tree
            .locate_in_envelope_intersecting(&AABB::from_corners(lo, hi))
            .map(|e| e.0)
            .collect()
    }

    fn contains(&self, p: [f64; 2]) -> bool {
        self.tree
            .locate_in_envelope_intersecting(&AABB::from_point(p))
            .any(|e| in_disc(&p2(p), &e.0))
    }
}

/// Outcome of the exact cover test [`triangle_in_union`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cover {
    /// The closed triangle lies in the union of the open discs.
    Covered,
    /// A point of the triangle (a corner or centroid of a piece) outside every disc.
    Free([f64; 2]),
    /// The budget ran out before every piece was shown to lie in one disc.
    Undecided { pieces: usize },
}

/// Subdivision depth limit of [`triangle_in_union`]: pieces are then `2^-46` of the triangle,
/// near the rounding margin.
pub const COVER_MAX_DEPTH: u32 = 46;
/// Piece budget of [`triangle_in_union`] per triangle.
pub const COVER_MAX_PIECES: usize = 1 << 16;
/// Rounding margin of [`triangle_in_union`] in units of `f64::EPSILON` times the coordinate
/// magnitude: it exceeds the drift of the rounded midpoints (at most half an ulp per level,
/// so `COVER_MAX_DEPTH / 2` ulps) plus the rounding of the distance test.
const COVER_MARGIN_ULPS: f64 = 128.0;

fn bbox(t: &[[f64; 2]; 3]) -> ([f64; 2], [f64; 2]) {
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

/// Whether the open disc may meet the box (conservative: `true` when in doubt).
fn disc_meets_box(d: &Disc, lo: [f64; 2], hi: [f64; 2]) -> bool {
    let dx = (lo[0] - d.x).max(0.0).max(d.x - hi[0]);
    let dy = (lo[1] - d.y).max(0.0).max(d.y - hi[1]);
    let r = d.r * (1.0 + 1e-12) + 1e-12 * (d.x.abs() + d.y.abs());
    let d2 = dx * dx + dy * dy;
    d2.is_nan() || d2 < r * r
}

/// Whether the closed triangle `t` lies in the union of the open `discs`, decided by recursive
/// subdivision: a piece is done when one disc, shrunk by a rounding margin, holds its three
/// corners (a disc is convex, so it then holds the piece, and the margin covers the drift of
/// the rounded midpoints). A corner or centroid of a piece outside every disc is a free point
/// of the triangle; when [`COVER_MAX_DEPTH`] or [`COVER_MAX_PIECES`] is reached first, the
/// answer is [`Cover::Undecided`]. Sound: [`Cover::Covered`] only when the cover is proved.
/// Non-finite input is never covered.
pub fn triangle_in_union(t: &[[f64; 2]; 3], discs: &[Disc]) -> Cover {
    if t.iter().flatten().any(|v| !v.is_finite()) {
        return Cover::Free(t[0]);
    }
    let scale = t
        .iter()
        .map(|p| p[0].abs().max(p[1].abs()))
        .fold(0.0, f64::max);
    let (lo, hi) = bbox(t);
    let cand: Vec<Disc> = discs
        .iter()
        .filter(|d| d.r > 0.0 && d.x.is_finite() && d.y.is_finite() && d.r.is_finite())
        .filter(|d| disc_meets_box(d, lo, hi))
        .copied()
        .collect();
    // Shrunk radius of each candidate (`<= 0`: it holds no piece for certain).
    let shrunk: Vec<f64> = cand
        .iter()
        .map(|d| d.r - COVER_MARGIN_ULPS * f64::EPSILON * (scale + d.x.abs() + d.y.abs() + d.r))
        .collect();
    let d2 = |d: &Disc, q: &[f64; 2]| (q[0] - d.x).powi(2) + (q[1] - d.y).powi(2);
    let mut stack: Vec<([[f64; 2]; 3], u32, Vec<usize>)> = vec![(*t, 0, (0..cand.len()).collect())];
    let mut pieces = 0usize;
    while let Some((p, depth, ids)) = stack.pop() {
        pieces += 1;
        let held = ids.iter().any(|&i| {
            let lim = shrunk[i];
            lim > 0.0 && p.iter().all(|q| d2(&cand[i], q) < lim * lim)
        });
        if held {
            continue;
        }
        let centroid = [
            (p[0][0] + p[1][0] + p[2][0]) / 3.0,
            (p[0][1] + p[1][1] + p[2][1]) / 3.0,
        ];
        for q in [p[0], p[1], p[2], centroid] {
            if !ids
                .iter()
                .any(|&i| d2(&cand[i], &q) < cand[i].r * cand[i].r)
            {
                return Cover::Free(q);
            }
        }
        if depth >= COVER_MAX_DEPTH || pieces >= COVER_MAX_PIECES {
            return Cover::Undecided { pieces };
        }
        // Midpoints are computed symmetrically, so neighbouring pieces share them exactly.
        let mid = |a: [f64; 2], b: [f64; 2]| [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        let (ab, bc, ca) = (mid(p[0], p[1]), mid(p[1], p[2]), mid(p[2], p[0]));
        for c in [[p[0], ab, ca], [ab, p[1], bc], [ca, bc, p[2]], [ab, bc, ca]] {
            let (lo, hi) = bbox(&c);
            let sub: Vec<usize> = ids
                .iter()
                .copied()
                .filter(|&i| disc_meets_box(&cand[i], lo, hi))
                .collect();
            stack.push((c, depth + 1, sub));
        }
    }
    Cover::Covered
}

/// Problems with the removed (void) triangles and hole witnesses of `cells` (slice `k`)
/// against the reference discs `full` (the slice's full collision set): every void triangle
/// must lie in the union of `full` ([`triangle_in_union`]; a free point and an undecided cover
/// are both problems), and every hole witness outside every triangulated disc and inside
/// `full`. This covers both kinds of removed components: holes (with a witness) and components
/// removed as lying in the union of their discs (without one); both are `void` in the cells.
pub fn check_void_against(k: usize, cells: &SliceCells, full: &[Disc]) -> Vec<String> {
    let mut problems = Vec::new();
    if !cells.void.iter().any(|&v| v) && cells.holes.is_empty() {
        return problems;
    }
    let index = DiscIndex::new(full);
    for (i, tri) in cells.triangles.iter().enumerate() {
        if !cells.void[i] {
            continue;
        }
        if cells.covered[i] || cells.triangle_comp[i].is_some() {
            problems.push(format!(
                "slice {k}: void triangle {i} is also covered or has a component"
            ));
        }
        let corners = tri.map(|v| [cells.discs[v].x, cells.discs[v].y]);
        let (lo, hi) = bbox(&corners);
        match triangle_in_union(&corners, &index.meeting(lo, hi)) {
            Cover::Covered => {}
            Cover::Free(q) => problems.push(format!(
                "slice {k}: void triangle {i} {corners:?} has a free point {q:?}: a free region was removed"
            )),
            Cover::Undecided { pieces } => problems.push(format!(
                "slice {k}: void triangle {i} {corners:?}: cover by the full collision discs undecided after {pieces} pieces"
            )),
        }
    }
    for w in &cells.holes {
        let p = P2::new(w[0], w[1]);
        if let Some(d) = cells.discs.iter().find(|d| in_disc(&p, d)) {
            problems.push(format!(
                "slice {k}: hole witness {w:?} inside a triangulated disc {d:?}"
            ));
        }
        if !index.contains(*w) {
            problems.push(format!(
                "slice {k}: hole witness {w:?} is not in the collision set: a free region was removed"
            ));
        }
    }
    problems
}

/// Number of components of the void triangles under adjacency through unblocked edges.
fn void_components(cells: &SliceCells) -> usize {
    let n = cells.triangles.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    for e in &cells.edges {
        if e.blocked {
            continue;
        }
        if let [Some(a), Some(b)] = e.faces {
            if cells.void[a] && cells.void[b] {
                let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
                parent[ra] = rb;
            }
        }
    }
    (0..n)
        .filter(|&i| cells.void[i] && root(&mut parent, i) == i)
        .count()
}

/// Problems with the components removed from slice `k` (boundary pruning: holes, and
/// components lying in the union of their discs): [`check_void_against`] with the slice's full
/// collision discs computed here ([`full_collision_discs`]), and the count of removed
/// components against the solution's record.
pub fn check_holes(sol: &SliceSolution, k: usize) -> Vec<String> {
    let Ok(cells) = sol.slice_cells(k) else {
        return vec![format!("slice {k} does not rebuild")];
    };
    let mut problems = Vec::new();
    let removed = void_components(&cells);
    if removed != sol.slice_free(k).holes {
        problems.push(format!(
            "slice {k}: {removed} void components in the cells, {} removed in the solution",
            sol.slice_free(k).holes
        ));
    }
    if !cells.void.iter().any(|&v| v) && cells.holes.is_empty() {
        return problems;
    }
    let sl = sol.partition().slices[k];
    let full = full_collision_discs(&sol.obstacles, &sol.object, sl.phi, sol.partition().shrink);
    problems.extend(check_void_against(k, &cells, &full));
    problems
}

fn p2(p: [f64; 2]) -> P2 {
    P2::new(p[0], p[1])
}

fn point_in_closed_triangle(p: &P2, t: &[[f64; 2]; 3]) -> bool {
    let o: Vec<f64> = (0..3)
        .map(|i| orient(&p2(t[i]), &p2(t[(i + 1) % 3]), p))
        .collect();
    o.iter().all(|&x| x >= 0.0) || o.iter().all(|&x| x <= 0.0)
}

/// Closed triangles intersect: an edge crossing, or a vertex of one inside the other.
fn overlap_brute(a: &[[f64; 2]; 3], b: &[[f64; 2]; 3]) -> bool {
    for i in 0..3 {
        for j in 0..3 {
            if segments_intersect(
                &p2(a[i]),
                &p2(a[(i + 1) % 3]),
                &p2(b[j]),
                &p2(b[(j + 1) % 3]),
            ) {
                return true;
            }
        }
    }
    point_in_closed_triangle(&p2(a[0]), b) || point_in_closed_triangle(&p2(b[0]), a)
}

fn triangle_discs(t: &super::cells::FreeTriangle) -> impl Iterator<Item = Disc> + '_ {
    (0..3).map(|k| Disc::new(t.p[k][0], t.p[k][1], t.rad[k]))
}

/// The convex hull of `pts` cut into triangles (a fan), degenerate ones for a segment or a
/// point: pieces whose union is the hull. Andrew's monotone chain, written here apart from the
/// builder.
fn hull_pieces(pts: &[P2]) -> Vec<[[f64; 2]; 3]> {
    let mut v: Vec<[f64; 2]> = pts.iter().map(|p| [p.x, p.y]).collect();
    v.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    v.dedup();
    if v.len() <= 2 {
        let a = v[0];
        let b = *v.last().unwrap_or(&a);
        return vec![[a, b, b]];
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| orient(&p2(o), &p2(a), &p2(b));
    let mut hull: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(v.iter())
        } else {
            Box::new(v.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    if hull.len() < 3 {
        // Collinear: the extreme points span the segment.
        return vec![[v[0], v[v.len() - 1], v[v.len() - 1]]];
    }
    (1..hull.len() - 1)
        .map(|i| [hull[0], hull[i], hull[i + 1]])
        .collect()
}

/// Whether the common part of the two triangles lies in the union of their six discs (the
/// builder skips joining such pairs: that part is in collision at the shared orientation).
/// Checked apart from the builder's clipping and contact rules: the common part is the convex
/// hull of the vertices of each triangle inside the other and the crossings of their edges
/// (a polygon, a segment or a point), and the exact cover test must prove every piece of it.
fn overlap_covered(t: &super::cells::FreeTriangle, u: &super::cells::FreeTriangle) -> bool {
    let discs: Vec<Disc> = triangle_discs(t).chain(triangle_discs(u)).collect();
    let mut pts: Vec<P2> = Vec::new();
    for (a, b) in [(t, u), (u, t)] {
        for v in &a.p {
            if point_in_closed_triangle(&p2(*v), &b.p) {
                pts.push(p2(*v));
            }
        }
    }
    for i in 0..3 {
        let (a0, a1) = (t.p[i], t.p[(i + 1) % 3]);
        for j in 0..3 {
            let (b0, b1) = (u.p[j], u.p[(j + 1) % 3]);
            let d = [a1[0] - a0[0], a1[1] - a0[1]];
            let e = [b1[0] - b0[0], b1[1] - b0[1]];
            let den = d[0] * e[1] - d[1] * e[0];
            if den == 0.0 {
                continue;
            }
            let w = [b0[0] - a0[0], b0[1] - a0[1]];
            let s = (w[0] * e[1] - w[1] * e[0]) / den;
            let r = (w[0] * d[1] - w[1] * d[0]) / den;
            if (-1e-9..=1.0 + 1e-9).contains(&s) && (-1e-9..=1.0 + 1e-9).contains(&r) {
                pts.push(P2::new(a0[0] + s * d[0], a0[1] + s * d[1]));
            }
        }
    }
    !pts.is_empty()
        && hull_pieces(&pts)
            .iter()
            .all(|piece| matches!(triangle_in_union(piece, &discs), Cover::Covered))
}

/// Whether a free triangle that is not inside the other slice's open hull may stay apart from
/// infinity (the builder's hull-contact skip): it lies in the closed hull, and its part on the
/// hull's boundary (vertices, or edges along a hull edge's line) is proved inside its own three
/// discs by the exact cover test.
fn outer_contact_covered(t: &super::cells::FreeTriangle, hull: &[[f64; 2]]) -> bool {
    let n = hull.len();
    if n < 3 {
        return false;
    }
    let discs: Vec<Disc> = triangle_discs(t).collect();
    for i in 0..n {
        let (a, b) = (p2(hull[i]), p2(hull[(i + 1) % n]));
        let o = t.p.map(|v| orient(&a, &b, &p2(v)));
        if o.iter().any(|&x| x < 0.0) {
            return false;
        }
        let on: Vec<[f64; 2]> = (0..3).filter(|&k| o[k] == 0.0).map(|k| t.p[k]).collect();
        let piece = match on.len() {
            0 => continue,
            1 => [on[0]; 3],
            2 => [on[0], on[1], on[1]],
            _ => return false,
        };
        if !matches!(triangle_in_union(&piece, &discs), Cover::Covered) {
            return false;
        }
    }
    true
}

fn strictly_inside_hull(p: &P2, hull: &[[f64; 2]]) -> bool {
    hull.len() >= 3
        && (0..hull.len()).all(|i| orient(&p2(hull[i]), &p2(hull[(i + 1) % hull.len()]), p) > 0.0)
}

/// Problems with the connectivity graph: overlapping free triangles of adjacent slices in
/// different components, triangles meeting the other slice's outer face (outside its open
/// hull) not joined to infinity, and outer faces not at infinity. Brute force over all
/// triangle pairs: for test-sized scenes.
pub fn check_graph(sol: &SliceSolution) -> Vec<String> {
    let mut problems = Vec::new();
    let s = sol.slice_count();
    for k in 0..s {
        if sol.global_component(k, 0) != sol.infinity() {
            problems.push(format!("slice {k}: outer face not at infinity"));
        }
    }
    let mut pairs: Vec<(usize, usize)> = (0..s).map(|k| (k, (k + 1) % s)).collect();
    if s < 2 {
        pairs.clear();
    }
    for (k, l) in pairs {
        for (a, b) in [(k, l), (l, k)] {
            let (fa, fb) = (sol.slice_free(a), sol.slice_free(b));
            for t in &fa.triangles {
                let ga = sol.global_component(a, t.comp);
                let meets_outer = t.p.iter().any(|&v| !strictly_inside_hull(&p2(v), &fb.hull));
                if meets_outer && ga != sol.infinity() && !outer_contact_covered(t, &fb.hull) {
                    problems.push(format!(
                        "slice {a} triangle {:?} meets slice {b}'s outer face but component {ga} is not infinity",
                        t.p
                    ));
                }
                for u in &fb.triangles {
                    let gb = sol.global_component(b, u.comp);
                    if ga != gb && overlap_brute(&t.p, &u.p) && !overlap_covered(t, u) {
                        problems.push(format!(
                            "slices {a}/{b}: overlapping free triangles {:?} / {:?} in components {ga} / {gb}",
                            t.p, u.p
                        ));
                    }
                }
            }
        }
    }
    problems
}

/// What [`check_collisions_counted`] sampled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CollisionCounts {
    pub samples: usize,
    /// Samples placed near an obstacle disc's boundary.
    pub near: usize,
    /// Samples the ball model calls in collision (`signed_distance < 0`).
    pub ball_collision: usize,
    /// Samples with ball-model clearance at least `tol` (must not answer `collision`).
    pub ball_free: usize,
    /// Samples the solution located as `collision`.
    pub located_collision: usize,
}

/// Problems with `collision` answers, both ways: random poses (seeded) that the solution calls
/// collision although their ball-model clearance is at least `tol` (the solution's absolute
/// tolerance: a pose closer than that to contact may answer either way), and poses in
/// ball-model collision that the solution places in a free component. Half of the samples are
/// uniform in `bounds`, half near the obstacles (an object disc placed about its own radius
/// from an obstacle disc's boundary), so that both directions are exercised.
pub fn check_collisions(
    sol: &SliceSolution,
    obstacles: &[Disc],
    object: &[Disc],
    bounds: [f64; 4],
    samples: usize,
    seed: u64,
    tol: f64,
) -> Vec<String> {
    check_collisions_counted(sol, obstacles, object, bounds, samples, seed, tol).0
}

/// [`check_collisions`] with the counts of what it sampled.
pub fn check_collisions_counted(
    sol: &SliceSolution,
    obstacles: &[Disc],
    object: &[Disc],
    bounds: [f64; 4],
    samples: usize,
    seed: u64,
    tol: f64,
) -> (Vec<String>, CollisionCounts) {
    let ball = BallModel::from_discs(obstacles.to_vec(), object.to_vec());
    collision_problems(
        |p| sol.locate(p),
        &ball,
        obstacles,
        object,
        bounds,
        samples,
        seed,
        tol,
    )
}

/// The core of [`check_collisions_counted`], for any locator.
#[allow(clippy::too_many_arguments)]
fn collision_problems(
    locate: impl Fn(&Pose) -> Location,
    ball: &BallModel,
    obstacles: &[Disc],
    object: &[Disc],
    bounds: [f64; 4],
    samples: usize,
    seed: u64,
    tol: f64,
) -> (Vec<String>, CollisionCounts) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut problems = Vec::new();
    let mut counts = CollisionCounts::default();
    let uniform = |rng: &mut rand_chacha::ChaCha8Rng, lo: f64, hi: f64| {
        if lo < hi {
            rng.random_range(lo..hi)
        } else {
            lo
        }
    };
    for s in 0..samples {
        let theta = rng.random_range(0.0..std::f64::consts::TAU);
        let near = s % 2 == 1 && !obstacles.is_empty() && !object.is_empty();
        let pose = if near {
            // Object disc i at distance R_j + r_i + u from obstacle centre X_j, |u| < r_i.
            let o = obstacles[rng.random_range(0..obstacles.len())];
            let y = object[rng.random_range(0..object.len())];
            let a = rng.random_range(0.0..std::f64::consts::TAU);
            let dist = (o.r + y.r + y.r.max(1e-9) * rng.random_range(-1.0..1.0)).max(0.0);
            let (c, sn) = (theta.cos(), theta.sin());
            let (ry_x, ry_y) = (c * y.x - sn * y.y, sn * y.x + c * y.y);
            counts.near += 1;
            Pose::new(
                o.x + dist * a.cos() - ry_x,
                o.y + dist * a.sin() - ry_y,
                theta,
            )
        } else {
            Pose::new(
                uniform(&mut rng, bounds[0], bounds[2]),
                uniform(&mut rng, bounds[1], bounds[3]),
                theta,
            )
        };
        counts.samples += 1;
        let sd = ball.signed_distance(&pose);
        let loc = locate(&pose);
        let called_collision = loc == Location::Collision;
        counts.located_collision += usize::from(called_collision);
        if sd < 0.0 {
            counts.ball_collision += 1;
            if !called_collision {
                problems.push(format!(
                    "pose {pose:?} is in collision (clearance {sd}) but located in {loc:?}"
                ));
            }
        } else if sd >= tol {
            counts.ball_free += 1;
            if called_collision {
                problems.push(format!(
                    "pose {pose:?} called collision but is free (clearance {sd} >= tol {tol})"
                ));
            }
        }
    }
    (problems, counts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;
    use std::collections::BTreeMap;

    fn scene(obstacles: Vec<Disc>, object: Vec<Disc>) -> Scene {
        Scene::discs_only("check-unit", obstacles, object, &[])
    }

    fn bar(n: usize) -> Vec<Disc> {
        (0..n)
            .map(|k| Disc::new(2.0 * k as f64, 0.0, 1.0))
            .collect()
    }

    /// A ring of overlapping discs around the origin with four gaps of 0.9 (cages a 5-disc
    /// bar; same as `tests/slice_method.rs`).
    fn ring() -> Vec<Disc> {
        let (radius, r_ring, gaps, gap): (f64, f64, usize, f64) = (12.0, 1.5, 4, 0.9);
        let gap_angle = 2.0 * ((2.0 * r_ring + gap) / (2.0 * radius)).asin();
        let mut out = Vec::new();
        for g in 0..gaps {
            let a0 = std::f64::consts::TAU * g as f64 / gaps as f64 + 0.5 * gap_angle;
            let a1 = std::f64::consts::TAU * (g + 1) as f64 / gaps as f64 - 0.5 * gap_angle;
            let n = (((a1 - a0) * radius) / (0.8 * r_ring)).ceil() as usize;
            for k in 0..=n {
                let a = a0 + (a1 - a0) * k as f64 / n as f64;
                out.push(Disc::new(radius * a.cos(), radius * a.sin(), r_ring));
            }
        }
        out
    }

    /// Thick walls of overlapping discs around a room: boundary pruning leaves holes.
    fn walled() -> Vec<Disc> {
        let mut discs = Vec::new();
        for i in 0..22 {
            for j in 0..22 {
                let (x, y) = (i as f64 * 1.5, j as f64 * 1.5);
                let in_room = (9.0..23.0).contains(&x) && (9.0..23.0).contains(&y);
                if !in_room {
                    discs.push(Disc::new(x, y, 1.2));
                }
            }
        }
        discs
    }

    fn build(s: &Scene) -> SliceSolution {
        crate::slice::build_slice_solution(s, &BTreeMap::new(), 2).unwrap()
    }

    fn tol(s: &Scene) -> f64 {
        crate::slice::SliceMethod::settings(s, &BTreeMap::new())
            .unwrap()
            .tol
    }

    fn equilateral() -> [[f64; 2]; 3] {
        [[0.0, 0.0], [1.0, 0.0], [0.5, 3f64.sqrt() / 2.0]]
    }

    fn vertex_discs(t: &[[f64; 2]; 3], r: f64) -> Vec<Disc> {
        t.iter().map(|p| Disc::new(p[0], p[1], r)).collect()
    }

    #[test]
    fn full_discs_follow_the_definition() {
        let obstacles = [Disc::new(1.0, 2.0, 3.0)];
        let object = [Disc::new(1.0, 0.0, 0.5), Disc::new(0.0, 2.0, 0.25)];
        let d = full_collision_discs(&obstacles, &object, std::f64::consts::FRAC_PI_2, 0.1);
        assert_eq!(d.len(), 2);
        // Rot(pi/2) (1, 0) = (0, 1); Rot(pi/2) (0, 2) = (-2, 0).
        for (got, want) in d.iter().zip([(1.0, 1.0, 3.4), (3.0, 2.0, 3.15)]) {
            assert!((got.x - want.0).abs() < 1e-12, "{got:?}");
            assert!((got.y - want.1).abs() < 1e-12, "{got:?}");
            assert!((got.r - want.2).abs() < 1e-12, "{got:?}");
        }
        // The builder's discs are the same set (cross-check only: the checker never uses them).
        let s = scene(ring(), bar(5));
        for phi in [0.0, 0.3, 2.0, 5.5] {
            let mine = full_collision_discs(&s.obstacles.discs, &s.object.discs, phi, 0.2);
            let theirs =
                super::super::cells::collision_discs(&s.obstacles.discs, &s.object.discs, phi, 0.2);
            assert_eq!(mine.len(), theirs.len());
            for (a, b) in mine.iter().zip(&theirs) {
                assert!((a.x - b.x).abs() < 1e-12 && (a.y - b.y).abs() < 1e-12);
                assert!((a.r - b.r).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn cover_test_accepts_a_three_disc_cover_and_rejects_a_gap() {
        let t = equilateral();
        // Circumradius 1 / sqrt(3) = 0.577: radius 0.6 covers, 0.55 leaves the middle free.
        assert_eq!(
            triangle_in_union(&t, &vertex_discs(&t, 0.6)),
            Cover::Covered
        );
        match triangle_in_union(&t, &vertex_discs(&t, 0.55)) {
            Cover::Free(q) => {
                assert!(vertex_discs(&t, 0.55).iter().all(|d| !in_disc(&p2(q), d)));
                assert!(point_in_closed_triangle(&p2(q), &t));
            }
            other => panic!("gap not found: {other:?}"),
        }
        // Barely covered (by 1e-9 of the radius): still proved.
        let rc = 1.0 / 3f64.sqrt();
        assert_eq!(
            triangle_in_union(&t, &vertex_discs(&t, rc * (1.0 + 1e-9))),
            Cover::Covered
        );
        // Covered by less than the rounding margin: undecided, never "covered".
        assert!(matches!(
            triangle_in_union(&t, &vertex_discs(&t, rc * (1.0 + 1e-15))),
            Cover::Undecided { .. }
        ));
        // Exactly the circumradius: the circumcentre is on all three circles, so free.
        assert!(!matches!(
            triangle_in_union(&t, &vertex_discs(&t, rc)),
            Cover::Covered
        ));
        // One big disc covers; discs elsewhere do not; no discs: free.
        assert_eq!(
            triangle_in_union(&t, &[Disc::new(0.5, 0.3, 0.8)]),
            Cover::Covered
        );
        assert!(matches!(
            triangle_in_union(&t, &[Disc::new(5.0, 5.0, 1.0)]),
            Cover::Free(_)
        ));
        assert!(matches!(triangle_in_union(&t, &[]), Cover::Free(_)));
        // A triangle sticking out of two discs that cover its base.
        let tall = [[0.0, 0.0], [1.0, 0.0], [0.5, 2.0]];
        let base = [Disc::new(0.0, 0.0, 0.8), Disc::new(1.0, 0.0, 0.8)];
        assert!(matches!(triangle_in_union(&tall, &base), Cover::Free(_)));
        // A cover made of many small discs (no three-disc structure) is proved too.
        let mut grid = Vec::new();
        for i in -2..=22 {
            for j in -2..=20 {
                grid.push(Disc::new(0.05 * i as f64, 0.05 * j as f64, 0.05));
            }
        }
        assert_eq!(triangle_in_union(&t, &grid), Cover::Covered);
        // A hair-thin gap (1e-6 wide) between two nearly flat discs is found.
        let split = [
            Disc::new(-1e3, 0.4, 1e3 + 0.4),
            Disc::new(1e3 + 1.0, 0.4, 1e3 + 0.6 - 1e-6),
        ];
        assert!(!matches!(
            triangle_in_union(&[[0.0, 0.0], [1.0, 0.0], [0.5, 0.8]], &split),
            Cover::Covered
        ));
        // Non-finite corners are never covered.
        assert!(!matches!(
            triangle_in_union(
                &[[f64::NAN, 0.0], [1.0, 0.0], [0.5, 0.8]],
                &[Disc::new(0.0, 0.0, 9.0)]
            ),
            Cover::Covered
        ));
    }

    #[test]
    fn cover_test_is_translation_invariant_far_from_the_origin() {
        // An obtuse triangle of a slice at offset 1e9 whose long edge is not covered (its
        // middle is 0.0165 outside all three discs): the cover test must say so there as well
        // as at the origin.
        let p = [
            [1000000000.0581218, 999999998.9271945],
            [1000000000.5395094, 999999999.0977509],
            [999999999.9598883, 1000000000.926783],
        ];
        let r = 0.9754587714770877;
        for off in [0.0, 1e9] {
            let q = p.map(|v| [v[0] - off, v[1] - off]);
            let discs = vertex_discs(&q, r);
            assert!(
                matches!(triangle_in_union(&q, &discs), Cover::Free(_)),
                "offset {off}"
            );
            // Slightly larger discs cover it, at both offsets.
            let discs = vertex_discs(&q, r + 0.05);
            assert_eq!(
                triangle_in_union(&q, &discs),
                Cover::Covered,
                "offset {off}"
            );
        }
    }

    /// Cells holding one void triangle (the equilateral one) and its vertex discs.
    fn one_void_triangle(hole: Option<[f64; 2]>) -> SliceCells {
        let t = equilateral();
        SliceCells {
            discs: vertex_discs(&t, 0.3),
            triangles: vec![[0, 1, 2]],
            covered: vec![false],
            triangle_comp: vec![None],
            void: vec![true],
            holes: hole.into_iter().collect(),
            edges: vec![],
            n_comps: 1,
        }
    }

    #[test]
    fn void_check_needs_the_reference_to_cover_every_void_triangle() {
        let t = equilateral();
        let w = [0.5, 0.3];
        let cells = one_void_triangle(Some(w));
        // Reference: the vertex discs plus a disc over the middle.
        let mut good = vertex_discs(&t, 0.3);
        good.push(Disc::new(0.5, 0.29, 0.45));
        assert!(check_void_against(0, &cells, &good).is_empty());
        // Without the middle disc the triangle sticks out (and the witness is free).
        let bad = check_void_against(0, &cells, &vertex_discs(&t, 0.3));
        assert!(bad.iter().any(|p| p.contains("free point")), "{bad:?}");
        assert!(bad.iter().any(|p| p.contains("witness")), "{bad:?}");
        // A middle disc that covers the witness but not a corner region: still caught.
        let mut partial = vertex_discs(&t, 0.3);
        partial.push(Disc::new(0.5, 0.3, 0.2));
        let bad = check_void_against(0, &cells, &partial);
        assert_eq!(bad.len(), 1, "{bad:?}");
        assert!(bad[0].contains("free point"), "{bad:?}");
        // Empty reference: everything is free.
        assert!(!check_void_against(0, &cells, &[]).is_empty());
        // A witness inside a triangulated disc is a problem too.
        let inside = one_void_triangle(Some([0.1, 0.05]));
        let p = check_void_against(0, &inside, &good);
        assert!(p.iter().any(|p| p.contains("triangulated disc")), "{p:?}");
    }

    #[test]
    fn hole_check_passes_a_build_and_fails_a_wrong_reference() {
        let s = scene(walled(), bar(5));
        let sol = build(&s);
        let mut slices_with_holes = 0;
        let mut wrong_caught = 0;
        for k in (0..sol.slice_count()).step_by(3) {
            let problems = check_holes(&sol, k);
            assert!(problems.is_empty(), "slice {k}: {problems:#?}");
            let cells = sol.slice_cells(k).unwrap();
            if cells.holes.is_empty() {
                continue;
            }
            slices_with_holes += 1;
            // The triangulated (pruned) discs as the reference: the holes are free there.
            let wrong = check_void_against(k, &cells, &sol.slice_discs(k));
            wrong_caught += usize::from(wrong.iter().any(|p| p.contains("void triangle")));
        }
        assert!(slices_with_holes > 0, "the walls left no holes");
        assert_eq!(wrong_caught, slices_with_holes);
    }

    #[test]
    fn cells_check_catches_tampered_cells() {
        let s = scene(ring(), bar(5));
        let sol = build(&s);
        let cells = sol.slice_cells(0).unwrap();
        assert!(check_cells(&cells, 12).is_empty());
        // Every free triangle claimed covered: the room's triangles are not.
        let mut t = cells.clone();
        for i in 0..t.covered.len() {
            if !t.covered[i] {
                t.covered[i] = true;
                t.triangle_comp[i] = None;
            }
        }
        let p = check_cells(&t, 12);
        assert!(p.iter().any(|p| p.contains("covered triangle")), "{p:?}");
        // An unblocked edge too long for its discs claimed blocked.
        let mut t = cells.clone();
        let long = t
            .edges
            .iter()
            .position(|e| {
                let (a, b) = (t.discs[e.a], t.discs[e.b]);
                !e.blocked && ((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt() > a.r + b.r
            })
            .expect("a long unblocked edge");
        t.edges[long].blocked = true;
        let p = check_cells(&t, 12);
        assert!(p.iter().any(|p| p.contains("blocked edge")), "{p:?}");
    }

    #[test]
    fn graph_check_catches_a_split_component() {
        let s = scene(ring(), bar(5));
        let mut sol = build(&s);
        assert!(check_graph(&sol).is_empty());
        let room = match sol.locate(&Pose::new(0.0, 0.0, 0.0)) {
            Location::Component(c) => c,
            Location::Collision => panic!("room centre in collision"),
        };
        assert_ne!(room, sol.infinity());
        // Slice 0's part of the room becomes a component of its own.
        let k = sol.partition().slice_of(0.0);
        let fresh = sol.n_components;
        for c in 0..sol.slices[k].n_comps as usize {
            if sol.global[sol.offsets[k] + c] == room {
                sol.global[sol.offsets[k] + c] = fresh;
            }
        }
        let p = check_graph(&sol);
        assert!(
            p.iter().any(|p| p.contains("overlapping free triangles")),
            "{p:?}"
        );
        // Slice 0's outer face off infinity.
        sol.global[sol.offsets[k]] = fresh + 1;
        let p = check_graph(&sol);
        assert!(p.iter().any(|p| p.contains("outer face")), "{p:?}");
    }

    #[test]
    fn collision_check_runs_both_ways_and_catches_wrong_answers() {
        let s = scene(ring(), bar(5));
        let sol = build(&s);
        let tol = tol(&s);
        let (obs, obj) = (&s.obstacles.discs, &s.object.discs);
        let b = s.bounds.to_array();
        let (p, counts) = check_collisions_counted(&sol, obs, obj, b, 2000, 5, tol);
        assert!(p.is_empty(), "{:#?}", &p[..p.len().min(5)]);
        assert_eq!(counts.samples, 2000);
        assert_eq!(counts.near, 1000);
        assert!(counts.ball_collision > 200, "{counts:?}");
        assert!(counts.ball_free > 200, "{counts:?}");
        assert!(
            counts.located_collision >= counts.ball_collision,
            "{counts:?}"
        );
        let ball = BallModel::from_discs(obs.clone(), obj.clone());
        // A locator that never answers collision, and one that always does.
        let (p, _) =
            collision_problems(|_| Location::Component(0), &ball, obs, obj, b, 400, 5, tol);
        assert!(p.iter().any(|p| p.contains("is in collision")), "{p:?}");
        assert!(!p.iter().any(|p| p.contains("called collision")));
        let (p, _) = collision_problems(|_| Location::Collision, &ball, obs, obj, b, 400, 5, tol);
        assert!(p.iter().any(|p| p.contains("called collision")), "{p:?}");
        assert!(!p.iter().any(|p| p.contains("is in collision")));
        // Poses in the tolerance band may answer either way.
        let band = |pose: &Pose| {
            let sd = ball.signed_distance(pose);
            if (0.0..tol).contains(&sd) || sd < 0.0 {
                Location::Collision
            } else {
                sol.locate(pose)
            }
        };
        let (p, _) = collision_problems(band, &ball, obs, obj, b, 400, 5, tol);
        assert!(p.is_empty(), "{p:?}");
    }
}
