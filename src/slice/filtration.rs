//! The slice method's delta-filtration (METHOD.md section 3, "Narrow passages"): one build
//! answers, for every pair of probes, the largest delta at which the approximation of the
//! object grown by delta (discs `r_i + delta`) still connects them, a certified upper bound on
//! the width of the widest passage between them.
//!
//! The Delaunay triangulation of a slice does not depend on delta; only the decisions on it
//! do, each monotonically:
//! - an edge is blocked at delta iff `|a - b| < rad_a + rad_b + 2 delta - tol`, so it is
//!   passable for `delta <= t_e = (|a - b| - rad_a - rad_b + tol) / 2`;
//! - a triangle dies (is covered) once at most one of its edges is unblocked and its three
//!   grown discs cover it (the build's rule, `cells::cell_covered`). With one radius the
//!   cover test is exact: the farthest point of the triangle from its vertices is `F` away
//!   (circumradius when acute; otherwise the crossing of a short edge's bisector with the long
//!   edge), so the death threshold is `max(F - rad + tol, t_e of the middle edge)`. With
//!   unequal radii it is found by bisection on the general cover test (the upper end, where
//!   the cover was proved, is kept: covered at delta stays covered for every larger delta);
//! - a cross-slice join of two overlapping free triangles lives while both do and the
//!   overlap is not covered by their six grown discs (the skip of METHOD.md 5b, bisected
//!   the same way); a triangle meeting the other slice's outer region joins infinity while it
//!   lives and its hull contact is not covered.
//!
//! Every threshold is rounded up (a join that lives longer over-connects, which is sound).
//! Each slice keeps only its maximum spanning forest (an edge that is not in the forest of a
//! subgraph is the weakest edge of a cycle, so it is in no maximum spanning forest of the
//! whole graph); each pair of adjacent slices runs Kruskal on the two forests and its
//! candidate joins in decreasing threshold order, and tests a candidate's overlap exactly only
//! when its ends are not yet connected. A global Kruskal over every kept edge and the probes
//! then gives every pair's width bound, and the edge that decided it (the bottleneck).
//!
//! Pruning stays valid for every delta >= 0 (a buried disc stays buried when all grow), and
//! holes removed at delta = 0 stay inside the collision set, so the build at delta = 0 is the
//! right one to filter.

use super::cells::{triangle_covered, Built, FreeTriangle, SliceFree, VOID};
use super::graph::{
    hull_contact_covered, inside_open_hull_fast, join_threshold, tri_box, triangle_tree,
    triangles_overlap, TriEntry,
};
use super::solution::SliceSolution;
use crate::geometry::{wrap_angle, Pose};
use rstar::{RTree, AABB};
use spade::Triangulation;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::sync::OnceLock;

/// The outer face (infinity) as a local node of one slice.
pub const OUTER: u32 = u32::MAX;

/// Bisection steps of the thresholds found by bisection (relative precision 2^-24 of the
/// bracket; the kept end is the certified one).
const BISECT_STEPS: usize = 16;

/// What decided a threshold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A Delaunay edge between two free cells (or a hull edge) becomes blocked.
    Edge,
    /// A free triangle dies (its grown discs cover it).
    Triangle,
    /// A cross-slice join ends (one of its triangles dies, or its overlap gets covered).
    Join,
    /// A probe's own clearance.
    Probe,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Edge => "edge",
            Kind::Triangle => "triangle",
            Kind::Join => "join",
            Kind::Probe => "probe",
        }
    }
}

/// An edge of a slice's forest: local free-triangle indices (or [`OUTER`]), its threshold,
/// what decided it and where.
#[derive(Clone, Copy, Debug)]
pub struct FEdge {
    pub a: u32,
    pub b: u32,
    pub t: f64,
    pub kind: Kind,
    pub at: [f64; 2],
}

/// One slice's thresholds: per free triangle (in `SliceFree::triangles` order) its death
/// threshold and a point inside it, and the slice's maximum spanning forest.
#[derive(Clone, Debug, Default)]
pub struct SliceFiltration {
    pub t_tri: Vec<f64>,
    pub place: Vec<[f64; 2]>,
    pub edges: Vec<FEdge>,
}

