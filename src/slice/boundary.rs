//! Boundary pruning: keep only the collision discs that may touch the boundary of a slice's
//! collision set, and recognise the holes this leaves inside it.
//!
//! Slice `phi` has collision discs `(j, i)`: centre `X_j - Rot(phi) Y_i`, radius `R_j + g_i`
//! with `g_i = r_i - shrink`. Their union is `Sigma = U (+) K'` (Minkowski sum) with `U` the
//! obstacle union and `K'` the union of the discs `B(-Rot(phi) Y_i, g_i)`. A point `z` on the
//! circle of `(j, i)` with outward normal `n` is `u + k` with `u = X_j + R_j n` and
//! `k = -Rot Y_i + g_i n`; if `u` is inside `U`, `z` is inside `Sigma`; likewise if
//! `X_j + (R_j + g_i) n` is inside the union `U_g` of the obstacle discs grown by `g_i`, since
//! `Sigma` contains `U_g - Rot Y_i`. So only the arcs of grown obstacle circles exposed on the
//! boundary of `U_g` (computed once per build, independent of `phi`, at the smallest `g`: an
//! arc covered there stays covered when all discs grow) can reach the boundary of `Sigma`. An exposed arc of `(j, i)` is **certified covered**
//! when one other collision disc contains it with margin (exact test: the farthest point of an
//! arc from a centre is an end point or the point facing away from it). A disc none of whose
//! exposed arcs is uncertified is dropped: it contributes nothing to the boundary of `Sigma`.
//!
//! Dropping discs is always sound (the collision set only shrinks), and this rule keeps every
//! disc with a point on the boundary of `Sigma`. The kept union `K` then has the same boundary
//! as `Sigma`, so each component of the complement of `K` is either a component of the free
//! complement of `Sigma` or lies wholly inside `Sigma` (a *hole* left by the dropped discs): a
//! path from a free point into `Sigma \ K` would have to cross the boundary of `Sigma`, where
//! it enters a kept disc. One point decides which: [`BoundaryPruner::in_sigma`] is tested at a
//! witness point of each bounded component (see `cells::void_holes`), and holes are removed from
//! the free cells, so that they cannot join free components of the adjacent slices.

use crate::geometry::Disc;
use std::f64::consts::TAU;

/// Node spacing of the nearest-disc field, as a fraction of the smallest obstacle radius (it
/// only proposes candidate covers, each then tested exactly).
const FIELD_CELL: f64 = 0.5;
/// Longest arc piece, in radians, tested against one covering disc.
const PIECE: f64 = 0.6;
/// Covered intervals of an obstacle circle are shrunk by this angle before the exposed arcs
/// are taken, so that rounding can only enlarge the exposed arcs.
const ANGLE_SLACK: f64 = 1e-7;

/// One exposed arc piece of an obstacle circle.
#[derive(Clone, Copy, Debug)]
struct Piece {
    /// Unit vectors to the start and the end of the piece (counter-clockwise, span < pi).
    u0: [f64; 2],
    u1: [f64; 2],
    /// Outward normal at the middle of the piece.
    nx: f64,
    ny: f64,
}

/// The per-build (orientation-independent) data of boundary pruning.
#[derive(Clone, Debug)]
pub struct BoundaryPruner {
    obstacles: Vec<Disc>,
    pieces: Vec<Piece>,
    /// First piece of each obstacle disc (`pieces` is grouped by disc), plus a sentinel.
    first: Vec<u32>,
    /// Nearest-disc field: for each grid node, the obstacle disc minimising `|x - X_j| - R_j`
    /// among those within reach (`u32::MAX`: none).
    x0: f64,
    y0: f64,
    inv_cell: f64,
    nx: usize,
    ny: usize,
    near: Vec<u32>,
    /// Margin of every certification.
    tol: f64,
}

/// A uniform hash of disc indices by centre (for neighbour queries).
fn disc_hash(discs: &[Disc], cell: f64) -> std::collections::HashMap<(i64, i64), Vec<u32>> {
    let mut h: std::collections::HashMap<(i64, i64), Vec<u32>> = Default::default();
    for (k, d) in discs.iter().enumerate() {
        h.entry(((d.x / cell).floor() as i64, (d.y / cell).floor() as i64))
            .or_default()
            .push(k as u32);
    }
    h
}

