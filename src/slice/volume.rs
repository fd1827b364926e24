//! Certified volume bounds of a bounded component (METHOD.md section 3; the volume estimate of
//! Varava et al., made two-sided and convergent).
//!
//! The component's region in slice k is the union `T_k` of its free triangles. Every free
//! configuration `(t, theta)` with `theta` in the slice's interval `U_k` that the solution
//! locates in the component has `t` in `T_k`, so the component's ball-model free volume is
//! `sum_k integral over U_k of area(T_k minus C(theta))`, where `C(theta)` is the union of the
//! collision discs `D_ij(theta) = B(X_j - Rot(theta) Y_i, r_i + R_j)` over all obstacle discs
//! `j` and object discs `i` (not only the slice's pruned, shrunk ones).
//!
//! **Buried obstacles.** The collision discs come from the obstacles that
//! [`super::buried::volume_obstacles`] keeps: an obstacle disc certainly buried in the others
//! once all grow by the smallest growth the bounds measure a union at (`r_i - tol`) is left
//! out. Its collision discs then lie in the union of the kept ones for every object disc,
//! orientation and larger growth, so the union both bounds measure is the same, and so are
//! its boundary arcs. The swept band's exposure test ([`super::sweep`]) shrinks the discs of
//! other object discs further; there a left-out disc only makes less of a circle covered,
//! which counts more band. Equal obstacle radii only.
//!
//! **Sub-intervals.** The integral over `U_k` is cut into sub-intervals `V` independent of the
//! connectivity slices: `U_k` halved `a` times gives `2^a` intervals of half-width `h_V`
//! centred at `psi`. Per `V`, with `A(psi) = area(T_k minus C(psi))`:
//!
//! - lower: `|V| A(psi) - loss(V)`, where `loss(V)` bounds the integral over `V` of the area
//!   free at `psi` and in collision at `theta`;
//! - upper: `|V| A(psi) + gain(V)`, where `gain(V)` bounds the integral of the area in
//!   collision at `psi` and free at `theta`; at most `|V| area(T_k)`.
//!
//! Both bands come from the swept boundaries of [`super::sweep`]: the collision discs of one
//! object disc translate together, so only the exposed boundary of each object disc's union
//! sweeps, by `(1 - cos t) u - sin t u'`. To first order the band is `h^2 / 2` times the
//! boundary's `|n . u'|` integral per sub-interval, where growing every disc by its motion
//! `h |Y_i|` (the bound of METHOD.md section 3's example, used before issue 16's second pass)
//! cost `2 h^2 |Y_i|` per unit of boundary: about six times less. A half of `V` has half the
//! band per unit of boundary at a quarter of `h^2`, and the nested combination below keeps
//! every level inside its parent.
//!
//! **Areas from the exposed arcs.** `A(psi)` and the band come from one pass over the union's
//! exposed arcs near the region ([`super::exposed`]): by Green's theorem, once the region's
//! boundary is certified inside the union, `A(psi)` is a sum over the exposed arcs inside the
//! region, with explicit error bounds. Where that certificate fails, the per-triangle areas
//! below are used instead (with the discs grown by the centres' error too and the annuli of
//! [`super::exposed`] added to the upper side, for the union the band sweeps).
//!
//! **Areas of a triangle minus a union of discs.** Each triangle is cut by longest-edge-free
//! 4-way midpoint subdivision until a cell is free of every disc, inside one disc, or touched by
//! at most [`POWER_CLIP_MAX`] discs (every other one farther from the cell than its radius +
//! tol, an exact point-triangle distance) that another touching disc does not dominate (lower
//! power on the whole cell, so it holds the disc's part of the cell: [`undominated`]). One disc is closed-form: the cell's area minus the
//! area of its intersection with the disc ([`triangle_disc_area`]). Two or more are measured by
//! power cells ([`power_pieces_area`]): the radical lines of the touching discs cut the cell
//! into pieces, one per disc, in which the union is that disc alone, so the union's area in the
//! cell is a sum of polygon-disc areas; the lines are moved outwards by a rounding margin, so
//! the computed pieces cover the exact ones (the lower bound), and the upper bound takes back
//! what the covering pieces may add: the strips between moved and exact lines. Cells still
//! touched by more discs at the depth limit count the area minus the sum of the discs' areas
//! for the lower and minus one disc's (the deepest at the centroid) for the upper bound
//! (Bonferroni). One pass gives both
//! bounds (before issue 16's third pass, the upper bound had a pass of its own). Interior
//! cells resolve at once and cells near the union's boundary once few discs are left, so the
//! work grows with the boundary, not with the region's area.
//!
//! **Nested refinement.** `volume_refine = L` computes, per slice, every node `V` of the binary
//! tree of sub-intervals down to depth `L` (cell depth `BASE_CELL_DEPTH + CELL_DEPTH_STEP a` at
//! tree depth `a`) and combines bottom-up: `lower(V) = max(own, lower(V1) + lower(V2))`,
//! `upper(V) = min(own, upper(V1) + upper(V2))`. Level `L + 1` only adds nodes below the leaves
//! of level `L`, so its interval lies inside level `L`'s by construction (floats included: the
//! same nodes are computed the same way). The cost is at most twice the finest level's.
//!
//! **Floats.** Every decision has a margin `tol` (the build's absolute tolerance, at least
//! about 45 units in the last place of the coordinates): a disc counts as not touching a cell
//! only when its computed distance exceeds its radius + tol, as containing it only when every
//! vertex is closer than its radius - tol. The lower side grows each disc by a further `tol`
//! and the upper side shrinks it by `tol`, which covers the rounding of the disc centres (a few
//! units in the last place of the coordinates) and of `psi`. Both are measured with the grown
//! discs: shrinking a disc by `2 tol` frees at most its annulus of that width, which meets a
//! convex cell in area at most `2 tol` times the cell's perimeter (see [`cell_minus_discs`]),
//! and the upper side adds that per disc that touches the cell. The closed-form area and each cell's area carry an explicit absolute error bound (see
//! [`triangle_disc_area`]); the sub-cells' vertices are rounded midpoints, so the sub-cells
//! tile their parent up to slivers of area at most `4 eps M` times the parent's perimeter
//! (`M` the coordinates' magnitude), which is added to the error too. Each area sum is then
//! rounded outwards by the relative bound `2 n eps` of a sum of `n` terms. Lower bounds are
//! clamped at 0.

use super::cells::FreeTriangle;
use super::exposed::{exposed_pass, ExposedScratch, RegionBoundary, UnionArcs, UnionDisc};
use super::partition::SliceInterval;
use crate::collision::BallModel;
use crate::geometry::{point_box_distance2, point_triangle_distance2, Disc};
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{RTree, AABB};
use std::cell::OnceCell;

/// Largest accepted `volume_refine`.
pub const MAX_VOLUME_REFINE: u32 = 10;
/// Cell subdivision depth at the root of the sub-interval tree.
pub const BASE_CELL_DEPTH: u32 = 4;
/// Extra cell depth per level of the sub-interval tree.
pub const CELL_DEPTH_STEP: u32 = 1;

const EPS: f64 = f64::EPSILON;

/// Area bounds of one slice's part of a component, in the plane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AreaBounds {
    pub lower: f64,
    pub upper: f64,
}

/// Volume bounds (area x radians) of one slice's part of a component.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SliceVolume {
    pub lower: f64,
    pub upper: f64,
}

/// One obstacle-object disc pair that may touch a triangle during a slice: its collision disc
/// at orientation `psi` is `B(x - Rot(psi) y, r)` (grown or shrunk by `h |y|`).
#[derive(Clone, Copy, Debug)]
struct Pair {
    x: [f64; 2],
    y: [f64; 2],
    r: f64,
    /// Index of the object disc.
    obj: u32,
    /// Index of the obstacle disc in the ball model.
    ob: u32,
}

/// An object disc's offset `Rot(phi) Y` at an orientation `phi` (a slice's middle, or a
/// sub-interval's centre) and its lever `|Y|`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Arm {
    pub rot: [f64; 2],
    pub lever: f64,
}

/// A disc `B(q, rho)` in the plane.
#[derive(Clone, Copy, Debug)]
struct Circle {
    q: [f64; 2],
    rho: f64,
}

/// Area of the triangle `t` (either orientation).
fn tri_area(t: &[[f64; 2]; 3]) -> f64 {
    0.5 * ((t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[1][1] - t[0][1]) * (t[2][0] - t[0][0]))
        .abs()
}

fn perimeter(t: &[[f64; 2]; 3]) -> f64 {
    (0..3)
        .map(|i| {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
        })
        .sum()
}

fn magnitude(t: &[[f64; 2]; 3]) -> f64 {
    t.iter()
        .flat_map(|v| v.iter())
        .fold(0.0f64, |m, c| m.max(c.abs()))
}

/// Signed area of `{s x : x on the segment [u, v], 0 <= s <= 1}` inside the disc of radius
/// `rho` about the origin (positive when `u -> v` turns counter-clockwise about it).
fn edge_disc_area(u: [f64; 2], v: [f64; 2], rho: f64) -> f64 {
    let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
    let sector =
        |a: [f64; 2], b: [f64; 2]| 0.5 * rho * rho * cross(a, b).atan2(a[0] * b[0] + a[1] * b[1]);
    let d = [v[0] - u[0], v[1] - u[1]];
    let a = d[0] * d[0] + d[1] * d[1];
    if a == 0.0 {
        return 0.0;
    }
    let b = u[0] * d[0] + u[1] * d[1];
    let c = u[0] * u[0] + u[1] * u[1] - rho * rho;
    let disc = b * b - a * c;
    if disc <= 0.0 {
        return sector(u, v);
    }
    let sq = disc.sqrt();
    let s1 = ((-b - sq) / a).clamp(0.0, 1.0);
    let s2 = ((-b + sq) / a).clamp(0.0, 1.0);
    if s1 >= s2 {
        return sector(u, v);
    }
    let p1 = [u[0] + s1 * d[0], u[1] + s1 * d[1]];
    let p2 = [u[0] + s2 * d[0], u[1] + s2 * d[1]];
    sector(u, p1) + 0.5 * cross(p1, p2) + sector(p2, v)
}

/// The area of `triangle minus disc B(q, rho)`'s complement, that is `area(t ∩ B(q, rho))`,
/// and an absolute bound on its rounding error.
///
/// The area is the sum over the three edges of the signed area of the fan from `q` over the
/// edge, clipped to the disc: straight pieces inside the disc contribute triangles, pieces
/// outside contribute circular sectors. Error: the coordinates relative to `q` are rounded by
/// at most `eps M` each (`M` the magnitude of the triangle's and `q`'s coordinates), moving
/// the triangle's boundary by at most `2 eps M`: at most `2 eps M` times its perimeter in area.
/// Every edge term is a sum of three terms of magnitude at most `S = (rho + L)^2` (`L` the
/// largest distance from `q` to a vertex), each computed with a relative error of a few tens
/// of `eps` (the crossing parameters' cancellation only moves the crossing points along the
/// circle's tangent, which changes the sector-versus-triangle split by a higher-order amount);
/// we allow `64 eps S` per edge term, `192 eps S` in all.
pub fn triangle_disc_area(t: &[[f64; 2]; 3], q: [f64; 2], rho: f64) -> (f64, f64) {
    let rel = t.map(|v| [v[0] - q[0], v[1] - q[1]]);
    let mut sum = 0.0;
    for i in 0..3 {
        sum += edge_disc_area(rel[i], rel[(i + 1) % 3], rho);
    }
    let l = rel
        .iter()
        .map(|v| v[0] * v[0] + v[1] * v[1])
        .fold(0.0, f64::max)
        .sqrt();
    let m = magnitude(t).max(q[0].abs()).max(q[1].abs());
    let s = (rho + l) * (rho + l);
    let err = 192.0 * EPS * s + 2.0 * EPS * m * perimeter(t);
    // Clockwise triangles give the negated area.
    (sum.abs().min(tri_area(t)), err)
}

