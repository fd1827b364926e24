//! One slice: its collision discs, their Delaunay triangulation, blocked edges, covered
//! triangles and the free-cell components (METHOD.md section 2, steps 3 and 4; the slice
//! construction of Varava et al., with the alpha complex at alpha = rad^2 replaced by the
//! equivalent-or-tighter "edge blocked / triangle covered" rules).

use crate::error::{Error, Result};
use crate::geometry::interval::Interval;
use crate::geometry::Disc;
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

/// A collision-disc centre with its radius, as stored in the triangulation.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SliceVertex {
    pub(crate) pos: Point2<f64>,
    pub(crate) rad: f64,
}

impl HasPosition for SliceVertex {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.pos
    }
}

/// Coordinates this close to zero are flushed to zero (spade rejects subnormal-like values);
/// the shift is far below every tolerance.
fn flush(v: f64) -> f64 {
    if v.abs() < 1e-40 {
        0.0
    } else {
        v
    }
}

/// The collision discs of the core at orientation `phi`: centres `X_j - Rot(phi) Y_i`, radii
/// `R_j + r_i - shrink` (METHOD.md section 2, step 3), not yet deduplicated.
pub fn collision_discs(obstacles: &[Disc], object: &[Disc], phi: f64, shrink: f64) -> Vec<Disc> {
    let (s, c) = phi.sin_cos();
    let rotated: Vec<(f64, f64, f64)> = object
        .iter()
        .map(|d| (c * d.x - s * d.y, s * d.x + c * d.y, d.r - shrink))
        .collect();
    let mut out = Vec::with_capacity(obstacles.len() * object.len());
    for o in obstacles {
        for &(yx, yy, r) in &rotated {
            out.push(Disc::new(flush(o.x - yx), flush(o.y - yy), o.r + r));
        }
    }
    out
}

/// Merges discs with bit-identical centres, keeping the largest radius (their union).
pub fn merge_duplicates(mut discs: Vec<Disc>) -> Vec<Disc> {
    discs.sort_unstable_by(|a, b| {
        a.x.total_cmp(&b.x)
            .then(a.y.total_cmp(&b.y))
            .then(b.r.total_cmp(&a.r))
    });
    discs.dedup_by(|later, kept| later.x == kept.x && later.y == kept.y);
    discs
}

/// Delaunay triangulation of the disc centres (spade bulk load); when spade dropped duplicate
/// positions of unequal radii, they are merged first (largest radius kept) and reloaded.
pub(crate) fn triangulate(discs: Vec<Disc>) -> Result<(DelaunayTriangulation<SliceVertex>, usize)> {
    let load = |d: &[Disc]| {
        let verts: Vec<SliceVertex> = d
            .iter()
            .map(|d| SliceVertex {
                pos: Point2::new(d.x, d.y),
                rad: d.r,
            })
            .collect();
        DelaunayTriangulation::<SliceVertex>::bulk_load(verts)
            .map_err(|e| Error::Other(format!("slice triangulation failed: {e:?}")))
    };
    let n = discs.len();
    let t = load(&discs)?;
    // Spade keeps one of several bit-identical positions; that is exact when their radii are
    // all equal, so only unequal radii need the explicit merge (keeping the largest).
    let equal_radii = discs.windows(2).all(|w| w[0].r == w[1].r);
    if t.num_vertices() == n || equal_radii {
        let m = t.num_vertices();
        return Ok((t, m));
    }
    let merged = merge_duplicates(discs);
    let m = merged.len();
    Ok((load(&merged)?, m))
}

/// Whether a Delaunay triangle with `unblocked` unblocked edges is a covered cell. All edges
/// blocked: [`triangle_covered`]. One unblocked edge, equal radii: an obtuse triangle can still
/// be covered by its three discs (the disc opposite its long edge covers that edge's middle), so
/// the general test decides; with unequal radii, or more unblocked edges, the cell is free.
pub fn cell_covered(p: &[[f64; 2]; 3], r: &[f64; 3], unblocked: usize, tol: f64) -> bool {
    match unblocked {
        0 => triangle_covered(p, r, tol),
        1 if r[0] == r[1] && r[1] == r[2] => triangle_covered(p, r, tol),
        _ => false,
    }
}

/// `|a - b| < rad_a + rad_b - tol`: the segment ab is covered by the two open discs.
#[inline]
pub fn edge_blocked(a: [f64; 2], ra: f64, b: [f64; 2], rb: f64, tol: f64) -> bool {
    let lim = ra + rb - tol;
    if lim <= 0.0 {
        return false;
    }
    let dx = a[0] - b[0];
    let dy = a[1] - b[1];
    dx * dx + dy * dy < lim * lim
}

