//! Witness planner: a seeded RRT-Connect (Kuffner and LaValle, "RRT-Connect: An efficient
//! approach to single-query path planning", ICRA 2000) in (x, y, theta), theta periodic, whose
//! edges are certified by clearance (METHOD.md section 6), and a goal-biased RRT for escapes.
//!
//! Steps adapt to clearance: from a node with clearance `c` the tree reaches out by about
//! `2c` (a segment between two poses of clearance `c` is certified up to length `2c`), never
//! less than a minimum step and never more than `step`. A greedy straight-line attempt runs
//! before any sampling. Every path found is handed to the independent
//! [`checker`](super::checker); [`WitnessResult::checked`] is its verdict.
//!
//! With [`WitnessOptions::clearance`] = delta the search is for the object grown by delta:
//! every clearance it uses is the model's minus delta, escapes leave the grown object's
//! escape box, and the checker checks at the same delta.

use super::checker::{check_witness_with_at, Target};
use super::{escape_box_grown, motion_rho, ClearanceModel, Geometry};
use crate::geometry::{angle_distance, wrap_angle, Bounds, Pose};
use crate::scene::Scene;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rstar::primitives::GeomWithData;
use rstar::RTree;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};
use std::time::Instant;

/// Options of the witness planner.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WitnessOptions {
    /// Seed of every random choice (default 1).
    pub seed: u64,
    /// Planner iterations (samples) before giving up (default 100000).
    pub max_iterations: usize,
    /// Wall time in seconds before giving up (default 3.0).
    pub max_time: f64,
    /// Largest step of the tree in the motion metric; `None`: twice the object radius.
    pub step: Option<f64>,
    /// Share of samples aimed at the goal (default 0.2).
    pub goal_bias: f64,
    /// Deepest bisection when certifying one tree edge (default 8).
    pub max_depth: u32,
    /// Shorten the found path by certified shortcuts (default true).
    pub shortcut: bool,
    /// Share of random samples that keep some coordinates of their nearest node, split evenly
    /// between pure rotations, pure translations and moves along x or y only, so that the tree
    /// also grows by simple motions: an aligned object then slides through a passage, and an
    /// object at a spot where it can turn turns in place (default 0.6).
    pub coordinate_moves: f64,
    /// The clearance delta the path must keep: the object grown by delta (every pose free
    /// only if its clearance exceeds delta; the checker checks at the same delta). A checked
    /// path at delta proves the passage it takes wider than delta. Finite, `>= 0` (default 0).
    #[serde(default)]
    pub clearance: f64,
}

impl Default for WitnessOptions {
    fn default() -> Self {
        WitnessOptions {
            seed: 1,
            max_iterations: 100_000,
            max_time: 3.0,
            step: None,
            goal_bias: 0.2,
            max_depth: 8,
            shortcut: true,
            coordinate_moves: 0.6,
            clearance: 0.0,
        }
    }
}

impl WitnessOptions {
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    pub fn with_max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = n;
        self
    }
    pub fn with_max_time(mut self, seconds: f64) -> Self {
        self.max_time = seconds;
        self
    }
    pub fn with_step(mut self, step: f64) -> Self {
        self.step = Some(step);
        self
    }
    pub fn with_clearance(mut self, delta: f64) -> Self {
        self.clearance = delta;
        self
    }
}

/// A witness search result (the CLI's `witness --json` output).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WitnessResult {
    /// The planner found a path.
    pub found: bool,
    /// The independent checker certified it (only then is it a witness).
    pub checked: bool,
    /// The path as `[x, y, theta]`, from the start to the goal (or out of the escape box).
    pub path: Vec<[f64; 3]>,
    pub geometry: Geometry,
    /// Planner iterations spent.
    pub iterations: usize,
    /// Wall time of search and check, in milliseconds.
    pub time_ms: f64,
    /// Why no witness: start or goal without clearance, budget spent, or the checker's reason.
    pub failure: Option<String>,
}

impl WitnessResult {
    /// The path as poses.
    pub fn poses(&self) -> Vec<Pose> {
        self.path
            .iter()
            .map(|p| Pose::new(p[0], p[1], p[2]))
            .collect()
    }
    /// Found and checked.
    pub fn is_witness(&self) -> bool {
        self.found && self.checked
    }
}