/// For each disc, the discs that may cover part of its circle. Equal radii: the Delaunay
/// neighbours of its centre (a circle point inside another disc is closer to that centre, so
/// it leaves the Voronoi cell, whose sides come from Delaunay neighbours). Identical discs:
/// only the one spade keeps gets neighbours; the others get `None` (no exposed arc: the kept
/// one has them). Unequal radii: every disc whose centre is within `2 r_max` (hash grid).
fn neighbour_lists(discs: &[Disc]) -> Vec<Option<Vec<u32>>> {
    let n = discs.len();
    let r_max = discs.iter().map(|d| d.r).fold(0.0, f64::max);
    let equal = discs.windows(2).all(|w| w[0].r == w[1].r);
    if equal && n >= 3 {
        #[derive(Clone, Copy)]
        struct V {
            p: spade::Point2<f64>,
            idx: u32,
        }
        impl spade::HasPosition for V {
            type Scalar = f64;
            fn position(&self) -> spade::Point2<f64> {
                self.p
            }
        }
        let verts: Vec<V> = discs
            .iter()
            .enumerate()
            .map(|(k, d)| V {
                p: spade::Point2::new(d.x, d.y),
                idx: k as u32,
            })
            .collect();
        use spade::Triangulation;
        if let Ok(t) = spade::DelaunayTriangulation::<V>::bulk_load(verts) {
            // spade drops only exact duplicates of a kept position (equal radii here).
            let mut out = vec![None; n];
            for v in t.vertices() {
                let i = v.data().idx as usize;
                out[i] = Some(v.out_edges().map(|e| e.to().data().idx).collect());
            }
            return out;
        }
    }
    let hcell = (2.0 * r_max).max(f64::MIN_POSITIVE);
    let hash = disc_hash(discs, hcell);
    discs
        .iter()
        .map(|d| {
            let mut nb = Vec::new();
            let (kx, ky) = ((d.x / hcell).floor() as i64, (d.y / hcell).floor() as i64);
            for gx in kx - 1..=kx + 1 {
                for gy in ky - 1..=ky + 1 {
                    if let Some(l) = hash.get(&(gx, gy)) {
                        nb.extend_from_slice(l);
                    }
                }
            }
            Some(nb)
        })
        .collect()
}

/// The arcs of circle `i` not covered by any other disc, as `(start, span)` in radians.
fn exposed_arcs(discs: &[Disc], i: usize, neighbours: &[u32]) -> Vec<(f64, f64)> {
    let d = discs[i];
    let mut covered: Vec<(f64, f64)> = Vec::new();
    for &j in neighbours {
        let j = j as usize;
        if j == i {
            continue;
        }
        let e = discs[j];
        let (dx, dy) = (e.x - d.x, e.y - d.y);
        let d2 = dx * dx + dy * dy;
        if d2 >= (d.r + e.r) * (d.r + e.r) {
            continue;
        }
        let dist = d2.sqrt();
        // Disc i inside disc j (ties between identical discs: the lower index stays).
        if dist + d.r < e.r || (dist + d.r == e.r && j < i) {
            return Vec::new();
        }
        if dist + e.r <= d.r || dist == 0.0 {
            continue;
        }
        let mid = dy.atan2(dx);
        let half = ((d.r * d.r + dist * dist - e.r * e.r) / (2.0 * d.r * dist))
            .clamp(-1.0, 1.0)
            .acos()
            - ANGLE_SLACK;
        if half <= 0.0 {
            continue;
        }
        // mid is in [-pi, pi] and half in (0, pi]: one turn brings lo into [0, 2 pi).
        let lo = if mid - half < 0.0 {
            mid - half + TAU
        } else {
            mid - half
        };
        let hi = lo + 2.0 * half;
        if hi > TAU {
            covered.push((lo, TAU));
            covered.push((0.0, hi - TAU));
        } else {
            covered.push((lo, hi));
        }
    }
    covered.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::new();
    let mut reach = 0.0;
    for (lo, hi) in covered {
        if lo > reach {
            out.push((reach, lo - reach));
        }
        reach = f64::max(reach, hi);
    }
    if reach < TAU {
        out.push((reach, TAU - reach));
    }
    // Join an arc through angle 0 into one.
    if out.len() >= 2 && out[0].0 == 0.0 {
        let last = out.len() - 1;
        if out[last].0 + out[last].1 >= TAU {
            let first = out.remove(0);
            let l = out.len() - 1;
            out[l].1 += first.1;
        }
    }
    out
}