/// Whether the union of the three open discs covers the closed triangle, with margin `tol`.
/// Sound: `false` whenever the answer is in doubt.
///
/// Equal radii: the point of a triangle farthest from its vertices is at most the circumradius
/// away, so `circumradius < rad - tol` suffices; it is exact for acute triangles, and obtuse
/// ones that fail it go to the general test (a flat triangle under two overlapping discs is
/// covered although its circumradius is large). Unequal radii: `min_i pow_i(x)` (power
/// distances) is, inside each power cell, a convex function, so its maximum over the triangle is
/// attained at a vertex of a power cell clipped to the triangle: a triangle vertex (inside its
/// own disc), a crossing of a radical axis with an edge, or the radical centre. Each must lie
/// in some disc shrunk by `tol`, decided in interval arithmetic with outward rounding
/// ([`general_covered`]): no conditioning argument, and an interval that cannot decide means
/// not covered.
pub fn triangle_covered(p: &[[f64; 2]; 3], r: &[f64; 3], tol: f64) -> bool {
    if r[0] == r[1] && r[1] == r[2] {
        let rad = r[0] - tol;
        if rad <= 0.0 {
            return false;
        }
        let d2 = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
        let (a2, b2, c2) = (d2(p[0], p[1]), d2(p[1], p[2]), d2(p[2], p[0]));
        let o =
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
        // circumradius^2 = a^2 b^2 c^2 / (4 o^2) with o twice the signed area.
        if a2 * b2 * c2 < 4.0 * o * o * rad * rad {
            return true;
        }
        // An obtuse triangle's farthest point from its vertices is on its longest edge, closer
        // than the circumradius: the general test finds it. (Acute: the circumcentre is the
        // farthest point, so the test above was exact.)
        let obtuse = a2 > b2 + c2 || b2 > a2 + c2 || c2 > a2 + b2;
        if !obtuse {
            return false;
        }
    }
    general_covered(p, r, tol)
}

