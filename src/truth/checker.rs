//! The independent path checker: re-verifies every segment of a path by the certified rule
//! of METHOD.md section 6 with its own bisection. It shares nothing with the planner but the
//! clearance functions of [`crate::collision`]; a path counts as a witness only if it passes.
//!
//! A segment a -> b (translation linear, rotation along the shorter arc) is certified when
//! `clr(a) > tol`, `clr(b) > tol` and `|t_a - t_b| + rho |th_a - th_b| < clr(a) + clr(b) - tol`
//! (see the module doc of [`crate::truth`] for why the linear bound); otherwise it is split at
//! its midpoint and both halves are checked, down to a depth and an evaluation budget.
//!
//! The `_at` variants check a path for the object grown by a clearance `delta`: every `clr`
//! above is the clearance minus `delta` (see the module doc of [`crate::truth`]), and an
//! escape must leave the escape box of the grown object.

use super::{escape_box_grown, motion_rho, ClearanceModel, Geometry};
use crate::geometry::{angle_distance, Pose};
use crate::scene::Scene;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// Deepest bisection of one path segment.
const MAX_DEPTH: u32 = 60;
/// Clearance evaluations allowed for one path.
const MAX_EVALUATIONS: usize = 5_000_000;

/// Where a witness path must lead.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Target {
    /// To this pose.
    Pose(Pose),
    /// To infinity: the last pose's G strictly outside [`escape_box`].
    Escape,
}

/// Outcome of checking a path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PathCheck {
    /// Every segment certified (and, for [`check_witness`], the endpoints right).
    pub valid: bool,
    /// Segments of the path checked (consecutive pose pairs).
    pub segments: usize,
    /// Why the path failed, naming the segment or pose.
    pub failure: Option<String>,
    /// Clearance evaluations spent.
    pub evaluations: usize,
}

impl PathCheck {
    fn fail(segments: usize, evaluations: usize, why: String) -> Self {
        PathCheck {
            valid: false,
            segments,
            failure: Some(why),
            evaluations,
        }
    }
}

/// Signed shortest rotation from `a` to `b`, in `(-pi, pi]`.
fn turn(a: f64, b: f64) -> f64 {
    let d = (b - a).rem_euclid(TAU);
    if d > PI {
        d - TAU
    } else {
        d
    }
}

fn finite(p: &Pose) -> bool {
    p.x.is_finite() && p.y.is_finite() && p.theta.is_finite()
}

struct Verifier<'a> {
    model: &'a ClearanceModel,
    rho: f64,
    tol: f64,
    /// The clearance the path must keep (the object grown by it).
    delta: f64,
    evaluations: usize,
}

impl Verifier<'_> {
    /// The grown object's clearance: the model's minus `delta`.
    fn clearance(&mut self, p: &Pose) -> f64 {
        self.evaluations += 1;
        self.model.clearance(p) - self.delta
    }

    /// Checks one segment; `Err` says why it is not certified.
    fn segment(&mut self, a: Pose, ca: f64, b: Pose, cb: f64) -> Result<(), String> {
        let mut stack = vec![(a, ca, b, cb, 0u32)];
        while let Some((a, ca, b, cb, depth)) = stack.pop() {
            if ca <= self.tol {
                return Err(format!(
                    "pose {:?} has clearance {ca} <= tolerance",
                    a.to_array()
                ));
            }
            if cb <= self.tol {
                return Err(format!(
                    "pose {:?} has clearance {cb} <= tolerance",
                    b.to_array()
                ));
            }
            let bound = (a.x - b.x).hypot(a.y - b.y) + self.rho * angle_distance(a.theta, b.theta);
            if bound < ca + cb - self.tol {
                continue;
            }
            if depth >= MAX_DEPTH {
                return Err(format!(
                    "not certified after {MAX_DEPTH} bisections near {:?}",
                    a.to_array()
                ));
            }
            if self.evaluations >= MAX_EVALUATIONS {
                return Err(format!("evaluation budget of {MAX_EVALUATIONS} spent"));
            }
            let m = Pose::new(
                0.5 * (a.x + b.x),
                0.5 * (a.y + b.y),
                a.theta + 0.5 * turn(a.theta, b.theta),
            );
            let cm = self.clearance(&m);
            stack.push((m, cm, b, cb, depth + 1));
            stack.push((a, ca, m, cm, depth + 1));
        }
        Ok(())
    }
}

