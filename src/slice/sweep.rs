//! The rotation band of the volume bounds, by swept boundaries (METHOD.md section 3).
//!
//! Over a sub-interval `V = [psi - h, psi + h]` the collision discs of one object disc `i` all
//! translate together: at `theta = psi + t` they are the discs at `psi` moved by
//! `d_i(t) = Rot(psi) Y_i - Rot(theta) Y_i`. So the union `U_i` of object disc `i`'s collision
//! discs moves rigidly, and a point changes state at `theta` only where some `U_i` swept over
//! it:
//!
//! - a point `q` free at `psi` and in collision at `theta` lies in `(U_i + d_i) minus U_i` for
//!   some `i`, which is covered by the segments `p + s d_i`, `s` in `(0, 1]`, from the points
//!   `p` of the boundary of `U_i` whose outer normal `n` has `n . d_i > 0`; so its area is at
//!   most `integral over the boundary of (n . d_i)^+` (the map `(p, s) -> p + s d_i` has
//!   Jacobian `|n . d_i|`);
//! - a point in collision at `psi` and free at `theta`, charged to one `U_k` that holds it, lies
//!   in `U_k minus (U_k + d_k)`, of area at most `integral of (-n . d_k)^+`.
//!
//! With `u = Rot(psi) Y_i` and `u'` its quarter turn, `n . d_i = (1 - cos t) n . u - sin t n . u'`,
//! so the integral over `V` of `(+-n . d_i)^+` is at most
//! `(1 - cos h) |n . u'| + 2 (h - sin h) |n . u| <= |Y_i| (h^2 / 2 |sin(phi - beta)| + h^3 / 3
//! |cos(phi - beta)|)` at the boundary point of normal angle `phi` (`beta` the angle of `u`).
//! This is a sixth of the band the grown and shrunk discs cost (`2 h * h |Y_i|` per unit of
//! boundary), averaged over the normal's directions.
//!
//! Only the boundary that can matter is integrated: `p` lies on the boundary of `U_i` (no other
//! disc of object disc `i` holds it), within `|d_i| <= h |Y_i|` of the point `q` it sweeps, so
//! within that distance of the component's triangles, and, because `q` is free at `psi` (lower
//! side) or free at `theta` (upper side), outside every disc of another object disc `k`
//! shrunk by `h |Y_i|` (lower) or `h (|Y_i| + |Y_k|)` (upper). Every such test is
//! conservative: a circle point counts as covered only inside a disc shrunk by a further `tol`,
//! and the arcs' integrals carry a relative margin.

use super::volume::{point_near_triangles, Arm, TriangleIndex};
use crate::collision::BallModel;
use crate::geometry::{point_box_distance2, Disc, PointBins, P2};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// One collision disc at `psi`: centre `q`, radius `rho`, of object disc `group`, with the
/// arcs of its circle on the boundary of that object disc's union ([`BoundaryArcs`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct SweptCircle<'a> {
    pub q: [f64; 2],
    pub rho: f64,
    pub group: u32,
    pub arcs: &'a [[f64; 2]],
}

/// Per object disc `i` and obstacle disc `j`, the angular intervals of the circle of
/// `B(X_j, r_i + R_j)` that no other `B(X_k, r_i + R_k)` shrunk by `tol` holds: a superset of
/// the circle's part of the boundary of the union `U_i`. The union of one object disc's
/// collision discs only translates with the orientation, so these do not depend on it;
/// object discs of equal radius share them.
pub struct BoundaryArcs {
    /// Per object disc, its entry of `sets`.
    of_object: Vec<usize>,
    /// Per distinct object radius: `start` (per obstacle, offsets into `arcs`) and `arcs`.
    sets: Vec<(Vec<u32>, Vec<[f64; 2]>)>,
}