fn general_covered(p: &[[f64; 2]; 3], r: &[f64; 3], tol: f64) -> bool {
    // The discs shrunk by about tol: fl(r - tol) <= r, and positive, so each vertex lies
    // inside its own disc.
    let rho = r.map(|x| x - tol);
    if rho.iter().any(|&x| !(x > 0.0 && x.is_finite()))
        || p.iter().flatten().any(|v| !v.is_finite())
    {
        return false;
    }
    // Floats first: a point of the triangle outside every shrunk disc by a clear margin (far
    // above the rounding of its powers and of its orientation tests) proves it uncovered, and
    // the test below would refuse it too. The point tried is the radical centre, where the
    // triangles handed here (edges blocked by their own discs) are decided: most uncovered
    // ones stop here, at a fraction of the intervals' cost.
    let q = p.map(|v| [v[0] - p[0][0], v[1] - p[0][1]]);
    let len2 = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
    let scale2 = (0..3).fold(0.0f64, |m, k| {
        m.max(len2(q[k], q[(k + 1) % 3])).max(rho[k] * rho[k])
    });
    let margin = 1e-9 * scale2;
    let cross = |a: [f64; 2], b: [f64; 2], x: [f64; 2]| {
        (b[0] - a[0]) * (x[1] - a[1]) - (b[1] - a[1]) * (x[0] - a[0])
    };
    let area2 = cross(q[0], q[1], q[2]);
    if area2 != 0.0 {
        let k = [1, 2].map(|b| len2(q[b], [0.0, 0.0]) - rho[b] * rho[b] + rho[0] * rho[0]);
        let x = [
            (k[0] * q[2][1] - k[1] * q[1][1]) / (2.0 * area2),
            (q[1][0] * k[1] - q[2][0] * k[0]) / (2.0 * area2),
        ];
        let inside = (0..3).all(|e| area2.signum() * cross(q[e], q[(e + 1) % 3], x) > margin);
        let f = (0..3)
            .map(|e| len2(x, q[e]) - rho[e] * rho[e])
            .fold(f64::INFINITY, f64::min);
        if inside && f > margin {
            return false;
        }
    }
    // Relative to the first vertex (the squares below stay of the triangle's size far from the
    // origin), as intervals that hold the exact differences; the first vertex is then 0.
    let pt = Interval::point;
    let rel = |v: [f64; 2]| [pt(v[0]) - pt(p[0][0]), pt(v[1]) - pt(p[0][1])];
    let c: [[Interval; 2]; 3] = [[pt(0.0), pt(0.0)], rel(p[1]), rel(p[2])];
    let rho2 = rho.map(|x| pt(x).sqr());
    let pow = |q: usize, x: [Interval; 2]| power(c[q], rho2[q], x);
    let in_a_disc = |a, d, t0, t1| segment_in_a_disc(&c, &rho2, a, d, t0, t1);
    // h_ij = pow_i - pow_j = (c_j - c_i) . (2 x - c_i - c_j) - (rho_i - rho_j) (rho_i + rho_j),
    // affine; factored so that nearly equal discs give a small value with a small error.
    let two = pt(2.0);
    let h = |i: usize, j: usize, x: [Interval; 2]| {
        let n = [c[j][0] - c[i][0], c[j][1] - c[i][1]];
        n[0] * (two * x[0] - c[i][0] - c[j][0]) + n[1] * (two * x[1] - c[i][1] - c[j][1])
            - (pt(rho[i]) - pt(rho[j])) * (pt(rho[i]) + pt(rho[j]))
    };
    // The vertices lie in their own discs. The edges: each crossing of a radical axis
    // (h_ij = 0) with an edge must lie in some disc. With one strict sign at both ends of the
    // edge, h_ij has no zero on it; otherwise its zero lies in t = h(a) / (h(a) - h(b)), an
    // interval (all of [0, 1] when that is unsure).
    let unit = Interval { lo: 0.0, hi: 1.0 };
    for k in 0..3 {
        let (a, b) = (c[k], c[(k + 1) % 3]);
        let d = [b[0] - a[0], b[1] - a[1]];
        // Shorter than the two end discs' radii together: each point is in one of them.
        let reach = pt(rho[k]) + pt(rho[(k + 1) % 3]);
        if (d[0].sqr() + d[1].sqr()).hi < reach.sqr().lo {
            continue;
        }
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            let (h0, h1) = (h(i, j, a), h(i, j, b));
            let one_sign = (h0.certainly_positive() && h1.certainly_positive())
                || (h0.certainly_negative() && h1.certainly_negative());
            if one_sign {
                continue;
            }
            let t = h0.checked_div(h0 - h1).unwrap_or(unit).intersect(unit);
            if let Some(t) = t {
                if !in_a_disc(a, d, t.lo, t.hi) {
                    return false;
                }
            }
        }
    }
    // The radical centre (h_01 = h_02 = 0): with c_0 = 0, 2 x . c_b = k_b for b = 1, 2, where
    // k_b = |c_b|^2 - (rho_b - rho_0) (rho_b + rho_0), by Cramer's rule over intervals. Unsure
    // (the triangle is flat within rounding): not covered.
    let n = [c[1], c[2]];
    let kk = [1, 2].map(|b| {
        c[b][0].sqr() + c[b][1].sqr() - (pt(rho[b]) - pt(rho[0])) * (pt(rho[b]) + pt(rho[0]))
    });
    let det = two * (n[0][0] * n[1][1] - n[0][1] * n[1][0]);
    let (Some(x0), Some(x1)) = (
        (kk[0] * n[1][1] - kk[1] * n[0][1]).checked_div(det),
        (n[0][0] * kk[1] - n[1][0] * kk[0]).checked_div(det),
    ) else {
        return false;
    };
    let x = [x0, x1];
    // Certainly outside the triangle (strictly beyond one edge's line, on the side away from
    // the third vertex): not a candidate. Otherwise it must lie in some disc. `det` is four
    // times the signed area, so its sign is the triangle's orientation.
    let side = |a: [Interval; 2], b: [Interval; 2]| {
        (b[0] - a[0]) * (x[1] - a[1]) - (b[1] - a[1]) * (x[0] - a[0])
    };
    let outside = (0..3).any(|k| {
        let s = side(c[k], c[(k + 1) % 3]);
        if det.certainly_positive() {
            s.certainly_negative()
        } else {
            s.certainly_positive()
        }
    });
    outside || (0..3).any(|q| pow(q, x).certainly_negative())
}

/// `|x - c|^2 - rho2` over a box `x`: an interval that holds the power of every point of it.
fn power(c: [Interval; 2], rho2: Interval, x: [Interval; 2]) -> Interval {
    (x[0] - c[0]).sqr() + (x[1] - c[1]).sqr() - rho2
}

