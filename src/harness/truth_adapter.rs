//! The one place where the harness talks to the ground truth of [`crate::truth`] (METHOD.md
//! section 6): a truth table per scene (checked witnesses and designed truth), and the score of
//! one run against it.

use crate::error::Result;
use crate::scene::Scene;
use crate::solve::Report;
use crate::truth::{score as truth_score, truth_table, TruthOptions, TruthTable};

/// What is known about one scene, computed once per scene and shared by all its runs.
#[derive(Debug)]
pub struct SceneTruth {
    table: TruthTable,
}

impl SceneTruth {
    /// The truth of the probe pair, in either order, as a word (`connected`, `disconnected`,
    /// `unknown`, `collision`).
    pub fn pair(&self, a: &str, b: &str) -> Option<String> {
        self.table
            .pairs
            .iter()
            .find(|p| (p.a == a && p.b == b) || (p.a == b && p.b == a))
            .and_then(|p| serde_json::to_value(p.status).ok())
            .and_then(|v| v.as_str().map(str::to_string))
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
    true
}

/// The truth table of a scene; `seed` drives the witness planner.
pub fn scene_truth(scene: &Scene, seed: u64) -> Result<Option<SceneTruth>> {
    let mut options = TruthOptions::default();
    options.witness.seed = seed;
    options.witness_designed_disconnected.seed = seed ^ 0x5eed;
    Ok(Some(SceneTruth {
        table: truth_table(scene, &options),
    }))
}

/// The score of a run against its scene's truth.
pub fn score(_scene: &Scene, truth: &SceneTruth, report: &Report) -> Option<RunScore> {
    let s = truth_score(report, &truth.table);
    Some(RunScore {
        soundness_violations: s.soundness_violations,
        completeness: s.completeness,
        components_true: s.components_true,
    })
}
