//! Certified penetration of a posed object: how far every object point may move while the
//! object surely stays in collision with the ball model.
//!
//! Object disc `i` (centre `c`, radius `r_i`) collides iff `c` lies in the open union
//! `U_i = union_j B(X_j, r_i + R_j)`. Two certified bounds, both from an R-tree of obstacle
//! centres queried within a radius (never a scan of all pairs):
//! - [`Depth::Pair`] (METHOD.md section 4 literally): `max_j (r_i + R_j - |c - X_j|)`, the
//!   depth in the single deepest disc;
//! - [`Depth::Union`]: the distance from `c` to the complement of `U_i`, computed exactly
//!   inside the search window `|q - c| < S` with `S = r_i + R_max` (reported as `S` when the
//!   boundary is farther). The nearest boundary point lies on some circle `j` either at the
//!   radial point of `c` (when no other disc covers it) or at an uncovered crossing of two
//!   circles; both kinds are enumerated. Candidates are dropped as covered only when inside
//!   another disc by more than the tolerance, and the result is lowered by `1e-7 (r_i + R_max)`
//!   (the error of nearly tangent crossings) plus the tolerance: biased to a smaller radius.
//!   Always at least the pair bound. The union bound is what the original method gets from
//!   polygon penetration depth: it grows with the depth inside a wall, while with small cover
//!   discs the pair bound stays below `r + R` wherever the discs are sparse.
//!
//! The object's penetration is the largest over its discs.

use crate::geometry::{Disc, Pose};
use rstar::primitives::GeomWithData;
use rstar::RTree;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Which certified penetration bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Depth {
    Pair,
    Union,
}

impl Depth {
    pub fn name(&self) -> &'static str {
        match self {
            Depth::Pair => "pair",
            Depth::Union => "union",
        }
    }
}

type Entry = GeomWithData<[f64; 2], u32>;

/// A candidate boundary point: distance from the centre, the point, the discs it lies on.
#[derive(Clone, Copy, Debug)]
struct Cand(f64, [f64; 2], [usize; 2]);

impl PartialEq for Cand {
    fn eq(&self, other: &Self) -> bool {
        self.0.total_cmp(&other.0).is_eq()
    }
}
impl Eq for Cand {}
impl PartialOrd for Cand {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Cand {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// Obstacle discs behind an R-tree, and the object's discs.
pub struct Penetration {
    obstacles: Vec<Disc>,
    tree: RTree<Entry>,
    max_r: f64,
    object: Vec<Disc>,
    depth: Depth,
    tol: f64,
}

impl Penetration {
    pub fn new(obstacles: &[Disc], object: &[Disc], depth: Depth, tol: f64) -> Penetration {
        Penetration {
            tree: RTree::bulk_load(
                obstacles
                    .iter()
                    .enumerate()
                    .map(|(j, d)| GeomWithData::new([d.x, d.y], j as u32))
                    .collect(),
            ),
            max_r: obstacles.iter().map(|d| d.r).fold(0.0, f64::max),
            obstacles: obstacles.to_vec(),
            object: object.to_vec(),
            depth,
            tol,
        }
    }

