//! The area of a component's region minus the collision discs, from the union's exposed arcs
//! (Green's theorem; METHOD.md section 3, issue 16).
//!
//! At an orientation `psi`, let `U` be the union of the discs `B(q_ij, r_i + R_j + tol)` over
//! the obstacle discs `j` and object discs `i`, with `q_ij` the computed `X_j - Rot(psi) Y_i`
//! (within a few units in the last place of the exact one, far below `tol`). `T` is the
//! component's region in the slice (the union of its free triangles). If the boundary of `T`
//! lies inside `U`, every component ("pocket") of the plane minus `U` lies either inside `T`
//! or outside it, and a pocket's boundary is made of arcs of the circles that no other disc
//! holds: traversed with `U` on the left
//! (counter-clockwise about each disc's centre), those arcs wind clockwise about the pocket.
//! So, by Green's theorem, `area(T minus U) = - sum over exposed arcs inside T of
//! 1/2 integral (x dy - y dx)`, and an arc from angle `a` to `b` of the circle `(c, rho)`
//! (relative to an origin near `T`) contributes
//! `1/2 (rho (c_x (sin b - sin a) - c_y (cos b - cos a)) + rho^2 (b - a))`.
//! The work is per exposed arc near `T`, which grows with the component's boundary, not with
//! its area or with the number of discs buried in the walls; the same pass gives the swept
//! band, which needs the same arcs and the same neighbours.
//!
//! **Which arcs are exposed.** The discs of one object disc translate together, so the arcs of each
//! circle that no other disc of the same object disc holds are computed once per solution, each
//! obstacle's on first use ([`UnionArcs`], in the obstacles' frame, with the rounding of the
//! centres at any orientation as an error of their differences); at `psi` only the discs of the
//! other object discs are tested. Every covered interval `[alpha - g, alpha + g]` comes with a
//! bound `e` on the error of its ends ([`Gap::cover`]): `alpha` from `atan2` of the centres'
//! difference, `g` from `acos` of the law of cosines (with `rho^2 - r^2` as a product), whose
//! argument's error `dc` gives `|dg| <= min(dc / sqrt(1 - (|c| + dc)^2), (pi / sqrt 2) sqrt(dc))`
//! (the derivative bound; `acos` is 1/2-Hölder with that constant). The interval is recorded shrunk
//! by `e`, so it lies inside the exact one and the computed exposed set `E'` holds the exact one
//! `E`; `E' minus E` has total angle at most `4 e` per covering disc. Decisions that need no bound
//! (certainly disjoint, certainly holding the whole circle, certainly inside it) carry a relative
//! margin; of two equal discs (equal computed centres and radii: equal at every orientation) the
//! later is left out.
//!
//! **Which arcs are inside `T`.** Only the pieces of each circle's own arcs within reach of
//! `T` are kept (the band needs those within the sweep's reach). Each exposed arc is cut in
//! halves until every piece is farther from the boundary of `T` than its half-length plus a
//! margin `m` (the rounding of the pieces and distances), and a piece counts when its
//! midpoint lies in `T`. Because `E'` holds `E`, no exact exposed arc crosses the boundary of
//! `T` where no piece is near it; with every boundary vertex of `T` certainly inside a disc,
//! each boundary edge then lies in `U` (leaving it would cross an exposed arc). A piece still
//! near the boundary when shorter than `m`, a boundary vertex not certainly inside, too many
//! pieces, or anything not finite makes the caller fall back to the per-triangle areas of
//! [`super::volume`].
//!
//! **Error.** The integrand of an arc's contribution is `1/2 rho (rho + c . n)`, so `E' minus
//! E` changes the sum by at most `1/2 rho (rho + |c|)` times its angle, per circle; each
//! piece's contribution carries its rounding and the sum its relative `2 n eps`. The union is
//! that of the computed centres (exact numbers, so their differences' errors are relative);
//! the band's union has the exact centres `X - Rot(psi) Y`, within `ae` (a few units in the
//! last place of the coordinates) of them, so both lie between the computed discs grown and
//! shrunk by `2 ae`, and the bounds move by those annuli. The lower bound is the area minus
//! the error; the upper adds the error and the annuli the `2 tol` shrink frees,
//! `4 pi (r + R) tol` per disc near `T`.
//!
//! **The band in the same pass.** The swept band of [`super::sweep`] integrates over the same
//! circles' own arcs near `T` (within the sweep's reach), minus what the discs of the other
//! object discs shrunk by both discs' reach hold (one set for both sides, see
//! [`super::sweep`]): the same centres' differences, one more radius. Its union is
//! `W(theta)`, the discs `B(X_j - Rot(theta) Y_i, r_i + R_j + tol)`, which translate rigidly
//! per object disc and hold the exact collision discs; so
//! `integral over V of area(T minus C(theta))` lies between `|V| area(T minus W(psi)) - loss`
//! and `|V| (area(T minus W(psi)) + annuli) + gain` (the discs shrunk by `2 tol` lie in the
//! exact ones and differ from `W` by the annuli at every orientation).

use super::sweep::{abs_sin_integral, Band};
use super::volume::{point_near_triangles, AreaBounds, Arm, TriangleIndex, FEW_TRIANGLES};
use crate::collision::BallModel;
use crate::geometry::{point_box_distance2, Disc, PointBins, P2};
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{RTree, AABB};
use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI, TAU};
use std::sync::OnceLock;

const EPS: f64 = f64::EPSILON;

/// How a disc covers a circle.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Cover {
    /// Certainly no arc of positive length.
    Nothing,
    /// Certainly the whole circle.
    All,
    /// The same disc (equal centres and radii): one of the two is left out.
    Same,
    /// The angles within `half` of the direction to the disc's centre ([`Gap::dir`]), each
    /// end within `err` of the exact one.
    Arc { half: f64, err: f64 },
}

/// The difference `c - q` of a circle's centre `q` and a disc's centre `c`, for [`Gap::cover`]
/// at several radii.
struct Gap {
    dx: f64,
    dy: f64,
    d2: f64,
    d: f64,
    /// A bound on `|d - exact distance|`.
    dd: f64,
    /// A bound on the absolute error of each coordinate of the difference (0 when both
    /// centres are exact).
    ae: f64,
    /// `2 dd / d` (rounded), the error of the direction `atan2` gives (not finite at `d = 0`,
    /// where [`Gap::cover`] does not read it).
    dir_err: f64,
}

impl Gap {
    fn new(q: [f64; 2], c: [f64; 2], ae: f64) -> Self {
        let (dx, dy) = (c[0] - q[0], c[1] - q[1]);
        let d2 = dx * dx + dy * dy;
        let d = d2.sqrt();
        Self {
            dx,
            dy,
            d2,
            d,
            dd: 0.0,
            ae: 0.0,
            dir_err: 0.0,
        }
        .with_error(ae)
    }

    /// The same difference with the coordinates' error `ae`.
    fn with_error(&self, ae: f64) -> Self {
        // The difference's rounding, its squares, the root.
        let dd = 4.0 * EPS * self.d + 2.0 * ae;
        Self {
            dd,
            ae,
            dir_err: 2.0 * dd / self.d * (1.0 + 2.0 * EPS),
            ..*self
        }
    }

    /// The direction from the circle's centre to the disc's.
    fn dir(&self) -> f64 {
        self.dy.atan2(self.dx)
    }

    /// How the disc of radius `r` covers the circle of radius `rho`.
    fn cover(&self, rho: f64, r: f64) -> Cover {
        let Self {
            d2,
            d,
            dd,
            ae,
            dir_err,
            ..
        } = *self;
        if r.is_nan() || r <= 0.0 {
            return Cover::Nothing;
        }
        if d2 == 0.0 {
            // Equal computed centres stay equal at every orientation (the same operations on
            // the same numbers); with exact centres, concentric.
            if rho == r {
                return Cover::Same;
            }
            if ae == 0.0 {
                return if r > rho { Cover::All } else { Cover::Nothing };
            }
        }
        let slack = 1.0 + 4.0 * EPS;
        if (d - dd) >= (rho + r) * slack {
            return Cover::Nothing;
        }
        if (d + dd + rho) * slack < r {
            return Cover::All;
        }
        if (d + dd + r) * slack < rho {
            return Cover::Nothing;
        }
        let unknown = Cover::Arc { half: PI, err: PI };
        // The law of cosines with `rho^2 - r^2` as a product (no cancellation for nearly
        // equal discs), and bounds on the errors of its numerator and denominator: the
        // rounding of the operations, `|d^2 - exact| <= dd (2 d + dd)` and
        // `|2 rho d - exact| <= 2 rho dd`.
        let num = (rho - r) * (rho + r) + d2;
        let den = 2.0 * rho * d;
        let dnum = 8.0 * EPS * ((rho - r).abs() * (rho + r) + d2) + dd * (2.0 * d + dd);
        let dden = 2.0 * rho * dd + 4.0 * EPS * den;
        if dden.is_nan() || den.is_nan() || dden >= 0.5 * den {
            return unknown;
        }
        // One division: `raw = num (1 / den)` is off by at most `3 eps |raw|`, and with
        // `x = dden / den <= 1/2`, `1 / (den - dden) <= (1 / den) (1 + 2 x)`.
        let inv = 1.0 / den;
        let raw = num * inv;
        let x = dden * inv;
        let dc = ((dnum + raw.abs() * dden) * inv * (1.0 + 2.0 * x) + 4.0 * EPS * raw.abs())
            * (1.0 + 16.0 * EPS);
        let c0 = raw.clamp(-1.0, 1.0);
        let half = c0.acos();
        // Either bound holds where it is defined (the derivative bound for `top < 1`): take the
        // one that looks smaller, `lip <= hoelder` being `dc <= (pi^2 / 2) (1 - top^2)`.
        let top = c0.abs() + dc;
        let room = 1.0 - top * top;
        let eg = if top < 1.0 && dc <= 0.5 * PI * PI * room {
            dc / room.sqrt()
        } else {
            PI * FRAC_1_SQRT_2 * dc.sqrt()
        } + 4.0 * EPS;
        // atan2 of a difference with these errors, and the ends' own rounding (`alpha -+ g`,
        // the turn added when wrapping).
        let err = eg + 16.0 * EPS + dir_err + 8.0 * EPS * TAU;
        if err.is_nan() {
            return unknown;
        }
        Cover::Arc {
            half,
            err: err.min(PI),
        }
    }
}