/// Whether one of the discs (centres `c`, squared radii `rho2`, as intervals) certainly holds
/// every point of the segment `a + t d`, `t` in `[t0, t1]` ([`general_covered`]'s test of a
/// crossing located only up to that interval). A power is convex along a line, so below 0 at
/// both ends of the segment is below 0 on all of it; one end is not enough.
pub fn segment_in_a_disc(
    c: &[[Interval; 2]; 3],
    rho2: &[Interval; 3],
    a: [Interval; 2],
    d: [Interval; 2],
    t0: f64,
    t1: f64,
) -> bool {
    let at = |t: f64| {
        [
            a[0] + d[0] * Interval::point(t),
            a[1] + d[1] * Interval::point(t),
        ]
    };
    let (x0, x1) = (at(t0), at(t1));
    (0..3).any(|q| {
        power(c[q], rho2[q], x0).certainly_negative()
            && power(c[q], rho2[q], x1).certainly_negative()
    })
}

/// A free (uncovered) triangle of a slice, counter-clockwise, with its vertex discs' radii
/// and its component within the slice (0 is the component of the outer face).
#[derive(Clone, Copy, Debug)]
pub struct FreeTriangle {
    pub p: [[f64; 2]; 3],
    pub rad: [f64; 3],
    pub comp: u32,
}

/// What the solution keeps of one slice.
#[derive(Clone, Debug, Default)]
pub struct SliceFree {
    pub triangles: Vec<FreeTriangle>,
    /// Convex hull, counter-clockwise; empty when the centres span no triangle (then the outer
    /// face is the whole plane).
    pub hull: Vec<[f64; 2]>,
    /// Components of the slice; component 0 holds the outer face.
    pub n_comps: u32,
    pub centres: usize,
    pub all_triangles: usize,
    pub covered: usize,
    /// The collision discs when the centres span no triangle (fewer than 3, or collinear):
    /// the free space is then the plane minus these discs.
    pub degenerate_discs: Vec<Disc>,
    /// A rectangle strictly inside the open hull (see `graph::hull_core`).
    pub hull_core: Option<[f64; 4]>,
    /// Holes removed as lying inside the collision set (boundary pruning).
    pub holes: usize,
}

/// Everything about one slice, for checking and rendering.
#[derive(Clone, Debug, Default)]
pub struct SliceCells {
    /// Vertex discs (merged centres).
    pub discs: Vec<Disc>,
    /// Every Delaunay triangle, counter-clockwise vertex indices.
    pub triangles: Vec<[usize; 3]>,
    pub covered: Vec<bool>,
    /// Component of each triangle (`None` when covered or void); component 0 holds the outer
    /// face.
    pub triangle_comp: Vec<Option<u32>>,
    /// Triangles of holes removed as lying inside the collision set (boundary pruning).
    pub void: Vec<bool>,
    /// One witness point per removed hole: outside every disc here, inside the full collision
    /// set of the slice.
    pub holes: Vec<[f64; 2]>,
    /// Every Delaunay edge: its vertices, whether blocked, and the triangles on either side
    /// (`None` = outer face).
    pub edges: Vec<SliceEdge>,
    pub n_comps: u32,
}

#[derive(Clone, Copy, Debug)]
pub struct SliceEdge {
    pub a: usize,
    pub b: usize,
    pub blocked: bool,
    pub faces: [Option<usize>; 2],
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let g = parent[parent[x as usize] as usize];
        parent[x as usize] = g;
        x = g;
    }
    x
}

fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        // Keep the smaller root, so the outer face (index 0) stays a root.
        if ra < rb {
            parent[rb as usize] = ra;
        } else {
            parent[ra as usize] = rb;
        }
    }
}

/// The free cells of one slice from its collision discs.
pub(crate) struct Built {
    pub tri: DelaunayTriangulation<SliceVertex>,
    pub covered: Vec<bool>,
    pub blocked: Vec<bool>,
    /// Edges blocked with the loose tolerance `LOOSE * tol` (discs `4 tol` larger): those
    /// that differ from `blocked` were decided by the tolerance.
    pub blocked_loose: Vec<bool>,
    /// Component per face index (0 = outer face), `u32::MAX` for covered triangles, [`VOID`]
    /// for triangles of removed holes.
    pub comp: Vec<u32>,
    pub n_comps: u32,
    pub centres: usize,
    /// Witness points of the removed holes (see [`Built::void_holes`]).
    pub holes: Vec<[f64; 2]>,
    /// Components removed as holding no free point at all.
    pub covered_only: usize,
}

/// Component mark of a free triangle removed as part of a hole inside the collision set.
pub const VOID: u32 = u32::MAX - 1;

/// The loose tolerance of the hole test, as a multiple of `tol` (negative: discs enlarged).
const LOOSE: f64 = -4.0;