/// Finds and checks a path from `from` to `to` for `geometry`.
pub fn find_path(
    scene: &Scene,
    from: &Pose,
    to: &Pose,
    geometry: Geometry,
    options: &WitnessOptions,
) -> WitnessResult {
    WitnessPlanner::new(scene, geometry).path(from, to, options)
}

/// Finds and checks an escape path from `from` for `geometry`.
pub fn find_escape(
    scene: &Scene,
    from: &Pose,
    geometry: Geometry,
    options: &WitnessOptions,
) -> WitnessResult {
    WitnessPlanner::new(scene, geometry).escape(from, options)
}

/// A planner bound to one scene and geometry (reuses the clearance model across queries).
pub struct WitnessPlanner<'a> {
    scene: &'a Scene,
    model: ClearanceModel,
    geometry: Geometry,
}

impl<'a> WitnessPlanner<'a> {
    pub fn new(scene: &'a Scene, geometry: Geometry) -> Self {
        WitnessPlanner {
            scene,
            model: ClearanceModel::new(scene, geometry),
            geometry,
        }
    }

    pub fn geometry(&self) -> Geometry {
        self.geometry
    }

    /// Clearance of a pose for this planner's geometry.
    pub fn clearance(&self, pose: &Pose) -> f64 {
        self.model.clearance(pose)
    }

    /// Finds and checks a path from `from` to `to`.
    pub fn path(&self, from: &Pose, to: &Pose, options: &WitnessOptions) -> WitnessResult {
        let t0 = Instant::now();
        let mut search = Search::new(self, options);
        let outcome = match bad_clearance(options) {
            Some(why) => Err(why),
            None => search.connect_poses(from, to),
        };
        self.finish(t0, search, outcome, from, &Target::Pose(*to))
    }

    /// Finds and checks an escape path from `from`.
    pub fn escape(&self, from: &Pose, options: &WitnessOptions) -> WitnessResult {
        let t0 = Instant::now();
        let mut search = Search::new(self, options);
        let outcome = match bad_clearance(options) {
            Some(why) => Err(why),
            None => search.escape(from),
        };
        self.finish(t0, search, outcome, from, &Target::Escape)
    }

    fn finish(
        &self,
        t0: Instant,
        search: Search<'_>,
        outcome: Result<Vec<Pose>, String>,
        from: &Pose,
        target: &Target,
    ) -> WitnessResult {
        let iterations = search.iterations;
        let (found, checked, path, failure) = match outcome {
            Ok(mut path) => {
                if search.options.shortcut {
                    path = search.shortcut(path);
                }
                let check = check_witness_with_at(
                    self.scene,
                    &self.model,
                    from,
                    target,
                    &path,
                    search.options.clearance,
                );
                let failure = check
                    .failure
                    .map(|f| format!("checker rejected the path: {f}"));
                (true, check.valid, path, failure)
            }
            Err(why) => (false, false, vec![], Some(why)),
        };
        WitnessResult {
            found,
            checked,
            path: path.iter().map(|p| p.to_array()).collect(),
            geometry: self.geometry,
            iterations,
            time_ms: t0.elapsed().as_secs_f64() * 1e3,
            failure,
        }
    }
}

/// Why `options.clearance` cannot be searched for (not finite, or negative).
fn bad_clearance(options: &WitnessOptions) -> Option<String> {
    let d = options.clearance;
    (!(d.is_finite() && d >= 0.0))
        .then(|| format!("clearance delta {d} is not a finite number >= 0"))
}

#[derive(Clone, Copy)]
struct Node {
    pose: Pose,
    clr: f64,
    parent: usize,
}

const ROOT: usize = usize::MAX;
/// Most steps of one simple move.
const SLIDE_STEPS: usize = 40;

type Lifted = GeomWithData<[f64; 3], usize>;

/// One search tree with a lifted R-tree `(x, y, rho theta)` for nearest neighbours.
struct Tree {
    nodes: Vec<Node>,
    index: RTree<Lifted>,
}