/// Bounds on the area of a triangle minus a union of discs, accumulated over cells.
#[derive(Clone, Copy, Debug, Default)]
struct Acc {
    lower: f64,
    upper: f64,
    err: f64,
    terms: u64,
}

/// The triangle's centroid and the radius of the disc about it that holds the triangle.
fn enclosing_disc(t: &[[f64; 2]; 3]) -> ([f64; 2], f64) {
    let c = [
        (t[0][0] + t[1][0] + t[2][0]) / 3.0,
        (t[0][1] + t[1][1] + t[2][1]) / 3.0,
    ];
    let rho = t
        .iter()
        .map(|v| (v[0] - c[0]).powi(2) + (v[1] - c[1]).powi(2))
        .fold(0.0, f64::max)
        .sqrt();
    (c, rho)
}

fn sub_cells(t: &[[f64; 2]; 3]) -> [[[f64; 2]; 3]; 4] {
    let m = |a: [f64; 2], b: [f64; 2]| [(a[0] + b[0]) * 0.5, (a[1] + b[1]) * 0.5];
    let (m01, m12, m20) = (m(t[0], t[1]), m(t[1], t[2]), m(t[2], t[0]));
    [
        [t[0], m01, m20],
        [m01, t[1], m12],
        [m20, m12, t[2]],
        [m01, m12, m20],
    ]
}

/// Reused buffers of [`power_pieces_area`] (it runs for most cells near the union's boundary).
#[derive(Default)]
struct Scratch {
    /// Per disc of a cell, its power (less `|x|^2`) at the three vertices ([`undominated`]).
    pw: Vec<[f64; 3]>,
    /// The discs [`undominated`] keeps.
    kept: Vec<u32>,
    poly: Vec<[f64; 2]>,
    out: Vec<[f64; 2]>,
    rel: Vec<Circle>,
}

/// Cells touched by at most this many discs are measured exactly by power-cell clipping
/// ([`power_pieces_area`]) instead of being subdivided.
pub const POWER_CLIP_MAX: usize = 32;

/// `poly` (counter-clockwise, coordinates relative to the cell's centroid) clipped to the
/// half-plane `g(x) = 2 x . w + k <= 0`, in place; `out` is scratch. Returns whether a cut
/// was made (a vertex was computed), and the largest computed `g` at the vertices before.
fn clip_half_plane(
    poly: &mut Vec<[f64; 2]>,
    out: &mut Vec<[f64; 2]>,
    w: [f64; 2],
    k: f64,
) -> (bool, f64) {
    let g = |x: [f64; 2]| 2.0 * (x[0] * w[0] + x[1] * w[1]) + k;
    let (mut g_max, mut all_in) = (f64::NEG_INFINITY, true);
    for &x in poly.iter() {
        let v = g(x);
        g_max = g_max.max(v);
        all_in &= v <= 0.0;
    }
    if all_in {
        // Every vertex is kept and no crossing computed: the polygon as it is.
        return (false, g_max);
    }
    out.clear();
    let n = poly.len();
    let mut cut = false;
    for i in 0..n {
        let (c, d) = (poly[i], poly[(i + 1) % n]);
        let (gc, gd) = (g(c), g(d));
        if gc <= 0.0 {
            out.push(c);
        }
        if (gc <= 0.0) != (gd <= 0.0) {
            let s = gc / (gc - gd);
            out.push([c[0] + s * (d[0] - c[0]), c[1] + s * (d[1] - c[1])]);
            cut = true;
        }
    }
    std::mem::swap(poly, out);
    (cut, g_max)
}

/// Signed area of `poly ∩ B(q, rho)` over the polygon's edges (as [`triangle_disc_area`]),
/// and the bound on its rounding error for coordinates of magnitude at most `m`.
fn polygon_disc_area(poly: &[[f64; 2]], q: [f64; 2], rho: f64, m: f64) -> (f64, f64) {
    let n = poly.len();
    let mut sum = 0.0;
    let mut l2 = 0.0f64;
    let mut per = 0.0;
    for i in 0..n {
        let (u, v) = (poly[i], poly[(i + 1) % n]);
        let (ru, rv) = ([u[0] - q[0], u[1] - q[1]], [v[0] - q[0], v[1] - q[1]]);
        sum += edge_disc_area(ru, rv, rho);
        l2 = l2.max(ru[0] * ru[0] + ru[1] * ru[1]);
        per += ((v[0] - u[0]).powi(2) + (v[1] - u[1]).powi(2)).sqrt();
    }
    let s = (rho + l2.sqrt()).powi(2);
    (sum.abs(), 64.0 * EPS * s * n as f64 + 2.0 * EPS * m * per)
}

/// The margin `mu` (power units) of every radical line of discs of `rel` (relative to the
/// cell's centroid) in a cell within `x_max` of the centroid: twice a bound on the rounding of
/// `pow_a - pow_b` there (its terms, and the relative coordinates' rounding of `eps m` each),
/// from the largest centre distance and radius.
fn radical_margin(rel: &[Circle], x_max: f64, m: f64) -> f64 {
    let (mut q2, mut r2) = (0.0f64, 0.0f64);
    for c in rel {
        q2 = q2.max(c.q[0] * c.q[0] + c.q[1] * c.q[1]);
        r2 = r2.max(c.rho * c.rho);
    }
    let q = q2.sqrt() * (1.0 + 4.0 * EPS);
    let terms = 4.0 * x_max * q + 2.0 * q2 + 2.0 * r2;
    let coords = 4.0 * EPS * m * (2.0 * x_max + 4.0 * q);
    2.0 * (32.0 * EPS * terms + coords)
}

/// The cell `t` and the discs `discs[touching]` (into `rel`) relative to the cell's centroid,
/// the largest distance of a vertex from it (rounded up) and the magnitude `M` of every
/// coordinate involved.
fn relative(
    t: &[[f64; 2]; 3],
    discs: &[Circle],
    touching: &[u32],
    rel: &mut Vec<Circle>,
) -> ([[f64; 2]; 3], f64, f64) {
    let c = [
        (t[0][0] + t[1][0] + t[2][0]) / 3.0,
        (t[0][1] + t[1][1] + t[2][1]) / 3.0,
    ];
    let cell = t.map(|v| [v[0] - c[0], v[1] - c[1]]);
    let x_max = cell
        .iter()
        .map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt())
        .fold(0.0, f64::max)
        * (1.0 + 4.0 * EPS);
    let mut m = magnitude(t).max(c[0].abs()).max(c[1].abs());
    rel.clear();
    rel.extend(touching.iter().map(|&k| {
        let d = discs[k as usize];
        m = m.max(d.q[0].abs()).max(d.q[1].abs());
        Circle {
            q: [d.q[0] - c[0], d.q[1] - c[1]],
            rho: d.rho,
        }
    }));
    (cell, x_max, m)
}

/// The discs of `touching` not dominated in the cell `t`, into `scratch.kept`: disc `j` goes
/// when another disc `b` has `pow_j - pow_b > mu` at the three vertices (`mu` the margin of
/// [`power_pieces_area`], twice a bound on the rounding of that difference in the cell).
/// The difference is affine, so it is positive on the whole cell, where a point of `D_j`
/// (`pow_j < 0`) then lies in `D_b`: the union in the cell is that of the kept discs. (A
/// chain of such steps ends at a kept disc: each step strictly lowers the power at every
/// vertex.) The candidates for `b` are the discs of lowest power at each vertex and at the
/// centroid. What the kept discs shrunk by `2 tol` hold is part of what all of them hold, so
/// the upper side's annuli may count the kept discs only.
fn undominated(t: &[[f64; 2]; 3], discs: &[Circle], touching: &[u32], scratch: &mut Scratch) {
    let (cell, x_max, m) = relative(t, discs, touching, &mut scratch.rel);
    let mu = radical_margin(&scratch.rel, x_max, m);
    let Scratch { pw, kept, rel, .. } = scratch;
    // pow_j(x) - |x|^2 = (|q_j|^2 - rho_j^2) - 2 x . q_j, at each vertex.
    pw.clear();
    pw.extend(rel.iter().map(|d| {
        let s = d.q[0] * d.q[0] + d.q[1] * d.q[1] - d.rho * d.rho;
        cell.map(|v| s - 2.0 * (v[0] * d.q[0] + v[1] * d.q[1]))
    }));
    let lowest = |f: &dyn Fn(usize) -> f64| {
        (0..rel.len())
            .min_by(|&a, &b| f(a).total_cmp(&f(b)))
            .expect("two or more discs")
    };
    let candidates = [
        lowest(&|j| pw[j][0]),
        lowest(&|j| pw[j][1]),
        lowest(&|j| pw[j][2]),
        lowest(&|j| {
            let d = rel[j];
            d.q[0] * d.q[0] + d.q[1] * d.q[1] - d.rho * d.rho
        }),
    ];
    kept.clear();
    for (j, &k) in touching.iter().enumerate() {
        let dominated = candidates
            .iter()
            .any(|&b| b != j && (0..3).all(|v| pw[j][v] - pw[b][v] > mu));
        if !dominated {
            kept.push(k);
        }
    }
}

