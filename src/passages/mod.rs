//! Narrow passages (METHOD.md section 3, "Narrow passages"): for a pair of probes, an interval
//! `[width_lower, width_upper]` that contains the width of the widest passage between them
//! (the largest clearance any path between them keeps), and the same for each probe's way out.
//!
//! - Upper bound, slice method: one build with the delta-filtration (`slice::filtration`)
//!   answers every pair at once.
//! - Upper bound, any method: bisection on `grow` with repeated builds ([`bisect`]); a build
//!   that proves the pair disconnected (the probe caged) at `grow = delta` bounds the width by
//!   delta.
//! - Lower bound: a checked witness path for the object grown by delta, bisected on delta.

pub mod bisect;

use crate::method::Params;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The name of the far end of an escape pair.
pub const INFINITY: &str = "infinity";

/// Where the passage that decided an upper bound is narrowest: the configuration of the join
/// (or edge) whose threshold decided it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bottleneck {
    /// The slice of the join (the first of the two slices of a cross-slice join).
    pub slice: Option<usize>,
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    /// What decided it: "edge", "triangle", "join", "hull" (the way out), "probe" (the
    /// probe's own clearance), "bisection".
    pub kind: String,
}

/// What is known about one pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PairStatus {
    /// `width_lower` (maybe unknown) and `width_upper` bound the width.
    Interval,
    /// Not connected even at delta = 0: certified disconnected (or caged), no width.
    Disconnected,
    /// A probe is in collision.
    Collision,
}

/// The width interval of one pair of probes (`b` = [`INFINITY`] for the way out).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairWidth {
    pub a: String,
    pub b: String,
    pub status: PairStatus,
    /// Largest delta with a checked witness path for the object grown by delta; `None` when
    /// unknown (no witness within the budget).
    pub width_lower: Option<f64>,
    /// Certified upper bound on the width: 0 when `status` is `disconnected` (no passage at
    /// all), `None` in collision.
    pub width_upper: Option<f64>,
    /// "filtration" (one slice build) or "bisection" (repeated builds).
    pub upper_source: String,
    pub bottleneck: Option<Bottleneck>,
    /// The designed width of the passage, where the scene states one.
    pub designed_width: Option<f64>,
    /// Wall time spent on this pair's bounds, in milliseconds (shared builds counted once, in
    /// the report).
    pub time_ms: f64,
}

/// Options of a passages run.
#[derive(Clone, Debug)]
pub struct PassageOptions {
    pub method: String,
    /// `--set KEY=VALUE` pairs for the method (not `grow`: the bisection sets it).
    pub params: BTreeMap<String, String>,
    /// Pairs of probe names; `None`: every pair of probes.
    pub pairs: Option<Vec<[String; 2]>>,
    /// Also each probe's way out.
    pub escape: bool,
    /// Bisection stops when the interval is narrower than this times the probe clearance cap.
    pub rel_tol: f64,
    /// Builds the upper-bound bisection may spend per pair.
    pub max_builds: usize,
    /// Witness searches the lower-bound bisection may spend per pair.
    pub max_witnesses: usize,
    /// Seconds per witness search.
    pub witness_time: f64,
    /// The geometry the lower bound's witnesses are checked against: the ball model (the
    /// default; the interval then holds the ball model's width, and the upper bound also
    /// bounds the polygons' width, which is at most the ball model's) or the polygons (the
    /// lower bound then holds for the real geometry too).
    pub lower_geometry: crate::truth::Geometry,
    /// Slice method only: use bisection by rebuilds instead of the one-build filtration.
    pub force_bisection: bool,
    pub threads: usize,
    pub seed: u64,
}

impl Default for PassageOptions {
    fn default() -> Self {
        PassageOptions {
            method: "slice".to_string(),
            params: BTreeMap::new(),
            pairs: None,
            escape: false,
            rel_tol: 1e-3,
            max_builds: 24,
            max_witnesses: 12,
            witness_time: 2.0,
            lower_geometry: crate::truth::Geometry::Ball,
            force_bisection: false,
            threads: 1,
            seed: 1,
        }
    }
}

/// Everything a passages run reports.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PassagesReport {
    pub scene: String,
    pub method: String,
    /// The method's resolved parameters (at grow = 0).
    pub params: Params,
    pub pairs: Vec<PairWidth>,
    /// Builds made for the upper bounds (1 for the filtration).
    pub builds: usize,
    /// Time of the upper bounds (filtration build, or all bisection builds), milliseconds.
    pub upper_ms: f64,
    /// Time of the witness bisections, milliseconds.
    pub lower_ms: f64,
    pub time_ms: f64,
}