#[inline]
fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Rounds a threshold computed from quantities of size `scale` up by more than its rounding.
#[inline]
fn up(t: f64, scale: f64) -> f64 {
    t + 16.0 * f64::EPSILON * scale
}

/// Largest delta at which the edge `a b` is not blocked.
pub fn edge_threshold(a: [f64; 2], ra: f64, b: [f64; 2], rb: f64, tol: f64) -> f64 {
    let d = dist(a, b);
    up(0.5 * (d - ra - rb + tol), d + ra + rb + tol)
}

/// The largest distance from a point of the closed triangle to its nearest vertex (computed
/// relative to the first vertex, so far from the origin too).
pub fn farthest_from_vertices(p: &[[f64; 2]; 3]) -> f64 {
    let o = p[0];
    let q = p.map(|v| [v[0] - o[0], v[1] - o[1]]);
    let d2 = |i: usize, j: usize| (q[i][0] - q[j][0]).powi(2) + (q[i][1] - q[j][1]).powi(2);
    // Squared length of the edge opposite each vertex.
    let e = [d2(1, 2), d2(2, 0), d2(0, 1)];
    let long = (0..3).max_by(|&i, &j| e[i].total_cmp(&e[j])).unwrap_or(0);
    let (s1, s2) = (e[(long + 1) % 3], e[(long + 2) % 3]);
    if e[long] > s1 + s2 {
        // Obtuse at vertex `long`: the bisector of each short edge meets the long edge at
        // distance `short^2 long / (short^2 + long^2 - other^2)` from the short edge's far end.
        let c = e[long].sqrt();
        let f1 = s1 * c / (s1 + e[long] - s2);
        let f2 = s2 * c / (s2 + e[long] - s1);
        return f1.max(f2);
    }
    let area2 =
        (q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[1][1] - q[0][1]) * (q[2][0] - q[0][0]);
    if area2 == 0.0 {
        return f64::INFINITY;
    }
    (e[0] * e[1] * e[2]).sqrt() / (2.0 * area2.abs())
}

fn grown(t: &FreeTriangle, delta: f64) -> FreeTriangle {
    FreeTriangle {
        rad: t.rad.map(|r| r + delta),
        ..*t
    }
}

