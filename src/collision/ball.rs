//! Ball-model signed distance through an R-tree of obstacle disc centres.

use crate::geometry::{point_triangle_distance2, Disc, Pose, P2};
use crate::scene::Scene;
use rstar::primitives::GeomWithData;
use rstar::{RTree, SelectionFunction, AABB};

type Entry = GeomWithData<[f64; 2], usize>;

/// Selects the entries within `reach` of a triangle. Boxes and points are first tested
/// against the triangle's bounding box grown by the reach (a few comparisons, no rounding
/// beyond the reach's own margin), then by their distance to the triangle.
struct NearTriangle {
    t: [[f64; 2]; 3],
    reach: f64,
    lo: [f64; 2],
    hi: [f64; 2],
}

impl NearTriangle {
    fn new(t: [[f64; 2]; 3], reach: f64) -> Self {
        let lo = [0, 1].map(|k| t[0][k].min(t[1][k]).min(t[2][k]));
        let hi = [0, 1].map(|k| t[0][k].max(t[1][k]).max(t[2][k]));
        NearTriangle { t, reach, lo, hi }
    }

    /// Whether the box `[lo, hi]` comes within `r` of the triangle's bounding box (per axis).
    fn box_near(&self, lo: [f64; 2], hi: [f64; 2], r: f64) -> bool {
        (0..2).all(|k| lo[k] <= self.hi[k] + r && hi[k] >= self.lo[k] - r)
    }
}

impl SelectionFunction<Entry> for NearTriangle {
    fn should_unpack_parent(&self, envelope: &AABB<[f64; 2]>) -> bool {
        let (lo, hi) = (envelope.lower(), envelope.upper());
        let r = self.reach * (1.0 + 1e-9);
        if !self.box_near(lo, hi, r) {
            return false;
        }
        let c = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
        let half = 0.5 * ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2)).sqrt();
        let r = (self.reach + half) * (1.0 + 1e-9);
        point_triangle_distance2(&self.t, c) <= r * r
    }

    fn should_unpack_leaf(&self, leaf: &Entry) -> bool {
        let p = *leaf.geom();
        self.box_near(p, p, self.reach * (1.0 + 1e-9))
            && point_triangle_distance2(&self.t, p) <= self.reach * self.reach
    }
}

/// Obstacle discs indexed by centre, with the object's discs in the object frame.
pub struct BallModel {
    obstacles: Vec<Disc>,
    tree: RTree<Entry>,
    max_obstacle_r: f64,
    object: Vec<Disc>,
}

impl BallModel {
    pub fn new(scene: &Scene) -> Self {
        Self::from_discs(scene.obstacles.discs.clone(), scene.object.discs.clone())
    }

    pub fn from_discs(obstacles: Vec<Disc>, object: Vec<Disc>) -> Self {
        let entries: Vec<Entry> = obstacles
            .iter()
            .enumerate()
            .map(|(i, d)| GeomWithData::new([d.x, d.y], i))
            .collect();
        let max_obstacle_r = obstacles.iter().map(|d| d.r).fold(0.0, f64::max);
        BallModel {
            tree: RTree::bulk_load(entries),
            obstacles,
            max_obstacle_r,
            object,
        }
    }

    pub fn obstacles(&self) -> &[Disc] {
        &self.obstacles
    }

    pub fn object(&self) -> &[Disc] {
        &self.object
    }

    /// Signed distance of one workspace disc (centre `c`, radius `r`) to the obstacles:
    /// `min_j |c - X_j| - r - R_j`; `+inf` without obstacles.
    pub fn disc_signed_distance(&self, c: &P2, r: f64) -> f64 {
        let mut best = f64::INFINITY;
        for e in self.tree.nearest_neighbor_iter(&[c.x, c.y]) {
            let d = self.obstacles[e.data];
            let dc = ((d.x - c.x).powi(2) + (d.y - c.y).powi(2)).sqrt();
            // Every later entry has a centre at least `dc` away.
            if dc - r - self.max_obstacle_r >= best {
                break;
            }
            best = best.min(dc - r - d.r);
        }
        best
    }