/// Checks every segment of `path` for `geometry`, building the clearance model.
pub fn check_path(scene: &Scene, path: &[Pose], geometry: Geometry) -> PathCheck {
    check_path_at(scene, path, geometry, 0.0)
}

/// [`check_path`] for the object grown by `clearance` (every pose's clearance must exceed it).
pub fn check_path_at(
    scene: &Scene,
    path: &[Pose],
    geometry: Geometry,
    clearance: f64,
) -> PathCheck {
    let model = ClearanceModel::new(scene, geometry);
    check_path_with_at(scene, &model, path, clearance)
}

/// [`check_path`] with a clearance model built by the caller (for many checks on one scene).
pub fn check_path_with(scene: &Scene, model: &ClearanceModel, path: &[Pose]) -> PathCheck {
    check_path_with_at(scene, model, path, 0.0)
}

/// [`check_path_with`] for the object grown by `clearance` (finite, `>= 0`; anything else
/// fails the check).
pub fn check_path_with_at(
    scene: &Scene,
    model: &ClearanceModel,
    path: &[Pose],
    clearance: f64,
) -> PathCheck {
    if !(clearance.is_finite() && clearance >= 0.0) {
        return PathCheck::fail(
            0,
            0,
            format!("clearance delta {clearance} is not a finite number >= 0"),
        );
    }
    let mut v = Verifier {
        model,
        rho: motion_rho(scene),
        tol: scene.tolerance(),
        delta: clearance,
        evaluations: 0,
    };
    if path.is_empty() {
        return PathCheck::fail(0, 0, "empty path".to_string());
    }
    if let Some(i) = path.iter().position(|p| !finite(p)) {
        return PathCheck::fail(0, 0, format!("pose {i} is not finite: {:?}", path[i]));
    }
    let mut clr: Vec<f64> = Vec::with_capacity(path.len());
    for p in path {
        clr.push(v.clearance(p));
    }
    if path.len() == 1 && clr[0] <= v.tol {
        return PathCheck::fail(0, v.evaluations, format!("pose 0 has clearance {}", clr[0]));
    }
    let segments = path.len() - 1;
    for i in 0..segments {
        if let Err(why) = v.segment(path[i], clr[i], path[i + 1], clr[i + 1]) {
            return PathCheck::fail(segments, v.evaluations, format!("segment {i}: {why}"));
        }
    }
    PathCheck {
        valid: true,
        segments,
        failure: None,
        evaluations: v.evaluations,
    }
}

/// Checks that `path` is a witness from `from` to `target`: the segments `from -> path[0]`
/// and `path[last] -> to` are checked like the others (so endpoints need not repeat exactly),
/// and an escape must end with G strictly outside [`escape_box`].
pub fn check_witness(
    scene: &Scene,
    geometry: Geometry,
    from: &Pose,
    target: &Target,
    path: &[Pose],
) -> PathCheck {
    check_witness_at(scene, geometry, from, target, path, 0.0)
}

/// [`check_witness`] for the object grown by `clearance`: a valid result proves a passage of
/// width above `clearance` from `from` to the target.
pub fn check_witness_at(
    scene: &Scene,
    geometry: Geometry,
    from: &Pose,
    target: &Target,
    path: &[Pose],
    clearance: f64,
) -> PathCheck {
    let model = ClearanceModel::new(scene, geometry);
    check_witness_with_at(scene, &model, from, target, path, clearance)
}

/// [`check_witness`] with a clearance model built by the caller.
pub fn check_witness_with(
    scene: &Scene,
    model: &ClearanceModel,
    from: &Pose,
    target: &Target,
    path: &[Pose],
) -> PathCheck {
    check_witness_with_at(scene, model, from, target, path, 0.0)
}