pub(crate) fn build_cells(discs: Vec<Disc>, tol: f64) -> Result<Built> {
    let (tri, centres) = triangulate(discs)?;
    let ne = tri.num_undirected_edges();
    let mut blocked = vec![false; ne];
    let mut blocked_loose = vec![false; ne];
    for e in tri.undirected_edges() {
        let [a, b] = e.vertices();
        let (a, b) = (a.data(), b.data());
        let (pa, pb) = ([a.pos.x, a.pos.y], [b.pos.x, b.pos.y]);
        let i = e.fix().index();
        blocked[i] = edge_blocked(pa, a.rad, pb, b.rad, tol);
        blocked_loose[i] = blocked[i] || edge_blocked(pa, a.rad, pb, b.rad, LOOSE * tol);
    }
    let nf = tri.num_all_faces();
    let mut covered = vec![false; nf];
    for f in tri.inner_faces() {
        let unblocked = f
            .adjacent_edges()
            .iter()
            .filter(|e| !blocked[e.as_undirected().fix().index()])
            .count();
        if unblocked <= 1 {
            let v = f.vertices();
            let p = [0, 1, 2].map(|i| [v[i].data().pos.x, v[i].data().pos.y]);
            let r = [0, 1, 2].map(|i| v[i].data().rad);
            covered[f.fix().index()] = cell_covered(&p, &r, unblocked, tol);
        }
    }
    let mut parent: Vec<u32> = (0..nf as u32).collect();
    for e in tri.undirected_edges() {
        if blocked[e.fix().index()] {
            continue;
        }
        let d = e.as_directed();
        let (f1, f2) = (d.face().fix().index(), d.rev().face().fix().index());
        if !covered[f1] && !covered[f2] {
            union(&mut parent, f1 as u32, f2 as u32);
        }
    }
    // Compact component ids: the outer face's component is 0.
    let mut comp = vec![u32::MAX; nf];
    let mut root_id = vec![u32::MAX; nf];
    let mut n_comps = 0u32;
    for f in 0..nf {
        if covered[f] {
            continue;
        }
        let r = find(&mut parent, f as u32) as usize;
        if root_id[r] == u32::MAX {
            root_id[r] = n_comps;
            n_comps += 1;
        }
        comp[f] = root_id[r];
    }
    Ok(Built {
        tri,
        covered,
        blocked,
        blocked_loose,
        comp,
        n_comps,
        centres,
        holes: Vec::new(),
        covered_only: 0,
    })
}