impl BoundaryPruner {
    /// The orientation-independent part: exposed arcs of the obstacle circles and the
    /// nearest-disc field, over the reach of core discs up to radius `g_max`. The field has
    /// at most about `max_cells` nodes. `tol` is the margin of every certification.
    pub fn new(
        obstacles: &[Disc],
        g_min: f64,
        g_max: f64,
        max_cells: usize,
        tol: f64,
    ) -> BoundaryPruner {
        let n = obstacles.len();
        let r_max = obstacles.iter().map(|d| d.r).fold(0.0, f64::max);
        let r_min = obstacles.iter().map(|d| d.r).fold(f64::INFINITY, f64::min);
        let mut pieces = Vec::new();
        let mut first = Vec::with_capacity(n + 1);
        // Exposed arcs of the obstacle union grown by the smallest core radius: an arc covered
        // there stays covered for every larger radius.
        let grown: Vec<Disc> = obstacles
            .iter()
            .map(|d| Disc::new(d.x, d.y, d.r + g_min.max(0.0)))
            .collect();
        if n > 0 && r_max > 0.0 {
            let neighbours = neighbour_lists(&grown);
            for (i, nb) in neighbours.iter().enumerate() {
                first.push(pieces.len() as u32);
                let Some(nb) = nb else { continue };
                for (a0, span) in exposed_arcs(&grown, i, nb) {
                    let k = (span / PIECE).ceil().max(1.0) as usize;
                    let step = span / k as f64;
                    for s in 0..k {
                        let a = a0 + s as f64 * step;
                        let (sn, cs) = (a + 0.5 * step).sin_cos();
                        let (s0, c0) = a.sin_cos();
                        let (s1, c1) = (a + step).sin_cos();
                        pieces.push(Piece {
                            u0: [c0, s0],
                            u1: [c1, s1],
                            nx: cs,
                            ny: sn,
                        });
                    }
                }
            }
        } else {
            first.resize(n, 0);
        }
        first.push(pieces.len() as u32);

        // The nearest-disc field over the obstacles grown by g_max.
        let reach = g_max.max(0.0);
        let (mut bx0, mut by0, mut bx1, mut by1) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        for d in obstacles {
            bx0 = bx0.min(d.x - d.r - reach);
            by0 = by0.min(d.y - d.r - reach);
            bx1 = bx1.max(d.x + d.r + reach);
            by1 = by1.max(d.y + d.r + reach);
        }
        let area = (bx1 - bx0) * (by1 - by0);
        let mut cell = (FIELD_CELL * r_min).max((area / max_cells.max(1) as f64).sqrt());
        if !(cell.is_finite() && cell > 0.0) {
            cell = 1.0;
        }
        let (x0, y0) = (bx0 - cell, by0 - cell);
        let (nx, ny) = if n == 0 || !area.is_finite() {
            (0, 0)
        } else {
            (
                ((bx1 - x0) / cell).ceil() as usize + 2,
                ((by1 - y0) / cell).ceil() as usize + 2,
            )
        };
        let mut near = vec![u32::MAX; nx * ny];
        let mut best = vec![f32::INFINITY; nx * ny];
        for (k, d) in obstacles.iter().enumerate() {
            let lim = d.r + reach + cell;
            let i0 = (((d.x - lim - x0) / cell).floor().max(0.0)) as usize;
            let i1 = (((d.x + lim - x0) / cell).ceil() as usize).min(nx.saturating_sub(1));
            let j0 = (((d.y - lim - y0) / cell).floor().max(0.0)) as usize;
            let j1 = (((d.y + lim - y0) / cell).ceil() as usize).min(ny.saturating_sub(1));
            for j in j0..=j1 {
                let py = y0 + j as f64 * cell - d.y;
                let row = j * nx;
                for i in i0..=i1 {
                    let px = x0 + i as f64 * cell - d.x;
                    let dist2 = px * px + py * py;
                    if dist2 > lim * lim {
                        continue;
                    }
                    let f = (dist2.sqrt() - d.r) as f32;
                    if f < best[row + i] {
                        best[row + i] = f;
                        near[row + i] = k as u32;
                    }
                }
            }
        }
        BoundaryPruner {
            obstacles: obstacles.to_vec(),
            pieces,
            first,
            x0,
            y0,
            inv_cell: 1.0 / cell,
            nx,
            ny,
            near,
            tol,
        }
    }