/// Bounds on the area of `cell ∩ union of discs[touching]`: `(covers, within, err)` with
/// `within - err <= area <= covers + err`.
///
/// The power cells split the union: on the side of the radical line of `D_i` and `D_j` where
/// `pow_i <= pow_j` (`pow_i(x) = |x - q_i|^2 - rho_i^2`), a point of `D_j` has `pow_i <=
/// pow_j < 0` and lies in `D_i`. So the union meets the piece `P_i = cell ∩ {pow_i <= pow_j
/// for all j}` exactly in `D_i ∩ P_i`, and the pieces tile the cell. Each radical line is
/// moved outwards by a margin `mu` in power units (`pow_i - pow_j <= mu`), so the computed
/// pieces `P'_i` cover the exact ones: `mu` is twice a bound on the rounding of `pow_i - pow_j`
/// at any point of the cell (its terms, the rounding of the relative coordinates, each of
/// magnitude at most `eps M`), and a computed crossing lies where the exact difference is
/// within `mu / 2` of the moved line, so on the right side of the exact one. A pair of
/// disjoint discs needs no line (the radical line misses both). `covers` is the sum of the
/// areas of `D_i ∩ P'_i`.
///
/// `within` subtracts what the covering pieces can add: `P'_i minus P_i` lies in the strips
/// `0 < pow_i - pow_j <= 3 mu / 2` of the lines that cut it, each of width `3 mu / (4 |q_i -
/// q_j|)` (the gradient of `pow_i - pow_j` is `2 (q_j - q_i)`) and so of area at most that
/// times the cell's diameter `2 x_max`; and the growth of a disc that absorbed a nearly
/// concentric one (below), at most the area of the annulus it grew by.
///
/// Errors added: the areas of each piece's disc part ([`polygon_disc_area`]); slivers of
/// `4 eps M` times the cell's perimeter per cut (the crossings' rounding off their edge); and
/// `2 eps M (1 + 3 k) perimeter` for the relative coordinates (the cell's edges and the `k`
/// circles' arcs in the cell, at most three per circle, each no longer than the perimeter,
/// move by at most `2 eps M` against each other).
fn power_pieces_area(
    t: &[[f64; 2]; 3],
    discs: &[Circle],
    touching: &[u32],
    scratch: &mut Scratch,
) -> (f64, f64, f64) {
    let (cell, x_max, m) = relative(t, discs, touching, &mut scratch.rel);
    let per = perimeter(t);
    let Scratch { poly, out, rel, .. } = scratch;
    // Most dominant first (lowest power at the centroid): the pieces of dominated discs then
    // empty after a few cuts.
    rel.sort_unstable_by(|a, b| {
        let pa = a.q[0] * a.q[0] + a.q[1] * a.q[1] - a.rho * a.rho;
        let pb = b.q[0] * b.q[0] + b.q[1] * b.q[1] - b.rho * b.rho;
        pa.total_cmp(&pb)
    });
    let mu = radical_margin(rel, x_max, m);
    // Nearly concentric pairs (centres closer than 4 sqrt(mu)) would move their radical line
    // by `mu / 2d`, a wide strip: the smaller disc goes, and the larger one grows to hold it
    // (by at most the distance, rounded up); `grown` bounds the area that adds.
    let mut grown = 0.0;
    let mut i = 0;
    while i < rel.len() {
        let mut j = i + 1;
        while j < rel.len() {
            let (a, b) = (rel[i], rel[j]);
            let d2 = (a.q[0] - b.q[0]).powi(2) + (a.q[1] - b.q[1]).powi(2);
            if d2 > 16.0 * mu {
                j += 1;
                continue;
            }
            let (big, small) = if a.rho >= b.rho { (i, j) } else { (j, i) };
            let hold = (d2.sqrt() + rel[small].rho + 4.0 * EPS * m) * (1.0 + 4.0 * EPS);
            let was = rel[big].rho;
            if hold > was {
                grown += std::f64::consts::PI * (hold - was) * (hold + was) * (1.0 + 8.0 * EPS);
                rel[big].rho = hold;
            }
            rel.swap_remove(small);
            if small == i {
                // `rel[i]` is another disc now: compare it from the start.
                j = i + 1;
            }
        }
        i += 1;
    }
    let mut total = 0.0;
    let mut err = 2.0 * EPS * m * (1.0 + 3.0 * rel.len() as f64) * per;
    // The strips' area bound: per piece, its diameter times the sum of `mu / d` over the
    // lines whose strip it may meet.
    let mut strips = 0.0;
    for (i, a) in rel.iter().enumerate() {
        poly.clear();
        poly.extend_from_slice(&cell);
        let na2 = a.q[0] * a.q[0] + a.q[1] * a.q[1];
        let mut cuts = 0u32;
        let mut inv_d = 0.0;
        for (j, b) in rel.iter().enumerate() {
            if j == i {
                continue;
            }
            let d2 = (a.q[0] - b.q[0]).powi(2) + (a.q[1] - b.q[1]).powi(2);
            let apart = a.rho + b.rho;
            if d2 > apart * apart * (1.0 + 1e-9) + 16.0 * EPS * m * m {
                continue;
            }
            // pow_i - pow_j = 2 x . (b - a) + |a|^2 - |b|^2 - rho_i^2 + rho_j^2.
            let w = [b.q[0] - a.q[0], b.q[1] - a.q[1]];
            let nb2 = b.q[0] * b.q[0] + b.q[1] * b.q[1];
            let k = (na2 - nb2) - (a.rho * a.rho - b.rho * b.rho);
            let (cut, g_max) = clip_half_plane(poly, out, w, k - mu);
            cuts += u32::from(cut);
            // The piece meets the strip of this line unless every vertex has computed
            // `pow_i - pow_j <= -mu` (then the exact difference is below `-mu / 2` there, and
            // by convexity on the whole piece, which later cuts only shrink). d2 > 16 mu here
            // (nearly concentric pairs are gone), so d is at least 4 sqrt(mu).
            if g_max > -2.0 * mu {
                inv_d += 1.0 / d2.sqrt();
            }
            if poly.len() < 3 {
                break;
            }
        }
        if poly.len() < 3 {
            continue;
        }
        let (area, e) = polygon_disc_area(poly, a.q, a.rho, x_max + 2.0 * na2.sqrt() + a.rho);
        total += area;
        err += e + 4.0 * EPS * m * per * cuts as f64;
        // A strip of width 3 mu / (4 d) (rounded up: mu / d) meets the piece, a convex set, in
        // at most that times its diameter, at most its bounding box's diagonal.
        if inv_d > 0.0 {
            let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
            for v in poly.iter() {
                for k in 0..2 {
                    lo[k] = lo[k].min(v[k]);
                    hi[k] = hi[k].max(v[k]);
                }
            }
            strips += mu * inv_d * (hi[0] - lo[0]).hypot(hi[1] - lo[1]);
        }
    }
    let extra = (strips + grown) * (1.0 + 1e-9);
    (total, total - extra, err)
}

/// Accumulates bounds on `area(t minus union of discs[idx])` into `acc`, for the discs of
/// `discs` (the grown ones, radius `rho = r + tol`) on the lower side and the same discs
/// shrunk by `2 tol` on the upper. `pool[d]` is the scratch list of the discs touching a cell
/// of depth `d` (one live cell per depth).
///
/// The upper side comes from the same measurement: shrinking the discs by `2 tol` frees at
/// most the annuli `rho - 2 tol < |x - q| <= rho` of the discs that touch the cell, and such
/// an annulus meets a convex cell `K` in area at most `2 tol per(K)` (each circle in between
/// meets `K` in arcs on the boundary of their convex hull, which lies in `K`, so of length at
/// most `per(K)`).
#[allow(clippy::too_many_arguments)]
fn cell_minus_discs(
    t: &[[f64; 2]; 3],
    discs: &[Circle],
    idx: &[u32],
    depth: u32,
    tol: f64,
    pool: &mut [Vec<u32>],
    scratch: &mut Scratch,
    acc: &mut Acc,
) {
    let area = tri_area(t);
    if area == 0.0 {
        return;
    }
    let (c, rho_c) = enclosing_disc(t);
    let per = perimeter(t);
    // What shrinking one disc frees in the cell, rounded up.
    let annulus = 2.0 * tol * per * (1.0 + 1e-9);
    let (lo, hi) = super::graph::tri_box(t);
    let (mine, rest) = pool.split_first_mut().expect("a scratch list per depth");
    let mut touching = std::mem::take(mine);
    touching.clear();
    for &k in idx {
        let d = discs[k as usize];
        let dc2 = (d.q[0] - c[0]).powi(2) + (d.q[1] - c[1]).powi(2);
        let far = d.rho + rho_c + 2.0 * tol;
        if dc2 > far * far {
            continue;
        }
        let lim = d.rho - tol;
        if lim > 0.0
            && dc2 < lim * lim
            && t.iter()
                .all(|v| (v[0] - d.q[0]).powi(2) + (v[1] - d.q[1]).powi(2) < lim * lim)
        {
            // The cell lies inside this disc: nothing of it is free; shrunk by `2 tol`, the
            // disc still holds the cell but for the annulus `lim - tol < |x - q| < lim`.
            acc.upper += annulus.min(area);
            acc.err += 4.0 * EPS * annulus;
            acc.terms += 2;
            *mine = touching;
            return;
        }
        // The centroid inside the disc: it touches the cell; otherwise measure, first to the
        // cell's bounding box (no farther than the cell).
        let near = d.rho + tol;
        let touches = dc2 < d.rho * d.rho
            || (point_box_distance2(lo, hi, d.q) < near * near
                && point_triangle_distance2(t, d.q) < near * near);
        if touches {
            touching.push(k);
        }
    }
    // The discs that matter (the union in the cell is theirs); the sub-cells test all again.
    if touching.len() > 1 {
        undominated(t, discs, &touching, scratch);
    } else {
        scratch.kept.clone_from(&touching);
    }
    let kept = std::mem::take(&mut scratch.kept);
    let m = magnitude(t);
    let own_err = 4.0 * EPS * area + 2.0 * EPS * m * per;
    let freed = annulus * kept.len() as f64;
    if kept.is_empty() {
        acc.lower += area;
        acc.upper += area;
        acc.err += own_err;
        acc.terms += 2;
    } else if kept.len() > 1 && kept.len() <= POWER_CLIP_MAX {
        // A few discs: exact up to the margins, by power cells.
        let (covers, within, err) = power_pieces_area(t, discs, &kept, scratch);
        acc.lower += (area - covers).max(0.0);
        acc.upper += (area - within + freed).min(area);
        acc.err += err + own_err;
        acc.terms += 3 + 2 * kept.len() as u64;
    } else if kept.len() == 1 || depth == 0 {
        // Exact with one disc; with more, the union's area in the cell lies between any
        // single disc's (the one of lowest power at the centroid, the deepest) and the sum of
        // all (Bonferroni). Once the sum reaches the cell's area the lower bound is 0 whatever
        // the rest, so the sum stops there.
        let power = |k: u32| {
            let d = discs[k as usize];
            (d.q[0] - c[0]).powi(2) + (d.q[1] - c[1]).powi(2) - d.rho * d.rho
        };
        let best = kept
            .iter()
            .copied()
            .min_by(|&a, &b| power(a).total_cmp(&power(b)))
            .expect("a touching disc");
        let d = discs[best as usize];
        let (one, e) = triangle_disc_area(t, d.q, d.rho);
        let (mut sum, mut err) = (one, own_err + e);
        for &k in kept.iter().filter(|&&k| k != best) {
            if sum >= area {
                break;
            }
            let d = discs[k as usize];
            let (a, e) = triangle_disc_area(t, d.q, d.rho);
            sum += a;
            err += e;
        }
        acc.lower += (area - sum).max(0.0);
        acc.upper += (area - one + annulus).min(area);
        acc.err += err;
        acc.terms += 3 + 2 * kept.len() as u64;
    } else {
        // The rounded midpoints tile the cell up to slivers along its edges.
        acc.err += 4.0 * EPS * m * per;
        for s in sub_cells(t) {
            cell_minus_discs(&s, discs, &touching, depth - 1, tol, rest, scratch, acc);
        }
    }
    scratch.kept = kept;
    *mine = touching;
}