/// Pushes the angular interval(s) within `[0, 2 pi]` of `[dir - half, dir + half]` that meet
/// the window `[w0, w1]` (others cannot cover what the caller keeps). True when one of them
/// holds the whole window.
#[inline]
fn push_interval(dir: f64, half: f64, [w0, w1]: [f64; 2], out: &mut Vec<[f64; 2]>) -> bool {
    if half.is_nan() || half <= 0.0 {
        return false;
    }
    let mut push = |iv: [f64; 2]| {
        if iv[0] <= w1 && iv[1] >= w0 {
            out.push(iv);
        }
        iv[0] <= w0 && iv[1] >= w1
    };
    if half >= PI {
        return push([0.0, TAU]);
    }
    let mut lo = dir - half;
    if lo < 0.0 {
        lo += TAU;
    }
    let hi = lo + 2.0 * half;
    if hi > TAU {
        // `|`, not `||`: both pieces are pushed.
        push([lo, TAU]) | push([0.0, hi - TAU])
    } else {
        push([lo, hi])
    }
}

/// The complement in `[0, 2 pi]` of the union of `iv` (sorted in place), intersected with the
/// sorted disjoint intervals `keep`, into `out`.
fn free_within(iv: &mut [[f64; 2]], keep: &[[f64; 2]], out: &mut Vec<[f64; 2]>) {
    iv.sort_unstable_by(|a, b| a[0].total_cmp(&b[0]));
    // The gaps come in increasing order: `y` skips the kept intervals that end before one.
    let mut y = 0;
    let mut emit = |g0: f64, g1: f64| {
        while y < keep.len() && keep[y][1] <= g0 {
            y += 1;
        }
        for k in &keep[y..] {
            if k[0] >= g1 {
                break;
            }
            let (lo, hi) = (g0.max(k[0]), g1.min(k[1]));
            if lo < hi {
                out.push([lo, hi]);
            }
        }
    };
    let mut at = 0.0;
    for s in iv.iter() {
        if s[0] > at {
            emit(at, s[0]);
        }
        at = f64::max(at, s[1]);
    }
    if at < TAU {
        emit(at, TAU);
    }
}

/// One obstacle's union arcs and the bound on the total angle they may be off by.
type ObstacleArcs = (Vec<[f64; 2]>, f64);

/// Per object disc `i` and obstacle disc `j`, the arcs of the circle of
/// `B(X_j, r_i + R_j + tol)` that no other `B(X_k, r_i + R_k + tol)` holds (computed, with the
/// bound `s` on the total angle they may be off by), in the obstacles' frame: the union of one
/// object disc's collision discs only translates with the orientation. Object discs of equal
/// radius share them. Each obstacle's arcs are computed on first use (most obstacles never come
/// near a bounded component: 287 of 698 on paper:R=4, 5,773 of 57,341 on maze:size=24), by the
/// same function whichever thread asks first, so the numbers do not depend on the order.
pub struct UnionArcs {
    of_object: Vec<usize>,
    /// The distinct object radii.
    radii: Vec<f64>,
    tol: f64,
    /// The bound on the error of the centres' differences at any orientation.
    ae: f64,
    /// Per distinct object radius, per obstacle: its arcs and their error `s`, once computed.
    sets: Vec<Vec<OnceLock<ObstacleArcs>>>,
}

impl UnionArcs {
    pub fn new(ball: &BallModel, object: &[Disc], tol: f64) -> Self {
        let mut radii: Vec<f64> = Vec::new();
        let mut of_object = Vec::with_capacity(object.len());
        for d in object {
            match radii.iter().position(|&r| r == d.r) {
                Some(k) => of_object.push(k),
                None => {
                    of_object.push(radii.len());
                    radii.push(d.r);
                }
            }
        }
        let obstacles = ball.obstacles();
        // At `psi` the centres are the rounded `X_j - v`: their differences are off from
        // `X_j - X_k` by a few units in the last place of the coordinates.
        let x_max = obstacles
            .iter()
            .map(|o| o.x.abs().max(o.y.abs()))
            .fold(0.0, f64::max);
        let y_max = object.iter().map(|d| d.x.hypot(d.y)).fold(0.0, f64::max);
        let ae = 4.0 * EPS * (x_max + y_max) * (1.0 + 1e-9);
        let sets = radii
            .iter()
            .map(|_| (0..obstacles.len()).map(|_| OnceLock::new()).collect())
            .collect();
        Self {
            of_object,
            radii,
            tol,
            ae,
            sets,
        }
    }

    /// The arcs of object radius `radii[set]`'s collision disc with obstacle `ko` of `ball`
    /// (the ball model `new` was given), and their error.
    fn compute(&self, ball: &BallModel, set: usize, ko: usize) -> ObstacleArcs {
        let (r, tol, ae) = (self.radii[set], self.tol, self.ae);
        let obstacles = ball.obstacles();
        let r_max = ball.max_obstacle_radius();
        let o = &obstacles[ko];
        let (q, rho) = ([o.x, o.y], r + o.r + tol);
        let mut iv = Vec::new();
        let mut arcs = Vec::new();
        let (mut all, mut s) = (false, 0.0);
        let near = ball
            .obstacle_indices_near(&P2::new(o.x, o.y), rho + r + r_max + tol)
            .map(|k| (k, &obstacles[k]));
        for (kb, b) in near {
            if kb == ko {
                continue;
            }
            let gap = Gap::new(q, [b.x, b.y], ae);
            match gap.cover(rho, r + b.r + tol) {
                Cover::Nothing => {}
                Cover::Same if kb > ko => {}
                Cover::All | Cover::Same => {
                    all = true;
                    break;
                }
                Cover::Arc { half, err } => {
                    push_interval(gap.dir(), half - err, [0.0, TAU], &mut iv);
                    s += 4.0 * err;
                }
            }
        }
        if all {
            s = 0.0;
        } else {
            free_within(&mut iv, &[[0.0, TAU]], &mut arcs);
        }
        (arcs, s)
    }

    /// The arcs of object disc `obj`'s collision disc with obstacle `ob`, and their error
    /// (`ball` the ball model `new` was given).
    fn arcs(&self, ball: &BallModel, obj: usize, ob: usize) -> (&[[f64; 2]], f64) {
        let set = self.of_object[obj];
        debug_assert_eq!(ball.obstacles().len(), self.sets[set].len());
        let (arcs, s) = self.sets[set][ob].get_or_init(|| self.compute(ball, set, ob));
        (arcs, *s)
    }
}

/// An edge's box (`lo`, `hi`) and the edge.
type BoxedEdge = ([f64; 2], [f64; 2], [[f64; 2]; 2]);

type EdgeBox = GeomWithData<Rectangle<[f64; 2]>, [[f64; 2]; 2]>;

/// The boundary of a component's region in one slice: the edges of its triangles that no other
/// of its triangles shares, and their vertices.
pub(super) struct RegionBoundary {
    edges: RTree<EdgeBox>,
    /// When there are at most [`FEW_TRIANGLES`] edges (and then an empty tree): the edges with
    /// their boxes, scanned in order (cheaper there than the tree).
    few: Vec<BoxedEdge>,
    vertices: Vec<[f64; 2]>,
    /// The largest absolute coordinate of the triangles.
    magnitude: f64,
    /// The centre of their bounding box.
    origin: [f64; 2],
    /// A coarse grid over the triangles' bounding box: `lo`, cell size, cells per side, and
    /// per cell the number of cells at or below-left of it that some triangle's box meets
    /// (a summed-area table, so a box query is four lookups).
    grid: ([f64; 2], f64, usize, Vec<u32>),
}