    /// The obstacle disc nearest (in `|x - X_j| - R_j`) to the grid node nearest `(x, y)`.
    #[inline]
    fn candidate(&self, x: f64, y: f64) -> Option<usize> {
        // Truncating signed casts (cheaper than unsigned ones): a point just left of the grid
        // may get node 0, which is only a proposal (every candidate is tested exactly);
        // out-of-range values saturate and fail the bounds test.
        let i = ((x - self.x0) * self.inv_cell + 0.5) as i64;
        let j = ((y - self.y0) * self.inv_cell + 0.5) as i64;
        if i < 0 || j < 0 || i >= self.nx as i64 || j >= self.ny as i64 {
            return None;
        }
        let (i, j) = (i as usize, j as usize);
        let k = self.near[j * self.nx + i];
        (k != u32::MAX).then_some(k as usize)
    }

    /// The rotated object offsets `Rot(phi) Y_i` and core radii `g_i` of a slice.
    fn layers(object: &[Disc], phi: f64, shrink: f64) -> Vec<(f64, f64, f64)> {
        let (s, c) = phi.sin_cos();
        object
            .iter()
            .map(|d| (c * d.x - s * d.y, s * d.x + c * d.y, d.r - shrink))
            .collect()
    }

    /// The collision discs of slice `phi` that may touch the boundary of its collision set.
    /// The rule needs one core radius (the slice method uses it only then); with several, or
    /// a vanished core, every collision disc is returned.
    pub fn slice_discs(&self, object: &[Disc], phi: f64, shrink: f64) -> Vec<Disc> {
        let layers = Self::layers(object, phi, shrink);
        if layers.iter().all(|l| l.2 == layers[0].2 && l.2 > 0.0) {
            return self.slice_discs_equal(object, phi, &layers);
        }
        crate::slice::cells::collision_discs(&self.obstacles, object, phi, shrink)
    }

