//! Scoring a method run against a truth table (METHOD.md section 6).
//!
//! A method certifies for the ball model, which implies the polygons, so any known connection
//! contradicts its `disconnected`: a checked witness for either geometry, or designed truth
//! (which connects for both). Likewise a `caged` claim is contradicted by an escape witness for
//! either geometry or by a designed unbounded region. Designed disconnection contradicts
//! nothing; it is what completeness is measured against. A certificate about a probe that
//! collides for the ball model (the model every method answers for) is a violation too.

use super::table::{TruthStatus, TruthTable};
use crate::method::{CageVerdict, PairVerdict};
use crate::solve::Report;
use serde::{Deserialize, Serialize};

/// Soundness and completeness of one method run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Score {
    /// Certified claims contradicted by a witness or by designed truth. Must be 0.
    pub soundness_violations: usize,
    /// Which claim, and why it is wrong.
    pub violations: Vec<String>,
    /// Pairs known disconnected (designed, polygons) and how many of them the method proved.
    pub pairs_known_disconnected: usize,
    pub pairs_proved: usize,
    /// Probes known caged (designed, polygons) and how many the method proved caged.
    pub probes_known_caged: usize,
    pub probes_proved_caged: usize,
    /// Share of the known-disconnected pairs proved; `None` without any.
    pub completeness_pairs: Option<f64>,
    /// Share of the known-caged probes proved; `None` without any.
    pub completeness_caged: Option<f64>,
    /// Both together: proved claims over known facts; `None` without any.
    pub completeness: Option<f64>,
    /// Components the method found among the probes (the paper's "c." column).
    pub components_found: usize,
    /// Designed (true) components among the probes, where the truth is complete.
    pub components_true: Option<usize>,
}

fn share(num: usize, den: usize) -> Option<f64> {
    (den > 0).then(|| num as f64 / den as f64)
}

fn why_connected(p: &super::table::Fact, g: &str) -> Option<String> {
    (p.status == TruthStatus::Connected).then(|| {
        let how = match p.source {
            super::table::TruthSource::Witness => "a checked witness",
            super::table::TruthSource::Shipped => "the scene's shipped path (checked)",
            super::table::TruthSource::Designed => "designed truth",
            _ => "known truth",
        };
        format!("{how} for the {g}")
    })
}

/// Scores `report` against `truth` (matched by probe names).
pub fn score(report: &Report, truth: &TruthTable) -> Score {
    let mut violations = Vec::new();
    let (mut known_pairs, mut proved_pairs) = (0, 0);
    for p in &report.pairs {
        let Some(t) = truth.pair(&p.a, &p.b) else {
            continue;
        };
        let claims = p.verdict == PairVerdict::Disconnected;
        if claims {
            for q in [&p.a, &p.b] {
                if truth.ball_collisions.contains(q) {
                    violations.push(format!(
                        "pair `{}`-`{}`: method says disconnected, but probe `{q}` is in collision for the ball model",
                        p.a, p.b
                    ));
                }
            }
            let reason = why_connected(&t.polygons, "polygons")
                .or_else(|| why_connected(&t.ball, "ball model"));
            if let Some(r) = reason {
                violations.push(format!(
                    "pair `{}`-`{}`: method says disconnected, but {r} connects them",
                    p.a, p.b
                ));
            }
        }
        if t.polygons.status == TruthStatus::Disconnected {
            known_pairs += 1;
            if claims {
                proved_pairs += 1;
            }
        }
    }
    let (mut known_caged, mut proved_caged) = (0, 0);
    for p in &report.probes {
        let Some(t) = truth.escape(&p.name) else {
            continue;
        };
        let claims = p.verdict == CageVerdict::Caged;
        if claims && truth.ball_collisions.contains(&p.name) {
            violations.push(format!(
                "probe `{}`: method says caged, but the probe is in collision for the ball model",
                p.name
            ));
        }
        if claims {
            let reason = why_connected(&t.polygons, "polygons")
                .or_else(|| why_connected(&t.ball, "ball model"));
            if let Some(r) = reason {
                violations.push(format!(
                    "probe `{}`: method says caged, but {r} lets it escape",
                    p.name
                ));
            }
        }
        if t.polygons.status == TruthStatus::Disconnected {
            known_caged += 1;
            if claims {
                proved_caged += 1;
            }
        }
    }
    Score {
        soundness_violations: violations.len(),
        violations,
        pairs_known_disconnected: known_pairs,
        pairs_proved: proved_pairs,
        probes_known_caged: known_caged,
        probes_proved_caged: proved_caged,
        completeness_pairs: share(proved_pairs, known_pairs),
        completeness_caged: share(proved_caged, known_caged),
        completeness: share(proved_pairs + proved_caged, known_pairs + known_caged),
        components_found: report.components_found,
        components_true: truth.components_true,
    }
}