impl Built {
    /// Removes the bounded components that lie wholly inside the collision set, when the
    /// triangulated discs are a subset that keeps every disc reaching the set's boundary
    /// (boundary pruning, see `boundary.rs`) and all have one radius.
    ///
    /// With equal radii the free cells are the complement of a complex that contains the alpha
    /// complex and lies in the union, so each component holds at most one component of the
    /// complement of the union, which is either free or a hole: one witness point decides. The
    /// witness is the circumcentre of one of the component's triangles that lies inside that
    /// triangle and farther than the radius (plus `tol`) from its vertices: by the empty-circle
    /// property it is outside every disc, so in the component's free region. `in_sigma` must
    /// answer `true` only for points certainly inside the full collision set. Components
    /// without a witness are kept, and so is every component with an edge or a triangle whose
    /// status the tolerance decided (blocked or covered with discs `4 tol` larger): two
    /// complement components could meet there.
    ///
    /// Components are also removed when none of their triangles is (nearly) acute with a
    /// circumradius of (nearly) the radius or more: a free region's point farthest from the
    /// centres is a circumcentre inside its own triangle, farther than the radius, so such a
    /// component holds no free point (it lies in the union of its discs).
    ///
    /// Unequal radii: nothing is removed. Returns the number of components removed.
    pub fn void_holes(&mut self, tol: f64, in_sigma: impl Fn(f64, f64) -> bool) -> usize {
        let n = self.n_comps as usize;
        if n <= 1 {
            return 0;
        }
        let mut radii = self.tri.vertices().map(|v| v.data().rad);
        let rad = radii.next().unwrap_or(0.0);
        if radii.any(|r| r != rad) {
            return 0;
        }
        let outer = self.comp[self.tri.outer_face().fix().index()] as usize;
        // 0: undecided, 1: free, 2: hole.
        let mut state = vec![0u8; n];
        state[outer] = 1;
        let mut undecided = n - 1;
        let mut witness = vec![[0.0; 2]; n];
        // Whether a component has a triangle that could hold a local maximum of the distance to
        // the centres above `rad` (nearly acute, circumradius nearly `rad` or more): every
        // free region has one, at its point farthest from the centres.
        let mut maybe_free = vec![false; n];
        let lim = rad + tol;
        for f in self.tri.inner_faces() {
            if undecided == 0 {
                break;
            }
            let i = f.fix().index();
            if self.covered[i] {
                continue;
            }
            let c = self.comp[i] as usize;
            if state[c] != 0 {
                continue;
            }
            let v = f.positions();
            let d2 = |a: spade::Point2<f64>, b: spade::Point2<f64>| {
                (a.x - b.x).powi(2) + (a.y - b.y).powi(2)
            };
            let (a2, b2, c2) = (d2(v[1], v[2]), d2(v[2], v[0]), d2(v[0], v[1]));
            let slack = 1.0 + 1e-9;
            let acute =
                a2 <= (b2 + c2) * slack && b2 <= (a2 + c2) * slack && c2 <= (a2 + b2) * slack;
            let o = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
            // circumradius^2 = num / den.
            let (num, den) = (a2 * b2 * c2, 4.0 * o * o * (1.0 - 1e-9));
            maybe_free[c] |= acute && num >= den * rad * rad;
            // A witness must be the circumcentre inside its triangle (acute) and farther than
            // `lim` from the vertices: faces that clearly fail are skipped (skipping a
            // candidate only keeps more components).
            if !(acute && num > den * lim * lim) {
                continue;
            }
            let w = f.circumcenter();
            let inside = (0..3).all(|k| {
                let (a, b) = (v[k], v[(k + 1) % 3]);
                robust::orient2d(
                    robust::Coord { x: a.x, y: a.y },
                    robust::Coord { x: b.x, y: b.y },
                    robust::Coord { x: w.x, y: w.y },
                ) > 0.0
            });
            let clear = v
                .iter()
                .all(|p| (p.x - w.x).powi(2) + (p.y - w.y).powi(2) > lim * lim);
            if !(inside && clear && w.x.is_finite() && w.y.is_finite()) {
                continue;
            }
            state[c] = if in_sigma(w.x, w.y) { 2 } else { 1 };
            witness[c] = [w.x, w.y];
            undecided -= 1;
        }
        // Keep hole candidates with a tolerance-decided edge or triangle.
        if state.contains(&2) {
            for f in self.tri.inner_faces() {
                let i = f.fix().index();
                if self.covered[i] || state[self.comp[i] as usize] != 2 {
                    continue;
                }
                let mut doubtful = false;
                let mut unblocked_loose = 0;
                for e in f.adjacent_edges() {
                    let k = e.as_undirected().fix().index();
                    doubtful |= self.blocked_loose[k] != self.blocked[k];
                    unblocked_loose += usize::from(!self.blocked_loose[k]);
                }
                if !doubtful && unblocked_loose <= 1 {
                    let v = f.vertices();
                    let p = [0, 1, 2].map(|k| [v[k].data().pos.x, v[k].data().pos.y]);
                    let r = [0, 1, 2].map(|k| v[k].data().rad);
                    doubtful = cell_covered(&p, &r, unblocked_loose, LOOSE * tol);
                }
                if doubtful {
                    state[self.comp[i] as usize] = 1;
                }
            }
        }
        // Undecided components without such a triangle hold no free point: they lie in the
        // union of the discs (state 3), whatever the tolerance decided.
        for c in 0..n {
            if state[c] == 0 && !maybe_free[c] {
                state[c] = 3;
            }
        }
        let holes = state.iter().filter(|&&s| s >= 2).count();
        if holes == 0 {
            return 0;
        }
        let mut new_id = vec![VOID; n];
        let mut next = 0u32;
        for c in 0..n {
            if state[c] == 2 {
                self.holes.push(witness[c]);
            } else if state[c] == 3 {
                self.covered_only += 1;
            } else {
                new_id[c] = next;
                next += 1;
            }
        }
        for (f, c) in self.comp.iter_mut().enumerate() {
            if !self.covered[f] && (*c as usize) < n {
                *c = new_id[*c as usize];
            }
        }
        self.n_comps = next;
        holes
    }
}