/// The smallest delta in `[lo, hi]` found (by bisection) at which `covered(delta)` holds,
/// given that it holds at `hi`: the returned value is always one where it was proved.
fn bisect_cover(mut lo: f64, mut hi: f64, covered: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..BISECT_STEPS {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if covered(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// Death threshold of a free triangle with vertex discs `r` and edge thresholds `te`.
fn triangle_threshold(p: &[[f64; 2]; 3], r: &[f64; 3], te: [f64; 3], tol: f64) -> f64 {
    let mut sorted = te;
    sorted.sort_by(f64::total_cmp);
    if r[0] == r[1] && r[1] == r[2] {
        let f = farthest_from_vertices(p);
        let scale = f
            + r[0]
            + tol
            + p.iter()
                .map(|v| v[0].abs().max(v[1].abs()))
                .fold(0.0, f64::max);
        return up(f - r[0] + tol, scale).max(sorted[1]);
    }
    // Unequal radii: the build covers only triangles with every edge blocked.
    let from = sorted[2].max(0.0);
    let covered = |d: f64| {
        let g = r.map(|x| x + d);
        triangle_covered(p, &g, tol)
    };
    if covered(from) {
        return from;
    }
    let rmin = r.iter().copied().fold(f64::INFINITY, f64::min);
    let mut hi = (farthest_from_vertices(p) - rmin + 2.0 * tol).max(from) * 1.01 + tol;
    for _ in 0..8 {
        if covered(hi) {
            return bisect_cover(from, hi, covered);
        }
        hi *= 2.0;
    }
    f64::INFINITY
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let g = parent[parent[x as usize] as usize];
        parent[x as usize] = g;
        x = g;
    }
    x
}

fn unite(parent: &mut [u32], a: u32, b: u32) -> bool {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra == rb {
        return false;
    }
    parent[ra as usize] = rb;
    true
}

/// The thresholds and the maximum spanning forest of one built slice.
pub(crate) fn slice_filtration(b: &Built, tol: f64) -> SliceFiltration {
    let tri = &b.tri;
    let nf = tri.num_all_faces();
    let outer = tri.outer_face().fix().index();
    // Face index -> free triangle index (the order of `Built::free`), or u32::MAX - 1 (dead).
    const DEAD: u32 = u32::MAX - 1;
    let mut node = vec![DEAD; nf];
    node[outer] = OUTER;
    let mut n = 0u32;
    let mut faces = Vec::new();
    for f in tri.inner_faces() {
        let i = f.fix().index();
        if b.covered[i] || b.comp[i] == VOID {
            continue;
        }
        node[i] = n;
        n += 1;
        faces.push(f);
    }
    let te_of = |e: spade::handles::FixedUndirectedEdgeHandle| {
        let h = tri.undirected_edge(e);
        let [a, c] = h.vertices();
        let (a, c) = (a.data(), c.data());
        edge_threshold([a.pos.x, a.pos.y], a.rad, [c.pos.x, c.pos.y], c.rad, tol)
    };
    let mut t_tri = Vec::with_capacity(faces.len());
    let mut place = Vec::with_capacity(faces.len());
    for f in &faces {
        let v = f.vertices();
        let p = [0, 1, 2].map(|k| [v[k].data().pos.x, v[k].data().pos.y]);
        let r = [0, 1, 2].map(|k| v[k].data().rad);
        let te = f.adjacent_edges().map(|e| te_of(e.as_undirected().fix()));
        t_tri.push(triangle_threshold(&p, &r, te, tol));
        place.push([
            (p[0][0] + p[1][0] + p[2][0]) / 3.0,
            (p[0][1] + p[1][1] + p[2][1]) / 3.0,
        ]);
    }
    let mut edges = Vec::new();
    for e in tri.undirected_edges() {
        if b.blocked[e.fix().index()] {
            continue;
        }
        let d = e.as_directed();
        let (fa, fb) = (
            node[d.face().fix().index()],
            node[d.rev().face().fix().index()],
        );
        if fa == DEAD || fb == DEAD || fa == fb {
            continue;
        }
        let [va, vb] = e.vertices();
        let (va, vb) = (va.data(), vb.data());
        let (pa, pb) = ([va.pos.x, va.pos.y], [vb.pos.x, vb.pos.y]);
        let mut t = edge_threshold(pa, va.rad, pb, vb.rad, tol);
        let len = dist(pa, pb).max(f64::MIN_POSITIVE);
        // The middle of the gap between the two discs.
        let s = ((va.rad + 0.5 * (len - va.rad - vb.rad)) / len).clamp(0.0, 1.0);
        let mut at = [pa[0] + s * (pb[0] - pa[0]), pa[1] + s * (pb[1] - pa[1])];
        let mut kind = Kind::Edge;
        for f in [fa, fb] {
            if f != OUTER && t_tri[f as usize] < t {
                t = t_tri[f as usize];
                at = place[f as usize];
                kind = Kind::Triangle;
            }
        }
        if t >= 0.0 {
            edges.push(FEdge {
                a: fa,
                b: fb,
                t,
                kind,
                at,
            });
        }
    }
    // Maximum spanning forest (the outer face is node n).
    edges.sort_by(|x, y| y.t.total_cmp(&x.t));
    let mut parent: Vec<u32> = (0..=n).collect();
    let id = |x: u32| if x == OUTER { n } else { x };
    edges.retain(|e| unite(&mut parent, id(e.a), id(e.b)));
    SliceFiltration {
        t_tri,
        place,
        edges,
    }
}

/// A cross-slice edge kept by a pair of slices: local ends (slice k's triangles `0..nk`,
/// slice l's `nk..nk + nl`, infinity `nk + nl`), threshold, kind and place (in the slice of
/// the triangle that decided it, `from_l`).
#[derive(Clone, Copy, Debug)]
pub struct PairJoin {
    pub a: u32,
    pub b: u32,
    pub t: f64,
    pub at: [f64; 2],
    pub from_l: bool,
}

/// A pending decision of [`pair_joins`], by threshold.
#[derive(Clone, Copy, Debug)]
struct Ev {
    key: f64,
    a: u32,
    b: u32,
    tag: Tag,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Tag {
    /// A slice forest's edge.
    Forest,
    /// A verified join (final threshold); the flag: decided by slice l's triangle.
    Join(bool),
    /// Triangle a of k against triangle b of l, not yet tested.
    Pair,
    /// Triangle a (of l if the flag) against the other slice's outer region.
    Outer(bool),
}

impl PartialEq for Ev {
    fn eq(&self, o: &Self) -> bool {
        self.key.total_cmp(&o.key) == Ordering::Equal
    }
}
impl Eq for Ev {}
impl PartialOrd for Ev {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Ev {
    fn cmp(&self, o: &Self) -> Ordering {
        self.key.total_cmp(&o.key)
    }
}

/// Kruskal over two adjacent slices' forests and their candidate joins; returns the joins of
/// the pair's maximum spanning forest.
pub(crate) fn pair_joins(
    k: &SliceFree,
    fk: &SliceFiltration,
    l: &SliceFree,
    fl: &SliceFiltration,
    tree_l: &OnceLock<RTree<TriEntry>>,
) -> Vec<PairJoin> {
    let nk = k.triangles.len() as u32;
    let nl = l.triangles.len() as u32;
    let inf = nk + nl;
    let mut evs: Vec<Ev> = Vec::new();
    for (f, off) in [(fk, 0u32), (fl, nk)] {
        for e in &f.edges {
            let g = |x: u32| if x == OUTER { inf } else { x + off };
            evs.push(Ev {
                key: e.t,
                a: g(e.a),
                b: g(e.b),
                tag: Tag::Forest,
            });
        }
    }
    for (i, t) in k.triangles.iter().enumerate() {
        if fk.t_tri[i] >= 0.0 && !inside_open_hull_fast(&t.p, &l.hull, &l.hull_core) {
            evs.push(Ev {
                key: fk.t_tri[i],
                a: i as u32,
                b: inf,
                tag: Tag::Outer(false),
            });
        }
    }
    for (j, u) in l.triangles.iter().enumerate() {
        if fl.t_tri[j] >= 0.0 && !inside_open_hull_fast(&u.p, &k.hull, &k.hull_core) {
            evs.push(Ev {
                key: fl.t_tri[j],
                a: nk + j as u32,
                b: inf,
                tag: Tag::Outer(true),
            });
        }
    }
    if nl > 0 {
        let tree = tree_l.get_or_init(|| triangle_tree(l));
        for (i, t) in k.triangles.iter().enumerate() {
            if fk.t_tri[i] < 0.0 {
                continue;
            }
            let (lo, hi) = tri_box(&t.p);
            for e in tree.locate_in_envelope_intersecting(&AABB::from_corners(lo, hi)) {
                let j = e.data;
                let key = fk.t_tri[i].min(fl.t_tri[j as usize]);
                if key >= 0.0 {
                    evs.push(Ev {
                        key,
                        a: i as u32,
                        b: j,
                        tag: Tag::Pair,
                    });
                }
            }
        }
    }
    evs.sort_unstable_by(|x, y| y.key.total_cmp(&x.key));
    // Joins whose threshold came out below their key wait here.
    let mut later: BinaryHeap<Ev> = BinaryHeap::new();
    let mut parent: Vec<u32> = (0..=inf).collect();
    let mut joins = Vec::new();
    let mut next = 0;
    loop {
        let ev = match (evs.get(next), later.peek()) {
            (None, None) => break,
            (Some(e), Some(h)) if h.key > e.key => later.pop().expect("peeked"),
            (Some(e), _) => {
                next += 1;
                *e
            }
            (None, Some(_)) => later.pop().expect("peeked"),
        };
        let key = ev.key;
        if key < 0.0 {
            break;
        }
        match ev.tag {
            Tag::Forest => {
                unite(&mut parent, ev.a, ev.b);
            }
            Tag::Join(from_l) => {
                if unite(&mut parent, ev.a, ev.b) {
                    let f = if from_l { fl } else { fk };
                    // Slice l's triangle is `b` of a pair, `a` of a join with infinity.
                    let i = match (from_l, ev.b == inf) {
                        (false, _) => ev.a,
                        (true, true) => ev.a - nk,
                        (true, false) => ev.b - nk,
                    };
                    joins.push(PairJoin {
                        a: ev.a,
                        b: ev.b,
                        t: key,
                        at: f.place[i as usize],
                        from_l,
                    });
                }
            }
            Tag::Pair => {
                let (i, j) = (ev.a, ev.b);
                let (a, b) = (i, nk + j);
                if find(&mut parent, a) == find(&mut parent, b) {
                    continue;
                }
                let (t, u) = (&k.triangles[i as usize], &l.triangles[j as usize]);
                if !triangles_overlap(&t.p, &u.p) {
                    continue;
                }
                let Some(th) = join_threshold(t, u, key) else {
                    continue;
                };
                let from_l = fl.t_tri[j as usize] < fk.t_tri[i as usize];
                if th >= key {
                    unite(&mut parent, a, b);
                    joins.push(PairJoin {
                        a,
                        b,
                        t: key,
                        at: if from_l {
                            fl.place[j as usize]
                        } else {
                            fk.place[i as usize]
                        },
                        from_l,
                    });
                } else {
                    // Keep l's triangle as `b` so that the place can be found again.
                    later.push(Ev {
                        key: th,
                        a,
                        b,
                        tag: Tag::Join(from_l),
                    });
                }
            }
            Tag::Outer(in_l) => {
                let a = ev.a;
                let (t, hull, f, i) = if in_l {
                    (&l.triangles[(a - nk) as usize], &k.hull, fl, a - nk)
                } else {
                    (&k.triangles[a as usize], &l.hull, fk, a)
                };
                if find(&mut parent, a) == find(&mut parent, inf) || hull_contact_covered(t, hull) {
                    continue;
                }
                let covered = |d: f64| hull_contact_covered(&grown(t, d), hull);
                if !covered(key) {
                    unite(&mut parent, a, inf);
                    joins.push(PairJoin {
                        a,
                        b: inf,
                        t: key,
                        at: f.place[i as usize],
                        from_l: in_l,
                    });
                } else {
                    later.push(Ev {
                        key: bisect_cover(0.0, key, covered),
                        a,
                        b: inf,
                        tag: Tag::Join(in_l),
                    });
                }
            }
        }
    }
    joins
}

/// An edge of the global graph: nodes are `offsets[k] + i` for free triangle i of slice k,
/// `total` for infinity.
#[derive(Clone, Copy, Debug)]
pub struct GEdge {
    pub a: usize,
    pub b: usize,
    pub t: f64,
    pub kind: Kind,
    pub slice: usize,
    pub at: [f64; 2],
}

/// The filtration of a whole build.
#[derive(Clone, Debug, Default)]
pub struct Filtration {
    pub(crate) slices: Vec<SliceFiltration>,
    /// Every kept edge (slice forests and cross-slice joins), by decreasing threshold.
    pub(crate) edges: Vec<GEdge>,
    pub(crate) offsets: Vec<usize>,
    pub(crate) total: usize,
    /// Time of the filtration's own work beyond the plain build, milliseconds.
    pub extra_ms: f64,
}

impl Filtration {
    /// Gathers the slices' forests and the pairs' joins into one edge list.
    pub(crate) fn assemble(
        slices: Vec<SliceFiltration>,
        free: &[SliceFree],
        pairs: &[(usize, usize)],
        joins: Vec<Vec<PairJoin>>,
    ) -> Filtration {
        let mut offsets = Vec::with_capacity(free.len());
        let mut total = 0;
        for s in free {
            offsets.push(total);
            total += s.triangles.len();
        }
        let mut edges = Vec::new();
        for (k, f) in slices.iter().enumerate() {
            let g = |x: u32| {
                if x == OUTER {
                    total
                } else {
                    offsets[k] + x as usize
                }
            };
            edges.extend(f.edges.iter().map(|e| GEdge {
                a: g(e.a),
                b: g(e.b),
                t: e.t,
                kind: e.kind,
                slice: k,
                at: e.at,
            }));
        }
        for (&(k, l), js) in pairs.iter().zip(joins) {
            let nk = free[k].triangles.len() as u32;
            let nl = free[l].triangles.len() as u32;
            let g = |x: u32| super::graph::pair_to_global(x, nk, nl, offsets[k], offsets[l], total);
            edges.extend(js.into_iter().map(|j| GEdge {
                a: g(j.a),
                b: g(j.b),
                t: j.t,
                kind: Kind::Join,
                slice: if j.from_l { l } else { k },
                at: j.at,
            }));
        }
        edges.sort_by(|x, y| y.t.total_cmp(&x.t));
        Filtration {
            slices,
            edges,
            offsets,
            total,
            extra_ms: 0.0,
        }
    }

    /// Kept edges (forests and joins).
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }
}

/// What decided a pair's bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decider {
    pub kind: Kind,
    pub slice: usize,
    pub x: f64,
    pub y: f64,
    pub theta: f64,
}

/// Per-probe facts and the pair bounds of a filtration query.
#[derive(Clone, Debug)]
pub struct Widths {
    /// Ball-model clearance of each probe.
    pub clearance: Vec<f64>,
    /// The probe is in collision (clearance below the build's tolerance, or not in a free
    /// cell).
    pub collision: Vec<bool>,
    /// `bound[a][b]`, indices `0..n` the probes and `n` infinity: the largest delta at which
    /// the approximation connects them, with what decided it; `None`: not connected at any
    /// delta >= 0 (certified disconnected, or caged for `b = n`).
    pub bound: Vec<Vec<Option<(f64, Decider)>>>,
}

impl Filtration {
    /// The width bounds of every pair of `poses` and of each pose's way out.
    pub fn widths(&self, sol: &SliceSolution, poses: &[Pose]) -> Widths {
        let n = poses.len();
        let ball = sol.ball();
        let clearance: Vec<f64> = poses.iter().map(|p| ball.signed_distance(p)).collect();
        let mut collision = vec![false; n];
        // Probe node = total + 1 + p.
        let base = self.total + 1;
        let mut probe_edges: Vec<GEdge> = Vec::new();
        for (p, pose) in poses.iter().enumerate() {
            let c = clearance[p];
            if !(c.is_finite() && c >= sol.tol) {
                collision[p] = true;
                continue;
            }
            let k = sol.partition.slice_of(wrap_angle(pose.theta));
            let free = &sol.slices[k];
            let q = [pose.x, pose.y];
            let tree = sol.trees[k].get_or_init(|| triangle_tree(free));
            let mut any = false;
            for e in tree.locate_in_envelope_intersecting(&AABB::from_point(q)) {
                let i = e.data as usize;
                let t = &free.triangles[i];
                let inside =
                    (0..3).all(|m| super::graph::orient(t.p[m], t.p[(m + 1) % 3], q) >= 0.0);
                if inside {
                    any = true;
                    let tt = self.slices[k].t_tri[i];
                    probe_edges.push(GEdge {
                        a: base + p,
                        b: self.offsets[k] + i,
                        t: c.min(tt),
                        kind: if tt < c { Kind::Triangle } else { Kind::Probe },
                        slice: k,
                        at: if tt < c { self.slices[k].place[i] } else { q },
                    });
                }
            }
            if !any {
                let h = &free.hull;
                let in_hull = h.len() >= 3
                    && (0..h.len())
                        .all(|m| super::graph::orient(h[m], h[(m + 1) % h.len()], q) > 0.0);
                if in_hull {
                    collision[p] = true;
                    continue;
                }
                probe_edges.push(GEdge {
                    a: base + p,
                    b: self.total,
                    t: c,
                    kind: Kind::Probe,
                    slice: k,
                    at: q,
                });
            }
        }
        probe_edges.sort_by(|x, y| y.t.total_cmp(&x.t));
        let nodes = base + n;
        let mut parent: Vec<u32> = (0..nodes as u32).collect();
        // Probe indices (and n = infinity) held by each root.
        let mut members: Vec<Vec<usize>> = vec![Vec::new(); nodes];
        members[self.total].push(n);
        for p in 0..n {
            members[base + p].push(p);
        }
        let mut bound = vec![vec![None; n + 1]; n + 1];
        let (mut i, mut j) = (0, 0);
        let theta_of = |k: usize| sol.partition.slices[k].phi;
        while i < self.edges.len() || j < probe_edges.len() {
            let e = if j >= probe_edges.len()
                || (i < self.edges.len() && self.edges[i].t >= probe_edges[j].t)
            {
                i += 1;
                &self.edges[i - 1]
            } else {
                j += 1;
                &probe_edges[j - 1]
            };
            if e.t < 0.0 {
                break;
            }
            let (ra, rb) = (find(&mut parent, e.a as u32), find(&mut parent, e.b as u32));
            if ra == rb {
                continue;
            }
            parent[ra as usize] = rb;
            let (ma, mb) = (
                std::mem::take(&mut members[ra as usize]),
                std::mem::take(&mut members[rb as usize]),
            );
            if !ma.is_empty() && !mb.is_empty() {
                let d = Decider {
                    kind: e.kind,
                    slice: e.slice,
                    x: e.at[0],
                    y: e.at[1],
                    theta: theta_of(e.slice),
                };
                for &x in &ma {
                    for &y in &mb {
                        bound[x][y] = Some((e.t, d));
                        bound[y][x] = Some((e.t, d));
                    }
                }
            }
            let mut m = mb;
            m.extend(ma);
            members[rb as usize] = m;
        }
        for p in (0..n).filter(|&p| collision[p]) {
            bound[p].iter_mut().for_each(|b| *b = None);
            bound.iter_mut().for_each(|row| row[p] = None);
        }
        Widths {
            clearance,
            collision,
            bound,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn farthest_point_from_the_vertices_is_exact() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut obtuse = 0;
        for _ in 0..400 {
            let p: [[f64; 2]; 3] =
                [0, 1, 2].map(|_| [rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0)]);
            let f = farthest_from_vertices(&p);
            let d2 = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
            let e = [d2(p[1], p[2]), d2(p[2], p[0]), d2(p[0], p[1])];
            obtuse += usize::from(e.iter().any(|&x| 2.0 * x > e.iter().sum::<f64>()));
            // Every sampled point is within f of a vertex, and some come close to f.
            let mut best: f64 = 0.0;
            for q in crate::geometry::barycentric_grid(p, 60) {
                let m = p
                    .iter()
                    .map(|&v| d2(q, v).sqrt())
                    .fold(f64::INFINITY, f64::min);
                assert!(m <= f * (1.0 + 1e-9) + 1e-12, "{p:?}: {q:?} at {m} > {f}");
                best = best.max(m);
            }
            let longest = e.iter().copied().fold(0.0, f64::max).sqrt();
            assert!(
                best >= f - 0.05 * longest,
                "{p:?}: sampled {best}, claimed {f}"
            );
        }
        assert!(obtuse > 100, "{obtuse}");
    }

    #[test]
    fn far_from_the_origin_the_same() {
        let p = [[0.0, 0.0], [4.0, 0.0], [1.0, 1.0]];
        let o = 1e9;
        let q = p.map(|v| [v[0] + o, v[1] - o]);
        let (a, b) = (farthest_from_vertices(&p), farthest_from_vertices(&q));
        assert!((a - b).abs() < 1e-6, "{a} {b}");
        // Edge thresholds: passable up to half the gap (plus half the tolerance).
        let t = edge_threshold([0.0, 0.0], 1.0, [3.0, 0.0], 1.0, 0.0);
        assert!((0.5..0.5 + 1e-12).contains(&t), "{t}");
    }
}