impl RegionBoundary {
    pub(super) fn new(tris: &[[[f64; 2]; 3]]) -> Self {
        let key = |p: [f64; 2]| (p[0].to_bits(), p[1].to_bits());
        let mut edges: Vec<([f64; 2], [f64; 2])> = Vec::with_capacity(3 * tris.len());
        for t in tris {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                edges.push(if key(a) <= key(b) { (a, b) } else { (b, a) });
            }
        }
        edges.sort_unstable_by_key(|&(a, b)| (key(a), key(b)));
        let mut once = Vec::new();
        let mut i = 0;
        while i < edges.len() {
            let mut j = i + 1;
            while j < edges.len()
                && key(edges[j].0) == key(edges[i].0)
                && key(edges[j].1) == key(edges[i].1)
            {
                j += 1;
            }
            if j - i == 1 {
                once.push(edges[i]);
            }
            i = j;
        }
        let mut vertices: Vec<[f64; 2]> = once.iter().flat_map(|&(a, b)| [a, b]).collect();
        vertices.sort_unstable_by_key(|&p| key(p));
        vertices.dedup_by_key(|p| key(*p));
        let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
        let mut magnitude: f64 = 0.0;
        for t in tris {
            for v in t {
                for k in 0..2 {
                    lo[k] = lo[k].min(v[k]);
                    hi[k] = hi[k].max(v[k]);
                    magnitude = magnitude.max(v[k].abs());
                }
            }
        }
        let origin = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
        let n = 16usize;
        let side = (hi[0] - lo[0]).max(hi[1] - lo[1]) * (1.0 + 1e-9) / n as f64;
        let mut table = vec![0u32; (n + 1) * (n + 1)];
        if side > 0.0 && side.is_finite() {
            let cell = |x: f64, o: f64| (((x - o) / side).floor().max(0.0) as usize).min(n - 1);
            let mut marked = vec![false; n * n];
            for t in tris {
                let (a, b) = super::graph::tri_box(t);
                for iy in cell(a[1], lo[1])..=cell(b[1], lo[1]) {
                    for ix in cell(a[0], lo[0])..=cell(b[0], lo[0]) {
                        marked[iy * n + ix] = true;
                    }
                }
            }
            for iy in 0..n {
                for ix in 0..n {
                    table[(iy + 1) * (n + 1) + ix + 1] = marked[iy * n + ix] as u32
                        + table[iy * (n + 1) + ix + 1]
                        + table[(iy + 1) * (n + 1) + ix]
                        - table[iy * (n + 1) + ix];
                }
            }
        }
        let boxed = once.iter().map(|&(a, b)| {
            let lo = [a[0].min(b[0]), a[1].min(b[1])];
            let hi = [a[0].max(b[0]), a[1].max(b[1])];
            (lo, hi, [a, b])
        });
        let (edges, few) = if once.len() <= FEW_TRIANGLES {
            (RTree::new(), boxed.collect())
        } else {
            let items = boxed
                .map(|(lo, hi, e)| GeomWithData::new(Rectangle::from_corners(lo, hi), e))
                .collect();
            (RTree::bulk_load(items), Vec::new())
        };
        Self {
            edges,
            few,
            vertices,
            magnitude,
            origin,
            grid: (lo, side, n, table),
        }
    }

    /// False only if no triangle comes within `dist` of `p`: the box `p +- dist` meets no
    /// grid cell that a triangle's bounding box meets (a point of a triangle within `dist`
    /// lies in the box and in a cell its triangle's box meets). Padded against rounding.
    fn may_reach_triangles(&self, p: [f64; 2], dist: f64) -> bool {
        let (lo, side, n, table) = &self.grid;
        let (side, n) = (*side, *n);
        if !(side > 0.0 && side.is_finite()) {
            return true;
        }
        let d = dist * (1.0 + 1e-9) + side * 1e-9;
        let top = lo[0] + side * n as f64;
        let right = lo[1] + side * n as f64;
        if p[0] + d < lo[0] || p[1] + d < lo[1] || p[0] - d > top || p[1] - d > right {
            return false;
        }
        let cell = |x: f64, o: f64| {
            let c = ((x - o) / side).floor();
            (c.max(0.0) as usize).min(n - 1)
        };
        // One more cell on each side covers the rounding of the cell index.
        let (x0, x1) = (
            cell(p[0] - d, lo[0]).saturating_sub(1),
            (cell(p[0] + d, lo[0]) + 1).min(n - 1),
        );
        let (y0, y1) = (
            cell(p[1] - d, lo[1]).saturating_sub(1),
            (cell(p[1] + d, lo[1]) + 1).min(n - 1),
        );
        let at = |x: usize, y: usize| table[y * (n + 1) + x] as i64;
        at(x1 + 1, y1 + 1) - at(x0, y1 + 1) - at(x1 + 1, y0) + at(x0, y0) > 0
    }

    /// Whether some boundary edge comes within `dist` of `p` (or a hair farther).
    fn near(&self, p: [f64; 2], dist: f64) -> bool {
        let d = dist * (1.0 + 1e-9);
        let (lo, hi) = ([p[0] - d, p[1] - d], [p[0] + d, p[1] + d]);
        if !self.few.is_empty() {
            // The tree's test: the edge's box meets the query's box.
            return self.few.iter().any(|(a, b, e)| {
                a[0] <= hi[0]
                    && lo[0] <= b[0]
                    && a[1] <= hi[1]
                    && lo[1] <= b[1]
                    && point_segment_distance2(*e, p) <= d * d
            });
        }
        let env = AABB::from_corners(lo, hi);
        self.edges
            .locate_in_envelope_intersecting(&env)
            .any(|g| point_segment_distance2(g.data, p) <= d * d)
    }
}