/// What the volume bounds of a component need about the scene and the build.
pub struct VolumeGeometry<'a> {
    /// The obstacles without those certainly buried ([`super::buried`]).
    pub ball: &'a BallModel,
    /// The arcs of each object disc's union of collision discs (grown by `tol`).
    pub union: &'a UnionArcs,
    pub object: &'a [Disc],
    pub tol: f64,
    /// `volume_refine`: depth of the sub-interval tree.
    pub refine: u32,
}

/// Regions of at most this many triangles are not gridded by [`TriangleCells`] (on paper:R=4,
/// about 35 per region, the grid took the pairs' search from 19M to 67M instructions).
pub(super) const FEW_TRIANGLES: usize = 64;

/// Triangles listed by the cells of a uniform grid (compressed rows): a triangle is listed in
/// every cell whose centre lies within `pad` plus half the cell's diagonal of it (with margins
/// for the rounding), so every point within `pad` of a triangle lies in a cell that lists it.
/// For the pairs near a region: a long thin triangle is listed only along itself, where its
/// box would cover much of a room.
struct TriangleCells {
    lo: [f64; 2],
    hi: [f64; 2],
    cell: f64,
    n: [usize; 2],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl TriangleCells {
    fn new(tris: &[[[f64; 2]; 3]], pad: f64) -> Self {
        let boxes: Vec<([f64; 2], [f64; 2])> = tris
            .iter()
            .map(|t| {
                let (a, b) = super::graph::tri_box(t);
                ([a[0] - pad, a[1] - pad], [b[0] + pad, b[1] + pad])
            })
            .collect();
        let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
        for (a, b) in &boxes {
            for k in 0..2 {
                lo[k] = lo[k].min(a[k]);
                hi[k] = hi[k].max(b[k]);
            }
        }
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        // Cells of half the reach, at most 64 per side.
        let cell = (0.5 * pad).max(extent / 64.0);
        let mut grid = Self {
            lo,
            hi,
            cell,
            n: [1, 1],
            start: vec![0, tris.len() as u32],
            items: (0..tris.len() as u32).collect(),
        };
        let n = [0, 1].map(|k| (hi[k] - lo[k]) / cell);
        if !(lo[0] <= hi[0] && lo[1] <= hi[1] && cell > 0.0 && n[0] <= 64.5 && n[1] <= 64.5) {
            // Not finite (or empty): one cell that lists every triangle.
            grid.lo = [f64::NEG_INFINITY; 2];
            grid.hi = [f64::INFINITY; 2];
            grid.cell = f64::INFINITY;
            return grid;
        }
        if tris.len() <= FEW_TRIANGLES {
            // Few triangles: one cell, the hull only (the grid would cost more than it saves).
            grid.cell = f64::INFINITY;
            return grid;
        }
        let n = n.map(|v| v as usize + 1);
        grid.n = n;
        let mag = lo[0]
            .abs()
            .max(lo[1].abs())
            .max(hi[0].abs())
            .max(hi[1].abs());
        let reach = (pad + cell * std::f64::consts::FRAC_1_SQRT_2) * (1.0 + 1e-9) + 1e-9 * mag;
        let mut listed: Vec<(u32, u32)> = Vec::new();
        for (t, (tri, (a, b))) in tris.iter().zip(&boxes).enumerate() {
            let i0 = [0, 1].map(|k| grid.index(a[k], k));
            let i1 = [0, 1].map(|k| grid.index(b[k], k));
            for y in i0[1]..=i1[1] {
                for x in i0[0]..=i1[0] {
                    let c = [
                        lo[0] + (x as f64 + 0.5) * cell,
                        lo[1] + (y as f64 + 0.5) * cell,
                    ];
                    if point_triangle_distance2(tri, c) <= reach * reach {
                        listed.push(((y * n[0] + x) as u32, t as u32));
                    }
                }
            }
        }
        // `listed` is in triangle order: a stable sort by cell keeps it so within a cell.
        listed.sort_by_key(|&(c, _)| c);
        grid.start = vec![0; n[0] * n[1] + 1];
        for &(c, _) in &listed {
            grid.start[c as usize + 1] += 1;
        }
        for c in 0..n[0] * n[1] {
            grid.start[c + 1] += grid.start[c];
        }
        grid.items = listed.into_iter().map(|(_, t)| t).collect();
        grid
    }

    /// The cell of coordinate `v` on axis `k`, clamped to the grid (`(v - lo) / cell` rounds
    /// monotonically in `v` and `as` saturates, so a point inside a box lands in a cell of the
    /// box's range).
    fn index(&self, v: f64, k: usize) -> usize {
        (((v - self.lo[k]) / self.cell) as usize).min(self.n[k] - 1)
    }

    /// The triangles listed in the cell of `p`; none outside the grown boxes' hull, where no
    /// triangle is within `pad`.
    fn at(&self, p: [f64; 2]) -> &[u32] {
        if !(0..2).all(|k| self.lo[k] <= p[k] && p[k] <= self.hi[k]) {
            return &[];
        }
        if self.n == [1, 1] {
            return &self.items;
        }
        let c = self.index(p[1], 1) * self.n[0] + self.index(p[0], 0);
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }
}

impl VolumeGeometry<'_> {
    /// Per triangle of `tris`, every obstacle-object pair whose collision disc may touch it in
    /// some sub-interval of `sl`. `arms` holds, per object disc, `Rot(mid) Y` and the lever
    /// `|Y|` ([`Self::arms`]). Per object disc, each obstacle in the triangles' box (shifted by
    /// the arm and grown by the reach) is tested against the triangles whose grown boxes hold
    /// it, the one it last met first. Also returns the union of the lists, each pair once (the
    /// collision discs whose boundaries may sweep), by object disc and then obstacle. With
    /// `per_triangle` false only the union is built (the same pairs in the same order), and a
    /// pair stops at the first triangle it touches.
    fn pairs_near(
        &self,
        tris: &[[[f64; 2]; 3]],
        sl: &SliceInterval,
        arms: &[Arm],
        per_triangle: bool,
    ) -> (Vec<Vec<Pair>>, Vec<Pair>) {
        let mut out = vec![Vec::new(); if per_triangle { tris.len() } else { 0 }];
        let mut all = Vec::new();
        if tris.is_empty() || self.object.is_empty() {
            return (out, all);
        }
        let w = sl.width();
        let r_max = self.ball.max_obstacle_radius();
        // A sub-interval of half-width h centred at psi has |psi - mid| + h <= w / 2 (times
        // 1 + 4 eps, h's rounding up): its collision centre X - Rot(psi) Y lies within
        // |psi - mid| lever of X - Rot(mid) Y, its grown radius is r + h lever + tol, and a
        // disc counts as touching a cell within that radius + 2 tol. So a pair that touches
        // a cell has X within this reach of the triangle shifted by Rot(mid) Y (rounded up).
        let reach: Vec<f64> = self
            .object
            .iter()
            .zip(arms)
            .map(|(d, arm)| {
                (d.r + r_max + 0.5 * w * arm.lever * (1.0 + 1e-9) + 4.0 * self.tol) * (1.0 + 1e-9)
            })
            .collect();
        let (mut lo, mut hi) = super::graph::tri_box(&tris[0]);
        for t in &tris[1..] {
            let (a, b) = super::graph::tri_box(t);
            lo = [lo[0].min(a[0]), lo[1].min(a[1])];
            hi = [hi[0].max(b[0]), hi[1].max(b[1])];
        }
        // The obstacles that some triangle shifted by some arm can reach.
        let (mut blo, mut bhi) = ([f64::MAX; 2], [f64::MIN; 2]);
        for (arm, &e) in arms.iter().zip(&reach) {
            for k in 0..2 {
                let pad = e * (1.0 + 1e-9);
                blo[k] = blo[k].min((lo[k] + arm.rot[k]) - pad);
                bhi[k] = bhi[k].max((hi[k] + arm.rot[k]) + pad);
            }
        }
        let obstacles = self.ball.obstacles();
        let mut near: Vec<usize> = self.ball.obstacle_indices_in_box(blo, bhi).collect();
        near.sort_unstable();
        // The triangles by the cells of a grid whose centres lie within the largest reach, a
        // margin for the rounding of the shifts below and half a cell's diagonal of them: an
        // obstacle `X` within reach of a triangle shifted by an arm has `X - arm` in a cell
        // that lists the triangle.
        let e_max = reach.iter().copied().fold(0.0, f64::max);
        let mag = lo[0]
            .abs()
            .max(lo[1].abs())
            .max(hi[0].abs())
            .max(hi[1].abs())
            + arms.iter().map(|a| a.lever).fold(0.0, f64::max);
        let grid = TriangleCells::new(tris, e_max * (1.0 + 1e-9) + 1e-9 * (mag + e_max));
        // Per object disc: the triangles shifted by its arm and their boxes grown by its reach.
        let mut moved = Vec::with_capacity(tris.len());
        for (obj, ((d, arm), &e)) in self.object.iter().zip(arms).zip(&reach).enumerate() {
            moved.clear();
            let pad = e * (1.0 + 1e-9);
            let (mut olo, mut ohi) = ([f64::MAX; 2], [f64::MIN; 2]);
            for t in tris {
                let m = t.map(|v| [v[0] + arm.rot[0], v[1] + arm.rot[1]]);
                let (a, b) = super::graph::tri_box(&m);
                let (qlo, qhi) = ([a[0] - pad, a[1] - pad], [b[0] + pad, b[1] + pad]);
                for k in 0..2 {
                    olo[k] = olo[k].min(qlo[k]);
                    ohi[k] = ohi[k].max(qhi[k]);
                }
                moved.push((m, qlo, qhi));
            }
            let e2 = e * e;
            let mut last = 0u32;
            for &k in &near {
                let c = [obstacles[k].x, obstacles[k].y];
                // Outside every grown box is farther than the reach from every triangle.
                if (0..2).any(|a| c[a] < olo[a] || c[a] > ohi[a]) {
                    continue;
                }
                let cell = grid.at([c[0] - arm.rot[0], c[1] - arm.rot[1]]);
                // Outside the grown box is farther than the reach (and a cheap test); within
                // reach of a vertex is within reach of the triangle.
                let touches = |ti: u32| {
                    let (m, qlo, qhi) = &moved[ti as usize];
                    let near_vertex = |v: &[f64; 2]| {
                        (v[0] - c[0]) * (v[0] - c[0]) + (v[1] - c[1]) * (v[1] - c[1]) <= e2
                    };
                    qlo[0] <= c[0]
                        && c[0] <= qhi[0]
                        && qlo[1] <= c[1]
                        && c[1] <= qhi[1]
                        && (near_vertex(&m[0])
                            || near_vertex(&m[1])
                            || near_vertex(&m[2])
                            || point_triangle_distance2(m, c) <= e2)
                };
                let pair = Pair {
                    x: c,
                    y: [d.x, d.y],
                    r: d.r + obstacles[k].r,
                    obj: obj as u32,
                    ob: k as u32,
                };
                if per_triangle {
                    let mut any = false;
                    for &ti in cell {
                        if touches(ti) {
                            out[ti as usize].push(pair);
                            any = true;
                        }
                    }
                    if any {
                        all.push(pair);
                    }
                } else if touches(last)
                    || cell.iter().any(|&ti| {
                        touches(ti) && {
                            last = ti;
                            true
                        }
                    })
                {
                    // The triangle the last pair met is tried first: neighbours in the list
                    // are often neighbours in the plane.
                    all.push(pair);
                }
            }
        }
        (out, all)
    }

