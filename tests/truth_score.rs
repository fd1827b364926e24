//! Scoring catches violations: a fabricated report that claims `disconnected` for a pair joined
//! by a checked witness, or `caged` for a probe with an escape witness, is scored as unsound;
//! the same claims on designed-disconnected truth count towards completeness instead.

use cagebench::families::build_family;
use cagebench::method::{CageVerdict, PairVerdict};
use cagebench::solve::{PairReport, ProbeReport, Report};
use cagebench::truth::{score, truth_table, TruthOptions, TruthStatus};
use std::collections::BTreeMap;

fn report_claiming_everything(scene: &cagebench::scene::Scene) -> Report {
    let probes = scene
        .probes
        .iter()
        .enumerate()
        .map(|(i, p)| ProbeReport {
            name: p.name.clone(),
            region: p.region.clone(),
            verdict: CageVerdict::Caged,
            component: Some(i),
        })
        .collect();
    let mut pairs = Vec::new();
    for i in 0..scene.probes.len() {
        for j in (i + 1)..scene.probes.len() {
            pairs.push(PairReport {
                a: scene.probes[i].name.clone(),
                b: scene.probes[j].name.clone(),
                verdict: PairVerdict::Disconnected,
            });
        }
    }
    Report {
        scene: scene.name.clone(),
        method: "liar".into(),
        params: BTreeMap::new(),
        timing_ms: BTreeMap::new(),
        components_found: scene.probes.len(),
        probes,
        pairs,
        components: vec![],
        stats: serde_json::Value::Null,
    }
}

#[test]
fn a_method_claiming_everything_is_caught_and_credited() {
    let scene = build_family("paper:R=4").unwrap();
    let truth = truth_table(&scene, &TruthOptions::default());
    let report = report_claiming_everything(&scene);
    let s = score(&report, &truth);
    let connected = truth
        .pairs
        .iter()
        .filter(|p| {
            p.polygons.status == TruthStatus::Connected || p.ball.status == TruthStatus::Connected
        })
        .count();
    let escaping = truth
        .escapes
        .iter()
        .filter(|e| {
            e.polygons.status == TruthStatus::Connected || e.ball.status == TruthStatus::Connected
        })
        .count();
    assert!(connected > 0 && escaping > 0);
    assert_eq!(
        s.soundness_violations,
        connected + escaping,
        "{:#?}",
        s.violations
    );
    assert!(s.violations.iter().any(|v| v.contains("says caged")));
    assert!(s.violations.iter().any(|v| v.contains("says disconnected")));
    // Every designed-disconnected pair and designed cage is proved by this (lying) report.
    assert!(s.pairs_known_disconnected > 0);
    assert_eq!(s.completeness_pairs, Some(1.0));
    assert_eq!(s.completeness_caged, Some(1.0));
    assert_eq!(s.components_true, Some(4));
}

#[test]
fn a_method_claiming_nothing_is_sound_and_incomplete() {
    let scene = build_family("paper:R=4").unwrap();
    let truth = truth_table(&scene, &TruthOptions::default());
    let mut report = report_claiming_everything(&scene);
    for p in &mut report.probes {
        p.verdict = CageVerdict::MayEscape;
    }
    for p in &mut report.pairs {
        p.verdict = PairVerdict::Unknown;
    }
    let s = score(&report, &truth);
    assert_eq!(s.soundness_violations, 0);
    assert_eq!(s.completeness, Some(0.0));
}