    /// Whether some obstacle disc `j` has `|c - X_j| - r - R_j <= a` (`strict`: `< a`), that
    /// is whether [`Self::disc_signed_distance`] is at most (below) `a`, decided exactly as
    /// that comparison would. Only obstacle centres within `a + r + R_max` (with a relative
    /// margin against rounding) can qualify; rstar's non-allocating `locate_within_distance`
    /// visits them, and the search stops at the first that does.
    pub fn disc_reaches(&self, c: &P2, r: f64, a: f64, strict: bool) -> bool {
        let reach = (a + r + self.max_obstacle_r) * (1.0 + 1e-9) + 1e-300;
        if reach < 0.0 {
            // |c - X_j| - r - R_j >= -r - R_max > a for every obstacle.
            return false;
        }
        self.tree
            .locate_within_distance([c.x, c.y], reach * reach)
            .any(|e| {
                let d = self.obstacles[e.data];
                let v = ((d.x - c.x).powi(2) + (d.y - c.y).powi(2)).sqrt() - r - d.r;
                if strict {
                    v < a
                } else {
                    v <= a
                }
            })
    }

    /// Every obstacle disc whose centre lies within `dist` of `c` (and possibly a few more:
    /// the search radius carries a relative margin against rounding). Non-allocating.
    pub fn obstacles_near<'a>(&'a self, c: &P2, dist: f64) -> impl Iterator<Item = &'a Disc> {
        self.obstacle_indices_near(c, dist)
            .map(|k| &self.obstacles[k])
    }

    /// [`Self::obstacles_near`] as indices into [`Self::obstacles`].
    pub fn obstacle_indices_near(&self, c: &P2, dist: f64) -> impl Iterator<Item = usize> + '_ {
        let reach = dist.max(0.0) * (1.0 + 1e-9) + 1e-300;
        self.tree
            .locate_within_distance([c.x, c.y], reach * reach)
            .map(|e| e.data)
    }

    /// Every obstacle disc whose centre lies within `dist` of the closed triangle `t` (and
    /// possibly a few more: the search radius carries a relative margin against rounding).
    /// An R-tree node is opened when the disc around its box's centre that holds the box comes
    /// within `dist` of the triangle, so a long thin triangle visits only the nodes along it.
    pub fn obstacles_near_triangle<'a>(
        &'a self,
        t: &[[f64; 2]; 3],
        dist: f64,
    ) -> impl Iterator<Item = &'a Disc> {
        self.obstacle_indices_near_triangle(t, dist)
            .map(|k| &self.obstacles[k])
    }

    /// Every obstacle disc whose centre lies in the closed box `[lo, hi]`, as indices into
    /// [`Self::obstacles`].
    pub fn obstacle_indices_in_box(
        &self,
        lo: [f64; 2],
        hi: [f64; 2],
    ) -> impl Iterator<Item = usize> + '_ {
        self.tree
            .locate_in_envelope(&AABB::from_corners(lo, hi))
            .map(|e| e.data)
    }

    /// [`Self::obstacles_near_triangle`], as indices into [`Self::obstacles`].
    pub fn obstacle_indices_near_triangle(
        &self,
        t: &[[f64; 2]; 3],
        dist: f64,
    ) -> impl Iterator<Item = usize> + '_ {
        let reach = dist.max(0.0) * (1.0 + 1e-9) + 1e-300;
        self.tree
            .locate_with_selection_function(NearTriangle::new(*t, reach))
            .map(|e| e.data)
    }

    /// The largest obstacle disc radius (0 without obstacles).
    pub fn max_obstacle_radius(&self) -> f64 {
        self.max_obstacle_r
    }

    /// Signed distance of the object at `pose`: positive separation, negative penetration.
    pub fn signed_distance(&self, pose: &Pose) -> f64 {
        self.object
            .iter()
            .map(|d| self.disc_signed_distance(&pose.apply(&d.center()), d.r))
            .fold(f64::INFINITY, f64::min)
    }

    /// Collision means interiors overlap: some pair closer than the sum of radii.
    pub fn in_collision(&self, pose: &Pose) -> bool {
        self.signed_distance(pose) < 0.0
    }

    /// Whether a query pose must answer `collision` before any method locates it
    /// (METHOD.md section 5b): its ball-model clearance is below `tol` (or not a number).
    /// A pose within `tol` of contact gets no certificate: the test leans towards `collision`,
    /// which certifies nothing.
    pub fn query_collides(&self, pose: &Pose, tol: f64) -> bool {
        let d = self.signed_distance(pose);
        d.is_nan() || d < tol
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A seeded uniform [0, 1) sequence (64-bit LCG).
    fn lcg(mut s: u64) -> impl FnMut() -> f64 {
        move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64) / ((1u64 << 53) as f64)
        }
    }

    /// `n` discs with centres in [0, 100]^2 and radii in [0.5, 0.5 + spread).
    fn random_discs(rnd: &mut impl FnMut() -> f64, n: usize, spread: f64) -> Vec<Disc> {
        (0..n)
            .map(|_| Disc::new(rnd() * 100.0, rnd() * 100.0, 0.5 + rnd() * spread))
            .collect()
    }

    fn brute(obst: &[Disc], obj: &[Disc], pose: &Pose) -> f64 {
        let mut best = f64::INFINITY;
        for o in obj {
            let c = pose.apply(&o.center());
            for d in obst {
                best = best.min((c - d.center()).norm() - o.r - d.r);
            }
        }
        best
    }

    #[test]
    fn threshold_queries_decide_like_the_full_query() {
        let mut rnd = lcg(7);
        let obst = random_discs(&mut rnd, 300, 4.0);
        let m = BallModel::from_discs(obst, vec![]);
        let (mut yes, mut no) = (0, 0);
        for k in 0..4000 {
            let c = P2::new(rnd() * 110.0 - 5.0, rnd() * 110.0 - 5.0);
            let r = rnd() * 5.0;
            let full = m.disc_signed_distance(&c, r);
            // Every fourth threshold is the distance itself (ties decide the strictness).
            let a = if k % 4 == 0 { full } else { rnd() * 12.0 - 6.0 };
            assert_eq!(m.disc_reaches(&c, r, a, false), full <= a, "{c:?} {r} {a}");
            assert_eq!(m.disc_reaches(&c, r, a, true), full < a, "{c:?} {r} {a}");
            if full <= a {
                yes += 1;
            } else {
                no += 1;
            }
        }
        assert!(yes > 300 && no > 300, "{yes} {no}");
    }

    #[test]
    fn empty_obstacles_are_infinitely_far() {
        let m = BallModel::from_discs(vec![], vec![Disc::new(0.0, 0.0, 1.0)]);
        assert_eq!(m.signed_distance(&Pose::new(0.0, 0.0, 0.0)), f64::INFINITY);
    }

    #[test]
    fn matches_brute_force_with_unequal_radii() {
        let mut rnd = lcg(99);
        let obst = random_discs(&mut rnd, 200, 6.0);
        let obj = vec![
            Disc::new(-3.0, 0.0, 1.0),
            Disc::new(0.0, 0.0, 1.5),
            Disc::new(3.0, 0.5, 1.0),
        ];
        let m = BallModel::from_discs(obst.clone(), obj.clone());
        for _ in 0..300 {
            let p = Pose::new(rnd() * 110.0 - 5.0, rnd() * 110.0 - 5.0, rnd() * 7.0);
            let a = m.signed_distance(&p);
            let b = brute(&obst, &obj, &p);
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
    }

    /// The triangle query returns exactly the centres within the reach of the triangle
    /// (brute force), up to its relative margin, for thin and fat triangles.
    #[test]
    fn triangle_query_matches_brute_force() {
        let mut rnd = lcg(5);
        let obst = random_discs(&mut rnd, 500, 2.0);
        let m = BallModel::from_discs(obst.clone(), vec![]);
        let mut found = 0;
        for k in 0..300 {
            let a = [rnd() * 100.0, rnd() * 100.0];
            let b = [rnd() * 100.0, rnd() * 100.0];
            // Every third triangle is a sliver along a, b.
            let c = if k % 3 == 0 {
                [0.5 * (a[0] + b[0]) + rnd(), 0.5 * (a[1] + b[1]) + rnd()]
            } else {
                [a[0] + rnd() * 20.0 - 10.0, a[1] + rnd() * 20.0 - 10.0]
            };
            let t = [a, b, c];
            let reach = rnd() * 6.0;
            let got: Vec<[f64; 2]> = m
                .obstacles_near_triangle(&t, reach)
                .map(|d| [d.x, d.y])
                .collect();
            for d in &obst {
                let d2 = point_triangle_distance2(&t, [d.x, d.y]);
                let inside = got.contains(&[d.x, d.y]);
                if d2 <= reach * reach {
                    assert!(inside, "{t:?} {reach}: missed {d:?}");
                    found += 1;
                } else if inside {
                    assert!(d2.sqrt() <= reach * (1.0 + 1e-8) + 1e-300, "{t:?}: {d:?}");
                }
            }
        }
        assert!(found > 300, "{found}");
    }
}