impl Tree {
    fn new(root: Pose, clr: f64, rho: f64) -> Self {
        let mut t = Tree {
            nodes: vec![],
            index: RTree::new(),
        };
        t.add(root, clr, ROOT, rho);
        t
    }

    fn add(&mut self, pose: Pose, clr: f64, parent: usize, rho: f64) -> usize {
        let id = self.nodes.len();
        let th = wrap_angle(pose.theta);
        self.nodes.push(Node {
            pose: Pose::new(pose.x, pose.y, th),
            clr,
            parent,
        });
        self.index
            .insert(GeomWithData::new([pose.x, pose.y, rho * th], id));
        id
    }

    /// Node closest to `q` in the lifted metric, theta wrapping.
    fn nearest(&self, q: &Pose, rho: f64) -> usize {
        let th = wrap_angle(q.theta);
        let shifted = if th < PI { th + TAU } else { th - TAU };
        let mut best = (f64::INFINITY, 0);
        for t in [th, shifted] {
            let p = [q.x, q.y, rho * t];
            if let Some(e) = self.index.nearest_neighbor(&p) {
                let g = e.geom();
                let d = (g[0] - p[0]).powi(2) + (g[1] - p[1]).powi(2) + (g[2] - p[2]).powi(2);
                if d < best.0 {
                    best = (d, e.data);
                }
            }
        }
        best.1
    }

    /// Poses from the root to node `id`.
    fn path_to(&self, mut id: usize) -> Vec<Pose> {
        let mut out = vec![];
        while id != ROOT {
            out.push(self.nodes[id].pose);
            id = self.nodes[id].parent;
        }
        out.reverse();
        out
    }
}

/// Orientations at which the object's main direction (its polygon's longest edge, else the
/// line through its two farthest disc centres) is parallel to one of the four dominant edge
/// directions of the obstacle polygons (edge length histogram over 1-degree bins, modulo pi).
fn aligned_orientations(scene: &Scene) -> Vec<f64> {
    let main = match &scene.object.polygon {
        Some(p) => p
            .edges()
            .max_by(|a, b| (a.1 - a.0).norm().total_cmp(&(b.1 - b.0).norm()))
            .map(|(a, b)| (b.y - a.y).atan2(b.x - a.x)),
        None => {
            let d = &scene.object.discs;
            let mut best: Option<(f64, f64)> = None;
            for i in 0..d.len() {
                for j in (i + 1)..d.len() {
                    let (dx, dy) = (d[j].x - d[i].x, d[j].y - d[i].y);
                    let l = dx.hypot(dy);
                    if l > 0.0 && best.is_none_or(|b| l > b.0) {
                        best = Some((l, dy.atan2(dx)));
                    }
                }
            }
            best.map(|b| b.1)
        }
    };
    let Some(main) = main else {
        return vec![];
    };
    const BINS: usize = 180;
    let mut hist = [0.0f64; BINS];
    for p in &scene.obstacles.polygons {
        for (a, b) in p.edges() {
            let ang = (b.y - a.y).atan2(b.x - a.x).rem_euclid(PI);
            hist[((ang / PI * BINS as f64) as usize).min(BINS - 1)] += (b - a).norm();
        }
    }
    let mut bins: Vec<usize> = (0..BINS).filter(|&k| hist[k] > 0.0).collect();
    bins.sort_by(|&a, &b| hist[b].total_cmp(&hist[a]));
    bins.truncate(4);
    let mut out = Vec::new();
    for k in bins {
        let dir = (k as f64 + 0.5) * PI / BINS as f64;
        for turn in [0.0, PI] {
            out.push(wrap_angle(dir - main + turn));
        }
    }
    out
}

/// Signed shortest rotation from `a` to `b`.
fn turn(a: f64, b: f64) -> f64 {
    let d = (b - a).rem_euclid(TAU);
    if d > PI {
        d - TAU
    } else {
        d
    }
}

fn lerp(a: &Pose, b: &Pose, u: f64) -> Pose {
    Pose::new(
        a.x + u * (b.x - a.x),
        a.y + u * (b.y - a.y),
        a.theta + u * turn(a.theta, b.theta),
    )
}