impl Built {
    /// The compact record the solution keeps.
    pub fn free(&self) -> SliceFree {
        let mut triangles = Vec::new();
        let mut n_covered = 0;
        for f in self.tri.inner_faces() {
            let i = f.fix().index();
            if self.covered[i] {
                n_covered += 1;
                continue;
            }
            if self.comp[i] == VOID {
                continue;
            }
            let v = f.vertices();
            triangles.push(FreeTriangle {
                p: [0, 1, 2].map(|k| [v[k].data().pos.x, v[k].data().pos.y]),
                rad: [0, 1, 2].map(|k| v[k].data().rad),
                comp: self.comp[i],
            });
        }
        SliceFree {
            all_triangles: self.tri.num_inner_faces(),
            covered: n_covered,
            triangles,
            hull_core: None,
            hull: self.hull(),
            n_comps: self.n_comps,
            centres: self.centres,
            degenerate_discs: if self.tri.num_inner_faces() == 0 {
                self.tri
                    .vertices()
                    .map(|v| Disc::new(v.data().pos.x, v.data().pos.y, v.data().rad))
                    .collect()
            } else {
                Vec::new()
            },
            holes: self.holes.len() + self.covered_only,
        }
    }

    fn hull(&self) -> Vec<[f64; 2]> {
        if self.tri.num_inner_faces() == 0 {
            return Vec::new();
        }
        let mut h: Vec<[f64; 2]> = self
            .tri
            .convex_hull()
            .map(|e| {
                let p = e.from().position();
                [p.x, p.y]
            })
            .collect();
        let area: f64 = (0..h.len())
            .map(|i| {
                let (a, b) = (h[i], h[(i + 1) % h.len()]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum();
        if area < 0.0 {
            h.reverse();
        }
        h
    }

    /// The full record, for checking and rendering.
    pub fn cells(&self) -> SliceCells {
        let discs: Vec<Disc> = self
            .tri
            .vertices()
            .map(|v| Disc::new(v.data().pos.x, v.data().pos.y, v.data().rad))
            .collect();
        let mut face_row = vec![usize::MAX; self.tri.num_all_faces()];
        let mut triangles = Vec::new();
        let mut covered = Vec::new();
        let mut triangle_comp = Vec::new();
        let mut void = Vec::new();
        for f in self.tri.inner_faces() {
            let i = f.fix().index();
            face_row[i] = triangles.len();
            triangles.push(f.vertices().map(|v| v.fix().index()));
            covered.push(self.covered[i]);
            void.push(!self.covered[i] && self.comp[i] == VOID);
            triangle_comp.push(if self.covered[i] || self.comp[i] == VOID {
                None
            } else {
                Some(self.comp[i])
            });
        }
        let edges = self
            .tri
            .undirected_edges()
            .map(|e| {
                let [a, b] = e.vertices();
                let d = e.as_directed();
                let side = |f: usize| if f == 0 { None } else { Some(face_row[f]) };
                SliceEdge {
                    a: a.fix().index(),
                    b: b.fix().index(),
                    blocked: self.blocked[e.fix().index()],
                    faces: [
                        side(d.face().fix().index()),
                        side(d.rev().face().fix().index()),
                    ],
                }
            })
            .collect();
        SliceCells {
            discs,
            triangles,
            covered,
            triangle_comp,
            void,
            holes: self.holes.clone(),
            edges,
            n_comps: self.n_comps,
        }
    }
}

/// For tests of the hole rule: the free cells of the collision discs `discs` at tolerance
/// `tol`, with the holes removed that `in_sigma` (whether a point lies in the slice's full
/// collision set) decides ([`Built::void_holes`]); returns the corners of every removed
/// triangle.
pub fn removed_hole_triangles(
    discs: Vec<Disc>,
    tol: f64,
    in_sigma: impl Fn(f64, f64) -> bool,
) -> Result<Vec<[[f64; 2]; 3]>> {
    let mut built = build_cells(discs, tol)?;
    built.void_holes(tol, in_sigma);
    Ok(built
        .tri
        .inner_faces()
        .filter(|f| !built.covered[f.fix().index()] && built.comp[f.fix().index()] == VOID)
        .map(|f| f.positions().map(|p| [p.x, p.y]))
        .collect())
}

#[cfg(test)]
mod tests {
    //! Mutants of `Built::void_holes` that survive the soundness suite and cannot remove a
    //! free point (issue 13; the soundness suite kills `469:69`, the area `o`):
    //!
    //! - `490:74 replace * with / in Built::void_holes` (`clear` tests `|p - w|^2 > 1` instead
    //!   of `lim^2`). With `lim <= 1` it only rejects witnesses (more components kept; the
    //!   `maybe_free` removal does not use `clear`). With `lim > 1` it also accepts circumcentres
    //!   that passed the filter `R^2 > lim^2 (1 - 1e-9)`: if `R > rad`, `w` is outside the
    //!   three discs and, by the empty circumcircle, outside every kept disc, a valid witness
    //!   (`lim`'s `tol` is a margin); `R <= rad` needs `tol < 5e-10 lim`, and then the acute
    //!   triangle's edges are shorter than `2 rad`: an unblocked one is doubtful
    //!   (`blocked_loose != blocked`, kept), and with all blocked the triangle is its own
    //!   component, inside its closed discs, `w` (on them at most) in the collision set.
    //! - `512:49 replace <= with > in Built::void_holes` (drops the cover-at-`LOOSE` check).
    //!   A triangle reaching it has certain edges. With one unblocked edge (`>= 2 rad + 4 tol`)
    //!   its discs have no common point; with none, it is its own component and its witness
    //!   says `R > rad + tol`: neither is in the alpha complex, so the free cells still
    //!   contain it and each component still holds one complement component; the check is a
    //!   margin only.
    //! - `replace * with / | + in Built::void_holes` on `LOOSE * tol` (the doubtful-triangle
    //!   cover test): `-4 / tol` or `-4 + tol` grow the discs by about `4 / tol` or 4 instead of
    //!   `4 tol`, so more triangles count as doubtful and their holes are kept, never removed.
    //!
    //! Killed by `pockets_free_by_less_than_the_tolerance_or_right_angled_are_kept` (soundness
    //! suite): the `maybe_free` comparison (`>=` to `<`) and each `* slack` of the acute test
    //! turned into `/ slack` (right-angled pockets lose their only maybe-free triangle).
    use super::*;

    /// Found by the soundness suite (issue 13, offset 1e9): the obtuse cover test computed its
    /// radical axes in absolute coordinates, whose squares (~1e18) lost the triangle, and
    /// called this triangle covered although its long edge's middle is 0.0165 outside every
    /// disc.
    #[test]
    fn obtuse_cover_test_far_from_the_origin() {
        let p = [
            [1000000000.0581218, 999999998.9271945],
            [1000000000.5395094, 999999999.0977509],
            [999999999.9598883, 1000000000.926783],
        ];
        let r = [0.9754587714770877; 3];
        for off in [0.0, 1e9] {
            let q = p.map(|v| [v[0] - off, v[1] - off]);
            assert!(!triangle_covered(&q, &r, 1e-5), "offset {off}");
            // Radii grown past the gap: covered at either offset.
            assert!(triangle_covered(&q, &[1.0; 3], 1e-5), "offset {off}");
        }
    }

    #[test]
    fn blocked_edge_rule() {
        assert!(edge_blocked([0.0, 0.0], 1.0, [1.9, 0.0], 1.0, 1e-9));
        assert!(!edge_blocked([0.0, 0.0], 1.0, [2.0, 0.0], 1.0, 1e-9));
        assert!(!edge_blocked([0.0, 0.0], 0.0, [0.0, 0.0], 0.0, 1e-9));
    }

    #[test]
    fn equal_radius_triangle_rule() {
        // Equilateral, side 1: circumradius 1/sqrt(3) = 0.577.
        let p = [[0.0, 0.0], [1.0, 0.0], [0.5, 3f64.sqrt() / 2.0]];
        assert!(triangle_covered(&p, &[0.58; 3], 1e-9));
        assert!(!triangle_covered(&p, &[0.57; 3], 1e-9));
    }

    #[test]
    fn general_rule_agrees_with_sampling() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut covered_count = 0;
        for _ in 0..3000 {
            let p = [0, 1, 2].map(|_| [rng.random_range(0.0..3.0), rng.random_range(0.0..3.0)]);
            let r = [0, 1, 2].map(|_| rng.random_range(0.3..2.5));
            let claim = general_covered(&p, &r, 1e-9);
            // Dense barycentric sampling: a claimed cover must contain every sample.
            let all_in = crate::geometry::barycentric_grid(p, 40)
                .all(|x| (0..3).any(|k| (x[0] - p[k][0]).hypot(x[1] - p[k][1]) < r[k]));
            if claim {
                covered_count += 1;
                assert!(all_in, "claimed covered but a sample is free: {p:?} {r:?}");
            }
        }
        assert!(
            covered_count > 100,
            "rule too weak to be tested: {covered_count}"
        );
    }

    #[test]
    fn duplicates_keep_largest_radius() {
        let d = merge_duplicates(vec![
            Disc::new(1.0, 1.0, 0.5),
            Disc::new(0.0, 0.0, 1.0),
            Disc::new(1.0, 1.0, 2.0),
        ]);
        assert_eq!(d.len(), 2);
        assert!(d.iter().any(|x| x.x == 1.0 && x.r == 2.0));
    }
}