/// [`check_witness_with`] for the object grown by `clearance`.
pub fn check_witness_with_at(
    scene: &Scene,
    model: &ClearanceModel,
    from: &Pose,
    target: &Target,
    path: &[Pose],
    clearance: f64,
) -> PathCheck {
    let mut full = Vec::with_capacity(path.len() + 2);
    full.push(*from);
    full.extend_from_slice(path);
    if let Target::Pose(to) = target {
        full.push(*to);
    }
    let check = check_path_with_at(scene, model, &full, clearance);
    if !check.valid {
        return check;
    }
    if let Target::Escape = target {
        let last = full[full.len() - 1];
        let outside = escape_box_grown(scene, clearance).grown(scene.tolerance());
        if outside.contains(last.x, last.y) {
            return PathCheck::fail(
                check.segments,
                check.evaluations,
                format!(
                    "escape ends at {:?}, inside the box {:?} (obstacle bounds grown by the object radius)",
                    last.to_array(),
                    outside.to_array()
                ),
            );
        }
    }
    check
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Disc, Polygon};
    use crate::scene::{
        CoverSettings, DesignedTruth, Object, Obstacles, ReferencePoint, SceneSource,
    };

    /// A wall along x = 0 from y = -10 to 10, and a bar object of half length 2.
    fn wall_scene() -> Scene {
        let obstacles = Obstacles::new(vec![Polygon::rect(-0.5, -10.0, 0.5, 10.0)], vec![], 0.25);
        let object = Object::from_input(
            vec![
                Disc::new(-1.5, 0.0, 0.5),
                Disc::new(0.0, 0.0, 0.5),
                Disc::new(1.5, 0.0, 0.5),
            ],
            Some(Polygon::rect(-2.0, -0.5, 2.0, 0.5)),
            None,
            ReferencePoint::Enclosing,
        );
        Scene {
            name: "wall".into(),
            source: SceneSource::File {
                path: "test".into(),
            },
            bounds: crate::geometry::Bounds::new(-20.0, -20.0, 20.0, 20.0),
            obstacles,
            object,
            cover: CoverSettings {
                obstacle_radius: 0.25,
                object_radius: 0.5,
            },
            probes: vec![],
            truth: DesignedTruth::default(),
            warnings: vec![],
            known_paths: vec![],
            queries: vec![],
            designed_widths: vec![],
        }
    }

    #[test]
    fn degenerate_paths() {
        let s = wall_scene();
        assert!(!check_path(&s, &[], Geometry::Polygons).valid);
        let nan = Pose::new(f64::NAN, 0.0, 0.0);
        assert!(!check_path(&s, &[nan], Geometry::Polygons).valid);
        // A single free pose is a valid (empty) path; a colliding one is not.
        assert!(check_path(&s, &[Pose::new(-5.0, 0.0, 0.0)], Geometry::Polygons).valid);
        let c = check_path(&s, &[Pose::new(0.0, 0.0, 0.0)], Geometry::Polygons);
        assert!(!c.valid && c.failure.unwrap().contains("clearance"));
    }

    #[test]
    fn crossing_the_wall_fails_going_around_passes() {
        let s = wall_scene();
        for g in [Geometry::Ball, Geometry::Polygons] {
            let through = [Pose::new(-5.0, 0.0, 0.0), Pose::new(5.0, 0.0, 0.0)];
            let c = check_path(&s, &through, g);
            assert!(!c.valid, "{g}: {c:?}");
            let around = [
                Pose::new(-5.0, 0.0, 0.0),
                Pose::new(-5.0, 14.0, 0.0),
                Pose::new(5.0, 14.0, 0.0),
                Pose::new(5.0, 0.0, 0.0),
            ];
            let c = check_path(&s, &around, g);
            assert!(c.valid, "{g}: {c:?}");
            assert_eq!(c.segments, 3);
        }
    }

    #[test]
    fn rotation_near_wall_depends_on_clearance() {
        let s = wall_scene();
        // G at x = -2.6: the horizontal bar clears the wall by 0.1, and no object point is
        // farther than sqrt(4.25) < 2.1 from G, so turning in place stays free (clearance
        // >= 0.04, which takes many bisections).
        let a = Pose::new(-2.6, 0.0, 0.0);
        let b = Pose::new(-2.6, 0.0, PI / 2.0);
        assert!(check_path(&s, &[a, b], Geometry::Polygons).valid);
        // At x = -1.0 the horizontal bar is in collision.
        let c = Pose::new(-1.0, 0.0, PI / 2.0);
        let d = Pose::new(-1.0, 0.0, 0.0);
        assert!(!check_path(&s, &[c, d], Geometry::Polygons).valid);
        // Shorter arc: turning from 0.1 to 2 pi - 0.1 is a small turn.
        let e = Pose::new(-2.6, 0.0, 0.1);
        let f = Pose::new(-2.6, 0.0, TAU - 0.1);
        assert!(check_path(&s, &[e, f], Geometry::Polygons).valid);
    }

    /// `corridor:kappa=0.5`: the passage is `t + kappa` wide (t = 2.04, the bar's thickness),
    /// so the bar at theta = 0 on the mid-line keeps polygon clearance `kappa / 2 = 0.25`
    /// and ball-model clearance `(t + kappa) / 2 - r = 0.27` (the walls' cover discs lie
    /// inside the walls, 1e-6 R off their edges), and no path keeps more.
    #[test]
    fn clearance_delta_below_the_passage_passes_above_it_fails() {
        let s = crate::families::load_scene("corridor:kappa=0.5").unwrap();
        let from = s.probe("left-a").unwrap().pose;
        let to = s.probe("right-a").unwrap().pose;
        for (g, designed) in [(Geometry::Polygons, 0.25), (Geometry::Ball, 0.27)] {
            let below = designed - 0.03;
            let opts = crate::truth::WitnessOptions::default()
                .with_max_time(20.0)
                .with_clearance(below);
            let w = crate::truth::find_path(&s, &from, &to, g, &opts);
            assert!(w.is_witness(), "{g} at {below}: {w:?}");
            let path = w.poses();
            let target = Target::Pose(to);
            assert!(check_witness_at(&s, g, &from, &target, &path, below).valid);
            // The same path, checked for the object grown past the passage's clearance.
            let c = check_witness_at(&s, g, &from, &target, &path, designed + 0.01);
            assert!(!c.valid, "{g}: {c:?}");
            assert!(check_witness(&s, g, &from, &target, &path).valid);
            for bad in [-0.01, f64::NAN, f64::INFINITY] {
                let c = check_witness_at(&s, g, &from, &target, &path, bad);
                assert!(!c.valid && c.failure.unwrap().contains("delta"), "{bad}");
            }
        }
    }

    #[test]
    fn escape_at_a_delta_must_leave_the_grown_box() {
        let s = wall_scene();
        let from = Pose::new(-2.0, 5.0, PI / 2.0);
        let b = crate::truth::escape_box(&s);
        // Just outside the box of the object as given, inside the box of the grown object.
        let out = [Pose::new(b.xmin - 0.01, 5.0, PI / 2.0)];
        assert!(check_witness_at(&s, Geometry::Ball, &from, &Target::Escape, &out, 0.0).valid);
        let c = check_witness_at(&s, Geometry::Ball, &from, &Target::Escape, &out, 0.05);
        assert!(!c.valid && c.failure.unwrap().contains("inside the box"));
        let far = [Pose::new(b.xmin - 0.06, 5.0, PI / 2.0)];
        assert!(check_witness_at(&s, Geometry::Ball, &from, &Target::Escape, &far, 0.05).valid);
    }

    #[test]
    fn witness_endpoints_and_escape_box() {
        let s = wall_scene();
        let from = Pose::new(-5.0, 0.0, 0.0);
        // The path need not repeat `from`: the joining segment is checked.
        let to = Pose::new(-5.0, 3.0, 0.0);
        assert!(check_witness(&s, Geometry::Polygons, &from, &Target::Pose(to), &[]).valid);
        // Escape: a pose inside the box (the bar upright beside the wall) is not enough.
        let from = Pose::new(-2.0, 5.0, PI / 2.0);
        let c = check_witness(&s, Geometry::Polygons, &from, &Target::Escape, &[]);
        assert!(!c.valid && c.failure.unwrap().contains("inside the box"));
        let b = crate::truth::escape_box(&s);
        assert!(b.contains(from.x, from.y));
        let out = [Pose::new(b.xmin - 0.01, 5.0, PI / 2.0)];
        assert!(check_witness(&s, Geometry::Polygons, &from, &Target::Escape, &out).valid);
        // Ending exactly on the box does not count.
        let on = [Pose::new(b.xmin, 5.0, PI / 2.0)];
        assert!(!check_witness(&s, Geometry::Polygons, &from, &Target::Escape, &on).valid);
    }
}
