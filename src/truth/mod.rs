//! Certified ground truth (METHOD.md section 6): witness paths, an independent path checker,
//! truth tables and the scoring of method runs against them.
//!
//! - [`planner`]: a seeded RRT-Connect (Kuffner and LaValle, ICRA 2000) in (x, y, theta) whose
//!   edges are certified by clearance; it finds paths between poses and escape paths.
//! - [`checker`]: re-verifies any path for a [`Geometry`] with its own bisection. Written apart
//!   from the planner: nothing counts as a witness unless it passes.
//! - [`table`]: for every probe pair and every probe's escape, what is known and for which
//!   geometry (checked witnesses, designed truth).
//! - [`score`]: soundness violations and completeness of a method's report.
//!
//! The certified segment rule: a configuration `a` whose object is separated from the
//! obstacles by `clr(a)` certifies every configuration reached by a motion that moves each
//! object point less than `clr(a)`. Along the straight segment a -> b (translation linear,
//! rotation along the shorter arc) every point moves at most `|t_a - t_b| + rho |th_a - th_b|`
//! with `rho` the largest distance of an object point from G. That linear bound is additive
//! along the segment (the chord form `2 sin(|dth|/2) rho` is not), so a segment is free when
//! its linear bound `L` satisfies `L < clr(a) + clr(b)`: every point of the segment is then
//! closer than `clr` to one of its ends.
//!
//! **Clearance delta** ([`WitnessOptions::clearance`], the checker's `_at` functions): a path
//! for the object grown by `delta` uses `clr - delta` in place of `clr` everywhere (a pose is
//! free only if its clearance exceeds `delta`, a segment is certified iff
//! `L < (clr(a) - delta) + (clr(b) - delta)`), with the same `rho` and `L`: the grown object's
//! separation is the given object's minus `delta`, and that changes no faster than the given
//! object's points move. A checked path at `delta` keeps clearance above `delta` all along, so
//! it proves that the passage it crosses is wider than `delta`.

pub mod checker;
pub mod planner;
pub mod score;
pub mod table;

pub use checker::{check_path, check_path_at, check_witness, check_witness_at, PathCheck, Target};
pub use planner::{find_escape, find_path, WitnessOptions, WitnessPlanner, WitnessResult};
pub use score::{score, Score};
pub use table::{
    truth_table, EscapeTruth, Fact, KnownPathCheck, PairTruth, SearchStats, TruthOptions,
    TruthSource, TruthStatus, TruthTable,
};

use crate::collision::{BallModel, PolygonModel};
use crate::geometry::Pose;
use crate::scene::Scene;
use serde::{Deserialize, Serialize};

/// The geometry a witness or a fact holds for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Geometry {
    /// The ball model (obstacle discs `scene.obstacles.discs`, object discs).
    Ball,
    /// The real geometry: object polygon (or its discs without one) against obstacle polygons
    /// and explicit obstacle discs.
    Polygons,
}

impl Geometry {
    pub fn name(&self) -> &'static str {
        match self {
            Geometry::Ball => "ball",
            Geometry::Polygons => "polygons",
        }
    }
}

impl std::fmt::Display for Geometry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Geometry {
    type Err = crate::Error;
    fn from_str(s: &str) -> crate::Result<Self> {
        match s.trim() {
            "ball" => Ok(Geometry::Ball),
            "polygons" => Ok(Geometry::Polygons),
            other => Err(crate::Error::Other(format!(
                "geometry `{other}`: expected `ball` or `polygons`"
            ))),
        }
    }
}

/// Clearance of a pose in the motion metric for one geometry: the separation distance of the
/// object from the obstacles (<= 0 in collision or contact).
pub enum ClearanceModel {
    Ball(BallModel),
    Polygons(Box<PolygonModel>),
}

impl ClearanceModel {
    pub fn new(scene: &Scene, geometry: Geometry) -> Self {
        match geometry {
            Geometry::Ball => ClearanceModel::Ball(BallModel::new(scene)),
            Geometry::Polygons => ClearanceModel::Polygons(Box::new(PolygonModel::new(scene))),
        }
    }

    /// Separation distance at `pose` (`+inf` without obstacles, <= 0 without clearance).
    pub fn clearance(&self, pose: &Pose) -> f64 {
        match self {
            ClearanceModel::Ball(m) => m.signed_distance(pose),
            ClearanceModel::Polygons(m) => m.signed_distance(pose),
        }
    }
}

/// The largest distance of any object point from G, for the motion bound: the object's
/// `diam`, which covers its discs and its polygon's vertices (hence the whole polygon).
pub fn motion_rho(scene: &Scene) -> f64 {
    scene.object.diam()
}

/// The region every escape must reach: a pose whose G lies strictly outside this box has its
/// whole object outside the obstacles' bounding box, from where it moves away freely.
pub fn escape_box(scene: &Scene) -> crate::geometry::Bounds {
    escape_box_grown(scene, 0.0)
}

/// [`escape_box`] for the object grown by `delta` (a witness at clearance `delta`): the
/// grown object reaches `delta` farther from G.
pub fn escape_box_grown(scene: &Scene, delta: f64) -> crate::geometry::Bounds {
    scene.obstacles.bounds().grown(scene.object.diam() + delta)
}
