//! The one place where the harness talks to the ground truth of [`crate::truth`] (METHOD.md
//! section 6): a truth table per scene, and the score of one run against it.
//!
//! Not wired yet: `crate::truth` was being written when the harness was; until this adapter
//! is connected, [`scene_truth`] gives `None` and every score column stays empty.

use crate::error::Result;
use crate::scene::Scene;
use crate::solve::Report;

/// What is known about one scene, computed once per scene and shared by all its runs.
#[derive(Debug)]
pub struct SceneTruth {
    /// Truth of each probe pair `(a, b)` as a word (`connected`, `disconnected`, `unknown`).
    pairs: Vec<(String, String, String)>,
}

impl SceneTruth {
    /// The truth of the probe pair, in either order.
    pub fn pair(&self, a: &str, b: &str) -> Option<&str> {
        self.pairs
            .iter()
            .find(|(x, y, _)| (x == a && y == b) || (x == b && y == a))
            .map(|(_, _, t)| t.as_str())
    }
}

/// The score columns of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunScore {
    pub soundness_violations: usize,
    /// `None` when nothing is known to be disconnected or caged.
    pub completeness: Option<f64>,
    /// `None` where truth is not complete.
    pub components_true: Option<usize>,
}

/// Whether ground truth is available in this build.
pub fn available() -> bool {
    false
}

/// The truth table of a scene (`seed` drives the witness planner), `None` while unavailable.
pub fn scene_truth(_scene: &Scene, _seed: u64) -> Result<Option<SceneTruth>> {
    let _ = SceneTruth { pairs: Vec::new() };
    Ok(None)
}

/// The score of a run against its scene's truth.
pub fn score(_scene: &Scene, _truth: &SceneTruth, _report: &Report) -> Option<RunScore> {
    None
}