    /// [`Self::slice_discs`] when every core disc has the same radius `g`. Then whether disc
    /// `(c, k)` covers a piece of `(j, i)` depends only on the offset `Rot(phi) (Y_k - Y_i)`
    /// (translate both by `Rot(phi) Y_i`), so each piece tests each distinct offset once (a
    /// bar of m evenly spaced discs has 2 m - 1 of them, not m^2 pairs).
    fn slice_discs_equal(
        &self,
        object: &[Disc],
        phi: f64,
        layers: &[(f64, f64, f64)],
    ) -> Vec<Disc> {
        let m = layers.len();
        let g = layers[0].2;
        let (sn, cs) = phi.sin_cos();
        // Distinct object-frame differences Y_k - Y_i (exact), rotated once each.
        let mut keys: Vec<(u64, u64)> = Vec::new();
        let mut offs: Vec<(f64, f64)> = Vec::new();
        let mut index = vec![0usize; m * m];
        let mut zero = usize::MAX;
        for i in 0..m {
            for k in 0..m {
                let (dx, dy) = (
                    object[k].x - object[i].x + 0.0,
                    object[k].y - object[i].y + 0.0,
                );
                let key = (dx.to_bits(), dy.to_bits());
                let at = match keys.iter().position(|&q| q == key) {
                    Some(a) => a,
                    None => {
                        keys.push(key);
                        offs.push((cs * dx - sn * dy, sn * dx + cs * dy));
                        keys.len() - 1
                    }
                };
                index[i * m + k] = at;
                if i == k {
                    zero = at;
                }
            }
        }
        // Each layer tries its offsets nearest first: the nearest layers cover most pieces,
        // and their memoised answers then serve the other layers. The zero offset (the
        // piece's own layer) is left out: the pieces are arcs exposed in that very layer's
        // union, so no disc of it contains one (leaving a test out only keeps more discs).
        let order: Vec<Vec<usize>> = (0..m)
            .map(|i| {
                let mut ks: Vec<usize> = (0..m).filter(|&k| index[i * m + k] != zero).collect();
                ks.sort_by(|&a, &b| {
                    let (oa, ob) = (offs[index[i * m + a]], offs[index[i * m + b]]);
                    (oa.0 * oa.0 + oa.1 * oa.1).total_cmp(&(ob.0 * ob.0 + ob.1 * ob.1))
                });
                ks.into_iter().map(|k| index[i * m + k]).collect()
            })
            .collect();
        // 0: not tested yet, 1: covers, 2: does not.
        let mut memo = vec![0u8; offs.len()];
        let mut keep = vec![false; m];
        let mut out = Vec::new();
        for (j, o) in self.obstacles.iter().enumerate() {
            let ps = &self.pieces[self.first[j] as usize..self.first[j + 1] as usize];
            if ps.is_empty() {
                continue;
            }
            keep.fill(false);
            let rad = o.r + g;
            for p in ps {
                memo.fill(0);
                for i in 0..m {
                    if keep[i] {
                        continue;
                    }
                    let covered = order[i].iter().any(|&d| {
                        if memo[d] == 0 {
                            let ok = self.piece_covered_by_offset(p, o, rad, offs[d], g);
                            memo[d] = if ok { 1 } else { 2 };
                        }
                        memo[d] == 1
                    });
                    keep[i] = !covered;
                }
            }
            for (i, &(lx, ly, _)) in layers.iter().enumerate() {
                if keep[i] {
                    out.push(Disc::new(o.x - lx, o.y - ly, rad));
                }
            }
        }
        out
    }

    /// Whether a collision disc at the non-zero offset `off` covers piece `p` of the circle
    /// `(X_j, rad)` (both translated by `Rot(phi) Y_i`): some obstacle disc `c` with
    /// `B(X_c - off, R_c + g)` containing the arc with margin.
    #[inline]
    fn piece_covered_by_offset(
        &self,
        p: &Piece,
        o: &Disc,
        rad: f64,
        off: (f64, f64),
        g: f64,
    ) -> bool {
        let mx = o.x + rad * p.nx + off.0;
        let my = o.y + rad * p.ny + off.1;
        let Some(c) = self.candidate(mx, my) else {
            return false;
        };
        let e = self.obstacles[c];
        let lim = e.r + g - self.tol;
        if (mx - e.x).powi(2) + (my - e.y).powi(2) >= lim * lim {
            return false;
        }
        arc_inside_disc(o.x, o.y, rad, &p.u0, &p.u1, e.x - off.0, e.y - off.1, lim)
    }

    /// Whether `(x, y)` lies, with margin, inside a collision disc of slice `phi` (all discs,
    /// dropped ones included). `false` when in doubt.
    pub fn in_sigma(&self, object: &[Disc], phi: f64, shrink: f64, x: f64, y: f64) -> bool {
        Self::layers(object, phi, shrink)
            .iter()
            .any(|&(lx, ly, g)| {
                let (px, py) = (x + lx, y + ly);
                self.candidate(px, py).is_some_and(|c| {
                    let e = self.obstacles[c];
                    let lim = e.r + g - self.tol;
                    lim > 0.0 && (px - e.x).powi(2) + (py - e.y).powi(2) < lim * lim
                })
            })
    }

    /// Exposed arc pieces (for tests and statistics).
    pub fn piece_count(&self) -> usize {
        self.pieces.len()
    }
}