    /// `None` when the pose is free (no disc pair overlaps); else a certified penetration
    /// `> 0`: every motion moving each object point less than it keeps the object in
    /// collision.
    pub fn at(&self, pose: &Pose) -> Option<f64> {
        let mut best: Option<f64> = None;
        let mut near: Vec<(f64, f64, f64)> = Vec::new();
        for d in &self.object {
            let c = pose.apply(&d.center());
            let window = d.r + self.max_r;
            let reach = match self.depth {
                Depth::Pair => window,
                // Every disc that meets the window B(c, window).
                Depth::Union => 2.0 * window * (1.0 + 1e-9),
            };
            near.clear();
            let mut pair: f64 = f64::NEG_INFINITY;
            for e in self.tree.locate_within_distance([c.x, c.y], reach * reach) {
                let o = &self.obstacles[e.data as usize];
                let rho = o.r + d.r;
                let dist = ((o.x - c.x).powi(2) + (o.y - c.y).powi(2)).sqrt();
                pair = pair.max(rho - dist);
                near.push((o.x, o.y, rho));
            }
            if pair.is_nan() || pair <= 0.0 {
                continue;
            }
            let depth = match self.depth {
                Depth::Pair => pair,
                Depth::Union if pair < window => {
                    union_depth([c.x, c.y], &near, window, self.tol).max(pair)
                }
                Depth::Union => pair,
            };
            best = Some(best.map_or(depth, |b: f64| b.max(depth)));
        }
        best
    }
}

/// Distance from `c` (inside the union) to the complement of the union of open discs
/// `(x, y, rho)`, capped at `window`, biased low (see the module documentation). `discs` must
/// hold every disc that meets the window.
fn union_depth(c: [f64; 2], discs: &[(f64, f64, f64)], window: f64, tol: f64) -> f64 {
    // The depth in the deepest single disc: every candidate closer than that lies inside it.
    let pair = discs
        .iter()
        .map(|&(x, y, r)| r - ((c[0] - x).powi(2) + (c[1] - y).powi(2)).sqrt())
        .fold(0.0, f64::max);
    let floor = pair * (1.0 - 1e-9) - tol;
    // Candidate boundary points between `floor` and the window, nearest first; the first one
    // that no other disc covers is the nearest point of the complement. Only circles that pass
    // within the window of `c` can carry one.
    let near: Vec<usize> = (0..discs.len())
        .filter(|&j| {
            let (x, y, r) = discs[j];
            let l = ((c[0] - x).powi(2) + (c[1] - y).powi(2)).sqrt();
            (l - r).abs() < window
        })
        .collect();
    let mut cands: Vec<Reverse<Cand>> = Vec::with_capacity(4 * near.len());
    let mut push = |q: [f64; 2], skip: [usize; 2]| {
        let d = ((q[0] - c[0]).powi(2) + (q[1] - c[1]).powi(2)).sqrt();
        if d < window && d >= floor {
            cands.push(Reverse(Cand(d, q, skip)));
        }
    };
    for &j in &near {
        let (x, y, r) = discs[j];
        let (dx, dy) = (c[0] - x, c[1] - y);
        let l = (dx * dx + dy * dy).sqrt();
        let u = if l > 1e-12 * r {
            [dx / l, dy / l]
        } else {
            [1.0, 0.0]
        };
        push([x + r * u[0], y + r * u[1]], [j, j]);
    }
    for (a, &j) in near.iter().enumerate() {
        let (xj, yj, rj) = discs[j];
        for &k in &near[a + 1..] {
            let (xk, yk, rk) = discs[k];
            let (dx, dy) = (xk - xj, yk - yj);
            let d2 = dx * dx + dy * dy;
            let d = d2.sqrt();
            if d >= rj + rk || d <= (rj - rk).abs() || d == 0.0 {
                continue;
            }
            let a = (rj * rj - rk * rk + d2) / (2.0 * d);
            let h = (rj * rj - a * a).max(0.0).sqrt();
            let (mx, my) = (xj + a * dx / d, yj + a * dy / d);
            let (px, py) = (-dy / d * h, dx / d * h);
            push([mx + px, my + py], [j, k]);
            push([mx - px, my - py], [j, k]);
        }
    }
    let covered = |q: [f64; 2], skip: [usize; 2]| {
        discs.iter().enumerate().any(|(k, &(x, y, r))| {
            k != skip[0]
                && k != skip[1]
                && ((q[0] - x).powi(2) + (q[1] - y).powi(2)).sqrt() < r - tol
        })
    };
    let mut heap = BinaryHeap::from(cands);
    let mut best = window;
    while let Some(Reverse(Cand(d, q, skip))) = heap.pop() {
        if !covered(q, skip) {
            best = d;
            break;
        }
    }
    let scale = discs.iter().map(|d| d.2).fold(0.0, f64::max);
    (best - 1e-7 * scale - tol).max(0.0)
}

#[cfg(test)]
mod tests {
    //! A mutant of `union_depth` that survives the soundness suite and cannot raise the
    //! collision radius (issue 13): `replace || with && in union_depth` on the pair skip
    //! `d >= rj + rk || d <= |rj - rk| || d == 0`. It stops skipping disjoint and nested pairs;
    //! their "crossing" then has `h = 0` and lies on the centre line at `a = (rj^2 - rk^2 +
    //! d^2) / 2d` from `j`, and `(a - rj) 2d = (d - rj)^2 - rk^2`, `(d - a - rk) 2d = (d - rk)^2 -
    //! rj^2` (and the mirrored forms for nested pairs) show that the point is outside both open
    //! discs. So it is a point of the complement whenever no other disc covers it, and an extra
    //! candidate can only lower the depth.
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Brute force: the largest radius `s` on a fine grid such that every sampled point of the
    /// circle of radius `s` around `c` (and inside) is in the union.
    fn inside(q: [f64; 2], discs: &[(f64, f64, f64)]) -> bool {
        discs
            .iter()
            .any(|&(x, y, r)| ((q[0] - x).powi(2) + (q[1] - y).powi(2)).sqrt() < r)
    }