enum Extend {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

struct Search<'a> {
    planner: &'a WitnessPlanner<'a>,
    options: &'a WitnessOptions,
    rng: ChaCha8Rng,
    rho: f64,
    tol: f64,
    max_step: f64,
    min_step: f64,
    /// The clearance delta: every clearance the search uses is the model's minus it.
    delta: f64,
    sample_box: Bounds,
    exit_box: Bounds,
    /// Orientations that align the object's main direction with a dominant obstacle edge
    /// direction (targets of some rotation moves).
    aligned: Vec<f64>,
    iterations: usize,
    start: Instant,
}

impl<'a> Search<'a> {
    fn new(planner: &'a WitnessPlanner<'a>, options: &'a WitnessOptions) -> Self {
        let scene = planner.scene;
        let radius = scene.object.diam().max(scene.tolerance());
        // A bad delta is refused before the search runs; 0 keeps `Search::new` total.
        let delta = if bad_clearance(options).is_none() {
            options.clearance
        } else {
            0.0
        };
        let exit_box = escape_box_grown(scene, delta);
        let mut sample_box = scene.bounds;
        if !exit_box.is_empty() {
            sample_box.include_point(&crate::geometry::P2::new(exit_box.xmin, exit_box.ymin));
            sample_box.include_point(&crate::geometry::P2::new(exit_box.xmax, exit_box.ymax));
        }
        let sample_box = sample_box.grown(0.5 * radius);
        let min_r = scene.object.min_radius();
        let min_r = if min_r.is_finite() { min_r } else { radius };
        Search {
            planner,
            options,
            rng: ChaCha8Rng::seed_from_u64(options.seed),
            rho: motion_rho(scene),
            tol: scene.tolerance(),
            max_step: options.step.unwrap_or(2.0 * radius).max(scene.tolerance()),
            min_step: 0.05 * min_r,
            delta,
            sample_box,
            exit_box,
            aligned: aligned_orientations(scene),
            iterations: 0,
            start: Instant::now(),
        }
    }

    /// The grown object's clearance.
    fn clearance(&self, p: &Pose) -> f64 {
        self.planner.model.clearance(p) - self.delta
    }

    fn out_of_time(&self) -> bool {
        self.start.elapsed().as_secs_f64() > self.options.max_time
    }

    fn metric(&self, a: &Pose, b: &Pose) -> f64 {
        (a.x - b.x).hypot(a.y - b.y) + self.rho * angle_distance(a.theta, b.theta)
    }

    /// Certifies segment a -> b by bisection up to `max_depth`.
    fn certify(&self, a: &Pose, ca: f64, b: &Pose, cb: f64, depth: u32) -> bool {
        if ca <= self.tol || cb <= self.tol {
            return false;
        }
        let l = self.metric(a, b);
        if l < ca + cb - self.tol {
            return true;
        }
        // Give up early on segments far too long for the clearance at hand.
        if depth == 0 || l > 2.0 * ca.max(cb) * f64::from(1u32 << depth.min(30)) {
            return false;
        }
        let m = Pose::new(
            0.5 * (a.x + b.x),
            0.5 * (a.y + b.y),
            a.theta + 0.5 * turn(a.theta, b.theta),
        );
        let cm = self.clearance(&m);
        self.certify(a, ca, &m, cm, depth - 1) && self.certify(&m, cm, b, cb, depth - 1)
    }

    fn sample(&mut self) -> Pose {
        let b = self.sample_box;
        Pose::new(
            self.rng.random_range(b.xmin..=b.xmax),
            self.rng.random_range(b.ymin..=b.ymax),
            self.rng.random_range(0.0..TAU),
        )
    }

    /// A random sample and its nearest node; with probability `coordinate_moves` the sample
    /// keeps some of the node's coordinates (see [`WitnessOptions::coordinate_moves`]).
    fn sample_near(&mut self, tree: &Tree) -> (Pose, usize, bool) {
        let mut q = self.sample();
        let mut near = tree.nearest(&q, self.rho);
        let p = self.options.coordinate_moves.clamp(0.0, 1.0);
        let u: f64 = self.rng.random();
        let simple = u < p;
        if simple {
            // Half of the simple moves start at a uniformly chosen node (no Voronoi bias).
            if self.rng.random_bool(0.5) {
                near = self.rng.random_range(0..tree.nodes.len());
            }
            let n = tree.nodes[near].pose;
            match ((u / p) * 4.0) as usize {
                0 => {
                    q.x = n.x;
                    q.y = n.y;
                    if !self.aligned.is_empty() && self.rng.random_bool(0.5) {
                        q.theta = self.aligned[self.rng.random_range(0..self.aligned.len())];
                    }
                }
                1 => q.theta = n.theta,
                2 => {
                    q.theta = n.theta;
                    q.y = n.y;
                }
                _ => {
                    q.theta = n.theta;
                    q.x = n.x;
                }
            }
        }
        (q, near, simple)
    }