impl BoundaryArcs {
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
        let r_max = ball.max_obstacle_radius();
        let (mut iv, mut free) = (Vec::new(), Vec::new());
        let sets = radii
            .iter()
            .map(|&r| {
                let mut start = Vec::with_capacity(obstacles.len() + 1);
                let mut arcs = Vec::new();
                start.push(0);
                for o in obstacles {
                    let (q, rho) = ([o.x, o.y], r + o.r);
                    iv.clear();
                    let mut inside = false;
                    for b in ball.obstacles_near(&P2::new(o.x, o.y), rho + r + r_max) {
                        if std::ptr::eq(b, o) {
                            continue;
                        }
                        if covered(q, rho, [b.x, b.y], r + b.r - tol, &mut iv).is_none() {
                            inside = true;
                            break;
                        }
                    }
                    if !inside {
                        free_arcs(&mut iv, &mut free);
                        arcs.extend_from_slice(&free);
                    }
                    start.push(arcs.len() as u32);
                }
                (start, arcs)
            })
            .collect();
        Self { of_object, sets }
    }

    /// The boundary arcs of object disc `obj`'s collision disc with obstacle `ob`.
    pub fn arcs(&self, obj: usize, ob: usize) -> &[[f64; 2]] {
        let (start, arcs) = &self.sets[self.of_object[obj]];
        &arcs[start[ob] as usize..start[ob + 1] as usize]
    }
}

/// Band areas (area x radians) over one sub-interval: what the lower bound loses and what the
/// upper bound may gain against `|V| area(T minus union at psi)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Band {
    pub loss: f64,
    pub gain: f64,
}

/// Arc pieces longer than this are split before the test against the triangles.
const PIECE: f64 = PI / 8.0;

/// `integral from 0 to x of |sin|`, for any real `x`.
fn abs_sin_integral(x: f64) -> f64 {
    let k = (x / PI).floor();
    2.0 * k + (1.0 - (x - k * PI).cos())
}

/// Angular intervals `[lo, hi]` within `[0, 2 pi]` of circle `(q, rho)` inside the open disc
/// `(c, r)`; `None` when the disc holds the whole circle.
fn covered(q: [f64; 2], rho: f64, c: [f64; 2], r: f64, out: &mut Vec<[f64; 2]>) -> Option<()> {
    let mut full = false;
    covered_by_two(
        q,
        rho,
        c,
        [r, r],
        [out, &mut Vec::new()],
        [&mut full, &mut false],
    );
    if full {
        None
    } else {
        Some(())
    }
}

/// [`covered`] for two radii `r[0] >= r[1]` of the same centre at once, into `out[0]` and
/// `out[1]`; `full[s]` is set when disc `s` holds the whole circle.
fn covered_by_two(
    q: [f64; 2],
    rho: f64,
    c: [f64; 2],
    r: [f64; 2],
    out: [&mut Vec<[f64; 2]>; 2],
    full: [&mut bool; 2],
) {
    if r[0].is_nan() || r[0] <= 0.0 {
        return;
    }
    let (dx, dy) = (c[0] - q[0], c[1] - q[1]);
    let d2 = dx * dx + dy * dy;
    if d2 >= (rho + r[0]) * (rho + r[0]) {
        return;
    }
    let d = d2.sqrt();
    let mut alpha = None;
    for ((&r, out), full) in r.iter().zip(out).zip(full) {
        if *full || r <= 0.0 || d >= rho + r || d <= rho - r {
            // Disjoint, or the disc lies inside the circle: no circle point is covered.
            continue;
        }
        if d + rho <= r {
            *full = true;
            continue;
        }
        let cos_g = ((rho * rho + d * d - r * r) / (2.0 * rho * d)).clamp(-1.0, 1.0);
        // A hair less than the exact half-angle (the radius already carries the margin `tol`).
        let g = cos_g.acos() * (1.0 - 1e-12);
        let a = *alpha.get_or_insert_with(|| dy.atan2(dx));
        let mut lo = a - g;
        if lo < 0.0 {
            lo += TAU;
        }
        let hi = lo + 2.0 * g;
        if hi > TAU {
            out.push([lo, TAU]);
            out.push([0.0, hi - TAU]);
        } else {
            out.push([lo, hi]);
        }
    }
}

