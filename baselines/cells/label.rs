//! Certified cell labels (METHOD.md section 5).
//!
//! A cell with centre `c` and half-extents `(hx, hy, htheta)` holds configurations within
//! motion `D = sqrt(hx^2 + hy^2) + 2 sin(htheta / 2) rho` of `c` (METHOD.md section 1; the
//! chord is monotone because `htheta <= pi`). With `s` the ball model's signed distance at `c`:
//!
//! - FULL iff `-s > D_ball + tol`: the deepest disc pair keeps overlapping over the whole
//!   closed cell, and over every configuration within motion `tol` of it. FULL is always decided
//!   with the ball model, whose collisions are real collisions.
//! - FREE iff the separation of the chosen geometry exceeds `D + tol`: `s` for the ball model
//!   (`rho` = largest distance of a disc centre from G, the radii being in `s`); the polygon
//!   separation for the polygons (`rho` = the object's `diam`, every object point's distance
//!   from G). The polygon separation is never larger than the ball separation (the balls lie
//!   inside the polygons), so the polygon query runs only when the ball test passes.
//! - MIXED otherwise.
//!
//! Both certificates are biased against being granted by `tol`.
//!
//! With `grow = delta` the object is offset by delta: the ball model's object discs are
//! `r_i + delta` (so `s` is the grown ball model's), and the polygon separation loses delta
//! before the FREE test. The motion bounds keep the given object's `rho` and `diam`: the
//! separation of the offset object is the given object's separation minus delta, and the
//! latter changes by no more than the given object's points move.
//!
//! The ball-model distance is a *bounded* query ([`BoundedBallQuery`]) on an R-tree of the
//! same obstacle discs as [`BallModel`]: only `|s| <= cutoff` needs the exact value, so each
//! object disc asks for the obstacle centres within `cutoff + r_i + R_max` (rstar's
//! `locate_within_distance`, which does not allocate), and the query stops at the first disc
//! pair deep enough for FULL. `BallModel::signed_distance`'s unbounded nearest-neighbour
//! iterator spent 75 % of the labelling time in heap management on `paper:R=4`.

use super::subdivide::{Frame, IBox, Label};
use crate::collision::{BallModel, PolygonModel};
use crate::geometry::{Disc, Pose};
use rstar::primitives::GeomWithData;
use rstar::RTree;

/// What a bounded query learns about the signed distance `s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bounded {
    /// `s` exactly (returned when `s <= cutoff`, or early when `s < -cutoff`: then the value is
    /// an upper bound of `s` that is already below `-cutoff`).
    AtMost(f64),
    /// `s > cutoff`.
    Above,
}

/// Ball-model signed distance up to a cutoff, through an R-tree of obstacle disc centres.
pub struct BoundedBallQuery {
    obstacles: Vec<Disc>,
    tree: RTree<GeomWithData<[f64; 2], u32>>,
    max_obstacle_r: f64,
    object: Vec<Disc>,
}

impl BoundedBallQuery {
    /// Indexes the discs of a ball model.
    pub fn new(model: &BallModel) -> Self {
        let obstacles = model.obstacles().to_vec();
        let tree = RTree::bulk_load(
            obstacles
                .iter()
                .enumerate()
                .map(|(i, d)| GeomWithData::new([d.x, d.y], i as u32))
                .collect(),
        );
        BoundedBallQuery {
            max_obstacle_r: obstacles.iter().map(|d| d.r).fold(0.0, f64::max),
            obstacles,
            tree,
            object: model.object().to_vec(),
        }
    }

    /// The signed distance `s = min_(i,j) |t + Rot(theta) Y_i - X_j| - r_i - R_j` at `pose`
    /// when `s <= cutoff` (`cutoff >= 0`), else `Above`. Stops early once `s < -cutoff`.
    #[inline]
    pub fn query(&self, pose: &Pose, cutoff: f64) -> Bounded {
        let (sn, cs) = pose.theta.sin_cos();
        let mut best = f64::INFINITY;
        for o in &self.object {
            let cx = cs * o.x - sn * o.y + pose.x;
            let cy = sn * o.x + cs * o.y + pose.y;
            // Every pair within the cutoff has its centres closer than this (with a relative
            // margin so that a pair exactly at the cutoff is not missed by rounding).
            let reach = (cutoff + o.r + self.max_obstacle_r) * (1.0 + 1e-9) + 1e-300;
            for e in self.tree.locate_within_distance([cx, cy], reach * reach) {
                let d = &self.obstacles[e.data as usize];
                let dc = ((d.x - cx) * (d.x - cx) + (d.y - cy) * (d.y - cy)).sqrt();
                best = best.min(dc - o.r - d.r);
            }
            if best < -cutoff {
                return Bounded::AtMost(best);
            }
        }
        if best <= cutoff {
            Bounded::AtMost(best)
        } else {
            Bounded::Above
        }
    }
}

/// Labels cells with one bounded ball-model query (and, for the polygon geometry, one polygon
/// query on cells the ball model finds free).
pub struct Labeller {
    pub ball: BoundedBallQuery,
    /// Largest distance of an object disc centre from G.
    pub rho_ball: f64,
    /// The real geometry when FREE is decided on polygons.
    pub polygons: Option<PolygonModel>,
    /// Largest distance of any object point from G (for the polygon FREE test).
    pub diam: f64,
    pub tol: f64,
    /// The object is grown by this much: the polygon separation loses it before the FREE
    /// test (the ball model's discs are grown already).
    pub grow: f64,
}

impl Labeller {
    /// `rho` of the FREE test.
    pub fn rho_free(&self) -> f64 {
        if self.polygons.is_some() {
            self.diam
        } else {
            self.rho_ball
        }
    }

    /// The certified label of box `b`.
    #[inline]
    pub fn label(&self, frame: &Frame, b: &IBox) -> Label {
        let (c, h) = frame.centre_and_half(b);
        let hxy = (h[0] * h[0] + h[1] * h[1]).sqrt();
        let chord = 2.0 * (0.5 * h[2]).sin();
        let d_ball = hxy + chord * self.rho_ball;
        let d_free = match self.polygons {
            None => d_ball,
            Some(_) => hxy + chord * self.diam,
        };
        // d_free >= d_ball: the cutoff covers both tests.
        match self.ball.query(&c, d_free + self.tol) {
            Bounded::AtMost(s) if -s > d_ball + self.tol => Label::Full,
            Bounded::AtMost(_) => Label::Mixed,
            Bounded::Above => match &self.polygons {
                None => Label::Free,
                Some(p) if p.signed_distance(&c) - self.grow > d_free + self.tol => Label::Free,
                Some(_) => Label::Mixed,
            },
        }
    }
}