    /// Grows `tree` from node `from` towards `q`: one step for a free sample, as far as it
    /// goes for a simple move. Returns the last node added.
    fn grow(&mut self, tree: &mut Tree, from: usize, q: &Pose, simple: bool) -> Option<usize> {
        let mut at = from;
        let mut last = None;
        for _ in 0..SLIDE_STEPS {
            match self.extend(tree, at, q) {
                Extend::Trapped => return last,
                Extend::Reached(id) => return Some(id),
                Extend::Advanced(id) => {
                    if !simple || self.out_of_time() {
                        return Some(id);
                    }
                    at = id;
                    last = Some(id);
                }
            }
        }
        last
    }

    /// One step of `tree` from node `from` towards `q` (reaching `q` exactly when close).
    fn extend(&mut self, tree: &mut Tree, from: usize, q: &Pose) -> Extend {
        let n = tree.nodes[from];
        let dist = self.metric(&n.pose, q);
        let reach = (1.9 * n.clr).clamp(self.min_step, self.max_step);
        let mut s = reach.min(dist);
        for _ in 0..2 {
            let reached = s >= dist;
            let cand = if reached {
                *q
            } else {
                lerp(&n.pose, q, s / dist)
            };
            let cc = self.clearance(&cand);
            if cc > self.tol && self.certify(&n.pose, n.clr, &cand, cc, self.options.max_depth) {
                let id = tree.add(cand, cc, from, self.rho);
                return if reached {
                    Extend::Reached(id)
                } else {
                    Extend::Advanced(id)
                };
            }
            s *= 0.25;
            if s < self.min_step * 0.25 {
                break;
            }
        }
        Extend::Trapped
    }

    /// Extends `tree` towards `q` until it reaches it or gets stuck; returns the node at `q`.
    fn connect(&mut self, tree: &mut Tree, q: &Pose) -> Option<usize> {
        let mut at = tree.nearest(q, self.rho);
        loop {
            if self.out_of_time() {
                return None;
            }
            match self.extend(tree, at, q) {
                Extend::Trapped => return None,
                Extend::Advanced(id) => at = id,
                Extend::Reached(id) => return Some(id),
            }
        }
    }

    fn connect_poses(&mut self, from: &Pose, to: &Pose) -> Result<Vec<Pose>, String> {
        let (cf, ct) = (self.clearance(from), self.clearance(to));
        if cf <= self.tol {
            return Err(format!(
                "start {:?} has no clearance ({cf})",
                from.to_array()
            ));
        }
        if ct <= self.tol {
            return Err(format!("goal {:?} has no clearance ({ct})", to.to_array()));
        }
        let mut ta = Tree::new(*from, cf, self.rho);
        let mut tb = Tree::new(*to, ct, self.rho);
        // Greedy straight line first.
        if let Some(id) = self.connect(&mut ta, to) {
            return Ok(ta.path_to(id));
        }
        let mut a_is_start = true;
        while self.iterations < self.options.max_iterations && !self.out_of_time() {
            self.iterations += 1;
            let (q, near, simple) = if self.rng.random_bool(self.options.goal_bias.clamp(0.0, 1.0))
            {
                let q = tb.nodes[self.rng.random_range(0..tb.nodes.len())].pose;
                (q, ta.nearest(&q, self.rho), false)
            } else {
                self.sample_near(&ta)
            };
            let new = self.grow(&mut ta, near, &q, simple);
            if let Some(new) = new {
                let target = ta.nodes[new].pose;
                if let Some(meet) = self.connect(&mut tb, &target) {
                    let mut pa = ta.path_to(new);
                    let mut pb = tb.path_to(meet);
                    pb.pop(); // the meeting pose is the last of `pa` already
                    pb.reverse();
                    pa.extend(pb);
                    if !a_is_start {
                        pa.reverse();
                    }
                    return Ok(pa);
                }
            }
            std::mem::swap(&mut ta, &mut tb);
            a_is_start = !a_is_start;
        }
        Err(format!(
            "not found within {} iterations / {:.3} s",
            self.iterations, self.options.max_time
        ))
    }

