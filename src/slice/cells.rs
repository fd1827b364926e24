//! One slice: its collision discs, their Delaunay triangulation, blocked edges, covered
//! triangles and the free-cell components (METHOD.md section 2, steps 3 and 4; the slice
//! construction of Varava et al., with the alpha complex at alpha = rad^2 replaced by the
//! equivalent-or-tighter "edge blocked / triangle covered" rules).

use crate::error::{Error, Result};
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
/// attained at a vertex of a power cell clipped to the triangle: a triangle vertex, a crossing
/// of a radical axis with an edge, or the radical centre. The first two lie on the edges, and
/// each edge must lie in the union of the chords of the discs shrunk by `tol`
/// ([`edge_in_discs`]: well-conditioned, where crossings of nearly parallel axes and edges
/// were not); the radical centre, when inside, must lie in some disc by more than `tol`.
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
    if r.iter().any(|&x| x <= tol) {
        return false;
    }
    // Work relative to the first vertex: the radical-axis constants below are squared
    // coordinates, whose rounding far from the origin (|x| ~ 1e9: constants ~ 1e18) would
    // otherwise exceed the triangle's own size. Differences of nearby coordinates are exact.
    let o = p[0];
    let p = &p.map(|v| [v[0] - o[0], v[1] - o[1]]);
    let in_some = |x: [f64; 2]| {
        (0..3).any(|i| {
            let dx = x[0] - p[i][0];
            let dy = x[1] - p[i][1];
            let lim = r[i] - tol;
            dx * dx + dy * dy < lim * lim
        })
    };
    // The vertices, the edges' crossings with the radical axes and the radical centre are the
    // candidates for the farthest point; the first two lie on the edges, which are checked
    // whole: each must lie in the union of the discs' chords.
    if !(0..3).all(|k| edge_in_discs(p[k], p[(k + 1) % 3], p, r, tol)) {
        return false;
    }
    // Radical axis of discs a, b: 2 x.(c_b - c_a) = |c_b|^2 - |c_a|^2 - r_b^2 + r_a^2.
    let axis = |a: usize, b: usize| {
        let n = [p[b][0] - p[a][0], p[b][1] - p[a][1]];
        let k = (p[b][0] * p[b][0] + p[b][1] * p[b][1])
            - (p[a][0] * p[a][0] + p[a][1] * p[a][1])
            - r[b] * r[b]
            + r[a] * r[a];
        (n, k)
    };
    const ILL: f64 = 1e-6;
    // Radical centre.
    let (n1, k1) = axis(0, 1);
    let (n2, k2) = axis(0, 2);
    let det = 2.0 * (n1[0] * n2[1] - n1[1] * n2[0]);
    let scale = (n1[0].hypot(n1[1])) * (n2[0].hypot(n2[1]));
    if det.abs() <= ILL * scale {
        return false;
    }
    let x = [
        (k1 * n2[1] - k2 * n1[1]) / det,
        (n1[0] * k2 - n2[0] * k1) / det,
    ];
    let inside = {
        let o = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        };
        let area = o(p[0], p[1], p[2]);
        let s = area.signum();
        let slack = 1e-9 * area.abs();
        s * o(p[0], p[1], x) >= -slack
            && s * o(p[1], p[2], x) >= -slack
            && s * o(p[2], p[0], x) >= -slack
    };
    !inside || in_some(x)
}

/// Whether the segment `ab` lies in the union of the open discs `(c[i], r[i] - tol)`, by their
/// chords: disc `i` holds the points `a + t (b - a)` with `t` strictly between the roots of
/// `|a + t d - c_i|^2 = (r_i - tol)^2`, and the chords must cover `[0, 1]`, each point inside
/// one of them (open intervals: consecutive chords must overlap).
///
/// Floats: the computed chord of the disc shrunk by `tol` lies inside the exact chord of the
/// disc itself. Along any line through the disc the unshrunk chord is longer at each end by
/// `(2 r tol - tol^2) / (H + H')` (`H`, `H'` the two half-chords), at least `tol` and near
/// tangency about `sqrt(2 r tol)`, while a root's rounding is about `eps (L + r)^2 / H` along the
/// line (`L` the segment's length, `eps` the unit roundoff; at most about `sqrt(eps) (L + r)`
/// at tangency): far below for `r` above about `1e-4 r_max^2 / S` at the default tolerance
/// (`S` the scene's diagonal; a disc covering part of an edge of length `L <= 6 r_max`). Unlike
/// crossings of radical axes with the edge, no case is ill-conditioned in between.
pub(crate) fn edge_in_discs(
    a: [f64; 2],
    b: [f64; 2],
    c: &[[f64; 2]; 3],
    r: &[f64; 3],
    tol: f64,
) -> bool {
    let d = [b[0] - a[0], b[1] - a[1]];
    let dd = d[0] * d[0] + d[1] * d[1];
    if dd == 0.0 {
        // Not an edge (the centres are distinct): in doubt.
        return false;
    }
    let mut chords = [(f64::NAN, f64::NAN); 3];
    for ((ch, ci), &ri) in chords.iter_mut().zip(c).zip(r) {
        let w = [a[0] - ci[0], a[1] - ci[1]];
        let lim = ri - tol;
        // dd t^2 + 2 bq t + cq < 0.
        let bq = d[0] * w[0] + d[1] * w[1];
        let cq = w[0] * w[0] + w[1] * w[1] - lim * lim;
        let disc = bq * bq - dd * cq;
        if lim > 0.0 && disc > 0.0 {
            let s = disc.sqrt();
            *ch = ((-bq - s) / dd, (-bq + s) / dd);
        }
    }
    // From t = 0 on: the farthest end among the chords that hold the current point.
    let mut at = 0.0;
    for _ in 0..3 {
        let reach = chords
            .iter()
            .filter(|ch| ch.0 < at && at < ch.1)
            .map(|ch| ch.1)
            .fold(f64::NEG_INFINITY, f64::max);
        if reach <= at {
            return false;
        }
        if reach > 1.0 {
            return true;
        }
        at = reach;
    }
    false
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