    /// Per object disc, its offset `Rot(mid) Y` at the slice's middle and its lever `|Y|`.
    fn arms(&self, sl: &SliceInterval) -> Vec<Arm> {
        self.arms_at((0.5 * (sl.lo + sl.hi)).sin_cos())
    }

    /// Per object disc, `Rot(phi) Y` and `|Y|`, for `(sin phi, cos phi) = (s, co)`.
    fn arms_at(&self, (s, co): (f64, f64)) -> Vec<Arm> {
        self.object
            .iter()
            .map(|d| Arm {
                rot: [co * d.x - s * d.y, s * d.x + co * d.y],
                lever: d.x.hypot(d.y),
            })
            .collect()
    }

    /// Bounds (area x radians) on the component's free volume over one slice, for the free
    /// triangles `tris` of the component in that slice.
    pub fn slice_volume<'t>(
        &self,
        sl: &SliceInterval,
        tris: impl Iterator<Item = &'t FreeTriangle>,
    ) -> SliceVolume {
        self.with_ctx(sl, tris, |ctx| self.node(ctx, 0, 0))
    }

    /// Runs `f` on what every node of the sub-interval tree of `sl` shares.
    fn with_ctx<'t, R>(
        &self,
        sl: &SliceInterval,
        tris: impl Iterator<Item = &'t FreeTriangle>,
        f: impl FnOnce(&SliceCtx) -> R,
    ) -> R {
        let tris: Vec<[[f64; 2]; 3]> = tris.map(|t| t.p).collect();
        let arms = self.arms(sl);
        let (_, all) = self.pairs_near(&tris, sl, &arms, false);
        let ctx = SliceCtx {
            sl,
            tris: &tris,
            arms: &arms,
            pairs: OnceCell::new(),
            all: &all,
            index: TriangleIndex::new(&tris),
            boundary: RegionBoundary::new(&tris),
        };
        f(&ctx)
    }

    /// For tests: at the middle of `sl`, the area bounds from the exposed arcs (`None` where
    /// they fall back) and from the triangles, both for the union the band sweeps.
    #[cfg(test)]
    pub(super) fn areas_at_middle<'t>(
        &self,
        sl: &SliceInterval,
        tris: impl Iterator<Item = &'t FreeTriangle>,
    ) -> (Option<AreaBounds>, AreaBounds) {
        self.with_ctx(sl, tris, |ctx| self.areas_at_psi(ctx))
    }

    #[cfg(test)]
    fn areas_at_psi(&self, ctx: &SliceCtx) -> (Option<AreaBounds>, AreaBounds) {
        let sl = ctx.sl;
        let (s, co) = (0.5 * (sl.lo + sl.hi)).sin_cos();
        let centre = |x: [f64; 2], y: [f64; 2]| {
            [x[0] - (co * y[0] - s * y[1]), x[1] - (s * y[0] + co * y[1])]
        };
        let (discs, ae) = union_discs(ctx.all, &centre);
        let (_, green, annuli) = exposed_pass(
            &discs,
            self.ball,
            self.union,
            &self.arms_at((s, co)),
            0.5 * sl.width(),
            self.tol,
            ae,
            &ctx.index,
            &ctx.boundary,
            &mut ExposedScratch::default(),
        );
        let t = self.triangle_areas(ctx, &centre, self.tol, 2.0 * ae, BASE_CELL_DEPTH);
        (
            green,
            AreaBounds {
                lower: t.lower,
                upper: t.upper + annuli,
            },
        )
    }

    /// Node `j` of depth `a` of the sub-interval tree of `sl`, combined with its subtree.
    fn node(&self, ctx: &SliceCtx, a: u32, j: u64) -> SliceVolume {
        let own = self.own(ctx, a, j);
        if a >= self.refine {
            return own;
        }
        let l = self.node(ctx, a + 1, 2 * j);
        let r = self.node(ctx, a + 1, 2 * j + 1);
        SliceVolume {
            lower: own.lower.max(l.lower + r.lower),
            upper: own.upper.min(r.upper + l.upper),
        }
    }

    /// Bounds on `area(T minus C(psi))` summed over the triangles, each by [`cell_minus_discs`]
    /// with the pairs that may touch it (`centre` maps a pair to its collision centre at psi).
    fn triangle_areas(
        &self,
        ctx: &SliceCtx,
        centre: &dyn Fn([f64; 2], [f64; 2]) -> [f64; 2],
        tol: f64,
        grow: f64,
        depth: u32,
    ) -> AreaBounds {
        let mut acc = Acc::default();
        let mut grown = Vec::new();
        let mut idx: Vec<u32> = Vec::new();
        // pool[0] serves the root cell (depth `depth`), pool[depth] the deepest.
        let mut pool: Vec<Vec<u32>> = vec![Vec::new(); depth as usize + 1];
        let mut scratch = Scratch::default();
        let pairs = ctx
            .pairs
            .get_or_init(|| self.pairs_near(ctx.tris, ctx.sl, ctx.arms, true).0);
        for (t, ps) in ctx.tris.iter().zip(pairs) {
            grown.clear();
            grown.extend(ps.iter().map(|p| Circle {
                q: centre(p.x, p.y),
                rho: p.r + tol + grow,
            }));
            idx.clear();
            idx.extend(0..grown.len() as u32);
            // The lower side with the discs grown by tol, the upper with them shrunk by tol.
            cell_minus_discs(
                t,
                &grown,
                &idx,
                depth,
                tol,
                &mut pool,
                &mut scratch,
                &mut acc,
            );
        }
        AreaBounds {
            lower: ((acc.lower - acc.err) * (1.0 - 2.0 * acc.terms as f64 * EPS)).max(0.0),
            upper: (acc.upper + acc.err) * (1.0 + 2.0 * acc.terms as f64 * EPS),
        }
    }

    /// The bounds of sub-interval `j` of depth `a` alone: `|V|` times the area at its centre
    /// `psi`, minus (lower) or plus (upper) the swept band ([`super::sweep`]).
    fn own(&self, ctx: &SliceCtx, a: u32, j: u64) -> SliceVolume {
        let sl = ctx.sl;
        let n = (1u64 << a) as f64;
        // Division by a power of two is exact; psi's rounding (a few units in the last place
        // of the angle) moves a disc centre by far less than tol.
        let width = sl.width() / n;
        let psi = sl.lo + (j as f64 + 0.5) * width;
        // The orientations `locate` assigns to the slice differ from `[lo, hi]` by the rounding
        // of its ends: a few units in the last place of 2 pi, shared among the sub-intervals.
        let slack = 8.0 * EPS * (sl.lo.abs() + sl.hi.abs() + 1.0) / n;
        let h = (0.5 * width + slack) * (1.0 + 4.0 * EPS);
        let (s, co) = psi.sin_cos();
        let centre = |x: [f64; 2], y: [f64; 2]| {
            [x[0] - (co * y[0] - s * y[1]), x[1] - (s * y[0] + co * y[1])]
        };
        let mut area = 0.0;
        for t in ctx.tris {
            area += tri_area(t) + 4.0 * EPS * magnitude(t) * perimeter(t);
        }
        let (discs, ae) = union_discs(ctx.all, &centre);
        let total = ctx.tris.len() as f64;
        // No more than the triangles' whole area over the whole sub-interval.
        let trivial = area * (1.0 + 2.0 * total * EPS) * (width + slack) * (1.0 + 2.0 * EPS);
        // The arguments below need the centres within `tol / 4` of `X - Rot(psi) Y` (true for
        // a scene's tolerance, about 45 units in the last place of its coordinates, or more).
        let tol = self.tol;
        if ae.is_nan() || tol.is_nan() || 4.0 * ae > tol {
            return SliceVolume {
                lower: 0.0,
                upper: trivial,
            };
        }
        let groups = self.arms_at((s, co));
        let (b, green, annuli) = exposed_pass(
            &discs,
            self.ball,
            self.union,
            &groups,
            h,
            tol,
            ae,
            &ctx.index,
            &ctx.boundary,
            &mut ExposedScratch::default(),
        );
        // The area at psi from the union's exposed arcs; where that cannot be certified, from
        // the triangles one by one, with the discs grown by the centres' error too (so they
        // hold those of the band's union) and the annuli added to the upper side.
        let AreaBounds { lower, upper } = green.unwrap_or_else(|| {
            let depth = BASE_CELL_DEPTH + CELL_DEPTH_STEP * a;
            let t = self.triangle_areas(ctx, &centre, tol, 2.0 * ae, depth);
            AreaBounds {
                lower: t.lower,
                upper: (t.upper + annuli) * (1.0 + 2.0 * EPS),
            }
        });
        let lo = lower * (width - slack).max(0.0) * (1.0 - 2.0 * EPS) - b.loss;
        let hi = upper * (width + slack) * (1.0 + 2.0 * EPS) + b.gain;
        SliceVolume {
            lower: (lo * (1.0 - 4.0 * EPS)).max(0.0),
            upper: (hi * (1.0 + 4.0 * EPS)).min(trivial),
        }
    }
}

/// The collision discs of `pairs` at an orientation (`centre` maps a pair to its computed
/// centre there), and a bound on each coordinate's error against `X - Rot(psi) Y` (the
/// rotation's and the difference's rounding).
fn union_discs(
    pairs: &[Pair],
    centre: &dyn Fn([f64; 2], [f64; 2]) -> [f64; 2],
) -> (Vec<UnionDisc>, f64) {
    let discs = pairs
        .iter()
        .map(|p| UnionDisc {
            q: centre(p.x, p.y),
            r: p.r,
            obj: p.obj,
            ob: p.ob,
        })
        .collect();
    let ae = 8.0
        * EPS
        * pairs
            .iter()
            .map(|p| p.x[0].abs().max(p.x[1].abs()) + p.y[0].hypot(p.y[1]))
            .fold(0.0, f64::max);
    (discs, ae)
}

/// For tests: runs `f` on the volume geometry of `obstacles` and `object` (refinement 0).
#[cfg(test)]
pub(super) fn with_geometry<R>(
    obstacles: Vec<Disc>,
    object: &[Disc],
    tol: f64,
    f: impl FnOnce(&VolumeGeometry) -> R,
) -> R {
    let ball = BallModel::from_discs(obstacles, object.to_vec());
    let union = UnionArcs::new(&ball, object, tol);
    f(&VolumeGeometry {
        ball: &ball,
        union: &union,
        object,
        tol,
        refine: 0,
    })
}

/// What every node of one slice's sub-interval tree shares.
struct SliceCtx<'s> {
    sl: &'s SliceInterval,
    tris: &'s [[[f64; 2]; 3]],
    arms: &'s [Arm],
    /// Per triangle, the pairs that may touch it (only if some node needs the per-triangle
    /// areas).
    pairs: OnceCell<Vec<Vec<Pair>>>,
    /// The union of `pairs`, each pair once.
    all: &'s [Pair],
    index: TriangleIndex,
    boundary: RegionBoundary,
}