    /// A pose just outside the exit box, straight beyond its side nearest to `p`.
    fn exit_target(&self, p: &Pose) -> Pose {
        let b = self.exit_box.grown(0.25 * self.scale_step());
        let d = [p.x - b.xmin, b.xmax - p.x, p.y - b.ymin, b.ymax - p.y];
        let side = (0..4).fold(0, |k, i| if d[i] < d[k] { i } else { k });
        let (x, y) = (p.x.clamp(b.xmin, b.xmax), p.y.clamp(b.ymin, b.ymax));
        let (x, y) = match side {
            0 => (b.xmin, y),
            1 => (b.xmax, y),
            2 => (x, b.ymin),
            _ => (x, b.ymax),
        };
        Pose::new(x, y, p.theta)
    }

    fn scale_step(&self) -> f64 {
        self.planner.scene.object.diam().max(self.tol)
    }

    fn escaped(&self, p: &Pose) -> bool {
        !self.exit_box.grown(2.0 * self.tol).contains(p.x, p.y)
    }

    fn escape(&mut self, from: &Pose) -> Result<Vec<Pose>, String> {
        let cf = self.clearance(from);
        if cf <= self.tol {
            return Err(format!(
                "start {:?} has no clearance ({cf})",
                from.to_array()
            ));
        }
        if self.escaped(from) {
            return Ok(vec![*from]);
        }
        let mut tree = Tree::new(*from, cf, self.rho);
        // Greedy: straight out through the nearest side.
        let first = self.exit_target(from);
        if let Some(id) = self.connect(&mut tree, &first) {
            return Ok(tree.path_to(id));
        }
        while self.iterations < self.options.max_iterations && !self.out_of_time() {
            self.iterations += 1;
            let reached = if self.rng.random_bool(self.options.goal_bias.clamp(0.0, 1.0)) {
                // Aim out of the box from a random node, straight through its nearest side.
                let n = tree.nodes[self.rng.random_range(0..tree.nodes.len())].pose;
                let q = self.exit_target(&n);
                self.connect(&mut tree, &q)
            } else {
                let (q, near, simple) = self.sample_near(&tree);
                self.grow(&mut tree, near, &q, simple)
            };
            if let Some(id) = reached {
                if self.escaped(&tree.nodes[id].pose) {
                    return Ok(tree.path_to(id));
                }
            }
        }
        Err(format!(
            "no escape found within {} iterations / {:.3} s",
            self.iterations, self.options.max_time
        ))
    }