/// Squared distance from `p` to the segment `s`.
fn point_segment_distance2(s: [[f64; 2]; 2], p: [f64; 2]) -> f64 {
    let (a, b) = (s[0], s[1]);
    let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
    let (wx, wy) = (p[0] - a[0], p[1] - a[1]);
    let l2 = ux * ux + uy * uy;
    let t = if l2 > 0.0 {
        ((wx * ux + wy * uy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (wx - t * ux, wy - t * uy);
    ex * ex + ey * ey
}

/// One collision disc at `psi` for [`union_area`]: centre `q` (computed `X - v`), the exact
/// radius `r` (the disc is grown by `tol` here), its object disc and obstacle disc.
#[derive(Clone, Copy, Debug)]
pub(super) struct UnionDisc {
    pub q: [f64; 2],
    pub r: f64,
    pub obj: u32,
    pub ob: u32,
}

/// Deepest halving of an arc piece near the region's boundary.
const MAX_HALVINGS: u32 = 60;

/// Arc pieces longer than this are split before the test against the triangles.
const PIECE: f64 = PI / 8.0;

/// Reused buffers of [`exposed_pass`].
#[derive(Default)]
pub(super) struct ExposedScratch {
    iv: [Vec<[f64; 2]>; 2],
    near: Vec<[f64; 2]>,
    /// The near pieces' midpoints and the radii about them that hold the pieces.
    pieces: Vec<([f64; 2], f64)>,
    arcs: Vec<[f64; 2]>,
    free: Vec<[f64; 2]>,
    span: Vec<u32>,
    which: Vec<u32>,
    stack: Vec<(f64, f64, u32)>,
}

/// One pass over the exposed arcs of the collision discs at the centre `psi` of a
/// sub-interval of half-width `h`: the swept band of [`super::sweep`] and the bounds on
/// `area(T minus U)` of the module documentation (`None` when they cannot be certified this
/// way). `discs` must hold every collision disc (of the volume obstacles) that may meet `T`
/// in the sub-interval; `arcs` is built on `ball`, the volume obstacles' ball model;
/// `groups` holds per object disc `Rot(psi) Y` and its lever; `ae`
/// bounds the error of each coordinate of the computed centres (against `X - Rot(psi) Y`).
/// Also returns the annuli term `4 pi (r + R) tol` summed over `discs`, which the upper
/// bound holds already.
#[allow(clippy::too_many_arguments)]
pub(super) fn exposed_pass(
    discs: &[UnionDisc],
    ball: &BallModel,
    arcs: &UnionArcs,
    groups: &[Arm],
    h: f64,
    tol: f64,
    ae: f64,
    tris: &TriangleIndex,
    boundary: &RegionBoundary,
    scratch: &mut ExposedScratch,
) -> (Band, Option<AreaBounds>, f64) {
    let mut band = Band::default();
    let annuli: f64 = discs.iter().map(|d| 4.0 * PI * d.r * tol).sum::<f64>()
        * (1.0 + 2.0 * (discs.len() as f64 + 4.0) * EPS);
    let bad = |x: f64| x.is_nan() || x < 0.0;
    if discs.is_empty() || bad(tol) || bad(h) || bad(ae) {
        return (band, None, annuli);
    }
    let mut rho_max: f64 = 0.0;
    let mut mag = boundary.magnitude;
    let mut finite = true;
    for d in discs {
        finite &= d.q[0].is_finite() && d.q[1].is_finite() && d.r.is_finite() && d.r > 0.0;
        rho_max = rho_max.max(d.r + tol);
        mag = mag.max(d.q[0].abs()).max(d.q[1].abs());
    }
    if !finite || !(mag + rho_max).is_finite() || !annuli.is_finite() {
        return (band, None, annuli);
    }
    // The rounding of a piece's midpoint and of the distances to the triangles and edges, and
    // the centres' own error.
    let m = 64.0 * EPS * (mag + rho_max) + 4.0 * ae;
    // All discs binned by cells `2 rho_max` wide, for the boundary vertices' inside test of
    // [`green_area`].
    let centres: Vec<[f64; 2]> = discs.iter().map(|d| d.q).collect();
    let bins = PointBins::new(&centres, 2.0 * rho_max);
    // Per object disc, its discs binned by cells as wide as their largest radius, and that
    // radius's reach (rounded up as the test below rounds a disc's): a disc that can meet a
    // circle's near pieces has its centre within that reach of their box.
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); groups.len()];
    for (k, d) in discs.iter().enumerate() {
        members[d.obj as usize].push(k as u32);
    }
    let group_bins: Vec<(PointBins, f64)> = members
        .iter()
        .map(|m| {
            let c: Vec<[f64; 2]> = m.iter().map(|&k| discs[k as usize].q).collect();
            let r = m
                .iter()
                .map(|&k| discs[k as usize].r + tol)
                .fold(0.0, f64::max);
            let rb = (r * (1.0 + 1e-9) + 4.0 * ae) * (1.0 + 1e-9);
            (PointBins::new(&c, r), rb)
        })
        .collect();
    let o = boundary.origin;
    let ExposedScratch {
        iv,
        near,
        pieces,
        arcs: band_arcs,
        free,
        span,
        which,
        stack,
    } = scratch;
    // The last triangle a near piece was found near (consecutive circles are neighbours).
    let mut last_tri = None;
    // The last disc found to hold a circle's near pieces (see `holds` below).
    let mut last_holder: Option<u32> = None;
    free.clear();
    span.clear();
    which.clear();
    span.push(0u32);
    let mut err = 0.0;
    let (c1, c3) = (0.5 * h * h, h * h * h / 3.0);
    // Pass 1, per circle whose own arcs come near T: the arcs no disc of another object disc
    // holds (a superset of the exact ones, into `free`) and the error of their contributions;
    // the band of the arcs that discs of other object discs shrunk by the sweep's reach do
    // not hold.
    for (a, da) in discs.iter().enumerate() {
        let (own, mut s) = arcs.arcs(ball, da.obj as usize, da.ob as usize);
        if own.is_empty() {
            continue;
        }
        let ga = groups[da.obj as usize];
        let rho = da.r + tol;
        // The pieces of the own arcs within reach of T: a point swept to `q` in T lies within
        // `|d| <= h |Y|` of it, and the others hold no exposed point within `m` of T.
        let sweep = h * ga.lever + 2.0 * tol;
        let within = sweep.max(m);
        let bb = near_pieces(
            own,
            da.q,
            rho,
            within,
            tris,
            boundary,
            near,
            pieces,
            &mut last_tri,
        );
        if near.is_empty() {
            continue;
        }
        // The own arcs come sorted within `[0, 2 pi]` (from `free_within`), so do the near
        // pieces, and the window holds them all.
        let window = [near[0][0], near[near.len() - 1][1]];
        // Coverage by the discs of the other object discs: [0] grown as in `U` (the area),
        // [1] shrunk by both discs' reach (the band: the upper side's test, and for the lower
        // side, which needs only the circle's own reach, a smaller disc that holds less).
        for v in iv.iter_mut() {
            v.clear();
        }
        let mut full = [false; 2];
        // Side `k` of disc `b`: its radius, and whether it holds every near piece's disc
        // (with the rounding `m` of the midpoints and distances, and for the band, whose
        // centres are the exact ones, their error): then it holds the near pieces, and that
        // side needs no interval.
        let radius = |db: &UnionDisc, k: usize| {
            if k == 0 {
                db.r + tol
            } else {
                db.r - h * (ga.lever + groups[db.obj as usize].lever)
            }
        };
        let holds = |db: &UnionDisc, k: usize| {
            let inner = radius(db, k) * (1.0 - 4.0 * EPS) - m - [0.0, 4.0 * ae][k];
            pieces.iter().all(|&(p, e)| {
                let r = inner - e;
                let d2 = (db.q[0] - p[0]).powi(2) + (db.q[1] - p[1]).powi(2);
                r > 0.0 && d2 * (1.0 + 8.0 * EPS) <= r * r
            })
        };
        // The disc that held the last circle's pieces first: neighbouring circles are often
        // held by the same disc, and then the search below is not needed.
        if let Some(b) = last_holder {
            let db: &UnionDisc = &discs[b as usize];
            if db.obj != da.obj {
                for (k, f) in full.iter_mut().enumerate() {
                    *f = !(k > 0 && ga.lever == 0.0) && holds(db, k);
                }
            }
        }
        let groups_bins = members.iter().zip(&group_bins).enumerate();
        'cover: for (g, (mem, (gb, rb))) in groups_bins {
            if full[0] && (ga.lever == 0.0 || full[1]) {
                break 'cover;
            }
            if g == da.obj as usize {
                continue;
            }
            let (qlo, qhi) = (
                [bb[0][0] - rb, bb[0][1] - rb],
                [bb[1][0] + rb, bb[1][1] + rb],
            );
            for row in gb.rows_in_box(qlo, qhi) {
                for &i in row {
                    let b = mem[i as usize];
                    let db = discs[b as usize];
                    // A disc that misses the near pieces' box covers none of them.
                    let rb = (db.r + tol) * (1.0 + 1e-9) + 4.0 * ae;
                    if point_box_distance2(bb[0], bb[1], db.q) >= rb * rb {
                        continue;
                    }
                    // Nor does one that misses every near piece's disc (with the rounding of
                    // the midpoints and distances, `m`): its interval, if any, meets the
                    // window only between near pieces, where nothing is kept.
                    let misses = |&(p, e): &([f64; 2], f64)| {
                        let reach = rb + e + m;
                        (db.q[0] - p[0]).powi(2) + (db.q[1] - p[1]).powi(2) >= reach * reach
                    };
                    if pieces.iter().all(misses) {
                        continue;
                    }
                    for (k, f) in full.iter_mut().enumerate() {
                        if !(*f || k > 0 && ga.lever == 0.0) && holds(&db, k) {
                            *f = true;
                            last_holder = Some(b);
                        }
                    }
                    if full[0] && (ga.lever == 0.0 || full[1]) {
                        break 'cover;
                    }
                    // The area's union has the computed centres (exact numbers); the band's
                    // the exact `X - Rot(psi) Y`, within `ae` of them.
                    let gaps = {
                        let g = Gap::new(da.q, db.q, 0.0);
                        let e = g.with_error(ae);
                        [g, e]
                    };
                    let mut dir = None;
                    let radii = [radius(&db, 0), radius(&db, 1)];
                    for k in 0..2 {
                        if full[k] || (k > 0 && ga.lever == 0.0) {
                            continue;
                        }
                        let gap = &gaps[(k > 0) as usize];
                        match gap.cover(rho, radii[k]) {
                            Cover::Nothing => {}
                            // Left out as the later of two equal discs (the area), or kept
                            // (the band: less covered, more band).
                            Cover::Same if k > 0 || b as usize > a => {}
                            Cover::All | Cover::Same => full[k] = true,
                            Cover::Arc { half, err } => {
                                let dir = *dir.get_or_insert_with(|| gap.dir());
                                // The exact interval holds the computed one shrunk by its
                                // error; holding the whole window, it holds every near piece.
                                full[k] |= push_interval(dir, half - err, window, &mut iv[k]);
                                if k == 0 {
                                    s += 4.0 * err;
                                }
                            }
                        }
                    }
                    // Every near piece covered on every side: the other discs change nothing.
                    if full[0] && (ga.lever == 0.0 || full[1]) {
                        break 'cover;
                    }
                }
            }
        }
        if !full[0] {
            free_within(&mut iv[0], near, free);
            span.push(free.len() as u32);
            which.push(a as u32);
            let c = (da.q[0] - o[0]).hypot(da.q[1] - o[1]) * (1.0 + 4.0 * EPS)
                + 4.0 * EPS * mag
                + 2.0 * ae;
            err += 0.5 * rho * (rho + c) * s;
        }
        if ga.lever == 0.0 || full[1] {
            continue;
        }
        let beta = ga.rot[1].atan2(ga.rot[0]);
        band_arcs.clear();
        free_within(&mut iv[1], near, band_arcs);
        let mut sum = 0.0;
        for arc in band_arcs.iter() {
            let (lo, hi) = (arc[0], arc[1]);
            let sn = abs_sin_integral(hi - beta) - abs_sin_integral(lo - beta);
            let cs =
                abs_sin_integral(hi - beta + FRAC_PI_2) - abs_sin_integral(lo - beta + FRAC_PI_2);
            // The integrals move by at most the error of `beta` (a few units in the last
            // place) times the piece's angle: the last term covers it.
            sum += c1 * sn.abs() + c3 * cs.abs() + (c1 + c3) * 1e-12 * (hi - lo);
        }
        // The same arcs bound both sides.
        band.loss += rho * ga.lever * sum;
        band.gain += rho * ga.lever * sum;
    }
    // Rounding of the arcs' ends and of the integrals: far below this relative margin.
    band.loss *= 1.0 + 1e-9;
    band.gain *= 1.0 + 1e-9;
    let green = green_area(
        discs, tol, ae, m, mag, tris, boundary, &bins, free, span, which, stack, err,
    )
    .map(|g| {
        // From the union with the computed centres to that with the exact ones: both lie
        // between the computed discs grown and shrunk by `2 ae`, which differ by annuli.
        let moved = 4.0
            * PI
            * ae
            * (discs.len() as f64 * ae + discs.iter().map(|d| d.r + tol).sum::<f64>())
            * (1.0 + 2.0 * (discs.len() as f64 + 4.0) * EPS);
        AreaBounds {
            lower: ((g.lower - moved) * (1.0 - 2.0 * EPS)).max(0.0),
            upper: (g.upper + annuli + moved) * (1.0 + 4.0 * EPS),
        }
    });
    (band, green, annuli)
}