/// Whether the arc of circle `(q, rad)` from direction `u0` counter-clockwise to direction
/// `u1` (less than pi apart) lies in the open disc `(c, lim)`: the farthest arc point from `c`
/// is an end point or the point in direction `q - c`.
#[allow(clippy::too_many_arguments)]
#[inline]
fn arc_inside_disc(
    qx: f64,
    qy: f64,
    rad: f64,
    u0: &[f64; 2],
    u1: &[f64; 2],
    cx: f64,
    cy: f64,
    lim: f64,
) -> bool {
    if lim <= 0.0 {
        return false;
    }
    let lim2 = lim * lim;
    let inside = |u: &[f64; 2]| {
        let (px, py) = (qx + rad * u[0] - cx, qy + rad * u[1] - cy);
        px * px + py * py < lim2
    };
    if !inside(u0) || !inside(u1) {
        return false;
    }
    let (dx, dy) = (qx - cx, qy - cy);
    let len = (dx * dx + dy * dy).sqrt();
    // Direction q - c between u0 and u1 (counter-clockwise): then the farthest point is there.
    // Doubtful signs count as "between" (the stricter test).
    let after_start = u0[0] * dy - u0[1] * dx >= -1e-12 * len;
    let before_end = dx * u1[1] - dy * u1[0] >= -1e-12 * len;
    if after_start && before_end {
        let d = len + rad;
        return d * d < lim2;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exposed_arcs_of_a_row() {
        let discs: Vec<Disc> = (0..5)
            .map(|k| Disc::new(2.0 * k as f64, 0.0, 4.0))
            .collect();
        let all: Vec<u32> = (0..5).collect();
        // The middle disc: two arcs about the normals +-y, each 2 * (pi/2 - acos(2/8)) wide
        // (its nearest neighbours at distance 2 cover the rest).
        let arcs = exposed_arcs(&discs, 2, &all);
        assert_eq!(arcs.len(), 2, "{arcs:?}");
        let want = 2.0 * (std::f64::consts::FRAC_PI_2 - (0.25f64).acos());
        for (a0, span) in &arcs {
            assert!((span - want).abs() < 1e-6, "{span} vs {want}");
            let mid = a0 + 0.5 * span;
            assert!((mid.sin().abs() - 1.0).abs() < 1e-6, "{mid}");
        }
        // A disc inside another has no exposed arc; of two identical discs one stays.
        let d = vec![Disc::new(0.0, 0.0, 3.0), Disc::new(0.5, 0.0, 1.0)];
        assert!(exposed_arcs(&d, 1, &[0, 1]).is_empty());
        assert_eq!(exposed_arcs(&d, 0, &[0, 1]).len(), 1);
        let d = vec![Disc::new(0.0, 0.0, 3.0), Disc::new(0.0, 0.0, 3.0)];
        assert_eq!(exposed_arcs(&d, 0, &[0, 1]).len(), 1);
        assert!(exposed_arcs(&d, 1, &[0, 1]).is_empty());
    }

    #[test]
    fn arc_inside_disc_matches_sampling() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut yes = 0;
        for _ in 0..20_000 {
            let (qx, qy, rad) = (0.0, 0.0, rng.random_range(0.5..3.0));
            let a0 = rng.random_range(0.0..TAU);
            let span = rng.random_range(0.01..3.1);
            let (cx, cy) = (rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
            let lim = rng.random_range(0.5..5.0);
            let u0 = [a0.cos(), a0.sin()];
            let u1 = [(a0 + span).cos(), (a0 + span).sin()];
            let claim = arc_inside_disc(qx, qy, rad, &u0, &u1, cx, cy, lim);
            let all_in = (0..=400).all(|s| {
                let t = a0 + span * s as f64 / 400.0;
                (rad * t.cos() - cx).hypot(rad * t.sin() - cy) < lim
            });
            if claim {
                yes += 1;
                assert!(all_in, "claimed inside: {a0} {span} ({cx},{cy}) {lim}");
            } else {
                // Sampling may miss a tiny excursion, but a clear miss must be refused.
                let margin_in = (0..=400).all(|s| {
                    let t = a0 + span * s as f64 / 400.0;
                    (rad * t.cos() - cx).hypot(rad * t.sin() - cy) < lim - 1e-3
                });
                assert!(!margin_in, "refused a clear inclusion");
            }
        }
        assert!(yes > 1000, "{yes}");
    }
}

#[cfg(test)]
mod keep_tests {
    use super::*;

    /// Whether some point of the circle of `d` (sampled) lies outside every other disc.
    fn contributes(all: &[Disc], me: usize) -> bool {
        let d = all[me];
        (0..720).any(|s| {
            let t = TAU * s as f64 / 720.0;
            let (x, y) = (d.x + d.r * t.cos(), d.y + d.r * t.sin());
            all.iter()
                .enumerate()
                .all(|(k, e)| k == me || (x - e.x).hypot(y - e.y) >= e.r - 1e-9)
        })
    }

    #[test]
    fn every_contributing_disc_is_kept() {
        let ring: Vec<Disc> = (0..60)
            .map(|k| {
                let a = TAU * k as f64 / 60.0;
                Disc::new(12.0 * a.cos(), 12.0 * a.sin(), 1.5)
            })
            .collect();
        let object: Vec<Disc> = (0..5)
            .map(|k| Disc::new(2.0 * k as f64 - 4.0, 0.3, 1.0))
            .collect();
        let shrink = 0.3;
        let p = BoundaryPruner::new(&ring, 0.7, 0.7, 1_000_000, 1e-9);
        for s in 0..16 {
            let phi = TAU * s as f64 / 16.0;
            let all = crate::slice::cells::collision_discs(&ring, &object, phi, shrink);
            let kept = p.slice_discs(&object, phi, shrink);
            for (k, d) in all.iter().enumerate() {
                if contributes(&all, k) {
                    assert!(
                        kept.iter().any(|e| e.x == d.x && e.y == d.y && e.r == d.r),
                        "phi {phi}: contributing disc {d:?} dropped"
                    );
                }
            }
        }
    }
}

#[cfg(test)]
mod diag {
    use super::*;

    #[test]
    #[ignore]
    fn diagnose_kept_non_contributors() {
        let scene = crate::families::load_scene("paper:R=4").unwrap();
        let obstacles = scene.obstacles.discs.clone();
        let object = scene.object.discs.clone();
        let shrink = 1.4720302298225405;
        let p = BoundaryPruner::new(&obstacles, 5.0 - shrink, 5.0 - shrink, 4_000_000, 1e-9);
        let phi = 0.3;
        let layers = BoundaryPruner::layers(&object, phi, shrink);
        let all = crate::slice::cells::collision_discs(&obstacles, &object, phi, shrink);
        let kept = p.slice_discs(&object, phi, shrink);
        let (mut single, mut union, mut contrib) = (0, 0, 0);
        let mut layer_hist = [0usize; 5];
        for (j, o) in obstacles.iter().enumerate() {
            let ps = &p.pieces[p.first[j] as usize..p.first[j + 1] as usize];
            for (i, &(lx, ly, g)) in layers.iter().enumerate() {
                let (qx, qy, rad) = (o.x - lx, o.y - ly, o.r + g);
                let is_kept = kept.iter().any(|d| d.x == qx && d.y == qy);
                // exact contributor?
                let me = Disc::new(qx, qy, rad);
                let contributes = (0..1440).any(|s| {
                    let t = TAU * s as f64 / 1440.0;
                    let (x, y) = (me.x + rad * t.cos(), me.y + rad * t.sin());
                    all.iter().all(|e| {
                        (e.x == me.x && e.y == me.y) || (x - e.x).hypot(y - e.y) >= e.r - 1e-9
                    })
                });
                if contributes && !is_kept {
                    eprintln!("DROPPED CONTRIBUTOR j={j} i={i} {me:?}");
                }
                if !is_kept {
                    continue;
                }
                if contributes {
                    contrib += 1;
                    continue;
                }
                let all_single = ps.iter().all(|pc| {
                    all.iter().any(|e| {
                        !(e.x == qx && e.y == qy)
                            && arc_inside_disc(qx, qy, rad, &pc.u0, &pc.u1, e.x, e.y, e.r - 1e-9)
                    })
                });
                if all_single {
                    single += 1;
                    layer_hist[i] += 1;
                } else {
                    union += 1;
                }
            }
        }
        eprintln!(
            "kept {} of {}: contributors {contrib}, single-coverable {single} (by layer {layer_hist:?}), union-only {union}",
            kept.len(),
            all.len()
        );
    }
}