    /// Greedy certified shortcuts: from each kept pose jump to the farthest later pose
    /// reachable by one certified segment (probing forward), bounded work.
    fn shortcut(&self, path: Vec<Pose>) -> Vec<Pose> {
        if path.len() <= 2 {
            return path;
        }
        let clr: Vec<f64> = path.iter().map(|p| self.clearance(p)).collect();
        let mut out = vec![path[0]];
        let mut i = 0;
        while i + 1 < path.len() {
            let mut j = i + 1;
            // Gallop forward while the direct segment certifies.
            let mut step = 1;
            while j + step < path.len()
                && self.certify(&path[i], clr[i], &path[j + step], clr[j + step], 6)
            {
                j += step;
                step *= 2;
            }
            out.push(path[j]);
            i = j;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Disc, Polygon};
    use crate::scene::{
        CoverSettings, DesignedTruth, Object, Obstacles, ReferencePoint, SceneSource,
    };

    /// A square room (walls 1 thick, inner side 20) with a door of width `door` in the right
    /// wall, and a bar object (polygon 4 x 1, three discs).
    fn room(door: f64) -> Scene {
        let h = 0.5 * door;
        let walls = vec![
            Polygon::rect(-11.0, -11.0, 11.0, -10.0),
            Polygon::rect(-11.0, 10.0, 11.0, 11.0),
            Polygon::rect(-11.0, -10.0, -10.0, 10.0),
            Polygon::rect(10.0, -10.0, 11.0, -h),
            Polygon::rect(10.0, h, 11.0, 10.0),
        ];
        let obstacles = Obstacles::new(walls, vec![], 0.25);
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
            name: "room".into(),
            source: SceneSource::File {
                path: "test".into(),
            },
            bounds: Bounds::new(-12.0, -12.0, 12.0, 12.0),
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
    fn colliding_endpoints_are_not_found() {
        let s = room(3.0);
        let r = find_path(
            &s,
            &Pose::new(0.0, -10.5, 0.0),
            &Pose::new(0.0, 0.0, 0.0),
            Geometry::Polygons,
            &WitnessOptions::default(),
        );
        assert!(!r.found && !r.checked);
        assert!(r.failure.unwrap().contains("start"));
    }

    #[test]
    fn path_inside_room_is_found_and_checked() {
        let s = room(3.0);
        for g in [Geometry::Polygons, Geometry::Ball] {
            let r = find_path(
                &s,
                &Pose::new(-6.0, -6.0, 0.3),
                &Pose::new(6.0, 6.0, 2.0),
                g,
                &WitnessOptions::default(),
            );
            assert!(r.found && r.checked, "{g}: {r:?}");
            assert!(r.path.len() >= 2);
            assert_eq!(r.path[0], [-6.0, -6.0, 0.3]);
        }
    }

    #[test]
    fn escape_through_wide_door_and_not_through_a_closed_room() {
        let s = room(3.0);
        let r = find_escape(
            &s,
            &Pose::new(-5.0, 3.0, 1.0),
            Geometry::Polygons,
            &WitnessOptions::default(),
        );
        assert!(r.found && r.checked, "{r:?}");
        let last = r.path.last().unwrap();
        assert!(!crate::truth::escape_box(&s).contains(last[0], last[1]));
        // Door narrower than the bar's width (1): caged for the polygons.
        let s = room(0.8);
        let opts = WitnessOptions::default().with_max_iterations(3000);
        let r = find_escape(&s, &Pose::new(-5.0, 3.0, 1.0), Geometry::Polygons, &opts);
        assert!(!r.found && !r.checked, "{r:?}");
    }

    #[test]
    fn a_bad_clearance_delta_finds_nothing() {
        let s = room(3.0);
        let (a, b) = (Pose::new(-6.0, -6.0, 0.3), Pose::new(6.0, 6.0, 2.0));
        for bad in [-0.1, f64::NAN, f64::INFINITY] {
            let o = WitnessOptions::default().with_clearance(bad);
            let r = find_path(&s, &a, &b, Geometry::Ball, &o);
            assert!(!r.found && r.failure.unwrap().contains("delta"), "{bad}");
            let r = find_escape(&s, &a, Geometry::Ball, &o);
            assert!(!r.found && r.failure.unwrap().contains("delta"), "{bad}");
        }
        // The room is 20 wide: grown by 0.5 the bar still moves inside it and out of the
        // 3-wide door (1 thick, grown 2 thick); grown by 1.5 (4 thick) it cannot leave.
        let o = WitnessOptions::default().with_clearance(0.5);
        assert!(find_path(&s, &a, &b, Geometry::Ball, &o).is_witness());
        assert!(find_escape(&s, &a, Geometry::Ball, &o).is_witness());
        let o = o.with_clearance(1.5).with_max_iterations(2000);
        assert!(!find_escape(&s, &a, Geometry::Ball, &o).is_witness());
    }

    #[test]
    fn same_seed_same_path() {
        let s = room(3.0);
        let o = WitnessOptions::default().with_seed(5).with_max_time(60.0);
        let a = find_escape(&s, &Pose::new(-5.0, 3.0, 1.0), Geometry::Ball, &o);
        let b = find_escape(&s, &Pose::new(-5.0, 3.0, 1.0), Geometry::Ball, &o);
        assert_eq!(a.path, b.path);
        assert_eq!(a.iterations, b.iterations);
    }
}