/// The pieces (at most [`PIECE`] long, merged where adjacent) of the arcs `own` of the circle
/// `(q, rho)` that come within `within` of the triangles, into `near` (each unmerged piece's
/// midpoint and the radius about it that holds the piece into `pieces`), and a box holding them
/// (`last`: see [`point_near_triangles`]).
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn near_pieces(
    own: &[[f64; 2]],
    q: [f64; 2],
    rho: f64,
    within: f64,
    tris: &TriangleIndex,
    boundary: &RegionBoundary,
    near: &mut Vec<[f64; 2]>,
    pieces: &mut Vec<([f64; 2], f64)>,
    last: &mut Option<[[f64; 2]; 3]>,
) -> [[f64; 2]; 2] {
    near.clear();
    pieces.clear();
    let mut bb = [[f64::MAX; 2], [f64::MIN; 2]];
    for arc in own {
        let count = ((arc[1] - arc[0]) / PIECE).ceil().max(1.0) as usize;
        let step = (arc[1] - arc[0]) / count as f64;
        for j in 0..count {
            let lo = arc[0] + j as f64 * step;
            let hi = if j + 1 == count { arc[1] } else { lo + step };
            let mid = 0.5 * (lo + hi);
            let (sm, cm) = mid.sin_cos();
            let p = [q[0] + rho * cm, q[1] + rho * sm];
            // Every point of the piece is within its arc's half-length of `p`.
            let e = 0.5 * rho * (hi - lo) * (1.0 + 1e-9);
            if boundary.may_reach_triangles(p, e + within)
                && point_near_triangles(tris, p, e + within, last)
            {
                for k in 0..2 {
                    bb[0][k] = bb[0][k].min(p[k] - e);
                    bb[1][k] = bb[1][k].max(p[k] + e);
                }
                pieces.push((p, e));
                match near.last_mut() {
                    Some(last) if last[1] == lo => last[1] = hi,
                    _ => near.push([lo, hi]),
                }
            }
        }
    }
    bb
}