    #[test]
    fn single_disc_depth_is_the_radial_distance() {
        let d = union_depth([0.5, 0.0], &[(0.0, 0.0, 2.0)], 10.0, 0.0);
        assert!((d - 1.5).abs() < 1e-6, "{d}");
        // Capped by the window.
        let d = union_depth([0.0, 0.0], &[(0.0, 0.0, 20.0)], 3.0, 0.0);
        assert!((d - 3.0).abs() < 1e-5);
    }

    #[test]
    fn union_depth_is_certified_on_random_unions() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let mut deeper = 0;
        for trial in 0..400 {
            let discs: Vec<(f64, f64, f64)> = (0..12)
                .map(|_| {
                    (
                        rng.random::<f64>() * 6.0,
                        rng.random::<f64>() * 6.0,
                        0.8 + rng.random::<f64>() * 1.5,
                    )
                })
                .collect();
            let c = [
                1.0 + rng.random::<f64>() * 4.0,
                1.0 + rng.random::<f64>() * 4.0,
            ];
            if !inside(c, &discs) {
                continue;
            }
            let pair = discs
                .iter()
                .map(|&(x, y, r)| r - ((c[0] - x).powi(2) + (c[1] - y).powi(2)).sqrt())
                .fold(f64::NEG_INFINITY, f64::max);
            let d = union_depth(c, &discs, 3.0, 1e-9);
            assert!(
                d >= pair - 1e-6,
                "trial {trial}: union {d} below pair {pair}"
            );
            if d > pair + 0.1 {
                deeper += 1;
            }
            // Every point closer than d is in the union.
            for s in 1..=20 {
                let rad = d * s as f64 / 20.0;
                for a in 0..180 {
                    let t = a as f64 * std::f64::consts::TAU / 180.0;
                    let q = [c[0] + rad * t.cos(), c[1] + rad * t.sin()];
                    assert!(
                        inside(q, &discs),
                        "trial {trial}: {q:?} at {rad} < {d} is outside"
                    );
                }
            }
        }
        assert!(
            deeper > 30,
            "union depth rarely beats the pair bound ({deeper})"
        );
    }

    #[test]
    fn pose_penetration_matches_the_pair_bound_in_pair_mode() {
        let obst = vec![Disc::new(0.0, 0.0, 1.0), Disc::new(3.0, 0.0, 1.0)];
        let obj = vec![Disc::new(-1.0, 0.0, 0.5), Disc::new(1.0, 0.0, 0.5)];
        let p = Penetration::new(&obst, &obj, Depth::Pair, 0.0);
        // At x = 0.5 the discs sit at -0.5 and 1.5: depths 1.5 - 0.5 = 1.0 and 1.5 - 1.5 = 0.
        let d = p.at(&Pose::new(0.5, 0.0, 0.0)).unwrap();
        assert!((d - 1.0).abs() < 1e-12, "{d}");
        assert!(p.at(&Pose::new(0.0, 10.0, 0.0)).is_none());
        let u = Penetration::new(&obst, &obj, Depth::Union, 0.0);
        assert!(u.at(&Pose::new(0.5, 0.0, 0.0)).unwrap() >= d);
        assert!(u.at(&Pose::new(0.0, 10.0, 0.0)).is_none());
    }
}