type TriangleBox = GeomWithData<Rectangle<[f64; 2]>, [[f64; 2]; 3]>;

/// A triangle's box (`lo`, `hi`) and the triangle.
type BoxedTriangle = ([f64; 2], [f64; 2], [[f64; 2]; 3]);

/// The component's triangles in one slice, by bounding box: an R-tree, or for a few a list.
pub(super) struct TriangleIndex {
    tree: RTree<TriangleBox>,
    /// For regions of at most [`FEW_TRIANGLES`] triangles (and then an empty tree): their
    /// boxes and the triangles, scanned in order, which there costs less than the tree's query.
    few: Vec<BoxedTriangle>,
}

impl TriangleIndex {
    pub(super) fn new(tris: &[[[f64; 2]; 3]]) -> Self {
        if tris.len() <= FEW_TRIANGLES {
            let few = tris
                .iter()
                .map(|t| {
                    let (lo, hi) = super::graph::tri_box(t);
                    (lo, hi, *t)
                })
                .collect();
            return Self {
                tree: RTree::new(),
                few,
            };
        }
        let items = tris
            .iter()
            .map(|t| {
                let (lo, hi) = super::graph::tri_box(t);
                GeomWithData::new(Rectangle::from_corners(lo, hi), *t)
            })
            .collect();
        Self {
            tree: RTree::bulk_load(items),
            few: Vec::new(),
        }
    }
}