/// Pass 2 of [`exposed_pass`]: the pieces of the exposed arcs inside T, their contributions,
/// and the checks that the boundary of T lies inside `U`.
#[allow(clippy::too_many_arguments)]
fn green_area(
    discs: &[UnionDisc],
    tol: f64,
    ae: f64,
    m: f64,
    mag: f64,
    tris: &TriangleIndex,
    boundary: &RegionBoundary,
    bins: &PointBins,
    free: &[[f64; 2]],
    span: &[u32],
    which: &[u32],
    stack: &mut Vec<(f64, f64, u32)>,
    mut err: f64,
) -> Option<AreaBounds> {
    let o = boundary.origin;
    let (mut sum, mut size, mut terms) = (0.0, 0.0, 0u64);
    // Arcs that run close along the boundary would need many pieces: past this budget, the
    // caller's per-triangle areas are cheaper.
    let mut budget = 64 * free.len() + 4096;
    let mut last = None;
    for (w, &a) in which.iter().enumerate() {
        let da = discs[a as usize];
        let rho = da.r + tol;
        let (cx, cy) = (da.q[0] - o[0], da.q[1] - o[1]);
        for arc in &free[span[w] as usize..span[w + 1] as usize] {
            stack.clear();
            stack.push((arc[0], arc[1], 0));
            while let Some((lo, hi, depth)) = stack.pop() {
                if budget == 0 {
                    return None;
                }
                budget -= 1;
                let mid = 0.5 * (lo + hi);
                let (sm, cm) = mid.sin_cos();
                let p = [da.q[0] + rho * cm, da.q[1] + rho * sm];
                // Every point of the piece is within half its arc's length of its midpoint.
                let e = 0.5 * rho * (hi - lo) * (1.0 + 1e-9);
                if boundary.near(p, e + m) {
                    if depth >= MAX_HALVINGS || e < m {
                        return None;
                    }
                    stack.push((lo, mid, depth + 1));
                    stack.push((mid, hi, depth + 1));
                    continue;
                }
                if !point_near_triangles(tris, p, 0.5 * m, &mut last) {
                    continue;
                }
                let (sa, ca) = lo.sin_cos();
                let (sb, cb) = hi.sin_cos();
                let g = 0.5 * (rho * (cx * (sb - sa) - cy * (cb - ca)) + rho * rho * (hi - lo));
                sum += g;
                size += g.abs();
                terms += 1;
                // Its rounding, and the centre's error (the contribution moves by at most
                // `rho |dc| (b - a)` when the centre moves by `dc`).
                err += 16.0
                    * EPS
                    * (2.0 * rho * (cx.abs() + cy.abs() + 2.0 * mag) + rho * rho * (hi - lo))
                    + 2.0 * rho * ae * (hi - lo);
            }
        }
    }
    // Every boundary vertex certainly inside some disc.
    let rho_max = discs.iter().map(|d| d.r + tol).fold(0.0, f64::max);
    let reach = rho_max * (1.0 + 1e-9);
    for v in &boundary.vertices {
        let (lo, hi) = ([v[0] - reach, v[1] - reach], [v[0] + reach, v[1] + reach]);
        let inside = bins.in_box(lo, hi).any(|b| {
            let d = discs[b as usize];
            let dist = (v[0] - d.q[0]).hypot(v[1] - d.q[1]);
            (dist * (1.0 + 4.0 * EPS) + 2.0 * EPS * mag + 2.0 * ae) * (1.0 + 4.0 * EPS) < d.r + tol
        });
        if !inside {
            return None;
        }
    }
    let area = -sum;
    let total = err + 2.0 * (terms as f64 + 1.0) * EPS * size;
    let bounds = AreaBounds {
        lower: ((area - total) * (1.0 - 4.0 * EPS)).max(0.0),
        upper: (area + total) * (1.0 + 4.0 * EPS),
    };
    if bounds.lower.is_finite() && bounds.upper.is_finite() {
        Some(bounds)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::slice::cells::FreeTriangle;
    use crate::slice::partition::SliceInterval;
    use crate::slice::volume::with_geometry;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Exact enough: `|p - c| - r` in double-double-free long hand, good to a few units in the
    /// last place of the coordinates, far below the margins the test leaves.
    fn signed_gap(p: [f64; 2], c: [f64; 2], r: f64) -> f64 {
        (p[0] - c[0]).hypot(p[1] - c[1]) - r
    }

    /// The covered interval with its error bound against the circle's points: every angle
    /// certainly inside the interval (by more than `err`) is a point inside the disc, every
    /// angle certainly outside is outside, on general, nearly tangent, nearly identical and
    /// far-from-origin pairs.
    #[test]
    fn covered_interval_and_its_error_bound_hold() {
        let mut rng = ChaCha8Rng::seed_from_u64(16);
        let mut arcs = 0;
        for case in 0..3000 {
            let off = [0.0, 1e3, 1e7][case % 3];
            let q = [
                off + rng.random_range(-5.0..5.0),
                off + rng.random_range(-5.0..5.0),
            ];
            let rho: f64 = rng.random_range(0.2..3.0);
            let r: f64 = match case % 4 {
                0 => rng.random_range(0.1..4.0),
                1 => rho,
                _ => rho * (1.0 + rng.random_range(-1e-9..1e-9)),
            };
            let a = rng.random_range(0.0..TAU);
            let d = match case % 5 {
                0 => rng.random_range(0.0..rho + r),
                1 => rho + r - rng.random_range(0.0..1e-9),
                2 => (rho - r).abs() + rng.random_range(0.0..1e-9),
                3 => rng.random_range(0.0..1e-12),
                _ => rng.random_range(0.0..2.0 * (rho + r)),
            };
            let c = [q[0] + d * a.cos(), q[1] + d * a.sin()];
            let gap = Gap::new(q, c, 0.0);
            match gap.cover(rho, r) {
                Cover::Nothing | Cover::Same => {
                    // No circle point inside the disc by a visible margin.
                    for k in 0..64 {
                        let t = TAU * k as f64 / 64.0;
                        let p = [q[0] + rho * t.cos(), q[1] + rho * t.sin()];
                        assert!(signed_gap(p, c, r) > -1e-9 * (1.0 + off), "{case}");
                    }
                }
                Cover::All => {
                    for k in 0..64 {
                        let t = TAU * k as f64 / 64.0;
                        let p = [q[0] + rho * t.cos(), q[1] + rho * t.sin()];
                        assert!(signed_gap(p, c, r) < 1e-9 * (1.0 + off), "{case}");
                    }
                }
                Cover::Arc { half, err } => {
                    arcs += 1;
                    assert!(err >= 0.0 && half >= 0.0, "{case}");
                    let dir = gap.dir();
                    for k in 0..200 {
                        let t = dir + (k as f64 / 100.0 - 1.0) * PI;
                        let p = [q[0] + rho * t.cos(), q[1] + rho * t.sin()];
                        let off_by = (t - dir).abs();
                        // A margin for the test's own evaluation of the points.
                        let slack = if off == 0.0 { 1e-11 } else { 1e-6 } / rho;
                        if off_by < half - err - slack {
                            assert!(signed_gap(p, c, r) <= 1e-13 * (1.0 + off), "{case} in");
                        } else if off_by > half + err + slack {
                            assert!(signed_gap(p, c, r) >= -1e-13 * (1.0 + off), "{case} out");
                        }
                    }
                }
            }
        }
        assert!(arcs > 1000, "{arcs}");
    }

    /// With an error `ae` on each coordinate of the centres' difference (the band's exact
    /// centres), the covered interval shrunk by its error bound lies inside the cover of the
    /// disc at every difference within `ae`, and the interval grown by it holds that cover:
    /// `ae` large enough (1e-4 to 1e-2 of the radii) that the test's own rounding is far
    /// below it, and the difference's corners and random points of its box tried.
    #[test]
    fn covered_interval_holds_with_an_error_on_the_difference() {
        let mut rng = ChaCha8Rng::seed_from_u64(61);
        let (mut arcs, mut tight) = (0, 0);
        for case in 0..2000 {
            let q = [rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0)];
            let rho: f64 = rng.random_range(0.5..3.0);
            let r: f64 = rng.random_range(0.3..3.0);
            let ae = rho * [1e-4, 1e-3, 1e-2][case % 3];
            let a = rng.random_range(0.0..TAU);
            let d = rng.random_range((rho - r).abs() + 4.0 * ae..rho + r - 4.0 * ae);
            let c = [q[0] + d * a.cos(), q[1] + d * a.sin()];
            let Cover::Arc { half, err } = Gap::new(q, c, ae).cover(rho, r) else {
                continue;
            };
            arcs += 1;
            let dir = Gap::new(q, c, ae).dir();
            for j in 0..12 {
                let e = match j {
                    0..4 => [[-ae, -ae], [-ae, ae], [ae, -ae], [ae, ae]][j],
                    _ => [rng.random_range(-ae..ae), rng.random_range(-ae..ae)],
                };
                let ce = [c[0] + e[0], c[1] + e[1]];
                for k in 0..400 {
                    let t = dir + (k as f64 / 200.0 - 1.0) * PI;
                    let p = [q[0] + rho * t.cos(), q[1] + rho * t.sin()];
                    let off_by = (t - dir).abs();
                    let g = signed_gap(p, ce, r);
                    if off_by < half - err - 1e-9 {
                        assert!(g <= 1e-12, "{case} {j}: in, gap {g}");
                    } else if off_by > half + err + 1e-9 {
                        assert!(g >= -1e-12, "{case} {j}: out, gap {g}");
                    }
                    // Points the difference's error decides: the bound is not idle.
                    if (off_by - half).abs() < err && (off_by - half).abs() > 0.5 * err {
                        tight += 1;
                    }
                }
            }
        }
        assert!(arcs > 1000 && tight > 1000, "{arcs} {tight}");
        // Equal computed centres: the exact ones may differ by the error, so neither "all" nor
        // "nothing" unless it holds for every difference within it.
        for case in 0..200 {
            let q = [rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0)];
            let rho: f64 = rng.random_range(0.5..3.0);
            let ae = rho * 1e-3;
            let r = rho + ae * rng.random_range(-4.0..4.0);
            let cover = Gap::new(q, q, ae).cover(rho, r);
            for e in [[-ae, -ae], [-ae, ae], [ae, -ae], [ae, ae]] {
                let ce = [q[0] + e[0], q[1] + e[1]];
                let gaps: Vec<f64> = (0..64)
                    .map(|k| {
                        let t = TAU * k as f64 / 64.0;
                        signed_gap([q[0] + rho * t.cos(), q[1] + rho * t.sin()], ce, r)
                    })
                    .collect();
                match cover {
                    Cover::All => assert!(gaps.iter().all(|&g| g <= 0.0), "{case} all"),
                    Cover::Nothing => assert!(gaps.iter().all(|&g| g >= 0.0), "{case} none"),
                    _ => {}
                }
            }
        }
    }

    /// `push_interval` says it holds the window exactly when one of the pieces it pushes
    /// holds it (the cover's early stop relies on it), across the wrap at `2 pi`.
    #[test]
    fn push_interval_holds_the_window_only_when_one_piece_does() {
        let holds = |dir: f64, half: f64, w: [f64; 2]| {
            let mut out = Vec::new();
            let h = push_interval(dir, half, w, &mut out);
            // The answer against the pushed pieces themselves.
            assert_eq!(
                h,
                out.iter().any(|iv| iv[0] <= w[0] && iv[1] >= w[1]),
                "{dir} {half} {w:?}"
            );
            (h, out.len())
        };
        // [0.5, 1.5]: held inside, not when either end sticks out.
        assert_eq!(holds(1.0, 0.5, [0.6, 1.4]), (true, 1));
        assert_eq!(holds(1.0, 0.5, [0.4, 1.4]), (false, 1));
        assert_eq!(holds(1.0, 0.5, [0.6, 1.6]), (false, 1));
        assert_eq!(holds(1.0, 0.5, [0.5, 1.5]), (true, 1));
        // Across the wrap: [2 pi - 0.2, 2 pi] and [0, 0.4], each pushed only where it meets
        // the window.
        assert_eq!(holds(0.1, 0.3, [0.05, 0.3]), (true, 1));
        assert_eq!(holds(0.1, 0.3, [6.1, 6.2]), (true, 1));
        assert_eq!(holds(0.1, 0.3, [0.05, 0.5]), (false, 1));
        assert_eq!(holds(0.1, 0.3, [1.0, 2.0]), (false, 0));
        // Two pieces that meet the window, neither holding it.
        assert_eq!(holds(0.1, 0.3, [0.3, 6.1]), (false, 2));
        assert_eq!(holds(0.1, 0.3, [0.05, 6.2]), (false, 2));
        // A whole turn holds every window; nothing or NaN holds none and pushes nothing.
        assert_eq!(holds(2.0, PI, [0.0, TAU]), (true, 1));
        assert_eq!(holds(2.0, 0.0, [1.9, 2.1]), (false, 0));
        assert_eq!(holds(2.0, f64::NAN, [1.9, 2.1]), (false, 0));
    }

    /// The squared distance from a point to a segment (the boundary edges' nearness test
    /// rests on it: too large a value would let an exposed piece that crosses the region's
    /// boundary count by its midpoint) against the nearest of 20,001 points along the segment,
    /// with degenerate, short and long segments, points beside, beyond and on them, at the
    /// origin and at 1e6.
    #[test]
    fn point_segment_distance_is_the_distance_to_the_nearest_point() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        for case in 0..600 {
            let off = if case % 3 == 2 { 1e6 } else { 0.0 };
            let a = [
                off + rng.random_range(-3.0..3.0),
                off + rng.random_range(-3.0..3.0),
            ];
            let len = [0.0, 1e-3, 1.0, 5.0][case % 4];
            let t = rng.random_range(0.0..TAU);
            let b = [a[0] + len * t.cos(), a[1] + len * t.sin()];
            let p = match case % 5 {
                // On the segment's line, beyond either end or on it.
                0 => {
                    let s = rng.random_range(-1.5..2.5);
                    [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]
                }
                _ => [
                    a[0] + rng.random_range(-6.0..6.0),
                    a[1] + rng.random_range(-6.0..6.0),
                ],
            };
            let n = 20_000;
            let sampled = (0..=n)
                .map(|k| {
                    let s = k as f64 / n as f64;
                    let q = [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])];
                    (p[0] - q[0]).hypot(p[1] - q[1])
                })
                .fold(f64::INFINITY, f64::min);
            let got = point_segment_distance2([a, b], p).sqrt();
            // The sampled points are at most half a step from the nearest point.
            let slack = 0.5 * len / n as f64 + 1e-9 * (1.0 + off);
            assert!(
                got <= sampled + 1e-9 * (1.0 + off) && got >= sampled - slack,
                "case {case}: {got} against {sampled} (segment {a:?} {b:?}, point {p:?})"
            );
        }
    }

    /// The near pieces of a circle's own arcs hold every point of the arcs within reach of
    /// the triangles (an exact distance, sampled densely along the arcs), for arcs from a
    /// hundredth of a turn to the whole circle (long arcs are cut into several pieces) and
    /// triangles of every size around the circle.
    #[test]
    fn near_pieces_hold_every_point_of_the_arcs_within_reach() {
        use crate::geometry::point_triangle_distance2;
        let mut rng = ChaCha8Rng::seed_from_u64(30);
        let (mut near_points, mut cut) = (0usize, 0usize);
        for case in 0..200 {
            let q = [rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0)];
            let rho = rng.random_range(0.5..3.0);
            // Few triangles (scanned), or more than `FEW_TRIANGLES` (the tree).
            let count = if case % 4 == 3 { 70..90 } else { 1..6 };
            let tris: Vec<[[f64; 2]; 3]> = (0..rng.random_range(count))
                .map(|_| {
                    let c = [
                        q[0] + rng.random_range(-4.0..4.0),
                        q[1] + rng.random_range(-4.0..4.0),
                    ];
                    let s = rng.random_range(0.05..2.0);
                    [0, 1, 2].map(|_| {
                        [
                            c[0] + rng.random_range(-s..s),
                            c[1] + rng.random_range(-s..s),
                        ]
                    })
                })
                .collect();
            let mut own: Vec<[f64; 2]> = Vec::new();
            let mut at = 0.0;
            while at < TAU {
                let lo: f64 = at + rng.random_range(0.0..1.0);
                let hi = (lo + rng.random_range(0.06..TAU)).min(TAU);
                if lo < hi {
                    own.push([lo, hi]);
                    cut += usize::from(hi - lo > PIECE);
                }
                at = hi + 0.05;
            }
            let within = rng.random_range(0.0..0.5);
            let (index, boundary) = (TriangleIndex::new(&tris), RegionBoundary::new(&tris));
            let (mut near, mut pieces) = (Vec::new(), Vec::new());
            near_pieces(
                &own,
                q,
                rho,
                within,
                &index,
                &boundary,
                &mut near,
                &mut pieces,
                &mut None,
            );
            for arc in &own {
                for k in 0..=400 {
                    let t = arc[0] + (arc[1] - arc[0]) * k as f64 / 400.0;
                    let p = [q[0] + rho * t.cos(), q[1] + rho * t.sin()];
                    let d2 = tris
                        .iter()
                        .map(|tr| point_triangle_distance2(tr, p))
                        .fold(f64::INFINITY, f64::min);
                    if d2 > within * within * (1.0 - 1e-6) {
                        continue;
                    }
                    near_points += 1;
                    assert!(
                        near.iter().any(|n| n[0] - 1e-12 <= t && t <= n[1] + 1e-12),
                        "case {case}: angle {t} of arc {arc:?} is within reach but in no near \
                         piece {near:?}"
                    );
                }
            }
        }
        assert!(
            near_points > 2000 && cut > 100,
            "{near_points} points, {cut} long arcs"
        );
    }

    /// The region's two nearness tests against brute force: `may_reach_triangles` must answer
    /// true wherever some triangle comes within the distance, and `near` wherever some boundary
    /// edge does (exact distances to every triangle and to every edge no other triangle shares),
    /// for regions of 1 to 99 triangles, points inside, beside and far from them.
    #[test]
    fn region_nearness_tests_never_miss_a_near_triangle_or_edge() {
        use crate::geometry::point_triangle_distance2;
        let mut rng = ChaCha8Rng::seed_from_u64(40);
        let (mut near_tri, mut near_edge) = (0usize, 0usize);
        for case in 0..300 {
            let off = if case % 3 == 2 { 1e5 } else { 0.0 };
            // A fan of triangles around a centre: shared edges inside, a boundary outside.
            let c = [
                off + rng.random_range(-3.0..3.0),
                off + rng.random_range(-3.0..3.0),
            ];
            // Up to more than `FEW_TRIANGLES` triangles and edges (the trees).
            let n = rng.random_range(1..100usize);
            let ring: Vec<[f64; 2]> = (0..=n)
                .map(|k| {
                    let t = k as f64 / n as f64 * TAU * rng.random_range(0.3..1.0);
                    let r = rng.random_range(0.5..4.0);
                    [c[0] + r * t.cos(), c[1] + r * t.sin()]
                })
                .collect();
            let tris: Vec<[[f64; 2]; 3]> = ring.windows(2).map(|w| [c, w[0], w[1]]).collect();
            let boundary = RegionBoundary::new(&tris);
            let edges: Vec<[[f64; 2]; 2]> = ring
                .windows(2)
                .map(|w| [w[0], w[1]])
                .chain([[c, ring[0]], [c, ring[n]]])
                .collect();
            for _ in 0..200 {
                let p = [
                    c[0] + rng.random_range(-7.0..7.0),
                    c[1] + rng.random_range(-7.0..7.0),
                ];
                let dist = rng.random_range(0.0..2.0);
                let dt = tris
                    .iter()
                    .map(|t| point_triangle_distance2(t, p))
                    .fold(f64::INFINITY, f64::min)
                    .sqrt();
                if dt < dist * (1.0 - 1e-6) {
                    near_tri += 1;
                    assert!(
                        boundary.may_reach_triangles(p, dist),
                        "case {case}: a triangle {dt} from {p:?}, within {dist}, is missed"
                    );
                }
                let de = edges
                    .iter()
                    .map(|&e| point_segment_distance2(e, p))
                    .fold(f64::INFINITY, f64::min)
                    .sqrt();
                if de < dist * (1.0 - 1e-6) {
                    near_edge += 1;
                    assert!(
                        boundary.near(p, dist),
                        "case {case}: a boundary edge {de} from {p:?}, within {dist}, is missed"
                    );
                }
            }
        }
        assert!(
            near_tri > 5000 && near_edge > 5000,
            "{near_tri} {near_edge}"
        );
    }

    /// The free parts within the kept intervals, against a dense sampling of the circle.
    #[test]
    fn free_within_is_the_complement_inside_the_kept_intervals() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for case in 0..300 {
            let mut iv: Vec<[f64; 2]> = Vec::new();
            for _ in 0..rng.random_range(0..8) {
                let dir = rng.random_range(-PI..PI);
                push_interval(dir, rng.random_range(0.0..1.5), [0.0, TAU], &mut iv);
            }
            let mut keep: Vec<[f64; 2]> = Vec::new();
            let mut at = 0.0;
            while at < TAU {
                let lo: f64 = at + rng.random_range(0.0..1.0);
                let hi = (lo + rng.random_range(0.0..1.5)).min(TAU);
                if lo < hi {
                    keep.push([lo, hi]);
                }
                at = hi + 0.01;
            }
            let covered: Vec<[f64; 2]> = iv.clone();
            let mut out = Vec::new();
            free_within(&mut iv, &keep, &mut out);
            for w in out.windows(2) {
                assert!(w[0][1] <= w[1][0], "{case}: sorted and disjoint");
            }
            for k in 0..5000 {
                let t = TAU * (k as f64 + 0.5) / 5000.0;
                let inside = |l: &[[f64; 2]]| l.iter().any(|s| s[0] < t && t < s[1]);
                let want = inside(&keep) && !covered.iter().any(|s| s[0] <= t && t <= s[1]);
                let got = inside(&out);
                // Points at an interval's end may go either way.
                let near_end = covered
                    .iter()
                    .chain(&keep)
                    .any(|s| (s[0] - t).abs() < 1e-9 || (s[1] - t).abs() < 1e-9);
                assert!(near_end || want == got, "{case} at {t}: want {want}");
            }
        }
    }

    /// Each obstacle's union arcs ([`UnionArcs`]) end inside a disc that covers the circle
    /// there (the covered intervals are recorded shrunk by their error, so the computed arcs
    /// hold the exact ones), and their error is positive wherever a disc covers part of the
    /// circle. Random fields of equal and of unequal radii, at the origin and at 1e3; an end is
    /// checked where its nearest disc crosses the circle at an angle whose sine is at least
    /// 0.7, so that the check's own rounding (a few units in the last place) stays below the
    /// recorded error (at least 66 units in the last place of an angle) times the radius.
    #[test]
    fn union_arcs_end_inside_a_covering_disc_and_carry_their_error() {
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let (mut ends, mut partial) = (0usize, 0usize);
        for case in 0..8 {
            let off = if case % 2 == 0 { 0.0 } else { 1e3 };
            let obstacles: Vec<Disc> = (0..120)
                .map(|_| {
                    let r = if case % 4 < 2 {
                        0.4
                    } else {
                        rng.random_range(0.2..0.6)
                    };
                    Disc::new(
                        off + rng.random_range(-5.0..5.0),
                        off + rng.random_range(-5.0..5.0),
                        r,
                    )
                })
                .collect();
            let object = [Disc::new(0.0, 0.0, 0.3), Disc::new(1.5, 0.0, 0.3)];
            let tol = 1e-9;
            let ball = BallModel::from_discs(obstacles.clone(), object.to_vec());
            let union = UnionArcs::new(&ball, &object, tol);
            let obs = ball.obstacles();
            for (ko, o) in obs.iter().enumerate() {
                let (arcs, s) = union.arcs(&ball, 0, ko);
                let rho = object[0].r + o.r + tol;
                let rad = |k: usize| object[0].r + obs[k].r + tol;
                let whole = arcs.len() == 1 && arcs[0] == [0.0, TAU];
                if !arcs.is_empty() && !whole {
                    partial += 1;
                    assert!(s > 0.0, "case {case}, obstacle {ko}: error {s}");
                }
                for a in arcs.iter().flat_map(|arc| *arc) {
                    if a == 0.0 || a == TAU {
                        continue;
                    }
                    let (sn, cs) = a.sin_cos();
                    let p = [o.x + rho * cs, o.y + rho * sn];
                    let others = (0..obs.len()).filter(|&k| k != ko);
                    let gap = |k: usize| signed_gap(p, [obs[k].x, obs[k].y], rad(k));
                    let nearest = others
                        .clone()
                        .min_by(|&i, &j| gap(i).abs().total_cmp(&gap(j).abs()))
                        .expect("other discs");
                    let (n1, n2) = ([cs, sn], {
                        let d = [p[0] - obs[nearest].x, p[1] - obs[nearest].y];
                        let l = d[0].hypot(d[1]);
                        [d[0] / l, d[1] / l]
                    });
                    if (n1[0] * n2[1] - n1[1] * n2[0]).abs() < 0.7 {
                        continue;
                    }
                    ends += 1;
                    assert!(
                        others.clone().any(|k| gap(k) < 0.0),
                        "case {case}, obstacle {ko}: the arc end at {a} is outside every other \
                         disc (nearest {})",
                        gap(nearest)
                    );
                }
            }
        }
        assert!(
            ends > 500 && partial > 100,
            "{ends} ends, {partial} partial"
        );
    }

    /// A ring of overlapping obstacle discs and a region whose vertices are the ring's
    /// collision centres: the exposed-arc area is certified (no fallback), agrees with the
    /// per-triangle areas and does not change when every obstacle is given twice.
    #[test]
    fn exposed_arc_area_of_a_ring_agrees_with_the_triangles() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for case in 0..24 {
            let off = [0.0, 1e5][case % 2];
            let n = rng.random_range(10..30);
            let big = rng.random_range(6.0..12.0);
            let r_ob = 1.3 * PI * big / n as f64;
            let obstacles: Vec<Disc> = (0..n)
                .map(|k| {
                    let t = TAU * k as f64 / n as f64;
                    Disc::new(off + big * t.cos(), off + big * t.sin(), r_ob)
                })
                .collect();
            let object = match case % 3 {
                0 => vec![Disc::new(0.0, 0.0, 0.2)],
                1 => vec![Disc::new(-0.4, 0.0, 0.2), Disc::new(0.4, 0.0, 0.2)],
                _ => vec![
                    Disc::new(-0.5, 0.1, 0.15),
                    Disc::new(0.0, 0.0, 0.2),
                    Disc::new(0.6, -0.2, 0.15),
                ],
            };
            let lo = rng.random_range(0.0..6.0);
            let sl = SliceInterval {
                phi: lo + 0.05,
                lo,
                hi: lo + 0.1,
            };
            // The region: a fan over the collision centres of the first object disc at the
            // slice's middle (their discs cover the ring's edges).
            let (s, co) = (0.5 * (sl.lo + sl.hi)).sin_cos();
            let y = object[0];
            let v: Vec<[f64; 2]> = obstacles
                .iter()
                .map(|o| [o.x - (co * y.x - s * y.y), o.y - (s * y.x + co * y.y)])
                .collect();
            let free: Vec<FreeTriangle> = (1..n - 1)
                .map(|k| FreeTriangle {
                    p: [v[0], v[k], v[k + 1]],
                    rad: [0.0; 3],
                    comp: 0,
                })
                .collect();
            let tol = 1e-9 * (2.0 * big + 1e-5 * off);
            let measure = |obs: Vec<Disc>| {
                with_geometry(obs, &object, tol, |geo| {
                    geo.areas_at_middle(&sl, free.iter())
                })
            };
            let (green, tri) = measure(obstacles.clone());
            let g = green.unwrap_or_else(|| panic!("{case}: fell back"));
            let slack = 1e-9 * (1.0 + tri.upper);
            assert!(
                g.lower <= tri.upper + slack && tri.lower <= g.upper + slack,
                "{case}: {g:?} {tri:?}"
            );
            assert!(
                g.lower <= g.upper && g.upper - g.lower < 1e-6 * (1.0 + g.upper),
                "{case}: {g:?}"
            );
            assert!(tri.upper > 1.0, "{case}: the ring holds free area");
            let twice: Vec<Disc> = obstacles.iter().chain(&obstacles).copied().collect();
            let (again, _) = measure(twice);
            let h = again.unwrap_or_else(|| panic!("{case}: fell back with duplicates"));
            assert!(
                h.lower <= g.upper + slack && g.lower <= h.upper + slack,
                "{case}: {h:?} {g:?}"
            );
        }
    }

    /// Where the region's boundary leaves the union (a square larger than the discs), the
    /// exposed arcs cannot certify the area and the caller falls back.
    #[test]
    fn exposed_arc_area_falls_back_when_the_boundary_is_free() {
        let object = vec![Disc::new(0.0, 0.0, 0.5)];
        let obstacles = vec![Disc::new(0.0, 0.0, 1.0), Disc::new(3.0, 0.0, 1.0)];
        let sl = SliceInterval {
            phi: 0.05,
            lo: 0.0,
            hi: 0.1,
        };
        // Vertices at the two centres (inside) and two free corners.
        let (a, b, c, d) = ([0.0, 0.0], [3.0, 0.0], [3.0, 4.0], [0.0, 4.0]);
        let free = [
            FreeTriangle {
                p: [a, b, c],
                rad: [0.0; 3],
                comp: 0,
            },
            FreeTriangle {
                p: [a, c, d],
                rad: [0.0; 3],
                comp: 0,
            },
        ];
        let (green, tri) = with_geometry(obstacles, &object, 1e-9, |geo| {
            geo.areas_at_middle(&sl, free.iter())
        });
        assert!(green.is_none(), "{green:?}");
        assert!(tri.lower > 0.0);
    }

    /// One lone collision circle well inside a large region: its whole circle sweeps, so the
    /// band on each side is `rho |Y|` times the integral over the circle of
    /// `h^2 / 2 |sin(phi - beta)| + h^3 / 3 |cos(phi - beta)|`, that is `4 (h^2 / 2 + h^3 / 3)`
    /// (both integrals are 4 over a full turn), for any direction `beta` of the arm.
    #[test]
    fn the_band_of_a_lone_circle_is_its_closed_form() {
        use crate::slice::volume::TriangleIndex;
        let mut rng = ChaCha8Rng::seed_from_u64(41);
        for case in 0..40 {
            let y = [rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0)];
            let object = vec![Disc::new(y[0], y[1], 0.5)];
            let obstacles = vec![Disc::new(0.0, 0.0, 1.0)];
            let ball = BallModel::from_discs(obstacles, object.clone());
            let tol = 1e-9;
            let arcs = UnionArcs::new(&ball, &object, tol);
            let psi = rng.random_range(0.0..TAU);
            let h = [0.01, 0.1, 0.4][case % 3];
            let (sn, cs) = psi.sin_cos();
            let rot = [cs * y[0] - sn * y[1], sn * y[0] + cs * y[1]];
            let lever = y[0].hypot(y[1]);
            let groups = [Arm { rot, lever }];
            let q = [-rot[0], -rot[1]];
            let discs = [UnionDisc {
                q,
                r: 1.5,
                obj: 0,
                ob: 0,
            }];
            let (a, b, c, d) = (
                [q[0] - 5.0, q[1] - 5.0],
                [q[0] + 5.0, q[1] - 5.0],
                [q[0] + 5.0, q[1] + 5.0],
                [q[0] - 5.0, q[1] + 5.0],
            );
            let tris = [[a, b, c], [a, c, d]];
            let (band, _, _) = exposed_pass(
                &discs,
                &ball,
                &arcs,
                &groups,
                h,
                tol,
                0.0,
                &TriangleIndex::new(&tris),
                &RegionBoundary::new(&tris),
                &mut ExposedScratch::default(),
            );
            let want = (1.5 + tol) * lever * 4.0 * (h * h / 2.0 + h * h * h / 3.0);
            for got in [band.loss, band.gain] {
                assert!(
                    got >= want && got <= want * (1.0 + 1e-6),
                    "case {case}: band {got} against {want}"
                );
            }
        }
    }

    /// Where a boundary edge of the region leaves the union between two discs that hold its
    /// ends (every boundary vertex inside a disc, the edge's middle free), exposed arcs cross
    /// the edge: the pieces there stay near the boundary, so the caller falls back (counting
    /// such a piece by its midpoint would measure a pocket that T's edge cuts).
    #[test]
    fn exposed_arc_area_falls_back_when_an_edge_crosses_a_gap_between_discs() {
        let object = vec![Disc::new(0.0, 0.0, 0.5)];
        for (gap, off) in [(0.2, 0.0), (1.0, 0.0), (0.2, 1e5), (0.01, 0.0)] {
            let b = [off + 3.0 + gap, off];
            let obstacles = vec![Disc::new(off, off, 1.0), Disc::new(b[0], b[1], 1.0)];
            let sl = SliceInterval {
                phi: 0.05,
                lo: 0.0,
                hi: 0.1,
            };
            // A thin triangle from one centre to the other, its third vertex inside the first
            // disc: its edges from the far centre cross the gap.
            let free = [FreeTriangle {
                p: [[off, off], b, [off, off + 0.5]],
                rad: [0.0; 3],
                comp: 0,
            }];
            let (green, tri) = with_geometry(obstacles, &object, 1e-9 * (1.0 + off), |geo| {
                geo.areas_at_middle(&sl, free.iter())
            });
            assert!(tri.lower > 0.0, "{gap}: the gap holds free area: {tri:?}");
            assert!(green.is_none(), "{gap} {off}: {green:?} against {tri:?}");
        }
    }

    /// On real components (the paper's scene in tight and paper mode, a maze, a closed
    /// ring, a disc field of unequal radii... where the volume bounds apply), every slice's
    /// exposed-arc area intersects the per-triangle one, and most slices need no fallback.
    #[test]
    fn exposed_arc_areas_agree_with_the_triangles_on_real_components() {
        use crate::families::build_family;
        use crate::method::Solution;
        let cases: [(&str, &[(&str, &str)]); 4] = [
            ("paper:R=4", &[("mode", "tight"), ("eps_frac", "0.3")]),
            ("paper:R=10", &[("mode", "paper"), ("eps_frac", "0.3")]),
            ("maze:size=4", &[]),
            ("ring:gaps=0", &[]),
        ];
        for (spec, kv) in cases {
            let scene = build_family(spec).expect("family");
            let given = kv
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect();
            let sol = crate::slice::build_slice_solution(&scene, &given, 1).expect("solves");
            let (mut some, mut all) = (0, 0);
            for id in 0..sol.n_components {
                if !sol.component(id).bounded {
                    continue;
                }
                for (green, tri) in sol.areas_at_middles(id) {
                    all += 1;
                    let Some(g) = green else { continue };
                    some += 1;
                    let slack = 1e-9 * (1.0 + tri.upper);
                    assert!(g.lower <= g.upper, "{spec}: {g:?}");
                    assert!(
                        g.lower <= tri.upper + slack && tri.lower <= g.upper + slack,
                        "{spec} component {id}: {g:?} against {tri:?}"
                    );
                    // The error terms stay small (the annuli of the `2 tol` shrink dominate).
                    assert!(g.upper - g.lower <= 0.01 * (1.0 + g.upper), "{spec}: {g:?}");
                }
            }
            eprintln!("{spec}: {some} of {all} slices certified by the arcs");
            assert!(all > 0, "{spec}: no bounded component");
            assert!(
                10 * some >= 9 * all,
                "{spec}: {some} of {all} certified by the arcs"
            );
        }
    }
}