/// The complement in `[0, 2 pi]` of the union of `iv` (sorted in place).
fn free_arcs(iv: &mut [[f64; 2]], out: &mut Vec<[f64; 2]>) {
    out.clear();
    iv.sort_unstable_by(|a, b| a[0].total_cmp(&b[0]));
    let mut at = 0.0;
    for s in iv.iter() {
        if s[0] > at {
            out.push([at, s[0]]);
        }
        at = at.max(s[1]);
    }
    if at < TAU {
        out.push([at, TAU]);
    }
}

/// Reused buffers of [`band`].
#[derive(Default)]
pub(super) struct BandScratch {
    near: Vec<[f64; 2]>,
    low: Vec<[f64; 2]>,
    up: Vec<[f64; 2]>,
    arcs: Vec<[f64; 2]>,
}

/// The band of sub-interval half-width `h` for the collision discs `circles` at `psi`
/// (every disc that may reach the component's triangles `tris`; discs left out only make
/// fewer circle points covered).
pub(super) fn band(
    circles: &[SweptCircle],
    groups: &[Arm],
    h: f64,
    tol: f64,
    tris: &TriangleIndex,
    scratch: &mut BandScratch,
) -> Band {
    let mut out = Band::default();
    let rho_max = circles.iter().map(|c| c.rho).fold(0.0, f64::max);
    if circles.is_empty() || rho_max.is_nan() || rho_max <= 0.0 || h.is_nan() || h <= 0.0 {
        return out;
    }
    // Two discs that overlap have centres within `2 rho_max`: binned by cells that wide, the
    // other discs a circle may meet are among those of the box of that reach about it.
    let centres: Vec<[f64; 2]> = circles.iter().map(|c| c.q).collect();
    let bins = PointBins::new(&centres, 2.0 * rho_max);
    let BandScratch {
        near,
        low,
        up,
        arcs,
    } = scratch;
    let (c1, c3) = (0.5 * h * h, h * h * h / 3.0);
    for (a, ca) in circles.iter().enumerate() {
        let ga = groups[ca.group as usize];
        if ga.lever == 0.0 || ca.arcs.is_empty() {
            continue;
        }
        // The pieces of its boundary arcs that come within reach of the triangles: a point
        // `q` swept from `p` lies within `|d| <= h |Y|` of it.
        let reach = h * ga.lever + 2.0 * tol;
        near.clear();
        // The near pieces' bounding box: a disc that misses it covers none of them.
        let mut bb = [[f64::MAX; 2], [f64::MIN; 2]];
        for arc in ca.arcs {
            let pieces = ((arc[1] - arc[0]) / PIECE).ceil().max(1.0) as usize;
            let step = (arc[1] - arc[0]) / pieces as f64;
            for j in 0..pieces {
                let lo = arc[0] + j as f64 * step;
                let hi = if j + 1 == pieces { arc[1] } else { lo + step };
                let mid = 0.5 * (lo + hi);
                let p = [ca.q[0] + ca.rho * mid.cos(), ca.q[1] + ca.rho * mid.sin()];
                // Every point of the piece is within its arc's half-length of `p`.
                let e = 0.5 * ca.rho * (hi - lo) * (1.0 + 1e-9);
                if point_near_triangles(tris, p, e + reach) {
                    for k in 0..2 {
                        bb[0][k] = bb[0][k].min(p[k] - e);
                        bb[1][k] = bb[1][k].max(p[k] + e);
                    }
                    match near.last_mut() {
                        Some(last) if last[1] == lo => last[1] = hi,
                        _ => near.push([lo, hi]),
                    }
                }
            }
        }
        if near.is_empty() {
            continue;
        }
        // The parts of the circle that discs of the other object discs hold (shrunk by the
        // sweep's reach): a point there is not where the sweep starts.
        low.clear();
        up.clear();
        let (mut low_full, mut up_full) = (false, false);
        let r2 = 2.0 * rho_max * (1.0 + 1e-9);
        let (qlo, qhi) = ([ca.q[0] - r2, ca.q[1] - r2], [ca.q[0] + r2, ca.q[1] + r2]);
        for b in bins.in_box(qlo, qhi) {
            let cb = circles[b as usize];
            if b as usize == a || cb.group == ca.group {
                continue;
            }
            let rl = cb.rho - h * ga.lever - tol;
            if point_box_distance2(bb[0], bb[1], cb.q) >= rl * rl {
                continue;
            }
            let lb = groups[cb.group as usize].lever;
            let ru = cb.rho - h * (ga.lever + lb) - tol;
            covered_by_two(
                ca.q,
                ca.rho,
                cb.q,
                [rl, ru],
                [&mut *low, &mut *up],
                [&mut low_full, &mut up_full],
            );
        }
        let beta = ga.rot[1].atan2(ga.rot[0]);
        for (full, other, total) in [
            (low_full, &mut *low, &mut out.loss),
            (up_full, &mut *up, &mut out.gain),
        ] {
            if full {
                continue;
            }
            free_arcs(other, arcs);
            // The free arcs meet the near pieces (both sorted and disjoint).
            let (mut x, mut y, mut sum) = (0, 0, 0.0);
            while x < arcs.len() && y < near.len() {
                let lo = arcs[x][0].max(near[y][0]);
                let hi = arcs[x][1].min(near[y][1]);
                if lo < hi {
                    let s = abs_sin_integral(hi - beta) - abs_sin_integral(lo - beta);
                    let c = abs_sin_integral(hi - beta + FRAC_PI_2)
                        - abs_sin_integral(lo - beta + FRAC_PI_2);
                    // The integrals move by at most the error of `beta` (a few units in the
                    // last place) times the piece's angle: the last term covers it.
                    sum += c1 * s.abs() + c3 * c.abs() + (c1 + c3) * 1e-12 * (hi - lo);
                }
                if arcs[x][1] < near[y][1] {
                    x += 1;
                } else {
                    y += 1;
                }
            }
            *total += ca.rho * ga.lever * sum;
        }
    }
    // Rounding of the arcs' ends and of the integrals: far below this relative margin.
    out.loss *= 1.0 + 1e-9;
    out.gain *= 1.0 + 1e-9;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn abs_sin_integral_matches_quadrature() {
        for x in [-7.3, -3.2, -0.4, 0.0, 0.9, 3.5, 6.2, 12.0] {
            let n = 200_000;
            let dx = x / n as f64;
            let q: f64 = (0..n)
                .map(|i| ((i as f64 + 0.5) * dx).sin().abs() * dx)
                .sum();
            assert!((abs_sin_integral(x) - q).abs() < 1e-8, "{x}");
        }
    }

    #[test]
    fn free_arcs_of_overlapping_and_wrapping_intervals() {
        let mut iv = Vec::new();
        covered([0.0, 0.0], 1.0, [1.0, 0.0], 1.0, &mut iv).unwrap();
        // The unit circle inside the unit disc at (1, 0): angles within pi / 3 of 0.
        assert_eq!(iv.len(), 2);
        let mut arcs = Vec::new();
        free_arcs(&mut iv, &mut arcs);
        assert_eq!(arcs.len(), 1);
        assert!((arcs[0][0] - PI / 3.0).abs() < 1e-9 && (arcs[0][1] - 5.0 * PI / 3.0).abs() < 1e-9);
        let mut iv = Vec::new();
        assert!(covered([0.0, 0.0], 1.0, [0.1, 0.0], 2.0, &mut iv).is_none());
        covered([0.0, 0.0], 1.0, [0.1, 0.0], 0.5, &mut iv).unwrap();
        covered([0.0, 0.0], 1.0, [5.0, 0.0], 0.5, &mut iv).unwrap();
        assert!(iv.is_empty());
    }
}