/// Whether some triangle of `index` comes within `dist` of `p` (or a hair farther), testing
/// first the triangle `last` (one of the index's) and recording there the triangle found:
/// queries along a curve mostly find the same one.
pub(super) fn point_near_triangles(
    index: &TriangleIndex,
    p: [f64; 2],
    dist: f64,
    last: &mut Option<[[f64; 2]; 3]>,
) -> bool {
    let d = dist * (1.0 + 1e-9);
    if let Some(t) = last {
        if point_triangle_distance2(t, p) <= d * d {
            return true;
        }
    }
    let (lo, hi) = ([p[0] - d, p[1] - d], [p[0] + d, p[1] + d]);
    if !index.few.is_empty() {
        // The tree's test: the triangle's box meets the query's box.
        let found = index.few.iter().find(|(a, b, t)| {
            a[0] <= hi[0]
                && lo[0] <= b[0]
                && a[1] <= hi[1]
                && lo[1] <= b[1]
                && point_triangle_distance2(t, p) <= d * d
        });
        if let Some(&(_, _, t)) = found {
            *last = Some(t);
        }
        return found.is_some();
    }
    let env = AABB::from_corners(lo, hi);
    match index
        .tree
        .locate_in_envelope_intersecting(&env)
        .find(|g| point_triangle_distance2(&g.data, p) <= d * d)
    {
        Some(g) => {
            *last = Some(g.data);
            true
        }
        None => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn disc_area_of_degenerate_and_disjoint_cases() {
        let t = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        // Far away: nothing.
        assert!(triangle_disc_area(&t, [10.0, 10.0], 1.0).0.abs() < 1e-15);
        // A huge disc holds the whole triangle.
        assert!((triangle_disc_area(&t, [0.2, 0.2], 100.0).0 - 0.5).abs() < 1e-12);
        // A tiny disc inside the triangle.
        let (a, _) = triangle_disc_area(&t, [0.25, 0.25], 0.1);
        assert!((a - PI * 0.01).abs() < 1e-14, "{a}");
        // A zero-area triangle.
        let flat = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        assert_eq!(triangle_disc_area(&flat, [0.5, 0.0], 1.0).0, 0.0);
    }

    #[test]
    fn disc_area_of_a_quarter_disc_and_both_orientations() {
        // The unit disc about a right-angle vertex whose legs are longer than 1: a quarter.
        let t = [[0.0, 0.0], [3.0, 0.0], [0.0, 3.0]];
        let (a, _) = triangle_disc_area(&t, [0.0, 0.0], 1.0);
        assert!((a - PI / 4.0).abs() < 1e-14, "{a}");
        let cw = [t[0], t[2], t[1]];
        let (b, _) = triangle_disc_area(&cw, [0.0, 0.0], 1.0);
        assert!((a - b).abs() < 1e-15);
    }

    /// The closed form against a fine midpoint sum on a grid.
    #[test]
    fn disc_area_matches_quadrature() {
        let t = [[0.3, -0.2], [2.1, 0.4], [0.9, 1.7]];
        for (q, r) in [([1.0, 0.5], 0.8), ([2.0, 0.0], 1.0), ([0.0, 1.0], 1.2)] {
            let (a, e) = triangle_disc_area(&t, q, r);
            let n = 1500;
            let (x0, y0, dx) = (0.3 - 1e-9, -0.2 - 1e-9, 1.8 / n as f64 + 1e-12);
            let dy = 1.9 / n as f64 + 1e-12;
            let mut sum = 0.0;
            for i in 0..n {
                for k in 0..n {
                    let p = [x0 + (i as f64 + 0.5) * dx, y0 + (k as f64 + 0.5) * dy];
                    let inside_disc = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) < r * r;
                    if inside_disc && point_triangle_distance2(&t, p) == 0.0 {
                        sum += dx * dy;
                    }
                }
            }
            assert!((a - sum).abs() < 5e-3, "{a} vs {sum}");
            assert!(e > 0.0 && e < 1e-12);
        }
    }

    #[test]
    fn point_triangle_distance_cases() {
        let t = [[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]];
        assert_eq!(point_triangle_distance2(&t, [0.5, 0.5]), 0.0);
        assert!((point_triangle_distance2(&t, [1.0, -1.0]) - 1.0).abs() < 1e-15);
        assert!((point_triangle_distance2(&t, [-3.0, -4.0]) - 25.0).abs() < 1e-13);
        assert!((point_triangle_distance2(&t, [2.0, 2.0]) - 2.0).abs() < 1e-15);
    }

    /// Power-cell clipping against a fine grid count, for up to 40 random discs, at the origin
    /// and far from it: the lower side's covered area is at least, the upper side's at most,
    /// the union's area in the triangle, and both are close to it.
    #[test]
    fn power_pieces_bound_the_union_area() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for case in 0..24 {
            let off = if case % 2 == 1 { 1e6 } else { 0.0 };
            let k = [2usize, 3, 6, 12, 40][case % 5];
            let t = [[off, off], [off + 3.0, off + 0.5], [off + 1.0, off + 2.5]];
            let discs: Vec<Circle> = (0..k)
                .map(|_| Circle {
                    q: [
                        off + rng.random_range(-0.5..3.5),
                        off + rng.random_range(-0.5..3.0),
                    ],
                    rho: rng.random_range(0.1..1.2),
                })
                .collect();
            let mut discs = discs;
            if case % 3 == 0 {
                // Nearly concentric copies (merged before clipping), one containing its
                // original and one inside it.
                for i in 0..k.min(4) {
                    let d = discs[i];
                    for (dx, dr) in [(1e-10, 1e-7), (0.0, -1e-3), (3e-9, 0.0)] {
                        discs.push(Circle {
                            q: [d.q[0] + dx, d.q[1]],
                            rho: d.rho + dr,
                        });
                    }
                }
            }
            let k = discs.len();
            let idx: Vec<u32> = (0..k as u32).collect();
            let mut scratch = Scratch::default();
            let (hi, lo, e) = power_pieces_area(&t, &discs, &idx, &mut scratch);
            let (e_hi, e_lo) = (e, e);
            // Grid count of the union in the triangle, relative to the first vertex.
            let n = 1200;
            let (mut inside, mut count) = (0usize, 0usize);
            for i in 0..n {
                for j in 0..n {
                    let p = [
                        (i as f64 + 0.5) * 3.0 / n as f64,
                        (j as f64 + 0.5) * 2.5 / n as f64,
                    ];
                    let rel = t.map(|v| [v[0] - off, v[1] - off]);
                    if point_triangle_distance2(&rel, p) > 0.0 {
                        continue;
                    }
                    count += 1;
                    if discs.iter().any(|d| {
                        (p[0] + off - d.q[0]).powi(2) + (p[1] + off - d.q[1]).powi(2)
                            < d.rho * d.rho
                    }) {
                        inside += 1;
                    }
                }
            }
            let cell = 7.5 / (n * n) as f64;
            let grid = inside as f64 * cell;
            let slack = 0.003 * tri_area(&t) + 1e-9;
            assert!(lo - e_lo <= hi + e_hi, "{case}: {lo} {hi}");
            assert!(hi + e_hi >= grid - slack, "{case} k {k}: {hi} < {grid}");
            assert!(lo - e_lo <= grid + slack, "{case} k {k}: {lo} > {grid}");
            // `covers - within` is the strips (`mu / d` times a piece's diameter per line that
            // bounds it; `mu` grows with the coordinates' magnitude: about 1.2e-6 in all at 1e6
            // with 12 discs and their copies) and the growth of a disc that absorbed a nearly
            // concentric copy (about 7e-9 for the copies 3e-9 away).
            let close = if off > 0.0 { 4e-6 } else { 1e-7 };
            assert!(hi - lo < close, "{case} k {k}: {lo} {hi}");
            assert!(count > 0);
        }
    }

    /// Two unit discs whose centres are 1 apart.
    const TWO_DISCS: [Circle; 2] = [
        Circle {
            q: [-0.5, 0.0],
            rho: 1.0,
        },
        Circle {
            q: [0.5, 0.0],
            rho: 1.0,
        },
    ];

    /// Bounds on the free area of the square `[-3, 3]^2` (two triangles) minus `discs[idx]`:
    /// the lower side for the discs, the upper for them shrunk by `2 tol`.
    fn square_free(discs: &[Circle], idx: &[u32], depth: u32, tol: f64) -> (f64, f64) {
        let sq = [
            [[-3.0, -3.0], [3.0, -3.0], [3.0, 3.0]],
            [[-3.0, -3.0], [3.0, 3.0], [-3.0, 3.0]],
        ];
        let mut acc = Acc::default();
        let mut scratch = Scratch::default();
        let mut pool = vec![Vec::new(); depth as usize + 1];
        for t in &sq {
            cell_minus_discs(t, discs, idx, depth, tol, &mut pool, &mut scratch, &mut acc);
        }
        (acc.lower - acc.err, acc.upper + acc.err)
    }

    /// A square of two triangles minus two overlapping discs: the bounds contain the exact
    /// area (lens formula) and close in with depth.
    #[test]
    fn two_discs_bounds_contain_the_exact_area_and_converge() {
        let discs = TWO_DISCS;
        // Union of two unit discs at distance 1: 2 pi - lens, lens = 2 acos(1/2) - sqrt(3)/2.
        let lens = 2.0 * (0.5f64).acos() - 0.75f64.sqrt();
        let exact = 36.0 - (2.0 * PI - lens);
        let mut last = (0.0, f64::INFINITY);
        for depth in [0, 2, 4, 6, 8] {
            // The upper side is for the discs shrunk by 2 tol: a larger free area still.
            let (lo, hi) = square_free(&discs, &[0, 1], depth, 1e-12);
            assert!(lo <= exact && exact <= hi, "{depth}: {lo} {exact} {hi}");
            assert!(lo >= last.0 - 1e-10 && hi <= last.1 + 1e-10, "{depth}");
            last = (lo, hi);
        }
        assert!(last.1 - last.0 < 1e-3, "{last:?}");
    }

    /// Union area of two discs of radius `r` whose centres are `d <= 2 r` apart.
    fn two_disc_union(r: f64, d: f64) -> f64 {
        let lens = 2.0 * r * r * (d / (2.0 * r)).acos() - 0.5 * d * (4.0 * r * r - d * d).sqrt();
        2.0 * PI * r * r - lens
    }

    /// The two sides of power clipping against closed-form unions inside a large triangle, at
    /// the origin and far from it: two unit discs 1 apart, a disc and a copy `3e-9` away (its
    /// nearly concentric merge grows the larger disc, which `within` must give back), and a
    /// disc with a smaller concentric copy.
    #[test]
    fn power_pieces_contain_closed_form_unions() {
        for off in [0.0, 1e3, 1e6] {
            let t = [
                [off - 9.0, off - 6.0],
                [off + 9.0, off - 6.0],
                [off, off + 9.0],
            ];
            let c = |x: f64, rho: f64| Circle {
                q: [off + x, off + 0.5],
                rho,
            };
            let d = 3e-9;
            // 2 pi - lens(d) = pi + 2 d - d^3 / 12 + ..., to far below the margins.
            let cases = [
                (vec![c(-0.5, 1.0), c(0.5, 1.0)], two_disc_union(1.0, 1.0)),
                (vec![c(0.0, 1.0), c(d, 1.0)], PI + 2.0 * d),
                (vec![c(0.0, 1.0), c(0.0, 0.999)], PI),
            ];
            for (n, (discs, exact)) in cases.iter().enumerate() {
                let mut scratch = Scratch::default();
                let (covers, within, err) = power_pieces_area(&t, discs, &[0, 1], &mut scratch);
                assert!(
                    within - err <= *exact && *exact <= covers + err,
                    "off {off} case {n}: {within} - {err} <= {exact} <= {covers}"
                );
                // The strips' bound grows with `mu`, so with the coordinates' magnitude.
                let close = 1e-7 + 1e-11 * off;
                assert!(
                    covers - within < close,
                    "off {off} case {n}: {within} {covers}"
                );
            }
        }
    }

    /// The upper side of `cell_minus_discs` is for the discs shrunk by `2 tol`: with a large
    /// `tol` it must still reach the free area the shrunk discs leave (closed form), and the
    /// lower side stay below the one the discs leave, for cells measured whole, by power
    /// clipping, subdivided, and inside one disc.
    #[test]
    fn cell_bounds_hold_for_the_discs_shrunk_by_twice_the_tolerance() {
        let tol = 1e-3;
        let discs = TWO_DISCS;
        let free = 36.0 - two_disc_union(1.0, 1.0);
        let free_shrunk = 36.0 - two_disc_union(1.0 - 2.0 * tol, 1.0);
        for depth in [0, 3, 6] {
            let (lo, hi) = square_free(&discs, &[0, 1], depth, tol);
            assert!(lo <= free, "{depth}: {lo} > {free}");
            assert!(hi >= free_shrunk, "{depth}: {hi} < {free_shrunk}");
        }
        // One disc (closed form per cell); 40 concentric ones (the largest dominates the
        // rest); and 40 unit discs with centres on a circle of radius `dr` (none dominates
        // another in the square: more than POWER_CLIP_MAX at the depth limit, so one disc
        // bounds the union from below). Their union lies between the discs of radius
        // `1 -+ dr` about the circle's centre.
        let unit = |rho: f64| Circle { q: [0.2, 0.1], rho };
        let nested: Vec<Circle> = (0..40).map(|i| unit(1.0 - 1e-4 * i as f64)).collect();
        let dr = 1e-3;
        let ring: Vec<Circle> = (0..40)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 40.0;
                Circle {
                    q: [0.2 + dr * a.cos(), 0.1 + dr * a.sin()],
                    rho: 1.0,
                }
            })
            .collect();
        let idx: Vec<u32> = (0..40).collect();
        let mut scratch = Scratch::default();
        undominated(
            &[[-3.0, -3.0], [3.0, -3.0], [3.0, 3.0]],
            &ring,
            &idx,
            &mut scratch,
        );
        assert_eq!(scratch.kept.len(), 40, "the ring's discs are all kept");
        for (discs, idx, spread) in [
            (&nested[..1], &idx[..1], 0.0),
            (&nested[..], &idx[..], 0.0),
            (&ring[..], &idx[..], dr),
        ] {
            let (lo, hi) = square_free(discs, idx, 0, tol);
            assert!(lo <= 36.0 - PI, "{} discs: {lo}", discs.len());
            let free_shrunk = 36.0 - PI * (1.0 - 2.0 * tol - spread).powi(2);
            assert!(
                hi >= free_shrunk,
                "{} discs: {hi} < {free_shrunk}",
                discs.len()
            );
        }
        // One cell inside a disc: nothing free below, the annulus above.
        let inner = [[-0.1, -0.1], [0.1, -0.1], [0.0, 0.1]];
        let one = [Circle {
            q: [0.0, 0.0],
            rho: 0.02f64.sqrt() + 1.5 * tol,
        }];
        let mut acc = Acc::default();
        let mut pool = vec![Vec::new(); 1];
        cell_minus_discs(
            &inner,
            &one,
            &[0],
            0,
            tol,
            &mut pool,
            &mut Scratch::default(),
            &mut acc,
        );
        assert_eq!(acc.lower, 0.0);
        // The shrunk disc (radius sqrt(0.02) - tol / 2) leaves the corners free.
        assert!(acc.upper > 0.0, "{acc:?}");
    }

    /// `undominated` leaves out only discs whose part in the cell another kept disc holds:
    /// random discs about random triangles, at the origin and far from it, every sampled point
    /// of a left-out disc in the triangle lies in a kept disc. Both outcomes must occur.
    #[test]
    fn left_out_discs_lie_in_the_kept_ones_in_the_cell() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let (mut gone, mut kept) = (0, 0);
        for case in 0..60 {
            let off = [0.0, 1e3, 1e6][case % 3];
            let mut v = || {
                [
                    off + rng.random_range(0.0..3.0),
                    off + rng.random_range(0.0..3.0),
                ]
            };
            let t = [v(), v(), v()];
            if tri_area(&t) < 0.2 {
                continue;
            }
            let k = rng.random_range(2..60);
            let discs: Vec<Circle> = (0..k)
                .map(|_| Circle {
                    q: [
                        off + rng.random_range(-1.0..4.0),
                        off + rng.random_range(-1.0..4.0),
                    ],
                    rho: if case % 2 == 0 {
                        1.0
                    } else {
                        rng.random_range(0.2..2.0)
                    },
                })
                .collect();
            let idx: Vec<u32> = (0..k as u32).collect();
            let mut scratch = Scratch::default();
            undominated(&t, &discs, &idx, &mut scratch);
            let keep = &scratch.kept;
            assert!(!keep.is_empty());
            kept += keep.len();
            let (lo, hi) = super::super::graph::tri_box(&t);
            for j in idx.iter().filter(|j| !keep.contains(j)) {
                gone += 1;
                let d = discs[*j as usize];
                let n = 40;
                for a in 0..=n {
                    for b in 0..=n {
                        let p = [
                            lo[0] + (hi[0] - lo[0]) * a as f64 / n as f64,
                            lo[1] + (hi[1] - lo[1]) * b as f64 / n as f64,
                        ];
                        let inside = |c: &Circle, slack: f64| {
                            (p[0] - c.q[0]).powi(2) + (p[1] - c.q[1]).powi(2)
                                < c.rho * c.rho + slack
                        };
                        if point_triangle_distance2(&t, p) > 0.0 || !inside(&d, 0.0) {
                            continue;
                        }
                        assert!(
                            keep.iter().any(|&b| inside(&discs[b as usize], 1e-9)),
                            "case {case}: {p:?} of disc {j} is in no kept disc"
                        );
                    }
                }
            }
        }
        assert!(gone > 200 && kept > 200, "{gone} left out, {kept} kept");
    }

    /// `cell_minus_discs` with many discs (most dominated in most cells, some cells still
    /// touched by more than POWER_CLIP_MAX) against a grid count of the free area: the lower
    /// bound below it, the upper above it, at depths 0 and 3.
    #[test]
    fn cell_bounds_with_many_discs_contain_a_grid_count() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(23);
        let t = [[0.0, 0.0], [4.0, 0.5], [1.0, 3.5]];
        for case in 0..6 {
            let k = [40usize, 60, 90][case % 3];
            let discs: Vec<Circle> = (0..k)
                .map(|_| Circle {
                    q: [rng.random_range(-0.5..4.5), rng.random_range(-0.5..4.0)],
                    rho: rng.random_range(0.1..0.6),
                })
                .collect();
            let n = 700;
            let mut free = 0usize;
            for i in 0..n {
                for j in 0..n {
                    let p = [
                        (i as f64 + 0.5) * 4.0 / n as f64,
                        (j as f64 + 0.5) * 3.5 / n as f64,
                    ];
                    if point_triangle_distance2(&t, p) == 0.0
                        && !discs.iter().any(|d| {
                            (p[0] - d.q[0]).powi(2) + (p[1] - d.q[1]).powi(2) < d.rho * d.rho
                        })
                    {
                        free += 1;
                    }
                }
            }
            let grid = free as f64 * 14.0 / (n * n) as f64;
            let slack = 0.01 * tri_area(&t);
            let idx: Vec<u32> = (0..k as u32).collect();
            for depth in [0, 3] {
                let mut acc = Acc::default();
                let mut pool = vec![Vec::new(); depth as usize + 1];
                cell_minus_discs(
                    &t,
                    &discs,
                    &idx,
                    depth,
                    1e-12,
                    &mut pool,
                    &mut Scratch::default(),
                    &mut acc,
                );
                let (lo, hi) = (acc.lower - acc.err, acc.upper + acc.err);
                assert!(lo <= grid + slack, "{case} {depth}: {lo} > {grid}");
                assert!(hi >= grid - slack, "{case} {depth}: {hi} < {grid}");
                if depth == 3 {
                    assert!(hi - lo < 0.02 * tri_area(&t), "{case}: {lo} {hi}");
                }
            }
        }
    }

    /// `pairs_near` must return every obstacle-object pair whose grown collision disc, at some
    /// sub-interval of the slice down to depth 5, comes within its radius + 2 tol of the
    /// triangle (the widest test `cell_minus_discs` applies to the triangle or a sub-cell of
    /// it). Checked against all pairs, with long levers and wide slices, at the origin and far
    /// from it; the cases where only the lever brings a pair within reach must occur, and
    /// must need most of the lever term, so a shorter reach fails here.
    #[test]
    fn pairs_near_returns_every_pair_that_can_touch_a_cell() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(16);
        let (mut lever_only, mut most_of_lever) = (0usize, 0f64);
        for case in 0..12 {
            let off = if case % 3 == 2 { 1e6 } else { 0.0 };
            let obstacles: Vec<Disc> = (0..60)
                .map(|_| {
                    let r = if case % 2 == 0 {
                        0.4
                    } else {
                        rng.random_range(0.1..0.6)
                    };
                    Disc::new(
                        off + rng.random_range(-6.0..6.0),
                        off + rng.random_range(-6.0..6.0),
                        r,
                    )
                })
                .collect();
            let object = vec![
                Disc::new(0.0, 0.0, 0.3),
                Disc::new(3.0, 1.0, 0.2),
                Disc::new(-4.5, 0.5, 0.1),
            ];
            let ball = BallModel::from_discs(obstacles.clone(), object.clone());
            let tol = if off > 0.0 { 1e-7 } else { 1e-9 };
            let union = UnionArcs::new(&ball, &object, tol);
            let geo = VolumeGeometry {
                ball: &ball,
                union: &union,
                object: &object,
                tol,
                refine: 0,
            };
            let lo = rng.random_range(0.0..6.0);
            let w = [0.05, 0.3, 1.0, 2.5][case % 4];
            let sl = SliceInterval {
                phi: lo + 0.5 * w,
                lo,
                hi: lo + w,
            };
            let arms = geo.arms(&sl);
            // One call for many triangles (few, or enough for the triangles' grid of
            // `TriangleCells`), and one for a single triangle.
            let tris: Vec<[[f64; 2]; 3]> = (0..[40, 150][case % 2])
                .map(|_| {
                    let c = [
                        off + rng.random_range(-5.0..5.0),
                        off + rng.random_range(-5.0..5.0),
                    ];
                    let s = rng.random_range(0.05..1.5);
                    [0, 1, 2].map(|_| {
                        [
                            c[0] + rng.random_range(-s..s),
                            c[1] + rng.random_range(-s..s),
                        ]
                    })
                })
                .collect();
            let (mut found, all) = geo.pairs_near(&tris, &sl, &arms, true);
            let (none, only) = geo.pairs_near(&tris, &sl, &arms, false);
            assert!(none.is_empty());
            let key = |p: &Pair| (p.obj, p.ob);
            assert_eq!(
                only.iter().map(key).collect::<Vec<_>>(),
                all.iter().map(key).collect::<Vec<_>>(),
                "the union alone: the same pairs in the same order"
            );
            let union: std::collections::BTreeSet<(u32, u32)> =
                found.iter().flatten().map(|p| (p.obj, p.ob)).collect();
            assert_eq!(all.len(), union.len(), "each pair once");
            assert!(all.iter().all(|p| union.contains(&(p.obj, p.ob))));
            found[0] = geo.pairs_near(&tris[..1], &sl, &arms, true).0.remove(0);
            for (t, pairs) in tris.iter().zip(&found) {
                let t = *t;
                let got: std::collections::BTreeSet<[u64; 4]> = pairs
                    .iter()
                    .map(|p| [p.x[0], p.x[1], p.y[0], p.y[1]].map(f64::to_bits))
                    .collect();
                for o in &obstacles {
                    for d in &object {
                        let r = o.r + d.r;
                        let lever = d.x.hypot(d.y);
                        let centre = |psi: f64| {
                            let (sn, co) = psi.sin_cos();
                            [o.x - (co * d.x - sn * d.y), o.y - (sn * d.x + co * d.y)]
                        };
                        let mut needed = false;
                        for a in 0..=5u32 {
                            let n = 1u64 << a;
                            let h = 0.5 * w / n as f64;
                            for j in 0..n {
                                let psi = lo + (2 * j + 1) as f64 * h;
                                let near = r + h * lever + 3.0 * tol;
                                needed |= point_triangle_distance2(&t, centre(psi)) < near * near;
                            }
                        }
                        if !needed {
                            continue;
                        }
                        let key = [o.x, o.y, d.x, d.y].map(f64::to_bits);
                        assert!(
                            got.contains(&key),
                            "case {case}: pair {o:?} {d:?} missed for {t:?}"
                        );
                        let dm = point_triangle_distance2(&t, centre(sl.phi)).sqrt();
                        if dm > r + 4.0 * tol {
                            lever_only += 1;
                            most_of_lever = most_of_lever.max((dm - r) / (0.5 * w * lever));
                        }
                    }
                }
            }
        }
        assert!(lever_only > 50, "{lever_only}");
        assert!(most_of_lever > 0.9, "{most_of_lever}");
    }

    /// One slice of an object among obstacles, the region two triangles over the square
    /// `[off - 4.5, off + 4.5]^2`: the swept bounds at `volume_refine = 0`, and fine
    /// references that isolate the band. With `F(t)` the free set at `t` and `psi` the slice's
    /// centre, the lower bound must not exceed `integral of area(T ∩ F(psi) ∩ F(theta))` (what
    /// it claims: the area free at `psi` minus what is swept into collision) and the upper
    /// bound must reach `integral of area(T ∩ (F(psi) ∪ F(theta)))`. Both references cut the
    /// slice into 512 sub-intervals bounded by grown and shrunk discs at cell depth 7.
    /// Returns how many times the true swept area the band is, the closer side's.
    fn swept_against_reference(
        obstacles: Vec<Disc>,
        object: &[Disc],
        off: f64,
        lo: f64,
        w: f64,
    ) -> f64 {
        let ball = BallModel::from_discs(obstacles, object.to_vec());
        let tol = if off > 0.0 { 1e-8 } else { 1e-11 };
        let union = UnionArcs::new(&ball, object, tol);
        let geo = VolumeGeometry {
            ball: &ball,
            union: &union,
            object,
            tol,
            refine: 0,
        };
        let (a, b) = (off - 4.5, off + 4.5);
        let tris = [[[a, a], [b, a], [b, b]], [[a, a], [b, b], [a, b]]];
        let free: Vec<FreeTriangle> = tris
            .iter()
            .map(|&p| FreeTriangle {
                p,
                rad: [0.0; 3],
                comp: 0,
            })
            .collect();
        let sl = SliceInterval {
            phi: lo + 0.5 * w,
            lo,
            hi: lo + w,
        };
        let got = geo.slice_volume(&sl, free.iter());
        let pairs: Vec<(Disc, Disc)> = ball
            .obstacles()
            .iter()
            .flat_map(|o| object.iter().map(move |d| (*o, *d)))
            .collect();
        // The collision discs at `t`, grown by `g` times their motion over `hw`.
        let discs = |t: f64, g: f64, hw: f64| -> Vec<Circle> {
            let (s, co) = t.sin_cos();
            pairs
                .iter()
                .map(|(o, d)| Circle {
                    q: [o.x - (co * d.x - s * d.y), o.y - (s * d.x + co * d.y)],
                    rho: o.r + d.r + g * hw * d.x.hypot(d.y),
                })
                .collect()
        };
        // Lower and upper bounds on the free area; the upper one is for the discs shrunk by
        // 2 tol, which only makes the references below a hair more lenient.
        let free_area = |d: &[Circle]| {
            let idx: Vec<u32> = (0..d.len() as u32).collect();
            let mut acc = Acc::default();
            let mut pool = vec![Vec::new(); 8];
            let mut scratch = Scratch::default();
            for t in &tris {
                cell_minus_discs(t, d, &idx, 7, tol, &mut pool, &mut scratch, &mut acc);
            }
            (acc.lower - acc.err, acc.upper + acc.err)
        };
        let psi = sl.lo + 0.5 * sl.width();
        let at_psi = discs(psi, 0.0, 0.0);
        let free_psi = free_area(&at_psi).0;
        let n = 512;
        let hw = 0.5 * w / n as f64;
        let (mut both, mut either) = (0.0, 0.0);
        for j in 0..n {
            let t = lo + (2 * j + 1) as f64 * hw;
            // Free at both: the union of the discs at psi and the shrunk ones at theta.
            let mut u = at_psi.clone();
            u.extend(discs(t, -1.0, hw));
            let both_hi = free_area(&u).1;
            let theta_lo = free_area(&discs(t, 1.0, hw)).0;
            both += 2.0 * hw * both_hi;
            either += 2.0 * hw * (free_psi + theta_lo - both_hi);
        }
        let flat = w * free_psi;
        eprintln!(
            "swept [{}, {}], free at both {both}, at either {either}, flat {flat}",
            got.lower, got.upper
        );
        assert!(got.lower <= both, "lower {} above {both}", got.lower);
        assert!(got.upper >= either, "upper {} below {either}", got.upper);
        ((flat - got.lower) / (flat - both)).min((got.upper - flat) / (either - flat))
    }

    /// [`swept_against_reference`] on random fields of equal discs, an object of three discs
    /// with long levers, slices up to 1.2 rad wide, at the origin and at 1e6. The references
    /// are first-order tight (the band is at most 1.6 times the swept area they measure), so
    /// a band cut to 60 % fails.
    #[test]
    fn swept_bounds_contain_a_fine_reference() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
        let mut sharpest = f64::INFINITY;
        for case in 0..6 {
            let off = if case % 2 == 1 { 1e6 } else { 0.0 };
            let obstacles: Vec<Disc> = (0..14)
                .map(|_| {
                    Disc::new(
                        off + rng.random_range(-4.0..4.0),
                        off + rng.random_range(-4.0..4.0),
                        0.5,
                    )
                })
                .collect();
            let object = [
                Disc::new(0.0, 0.0, 0.3),
                Disc::new(1.5, 0.5, 0.2),
                Disc::new(-1.0, -1.2, 0.25),
            ];
            let lo = rng.random_range(0.0..5.0);
            let w = [0.15, 0.6, 1.2][case % 3];
            sharpest = sharpest.min(swept_against_reference(obstacles, &object, off, lo, w));
        }
        eprintln!("band / swept area, smallest: {sharpest}");
        assert!(sharpest < 1.6, "{sharpest}");
    }

    /// Two object discs whose unions nearly coincide and move apart: a row of obstacles at
    /// period `2 l` and object discs at `+-(l - delta / 2, 0)`, so at `theta` near 0 the second
    /// union is the first shifted by `delta` along the row while they translate in opposite
    /// directions across it. Each union's boundary lies inside the other's by at most `delta`,
    /// less than the sweep's reach: it is exposed to the sweep and must be counted (an
    /// exposure test that ignores the reach drops half of it and fails here).
    #[test]
    fn swept_bounds_count_the_boundary_another_object_disc_hides() {
        // Levers of 1 and of 3 (the reach `h (|Y_i| + |Y_k|)` far above 1 there: a reach
        // divided by the levers instead hides most of it).
        for (off, delta, l) in [(0.0, 0.05, 1.0), (1e6, 0.03, 1.0), (0.0, 0.05, 3.0)] {
            let obstacles: Vec<Disc> = (-3..=3)
                .map(|k| Disc::new(off + 2.0 * l * k as f64, off, 0.5))
                .collect();
            let object = [
                Disc::new(l - 0.5 * delta, 0.0, 0.3),
                Disc::new(-l + 0.5 * delta, 0.0, 0.3),
            ];
            // Not loose by construction: the lower side's band is within twice the truth.
            let used = swept_against_reference(obstacles, &object, off, -0.075, 0.15);
            assert!(used < 2.0, "{used}");
        }
    }
}
